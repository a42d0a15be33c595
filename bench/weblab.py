"""Benchmark: a slider change of the static labs in headless Chromium, beside the kernel labs' in the same run.

Serves the built book (``_build/html``; ``make book`` first) on 127.0.0.1, opens chapters 2-5 and 7-12 in headless
Chromium and moves every range slider of each lab through ``--changes`` positions (ends included), as
`bench/labs.py` does in the kernel. A change is timed in the page with ``performance.now()`` around ``rovLab.set``: design, simulation,
metrics, readout and the redraw of the three uPlot panels (uPlot draws in a microtask, which ``set``'s promise
waits for). Then the same run starts a Jupyter kernel and times the ipywidgets labs (bench/labs.py's kernel code),
and prints both medians; it also prints the engine's agreement with rovlib over the Node fixtures
(weblab/agreement.mjs) and each chapter's page weight.

The book is served as a static host serves it, text files gzipped (tests/browser/slowline.py), so the page weights
are bytes on the wire; the labs' own files (uPlot, the labs' script, style, configuration and noise) are weighed
against the rest of their page. Each chapter with a lab is also opened on emulated slow 4G (400 ms latency,
1.6 Mbit/s) with a 4x slower CPU (Chromium's DevTools Protocol), timing how long after navigation its lab answers a
key press.

Run: ``.venv/bin/python bench/weblab.py`` (about two minutes). Targets: median at most 16 ms per change (one
frame; chapter 12's MPC lab, whose change solves a QP per sample, against its own 50 ms, `OWN_BUDGET_MS`); a
chapter with a lab at most 800 kB gzipped, and its lab answering at most 6 s after navigation on slow 4G.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"
TARGET_MS = 16.0
WEIGHT_MAX = 800_000
SLOW_LINE_MAX_MS = 6000.0
CHAPTERS = {"flc": "02-feedback-linearization", "pid": "03-ziegler-nichols", "pole_placement": "04-pole-placement",
            "lqr": "05-lqr", "two_dof": "08-two-degree-of-freedom"}
CHAPTERS["sliding_mode"] = "11-sliding-mode"  # chapter 11's lab
CHAPTERS.update(minimum_time="07-minimum-time", robustness="09-robustness", real_vehicle="10-real-vehicle")
CHAPTERS["mpc"] = "12-model-predictive-control"  # chapter 12's lab, measured against its own budget
OWN_BUDGET_MS = {"mpc": 50.0}
"""Labs whose change re-runs far more than a simulation (chapter 12's: a QP per sample), each against a budget of
its own: left out of the one-frame median of the others."""
PLAIN = ["01-heave-model", "06-comparison"]

WEIGHT_JS = """() => {
  // bytes of the page and of everything it loaded (fresh context: nothing cached), and the number of requests
  const entries = [...performance.getEntriesByType('navigation'), ...performance.getEntriesByType('resource')];
  const labs = entries.filter(e => /\/_static\/(weblab|uplot)\//.test(e.name));  // the labs' own files
  return {bytes: entries.reduce((s, e) => s + (e.encodedBodySize || 0), 0), requests: entries.length,
          labs: labs.reduce((s, e) => s + (e.encodedBodySize || 0), 0)};
}"""

PAGE_JS = """async n => {
  const root = document.querySelector('div.rov-lab'), lab = root.rovLab, times = [];
  const defaults = lab.values();
  for (const input of root.querySelectorAll('input[type=range]')) {
    const min = +input.min, max = +input.max, step = +input.step;
    for (let k = 0; k < n; k++) {
      input.value = String(Math.min(max, min + Math.round((max - min) * k / (n - 1) / step) * step));
      // the physical value of that position, as the input event handler reads it
      const p = window.ROV_LAB_CONFIG.labs[lab.labName].parameters.find(q => q.name === input.name);
      const value = {[input.name]: p.kind === 'log' ? 10 ** +input.value
        : p.kind === 'stops' ? p.options[+input.value] : +input.value};
      const t0 = performance.now();
      await lab.set(value);
      times.push(performance.now() - t0);
    }
    await lab.set({[input.name]: defaults[input.name]});
  }
  return times;
}"""


def median_ms(values) -> float:
    return float(statistics.median(values))


def browser_bench(changes: int, html: Path = HTML, labs: bool = True) -> tuple[dict, dict, dict]:
    from playwright.sync_api import sync_playwright

    sys.path.insert(0, str(ROOT))
    from tests.browser.slowline import serve_gzip, slow_line_visit

    times, weights, slow = {}, {}, {}
    with serve_gzip(html) as root:
        base = root + "notebooks/"
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=os.environ.get("CHROMIUM", "/usr/bin/chromium"),
                                        args=["--headless", "--no-sandbox", "--disable-gpu"])
            for name in [*CHAPTERS.values(), *PLAIN]:
                page = browser.new_page(viewport={"width": 1280, "height": 900})
                page.goto(base + name + ".html", wait_until="load")
                try:  # the last fonts and images; a loaded machine may never give 500 ms of network quiet
                    page.wait_for_load_state("networkidle", timeout=10_000)
                except Exception:  # noqa: BLE001 - then weigh what has loaded
                    pass
                weights[name] = page.evaluate(WEIGHT_JS)
                lab = next((k for k, v in CHAPTERS.items() if v == name), None)
                if lab and labs:
                    page.wait_for_function("() => document.querySelector('div.rov-lab').rovLab")
                    page.evaluate(PAGE_JS, 3)  # warm up the JIT as a reader's first moves do
                    times[lab] = page.evaluate(PAGE_JS, changes)
                page.close()
                if lab:
                    slow[name] = slow_line_visit(browser, base + name + ".html")
            browser.close()
    return times, weights, slow


def print_weights(weights: dict, slow: dict | None = None) -> bool:
    """Print each chapter's weight (and its slow-line time); True when the chapters with labs meet the targets."""
    plain = min(weights[name]["bytes"] for name in PLAIN)
    slow = slow or {}
    print("page weight (the page and every file it loads, gzipped bytes on the wire, resource timing); lab answers "
          "a key press after navigation on slow 4G with a 4x slower CPU:")
    ok = True
    for name, w in weights.items():
        line = (f"  {name:28s} {w['bytes'] / 1e3:7.0f} kB {w['requests']:4d} requests  {w['bytes'] / plain:4.2f} x "
                "the lighter chapter without labs")
        if w["labs"]:
            share = 100 * w["labs"] / (w["bytes"] - w["labs"])
            line += f"; labs' files {w['labs'] / 1e3:4.0f} kB, {share:3.0f} % of the rest"
        if name in slow:
            line += f"; lab mounted {slow[name].mounted_ms / 1e3:4.1f} s, answered {slow[name].responded_ms / 1e3:4.1f} s"
            ok = ok and w["bytes"] <= WEIGHT_MAX and slow[name].responded_ms <= SLOW_LINE_MAX_MS
        print(line)
    print(f"target: a chapter with a lab <= {WEIGHT_MAX / 1e3:.0f} kB gzipped and answering <= "
          f"{SLOW_LINE_MAX_MS / 1e3:.0f} s on slow 4G -> {'meets' if ok else 'MISSES'} it")
    return ok


def kernel_bench(changes: int) -> list[float]:
    sys.path.insert(0, str(ROOT / "bench"))
    import labs  # bench/labs.py

    code = labs.KERNEL_CODE.replace("__CHANGES__", str(changes))
    code = re.sub(r"__[A-Z]+__", "1", code)
    result = labs.run_in_kernel(code, timeout=600)
    return [1e3 * t for times in result["labs"].values() for t in times]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=10, help="positions per slider (default 10)")
    parser.add_argument("--no-kernel", action="store_true", help="skip the kernel labs")
    parser.add_argument("--weights", type=Path, metavar="HTML",
                        help="only print the page weights of the book built in HTML (e.g. an older build)")
    args = parser.parse_args(argv)
    if args.weights:
        _, weights, slow = browser_bench(0, args.weights, labs=False)
        print_weights(weights, slow)
        return 0
    if not (HTML / "index.html").is_file():
        print(f"no built book at {HTML}: run `make book` first")
        return 2
    times, weights, slow = browser_bench(args.changes)
    print(f"Static labs in headless Chromium ({os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}); "
          f"{args.changes} positions per slider, ends included; a change = rovLab.set: design, simulate, "
          "metrics, readout, redraw")
    print(f"{'lab':16s} {'changes':>7s} {'median ms':>9s} {'p90 ms':>7s} {'max ms':>7s}")
    everything, own = [], True
    for lab, values in times.items():
        ordered = sorted(values)
        line = (f"{lab:16s} {len(values):7d} {median_ms(values):9.2f} {ordered[int(0.9 * (len(ordered) - 1))]:7.2f} "
                f"{max(values):7.2f}")
        if lab in OWN_BUDGET_MS:
            budget = OWN_BUDGET_MS[lab]
            own = own and median_ms(values) <= budget
            verdict = "meets" if median_ms(values) <= budget else "MISSES"
            line += f"  (own budget: median <= {budget:.0f} ms -> {verdict})"
        else:
            everything += values
        print(line)
    overall = median_ms(everything)
    print(f"{'all other labs':16s} {len(everything):7d} {overall:9.2f}")
    if not args.no_kernel:
        kernel = kernel_bench(args.changes)
        print(f"kernel ipywidgets labs, same run: {len(kernel)} changes, median {median_ms(kernel):.1f} ms "
              f"({median_ms(kernel) / overall:.0f} times the static labs' median)")
    light = print_weights(weights, slow)
    agreement = subprocess.run(["node", str(ROOT / "weblab" / "agreement.mjs")], capture_output=True, text=True)
    print(agreement.stdout.strip())
    verdict = "meets" if overall <= TARGET_MS else "MISSES"
    print(f"target: median <= {TARGET_MS:.0f} ms per change -> {verdict} it ({overall:.2f} ms)")
    return 0 if overall <= TARGET_MS and light and own else 1


if __name__ == "__main__":
    sys.exit(main())
