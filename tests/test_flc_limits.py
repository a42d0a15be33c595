"""flc_step_limits against an independent oracle: closed-loop simulations just below and just above each limit."""

import dataclasses
import math

import pytest

import rovlib as rl

LAM = 0.1
VEHICLES = list(rl.VEHICLES.values())


def metrics(vehicle, depth, lam=LAM):
    response = rl.simulate(vehicle, rl.Controller(vehicle, lam), rl.step(depth), 12.0 / lam, dt=0.01)
    return rl.step_metrics(response)


@pytest.mark.parametrize("vehicle", VEHICLES, ids=rl.VEHICLES)
def test_largest_depth_is_the_edge_of_the_feasible_steps(vehicle):
    limits = rl.flc_step_limits(vehicle, LAM)
    assert limits.largest_depth == min(limits.speed_limited_depth, limits.thrust_limited_depth)
    below, above = metrics(vehicle, 0.99 * limits.largest_depth), metrics(vehicle, 1.01 * limits.largest_depth)
    assert below.saturated_fraction == 0.0 and not below.speed_limit_exceeded
    assert above.saturated_fraction > 0.0 or above.speed_limit_exceeded
    binding_broken = above.speed_limit_exceeded if limits.binding == "speed" else above.saturated_fraction > 0
    assert binding_broken


@pytest.mark.parametrize("vehicle", VEHICLES, ids=rl.VEHICLES)
def test_thrust_limited_depth_alone(vehicle):
    # Lift the speed limit so that only the thrust can bind.
    free = dataclasses.replace(vehicle, speed_max=100.0)
    depth = rl.flc_step_limits(free, LAM).thrust_limited_depth
    assert depth == pytest.approx(rl.flc_step_limits(vehicle, LAM).thrust_limited_depth)
    below, above = metrics(free, 0.995 * depth), metrics(free, 1.005 * depth)
    assert below.saturated_fraction == 0.0
    assert 0.98 * vehicle.thrust_max < below.peak_thrust < vehicle.thrust_max  # the limit is tight
    assert above.saturated_fraction > 0.0


@pytest.mark.parametrize("lam", [0.05, 0.1, 0.2])
def test_speed_limited_depth_is_analytic(lam):
    limits = rl.flc_step_limits(rl.RRC, lam)
    assert limits.speed_limited_depth == pytest.approx(rl.RRC.speed_max * math.e / lam, rel=1e-12)
    peak = metrics(rl.RRC, 1.0, lam).peak_speed
    assert peak == pytest.approx(lam / math.e, rel=1e-4)


def test_small_drag_limit_is_the_initial_thrust():
    # With negligible drag the largest thrust is the initial one, m lam^2 R, so R = thrust_max / (m lam^2).
    vehicle = rl.Vehicle("light", mass=100.0, drag=1e-9, thrust_max=10.0, speed_max=100.0)
    assert rl.flc_step_limits(vehicle, LAM).thrust_limited_depth == pytest.approx(10.0 / (100.0 * LAM**2), rel=1e-6)


def test_bad_lambda():
    with pytest.raises(ValueError, match="lam"):
        rl.flc_step_limits(rl.SIRI, 0.0)
