"""Sliding mode control of depth: the paper's "c and d unknown but bounded", taken at its word.

The plant is ``m z'' + c z'|z'| + d = u`` with the true m and c only known to lie in ranges around a model and
``|d| <= D``. With the depth error ``e = r - z`` (piecewise-constant r), the controller asks for the speed

    w_des = sat(lam e + k_i sigma, v_c),     sigma' = e  only while the sat is not active,

a straight line of slope ``lam`` towards the set point, capped at a cruise speed ``v_c`` below the speed limit, with
an integral that runs only near the set point (it cannot wind up during the cruise). The sliding variable is
``s = w - w_des`` and the law is::

    u = c_hat w|w| + m_hat a_des - K(w, a_des) sat(s / phi),     a_des = d(w_des)/dt,
    K = dc w**2 + dm |a_des| + D + eta m_max,

with ``c_hat, m_hat`` the centres of the ranges and ``dc, dm`` their half-widths. Then ``m s' = (c_hat - c) w|w| +
(m_hat - m) a_des - d - K sat(s/phi)``, and outside the boundary layer ``|s| > phi`` every admissible plant has
``s s' <= -eta |s|``: s reaches the layer in finite time and stays in it. `sliding_derivation` shows this with sympy.

The law is nonlinear in the state (the saturations, the state-dependent gain), so it cannot be written as
`rovlib.laws.LawCoefficients`; it is a `rovlib.parts.Law` of its own, which `rovlib.simulate` calls like any other
(continuous, or sampled with a zero-order hold, with any sensor and thruster). `simulate_smc` is that call, and the
result is a `rovlib.Response`, so `step_metrics` and the plotting functions take it unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ._validate import law_arguments, nonnegative, positive, real_sequence
from .references import Reference, Staircase
from .simulation import Response, simulate
from .vehicles import KGF, Vehicle, get_vehicle

__all__ = ["SlidingMode", "sliding_mode", "simulate_smc", "SlidingDerivation", "sliding_derivation"]


def _range(name: str, value) -> tuple[float, float]:
    low, high = real_sequence(name, value, "true/model ratio", min_length=2, max_length=2)
    if not (0 < low <= 1 <= high):
        raise ValueError(f"{name} must satisfy 0 < low <= 1 <= high (finite); got {value!r}")
    return low, high


@dataclass(frozen=True)
class SlidingMode:
    """A sliding mode depth controller with a speed-capped sliding surface and a boundary layer.

    Parameters
    ----------
    model : Vehicle or str
        The nominal vehicle; the true mass and drag lie in ``model * mass_range`` and ``model * drag_range``.
    lam : float
        Slope of the sliding surface near the set point, > 0 [1/s]: on the surface the error decays like
        ``exp(-lam t)`` (without integral action).
    cruise_speed : float
        Speed cap of the surface, > 0 [m/s]: far from the set point the vehicle is asked to cruise at it.
    boundary_layer : float
        Half-width phi of the boundary layer, > 0 [m/s]: inside ``|s| < phi`` the switching term is linear.
    mass_range, drag_range : (float, float), optional
        True/model ratio bounds ``(low, high)`` with ``low <= 1 <= high``; default (1, 1), an exact model.
    disturbance_max : float, optional
        Bound D on ``|d|`` [N], >= 0; default 0.
    eta : float, optional
        Reaching rate, > 0 [m/s^2]: outside the layer ``|s|`` shrinks at least this fast; default 0.05.
    k_integral : float, optional
        Gain of the conditional integral, >= 0 [1/s^2]; default 0 (none).

    Raises
    ------
    ValueError
        If a parameter is out of its range.

    Examples
    --------
    >>> import rovlib as rl
    >>> from rovlib.smc import SlidingMode
    >>> smc = SlidingMode(rl.SIRI, lam=0.5, cruise_speed=0.4, boundary_layer=0.05, drag_range=(0.7, 1.3))
    >>> round(smc.c_hat, 2), round(smc.drag_spread, 2)
    (72.5, 21.75)
    """

    model: Vehicle
    lam: float
    cruise_speed: float
    boundary_layer: float
    mass_range: tuple = (1.0, 1.0)
    drag_range: tuple = (1.0, 1.0)
    disturbance_max: float = 0.0
    eta: float = 0.05
    k_integral: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", get_vehicle(self.model, "model"))
        object.__setattr__(self, "lam", positive("lam", self.lam, "1/s"))
        object.__setattr__(self, "cruise_speed", positive("cruise_speed", self.cruise_speed, "m/s"))
        object.__setattr__(self, "boundary_layer", positive("boundary_layer", self.boundary_layer, "m/s"))
        object.__setattr__(self, "mass_range", _range("mass_range", self.mass_range))
        object.__setattr__(self, "drag_range", _range("drag_range", self.drag_range))
        object.__setattr__(self, "disturbance_max", nonnegative("disturbance_max", self.disturbance_max, "N"))
        object.__setattr__(self, "eta", positive("eta", self.eta, "m/s^2"))
        object.__setattr__(self, "k_integral", nonnegative("k_integral", self.k_integral, "1/s^2"))
        # The numbers the law multiplies by, computed once (the command runs at every step of the integrator).
        object.__setattr__(self, "_numbers", (self.lam, self.k_integral, self.cruise_speed, self.boundary_layer,
                                              self.c_hat, self.m_hat, self.drag_spread, self.mass_spread,
                                              self.disturbance_max + self.eta * self.mass_max))

    @property
    def m_hat(self) -> float:
        """Mass the law uses, the centre of the mass range [kg]."""
        return self.model.mass * sum(self.mass_range) / 2

    @property
    def c_hat(self) -> float:
        """Drag the law cancels, the centre of the drag range [kg/m]."""
        return self.model.drag * sum(self.drag_range) / 2

    @property
    def mass_spread(self) -> float:
        """Half-width of the mass range [kg]."""
        return self.model.mass * (self.mass_range[1] - self.mass_range[0]) / 2

    @property
    def drag_spread(self) -> float:
        """Half-width of the drag range [kg/m]."""
        return self.model.drag * (self.drag_range[1] - self.drag_range[0]) / 2

    @property
    def mass_max(self) -> float:
        """Largest admissible mass [kg]."""
        return self.model.mass * self.mass_range[1]

    @property
    def knee(self) -> float:
        """Depth error below which the surface is linear, ``cruise_speed / lam`` [m] (without integral)."""
        return self.cruise_speed / self.lam

    @property
    def law(self) -> SlidingMode:
        """The law `rovlib.simulate` calls: the controller itself (a `rovlib.parts.Law`)."""
        return self

    @property
    def time_scale(self) -> float:
        """Time constant of the error on the surface, ``1/lam`` [s]: what the samples must resolve."""
        return 1.0 / self.lam

    def command(self, z, w, sigma, r):
        """Thrust command and the surface quantities at one state.

        Parameters
        ----------
        z, w : float
            Measured depth [m] and speed [m/s].
        sigma : float
            Conditional integral of ``r - z`` [m s].
        r : float
            Reference depth [m].

        Returns
        -------
        (u_cmd, s, sigma_rate) : tuple of float
            Thrust before saturation [N], sliding variable [m/s] and ``d sigma/dt`` [m].
        """
        lam, k_integral, cruise, layer, c_hat, m_hat, drag_spread, mass_spread, floor = self._numbers
        e = r - z
        v = lam * e + k_integral * sigma
        linear = abs(v) < cruise
        w_des = v if linear else math.copysign(cruise, v)
        a_des = (k_integral * e - lam * w) if linear else 0.0
        s = w - w_des
        gain = drag_spread * w * w + mass_spread * abs(a_des) + floor
        switching = s / layer
        switching = -1.0 if switching < -1.0 else (1.0 if switching > 1.0 else switching)
        u = c_hat * w * abs(w) + m_hat * a_des - gain * switching
        return u, s, (e if linear else 0.0)

    def thrust_command(self, z, w, integral, r, r_dot=0.0, r_ddot=0.0):
        """Thrust before saturation [N], the `rovlib.parts.Law` method; `r_dot` and `r_ddot` must be zero.

        Parameters
        ----------
        z, w : float or array_like
            Measured depth [m] and speed [m/s].
        integral : float or array_like
            Conditional integral sigma [m s].
        r, r_dot, r_ddot : float or array_like
            Reference depth [m], rate [m/s] and acceleration [m/s^2] (a piecewise-constant reference has none).

        Returns
        -------
        float or ndarray
            ``u_cmd`` [N], an array for array arguments.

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
        if isinstance(w, float):
            return self.command(z, w, integral, r)[0]
        arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (z, w, integral, r)))
        return np.array([self.command(*x)[0] for x in zip(*(a.ravel().tolist() for a in arrays))]).reshape(
            arrays[0].shape)

    def integral_rate(self, z, w, integral, r, u_cmd, u):
        """``d sigma/dt`` [m]: the error while the surface is linear, 0 while the speed is capped."""
        e = r - z
        return e if abs(self.lam * e + self.k_integral * integral) < self.cruise_speed else 0.0

    def check_reference(self, reference: Reference) -> None:
        """Refuse a reference the law cannot follow: it has no feedforward of r' and r''.

        Raises
        ------
        ValueError
            If `reference` is not piecewise constant (a step or a staircase).
        """
        if not isinstance(reference, Staircase):
            raise ValueError(f"reference must be piecewise constant (rl.step or rl.staircase) for a SlidingMode, "
                             f"whose surface has no feedforward of r' and r''; got a {type(reference).__name__}")


def sliding_mode(vehicle: Vehicle | str, *, mass_range=(0.8, 1.2), drag_range=(0.7, 1.3),
                 disturbance_max: float = 0.3 * KGF, boundary_layer: float = 0.03, eta: float = 0.05,
                 integral_ratio: float = 0.01) -> SlidingMode:
    """A sliding mode design for a vehicle, from its limits and the uncertainty it must tolerate.

    The cruise speed keeps the peak speed (cruise plus the boundary layer) 5 % under the speed limit and the
    cruise thrust of the heaviest-drag plant under 60 % of the thrust limit. The slope lam lets the heaviest plant
    brake from the cruise speed with half of the thrust it has left, and the integral gain is ``integral_ratio *
    lam**2``: its pole near ``-integral_ratio * lam`` is slow next to lam, so the overshoot it causes stays small.

    Parameters
    ----------
    vehicle : Vehicle or str
        The nominal vehicle (its limits and the centre of the ranges).
    mass_range, drag_range : (float, float), optional
        True/model ratio bounds; default (0.8, 1.2) and (0.7, 1.3).
    disturbance_max : float, optional
        Bound on the constant or slow disturbance [N], >= 0; default 0.3 kgf.
    boundary_layer : float, optional
        Boundary layer half-width [m/s], > 0; default 0.03.
    eta : float, optional
        Reaching rate [m/s^2], > 0; default 0.05.
    integral_ratio : float, optional
        ``k_integral / lam**2``, >= 0; default 0.01.

    Returns
    -------
    SlidingMode

    Raises
    ------
    ValueError
        If a parameter is out of range or the speed limit leaves no room for the boundary layer.
    """
    vehicle = get_vehicle(vehicle)
    mass_range, drag_range = _range("mass_range", mass_range), _range("drag_range", drag_range)
    boundary_layer = positive("boundary_layer", boundary_layer, "m/s")
    integral_ratio = nonnegative("integral_ratio", integral_ratio)
    disturbance_max = nonnegative("disturbance_max", disturbance_max, "N")
    eta = positive("eta", eta, "m/s^2")
    drag_max, drag_min = vehicle.drag * drag_range[1], vehicle.drag * drag_range[0]
    cruise = min(0.95 * vehicle.speed_max - boundary_layer, math.sqrt(0.6 * vehicle.thrust_max / drag_max))
    if cruise <= 0:
        raise ValueError(f"boundary_layer must be below 95 % of the speed limit ({vehicle.speed_max} m/s); got "
                         f"{boundary_layer!r}")
    mass_max = vehicle.mass * mass_range[1]
    spare = vehicle.thrust_max - disturbance_max - eta * mass_max
    lam = 0.5 * (spare + drag_min * cruise**2) / (mass_max * cruise)
    if lam <= 0:
        raise ValueError("disturbance_max and eta leave no thrust to brake with; lower them")
    return SlidingMode(vehicle, lam=lam, cruise_speed=cruise, boundary_layer=boundary_layer, mass_range=mass_range,
                       drag_range=drag_range, disturbance_max=disturbance_max, eta=eta,
                       k_integral=integral_ratio * lam**2)


def simulate_smc(vehicle: Vehicle | str, controller: SlidingMode, reference: Reference | float, t_final: float,
                 *, sample_time: float | None = None, noise_std: float = 0.0, seed: int | None = None,
                 disturbance: float = 0.0, dt: float = 0.05) -> Response:
    """Simulate the heave plant under a sliding mode controller: `rovlib.simulate` with the SMC as the law.

    Parameters
    ----------
    vehicle : Vehicle or str
        The true plant.
    controller : SlidingMode
        The controller.
    reference : Reference or float
        Piecewise-constant depth reference (a step or a staircase); a number is a step at t = 0 [m].
    t_final : float
        Run length, > 0 [s].
    sample_time : float, optional
        If given (> 0 [s], at most ``min(t_final/20, 1/lam)``), the controller samples every `sample_time` and
        holds its thrust; the plant is advanced exactly over each hold. Default None: continuous time.
    noise_std : float, optional
        Standard deviation of Gaussian noise on the measured depth [m], >= 0; needs `sample_time`.
    seed : int, optional
        Seed of the noise generator.
    disturbance : float or callable, optional
        Disturbance force d [N], as in `rovlib.simulate`.
    dt : float, optional
        Output grid spacing in continuous time, > 0 [s], at most ``min(t_final/20, 1/(4 lam))``; default 0.05.

    Returns
    -------
    Response
        As `rovlib.simulate`; `integral` holds the conditional integral sigma [m s].

    Raises
    ------
    TypeError
        If `controller` is not a `SlidingMode`.
    ValueError
        If an argument is out of range, the reference is not piecewise constant, or the run diverges.

    Notes
    -----
    In continuous time the loop is integrated at tolerances 1e-9 (the boundary layer keeps the law continuous in s).
    """
    if not isinstance(controller, SlidingMode):
        raise TypeError(f"controller must be a SlidingMode; got {type(controller).__name__}")
    return simulate(get_vehicle(vehicle, "vehicle"), controller, reference, t_final, sample_time=sample_time, noise_std=noise_std,
                    seed=seed, disturbance=disturbance, dt=dt, rtol=1e-9, atol=1e-9)


@dataclass(frozen=True)
class SlidingDerivation:
    """The sliding mode law and its reaching condition, derived with sympy.

    Attributes
    ----------
    law : sympy.Expr
        ``u`` in terms of w, a_des, s and the bounds.
    sdot : sympy.Expr
        ``m s'`` after substituting the law into the plant (``s = w - w_des``).
    gain : sympy.Expr
        The switching gain K.
    margin : sympy.Expr
        ``-(m s') sign(s) - eta m`` outside the layer, written as ``K - (what the uncertainty can push)``: a sum of
        terms that are each >= 0 for every admissible plant.
    symbols : dict
        The sympy symbols by name.
    """

    law: sp.Expr
    sdot: sp.Expr
    gain: sp.Expr
    margin: sp.Expr
    symbols: dict


def sliding_derivation() -> SlidingDerivation:
    """Derive the law, ``m s'`` on the closed loop, and the reaching margin outside the boundary layer.

    Returns
    -------
    SlidingDerivation

    Notes
    -----
    With ``m = m_hat + dm_t`` and ``c = c_hat + dc_t`` (``|dm_t| <= dm``, ``|dc_t| <= dc``), ``|d| <= D``, and
    ``s > phi`` (so ``sat = 1``; ``s < -phi`` mirrors it), ``m s' = -dc_t w|w| - dm_t a_des - d - K`` and the margin
    ``-m s' - eta m`` equals ``(dc w**2 + dc_t w|w|) + (dm |a_des| + dm_t a_des) + (D + d) + eta (m_max - m)``:
    each bracket is >= 0, so ``s s' <= -eta |s|``.

    Examples
    --------
    >>> from rovlib.smc import sliding_derivation
    >>> d = sliding_derivation()
    >>> sorted(str(s) for s in d.gain.free_symbols)
    ['D', 'Delta_c', 'Delta_m', 'a', 'eta', 'm_max', 'w']
    """
    w, a, s, phi = sp.symbols("w a s phi", real=True)
    m_hat, c_hat, dm, dc, D, eta, m_max = sp.symbols("mhat chat Delta_m Delta_c D eta m_max", positive=True)
    dm_t, dc_t, d = sp.symbols("delta_m delta_c d", real=True)
    gain = dc * w**2 + dm * sp.Abs(a) + D + eta * m_max
    sat = sp.Function("sat")(s / phi)
    law = c_hat * w * sp.Abs(w) + m_hat * a - gain * sat
    m, c = m_hat + dm_t, c_hat + dc_t
    # m w' = u - c w|w| - d and s' = w' - a, so m s' = u - c w|w| - d - m a.
    sdot = sp.expand(law - c * w * sp.Abs(w) - d - m * a)
    outside = sdot.subs(sat, 1)
    margin = sp.expand(-outside - eta * m)
    return SlidingDerivation(law=law, sdot=sdot, gain=gain, margin=margin,
                             symbols={str(x): x for x in (w, a, s, phi, m_hat, c_hat, dm, dc, D, eta, m_max, dm_t,
                                                          dc_t, d)})
