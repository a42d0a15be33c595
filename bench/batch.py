"""Benchmark: rl.simulate_batch against looping rl.simulate over the same runs, in the same process.

The runs are the robustness atlas of Chapter 9 at full size: SIRI's final pole-placement design (`rl.book_designs`)
on a 100 x 100 grid of true/model mass ratio 0.6-1.4 and drag ratio 0.5-1.5, an 8 m step over 200 s: 10 000 closed
loops, those in the light, low-drag corner saturating. The batch is timed whole (median of repeats). Looping rl.simulate over all 10 000
would take minutes, so a random subsample of the same runs is looped and its time scaled to 10 000; the script says
so in its output. The subsample also checks agreement: depth within 1 mm and settling time within 0.05 s of
rl.simulate on every sampled run. Run: make bench, or python bench/batch.py.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

import rovlib as rl

VEHICLE, DEPTH, T_FINAL = rl.SIRI, 8.0, 200.0
SIDE = 100          # 100 x 100 = 10 000 runs
SUBSAMPLE = 40      # runs looped through rl.simulate
REPEATS = 3
TARGET_SECONDS = 2.0


def grid_runs(controller):
    masses = np.linspace(0.6, 1.4, SIDE)
    drags = np.linspace(0.5, 1.5, SIDE)
    plants = [rl.Vehicle("plant", VEHICLE.mass * a, VEHICLE.drag * b, VEHICLE.thrust_max, VEHICLE.speed_max)
              for a in masses for b in drags]
    return plants, [controller] * len(plants)


def main() -> None:
    controller = rl.book_designs(VEHICLE)["PP"]
    plants, controllers = grid_runs(controller)
    n = len(plants)
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        batch = rl.simulate_batch(plants, controllers, rl.step(DEPTH), T_FINAL, output_dt=1.0)
        times.append(time.perf_counter() - start)
    batch_time = statistics.median(times)
    metrics = batch.metrics()

    rng = np.random.default_rng(0)
    sample = rng.choice(n, SUBSAMPLE, replace=False)
    depth_error, settling_error = 0.0, 0.0
    start = time.perf_counter()
    singles = [rl.simulate(plants[i], controllers[i], rl.step(DEPTH), T_FINAL) for i in sample]
    loop_time = (time.perf_counter() - start) / SUBSAMPLE * n
    every = int(round(1.0 / (singles[0].t[1] - singles[0].t[0])))
    for i, single in zip(sample, singles):
        depth_error = max(depth_error, float(np.max(np.abs(single.z[::every] - batch.z[i]))))
        expected, got = rl.step_metrics(single).settling_time, metrics[i].settling_time
        if np.isnan(expected) != np.isnan(got):
            settling_error = np.inf
        elif not np.isnan(expected):
            settling_error = max(settling_error, abs(expected - got))

    saturated = int(np.sum(metrics.saturated_fraction > 0))
    load = os.getloadavg()[0]
    print(f"load average {load:.1f} on {os.cpu_count()} cores (timings are only meaningful below about 1)")
    print(f"{n} closed loops (SIRI PP design, mass x0.6-1.4, drag x0.5-1.5), {DEPTH:g} m step over {T_FINAL:g} s;"
          f" {saturated} of them saturate")
    print(f"simulate_batch: {batch_time:.2f} s (median of {REPEATS}; integration step {batch.step:g} s, metrics on "
          f"a {batch.dt:g} s grid in continuous time, as rl.step_metrics)")
    print(f"looping rl.simulate: {loop_time:.0f} s for {n} runs, scaled from {SUBSAMPLE} random runs of the same set")
    print(f"speed-up: {loop_time / batch_time:.0f}x")
    print(f"agreement on the {SUBSAMPLE} runs: depth {1e3 * depth_error:.2g} mm (target 1 mm), settling time "
          f"{settling_error:.4f} s (target 0.05 s)")
    verdict = "meets it" if batch_time <= TARGET_SECONDS else "misses it"
    print(f"target: {n} runs in <= {TARGET_SECONDS:g} s -> {verdict} ({batch_time:.2f} s)")


if __name__ == "__main__":
    main()
