"""rovlib installs and runs on its own: without the book's tools, from pip in a bare venv, and on Colab.

The fast test here runs everywhere: with myst-nb absent, a chapter's `Prose` keeps its texts. The slow ones build
fresh virtual environments from the package registry (the wheels may come from pip's cache) and execute chapters in
them with nbclient, outside the repository, so that nothing of the book's environment or of the work tree is
imported. They run when ``ROVLIB_INSTALL_TESTS=1`` (``make test-install``, which CI runs) and skip otherwise:

* a bare venv with only ``pip install <repository>`` and the kernel (ipykernel, nbclient): every chapter runs to
  its end, without myst-nb, and every ``{eval}`prose.name``` role of its Markdown evaluates where the Markdown
  stands, as jupyterlab-myst evaluates it;
* a chapter opened as Colab opens it: copied alone into an empty folder, in a venv with no rovlib, with a stand-in
  ``google.colab`` importable; its first cell (``tools/colab_cell.py``) installs rovlib from a clone of this
  repository (the configured URL replaced by the clone's ``file://`` URL) and the chapter runs to its end.
"""

from __future__ import annotations

import ast
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import venv
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import rovlib as rl

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "notebooks").glob("*.ipynb"))
RUN = os.environ.get("ROVLIB_INSTALL_TESTS", "").strip().lower() not in ("", "0", "false", "no")
slow = pytest.mark.skipif(not RUN, reason="builds virtual environments: set ROVLIB_INSTALL_TESTS=1 "
                                          "(make test-install, which CI runs)")
ROLE = re.compile(r"\{eval\}`([^`]+)`")
QUOTED = re.compile(r"^([\"'])(.*)\1$")  # jupyterlab-myst's rule for a text/plain result

# Runs in the fresh venv: executes a notebook with nbclient in that venv's own kernel, evaluates each Markdown
# cell's inline roles at its place in the run (as jupyterlab-myst does), and reports what the kernel imported.
RUNNER = '''
import json, re, sys
import nbformat
from nbclient import NotebookClient

path, report = sys.argv[1], sys.argv[2]
nb = nbformat.read(path, as_version=4)
client = NotebookClient(nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": sys.argv[3]}})
roles = {}
with client.setup_kernel():
    for index, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            client.execute_cell(cell, index)
        elif cell.cell_type == "markdown":
            keys = {str(i): e for i, e in enumerate(re.findall(r"\\{eval\\}`([^`]+)`", cell.source))}
            if keys:
                msg = client.kc.execute("", silent=True, store_history=False, user_expressions=keys)
                results = client.wait_for_reply(msg)["content"]["user_expressions"]
                for key, expression in keys.items():
                    result = results[key]
                    roles[expression] = (result["data"]["text/plain"] if result["status"] == "ok"
                                         else result["status"] + ": " + result.get("evalue", ""))
    probe = nbformat.v4.new_code_cell(
        "import importlib.util, sys, rovlib\\n"
        "print(sys.executable); print(rovlib.__file__); print(importlib.util.find_spec('myst_nb') is not None)")
    nb.cells.append(probe)
    client.execute_cell(probe, len(nb.cells) - 1)
executable, rovlib_file, myst_nb = "".join(o.get("text", "") for o in probe.outputs).split()
with open(report, "w") as f:
    json.dump({"roles": roles, "executable": executable, "rovlib": rovlib_file, "myst_nb": myst_nb == "True"}, f)
'''


def test_prose_keeps_its_texts_without_myst_nb(monkeypatch):
    monkeypatch.setitem(sys.modules, "myst_nb", None)  # import myst_nb now raises ImportError
    prose = rl.Prose()
    prose("depth", 7.996, ".1f")
    assert prose.depth == "8.0"
    assert prose.names == ("depth",)


@pytest.mark.parametrize("plain, shown", [
    (repr("0.69"), True),
    (repr(" (RRC's PID has none)"), True),  # Python quotes a text with an apostrophe with double quotes
    (repr(0.69), False),                     # a number, not a text
    (repr("a\nb"), False),                   # an escape: the reader would see the backslash
    (repr("it's \"x\""), False),
])
def test_a_role_counts_as_text_only_when_jupyterlab_myst_shows_that_text(plain, shown):
    assert shown_as_its_text(plain) is shown


def load_colab_cell():
    """tools/colab_cell.py as a module."""
    spec = importlib.util.spec_from_file_location("colab_cell", ROOT / "tools" / "colab_cell.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def make_venv(path: Path, *packages: str) -> Path:
    """A fresh venv at `path` with `packages` installed by pip; its python."""
    venv.EnvBuilder(with_pip=True, clear=True).create(path)
    python = path / "bin" / "python"
    # a current pip, as Colab has: the pip that venv bundles with Python 3.11 rejects git+file:/// requirements
    subprocess.run([python, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--upgrade", "pip"],
                   check=True, env=clean_env(path), cwd=path)
    subprocess.run([python, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", *packages],
                   check=True, env=clean_env(path), cwd=path)
    return python


def clean_env(venv_path: Path, extra_path: Path | None = None) -> dict[str, str]:
    """The environment of a process in `venv_path`: none of the book's venv, the work tree or the user's Jupyter."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME") and not k.startswith("JUPYTER")}
    env["PATH"] = f"{venv_path / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(venv_path)
    env["JUPYTER_PREFER_ENV_PATH"] = "1"  # the venv's own python3 kernel, not one of the user's kernelspecs
    env["JUPYTER_DATA_DIR"] = str(venv_path / "jupyter-data")
    env["MPLBACKEND"] = "agg"
    if extra_path is not None:
        env["PYTHONPATH"] = str(extra_path)
    return env


def run_chapter(python: Path, notebook: Path, workdir: Path, extra_path: Path | None = None) -> dict:
    """Execute `notebook` with nbclient in the venv of `python`, in `workdir`; the runner's report."""
    runner = workdir / "_run_chapter.py"
    runner.write_text(RUNNER, encoding="utf-8")
    report = workdir / f"{notebook.stem}.json"
    done = subprocess.run([python, runner, notebook, report, workdir], cwd=workdir, capture_output=True, text=True,
                          env=clean_env(python.parents[1], extra_path))
    assert done.returncode == 0, f"{notebook.name} stopped:\n{done.stderr[-3000:]}"
    return json.loads(report.read_text(encoding="utf-8"))


def chapter_roles(notebook: Path) -> set[str]:
    cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
    return {r for c in cells if c["cell_type"] == "markdown" for r in ROLE.findall("".join(c["source"]))}


def check_report(report: dict, venv_path: Path, notebook: Path) -> None:
    """The chapter ran in the venv's kernel, with the venv's (not editable) rovlib, without myst-nb, and every role
    of its prose evaluated to a text."""
    assert Path(report["executable"]).parent == venv_path / "bin"
    assert Path(report["rovlib"]).is_relative_to(venv_path / "lib"), report["rovlib"]
    assert report["myst_nb"] is False
    roles = report["roles"]
    assert set(roles) == chapter_roles(notebook)
    failed = {k: v for k, v in roles.items() if not shown_as_its_text(v)}
    assert failed == {}, f"{notebook.name}: roles that did not evaluate to a text where the Markdown stands"


def shown_as_its_text(plain: str) -> bool:
    """Whether a role's ``text/plain`` result is a Python string that jupyterlab-myst shows as that string.

    jupyterlab-myst strips one pair of matching quotes, single or double, and shows the rest verbatim, so the repr
    must be a quoted string with no escapes in it.
    """
    shown = QUOTED.sub(r"\2", plain)
    if shown == plain:
        return False
    try:
        value = ast.literal_eval(plain)
    except (ValueError, SyntaxError):
        return False
    return isinstance(value, str) and value == shown


@slow
def test_every_chapter_runs_with_only_pip_install_of_the_repository(tmp_path):
    python = make_venv(tmp_path / "venv", str(ROOT), "ipykernel", "nbclient")

    def run(notebook: Path) -> dict:
        workdir = tmp_path / notebook.stem
        workdir.mkdir()
        shutil.copy(notebook, workdir)
        return run_chapter(python, workdir / notebook.name, workdir)

    # each chapter in its own kernel process, one per core at a time
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        reports = list(pool.map(run, CHAPTERS))
    for notebook, report in zip(CHAPTERS, reports):
        check_report(report, tmp_path / "venv", notebook)


@slow
def test_a_chapter_opened_as_colab_opens_it_installs_rovlib_from_the_repository(tmp_path):
    colab_cell = load_colab_cell()
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "--quiet", f"file://{ROOT}", clone], check=True)
    # pip clones with --filter=blob:none; a full clone that allows filters serves it (a shallow one makes git loop)
    subprocess.run(["git", "-C", clone, "config", "uploadpack.allowFilter", "true"], check=True)
    url = f"git+file://{clone}"
    chapter = CHAPTERS[0]
    nb = json.loads(chapter.read_text(encoding="utf-8"))
    first = next(c for c in nb["cells"] if c["cell_type"] == "code")
    configured = colab_cell.cell_source()
    assert "".join(first["source"]) == configured
    assert colab_cell.requirement() in configured
    first["source"] = configured.replace(colab_cell.requirement(), f"{colab_cell.DISTRIBUTION} @ {url}")
    assert "".join(first["source"]) == colab_cell.cell_source(url=url)
    alone = tmp_path / "content"
    alone.mkdir()
    (alone / chapter.name).write_text(json.dumps(nb), encoding="utf-8")
    standin = tmp_path / "standin"
    (standin / "google").mkdir(parents=True)
    (standin / "google" / "colab.py").write_text('"""Stands in for Colab\'s module in this test."""\n')

    python = make_venv(tmp_path / "venv", "ipykernel", "nbclient")
    before = subprocess.run([python, "-c", "import rovlib"], capture_output=True, env=clean_env(python.parents[1]),
                            cwd=alone)
    assert before.returncode != 0, "the Colab venv must start without rovlib"
    report = run_chapter(python, alone / chapter.name, alone, extra_path=standin)
    check_report(report, tmp_path / "venv", chapter)
    direct_url = next((tmp_path / "venv" / "lib").glob("python*/site-packages/rovlib_book-*.dist-info/direct_url.json"))
    origin = json.loads(direct_url.read_text(encoding="utf-8"))
    head = subprocess.run(["git", "-C", clone, "rev-parse", "HEAD"], capture_output=True, text=True, check=True)
    assert origin["url"] == f"file://{clone}"
    assert (origin["vcs_info"]["vcs"], origin["vcs_info"]["commit_id"]) == ("git", head.stdout.strip())

