"""Binder (and any hub whose image repo2docker builds) gets the book's pinned environment on Python 3.11.

repo2docker's own detection decides: its dry run (``repo2docker --no-build --debug``, no Docker needed) on a copy of
the repository's files prints the Dockerfile, which must build the Python 3.11 environment and install
``binder/requirements.txt`` once the repository is in place; that file must ask pip for exactly ``environment.txt``
(the pins, rovlib from the repository and jupyterlab-myst) and nbgitpuller (for a hub's launch button). The dry run needs repo2docker, which is not part of the
book's environment: ``make test-install`` (run by CI) installs it into a throwaway venv and names it in
``REPO2DOCKER``. Without it the dry run skips, unless ``ROVLIB_INSTALL_TESTS`` is set, which makes the skip a failure.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BINDER = ROOT / "binder"
REQUIRED = os.environ.get("ROVLIB_INSTALL_TESTS", "").strip().lower() not in ("", "0", "false", "no")


def requirements(path: Path) -> list[str]:
    """The requirement lines pip reads from the file at `path`, following ``-r`` as pip does (relative to the file
    that names it), without comments and blank lines."""
    lines = []
    for raw in path.read_text(encoding="utf-8").splitlines():
        line = raw.split("#", 1)[0].strip()
        if line.startswith(("-r ", "--requirement ")):
            lines += requirements(path.parent / line.split(maxsplit=1)[1])
        elif line:
            lines.append(line)
    return lines


def test_binder_asks_for_python_3_11_and_exactly_the_pinned_environment():
    assert (BINDER / "runtime.txt").read_text(encoding="utf-8").strip() == "python-3.11"
    asked = requirements(BINDER / "requirements.txt")
    pinned = requirements(ROOT / "environment.txt")
    assert asked == pinned + ["nbgitpuller==1.3.0"], "environment.txt, and nbgitpuller for a hub's launch button"
    names = {re.split(r"[=<>!~ ]", line)[0].lower() for line in asked}
    assert {"jupyterlab", "jupyterlab-myst", "myst-nb", "ipywidgets", "-e"} <= names
    assert "-e ." in asked
    assert sorted(p.name for p in BINDER.iterdir()) == ["requirements.txt", "runtime.txt"]


def repo2docker() -> str:
    found = os.environ.get("REPO2DOCKER") or shutil.which("repo2docker")
    if not found:
        reason = "repo2docker is not installed (make test-install installs it into a throwaway venv)"
        if REQUIRED:
            pytest.fail(f"{reason} [ROVLIB_INSTALL_TESTS is set, so this is a failure]", pytrace=False)
        pytest.skip(reason)
    return found


def test_repo2docker_dry_run_builds_python_3_11_and_installs_the_pins(tmp_path):
    executable = repo2docker()
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, check=True).stdout.decode().split("\0")
    copy = tmp_path / "repository"
    for name in filter(None, files):
        if (ROOT / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, copy / name)
    done = subprocess.run([executable, "--no-build", "--debug", "."], cwd=copy, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    dockerfile, log = done.stdout, done.stderr
    assert "Building conda environment for python=3.11" in log
    assert "Python version unspecified" not in log + dockerfile
    assert re.search(r"environment\.py-3\.11-linux-64\.lock", dockerfile.replace("-2e", ".").replace("-2d", "-"))
    install = 'pip install --no-cache-dir -r "binder/requirements.txt"'
    lines = dockerfile.splitlines()
    installs = [i for i, line in enumerate(lines) if install in line]
    copied = [i for i, line in enumerate(lines) if re.match(r"COPY .*src/ \$\{REPO_DIR\}/$", line)]
    assert len(installs) == 1 and copied and copied[0] < installs[0], "the pins install after the repository is in"
    assert "pip install --no-cache-dir ." not in dockerfile.replace(install, "")
