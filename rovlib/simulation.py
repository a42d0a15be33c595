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
from typing import Callable

import numpy as np
from scipy.integrate import ODEintWarning, odeint

from ._validate import nonnegative, positive
from .laws import Controller, OpenLoop
from .references import Reference, step
from .vehicles import Vehicle, get_vehicle

__all__ = ["Response", "simulate"]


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


class _ConstantForce:
    """A constant disturbance; the right-hand side reads `constant` instead of calling it."""

    def __init__(self, value: float) -> None:
        self.constant = value

    def __call__(self, t: float) -> float:
        return self.constant


def _disturbance_function(disturbance) -> Callable[[float], float]:
    if callable(disturbance):
        return disturbance
    try:
        value = float(disturbance)
    except (TypeError, ValueError):
        value = math.nan
    if not math.isfinite(value):
        raise ValueError(f"disturbance must be a finite force [N] or a function of t; got {disturbance!r}")
    return _ConstantForce(value)


def simulate(vehicle: Vehicle | str, controller: Controller | OpenLoop, reference: Reference | float,
             t_final: float, *, sample_time: float | None = None, noise_std: float = 0.0, seed: int | None = None,
             disturbance: float | Callable[[float], float] = 0.0, dt: float = 0.05,
             rtol: float = 1e-10, atol: float = 1e-10) -> Response:
    """Simulate the heave plant under a controller.

    Parameters
    ----------
    vehicle : Vehicle or str
        The plant (its true mass, drag and thrust limit).
    controller : Controller or OpenLoop
        The control law.
    reference : Reference or float
        Depth reference; a number is a step to that depth at t = 0 [m].
    t_final : float
        Length of the run, > 0 [s].
    sample_time : float, optional
        If given (> 0 [s]), the controller is digital: it samples the state every `sample_time`, holds its thrust
        in between, and integrates with forward Euler. Default None: continuous time.
    noise_std : float, optional
        Standard deviation of Gaussian noise on the measured depth [m], >= 0; needs `sample_time`.
    seed : int, optional
        Seed of the noise generator.
    disturbance : float or callable, optional
        Disturbance force d [N] in ``m z'' + c z'|z'| + d = u``: a constant or a function of t [s].
    dt : float, optional
        Output grid spacing in continuous time, > 0 [s]; default 0.05. Ignored with `sample_time`, whose samples
        are the grid.
    rtol, atol : float, optional
        Integrator tolerances (LSODA via `scipy.integrate.odeint`).

    Returns
    -------
    Response

    Raises
    ------
    ValueError
        If `t_final`, `sample_time` or `dt` is not > 0, `noise_std` < 0, noise is asked for without a sample time,
        or the simulation fails to produce finite values.

    Notes
    -----
    The integration restarts at every jump of the reference, so the solver never steps across a discontinuity.
    With `sample_time` and a constant disturbance, each hold interval is advanced exactly: under constant thrust the
    heave equation has closed-form ``tanh``, ``coth`` and ``tan`` solutions; a time-varying disturbance uses odeint.
    In continuous time with an exact model and no saturation, the depth error is exactly critically damped; the
    tests compare the result with the analytic response and with a tight `scipy.integrate.solve_ivp` reference.
    """
    vehicle = get_vehicle(vehicle)
    t_final = positive("t_final", t_final, "s")
    dt = positive("dt", dt, "s")
    noise_std = nonnegative("noise_std", noise_std, "m")
    if sample_time is not None:
        sample_time = positive("sample_time", sample_time, "s")
    if noise_std > 0 and sample_time is None:
        raise ValueError("noise_std > 0 needs a sample_time > 0 [s]: measurement noise is sampled by a digital "
                         "controller")
    if not isinstance(reference, Reference):
        reference = step(float(reference))
    if not isinstance(controller, (Controller, OpenLoop)):
        raise ValueError(f"controller must be a Controller or an OpenLoop; got {type(controller).__name__}")
    law = _Law(vehicle, controller)
    force = _disturbance_function(disturbance)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ODEintWarning)
        try:
            if sample_time is None:
                return _continuous(vehicle, law, reference, t_final, dt, force, rtol, atol)
            return _sampled(vehicle, law, reference, t_final, sample_time, noise_std, seed, force, rtol, atol)
        except ODEintWarning as err:
            raise ValueError(f"the integration failed ({err}); check disturbance and the controller gains") from None


class _Law:
    """The controller reduced to floats, so that the right-hand side stays cheap."""

    def __init__(self, vehicle: Vehicle, controller: Controller | OpenLoop) -> None:
        self.thrust_max = vehicle.thrust_max
        self.thrust_command = controller.thrust_command
        if isinstance(controller, OpenLoop):
            self.constant, self.c_hat, self.k_e, self.k_w, self.ki, self.k_aw = controller.thrust, 0, 0, 0, 0, 0
            return
        kp, kd, ki = controller.gains
        flc_e, flc_w = controller.flc_gains
        self.constant = 0.0
        self.c_hat = controller.model.drag
        self.k_e = flc_e + kp
        self.k_w = flc_w + kd
        self.ki = ki
        self.k_aw = 1.0 / (ki * controller.tracking_time) if controller.anti_windup and ki > 0 else 0.0


def _continuous(vehicle, law, reference, t_final, dt, force, rtol, atol) -> Response:
    m, c, umax = vehicle.mass, vehicle.drag, law.thrust_max
    constant, c_hat, k_e, k_w, ki, k_aw = law.constant, law.c_hat, law.k_e, law.k_w, law.ki, law.k_aw

    constant_force = getattr(force, "constant", None)

    def rhs(y, t, r):
        z, w, integral = y.tolist()
        drag = w * (w if w >= 0.0 else -w)
        u_cmd = constant + c_hat * drag + k_e * (r - z) - k_w * w + ki * integral
        u = umax if u_cmd > umax else (-umax if u_cmd < -umax else u_cmd)
        d = constant_force if constant_force is not None else force(t)
        return (w, (u - c * drag - d) / m, (r - z) + k_aw * (u - u_cmd))

    n = int(round(t_final / dt))
    grid = np.linspace(0.0, t_final, n + 1) if abs(n * dt - t_final) < 1e-9 * t_final else \
        np.append(np.arange(0.0, t_final, dt), t_final)
    edges = [0.0, *(t for t in reference.times if 0.0 < t < t_final), t_final]
    states = np.empty((len(grid), 3))
    state = np.zeros(3)
    for start, stop in zip(edges[:-1], edges[1:]):
        mask = (grid >= start) & ((grid < stop) | (stop == t_final))
        times = np.unique(np.concatenate(([start], grid[mask], [stop])))
        path = odeint(rhs, state, times, args=(float(reference(start)),), rtol=rtol, atol=atol, mxstep=50000)
        states[mask] = path[np.searchsorted(times, grid[mask])]
        state = path[-1]
    z, w, integral = states.T
    r = reference(grid)
    u_cmd = law.thrust_command(z, w, integral, r)
    return _response(grid, z, w, u_cmd, r, z, integral, vehicle, None)


def _log_cosh(x: float) -> float:
    x = abs(x)
    return x + math.log1p(math.exp(-2.0 * x)) - math.log(2.0)


def _log_sinh(x: float) -> float:
    return x + math.log1p(-math.exp(-2.0 * x)) - math.log(2.0)


def _heave_step(w0: float, force: float, mass: float, drag: float, h: float) -> tuple[float, float]:
    """Exact solution of ``m w' = F - c w|w|`` over a hold interval of length h with F constant.

    Returns the depth change and the final speed. With F > 0 and ``v = sqrt(F/c)``, ``a = c v/m``: moving up
    (w < 0) the speed follows ``v tan(atan(w0/v) + a t)`` until it reaches 0; moving down it follows
    ``v tanh(atanh(w0/v) + a t)`` below v and ``v coth(acoth(w0/v) + a t)`` above it. F < 0 mirrors F > 0.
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
    dz = 0.0
    if w0 < 0.0:
        theta = math.atan(w0 / v)
        t_stop = -theta / a
        if h <= t_stop:
            return v / a * math.log(math.cos(theta) / math.cos(theta + a * h)), v * math.tan(theta + a * h)
        dz, h, w0 = v / a * math.log(math.cos(theta)), h - t_stop, 0.0
    if w0 < v:
        phi = math.atanh(w0 / v)
        return dz + v / a * (_log_cosh(phi + a * h) - _log_cosh(phi)), v * math.tanh(phi + a * h)
    if w0 > v:
        phi = math.atanh(v / w0)
        return dz + v / a * (_log_sinh(phi + a * h) - _log_sinh(phi)), v / math.tanh(phi + a * h)
    return dz + v * h, v


def _sampled(vehicle, law, reference, t_final, sample_time, noise_std, seed, force, rtol, atol) -> Response:
    m, c, umax = vehicle.mass, vehicle.drag, law.thrust_max
    constant_force = getattr(force, "constant", None)

    def plant(y, t, u):
        w = y[1].item()
        return (w, (u - c * w * (w if w >= 0.0 else -w) - force(t)) / m)

    grid = np.arange(0.0, t_final + 0.5 * sample_time, sample_time)
    noise = np.random.default_rng(seed).normal(0.0, noise_std, len(grid)) if noise_std > 0 else np.zeros(len(grid))
    measured = np.zeros(len(grid))
    r = reference(grid)
    z, w, integral, u_cmd = (np.zeros(len(grid)) for _ in range(4))
    z_k, w_k, integral_k = 0.0, 0.0, 0.0
    constant, c_hat, k_e, k_w, ki, k_aw = law.constant, law.c_hat, law.k_e, law.k_w, law.ki, law.k_aw
    for k in range(len(grid)):
        z[k], w[k], integral[k] = z_k, w_k, integral_k
        measured[k] = z_k + noise[k]
        command = constant + c_hat * w_k * abs(w_k) + k_e * (r[k] - measured[k]) - k_w * w_k + ki * integral_k
        u_cmd[k] = command
        u = min(max(command, -umax), umax)
        if k + 1 == len(grid):
            break
        if constant_force is not None:
            dz, w_k = _heave_step(w_k, u - constant_force, m, c, sample_time)
            z_k += dz
        else:
            z_k, w_k = odeint(plant, [z_k, w_k], (grid[k], grid[k + 1]), args=(u,), rtol=rtol, atol=atol,
                              mxstep=50000)[-1].tolist()
        integral_k += sample_time * ((r[k] - measured[k]) + k_aw * (u - command))
    return _response(grid, z, w, u_cmd, r, measured, integral, vehicle, sample_time)


def _response(t, z, w, u_cmd, r, z_measured, integral, vehicle, sample_time) -> Response:
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(w)) and np.all(np.isfinite(u_cmd))):
        raise ValueError("the simulation produced non-finite values; check disturbance and the controller gains")
    u = np.clip(u_cmd, -vehicle.thrust_max, vehicle.thrust_max)
    return Response(t=t, z=z, w=w, u=u, u_cmd=u_cmd, r=r, z_measured=z_measured, integral=integral,
                    vehicle=vehicle, sample_time=sample_time)
