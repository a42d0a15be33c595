"""Simulation against analytic responses and a tight solve_ivp reference."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib import digital

LAM = 0.1


def reference_solution(vehicle, controller, reference, t_final, t_eval, disturbance=lambda t: 0.0):
    """Closed loop written out from the heave model and the paper's law (corrected sign, with feedforward of r' and
    r''), integrated with DOP853 at rtol 1e-12, restarting at the reference's breaks."""
    if not isinstance(reference, rl.Reference):
        reference = rl.step(reference)
    model, lam = controller.model, controller.lam
    outer = controller.outer
    if isinstance(outer, rl.PID):
        kp, kd, ki = outer.kp, outer.kd, outer.ki
    elif isinstance(outer, rl.StateFeedback):
        kp, kd, ki = outer.K[0], outer.K[1], -outer.K[2]
    else:
        kp = kd = ki = 0.0

    def rhs(t, y):
        z, w, integral = y
        r, r_dot, r_ddot = float(reference(t)), float(reference.rate(t)), float(reference.acceleration(t))
        e, e_dot = r - z, r_dot - w
        u_fl = model.drag * w * abs(w) + model.mass * (r_ddot + 2 * lam * e_dot + lam**2 * e)
        v = kp * e + kd * e_dot + ki * integral
        u = np.clip(u_fl + v, -vehicle.thrust_max, vehicle.thrust_max)
        return [w, (u - vehicle.drag * w * abs(w) - disturbance(t)) / vehicle.mass, e]

    edges = [0.0, *(b for b in reference.breaks if 0.0 < b < t_final), t_final]
    state, out = [0.0, 0.0, 0.0], np.zeros((3, len(t_eval)))
    for start, stop in zip(edges[:-1], edges[1:]):
        inside = (t_eval >= start) & ((t_eval < stop) | (stop == t_final))
        # Evaluate just after a break from its right: the reference is right-continuous.
        sol = solve_ivp(lambda t, y: rhs(max(t, start + 1e-12 * (start > 0)), y), (start, stop), state,
                        method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t_eval[inside], max_step=0.05,
                        dense_output=True)
        out[:, inside] = sol.y
        state = sol.sol(stop)
    return out


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
@pytest.mark.parametrize("lam", [0.05, 0.1, 0.2])
def test_unsaturated_flc_step_is_critically_damped(vehicle, lam):
    depth = 2.0
    response = rl.simulate(vehicle, rl.Controller(vehicle, lam), rl.step(depth), 200.0)
    assert np.all(np.abs(response.u_cmd) < vehicle.thrust_max)
    t = response.t
    analytic = depth * (1.0 - (1.0 + lam * t) * np.exp(-lam * t))
    np.testing.assert_allclose(response.z, analytic, atol=1e-6)
    np.testing.assert_allclose(response.w, depth * lam**2 * t * np.exp(-lam * t), atol=1e-6)


CASES = {  # name: (plant, outer loop, whether the thrust saturates on the 8 m step)
    "pole placement, saturating": (rl.SIRI, lambda: rl.pole_placement(rl.SIRI, LAM, [-0.3, -0.35, -1.0]), True),
    "paper poles, saturating": (rl.RRC, lambda: rl.pole_placement(rl.RRC, LAM, [-0.625, -0.675, -38.2]), True),
    "ZN PID, saturating": (rl.NEROV, lambda: rl.ziegler_nichols(rl.NEROV, LAM).pid, True),
    "LQR, saturating": (rl.SIRI, lambda: rl.lqr(rl.SIRI, LAM, [10.0, 1.0, 1.0], 0.01), True),
    "LQR, light": (rl.SIRI, lambda: rl.lqr(rl.SIRI, LAM, [0.1, 1.0, 1e-4], 1.0), False),
}


@pytest.mark.parametrize("case", CASES)
def test_simulate_matches_tight_solve_ivp(case):
    vehicle, outer, saturates = CASES[case]
    controller = rl.Controller(vehicle, LAM, outer())
    response = rl.simulate(vehicle, controller, rl.step(8.0), 200.0)
    z, w, integral = reference_solution(vehicle, controller, 8.0, 200.0, response.t)
    assert np.max(np.abs(response.z - z)) < 1e-6
    assert np.max(np.abs(response.w - w)) < 1e-6
    assert np.max(np.abs(response.integral - integral)) < 1e-5
    saturated = np.mean(np.abs(response.u_cmd) > vehicle.thrust_max)
    assert (0.0 < saturated < 1.0) if saturates else saturated == 0.0


@pytest.mark.parametrize("case", CASES)
def test_simulate_reaches_its_own_tolerance_against_a_tight_solve_ivp(case):
    # At its default rtol = atol = 1e-10 the whole 200 s run stays far inside the 1e-6 m asked above: within 1e-7 m
    # (the paper's stiff pole at -38.2 s^-1 is the hardest case) and, on the benchmark's loop (bench/simulate.py,
    # which times the peer at this accuracy), within 2e-9 m. Saturation and the switch of LSODA to its stiff
    # method are both inside these runs.
    vehicle, outer, _ = CASES[case]
    controller = rl.Controller(vehicle, LAM, outer())
    response = rl.simulate(vehicle, controller, rl.step(8.0), 200.0)
    z, w, integral = reference_solution(vehicle, controller, 8.0, 200.0, response.t)
    bound = 2e-9 if case == "pole placement, saturating" else 1e-7
    assert np.max(np.abs(response.z - z)) < bound
    assert np.max(np.abs(response.w - w)) < bound
    assert np.max(np.abs(response.integral - integral)) < 10 * bound


@pytest.mark.parametrize("options", [{}, {"disturbance": 3.0}, {"sample_time": 0.1}, {"sample_time": 0.1,
                                      "actuator": rl.Thruster(deadband=1.0, lag=0.5)},
                                     {"actuator": rl.Thruster(deadband=1.0, lag=0.5)}],
                         ids=["step", "disturbance", "sampled", "sampled lag", "continuous lag"])
def test_response_fields_are_those_the_checked_constructor_builds(options):
    # simulate builds its Response without re-running Response's checks on its own arrays; the checked
    # constructor, fed the same fields, must accept them and give equal, separate, contiguous float arrays.
    controller = rl.Controller(rl.SIRI, LAM, rl.pole_placement(rl.SIRI, LAM, [-0.3, -0.35, -1.0]))
    response = rl.simulate(rl.SIRI, controller, rl.step(8.0), 200.0, **options)
    names = ["t", "z", "w", "u", "u_cmd", "r", "z_measured", "integral", "acceleration_after", "acceleration_before"]
    checked = rl.Response(**{name: getattr(response, name) for name in names}, vehicle=response.vehicle,
                          sample_time=response.sample_time, reference=response.reference)
    arrays = [getattr(response, name) for name in names]
    for name, array in zip(names, arrays):
        np.testing.assert_array_equal(array, getattr(checked, name), err_msg=name)
        assert array.dtype == np.float64 and array.ndim == 1 and array.flags.c_contiguous, name
    assert len({id(array) for array in arrays}) == len(names)
    assert not any(np.shares_memory(a, b) for i, a in enumerate(arrays) for b in arrays[i + 1:])


def test_model_mismatch_and_disturbance_match_reference():
    heavier = rl.Vehicle("heavy SIRI", mass=1.3 * rl.SIRI.mass, drag=0.7 * rl.SIRI.drag,
                         thrust_max=rl.SIRI.thrust_max, speed_max=rl.SIRI.speed_max)
    controller = rl.Controller(rl.SIRI, LAM, rl.PID(5.0, 0.5, 10.0))
    response = rl.simulate(heavier, controller, rl.step(5.0), 150.0, disturbance=3.0)
    z, _, _ = reference_solution(heavier, controller, 5.0, 150.0, response.t, disturbance=lambda t: 3.0)
    assert np.max(np.abs(response.z - z)) < 1e-6


def test_constant_disturbance_offset_without_integral_action():
    # At rest, d = m lam^2 (r - z): the FLC alone leaves an offset of d / (m lam^2).
    d = 2.0
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), 3.0, 400.0, disturbance=d)
    assert 3.0 - response.z[-1] == pytest.approx(d / (rl.SIRI.mass * LAM**2), rel=1e-4)
    with_integral = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM, rl.PID(2.0, 0.2, 0.0)), 3.0, 600.0,
                                disturbance=d)
    assert abs(3.0 - with_integral.z[-1]) < 1e-3


def test_time_varying_disturbance_is_called_with_time():
    # A wave-like force d(t) = 5 sin(0.2 t) N: the response must match the oracle driven by the same d(t).
    controller = rl.Controller(rl.SIRI, LAM, rl.PID(2.0, 0.2, 1.0))
    wave = lambda t: 5.0 * math.sin(0.2 * t)  # noqa: E731
    response = rl.simulate(rl.SIRI, controller, 2.0, 100.0, disturbance=wave)
    z, _, _ = reference_solution(rl.SIRI, controller, 2.0, 100.0, response.t, disturbance=wave)
    assert np.max(np.abs(response.z - z)) < 1e-6
    still = rl.simulate(rl.SIRI, controller, 2.0, 100.0)
    assert np.max(np.abs(response.z - still.z)) > 1e-2  # the force acted


def test_open_loop_full_thrust_reaches_terminal_speed_analytically():
    # m w' = U - c w^2 from rest: w = v_t tanh(c v_t t / m), z = (m / c) ln cosh(c v_t t / m).
    vehicle = rl.RRC
    response = rl.simulate(vehicle, rl.OpenLoop(10 * vehicle.thrust_max), 0.0, 30.0)
    v_t, a = vehicle.terminal_speed, vehicle.drag * vehicle.terminal_speed / vehicle.mass
    np.testing.assert_allclose(response.w, v_t * np.tanh(a * response.t), atol=1e-7)
    np.testing.assert_allclose(response.z, vehicle.mass / vehicle.drag * np.log(np.cosh(a * response.t)), atol=1e-6)
    assert np.all(response.u == vehicle.thrust_max)


def test_staircase_restarts_at_each_jump():
    reference = rl.staircase([(0.0, 2.0), (80.0, 5.0)])
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), reference, 160.0)
    after = response.t >= 80.0
    t = response.t[after] - 80.0
    z80 = response.z[after][0]
    w80 = response.w[after][0]
    # Linear error dynamics from the state at t = 80 s: e'' + 2 lam e' + lam^2 e = 0.
    e0, de0 = 5.0 - z80, -w80
    expected = 5.0 - (e0 + (de0 + LAM * e0) * t) * np.exp(-LAM * t)
    np.testing.assert_allclose(response.z[after], expected, atol=1e-6)


def test_sampled_controller_converges_to_continuous():
    controller = rl.Controller(rl.SIRI, LAM, rl.pole_placement(rl.SIRI, LAM, [-0.2, -0.25, -0.3]))
    continuous = rl.simulate(rl.SIRI, controller, 4.0, 100.0, dt=0.01)
    errors = []
    for sample_time in (0.1, 0.01):
        sampled = rl.simulate(rl.SIRI, controller, 4.0, 100.0, sample_time=sample_time)
        errors.append(np.max(np.abs(sampled.z - np.interp(sampled.t, continuous.t, continuous.z))))
    assert errors[1] < errors[0] / 5
    assert errors[1] < 5e-3


def test_noise_is_seeded_and_has_the_requested_spread():
    controller = rl.Controller(rl.SIRI, LAM)
    a = rl.simulate(rl.SIRI, controller, 4.0, 200.0, sample_time=0.1, noise_std=0.2, seed=7)
    b = rl.simulate(rl.SIRI, controller, 4.0, 200.0, sample_time=0.1, noise_std=0.2, seed=7)
    c = rl.simulate(rl.SIRI, controller, 4.0, 200.0, sample_time=0.1, noise_std=0.2, seed=8)
    np.testing.assert_array_equal(a.z, b.z)
    assert np.max(np.abs(a.z - c.z)) > 0
    assert np.std(a.z_measured - a.z) == pytest.approx(0.2, rel=0.1)


def test_anti_windup_reduces_overshoot_under_saturation():
    pid = rl.ziegler_nichols(rl.NEROV, LAM).pid
    plain = rl.simulate(rl.NEROV, rl.Controller(rl.NEROV, LAM, pid), 8.0, 300.0)
    guarded = rl.simulate(rl.NEROV, rl.Controller(rl.NEROV, LAM, pid, anti_windup=True), 8.0, 300.0)
    assert np.max(plain.z) - 8.0 > 0.5
    assert np.max(guarded.z) - 8.0 < 0.5 * (np.max(plain.z) - 8.0)


def test_printed_flc_sign_diverges():
    # The paper's Eq. 5 as printed: e'' - 2 lam e' - lam^2 e = 0, roots p = lam (1 +- sqrt 2). From e(0) = R,
    # e'(0) = 0: e = R (p1 exp(p2 t) - p2 exp(p1 t)) / (p1 - p2), while the thrust stays unsaturated.
    depth = 0.1
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM, sign="printed"), rl.step(depth), 40.0)
    p1, p2 = LAM * (1 + math.sqrt(2)), LAM * (1 - math.sqrt(2))
    unsaturated = np.cumprod(np.abs(response.u_cmd) < rl.SIRI.thrust_max).astype(bool)
    assert response.t[unsaturated][-1] > 15.0
    t = response.t[unsaturated]
    e = depth * (p1 * np.exp(p2 * t) - p2 * np.exp(p1 * t)) / (p1 - p2)
    np.testing.assert_allclose(depth - response.z[unsaturated], e, atol=1e-6)
    assert abs(response.z[-1]) > 10 * depth


def test_exact_hold_step_matches_tight_solve_ivp():
    # The sampled simulator advances m w' = F - c w|w| over each hold interval in closed form; the oracle integrates
    # the same ODE numerically, through sign changes of w and F, and F = 0.
    from rovlib.simulation import _heave_step

    rng = np.random.default_rng(0)
    m, c = rl.SIRI.mass, rl.SIRI.drag
    for k in range(200):
        w0, force, h = rng.normal(0, 1), (0.0 if k % 9 == 0 else rng.normal(0, 60)), rng.uniform(0.01, 3)
        sol = solve_ivp(lambda t, y: [y[1], (force - c * y[1] * abs(y[1])) / m], (0, h), [0.0, w0],
                        method="DOP853", rtol=1e-12, atol=1e-13)
        dz, w = _heave_step(w0, force, m, c, h)
        assert dz == pytest.approx(sol.y[0, -1], abs=1e-9)
        assert w == pytest.approx(sol.y[1, -1], abs=1e-9)


@pytest.mark.parametrize("force", [5e-324, 1.7e-322, 1e-300, 1e-40, 1e-30, 1e-20, 1e-16, 1e-12])
@pytest.mark.parametrize("w0", [3.0, 0.5, 2.37e-5, -2.37e-5, -0.5, -3.0])
def test_exact_hold_step_with_a_tiny_force_is_the_free_coast(w0, force):
    # A force far below the drag c w0^2 leaves the coast m w' = -c w|w| unchanged to rounding, whose solution is
    # w = w0 / (1 + k t), z = sign(w0) m/c log(1 + k t) with k = c|w0|/m. The tan/tanh/coth forms divide by the
    # tiny limit speed sqrt(F/c), where rounding once lost every digit or raised a math domain error; a subnormal
    # force (a lagging thrust decaying through a long coast) makes sqrt(F/c) underflow to zero.
    from rovlib.simulation import _heave_step

    m, c, h = rl.SIRI.mass, rl.SIRI.drag, 0.7
    k = c * abs(w0) / m
    for sign in (1.0, -1.0):
        dz, w = _heave_step(w0, sign * force, m, c, h)
        assert dz == pytest.approx(math.copysign(m / c * math.log1p(k * h), w0), rel=1e-11)
        assert w == pytest.approx(w0 / (1.0 + k * h), rel=1e-11)


def test_exact_hold_step_matches_solve_ivp_over_many_decades_of_force():
    # Forces from 1e-12 N to 1e3 N against speeds from 1e-3 to 10 m/s (both signs), including speeds within a few
    # ulps of the limit speed sqrt(F/c) and hold intervals long enough to stop and reverse.
    from rovlib.simulation import _heave_step

    rng = np.random.default_rng(1)
    m, c = rl.SIRI.mass, rl.SIRI.drag
    for k in range(300):
        force = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-12, 3)
        v = math.sqrt(abs(force) / c)
        if k % 10 == 0:
            w0 = math.copysign(v, force) * (1.0 + rng.choice([-1, 1]) * 4e-16)
        else:
            w0 = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-3, 1)
        h = 10.0 ** rng.uniform(-2, 1)
        sol = solve_ivp(lambda t, y: [y[1], (force - c * y[1] * abs(y[1])) / m], (0, h), [0.0, w0],
                        method="DOP853", rtol=1e-12, atol=1e-14)
        dz, w = _heave_step(w0, force, m, c, h)
        assert dz == pytest.approx(sol.y[0, -1], rel=1e-9, abs=1e-12)
        assert w == pytest.approx(sol.y[1, -1], rel=1e-9, abs=1e-12)


def test_sampled_constant_and_callable_disturbance_agree():
    # A callable disturbance takes the odeint path; a constant one the closed-form path.
    controller = rl.Controller(rl.NEROV, LAM, rl.ziegler_nichols(rl.NEROV, LAM).pid, anti_windup=True)
    kwargs = {"sample_time": 0.2, "noise_std": 0.5, "seed": 3}
    exact = rl.simulate(rl.NEROV, controller, 8.0, 150.0, disturbance=4.0, **kwargs)
    numeric = rl.simulate(rl.NEROV, controller, 8.0, 150.0, disturbance=lambda t: 4.0, **kwargs)
    assert np.any(np.abs(exact.u_cmd) > rl.NEROV.thrust_max)
    np.testing.assert_allclose(exact.z, numeric.z, atol=1e-6)


def minimum_jerk(depth, duration):
    """r = D (10 s^3 - 15 s^4 + 6 s^5), s = t / T: starts and ends at rest with zero acceleration."""
    def position(t):
        s = np.clip(t / duration, 0.0, 1.0)
        return depth * s**3 * (10 - 15 * s + 6 * s**2)

    def rate(t):
        s = np.clip(t / duration, 0.0, 1.0)
        return depth / duration * 30 * s**2 * (1 - s) ** 2

    def acceleration(t):
        s = np.clip(t / duration, 0.0, 1.0)
        return depth / duration**2 * 60 * s * (1 - s) * (1 - 2 * s)

    return rl.trajectory(position, rate, acceleration, breaks=(duration,), final_depth=depth)


@pytest.mark.parametrize("outer", [None, rl.PID(2.0, 0.2, 3.0)])
@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_feedforward_tracks_a_feasible_smooth_reference_exactly(vehicle, outer):
    # Exact model, no saturation, r(0) = r'(0) = 0: the error equation is homogeneous with zero initial state, so
    # z = r at all times, with or without an outer loop.
    reference = minimum_jerk(8.0, 80.0)
    response = rl.simulate(vehicle, rl.Controller(vehicle, LAM, outer), reference, 120.0)
    assert np.max(np.abs(response.u_cmd)) < vehicle.thrust_max
    np.testing.assert_allclose(response.z, reference(response.t), atol=1e-6)
    np.testing.assert_allclose(response.w, reference.rate(response.t), atol=1e-6)
    assert np.max(np.abs(response.integral)) < 1e-5
    metrics = rl.step_metrics(response)
    assert metrics.overshoot_pct < 1e-4 and metrics.steady_state_error == pytest.approx(0.0, abs=1e-6)


def test_feedforward_under_mismatch_and_saturation_matches_tight_solve_ivp():
    # A trapezoidal speed profile (accelerations jump at the breaks) on a heavier, less draggy plant.
    accel, cruise, t1 = 0.02, 0.4, 20.0
    position = lambda t: np.where(t < t1, 0.5 * accel * t**2, 0.5 * accel * t1**2 + cruise * (t - t1))  # noqa: E731
    rate = lambda t: np.where(t < t1, accel * t, cruise)  # noqa: E731
    acceleration = lambda t: np.where(t < t1, accel, 0.0)  # noqa: E731
    reference = rl.trajectory(position, rate, acceleration, breaks=(t1,), final_depth=float(position(60.0)))
    plant = rl.Vehicle("heavy SIRI", 1.2 * rl.SIRI.mass, 0.7 * rl.SIRI.drag, 0.06 * rl.SIRI.thrust_max, 0.5)
    controller = rl.Controller(rl.SIRI, LAM, rl.PID(5.0, 0.3, 8.0))
    response = rl.simulate(plant, controller, reference, 60.0)
    z, w, _ = reference_solution(plant, controller, reference, 60.0, response.t)
    assert np.max(np.abs(response.z - z)) < 1e-6 and np.max(np.abs(response.w - w)) < 1e-6
    assert np.any(np.abs(response.u_cmd) > plant.thrust_max)
    np.testing.assert_allclose(response.r, reference(response.t))


def test_sampled_feedforward_converges_to_continuous():
    reference = minimum_jerk(8.0, 60.0)
    controller = rl.Controller(rl.NEROV, LAM, rl.PID(2.0, 0.1, 4.0))
    continuous = rl.simulate(rl.NEROV, controller, reference, 100.0, dt=0.01)
    errors = []
    for sample_time in (0.2, 0.02):
        sampled = rl.simulate(rl.NEROV, controller, reference, 100.0, sample_time=sample_time)
        errors.append(np.max(np.abs(sampled.z - np.interp(sampled.t, continuous.t, continuous.z))))
    assert errors[1] < errors[0] / 5 and errors[1] < 5e-3


def test_sampled_run_ends_at_t_final():
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), 1.0, 100.0, sample_time=3.0)
    assert response.t[-1] == pytest.approx(99.0) and np.all(response.t <= 100.0)
    assert len(response.t) == 34


def dense_loop(plant, law, reference, t_final, thrust_of=None):
    """The continuous loop written out for solve_ivp (DOP853, 1e-12) with dense output, one solution per segment
    between the reference's breaks; `thrust_of(u_cmd)` is the actuator (default the clip)."""
    m, c, umax = plant.mass, plant.drag, plant.thrust_max
    thrust_of = thrust_of or (lambda u: min(max(u, -umax), umax))

    def rhs(t, y, start):
        t = max(t, start)
        z, w, integral = y
        r, rd, rdd = float(reference(t)), float(reference.rate(t)), float(reference.acceleration(t))
        u_cmd = (law.c_hat * w * abs(w) + law.m_hat * rdd + law.k_error * (r - z) + law.k_speed * (rd - w)
                 + law.k_integral * integral)
        u = thrust_of(u_cmd)
        return [w, (u - c * w * abs(w)) / m, (r - z) + law.k_antiwindup * (min(max(u_cmd, -umax), umax) - u_cmd)]

    edges = [0.0, *(b for b in reference.breaks if 0.0 < b < t_final), t_final]
    segments, state = [], [0.0, 0.0, 0.0]
    for start, stop in zip(edges[:-1], edges[1:]):
        sol = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True,
                        max_step=0.05, args=(start,))
        segments.append((start, stop, sol.sol))
        state = sol.sol(stop)
    return segments


def one_sided_slopes(segments, t, h=1e-4):
    """Second-order one-sided differences of the speed: z'' just after and just before t [m/s^2]."""
    after, before = np.empty(len(t)), np.empty(len(t))
    for k, tk in enumerate(t):
        right = next(s for start, stop, s in segments if start <= tk < stop) if tk < segments[-1][1] else None
        left = next(s for start, stop, s in segments if start < tk <= stop) if tk > 0 else None
        if right is not None:
            after[k] = (-3 * right(tk)[1] + 4 * right(tk + h)[1] - right(tk + 2 * h)[1]) / (2 * h)
        if left is not None:
            before[k] = (3 * left(tk)[1] - 4 * left(tk - h)[1] + left(tk - 2 * h)[1]) / (2 * h)
    after[-1], before[0] = before[-1], after[0]
    return after, before


def test_continuous_accelerations_are_the_one_sided_slopes_of_a_dense_solution():
    # A staircase whose second step lies on the grid: the command jumps there, so the left and right limits differ.
    reference = rl.staircase([(0.0, 2.0), (40.0, 3.0)])
    controller = rl.Controller(rl.SIRI, LAM, rl.PID(2.0, 0.1, 3.0))
    response = rl.simulate(rl.SIRI, controller, reference, 80.0, dt=0.5)
    after, before = one_sided_slopes(dense_loop(rl.SIRI, controller.law, reference, 80.0), response.t)
    np.testing.assert_allclose(response.acceleration_after, after, atol=1e-6)
    np.testing.assert_allclose(response.acceleration_before, before, atol=1e-6)
    jump = np.flatnonzero(response.t == 40.0)[0]
    assert response.acceleration_after[jump] - response.acceleration_before[jump] > 1e-3


def test_sampled_accelerations_are_the_one_sided_slopes_of_each_hold():
    # Oracle: each hold integrated by DOP853 with the thrust the law held; z'' differs at every sample.
    controller = rl.Controller(rl.SIRI, LAM, rl.pole_placement(rl.SIRI, LAM, [-0.2, -0.25, -0.3]))
    law, T, m, c, umax = controller.law, 0.5, rl.SIRI.mass, rl.SIRI.drag, rl.SIRI.thrust_max
    response = rl.simulate(rl.SIRI, controller, 8.0, 60.0, sample_time=T)
    holds = []
    for k, tk in enumerate(response.t[:-1]):
        u = min(max(law.thrust_command(response.z[k], response.w[k], response.integral[k], 8.0), -umax), umax)
        sol = solve_ivp(lambda t, y, u=u: [y[1], (u - c * y[1] * abs(y[1])) / m], (tk, tk + T),
                        [response.z[k], response.w[k]], method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
        holds.append((tk, tk + T, sol.sol))
        assert sol.y[0, -1] == pytest.approx(response.z[k + 1], abs=1e-9)
    after, before = one_sided_slopes(holds, response.t)
    np.testing.assert_allclose(response.acceleration_after, after, atol=1e-6)
    np.testing.assert_allclose(response.acceleration_before, before, atol=1e-6)
    assert np.max(np.abs(after - before)) > 1e-3


def test_continuous_lagging_thruster_matches_a_four_state_solve_ivp():
    # The thrust as a fourth state: lag u' = clip(deadband(u_cmd)) - u, integrated by DOP853 at 1e-12.
    controller = rl.Controller(rl.NEROV, LAM, rl.ziegler_nichols(rl.NEROV, LAM).pid, anti_windup=True)
    law, m, c, umax = controller.law, rl.NEROV.mass, rl.NEROV.drag, rl.NEROV.thrust_max
    deadband, lag = 1.0, 0.8

    def rhs(t, y):
        z, w, integral, u = y
        u_cmd = law.c_hat * w * abs(w) + law.k_error * (8.0 - z) - law.k_speed * w + law.k_integral * integral
        target = 0.0 if abs(u_cmd) <= deadband else u_cmd - math.copysign(deadband, u_cmd)
        target = min(max(target, -umax), umax)
        clipped = min(max(u_cmd, -umax), umax)
        return [w, (u - c * w * abs(w)) / m, (8.0 - z) + law.k_antiwindup * (clipped - u_cmd), (target - u) / lag]

    response = rl.simulate(rl.NEROV, controller, 8.0, 150.0, actuator=rl.Thruster(deadband, lag))
    sol = solve_ivp(rhs, (0, 150.0), [0, 0, 0, 0], method="DOP853", rtol=1e-12, atol=1e-12, t_eval=response.t,
                    max_step=0.05)
    assert np.any(np.abs(response.u_cmd) > umax)
    np.testing.assert_allclose(response.z, sol.y[0], atol=1e-6)
    np.testing.assert_allclose(response.u, sol.y[3], atol=1e-5)
    np.testing.assert_allclose(response.acceleration_after, (sol.y[3] - c * sol.y[1] * np.abs(sol.y[1])) / m,
                               atol=1e-6)
    np.testing.assert_array_equal(response.acceleration_after, response.acceleration_before)


def test_sampled_lagging_thruster_under_a_time_varying_disturbance_matches_solve_ivp():
    # With a callable disturbance each hold is integrated with the lag as a state; the oracle does the same by
    # DOP853, the law written out.
    controller = rl.Controller(rl.SIRI, LAM, rl.PID(2.0, 0.2, 4.0))
    law, m, c, umax, T, lag = controller.law, rl.SIRI.mass, rl.SIRI.drag, rl.SIRI.thrust_max, 0.2, 0.5
    wave = lambda t: 3.0 * math.sin(0.3 * t)  # noqa: E731
    response = rl.simulate(rl.SIRI, controller, 4.0, 60.0, sample_time=T, disturbance=wave,
                           actuator=rl.Thruster(lag=lag))
    state, integral = [0.0, 0.0, 0.0], 0.0
    for k, tk in enumerate(response.t[:-1]):
        assert response.z[k] == pytest.approx(state[0], abs=1e-8)
        u_cmd = law.c_hat * state[1] * abs(state[1]) + law.k_error * (4.0 - state[0]) - law.k_speed * state[1] \
            + law.k_integral * integral
        target = min(max(u_cmd, -umax), umax)
        sol = solve_ivp(lambda t, y: [y[1], (y[2] - c * y[1] * abs(y[1]) - wave(t)) / m, (target - y[2]) / lag],
                        (tk, tk + T), state, method="DOP853", rtol=1e-12, atol=1e-12)
        integral += T * (4.0 - state[0])
        state = sol.y[:, -1].tolist()


def test_the_generic_law_path_reproduces_the_written_out_one():
    # A law the driver does not recognise goes through the Law protocol's methods; same loop, same numbers.
    class Wrapped:
        def __init__(self, law):
            self.inner = law

        def thrust_command(self, *args):
            return self.inner.thrust_command(*args)

        def integral_rate(self, *args):
            return self.inner.integral_rate(*args)

    controller = rl.Controller(rl.NEROV, LAM, rl.ziegler_nichols(rl.NEROV, LAM).pid, anti_windup=True)
    wrapped = type("WrappedController", (), {"law": Wrapped(controller.law), "time_scale": 1 / LAM})()
    assert isinstance(wrapped.law, rl.Law)
    a = rl.simulate(rl.NEROV, controller, 8.0, 150.0, disturbance=2.0)
    b = rl.simulate(rl.NEROV, wrapped, 8.0, 150.0, disturbance=2.0)
    assert np.any(np.abs(a.u_cmd) > rl.NEROV.thrust_max)
    np.testing.assert_allclose(a.z, b.z, atol=1e-8)
    np.testing.assert_allclose(a.integral, b.integral, atol=1e-7)


def test_kalman_sensor_replays_an_independent_filter():
    # Replay the run: the same seeded noise on the recorded depth, a filter written out in numpy with the recorded
    # clipped commands, must give the depth the law used and its command.
    controller = rl.Controller(rl.SIRI, LAM, rl.pole_placement(rl.SIRI, LAM, [-0.2, -0.25, -0.3]))
    law, T, std, umax = controller.law, 0.1, 0.02, rl.SIRI.thrust_max
    f = digital.speed_filter(rl.SIRI, T, std)
    sensor = rl.KalmanSpeed(std, 5, filter=f, drag=rl.SIRI.drag)
    run = rl.simulate(rl.SIRI, controller, 8.0, 100.0, sample_time=T, sensor=sensor)
    y = run.z + np.random.default_rng(5).normal(0.0, std, len(run.t))
    x = np.zeros(2)
    for k in range(len(run.t)):
        if k:
            u = np.clip(run.u_cmd[k - 1], -umax, umax)
            x = f.A @ x + f.B * (u - rl.SIRI.drag * x[1] * abs(x[1]))
        x = x + f.gain * (y[k] - x[0])
        assert run.z_measured[k] == pytest.approx(x[0], abs=1e-9)
        assert run.u_cmd[k] == pytest.approx(law.thrust_command(x[0], x[1], run.integral[k], 8.0), abs=1e-7)


def test_difference_sensor_feeds_the_backward_difference():
    controller = rl.Controller(rl.SIRI, LAM, rl.PID(1.0, 0.05, 2.0))
    T, std = 0.1, 0.005
    run = rl.simulate(rl.SIRI, controller, 4.0, 50.0, sample_time=T, sensor=rl.DifferenceSpeed(std, 2))
    y = run.z + np.random.default_rng(2).normal(0.0, std, len(run.t))
    speed = np.concatenate(([0.0], np.diff(y) / T))
    np.testing.assert_allclose(run.z_measured, y, atol=1e-12)
    np.testing.assert_allclose(run.u_cmd, controller.law.thrust_command(y, speed, run.integral, 4.0), atol=1e-9)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"sensor": rl.Sensor(0.01, 1)}, ValueError, "noise_std"),  # noise in continuous time
    ({"sensor": rl.DifferenceSpeed()}, ValueError, "sensor"),  # an estimator in continuous time
    ({"sensor": rl.Sensor(), "noise_std": 0.1, "sample_time": 0.1}, ValueError, "noise_std"),
    ({"sensor": "exact"}, TypeError, "sensor"),
    ({"actuator": 1.0}, TypeError, "actuator"),
    ({"seed": -1, "sample_time": 0.1}, ValueError, "seed"),
])
def test_parts_are_checked_before_any_work(kwargs, error, match):
    with pytest.raises(error, match=match):
        rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), 2.0, 100.0, **kwargs)


def test_thruster_and_sensor_parameters_are_validated():
    with pytest.raises(ValueError, match="deadband"):
        rl.Thruster(deadband=-1.0)
    with pytest.raises(TypeError, match="substeps"):
        rl.Thruster(substeps=2.5j)
    with pytest.raises(ValueError, match="substeps"):
        rl.Thruster(lag=0.1, substeps=0)
    with pytest.raises(TypeError, match="seed"):
        rl.Sensor(0.0, seed="1")
    with pytest.raises(TypeError, match="filter"):
        rl.KalmanSpeed(0.01, filter=None)
    with pytest.raises(ValueError, match="substeps"):  # the work of a run is capped, substeps included
        rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), 2.0, 20000.0, sample_time=0.1,
                    actuator=rl.Thruster(lag=0.5, substeps=10_000))


def test_a_staircase_of_ten_thousand_set_points_is_the_superposition_of_steps():
    # FLC alone, exact model, no saturation: the loop is linear, so the response to a staircase is the sum of the
    # critically damped step responses s(t) = 1 - (1 + lam t) exp(-lam t) of its jumps. One solver restart per
    # jump; this run once took about 20 s (the set point looked up in the whole staircase at every restart).
    n = 10_000  # the most a staircase takes (MAX_ITEMS)
    reference = rl.staircase([(k * 20.0 / n, 1.0 + (k % 2)) for k in range(n)])
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), reference, 20.0, dt=0.01)
    assert np.all(np.abs(response.u_cmd) < rl.SIRI.thrust_max)
    times = np.asarray(reference.times)
    jumps = np.diff(np.concatenate(([0.0], reference.depths)))
    for k in range(0, len(response.t), 40):
        tau = response.t[k] - times[times <= response.t[k]]
        expected = np.sum(jumps[: len(tau)] * (1.0 - (1.0 + LAM * tau) * np.exp(-LAM * tau)))
        assert response.z[k] == pytest.approx(expected, abs=1e-6)
