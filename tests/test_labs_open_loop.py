"""The open-loop lab (chapter 1) against oracles written here: a tight `solve_ivp` of the heave equation, the
balance of drag and net force at the terminal speed, and the vehicles' numbers."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import rovlib as rl
from rovlib import labs
from rovlib.labs import open_loop, settings

LAB = settings.LABS["open_loop"]


def _oracle(mass, drag, thrust, d, t_final):
    """m w' = u - c w|w| - d from rest, integrated tightly (dense output)."""
    def rhs(t, y):
        return [y[1], (thrust - drag * y[1] * abs(y[1]) - d) / mass]
    return solve_ivp(rhs, (0.0, t_final), [0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)


SETTINGS = [{"thrust_fraction": 0.5, "disturbance": 0.0, "mass_factor": 1.0, "drag_factor": 1.0, "vehicle": "SIRI"},
            {"thrust_fraction": -0.8, "disturbance": 5.0, "mass_factor": 1.3, "drag_factor": 0.7, "vehicle": "RRC"},
            {"thrust_fraction": 1.0, "disturbance": -10.0, "mass_factor": 0.5, "drag_factor": 1.5, "vehicle": "NEROV"},
            {"thrust_fraction": 0.05, "disturbance": 2.0, "mass_factor": 1.5, "drag_factor": 0.5, "vehicle": "RRC"}]


@pytest.mark.parametrize("values", SETTINGS, ids=lambda v: f"{v['vehicle']}-{v['thrust_fraction']}")
def test_lab_run_and_closed_form_match_a_tight_integration(values):
    vehicle = rl.get_vehicle(values["vehicle"])
    mass, drag = values["mass_factor"] * vehicle.mass, values["drag_factor"] * vehicle.drag
    thrust, d = values["thrust_fraction"] * vehicle.thrust_max, values["disturbance"]
    lab = labs.open_loop_lab(values["vehicle"])
    for name, value in values.items():
        lab.controls[name].value = value
    oracle = _oracle(mass, drag, thrust, d, lab.t_final)
    z, w = oracle.sol(lab.response.t)
    assert np.max(np.abs(lab.response.w - w)) < 1e-8 and np.max(np.abs(lab.response.z - z)) < 1e-7
    assert np.max(np.abs(lab.closed_form.w - w)) < 1e-9 and np.max(np.abs(lab.closed_form.z - z)) < 1e-8
    # the terminal speed balances drag against the net force; t95 is when the oracle's speed crosses 95 % of it
    v = math.sqrt(abs(thrust - d) / drag)
    summary = lab.summary
    assert summary.closed_form.terminal_speed == pytest.approx(v, rel=1e-12)
    t95 = brentq(lambda t: abs(oracle.sol(t)[1]) - 0.95 * v, 1e-9, lab.t_final)
    assert summary.closed_form.t95 == pytest.approx(t95, rel=1e-8)
    assert lab.t_final == next((t for t in settings.RUN_LADDER if t >= 4 * t95), settings.RUN_LADDER[-1])
    assert lab.gap < 1e-8
    assert f"Terminal speed {v:.3f} m/s {'down' if thrust > d else 'up'}" in lab.readout.value
    assert f"after {t95:.1f} s" in lab.readout.value


@pytest.mark.parametrize("vehicle", rl.VEHICLES)
def test_verdict_says_whether_full_thrust_reaches_the_speed_limit(vehicle):
    v = rl.get_vehicle(vehicle)
    reachable = math.sqrt(v.thrust_max / v.drag) >= v.speed_max      # computed here, from the vehicle's numbers
    assert reachable == (vehicle != "NEROV")
    lab = labs.open_loop_lab(vehicle)
    assert lab.summary.limit_reachable == reachable
    assert lab.summary.full_thrust_speed == pytest.approx(math.sqrt(v.thrust_max / v.drag), rel=1e-12)
    text = lab.readout.value
    assert (f"{vehicle} cannot reach its speed limit" in text) == (not reachable)
    if reachable:
        # the fraction the readout names gives exactly the speed limit as terminal speed (the oracle's balance)
        fraction = v.drag * v.speed_max**2 / v.thrust_max
        assert lab.summary.limit_fraction == pytest.approx(fraction, rel=1e-12)
        assert f"thrust fraction of {fraction:.3f} on" in text
        lab.controls["thrust_fraction"].value = round(fraction, 2) + 0.05
        assert lab.summary.closed_form.terminal_speed > v.speed_max
        assert "above the speed limit" in lab.readout.value


def test_no_net_force_stays_at_rest_and_a_disturbance_can_push_against_the_thrust():
    lab = labs.open_loop_lab("SIRI")
    lab.controls["thrust_fraction"].value = 0.0
    assert np.all(lab.response.z == 0.0) and np.all(lab.response.w == 0.0)
    assert "No net force (u = d): the vehicle stays at rest." in lab.readout.value
    assert math.isnan(lab.summary.closed_form.t95) and lab.t_final == settings.RUN_LADDER[0]
    lab.controls["disturbance"].value = 10.0     # an upward trim error larger than the thrust: it rises
    assert lab.response.w[-1] < 0 and lab.response.w[-1] == pytest.approx(-math.sqrt(10.0 / rl.SIRI.drag), rel=1e-6)


def test_every_control_over_its_range_keeps_the_lab_alive():
    lab = labs.open_loop_lab("RRC")
    for name, control in lab.controls.items():
        default = control.value
        values = list(control.options) if name == "vehicle" else [control.min, (control.min + control.max) / 2,
                                                                  control.max]
        for value in values:
            control.value = value
            assert lab.message == "" and lab.image.value[:8] == b"\x89PNG\r\n\x1a\n"
            assert lab.gap < 1e-7
        control.value = default


def test_lab_runs_measures_the_peak_speed_against_the_closed_forms_depth():
    values = {**LAB.defaults("SIRI"), "thrust_fraction": 0.3}
    design = LAB.design(**values)
    (run,), (metrics,) = settings.lab_runs(design)
    v = math.sqrt(0.3 * rl.SIRI.thrust_max / rl.SIRI.drag)
    assert metrics.peak_speed == pytest.approx(v, rel=1e-5)
    assert design.reference == pytest.approx(run.z[-1], abs=1e-7)


@pytest.mark.parametrize("bad, message", [({"thrust_fraction": 1.2}, "thrust_fraction"),
                                          ({"disturbance": math.nan}, "disturbance"),
                                          ({"mass_factor": 0.0}, "mass_factor"),
                                          ({"vehicle": "ALVIN"}, "vehicle")])
def test_design_refuses_bad_values_naming_the_parameter(bad, message):
    with pytest.raises(ValueError, match=message):
        LAB.design(**{**LAB.defaults(), **bad})


def test_heave_from_rest_refuses_bad_input():
    with pytest.raises(ValueError, match="thrust"):
        open_loop.heave_from_rest("SIRI", math.inf)
    with pytest.raises(TypeError, match="disturbance"):
        open_loop.heave_from_rest("SIRI", 1.0, "up")
