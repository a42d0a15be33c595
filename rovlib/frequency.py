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

from .laws import PID, StateFeedback
from .vehicles import Vehicle

__all__ = ["loop_transfer", "sensitivity_functions", "noise_to_thrust", "Margins", "margins", "frequency_grid"]


def _plant(controller, plant: Vehicle | None) -> Vehicle:
    if plant is None:
        return controller.model
    if not isinstance(plant, Vehicle):
        raise TypeError(f"plant must be a Vehicle or None; got {type(plant).__name__}")
    return plant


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
        If `plant` is not a Vehicle.
    ValueError
        If `break_at` is unknown, the controller has no `law`, or it has no linear outer loop for
        ``break_at="outer"``.

    Examples
    --------
    >>> import rovlib as rl
    >>> from rovlib.frequency import loop_transfer
    >>> L = loop_transfer(rl.Controller(rl.SIRI, 0.1))
    >>> [round(float(p), 6) for p in L.poles().real]
    [0.0, 0.0]
    """
    plant = _plant(controller, plant)
    law = getattr(controller, "law", None)
    if law is None:
        raise ValueError(f"controller must be a Controller with a law; got {type(controller).__name__}")
    if break_at == "thrust":
        numerator = [law.k_speed, law.k_error, law.k_integral]
        denominator = [plant.mass, 0.0, 0.0, 0.0] if law.k_integral != 0 else [plant.mass, 0.0, 0.0]
        if law.k_integral == 0:
            numerator = numerator[:2]
        return control.tf(numerator, denominator, name="L_thrust")
    if break_at == "outer":
        numerator = _outer_polynomial(controller.outer)
        m_hat, lam = controller.model.mass, controller.lam
        plant_denominator = np.array([plant.mass, 2.0 * m_hat * lam, m_hat * lam**2])
        return control.tf(numerator, np.polymul(plant_denominator, [1.0, 0.0]), name="L_outer")
    raise ValueError(f"break_at must be 'thrust' or 'outer'; got {break_at!r}")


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
    ValueError
        If `loop` is not a SISO transfer function.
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
        If `plant` is not a Vehicle.
    """
    law = controller.law
    S, _ = sensitivity_functions(loop_transfer(controller, plant))
    depth_path = control.tf([-law.k_error, -law.k_integral], [1.0, 0.0]) if law.k_integral != 0 else \
        control.tf([-law.k_error], [1.0])
    return control.minreal(depth_path * S, verbose=False)


def frequency_grid(loop: control.TransferFunction, points: int = 2000) -> np.ndarray:
    """Log-spaced frequencies [rad/s] four decades either side of the loop's poles and zeros (excluding 0).

    Parameters
    ----------
    loop : control.TransferFunction
        The loop transfer function.
    points : int, optional
        Number of frequencies, >= 10; default 2000.

    Returns
    -------
    ndarray
        Increasing frequencies [rad/s].

    Raises
    ------
    ValueError
        If `points` is < 10.
    """
    if int(points) < 10:
        raise ValueError(f"points must be an integer >= 10; got {points!r}")
    corners = np.abs(np.concatenate([loop.poles(), loop.zeros()]))
    corners = corners[corners > 1e-12]
    low, high = (corners.min(), corners.max()) if corners.size else (1.0, 1.0)
    return np.logspace(math.log10(low) - 4, math.log10(high) + 4, int(points))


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
        Range of simultaneous gain factors (low, high) guaranteed by the disk margin.
    disk_phase_margin : float
        Phase variation [deg] guaranteed by the disk margin.
    sensitivity_peak : float
        ``Ms = max |S(jw)|``; ``1 / Ms`` is the distance of the Nyquist curve from -1.
    sensitivity_peak_frequency : float
        Where Ms occurs [rad/s].
    complementary_peak : float
        ``Mt = max |T(jw)|``.
    bandwidth : float
        Frequency where ``|T|`` first falls to ``1/sqrt(2)`` [rad/s], found by root-finding between the two grid
        frequencies that bracket it.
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
    if not isinstance(loop, control.TransferFunction) or loop.ninputs != 1 or loop.noutputs != 1:
        raise ValueError(f"loop must be a SISO control.TransferFunction; got {type(loop).__name__}")


def margins(loop: control.TransferFunction, omega=None) -> Margins:
    """Gain, phase and disk margins and the peaks of S and T of a loop.

    Parameters
    ----------
    loop : control.TransferFunction
        A SISO loop transfer function whose closed loop (negative unit feedback) is stable.
    omega : array_like, optional
        Frequencies [rad/s] for the disk margin and the peaks; default `frequency_grid`.

    Returns
    -------
    Margins

    Raises
    ------
    ValueError
        If `loop` is not SISO, or its closed loop is unstable (margins would mislead).

    Notes
    -----
    Gain and phase margins come from `control.stability_margins`, the disk margin from `control.disk_margins`
    (skew 0), the peaks from the frequency response on `omega`.
    """
    _check_siso(loop)
    S, T = sensitivity_functions(loop)
    if np.any(np.real(S.poles()) >= 0):
        raise ValueError("loop: the closed loop is unstable; its margins are not defined")
    omega = frequency_grid(loop) if omega is None else np.asarray(omega, dtype=float)
    gm, pm, _, w_pc, w_gc, _ = control.stability_margins(loop, returnall=False)
    dm, dgm, dpm = control.disk_margins(loop, omega, skew=0.0)
    s_mag = np.abs(S(1j * omega))
    t_mag = np.abs(T(1j * omega))
    below = np.flatnonzero(t_mag < 1 / math.sqrt(2))
    bandwidth = math.nan
    if below.size and below[0] > 0:
        k = below[0]
        bandwidth = float(brentq(lambda w: abs(T(1j * w)) - 1 / math.sqrt(2), omega[k - 1], omega[k], xtol=1e-14,
                                 rtol=1e-12))
    elif below.size:
        bandwidth = float(omega[0])
    dm = float(dm)
    low_high = ((1 - dm / 2) / (1 + dm / 2), (1 + dm / 2) / (1 - dm / 2)) if dm < 2 else (0.0, math.inf)
    return Margins(
        gain_margin=float(gm), phase_margin=float(pm), phase_crossover=float(w_pc) if np.isfinite(gm) else math.nan,
        gain_crossover=float(w_gc), disk_margin=dm, disk_gain_margin=low_high, disk_phase_margin=float(dpm),
        sensitivity_peak=float(s_mag.max()), sensitivity_peak_frequency=float(omega[s_mag.argmax()]),
        complementary_peak=float(t_mag.max()), bandwidth=bandwidth)
