"""Bibliography labels that read as the text cites: "[Åström and Hägglund, 2006]", "[Title, n.d.]".

The chapters cite author-year (``bibtex_reference_style: author_year``), but the bibliography's default pybtex style,
``alpha``, labels each entry with an abbreviation ("[AAstromHagglund06]"), so a
reader cannot match a citation to its entry. This extension registers the pybtex style ``author_year_labels``:
``alpha`` (its entry format and its sort by author, year and title) with labels made by the same templates and
person style that sphinxcontrib-bibtex's author-year citations use, joined by ", " as in a parenthetical citation.
``_config.yml`` selects it with ``bibtex_default_style``. Two entries with the same label get a, b, ... after the
year, as author-year styles do.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Iterator
from typing import Any

from pybtex.plugin import register_plugin
from pybtex.style.formatting.alpha import Style as AlphaStyle
from pybtex.style.labels import BaseLabelStyle
from sphinx.application import Sphinx
from sphinxcontrib.bibtex.style.referencing.author_year import AuthorYearReferenceStyle
from sphinxcontrib.bibtex.style.template import join, year

NAME = "author_year_labels"


class AuthorYearLabelStyle(BaseLabelStyle):
    """Labels "Author, year", "A and B, year", "A et al., year" (the author-year citation's own text)."""

    def format_labels(self, sorted_entries: Iterable[Any]) -> Iterator[str]:
        style = AuthorYearReferenceStyle()
        template = join(sep=", ")[style.person.author_or_editor_or_title(full=False), year]
        labels = [template.format_data({"entry": entry, "style": style}).render_as("text")
                  for entry in sorted_entries]
        repeated = Counter(labels)
        seen: Counter[str] = Counter()
        for label in labels:
            if repeated[label] > 1:
                seen[label] += 1
                yield f"{label}{chr(ord('a') + seen[label] - 1)}"
            else:
                yield label


class AuthorYearLabels(AlphaStyle):
    """pybtex's ``alpha`` style with author-year labels."""

    default_label_style = AuthorYearLabelStyle


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the pybtex style (``bibtex_default_style: author_year_labels`` selects it)."""
    register_plugin("pybtex.style.formatting", NAME, AuthorYearLabels)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
