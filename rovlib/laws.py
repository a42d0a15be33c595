"""Control laws: the feedback-linearizing controller (FLC), its outer loops, and the coefficients they reduce to.

The architecture is the paper's Figure 1 with its signs corrected. With the tracking error ``e = r - z`` (depth z
positive downwards, ``w = z'``) and the model ``(m_hat, c_hat)`` the controller believes, the FLC is::

    u_FL = c_hat w|w| + m_hat (r'' + 2 lam (r' - w) + lam**2 (r - z))

which, when the model is exact, leaves the error dynamics ``e'' + 2 lam e' + lam**2 e = -v/m``: a critically damped
loop with both poles at ``-lam``, driven by the outer-loop signal ``v``. The outer loop adds ``v`` to ``u_FL``:

* none: ``v = 0``;
* `PID` on the error: ``v = kp e + ki int(e) dt + kd e'`` with ``e' = r' - w``;
* `StateFeedback` on the augmented error state ``x_a = [z - r, w - r', int(r - z) dt]``: ``v = -K x_a``.

The applied thrust is ``u = clip(u_FL + v, -thrust_max, thrust_max)``.

The reference's rate ``r'`` and acceleration ``r''`` are the ones the `rovlib.references.Reference` states: a
smooth reference (`rovlib.trajectory`) feeds them forward, so that with an exact model and no saturation the depth
follows ``r`` exactly. A step or a staircase has ``r' = r'' = 0`` between its jumps and nothing is fed forward at
a jump (the impulse of a differentiated jump is never applied): the speed terms then act on the measured ``w``
alone, and the response is the one of `rovlib.closed_loop_transfer`.

Every law reduces to one set of numbers, `LawCoefficients`::

    u_cmd = constant + c_hat w|w| + m_hat r'' + k_error (r - z) + k_speed (r' - w) + k_integral int(r - z) dt
    d/dt int(r - z) dt = (r - z) + k_antiwindup (u - u_cmd)

`Controller.law` and `OpenLoop.law` compute them once; the command, the simulator (continuous and sampled) and the
JavaScript labs all read them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ._validate import boolean, finite_array, flc_gain, law_arguments, nonnegative, number, one_of
from .vehicles import get_vehicle

if TYPE_CHECKING:
    from .vehicles import Vehicle

__all__ = ["LawCoefficients", "PID", "StateFeedback", "Controller", "OpenLoop"]


@dataclass(frozen=True)
class LawCoefficients:
    """The thrust law as numbers: what every controller in `rovlib.laws` reduces to.

    ``u_cmd = constant + c_hat w|w| + m_hat r'' + k_error (r - z) + k_speed (r' - w) + k_integral int(r - z) dt``
    and ``d/dt int(r - z) dt = (r - z) + k_antiwindup (u - u_cmd)``.

    Attributes
    ----------
    constant : float
        Constant thrust [N] (`OpenLoop`; 0 for a `Controller`).
    c_hat : float
        Drag the law cancels [kg/m].
    m_hat : float
        Mass that multiplies the reference acceleration (feedforward) [kg].
    k_error : float
        Gain on the depth error ``r - z`` [N/m]: FLC and outer loop summed.
    k_speed : float
        Gain on the speed error ``r' - w`` [N s/m]: FLC and outer loop summed.
    k_integral : float
        Gain on ``int(r - z) dt`` [N/(m s)].
    k_antiwindup : float
        Back-calculation gain of the integrator, >= 0 [m/N] (0 without anti-windup).

    Raises
    ------
    ValueError
        If a coefficient is not finite, or `k_antiwindup` is negative.
    TypeError
        If a coefficient is not a real number.

    Examples
    --------
    >>> import rovlib as rl
    >>> law = rl.Controller(rl.SIRI, 0.1).law
    >>> round(law.k_error, 4), round(law.k_speed, 3)
    (1.2328, 24.655)
    """

    constant: float = 0.0
    c_hat: float = 0.0
    m_hat: float = 0.0
    k_error: float = 0.0
    k_speed: float = 0.0
    k_integral: float = 0.0
    k_antiwindup: float = 0.0

    def __post_init__(self) -> None:
        for name, unit in (("constant", "N"), ("c_hat", "kg/m"), ("m_hat", "kg"), ("k_error", "N/m"),
                           ("k_speed", "N s/m"), ("k_integral", "N/(m s)")):
            object.__setattr__(self, name, number(name, getattr(self, name), unit))
        object.__setattr__(self, "k_antiwindup", nonnegative("k_antiwindup", self.k_antiwindup, "m/N"))

    def thrust_command(self, z, w, integral, r, r_dot=0.0, r_ddot=0.0):
        """Thrust the law asks for, before saturation [N].

        Parameters
        ----------
        z, w : float or array_like
            Measured depth [m] and vertical speed [m/s].
        integral : float or array_like
            Integral of ``r - z`` [m s].
        r, r_dot, r_ddot : float or array_like
            Reference depth [m], rate [m/s] and acceleration [m/s^2].

        Returns
        -------
        float or ndarray
            ``u_cmd`` [N]: a float for float arguments, an array otherwise.

        Raises
        ------
        ValueError
            If an argument is not finite.
        TypeError
            If an argument is not real.
        """
        law_arguments(z, w, integral, r, r_dot, r_ddot)
        return self._thrust_command(z, w, integral, r, r_dot, r_ddot)

    def _thrust_command(self, z, w, integral, r, r_dot=0.0, r_ddot=0.0):
        """`thrust_command` without the check of its arguments: what the simulators call, on their own states."""
        if not isinstance(w, float):
            z, w, integral, r, r_dot, r_ddot = (np.asarray(x, dtype=float) for x in (z, w, integral, r, r_dot,
                                                                                     r_ddot))
        return (self.constant + self.c_hat * w * abs(w) + self.m_hat * r_ddot + self.k_error * (r - z)
                + self.k_speed * (r_dot - w) + self.k_integral * integral)

    def integral_rate(self, z, w, integral, r, u_cmd, u):
        """Rate of the integral state, ``(r - z) + k_antiwindup (u - u_cmd)`` [m].

        Parameters
        ----------
        z, w, integral, r : float or array_like
            Measured depth [m], speed [m/s], integral [m s] and reference depth [m].
        u_cmd, u : float or array_like
            The command and the command clipped to the thrust limit [N].

        Returns
        -------
        float or ndarray
            ``d/dt int(r - z) dt`` [m].
        """
        return (r - z) + self.k_antiwindup * (u - u_cmd)


@dataclass(frozen=True)
class PID:
    """Parallel PID outer loop on the depth error ``e = r - z``.

    ``v = kp e + ki int(e) dt + kd e'`` [N], ``e' = r' - w``.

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
    TypeError
        If a gain is not a real number.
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

    @property
    def law(self) -> LawCoefficients:
        """The outer loop's share of the law: ``k_error = kp``, ``k_speed = kd``, ``k_integral = ki``."""
        return LawCoefficients(k_error=self.kp, k_speed=self.kd, k_integral=self.ki)


@dataclass(frozen=True)
class StateFeedback:
    """State feedback on the augmented error state: ``v = -K x_a`` [N].

    ``x_a = [z - r, w - r', int(r - z) dt]``: the states of ``augment(error_model(vehicle, lam))``.

    Parameters
    ----------
    K : array_like, shape (3,)
        Gains on depth error [N/m], speed error [N s/m] and the integral state [N/(m s)]. A stabilizing design
        has ``K[2] < 0``: the integral of ``r - z`` pushes the vehicle towards the set point.

    Raises
    ------
    ValueError
        If `K` does not have three finite entries.
    TypeError
        If `K` is not an array of real numbers.
    """

    K: np.ndarray

    def __post_init__(self) -> None:
        gains = finite_array("K", self.K, shape=(3,), unit="N/m, N s/m, N/(m s)", ravel=True)
        gains.setflags(write=False)
        object.__setattr__(self, "K", gains)

    @property
    def law(self) -> LawCoefficients:
        """The outer loop's share of the law: ``k_error = K[0]``, ``k_speed = K[1]``, ``k_integral = -K[2]``."""
        return LawCoefficients(k_error=float(self.K[0]), k_speed=float(self.K[1]), k_integral=-float(self.K[2]))


@dataclass(frozen=True)
class OpenLoop:
    """Constant thrust, no feedback: for open-loop experiments.

    Parameters
    ----------
    thrust : float
        Commanded thrust, positive downwards [N]. It is still clipped to the plant's `thrust_max`.

    Raises
    ------
    ValueError
        If `thrust` is not finite.
    TypeError
        If `thrust` is not a real number.
    """

    thrust: float
    law: LawCoefficients = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        thrust = number("thrust", self.thrust, "N")
        object.__setattr__(self, "thrust", thrust)
        object.__setattr__(self, "law", LawCoefficients(constant=thrust))

    def thrust_command(self, z, w, integral, r, r_dot=0.0, r_ddot=0.0):
        """The constant thrust, shaped like `z` [N]; the other arguments are ignored."""
        return self.law.thrust_command(z, w, integral, r, r_dot, r_ddot)


@dataclass(frozen=True)
class Controller:
    """Feedback-linearizing depth controller with an optional linear outer loop.

    Parameters
    ----------
    model : Vehicle or str
        The controller's model of the vehicle: the mass and drag the FLC cancels (``m_hat``, ``c_hat``). The plant
        is the first argument of `rovlib.simulate`; pass another vehicle there to study model mismatch.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s]: both error poles sit at ``-lam``.
    outer : PID, StateFeedback or None, optional
        Outer loop whose output v [N] is added to the FLC thrust.
    anti_windup : bool, optional
        If True, the integrator uses back-calculation while the thrust saturates:
        ``d/dt int = e + (u - u_cmd) / (k_i T_t)`` with ``T_t = sqrt(Ti Td)`` (``Ti`` when there is no derivative
        action, ``1/lam`` when there is no proportional action). Default False, as in the paper.
    sign : {"corrected", "printed"}, optional
        ``"corrected"`` (default) is the law of `rovlib.laws`. ``"printed"`` is the paper's Eq. 5 as printed,
        ``u_FL = c_hat w|w| + m_hat (r'' - 2 lam (r' - w) - lam**2 (r - z))``, kept to show that it diverges.

    Attributes
    ----------
    law : LawCoefficients
        The law as numbers, computed once: FLC and outer-loop gains summed, and the anti-windup gain.

    Raises
    ------
    ValueError
        If `lam` is not in [1e-6, 100], `sign` is unknown, or a vehicle name is unknown.
    TypeError
        If `outer` is of an unknown type, `model` is neither a Vehicle nor a name, or `anti_windup` is not a bool.

    Examples
    --------
    >>> import rovlib as rl
    >>> c = rl.Controller(rl.RRC, 0.1, rl.PID(kp=1.0, ki=0.1))
    >>> round(c.law.k_error, 3), round(c.law.k_integral, 3)
    (2.15, 0.1)
    """

    model: Vehicle
    lam: float
    outer: PID | StateFeedback | None = None
    anti_windup: bool = False
    sign: str = "corrected"
    law: LawCoefficients = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", get_vehicle(self.model, "model"))
        object.__setattr__(self, "lam", flc_gain(self.lam))
        one_of("sign", self.sign, ("corrected", "printed"))
        boolean("anti_windup", self.anti_windup)
        if self.outer is not None and not isinstance(self.outer, (PID, StateFeedback)):
            raise TypeError(f"outer must be None, a PID or a StateFeedback; got {type(self.outer).__name__}")
        object.__setattr__(self, "law", self._coefficients())

    def _coefficients(self) -> LawCoefficients:
        outer = self.outer.law if self.outer is not None else LawCoefficients()
        k = 1.0 if self.sign == "corrected" else -1.0
        m, lam = self.model.mass, self.lam
        return LawCoefficients(constant=0.0, c_hat=self.model.drag, m_hat=m,
                               k_error=k * m * lam**2 + outer.k_error, k_speed=k * 2.0 * m * lam + outer.k_speed,
                               k_integral=outer.k_integral, k_antiwindup=self._antiwindup_gain(outer))

    def _antiwindup_gain(self, outer: LawCoefficients) -> float:
        """``1 / (k_i T_t)`` [m/N] with the outer loop's gains, or 0 without anti-windup or integral action."""
        kp, kd, ki = outer.k_error, outer.k_speed, outer.k_integral
        if not self.anti_windup or ki <= 0:
            return 0.0
        if kp <= 0:
            tracking_time = 1.0 / self.lam
        else:
            integral_time, derivative_time = kp / ki, kd / kp
            tracking_time = math.sqrt(integral_time * derivative_time) if derivative_time > 0 else integral_time
        return 1.0 / (ki * tracking_time)

    def thrust_command(self, z, w, integral, r, r_dot=0.0, r_ddot=0.0):
        """Thrust the controller asks for, before saturation [N]: ``self.law.thrust_command(...)``.

        Parameters
        ----------
        z, w : float or array_like
            Measured depth [m] and vertical speed [m/s].
        integral : float or array_like
            Integral of ``r - z`` [m s].
        r, r_dot, r_ddot : float or array_like
            Reference depth [m], rate [m/s] and acceleration [m/s^2]; zero rate and acceleration for steps.

        Returns
        -------
        float or ndarray
            ``u_FL + v`` [N].
        """
        return self.law.thrust_command(z, w, integral, r, r_dot, r_ddot)
