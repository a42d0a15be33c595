"""The interactive labs on paper: in the PDF each lab is a static figure of its default setting, and says where the
live one is.

A lab cell's output is a widget view (``application/vnd.jupyter.widget-view+json``), which only a browser with the
widget manager can draw; the LaTeX builder has no use for it and myst-nb would print its ``text/plain`` repr
(``Lab(children=(FloatSlider(...``). The notebook's saved widget state holds the lab's figure as drawn when the cell
ran, at the default setting: the PNG value of its ``Image`` widget. When a page is read, this extension puts that PNG,
followed by one line saying where the live version is, after the lab's cell in an ``only:: latex`` block, read from
the notebook as executed for this build (so it works too when the HTML book removes the widget's output and shows
another lab there). In a LaTeX build the widget views themselves are left out.

The scrubbable players (``Animation.to_jshtml``: raw HTML and JavaScript) cannot print at all: in a LaTeX build their
cells are left out, input and output.

And in a LaTeX build every table gets column widths from its content (:class:`FitTablesInPrint`), so that it fits the
text block with no cell cut off.

Nothing here changes the notebooks or rovlib; a notebook without widgets is left as it is.
"""

from __future__ import annotations

import base64
import re
import hashlib
import json
import os
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx import addnodes
from sphinx.application import Sphinx
from sphinx.transforms.post_transforms import SphinxPostTransform
from sphinx.util import logging

logger = logging.getLogger(__name__)

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
LAB_FIGURE_ALT = "The lab's figure at its default setting: depth, vertical speed and thrust against time, with their limits"
LIVE_LINE = ("Static figure: the lab at its default setting. The live lab, with its sliders, is in this chapter of "
             "the HTML edition and in the notebook opened in Jupyter (make lab) or with a launch button.")
"""The line printed under each lab's static figure."""
KERNEL_LINE = ("Static figure: the lab at its default setting. The live lab, with its sliders, runs in a Jupyter kernel: "
               "open the notebook in Jupyter (make lab) or with a launch button of the HTML edition.")
"""The line under the figure of a lab that only a kernel runs (the page has no static lab of the HTML edition)."""
_LAB_DIV = re.compile(r'<div\b[^>]*\bclass="rov-lab"')

_PLAYER_MARKERS = ("anim-slider", "_anim_img")
"""Strings by which the raw HTML of a scrubbable player (``Animation.to_jshtml``) is recognised."""


def _executed_notebook(env: Any, docname: str) -> dict[str, Any] | None:
    """The notebook as myst-nb executed it for this build (``<output folder>/<docname>.ipynb``), or None."""
    path = Path(env.mystnb_config.output_folder).joinpath(*f"{docname}.ipynb".split("/"))
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except ValueError:
        return None


def _lab_png(state: dict[str, Any], model_id: str) -> bytes | None:
    """The PNG of the first ``Image`` widget in the tree of ``model_id``, or None."""
    seen: set[str] = set()
    stack = [model_id]
    while stack:
        key = stack.pop(0)
        if key in seen or key not in state:
            continue
        seen.add(key)
        model = state[key]
        if model.get("model_name") == "ImageModel" and model.get("state", {}).get("format", "png") == "png":
            for buffer in model.get("buffers", []):
                if buffer.get("path") == ["value"] and buffer.get("encoding") == "base64":
                    return base64.b64decode(buffer["data"])
        children = model.get("state", {}).get("children", [])
        stack.extend(c.removeprefix("IPY_MODEL_") for c in children if isinstance(c, str))
    return None


def _view_ids(cell: dict[str, Any]) -> list[str]:
    """The model ids of a code cell's widget-view outputs."""
    ids = []
    for output in cell.get("outputs", []):
        view = output.get("data", {}).get(WIDGET_VIEW)
        if isinstance(view, dict) and view.get("model_id"):
            ids.append(view["model_id"])
    return ids


def add_static_lab_figures(app: Sphinx, doctree: nodes.document) -> None:
    """After every cell whose output is a lab (a widget view), put its PNG and the live-version line in an
    ``only:: latex`` block.

    The cell, its PNG and the widget state come from the notebook as executed for this build, so this works whether
    the book shows the widget's output or removes it (``remove-output``: the HTML book draws another lab there).
    """
    env = app.env
    cells = [c for c in doctree.findall(nodes.container) if c.get("nb_element") == "cell_code"]
    if not cells:
        return
    notebook = _executed_notebook(env, env.docname)
    if notebook is None:
        return
    state = (notebook.get("metadata", {}).get("widgets", {}).get(WIDGET_STATE, {}) or {}).get("state", {})
    if not state:
        return
    folder = Path(env.mystnb_config.output_folder)
    static = any(_LAB_DIV.search(node.astext()) for node in doctree.findall(nodes.raw))
    for container in cells:
        index = container.get("cell_index")
        if not isinstance(index, int) or not 0 <= index < len(notebook["cells"]):
            continue
        pngs = [png for png in map(lambda m: _lab_png(state, m), _view_ids(notebook["cells"][index])) if png]
        if not pngs:
            continue
        block = addnodes.only(expr="latex")
        for png in pngs:
            path = folder / f"lab-{hashlib.sha256(png).hexdigest()[:32]}.png"
            path.parent.mkdir(parents=True, exist_ok=True)
            if not path.is_file():
                path.write_bytes(png)
            block += nodes.image(uri="/" + os.path.relpath(path.resolve(), app.srcdir), alt=LAB_FIGURE_ALT)
        block += nodes.paragraph(text=LIVE_LINE if static else KERNEL_LINE, classes=["lab-live-line"])
        container.parent.insert(container.parent.index(container) + 1, block)


class DropPlayersInPrint(SphinxPostTransform):
    """In a LaTeX build, leave out the cells whose output is a scrubbable player (raw HTML and JavaScript), and the
    widget views (their text repr); each lab's static figure follows its cell (:func:`add_static_lab_figures`)."""

    default_priority = 3  # before myst-nb's SelectMimeType (4) picks the text/plain repr of the HTML
    builders = ("latex",)

    def run(self, **kwargs: Any) -> None:
        for cell in list(self.document.findall(nodes.container)):
            if cell.get("nb_element") != "cell_code":
                continue
            html = [c for c in cell.findall(nodes.container) if c.get("mime_type") == "text/html"]
            if any(marker in c.astext() for c in html for marker in _PLAYER_MARKERS):
                cell.parent.remove(cell)
                continue
            for bundle in list(cell.findall(nodes.container)):
                if bundle.get("nb_element") == "mime_bundle" and any(
                        c.get("mime_type") == WIDGET_VIEW for c in bundle.children):
                    bundle.parent.remove(bundle)


LINE_CHARS = 115
"""About how many digits of a table's small print (\\footnotesize, 0.5 em each) fit across the text block."""

PADDING_CHARS = 3
"""About how many digits the padding of one table cell takes (2 \\tabcolsep)."""

HYPHENATED_CHARS = 6
"""A word of letters only can be hyphenated: it needs no more room than this many characters."""


def _unbreakable(word: str) -> float:
    """The room a word needs, in digits: capitals are about 1.5 digits wide; a lower-case word can be hyphenated."""
    if word.isalpha() and not word.isupper():
        return min(len(word), HYPHENATED_CHARS)
    return sum(1.5 if c.isupper() else 1.0 for c in word)


def column_widths(rows: list[list[str]], line: int = LINE_CHARS, padding: int = PADDING_CHARS) -> list[int]:
    """Column widths, in characters with the cell padding, that fit a table into ``line`` characters without
    cutting a number or a word that cannot be hyphenated.

    Each column gets at least its longest such word; what is left of the line goes to the columns in proportion to
    how much longer their longest cell is than that (the automatic layout of HTML tables). A table that fits at its
    natural width keeps it. LaTeX is given the widths as proportions of the text block.
    """
    count = max(len(r) for r in rows)
    longest = [0] * count   # longest cell
    word = [1.0] * count    # longest unbreakable word
    for row in rows:
        for k, text in enumerate(row):
            longest[k] = max(longest[k], len(text))
            word[k] = max([word[k], *(_unbreakable(w) for w in text.split())])
    room = line - padding * count
    if sum(longest) <= room:
        return [max(n, 1) + padding for n in longest]
    spare = room - sum(word)
    stretch = [max(n - w, 0) for n, w in zip(longest, word)]
    if spare <= 0 or not sum(stretch):
        return [round(w) + padding for w in word]
    return [round(w + spare * st / sum(stretch)) + padding for w, st in zip(word, stretch)]


class FitTablesInPrint(SphinxPostTransform):
    """In a LaTeX build, give each table without set widths column widths from its content (see
    :func:`column_widths`), so that no cell is cut; LaTeX's tabulary would squeeze short numbers below their width."""

    default_priority = 5  # after myst-nb has put the chosen outputs (tables from rovlib's Markdown) in place
    builders = ("latex",)

    def run(self, **kwargs: Any) -> None:
        for table in list(self.document.findall(nodes.table)):
            if "colwidths-given" in table.get("classes", []):
                continue
            groups = [g for g in table.children if isinstance(g, nodes.tgroup)]
            if len(groups) != 1:
                continue
            group = groups[0]
            specs = [c for c in group.children if isinstance(c, nodes.colspec)]
            rows = [[" ".join(entry.astext().split()) for entry in row.children if isinstance(entry, nodes.entry)]
                    for row in group.findall(nodes.row)]
            rows = [r for r in rows if r]
            if not specs or not rows or any(len(r) != len(specs) for r in rows):
                continue  # spanning cells: leave the table to LaTeX
            for spec, width in zip(specs, column_widths(rows)):
                spec["colwidth"] = width
            table["classes"] = [c for c in table.get("classes", []) if c != "colwidths-auto"] + ["colwidths-given"]


def setup(app: Sphinx) -> dict[str, Any]:
    # before Sphinx's image collector (priority 500) reads the page's images, so the PNG is copied with the others
    app.connect("doctree-read", add_static_lab_figures, priority=400)
    app.add_post_transform(DropPlayersInPrint)
    app.add_post_transform(FitTablesInPrint)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
