"""rovlib.labs.web: the static labs' configuration is rovlib's data, and the JavaScript fixtures are current."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import rovlib as rl
from rovlib import estimation, twodof
from rovlib.labs import settings, web

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "weblab" / "fixtures.json"


@pytest.fixture(scope="module")
def config() -> dict:
    return web.config()


def test_config_is_json_and_holds_every_lab_parameter(config: dict) -> None:
    assert json.loads(json.dumps(config)) == config
    for name, lab in settings.LABS.items():
        entry = config["labs"][name]
        assert [p["name"] for p in entry["parameters"]] == [p.name for p in lab.parameters]
        for p, q in zip(lab.parameters_for("SIRI"), entry["parameters"]):
            assert q["default"] == p.default and q["unit"] == p.unit and q["description"] == p.description
            if q["kind"] in ("linear", "log"):
                assert (q["low"], q["high"], q["step"], q["kind"] == "log") == (p.low, p.high, p.step, p.log)
            elif q["kind"] == "stops":
                assert tuple(q["options"]) == p.options


def test_config_vehicles_specification_and_run_length_are_rovlibs(config: dict) -> None:
    for v in rl.VEHICLES.values():
        assert config["vehicles"][v.name] == {"name": v.name, "mass": v.mass, "drag": v.drag,
                                             "thrust_max": v.thrust_max, "speed_max": v.speed_max}
    spec = rl.PAPER_SPECIFICATION
    assert config["specification"] == {"overshoot_max_pct": spec.overshoot_max_pct, "error_max": spec.error_max,
                                       "allow_saturation": spec.allow_saturation, "band": spec.band,
                                       "hold": spec.hold, "clauses": [c.value for c in rl.Clause]}
    run = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), 1.0, 2.0, dt=0.1)
    assert config["speed_between_samples"] == (run.acceleration_after is not None)
    rule = config["run_length"]
    # the rule as data reproduces settings.run_length (poles of the FLC alone: -lam twice)
    for vehicle in rl.VEHICLES.values():
        for lam, step in ((0.1, 8.0), (0.02, 20.0), (1.0, 1.0)):
            travel = rule["travel_factor"] * step / vehicle.terminal_speed
            wanted = rule["time_constants"] / lam + travel
            expected = next((t for t in rule["ladder"] if t >= wanted), rule["ladder"][-1])
            assert settings.run_length(rl.Controller(vehicle, lam), step) == expected


def test_ziegler_nichols_identification_rescales_with_lambda(config: dict) -> None:
    """The identified L, T, K at the labs' lambda, rescaled as the JavaScript does, give rovlib's at another."""
    zn = config["ziegler_nichols"]
    for name in rl.VEHICLES:
        for lam in (0.03, 0.37):
            expected = rl.ziegler_nichols(name, lam)
            scale = zn["lam"] / lam
            identified = zn["identified"][name]
            assert math.isclose(identified["L"] * scale, expected.L, rel_tol=1e-9)
            assert math.isclose(identified["T"] * scale, expected.T, rel_tol=1e-9)
            assert math.isclose(identified["K"] * scale**2, expected.K, rel_tol=1e-9)


def test_config_and_noise_scripts_set_the_globals(config: dict) -> None:
    # the configuration without its noise, and the noise in its own script: together, the whole configuration
    script = web.config_script()
    match = re.search(r"window\.ROV_LAB_CONFIG = (\{.*\});\n$", script, re.DOTALL)
    assert match
    served = json.loads(match.group(1))
    assert "noise" not in served
    match = re.search(r"window\.ROV_LAB_NOISE = (\{.*\});\n$", web.noise_script(), re.DOTALL)
    assert match and {**served, "noise": json.loads(match.group(1))} == config


def mismatches(stored, now, where: str = "config") -> list[str]:
    """Where two JSON values differ: floats beyond a relative 1e-9 (the last digits move with the BLAS kernel),
    anything else (strings, ints, bools, None, keys, lengths) at all."""
    if isinstance(stored, float) or isinstance(now, float):
        same = (isinstance(stored, (int, float)) and isinstance(now, (int, float))
                and not isinstance(stored, bool) and not isinstance(now, bool)
                and math.isclose(stored, now, rel_tol=1e-9, abs_tol=1e-300))
        return [] if same else [f"{where}: {stored!r} != {now!r}"]
    if isinstance(stored, dict) and isinstance(now, dict):
        if list(stored) != list(now):
            return [f"{where}: keys {list(stored)} != {list(now)}"]
        return [d for key in stored for d in mismatches(stored[key], now[key], f"{where}[{key!r}]")]
    if isinstance(stored, list) and isinstance(now, list):
        if len(stored) != len(now):
            return [f"{where}: {len(stored)} items != {len(now)}"]
        return [d for k, (a, b) in enumerate(zip(stored, now)) for d in mismatches(a, b, f"{where}[{k}]")]
    return [] if type(stored) is type(now) and stored == now else [f"{where}: {stored!r} != {now!r}"]


def test_mismatches_allow_last_digits_only() -> None:
    assert mismatches({"L": 2.8171817379380695, "n": 4001}, {"L": 2.8171817379380686, "n": 4001}) == []
    assert mismatches({"L": 2.81718}, {"L": 2.81719}) and mismatches({"n": 4001}, {"n": 4002})
    assert mismatches({"a": "x"}, {"a": "y"}) and mismatches([1.0], [1.0, 2.0]) and mismatches({"a": 1}, {"b": 1})
    assert mismatches({"t": True}, {"t": 1}) and mismatches({"v": None}, {"v": 0.0})


def metric_close(now, stored) -> bool:
    """A simulated metric is current to 1e-6 of its size (1e-9 absolute near zero): its last digits move with
    the gains' BLAS kernel and the integrator's rtol of 1e-10 over long saturated runs, and the Node tests compare
    the engine with these numbers at 0.5 %."""
    return now is not None and stored is not None and math.isclose(now, stored, rel_tol=1e-6, abs_tol=1e-9)


def test_fixtures_are_current(config: dict) -> None:
    """weblab/fixtures.json holds today's configuration and today's rovlib numbers (rerun make_fixtures.py)."""
    fixtures = json.loads(FIXTURES.read_text(encoding="utf-8"))
    stale = mismatches(fixtures["config"], config)
    assert not stale, "weblab/fixtures.json is stale (run python weblab/make_fixtures.py): " + "; ".join(stale[:5])
    for name, rows in fixtures["points"].items():
        for row in [r for r in rows if "metrics" in r][:2]:
            controller, t_final = settings.LABS[name].design(**row["values"])
            assert t_final == row["t_final"]
            m = rl.step_metrics(rl.simulate(controller.model, controller, row["values"]["step"], t_final,
                                            dt=web.DT))
            for key, value in row["metrics"].items():
                now = getattr(m, key)
                assert (math.isnan(now) and value is None) or metric_close(now, value), (key, now, value)


def test_mpc_fixtures_are_current() -> None:
    """weblab/mpc-fixtures.json holds today's rovlib.mpc designs and runs (rerun make_mpc_fixtures.py)."""
    import importlib.util

    import rovlib.mpc as mpc

    spec = importlib.util.spec_from_file_location("make_mpc_fixtures", ROOT / "weblab" / "make_mpc_fixtures.py")
    writer = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(writer)
    fixtures = json.loads((ROOT / "weblab" / "mpc-fixtures.json").read_text(encoding="utf-8"))
    for key, stored in fixtures["designs"].items():
        if key.startswith("small-"):
            continue
        name, kind, *rest = key.split("-")
        sample_time = float(rest[0][1:]) if rest else 0.5
        design = mpc.mpc_design(getattr(rl, name), writer.DISTANCE, robust=kind == "robust", sample_time=sample_time)
        assert writer.design_parameters(design) == stored, f"{key}: rerun python weblab/make_mpc_fixtures.py"
    run = fixtures["runs"][0]
    design = mpc.mpc_design(getattr(rl, run["plant"]["name"]), writer.DISTANCE, robust="robust" in run["design"])
    response = rl.simulate(design.model, design, rl.step(run["distance"]), run["t_final"])
    np.testing.assert_allclose(response.u, run["u"], rtol=1e-9, atol=1e-9)


def test_node_tests_pass() -> None:
    """The engine's Node tests (``node --test weblab/``): ``make test`` runs them here. Without Node they skip, or
    fail when ``BROWSER_TESTS_REQUIRED`` is set (CI)."""
    if shutil.which("node") is None:
        if os.environ.get("BROWSER_TESTS_REQUIRED", "").strip().lower() not in ("", "0", "false", "no"):
            pytest.fail("node is not installed, and BROWSER_TESTS_REQUIRED is set")
        pytest.skip("node is not installed: the JavaScript engine's tests did not run")
    result = subprocess.run(["node", "--test", "weblab/"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]


def test_two_dof_config_is_rovlibs(config: dict) -> None:
    from rovlib import twodof

    entry = config["labs"]["two_dof"]
    assert entry["design"] == "two_dof" and entry["legend"] == list(settings.TWO_DOF_LAB.legend)
    assert entry["two_dof"] == {"integral_ratio": twodof.INTEGRAL_RATIO,
                                "run_time_constants": twodof.RUN_TIME_CONSTANTS, "dt": settings.TWO_DOF_DT,
                                "mass_factors": list(twodof.MASS_FACTORS), "drag_factors": list(twodof.DRAG_FACTORS)}
    mismatch = next(p for p in entry["parameters"] if p["name"] == "mismatch")
    assert mismatch["kind"] == "choice" and mismatch["options"] == list(settings.MISMATCHES)
    law = twodof.two_dof_controller(rl.SIRI, 0.7).law
    assert law.k_integral == pytest.approx(entry["two_dof"]["integral_ratio"] * rl.SIRI.mass * 0.7**3, rel=1e-12)


def test_two_dof_fixtures_are_current() -> None:
    """The 2-DOF fixture points are today's rovlib: the lab's design simulated on both plants."""
    fixtures = json.loads(FIXTURES.read_text(encoding="utf-8"))["two_dof"]
    for row in fixtures["points"][:3]:
        design = settings.TWO_DOF_LAB.design(**row["values"])
        assert design.t_final == pytest.approx(row["t_final"], rel=1e-12)
        assert design.move.duration == pytest.approx(row["move"]["duration"], rel=1e-12)
        for plant, expected in zip(design.plants, row["metrics"]):
            m = rl.step_metrics(rl.simulate(plant, design.controller, design.reference, design.t_final,
                                            dt=design.dt))
            for key, value in expected.items():
                now = getattr(m, key)
                assert (math.isnan(now) and value is None) or metric_close(now, value), (key, now, value)
    for case in fixtures["minimum_time"][:6]:
        if case["brake"] is None:
            assert rl.minimum_time(case["vehicle"], case["distance"]).duration == pytest.approx(case["duration"],
                                                                                                rel=1e-12)


# --- the sampled labs' noise and the sliding mode lab -------------------------------------------------------------

def test_noise_is_the_seeded_sensors_bit_for_bit(config: dict) -> None:
    unit = np.array(config["noise"]["unit"])
    seed = config["noise"]["seed"]
    for std in (0.002, 0.02, 0.0371):
        drawn = rl.Sensor(std, seed).depth_noise(len(unit))
        np.testing.assert_array_equal(std * unit, drawn)
        # a shorter run reads a prefix
        np.testing.assert_array_equal(std * unit[:100], rl.Sensor(std, seed).depth_noise(100))


def test_sliding_mode_config_is_rovlibs(config: dict) -> None:
    rule = config["labs"]["sliding_mode"]["sliding_mode"]
    design = rl.smc.sliding_mode(rl.SIRI)
    assert rule["eta"] == design.eta and rule["integral_ratio"] == pytest.approx(design.k_integral / design.lam**2)
    assert (rule["step"], rule["t_final"], rule["sample_time"]) == (8.0, 200.0, 0.1)
    assert rule["lam_2dof"] == twodof.two_dof_controller(rl.SIRI).lam
    assert config["labs"]["sliding_mode"]["legend"] == ["sliding mode", "2-DOF"]
    assert len(config["noise"]["unit"]) == round(rule["t_final"] / rule["sample_time"]) + 1


def test_sliding_mode_fixtures_are_current(config: dict) -> None:
    fixtures = json.loads(FIXTURES.read_text(encoding="utf-8"))
    assert fixtures["config"]["labs"]["sliding_mode"] == config["labs"]["sliding_mode"]
    assert fixtures["config"]["noise"] == config["noise"]
    row = fixtures["sliding_mode"]["points"][0]
    assert row["values"] == settings.SLIDING_MODE_LAB.defaults()


def test_real_vehicle_config_is_rovlibs(config: dict) -> None:
    rule = config["labs"]["real_vehicle"]["real_vehicle"]
    for vehicle in rl.VEHICLES:
        for name, controller in settings.real_vehicle_designs(vehicle).items():
            entry = rule["designs"][vehicle][name]
            assert entry["k_error"] == controller.law.k_error and entry["lam"] == controller.lam
    # the Kalman gain does not depend on the model's mass (A, G and C do not): one table serves every vehicle
    for key, gain in rule["kalman_gains"].items():
        T, noise = (float(x) for x in key.split("|"))
        for vehicle in rl.VEHICLES:
            np.testing.assert_allclose(estimation.speed_filter(vehicle, T, noise).gain, gain, rtol=1e-12)
    assert rule["t_final_noisy"] / min(settings.REAL_VEHICLE_LAB.parameters[1].options) + 1 <= \
        len(config["noise"]["unit"])


# --- the minimum-time lab -----------------------------------------------------------------------------------------

def test_minimum_time_config_is_rovlibs(config: dict) -> None:
    from rovlib import twodof

    entry = config["labs"]["minimum_time"]
    assert entry["design"] == "minimum_time" and "legend" not in entry
    assert entry["minimum_time"] == {"lam": twodof.LAM, "integral_ratio": twodof.INTEGRAL_RATIO,
                                     "run_time_constants": twodof.RUN_TIME_CONSTANTS, "dt": settings.TWO_DOF_DT,
                                     "max_fraction": settings.MAX_FRACTION}
    assert [p["name"] for p in entry["parameters"]] == ["thrust_fraction", "speed_fraction", "step", "vehicle"]
    assert all(p["high"] == settings.MAX_FRACTION for p in entry["parameters"][:2])
    design = settings.MINIMUM_TIME_LAB.design(**settings.MINIMUM_TIME_LAB.defaults())
    assert entry["label"] == design.labels[0]
    # the rule the JavaScript applies gives rovlib's law
    ki = entry["minimum_time"]["integral_ratio"] * rl.SIRI.mass * entry["minimum_time"]["lam"] ** 3
    assert design.controller.law.k_integral == pytest.approx(ki, rel=1e-12)


def test_minimum_time_fixtures_are_current() -> None:
    """The minimum-time fixture points are today's rovlib: the lab's design simulated on the nominal plant."""
    rows = json.loads(FIXTURES.read_text(encoding="utf-8"))["minimum_time"]
    for row in [r for r in rows if "metrics" in r][:3]:
        design = settings.MINIMUM_TIME_LAB.design(**row["values"])
        assert design.t_final == pytest.approx(row["t_final"], rel=1e-12)
        assert list(design.move.switch_times) == pytest.approx(row["move"]["switch_times"], rel=1e-12)
        m = rl.step_metrics(rl.simulate(design.plants[0], design.controller, design.reference, design.t_final,
                                        dt=design.dt))
        for key, value in row["metrics"].items():
            now = getattr(m, key)
            assert (math.isnan(now) and value is None) or metric_close(now, value), (key, now, value)
    for row in [r for r in rows if "infeasible" in r]:
        with pytest.raises(ValueError) as err:
            settings.MINIMUM_TIME_LAB.design(**row["values"])
        assert str(err.value) == row["infeasible"]


# --- the robustness lab -------------------------------------------------------------------------------------------

def test_robustness_config_holds_rovlibs_tuned_designs(config: dict) -> None:
    from rovlib import twodof

    entry = config["labs"]["robustness"]
    rule = entry["robustness"]
    assert entry["design"] == "robustness" and entry["legend"] == list(settings.ROBUSTNESS_LAB.legend)
    assert (rule["run"], rule["dt"], rule["two_dof_dt"]) == (settings.ROBUSTNESS_RUN, settings.DT, settings.TWO_DOF_DT)
    assert rule["mass_factors"] == list(twodof.MASS_FACTORS) and rule["drag_factors"] == list(twodof.DRAG_FACTORS)
    for vehicle in rl.VEHICLES:
        assert list(rule["designs"][vehicle]) == list(settings.ROBUSTNESS_DESIGNS)
        for name, tuned in rule["designs"][vehicle].items():
            controller = settings.book_design(vehicle, name)
            assert tuned["lam"] == controller.lam
            assert tuned["law"] == pytest.approx(dataclasses.asdict(controller.law), rel=1e-12, abs=1e-15)
        best = rl.fastest_design(vehicle, robust=True)
        two_dof = rule["designs"][vehicle]["2-DOF"]
        assert (two_dof["thrust_margin"], two_dof["speed_margin"]) == (best.thrust_margin, best.speed_margin)
        # the 2-DOF law is the FLC with the slow integral of the design's rule
        assert two_dof["law"]["k_integral"] == pytest.approx(twodof.INTEGRAL_RATIO * rl.VEHICLES[vehicle].mass
                                                             * best.lam**3, rel=1e-12)


def test_robustness_fixtures_are_current() -> None:
    """The robustness fixture points are today's rovlib: both runs, the true plant with its disturbance."""
    rows = json.loads(FIXTURES.read_text(encoding="utf-8"))["robustness"]
    for row in [r for r in rows if "metrics" in r][:3]:
        design = settings.ROBUSTNESS_LAB.design(**row["values"])
        assert design.t_final == pytest.approx(row["t_final"], rel=1e-12)
        for plant, force, expected in zip(design.plants, design.disturbances, row["metrics"]):
            m = rl.step_metrics(rl.simulate(plant, design.controller, design.reference, design.t_final,
                                            dt=design.dt, disturbance=force))
            for key, value in expected.items():
                now = getattr(m, key)
                assert (math.isnan(now) and value is None) or metric_close(now, value), (key, now, value)
    for row in [r for r in rows if "infeasible" in r]:
        with pytest.raises(ValueError) as err:
            settings.ROBUSTNESS_LAB.design(**row["values"])
        assert str(err.value) == row["infeasible"]
