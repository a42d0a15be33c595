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
from rovlib.twodof import MASS_FACTORS, DRAG_FACTORS, mismatched_plants  # noqa: E402

OUT = Path(__file__).with_name("mpc-fixtures.json")
DISTANCE = 8.0
T_FINAL = 60.0
QPS_PER_RUN = 12


def _vehicle(v) -> dict:
    return {"name": v.name, "mass": v.mass, "drag": v.drag, "thrust_max": v.thrust_max, "speed_max": v.speed_max}


def design_parameters(design: mpc.ModelPredictive) -> dict:
    """What mpc.js's modelPredictive takes: the design's fields and rovlib.mpc's constants."""
    return {"model": _vehicle(design.model), "sample_time": design.sample_time, "horizon": design.horizon,
            "robust": design.robust, "thrust_margin": design.thrust_margin, "speed_margin": design.speed_margin,
            "depth_weight": design.depth_weight, "speed_weight": design.speed_weight,
            "effort_weight": design.effort_weight, "k_integral": design.k_integral,
            "integral_band": design.integral_band, "overshoot_allowance": design.overshoot_allowance,
            "mass_error": design.mass_error, "drag_error": design.drag_error, "iterations": mpc.ITERATIONS,
            "slack_weight": mpc.SLACK_WEIGHT, "tightening_samples": mpc.TIGHTENING_SAMPLES,
            "integral_speed": mpc.INTEGRAL_SPEED}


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
    fixtures = {"designs": designs, "problems": problems, "qps": qps, "runs": runs}
    OUT.write_text(json.dumps(fixtures, separators=(",", ":")) + "\n", encoding="utf-8")
    print(f"wrote {OUT.relative_to(ROOT)}: {len(qps)} QPs, {len(runs)} runs, {OUT.stat().st_size / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
