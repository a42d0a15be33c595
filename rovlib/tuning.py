"""Tuning by simulation: the fastest member of a design family that meets the paper's specification.

The paper tunes its poles and weights "through simulation exercises". This module makes that search explicit and
repeatable: a family maps one scalar (a pole scale, a weight ratio, a gain scale, the FLC gain) to a controller,
every candidate is simulated on the standard step, and the feasible candidate with the shortest settling time wins.

The book's own families are defined here once (`flc_family`, `pid_family`, `pole_placement_family`,
`lqr_family`, with their grids in `BOOK_FAMILIES`), and `book_tunings` / `book_designs` tune them once, under
`rovlib.PAPER_SPECIFICATION`, for every chapter that needs "the book's final designs".
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Callable

import math

import numpy as np

from ._validate import distance as check_distance, finite_array, flc_gain, positive
from .designs import bryson_weights, lqr, pole_placement, ziegler_nichols
from .laws import PID, Controller, StateFeedback
from .metrics import step_metrics
from .references import step
from .simulation import simulate
from .specification import PAPER_SPECIFICATION, Specification, Violation
from .vehicles import VEHICLES, get_vehicle

if TYPE_CHECKING:
    from .metrics import StepMetrics
    from .vehicles import Vehicle

__all__ = ["Candidate", "Tuning", "fastest_feasible", "flc_family", "pid_family", "pole_placement_family",
           "ScaleBounds", "pole_scale_bounds", "lqr_family", "BOOK_FAMILIES", "BOOK_PICKS", "BOOK_LAM", "book_tunings",
           "book_designs"]


@dataclass(frozen=True)
class Candidate:
    """One simulated member of a family.

    Attributes
    ----------
    parameter : float
        The family's scalar.
    controller : Controller or None
        The design (None when the family could not build it).
    outer : PID or StateFeedback or None
        Its outer loop (None for the FLC alone or when the family could not build the design).
    metrics : StepMetrics or None
        Metrics of the step response (None when the design could not be built or its run diverged).
    violations : tuple of Violation
        What the candidate breaks of the specification; empty when feasible or not built.
    error : str
        Why the family could not build the design, or why its run failed; empty when neither happened.
    """

    parameter: float
    controller: Controller | None
    outer: PID | StateFeedback | None
    metrics: StepMetrics | None
    violations: tuple[Violation, ...]
    error: str = ""

    @property
    def feasible(self) -> bool:
        """Whether the candidate meets the specification."""
        return self.metrics is not None and not self.violations


@dataclass(frozen=True)
class Tuning:
    """Result of `fastest_feasible`.

    Attributes
    ----------
    best : Candidate or None
        The feasible candidate with the shortest settling time, or None when no candidate is feasible.
    candidates : tuple of Candidate
        Every candidate, in the order of the parameters.
    label : str
        What was scanned (set by `book_tunings`; empty otherwise).
    """

    best: Candidate | None
    candidates: tuple[Candidate, ...]
    label: str = ""

    @property
    def parameters(self) -> np.ndarray:
        """The scanned parameters."""
        return np.array([c.parameter for c in self.candidates])

    @property
    def settling_times(self) -> np.ndarray:
        """Settling time of each candidate [s] (NaN when unsettled or not built)."""
        return np.array([np.nan if c.metrics is None else c.metrics.settling_time for c in self.candidates])

    @property
    def feasible(self) -> np.ndarray:
        """Feasibility of each candidate."""
        return np.array([c.feasible for c in self.candidates])


def fastest_feasible(vehicle: Vehicle | str, lam: float, family: Callable[[float], PID | StateFeedback | Controller],
                     parameters, *, depth: float = 8.0, t_final: float = 300.0,
                     specification: Specification = PAPER_SPECIFICATION, dt: float = 0.05) -> Tuning:
    """Scan a one-parameter design family and keep the fastest design that meets the specification.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle (plant and model).
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s] of the designs whose family returns an outer loop.
    family : callable
        Maps a parameter to an outer loop (put on the FLC at `lam`), e.g. ``lambda s: rl.pole_placement(v, lam,
        -s * np.array([1, 1.2, 1.4]))``, or to a whole `Controller` (e.g. ``lambda x: rl.Controller(v, x)`` scans
        the FLC gain). A `ValueError` it raises marks that candidate infeasible.
    parameters : array_like
        Parameters to try (finite, at most 10 000).
    depth : float, optional
        Step size in [1e-9, 1e5] m; default 8, the paper's test.
    t_final : float, optional
        Length of each run, > 0 [s]; default 300.
    specification : Specification, optional
        What "feasible" means; default `rovlib.PAPER_SPECIFICATION`.
    dt : float, optional
        Output grid of each run, > 0 [s].

    Returns
    -------
    Tuning

    Raises
    ------
    ValueError
        If `parameters` is empty, too long or not finite, or `depth`, `t_final` or `dt` is not > 0.
    TypeError
        If `family` is not callable, returns something other than an outer loop or a Controller, or
        `specification` is not a Specification.
    """
    vehicle = get_vehicle(vehicle)
    lam = flc_gain(lam)
    if not callable(family):
        raise TypeError(f"family must be a callable of one parameter; got {family!r}")
    if not isinstance(specification, Specification):
        raise TypeError(f"specification must be a Specification; got {type(specification).__name__}")
    values = finite_array("parameters", parameters, ravel=True)
    if values.size == 0 or values.size > 10_000:
        raise ValueError(f"parameters must hold between 1 and 10 000 values; got {values.size}")
    depth = check_distance("depth", depth)
    t_final = positive("t_final", t_final, "s")
    dt = positive("dt", dt, "s")
    reference = step(depth)
    candidates = []
    for value in values:
        try:
            design = family(float(value))
        except ValueError as err:
            candidates.append(Candidate(float(value), None, None, None, (), str(err)))
            continue
        controller = _as_controller(vehicle, lam, design)
        try:
            response = simulate(vehicle, controller, reference, t_final, dt=dt)
        except ValueError as err:                   # a design whose loop diverges: an infeasible candidate
            candidates.append(Candidate(float(value), controller, controller.outer, None, (), str(err)))
            continue
        metrics = step_metrics(response, band=specification.band, hold=specification.hold)
        candidates.append(Candidate(float(value), controller, controller.outer, metrics,
                                    tuple(specification.violations(metrics))))
    feasible = [c for c in candidates if c.feasible]
    best = min(feasible, key=lambda c: c.metrics.settling_time) if feasible else None
    return Tuning(best=best, candidates=tuple(candidates))


def _as_controller(vehicle: Vehicle, lam: float, design) -> Controller:
    """A family member as the closed loop's law: a Controller as it is, an outer loop on the FLC at `lam`."""
    if isinstance(design, Controller):
        return design
    if isinstance(design, (PID, StateFeedback)):
        return Controller(vehicle, lam, design)
    raise TypeError(f"family must return a PID, a StateFeedback or a Controller; got {type(design).__name__}")


def flc_family(vehicle: Vehicle | str) -> Callable[[float], Controller]:
    """The FLC alone, parameterised by its gain: ``lam -> Controller(vehicle, lam)``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle (the controller's model).

    Returns
    -------
    callable
        Maps lambda > 0 [1/s] to a `Controller` without outer loop.
    """
    vehicle = get_vehicle(vehicle)
    return lambda gain: Controller(vehicle, gain)


def pid_family(vehicle: Vehicle | str, lam: float) -> Callable[[float], PID]:
    """Ziegler-Nichols PID gains scaled together (Ti and Td kept): ``g -> PID(g kp, g ki, g kd)``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s] of the Ziegler-Nichols design (`rovlib.ziegler_nichols`).

    Returns
    -------
    callable
        Maps the scale g >= 0 to a `PID`.
    """
    zn = ziegler_nichols(vehicle, lam).pid
    return lambda g: PID(g * zn.kp, g * zn.ki, g * zn.kd)


def pole_placement_family(vehicle: Vehicle | str, lam: float,
                          shape=(1.0, 1.05, 0.004)) -> Callable[[float], StateFeedback]:
    """Poles on a fixed shape scaled by s [1/s]: ``s -> pole_placement(vehicle, lam, -s * shape)``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    shape : array_like, shape (3,), optional
        Pole ratios; default ``(1, 1.05, 0.004)``: a near-critically damped pair and a slow integral pole.

    Returns
    -------
    callable
        Maps s > 0 [1/s] to a `StateFeedback` (a `ValueError` for poles that cannot be placed).
    """
    vehicle = get_vehicle(vehicle)
    lam = flc_gain(lam)
    ratios = finite_array("shape", shape, shape=(3,), ravel=True)
    return lambda s: pole_placement(vehicle, lam, -s * ratios)


@dataclass(frozen=True)
class ScaleBounds:
    """Estimated largest pole scale s of `pole_placement_family` on a step, one per limit.

    Attributes
    ----------
    speed : float
        ``e speed_max / R`` [1/s]: the critically damped pair at ``-s`` peaks at speed ``R s / e``.
    thrust : float
        ``sqrt(thrust_max / (a b m R))`` [1/s]: the command at t = 0 is ``m e_2 R``, and the fast pair
        ``-a s, -b s`` makes ``e_2`` about ``a b s**2`` (the slow integral pole neglected).
    """

    speed: float
    thrust: float


def pole_scale_bounds(vehicle: Vehicle | str, depth: float = 8.0, pair=(1.0, 1.05)) -> ScaleBounds:
    """Estimates of the largest pole scale s that respects the speed and the thrust limit on a depth step.

    For the family ``p = -s (a, b, eps)`` of `pole_placement_family` with ``eps << 1``: the fast pair keeps the
    FLC's critically damped shape, so the speed peaks at about ``R s / e``; the thrust at t = 0 is
    ``(m lam**2 + k_1) R = m e_2 R`` with ``e_2`` the sum of the poles' pairwise products, about ``a b s**2``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle (its mass [kg], thrust limit [N] and speed limit [m/s]).
    depth : float, optional
        Step size R in [1e-9, 1e5] m; default 8.
    pair : array_like, shape (2,), optional
        Ratios ``(a, b)`` > 0 of the fast pair to s; default ``(1, 1.05)``, the book's shape.

    Returns
    -------
    ScaleBounds

    Raises
    ------
    ValueError
        If `depth` is not > 0 or `pair` is not two finite numbers > 0.

    Notes
    -----
    These are estimates: the zero of the integral loop, the drag cancellation while the vehicle moves and the
    slow pole change the real limits a little; `fastest_feasible` checks the real thing by simulation.

    Examples
    --------
    >>> import rovlib as rl
    >>> bounds = rl.tuning.pole_scale_bounds(rl.SIRI)
    >>> round(bounds.speed, 3), round(bounds.thrust, 3)
    (0.17, 0.305)
    """
    vehicle = get_vehicle(vehicle)
    depth = check_distance("depth", depth)
    a, b = finite_array("pair", pair, shape=(2,), ravel=True)
    if a <= 0 or b <= 0:
        raise ValueError(f"pair must be two ratios > 0; got {[float(a), float(b)]}")
    return ScaleBounds(speed=math.e * vehicle.speed_max / depth,
                       thrust=math.sqrt(vehicle.thrust_max / (a * b * vehicle.mass * depth)))


def lqr_family(vehicle: Vehicle | str, lam: float, speed_rate: float,
               integral_rate: float = 2e-4) -> Callable[[float], StateFeedback]:
    """LQR with Bryson weights (`rovlib.bryson_weights`) and ``rho = 10**x``: ``x -> lqr(...)``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    speed_rate : float
        a > 0 [1/s] of `rovlib.bryson_weights` (Bryson's own choice: ``speed_max / 8 m``).
    integral_rate : float, optional
        eps > 0 [1/s]; default 2e-4.

    Returns
    -------
    callable
        Maps log10(rho) to an `rovlib.LQRDesign`.

    Raises
    ------
    ValueError
        If `lam` or a rate is out of range (`rovlib.bryson_weights`), or the vehicle is unknown.
    """
    vehicle = get_vehicle(vehicle)
    lam = flc_gain(lam)
    bryson_weights(vehicle, speed_rate, integral_rate)          # checks the rates now, not at the first call
    return lambda x: lqr(vehicle, lam, *bryson_weights(vehicle, speed_rate, integral_rate, 10.0**x))


def _book_shapes(vehicle: Vehicle, lam: float) -> dict[str, list[tuple[str, Callable, np.ndarray]]]:
    """Each book family as its shapes: (label, family, parameter grid)."""
    return {
        "FLC": [("FLC alone; lam [1/s]", flc_family(vehicle), np.round(np.arange(0.01, 0.4001, 0.0025), 6))],
        "PID": [("Ziegler-Nichols gains scaled by g", pid_family(vehicle, lam), np.geomspace(1e-6, 1.0, 61)),
                ("derivative gain alone; kd [N s/m]", lambda kd: PID(0.0, 0.0, kd), np.geomspace(0.1, 1e3, 81))],
        "PP": [(f"poles -s [1, 1.05, {q:g}]; s [1/s]", pole_placement_family(vehicle, lam, (1.0, 1.05, q)),
                np.round(np.arange(0.01, 0.4001, 0.005), 6)) for q in BOOK_FAMILIES["PP"]],
        "LQR": [(f"Bryson weights a = {a:.3g} 1/s, eps = {eps:g} 1/s; log10 rho", lqr_family(vehicle, lam, a, eps),
                 np.arange(-4.0, 2.001, 0.25)) for a in (0.4, vehicle.speed_max / 8.0) for eps in
                BOOK_FAMILIES["LQR"]],
    }


BOOK_FAMILIES = {"PP": (0.004, 1e-3, 5e-4), "LQR": (2e-4, 2e-5)}
"""Shape parameters of the book's families with several shapes: the PP integral pole ratios q of
``-s [1, 1.05, q]`` and the LQR integral rates eps [1/s] of `rovlib.bryson_weights`."""


BOOK_PICKS = {
    "SIRI": {"FLC": (0, 63), "PID": (0, 14), "PP": (2, 31), "LQR": (1, 10)},
    "RRC": {"FLC": (0, 23), "PID": (1, 45), "PP": (2, 11), "LQR": (3, 13)},
    "NEROV": {"FLC": (0, 53), "PID": (0, 14), "PP": (2, 25), "LQR": (1, 15)},
}
"""The members `book_tunings` picks at the paper's lam = 0.1 for the book's three vehicles: per family, the index of
its shape and of the parameter in that shape's grid. `book_designs` builds these at once rather than search again (a
few seconds per vehicle, which a lab's first use would wait for); ``tests/test_tuning.py`` checks that the search
still picks them."""

BOOK_LAM = 0.1
"""The FLC gain [1/s] of `BOOK_PICKS`."""


@lru_cache(maxsize=None)
def _picked_designs(vehicle: Vehicle) -> dict[str, Controller]:
    shapes = _book_shapes(vehicle, BOOK_LAM)
    return {name: _as_controller(vehicle, BOOK_LAM, shapes[name][shape][1](float(shapes[name][shape][2][index])))
            for name, (shape, index) in BOOK_PICKS[vehicle.name].items()}


@lru_cache(maxsize=None)
def _book_tunings(vehicle: Vehicle, lam: float) -> dict[str, Tuning]:
    tunings = {}
    for name, shapes in _book_shapes(vehicle, lam).items():
        scans = [(label, fastest_feasible(vehicle, lam, family, grid)) for label, family, grid in shapes]
        label, best = min(scans, key=lambda s: (s[1].best is None,
                                                s[1].best.metrics.settling_time if s[1].best else 0.0))
        tunings[name] = Tuning(best=best.best, candidates=best.candidates, label=label)
    return tunings


def book_tunings(vehicle: Vehicle | str, lam: float = 0.1) -> dict[str, Tuning]:
    """The book's tuning of each design family, once, under `rovlib.PAPER_SPECIFICATION`.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float, optional
        FLC gain lambda in [1e-6, 100] [1/s] under the outer loops; default 0.1, the paper's.

    Returns
    -------
    dict of str to Tuning
        ``"FLC"`` (the FLC alone, its gain scanned), ``"PID"``, ``"PP"``, ``"LQR"``: for a family with several
        shapes, the scan of the shape with the fastest feasible member (its `Tuning.label` says which).

    Raises
    ------
    ValueError
        If `lam` is not > 0 or the vehicle is unknown.

    Notes
    -----
    Each candidate is an 8 m step simulated for 300 s. Cached: the scans run once per process.
    """
    return _book_tunings(get_vehicle(vehicle), flc_gain(lam))


def book_designs(vehicle: Vehicle | str, lam: float = 0.1) -> dict[str, Controller]:
    """The book's final designs: the fastest feasible member of each family under the paper's specification.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float, optional
        FLC gain lambda in [1e-6, 100] [1/s] under the outer loops; default 0.1.

    Returns
    -------
    dict of str to Controller
        ``"FLC"`` (the FLC alone at the largest feasible gain of its scan), ``"PID"``, ``"PP"``, ``"LQR"`` (outer
        loops on the FLC at `lam`), from `book_tunings`.

    Raises
    ------
    ValueError
        If `lam` is not > 0, the vehicle is unknown, or a family has no feasible member.

    Notes
    -----
    For the book's three vehicles at ``lam = BOOK_LAM`` the designs are built from `BOOK_PICKS`, the members the
    search of `book_tunings` picks, without searching; any other vehicle or gain is tuned by that search.

    Examples
    --------
    >>> import rovlib as rl
    >>> sorted(rl.book_designs(rl.SIRI))
    ['FLC', 'LQR', 'PID', 'PP']
    """
    vehicle, lam = get_vehicle(vehicle), flc_gain(lam)
    if lam == BOOK_LAM and vehicle.name in BOOK_PICKS and vehicle == VEHICLES.get(vehicle.name):
        return dict(_picked_designs(vehicle))
    tunings = _book_tunings(vehicle, lam)
    missing = [name for name, tuning in tunings.items() if tuning.best is None]
    if missing:
        raise ValueError(f"no feasible design in the families {missing} for {vehicle.name} at "
                         f"lam = {lam:g}")
    return {name: tuning.best.controller for name, tuning in tunings.items()}
