"""Write the fixtures the answer boxes' checks are tested against (weblab/answers-fixtures.json), computed in Python.

Run from the repository root: ``python weblab/make_answer_fixtures.py`` (a few seconds). The Node tests
(``node --test weblab/``, ``weblab/answers.test.js``) read it. What it holds:

* ``hashes``: PBKDF2-HMAC-SHA256 digests of texts by `hashlib.pbkdf2_hmac` with the contract's salt (label, part and,
  for an expression's point, its index), the oracle of the page's WebCrypto hashing;
* ``spec``: a chapter's answer spec written by `rovlib.exercises.Answers` (every kind: numbers with other units and
  mistakes, an expression with aliases and a mistake, single and multiple choices, a design on the FLC lab), and
  ``student``: `rovlib.exercises.student_spec` of it;
* ``cases``: readers' answers with the verdict `rovlib.exercises.check` gives (correct, each part's feedback), which
  the page must give too, on both specs;
* ``design``: the FLC lab's metrics at a few settings by `rovlib.simulate` and `rovlib.step_metrics`, with whether
  each meets the design part's goal.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import rovlib as rl  # noqa: E402
from rovlib import exercises  # noqa: E402
from rovlib.labs import web  # noqa: E402
from rovlib.labs.settings import LABS  # noqa: E402

OUT = Path(__file__).with_name("answers-fixtures.json")
ITERATIONS = 2000
CHAPTER = "00-fixture"
GOAL = [("settling_time", "<=", 60.0), ("saturated_fraction", "==", 0.0)]
FIXED = {"vehicle": "RRC", "step": 8.0}


def digest(label: str, part: str, text: str, suffix: str = "", iterations: int = ITERATIONS) -> str:
    salt = f"rovlib-answers|{label}|{part}{suffix}".encode()
    return hashlib.pbkdf2_hmac("sha256", text.encode(), salt, iterations, dklen=16).hex()


def flc_metrics(lam: float) -> dict:
    lab = LABS["flc"]
    values = {**lab.defaults(FIXED["vehicle"]), **FIXED, "lam": lam}
    controller, t_final = lab.design(**values)
    m = rl.step_metrics(rl.simulate(controller.model, controller, values["step"], t_final, dt=web.DT))
    metrics = {"settling_time": float(m.settling_time), "saturated_fraction": float(m.saturated_fraction)}
    return {"lam": lam, "metrics": metrics, "meets": metrics["settling_time"] <= 60.0
            and metrics["saturated_fraction"] == 0.0}


def spec() -> dict:
    prose = rl.Prose(glue=False)
    prose("t95", 21.34, ".1f")
    prose("down", 1.2344, ".3f")
    prose("up", -0.9871, ".3f")
    prose("share", 37.5, ".1f")
    answers = exercises.Answers(prose, CHAPTER, iterations=ITERATIONS)
    answers.number("ex-00-t95", "t95", "t95", unit="s", prompt="t95 of SIRI",
                   hints=["Solve 0.95 = tanh(c v t / m) for t.", "t = m/(c v) artanh(0.95)."],
                   mistakes={"the drag is missing: that is m/(c v), one time constant": 2.17})
    answers.number("ex-00-speeds", "down", "down", unit="m/s", prompt="diving",
                   mistakes={"the buoyancy is counted twice": 0.5})
    answers.number("ex-00-speeds", "up", "up", unit="m/s", prompt="rising")
    answers.choice("ex-00-speeds", "helps", options={"a": "the dive", "b": "the rise"}, key="a",
                   feedback={"b": "the extra weight pulls down"}, prompt="the imbalance helps")
    answers.number("ex-00-share", "share", "share", unit="%", prompt="share of the move")
    answers.expression("ex-00-formula", "t95", "m/(c*lam)*atanh(0.95)", unit="s", prompt="t95",
                       symbols={"m": (10.0, 200.0), "c": (5.0, 60.0), "lam": (0.1, 2.0)},
                       mistakes={"one time constant: the artanh is missing": "m/(c*lam)"})
    answers.choice("ex-00-pick", "stable", options={"a": "lambda = 0.1", "b": "lambda = -0.1", "c": "lambda = 0.5",
                                                    "d": "lambda = 0"}, key=["a", "c"], prompt="stable gains",
                   feedback={"b": "a negative gain puts the pole in the right half plane"})
    answers.design("ex-00-lab", "setting", lab="flc", fixed=FIXED, controls=["lam"], goal=GOAL, key={"lam": 0.1},
                   prompt="lambda")
    return answers.publish(display=False)


CASES = [
    ("ex-00-t95", v) for v in ["21.3", "21,3", "2.13e1", "21.3 s", "21.25", "21.44", "0.355 min", "21300 ms", "21.3s",
                               "21.46", "21.1", "-21.3", "213", "2.17", "2,17 s", "21300", "21.3 h", "twenty", "",
                               " \u221221.3 ", "+21.3", ".5", 21.3]
] + [
    ("ex-00-speeds", {"down": "1.234", "up": "-0.987 m/s", "helps": "a"}), ("ex-00-speeds", ["1.234", "0.987", "b"]),
    ("ex-00-speeds", {"down": "1234 mm/s", "up": "-98.7 cm/s", "helps": "a"}), ("ex-00-speeds", {"down": "1.234"}),
    ("ex-00-speeds", ["0.503", "-0.987", "a"]), ("ex-00-speeds", ["0.5004", "-0.987", "a"]),
    ("ex-00-speeds", ["501 mm/s", "-0.987", "a"]),
    ("ex-00-speeds", ["4.44 km/h", "-0.987", "a"]), ("ex-00-share", "37.5 %"), ("ex-00-share", "0.375"),
    ("ex-00-share", "0.375 fraction"), ("ex-00-share", "37.5"),
] + [
    ("ex-00-formula", v) for v in [
        "m/(c*lam)*atanh(0.95)", "m/(c*\u03bb)*artanh(0.95)", "atanh(0.95) * m / c / lambda", "m*(c*lam)^-1*atanh(0.95)",
        "m/(c*lam)*log((1 + 0.95)/(1 - 0.95))/2", "m/(c*lam)*atanh(0.95)*(-1)^2", "m/(c*lam)*atanh(0.95)*(2^3^2/2^9)",
        "exp(ln(m))/(c*lam)*atanh(0.95)", "m/(c*lam)*atanh(0.95)*-1^2", "m/(c*lam)*atanh(0.9)", "m/(c*lam)",
        "m/(q*lam)", "m/(c*", "2 m", "m == c", "[m]", "m/(c - c)", "sqrt(-m)", "", "m ** 2 / c", "pi*e*m/c",
        "abs(-m)/(c*lam)*atanh(0.95)", "m/(c*lam)*tanh(atanh(0.95))*atanh(0.95)/0.95"]
] + [
    ("ex-00-pick", v) for v in [["c", "a"], ["a"], ["a", "b", "c"], ["b", "a"], [], ["z"], "a"]
] + [
    ("ex-00-lab", v) for v in [{"lam": 0.1}, {"lam": 0.07}, {"lam": 0.4}, {"setting": {"lam": 0.2}}, {"lam": 0.05},
                               {"lam": 0.1, "vehicle": "SIRI"}, {}, "0.1"]
]


def verdict(label: str, values) -> dict:
    v = exercises.check(label, values)
    return {"label": label, "values": values, **dataclasses.asdict(v)}


def main() -> None:
    texts = [("ex-01-t95", "t95", "213", ""), ("ex-01-t95", "t95", "-5", ""), ("ex-01-t95", "t95", "0", ""),
             ("ex-02-speed-loop", "u", "12345678901234567890", "|2"), ("ex-\u03bb", "\u03bb", "\u03bb", "|0"),
             ("ex-03-scaling", "faster", "a,c", "")]
    full = spec()
    fixtures = {
        "iterations": ITERATIONS,
        "hashes": [{"label": a, "part": b, "text": t, "suffix": s, "iterations": n, "hex": digest(a, b, t, s, n)}
                   for a, b, t, s in texts for n in (1, ITERATIONS)],
        "spec": full, "student": exercises.student_spec(full),
        "cases": [verdict(label, values) for label, values in CASES],
        "design": [flc_metrics(lam) for lam in (0.05, 0.07, 0.1, 0.2, 0.4)],
    }
    OUT.write_text(json.dumps(fixtures, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
