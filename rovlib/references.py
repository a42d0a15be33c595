"""Depth references: steps, staircases of set points, and smooth trajectories.

A `Reference` gives the depth ``r(t)`` [m], its rate ``r'(t)`` [m/s] and its acceleration ``r''(t)`` [m/s^2], all
vectorised, and its `breaks`: the times where any of the three jumps, at which the simulator restarts its solver.

* `step` and `staircase` are piecewise constant (a `Staircase`): ``r' = r'' = 0`` between the jumps, and nothing
  is fed forward at a jump.
* `trajectory` wraps three callables (a `Trajectory`): a smooth reference whose ``r'`` and ``r''`` the FLC feeds
  forward, so that with an exact model and no saturation the depth follows it exactly.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

import numpy as np

from ._validate import MAX_ITEMS, depth, finite_array, number

if TYPE_CHECKING:
    from typing import Callable

__all__ = ["Reference", "Staircase", "Trajectory", "step", "staircase", "trajectory"]


class Reference:
    """A depth reference, positive downwards: the interface that `rovlib.simulate` reads.

    Subclasses define ``__call__`` (depth [m]), `rate` [m/s], `acceleration` [m/s^2] (arrays in, arrays out),
    `breaks` and `final_depth`.

    Attributes
    ----------
    breaks : tuple of float
        Times where r, r' or r'' is discontinuous, increasing [s].
    final_depth : float
        Where the reference ends [m]: the target of `rovlib.step_metrics`.
    """

    breaks: tuple[float, ...] = ()
    final_depth: float = 0.0

    def __call__(self, t):
        raise NotImplementedError

    def rate(self, t):
        """Reference rate r'(t) [m/s]."""
        raise NotImplementedError

    def acceleration(self, t):
        """Reference acceleration r''(t) [m/s^2]."""
        raise NotImplementedError


@dataclass(frozen=True)
class Staircase(Reference):
    """A piecewise-constant depth reference: set points held from given times on.

    Attributes
    ----------
    times : tuple of float
        Times at which the set point changes, increasing, the first >= 0 [s]. They are the `breaks`.
    depths : tuple of float
        Set point from each time on, within 1e5 m of the surface [m]. Before ``times[0]`` the reference is 0.

    Raises
    ------
    ValueError
        If the times are not finite, negative or not increasing, a depth is not finite or deeper than 1e5 m, the
        two differ in length, or they hold no set point or more than `rovlib._validate.MAX_ITEMS` (10 000).
    TypeError
        If they are not sequences of real numbers.
    """

    times: tuple[float, ...]
    depths: tuple[float, ...]

    def __post_init__(self) -> None:
        times, depths = _set_points("times", self.times, "depths", self.depths)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "depths", depths)

    def __call__(self, t):
        """Reference depth at time(s) `t` [m]."""
        t = np.asarray(t, dtype=float)
        levels = np.concatenate(([0.0], self.depths))
        return levels[np.searchsorted(self.times, t, side="right")]

    def rate(self, t):
        """Zero between the jumps [m/s] (shaped like `t`)."""
        return np.zeros(np.shape(t))

    def acceleration(self, t):
        """Zero between the jumps [m/s^2] (shaped like `t`)."""
        return np.zeros(np.shape(t))

    @property
    def breaks(self) -> tuple[float, ...]:
        """The jump times [s]."""
        return self.times

    @property
    def final_depth(self) -> float:
        """The last set point [m]."""
        return self.depths[-1]


@dataclass(frozen=True)
class Trajectory(Reference):
    """A smooth depth reference given by three vectorised callables of t [s]; see `trajectory`.

    Attributes
    ----------
    position_function, rate_function, acceleration_function : callable
        ``r(t)`` [m], ``r'(t)`` [m/s], ``r''(t)`` [m/s^2].
    breaks : tuple of float
        Times where r, r' or r'' is discontinuous [s].
    final_depth : float
        Where the reference ends, within 1e5 m of the surface [m].

    Raises
    ------
    TypeError, ValueError
        As `trajectory`, naming the field.
    """

    position_function: Callable
    rate_function: Callable
    acceleration_function: Callable
    breaks: tuple[float, ...]
    final_depth: float

    def __post_init__(self) -> None:
        checked = _trajectory([f.name for f in fields(self)], self.position_function, self.rate_function,
                              self.acceleration_function, self.breaks, self.final_depth)
        for f, value in zip(fields(self), checked):
            object.__setattr__(self, f.name, value)

    def __call__(self, t):
        """Reference depth r(t) [m]."""
        return _evaluate(self.position_function, t)

    def rate(self, t):
        """Reference rate r'(t) [m/s]."""
        return _evaluate(self.rate_function, t)

    def acceleration(self, t):
        """Reference acceleration r''(t) [m/s^2]."""
        return _evaluate(self.acceleration_function, t)


def _evaluate(function, t):
    if isinstance(t, float):                  # the solvers' path: one time, many calls
        return float(function(t))
    t = np.asarray(t, dtype=float)
    return np.broadcast_to(np.asarray(function(t), dtype=float), t.shape)


def _set_points(times_name: str, times, depths_name: str, depths) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The set points' times [s] and depths [m] as tuples of floats, checked (see `Staircase`)."""
    for name, values in ((times_name, times), (depths_name, depths)):
        if isinstance(values, (str, bytes)) or not isinstance(values, (list, tuple, np.ndarray)):
            raise TypeError(f"{name} must be a sequence of real numbers; got {values!r}")
        if not 1 <= len(values) <= MAX_ITEMS:
            raise ValueError(f"{name} must hold between 1 and {MAX_ITEMS:,} set points; got {len(values)}")
    if len(times) != len(depths):
        raise ValueError(f"{times_name} and {depths_name} must have the same length; got {len(times)} and "
                         f"{len(depths)}")
    times = tuple(number(times_name, t, "s", low=0.0) for t in times)
    depths = tuple(depth(depths_name, d) for d in depths)
    if any(b <= a for a, b in zip(times[:-1], times[1:])):
        raise ValueError(f"{times_name}: times must be >= 0 and strictly increasing [s]; got {list(times)}")
    return times, depths


def step(depth: float, time: float = 0.0) -> Staircase:
    """A step from the surface (z = 0) to `depth` at `time`.

    Parameters
    ----------
    depth : float
        Set point after the step, positive downwards, within 1e5 m of the surface [m].
    time : float, optional
        When the step happens, >= 0 [s]; default 0.

    Returns
    -------
    Staircase

    Raises
    ------
    ValueError
        If `depth` or `time` is not finite, `depth` is deeper than 1e5 m, or `time` < 0.
    TypeError
        If `depth` or `time` is not a real number.

    Examples
    --------
    >>> import rovlib as rl
    >>> float(rl.step(8.0)(1.0))
    8.0
    """
    return Staircase(*_set_points("time", (time,), "depth", (depth,)))


def staircase(points) -> Staircase:
    """A sequence of set points.

    Parameters
    ----------
    points : sequence of (time, depth)
        Each pair says: from `time` [s] on, hold `depth` [m]. Times must increase and be >= 0; depths within 1e5 m
        of the surface; at most 10 000 pairs.

    Returns
    -------
    Staircase

    Raises
    ------
    ValueError
        If `points` is empty or longer than 10 000, has non-finite entries or depths deeper than 1e5 m, or its
        times are negative or not increasing.
    TypeError
        If `points` is not a sequence of pairs of real numbers.

    Examples
    --------
    >>> import rovlib as rl
    >>> ref = rl.staircase([(0, 2.0), (100, 5.0)])
    >>> float(ref(150.0))
    5.0
    """
    if points is None or isinstance(points, (str, bytes)) or not hasattr(points, "__iter__"):
        raise TypeError(f"points must be a sequence of (time [s], depth [m]) pairs; got {points!r}")
    if not hasattr(points, "__len__") or len(points) > MAX_ITEMS:
        raise ValueError(f"points must be a sequence of at most {MAX_ITEMS:,} (time [s], depth [m]) pairs; got "
                         f"{len(points) if hasattr(points, '__len__') else points!r}")
    pairs = list(points)
    try:
        paired = bool(pairs) and all(np.ndim(pair) == 1 and len(pair) == 2 for pair in pairs)
    except (TypeError, ValueError):                     # a ragged entry
        paired = False
    if not paired:
        raise ValueError(f"points must be a non-empty sequence of (time [s], depth [m]) pairs; got {points!r}")
    return Staircase(*_set_points("points: time", [t for t, _ in pairs], "points: depth", [d for _, d in pairs]))


def trajectory(position: Callable, rate: Callable, acceleration: Callable, *, breaks=(),
               final_depth: float) -> Trajectory:
    """A smooth reference from three vectorised callables of time.

    Parameters
    ----------
    position, rate, acceleration : callable
        ``r(t)`` [m], ``r'(t)`` [m/s] and ``r''(t)`` [m/s^2], each taking an array of times [s] and returning an
        array of the same shape (or a scalar, broadcast). They must be consistent (``rate`` the derivative of
        ``position``): the FLC feeds ``r'`` and ``r''`` forward. rovlib only evaluates them at ``t >= 0``; the
        plant starts at rest at z = 0, so a reference with ``r(0) = r'(0) = 0`` starts without error.
    breaks : sequence of float, optional
        Times where r, r' or r'' is discontinuous (e.g. the switching times of a bang-coast-bang profile),
        increasing, >= 0 [s]; the simulator restarts its solver there. Default none.
    final_depth : float
        Where the reference ends [m]: the target of `rovlib.step_metrics`.

    Returns
    -------
    Trajectory

    Raises
    ------
    TypeError
        If a callable is not callable or returns something other than real numbers, or `final_depth` is not a
        real number.
    ValueError
        If a callable returns non-finite values or the wrong shape at ``t = [0, 1]``, a break is negative, not
        finite or out of order, or `final_depth` is not finite.

    Examples
    --------
    A cosine ramp from 0 to 8 m over 40 s:

    >>> import numpy as np
    >>> import rovlib as rl
    >>> T, D = 40.0, 8.0
    >>> s = lambda t: np.clip(t / T, 0.0, 1.0)
    >>> inside = lambda t: (t < T)
    >>> ref = rl.trajectory(lambda t: D * (1 - np.cos(np.pi * s(t))) / 2,
    ...                     lambda t: inside(t) * D * np.pi / (2 * T) * np.sin(np.pi * s(t)),
    ...                     lambda t: inside(t) * D * (np.pi / T) ** 2 / 2 * np.cos(np.pi * s(t)),
    ...                     breaks=(T,), final_depth=D)
    >>> round(float(ref(20.0)), 6), round(float(ref.rate(20.0)), 4)
    (4.0, 0.3142)
    """
    return Trajectory(*_trajectory(("position", "rate", "acceleration", "breaks", "final_depth"), position, rate,
                                   acceleration, breaks, final_depth))


def _trajectory(names, position, rate, acceleration, breaks, final_depth) -> tuple:
    """A trajectory's fields, checked, with the errors naming `names` (see `trajectory`)."""
    for name, function in zip(names, (position, rate, acceleration)):
        if not callable(function):
            raise TypeError(f"{name} must be a callable of t [s]; got {function!r}")
        probe = np.array([0.0, 1.0])
        try:
            values = function(probe)
        except Exception as err:  # the user's callable: report it with the parameter's name
            raise TypeError(f"{name} must accept an array of times [s]; calling it with {probe} raised "
                            f"{type(err).__name__}: {err}") from None
        values = finite_array(name, values)
        if values.shape not in ((), probe.shape):
            raise ValueError(f"{name} must return an array shaped like t (vectorised); got shape {values.shape} "
                             f"for t of shape {probe.shape}")
    times = finite_array(names[3], breaks, unit="s", ravel=True)
    if times.size > MAX_ITEMS or np.any(times < 0) or np.any(np.diff(times) <= 0):
        raise ValueError(f"{names[3]} must be >= 0 and strictly increasing [s], at most {MAX_ITEMS:,} of them; got "
                         f"{times.tolist()[:10]}")
    return position, rate, acceleration, tuple(float(t) for t in times), depth(names[4], final_depth)
