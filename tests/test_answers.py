"""Every exercise of every chapter has a checkable part, and its key is what the solution prints.

Read from the committed notebooks, independently of rovlib's builder: the exercises are the ``{exercise}``
directives' labels; the answers are the spec the chapter's last cell published (`rovlib.exercises.MIME`); the
value a solution prints is the text the chapter glued under the name its ``{eval}`` role shows. A number's key
must be one of those roles *inside its exercise's solution*, with the same text; a design's key setting must meet
its goal when the lab runs it (`rovlib.exercises.check`, which simulates); a choice's key and an expression's key
must check right, and the student spec, without any key, must give the same verdicts.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from rovlib import exercises as ex

from test_notebooks import CHAPTERS, glue_outputs, load

LABEL = re.compile(r"^:label:\s*(ex-[\w-]+)\s*$", re.MULTILINE)
SOLUTION = re.compile(r"^([`:]{3,})\{solution\}\s+(ex-[\w-]+)\n(.*?)\n\1\s*$", re.DOTALL | re.MULTILINE)
"""A solution block, to its closing fence of the same length (a ```` block may hold ``` code)."""
ROLE = re.compile(r"\{eval\}`prose\.([A-Za-z_]\w*)`")


def chapter(path: Path) -> tuple[list[str], dict[str, str], dict[str, str], dict | None]:
    """The chapter's exercise labels, its solutions' text by label, its glued texts, and its published spec."""
    cells = load(path)
    markdown = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    glued: dict[str, str] = {}
    for cell in cells:
        if cell["cell_type"] == "code":
            glued.update(glue_outputs(cell))
    spec = ex.spec_of({"cells": cells})
    solutions = {label: body for _, label, body in SOLUTION.findall(markdown)}
    return LABEL.findall(markdown), solutions, glued, spec


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_every_exercise_has_a_checkable_part(path):
    labels, _, _, spec = chapter(path)
    assert spec is not None, f"{path.name} publishes no answers (its last cell: rl.exercises.Answers(...).publish())"
    assert spec["chapter"] == path.stem
    published = {e["label"]: e for e in spec["exercises"]}
    assert sorted(published) == sorted(labels)
    assert all(published[label]["parts"] for label in labels)


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_each_number_key_is_what_its_solution_prints(path):
    _, solutions, glued, spec = chapter(path)
    if spec is None:
        pytest.fail(f"{path.name} publishes no answers")
    for exercise in spec["exercises"]:
        for part in exercise["parts"]:
            if part["kind"] != "number":
                continue
            shown = ROLE.findall(solutions.get(exercise["label"], ""))
            assert part["prose"] in shown, f"{exercise['label']}.{part['name']}: key {part['prose']} not in its solution"
            assert glued[part["prose"]] == part["key"]


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_keys_check_right_in_both_editions(path):
    _, _, _, spec = chapter(path)
    if spec is None:
        pytest.fail(f"{path.name} publishes no answers")
    student = ex.student_spec(spec)
    assert '"key"' not in json.dumps(student)
    for edition in (spec, student):
        ex.register(edition)
        for exercise in spec["exercises"]:
            keys = {p["name"]: p["key"] for p in exercise["parts"]}
            verdict = ex.check(exercise["label"], keys)
            assert verdict.correct, (edition["edition"], exercise["label"], verdict)
