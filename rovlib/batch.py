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
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, fields
from typing import Sequence

import numpy as np

from ._validate import DISTANCE_RANGE, FORCE_MAX, depth, finite_array, fraction, grid_size, number, positive
from .laws import Controller, OpenLoop
from .metrics import StepMetrics, _Measure
from .references import Reference, step
from .vehicles import Vehicle

__all__ = ["BatchMetrics", "BatchResponse", "simulate_batch", "MAX_STORED_SAMPLES", "MAX_BATCH_STEPS",
           "MAX_BATCH_WORK"]

MAX_STORED_SAMPLES = 20_000_000
"""Largest ``n_runs * n_t`` of the stored trajectories (each of z, w, u then takes at most 160 MB)."""

MAX_BATCH_STEPS = 20_000
"""Largest number of RK4 steps of a batch (``t_final / dt`` times the substeps per `dt`): each step costs about
0.1 ms of Python on top of its runs' arithmetic, so this bounds a batch to a few seconds."""

MAX_BATCH_WORK = 100_000_000
"""Largest number of run-steps of a batch (runs times RK4 steps; 10 000 runs of 3 000 steps are 3e7): about
3 s of arithmetic on one core."""

_STABLE_STEP = 0.5
"""Largest ``h |pole|`` of the linearized loop that the RK4 step is allowed; smaller steps are taken below it."""


@dataclass(frozen=True)
class BatchMetrics:
    """Step metrics of every run of a batch, as arrays of shape (n_runs,).

    The fields mean what they mean in `rovlib.metrics.StepMetrics`, measured by the same code; where a run has no
    value (not settled, 90 % never reached) the array holds NaN, as `StepMetrics` does. Index it (``metrics[i]``)
    for the `StepMetrics` of run ``i``.

    Attributes
    ----------
    overshoot_pct : ndarray
        Peak beyond the target, in percent of the step size.
    settling_time : ndarray
        Time from which on the depth stays inside the band [s]; NaN unless the depth has been inside the band
        for more than `hold` when the run ends.
    rise_time : ndarray
        Time from 10 % to 90 % of the step [s]; NaN if the depth never reaches 90 %.
    steady_state_error : ndarray
        Target minus the final depth [m].
    peak_speed : ndarray
        Largest ``|z'|`` of the continuous response [m/s].
    speed_limit_exceeded : ndarray of bool
        Whether `peak_speed` exceeds the plant's `speed_max`.
    peak_thrust : ndarray
        Largest applied ``|u|`` over the `dt` samples [N].
    saturated_fraction : ndarray
        Fraction of the run during which the command exceeds `thrust_max`, in [0, 1].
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
        """The `StepMetrics` of run `index` (NaN where a value is missing, as in the arrays)."""
        values = {}
        for name in (f.name for f in fields(StepMetrics)):
            value = getattr(self, name)
            values[name] = value[index].item() if isinstance(value, np.ndarray) else value
        return StepMetrics(**values)

    def violations(self, specification=None) -> list:
        """What each run breaks (``specification.violations`` of its `StepMetrics`).

        Parameters
        ----------
        specification : Specification, optional
            Default `rovlib.PAPER_SPECIFICATION`.

        Returns
        -------
        list of list of Violation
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
        Constant disturbance force d [N] in ``m z'' + c z'|z'| + d = u``: one number for all runs or one per run,
        each of size at most ``FORCE_MAX`` = 1e6 N. Default None: no disturbance.
    dt : float, optional
        Spacing of the grid on which the metrics are measured, > 0 [s]; default 0.1. The RK4 integration step is
        `dt`, or `dt` divided by the smallest whole number that keeps ``step * |pole|`` <= 0.5 for the fastest
        pole of every run's loop linearized at rest. A batch may take at most `MAX_BATCH_STEPS` (20 000)
        integration steps, and its runs at most `MAX_BATCH_WORK` (1e8) run-steps in all.
    output_dt : float, optional
        Spacing of the stored trajectories [s], a whole multiple of `dt`; default `dt`. A coarser spacing keeps
        large batches within `MAX_STORED_SAMPLES` without changing the metrics.
    band : float, optional
        Settling band as a fraction of the step, 0 < band < 1; default 0.02, as `rovlib.step_metrics`.
    hold : float, optional
        Settling hold, >= 0 and < `t_final` [s]: a run has settled only if its depth has been inside the band for
        more than `hold` when it ends; default 0, as `rovlib.step_metrics`.

    Returns
    -------
    BatchResponse

    Raises
    ------
    TypeError
        If `plants` or `controllers` is not a sequence of vehicles or of `Controller` / `OpenLoop`, or a number
        (`reference`, `t_final`, `dt`, `output_dt`, `band`, `hold`, `disturbance`) is a bool, a string or not real.
    ValueError
        If the sequences differ in length or are empty, `t_final`, `dt` or `output_dt` is not > 0 or not on the
        grid, `band` is not in (0, 1), `hold` is negative or not shorter than the run, `disturbance` has the wrong
        shape or is not finite, a reference break is off the grid, the integration would take more than
        `MAX_BATCH_STEPS` steps or `MAX_BATCH_WORK` run-steps, the stored samples would exceed
        `MAX_STORED_SAMPLES`, the step size is outside [1e-9, 1e5] m, or a run diverges.

    See Also
    --------
    rovlib.simulate : one run, with sampling and noise as well.
    rovlib.step_metrics : the metric definitions, and the code that measures here.

    Notes
    -----
    Every run starts at rest at the surface. The integrator is the classical fixed-step Runge-Kutta method on all
    runs at once, with numpy operations in place. The reference, its rate and acceleration are read at the stage
    times (the left limit at the end of a step, so a jump takes effect at its break). The metrics are measured
    with `rovlib.step_metrics`' code on the `dt` grid, fed in blocks of samples as the integration proceeds, with
    the accelerations the integrator evaluates at each sample (right limits, and left limits at the breaks), so
    that the peaks and the settling time are those of the continuous response: the depth and the speed between
    samples are cubic Hermite curves, and the times do not depend on `dt` beyond their fourth-order error.

    The default `dt` of 0.1 s is twice the output grid of `rovlib.simulate`: on the book's designs both agree
    within micrometres in depth, and the batch runs twice as fast. The tests compare sampled runs, saturated and
    mismatched ones included, with `rovlib.simulate` and with `scipy.integrate.solve_ivp`. Where the thrust enters
    or leaves saturation inside a step, z'' has a kink there and RK4 loses its order: a run that switches often
    drifts further (up to 2.7 mm from `rovlib.simulate` on Chapter 9's 10 000-run atlas, a light, low-drag plant
    in a limit cycle that switches 24 times); a smaller `dt` narrows it.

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
    band = fraction("band", band, "fraction of the step")
    hold = number("hold", hold, "s", low=0.0, high=t_final, high_open=True)
    if not isinstance(reference, Reference):
        reference = step(depth("reference", reference))
    grid_size("t_final / dt", t_final / dt, "raise dt or shorten t_final", MAX_BATCH_STEPS)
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
        values = finite_array("disturbance", disturbance, unit="N", ravel=True)
        if values.size not in (1, n_runs):
            raise ValueError(f"disturbance must be a force [N] or one per run ({n_runs}); got {values.size} values")
        if np.any(np.abs(values) > FORCE_MAX):
            raise ValueError(f"disturbance must be forces in [{-FORCE_MAX:g}, {FORCE_MAX:g}] [N]; got {disturbance!r}")
        force = np.broadcast_to(values, (n_runs,)).copy()
    target = float(reference(t_final))
    if not DISTANCE_RANGE[0] <= abs(target) <= DISTANCE_RANGE[1]:
        raise ValueError(f"reference: the step size (final reference depth minus the initial 0 m) must be of size "
                         f"[{DISTANCE_RANGE[0]:g}, {DISTANCE_RANGE[1]:g}] [m]; got {target!r}")
    mass = np.array([p.mass for p in plants])
    coefficients, law_index = _coefficients(laws)
    substeps = _substeps(mass, coefficients, law_index, dt, n_steps)
    if n_runs * n_steps * substeps > MAX_BATCH_WORK:
        raise ValueError(f"plants, controllers, t_final / dt: {n_runs} runs of {n_steps * substeps:,} RK4 steps are "
                         f"more than the limit of {MAX_BATCH_WORK:,} run-steps; run fewer plants or shorter runs")
    return _integrate(plants, mass, coefficients, reference, n_steps, substeps, dt, stride, n_out, force, target,
                      band, hold, {int(round(b / dt)) for b in breaks})


def _breaks(reference: Reference) -> tuple:
    breaks = getattr(reference, "breaks", None)
    return tuple(reference.times) if breaks is None else tuple(breaks)


_COEFFICIENTS = ("constant", "c_hat", "m_hat", "k_error", "k_speed", "k_integral", "k_antiwindup")


def _coefficients(laws) -> tuple[np.ndarray, np.ndarray]:
    """The laws' `LawCoefficients` as rows of `_COEFFICIENTS`, one column per run, and each run's law as an index
    into the distinct laws; a law shared by many runs is read once."""
    index, rows, which = {}, [], []
    for law in laws:
        k = index.get(id(law))
        if k is None:
            k = index[id(law)] = len(rows)
            rows.append(tuple(float(getattr(law, name)) for name in _COEFFICIENTS))
        which.append(k)
    which = np.array(which)
    return np.array(rows).T[:, which], which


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


def _fastest_poles(mass, k_error, k_speed, k_integral, k_antiwindup) -> np.ndarray:
    """|eigenvalue| of each run's loop linearized at rest, or its back-calculation rate if larger [1/s]."""
    a = np.zeros((len(mass), 3, 3))
    a[:, 0, 1] = 1.0
    a[:, 1, 0] = -k_error / mass
    a[:, 1, 1] = -k_speed / mass
    a[:, 1, 2] = k_integral / mass
    a[:, 2, 0] = -1.0
    poles = np.abs(np.linalg.eigvals(a)).max(axis=1)
    return np.maximum(poles, k_antiwindup * np.maximum(k_integral, 0.0))


def _substeps(mass, coefficients, law_index, dt: float, n_steps: int) -> int:
    """RK4 steps per `dt` that keep ``step |pole|`` <= `_STABLE_STEP` on every run, within `MAX_BATCH_STEPS`;
    `law_index` numbers the runs' laws (`_coefficients`)."""
    # runs with the same law and the same mass share a loop, and its poles
    masses, mass_index = np.unique(mass, return_inverse=True)
    _, first, which = np.unique(law_index * masses.size + mass_index, return_index=True, return_inverse=True)
    distinct = np.vstack([mass, coefficients[3:]])[:, first]   # mass, k_error, k_speed, k_integral, k_antiwindup
    poles = _fastest_poles(*distinct)[np.ravel(which)]
    fastest = int(np.argmax(poles))
    wanted = dt * float(poles[fastest]) / _STABLE_STEP
    if not wanted * n_steps <= MAX_BATCH_STEPS:
        raise ValueError(f"controllers[{fastest}]: its fastest pole, {float(poles[fastest]):.3g} 1/s, needs "
                         f"{wanted:.3g} RK4 steps per dt = {dt:g} s, {wanted * n_steps:.3g} in all, more than the "
                         f"limit of {MAX_BATCH_STEPS:,}; lower its gains (or its anti-windup gain) or shorten "
                         f"t_final")
    return max(1, math.ceil(wanted - 1e-12))


_BLOCK_SAMPLES = 300_000
"""Samples (runs x times) of each block of the `dt` grid handed to the metrics: enough that a block's Python work is
small against its arithmetic (10 000 runs: 30 samples each), few enough that its buffer stays under 10 MB."""


_CHUNK_RUNS = 2_000
"""Fewest runs of a chunk integrated by its own thread: below it the threads' Python work outweighs their
arithmetic."""

_THREADS = 1
"""Most threads of a batch. One: on this project's shared 2-core machine a second thread was never measured faster
(load averages 5 to 9, `bench/batch.py`, which also times two); numpy releases the GIL in its arithmetic, so on
idle cores more threads may help."""


def _workers() -> int:
    """Threads of a large batch: at most `_THREADS`, and at most the cores this process may run on."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(_THREADS, cores))


def _integrate(plants, mass, coefficients, reference, n_steps, substeps, dt, stride, n_out, force, target, band,
               hold, break_samples) -> BatchResponse:
    """Integrate and measure the runs, in chunks of at least `_CHUNK_RUNS` runs, one thread each, if `_workers`
    allows more than one (numpy releases the GIL in its arithmetic).

    A run's arithmetic does not depend on the chunk it is in: the results are those of one chunk of all runs."""
    n = len(plants)
    drag = np.array([p.drag for p in plants])
    u_max = np.array([p.thrust_max for p in plants])
    speed_max = np.array([p.speed_max for p in plants])
    h = dt / substeps
    stages = _ReferenceStages(reference)
    # Stage times of every integration step: start, middle, and the left limit of the end.
    starts = np.arange(n_steps * substeps) * h
    ends = np.nextafter(starts + h, -np.inf)
    grid = np.arange(n_steps + 1) * dt
    times = (stages.at(starts), stages.at(starts + 0.5 * h), stages.at(ends), stages.at(grid[-1:]))
    # the stored samples, time along the first axis while the chunks write them (rows, not scattered columns)
    z_out, w_out, u_out = np.empty((n_out, n)), np.empty((n_out, n)), np.empty((n_out, n))
    y_end = np.empty((2, n))
    threads = chunks = max(1, min(_workers(), n // _CHUNK_RUNS))
    # Samples per block of the measure, set by the whole batch: the saturated share sums each block's samples
    # first, so every chunk must cut the grid where one chunk would.
    block = max(1, min(n_steps, _BLOCK_SAMPLES // n - 1))
    edges = np.linspace(0, n, chunks + 1).round().astype(int).tolist()

    def run(first_run: int, last_run: int) -> dict:
        part = slice(first_run, last_run)
        return _integrate_chunk(mass[part], drag[part], u_max[part], speed_max[part], coefficients[:, part],
                                force[part], times, grid, n_steps, substeps, h, dt, stride, target, band, hold,
                                break_samples, block, z_out[:, part], w_out[:, part], u_out[:, part],
                                y_end[:, part])

    if threads == 1:
        parts = [run(0, n)]
    else:
        with ThreadPoolExecutor(threads) as pool:
            parts = list(pool.map(run, edges[:-1], edges[1:]))
    if not (np.all(np.isfinite(y_end[0])) and np.all(np.isfinite(y_end[1]))):
        bad = int(np.flatnonzero(~(np.isfinite(y_end[0]) & np.isfinite(y_end[1])))[0])
        raise ValueError(f"run {bad} produced non-finite values; check its disturbance and controller gains")
    values = {name: np.concatenate([part[name] for part in parts]) if isinstance(value, np.ndarray) else value
              for name, value in parts[0].items()}
    values.update(steady_state_error=target - y_end[0], step_size=target)
    metrics = BatchMetrics(**{name: values[name] for name in _METRIC_FIELDS})
    return BatchResponse(t=grid[::stride], z=z_out.T.copy(), w=w_out.T.copy(), u=u_out.T.copy(), dt=dt, step=h,
                         _metrics=metrics)


_Q, _Z, _I, _W, _E, _A, _U = range(7)
"""Rows of a stage array: w|w|, the state [z, I, w], the slopes of the state after it, [w, r - z (+ back-calculation),
z''], and u_cmd / m. The state and its slopes overlap in w, and the gains of u_cmd act on the first four rows, so that
each is one numpy call."""


def _integrate_chunk(mass, drag, u_max, speed_max, coefficients, force, times, grid, n_steps, substeps, h, dt,
                     stride, target, band, hold, break_samples, block, z_out, w_out, u_out, y_end) -> dict:
    """RK4 over the runs of one chunk, measured as it goes; fills the chunk's columns of the stored trajectories
    (time along their first axis) and its final depth and speed (`y_end`), and returns its metrics
    (`_Measure.finish`)."""
    n = len(mass)
    constant, c_hat, m_hat, k_e, k_w, k_i, k_aw = coefficients
    # The loop runs in units of force per plant mass [m/s^2]: u / m is what the acceleration needs.
    inv_m = 1.0 / mass
    constant_m, m_hat_m, k_e_m, k_w_m = constant * inv_m, m_hat * inv_m, k_e * inv_m, k_w * inv_m
    gains = np.stack([c_hat * inv_m, -k_e_m, k_i * inv_m, -k_w_m])   # u_cmd / m on [w|w|, z, I, w], less offset
    drag_m, force_m, limit_m = drag * inv_m, force * inv_m, u_max * inv_m
    floor_m, k_aw_mass = -limit_m, k_aw * mass
    with_force, with_antiwindup = bool(np.any(force != 0)), bool(np.any(k_aw != 0))
    # the reference at the stage times as Python floats: indexed once per stage, they need no numpy scalars
    (r0, rd0, rdd0), (r1, rd1, rdd1), (r2, rd2, rdd2), (r_end, rd_end, rdd_end) = (
        [np.asarray(x, dtype=float).tolist() for x in stage] for stage in times)

    products, tmp3 = np.empty((4, n)), np.empty((3, n))
    u, tmp = np.empty(n), np.empty(n)
    cache = {}

    def reference_offset(r, r_dot, r_ddot) -> np.ndarray:
        """The state-independent part of u_cmd / m: (constant + m_hat r'' + k_speed r' + k_error r) / m."""
        key = (r, r_dot, r_ddot)
        value = cache.get(key)
        if value is None:
            value = constant_m + m_hat_m * r_ddot + k_w_m * r_dot + k_e_m * r
            if len(cache) < 64:
                cache[key] = value
        return value

    def rhs(stage, r, r_dot, r_ddot) -> None:
        """Fill the rows of `stage` (a stage array, `_Q` .. `_U`) that follow from its state."""
        q, w, u_cmd, slope = stage[_Q], stage[_W], stage[_U], stage[_A]
        np.abs(w, out=q)
        np.multiply(q, w, out=q)
        np.multiply(gains, stage[_Q:_W + 1], out=products)
        np.add(products[1], products[3], out=u_cmd)
        np.add(u_cmd, products[2], out=u_cmd)
        np.add(u_cmd, products[0], out=u_cmd)
        np.add(u_cmd, reference_offset(r, r_dot, r_ddot), out=u_cmd)
        np.maximum(u_cmd, floor_m, out=u)   # np.clip with array bounds takes five times as long
        np.minimum(u, limit_m, out=u)
        np.multiply(drag_m, q, out=slope)
        np.subtract(u, slope, out=slope)
        if with_force:
            np.subtract(slope, force_m, out=slope)
        np.subtract(r, stage[_Z], out=stage[_E])
        if with_antiwindup:
            np.subtract(u, u_cmd, out=tmp)
            np.multiply(tmp, k_aw_mass, out=tmp)
            np.add(stage[_E], tmp, out=stage[_E])

    # Blocks of the dt grid for the metrics: each sample's stage array is a row of the buffer, the state of the next
    # sample written into the row after it.
    buffer = np.empty((block + 1, 7, n))
    buffer[0, _Z:_W + 1] = 0.0
    first_stage = np.empty((7, n))   # stage 1 of the substeps after the first
    stage2, stage3, stage4, at_break = (np.empty((7, n)) for _ in range(4))
    before = {}
    measure = _Measure(target, np.zeros(n), band, u_max, speed_max)
    state, slopes = slice(_Z, _W + 1), slice(_W, _A + 1)

    def flush(first: int, count: int) -> None:
        """Measure samples first .. first + count - 1 of the grid (buffer rows 0 .. count - 1)."""
        rows = buffer[:count]
        z, w, after = rows[:, _Z], rows[:, _W], rows[:, _A]
        commanded = rows[:, _U] * mass
        left = after
        inside = [k for k in before if first <= k < first + count]
        if inside:
            left = after.copy()
            for k in inside:
                left[k - first] = before.pop(k)
        measure.add(grid[first:first + count], z, w, None, commanded, after, left)   # u: the command clipped
        taken = np.arange(first + (-first) % stride, first + count, stride)
        z_out[taken // stride], w_out[taken // stride] = z[taken - first], w[taken - first]
        applied = np.minimum(commanded[taken - first], u_max)
        u_out[taken // stride] = np.maximum(applied, -u_max, out=applied)

    half, sixth = 0.5 * h, h / 6.0
    index, first, j = 0, 0, 0
    current = buffer[0]
    for k in range(n_steps):
        for s in range(substeps):
            # sample k at s = 0: its state, command and acceleration at its own (right-continuous) reference
            rhs(current, r0[index], rd0[index], rdd0[index])
            y = current[state]
            np.multiply(current[slopes], half, out=tmp3)
            np.add(y, tmp3, out=stage2[state])
            rhs(stage2, r1[index], rd1[index], rdd1[index])
            np.multiply(stage2[slopes], half, out=tmp3)
            np.add(y, tmp3, out=stage3[state])
            rhs(stage3, r1[index], rd1[index], rdd1[index])
            np.multiply(stage3[slopes], h, out=tmp3)
            np.add(y, tmp3, out=stage4[state])
            rhs(stage4, r2[index], rd2[index], rdd2[index])
            np.add(stage2[slopes], stage3[slopes], out=tmp3)
            np.multiply(tmp3, 2.0, out=tmp3)
            np.add(tmp3, current[slopes], out=tmp3)
            np.add(tmp3, stage4[slopes], out=tmp3)
            np.multiply(tmp3, sixth, out=tmp3)
            index += 1
            if s + 1 < substeps:
                np.add(y, tmp3, out=first_stage[state])
                current = first_stage
        if j == block:   # the buffer is full: measure it, and carry its last sample over as the next block's first
            flush(first, j + 1)
            buffer[0] = buffer[j]
            first, j = first + j, 0
        j += 1
        current = buffer[j]
        np.add(y, tmp3, out=current[state])
        if k + 1 in break_samples:
            at_break[state] = current[state]
            rhs(at_break, r2[index - 1], rd2[index - 1], rdd2[index - 1])   # the left limit at the break
            before[k + 1] = at_break[_A].copy()
    rhs(current, r_end[0], rd_end[0], rdd_end[0])
    flush(first, j + 1)
    y_end[0], y_end[1] = current[_Z], current[_W]
    if not (np.all(np.isfinite(y_end[0])) and np.all(np.isfinite(y_end[1]))):
        return None  # the caller names the run
    return measure.finish(float(grid[-1]), hold)


_METRIC_FIELDS = ("overshoot_pct", "settling_time", "rise_time", "steady_state_error", "peak_speed",
                  "speed_limit_exceeded", "peak_thrust", "saturated_fraction", "speed_max", "thrust_max", "band",
                  "step_size", "hold")
