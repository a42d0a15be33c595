"""The step labs: the FLC alone and the FLC with a PID, pole-placement or LQR outer loop, on a step.

Each design is a step of ``values["step"]`` on the controller's model (`rovlib.labs.core.step_design`), for
`rovlib.labs.core.run_length`. The state-feedback labs fix lambda at `rovlib.labs.core.LAM`, since their
closed-loop poles do not depend on it.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from .._validate import boolean, distance, flc_gain, integer, nonnegative, number, positive
from ..designs import lqr, pole_placement, ziegler_nichols
from ..laws import PID, Controller
from ..vehicles import VEHICLES, get_vehicle
from .core import LAM, STEP, VEHICLE, LabDesign, LabSettings, Parameter, step_design

if TYPE_CHECKING:
    from ..vehicles import Vehicle

__all__ = ["pair_poles", "weight_stops", "ziegler_nichols_pid", "FLC_LAB", "PID_LAB", "POLE_PLACEMENT_LAB",
           "LQR_LAB"]


def pair_poles(omega_n: float, zeta: float, integral_pole: float) -> list[complex | float]:
    """A pole pair of natural frequency `omega_n` [rad/s] and damping `zeta`, and a real pole at ``-integral_pole``.

    Parameters
    ----------
    omega_n : float
        Natural frequency of the pair [rad/s].
    zeta : float
        Damping ratio of the pair; ``zeta >= 1`` gives two real poles.
    integral_pole : float
        Speed of the third, real pole [1/s].

    Returns
    -------
    list
        Three poles [1/s]: the pair (real when ``zeta >= 1``) and ``-integral_pole``.

    Raises
    ------
    ValueError
        If `omega_n` or `integral_pole` is not a finite number > 0, or `zeta` is not in [-1e3, 1e3].

    Examples
    --------
    >>> pair_poles(0.5, 1.0, 2.0)
    [-0.5, -0.5, -2.0]
    """
    omega_n = positive("omega_n", omega_n, "rad/s")
    zeta = number("zeta", zeta, low=-1e3, high=1e3)
    integral_pole = positive("integral_pole", integral_pole, "1/s")
    root = omega_n * np.sqrt(complex(zeta**2 - 1.0))
    pair = [-zeta * omega_n + root, -zeta * omega_n - root]
    if zeta >= 1:
        pair = [float(p.real) for p in pair]
    return [*pair, -integral_pole]


def weight_stops(low_exponent: int, high_exponent: int, *, zero: bool) -> tuple[float, ...]:
    """Stops of a stepped logarithmic slider: 1, 2, 5 times each power of ten, and 0 first when `zero`.

    Parameters
    ----------
    low_exponent, high_exponent : int
        The stops run from ``10**low_exponent`` to ``10**high_exponent``.
    zero : bool
        Whether 0 is the lowest stop.

    Returns
    -------
    tuple of float

    Raises
    ------
    ValueError
        If an exponent is outside [-300, 300] or `high_exponent` is not above `low_exponent`.
    TypeError
        If an exponent is not an integer or `zero` not a bool.

    Examples
    --------
    >>> weight_stops(-1, 1, zero=True)
    (0.0, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0)
    """
    low_exponent = integer("low_exponent", low_exponent, low=-300, high=299)
    high_exponent = integer("high_exponent", high_exponent, low=low_exponent + 1, high=300)
    zero = boolean("zero", zero)
    stops = [float(f"{m}e{k}") for k in range(low_exponent, high_exponent) for m in (1, 2, 5)]
    return (*([0.0] if zero else []), *stops, float(f"1e{high_exponent}"))


def _nearest_stop(stops: tuple[float, ...], value: float) -> float:
    return min((s for s in stops if s > 0), key=lambda s: abs(math.log10(s / value)))


def _lam(high: float) -> Parameter:
    return Parameter("lam", "FLC gain λ", LAM, "1/s", low=0.02, high=high, step=0.01)


# --- FLC alone --------------------------------------------------------------------------------------------------

def _flc_design(lam: float, step: float, vehicle: str) -> LabDesign:
    step = distance("step", step, signed=True)
    return step_design(Controller(get_vehicle(vehicle), lam), step)


FLC_LAB = LabSettings(name="flc", title="FLC alone", parameters=(_lam(1.0), STEP, VEHICLE), design=_flc_design)
"""The FLC alone: lambda (0.02 to 1 1/s), the step size and the vehicle."""


# --- FLC + PID --------------------------------------------------------------------------------------------------

def ziegler_nichols_pid(vehicle: str, lam: float) -> PID:
    """The classic Ziegler-Nichols PID of a vehicle, cached: the PID lab's readout shows it on every change.

    Parameters
    ----------
    vehicle : str
        Vehicle name.
    lam : float
        FLC gain lambda > 0 [1/s].

    Returns
    -------
    PID
        ``rovlib.ziegler_nichols(vehicle, lam).pid``.

    Raises
    ------
    ValueError
        If the vehicle is unknown or `lam` out of range.
    """
    return _ziegler_nichols_pid(get_vehicle(vehicle).name, flc_gain(lam))


@lru_cache(maxsize=64)
def _ziegler_nichols_pid(vehicle: str, lam: float) -> PID:
    return ziegler_nichols(vehicle, lam).pid


def _pid_initial(vehicle: Vehicle) -> dict:
    zn = _ziegler_nichols_pid(vehicle.name, LAM)
    return {"kp": round(zn.kp, 1), "ki": round(zn.ki, 2), "kd": round(zn.kd, 1)}


def _pid_design(kp: float, ki: float, kd: float, lam: float, step: float, vehicle: str,
                anti_windup: bool) -> LabDesign:
    step = distance("step", step, signed=True)
    return step_design(Controller(get_vehicle(vehicle), lam, PID(kp, ki, kd), anti_windup=anti_windup), step)


def _pid_classic(*, vehicle: str, lam: float, **_) -> PID:
    return ziegler_nichols_pid(vehicle, lam)


_SIRI_PID = _pid_initial(VEHICLES["SIRI"])
PID_LAB = LabSettings(
    name="pid", title="FLC + PID",
    parameters=(Parameter("kp", "k_p", _SIRI_PID["kp"], "N/m", low=0.0, high=60.0, step=0.5),
                Parameter("ki", "k_i", _SIRI_PID["ki"], "N/(m s)", low=0.0, high=12.0, step=0.05),
                Parameter("kd", "k_d", _SIRI_PID["kd"], "N s/m", low=0.0, high=100.0, step=0.5),
                _lam(0.5), STEP, VEHICLE,
                Parameter("anti_windup", "anti-windup", False, options=(False, True))),
    design=_pid_design, initial=_pid_initial, classic=_pid_classic)
"""FLC + PID: the three gains (starting at the initial vehicle's Ziegler-Nichols gains at lambda = 0.1), lambda
(0.02 to 0.5 1/s), the step, the vehicle and back-calculation anti-windup."""


# --- FLC + pole placement ---------------------------------------------------------------------------------------

def _pole_placement_design(omega_n: float, zeta: float, integral_pole: float, step: float,
                           vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step, signed=True)
    try:
        outer = pole_placement(vehicle, LAM, pair_poles(omega_n, zeta, integral_pole))
    except ValueError as err:
        if str(err).startswith(("omega_n", "zeta", "integral_pole")):
            raise
        raise ValueError(f"omega_n, zeta, integral_pole: {err}") from None
    return step_design(Controller(vehicle, LAM, outer), step)


POLE_PLACEMENT_LAB = LabSettings(
    name="pole_placement", title="FLC + pole placement",
    parameters=(Parameter("omega_n", "pair ω_n", 0.1, "rad/s", low=0.01, high=2.0, step=0.05, log=True),
                Parameter("zeta", "pair damping ζ", 1.0, low=-0.2, high=2.0, step=0.05),
                Parameter("integral_pole", "integral pole −p₃", 0.1, "1/s", low=0.01, high=50.0, step=0.05,
                          log=True),
                STEP, VEHICLE),
    design=_pole_placement_design)
"""FLC + pole placement: a pole pair (omega_n, zeta) and an integral pole ``-p3``; lambda fixed at `LAM`."""


# --- FLC + LQR --------------------------------------------------------------------------------------------------

def _lqr_design(q_depth: float, q_speed: float, q_integral: float, R: float, step: float,
                vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step, signed=True)
    weights = [nonnegative(name, value, unit) for name, value, unit in (
        ("q_depth", q_depth, "1/m^2"), ("q_speed", q_speed, "s^2/m^2"), ("q_integral", q_integral, "1/(m s)^2"))]
    try:
        outer = lqr(vehicle, LAM, weights, R)
    except ValueError as err:
        if str(err).startswith("R must"):
            raise
        raise ValueError(f"q_depth, q_speed, q_integral, R: {err}") from None
    return step_design(Controller(vehicle, LAM, outer), step)


def _weight(name: str, label: str, unit: str, low: int, high: int, default: float, zero: bool) -> Parameter:
    stops = weight_stops(low, high, zero=zero)
    return Parameter(name, label, _nearest_stop(stops, default), unit, low=stops[0], high=stops[-1], log=True,
                     options=stops)


LQR_LAB = LabSettings(
    name="lqr", title="FLC + LQR",
    parameters=(_weight("q_depth", "Q depth", "1/m²", -4, 2, 1.0, True),
                _weight("q_speed", "Q speed", "s²/m²", -4, 2, 1.0, True),
                _weight("q_integral", "Q integral", "1/(m s)²", -6, 1, 1e-2, True),
                _weight("R", "R", "1/N²", -6, 0, 1e-3, False),
                STEP, VEHICLE),
    design=_lqr_design)
"""FLC + LQR: the diagonal of Q and R on 1-2-5 stops (0 included for Q); lambda fixed at `LAM`."""
