"""The chapters as the book reads them: their committed outputs, and their inline roles' stored results.

The committed notebooks are complete: ``make notebooks`` (``tools/run_notebooks.py``) executes each chapter in one
kernel, stores the outputs of its code cells and, for each Markdown cell, the results of its inline ``{eval}`` roles
in the cell's ``user_expressions`` metadata (jupyterlab-myst's layout), and strict nbval in ``make test`` executes
every chapter again and compares it with what is stored. So the book does not execute anything
(``execute_notebooks: "off"``): it shows the stored outputs, and myst-nb's ``eval`` role, which needs a kernel,
reads the stored result of its expression here instead (`stored_eval`). A role whose result is not stored (a chapter
edited but not executed again) is a build warning, an error with ``-W``: run ``make notebooks``.
"""

from __future__ import annotations

import re

import nbformat
from myst_nb.core.execute.base import EvalNameError, NotebookClientBase


def stored_results(notebook: nbformat.NotebookNode) -> dict[str, dict]:
    """The stored result of every inline role of `notebook`, by its expression (the last one where repeated)."""
    results = {}
    for cell in notebook.get("cells", []):
        if cell.get("cell_type") == "markdown":
            for item in cell.get("metadata", {}).get("user_expressions", []):
                results[item["expression"]] = item["result"]
    return results


def stored_eval(self: NotebookClientBase, name: str) -> list[nbformat.NotebookNode]:
    """`NotebookClientBase.eval_variable` from the stored results: the output the kernel gave `name`."""
    if not re.match(self.nb_config.eval_name_regex, name):
        raise EvalNameError(name)
    if not hasattr(self, "_stored_results"):
        self._stored_results = stored_results(self.notebook)
    result = self._stored_results.get(name)
    if result is None:
        raise KeyError(f"{name!r} has no stored result in this notebook; run `make notebooks` (or "
                       f"tools/run_notebooks.py) after editing it")
    if result.get("status") != "ok":
        raise ValueError(f"{name!r} failed when the notebook was run: {result.get('ename')}: {result.get('evalue')}")
    return [nbformat.from_dict({"output_type": "execute_result", "execution_count": None,
                                "data": result.get("data", {}), "metadata": result.get("metadata", {})})]


def setup(app):
    NotebookClientBase.eval_variable = stored_eval
    return {"parallel_read_safe": True, "parallel_write_safe": True}
