"""Designs checked against independent oracles: eigenvalues, the Riccati residual, simulation and the analytic limits.

The sympy derivations of the same models are checked in tests/test_symbolic.py."""

import dataclasses
import math

import control
import numpy as np
import pytest

import rovlib as rl

LAM = 0.1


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


def test_ziegler_nichols_gains_are_the_textbook_table_on_the_analytic_reading():
    # Textbook (Ogata, Table 8-1, first method): Kp = 1.2 T / (K L), Ti = 2 L, Td = 0.5 L, applied to the exact
    # L = (3 - e)/lam = 2.817 s, T = e/lam = 27.18 s and K = 1/(m lam^2) of SIRI at lam = 0.1, worked out by hand:
    # Kp = 1.2 * 27.183 * 1.23275 / 2.8172 = 14.274 N/m, Ti = 5.634 s, Td = 1.4086 s.
    zn = rl.ziegler_nichols(rl.SIRI, LAM)
    assert zn.pid.kp == pytest.approx(14.274, rel=1e-4)
    assert zn.pid.ki == pytest.approx(14.274 / 5.6344, rel=1e-4)
    assert zn.pid.kd == pytest.approx(14.274 * 1.4086, rel=1e-4)
    # The paper's printed variant: Kp = 1.2 T / L = 11.579 (no process gain), Ti = 1/(2 L) = 0.17748 s.
    assert zn.pid_as_printed.kp == pytest.approx(11.579, rel=1e-4)
    assert zn.pid_as_printed.ki == pytest.approx(11.579 / 0.17748, rel=1e-4)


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
    lambda lam: rl.closed_loop_transfer(rl.SIRI, lam),
    lambda lam: rl.flc_step_limits(rl.SIRI, lam),
])
@pytest.mark.parametrize("lam", [0.0, -0.1, math.nan, 1e3])
def test_nonpositive_lambda_rejected(design, lam):
    with pytest.raises(ValueError, match=r"lam must be a finite number in \[1e-06, 100\] \[1/s\]"):
        design(lam)


def test_nearly_repeated_poles_are_placed_exactly():
    # A near-double pole from a critically damped quadratic: control.place alone can miss it.
    poles = [*np.roots([1.0, 0.2, 0.01 - 1e-12]), -0.1]
    sys = rl.augment(rl.error_model(rl.SIRI, LAM))
    K = rl.pole_placement(rl.SIRI, LAM, poles).K
    np.testing.assert_allclose(np.poly(sys.A - sys.B @ K[np.newaxis, :]), np.real(np.poly(poles)), rtol=1e-6,
                               atol=1e-12)


# --- closed_loop_transfer: the one closed-loop cubic ------------------------------------------------------------

@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_transfer_step_matches_unsaturated_simulation(vehicle):
    pid = rl.ziegler_nichols(vehicle, LAM).pid
    depth = 0.05  # small enough that the thrust never saturates
    response = rl.simulate(vehicle, rl.Controller(vehicle, LAM, pid), depth, 150.0, dt=0.5)
    assert np.max(np.abs(response.u_cmd)) < vehicle.thrust_max
    linear = control.step_response(rl.closed_loop_transfer(vehicle, LAM, pid), response.t).outputs
    np.testing.assert_allclose(response.z, depth * linear, atol=1e-6 * depth)


def test_state_feedback_transfer_has_placed_poles_and_zero_formula():
    poles = np.array([-0.2, -0.25, -0.3])
    tf = rl.closed_loop_transfer(rl.NEROV, LAM, rl.pole_placement(rl.NEROV, LAM, poles))
    np.testing.assert_allclose(np.sort(tf.poles().real), np.sort(poles), rtol=1e-8)
    np.testing.assert_allclose(tf.zeros().real, [-1.0 / np.sum(1.0 / np.abs(poles))], rtol=1e-8)
    assert float(control.dcgain(tf)) == pytest.approx(1.0)


def test_flc_alone_transfer_is_critically_damped():
    tf = rl.closed_loop_transfer(rl.RRC, LAM)
    np.testing.assert_allclose(tf.poles(), [-LAM, -LAM], atol=1e-6)
    assert tf.zeros().size == 0
    assert float(control.dcgain(tf)) == pytest.approx(1.0)


# --- Bryson's weights ---------------------------------------------------------------------------------------------

def test_bryson_weights_scale_each_state_and_send_the_poles_to_minus_a_and_minus_eps():
    # Independent property (symmetric root locus): as rho grows, two LQR poles approach -a and -eps.
    a, eps = 0.3, 0.01
    Q, R = rl.bryson_weights(rl.NEROV, a, eps, 1.0, depth=4.0)
    np.testing.assert_allclose(Q, [1 / 16, 1 / (0.09 * 16), 1e-4 / 16])
    assert R == pytest.approx(1 / rl.NEROV.thrust_max**2)
    poles = np.sort(rl.lqr(rl.NEROV, LAM, *rl.bryson_weights(rl.NEROV, a, eps, 1e8, depth=4.0)).poles.real)
    assert poles[2] == pytest.approx(-eps, rel=1e-3) and poles[1] == pytest.approx(-a, rel=1e-3)
    assert poles[0] < -100 * a


# --- flc_step_limits against closed-loop simulations just below and just above each limit ------------------------

def flc_metrics(vehicle, depth, lam=LAM):
    response = rl.simulate(vehicle, rl.Controller(vehicle, lam), rl.step(depth), 12.0 / lam, dt=0.01)
    return rl.step_metrics(response)


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_largest_depth_is_the_edge_of_the_feasible_steps(vehicle):
    limits = rl.flc_step_limits(vehicle, LAM)
    assert limits.largest_depth == min(limits.speed_limited_depth, limits.thrust_limited_depth)
    below, above = flc_metrics(vehicle, 0.99 * limits.largest_depth), flc_metrics(vehicle, 1.01 * limits.largest_depth)
    assert below.saturated_fraction == 0.0 and not below.speed_limit_exceeded
    binding_broken = above.speed_limit_exceeded if limits.binding == "speed" else above.saturated_fraction > 0
    assert binding_broken


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_thrust_limited_depth_alone(vehicle):
    free = dataclasses.replace(vehicle, speed_max=100.0)  # only the thrust can bind
    depth = rl.flc_step_limits(free, LAM).thrust_limited_depth
    assert depth == pytest.approx(rl.flc_step_limits(vehicle, LAM).thrust_limited_depth)
    below, above = flc_metrics(free, 0.995 * depth), flc_metrics(free, 1.005 * depth)
    assert below.saturated_fraction == 0.0
    assert 0.98 * vehicle.thrust_max < below.peak_thrust < vehicle.thrust_max  # the limit is tight
    assert above.saturated_fraction > 0.0


@pytest.mark.parametrize("lam", [0.05, 0.1, 0.2])
def test_speed_limited_depth_is_analytic(lam):
    limits = rl.flc_step_limits(rl.RRC, lam)
    assert limits.speed_limited_depth == pytest.approx(rl.RRC.speed_max * math.e / lam, rel=1e-12)
    assert flc_metrics(rl.RRC, 1.0, lam).peak_speed == pytest.approx(lam / math.e, rel=1e-4)


def test_small_drag_limit_is_the_initial_thrust():
    # With negligible drag the largest thrust is the initial one, m lam^2 R, so R = thrust_max / (m lam^2).
    vehicle = rl.Vehicle("light", mass=100.0, drag=1e-9, thrust_max=10.0, speed_max=100.0)
    assert rl.flc_step_limits(vehicle, LAM).thrust_limited_depth == pytest.approx(10.0 / (100.0 * LAM**2), rel=1e-6)
