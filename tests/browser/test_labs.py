"""The static labs of chapters 1-12 in headless Chromium: every control works, the numbers are rovlib's,
and the pages fit a phone (their weight on a slow line: test_reader.py).

Each chapter with a lab is loaded offline (requests to other hosts are blocked and recorded) from the built book,
served on 127.0.0.1 and also opened from ``file://``. The oracle of the numbers is rovlib itself, run here: the lab's
design from `rovlib.labs.settings`, `rovlib.simulate` and `rovlib.step_metrics`, judged by
`rovlib.PAPER_SPECIFICATION`; for the 2-DOF lab of chapter 8, `rovlib.twodof.two_dof_design`'s controller and
reference simulated on the nominal and the chosen mismatched plant.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import pytest

import rovlib as rl
from rovlib import twodof
from rovlib.labs.settings import LABS, lab_runs

from .conftest import CHROMIUM_ARGS  # noqa: F401 - the browser fixture launches with them
from .visit import TIMEOUT_MS, _is_local

pytestmark = pytest.mark.one_edition  # the same in both editions: see conftest.ONE_EDITION

CHAPTERS = {"flc": "notebooks/02-feedback-linearization", "pid": "notebooks/03-ziegler-nichols",
            "pole_placement": "notebooks/04-pole-placement", "lqr": "notebooks/05-lqr",
            "two_dof": "notebooks/08-two-degree-of-freedom"}
CHAPTERS["minimum_time"] = "notebooks/07-minimum-time"
CHAPTERS["robustness"] = "notebooks/09-robustness"
CHAPTERS["sliding_mode"] = "notebooks/11-sliding-mode"  # chapter 11's lab (tests at the end of this file)
CHAPTERS["real_vehicle"] = "notebooks/10-real-vehicle"  # chapter 10's lab (tests at the end of this file)
CHAPTERS["open_loop"] = "notebooks/01-heave-model"  # chapter 1's lab (tests at the end of this file)
CHAPTERS["comparison"] = "notebooks/06-comparison"  # chapter 6's lab (tests at the end of this file)
CHAPTERS["mpc"] = "notebooks/12-model-predictive-control"  # chapter 12's lab (tests at the end of this file)

PHONE = {"width": 390, "height": 844}
WEIGHT_JS = """() => {
  // bytes of the page and of everything it loaded (fresh context: nothing cached), and the number of requests
  const entries = [...performance.getEntriesByType('navigation'), ...performance.getEntriesByType('resource')];
  return {bytes: entries.reduce((s, e) => s + (e.encodedBodySize || 0), 0), requests: entries.length};
}"""

# Points checked against rovlib in the page (the Node tests check many more against fixtures): a default, a
# saturated one on another vehicle, and one more per lab.
POINTS = {
    "flc": [{"lam": 0.1, "step": 8.0, "vehicle": "SIRI"}, {"lam": 0.8, "step": 15.0, "vehicle": "NEROV"},
            {"lam": 0.05, "step": 3.0, "vehicle": "RRC"}],
    "pid": [{"kp": 14.3, "ki": 2.53, "kd": 20.1, "lam": 0.1, "step": 8.0, "vehicle": "SIRI", "anti_windup": True},
            {"kp": 0.0, "ki": 12.0, "kd": 0.0, "lam": 0.05, "step": 8.0, "vehicle": "SIRI", "anti_windup": False},
            {"kp": 7.9, "ki": 0.017, "kd": 61.9, "lam": 0.28, "step": 1.6, "vehicle": "RRC", "anti_windup": True}],
    "pole_placement": [{"omega_n": 0.65, "zeta": 1.0, "integral_pole": 38.0, "step": 8.0, "vehicle": "SIRI"},
                       {"omega_n": 0.3, "zeta": 0.5, "integral_pole": 1.0, "step": 5.0, "vehicle": "NEROV"}],
    "lqr": [{"q_depth": 1.0, "q_speed": 1.0, "q_integral": 0.01, "R": 0.001, "step": 8.0, "vehicle": "SIRI"},
            {"q_depth": 100.0, "q_speed": 0.0, "q_integral": 10.0, "R": 1e-6, "step": 20.0, "vehicle": "RRC"}],
}


class Page:
    """A loaded page and what it did: console errors, requests to other hosts, bytes loaded (resource timing)."""

    def __init__(self, browser: Any, url: str, viewport: dict | None = None) -> None:
        self.context = browser.new_context(viewport=viewport or {"width": 1280, "height": 900},
                                           service_workers="block")
        self.context.set_default_timeout(3 * TIMEOUT_MS)
        self.external: list[str] = []
        self.errors: list[str] = []

        def route(r: Any) -> None:
            if _is_local(r.request.url) or r.request.url.startswith("file://"):
                r.continue_()
            else:
                self.external.append(r.request.url)
                r.abort("blockedbyclient")

        self.context.route("**/*", route)
        self.page = self.context.new_page()
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(f"uncaught: {e}"))
        self.page.goto(url, wait_until="load")
        self.page.wait_for_function("() => [...document.querySelectorAll('div.rov-lab')].every(d => d.rovLab)")
        self.page.evaluate("async () => { if (window.MathJax && MathJax.startup && MathJax.startup.promise)"
                           " await MathJax.startup.promise; await document.fonts.ready; }")
        try:  # the fonts MathJax asks for last; a loaded machine may never give 500 ms of quiet
            self.page.wait_for_load_state("networkidle", timeout=10_000)
        except Exception:  # noqa: BLE001 - the weight below then counts what has loaded
            pass
        weight = self.page.evaluate(WEIGHT_JS)
        self.bytes, self.requests = weight["bytes"], weight["requests"]

    def close(self) -> None:
        self.context.close()


@pytest.fixture(scope="module")
def pages(browser: Any, base_url: str) -> Iterator[dict[str, Page]]:
    opened = {lab: Page(browser, f"{base_url}{doc}.html") for lab, doc in CHAPTERS.items()}
    yield opened
    for page in opened.values():
        page.close()


def _rovlib_metrics(lab: str, values: dict) -> dict:
    controller, t_final = LABS[lab].design(**values)
    response = rl.simulate(controller.model, controller, values["step"], t_final, dt=0.2)
    m = rl.step_metrics(response)
    return {"overshoot_pct": m.overshoot_pct, "settling_time": m.settling_time, "peak_speed": m.peak_speed,
            "peak_thrust": m.peak_thrust, "saturated_fraction": m.saturated_fraction,
            "meets": not rl.PAPER_SPECIFICATION.violations(m)}


@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_chapter_has_its_live_lab_and_no_widgets(pages: dict[str, Page], lab: str) -> None:
    page = pages[lab].page
    found = page.evaluate("() => [...document.querySelectorAll('div.rov-lab')].map(d => d.dataset.lab)")
    assert found == [lab]
    assert page.evaluate("() => document.querySelectorAll('.jupyter-widgets, .widget-container, "
                         "script[type^=\"application/vnd.jupyter.widget\"], .animation').length") == 0
    scripts = page.evaluate("() => [...document.scripts].map(s => s.src).filter(Boolean)")
    assert not [s for s in scripts if "html-manager" in s or "require" in s], scripts
    assert not pages[lab].external and not pages[lab].errors, (pages[lab].external, pages[lab].errors)


@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_every_control_changes_plot_and_readout(pages: dict[str, Page], lab: str) -> None:
    """Keyboard on each slider (End, or Home at the top), another vehicle, the anti-windup box: all redraw."""
    page = pages[lab].page
    root = page.locator(f"div.rov-lab[data-lab={lab}]")
    snapshot = ("r => ({readout: r.querySelector('.rov-lab-readout').innerHTML, plots: "
                "[...r.querySelectorAll('canvas')].map(c => c.toDataURL()).join()})")
    names = root.evaluate("r => [...r.querySelectorAll('input, select')].map(i => i.name)")
    assert set(names) == {p.name for p in LABS[lab].parameters}
    unchanged = []
    defaults = root.evaluate("r => r.rovLab.values()")
    for name in names:
        control = root.locator(f"[name={name}]")
        if lab == "mpc":   # its longest horizon is refused at the default sample time (MAX_WORK): each from the start
            root.evaluate("(r, v) => r.rovLab.set(v)", defaults)
        before = root.evaluate(snapshot)
        kind = control.evaluate("e => e.type")
        if kind == "range":
            control.focus()
            at_top = control.evaluate("e => +e.value >= +e.max")
            control.press("Home" if at_top else "End")
        elif kind == "checkbox":
            control.focus()
            control.press("Space")
        else:
            options = control.evaluate("e => [...e.options].map(o => o.value).filter(v => v !== e.value)")
            control.select_option(options[-1])
        page.wait_for_timeout(50)
        page.evaluate("() => new Promise(r => requestAnimationFrame(() => setTimeout(r, 0)))")
        after = root.evaluate(snapshot)
        if after["readout"] == before["readout"] or after["plots"] == before["plots"]:
            unchanged.append(name)
    assert not unchanged, f"{lab}: controls that changed nothing: {unchanged}"
    assert not pages[lab].errors, pages[lab].errors


@pytest.mark.parametrize("lab", list(POINTS))
def test_set_returns_rovlib_metrics(pages: dict[str, Page], lab: str) -> None:
    page = pages[lab].page
    for values in POINTS[lab]:
        got = page.evaluate(f"v => document.querySelector('div.rov-lab[data-lab={lab}]').rovLab.set(v)", values)
        expected = _rovlib_metrics(lab, values)
        readout = page.evaluate("s => Object.assign({}, document.querySelector(s).dataset)",
                                f"div.rov-lab[data-lab={lab}] .rov-lab-readout")
        assert got["meets"] == expected["meets"], (values, got, expected)
        assert readout["meets"] == str(expected["meets"]).lower()
        assert abs(got["overshoot_pct"] - expected["overshoot_pct"]) <= 0.02, (values, got, expected)
        assert abs(got["saturated_fraction"] - expected["saturated_fraction"]) <= 0.005, (values, got, expected)
        for key in ("peak_speed", "peak_thrust"):
            assert math.isclose(got[key], expected[key], rel_tol=0.005, abs_tol=1e-3), (key, values, got, expected)
            attribute = {"peak_speed": "peakSpeed", "peak_thrust": "peakThrust"}[key]
            assert math.isclose(float(readout[attribute]), got[key], rel_tol=1e-12)
        if math.isnan(expected["settling_time"]):
            assert got["settling_time"] is None and readout["settlingTime"] == "", (values, got)
        else:
            assert math.isclose(got["settling_time"], expected["settling_time"], rel_tol=0.005, abs_tol=0.05)


TWO_DOF_POINTS = [
    {"thrust_margin": 0.1, "speed_margin": 0.1, "lam": 1.0, "step": 8.0, "vehicle": "SIRI",
     "mismatch": "m x1.2, c x0.7", "robust": False},
    {"thrust_margin": 0.2, "speed_margin": 0.05, "lam": 0.4, "step": 12.0, "vehicle": "NEROV",
     "mismatch": "m x0.8, c x0.7", "robust": True},
    {"thrust_margin": 0.0, "speed_margin": 0.15, "lam": 2.5, "step": 3.0, "vehicle": "RRC",
     "mismatch": "m x1.2, c x1.3", "robust": False},
]


@pytest.mark.parametrize("values", TWO_DOF_POINTS, ids=["siri-default", "nerov-robust", "rrc-short"])
def test_two_dof_set_returns_rovlib_runs_on_both_plants(pages: dict[str, Page], values: dict) -> None:
    vehicle = rl.get_vehicle(values["vehicle"])
    design = twodof.two_dof_design(vehicle, values["step"], thrust_margin=values["thrust_margin"],
                                   speed_margin=values["speed_margin"], lam=values["lam"], robust=values["robust"])
    plants = [vehicle, *(p for p in rl.mismatched_plants(vehicle) if p.name.endswith(f"({values['mismatch']})"))]
    expected = [rl.step_metrics(rl.simulate(p, design.controller, design.reference, design.t_final)) for p in plants]
    page = pages["two_dof"].page
    got = page.evaluate("v => document.querySelector('div.rov-lab[data-lab=two_dof]').rovLab.set(v)", values)
    readout = page.evaluate("s => Object.assign({}, document.querySelector(s).dataset)",
                            "div.rov-lab[data-lab=two_dof] .rov-lab-readout")
    assert math.isclose(got["minimum_time"], design.minimum_time, rel_tol=1e-9)
    assert len(got["plants"]) == 2 and got["plants"][1]["label"] == f"mismatch {values['mismatch']}"
    for run, m in zip(got["plants"], expected):
        assert run["meets"] == (not rl.PAPER_SPECIFICATION.violations(m)), (values, run, m)
        assert abs(run["overshoot_pct"] - m.overshoot_pct) <= 0.02
        assert math.isclose(run["peak_speed"], m.peak_speed, rel_tol=1e-6)
        assert (run["settling_time"] is None) == (m.settling_time is None)
        if m.settling_time is not None:
            assert math.isclose(run["settling_ratio"], m.settling_time / design.minimum_time, rel_tol=1e-9)
    assert got["meets"] == all(run["meets"] for run in got["plants"])
    assert readout["meets"] == str(got["meets"]).lower()
    assert readout["mismatchMeets"] == str(got["plants"][1]["meets"]).lower()
    text = page.locator("div.rov-lab[data-lab=two_dof] .rov-lab-readout").inner_text()
    for m in expected:
        assert f"{m.overshoot_pct:.2f} %" in text and f"({m.peak_speed:.3f} m/s)" in text
        if m.settling_time is not None:
            assert f"{m.settling_time / design.minimum_time:.3f}" in text
    assert not pages["two_dof"].errors, pages["two_dof"].errors


def test_two_dof_margin_slider_changes_the_ratio_in_the_readout(pages: dict[str, Page]) -> None:
    page = pages["two_dof"].page
    root = page.locator("div.rov-lab[data-lab=two_dof]")
    root.evaluate("r => r.rovLab.set({thrust_margin: 0.1, speed_margin: 0.1, lam: 1, step: 8, vehicle: 'SIRI', "
                  "mismatch: 'm x1.2, c x0.7', robust: false})")
    before = root.evaluate("r => r.querySelector('.rov-lab-readout').dataset.settlingRatio")
    slider = root.locator("[name=speed_margin]")
    slider.focus()
    for _ in range(10):
        slider.press("ArrowRight")
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => setTimeout(r, 0)))")
    after = root.evaluate("r => r.querySelector('.rov-lab-readout').dataset.settlingRatio")
    assert float(after) > float(before), (before, after)   # a slower reference: t_s / T_min grows
    assert root.evaluate("r => r.rovLab.values().speed_margin") == pytest.approx(0.2)


def test_infeasible_settings_say_why(pages: dict[str, Page]) -> None:
    pp = pages["pole_placement"].page.evaluate(
        "() => document.querySelector('div.rov-lab[data-lab=pole_placement]').rovLab.set({zeta: 0})")
    assert pp["meets"] is False and pp["overshoot_pct"] is None and "negative real part" in pp["message"]
    lqr = pages["lqr"].page.evaluate(
        "() => document.querySelector('div.rov-lab[data-lab=lqr]').rovLab.set({q_integral: 0})")
    assert lqr["meets"] is False and "no stabilizing" in lqr["message"]
    text = pages["lqr"].page.locator("div.rov-lab[data-lab=lqr] .rov-lab-status").inner_text()
    assert "no stabilizing" in text


@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_controls_are_labelled_with_units_and_focus_shows(pages: dict[str, Page], lab: str) -> None:
    page = pages[lab].page
    info = page.evaluate(f"""() => {{
      const root = document.querySelector('div.rov-lab[data-lab={lab}]');
      const controls = [...root.querySelectorAll('input, select')].map(i => ({{
        name: i.name, label: (document.querySelector(`label[for="${{i.id}}"]`) || {{}}).textContent || '',
        valuetext: i.getAttribute('aria-valuetext'), type: i.type}}));
      const announcer = root.querySelector('.rov-lab-announce');
      return {{controls, live: announcer.getAttribute('aria-live')}};
    }}""")
    units = {p.name: p.unit for p in LABS[lab].parameters}
    for control in info["controls"]:
        assert control["label"].strip(), control
        if units[control["name"]]:
            assert f"[{units[control['name']]}]" in control["label"], control
        if control["type"] == "range":
            assert control["valuetext"], control
    assert info["live"] == "polite"
    first = page.locator(f"div.rov-lab[data-lab={lab}] input[type=range]").first
    first.focus()
    page.keyboard.press("Shift+Tab")
    page.keyboard.press("Tab")
    outline = first.evaluate("e => [document.activeElement === e, getComputedStyle(e).outlineStyle, "
                             "getComputedStyle(e).outlineWidth]")
    assert outline[0] and outline[1] != "none" and outline[2] != "0px", outline


@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_lab_fits_a_phone(browser: Any, base_url: str, lab: str) -> None:
    page = Page(browser, f"{base_url}{CHAPTERS[lab]}.html", viewport=PHONE)
    try:
        layout = page.page.evaluate("""() => {
          const root = document.querySelector('div.rov-lab');
          const article = document.querySelector('article, .bd-article') || document.body;
          const right = article.getBoundingClientRect().right + 1;
          const inside = [root, ...root.querySelectorAll('*')].filter(e => e.getBoundingClientRect().width > 0 &&
            e.getBoundingClientRect().right > right && !e.closest('.rov-lab-readout'));
          return {page: document.documentElement.scrollWidth, viewport: innerWidth,
                  lab: root.getBoundingClientRect().width,
                  wide: inside.map(e => e.tagName.toLowerCase() + '.' + (e.className || '')).slice(0, 5)};
        }""")
        assert layout["page"] <= layout["viewport"], layout
        assert not layout["wide"], layout
        assert not page.errors, page.errors
    finally:
        page.close()


def test_labs_run_from_file_urls(browser: Any, html_dir: Any) -> None:
    """Opened from disk (no server): classic scripts only, so the labs still mount and compute."""
    page = Page(browser, (html_dir / f"{CHAPTERS['pid']}.html").as_uri())
    try:
        metrics = page.page.evaluate("() => document.querySelector('div.rov-lab').rovLab.set({kp: 20})")
        assert metrics["peak_thrust"] > 0
        assert not [e for e in page.errors if "rov-lab" in e or "uncaught" in e], page.errors
    finally:
        page.close()


# --- the sliding mode lab (chapter 11) ------------------------------------------------------------------------------

def _sliding_mode_points(count: int, seed: int) -> list[dict]:
    """Seeded random settings of the sliding mode lab (each slider uniform over its range, log-uniform on a
    logarithmic one, a vehicle each), the default first."""
    import numpy as np

    lab = LABS["sliding_mode"]
    rng = np.random.default_rng(seed)
    points = [lab.defaults()]
    for k in range(count):
        values = {}
        for p in lab.parameters:
            if p.options:
                values[p.name] = p.options[k % len(p.options)]
            elif p.log:
                values[p.name] = float(10.0 ** rng.uniform(math.log10(p.low), math.log10(p.high)))
            else:
                values[p.name] = float(rng.uniform(p.low, p.high))
        points.append(values)
    return points


def _rovlib_sliding_mode(values: dict) -> dict | str:
    """The kernel lab's runs at `values` (`rovlib.labs.settings`: the design, its runs, step_metrics), or the
    infeasible setting's message."""
    from rovlib.labs import settings

    try:
        design = LABS["sliding_mode"].design(**values)
    except ValueError as err:
        return str(err)
    runs = settings.simulate_runs(design)
    return {"metrics": [rl.step_metrics(r) for r in runs], "sliding": settings.sliding_summary(design.controller, runs)}


@pytest.mark.parametrize("values", _sliding_mode_points(5, 20261218), ids=lambda v: v["vehicle"])
def test_sliding_mode_set_returns_rovlib_runs_at_random_settings(pages: dict[str, Page], values: dict) -> None:
    page = pages["sliding_mode"].page
    got = page.evaluate("v => document.querySelector('div.rov-lab[data-lab=sliding_mode]').rovLab.set(v)", values)
    expected = _rovlib_sliding_mode(values)
    text = page.locator("div.rov-lab[data-lab=sliding_mode] .rov-lab-main").inner_text()  # verdict and readout
    if isinstance(expected, str):
        assert got["meets"] is False and got["overshoot_pct"] is None, (values, got)
        assert got["message"].startswith("Infeasible setting") and expected.split(" must")[0] in got["message"]
        assert expected.split(" must")[0] in text
        assert page.locator("div.rov-lab[data-lab=sliding_mode]").evaluate("r => r.dataset.state") == "infeasible"
        return
    assert [run["label"] for run in got["plants"]] == ["sliding mode", "2-DOF"]
    # sampled beyond the layer's stability limit (T > 2 phi m / K0, true mass) the SMC chatters chaotically, and
    # last-bit differences of the libm move its overshoot by tenths of a point, its peak speed and settling time by
    # about a per cent (weblab/sliding_mode.test.js)
    beyond = 0.1 > 2 * values["boundary_layer"] * values["mass_factor"] * rl.get_vehicle(values["vehicle"]).mass / \
        values["gain"]
    for k, (run, m) in enumerate(zip(got["plants"], expected["metrics"])):
        chaotic = beyond and k == 0
        assert run["meets"] == (not rl.PAPER_SPECIFICATION.violations(m)), (values, run, m)
        assert abs(run["overshoot_pct"] - m.overshoot_pct) <= (0.5 if chaotic else 0.02), (values, run, m)
        for key in ("peak_speed", "peak_thrust"):
            assert math.isclose(run[key], getattr(m, key), rel_tol=0.02 if chaotic else 0.005), (key, values, run, m)
        assert (run["settling_time"] is None) == math.isnan(m.settling_time), (values, run, m)
        if run["settling_time"] is not None:
            assert math.isclose(run["settling_time"], m.settling_time, rel_tol=0.02 if chaotic else 0.005, abs_tol=0.05)
    assert got["meets"] == all(run["meets"] for run in got["plants"])
    sliding = expected["sliding"]
    for k in range(2):
        assert math.isclose(got["thrust_std"][k], sliding.thrust_std[k], rel_tol=0.03 if beyond and k == 0 else 0.005,
                            abs_tol=1e-6)
    assert abs(got["in_layer_pct"] - sliding.in_layer_pct) <= (3.0 if beyond else 0.5)
    assert "chattering" in text and f"{sliding.thrust_std[1]:.3f} N (2-DOF)" in text
    assert not pages["sliding_mode"].errors, pages["sliding_mode"].errors


def test_sliding_mode_draws_the_sliding_variable_and_says_why_when_infeasible(pages: dict[str, Page]) -> None:
    page = pages["sliding_mode"].page
    root = page.locator("div.rov-lab[data-lab=sliding_mode]")
    root.evaluate("r => r.rovLab.set({gain: 10.5, vehicle: 'SIRI', boundary_layer: 0.03, noise_std: 0.02})")
    titles = root.evaluate("r => [...r.querySelectorAll('.u-title')].map(t => t.textContent)")
    assert titles[-1] == "Sliding variable (SMC run)" and len(titles) == 4, titles
    plot = root.evaluate("r => r.rovLab.charts.sliding.data.map(d => d.length)")
    assert len(set(plot)) == 1 and plot[0] == 2001, plot
    named = root.evaluate("r => r.querySelectorAll('.rov-lab-plot')[3].getAttribute('aria-label')")
    assert "inside the layer" in named
    bad = root.evaluate("r => r.rovLab.set({gain: 1})")
    assert bad["meets"] is False and "gain must exceed" in bad["message"]
    assert "gain must exceed" in root.locator(".rov-lab-overlay").inner_text()
    assert root.evaluate("r => r.rovLab.charts.sliding.data[1].length") == 0


# --- the real vehicle lab (chapter 10) ------------------------------------------------------------------------------

def _real_vehicle_points(count: int, seed: int) -> list[dict]:
    """Seeded random settings of the real vehicle lab (a stop or option each, the lag and deadband uniform), the
    default first, one noise-free hunting setting second."""
    import numpy as np

    lab = LABS["real_vehicle"]
    rng = np.random.default_rng(seed)
    points = [lab.defaults(), {**lab.defaults(), "design": "PP, integral pole -0.01", "noise_std": 0.0,
                               "deadband": 1.0, "lag": 0.5}]
    for k in range(count):
        points.append({p.name: (p.options[int(rng.integers(len(p.options)))] if p.options
                                else float(rng.uniform(p.low, p.high))) for p in lab.parameters})
    return points


@pytest.mark.parametrize("values", _real_vehicle_points(4, 20261219), ids=lambda v: f"{v['vehicle']}-{v['design']}")
def test_real_vehicle_set_returns_rovlib_run_and_limit_cycle(pages: dict[str, Page], values: dict) -> None:
    from rovlib.labs import settings

    design = LABS["real_vehicle"].design(**values)
    run = settings.simulate_runs(design)[0]
    m = rl.step_metrics(run)
    view = settings.estimated_run(design.runs[0].sensor, run)
    page = pages["real_vehicle"].page
    got = page.evaluate("v => document.querySelector('div.rov-lab[data-lab=real_vehicle]').rovLab.set(v)", values)
    text = page.locator("div.rov-lab[data-lab=real_vehicle] .rov-lab-readout").inner_text()
    assert got["meets"] == (not rl.PAPER_SPECIFICATION.violations(m)), (values, got, m)
    assert abs(got["overshoot_pct"] - m.overshoot_pct) <= 0.02, (values, got, m)
    assert abs(got["saturated_fraction"] - m.saturated_fraction) <= 0.005
    for key in ("peak_speed", "peak_thrust"):
        assert math.isclose(got[key], getattr(m, key), rel_tol=0.005), (key, values, got, m)
    assert (got["settling_time"] is None) == math.isnan(m.settling_time)
    if got["settling_time"] is not None:
        assert math.isclose(got["settling_time"], m.settling_time, rel_tol=0.005, abs_tol=0.05)
    assert got["t_final"] == design.t_final
    if view.cycle is None:
        assert got["limit_cycle"] is None and "No limit cycle" in text
    else:
        assert math.isclose(got["limit_cycle"]["period"], view.cycle.period, rel_tol=1e-6)
        assert f"period {view.cycle.period:.0f} s" in text and "Limit cycle" in got["message"]
    assert not pages["real_vehicle"].errors, pages["real_vehicle"].errors


def test_real_vehicle_draws_what_the_controller_read_next_to_the_run(pages: dict[str, Page]) -> None:
    page = pages["real_vehicle"].page
    root = page.locator("div.rov-lab[data-lab=real_vehicle]")
    root.evaluate("r => r.rovLab.set({design: 'PP', sample_time: 0.1, noise_std: 0.02, estimator: 'difference', "
                  "lag: 0, deadband: 0, vehicle: 'SIRI'})")
    labels = root.evaluate("r => r.rovLab.charts.speed.series.map(s => s.label)")
    assert any("as the controller reads and asks" in label for label in labels), labels
    # the dashed speed is the finite difference of the noisy depth: far rougher than the run's own speed
    spread = root.evaluate("""r => {
      const [run, view] = r.rovLab.result.responses, d = a => a.slice(1).map((x, i) => x - a[i]);
      const rms = a => Math.sqrt(a.reduce((s, x) => s + x * x, 0) / a.length);
      return [rms(d(run.w)), rms(d(view.w))];
    }""")
    assert spread[1] > 10 * spread[0], spread


# --- the minimum-time lab of chapter 7 ----------------------------------------------------------------------------

def _minimum_time_expected(values: dict) -> tuple:
    """rovlib's minimum-time lab at `values`: the design, and step_metrics of its run on the nominal plant."""
    design = LABS["minimum_time"].design(**values)
    run = rl.simulate(design.plants[0], design.controller, design.reference, design.t_final, dt=design.dt)
    return design, rl.step_metrics(run)


def _random_minimum_time_settings(count: int, seed: int) -> list[dict]:
    import numpy as np

    rng = np.random.default_rng(seed)
    lab = LABS["minimum_time"]
    drawn = []
    for k in range(count):
        values = {}
        for p in lab.parameters:
            if p.options:
                values[p.name] = p.options[k % len(p.options)]
            else:   # a position of the slider, as a reader can set it
                steps = round((p.high - p.low) / p.step)
                values[p.name] = round(p.low + p.step * int(rng.integers(steps + 1)), 6)
        drawn.append(values)
    return drawn


@pytest.mark.parametrize("values", _random_minimum_time_settings(6, 707),
                         ids=lambda v: "-".join(map(str, v.values())))
def test_minimum_time_set_returns_rovlibs_move_and_run(pages: dict[str, Page], values: dict) -> None:
    design, m = _minimum_time_expected(values)
    page = pages["minimum_time"].page
    got = page.evaluate("v => document.querySelector('div.rov-lab[data-lab=minimum_time]').rovLab.set(v)", values)
    assert got["move_kind"] == design.move.kind
    assert got["switch_times"] == pytest.approx(list(design.move.switch_times), rel=1e-9)
    assert math.isclose(got["move_duration"], design.move.duration, rel_tol=1e-9)
    assert math.isclose(got["minimum_time"], design.minimum_time, rel_tol=1e-9)
    assert got["meets"] == (not rl.PAPER_SPECIFICATION.violations(m)), (values, got, m)
    assert abs(got["overshoot_pct"] - m.overshoot_pct) <= 0.02
    assert abs(got["saturated_fraction"] - m.saturated_fraction) <= 0.005
    for key in ("peak_speed", "peak_thrust"):
        assert math.isclose(got[key], getattr(m, key), rel_tol=0.005), (key, values, got)
    assert math.isclose(got["settling_time"], m.settling_time, rel_tol=0.005, abs_tol=0.05)
    assert math.isclose(got["settling_ratio"], got["settling_time"] / design.minimum_time, rel_tol=1e-12)
    text = page.locator("div.rov-lab[data-lab=minimum_time] .rov-lab-readout").inner_text()
    assert design.move.kind in text and f"T = {design.move.duration:.2f} s" in text
    assert f"{m.settling_time / design.minimum_time:.3f}" in text and f"{m.overshoot_pct:.2f} %" in text
    assert ", ".join(f"{t:.2f}" for t in design.move.switch_times) in text
    assert not pages["minimum_time"].errors, pages["minimum_time"].errors


def test_minimum_time_values_beyond_the_sliders_are_clamped_not_run(pages: dict[str, Page]) -> None:
    """Every slider position is a feasible move (the engine's refusals of others are in minimumtime.test.js): a
    fraction of 0 or above the top is clamped to the slider's range, and the lab runs there."""
    page = pages["minimum_time"].page
    root = page.locator("div.rov-lab[data-lab=minimum_time]")
    clamped = root.evaluate("r => r.rovLab.set({thrust_fraction: 0, speed_fraction: 1.5, step: 8, "
                            "vehicle: 'SIRI'})")
    assert root.evaluate("r => r.rovLab.values()") == {"thrust_fraction": pytest.approx(0.1),
                                                        "speed_fraction": pytest.approx(0.99), "step": 8,
                                                        "vehicle": "SIRI"}
    design, m = _minimum_time_expected({"thrust_fraction": 0.1, "speed_fraction": 0.99, "step": 8.0,
                                        "vehicle": "SIRI"})
    assert clamped["move_kind"] == design.move.kind == "bang-bang"
    assert math.isclose(clamped["settling_time"], m.settling_time, rel_tol=0.005, abs_tol=0.05)
    defaults = LABS["minimum_time"].defaults()
    back = root.evaluate("(r, v) => r.rovLab.set(v)", defaults)
    assert back["meets"] is True and back["move_kind"] == "bang-cruise-bang"
    assert root.evaluate("r => r.dataset.state") == "ready"


# --- the robustness lab of chapter 9 ------------------------------------------------------------------------------

def _robustness_expected(values: dict) -> tuple:
    """rovlib's robustness lab at `values`: the design, and step_metrics of its runs on the nominal and the true
    plant (the true plant with its disturbance)."""
    design = LABS["robustness"].design(**values)
    runs = [rl.simulate(p, design.controller, design.reference, design.t_final, dt=design.dt, disturbance=d)
            for p, d in zip(design.plants, design.disturbances)]
    return design, [rl.step_metrics(run) for run in runs]


def _random_robustness_settings(count: int, seed: int) -> list[dict]:
    import numpy as np

    rng = np.random.default_rng(seed)
    lab = LABS["robustness"]
    drawn = []
    for k in range(count):
        values = {}
        for p in lab.parameters:
            if p.options:
                values[p.name] = p.options[(k * (2 if p.name == "design" else 1)) % len(p.options)]
            else:   # a position of the slider, as a reader can set it
                steps = round((p.high - p.low) / p.step)
                values[p.name] = round(p.low + p.step * int(rng.integers(steps + 1)), 6)
        drawn.append(values)
    return drawn


@pytest.mark.parametrize("values", _random_robustness_settings(8, 909),
                         ids=lambda v: "-".join(map(str, v.values())))
def test_robustness_set_returns_rovlibs_runs_on_both_plants(pages: dict[str, Page], values: dict) -> None:
    design, expected = _robustness_expected(values)
    page = pages["robustness"].page
    got = page.evaluate("v => document.querySelector('div.rov-lab[data-lab=robustness]').rovLab.set(v)", values)
    assert got["design"] == values["design"] and len(got["plants"]) == 2
    assert got["plants"][1]["label"] == design.labels[1]
    assert math.isclose(got["minimum_time"], design.minimum_time, rel_tol=1e-9)
    for run, m in zip(got["plants"], expected):
        assert run["meets"] == (not rl.PAPER_SPECIFICATION.violations(m)), (values, run, m)
        assert abs(run["overshoot_pct"] - m.overshoot_pct) <= 0.02, (values, run, m)
        assert abs(run["saturated_fraction"] - m.saturated_fraction) <= 0.005
        for key in ("peak_speed", "peak_thrust"):
            assert math.isclose(run[key], getattr(m, key), rel_tol=0.005), (key, values, run)
        if math.isnan(m.settling_time):
            assert run["settling_time"] is None, (values, run)
        else:
            assert math.isclose(run["settling_time"], m.settling_time, rel_tol=0.005, abs_tol=0.05)
    assert got["meets"] == all(run["meets"] for run in got["plants"])
    readout = page.evaluate("s => Object.assign({}, document.querySelector(s).dataset)",
                            "div.rov-lab[data-lab=robustness] .rov-lab-readout")
    assert readout["meets"] == str(got["meets"]).lower()
    assert readout["mismatchMeets"] == str(got["plants"][1]["meets"]).lower()
    text = page.locator("div.rov-lab[data-lab=robustness] .rov-lab-readout").inner_text()
    for m in expected:
        assert f"{m.overshoot_pct:.2f} %" in text
    assert f"(mass \u00d7{values['mass_factor']:g}, drag \u00d7{values['drag_factor']:g})" in text
    assert not pages["robustness"].errors, pages["robustness"].errors


def test_robustness_map_marks_the_true_plant(pages: dict[str, Page]) -> None:
    """The map's point moves with the factors and takes the verdict's colour."""
    root = pages["robustness"].page.locator("div.rov-lab[data-lab=robustness]")
    spots = []
    for values in ({"design": "PP", "mass_factor": 0.8, "drag_factor": 0.7}, {"design": "PID", "mass_factor": 1.2,
                                                                              "drag_factor": 1.3}):
        got = root.evaluate("(r, v) => r.rovLab.set(v)", {**values, "disturbance": 0, "step": 8, "vehicle": "SIRI"})
        spot = root.evaluate("r => { const c = r.querySelector('svg.rov-lab-map circle'); "
                             "return [+c.getAttribute('cx'), +c.getAttribute('cy'), c.getAttribute('class')]; }")
        assert spot[2] == ("rov-lab-pass" if got["meets"] else "rov-lab-fail"), (values, got["meets"], spot)
        spots.append(spot)
    assert spots[1][0] > spots[0][0] and spots[1][1] < spots[0][1]   # heavier: right; more drag: up


# --- the open-loop lab (chapter 1) ----------------------------------------------------------------------------------

OPEN_LOOP_POINTS = [
    {"thrust_fraction": 0.5, "disturbance": 0.0, "mass_factor": 1.0, "drag_factor": 1.0, "vehicle": "NEROV"},
    {"thrust_fraction": -0.75, "disturbance": 6.5, "mass_factor": 1.3, "drag_factor": 0.6, "vehicle": "RRC"},
    {"thrust_fraction": 0.05, "disturbance": 4.5, "mass_factor": 0.8, "drag_factor": 1.2, "vehicle": "SIRI"},
]


@pytest.mark.parametrize("values", OPEN_LOOP_POINTS, ids=lambda v: f"{v['vehicle']}-{v['thrust_fraction']}")
def test_open_loop_set_returns_rovlibs_run_closed_form_and_verdict(pages: dict[str, Page], values: dict) -> None:
    """The page against rovlib run here: `rovlib.simulate` of the lab's design, its closed form, and the verdict's
    words (`rovlib.labs.open_loop.verdict_text`); NEROV's speed limit is out of reach, by the vehicle's numbers."""
    from rovlib.labs import open_loop

    design = LABS["open_loop"].design(**values)
    summary = open_loop.open_loop_summary(design)
    run = rl.simulate(design.plants[0], design.controller, design.reference, design.t_final, dt=design.dt,
                      disturbance=design.disturbances[0])
    page = pages["open_loop"].page
    root = page.locator("div.rov-lab[data-lab=open_loop]")
    got = root.evaluate("(r, v) => r.rovLab.set(v)", values)
    assert got["t_final"] == design.t_final
    assert math.isclose(got["terminal_speed"], summary.closed_form.terminal_speed, rel_tol=1e-12)
    assert math.isclose(got["t95"], summary.closed_form.t95, rel_tol=1e-12)
    assert got["limit_reachable"] == summary.limit_reachable
    assert math.isclose(got["peak_speed"], rl.step_metrics(run).peak_speed, rel_tol=1e-6)
    assert got["speed_gap"] < 1e-7
    vehicle = rl.get_vehicle(values["vehicle"])
    if values["vehicle"] == "NEROV":
        assert math.sqrt(vehicle.thrust_max / vehicle.drag) < vehicle.speed_max and not got["limit_reachable"]
    status = root.locator(".rov-lab-status").inner_text()
    assert open_loop.verdict_text(summary, design.t_final) in status
    drawn = root.evaluate("r => { const c = r.rovLab.charts.speed; const i = c.rovSeries.indexOf('terminal'); "
                          "return c.data[i + 1][0]; }")
    assert math.isclose(drawn, math.copysign(summary.closed_form.terminal_speed, summary.closed_form.net_force),
                        rel_tol=1e-12)
    assert not pages["open_loop"].errors, pages["open_loop"].errors

# --- chapter 6's comparison lab -------------------------------------------------------------------------------------

def _random_comparison_settings(n: int, seed: int) -> list[dict]:
    import numpy as np

    from rovlib.labs.comparison import GAIN_SETS, SETTLING_DEFINITIONS

    rng = np.random.default_rng(seed)
    definitions, vehicles = list(SETTLING_DEFINITIONS), list(rl.VEHICLES)
    return [{"gains": GAIN_SETS[k % 3], "settling": definitions[int(rng.integers(4))],
             "step": float(np.round(rng.uniform(1.0, 20.0) * 2) / 2), "vehicle": vehicles[(k // 3) % 3]}
            for k in range(n)]


@pytest.mark.parametrize("values", _random_comparison_settings(6, 606),
                         ids=lambda v: f"{v['vehicle']}-{v['gains']}-{v['settling'][:3]}")
def test_comparison_set_returns_rovlibs_three_runs_beside_table_1(pages: dict[str, Page], values: dict) -> None:
    """rovLab.set at a setting: each design's metrics and verdict as rovlib's lab measures them (the definition's
    band and hold), and the readout's cell of each design's printed t_s is Table 1's."""
    design = LABS["comparison"].design(**values)
    _, expected = lab_runs(design)
    root = pages["comparison"].page.locator("div.rov-lab[data-lab=comparison]")
    got = root.evaluate("(r, v) => r.rovLab.set(v)", values)
    assert [p["label"] for p in got["plants"]] == list(design.labels)
    for k, (m, run) in enumerate(zip(expected, got["plants"])):
        where = (values, design.labels[k])
        assert (run["settling_time"] is None) == math.isnan(m.settling_time), where
        if run["settling_time"] is not None:
            assert run["settling_time"] == pytest.approx(m.settling_time, rel=5e-3), where
        assert run["overshoot_pct"] == pytest.approx(m.overshoot_pct, abs=0.02), where
        assert run["peak_thrust"] == pytest.approx(m.peak_thrust, rel=5e-3), where
        assert run["meets"] == (not design.specification.violations(m)), where
    assert got["printed"] == list(design.printed) == [rl.paper.TABLE1[d][values["vehicle"]].settling_time
                                                      for d in design.labels]
    cells = root.evaluate("r => [...r.querySelectorAll('.rov-lab-readout tr')][2].textContent")
    assert all(f"{t:.1f} s" in cells for t in design.printed), cells
    assert not pages["comparison"].errors, pages["comparison"].errors


def test_comparison_readout_stacks_within_its_box_on_a_phone(browser: Any, base_url: str) -> None:
    page = Page(browser, f"{base_url}{CHAPTERS['comparison']}.html", viewport=PHONE)
    try:
        root = page.page.locator("div.rov-lab[data-lab=comparison]")
        root.evaluate("r => { for (const d of r.querySelectorAll('details')) d.open = true; }")
        box = root.evaluate("r => { const t = r.querySelector('.rov-lab-readout table'), b = "
                            "r.querySelector('.rov-lab-readout'); return {table: t.getBoundingClientRect().width, "
                            "box: b.getBoundingClientRect().width, scroll: b.scrollWidth, client: b.clientWidth, "
                            "display: getComputedStyle(t.querySelector('tr')).display}; }")
        assert box["table"] <= box["box"] + 0.5 and box["scroll"] <= box["client"] + 1, box
        assert box["display"] == "flex", box   # stacked: one metric a block, each design's value named
        assert not page.errors, page.errors
    finally:
        page.close()


# --- chapter 12's MPC lab ------------------------------------------------------------------------------------------

MPC_POINTS = [{"vehicle": "SIRI"}, {"vehicle": "NEROV", "robust": True, "mass_factor": 1.2, "drag_factor": 0.7},
              {"vehicle": "SIRI", "noise_std": 0.01, "plan_time": 10.0, "effort_weight": 0.1}]


@pytest.mark.parametrize("change", MPC_POINTS, ids=lambda v: "-".join(f"{k}={v[k]}" for k in v))
def test_mpc_set_returns_the_kernel_labs_run_and_plan(pages: dict[str, Page], change: dict) -> None:
    """rovLab.set at a setting: the run's metrics and verdict as the kernel lab measures them (rovlib.simulate,
    rovlib.step_metrics), and the readout names the plan's instant and end as rovlib.labs.mpc.plan_at gives them."""
    from rovlib.labs import mpc as mpc_lab
    from rovlib.labs.settings import simulate_runs

    lab = LABS["mpc"]
    values = {**lab.defaults(change["vehicle"]), **change}
    design = lab.design(**values)
    response = simulate_runs(design)[0]
    m = rl.step_metrics(response)
    plan = mpc_lab.plan_at(design, response)
    root = pages["mpc"].page.locator("div.rov-lab[data-lab=mpc]")
    got = root.evaluate("(r, v) => r.rovLab.set(v)", values)
    assert got["settling_time"] == pytest.approx(m.settling_time, rel=1e-4), values
    assert got["overshoot_pct"] == pytest.approx(m.overshoot_pct, abs=1e-3), values
    assert got["peak_speed"] == pytest.approx(m.peak_speed, rel=1e-5), values
    assert got["peak_thrust"] == pytest.approx(m.peak_thrust, rel=1e-5), values
    assert got["meets"] == (not rl.PAPER_SPECIFICATION.violations(m)), values
    summary = root.evaluate("r => r.querySelector('.rov-lab-summary').textContent")
    assert f"Plan at t = {plan.t[0]:.1f} s" in summary and f"it ends at {plan.z[-1]:.3f} m" in summary, summary
    assert not pages["mpc"].errors, pages["mpc"].errors
