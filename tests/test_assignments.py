"""The graded assignments (tools/assignments.py): built with otter assign, graded with otter run.

Two chapters are built into a temporary folder and four students' submissions graded, once per module (about
three minutes on two cores: otter executes each notebook). A chapter whose committed notebook publishes no answer
spec yet gets one here, built with `rovlib.exercises.Answers` from the texts the chapter glued, and stored as its last
code cell's output, where the chapters publish theirs.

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

import rovlib as rl
from rovlib import exercises

from test_notebooks import glue_outputs

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import assignments  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("otter", path=str(Path(sys.executable).parent)) is None,
                                reason="otter-grader is not installed (environment.txt pins it)")

CHAPTERS = ("01-heave-model", "02-feedback-linearization")


def _glued(nb) -> dict[str, str]:
    texts = {}
    for cell in nb.cells:
        if cell.cell_type == "code":
            texts.update(glue_outputs(cell))
    return texts


def _fixture_spec(chapter: str, glued: dict[str, str]) -> dict:
    """A full spec for a chapter that publishes none, from the numbers its solutions state."""
    prose = rl.Prose(glue=False)
    for name, text in glued.items():
        prose(name, text)
    answers = exercises.Answers(prose, chapter)
    if chapter == "01-heave-model":
        answers.number("ex-01-t95", "t95", "ans_t95_siri", unit="s", prompt="t95 of SIRI")
        answers.number("ex-01-depth", "lost", "ans_lost_siri", unit="m", prompt="the distance SIRI loses")
        answers.number("ex-01-heavy", "down", "ans_down", unit="m/s", prompt="terminal speed diving")
        answers.number("ex-01-heavy", "up", "ans_up", unit="m/s", prompt="terminal speed rising")
        answers.choice("ex-01-heavy", "helps", options={"a": "the dive", "b": "the ascent"}, key="a",
                       prompt="the imbalance helps", feedback={"b": "the extra weight pulls the vehicle down"})
    else:
        answers.design("ex-02-lambda", "setting", lab="flc", fixed={"vehicle": "RRC", "step": 8.0},
                       controls=("lam",), goal=[("peak_speed", "<=", 0.2)], key={"lam": 0.067},
                       prompt="a lambda that respects RRC's speed limit")
        answers.number("ex-02-lambda", "ts", "ans_ts_rrc", unit="s", prompt="the settling time at the largest")
        answers.expression("ex-02-speed-loop", "u", "c*w*abs(w) + m*(dwd + lam*(wd - w))",
                           symbols={"c": (10.0, 100.0), "m": (50.0, 500.0), "w": (-1.0, 1.0), "wd": (-1.0, 1.0),
                                    "dwd": (-0.1, 0.1), "lam": (0.05, 1.0)}, prompt="the speed law u", unit="N")
        answers.number("ex-02-mismatch", "kappa", "ans_kappa", unit="", prompt="the smallest kappa")
        answers.choice("ex-02-mismatch", "safe", options={"a": "yes", "b": "no"}, key="a",
                       prompt="is overestimating the mass safe?")
    return answers.publish(display=False)


def _notebook_with_spec(chapter: str, folder: Path) -> tuple[Path, dict]:
    """The committed chapter if it publishes its spec; else a copy whose last code cell publishes the fixture."""
    path = ROOT / "notebooks" / f"{chapter}.ipynb"
    nb = nbformat.read(path, as_version=4)
    spec = exercises.spec_of(nb)
    if spec is not None:
        return path, spec
    spec = _fixture_spec(chapter, _glued(nb))
    cell = nbformat.v4.new_code_cell("answers.publish()", metadata={"tags": ["remove-input", "remove-output"]})
    cell.outputs = [nbformat.v4.new_output("display_data", data={exercises.MIME: spec, "text/plain": "answers"})]
    nb.cells.append(cell)
    copy = folder / path.name
    nbformat.write(nb, copy)
    return copy, spec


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
    sources = tmp_path_factory.mktemp("chapters")
    out = tmp_path_factory.mktemp("assignments")
    result = {}
    for chapter in CHAPTERS:
        notebook, spec = _notebook_with_spec(chapter, sources)
        result[chapter] = (assignments.build(notebook, out), spec)
    return out, result


@pytest.fixture(scope="module")
def graded(built, tmp_path_factory):
    """grades.csv of four students: the reference, blank, a unit slip (mm for m) and near misses."""
    out, chapters = built
    submissions = tmp_path_factory.mktemp("export")
    for chapter, (folder, spec) in chapters.items():
        for student, edition in (("reference", "autograder"), ("blank", "student")):
            (submissions / student).mkdir(exist_ok=True)
            shutil.copy(folder / edition / f"{chapter}.ipynb", submissions / student)
        keys = {p["name"]: _answer(p) for e in spec["exercises"] for p in e["parts"]}
        student = folder / "student" / f"{chapter}.ipynb"
        if chapter == "01-heave-model":
            # 1.18 m typed as 1180 with no unit: right in mm, not counted
            # (saved under another name, as an LMS may: the notebook's own metadata names its assignment)
            _submit(student, {**keys, "lost": float(keys["lost"].split()[0]) * 1000}, submissions / "slip" /
                    f"{chapter} (1).ipynb")
            (submissions / "broken").mkdir()
            (submissions / "broken" / f"{chapter}.ipynb").write_text("not a notebook", encoding="utf-8")
            # 2.8 s for 2.7 s: within the book's tolerance (one step either side), not the hidden test's
            t95 = float(keys["t95"].split()[0]) + float(next(p["q"] for e in spec["exercises"] for p in e["parts"]
                                                              if p["name"] == "t95"))
            _submit(student, {**keys, "t95": f"{t95:.1f} s"}, submissions / "close" / f"{chapter}.ipynb")
        else:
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


def test_a_unit_slip_scores_what_the_other_questions_are_worth(graded):
    rows, chapters = graded[0].rows, graded[2]
    spec = chapters["01-heave-model"][1]
    others = sum(_points(e) for e in spec["exercises"] if e["label"] != "ex-01-depth")
    assert _score(rows, "slip", "01-heave-model") == (others, others + 1.0)
    assert _score(rows, "slip", "01-heave-model", "ex_01_depth")[0] == 0.0


def test_the_hidden_tests_hold_numbers_and_expressions_tighter(graded):
    rows, chapters = graded[0].rows, graded[2]
    for chapter, question in (("01-heave-model", "ex_01_t95"), ("02-feedback-linearization", "ex_02_speed_loop")):
        spec = chapters[chapter][1]
        total = sum(_points(e) for e in spec["exercises"])
        assert _score(rows, "close", chapter, question) == (0.5, 1.0)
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
