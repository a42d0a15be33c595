"""Tuning by simulation: the fastest member of a design family that meets the paper's specification.

The paper tunes its poles and weights "through simulation exercises". This module makes that search explicit and
repeatable: a family maps one scalar (a pole scale, a weight ratio, a gain scale) to an outer loop, every candidate
is simulated on the standard step, and the feasible candidate with the shortest settling time wins.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._validate import finite_array, positive
from .laws import PID, Controller, StateFeedback
from .metrics import StepMetrics, step_metrics
from .references import step
from .simulation import simulate
from .vehicles import Vehicle, get_vehicle

__all__ = ["Specification", "Candidate", "Tuning", "fastest_feasible"]


@dataclass(frozen=True)
class Specification:
    """The paper's design goals for a depth step.

    Attributes
    ----------
    overshoot_max_pct : float
        Largest overshoot [%]; the paper's 1 %.
    error_max_pct : float
        Largest ``|steady-state error|`` at the end of the run, in percent of the step. Integral action makes the
        error vanish as t grows; a finite run can only check that it has become small.
    respect_speed_limit : bool
        Whether the peak speed must stay within the vehicle's `speed_max`.
    allow_saturation : bool
        Whether the thrust may saturate; the paper designs "avoiding saturation of physical limitations".
    """

    overshoot_max_pct: float = 1.0
    error_max_pct: float = 1.0
    respect_speed_limit: bool = True
    allow_saturation: bool = False

    def violations(self, metrics: StepMetrics) -> list[str]:
        """The specification's clauses that `metrics` breaks, in words (empty when it meets them all)."""
        broken = []
        if metrics.overshoot_pct > self.overshoot_max_pct:
            broken.append(f"overshoot {metrics.overshoot_pct:.2g} % > {self.overshoot_max_pct:g} %")
        if metrics.settling_time is None:
            broken.append("not settled")
        if abs(metrics.steady_state_error) > self.error_max_pct / 100 * abs(metrics.step_size):
            broken.append(f"steady-state error {metrics.steady_state_error:.2g} m > {self.error_max_pct:g} % "
                          "of the step")
        if self.respect_speed_limit and metrics.speed_limit_exceeded:
            broken.append(f"peak speed {metrics.peak_speed:.2g} m/s over the limit")
        if not self.allow_saturation and metrics.saturated_fraction > 0:
            broken.append(f"thrust saturated {100 * metrics.saturated_fraction:.2g} % of the time")
        return broken


@dataclass(frozen=True)
class Candidate:
    """One simulated member of a family.

    Attributes
    ----------
    parameter : float
        The family's scalar.
    outer : PID or StateFeedback or None
        The outer loop (None when the family could not build one).
    metrics : StepMetrics or None
        Metrics of the step response (None when there is no outer loop).
    violations : tuple of str
        What the candidate breaks; empty when feasible (or the design error, when it could not be built).
    """

    parameter: float
    outer: PID | StateFeedback | None
    metrics: StepMetrics | None
    violations: tuple[str, ...]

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
    """

    best: Candidate | None
    candidates: tuple[Candidate, ...]

    @property
    def parameters(self) -> np.ndarray:
        """The scanned parameters."""
        return np.array([c.parameter for c in self.candidates])

    @property
    def settling_times(self) -> np.ndarray:
        """Settling time of each candidate [s] (NaN when unsettled or not built)."""
        return np.array([np.nan if c.metrics is None or c.metrics.settling_time is None else c.metrics.settling_time
                         for c in self.candidates])

    @property
    def feasible(self) -> np.ndarray:
        """Feasibility of each candidate."""
        return np.array([c.feasible for c in self.candidates])


def fastest_feasible(vehicle: Vehicle | str, lam: float, family: Callable[[float], PID | StateFeedback],
                     parameters, *, depth: float = 8.0, t_final: float = 200.0,
                     specification: Specification = Specification(), dt: float = 0.05) -> Tuning:
    """Scan a one-parameter design family and keep the fastest design that meets the specification.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda > 0 [1/s].
    family : callable
        Maps a parameter to an outer loop, e.g. ``lambda s: rl.pole_placement(v, lam, -s * np.array([1, 1.2, 1.4]))``.
        A `ValueError` it raises marks that candidate infeasible.
    parameters : array_like
        Parameters to try (finite).
    depth : float, optional
        Step size, > 0 [m]; default 8, the paper's test.
    t_final : float, optional
        Length of each run, > 0 [s].
    specification : Specification, optional
        What "feasible" means; default the paper's goals without saturation.
    dt : float, optional
        Output grid of each run, > 0 [s].

    Returns
    -------
    Tuning

    Raises
    ------
    ValueError
        If `parameters` is empty or not finite, or `depth`, `t_final` or `dt` is not > 0.
    """
    vehicle = get_vehicle(vehicle)
    values = finite_array("parameters", np.ravel(np.asarray(parameters, dtype=float)))
    if values.size == 0:
        raise ValueError("parameters must hold at least one value")
    depth = positive("depth", depth, "m")
    reference = step(depth)
    candidates = []
    for value in values:
        try:
            outer = family(float(value))
        except ValueError as err:
            candidates.append(Candidate(float(value), None, None, (str(err),)))
            continue
        response = simulate(vehicle, Controller(vehicle, lam, outer), reference, t_final, dt=dt)
        metrics = step_metrics(response)
        candidates.append(Candidate(float(value), outer, metrics, tuple(specification.violations(metrics))))
    feasible = [c for c in candidates if c.feasible]
    best = min(feasible, key=lambda c: c.metrics.settling_time) if feasible else None
    return Tuning(best=best, candidates=tuple(candidates))
