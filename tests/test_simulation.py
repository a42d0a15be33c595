"""Simulation against analytic responses and a tight solve_ivp reference."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rovlib as rl

LAM = 0.1


def reference_solution(vehicle, controller, depth, t_final, t_eval, disturbance=0.0):
    """Closed loop written out from the heave model and the control law, integrated with DOP853 at rtol 1e-12."""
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
        e = depth - z
        u_fl = model.drag * w * abs(w) + model.mass * (2 * lam * (0.0 - w) + lam**2 * e)
        v = kp * e + kd * (0.0 - w) + ki * integral
        u = np.clip(u_fl + v, -vehicle.thrust_max, vehicle.thrust_max)
        return [w, (u - vehicle.drag * w * abs(w) - disturbance) / vehicle.mass, e]

    sol = solve_ivp(rhs, (0.0, t_final), [0.0, 0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=t_eval, max_step=0.05)
    return sol.y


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


CASES = {
    "pole placement, saturating": (rl.SIRI, lambda: rl.pole_placement(rl.SIRI, LAM, [-0.3, -0.35, -1.0]), False),
    "paper poles, saturating": (rl.RRC, lambda: rl.pole_placement(rl.RRC, LAM, [-0.625, -0.675, -38.2]), False),
    "ZN PID, saturating": (rl.NEROV, lambda: rl.ziegler_nichols(rl.NEROV, LAM).pid, False),
    "LQR": (rl.SIRI, lambda: rl.lqr(rl.SIRI, LAM, [10.0, 1.0, 1.0], 0.01), False),
}


@pytest.mark.parametrize("case", CASES)
def test_simulate_matches_tight_solve_ivp(case):
    vehicle, outer, _ = CASES[case]
    controller = rl.Controller(vehicle, LAM, outer())
    response = rl.simulate(vehicle, controller, rl.step(8.0), 200.0)
    z, w, integral = reference_solution(vehicle, controller, 8.0, 200.0, response.t)
    assert np.max(np.abs(response.z - z)) < 1e-6
    assert np.max(np.abs(response.w - w)) < 1e-6
    if case != "LQR":
        saturated = np.mean(np.abs(response.u_cmd) > vehicle.thrust_max)
        assert 0.0 < saturated < 1.0, "the case must saturate for part of the run"


def test_model_mismatch_and_disturbance_match_reference():
    heavier = rl.Vehicle("heavy SIRI", mass=1.3 * rl.SIRI.mass, drag=0.7 * rl.SIRI.drag,
                         thrust_max=rl.SIRI.thrust_max, speed_max=rl.SIRI.speed_max)
    controller = rl.Controller(rl.SIRI, LAM, rl.PID(5.0, 0.5, 10.0))
    response = rl.simulate(heavier, controller, rl.step(5.0), 150.0, disturbance=3.0)
    z, _, _ = reference_solution(heavier, controller, 5.0, 150.0, response.t, disturbance=3.0)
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
    seen = []
    rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), 1.0, 10.0, disturbance=lambda t: seen.append(t) or 0.0)
    assert min(seen) == 0.0 and max(seen) == pytest.approx(10.0, abs=1.0)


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


@pytest.mark.parametrize("kwargs, match", [
    ({"t_final": 0.0}, r"t_final must be a finite number > 0 \[s\]"),
    ({"t_final": -5.0}, "t_final must be"),
    ({"sample_time": 0.0}, r"sample_time must be a finite number > 0 \[s\]"),
    ({"sample_time": -0.1}, "sample_time must be"),
    ({"noise_std": 0.1}, "noise_std > 0 needs a sample_time"),
    ({"noise_std": -0.1, "sample_time": 0.1}, "noise_std must be a finite number >= 0"),
    ({"dt": 0.0}, "dt must be"),
    ({"disturbance": math.nan}, "disturbance must be a finite force"),
])
def test_bad_simulation_arguments(kwargs, match):
    arguments = {"t_final": 10.0, **kwargs}
    t_final = arguments.pop("t_final")
    with pytest.raises(ValueError, match=match):
        rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), 1.0, t_final, **arguments)


def test_bad_controller_type_and_gains():
    with pytest.raises(ValueError, match="controller must be a Controller or an OpenLoop"):
        rl.simulate(rl.SIRI, rl.PID(1.0), 1.0, 10.0)
    with pytest.raises(ValueError, match="outer must be None, a PID or a StateFeedback"):
        rl.Controller(rl.SIRI, LAM, outer=[1, 2, 3])
    with pytest.raises(ValueError, match="kp must be a finite number >= 0"):
        rl.PID(-1.0)
    with pytest.raises(ValueError, match=r"K must have shape \(3,\)"):
        rl.StateFeedback([1.0, 2.0])


def test_nonfinite_disturbance_function_fails_clearly():
    with pytest.raises(ValueError, match="non-finite|integration failed"):
        rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM), 1.0, 10.0, disturbance=lambda t: math.nan)


def test_bad_references():
    with pytest.raises(ValueError, match="strictly increasing"):
        rl.staircase([(0.0, 1.0), (0.0, 2.0)])
    with pytest.raises(ValueError, match="non-empty sequence of \\(time, depth\\) pairs"):
        rl.staircase([])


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
    with pytest.raises(ValueError, match="sign must be 'corrected' or 'printed'"):
        rl.Controller(rl.SIRI, LAM, sign="minus")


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


def test_sampled_constant_and_callable_disturbance_agree():
    # A callable disturbance takes the odeint path; a constant one the closed-form path.
    controller = rl.Controller(rl.NEROV, LAM, rl.ziegler_nichols(rl.NEROV, LAM).pid, anti_windup=True)
    kwargs = {"sample_time": 0.2, "noise_std": 0.5, "seed": 3}
    exact = rl.simulate(rl.NEROV, controller, 8.0, 150.0, disturbance=4.0, **kwargs)
    numeric = rl.simulate(rl.NEROV, controller, 8.0, 150.0, disturbance=lambda t: 4.0, **kwargs)
    assert np.any(np.abs(exact.u_cmd) > rl.NEROV.thrust_max)
    np.testing.assert_allclose(exact.z, numeric.z, atol=1e-6)
