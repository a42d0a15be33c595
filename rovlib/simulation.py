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


def _disturbance_function(disturbance) -> Callable[[float], float]:
    if callable(disturbance):
        return disturbance
    value = float(disturbance)
    if not math.isfinite(value):
        raise ValueError(f"disturbance must be a finite force [N] or a function of t; got {disturbance!r}")
    return lambda t: value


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

    def command(self, z, w, integral, r):
        return self.constant + self.c_hat * w * np.abs(w) + self.k_e * (r - z) - self.k_w * w + self.ki * integral


def _continuous(vehicle, law, reference, t_final, dt, force, rtol, atol) -> Response:
    m, c, umax = vehicle.mass, vehicle.drag, law.thrust_max
    constant, c_hat, k_e, k_w, ki, k_aw = law.constant, law.c_hat, law.k_e, law.k_w, law.ki, law.k_aw

    def rhs(y, t, r):
        z, w, integral = y
        drag = w * (w if w >= 0.0 else -w)
        u_cmd = constant + c_hat * drag + k_e * (r - z) - k_w * w + ki * integral
        u = umax if u_cmd > umax else (-umax if u_cmd < -umax else u_cmd)
        return (w, (u - c * drag - force(t)) / m, (r - z) + k_aw * (u - u_cmd))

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
    u_cmd = law.command(z, w, integral, r)
    return _response(grid, z, w, u_cmd, r, z, integral, vehicle, None)


def _sampled(vehicle, law, reference, t_final, sample_time, noise_std, seed, force, rtol, atol) -> Response:
    m, c, umax = vehicle.mass, vehicle.drag, law.thrust_max

    def plant(y, t, u):
        w = y[1]
        return (w, (u - c * w * abs(w) - force(t)) / m)

    grid = np.arange(0.0, t_final + 0.5 * sample_time, sample_time)
    noise = np.random.default_rng(seed).normal(0.0, noise_std, len(grid)) if noise_std > 0 else np.zeros(len(grid))
    r = reference(grid)
    z, w, integral, u_cmd = (np.zeros(len(grid)) for _ in range(4))
    state, integral_k = np.zeros(2), 0.0
    for k, t in enumerate(grid):
        z[k], w[k] = state
        integral[k] = integral_k
        measured = state[0] + noise[k]
        u_cmd[k] = law.command(measured, state[1], integral_k, r[k])
        u = min(max(u_cmd[k], -umax), umax)
        if k + 1 < len(grid):
            state = odeint(plant, state, (t, grid[k + 1]), args=(u,), rtol=rtol, atol=atol, mxstep=50000)[-1]
            integral_k += sample_time * ((r[k] - measured) + law.k_aw * (u - u_cmd[k]))
    return _response(grid, z, w, u_cmd, r, z + noise, integral, vehicle, sample_time)


def _response(t, z, w, u_cmd, r, z_measured, integral, vehicle, sample_time) -> Response:
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(w)) and np.all(np.isfinite(u_cmd))):
        raise ValueError("the simulation produced non-finite values; check disturbance and the controller gains")
    u = np.clip(u_cmd, -vehicle.thrust_max, vehicle.thrust_max)
    return Response(t=t, z=z, w=w, u=u, u_cmd=u_cmd, r=r, z_measured=z_measured, integral=integral,
                    vehicle=vehicle, sample_time=sample_time)
