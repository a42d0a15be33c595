"""Closed-loop simulation of the ROV heave model: the one driver of the depth loop.

The plant is the paper's Eq. 2 with neutral buoyancy (g = 0)::

    m z'' + c z'|z'| + d(t) = u

with depth z positive downwards, starting at rest at z = 0. `simulate` closes the loop in continuous time, as in
the paper, or with ``sample_time`` as a digital controller with a zero-order hold. The parts it takes are those of
`rovlib.parts`: the law (`rovlib.LawCoefficients` of a `rovlib.Controller` or `rovlib.OpenLoop`, or a
`rovlib.smc.SlidingMode`), the sensor (exact, noisy, a Kalman speed filter, a finite difference), the thruster
(ideal, or with a deadband and a lag), a disturbance and any `rovlib.Reference`, whose r' and r'' are fed forward
in every mode. The wrappers `rovlib.smc.simulate_smc`, `rovlib.digital.simulate_estimated` and
`rovlib.digital.simulate_thruster` only choose parts.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np
from scipy.integrate import ODEintWarning, odeint

from . import _validate
from ._validate import FORCE_MAX, number, positive
from .laws import Controller, LawCoefficients, OpenLoop
from .parts import Law, Sensor, Thruster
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
        Thrust the thruster delivers at each sample (in a sampled loop, the thrust held from it on) and the
        controller's command before saturation [N].
    r : ndarray
        Reference depth [m].
    z_measured : ndarray
        Depth the law used [m]: `z` plus noise, or the estimate of a `rovlib.KalmanSpeed` (`z` in continuous time).
    integral : ndarray
        The law's integral state, int(r - z) dt [m s] (the conditional integral of a sliding mode law).
    vehicle : Vehicle
        The simulated plant, for its limits.
    sample_time : float or None
        Controller sample time [s], or None for continuous time.
    reference : Reference or None
        The reference simulated (its `final_depth` is the default target of `rovlib.step_metrics`); None for a
        response built by hand.
    acceleration_after, acceleration_before : ndarray or None
        z'' just after and just before each sample [m/s^2], the right and left limits: they differ where the thrust
        jumps, at every sample of a zero-order hold (the hold from t_k applies u_k, so ``acceleration_before[k+1]``
        uses u_k with the state at t_(k+1)) and at a break of the reference in continuous time. By convention
        ``acceleration_before[0] = acceleration_after[0]`` and ``acceleration_after[-1] = acceleration_before[-1]``.
        With a lagging thruster both use the thrust it delivers at that instant. None for a response built by
        hand.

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
            try:
                array = _validate.finite_array(name, value, ravel=False)
            except ValueError:
                bad = np.flatnonzero(~np.isfinite(np.ravel(np.asarray(value, dtype=float))))
                raise ValueError(f"{name} must contain only finite numbers; sample {bad[0]} of {np.size(value)} is "
                                 f"{float(np.ravel(value)[bad[0]])!r}") from None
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
    return _ConstantForce(number("disturbance", disturbance, "N", low=-FORCE_MAX, high=FORCE_MAX))


def _law_and_scale(plant: Vehicle, controller) -> tuple[Law, float, str]:
    """The controller's law, and the loop's time constant the samples must resolve [s] with its name."""
    if isinstance(controller, Controller):
        return controller.law, 1.0 / controller.lam, "1/lam"
    if isinstance(controller, OpenLoop):
        return (controller.law, plant.mass / math.sqrt(plant.drag * plant.thrust_max),
                "the plant's speed time constant m/sqrt(c u_max)")
    law, scale = getattr(controller, "law", None), getattr(controller, "time_scale", None)
    if not isinstance(law, Law) or not _validate._is_real_scalar(scale):
        raise TypeError(f"controller must be a Controller or an OpenLoop, or a SlidingMode (any object with a `law` "
                        f"and a `time_scale` [s]); got {type(controller).__name__}")
    return law, positive("controller.time_scale", scale, "s"), f"the {type(controller).__name__}'s time_scale"


MIN_SAMPLES = 20
"""Fewest samples of a run: `dt` and `sample_time` must be at most ``t_final / MIN_SAMPLES``."""

MAX_SAMPLES = 200_000
"""Most samples of a digital (sampled) run: ``t_final / sample_time`` must not exceed it."""


def simulate(plant: Vehicle | str, controller, reference: Reference | float, t_final: float, *,
             sample_time: float | None = None, noise_std: float = 0.0, seed: int | None = None,
             disturbance: float | Callable[[float], float] = 0.0, dt: float = 0.05, rtol: float = 1e-10,
             atol: float = 1e-10, sensor: Sensor | None = None, actuator: Thruster | None = None) -> Response:
    """Simulate the heave plant under a controller: the one closed loop of rovlib.

    Parameters
    ----------
    plant : Vehicle or str
        The plant (its true mass, drag and thrust limit). The controller's `model` may differ (model mismatch).
    controller : Controller, OpenLoop, SlidingMode or ModelPredictive
        The controller; the simulator calls its `law` (a `rovlib.parts.Law`). Any object with a `law` and a
        `time_scale` [s] (the loop's time constant) will do; one with a `sample_time` [s] is run at it.
    reference : Reference or float
        Depth reference; a number is a step to that depth at t = 0 [m]. The rate and acceleration of a smooth
        `rovlib.trajectory` enter the law in continuous and in sampled time.
    t_final : float
        Length of the run, > 0 [s].
    sample_time : float, optional
        If given, the controller is digital: it samples the sensor every `sample_time` [s], holds its command in
        between, and integrates with forward Euler. At most ``t_final / 20`` and at most the loop's time constant
        (``1/lam``), and ``t_final / sample_time`` at most 200 000. The samples ``k sample_time <= t_final`` are
        the output grid (the run does not go past `t_final`). Default None: continuous time, or the controller's
        own `sample_time` if it has one that is not None (a `rovlib.mpc.ModelPredictive`), which an explicit value
        must then equal.
    noise_std : float, optional
        Standard deviation of Gaussian noise on the measured depth [m], >= 0; needs `sample_time`. Shorthand for
        ``sensor=rl.Sensor(noise_std, seed)``.
    seed : int, optional
        Seed of the noise generator, an integer >= 0 (or None), checked even without noise.
    disturbance : float or callable, optional
        Disturbance force d [N] in ``m z'' + c z'|z'| + d = u``: a constant of size at most ``FORCE_MAX`` =
        1e6 N or a continuous function of t [s] returning one real number.
    dt : float, optional
        Output grid spacing in continuous time [s]; default 0.05. At most ``t_final / 20`` and a quarter of the
        loop's time constant (``1/(4 lam)``) so that the metrics read on the grid resolve the response, and
        ``t_final / dt`` at most 2 000 000. Ignored with `sample_time`, whose samples are the grid.
    rtol, atol : float, optional
        Integrator tolerances (LSODA via `scipy.integrate.odeint`), in [1e-13, 1e-3] (`atol` in [m], [m/s],
        [m s]). Each jump of the reference must be at least ``1e4 atol``.
    sensor : Sensor, optional
        What the law reads (`rovlib.Sensor`, `rovlib.KalmanSpeed`, `rovlib.DifferenceSpeed`); default
        ``Sensor(noise_std, seed)``. With a sensor, leave `noise_std` and `seed` at their defaults. Continuous time
        takes only the exact ``Sensor()``.
    actuator : Thruster, optional
        Between the command and the thrust (`rovlib.Thruster`); default ``Thruster()``, the command clipped to
        the plant's thrust limit.

    Returns
    -------
    Response

    Raises
    ------
    ValueError
        If a number is out of its range above (with what to change), noise or an estimator is asked for without a
        sample time, the law refuses the reference, or the integration fails.
    TypeError
        If `plant`, `controller`, `reference`, `seed`, `disturbance`, `sensor` or `actuator` has the wrong type, or
        a number is not a real number.

    Notes
    -----
    The integration restarts at every break of the reference (`Reference.breaks`), so the solver never steps
    across a discontinuity. In continuous time the response is sampled on the `dt` grid and at every break inside
    the run, where z'' jumps, so that `rovlib.step_metrics` can follow the response between any two samples. For a step or a staircase the right-hand side holds r constant between breaks; for a
    smooth reference it evaluates r, r' and r'' at each time. A lagging thruster adds its thrust as a fourth state.
    With `sample_time` and a constant disturbance, each hold is advanced exactly: under constant thrust the heave
    equation has closed-form ``tanh``, ``coth`` and ``tan`` solutions (a lagging thrust is advanced in substeps at
    their mean thrust); a time-varying disturbance uses odeint over each hold. The integral's anti-windup compares
    the command with its clip to the thrust limit, whatever the thruster. In continuous time with an exact model
    and no saturation, the depth error is exactly critically damped; the tests compare the result with the
    analytic response and with a tight `scipy.integrate.solve_ivp` reference.
    """
    plant = get_vehicle(plant, "plant")
    law, scale, scale_name = _law_and_scale(plant, controller)
    own = getattr(controller, "sample_time", None)
    if own is not None:
        own = positive("controller.sample_time", own, "s")
        if sample_time is None:
            sample_time = own
        elif number("sample_time", sample_time, "s") != own:
            raise ValueError(f"sample_time: the controller runs at its own sample time {own:g} s; leave "
                             f"sample_time out or pass {own:g}, got {sample_time!r}")
    if isinstance(reference, Reference):
        pass
    elif _validate._is_real_scalar(reference):
        reference = step(_validate.depth("reference", reference))
    else:
        raise TypeError(f"reference must be a Reference (rl.step, rl.staircase, rl.trajectory) or a depth [m]; "
                        f"got {reference!r}")
    t_final = positive("t_final", t_final, "s")
    dt = positive("dt", dt, "s")
    if sensor is None:
        sensor = Sensor(noise_std, seed)
    else:
        if not isinstance(sensor, Sensor):
            raise TypeError(f"sensor must be a rovlib Sensor (rl.Sensor, rl.KalmanSpeed, rl.DifferenceSpeed); got "
                            f"{type(sensor).__name__}")
        if number("noise_std", noise_std, "m") != 0.0 or _validate.seed("seed", seed) is not None:
            raise ValueError("noise_std and seed belong to the sensor when a sensor is given: pass "
                             "rl.Sensor(noise_std, seed) (or KalmanSpeed, DifferenceSpeed) alone")
    if actuator is None:
        actuator = Thruster()
    elif not isinstance(actuator, Thruster):
        raise TypeError(f"actuator must be a rl.Thruster; got {type(actuator).__name__}")
    rtol = number("rtol", rtol, low=1e-13, high=1e-3)
    atol = number("atol", atol, low=1e-13, high=1e-3)
    if sample_time is not None:
        sample_time = positive("sample_time", sample_time, "s")
        limit = min(t_final / MIN_SAMPLES, scale)
        if sample_time > limit:
            raise ValueError(f"sample_time must be <= min(t_final/{MIN_SAMPLES}, {scale_name}) = {limit:.4g} s "
                             f"so that the samples resolve the response; got {sample_time!r}")
        samples = _validate.grid_size("sample_time", t_final / sample_time, "raise sample_time or shorten t_final",
                                      MAX_SAMPLES)
        if actuator.lag > 0:
            _validate.grid_size("substeps", samples * actuator.substeps, "lower the thruster's substeps, raise "
                                "sample_time or shorten t_final")
    else:
        limit = min(t_final / MIN_SAMPLES, scale / 4)
        if dt > limit:
            raise ValueError(f"dt must be <= min(t_final/{MIN_SAMPLES}, {scale_name}/4) = {limit:.4g} s so that "
                             f"the output grid resolves the response; got {dt!r}")
        _validate.grid_size("dt", t_final / dt, "raise dt or shorten t_final")
        if sensor.noise_std > 0:
            raise ValueError("noise_std > 0 needs a sample_time > 0 [s]: measurement noise is sampled by a digital "
                             "controller")
        if not sensor.exact:
            raise ValueError(f"sensor: a {type(sensor).__name__} estimates from samples; it needs a sample_time "
                             f"> 0 [s]")
    check = getattr(law, "check_reference", None)
    if check is not None:
        check(reference)
    _check_resolution(reference, atol)
    force = _disturbance_function(disturbance)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ODEintWarning)
        try:
            if sample_time is None:
                return _continuous(plant, law, actuator, reference, t_final, dt, force, rtol, atol)
            return _sampled(plant, law, sensor, actuator, reference, t_final, sample_time, force, rtol, atol)
        except ODEintWarning as err:
            raise ValueError(f"the integration failed ({err}); the loop is probably unstable or its gains too "
                             f"large for rtol = {rtol:g}, atol = {atol:g}: check the controller gains and the "
                             f"disturbance") from None


def _check_resolution(reference: Reference, atol: float) -> None:
    """Refuse reference changes the integrator cannot resolve at `atol`."""
    if isinstance(reference, Staircase):
        levels = (0.0, *reference.depths)
        jumps = [abs(b - a) for a, b in zip(levels[:-1], levels[1:]) if b != a]
    else:
        jumps = [abs(reference.final_depth)] if reference.final_depth != 0 else []
    if jumps and min(jumps) < 1e4 * atol:
        raise ValueError(f"reference: a depth change of {min(jumps):.3g} m is below 1e4 * atol = {1e4 * atol:.3g} m, "
                         f"which the integrator cannot resolve; use a larger step or a smaller atol (>= 1e-13)")


def _grid(t_final: float, dt: float) -> np.ndarray:
    n = int(round(t_final / dt))
    if abs(n * dt - t_final) < 1e-9 * t_final:
        return np.linspace(0.0, t_final, n + 1)
    return np.append(np.arange(0.0, t_final, dt), t_final)


def _with_breaks(grid: np.ndarray, breaks, eps: float) -> np.ndarray:
    """The grid with the reference's breaks inside it added as samples (those within `eps` of a sample are that
    sample): the response then holds the state at each kink of r'', where the measure's cubics meet."""
    inside = np.array([b for b in breaks if grid[0] < b < grid[-1]], dtype=float)
    if inside.size == 0:
        return grid
    k = np.searchsorted(grid, inside)
    off = (inside - grid[k - 1] >= eps) & (grid[k] - inside >= eps)
    return np.insert(grid, k[off], inside[off]) if off.any() else grid


def _right_hand_side(plant, law, actuator, reference, force):
    """``make(level)``: the closed loop's ``f(y, t)`` for odeint, `level` the set point of a piecewise-constant
    reference over the segment integrated (unused for a smooth reference)."""
    m, c, umax = plant.mass, plant.drag, plant.thrust_max
    d0 = force.constant
    steps = isinstance(reference, Staircase)
    out = np.zeros(4 if actuator.lag else 3)  # odeint copies the returned derivative: one array serves every call
    if isinstance(law, LawCoefficients) and actuator.ideal and steps:
        # The bench's path: the law's command and integral rate written out on Python floats (no method calls).
        k0, ch, ke, ks, ki, kaw = law.constant, law.c_hat, law.k_error, law.k_speed, law.k_integral, law.k_antiwindup

        if kaw == 0.0 and d0 == 0.0:
            # No anti-windup and no disturbance: the terms that would add zero are left out (the same floats).
            def make_plain(r):
                def rhs_plain(y, t):
                    z, w, integral = y.tolist()
                    drag = w * (w if w >= 0.0 else -w)
                    e = r - z
                    u = k0 + ch * drag + ke * e - ks * w + ki * integral
                    if u > umax:
                        u = umax
                    elif u < -umax:
                        u = -umax
                    out[0] = w
                    out[1] = (u - c * drag) / m
                    out[2] = e
                    return out

                return rhs_plain

            return make_plain

        def make_steps(r):
            def rhs_steps(y, t):
                z, w, integral = y.tolist()
                drag = w * (w if w >= 0.0 else -w)
                e = r - z
                u_cmd = k0 + ch * drag + ke * e - ks * w + ki * integral
                u = umax if u_cmd > umax else (-umax if u_cmd < -umax else u_cmd)
                out[0] = w
                out[1] = (u - c * drag - (d0 if d0 is not None else force(t))) / m
                out[2] = e + kaw * (u - u_cmd)
                return out

            return rhs_steps

        return make_steps
    thrust, integral_rate, target, lag = _command(law), law.integral_rate, actuator.target, actuator.lag
    ideal = actuator.ideal
    position, rate, acceleration = reference, reference.rate, reference.acceleration

    def make(level):
        def rhs(y, t):
            if lag:
                z, w, integral, u = y.tolist()
            else:
                z, w, integral = y.tolist()
            if steps:
                r, r_dot, r_ddot = level, 0.0, 0.0
            else:
                r, r_dot, r_ddot = float(position(t)), float(rate(t)), float(acceleration(t))
            u_cmd = thrust(z, w, integral, r, r_dot, r_ddot)
            u_limited = umax if u_cmd > umax else (-umax if u_cmd < -umax else u_cmd)
            d = d0 if d0 is not None else force(t)
            if lag:
                out[3] = (target(u_cmd, umax) - u) / lag
            else:
                u = u_limited if ideal else target(u_cmd, umax)
            out[0] = w
            out[1] = (u - c * w * abs(w) - d) / m
            out[2] = integral_rate(z, w, integral, r, u_cmd, u_limited)
            return out

        return rhs

    return make


def _continuous(plant, law, actuator, reference, t_final, dt, force, rtol, atol) -> Response:
    make = _right_hand_side(plant, law, actuator, reference, force)
    steps = isinstance(reference, Staircase)
    # Closer than this, a sample and a break are one instant (LSODA refuses output times a few ulps apart).
    eps = max(1e-9 * dt, 1e-12 * t_final)
    grid = _with_breaks(_grid(t_final, dt), reference.breaks, eps)
    n = len(grid)
    states = np.empty((n, 4 if actuator.lag else 3))
    state = np.zeros(states.shape[1])
    edges = [0.0, *(t for t in reference.breaks if 0.0 < t < t_final), t_final]
    levels = np.asarray(reference(np.array(edges[:-1])), dtype=float).tolist() if steps else [0.0] * (len(edges) - 1)
    first = 0
    for start, stop, level in zip(edges[:-1], edges[1:], levels):
        last = n if stop == t_final else int(np.searchsorted(grid, stop - eps))  # the samples of this segment
        inside = grid[first:last]
        head, tail = (inside.size == 0 or inside[0] >= start + eps), stop != t_final
        times = np.concatenate(([start] if head else [], inside, [stop] if tail else []))
        if len(times) > 1 and times[-1] - times[0] >= eps:
            rhs = make(level)
            path = odeint(rhs, state, times, rtol=rtol, atol=atol, mxstep=50000, tcrit=[stop])
        else:
            path = np.repeat(state[None, :], len(times), axis=0)
        states[first:last] = path[int(head):len(path) - int(tail)]
        state = path[-1]
        first = last
    z, w, integral = states[:, :3].T.copy()
    r = reference(grid)
    if steps and actuator.ideal and isinstance(law, LawCoefficients) and force.constant is not None:
        # The same floats as the general path below, which adds the zero rate and acceleration terms of a step.
        speed = np.abs(w)
        u_cmd = law.constant + law.c_hat * w * speed + law.k_error * (r - z) - law.k_speed * w + law.k_integral * \
            integral
        umax = plant.thrust_max
        thrust = np.minimum(np.maximum(u_cmd, -umax), umax)
        d = np.full(n, force.constant)
        after = (thrust - plant.drag * w * speed - force.constant) / plant.mass
    else:
        u_cmd = _command(law)(z, w, integral, r, reference.rate(grid), reference.acceleration(grid))
        thrust = states[:, 3].copy() if actuator.lag else actuator.target(u_cmd, plant.thrust_max)
        d = _force_values(force, grid)
        after = _acceleration(plant, thrust, w, d)
    before = after.copy()
    breaks = [t for t in reference.breaks if 0.0 < t <= t_final]
    on_grid = [k for k, t in zip(np.searchsorted(grid, breaks).tolist(), breaks) if k < n and grid[k] == t]
    if on_grid and not actuator.lag:  # without a lag the thrust jumps with the command at a break on the grid
        k = np.array(on_grid)
        left = np.nextafter(grid[k], -np.inf)
        command = _command(law)(z[k], w[k], integral[k], reference(left), reference.rate(left),
                                     reference.acceleration(left))
        before[k] = _acceleration(plant, actuator.target(command, plant.thrust_max), w[k], d[k])
    after[-1] = before[-1]
    return _response(grid, z, w, thrust, u_cmd, r, z, integral, plant, None, reference, after, before)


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
    F > 0 (solved for -w0, -F and the result negated). Every angle is formed from the ratio of the smaller speed to
    the larger, so a force far below the drag ``c w0^2`` (a tiny v) loses no digits and the result tends to the
    free coast F = 0.
    """
    sign = 1.0
    if force < 0.0:
        sign, w0, force = -1.0, -w0, -force
    v = math.sqrt(force / drag)
    if v <= 1e-8 * abs(w0) or force == 0.0:
        # A push this small changes the free coast by a relative (v/w0)**2 < 1e-16 (and v may have underflowed).
        if w0 == 0.0:
            return 0.0, 0.0
        k = drag * abs(w0) / mass
        return sign * math.copysign(mass / drag * math.log1p(k * h), w0), sign * w0 / (1.0 + k * h)
    a = drag * v / mass
    scale = mass / drag
    dz = 0.0
    if w0 < 0.0:
        to_stop = math.atan2(-w0, v)
        psi = math.atan2(v, -w0)
        if a * h <= to_stop:
            left = to_stop - a * h
            w = -v * math.tan(left) if left < 0.25 * math.pi else -v / math.tan(psi + a * h)
            return sign * scale * math.log(math.sin(psi) / math.sin(psi + a * h)), sign * w
        dz, h, w0 = scale * math.log(math.sin(psi)), h - to_stop / a, 0.0
    if w0 < v:
        phi = math.atanh(w0 / v)
        return sign * (dz + scale * _log_cosh_ratio(phi + a * h, phi)), sign * v * math.tanh(phi + a * h)
    if w0 > v:
        phi = math.atanh(v / w0)
        return sign * (dz + scale * _log_sinh_ratio(phi + a * h, phi)), sign * v / math.tanh(phi + a * h)
    return sign * (dz + v * h), sign * v


def _hold(plant, actuator, force, sample_time, grid, rtol, atol):
    """``advance(z, w, thrust, target, k) -> (z, w, thrust)`` over the hold from sample k, or None for the exact
    constant-thrust step under a constant disturbance (which the loop calls directly)."""
    m, c = plant.mass, plant.drag
    d0, lag = force.constant, actuator.lag
    if not lag and d0 is not None:
        return None
    if not lag:
        def plant_rhs(y, t, u):
            w = y[1].item()
            return (w, (u - c * w * (w if w >= 0.0 else -w) - force(t)) / m)

        def advance(z, w, thrust, target, k):
            z, w = odeint(plant_rhs, [z, w], (grid[k], grid[k + 1]), args=(target,), rtol=rtol, atol=atol,
                          mxstep=50000)[-1].tolist()
            return z, w, target

        return advance
    if d0 is None:
        def lagged_rhs(y, t, target):
            _, w, u = y.tolist()
            return (w, (u - c * w * (w if w >= 0.0 else -w) - force(t)) / m, (target - u) / lag)

        def advance(z, w, thrust, target, k):
            return tuple(odeint(lagged_rhs, [z, w, thrust], (grid[k], grid[k + 1]), args=(target,), rtol=rtol,
                                atol=atol, mxstep=50000)[-1].tolist())

        return advance
    substeps = actuator.substeps
    h = sample_time / substeps
    decay = math.exp(-h / lag)
    # Mean of the thrust over a substep, as a fraction of the step from its start value to the target.
    mean_fraction = 1.0 - lag / h * (1.0 - decay)

    def advance(z, w, thrust, target, k):
        for _ in range(substeps):
            dz, w = _heave_step(w, thrust + (target - thrust) * mean_fraction - d0, m, c, h)
            z += dz
            thrust = target + (thrust - target) * decay
        return z, w, thrust

    return advance


def _command(law: Law):
    """The law's thrust command without the check of its arguments, where it has one (rovlib's laws do)."""
    return getattr(law, "_thrust_command", law.thrust_command)


def _scalar_law(law: Law):
    """The law's two methods on floats; a `LawCoefficients` written out (no attribute look-ups per sample)."""
    if not isinstance(law, LawCoefficients):
        return _command(law), law.integral_rate
    k0, ch, mh, ke, ks, ki, kaw = (law.constant, law.c_hat, law.m_hat, law.k_error, law.k_speed, law.k_integral,
                                   law.k_antiwindup)

    def thrust_command(z, w, integral, r, r_dot, r_ddot):
        return k0 + ch * w * (w if w >= 0.0 else -w) + mh * r_ddot + ke * (r - z) + ks * (r_dot - w) + ki * integral

    def integral_rate(z, w, integral, r, u_cmd, u):
        return (r - z) + kaw * (u - u_cmd)

    return thrust_command, integral_rate


def _sampled(plant, law, sensor, actuator, reference, t_final, sample_time, force, rtol, atol) -> Response:
    m, c, umax = plant.mass, plant.drag, plant.thrust_max
    n = int(math.floor(t_final / sample_time * (1.0 + 1e-12))) + 1
    grid = sample_time * np.arange(n)
    noise = sensor.depth_noise(n).tolist()
    estimate = sensor.estimator(sample_time)
    thrust_command, integral_rate = _scalar_law(law)
    target_of, ideal, lag = actuator.target, actuator.ideal, actuator.lag
    advance = _hold(plant, actuator, force, sample_time, grid, rtol, atol)
    d0 = force.constant
    r, r_dot, r_ddot = (np.asarray(x, dtype=float).tolist() for x in
                        (reference(grid), reference.rate(grid), reference.acceleration(grid)))
    z, w, integral, u_cmd, measured, thrust, thrust_end = ([0.0] * n for _ in range(7))
    z_k = w_k = integral_k = thrust_k = u_previous = 0.0
    for k in range(n):
        z[k], w[k], integral[k] = z_k, w_k, integral_k
        if estimate is None:
            z_used, w_used = z_k + noise[k], w_k
        else:
            z_used, w_used = estimate(k, z_k + noise[k], w_k, u_previous)
        measured[k] = z_used
        command = thrust_command(z_used, w_used, integral_k, r[k], r_dot[k], r_ddot[k])
        u_cmd[k] = command
        u_previous = umax if command > umax else (-umax if command < -umax else command)
        target = u_previous if ideal else target_of(command, umax)
        if not lag:
            thrust_k = target
        thrust[k] = thrust_k
        if k + 1 == n:
            break
        if advance is None:
            dz, w_k = _heave_step(w_k, target - d0, m, c, sample_time)
            z_k += dz
        else:
            z_k, w_k, thrust_k = advance(z_k, w_k, thrust_k, target, k)
        thrust_end[k] = thrust_k
        integral_k += sample_time * integral_rate(z_used, w_used, integral_k, r[k], command, u_previous)
    w, thrust, d = np.array(w), np.array(thrust), _force_values(force, grid)
    after = _acceleration(plant, thrust, w, d)
    before = after.copy()
    before[1:] = _acceleration(plant, np.array(thrust_end[:-1]), w[1:], d[1:])
    after[-1] = before[-1]
    return _response(grid, np.array(z), w, thrust, np.array(u_cmd), np.array(r), np.array(measured),
                     np.array(integral), plant, sample_time, reference, after, before)


def _force_values(force, grid: np.ndarray) -> np.ndarray:
    """The disturbance on the grid [N]."""
    if force.constant is not None:
        return np.full(grid.shape, force.constant)
    return np.array([force(t) for t in grid.tolist()])


def _acceleration(plant, thrust, w, d) -> np.ndarray:
    """``z'' = (u - c w|w| - d) / m`` [m/s^2]."""
    return (thrust - plant.drag * w * np.abs(w) - d) / plant.mass


def _response(t, z, w, u, u_cmd, r, z_measured, integral, plant, sample_time, reference, after,
              before) -> Response:
    if not (np.isfinite(z).all() and np.isfinite(w).all() and np.isfinite(u_cmd).all()
            and np.isfinite(integral).all()):
        raise ValueError("the simulation produced non-finite values; the loop is probably unstable: check the "
                         "controller gains and the disturbance")
    fields = (t, z, w, u, u_cmd, r, z_measured, integral, after, before)
    # The simulator's own arrays are 1-D floats on its strictly increasing grid: what Response checks is only
    # their finiteness (a sum is finite only if every term is). Anything else goes through Response's checks.
    if all(type(x) is np.ndarray and x.dtype == np.float64 and x.shape == t.shape for x in fields) and \
            math.isfinite(sum(x.sum() for x in fields[3:])):
        response = object.__new__(Response)
        names = ("t", "z", "w", "u", "u_cmd", "r", "z_measured", "integral", "acceleration_after",
                 "acceleration_before")
        seen = set()
        for name, value in zip(names, fields):
            # each field its own contiguous array, as Response's checks leave them
            if id(value) in seen or not value.flags.c_contiguous:
                value = value.copy()
            seen.add(id(value))
            object.__setattr__(response, name, value)
        for name, value in (("vehicle", plant), ("sample_time", sample_time), ("reference", reference)):
            object.__setattr__(response, name, value)
        return response
    return Response(t=t, z=z, w=w, u=u, u_cmd=u_cmd, r=r, z_measured=z_measured, integral=integral,
                    vehicle=plant, sample_time=sample_time, reference=reference, acceleration_after=after,
                    acceleration_before=before)
