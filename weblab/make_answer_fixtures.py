"""Write the fixtures the answer boxes' checks are tested against (weblab/answers-fixtures.json), computed in Python.

Run from the repository root: ``python weblab/make_answer_fixtures.py`` (a few seconds). The Node tests
(``node --test weblab/``, ``weblab/answers.test.js``) read it. What it holds:

* ``hashes``: PBKDF2-HMAC-SHA256 digests of texts by `hashlib.pbkdf2_hmac` with the contract's salt (label, part and,
  for an expression's point, its index), the oracle of the page's WebCrypto hashing;
* ``spec``: a chapter's answer spec written by the contract's rules with hashlib (every kind: numbers with other
  units and mistakes, an expression with aliases and a mistake, single and multiple choices, a design on the FLC
  lab), and ``student``: the same spec with every key removed;
* ``design``: the FLC lab's metrics at a few settings by `rovlib.simulate` and `rovlib.step_metrics`, with whether
  each meets the design part's goal: the oracle of the design check, which runs the page's engine.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import rovlib as rl  # noqa: E402
from rovlib.labs import web  # noqa: E402
from rovlib.labs.settings import LABS  # noqa: E402

OUT = Path(__file__).with_name("answers-fixtures.json")
ITERATIONS = 2000
CHAPTER = "00-fixture"


def digest(label: str, part: str, text: str, suffix: str = "", iterations: int = ITERATIONS) -> str:
    salt = f"rovlib-answers|{label}|{part}{suffix}".encode()
    return hashlib.pbkdf2_hmac("sha256", text.encode(), salt, iterations, dklen=16).hex()


def buckets_hashes(label: str, part: str, value: float, q: str, width: int) -> list[str]:
    b0 = math.floor(value / float(q) + 0.5)
    return [digest(label, part, str(b)) for b in range(b0 - width, b0 + width + 1)]


def number(label, name, value, q, *, unit, width=1, units=(), mistakes=(), prompt="", hints=()):
    return {"name": name, "kind": "number", "prompt": prompt, "unit": unit, "hints": list(hints),
            "key": f"{value:g}", "q": q, "width": width, "hashes": buckets_hashes(label, name, value, q, width),
            "units": [{"unit": u, "per": per} for u, per in units],
            "mistakes": [{"value": f"{v:g}", "hashes": buckets_hashes(label, name, v, q, width), "feedback": f}
                         for v, f in mistakes]}


def six_digits(value: float) -> str:
    return f"{10.0 ** (math.floor(math.log10(abs(value))) - 5):.0e}"


def expression(label, name, key, function, symbols, points, *, aliases=None, mistakes=(), unit="", prompt=""):
    values = [function(**p) for p in points]
    q = [six_digits(v) for v in values]

    def hashes(f):
        return [digest(label, name, str(math.floor(f(**p) / float(qi) + 0.5)), f"|{i}")
                for i, (p, qi) in enumerate(zip(points, q))]

    return {"name": name, "kind": "expression", "prompt": prompt, "unit": unit, "hints": [], "key": key,
            "symbols": list(symbols), "aliases": aliases or {}, "points": points, "q": q, "hashes": hashes(function),
            "mistakes": [{"value": v, "hashes": hashes(f), "feedback": fb} for v, f, fb in mistakes]}


def choice(label, name, options, key, *, multiple=False, feedback=None, prompt=""):
    return {"name": name, "kind": "choice", "prompt": prompt, "unit": "", "hints": [], "multiple": multiple,
            "options": [{"id": i, "text": t} for i, t in options.items()],
            "hash": digest(label, name, ",".join(sorted(key))), "feedback": feedback or {}, "key": sorted(key)}


GOAL = [("settling_time", "<=", 60.0, "s", "2 % settling time at most 60 s"),
        ("saturated_fraction", "==", 0.0, "", "the thrust never saturates")]
FIXED = {"vehicle": "RRC", "step": 8.0}


def flc_metrics(lam: float) -> dict:
    lab = LABS["flc"]
    values = {**lab.defaults(FIXED["vehicle"]), **FIXED, "lam": lam}
    controller, t_final = lab.design(**values)
    m = rl.step_metrics(rl.simulate(controller.model, controller, values["step"], t_final, dt=web.DT))
    metrics = {"settling_time": float(m.settling_time), "saturated_fraction": float(m.saturated_fraction),
               "overshoot_pct": float(m.overshoot_pct)}
    ops = {"<=": lambda a, b: a <= b, "==": lambda a, b: a == b}
    return {"lam": lam, "metrics": metrics, "meets": all(ops[op](metrics[k], v) for k, op, v, _, _ in GOAL)}


def spec() -> dict:
    t95 = 21.3
    exercises = [
        {"label": "ex-00-t95", "parts": [number(
            "ex-00-t95", "t95", t95, "0.1", unit="s", units=[("min", 1 / 60), ("ms", 1000.0)], prompt="t95 of SIRI",
            hints=["Solve 0.95 = tanh(c v t / m) for t.", "t = m/(c v) artanh(0.95)."],
            mistakes=[(2.17, "the drag is missing: that is m/(c v), one time constant")])]},
        {"label": "ex-00-speeds", "parts": [
            number("ex-00-speeds", "down", 1.234, "0.001", unit="m/s", prompt="diving"),
            number("ex-00-speeds", "up", -0.987, "0.001", unit="m/s", prompt="rising"),
            choice("ex-00-speeds", "helps", {"a": "the dive", "b": "the rise"}, ["a"],
                   feedback={"b": "the extra weight pulls down"}, prompt="the imbalance helps")]},
        {"label": "ex-00-formula", "parts": [expression(
            "ex-00-formula", "t95", "m/(c*v)*atanh(0.95)", lambda m, c, lam: m / (c * lam) * math.atanh(0.95),
            ["m", "c", "lam"], [{"m": 123.3, "c": 45.6, "lam": 0.9}, {"m": 80.0, "c": 20.0, "lam": 1.7},
                                {"m": 10.5, "c": 3.25, "lam": 0.25}],
            aliases={"lambda": "lam", "\u03bb": "lam"}, unit="s", prompt="t95",
            mistakes=[("m/(c*lam)", lambda m, c, lam: m / (c * lam), "one time constant: the artanh is missing")])]},
        {"label": "ex-00-pick", "parts": [choice(
            "ex-00-pick", "stable", {"a": "lambda = 0.1", "b": "lambda = -0.1", "c": "lambda = 0.5",
                                     "d": "lambda = 0"}, ["a", "c"], multiple=True,
            feedback={"b": "a negative gain puts the pole in the right half plane"})]},
        {"label": "ex-00-lab", "parts": [{
            "name": "setting", "kind": "design", "prompt": "lambda", "unit": "", "hints": [], "lab": "flc",
            "fixed": FIXED, "controls": ["lam"], "key": {"lam": 0.1},
            "goal": [{"metric": k, "op": op, "value": v, "unit": u, "run": 0, "text": t} for k, op, v, u, t in GOAL]}]},
    ]
    return {"version": 1, "chapter": CHAPTER, "edition": "full", "iterations": ITERATIONS, "exercises": exercises}


def student(full: dict) -> dict:
    out = copy.deepcopy(full)
    out["edition"] = "student"
    for exercise in out["exercises"]:
        for part in exercise["parts"]:
            part.pop("key", None)
            for mistake in part.get("mistakes", []):
                mistake.pop("value", None)
    return out


def main() -> None:
    texts = [("ex-01-t95", "t95", "213", ""), ("ex-01-t95", "t95", "-5", ""), ("ex-01-t95", "t95", "0", ""),
             ("ex-02-speed-loop", "u", "12345678901234567890", "|2"), ("ex-\u03bb", "\u03bb", "\u03bb", "|0"),
             ("ex-03-scaling", "faster", "a,c", "")]
    full = spec()
    fixtures = {
        "iterations": ITERATIONS,
        "hashes": [{"label": a, "part": b, "text": t, "suffix": s, "iterations": n, "hex": digest(a, b, t, s, n)}
                   for a, b, t, s in texts for n in (1, ITERATIONS)],
        "spec": full, "student": student(full),
        "design": [flc_metrics(lam) for lam in (0.05, 0.07, 0.1, 0.2, 0.4)],
    }
    OUT.write_text(json.dumps(fixtures, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
