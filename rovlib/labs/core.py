"""The core of the labs as data: what a lab is, what it runs, and the rules every lab shares.

A lab is a `LabSettings`:

* its `Parameter` list: name (the keyword of the design function), label, range, step, default, unit and whether
  the slider is logarithmic, or a tuple of options for a discrete choice;
* its design function ``design(**values) -> LabDesign``, which raises `ValueError` for an infeasible setting (a
  pole with Re >= 0, an LQR without a stabilizing solution);
* the run-length rule: `run_length` for the four step labs, the 2-DOF design's own for the 2-DOF lab.

A `LabDesign` says what the lab runs: the controller, the reference (a step of ``values["step"]`` metres, or the
2-DOF lab's shaped move), the plants it is simulated on (the controller's model in the step labs, where the model
is exact; the nominal plant and a chosen mismatch in the 2-DOF lab), the run length and the output grid. It
unpacks like the pair ``(controller, t_final)``; `lab_runs` simulates and measures it as a lab does.

Each lab's own settings live in a module of their own, built on this one (`rovlib.labs.step_labs`,
`rovlib.labs.minimum_time`, `rovlib.labs.two_dof`, `rovlib.labs.robustness`, `rovlib.labs.real_vehicle`,
`rovlib.labs.sliding_mode`, `rovlib.labs.open_loop`, `rovlib.labs.comparison`); `rovlib.labs.settings` gathers them
in the registry `rovlib.labs.settings.LABS`.

>>> from rovlib.labs.step_labs import FLC_LAB
>>> controller, t_final = FLC_LAB.design(lam=0.1, step=8.0, vehicle="SIRI")
>>> controller.lam, t_final
(0.1, 120.0)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Callable

import numpy as np

from .._validate import boolean, distance, instance, number, one_of, sequence_of
from ..designs import closed_loop_transfer
from ..laws import PID, Controller
from ..vehicles import VEHICLES, get_vehicle

if TYPE_CHECKING:
    from ..optimal import MinimumTimeMove
    from ..references import Reference
    from ..specification import Specification
    from ..vehicles import Vehicle

__all__ = ["Parameter", "LabDesign", "LabRun", "LabSettings", "READOUTS", "LAM", "DT", "TWO_DOF_DT", "RUN_LADDER",
           "TIME_CONSTANTS", "TRAVEL_FACTOR", "STEP", "VEHICLE", "closed_loop_poles", "run_length", "step_design",
           "simulate_runs", "lab_runs"]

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


READOUTS = ("step", "plants", "sliding_mode", "real_vehicle", "open_loop", "comparison", "mpc")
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
        ``"comparison"``: chapter 6's designs beside Table 1 (`rovlib.labs.comparison.comparison_html`);
        ``"mpc"``: chapter 12's run and plan (`rovlib.labs.mpc.MpcLab`) (one of `READOUTS`).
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


# --- the parameters shared by the labs --------------------------------------------------------------------------

STEP = Parameter("step", "step size r", 8.0, "m", low=1.0, high=20.0, step=0.5)
VEHICLE = Parameter("vehicle", "vehicle", "SIRI", options=tuple(VEHICLES))


# --- running a lab ------------------------------------------------------------------------------------------------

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
