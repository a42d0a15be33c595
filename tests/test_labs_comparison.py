"""Chapter 6's comparison lab (rovlib.labs.comparison) against oracles independent of the lab's code.

The oracles: Table 1's numbers as the paper prints them (typed here from the paper), the paper's poles as
eigenvalues of the augmented error model written out here, `control.lqr` on that model with Bryson's weights
written out here, the Ziegler-Nichols table for the identified L, T, K, the band and hold read off the run's own
samples, and a tight `scipy.integrate.solve_ivp` of the plant under the printed PID.
"""

import math

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib import labs
from rovlib.labs import comparison, settings, web

# the paper's Table 1, SIRI's column, typed from the paper: (K1 (Kp), K2 (Kd), Ki, t_s [s])
PAPER_SIRI = {"PID": (0.613, 0.206, 0.233, 56.2), "PP": (0.610, 0.010, 0.505, 59.4), "LQR": (0.905, 0.002, 0.052, 58.1)}
PAPER_POLES = (-0.625, -0.675, -38.2)


@pytest.fixture(scope="module")
def lab():
    return labs.comparison_lab("SIRI")


def _augmented(vehicle, lam=0.1):
    """x_a = [z - r, z' - r', int(r - z)] under the FLC: x_a' = A x_a + B v."""
    A = np.array([[0.0, 1.0, 0.0], [-lam**2, -2 * lam, 0.0], [-1.0, 0.0, 0.0]])
    B = np.array([[0.0], [1.0 / vehicle.mass], [0.0]])
    return A, B


def _gain_row(law):
    """v = -K x_a of a law's outer loop, from its thrust-law coefficients (FLC removed)."""
    m, lam = law.m_hat, 0.1
    return np.array([law.k_error - m * lam**2, law.k_speed - 2 * m * lam, -law.k_integral])


def test_the_lab_is_registered_and_its_static_config_carries_table_1():
    assert settings.LABS["comparison"] is comparison.COMPARISON_LAB
    entry = web.config()["labs"]["comparison"]
    assert entry["design"] == "comparison" and entry["legend"] == ["PID", "PP", "LQR"]
    for design, (kp, kd, ki, ts) in PAPER_SIRI.items():
        assert entry["comparison"]["printed"]["SIRI"][design] == {"kp": kp, "kd": kd, "ki": ki, "settling_time": ts}
    assert entry["comparison"]["recipe_poles"] == list(PAPER_POLES)


def test_printed_gains_are_table_1_on_the_flc_and_the_runs_match_an_independent_integration(lab):
    lab.controls["gains"].value = "printed"
    vehicle = rl.SIRI
    for run, (design, (kp, kd, ki, ts)) in zip(lab.design.runs, PAPER_SIRI.items()):
        law = run.controller.law
        assert np.allclose(_gain_row(law), [kp, kd, -ki], rtol=1e-12, atol=1e-15)
    assert lab.design.printed == tuple(v[3] for v in PAPER_SIRI.values())
    # the printed LQR column, stable, against a tight solve_ivp of m z'' + c z'|z'| = clip(u) under the law
    kp, kd, ki, _ = PAPER_SIRI["LQR"]
    m, c, umax, lam, r = vehicle.mass, vehicle.drag, vehicle.thrust_max, 0.1, 8.0

    def rhs(t, y):
        z, w, i = y
        u = c * w * abs(w) + (m * lam**2 + kp) * (r - z) - (2 * m * lam + kd) * w + ki * i
        return [w, (min(max(u, -umax), umax) - c * w * abs(w)) / m, r - z]

    t = lab.responses[2].t
    exact = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0, 0.0], t_eval=t, rtol=1e-11, atol=1e-12, method="LSODA")
    assert np.max(np.abs(exact.y[0] - lab.responses[2].z)) < 1e-6


def test_recipes_place_the_papers_poles_and_solve_the_riccati_equation(lab):
    for name in rl.VEHICLES:
        lab.controls["vehicle"].value = name
        lab.controls["gains"].value = "recipes"
        vehicle = rl.get_vehicle(name)
        A, B = _augmented(vehicle)
        pid, pp, lq = (run.controller.law for run in lab.design.runs)
        poles = np.sort(np.linalg.eigvals(A - B @ _gain_row(pp)[None, :]).real)
        assert poles == pytest.approx(sorted(PAPER_POLES), rel=1e-8)
        Z, a, eps = 8.0, vehicle.speed_max / 8.0, 2e-4
        Q, R = np.diag([1 / Z**2, 1 / (a * Z) ** 2, eps**2 / Z**2]), 1 / vehicle.thrust_max**2
        K, *_ = control.lqr(A, B, Q, R)
        assert _gain_row(lq) == pytest.approx(np.ravel(K), rel=1e-6)
        zn = rl.ziegler_nichols(vehicle, 0.1)     # its classic table on the identified L, T, K
        kp = 1.2 * zn.T / (zn.K * zn.L)
        assert _gain_row(pid) == pytest.approx([kp, kp * zn.L / 2, -kp / (2 * zn.L)], rel=1e-12)
    lab.controls["vehicle"].value = "SIRI"


def test_each_definition_is_step_metrics_band_and_hold_read_off_the_samples(lab):
    lab.controls["gains"].value = "printed"
    for definition, (band, hold) in comparison.SETTLING_DEFINITIONS.items():
        lab.controls["settling"].value = definition
        assert (lab.specification.band, lab.specification.hold) == (band, hold)
        for label, run, m in zip(lab.design.labels, lab.responses, lab.plant_metrics):
            outside = np.abs(run.z - 8.0) >= band * 8.0
            if math.isnan(m.settling_time):
                # not settled: outside the band at the end, or in it for no longer than the hold
                last = run.t[np.nonzero(outside)[0][-1]]
                assert outside[-1] or run.t[-1] - last <= hold + settings.DT, (definition, label)
            else:
                after = run.t > m.settling_time + 1e-9
                assert not outside[after].any() and outside[run.t < m.settling_time - settings.DT].any()
                assert run.t[-1] - m.settling_time > hold


def test_the_hold_discounts_a_swing_through_the_band_as_the_run_ends(lab):
    # chapter 6's point: Table 1's LQR gains on RRC swing into the band only in the run's last seconds
    lab.controls["vehicle"].value = "RRC"
    lab.controls["gains"].value = "printed"
    times = {}
    for definition in ("2 % band", "2 % band, in it the last 10 s"):
        lab.controls["settling"].value = definition
        times[definition] = dict(zip(lab.design.labels, (m.settling_time for m in lab.plant_metrics)))
    free, held = times["2 % band"]["LQR"], times["2 % band, in it the last 10 s"]["LQR"]
    assert comparison.COMPARISON_RUN - 10.0 < free < comparison.COMPARISON_RUN and math.isnan(held)
    assert not rl.paper.closed_loop("RRC", 0.1, rl.paper.TABLE1["LQR"]["RRC"].pid).stable
    lab.controls["vehicle"].value = "SIRI"


def test_the_readout_sets_each_settling_time_beside_table_1_and_states_each_verdict(lab):
    lab.controls["gains"].value = "tuned"
    lab.controls["settling"].value = "2 % band"
    html = lab.readout.value
    for ts in (v[3] for v in PAPER_SIRI.values()):
        assert f"{ts:.1f} s" in html
    for label, m, broken in zip(lab.design.labels, lab.plant_metrics, [lab.specification.violations(x)
                                                                       for x in lab.plant_metrics]):
        assert f"{m.settling_time:.1f} s" in html and f"{m.peak_thrust:.1f} N" in html
        assert (f"{label}: meets the paper's specification." in html) == (not broken)
    assert lab.passed   # the book's tuned designs meet the specification, by construction of their search
    lab.controls["gains"].value = "printed"
    assert not lab.passed and "Unstable linear loop: PP" in lab.message


def test_unstable_designs_are_those_with_a_pole_in_the_right_half_plane(lab):
    for name in rl.VEHICLES:
        lab.controls["vehicle"].value = name
        lab.controls["gains"].value = "printed"
        A, B = _augmented(rl.get_vehicle(name))
        expected = tuple(label for label, run in zip(lab.design.labels, lab.design.runs)
                         if np.linalg.eigvals(A - B @ _gain_row(run.controller.law)[None, :]).real.max() >= 0)
        assert comparison.unstable_designs(lab.design) == expected
        assert expected, name     # Table 1 prints at least one unstable set per vehicle (chapter 6)
    lab.controls["vehicle"].value = "SIRI"


@pytest.mark.parametrize("values, name", [({"gains": "MPC"}, "gains"), ({"settling": "1 % band"}, "settling"),
                                          ({"step": 0.0}, "step"), ({"vehicle": "ALVIN"}, "vehicle")])
def test_bad_settings_name_the_parameter(values, name):
    defaults = comparison.COMPARISON_LAB.defaults()
    with pytest.raises(ValueError, match=name):
        comparison.COMPARISON_LAB.design(**{**defaults, **values})
