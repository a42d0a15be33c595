"""The time-optimal depth change: how fast the heave model can move from rest to rest.

For the heave model ``m z'' + c z'|z'| = u`` with ``|u| <= thrust_max`` and ``|z'| <= speed_max``, Pontryagin's
principle says the fastest move over a distance D > 0 uses full thrust, then (if the speed limit is reached) cruises
at ``speed_max``, then full reverse thrust: bang-cruise-bang, or bang-bang when the speed limit is out of reach.
Under constant thrust the heave equation integrates in closed form: with ``v = sqrt(thrust_max / c)`` (the terminal
speed) and ``k = c v / m``,

* accelerating from rest, ``z' = v tanh(k t)`` and ``z = (m / c) log cosh(k t)``;
* braking from ``w0 > 0`` (thrust and drag both oppose the motion), ``z' = v tan(atan(w0 / v) - k t)``, which stops
  after ``atan(w0 / v) / k`` having covered ``(m / 2c) log(1 + w0**2 / v**2)``.

`minimum_time` joins these arcs; `settling_bound` uses them to bound the 2 % settling time of any controller under an
overshoot limit. `direct_transcription` solves the same problem numerically (trapezoidal collocation
with a free final time, scipy's SLSQP), as an independent check of the closed form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize

from ._validate import DISTANCE_RANGE, MAX_GRID_POINTS, distance as check_distance, finite_array, fraction, \
    grid_size, integer, number, positive
from .references import Reference, trajectory
from .simulation import Response
from .vehicles import Vehicle, get_vehicle

__all__ = ["MinimumTimeMove", "minimum_time", "TranscribedMove", "direct_transcription", "MAX_INTERVALS",
           "MAX_RK4_STEPS", "settling_bound"]

MAX_INTERVALS = 200
"""Largest number of intervals of `direct_transcription` (SLSQP's work grows with their cube)."""

MAX_RK4_STEPS = 4000
"""Largest number of RK4 steps of one integration in `direct_transcription` (every optimizer iteration integrates
once per unknown)."""


def _log_cosh(x: float) -> float:
    """``log(cosh(x))`` without overflow, and without cancellation for small x (``cosh x - 1 = 2 sinh(x/2)**2``)."""
    x = abs(x)
    if x < 1.0:
        return math.log1p(2.0 * math.sinh(0.5 * x) ** 2)
    return x + math.log1p(math.exp(-2.0 * x)) - math.log(2.0)


def _log_cosh_array(x: np.ndarray) -> np.ndarray:
    """`_log_cosh` elementwise."""
    x = np.abs(x)
    small = np.minimum(x, 1.0)
    return np.where(x < 1.0, np.log1p(2.0 * np.sinh(0.5 * small) ** 2), x + np.log1p(np.exp(-2.0 * x)) - math.log(2.0))


@dataclass(frozen=True)
class MinimumTimeMove:
    """The time-optimal rest-to-rest move of the heave model over a distance.

    Attributes
    ----------
    vehicle : Vehicle
        The model that bounds the accelerating arc and the cruise (mass, drag, thrust and speed limits).
    brake_model : Vehicle
        The model that bounds the braking arc; the same as `vehicle` for `minimum_time` without `brake_model`.
    distance : float
        Depth change D > 0, positive downwards [m].
    duration : float
        Time of the move, T_min [s].
    accelerate_time, cruise_time, brake_time : float
        Length of the three arcs [s]: full thrust, cruise at `speed_max` (zero in a bang-bang move), full reverse
        thrust.
    peak_speed : float
        Largest speed of the move [m/s]: `speed_max` when it cruises, less in a bang-bang move.

    Notes
    -----
    `sample` gives the optimal depth, speed and thrust at any time; before 0 the vehicle rests at the surface and
    after `duration` it rests at `distance`.
    """

    vehicle: Vehicle
    brake_model: Vehicle
    distance: float
    duration: float
    accelerate_time: float
    cruise_time: float
    brake_time: float
    peak_speed: float

    @property
    def kind(self) -> str:
        """``"bang-cruise-bang"`` if the move reaches the speed limit, else ``"bang-bang"``."""
        return "bang-cruise-bang" if self.cruise_time > 0 else "bang-bang"

    @property
    def phase_times(self) -> tuple[float, float, float]:
        """``(accelerate_time, cruise_time, brake_time)`` [s]."""
        return self.accelerate_time, self.cruise_time, self.brake_time

    @property
    def switch_times(self) -> tuple[float, ...]:
        """Times where the thrust jumps inside the move [s]: the ends of the arcs that have a nonzero length."""
        ends = (self.accelerate_time, self.accelerate_time + self.cruise_time)
        return tuple(sorted(set(ends)))

    def _point(self, t: float) -> tuple[float, float, float, float]:
        """Depth [m], speed [m/s], acceleration [m/s^2] and thrust [N] at one time t [s]."""
        a, b = self.vehicle, self.brake_model
        if t < 0.0:
            return 0.0, 0.0, 0.0, 0.0
        if t >= self.duration:
            return self.distance, 0.0, 0.0, 0.0
        v_a, k_a = a.terminal_speed, a.drag * a.terminal_speed / a.mass
        if t < self.accelerate_time:
            speed = v_a * math.tanh(k_a * t)
            return a.mass / a.drag * _log_cosh(k_a * t), speed, (a.thrust_max - a.drag * speed**2) / a.mass, \
                a.thrust_max
        accelerated = a.mass / a.drag * _log_cosh(k_a * self.accelerate_time)
        cruise_end = self.accelerate_time + self.cruise_time
        if t < cruise_end:
            return accelerated + self.peak_speed * (t - self.accelerate_time), self.peak_speed, 0.0, \
                a.drag * self.peak_speed**2
        v_b, k_b = b.terminal_speed, b.drag * b.terminal_speed / b.mass
        theta0 = math.atan(self.peak_speed / v_b)
        theta = theta0 - k_b * (t - cruise_end)
        speed = v_b * math.tan(theta)
        depth = accelerated + self.peak_speed * self.cruise_time + b.mass / b.drag * math.log(
            math.cos(theta) / math.cos(theta0))
        return depth, speed, -(b.thrust_max + b.drag * speed**2) / b.mass, -b.thrust_max

    def _points(self, t: np.ndarray) -> np.ndarray:
        """`_point` on an array of times, vectorised: shape ``t.shape + (4,)``."""
        a, b = self.vehicle, self.brake_model
        v_a, k_a = a.terminal_speed, a.drag * a.terminal_speed / a.mass
        v_b, k_b = b.terminal_speed, b.drag * b.terminal_speed / b.mass
        cruise_end = self.accelerate_time + self.cruise_time
        accelerated = a.mass / a.drag * _log_cosh(k_a * self.accelerate_time)
        theta0 = math.atan(self.peak_speed / v_b)
        out = np.zeros(t.shape + (4,))
        out[t >= self.duration, 0] = self.distance
        inside = (t >= 0.0) & (t < self.duration)
        arcs = (inside & (t < self.accelerate_time), inside & (t >= self.accelerate_time) & (t < cruise_end),
                inside & (t >= cruise_end))
        s = t[arcs[0]]
        speed = v_a * np.tanh(k_a * s)
        out[arcs[0]] = np.stack((a.mass / a.drag * _log_cosh_array(k_a * s), speed,
                                 (a.thrust_max - a.drag * speed**2) / a.mass, np.full(s.shape, a.thrust_max)), -1)
        s = t[arcs[1]]
        out[arcs[1]] = np.stack((accelerated + self.peak_speed * (s - self.accelerate_time),
                                 np.full(s.shape, self.peak_speed), np.zeros(s.shape),
                                 np.full(s.shape, a.drag * self.peak_speed**2)), -1)
        theta = theta0 - k_b * (t[arcs[2]] - cruise_end)
        speed = v_b * np.tan(theta)
        depth = accelerated + self.peak_speed * self.cruise_time + b.mass / b.drag * np.log(np.cos(theta)
                                                                                            / math.cos(theta0))
        out[arcs[2]] = np.stack((depth, speed, -(b.thrust_max + b.drag * speed**2) / b.mass,
                                 np.full(theta.shape, -b.thrust_max)), -1)
        return out

    def _times(self, t) -> np.ndarray:
        t = finite_array("t", t, unit="s")
        grid_size("t", t.size, "sample the move at fewer times")
        return t

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The optimal depth, speed and thrust at time(s) `t`.

        Parameters
        ----------
        t : float or array_like
            Time(s) [s]; any finite values (before 0 and after `duration` the vehicle is at rest), at most
            `rovlib._validate.MAX_GRID_POINTS` of them.

        Returns
        -------
        z, w, u : ndarray
            Depth [m], speed z' [m/s] and thrust [N], shaped like `t`. On the braking arc of a move with a separate
            `brake_model`, `u` is that model's thrust.

        Raises
        ------
        ValueError
            If a time is not finite, or there are too many.
        TypeError
            If `t` is not an array of real numbers.
        """
        points = self._points(self._times(t))
        return points[..., 0], points[..., 1], points[..., 3]

    def _column(self, t, index: int):
        if np.ndim(t) == 0:
            return self._point(float(t))[index]
        return self._points(np.asarray(t, dtype=float))[..., index]

    def as_reference(self) -> Reference:
        """The move as a smooth depth reference, with its rate and acceleration, for a 2-DOF controller.

        Returns
        -------
        Reference
            ``r(t)``, ``r'(t)`` and ``r''(t)`` of the move; ``r''`` jumps at 0, at the `switch_times` and at
            `duration`, which are the reference's `breaks`. At a break the values are those of the arc that
            starts there (right limits): at t = 0 the move already pushes at full thrust.
        """
        last = [math.nan, None]               # the solver asks for r, r' and r'' at the same t: compute once

        def column(index: int):
            def evaluate(t):
                if isinstance(t, float) or np.ndim(t) == 0:
                    s = float(t)
                    if s != last[0]:
                        last[0], last[1] = s, self._point(s)
                    return last[1][index]
                return self._column(t, index)
            return evaluate

        return trajectory(column(0), column(1), column(2), breaks=(0.0, *self.switch_times, self.duration),
                          final_depth=self.distance)

    def response(self, t_final: float | None = None, dt: float = 0.05) -> Response:
        """The move sampled as a `Response`, so that metrics and plots read it like a simulation.

        Parameters
        ----------
        t_final : float, optional
            End of the sampled time grid [s], > 0; default 1.5 `duration`.
        dt : float, optional
            Grid spacing [s], > 0; default 0.05.

        Returns
        -------
        Response
            Depth, speed and thrust of the move on the grid (plus the end of every arc), the reference a step to
            `distance` at t = 0, the thrust command equal to the thrust; for `vehicle`.

        Raises
        ------
        ValueError
            If `t_final` or `dt` is not > 0, or the grid would exceed `rovlib._validate.MAX_GRID_POINTS` samples.
        """
        t_final = 1.5 * self.duration if t_final is None else positive("t_final", t_final, "s")
        dt = positive("dt", dt, "s")
        grid_size("t_final / dt", t_final / dt + 1.0, "raise dt or shorten t_final")
        t = np.unique(np.concatenate((np.arange(0.0, t_final, dt), [t_final],
                                      [x for x in (*self.switch_times, self.duration) if x < t_final])))
        z, w, u = self.sample(t)
        return Response(t=t, z=z, w=w, u=u, u_cmd=u, r=np.full(t.shape, self.distance), z_measured=z,
                        integral=np.zeros(t.shape), vehicle=self.vehicle)

    def acceleration(self, t) -> np.ndarray:
        """The optimal acceleration z'' at time(s) `t`.

        Parameters
        ----------
        t : float or array_like
            Time(s) [s].

        Returns
        -------
        ndarray
            z'' [m/s^2], shaped like `t`.

        Raises
        ------
        ValueError
            If a time is not finite, or there are too many.
        TypeError
            If `t` is not an array of real numbers.
        """
        return self._points(self._times(t))[..., 2]


def minimum_time(vehicle: Vehicle | str, distance: float, *, brake_model: Vehicle | str | None = None
                 ) -> MinimumTimeMove:
    """The fastest rest-to-rest depth change within the thrust and speed limits.

    Parameters
    ----------
    vehicle : Vehicle or str
        The heave model ``m z'' + c z'|z'| = u`` with its `thrust_max` and `speed_max`.
    distance : float
        Depth change D, downwards, in [1e-9, 1e5] m (`rovlib._validate.DISTANCE_RANGE`).
    brake_model : Vehicle or str, optional
        A different model for the braking arc (its mass, drag and thrust limit; the speed limit is `vehicle`'s).
        `rovlib.twodof` uses it to make one reference feasible for a set of plants. Default: `vehicle`.

    Returns
    -------
    MinimumTimeMove

    Raises
    ------
    ValueError
        If `distance` is out of range, or a vehicle name is unknown.
    TypeError
        If `distance` is not a real number, or a vehicle is neither a Vehicle nor a name.

    Notes
    -----
    Accelerating at full thrust from rest for a time ``t1`` reaches ``w = v tanh(k t1)`` after
    ``(m / c) log cosh(k t1)``; braking from ``w`` takes ``atan(w / v) / k`` and ``(m / 2c) log(1 + w**2 / v**2)``.
    If the speed limit is reachable (``speed_max < v``) and both arcs at ``speed_max`` fit in `distance`, the move
    cruises at ``speed_max`` in between, with thrust ``c speed_max**2``. Otherwise it is bang-bang, with the peak
    speed where the two arcs meet; for a single model that is ``w_p = v sqrt(tanh(c D / m))`` in closed form, and the
    general case is solved by `scipy.optimize.brentq` in ``y = k t1`` (well conditioned near the terminal speed).

    Examples
    --------
    >>> import rovlib as rl
    >>> move = rl.minimum_time(rl.SIRI, 8.0)
    >>> move.kind, round(move.duration, 2)
    ('bang-cruise-bang', 16.64)
    """
    a = get_vehicle(vehicle)
    b = a if brake_model is None else get_vehicle(brake_model, "brake_model")
    distance = check_distance("distance", distance)
    v_a, k_a = a.terminal_speed, a.drag * a.terminal_speed / a.mass
    v_b, k_b = b.terminal_speed, b.drag * b.terminal_speed / b.mass

    def braking_distance(speed: float) -> float:
        return b.mass / (2.0 * b.drag) * math.log1p((speed / v_b) ** 2)

    speed = a.speed_max
    if speed < v_a:
        y = math.atanh(speed / v_a)
        arcs = a.mass / a.drag * _log_cosh(y) + braking_distance(speed)
        if arcs <= distance:
            return MinimumTimeMove(a, b, distance, duration=y / k_a + (distance - arcs) / speed
                                   + math.atan(speed / v_b) / k_b, accelerate_time=y / k_a,
                                   cruise_time=(distance - arcs) / speed, brake_time=math.atan(speed / v_b) / k_b,
                                   peak_speed=speed)

    def gap(y: float) -> float:
        return a.mass / a.drag * _log_cosh(y) + braking_distance(v_a * math.tanh(y)) - distance

    y_high = distance * a.drag / a.mass + math.log(2.0) + 1.0
    y = brentq(gap, 0.0, y_high, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=500)
    peak = v_a * math.tanh(y)
    brake = math.atan(peak / v_b) / k_b
    return MinimumTimeMove(a, b, distance, duration=y / k_a + brake, accelerate_time=y / k_a, cruise_time=0.0,
                           brake_time=brake, peak_speed=peak)


def settling_bound(vehicle: Vehicle | str, distance: float, *, overshoot: float = 0.01, band: float = 0.02
                   ) -> float:
    """The shortest settling time any controller can reach on the heave model without breaking an overshoot limit.

    Parameters
    ----------
    vehicle : Vehicle or str
        The plant ``m z'' + c z'|z'| = u`` with its `thrust_max` and `speed_max`.
    distance : float
        Depth change D > 0, downwards [m].
    overshoot : float, optional
        Largest overshoot allowed, a fraction in [0, 1] of `distance`; default 0.01 (the paper's 1 %).
    band : float, optional
        Half-width of the settling band, a fraction in (0, 1) of `distance`; default 0.02 (2 %).

    Returns
    -------
    float
        The time [s] at which the minimum-time move over ``(1 + overshoot) D`` passes ``(1 - band) D``: no
        response from rest that keeps ``|u| <= thrust_max``, ``|z'| <= speed_max`` and ``z <= (1 + overshoot) D``
        enters the band earlier, so none settles earlier.

    Raises
    ------
    ValueError
        If `distance` is not in [1e-9, 1e5] m, `overshoot` is not in [0, 1] or `band` is not in (0, 1), or the
        vehicle is unknown.

    Notes
    -----
    T_min (`minimum_time`) is the time to *arrive at rest* at D; a settling time only asks the depth to enter the
    band and stay there, and the overshoot limit lets it pass D. At any depth x an admissible move's speed is at most
    the smallest of three envelopes: the speed reached by full thrust from rest over x, the speed limit, and the
    speed from which full reverse thrust stops the vehicle at ``(1 + overshoot) D`` (faster, and it overshoots).
    The time to reach ``(1 - band) D`` is the integral of ``dx / z'``, so it is shortest for the move that rides the
    envelope, the minimum-time move to ``(1 + overshoot) D``.

    Examples
    --------
    >>> import rovlib as rl
    >>> from rovlib.optimal import settling_bound
    >>> round(settling_bound(rl.NEROV, 8.0), 2), round(rl.minimum_time(rl.NEROV, 8.0).duration, 2)
    (19.65, 21.13)
    """
    a = get_vehicle(vehicle)
    distance = check_distance("distance", distance)
    overshoot = number("overshoot", overshoot, "fraction of distance", low=0.0, high=1.0)
    band = fraction("band", band, "fraction of distance")
    if (1.0 + overshoot) * distance > DISTANCE_RANGE[1]:
        raise ValueError(f"distance, overshoot: the move to (1 + overshoot) distance = {(1 + overshoot) * distance:g} "
                         f"m is longer than {DISTANCE_RANGE[1]:g} m")
    move = minimum_time(a, (1.0 + overshoot) * distance)
    target = (1.0 - band) * distance
    return float(brentq(lambda t: move._point(t)[0] - target, 0.0, move.duration, xtol=1e-12,
                        rtol=4 * np.finfo(float).eps, maxiter=500))


@dataclass(frozen=True)
class TranscribedMove:
    """A numerical solution of the minimum-time problem by direct transcription.

    Attributes
    ----------
    duration : float
        Final time found by the optimizer [s].
    t : ndarray
        The N + 1 grid nodes [s].
    z, w : ndarray
        Depth [m] and speed [m/s] at the nodes.
    u : ndarray
        Thrust on each of the N intervals [N] (piecewise constant).
    end_error : float
        Largest of ``|z(T) - D|`` [m] and ``|w(T)|`` [m/s] at the solution.
    success : bool
        Whether the optimizer reports convergence.
    vehicle : Vehicle
        The vehicle the move was solved for.
    """

    duration: float
    t: np.ndarray
    z: np.ndarray
    w: np.ndarray
    u: np.ndarray
    end_error: float
    success: bool
    vehicle: Vehicle | None = None

    def response(self) -> Response:
        """The solution at its nodes as a `Response`, for plots next to the closed form.

        Returns
        -------
        Response
            Depth and speed at the nodes; the thrust of each interval at its start node (the last node repeats the
            last interval's); the reference a step to the final depth; for `vehicle`.
        """
        u = np.append(self.u, self.u[-1])
        return Response(t=self.t, z=self.z, w=self.w, u=u, u_cmd=u, r=np.full(self.t.shape, self.z[-1]),
                        z_measured=self.z, integral=np.zeros(self.t.shape), vehicle=self.vehicle)


def _shoot(vehicle: Vehicle, T: np.ndarray, u: np.ndarray, substeps: int) -> tuple[np.ndarray, np.ndarray]:
    """Integrate ``z' = w, m w' = u - c w|w|`` from rest with RK4, for a batch of final times and thrust sequences.

    `T` has shape (B,) and `u` shape (B, N); returns depth and speed at the N + 1 nodes, shape (B, N + 1).
    """
    m, c = vehicle.mass, vehicle.drag
    batch, n = u.shape
    h = T / (n * substeps)
    z, w = np.zeros((batch, n + 1)), np.zeros((batch, n + 1))
    zk, wk = np.zeros(batch), np.zeros(batch)

    def accel(speed, thrust):
        return (thrust - c * speed * np.abs(speed)) / m

    for k in range(n):
        thrust = u[:, k]
        for _ in range(substeps):
            a1 = accel(wk, thrust)
            a2 = accel(wk + 0.5 * h * a1, thrust)
            a3 = accel(wk + 0.5 * h * a2, thrust)
            a4 = accel(wk + h * a3, thrust)
            zk = zk + h * (wk + h * (a1 + a2 + a3) / 6.0)
            wk = wk + h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0
        z[:, k + 1], w[:, k + 1] = zk, wk
    return z, w


def direct_transcription(vehicle: Vehicle | str, distance: float, *, intervals: int = 100,
                         substeps: int | None = None) -> TranscribedMove:
    """Solve the minimum-time move numerically, without using its closed form.

    Parameters
    ----------
    vehicle : Vehicle or str
        The heave model and its limits.
    distance : float
        Depth change D in [1e-9, 1e5] m; moves far longer than the vehicle's time constant are refused (see
        `substeps`).
    intervals : int, optional
        Number N of equal intervals of [0, T], in [10, `MAX_INTERVALS`], on each of which the thrust is constant;
        default 100.
    substeps : int, optional
        Runge-Kutta (RK4) steps per interval; default the fewest (at least 4) that keep RK4 stable over every final
        time the optimizer may try. A smaller number is refused, and so is a move whose N x substeps exceeds
        `MAX_RK4_STEPS`.

    Returns
    -------
    TranscribedMove
        Always converged: ``success`` is True.

    Raises
    ------
    ValueError
        If `distance` is out of range or too long for the step limit, or `intervals` or `substeps` is out of range.
    TypeError
        If `distance` is not a real number, or `intervals` or `substeps` is not an integer.
    RuntimeError
        If SLSQP does not converge; the message gives its reason and the end error.

    Notes
    -----
    Direct single shooting: the unknowns are the final time T and the N thrust values. The heave equation is
    integrated from rest by RK4 (no closed form); the constraints are ``z(T) = D``, ``z'(T) = 0``,
    ``|z'| <= speed_max`` at the nodes and ``|u| <= thrust_max``. SLSQP minimizes T from a cautious initial guess
    (accelerate, coast, brake over twice the cruise time), with finite-difference gradients computed for all
    unknowns in one batched integration. A switch of the optimal thrust falls inside an interval, where the solver
    can only average the two thrust levels, so T agrees with the closed form to a fraction of the interval T / N.

    The time scale is ``T0 = 2 max(D / w_lim, 2 sqrt(D m / thrust_max))`` (twice the cruise time at the lower of
    the speed limit and the terminal speed v, or twice the bang-bang time without drag) and T is searched in
    [0.05, 5] T0. Near the terminal speed the linearized speed equation has the rate ``2 c v / m``; RK4 is stable
    for steps h with ``h * 2 c v / m`` below about 2.8, so the default `substeps` keeps it at most 2 at T = 5 T0.
    """
    a = get_vehicle(vehicle)
    distance = check_distance("distance", distance)
    n = integer("intervals", intervals, low=10, high=MAX_INTERVALS,
                advice="100 intervals already put T within 0.1 % of the closed form")
    u_max, w_max = a.thrust_max, a.speed_max
    w_lim = min(w_max, a.terminal_speed)
    T0 = 2.0 * max(distance / w_lim, 2.0 * math.sqrt(distance * a.mass / u_max))
    w_scale = min(w_lim, 4.0 * distance / T0)      # the bang-bang peak speed of a short move
    rate = 2.0 * a.drag * a.terminal_speed / a.mass
    needed = max(1, math.ceil(5.0 * T0 * rate / (2.0 * n)))
    grid_size("distance", n * needed, f"transcribe a shorter move: a {distance:g} m move of {a.name} lasts about "
              f"{T0 / 2:.3g} s, {T0 / 2 * rate:.3g} times the time constant m / (2 c v) of its speed, which RK4 must "
              f"resolve", limit=MAX_RK4_STEPS)
    if substeps is None:
        substeps = min(max(4, needed), MAX_RK4_STEPS // n)
    substeps = integer("substeps", substeps, low=needed, high=MAX_RK4_STEPS // n,
                       advice=f"RK4 steps longer than 2 / (2 c v / m) = {2.0 / rate:.3g} s diverge over the longest "
                              f"final time tried, 5 T0 = {5.0 * T0:.3g} s, and intervals x substeps is at most "
                              f"{MAX_RK4_STEPS}; leave substeps at its default")
    s = (np.arange(n) + 0.5) / n
    u0 = np.where(s < 0.1, 0.5, np.where(s > 0.9, -0.5, 0.0))
    u0 += 0.0 * s
    # Scale the unknowns to order one: T by T0, thrust by its limit.
    x0 = np.concatenate(([1.0], u0))
    step = 1e-7

    def nodes(x_batch):
        x_batch = np.atleast_2d(x_batch)
        return _shoot(a, x_batch[:, 0] * T0, x_batch[:, 1:] * u_max, substeps)

    def constraint_values(z, w):
        ends = np.stack((z[:, -1] / distance - 1.0, w[:, -1] / w_scale), axis=1)
        speeds = np.concatenate((1.0 - w[:, 1:-1] / w_max, 1.0 + w[:, 1:-1] / w_max), axis=1)
        return ends, speeds

    cache = {}

    def evaluate(x):
        key = x.tobytes()
        if key not in cache:
            batch = np.vstack((x, x + step * np.eye(len(x))))
            ends, speeds = constraint_values(*nodes(batch))
            cache.clear()
            cache[key] = (ends[0], (ends[1:] - ends[0]).T / step, speeds[0], (speeds[1:] - speeds[0]).T / step)
        return cache[key]

    result = minimize(lambda x: x[0], x0, jac=lambda x: np.eye(len(x))[0], method="SLSQP",
                      bounds=[(0.05, 5.0)] + [(-1.0, 1.0)] * n,
                      constraints=[{"type": "eq", "fun": lambda x: evaluate(x)[0], "jac": lambda x: evaluate(x)[1]},
                                   {"type": "ineq", "fun": lambda x: evaluate(x)[2],
                                    "jac": lambda x: evaluate(x)[3]}],
                      options={"maxiter": 500, "ftol": 1e-12})
    z, w = (array[0] for array in nodes(result.x))
    T = float(result.x[0] * T0)
    end_error = float(max(abs(z[-1] - distance), abs(w[-1])))
    if not result.success or not np.isfinite(end_error):
        raise RuntimeError(f"direct_transcription: SLSQP did not converge for a {distance:g} m move of {a.name} "
                           f"({result.message}; end error {end_error:.3g}); try other intervals")
    return TranscribedMove(duration=T, t=np.linspace(0.0, T, n + 1), z=z, w=w, u=result.x[1:] * u_max,
                           end_error=end_error, success=True, vehicle=a)
