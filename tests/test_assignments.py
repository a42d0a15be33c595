"""The graded assignments (tools/assignments.py): built with otter assign, graded with otter run.

Two chapters are built, from the answer specs their committed notebooks publish, into a temporary folder, and an
export of five students graded, once per module (four to six minutes on two cores: otter executes each notebook).

The oracle of every score is the spec itself: each checkable part is worth one point (a number or an expression
half for its public test, half for its hidden one), so a question is worth as many points as its exercise has parts.
"""

from __future__ import annotations

import json
import re
import shutil
import sys
from pathlib import Path

import nbformat
import pytest

from rovlib import exercises

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import assignments  # noqa: E402

CHAPTERS = ("01-heave-model", "02-feedback-linearization")


def _chapter(chapter: str) -> tuple[Path, dict]:
    """The committed chapter and the full spec its last code cell published."""
    path = ROOT / "notebooks" / f"{chapter}.ipynb"
    spec = exercises.spec_of(nbformat.read(path, as_version=4))
    assert spec is not None, f"{path.name} publishes no answer spec"
    return path, spec


def _mistake(spec: dict, name: str, about: str = "") -> str:
    """The value of a foreseeable mistake of part `name` whose feedback mentions `about` (the full spec has it)."""
    part = next(p for e in spec["exercises"] for p in e["parts"] if p["name"] == name)
    return next(m["value"] for m in part["mistakes"] if about in m["feedback"])


def _points(exercise: dict) -> float:
    return float(len(exercise["parts"]))


def _answer(part: dict):
    """The key as a student would type it, written here from the spec (not by the tool under test)."""
    if part["kind"] == "number":
        return f"{part['key']} {part['unit']}".strip()
    if part["kind"] == "choice":
        return part["key"] if part["multiple"] else part["key"][0]
    return part["key"]


def _submit(student_notebook: Path, answers: dict[str, object], target: Path) -> None:
    """A student's notebook with the answer cells filled in (``name = ...`` -> ``name = value``)."""
    nb = nbformat.read(student_notebook, as_version=4)
    for cell in nb.cells:
        found = re.fullmatch(r"(\w+) = \.\.\.", cell.source.strip())
        if cell.cell_type == "code" and found and found[1] in answers:
            cell.source = f"{found[1]} = {answers[found[1]]!r}"
    target.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, target)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The two chapters' assignments: {chapter: (folder, full spec)}."""
    out = tmp_path_factory.mktemp("assignments")
    result = {}
    for chapter in CHAPTERS:
        notebook, spec = _chapter(chapter)
        result[chapter] = (assignments.build(notebook, out), spec)
    return out, result


@pytest.fixture(scope="module")
def graded(built, tmp_path_factory):
    """grades.csv of an export: the reference, blank, known mistakes, near misses and a file that is no notebook."""
    out, chapters = built
    submissions = tmp_path_factory.mktemp("export")
    for chapter, (folder, spec) in chapters.items():
        for student, edition in (("reference", "autograder"), ("blank", "student")):
            (submissions / student).mkdir(exist_ok=True)
            shutil.copy(folder / edition / f"{chapter}.ipynb", submissions / student)
        keys = {p["name"]: _answer(p) for e in spec["exercises"] for p in e["parts"]}
        student = folder / "student" / f"{chapter}.ipynb"
        if chapter == "01-heave-model":
            # known mistakes: the lost distance in mm typed with no unit (right in mm, not counted), and t95 with
            # the thrust in kgf for N; saved under another name, as an LMS may (the notebook's metadata names it)
            slip = {"lost": float(keys["lost"].split()[0]) * 1000, "t95": _mistake(spec, "t95", "kgf")}
            _submit(student, {**keys, **slip}, submissions / "slip" / f"{chapter} (1).ipynb")
            (submissions / "broken").mkdir()
            (submissions / "broken" / f"{chapter}.ipynb").write_text("not a notebook", encoding="utf-8")
            # one step of the last digit off the key: within the book's tolerance, not the hidden test's
            step = float(next(p["q"] for e in spec["exercises"] for p in e["parts"] if p["name"] == "t95"))
            t95 = f"{float(keys['t95'].split()[0]) + step:.1f} s"
            _submit(student, {**keys, "t95": t95}, submissions / "close" / f"{chapter}.ipynb")
        else:
            # a known wrong law: a one-part question lost whole
            _submit(student, {**keys, "u": _mistake(spec, "u")}, submissions / "slip" / f"{chapter}.ipynb")
            # the law times (1 + 1e-7): equal at the book's six digits, not at the hidden test's nine
            _submit(student, {**keys, "u": f"({keys['u']})*1.0000001"}, submissions / "close" / f"{chapter}.ipynb")
    grades = assignments.grade(submissions, out)
    rows = grades.rows
    with open(submissions / "grades.csv", encoding="utf-8") as f:
        header = f.readline().strip()
    return grades, header, chapters


def _score(rows, student, chapter=None, question=None):
    own = [r for r in rows if r["student"] == student and chapter in (None, r["chapter"])
           and question in (None, r["question"])]
    assert own, (student, chapter, question)
    return sum(float(r["score"]) for r in own), sum(float(r["max_score"]) for r in own)


def test_layout(built):
    _, chapters = built
    for chapter, (folder, _) in chapters.items():
        assert (folder / "student" / f"{chapter}.ipynb").is_file()
        assert (folder / "autograder" / f"{chapter}.ipynb").is_file()
        assert assignments.autograder_zip(folder).is_file()
        student = json.loads((folder / "student" / assignments.SPEC_FILE).read_text(encoding="utf-8"))
        assert student["edition"] == "student"


def test_one_question_per_exercise_one_answer_cell_per_part(built):
    _, chapters = built
    for chapter, (folder, spec) in chapters.items():
        nb = nbformat.read(folder / "student" / f"{chapter}.ipynb", as_version=4)
        answer_cells = [c.source.strip() for c in nb.cells if "otter_answer_cell" in c.metadata.get("tags", [])]
        parts = [p["name"] for e in spec["exercises"] for p in e["parts"]]
        assert answer_cells == [f"{name} = ..." for name in parts]
        checks = re.findall(r'grader\.check\("(\w+)"\)', "\n".join(c.source for c in nb.cells))
        assert checks == [e["label"].replace("-", "_") for e in spec["exercises"]]
        # numbered as the book numbers them: chapter.k in the order of the chapter's page
        page = nbformat.read(ROOT / "notebooks" / f"{chapter}.ipynb", as_version=4)
        labels = re.findall(r"^:label:\s*(ex-[\w-]+)", "\n".join(c.source for c in page.cells
                                                                 if c.cell_type == "markdown"), re.M)
        book = {label: f"{int(chapter[:2])}.{k}" for k, label in enumerate(labels, 1)}
        headings = [c.source.split("\n")[0] for c in nb.cells if c.source.startswith("## Exercise")]
        assert headings == [f"## Exercise {book[e['label']]} ({e['label']})" for e in spec["exercises"]]


def _texts(folder: Path) -> str:
    return "\n".join(p.read_text(encoding="utf-8") for p in sorted(folder.rglob("*")) if p.is_file()
                     and p.suffix in (".ipynb", ".py", ".json"))


def _key_patterns(part: dict) -> list[str]:
    if part["kind"] == "number":
        texts = {part["key"], repr(float(part["key"]))}
        return [rf"(?<![\w.]){re.escape(t)}(?![\w.])" for t in texts]
    if part["kind"] == "expression":
        return [re.escape(part["key"]), re.escape(part["key"].replace(" ", ""))]
    if part["kind"] == "design":
        return [re.escape(repr(part["key"])), re.escape(json.dumps(part["key"]))]
    return [re.escape(repr(solution)) + r"\s*#" for solution in part["key"]]


def test_the_student_edition_holds_no_key(built):
    _, chapters = built
    for chapter, (folder, spec) in chapters.items():
        student, autograder = _texts(folder / "student"), _texts(folder / "autograder")
        for exercise in spec["exercises"]:
            for part in exercise["parts"]:
                patterns = _key_patterns(part)
                where = f"{chapter} {exercise['label']}.{part['name']}"
                assert not any(re.search(p, student) for p in patterns), f"{where}: its key is in student/"
                # the scan would find it: the reference solution (autograder/) states every key
                assert any(re.search(p, autograder) for p in patterns if "#" not in p) or part["kind"] == "choice", \
                    where
        tests = _texts(folder / "student" / "tests")
        assert "hidden=True" not in tests and '"key"' not in tests


def test_grades_csv_has_the_columns(graded):
    _, header, _ = graded
    assert header == "student,chapter,question,score,max_score"


def test_the_reference_solutions_score_full_marks(graded):
    rows, chapters = graded[0].rows, graded[2]
    for chapter, (_, spec) in chapters.items():
        for exercise in spec["exercises"]:
            question = exercise["label"].replace("-", "_")
            assert _score(rows, "reference", chapter, question) == (_points(exercise), _points(exercise))


def test_the_blank_notebooks_score_zero(graded):
    rows, chapters = graded[0].rows, graded[2]
    for chapter, (_, spec) in chapters.items():
        assert _score(rows, "blank", chapter) == (0.0, sum(_points(e) for e in spec["exercises"]))


def test_a_known_mistake_scores_what_the_rest_is_worth(graded):
    rows, chapters = graded[0].rows, graded[2]
    spec = chapters["02-feedback-linearization"][1]
    others = sum(_points(e) for e in spec["exercises"] if e["label"] != "ex-02-speed-loop")
    assert _score(rows, "slip", "02-feedback-linearization") == (others, others + 1.0)
    assert _score(rows, "slip", "02-feedback-linearization", "ex_02_speed_loop") == (0.0, 1.0)


def test_a_unit_slip_loses_its_part_and_nothing_else(graded):
    rows, chapters = graded[0].rows, graded[2]
    spec = chapters["01-heave-model"][1]
    total = sum(_points(e) for e in spec["exercises"])
    assert _score(rows, "slip", "01-heave-model") == (total - 2.0, total)
    for exercise in spec["exercises"]:
        question, points = exercise["label"].replace("-", "_"), _points(exercise)
        lost = 1.0 if question in ("ex_01_depth", "ex_01_t95") else 0.0
        assert _score(rows, "slip", "01-heave-model", question) == (points - lost, points)


def test_the_hidden_tests_hold_numbers_and_expressions_tighter(graded):
    rows, chapters = graded[0].rows, graded[2]
    for chapter, label in (("01-heave-model", "ex-01-t95"), ("02-feedback-linearization", "ex-02-speed-loop")):
        spec = chapters[chapter][1]
        total = sum(_points(e) for e in spec["exercises"])
        points = _points(next(e for e in spec["exercises"] if e["label"] == label))
        assert _score(rows, "close", chapter, label.replace("-", "_")) == (points - 0.5, points)
        assert _score(rows, "close", chapter) == (total - 0.5, total)


def test_the_summary_has_one_line_per_student(graded):
    rows, chapters = graded[0].rows, graded[2]
    lines = assignments.summary(rows)
    assert [line.split(":")[0] for line in lines] == ["blank", "close", "reference", "slip"]
    total = sum(_points(e) for _, spec in chapters.values() for e in spec["exercises"])
    assert lines[2] == f"reference: {total:g} / {total:g} points (01-heave-model, 02-feedback-linearization)"


def test_a_notebook_otter_cannot_grade_is_reported_and_the_others_graded(graded):
    grades = graded[0]
    assert len(grades.failed) == 1 and "broken" in grades.failed[0]
    assert {r["student"] for r in grades.rows} == {"blank", "close", "reference", "slip"}


def test_bad_arguments_are_refused_before_any_work(tmp_path):
    with pytest.raises(ValueError, match="SUBMISSIONS"):
        assignments.grade(tmp_path / "missing")
    with pytest.raises(ValueError, match="jobs must be an integer from 1 to 64"):
        assignments.grade(tmp_path, jobs=0)
    (tmp_path / "alice").mkdir()
    (tmp_path / "alice" / "99-nothing.ipynb").write_text("{}", encoding="utf-8")
    with pytest.raises(ValueError, match="no assignment 99-nothing"):
        assignments.grade(tmp_path, out=tmp_path / "assignments")


def test_answer_variables_avoid_the_notebooks_own_names():
    spec = {"exercises": [{"label": "ex-09-a", "parts": [{"name": "np"}, {"name": "lam"}]},
                          {"label": "ex-09-b", "parts": [{"name": "lam"}, {"name": "t"}]}]}
    assert assignments.answer_names(spec) == {("ex-09-a", "np"): "ex_09_a_np", ("ex-09-a", "lam"): "ex_09_a_lam",
                                              ("ex-09-b", "lam"): "ex_09_b_lam", ("ex-09-b", "t"): "t"}
