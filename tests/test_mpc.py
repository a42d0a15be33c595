"""rovlib.mpc against independent oracles: a direct simulation of the double integrator, scipy's zero-order hold,
the KKT conditions, python-control's optimal control solver, and the limits on the simulated continuous response."""

import math

import control as ct
import control.optimal as opt
import numpy as np
import pytest
from scipy.optimize import LinearConstraint
from scipy.signal import cont2discrete

import rovlib as rl
from rovlib.mpc import ModelPredictive, mpc_design, prediction_matrices, solve_qp
from rovlib.twodof import mismatched_plants


def test_prediction_matrices_match_a_direct_simulation_of_the_double_integrator():
    T, N = 0.4, 9
    Gz, Gw = prediction_matrices(T, N)
    # scipy's exact zero-order hold of z'' = v, then the recursion x_(j+1) = A x_j + B v_j step by step
    A, B, *_ = cont2discrete((np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]), np.eye(2),
                              np.zeros((2, 1))), T, method="zoh")
    rng = np.random.default_rng(3)
    V, x0 = rng.normal(size=N), np.array([1.3, -0.7])
    x, path = x0.copy(), []
    for v in V:
        x = A @ x + B[:, 0] * v
        path.append(x.copy())
    path = np.array(path)
    j = np.arange(1, N + 1)
    np.testing.assert_allclose(x0[0] + j * T * x0[1] + Gz @ V, path[:, 0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(x0[1] + Gw @ V, path[:, 1], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("robust", [False, True])
def test_the_qp_optimum_meets_the_kkt_conditions(robust):
    design = mpc_design(rl.SIRI, robust=robust)
    qp = design.problem(2.0, 0.3, 8.0, speeds=np.linspace(0.3, 0.0, design.horizon))
    x, mu, nu = solve_qp(qp)
    slack = qp.b - qp.A @ x
    assert slack.min() > -1e-8                                           # primal feasible
    np.testing.assert_allclose(qp.E @ x, qp.e, atol=1e-8)
    assert mu.min() > -1e-9                                              # dual feasible
    assert np.abs(mu * slack).max() < 1e-6                               # complementary
    gradient = qp.H @ x + qp.f + qp.A.T @ mu + qp.E.T @ nu
    assert np.abs(gradient).max() < 1e-6 * max(1.0, np.abs(qp.f).max())  # stationary


def test_the_plan_agrees_with_control_optimal_on_the_same_finite_horizon_problem():
    # One linearization along the measured speed held: the thrust constraint is then the same at every step, a
    # linear constraint on (x_j, v_j) that control.optimal can pose.
    vehicle, T, N, z0, w0, r = rl.SIRI, 0.5, 12, 0.0, 0.2, 1.0
    design = ModelPredictive(vehicle, T, N, False, 0.0, 0.0, effort_weight=0.05, overshoot_allowance=0.01)
    x, *_ = solve_qp(design.problem(z0, w0, r))
    m, c, umax, wmax = vehicle.mass, vehicle.drag, vehicle.thrust_max, vehicle.speed_max
    s = 2 * abs(w0)
    # u = m v + c (g(w0) + s (w + T v / 2 - w0)) within +-umax
    row, offset = [0.0, c * s, m + c * s * T / 2], c * (w0 * abs(w0) - s * w0)
    sys = ct.ss([[1.0, T], [0.0, 1.0]], [[T * T / 2], [T]], np.eye(2), 0.0, dt=T)
    constraints = [(LinearConstraint, np.array([row]), [-umax - offset], [umax - offset]),
                   (LinearConstraint, np.array([[0.0, 1.0, 0.0]]), [-wmax], [wmax]),
                   (LinearConstraint, np.array([[1.0, 0.0, 0.0]]), [-np.inf], [r + 0.01])]
    Q, R = np.diag([design.depth_weight, design.speed_weight]), np.array([[design.effort_weight]])
    cost = opt.quadratic_cost(sys, Q, R, x0=[r, 0.0], u0=0.0)
    terminal = [opt.state_range_constraint(sys, [r, 0.0], [r, 0.0])]
    result = opt.solve_ocp(sys, np.arange(N + 1) * T, [z0, w0], cost, constraints, terminal_constraints=terminal,
                           initial_guess=np.zeros((1, N + 1)), minimize_options={"ftol": 1e-12, "maxiter": 500})
    assert result.success
    np.testing.assert_allclose(result.inputs[0, :N], x, atol=2e-3)
    Gz, Gw = prediction_matrices(T, N)
    np.testing.assert_allclose(result.states[0, 1:], z0 + np.arange(1, N + 1) * T * w0 + Gz @ x, atol=1e-3)


def _limits_kept(response, vehicle):
    metrics = rl.step_metrics(response)
    return metrics, rl.PAPER_SPECIFICATION.violations(metrics)


@pytest.mark.parametrize("vehicle", [rl.SIRI, rl.NEROV])
def test_the_nominal_design_meets_the_specification_near_the_minimum_time(vehicle):
    design = mpc_design(vehicle)
    response = rl.simulate(vehicle, design, rl.step(8.0), 120.0)
    assert response.sample_time == design.sample_time
    metrics, violations = _limits_kept(response, vehicle)
    assert violations == []
    # the continuous response: peak speed between samples, thrust at every sample
    assert metrics.peak_speed <= vehicle.speed_max and np.abs(response.u).max() <= vehicle.thrust_max
    assert metrics.settling_time <= 1.03 * rl.minimum_time(vehicle, 8.0).duration
    # the terminal constraint: at the target, at rest
    assert abs(response.z[-1] - 8.0) < 1e-6 and abs(response.w[-1]) < 1e-6


def test_the_robust_design_keeps_the_limits_on_the_nine_mismatched_plants():
    vehicle = rl.SIRI
    design = mpc_design(vehicle, robust=True)
    tmin = rl.minimum_time(vehicle, 8.0).duration
    for plant in mismatched_plants(vehicle):
        metrics, violations = _limits_kept(rl.simulate(plant, design, rl.step(8.0), 120.0), plant)
        assert violations == [], (plant.mass_factor, plant.drag_factor)
        assert metrics.settling_time <= 1.15 * tmin


def test_the_robust_design_removes_the_offset_of_a_constant_disturbance():
    design = mpc_design(rl.SIRI, robust=True)
    response = rl.simulate(rl.SIRI, design, rl.step(8.0), 200.0, disturbance=5.0)
    assert abs(response.z[-1] - 8.0) < 1e-3
    # the trim estimate has become the disturbance (d = u at rest)
    assert design.k_integral * response.integral[-1] == pytest.approx(5.0, abs=0.05)


def test_simulate_takes_the_controllers_sample_time_and_refuses_another():
    design = mpc_design(rl.SIRI, sample_time=0.25, horizon=80)
    response = rl.simulate(rl.SIRI, design, 2.0, 20.0)
    np.testing.assert_allclose(np.diff(response.t), 0.25)
    assert rl.simulate(rl.SIRI, design, 2.0, 20.0, sample_time=0.25).z.tolist() == response.z.tolist()
    with pytest.raises(ValueError, match="sample_time"):
        rl.simulate(rl.SIRI, design, 2.0, 20.0, sample_time=0.5)


@pytest.mark.parametrize("arguments, name", [
    (dict(vehicle="X"), "vehicle"), (dict(distance=-1.0), "distance"), (dict(distance=1e5), "distance"),
    (dict(robust=1), "robust"), (dict(sample_time=0.0), "sample_time"), (dict(sample_time=10.0), "sample_time"),
    (dict(horizon=1), "horizon"), (dict(horizon=2.5), "horizon"), (dict(horizon=10_000), "horizon")])
def test_bad_arguments_are_refused_naming_them(arguments, name):
    call = {"vehicle": rl.SIRI, **arguments}
    with pytest.raises((ValueError, TypeError), match=name):
        mpc_design(**call)


def test_the_robust_braking_margin_makes_the_worst_plant_brake_as_planned():
    from rovlib.mpc import braking_margin

    for vehicle in rl.VEHICLES.values():
        mu = braking_margin(vehicle)
        w = min(vehicle.speed_max, vehicle.terminal_speed)
        planned = ((1 - mu) * vehicle.thrust_max + vehicle.drag * w * w) / vehicle.mass
        worst = (vehicle.thrust_max + 0.7 * vehicle.drag * w * w) / (1.2 * vehicle.mass)
        assert math.isclose(planned, worst, rel_tol=1e-12)
