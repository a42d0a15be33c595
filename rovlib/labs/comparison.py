"""Chapter 6's lab: the three designs of Table 1 side by side on one vehicle, and why Table 1 cannot be reproduced.

The lab runs PID (Ziegler-Nichols), pole placement and LQR on the same step of the same vehicle, each with the gains
of one of three sets (`GAIN_SETS`): Table 1 as printed (`rovlib.paper.TABLE1`, read as chapter 6 reads it,
`rovlib.paper.PrintedDesign.pid`), the paper's recipes recomputed (Ziegler-Nichols' classic table, the paper's
poles `RECIPE_POLES`, Bryson's weights at rho = 1) or the book's designs tuned to meet the specification
(`rovlib.book_designs`). Each run is `rovlib.simulate` for `COMPARISON_RUN`, measured by `rovlib.step_metrics` with
the settling band and hold of the chosen definition (`SETTLING_DEFINITIONS`: the candidates chapter 6 weighs for
the paper's unstated t_s), and the readout (`comparison_html`) sets each design's settling time, overshoot and peak
thrust beside Table 1's printed t_s.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Sequence

from .. import paper
from .._validate import distance, instance, one_of, sequence_of, text
from ..designs import bryson_weights, lqr, pole_placement, ziegler_nichols
from ..laws import Controller
from ..metrics import StepMetrics
from ..references import step as step_reference
from ..specification import PAPER_SPECIFICATION, Violation
from ..tuning import book_designs
from ..vehicles import get_vehicle
from .readout import ERROR_COLOR, clause_text, shown_number
from .core import DT, LAM, STEP, VEHICLE, LabDesign, LabRun, LabSettings, Parameter, closed_loop_poles

if TYPE_CHECKING:
    from ..vehicles import Vehicle

__all__ = ["COMPARISON_RUN", "GAIN_SETS", "SETTLING_DEFINITIONS", "RECIPE_POLES", "RECIPE_INTEGRAL_RATE",
           "RECIPE_DEPTH", "RECIPE_RHO", "outer_loops", "ComparisonDesign", "unstable_designs", "COMPARISON_LAB",
           "comparison_html"]

COMPARISON_RUN = 300.0
"""Length of the comparison lab's runs [s]: chapter 6's (`rovlib.paper.compare_designs`' default)."""

GAIN_SETS = ("printed", "recipes", "tuned")
"""The gain sets the lab offers: Table 1 as printed, the paper's recipes recomputed, the book's tuned designs."""

SETTLING_DEFINITIONS = {
    "2 % band": (0.02, 0.0),
    "5 % band": (0.05, 0.0),
    "2 % band, in it the last 10 s": (0.02, 10.0),
    "5 % band, in it the last 10 s": (0.05, 10.0),
}
"""The settling-time definitions the lab offers, as `rovlib.step_metrics`' ``(band, hold [s])``: the 2 % and 5 %
bands chapter 6 tries for the paper's unstated t_s, each also with the chapter's rule that a run has settled only
when it has stayed in the band for the last 10 s (an unstable swing that passes through the band as the run ends
does not count)."""

RECIPE_POLES = (-0.625, -0.675, -38.2)
"""The paper's closed-loop poles for pole placement [1/s] (chapter 4)."""

RECIPE_INTEGRAL_RATE = 2e-4
"""eps of the recipe LQR's Bryson weights [1/s] (chapter 5), with the speed rate ``speed_max / RECIPE_DEPTH``."""

RECIPE_DEPTH = 8.0
"""Z of the recipe LQR's Bryson weights [m]: the paper's 8 m test, whatever the lab's step."""

RECIPE_RHO = 1.0
"""rho of the recipe LQR's Bryson weights."""


def outer_loops(vehicle: Vehicle | str, gains: str) -> dict:
    """The three designs' controllers of one gain set on one vehicle, in Table 1's order.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    gains : str
        One of `GAIN_SETS`: ``"printed"`` (Table 1's K1, K2, Ki as `rovlib.paper.PrintedDesign.pid`),
        ``"recipes"`` (`rovlib.ziegler_nichols`' classic PID, `rovlib.pole_placement` at `RECIPE_POLES`,
        `rovlib.lqr` with `rovlib.bryson_weights` at ``speed_max / RECIPE_DEPTH``, `RECIPE_INTEGRAL_RATE` and
        `RECIPE_RHO`), ``"tuned"`` (`rovlib.book_designs`).

    Returns
    -------
    dict of str to Controller
        ``{"PID": ..., "PP": ..., "LQR": ...}`` (`rovlib.paper.DESIGNS`); the printed and recipe designs at
        lambda = `rovlib.labs.settings.LAM`.

    Raises
    ------
    ValueError
        If the vehicle or the gain set is unknown.
    """
    return _outer_loops(get_vehicle(vehicle), one_of("gains", gains, GAIN_SETS))


def _outer_loops(vehicle: Vehicle, gains: str) -> dict:
    if gains == "tuned":
        designs = book_designs(vehicle)
        return {d: designs[d] for d in paper.DESIGNS}
    if gains == "printed":
        outers = {d: paper.printed_design(d, vehicle).pid for d in paper.DESIGNS}
    else:
        weights = bryson_weights(vehicle, vehicle.speed_max / RECIPE_DEPTH, RECIPE_INTEGRAL_RATE, RECIPE_RHO,
                                 depth=RECIPE_DEPTH)
        outers = {"PID": ziegler_nichols(vehicle, LAM).pid, "PP": pole_placement(vehicle, LAM, list(RECIPE_POLES)),
                  "LQR": lqr(vehicle, LAM, *weights)}
    return {d: Controller(vehicle, LAM, outer) for d, outer in outers.items()}


@dataclass(frozen=True)
class ComparisonDesign(LabDesign):
    """The comparison lab's `LabDesign`: its three runs, with what the readout sets beside them.

    Attributes
    ----------
    gains : str
        The gain set (one of `GAIN_SETS`).
    definition : str
        The settling-time definition (a key of `SETTLING_DEFINITIONS`); `LabDesign.specification` carries its
        band and hold.
    printed : tuple of float
        Table 1's printed t_s of each design on the vehicle [s], in the order of the runs.
    """

    gains: str = "printed"
    definition: str = "2 % band"
    printed: tuple = ()


def unstable_designs(design: ComparisonDesign) -> tuple[str, ...]:
    """The designs of a setting whose linear closed loop is unstable (a pole with Re >= 0), by label.

    Parameters
    ----------
    design : ComparisonDesign
        The lab's design at one setting.

    Returns
    -------
    tuple of str
        Labels of `design` (``"PID"``, ``"PP"``, ``"LQR"``), in order; empty when all three are stable.
    """
    instance("design", design, ComparisonDesign, "a ComparisonDesign (from the comparison lab's design)")
    return tuple(label for label, run in zip(design.labels, design.runs)
                 if any(p.real >= 0 for p in closed_loop_poles(run.controller)))


def _comparison_design(gains: str, settling: str, step: float, vehicle: str) -> ComparisonDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    one_of("settling", settling, tuple(SETTLING_DEFINITIONS))
    controllers = _outer_loops(vehicle, one_of("gains", gains, GAIN_SETS))
    band, hold = SETTLING_DEFINITIONS[settling]
    reference = step_reference(step)
    runs = tuple(LabRun(c, vehicle, reference) for c in controllers.values())
    return ComparisonDesign(
        controllers["PID"], COMPARISON_RUN, step, (vehicle,) * 3, tuple(controllers), DT, runs=runs,
        specification=replace(PAPER_SPECIFICATION, band=band, hold=hold), gains=gains, definition=settling,
        printed=tuple(paper.printed_design(d, vehicle).settling_time for d in controllers))


COMPARISON_LAB = LabSettings(
    name="comparison", title="Table 1: PID, pole placement and LQR side by side",
    parameters=(Parameter("gains", "gains", "printed", options=GAIN_SETS),
                Parameter("settling", "settling time", "2 % band", options=tuple(SETTLING_DEFINITIONS)),
                STEP, VEHICLE),
    design=_comparison_design, readout="comparison", legend=paper.DESIGNS)
"""Chapter 6's comparison: the gain set (`GAIN_SETS`), the settling-time definition (`SETTLING_DEFINITIONS`), the
step and the vehicle; the three designs run on the vehicle's step for `COMPARISON_RUN`."""

_GAIN_WORDS = {"printed": "Table 1's gains as printed (K<sub>1</sub>, K<sub>2</sub>, K<sub>i</sub> read as "
                          "k<sub>p</sub>, k<sub>d</sub>, k<sub>i</sub>)",
               "recipes": "the paper's recipes recomputed: Ziegler&ndash;Nichols' classic table, the paper's poles "
                          "&minus;0.625, &minus;0.675, &minus;38.2 1/s, Bryson's weights at &rho; = 1",
               "tuned": "the book's designs, tuned to meet the specification"}


def comparison_html(*, design: ComparisonDesign | None, metrics: Sequence[StepMetrics],
                    violations: Sequence[Sequence[Violation]], message: str = "") -> str:
    """The comparison lab's readout: each design's t_s under the chosen definition beside Table 1's, as HTML.

    One column per design (PID, PP, LQR): its settling time under the design's definition, Table 1's printed t_s,
    the difference, the overshoot, the peak thrust and the saturated share of the run, then each design's verdict
    against the paper's specification measured with that definition.

    Parameters
    ----------
    design : ComparisonDesign or None
        The setting run; None when it was infeasible (only `message` shows).
    metrics : sequence of StepMetrics
        The runs' metrics, in the order of ``design.labels``; empty when infeasible.
    violations : sequence of sequence of Violation
        ``design.specification.violations(m)`` for each of `metrics`.
    message : str, optional
        A warning, plain text (it is escaped); default none.

    Returns
    -------
    str
        HTML.
    """
    if design is not None:
        instance("design", design, ComparisonDesign, "a ComparisonDesign or None")
    sequence_of("metrics", metrics, StepMetrics, "StepMetrics", min_length=0)
    sequence_of("violations", violations, (list, tuple), "sequences of Violation", min_length=0)
    text("message", message)
    parts = []
    if message:
        parts.append(f'<p style="color:{ERROR_COLOR}"><b>&#9888; {html.escape(message)}</b></p>')
    if design is None or not metrics:
        return "".join(parts)
    vehicle, spec = design.plants[0], design.specification

    def settling(m):
        return "not settled" if math.isnan(m.settling_time) else f"{m.settling_time:.1f} s"

    def gap(m, printed):
        return "&ndash;" if math.isnan(m.settling_time) else f"{shown_number(m.settling_time - printed, 1)} s"

    rows = [(f"t<sub>s</sub>, {html.escape(design.definition)}", [settling(m) for m in metrics]),
            ("Table 1's printed t<sub>s</sub>", [f"{p:.1f} s" for p in design.printed]),
            ("simulated minus printed", [gap(m, p) for m, p in zip(metrics, design.printed)]),
            ("overshoot", [f"{shown_number(m.overshoot_pct, 2)} %" for m in metrics]),
            ("peak thrust", [f"{m.peak_thrust:.1f} N ({m.peak_thrust / m.thrust_max:.2f} of the limit)"
                             for m in metrics]),
            ("thrust saturated", [f"{100 * m.saturated_fraction:.1f} % of the run" if m.saturated_fraction > 0
                                  else "never" for m in metrics])]
    head = "".join(f"<th>{html.escape(label)}</th>" for label in design.labels)
    cells = "".join(f"<tr><td>{name}</td>" + "".join(f"<td style='text-align:right'>{x}</td>" for x in values)
                    + "</tr>" for name, values in rows)
    verdicts = []
    for label, broken, m in zip(design.labels, violations, metrics):
        verdicts.append(f"{label}: meets the paper's specification." if not broken else
                        f"{label}: does not meet the paper's specification: "
                        + "; ".join(html.escape(clause_text(v, m)) for v in broken) + ".")
    parts.append(f"<p><b>{' '.join(verdicts)}</b> {vehicle.name}, {design.step:g} m step, run of "
                 f"{design.t_final:.0f} s; settled: within the {100 * spec.band:g} % band by the end of the run"
                 f"{f', in it for more than the last {spec.hold:g} s' if spec.hold else ''}.</p>")
    parts.append("<table style='border-collapse:collapse;font-size:90%'><tr><th style='text-align:left'>metric"
                 f"</th>{head}</tr>{cells}</table>")
    parts.append(f"<p style='font-size:85%'>Gains: {_GAIN_WORDS[design.gains]}; FLC &lambda; = "
                 f"{design.controller.lam:g} 1/s.</p>")
    return "".join(parts)
