"""The numbers a chapter's prose states: computed in a code cell, formatted once, shown in the book and in Jupyter.

A chapter never types a number into its text. A code cell computes it and hands it to the chapter's `Prose`, which
formats it once and keeps the text as an attribute; the Markdown then shows that text with MyST's inline ``eval``
role, whose content is ``prose.name``. Two renderers read the same role:

* the HTML book and the PDF (myst-nb, which executes the chapters inline and evaluates the role in their kernel);
* JupyterLab with jupyterlab-myst, which evaluates it in the reader's kernel when the Markdown cell runs, and shows
  the result that the committed notebook stores in the cell's ``user_expressions`` before that.

Each text is also glued under its name (myst-nb's `glue`), for the pages that are not notebooks (the errata cite a
chapter's number with a ``glue:text`` role naming the notebook and the name) and for strict nbval, which compares
the glue outputs of every run with the committed ones: the text carries only the precision the prose shows, so that
it is the same on every machine.

>>> prose = Prose(glue=False)
>>> prose("speed", 0.3149, ".2f")
>>> prose.speed
'0.31'
>>> prose("tiny", -0.0004, ".3f")
>>> prose.tiny
'0.000'
"""

from __future__ import annotations

import math
import numbers
import re
from typing import Any

from .tables import fmt

__all__ = ["Prose", "format_value"]

_INTEGER_TYPES = "bcdoxX"
_FLOAT_TYPES = "eEfFgGn%"
_MAX_WIDTH = 100
"""Largest width and precision a spec may ask for: a number in the prose is never wider than a line."""
_SPEC = re.compile(r"(?:.?[<>=^])?[-+ ]?z?#?0?(?P<width>\d*)[,_]?(?:\.(?P<precision>\d+))?[a-zA-Z%]?", re.DOTALL)


def format_value(value: Any, spec: str = "") -> str:
    """A value as the prose shows it: `format` with `spec`, never a negative zero.

    Parameters
    ----------
    value : str, int, float or bool
        What to show.
    spec : str, optional
        A format spec ending in its type (``".2f"``, ``"d"``, ``".0%"``) for a real number; ``""`` or ``"s"``
        (default) for ``str(value)``, as for a string.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        If `spec` asks for a number and `value` is not a finite real number, `spec` is not a format spec, or its
        width or precision is above 100.

    Examples
    --------
    >>> format_value(-0.001, ".2f"), format_value(3, "d"), format_value(0.125, ".1%"), format_value("SIRI")
    ('0.00', '3', '12.5%', 'SIRI')
    """
    if not isinstance(spec, str):
        raise TypeError(f"spec must be a format spec string, got {type(spec).__name__}")
    parts = _SPEC.fullmatch(spec)
    if parts is None:
        raise ValueError(f"spec must be a format spec such as '.2f', 'd' or '.0%', got {spec!r}")
    if any(int(parts[key] or 0) > _MAX_WIDTH for key in ("width", "precision")):
        raise ValueError(f"spec must ask for a width and a precision of at most {_MAX_WIDTH}, got {spec!r}")
    if spec in ("", "s"):
        return str(value)
    if isinstance(value, (str, bool)) or not isinstance(value, numbers.Real):
        raise ValueError(f"value must be a real number for the format spec {spec!r}, got {value!r}")
    kind = spec[-1]
    if kind in _INTEGER_TYPES:
        if value != int(value):
            raise ValueError(f"value must be a whole number for the format spec {spec!r}, got {value!r}")
        return format(int(value), spec)
    if kind not in _FLOAT_TYPES:
        raise ValueError(f"spec must end in one of {_INTEGER_TYPES + _FLOAT_TYPES + 's'}, got {spec!r}")
    if not math.isfinite(value):
        raise ValueError(f"value must be finite for the format spec {spec!r}, got {value!r}")
    return fmt(float(value), spec)


def _glue(name: str, text: str) -> None:
    """Glue `text` under `name` with myst-nb, if it is installed.

    Without myst-nb (rovlib installed alone, Colab) there is no book to glue for: the text stays in the `Prose`.
    """
    try:
        from myst_nb import glue  # a dependency of the book, not of rovlib
    except ImportError:
        return
    glue(name, text, display=False)


class Prose:
    """The texts of the numbers one chapter states, by name.

    Call it with a name, a value and a format spec: it formats the value (`format_value`), keeps the text as the
    attribute `name` and glues it under `name`. It returns nothing, so that a cell ending in a call shows no
    output. Calling it again with the same name replaces the text, as rerunning a cell does.

    Parameters
    ----------
    glue : bool, optional
        Whether each text is also glued with myst-nb (default True, as the chapters do; False outside a
        notebook, for instance in a doctest). Where myst-nb is not installed, nothing is glued and the texts are
        kept all the same.

    Examples
    --------
    >>> prose = Prose(glue=False)
    >>> prose("ratio", 0.9731, ".3f")
    >>> prose("vehicle", "SIRI")
    >>> prose.ratio, prose.vehicle, prose.names
    ('0.973', 'SIRI', ('ratio', 'vehicle'))
    """

    def __init__(self, *, glue: bool = True) -> None:
        if not isinstance(glue, bool):
            raise TypeError(f"glue must be True or False, got {glue!r}")
        object.__setattr__(self, "_glue", glue)
        object.__setattr__(self, "_texts", {})

    def __call__(self, name: str, value: Any, spec: str = "") -> None:
        if not isinstance(name, str) or not name.isidentifier() or name.startswith("_"):
            raise ValueError(f"name must be a Python identifier not starting with '_', got {name!r}")
        if name in ("names",):
            raise ValueError(f"name must not be {name!r}: that attribute lists the names")
        text = format_value(value, spec)
        self._texts[name] = text
        if self._glue:
            _glue(name, text)

    def __getattr__(self, name: str) -> str:
        texts = object.__getattribute__(self, "_texts")
        if name in texts:
            return texts[name]
        raise AttributeError(f"no number named {name!r} has been stated yet; run the cell that computes it")

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("set a number by calling the Prose object: prose(name, value, spec)")

    @property
    def names(self) -> tuple[str, ...]:
        """The names stated so far, in order."""
        return tuple(self._texts)

    def __repr__(self) -> str:
        return f"Prose({len(self._texts)} numbers)"
