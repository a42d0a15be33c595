"""Every reader: axe-core (WCAG 2.1 AA, pinned in package.json) on every page in light and dark mode, a 390x844 phone,
and print media (see audit.py).

The book's own content (``article.bd-article``) must have no axe violation at all. The theme's frame around it (header,
sidebars, buttons) has findings that are not the book's to fix; they are allowed here by rule id, each with its cause,
and listed in the README's accessibility note. A new rule failing in the frame, or any rule in the content, fails.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest

from .audit import DESKTOP, PHONE, Audit, audit_page, axe_source
from .conftest import BOOK_DIR, unavailable
from .test_offline_book import PAGES

# The colours and the print style sheet are the same in both editions (conftest.ONE_EDITION); the content differs,
# so the light-mode and phone audits run on each.
ONE_EDITION = pytest.mark.one_edition

# The theme's own findings (sphinx-book-theme 1.3.0 on pydata-sphinx-theme), outside the book's content: rule id ->
# cause. Measured with axe-core 4.14.1 on every page: see the README's accessibility note for the counts.
THEME_KNOWN: dict[str, str] = {
    "label-content-name-mismatch": "the two search buttons (header and sidebar) are named 'Search' but show 'Search "
                                   "Ctrl + K', and the colour-mode button's name is not its visible text "
                                   "(pydata-sphinx-theme): 3 nodes a page on a desktop, 1 on a phone",
}


@pytest.fixture(scope="session")
def axe() -> str:
    source = axe_source(BOOK_DIR)
    if source is None:
        unavailable("accessibility tests: axe-core is not installed (node_modules/axe-core); `make book` runs "
                    "npm ci, which installs it from package-lock.json")
    return source


@pytest.fixture(scope="session")
def audit(browser: Any, base_url: str, axe: str) -> Callable[..., Audit]:
    cache: dict[tuple, Audit] = {}

    def get(docname: str, mode: str = "light", viewport: dict[str, int] = DESKTOP, printing: bool = False) -> Audit:
        key = (docname, mode, viewport["width"], printing)
        if key not in cache:
            cache[key] = audit_page(browser, base_url, docname, axe, mode=mode, viewport=viewport, printing=printing)
        return cache[key]

    return get


def _describe(violations: list[dict[str, Any]], content: bool) -> list[str]:
    return [f"{v['id']} at {n['target'][:90]}: {n['summary'][:200]}" for v in violations for n in v["nodes"]
            if n["content"] == content]


@pytest.mark.parametrize("mode", ["light", pytest.param("dark", marks=ONE_EDITION)])
@pytest.mark.parametrize("docname", PAGES)
def test_axe_content_has_no_violations(audit: Callable[..., Audit], docname: str, mode: str) -> None:
    found = _describe(audit(docname, mode).violations, content=True)
    assert not found, f"axe violations in the content of {docname} ({mode} mode): {found}"


@pytest.mark.parametrize("mode", ["light", pytest.param("dark", marks=ONE_EDITION)])
@pytest.mark.parametrize("docname", PAGES)
def test_axe_theme_findings_are_the_known_ones(audit: Callable[..., Audit], docname: str, mode: str) -> None:
    found = [v for v in audit(docname, mode).violations if any(not n["content"] for n in v["nodes"])]
    unknown = [line for line in _describe(found, content=False) if line.split()[0] not in THEME_KNOWN]
    assert not unknown, f"new axe violations in the theme's frame of {docname} ({mode} mode): {unknown}"


@pytest.mark.parametrize("docname", PAGES)
def test_phone_content_has_no_violations(audit: Callable[..., Audit], docname: str) -> None:
    found = _describe(audit(docname, viewport=PHONE).violations, content=True)
    assert not found, f"axe violations in the content of {docname} on a 390 px phone: {found}"


@pytest.mark.parametrize("docname", PAGES)
def test_phone_no_clipped_inline_math(audit: Callable[..., Audit], docname: str) -> None:
    """On a 390x844 phone no inline formula is cut off: it fits, or its box scrolls sideways."""
    clipped = audit(docname, viewport=PHONE).clipped_math
    assert not clipped, f"inline formulas cut off on a phone on {docname}: {clipped}"


@pytest.mark.parametrize("docname", PAGES)
def test_phone_page_fits(audit: Callable[..., Audit], docname: str) -> None:
    result = audit(docname, viewport=PHONE)
    assert result.page_width <= PHONE["width"], f"{docname} is {result.page_width} px wide on a 390 px phone"


@pytest.mark.parametrize("viewport", [DESKTOP, PHONE], ids=["desktop", "phone"])
@pytest.mark.parametrize("docname", PAGES)
def test_wide_tables_scroll_by_keyboard(audit: Callable[..., Audit], docname: str, viewport: dict[str, int]) -> None:
    """A table wider than the text column scrolls inside a named region that a keyboard can focus."""
    tables = audit(docname, viewport=viewport).tables
    overflowing = [t["caption"] for t in tables if t["overflows"]]
    unreachable = [t["caption"] for t in tables if t["scrolls"] and not (t["focusable"] and t["labelled"])]
    assert not overflowing, f"tables running out of the column on {docname}: {overflowing}"
    assert not unreachable, f"scrolling tables a keyboard cannot reach on {docname}: {unreachable}"


@ONE_EDITION
@pytest.mark.parametrize("docname", PAGES)
def test_print_wraps_code_and_drops_toggles(audit: Callable[..., Audit], docname: str) -> None:
    printed = audit(docname, printing=True).printed
    assert not printed["uncut"], f"code lines cut at the edge in print on {docname}: {printed['uncut'][:5]}"
    assert not printed["toggles"], f"'Show code cell' bars that would print on {docname}: {printed['toggles'][:5]}"
    assert not printed["splittable"], f"boxes that may split across pages on {docname}: {printed['splittable'][:5]}"
