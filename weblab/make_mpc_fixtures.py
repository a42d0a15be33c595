"""Write the fixtures weblab/mpc.js and weblab/qp.js are tested against (weblab/mpc-fixtures.json), from rovlib.

Run from the repository root: ``python weblab/make_mpc_fixtures.py`` (some seconds; kept apart from
make_fixtures.py, which takes a minute). Everything in it is computed by rovlib: `rovlib.mpc` builds the QPs and
DAQP (`rovlib.mpc.solve_qp`) solves them, `rovlib.simulate` runs the loops.

What it holds:

* ``designs``: the parameters of each design used below (`design_parameters`: `rovlib.mpc.ModelPredictive`'s
  fields and the module's constants, what mpc.js builds its law from);
* ``problems``: two short-horizon QPs in full (H, f, A, b, E, e; one nominal, one robust and soft), to check the
  JavaScript builder entry by entry;
* ``qps``: QPs the book's designs solve along their 8 m step on each vehicle (the arguments of
  `ModelPredictive.problem`: z, w, r, trim, the speeds linearized along and soft), with DAQP's optimum and
  the optimal cost;
* ``runs``: whole closed loops by `rovlib.simulate` (SIRI, RRC and NEROV; nominal and robust designs; the nominal
  plant, the heaviest least draggy and the lightest most draggy mismatched ones; one with a constant
  disturbance; RRC's sampled at 1 s, whose horizon is half the book's): the thrust held at each sample, depth and
  speed, and `rovlib.step_metrics` with the specification's band and hold.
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
import rovlib.mpc as mpc  # noqa: E402
from rovlib.labs import mpc as mpc_lab, settings, web  # noqa: E402
from rovlib.twodof import MASS_FACTORS, DRAG_FACTORS, mismatched_plants  # noqa: E402

OUT = Path(__file__).with_name("mpc-fixtures.json")
DISTANCE = 8.0
T_FINAL = 60.0
QPS_PER_RUN = 12


def _vehicle(v) -> dict:
    return {"name": v.name, "mass": v.mass, "drag": v.drag, "thrust_max": v.thrust_max, "speed_max": v.speed_max}


def design_parameters(design: mpc.ModelPredictive) -> dict:
    """What mpc.js's modelPredictive takes (`rovlib.labs.web.mpc_parameters`, what the static config serves)."""
    return web.mpc_parameters(design)


def _qp(p: mpc.QuadraticProgram) -> dict:
    return {key: getattr(p, key).tolist() for key in ("H", "f", "A", "b", "E", "e")}


def _metrics(m) -> dict:
    clean = (lambda x: None if math.isnan(x) else float(x))
    return {"overshoot_pct": float(m.overshoot_pct), "settling_time": clean(m.settling_time),
            "peak_speed": float(m.peak_speed), "peak_thrust": float(m.peak_thrust),
            "saturated_fraction": float(m.saturated_fraction), "steady_state_error": float(m.steady_state_error)}


def record(design, plant, t_final, disturbance=0.0):
    """rovlib.simulate of the design on the plant, with the arguments of every QP it solved."""
    calls = []
    original = mpc.ModelPredictive.problem

    def recording(self, z, w, r, trim=0.0, speeds=None, soft=False):
        calls.append({"z": float(z), "w": float(w), "r": float(r), "trim": float(trim),
                      "speeds": None if speeds is None else [float(s) for s in speeds], "soft": bool(soft)})
        return original(self, z, w, r, trim, speeds, soft)

    mpc.ModelPredictive.problem = recording
    try:
        response = rl.simulate(plant, design, rl.step(DISTANCE), t_final, disturbance=disturbance)
    finally:
        mpc.ModelPredictive.problem = original
    return response, calls


# the kernel lab's settings the static lab is checked at: its defaults per vehicle (RRC at 0.75 s, as the kernel lab
# starts it), a robust run on a mismatched noisy plant, a short horizon, and a setting over the work limit
LAB_SETTINGS = ({}, {"vehicle": "NEROV"}, {"vehicle": "RRC"},
                {"robust": True, "mass_factor": 1.2, "drag_factor": 0.7, "noise_std": 0.01, "plan_time": 10.0},
                {"vehicle": "NEROV", "robust": True, "effort_weight": 0.5, "sample_time": 0.75, "plan_time": 200.0},
                {"horizon": 12.0, "plan_time": 0.0}, {"horizon": 80.0, "sample_time": 0.25})
LAB_NOISE = 400


def lab_cases() -> dict:
    """The MPC lab (`rovlib.labs.mpc`, the kernel lab's design, run and plan) at `LAB_SETTINGS`, with the
    configuration the static lab reads (``mpc``, the seeded unit noise)."""
    lab = mpc_lab.MPC_LAB
    cases = []
    for change in LAB_SETTINGS:
        vehicle = change.get("vehicle", "SIRI")
        values = {**lab.defaults(vehicle), **change}
        case = {"values": values}
        try:
            design = lab.design(**values)
        except ValueError as err:
            cases.append({**case, "error": str(err)})
            continue
        response = settings.simulate_runs(design)[0]
        plan = mpc_lab.plan_at(design, response)
        case.update(t=response.t.tolist(), z=response.z.tolist(), u=response.u.tolist(),
                    metrics=_metrics(rl.step_metrics(response)),
                    violations=[v.clause.value for v in rl.PAPER_SPECIFICATION.violations(rl.step_metrics(response))],
                    holds=design.controller.horizon,
                    plan=None if plan is None else {k: getattr(plan, k).tolist() for k in ("t", "z", "w", "v", "u")}
                    | {"cost": plan.cost})
        cases.append(case)
    return {"mpc": web._mpc(), "noise": rl.Sensor(1.0, mpc_lab.MPC_SEED).depth_noise(LAB_NOISE).tolist(),
            "cases": cases}


def main() -> None:
    spec = rl.PAPER_SPECIFICATION
    designs, qps, runs = {}, [], []
    small = {"nominal": mpc.ModelPredictive(rl.SIRI, 0.5, 12, False, 0.0, 1e-6, overshoot_allowance=0.01),
             "robust": mpc.mpc_design(rl.RRC, 2.0, robust=True, horizon=12)}
    problems = []
    for name, design in small.items():
        designs[f"small-{name}"] = design_parameters(design)
        speeds = list(np.linspace(0.3, -0.1, design.horizon))
        args = {"z": 0.4, "w": 0.3, "r": 2.0, "trim": 1.5, "speeds": speeds, "soft": True}
        problems.append({"design": f"small-{name}", "args": args,
                         "qp": _qp(design.problem(args["z"], args["w"], args["r"], args["trim"], speeds, True))})
    for vehicle in (rl.SIRI, rl.RRC, rl.NEROV):
        heavy = mismatched_plants(vehicle, [max(MASS_FACTORS)], [min(DRAG_FACTORS)])[0]
        light = mismatched_plants(vehicle, [min(MASS_FACTORS)], [max(DRAG_FACTORS)])[0]
        # the book's designs' QPs on every vehicle; whole runs only where Node runs them in seconds (RRC's book
        # design, 108 variables, takes a minute a run: bench/mpc.py measures it; its runs here are sampled at 1 s)
        cases = {rl.SIRI: [("nominal", vehicle, 0.0, 0.5), ("robust", vehicle, 0.0, 0.5),
                           ("robust", heavy, 0.0, 0.5), ("nominal", light, 0.0, 0.5), ("robust", vehicle, 5.0, 0.5)],
                 rl.RRC: [("nominal", vehicle, 0.0, 0.5), ("robust", vehicle, 0.0, 0.5),
                          ("nominal", vehicle, 0.0, 1.0), ("robust", heavy, 0.0, 1.0)],
                 rl.NEROV: [("nominal", vehicle, 0.0, 0.5), ("robust", vehicle, 0.0, 0.5),
                            ("robust", heavy, 0.0, 0.5), ("nominal", light, 0.0, 0.5)]}[vehicle]
        for kind, plant, disturbance, sample_time in cases:
            key = f"{vehicle.name}-{kind}" + ("" if sample_time == 0.5 else f"-T{sample_time:g}")
            design = mpc.mpc_design(vehicle, DISTANCE, robust=kind == "robust", sample_time=sample_time)
            designs[key] = design_parameters(design)
            t_final = 120.0 if disturbance else T_FINAL * max(1.0, rl.minimum_time(vehicle, DISTANCE).duration / 20)
            response, calls = record(design, plant, t_final, disturbance)
            metrics = rl.step_metrics(response, band=spec.band, hold=spec.hold)
            run = {"design": key, "plant": _vehicle(plant), "disturbance": disturbance, "t_final": t_final,
                   "distance": DISTANCE, "t": response.t.tolist(), "u": response.u.tolist(),
                   "u_cmd": response.u_cmd.tolist(), "z": response.z.tolist(), "w": response.w.tolist(),
                   "metrics": _metrics(metrics), "band": spec.band, "hold": spec.hold, "qps": len(calls)}
            if not (vehicle is rl.RRC and sample_time == 0.5):
                runs.append(run)
            if plant is vehicle and not disturbance and sample_time == 0.5:
                # QPs spread over the move and the rest after it, every linearization
                picks = np.unique(np.linspace(0, len(calls) - 1, QPS_PER_RUN).round().astype(int))
                for k in picks:
                    args = calls[int(k)]
                    p = design.problem(args["z"], args["w"], args["r"], args["trim"], args["speeds"],
                                       args["soft"])
                    solution = mpc.solve_qp(p)
                    x = None if solution is None else solution[0]
                    qps.append({"design": key, "args": args, "x": None if x is None else x.tolist(),
                                "objective": None if x is None else float(0.5 * x @ p.H @ x + p.f @ x),
                                "variables": int(p.H.shape[0]), "rows": int(p.A.shape[0] + p.E.shape[0])})
    fixtures = {"designs": designs, "problems": problems, "qps": qps, "runs": runs, "lab": lab_cases()}
    OUT.write_text(json.dumps(fixtures, separators=(",", ":")) + "\n", encoding="utf-8")
    print(f"wrote {OUT.relative_to(ROOT)}: {len(qps)} QPs, {len(runs)} runs, {OUT.stat().st_size / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
