"""Answer boxes under the exercises of the HTML book, checked in the reader's browser (no kernel, no server).

A chapter's last code cell publishes its answers' spec (`rovlib.exercises.Answers.publish`: one output of mime type
``application/vnd.rovlib.answers+json``; the cell's output is removed from the page, but myst-nb writes the executed
notebook to ``_build/jupyter_execute/``, where this extension reads it). This extension

- puts an empty ``<div class="rov-answer" data-exercise="LABEL">`` at the end of every exercise of the HTML pages
  (sphinx-exercise's ``div.exercise#LABEL``), which ``weblab/answers-page.js`` fills with the boxes;
- embeds the page's spec once, as ``<script type="application/json" id="rov-answers">``: the full edition's, or in
  the student edition (sphinx-exercise's ``hide_solutions``) `rovlib.exercises.student_spec` of it, with no key in
  clear. A design part gets ``defaults``, its lab's defaults for the fixed vehicle (`rovlib.labs.settings`), which
  the page runs it from;
- serves ``_static/weblab/rov-answers.js`` (``weblab/progress.js``, ``answers.js`` and ``answers-page.js`` in one
  classic script, minified by terser as the labs' script is) and ``answers.css`` to the pages with exercises only,
  and jsep (the expression parser, vendored by ``make book`` into ``_vendor/jsep/``) only to those with an
  expression part;
- writes ``_static/weblab/rov-answers-index.js``, loaded by every page: each chapter's checkable exercises (so the
  sidebar can say "3 of 4 solved" of every chapter) and the few lines of ``weblab/progress.js`` that say it.

In LaTeX and the PDF each exercise ends with its parts as a list (the prompt, a blank and the unit, a choice's
options, a design's controls), with no key.

A spec whose label names no exercise of its page, or an exercise of a page without a spec or missing from it, is a
build warning (an error with ``-W``). ``rov_answers_strict: false`` under ``sphinx.config`` in ``_config.yml`` turns
these warnings into notes in the log, for a book whose chapters do not all publish their answers yet.
"""

from __future__ import annotations

import html
import json
import re
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]
WEBLAB = ROOT / "weblab"
STATIC = "weblab"
PAGE_SOURCES = ("progress.js", "answers.js", "answers-page.js")
INDEX_SOURCES = ("progress.js",)
JSEP = "jsep/jsep.iife.min.js"
MIME = "application/vnd.rovlib.answers+json"
_IMPORT = re.compile(r'^import \{[^}]*\} from "\./(?:engine|progress|answers)\.js";\n', re.MULTILINE)
_EXPORT = re.compile(r"^export (?=(async function|function|const|let|class) )", re.MULTILINE)


def bundle(sources: dict[str, str], start: str) -> str:
    """One classic script from the ES modules, their imports of each other and ``export`` keywords dropped, then
    `start`.

    Raises
    ------
    ValueError
        If a module uses another import or export form (it would not work as a classic script).
    """
    parts = []
    for name, text in sources.items():
        text = _EXPORT.sub("", _IMPORT.sub("", text))
        leftover = re.search(r"^\s*(import|export)\b.*$", text, re.MULTILINE)
        if leftover:
            raise ValueError(f"weblab/{name}: {leftover.group(0).strip()!r} has no classic-script form")
        parts.append(f"// ---- weblab/{name}\n{text}")
    return ("// The book's answer boxes (book/_ext/answers.py).\n(function () {\n\"use strict\";\n" + "\n".join(parts)
            + "\n" + start + "\n})();\n")


def notebook_spec(outdir: str | Path, docname: str) -> dict | None:
    """The spec a page's executed notebook published (myst-nb writes it to ``<outdir>/../jupyter_execute``)."""
    from rovlib import exercises

    path = Path(outdir).parent / "jupyter_execute" / f"{docname}.ipynb"
    if not path.is_file():
        return None
    return exercises.spec_of(json.loads(path.read_text(encoding="utf-8")))


def _exercise_labels(doctree: nodes.Node) -> list[str]:
    from sphinx_exercise.nodes import is_exercise_node

    return [node["label"] for node in doctree.findall(is_exercise_node) if node.get("label")]


def _store(app: Sphinx) -> dict[str, dict]:
    env = app.env
    if not hasattr(env, "rov_answers"):
        env.rov_answers = {}
    return env.rov_answers


def read_spec(app: Sphinx, doctree: nodes.document) -> None:
    """Keep the page's exercise labels and its published spec in the environment."""
    docname = app.env.docname
    labels = _exercise_labels(doctree)
    spec = notebook_spec(app.outdir, docname) if Path(app.env.doc2path(docname)).suffix == ".ipynb" else None
    if labels or spec:
        _store(app)[docname] = {"labels": labels, "spec": spec}
    else:
        _store(app).pop(docname, None)


def purge(app: Sphinx, env: Any, docname: str) -> None:
    getattr(env, "rov_answers", {}).pop(docname, None)


def merge(app: Sphinx, env: Any, docnames: list[str], other: Any) -> None:
    _store(app).update({d: v for d, v in getattr(other, "rov_answers", {}).items() if d in docnames})


def check_specs(app: Sphinx, env: Any) -> None:
    """Warn (an error with -W) about a spec and its page's exercises that do not match; notes when not strict."""
    report = logger.warning if app.config.rov_answers_strict else logger.info
    for docname, entry in sorted(getattr(env, "rov_answers", {}).items()):
        labels, spec = entry["labels"], entry["spec"]
        if spec is None:
            report(f"{docname}: {len(labels)} exercises and no answers spec (the chapter's last cell: "
                   "rl.exercises.Answers(prose, ...).publish())", location=docname)
            continue
        published = [e["label"] for e in spec["exercises"]]
        for label in published:
            if label not in labels:
                report(f"{docname}: the answers spec names {label}, which is no exercise of the page", location=docname)
        for label in labels:
            if label not in published:
                report(f"{docname}: exercise {label} has no part in the answers spec", location=docname)


def part_line(part: dict) -> str:
    """How a part reads on paper: its prompt, a blank and its unit (or its options, or the lab's controls); no key."""
    prompt, unit = part["prompt"], part.get("unit") or ""
    if part["kind"] == "number":
        return f"{prompt}: ________ {unit}".rstrip()
    if part["kind"] == "expression":
        return f"{prompt}: ________ (an expression in {', '.join(part['symbols'])}{', in ' + unit if unit else ''})"
    if part["kind"] == "choice":
        options = "; ".join(f"({chr(ord('a') + i)}) {o['text']}" for i, o in enumerate(part["options"]))
        return f"{prompt} {'One or more of' if part['multiple'] else 'One of'}: {options}"
    return f"{prompt}: a setting of the chapter's lab ({', '.join(part['controls'])})"


def paper_answers(parts: list[dict]) -> nodes.Element:
    """The parts of an exercise as a list under it, for the PDF: what to answer, in which unit."""
    items = nodes.bullet_list()
    for part in parts:
        items += nodes.list_item("", nodes.paragraph("", part_line(part)))
    return nodes.container("", nodes.paragraph("", "", nodes.strong("", "Your answer")), items,
                           classes=["rov-answer-paper"])


def add_answer_boxes(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """An empty div.rov-answer at the end of each exercise of an HTML page (the page's script fills it); in other
    formats (the PDF) the list of each exercise's parts with their units (`paper_answers`)."""
    from sphinx_exercise.nodes import is_exercise_node

    if app.builder.format != "html":
        # The LaTeX builder resolves the whole book as one doctree (its docname the root's): every page's spec.
        parts = {e["label"]: e["parts"] for entry in getattr(app.env, "rov_answers", {}).values()
                 for e in (entry["spec"] or {}).get("exercises", [])}
        for node in doctree.findall(is_exercise_node):
            if parts.get(node.get("label")):
                node += paper_answers(parts[node["label"]])
        return
    for node in doctree.findall(is_exercise_node):
        label = node.get("label")
        if label:
            node += nodes.raw("", f'<div class="rov-answer" data-exercise="{html.escape(label)}"></div>',
                              format="html")


def served_spec(spec: dict, student: bool) -> dict:
    """The spec a page embeds: without keys in the student edition; each design part with its lab's defaults."""
    from rovlib import exercises
    from rovlib.labs.settings import LABS

    served = exercises.student_spec(spec) if student else json.loads(json.dumps(spec))
    for exercise in served["exercises"]:
        for part in exercise["parts"]:
            if part["kind"] == "design":
                defaults = LABS[part["lab"]].defaults(part["fixed"].get("vehicle", "SIRI"))
                part["defaults"] = {k: v for k, v in defaults.items() if k in part["controls"]}
    return served


def _json_script(element_id: str, data: Any) -> str:
    text = json.dumps(data, ensure_ascii=False, separators=(",", ":")).replace("<", "\\u003c")
    return f'<script type="application/json" id="{element_id}">{text}</script>'


def add_page_assets(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any], doctree: Any) -> None:
    """Embed the page's spec and give the page the answer boxes' script, style and (if it needs it) jsep."""
    entry = getattr(app.env, "rov_answers", {}).get(pagename)
    if not entry or not entry["labels"] or app.builder.format != "html":
        return
    spec = entry["spec"] or {"version": 1, "chapter": Path(pagename).name, "edition": "full", "iterations": 1,
                             "exercises": []}
    served = served_spec(spec, bool(app.config.hide_solutions))
    if isinstance(context.get("body"), str):
        context["body"] += _json_script("rov-answers", served)
    app.add_css_file(f"{STATIC}/answers.css")
    kinds = {p["kind"] for e in served["exercises"] for p in e["parts"]}
    if "expression" in kinds:
        app.add_js_file(JSEP, defer="defer")
    app.add_js_file(f"{STATIC}/rov-answers.js", defer="defer")


def answers_index(app: Sphinx) -> dict:
    """Every chapter's checkable exercises, by page: what the sidebar's "3 of 4 solved" counts."""
    chapters = []
    for docname, entry in sorted(getattr(app.env, "rov_answers", {}).items()):
        spec = entry["spec"]
        if spec is None:
            continue
        labels = [e["label"] for e in spec["exercises"] if e["label"] in entry["labels"]]
        chapters.append({"page": docname, "chapter": spec["chapter"], "labels": labels})
    return {"edition": "student" if app.config.hide_solutions else "full", "chapters": chapters}


def write_answer_files(app: Sphinx, exception: Exception | None) -> None:
    """Write the answer boxes' script, style and the chapters' index into ``_static/weblab/``."""
    if exception is not None or app.builder is None or app.builder.format != "html":
        return
    import weblab

    out = Path(app.builder.outdir) / "_static" / STATIC
    out.mkdir(parents=True, exist_ok=True)
    read = lambda names: {name: (WEBLAB / name).read_text(encoding="utf-8") for name in names}  # noqa: E731
    readable = out / "rov-answers.src.js"
    readable.write_text(bundle(read(PAGE_SOURCES), (
        "const start = () => startAnswers(document, window);\n"
        "if (document.readyState === \"loading\") document.addEventListener(\"DOMContentLoaded\", start);\n"
        "else start();")), encoding="utf-8")
    if not weblab.minify(readable, out / "rov-answers.js"):
        readable.replace(out / "rov-answers.js")
    index = f"window.ROV_ANSWERS_INDEX = {json.dumps(answers_index(app), separators=(',', ':'))};\n"
    readable_index = out / "rov-answers-index.src.js"
    readable_index.write_text(bundle(read(INDEX_SOURCES), index + (
        "const show = () => showChapterProgress(document, window.ROV_ANSWERS_INDEX, window);\n"
        "if (document.readyState === \"loading\") document.addEventListener(\"DOMContentLoaded\", show);\n"
        "else show();")), encoding="utf-8")
    if not weblab.minify(readable_index, out / "rov-answers-index.js"):
        readable_index.replace(out / "rov-answers-index.js")
    (out / "answers.css").write_text((WEBLAB / "answers.css").read_text(encoding="utf-8"), encoding="utf-8")
    specs = [e["spec"] for e in getattr(app.env, "rov_answers", {}).values() if e["spec"]]
    expressions = any(p["kind"] == "expression" for s in specs for e in s["exercises"] for p in e["parts"])
    if expressions and not (Path(app.builder.outdir) / "_static" / JSEP).is_file():
        logger.warning("answers: _vendor/jsep/ is missing (run `make book`, which vendors jsep with npm); the "
                       "expression boxes cannot read a formula")


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the spec's reading and checks, the boxes, the per-page assets and the files written after the
    build."""
    app.add_config_value("rov_answers_strict", True, "env", [bool])
    app.add_js_file(f"{STATIC}/rov-answers-index.js", defer="defer")
    app.connect("doctree-read", read_spec)
    app.connect("env-purge-doc", purge)
    app.connect("env-merge-info", merge)
    app.connect("env-check-consistency", check_specs)
    app.connect("doctree-resolved", add_answer_boxes)
    app.connect("html-page-context", add_page_assets, priority=850)
    app.connect("build-finished", write_answer_files)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
