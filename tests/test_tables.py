"""rovlib.tables: the tables show the results they are given, formatted, and never a negative zero.

Expected values come from outside the table code: the analytic FLC response, the Ziegler-Nichols formulas for a
double pole, the pole-placement gains in closed form, eigenvalues of the augmented error model.
"""

import math

import numpy as np
import pytest

import rovlib as rl
from rovlib import paper, tables
from rovlib.tables import Table, fmt, format_poles
from rovlib.tuning import fastest_feasible

LAM = 0.1


@pytest.fixture
def analytic_response(make_response):
    """``(vehicle, lam, depth, t_final, dt) -> Response``: the exact FLC step ``e = r (1 + lam t) exp(-lam t)``.

    The thrust is what that path takes, ``m z'' + c z'|z'|``; the conftest builder clips it to the limit.
    """
    def build(vehicle, lam, depth, t_final=150.0, dt=0.05):
        t = np.arange(0.0, t_final + dt / 2, dt)
        z = depth * (1.0 - (1.0 + lam * t) * np.exp(-lam * t))
        w = depth * lam**2 * t * np.exp(-lam * t)
        u_cmd = vehicle.mass * depth * lam**2 * (1.0 - lam * t) * np.exp(-lam * t) + vehicle.drag * w * np.abs(w)
        return make_response(t, z, vehicle=vehicle, u_cmd=u_cmd, r=np.full_like(t, depth))
    return build


# --- Table and number formatting ---------------------------------------------------------------------------------

def test_table_formats_cells_and_renders_markdown_and_escaped_html():
    table = Table(("name", "x [m]", "ok"), [("a<b", -0.0001, True), ("c", None, False)], (".3g", ".2f", ""),
                  caption="T & U")
    assert table.cells() == [["a<b", "0.00", "yes"], ["c", "—", "no"]]
    assert table.to_markdown().splitlines() == ["**T & U**", "", "| name | x [m] | ok |", "| --- | --- | --- |",
                                                "| a<b | 0.00 | yes |", "| c | — | no |"]
    html = table._repr_html_()
    assert "<td>a&lt;b</td>" in html and "<caption>T &amp; U</caption>" in html


def test_table_refuses_rows_and_formats_of_the_wrong_width():
    with pytest.raises(ValueError, match="rows must have one entry per header"):
        Table(("a", "b"), [(1,)])
    with pytest.raises(ValueError, match="formats must have one entry per header"):
        Table(("a", "b"), [(1, 2)], (".1f",))


@pytest.mark.parametrize("value, spec, text", [
    (-0.0, ".2f", "0.00"), (-0.004, ".2f", "0.00"), (-0.005001, ".2f", "-0.01"), (-1e-20, ".3g", "-1e-20"),
    (-0.0, ".3g", "0"), (-0.00001, ".1%", "0.0%"), (-2.5, ".1f", "-2.5"), (-math.inf, ".2f", "-inf"),
    (np.float64(-0.0), ".1f", "0.0"), (12.345, ".4g", "12.35")])
def test_fmt_never_shows_a_negative_zero(value, spec, text):
    assert fmt(value, spec) == text


def test_format_poles_sorts_slowest_first_and_shows_a_split_double_pole_as_real():
    double = np.roots([1.0, 0.2, 0.01])          # (s + 0.1)^2, split numerically into a tiny complex pair
    assert format_poles([*double, -0.3 + 0.4j, -0.3 - 0.4j, -0.05]) == \
        "-0.05, -0.1, -0.1, -0.3-0.4j, -0.3+0.4j"
    assert format_poles(-0.0) == "0"


# --- tables of results -------------------------------------------------------------------------------------------

def test_vehicle_table_shows_each_vehicle_with_kgf_and_terminal_speed():
    table = tables.vehicle_table(rl.VEHICLES.values())
    for row, v in zip(table.rows, rl.VEHICLES.values()):
        assert row[0] == v.name and row[1] == v.mass and row[2] == v.drag
        assert row[4] == pytest.approx(v.thrust_max / 9.80665)
        assert row[6] == pytest.approx(math.sqrt(v.thrust_max / v.drag))


def test_ziegler_nichols_table_against_the_double_pole_formulas():
    results = {v.name: rl.ziegler_nichols(v, LAM) for v in (rl.SIRI, rl.NEROV)}
    table = tables.ziegler_nichols_table(results)
    assert [row[0] for row in table.rows] == ["SIRI", "SIRI", "NEROV", "NEROV"]
    m = rl.NEROV.mass
    L, T, K = (3 - math.e) / LAM, math.e / LAM, 1 / (m * LAM**2)
    classic, printed = table.rows[2], table.rows[3]
    kp = 1.2 * T / (K * L)
    assert classic[2] == pytest.approx(K, rel=1e-4)
    assert classic[6] == pytest.approx(kp / (2 * L), rel=1e-4) and classic[7] == pytest.approx(kp * L / 2, rel=1e-4)
    assert classic[3] == f"{kp:.4g} N/m" and classic[4] == f"{2 * L:.4g} s"
    kp_printed = 1.2 * T / L
    assert printed[3] == f"{kp_printed:.4g} (no unit)" and printed[4] == f"{1 / (2 * L):.4g} 1/s"
    assert printed[6] == pytest.approx(kp_printed * 2 * L, rel=1e-4)


def _pole_gains(vehicle, lam, poles):
    """k1 = m (e2 - lam^2), k2 = m (e1 - 2 lam), k3 = -m e3 in the pole magnitudes' symmetric functions."""
    p = -np.asarray(poles)
    e1, e2, e3 = p.sum(), p[0] * p[1] + p[0] * p[2] + p[1] * p[2], p.prod()
    m = vehicle.mass
    return m * (e2 - lam**2), m * (e1 - 2 * lam), -m * e3


def _family(vehicle):
    return lambda s: rl.pole_placement(vehicle, LAM, [-s, -1.05 * s, -5e-4 * s])


def test_tuning_table_shows_the_best_design_its_limits_and_infeasible_scans():
    good = fastest_feasible(rl.SIRI, LAM, _family(rl.SIRI), [0.1, 0.12], t_final=300.0)
    bad = fastest_feasible(rl.NEROV, LAM, _family(rl.NEROV), [2.0], t_final=300.0)
    assert good.best is not None and bad.best is None
    s = good.best.parameter
    poles = {"SIRI": [-s, -1.05 * s, -5e-4 * s]}
    table = tables.tuning_table({"SIRI": good, "NEROV": bad}, parameter="s [1/s]", poles=poles)
    row = table.rows[0]
    assert row[:3] == ("SIRI", s, format_poles(poles["SIRI"]))
    assert row[3:6] == pytest.approx(_pole_gains(rl.SIRI, LAM, poles["SIRI"]), rel=1e-6)
    m = good.best.metrics
    assert row[6] == m.settling_time and row[7] == m.overshoot_pct
    assert row[9] == f"{m.peak_speed:.3f} ({rl.SIRI.speed_max:.2g})"
    assert row[10] == f"{m.peak_thrust:.1f} ({rl.SIRI.thrust_max:.1f})"
    assert table.rows[1][0] == "NEROV" and table.rows[1][1] == "no feasible design"
    assert table.rows[1][2:] == (None,) * (len(table.headers) - 2)


def test_tuning_table_takes_tuple_keys_and_shows_a_pid_as_its_state_feedback():
    tuning = fastest_feasible(rl.SIRI, LAM, lambda x: rl.PID(x, 0.001 * x, 0.0), [0.01, 0.02], t_final=300.0)
    assert tuning.best is not None
    table = tables.tuning_table({("SIRI", "PID"): tuning}, labels=("vehicle", "family"))
    kp = tuning.best.parameter
    assert table.rows[0][:5] == ("SIRI", "PID", kp, 0.0, -0.001 * kp)
    with pytest.raises(ValueError, match="one entry per label"):
        tables.tuning_table({"SIRI": tuning}, labels=("vehicle", "family"))


def test_candidates_table_lists_every_candidate_with_its_verdict():
    def family(s):
        if s < 0:
            raise ValueError("negative scale")
        return rl.pole_placement(rl.SIRI, LAM, [-s, -1.05 * s, -5e-4 * s])

    tuning = fastest_feasible(rl.SIRI, LAM, family, [-1.0, 0.1, 2.0], t_final=300.0)
    table = tables.candidates_table(tuning, parameter="s [1/s]")
    assert table.headers[0] == "s [1/s]" and [row[0] for row in table.rows] == [-1.0, 0.1, 2.0]
    assert table.rows[0][1:6] == (None,) * 5 and table.rows[0][6] == "negative scale"
    for row, candidate in zip(table.rows[1:], tuning.candidates[1:]):
        assert row[1] == candidate.metrics.settling_time
        assert row[6] == ("; ".join(v.message for v in candidate.violations) or "meets the spec")
    assert table.rows[2][6].startswith(("overshoot", "speed", "saturation"))


def test_metrics_table_against_the_analytic_flc_response(analytic_response):
    metrics = {name: rl.step_metrics(analytic_response(v, LAM, 8.0)) for name, v in (("SIRI", rl.SIRI),
                                                                                     ("RRC", rl.RRC))}
    table = tables.metrics_table(metrics)
    for row, v in zip(table.rows, (rl.SIRI, rl.RRC)):
        assert row[1] == pytest.approx(0.0, abs=1e-9)
        assert row[2] == pytest.approx(rl.critically_damped_settling_time(LAM), abs=0.05)
        assert row[3] == pytest.approx(100 * (1 + LAM * 150.0) * math.exp(-LAM * 150.0), rel=1e-6)
        assert row[4] == pytest.approx(8.0 * LAM / math.e, rel=1e-4)
        assert row[5] is (8.0 * LAM / math.e > v.speed_max)
    assert table.rows[1][5] is True   # RRC: 0.294 m/s over its 0.2 m/s


def test_settling_table_puts_the_analytic_time_next_to_the_measured_one(analytic_response):
    lams, bands = (0.05, 0.1), (0.02, 0.05)
    runs = {lam: analytic_response(rl.SIRI, lam, 8.0, t_final=200.0, dt=0.01) for lam in lams}
    measured = {lam: [rl.step_metrics(runs[lam], band=b) for b in bands] for lam in lams}
    analytic = {lam: [rl.critically_damped_settling_time(lam, b) for b in bands] for lam in lams}
    table = tables.settling_table(measured, analytic)
    assert [(row[0], row[1]) for row in table.rows] == [(0.05, "2%"), (0.05, "5%"), (0.1, "2%"), (0.1, "5%")]
    for row in table.rows:
        assert row[3] == pytest.approx(row[2], abs=0.02)
    with pytest.raises(ValueError, match="one time per band"):
        tables.settling_table(measured, {lam: [1.0] for lam in lams})


def test_step_limits_table_reports_the_limits_and_what_the_test_step_breaks(analytic_response):
    limits = {v.name: rl.flc_step_limits(v, LAM) for v in rl.VEHICLES.values()}
    metrics = {v.name: rl.step_metrics(analytic_response(v, LAM, 8.0, t_final=200.0)) for v in rl.VEHICLES.values()}
    table = tables.step_limits_table(limits, metrics, rl.PAPER_SPECIFICATION)
    assert "8 m step: what fails" in table.headers and "3 m holds" in table.headers
    for row, v in zip(table.rows, rl.VEHICLES.values()):
        assert row[1] == pytest.approx(v.speed_max * math.e / LAM)     # peak speed R lam / e = speed_max
        assert row[5] == (min(row[1], row[2]) >= 3.0)
        speed_fails = 8.0 * LAM / math.e > v.speed_max
        assert row[7].startswith("speed") == speed_fails
        assert (row[7] == "none") == (not rl.PAPER_SPECIFICATION.violations(metrics[v.name]))


def test_state_feedback_table_shows_gains_that_scale_with_the_mass():
    poles = [-0.625, -0.675, -38.2]
    designs = {v.name: rl.pole_placement(v, LAM, poles) for v in rl.VEHICLES.values()}
    table = tables.state_feedback_table(designs)
    for row, v in zip(table.rows, rl.VEHICLES.values()):
        expected = _pole_gains(v, LAM, poles)
        assert row[1:4] == pytest.approx(expected, rel=1e-6)
        assert row[4] == pytest.approx(expected[0] / v.mass, rel=1e-6)


def test_printed_table_and_routh_table_follow_table_1():
    printed = tables.printed_table(paper.TABLE1)
    assert len(printed.rows) == 9
    first = paper.TABLE1["PID"]["SIRI"]
    assert printed.rows[0] == ("PID", "SIRI", first.kp, first.kd, first.ki, first.settling_time)
    loops = {(d, n): paper.closed_loop(n, LAM, p.pid) for d, column in paper.TABLE1.items()
             for n, p in column.items()}
    routh = tables.routh_table(loops)
    for row in routh.rows:
        design = paper.TABLE1[row[0]][row[1]]
        system = rl.augment(rl.error_model(row[1], LAM))
        eigenvalues = np.linalg.eigvals(system.A - system.B @ np.array([[design.kp, design.kd, -design.ki]]))
        assert row[4] == bool(np.all(eigenvalues.real < 0))
        assert row[5] == format_poles(eigenvalues)


def test_design_results_table_shows_each_simulated_design_with_its_limits():
    designs = {("PID", "SIRI"): rl.PID(2.0, 0.01, 5.0), ("PP", "RRC"): rl.pole_placement(rl.RRC, LAM, [-0.1, -0.11,
                                                                                                     -0.001])}
    results = paper.compare_designs(designs, LAM, printed=False)
    assert "printed t_s [s]" not in tables.design_results_table(results).headers
    table = tables.design_results_table(paper.compare_designs(designs, LAM))
    pid, pp = table.rows
    assert pid[:4] == ["PID / SIRI", 2.0, 5.0, 0.01]
    K = designs[("PP", "RRC")].K
    assert pp[1:4] == pytest.approx([K[0], K[1], -K[2]])
    assert pp[8] == rl.RRC.speed_max and pp[10] == rl.RRC.thrust_max
    assert (pid[-1], pp[-1]) == (paper.TABLE1["PID"]["SIRI"].settling_time, paper.TABLE1["PP"]["RRC"].settling_time)
    system = rl.augment(rl.error_model(rl.RRC, LAM))
    stable = bool(np.all(np.linalg.eigvals(system.A - system.B @ K[np.newaxis, :]).real < 0))
    assert pp[4] == ("yes" if stable else "NO")


def test_a_missing_value_shows_as_a_dash_whether_none_or_nan():
    table = Table(("a", "b", "c"), [(None, math.nan, np.float64("nan"))], (".1f", ".1f", ".1f"))
    assert table.cells() == [["—", "—", "—"]]
