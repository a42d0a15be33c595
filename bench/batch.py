"""Benchmark: rl.simulate_batch against looping rl.simulate over the same runs, in the same process.

The runs are the robustness atlas of Chapter 9 at full size: SIRI's final pole-placement design (`rl.book_designs`)
on a 100 x 100 grid of true/model mass ratio 0.6-1.4 and drag ratio 0.5-1.5, an 8 m step over 200 s: 10 000 closed
loops, those in the light, low-drag corner saturating, each with its metrics. Looping rl.simulate (and
rl.step_metrics) over all 10 000 would take a minute, so each round loops a random subsample of the same runs and
scales its time to 10 000; the script says so in its output. Five rounds, each timing the batch and the loop back
to back, give five ratios, of which the median is reported with the load average. The batch is also timed on two
threads (rovlib.batch._THREADS = 2; the library uses one), to show what the second core adds. The last subsample and
every saturating run (few, and the least accurate: RK4 loses its order at the thrust's kinks) check agreement: depth
within 1 mm and settling time within 0.05 s of rl.simulate. Run: make bench, or .venv/bin/python bench/batch.py.
"""

from __future__ import annotations

import gc
import os
import statistics
import time

import numpy as np

import rovlib as rl
import rovlib.batch

VEHICLE, DEPTH, T_FINAL = rl.SIRI, 8.0, 200.0
SIDE = 100          # 100 x 100 = 10 000 runs
SUBSAMPLE = 40      # runs looped through rl.simulate
ROUNDS = 5
TARGET_SECONDS = 0.5


def grid_runs(controller):
    masses = np.linspace(0.6, 1.4, SIDE)
    drags = np.linspace(0.5, 1.5, SIDE)
    plants = [rl.Vehicle("plant", VEHICLE.mass * a, VEHICLE.drag * b, VEHICLE.thrust_max, VEHICLE.speed_max)
              for a in masses for b in drags]
    return plants, [controller] * len(plants)


def timed(run):
    """Seconds of one call of `run`, the garbage collector off (as in `timeit`), and its result."""
    gc.collect()
    gc.disable()
    try:
        start = time.perf_counter()
        result = run()
        return time.perf_counter() - start, result
    finally:
        gc.enable()


def main() -> None:
    controller = rl.book_designs(VEHICLE)["PP"]
    plants, controllers = grid_runs(controller)
    n = len(plants)
    rng = np.random.default_rng(0)

    def batch_run():
        batch = rl.simulate_batch(plants, controllers, rl.step(DEPTH), T_FINAL, output_dt=1.0)
        return batch, batch.metrics()

    def loop_run(sample):
        singles = [rl.simulate(plants[i], controllers[i], rl.step(DEPTH), T_FINAL) for i in sample]
        return singles, [rl.step_metrics(single) for single in singles]

    batch_times, loop_times, two_thread_times, ratios = [], [], [], []
    threads = rovlib.batch._workers()
    for _ in range(ROUNDS):
        seconds, (batch, metrics) = timed(batch_run)
        sample = rng.choice(n, SUBSAMPLE, replace=False)
        loop_seconds, (singles, single_metrics) = timed(lambda: loop_run(sample))
        loop_seconds *= n / SUBSAMPLE
        default = rovlib.batch._THREADS
        rovlib.batch._THREADS = 2
        try:
            two_threads, _ = timed(batch_run)
        finally:
            rovlib.batch._THREADS = default
        batch_times.append(seconds)
        loop_times.append(loop_seconds)
        two_thread_times.append(two_threads)
        ratios.append(loop_seconds / seconds)
    load = os.getloadavg()[0]
    batch_time = statistics.median(batch_times)

    # the agreement on the last subsample and on every saturating run, where the thrust's kinks cost RK4 its order
    saturating = np.flatnonzero(metrics.saturated_fraction > 0)
    extra, extra_metrics = loop_run(saturating)
    depth_error, settling_error, saturated_depth_error = 0.0, 0.0, 0.0
    every = int(round(1.0 / (singles[0].t[1] - singles[0].t[0])))
    for i, single, single_metric in zip(np.concatenate([sample, saturating]), singles + extra,
                                        single_metrics + extra_metrics):
        error = float(np.max(np.abs(single.z[::every] - batch.z[i])))
        if metrics.saturated_fraction[i] > 0:
            saturated_depth_error = max(saturated_depth_error, error)
        else:
            depth_error = max(depth_error, error)
        expected, got = single_metric.settling_time, metrics[i].settling_time
        if np.isnan(expected) != np.isnan(got):
            settling_error = np.inf
        elif not np.isnan(expected):
            settling_error = max(settling_error, abs(expected - got))

    saturated = saturating.size
    print(f"load average {load:.1f} on {os.cpu_count()} cores (timings are only meaningful below about 1)")
    print(f"{n} closed loops (SIRI PP design, mass x0.6-1.4, drag x0.5-1.5), {DEPTH:g} m step over {T_FINAL:g} s;"
          f" {saturated} of them saturate")
    print(f"simulate_batch: {batch_time:.2f} s, median of {ROUNDS} (" + ", ".join(f"{t:.2f}" for t in batch_times)
          + f"); {threads} thread(s); integration step {batch.step:g} s, metrics on a {batch.dt:g} s grid in "
          f"continuous time, as rl.step_metrics")
    print(f"simulate_batch on two threads (two chunks of {n // 2}): {statistics.median(two_thread_times):.2f} s, "
          f"median of {ROUNDS} (" + ", ".join(f"{t:.2f}" for t in two_thread_times) + ")")
    print(f"looping rl.simulate + rl.step_metrics: {statistics.median(loop_times):.1f} s for {n} runs, median of "
          f"{ROUNDS}, each scaled from {SUBSAMPLE} random runs of the same set")
    print("speed-up in each round: " + ", ".join(f"{r:.0f}x" for r in ratios)
          + f"; median {statistics.median(ratios):.0f}x")
    print(f"agreement with rl.simulate on the last {SUBSAMPLE} runs and the {saturated} saturating ones: depth "
          f"{1e3 * depth_error:.2g} mm on those that do not saturate, {1e3 * saturated_depth_error:.2g} mm on those "
          f"that do (target 1 mm), settling time {settling_error:.4f} s (target 0.05 s)")
    verdict = "meets it" if batch_time <= TARGET_SECONDS else "misses it"
    print(f"target: {n} runs in <= {TARGET_SECONDS:g} s -> {verdict} ({batch_time:.2f} s)")


if __name__ == "__main__":
    main()
