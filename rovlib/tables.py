"""Small tables for the book: rows of computed values rendered as HTML in the book and as Markdown in Jupyter.

A `Table` keeps the numbers and their formats together, so that a notebook shows computed values, never typed ones.
"""

from __future__ import annotations

import html
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .designs import closed_loop_transfer, ziegler_nichols
from .vehicles import KGF, Vehicle, get_vehicle

__all__ = ["Table", "vehicle_table", "ziegler_nichols_table", "tuning_table", "metrics_table", "format_poles"]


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


def ziegler_nichols_table(vehicles: Sequence[Vehicle], lam: float) -> Table:
    """Ziegler-Nichols PID gains per vehicle: the classic table next to the paper's printed formulas.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        Vehicles to tune.
    lam : float
        FLC gain lambda > 0 [1/s].

    Returns
    -------
    Table
        Two rows per vehicle. The classic table, ``Kp = 1.2 T/(K L)`` [N/m], ``Ti = 2 L`` [s], ``Td = L/2`` [s];
        and the paper's ``Kp = 1.2 T/L`` (a pure number: the process gain K [m/N] is missing) with
        ``Ti = 1/(2 L)`` [1/s]. Both give ``ki = Kp/Ti`` and ``kd = Kp Td`` as the `PID` gains used in the
        simulations.

    Raises
    ------
    ValueError
        If `lam` is not > 0.
    """
    rows = []
    for vehicle in vehicles:
        zn = ziegler_nichols(vehicle, lam)
        for rule, pid, kp_unit, ti, ti_unit in (
                ("table: 1.2T/(KL), 2L, L/2", zn.pid, " N/m", 2.0 * zn.L, " s"),
                ("paper: 1.2T/L, 1/(2L), L/2", zn.pid_as_printed, " (no unit)", 1.0 / (2.0 * zn.L), " 1/s")):
            rows.append((vehicle.name, rule, zn.K, f"{pid.kp:.4g}{kp_unit}", f"{ti:.4g}{ti_unit}", 0.5 * zn.L,
                         pid.ki, pid.kd))
    return Table(headers=("vehicle", "rule (Kp, Ti, Td)", "K [m/N]", "Kp", "Ti", "Td [s]", "ki [N/(m s)]",
                          "kd [N s/m]"),
                 rows=rows, formats=("", "", ".3g", "", "", ".3g", ".4g", ".4g"))


def format_poles(poles) -> str:
    """Poles as text, slowest first: ``"-0.1, -0.2+0.3j, -0.2-0.3j"``.

    Parameters
    ----------
    poles : array_like
        Real or complex poles [1/s].

    Returns
    -------
    str
        Comma-separated, three significant digits, sorted by decreasing real part.
    """
    parts = []
    for p in sorted((complex(q) for q in np.atleast_1d(poles)), key=lambda q: (-q.real, q.imag)):
        parts.append(f"{p.real:.3g}" if abs(p.imag) < 1e-9 else f"{p.real:.3g}{p.imag:+.3g}j")
    return ", ".join(parts)


def tuning_table(tunings: dict, lam: float) -> Table:
    """The best design of each vehicle's tuning scan, with its metrics against the vehicle's limits.

    Parameters
    ----------
    tunings : dict of str to Tuning
        Vehicle name to the result of `rovlib.tuning.fastest_feasible` for that vehicle.
    lam : float
        FLC gain lambda > 0 [1/s] the scans used.

    Returns
    -------
    Table
        Per vehicle: closed-loop poles [1/s], the gains as ``K = (kp, kd, -ki)`` of ``v = -K x_a`` [N/m, N s/m,
        N/(m s)], settling time [s], overshoot [%], error at the end of the run [% of the step], peak speed and
        peak thrust with the vehicle's limits. A vehicle without a feasible design gets one row of dashes.

    Raises
    ------
    ValueError
        If a key is not a known vehicle name or `lam` is not > 0.
    """
    rows = []
    for name, tuning in tunings.items():
        vehicle = get_vehicle(name)
        best = tuning.best
        if best is None:
            rows.append((vehicle.name, "no feasible design", *([None] * 8)))
            continue
        outer = best.outer.law
        kp, kd, ki = outer.k_error, outer.k_speed, outer.k_integral
        metrics = best.metrics
        rows.append((vehicle.name, format_poles(closed_loop_transfer(vehicle, lam, best.outer).poles()), kp, kd,
                     -ki, metrics.settling_time, metrics.overshoot_pct,
                     100.0 * metrics.steady_state_error / metrics.step_size,
                     f"{metrics.peak_speed:.3f} ({vehicle.speed_max:.2g})",
                     f"{metrics.peak_thrust:.1f} ({vehicle.thrust_max:.1f})"))
    return Table(headers=("vehicle", "poles [1/s]", "K1 [N/m]", "K2 [N s/m]", "K3 [N/(m s)]", "t_s [s]",
                          "overshoot [%]", "final error [% of step]", "peak speed (limit) [m/s]",
                          "peak thrust (limit) [N]"),
                 rows=rows, formats=("", "", ".3g", ".3g", ".3g", ".1f", ".2f", ".2f", "", ""))


def metrics_table(metrics: dict, *, caption: str | None = None) -> Table:
    """Step metrics of several runs, one row each.

    Parameters
    ----------
    metrics : dict of str to StepMetrics
        Row label (e.g. vehicle and design) to the metrics of its step response.
    caption : str, optional
        Caption shown above the table.

    Returns
    -------
    Table
        Columns: label, overshoot [%], settling time [s] (a dash when unsettled), error at the end of the run
        [% of the step], peak speed [m/s], whether it exceeds the speed limit, peak thrust [N] and the share of
        the run with the thrust saturated [%].
    """
    rows = [(label, m.overshoot_pct, m.settling_time, 100.0 * m.steady_state_error / m.step_size, m.peak_speed,
             m.speed_limit_exceeded, m.peak_thrust, 100.0 * m.saturated_fraction) for label, m in metrics.items()]
    return Table(headers=("run", "overshoot [%]", "t_s [s]", "final error [% of step]", "peak speed [m/s]",
                          "over speed limit", "peak thrust [N]", "saturated [% of run]"),
                 rows=rows, formats=("", ".1f", ".1f", ".2f", ".3f", "", ".1f", ".1f"), caption=caption)
