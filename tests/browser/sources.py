"""What the book's sources say, read independently of the build: pages, titles, exercises, solutions, glued numbers.

The edition and PDF tests compare the built files against this: a sentence of every ``{solution}`` block must be in
the full edition and nowhere in the student edition, every chapter title must be in the PDF's text, and so on.
"""

from __future__ import annotations

import ast
import dataclasses
import json
import posixpath
import re
from pathlib import Path
from typing import Any

from .test_offline_book import toc_pages

_FENCE = re.compile(r"^(?P<fence>`{3,}|:{3,})\{(?P<kind>exercise|solution)\}(?P<arg>.*)$")
_OPTION = re.compile(r"^:(?P<name>[a-z-]+):\s*(?P<value>.*)$")
# Inline markup that the HTML and the PDF render differently: math, literals, roles, links, emphasis.
_MARKUP = re.compile(r"\$\$.*?\$\$|\$[^$]*\$|`[^`]*`|\{[^}]*\}|\[[^\]]*\]\([^)]*\)|\*+|_+|<[^>]*>")
_PLAIN_WORD = re.compile(r"^[A-Za-z][A-Za-z0-9]*,?$")
_GLUE = re.compile(r"\{glue:text\}`(?P<key>[^`:]+(?:::[^`:]+)?)(?::(?P<spec>[^`]*))?`")
# A chapter's own numbers: `rovlib.Prose` glues each text under the name its {eval} role reads.
_EVAL = re.compile(r"\{eval\}`prose\.(?P<key>[A-Za-z_][A-Za-z0-9_]*)`")


@dataclasses.dataclass(frozen=True)
class Block:
    """One ``{exercise}`` or ``{solution}`` directive of a page."""

    docname: str
    kind: str
    label: str
    phrase: str  # the longest run of plain words in its prose ("" when it has none)


def source_file(book: Path, docname: str) -> Path:
    """The ``.ipynb`` or ``.md`` file of a ``_toc.yml`` entry."""
    for suffix in (".ipynb", ".md"):
        path = book / f"{docname}{suffix}"
        if path.is_file():
            return path
    raise FileNotFoundError(f"no source for {docname} in {book}")


def markdown_cells(path: Path) -> list[str]:
    """The Markdown of a page: every markdown cell of a notebook, or the whole ``.md`` file."""
    if path.suffix == ".md":
        return [path.read_text(encoding="utf-8")]
    notebook = json.loads(path.read_text(encoding="utf-8"))
    return ["".join(c["source"]) for c in notebook["cells"] if c["cell_type"] == "markdown"]


def title(path: Path) -> str:
    """The page's title: its first level-1 heading, markup removed."""
    for text in markdown_cells(path):
        match = re.search(r"^# (.+)$", text, re.MULTILINE)
        if match:
            return " ".join(_MARKUP.sub(" ", match.group(1)).split())
    raise ValueError(f"{path} has no level-1 heading")


def plain_runs(markdown: str) -> list[str]:
    """Every run of plain words (no markup, no punctuation but commas) in some Markdown prose, longest first.

    Math, literals, roles and links are cut out first, so a run reads the same in the HTML, in the PDF's text and in
    the source; sentence ends and other punctuation break a run (smart quotes and dashes change them).
    """
    runs: list[str] = []
    for piece in re.split(r"[.;:!?()\"'\u2019\u201c\u201d\u2013\u2014]", _MARKUP.sub(" | ", markdown)):
        run: list[str] = []
        for word in [*piece.split(), "|"]:
            if _PLAIN_WORD.match(word):
                run.append(word)
            else:
                if run:
                    runs.append(" ".join(run).rstrip(","))
                run = []
    return sorted(runs, key=len, reverse=True)


def _body(lines: list[str]) -> tuple[list[str], list[str]]:
    """The prose lines and the code lines of a directive's body (its options dropped)."""
    prose: list[str] = []
    code: list[str] = []
    fence = None
    for line in lines:
        opening = re.match(r"^\s*(`{3,}|~{3,})", line)
        if fence is None and opening:
            fence = opening.group(1)
        elif fence is not None and line.strip() == fence:
            fence = None
        elif fence is not None or line.startswith("    "):
            code.append(line.strip())
        elif not (_OPTION.match(line.strip()) and not prose):
            prose.append(line)
    return prose, code


def _blocks_of(text: str, docname: str) -> list[tuple[str, str, list[str], list[str]]]:
    """``(kind, label, prose lines, code lines)`` of each exercise and solution in some Markdown."""
    lines = text.splitlines()
    found = []
    i = 0
    while i < len(lines):
        match = _FENCE.match(lines[i].strip())
        if not match:
            i += 1
            continue
        fence, kind, label = match.group("fence"), match.group("kind"), match.group("arg").strip()
        start = i + 1
        i = start
        while i < len(lines) and lines[i].strip() != fence:
            i += 1
        body = lines[start:i]
        for line in body:
            option = _OPTION.match(line.strip())
            if not option:
                break
            if option.group("name") == "label":
                label = option.group("value").strip()
        prose, code = _body(body)
        found.append((kind, label, prose, code))
        i += 1
    return found


def _normal(text: str) -> str:
    return " ".join(text.split())


def blocks(book: Path, min_chars: int = 20) -> list[Block]:
    """Every exercise and solution of the pages in ``_toc.yml``, in reading order, each with a phrase that occurs once
    in all the book's sources (prose and code): the longest run of plain words, or else the longest code line, of at
    least ``min_chars`` characters ("" when there is none)."""
    pages = toc_pages(book / "_toc.yml")
    everything = []
    for docname in pages:
        path = source_file(book, docname)
        if path.suffix == ".ipynb":
            everything += ["".join(c["source"]) for c in json.loads(path.read_text(encoding="utf-8"))["cells"]]
        else:
            everything.append(path.read_text(encoding="utf-8"))
    corpus = _normal(" ".join(everything))
    found = []
    for docname in pages:
        for text in markdown_cells(source_file(book, docname)):
            for kind, label, prose, code in _blocks_of(text, docname):
                candidates = plain_runs("\n".join(prose)) + sorted(code, key=len, reverse=True)
                unique = [c for c in candidates if len(c) >= min_chars and corpus.count(_normal(c)) == 1]
                found.append(Block(docname, kind, label, _normal(unique[0]) if unique else ""))
    return found


def _formatted(plain: str, spec: str) -> str:
    """A stored ``text/plain`` value as the prose shows it: the Python literal, formatted with the role's spec (an
    ``f``/``e``/``g``/``%`` spec takes a float, ``d`` an int, ``s`` a string)."""
    try:
        value = ast.literal_eval(plain)
    except (SyntaxError, ValueError):
        value = plain
    if not spec:
        return str(value)
    kind = spec[-1]
    if kind in "eEfFgGn%":
        value = float(value)
    elif kind in "bcdoxX":
        value = int(value)
    elif kind == "s":
        value = str(value)
    return format(value, spec)


def glued_texts(book: Path, executed: Path | None = None) -> list[tuple[str, str, str]]:
    """``(docname, key, text)`` for each ``{glue:text}`key:spec``` in the prose, formatted as myst-nb does from the
    value stored in the notebook (its ``text/plain``), with Python's ``format(value, spec)``, and for each
    ``{eval}`prose.key```, the text that `rovlib.Prose` glued under ``key``.

    ``executed``: the folder where a build keeps what it executed (``_build/jupyter_execute``, myst-nb's
    ``<docname>.glue.json``), to read the values from instead of the committed notebooks (a value at round-off level
    differs from run to run).
    """
    values: dict[tuple[str, str], Any] = {}
    pages = toc_pages(book / "_toc.yml")
    for docname in pages:
        path = source_file(book, docname)
        if path.suffix != ".ipynb":
            continue
        glue_file = executed / f"{docname}.glue.json" if executed is not None else None
        if glue_file is not None and glue_file.is_file():
            outputs = list(json.loads(glue_file.read_text(encoding="utf-8")).values())
        else:
            notebook = json.loads(path.read_text(encoding="utf-8"))
            outputs = [o for cell in notebook["cells"] for o in cell.get("outputs", [])]
        for output in outputs:
            scrapbook = output.get("metadata", {}).get("scrapbook", {})
            name, data = scrapbook.get("name"), output.get("data", {})
            # stored in the notebook under the record prefix; myst-nb's glue.json has it without
            plain = data.get(scrapbook.get("mime_prefix", "") + "text/plain", data.get("text/plain"))
            if name and plain is not None:
                values[(docname, name)] = "".join(plain)
    found = []
    for docname in pages:
        for text in markdown_cells(source_file(book, docname)):
            for match in _GLUE.finditer(text):
                key, spec = match.group("key"), match.group("spec") or ""
                owner, name = key.split("::") if "::" in key else (docname, key)
                owner = posixpath.normpath(posixpath.join(posixpath.dirname(docname), owner)) if "::" in key else owner
                found.append((docname, name, _formatted(values[(owner.removesuffix(".ipynb"), name)], spec)))
            for match in _EVAL.finditer(text):
                found.append((docname, match.group("key"), _formatted(values[(docname, match.group("key"))], "")))
    return found
