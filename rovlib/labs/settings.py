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
from .._validate import boolean, distance, flc_gain, instance, integer, nonnegative, number, one_of, positive, \
    sequence_of
from ..designs import closed_loop_transfer, lqr, pole_placement, ziegler_nichols
from ..laws import PID, Controller
from ..optimal import minimum_time
from ..simulation import Response
from ..tuning import book_designs
from ..vehicles import VEHICLES, get_vehicle, mismatched_plant

if TYPE_CHECKING:
    from ..optimal import MinimumTimeMove
    from ..references import Reference
    from ..specification import Specification
    from ..vehicles import Vehicle

__all__ = ["Parameter", "LabDesign", "LabRun", "LabSettings", "READOUTS", "lab_runs", "LAM", "DT", "TWO_DOF_DT",
           "RUN_LADDER",
           "TIME_CONSTANTS", "TRAVEL_FACTOR", "MISMATCHES", "closed_loop_poles", "run_length", "step_design",
           "pair_poles", "weight_stops", "ziegler_nichols_pid", "FLC_LAB", "PID_LAB", "POLE_PLACEMENT_LAB", "LQR_LAB",
           "TWO_DOF_LAB", "LABS", "MAX_FRACTION", "MINIMUM_TIME_LAB", "ROBUSTNESS_DESIGNS", "ROBUSTNESS_RUN",
           "book_design", "ROBUSTNESS_LAB", "SMC_STEP", "SMC_T_FINAL", "SMC_SAMPLE_TIME", "SMC_SEED",
           "SMC_COMPARISON_MARGINS", "SMC_LATE", "simulate_runs", "smc_controller", "sliding_variable",
           "SlidingSummary", "sliding_summary", "SLIDING_MODE_LAB", "RV_STEP", "RV_T_FINAL", "RV_T_FINAL_NOISY",
           "RV_CYCLE_SINCE", "RV_SEED", "RV_CYCLE_MIN_AMPLITUDE", "real_vehicle_designs",
           "EstimatedRun", "estimated_run", "REAL_VEHICLE_LAB"]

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

    def __post_init__(self) -> None:
        for name in ("name", "label", "unit"):
            instance(name, getattr(self, name), str, "a string")
        if not isinstance(self.default, (str, bool)):
            number("default", self.default, self.unit)
        for name in ("low", "high", "step"):
            if getattr(self, name) is not None:
                number(name, getattr(self, name), self.unit)
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ValueError(f"low must be below high; got low = {self.low!r}, high = {self.high!r}")
        if self.step is not None and not self.step > 0:
            raise ValueError(f"step must be > 0 or None; got {self.step!r}")
        boolean("log", self.log)
        instance("options", self.options, tuple, "a tuple of the values a discrete parameter takes")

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
    runs : tuple of LabRun
        The runs when they differ in more than the plant (controller, reference, sample time, sensor, actuator):
        one `LabRun` per plant, in the order of `plants`. Empty: each plant runs `controller` on `reference` in
        continuous time.
    specification : Specification or None
        The specification the runs are measured and judged by when it is not the lab's
        (`rovlib.PAPER_SPECIFICATION`): the comparison lab's chosen settling band and hold. None: the lab's.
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
    runs: tuple = ()
    specification: Specification | None = None

    def __iter__(self):
        return iter((self.controller, self.t_final))

    @property
    def step(self) -> float:
        """The depth change of the runs [m]."""
        return float(self.reference) if isinstance(self.reference, (int, float)) else self.reference.final_depth


@dataclass(frozen=True)
class LabRun:
    """One run of a lab whose runs differ in more than the plant: what `rovlib.simulate` is called with.

    Attributes
    ----------
    controller : Controller or SlidingMode
        The controller of this run.
    plant : Vehicle
        The plant it runs on.
    reference : Reference
        Its reference.
    sample_time : float or None
        Sample time of a digital controller [s]; None for continuous time.
    sensor : Sensor or None
        What the law reads (`rovlib.Sensor`, ...); None for the exact sensor.
    actuator : Thruster or None
        The thruster; None for the ideal one.
    """

    controller: object
    plant: Vehicle
    reference: Reference
    sample_time: float | None = None
    sensor: object = None
    actuator: object = None


READOUTS = ("step", "plants", "sliding_mode", "real_vehicle", "open_loop", "comparison")
"""The kinds of readout a lab shows (`LabSettings.readout`)."""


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
        (`rovlib.labs.readout.plants_html`); ``"sliding_mode"`` and ``"real_vehicle"``: those labs' own lines;
        ``"comparison"``: chapter 6's designs beside Table 1 (`rovlib.labs.comparison.comparison_html`)
        (one of `READOUTS`).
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

    def __post_init__(self) -> None:
        instance("name", self.name, str, "a string")
        instance("title", self.title, str, "a string")
        sequence_of("parameters", self.parameters, Parameter, "Parameter")
        for name in ("design", "initial", "classic"):
            value = getattr(self, name)
            if not callable(value) and (name == "design" or value is not None):
                raise TypeError(f"{name} must be a callable{'' if name == 'design' else ' or None'}; got {value!r}")
        one_of("readout", self.readout, READOUTS)
        instance("legend", self.legend, tuple, "a tuple of names")
        sequence_of("legend", self.legend, str, "str", min_length=0)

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
    one_of("name", name, ROBUSTNESS_DESIGNS)
    return twodof.fastest_design(vehicle, robust=True).controller if name == "2-DOF" else book_designs(vehicle)[name]


def _robustness_design(design: str, mass_factor: float, drag_factor: float, disturbance: float, step: float,
                       vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    mass_factor = number("mass_factor", mass_factor, "true/model ratio", low=0.0, low_open=True, high=1e3)
    drag_factor = number("drag_factor", drag_factor, "true/model ratio", low=0.0, low_open=True, high=1e3)
    disturbance = number("disturbance", disturbance, "N", low=-vehicle.thrust_max, high=vehicle.thrust_max)
    controller = book_design(vehicle, one_of("design", design, ROBUSTNESS_DESIGNS))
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
                     minimum_time(vehicle, step).duration, design == "2-DOF", disturbances=(0.0, disturbance),
                     design_name=design)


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


# --- sliding mode (chapter 11): the SMC on a true plant, and the 2-DOF design on the same plant -------------------

SMC_STEP = 8.0
"""Step of the sliding mode lab [m], the chapter's."""

SMC_T_FINAL = 200.0
"""Run length of the sliding mode lab [s], the chapter's noise and sampling runs."""

SMC_SAMPLE_TIME = 0.1
"""Sample time of both runs of the sliding mode lab [s], as in the chapter's noise section: the depth noise is
sampled, and the two runs see the same noise sequence."""

SMC_SEED = 1
"""Seed of the sliding mode lab's depth noise (`rovlib.Sensor`)."""

SMC_COMPARISON_MARGINS = (0.1, 0.1)
"""Thrust and speed margins of the 2-DOF comparison run: the 2-DOF lab's defaults."""


def smc_controller(vehicle: Vehicle | str, lam: float, gain: float, boundary_layer: float, mass_spread: float,
                   drag_spread: float):
    """The lab's sliding mode controller: `rovlib.smc.sliding_mode`'s rules for the cruise speed, with the
    reader's slope and gain.

    The design's cruise speed follows from the speed limit, the boundary layer and the drag range; the slope is
    `lam`, the integral gain ``integral_ratio lam**2`` (the design's rule) and the disturbance bound the part of
    the switching gain at rest, ``K0 = D + eta m_max``, above ``eta m_max``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The model.
    lam : float
        Slope of the surface, > 0 [1/s].
    gain : float
        Switching gain at rest ``K0 = D + eta m_max`` [N], above ``eta m_max``.
    boundary_layer : float
        Boundary layer phi, > 0 [m/s].
    mass_spread, drag_spread : float
        Half-widths of the designed ranges as fractions of the model, in [0, 1): ranges ``1 -+ spread``.

    Returns
    -------
    SlidingMode

    Raises
    ------
    ValueError
        If a value is out of range, the gain does not exceed ``eta m_max``, or the design has no room (its
        message).
    """
    import inspect

    from .. import smc

    vehicle = get_vehicle(vehicle)
    lam = positive("lam", lam, "1/s")
    mass_spread = number("mass_spread", mass_spread, low=0.0, high=0.95)
    drag_spread = number("drag_spread", drag_spread, low=0.0, high=0.95)
    defaults = inspect.signature(smc.sliding_mode).parameters
    eta, ratio = defaults["eta"].default, defaults["integral_ratio"].default
    mass_range, drag_range = (1.0 - mass_spread, 1.0 + mass_spread), (1.0 - drag_spread, 1.0 + drag_spread)
    floor = eta * vehicle.mass * mass_range[1]
    gain = number("gain", gain, "N", low=0.0, high=1e6)
    if gain <= floor:
        raise ValueError(f"gain must exceed eta m_max = {floor:.3g} N (the reaching rate times the heaviest "
                         f"mass); got {gain:g}")
    try:
        design = smc.sliding_mode(vehicle, mass_range=mass_range, drag_range=drag_range,
                                  disturbance_max=gain - floor, boundary_layer=boundary_layer, eta=eta,
                                  integral_ratio=ratio)
    except ValueError as err:       # the gain above eta m_max is the design's disturbance bound
        if "disturbance_max" not in str(err):
            raise
        raise ValueError(f"gain = {gain:g} N is too large for {vehicle.name}: {err}") from None
    return replace(design, lam=lam, k_integral=ratio * lam**2)


def sliding_variable(controller, response) -> np.ndarray:
    """The sliding variable ``s = w - w_des`` of a sliding mode run at its samples, from what the law read [m/s].

    Parameters
    ----------
    controller : SlidingMode
        The run's controller.
    response : Response
        Its run (`z_measured`, `w`, `integral`, `r`).

    Returns
    -------
    ndarray
    """
    from ..smc import SlidingMode
    instance("controller", controller, SlidingMode, "a SlidingMode")
    instance("response", response, Response, "a Response")
    return np.array([controller.command(z, w, i, r)[1] for z, w, i, r in
                     zip(response.z_measured.tolist(), response.w.tolist(), response.integral.tolist(),
                         response.r.tolist())])


SMC_LATE = 100.0
"""Start of the window over which the sliding mode lab measures chattering [s] (`rovlib.late_spread`'s default)."""


@dataclass(frozen=True)
class SlidingSummary:
    """The sliding variable of the lab's SMC run and the thrust activity of both runs.

    Attributes
    ----------
    s : ndarray
        Sliding variable of the SMC run at its samples [m/s] (`sliding_variable`).
    reach_time : float
        First sample time with ``|s| <= phi`` [s]; NaN if the run never reaches the layer.
    in_layer_pct : float
        Share of the samples from `SMC_LATE` on with ``|s| <= phi`` [%].
    thrust_std : tuple of float
        Standard deviation of the applied thrust from `SMC_LATE` on, per run [N] (`rovlib.late_spread`).
    """

    s: np.ndarray
    reach_time: float
    in_layer_pct: float
    thrust_std: tuple


def sliding_summary(controller, responses) -> SlidingSummary:
    """The `SlidingSummary` of the sliding mode lab's runs (the SMC's first).

    Parameters
    ----------
    controller : SlidingMode
        The SMC of the first run.
    responses : sequence of Response
        The lab's runs, the SMC's first.

    Returns
    -------
    SlidingSummary
    """
    from ..smc import SlidingMode
    instance("controller", controller, SlidingMode, "a SlidingMode")
    sequence_of("responses", responses, Response, "Response")
    from ..cycles import late_spread

    first = responses[0]
    s = sliding_variable(controller, first)
    inside = np.abs(s) <= controller.boundary_layer
    late = first.t >= SMC_LATE
    reach = float(first.t[np.argmax(inside)]) if inside.any() else math.nan
    return SlidingSummary(s, reach, float(100.0 * np.mean(inside[late])),
                          tuple(late_spread(r, SMC_LATE).thrust_std for r in responses))


def simulate_runs(design: LabDesign) -> tuple:
    """`rovlib.simulate` of each of a design's `LabDesign.runs`, as the lab runs them.

    Parameters
    ----------
    design : LabDesign
        A design that lists its runs.

    Returns
    -------
    tuple of Response

    Raises
    ------
    ValueError
        If a run fails (`rovlib.simulate`'s message).
    """
    instance("design", design, LabDesign, "a LabDesign (from a lab's design)")
    from ..simulation import simulate

    return tuple(simulate(run.plant, run.controller, run.reference, design.t_final, sample_time=run.sample_time,
                          sensor=run.sensor, actuator=run.actuator) for run in design.runs)


def lab_runs(design: LabDesign, specification=None) -> tuple[tuple, tuple]:
    """A lab's runs at one setting and their metrics, as the lab measures them.

    Each of the design's `LabDesign.runs` (`simulate_runs`), or each plant running the controller on the
    reference with its disturbance; each run measured by `rovlib.step_metrics` with the band and hold of
    `rovlib.PAPER_SPECIFICATION`.

    Parameters
    ----------
    design : LabDesign
        What the lab runs (``settings.design(**values)``).
    specification : Specification, optional
        Whose settling band and hold the metrics use (default the design's `LabDesign.specification`, else
        `rovlib.PAPER_SPECIFICATION`).

    Returns
    -------
    responses : tuple of Response
        The runs, in the order of the design's plants.
    metrics : tuple of StepMetrics
        Their metrics.

    Raises
    ------
    TypeError
        If `design` is not a `LabDesign` or `specification` not a `rovlib.Specification`.
    ValueError
        If a run fails (`rovlib.simulate`'s message).
    """
    from ..metrics import step_metrics
    from ..simulation import simulate
    from ..specification import PAPER_SPECIFICATION

    from ..specification import Specification

    instance("design", design, LabDesign, "a LabDesign (a lab's settings.design(**values))")
    spec = (design.specification or PAPER_SPECIFICATION) if specification is None else instance(
        "specification", specification, Specification, "a Specification or None")
    if design.runs:
        responses = simulate_runs(design)
    else:
        disturbances = design.disturbances or (0.0,) * len(design.plants)
        responses = tuple(simulate(plant, design.controller, design.reference, design.t_final, dt=design.dt,
                                   disturbance=force) for plant, force in zip(design.plants, disturbances))
    return responses, tuple(step_metrics(r, band=spec.band, hold=spec.hold) for r in responses)


def _sliding_mode_design(mass_spread: float, drag_spread: float, lam: float, gain: float, boundary_layer: float,
                         noise_std: float, mass_factor: float, drag_factor: float, vehicle: str) -> LabDesign:
    from ..parts import Sensor
    from ..references import step
    from ..vehicles import mismatched_plant

    vehicle = get_vehicle(vehicle)
    controller = smc_controller(vehicle, lam, gain, boundary_layer, mass_spread, drag_spread)
    plant = mismatched_plant(vehicle, mass_factor, drag_factor)
    if plant.mass == vehicle.mass and plant.drag == vehicle.drag:
        plant = vehicle  # the exact model: the nominal vehicle itself
    sensor = Sensor(nonnegative("noise_std", noise_std, "m"), SMC_SEED)
    move = twodof.shaped_move(vehicle, SMC_STEP, *SMC_COMPARISON_MARGINS)
    comparison = twodof.two_dof_controller(vehicle, twodof.LAM)
    runs = (LabRun(controller, plant, step(SMC_STEP), SMC_SAMPLE_TIME, sensor),
            LabRun(comparison, plant, move.as_reference(), SMC_SAMPLE_TIME, sensor))
    return LabDesign(controller, SMC_T_FINAL, SMC_STEP, (plant, plant), ("sliding mode", "2-DOF"), SMC_SAMPLE_TIME,
                     move, minimum_time(vehicle, SMC_STEP).duration, False, runs=runs)


def _sliding_mode_initial(vehicle: Vehicle) -> dict:
    """The slope and the gain at rest of `rovlib.smc.sliding_mode`'s design of the vehicle, on the sliders' steps
    (the gain rounded up)."""
    from .. import smc

    design = smc.sliding_mode(vehicle)
    return {"lam": round(design.lam, 2), "gain": math.ceil(2.0 * (design.disturbance_max + design.eta *
                                                                  design.mass_max)) / 2.0}


SLIDING_MODE_LAB = LabSettings(
    name="sliding_mode", title="Sliding mode against 2-DOF on a true plant",
    parameters=(Parameter("mass_spread", "designed mass range ±", 0.2, low=0.0, high=0.5, step=0.05),
                Parameter("drag_spread", "designed drag range ±", 0.3, low=0.0, high=0.5, step=0.05),
                Parameter("lam", "surface slope λ", 0.73, "1/s", low=0.05, high=2.0, step=0.01),
                Parameter("gain", "switching gain at rest K₀", 10.5, "N", low=1.0, high=40.0, step=0.5),
                Parameter("boundary_layer", "boundary layer φ", 0.03, "m/s", low=0.003, high=0.3, step=0.05,
                          log=True),
                Parameter("noise_std", "depth noise σ", 0.02, "m", low=0.0, high=0.05, step=0.001),
                Parameter("mass_factor", "true mass m over the model's", 1.0, low=0.5, high=1.5, step=0.05),
                Parameter("drag_factor", "true drag c over the model's", 1.0, low=0.3, high=1.7, step=0.05),
                VEHICLE),
    design=_sliding_mode_design, initial=_sliding_mode_initial, readout="sliding_mode",
    legend=("sliding mode", "2-DOF"))
"""Sliding mode (chapter 11): the mass and drag ranges the SMC is designed for (``1 -+ spread``), the surface's
slope, the switching gain at rest ``K0 = D + eta m_max`` and the boundary layer (what it is designed for, then its
tuning), the depth noise, the true plant's mass and drag factors and the vehicle. Both runs, the SMC and the 2-DOF design of chapter 8 (`SMC_COMPARISON_MARGINS`,
lambda = `rovlib.twodof.LAM`), are sampled every `SMC_SAMPLE_TIME` with the same seeded noise on the same plant."""

LABS = {**LABS, SLIDING_MODE_LAB.name: SLIDING_MODE_LAB}


# --- the real vehicle (chapter 10): sampling, a noisy depth sensor, a speed estimate and a real thruster ------------

RV_STEP = 8.0
"""Step of the real vehicle lab [m]."""

RV_T_FINAL = 1800.0
"""Run length of the real vehicle lab with an exact depth [s]: long enough for a deadband's limit cycle of about ten
minutes (chapter 10) to complete a whole period after `RV_CYCLE_SINCE`."""

RV_T_FINAL_NOISY = 200.0
"""Run length of the real vehicle lab with depth noise [s], as chapter 10's noise runs: a limit cycle is measured
only without noise (noise adds crossings of its own, `rovlib.limit_cycle`), and the seeded noise the static lab
reads is that of a 200 s run."""

RV_CYCLE_SINCE = 600.0
"""Start of the window in which the real vehicle lab looks for a limit cycle (`rovlib.limit_cycle`) [s]."""

RV_CYCLE_MIN_AMPLITUDE = 0.005
"""Smallest depth amplitude the real vehicle lab calls a limit cycle [m], half the specification's 1 cm."""

RV_SEED = 1
"""Seed of the real vehicle lab's depth noise (`rovlib.Sensor`); the sliding mode lab's."""

RV_FAST_INTEGRAL = "PP, integral pole -0.01"
"""The real vehicle lab's design that hunts in a deadband: chapter 10's pole placement with the book's two fast
poles and an integral pole at -0.01 1/s."""


@lru_cache(maxsize=8)
def _real_vehicle_designs(vehicle: str) -> dict:
    from ..designs import pole_placement as place
    from ..tuning import book_designs

    vehicle_ = get_vehicle(vehicle)
    designs = dict(book_designs(vehicle_))
    pp = designs["PP"]
    fast = np.sort(closed_loop_transfer(vehicle_, pp.lam, pp.outer).poles().real)[:2]
    designs[RV_FAST_INTEGRAL] = Controller(vehicle_, pp.lam, place(vehicle_, pp.lam, [*fast, -0.01]))
    return designs


def real_vehicle_designs(vehicle: Vehicle | str) -> dict:
    """The designs the real vehicle lab offers: `rovlib.book_designs` and chapter 10's `RV_FAST_INTEGRAL`.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.

    Returns
    -------
    dict of str to Controller
        Cached per vehicle (`rovlib.book_designs` builds the book's designs from the picks of its search).
    """
    return _real_vehicle_designs(get_vehicle(vehicle).name)


@dataclass(frozen=True)
class EstimatedRun:
    """What the real vehicle lab shows beyond the run: the controller's view of it and a limit cycle, if any.

    Attributes
    ----------
    estimate : Response
        The run as the law read and asked for it: `z` the depth it used, `w` the speed it used, `u` its command
        clipped to the thrust limit (`u` of the run is what the thruster delivered).
    cycle : MeasuredCycle or None
        The limit cycle `rovlib.limit_cycle` measures from `RV_CYCLE_SINCE` on, when the run has no noise and it
        completes a whole period of at least `RV_CYCLE_MIN_AMPLITUDE`; None otherwise.
    """

    estimate: object
    cycle: object


def estimated_run(sensor, response) -> EstimatedRun:
    """Re-run the sensor's estimator over a sampled run to recover the speed the law used, and look for a cycle.

    Parameters
    ----------
    sensor : Sensor
        The run's sensor.
    response : Response
        A sampled run of `rovlib.simulate` with that sensor.

    Returns
    -------
    EstimatedRun
    """
    from ..cycles import limit_cycle
    from ..parts import Sensor

    instance("sensor", sensor, Sensor, "a Sensor")
    instance("response", response, Response, "a Response")

    n, umax = len(response.t), response.vehicle.thrust_max
    noise = sensor.depth_noise(n)
    estimate = sensor.estimator(response.sample_time)
    z_used, w_used = np.empty(n), np.empty(n)
    previous = 0.0
    for k, (z, w, command) in enumerate(zip(response.z.tolist(), response.w.tolist(), response.u_cmd.tolist())):
        depth = z + float(noise[k])
        z_used[k], w_used[k] = (depth, w) if estimate is None else estimate(k, depth, w, previous)
        previous = min(max(command, -umax), umax)
    view = Response(t=response.t, z=z_used, w=w_used, u=np.clip(response.u_cmd, -umax, umax), u_cmd=response.u_cmd,
                    r=response.r, z_measured=z_used, integral=response.integral, vehicle=response.vehicle,
                    sample_time=response.sample_time, reference=response.reference)
    cycle = None
    if sensor.noise_std == 0.0:
        try:
            found = limit_cycle(response, RV_CYCLE_SINCE)
        except ValueError:
            found = None
        if found is not None and found.depth_amplitude >= RV_CYCLE_MIN_AMPLITUDE:
            cycle = found
    return EstimatedRun(view, cycle)


def _real_vehicle_design(design: str, sample_time: float, noise_std: float, estimator: str, lag: float,
                         deadband: float, vehicle: str) -> LabDesign:
    from ..digital import speed_sensor
    from ..parts import Thruster
    from ..references import step

    vehicle = get_vehicle(vehicle)
    designs = real_vehicle_designs(vehicle)
    if design not in designs:
        raise ValueError(f"design must be one of {list(designs)}; got {design!r}")
    controller = designs[design]
    sample_time = positive("sample_time", sample_time, "s")
    noise_std = nonnegative("noise_std", noise_std, "m")
    sensor = speed_sensor(controller, estimator, sample_time, noise_std, RV_SEED)
    actuator = Thruster(deadband, lag)
    run = LabRun(controller, vehicle, step(RV_STEP), sample_time, sensor, actuator)
    t_final = RV_T_FINAL if noise_std == 0.0 else RV_T_FINAL_NOISY
    return LabDesign(controller, t_final, RV_STEP, (vehicle,), (vehicle.name,), sample_time, runs=(run,))


REAL_VEHICLE_LAB = LabSettings(
    name="real_vehicle", title="The real vehicle: sampling, depth noise, speed estimate, thruster",
    parameters=(Parameter("design", "design", "PP", options=("FLC", "PID", "PP", "LQR", RV_FAST_INTEGRAL)),
                Parameter("sample_time", "sample time T", 0.1, "s", low=0.1, high=2.0,
                          options=(0.1, 0.2, 0.5, 1.0, 2.0)),
                Parameter("noise_std", "depth noise σ", 0.02, "m", low=0.0, high=0.05,
                          options=(0.0, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05)),
                Parameter("estimator", "speed the law reads", "kalman", options=("measured", "difference", "kalman")),
                Parameter("lag", "thruster lag τ", 0.0, "s", low=0.0, high=1.0, step=0.05),
                Parameter("deadband", "thruster deadband δ", 0.0, "N", low=0.0, high=3.0, step=0.1),
                VEHICLE),
    design=_real_vehicle_design, readout="real_vehicle", legend=("vehicle", "as the controller reads and asks"))
"""The real vehicle (chapter 10): one of the book's designs (`real_vehicle_designs`) on its vehicle's 8 m step,
sampled every `sample_time` with seeded depth noise, the speed measured, a finite difference or a Kalman estimate
(`rovlib.digital.simulate_estimated`'s), through a thruster with a lag and a deadband (`rovlib.Thruster`), for
`RV_T_FINAL` (`RV_T_FINAL_NOISY` with noise); a limit cycle is measured when one appears (`estimated_run`)."""

LABS = {**LABS, REAL_VEHICLE_LAB.name: REAL_VEHICLE_LAB}
