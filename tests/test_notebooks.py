"""The committed chapters state their numbers one way, and JupyterLab shows what the book shows before anything runs.

Read from the committed notebooks (what a reader opens), independently of rovlib: every number in a chapter's prose
is an ``{eval}`prose.name``` role; the text stored for it in the Markdown cell's ``user_expressions`` (what
jupyterlab-myst shows before the chapter runs) is the text the chapter glued under ``name`` in an earlier code
cell (what the book and nbval see); and every number the errata cite from a chapter is glued there (cited as
``path::name:s``: the ``s`` spec keeps myst-nb from reading the name as a format).
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "notebooks").glob("*.ipynb"))
ROLE = re.compile(r"\{eval\}`([^`]*)`")
PROSE_ROLE = re.compile(r"prose\.[A-Za-z_][A-Za-z0-9_]*")
CITED = re.compile(r"\{glue:text\}`\.\./notebooks/(?P<chapter>[^`:]+\.ipynb)::(?P<name>[^`:]+):s`")


def glue_outputs(cell: dict) -> dict[str, str]:
    """The texts a code cell glued, by name (myst-nb's scrapbook outputs)."""
    found = {}
    for output in cell.get("outputs", []):
        scrapbook = output.get("metadata", {}).get("scrapbook", {})
        if "name" in scrapbook:
            data = output["data"]
            plain = data.get(scrapbook.get("mime_prefix", "") + "text/plain", data.get("text/plain"))
            found[scrapbook["name"]] = ast.literal_eval("".join(plain))
    return found


def load(path: Path) -> list[dict]:
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def test_there_are_chapters():
    assert len(CHAPTERS) >= 11


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_prose_numbers_are_eval_roles_of_the_chapters_prose(path):
    markdown = ["".join(c["source"]) for c in load(path) if c["cell_type"] == "markdown"]
    assert not any("{glue" in m for m in markdown)
    roles = [r for m in markdown for r in ROLE.findall(m)]
    assert roles, "a chapter states its numbers through {eval}`prose.name` roles"
    assert [r for r in roles if not PROSE_ROLE.fullmatch(r)] == []


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_stored_results_are_the_texts_glued_before(path):
    glued: dict[str, str] = {}
    checked = 0
    for cell in load(path):
        if cell["cell_type"] == "code":
            glued.update(glue_outputs(cell))
            continue
        if cell["cell_type"] != "markdown":
            continue
        expressions = ROLE.findall("".join(cell["source"]))
        stored = cell["metadata"].get("user_expressions", [])
        assert [s["expression"] for s in stored] == expressions
        for item in stored:
            result = item["result"]
            assert result["status"] == "ok"
            name = item["expression"].removeprefix("prose.")
            assert name in glued, f"{name} is shown before a code cell states it"
            assert ast.literal_eval(result["data"]["text/plain"]) == glued[name]
            checked += 1
    assert checked >= 10


def test_errata_cite_numbers_the_chapters_glue():
    errata = (ROOT / "book" / "errata.md").read_text(encoding="utf-8")
    cited = [(m["chapter"], m["name"]) for m in CITED.finditer(errata)]
    assert len(cited) >= 20
    glued = {p.name: {n for c in load(p) if c["cell_type"] == "code" for n in glue_outputs(c)} for p in CHAPTERS}
    assert [(c, n) for c, n in cited if n not in glued.get(c, set())] == []


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_code_cells_run_in_order_in_the_books_inline_execution(path):
    """The book executes a cell when it renders it: a removed cell (``remove-cell``) would run only when a later
    shown cell does, after the prose that shows its numbers; and a cell ending in ``;`` makes IPython hide the value
    of the inline roles that follow it. Hidden bookkeeping cells use ``remove-input`` and ``remove-output``."""
    code = [c for c in load(path) if c["cell_type"] == "code"]
    assert [c["id"] for c in code if "remove-cell" in c["metadata"].get("tags", [])] == []
    assert [c["id"] for c in code if "".join(c["source"]).rstrip().endswith(";")] == []
