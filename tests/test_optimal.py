"""The minimum-time move against a tight open-loop simulation, closed forms and a direct transcription."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib.optimal import direct_transcription

VEHICLES = list(rl.VEHICLES.values())
IDS = list(rl.VEHICLES)


def open_loop(vehicle, thrusts, edges, brake_model=None):
    """Integrate the heave model under a piecewise-constant thrust with DOP853 at rtol 1e-12, restarting at each
    switch; the last arc uses `brake_model`'s mass and drag if given. Returns (z, w) at every edge."""
    state, states = [0.0, 0.0], [(0.0, 0.0)]
    for index, (thrust, start, stop) in enumerate(zip(thrusts, edges[:-1], edges[1:])):
        model = brake_model if brake_model is not None and index == len(thrusts) - 1 else vehicle

        def rhs(t, y, thrust=thrust, m=model.mass, c=model.drag):
            return [y[1], (thrust - c * y[1] * abs(y[1])) / m]

        if stop > start:
            state = solve_ivp(rhs, (start, stop), state, method="DOP853", rtol=1e-12, atol=1e-13).y[:, -1]
        states.append(tuple(state))
    return np.array(states)


def bang_thrusts(move):
    a, b = move.vehicle, move.brake_model
    return [a.thrust_max, a.drag * move.peak_speed**2, -b.thrust_max]


def bang_edges(move):
    t1 = move.accelerate_time
    return [0.0, t1, t1 + move.cruise_time, move.duration]


@pytest.mark.parametrize("distance", [0.2, 2.0, 8.0, 30.0])
@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_bang_profile_simulated_open_loop_ends_at_rest_at_the_target(vehicle, distance):
    move = rl.minimum_time(vehicle, distance)
    states = open_loop(vehicle, bang_thrusts(move), bang_edges(move))
    assert abs(states[-1, 0] - distance) < 1e-6
    assert abs(states[-1, 1]) < 1e-6
    # The sampled profile is the same trajectory: compare at the arc ends.
    z, w, _ = move.sample(np.array(bang_edges(move)))
    np.testing.assert_allclose(z, states[:, 0], atol=1e-7)
    np.testing.assert_allclose(w, states[:, 1], atol=1e-7)
    assert move.peak_speed <= vehicle.speed_max * (1 + 1e-12)


@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_sampled_profile_obeys_the_heave_equation_and_the_limits(vehicle):
    move = rl.minimum_time(vehicle, 8.0)
    t = np.linspace(-1.0, move.duration + 1.0, 4001)
    z, w, u = move.sample(t)
    # m z'' + c z'|z'| = u, with z'' from central differences of the sampled speed (away from the switches).
    h = 1e-6
    accel = (move.sample(t + h)[1] - move.sample(t - h)[1]) / (2 * h)
    near_switch = np.min(np.abs(t[:, None] - np.array([0.0, *move.switch_times, move.duration])[None, :]), axis=1)
    away = near_switch > 1e-3
    residual = vehicle.mass * accel + vehicle.drag * w * np.abs(w) - u
    assert np.max(np.abs(residual[away])) < 1e-4 * vehicle.thrust_max
    assert np.max(np.abs(np.gradient(z, t)[away] - w[away])) < 1e-3
    assert np.all(np.abs(u) <= vehicle.thrust_max * (1 + 1e-12))
    assert np.all(np.abs(w) <= vehicle.speed_max * (1 + 1e-12))
    assert z[0] == 0.0 and z[-1] == 8.0 and w[0] == 0.0 and w[-1] == 0.0


def test_bang_bang_peak_speed_matches_its_closed_form():
    # Equating the two arcs' distances, -(m/2c) log(1 - x) + (m/2c) log(1 + x) = D with x = (w_p / v)**2,
    # gives x = tanh(c D / m).
    for vehicle, distance in ((rl.NEROV, 8.0), (rl.NEROV, 0.5), (rl.SIRI, 0.2), (rl.RRC, 0.05)):
        move = rl.minimum_time(vehicle, distance)
        assert move.kind == "bang-bang" and move.cruise_time == 0.0
        v = vehicle.terminal_speed
        expected = v * math.sqrt(math.tanh(vehicle.drag * distance / vehicle.mass))
        assert move.peak_speed == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("vehicle", [rl.SIRI, rl.RRC], ids=["SIRI", "RRC"])
def test_kind_changes_where_the_speed_limit_is_just_reached(vehicle):
    # Reaching speed_max = S exactly takes (m/c) atanh((S / v)**2) in total (both arcs).
    x = (vehicle.speed_max / vehicle.terminal_speed) ** 2
    boundary = vehicle.mass / vehicle.drag * math.atanh(x)
    below, above = rl.minimum_time(vehicle, boundary * (1 - 1e-6)), rl.minimum_time(vehicle, boundary * (1 + 1e-6))
    assert below.kind == "bang-bang" and above.kind == "bang-cruise-bang"
    assert below.duration == pytest.approx(above.duration, rel=1e-5)


def test_nerov_cannot_reach_its_speed_limit():
    assert rl.NEROV.terminal_speed < rl.NEROV.speed_max
    assert rl.minimum_time(rl.NEROV, 100.0).kind == "bang-bang"


@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_direct_transcription_agrees_with_the_closed_form(vehicle):
    move = rl.minimum_time(vehicle, 8.0)
    numeric = direct_transcription(vehicle, 8.0, intervals=60)
    assert numeric.success and numeric.end_error < 1e-6
    # Piecewise-constant thrust is a subset of the admissible inputs: the transcription cannot beat T_min (beyond
    # the RK4 error), and it approaches T_min to a fraction of its interval T/N.
    assert numeric.duration >= move.duration * (1 - 1e-6)
    assert numeric.duration <= move.duration * 1.01
    assert numeric.duration - move.duration < 0.6 * numeric.duration / 60
    assert np.all(np.abs(numeric.w) <= vehicle.speed_max * (1 + 1e-6))
    response = numeric.response()
    assert response.vehicle == vehicle and len(response.u) == len(response.t) == 61
    assert np.all(np.abs(response.u) <= vehicle.thrust_max * (1 + 1e-9))


def test_a_slower_profile_with_less_thrust_is_not_faster():
    # Optimality in the limits: halving the thrust or the speed limit can only lengthen the move.
    move = rl.minimum_time(rl.SIRI, 8.0)
    weaker = rl.Vehicle("weaker", rl.SIRI.mass, rl.SIRI.drag, 0.5 * rl.SIRI.thrust_max, rl.SIRI.speed_max)
    slower = rl.Vehicle("slower", rl.SIRI.mass, rl.SIRI.drag, rl.SIRI.thrust_max, 0.5 * rl.SIRI.speed_max)
    assert rl.minimum_time(weaker, 8.0).duration > move.duration
    assert rl.minimum_time(slower, 8.0).duration > move.duration


@pytest.mark.parametrize("distance", [1.0, 8.0])
def test_separate_brake_model_governs_the_braking_arc(distance):
    accelerate = rl.Vehicle("A", 1.2 * rl.SIRI.mass, 1.3 * rl.SIRI.drag, 0.9 * rl.SIRI.thrust_max, 0.45)
    brake = rl.Vehicle("B", 1.2 * rl.SIRI.mass, 0.7 * rl.SIRI.drag, 0.9 * rl.SIRI.thrust_max, 0.45)
    move = rl.minimum_time(accelerate, distance, brake_model=brake)
    states = open_loop(accelerate, bang_thrusts(move), bang_edges(move), brake_model=brake)
    assert abs(states[-1, 0] - distance) < 1e-6 and abs(states[-1, 1]) < 1e-6


def test_response_samples_the_move_for_metrics_and_plots():
    move = rl.minimum_time(rl.SIRI, 8.0)
    response = move.response(30.0)
    assert response.t[-1] == 30.0 and set(move.switch_times) <= set(response.t.tolist())
    z, w, u = move.sample(response.t)
    np.testing.assert_array_equal(response.z, z)
    np.testing.assert_array_equal(response.u_cmd, u)
    assert np.all(response.r == 8.0)
    metrics = rl.step_metrics(response)
    # It reaches the 2 % band while cruising, (0.16 m - braking distance) / speed_max before it starts braking.
    braking = rl.SIRI.mass / (2 * rl.SIRI.drag) * math.log1p((0.5 / rl.SIRI.terminal_speed) ** 2)
    enters = move.accelerate_time + move.cruise_time - (0.16 - braking) / 0.5
    assert metrics.settling_time == pytest.approx(enters, abs=0.05)
    assert metrics.overshoot_pct == 0.0 and metrics.saturated_fraction == 0.0


@pytest.mark.parametrize("bad", [0.0, -8.0, math.nan, math.inf])
def test_bad_distance_is_refused(bad):
    with pytest.raises(ValueError, match="distance"):
        rl.minimum_time(rl.SIRI, bad)


@pytest.mark.parametrize("bad", ["8", None, True])
def test_distance_of_the_wrong_type_is_refused(bad):
    with pytest.raises(TypeError, match="distance"):
        rl.minimum_time(rl.SIRI, bad)


def test_bad_vehicle_and_intervals_are_refused():
    with pytest.raises(ValueError, match="vehicle"):
        rl.minimum_time("ALVIN", 8.0)
    with pytest.raises(ValueError, match="intervals"):
        direct_transcription(rl.SIRI, 8.0, intervals=3)


def _oracle_settling_bound(vehicle, distance, overshoot, band):
    """Full thrust until the speed limit (if it is reached), a cruise there of length tau, then full reverse thrust
    until the vehicle stops; tau (or, without a cruise, the switch time) found by brentq so that it stops at
    (1 + overshoot) D, and the time read where the depth passes (1 - band) D. DOP853 at rtol 1e-12, with events."""
    from scipy.optimize import brentq

    m, c, u, w_max = vehicle.mass, vehicle.drag, vehicle.thrust_max, vehicle.speed_max
    stop_at, enter_at = (1 + overshoot) * distance, (1 - band) * distance
    tight = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-13, "dense_output": True}

    def arc(thrust, state, t0, span, events=None):
        return solve_ivp(lambda t, y: [y[1], (thrust - c * y[1] * abs(y[1])) / m], (t0, t0 + span), state,
                         events=events, **tight)

    def at_speed_limit(t, y):
        return y[1] - w_max
    at_speed_limit.terminal = True

    def stopped(t, y):
        return y[1]
    stopped.terminal, stopped.direction = True, -1

    def run(switch):
        """The three arcs for a switch parameter: cruise length if the limit is reached, else the switch time."""
        if cruise:
            up = arc(u, [0.0, 0.0], 0.0, 1e4, [at_speed_limit])
            t1, y1 = up.t_events[0][0], up.y_events[0][0]
            flat = arc(c * w_max**2, y1, t1, switch)
            pieces = [up, flat]
        else:
            up = arc(u, [0.0, 0.0], 0.0, switch)
            pieces = [up]
        last = pieces[-1]
        down = arc(-u, last.y[:, -1], last.t[-1], 1e4, [stopped])
        return [*pieces, down]

    probe = arc(u, [0.0, 0.0], 0.0, 1e4, [at_speed_limit])
    cruise = len(probe.t_events[0]) > 0
    high = 2 * distance / w_max if cruise else 2 * distance * 50
    switch = brentq(lambda s: run(s)[-1].y[0, -1] - stop_at, 1e-6, high, xtol=1e-13)
    for piece in run(switch):
        if piece.y[0, -1] >= enter_at:
            return brentq(lambda t: piece.sol(t)[0] - enter_at, piece.t[0], piece.t[-1], xtol=1e-12)
    raise AssertionError("the move never entered the band")


@pytest.mark.parametrize("plant", [rl.mismatched_plant(rl.NEROV, 1.2, 1.3), rl.mismatched_plant(rl.NEROV, 1.2, 1.5),
                                   rl.SIRI, rl.RRC], ids=["NEROV heavy", "NEROV heavy 1.5", "SIRI", "RRC"])
def test_settling_bound_against_a_simulated_envelope_move(plant):
    from rovlib.optimal import settling_bound

    expected = _oracle_settling_bound(plant, 8.0, 0.01, 0.02)
    assert settling_bound(plant, 8.0) == pytest.approx(expected, abs=1e-6)
    assert settling_bound(plant, 8.0) < rl.minimum_time(plant, 8.0).duration


def test_settling_bound_is_never_beaten_by_a_fast_closed_loop():
    # The fastest nominal 2-DOF design settles after the bound, not before (its response is admissible).
    from rovlib.optimal import settling_bound

    for vehicle in rl.VEHICLES.values():
        design = rl.fastest_design(vehicle)
        assert design.metrics[0].settling_time >= settling_bound(vehicle, 8.0) - 0.05


def test_settling_bound_rejects_bad_fractions():
    from rovlib.optimal import settling_bound

    with pytest.raises(ValueError, match="band must be a finite number in \\(0, 1\\)"):
        settling_bound(rl.SIRI, 8.0, band=1.0)
    with pytest.raises(ValueError, match=r"overshoot must be a finite number in \[0, 1\]"):
        settling_bound(rl.SIRI, 8.0, overshoot=-0.01)


def test_move_reference_is_right_continuous_at_its_start():
    """At t = 0 the move's acceleration is the accelerating arc's, thrust_max / m (a direct transcription of the
    heave equation from rest), so that a 2-DOF run's first sample carries the feedforward m r''(0+): the thrust
    there is the run's peak on a lighter plant."""
    vehicle = rl.SIRI
    move = rl.minimum_time(vehicle, 8.0)
    reference = move.as_reference()
    assert float(reference.acceleration(0.0)) == pytest.approx(vehicle.thrust_max / vehicle.mass, rel=1e-12)
    assert float(reference.acceleration(np.array([0.0]))[0]) == pytest.approx(vehicle.thrust_max / vehicle.mass,
                                                                             rel=1e-12)
    assert float(reference.acceleration(-1e-9)) == 0.0
    controller = rl.twodof.two_dof_controller(vehicle, 1.0)
    light = rl.twodof.mismatched_plants(vehicle)[0]
    run = rl.simulate(light, controller, reference, move.duration + 10.0)
    # error, speed and integral are zero at 0+: the command is the model's mass times r''(0+), the thrust limit
    assert rl.step_metrics(run).peak_thrust == pytest.approx(vehicle.thrust_max, rel=1e-9)
