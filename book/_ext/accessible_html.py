"""Two fixes to the HTML that the toolchain writes, for screen readers (axe-core, tests/browser/test_accessibility.py),
and the book's script for the fixes a browser must make (``static/rov-book.js``, deferred: it never holds up the text).

- myst-nb's folded cells (``hide-cell`` tags) open with ``<summary aria-label="Toggle hidden content">`` around the
  visible text "Show code cell content": a spoken name that differs from the visible one (axe:
  ``label-content-name-mismatch``; speech users say what they see). The aria-label is dropped, so the name is the
  visible text.
- docutils marks each bibliography entry ``role="doc-biblioentry"``, deprecated in DPUB-ARIA 1.1, inside a
  ``role="list"`` that then has no list items (axe: ``aria-deprecated-role``, ``aria-required-children``). The
  entries become ``role="listitem"``.
"""

from __future__ import annotations

from typing import Any

from sphinx.application import Sphinx

REWRITES = (
    ('<summary aria-label="Toggle hidden content">', "<summary>"),
    ('role="doc-biblioentry"', 'role="listitem"'),
)


def rewrite_body(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any], doctree: Any) -> None:
    body = context.get("body")
    if isinstance(body, str):
        for old, new in REWRITES:
            body = body.replace(old, new)
        context["body"] = body


def setup(app: Sphinx) -> dict[str, Any]:
    # the fixes that need the browser (marking scrolling boxes, naming widgets) run once the page is parsed
    app.add_js_file("rov-book.js", defer="defer")
    app.connect("html-page-context", rewrite_body)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
