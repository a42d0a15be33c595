"""Visit one page of the built book in headless Chromium and record what a reader would see.

A visit blocks every request that does not go to 127.0.0.1 (the book must work offline) and records it, waits for
MathJax and the widget manager, measures math, images, widgets and layout, and takes a full-page screenshot. The
static labs have their own tests (test_labs.py).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

VIEWPORT = {"width": 1280, "height": 900}
TIMEOUT_MS = 20_000
# rov-book.js marks the boxes that scroll sideways one section at a time after each font, resize or lab change; then
# <html data-rov-scrollers="marked">
SCROLLERS_MARKED = "() => document.documentElement.dataset.rovScrollers === 'marked'"

_MATH_JS = r"""
() => {
  const math = [...document.querySelectorAll('.math')];
  const raw = [];
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  while (walker.nextNode()) {
    const node = walker.currentNode;
    if (node.parentElement.closest('pre, code, script, style, textarea, mjx-container, .highlight')) continue;
    if (/\\\(|\\\[|\$\$/.test(node.textContent)) raw.push(node.textContent.trim().slice(0, 100));
  }
  return {
    elements: math.length,
    containers: document.querySelectorAll('mjx-container').length,
    untypeset: math.filter(e => !e.querySelector('mjx-container')).map(e => e.textContent.trim().slice(0, 100)),
    raw: raw,
    errors: [...document.querySelectorAll('mjx-merror')].map(e => e.textContent.slice(0, 100)),
  };
}
"""

_IMAGES_JS = r"""
async () => {
  const images = [...document.images];
  images.forEach(i => { if (i.loading === 'lazy') i.loading = 'eager'; });
  await Promise.all(images.map(i => i.complete ? null : new Promise(done => {
    i.addEventListener('load', done); i.addEventListener('error', done); setTimeout(done, 10000);
  })));
  return images.map(i => ({
    src: (i.getAttribute('src') || '(no src)').slice(0, 120),
    loaded: i.complete && i.naturalWidth > 0,
    alt: i.getAttribute('alt'),
    content: !!i.closest('article, .bd-article'),
    widget: !!i.closest('.jupyter-widgets'),
    width: i.getBoundingClientRect().width,
    natural_width: i.naturalWidth,
  }));
}
"""

_WIDGETS_JS = r"""
() => {
  const views = [...document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]')];
  return {
    views: views.length,
    rendered: views.filter(s => s.parentElement.querySelector('.jupyter-widgets, .widget-container')).length,
    errors: [...document.querySelectorAll('.jupyter-widgets-error-widget, .widget-error')]
      .map(e => e.textContent.trim().slice(0, 100)),
  };
}
"""

_LAYOUT_JS = r"""
() => {
  const article = document.querySelector('article, .bd-article') || document.body;
  const limit = article.getBoundingClientRect().right + 1;
  // an element inside a box that scrolls sideways within the column (a wide table's region) is reachable there
  const scrolledInside = e => {
    for (let p = e.parentElement; p && p !== article; p = p.parentElement) {
      if (['auto', 'scroll'].includes(getComputedStyle(p).overflowX)) return p.getBoundingClientRect().right <= limit;
    }
    return false;
  };
  const wide = [...article.querySelectorAll('table, img, mjx-container, .cell_output, .output')]
    .filter(e => e.getBoundingClientRect().right > limit && e.getBoundingClientRect().width > 0 &&
            !scrolledInside(e))
    .map(e => e.tagName.toLowerCase() + (typeof e.className === 'string' && e.className
                ? '.' + e.className.split(' ')[0] : ''));
  // Wide tables scroll inside the column by design (rov-book.css); an equation that scrolls is cut off.
  const scrolled = [...article.querySelectorAll('div.math, mjx-container[display="true"]')]
    .filter(e => e.scrollWidth > e.clientWidth + 4 && getComputedStyle(e).overflowX !== 'visible')
    .map(e => e.tagName.toLowerCase() + ': ' + e.textContent.trim().slice(0, 40));
  return {page_width: document.documentElement.scrollWidth, viewport: window.innerWidth, wide: wide,
          scrolled: scrolled};
}
"""


@dataclasses.dataclass
class Visit:
    """What one page showed: the record the tests assert on."""

    docname: str
    url: str
    status: int | None = None
    external: list[str] = dataclasses.field(default_factory=list)
    failed: list[str] = dataclasses.field(default_factory=list)
    console_errors: list[str] = dataclasses.field(default_factory=list)
    math: dict[str, Any] = dataclasses.field(default_factory=dict)
    images: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    widgets: dict[str, Any] = dataclasses.field(default_factory=dict)
    layout: dict[str, Any] = dataclasses.field(default_factory=dict)
    screenshot: Path | None = None


def _is_local(url: str) -> bool:
    parts = urlsplit(url)
    return parts.scheme in ("data", "blob", "about") or parts.hostname == "127.0.0.1"


def _network_quiet(page: Any) -> None:
    """Wait for 500 ms without requests, for at most 10 s: on a loaded machine Chromium may not report network idle
    at all although every request has finished; the checks that follow wait for what they need themselves."""
    try:
        page.wait_for_load_state("networkidle", timeout=10_000)
    except Exception:  # noqa: BLE001 - playwright's TimeoutError; failed requests are recorded separately
        pass


def visit_page(browser: Any, base_url: str, docname: str, screenshots: Path) -> Visit:
    """Load ``docname`` (a ``_toc.yml`` file entry) and record everything the tests check."""
    record = Visit(docname=docname, url=f"{base_url}{docname}.html")
    context = browser.new_context(viewport=VIEWPORT, service_workers="block")
    context.set_default_timeout(TIMEOUT_MS)

    def route(r: Any) -> None:
        if _is_local(r.request.url):
            r.continue_()
        else:
            record.external.append(r.request.url)
            r.abort("blockedbyclient")

    context.route("**/*", route)
    page = context.new_page()
    page.on("console", lambda m: record.console_errors.append(f"{m.text} [at {m.location.get('url', '?')}]")
            if m.type == "error" else None)
    page.on("pageerror", lambda e: record.console_errors.append(f"uncaught: {e}"))
    page.on("response", lambda r: record.failed.append(f"{r.status} {r.url}") if r.status >= 400 else None)
    page.on("requestfailed", lambda r: record.failed.append(f"{r.failure} {r.url}") if _is_local(r.url) else None)
    try:
        response = page.goto(record.url, wait_until="load")
        record.status = response.status if response is not None else None
        _network_quiet(page)
        page.evaluate("async () => { if (window.MathJax && MathJax.startup && MathJax.startup.promise)"
                      " await MathJax.startup.promise; await document.fonts.ready; }")
        record.widgets = page.evaluate(_WIDGETS_JS)
        if record.widgets["views"]:
            try:
                page.wait_for_function(f"() => ({_WIDGETS_JS})().rendered === {record.widgets['views']}")
            except Exception:  # noqa: BLE001 - recorded below: the test reports the unrendered views
                pass
            record.widgets = page.evaluate(_WIDGETS_JS)
        record.math = page.evaluate(_MATH_JS)
        record.images = page.evaluate(_IMAGES_JS)
        record.layout = page.evaluate(_LAYOUT_JS)
        _network_quiet(page)
        record.screenshot = screenshots / (docname.replace("/", "__") + ".png")
        # a long page (the API reference) takes seconds to paint whole on a busy machine
        page.screenshot(path=str(record.screenshot), full_page=True, animations="disabled", timeout=120_000)
    finally:
        context.close()
    return record

