"""The chapters as the book's inline execution reads them: the committed outputs left out.

The book executes each chapter inline (``execute_notebooks: inline``), so that the prose's ``eval`` roles read the
chapter's kernel. myst-nb's inline client first collects the glue data of the outputs the notebook already has, then
glues each key again as the cells run, and warns about every key as a duplicate. The committed outputs are for
strict nbval and for JupyterLab; the build replaces them all anyway. This reader, set for ``.ipynb`` in
``nb_custom_formats``, gives myst-nb the notebook without them, so that a duplicate glue key is a real one again.
"""

from __future__ import annotations

import nbformat


def read_without_outputs(text: str) -> nbformat.NotebookNode:
    """A notebook read from `text` (as myst-nb's standard reader does) with its code cells' outputs removed."""
    notebook = nbformat.reads(text, as_version=4)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
    return notebook


def setup(app):
    return {"parallel_read_safe": True, "parallel_write_safe": True}
