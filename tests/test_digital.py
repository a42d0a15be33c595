"""Sampled loop matrices, the largest sample time and the speed estimators, against independent oracles."""

import math

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib import digital, twodof

LAM = 0.1


def controllers():
    siri = rl.SIRI
    return [rl.Controller(siri, LAM, rl.pole_placement(siri, LAM, [-0.2, -0.25, -0.3])),
            rl.Controller(rl.RRC, LAM, rl.PID(kp=0.6, ki=0.05, kd=1.0))]


@pytest.mark.parametrize("index", range(2))
def test_sampled_loop_matches_c2d_of_the_closed_loop_plant(index):
    # Oracle: control.c2d (zero-order hold) of m z'' = u, with the integral by forward Euler and u = -K x.
    controller, T = controllers()[index], 0.3
    law, m = controller.law, controller.model.mass
    plant = control.c2d(control.ss([[0, 1], [0, 0]], [[0], [1 / m]], np.eye(2), 0), T, method="zoh")
    phi = np.block([[plant.A, np.zeros((2, 1))], [np.array([[-T, 0.0, 1.0]])]])
    gamma = np.vstack([plant.B, [[0.0]]])
    K = np.array([[law.k_error, law.k_speed, -law.k_integral]])
    np.testing.assert_allclose(digital.sampled_loop(controller, sample_time=T), phi - gamma @ K, atol=1e-12)


def test_small_sample_time_eigenvalues_approach_the_continuous_poles():
    controller, T = controllers()[0], 1e-4
    eigenvalues = np.linalg.eigvals(digital.sampled_loop(controller, sample_time=T))
    continuous = np.log(eigenvalues) / T
    np.testing.assert_allclose(np.sort(continuous.real), [-0.3, -0.25, -0.2], atol=1e-3)


def test_largest_sample_time_separates_decay_from_growth_in_simulation():
    # A small step keeps the drag negligible, so the nonlinear sampled simulation behaves like the matrix.
    controller = rl.Controller(rl.SIRI, LAM, rl.pole_placement(rl.SIRI, LAM, [-0.625, -0.675, -38.2]))
    limit = digital.largest_sample_time(controller)
    assert 0.04 < limit < 0.06
    for factor, grows in ((0.9, False), (1.1, True)):
        run = rl.simulate(rl.SIRI, controller, rl.step(1e-4), 20.0, sample_time=factor * limit)
        late_error = np.max(np.abs(run.z[-20:] - 1e-4))
        assert (late_error > 1e-4) == grows


def test_flc_alone_ignores_the_unused_integral_state():
    flc = rl.Controller(rl.SIRI, LAM)
    # Double integrator with PD at the FLC's gains: stable for T < 4 m / (k_w + ...); check against the matrix.
    limit = digital.largest_sample_time(flc)
    A = digital.sampled_loop(flc, sample_time=0.99 * limit)[:2, :2]
    assert np.max(np.abs(np.linalg.eigvals(A))) < 1.0
    A = digital.sampled_loop(flc, sample_time=1.01 * limit)[:2, :2]
    assert np.max(np.abs(np.linalg.eigvals(A))) > 1.0


def test_speed_filter_gain_solves_the_discrete_riccati_equation():
    f = digital.speed_filter(rl.SIRI, 0.1, 0.002, acceleration_std=0.05)  # innovation gain M
    T = 0.1
    A, C = f.A, f.C.reshape(1, 2)
    G = np.array([[T**2 / 2], [T]])
    Q, R = 0.05**2 * G @ G.T, np.array([[0.002**2]])
    P = np.eye(2)
    for _ in range(5000):  # the a priori covariance by iterating the Riccati recursion
        P = A @ (P - P @ C.T @ np.linalg.inv(C @ P @ C.T + R) @ C @ P) @ A.T + Q
    L = P @ C.T @ np.linalg.inv(C @ P @ C.T + R)
    np.testing.assert_allclose(f.gain, np.ravel(L), rtol=1e-6)
    assert np.all(np.abs(f.poles) < 1)


def test_measured_estimator_reproduces_simulate():
    controller = controllers()[0]
    a = digital.simulate_estimated(rl.SIRI, controller, 8.0, 100.0, sample_time=0.1, noise_std=0.01,
                                   estimator="measured", seed=4)
    b = rl.simulate(rl.SIRI, controller, 8.0, 100.0, sample_time=0.1, noise_std=0.01, seed=4)
    np.testing.assert_allclose(a.z, b.z, atol=1e-9)
    np.testing.assert_allclose(a.u, b.u, atol=1e-6)


def test_kalman_speed_is_far_quieter_than_a_difference():
    controller = controllers()[0]
    runs = {e: digital.simulate_estimated(rl.SIRI, controller, 8.0, 150.0, sample_time=0.1, noise_std=0.01,
                                          estimator=e, seed=2) for e in ("kalman", "difference")}
    late = {e: np.std(r.u[r.t > 100]) for e, r in runs.items()}
    assert late["kalman"] < late["difference"] / 10
    assert abs(runs["kalman"].z[-1] - 8.0) < 0.05


def test_rejects_bad_input():
    with pytest.raises(TypeError, match="Controller"):
        digital.sampled_loop(rl.PID(1.0), sample_time=0.1)
    with pytest.raises(ValueError, match="sample_time"):
        digital.sampled_loop(controllers()[0], sample_time=0.0)
    with pytest.raises(ValueError, match="estimator"):
        digital.simulate_estimated(rl.SIRI, controllers()[0], 8.0, 10.0, sample_time=0.1, noise_std=0.01,
                                   estimator="magic")
    with pytest.raises(ValueError, match="noise_std"):
        digital.speed_filter(rl.SIRI, 0.1, 0.0)


def faster_integral_pp():
    fast = [-0.17325, -0.165]
    return rl.Controller(rl.SIRI, LAM, rl.pole_placement(rl.SIRI, LAM, [*fast, -0.01]))


def test_deadband_describing_function_matches_python_control():
    def deadband(x):
        return 0.0 if abs(x) <= 1.5 else x - np.sign(x) * 1.5
    amplitudes = np.array([0.5, 1.6, 2.0, 5.0, 40.0])
    numeric = np.real(control.describing_function(deadband, amplitudes, num_points=4000))
    np.testing.assert_allclose(digital.deadband_describing_function(amplitudes, 1.5), numeric, atol=2e-4)


def test_predicted_limit_cycle_satisfies_harmonic_balance():
    controller, m, lag = faster_integral_pp(), rl.SIRI.mass, 0.5
    law = controller.law
    (cycle,) = digital.predict_limit_cycle(controller, deadband=1.0, lag=lag)
    s = 1j * cycle.frequency
    L = (law.k_speed * s**2 + law.k_error * s + law.k_integral) / (s * m * s**2 * (lag * s + 1))
    N = digital.deadband_describing_function(cycle.command_amplitude, 1.0)
    assert abs(1 + N * L) < 1e-6


def test_no_integral_no_limit_cycle_and_the_offset_stays_inside_the_deadband():
    flc = rl.Controller(rl.SIRI, LAM)
    assert digital.predict_limit_cycle(flc, deadband=1.0, lag=0.5) == []
    run = digital.simulate_thruster(rl.SIRI, flc, 8.0, 300.0, sample_time=0.05, deadband=1.0, lag=0.5)
    assert abs(8.0 - run.z[-1]) <= 1.0 / flc.law.k_error + 1e-9
    assert np.ptp(run.z[run.t > 200]) < 1e-3  # it coasts to rest: no oscillation


def test_lagging_thrust_through_the_deadband_matches_solve_ivp():
    # Oracle: the held target, the lag u' = (target - u)/lag and the plant integrated together by DOP853 over each
    # sample. Inside the deadband the thrust decays below 1e-40 N while the vehicle still coasts at 0.02 m/s.
    flc, T, lag, deadband = rl.Controller(rl.SIRI, LAM), 0.05, 0.5, 1.0
    m, c, umax, law = rl.SIRI.mass, rl.SIRI.drag, rl.SIRI.thrust_max, flc.law
    run = digital.simulate_thruster(rl.SIRI, flc, 8.0, 300.0, sample_time=T, deadband=deadband, lag=lag)
    state, integral, z = np.zeros(3), 0.0, [0.0]
    for _ in run.t[1:]:
        command = law.thrust_command(state[0], state[1], integral, 8.0)
        target = 0.0 if abs(command) <= deadband else command - math.copysign(deadband, command)
        target = min(max(target, -umax), umax)
        sol = solve_ivp(lambda t, y: [y[1], (y[2] - c * y[1] * abs(y[1])) / m, (target - y[2]) / lag], (0, T),
                        state, method="DOP853", rtol=1e-11, atol=1e-12)
        integral += T * (8.0 - state[0])
        state = sol.y[:, -1]
        z.append(state[0])
    assert np.any((np.abs(run.u) > 0.0) & (np.abs(run.u) < 1e-40) & (np.abs(run.w) > 0.01))
    np.testing.assert_allclose(run.z, z, atol=1e-6)


def test_ideal_thruster_reproduces_simulate():
    controller = controllers()[0]
    a = digital.simulate_thruster(rl.SIRI, controller, 8.0, 100.0, sample_time=0.1, substeps=3)
    b = rl.simulate(rl.SIRI, controller, 8.0, 100.0, sample_time=0.1)
    np.testing.assert_allclose(a.z, b.z, atol=1e-9)


def test_simulated_limit_cycle_amplitude_is_near_the_describing_function():
    controller = faster_integral_pp()
    (cycle,) = digital.predict_limit_cycle(controller, deadband=1.0, lag=0.5)
    run = digital.simulate_thruster(rl.SIRI, controller, 8.0, 3000.0, sample_time=0.05, deadband=1.0, lag=0.5)
    late = run.z[run.t > 1500]
    amplitude = (late.max() - late.min()) / 2
    assert amplitude == pytest.approx(cycle.depth_amplitude, rel=0.15)


def test_anti_windup_acts_under_the_thruster():
    # Oracle: the held target, the lag and the plant integrated together by DOP853 over each sample, with the
    # back-calculation term k_aw (clip(u_cmd) - u_cmd) in the integral. The old copy of the loop left it out.
    controller = rl.Controller(rl.NEROV, LAM, rl.ziegler_nichols(rl.NEROV, LAM).pid, anti_windup=True)
    law, T, lag, deadband = controller.law, 0.1, 0.3, 0.5
    m, c, umax = rl.NEROV.mass, rl.NEROV.drag, rl.NEROV.thrust_max
    run = digital.simulate_thruster(rl.NEROV, controller, 8.0, 60.0, sample_time=T, deadband=deadband, lag=lag)
    state, integral, z, windup = np.zeros(3), 0.0, [0.0], 0.0
    for _ in run.t[1:]:
        command = law.thrust_command(state[0], state[1], integral, 8.0)
        target = 0.0 if abs(command) <= deadband else command - math.copysign(deadband, command)
        target = min(max(target, -umax), umax)
        sol = solve_ivp(lambda t, y: [y[1], (y[2] - c * y[1] * abs(y[1])) / m, (target - y[2]) / lag], (0, T),
                        state, method="DOP853", rtol=1e-11, atol=1e-12)
        correction = law.k_antiwindup * (min(max(command, -umax), umax) - command)
        windup = min(windup, correction)
        integral += T * ((8.0 - state[0]) + correction)
        state = sol.y[:, -1]
        z.append(state[0])
    assert windup < -1.0  # the term acted
    np.testing.assert_allclose(run.z, z, atol=1e-5)


def minimum_time_move():
    return rl.minimum_time(rl.SIRI, 8.0).as_reference()


def test_estimated_loop_feeds_a_smooth_reference_forward():
    # The issue's case: without r' and r'' the measured-speed sampled loop lagged this move by 0.84 m; with them it
    # stays as close as rl.simulate in continuous time.
    controller = twodof.two_dof_controller(rl.SIRI)
    reference = minimum_time_move()
    run = digital.simulate_estimated(rl.SIRI, controller, reference, 60.0, sample_time=0.05, noise_std=0,
                                     estimator="measured")
    continuous = rl.simulate(rl.SIRI, controller, reference, 60.0)
    assert np.max(np.abs(continuous.z - continuous.r)) < 0.03
    assert np.max(np.abs(run.z - run.r)) < 0.03
    np.testing.assert_allclose(run.r, reference(run.t))


def test_thruster_loop_feeds_a_smooth_reference_forward():
    controller = twodof.two_dof_controller(rl.SIRI)
    run = digital.simulate_thruster(rl.SIRI, controller, minimum_time_move(), 60.0, sample_time=0.05)
    assert np.max(np.abs(run.z - run.r)) < 0.03


@pytest.mark.parametrize("call", [
    lambda **k: digital.simulate_estimated(rl.SIRI, controllers()[0], noise_std=0.01, **k),
    lambda **k: digital.simulate_thruster(rl.SIRI, controllers()[0], deadband=1.0, lag=0.5, **k),
])
def test_wrappers_share_the_drivers_validation(call):
    with pytest.raises(ValueError, match="sample_time"):  # the cap on the samples of a run
        call(reference=8.0, t_final=1e7, sample_time=0.1)
    with pytest.raises(TypeError, match="reference"):  # a bool is not a depth
        call(reference=True, t_final=100.0, sample_time=0.1)
    with pytest.raises(ValueError, match="sample_time"):  # the loop's time constant
        call(reference=8.0, t_final=1000.0, sample_time=20.0)


def test_a_kalman_filter_designed_for_another_sample_time_is_refused():
    f = digital.speed_filter(rl.SIRI, 0.2, 0.01)
    with pytest.raises(ValueError, match="sensor.*sample_time"):
        digital.simulate_estimated(rl.SIRI, controllers()[0], 8.0, 100.0, sample_time=0.1, noise_std=0.01,
                                   estimator=f)
    with pytest.raises(TypeError, match="seed"):  # checked with zero noise too
        digital.simulate_estimated(rl.SIRI, controllers()[0], 8.0, 100.0, sample_time=0.1, noise_std=0.0,
                                   seed=1.5)
