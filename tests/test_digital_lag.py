"""The sampled loop through a lagging thruster: its matrix and its stability limit, against c2d and simulation."""

import control
import numpy as np
import pytest

import rovlib as rl
from rovlib import digital


def paper_poles():
    """SIRI's FLC with the paper's pole-placement poles: the fast design whose sample time matters."""
    return rl.Controller(rl.SIRI, 0.1, rl.pole_placement(rl.SIRI, 0.1, [-0.625, -0.675, -38.2]))


@pytest.mark.parametrize("T, lag", [(0.03, 0.2), (2e-4, 1.0), (0.5, 0.05)])
def test_matrix_matches_c2d_of_plant_and_lag(T, lag):
    # Oracle: control.c2d (zero-order hold) of [z, z', u] with m z'' = u, lag u' = u_cmd - u.
    controller = paper_poles()
    law, m = controller.law, controller.model.mass
    plant = control.c2d(control.ss([[0, 1, 0], [0, 0, 1 / m], [0, 0, -1 / lag]], [[0], [0], [1 / lag]],
                                   np.eye(3), 0), T, method="zoh")
    A, B = np.asarray(plant.A), np.asarray(plant.B)
    phi = np.zeros((4, 4))
    phi[np.ix_([0, 1, 3], [0, 1, 3])] = A
    phi[2] = [-T, 0.0, 1.0, 0.0]
    gamma = np.zeros(4)
    gamma[[0, 1, 3]] = B[:, 0]
    K = np.array([-law.k_error, -law.k_speed, law.k_integral, 0.0])
    np.testing.assert_allclose(digital.sampled_loop_with_lag(controller, sample_time=T, lag=lag),
                               phi + np.outer(gamma, K), atol=1e-12, rtol=1e-10)


def test_matrix_reproduces_the_simulated_thruster_loop():
    # A 1 um step keeps the drag negligible: the nonlinear simulation is the linear recursion x[k+1] = A x[k].
    controller, T, lag, size = paper_poles(), 0.02, 0.1, 1e-6
    run = digital.simulate_thruster(rl.SIRI, controller, rl.step(size), 3.0, sample_time=T, lag=lag, substeps=200)
    A = digital.sampled_loop_with_lag(controller, sample_time=T, lag=lag)
    x = np.array([-size, 0.0, 0.0, 0.0])
    states = []
    for _ in run.t:
        states.append(x)
        x = A @ x
    states = np.array(states)
    np.testing.assert_allclose(run.z - size, states[:, 0], atol=1e-4 * size)
    np.testing.assert_allclose(run.w, states[:, 1], atol=1e-4 * np.max(np.abs(states[:, 1])))
    np.testing.assert_allclose(run.u, states[:, 3], atol=1e-4 * np.max(np.abs(states[:, 3])))


@pytest.mark.parametrize("lag", [0.05, 0.1, 0.5])
def test_largest_sample_time_with_lag_separates_decay_from_growth_in_simulation(lag):
    controller = paper_poles()
    limit = digital.largest_sample_time_with_lag(controller, lag=lag)
    for factor, grows in ((0.9, False), (1.1, True)):
        run = digital.simulate_thruster(rl.SIRI, controller, rl.step(1e-4), 200.0, sample_time=factor * limit,
                                        lag=lag, substeps=20)
        late_error = np.max(np.abs(run.z[-50:] - 1e-4))
        assert (late_error > 1e-4) == grows


def test_a_vanishing_lag_gives_the_limit_without_lag():
    controller = paper_poles()
    assert digital.largest_sample_time_with_lag(controller, lag=1e-7) == pytest.approx(
        digital.largest_sample_time(controller), rel=1e-4)


def test_a_lag_that_destabilizes_the_continuous_loop_is_refused():
    # Without integral action the continuous loop lag m s^3 + m s^2 + k_speed s + k_error is stable only while
    # k_speed > lag k_error (Routh); the paper's gains, 4869 N s/m and 6174 N/m, lose it beyond lag = 0.789 s.
    law = paper_poles().law
    pd = rl.Controller(rl.SIRI, 0.1, rl.PID(law.k_error - rl.SIRI.mass * 0.01, 0.0,
                                            law.k_speed - rl.SIRI.mass * 0.2))
    critical = pd.law.k_speed / pd.law.k_error
    assert digital.largest_sample_time_with_lag(pd, lag=0.9 * critical) > 0
    with pytest.raises(ValueError, match="unstable even at a 0.1 ms sample time"):
        digital.largest_sample_time_with_lag(pd, lag=1.1 * critical)


def test_bad_input():
    controller = paper_poles()
    with pytest.raises(TypeError, match="controller must be a Controller"):
        digital.sampled_loop_with_lag(rl.PID(1.0), sample_time=0.1, lag=0.1)
    for name, kwargs in (("sample_time", dict(sample_time=0.0, lag=0.1)), ("lag", dict(sample_time=0.1, lag=-1.0)),
                         ("lag", dict(sample_time=0.1, lag=float("nan")))):
        with pytest.raises(ValueError, match=f"{name} must be a finite number > 0"):
            digital.sampled_loop_with_lag(controller, **kwargs)
    with pytest.raises(ValueError, match="lag must be a finite number > 0"):
        digital.largest_sample_time_with_lag(controller, lag=0.0)
    with pytest.raises(ValueError, match="upper must be a finite number > 0"):
        digital.largest_sample_time_with_lag(controller, lag=0.1, upper=0.0)
    with pytest.raises(TypeError, match="lag must be a real number"):
        digital.largest_sample_time_with_lag(controller, lag="0.1")
