"""Small tables for the book: rows of computed values rendered as HTML in the book and as Markdown in Jupyter.

A `Table` keeps the numbers and their formats together, so that a notebook shows computed values, never typed ones.
"""

from __future__ import annotations

import html
from dataclasses import dataclass
from typing import Sequence

from .vehicles import KGF, Vehicle

__all__ = ["Table", "vehicle_table"]


@dataclass(frozen=True)
class Table:
    """A table of values with per-column formats.

    Parameters
    ----------
    headers : sequence of str
        Column headers.
    rows : sequence of sequence
        Cell values; numbers are formatted with `formats`, None shows as an em dash, anything else with `str`.
    formats : sequence of str, optional
        A format spec per column (``".3g"``, ``".1f"``, ``""``); default ``".4g"`` for numbers.
    caption : str, optional
        Caption shown above the table.

    Raises
    ------
    ValueError
        If a row or `formats` does not have one entry per header.
    """

    headers: Sequence[str]
    rows: Sequence[Sequence]
    formats: Sequence[str] | None = None
    caption: str | None = None

    def __post_init__(self) -> None:
        width = len(self.headers)
        if self.formats is not None and len(self.formats) != width:
            raise ValueError(f"formats must have one entry per header ({width}); got {len(self.formats)}")
        for row in self.rows:
            if len(row) != width:
                raise ValueError(f"rows must have one entry per header ({width}); got a row of {len(row)}")

    def cells(self) -> list[list[str]]:
        """The formatted cells, row by row."""
        formats = self.formats or [".4g"] * len(self.headers)
        return [[_format(value, spec) for value, spec in zip(row, formats)] for row in self.rows]

    def to_markdown(self) -> str:
        """The table as GitHub-flavoured Markdown."""
        lines = [f"**{self.caption}**", ""] if self.caption else []
        lines.append("| " + " | ".join(self.headers) + " |")
        lines.append("|" + "|".join(" --- " for _ in self.headers) + "|")
        lines += ["| " + " | ".join(row) + " |" for row in self.cells()]
        return "\n".join(lines)

    def _repr_markdown_(self) -> str:
        return self.to_markdown()

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{html.escape(h)}</th>" for h in self.headers)
        body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in self.cells())
        caption = f"<caption>{html.escape(self.caption)}</caption>" if self.caption else ""
        return (f'<table class="rovlib-table">{caption}<thead><tr>{head}</tr></thead>'
                f"<tbody>{body}</tbody></table>")

    def __repr__(self) -> str:
        return self.to_markdown()


def _format(value, spec: str) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)) and spec:
        return format(value, spec)
    return str(value)


def vehicle_table(vehicles: Sequence[Vehicle]) -> Table:
    """The vehicles' heave parameters, limits and terminal speed.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        Vehicles to list.

    Returns
    -------
    Table
        Columns: name, mass [kg], drag [kg/m], thrust_max [N] (and in kgf), speed_max [m/s], terminal speed [m/s].
    """
    rows = [(v.name, v.mass, v.drag, v.thrust_max, v.thrust_max / KGF, v.speed_max, v.terminal_speed)
            for v in vehicles]
    return Table(headers=("vehicle", "mass m [kg]", "drag c [kg/m]", "thrust_max [N]", "thrust_max [kgf]",
                          "speed_max [m/s]", "terminal speed [m/s]"),
                 rows=rows, formats=("", ".6g", ".4g", ".2f", ".1f", ".2g", ".3f"))
