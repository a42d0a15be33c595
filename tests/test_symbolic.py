"""rovlib.symbolic: every derivation checked against numbers computed another way.

The oracles are numeric and independent of the sympy code: eigenvalues of the numeric state-space models of
`rovlib.designs`, the nonlinear simulation of `rovlib.simulate`, `scipy.linalg.solve_continuous_are`,
`control.place`, a numeric rotation from scipy, and `control` transfer functions.
"""

import control
import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from scipy.spatial.transform import Rotation

import rovlib as rl
from rovlib import symbolic

S = symbolic.SYMBOLS
LAMS = (0.05, 0.1, 0.3)


def _numeric(expr, vehicle, lam, **extra):
    values = {S["m"]: vehicle.mass, S["lam"]: lam, **extra}
    return np.array(sp.Matrix(expr).subs(values).evalf(), dtype=float)


@pytest.mark.parametrize("lam", LAMS)
@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_error_ode_roots_are_the_eigenvalues_of_the_numeric_error_model(vehicle, lam):
    roots = [complex(root.subs(S["lam"], lam)) for root in symbolic.flc_error_dynamics().roots]
    eigenvalues = np.linalg.eigvals(rl.error_model(vehicle, lam).A)
    np.testing.assert_allclose(np.sort_complex(roots), np.sort_complex(eigenvalues), atol=1e-6 * lam)


def test_error_ode_solution_matches_the_nonlinear_simulation():
    # The corrected law cancels the drag exactly, so the nonlinear plant's error follows the derived linear ODE.
    dynamics = symbolic.flc_error_dynamics()
    e, t = sp.Function("e"), S["t"]
    depth, lam = 0.5, 0.1   # small enough that SIRI's thrust never saturates
    solution = sp.dsolve(dynamics.ode, ics={e(0): depth, e(t).diff(t).subs(t, 0): 0}).rhs
    error = sp.lambdify(t, solution.subs(S["lam"], lam), "numpy")
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, lam), rl.step(depth), 80.0, dt=0.5)
    assert np.max(np.abs(response.u_cmd)) < rl.SIRI.thrust_max
    np.testing.assert_allclose(response.r - response.z, error(response.t), atol=1e-6 * depth)


def test_printed_law_grows_at_the_derived_unstable_root():
    printed = symbolic.flc_error_dynamics("printed")
    lam = 0.1
    growth = max(float(root.subs(S["lam"], lam)) for root in printed.roots)
    # Independent: the printed-sign controller on the nonlinear plant, from a tiny step so that nothing saturates
    # over the window; the error's logarithm then grows with the slope of the unstable root.
    response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, lam, sign="printed"), rl.step(1e-6), 60.0, dt=0.5)
    window = (response.t >= 30.0) & (response.t <= 60.0)
    assert np.max(np.abs(response.u_cmd[window])) < rl.SIRI.thrust_max
    slope = np.polyfit(response.t[window], np.log(np.abs(response.r - response.z)[window]), 1)[0]
    assert slope == pytest.approx(growth, rel=1e-3)
    assert growth == pytest.approx(lam * (1 + np.sqrt(2)), rel=1e-12)


def test_unknown_sign_is_refused():
    with pytest.raises(ValueError, match="sign must be"):
        symbolic.flc_error_dynamics("other")


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_error_state_space_equals_the_numeric_error_model(vehicle):
    derived, lam = symbolic.error_state_space(), 0.1
    numeric = rl.error_model(vehicle, lam)
    np.testing.assert_allclose(_numeric(derived.A, vehicle, lam), numeric.A, atol=1e-15)
    np.testing.assert_allclose(_numeric(derived.B, vehicle, lam), numeric.B, atol=1e-15)
    np.testing.assert_allclose(_numeric(derived.C, vehicle, lam), numeric.C, atol=1e-15)


def test_paper_coordinates_flip_the_sign_of_the_numeric_input_matrix():
    derived, lam, vehicle = symbolic.paper_error_state_space(), 0.1, rl.RRC
    numeric = rl.error_model(vehicle, lam)    # states z - r: the paper's states are their negatives
    np.testing.assert_allclose(_numeric(derived.A, vehicle, lam), numeric.A, atol=1e-15)
    np.testing.assert_allclose(_numeric(derived.B, vehicle, lam), -numeric.B, atol=1e-15)


def test_augmented_characteristic_polynomial_has_the_numeric_closed_loop_eigenvalues():
    derived, lam, vehicle = symbolic.augmented_system(), 0.1, rl.NEROV
    K = [3.0, 40.0, -0.5]
    system = rl.augment(rl.error_model(vehicle, lam))
    eigenvalues = np.linalg.eigvals(system.A - system.B @ np.array([K]))
    polynomial = derived.characteristic.subs({S["m"]: vehicle.mass, S["lam"]: lam, **dict(zip(derived.gains, K))})
    coefficients = [float(c) for c in sp.Poly(polynomial, S["s"]).all_coeffs()]
    np.testing.assert_allclose(np.sort_complex(np.roots(coefficients)), np.sort_complex(eigenvalues), rtol=1e-9)
    assert np.linalg.matrix_rank(_numeric(derived.controllability, vehicle, lam)) == 3


@pytest.mark.parametrize("poles", [(-0.2, -0.25, -0.3), (-0.625, -0.675, -38.2)])
def test_pole_gains_match_control_place(poles):
    derived, lam, vehicle = symbolic.augmented_system(), 0.1, rl.SIRI
    values = {S["m"]: vehicle.mass, S["lam"]: lam, **dict(zip(derived.poles, poles))}
    formula = np.array([float(derived.pole_gains[k].subs(values)) for k in derived.gains])
    system = rl.augment(rl.error_model(vehicle, lam))
    placed = control.place(system.A, system.B, poles).ravel()
    np.testing.assert_allclose(formula, placed, rtol=1e-8)


@pytest.mark.parametrize("weights", [(1.0, 1.0, 1.0), (3.0, 2.0, 0.5), (2.0, 30.0, 0.01)])
def test_riccati_solution_matches_scipy_and_leaves_no_residual(weights):
    solution, lam, vehicle = symbolic.riccati_error_model(), 0.1, rl.SIRI
    q1, q2, R = solution.weights
    values = {q1: weights[0], q2: weights[1], R: weights[2]}
    P = _numeric(solution.P.subs(values), vehicle, lam)
    numeric = rl.error_model(vehicle, lam)
    A, B = numeric.A, numeric.B
    expected = scipy.linalg.solve_continuous_are(A, B, np.diag(weights[:2]), [[weights[2]]])
    np.testing.assert_allclose(P, expected, rtol=1e-9)
    residual = A.T @ P + P @ A - P @ B @ B.T @ P / weights[2] + np.diag(weights[:2])
    assert np.max(np.abs(residual)) < 1e-9 * np.max(np.abs(P))
    K = _numeric(solution.K.subs(values), vehicle, lam)
    np.testing.assert_allclose(K, control.lqr(A, B, np.diag(weights[:2]), weights[2])[0], rtol=1e-8)


def test_restoring_forces_match_a_numeric_rotation_of_weight_and_buoyancy():
    rf = symbolic.restoring_forces()
    rng = np.random.default_rng(1)
    phi, theta, psi = rng.uniform(-1, 1, 3)
    W, B = 900.0, 880.0
    r_g, r_b = rng.normal(size=3) * 0.1, rng.normal(size=3) * 0.1
    to_body = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix().T
    f_g, f_b = to_body @ [0, 0, W], to_body @ [0, 0, -B]
    expected = -np.concatenate([f_g + f_b, np.cross(r_g, f_g) + np.cross(r_b, f_b)])
    values = {rf.weight: W, rf.buoyancy: B, **dict(zip(rf.angles, (phi, theta, psi))),
              **dict(zip(rf.r_g, r_g)), **dict(zip(rf.r_b, r_b))}
    np.testing.assert_allclose(np.array(rf.g.subs(values).evalf(), dtype=float).ravel(), expected, atol=1e-9)


def test_heave_restoring_force_vanishes_only_with_neutral_buoyancy():
    rf = symbolic.restoring_forces()
    level = {angle: 0 for angle in rf.angles}
    values = {rf.weight: 900.0, rf.buoyancy: 880.0}
    assert float(rf.g[2].subs(level).subs(values)) == pytest.approx(-20.0)
    assert rf.g.subs(rf.coincident_centres)[3:, 0] == sp.zeros(3, 1)
    assert rf.g.subs(rf.neutral_buoyancy)[2] == 0


def test_reference_transfer_matches_the_numeric_closed_loop_transfer():
    derived, lam, vehicle = symbolic.reference_transfer(), 0.1, rl.SIRI
    poles = [-0.3, -0.4, -0.05]
    K = control.place(*_augmented(vehicle, lam), poles).ravel()
    tf = rl.closed_loop_transfer(vehicle, lam, rl.StateFeedback(K))
    values = {S["m"]: vehicle.mass, S["lam"]: lam, **dict(zip(derived.gains, K))}
    for point in (0.3j, 1.0 + 0.5j, 2.0):
        assert complex(derived.transfer.subs(values).subs(S["s"], point)) == pytest.approx(complex(tf(point)),
                                                                                           rel=1e-9)
    zero = float(derived.zero.subs(dict(zip(derived.poles, poles))))
    np.testing.assert_allclose(tf.zeros().real, [zero], rtol=1e-9)
    denominator = derived.denominator.subs(dict(zip(derived.poles, poles)))
    roots = np.roots([float(c) for c in sp.Poly(denominator, S["s"]).all_coeffs()])
    np.testing.assert_allclose(np.sort(roots.real), np.sort(poles), rtol=1e-9)


def _augmented(vehicle, lam):
    system = rl.augment(rl.error_model(vehicle, lam))
    return system.A, system.B
