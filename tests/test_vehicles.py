"""Vehicles: the paper's numbers in SI units, and validation."""

import math
import re

import pytest

import rovlib as rl


def test_thrust_converted_from_kgf_once():
    # The paper: 9.8, 4.5 and 3.0 kgf for SIRI, RRC and NEROV; standard gravity 9.80665 m/s^2.
    assert rl.SIRI.thrust_max == pytest.approx(9.8 * 9.80665)
    assert rl.RRC.thrust_max == pytest.approx(4.5 * 9.80665)
    assert rl.NEROV.thrust_max == pytest.approx(3.0 * 9.80665)


def test_paper_masses_drags_and_speed_limits():
    assert (rl.SIRI.mass, rl.SIRI.drag, rl.SIRI.speed_max) == (123.275, 72.5, 0.5)
    assert (rl.RRC.mass, rl.RRC.drag, rl.RRC.speed_max) == (115.0, 104.4, 0.2)
    assert (rl.NEROV.mass, rl.NEROV.drag, rl.NEROV.speed_max) == (180.0, 150.0, 0.6)


def test_terminal_speed_balances_thrust_and_drag():
    for vehicle in rl.VEHICLES.values():
        speed = vehicle.terminal_speed
        assert vehicle.drag * speed * abs(speed) == pytest.approx(vehicle.thrust_max)


def test_nerov_cannot_reach_its_speed_limit():
    assert rl.NEROV.terminal_speed < rl.NEROV.speed_max
    assert rl.SIRI.terminal_speed > rl.SIRI.speed_max


def test_lookup_by_name_any_case():
    assert rl.get_vehicle("siri") is rl.SIRI
    assert rl.get_vehicle(rl.RRC) is rl.RRC


@pytest.mark.parametrize("field", ["mass", "drag", "thrust_max", "speed_max"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf, 1e300, 1e-320])
def test_parameters_out_of_range_rejected(field, value):
    kwargs = {"name": "X", "mass": 100.0, "drag": 50.0, "thrust_max": 40.0, "speed_max": 0.5, field: value}
    low, high, unit = rl.vehicles.PARAMETER_RANGES[field]
    with pytest.raises(ValueError, match=re.escape(f"{field} must be a finite number in [{low:g}, {high:g}] [{unit}]")):
        rl.Vehicle(**kwargs)


def test_unknown_vehicle_name():
    with pytest.raises(ValueError, match=r"vehicle must be one of \['NEROV', 'RRC', 'SIRI'\]"):
        rl.get_vehicle("ROV-X")


def test_mismatched_plant_knows_its_factors_and_model():
    plant = rl.mismatched_plant(rl.NEROV, 0.8, 1.3)
    assert (plant.mass_factor, plant.drag_factor) == (0.8, 1.3)
    assert plant.nominal is rl.NEROV and plant.model is rl.NEROV and rl.NEROV.model is rl.NEROV
    assert plant.mass == pytest.approx(0.8 * 180.0) and plant.drag == pytest.approx(1.3 * 150.0)
    assert not plant.is_nominal and rl.mismatched_plant(rl.NEROV, 1.0, 1.0).is_nominal and rl.NEROV.is_nominal


def test_mismatch_factors_need_a_consistent_nominal():
    with pytest.raises(ValueError, match="mass_factor and drag_factor must be 1"):
        rl.Vehicle("X", 100.0, 50.0, 40.0, 0.5, mass_factor=1.2)
    with pytest.raises(ValueError, match="nominal model's times"):
        rl.Vehicle("X", 100.0, 50.0, 40.0, 0.5, mass_factor=1.2, nominal=rl.SIRI)
    with pytest.raises(TypeError, match="nominal must be a Vehicle"):
        rl.Vehicle("X", 100.0, 50.0, 40.0, 0.5, nominal="SIRI")
    with pytest.raises(ValueError, match="drag_factor must be a finite number > 0"):
        rl.Vehicle("X", 100.0, 50.0, 40.0, 0.5, drag_factor=0.0, nominal=rl.SIRI)
