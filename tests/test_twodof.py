"""The 2-DOF designs against the specification on the nominal and nine mismatched plants, run through rl.simulate."""

import itertools
import math

import numpy as np
import pytest

import rovlib as rl
from rovlib import twodof

VEHICLES = list(rl.VEHICLES.values())
IDS = list(rl.VEHICLES)
DISTANCE = 8.0


@pytest.fixture(scope="module")
def designs():
    return {(v.name, robust): rl.fastest_design(v, DISTANCE, robust=robust)
            for v in VEHICLES for robust in (False, True)}


def nine_plants(vehicle):
    """The mismatched plants, built here from the issue's factors rather than taken from rovlib."""
    return [rl.Vehicle(f"{vehicle.name} {km} {kc}", km * vehicle.mass, kc * vehicle.drag, vehicle.thrust_max,
                       vehicle.speed_max) for km, kc in itertools.product((0.8, 1.0, 1.2), (0.7, 1.0, 1.3))]


def tmin(vehicle):
    return rl.minimum_time(vehicle, DISTANCE).duration


@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_nominal_design_meets_the_specification_within_3_percent_of_tmin(designs, vehicle):
    design = designs[(vehicle.name, False)]
    response = rl.simulate(vehicle, design.controller, design.reference, design.t_final)
    metrics = rl.step_metrics(response)
    assert rl.PAPER_SPECIFICATION.violations(metrics) == []
    assert metrics.overshoot_pct <= 1.0 and metrics.peak_speed <= vehicle.speed_max
    assert abs(metrics.steady_state_error) <= 0.01 and metrics.saturated_fraction == 0.0
    assert metrics.settling_time <= 1.03 * tmin(vehicle)
    assert design.controller.model == vehicle


@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_robust_design_meets_the_specification_on_all_nine_plants_within_15_percent(designs, vehicle):
    design = designs[(vehicle.name, True)]
    assert design.controller.model == vehicle
    worst = 0.0
    for plant in nine_plants(vehicle):
        metrics = rl.step_metrics(rl.simulate(plant, design.controller, design.reference, design.t_final))
        assert rl.PAPER_SPECIFICATION.violations(metrics) == [], plant.name
        worst = max(worst, metrics.settling_time)
    assert worst <= 1.15 * tmin(vehicle)
    assert design.worst_settling_time == pytest.approx(worst, abs=1e-9)


@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_exact_model_tracks_the_reference_with_the_heave_equation_thrust(designs, vehicle):
    # With the exact model the FLC's feedforward leaves e'' + 2 lam e' + lam**2 e = 0 from e(0) = e'(0) = 0:
    # the depth is the reference, and the thrust is what the heave equation needs to follow it.
    design = designs[(vehicle.name, False)]
    response = rl.simulate(vehicle, design.controller, design.reference, design.t_final)
    t = response.t
    r, r_dot, r_ddot = design.reference(t), design.reference.rate(t), design.reference.acceleration(t)
    assert np.max(np.abs(response.z - r)) < 1e-6
    assert np.max(np.abs(response.w - r_dot)) < 1e-6
    needed = vehicle.mass * r_ddot + vehicle.drag * r_dot * np.abs(r_dot)
    assert np.max(np.abs(response.u - needed)) < 1e-4


@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_reference_derivatives_are_consistent(designs, vehicle):
    reference = designs[(vehicle.name, True)].reference
    t = np.linspace(0.0, designs[(vehicle.name, True)].move.duration + 5.0, 3001)
    h = 1e-5
    breaks = np.array(reference.breaks)
    away = np.min(np.abs(t[:, None] - breaks[None, :]), axis=1) > 10 * h
    rate = (reference(t + h) - reference(t - h)) / (2 * h)
    accel = (reference.rate(t + h) - reference.rate(t - h)) / (2 * h)
    assert np.max(np.abs(rate - reference.rate(t))[away]) < 1e-6
    assert np.max(np.abs(accel - reference.acceleration(t))[away]) < 1e-4
    assert reference(0.0) == 0.0 and reference.rate(0.0) == 0.0
    assert reference(t[-1]) == pytest.approx(DISTANCE, abs=1e-12) and reference.rate(t[-1]) == 0.0


@pytest.mark.parametrize("vehicle", VEHICLES, ids=IDS)
def test_robust_reference_is_feasible_for_every_plant(designs, vehicle):
    design = designs[(vehicle.name, True)]
    t = np.linspace(0.0, design.move.duration, 20001)
    r_dot, r_ddot = design.reference.rate(t), design.reference.acceleration(t)
    limit = (1 - design.thrust_margin) * vehicle.thrust_max
    for plant in nine_plants(vehicle):
        needed = plant.mass * r_ddot + plant.drag * r_dot * np.abs(r_dot)
        assert np.max(np.abs(needed)) <= limit * (1 + 1e-9), plant.name
    assert np.max(r_dot) <= (1 - design.speed_margin) * vehicle.speed_max * (1 + 1e-12)


@pytest.mark.parametrize("name", ["SIRI", "NEROV"])
def test_search_returns_the_fastest_feasible_point_near_it(designs, name):
    # Every grid point one margin step smaller in either margin is infeasible or no faster, and the frontier's
    # fastest member is the design returned.
    design = designs[(name, True)]
    step = twodof.MARGIN_STEP
    thrusts = [x for x in (design.thrust_margin - step, design.thrust_margin) if x >= 0]
    speeds = [x for x in (design.speed_margin - step, design.speed_margin) if x >= 0]
    scan = rl.margin_scan(name, DISTANCE, thrust_margins=thrusts, speed_margins=speeds, robust=True)
    assert scan.best[2] == pytest.approx(design.settling_ratio)
    frontier = rl.margin_frontier(name, DISTANCE, robust=True)
    assert min(d.settling_ratio for d in frontier) == pytest.approx(design.settling_ratio)
    if design.speed_margin >= step:
        assert not twodof.two_dof_design(name, DISTANCE, thrust_margin=design.thrust_margin,
                                         speed_margin=design.speed_margin - step, robust=True).feasible


def test_shaped_move_bounds_follow_the_plants():
    plants = nine_plants(rl.SIRI)
    move = twodof.shaped_move(rl.SIRI, DISTANCE, 0.1, 0.2, plants=plants)
    assert move.vehicle.mass == pytest.approx(1.2 * rl.SIRI.mass)
    assert move.vehicle.drag == pytest.approx(1.3 * rl.SIRI.drag)
    assert move.brake_model.drag == pytest.approx(0.7 * rl.SIRI.drag)
    assert move.vehicle.thrust_max == pytest.approx(0.9 * rl.SIRI.thrust_max)
    assert move.peak_speed == pytest.approx(0.8 * rl.SIRI.speed_max)


def test_mismatched_plants_are_the_nine_combinations():
    plants = rl.mismatched_plants(rl.RRC)
    expected = nine_plants(rl.RRC)
    assert len(plants) == 9
    for plant, other in zip(plants, expected):
        assert plant.mass == pytest.approx(other.mass) and plant.drag == pytest.approx(other.drag)
        assert plant.thrust_max == rl.RRC.thrust_max and plant.speed_max == rl.RRC.speed_max


@pytest.mark.parametrize("kwargs, error, match", [
    ({"thrust_margin": 1.0, "speed_margin": 0.1}, ValueError, "thrust_margin"),
    ({"thrust_margin": 0.1, "speed_margin": -0.1}, ValueError, "speed_margin"),
    ({"thrust_margin": 0.1, "speed_margin": math.nan}, ValueError, "speed_margin"),
    ({"thrust_margin": 0.1, "speed_margin": 0.1, "lam": 0.0}, ValueError, "lam"),
    ({"thrust_margin": 0.1, "speed_margin": 0.1, "robust": 1}, TypeError, "robust"),
])
def test_bad_design_input_is_refused(kwargs, error, match):
    with pytest.raises(error, match=match):
        twodof.two_dof_design(rl.SIRI, DISTANCE, **kwargs)


def test_bad_fastest_design_input_is_refused():
    with pytest.raises(ValueError, match="distance"):
        rl.fastest_design(rl.SIRI, -1.0)
    with pytest.raises(TypeError, match="robust"):
        rl.fastest_design(rl.SIRI, robust="yes")
    with pytest.raises(ValueError, match="mass_factors"):
        rl.mismatched_plants(rl.SIRI, mass_factors=(0.0,))


def test_a_design_knows_its_nominal_plant_run():
    design = twodof.two_dof_design(rl.SIRI, thrust_margin=0.3, speed_margin=0.1, robust=True)
    direct = rl.step_metrics(rl.simulate(rl.SIRI, design.controller, design.reference, design.t_final))
    assert design.nominal_metrics.settling_time == pytest.approx(direct.settling_time)
    assert design.nominal_metrics.peak_speed == pytest.approx(direct.peak_speed, rel=1e-9)
    assert design.nominal_settling_ratio == pytest.approx(direct.settling_time / design.minimum_time)


def test_the_margin_search_stops_where_it_is_told():
    frontier = rl.margin_frontier(rl.SIRI, max_thrust_margin=0.2)
    assert frontier and max(d.thrust_margin for d in frontier) <= 0.2 + 1e-12
    with pytest.raises(ValueError, match="max_thrust_margin must be a finite number in \\(0, 1\\)"):
        rl.margin_frontier(rl.SIRI, max_thrust_margin=1.0)


@pytest.mark.parametrize("key", list(twodof.FASTEST_MARGINS), ids=lambda k: f"{k[0]}-{'robust' if k[1] else 'nominal'}")
def test_stored_fastest_margins_are_what_the_frontier_walk_finds(key):
    """fastest_design builds the book's designs from FASTEST_MARGINS; the walk of the frontier still finds them."""
    vehicle = rl.get_vehicle(key[0])
    searched = twodof._searched_fastest(vehicle, 8.0, key[1], twodof.LAM, twodof.MAX_THRUST_MARGIN)
    assert (searched.thrust_margin, searched.speed_margin) == twodof.FASTEST_MARGINS[key]
    built = rl.fastest_design(vehicle, 8.0, robust=key[1])
    assert (built.thrust_margin, built.speed_margin) == twodof.FASTEST_MARGINS[key]
    assert built.settling_ratio == searched.settling_ratio and built.feasible
