"""The answer boxes' fixtures (weblab/answers-fixtures.json) are today's rovlib.exercises: the spec it builds and
the verdicts it gives. The Node tests (weblab/answers.test.js, run by tests/test_labs_web.py) check the page's
JavaScript against them; a stale file would let the two drift apart unseen."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "weblab" / "answers-fixtures.json"


def writer():
    spec = importlib.util.spec_from_file_location("make_answer_fixtures", ROOT / "weblab" / "make_answer_fixtures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_answer_fixtures_are_current() -> None:
    """Rerun ``python weblab/make_answer_fixtures.py`` when this fails."""
    stored = json.loads(FIXTURES.read_text(encoding="utf-8"))
    make = writer()
    assert make.spec() == stored["spec"], "weblab/answers-fixtures.json is stale: run weblab/make_answer_fixtures.py"
    for case in stored["cases"]:
        now = json.loads(json.dumps(dataclasses.asdict(make.exercises.check(case["label"], case["values"]))))
        assert {**case, **now} == case, (case["label"], case["values"], now)


def test_answer_fixtures_cover_every_kind_and_both_verdicts() -> None:
    stored = json.loads(FIXTURES.read_text(encoding="utf-8"))
    kinds = {p["kind"] for e in stored["spec"]["exercises"] for p in e["parts"]}
    assert kinds == {"number", "expression", "choice", "design"}
    labels = {c["label"] for c in stored["cases"]}
    for label in labels:
        verdicts = {c["correct"] for c in stored["cases"] if c["label"] == label}
        assert verdicts == {True, False}, label
