"""simulate_batch against rl.simulate, a tight solve_ivp closed loop and the analytic FLC response."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import rovlib as rl
from rovlib.batch import MAX_STORED_SAMPLES, simulate_batch

LAM = 0.1
DEPTH = 8.0
T_FINAL = 200.0


def scaled(vehicle, mass=1.0, drag=1.0, thrust=1.0, name="plant"):
    return rl.Vehicle(name, vehicle.mass * mass, vehicle.drag * drag, vehicle.thrust_max * thrust,
                      vehicle.speed_max)


def cases():
    """(plant, controller, disturbance): nominal, mismatched, saturated, disturbed, anti-windup, stiff."""
    siri, rrc, nerov = rl.SIRI, rl.RRC, rl.NEROV
    pid = rl.PID(kp=0.6, ki=0.05, kd=1.0)
    pp = rl.pole_placement(siri, LAM, [-0.2, -0.25, -0.3])
    lqr = rl.lqr(rrc, LAM, np.diag([10.0, 1.0, 1.0]), 1.0)
    return [
        (siri, rl.Controller(siri, LAM), 0.0),
        (scaled(siri, 1.4, 0.5), rl.Controller(siri, LAM, pid), 0.0),
        (scaled(siri, 0.6, 1.5), rl.Controller(siri, LAM, pp), 0.5 * rl.KGF),
        (scaled(rrc, 0.8, 1.3), rl.Controller(rrc, LAM, lqr), -0.3 * rl.KGF),
        (nerov, rl.Controller(nerov, 0.3, pid), 0.0),                          # thrust saturates
        (scaled(nerov, 1.2, 0.7, 0.5), rl.Controller(nerov, 0.3, pid, anti_windup=True), 0.2 * rl.KGF),
        (siri, rl.Controller(siri, LAM, rl.pole_placement(siri, LAM, [-0.625, -0.675, -38.2])), 0.0),
        (scaled(rrc, 1.1, 0.9), rl.OpenLoop(5.0), 0.0),
    ]


@pytest.fixture(scope="module")
def batch():
    plants, controllers, forces = zip(*cases())
    return simulate_batch(list(plants), list(controllers), rl.step(DEPTH), T_FINAL, disturbance=list(forces))


@pytest.mark.parametrize("index", range(len(cases())))
def test_batch_run_agrees_with_simulate(batch, index):
    plant, controller, force = cases()[index]
    single = rl.simulate(plant, controller, rl.step(DEPTH), T_FINAL, disturbance=force)
    every = int(round(batch.dt / 0.05))
    np.testing.assert_allclose(single.t[::every], batch.t, atol=1e-9)
    assert np.max(np.abs(single.z[::every] - batch.z[index])) < 1e-3
    np.testing.assert_allclose(batch.u[index], single.u[::every], atol=1e-2 * plant.thrust_max)
    expected, got = rl.step_metrics(single), batch.metrics()[index]
    # one measuring code: the band crossing of the continuous depth, whatever the grid (0.05 s against 0.1 s)
    if math.isnan(expected.settling_time):
        assert math.isnan(got.settling_time)
    else:
        assert got.settling_time == pytest.approx(expected.settling_time, abs=0.01)
    assert got.overshoot_pct == pytest.approx(expected.overshoot_pct, abs=0.05)
    # Both refine the peak speed between samples by a cubic through the samples' accelerations, but not across a
    # saturation switch (a kink of z''), where both read the interval's ends: the 0.1 s and 0.05 s grids agree to
    # 3e-6 of the speed here.
    assert got.peak_speed == pytest.approx(expected.peak_speed, rel=1e-5)
    assert got.peak_thrust == pytest.approx(expected.peak_thrust, abs=0.01 * plant.thrust_max)
    assert got.saturated_fraction == pytest.approx(expected.saturated_fraction, abs=0.005)
    assert got.speed_limit_exceeded == expected.speed_limit_exceeded
    assert got.steady_state_error == pytest.approx(expected.steady_state_error, abs=1e-3)


def test_saturated_and_stiff_cases_are_exercised(batch):
    metrics = batch.metrics()
    assert metrics.saturated_fraction[4] > 0.05 and metrics.saturated_fraction[5] > 0.02
    assert batch.step < batch.dt  # the -38.2 1/s pole forces smaller steps


def closed_loop(plant, law, depth, force):
    """The loop written out from the contract's law: u_cmd = constant + c_hat w|w| + k_error e - k_speed w + ..."""
    def rhs(t, y):
        z, w, integral = y
        u_cmd = (law.constant + law.c_hat * w * abs(w) + law.k_error * (depth - z) - law.k_speed * w
                 + law.k_integral * integral)
        u = min(max(u_cmd, -plant.thrust_max), plant.thrust_max)
        return [w, (u - plant.drag * w * abs(w) - force) / plant.mass,
                depth - z + law.k_antiwindup * (u - u_cmd)]
    return rhs


@pytest.mark.parametrize("index", [1, 3, 5])
def test_batch_depth_matches_tight_solve_ivp(batch, index):
    plant, controller, force = cases()[index]
    sol = solve_ivp(closed_loop(plant, controller.law, DEPTH, force), (0.0, T_FINAL), [0.0, 0.0, 0.0],
                    method="DOP853", rtol=1e-12, atol=1e-12, t_eval=batch.t, max_step=0.05)
    assert np.max(np.abs(sol.y[0] - batch.z[index])) < 1e-4
    assert np.max(np.abs(sol.y[1] - batch.w[index])) < 1e-4


@pytest.mark.parametrize("index", [1, 2, 4, 5])
def test_saturating_run_alone_at_the_default_step_matches_tight_solve_ivp(index):
    # In the shared batch the stiff case makes every step 0.011 s; alone, each saturating case takes the default 0.1 s
    # step, where RK4 loses its order at every switch in or out of saturation (case 1 saturates for 79 % of its run).
    plant, controller, force = cases()[index]
    runs = simulate_batch([plant], [controller], rl.step(DEPTH), T_FINAL, disturbance=force)
    assert runs.step == runs.dt == 0.1 and runs.metrics().saturated_fraction[0] > 0
    sol = solve_ivp(closed_loop(plant, controller.law, DEPTH, force), (0.0, T_FINAL), [0.0, 0.0, 0.0],
                    method="DOP853", rtol=1e-12, atol=1e-12, t_eval=runs.t, max_step=0.05)
    assert np.max(np.abs(sol.y[0] - runs.z[0])) < 1e-3


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_unsaturated_flc_is_critically_damped_and_settles_analytically(vehicle):
    depth = 2.0
    runs = simulate_batch([vehicle], [rl.Controller(vehicle, LAM)], rl.step(depth), 150.0)
    t = runs.t
    np.testing.assert_allclose(runs.z[0], depth * (1 - (1 + LAM * t) * np.exp(-LAM * t)), atol=1e-6)
    assert runs.metrics().settling_time[0] == pytest.approx(rl.critically_damped_settling_time(LAM), abs=1e-3)
    assert runs.metrics().overshoot_pct[0] == pytest.approx(0.0, abs=1e-6)
    assert runs.metrics().peak_speed[0] == pytest.approx(depth * LAM / math.e, abs=1e-5)


@pytest.mark.parametrize("margin", [-0.05, 0.05])
def test_batch_settled_means_inside_the_band_for_more_than_hold(margin):
    # The unsaturated FLC step enters the 2 % band once, at the analytic x / lam, (1 + x) exp(-x) = 0.02, and
    # stays: over a 70 s run it has settled iff 70 - x / lam > hold, as in rl.step_metrics.
    settling = brentq(lambda x: (1 + x) * math.exp(-x) - 0.02, 1.0, 20.0) / LAM
    hold = 70.0 - settling + margin
    runs = simulate_batch([rl.SIRI], [rl.Controller(rl.SIRI, LAM)], rl.step(2.0), 70.0, hold=hold)
    one = runs.metrics()[0]
    assert one.hold == hold
    assert math.isnan(one.settling_time) if margin > 0 else one.settling_time == pytest.approx(settling, abs=1e-3)
    clauses = [v.clause for v in rl.Specification(hold=hold).violations(one)]
    assert (rl.Clause.SETTLING in clauses) == (margin > 0)


def test_staircase_reference_restarts_at_its_break():
    plant, controller = scaled(rl.SIRI, 1.2, 0.8), rl.Controller(rl.SIRI, LAM, rl.PID(0.6, 0.05, 1.0))
    reference = rl.staircase([(0.0, 4.0), (100.0, 7.0)])
    runs = simulate_batch([plant], [controller], reference, 200.0)
    single = rl.simulate(plant, controller, reference, 200.0)
    assert np.max(np.abs(single.z[::2] - runs.z[0])) < 1e-6


def test_output_dt_thins_the_trajectories_not_the_metrics(batch):
    plants, controllers, forces = zip(*cases())
    coarse = simulate_batch(list(plants), list(controllers), DEPTH, T_FINAL, disturbance=list(forces),
                            output_dt=2.0)
    assert coarse.z.shape == (len(plants), 101)
    np.testing.assert_array_equal(coarse.z, batch.z[:, ::20])
    np.testing.assert_array_equal(coarse.metrics().settling_time, batch.metrics().settling_time)


def test_metrics_index_gives_step_metrics(batch):
    one = batch.metrics()[0]
    assert isinstance(one, rl.StepMetrics)
    assert one.step_size == DEPTH and one.band == 0.02


def test_rejects_bad_input():
    siri, flc = rl.SIRI, rl.Controller(rl.SIRI, LAM)
    with pytest.raises(ValueError, match="equal lengths"):
        simulate_batch([siri, siri], [flc], DEPTH, 10.0)
    with pytest.raises(TypeError, match="plants"):
        simulate_batch(siri, [flc], DEPTH, 10.0)
    with pytest.raises(TypeError, match=r"plants\[1\]"):
        simulate_batch([siri, "RRC"], [flc, flc], DEPTH, 10.0)
    with pytest.raises(TypeError, match=r"controllers\[0\]"):
        simulate_batch([siri], [rl.PID(1.0)], DEPTH, 10.0)
    with pytest.raises(ValueError, match="empty"):
        simulate_batch([], [], DEPTH, 10.0)
    with pytest.raises(ValueError, match="t_final"):
        simulate_batch([siri], [flc], DEPTH, 10.03)
    with pytest.raises(ValueError, match="dt"):
        simulate_batch([siri], [flc], DEPTH, 10.0, dt=-0.1)
    with pytest.raises(ValueError, match="output_dt"):
        simulate_batch([siri], [flc], DEPTH, 10.0, output_dt=0.15)
    with pytest.raises(ValueError, match="band"):
        simulate_batch([siri], [flc], DEPTH, 10.0, band=1.5)
    with pytest.raises(ValueError, match=r"hold must be a finite number in \[0, 10\) \[s\]"):
        simulate_batch([siri], [flc], DEPTH, 10.0, hold=-1.0)
    with pytest.raises(ValueError, match="disturbance"):
        simulate_batch([siri, siri], [flc, flc], DEPTH, 10.0, disturbance=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="break"):
        simulate_batch([siri], [flc], rl.staircase([(0.0, 2.0), (5.03, 3.0)]), 10.0)
    with pytest.raises(ValueError, match="step size"):
        simulate_batch([siri], [flc], 0.0, 10.0)


def test_memory_cap_names_output_dt():
    n = MAX_STORED_SAMPLES // 2001 + 1
    with pytest.raises(ValueError, match="output_dt"):
        simulate_batch([rl.SIRI] * n, [rl.Controller(rl.SIRI, LAM)] * n, DEPTH, T_FINAL)


@pytest.mark.parametrize("kwargs, match", [
    ({"t_final": 1e12, "output_dt": 1e12}, "t_final / dt: this run needs 1e\\+13 time samples"),
    ({"t_final": 10.0, "dt": 1e-9}, "t_final / dt: this run needs 1e\\+10 time samples.*raise dt"),
])
def test_grids_too_large_are_refused_before_any_work(kwargs, match):
    with pytest.raises(ValueError, match=match):
        simulate_batch([rl.SIRI], [rl.Controller(rl.SIRI, LAM)], DEPTH, **kwargs)


def test_a_pole_that_needs_too_many_substeps_is_refused_with_what_to_change():
    stiff = rl.Controller(rl.SIRI, LAM, rl.PID(1e12))
    with pytest.raises(ValueError, match=r"controllers\[1\]: its fastest pole.*RK4 steps per dt.*lower its gains"):
        simulate_batch([rl.SIRI, rl.SIRI], [rl.Controller(rl.SIRI, LAM), stiff], DEPTH, 200.0)


@pytest.mark.parametrize("name, value, error", [
    ("t_final", True, TypeError), ("t_final", "10", TypeError), ("dt", True, TypeError), ("dt", "0.1", TypeError),
    ("output_dt", False, TypeError), ("band", True, TypeError), ("hold", "0", TypeError),
    ("disturbance", True, TypeError), ("disturbance", "1", TypeError), ("disturbance", [True], TypeError),
    ("disturbance", [math.nan], ValueError), ("reference", True, TypeError), ("reference", "8", TypeError),
])
def test_bools_and_strings_are_not_numbers(name, value, error):
    kwargs = {"reference": DEPTH, "t_final": 10.0, name: value}
    with pytest.raises(error, match=name):
        simulate_batch([rl.SIRI], [rl.Controller(rl.SIRI, LAM)], **kwargs)


def test_batch_peaks_and_settling_are_those_of_the_continuous_response():
    """An underdamped PID step: the batch on its 0.1 s grid and a tight solve_ivp maximised on 1e-4 s agree on the
    overshoot and the peak speed (which lie between samples), and step_metrics of rl.simulate on the settling."""
    plant, controller = rl.SIRI, rl.Controller(rl.SIRI, 0.3, rl.PID(2.0, 0.5, 0.0))
    runs = simulate_batch([plant], [controller], rl.step(DEPTH), 150.0)
    fine = np.arange(0.0, 150.0, 1e-4)
    sol = solve_ivp(closed_loop(plant, controller.law, DEPTH, 0.0), (0.0, 150.0), [0.0, 0.0, 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-12, dense_output=True)
    z, w, _ = sol.sol(fine)
    got = runs.metrics()[0]
    assert got.overshoot_pct == pytest.approx(100 * (z.max() - DEPTH) / DEPTH, abs=5e-4)   # RK4 at 0.1 s
    assert got.overshoot_pct >= 100 * (runs.z[0].max() - DEPTH) / DEPTH
    assert got.peak_speed == pytest.approx(np.abs(w).max(), rel=1e-5)
    outside = np.flatnonzero(np.abs(z - DEPTH) >= 0.02 * DEPTH)
    if math.isnan(got.settling_time):
        assert abs(sol.sol(150.0)[0] - DEPTH) >= 0.02 * DEPTH
    else:
        assert got.settling_time == pytest.approx(fine[outside[-1]], abs=1e-3)   # RK4 at 0.1 s


def test_runs_split_into_threads_give_the_floats_of_one_chunk(monkeypatch):
    # With more than one thread allowed, a large batch is integrated in chunks, one thread each. A run's floats must
    # not depend on the runs it shares a chunk with: the eight cases, repeated with mass and drag spread, are run as
    # one chunk and split four ways (each chunk a different mixture of cases), with disturbances and saturation.
    import rovlib.batch

    base = cases()
    copies = 301
    spread = np.linspace(0.9, 1.1, copies)
    plants = [scaled(p, a, 2.0 - a, name="p") for p, _, _ in base for a in spread]
    controllers = [c for _, c, _ in base for _ in spread]
    disturbance = np.repeat([d for _, _, d in base], copies)
    monkeypatch.setattr(rovlib.batch, "_workers", lambda: 1)
    alone = simulate_batch(plants, controllers, DEPTH, 60.0, disturbance=disturbance)
    monkeypatch.setattr(rovlib.batch, "_workers", lambda: 4)
    monkeypatch.setattr(rovlib.batch, "_CHUNK_RUNS", 500)
    threaded = simulate_batch(plants, controllers, DEPTH, 60.0, disturbance=disturbance)  # four threads
    metrics = threaded.metrics()
    assert np.any(metrics.saturated_fraction > 0) and np.any(metrics.saturated_fraction == 0)
    for name in ("z", "w", "u"):
        np.testing.assert_array_equal(getattr(alone, name), getattr(threaded, name), err_msg=name)
    for name in ("overshoot_pct", "settling_time", "rise_time", "steady_state_error", "peak_speed",
                 "peak_thrust", "saturated_fraction", "speed_limit_exceeded"):
        np.testing.assert_array_equal(getattr(alone.metrics(), name), getattr(metrics, name), err_msg=name)
