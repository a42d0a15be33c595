"""Execute the chapters in place, as a reader's JupyterLab would, and store what they show.

``make notebooks`` runs this. Each notebook is executed top to bottom in one kernel (nbclient); the outputs of its
code cells are stored, as ``jupyter nbconvert --execute --inplace`` would store them, and for each Markdown cell
the results of its inline ``{eval}`` roles are stored in the cell's ``user_expressions`` metadata, evaluated in the
kernel at that point of the run. jupyterlab-myst shows those results when a reader opens the notebook, before any
cell runs; running the cell evaluates the roles again in the reader's kernel.

No execution timings and no widget state are stored: the committed notebooks stay the same from run to run, and
strict nbval compares their outputs.

Usage: ``python tools/run_notebooks.py [NOTEBOOK ...]`` (default: every chapter in ``notebooks/``).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROLE = re.compile(r"\{eval\}`([^`]+)`")
"""An inline ``{eval}`expression``` role of MyST Markdown."""

TIMEOUT = 600
"""Longest a single cell may run [s]."""


def evaluate(client: NotebookClient, expressions: list[str]) -> list[dict]:
    """The kernel's results for `expressions`, in jupyterlab-myst's ``user_expressions`` layout."""
    keys = {str(i): expression for i, expression in enumerate(expressions)}
    msg_id = client.kc.execute("", silent=True, store_history=False, user_expressions=keys)
    reply = client.wait_for_reply(msg_id)
    results = reply["content"]["user_expressions"]
    stored = []
    for key, expression in keys.items():
        result = results[key]
        if result["status"] != "ok":
            raise RuntimeError(f"{{eval}}`{expression}` failed: {result.get('ename')}: {result.get('evalue')}")
        stored.append({"expression": expression, "result": result})
    return stored


def run(path: Path) -> None:
    """Execute the notebook at `path` in place and store its outputs and its inline results."""
    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(notebook, timeout=TIMEOUT, kernel_name="python3", record_timing=False,
                            store_widget_state=True, resources={"metadata": {"path": str(path.parent)}})
    with client.setup_kernel():
        for index, cell in enumerate(notebook.cells):
            cell.metadata.pop("execution", None)
            if cell.cell_type == "code":
                client.execute_cell(cell, index)
            elif cell.cell_type == "markdown":
                expressions = ROLE.findall(cell.source)
                if expressions:
                    cell.metadata["user_expressions"] = evaluate(client, expressions)
                else:
                    cell.metadata.pop("user_expressions", None)
        client.set_widgets_metadata()   # the labs' widget state: the PDF prints each lab's figure from it
    nbformat.write(notebook, path)


def main(argv: list[str]) -> int:
    paths = [Path(p) for p in argv] or sorted(Path("notebooks").glob("*.ipynb"))
    for path in paths:
        print(f"executing {path}", flush=True)
        run(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
