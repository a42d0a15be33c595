"""The static labs teach at a glance: axes that keep still while a control moves, the previous run as a ghost, a
run pinned for comparison, and a layout that shows a control, the depth plot and the verdict at once.

Every lab of the book is loaded at 1280x800 and at 390x844 (a phone). The oracles: what uPlot draws (its scales and
its data, read from the charts), the page's own geometry, and rovlib's run length for the FLC lab.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from rovlib.labs.settings import LABS, lab_runs

from .test_labs import CHAPTERS, PHONE, Page

pytestmark = pytest.mark.one_edition  # the same in both editions: see conftest.ONE_EDITION

LAPTOP = {"width": 1280, "height": 800}
SETTLE_JS = "() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 0))))"

# What uPlot draws, read from the charts themselves: each plot's scales, and the depth plot's series with data.
DRAWN_JS = r"""
r => {
  const c = r.rovLab.charts, finite = y => y && Array.prototype.some.call(y, v => typeof v === 'number' && isFinite(v));
  const scale = (chart, key) => [chart.scales[key].min, chart.scales[key].max];
  return {x: [scale(c.depth, 'x'), scale(c.speed, 'x'), scale(c.thrust, 'x')],
          depth: scale(c.depth, 'y'), speed: scale(c.speed, 'y'), thrust: scale(c.thrust, 'y'),
          traces: c.depth.data.slice(1).filter(finite).length,
          labels: c.depth.series.slice(1).filter((s, i) => finite(c.depth.data[i + 1])).map(s => s.label)};
}
"""


@pytest.fixture(scope="module")
def laptop(browser: Any, base_url: str) -> Iterator[dict[str, Page]]:
    opened = {lab: Page(browser, f"{base_url}{doc}.html", viewport=LAPTOP) for lab, doc in CHAPTERS.items()}
    yield opened
    for page in opened.values():
        page.close()


def _move_first_control(page: Any, lab: str) -> str:
    """Move the lab's first control from the keyboard (a slider by a page, a tenth of its range; another option;
    the box). Not to its end: at the defaults the end of a range may be a setting the lab refuses (the MPC lab's
    longest horizon asks for more work than a redraw may take), and a refused setting draws no run."""
    control = page.locator(f"div.rov-lab[data-lab={lab}] .rov-lab-controls").locator("input, select").first
    kind = control.evaluate("e => e.type")
    if kind == "range":
        control.focus()
        control.press("PageDown" if control.evaluate("e => +e.value >= +e.max") else "PageUp")
    elif kind == "checkbox":
        control.focus()
        control.press("Space")
    else:
        options = control.evaluate("e => [...e.options].map(o => o.value).filter(v => v !== e.value)")
        control.select_option(options[-1])
    page.evaluate(SETTLE_JS)
    return control.evaluate("e => e.name")


def _assert_view_is_what_uplot_draws(view: dict, drawn: dict) -> None:
    for x in drawn["x"]:
        assert x == pytest.approx(view["time"]), (x, view["time"])
    for key in ("depth", "speed", "thrust"):
        assert drawn[key] == pytest.approx(view[key]), (key, drawn[key], view[key])
    assert view["traces"] == drawn["traces"], (view, drawn["labels"])
    assert view["ghost"] == ("previous run" in drawn["labels"])
    assert view["pinned"] == ("pinned run" in drawn["labels"])


@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_moving_the_first_control_keeps_the_axes_and_draws_the_previous_run(laptop: dict[str, Page], lab: str) -> None:
    """The lab as loaded (its defaults, no previous run yet), then its first control moved from the keyboard."""
    _first_control_keeps_the_axes(laptop[lab], lab)


@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_in_dark_mode_too_the_first_control_keeps_the_axes_and_draws_the_previous_run(browser: Any, base_url: str,
                                                                                     lab: str) -> None:
    page = Page(browser, f"{base_url}{CHAPTERS[lab]}.html", viewport=LAPTOP)
    try:
        page.page.emulate_media(color_scheme="dark")
        page.page.wait_for_function("() => document.documentElement.dataset.theme === 'dark'")
        _first_control_keeps_the_axes(page, lab)
    finally:
        page.close()


def _first_control_keeps_the_axes(loaded: Page, lab: str) -> None:
    page = loaded.page
    root = page.locator(f"div.rov-lab[data-lab={lab}]")
    defaults = {p.name: p.default for p in LABS[lab].parameters}
    before = root.evaluate("r => r.rovLab.view()")
    assert not before["ghost"] and not before["pinned"], before
    _assert_view_is_what_uplot_draws(before, root.evaluate(DRAWN_JS))
    name = _move_first_control(page, lab)
    assert root.evaluate("(r, n) => r.rovLab.values()[n]", name) != defaults[name], f"{lab}: {name} did not move"
    after = root.evaluate("r => r.rovLab.view()")
    for key in ("time", "depth", "speed", "thrust"):
        assert after[key][0] <= before[key][0] + 1e-12 and after[key][1] >= before[key][1] - 1e-12, \
            f"{lab}: moving {name} shrank the {key} axis from {before[key]} to {after[key]}"
    assert after["ghost"] and after["traces"] == before["traces"] + 1, (before, after)
    _assert_view_is_what_uplot_draws(after, root.evaluate(DRAWN_JS))
    assert not loaded.errors, loaded.errors


def test_flc_lambda_keeps_the_time_axis_pins_a_run_and_refits_to_rovlibs_run_length(laptop: dict[str, Page]) -> None:
    """lambda 0.1 -> 0.2 on SIRI: the run is shorter (rovlib's rule), the time axis is not; refit gives the run's."""
    page = laptop["flc"].page
    root = page.locator("div.rov-lab[data-lab=flc]")
    slow, fast = {"lam": 0.1, "step": 8.0, "vehicle": "SIRI"}, {"lam": 0.2, "step": 8.0, "vehicle": "SIRI"}
    t_slow, t_fast = (LABS["flc"].design(**v).t_final for v in (slow, fast))
    assert t_fast < t_slow
    root.evaluate("(r, v) => r.rovLab.set(v)", slow)
    root.locator("button", has_text="Refit the axes").click()
    assert root.evaluate("r => r.rovLab.view().time") == pytest.approx([0, t_slow])
    pin = root.locator(".rov-lab-tools button").first
    assert pin.inner_text() == "Pin this run"
    pin.click()
    assert pin.get_attribute("aria-pressed") == "true" and pin.inner_text() == "Unpin"
    assert "Pinned the run at" in root.locator(".rov-lab-announce").inner_text()
    root.evaluate("(r, v) => r.rovLab.set(v)", fast)
    view = root.evaluate("r => r.rovLab.view()")
    assert view["time"] == pytest.approx([0, t_slow]), view   # the axis keeps still
    # a screen reader hears both compared runs in the depth plot's name, with the pinned run's own settling time
    label = root.locator(".rov-lab-plot").first.get_attribute("aria-label")
    slow_ts = lab_runs(LABS["flc"].design(**slow))[1][0].settling_time
    assert "the previous run (faint)" in label and "the pinned run (dotted)" in label, label
    assert f"settling {slow_ts:.1f} s" in label.split("pinned run")[1], label
    assert view["pinned"] and view["ghost"] and view["traces"] == 4, view   # run, reference, ghost, pinned
    pinned = root.evaluate("r => { const c = r.rovLab.charts.depth, i = c.series.findIndex(s => s.label === "
                           "'pinned run'); return c.data[i].filter(v => v !== undefined && v !== null).length; }")
    assert pinned == root.evaluate("r => r.rovLab.charts.depth.data[0].filter(t => t <= %r + 1e-9).length" % t_slow)
    pin.click()
    assert pin.get_attribute("aria-pressed") == "false" and pin.inner_text() == "Pin this run"
    view = root.evaluate("r => r.rovLab.view()")
    assert not view["pinned"] and view["traces"] == 3, view
    root.locator("button", has_text="Refit the axes").click()
    view = root.evaluate("r => r.rovLab.view()")
    assert view["time"] == pytest.approx([0, t_fast]), view
    _assert_view_is_what_uplot_draws(view, root.evaluate(DRAWN_JS))


_LAYOUT_JS = r"""
r => {
  const box = e => { const b = e.getBoundingClientRect(); return {top: b.top, bottom: b.bottom, height: b.height,
                                                                  width: b.width, right: b.right, left: b.left}; };
  const header = document.querySelector('.bd-header');
  const sticky = header && getComputedStyle(header).position === 'sticky' ? header.getBoundingClientRect().bottom : 0;
  const first = r.querySelector('.rov-lab-controls').querySelector('input, select');
  const tables = [...r.querySelectorAll('.rov-lab-scroll')].map(s => ({box: s.clientWidth,
    table: s.querySelector('table').getBoundingClientRect().width, scroll: s.scrollWidth}));
  return {sticky, viewport: innerHeight, lab: box(r), first: box(first), depth: box(r.querySelector('.rov-lab-plot')),
          verdict: box(r.querySelector('.rov-lab-verdict')),
          data: Object.values(r.rovLab.charts).map(c => c.over.getBoundingClientRect().height),
          controls: [...r.querySelectorAll('.rov-lab-controls input[type=range], .rov-lab-controls select')]
            .map(e => [e.name, e.getBoundingClientRect().height]),
          fold: !!r.querySelector('details.rov-lab-fold > summary'), tables};
}
"""


@pytest.mark.parametrize("mode", ["light", "dark"])
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_at_1280x800_a_control_the_depth_plot_and_the_verdict_show_at_once(laptop: dict[str, Page], lab: str,
                                                                          mode: str) -> None:
    page = laptop[lab].page
    page.emulate_media(color_scheme=mode)
    page.wait_for_function(f"() => document.documentElement.dataset.theme === '{mode}'")
    root = page.locator(f"div.rov-lab[data-lab={lab}]")
    root.evaluate("(r, v) => r.rovLab.set(v)", {p.name: p.default for p in LABS[lab].parameters})
    root.evaluate("r => { r.scrollIntoView({block: 'start'}); const h = document.querySelector('.bd-header'); "
                  "scrollBy(0, -(h ? h.getBoundingClientRect().height + 8 : 8)); }")
    page.evaluate(SETTLE_JS)
    got = root.evaluate(_LAYOUT_JS)
    for part in ("first", "depth", "verdict"):
        assert got[part]["top"] >= got["sticky"] - 1 and got[part]["bottom"] <= got["viewport"] + 1, (part, got)
    assert min(got["data"]) >= 160, f"{lab}: plots' data heights {got['data']}"
    short = [(name, h) for name, h in got["controls"] if h < 24]
    assert not short, f"{lab}: controls under 24 px tall: {short}"


@pytest.mark.parametrize("mode", ["light", "dark"])
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_on_a_phone_a_lab_is_at_most_1_3_screens_with_the_verdict_above_the_plots(browser: Any, base_url: str,
                                                                                 lab: str, mode: str) -> None:
    """As loaded (the controls and the readout's table folded), then with the table unfolded: it stacks. In the
    book's light and dark modes (the system's colour scheme, which the book follows)."""
    page = Page(browser, f"{base_url}{CHAPTERS[lab]}.html", viewport=PHONE)
    try:
        page.page.emulate_media(color_scheme=mode)
        page.page.wait_for_function(f"() => document.documentElement.dataset.theme === '{mode}'")
        page.page.evaluate(SETTLE_JS)
        root = page.page.locator(f"div.rov-lab[data-lab={lab}]")
        got = root.evaluate(_LAYOUT_JS)
        assert got["lab"]["height"] <= 1.3 * PHONE["height"], f"{lab}: {got['lab']['height']:.0f} px tall"
        assert got["verdict"]["bottom"] <= got["depth"]["top"], got
        assert got["fold"], "the controls cannot fold"
        root.locator(".rov-lab-more > summary").click()
        got = root.evaluate(_LAYOUT_JS)
        assert got["tables"] and all(t["box"] > 0 for t in got["tables"]), got["tables"]
        for t in got["tables"]:
            assert t["table"] <= t["box"] + 1 and t["scroll"] <= t["box"] + 1, f"{lab}: a readout table is wider: {t}"
        root.evaluate("r => { r.querySelector('details.rov-lab-fold').open = true; }")   # the controls unfolded
        page.page.evaluate(SETTLE_JS)
        got = root.evaluate(_LAYOUT_JS)
        short = [(name, h) for name, h in got["controls"] if h < 24]
        assert got["controls"] and not short, f"{lab}: controls under 24 px tall on a phone: {short}"
        assert not page.errors, page.errors
    finally:
        page.close()


_STYLES_JS = r"""
r => Object.fromEntries(['depth', 'speed', 'thrust'].map(name => {
  const chart = r.rovLab.charts[name];
  return [name, chart.series.slice(1).map((s, i) => ({label: s.label, dash: s.dash || null, width: s.width,
    stroke: typeof s.stroke === 'function' ? s.stroke(chart, i + 1) : s.stroke, key: chart.rovSeries[i]}))];
}))
"""
OKABE_ITO = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"}


@pytest.mark.parametrize("lab", [lab for lab in CHAPTERS if LABS[lab].legend])
def test_nominal_and_second_runs_differ_by_colour_and_dash_and_are_labelled(laptop: dict[str, Page], lab: str) -> None:
    """Each plot draws the lab's first run solid and its second dashed, in two Okabe-Ito colours, each named by the
    lab's legend; the ghost and the pinned run look like neither."""
    styles = laptop[lab].page.locator(f"div.rov-lab[data-lab={lab}]").evaluate(_STYLES_JS)
    names = LABS[lab].legend   # two runs, or three (chapter 6's designs): each further run dashed in its own colour
    for name, series in styles.items():
        runs = {s["key"]["run"]: s for s in series if isinstance(s["key"], dict) and "run" in s["key"]}
        assert sorted(runs) == list(range(len(names))), (name, sorted(runs))
        first, others = runs[0], [runs[k] for k in range(1, len(names))]
        assert all(r["stroke"].upper() in OKABE_ITO for r in runs.values()), (name, runs)
        assert len({r["stroke"] for r in runs.values()}) == len(runs), (name, runs)
        assert not first["dash"] and all(r["dash"] for r in others), (name, runs)
        assert all(runs[k]["label"].endswith(n) for k, n in enumerate(names)), (name, runs)
        traces = {s["key"]["trace"]: s for s in series if isinstance(s["key"], dict) and "trace" in s["key"]}
        for trace in traces.values():
            assert (trace["stroke"], trace["dash"]) not in [(r["stroke"], r["dash"]) for r in runs.values()], \
                (name, trace)
