"""Write the fixtures the JavaScript engine is tested against (weblab/fixtures.json), all computed by rovlib.

Run from the repository root: ``python weblab/make_fixtures.py`` (about a minute). The Node tests
(``node --test weblab/``) read the file and the lab configuration next to it (``fixtures.json`` holds both, so the
tests use exactly the configuration the book writes into its pages, `rovlib.labs.web.config`).

What it holds:

* ``config``: `rovlib.labs.web.config()`;
* ``points``: per lab at least 24 parameter points spread over the sliders' ranges and the three vehicles (seeded
  random draws, log-uniform on the logarithmic sliders, plus heavy saturation, an unstable and an infeasible
  setting), each with rovlib's design (the law's coefficients), run length, `step_metrics` (null where NaN) and
  the verdict of `rovlib.PAPER_SPECIFICATION` (clause, value, limit, message), or the message of an infeasible
  setting;
* ``traces``: a few full responses (depth, speed, commanded thrust on the lab's grid) for the integrator;
* ``lqr``: gains and Riccati solutions of `rovlib.lqr` (`control.lqr`) over the weight sliders' stops;
* ``ziegler_nichols``: `rovlib.ziegler_nichols` at several lambda;
* ``pole_placement``: `rovlib.pole_placement` gains for pairs, real and complex;
* ``two_dof``: the 2-DOF lab at 24 points (its shaped move's arcs, T_min, the law, run length, and each plant's
  metrics and verdict from `rovlib.simulate` of `rovlib.twodof.two_dof_design`'s controller and reference), two
  traces, and ``minimum_time``: `rovlib.minimum_time` (with and without a brake model) over the vehicles and
  distances, bang-bang and bang-cruise-bang;
* ``sliding_mode``: the sliding mode lab at 24 points (the SMC's cruise speed, gain and integral gain, each run's
  metrics and verdict from `rovlib.simulate` of the lab's two runs, the sliding variable's summary), two traces,
  and ``heave_steps``: rovlib's exact constant-thrust step of the sampled loop over all its branches;
* ``real_vehicle``: the real vehicle lab at 24 points (the design's law, the run's metrics and verdict, the limit
  cycle it marks or null) and three traces (one per speed estimate) with the depth and speed the law read;
* ``minimum_time``: the minimum-time lab at 24 feasible points and 3 infeasible ones (its move's arcs and switch
  times, the vehicle's T_min, the law, the run length, the run's metrics and verdict), from rovlib;
* ``robustness``: the robustness lab at 30 feasible points and 3 infeasible ones (the law, run length, T_min, and
  the metrics and verdict of the runs on the nominal and the true plant), from rovlib;
* ``open_loop``: the open-loop lab at 24 points (run length, target, metrics, the closed form's terminal speed and
  t95, the full-thrust speed, whether the speed limit is reachable, the verdict's words) and one trace, from rovlib.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import rovlib as rl  # noqa: E402
from rovlib.labs import web  # noqa: E402
from rovlib import twodof  # noqa: E402
from rovlib.labs.settings import LABS, LAM, MISMATCHES, TWO_DOF_DT, pair_poles  # noqa: E402
from rovlib.labs.settings import ROBUSTNESS_DESIGNS, lab_runs  # noqa: E402

OUT = Path(__file__).with_name("fixtures.json")
POINTS_PER_LAB = 24


def _draw(parameter, rng: np.random.Generator):
    if parameter.options:
        return parameter.options[int(rng.integers(len(parameter.options)))]
    if parameter.log:
        return float(10.0 ** rng.uniform(math.log10(parameter.low), math.log10(parameter.high)))
    return float(rng.uniform(parameter.low, parameter.high))


def _special(lab: str) -> list[dict]:
    """Settings a random draw may miss: heavy saturation, an unstable loop, infeasible designs, each vehicle."""
    if lab == "flc":
        return [{"lam": 1.0, "step": 20.0, "vehicle": "NEROV"}, {"lam": 0.02, "step": 1.0, "vehicle": "RRC"},
                {"lam": 0.1, "step": 8.0, "vehicle": "SIRI"}, {"lam": 0.5, "step": 12.0, "vehicle": "SIRI"}]
    if lab == "pid":
        return [{"kp": 0.0, "ki": 12.0, "kd": 0.0, "lam": 0.05, "step": 8.0, "vehicle": "SIRI", "anti_windup": False},
                {"kp": 0.0, "ki": 12.0, "kd": 0.0, "lam": 0.05, "step": 8.0, "vehicle": "SIRI", "anti_windup": True},
                {"kp": 60.0, "ki": 12.0, "kd": 100.0, "lam": 0.5, "step": 20.0, "vehicle": "NEROV",
                 "anti_windup": True},
                {"kp": 60.0, "ki": 12.0, "kd": 100.0, "lam": 0.5, "step": 20.0, "vehicle": "NEROV",
                 "anti_windup": False},
                {**LABS["pid"].defaults("RRC"), "vehicle": "RRC"},
                {"kp": 7.9, "ki": 0.017, "kd": 61.9, "lam": 0.28, "step": 1.6, "vehicle": "RRC", "anti_windup": True},
                {"kp": 2.6, "ki": 0.056, "kd": 49.2, "lam": 0.48, "step": 2.4, "vehicle": "SIRI", "anti_windup": False}]
    if lab == "pole_placement":
        return [{"omega_n": 2.0, "zeta": 0.3, "integral_pole": 50.0, "step": 20.0, "vehicle": "RRC"},
                {"omega_n": 0.1, "zeta": -0.1, "integral_pole": 0.1, "step": 8.0, "vehicle": "SIRI"},
                {"omega_n": 0.65, "zeta": 1.0, "integral_pole": 38.0, "step": 8.0, "vehicle": "SIRI"},
                {"omega_n": 0.01, "zeta": 2.0, "integral_pole": 0.01, "step": 1.0, "vehicle": "NEROV"}]
    return [{"q_depth": 100.0, "q_speed": 0.0, "q_integral": 10.0, "R": 1e-6, "step": 20.0, "vehicle": "NEROV"},
            {"q_depth": 1.0, "q_speed": 1.0, "q_integral": 0.0, "R": 1e-3, "step": 8.0, "vehicle": "SIRI"},
            {"q_depth": 0.0, "q_speed": 0.0, "q_integral": 1e-6, "R": 1.0, "step": 1.0, "vehicle": "RRC"},
            {"q_depth": 0.37, "q_speed": 3.1, "q_integral": 0.02, "R": 2.5e-4, "step": 5.0, "vehicle": "SIRI"}]


def _vehicle_cycle(points: list[dict]) -> None:
    """Make the random draws visit the three vehicles in turn."""
    names = list(rl.VEHICLES)
    for k, point in enumerate(points):
        point["vehicle"] = names[k % len(names)]


def _law(controller: rl.Controller) -> dict:
    law = controller.law
    return {name: float(getattr(law, name)) for name in
            ("constant", "c_hat", "m_hat", "k_error", "k_speed", "k_integral", "k_antiwindup")}


def _json(x: float) -> float | None:
    """A metric for JSON, which has no NaN: a missing value (NaN) is null."""
    return None if math.isnan(x) else float(x)


def _violations(violations) -> list[dict]:
    return [{"clause": v.clause.value, "value": _json(v.value), "limit": v.limit, "message": v.message}
            for v in violations]


def _metrics(m) -> dict:
    return {"overshoot_pct": float(m.overshoot_pct), "settling_time": _json(m.settling_time),
            "peak_speed": float(m.peak_speed), "peak_thrust": float(m.peak_thrust),
            "saturated_fraction": float(m.saturated_fraction), "steady_state_error": float(m.steady_state_error)}


def lab_points(rng: np.random.Generator) -> tuple[dict, list]:
    points, traces = {}, []
    for name, lab in LABS.items():
        if lab.readout != "step":
            continue
        drawn = [{p.name: _draw(p, rng) for p in lab.parameters} for _ in range(POINTS_PER_LAB - len(_special(name)))]
        _vehicle_cycle(drawn)
        rows = []
        for k, values in enumerate(_special(name) + drawn):
            row = {"values": values}
            try:
                controller, t_final = lab.design(**values)
            except ValueError as err:
                row["infeasible"] = str(err)
                rows.append(row)
                continue
            response = rl.simulate(controller.model, controller, values["step"], t_final, dt=web.DT)
            metrics = rl.step_metrics(response)
            poles = rl.closed_loop_transfer(controller.model, controller.lam, controller.outer).poles()
            row.update(law=_law(controller), t_final=t_final, metrics=_metrics(metrics),
                       violations=_violations(rl.PAPER_SPECIFICATION.violations(metrics)),
                       unstable=bool(np.any(poles.real >= 0)))
            rows.append(row)
            if k < 2:
                traces.append({"lab": name, "values": values, "t_final": t_final,
                               **{key: [float(f"{x:.12g}") for x in getattr(response, key)]
                                  for key in ("t", "z", "w", "u_cmd")}})
        points[name] = rows
    return points, traces


def lqr_cases() -> list[dict]:
    lab = LABS["lqr"]
    stops = {p.name: p.options for p in lab.parameters if p.options}
    cases = []
    rng = np.random.default_rng(11)
    for k in range(40):
        vehicle = list(rl.VEHICLES)[k % 3]
        q = [float(rng.choice(stops[name])) for name in ("q_depth", "q_speed")]
        q.append(float(rng.choice([s for s in stops["q_integral"] if s > 0])))
        R = float(rng.choice(stops["R"]))
        design = rl.lqr(vehicle, LAM, q, R)
        cases.append({"vehicle": vehicle, "lam": LAM, "Q": q, "R": R, "K": design.K.tolist(), "P": design.P.tolist()})
    return cases


def zn_cases() -> list[dict]:
    cases = []
    for vehicle in rl.VEHICLES:
        for lam in (0.02, 0.05, 0.1, 0.137, 0.3, 0.5):
            zn = rl.ziegler_nichols(vehicle, lam)
            cases.append({"vehicle": vehicle, "lam": lam, "L": zn.L, "T": zn.T, "K": zn.K,
                          "kp": zn.pid.kp, "ki": zn.pid.ki, "kd": zn.pid.kd})
    return cases


def pole_placement_cases() -> list[dict]:
    cases = []
    for vehicle in rl.VEHICLES:
        for omega_n, zeta, p3 in ((0.1, 1.0, 0.1), (0.65, 1.0, 38.0), (2.0, 0.3, 50.0), (0.01, 2.0, 0.01),
                                  (0.4, 0.7, 1.3)):
            K = rl.pole_placement(vehicle, LAM, pair_poles(omega_n, zeta, p3)).K
            cases.append({"vehicle": vehicle, "lam": LAM, "omega_n": omega_n, "zeta": zeta, "integral_pole": p3,
                          "K": K.tolist()})
    return cases


def _move(move) -> dict:
    return {"duration": move.duration, "accelerate_time": move.accelerate_time, "cruise_time": move.cruise_time,
            "brake_time": move.brake_time, "peak_speed": move.peak_speed, "kind": move.kind}


def _two_dof_special() -> list[dict]:
    default = LABS["two_dof"].defaults()
    points = [default, {**default, "robust": True},
              {**default, "thrust_margin": 0.0, "speed_margin": 0.0, "mismatch": "m x0.8, c x0.7"},
              {**default, "thrust_margin": 0.5, "speed_margin": 0.3, "lam": 4.0, "vehicle": "RRC"},
              {**default, "lam": 0.1, "step": 20.0, "vehicle": "NEROV", "robust": True},
              {**default, "step": 1.0, "mismatch": "m x1.2, c x1.3"}]
    for vehicle in rl.VEHICLES:
        best = rl.fastest_design(vehicle, robust=True)
        points.append({**default, "vehicle": vehicle, "thrust_margin": best.thrust_margin,
                       "speed_margin": best.speed_margin, "lam": best.lam, "robust": True,
                       "mismatch": "m x1.2, c x0.7"})
    return points


def two_dof_points(rng: np.random.Generator) -> tuple[list, list]:
    """The 2-DOF lab: rovlib's design at each point, run on the nominal plant and on the chosen mismatch."""
    lab = LABS["two_dof"]
    special = _two_dof_special()
    drawn = [{p.name: _draw(p, rng) for p in lab.parameters} for _ in range(POINTS_PER_LAB - len(special))]
    _vehicle_cycle(drawn)
    rows, traces = [], []
    for k, values in enumerate(special + drawn):
        values = {key: (round(v, 2) if key.endswith("margin") else v) for key, v in values.items()}
        vehicle = rl.get_vehicle(values["vehicle"])
        design = twodof.two_dof_design(vehicle, values["step"], thrust_margin=values["thrust_margin"],
                                       speed_margin=values["speed_margin"], lam=values["lam"],
                                       robust=values["robust"])
        plants = (vehicle, rl.mismatched_plants(vehicle)[MISMATCHES.index(values["mismatch"])])
        runs = [rl.simulate(p, design.controller, design.reference, design.t_final, dt=TWO_DOF_DT) for p in plants]
        metrics = [rl.step_metrics(run) for run in runs]
        rows.append({"values": values, "law": _law(design.controller), "t_final": design.t_final,
                     "move": _move(design.move), "minimum_time": design.minimum_time,
                     "metrics": [_metrics(m) for m in metrics],
                     "command_excess": [float(np.max(np.abs(run.u_cmd))) / run.vehicle.thrust_max - 1.0
                                        for run in runs],
                     "violations": [_violations(rl.PAPER_SPECIFICATION.violations(m)) for m in metrics]})
        if k < 2:
            traces.append({"values": values, "t_final": design.t_final,
                           **{key: [[float(f"{x:.12g}") for x in getattr(run, key)] for run in runs]
                              for key in ("t", "z", "w", "u_cmd", "r")}})
    return rows, traces


def minimum_time_cases() -> list[dict]:
    cases = []
    for vehicle in rl.VEHICLES.values():
        for distance in (0.05, 0.5, 2.0, 8.0, 20.0, 100.0):
            cases.append({"vehicle": vehicle.name, "distance": distance, "brake": None,
                          **_move(rl.minimum_time(vehicle, distance))})
            plants = rl.mismatched_plants(vehicle)
            for thrust_margin, speed_margin in ((0.1, 0.1), (0.3, 0.0)):
                move = twodof.shaped_move(vehicle, distance, thrust_margin, speed_margin, plants=plants)
                cases.append({"vehicle": vehicle.name, "distance": distance, "thrust_margin": thrust_margin,
                              "speed_margin": speed_margin, "brake": "robust", **_move(move)})
    return cases


# --- the sliding mode lab and the sampled loop (chapter 11) -----------------------------------------------------

def heave_step_cases() -> list[dict]:
    """`rovlib.simulation._heave_step` over every branch: up and down, below, at and above the force's terminal
    speed, stopping within the hold or not, a negative force, no force, a tiny force."""
    from rovlib.simulation import _heave_step

    cases = []
    for w0 in (-0.8, -0.3, -0.01, 0.0, 0.2, 0.6, 1.5):
        for force in (-90.0, -5.0, 0.0, 1e-20, 3.0, 40.0, 96.0):
            for h in (0.01, 0.1, 1.0, 5.0):
                dz, w = _heave_step(w0, force, 123.275, 72.5, h)
                cases.append({"w0": w0, "force": force, "mass": 123.275, "drag": 72.5, "h": h, "dz": dz, "w": w})
    return cases


def _sliding_special() -> list[dict]:
    default = LABS["sliding_mode"].defaults()
    return [default, {**default, "noise_std": 0.0}, {**default, "gain": 5.0},
            {**default, "boundary_layer": 0.3, "vehicle": "RRC"},
            {**default, "boundary_layer": 0.003, "noise_std": 0.05},
            {**default, "mass_factor": 0.8, "drag_factor": 0.4, "noise_std": 0.0},
            {**default, "lam": 2.0, "gain": 40.0, "vehicle": "NEROV"},
            {**default, "mass_spread": 0.0, "drag_spread": 0.0, "mass_factor": 1.5, "drag_factor": 1.7}]


def sliding_mode_points(rng: np.random.Generator) -> tuple[list, list]:
    """The sliding mode lab: its design at each point and both runs as `rovlib.labs.Lab` runs them."""
    from rovlib.labs.settings import SMC_LATE, sliding_summary

    lab = LABS["sliding_mode"]
    special = _sliding_special()
    drawn = [{p.name: _draw(p, rng) for p in lab.parameters} for _ in range(POINTS_PER_LAB - len(special))]
    _vehicle_cycle(drawn)
    spec = rl.PAPER_SPECIFICATION
    rows, traces = [], []
    for k, values in enumerate(special + drawn):
        try:
            design = lab.design(**values)
        except ValueError as err:
            rows.append({"values": values, "error": str(err)})
            continue
        c = design.controller
        runs = [rl.simulate(r.plant, r.controller, r.reference, design.t_final, sample_time=r.sample_time,
                            sensor=r.sensor) for r in design.runs]
        metrics = [rl.step_metrics(run, band=spec.band, hold=spec.hold) for run in runs]
        sliding = sliding_summary(c, runs)
        rows.append({"values": values, "cruise_speed": c.cruise_speed, "k_integral": c.k_integral,
                     "gain": c.disturbance_max + c.eta * c.mass_max, "minimum_time": design.minimum_time,
                     "metrics": [_metrics(m) for m in metrics],
                     "violations": [_violations(spec.violations(m)) for m in metrics],
                     "reach_time": _json(sliding.reach_time), "in_layer_pct": sliding.in_layer_pct,
                     "thrust_std": list(sliding.thrust_std), "late": SMC_LATE})
        if k < 2:
            traces.append({"values": values, **{key: [[float(x) for x in getattr(run, key)] for run in runs]
                                                for key in ("t", "z", "w", "u", "u_cmd", "integral")},
                           "s": sliding.s.tolist()})
    return rows, traces


# --- the real vehicle lab (chapter 10) -----------------------------------------------------------------------------

def _real_vehicle_special() -> list[dict]:
    default = LABS["real_vehicle"].defaults()
    hunting = {**default, "design": "PP, integral pole -0.01", "noise_std": 0.0, "deadband": 1.0, "lag": 0.5}
    return [default, {**default, "estimator": "difference"}, {**default, "estimator": "measured"}, hunting,
            {**hunting, "sample_time": 2.0, "lag": 0.0}, {**default, "design": "FLC", "noise_std": 0.0,
                                                          "deadband": 1.0},
            {**default, "noise_std": 0.05, "estimator": "kalman", "vehicle": "NEROV", "design": "LQR"},
            {**default, "sample_time": 2.0, "estimator": "difference", "vehicle": "RRC", "design": "PID"}]


def real_vehicle_points(rng: np.random.Generator) -> tuple[list, list]:
    """The real vehicle lab: its run at each point as `rovlib.labs.Lab` runs it, and the limit cycle it marks."""
    from rovlib.labs.settings import estimated_run, simulate_runs

    lab = LABS["real_vehicle"]
    special = _real_vehicle_special()
    drawn = [{p.name: _draw(p, rng) for p in lab.parameters} for _ in range(POINTS_PER_LAB - len(special))]
    _vehicle_cycle(drawn)
    spec = rl.PAPER_SPECIFICATION
    rows, traces = [], []
    for k, values in enumerate(special + drawn):
        try:
            design = lab.design(**values)
            run = simulate_runs(design)[0]
        except ValueError as err:
            rows.append({"values": values, "error": str(err)})
            continue
        m = rl.step_metrics(run, band=spec.band, hold=spec.hold)
        view = estimated_run(design.runs[0].sensor, run)
        cycle = view.cycle
        rows.append({"values": values, "t_final": design.t_final, "metrics": _metrics(m),
                     "violations": _violations(spec.violations(m)), "law": _law(design.controller),
                     "cycle": None if cycle is None else {"period": cycle.period, "depth_amplitude":
                                                          cycle.depth_amplitude, "command_amplitude":
                                                          cycle.command_amplitude, "cycles": cycle.cycles}})
        if k < 3:  # the three speed estimates at the default setting (200 s runs)
            traces.append({"values": values, **{key: [float(x) for x in getattr(run, key)]
                                                for key in ("t", "z", "w", "u", "u_cmd")},
                           "z_used": view.estimate.z.tolist(), "w_used": view.estimate.w.tolist()})
    return rows, traces


# --- the minimum-time lab -----------------------------------------------------------------------------------------

def minimum_time_points() -> list[dict]:
    """The minimum-time lab at 24 points (its own seed): rovlib's move (arcs, switch times), the vehicle's T_min, the
    law, the run length, and the metrics and verdict of `rovlib.simulate` of the design on the nominal plant; plus
    infeasible settings with rovlib's message."""
    lab = LABS["minimum_time"]
    rng = np.random.default_rng(7070)
    default = lab.defaults()
    special = [default, {**default, "thrust_fraction": 0.99, "speed_fraction": 0.99},
               {**default, "thrust_fraction": 0.1, "speed_fraction": 0.99, "step": 20.0, "vehicle": "RRC"},
               {**default, "step": 0.5, "vehicle": "NEROV"}, {**default, "speed_fraction": 0.1},
               {**default, "thrust_fraction": 1.0}, {**default, "speed_fraction": 0.0}, {**default, "step": 0.0}]
    drawn = [{p.name: _draw(p, rng) for p in lab.parameters} for _ in range(POINTS_PER_LAB + 3 - len(special))]
    _vehicle_cycle(drawn)
    rows = []
    for values in special + drawn:
        values = {key: (round(v, 2) if key.endswith("fraction") else v) for key, v in values.items()}
        try:
            design = lab.design(**values)
        except ValueError as err:
            rows.append({"values": values, "infeasible": str(err)})
            continue
        run = rl.simulate(design.plants[0], design.controller, design.reference, design.t_final, dt=design.dt)
        metrics = rl.step_metrics(run)
        rows.append({"values": values, "law": _law(design.controller), "t_final": design.t_final,
                     "move": {**_move(design.move), "switch_times": list(design.move.switch_times)},
                     "minimum_time": design.minimum_time, "metrics": _metrics(metrics),
                     "violations": _violations(rl.PAPER_SPECIFICATION.violations(metrics))})
    return rows


# --- the robustness lab ---------------------------------------------------------------------------------------------

def robustness_points() -> list[dict]:
    """The robustness lab at 30 points (its own seed; every design on every vehicle, the map's corners, trim errors
    both ways): rovlib's law, run length, T_min and, for each of the nominal and the true plant, the metrics and
    verdict of `rovlib.simulate` with the lab's disturbance; plus infeasible settings with rovlib's message."""
    lab = LABS["robustness"]
    rng = np.random.default_rng(9090)
    default = lab.defaults()
    special = [default, {**default, "design": "2-DOF"}, {**default, "design": "FLC", "vehicle": "RRC"},
               {**default, "design": "LQR", "mass_factor": 1.4, "drag_factor": 0.5, "disturbance": -10.0},
               {**default, "design": "PID", "mass_factor": 0.6, "drag_factor": 1.5, "disturbance": 10.0,
                "vehicle": "NEROV"},
               {**default, "design": "2-DOF", "mass_factor": 1.4, "drag_factor": 0.5, "disturbance": 3.0,
                "step": 20.0, "vehicle": "NEROV"},
               {**default, "mass_factor": 0.0}, {**default, "disturbance": 1e3}, {**default, "design": "MPC"}]
    drawn = [{p.name: _draw(p, rng) for p in lab.parameters} for _ in range(30 + 3 - len(special))]
    _vehicle_cycle(drawn)
    for k, values in enumerate(drawn):
        values["design"] = ROBUSTNESS_DESIGNS[k % len(ROBUSTNESS_DESIGNS)]
    rows = []
    for values in special + drawn:
        values = {key: (round(v, 2) if key in ("mass_factor", "drag_factor") else round(v, 1) if key in (
            "disturbance", "step") else v) for key, v in values.items()}
        try:
            design = lab.design(**values)
        except ValueError as err:
            rows.append({"values": values, "infeasible": str(err)})
            continue
        runs = [rl.simulate(p, design.controller, design.reference, design.t_final, dt=design.dt, disturbance=d)
                for p, d in zip(design.plants, design.disturbances)]
        metrics = [rl.step_metrics(run) for run in runs]
        rows.append({"values": values, "law": _law(design.controller), "t_final": design.t_final,
                     "minimum_time": design.minimum_time, "labels": list(design.labels),
                     "move": _move(design.move) if design.move is not None else None,
                     "metrics": [_metrics(m) for m in metrics],
                     "command_excess": [float(np.max(np.abs(run.u_cmd))) / run.vehicle.thrust_max - 1.0
                                        for run in runs],
                     "violations": [_violations(rl.PAPER_SPECIFICATION.violations(m)) for m in metrics]})
    return rows


def open_loop_points() -> dict:
    """The open-loop lab at 24 points (its own seed; every vehicle, up and down, no net force, a long run): the
    run of `rovlib.simulate` as the lab runs it (length, target, metrics), the closed form's terminal speed and t95,
    the full-thrust speed and whether the speed limit is reachable, and the lab's verdict text; one trace."""
    from rovlib.labs import open_loop

    lab = LABS["open_loop"]
    rng = np.random.default_rng(20261225)
    special = [{**lab.defaults(v), "vehicle": v} for v in rl.VEHICLES]
    special += [{"thrust_fraction": 0.0, "disturbance": 0.0, "mass_factor": 1.0, "drag_factor": 1.0, "vehicle": "SIRI"},
                {"thrust_fraction": 0.05, "disturbance": 4.5, "mass_factor": 1.5, "drag_factor": 0.5,
                 "vehicle": "RRC"},
                {"thrust_fraction": 0.05, "disturbance": 2.0, "mass_factor": 1.5, "drag_factor": 0.5,
                 "vehicle": "RRC"},
                {"thrust_fraction": 0.05, "disturbance": 4.8, "mass_factor": 1.0, "drag_factor": 1.0,
                 "vehicle": "SIRI"},
                {"thrust_fraction": -1.0, "disturbance": 20.0, "mass_factor": 0.5, "drag_factor": 1.5,
                 "vehicle": "NEROV"},
                {"thrust_fraction": 1.0, "disturbance": -20.0, "mass_factor": 0.5, "drag_factor": 0.5,
                 "vehicle": "SIRI"}]
    drawn = [{p.name: _draw(p, rng) for p in lab.parameters} for _ in range(POINTS_PER_LAB - len(special))]
    _vehicle_cycle(drawn)
    rows, trace = [], None
    for values in special + drawn:
        design = lab.design(**values)
        summary = open_loop.open_loop_summary(design)
        run = rl.simulate(design.plants[0], design.controller, design.reference, design.t_final, dt=design.dt,
                          disturbance=design.disturbances[0])
        metrics = _metrics(rl.step_metrics(run)) if design.reference != 0.0 else None
        closed = summary.closed_form
        rows.append({"values": values, "t_final": design.t_final, "target": design.reference, "metrics": metrics,
                     "terminal_speed": closed.terminal_speed, "t95": _json(closed.t95),
                     "full_thrust_speed": summary.full_thrust_speed, "limit_reachable": summary.limit_reachable,
                     "limit_fraction": _json(summary.limit_fraction),
                     "final": {"z": float(run.z[-1]), "w": float(run.w[-1])},
                     "verdict": open_loop.verdict_text(summary, design.t_final)})
        if trace is None:
            trace = {"values": values, "t": run.t.tolist(), "z": run.z.tolist(), "w": run.w.tolist()}
    return {"points": rows, "trace": trace}


def comparison_points() -> list[dict]:
    """The comparison lab (chapter 6) at every gain set, settling definition and vehicle (36 points; the printed
    gains on Table 1's 8 m step, the others on steps drawn with its own seed), plus infeasible settings: each design's law and the metrics and verdict of its run as
    `rovlib.labs.Lab` measures it (`rovlib.labs.settings.lab_runs` with the definition's band and hold)."""
    from rovlib.labs.comparison import GAIN_SETS, SETTLING_DEFINITIONS

    lab = LABS["comparison"]
    rng = np.random.default_rng(6060)
    step = next(p for p in lab.parameters if p.name == "step")
    # Table 1's 8 m step for the printed gains, a drawn step for the others; each under every definition
    steps = {(g, v): 8.0 if g == "printed" else round(_draw(step, rng), 1) for g in GAIN_SETS for v in rl.VEHICLES}
    grid = [{"gains": g, "settling": d, "step": steps[(g, v)], "vehicle": v}
            for g in GAIN_SETS for d in SETTLING_DEFINITIONS for v in rl.VEHICLES]
    default = lab.defaults()
    rows = []
    for values in grid + [{**default, "gains": "MPC"}, {**default, "settling": "1 % band"}]:
        try:
            design = lab.design(**values)
        except ValueError as err:
            rows.append({"values": values, "infeasible": str(err)})
            continue
        runs, metrics = lab_runs(design, design.specification)
        rows.append({"values": values, "labels": list(design.labels), "t_final": design.t_final,
                     "laws": [_law(run.controller) for run in design.runs], "printed": list(design.printed),
                     "band": design.specification.band, "hold": design.specification.hold,
                     "metrics": [_metrics(m) for m in metrics],
                     "command_excess": [float(np.max(np.abs(run.u_cmd))) / run.vehicle.thrust_max - 1.0
                                        for run in runs],
                     "violations": [_violations(design.specification.violations(m)) for m in metrics]})
    return rows


def main() -> None:
    rng = np.random.default_rng(20261215)
    points, traces = lab_points(rng)
    two_dof, two_dof_traces = two_dof_points(rng)
    fixtures = {"generated_by": "weblab/make_fixtures.py from rovlib", "config": web.config(), "points": points,
                "traces": traces, "lqr": lqr_cases(), "ziegler_nichols": zn_cases(),
                "pole_placement": pole_placement_cases(),
                "two_dof": {"points": two_dof, "traces": two_dof_traces, "minimum_time": minimum_time_cases()}}
    fixtures["minimum_time"] = minimum_time_points()
    fixtures["robustness"] = robustness_points()
    fixtures["comparison"] = comparison_points()
    sliding, sliding_traces = sliding_mode_points(np.random.default_rng(20261218))
    fixtures["sliding_mode"] = {"points": sliding, "traces": sliding_traces, "heave_steps": heave_step_cases()}
    vehicle_rows, vehicle_traces = real_vehicle_points(np.random.default_rng(20261219))
    fixtures["real_vehicle"] = {"points": vehicle_rows, "traces": vehicle_traces}
    fixtures["open_loop"] = open_loop_points()
    OUT.write_text(json.dumps(fixtures, separators=(",", ":")) + "\n", encoding="utf-8")
    counts = {name: len(rows) for name, rows in points.items()}
    print(f"wrote {OUT.relative_to(ROOT)}: points {counts}, two_dof {len(two_dof)}, {len(traces)} + "
          f"{len(two_dof_traces)} traces, {OUT.stat().st_size // 1024} kB")


if __name__ == "__main__":
    main()
