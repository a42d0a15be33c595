"""The frequency domain of the depth loop: loop transfer functions, stability margins, S and T.

Linearized at rest (``z' = 0``, where the quadratic drag has zero slope), the heave plant from thrust to depth is
``1 / (m s^2)`` and every controller of the book is, for a constant reference, the same three gains on the depth
error, the speed and the integral of the error (its `law`). The loop can be broken at two places:

* at the **thrust** (``break_at="thrust"``): ``L(s) = (k_speed s^2 + k_error s + k_integral) / (m s^3)``, the FLC
  and the outer loop together, against the plant's true mass m. A mass error is a pure gain error of this loop.
* at the **outer-loop signal** v (``break_at="outer"``): ``L(s) = C(s) / (m s^2 + 2 m_hat lam s + m_hat lam^2)``,
  the linear design on the feedback-linearized plant, as the paper sees it.

Both give the same closed loop. `margins` reads gain, phase and disk margins and the peaks of S and T.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import brentq

from ._validate import finite_array, grid_size, instance, integer, one_of
from .laws import PID, Controller, StateFeedback
from .vehicles import Vehicle

__all__ = ["loop_transfer", "sensitivity_functions", "noise_to_thrust", "Margins", "margins", "frequency_grid"]


def _plant(controller, plant: Vehicle | None) -> Vehicle:
    instance("controller", controller, Controller, "a Controller")
    if plant is None:
        return controller.model
    return instance("plant", plant, Vehicle, "a Vehicle or None")


def _outer_polynomial(outer) -> np.ndarray:
    """Numerator of C(s) = (kd s^2 + kp s + ki) / s for the outer loop."""
    if isinstance(outer, PID):
        return np.array([outer.kd, outer.kp, outer.ki])
    if isinstance(outer, StateFeedback):
        K = np.asarray(outer.K, dtype=float)
        return np.array([K[1], K[0], -K[2]])
    raise ValueError(f"controller.outer must be a PID or a StateFeedback for break_at='outer'; got "
                     f"{type(outer).__name__}")


def loop_transfer(controller, plant: Vehicle | None = None, *, break_at: str = "thrust") -> control.TransferFunction:
    """Loop transfer function of the depth loop linearized at rest.

    Parameters
    ----------
    controller : Controller
        The FLC with its outer loop; its `law` (and, for ``break_at="outer"``, its `model`, `lam` and `outer`).
    plant : Vehicle, optional
        The true plant; default the controller's model. Only its mass enters (the drag has zero slope at rest).
    break_at : {"thrust", "outer"}, optional
        Where the loop is broken: at the thrust [N] (default) or at the outer-loop signal v [N].

    Returns
    -------
    control.TransferFunction
        ``L(s)``, dimensionless; negative feedback closes the loop: ``1 + L(s) = 0`` gives the closed-loop poles.

    Raises
    ------
    TypeError
        If `controller` is not a Controller or `plant` is not a Vehicle.
    ValueError
        If `break_at` is unknown, or the controller has no linear outer loop for ``break_at="outer"``.

    Examples
    --------
    >>> import rovlib as rl
    >>> from rovlib.frequency import loop_transfer
    >>> L = loop_transfer(rl.Controller(rl.SIRI, 0.1))
    >>> [round(float(p), 6) for p in L.poles().real]
    [0.0, 0.0]
    """
    plant = _plant(controller, plant)
    law = controller.law
    one_of("break_at", break_at, ("thrust", "outer"))
    if break_at == "thrust":
        numerator = [law.k_speed, law.k_error, law.k_integral]
        denominator = [plant.mass, 0.0, 0.0, 0.0] if law.k_integral != 0 else [plant.mass, 0.0, 0.0]
        if law.k_integral == 0:
            numerator = numerator[:2]
        return control.tf(numerator, denominator, name="L_thrust")
    else:
        numerator = _outer_polynomial(controller.outer)
        m_hat, lam = controller.model.mass, controller.lam
        plant_denominator = np.array([plant.mass, 2.0 * m_hat * lam, m_hat * lam**2])
    return control.tf(numerator, np.polymul(plant_denominator, [1.0, 0.0]), name="L_outer")


def sensitivity_functions(loop: control.TransferFunction) -> tuple[control.TransferFunction, control.TransferFunction]:
    """Sensitivity ``S = 1 / (1 + L)`` and complementary sensitivity ``T = L / (1 + L)``.

    Parameters
    ----------
    loop : control.TransferFunction
        A SISO loop transfer function L(s).

    Returns
    -------
    (S, T) : tuple of control.TransferFunction
        ``S + T = 1``. S maps an output disturbance to the depth error; T maps depth-sensor noise to the depth.
        Nothing is cancelled: the poles of S are all the closed-loop poles.

    Raises
    ------
    TypeError
        If `loop` is not a control.TransferFunction.
    ValueError
        If `loop` is not SISO.
    """
    _check_siso(loop)
    S = control.feedback(1, loop)
    T = control.feedback(loop, 1)
    return S, T


def noise_to_thrust(controller, plant: Vehicle | None = None) -> control.TransferFunction:
    """Transfer function from depth-sensor noise [m] to thrust [N], with the speed measured separately.

    The depth enters the law through ``k_error`` and ``k_integral`` only, so the noise reaches the thrust through
    ``-(k_error + k_integral / s) S(s)``, S the sensitivity of the loop broken at the thrust.

    Parameters
    ----------
    controller : Controller
        The controller (its `law`).
    plant : Vehicle, optional
        The true plant; default the controller's model.

    Returns
    -------
    control.TransferFunction
        [N/m]. Its high-frequency gain is ``k_error``: the thrust reacts to fast noise one to one through it.

    Raises
    ------
    TypeError
        If `controller` is not a Controller or `plant` is not a Vehicle.
    """
    S, _ = sensitivity_functions(loop_transfer(controller, plant))
    law = controller.law
    depth_path = control.tf([-law.k_error, -law.k_integral], [1.0, 0.0]) if law.k_integral != 0 else \
        control.tf([-law.k_error], [1.0])
    return control.minreal(depth_path * S, verbose=False)


def _polynomials(loop: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of L(s) as polynomials in omega of L(j omega) (complex coefficients)."""
    def in_omega(coefficients):
        coefficients = np.trim_zeros(np.atleast_1d(np.asarray(coefficients, dtype=float)), "f")
        degree = len(coefficients) - 1
        return coefficients * 1j ** np.arange(degree, -1, -1) if degree >= 0 else np.zeros(1, dtype=complex)
    return in_omega(loop.num[0][0]), in_omega(loop.den[0][0])


def _squared(p: np.ndarray) -> np.ndarray:
    """``|p(omega)|**2`` for real omega, as a real polynomial."""
    return np.real(np.polymul(p, np.conj(p)))


def _positive_roots(p: np.ndarray) -> np.ndarray:
    """The real roots omega > 0 of a real polynomial."""
    p = np.trim_zeros(np.real_if_close(np.asarray(p)).real, "f")
    if p.size < 2 or not np.all(np.isfinite(p)):
        return np.zeros(0)
    roots = np.roots(p / np.max(np.abs(p)))
    real = roots[np.abs(roots.imag) <= 1e-7 * np.maximum(np.abs(roots), 1e-300)].real
    return np.sort(real[real > 0])


def _characteristic_frequencies(loop: control.TransferFunction) -> np.ndarray:
    """Every frequency where the loop's behaviour can change [rad/s]: its poles and zeros, the closed-loop poles,
    the gain and phase crossovers, the stationary points of |S| and |T| and where |T| = 1/sqrt(2)."""
    n, d = _polynomials(loop)
    nn, dd, cc = _squared(n), _squared(d), _squared(np.polyadd(n, d))
    candidates = [np.abs(loop.poles()), np.abs(loop.zeros()), np.abs(np.roots(np.polyadd(loop.num[0][0],
                                                                                           loop.den[0][0])))]
    for polynomial in (np.polysub(nn, dd),                                    # |L| = 1
                       np.imag(np.polymul(n, np.conj(d))),                     # L real: phase 0 or -180 deg
                       np.polysub(np.polymul(np.polyder(dd), cc), np.polymul(dd, np.polyder(cc))),  # d|S|/dw = 0
                       np.polysub(np.polymul(np.polyder(nn), cc), np.polymul(nn, np.polyder(cc))),  # d|T|/dw = 0
                       np.polysub(2.0 * nn, cc)):                              # |T| = 1/sqrt(2)
        candidates.append(_positive_roots(polynomial))
    corners = np.concatenate(candidates)
    return np.unique(corners[np.isfinite(corners) & (corners > 1e-12)])


def frequency_grid(loop: control.TransferFunction, points: int = 2000) -> np.ndarray:
    """Frequencies [rad/s] that resolve the loop: log-spaced four decades either side of its characteristic
    frequencies, and those frequencies themselves.

    The characteristic frequencies are the nonzero magnitudes of the loop's poles and zeros and of the closed-loop
    poles, the gain and phase crossovers, the stationary points of ``|S|`` and ``|T|`` and the frequency where
    ``|T| = 1/sqrt(2)``, each the positive real root of a polynomial in omega: the grid holds every peak of S and
    T and every crossover, however far from the poles and zeros they lie.

    Parameters
    ----------
    loop : control.TransferFunction
        The loop transfer function.
    points : int, optional
        Number of log-spaced frequencies, in [10, `rovlib._validate.MAX_GRID_POINTS`]; default 2000.

    Returns
    -------
    ndarray
        Increasing frequencies [rad/s]: the `points` log-spaced ones and the characteristic ones.

    Raises
    ------
    ValueError
        If `points` is out of range or `loop` is not SISO.
    TypeError
        If `points` is not an integer or `loop` is not a control.TransferFunction.
    """
    _check_siso(loop)
    points = integer("points", points, low=10)
    grid_size("points", points, "use fewer points")
    corners = _characteristic_frequencies(loop)
    low, high = (corners.min(), corners.max()) if corners.size else (1.0, 1.0)
    return np.union1d(np.logspace(math.log10(low) - 4, math.log10(high) + 4, points), corners)


@dataclass(frozen=True)
class Margins:
    """Stability margins of a SISO loop.

    Attributes
    ----------
    gain_margin : float
        Factor by which the loop gain may change before instability, at the phase crossover (> 1: it may grow;
        < 1: it may shrink, for a conditionally stable loop); inf when the phase never crosses -180 deg.
    phase_margin : float
        Phase margin [deg] at the gain crossover.
    phase_crossover : float
        Frequency where the phase is -180 deg [rad/s] (NaN if none).
    gain_crossover : float
        Frequency where ``|L| = 1`` [rad/s].
    disk_margin : float
        Balanced (skew 0) disk margin ``alpha = 1 / max |S - 1/2| = 2 / max |S - T|``, from `control.disk_margins`.
    disk_gain_margin : tuple of float
        Range of simultaneous gain factors (low, high) guaranteed by the disk margin; high is inf when the disk
        margin is 2 or more.
    disk_phase_margin : float
        Phase variation [deg] guaranteed by the disk margin.
    sensitivity_peak : float
        ``Ms = sup |S(jw)|`` (>= 1 for a strictly proper loop); ``1 / Ms`` is the distance of the Nyquist curve
        from -1.
    sensitivity_peak_frequency : float
        Where Ms occurs [rad/s] (inf when ``|S|`` only approaches its supremum at high frequency).
    complementary_peak : float
        ``Mt = sup |T(jw)|``.
    bandwidth : float
        Frequency where ``|T|`` first falls below ``1/sqrt(2)`` [rad/s]; NaN if it starts below, or never falls
        below it on the grid.
    """

    gain_margin: float
    phase_margin: float
    phase_crossover: float
    gain_crossover: float
    disk_margin: float
    disk_gain_margin: tuple
    disk_phase_margin: float
    sensitivity_peak: float
    sensitivity_peak_frequency: float
    complementary_peak: float
    bandwidth: float


def _check_siso(loop) -> None:
    instance("loop", loop, control.TransferFunction, "a SISO control.TransferFunction")
    if loop.ninputs != 1 or loop.noutputs != 1:
        raise ValueError(f"loop must be a SISO control.TransferFunction; got {loop.noutputs} outputs and "
                         f"{loop.ninputs} inputs")


def margins(loop: control.TransferFunction, omega=None) -> Margins:
    """Gain, phase and disk margins and the peaks of S and T of a loop.

    Parameters
    ----------
    loop : control.TransferFunction
        A SISO loop transfer function whose closed loop (negative unit feedback) is stable.
    omega : array_like, optional
        Frequencies [rad/s], > 0 and increasing, at least 2, for the disk margin and the peaks; default
        `frequency_grid`, which holds every peak of S and T.

    Returns
    -------
    Margins

    Raises
    ------
    ValueError
        If `loop` is not SISO, its closed loop is unstable (margins would mislead), or `omega` is not an increasing
        sequence of at least two positive frequencies.
    TypeError
        If `loop` is not a control.TransferFunction or `omega` is not an array of real numbers.

    Notes
    -----
    Gain and phase margins come from `control.stability_margins`, the disk margin from `control.disk_margins`
    (skew 0), the peaks from the frequency response on `omega` and its limit at infinite frequency (where
    ``|S| -> 1`` for a strictly proper loop), the bandwidth from the first sample below ``1/sqrt(2)``, refined
    between it and the sample before by `scipy.optimize.brentq`.
    """
    _check_siso(loop)
    if omega is not None:
        omega = finite_array("omega", omega, unit="rad/s", ravel=True)
        grid_size("omega", omega.size, "use fewer frequencies")
        if omega.size < 2 or np.any(omega <= 0) or np.any(np.diff(omega) <= 0):
            raise ValueError(f"omega must hold at least two frequencies > 0 [rad/s], increasing; got "
                             f"{omega.size} values from {omega.min() if omega.size else math.nan:g}")
    S, T = sensitivity_functions(loop)
    if np.any(np.real(S.poles()) >= 0):
        raise ValueError("loop: the closed loop is unstable; its margins are not defined")
    omega = frequency_grid(loop) if omega is None else omega
    gm, pm, _, w_pc, w_gc, _ = control.stability_margins(loop, returnall=False)
    dm, dgm, dpm = control.disk_margins(loop, omega, skew=0.0)
    s_mag = np.abs(S(1j * omega))
    t_mag = np.abs(T(1j * omega))
    n, d = (np.atleast_1d(np.asarray(p, dtype=float)) for p in (loop.num[0][0], loop.den[0][0]))
    high = n[0] / d[0] if len(n) == len(d) else 0.0           # L(j inf)
    s_inf, t_inf = 1.0 / abs(1.0 + high), abs(high / (1.0 + high))
    k = int(s_mag.argmax())
    ms, ms_frequency = (float(s_mag[k]), float(omega[k])) if s_mag[k] >= s_inf else (s_inf, math.inf)
    bandwidth = math.nan
    below = np.flatnonzero(t_mag < 1 / math.sqrt(2))
    if below.size and below[0] > 0:
        i = int(below[0])

        def excess(w):
            return abs(complex(T(1j * w))) - 1 / math.sqrt(2)

        # The grid holds the root itself, where rounding may give either sign: take an end that is already on it.
        low, high = float(omega[i - 1]), float(omega[i])
        f_low, f_high = excess(low), excess(high)
        bandwidth = low if f_low <= 0 else high if f_high >= 0 else brentq(excess, low, high, xtol=1e-14 * high,
                                                                             rtol=1e-12)
    dm = float(dm)
    low_high = ((1 - dm / 2) / (1 + dm / 2), (1 + dm / 2) / (1 - dm / 2)) if dm < 2 else (0.0, math.inf)
    return Margins(
        gain_margin=float(gm), phase_margin=float(pm), phase_crossover=float(w_pc) if np.isfinite(gm) else math.nan,
        gain_crossover=float(w_gc), disk_margin=dm, disk_gain_margin=low_high, disk_phase_margin=float(dpm),
        sensitivity_peak=ms, sensitivity_peak_frequency=ms_frequency,
        complementary_peak=float(max(t_mag.max(), t_inf)), bandwidth=float(bandwidth))
