"""Graded assignments from the chapters' exercises (otter-grader), and the grading of their submissions.

Each chapter's last code cell publishes its checkable exercises as an answer spec (the mime type
``application/vnd.rovlib.answers+json`` of `rovlib.exercises`). From the committed notebook, its exercises' text and
that spec, ``build`` writes an otter-grader master notebook and runs ``otter assign`` on it::

    _build/assignments/NN-name/master/NN-name.ipynb      the master notebook (key in clear: never hand it out)
    _build/assignments/NN-name/student/NN-name.ipynb     the student's notebook, its public tests and answers.json
    _build/assignments/NN-name/autograder/NN-name.ipynb  the reference solution
    _build/assignments/NN-name/autograder/NN-name-autograder_*.zip   the autograder (otter run, Gradescope)

One question per exercise, one answer cell per checkable part (``t95 = ...``). A public test checks a part as the
book does, through the hashed *student* spec shipped as ``answers.json`` (no key in clear); a number or an expression
part also has a hidden test, in the autograder only, that holds it to a tighter tolerance: a number must round to the
key at the book's precision (the book accepts ``width`` steps either side), an expression must agree at every point
to nine significant digits (the book: six). A design part is graded by simulating the submitted setting.

``grade DIR`` grades an LMS export, ``DIR/STUDENT/NN-name.ipynb``, with ``otter run`` (no container, no network) and
writes ``DIR/grades.csv`` (student, chapter, question, score, max_score)::

    .venv/bin/python tools/assignments.py build [NOTEBOOK ...]
    .venv/bin/python tools/assignments.py grade SUBMISSIONS
"""

from __future__ import annotations

import argparse
import ast
import copy
import csv
import json
import keyword
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections import defaultdict
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

from colab_cell import requirement  # noqa: E402

from rovlib import exercises  # noqa: E402
from rovlib.labs.settings import LABS  # noqa: E402

OUT = ROOT / "_build" / "assignments"
SPEC_FILE = "answers.json"
RESERVED = frozenset({"np", "rl", "otter", "grader", "json", "Path", "exercises", "verdict", "part"})
"""Names an answer variable may not take: the notebook's and the tests' own (a part so named gets its label)."""
PART_POINTS = 1.0
"""Points of each checkable part; a number or an expression splits them between its public and hidden tests."""
HIDDEN_SHARE = 0.5
"""The share of a number's or an expression's points that its hidden test gives."""
TIGHT = ("number", "expression")
"""The kinds of part that have a hidden test."""
TIGHT_DIGITS = 9
"""Significant digits to which a hidden test holds an expression at each point (the book's check: six)."""

_EXERCISE = re.compile(r"^(?P<fence>```+|:::+)\{exercise\}[^\n]*\n(?P<body>.*?)^(?P=fence)\s*$", re.M | re.S)
_LABEL = re.compile(r"^:label:\s*(\S+)\s*$", re.M)
_OPTION = re.compile(r"^:[\w-]+:.*\n", re.M)
_EVAL = re.compile(r"\{eval\}`([^`]+)`")
_ROLE = re.compile(r"\{(?:cite:p|cite:t|cite)\}`([^`]+)`")
_REF = re.compile(r"\{(?:ref|numref|eq|doc)\}`(?:([^`<]+?)\s*<[^`>]+>|([^`]+))`")


# --- reading a chapter ---------------------------------------------------------------------------------------------

def _stored(cell: nbformat.NotebookNode) -> dict[str, str]:
    """The texts of the cell's inline expressions, as `tools/run_notebooks.py` stored them."""
    texts = {}
    for item in cell.get("metadata", {}).get("user_expressions", []):
        plain = item.get("result", {}).get("data", {}).get("text/plain")
        if plain is not None:
            try:
                value = ast.literal_eval(plain)
            except (ValueError, SyntaxError):
                value = plain
            texts[item["expression"]] = str(value)
    return texts


def exercise_texts(nb: nbformat.NotebookNode) -> dict[str, str]:
    """Each exercise's statement by label, as plain Markdown (its numbers filled in, roles as text)."""
    texts = {}
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            continue
        stored = _stored(cell)
        for block in _EXERCISE.finditer(cell.source):
            label = _LABEL.search(block["body"])
            if not label:
                continue
            body = _OPTION.sub("", block["body"]).strip()

            def value(match, stored=stored, label=label[1]):
                if match[1] not in stored:
                    raise ValueError(f"exercise {label}: {{eval}}`{match[1]}` has no stored value: run the "
                                     "chapter with tools/run_notebooks.py")
                return stored[match[1]]

            body = _EVAL.sub(value, body)
            body = _ROLE.sub(lambda m: f"[{m[1]}]", body)
            texts[label[1]] = _REF.sub(lambda m: m[1] or m[2], body)
    return texts


# --- the master notebook -------------------------------------------------------------------------------------------

def answer_names(spec: dict) -> dict[tuple[str, str], str]:
    """The variable of each part's answer cell: the part's name where it is unique in the chapter."""
    parts = [(ex["label"], part["name"]) for ex in spec["exercises"] for part in ex["parts"]]
    count = defaultdict(int)
    for _, name in parts:
        count[name] += 1
    names = {}
    for label, name in parts:
        unique = (count[name] == 1 and name.isidentifier() and not keyword.iskeyword(name)
                  and not name.startswith("_") and name not in RESERVED)
        names[label, name] = name if unique else re.sub(r"\W", "_", f"{label}_{name}").lower()
    return names


def question_name(label: str) -> str:
    """The otter question name of an exercise label (``ex-01-t95`` -> ``ex_01_t95``)."""
    return re.sub(r"\W", "_", label)


def solution_value(part: dict):
    """The reference answer as a student writes it: a number with its unit, an expression, an option, a setting."""
    kind, key = part["kind"], part["key"]
    if kind == "number":
        return f"{key} {part['unit']}" if part.get("unit") else float(key)
    if kind == "choice":
        ids = list(key) if isinstance(key, (list, tuple)) else [key]
        return ids if part.get("multiple") else ids[0]
    return key


def _control(parameter) -> str:
    """A lab control as the answer's dict takes it: its name, what it is, its unit and range or options."""
    unit = f" [{parameter.unit}]" if parameter.unit else ""
    span = (f"one of {', '.join(repr(o) for o in parameter.options)}" if parameter.options
            else f"from {parameter.low:g} to {parameter.high:g}")
    return f"`{parameter.name}`: {parameter.label}{unit}, {span}"


def _how(part: dict) -> str:
    """How a student writes the answer to `part` (a sentence without its final full stop, or a list)."""
    kind, unit = part["kind"], part.get("unit") or ""
    if kind == "number":
        other = ", ".join(u["unit"] for u in part.get("units", []))
        units = f" (another unit works too: {other})" if other else ""
        return f"a number in {unit}: a float, or a string with its unit{units}" if unit else "a number, a float"
    if kind == "expression":
        return (f"an expression in {', '.join(part['symbols'])}, as a string (`*` for products, `^` or `**` for "
                f"powers, functions such as `sqrt`, `exp`, `log`, `abs`, `atanh`)")
    if kind == "choice":
        options = "\n".join(f"- `{o['id']!r}`: {o['text']}" for o in part["options"])
        what = "a list of the ids of every right option" if part.get("multiple") else "the id of one option"
        return f"{what}, among\n\n{options}\n"
    parameters = {p.name: p for p in LABS[part["lab"]].parameters_for(part["fixed"].get("vehicle", "SIRI"))}
    fixed = ", ".join(f"{parameters[k].label} {v!r}" if k in parameters else f"{k} {v!r}"
                      for k, v in part.get("fixed", {}).items())
    goal = "; ".join(exercises._clause_text(clause) for clause in part["goal"])
    controls = "\n".join(f"- {_control(parameters[c])}" for c in part["controls"])
    return (f"a setting of the `{part['lab']}` lab (with {fixed}), a dict of its controls, in the units of the "
            f"lab's sliders; the run must reach: {goal}. The controls (the lab's default for any left out):"
            f"\n\n{controls}\n")


def _public_test(label: str, part: dict, args: list[str], names: dict) -> str:
    points = PART_POINTS * (1 - HIDDEN_SHARE) if part["kind"] in TIGHT else PART_POINTS
    values = ", ".join(f"{p!r}: {a}" for p, a in names.items())
    return f'''""" # BEGIN TEST CONFIG
points: {points}
""" # END TEST CONFIG
def test_{args[0]}_public({", ".join(args)}):
    import json
    from pathlib import Path
    from rovlib import exercises
    exercises.register(json.loads(Path({SPEC_FILE!r}).read_text(encoding="utf-8")))
    verdict = exercises.check({label!r}, {{{values}}})
    part = next(p for p in verdict.parts if p.name == {part["name"]!r})
    assert part.correct, {args[0] + ": "!r} + part.feedback

test_{args[0]}_public({", ".join(args)})'''


def _hidden_test(label: str, part: dict, args: list[str], names: dict, spec: dict) -> str:
    values = ", ".join(f"{p!r}: {a}" for p, a in names.items())
    return f'''""" # BEGIN TEST CONFIG
hidden: true
points: {PART_POINTS * HIDDEN_SHARE}
""" # END TEST CONFIG
def test_{args[0]}_hidden({", ".join(args)}):
    import json
    from rovlib import exercises
    exercises.register(json.loads({json.dumps(spec)!r}))
    verdict = exercises.check({label!r}, {{{values}}})
    part = next(p for p in verdict.parts if p.name == {part["name"]!r})
    assert part.correct, {args[0] + ": not within the hidden test's tighter tolerance: "!r} + part.feedback

test_{args[0]}_hidden({", ".join(args)})'''


def tight_spec(spec: dict, label: str) -> dict:
    """A full spec of exercise `label` alone whose number and expression parts are held tighter.

    A number's hashes are the key's own bucket only (``width`` 0); an expression's buckets are taken at
    `TIGHT_DIGITS` significant digits of the key's value at each point.
    """
    exercise = copy.deepcopy(next(ex for ex in spec["exercises"] if ex["label"] == label))
    iterations = spec["iterations"]
    for part in exercise["parts"]:
        name = part["name"]
        if part["kind"] == "number":
            center = exercises.bucket(exercises.read_number(part["key"])[0], float(part["q"]))
            part["width"] = 0
            part["hashes"] = [exercises.digest(label, name, str(center), iterations)]
        elif part["kind"] == "expression":
            key = exercises.parse_expression(part["key"], part["symbols"], part["aliases"])
            qs, hashes = [], []
            for i, value in enumerate(exercises._values_at(key, part["points"])):
                q = 10.0 ** (math.floor(math.log10(abs(value))) - TIGHT_DIGITS + 1) if value else 1e-15
                qs.append(repr(q))
                hashes.append(exercises.digest(label, f"{name}|{i}", str(exercises.bucket(value, q)), iterations))
            part["q"], part["hashes"] = qs, hashes
    return {**{k: v for k, v in spec.items() if k != "exercises"}, "exercises": [exercise]}


def _raw(text: str) -> nbformat.NotebookNode:
    return nbformat.v4.new_raw_cell(text)


def master_notebook(chapter: str, spec: dict, texts: dict[str, str]) -> nbformat.NotebookNode:
    """The otter master notebook of a chapter: one question per exercise, one answer cell per part."""
    names = answer_names(spec)
    config = {
        "name": chapter,
        "requirements": "requirements.txt",
        "files": [SPEC_FILE],
        "init_cell": True,
        "check_all_cell": True,
        "export_cell": False,
        "tests": {"files": True, "ok_format": False},
        "python_version": "3.11",
        "generate": {"pdf": False, "show_hidden": True, "show_stdout": False},
    }
    title = chapter.split("-", 1)[1].replace("-", " ")
    cells = [
        _raw("# ASSIGNMENT CONFIG\n" + yaml.safe_dump(config, sort_keys=False).strip()),
        nbformat.v4.new_markdown_cell(
            f"# Exercises of chapter {chapter[:2]}: {title}\n\n"
            f"The checkable exercises of the book's chapter `{chapter}`. They use the chapter's names and results: "
            "compute your answers with rovlib, here or in the chapter. Fill in each answer cell (`name = ...`), run "
            "it, then the check cell under the exercise: it says, as the book's answer boxes do, whether each answer "
            "is right. A number is a float in the unit asked or a string with its unit (`\"2500 ms\"`), an "
            "expression a string, a choice the option's id, a lab setting a dict."),
        nbformat.v4.new_code_cell("import numpy as np\nimport rovlib as rl"),
    ]
    numbers = {label: f"{int(chapter[:2])}.{k}" for k, label in enumerate(texts, 1)}  # the book's, in page order
    for exercise in spec["exercises"]:
        label = exercise["label"]
        if label not in texts:
            raise ValueError(f"{chapter}: the spec's exercise {label} has no {{exercise}} block")
        parts = exercise["parts"]
        by_part = {p["name"]: names[label, p["name"]] for p in parts}
        cells.append(_raw("# BEGIN QUESTION\n" + yaml.safe_dump({"name": question_name(label)}).strip()))
        cells.append(nbformat.v4.new_markdown_cell(f"## Exercise {numbers[label]} ({label})\n\n{texts[label]}"))
        for part in parts:
            var = by_part[part["name"]]
            unit = f" [{part['unit']}]" if part.get("unit") else ""
            prompt = (part.get("prompt") or part["name"]).rstrip(".")
            how = _how(part)
            stop = "" if prompt.endswith(("?", "!")) else "."
            text = f"`{var}`: {prompt}{unit}{stop} Your answer: {how}" + ("" if how.endswith("\n") else ".")
            cells.append(nbformat.v4.new_markdown_cell(text.strip()))
            cells.append(_raw("# BEGIN SOLUTION"))
            cells.append(nbformat.v4.new_code_cell(f"{var} = {solution_value(part)!r}  # SOLUTION"))
            cells.append(_raw("# END SOLUTION"))
        cells.append(_raw("# BEGIN TESTS"))
        args = [by_part[p["name"]] for p in parts]
        tight = tight_spec(spec, label)
        for part in parts:
            first = [by_part[part["name"]]] + [a for a in args if a != by_part[part["name"]]]
            cells.append(nbformat.v4.new_code_cell(_public_test(label, part, first, by_part)))
            if part["kind"] in TIGHT:
                cells.append(nbformat.v4.new_code_cell(_hidden_test(label, part, first, by_part, tight)))
        cells.append(_raw("# END TESTS"))
        cells.append(_raw("# END QUESTION"))
    cells.append(nbformat.v4.new_markdown_cell(
        f"## Submitting\n\nSave this notebook and hand it in as it is, `{chapter}.ipynb` (on Gradescope: upload "
        "it). The grader runs it from the top, so make sure it runs without errors from a fresh kernel."))
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    nb.metadata["language_info"] = {"name": "python"}
    return nb


# --- otter assign ----------------------------------------------------------------------------------------------------

def _otter(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    otter = Path(sys.executable).with_name("otter")
    if not otter.exists():
        raise FileNotFoundError(f"otter-grader is not installed beside {sys.executable}: environment.txt pins it "
                                "(make book or make test installs it)")
    result = subprocess.run([str(otter), *args], cwd=cwd, capture_output=True, text=True)
    if result.returncode:
        tail = "\n".join((result.stdout + result.stderr).strip().splitlines()[-15:])
        raise RuntimeError(f"otter {args[0]} failed in {cwd}; its last lines:\n{tail}")
    return result


def build(notebook: Path, out: Path = OUT, spec: dict | None = None) -> Path | None:
    """Write the chapter's assignment into ``out/NN-name/``; return that folder, or None if it has no spec.

    `spec` (the full spec) stands in for the one the chapter publishes, for chapters that publish none yet.
    """
    chapter = notebook.stem
    nb = nbformat.read(notebook, as_version=4)
    spec = spec if spec is not None else exercises.spec_of(nb)
    if spec is None:
        return None
    if spec.get("chapter") != chapter:
        raise ValueError(f"{notebook}: its spec is chapter {spec.get('chapter')!r}'s, not {chapter!r}'s")
    if spec.get("edition") != "full":
        raise ValueError(f"{notebook}: the published spec is the {spec.get('edition')!r} edition; the assignment "
                         "needs the full one (its keys are the reference solution)")
    master = master_notebook(chapter, spec, exercise_texts(nb))
    folder = out / chapter
    shutil.rmtree(folder, ignore_errors=True)
    (folder / "master").mkdir(parents=True)
    nbformat.write(master, folder / "master" / f"{chapter}.ipynb")
    (folder / "master" / SPEC_FILE).write_text(json.dumps(exercises.student_spec(spec), indent=1) + "\n",
                                               encoding="utf-8")
    (folder / "master" / "requirements.txt").write_text(requirement() + "\n", encoding="utf-8")
    _otter("assign", "--no-pdfs", f"{chapter}.ipynb", "dist", cwd=folder / "master")
    for edition in ("student", "autograder"):
        shutil.move(folder / "master" / "dist" / edition, folder / edition)
    (folder / "master" / "dist").rmdir()
    return folder


def autograder_zip(folder: Path) -> Path:
    """The autograder zip otter assign wrote into `folder`'s autograder/ (its name carries a timestamp)."""
    zips = sorted((folder / "autograder").glob(f"{folder.name}-autograder_*.zip"))
    if len(zips) != 1:
        raise FileNotFoundError(f"expected one autograder zip in {folder / 'autograder'}, found {len(zips)}")
    return zips[0]


# --- grading -------------------------------------------------------------------------------------------------------

def grade_one(submission: Path, autograder: Path) -> list[dict]:
    """Grade one submitted notebook with ``otter run``: a row (question, score, max_score) per question."""
    with tempfile.TemporaryDirectory() as tmp:
        _otter("run", "--no-logo", "-a", str(autograder.resolve()), "-o", tmp, str(submission.resolve()),
               cwd=Path(tmp))
        results = json.loads((Path(tmp) / "results.json").read_text(encoding="utf-8"))
    rows = [{"question": t["name"], "score": float(t.get("score") or 0.0), "max_score": float(t["max_score"])}
            for t in results["tests"] if "max_score" in t]
    if not rows:
        failure = next((t.get("output", "") for t in results["tests"]), "no results")
        raise RuntimeError(f"otter run graded nothing in {submission}: {failure}")
    return rows


def chapter_of(notebook: Path) -> str:
    """The assignment a submitted notebook answers: the name otter stored in it, else the file's name."""
    try:
        stored = json.loads(notebook.read_text(encoding="utf-8")).get("metadata", {}).get("otter", {})
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, AttributeError):
        stored = {}
    name = stored.get("assignment_name") if isinstance(stored, dict) else None
    return name if isinstance(name, str) and name else notebook.stem


@dataclass(frozen=True)
class Grades:
    """What `grade` found: the rows of ``grades.csv`` and the notebooks otter could not grade.

    Attributes
    ----------
    rows : tuple of dict
        student, chapter, question, score, max_score.
    failed : tuple of str
        Each notebook left out, with otter's reason.
    """

    rows: tuple[dict, ...]
    failed: tuple[str, ...]


def grade(submissions: Path, out: Path = OUT, jobs: int | None = None) -> Grades:
    """Grade every ``submissions/STUDENT/NN-name.ipynb`` and write ``submissions/grades.csv``.

    Parameters
    ----------
    submissions : Path
        An LMS export: one folder per student, each with the chapters' notebooks it submitted.
    out : Path, optional
        Where `build` wrote the assignments (default ``_build/assignments``).
    jobs : int, optional
        How many notebooks are graded at once (default: the number of CPUs, at most 4).

    Returns
    -------
    Grades
        The rows written to ``grades.csv`` and the notebooks otter could not grade (left out of it).

    Raises
    ------
    ValueError
        If `submissions` is not a folder, or a notebook answers no assignment built in `out`.
    """
    if not Path(submissions).is_dir():
        raise ValueError(f"SUBMISSIONS={submissions} is not a directory (expected DIR/STUDENT/NN-name.ipynb)")
    jobs = min(4, os.cpu_count() or 1) if jobs is None else jobs
    if not isinstance(jobs, int) or not 1 <= jobs <= 64:
        raise ValueError(f"jobs must be an integer from 1 to 64, got {jobs!r}")
    work = []
    for student in sorted(p for p in Path(submissions).iterdir() if p.is_dir()):
        for notebook in sorted(student.glob("*.ipynb")):
            chapter = chapter_of(notebook)
            folder = out / chapter
            if not (folder / "autograder").is_dir():
                raise ValueError(f"{notebook}: no assignment {chapter} in {out} (run make assignments)")
            work.append((student.name, chapter, notebook, autograder_zip(folder)))
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(grade_one, notebook, zip_path) for _, _, notebook, zip_path in work]
    rows, failed = [], []
    for (student, chapter, notebook, _), future in zip(work, futures):
        try:
            rows += [{"student": student, "chapter": chapter, **row} for row in future.result()]
        except RuntimeError as err:
            failed.append(f"{notebook}: {err}")
    with open(Path(submissions) / "grades.csv", "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, ["student", "chapter", "question", "score", "max_score"])
        writer.writeheader()
        writer.writerows(rows)
    return Grades(tuple(rows), tuple(failed))


def summary(rows) -> list[str]:
    """One line per student: the points scored out of those possible, over the chapters submitted."""
    by_student = defaultdict(list)
    for row in rows:
        by_student[row["student"]].append(row)
    lines = []
    for student, own in by_student.items():
        score = sum(float(r["score"]) for r in own)
        possible = sum(float(r["max_score"]) for r in own)
        chapters = sorted({r["chapter"] for r in own})
        lines.append(f"{student}: {score:g} / {possible:g} points ({', '.join(chapters)})")
    return lines


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    commands = parser.add_subparsers(dest="command", required=True)
    make = commands.add_parser("build", help="write the chapters' assignments into _build/assignments")
    make.add_argument("notebooks", nargs="*", type=Path)
    make.add_argument("--out", type=Path, default=OUT)
    make.add_argument("--spec", type=Path, help="a full spec standing in for the (one) chapter's own")
    marks = commands.add_parser("grade", help="grade DIR/STUDENT/NN-name.ipynb into DIR/grades.csv")
    marks.add_argument("submissions", type=Path)
    marks.add_argument("--out", type=Path, default=OUT)
    marks.add_argument("--jobs", type=int, default=None, help="notebooks graded at once (default: CPUs, at most 4)")
    args = parser.parse_args(argv)
    if args.command == "build":
        notebooks = args.notebooks or sorted((ROOT / "notebooks").glob("*.ipynb"))
        if args.spec and len(notebooks) != 1:
            parser.error("--spec stands in for one chapter's spec: name that one notebook")
        spec = json.loads(args.spec.read_text(encoding="utf-8")) if args.spec else None
        for notebook in notebooks:
            folder = build(notebook, args.out, spec)
            print(f"{notebook.stem}: " + (f"{folder}" if folder else "publishes no answer spec, no assignment"))
    else:
        grades = grade(args.submissions, args.out, args.jobs)
        for line in summary(grades.rows):
            print(line)
        for failure in grades.failed:
            print(f"not graded: {failure}", file=sys.stderr)
        sys.exit(1 if grades.failed else 0)


if __name__ == "__main__":
    main(sys.argv[1:])
