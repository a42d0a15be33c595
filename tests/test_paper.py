"""The paper's Table 1 as data, its closed loops, the noise readings and the comparison table."""

import math

import numpy as np
import pytest

import rovlib as rl
from rovlib import paper

LAM = 0.1


def test_table1_has_the_nine_printed_columns():
    assert set(paper.TABLE1) == set(paper.DESIGNS)
    for design in paper.DESIGNS:
        assert set(paper.TABLE1[design]) == set(rl.VEHICLES)
    d = paper.printed_design("pp", rl.SIRI)
    assert (d.kp, d.kd, d.ki, d.settling_time) == (0.610, 0.010, 0.505, 59.4)
    assert d.pid == rl.PID(kp=0.610, ki=0.505, kd=0.010)


def test_printed_design_rejects_unknown_names():
    with pytest.raises(ValueError, match="design must be one of"):
        paper.printed_design("MPC", "SIRI")
    with pytest.raises(ValueError, match="vehicle must be one of"):
        paper.printed_design("PID", "ALVIN")


def test_pp_siri_printed_gains_grow_in_simulation_at_the_unstable_pole_rate():
    # Routh says the printed PP/SIRI loop is unstable; the oracle is the nonlinear simulation of a tiny step,
    # which stays unsaturated and grows like exp(Re(p) t) for the rightmost pole p.
    loop = paper.closed_loop(rl.SIRI, LAM, paper.TABLE1["PP"]["SIRI"].pid)
    assert not loop.routh_stable and not loop.stable
    growth = float(loop.poles.real.max())
    assert growth > 0
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, LAM, paper.TABLE1["PP"]["SIRI"].pid), 1e-3, 400.0)
    assert np.abs(response.u_cmd).max() < rl.SIRI.thrust_max
    late = response.t > 250.0
    envelope = np.log(np.abs(response.z[late] - 1e-3) + 1e-30)
    peaks = envelope[1:-1][(envelope[1:-1] > envelope[:-2]) & (envelope[1:-1] > envelope[2:])]
    times = response.t[late][1:-1][(envelope[1:-1] > envelope[:-2]) & (envelope[1:-1] > envelope[2:])]
    slope = np.polyfit(times, peaks, 1)[0]
    assert slope == pytest.approx(growth, rel=0.02)


@pytest.mark.parametrize("design", paper.DESIGNS)
@pytest.mark.parametrize("name", sorted(rl.VEHICLES))
def test_routh_agrees_with_eigenvalues(design, name):
    loop = paper.closed_loop(name, LAM, paper.TABLE1[design][name].pid)
    assert loop.routh_stable == loop.stable
    poly = np.real(np.poly(loop.poles))
    assert poly == pytest.approx([1.0, loop.a2, loop.a1, loop.a0], rel=1e-9, abs=1e-12)


def test_closed_loop_of_a_placed_design_has_the_placed_poles():
    poles = [-0.2, -0.25, -0.01]
    loop = paper.closed_loop(rl.NEROV, LAM, rl.pole_placement(rl.NEROV, LAM, poles))
    assert np.sort(loop.poles.real) == pytest.approx(np.sort(poles))
    assert loop.stable and loop.routh_stable
    with pytest.raises(TypeError, match="outer must be"):
        paper.closed_loop(rl.NEROV, LAM, None)


@pytest.mark.parametrize("outer", [rl.PID(0.6, 0.5, 0.01), rl.PID(3.0, 0.0, 1.0), rl.StateFeedback([2.0, 5.0, -0.1])])
def test_closed_loop_coefficients_are_those_of_closed_loop_transfer_and_its_poles(outer):
    loop = paper.closed_loop(rl.RRC, LAM, outer)
    transfer = rl.closed_loop_transfer(rl.RRC, LAM, outer)
    poles = transfer.poles()
    if loop.a0 == 0.0:
        poles = np.append(poles, 0.0)  # no integral action: the integrator state is a pole at 0
    np.testing.assert_allclose(np.sort_complex(loop.poles), np.sort_complex(poles), rtol=1e-9, atol=1e-12)


def test_noise_readings():
    assert paper.noise_std(8.0) ** 2 == pytest.approx(0.25 * 8.0)
    assert paper.noise_std(8.0, "std") == pytest.approx(2.0)
    assert paper.noise_std(8.0, "variance-of-max") ** 2 == pytest.approx(0.25 * 64.0)
    assert set(paper.NOISE_READINGS) == {"variance", "std", "variance-of-max"}
    with pytest.raises(ValueError, match="reading must be one of"):
        paper.noise_std(8.0, "rms")
    with pytest.raises(ValueError, match=r"fraction must be a finite number in \(0, 1\]"):
        paper.noise_std(8.0, fraction=2.0)


def test_compare_designs_against_the_analytic_flc():
    # A negligible outer loop leaves the critically damped FLC: t_s = 5.83/lam, peak speed R lam / e.
    results = paper.compare_designs({("PID", "SIRI"): rl.PID(1e-9, 0.0, 0.0)}, LAM, t_final=150.0)
    table = rl.tables.design_results_table(results)
    metrics = results[0].metrics
    assert metrics.settling_time == pytest.approx(rl.critically_damped_settling_time(LAM), abs=0.06)
    assert metrics.peak_speed == pytest.approx(8.0 * LAM / math.e, rel=1e-3)
    assert metrics.overshoot_pct < 1e-6
    assert len(table.rows) == 1 and table.rows[0][-1] == 56.2
    assert "printed t_s [s]" in table.headers
