"""Every chapter's first code cell is the Colab install cell that tools/colab_cell.py writes from _config.yml.

The cell installs rovlib from the repository the launch buttons name, only where ``google.colab`` imports, and is
silent elsewhere. tests/test_install.py runs a chapter as Colab would (alone, with a stand-in ``google.colab``).
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def load_colab_cell():
    spec = importlib.util.spec_from_file_location("colab_cell", ROOT / "tools" / "colab_cell.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


colab_cell = load_colab_cell()


def test_the_requirement_is_this_repository_not_the_pypi_package():
    repository = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))["repository"]
    assert colab_cell.requirement() == f"rovlib-book @ git+{repository['url']}@{repository['branch']}"
    assert 'name = "rovlib-book"' in (ROOT / "pyproject.toml").read_text(encoding="utf-8")


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_every_chapter_starts_its_code_with_the_install_cell(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    first = next(c for c in cells if c["cell_type"] == "code")
    source = "".join(first["source"])
    assert source == colab_cell.cell_source(), "run tools/colab_cell.py"
    assert first["metadata"]["tags"] == ["remove-input", "remove-output"]
    assert first["outputs"] == []
    assert max(len(line) for line in source.splitlines()) <= 100
    assert sum(colab_cell.is_install_cell(c) for c in cells) == 1


def test_the_install_cell_is_silent_and_installs_nothing_outside_colab(tmp_path):
    """Run with an unreachable requirement: outside Colab the cell neither prints nor calls pip; with a stand-in
    ``google.colab`` importable it calls pip, which fails on that requirement."""
    source = colab_cell.cell_source(url="git+file:///nonexistent/rovlib")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    outside = subprocess.run([sys.executable, "-c", source], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert (outside.returncode, outside.stdout, outside.stderr) == (0, "", "")
    (tmp_path / "google").mkdir()
    (tmp_path / "google" / "colab.py").write_text("")
    inside = subprocess.run([sys.executable, "-c", source], capture_output=True, text=True, cwd=tmp_path,
                            env={**env, "PYTHONPATH": str(tmp_path)})
    assert inside.returncode != 0 and "nonexistent/rovlib" in inside.stderr
