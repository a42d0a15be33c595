"""Benchmark: rl.simulate against python-control's input_output_response on the same closed loop.

The loop is the FLC plus pole placement on SIRI, an 8 m step over 200 s, with the thrust saturated for part of
the run. Both are checked against a tight solve_ivp reference (DOP853, rtol = atol = 1e-12). For python-control
every solve_ivp method is tried at the loosest tolerance that still reaches 1e-6 m, and the fastest is the peer.
Prints the best and the median of repeated runs and the ratios, measured in the same process: the best (as
`timeit` reports) is the one that a loaded machine disturbs least. It then times the other paths of the one
simulator (sampled, noisy, estimated speed, thruster, sliding mode), to compare with earlier runs. Run: make bench.
"""

from __future__ import annotations

import statistics
import time

import control
import numpy as np
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib import digital, smc

VEHICLE, LAM, DEPTH, T_FINAL = rl.SIRI, 0.1, 8.0, 200.0
POLES = [-0.3, -0.35, -1.0]
TOLERANCE = 1e-6  # m
REPEATS = 7


def closed_loop_rhs(controller):
    m, c, umax = VEHICLE.mass, VEHICLE.drag, VEHICLE.thrust_max
    outer = controller.outer.law
    kp, kd, ki = outer.k_error, outer.k_speed, outer.k_integral
    m_hat, c_hat = controller.model.mass, controller.model.drag

    def rhs(t, x):
        z, w, integral = x
        e = DEPTH - z
        u_cmd = c_hat * w * abs(w) + m_hat * (LAM**2 * e - 2 * LAM * w) + kp * e - kd * w + ki * integral
        u = min(max(u_cmd, -umax), umax)
        return np.array([w, (u - c * w * abs(w)) / m, e])

    return rhs


def timed(run, repeats=REPEATS):
    """(best, median) of `repeats` runs [s], and the last result."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return (min(times), statistics.median(times)), result


def other_paths():
    pp = rl.Controller(VEHICLE, LAM, rl.pole_placement(VEHICLE, LAM, [-0.2, -0.25, -0.3]))
    sliding = smc.sliding_mode(VEHICLE)
    return {
        "sampled, 0.1 s": lambda: rl.simulate(VEHICLE, pp, DEPTH, T_FINAL, sample_time=0.1),
        "sampled, noisy depth": lambda: rl.simulate(VEHICLE, pp, DEPTH, T_FINAL, sample_time=0.1, noise_std=0.02,
                                                    seed=1),
        "Kalman speed": lambda: digital.simulate_estimated(VEHICLE, pp, DEPTH, T_FINAL, sample_time=0.1,
                                                           noise_std=0.02, seed=1),
        "difference speed": lambda: digital.simulate_estimated(VEHICLE, pp, DEPTH, T_FINAL, sample_time=0.1,
                                                               noise_std=0.02, estimator="difference", seed=1),
        "thruster, 0.05 s, lag": lambda: digital.simulate_thruster(VEHICLE, pp, DEPTH, T_FINAL, sample_time=0.05,
                                                                   deadband=1.0, lag=0.5),
        "sliding mode": lambda: smc.simulate_smc(VEHICLE, sliding, DEPTH, T_FINAL),
        "sliding mode, sampled": lambda: smc.simulate_smc(VEHICLE, sliding, DEPTH, T_FINAL, sample_time=0.1),
    }


def main() -> None:
    controller = rl.Controller(VEHICLE, LAM, rl.pole_placement(VEHICLE, LAM, POLES))
    grid = np.linspace(0.0, T_FINAL, 4001)
    rhs = closed_loop_rhs(controller)
    reference = solve_ivp(rhs, (0, T_FINAL), [0.0, 0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12,
                          t_eval=grid, max_step=0.05).y[0]

    ours_time, response = timed(lambda: rl.simulate(VEHICLE, controller, rl.step(DEPTH), T_FINAL),
                                repeats=5 * REPEATS)
    ours_error = float(np.max(np.abs(response.z - reference)))
    saturated = float(np.mean(np.abs(response.u_cmd) > VEHICLE.thrust_max))

    system = control.nlsys(lambda t, x, u, params: rhs(t, x), None, states=3, inputs=0, outputs=3,
                           name="closed loop")
    peers = []
    for method in ("RK45", "RK23", "DOP853", "LSODA", "BDF", "Radau"):
        for tol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11):
            def run(method=method, tol=tol):
                return control.input_output_response(system, grid, 0, X0=[0.0, 0.0, 0.0], solve_ivp_method=method,
                                                     solve_ivp_kwargs={"rtol": tol, "atol": tol})
            start = time.perf_counter()
            z = run().outputs[0]
            if time.perf_counter() - start > 20:
                break
            error = float(np.max(np.abs(z - reference)))
            if error <= TOLERANCE:
                seconds, _ = timed(run, repeats=5)
                peers.append((seconds, method, tol, error))
                break
    peer_time, peer_method, peer_tol, peer_error = min(peers)

    print(f"closed loop: FLC (lam = {LAM}) + pole placement {POLES} on {VEHICLE.name}, {DEPTH:g} m step, "
          f"{T_FINAL:g} s; thrust saturated {100 * saturated:.1f} % of the run")
    print(f"{'':38s} {'best [ms]':>10s} {'median [ms]':>12s} {'max |z - z_ref| [m]':>20s}")
    print(f"{'rl.simulate (odeint/LSODA)':38s} {1e3 * ours_time[0]:10.2f} {1e3 * ours_time[1]:12.2f} "
          f"{ours_error:20.1e}")
    for seconds, method, tol, error in sorted(peers):
        label = f"control.input_output_response {method}"
        print(f"{label:38s} {1e3 * seconds[0]:10.2f} {1e3 * seconds[1]:12.2f} {error:20.1e}   (rtol = atol = {tol:g})")
    print(f"speed-up against the fastest python-control solver ({peer_method}): best {peer_time[0] / ours_time[0]:.1f}x, "
          f"median {peer_time[1] / ours_time[1]:.1f}x (target >= 50x at <= {TOLERANCE:g} m)")
    print(f"other paths of rl.simulate, {T_FINAL:g} s, {DEPTH:g} m step on {VEHICLE.name}:")
    for label, run in other_paths().items():
        (best, median), _ = timed(run)
        print(f"  {label:36s} {1e3 * best:10.2f} {1e3 * median:12.2f}")


if __name__ == "__main__":
    main()
