"""Number each chapter's exercises within the chapter: Exercise 8.1, 8.2, ... in the HTML book and the PDF.

sphinx-exercise numbers exercises with Sphinx's figure numbers (``numfig``), which count across the whole book when
the table of contents is not numbered: chapter 8 would start at "Exercise 23". Once Sphinx has assigned the numbers
(``env-get-updated``, after its table-of-contents collector), this extension renumbers the exercises of each
chapter ``notebooks/NN-name`` as ``(NN, 1), (NN, 2), ...`` in their order on the page. sphinx-exercise reads these
numbers for the titles, the solutions' "Solution to Exercise 8.1" and numbered references, in HTML and LaTeX alike.
"""

from __future__ import annotations

import re
from typing import Any

from sphinx.application import Sphinx
from sphinx.environment import BuildEnvironment

CHAPTER = re.compile(r"(?:^|/)(\d\d)-[^/]+$")


def renumber(app: Sphinx, env: BuildEnvironment) -> list[str]:
    """Give each chapter's exercises the numbers ``(chapter, k)``; return the chapters whose numbers changed."""
    changed = []
    for docname, numbers in env.toc_fignumbers.items():
        found = CHAPTER.search(docname)
        exercises = numbers.get("exercise")
        if not found or not exercises:
            continue
        chapter = int(found.group(1))
        ordered = sorted(exercises, key=lambda ident: exercises[ident])
        new = {ident: (chapter, k) for k, ident in enumerate(ordered, start=1)}
        if new != exercises:
            numbers["exercise"] = new
            changed.append(docname)
    return changed


def setup(app: Sphinx) -> dict[str, Any]:
    # after Sphinx's own TocTreeCollector (priority 500) has assigned the book-wide numbers
    app.connect("env-get-updated", renumber, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
