"""Benchmark: rl.simulate against python-control's input_output_response on the same closed loop.

The loop is the FLC plus pole placement on SIRI, an 8 m step over 200 s, with the thrust saturated for part of
the run. Both are checked against a tight solve_ivp reference (DOP853, rtol = atol = 1e-12). For python-control
every solve_ivp method is tried at the loosest tolerance that still reaches 1e-6 m, and the fastest is the peer.
Prints medians of repeated runs and the ratio, measured in the same process. Run: make bench.
"""

from __future__ import annotations

import statistics
import time

import control
import numpy as np
from scipy.integrate import solve_ivp

import rovlib as rl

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


def median_time(run, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main() -> None:
    controller = rl.Controller(VEHICLE, LAM, rl.pole_placement(VEHICLE, LAM, POLES))
    grid = np.linspace(0.0, T_FINAL, 4001)
    rhs = closed_loop_rhs(controller)
    reference = solve_ivp(rhs, (0, T_FINAL), [0.0, 0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12,
                          t_eval=grid, max_step=0.05).y[0]

    ours_time, response = median_time(lambda: rl.simulate(VEHICLE, controller, rl.step(DEPTH), T_FINAL),
                                      repeats=3 * REPEATS)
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
                seconds, _ = median_time(run, repeats=5)
                peers.append((seconds, method, tol, error))
                break
    peer_time, peer_method, peer_tol, peer_error = min(peers)

    print(f"closed loop: FLC (lam = {LAM}) + pole placement {POLES} on {VEHICLE.name}, {DEPTH:g} m step, "
          f"{T_FINAL:g} s; thrust saturated {100 * saturated:.1f} % of the run")
    print(f"{'':34s} {'median [ms]':>12s} {'max |z - z_ref| [m]':>20s}")
    print(f"{'rl.simulate (odeint/LSODA)':34s} {1e3 * ours_time:12.2f} {ours_error:20.1e}")
    for seconds, method, tol, error in sorted(peers):
        label = f"control.input_output_response {method}"
        print(f"{label:34s} {1e3 * seconds:12.2f} {error:20.1e}   (rtol = atol = {tol:g})")
    print(f"speed-up against the fastest python-control solver ({peer_method}): {peer_time / ours_time:.1f}x "
          f"(target >= 10x at <= {TOLERANCE:g} m)")


if __name__ == "__main__":
    main()
