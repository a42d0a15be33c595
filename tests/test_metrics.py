"""Step metrics against analytic second-order responses."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import rovlib as rl


from conftest import build_response as response_from


@pytest.mark.parametrize("zeta", [0.3, 0.5, 0.7])
def test_overshoot_of_underdamped_second_order(zeta):
    omega = 1.0
    t = np.linspace(0, 40, 40001)
    wd = omega * math.sqrt(1 - zeta**2)
    z = 1 - np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    metrics = rl.step_metrics(response_from(t, z))
    assert metrics.overshoot_pct == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)),
                                                  rel=1e-4)


@pytest.mark.parametrize("band", [0.02, 0.05])
@pytest.mark.parametrize("lam", [0.1, 0.3])
def test_settling_time_of_critically_damped_flc(lam, band):
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, lam), rl.step(2.0), 10.0 / lam * 1.5, dt=0.01)
    x = brentq(lambda x: (1 + x) * math.exp(-x) - band, 1.0, 20.0)
    metrics = rl.step_metrics(response, band=band)
    assert metrics.settling_time == pytest.approx(x / lam, abs=0.011)
    assert metrics.overshoot_pct == pytest.approx(0.0, abs=1e-6)
    # Speed peaks at t = 1/lam with R lam / e.
    assert metrics.peak_speed == pytest.approx(2.0 * lam / math.e, rel=1e-5)
    assert metrics.peak_thrust == pytest.approx(rl.SIRI.mass * lam**2 * 2.0, rel=1e-6)
    assert metrics.saturated_fraction == 0.0


def test_not_settled_and_not_risen_give_nan():
    t = np.linspace(0, 10, 101)
    metrics = rl.step_metrics(response_from(t, 0.5 * t / 10))
    assert math.isnan(metrics.settling_time) and math.isnan(metrics.rise_time)
    assert not rl.PAPER_SPECIFICATION.met(metrics)
    assert metrics.steady_state_error == pytest.approx(0.5)


def test_saturated_fraction_and_speed_limit():
    t = np.linspace(0, 10, 1001)
    u_cmd = np.where(t < 5, 2 * rl.SIRI.thrust_max, 0.0)
    metrics = rl.step_metrics(response_from(t, 1 - np.exp(-t), u_cmd=u_cmd))
    assert metrics.saturated_fraction == pytest.approx(0.5, abs=0.002)
    assert metrics.peak_thrust == pytest.approx(rl.SIRI.thrust_max)
    assert metrics.speed_limit_exceeded  # z' = e^-t peaks at 1 m/s > 0.5 m/s
    assert (metrics.speed_max, metrics.thrust_max) == (rl.SIRI.speed_max, rl.SIRI.thrust_max)


def test_the_default_target_is_the_references_final_depth():
    # A ramp to 10 m over 200 s, cut at 100 s: the last reference sample is 5 m, but the target is 10 m.
    ramp = rl.trajectory(lambda t: np.minimum(t / 20.0, 10.0), lambda t: (t < 200.0) / 20.0, lambda t: 0.0 * t,
                         breaks=(200.0,), final_depth=10.0)
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), ramp, 100.0)
    metrics = rl.step_metrics(response)
    assert metrics.step_size == 10.0 and metrics.steady_state_error == pytest.approx(5.0, abs=1e-3)
    assert rl.step_metrics(response, target=5.0).steady_state_error == pytest.approx(0.0, abs=1e-3)


def critically_damped(lam, t_end, dt=0.05, band=0.02):
    """The FLC step 1 - (1 + lam t) exp(-lam t) (with its exact speed) on a dt grid to t_end, its analytic
    settling time x / lam, (1 + x) exp(-x) = band, and the first grid time inside the band."""
    t = dt * np.arange(round(t_end / dt) + 1)
    t_s = brentq(lambda x: (1 + x) * math.exp(-x) - band, 1.0, 20.0, xtol=1e-14) / lam
    z, w = 1.0 - (1.0 + lam * t) * np.exp(-lam * t), lam**2 * t * np.exp(-lam * t)
    return response_from(t, z, w=w), t_s, dt * math.ceil(t_s / dt)


def test_settling_is_the_crossing_of_the_band_and_needs_the_last_sample_inside():
    lam = 0.1
    _, t_s, t_in = critically_damped(lam, 100.0)
    assert rl.step_metrics(critically_damped(lam, 100.0)[0]).settling_time == pytest.approx(t_s, abs=1e-6)
    # the last sample outside the band: not settled; the next sample inside: settled at the crossing
    assert math.isnan(rl.step_metrics(critically_damped(lam, t_in - 0.05)[0]).settling_time)
    assert rl.step_metrics(critically_damped(lam, t_in)[0]).settling_time == pytest.approx(t_s, abs=1e-6)


@pytest.mark.parametrize("dt", [0.01, 0.05, 0.25])
def test_times_do_not_depend_on_the_sample_spacing(dt):
    # rise time of 1 - (1 + x) exp(-x), x = lam t: from 10 % to 90 % of the way, each solved in closed form
    lam = 0.1
    response, t_s, _ = critically_damped(lam, 100.0, dt=dt)
    levels = [brentq(lambda x: (1 + x) * math.exp(-x) - (1 - f), 0.01, 20.0, xtol=1e-14) / lam for f in (0.1, 0.9)]
    metrics = rl.step_metrics(response)
    assert metrics.settling_time == pytest.approx(t_s, abs=1e-4 * dt)
    assert metrics.rise_time == pytest.approx(levels[1] - levels[0], abs=1e-4 * dt)


@pytest.mark.parametrize("margin", [-0.02, 0.02])
def test_settled_means_inside_the_band_for_more_than_hold(margin):
    # The monotone response enters the band once, at t_s, and stays: it has settled iff t_end - t_s > hold.
    response, t_s, _ = critically_damped(0.1, 70.0)
    hold = 70.0 - t_s + margin
    metrics = rl.step_metrics(response, hold=hold)
    assert metrics.hold == hold
    assert math.isnan(metrics.settling_time) if margin > 0 else metrics.settling_time == pytest.approx(t_s)
    assert rl.step_metrics(response, hold=0.0).settling_time == pytest.approx(t_s)


@pytest.mark.parametrize("seed", range(40))
def test_from_the_settling_time_on_the_depth_stays_inside_the_band(seed):
    """The docstring's claims on random wobbly responses with their exact speeds (at most one turning point an
    interval: the grid resolves them), checked on the cubic Hermite sampled 2000 times finer: inside the band
    after the settling time, on its edge there, and the overshoot its true peak."""
    rng = np.random.default_rng(seed)
    dt, n = rng.uniform(0.02, 0.5), int(rng.integers(40, 200))
    t = dt * np.arange(n)
    decay, omega, amplitude = rng.uniform(0.05, 0.5), rng.uniform(0.1, 2.0), rng.uniform(0.0, 0.8)
    envelope, wave = np.exp(-decay * t), 1 - amplitude * np.sin(omega * t)
    z = 1.0 - envelope * wave
    w = envelope * (decay * wave + amplitude * omega * np.cos(omega * t))
    band = rng.uniform(0.01, 0.1)
    metrics = rl.step_metrics(response_from(t, z, w=w), band=band)
    s = np.linspace(0.0, 1.0, 2001)[None, :]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, 3 * s**2 - 2 * s**3, s**3 - s**2
    fine_t = (t[:-1, None] + s * dt).ravel()
    fine = (h00 * z[:-1, None] + h10 * dt * w[:-1, None] + h01 * z[1:, None] + h11 * dt * w[1:, None]).ravel()
    if fine.max() < 0.9 or z.max() < 0.9:
        return
    assert metrics.overshoot_pct == pytest.approx(max(0.0, 100 * (fine.max() - 1.0)), abs=1e-4)
    if math.isnan(metrics.settling_time):
        assert abs(z[-1] - 1.0) >= band
    else:
        after = fine_t > metrics.settling_time + 1e-9
        assert np.all(np.abs(fine[after] - 1.0) < band)
        assert np.any(np.abs(fine[fine_t < metrics.settling_time + 0.01 * dt] - 1.0) >= band * (1 - 1e-6))


@pytest.mark.parametrize("hold, error, match", [(-1.0, ValueError, r"hold must be a finite number in \[0, 70\) \[s\]"),
                                                 (70.0, ValueError, r"in \[0, 70\)"), (1e300, ValueError, "hold"),
                                                 (math.nan, ValueError, "hold"), ("1", TypeError, "hold")])
def test_bad_hold(hold, error, match):
    response, _, _ = critically_damped(0.1, 70.0)
    with pytest.raises(error, match=match):
        rl.step_metrics(response, hold=hold)


@pytest.mark.parametrize("band", [0.0, 1.0, -0.1, math.nan])
def test_bad_band(band):
    t = np.linspace(0, 10, 11)
    with pytest.raises(ValueError, match="band must be"):
        rl.step_metrics(response_from(t, 1 - np.exp(-t)), band=band)


def test_zero_step_rejected():
    t = np.linspace(0, 10, 11)
    with pytest.raises(ValueError, match="step size"):
        rl.step_metrics(response_from(t, np.zeros_like(t)), target=0.0)


@pytest.mark.parametrize("lam", [0.05, 0.1, 0.5])
def test_analytic_settling_time_matches_simulation(lam):
    response = rl.simulate(rl.NEROV, rl.Controller(rl.NEROV, lam), rl.step(0.1), 15.0 / lam, dt=0.005 / lam)
    assert response.u_cmd.max() < rl.NEROV.thrust_max
    assert rl.critically_damped_settling_time(lam) == pytest.approx(rl.step_metrics(response).settling_time,
                                                                    abs=0.006 / lam)


def test_reach_time_is_the_first_sample_past_the_fraction_of_the_step():
    # 1 - (1 + lam t) exp(-lam t) >= 0.98 from the first grid sample past the analytic 2 % time on.
    response, _, t_in = critically_damped(0.1, 100.0)
    assert rl.metrics.reach_time(response, 0.98) == pytest.approx(t_in)
    assert math.isnan(rl.metrics.reach_time(response, 1.5))


def test_reach_time_of_a_step_upwards():
    # From 6 m up to 1 m (a step of -5 m): half way at (1 + x) exp(-x) = 1/2, x = lam t.
    lam, dt = 0.2, 0.01
    t = dt * np.arange(5001)
    response = response_from(t, 6.0 - 5.0 * (1.0 - (1.0 + lam * t) * np.exp(-lam * t)), r=np.ones_like(t))
    half = brentq(lambda x: (1 + x) * math.exp(-x) - 0.5, 0.1, 10.0) / lam
    assert rl.metrics.reach_time(response, 0.5) == pytest.approx(dt * math.ceil(half / dt))
    for fraction in (0.0, 2.5, 1e300):
        with pytest.raises(ValueError, match=r"fraction must be a finite number in \(0, 2\]"):
            rl.metrics.reach_time(response, fraction)


def test_rms_deviation_of_an_offset_and_of_a_sine():
    t = 0.01 * np.arange(4000)  # 40 s: 8 whole periods of 5 s
    base = response_from(t, 1.0 - np.exp(-t))
    assert rl.metrics.rms_deviation(response_from(t, base.z - 0.3), base) == pytest.approx(0.3, rel=1e-12)
    wobble = response_from(t, base.z + 0.2 * np.sin(2 * np.pi * t / 5.0))
    assert rl.metrics.rms_deviation(wobble, base) == pytest.approx(0.2 / math.sqrt(2), rel=1e-12)
    with pytest.raises(ValueError, match="baseline must be sampled at the response's times"):
        rl.metrics.rms_deviation(wobble, response_from(t[:-1], base.z[:-1]))
    with pytest.raises(TypeError, match="baseline must be a Response"):
        rl.metrics.rms_deviation(wobble, base.z)


def dense_run(plant, controller, reference, t_final, dt=0.05, with_breaks=False):
    """The closed loop written out from its law and solved by DOP853 at rtol 1e-12 between the reference's breaks:
    a `Response` sampled every `dt` (and, `with_breaks`, at the breaks) with z'' from the ODE just after and just
    before each sample, and the dense solution (a function of t giving z, w) for the true peaks."""
    law, m, c, u_max = controller.law, plant.mass, plant.drag, plant.thrust_max

    def derivatives(t, y, at=None):
        z, w, integral = y
        tau = t if at is None else at
        r, rd, rdd = (float(f(tau)) for f in (reference, reference.rate, reference.acceleration))
        u_cmd = (law.constant + law.c_hat * w * abs(w) + law.m_hat * rdd + law.k_error * (r - z)
                 + law.k_speed * (rd - w) + law.k_integral * integral)
        u = min(max(u_cmd, -u_max), u_max)
        return np.array([w, (u - c * w * abs(w)) / m, (r - z) + law.k_antiwindup * (u - u_cmd)]), u_cmd

    edges = [0.0, *(b for b in reference.breaks if 0.0 < b < t_final), t_final]
    pieces, y = [], np.zeros(3)
    for start, stop in zip(edges[:-1], edges[1:]):
        inner = (np.nextafter(start, stop), np.nextafter(stop, start))   # the reference of this arc only
        sol = solve_ivp(lambda t, y: derivatives(t, y, at=min(max(t, inner[0]), inner[1]))[0], (start, stop), y,
                        method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
        pieces.append((start, stop, sol.sol))
        y = sol.y[:, -1]

    def state(t):
        t = np.atleast_1d(t)
        out = np.empty((3, t.size))
        for start, stop, sol in pieces:
            mask = (t >= start) & (t <= stop)
            out[:, mask] = sol(t[mask])
        return out

    t = np.union1d(dt * np.arange(math.floor(t_final / dt * (1 + 1e-12)) + 1), [t_final])
    if with_breaks:
        t = np.union1d(t, edges)
    z, w, integral = state(t)
    after, before, u_cmd = (np.empty_like(t) for _ in range(3))
    for k, tk in enumerate(t):
        yk = np.array([z[k], w[k], integral[k]])
        d_after, u_cmd[k] = derivatives(tk, yk)
        d_before, _ = derivatives(tk, yk, at=np.nextafter(tk, -np.inf) if tk > 0 else tk)
        after[k], before[k] = d_after[1], d_before[1]
    response = rl.Response(t=t, z=z, w=w, u=np.clip(u_cmd, -u_max, u_max), u_cmd=u_cmd, r=reference(t),
                           z_measured=z, integral=integral, vehicle=plant, reference=reference,
                           acceleration_after=after, acceleration_before=before)
    return response, state


def test_the_rrc_robust_design_breaks_its_speed_limit_between_samples():
    """RRC's robust 2-DOF design (margins 0.48, 0.06, lam 1) on the plant of mass x0.8 and drag x0.7: the dense
    solution peaks at 1.0045 x the speed limit at t = 1.221 s, between samples that read below it. The peak is at
    the move's first break (the end of its acceleration arc), where z'' jumps: the measure sees it when the
    break is a sample; inside an interval no cubic follows the kink, and the measure reads the interval's ends."""
    from rovlib import twodof

    design = twodof.two_dof_design(rl.RRC, 8.0, thrust_margin=0.48, speed_margin=0.06, lam=1.0, robust=True)
    plant = rl.mismatched_plant(rl.RRC, 0.8, 0.7)
    fine = np.arange(0.0, design.t_final, 1e-4)
    on_grid, state = dense_run(plant, design.controller, design.reference, design.t_final)
    speeds = np.abs(state(fine)[1])
    true_peak = float(speeds.max())
    assert true_peak / plant.speed_max == pytest.approx(1.0045, abs=2e-4)
    assert float(fine[np.argmax(speeds)]) == pytest.approx(design.move.accelerate_time, abs=2e-4)
    assert np.max(np.abs(on_grid.w)) < plant.speed_max       # the 0.05 s samples miss it
    assert rl.step_metrics(on_grid).peak_speed == np.max(np.abs(on_grid.w))   # a break inside: its ends only
    response, _ = dense_run(plant, design.controller, design.reference, design.t_final, with_breaks=True)
    metrics = rl.step_metrics(response)
    assert metrics.peak_speed == pytest.approx(true_peak, rel=1e-6)
    assert metrics.speed_limit_exceeded
    (violation,) = [v for v in rl.PAPER_SPECIFICATION.violations(metrics) if v.clause is rl.Clause.SPEED]
    assert violation.value == metrics.peak_speed and violation.limit == plant.speed_max
    assert violation.message.startswith("speed")
    # without the accelerations (a response built by hand) the speed is read at the samples
    bare = dataclasses.replace(on_grid, acceleration_after=None, acceleration_before=None)
    assert rl.step_metrics(bare).peak_speed == np.max(np.abs(on_grid.w))


@pytest.mark.parametrize("plant, controller", [
    (rl.SIRI, rl.Controller(rl.SIRI, 0.3, rl.PID(2.0, 0.5, 0.0))),
    (rl.mismatched_plant(rl.RRC, 1.2, 0.7), rl.Controller(rl.RRC, 0.5, rl.PID(1.0, 0.2, 0.5))),
    (rl.NEROV, rl.Controller(rl.NEROV, 0.5, rl.PID(20.0, 5.0, 0.0), anti_windup=True)),
])
def test_peaks_are_those_of_the_dense_solution(plant, controller):
    """Overshoot and peak speed of steps sampled at 0.05 s against the DOP853 solution maximised on 1e-4 s (to
    1e-5 of the speed: across a saturation switch, a kink of z'', the speed is read at the interval's ends)."""
    response, state = dense_run(plant, controller, rl.step(8.0), 60.0)
    fine = np.arange(0.0, 60.0, 1e-4)
    z, w, _ = state(fine)
    metrics = rl.step_metrics(response)
    assert metrics.overshoot_pct == pytest.approx(max(0.0, 100 * (z.max() - 8.0) / 8.0), abs=1e-6)
    assert metrics.peak_speed == pytest.approx(np.abs(w).max(), rel=1e-5)
    if z.max() > 8.0:
        assert metrics.overshoot_pct > 100 * (response.z.max() - 8.0) / 8.0 + 1e-6   # above the samples' peak


def test_peak_speed_at_a_break_of_the_reference_matches_a_dense_solve_ivp():
    """The robust 2-DOF move of RRC on its lightest, least-draggy plant peaks in speed exactly where the move stops
    accelerating (a break: z'' jumps there). The response holds a sample at each break, so the measure follows the
    speed up to it; the oracle is a tight DOP853 run, restarted at each break and read on a 20 001-point grid."""
    vehicle = rl.RRC
    controller = rl.twodof.two_dof_controller(vehicle, 1.0)
    plants = rl.twodof.mismatched_plants(vehicle)
    move = rl.twodof.shaped_move(vehicle, 8.0, 0.45, 0.05, plants=plants)
    reference, plant, t_final = move.as_reference(), plants[0], move.duration + 20.0
    run = rl.simulate(plant, controller, reference, t_final)
    inside = [b for b in reference.breaks if 0.0 < b < t_final]
    assert all(np.min(np.abs(run.t - b)) == 0.0 for b in inside)
    law, state, peak = controller.law, np.zeros(3), 0.0
    for start, stop in zip([0.0, *inside], [*inside, t_final]):
        def rhs(t, y):
            z, w, integral = y
            u_cmd = law.thrust_command(z, w, integral, float(reference(t)), float(reference.rate(t)),
                                       float(reference.acceleration(t)))
            u = min(max(u_cmd, -plant.thrust_max), plant.thrust_max)
            return [w, (u - plant.drag * w * abs(w)) / plant.mass,
                    float(reference(t)) - z + law.k_antiwindup * (u - u_cmd)]
        sol = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
        peak = max(peak, float(np.max(np.abs(sol.sol(np.linspace(start, stop, 20001))[1]))))
        state = sol.y[:, -1]
    measured = rl.step_metrics(run).peak_speed
    assert measured == pytest.approx(peak, rel=1e-7)
    assert peak > vehicle.speed_max            # this move breaks the limit, by a margin the samples alone miss
    samples = float(np.max(np.abs(run.w[np.isin(run.t, inside, invert=True)])))
    assert samples < peak * (1 - 1e-4)


def _terminal_speed(plant):
    """The speed [m/s] at which full thrust balances the drag: ``u_max = c w**2``."""
    return math.sqrt(plant.thrust_max / plant.drag)


@pytest.mark.parametrize("plant, controller, depth, t_final", [
    (rl.NEROV, rl.Controller(rl.NEROV, 0.5, rl.PID(60.0, 12.0, 100.0), anti_windup=True), 20.0, 120.0),
    (rl.NEROV, rl.Controller(rl.NEROV, 0.5, rl.PID(60.0, 12.0, 100.0), anti_windup=False), 20.0, 120.0),
    (rl.RRC, rl.Controller(rl.RRC, 0.1, rl.lqr(rl.RRC, 0.1, [50.0, 1e-4, 2e-3], 5e-6)), 10.7, 60.0),
])
def test_peak_speed_of_a_run_that_leaves_saturation_at_terminal_speed(plant, controller, depth, t_final):
    """Settings of the static labs (0.2 s grid) that dive at full thrust, reach the terminal speed and leave
    saturation there. From rest with ``|u| <= u_max`` the speed never exceeds ``sqrt(u_max / c)`` (beyond it z''
    < 0), and the dense DOP853 solution (rtol 1e-12) peaks within 1e-10 of it. The interval where the thrust
    leaves saturation holds a kink of z'' that no cubic follows: refined, it read up to 0.5 % above the terminal
    speed here, whether it did hanging on the sign of a 1e-12 residual of the acceleration. Read at its ends,
    `step_metrics` and `simulate_batch` agree with the dense solution to the integrators' accuracy."""
    run = rl.simulate(plant, controller, depth, t_final, dt=0.2)
    _, state = dense_run(plant, controller, rl.step(depth), t_final, dt=0.2)
    coarse = np.arange(0.0, t_final, 1e-3)
    at = coarse[np.argmax(np.abs(state(coarse)[1]))]
    true_peak = float(np.max(np.abs(state(np.linspace(at - 2e-3, at + 2e-3, 4001))[1])))
    terminal = _terminal_speed(plant)
    assert true_peak == pytest.approx(terminal, rel=1e-9)
    metrics = rl.step_metrics(run)
    assert metrics.saturated_fraction > 0.3
    assert metrics.peak_speed == pytest.approx(true_peak, rel=1e-8)
    assert metrics.peak_speed <= terminal * (1 + 1e-9)
    batch = rl.simulate_batch([plant], [controller], rl.step(depth), t_final, dt=0.2).metrics()
    assert batch.peak_speed[0] == pytest.approx(true_peak, rel=1e-8)


def test_the_speed_is_still_refined_between_samples_on_an_unsaturated_run():
    """The FLC on its own plant is the critically damped loop: after a step of size D the speed is
    ``D lam**2 t exp(-lam t)``, peaking at ``D lam / e`` at ``t = 1/lam`` = 3.33 s, between the 0.25 s samples,
    which fall 3e-4 short. The thrust never saturates, so every interval is refined: the measure finds the peak
    to the cubic's fourth-order error (2e-7 here; 1e-6 with the batch's RK4 step)."""
    lam, depth, dt = 0.3, 1.0, 0.25
    controller = rl.Controller(rl.SIRI, lam)
    run = rl.simulate(rl.SIRI, controller, depth, 30.0, dt=dt)
    peak = depth * lam / math.e
    assert np.max(np.abs(run.u_cmd)) < rl.SIRI.thrust_max
    assert np.max(np.abs(run.w)) < peak * (1 - 2e-4)
    assert rl.step_metrics(run).peak_speed == pytest.approx(peak, rel=2e-6)
    batch = rl.simulate_batch([rl.SIRI], [controller], rl.step(depth), 30.0, dt=dt).metrics()
    assert batch.saturated_fraction[0] == 0.0
    assert batch.peak_speed[0] == pytest.approx(peak, rel=2e-6)
