"""Two-degree-of-freedom depth control: shape the reference, let feedback correct.

A step asks the vehicle to be at the new depth at once, which no thruster can do; the loop's feedback then spends the
move saturated or, tuned not to saturate, creeps. A two-degree-of-freedom (2-DOF) design separates the two jobs:

* the **reference** ``r(t)`` is a move the vehicle *can* make: the time-optimal profile of `rovlib.optimal`,
  recomputed with margins on the thrust and the speed limit, and drag-aware. With ``robust=True`` it is feasible
  for every plant of a set (mass and drag off by given factors): the accelerating arc and the cruise are bounded by
  the heaviest, most draggy plant, the braking arc by the heaviest, least draggy one;
* the **FLC feeds it forward**: with ``r'`` and ``r''`` the law ``u = c_hat z'|z'| + m_hat (r'' + 2 lam (r' - z')
  + lam**2 (r - z))`` asks, on the exact model, for exactly the thrust of the move, and the error stays zero;
* **feedback** (the FLC's own terms and a slow integral outer loop) corrects what the model gets wrong.

The margins are not chosen by hand: `margin_frontier` walks the boundary of the feasible margins (every plant meets
`rovlib.PAPER_SPECIFICATION`) on a grid of `MARGIN_STEP`, and `fastest_design` takes its fastest member.
`margin_scan` maps a whole grid, to check the walk.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ._validate import boolean, distance as check_distance, finite_array, flc_gain, fraction, grid_size, number, \
    positive, real_sequence
from .laws import PID, Controller
from .metrics import StepMetrics, step_metrics
from .optimal import MinimumTimeMove, minimum_time
from .references import Reference
from .simulation import simulate
from .specification import PAPER_SPECIFICATION, Clause, Violation
from .vehicles import VEHICLES, Vehicle, get_vehicle, mismatched_plant

__all__ = ["LAM", "INTEGRAL_RATIO", "RUN_TIME_CONSTANTS", "MARGIN_STEP", "MAX_THRUST_MARGIN", "MAX_SPEED_MARGIN",
           "MASS_FACTORS", "DRAG_FACTORS", "mismatched_plants", "shaped_move", "two_dof_controller", "TwoDofDesign",
           "two_dof_design", "margin_frontier", "fastest_design", "MarginScan", "margin_scan", "MAX_SCAN_RUNS",
           "MAX_SEARCH_DISTANCE", "FASTEST_MARGINS"]

LAM = 1.0
"""Default FLC gain of the 2-DOF design [1/s]: ten times the paper's, affordable because the reference, not the
feedback, does the moving."""

INTEGRAL_RATIO = 0.1
"""Integral gain of the outer loop as ``ki = INTEGRAL_RATIO m lam**3`` [N/(m s)]: a slow integral pole near
``-INTEGRAL_RATIO lam``, well below the FLC's double pole."""

RUN_TIME_CONSTANTS = 40.0
"""A 2-DOF run lasts the move plus this many FLC time constants ``1/lam``: time for the slow integral to unwind
what it stored during the move."""

MARGIN_STEP = 0.01
"""Resolution of the margins in the search of `margin_frontier` (fraction of the limit)."""

MASS_FACTORS = (0.8, 1.0, 1.2)
"""True mass over the controller's model mass in the robust case."""

DRAG_FACTORS = (0.7, 1.0, 1.3)
"""True drag over the controller's model drag in the robust case."""

MAX_THRUST_MARGIN = 0.5
"""Largest thrust margin the search of `margin_frontier` tries (fraction of `thrust_max`)."""

MAX_SPEED_MARGIN = 0.3
"""Largest speed margin the search of `margin_frontier` tries (fraction of `speed_max`)."""

MAX_SEARCH_DISTANCE = 200.0
"""Longest depth change [m] the searches `margin_frontier` and `fastest_design` take: each runs some twenty
designs, whose runs grow with the move (200 m: about 5 s on one core)."""

MAX_SCAN_RUNS = 400
"""Largest number of closed-loop runs of a `margin_scan`: grid points times the plants each is checked on (one, or
the nine mismatched plants with ``robust=True``); a run with its design takes about 20 ms."""

_MAX_MARGIN = MAX_THRUST_MARGIN
_MAX_SPEED_MARGIN = MAX_SPEED_MARGIN


def mismatched_plants(vehicle: Vehicle | str, mass_factors=MASS_FACTORS, drag_factors=DRAG_FACTORS
                      ) -> tuple[Vehicle, ...]:
    """The plants whose mass and drag differ from `vehicle`'s by the given factors (every combination).

    Parameters
    ----------
    vehicle : Vehicle or str
        The controller's model; the plants keep its thrust and speed limits.
    mass_factors, drag_factors : sequence of float, optional
        True mass and drag over the model's, each in `rovlib.vehicles.FACTOR_RANGE`, at least one of each; default
        `MASS_FACTORS` and `DRAG_FACTORS`.

    Returns
    -------
    tuple of Vehicle
        One plant per (mass factor, drag factor), mass factor varying slowest; named like
        ``"SIRI (m x1.2, c x0.7)"``.

    Raises
    ------
    ValueError
        If a factor is out of range, or a sequence is empty.
    TypeError
        If a factor sequence is not a sequence of real numbers.
    """
    vehicle = get_vehicle(vehicle)
    masses = real_sequence("mass_factors", mass_factors, "true/model ratio", low=0.0, low_open=True, max_length=100)
    drags = real_sequence("drag_factors", drag_factors, "true/model ratio", low=0.0, low_open=True, max_length=100)
    try:
        return tuple(mismatched_plant(vehicle, km, kc) for km in masses for kc in drags)
    except ValueError as err:
        name = "mass_factors" if "mass_factor" in str(err) else "drag_factors"
        raise ValueError(f"{name}: {err}") from None


def _plants(plants) -> tuple[Vehicle, ...]:
    if plants is None or isinstance(plants, (str, bytes, Vehicle)) or not hasattr(plants, "__len__"):
        raise TypeError(f"plants must be a sequence of Vehicles (or vehicle names); got {plants!r} "
                        f"({type(plants).__name__})")
    if len(plants) == 0:
        raise ValueError("plants must hold at least one Vehicle; got an empty sequence")
    return tuple(get_vehicle(p, f"plants[{i}]") for i, p in enumerate(plants))


def _run(move: MinimumTimeMove, lam: float) -> tuple[float, float]:
    """Length [s] and output grid [s] of the run that checks a design: the move plus `RUN_TIME_CONSTANTS` / lam,
    on a grid fine enough for the FLC's time constant."""
    t_final = move.duration + RUN_TIME_CONSTANTS / lam
    dt = min(0.05, 0.2 / lam)
    grid_size("distance", t_final / dt, f"a {move.distance:g} m move lasts {move.duration:.3g} s; shorten it")
    return t_final, dt


def _check_margin(name: str, value) -> float:
    return number(name, value, "fraction of the limit", low=0.0, high=1.0, high_open=True)


def shaped_move(vehicle: Vehicle | str, distance: float, thrust_margin: float, speed_margin: float, *,
                plants=None) -> MinimumTimeMove:
    """The fastest move that keeps the margins, for every plant of a set.

    Parameters
    ----------
    vehicle : Vehicle or str
        The nominal vehicle (its limits).
    distance : float
        Depth change D > 0 [m].
    thrust_margin, speed_margin : float
        Fractions in [0, 1) of `thrust_max` and `speed_max` kept in reserve for the feedback.
    plants : sequence of Vehicle or str, optional
        Plants the move must be feasible for, at least one; default only `vehicle`.

    Returns
    -------
    MinimumTimeMove
        The minimum-time move of the bounding models, with thrust ``(1 - thrust_margin) thrust_max`` and speed limit
        ``(1 - speed_margin) speed_max``.

    Raises
    ------
    ValueError
        If a margin is not in [0, 1), `distance` is out of range (`rovlib.minimum_time`) or `plants` is empty.
    TypeError
        If `plants` is not a sequence of vehicles.

    Notes
    -----
    A plant (m, c) follows ``r`` with the thrust ``m r'' + c r'|r'|``. For a downward move (``r' >= 0``) that is
    largest, while accelerating, for the largest m and c, and most negative, while braking, for the largest m and
    the smallest c. The move is therefore time-optimal for the model (max m, max c) while it accelerates and
    cruises, and for (max m, min c) while it brakes, and every plant of the set can follow it within the reduced
    thrust.
    """
    vehicle = get_vehicle(vehicle)
    thrust_margin = _check_margin("thrust_margin", thrust_margin)
    speed_margin = _check_margin("speed_margin", speed_margin)
    plants = (vehicle,) if plants is None else _plants(plants)
    thrust = (1.0 - thrust_margin) * vehicle.thrust_max
    speed = (1.0 - speed_margin) * vehicle.speed_max
    mass = max(p.mass for p in plants)
    accelerate = Vehicle("accelerating bound", mass, max(p.drag for p in plants), thrust, speed)
    brake = Vehicle("braking bound", mass, min(p.drag for p in plants), thrust, speed)
    return minimum_time(accelerate, distance, brake_model=brake)


@dataclass(frozen=True)
class TwoDofDesign:
    """A 2-DOF design (shaped reference, FLC feedforward, feedback) and its results on a set of plants.

    Attributes
    ----------
    vehicle : Vehicle
        The nominal vehicle, which is also the controller's model.
    distance : float
        Depth change [m].
    thrust_margin, speed_margin : float
        Fractions of the limits kept in reserve by the reference.
    robust : bool
        Whether the reference and the check cover the mismatched plants (`mismatched_plants`).
    move : MinimumTimeMove
        The shaped move the reference follows.
    reference : Reference
        ``r(t)`` with its rate and acceleration.
    controller : Controller
        FLC on the nominal model with a slow integral outer loop.
    t_final : float
        Length of the run that checks the design [s].
    minimum_time : float
        T_min of the nominal vehicle over `distance` [s].
    plants : tuple of Vehicle
        The plants simulated: the nominal vehicle, or the nine mismatched ones.
    metrics : tuple of StepMetrics
        Step metrics of each plant's run.
    violations : tuple of tuple of Violation
        What each plant's run breaks in `rovlib.PAPER_SPECIFICATION` (empty when it meets it).
    """

    vehicle: Vehicle
    distance: float
    thrust_margin: float
    speed_margin: float
    robust: bool
    move: MinimumTimeMove
    reference: Reference
    controller: Controller
    t_final: float
    minimum_time: float
    plants: tuple[Vehicle, ...]
    metrics: tuple[StepMetrics, ...]
    violations: tuple[tuple[Violation, ...], ...]

    @property
    def lam(self) -> float:
        """The FLC gain [1/s]."""
        return self.controller.lam

    @property
    def feasible(self) -> bool:
        """Whether every plant meets the specification."""
        return not any(self.violations)

    @property
    def worst_settling_time(self) -> float:
        """Largest 2 % settling time over the plants [s]; NaN if a run has not settled."""
        return float(np.max([m.settling_time for m in self.metrics]))

    @property
    def settling_ratio(self) -> float:
        """`worst_settling_time` over `minimum_time`: how far the design is from the physical limit (NaN if a run
        has not settled)."""
        return self.worst_settling_time / self.minimum_time

    @property
    def nominal_metrics(self) -> StepMetrics:
        """Step metrics of the run on the nominal plant, the one with the model's own mass and drag."""
        for plant, metrics in zip(self.plants, self.metrics):
            if (plant.mass, plant.drag) == (self.vehicle.mass, self.vehicle.drag):
                return metrics
        raise ValueError(f"the design's plants do not include the nominal plant {self.vehicle.name}")

    @property
    def nominal_settling_ratio(self) -> float | None:
        """Settling time on the nominal plant over `minimum_time`; None if that run has not settled."""
        settling = self.nominal_metrics.settling_time
        return None if settling is None else settling / self.minimum_time


def _reference(move: MinimumTimeMove) -> Reference:
    return move.as_reference()


def two_dof_controller(vehicle: Vehicle | str, lam: float = LAM) -> Controller:
    """The feedback of the 2-DOF design: the FLC on the nominal model and a slow integral outer loop.

    Parameters
    ----------
    vehicle : Vehicle or str
        The controller's model.
    lam : float, optional
        FLC gain in [1e-6, 100] [1/s]; default `LAM`.

    Returns
    -------
    Controller
        ``Controller(vehicle, lam, PID(0, INTEGRAL_RATIO m lam**3, 0))``.

    Raises
    ------
    ValueError
        If `lam` is out of range or the vehicle is unknown.
    """
    return _controller(get_vehicle(vehicle), flc_gain(lam))


def _controller(vehicle: Vehicle, lam: float) -> Controller:
    return Controller(vehicle, lam, PID(0.0, INTEGRAL_RATIO * vehicle.mass * lam**3, 0.0))


def two_dof_design(vehicle: Vehicle | str, distance: float = 8.0, *, thrust_margin: float, speed_margin: float,
                   lam: float = LAM, robust: bool = False) -> TwoDofDesign:
    """Build one 2-DOF design with given margins and check it on the nominal or the mismatched plants.

    Parameters
    ----------
    vehicle : Vehicle or str
        The nominal vehicle, the controller's model.
    distance : float, optional
        Depth change D > 0 [m]; default 8 (the paper's step).
    thrust_margin, speed_margin : float
        Fractions in [0, 1) of the limits kept in reserve.
    lam : float, optional
        FLC gain in [1e-6, 100] [1/s]; default `LAM`.
    robust : bool, optional
        If True, shape the reference for and simulate the nine `mismatched_plants`; default False (nominal only).

    Returns
    -------
    TwoDofDesign

    Raises
    ------
    ValueError
        If a margin is not in [0, 1), `lam` or `distance` is out of range, or the run would exceed
        `rovlib._validate.MAX_GRID_POINTS` samples.

    Notes
    -----
    The outer loop is ``PID(0, INTEGRAL_RATIO m lam**3, 0)`` (`two_dof_controller`). Each run lasts the move plus
    ``RUN_TIME_CONSTANTS / lam`` s, long enough for the slow integral to unwind what it stored during the move, on
    an output grid of ``min(0.05, 0.2 / lam)`` s.
    """
    vehicle = get_vehicle(vehicle)
    lam = flc_gain(lam)
    plants = mismatched_plants(vehicle) if boolean("robust", robust) else (vehicle,)
    move = shaped_move(vehicle, distance, thrust_margin, speed_margin, plants=plants)
    reference, controller = _reference(move), _controller(vehicle, lam)
    t_final, dt = _run(move, lam)
    metrics = tuple(step_metrics(simulate(p, controller, reference, t_final, dt=dt)) for p in plants)
    violations = tuple(tuple(PAPER_SPECIFICATION.violations(m)) for m in metrics)
    return TwoDofDesign(vehicle, move.distance, float(thrust_margin), float(speed_margin), bool(robust), move,
                        reference, controller, t_final, minimum_time(vehicle, distance).duration, plants, metrics,
                        violations)


def _kinds(design: TwoDofDesign) -> tuple[Clause, ...]:
    """The clauses broken over all plants, in the order of `rovlib.Clause`."""
    broken = {v.clause for violations in design.violations for v in violations}
    return tuple(c for c in Clause if c in broken)


def _extreme_plants(vehicle: Vehicle, robust: bool) -> list[Vehicle]:
    """The plants the search checks: the nominal one, and with `robust` the four corners of the mismatch box."""
    if not robust:
        return [vehicle]
    low, high = (min(MASS_FACTORS), max(MASS_FACTORS)), (min(DRAG_FACTORS), max(DRAG_FACTORS))
    corners = mismatched_plants(vehicle, low, high)
    return [*corners, vehicle]


@lru_cache(maxsize=64)
def _frontier(vehicle: Vehicle, distance: float, robust: bool, lam: float, max_thrust: float = _MAX_MARGIN
              ) -> tuple[TwoDofDesign, ...]:
    top = int(round(_MAX_SPEED_MARGIN / MARGIN_STEP))
    last = int(round(max_thrust / MARGIN_STEP))
    plants, controller = _extreme_plants(vehicle, robust), _controller(vehicle, lam)
    everything = mismatched_plants(vehicle) if robust else (vehicle,)
    t_min = minimum_time(vehicle, distance).duration
    tried: dict[tuple[int, int], TwoDofDesign | None] = {}

    def design(i: int, j: int) -> TwoDofDesign | None:
        """The design at thrust margin i and speed margin j steps if every plant meets the spec, else None."""
        if (i, j) not in tried:
            thrust, speed = round(i * MARGIN_STEP, 10), round(j * MARGIN_STEP, 10)
            move = shaped_move(vehicle, distance, thrust, speed, plants=everything)
            reference, (t_final, dt) = _reference(move), _run(move, lam)
            metrics = {}
            for plant in list(plants):
                metrics[plant] = step_metrics(simulate(plant, controller, reference, t_final, dt=dt))
                if PAPER_SPECIFICATION.violations(metrics[plant]):
                    plants.remove(plant)
                    plants.insert(0, plant)          # the plant that failed is tried first next time
                    tried[(i, j)] = None
                    return None
            checked = tuple(p for p in _extreme_plants(vehicle, robust))
            tried[(i, j)] = TwoDofDesign(vehicle, move.distance, thrust, speed, robust, move, reference,
                                         controller, t_final, t_min, checked, tuple(metrics[p] for p in checked),
                                         tuple(() for _ in checked))
        return tried[(i, j)]

    def smallest_speed_margin(i: int, start: int | None) -> TwoDofDesign | None:
        """The smallest feasible speed margin at thrust i: a walk down from a feasible `start`, else bisection."""
        if start is not None and design(i, start) is not None:
            j = start
            while j > 0 and design(i, j - 1) is not None:
                j -= 1
            return design(i, j)
        if start is None and design(i, 0) is not None:
            return design(i, 0)
        if design(i, top) is None:
            return None
        low, high = (0 if start is None else start), top       # design(i, high) is feasible, low is not
        while high - low > 1:
            middle = (low + high) // 2
            low, high = (low, middle) if design(i, middle) is not None else (middle, high)
        return design(i, high)

    coarse = int(round(0.05 / MARGIN_STEP))
    found: dict[int, TwoDofDesign] = {}
    for i in range(0, last + 1, coarse):
        result = smallest_speed_margin(i, None)
        if result is not None:
            found[i] = result
    if found:
        best = min(found, key=lambda i: found[i].settling_ratio)
        start = round(found[best].speed_margin / MARGIN_STEP)
        for i in [*range(best - 1, best - coarse, -1), *range(best + 1, best + coarse)]:
            if 0 <= i <= last:
                result = smallest_speed_margin(i, start)
                if result is not None:
                    found[i] = result
    return tuple(found[i] for i in sorted(found))


def margin_frontier(vehicle: Vehicle | str, distance: float = 8.0, *, robust: bool = False,
                    lam: float = LAM, max_thrust_margin: float = MAX_THRUST_MARGIN) -> tuple[TwoDofDesign, ...]:
    """For each thrust margin, the feasible 2-DOF design with the smallest speed margin.

    Parameters
    ----------
    vehicle : Vehicle or str
        The nominal vehicle, the controller's model.
    distance : float, optional
        Depth change D in [1e-9, `MAX_SEARCH_DISTANCE`] [m]; default 8.
    robust : bool, optional
        Check the nine `mismatched_plants` (True) or only the nominal plant (default).
    lam : float, optional
        FLC gain > 0 [1/s]; default `LAM`.
    max_thrust_margin : float, optional
        Largest thrust margin tried, a fraction in (0, 1); default `MAX_THRUST_MARGIN` (50 %).

    Returns
    -------
    tuple of TwoDofDesign
        Feasible designs in order of increasing thrust margin, each with the smallest feasible speed margin on the
        grid of `MARGIN_STEP`: every 5 % from 0 to `max_thrust_margin`, and every `MARGIN_STEP` around the fastest
        of those (not beyond `max_thrust_margin`). Thrust margins with no feasible speed margin up to
        `MAX_SPEED_MARGIN` are left out.

    Raises
    ------
    ValueError
        If `distance` or `lam` is not > 0, or `max_thrust_margin` is not in (0, 1).
    TypeError
        If `robust` is not a bool.

    Notes
    -----
    At each coarse thrust margin the smallest feasible speed margin is found by bisection on the grid, which
    assumes that a larger speed margin (a slower reference) never breaks a design that a smaller one met; around
    the fastest, the finer thrust margins start from its speed margin. A candidate is rejected at its first failing
    plant, the most mismatched ones tried first. Cached.
    """
    vehicle = get_vehicle(vehicle)
    distance = _search_distance(distance)
    lam = flc_gain(lam)
    max_thrust = fraction("max_thrust_margin", max_thrust_margin)
    return _frontier(vehicle, distance, boolean("robust", robust), lam, max_thrust)


def _search_distance(distance) -> float:
    distance = check_distance("distance", distance)
    if distance > MAX_SEARCH_DISTANCE:
        raise ValueError(f"distance must be at most MAX_SEARCH_DISTANCE = {MAX_SEARCH_DISTANCE:g} m for a search of "
                         f"margins; got {distance!r}. Design one move with two_dof_design instead")
    return distance


def fastest_design(vehicle: Vehicle | str, distance: float = 8.0, *, robust: bool = False,
                   lam: float = LAM, max_thrust_margin: float = MAX_THRUST_MARGIN) -> TwoDofDesign:
    """The fastest 2-DOF design that meets the paper's specification, with its margins found by computation.

    Parameters
    ----------
    vehicle : Vehicle or str
        The nominal vehicle, the controller's model.
    distance : float, optional
        Depth change D in [1e-9, `MAX_SEARCH_DISTANCE`] [m]; default 8.
    robust : bool, optional
        If True, the design must meet the specification on all nine `mismatched_plants` (true mass 0.8, 1.0 and 1.2
        times the model's, true drag 0.7, 1.0 and 1.3 times); default False (the nominal plant).
    lam : float, optional
        FLC gain > 0 [1/s]; default `LAM`.
    max_thrust_margin : float, optional
        Largest thrust margin the search tries, a fraction in (0, 1); default `MAX_THRUST_MARGIN` (50 %).

    Returns
    -------
    TwoDofDesign
        ``rl.simulate(plant, design.controller, design.reference, design.t_final)`` meets
        `rovlib.PAPER_SPECIFICATION` for every plant in ``design.plants``.

    Raises
    ------
    ValueError
        If `distance` or `lam` is not > 0, `max_thrust_margin` is not in (0, 1), or no margins up to
        `max_thrust_margin` (thrust) and `MAX_SPEED_MARGIN` (speed) give a feasible design.
    TypeError
        If `robust` is not a bool.

    Notes
    -----
    The fastest design lies on the boundary of the feasible region in the plane of the two margins: shrink either
    margin and some plant breaks the specification. `margin_frontier` walks that boundary on the grid of
    `MARGIN_STEP`; this function returns its member with the shortest worst settling time (the smaller margins on a
    tie). `margin_scan` maps the whole grid, to check it. Results are cached.

    Examples
    --------
    >>> import rovlib as rl
    >>> design = rl.fastest_design(rl.SIRI)
    >>> design.feasible, design.settling_ratio < 1.03
    (True, True)
    """
    vehicle = get_vehicle(vehicle)
    distance = _search_distance(distance)
    lam = flc_gain(lam)
    max_thrust = fraction("max_thrust_margin", max_thrust_margin)
    return _fastest(vehicle, distance, boolean("robust", robust), lam, max_thrust)


FASTEST_MARGINS = {
    ("SIRI", False): (0.01, 0.01), ("SIRI", True): (0.5, 0.05),
    ("RRC", False): (0.01, 0.01), ("RRC", True): (0.45, 0.07),
    ("NEROV", False): (0.01, 0.0), ("NEROV", True): (0.08, 0.0),
}
"""The (thrust, speed) margins `fastest_design` finds for the book's vehicles, nominal and robust, at its defaults (an
8 m move, ``lam = LAM``, thrust margins up to `MAX_THRUST_MARGIN`). The design is built from them at once rather than
by walking the margin frontier again (seconds per vehicle); ``tests/test_twodof.py`` checks that the walk still
finds them."""


@lru_cache(maxsize=64)
def _fastest(vehicle: Vehicle, distance: float, robust: bool, lam: float, max_thrust: float = _MAX_MARGIN
             ) -> TwoDofDesign:
    stored = FASTEST_MARGINS.get((vehicle.name, robust))
    if (stored is not None and distance == 8.0 and lam == LAM and max_thrust == _MAX_MARGIN
            and vehicle == VEHICLES.get(vehicle.name)):
        design = two_dof_design(vehicle, distance, thrust_margin=stored[0], speed_margin=stored[1], lam=lam,
                                robust=robust)
        if design.feasible:
            return design
    return _searched_fastest(vehicle, distance, robust, lam, max_thrust)


def _searched_fastest(vehicle: Vehicle, distance: float, robust: bool, lam: float, max_thrust: float
                      ) -> TwoDofDesign:
    frontier = sorted(_frontier(vehicle, distance, robust, lam, max_thrust),
                      key=lambda d: (d.settling_ratio, d.thrust_margin + d.speed_margin))
    for candidate in frontier:
        design = two_dof_design(vehicle, distance, thrust_margin=candidate.thrust_margin,
                                speed_margin=candidate.speed_margin, lam=lam, robust=robust)
        if design.feasible:
            return design
    raise ValueError(f"no margins (thrust up to {max_thrust:.0%}, speed up to {_MAX_SPEED_MARGIN:.0%}) make the "
                     f"2-DOF design meet the specification for {vehicle.name} at lam = {lam:g} 1/s")


@dataclass(frozen=True)
class MarginScan:
    """The 2-DOF design over a grid of margins.

    Attributes
    ----------
    thrust_margins, speed_margins : ndarray
        The grid's axes (fractions of the limits).
    settling_ratio : ndarray, shape (len(thrust_margins), len(speed_margins))
        Worst settling time over the plants divided by T_min; NaN where the design is infeasible.
    violations : tuple of tuple of Clause
        For each grid point (row-major), the clauses broken over the plants, in the order of `rovlib.Clause`;
        empty where feasible.
    robust : bool
        Whether the nine mismatched plants were checked.
    """

    thrust_margins: np.ndarray
    speed_margins: np.ndarray
    settling_ratio: np.ndarray
    violations: tuple[tuple[Clause, ...], ...]
    robust: bool

    @property
    def feasible(self) -> np.ndarray:
        """Boolean grid, True where every plant meets the specification."""
        return np.isfinite(self.settling_ratio)

    @property
    def best(self) -> tuple[float, float, float] | None:
        """``(thrust_margin, speed_margin, settling_ratio)`` of the fastest feasible grid point, or None."""
        if not self.feasible.any():
            return None
        i, j = np.unravel_index(np.nanargmin(self.settling_ratio), self.settling_ratio.shape)
        return float(self.thrust_margins[i]), float(self.speed_margins[j]), float(self.settling_ratio[i, j])


def margin_scan(vehicle: Vehicle | str, distance: float = 8.0, *, thrust_margins, speed_margins,
                robust: bool = False, lam: float = LAM) -> MarginScan:
    """Evaluate the 2-DOF design on every pair of margins of a grid.

    Parameters
    ----------
    vehicle : Vehicle or str
        The nominal vehicle.
    distance : float, optional
        Depth change [m]; default 8.
    thrust_margins, speed_margins : array_like
        Margins to try, each in [0, 1), at least one of each; the grid's points times the plants each is checked on
        (1, or 9 with `robust`) at most `MAX_SCAN_RUNS` (400).
    robust : bool, optional
        Check the nine mismatched plants (True) or the nominal one (default).
    lam : float, optional
        FLC gain [1/s]; default `LAM`.

    Returns
    -------
    MarginScan

    Raises
    ------
    ValueError
        If a margin is not in [0, 1), a grid is empty or larger than `MAX_SCAN_RUNS` allows, or `distance` or
        `lam` is out of range.
    TypeError
        If a grid is not an array of real numbers, or `robust` is not a bool.
    """
    vehicle = get_vehicle(vehicle)
    distance = check_distance("distance", distance)
    lam = flc_gain(lam)
    robust = boolean("robust", robust)
    grids = []
    for name, values in (("thrust_margins", thrust_margins), ("speed_margins", speed_margins)):
        values = finite_array(name, values, unit="fraction of the limit", ravel=True)
        if values.size == 0:
            raise ValueError(f"{name} must hold at least one margin in [0, 1); got an empty grid")
        grids.append(np.array([_check_margin(f"{name}[{i}]", x) for i, x in enumerate(values)]))
    thrusts, speeds = grids
    plants = len(MASS_FACTORS) * len(DRAG_FACTORS) if robust else 1
    if len(thrusts) * len(speeds) * plants > MAX_SCAN_RUNS:
        raise ValueError(f"thrust_margins, speed_margins: a grid of {len(thrusts)} x {len(speeds)} margins, checked "
                         f"on {plants} plant(s) each, needs more than the limit of {MAX_SCAN_RUNS} runs; use a "
                         f"coarser grid")
    ratio = np.full((len(thrusts), len(speeds)), math.nan)
    kinds = []
    for i, thrust in enumerate(thrusts):
        for j, speed in enumerate(speeds):
            design = two_dof_design(vehicle, distance, thrust_margin=thrust, speed_margin=speed, lam=lam,
                                    robust=robust)
            kinds.append(_kinds(design))
            if design.feasible:
                ratio[i, j] = design.settling_ratio
    return MarginScan(thrusts, speeds, ratio, tuple(kinds), bool(robust))
