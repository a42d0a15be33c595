"""The r -> z closed loop (numeric and symbolic), the Eq. 6 derivation in the paper's states, and chapter tables."""

import control
import numpy as np
import pytest
import sympy as sp

import rovlib as rl
from rovlib import symbolic
from rovlib.designs import closed_loop_transfer
from rovlib.tables import tuning_table, ziegler_nichols_table
from rovlib.tuning import fastest_feasible

LAM = 0.1


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_transfer_step_matches_unsaturated_simulation(vehicle):
    pid = rl.ziegler_nichols(vehicle, LAM).pid
    depth = 0.05  # small enough that the thrust never saturates
    response = rl.simulate(vehicle, rl.Controller(vehicle, LAM, pid), depth, 150.0, dt=0.5)
    assert np.max(np.abs(response.u_cmd)) < vehicle.thrust_max
    linear = control.step_response(closed_loop_transfer(vehicle, LAM, pid), response.t).outputs
    np.testing.assert_allclose(response.z, depth * linear, atol=1e-6 * depth)


def test_state_feedback_transfer_has_placed_poles_and_zero_formula():
    poles = np.array([-0.2, -0.25, -0.3])
    tf = closed_loop_transfer(rl.NEROV, LAM, rl.pole_placement(rl.NEROV, LAM, poles))
    np.testing.assert_allclose(np.sort(tf.poles().real), np.sort(poles), rtol=1e-8)
    np.testing.assert_allclose(tf.zeros().real, [-1.0 / np.sum(1.0 / np.abs(poles))], rtol=1e-8)
    assert float(control.dcgain(tf)) == pytest.approx(1.0)


def test_flc_alone_transfer_is_critically_damped():
    tf = closed_loop_transfer(rl.RRC, LAM)
    np.testing.assert_allclose(tf.poles(), [-LAM, -LAM], atol=1e-6)
    assert tf.zeros().size == 0
    assert float(control.dcgain(tf)) == pytest.approx(1.0)


def test_symbolic_reference_zero_is_harmonic_formula():
    derived = symbolic.reference_transfer()
    p1, p2, p3 = derived.poles
    assert sp.simplify(derived.zero - 1 / (1 / p1 + 1 / p2 + 1 / p3)) == 0
    assert sp.Poly(derived.denominator, symbolic.SYMBOLS["s"]).LC() == 1
    assert sp.simplify(derived.denominator - sp.expand((symbolic.SYMBOLS["s"] - p1) * (symbolic.SYMBOLS["s"] - p2)
                                                       * (symbolic.SYMBOLS["s"] - p3))) == 0


def test_symbolic_reference_transfer_matches_numeric_transfer():
    derived = symbolic.reference_transfer()
    vehicle, poles = rl.SIRI, [-0.3, -0.4, -0.05]
    K = rl.pole_placement(vehicle, LAM, poles).K
    S = symbolic.SYMBOLS
    values = {S["m"]: vehicle.mass, S["lam"]: LAM, **dict(zip(derived.gains, K))}
    tf = closed_loop_transfer(vehicle, LAM, rl.StateFeedback(K))
    for point in (0.3j, 1.0 + 0.5j, 2.0):
        symbolic_value = complex(derived.transfer.subs(values).subs(S["s"], point))
        assert symbolic_value == pytest.approx(complex(tf(point)), rel=1e-9)


def test_paper_coordinates_flip_the_sign_of_B():
    rovlib_states, paper_states = symbolic.error_state_space(), symbolic.paper_error_state_space()
    m = symbolic.SYMBOLS["m"]
    assert paper_states.B == sp.Matrix([0, -1 / m])
    # x_paper = -x_rovlib: A is unchanged, B changes sign.
    assert paper_states.A == rovlib_states.A
    assert paper_states.B == -rovlib_states.B


def test_ziegler_nichols_table_matches_design():
    table = ziegler_nichols_table([rl.SIRI, rl.NEROV], LAM)
    assert len(table.rows) == 4
    zn = rl.ziegler_nichols(rl.NEROV, LAM)
    classic, printed = table.rows[2], table.rows[3]
    assert classic[6] == pytest.approx(zn.pid.ki) and classic[7] == pytest.approx(zn.pid.kd)
    assert printed[6] == pytest.approx(zn.pid_as_printed.ki)
    assert printed[4] == f"{1 / (2 * zn.L):.4g} 1/s"
    assert classic[4] == f"{2 * zn.L:.4g} s"


def test_tuning_table_reports_best_and_infeasible():
    def family(scale):
        return rl.pole_placement(rl.SIRI, LAM, [-scale, -1.05 * scale, -0.004 * scale])

    good = fastest_feasible(rl.SIRI, LAM, family, [0.1, 0.12], t_final=300.0)
    bad = fastest_feasible(rl.SIRI, LAM, family, [2.0], t_final=300.0)
    table = tuning_table({"SIRI": good, "NEROV": bad}, LAM)
    row = table.rows[0]
    assert row[2] == pytest.approx(good.best.outer.K[0]) and row[4] == pytest.approx(good.best.outer.K[2])
    assert row[5] == pytest.approx(good.best.metrics.settling_time)
    assert table.rows[1][1] == "no feasible design" and table.rows[1][2] is None


def test_metrics_table_rows_follow_metrics():
    from rovlib.tables import metrics_table

    response = rl.simulate(rl.RRC, rl.Controller(rl.RRC, LAM), 8.0, 100.0)
    metrics = rl.step_metrics(response)
    row = metrics_table({"FLC": metrics}).rows[0]
    assert row[1] == metrics.overshoot_pct and row[2] == metrics.settling_time
    assert row[3] == pytest.approx(100 * (8.0 - response.z[-1]) / 8.0)
    assert row[5] is True  # the FLC alone breaks RRC's 0.2 m/s limit on 8 m (peak 8 lam / e)
    assert row[4] == pytest.approx(8.0 * LAM / np.e, rel=1e-3)
