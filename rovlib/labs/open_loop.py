"""The open-loop lab (chapter 1): the heave model under a constant thrust from rest, simulated and in closed form.

The lab sets a constant thrust ``u`` (a fraction of the vehicle's thrust limit), a constant trim disturbance ``d``
and the true plant's mass and drag over the model's, runs `rovlib.simulate` with `rovlib.OpenLoop` on that plant,
and draws the run against the closed-form solution of ``m z'' + c z'|z'| + d = u`` from rest (`heave_from_rest`).
With the net force ``F = u - d`` and ``s = sign(F)``::

    z'(t) = s v tanh(k t),   z(t) = s (m/c) log cosh(k t),   v = sqrt(|F|/c),   k = sqrt(|F| c)/m,

so the speed tends to the terminal speed ``v`` and reaches 95 % of it at ``t95 = atanh(0.95)/k``. The readout says
``v``, ``t95``, and whether the vehicle's speed limit is reachable at all: at full thrust the terminal speed is
``sqrt(|s u_max - d|/c)``, which for NEROV stays below its limit.

>>> design = OPEN_LOOP_LAB.design(**OPEN_LOOP_LAB.defaults("NEROV"))
>>> summary = open_loop_summary(design)
>>> round(summary.full_thrust_speed, 3), summary.vehicle.speed_max, summary.limit_reachable
(0.443, 0.6, False)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import instance, metric, number
from ..laws import OpenLoop
from ..simulation import Response
from ..vehicles import Vehicle, get_vehicle, mismatched_plant
from .readout import shown_number
from .core import RUN_LADDER, VEHICLE, LabDesign, LabSettings, Parameter

__all__ = ["OPEN_LOOP_DT", "SPEED_FRACTION", "RUN_T95", "MIN_TARGET", "HeaveFromRest", "heave_from_rest",
           "OpenLoopSummary", "open_loop_summary", "thrust_for_speed", "closed_form_response", "run_length",
           "verdict_text", "OPEN_LOOP_LAB"]

OPEN_LOOP_DT = 0.1
"""Output grid of the open-loop lab [s]: a quarter of the shortest speed time constant ``m/sqrt(c u_max)`` over the
sliders' ranges is about 0.15 s, which `rovlib.simulate` requires of its grid."""

SPEED_FRACTION = 0.95
"""The share of the terminal speed whose time the readout gives (``t95``)."""

RUN_T95 = 4.0
"""Multiple of ``t95`` a run covers (the shortest of `rovlib.labs.settings.RUN_LADDER` that does, else the last):
after ``4 t95`` the speed is within 1e-6 of the terminal speed."""


MIN_TARGET = 1e-3
"""Smallest depth at the end of a run [m] that the lab's design takes as its target. The open loop follows no
reference; its design's reference is the closed form's depth at the end of the run, which `rovlib.step_metrics`
measures the run against (its peak speed is the run's). A run that ends nearer the surface (no net force) has
reference 0 and no metrics."""


@dataclass(frozen=True)
class HeaveFromRest:
    """The closed-form run from rest under a constant net force ``F = u - d``.

    Attributes
    ----------
    plant : Vehicle
        The plant (its true mass and drag).
    thrust : float
        The applied thrust u [N] (the command clipped to the thrust limit).
    disturbance : float
        The disturbance force d [N].
    net_force : float
        ``F = u - d`` [N], positive downwards.
    terminal_speed : float
        ``v = sqrt(|F|/c)`` [m/s], the size of the speed the run tends to.
    rate : float
        ``k = sqrt(|F| c)/m`` [1/s]; 0 when F = 0.
    t95 : float
        Time to `SPEED_FRACTION` of the terminal speed, ``atanh(0.95)/k`` [s]; NaN when F = 0 (the vehicle stays at
        rest).
    """

    plant: Vehicle
    thrust: float
    disturbance: float
    net_force: float
    terminal_speed: float
    rate: float
    t95: float

    def speed(self, t) -> np.ndarray:
        """The speed ``s v tanh(k t)`` [m/s] at times `t` [s] >= 0."""
        t = np.asarray(t, dtype=float)
        return math.copysign(1.0, self.net_force) * self.terminal_speed * np.tanh(self.rate * t)

    def depth(self, t) -> np.ndarray:
        """The depth ``s (m/c) log cosh(k t)`` [m] at times `t` [s] >= 0, without overflow."""
        x = self.rate * np.asarray(t, dtype=float)
        log_cosh = x + np.log1p(np.exp(-2.0 * x)) - math.log(2.0)
        return math.copysign(1.0, self.net_force) * self.plant.mass / self.plant.drag * log_cosh


def heave_from_rest(plant: Vehicle | str, thrust: float, disturbance: float = 0.0) -> HeaveFromRest:
    """The closed-form solution of ``m z'' + c z'|z'| + d = u`` from rest with u and d constant.

    Parameters
    ----------
    plant : Vehicle or str
        The plant.
    thrust : float
        Commanded thrust u [N], positive downwards; clipped to the plant's thrust limit as `rovlib.simulate` clips it.
    disturbance : float, optional
        Disturbance force d [N] (an upward trim error is positive); default 0.

    Returns
    -------
    HeaveFromRest

    Raises
    ------
    ValueError
        If the plant is unknown or a force is not finite.
    TypeError
        If a force is not a real number.

    Examples
    --------
    >>> run = heave_from_rest("SIRI", 96.0)
    >>> round(run.terminal_speed, 3), round(run.t95, 2)
    (1.151, 2.71)
    """
    plant = get_vehicle(plant, "plant")
    thrust = number("thrust", thrust, "N")
    disturbance = number("disturbance", disturbance, "N")
    u = min(max(thrust, -plant.thrust_max), plant.thrust_max)
    force = u - disturbance
    size = abs(force)
    rate = math.sqrt(size * plant.drag) / plant.mass
    t95 = math.atanh(SPEED_FRACTION) / rate if rate > 0 else math.nan
    return HeaveFromRest(plant, u, disturbance, force, math.sqrt(size / plant.drag), rate, t95)


def thrust_for_speed(plant: Vehicle | str, speed: float, disturbance: float = 0.0) -> float:
    """The constant thrust whose terminal speed is `speed`: ``u = d + c speed |speed|`` [N].

    Parameters
    ----------
    plant : Vehicle or str
        The plant.
    speed : float
        The terminal speed wanted [m/s], positive downwards.
    disturbance : float, optional
        Disturbance force d [N]; default 0.

    Returns
    -------
    float
        The thrust [N]; it may exceed the thrust limit (then the speed is out of reach).

    Examples
    --------
    >>> round(thrust_for_speed("SIRI", 0.5), 3)
    18.125
    """
    plant = get_vehicle(plant, "plant")
    speed = number("speed", speed, "m/s")
    return number("disturbance", disturbance, "N") + plant.drag * speed * abs(speed)


@dataclass(frozen=True)
class OpenLoopSummary:
    """What the open-loop lab's readout says about a setting.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle (the model: its limits).
    closed_form : HeaveFromRest
        The closed-form run on the true plant.
    full_thrust_speed : float
        The terminal speed at full thrust in the direction of the setting (downwards for zero thrust), against the
        disturbance, on the true plant [m/s].
    limit_reachable : bool
        Whether `full_thrust_speed` reaches the vehicle's speed limit.
    limit_fraction : float
        The thrust fraction whose terminal speed is the speed limit in that direction; NaN when out of reach.
    """

    vehicle: Vehicle
    closed_form: HeaveFromRest
    full_thrust_speed: float
    limit_reachable: bool
    limit_fraction: float


def open_loop_summary(design: LabDesign) -> OpenLoopSummary:
    """The `OpenLoopSummary` of an open-loop lab design (``OPEN_LOOP_LAB.design(**values)``).

    Parameters
    ----------
    design : LabDesign
        The design.

    Returns
    -------
    OpenLoopSummary

    Raises
    ------
    TypeError
        If `design` is not a LabDesign of the open-loop lab.
    """
    instance("design", design, LabDesign, "a LabDesign (OPEN_LOOP_LAB.design(**values))")
    instance("design.controller", design.controller, OpenLoop, "an OpenLoop (the open-loop lab's design)")
    plant = design.plants[0]
    vehicle = plant.nominal if plant.nominal is not None else plant
    d = design.disturbances[0] if design.disturbances else 0.0
    closed = heave_from_rest(plant, design.controller.thrust, d)
    direction = 1.0 if design.controller.thrust >= 0 else -1.0
    full = heave_from_rest(plant, direction * plant.thrust_max, d)
    reachable = full.terminal_speed >= vehicle.speed_max and full.net_force * direction > 0
    fraction = direction * thrust_for_speed(plant, direction * vehicle.speed_max, d) / plant.thrust_max
    return OpenLoopSummary(vehicle, closed, full.terminal_speed, reachable, fraction if reachable else math.nan)


def closed_form_response(design: LabDesign, like: Response) -> Response:
    """The closed-form run of a design on the grid of a simulated one, as a `rovlib.Response` (for drawing).

    Parameters
    ----------
    design : LabDesign
        The open-loop lab's design.
    like : Response
        Its `rovlib.simulate` run, whose time grid, reference and plant the closed form takes.

    Returns
    -------
    Response
    """
    instance("like", like, Response, "a Response")
    closed = open_loop_summary(design).closed_form
    t = like.t
    u = np.full_like(t, closed.thrust)
    return Response(t=t, z=closed.depth(t), w=closed.speed(t), u=u, u_cmd=np.full_like(t, design.controller.thrust),
                    r=like.r, z_measured=closed.depth(t), integral=np.zeros_like(t), vehicle=like.vehicle,
                    sample_time=None, reference=like.reference)


def run_length(t95: float) -> float:
    """The open-loop run's length: the first of `RUN_LADDER` that covers ``RUN_T95 t95``, else the last.

    Parameters
    ----------
    t95 : float
        Time to 95 % of the terminal speed [s]; NaN when the vehicle stays at rest (then the first of the ladder).

    Returns
    -------
    float
        One of `RUN_LADDER` [s].

    Raises
    ------
    ValueError
        If `t95` is negative or infinite.
    """
    t95 = metric("t95", t95, "s", low=0.0)
    if math.isnan(t95):
        return RUN_LADDER[0]
    return next((t for t in RUN_LADDER if t >= RUN_T95 * t95), RUN_LADDER[-1])


def _open_loop_design(thrust_fraction: float, disturbance: float, mass_factor: float, drag_factor: float,
                      vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    fraction = number("thrust_fraction", thrust_fraction, low=-1.0, high=1.0)
    disturbance = number("disturbance", disturbance, "N", low=-100.0, high=100.0)
    plant = mismatched_plant(vehicle, mass_factor, drag_factor)
    controller = OpenLoop(fraction * vehicle.thrust_max)
    closed = heave_from_rest(plant, controller.thrust, disturbance)
    t_final = run_length(closed.t95)
    end = float(closed.depth(t_final))
    target = end if abs(end) >= MIN_TARGET else 0.0
    return LabDesign(controller, t_final, target, (plant,), ("rovlib.simulate",), OPEN_LOOP_DT,
                     disturbances=(disturbance,))


OPEN_LOOP_LAB = LabSettings(
    name="open_loop", title="The heave model in open loop",
    parameters=(Parameter("thrust_fraction", "thrust u over the limit", 0.5, low=-1.0, high=1.0, step=0.05),
                Parameter("disturbance", "trim disturbance d", 0.0, "N", low=-20.0, high=20.0, step=0.5),
                Parameter("mass_factor", "true mass m over the model's", 1.0, low=0.5, high=1.5, step=0.05),
                Parameter("drag_factor", "true drag c over the model's", 1.0, low=0.5, high=1.5, step=0.05),
                VEHICLE),
    design=_open_loop_design, readout="open_loop", legend=("rovlib.simulate", "closed form"))
"""The heave model in open loop (chapter 1): a constant thrust (a fraction of the thrust limit, -1 to 1, positive
downwards), a constant disturbance d (positive upwards), the true plant's mass and drag over the model's and the
vehicle. The run is `rovlib.simulate` of `rovlib.OpenLoop` from rest on the true plant with the disturbance, on a
`OPEN_LOOP_DT` grid, for `run_length`; the lab draws it against `heave_from_rest`. The design's reference is the
closed form's depth at the end of the run (`MIN_TARGET`), so that `rovlib.labs.settings.lab_runs` measures the
run's peak speed with `rovlib.step_metrics`."""


def _speed(value: float) -> str:
    return f"{shown_number(value, 3)} m/s"


def verdict_text(summary: OpenLoopSummary, t_final: float) -> str:
    """The open-loop lab's verdict in words (weblab/readout.js's ``openLoopVerdict``, word for word).

    Parameters
    ----------
    summary : OpenLoopSummary
        The setting's summary (`open_loop_summary`).
    t_final : float
        The run's length [s].

    Returns
    -------
    str
        Plain text: the terminal speed against the speed limit, the time to 95 % of it, and whether full thrust
        reaches the speed limit.
    """
    instance("summary", summary, OpenLoopSummary, "an OpenLoopSummary")
    t_final = number("t_final", t_final, "s")
    v, run, limit = summary.vehicle, summary.closed_form, summary.vehicle.speed_max
    if run.rate == 0.0:
        first = "No net force (u = d): the vehicle stays at rest."
    else:
        side = "above" if run.terminal_speed > limit else "within"
        way = "down" if run.net_force > 0 else "up"
        late = "" if RUN_T95 * run.t95 <= t_final else f" (the run of {t_final:g} s ends before it settles)"
        first = (f"Terminal speed {_speed(run.terminal_speed)} {way}, {side} the speed limit {limit:g} m/s; "
                 f"95 % of it after {shown_number(run.t95, 1)} s{late}.")
    if summary.limit_reachable:
        second = (f"At full thrust the terminal speed is {_speed(summary.full_thrust_speed)}: the speed limit is "
                  f"reachable, from a thrust fraction of {shown_number(summary.limit_fraction, 3)} on.")
    else:
        second = (f"At full thrust the terminal speed is {_speed(summary.full_thrust_speed)}, below the speed limit "
                  f"{limit:g} m/s: {v.name} cannot reach its speed limit.")
    return f"{first} {second}"
