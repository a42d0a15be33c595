"""The digital depth loop: sampled closed-loop matrices, the largest sample time, and speed estimated from depth.

`rovlib.simulate` with a `sample_time` runs the book's controllers as a real vehicle would: the controller samples,
computes a thrust and holds it until the next sample. Linearized at rest (the drag has zero slope there) that loop
is a linear recursion on ``x = [z - r, z', int(r - z) dt]``; `sampled_loop` builds its matrix and
`largest_sample_time` finds where it stops being stable. `sampled_loop_with_lag` and `largest_sample_time_with_lag`
do the same with a first-order thruster lag in the loop (the thrust becomes a fourth state).

The thruster is not ideal either: `simulate_thruster` runs the loop through a `rovlib.Thruster` with a first-order
lag and a deadband between the command and the thrust, and `predict_limit_cycle` predicts the oscillation they
cause by harmonic balance with the describing function of the deadband (`deadband_describing_function`).

The paper assumes the speed is measured. `simulate_estimated` closes the same loop on a speed *estimated* from the
noisy depth, either by a steady-state Kalman filter on the heave model linearized at rest
(`rovlib.estimation.speed_filter`, from `control.dlqe`, read by a `rovlib.KalmanSpeed` sensor) or by a finite
difference (`rovlib.DifferenceSpeed`). Both are `rovlib.simulate` with another part.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import brentq

from ._validate import SAMPLE_TIME_RANGE, finite_array, nonnegative, number, positive, sample_time_in_range
from .estimation import SpeedFilter, speed_filter
from .laws import Controller
from .parts import DifferenceSpeed, KalmanSpeed, Sensor, Thruster
from .references import Reference
from .simulation import Response, simulate
from .vehicles import Vehicle, get_vehicle

__all__ = ["sampled_loop", "largest_sample_time", "sampled_loop_with_lag",
           "largest_sample_time_with_lag", "speed_sensor", "simulate_estimated",
           "deadband_describing_function", "LimitCycle", "predict_limit_cycle", "simulate_thruster",
           "SAMPLE_TIME_RANGE"]



def _law(controller):
    if not isinstance(controller, Controller):
        raise TypeError(f"controller must be a Controller; got {type(controller).__name__}")
    return controller.law


def sampled_loop(controller: Controller, plant: Vehicle | None = None, *, sample_time: float) -> np.ndarray:
    """Matrix of the sampled closed loop linearized at rest: ``x[k+1] = A x[k]``.

    Parameters
    ----------
    controller : Controller
        The controller (its `law`).
    plant : Vehicle, optional
        The true plant (only its mass enters); default the controller's model.
    sample_time : float
        Sample time T in `SAMPLE_TIME_RANGE` ([1e-6, 1e4] s); the thrust is held in between (zero-order hold).

    Returns
    -------
    ndarray, shape (3, 3)
        On ``x = [z - r, z', int(r - z) dt]``: the plant ``1/(m s^2)`` advanced exactly over T under the held
        thrust ``u = -k_error x0 - k_speed x1 + k_integral x2``, and the integral by forward Euler, as
        `rovlib.simulate` does.

    Raises
    ------
    TypeError
        If `controller` is not a Controller.
    ValueError
        If `sample_time` is out of range.
    """
    law = _law(controller)
    plant = controller.model if plant is None else get_vehicle(plant, "plant")
    T = sample_time_in_range("sample_time", sample_time)
    m = plant.mass
    gain = np.array([-law.k_error, -law.k_speed, law.k_integral])
    phi = np.array([[1.0, T, 0.0], [0.0, 1.0, 0.0], [-T, 0.0, 1.0]])
    gamma = np.array([T**2 / (2 * m), T / m, 0.0])
    return phi + np.outer(gamma, gain)


def largest_sample_time(controller: Controller, plant: Vehicle | None = None, *, upper: float = 10.0) -> float:
    """The sample time at which the sampled loop (linearized at rest) loses stability [s].

    Parameters
    ----------
    controller : Controller
        The controller.
    plant : Vehicle, optional
        The true plant; default the controller's model.
    upper : float, optional
        Largest sample time searched, in [1e-4, 1e4] s; default 10.

    Returns
    -------
    float
        The smallest T at which the spectral radius of `sampled_loop` reaches 1 (to 1e-9 relative), or `upper` if
        it stays below 1 up to there. Without integral action only the depth and speed block counts (the integral
        state is then not fed back and sits at the eigenvalue 1).

    Raises
    ------
    ValueError
        If the loop is unstable for every T (the continuous loop itself is unstable) or `upper` is out of range.
    """
    upper = number("upper", upper, "s", low=1e-4, high=SAMPLE_TIME_RANGE[1])
    if plant is not None:
        plant = get_vehicle(plant, "plant")
    states = 3 if _law(controller).k_integral != 0 else 2  # without integral action its state is not fed back

    def radius(T):
        A = sampled_loop(controller, plant, sample_time=T)[:states, :states]
        return float(np.max(np.abs(np.linalg.eigvals(A))))

    return _stability_limit(radius, upper)


def _stability_limit(radius, upper: float) -> float:
    """The smallest sample time in [1e-4, upper] s where ``radius(T)`` reaches 1 (bisection to 1e-9), or `upper`."""
    grid = np.geomspace(1e-4, upper, 400)
    stable = np.array([radius(T) < 1.0 for T in grid])
    if not stable[0]:
        raise ValueError("controller: the loop is unstable even at a 0.1 ms sample time")
    if stable.all():
        return float(upper)
    k = int(np.argmin(stable))
    low, high = grid[k - 1], grid[k]
    while high - low > 1e-9 * high:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if radius(middle) < 1.0 else (low, middle)
    return float(high)


def sampled_loop_with_lag(controller: Controller, plant: Vehicle | None = None, *, sample_time: float,
                          lag: float) -> np.ndarray:
    """Matrix of the sampled closed loop through a lagging thruster, linearized at rest: ``x[k+1] = A x[k]``.

    Parameters
    ----------
    controller : Controller
        The controller (its `law`).
    plant : Vehicle, optional
        The true plant (only its mass enters); default the controller's model.
    sample_time : float
        Sample time T > 0 [s]; the command is held in between (zero-order hold).
    lag : float
        Time constant of the thruster, > 0 [s]: the thrust follows the held command with ``lag u' = u_cmd - u``.

    Returns
    -------
    ndarray, shape (4, 4)
        On ``x = [z - r, z', int(r - z) dt, u]``: the plant ``m z'' = u`` and the lag advanced exactly over T
        (in closed form) under the held command ``u_cmd = -k_error x0 - k_speed x1 + k_integral x2``, the
        integral by forward Euler, as `simulate_thruster` does without a deadband.

    Raises
    ------
    TypeError
        If `controller` is not a Controller.
    ValueError
        If `sample_time` or `lag` is not > 0.

    See Also
    --------
    sampled_loop : the same loop with a thruster that follows at once (the limit ``lag -> 0``).
    """
    law = _law(controller)
    plant = controller.model if plant is None else get_vehicle(plant)
    T = positive("sample_time", sample_time, "s")
    lag = positive("lag", lag, "s")
    m, x = plant.mass, T / lag
    decay = math.exp(-x)
    # Over the hold the thrust is u_cmd + (u0 - u_cmd) exp(-t/lag); integrated once and twice:
    once = -lag * math.expm1(-x)                                                  # lag (1 - exp(-T/lag))
    twice = lag * (x * x / 2 - x**3 / 6 + x**4 / 24) if x < 1e-3 else T + lag * math.expm1(-x)
    phi = np.array([[1.0, T, 0.0, lag * twice / m],
                    [0.0, 1.0, 0.0, once / m],
                    [-T, 0.0, 1.0, 0.0],                     # the integral of r - z over the hold, forward Euler
                    [0.0, 0.0, 0.0, decay]])
    gamma = np.array([(T * T / 2 - lag * twice) / m, (T - once) / m, 0.0, 1.0 - decay])
    gain = np.array([-law.k_error, -law.k_speed, law.k_integral, 0.0])
    return phi + np.outer(gamma, gain)


def largest_sample_time_with_lag(controller: Controller, plant: Vehicle | None = None, *, lag: float,
                                 upper: float = 10.0) -> float:
    """The sample time at which the sampled loop through a lagging thruster loses stability [s].

    Parameters
    ----------
    controller : Controller
        The controller.
    plant : Vehicle, optional
        The true plant; default the controller's model.
    lag : float
        Thruster time constant, > 0 [s].
    upper : float, optional
        Largest sample time searched, > 0 [s]; default 10.

    Returns
    -------
    float
        The smallest T at which the spectral radius of `sampled_loop_with_lag` reaches 1 (to 1e-9 relative), or
        `upper` if it stays below 1 up to there. Without integral action the integral state is left out, as in
        `largest_sample_time`.

    Raises
    ------
    ValueError
        If the loop is unstable for every T (the continuous loop with the lag is itself unstable), or `lag` or
        `upper` is not > 0.

    Examples
    --------
    >>> import rovlib as rl
    >>> fast = rl.Controller(rl.SIRI, 0.1, rl.pole_placement(rl.SIRI, 0.1, [-0.625, -0.675, -38.2]))
    >>> round(largest_sample_time(fast), 4), round(largest_sample_time_with_lag(fast, lag=0.1), 4)
    (0.0506, 0.0472)
    """
    upper = positive("upper", upper, "s")
    lag = positive("lag", lag, "s")
    states = [0, 1, 2, 3] if _law(controller).k_integral != 0 else [0, 1, 3]

    def radius(T):
        A = sampled_loop_with_lag(controller, plant, sample_time=T, lag=lag)[np.ix_(states, states)]
        return float(np.max(np.abs(np.linalg.eigvals(A))))

    return _stability_limit(radius, upper)


def simulate_estimated(plant: Vehicle | str, controller: Controller, reference: Reference | float, t_final: float,
                       *, sample_time: float, noise_std: float, estimator: str | SpeedFilter = "kalman",
                       seed: int | None = None, disturbance: float = 0.0) -> Response:
    """Sampled closed loop with the speed estimated from the noisy depth: `rovlib.simulate` with a sensor part.

    Parameters
    ----------
    plant : Vehicle or str
        The true plant.
    controller : Controller
        The controller; its law receives the estimated depth and speed.
    reference : Reference or float
        Depth reference, steps or a smooth trajectory (fed forward); a number is a step at t = 0 [m].
    t_final : float
        Run length, > 0 [s].
    sample_time : float
        Controller sample time, > 0 [s], at most ``min(t_final/20, 1/lam)``.
    noise_std : float
        Standard deviation of the depth noise, >= 0 [m].
    estimator : {"kalman", "difference", "measured"} or SpeedFilter, optional
        ``"kalman"`` (default): `speed_filter` on the controller's model, tuned for `noise_std` (at least 1 mm),
        predicting with the thrust minus the model's drag ``c_hat w|w|`` at the estimated speed
        (`rovlib.KalmanSpeed`); ``"difference"``: ``(z_k - z_{k-1}) / T`` on the measured depth, which is used as
        it is (`rovlib.DifferenceSpeed`); ``"measured"``: the true speed and the measured depth, as
        `rovlib.simulate` does; or a `SpeedFilter` designed for `sample_time`.
    seed : int, optional
        Seed of the noise generator.
    disturbance : float or callable, optional
        Disturbance force [N], as in `rovlib.simulate`.

    Returns
    -------
    Response
        As `rovlib.simulate`; `z_measured` holds the depth the law used (estimated or measured).

    Raises
    ------
    TypeError
        If `controller` is not a Controller.
    ValueError
        If an argument is out of range, `estimator` is unknown, or a filter was designed for another sample time.
    """
    sensor = speed_sensor(controller, estimator, sample_time, noise_std, seed)
    return simulate(plant, controller, reference, t_final, sample_time=sample_time, sensor=sensor,
                    disturbance=disturbance)


def speed_sensor(controller: Controller, estimator: str | SpeedFilter, sample_time: float, noise_std: float,
                 seed: int | None = None) -> Sensor:
    """The sensor part that gives a sampled controller its depth and speed, by the name of the speed estimate.

    Parameters
    ----------
    controller : Controller
        The controller (its model's mass for the Kalman filter, its law's drag estimate).
    estimator : str or SpeedFilter
        ``"kalman"`` (`speed_filter` of the controller's model, tuned for at least 1 mm of noise),
        ``"difference"`` (the finite difference of the measured depth), ``"measured"`` (the exact speed) or a
        designed `SpeedFilter`.
    sample_time : float
        Sample time, > 0 [s].
    noise_std : float
        Standard deviation of the depth noise, >= 0 [m].
    seed : int or None, optional
        Seed of the noise.

    Returns
    -------
    Sensor
        A `rovlib.Sensor`, `rovlib.DifferenceSpeed` or `rovlib.KalmanSpeed`.

    Raises
    ------
    TypeError
        If `controller` is not a Controller.
    ValueError
        If `sample_time` or `noise_std` is out of range or `estimator` is unknown.
    """
    law = _law(controller)
    sample_time = positive("sample_time", sample_time, "s")
    noise_std = nonnegative("noise_std", noise_std, "m")
    if isinstance(estimator, SpeedFilter):
        return KalmanSpeed(noise_std, seed, filter=estimator, drag=law.c_hat)
    if estimator == "kalman":
        return KalmanSpeed(noise_std, seed, filter=speed_filter(controller.model, sample_time, max(noise_std, 1e-3)),
                           drag=law.c_hat)
    if estimator == "difference":
        return DifferenceSpeed(noise_std, seed)
    if estimator == "measured":
        return Sensor(noise_std, seed)
    raise ValueError(f"estimator must be 'kalman', 'difference', 'measured' or a SpeedFilter; got {estimator!r}")


def deadband_describing_function(amplitude, width: float):
    """Describing function of a deadband of half-width `width`: the gain on the first harmonic of ``A sin wt``.

    ``N(A) = 1 - (2/pi) (asin(d/A) + (d/A) sqrt(1 - (d/A)**2))`` for ``A > d``, 0 otherwise; real (no phase).

    Parameters
    ----------
    amplitude : float or array_like
        Input amplitude A >= 0 [N].
    width : float
        Half-width d of the deadband, > 0 [N]: commands with ``|u| <= d`` give no thrust.

    Returns
    -------
    float or ndarray
        N(A), in [0, 1).

    Raises
    ------
    ValueError
        If `width` is not > 0 or an amplitude is negative or not finite.
    TypeError
        If `amplitude` is not an array of real numbers or `width` not a real number.
    """
    width = positive("width", width, "N")
    A = finite_array("amplitude", amplitude, unit="N")
    if np.any(A < 0):
        raise ValueError(f"amplitude must be finite and >= 0 [N]; got {amplitude!r}")
    x = np.minimum(width / np.maximum(A, 1e-300), 1.0)
    value = np.where(A > width, 1.0 - (2.0 / np.pi) * (np.arcsin(x) + x * np.sqrt(1.0 - x * x)), 0.0)
    return float(value) if value.ndim == 0 else value


@dataclass(frozen=True)
class LimitCycle:
    """A limit cycle predicted by harmonic balance.

    Attributes
    ----------
    frequency : float
        [rad/s].
    period : float
        ``2 pi / frequency`` [s].
    command_amplitude : float
        Amplitude A of the thrust command at the deadband's input [N].
    depth_amplitude : float
        Amplitude of the depth oscillation, ``A / |K(jw)|`` with K the law's transfer function from depth error
        to command [m].
    gain : float
        The describing function N(A) at the solution, ``1 / |L(jw)|``.
    """

    frequency: float
    period: float
    command_amplitude: float
    depth_amplitude: float
    gain: float


def _thruster_loop(controller, plant, lag):
    law = _law(controller)
    m = (controller.model if plant is None else get_vehicle(plant, "plant")).mass
    K = control.tf([law.k_speed, law.k_error, law.k_integral], [1.0, 0.0])
    L = K * control.tf([1.0], [m, 0.0, 0.0]) * control.tf([1.0], [lag, 1.0])
    return K, L


def predict_limit_cycle(controller: Controller, plant: Vehicle | None = None, *, deadband: float,
                        lag: float) -> list[LimitCycle]:
    """Limit cycles of the loop with a thruster deadband and lag, by the describing function.

    The loop linearized at rest, broken at the deadband, is ``L(s) = K(s) / (m s^2 (lag s + 1))`` with
    ``K(s) = k_speed s + k_error + k_integral / s``. Harmonic balance ``1 + N(A) L(jw) = 0`` needs ``L(jw)`` real
    and at most -1 (N is real, in [0, 1)): at each phase crossover with ``|L| > 1`` there is one amplitude A with
    ``N(A) = 1/|L|``.

    Parameters
    ----------
    controller : Controller
        The controller (its `law`).
    plant : Vehicle, optional
        The true plant (its mass); default the controller's model.
    deadband : float
        Deadband half-width, in [1e-12, 1e12] N.
    lag : float
        Thruster time constant, in [1e-9, 1e6] s.

    Returns
    -------
    list of LimitCycle
        One per phase crossover where a solution exists, slowest first; empty if none.

    Raises
    ------
    ValueError
        If `deadband` or `lag` is out of range.
    """
    deadband = number("deadband", deadband, "N", low=1e-12, high=1e12)
    lag = number("lag", lag, "s", low=1e-9, high=1e6)
    K, L = _thruster_loop(controller, plant, lag)
    omega = np.logspace(-6, 3, 200001)
    response = L(1j * omega)
    crossings = np.flatnonzero((np.diff(np.sign(response.imag)) != 0) & (response.real[:-1] < 0))
    cycles = []
    for k in crossings:
        w = brentq(lambda x: float(np.imag(L(1j * x))), omega[k], omega[k + 1], xtol=1e-14)
        magnitude = abs(complex(L(1j * w)))
        if magnitude <= 1.0:
            continue
        target = 1.0 / magnitude
        ratio = brentq(lambda x: deadband_describing_function(x, 1.0) - target, 1.0 + 1e-12, 1e9, xtol=1e-12)
        A = ratio * deadband                                      # N(A) depends on A / deadband only
        cycles.append(LimitCycle(frequency=w, period=2 * math.pi / w, command_amplitude=A,
                                 depth_amplitude=A / abs(complex(K(1j * w))), gain=target))
    return cycles


def simulate_thruster(plant: Vehicle | str, controller: Controller, reference: Reference | float, t_final: float,
                      *, sample_time: float, deadband: float = 0.0, lag: float = 0.0, substeps: int = 10,
                      disturbance: float = 0.0) -> Response:
    """Sampled closed loop through a thruster with a deadband and a first-order lag: `rovlib.simulate` with a
    `rovlib.Thruster`.

    The command ``u_cmd`` (held over each sample) passes a deadband, ``0`` for ``|u_cmd| <= deadband`` and
    ``u_cmd - deadband sign(u_cmd)`` beyond, is clipped to the thrust limit, and the thrust follows it with
    ``lag u' = u_target - u``. Each hold is split into `substeps`; over each the thrust is advanced exactly and
    the plant by the exact constant-thrust step of `rovlib.simulation` at the substep's mean thrust.

    Parameters
    ----------
    plant : Vehicle or str
        The true plant.
    controller : Controller
        The controller; depth and speed are measured exactly. Its anti-windup (if any) compares the command with
        its clip to the thrust limit.
    reference : Reference or float
        Depth reference, steps or a smooth trajectory (fed forward); a number is a step at t = 0 [m].
    t_final : float
        Run length, > 0 [s].
    sample_time : float
        Controller sample time, > 0 [s], at most ``min(t_final/20, 1/lam)``.
    deadband : float, optional
        Deadband half-width, >= 0 [N]; default 0.
    lag : float, optional
        Thruster time constant, >= 0 [s]; default 0 (the thrust follows at once).
    substeps : int, optional
        Substeps per hold with a lag, in [1, 10 000]; default 10.
    disturbance : float or callable, optional
        Disturbance force [N], as in `rovlib.simulate`.

    Returns
    -------
    Response
        As `rovlib.simulate`; `u` is the thrust the thruster delivers at the samples, `u_cmd` the command.

    Raises
    ------
    TypeError
        If `controller` is not a Controller.
    ValueError
        If an argument is out of range.
    """
    _law(controller)
    return simulate(plant, controller, reference, t_final, sample_time=sample_time, disturbance=disturbance,
                    actuator=Thruster(deadband, lag, substeps))
