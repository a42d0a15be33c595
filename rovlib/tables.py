"""Small tables for the book: rows of computed values rendered as HTML in the book and as Markdown in Jupyter.

A `Table` keeps the numbers and their formats together, so that a notebook shows computed values, never typed ones.
The functions here only format: each takes results computed elsewhere (designs, simulations, metrics, tunings) and
lays them out; none designs or simulates. `fmt` formats one number and never shows a negative zero.
"""

from __future__ import annotations

import html
import math
import numbers
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from ._validate import finite_array, instance, mapping, number, sequence_of, text as check_text
from .designs import FLCStepLimits, ZieglerNichols
from .laws import PID, StateFeedback
from .metrics import StepMetrics
from .paper import ClosedLoop, DesignResult, PrintedDesign
from .specification import Specification
from .tuning import Tuning
from .vehicles import KGF, Vehicle, get_vehicle

__all__ = ["Table", "fmt", "format_poles", "vehicle_table", "ziegler_nichols_table", "tuning_table",
           "metrics_table", "settling_table", "step_limits_table", "state_feedback_table", "candidates_table",
           "printed_table", "routh_table", "design_results_table"]


def fmt(value: float, spec: str = ".3g") -> str:
    """A number formatted with `spec`, never as a negative zero.

    Parameters
    ----------
    value : float
        The number.
    spec : str, optional
        A format spec; default ``".3g"``.

    Returns
    -------
    str
        ``format(value, spec)``, with the sign dropped when the text shows zero (``-0.00`` becomes ``0.00``).

    Examples
    --------
    >>> fmt(-0.0001, ".2f"), fmt(-0.0, ".3g"), fmt(-1.25, ".2f")
    ('0.00', '0', '-1.25')
    """
    if not isinstance(value, (numbers.Real, np.integer, np.floating)) or isinstance(value, (bool, np.bool_)):
        raise TypeError(f"value must be a real number; got {value!r} ({type(value).__name__})")
    check_text("spec", spec)
    try:
        text = format(value, spec)
    except ValueError as err:
        raise ValueError(f"spec must be a format specification for a number; got {spec!r} ({err})") from None
    if text.startswith("-") and math.isfinite(value) and format(-value, spec) == format(0.0, spec):
        return format(0.0, spec)
    return text


@dataclass(frozen=True)
class Table:
    """A table of values with per-column formats.

    Parameters
    ----------
    headers : sequence of str
        Column headers.
    rows : sequence of sequence
        Cell values; numbers are formatted with `formats`, None and NaN (a missing value) show as an em dash,
        anything else with `str`.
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
        sequence_of("headers", self.headers, str, "str")
        sequence_of("rows", self.rows, (list, tuple), "rows (sequences of cells)", min_length=0)
        if self.formats is not None:
            sequence_of("formats", self.formats, str, "str")
        check_text("caption", self.caption, optional=True)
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


def _mapping_of(name: str, value, types, what: str):
    """`value` if it is a mapping whose values are `types`, or raise naming the entry."""
    for key, item in mapping(name, value, what).items():
        instance(f"{name}[{key!r}]", item, types, f"a {types.__name__}")
    return value


def _format(value, spec: str) -> str:
    if value is None or (isinstance(value, (float, np.floating)) and math.isnan(value)):
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float, np.integer, np.floating)) and spec:
        return fmt(value, spec)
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
    sequence_of("vehicles", vehicles, Vehicle, "Vehicle")
    rows = [(v.name, v.mass, v.drag, v.thrust_max, v.thrust_max / KGF, v.speed_max, v.terminal_speed)
            for v in vehicles]
    return Table(headers=("vehicle", "mass m [kg]", "drag c [kg/m]", "thrust_max [N]", "thrust_max [kgf]",
                          "speed_max [m/s]", "terminal speed [m/s]"),
                 rows=rows, formats=("", ".6g", ".4g", ".2f", ".1f", ".2g", ".3f"))


def ziegler_nichols_table(results: Mapping[str, ZieglerNichols]) -> Table:
    """Ziegler-Nichols PID gains per vehicle: the classic table next to the paper's printed formulas.

    Parameters
    ----------
    results : mapping of str to ZieglerNichols
        Row label (the vehicle's name) to its `rovlib.ziegler_nichols` result, e.g.
        ``{v.name: rl.ziegler_nichols(v, 0.1) for v in rl.VEHICLES.values()}``.

    Returns
    -------
    Table
        Two rows per vehicle. The classic table, ``Kp = 1.2 T/(K L)`` [N/m], ``Ti = 2 L`` [s], ``Td = L/2`` [s];
        and the paper's ``Kp = 1.2 T/L`` (a pure number: the process gain K [m/N] is missing) with
        ``Ti = 1/(2 L)`` [1/s]. Both give ``ki = Kp/Ti`` and ``kd = Kp Td`` as the `PID` gains used in the
        simulations.
    """
    _mapping_of("results", results, ZieglerNichols, "ZieglerNichols results")
    rows = []
    for name, zn in results.items():
        for rule, pid, kp_unit, ti, ti_unit in (
                ("table: 1.2T/(KL), 2L, L/2", zn.pid, " N/m", 2.0 * zn.L, " s"),
                ("paper: 1.2T/L, 1/(2L), L/2", zn.pid_as_printed, " (no unit)", 1.0 / (2.0 * zn.L), " 1/s")):
            rows.append((name, rule, zn.K, fmt(pid.kp, ".4g") + kp_unit, fmt(ti, ".4g") + ti_unit, 0.5 * zn.L,
                         pid.ki, pid.kd))
    return Table(headers=("vehicle", "rule (Kp, Ti, Td)", "K [m/N]", "Kp", "Ti", "Td [s]", "ki [N/(m s)]",
                          "kd [N s/m]"),
                 rows=rows, formats=("", "", ".3g", "", "", ".3g", ".4g", ".4g"))


def format_poles(poles) -> str:
    """Poles as text, slowest first: ``"-0.1, -0.2+0.3j, -0.2-0.3j"``.

    An imaginary part below 1e-4 of the pole's modulus is shown as zero: a repeated real pole computed
    numerically splits into a pair with a tiny imaginary part, which three significant digits cannot resolve.

    Parameters
    ----------
    poles : array_like
        Real or complex poles [1/s].

    Returns
    -------
    str
        Comma-separated, three significant digits, sorted by decreasing real part.

    Examples
    --------
    >>> format_poles([-0.2 + 0.3j, -0.1, -0.2 - 0.3j, -0.5 + 1e-9j])
    '-0.1, -0.2-0.3j, -0.2+0.3j, -0.5'
    """
    finite_array("poles", poles, dtype=complex, ravel=True)
    parts = []
    values = [complex(q) for q in np.atleast_1d(poles)]
    values = [complex(q.real, 0.0) if abs(q.imag) <= 1e-4 * abs(q) else q for q in values]
    for p in sorted(values, key=lambda q: (-q.real, q.imag)):
        parts.append(fmt(p.real) if p.imag == 0 else f"{fmt(p.real)}{p.imag:+.3g}j")
    return ", ".join(parts)


def _state_feedback_gains(outer: PID | StateFeedback | None) -> tuple[float | None, ...]:
    """``K`` of ``v = -K x_a`` read from the outer loop's law: a PID shows as ``(kp, kd, -ki)``; none as dashes."""
    if outer is None:
        return (None, None, None)
    law = outer.law
    return law.k_error, law.k_speed, -law.k_integral


def _key(key) -> tuple:
    return key if isinstance(key, tuple) else (key,)


def tuning_table(tunings: Mapping, *, labels: Sequence[str] = ("vehicle",), parameter: str | None = None,
                 poles: Mapping | None = None) -> Table:
    """The best design of each tuning scan, with its metrics against the vehicle's limits.

    Parameters
    ----------
    tunings : mapping
        Row key to the result of `rovlib.tuning.fastest_feasible`. A key is a label (the vehicle's name) or a tuple
        of labels, one per entry of `labels` (``("SIRI", "Bryson", 0.0625)``).
    labels : sequence of str, optional
        Headers of the key's columns; default ``("vehicle",)``.
    parameter : str, optional
        Header of a column with the best candidate's family parameter (``"best log10 ρ"``); default none.
    poles : mapping, optional
        Row key to the best design's closed-loop poles [1/s] (e.g. from `rovlib.closed_loop_transfer`); default no
        poles column.

    Returns
    -------
    Table
        Per scan: the key's labels, the parameter, the poles, the gains as ``K`` of ``v = -K x_a`` (a PID as
        ``(kp, kd, -ki)``) [N/m, N s/m, N/(m s)], settling time [s], overshoot [%], error at the end of the run
        [% of the step], peak speed and peak thrust with the vehicle's limits. A scan without a feasible design
        gets one row of dashes.

    Raises
    ------
    ValueError
        If a key does not have one entry per label.
    """
    _mapping_of("tunings", tunings, Tuning, "Tuning results")
    sequence_of("labels", labels, str, "str")
    check_text("parameter", parameter, optional=True)
    if poles is not None:
        mapping("poles", poles, "poles")
    headers = [*labels, *([parameter] if parameter else []), *(["poles [1/s]"] if poles is not None else []),
               "K1 [N/m]", "K2 [N s/m]", "K3 [N/(m s)]", "t_s [s]", "overshoot [%]", "final error [% of step]",
               "peak speed (limit) [m/s]", "peak thrust (limit) [N]"]
    formats = [".4g"] * len(labels) + [".3g"] * bool(parameter) + [""] * (poles is not None) + [
        ".3g", ".3g", ".3g", ".1f", ".2f", ".2f", "", ""]
    rows = []
    for key, tuning in tunings.items():
        names = _key(key)
        if len(names) != len(labels):
            raise ValueError(f"tunings: key {key!r} must have one entry per label {tuple(labels)}")
        best = tuning.best
        if best is None:
            rows.append((*names, "no feasible design", *([None] * (len(headers) - len(names) - 1))))
            continue
        m = best.metrics
        rows.append((*names, *([best.parameter] if parameter else []),
                     *([format_poles(poles[key])] if poles is not None else []),
                     *_state_feedback_gains(best.outer), m.settling_time, m.overshoot_pct,
                     100.0 * m.steady_state_error / m.step_size,
                     f"{fmt(m.peak_speed, '.3f')} ({fmt(m.speed_max, '.2g')})",
                     f"{fmt(m.peak_thrust, '.1f')} ({fmt(m.thrust_max, '.1f')})"))
    return Table(headers=headers, rows=rows, formats=formats)


def metrics_table(metrics: Mapping[str, StepMetrics], *, caption: str | None = None) -> Table:
    """Step metrics of several runs, one row each.

    Parameters
    ----------
    metrics : mapping of str to StepMetrics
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
    _mapping_of("metrics", metrics, StepMetrics, "StepMetrics")
    check_text("caption", caption, optional=True)
    rows = [(label, m.overshoot_pct, m.settling_time, 100.0 * m.steady_state_error / m.step_size, m.peak_speed,
             m.speed_limit_exceeded, m.peak_thrust, 100.0 * m.saturated_fraction) for label, m in metrics.items()]
    return Table(headers=("run", "overshoot [%]", "t_s [s]", "final error [% of step]", "peak speed [m/s]",
                          "over speed limit", "peak thrust [N]", "saturated [% of run]"),
                 rows=rows, formats=("", ".1f", ".1f", ".2f", ".3f", "", ".1f", ".1f"), caption=caption)


def settling_table(measured: Mapping[float, Sequence[StepMetrics]],
                   analytic: Mapping[float, Sequence[float]]) -> Table:
    """Settling times of the FLC alone: the analytic value next to the simulated one, per lambda and band.

    Parameters
    ----------
    measured : mapping of float to sequence of StepMetrics
        Lambda [1/s] to the metrics of its step response, one per settling band (`StepMetrics.band`).
    analytic : mapping of float to sequence of float
        Lambda [1/s] to the analytic settling times [s] for the same bands, in the same order (e.g.
        `rovlib.critically_damped_settling_time`).

    Returns
    -------
    Table
        Columns: lambda [1/s], band, analytic and simulated settling time [s], peak speed [m/s].

    Raises
    ------
    ValueError
        If `analytic` does not give one time per measured band.
    """
    for name, value in (("measured", measured), ("analytic", analytic)):
        for key, runs in mapping(name, value, "sequences").items():
            sequence_of(f"{name}[{key!r}]", runs, StepMetrics if name == "measured" else (int, float),
                        "StepMetrics" if name == "measured" else "float")
    rows = []
    for lam, runs in measured.items():
        times = list(analytic[lam])
        if len(times) != len(runs):
            raise ValueError(f"analytic[{lam!r}] must give one time per band ({len(runs)}); got {len(times)}")
        rows += [(lam, f"{m.band:.0%}", t, m.settling_time, m.peak_speed) for m, t in zip(runs, times)]
    return Table(("λ [1/s]", "band", "analytic t_s [s]", "simulated t_s [s]", "peak speed [m/s]"), rows,
                 (".2g", "", ".1f", ".2f", ".3f"))


def step_limits_table(limits: Mapping[str, FLCStepLimits], metrics: Mapping[str, StepMetrics],
                      specification: Specification, *, claimed_depth: float = 3.0,
                      caption: str | None = None) -> Table:
    """The largest FLC step within each vehicle's limits, and how a test step fares against the specification.

    Parameters
    ----------
    limits : mapping of str to FLCStepLimits
        Vehicle name to its `rovlib.flc_step_limits`.
    metrics : mapping of str to StepMetrics
        Vehicle name to the metrics of the test step (the paper's 8 m) with the FLC alone.
    specification : Specification
        What the test step is checked against (`rovlib.PAPER_SPECIFICATION`).
    claimed_depth : float, optional
        The step the paper says stays within the limits [m]; default 3.0.
    caption : str, optional
        Caption shown above the table.

    Returns
    -------
    Table
        Columns: vehicle, speed- and thrust-limited steps and the smaller of the two [m], which limit binds
        first, whether `claimed_depth` is within the limits, the test step's peak speed [m/s] and the clauses of
        `specification` it breaks ("none" when it meets it).
    """
    _mapping_of("limits", limits, FLCStepLimits, "FLCStepLimits")
    _mapping_of("metrics", metrics, StepMetrics, "StepMetrics")
    instance("specification", specification, Specification, "a Specification")
    number("claimed_depth", claimed_depth, "m")
    check_text("caption", caption, optional=True)
    rows = []
    for name, s in limits.items():
        m = metrics[name]
        rows.append((name, s.speed_limited_depth, s.thrust_limited_depth, s.largest_depth, s.binding,
                     s.largest_depth >= claimed_depth, m.peak_speed,
                     "; ".join(v.message for v in specification.violations(m)) or "none"))
    step = fmt(abs(next(iter(metrics.values())).step_size), "g") if metrics else ""
    return Table(("vehicle", "speed-limited R [m]", "thrust-limited R [m]", "largest R [m]", "binds first",
                  f"{fmt(claimed_depth, 'g')} m holds", f"{step} m step: peak speed [m/s]",
                  f"{step} m step: what fails"),
                 rows, ("", ".2f", ".2f", ".2f", "", "", ".3f", ""), caption=caption)


def state_feedback_table(designs: Mapping[str, StateFeedback], *, caption: str | None = None) -> Table:
    """State-feedback gains per vehicle, with ``k1 / m`` to show that every gain scales with the mass.

    Parameters
    ----------
    designs : mapping of str to StateFeedback
        Vehicle name to its design (e.g. `rovlib.pole_placement` of the same poles for each vehicle).
    caption : str, optional
        Caption shown above the table.

    Returns
    -------
    Table
        Columns: vehicle, ``k1`` [N/m], ``k2`` [N s/m], ``k3`` [N/(m s)] and ``k1 / m`` [1/s^2].

    Raises
    ------
    ValueError
        If a key is not a known vehicle name.
    """
    _mapping_of("designs", designs, StateFeedback, "StateFeedback designs")
    check_text("caption", caption, optional=True)
    rows = [(name, *(float(k) for k in d.K), float(d.K[0]) / get_vehicle(name).mass) for name, d in designs.items()]
    return Table(("vehicle", "k1 [N/m]", "k2 [N s/m]", "k3 [N/(m s)]", "k1 / m [1/s²]"), rows,
                 ("", ".5g", ".5g", ".5g", ".4g"), caption=caption)


def candidates_table(tuning: Tuning, *, parameter: str = "parameter", caption: str | None = None) -> Table:
    """Every candidate of a tuning scan: its metrics and what it breaks.

    Parameters
    ----------
    tuning : Tuning
        A `rovlib.tuning.fastest_feasible` result.
    parameter : str, optional
        Header of the family-parameter column (``"log10 ρ"``); default ``"parameter"``.
    caption : str, optional
        Caption shown above the table.

    Returns
    -------
    Table
        Columns: parameter, settling time [s], overshoot [%], peak speed [m/s], peak thrust [N], saturated [%] and
        the verdict (the specification's violations, "meets the spec" when there are none). A candidate that
        could not be built shows its error and dashes.
    """
    instance("tuning", tuning, Tuning, "a Tuning")
    check_text("parameter", parameter)
    check_text("caption", caption, optional=True)
    rows = []
    for c in tuning.candidates:
        m = c.metrics
        verdict = c.error or "; ".join(v.message for v in c.violations) or "meets the spec"
        if m is None:
            rows.append((c.parameter, None, None, None, None, None, verdict))
            continue
        rows.append((c.parameter, m.settling_time, m.overshoot_pct, m.peak_speed, m.peak_thrust,
                     100.0 * m.saturated_fraction, verdict))
    return Table((parameter, "t_s 2 % [s]", "overshoot [%]", "peak speed [m/s]", "peak thrust [N]",
                  "saturated [%]", "verdict"), rows, (".3g", ".1f", ".2f", ".3f", ".1f", ".2f", ""),
                 caption=caption)


def printed_table(table: Mapping[str, Mapping[str, PrintedDesign]], *, caption: str | None = None) -> Table:
    """The paper's Table 1 as printed, one row per design and vehicle.

    Parameters
    ----------
    table : mapping
        ``{design: {vehicle: PrintedDesign}}``, i.e. `rovlib.paper.TABLE1`.
    caption : str, optional
        Caption shown above the table.

    Returns
    -------
    Table
        Columns: design, vehicle, the printed ``K1 (Kp)``, ``K2 (Kd)``, ``Ki`` and ``t_s`` [s].
    """
    for name, column in mapping("table", table, "mappings of PrintedDesign").items():
        _mapping_of(f"table[{name!r}]", column, PrintedDesign, "PrintedDesign")
    check_text("caption", caption, optional=True)
    rows = [(d, n, p.kp, p.kd, p.ki, p.settling_time) for d, column in table.items() for n, p in column.items()]
    return Table(("design", "vehicle", "K1 (Kp)", "K2 (Kd)", "Ki", "t_s [s]"), rows,
                 ("", "", ".3f", ".3f", ".3f", ".1f"), caption=caption)


def routh_table(loops: Mapping[tuple[str, str], ClosedLoop], *, caption: str | None = None) -> Table:
    """The Routh test of linear closed loops next to their eigenvalues.

    Parameters
    ----------
    loops : mapping
        ``{(design, vehicle): ClosedLoop}`` from `rovlib.paper.closed_loop`.
    caption : str, optional
        Caption shown above the table.

    Returns
    -------
    Table
        Columns: design, vehicle, ``a2 a1``, ``a0``, whether Routh says stable, and the poles [1/s].
    """
    _mapping_of("loops", loops, ClosedLoop, "ClosedLoop")
    check_text("caption", caption, optional=True)
    rows = [(d, n, loop.a2 * loop.a1, loop.a0, loop.routh_stable, format_poles(loop.poles))
            for (d, n), loop in loops.items()]
    return Table(("design", "vehicle", "a2 a1", "a0", "Routh stable", "poles [1/s]"), rows,
                 ("", "", ".3g", ".3g", "", ""), caption=caption)


def design_results_table(results: Sequence[DesignResult], *, caption: str | None = None) -> Table:
    """Designs simulated on the standard step (`rovlib.paper.compare_designs`), one row each.

    Parameters
    ----------
    results : sequence of DesignResult
        The simulated designs.
    caption : str, optional
        Caption shown above the table.

    Returns
    -------
    Table
        Columns: label, the outer loop's ``kp`` [N/m], ``kd`` [N s/m] and ``ki`` [N/(m s)] (read from its law),
        whether the linear loop is stable, overshoot [%], 2 % settling time [s], peak speed and its limit [m/s],
        peak thrust and its limit [N], saturated time [%], and the paper's printed t_s [s] when any result
        carries one.
    """
    sequence_of("results", results, DesignResult, "DesignResult")
    check_text("caption", caption, optional=True)
    printed = any(math.isfinite(r.printed_settling_time) for r in results)
    rows = []
    for r in results:
        law, m = r.outer.law, r.metrics
        stable = "yes" if r.closed_loop.stable else "NO"
        rows.append([r.label, law.k_error, law.k_speed, law.k_integral, stable, m.overshoot_pct, m.settling_time,
                     m.peak_speed, m.speed_max, m.peak_thrust, m.thrust_max, 100.0 * m.saturated_fraction,
                     *([r.printed_settling_time] if printed else [])])
    headers = ["design / vehicle", "kp [N/m]", "kd [N s/m]", "ki [N/(m s)]", "stable", "overshoot [%]",
               "t_s 2 % [s]", "peak speed [m/s]", "limit [m/s]", "peak thrust [N]", "limit [N]", "saturated [%]"]
    formats = ["", ".3g", ".3g", ".3g", "", ".2f", ".1f", ".3f", ".2g", ".1f", ".1f", ".1f"]
    if printed:
        headers.append("printed t_s [s]")
        formats.append(".1f")
    return Table(headers, rows, formats, caption=caption)
