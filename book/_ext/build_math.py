"""Typeset the book's math at build time, so that no math engine ships to the reader.

Sphinx writes each formula as TeX for MathJax to typeset in the browser: ``<span class="math ...">\\(...\\)</span>``
inline, ``<div class="math ...">\\[...\\]</div>`` (or an ``amsmath`` environment) on its own line. This extension
hands every formula of a page to MathJax 3 in Node (``book/_ext/typeset_math.cjs``, on the ``mathjax-full`` package
pinned in ``package.json``), puts the CommonHTML it returns in place of the TeX, adds the page's small style sheet
(only the characters it uses; the fonts are the vendored ``_static/mathjax/output/chtml/fonts/woff-v2``) and takes
the MathJax script and its configuration off the page. Each formula keeps MathJax's hidden MathML copy
(``mjx-assistive-mml``), which screen readers read, as in the browser. A formula MathJax cannot read is a build
warning (an error with ``-W``).

Without Node or ``node_modules/mathjax-full`` (npm not installed) the pages keep the browser's MathJax, and the build
says so in one line. The PDF builder is not concerned (LaTeX typesets its own math).
"""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = Path(__file__).with_name("typeset_math.cjs")
FONTS = "_static/mathjax/output/chtml/fonts/woff-v2"
_CLASS = r'class="(?=[^"]*\bmath notranslate nohighlight\b)[^"]*"'
_INLINE = re.compile(r"(<span " + _CLASS + r"[^>]*>)\\\((.*?)\\\)(</span>)", re.DOTALL)
_DISPLAY = re.compile(r"(<div " + _CLASS + r"[^>]*>)(.*?)(</div>)", re.DOTALL)
_HTML_OUTPUT = re.compile(r'<div class="output text_html">')
_DIV_TAG = re.compile(r"<div\b|</div>")
_OUTPUT_TEX = re.compile(r"\$\$(.+?)\$\$|\\\((.+?)\\\)", re.DOTALL)
_DISPLAY_TEX = re.compile(r"\\\[(.*?)\\\]|(\\begin\{(\w+\*?)\}.*?\\end\{\3\})", re.DOTALL)


class Typesetter:
    """One Node process running typeset_math.cjs for the whole build."""

    def __init__(self) -> None:
        self.process = subprocess.Popen(["node", str(SCRIPT)], cwd=ROOT, stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, text=True, encoding="utf-8")

    def ask(self, **request: Any) -> dict[str, Any]:
        assert self.process.stdin is not None and self.process.stdout is not None
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError("build_math: the Node typesetter stopped")
        return json.loads(line)

    def close(self) -> None:
        if self.process.stdin is not None:
            self.process.stdin.close()
        self.process.wait(timeout=30)


def available(app: Sphinx) -> bool:
    """True when Node and the pinned mathjax-full package are installed."""
    return shutil.which("node") is not None and (ROOT / "node_modules" / "mathjax-full" / "js").is_dir()


def _html_outputs(body: str) -> list[tuple[int, int]]:
    """The spans of ``body`` inside notebook HTML outputs (``<div class="output text_html">`` to its ``</div>``)."""
    spans = []
    for start in _HTML_OUTPUT.finditer(body):
        depth, position = 1, start.end()
        for tag in _DIV_TAG.finditer(body, start.end()):
            depth += -1 if tag.group(0).startswith("</") else 1
            position = tag.start()
            if depth == 0:
                break
        spans.append((start.end(), position))
    return spans


def typeset_body(body: str, typeset: Any, where: str) -> tuple[str, int]:
    """Replace each formula's TeX in ``body`` by ``typeset(tex, display)``; returns the body and the count.

    Formulas are Sphinx's math spans and divs, and ``$$...$$`` or ``\\(...\\)`` in the notebooks' HTML outputs
    (python-control's transfer functions), which the browser's MathJax typeset there as Jupyter does.
    """
    count = 0

    def one(tex: str, display: bool) -> str:
        nonlocal count
        count += 1
        return typeset(html.unescape(tex), display, where)

    pieces, last = [], 0
    for start, end in _html_outputs(body):
        pieces.append(body[last:start])
        pieces.append(_OUTPUT_TEX.sub(lambda m: one(m.group(1) if m.group(1) is not None else m.group(2),
                                                  m.group(1) is not None), body[start:end]))
        last = end
    body = "".join(pieces) + body[last:]
    body = _INLINE.sub(lambda m: m.group(1) + one(m.group(2), False) + m.group(3), body)

    def display(m: re.Match[str]) -> str:
        inner = _DISPLAY_TEX.sub(lambda t: one(t.group(1) if t.group(1) is not None else t.group(2), True),
                                 m.group(2))
        return m.group(1) + inner + m.group(3)

    return _DISPLAY.sub(display, body), count


def _typesetter(state: Typesetter) -> Any:
    def typeset(tex: str, display: bool, where: str) -> str:
        answer = state.ask(tex=tex, display=display)
        if "error" in answer:
            logger.warning(f"build_math: {answer['error']} in {tex[:80]!r}", location=where)
            return html.escape(tex)
        return answer["html"]

    return typeset


def typeset_page(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any], doctree: Any) -> None:
    """Typeset the page's formulas, add their style sheet, drop the MathJax script."""
    state = getattr(app, "_build_math", None)
    if state is None or not isinstance(context.get("body"), str):
        return
    state.ask(page=context["pathto"](FONTS, 1))
    body, count = typeset_body(context["body"], _typesetter(state), pagename)
    context["body"] = body
    if count:
        css = state.ask(css=True)["css"]
        context["metatags"] = context.get("metatags", "") + f'\n<style id="MJX-CHTML-styles">{css}</style>\n'
    scripts = context.get("script_files")
    if isinstance(scripts, list):
        mathjax = app.config.mathjax_path
        scripts[:] = [s for s in scripts if not (
            str(getattr(s, "filename", s) or "").endswith(mathjax)
            or (getattr(s, "attributes", {}).get("body") or "").startswith("window.MathJax"))]


def typeset_frames(app: Sphinx, exception: Exception | None) -> None:
    """Typeset the formulas left in the written pages: those of section titles in the theme's frame (the page's
    table of contents, the navigation), which the templates add around the body, and those of pages that this
    build did not rewrite."""
    state = getattr(app, "_build_math", None)
    if exception is not None or state is None:
        return
    out = Path(app.builder.outdir)
    for page in out.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        if "\\(" not in text and "\\[" not in text and "$$" not in text:
            continue
        state.ask(page=os.path.relpath(out / FONTS, page.parent).replace(os.sep, "/"))
        new, count = typeset_body(text, _typesetter(state), str(page.relative_to(out)))
        if count:
            css = state.ask(css=True)["css"]
            new = new.replace("</head>", f'<style id="MJX-CHTML-frame-styles">{css}</style>\n</head>', 1)
            page.write_text(new, encoding="utf-8")


def start(app: Sphinx) -> None:
    if app.builder.format != "html":
        return
    if not available(app):
        logger.info("build_math: Node or node_modules/mathjax-full is missing (npm not installed?); the pages "
                    "typeset their math in the browser with MathJax")
        return
    app._build_math = Typesetter()  # type: ignore[attr-defined]


def stop(app: Sphinx, exception: Exception | None) -> None:
    state = getattr(app, "_build_math", None)
    if state is not None:
        state.close()
        app._build_math = None  # type: ignore[attr-defined]


def setup(app: Sphinx) -> dict[str, Any]:
    """Start the typesetter with the builder, typeset each page after Sphinx added MathJax (priority 500)."""
    app.connect("builder-inited", start)
    app.connect("html-page-context", typeset_page, priority=850)
    app.connect("build-finished", typeset_frames, priority=400)
    app.connect("build-finished", stop)
    return {"parallel_read_safe": True, "parallel_write_safe": False}
