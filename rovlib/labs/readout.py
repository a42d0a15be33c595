"""The HTML readout under a lab's figure. It only formats: every number it shows is computed by the caller.

A step lab's readout (`readout_html`) shows one run; the 2-DOF lab's (`plants_html`) shows the runs on its plants
side by side, with the settling time over T_min.

The readout lists overshoot, steady-state error, peak speed, 2 % settling time, peak thrust and the saturated
share of the run, marks each clause of the lab's `rovlib.Specification` pass or fail from the clauses of the
specification's own ``violations`` (`rovlib.Violation`), and states the verdict in the digits it shows
(`clause_text`: a run that misses a limit by less than the last digit shown is "at the limit", and the words say by
how little it fails). A warning (an infeasible setting, an unstable linear loop) shows in red above it.
"""

from __future__ import annotations

import html
import math
from typing import TYPE_CHECKING, Sequence

from .._validate import finite_array, instance, mapping, number, sequence_of, text
from ..laws import PID, Controller, StateFeedback
from ..metrics import StepMetrics
from ..specification import Clause, Specification, Violation
from ..vehicles import Vehicle
from ..tables import format_poles
from ..twodof import DRAG_FACTORS, MASS_FACTORS
from .core import LabDesign
from .real_vehicle import EstimatedRun
from .sliding_mode import SlidingSummary

if TYPE_CHECKING:
    import numpy as np

__all__ = ["PASS_COLOR", "FAIL_COLOR", "ERROR_COLOR", "CLAUSES", "shown_number", "clause_text", "specification_limits",
           "readout_html",
           "design_summary", "plants_html", "two_dof_summary", "move_summary", "SUMMARIES", "robustness_summary",
           "sliding_mode_summary", "real_vehicle_summary"]

PASS_COLOR, FAIL_COLOR, ERROR_COLOR = "#009E73", "#D55E00", "#B00020"
"""Okabe-Ito green and vermilion for pass and fail; a dark red for warnings."""

CLAUSES = (Clause.OVERSHOOT, Clause.STEADY_STATE_ERROR, Clause.SPEED, Clause.SETTLING, Clause.SATURATION)
"""The specification's clauses in the readout's row order."""


def shown_number(value: float, decimals: int) -> str:
    """`value` with `decimals` decimals, as a readout shows it: a true minus sign, and no sign on a value that rounds to
    zero (never "&minus;0.00").

    Parameters
    ----------
    value : float
        The number.
    decimals : int
        Decimals shown, in [0, 12].

    Returns
    -------
    str

    Examples
    --------
    >>> shown_number(-0.0001, 2), shown_number(-1.234, 2)
    ('0.00', '\u22121.23')
    """
    instance("value", value, (int, float), "a real number")
    if isinstance(decimals, bool) or not isinstance(decimals, int):
        raise TypeError(f"decimals must be an int in [0, 12]; got {type(decimals).__name__}")
    if not 0 <= decimals <= 12:
        raise ValueError(f"decimals must be an int in [0, 12]; got {decimals}")
    text_ = f"{value:.{decimals}f}"
    if float(text_) == 0:
        return text_.lstrip("-")
    return text_.replace("-", "\u2212")


def _words(name: str, value: float, limit: float, decimals: int, unit: str, *, value_unit: str | None = None,
           over: str | None = None, at: str | None = None, note: str = "", magnitude: bool = False) -> str:
    """One broken upper limit in words, in the digits shown (weblab/readout.js's ``verdictWords``, word for word)."""
    size = abs(value) if magnitude else value
    shown = shown_number(value, decimals)
    u = f" {unit}" if unit else ""
    shown_unit = unit if value_unit is None else value_unit
    vu = f" {shown_unit}" if shown_unit else ""
    head = f"{name} {shown}{vu}"
    if size > limit and not float(f"{size:.{decimals}f}") > limit:
        half = f"{0.5 * 10.0 ** -decimals:.{decimals + 1}f}"
        return (f"{head}, at the {at if at is not None else f'limit {limit:g}'}{u} (over it by less than {half}{u}"
                f"{f'; {note}' if note else ''})")
    return f"{head}{over if over is not None else f' > limit {limit:g}'}{u}{f' ({note})' if note else ''}"


def clause_text(violation: Violation, metrics: StepMetrics) -> str:
    """A broken clause in words, in the digits the readout shows (the static labs' readout writes the same words).

    The value has the readout's decimals (overshoot 2, peak speed 3, saturated share 1 in percent, steady-state error
    2 in cm). Where the run breaks the limit by less than the last digit shown, the shown value is the limit's, and
    the text says so: "peak speed 0.500 m/s, at the limit 0.5 m/s (over it by less than 0.0005 m/s)".

    Parameters
    ----------
    violation : Violation
        A clause `specification` finds broken in `metrics`.
    metrics : StepMetrics
        The run's metrics (its thrust limit and settling band).

    Returns
    -------
    str
        Plain text.

    Examples
    --------
    >>> import rovlib as rl
    >>> m = rl.step_metrics(rl.simulate(rl.RRC, rl.Controller(rl.RRC, 0.1), 8.0, 300.0))
    >>> [clause_text(v, m) for v in rl.PAPER_SPECIFICATION.violations(m)]
    ['peak speed 0.294 m/s > limit 0.2 m/s']
    """
    instance("violation", violation, Violation, "a Violation (from Specification.violations)")
    instance("metrics", metrics, StepMetrics, "a StepMetrics")
    v, clause = violation, violation.clause
    if clause is not Clause.SETTLING and math.isnan(v.value):
        return v.message
    if clause is Clause.OVERSHOOT:
        return _words("overshoot", v.value, v.limit, 2, "%")
    if clause is Clause.SPEED:
        return _words("peak speed", v.value, v.limit, 3, "m/s")
    if clause is Clause.SATURATION:
        if math.isnan(metrics.peak_thrust):
            return v.message
        return _words("thrust saturated", 100 * v.value, 0.0, 1, "%", value_unit="% of the run",
                      note=f"thrust limit {metrics.thrust_max:.1f} N")
    if clause is Clause.STEADY_STATE_ERROR:
        limit = 100 * v.limit
        return _words("steady-state error", 100 * v.value, limit, 2, "cm", over=f", |e| > {limit:g}",
                      at=f"limit |e| = {limit:g}", magnitude=True)
    return f"not within the {100 * metrics.band:g} % band by the end of the run"


def _optional(name: str, value, cls):
    """`value` if it is None or a `cls`, or raise naming `name`."""
    return value if value is None else instance(name, value, cls, f"a {cls.__name__} or None")


def specification_limits(specification: Specification, vehicle: Vehicle) -> dict[Clause, str]:
    """The limit of each clause of `specification`, as the readout shows it.

    Parameters
    ----------
    specification : Specification
        The lab's specification.
    vehicle : Vehicle
        The simulated vehicle (its speed limit).

    Returns
    -------
    dict of Clause to str
        HTML by clause of `CLAUSES`; `Clause.SATURATION` only when the specification forbids it.
    """
    instance("specification", specification, Specification, "a Specification")
    instance("vehicle", vehicle, Vehicle, "a Vehicle")
    s = specification
    limits = {Clause.OVERSHOOT: f"&le; {s.overshoot_max_pct:g} %",
              Clause.STEADY_STATE_ERROR: f"|e<sub>ss</sub>| &le; {100 * s.error_max:g} cm",
              Clause.SPEED: f"&le; {vehicle.speed_max:g} m/s ({vehicle.name} limit)",
              Clause.SETTLING: f"within the {100 * s.band:g} % band by the end of the run"}
    if not s.allow_saturation:
        limits[Clause.SATURATION] = "never"
    return limits


def _mark(clause: Clause, violations: Sequence[Violation]) -> str:
    if any(v.clause is clause for v in violations):
        return f'<b style="color:{FAIL_COLOR}">&#10007; fail</b>'
    return f'<b style="color:{PASS_COLOR}">&#10003; pass</b>'


def readout_html(*, metrics: StepMetrics | None, violations: Sequence[Violation], limits: dict[Clause, str],
                 vehicle: Vehicle | None, step: float | None, t_final: float | None, message: str = "",
                 summary: str = "") -> str:
    """The readout as HTML.

    Parameters
    ----------
    metrics : StepMetrics or None
        Metrics of the run shown; None when the setting was infeasible (only `message` and `summary` show).
    violations : sequence of Violation
        ``specification.violations(metrics)``.
    limits : dict of Clause to str
        The specification's limit per clause of `CLAUSES`, as HTML (`specification_limits`); a clause missing
        from it is shown without a limit and without a mark.
    vehicle : Vehicle or None
        The simulated vehicle (None only without `metrics`).
    step : float or None
        Step size [m] (None only without `metrics`).
    t_final : float or None
        Length of the run [s] (None only without `metrics`).
    message : str, optional
        A warning, plain text (it is escaped); default none.
    summary : str, optional
        The design line under the table (HTML, from `design_summary`).

    Returns
    -------
    str
        HTML.
    """
    _optional("metrics", metrics, StepMetrics)
    sequence_of("violations", violations, Violation, "Violation", min_length=0)
    mapping("limits", limits, "texts by Clause", min_length=0)
    _optional("vehicle", vehicle, Vehicle)
    for name, value in (("vehicle", vehicle), ("step", step), ("t_final", t_final)):
        if value is None and metrics is not None:
            raise TypeError(f"{name} must be given with the metrics of a run; got None")
        if value is not None and name != "vehicle":
            number(name, value)
    text("message", message)
    text("summary", summary)
    parts = []
    if message:
        parts.append(f'<p style="color:{ERROR_COLOR}"><b>&#9888; {html.escape(message)}</b></p>')
    if metrics is not None:
        m = metrics
        settling = (f"{m.settling_time:.1f} s" if not math.isnan(m.settling_time)
                    else f"not settled within {t_final:.0f} s")
        saturated = f"{100 * m.saturated_fraction:.1f} % of the run" if m.saturated_fraction > 0 else "never"
        rows = [("overshoot", Clause.OVERSHOOT, f"{m.overshoot_pct:.2f} %"),
                ("steady-state error", Clause.STEADY_STATE_ERROR, f"{shown_number(100 * m.steady_state_error, 2)} cm"),
                ("peak speed", Clause.SPEED, f"{m.peak_speed:.3f} m/s"),
                ("2 % settling time", Clause.SETTLING, settling),
                ("peak thrust", None, f"{m.peak_thrust:.1f} N"),
                ("thrust saturated", Clause.SATURATION, saturated)]
        cells = []
        for label, clause, value in rows:
            if clause is None:
                limit, mark = f"thrust limit {vehicle.thrust_max:.1f} N", ""
            else:
                limit = limits.get(clause, "")
                mark = _mark(clause, violations) if clause in limits else ""
            cells.append(f"<tr><td>{label}</td><td style='text-align:right'>{value}</td><td>{limit}</td>"
                         f"<td>{mark}</td></tr>")
        verdict = ("Meets the paper's specification." if not violations
                   else "Does not meet the paper's specification: "
                   + "; ".join(html.escape(clause_text(v, m)) for v in violations) + ".")
        parts.append(f"<p><b>{verdict}</b> {vehicle.name}, {step:g} m step, run of {t_final:.0f} s.</p>")
        parts.append("<table style='border-collapse:collapse;font-size:90%'><tr><th style='text-align:left'>"
                     "metric</th><th>value</th><th style='text-align:left'>paper's specification</th><th></th></tr>"
                     + "".join(cells) + "</table>")
    parts.append(f"<p style='font-size:85%'>{summary}</p>")
    return "".join(parts)


def _gains(controller: Controller) -> str:
    outer = controller.outer
    if isinstance(outer, PID):
        return (f"outer-loop gains k<sub>p</sub> = {outer.kp:.3g} N/m, k<sub>i</sub> = {outer.ki:.3g} N/(m s), "
                f"k<sub>d</sub> = {outer.kd:.3g} N s/m")
    if isinstance(outer, StateFeedback):
        k1, k2, k3 = outer.K
        return (f"state feedback v = &minus;K x<sub>a</sub>, K = [{k1:.3g} N/m, {k2:.3g} N s/m, "
                f"{k3:.3g} N/(m s)]")
    return f"FLC alone, &lambda; = {controller.lam:.3g} 1/s"


def design_summary(controller: Controller, poles: np.ndarray, initial_thrust: float,
                   classic: PID | None = None) -> str:
    """The design line of the readout: gains, closed-loop poles, initial thrust demand, a classic tuning.

    Parameters
    ----------
    controller : Controller
        The lab's controller.
    poles : array_like
        Its linear closed-loop poles [1/s].
    initial_thrust : float
        The thrust it commands at the start of the step, before saturation [N].
    classic : PID, optional
        A classic tuning to show next to the gains (the PID lab's Ziegler-Nichols gains).

    Returns
    -------
    str
        HTML.
    """
    instance("controller", controller, Controller, "a Controller")
    finite_array("poles", poles, dtype=complex)
    number("initial_thrust", initial_thrust, "N")
    _optional("classic", classic, PID)
    parts = [f"{_gains(controller)}.", f"Linear closed-loop poles {format_poles(poles)} 1/s.",
             f"Initial thrust demand {initial_thrust:.1f} N."]
    if classic is not None:
        parts.append(f"Ziegler&ndash;Nichols for {controller.model.name} at &lambda; = {controller.lam:.3g} 1/s: "
                     f"k<sub>p</sub> = {classic.kp:.3g}, k<sub>i</sub> = {classic.ki:.3g}, "
                     f"k<sub>d</sub> = {classic.kd:.3g}.")
    return " ".join(parts)


def _ratio(value: float, limit: float) -> str:
    return "&ndash;" if math.isnan(value) else f"{value / limit:.3f}"


def plants_html(*, design: LabDesign | None, metrics: Sequence[StepMetrics],
                violations: Sequence[Sequence[Violation]], limits: dict[Clause, str], message: str = "",
                summary: str = "") -> str:
    """The readout of a lab that runs one reference on several plants (the 2-DOF lab), as HTML.

    One column per plant: t_s / T_min, 2 % settling time, overshoot, peak speed over its limit, peak thrust over
    its limit, the saturated share of the run and the final error, each clause of the specification marked pass
    or fail, then each plant's verdict with the specification's messages.

    Parameters
    ----------
    design : LabDesign or None
        The design run (its plants, labels, run length and `minimum_time`); None when the setting was infeasible
        (only `message` and `summary` show).
    metrics : sequence of StepMetrics
        Metrics of each plant's run, in the order of ``design.plants``; empty when infeasible.
    violations : sequence of sequence of Violation
        ``specification.violations(m)`` for each of `metrics`.
    limits : dict of Clause to str
        The specification's limit per clause of `CLAUSES` (`specification_limits`).
    message : str, optional
        A warning, plain text (it is escaped); default none.
    summary : str, optional
        The design line under the table (HTML, from `two_dof_summary`).

    Returns
    -------
    str
        HTML.
    """
    _optional("design", design, LabDesign)
    sequence_of("metrics", metrics, StepMetrics, "StepMetrics", min_length=0)
    for i, broken in enumerate(sequence_of("violations", violations, (list, tuple), "sequences of Violation", min_length=0)):
        sequence_of(f"violations[{i}]", broken, Violation, "Violation", min_length=0)
    mapping("limits", limits, "texts by Clause", min_length=0)
    text("message", message)
    text("summary", summary)
    parts = []
    if message:
        parts.append(f'<p style="color:{ERROR_COLOR}"><b>&#9888; {html.escape(message)}</b></p>')
    if design is not None and metrics:
        t_min = design.minimum_time
        rows = [("t<sub>s</sub> / T<sub>min</sub>", None, "as small as possible",
                 [_ratio(m.settling_time, t_min) for m in metrics]),
                ("2 % settling time", Clause.SETTLING, limits.get(Clause.SETTLING, ""),
                 [f"{m.settling_time:.2f} s" if not math.isnan(m.settling_time) else "not settled"
                  for m in metrics]),
                ("overshoot", Clause.OVERSHOOT, limits.get(Clause.OVERSHOOT, ""),
                 [f"{m.overshoot_pct:.2f} %" for m in metrics]),
                ("peak speed / limit", Clause.SPEED, limits.get(Clause.SPEED, ""),
                 [f"{m.peak_speed / m.speed_max:.3f} ({m.peak_speed:.3f} m/s)" for m in metrics]),
                ("peak thrust / limit", None, f"thrust limit {design.plants[0].thrust_max:.1f} N",
                 [f"{m.peak_thrust / m.thrust_max:.3f}" for m in metrics]),
                ("thrust saturated", Clause.SATURATION, limits.get(Clause.SATURATION, "allowed"),
                 [f"{100 * m.saturated_fraction:.1f} % of the run" if m.saturated_fraction > 0 else "never"
                  for m in metrics]),
                ("final error", Clause.STEADY_STATE_ERROR, limits.get(Clause.STEADY_STATE_ERROR, ""),
                 [f"{shown_number(100 * m.steady_state_error, 2)} cm" for m in metrics])]
        head = "".join(f"<th>{html.escape(label)}</th>" for label in design.labels)
        cells = []
        for label, clause, limit, values in rows:
            marked = [f"{value} {_mark(clause, v) if clause in limits else ''}".strip()
                      for value, v in zip(values, violations)]
            cells.append(f"<tr><td>{label}</td><td>{limit}</td>"
                         + "".join(f"<td style='text-align:right'>{x}</td>" for x in marked) + "</tr>")
        verdicts = []
        for label, v, m in zip(design.labels, violations, metrics):
            verdict = ("meets the paper's specification" if not v
                       else "does not meet the paper's specification: "
                       + "; ".join(html.escape(clause_text(x, m)) for x in v))
            verdicts.append(f"{html.escape(label)}: {verdict}.")
        parts.append(f"<p><b>{' '.join(verdicts)}</b> {design.plants[0].name}, {design.step:g} m move, "
                     f"T<sub>min</sub> = {t_min:.2f} s, run of {design.t_final:.0f} s.</p>")
        parts.append("<table style='border-collapse:collapse;font-size:90%'><tr><th style='text-align:left'>"
                     "metric</th><th style='text-align:left'>paper's specification</th>" + head + "</tr>"
                     + "".join(cells) + "</table>")
    parts.append(f"<p style='font-size:85%'>{summary}</p>")
    return "".join(parts)


def two_dof_summary(design: LabDesign) -> str:
    """The design line of the 2-DOF lab: the shaped move, its limits and the feedback.

    Parameters
    ----------
    design : LabDesign
        The 2-DOF lab's design (its `move` and `controller`).

    Returns
    -------
    str
        HTML.
    """
    instance("design", design, LabDesign, "a LabDesign (from a lab's design)")
    move, controller = design.move, design.controller
    shaped = "the nine mismatched plants" if design.robust else "the nominal plant"
    return (f"Reference: the {move.kind} move for {shaped}, T = {move.duration:.2f} s, thrust &le; "
            f"{move.vehicle.thrust_max:.1f} N, speed &le; {move.vehicle.speed_max:.3f} m/s. Feedback: FLC "
            f"&lambda; = {controller.lam:.3g} 1/s with an integral k<sub>i</sub> = {controller.outer.ki:.3g} "
            f"N/(m s).")


# --- the minimum-time lab ---------------------------------------------------------------------------------------

def move_summary(design: LabDesign) -> str:
    """The design line of the minimum-time lab: the move's arcs, switch times, duration against T_min, the feedback.

    Parameters
    ----------
    design : LabDesign
        The minimum-time lab's design (its `move`, `minimum_time` and `controller`).

    Returns
    -------
    str
        HTML.
    """
    instance("design", design, LabDesign, "a LabDesign (from a lab's design)")
    move, controller, vehicle = design.move, design.controller, design.plants[0]
    switches = ", ".join(f"{t:.2f}" for t in move.switch_times)
    arcs = (f"full thrust for {move.accelerate_time:.2f} s, a cruise of {move.cruise_time:.2f} s at "
            f"{move.peak_speed:.3f} m/s, full reverse thrust for {move.brake_time:.2f} s" if move.cruise_time > 0
            else f"full thrust for {move.accelerate_time:.2f} s up to {move.peak_speed:.3f} m/s, full reverse "
                 f"thrust for {move.brake_time:.2f} s")
    return (f"The {move.kind} move within thrust &le; {move.vehicle.thrust_max:.1f} N "
            f"({move.vehicle.thrust_max / vehicle.thrust_max:.2f} u<sub>max</sub>) and speed &le; "
            f"{move.vehicle.speed_max:.3f} m/s ({move.vehicle.speed_max / vehicle.speed_max:.2f} w<sub>max</sub>): "
            f"{arcs}; the thrust switches at t = {switches} s. It takes T = {move.duration:.2f} s, "
            f"{move.duration / design.minimum_time:.3f} T<sub>min</sub> (T<sub>min</sub> = "
            f"{design.minimum_time:.2f} s at the full limits). Feedback: the 2-DOF design's FLC &lambda; = "
            f"{controller.lam:.3g} 1/s with an integral k<sub>i</sub> = {controller.outer.ki:.3g} N/(m s).")


# --- the robustness lab -----------------------------------------------------------------------------------------

def robustness_summary(design: LabDesign) -> str:
    """The design line of the robustness lab: the design and its gains, the true plant, its point on the map.

    Parameters
    ----------
    design : LabDesign
        The robustness lab's design (its `design_name`, `controller`, `plants`, `disturbances` and `move`).

    Returns
    -------
    str
        HTML.
    """
    instance("design", design, LabDesign, "a LabDesign (from a lab's design)")
    model, plant = design.plants
    controller, force = design.controller, design.disturbances[1]
    km, kc = plant.mass_factor, plant.drag_factor
    law = controller.law
    what = f"the book's {design.design_name}" if design.move is None else (
        f"the book's robust 2-DOF design, its {design.move.kind} move shaped for the nine plants, "
        f"T = {design.move.duration:.2f} s")
    what += (f", FLC &lambda; = {controller.lam:.3g} 1/s; thrust law gains k<sub>error</sub> = {law.k_error:.4g} N/m, "
             f"k<sub>speed</sub> = {law.k_speed:.4g} N s/m, k<sub>integral</sub> = {law.k_integral:.4g} N/(m s)")
    masses, drags = (min(MASS_FACTORS), max(MASS_FACTORS)), (min(DRAG_FACTORS), max(DRAG_FACTORS))
    box = "inside" if masses[0] <= km <= masses[1] and drags[0] <= kc <= drags[1] else "outside"
    trim = (f"a trim disturbance of {force:.1f} N ({'up' if force > 0 else 'down'})" if force != 0
            else "no trim disturbance")
    return (f"Design: {what}; its model is the nominal {model.name} (m = {model.mass:.4g} kg, c = {model.drag:.4g} "
            f"kg/m). True plant: m = {plant.mass:.4g} kg, c = {plant.drag:.4g} kg/m, {trim}. On chapter 9's "
            f"mismatch map this is the point (mass &times;{km:g}, drag &times;{kc:g}), {box} the box of the nine "
            f"plants (mass &times;{masses[0]:g}&ndash;{masses[1]:g}, drag &times;{drags[0]:g}&ndash;{drags[1]:g}).")


SUMMARIES = {"two_dof": two_dof_summary, "minimum_time": move_summary, "robustness": robustness_summary}
"""The design line of each lab with a ``"plants"`` readout, by lab name."""


def sliding_mode_summary(design: LabDesign, sliding) -> str:
    """The design line of the sliding mode lab: the SMC's numbers, its sliding variable and both runs' chattering.

    Parameters
    ----------
    design : LabDesign
        The sliding mode lab's design (its `controller`, a SlidingMode).
    sliding : SlidingSummary or None
        The runs' summary (`rovlib.labs.settings.sliding_summary`); None when the runs failed.

    Returns
    -------
    str
        HTML.
    """
    instance("design", design, LabDesign, "a LabDesign (from a lab's design)")
    instance("sliding", sliding, SlidingSummary, "a SlidingSummary (from sliding_summary)")
    c = design.controller
    gain = c.disturbance_max + c.eta * c.mass_max
    parts = [f"SMC: &lambda; = {c.lam:.3g} 1/s, cruise v<sub>c</sub> = {c.cruise_speed:.3f} m/s, &phi; = "
             f"{c.boundary_layer:.3g} m/s, K<sub>0</sub> = {gain:.3g} N, noise gain &lambda;K<sub>0</sub>/&phi; = "
             f"{c.lam * gain / c.boundary_layer:.0f} N/m; designed for mass &times;{c.mass_range[0]:.2f}&ndash;"
             f"{c.mass_range[1]:.2f}, drag &times;{c.drag_range[0]:.2f}&ndash;{c.drag_range[1]:.2f}."]
    if sliding is not None:
        reach = "never" if math.isnan(sliding.reach_time) else f"at {sliding.reach_time:.1f} s"
        parts.append(f"Sliding variable: in the layer |s| &le; &phi; first {reach}, "
                     f"{sliding.in_layer_pct:.0f} % of the time after 100 s. Thrust std after 100 s "
                     f"(chattering): {sliding.thrust_std[0]:.3f} N (SMC), {sliding.thrust_std[1]:.3f} N (2-DOF).")
    return " ".join(parts)


def real_vehicle_summary(design: LabDesign, estimated) -> str:
    """The line the real vehicle lab adds: the run's sampling, sensor and thruster, and its limit cycle.

    Parameters
    ----------
    design : LabDesign
        The real vehicle lab's design (its one run).
    estimated : EstimatedRun or None
        The run's view and cycle (`rovlib.labs.settings.estimated_run`); None when the run failed.

    Returns
    -------
    str
        HTML.
    """
    instance("design", design, LabDesign, "a LabDesign (from a lab's design)")
    instance("estimated", estimated, EstimatedRun, "an EstimatedRun (from estimated_run)")
    run = design.runs[0]
    sensor, actuator = run.sensor, run.actuator
    speed = {"KalmanSpeed": "a Kalman estimate", "DifferenceSpeed": "a finite difference"}.get(
        type(sensor).__name__, "measured")
    parts = [f"Sampled every {run.sample_time:g} s; depth noise {1e3 * sensor.noise_std:g} mm; speed {speed}; "
             f"thruster lag {actuator.lag:g} s, deadband {actuator.deadband:g} N."]
    if estimated is not None:
        cycle = estimated.cycle
        parts.append("No limit cycle." if cycle is None else
                     f"Limit cycle: period {cycle.period:.0f} s, depth amplitude {cycle.depth_amplitude:.3f} m, "
                     f"command amplitude {cycle.command_amplitude:.2f} N.")
    return " ".join(parts)
