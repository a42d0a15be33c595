"""The chapters' Colab install cell: written from `_config.yml`, put first among each chapter's code cells.

Colab opens a chapter alone, with no rovlib. The first code cell of every chapter therefore installs rovlib from the
book's repository (``repository.url`` and ``repository.branch`` in ``_config.yml``, the same place the launch buttons
read) when ``google.colab`` is importable, and does nothing, printing nothing, anywhere else. It never installs the
unrelated PyPI package named ``rovlib``: the requirement names this repository's distribution, ``rovlib-book``.

Run it after changing the repository in ``_config.yml`` or adding a chapter; it changes only that cell's source
(nbformat keeps the rest of each file as it is)::

    .venv/bin/python tools/colab_cell.py            # every chapter in notebooks/
    .venv/bin/python tools/colab_cell.py FILE ...   # these chapters

``tests/test_colab.py`` checks that every chapter's first code cell is this text.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "_config.yml"
DISTRIBUTION = "rovlib-book"
TAGS = ["remove-input", "remove-output"]
TEMPLATE = '''\
# Colab only: install rovlib, this book's library, from the book's repository. Elsewhere: nothing.
try:
    import google.colab  # noqa: F401
except ImportError:
    pass
else:
    import subprocess, sys

    rovlib_book = "{requirement}"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", rovlib_book], check=True)'''


def requirement(config: Path = CONFIG) -> str:
    """The pip requirement for rovlib from the repository and branch named in `config`."""
    repository = yaml.safe_load(config.read_text(encoding="utf-8"))["repository"]
    url = repository["url"].rstrip("/")
    branch = repository.get("branch")
    return f"{DISTRIBUTION} @ git+{url}" + (f"@{branch}" if branch else "")


def cell_source(config: Path = CONFIG, *, url: str | None = None) -> str:
    """The install cell's source for the repository in `config`, or for the pip requirement URL `url` (for tests)."""
    return TEMPLATE.format(requirement=requirement(config) if url is None else f"{DISTRIBUTION} @ {url}")


def is_install_cell(cell: dict) -> bool:
    """Whether `cell` is an install cell written by this script (of any repository)."""
    return cell["cell_type"] == "code" and "".join(cell["source"]).startswith(TEMPLATE.split("\n", 1)[0])


def apply(path: Path, source: str) -> bool:
    """Make `source` the first code cell of the notebook at `path`; return whether the file changed."""
    nb = nbformat.read(path, as_version=4)
    index, cell = next((i, c) for i, c in enumerate(nb.cells) if c.cell_type == "code")
    if is_install_cell(cell):
        if cell.source == source and cell.metadata.get("tags") == TAGS:
            return False
        cell.source = source
        cell.metadata["tags"] = list(TAGS)
    else:
        new = nbformat.v4.new_code_cell(source, metadata={"tags": list(TAGS)})
        new.id = f"ch{path.stem[:2]}-colab" if path.stem[:2].isdigit() else "colab-install"
        nb.cells.insert(index, new)
    nbformat.write(nb, path)
    return True


def main(argv: list[str]) -> None:
    paths = [Path(a) for a in argv] or sorted((ROOT / "notebooks").glob("*.ipynb"))
    source = cell_source()
    for path in paths:
        print(f"{path}: {'written' if apply(path, source) else 'unchanged'}")


if __name__ == "__main__":
    main(sys.argv[1:])
