"""``make pdf`` on a machine without TeX stops at once and prints the one apt-get line the README gives.

make runs with a PATH that holds only the shell tools it needs (no xelatex, latexmk, python or npm), so that nothing
could be built; the test checks that it fails before any recipe other than the check runs, and that the packages it
names are the README's.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TOOLS = ("make", "sh", "bash", "env", "echo", "test", "sed", "grep", "cat", "true", "false")


def readme_packages() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    line = re.search(r"sudo apt-get install --no-install-recommends (.*?)(?<!\\)\n", text, re.DOTALL).group(1)
    return line.replace("\\\n", " ").split()


@pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")
def test_make_pdf_without_tex_prints_the_apt_line_and_builds_nothing(tmp_path):
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for tool in TOOLS:
        found = shutil.which(tool)
        if found:
            (bin_dir / tool).symlink_to(found)
    build = ROOT / "_build"
    before = sorted(p.name for p in build.iterdir()) if build.is_dir() else []
    done = subprocess.run(["make", "--no-print-directory", "-C", str(ROOT), "pdf"], capture_output=True, text=True,
                          timeout=60, env={"PATH": str(bin_dir), "HOME": os.environ.get("HOME", "/tmp")})
    assert done.returncode != 0
    assert "make pdf needs XeLaTeX and latexmk" in done.stdout
    printed = re.search(r"sudo apt-get install --no-install-recommends (.*)", done.stdout).group(1).split()
    assert printed == readme_packages()
    assert "tex-check" in done.stderr and "jupyter-book" not in done.stdout + done.stderr
    assert (sorted(p.name for p in build.iterdir()) if build.is_dir() else []) == before
