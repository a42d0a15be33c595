"""Audit one page of the built book for every reader: axe-core (WCAG 2.1 AA) in light and dark mode, a 390 px phone,
and print.

``audit_page`` loads a page offline (every request off 127.0.0.1 is refused, as in visit.py), in the colour mode and
window asked for, injects the pinned axe-core (``node_modules/axe-core``, package.json) and returns what it found:
the axe violations, each node marked as in the book's own content (``article``) or in the theme's frame; inline
formulas cut off by an ancestor that hides overflow; wide tables and whether a keyboard can scroll them; and, in print
media, code lines that do not wrap, toggle bars that would print and code boxes that may split.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from .visit import SCROLLERS_MARKED, TIMEOUT_MS, _is_local

PHONE = {"width": 390, "height": 844}
DESKTOP = {"width": 1280, "height": 900}
AXE_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]

_AXE_JS = r"""
async (tags) => {
  const result = await axe.run(document, {runOnly: {type: 'tag', values: tags}, resultTypes: ['violations']});
  return result.violations.map(v => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map(n => {
      let element = null;
      try { element = document.querySelector(n.target[0]); } catch (e) { element = null; }
      return {target: n.target.join(' '), summary: (n.failureSummary || '').slice(0, 300),
              content: !!(element && element.closest('article.bd-article, .bd-article'))};
    }),
  }));
}
"""

_CLIPPED_MATH_JS = r"""
() => {
  const article = document.querySelector('article.bd-article, .bd-article') || document.body;
  const clipped = [];
  for (const math of article.querySelectorAll('mjx-container:not([display="true"])')) {
    const box = math.getBoundingClientRect();
    if (box.width === 0) continue;
    for (let e = math.parentElement; e && e !== document.body; e = e.parentElement) {
      const style = getComputedStyle(e);
      if (style.overflowX === 'visible') continue;
      const edge = e.getBoundingClientRect();
      const lost = Math.round(box.right - edge.right);
      const scrolls = (style.overflowX === 'auto' || style.overflowX === 'scroll');
      if (lost > 1 && !scrolls) {
        clipped.push({tex: math.textContent.trim().slice(0, 60), lost: lost, by: e.tagName.toLowerCase() + '.' +
                      (typeof e.className === 'string' ? e.className.split(' ')[0] : '')});
      }
      break;
    }
  }
  return clipped;
}
"""

_TABLES_JS = r"""
() => {
  const article = document.querySelector('article.bd-article, .bd-article') || document.body;
  const column = article.getBoundingClientRect();
  return [...article.querySelectorAll('table')].map(t => {
    let region = null;
    for (let e = t; e && e !== article; e = e.parentElement) {
      const s = getComputedStyle(e);
      if ((s.overflowX === 'auto' || s.overflowX === 'scroll') && e.scrollWidth > e.clientWidth + 1) { region = e; break; }
    }
    const box = t.getBoundingClientRect();
    return {
      caption: (t.caption ? t.caption.textContent : t.textContent).trim().slice(0, 50),
      width: Math.round(t.scrollWidth), column: Math.round(column.width),
      overflows: !region && box.right > column.right + 1,
      scrolls: !!region,
      focusable: !!region && region.tabIndex >= 0,
      labelled: !!region && !!(region.getAttribute('aria-label') || region.getAttribute('aria-labelledby')),
    };
  });
}
"""

_PRINT_JS = r"""
() => {
  const article = document.querySelector('article.bd-article, .bd-article') || document.body;
  const visible = e => { const s = getComputedStyle(e); const r = e.getBoundingClientRect();
                         return s.display !== 'none' && s.visibility !== 'hidden' && r.height > 0; };
  const uncut = [...article.querySelectorAll('div.highlight pre, .cell_output pre')]
    .filter(p => visible(p) && p.scrollWidth > p.clientWidth + 2)
    .map(p => p.textContent.trim().slice(0, 50));
  const toggles = [...article.querySelectorAll('details.hide summary, .toggle-details, button.toggle-button')]
    .filter(visible).map(e => e.textContent.trim().slice(0, 40));
  const splittable = [...article.querySelectorAll('div.cell, .admonition, figure, table')]
    .filter(e => visible(e) && !['avoid', 'avoid-page'].includes(getComputedStyle(e).breakInside))
    .map(e => e.tagName.toLowerCase() + '.' + (typeof e.className === 'string' ? e.className.split(' ')[0] : ''));
  return {uncut: uncut, toggles: toggles, splittable: splittable};
}
"""


@dataclasses.dataclass
class Audit:
    """What one load of a page showed, in one mode and window."""

    docname: str
    mode: str
    viewport: dict[str, int]
    violations: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    clipped_math: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    tables: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    page_width: int = 0
    printed: dict[str, Any] = dataclasses.field(default_factory=dict)


def axe_source(book_dir: Path) -> str | None:
    """The pinned axe-core (``npm ci`` installs it from package-lock.json), or None when it is not installed."""
    path = book_dir / "node_modules" / "axe-core" / "axe.min.js"
    return path.read_text(encoding="utf-8") if path.is_file() else None


def audit_page(browser: Any, base_url: str, docname: str, axe: str, *, mode: str = "light",
               viewport: dict[str, int] = DESKTOP, printing: bool = False) -> Audit:
    """Load ``docname`` in ``mode`` ("light" or "dark") at ``viewport`` and audit it (see the module docstring)."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout  # imported here: conftest skips without it

    record = Audit(docname=docname, mode=mode, viewport=viewport)
    context = browser.new_context(viewport=viewport, service_workers="block", color_scheme=mode)
    context.set_default_timeout(TIMEOUT_MS)
    context.route("**/*", lambda r: r.continue_() if _is_local(r.request.url) else r.abort("blockedbyclient"))
    context.add_init_script(f"try {{ localStorage.setItem('mode', '{mode}'); }} catch (e) {{}}")
    page = context.new_page()
    try:
        page.goto(f"{base_url}{docname}.html", wait_until="load")
        try:
            page.wait_for_load_state("networkidle")
        except PlaywrightTimeout:  # a heuristic: on a loaded machine the widget manager may still be fetching
            pass
        page.evaluate("async () => { if (window.MathJax && MathJax.startup && MathJax.startup.promise)"
                      " await MathJax.startup.promise; await document.fonts.ready; }")
        page.wait_for_function(SCROLLERS_MARKED)
        if printing:
            page.emulate_media(media="print")
            record.printed = page.evaluate(_PRINT_JS)
            return record
        page.add_script_tag(content=axe)
        record.violations = page.evaluate(_AXE_JS, AXE_TAGS)
        record.clipped_math = page.evaluate(_CLIPPED_MATH_JS)
        record.tables = page.evaluate(_TABLES_JS)
        record.page_width = page.evaluate("() => document.documentElement.scrollWidth")
    finally:
        context.close()
    return record
