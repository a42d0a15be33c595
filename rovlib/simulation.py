"""Closed-loop simulation of the ROV heave model under a depth controller.

The plant is the paper's Eq. 2 with neutral buoyancy (g = 0)::

    m z'' + c z'|z'| + d(t) = u,    u = clip(u_cmd, -thrust_max, thrust_max)

with depth z positive downwards, starting at rest at z = 0. By default the controller is continuous, as in the
paper; with ``sample_time`` it is digital, with a zero-order hold and optional Gaussian noise on the depth it measures.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np
from scipy.integrate import ODEintWarning, odeint

from . import _validate
from ._validate import nonnegative, number, positive
from .laws import Controller, OpenLoop
from .references import Reference, Staircase, step
from .vehicles import get_vehicle

if TYPE_CHECKING:
    from .vehicles import Vehicle

__all__ = ["Response", "simulate", "MIN_SAMPLES", "MAX_SAMPLES"]


@dataclass(frozen=True)
class Response:
    """A simulated closed-loop response, sampled on a time grid.

    Attributes
    ----------
    t : ndarray
        Time [s].
    z, w : ndarray
        Depth [m] (positive downwards) and vertical speed z' [m/s].
    u, u_cmd : ndarray
        Applied (saturated) thrust and the controller's command before saturation [N].
    r : ndarray
        Reference depth [m].
    z_measured : ndarray
        Depth the controller measured [m]: `z` plus noise (equal to `z` in continuous time).
    integral : ndarray
        Controller integral state, int(r - z) dt [m s].
    vehicle : Vehicle
        The simulated plant, for its limits.
    sample_time : float or None
        Controller sample time [s], or None for continuous time.
    reference : Reference or None
        The reference simulated (its `final_depth` is the default target of `rovlib.step_metrics`); None for a
        response built by hand.
    acceleration_after, acceleration_before : ndarray or None
        z'' just after and just before each sample [m/s^2] (right and left limits; they differ where the
        reference or the thrust jumps), from which `rovlib.step_metrics` finds the speed's peaks between samples;
        None for a response built by hand (the peak speed is then read at the samples).

    Raises
    ------
    ValueError
        If the arrays do not all have the length of `t`, hold fewer than 2 samples or a non-finite value, or `t`
        is not strictly increasing; each message names the field.
    TypeError
        If `vehicle` is not a `Vehicle`.
    """

    t: np.ndarray
    z: np.ndarray
    w: np.ndarray
    u: np.ndarray
    u_cmd: np.ndarray
    r: np.ndarray
    z_measured: np.ndarray
    integral: np.ndarray
    vehicle: Vehicle
    sample_time: float | None = None
    reference: Reference | None = None
    acceleration_after: np.ndarray | None = None
    acceleration_before: np.ndarray | None = None

    def __post_init__(self) -> None:
        from .vehicles import Vehicle

        if not isinstance(self.vehicle, Vehicle):
            raise TypeError(f"vehicle must be a Vehicle; got {type(self.vehicle).__name__}")
        names = ["t", "z", "w", "u", "u_cmd", "r", "z_measured", "integral", "acceleration_after",
                 "acceleration_before"]
        for name in names:
            value = getattr(self, name)
            if value is None and name.startswith("acceleration"):
                continue
            array = _validate.finite_array(name, value, ravel=False)
            if array.ndim != 1 or len(array) != len(np.ravel(self.t)) or len(array) < 2:
                raise ValueError(f"{name} must be a 1-D array of at least 2 samples, one per time of t "
                                 f"({np.size(self.t)}); got shape {array.shape}")
            object.__setattr__(self, name, array)
        if not np.all(np.diff(self.t) > 0):
            raise ValueError("t must be strictly increasing [s]")


class _ConstantForce:
    """A constant disturbance; the right-hand side reads `constant` instead of calling it."""

    def __init__(self, value: float) -> None:
        self.constant = value

    def __call__(self, t: float) -> float:
        return self.constant


class _CheckedForce:
    """A user's disturbance callable whose every value is checked to be one finite real number [N]."""

    constant = None

    def __init__(self, function: Callable[[float], float]) -> None:
        self.function = function

    def __call__(self, t: float) -> float:
        value = self.function(t)
        if isinstance(value, float) and math.isfinite(value):
            return value
        if not _validate._is_real_scalar(value):
            raise TypeError(f"disturbance(t) must return one real number [N]; at t = {t:g} s it returned "
                            f"{value!r} ({type(value).__name__})")
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"disturbance(t) must return a finite force [N]; at t = {t:g} s it returned {value!r}")
        return value


def _disturbance_function(disturbance):
    if callable(disturbance):
        force = _CheckedForce(disturbance)
        force(0.0)  # fail before any work if the callable returns an array, a string or a complex
        return force
    return _ConstantForce(number("disturbance", disturbance, "N"))


def _time_scale(plant: Vehicle, controller: Controller | OpenLoop) -> tuple[float, str]:
    """The loop's time constant the output grid must resolve [s], and what it is, for error messages."""
    if isinstance(controller, Controller):
        return 1.0 / controller.lam, "1/lam"
    return plant.mass / math.sqrt(plant.drag * plant.thrust_max), "the plant's speed time constant m/sqrt(c u_max)"


MIN_SAMPLES = 20
"""Fewest samples of a run: `dt` and `sample_time` must be at most ``t_final / MIN_SAMPLES``."""

MAX_SAMPLES = 200_000
"""Most samples of a digital (sampled) run: ``t_final / sample_time`` must not exceed it."""


def simulate(plant: Vehicle | str, controller: Controller | OpenLoop, reference: Reference | float,
             t_final: float, *, sample_time: float | None = None, noise_std: float = 0.0, seed: int | None = None,
             disturbance: float | Callable[[float], float] = 0.0, dt: float = 0.05,
             rtol: float = 1e-10, atol: float = 1e-10) -> Response:
    """Simulate the heave plant under a controller.

    Parameters
    ----------
    plant : Vehicle or str
        The plant (its true mass, drag and thrust limit). The controller's `model` may differ (model mismatch).
    controller : Controller or OpenLoop
        The control law; the simulator reads its `law`.
    reference : Reference or float
        Depth reference; a number is a step to that depth at t = 0 [m]. A smooth `rovlib.trajectory` is fed
        forward (its rate and acceleration enter the law).
    t_final : float
        Length of the run, > 0 [s].
    sample_time : float, optional
        If given, the controller is digital: it samples the state every `sample_time` [s], holds its thrust in
        between, and integrates with forward Euler. At most ``t_final / 20`` and at most the loop's time constant
        (``1/lam``), and ``t_final / sample_time`` at most 200 000. The samples ``k sample_time <= t_final`` are
        the output grid (the run does not go past `t_final`). Default None: continuous time.
    noise_std : float, optional
        Standard deviation of Gaussian noise on the measured depth [m], >= 0; needs `sample_time`.
    seed : int, optional
        Seed of the noise generator, an integer >= 0 (or None).
    disturbance : float or callable, optional
        Disturbance force d [N] in ``m z'' + c z'|z'| + d = u``: a constant or a function of t [s] returning one
        real number.
    dt : float, optional
        Output grid spacing in continuous time [s]; default 0.05. At most ``t_final / 20`` and ``1/(4 lam)`` so
        that the metrics read on the grid resolve the response, and ``t_final / dt`` at most 2 000 000. Ignored
        with `sample_time`, whose samples are the grid.
    rtol, atol : float, optional
        Integrator tolerances (LSODA via `scipy.integrate.odeint`), in [1e-13, 1e-3] (`atol` in [m], [m/s],
        [m s]). Each jump of the reference must be at least ``1e4 atol``.

    Returns
    -------
    Response

    Raises
    ------
    ValueError
        If a number is out of its range above (with what to change), noise is asked for without a sample time,
        or the integration fails.
    TypeError
        If `plant`, `controller`, `reference`, `seed` or `disturbance` has the wrong type, or a number is not a
        real number.

    Notes
    -----
    The integration restarts at every break of the reference (`Reference.breaks`), so the solver never steps
    across a discontinuity. For a step or a staircase the right-hand side holds r constant between breaks; for a
    smooth reference it evaluates r, r' and r'' at each time. With `sample_time` and a constant disturbance, each
    hold interval is advanced exactly: under constant thrust the heave equation has closed-form ``tanh``, ``coth``
    and ``tan`` solutions; a time-varying disturbance uses odeint. In continuous time with an exact model and no
    saturation, the depth error is exactly critically damped; the tests compare the result with the analytic
    response and with a tight `scipy.integrate.solve_ivp` reference.
    """
    plant = get_vehicle(plant, "plant")
    if not isinstance(controller, (Controller, OpenLoop)):
        raise TypeError(f"controller must be a Controller or an OpenLoop; got {type(controller).__name__}")
    if isinstance(reference, Reference):
        pass
    elif _validate._is_real_scalar(reference):
        reference = step(number("reference", reference, "m"))
    else:
        raise TypeError(f"reference must be a Reference (rl.step, rl.staircase, rl.trajectory) or a depth [m]; "
                        f"got {reference!r}")
    t_final = positive("t_final", t_final, "s")
    dt = positive("dt", dt, "s")
    noise_std = nonnegative("noise_std", noise_std, "m")
    seed = _validate.seed("seed", seed)
    rtol = number("rtol", rtol, low=1e-13, high=1e-3)
    atol = number("atol", atol, low=1e-13, high=1e-3)
    scale, scale_name = _time_scale(plant, controller)
    if sample_time is not None:
        sample_time = positive("sample_time", sample_time, "s")
        limit = min(t_final / MIN_SAMPLES, scale)
        if sample_time > limit:
            raise ValueError(f"sample_time must be <= min(t_final/{MIN_SAMPLES}, {scale_name}) = {limit:.4g} s "
                             f"so that the samples resolve the response; got {sample_time!r}")
        _validate.grid_size("sample_time", t_final / sample_time, "raise sample_time or shorten t_final",
                            MAX_SAMPLES)
    else:
        limit = min(t_final / MIN_SAMPLES, scale / 4)
        if dt > limit:
            raise ValueError(f"dt must be <= min(t_final/{MIN_SAMPLES}, {scale_name}/4) = {limit:.4g} s so that "
                             f"the output grid resolves the response; got {dt!r}")
        _validate.grid_size("dt", t_final / dt, "raise dt or shorten t_final")
    if noise_std > 0 and sample_time is None:
        raise ValueError("noise_std > 0 needs a sample_time > 0 [s]: measurement noise is sampled by a digital "
                         "controller")
    _check_resolution(reference, atol)
    force = _disturbance_function(disturbance)
    law = controller.law
    with warnings.catch_warnings():
        warnings.simplefilter("error", ODEintWarning)
        try:
            if sample_time is None:
                response = _continuous(plant, law, reference, t_final, dt, force, rtol, atol)
            else:
                response = _sampled(plant, law, reference, t_final, sample_time, noise_std, seed, force, rtol,
                                    atol)
        except ODEintWarning as err:
            raise ValueError(f"the integration failed ({err}); the loop is probably unstable or its gains too "
                             f"large for rtol = {rtol:g}, atol = {atol:g}: check the controller gains and the "
                             f"disturbance") from None
    return response


def _check_resolution(reference: Reference, atol: float) -> None:
    """Refuse reference changes the integrator cannot resolve at `atol`."""
    if isinstance(reference, Staircase):
        jumps = np.abs(np.diff(np.concatenate(([0.0], reference.depths))))
        jumps = jumps[jumps > 0]
    else:
        jumps = np.array([abs(reference.final_depth)]) if reference.final_depth != 0 else np.zeros(0)
    if jumps.size and jumps.min() < 1e4 * atol:
        raise ValueError(f"reference: a depth change of {jumps.min():.3g} m is below 1e4 * atol = {1e4 * atol:.3g} m, "
                         f"which the integrator cannot resolve; use a larger step or a smaller atol (>= 1e-13)")


def _grid(t_final: float, dt: float) -> np.ndarray:
    n = int(round(t_final / dt))
    if abs(n * dt - t_final) < 1e-9 * t_final:
        return np.linspace(0.0, t_final, n + 1)
    return np.append(np.arange(0.0, t_final, dt), t_final)


def _continuous(plant, law, reference, t_final, dt, force, rtol, atol) -> Response:
    m, c, umax = plant.mass, plant.drag, plant.thrust_max
    k_aw = law.k_antiwindup
    thrust = law.thrust_command
    constant_force = force.constant

    def rhs_staircase(y, t, r):
        z, w, integral = y.tolist()
        u_cmd = thrust(z, w, integral, r)
        u = umax if u_cmd > umax else (-umax if u_cmd < -umax else u_cmd)
        d = constant_force if constant_force is not None else force(t)
        return (w, (u - c * w * (w if w >= 0.0 else -w) - d) / m, (r - z) + k_aw * (u - u_cmd))

    position, rate, acceleration = reference, reference.rate, reference.acceleration

    def rhs_smooth(y, t, _):
        z, w, integral = y.tolist()
        r = float(position(t))
        u_cmd = thrust(z, w, integral, r, float(rate(t)), float(acceleration(t)))
        u = umax if u_cmd > umax else (-umax if u_cmd < -umax else u_cmd)
        d = constant_force if constant_force is not None else force(t)
        return (w, (u - c * w * (w if w >= 0.0 else -w) - d) / m, (r - z) + k_aw * (u - u_cmd))

    staircase_reference = isinstance(reference, Staircase)
    rhs = rhs_staircase if staircase_reference else rhs_smooth
    grid = _grid(t_final, dt)
    edges = [0.0, *(t for t in reference.breaks if 0.0 < t < t_final), t_final]
    states = np.empty((len(grid), 3))
    state = np.zeros(3)
    for start, stop in zip(edges[:-1], edges[1:]):
        mask = (grid >= start) & ((grid < stop) | (stop == t_final))
        times = np.unique(np.concatenate(([start], grid[mask], [stop])))
        level = float(reference(start)) if staircase_reference else 0.0
        path = odeint(rhs, state, times, args=(level,), rtol=rtol, atol=atol, mxstep=50000, tcrit=[stop])
        states[mask] = path[np.searchsorted(times, grid[mask])]
        state = path[-1]
    z, w, integral = states.T
    r, r_dot, r_ddot = reference(grid), reference.rate(grid), reference.acceleration(grid)
    u_cmd = thrust(z, w, integral, r, r_dot, r_ddot)
    return _response(grid, z, w, u_cmd, r, z, integral, plant, None, reference)


def _log_cosh_ratio(x1: float, x0: float) -> float:
    """``log(cosh(x1) / cosh(x0))`` for ``x1 >= x0 >= 0``, without overflow."""
    return x1 - x0 + math.log1p(math.exp(-2.0 * x1)) - math.log1p(math.exp(-2.0 * x0))


def _log_sinh_ratio(x1: float, x0: float) -> float:
    """``log(sinh(x1) / sinh(x0))`` for ``x1 >= x0 > 0``, without overflow and to full precision for tiny x0."""
    return x1 - x0 + math.log(math.expm1(-2.0 * x1) / math.expm1(-2.0 * x0))


def _heave_step(w0: float, force: float, mass: float, drag: float, h: float) -> tuple[float, float]:
    """Exact solution of ``m w' = F - c w|w|`` over a hold interval of length h with F constant.

    Returns the depth change and the final speed. With F > 0, ``v = sqrt(F/c)`` and ``a = c v/m``: moving up
    (w < 0) the speed follows ``-v cot(psi + a t)``, ``psi = atan(v/|w0|)``, until it reaches 0; moving down it
    follows ``v tanh(atanh(w0/v) + a t)`` below v and ``v coth(atanh(v/w0) + a t)`` above it. F < 0 mirrors
    F > 0. Every angle is formed from the ratio of the smaller speed to the larger, so a force far below the drag
    ``c w0^2`` (a tiny v) loses no digits and the result tends to the free coast F = 0.
    """
    if force < 0.0:
        dz, w = _heave_step(-w0, -force, mass, drag, h)
        return -dz, -w
    if force == 0.0:
        if w0 == 0.0:
            return 0.0, 0.0
        k = drag * abs(w0) / mass
        return math.copysign(mass / drag * math.log1p(k * h), w0), w0 / (1.0 + k * h)
    v = math.sqrt(force / drag)
    a = drag * v / mass
    scale = mass / drag
    dz = 0.0
    if w0 < 0.0:
        to_stop = math.atan2(-w0, v)
        psi = math.atan2(v, -w0)
        if a * h <= to_stop:
            left = to_stop - a * h
            w = -v * math.tan(left) if left < 0.25 * math.pi else -v / math.tan(psi + a * h)
            return scale * math.log(math.sin(psi) / math.sin(psi + a * h)), w
        dz, h, w0 = scale * math.log(math.sin(psi)), h - to_stop / a, 0.0
    if w0 < v:
        phi = math.atanh(w0 / v)
        return dz + scale * _log_cosh_ratio(phi + a * h, phi), v * math.tanh(phi + a * h)
    if w0 > v:
        phi = math.atanh(v / w0)
        return dz + scale * _log_sinh_ratio(phi + a * h, phi), v / math.tanh(phi + a * h)
    return dz + v * h, v


def _sampled(plant, law, reference, t_final, sample_time, noise_std, seed, force, rtol, atol) -> Response:
    m, c, umax = plant.mass, plant.drag, plant.thrust_max
    constant_force = force.constant
    thrust, k_aw = law.thrust_command, law.k_antiwindup

    def plant_rhs(y, t, u):
        w = y[1].item()
        return (w, (u - c * w * (w if w >= 0.0 else -w) - force(t)) / m)

    grid = sample_time * np.arange(int(math.floor(t_final / sample_time * (1.0 + 1e-12))) + 1)
    noise = np.random.default_rng(seed).normal(0.0, noise_std, len(grid)) if noise_std > 0 else np.zeros(len(grid))
    measured = np.zeros(len(grid))
    r, r_dot, r_ddot = (np.asarray(x, dtype=float).tolist() for x in
                        (reference(grid), reference.rate(grid), reference.acceleration(grid)))
    z, w, integral, u_cmd = (np.zeros(len(grid)) for _ in range(4))
    z_k, w_k, integral_k = 0.0, 0.0, 0.0
    for k in range(len(grid)):
        z[k], w[k], integral[k] = z_k, w_k, integral_k
        measured_k = z_k + float(noise[k])
        measured[k] = measured_k
        command = thrust(measured_k, w_k, integral_k, r[k], r_dot[k], r_ddot[k])
        u_cmd[k] = command
        u = min(max(command, -umax), umax)
        if k + 1 == len(grid):
            break
        if constant_force is not None:
            dz, w_k = _heave_step(w_k, u - constant_force, m, c, sample_time)
            z_k += dz
        else:
            z_k, w_k = odeint(plant_rhs, [z_k, w_k], (grid[k], grid[k + 1]), args=(u,), rtol=rtol, atol=atol,
                              mxstep=50000)[-1].tolist()
        integral_k += sample_time * ((r[k] - measured_k) + k_aw * (u - command))
    return _response(grid, z, w, u_cmd, np.array(r), measured, integral, plant, sample_time, reference)


def _response(t, z, w, u_cmd, r, z_measured, integral, plant, sample_time, reference) -> Response:
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(w)) and np.all(np.isfinite(u_cmd))):
        raise ValueError("the simulation produced non-finite values; the loop is probably unstable: check the "
                         "controller gains and the disturbance")
    u = np.clip(u_cmd, -plant.thrust_max, plant.thrust_max)
    return Response(t=t, z=z, w=w, u=u, u_cmd=u_cmd, r=r, z_measured=z_measured, integral=integral,
                    vehicle=plant, sample_time=sample_time, reference=reference)
