"""Control laws: the feedback-linearizing controller (FLC) and its outer loops.

The architecture is the paper's Figure 1 with its signs corrected. With the tracking error ``e = r - z`` (depth z
positive downwards) and the model ``(m_hat, c_hat)`` the controller believes, the FLC is::

    u_FL = c_hat z'|z'| + m_hat (r'' + 2 lam (r' - z') + lam**2 (r - z))

which, when the model is exact, leaves the error dynamics ``e'' + 2 lam e' + lam**2 e = -v/m``: a critically damped
loop with both poles at ``-lam``, driven by the outer-loop signal ``v``. The outer loop adds ``v`` to ``u_FL``:

* none: ``v = 0``;
* `PID` on the error: ``v = kp e + ki int(e) dt + kd e'``;
* `StateFeedback` on the augmented error state ``x_a = [z - r, z' - r', int(r - z) dt]``: ``v = -K x_a``.

The applied thrust is ``u = clip(u_FL + v, -thrust_max, thrust_max)``. References are piecewise constant, so
``r' = r'' = 0`` and the derivative terms use the measured speed ``z'``, never a differentiated reference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._validate import finite_array, nonnegative, positive
from .vehicles import Vehicle, get_vehicle

__all__ = ["PID", "StateFeedback", "Controller", "OpenLoop"]


@dataclass(frozen=True)
class PID:
    """Parallel PID outer loop on the depth error ``e = r - z``.

    ``v = kp e + ki int(e) dt + kd e'`` [N].

    Parameters
    ----------
    kp : float
        Proportional gain [N/m], >= 0.
    ki : float
        Integral gain [N/(m s)], >= 0.
    kd : float
        Derivative gain [N s/m], >= 0.

    Raises
    ------
    ValueError
        If a gain is negative or not finite.
    """

    kp: float
    ki: float = 0.0
    kd: float = 0.0

    def __post_init__(self) -> None:
        for name, unit in (("kp", "N/m"), ("ki", "N/(m s)"), ("kd", "N s/m")):
            object.__setattr__(self, name, nonnegative(name, getattr(self, name), unit))

    @property
    def integral_time(self) -> float:
        """Ti = kp / ki [s] (infinite without integral action)."""
        return self.kp / self.ki if self.ki > 0 else math.inf

    @property
    def derivative_time(self) -> float:
        """Td = kd / kp [s] (zero without proportional action)."""
        return self.kd / self.kp if self.kp > 0 else 0.0


@dataclass(frozen=True)
class StateFeedback:
    """State feedback on the augmented error state: ``v = -K x_a`` [N].

    ``x_a = [z - r, z' - r', int(r - z) dt]``: the states of ``augment(error_model(vehicle, lam))``.

    Parameters
    ----------
    K : array_like, shape (3,)
        Gains on depth error [N/m], speed error [N s/m] and the integral state [N/(m s)]. A stabilizing design
        has ``K[2] < 0``: the integral of ``r - z`` pushes the vehicle towards the set point.

    Raises
    ------
    ValueError
        If `K` does not have three finite entries.
    """

    K: np.ndarray

    def __post_init__(self) -> None:
        gains = finite_array("K", np.ravel(np.asarray(self.K, dtype=float)), shape=(3,))
        gains.setflags(write=False)
        object.__setattr__(self, "K", gains)


@dataclass(frozen=True)
class OpenLoop:
    """Constant thrust, no feedback: for open-loop experiments.

    Parameters
    ----------
    thrust : float
        Commanded thrust, positive downwards [N]. It is still clipped to the vehicle's `thrust_max`.
    """

    thrust: float

    def __post_init__(self) -> None:
        thrust = float(self.thrust)
        if not math.isfinite(thrust):
            raise ValueError(f"thrust must be a finite number [N]; got {self.thrust!r}")
        object.__setattr__(self, "thrust", thrust)

    def thrust_command(self, z, w, integral, r):
        """The constant thrust, shaped like `z` [N]; the other arguments are ignored."""
        return np.full(np.shape(z), self.thrust)


@dataclass(frozen=True)
class Controller:
    """Feedback-linearizing depth controller with an optional linear outer loop.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle the controller is designed for. It is the default `model`.
    lam : float
        FLC gain lambda > 0 [1/s]: both error poles sit at ``-lam``.
    outer : PID, StateFeedback or None, optional
        Outer loop whose output v [N] is added to the FLC thrust.
    model : Vehicle or str, optional
        The mass and drag the FLC cancels (``m_hat``, ``c_hat``); default `vehicle`. Pass another vehicle to study
        model mismatch.
    anti_windup : bool, optional
        If True, the integrator uses back-calculation while the thrust saturates:
        ``d/dt int = e + (u - u_cmd) / (k_i T_t)`` with ``T_t = sqrt(Ti Td)`` (``Ti`` when there is no derivative
        action). Default False, as in the paper.
    sign : {"corrected", "printed"}, optional
        ``"corrected"`` (default) is the law above. ``"printed"`` is the paper's Eq. 5 as printed,
        ``u_FL = c_hat z'|z'| + m_hat (r'' - 2 lam (r' - z') - lam**2 (r - z))``, kept to show that it diverges.

    Raises
    ------
    ValueError
        If `lam` is not > 0, `outer` is of an unknown type, `sign` is unknown, or a vehicle name is unknown.

    Notes
    -----
    Both outer loops reduce, for piecewise-constant references, to the same three gains on ``r - z``, ``-z'`` and
    the integral of ``r - z``: `PID` gives ``(kp, kd, ki)`` and `StateFeedback` gives ``(K[0], K[1], -K[2])``.
    `gains` holds them, so the simulator needs one code path.
    """

    vehicle: Vehicle
    lam: float
    outer: PID | StateFeedback | None = None
    model: Vehicle | None = None
    anti_windup: bool = False
    sign: str = "corrected"
    gains: tuple[float, float, float] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "vehicle", get_vehicle(self.vehicle))
        object.__setattr__(self, "model", get_vehicle(self.model) if self.model is not None else self.vehicle)
        object.__setattr__(self, "lam", positive("lam", self.lam, "1/s"))
        if self.sign not in ("corrected", "printed"):
            raise ValueError(f"sign must be 'corrected' or 'printed'; got {self.sign!r}")
        outer = self.outer
        if outer is None:
            gains = (0.0, 0.0, 0.0)
        elif isinstance(outer, PID):
            gains = (outer.kp, outer.kd, outer.ki)
        elif isinstance(outer, StateFeedback):
            gains = (float(outer.K[0]), float(outer.K[1]), -float(outer.K[2]))
        else:
            raise ValueError(f"outer must be None, a PID or a StateFeedback; got {type(outer).__name__}")
        object.__setattr__(self, "gains", gains)

    @property
    def flc_gains(self) -> tuple[float, float]:
        """FLC feedback on ``r - z`` and on ``-z'``: ``(m_hat lam**2, 2 m_hat lam)``, negated for the printed sign."""
        k = 1.0 if self.sign == "corrected" else -1.0
        return k * self.model.mass * self.lam**2, k * 2.0 * self.model.mass * self.lam

    @property
    def tracking_time(self) -> float:
        """Back-calculation time constant T_t [s] (infinite when there is no integral action)."""
        kp, kd, ki = self.gains
        if ki <= 0 or kp <= 0:
            return math.inf if ki <= 0 else 1.0 / self.lam
        integral_time, derivative_time = kp / ki, kd / kp
        return math.sqrt(integral_time * derivative_time) if derivative_time > 0 else integral_time

    def thrust_command(self, z, w, integral, r):
        """Thrust the controller asks for, before saturation [N].

        Parameters
        ----------
        z, w : float or array_like
            Measured depth [m] and vertical speed [m/s].
        integral : float or array_like
            Integral of ``r - z`` [m s].
        r : float or array_like
            Reference depth [m] (piecewise constant: ``r' = r'' = 0``).

        Returns
        -------
        float or ndarray
            ``u_FL + v`` [N].
        """
        kp, kd, ki = self.gains
        k_e, k_w = self.flc_gains
        w = np.asarray(w, dtype=float)
        return self.model.drag * w * np.abs(w) + (k_e + kp) * (r - z) - (k_w + kd) * w + ki * integral
