"""The kernel labs' verdict words (`rovlib.labs.readout.clause_text`): the digits the readout shows, never more.

The oracle is twofold: the hand-written words of ``weblab/verdict-cases.json``, which the static labs' Node test
reads too (so both lab kinds write the same words), and Python's `decimal` rounding of the exact value, against
which the number in the words and the "at the limit" wording are checked at random.
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import random
import re
from decimal import ROUND_HALF_EVEN, Decimal

import pytest

import rovlib as rl
from rovlib.labs import readout

CASES = json.loads((pathlib.Path(__file__).resolve().parents[1] / "weblab" / "verdict-cases.json").read_text())
CLAUSE = {c.value: c for c in rl.Clause}


@pytest.fixture(scope="module")
def metrics() -> rl.StepMetrics:
    """A real run's metrics with the cases' vehicle limits (the thrust limit is in the saturation words)."""
    v = CASES["vehicle"]
    m = rl.step_metrics(rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), 8.0, 200.0))
    return dataclasses.replace(m, speed_max=v["speed_max"], thrust_max=v["thrust_max"])


def _violation(case: dict) -> rl.Violation:
    spec, vehicle = CASES["specification"], CASES["vehicle"]
    limit = {"overshoot": spec["overshoot_max_pct"], "speed": vehicle["speed_max"], "saturation": 0.0,
             "steady-state error": spec["error_max"], "settling": 0.0}[case["clause"]]
    value = float("nan") if case["value"] is None else case["value"]
    return rl.Violation(CLAUSE[case["clause"]], value, limit, "the specification's message, not shown")


@pytest.mark.parametrize("case", CASES["cases"], ids=lambda c: f"{c['clause']}-{c['value']}")
def test_clause_text_is_the_hand_written_words(metrics: rl.StepMetrics, case: dict) -> None:
    text = readout.clause_text(_violation(case), metrics)
    assert text == case["text"]
    assert not re.search(r"\de[-+\u2212]?\d", text), text


def test_speed_words_at_random_are_the_value_rounded_and_at_the_limit_only_when_it_rounds_to_it(metrics) -> None:
    rng = random.Random(11)
    limit = CASES["vehicle"]["speed_max"]
    for _ in range(2000):
        value = limit + rng.uniform(1e-12, 1e-2) ** rng.uniform(1, 2)
        text = readout.clause_text(rl.Violation(rl.Clause.SPEED, value, limit, ""), metrics)
        rounded = Decimal(value).quantize(Decimal("0.001"), rounding=ROUND_HALF_EVEN)
        assert text.startswith(f"peak speed {rounded} m/s"), (value, text)
        if rounded == Decimal(str(limit)):
            assert text.endswith("at the limit 0.5 m/s (over it by less than 0.0005 m/s)"), (value, text)
            assert Decimal(value) - Decimal(str(limit)) < Decimal("0.0005")
        else:
            assert rounded > Decimal(str(limit)) and text.endswith("> limit 0.5 m/s"), (value, text)


def test_a_run_at_the_speed_limit_reads_at_the_limit_in_the_lab_readout() -> None:
    """FLC at lambda = 0.17 on SIRI's 8 m step overshoots the 0.5 m/s limit by less than 0.0005 m/s (rovlib run)."""
    lab = rl.labs.flc_lab()
    lab.controls["lam"].value = 0.17
    m = lab.metrics
    assert 0.5 < m.peak_speed < 0.5005, m.peak_speed   # the case: the excess is below the last digit shown
    html = lab.readout.value
    assert "Does not meet the paper's specification: peak speed 0.500 m/s, at the limit 0.5 m/s (over it by less " \
           "than 0.0005 m/s)." in html, html
    assert "e-" not in html.split("<table")[0]


def test_two_dof_verdict_names_each_plant_without_fails_it() -> None:
    lab = rl.labs.two_dof_lab()
    lab.controls["speed_margin"].value = 0.0
    html = lab.readout.value
    assert "fails it" not in html
    for label, m in zip(lab.design.labels, lab.plant_metrics):
        broken = lab.specification.violations(m)
        words = ("meets the paper's specification" if not broken else "does not meet the paper's specification: "
                 + "; ".join(readout.clause_text(v, m) for v in broken))
        assert f"{label}: {words}".replace(">", "&gt;") in html, (label, html)
