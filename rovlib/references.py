"""Depth references: steps and staircases of set points.

References are piecewise constant, so their first and second derivatives are zero between jumps. The controllers
use that (``r' = r'' = 0``) rather than differentiating a discontinuous signal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import finite_array

__all__ = ["Reference", "step", "staircase"]


@dataclass(frozen=True)
class Reference:
    """A piecewise-constant depth reference r(t), positive downwards.

    Attributes
    ----------
    times : tuple of float
        Times at which the set point changes, increasing, the first >= 0 [s].
    depths : tuple of float
        Set point from each time on [m]. Before ``times[0]`` the reference is 0.
    """

    times: tuple[float, ...]
    depths: tuple[float, ...]

    def __call__(self, t):
        """Reference depth at time(s) `t` [m]."""
        t = np.asarray(t, dtype=float)
        levels = np.concatenate(([0.0], self.depths))
        return levels[np.searchsorted(self.times, t, side="right")]

    @property
    def final_depth(self) -> float:
        """The last set point [m]."""
        return self.depths[-1]


def step(depth: float, time: float = 0.0) -> Reference:
    """A step from the surface (z = 0) to `depth` at `time`.

    Parameters
    ----------
    depth : float
        Set point after the step, positive downwards [m].
    time : float, optional
        When the step happens [s]; default 0.

    Returns
    -------
    Reference

    Examples
    --------
    >>> import rovlib as rl
    >>> float(rl.step(8.0)(1.0))
    8.0
    """
    return staircase([(time, depth)])


def staircase(points) -> Reference:
    """A sequence of set points.

    Parameters
    ----------
    points : sequence of (time, depth)
        Each pair says: from `time` [s] on, hold `depth` [m]. Times must increase and be >= 0.

    Returns
    -------
    Reference

    Raises
    ------
    ValueError
        If `points` is empty, has non-finite entries, or its times are negative or not increasing.

    Examples
    --------
    >>> import rovlib as rl
    >>> ref = rl.staircase([(0, 2.0), (100, 5.0)])
    >>> float(ref(150.0))
    5.0
    """
    array = finite_array("points", list(points))
    if array.ndim != 2 or array.shape[1] != 2 or len(array) == 0:
        raise ValueError(f"points must be a non-empty sequence of (time, depth) pairs; got {points!r}")
    times, depths = array[:, 0], array[:, 1]
    if times[0] < 0 or np.any(np.diff(times) <= 0):
        raise ValueError(f"points: times must be >= 0 and strictly increasing; got {times.tolist()}")
    return Reference(tuple(float(t) for t in times), tuple(float(d) for d in depths))
