"""The PDF (``make pdf``: Jupyter Book's LaTeX builder, ``_build/latex/book.pdf``) read back with poppler's pdftotext.

Checked against the sources (tests/browser/sources.py), not against the build: a sane page count, every page title
of ``_toc.yml`` in the text, no unresolved reference ("??"), every glued number the prose states, formatted as the
role asks, each lab replaced by its static figure and the line saying where the live one is, and no raw reprs of
widgets or HTML players. ``BOOK_PDF`` overrides the file; without it, or without pdftotext, the tests skip (fail
under ``BROWSER_TESTS_REQUIRED``).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from . import sources
from .conftest import BOOK_DIR, stale_source, unavailable
from .test_offline_book import PAGES

pytestmark = pytest.mark.one_edition  # the same in both editions: see conftest.ONE_EDITION

BOOK_PDF = Path(os.environ.get("BOOK_PDF", BOOK_DIR / "_build" / "latex" / "book.pdf")).resolve()
PAGE_RANGE = (60, 400)
"""A sane length: the book printed at 253 pages before the labs of chapters 7 and 9-11 were added."""

LIVE_LINE = "The live lab, with its sliders, is in this chapter of the HTML edition"
KERNEL_LINE = "The live lab, with its sliders, runs in a Jupyter kernel"
"""The start of the line book/_ext/print_edition.py prints under each lab's static figure."""


def _normal(text: str) -> str:
    # pdftotext gives ligatures and hyphenation back as the font has them; fold the ones that matter here
    text = text.replace("\ufb01", "fi").replace("\ufb02", "fl").replace("\u2212", "-").replace("\u2019", "'")
    return " ".join(re.sub(r"(\w)-\n(\w)", r"\1\2", text).split())


def _squashed(text: str) -> str:
    """The text without spaces and hyphens, for finding a phrase that may break across lines at either."""
    return re.sub(r"[\s-]", "", text)


@pytest.fixture(scope="module")
def pdf() -> Path:
    if shutil.which("pdftotext") is None or shutil.which("pdfinfo") is None:
        unavailable("PDF tests: pdftotext/pdfinfo are missing (Debian: poppler-utils)")
    if not BOOK_PDF.is_file():
        unavailable(f"PDF tests: no PDF at {BOOK_PDF}; `make pdf` builds it")
    newer = stale_source(BOOK_PDF)
    if newer is not None:
        unavailable(f"PDF tests: the PDF is older than {newer.relative_to(BOOK_DIR)}; `make pdf` rebuilds it")
    return BOOK_PDF


@pytest.fixture(scope="module")
def text(pdf: Path) -> str:
    return _normal(subprocess.run(["pdftotext", str(pdf), "-"], check=True, capture_output=True, text=True).stdout)


# A page's foot (its section's title and number, then the page number) and the next page's running head, between
# two lines of running text: pdftotext puts them in the middle of a sentence that goes on over the page.
_PAGE_TURN = re.compile(r"\n[^\n]*\n\n\d+\n\n\f[^\n]*\n\n")


@pytest.fixture(scope="module")
def running_text(pdf: Path) -> str:
    """The PDF's text with the furniture of each page turn taken out, so that a sentence reads on over it."""
    raw = subprocess.run(["pdftotext", str(pdf), "-"], check=True, capture_output=True, text=True).stdout
    return _normal(_PAGE_TURN.sub("\n", raw))


def test_page_count(pdf: Path) -> None:
    info = subprocess.run(["pdfinfo", str(pdf)], check=True, capture_output=True, text=True).stdout
    pages = int(re.search(r"^Pages:\s+(\d+)", info, re.MULTILINE).group(1))
    assert PAGE_RANGE[0] <= pages <= PAGE_RANGE[1], f"{pages} pages, expected {PAGE_RANGE}"


@pytest.mark.parametrize("docname", PAGES)
def test_page_title_in_text(text: str, docname: str) -> None:
    title = _normal(sources.title(sources.source_file(BOOK_DIR, docname)))
    assert title.lower() in text.lower(), f"the title {title!r} of {docname} is not in the PDF's text"


def test_no_unresolved_references(text: str) -> None:
    found = [text[max(m.start() - 40, 0):m.end() + 20] for m in re.finditer(r"\?\?", text)]
    assert not found, f"unresolved references (??) in the PDF: {found[:5]}"


def test_glued_numbers_present(running_text: str) -> None:
    """Values from the notebooks as the PDF's build executed them (``make pdf`` keeps myst-nb's glue data beside the
    PDF, in ``glue/``): a few glued values are round-off residuals (1e-15) that change from run to run."""
    kept = BOOK_PDF.parent / "glue"
    glued = sources.glued_texts(BOOK_DIR, kept if kept.is_dir() else BOOK_PDF.parent.parent / "jupyter_execute")
    assert len(glued) >= 10
    # pdftotext cannot tell a hyphen at a line's end that TeX added from one the text has ("steady-state")
    squashed = _squashed(running_text)
    missing = [f"{doc}: {key} = {value!r}" for doc, key, value in glued if _squashed(_normal(value)) not in squashed]
    assert not missing, f"{len(missing)} of {len(glued)} glued values not in the PDF: {missing[:10]}"
    assert "{glue" not in running_text and "{eval}" not in running_text


def test_labs_printed_as_static_figures(running_text: str) -> None:
    """One static figure (with its line) per lab: a code cell whose stored output is a widget view. Its line points
    to the HTML edition's lab where the chapter has one, else to a kernel."""
    labs = {True: 0, False: 0}
    for docname in PAGES:
        path = sources.source_file(BOOK_DIR, docname)
        if path.suffix == ".ipynb":
            cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
            static = any('class="rov-lab"' in "".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
            labs[static] += sum(any("application/vnd.jupyter.widget-view+json" in o.get("data", {})
                                    for o in c.get("outputs", [])) for c in cells)
    assert labs[True] >= 1
    for static, line in ((True, LIVE_LINE), (False, KERNEL_LINE)):
        found = running_text.count(_normal(line))
        assert found == labs[static], (line, found, labs[static])


def test_no_raw_outputs(text: str) -> None:
    for raw in ("Lab(children=", "<IPython.core.display", "FloatSlider(", "widget-view+json"):
        assert raw not in text, f"{raw!r} printed in the PDF"


def test_each_exercise_prints_its_parts(text: str) -> None:
    """Every checkable exercise ends with its parts (book/_ext/answers.py): each part's prompt, in the order of the
    chapter's published spec, after a "Your answer" heading, one per exercise."""
    from rovlib import exercises

    specs = []
    for docname in PAGES:
        path = sources.source_file(BOOK_DIR, docname)
        if path.suffix == ".ipynb":
            spec = exercises.spec_of(json.loads(path.read_text(encoding="utf-8")))
            specs += spec["exercises"] if spec else []
    assert len(specs) >= 37
    assert text.count("Your answer") == len(specs)
    squashed = _squashed(text)  # a prompt may break across lines, at a space or a hyphen
    missing = [f"{e['label']}.{p['name']}" for e in specs for p in e["parts"]
               if _squashed(_normal(p["prompt"])) not in squashed]
    assert not missing, f"parts whose prompts are not in the PDF: {missing[:10]}"
