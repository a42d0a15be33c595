"""Many closed loops at once: the heave plant under a depth controller, vectorised over runs.

`simulate_batch` integrates ``n_runs`` closed loops side by side, each with its own true plant (mass, drag, thrust
limit), its own controller (model, gains) and its own constant disturbance, all following one reference. The plant
and the law are those of `rovlib.simulation.simulate` in continuous time::

    m z'' + c z'|z'| + d = u,    u = clip(u_cmd, -thrust_max, thrust_max),

with ``u_cmd`` and the integrator read from each controller's `law` (a `rovlib.laws.LawCoefficients`), the one
description of the thrust law. The step metrics of every run are measured during the integration, with the
definitions of `rovlib.metrics.step_metrics` on the same output grid, so the trajectories need not be kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Sequence

import numpy as np

from ._validate import nonnegative, positive
from .laws import Controller, OpenLoop
from .metrics import StepMetrics, _settled
from .references import Reference, step
from .vehicles import Vehicle

__all__ = ["BatchMetrics", "BatchResponse", "simulate_batch", "MAX_STORED_SAMPLES"]

MAX_STORED_SAMPLES = 20_000_000
"""Largest ``n_runs * n_t`` of the stored trajectories (each of z, w, u then takes at most 160 MB)."""

_STABLE_STEP = 0.5
"""Largest ``h |pole|`` of the linearized loop that the RK4 step is allowed; smaller steps are taken below it."""


@dataclass(frozen=True)
class BatchMetrics:
    """Step metrics of every run of a batch, as arrays of shape (n_runs,).

    The fields mean what they mean in `rovlib.metrics.StepMetrics`; where a run has no value (not settled, 90 %
    never reached) the array holds NaN. Index it (``metrics[i]``) for the `StepMetrics` of run ``i``.

    Attributes
    ----------
    overshoot_pct : ndarray
        Peak beyond the target, in percent of the step size.
    settling_time : ndarray
        Time after which the depth stays within the band [s]; NaN unless the depth has been inside the band for
        more than `hold` when the run ends.
    rise_time : ndarray
        Time from 10 % to 90 % of the step [s]; NaN if the depth never reaches 90 %.
    steady_state_error : ndarray
        Target minus the final depth [m].
    peak_speed : ndarray
        Largest ``|z'|`` [m/s].
    speed_limit_exceeded : ndarray of bool
        Whether `peak_speed` exceeds the plant's `speed_max`.
    peak_thrust : ndarray
        Largest applied ``|u|`` [N].
    saturated_fraction : ndarray
        Fraction of the output samples at which the command exceeds `thrust_max`, in [0, 1].
    speed_max, thrust_max : ndarray
        The plants' speed limit [m/s] and thrust limit [N].
    band : float
        Settling band, a fraction of the step size.
    step_size : float
        Target minus initial depth [m].
    hold : float
        Settling hold [s], as in `rovlib.metrics.StepMetrics`.
    """

    overshoot_pct: np.ndarray
    settling_time: np.ndarray
    rise_time: np.ndarray
    steady_state_error: np.ndarray
    peak_speed: np.ndarray
    speed_limit_exceeded: np.ndarray
    peak_thrust: np.ndarray
    saturated_fraction: np.ndarray
    speed_max: np.ndarray
    thrust_max: np.ndarray
    band: float
    step_size: float
    hold: float

    def __len__(self) -> int:
        return len(self.overshoot_pct)

    def __getitem__(self, index: int) -> StepMetrics:
        """The `StepMetrics` of run `index` (None where the array holds NaN)."""
        values = {}
        for name in (f.name for f in fields(StepMetrics)):
            value = getattr(self, name)
            if isinstance(value, np.ndarray):
                value = value[index].item()
            if name in ("settling_time", "rise_time") and math.isnan(value):
                value = None
            values[name] = value
        return StepMetrics(**values)

    def violations(self, specification=None) -> list[list[str]]:
        """What each run breaks, in words (``specification.violations`` of its `StepMetrics`).

        Parameters
        ----------
        specification : Specification, optional
            Default `rovlib.PAPER_SPECIFICATION`.

        Returns
        -------
        list of list of str
            One list per run; empty where the run meets the specification.
        """
        if specification is None:
            from .specification import PAPER_SPECIFICATION as specification
        return [specification.violations(self[i]) for i in range(len(self))]

    def met(self, specification=None) -> np.ndarray:
        """Whether each run meets `specification` (default `rovlib.PAPER_SPECIFICATION`), as a bool array.

        Each run's `StepMetrics` goes through the specification itself: it has one definition.

        Parameters
        ----------
        specification : Specification, optional
            Default `rovlib.PAPER_SPECIFICATION`.

        Returns
        -------
        ndarray of bool
        """
        return np.array([not broken for broken in self.violations(specification)], dtype=bool)


@dataclass(frozen=True)
class BatchResponse:
    """Closed-loop responses of a batch of runs on a common time grid.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        Time of the stored samples [s].
    z, w : ndarray, shape (n_runs, n_t)
        Depth [m] (positive downwards) and vertical speed [m/s] of every run.
    u : ndarray, shape (n_runs, n_t)
        Applied (saturated) thrust [N].
    dt : float
        Spacing of the grid on which the metrics are measured [s].
    step : float
        Integration step [s] (`dt` or a fraction of it).
    """

    t: np.ndarray
    z: np.ndarray
    w: np.ndarray
    u: np.ndarray
    dt: float
    step: float
    _metrics: BatchMetrics

    @property
    def n_runs(self) -> int:
        """Number of runs."""
        return self.z.shape[0]

    def metrics(self) -> BatchMetrics:
        """Step metrics of every run, measured on the `dt` grid during the integration."""
        return self._metrics


def _sequence(name: str, values, kind) -> tuple:
    if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
        raise TypeError(f"{name} must be a sequence (list or tuple) of {kind.__name__}; got {type(values).__name__}")
    if len(values) == 0:
        raise ValueError(f"{name} must not be empty")
    for i, value in enumerate(values):
        if not isinstance(value, kind):
            raise TypeError(f"{name}[{i}] must be a {kind.__name__}; got {type(value).__name__}")
    return tuple(values)


def _laws(controllers: Sequence) -> tuple:
    if isinstance(controllers, (str, bytes)) or not isinstance(controllers, Sequence):
        raise TypeError(f"controllers must be a sequence (list or tuple) of Controller or OpenLoop; got "
                        f"{type(controllers).__name__}")
    if len(controllers) == 0:
        raise ValueError("controllers must not be empty")
    laws = []
    for i, controller in enumerate(controllers):
        if not isinstance(controller, (Controller, OpenLoop)):
            raise TypeError(f"controllers[{i}] must be a Controller or an OpenLoop; got {type(controller).__name__}")
        laws.append(controller.law)
    return tuple(laws)


def _grid_count(name: str, length: float, dt: float) -> int:
    count = int(round(length / dt))
    if count < 1 or abs(count * dt - length) > 1e-9 * max(length, 1.0):
        raise ValueError(f"{name} must be a whole multiple of dt = {dt!r} s; got {length!r}")
    return count


def simulate_batch(plants: Sequence[Vehicle], controllers: Sequence, reference: Reference | float, t_final: float,
                   *, disturbance=None, dt: float = 0.1, output_dt: float | None = None,
                   band: float = 0.02, hold: float = 0.0) -> BatchResponse:
    """Simulate many closed loops at once, in continuous time.

    Parameters
    ----------
    plants : sequence of Vehicle
        The true plants, one per run (mass [kg], drag [kg/m], thrust limit [N], speed limit [m/s]).
    controllers : sequence of Controller or OpenLoop
        One per run, each with its own model and outer loop; only its `law` is read.
    reference : Reference or float
        Depth reference shared by all runs; a number is a step to that depth at t = 0 [m]. Its break times must lie
        on the `dt` grid.
    t_final : float
        Length of the runs, > 0 [s], a whole multiple of `dt`.
    disturbance : float or array_like, optional
        Constant disturbance force d [N] in ``m z'' + c z'|z'| + d = u``: one number for all runs or one per run.
        Default None: no disturbance.
    dt : float, optional
        Spacing of the grid on which the metrics are measured (the settling band on a grid of ``dt / 2``), > 0 [s];
        default 0.1. The RK4 integration step is
        `dt`, or `dt` divided by the smallest whole number that keeps ``step * |pole|`` <= 0.5 for the fastest pole
        of every run's loop linearized at rest.
    output_dt : float, optional
        Spacing of the stored trajectories [s], a whole multiple of `dt`; default `dt`. A coarser spacing keeps
        large batches within `MAX_STORED_SAMPLES` without changing the metrics.
    band : float, optional
        Settling band as a fraction of the step, 0 < band < 1; default 0.02, as `rovlib.step_metrics`.
    hold : float, optional
        Settling hold, >= 0 [s]: a run has settled only if its depth has been inside the band for more than `hold`
        when it ends; default 0, as `rovlib.step_metrics`.

    Returns
    -------
    BatchResponse

    Raises
    ------
    TypeError
        If `plants` or `controllers` is not a sequence of vehicles or of `Controller` / `OpenLoop`.
    ValueError
        If the sequences differ in length or are empty, `t_final`, `dt` or `output_dt` is not > 0 or not on the
        grid, `band` is not in (0, 1), `hold` is negative, `disturbance` has the wrong shape or is not finite, a
        reference break is off the grid, the stored samples would exceed `MAX_STORED_SAMPLES`, the step size is
        zero, or a run diverges.

    See Also
    --------
    rovlib.simulate : one run, with sampling and noise as well.
    rovlib.step_metrics : the metric definitions reproduced here.

    Notes
    -----
    Every run starts at rest at the surface. The integrator is the classical fixed-step Runge-Kutta method on all
    runs at once, with numpy operations in place; the reference, its rate and acceleration are read at the stage
    times (the left limit at the end of a step, so a jump takes effect at its break). The metrics are updated at
    every `dt` sample with the definitions of `step_metrics` (which uses `control.step_info`): overshoot from the
    peak, rise time between the first samples at or beyond 10 % and 90 % of the step, saturated fraction as the
    share of samples whose command exceeds the limit. The settling band is also checked half-way through every
    step, at the depth given by cubic Hermite interpolation of z and z' at its ends, so with the default `dt` the
    band is watched on the same 0.05 s grid as `rovlib.simulate` uses; the settling time is then interpolated
    linearly between the last sample outside the band and the next one. `step_metrics` reports that next sample
    itself, so it is later than the batch's value by less than 0.05 s.

    The default `dt` of 0.1 s is twice that of `rovlib.simulate`: on the book's designs both agree within
    micrometres in depth, and the batch runs twice as fast. The tests compare sampled runs, saturated and
    mismatched ones included, with `rovlib.simulate` and with `scipy.integrate.solve_ivp`.

    Examples
    --------
    >>> import rovlib as rl
    >>> plants = [rl.SIRI, rl.Vehicle("heavy", 1.2 * rl.SIRI.mass, rl.SIRI.drag, rl.SIRI.thrust_max, 0.5)]
    >>> controllers = [rl.Controller(rl.SIRI, 0.1)] * 2
    >>> batch = rl.simulate_batch(plants, controllers, rl.step(8.0), 200.0)
    >>> batch.z.shape
    (2, 2001)
    >>> [round(float(t), 1) for t in batch.metrics().settling_time]
    [58.3, 53.0]
    """
    plants = _sequence("plants", plants, Vehicle)
    laws = _laws(controllers)
    if len(plants) != len(laws):
        raise ValueError(f"plants and controllers must have equal lengths; got {len(plants)} and {len(laws)}")
    n_runs = len(plants)
    t_final = positive("t_final", t_final, "s")
    dt = positive("dt", dt, "s")
    output_dt = dt if output_dt is None else positive("output_dt", output_dt, "s")
    band = positive("band", band, "fraction of the step")
    if band >= 1:
        raise ValueError(f"band must be in (0, 1), a fraction of the step size; got {band!r}")
    hold = nonnegative("hold", hold, "s")
    if not isinstance(reference, Reference):
        reference = step(float(reference))
    n_steps = _grid_count("t_final", t_final, dt)
    stride = _grid_count("output_dt", output_dt, dt)
    if n_steps % stride:
        raise ValueError(f"output_dt must divide t_final = {t_final!r} s; got {output_dt!r}")
    n_out = n_steps // stride + 1
    if n_runs * n_out > MAX_STORED_SAMPLES:
        raise ValueError(f"n_runs * n_t = {n_runs} * {n_out} exceeds MAX_STORED_SAMPLES = {MAX_STORED_SAMPLES}; "
                         f"pass a coarser output_dt (a multiple of dt; the metrics stay on the dt grid) or fewer "
                         f"runs")
    breaks = [b for b in _breaks(reference) if 0.0 < b < t_final]
    for b in breaks:
        _grid_count("a reference break time", b, dt)
    if disturbance is None:
        force = np.zeros(n_runs)
    else:
        try:
            force = np.broadcast_to(np.asarray(disturbance, dtype=float), (n_runs,)).copy()
        except (TypeError, ValueError):
            raise ValueError(f"disturbance must be a force [N] or one per run ({n_runs}); got "
                             f"{disturbance!r}") from None
        if not np.all(np.isfinite(force)):
            raise ValueError("disturbance must contain only finite forces [N]")
    target = float(reference(t_final))
    if target == 0:
        raise ValueError("reference: the step size (final reference depth minus the initial 0 m) must be nonzero")
    return _integrate(plants, laws, reference, n_steps, dt, stride, n_out, force, target, band, hold)


def _breaks(reference: Reference) -> tuple:
    breaks = getattr(reference, "breaks", None)
    return tuple(reference.times) if breaks is None else tuple(breaks)


def _column(laws, name: str) -> np.ndarray:
    return np.array([float(getattr(law, name)) for law in laws])


class _ReferenceStages:
    """Reference, rate and acceleration at stage times, with the left limit at the end of each step."""

    def __init__(self, reference: Reference) -> None:
        self.reference = reference
        self.rate = getattr(reference, "rate", None)
        self.acceleration = getattr(reference, "acceleration", None)

    def at(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r = np.asarray(self.reference(times), dtype=float)
        zero = np.zeros_like(r)
        rate = zero if self.rate is None else np.asarray(self.rate(times), dtype=float)
        acceleration = zero if self.acceleration is None else np.asarray(self.acceleration(times), dtype=float)
        return np.broadcast_to(r, times.shape), np.broadcast_to(rate, times.shape), \
            np.broadcast_to(acceleration, times.shape)


def _fastest_pole(mass, k_error, k_speed, k_integral, k_antiwindup) -> float:
    """Largest |eigenvalue| over the runs of the loop linearized at rest (plus the back-calculation rate)."""
    a = np.zeros((len(mass), 3, 3))
    a[:, 0, 1] = 1.0
    a[:, 1, 0] = -k_error / mass
    a[:, 1, 1] = -k_speed / mass
    a[:, 1, 2] = k_integral / mass
    a[:, 2, 0] = -1.0
    poles = np.abs(np.linalg.eigvals(a)).max(axis=1)
    return float(np.max(np.maximum(poles, k_antiwindup * np.maximum(k_integral, 0.0))))


def _integrate(plants, laws, reference, n_steps, dt, stride, n_out, force, target, band, hold) -> BatchResponse:
    n = len(plants)
    mass = np.array([p.mass for p in plants])
    drag = np.array([p.drag for p in plants])
    u_max = np.array([p.thrust_max for p in plants])
    speed_max = np.array([p.speed_max for p in plants])
    constant, c_hat, m_hat = (_column(laws, k) for k in ("constant", "c_hat", "m_hat"))
    k_e, k_w, k_i, k_aw = (_column(laws, k) for k in ("k_error", "k_speed", "k_integral", "k_antiwindup"))
    with_antiwindup = bool(np.any(k_aw != 0))
    substeps = max(1, math.ceil(dt * _fastest_pole(mass, k_e, k_w, k_i, k_aw) / _STABLE_STEP - 1e-12))
    h = dt / substeps
    # The loop runs in units of force per plant mass [m/s^2]: u / m is what the acceleration needs.
    inv_m = 1.0 / mass
    constant_m, c_hat_m, m_hat_m = constant * inv_m, c_hat * inv_m, m_hat * inv_m
    k_e_m, k_w_m, k_i_m, drag_m, force_m = k_e * inv_m, k_w * inv_m, k_i * inv_m, drag * inv_m, force * inv_m
    limit_m = u_max * inv_m
    k_aw_mass = k_aw * mass
    floor_m = -limit_m
    with_force = bool(np.any(force != 0))
    with_antiwindup = bool(np.any(k_aw != 0))
    stages = _ReferenceStages(reference)
    # Stage times of every integration step: start, middle, and the left limit of the end.
    starts = np.arange(n_steps * substeps) * h
    ends = np.nextafter(starts + h, -np.inf)
    r0, rd0, rdd0 = stages.at(starts)
    r1, rd1, rdd1 = stages.at(starts + 0.5 * h)
    r2, rd2, rdd2 = stages.at(ends)
    grid = np.arange(n_steps + 1) * dt
    r_end, rd_end, rdd_end = stages.at(grid[-1:])

    # Work arrays, reused in place.
    z, w, integral = np.zeros(n), np.zeros(n), np.zeros(n)
    zs, ws, i_s = np.empty(n), np.empty(n), np.empty(n)
    ww, tmp, u, u_cmd, offset = (np.empty(n) for _ in range(5))
    acc = [np.empty(n) for _ in range(4)]
    d_int = [np.empty(n) for _ in range(4)]
    z_out, w_out, u_out = np.empty((n, n_out)), np.empty((n, n_out)), np.empty((n, n_out))
    cache = {}

    def reference_offset(r, r_dot, r_ddot) -> np.ndarray:
        """The state-independent part of u_cmd / m: (constant + m_hat r'' + k_speed r' + k_error r) / m."""
        key = (float(r), float(r_dot), float(r_ddot))
        value = cache.get(key)
        if value is None:
            value = constant_m + m_hat_m * key[2] + k_w_m * key[1] + k_e_m * key[0]
            if len(cache) < 64:
                cache[key] = value
        return value

    def rhs(z_, w_, i_, r, r_dot, r_ddot, a_out, di_out) -> None:
        """Acceleration and integrator rate; leaves u / m and u_cmd / m of this state in `u`, `u_cmd`."""
        np.abs(w_, out=ww)
        np.multiply(ww, w_, out=ww)
        np.multiply(c_hat_m, ww, out=u_cmd)
        np.add(u_cmd, reference_offset(r, r_dot, r_ddot), out=u_cmd)
        np.multiply(k_e_m, z_, out=tmp)
        np.subtract(u_cmd, tmp, out=u_cmd)
        np.multiply(k_w_m, w_, out=tmp)
        np.subtract(u_cmd, tmp, out=u_cmd)
        np.multiply(k_i_m, i_, out=tmp)
        np.add(u_cmd, tmp, out=u_cmd)
        np.minimum(u_cmd, limit_m, out=u)
        np.maximum(u, floor_m, out=u)
        np.multiply(drag_m, ww, out=tmp)
        np.subtract(u, tmp, out=a_out)
        if with_force:
            np.subtract(a_out, force_m, out=a_out)
        np.subtract(r, z_, out=di_out)
        if with_antiwindup:
            np.subtract(u, u_cmd, out=tmp)
            np.multiply(tmp, k_aw_mass, out=tmp)
            np.add(di_out, tmp, out=di_out)

    # Streaming step metrics (the definitions of step_metrics / control.step_info on the dt grid; the settling band
    # also at the middle of every step).
    sign = 1.0 if target > 0 else -1.0
    size = abs(target)
    peak_depth = np.full(n, -np.inf)
    peak_speed, peak_thrust = np.zeros(n), np.zeros(n)
    below_10, below_90 = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
    saturated = np.zeros(n, dtype=np.int64)
    last_outside = np.full(n, -1, dtype=np.int64)
    deviation, outside_deviation, after_deviation = np.empty(n), np.zeros(n), np.zeros(n)
    outside, was_outside = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    flag = np.empty(n, dtype=bool)
    threshold = band * size

    def band_sample(depth: np.ndarray, index: int) -> None:
        """Settling band bookkeeping for one sample of the half-step grid (index in units of dt / 2)."""
        nonlocal outside, was_outside
        np.subtract(depth, target, out=deviation)
        np.abs(deviation, out=deviation)
        outside, was_outside = was_outside, outside
        np.greater_equal(deviation, threshold, out=outside)
        np.copyto(last_outside, index, where=outside)
        np.copyto(outside_deviation, deviation, where=outside)
        np.copyto(after_deviation, deviation, where=was_outside)

    def measure_middle() -> None:
        """The depth half-way through the step just taken, by cubic Hermite interpolation (z' = w at both ends)."""
        np.add(z_start, z, out=middle)
        np.multiply(middle, 0.5, out=middle)
        np.subtract(w_start, w, out=tmp)
        np.multiply(tmp, dt / 8.0, out=tmp)
        np.add(middle, tmp, out=middle)

    def measure(k: int) -> None:
        """Update the metrics with sample k: z, w and this state's u / m, u_cmd / m."""
        np.multiply(z, sign, out=tmp)
        np.maximum(peak_depth, tmp, out=peak_depth)
        np.less(peak_depth, 0.1 * size, out=flag)
        np.add(below_10, flag, out=below_10)
        np.less(peak_depth, 0.9 * size, out=flag)
        np.add(below_90, flag, out=below_90)
        band_sample(z, 2 * k)
        np.abs(w, out=tmp)
        np.maximum(peak_speed, tmp, out=peak_speed)
        np.abs(u, out=tmp)
        np.maximum(peak_thrust, tmp, out=peak_thrust)
        np.not_equal(u, u_cmd, out=flag)
        np.add(saturated, flag, out=saturated)
        if k % stride == 0:
            j = k // stride
            z_out[:, j], w_out[:, j], u_out[:, j] = z, w, u * mass

    half, sixth = 0.5 * h, h / 6.0
    step_index = 0
    z_start, w_start, middle = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n_steps):
        np.copyto(z_start, z)
        np.copyto(w_start, w)
        for s in range(substeps):
            rhs(z, w, integral, r0[step_index], rd0[step_index], rdd0[step_index], acc[0], d_int[0])
            if s == 0:
                measure(k)  # sample k: its state and the command at its own (right-continuous) reference
            for j, (factor, r, rd, rdd) in enumerate(((half, r1, rd1, rdd1), (half, r1, rd1, rdd1),
                                                      (h, r2, rd2, rdd2)), start=1):
                np.multiply(w if j == 1 else ws, factor, out=zs)
                np.add(zs, z, out=zs)
                np.multiply(acc[j - 1], factor, out=ws)
                np.add(ws, w, out=ws)
                np.multiply(d_int[j - 1], factor, out=i_s)
                np.add(i_s, integral, out=i_s)
                rhs(zs, ws, i_s, r[step_index], rd[step_index], rdd[step_index], acc[j], d_int[j])
            _combine(z, w, integral, acc, d_int, ws, h, sixth, tmp, offset)
            step_index += 1
        measure_middle()
        band_sample(middle, 2 * k + 1)
    rhs(z, w, integral, r_end[0], rd_end[0], rdd_end[0], acc[0], d_int[0])
    measure(n_steps)
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(w))):
        bad = int(np.flatnonzero(~(np.isfinite(z) & np.isfinite(w)))[0])
        raise ValueError(f"run {bad} produced non-finite values; check its disturbance and controller gains")
    crossing = (outside_deviation - threshold) / np.where(outside_deviation > after_deviation,
                                                          outside_deviation - after_deviation, np.inf)
    return _response(grid, stride, z_out, w_out, u_out, dt, h, target, z, sign, size, band, peak_depth,
                     peak_speed, peak_thrust * mass, below_10, below_90, saturated, last_outside,
                     np.clip(crossing, 0.0, 1.0), speed_max, u_max, hold)


def _combine(z, w, integral, acc, d_int, w_stage4, h, sixth, tmp, offset) -> None:
    """RK4 update. z uses z' = w: ``z += h w + h/6 (h/2 a1 ... )`` written with the stage speeds."""
    # k_z of stages: w, w2, w3, w4 (w_stage4 holds w4 = w + h a3); k_w: acc; k_I: d_int.
    # z_{n+1} = z + h w + h^2/6 (a1 + a2 + a3)
    np.add(acc[0], acc[1], out=tmp)
    np.add(tmp, acc[2], out=tmp)
    np.multiply(tmp, h * sixth, out=tmp)
    np.multiply(w, h, out=offset)
    np.add(offset, tmp, out=offset)
    np.add(z, offset, out=z)
    _rk4_sum(w, acc, sixth, tmp)
    _rk4_sum(integral, d_int, sixth, tmp)


def _rk4_sum(y, slopes, sixth, tmp) -> None:
    """In place ``y += h/6 (k1 + 2 k2 + 2 k3 + k4)`` for the four stage slopes; `sixth` is h/6, `tmp` scratch."""
    np.add(slopes[1], slopes[2], out=tmp)
    np.multiply(tmp, 2.0, out=tmp)
    np.add(tmp, slopes[0], out=tmp)
    np.add(tmp, slopes[3], out=tmp)
    np.multiply(tmp, sixth, out=tmp)
    np.add(y, tmp, out=y)


def _response(grid, stride, z_out, w_out, u_out, dt, h, target, z_final, sign, size, band, peak_depth,
              peak_speed, peak_thrust, below_10, below_90, saturated, last_outside, crossing, speed_max, u_max,
              hold):
    n_t = len(grid)
    peak = peak_depth - size
    overshoot = np.where(peak > 0, 100.0 * peak / size, 0.0)
    reached = below_90 < n_t
    rise = np.where(reached, (np.minimum(below_90, n_t - 1) - np.minimum(below_10, n_t - 1)) * dt, np.nan)
    # On the half-step grid: the last sample outside the band, plus the linearly interpolated way to its edge.
    settling = np.where(last_outside >= 0, (last_outside + crossing) * dt / 2, 0.0)
    settling = np.where(reached & _settled(settling, grid[-1], hold), settling, np.nan)
    overshoot = np.where(reached, overshoot, 0.0)
    metrics = BatchMetrics(
        overshoot_pct=overshoot, settling_time=settling, rise_time=rise, steady_state_error=target - z_final,
        peak_speed=peak_speed, speed_limit_exceeded=peak_speed > speed_max, peak_thrust=peak_thrust,
        saturated_fraction=saturated / n_t, speed_max=speed_max, thrust_max=u_max, band=band,
        step_size=sign * size, hold=hold)
    return BatchResponse(t=grid[::stride], z=z_out, w=w_out, u=u_out, dt=dt, step=h, _metrics=metrics)
