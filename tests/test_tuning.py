"""Tuning by simulation: the chosen design is feasible, nothing faster in the scan is, and the book's designs hold
in an independent simulation."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib.tuning import fastest_feasible

LAM = 0.1
SHAPE = np.array([1.0, 1.05, 5e-4])  # a near-double pole and a very slow integral pole: little overshoot, small tail


def test_fastest_feasible_pole_scale_is_feasible_and_fastest():
    scales = np.linspace(0.05, 0.3, 11)
    tuning = fastest_feasible(rl.SIRI, LAM, lambda s: rl.pole_placement(rl.SIRI, LAM, -s * SHAPE), scales)
    best = tuning.best
    assert best is not None, "the scan must contain a feasible design"
    assert best.feasible
    # Independent check: simulate the chosen design again, on a finer grid, and measure it.
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM, best.outer), rl.step(8.0), 300.0, dt=0.01)
    metrics = rl.step_metrics(response)
    assert metrics.overshoot_pct <= 1.0 and not metrics.speed_limit_exceeded
    assert abs(metrics.steady_state_error) <= 0.01
    assert np.all(np.abs(response.u_cmd) <= rl.SIRI.thrust_max)
    assert metrics.settling_time == pytest.approx(best.metrics.settling_time, abs=0.05)
    faster = tuning.settling_times < best.metrics.settling_time
    assert not np.any(tuning.feasible & faster)
    assert np.any(~tuning.feasible), "the scan must also reach infeasible (too fast) designs"


def test_speed_limit_binds_for_rrc():
    # The FLC alone peaks at 8 lam / e = 0.29 m/s > 0.2 m/s: fast pole scales break the limit, slow ones do not.
    scales = np.linspace(0.04, 0.3, 14)
    tuning = fastest_feasible(rl.RRC, LAM, lambda s: rl.pole_placement(rl.RRC, LAM, -s * SHAPE), scales)
    limited = [c for c in tuning.candidates if c.metrics.speed_limit_exceeded]
    assert limited, "fast pole scales must break RRC's speed limit"
    for candidate in limited:
        assert not candidate.feasible and rl.Clause.SPEED in [v.clause for v in candidate.violations]
    assert tuning.best is not None, "a slow enough pole scale must be feasible"
    assert tuning.best.metrics.peak_speed <= rl.RRC.speed_max
    assert tuning.best.parameter < min(c.parameter for c in limited)


def test_family_errors_become_infeasible_candidates():
    tuning = fastest_feasible(rl.SIRI, LAM, lambda s: rl.pole_placement(rl.SIRI, LAM, [s, -1, -2]), [0.5, -0.5])
    assert not tuning.candidates[0].feasible and "negative real part" in tuning.candidates[0].error
    assert tuning.candidates[0].violations == ()
    assert tuning.candidates[1].metrics is not None


def test_a_family_may_return_whole_controllers():
    tuning = fastest_feasible(rl.SIRI, LAM, lambda lam: rl.Controller(rl.SIRI, lam), [0.05, 0.1])
    # The FLC alone is critically damped: t_s = 5.83 / lam, so the larger gain wins.
    assert tuning.best.controller.lam == 0.1
    assert tuning.best.metrics.settling_time == pytest.approx(rl.critically_damped_settling_time(0.1), abs=0.05)


def tight_simulation(vehicle, controller, depth=8.0, t_final=300.0):
    """The closed loop from the law's definition, DOP853 at rtol 1e-11, on a 0.01 s grid."""
    law = controller.law

    def rhs(t, y):
        z, w, integral = y
        u_cmd = law.c_hat * w * abs(w) + law.k_error * (depth - z) - law.k_speed * w + law.k_integral * integral
        u = min(max(u_cmd, -vehicle.thrust_max), vehicle.thrust_max)
        return [w, (u - vehicle.drag * w * abs(w)) / vehicle.mass, depth - z], u_cmd

    t = np.linspace(0.0, t_final, 30001)
    sol = solve_ivp(lambda t, y: rhs(t, y)[0], (0.0, t_final), [0.0, 0.0, 0.0], method="DOP853", rtol=1e-11,
                    atol=1e-11, t_eval=t, max_step=0.05)
    z, w, integral = sol.y
    u_cmd = np.array([rhs(ti, yi)[1] for ti, yi in zip(t, sol.y.T)])
    return t, z, w, u_cmd


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_book_designs_meet_the_specification_in_an_independent_simulation(vehicle):
    designs = rl.book_designs(vehicle)
    assert set(designs) == {"FLC", "PID", "PP", "LQR"}
    tunings = rl.book_tunings(vehicle)
    for name, controller in designs.items():
        t, z, w, u_cmd = tight_simulation(vehicle, controller)
        overshoot = 100.0 * max(0.0, z.max() - 8.0) / 8.0
        outside = np.abs(z - 8.0) > 0.02 * 8.0
        settling = t[np.nonzero(outside)[0][-1] + 1]
        assert overshoot <= 1.0, name
        assert np.abs(w).max() <= vehicle.speed_max, name
        assert np.abs(u_cmd).max() <= vehicle.thrust_max, name
        assert abs(8.0 - z[-1]) <= 0.01, name
        assert settling == pytest.approx(tunings[name].best.metrics.settling_time, abs=0.06), name
        faster = [c for c in tunings[name].candidates
                  if c.metrics is not None and c.metrics.settling_time < tunings[name].best.metrics.settling_time]
        assert all(not c.feasible for c in faster), name
    again = rl.book_designs(vehicle)
    assert again is not designs and all(again[k] is designs[k] for k in designs)   # built once
    # the stored picks are what the search picks today (book_designs builds them without searching)
    for name, tuning in tunings.items():
        searched = tuning.best.controller
        assert (designs[name].lam, designs[name].law) == (searched.lam, searched.law), name
    shapes = rl.tuning._book_shapes(vehicle, LAM)
    for name, (shape, index) in rl.tuning.BOOK_PICKS[vehicle.name].items():
        assert tunings[name].label == shapes[name][shape][0], name
        assert tunings[name].best.parameter == shapes[name][shape][2][index], name


def test_book_designs_search_for_a_vehicle_or_gain_without_stored_picks():
    designs = rl.book_designs(rl.SIRI, 0.12)
    assert all(designs[k].lam == 0.12 for k in ("PID", "PP", "LQR"))
    assert all(designs[k] is t.best.controller for k, t in rl.book_tunings(rl.SIRI, 0.12).items())


def test_book_designs_are_outer_loops_at_lam_and_the_flc_scan():
    designs = rl.book_designs(rl.RRC)
    assert designs["FLC"].outer is None
    assert all(designs[k].lam == LAM and designs[k].outer is not None for k in ("PID", "PP", "LQR"))
    # The FLC alone on RRC is speed-limited: its fastest feasible gain is below e * 0.2 / 8 = 0.068 1/s.
    assert designs["FLC"].lam <= np.e * rl.RRC.speed_max / 8.0


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_speed_bound_is_where_the_critically_damped_step_peaks_at_the_limit(vehicle):
    # The FLC alone with lam = s is exactly the critically damped pair at -s: simulated on the nonlinear plant,
    # unsaturated (ten times the thrust, which the speed bound does not read), its peak speed at the speed bound
    # is the speed limit.
    strong = rl.Vehicle("strong", vehicle.mass, vehicle.drag, 10 * vehicle.thrust_max, vehicle.speed_max)
    bound = rl.tuning.pole_scale_bounds(strong, depth=8.0).speed
    assert bound == rl.tuning.pole_scale_bounds(vehicle, depth=8.0).speed
    run = rl.simulate(strong, rl.Controller(strong, bound), 8.0, 10.0 / bound, dt=0.01)
    assert np.max(np.abs(run.u_cmd)) < strong.thrust_max
    assert np.max(np.abs(run.w)) == pytest.approx(vehicle.speed_max, rel=1e-5)


@pytest.mark.parametrize("pair", [(1.0, 1.05), (0.8, 1.5)])
@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_thrust_bound_is_where_the_first_command_reaches_the_limit(vehicle, pair):
    # The pole-placement controller's own command at t = 0, with a negligible integral pole (eps = 1e-7).
    s = rl.tuning.pole_scale_bounds(vehicle, depth=8.0, pair=pair).thrust
    outer = rl.pole_placement(vehicle, LAM, [-s * pair[0], -s * pair[1], -1e-7 * s])
    command = rl.Controller(vehicle, LAM, outer).thrust_command(0.0, 0.0, 0.0, 8.0)
    assert command == pytest.approx(vehicle.thrust_max, rel=1e-6)


@pytest.mark.parametrize("kwargs, match", [({"depth": 0.0}, "depth must be"), ({"pair": (1.0, 0.0)}, "pair"),
                                           ({"pair": (1.0, 2.0, 3.0)}, "pair")])
def test_bad_bound_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rl.tuning.pole_scale_bounds(rl.SIRI, **kwargs)
