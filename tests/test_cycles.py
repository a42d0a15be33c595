"""Late spread and measured limit cycles against signals whose spread, period and amplitude are known."""

import math

import numpy as np
import pytest
from scipy.signal import sawtooth

import rovlib as rl
from conftest import build_response


def _run(t, z, u=None, r=8.0):
    """A hand-built Response with depth `z`, applied thrust (and command) `u` and a constant reference `r`."""
    return build_response(t, z, u_cmd=np.zeros_like(t) if u is None else u, r=np.full_like(t, r))


@pytest.mark.parametrize("period, amplitude, phase", [(120.0, 0.25, 0.0), (37.3, 0.01, 1.1), (560.0, 0.3, 2.5)])
def test_limit_cycle_of_a_sinusoid(period, amplitude, phase):
    t = np.arange(0.0, 4000.0, 0.5)
    z = 8.0 + amplitude * np.sin(2 * np.pi * t / period + phase)
    u = 1.5 * np.cos(2 * np.pi * t / period)
    cycle = rl.limit_cycle(_run(t, z, u), since=500.0)
    assert cycle.period == pytest.approx(period, rel=1e-4)
    # The sampled peaks miss the true ones by at most 1 - cos(pi * dt / period) of the amplitude.
    assert cycle.depth_amplitude == pytest.approx(amplitude, rel=1 - math.cos(math.pi * 0.5 / period) + 1e-12)
    assert cycle.command_amplitude == pytest.approx(1.5, rel=1 - math.cos(math.pi * 0.5 / period) + 1e-12)
    assert cycle.centre == pytest.approx(8.0, abs=1e-3 * amplitude)
    whole = int((4000.0 - 500.0) / period)  # whole periods in the window; the crossings span one fewer or as many
    assert whole - 1 <= cycle.cycles <= whole


@pytest.mark.parametrize("width", [0.5, 0.9])
def test_limit_cycle_of_a_relaxation_wave(width):
    """A triangle (width 0.5) and a lopsided sawtooth: the period and the half peak-to-peak, off-centre."""
    period, amplitude, centre = 3600.0 * 15.9, 0.2675, 7.99
    t = np.arange(0.0, 4.2 * period, 2.0)
    z = centre + amplitude * sawtooth(2 * np.pi * t / period + 0.3, width=width)
    cycle = rl.limit_cycle(_run(t, z), since=0.5 * period)
    assert cycle.period == pytest.approx(period, rel=1e-6)
    assert cycle.depth_amplitude == pytest.approx(amplitude, rel=1e-4)
    assert cycle.centre == pytest.approx(centre, abs=1e-4)
    assert cycle.cycles in (2, 3)  # 3.7 periods in the window


def test_limit_cycle_ignores_the_transient_before_since():
    t = np.arange(0.0, 3000.0, 0.1)
    transient = 8.0 * (1 - np.exp(-t / 20.0))
    z = transient + 0.1 * np.sin(2 * np.pi * t / 200.0)
    cycle = rl.limit_cycle(_run(t, z), since=500.0)
    assert cycle.period == pytest.approx(200.0, rel=1e-4)
    assert cycle.depth_amplitude == pytest.approx(0.1, rel=1e-3)


def test_late_spread_of_an_offset_sinusoid():
    """Over whole periods: std of A sin is A/sqrt(2); the error's RMS adds the offset, sqrt(e0^2 + A^2/2)."""
    t = np.arange(0.0, 400.0, 0.01)
    offset, amplitude = 0.0077, 0.002
    z = 8.0 - offset + amplitude * np.sin(2 * np.pi * t / 10.0)
    u = 3.0 + 0.5 * np.sin(2 * np.pi * t / 4.0)
    spread = rl.late_spread(_run(t, z, u), since=100.0)
    assert spread.thrust_std == pytest.approx(0.5 / math.sqrt(2), rel=1e-4)
    assert spread.depth_std == pytest.approx(amplitude / math.sqrt(2), rel=1e-4)
    assert spread.depth_error_rms == pytest.approx(math.hypot(offset, amplitude / math.sqrt(2)), rel=1e-4)
    assert spread.samples == np.count_nonzero(t >= 100.0) and spread.since == 100.0


def test_late_spread_of_white_noise_is_its_standard_deviation():
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 2000.0, 0.1)
    z = 8.0 + rng.normal(0.0, 0.02, len(t))
    spread = rl.late_spread(_run(t, z), since=0.0)
    # The sample standard deviation of n normal draws is within a few sigma / sqrt(2 n) of sigma.
    assert spread.depth_std == pytest.approx(0.02, abs=4 * 0.02 / math.sqrt(2 * len(t)))


def test_late_spread_of_a_settled_flc_run_is_nil():
    run = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), rl.step(8.0), 300.0)
    spread = rl.late_spread(run, since=250.0)
    # The critically damped error at 250 s: 8 (1 + 25) exp(-25) m.
    assert spread.depth_error_rms < 8 * 26 * math.exp(-25) * 1.01
    assert spread.thrust_std < 1e-6


@pytest.mark.parametrize("function", [rl.late_spread, rl.limit_cycle])
def test_bad_input(function):
    t = np.arange(0.0, 100.0, 1.0)
    run = _run(t, 8.0 + np.sin(t))
    with pytest.raises(TypeError, match="response must be a Response"):
        function(t, since=0.0)
    with pytest.raises(ValueError, match="since must be a finite number >= 0"):
        function(run, since=-1.0)
    with pytest.raises(ValueError, match="since must be a finite number >= 0"):
        function(run, since=math.nan)
    with pytest.raises(TypeError, match="since must be a real number"):
        function(run, since="10")
    with pytest.raises(ValueError, match="since must leave at least two samples"):
        function(run, since=99.5)
    z = 8.0 + np.sin(t)
    z[60] = math.nan
    with pytest.raises(ValueError, match="z must contain only finite numbers; sample 60 of 100 is nan"):
        _run(t, z)  # a Response refuses a non-finite sample before any measure sees it


def test_limit_cycle_needs_a_whole_cycle():
    t = np.arange(0.0, 100.0, 0.5)
    with pytest.raises(ValueError, match="completes no whole cycle"):
        rl.limit_cycle(_run(t, 8.0 + 0.1 * np.sin(2 * np.pi * t / 150.0)), since=0.0)
    with pytest.raises(ValueError, match="completes no whole cycle"):
        rl.limit_cycle(_run(t, np.full_like(t, 8.0)), since=0.0)
