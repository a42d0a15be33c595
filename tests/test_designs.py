"""Designs checked against independent oracles: derivations, eigenvalues and the Riccati residual."""

import math

import control
import numpy as np
import pytest
import sympy as sp

import rovlib as rl
from rovlib import symbolic

LAM = 0.1


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_error_model_matches_symbolic_derivation(vehicle):
    derived = symbolic.error_state_space()
    values = {symbolic.SYMBOLS["m"]: vehicle.mass, symbolic.SYMBOLS["lam"]: LAM}
    sys = rl.error_model(vehicle, LAM)
    np.testing.assert_allclose(sys.A, np.array(derived.A.subs(values), dtype=float))
    np.testing.assert_allclose(sys.B, np.array(derived.B.subs(values), dtype=float))
    np.testing.assert_allclose(sys.C, [[1.0, 0.0]])


def test_error_model_transfer_function_is_double_pole_at_minus_lambda():
    sys = rl.error_model(rl.SIRI, LAM)
    np.testing.assert_allclose(np.sort(np.real(sys.poles())), [-LAM, -LAM], atol=1e-6)
    assert control.dcgain(sys) == pytest.approx(1.0 / (rl.SIRI.mass * LAM**2))


def test_augment_appends_integral_of_minus_output():
    sys = rl.augment(rl.error_model(rl.RRC, LAM))
    assert sys.A.shape == (3, 3)
    np.testing.assert_allclose(sys.A[2], [-1.0, 0.0, 0.0])
    np.testing.assert_allclose(sys.B[:, 0], [0.0, 1.0 / rl.RRC.mass, 0.0])
    assert np.linalg.matrix_rank(control.ctrb(sys.A, sys.B)) == 3


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
@pytest.mark.parametrize("lam", [0.05, 0.1, 0.4])
def test_ziegler_nichols_reads_analytic_inflection(vehicle, lam):
    # Step response of (1/m)/(s + lam)^2: y = K (1 - (1 + lam t) e^(-lam t)), inflection at t = 1/lam,
    # tangent crossing 0 at (3 - e)/lam and K at 3/lam.
    zn = rl.ziegler_nichols(vehicle, lam)
    gain = 1.0 / (vehicle.mass * lam**2)
    assert zn.K == pytest.approx(gain, rel=1e-9)
    assert zn.t_inflection == pytest.approx(1.0 / lam, rel=1e-5)
    assert zn.L == pytest.approx((3.0 - math.e) / lam, rel=1e-5)
    assert zn.T == pytest.approx(math.e / lam, rel=1e-5)


def test_ziegler_nichols_classic_table_and_printed_variant():
    zn = rl.ziegler_nichols(rl.SIRI, LAM)
    L, T, K = zn.L, zn.T, zn.K
    assert zn.pid.kp == pytest.approx(1.2 * T / (K * L))
    assert zn.pid.integral_time == pytest.approx(2 * L)
    assert zn.pid.derivative_time == pytest.approx(L / 2)
    assert zn.pid_as_printed.kp == pytest.approx(1.2 * T / L)
    assert zn.pid_as_printed.integral_time == pytest.approx(1 / (2 * L))


POLE_SETS = [
    [-0.625, -0.675, -38.2],            # the paper's
    [-0.2, -0.25, -0.3],
    [-0.3, -0.15 + 0.1j, -0.15 - 0.1j],
    [-0.2, -0.2, -0.2],                 # repeated: acker
]


@pytest.mark.parametrize("poles", POLE_SETS)
@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_pole_placement_places_the_eigenvalues(vehicle, poles):
    sys = rl.augment(rl.error_model(vehicle, LAM))
    K = rl.pole_placement(vehicle, LAM, poles).K
    closed = np.linalg.eigvals(sys.A - sys.B @ K[np.newaxis, :])
    np.testing.assert_allclose(np.sort_complex(closed), np.sort_complex(np.asarray(poles, dtype=complex)),
                               rtol=1e-4, atol=1e-6)


def test_pole_placement_matches_symbolic_gains():
    derived = symbolic.augmented_system()
    poles = (-0.2, -0.25, -0.3)
    values = {symbolic.SYMBOLS["m"]: rl.NEROV.mass, symbolic.SYMBOLS["lam"]: LAM,
              **dict(zip(derived.poles, poles))}
    expected = [float(derived.pole_gains[k].subs(values)) for k in derived.gains]
    np.testing.assert_allclose(rl.pole_placement(rl.NEROV, LAM, poles).K, expected, rtol=1e-9)


@pytest.mark.parametrize("poles, match", [
    ([-1.0, -2.0], "3 closed-loop poles"),
    ([-1.0, 0.0, -2.0], "negative real part"),
    ([-1.0, 0.5, -2.0], "negative real part"),
    ([-1.0, -1 + 1j, -2.0], "conjugate"),
    ([-1.0, np.nan, -2.0], "finite"),
])
def test_bad_poles_rejected(poles, match):
    with pytest.raises(ValueError, match=rf"poles.*{match}|poles must .*{match}"):
        rl.pole_placement(rl.SIRI, LAM, poles)


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
@pytest.mark.parametrize("Q, R", [([1.0, 1.0, 1.0], 1.0), (np.diag([100.0, 10.0, 1.0]), 0.01),
                                  ([[2.0, 0.5, 0.0], [0.5, 1.0, 0.0], [0.0, 0.0, 0.3]], 5.0)])
def test_lqr_solves_the_riccati_equation(vehicle, Q, R):
    design = rl.lqr(vehicle, LAM, Q, R)
    sys = rl.augment(rl.error_model(vehicle, LAM))
    A, B, P = sys.A, sys.B, design.P
    Qm = np.diag(Q) if np.ndim(Q) == 1 else np.asarray(Q)
    residual = A.T @ P + P @ A - P @ B @ B.T @ P / R + Qm
    assert np.max(np.abs(residual)) < 1e-8 * max(1.0, np.max(np.abs(P)))
    np.testing.assert_allclose(design.K, (B.T @ P / R).ravel(), rtol=1e-9)
    assert np.all(np.linalg.eigvalsh((P + P.T) / 2) > 0)
    np.testing.assert_allclose(np.sort_complex(design.poles),
                               np.sort_complex(np.linalg.eigvals(A - B @ design.K[np.newaxis, :])), rtol=1e-6)
    assert np.all(np.real(design.poles) < 0)


def test_symbolic_riccati_matches_care():
    solution = symbolic.riccati_error_model()
    q1, q2, R = solution.weights
    values = {q1: 3.0, q2: 2.0, R: 0.5, symbolic.SYMBOLS["m"]: rl.SIRI.mass, symbolic.SYMBOLS["lam"]: LAM}
    sys = rl.error_model(rl.SIRI, LAM)
    P, _, _ = control.care(sys.A, sys.B, np.diag([3.0, 2.0]), 0.5)
    np.testing.assert_allclose(np.array(solution.P.subs(values), dtype=float), P, rtol=1e-8)


@pytest.mark.parametrize("Q, match", [
    ([1.0, -1.0, 1.0], "positive semidefinite"),
    ([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "symmetric"),
    ([1.0, 1.0], r"shape \(3,\)"),
    ([1.0, 1.0, 0.0], "integral state"),
])
def test_bad_q_rejected(Q, match):
    with pytest.raises(ValueError, match=match):
        rl.lqr(rl.SIRI, LAM, Q, 1.0)


@pytest.mark.parametrize("R", [0.0, -1.0, math.nan])
def test_bad_r_rejected(R):
    with pytest.raises(ValueError, match="R must be a finite number > 0"):
        rl.lqr(rl.SIRI, LAM, [1.0, 1.0, 1.0], R)


@pytest.mark.parametrize("design", [
    lambda lam: rl.error_model(rl.SIRI, lam),
    lambda lam: rl.ziegler_nichols(rl.SIRI, lam),
    lambda lam: rl.pole_placement(rl.SIRI, lam, [-1, -2, -3]),
    lambda lam: rl.lqr(rl.SIRI, lam, [1, 1, 1], 1),
    lambda lam: rl.Controller(rl.SIRI, lam),
])
@pytest.mark.parametrize("lam", [0.0, -0.1, math.nan])
def test_nonpositive_lambda_rejected(design, lam):
    with pytest.raises(ValueError, match=r"lam must be a finite number > 0 \[1/s\]"):
        design(lam)


def test_symbolic_flc_signs():
    lam, p = symbolic.SYMBOLS["lam"], symbolic.SYMBOLS["p"]
    corrected = symbolic.flc_error_dynamics("corrected")
    printed = symbolic.flc_error_dynamics("printed")
    assert sp.expand(corrected.characteristic - (p + lam) ** 2) == 0
    assert sorted(corrected.roots, key=str) == [-lam, -lam]
    # The printed law has a root at lam (1 + sqrt 2) > 0: unstable.
    assert any(sp.simplify(root - lam * (1 + sp.sqrt(2))) == 0 for root in printed.roots)
    with pytest.raises(ValueError, match="sign must be"):
        symbolic.flc_error_dynamics("other")


def test_symbolic_augmented_characteristic_polynomial():
    derived = symbolic.augmented_system()
    s, m, lam = (symbolic.SYMBOLS[k] for k in ("s", "m", "lam"))
    k1, k2, k3 = derived.gains
    expected = s**3 + (2 * lam + k2 / m) * s**2 + (lam**2 + k1 / m) * s - k3 / m
    assert sp.expand(derived.characteristic - expected) == 0
    assert derived.controllability.rank() == 3


def test_nearly_repeated_poles_are_placed_exactly():
    # A near-double pole from a critically damped quadratic: control.place alone can miss it.
    poles = [*np.roots([1.0, 0.2, 0.01 - 1e-12]), -0.1]
    sys = rl.augment(rl.error_model(rl.SIRI, LAM))
    K = rl.pole_placement(rl.SIRI, LAM, poles).K
    np.testing.assert_allclose(np.poly(sys.A - sys.B @ K[np.newaxis, :]), np.real(np.poly(poles)), rtol=1e-6,
                               atol=1e-12)
