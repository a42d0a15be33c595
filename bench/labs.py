"""Benchmark: how long a slider change of each lab takes in a real Jupyter kernel.

Starts the venv's ``python3`` kernel with `jupyter_client`, builds the four labs of `rovlib.labs` in it and moves
every slider of each through its range (``--changes`` positions, ends included, as a reader dragging it would),
timing each change inside the kernel with `time.perf_counter`. A change is the whole round trip of the callback:
design, simulation, metrics, redrawn figure (PNG into the `ipywidgets.Image`) and readout. The same run times the
naive approach, a new `plot_response` figure saved to PNG per change, for the ratio, and the PNG encoding of a lab
frame two ways: Pillow (what `rovlib.labs.render.encode_png` uses) against a hand-written encoder (no row filter,
zlib level 1, the labs' encoder before Pillow), so the run shows whether the encoder matters for the latency.

Run: ``.venv/bin/python bench/labs.py`` (about 30 s). Target: a median of at most 100 ms per change.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import textwrap
import time

from jupyter_client.manager import KernelManager

TARGET_MS = 100.0

KERNEL_CODE = textwrap.dedent("""
    import io, json, os, struct, time, zlib
    import numpy as np
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    import rovlib as rl
    from rovlib import labs, plotting
    from rovlib.labs.render import Renderer, encode_png
    from rovlib.labs.settings import DT

    def positions(widget, n):
        if isinstance(widget, widgets.Checkbox):
            return [bool(k % 2 == 0) != widget.value for k in range(n)]
        if isinstance(widget, widgets.Dropdown):
            options = list(widget.options)
            return [options[(options.index(widget.value) + 1 + k) % len(options)] for k in range(n)]
        if isinstance(widget, widgets.SelectionSlider):
            options = [value for _, value in widget.options]
            return [options[int(round(i))] for i in np.linspace(0, len(options) - 1, n)]
        if isinstance(widget, widgets.FloatLogSlider):
            exponents = np.round(np.linspace(widget.min, widget.max, n) / widget.step) * widget.step
            return [float(widget.base ** e) for e in np.clip(exponents, widget.min, widget.max)]
        values = np.round(np.linspace(widget.min, widget.max, n) / widget.step) * widget.step
        return [float(v) for v in np.clip(values, widget.min, widget.max)]

    result = {"labs": {}, "cpu": {}, "build": {}}
    for builder in (labs.flc_lab, labs.pid_lab, labs.pole_placement_lab, labs.lqr_lab, labs.two_dof_lab,
                    labs.minimum_time_lab, labs.robustness_lab, labs.sliding_mode_lab):
        start = time.perf_counter()
        lab = builder()
        result["build"][builder.__name__] = time.perf_counter() - start
        wall, cpu = [], []
        for name, widget in lab.controls.items():
            default = widget.value
            for value in positions(widget, __CHANGES__):
                t0, c0 = time.perf_counter(), time.process_time()
                widget.value = value
                wall.append(time.perf_counter() - t0)
                cpu.append(time.process_time() - c0)
                assert lab.readout.value
            widget.value = default
        result["labs"][builder.__name__] = wall
        result["cpu"][builder.__name__] = cpu

    naive = []
    for lam in np.linspace(0.05, 0.5, __NAIVE__):
        t0 = time.perf_counter()
        response = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, float(lam)), 8.0, 120.0, dt=DT)
        rl.step_metrics(response)
        figure = plotting.plot_response(response)
        buffer = io.BytesIO()
        figure.fig.savefig(buffer, format="png")
        plt.close(figure.fig)
        naive.append(time.perf_counter() - t0)
    result["naive"] = naive

    def hand_written_png(rgba):
        height, width = rgba.shape[:2]
        rows = np.zeros((height, 1 + 3 * width), dtype=np.uint8)
        rows[:, 1:] = rgba[:, :, :3].reshape(height, 3 * width)
        def chunk(tag, data):
            return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data))
        header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
        return (b"\\x89PNG\\r\\n\\x1a\\n" + chunk(b"IHDR", header)
                + chunk(b"IDAT", zlib.compress(rows.tobytes(), 1)) + chunk(b"IEND", b""))

    renderer = Renderer(rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.3), 8.0, 120.0, dt=DT), "FLC alone")
    renderer.render(rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.3), 8.0, 120.0, dt=DT), 120.0)
    frame = np.asarray(renderer.canvas.buffer_rgba())
    encoders = {}
    for name, encode in (("pillow", encode_png), ("hand-written zlib", hand_written_png)):
        times = []
        for _ in range(__ENCODES__):
            t0 = time.perf_counter()
            data = encode(frame)
            times.append(time.perf_counter() - t0)
        encoders[name] = {"times": times, "bytes": len(data)}
    result["encoders"] = encoders
    result["frame"] = list(frame.shape)
    result["load"] = os.getloadavg()
    print("BENCH" + json.dumps(result))
""")


def run_in_kernel(code: str, timeout: float) -> dict:
    """Execute `code` in a fresh python3 kernel and return the JSON it prints after ``BENCH``."""
    manager = KernelManager(kernel_name="python3")
    manager.start_kernel()
    client = manager.client()
    client.start_channels()
    try:
        client.wait_for_ready(timeout=60)
        message_id = client.execute(code)
        output, deadline = [], time.monotonic() + timeout
        while True:
            message = client.get_iopub_msg(timeout=max(1.0, deadline - time.monotonic()))
            if message["parent_header"].get("msg_id") != message_id:
                continue
            kind, content = message["msg_type"], message["content"]
            if kind == "stream":
                output.append(content["text"])
            elif kind == "error":
                raise RuntimeError("\n".join(content["traceback"]))
            elif kind == "status" and content["execution_state"] == "idle":
                break
        text = "".join(output)
        return json.loads(text[text.index("BENCH") + 5:])
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=True)


def _ms(values) -> str:
    values = sorted(values)
    median = 1e3 * values[len(values) // 2] if len(values) % 2 else 1e3 * (values[len(values) // 2 - 1]
                                                                          + values[len(values) // 2]) / 2
    return f"{median:7.1f}"


def _p90(values) -> str:
    values = sorted(values)
    return f"{1e3 * values[min(len(values) - 1, int(0.9 * len(values)))]:7.1f}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=10, help="slider positions per slider (default 10)")
    parser.add_argument("--naive", type=int, default=8, help="naive redraws to time (default 8)")
    parser.add_argument("--encodes", type=int, default=40, help="PNG encodings per encoder (default 40)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    code = (KERNEL_CODE.replace("__CHANGES__", str(args.changes)).replace("__NAIVE__", str(args.naive))
            .replace("__ENCODES__", str(args.encodes)))
    result = run_in_kernel(code, timeout=300)
    print(f"Slider changes in a real kernel ({os.cpu_count()} cores, load average at the end "
          f"{result['load'][0]:.1f}); {args.changes} positions per slider, ends included")
    print(f"{'lab':22s} {'changes':>7s} {'median ms':>9s} {'p90 ms':>7s} {'max ms':>7s} {'CPU median ms':>13s} "
          f"{'build ms':>8s}")
    everything, cpu = [], []
    for name, times in result["labs"].items():
        everything += times
        cpu += result["cpu"][name]
        print(f"{name:22s} {len(times):7d} {_ms(times):>9s} {_p90(times):>7s} {1e3 * max(times):7.1f} "
              f"{_ms(result['cpu'][name]):>13s} {1e3 * result['build'][name]:8.0f}")
    overall = float(_ms(everything))
    naive = float(_ms(result["naive"]))
    print(f"{'all labs':22s} {len(everything):7d} {overall:9.1f} {_p90(everything):>7s} "
          f"{1e3 * max(everything):7.1f} {_ms(cpu):>13s}")
    print(f"naive (new plot_response figure + savefig per change): median {naive:.1f} ms "
          f"({naive / overall:.1f} times the labs' median)")
    height, width = result["frame"][:2]
    for name, encoder in result["encoders"].items():
        print(f"PNG of a {width}x{height} lab frame, {name:17s}: median {float(_ms(encoder['times'])):.1f} ms, "
              f"{encoder['bytes'] / 1024:.1f} KiB")
    pillow, hand = (float(_ms(result["encoders"][k]["times"])) for k in ("pillow", "hand-written zlib"))
    print(f"encoder difference {pillow - hand:+.1f} ms per change ({100 * (pillow - hand) / overall:+.0f} % of the "
          f"labs' median)")
    verdict = "meets" if overall <= TARGET_MS else "MISSES"
    print(f"target: median <= {TARGET_MS:.0f} ms per change -> {verdict} it ({overall:.1f} ms); "
          f"benchmark took {time.perf_counter() - start:.0f} s")
    return 0 if overall <= TARGET_MS else 1


if __name__ == "__main__":
    sys.exit(main())
