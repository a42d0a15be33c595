"""Benchmark: rl.simulate against python-control's input_output_response on the same closed loop, at the same accuracy.

The loop is the FLC plus pole placement on SIRI, an 8 m step over 200 s, with the thrust saturated for part of
the run. Both are checked against a tight solve_ivp reference (DOP853, rtol = atol = 1e-13, steps of at most
0.05 s; its own error is printed, from a second solve at 1e-12). The peer is written as python-control runs fastest:
its update function returns a plain list, its input is one constant over [0, t_final] (so that its input
interpolation is short) and it is evaluated on rovlib's output grid. Every solve_ivp method is tried at tolerances
a quarter of a decade apart, from 1e-8 down, until it reaches rl.simulate's own error against the reference; the
fastest of them is the peer. The ratio is taken in the same process, five times over (each: the best of three
peer calls against the best of three runs of as many rl.simulate calls as last about one peer call, the garbage
collector off as in `timeit`), and its median is reported with the load average. It then
times the other paths of the one simulator (sampled, noisy, estimated speed, thruster, sliding mode), to compare
with earlier runs. Run: make bench, or .venv/bin/python bench/simulate.py.
"""

from __future__ import annotations

import gc
import os
import statistics
import time

import control
import numpy as np
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib import digital, smc

VEHICLE, LAM, DEPTH, T_FINAL = rl.SIRI, 0.1, 8.0, 200.0
POLES = [-0.3, -0.35, -1.0]
REPEATS = 7
ROUNDS = 5          # ratios taken, each from its own timings
TARGET = 50.0       # speed-up asked of rl.simulate at the same accuracy


def closed_loop_rhs(controller):
    m, c, umax = VEHICLE.mass, VEHICLE.drag, VEHICLE.thrust_max
    outer = controller.outer.law
    kp, kd, ki = outer.k_error, outer.k_speed, outer.k_integral
    m_hat, c_hat = controller.model.mass, controller.model.drag

    def rhs(t, x):
        z, w, integral = x.tolist()  # Python floats: numpy scalars would make every operation slower
        e = DEPTH - z
        u_cmd = c_hat * w * abs(w) + m_hat * (LAM**2 * e - 2 * LAM * w) + kp * e - kd * w + ki * integral
        u = min(max(u_cmd, -umax), umax)
        return [w, (u - c * w * abs(w)) / m, e]

    return rhs


def timed(run, repeats=REPEATS):
    """(best, median) of `repeats` runs [s], and the last result; the garbage collector off, as in `timeit`."""
    times = []
    gc.collect()
    gc.disable()
    try:
        for _ in range(repeats):
            start = time.perf_counter()
            result = run()
            times.append(time.perf_counter() - start)
    finally:
        gc.enable()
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

    def tight(tol):
        return solve_ivp(rhs, (0, T_FINAL), [0.0, 0.0, 0.0], method="DOP853", rtol=tol, atol=tol, t_eval=grid,
                         max_step=0.05).y[0]

    reference = tight(1e-13)
    reference_error = float(np.max(np.abs(tight(1e-12) - reference)))

    def ours():
        return rl.simulate(VEHICLE, controller, rl.step(DEPTH), T_FINAL)

    response = ours()
    ours_error = float(np.max(np.abs(response.z - reference)))
    saturated = float(np.mean(np.abs(response.u_cmd) > VEHICLE.thrust_max))

    system = control.nlsys(lambda t, x, u, params: rhs(t, x), None, states=3, inputs=0, outputs=3,
                           name="closed loop")
    peers = []
    for method in ("RK45", "RK23", "DOP853", "LSODA", "BDF", "Radau"):
        for tol in 10.0 ** (-8.0 - 0.25 * np.arange(21)):
            def run(method=method, tol=tol):
                return control.input_output_response(system, [0.0, T_FINAL], 0, X0=[0.0, 0.0, 0.0],
                                                     evaluation_times=grid, solve_ivp_method=method,
                                                     solve_ivp_kwargs={"rtol": tol, "atol": tol})
            start = time.perf_counter()
            z = run().outputs[0]
            if time.perf_counter() - start > 10:
                break
            error = float(np.max(np.abs(z - reference)))
            if error <= ours_error:
                seconds, _ = timed(run, repeats=3)
                peers.append((seconds, method, tol, error, run))
                break
    peer_time, peer_method, peer_tol, peer_error, peer_run = min(peers, key=lambda peer: peer[0][0])

    # rl.simulate timed in runs of as many calls as last about one peer call, so that on a loaded machine both
    # sides' samples are equally likely to be interrupted
    calls = max(1, round(peer_time[0] / timed(ours, repeats=5 * REPEATS)[0][0]))
    ratios, ours_best, peer_best = [], [], []
    for _ in range(ROUNDS):
        (ours_seconds, _), _ = timed(lambda: [ours() for _ in range(calls)], repeats=3)
        ours_seconds /= calls
        (peer_seconds, _), _ = timed(peer_run, repeats=3)
        ours_best.append(ours_seconds)
        peer_best.append(peer_seconds)
        ratios.append(peer_seconds / ours_seconds)
    load = os.getloadavg()[0]

    print(f"load average {load:.1f} on {os.cpu_count()} cores")
    print(f"closed loop: FLC (lam = {LAM}) + pole placement {POLES} on {VEHICLE.name}, {DEPTH:g} m step, "
          f"{T_FINAL:g} s; thrust saturated {100 * saturated:.1f} % of the run")
    print(f"reference: DOP853 at rtol = atol = 1e-13 (differs from 1e-12 by {reference_error:.1e} m)")
    print(f"{'':38s} {'best [ms]':>10s} {'median [ms]':>12s} {'max |z - z_ref| [m]':>20s}")
    print(f"{'rl.simulate (odeint/LSODA, 1e-10)':38s} {1e3 * min(ours_best):10.2f} "
          f"{1e3 * statistics.median(ours_best):12.2f} {ours_error:20.1e}   (best and median of the {ROUNDS} rounds, "
          f"{calls} calls each)")
    for seconds, method, tol, error, _ in sorted(peers, key=lambda peer: peer[0][0]):
        label = f"control.input_output_response {method}"
        print(f"{label:38s} {1e3 * seconds[0]:10.2f} {1e3 * seconds[1]:12.2f} {error:20.1e}   (rtol = atol = "
              f"{tol:.2g})")
    print(f"peer: {peer_method} at rtol = atol = {peer_tol:.2g}, the fastest python-control solver at rl.simulate's "
          f"error ({peer_error:.1e} <= {ours_error:.1e} m)")
    print(f"speed-up in {ROUNDS} rounds: " + ", ".join(f"{ratio:.1f}x" for ratio in ratios)
          + f"; median {statistics.median(ratios):.1f}x (target >= {TARGET:g}x) -> "
          + ("meets it" if statistics.median(ratios) >= TARGET else "misses it"))
    print(f"other paths of rl.simulate, {T_FINAL:g} s, {DEPTH:g} m step on {VEHICLE.name}:")
    for label, run in other_paths().items():
        (best, median), _ = timed(run)
        print(f"  {label:36s} {1e3 * best:10.2f} {1e3 * median:12.2f}")


if __name__ == "__main__":
    main()
