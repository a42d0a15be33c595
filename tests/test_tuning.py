"""Tuning by simulation: the chosen design is feasible and nothing faster in the scan is."""

import numpy as np
import pytest

import rovlib as rl
from rovlib.tuning import Specification, fastest_feasible

LAM = 0.1
SHAPE = np.array([1.0, 1.05, 0.004])  # a near-double pole and a slow integral pole: little overshoot


def test_fastest_feasible_pole_scale_is_feasible_and_fastest():
    scales = np.linspace(0.05, 0.3, 11)
    tuning = fastest_feasible(rl.SIRI, LAM, lambda s: rl.pole_placement(rl.SIRI, LAM, -s * SHAPE), scales)
    best = tuning.best
    assert best is not None and best.feasible
    # Independent check: simulate the chosen design again and measure it.
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM, best.outer), rl.step(8.0), 200.0)
    metrics = rl.step_metrics(response)
    assert metrics.overshoot_pct <= 1.0 and not metrics.speed_limit_exceeded
    assert abs(metrics.steady_state_error) <= 0.01 * 8.0
    assert np.all(np.abs(response.u_cmd) <= rl.SIRI.thrust_max)
    assert metrics.settling_time == pytest.approx(best.metrics.settling_time)
    faster = tuning.settling_times < best.metrics.settling_time
    assert not np.any(tuning.feasible & faster)


def test_speed_limit_binds_for_rrc():
    # The FLC alone peaks at 8 lam / e = 0.29 m/s > 0.2 m/s: a fast outer loop cannot fix that.
    scales = np.linspace(0.05, 0.3, 6)
    tuning = fastest_feasible(rl.RRC, LAM, lambda s: rl.pole_placement(rl.RRC, LAM, -s * SHAPE), scales)
    limited = [c for c in tuning.candidates if c.metrics.speed_limit_exceeded]
    assert limited, "fast pole scales must break RRC's speed limit"
    for candidate in limited:
        assert not candidate.feasible and any("speed" in v for v in candidate.violations)
    if tuning.best is not None:
        assert tuning.best.metrics.peak_speed <= rl.RRC.speed_max


def test_family_errors_become_infeasible_candidates():
    tuning = fastest_feasible(rl.SIRI, LAM, lambda s: rl.pole_placement(rl.SIRI, LAM, [s, -1, -2]), [0.5, -0.5])
    assert not tuning.candidates[0].feasible and "negative real part" in tuning.candidates[0].violations[0]
    assert tuning.candidates[1].metrics is not None


def test_specification_lists_violations():
    t = np.linspace(0, 10, 1001)
    z = 1.1 * (1 - np.exp(-t))
    response = rl.Response(t=t, z=z, w=np.gradient(z, t), u=np.zeros_like(t), u_cmd=np.zeros_like(t),
                           r=np.ones_like(t), z_measured=z, integral=np.zeros_like(t), vehicle=rl.SIRI)
    violations = Specification().violations(rl.step_metrics(response))
    assert any("overshoot" in v for v in violations) and any("speed" in v for v in violations)


def test_bad_parameters():
    with pytest.raises(ValueError, match="parameters must hold at least one value"):
        fastest_feasible(rl.SIRI, LAM, lambda s: None, [])
    with pytest.raises(ValueError, match="depth must be"):
        fastest_feasible(rl.SIRI, LAM, lambda s: None, [1.0], depth=0.0)
