"""The book for every reader: on a phone, in the dark, by ear, on paper and on a slow line.

Each test loads the built book in headless Chromium (offline: requests to other hosts are refused) and checks one
thing a reader meets, against an oracle that does not come from the page's own code: the words of a table cell
against the lines its text occupies, colour contrast computed here from the WCAG formula, the metrics against
rovlib run here, the announcements counted by a MutationObserver, the bytes and the times measured by Chromium.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

import rovlib as rl
from rovlib.labs import web
from rovlib.labs.settings import LABS

from .slowline import serve_gzip, weigh
from .test_labs import CHAPTERS, PHONE, Page
from .test_offline_book import PAGES
from .visit import SCROLLERS_MARKED, TIMEOUT_MS, _is_local

DESKTOP = {"width": 1280, "height": 900}
# a lab, or the theme, is the same in both editions (conftest.ONE_EDITION)
ONE_EDITION = pytest.mark.one_edition
WEIGHT_MAX = 800_000   # bytes on the wire, gzipped, of a chapter with a lab and everything it loads

# --- helpers ----------------------------------------------------------------------------------------------------


def _luminance(rgb: tuple[float, float, float]) -> float:
    def channel(c: float) -> float:
        c = c / 255
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = (channel(c) for c in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(a: tuple[float, float, float], b: tuple[float, float, float]) -> float:
    """WCAG 2.1 contrast ratio of two sRGB colours."""
    la, lb = sorted((_luminance(a), _luminance(b)), reverse=True)
    return (la + 0.05) / (lb + 0.05)


def parse_color(text: str, under: tuple[float, float, float] = (255, 255, 255)) -> tuple[float, float, float]:
    """``#rgb``, ``#rrggbb``, ``rgb()`` or ``rgba()`` as an opaque colour (alpha composed over ``under``)."""
    text = text.strip()
    if text.startswith("#"):
        digits = text[1:]
        if len(digits) in (3, 4):
            digits = "".join(d * 2 for d in digits)
        values = [int(digits[i:i + 2], 16) for i in range(0, len(digits), 2)]
        rgb, alpha = values[:3], values[3] / 255 if len(values) == 4 else 1.0
    else:
        numbers = [float(x) for x in re.findall(r"[\d.]+", text)]
        rgb, alpha = numbers[:3], numbers[3] if len(numbers) == 4 else 1.0
    return tuple(alpha * c + (1 - alpha) * u for c, u in zip(rgb, under))  # type: ignore[return-value]


def lab_page(browser: Any, base_url: str, lab: str, viewport: dict | None = None, mode: str = "light") -> Page:
    page = Page.__new__(Page)
    page.context = browser.new_context(viewport=viewport or DESKTOP, service_workers="block", color_scheme=mode)
    page.context.set_default_timeout(3 * TIMEOUT_MS)
    page.external, page.errors = [], []
    page.context.route("**/*", lambda r: r.continue_() if _is_local(r.request.url) else r.abort("blockedbyclient"))
    page.page = page.context.new_page()
    page.page.on("console", lambda m: page.errors.append(m.text) if m.type == "error" else None)
    page.page.on("pageerror", lambda e: page.errors.append(f"uncaught: {e}"))
    page.page.goto(f"{base_url}{CHAPTERS[lab]}.html", wait_until="load")
    page.page.wait_for_function("() => [...document.querySelectorAll('div.rov-lab')].every(d => d.rovLab)")
    page.page.evaluate("() => document.fonts.ready")
    return page


@pytest.fixture(scope="module")
def labs(browser: Any, base_url: str) -> Iterator[dict[str, Page]]:
    opened = {lab: lab_page(browser, base_url, lab) for lab in CHAPTERS}
    yield opened
    for page in opened.values():
        page.close()


def settle(page: Any) -> None:
    """Let the page redraw (timers, not animation frames: a page behind others in headless Chromium gets none)."""
    page.evaluate("() => new Promise(r => setTimeout(r, 120))")


# --- 1. phone tables: no number or word split over lines --------------------------------------------------------

_SPLIT_TOKENS_JS = r"""
() => {
  // a cell whose text is one token (no white space) must sit on one line: the boxes of its text nodes (from a
  // Range over each) and of its formulas (a typeset formula is one inline box) all sit on the same line
  const split = [];
  for (const cell of document.querySelectorAll('.bd-article table td, .bd-article table th')) {
    const text = cell.textContent.trim();
    if (!text || /\s/.test(text) || cell.getBoundingClientRect().width === 0) continue;
    const boxes = [...cell.querySelectorAll('mjx-container')].map(m => m.getBoundingClientRect());
    const walker = document.createTreeWalker(cell, NodeFilter.SHOW_TEXT);
    while (walker.nextNode()) {
      const node = walker.currentNode;
      if (!node.textContent.trim() || node.parentElement.closest('mjx-container')) continue;
      const range = document.createRange();
      range.selectNodeContents(node);
      boxes.push(...range.getClientRects());
    }
    const lines = boxes.filter(r => r.width > 0).map(r => (r.top + r.bottom) / 2);
    if (lines.length && Math.max(...lines) - Math.min(...lines) > 6) split.push(text.slice(0, 30));
  }
  return split;
}
"""


@pytest.fixture(scope="module")
def phone_pages(browser: Any, base_url: str) -> Iterator[Any]:
    context = browser.new_context(viewport=PHONE, service_workers="block")
    context.set_default_timeout(3 * TIMEOUT_MS)
    context.route("**/*", lambda r: r.continue_() if _is_local(r.request.url) else r.abort("blockedbyclient"))
    cache: dict[str, Any] = {}

    def get(docname: str) -> Any:
        if docname not in cache:
            page = context.new_page()
            page.goto(f"{base_url}{docname}.html", wait_until="load")
            page.wait_for_function("() => [...document.querySelectorAll('div.rov-lab')].every(d => d.rovLab)")
            page.evaluate("() => document.fonts.ready")
            page.wait_for_function(SCROLLERS_MARKED)
            settle(page)
            cache[docname] = page
        return cache[docname]

    yield get
    context.close()


@pytest.mark.parametrize("docname", PAGES)
def test_phone_tables_never_split_a_number_or_word(phone_pages: Any, docname: str) -> None:
    split = phone_pages(docname).evaluate(_SPLIT_TOKENS_JS)
    assert not split, f"{len(split)} table cells on {docname} at 390 px split one token over lines: {split[:8]}"


_WIDE_FORMULAS_JS = r"""() => [...document.querySelectorAll('.bd-article div.math')]
  .filter(box => box.scrollWidth > box.clientWidth + 1 ||
    [...box.querySelectorAll('mjx-container')].some(m => m.scrollWidth > m.clientWidth + 1))
  .map(box => `${Math.max(box.scrollWidth, ...[...box.querySelectorAll('mjx-container')].map(m => m.scrollWidth))} px ` +
    `in ${box.clientWidth}: ${box.textContent.trim().slice(0, 50)}`)"""


@pytest.mark.parametrize("docname", PAGES)
def test_phone_display_formulas_fit_their_box(phone_pages: Any, docname: str) -> None:
    """No display formula is wider than its box on a 390 px phone: long ones are written, or printed, as lines."""
    wide = phone_pages(docname).evaluate(_WIDE_FORMULAS_JS)
    assert not wide, f"{len(wide)} display formulas on {docname} wider than their box at 390 px: {wide[:5]}"


@pytest.mark.parametrize("docname", PAGES)
def test_phone_wide_tables_and_formulas_scroll_with_a_cue(phone_pages: Any, docname: str) -> None:
    """A table or display formula wider than its box scrolls in a focusable, named region that shows a shadow."""
    found = phone_pages(docname).evaluate(r"""() => {
      const bad = [];
      const boxes = document.querySelectorAll('.bd-article .pst-scrollable-table-container, ' +
        '.bd-article .cell_output table, .bd-article div.math, .bd-article div.math > mjx-container, ' +
        '.bd-article .rov-lab-scroll');
      for (const box of boxes) {
        if (box.scrollWidth <= box.clientWidth + 1) continue;
        const style = getComputedStyle(box);
        const ok = ['auto', 'scroll'].includes(style.overflowX) && box.tabIndex >= 0 &&
          box.getAttribute('aria-label') && style.backgroundImage.includes('gradient');
        if (!ok) bad.push(box.tagName.toLowerCase() + '.' + box.className.split(' ')[0] + ': ' +
          box.textContent.trim().slice(0, 40));
      }
      return bad;
    }""")
    assert not found, f"wide boxes on {docname} at 390 px without a scroll region and its cue: {found[:5]}"


# --- 2. dark mode: the book follows the system, and the plots are legible in both modes ---------------------------


@ONE_EDITION
@pytest.mark.parametrize("mode", ["light", "dark"])
def test_book_follows_the_system_colour_mode(browser: Any, base_url: str, mode: str) -> None:
    page = lab_page(browser, base_url, "flc", mode=mode)
    try:
        page.page.wait_for_function(f"() => document.documentElement.dataset.theme === '{mode}'", timeout=10_000)
    finally:
        page.close()


_PLOT_COLOURS_JS = r"""
(theme) => {
  document.documentElement.dataset.theme = theme;
  return new Promise(resolve => setTimeout(() => {
    const root = document.querySelector('div.rov-lab'), chart = root.rovLab.charts.depth;
    let e = root, background = 'rgba(0, 0, 0, 0)';
    while (e && /rgba\(0, 0, 0, 0\)|transparent/.test(background)) {
      background = getComputedStyle(e).backgroundColor; e = e.parentElement;
    }
    const reference = chart.series.find(s => s.label === 'reference r');
    const canvas = chart.ctx.canvas, ctx = chart.ctx;
    const pixels = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    resolve({background, axis: chart.axes[1].stroke(chart, 1), ticks: chart.axes[0].stroke(chart, 0),
             reference: reference.stroke(chart, chart.series.indexOf(reference)),
             grid: chart.axes[1].grid.stroke(chart, 1), image: canvas.toDataURL(),
             opaque: pixels.filter((v, i) => i % 4 === 3 && v > 0).length,
             marker: getComputedStyle([...chart.root.querySelectorAll('.u-legend .u-series')]
               .find(r => r.textContent.trim() === 'reference r').querySelector('.u-marker')).borderTopColor});
  }, 150));
}
"""


@ONE_EDITION
def test_plots_are_legible_in_light_and_dark_mode(labs: dict[str, Page]) -> None:
    """Axis labels and ticks reach 4.5:1 and the reference line 3:1 on the page's background in either mode, and
    switching the mode redraws the canvas."""
    page = labs["flc"].page
    seen = {}
    for theme in ("light", "dark", "light"):
        colours = page.evaluate(_PLOT_COLOURS_JS, theme)
        background = parse_color(colours["background"])
        for key, least in (("axis", 4.5), ("ticks", 4.5), ("reference", 3.0), ("marker", 3.0)):
            ratio = contrast(parse_color(colours[key], background), background)
            assert ratio >= least, f"{theme} mode: {key} {colours[key]} on {colours['background']}: {ratio:.2f}:1"
        seen.setdefault(theme, colours["image"])
        assert colours["opaque"] > 0
    assert seen["light"] != seen["dark"], "switching to dark mode did not redraw the plot"
    assert page.evaluate(_PLOT_COLOURS_JS, "light")["image"] == seen["light"], "back in light mode, another drawing"


# --- 3. each plot names its run ---------------------------------------------------------------------------------


@ONE_EDITION
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_plot_names_state_their_run(labs: dict[str, Page], lab: str) -> None:
    page = labs[lab].page
    root = page.locator(f"div.rov-lab[data-lab={lab}]")
    if lab in ("sliding_mode", "real_vehicle", "mpc"):  # no step slider: the depth noise stands for the setting
        metrics = root.evaluate("r => r.rovLab.set({noise_std: 0.01})")
        setting, panels = "depth noise \u03c3 = 0.01 m", 4 if lab == "sliding_mode" else 3
    elif lab == "open_loop":  # no step slider either: the trim disturbance stands for the setting
        metrics = root.evaluate("r => r.rovLab.set({disturbance: 2.5})")
        setting, panels = "trim disturbance d = 2.5 N", 3
    else:
        step = 5.0 if lab != "two_dof" else 6.0
        metrics = root.evaluate("(r, step) => r.rovLab.set({step})", step)
        setting, panels = f"= {step:g} m", 3
    names = root.evaluate("r => [...r.querySelectorAll('[role=img]')].map(e => e.getAttribute('aria-label'))")
    assert len(names) == panels
    vehicle = root.evaluate("r => r.rovLab.values().vehicle")
    for name in names:
        assert setting in name and vehicle in name, name
    depth, speed = names[0], names[1]
    if lab == "open_loop":   # no overshoot to speak of: the terminal speed, and where the run ends
        assert f"terminal speed {metrics['terminal_speed']:.3f} m/s" in speed, speed
        assert "m at the end" in depth, depth
    elif lab in ("two_dof", "sliding_mode"):
        assert f"{metrics['plants'][0]['overshoot_pct']:.2f} %" in depth, depth
        assert f"{metrics['plants'][1]['peak_speed']:.3f} m/s" in speed, speed
    else:
        assert f"{metrics['overshoot_pct']:.2f} %" in depth, depth
        assert f"{metrics['peak_speed']:.3f} m/s" in speed, speed
    # the name is on the role=img element itself, not on a child that a screen reader never reaches
    inner = root.evaluate("r => [...r.querySelectorAll('[role=img] [aria-label]')].length")
    assert inner == 0


# --- 4. the readout: one short announcement after the reader pauses -----------------------------------------------

_COUNT_ANNOUNCEMENTS_JS = r"""
async (presses) => {
  const root = document.querySelector('div.rov-lab');
  const live = [...root.querySelectorAll('[aria-live]')];
  const region = root.querySelector('[aria-live="polite"]');
  const said = [];
  const observer = new MutationObserver(() => said.push(region.textContent));
  observer.observe(region, {childList: true, characterData: true, subtree: true});
  const slider = root.querySelector('input[type=range]');
  slider.focus();
  for (let k = 0; k < presses; k++) {
    slider.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight', bubbles: true}));
    slider.stepUp();
    slider.dispatchEvent(new Event('input', {bubbles: true}));
    await new Promise(r => setTimeout(r, 60));
  }
  await new Promise(r => setTimeout(r, 1500));
  observer.disconnect();
  return {said, live: live.map(e => [e.className, e.getAttribute('aria-live'), e.getAttribute('role')]),
          readout: [root.querySelector('.rov-lab-readout').getAttribute('aria-live'),
                    root.querySelector('.rov-lab-readout').getAttribute('role')]};
}
"""


def _sentences(text: str) -> int:
    return len([s for s in re.split(r"(?<=[.!?])\s+(?=[A-Z\u2212])", text.strip()) if s])


@ONE_EDITION
@pytest.mark.parametrize("viewport", [DESKTOP, PHONE], ids=["desktop", "phone"])
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_fifteen_key_presses_give_a_few_short_announcements(browser: Any, base_url: str, lab: str,
                                                            viewport: dict) -> None:
    page = lab_page(browser, base_url, lab, viewport=viewport)
    try:
        settle(page.page)
        got = page.page.evaluate(_COUNT_ANNOUNCEMENTS_JS, 15)
        assert got["readout"] == [None, None], f"the readout itself is live: {got['readout']}"
        assert got["live"] == [["rov-lab-announce", "polite", "status"]], got["live"]
        assert 1 <= len(got["said"]) <= 3, got["said"]
        for line in got["said"]:
            assert line and _sentences(line) <= 2 and len(line) <= 240, line
        assert not page.errors, page.errors
    finally:
        page.close()


# --- 5. verdicts agree with the digits shown ----------------------------------------------------------------------

_NUMBER = r"(\u2212?\d+(?:\.\d+)?)"


def _number(text: str) -> float:
    """A number as the readout writes it: "0.500", "\u22120.64"."""
    return float(text.replace("\u2212", "-"))


_SHOWN = _NUMBER
_AT_LIMIT = re.compile(r"peak speed (\d\.\d{3}) m/s, at the limit (\d+(?:\.\d+)?) m/s \(over it by less than "
                       r"0\.0005 m/s\)")


@ONE_EDITION
def test_a_run_at_the_speed_limit_reads_at_the_limit_in_the_digits_shown(labs: dict[str, Page]) -> None:
    """FLC at lambda = 0.17 on SIRI's 8 m step: rovlib's peak speed exceeds 0.5 m/s by less than 0.0005 m/s, so the
    readout's three decimals show 0.500; the verdict says the run is at the limit and by how little it fails."""
    values = {"lam": 0.17, "step": 8.0, "vehicle": "SIRI"}
    controller, t_final = LABS["flc"].design(**values)
    m = rl.step_metrics(rl.simulate(controller.model, controller, values["step"], t_final, dt=0.2))
    limit = rl.get_vehicle("SIRI").speed_max
    assert limit < m.peak_speed < limit + 5e-4, (m.peak_speed, limit)  # the case: the excess is below 3 decimals
    root = labs["flc"].page.locator("div.rov-lab[data-lab=flc]")
    root.evaluate("(r, v) => r.rovLab.set(v)", values)
    text = root.locator(".rov-lab-readout").inner_text()
    verdict = root.locator(".rov-lab-verdict").inner_text()
    cell = re.search(r"peak speed\s+" + _NUMBER + r" m/s", text)
    assert cell and cell.group(1) == f"{m.peak_speed:.3f}" == "0.500", text
    words = _AT_LIMIT.search(verdict)
    assert words and words.group(1) == "0.500" and float(words.group(2)) == limit, verdict
    assert verdict.startswith("Does not meet the paper\u2019s specification: peak speed"), verdict
    assert not re.search(r"\de[\u2212+-]?\d", verdict + text), "an exponent in the readout"


@ONE_EDITION
def test_two_dof_speed_marks_agree_with_the_digits_shown(labs: dict[str, Page]) -> None:
    """With a speed margin of 0 the reference runs at the limit: each plant's peak speed cell and its mark agree."""
    import random

    rng = random.Random(19)
    root = labs["two_dof"].page.locator("div.rov-lab[data-lab=two_dof]")
    mismatches = root.evaluate("r => [...r.querySelector('[name=mismatch]').options].map(o => o.value)")
    checked = 0
    for _ in range(24):
        values = {"speed_margin": 0.0, "thrust_margin": rng.choice([0.0, 0.1, 0.2]), "lam": rng.choice([0.4, 1.0, 2.5]),
                  "step": rng.choice([3.0, 8.0, 12.0]), "vehicle": rng.choice(["SIRI", "NEROV", "RRC"]),
                  "mismatch": rng.choice(mismatches), "robust": rng.random() < 0.3}
        metrics = root.evaluate("(r, v) => r.rovLab.set(v)", values)
        limit = rl.get_vehicle(values["vehicle"]).speed_max
        cells = root.evaluate("r => [...r.querySelectorAll('.rov-lab-plants tr')].find(t => "
                              "t.textContent.startsWith('peak speed')).querySelectorAll('td')")
        row = root.evaluate("r => [...[...r.querySelectorAll('.rov-lab-plants tr')].find(t => "
                            "t.textContent.startsWith('peak speed')).querySelectorAll('td')].slice(1)"
                            ".map(c => c.textContent)")
        assert cells is not None and len(row) == 2
        verdict = root.locator(".rov-lab-verdict").inner_text()
        for text, plant in zip(row, metrics["plants"]):
            ratio, speed = re.match(_SHOWN + r" \(" + _SHOWN + r"\s*m/s\)", text.replace("\u00a0", " ")).groups()
            fails = "fail" in text
            assert fails == (plant["peak_speed"] > limit), (text, plant["peak_speed"], limit)
            assert speed == f"{plant['peak_speed']:.3f}" and ratio == f"{plant['peak_speed'] / limit:.3f}", text
            if fails and _number(speed) == limit:   # over by less than the last digit: the verdict says so
                assert f"peak speed {speed} m/s, at the limit {limit:g} m/s" in verdict, (text, verdict)
            else:
                assert (_number(speed) > limit) == fails, (text, limit)
            checked += 1
    assert checked == 48


# --- 6. infeasible settings: no stale plot, the readout keeps its place ---------------------------------------------

_STATE_JS = r"""
r => ({state: r.dataset.state, overlay: r.querySelector('.rov-lab-overlay').textContent,
       overlayShown: getComputedStyle(r.querySelector('.rov-lab-overlay')).display !== 'none',
       points: Object.values(r.rovLab.charts).map(c => c.data[0].length),
       rows: r.querySelectorAll('.rov-lab-readout tbody tr').length,
       readoutTop: r.querySelector('.rov-lab-readout').getBoundingClientRect().top -
                   r.getBoundingClientRect().top,
       readoutHeight: r.querySelector('.rov-lab-readout').getBoundingClientRect().height,
       plotsHeight: r.querySelector('.rov-lab-plots').getBoundingClientRect().height,
       text: r.querySelector('.rov-lab-status').innerText + '\n' + r.querySelector('.rov-lab-readout').innerText})
"""


@ONE_EDITION
@pytest.mark.parametrize(("lab", "bad", "why"), [
    ("pole_placement", {"zeta": -0.2}, "negative real part"),
    ("lqr", {"q_integral": 0.0}, "no stabilizing"),
])
def test_infeasible_settings_clear_the_plots_and_keep_the_layout(labs: dict[str, Page], lab: str, bad: dict,
                                                                 why: str) -> None:
    root = labs[lab].page.locator(f"div.rov-lab[data-lab={lab}]")
    defaults = {p.name: p.default for p in LABS[lab].parameters}
    root.evaluate("(r, v) => r.rovLab.set(v)", defaults)
    settle(labs[lab].page)
    before = root.evaluate(_STATE_JS)
    metrics = root.evaluate("(r, v) => r.rovLab.set(v)", bad)
    settle(labs[lab].page)
    after = root.evaluate(_STATE_JS)
    assert metrics["overshoot_pct"] is None and why in metrics["message"]
    assert before["state"] == "ready" and after["state"] == "infeasible"
    assert all(n > 0 for n in before["points"]) and after["points"] == [0, 0, 0], after["points"]
    assert after["overlayShown"] and "No run" in after["overlay"] and why in after["overlay"], after["overlay"]
    assert after["rows"] == before["rows"], "the readout's table changed shape"
    assert why in after["text"]
    assert abs(after["readoutTop"] - before["readoutTop"]) < 1, (before["readoutTop"], after["readoutTop"])
    assert after["readoutHeight"] >= before["readoutHeight"] - 1, "the readout shrank: the page below jumps"
    assert after["plotsHeight"] == pytest.approx(before["plotsHeight"], abs=1)
    root.evaluate("(r, v) => r.rovLab.set(v)", defaults)
    assert root.evaluate("r => r.dataset.state") == "ready"


# --- 7. the 2-DOF readout on a phone ------------------------------------------------------------------------------


@ONE_EDITION
def test_two_dof_readout_fits_or_scrolls_with_a_cue_on_a_phone(phone_pages: Any) -> None:
    page = phone_pages(CHAPTERS["two_dof"])
    got = page.evaluate(r"""() => {
      const r = document.querySelector('div.rov-lab[data-lab=two_dof]');
      const box = r.querySelector('.rov-lab-scroll'), table = box.querySelector('table');
      const lab = r.getBoundingClientRect(), style = getComputedStyle(box);
      return {table: table.getBoundingClientRect().width, box: box.clientWidth,
              boxRight: box.getBoundingClientRect().right, labRight: lab.right,
              scrolls: box.scrollWidth > box.clientWidth + 1, overflow: style.overflowX,
              focusable: box.tabIndex >= 0, named: box.getAttribute('aria-label'),
              cue: style.backgroundImage.includes('gradient'),
              announcer: r.querySelector('.rov-lab-announce').getAttribute('role')};
    }""")
    assert got["boxRight"] <= got["labRight"] + 1, got
    if got["scrolls"]:
        assert got["overflow"] == "auto" and got["focusable"] and got["named"] and got["cue"], got
    else:
        assert got["table"] <= got["box"] + 1, got
    assert got["announcer"] == "status", "markScrollers changed the live region's role"


# --- 8. slow line: weight and time to a response --------------------------------------------------------------------


@pytest.fixture(scope="module")
def gzip_url(html_dir: Path) -> Iterator[str]:
    with serve_gzip(html_dir) as url:
        yield url


@ONE_EDITION
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_chapter_with_a_lab_is_light_on_a_slow_line(browser: Any, gzip_url: str, lab: str) -> None:
    # The weight is a property of the pages; the time until the lab answers on a throttled line is measured in
    # bench/weblab.py (a timing depends on the machine, so it is a benchmark, not a test).
    url = f"{gzip_url}{CHAPTERS[lab]}.html"
    weight = weigh(browser, url)
    files = [name for name, _ in weight["files"]]
    assert weight["bytes"] <= WEIGHT_MAX, f"{lab}: {weight['bytes']} bytes gzipped; largest: {weight['files']}"
    assert not [f for f in files if re.search(r"fontawesome|tex-chtml|searchindex|searchtools", f)], files


@ONE_EDITION
def test_only_the_sampled_labs_load_the_seeded_noise(labs: dict[str, Page]) -> None:
    # the noise is most of the labs' configuration by weight; the labs that do not read it must work without it
    for lab, page in labs.items():
        got = page.page.evaluate("""() => ({files: performance.getEntriesByType('resource').map(e => e.name),
          noise: window.ROV_LAB_CONFIG.noise ? window.ROV_LAB_CONFIG.noise.unit.length : 0,
          mounted: !!document.querySelector('div.rov-lab').rovLab})""")
        loaded = any(name.split("?")[0].endswith("/rov-lab-noise.js") for name in got["files"])
        assert got["mounted"] and loaded == (lab in web.NOISY_LABS), (lab, loaded)
        if loaded:  # the longest noisy run of a sampled lab reads that many samples
            assert got["noise"] == len(web.config()["noise"]["unit"]), (lab, got["noise"])


@ONE_EDITION
def test_the_labs_script_is_served_minified_with_a_map_to_its_readable_bundle(html_dir: Path) -> None:
    folder = html_dir / "_static" / "weblab"
    served, readable = (folder / "rov-lab.js").read_text(), (folder / "rov-lab.src.js").read_text()
    assert len(served) < 0.6 * len(readable), (len(served), len(readable))
    assert served.rstrip().endswith("//# sourceMappingURL=rov-lab.js.map")
    source_map = json.loads((folder / "rov-lab.js.map").read_text())
    assert source_map["sources"] == ["rov-lab.src.js"]
    assert all(f"// ---- weblab/{name}\n" in readable for name in ("laws.js", "labs.js", "readout.js", "page.js"))


@pytest.mark.parametrize("docname", [CHAPTERS["pole_placement"], "book/api"])
def test_sections_off_screen_are_laid_out_once_the_page_has_loaded(phone_pages: Any, docname: str) -> None:
    """While a page loads, its sections off screen are not laid out (content-visibility); after the load event all
    are, so that what measures boxes (the theme's script, axe, a reader's find-in-page) sees the real ones."""
    got = phone_pages(docname).evaluate("""() => {
      const sections = [...document.querySelectorAll('article.bd-article > section > section')];
      const skipped = () => sections.filter(s => getComputedStyle(s).contentVisibility !== 'visible').length;
      const after = {loaded: document.documentElement.classList.contains('rov-loaded'), skipped: skipped()};
      document.documentElement.classList.remove('rov-loaded');  // the page as it was while loading
      const loading = skipped();
      document.documentElement.classList.add('rov-loaded');
      return {...after, loading, n: sections.length};
    }""")
    assert got["n"] >= 3 and got["loading"] == got["n"], got
    assert got["loaded"] and got["skipped"] == 0, got


def test_search_page_still_searches(browser: Any, base_url: str) -> None:
    context = browser.new_context(viewport=DESKTOP, service_workers="block")
    try:
        page = context.new_page()
        page.goto(f"{base_url}search.html?q=saturation", wait_until="load")
        page.wait_for_function("() => document.querySelectorAll('#search-results li').length > 0",
                               timeout=3 * TIMEOUT_MS)
    finally:
        context.close()


def test_theme_icons_are_inline_svg(phone_pages: Any) -> None:
    page = phone_pages(CHAPTERS["flc"])
    got = page.evaluate("() => ({i: document.querySelectorAll('i[class*=\"fa-\"]').length, "
                        "svg: [...document.querySelectorAll('svg.svg-inline--fa')].filter(s => "
                        "s.querySelector('path').getAttribute('d').length > 20).length, "
                        "scripts: [...document.scripts].map(s => s.src).filter(s => /fontawesome/.test(s))})")
    assert got["i"] == 0 and got["svg"] >= 5 and not got["scripts"], got


_ICON_GLYPHS_JS = r"""() => {
  // every private-use character a page draws in an icon font (an element's text or its ::before/::after), with the
  // face the browser takes for it: the Brands family, or the Free family's 900 (solid) or 400 (regular) weight
  const found = new Set();
  for (const e of document.querySelectorAll('body *')) {
    if (e instanceof SVGElement) continue;  // an SVG element's pseudo-elements are not drawn
    for (const pseudo of [null, '::before', '::after']) {
      const s = getComputedStyle(e, pseudo);
      if (!/Font Awesome/.test(s.fontFamily)) continue;
      const text = pseudo ? (s.content.startsWith('"') ? s.content.slice(1, -1) : '') : e.textContent;
      const face = /Brands/.test(s.fontFamily) ? 'fa-brands-400' : +s.fontWeight > 500 ? 'fa-solid-900'
        : 'fa-regular-400';
      for (const ch of text) {
        const c = ch.codePointAt(0);
        if (c >= 0xe000 && c <= 0xf8ff) found.add(face + ' ' + c);
      }
    }
  }
  return [...found];
}"""


@pytest.mark.parametrize("docname", PAGES)
def test_icon_fonts_are_small_and_hold_every_icon_a_page_draws(phone_pages: Any, html_dir: Path,
                                                                docname: str) -> None:
    from fontTools.ttLib import TTFont

    webfonts = html_dir / "_static" / "vendor" / "fontawesome" / "webfonts"
    page = phone_pages(docname)
    drawn = [line.split() for line in page.evaluate(_ICON_GLYPHS_JS)]
    assert drawn, f"{docname}: no icon drawn from a font (the menu and the admonitions' marks are)"
    cmaps = {}
    for face in {face for face, _ in drawn}:
        font = webfonts / f"{face}-book.woff"
        assert font.stat().st_size < 10_000, f"{font.name}: {font.stat().st_size} bytes"
        cmaps[face] = TTFont(font).getBestCmap()
    missing = [f"{face} U+{int(code):04X}" for face, code in drawn if int(code) not in cmaps[face]]
    assert not missing, f"{docname}: icons drawn with no glyph in the book's subset fonts: {missing}"
    loaded = page.evaluate("() => performance.getEntriesByType('resource').map(e => e.name)"
                           ".filter(n => /webfonts/.test(n))")
    assert all(name.split("?")[0].endswith("-book.woff") for name in loaded), loaded


# --- 9. print: the lab as its figure, one page, and where the live lab is -------------------------------------------


@ONE_EDITION
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_a_lab_prints_as_its_figure_on_one_page(browser: Any, base_url: str, lab: str) -> None:
    page = lab_page(browser, base_url, lab, viewport={"width": 794, "height": 1123})
    try:
        p = page.page
        p.evaluate("() => window.dispatchEvent(new Event('beforeprint'))")
        p.emulate_media(media="print")
        settle(p)
        got = p.evaluate(r"""() => {
          const r = document.querySelector('div.rov-lab'), shown = e => e && getComputedStyle(e).display !== 'none';
          const images = [...r.querySelectorAll('img.rov-lab-print-figure')];
          return {controls: shown(r.querySelector('.rov-lab-controls')),
                  sliders: [...r.querySelectorAll('input, select')].filter(e => e.getBoundingClientRect().height > 0)
                    .length,
                  canvases: [...r.querySelectorAll('canvas')].filter(e => e.getBoundingClientRect().height > 0).length,
                  images: images.filter(i => shown(i) && i.naturalWidth > 0 && i.getBoundingClientRect().width <=
                    r.getBoundingClientRect().width).length,
                  note: shown(r.querySelector('.rov-lab-print-note')) ? r.querySelector('.rov-lab-print-note')
                    .textContent : '',
                  breakInside: getComputedStyle(r).breakInside, height: r.getBoundingClientRect().height,
                  parts: ['.rov-lab-plots', '.rov-lab-readout'].map(s => [getComputedStyle(r.querySelector(s))
                    .breakInside, r.querySelector(s).getBoundingClientRect().height]),
                  readout: r.querySelector('.rov-lab-readout').innerText};
        }""")
        assert not got["controls"] and got["sliders"] == 0 and got["canvases"] == 0, got
        assert got["images"] == 3, got   # the figure's three panels (the sliding variable's is left out)
        assert "live lab" in got["note"] and CHAPTERS[lab] in got["note"], got["note"]
        values = p.evaluate("() => document.querySelector('div.rov-lab').rovLab.values()")
        shown = (f"{values['step']:g} m" if "step" in values else f"{values['disturbance']:g} N" if lab == "open_loop"
                 else f"{values['noise_std']:g} m")
        assert shown in got["note"] and values["vehicle"] in got["note"], got["note"]
        assert got["breakInside"] == "avoid", got
        # A4 at 96 px per inch less Chromium's default 1 cm margins: 1047 px of height. A lab taller than that
        # (the 2-DOF, robustness, real vehicle, sliding mode, comparison and MPC labs) may break only between its
        # figure and its readout, each of which fits a page.
        if lab not in ("two_dof", "robustness", "sliding_mode", "real_vehicle", "comparison", "mpc"):
            assert got["height"] <= 1047, f"{lab}: the printed lab is {got['height']:.0f} px high, more than a page"
        for rule, height in got["parts"]:
            assert rule == "avoid" and height <= 1047, (lab, got["parts"])
        p.evaluate("() => window.dispatchEvent(new Event('afterprint'))")
        assert p.evaluate("() => document.querySelectorAll('img.rov-lab-print-figure').length") == 0
    finally:
        page.close()


# --- 10. small things ---------------------------------------------------------------------------------------------


@ONE_EDITION
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_labels_are_read_as_math_not_underscores(labs: dict[str, Page], lab: str) -> None:
    texts = labs[lab].page.evaluate(f"""() => [...document.querySelectorAll(
      'div.rov-lab[data-lab={lab}] label, div.rov-lab[data-lab={lab}] button')].map(e => e.textContent)""")
    assert texts and not [t for t in texts if "_" in t], texts
    if lab in ("pid", "pole_placement", "two_dof"):
        subs = labs[lab].page.evaluate(f"() => document.querySelectorAll('div.rov-lab[data-lab={lab}] label sub')"
                                       ".length")
        assert subs >= 1


@ONE_EDITION
@pytest.mark.parametrize("lab", list(CHAPTERS))
def test_vehicle_select_shows_its_whole_text_on_a_desktop(labs: dict[str, Page], lab: str) -> None:
    got = labs[lab].page.evaluate(f"""() => {{
      const s = document.querySelector('div.rov-lab[data-lab={lab}] select[name=vehicle]');
      const ctx = document.createElement('canvas').getContext('2d'), style = getComputedStyle(s);
      ctx.font = `${{style.fontWeight}} ${{style.fontSize}} ${{style.fontFamily}}`;
      const widest = Math.max(...[...s.options].map(o => ctx.measureText(o.text).width));
      const note = document.getElementById(s.getAttribute('aria-describedby'));
      const box = note.getBoundingClientRect(), lab = s.closest('.rov-lab-fold').getBoundingClientRect();
      return {{widest, width: s.clientWidth, vehicle: s.value, note: note.textContent,
               inside: box.width > 0 && box.right <= lab.right + 1}};
    }}""")
    assert got["width"] >= got["widest"] + 20, got   # the text and the arrow
    v = rl.get_vehicle(got["vehicle"])   # the vehicle's mass and limits in a line under it, all in view
    assert f"m = {v.mass:.4g} kg" in got["note"] and f"speed \u2264 {v.speed_max:g} m/s" in got["note"], got
    assert got["inside"], got


def test_bibliography_labels_read_as_the_text_cites(browser: Any, base_url: str) -> None:
    context = browser.new_context(viewport=DESKTOP, service_workers="block")
    try:
        page = context.new_page()
        page.goto(f"{base_url}book/bibliography.html", wait_until="load")
        labels = page.evaluate("() => [...document.querySelectorAll('.bd-article .citation .label, "
                               ".bd-article [role=listitem] > .label, .bd-article dt.label')]"
                               ".map(e => e.textContent.trim())")
        cited = set()
        page.route("**/*.js*", lambda route: route.abort())  # the citations are in the HTML: no labs, no search
        for doc in [d for d in PAGES if d.startswith("notebooks/") or d.startswith("book/")]:
            page.goto(f"{base_url}{doc}.html", wait_until="domcontentloaded")
            cited |= set(page.evaluate("() => [...document.querySelectorAll('.bd-article a[href*=\"bibliography\"]')]"
                                       ".map(a => a.textContent.trim())"))
    finally:
        context.close()
    assert labels, "no bibliography labels found"
    for label in labels:
        inner = label.strip("[]")
        assert re.fullmatch(r".+, (\d{4}[a-z]?|n\.d\.)", inner), f"label {label!r} is not 'Author, year'"
    citations = " ".join(cited)
    missing = [label for label in labels if label.strip("[]").split(",")[0] not in citations]
    assert len(missing) < len(labels), f"no bibliography label matches a citation of the text: {labels} / {cited}"


@ONE_EDITION
def test_two_dof_draws_the_nominal_run_over_the_mismatch_and_the_reference_on_top(labs: dict[str, Page]) -> None:
    labels = labs["two_dof"].page.evaluate(
        "() => document.querySelector('div.rov-lab[data-lab=two_dof]').rovLab.charts.depth.series.map(s => s.label)")
    order = [label.split(", ")[-1] if "," in label else label for label in labels[1:]]
    # uPlot draws in series order: the previous run and a pinned run under both runs
    assert order == ["previous run", "pinned run", "mismatched plant", "nominal plant", "reference r"], labels


@ONE_EDITION
@pytest.mark.parametrize(("lab", "values"), [
    ("flc", {"lam": 0.8, "step": 15.0, "vehicle": "NEROV"}),
    ("pid", {"kp": 0.0, "ki": 12.0, "kd": 0.0, "lam": 0.05}),
    ("pid", {"kp": 60.0, "ki": 0.0, "kd": 0.0, "lam": 0.05}),
    ("two_dof", {"thrust_margin": 0.0, "speed_margin": 0.15, "lam": 2.5, "step": 3.0, "vehicle": "RRC"}),
])
def test_readouts_write_a_true_minus_sign(labs: dict[str, Page], lab: str, values: dict) -> None:
    root = labs[lab].page.locator(f"div.rov-lab[data-lab={lab}]")
    root.evaluate("(r, v) => r.rovLab.set(v)", values)
    text = root.locator(".rov-lab-main").inner_text() + " ".join(
        root.evaluate("r => [...r.querySelectorAll('[role=img]')].map(e => e.getAttribute('aria-label'))"))
    assert not re.search(r"(^|[\s(=])-\d", text), re.findall(r".{20}(?:^|[\s(=])-\d.{10}", text)


def test_math_is_typeset_at_build_time(browser: Any, base_url: str) -> None:
    """No page loads a math engine; the formulas are in the HTML with their MathML for screen readers."""
    context = browser.new_context(viewport=DESKTOP, service_workers="block", java_script_enabled=False)
    try:
        page = context.new_page()
        page.goto(f"{base_url}{CHAPTERS['flc']}.html", wait_until="load")
        got = page.evaluate("() => ({containers: document.querySelectorAll('mjx-container').length, "
                            "mathml: document.querySelectorAll('mjx-assistive-mml math').length, "
                            "tex: [...document.querySelectorAll('.math')].filter(e => /\\\\\\(|\\\\\\[/.test("
                            "e.textContent)).length, "
                            "scripts: [...document.scripts].map(s => s.src).filter(s => /mathjax/i.test(s))})")
    finally:
        context.close()
    assert got["containers"] > 10 and got["mathml"] == got["containers"] and got["tex"] == 0, got
    assert not got["scripts"], got
