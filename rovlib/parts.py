"""The parts `rovlib.simulate` takes: the law it calls, the sensor the law reads, the thruster that acts.

`rovlib.simulate` is the one driver of the depth loop (continuous, or sampled with a zero-order hold); what differs
between experiments is a part passed in, as a system is to python-control's ``input_output_response`` or a leaf
system to Drake's ``Simulator``:

* the **law**: any object with the two methods of `Law`. `rovlib.LawCoefficients` (what `rovlib.Controller` and
  `rovlib.OpenLoop` reduce to) and `rovlib.smc.SlidingMode` are the book's laws;
* the **sensor**: `Sensor` (the depth with seeded Gaussian noise, the speed exact), `KalmanSpeed` (depth and speed
  from a steady-state Kalman filter, `rovlib.estimation.SpeedFilter`) or `DifferenceSpeed` (the speed as a finite
  difference of the measured depth). Only the exact `Sensor()` works in continuous time;
* the **actuator**: `Thruster`, by default ideal (the command clipped to the thrust limit), or with a deadband and
  a first-order lag.

Each part is a small frozen dataclass: it holds its parameters and is reusable; what changes during a run (the
filter's estimate, the previous depth of a difference) lives in the function `Sensor.estimator` returns for that run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Protocol, runtime_checkable

import numpy as np

from . import _validate
from ._validate import integer, nonnegative, number
from .estimation import SpeedFilter

__all__ = ["Law", "Sensor", "KalmanSpeed", "DifferenceSpeed", "Thruster"]


@runtime_checkable
class Law(Protocol):
    """What `rovlib.simulate` calls to close the loop: a thrust command and the rate of the law's integral state.

    A law is any object with these two methods (`rovlib.LawCoefficients`, `rovlib.smc.SlidingMode`). Each takes
    floats and returns a float; `thrust_command` must also accept arrays (the driver recomputes the command on the
    output grid from the stored states). A law that cannot follow every `rovlib.Reference` may add a method
    ``check_reference(reference)`` raising a ValueError naming ``reference``; the driver calls it before any work.
    """

    def thrust_command(self, z, w, integral, r, r_dot=0.0, r_ddot=0.0):
        """Thrust asked for, before any saturation [N].

        Parameters
        ----------
        z, w : float or ndarray
            Depth [m] and speed [m/s] the sensor reports.
        integral : float or ndarray
            The law's integral state [m s].
        r, r_dot, r_ddot : float or ndarray
            Reference depth [m], rate [m/s] and acceleration [m/s^2].

        Returns
        -------
        float or ndarray
            ``u_cmd`` [N].
        """

    def integral_rate(self, z, w, integral, r, u_cmd, u):
        """Time derivative of the integral state [m].

        Parameters
        ----------
        z, w, integral, r : float
            As in `thrust_command`.
        u_cmd : float
            The command [N].
        u : float
            The command clipped to the plant's thrust limit [N]: the saturation the controller knows, which a
            back-calculation anti-windup compares with `u_cmd` whatever the thruster then does.

        Returns
        -------
        float
            ``d integral / dt`` [m].
        """


@dataclass(frozen=True)
class Sensor:
    """The depth measured with seeded Gaussian noise at each sample; the speed measured exactly.

    ``Sensor()`` is the exact sensor, the only one of continuous time.

    Parameters
    ----------
    noise_std : float, optional
        Standard deviation of the depth noise, >= 0 [m]; default 0. Noise needs a sampled loop.
    seed : int, optional
        Seed of the noise generator (`numpy.random.default_rng`), an integer >= 0 or None; checked even when the
        noise is zero.

    Raises
    ------
    ValueError, TypeError
        If `noise_std` or `seed` is out of range or of the wrong type.
    """

    noise_std: float = 0.0
    seed: int | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "noise_std", nonnegative("noise_std", self.noise_std, "m"))
        object.__setattr__(self, "seed", _validate.seed("seed", self.seed))

    @property
    def exact(self) -> bool:
        """True if the law reads the true depth and speed (no noise, no estimator)."""
        return self.noise_std == 0.0 and type(self) is Sensor

    def depth_noise(self, samples: int) -> np.ndarray:
        """The noise added to the depth at each of `samples` samples [m] (zeros without noise)."""
        if self.noise_std > 0:
            return np.random.default_rng(self.seed).normal(0.0, self.noise_std, samples)
        return np.zeros(samples)

    def estimator(self, sample_time: float) -> Callable | None:
        """A fresh estimator for one run, or None: the law reads the noisy depth and the true speed.

        Parameters
        ----------
        sample_time : float
            The loop's sample time [s].

        Returns
        -------
        callable or None
            ``estimate(k, depth, speed, thrust) -> (depth_used, speed_used)``, called once per sample ``k`` with
            the measured (noisy) depth [m], the true speed [m/s] and the clipped command of the previous sample
            [N]; None for this sensor.
        """
        return None


@dataclass(frozen=True, kw_only=True)
class KalmanSpeed(Sensor):
    """Depth and speed estimated from the noisy depth by a steady-state Kalman filter.

    Each sample predicts with the previous clipped command minus the model's drag ``drag w|w|`` at the estimated
    speed (as the FLC cancels it), then corrects with the innovation: ``x = x_pred + L (y - z_pred)``.

    Parameters
    ----------
    filter : SpeedFilter
        The filter (`rovlib.estimation.speed_filter`); its sample time must be the loop's. Keyword-only, as is
        `drag`.
    drag : float, optional
        Drag the prediction subtracts, >= 0 [kg/m]; default 0 (the filter's double integrator alone).
    noise_std, seed
        As in `Sensor`.

    Raises
    ------
    TypeError
        If `filter` is not a SpeedFilter.
    ValueError
        If `drag`, `noise_std` or `seed` is out of range.
    """

    filter: SpeedFilter
    drag: float = 0.0

    def __post_init__(self) -> None:
        super().__post_init__()
        if not isinstance(self.filter, SpeedFilter):
            raise TypeError(f"filter must be a SpeedFilter (rovlib.estimation.speed_filter); got "
                            f"{type(self.filter).__name__}")
        object.__setattr__(self, "drag", nonnegative("drag", self.drag, "kg/m"))

    def estimator(self, sample_time: float) -> Callable:
        """A fresh filter state for one run; see `Sensor.estimator`.

        Raises
        ------
        ValueError
            If the filter was designed for another sample time.
        """
        if not math.isclose(self.filter.sample_time, sample_time, rel_tol=1e-9):
            raise ValueError(f"sensor: the Kalman filter was designed for sample_time = {self.filter.sample_time:g} "
                             f"s, not the loop's {sample_time:g} s; design it with speed_filter(model, "
                             f"{sample_time:g}, noise_std)")
        (a00, a01), (a10, a11) = np.asarray(self.filter.A, dtype=float).tolist()
        b0, b1 = np.asarray(self.filter.B, dtype=float).tolist()
        g0, g1 = np.asarray(self.filter.gain, dtype=float).tolist()
        drag = self.drag
        estimate = [0.0, 0.0]

        def kalman(k, depth, speed, thrust):
            z, w = estimate
            if k:
                force = thrust - drag * w * abs(w)
                z, w = a00 * z + a01 * w + b0 * force, a10 * z + a11 * w + b1 * force
            innovation = depth - z
            estimate[0], estimate[1] = z + g0 * innovation, w + g1 * innovation
            return estimate[0], estimate[1]

        return kalman


@dataclass(frozen=True)
class DifferenceSpeed(Sensor):
    """The noisy depth as measured, the speed as its backward difference ``(y_k - y_{k-1}) / T`` (0 at k = 0).

    Parameters
    ----------
    noise_std, seed
        As in `Sensor`.
    """

    def estimator(self, sample_time: float) -> Callable:
        """A fresh difference for one run; see `Sensor.estimator`."""
        previous = [0.0]

        def difference(k, depth, speed, thrust):
            rate = (depth - previous[0]) / sample_time if k else 0.0
            previous[0] = depth
            return depth, rate

        return difference


@dataclass(frozen=True)
class Thruster:
    """The actuator: a deadband, the thrust limit and a first-order lag between the command and the thrust.

    The command ``u_cmd`` passes the deadband (0 for ``|u_cmd| <= deadband``, ``u_cmd - deadband sign(u_cmd)``
    beyond), is clipped to the plant's thrust limit, and the thrust follows this target with
    ``lag u' = target - u`` from rest. ``Thruster()`` is the ideal actuator: the thrust is the clipped command.

    Parameters
    ----------
    deadband : float, optional
        Deadband half-width, >= 0 [N]; default 0.
    lag : float, optional
        Time constant, >= 0 [s]; default 0 (the thrust follows at once).
    substeps : int, optional
        In a sampled loop with a lag, each hold is split into this many substeps, in [1, 10 000]; over each the lag
        is advanced exactly and the plant by the exact constant-thrust step at the substep's mean thrust. Default
        10. In continuous time the lag is a fourth state of the integration.

    Raises
    ------
    ValueError, TypeError
        If a parameter is out of range or of the wrong type.
    """

    deadband: float = 0.0
    lag: float = 0.0
    substeps: int = 10

    def __post_init__(self) -> None:
        object.__setattr__(self, "deadband", nonnegative("deadband", self.deadband, "N"))
        object.__setattr__(self, "lag", number("lag", self.lag, "s", low=0.0, high=1e6))
        object.__setattr__(self, "substeps", integer("substeps", self.substeps, low=1, high=10_000))

    @property
    def ideal(self) -> bool:
        """True without deadband and lag: the thrust is the clipped command."""
        return self.deadband == 0.0 and self.lag == 0.0

    def target(self, u_cmd, thrust_max: float):
        """The thrust the command asks the thruster for: deadband, then the limit [N] (float or array)."""
        d = self.deadband
        if isinstance(u_cmd, float):
            if d:
                u_cmd = 0.0 if abs(u_cmd) <= d else u_cmd - math.copysign(d, u_cmd)
            return thrust_max if u_cmd > thrust_max else (-thrust_max if u_cmd < -thrust_max else u_cmd)
        u_cmd = np.asarray(u_cmd, dtype=float)
        if d:
            u_cmd = np.where(np.abs(u_cmd) <= d, 0.0, u_cmd - np.copysign(d, u_cmd))
        return np.minimum(np.maximum(u_cmd, -thrust_max), thrust_max)
