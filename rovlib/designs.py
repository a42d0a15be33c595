"""Linear designs on the feedback-linearized plant: Ziegler-Nichols PID, pole placement and LQR.

With the FLC in place and the model exact, the error state ``x = [z - r, z' - r']`` obeys (see `rovlib.symbolic`)::

    x' = [[0, 1], [-lam**2, -2 lam]] x + [0, 1/m] v,    y = [1, 0] x

where ``v`` [N] is the outer-loop thrust. `error_model` returns this system, `augment` appends the integral state
``int(r - z) dt`` (paper Eq. 8), and the design functions return gains for the outer loops in `rovlib.laws`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import control
import numpy as np
from scipy.optimize import minimize_scalar

from ._validate import distance as check_distance, finite_array, flc_gain, integer, number, positive
from .laws import PID, LawCoefficients, StateFeedback
from .vehicles import get_vehicle

if TYPE_CHECKING:
    from .vehicles import Vehicle

__all__ = ["error_model", "augment", "ZieglerNichols", "ziegler_nichols", "pole_placement", "LQRDesign", "lqr",
           "bryson_weights", "FLCStepLimits", "flc_step_limits", "closed_loop_transfer"]


def error_model(vehicle: Vehicle | str, lam: float) -> control.StateSpace:
    """Error dynamics of the feedback-linearized heave loop (paper Eq. 6, corrected).

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle; only its mass enters.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].

    Returns
    -------
    control.StateSpace
        States ``[z - r, z' - r']`` [m, m/s], input the outer-loop thrust ``v`` [N], output ``z - r`` [m].

    Raises
    ------
    ValueError
        If `lam` is not in [1e-6, 100] or the vehicle is unknown.

    Notes
    -----
    The paper prints the states as ``[z_d - z, (z_d - z)']`` with ``B = [0, 1/m]``: with that sign of the state,
    ``B`` must be ``[0, -1/m]``. Here the states are ``z - r`` so that ``B = [0, 1/m]``.
    """
    vehicle = get_vehicle(vehicle)
    lam = flc_gain(lam)
    A = [[0.0, 1.0], [-lam**2, -2.0 * lam]]
    B = [[0.0], [1.0 / vehicle.mass]]
    return control.ss(A, B, [[1.0, 0.0]], [[0.0]], inputs=["v"], outputs=["z_err"],
                      states=["z_err", "w_err"], name=f"{vehicle.name} error model")


def augment(sys: control.StateSpace) -> control.StateSpace:
    """Append the integral of ``-y`` as a state (paper Eq. 8).

    Parameters
    ----------
    sys : control.StateSpace
        A single-output system ``x' = A x + B v``, ``y = C x``.

    Returns
    -------
    control.StateSpace
        ``Aa = [[A, 0], [-C, 0]]``, ``Ba = [[B], [0]]``, ``Ca = [C, 0]``. For `error_model` the new state is
        ``int(r - z) dt`` [m s].

    Raises
    ------
    ValueError
        If `sys` is not a single-output state-space system.
    """
    if not isinstance(sys, control.StateSpace):
        raise TypeError(f"sys must be a control.StateSpace; got {type(sys).__name__}")
    if sys.noutputs != 1:
        raise ValueError(f"sys must have a single output; got {sys.noutputs}")
    n = sys.nstates
    A = np.block([[sys.A, np.zeros((n, 1))], [-sys.C, np.zeros((1, 1))]])
    B = np.vstack([sys.B, np.zeros((1, sys.ninputs))])
    C = np.hstack([sys.C, np.zeros((1, 1))])
    states = [*sys.state_labels, "integral"]
    return control.ss(A, B, C, sys.D, inputs=sys.input_labels, outputs=sys.output_labels, states=states,
                      name=f"{sys.name} augmented")


@dataclass(frozen=True)
class ZieglerNichols:
    """Result of the Ziegler-Nichols step-response (first) method.

    Attributes
    ----------
    L : float
        Apparent dead time: where the inflection tangent crosses zero [s].
    T : float
        Apparent time constant: from L to where the tangent reaches the final value [s].
    K : float
        Process gain: final value of the unit step response [m/N].
    t_inflection, y_inflection, slope : float
        The inflection point [s, m] and the tangent's slope there [m/(N s)].
    time, output : ndarray
        The unit step response the method read [s, m/N].
    pid : PID
        The classic table: ``Kp = 1.2 T / (K L)``, ``Ti = 2 L``, ``Td = L / 2``.
    pid_as_printed : PID
        **The paper's printed variant, kept for its erratum**: ``Kp = 1.2 T / L`` (no process gain) and
        ``Ti = 1 / (2 L)``, ``Td = L / 2``.
    """

    L: float
    T: float
    K: float
    t_inflection: float
    y_inflection: float
    slope: float
    time: np.ndarray
    output: np.ndarray
    pid: PID
    pid_as_printed: PID


def _pid_from_table(kp: float, integral_time: float, derivative_time: float) -> PID:
    return PID(kp=kp, ki=kp / integral_time, kd=kp * derivative_time)


def ziegler_nichols(vehicle: Vehicle | str, lam: float, *, points: int = 4001) -> ZieglerNichols:
    """Tune a PID outer loop by the Ziegler-Nichols step-response method.

    The unit step response of `error_model` (input v [N], output depth [m]) is read numerically: the inflection
    point is where the slope (the impulse response) peaks, and its tangent gives L and T.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    points : int, optional
        Samples of the step response over ``[0, 12/lam]``, in [100, 100 000]; default 4001.

    Returns
    -------
    ZieglerNichols

    Raises
    ------
    ValueError
        If `lam` is not in [1e-6, 100], `points` is not in [100, 100 000], or the vehicle is unknown.

    Notes
    -----
    For this plant, ``(1/m)/(s + lam)**2``, the exact values are ``L = (3 - e)/lam``, ``T = e/lam`` and
    ``K = 1/(m lam**2)``; the tests check the numerical reading against them.
    """
    sys = error_model(vehicle, lam)
    points = integer("points", points, low=100, high=100_000,
                     advice="4001 samples already read L and T to 1e-5; use fewer points")
    time = np.linspace(0.0, 12.0 / float(lam), points)
    output = control.step_response(sys, time).outputs
    slopes = control.impulse_response(sys, time).outputs
    i = int(np.argmax(slopes))
    # A parabola through the three samples around the peak slope locates the inflection between samples.
    s0, s1, s2 = slopes[i - 1], slopes[i], slopes[i + 1]
    shift = 0.5 * (s0 - s2) / (s0 - 2 * s1 + s2)
    dt = time[1] - time[0]
    t_inflection = float(time[i] + shift * dt)
    slope = float(s1 - 0.25 * (s0 - s2) * shift)
    y_inflection = float(np.interp(t_inflection, time, output))
    gain = float(control.dcgain(sys))
    L = t_inflection - y_inflection / slope
    T = gain / slope
    pid = _pid_from_table(1.2 * T / (gain * L), 2.0 * L, 0.5 * L)
    pid_as_printed = _pid_from_table(1.2 * T / L, 1.0 / (2.0 * L), 0.5 * L)
    return ZieglerNichols(L=L, T=T, K=gain, t_inflection=t_inflection, y_inflection=y_inflection, slope=slope,
                          time=time, output=output, pid=pid, pid_as_printed=pid_as_printed)


POLE_RANGE = (1e-8, 1e4)
"""Allowed pole magnitudes [1/s] for `pole_placement`: beyond them the placement loses all accuracy."""


def _check_poles(poles) -> np.ndarray:
    poles = finite_array("poles", poles, dtype=complex, unit="1/s", ravel=True)
    if poles.shape != (3,):
        raise ValueError(f"poles must hold 3 closed-loop poles (one per augmented state); got {poles.size}")
    if np.any(poles.real >= 0):
        raise ValueError(f"poles must all have a negative real part (Re < 0) [1/s]; got {poles.tolist()}")
    low, high = POLE_RANGE
    if np.any(np.abs(poles) < low) or np.any(np.abs(poles) > high):
        raise ValueError(f"poles must have magnitudes in [{low:g}, {high:g}] 1/s; got {poles.tolist()}")
    # Complex poles must pair with their conjugates one to one (a multiset test, so that a pole listed twice
    # with one conjugate is refused rather than silently replaced by another).
    scale = float(np.max(np.abs(poles)))
    is_complex = np.abs(poles.imag) > 1e-12 * scale
    unmatched = list(np.nonzero(is_complex)[0])
    cleaned = np.where(is_complex, poles, poles.real + 0j)
    while unmatched:
        i = unmatched.pop(0)
        partners = [j for j in unmatched if np.sign(poles[j].imag) != np.sign(poles[i].imag)
                    and abs(poles[j] - np.conj(poles[i])) <= 1e-9 * scale]
        if not partners:
            raise ValueError(f"poles: the complex pole {poles[i]} needs its own conjugate {np.conj(poles[i])}; "
                             f"got {poles.tolist()}")
        j = partners[0]
        unmatched.remove(j)
        pair = 0.5 * (poles[i] + np.conj(poles[j]))
        cleaned[i], cleaned[j] = pair, np.conj(pair)
    return cleaned


def pole_placement(vehicle: Vehicle | str, lam: float, poles) -> StateFeedback:
    """Place the poles of the integrator-augmented error system.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    poles : array_like, shape (3,)
        Desired closed-loop poles of ``Aa - Ba K`` [1/s]. Each must have Re < 0 and a magnitude in
        [1e-8, 1e4] 1/s, and complex poles come in conjugate pairs.

    Returns
    -------
    StateFeedback
        Gains ``K`` for ``v = -K x_a``.

    Raises
    ------
    ValueError
        For the wrong number of poles, a pole with Re >= 0 or out of range, a complex pole without its conjugate,
        or poles that cannot be placed accurately.
    TypeError
        If `poles` is not an array of numbers.

    Notes
    -----
    Uses `control.place`, or `control.acker` when a pole is repeated (place cannot assign a pole more often than
    the number of inputs).
    """
    sys = augment(error_model(vehicle, lam))
    poles = _check_poles(poles)
    repeated = any(np.sum(np.isclose(poles, p, rtol=1e-9, atol=1e-12)) > 1 for p in poles)
    gains = control.acker(sys.A, sys.B, poles) if repeated else control.place(sys.A, sys.B, poles)
    if not _placed(sys, gains, poles):
        # place's robust assignment can miss nearly repeated poles; Ackermann's formula is exact for one input.
        gains = control.acker(sys.A, sys.B, poles)
    if not _placed(sys, gains, poles):
        spread = float(np.max(np.abs(poles)) / np.min(np.abs(poles)))
        raise ValueError(f"poles: could not place {poles.tolist()} accurately (their magnitudes span a factor "
                         f"{spread:.3g}, and the gains scale with their product): bring the poles closer together "
                         f"(a spread below about 1e8) or, if some nearly coincide, make them exactly equal")
    return StateFeedback(np.real(np.ravel(gains)))


def _placed(sys: control.StateSpace, gains, poles: np.ndarray) -> bool:
    """Whether the characteristic polynomial of A - B K matches the one of the requested poles."""
    achieved = np.poly(sys.A - sys.B @ np.atleast_2d(np.real(gains)))
    requested = np.real(np.poly(poles))
    return bool(np.allclose(achieved, requested, rtol=1e-6, atol=1e-9 * np.max(np.abs(requested))))


@dataclass(frozen=True)
class LQRDesign(StateFeedback):
    """LQR state feedback with its Riccati solution.

    Attributes
    ----------
    K : ndarray, shape (3,)
        Optimal gains, ``K = R^-1 B^T P``.
    P : ndarray, shape (3, 3)
        Stabilizing solution of ``A^T P + P A - P B R^-1 B^T P + Q = 0``.
    poles : ndarray, shape (3,)
        Closed-loop poles, the eigenvalues of ``A - B K`` [1/s].
    Q : ndarray, shape (3, 3)
        State weight.
    R : float
        Input weight [1/N^2].
    """

    P: np.ndarray = None
    poles: np.ndarray = None
    Q: np.ndarray = None
    R: float = 1.0


def _check_weights(Q, R) -> tuple[np.ndarray, float]:
    Q = finite_array("Q", Q, unit="1/m^2, s^2/m^2, 1/(m s)^2")
    if Q.ndim == 1:
        Q = np.diag(finite_array("Q", Q, shape=(3,)))
    Q = finite_array("Q", Q, shape=(3, 3))
    if not np.allclose(Q, Q.T):
        raise ValueError("Q must be symmetric positive semidefinite (3x3, or a length-3 diagonal >= 0)")
    if np.min(np.linalg.eigvalsh(Q)) < -1e-12 * max(1.0, np.abs(Q).max()):
        raise ValueError(f"Q must be positive semidefinite (eigenvalues >= 0); got eigenvalues "
                         f"{np.linalg.eigvalsh(Q).round(6).tolist()}")
    R = positive("R", R, "1/N^2")
    return Q, R


def _lqr_advice(Q: np.ndarray, R: float) -> str:
    """What to change when the Riccati equation has no stabilizing solution."""
    if Q[2, 2] <= 0:
        return "weight the integral state (Q[2, 2] > 0): an unweighted integrator is a pole at 0 the cost does not see"
    ratio = float(np.max(np.abs(Q)) / R)
    return (f"the weights are too far apart for the Riccati solver (max |Q| / R = {ratio:.3g}); scale Q and R so "
            f"that max |Q| / R stays below about 1e16")


def lqr(vehicle: Vehicle | str, lam: float, Q, R: float) -> LQRDesign:
    """Linear-quadratic regulator on the integrator-augmented error system.

    Minimizes ``J = int(x_a^T Q x_a + R v^2) dt`` for ``x_a' = Aa x_a + Ba v``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    Q : array_like, shape (3, 3) or (3,)
        State weight, symmetric positive semidefinite, or its diagonal. Weights depth error [1/m^2], speed error
        [s^2/m^2] and the integral state [1/(m s)^2].
    R : float
        Weight on the outer-loop thrust, > 0 [1/N^2].

    Returns
    -------
    LQRDesign

    Raises
    ------
    ValueError
        If `Q` is not PSD, `R` is not > 0, or no stabilizing solution exists (the integral state must be weighted:
        an unweighted integrator is a pole at 0 the cost does not see).

    Notes
    -----
    Uses `control.lqr`, which solves the algebraic Riccati equation with `control.care`.
    """
    sys = augment(error_model(vehicle, lam))
    Q, R = _check_weights(Q, R)
    try:
        gains, P, poles = control.lqr(sys.A, sys.B, Q, R)
    except (ValueError, np.linalg.LinAlgError, control.ControlArgument) as err:
        raise ValueError(f"Q, R: no stabilizing LQR solution for Q = {Q.tolist()}, R = {R}: "
                         f"{_lqr_advice(Q, R)} ({err})") from None
    if not np.all(np.isfinite(gains)) or np.any(np.real(poles) > -1e-9):
        raise ValueError(f"Q, R: no stabilizing LQR solution for Q = {Q.tolist()}, R = {R}: {_lqr_advice(Q, R)}")
    return LQRDesign(K=np.ravel(gains), P=np.asarray(P), poles=np.asarray(poles), Q=Q, R=R)


def bryson_weights(vehicle: Vehicle | str, speed_rate: float, integral_rate: float, rho: float = 1.0, *,
                   depth: float = 8.0) -> tuple[np.ndarray, float]:
    """LQR weights scaled by Bryson's rule, for `lqr` on the augmented error state.

    Each state is divided by the size it may reasonably reach: the step `depth` Z for the depth error, ``a Z``
    for the speed error (``a`` = `speed_rate`; Bryson's own choice is ``a = speed_max / Z``), ``Z / eps`` for the
    integral state (``eps`` = `integral_rate`), and the thrust by `thrust_max`::

        Q = rho diag(1/Z**2, 1/(a Z)**2, eps**2/Z**2),    R = 1/thrust_max**2

    As ``rho`` grows the LQR poles approach ``-a`` and ``-eps`` (the roots of ``q2 s**4 - q1 s**2 + q3``), while
    the third runs off to ``-inf``: ``a`` is the rate the expensive-state design settles at, ``eps`` the rate of
    the integral mode.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle; its `thrust_max` scales R.
    speed_rate : float
        a [1/s], in `POLE_RANGE` ([1e-8, 1e4]): it becomes a closed-loop pole.
    integral_rate : float
        eps [1/s], in `POLE_RANGE`.
    rho : float, optional
        State-to-input weight ratio, in [1e-100, 1e100]; default 1.
    depth : float, optional
        Step size Z in [1e-9, 1e5] m; default 8, the paper's test.

    Returns
    -------
    Q : ndarray, shape (3,)
        Diagonal of the state weight [1/m^2, s^2/m^2, 1/(m s)^2].
    R : float
        Input weight [1/N^2].

    Raises
    ------
    ValueError
        If a rate, `rho` or `depth` is out of range, or the vehicle is unknown.

    Examples
    --------
    >>> import rovlib as rl
    >>> Q, R = rl.bryson_weights(rl.SIRI, speed_rate=0.4, integral_rate=5e-4, rho=0.1)
    >>> design = rl.lqr(rl.SIRI, 0.1, Q, R)
    """
    vehicle = get_vehicle(vehicle)
    a = number("speed_rate", speed_rate, "1/s", low=POLE_RANGE[0], high=POLE_RANGE[1])
    eps = number("integral_rate", integral_rate, "1/s", low=POLE_RANGE[0], high=POLE_RANGE[1])
    rho = number("rho", rho, low=1e-100, high=1e100)
    depth = check_distance("depth", depth)
    return rho * np.array([1.0, 1.0 / a**2, eps**2]) / depth**2, 1.0 / vehicle.thrust_max**2


@dataclass(frozen=True)
class FLCStepLimits:
    """The largest depth steps the FLC alone takes within the vehicle's limits.

    Attributes
    ----------
    vehicle : str
        Vehicle name.
    lam : float
        FLC gain lambda [1/s].
    speed_limited_depth : float
        Largest step whose peak speed ``R lam / e`` stays within `speed_max` [m].
    thrust_limited_depth : float
        Largest step whose ideal thrust ``|m z'' + c z'|z'||`` stays within `thrust_max` [m].
    largest_depth : float
        The smaller of the two: the largest step with neither limit broken [m].
    binding : str
        Which limit binds first, ``"speed"`` or ``"thrust"``.
    """

    vehicle: str
    lam: float
    speed_limited_depth: float
    thrust_limited_depth: float
    largest_depth: float
    binding: str


def _first_root(a: float, b: float, thrust_max: float) -> float:
    """Smallest R > 0 with ``|a R**2 + b R| = thrust_max`` (a >= 0), or inf."""
    roots = []
    for target in (thrust_max, -thrust_max):
        if a == 0.0:
            if b != 0.0 and target / b > 0:
                roots.append(target / b)
            continue
        discriminant = b * b + 4.0 * a * target
        if discriminant >= 0.0:
            roots += [R for R in ((-b + sign * math.sqrt(discriminant)) / (2.0 * a) for sign in (1.0, -1.0)) if R > 0]
    return min(roots, default=math.inf)


def flc_step_limits(vehicle: Vehicle | str, lam: float) -> FLCStepLimits:
    """Largest depth step the FLC alone (no outer loop) takes without saturating or breaking the speed limit.

    With an exact model and no saturation, a step of R [m] from rest gives the critically damped response
    ``z = R (1 - (1 + lam t) exp(-lam t))``, whose speed ``z' = R lam**2 t exp(-lam t)`` peaks at ``t = 1/lam``
    with ``R lam / e``. The thrust along it, with ``x = lam t``, is::

        u = m z'' + c z'|z'| = m lam**2 (1 - x) exp(-x) R + c lam**2 x**2 exp(-2 x) R**2

    At each x, ``|u| = thrust_max`` is a quadratic in R; its smallest positive root, minimized over x, is the
    thrust-limited step.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].

    Returns
    -------
    FLCStepLimits

    Raises
    ------
    ValueError
        If `lam` is not in [1e-6, 100] or the vehicle is unknown.

    Notes
    -----
    The heave model is odd in (z, u), so the limits hold for ascents as well as dives. The minimum over x is
    bracketed on a grid of ``x`` in [0, 30] and refined with `scipy.optimize.minimize_scalar`.

    Examples
    --------
    >>> import rovlib as rl
    >>> round(rl.flc_step_limits(rl.RRC, 0.1).speed_limited_depth, 2)
    5.44
    """
    vehicle = get_vehicle(vehicle)
    lam = flc_gain(lam)
    m, c, thrust_max = vehicle.mass, vehicle.drag, vehicle.thrust_max

    def depth_at(x: float) -> float:
        return _first_root(c * lam**2 * x * x * math.exp(-2.0 * x), m * lam**2 * (1.0 - x) * math.exp(-x),
                           thrust_max)

    grid = np.linspace(0.0, 30.0, 3001)
    depths = np.array([depth_at(x) for x in grid])
    i = int(np.argmin(depths))
    thrust_depth = float(depths[i])
    if 0 < i < len(grid) - 1:
        refined = minimize_scalar(depth_at, bounds=(grid[i - 1], grid[i + 1]), method="bounded",
                                  options={"xatol": 1e-10})
        thrust_depth = min(thrust_depth, float(refined.fun))
    speed_depth = vehicle.speed_max * math.e / lam
    binding = "speed" if speed_depth <= thrust_depth else "thrust"
    return FLCStepLimits(vehicle=vehicle.name, lam=lam, speed_limited_depth=speed_depth,
                         thrust_limited_depth=thrust_depth, largest_depth=min(speed_depth, thrust_depth),
                         binding=binding)


def closed_loop_transfer(vehicle: Vehicle | str, lam: float,
                         outer: PID | StateFeedback | None = None) -> control.TransferFunction:
    """Transfer function from the reference depth r to the depth z of the linearized closed loop.

    With an exact model, no saturation and a piecewise-constant reference (nothing fed forward) the FLC leaves
    ``z'' = lam**2 (r - z) - 2 lam z' + v/m``. An outer loop whose law (`rovlib.PID.law`,
    `rovlib.StateFeedback.law`) puts gains ``k_error``, ``k_speed`` and ``k_integral`` on ``r - z``, ``-z'`` and
    ``int(r - z) dt`` closes it to::

        Z/R = (a1 s + a0) / (s**3 + a2 s**2 + a1 s + a0),
        a2 = 2 lam + k_speed/m,  a1 = lam**2 + k_error/m,  a0 = k_integral/m

    This is the one closed-loop cubic of rovlib; `rovlib.paper.closed_loop` reads its coefficients.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle; only its mass enters.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    outer : PID, StateFeedback or None, optional
        The outer loop; None for the FLC alone.

    Returns
    -------
    control.TransferFunction
        Z/R [m/m], DC gain 1. Without integral action (``k_integral = 0``) it is the second-order
        ``a1 / (s**2 + a2 s + a1)``.

    Raises
    ------
    ValueError
        If `lam` is not in [1e-6, 100] or the vehicle is unknown.
    TypeError
        If `outer` is of an unknown type or `lam` is not a real number.

    Notes
    -----
    The numerator comes from the reference entering through the error ``r - z`` in the proportional and integral
    terms. With integral action its zero, ``-a0/a1``, equals ``-1 / (1/p1 + 1/p2 + 1/p3)`` for real closed-loop
    poles ``-p1, -p2, -p3``: it is slower than every pole, so the step response overshoots. A smooth reference
    whose rate and acceleration are fed forward (`rovlib.trajectory`) is followed exactly instead: ``Z/R = 1``.
    """
    vehicle = get_vehicle(vehicle)
    lam = flc_gain(lam)
    if outer is not None and not isinstance(outer, (PID, StateFeedback)):
        raise TypeError(f"outer must be None, a PID or a StateFeedback; got {type(outer).__name__}")
    gains = outer.law if outer is not None else LawCoefficients()
    m = vehicle.mass
    a2, a1, a0 = 2.0 * lam + gains.k_speed / m, lam**2 + gains.k_error / m, gains.k_integral / m
    if a0 == 0.0:
        return control.tf([a1], [1.0, a2, a1], inputs="r", outputs="z")
    return control.tf([a1, a0], [1.0, a2, a1, a0], inputs="r", outputs="z")
