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
`rovlib.laws.LawCoefficients`; `simulate_smc` runs it on the same plant as `rovlib.simulate`, in continuous time or
sampled with a zero-order hold (the exact constant-thrust step of `rovlib.simulation`), with the same noise model,
and returns a `rovlib.Response`, so `step_metrics` and the plotting functions take it unchanged.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, fields

import numpy as np
import sympy as sp
from scipy.integrate import ODEintWarning, odeint

from ._validate import nonnegative, positive, real_sequence
from .references import Reference, step
from .simulation import Response, _heave_step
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
        e = r - z
        v = self.lam * e + self.k_integral * sigma
        linear = abs(v) < self.cruise_speed
        w_des = v if linear else math.copysign(self.cruise_speed, v)
        a_des = (self.k_integral * e - self.lam * w) if linear else 0.0
        s = w - w_des
        gain = (self.drag_spread * w * w + self.mass_spread * abs(a_des) + self.disturbance_max
                + self.eta * self.mass_max)
        switching = s / self.boundary_layer
        switching = max(-1.0, min(1.0, switching))
        u = self.c_hat * w * abs(w) + self.m_hat * a_des - gain * switching
        return u, s, (e if linear else 0.0)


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


def _response(**values) -> Response:
    names = {f.name for f in fields(Response)}
    return Response(**{k: v for k, v in values.items() if k in names})


def simulate_smc(vehicle: Vehicle | str, controller: SlidingMode, reference: Reference | float, t_final: float,
                 *, sample_time: float | None = None, noise_std: float = 0.0, seed: int | None = None,
                 disturbance: float = 0.0, dt: float = 0.05) -> Response:
    """Simulate the heave plant under a sliding mode controller.

    Parameters
    ----------
    vehicle : Vehicle or str
        The true plant.
    controller : SlidingMode
        The controller.
    reference : Reference or float
        Piecewise-constant depth reference; a number is a step at t = 0 [m].
    t_final : float
        Run length, > 0 [s].
    sample_time : float, optional
        If given (> 0 [s]), the controller samples every `sample_time` and holds its thrust; the plant is advanced
        exactly over each hold. Default None: continuous time.
    noise_std : float, optional
        Standard deviation of Gaussian noise on the measured depth [m], >= 0; needs `sample_time`.
    seed : int, optional
        Seed of the noise generator.
    disturbance : float, optional
        Constant disturbance force d [N].
    dt : float, optional
        Output grid spacing in continuous time, > 0 [s]; default 0.05.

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
    In continuous time the closed loop is integrated with LSODA (`scipy.integrate.odeint`, tolerances 1e-9) and
    restarted at every break of the reference; the boundary layer keeps the law continuous in s. The sampled loop
    is the one of `rovlib.simulate`: the same exact constant-thrust step of the heave equation and the same noise
    model (seeded Gaussian noise on the measured depth; the speed is measured without noise).
    """
    vehicle = get_vehicle(vehicle)
    if not isinstance(controller, SlidingMode):
        raise TypeError(f"controller must be a SlidingMode; got {type(controller).__name__}")
    t_final = positive("t_final", t_final, "s")
    dt = positive("dt", dt, "s")
    noise_std = nonnegative("noise_std", noise_std, "m")
    disturbance = float(disturbance)
    if not math.isfinite(disturbance):
        raise ValueError(f"disturbance must be a finite force [N]; got {disturbance!r}")
    if sample_time is not None:
        sample_time = positive("sample_time", sample_time, "s")
    if noise_std > 0 and sample_time is None:
        raise ValueError("noise_std > 0 needs a sample_time > 0 [s]")
    if not isinstance(reference, Reference):
        reference = step(float(reference))
    breaks = tuple(getattr(reference, "breaks", getattr(reference, "times", ())))
    probe = np.linspace(0.0, t_final, 101)
    rate = getattr(reference, "rate", None)
    if rate is not None and np.any(np.asarray(rate(probe)) != 0):
        raise ValueError("reference must be piecewise constant (a step or a staircase) for simulate_smc")
    if sample_time is None:
        result = _continuous(vehicle, controller, reference, breaks, t_final, dt, disturbance)
    else:
        result = _sampled(vehicle, controller, reference, t_final, sample_time, noise_std, seed, disturbance)
    t, z, w, u_cmd, measured, sigma = result
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(w))):
        raise ValueError("the simulation produced non-finite values; check the controller and the disturbance")
    u = np.clip(u_cmd, -vehicle.thrust_max, vehicle.thrust_max)
    return _response(t=t, z=z, w=w, u=u, u_cmd=u_cmd, r=reference(t), z_measured=measured, integral=sigma,
                     vehicle=vehicle, sample_time=sample_time, reference=reference)


def _continuous(vehicle, controller, reference, breaks, t_final, dt, disturbance):
    m, c, umax = vehicle.mass, vehicle.drag, vehicle.thrust_max

    def rhs(y, t, r):
        z, w, sigma = y.tolist()
        u_cmd, _, sigma_rate = controller.command(z, w, sigma, r)
        u = min(max(u_cmd, -umax), umax)
        return (w, (u - c * w * abs(w) - disturbance) / m, sigma_rate)

    n = int(round(t_final / dt))
    grid = np.linspace(0.0, n * dt, n + 1) if abs(n * dt - t_final) < 1e-9 * t_final else \
        np.append(np.arange(0.0, t_final, dt), t_final)
    edges = [0.0, *(b for b in breaks if 0.0 < b < t_final), t_final]
    states = np.empty((len(grid), 3))
    state = np.zeros(3)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ODEintWarning)
        for start, stop in zip(edges[:-1], edges[1:]):
            mask = (grid >= start) & ((grid < stop) | (stop == t_final))
            times = np.unique(np.concatenate(([start], grid[mask], [stop])))
            try:
                path = odeint(rhs, state, times, args=(float(reference(start)),), rtol=1e-9, atol=1e-9,
                              mxstep=200000)
            except ODEintWarning as err:
                raise ValueError(f"the integration failed ({err}); check the controller and the disturbance") \
                    from None
            states[mask] = path[np.searchsorted(times, grid[mask])]
            state = path[-1]
    z, w, sigma = states.T
    r = reference(grid)
    u_cmd = np.array([controller.command(*x, rk)[0] for x, rk in zip(states, r)])
    return grid, z, w, u_cmd, z.copy(), sigma


def _sampled(vehicle, controller, reference, t_final, sample_time, noise_std, seed, disturbance):
    m, c, umax = vehicle.mass, vehicle.drag, vehicle.thrust_max
    grid = sample_time * np.arange(int(math.floor(t_final / sample_time * (1.0 + 1e-12))) + 1)
    noise = np.random.default_rng(seed).normal(0.0, noise_std, len(grid)) if noise_std > 0 else np.zeros(len(grid))
    r = np.asarray(reference(grid), dtype=float).tolist()
    z, w, sigma, u_cmd, measured = (np.zeros(len(grid)) for _ in range(5))
    z_k = w_k = sigma_k = 0.0
    for k in range(len(grid)):
        z[k], w[k], sigma[k] = z_k, w_k, sigma_k
        measured[k] = z_k + float(noise[k])
        command, _, sigma_rate = controller.command(measured[k], w_k, sigma_k, r[k])
        u_cmd[k] = command
        if k + 1 == len(grid):
            break
        u = min(max(command, -umax), umax)
        dz, w_k = _heave_step(w_k, u - disturbance, m, c, sample_time)
        z_k += dz
        sigma_k += sample_time * sigma_rate
    return grid, z, w, u_cmd, measured, sigma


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
