"""A chapter live in JupyterLab, as a student opens it: it runs, its prose reads like the book's, its lab responds.

JupyterLab (the project's environment, with jupyterlab-myst) is started on 127.0.0.1 on a copy of the chapters, so
that nothing the test does is saved into the repository. The suite's Chromium opens chapter 2, runs all cells from the menu and
waits for the kernel to finish. Then:

* no rendered Markdown cell shows MyST source: no ``{glue``, ``{eval}``, ``:::{`` or ``{exercise}`` text;
* every number the prose states (the notebook's ``{eval}`prose.name``` roles, evaluated again in this run's kernel)
  is in the rendered text, and the built HTML book shows the same numbers;
* moving the lab's first slider with the keyboard changes its readout.
"""

from __future__ import annotations

import ast
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .conftest import BOOK_DIR, HTML_DIR, SCREENSHOTS, unavailable
from .test_editions import page_text

pytestmark = pytest.mark.one_edition  # the same in both editions: see conftest.ONE_EDITION

CHAPTER = "02-feedback-linearization"
RUN_TIMEOUT_S = 300
START_TIMEOUT_S = 120
RAW_MARKUP = ("{glue", "{eval}", ":::{", "```{", "{exercise}", "{solution}", "{doc}`", "{ref}`")
_ROLE = re.compile(r"\{eval\}`([^`]+)`")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stated_numbers(notebook: Path) -> list[tuple[str, str]]:
    """``(expression, text)`` of every inline role of the notebook, as its committed run stored them."""
    cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
    found = []
    for cell in cells:
        if cell["cell_type"] != "markdown":
            continue
        stored = {u["expression"]: u["result"] for u in cell["metadata"].get("user_expressions", [])}
        for expression in _ROLE.findall("".join(cell["source"])):
            found.append((expression, ast.literal_eval(stored[expression]["data"]["text/plain"])))
    return found


FULL_EDITION = BOOK_DIR / "_build" / "html"


@pytest.fixture(scope="module")
def jupyterlab(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """JupyterLab serving a copy of ``notebooks/`` on 127.0.0.1; yields the URL of the chapter, token included."""
    if HTML_DIR != FULL_EDITION.resolve():
        pytest.skip("the JupyterLab test runs with the full edition (make test); "
                    "this run checks another edition's pages")
    if shutil.which("jupyter", path=str(Path(sys.executable).parent)) is None:
        unavailable("JupyterLab test: jupyter is not installed in this environment; `make test` installs it")
    root = tmp_path_factory.mktemp("lab")
    shutil.copytree(BOOK_DIR / "notebooks", root / "notebooks")
    settings = root / "settings" / "@jupyterlab" / "notebook-extension"
    settings.mkdir(parents=True)
    # every cell in the page, not only those scrolled into view, so that all rendered Markdown can be read
    (settings / "tracker.jupyterlab-settings").write_text(json.dumps({"windowingMode": "none"}))
    apputils = root / "settings" / "@jupyterlab" / "apputils-extension"
    apputils.mkdir(parents=True)
    # no question about Jupyter news over the chapter (and no request for them)
    (apputils / "notification.jupyterlab-settings").write_text(json.dumps({"fetchNews": "false"}))
    port, token = _free_port(), os.urandom(12).hex()
    env = {**os.environ, "JUPYTERLAB_SETTINGS_DIR": str(root / "settings"),
           "JUPYTERLAB_WORKSPACES_DIR": str(root / "workspaces"), "JUPYTER_RUNTIME_DIR": str(root / "runtime"),
           "PYTHONPATH": os.pathsep.join(filter(None, [str(BOOK_DIR), os.environ.get("PYTHONPATH")]))}
    command = [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--allow-root", "--ip=127.0.0.1",
               f"--port={port}", f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root / 'notebooks'}",
               "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]
    log = (root / "jupyterlab.log").open("w")
    server = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + START_TIMEOUT_S
    while True:
        try:
            urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2).close()
            break
        except OSError:
            if server.poll() is not None or time.monotonic() > deadline:
                server.kill()
                pytest.fail(f"JupyterLab did not start: {(root / 'jupyterlab.log').read_text()[-2000:]}")
            time.sleep(0.5)
    yield f"{base}/lab/tree/{CHAPTER}.ipynb?token={token}"
    server.terminate()
    try:
        server.wait(timeout=20)
    except subprocess.TimeoutExpired:
        server.kill()
    log.close()


@pytest.fixture(scope="module")
def ran(jupyterlab: str, browser: Any) -> Iterator[Any]:
    """The chapter open in Chromium (the suite's browser) after Run > Run All Cells has finished."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.set_default_timeout(RUN_TIMEOUT_S * 1000)
    page.goto(jupyterlab)
    page.wait_for_selector(".jp-Notebook .jp-MarkdownCell", state="attached")
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", state="attached")
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_role("menuitem", name="Run All Cells", exact=True).click()
    count = page.locator(".jp-Notebook .jp-CodeCell").count()
    # a cell's prompt shows [n]: once it ran; [*]: while queued or running
    page.wait_for_function(
        """(count) => { const p = [...document.querySelectorAll('.jp-Notebook .jp-CodeCell .jp-InputPrompt')];
               return p.length === count && p.every(e => /\\[\\d+\\]/.test(e.textContent)); }""",
        arg=count, timeout=RUN_TIMEOUT_S * 1000)
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", state="attached")
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOTS / f"jupyterlab-{CHAPTER}.png"))
    yield page
    context.close()


def rendered_markdown(page: Any) -> list[str]:
    """The text of every Markdown cell as jupyterlab-myst rendered it (folded solutions included)."""
    return page.eval_on_selector_all(".jp-Notebook .jp-MarkdownCell .jp-InputArea > .myst",
                                     "els => els.map(e => e.textContent)")


def test_every_cell_ran_without_error(ran: Any) -> None:
    errors = ran.eval_on_selector_all(".jp-Notebook .jp-OutputArea-output[data-mime-type*='error']",
                                      "els => els.map(e => e.innerText.slice(0, 300))")
    assert errors == []


def test_prose_shows_no_myst_source(ran: Any) -> None:
    texts = rendered_markdown(ran)
    assert len(texts) >= 20
    raw = [(t[:80], m) for t in texts for m in RAW_MARKUP if m in t]
    assert raw == []


def test_prose_states_every_number_as_the_book_does(ran: Any) -> None:
    numbers = stated_numbers(BOOK_DIR / "notebooks" / f"{CHAPTER}.ipynb")
    assert len(numbers) >= 20
    live = " ".join(" ".join(t.split()) for t in rendered_markdown(ran))
    missing_live = [(e, t) for e, t in numbers if t not in live]
    assert missing_live == []
    html = HTML_DIR / "notebooks" / f"{CHAPTER}.html"
    if not html.is_file():
        unavailable(f"JupyterLab test: no built book at {HTML_DIR}; `make test` builds it")
    book = page_text(html)
    assert [(e, t) for e, t in numbers if t not in book] == []


def test_lab_slider_moves_the_readout(ran: Any) -> None:
    lab = ran.locator(".jp-Notebook .widget-vbox").filter(has=ran.locator(".widget-slider")).first
    lab.scroll_into_view_if_needed()
    readout = lab.locator(".widget-html").last
    before = readout.inner_text()
    assert "overshoot" in before.lower()
    handle = lab.locator(".widget-slider .noUi-handle").first
    handle.focus()
    for _ in range(5):
        handle.press("ArrowRight")
    ran.wait_for_function("([el, text]) => el.innerText !== text", arg=[readout.element_handle(), before],
                          timeout=60_000)
    assert readout.inner_text() != before
    ran.screenshot(path=str(SCREENSHOTS / f"jupyterlab-{CHAPTER}-lab.png"))
