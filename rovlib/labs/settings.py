"""The labs as data: their parameters, their designs and the length of their runs.

This module is the single source of what a lab is. The ipywidgets labs (`rovlib.labs.widget`) build their sliders
from it, and the static JavaScript labs of the HTML book their configuration (`rovlib.labs.web`). A lab is a
`LabSettings`:

* its `Parameter` list: name (the keyword of the design function), label, range, step, default, unit and whether
  the slider is logarithmic, or a tuple of options for a discrete choice;
* its design function ``design(**values) -> LabDesign``, which raises `ValueError` for an infeasible setting (a
  pole with Re >= 0, an LQR without a stabilizing solution);
* the run-length rule: `run_length` for the four step labs, the 2-DOF design's own for `TWO_DOF_LAB`.

A `LabDesign` says what the lab runs: the controller, the reference (a step of ``values["step"]`` metres, or the
2-DOF lab's shaped move), the plants it is simulated on (the controller's model in the step labs, where the model
is exact; the nominal plant and a chosen mismatch in the 2-DOF lab), the run length and the output grid. It
unpacks like the pair ``(controller, t_final)``.

>>> controller, t_final = FLC_LAB.design(lam=0.1, step=8.0, vehicle="SIRI")
>>> controller.lam, t_final
(0.1, 120.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING, Callable

import numpy as np

from .. import twodof
from .._validate import boolean, distance, flc_gain, instance, integer, nonnegative, number, positive
from ..designs import closed_loop_transfer, lqr, pole_placement, ziegler_nichols
from ..laws import PID, Controller
from ..optimal import minimum_time
from ..vehicles import VEHICLES, get_vehicle
from ..tuning import book_designs
from ..vehicles import mismatched_plant

if TYPE_CHECKING:
    from ..optimal import MinimumTimeMove
    from ..references import Reference
    from ..vehicles import Vehicle

__all__ = ["Parameter", "LabDesign", "LabSettings", "LAM", "DT", "TWO_DOF_DT", "RUN_LADDER", "TIME_CONSTANTS",
           "TRAVEL_FACTOR", "MISMATCHES", "closed_loop_poles", "run_length", "step_design", "pair_poles",
           "weight_stops", "ziegler_nichols_pid", "FLC_LAB", "PID_LAB", "POLE_PLACEMENT_LAB", "LQR_LAB",
           "TWO_DOF_LAB", "LABS", "MAX_FRACTION", "MINIMUM_TIME_LAB",
           "ROBUSTNESS_DESIGNS", "ROBUSTNESS_RUN", "book_design", "ROBUSTNESS_LAB"]

LAM = 0.1
"""FLC gain of the state-feedback labs, the paper's lambda [1/s]. Their closed-loop poles do not depend on it."""

DT = 0.2
"""Output grid of the step labs' simulations [s]: fine enough for the metrics, small enough to stay fast."""

TWO_DOF_DT = 0.05
"""Output grid of the 2-DOF lab [s]: `rovlib.simulate`'s default, the grid of `rovlib.twodof.two_dof_design`'s checks.
Its settling times sit near T_min, where the step labs' grid would read them to only about 1 %."""

RUN_LADDER = (30.0, 60.0, 120.0, 240.0, 480.0)
"""The run lengths a lab chooses from [s]: the shortest that covers `run_length`'s wanted time, else the last."""

TIME_CONSTANTS = 8.0
"""Time constants of the slowest closed-loop pole a run covers."""

TRAVEL_FACTOR = 1.5
"""Multiple of the full-thrust travel time ``|step| / terminal_speed`` a run adds for saturated transients."""


@dataclass(frozen=True)
class Parameter:
    """One control of a lab: a slider over a range, or a choice among options.

    Attributes
    ----------
    name : str
        Keyword of the lab's design function.
    label : str
        What the control is called next to it (without the unit).
    default : float, str or bool
        Initial value.
    unit : str
        SI unit of the value (``""`` for a pure number or a choice).
    low, high : float or None
        Range of a numeric parameter (None for a choice among strings or booleans).
    step : float or None
        Step of a linear slider, in the parameter's unit; of a logarithmic slider, in decades (log10 units);
        None when the parameter takes `options`.
    log : bool
        Whether the slider moves on a logarithmic scale.
    options : tuple
        The values a discrete parameter takes, in order (empty for a continuous slider). Strings are a choice
        (the vehicle), booleans a toggle, numbers the stops of a stepped slider.
    """

    name: str
    label: str
    default: float | str | bool
    unit: str = ""
    low: float | None = None
    high: float | None = None
    step: float | None = None
    log: bool = False
    options: tuple = ()

    @property
    def description(self) -> str:
        """The label with its unit in brackets: ``"FLC gain λ [1/s]"``."""
        return f"{self.label} [{self.unit}]" if self.unit else self.label


@dataclass(frozen=True)
class LabDesign:
    """What a lab runs at one setting: the controller, its reference, the plants, the run length and grid.

    Unpacks like ``(controller, t_final)``.

    Attributes
    ----------
    controller : Controller
        The controller; its model is the nominal plant.
    t_final : float
        Length of each run [s].
    reference : Reference or float
        The reference every run follows: a step size [m] or a `rovlib.Reference` (the 2-DOF lab's shaped move).
    plants : tuple of Vehicle
        The plants simulated, the nominal one first.
    labels : tuple of str
        A name for each plant's run, for the readout.
    dt : float
        Output grid of the runs [s].
    move : MinimumTimeMove or None
        The shaped move the reference follows (2-DOF lab); None for a step.
    minimum_time : float or None
        T_min of the nominal vehicle over the same distance [s] (2-DOF lab); None for a step lab.
    robust : bool
        Whether the reference is shaped for the nine `rovlib.mismatched_plants` (2-DOF lab).
    disturbances : tuple of float
        The constant disturbance force d [N] on each plant's run (``m z'' + c z'|z'| + d = u``); empty for none
        (the robustness lab's true plant carries its trim error).
    design_name : str
        The design's name when a lab chooses among the book's designs (the robustness lab); "" otherwise.
    """

    controller: Controller
    t_final: float
    reference: Reference | float
    plants: tuple[Vehicle, ...]
    labels: tuple[str, ...]
    dt: float = DT
    move: MinimumTimeMove | None = None
    minimum_time: float | None = None
    robust: bool = False
    disturbances: tuple[float, ...] = ()
    design_name: str = ""

    def __iter__(self):
        return iter((self.controller, self.t_final))

    @property
    def step(self) -> float:
        """The depth change of the runs [m]."""
        return float(self.reference) if isinstance(self.reference, (int, float)) else self.reference.final_depth


@dataclass(frozen=True)
class LabSettings:
    """A lab as data: its parameters and its design.

    Attributes
    ----------
    name : str
        Short identifier (``"flc"``, ``"pid"``, ``"pole_placement"``, ``"lqr"``).
    title : str
        Title of the lab's figure.
    parameters : tuple of Parameter
        The controls, in display order; their defaults are those of the initial vehicle SIRI.
    design : callable
        ``design(**values) -> LabDesign``, with one keyword per parameter; raises `ValueError` for an infeasible
        setting.
    initial : callable or None
        ``initial(vehicle) -> dict`` of defaults that depend on the initial vehicle (the PID lab starts at that
        vehicle's Ziegler-Nichols gains); None when no default does.
    classic : callable or None
        ``classic(**values) -> PID``: a classic tuning the readout shows next to the reader's gains (the PID
        lab's Ziegler-Nichols gains for the current vehicle and lambda); None for no such tuning.
    readout : str
        ``"step"``: one run's metrics against the specification (`rovlib.labs.readout.readout_html`);
        ``"plants"``: the runs on the design's plants side by side, with t_s / T_min
        (`rovlib.labs.readout.plants_html`).
    legend : tuple of str
        The figure's legend names of the runs when a lab runs several plants (fixed, so the legend holds still
        while the plants change); empty for one run.
    """

    name: str
    title: str
    parameters: tuple[Parameter, ...]
    design: Callable[..., LabDesign]
    initial: Callable[[Vehicle], dict] | None = None
    classic: Callable[..., PID] | None = None
    readout: str = "step"
    legend: tuple[str, ...] = ()

    def parameters_for(self, vehicle: Vehicle | str = "SIRI") -> tuple[Parameter, ...]:
        """The parameters with the defaults of a lab that starts on `vehicle`.

        Parameters
        ----------
        vehicle : Vehicle or str, optional
            Initial vehicle; default SIRI.

        Returns
        -------
        tuple of Parameter

        Raises
        ------
        ValueError
            If the vehicle is unknown.
        """
        vehicle = get_vehicle(vehicle)
        defaults = {"vehicle": vehicle.name, **(self.initial(vehicle) if self.initial else {})}
        return tuple(replace(p, default=defaults[p.name]) if p.name in defaults else p for p in self.parameters)

    def defaults(self, vehicle: Vehicle | str = "SIRI") -> dict:
        """The initial values, by parameter name, of a lab that starts on `vehicle`.

        Parameters
        ----------
        vehicle : Vehicle or str, optional
            Initial vehicle; default SIRI.

        Returns
        -------
        dict of str to value
        """
        return {p.name: p.default for p in self.parameters_for(vehicle)}


# --- the rules every lab shares ---------------------------------------------------------------------------------

def closed_loop_poles(controller: Controller) -> np.ndarray:
    """Poles of the linear loop FLC + outer loop with an exact model [1/s].

    Parameters
    ----------
    controller : Controller
        The lab's controller.

    Returns
    -------
    ndarray of complex
        The poles of `rovlib.closed_loop_transfer` of the controller's model, lambda and outer loop.

    Raises
    ------
    TypeError
        If `controller` is not a Controller.
    """
    instance("controller", controller, Controller, "a Controller")
    return closed_loop_transfer(controller.model, controller.lam, controller.outer).poles()


def run_length(controller: Controller, step: float) -> float:
    """Length of a lab's run [s]: the first of `RUN_LADDER` that covers the transient, else the last.

    The transient is taken as `TIME_CONSTANTS` time constants of the slowest closed-loop pole plus `TRAVEL_FACTOR`
    times the time the vehicle needs to travel the step at its terminal speed. An unstable loop takes the FLC's
    time constant ``1/lam`` instead of the slowest pole's.

    Parameters
    ----------
    controller : Controller
        The lab's controller; its model is the simulated vehicle.
    step : float
        Step size [m], of size in [1e-9, 1e5] (either sign).

    Returns
    -------
    float
        One of `RUN_LADDER` [s].

    Raises
    ------
    ValueError
        If `step` is out of range (NaN, infinite or zero).
    TypeError
        If `controller` is not a Controller or `step` not a real number.

    Examples
    --------
    >>> run_length(Controller("SIRI", 0.1), 8.0)   # 8 / 0.1 + 1.5 * 8 / 1.15 = 90 s
    120.0
    """
    poles = closed_loop_poles(controller)
    step = distance("step", step, signed=True)
    travel = TRAVEL_FACTOR * abs(step) / controller.model.terminal_speed
    stable = poles[poles.real < 0]
    slowest = float(np.min(-stable.real)) if len(stable) == len(poles) else controller.lam
    wanted = TIME_CONSTANTS / slowest + travel
    return next((t for t in RUN_LADDER if t >= wanted), RUN_LADDER[-1])


def step_design(controller: Controller, step: float) -> LabDesign:
    """The `LabDesign` of a step lab: a step of `step` on the controller's model, for `run_length`.

    Parameters
    ----------
    controller : Controller
        The lab's controller.
    step : float
        Step size [m], of size in [1e-9, 1e5] (either sign).

    Returns
    -------
    LabDesign

    Raises
    ------
    ValueError
        If `step` is out of range (NaN, infinite or zero).
    TypeError
        If `controller` is not a Controller or `step` not a real number.
    """
    t_final = run_length(controller, step)
    return LabDesign(controller, t_final, float(step), (controller.model,), (controller.model.name,))


def pair_poles(omega_n: float, zeta: float, integral_pole: float) -> list[complex | float]:
    """A pole pair of natural frequency `omega_n` [rad/s] and damping `zeta`, and a real pole at ``-integral_pole``.

    Parameters
    ----------
    omega_n : float
        Natural frequency of the pair [rad/s].
    zeta : float
        Damping ratio of the pair; ``zeta >= 1`` gives two real poles.
    integral_pole : float
        Speed of the third, real pole [1/s].

    Returns
    -------
    list
        Three poles [1/s]: the pair (real when ``zeta >= 1``) and ``-integral_pole``.

    Raises
    ------
    ValueError
        If `omega_n` or `integral_pole` is not a finite number > 0, or `zeta` is not in [-1e3, 1e3].

    Examples
    --------
    >>> pair_poles(0.5, 1.0, 2.0)
    [-0.5, -0.5, -2.0]
    """
    omega_n = positive("omega_n", omega_n, "rad/s")
    zeta = number("zeta", zeta, low=-1e3, high=1e3)
    integral_pole = positive("integral_pole", integral_pole, "1/s")
    root = omega_n * np.sqrt(complex(zeta**2 - 1.0))
    pair = [-zeta * omega_n + root, -zeta * omega_n - root]
    if zeta >= 1:
        pair = [float(p.real) for p in pair]
    return [*pair, -integral_pole]


def weight_stops(low_exponent: int, high_exponent: int, *, zero: bool) -> tuple[float, ...]:
    """Stops of a stepped logarithmic slider: 1, 2, 5 times each power of ten, and 0 first when `zero`.

    Parameters
    ----------
    low_exponent, high_exponent : int
        The stops run from ``10**low_exponent`` to ``10**high_exponent``.
    zero : bool
        Whether 0 is the lowest stop.

    Returns
    -------
    tuple of float

    Raises
    ------
    ValueError
        If an exponent is outside [-300, 300] or `high_exponent` is not above `low_exponent`.
    TypeError
        If an exponent is not an integer or `zero` not a bool.

    Examples
    --------
    >>> weight_stops(-1, 1, zero=True)
    (0.0, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0)
    """
    low_exponent = integer("low_exponent", low_exponent, low=-300, high=299)
    high_exponent = integer("high_exponent", high_exponent, low=low_exponent + 1, high=300)
    zero = boolean("zero", zero)
    stops = [float(f"{m}e{k}") for k in range(low_exponent, high_exponent) for m in (1, 2, 5)]
    return (*([0.0] if zero else []), *stops, float(f"1e{high_exponent}"))


def _nearest_stop(stops: tuple[float, ...], value: float) -> float:
    return min((s for s in stops if s > 0), key=lambda s: abs(math.log10(s / value)))


# --- the parameters shared by the labs --------------------------------------------------------------------------

STEP = Parameter("step", "step size r", 8.0, "m", low=1.0, high=20.0, step=0.5)
VEHICLE = Parameter("vehicle", "vehicle", "SIRI", options=tuple(VEHICLES))


def _lam(high: float) -> Parameter:
    return Parameter("lam", "FLC gain λ", LAM, "1/s", low=0.02, high=high, step=0.01)


# --- FLC alone --------------------------------------------------------------------------------------------------

def _flc_design(lam: float, step: float, vehicle: str) -> LabDesign:
    step = distance("step", step, signed=True)
    return step_design(Controller(get_vehicle(vehicle), lam), step)


FLC_LAB = LabSettings(name="flc", title="FLC alone", parameters=(_lam(1.0), STEP, VEHICLE), design=_flc_design)
"""The FLC alone: lambda (0.02 to 1 1/s), the step size and the vehicle."""


# --- FLC + PID --------------------------------------------------------------------------------------------------

def ziegler_nichols_pid(vehicle: str, lam: float) -> PID:
    """The classic Ziegler-Nichols PID of a vehicle, cached: the PID lab's readout shows it on every change.

    Parameters
    ----------
    vehicle : str
        Vehicle name.
    lam : float
        FLC gain lambda > 0 [1/s].

    Returns
    -------
    PID
        ``rovlib.ziegler_nichols(vehicle, lam).pid``.

    Raises
    ------
    ValueError
        If the vehicle is unknown or `lam` out of range.
    """
    return _ziegler_nichols_pid(get_vehicle(vehicle).name, flc_gain(lam))


@lru_cache(maxsize=64)
def _ziegler_nichols_pid(vehicle: str, lam: float) -> PID:
    return ziegler_nichols(vehicle, lam).pid


def _pid_initial(vehicle: Vehicle) -> dict:
    zn = ziegler_nichols_pid(vehicle.name, LAM)
    return {"kp": round(zn.kp, 1), "ki": round(zn.ki, 2), "kd": round(zn.kd, 1)}


def _pid_design(kp: float, ki: float, kd: float, lam: float, step: float, vehicle: str,
                anti_windup: bool) -> LabDesign:
    step = distance("step", step, signed=True)
    return step_design(Controller(get_vehicle(vehicle), lam, PID(kp, ki, kd), anti_windup=anti_windup), step)


def _pid_classic(*, vehicle: str, lam: float, **_) -> PID:
    return ziegler_nichols_pid(get_vehicle(vehicle).name, lam)


_SIRI_PID = _pid_initial(VEHICLES["SIRI"])
PID_LAB = LabSettings(
    name="pid", title="FLC + PID",
    parameters=(Parameter("kp", "k_p", _SIRI_PID["kp"], "N/m", low=0.0, high=60.0, step=0.5),
                Parameter("ki", "k_i", _SIRI_PID["ki"], "N/(m s)", low=0.0, high=12.0, step=0.05),
                Parameter("kd", "k_d", _SIRI_PID["kd"], "N s/m", low=0.0, high=100.0, step=0.5),
                _lam(0.5), STEP, VEHICLE,
                Parameter("anti_windup", "anti-windup", False, options=(False, True))),
    design=_pid_design, initial=_pid_initial, classic=_pid_classic)
"""FLC + PID: the three gains (starting at the initial vehicle's Ziegler-Nichols gains at lambda = 0.1), lambda
(0.02 to 0.5 1/s), the step, the vehicle and back-calculation anti-windup."""


# --- FLC + pole placement ---------------------------------------------------------------------------------------

def _pole_placement_design(omega_n: float, zeta: float, integral_pole: float, step: float,
                           vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step, signed=True)
    try:
        outer = pole_placement(vehicle, LAM, pair_poles(omega_n, zeta, integral_pole))
    except ValueError as err:
        if str(err).startswith(("omega_n", "zeta", "integral_pole")):
            raise
        raise ValueError(f"omega_n, zeta, integral_pole: {err}") from None
    return step_design(Controller(vehicle, LAM, outer), step)


POLE_PLACEMENT_LAB = LabSettings(
    name="pole_placement", title="FLC + pole placement",
    parameters=(Parameter("omega_n", "pair ω_n", 0.1, "rad/s", low=0.01, high=2.0, step=0.05, log=True),
                Parameter("zeta", "pair damping ζ", 1.0, low=-0.2, high=2.0, step=0.05),
                Parameter("integral_pole", "integral pole −p₃", 0.1, "1/s", low=0.01, high=50.0, step=0.05,
                          log=True),
                STEP, VEHICLE),
    design=_pole_placement_design)
"""FLC + pole placement: a pole pair (omega_n, zeta) and an integral pole ``-p3``; lambda fixed at `LAM`."""


# --- FLC + LQR --------------------------------------------------------------------------------------------------

def _lqr_design(q_depth: float, q_speed: float, q_integral: float, R: float, step: float,
                vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step, signed=True)
    weights = [nonnegative(name, value, unit) for name, value, unit in (
        ("q_depth", q_depth, "1/m^2"), ("q_speed", q_speed, "s^2/m^2"), ("q_integral", q_integral, "1/(m s)^2"))]
    try:
        outer = lqr(vehicle, LAM, weights, R)
    except ValueError as err:
        if str(err).startswith("R must"):
            raise
        raise ValueError(f"q_depth, q_speed, q_integral, R: {err}") from None
    return step_design(Controller(vehicle, LAM, outer), step)


def _weight(name: str, label: str, unit: str, low: int, high: int, default: float, zero: bool) -> Parameter:
    stops = weight_stops(low, high, zero=zero)
    return Parameter(name, label, _nearest_stop(stops, default), unit, low=stops[0], high=stops[-1], log=True,
                     options=stops)


LQR_LAB = LabSettings(
    name="lqr", title="FLC + LQR",
    parameters=(_weight("q_depth", "Q depth", "1/m²", -4, 2, 1.0, True),
                _weight("q_speed", "Q speed", "s²/m²", -4, 2, 1.0, True),
                _weight("q_integral", "Q integral", "1/(m s)²", -6, 1, 1e-2, True),
                _weight("R", "R", "1/N²", -6, 0, 1e-3, False),
                STEP, VEHICLE),
    design=_lqr_design)
"""FLC + LQR: the diagonal of Q and R on 1-2-5 stops (0 included for Q); lambda fixed at `LAM`."""

# --- 2-DOF: shaped reference, FLC feedforward, integral feedback ------------------------------------------------

MISMATCHES = tuple(f"m x{km:g}, c x{kc:g}" for km in twodof.MASS_FACTORS for kc in twodof.DRAG_FACTORS)
"""The 2-DOF lab's choice of mismatch: true mass and drag over the model's, in the order of
`rovlib.mismatched_plants` (whose plants are named ``"SIRI (m x1.2, c x0.7)"``)."""


def _two_dof_design(thrust_margin: float, speed_margin: float, lam: float, step: float, vehicle: str,
                    mismatch: str, robust: bool) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    robust = boolean("robust", robust)
    if mismatch not in MISMATCHES:
        raise ValueError(f"mismatch must be one of {list(MISMATCHES)}; got {mismatch!r}")
    controller = twodof.two_dof_controller(vehicle, lam)
    plants = twodof.mismatched_plants(vehicle)
    move = twodof.shaped_move(vehicle, step, thrust_margin, speed_margin, plants=plants if robust else None)
    plant = plants[MISMATCHES.index(mismatch)]
    return LabDesign(controller, move.duration + twodof.RUN_TIME_CONSTANTS / controller.lam, move.as_reference(),
                     (vehicle, plant), ("nominal plant", f"mismatch {mismatch}"), TWO_DOF_DT, move,
                     minimum_time(vehicle, step).duration, robust)


TWO_DOF_LAB = LabSettings(
    name="two_dof", title="2-DOF: shaped reference + FLC + integral",
    parameters=(Parameter("thrust_margin", "thrust margin μ_u", 0.1, low=0.0, high=twodof.MAX_THRUST_MARGIN,
                          step=twodof.MARGIN_STEP),
                Parameter("speed_margin", "speed margin μ_w", 0.1, low=0.0, high=twodof.MAX_SPEED_MARGIN,
                          step=twodof.MARGIN_STEP),
                Parameter("lam", "FLC gain λ", twodof.LAM, "1/s", low=0.1, high=4.0, step=0.05, log=True),
                Parameter("step", "distance D", 8.0, "m", low=1.0, high=20.0, step=0.5), VEHICLE,
                Parameter("mismatch", "mismatched plant: true mass m and drag c over the model's", "m x1.2, c x0.7",
                          options=MISMATCHES),
                Parameter("robust", "reference shaped for the nine plants", False, options=(False, True))),
    design=_two_dof_design, readout="plants", legend=("nominal plant", "mismatched plant"))
"""2-DOF: the thrust and speed margins of the shaped move (fractions of the limits, up to the search's bounds in
`rovlib.twodof`), lambda (0.1 to 4 1/s, log), the distance, the vehicle, the mismatched plant shown next to the
nominal one and whether the move is shaped for all nine plants (`rovlib.twodof.shaped_move`)."""

LABS = {lab.name: lab for lab in (FLC_LAB, PID_LAB, POLE_PLACEMENT_LAB, LQR_LAB, TWO_DOF_LAB)}
"""The labs by name."""

# --- the minimum-time move, tracked by the 2-DOF feedback -------------------------------------------------------

MAX_FRACTION = 0.99
"""Largest fraction of the thrust and speed limits the minimum-time lab's move may use. At the full limits the
feedforward alone asks for the limit itself: the feedback has nothing left to correct with, and whether the run
saturates or passes the speed limit is decided by the integrator's rounding (by 1e-10 of the limit)."""


def _minimum_time_design(thrust_fraction: float, speed_fraction: float, step: float, vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    thrust_fraction = number("thrust_fraction", thrust_fraction, "fraction of thrust_max", low=0.0,
                             high=MAX_FRACTION, low_open=True)
    speed_fraction = number("speed_fraction", speed_fraction, "fraction of speed_max", low=0.0,
                            high=MAX_FRACTION, low_open=True)
    controller = twodof.two_dof_controller(vehicle)
    move = twodof.shaped_move(vehicle, step, 1.0 - thrust_fraction, 1.0 - speed_fraction)
    return LabDesign(controller, move.duration + twodof.RUN_TIME_CONSTANTS / controller.lam, move.as_reference(),
                     (vehicle,), ("2-DOF feedback",), TWO_DOF_DT, move, minimum_time(vehicle, step).duration)


MINIMUM_TIME_LAB = LabSettings(
    name="minimum_time", title="The minimum-time move, tracked by the 2-DOF feedback",
    parameters=(Parameter("thrust_fraction", "thrust fraction of u_max", 0.9, low=0.1,
                          high=MAX_FRACTION, step=0.01),
                Parameter("speed_fraction", "speed fraction of w_max", 0.9, low=0.1, high=MAX_FRACTION,
                          step=0.01),
                Parameter("step", "distance D", 8.0, "m", low=0.1, high=20.0, step=0.1), VEHICLE),
    design=_minimum_time_design, readout="plants")
"""The minimum-time move of chapter 7 within fractions of the thrust and speed limits (0.1 to `MAX_FRACTION` of
each), over a distance of 0.1 to 20 m, tracked on the nominal plant by the feedback of the book's 2-DOF design
(`rovlib.twodof.two_dof_controller` at `rovlib.twodof.LAM`). ``LabDesign.minimum_time`` is the vehicle's T_min at its
full limits, ``LabDesign.move`` the move at the lab's."""

LABS[MINIMUM_TIME_LAB.name] = MINIMUM_TIME_LAB

# --- robustness: the book's designs on a true plant that is not their model -------------------------------------

ROBUSTNESS_DESIGNS = ("FLC", "PID", "PP", "LQR", "2-DOF")
"""The designs of the robustness lab: `rovlib.book_designs` (the FLC alone and the fastest PID, pole-placement and
LQR outer loops), and the robust 2-DOF design of chapter 8 (`rovlib.fastest_design` with ``robust=True``)."""

ROBUSTNESS_RUN = 300.0
"""Length of the robustness lab's step runs [s]: that of chapter 9's small robustness atlas."""


def book_design(vehicle: Vehicle | str, name: str) -> Controller:
    """One of the book's designs of a vehicle, by the robustness lab's name, cached by rovlib.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle, the design's model.
    name : str
        One of `ROBUSTNESS_DESIGNS`.

    Returns
    -------
    Controller
        ``rovlib.book_designs(vehicle)[name]``, or for ``"2-DOF"`` the controller of
        ``rovlib.fastest_design(vehicle, robust=True)``.

    Raises
    ------
    ValueError
        If the vehicle or the name is unknown.
    """
    vehicle = get_vehicle(vehicle)
    if name not in ROBUSTNESS_DESIGNS:
        raise ValueError(f"design must be one of {list(ROBUSTNESS_DESIGNS)}; got {name!r}")
    return twodof.fastest_design(vehicle, robust=True).controller if name == "2-DOF" else book_designs(vehicle)[name]


def _robustness_design(design: str, mass_factor: float, drag_factor: float, disturbance: float, step: float,
                       vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    mass_factor = number("mass_factor", mass_factor, "true/model ratio", low=0.0, low_open=True, high=1e3)
    drag_factor = number("drag_factor", drag_factor, "true/model ratio", low=0.0, low_open=True, high=1e3)
    disturbance = number("disturbance", disturbance, "N", low=-vehicle.thrust_max, high=vehicle.thrust_max)
    controller = book_design(vehicle, design)
    plant = mismatched_plant(vehicle, mass_factor, drag_factor)
    label = f"true plant (m x{mass_factor:g}, c x{drag_factor:g}, d = {disturbance:g} N)"
    if design == "2-DOF":
        best = twodof.fastest_design(vehicle, robust=True)
        move = twodof.shaped_move(vehicle, step, best.thrust_margin, best.speed_margin,
                                  plants=twodof.mismatched_plants(vehicle))
        t_final, reference, dt = move.duration + twodof.RUN_TIME_CONSTANTS / controller.lam, move.as_reference(), \
            TWO_DOF_DT
    else:
        move, t_final, reference, dt = None, ROBUSTNESS_RUN, float(step), DT
    return LabDesign(controller, t_final, reference, (vehicle, plant), ("nominal plant", label), dt, move,
                     minimum_time(vehicle, step).duration, design == "2-DOF", (0.0, disturbance), design)


ROBUSTNESS_LAB = LabSettings(
    name="robustness", title="A book design on a plant that is not its model",
    parameters=(Parameter("design", "design of the book", "PP", options=ROBUSTNESS_DESIGNS),
                Parameter("mass_factor", "true mass over the model's", 0.8, low=0.6, high=1.4, step=0.05),
                Parameter("drag_factor", "true drag over the model's", 0.7, low=0.5, high=1.5, step=0.05),
                Parameter("disturbance", "trim disturbance d (up)", 0.0, "N", low=-10.0, high=10.0, step=0.1),
                STEP, VEHICLE),
    design=_robustness_design, readout="plants", legend=("nominal plant", "true plant"))
"""Robustness: one of `ROBUSTNESS_DESIGNS` of the vehicle, run on its nominal plant and on a true plant whose mass
and drag are the model's times the factors (chapter 9's atlas ranges: 0.6 to 1.4 and 0.5 to 1.5), with a constant
disturbance d (upwards, -10 to 10 N: a vehicle trimmed light has d > 0), the step (the 2-DOF design's move over
it, shaped for the nine plants with the margins of its 8 m search) and the vehicle."""

LABS[ROBUSTNESS_LAB.name] = ROBUSTNESS_LAB
