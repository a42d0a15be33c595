"""The answer boxes under the exercises (book/_ext/answers.py, weblab/answers-page.js) in headless Chromium.

On every chapter page every ``.rov-answer`` mounts, one per exercise; each exercise's key, taken from the spec the
committed notebook published (`rovlib.exercises.spec_of`, read here, not from the page), checks right through
``el.rovAnswer.check`` and a wrong value does not; every verdict is the one `rovlib.exercises.check` gives in
Python on the same values (for a design, Python runs rovlib's lab and the page its engine). This runs on whichever
edition ``BOOK_HTML`` points at (``make test-student`` runs it on the student edition, whose pages hold no key).
A solved exercise stays solved after a reload and counts in the chapter's progress and in the sidebar; the boxes
work by keyboard, announce the verdict in a polite live region and fit a 390 px phone.

``test_student_edition_holds_no_key`` scans every file of the student edition for the keys. What it proves: no
embedded spec and no answer script holds a ``key`` field or a mistake's ``value``, and no exercise's HTML (its
statement and its box) holds the text of a number's or an expression's key. What it cannot prove: that a key's
digits appear nowhere else (a short key such as "0" or "8.0" is everywhere, and the prose may state the same number
for another reason), nor that the hashes cannot be searched: a reader who tries values finds the answer, as on
paper with the solution at the back.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

from rovlib import exercises as ex

from .conftest import BOOK_DIR
from .test_editions import student_html  # noqa: F401 - the student edition's fixture
from .test_labs import Page
from .test_offline_book import toc_pages

CHAPTERS = [d for d in toc_pages(BOOK_DIR / "_toc.yml") if (BOOK_DIR / f"{d}.ipynb").is_file()]
MOUNTED = ("() => [...document.querySelectorAll('div.rov-answer')].every(d => d.rovAnswer || d.dataset.state)"
           " && document.querySelectorAll('div.rov-answer').length > 0")


def notebook_spec(docname: str) -> dict:
    spec = ex.spec_of(json.loads((BOOK_DIR / f"{docname}.ipynb").read_text(encoding="utf-8")))
    if spec is None:
        pytest.fail(f"{docname}.ipynb publishes no answers (its last cell: rl.exercises.Answers(...).publish())")
    return spec


def key_values(exercise: dict) -> dict:
    """Each part's key as a reader gives it: the text for a number or an expression, an id or ids, a setting."""
    values = {}
    for part in exercise["parts"]:
        key = part["key"]
        values[part["name"]] = key if part["kind"] != "choice" or part["multiple"] else key[0]
    return values


def wrong_values(spec: dict, exercise: dict) -> dict:
    """Values that are not the key: a number or expression scaled, another option, a setting Python finds wrong."""
    values = key_values(exercise)
    for part in exercise["parts"]:
        name, key = part["name"], part["key"]
        if part["kind"] == "number":
            values[name] = f"{1.5 * float(key.replace(chr(0x2212), '-').rstrip('%')) + 1.0:.6g}"
        elif part["kind"] == "expression":
            values[name] = f"2*({key}) + 1"
        elif part["kind"] == "choice":
            others = [o["id"] for o in part["options"] if o["id"] not in key]
            values[name] = (others[:1] + key[1:] if others else key[:-1]) if part["multiple"] else others[0]
        else:
            values[name] = wrong_setting(spec, exercise, part)
    return values


def wrong_setting(spec: dict, exercise: dict, part: dict) -> dict:
    """A setting of the design part's controls, at a slider's end or a menu's option, that fails its goal in rovlib."""
    from rovlib.labs.settings import LABS

    lab = {p.name: p for p in LABS[part["lab"]].parameters}
    ex.register(spec)
    single = len(exercise["parts"]) == 1
    for control in part["controls"]:
        p = lab[control]
        for value in ((p.low, p.high) if p.options is None or not p.options else p.options):
            setting = {**part["key"], control: value}
            values = setting if single else {**key_values(exercise), part["name"]: setting}
            if not ex.check(exercise["label"], values).parts[exercise["parts"].index(part)].correct:
                return setting
    pytest.fail(f"{exercise['label']}.{part['name']}: no slider end fails the goal; give the test a wrong setting")


def python_verdict(spec: dict, label: str, values: Any) -> ex.Verdict:
    ex.register(spec)
    return ex.check(label, values)


@pytest.fixture(scope="module")
def pages(browser: Any, base_url: str) -> dict[str, Page]:
    opened: dict[str, Page] = {}
    yield opened
    for page in opened.values():
        page.context.close()


def open_chapter(pages: dict, browser: Any, base_url: str, docname: str) -> Page:
    if docname not in pages:
        page = Page.__new__(Page)
        page.context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
        page.errors, page.external = [], []

        def route(r: Any) -> None:
            if r.request.url.startswith(base_url):
                r.continue_()
            else:
                page.external.append(r.request.url)
                r.abort("blockedbyclient")

        page.context.route("**/*", route)
        page.page = page.context.new_page()
        page.page.on("console", lambda m: page.errors.append(m.text) if m.type == "error" else None)
        page.page.on("pageerror", lambda e: page.errors.append(f"uncaught: {e}"))
        page.page.goto(f"{base_url}{docname}.html", wait_until="load")
        page.page.wait_for_function(MOUNTED, timeout=60_000)
        pages[docname] = page
    return pages[docname]


def rov_check(page: Page, label: str, values: Any) -> dict:
    return page.page.evaluate("async ([label, values]) => { const el = document.querySelector("
                              "`div.rov-answer[data-exercise=\"${label}\"]`); return await el.rovAnswer.check(values); }",
                              [label, values])


@pytest.mark.parametrize("docname", CHAPTERS)
def test_every_exercise_has_a_mounted_box(pages: dict, browser: Any, base_url: str, docname: str) -> None:
    spec = notebook_spec(docname)
    page = open_chapter(pages, browser, base_url, docname)
    found = page.page.evaluate("""() => ({
      exercises: [...document.querySelectorAll('div.exercise.admonition')].map(e => e.id),
      boxes: [...document.querySelectorAll('div.rov-answer')].map(d => ({label: d.dataset.exercise,
        inside: d.closest('div.exercise') ? d.closest('div.exercise').id : null, state: d.dataset.state,
        parts: d.rovAnswer ? d.rovAnswer.parts : null})),
      edition: JSON.parse(document.getElementById('rov-answers').textContent).edition,
    })""")
    assert [b["label"] for b in found["boxes"]] == found["exercises"]
    assert all(b["inside"] == b["label"] for b in found["boxes"])
    published = {e["label"]: e for e in spec["exercises"]}
    for box in found["boxes"]:
        assert box["state"] == "ready", f"{box['label']}: {box['state']} (no part in the page's spec?)"
        exercise = published[box["label"]]
        assert [(p["name"], p["kind"], p["unit"]) for p in box["parts"]] == \
            [(p["name"], p["kind"], p["unit"]) for p in exercise["parts"]]
        if found["edition"] == "student":
            assert all("key" not in p for p in box["parts"]), box
        else:
            assert [p["key"] for p in box["parts"]] == [p["key"] for p in exercise["parts"]]
    assert not page.errors and not page.external, (page.errors, page.external)


@pytest.mark.parametrize("docname", CHAPTERS)
def test_keys_check_right_and_wrong_values_do_not(pages: dict, browser: Any, base_url: str, docname: str) -> None:
    spec = notebook_spec(docname)
    page = open_chapter(pages, browser, base_url, docname)
    for exercise in spec["exercises"]:
        label = exercise["label"]
        right = key_values(exercise)
        verdict = rov_check(page, label, right)
        assert verdict["correct"], (label, right, verdict)
        wrong = wrong_values(spec, exercise)
        verdict = rov_check(page, label, wrong)
        python = python_verdict(spec, label, wrong)
        assert not verdict["correct"], (label, wrong, verdict)
        assert [p["correct"] for p in verdict["parts"]] == [p.correct for p in python.parts], (label, wrong)
        assert verdict["feedback"] == python.feedback, (label, wrong, verdict["feedback"], python.feedback)
    assert not page.errors, page.errors


def test_solved_survives_a_reload_and_counts(browser: Any, base_url: str) -> None:
    docname = CHAPTERS[0]
    spec = notebook_spec(docname)
    exercise = spec["exercises"][0]
    context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
    try:
        page = context.new_page()
        page.goto(f"{base_url}{docname}.html", wait_until="load")
        page.wait_for_function(MOUNTED)
        box = f'div.rov-answer[data-exercise="{exercise["label"]}"]'
        page.evaluate(f"() => document.querySelector('.rov-answer-reset').click()")
        assert page.evaluate(f"() => document.querySelector('{box}').rovAnswer.solved") is False
        n = len(spec["exercises"])
        assert page.inner_text(".rov-answer-progress .rov-answer-count") == f"Exercises: 0 of {n} solved"
        page.evaluate(f"v => document.querySelector('{box}').rovAnswer.check(v)", key_values(exercise))
        page.reload(wait_until="load")
        page.wait_for_function(MOUNTED)
        assert page.evaluate(f"() => document.querySelector('{box}').rovAnswer.solved") is True
        assert page.inner_text(".rov-answer-progress .rov-answer-count") == f"Exercises: 1 of {n} solved"
        # another page's sidebar knows this chapter's count
        other = CHAPTERS[1] if len(CHAPTERS) > 1 else docname
        page.goto(f"{base_url}{other}.html", wait_until="load")
        page.wait_for_function("() => document.querySelector('.rov-answer-toc')")
        badges = page.evaluate("() => [...document.querySelectorAll('.rov-answer-toc')].map(b => "
                               "[b.closest('a').getAttribute('href'), b.textContent])")
        mine = [text for href, text in badges if href.split("#")[0].endswith(Path(docname).name + ".html")]
        assert mine == [f"1 of {n} solved"], badges
        page.goto(f"{base_url}{docname}.html", wait_until="load")
        page.wait_for_function(MOUNTED)
        page.click(".rov-answer-reset")
        assert page.evaluate(f"() => document.querySelector('{box}').rovAnswer.solved") is False
    finally:
        context.close()


def test_a_box_works_by_keyboard_and_announces_its_verdict_once(browser: Any, base_url: str) -> None:
    docname = CHAPTERS[0]
    spec = notebook_spec(docname)
    exercise = next(e for e in spec["exercises"] if e["parts"][0]["kind"] == "number")
    context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
    try:
        page = context.new_page()
        page.goto(f"{base_url}{docname}.html", wait_until="load")
        page.wait_for_function(MOUNTED)
        box = page.locator(f'div.rov-answer[data-exercise="{exercise["label"]}"]')
        field = box.locator("input[type=text]").first
        label_text = page.evaluate("i => document.querySelector(`label[for=\"${i.id}\"]`).textContent",
                                   field.element_handle())
        assert label_text == exercise["parts"][0]["prompt"]
        region = box.locator(".rov-answer-verdict")
        assert region.get_attribute("aria-live") == "polite" and region.get_attribute("role") == "status"
        field.focus()
        page.keyboard.type("123456789")
        page.keyboard.press("Enter")
        # One part: its verdict ("Not right."); several: the exercise's count ("Not yet: 0 of 3 right.").
        expected = "Not right" if len(exercise["parts"]) == 1 else f"Not yet: 0 of {len(exercise['parts'])} right"
        page.wait_for_function("([r, t]) => r.textContent.startsWith(t)", arg=[region.element_handle(), expected])
        page.keyboard.press("Tab")
        focused = page.evaluate("() => document.activeElement.className")
        assert "rov-answer" in focused or page.evaluate("() => document.activeElement.tagName") == "INPUT"
    finally:
        context.close()


@pytest.mark.parametrize("docname", CHAPTERS)
def test_boxes_fit_a_phone(browser: Any, base_url: str, docname: str) -> None:
    context = browser.new_context(viewport={"width": 390, "height": 844}, service_workers="block")
    try:
        page = context.new_page()
        if True:
            page.goto(f"{base_url}{docname}.html", wait_until="load")
            page.wait_for_function(MOUNTED)
            found = page.evaluate("""() => ({width: document.documentElement.scrollWidth,
              wide: [...document.querySelectorAll('.rov-answer *')].filter(e => e.getBoundingClientRect().right > 391)
                .map(e => e.className || e.tagName),
              small: [...document.querySelectorAll('.rov-answer button, .rov-answer input, .rov-answer select')]
                .filter(e => e.offsetParent !== null).map(e => e.getBoundingClientRect())
                .filter(r => r.width < 24 || r.height < 24).length})""")
            assert found["width"] <= 390 and not found["wide"], (docname, found)
            assert found["small"] == 0, (docname, found)
    finally:
        context.close()


_SPEC_SCRIPT = re.compile(r'<script type="application/json" id="rov-answers">(.*?)</script>', re.DOTALL)
_EXERCISE = re.compile(r'<div class="exercise admonition" id="(?P<label>ex-[\w-]+)">(?P<body>.*?)'
                       r'<div class="rov-answer"', re.DOTALL)


def test_student_edition_holds_no_key(student_html: Path) -> None:  # noqa: F811 - the fixture
    keys = {}
    for docname in CHAPTERS:
        for exercise in notebook_spec(docname)["exercises"]:
            for part in exercise["parts"]:
                if part["kind"] in ("number", "expression"):
                    keys.setdefault(exercise["label"], []).append(part["key"])
    found = []
    for path in student_html.rglob("*"):
        if not path.is_file() or path.suffix not in (".html", ".js", ".json", ".map", ".txt"):
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        name = path.relative_to(student_html).as_posix()
        for script in _SPEC_SCRIPT.findall(text):
            spec = json.loads(script)
            if spec["edition"] != "student":
                found.append(f"{name}: the {spec['edition']} edition's spec")
            for exercise in spec["exercises"]:
                for part in exercise["parts"]:
                    if "key" in part or any("value" in m for m in part.get("mistakes", [])):
                        found.append(f"{name}: {exercise['label']}.{part['name']}")
        if "rov-answers" in name and re.search(r'"key"\s*:', text):
            found.append(f"{name}: a key field")
        for match in _EXERCISE.finditer(text):
            # a reference ("Table 1", "Figure 2", "Eq. 10") names a number, not the answer
            body = re.sub(r"\b(?:Table|Figure|Eq\.|Exercise)\s+[\d.]+", "", match["body"])
            for key in keys.get(match["label"], []):
                if re.search(rf"(?<![\w.]){re.escape(key)}(?![\w.])", body):
                    found.append(f"{name}: {match['label']} shows its key {key!r}")
    assert not found, found


def _design_parts() -> list[tuple[str, str, str]]:
    found = []
    for docname in CHAPTERS:
        spec = ex.spec_of(json.loads((BOOK_DIR / f"{docname}.ipynb").read_text(encoding="utf-8")))
        for exercise in (spec or {}).get("exercises", []):
            found += [(docname, exercise["label"], p["name"]) for p in exercise["parts"] if p["kind"] == "design"]
    return found


@pytest.mark.parametrize("docname,label,name", _design_parts())
def test_a_design_box_takes_the_labs_setting(browser: Any, base_url: str, docname: str, label: str,
                                              name: str) -> None:
    """"Use the lab's setting" copies the chapter's lab's controls into the box; Check then runs the lab's engine
    on them (with the part's fixed values), and its verdict is rovlib's."""
    spec = notebook_spec(docname)
    exercise = next(e for e in spec["exercises"] if e["label"] == label)
    part = next(p for p in exercise["parts"] if p["name"] == name)
    context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
    try:
        page = context.new_page()
        page.goto(f"{base_url}{docname}.html", wait_until="load")
        page.wait_for_function(MOUNTED)
        lab = f'div.rov-lab[data-lab="{part["lab"]}"]'
        page.wait_for_function(f"() => document.querySelector('{lab}').rovLab")
        page.evaluate(f"v => document.querySelector('{lab}').rovLab.set(v)", part["key"])
        box = page.locator(f'div.rov-answer[data-exercise="{label}"]')
        box.get_by_role("button", name="Use the lab\u2019s setting").click()
        # The key names the controls it sets; the others stay at the lab's defaults, which the box copies too.
        shown = {c: box.locator(f'[data-control="{c}"]').input_value() for c in part["controls"]}
        for control, value in part["key"].items():
            if isinstance(value, bool):
                assert box.locator(f'[data-control="{control}"]').is_checked() is value, (control, shown)
            elif isinstance(value, str):
                assert shown[control] == value, (control, shown)
            else:
                assert float(shown[control]) == pytest.approx(value, rel=1e-9), (control, shown)
        values = {**key_values(exercise)}
        values.pop(name)
        for other, value in values.items():  # the other parts' keys, typed in their boxes
            target = box.locator(f'[data-part="{other}"]')
            if target.evaluate("e => e.tagName") == "INPUT":
                target.fill(str(value))
            else:
                for v in value if isinstance(value, list) else [value]:
                    target.locator(f'input[value="{v}"]').check()
        box.get_by_role("button", name="Check").click()
        page.wait_for_function("r => r.dataset.state === 'checked'", arg=box.element_handle())
        feedback = box.locator(".rov-answer-verdict").inner_text()
        assert feedback.startswith("Right"), feedback
    finally:
        context.close()


def test_on_paper_a_box_shows_its_prompts_and_units_and_no_button(browser: Any, base_url: str) -> None:
    docname = CHAPTERS[0]
    context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
    try:
        page = context.new_page()
        page.goto(f"{base_url}{docname}.html", wait_until="load")
        page.wait_for_function(MOUNTED)
        page.emulate_media(media="print")
        found = page.evaluate("""() => {
          const shown = e => e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
          const all = s => [...document.querySelectorAll(s)];
          return {buttons: all('.rov-answer button').filter(shown).length,
                  prompts: all('.rov-answer-part > label, .rov-answer-part > legend').filter(shown).length,
                  promptsAll: all('.rov-answer-part > label, .rov-answer-part > legend').length,
                  units: all('.rov-answer-unit').filter(shown).length, unitsAll: all('.rov-answer-unit').length};
        }""")
        assert found["buttons"] == 0 and found["prompts"] == found["promptsAll"] > 0, found
        assert found["units"] == found["unitsAll"], found
    finally:
        context.close()
