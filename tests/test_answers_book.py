"""book/_ext/answers.py in a small Sphinx build: a notebook page with exercises and a published answers spec.

The page is built (myst-nb, sphinx-exercise, no execution: the notebook's stored output is the spec) into both
editions. Checked against the spec the test writes with `rovlib.exercises.Answers`: one ``div.rov-answer`` inside
each exercise, the page's embedded spec (the full one, or `student_spec` of it with no key in clear), the design
part's lab defaults from `rovlib.labs.settings`, the chapters' index, the scripts served only where needed, and the
warnings for a spec and exercises that do not match (notes only with ``rov_answers_strict = False``).
"""

from __future__ import annotations

import io
import json
import re
import sys
from pathlib import Path

import nbformat
import pytest

import rovlib as rl
from rovlib import exercises
from rovlib.labs.settings import LABS

ROOT = Path(__file__).resolve().parents[1]
EXT = ROOT / "book" / "_ext"


def make_spec(extra_label: str | None = None) -> dict:
    prose = rl.Prose(glue=False)
    prose("t95", 21.34, ".1f")
    answers = exercises.Answers(prose, "00-demo", iterations=10)
    answers.number("ex-00-time", "t95", "t95", unit="s", prompt="t95")
    answers.design("ex-00-lab", "setting", lab="pid", fixed={"vehicle": "RRC"}, controls=["kp"],
                   goal=[("overshoot_pct", "<=", 100.0)], key={"kp": 13.3}, prompt="kp")
    if extra_label:
        answers.choice(extra_label, "pick", options={"a": "A", "b": "B"}, key="a", prompt="pick")
    return answers.publish(display=False)


def write_project(root: Path, spec: dict, strict: bool = True) -> None:
    (root / "conf.py").write_text(
        f"import sys\nsys.path.insert(0, {str(EXT)!r})\n"
        "extensions = ['myst_nb', 'sphinx_exercise', 'answers']\n"
        "nb_execution_mode = 'off'\nexclude_patterns = ['_build']\n"
        f"rov_answers_strict = {strict}\n", encoding="utf-8")
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_markdown_cell("# Demo\n\n```{exercise}\n:label: ex-00-time\nHow long?\n```\n\n"
                                      "```{solution} ex-00-time\nIt takes 21.3 s.\n```\n\n"
                                      "```{exercise}\n:label: ex-00-lab\nTune it.\n```\n"),
        nbformat.v4.new_code_cell("answers.publish()", outputs=[nbformat.v4.new_output(
            "display_data", data={exercises.MIME: spec, "text/plain": "2 exercises"})]),
    ]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, root / "00-demo.ipynb")
    (root / "index.md").write_text("# Book\n\n```{toctree}\n00-demo\n```\n", encoding="utf-8")


def build(root: Path, student: bool) -> tuple[Path, str]:
    from sphinx.application import Sphinx

    out = root / "_build" / ("student" if student else "full")
    warnings = io.StringIO()
    app = Sphinx(str(root), str(root), str(out / "html"), str(out / "doctrees"), "html", status=io.StringIO(),
                 warning=warnings, confoverrides={"hide_solutions": student}, freshenv=True)
    app.build()
    return out / "html", warnings.getvalue()


def embedded(page: str) -> dict:
    found = re.findall(r'<script type="application/json" id="rov-answers">(.*?)</script>', page, re.DOTALL)
    assert len(found) == 1
    return json.loads(found[0])


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> tuple[Path, dict]:
    root = tmp_path_factory.mktemp("answers-book")
    spec = make_spec()
    write_project(root, spec)
    return root, spec


def test_each_exercise_gets_one_box_and_the_page_its_spec(project) -> None:
    root, spec = project
    html_dir, warnings = build(root, student=False)
    page = (html_dir / "00-demo.html").read_text(encoding="utf-8")
    assert "rov-answers" not in warnings and "answers spec" not in warnings, warnings
    for label in ("ex-00-time", "ex-00-lab"):
        body = page.split(f'id="{label}"', 1)[1].split('<div class="solution', 1)[0]
        assert body.count('<div class="rov-answer" data-exercise="') == 1 and f'data-exercise="{label}"' in body
    served = embedded(page)
    design = served["exercises"][1]["parts"][0]
    assert design.pop("defaults") == {"kp": LABS["pid"].defaults("RRC")["kp"]}
    assert served == spec
    assert "rov-answers.js" in page and "answers.css" in page and "jsep" not in page  # no expression part
    index = (html_dir / "_static" / "weblab" / "rov-answers-index.src.js").read_text(encoding="utf-8")
    assert '{"page":"00-demo","chapter":"00-demo","labels":["ex-00-time","ex-00-lab"]}' in index
    assert '"edition":"full"' in index
    front = (html_dir / "index.html").read_text(encoding="utf-8")
    assert "rov-answers-index.js" in front and "rov-answers.js" not in front and 'id="rov-answers"' not in front


def test_the_student_edition_embeds_no_key(project) -> None:
    root, spec = project
    html_dir, _ = build(root, student=True)
    page = (html_dir / "00-demo.html").read_text(encoding="utf-8")
    served = embedded(page)
    served["exercises"][1]["parts"][0].pop("defaults")
    assert served == exercises.student_spec(spec)
    assert '"key"' not in page and "21.3 s" not in page  # nor the solution
    assert '"edition":"student"' in (html_dir / "_static" / "weblab" / "rov-answers-index.src.js").read_text()


@pytest.mark.parametrize("strict", [True, False])
def test_a_spec_that_does_not_match_its_exercises_is_a_warning(tmp_path: Path, strict: bool) -> None:
    spec = make_spec(extra_label="ex-00-other")
    spec["exercises"] = [e for e in spec["exercises"] if e["label"] != "ex-00-lab"]
    write_project(tmp_path, spec, strict=strict)
    _, warnings = build(tmp_path, student=False)
    expected = ["the answers spec names ex-00-other, which is no exercise of the page",
                "exercise ex-00-lab has no part in the answers spec"]
    for text in expected:
        assert (text in warnings) is strict, warnings


def test_bundle_refuses_a_module_form_a_classic_script_cannot_hold() -> None:
    sys.path.insert(0, str(EXT))
    import answers

    text = answers.bundle({"a.js": 'import {x} from "./answers.js";\nexport function f() { return x; }\n'}, "f();")
    assert "import" not in text and "export" not in text and "function f()" in text
    with pytest.raises(ValueError, match="no classic-script form"):
        answers.bundle({"b.js": 'import x from "jsep";\n'}, "")


def test_on_paper_each_exercise_lists_its_parts_and_no_key(project) -> None:
    from sphinx.application import Sphinx

    root, spec = project
    out = root / "_build" / "latex"
    app = Sphinx(str(root), str(root), str(out / "latex"), str(out / "doctrees"), "latex", status=io.StringIO(),
                 warning=io.StringIO(), freshenv=True)
    app.build()
    tex = next((out / "latex").glob("*.tex")).read_text(encoding="utf-8")
    number, design = (spec["exercises"][i]["parts"][0] for i in (0, 1))
    assert tex.count("Your answer") == 2
    assert "t95: \\_\\_\\_\\_\\_\\_\\_\\_ s" in tex
    assert "kp: a setting of the chapter\\textquotesingle{}s lab (kp)" in tex
    assert number["key"] not in tex.split("Your answer", 1)[1].split("end{itemize}", 1)[0]
    assert "13.3" not in tex
