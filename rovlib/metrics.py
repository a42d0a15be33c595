"""Step-response metrics: what `rovlib.Specification` checks.

The paper asks for at most 1 % overshoot, zero steady-state error and a vertical speed below each vehicle's limit,
with the shortest settling time. `step_metrics` measures all of these on a `Response`, with the plant's limits, so
that `rovlib.Specification.violations` can judge them. The metrics are those of the continuous response: between
samples the depth and speed are cubic Hermite curves, so a peak or a band crossing between samples counts.
`rovlib.simulate_batch` measures its runs with the same code. A missing value is NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy.optimize import brentq

from ._validate import DISTANCE_RANGE, boolean, flc_gain, fraction, metric, nonnegative, number, positive
from .simulation import Response

__all__ = ["StepMetrics", "step_metrics", "reach_time", "rms_deviation", "critically_damped_settling_time",
           "REACH_MAX"]

REACH_MAX = 2.0
"""Largest fraction of the step `reach_time` looks for: twice the step, an overshoot by the whole step."""


@dataclass(frozen=True)
class StepMetrics:
    """Metrics of one step response, in continuous time.

    A missing value is NaN, as in python-control: the settling time of a run that has not settled, the rise time
    of a run that never reaches 90 % of the step. `rovlib.Specification` counts a NaN metric as a broken clause.

    Attributes
    ----------
    overshoot_pct : float
        Peak of the depth beyond the target, in percent of the step size (0 if the depth never reaches 90 %).
    settling_time : float
        Time from which on the depth stays strictly inside the band around the target [s]; NaN unless it has
        been inside the band for more than `hold` when the run ends (not settled in the run).
    rise_time : float
        Time from the first crossing of 10 % to the first crossing of 90 % of the step [s]; NaN if the depth never
        reaches 90 %.
    steady_state_error : float
        Target minus the final depth [m].
    peak_speed : float
        Largest ``|z'|`` [m/s].
    speed_limit_exceeded : bool
        Whether `peak_speed` exceeds `speed_max`.
    peak_thrust : float
        Largest applied ``|u|`` over the samples [N].
    saturated_fraction : float
        Fraction of the run during which the commanded thrust exceeds `thrust_max`, in [0, 1].
    band : float
        Settling band used, as a fraction of the step size.
    step_size : float
        Target minus initial depth [m].
    speed_max : float
        The plant's speed limit [m/s].
    thrust_max : float
        The plant's thrust limit [N].
    hold : float
        Settling hold used, >= 0 [s]: settled means inside the band for more than `hold` when the run ends.

    Raises
    ------
    ValueError
        If a metric is out of its range (a negative time, overshoot, speed or thrust, a saturated fraction outside
        [0, 1]), or a limit, the band, the step size or the hold is; NaN is allowed for a measured value only.
    TypeError
        If a field is not a real number (`speed_limit_exceeded`: not a bool).
    """

    overshoot_pct: float
    settling_time: float
    rise_time: float
    steady_state_error: float
    peak_speed: float
    speed_limit_exceeded: bool
    peak_thrust: float
    saturated_fraction: float
    band: float
    step_size: float
    speed_max: float
    thrust_max: float
    hold: float

    def __post_init__(self) -> None:
        checked = {name: metric(name, getattr(self, name), unit, low=0.0) for name, unit in (
            ("overshoot_pct", "%"), ("settling_time", "s"), ("rise_time", "s"), ("peak_speed", "m/s"),
            ("peak_thrust", "N"))}
        checked["saturated_fraction"] = metric("saturated_fraction", self.saturated_fraction, low=0.0, high=1.0)
        checked["steady_state_error"] = metric("steady_state_error", self.steady_state_error, "m")
        checked["speed_limit_exceeded"] = boolean("speed_limit_exceeded", self.speed_limit_exceeded)
        checked["band"] = fraction("band", self.band, "fraction of the step")
        checked["step_size"] = number("step_size", self.step_size, "m")
        checked["speed_max"] = positive("speed_max", self.speed_max, "m/s")
        checked["thrust_max"] = positive("thrust_max", self.thrust_max, "N")
        checked["hold"] = nonnegative("hold", self.hold, "s")
        for name, value in checked.items():
            object.__setattr__(self, name, value)


_FIELDS = tuple(f.name for f in fields(StepMetrics))


def _hermite(y0, y1, d0, d1, h, s):
    """The cubic Hermite through (0, y0) and (h, y1) with slopes d0, d1, at ``t = s h`` (s in [0, 1])."""
    s2 = s * s
    s3 = s2 * s
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (3 * s2 - 2 * s3) * y1 + (s3 - s2) * h * d1


def _turning_point(y0, y1, d0, d1, h):
    """Where in (0, 1) the cubic Hermite's slope vanishes, for intervals whose end slopes have opposite signs.

    The slope is the quadratic ``(a s**2 + b s + c) / h``; with ``c = h d0`` and ``a + b + c = h d1`` of opposite
    signs it has exactly one root in (0, 1), taken from the numerically stable pair of roots.
    """
    a = 6 * (y0 - y1) + 3 * h * (d0 + d1)
    b = 6 * (y1 - y0) - h * (4 * d0 + 2 * d1)
    c = h * d0
    root = np.sqrt(np.maximum(b * b - 4 * a * c, 0.0))
    q = -0.5 * (b + np.where(b >= 0, root, -root))
    with np.errstate(divide="ignore", invalid="ignore"):
        first, second = q / a, c / q
    inside = (first > 0) & (first < 1)
    return np.clip(np.where(inside, first, second), 0.0, 1.0)


def _clipped(u_cmd, thrust_max, out=None):
    """Whether each commanded thrust [N] is clipped by the limit [N], ``|u_cmd| > thrust_max`` (`out`: scratch)."""
    return np.abs(u_cmd, out=out) > thrust_max


def _saturation(u_cmd, thrust_max):
    """-1, 0 or +1 for each commanded thrust [N]: clipped at ``-thrust_max``, not clipped, or at ``+thrust_max``."""
    return np.sign(u_cmd) * _clipped(u_cmd, thrust_max)


def _bisect(outside, lo, hi, iterations: int = 60):
    """The boundary in [lo, hi] between where ``outside(s)`` holds (at lo) and where it does not (at hi)."""
    for _ in range(iterations):
        middle = 0.5 * (lo + hi)
        out = outside(middle)
        lo, hi = np.where(out, middle, lo), np.where(out, hi, middle)
    return 0.5 * (lo + hi)


class _Interval:
    """One interval per run (its start time, length, end depths and end speeds), kept where a crossing lies."""

    def __init__(self, n: int) -> None:
        self.t0, self.h, self.y0, self.y1, self.d0, self.d1 = (np.zeros(n) for _ in range(6))
        self.lo, self.hi = np.zeros(n), np.ones(n)

    def keep(self, where, t, z, w, j, lo, hi) -> None:
        """For the runs `where` (indices), keep interval ``j`` (row indices) of the block, bracket [lo, hi]."""
        self.t0[where], self.h[where] = t[j], t[j + 1] - t[j]
        self.y0[where], self.y1[where] = z[j, where], z[j + 1, where]
        self.d0[where], self.d1[where] = w[j, where], w[j + 1, where]
        self.lo[where], self.hi[where] = lo, hi

    def crossing(self, outside_of) -> np.ndarray:
        """The time [s] where the depth leaves ``outside_of(depth)`` within each kept bracket."""
        s = _bisect(lambda s: outside_of(_hermite(self.y0, self.y1, self.d0, self.d1, self.h, s)),
                    self.lo.copy(), self.hi.copy())
        return self.t0 + s * self.h


_LEVELS = (0.1, 0.9)
"""The rise time's levels, fractions of the step."""


class _Measure:
    """Step metrics of many runs at once, fed block by block of consecutive samples: their one definition.

    `add` takes arrays of shape (n_t, n_runs) (time along the first axis, so that a block of a large batch is
    contiguous) on a common time grid, each block starting with the last sample of the one before; `finish`
    returns each metric as an array of shape (n_runs,).

    Definitions (``y = sign (z - z0)`` is the progress towards the target, ``size`` the step's magnitude):

    * between samples the depth is the cubic Hermite through the samples with slopes ``w`` and, when the
      accelerations are given, the speed is the cubic Hermite with slopes ``acceleration_after[k]`` and
      ``acceleration_before[k + 1]``. On an interval whose end slopes have opposite signs the curve's turning
      point is found in closed form and counts in the peaks. An interval holding two turning points, which the
      grid cannot resolve, or a break of the reference (where z'' jumps, a kink no cubic follows) counts its ends
      only; so does, for the speed, an interval across which the thrust enters or leaves saturation (`_saturation`
      differs at its ends): there z'' has a kink. The depth's cubic is still refined there, since z'' is
      continuous across it;
    * overshoot from the largest ``y``; rise time between the first crossings of 10 % and 90 % of the step;
    * settling time: the last time the depth is on or outside the band, ``|z - target| >= band size``, found by
      bisection on the cubic between the last sample or turning point outside the band and the next sample.
      From the settling time on, the depth is inside the band;
    * saturated fraction: each sample's ``|u_cmd| > thrust_max`` weighted as `numpy.gradient` of the times.
    """

    def __init__(self, target: float, z0, band: float, thrust_max, speed_max) -> None:
        z0 = np.asarray(z0, dtype=float)
        n = z0.shape[0]
        self.n, self.target, self.z0, self.band = n, target, z0, band
        size = target - z0
        self.step_size, self.sign, self.size = size, np.sign(size), np.abs(size)
        self.threshold = band * self.size
        self.thrust_max, self.speed_max = np.asarray(thrust_max, dtype=float), np.asarray(speed_max, dtype=float)
        self.peak = np.full(n, -np.inf)
        self.peak_speed, self.peak_thrust = np.zeros(n), np.zeros(n)
        self.saturated, self.total = np.zeros(n), 0.0
        self.reached = {level: np.zeros(n, dtype=bool) for level in _LEVELS}
        self.rising = {level: _Interval(n) for level in _LEVELS}
        self.left = _Interval(n)
        self.outside_last = np.zeros(n, dtype=bool)     # the last sample seen is outside the band
        self.ever_outside = np.zeros(n, dtype=bool)
        self.started = False
        self.last = None
        self._buffer = None

    def _sign_changes(self, slopes, later, kinked, candidates=None):
        """(interval, run) indices where the slope at an interval's start and at its end have opposite signs, on
        the intervals that hold no break (`kinked`: None or a bool per interval), among the runs `candidates`
        (indices; None: all)."""
        if candidates is None or 2 * candidates.size > self.n:
            product = np.multiply(slopes[:-1], later[1:], out=self._scratch(slopes.shape[0] - 1))
            j, runs = np.divmod(np.flatnonzero(product < 0), self.n)
        else:
            product = slopes[:-1, candidates] * later[1:, candidates]
            j, index = np.divmod(np.flatnonzero(product < 0), candidates.size)
            runs = candidates[index]
        if kinked is not None:
            keep = ~kinked[j]
            j, runs = j[keep], runs[keep]
        return j, runs

    def _scratch(self, rows: int) -> np.ndarray:
        if self._buffer is None or self._buffer.shape[0] < rows:
            self._buffer = np.empty((rows, self.n))
        return self._buffer[:rows]

    def add(self, t, z, w, u, u_cmd, acceleration_after=None, acceleration_before=None, breaks=()) -> None:
        """Measure a block of samples: times `t` (n_t,), the other arrays (n_t, n_runs); `breaks` [s] are the
        reference's, inside whose intervals the curves are not refined, nor the speed's where `u_cmd` enters or
        leaves saturation. `u` None is the command clipped to `thrust_max` (an ideal thruster)."""
        t = np.asarray(t, dtype=float)
        n_t, steps = len(t), np.diff(t)
        kinked = None
        inside = [b for b in breaks if t[0] < b < t[-1]]
        if inside:
            at = np.searchsorted(t, inside) - 1
            kinked = np.zeros(n_t - 1, dtype=bool)
            kinked[at[t[at + 1] > inside]] = True
        # the depth's turning points inside the intervals: only where w takes both signs in the block
        w_top, w_bottom = w.max(axis=0), w.min(axis=0)
        j, runs = self._sign_changes(w, w, kinked, np.flatnonzero((w_top > 0) & (w_bottom < 0)))
        args = (z[j, runs], z[j + 1, runs], w[j, runs], w[j + 1, runs], steps[j])
        s = _turning_point(*args)
        turns = _hermite(*args, s)
        y_turn = self.sign[runs] * (turns - self.z0[runs])
        top, bottom = z.max(axis=0), z.min(axis=0)
        np.maximum(self.peak, np.where(self.sign > 0, top - self.z0, self.z0 - bottom), out=self.peak)
        np.maximum.at(self.peak, runs, y_turn)
        # the speed, at the samples and at its turning points
        np.maximum(self.peak_speed, np.maximum(w_top, -w_bottom), out=self.peak_speed)
        if acceleration_after is not None:
            before = acceleration_after if acceleration_before is None else acceleration_before
            j_s, r_s = self._sign_changes(acceleration_after, before, kinked)
            limit = self.thrust_max[r_s]
            smooth = _saturation(u_cmd[j_s, r_s], limit) == _saturation(u_cmd[j_s + 1, r_s], limit)
            j_s, r_s = j_s[smooth], r_s[smooth]
            speed = (w[j_s, r_s], w[j_s + 1, r_s], acceleration_after[j_s, r_s], before[j_s + 1, r_s], steps[j_s])
            np.maximum.at(self.peak_speed, r_s, np.abs(_hermite(*speed, _turning_point(*speed))))
        magnitude = np.abs(u_cmd, out=self._scratch(n_t))
        over = magnitude > self.thrust_max   # _clipped
        if u is None:  # the command clipped: its largest |u| is the largest |u_cmd| clipped
            peak = np.minimum(magnitude.max(axis=0), self.thrust_max)
        else:
            peak = np.maximum(u.max(axis=0), -u.min(axis=0))
        np.maximum(self.peak_thrust, peak + 0.0, out=self.peak_thrust)
        # saturated share with numpy.gradient's weights: half of each interval to each end, a whole one at the ends
        runs_over = np.flatnonzero(over.any(axis=0))   # the others add nothing
        if runs_over.size:
            # each run's share summed in time order (cumsum), whatever the runs measured with it: a matrix
            # product's or a sum's rounding would depend on how many they are
            shares = over[:, runs_over] * np.append(steps, 0.0)[:, None]
            shares[1:] += over[1:, runs_over] * steps[:, None]
            self.saturated[runs_over] += 0.5 * np.cumsum(shares, axis=0)[-1]
        self.total += float(np.sum(steps))
        if not self.started:
            self.saturated += 0.5 * steps[0] * over[0]
            self.total += 0.5 * steps[0]
        self.last = (steps[-1], over[-1])
        # first crossings of 10 % and 90 %: the first sample or turning point at or beyond the level
        for level, reached in self.reached.items():
            if reached.all():
                continue
            goal = self.z0 + self.sign * level * self.size
            pending = np.flatnonzero(~reached)   # only these runs can reach the level first in this block
            if 2 * pending.size < self.n:   # a copy of their columns pays only when they are few
                beyond = (z[1:, pending] - goal[pending]) * self.sign[pending] >= 0
                first = np.full(self.n, np.inf)
                first[pending] = np.where(beyond.any(axis=0), beyond.argmax(axis=0) + 1.0, np.inf)
            else:
                beyond = (z[1:] - goal) * self.sign >= 0
                first = np.where(beyond.any(axis=0), beyond.argmax(axis=0) + 1.0, np.inf)
            hit = y_turn >= level * self.size[runs]
            np.minimum.at(first, runs[hit], (j + s)[hit])
            new = np.flatnonzero(~reached & np.isfinite(first))
            if new.size:
                interval = np.floor(first[new]).astype(int)
                at_sample = first[new] == interval
                self.rising[level].keep(new, t, z, w, np.where(at_sample, interval - 1, interval), 0.0,
                                        np.where(at_sample, 1.0, first[new] - interval))
                reached[new] = True
        # the last sample (but the block's last, seen by the next block or `finish`) or turning point outside
        last = np.full(self.n, -np.inf)
        # only the runs whose depth leaves the band somewhere in the block can have a sample outside it
        leaving = np.flatnonzero((top - self.target >= self.threshold) | (self.target - bottom >= self.threshold))
        if leaving.size:
            if 2 * leaving.size < self.n:
                outside = np.abs(z[-2::-1, leaving] - self.target) >= self.threshold[leaving]
                last[leaving] = np.where(outside.any(axis=0), n_t - 2.0 - outside.argmax(axis=0), -np.inf)
            else:
                outside = np.abs(z[-2::-1] - self.target) >= self.threshold
                last = np.where(outside.any(axis=0), n_t - 2.0 - outside.argmax(axis=0), -np.inf)
        out = np.abs(turns - self.target) >= self.threshold[runs]
        np.maximum.at(last, runs[out], (j + s)[out])
        new = np.flatnonzero(np.isfinite(last))
        if new.size:
            interval = np.floor(last[new]).astype(int)
            self.left.keep(new, t, z, w, interval, last[new] - interval, 1.0)
            self.ever_outside[new] = True
        self.outside_last = np.abs(z[-1] - self.target) >= self.threshold
        self.started = True

    def finish(self, t_end: float, hold: float) -> dict:
        """The metrics of the runs measured, each an array of shape (n_runs,), given the run's end `t_end` [s]."""
        step, over = self.last
        # a share of the run: summed block by block it may exceed 1 (or fall below 0) by a few ulps
        saturated = np.clip((self.saturated + 0.5 * step * over) / (self.total + 0.5 * step), 0.0, 1.0)
        reached, size = self.reached[0.9], self.size
        overshoot = np.where(reached & (self.peak > size), 100.0 * (self.peak - size) / size, 0.0)

        def short_of(level):
            return lambda depth: self.sign * (depth - self.z0) < level * size

        first = {level: self.rising[level].crossing(short_of(level)) for level in _LEVELS}
        rise = np.where(reached, first[0.9] - first[0.1], np.nan)
        leaves = self.left.crossing(lambda depth: np.abs(depth - self.target) >= self.threshold)
        settling = np.where(self.ever_outside, leaves, 0.0)
        settled = reached & ~self.outside_last & _settled(settling, t_end, hold)
        return {"overshoot_pct": overshoot, "settling_time": np.where(settled, settling, np.nan), "rise_time": rise,
                "peak_speed": self.peak_speed, "speed_limit_exceeded": self.peak_speed > self.speed_max,
                "peak_thrust": self.peak_thrust, "saturated_fraction": saturated, "band": self.band,
                "step_size": self.step_size, "speed_max": self.speed_max, "thrust_max": self.thrust_max,
                "hold": hold}


def _settled(settling_time, run_end, hold):
    """The settling rule: inside the band for more than `hold` [s] when the run ends at `run_end` [s].

    `settling_time` [s] is the time from which on the depth stays in the band; works elementwise on arrays. With
    ``hold = 0`` a run that enters the band only at its last sample has not settled.
    """
    return run_end - settling_time > hold


def _step(response: Response, target) -> tuple[float, float, float]:
    """Target, initial depth and step size [m] of a response; the target defaults to the reference's final depth."""
    if target is None:
        target = response.reference.final_depth if response.reference is not None else float(response.r[-1])
    target = number("target", target, "m")
    z0 = float(response.z[0])
    size = target - z0
    if not DISTANCE_RANGE[0] <= abs(size) <= DISTANCE_RANGE[1]:
        raise ValueError(f"target: the step size (target minus initial depth) must be of size "
                         f"[{DISTANCE_RANGE[0]:g}, {DISTANCE_RANGE[1]:g}] [m]; got target = {target!r} m from "
                         f"z = {z0!r} m")
    return target, z0, size


def _hold(response: Response, hold) -> float:
    """The settling hold [s], shorter than the run (a longer one could never be met)."""
    return number("hold", hold, "s", low=0.0, high=float(response.t[-1] - response.t[0]), high_open=True)


def step_metrics(response: Response, target: float | None = None, band: float = 0.02,
                 hold: float = 0.0) -> StepMetrics:
    """Measure a step response, in continuous time.

    Parameters
    ----------
    response : Response
        A simulated step response starting from the surface.
    target : float, optional
        Depth the step goes to [m]; default the reference's `final_depth` (the last reference sample for a
        response built without a reference).
    band : float, optional
        Settling band as a fraction of the step size, 0 < band < 1; default 0.02 (the 2 % settling time).
    hold : float, optional
        Settling hold, >= 0 [s] and shorter than the run: the run has settled only if the depth has been inside
        the band for more than `hold` when it ends; default 0.

    Returns
    -------
    StepMetrics
        Missing values (not settled, 90 % never reached) are NaN.

    Raises
    ------
    ValueError
        If `band` is not in (0, 1), `hold` is negative or not shorter than the run, `target` is not finite, or
        the size of the step (target minus initial depth) is outside `DISTANCE_RANGE` ([1e-9, 1e5] m).
    TypeError
        If `response` is not a `Response`, or `target`, `band` or `hold` is not a real number.

    Notes
    -----
    Between samples the depth is the cubic Hermite through ``(t_k, z_k)`` with slopes ``w_k``, and, where the
    response carries its accelerations (`Response.acceleration_after` and `acceleration_before`, filled by the
    simulator), the speed is the cubic Hermite with those slopes: overshoot, rise and settling times and the peak
    speed are read off these curves, the turning points in closed form and the crossings of the band and of
    10 % and 90 % of the step by bisection. So a peak between two samples counts, and the times do not depend on
    the sample spacing beyond the interpolation's fourth-order error. On an interval that holds a break of the
    reference (`Reference.breaks`: z'' jumps there) the curves are not refined, and the peaks are those of its
    ends: a peak at a break counts only if the break is a sample. The speed is not refined either on an interval
    across which the thrust enters or leaves saturation (``|u_cmd| > thrust_max`` at one end and not at the other,
    or clipped at opposite limits), where z'' has a kink: its peak there is read from the interval's ends.
    Without the accelerations (a response built by hand) the peak speed is the largest sample of ``|w|``. The
    thrust is read at the samples: the peak thrust is the largest sampled ``|u|`` and the saturated fraction
    weights each sample's ``|u_cmd| > thrust_max`` by its share of the time grid (`numpy.gradient`).
    `rovlib.simulate_batch` measures with the same code.

    Examples
    --------
    >>> import rovlib as rl
    >>> m = step_metrics(rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), 8.0, 100.0))
    >>> round(m.settling_time, 2), round(m.peak_speed / (0.8 / 2.718281828459045), 6)
    (58.34, 1.0)
    """
    if not isinstance(response, Response):
        raise TypeError(f"response must be a Response (from rl.simulate); got {type(response).__name__}")
    band = fraction("band", band, "fraction of the step")
    hold = _hold(response, hold)
    target, z0, _ = _step(response, target)
    vehicle = response.vehicle
    measure = _Measure(target, [z0], band, [vehicle.thrust_max], [vehicle.speed_max])
    column = [None if x is None else np.asarray(x, dtype=float)[:, None] for x in
           (response.z, response.w, response.u, response.u_cmd, response.acceleration_after,
            response.acceleration_before)]
    breaks = () if response.reference is None else tuple(response.reference.breaks)
    measure.add(response.t, *column, breaks=breaks)
    values = measure.finish(float(response.t[-1]), hold)
    values["steady_state_error"] = target - float(response.z[-1])
    return StepMetrics(**{name: _scalar(values[name]) for name in _FIELDS})


def _scalar(value):
    if isinstance(value, np.ndarray):
        value = value[0]
    return bool(value) if isinstance(value, (bool, np.bool_)) else float(value)


def reach_time(response: Response, fraction: float, target: float | None = None) -> float:
    """Time of the first sample at which the depth has covered `fraction` of the step.

    Parameters
    ----------
    response : Response
        A simulated step response.
    fraction : float
        Part of the step, in (0, 2] (0.98: the first sample at or beyond 98 % of the way to the target; 2: an
        overshoot by the whole step).
    target : float, optional
        Depth the step goes to [m]; default as `step_metrics`.

    Returns
    -------
    float
        The sample's time [s]; NaN if the depth never gets that far in the run.

    Raises
    ------
    ValueError
        If `fraction` is not in (0, 2], `target` is not finite, or the size of the step is outside
        `DISTANCE_RANGE` ([1e-9, 1e5] m).
    TypeError
        If `response` is not a `Response`.

    Examples
    --------
    >>> import rovlib as rl
    >>> round(reach_time(rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), 8.0, 100.0), 0.98), 2)
    58.35
    """
    if not isinstance(response, Response):
        raise TypeError(f"response must be a Response (from rl.simulate); got {type(response).__name__}")
    fraction = number("fraction", fraction, "fraction of the step", low=0.0, high=REACH_MAX, low_open=True)
    _, z0, size = _step(response, target)
    reached = np.sign(size) * (response.z - z0 - fraction * size) >= 0
    return float(response.t[np.argmax(reached)]) if np.any(reached) else math.nan


def rms_deviation(response: Response, baseline: Response) -> float:
    """Root mean square of the depth difference between two runs on the same time grid [m].

    Parameters
    ----------
    response : Response
        A run, for example with measurement noise.
    baseline : Response
        The run to compare with, for example the same loop without noise, on the same time grid.

    Returns
    -------
    float
        ``sqrt(mean((z - z_baseline)**2))`` over the samples [m] (the true depths, not the measured ones).

    Raises
    ------
    ValueError
        If the two runs are not sampled at the same times.
    TypeError
        If either is not a `Response`.
    """
    for name, value in (("response", response), ("baseline", baseline)):
        if not isinstance(value, Response):
            raise TypeError(f"{name} must be a Response (from rl.simulate); got {type(value).__name__}")
    if response.t.shape != baseline.t.shape or not np.array_equal(response.t, baseline.t):
        raise ValueError(f"baseline must be sampled at the response's times; got {len(baseline.t)} samples to "
                         f"{float(baseline.t[-1]):g} s against {len(response.t)} to {float(response.t[-1]):g} s")
    return float(np.sqrt(np.mean((response.z - baseline.z) ** 2)))


def critically_damped_settling_time(lam: float, band: float = 0.02) -> float:
    """Settling time of the critically damped FLC loop, ``e'' + 2 lam e' + lam**2 e = 0``, after a step.

    The step response ``1 - (1 + lam t) exp(-lam t)`` rises monotonically, so it settles when
    ``(1 + x) exp(-x) = band`` with ``x = lam t``.

    Parameters
    ----------
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    band : float, optional
        Settling band as a fraction of the step, 0 < band < 1; default 0.02.

    Returns
    -------
    float
        Settling time [s].

    Raises
    ------
    ValueError
        If `lam` is not in [1e-6, 100] or `band` is not in (0, 1).

    Examples
    --------
    >>> round(critically_damped_settling_time(0.1), 1)
    58.3
    """
    lam = flc_gain(lam)
    band = fraction("band", band, "fraction of the step")
    return brentq(lambda x: (1.0 + x) * np.exp(-x) - band, 0.0, 1e3) / lam
