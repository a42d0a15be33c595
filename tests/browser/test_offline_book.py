"""The built book in headless Chromium, offline: every page of ``_toc.yml`` is checked as a reader would see it.

Run by ``make test`` (after building the book if it is missing or stale) and by ``make test-browser``; outside make
they skip with a reason when the book is not built (see conftest.py). Screenshots: ``_build/screenshots/``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml

from .conftest import BOOK_DIR
from .visit import Visit

# Console errors that come from the toolchain, not from the book, each with its cause: (pattern, cause). Empty: the
# three seen so far are fixed at their source instead: sphinx-thebe's doubled inline script ("THEBE_JS_URL has
# already been declared", deduplicated by book/_ext/offline_assets.py), the theme's "invalid theme mode" (html_context
# default_mode in _config.yml) and the widgets' MathJax 2 call "reading 'Queue'" (book/_ext/widgets-offline.js).
TOOLCHAIN_CONSOLE_ERRORS: list[tuple[str, str]] = []


def toc_pages(toc: Path) -> list[str]:
    """Every file entry of a Jupyter Book ``_toc.yml`` (root, parts, chapters, sections), in reading order."""

    def walk(node: Any) -> Iterator[str]:
        if isinstance(node, dict):
            if "file" in node:
                yield str(node["file"]).removesuffix(".md").removesuffix(".ipynb")
            for key in ("parts", "chapters", "sections"):
                yield from walk(node.get(key, []))
        elif isinstance(node, list):
            for item in node:
                yield from walk(item)

    data = yaml.safe_load(toc.read_text(encoding="utf-8"))
    return [str(data["root"]).removesuffix(".md").removesuffix(".ipynb"), *walk(data)]


PAGES = toc_pages(BOOK_DIR / "_toc.yml")
_PLACEHOLDER_ALT = re.compile(r"(\.(png|jpe?g|svg|gif|webp)$)|^(image|figure|plot|output|img)$|^<", re.IGNORECASE)


def test_toc_lists_pages() -> None:
    assert len(PAGES) == len(set(PAGES)) >= 2, PAGES


@pytest.fixture(params=PAGES)
def page(request: pytest.FixtureRequest, visit: Callable[[str], Visit]) -> Visit:
    return visit(request.param)


def test_page_loads(page: Visit) -> None:
    assert page.status == 200, f"{page.url} answered {page.status}"
    assert not page.failed, f"requests that failed on {page.docname}: {page.failed}"


def test_only_local_requests(page: Visit) -> None:
    assert not page.external, f"{page.docname} requested other hosts than 127.0.0.1 (blocked): {page.external}"


def test_no_console_errors(page: Visit) -> None:
    from_book = [e for e in page.console_errors
                 if not any(re.search(pattern, e) for pattern, _ in TOOLCHAIN_CONSOLE_ERRORS)]
    assert not from_book, f"console errors on {page.docname}: {from_book}"


def test_math_typeset(page: Visit) -> None:
    math = page.math
    if not (math["elements"] or math["raw"] or math["containers"]):
        return  # nothing to typeset on this page
    assert math["containers"] > 0, f"MathJax typeset nothing on {page.docname}"
    assert not math["untypeset"], f"math left as TeX on {page.docname}: {math['untypeset'][:5]}"
    assert not math["raw"], f"raw TeX delimiters visible on {page.docname}: {math['raw'][:5]}"
    assert not math["errors"], f"MathJax errors on {page.docname}: {math['errors'][:5]}"


def test_images_load(page: Visit) -> None:
    broken = [i["src"] for i in page.images if not i["loaded"]]
    assert not broken, f"images that did not load on {page.docname}: {broken}"


def test_images_have_alt_text(page: Visit) -> None:
    """Figures (alt from cell metadata ``mystnb.image.alt``).

    Images drawn by a widget snapshot are not checked: ipywidgets' ``Image`` has no alt attribute to set.
    """
    content = [i for i in page.images if i["content"] and not i["widget"]]
    missing = [i["src"] for i in content
               if not i["alt"] or len(i["alt"].split()) < 3 or _PLACEHOLDER_ALT.search(i["alt"].strip())]
    assert not missing, (f"figures on {page.docname} without alt text that says what they show (set cell metadata "
                         f"mystnb.image.alt): {missing}")


def test_figures_readable(page: Visit) -> None:
    """A figure scaled to less than half its pixel width is unreadable at the book's dpi."""
    shrunk = [i["src"] for i in page.images if i["content"] and i["loaded"] and i["width"] > 0
              and i["width"] < 0.5 * i["natural_width"]]
    assert not shrunk, f"figures shrunk below half their size on {page.docname}: {shrunk}"


def test_no_horizontal_overflow(page: Visit) -> None:
    layout = page.layout
    assert layout["page_width"] <= layout["viewport"], (
        f"{page.docname} is {layout['page_width']} px wide in a {layout['viewport']} px window")
    assert not layout["wide"], f"content wider than the text column on {page.docname}: {layout['wide']}"
    assert not layout["scrolled"], (
        f"equations cut off at the column's edge (they scroll sideways) on {page.docname}: "
        f"{layout['scrolled']}")


def test_widgets_render(page: Visit) -> None:
    widgets = page.widgets
    if not widgets["views"]:
        return  # no widget snapshots on this page
    assert widgets["rendered"] == widgets["views"], (
        f"{widgets['views'] - widgets['rendered']} of {widgets['views']} widget snapshots blank on {page.docname}")
    assert not widgets["errors"], f"widget errors on {page.docname}: {widgets['errors']}"


def test_screenshot_saved(page: Visit) -> None:
    assert page.screenshot is not None and page.screenshot.stat().st_size > 0


def test_no_thebe_configuration(html_dir: Path) -> None:
    """The launch buttons offer no thebe, so no page carries sphinx-thebe's configuration (whose default names an
    unrelated example repository) or its inline script."""
    pages = sorted(html_dir.rglob("*.html"))
    assert pages
    leftovers = [str(p.relative_to(html_dir)) for p in pages
                 if any(mark in p.read_text(encoding="utf-8")
                        for mark in ("THEBE_JS_URL", "x-thebe-config", "binder-examples"))]
    assert not leftovers, f"pages with sphinx-thebe's configuration: {leftovers[:5]}"
