"""Checkable exercises: the verdicts of `rovlib.exercises` against independent oracles.

The hashes are recomputed here with hashlib from the contract's definition, the expressions' equivalents are
written by hand, and the design clause is checked against the FLC's analytic peak speed R lam / e.
"""

import hashlib
import json
import math

import pytest

import rovlib as rl
from rovlib import exercises as ex


@pytest.fixture()
def spec():
    prose = rl.Prose(glue=False)
    prose("t95", 21.34, ".1f")
    prose("small", 0.01234, ".4f")
    prose("pct", 0.62, ".2f")
    answers = ex.Answers(prose, "99-test")
    answers.number("ex-99-num", "t95", "t95", unit="s", prompt="t95", mistakes={"the drag is missing": 30.0})
    answers.number("ex-99-unit", "offset", "small", unit="m", prompt="offset")
    answers.number("ex-99-pct", "overshoot", "pct", unit="%", prompt="overshoot")
    answers.expression("ex-99-expr", "t", "m/(c*v)*atanh(0.95)", symbols={"m": (50, 200), "c": (10, 100),
                                                                           "v": (0.1, 1)}, prompt="t95",
                       mistakes={"tanh, not its inverse": "m/(c*v)*tanh(0.95)"})
    answers.expression("ex-99-lam", "u", "m*lam**2*r", symbols={"m": (50, 200), "lam": (0.05, 1), "r": (1, 10)},
                       prompt="initial thrust")
    answers.choice("ex-99-choice", "which", options={"a": "mass", "b": "drag", "c": "both"}, key="b",
                   prompt="Which?", feedback={"a": "the mass drops out"})
    answers.choice("ex-99-many", "which", options={"a": "A", "b": "B", "c": "C"}, key=["a", "c"], prompt="Which?")
    answers.number("ex-99-two", "first", "t95", unit="s", prompt="first")
    answers.number("ex-99-two", "second", "small", unit="m", prompt="second")
    return answers.publish(display=False)


def test_hash_is_pbkdf2_of_the_bucket(spec):
    part = spec["exercises"][0]["parts"][0]
    salt = b"rovlib-answers|ex-99-num|t95"
    expected = [hashlib.pbkdf2_hmac("sha256", str(b).encode(), salt, ex.ITERATIONS, 16).hex() for b in (212, 213, 214)]
    assert part["hashes"] == expected
    assert part["q"] == "0.1" and part["key"] == "21.3"


@pytest.mark.parametrize("typed, correct, feedback", [
    ("21.3", True, "right"), ("21.2", True, "right"), ("21,4 s", True, "right"), ("2.13e1", True, "right"),
    ("21.5", False, "not right"), ("21300 ms", True, "right"), ("0.355 min", True, "right"),
    ("21300", False, "right in ms: the exercise asks for s"), ("30", False, "the drag is missing"),
    ("21.3 h", False, "unknown unit h: give the number in s"), ("abc", False, None), (21.3, True, "right"),
])
def test_number(spec, typed, correct, feedback):
    verdict = ex.check("ex-99-num", typed)
    assert verdict.correct is correct
    if feedback:
        assert verdict.feedback == feedback
    else:
        assert verdict.feedback.startswith("could not read a number")


def test_other_units(spec):
    assert ex.check("ex-99-unit", "12.3 mm").correct
    assert ex.check("ex-99-unit", "12.3").feedback == "right in mm: the exercise asks for m"
    assert ex.check("ex-99-unit", "1.23 cm").correct
    assert ex.check("ex-99-pct", "0.0062").feedback == "right as a fraction: the exercise asks for %"
    assert ex.check("ex-99-pct", "0.62 %").correct


def test_expression(spec):
    for typed in ("m/(c*v)*atanh(0.95)", "atanh(19/20) * m / (v*c)", "m*artanh(0.95)/(c*v)",
                  "m/(c v)*0.5*ln(1.95/0.05)".replace("c v", "c*v")):
        assert ex.check("ex-99-expr", typed).correct, typed
    assert ex.check("ex-99-expr", "m/(c*v)*tanh(0.95)").feedback == "tanh, not its inverse"
    assert not ex.check("ex-99-expr", "m/c*atanh(0.95)").correct
    assert ex.check("ex-99-expr", "m/(q*v)").feedback.startswith("unknown name q")
    assert ex.check("ex-99-expr", "m/(c*v").feedback.startswith("could not read the expression")
    assert ex.check("ex-99-expr", "__import__('os')").feedback.startswith("could not read the expression")
    assert ex.check("ex-99-lam", "m*lambda^2*r").correct and ex.check("ex-99-lam", "r*m*λ**2").correct


def test_choice(spec):
    assert ex.check("ex-99-choice", "b").correct
    assert ex.check("ex-99-choice", "a").feedback == "the mass drops out"
    assert ex.check("ex-99-choice", "c").feedback == "not right"
    assert ex.check("ex-99-many", ["c", "a"]).correct
    assert not ex.check("ex-99-many", ["a"]).correct


def test_several_parts(spec):
    verdict = ex.check("ex-99-two", {"first": "21.3", "second": "0.0123"})
    assert verdict.correct and [p.correct for p in verdict.parts] == [True, True]
    verdict = ex.check("ex-99-two", ["21.3", "0.02"])
    assert not verdict.correct and verdict.feedback == "1 of 2 right"
    assert ex.check("ex-99-two", {"first": "21.3"}).parts[1].feedback == "no answer given for second"
    with pytest.raises(ValueError, match="values names 'third'"):
        ex.check("ex-99-two", {"first": "1", "third": "2"})


def test_student_spec_checks_the_same_without_keys(spec):
    student = ex.student_spec(spec)
    text = json.dumps(student)
    assert '"key"' not in text and '"value"' not in text
    answers = ["21.3", "21.6", "21300", "30"]
    full = [ex.check("ex-99-num", a) for a in answers]
    ex.register(student)
    assert [ex.check("ex-99-num", a) for a in answers] == full
    assert ex.check("ex-99-expr", "atanh(0.95)*m/(c*v)").correct


def test_design_against_the_analytic_peak_speed():
    prose = rl.Prose(glue=False)
    answers = ex.Answers(prose, "99-design")
    # the FLC's peak speed on a step R is R lam / e: RRC's 0.2 m/s limit on 8 m binds at lam = e 0.2 / 8
    bound = math.e * rl.RRC.speed_max / 8.0
    answers.design("ex-99-design", "lam", lab="flc", fixed={"vehicle": "RRC", "step": 8.0}, controls=["lam"],
                   goal=[("peak_speed", "<=", rl.RRC.speed_max)], key={"lam": 0.95 * bound}, prompt="lambda")
    answers.publish(display=False)
    assert ex.check("ex-99-design", {"lam": 0.9 * bound}).correct
    verdict = ex.check("ex-99-design", {"lam": 1.1 * bound})
    assert not verdict.correct and "peak speed <= 0.2 m/s (reached 0.22" in verdict.feedback
    assert ex.check("ex-99-design", {"kp": 1.0}).feedback.startswith("the lab cannot run this setting")
    with pytest.raises(ValueError, match="does not meet the goal"):
        answers.design("ex-99-design", "bad", lab="flc", fixed={"vehicle": "RRC", "step": 8.0}, controls=["lam"],
                       goal=[("peak_speed", "<=", 0.2)], key={"lam": 1.2 * bound}, prompt="lambda")


def test_unknown_label_is_a_clear_error():
    with pytest.raises(ValueError, match="run the chapter's cells"):
        ex.check("ex-98-nothing", "1")
