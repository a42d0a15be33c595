"""The one specification: each clause's message, met == no violations, and its own validation."""

import dataclasses
import math

import numpy as np
import pytest

import rovlib as rl


@pytest.fixture
def good_metrics(make_response):
    t = np.linspace(0.0, 100.0, 10001)
    z = 1.0 - (1.0 + t) * np.exp(-t)  # critically damped, peak speed 1/e m/s < 0.5 m/s
    return rl.step_metrics(make_response(t, z))


def test_a_clean_response_meets_the_paper_specification(good_metrics):
    assert rl.PAPER_SPECIFICATION.violations(good_metrics) == []
    assert rl.PAPER_SPECIFICATION.met(good_metrics)
    assert rl.PAPER_SPECIFICATION == rl.Specification(1.0, 0.01, False, 0.02, 0.0)


@pytest.mark.parametrize("change, clause, value, limit", [
    ({"overshoot_pct": 1.5}, rl.Clause.OVERSHOOT, 1.5, 1.0),
    ({"peak_speed": 0.6}, rl.Clause.SPEED, 0.6, rl.SIRI.speed_max),
    ({"saturated_fraction": 0.01}, rl.Clause.SATURATION, 0.01, 0.0),
    ({"steady_state_error": -0.02}, rl.Clause.STEADY_STATE_ERROR, -0.02, 0.01),
])
def test_each_violation_holds_its_clause_value_limit_and_a_message_naming_it(good_metrics, change, clause, value,
                                                                              limit):
    metrics = dataclasses.replace(good_metrics, **change)
    (violation,) = rl.PAPER_SPECIFICATION.violations(metrics)
    assert (violation.clause, violation.value, violation.limit) == (clause, value, limit)
    assert violation.message.startswith(clause.value)
    assert not rl.PAPER_SPECIFICATION.met(metrics)
    with pytest.raises(dataclasses.FrozenInstanceError):
        violation.value = 0.0


@pytest.mark.parametrize("name, clause", [("overshoot_pct", rl.Clause.OVERSHOOT), ("peak_speed", rl.Clause.SPEED),
                                          ("saturated_fraction", rl.Clause.SATURATION),
                                          ("peak_thrust", rl.Clause.SATURATION),
                                          ("steady_state_error", rl.Clause.STEADY_STATE_ERROR),
                                          ("settling_time", rl.Clause.SETTLING)])
def test_a_nan_metric_never_passes(good_metrics, name, clause):
    metrics = dataclasses.replace(good_metrics, **{name: math.nan})
    for specification in (rl.PAPER_SPECIFICATION, rl.Specification(overshoot_max_pct=100.0, error_max=1e9,
                                                                    allow_saturation=True)):
        assert clause in [v.clause for v in specification.violations(metrics)]
        assert not specification.met(metrics)


def test_a_response_with_nan_cannot_be_built(make_response):
    t = np.linspace(0.0, 10.0, 101)
    z = 1.0 - np.exp(-t)
    z[50] = math.nan
    with pytest.raises(ValueError, match="z must contain only finite numbers"):
        make_response(t, z, w=np.ones_like(t))


def test_clauses_come_in_a_fixed_order_and_limits_are_inclusive(good_metrics):
    everything = dataclasses.replace(good_metrics, overshoot_pct=5.0, peak_speed=1.0, saturated_fraction=0.5,
                                     steady_state_error=0.5, settling_time=math.nan)
    violations = rl.PAPER_SPECIFICATION.violations(everything)
    assert [v.clause for v in violations] == list(rl.Clause)
    assert [v.message.split()[0].rstrip(":") for v in violations] == ["overshoot", "speed", "saturation",
                                                                      "steady-state", "settling"]
    edge = dataclasses.replace(good_metrics, overshoot_pct=1.0, peak_speed=good_metrics.speed_max,
                               steady_state_error=0.01)
    assert rl.PAPER_SPECIFICATION.met(edge)


def test_saturation_allowed_and_looser_limits(good_metrics):
    saturated = dataclasses.replace(good_metrics, saturated_fraction=0.3, overshoot_pct=4.0)
    assert rl.Specification(overshoot_max_pct=5.0, allow_saturation=True).met(saturated)


def test_the_speed_limit_is_the_plants(make_response):
    t = np.linspace(0.0, 100.0, 10001)
    z = 1.0 - (1.0 + t) * np.exp(-t)  # peak speed 1/e = 0.37 m/s: within SIRI's 0.5, beyond RRC's 0.2
    assert rl.PAPER_SPECIFICATION.met(rl.step_metrics(make_response(t, z, vehicle=rl.SIRI)))
    (violation,) = rl.PAPER_SPECIFICATION.violations(rl.step_metrics(make_response(t, z, vehicle=rl.RRC)))
    assert violation.clause is rl.Clause.SPEED and violation.limit == rl.RRC.speed_max
    assert "0.2 m/s" in violation.message


def test_metrics_of_another_band_are_refused(make_response):
    t = np.linspace(0.0, 100.0, 10001)
    metrics = rl.step_metrics(make_response(t, 1 - np.exp(-0.1 * t)), band=0.05)
    with pytest.raises(ValueError, match="band"):
        rl.PAPER_SPECIFICATION.violations(metrics)
    assert rl.Specification(band=0.05).met(metrics)
    with pytest.raises(TypeError, match="metrics must be a StepMetrics"):
        rl.PAPER_SPECIFICATION.violations(None)


def test_metrics_of_another_hold_are_refused_and_the_hold_is_named(make_response):
    t = np.linspace(0.0, 100.0, 10001)
    response = make_response(t, 1.0 - (1.0 + 0.1 * t) * np.exp(-0.1 * t))  # 2 % band entered at 58.34 s
    with pytest.raises(ValueError, match="hold = 10.0 s, the specification's hold is 0.0 s"):
        rl.PAPER_SPECIFICATION.violations(rl.step_metrics(response, hold=10.0))
    assert rl.Specification(hold=41.0).met(rl.step_metrics(response, hold=41.0))
    (violation,) = rl.Specification(hold=42.0).violations(rl.step_metrics(response, hold=42.0))
    assert violation.clause is rl.Clause.SETTLING and math.isnan(violation.value) and violation.limit == 42.0
    assert violation.message == "settling: not within the 2 % band for more than 42 s by the end of the run"
    with pytest.raises(ValueError, match=r"hold = 0.1 s, the specification's hold is 0.10000000149011612 s"):
        rl.Specification(hold=np.float32(0.1)).violations(rl.step_metrics(response, hold=0.1))


@pytest.mark.parametrize("kwargs, error, match", [
    ({"overshoot_max_pct": math.nan}, ValueError, "overshoot_max_pct must be a finite number in \\[0, 100\\]"),
    ({"overshoot_max_pct": -1.0}, ValueError, "overshoot_max_pct"),
    ({"error_max": math.nan}, ValueError, "error_max must be a finite number > 0"),
    ({"error_max": 0.0}, ValueError, "error_max"),
    ({"error_max": math.inf}, ValueError, "error_max"),
    ({"band": 1.0}, ValueError, "band must be a finite number in \\(0, 1\\)"),
    ({"band": math.nan}, ValueError, "band"),
    ({"hold": -1.0}, ValueError, "hold must be a finite number >= 0 \\[s\\]"),
    ({"hold": math.inf}, ValueError, "hold"),
    ({"allow_saturation": "no"}, TypeError, "allow_saturation must be True or False"),
    ({"error_max": "0.01"}, TypeError, "error_max must be a real number"),
])
def test_bad_specifications_are_refused(kwargs, error, match):
    with pytest.raises(error, match=match):
        rl.Specification(**kwargs)
