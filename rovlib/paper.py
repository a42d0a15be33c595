"""The paper's printed results as data, and the tools that check them: Table 1, its closed loops, its noise level.

`TABLE1` holds the gains and settling times exactly as the paper prints them (its Table 1, "Results of controllers'
projects"), so that the book simulates the printed numbers rather than retyping them. The paper prints every design,
PID, pole placement (PP) and LQR, as the same three numbers ``K1 (Kp)``, ``K2 (Kd)`` and ``Ki``; read as
``v = Kp e + Kd e' + Ki int(e) dt`` with ``e = r - z`` (`PrintedDesign.pid`), the closed loop with the FLC is::

    s**3 + (2 lam + Kd/m) s**2 + (lam**2 + Kp/m) s + Ki/m

whose stability `closed_loop` checks by Routh (``a2 a1 > a0 > 0``) and by eigenvalues. `compare_designs` simulates
a set of outer loops on the standard step and tabulates the metrics, and `noise_std` turns the paper's noise
description into a standard deviation under each of its readings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping

import numpy as np

from ._validate import boolean, number, positive
from .designs import augment, closed_loop_transfer, error_model
from .laws import PID, Controller, StateFeedback
from .metrics import step_metrics
from .references import step
from .simulation import simulate
from .vehicles import Vehicle, get_vehicle

if TYPE_CHECKING:
    from .metrics import StepMetrics

__all__ = ["PrintedDesign", "TABLE1", "DESIGNS", "printed_design", "ClosedLoop", "closed_loop", "NOISE_READINGS",
           "noise_std", "DesignResult", "compare_designs"]


@dataclass(frozen=True)
class PrintedDesign:
    """One column of the paper's Table 1, as printed.

    Attributes
    ----------
    design : str
        ``"PID"``, ``"PP"`` or ``"LQR"``.
    vehicle : str
        ``"SIRI"``, ``"RRC"`` or ``"NEROV"``.
    kp : float
        Printed ``K1 (Kp)``; units not stated by the paper, read as [N/m].
    kd : float
        Printed ``K2 (Kd)``, read as [N s/m].
    ki : float
        Printed ``Ki``, read as [N/(m s)].
    settling_time : float
        Printed ``t_s`` [s] (the paper does not say which band).
    """

    design: str
    vehicle: str
    kp: float
    kd: float
    ki: float
    settling_time: float

    @property
    def pid(self) -> PID:
        """The printed gains as an outer loop, ``v = kp e + kd e' + ki int(e) dt``."""
        return PID(kp=self.kp, ki=self.ki, kd=self.kd)


DESIGNS = ("PID", "PP", "LQR")
"""The paper's three outer-loop designs, in Table 1's order."""

_PRINTED = {  # design: {vehicle: (K1 (Kp), K2 (Kd), Ki, t_s [s])}, the paper's Table 1
    "PID": {"SIRI": (0.613, 0.206, 0.233, 56.2), "RRC": (0.316, 0.221, 0.295, 61.9),
            "NEROV": (0.915, 0.022, 0.296, 58.5)},
    "PP": {"SIRI": (0.610, 0.010, 0.505, 59.4), "RRC": (0.520, 0.020, 0.652, 63.2),
           "NEROV": (0.620, 0.020, 0.050, 56.3)},
    "LQR": {"SIRI": (0.905, 0.002, 0.052, 58.1), "RRC": (0.911, 0.007, 0.756, 63.5),
            "NEROV": (0.706, 0.004, 0.950, 60.4)},
}

TABLE1: dict[str, dict[str, PrintedDesign]] = {
    design: {name: PrintedDesign(design, name, *values) for name, values in columns.items()}
    for design, columns in _PRINTED.items()}
"""The paper's Table 1 as printed: ``TABLE1[design][vehicle]`` is a `PrintedDesign`."""


def printed_design(design: str, vehicle: Vehicle | str) -> PrintedDesign:
    """Look up one printed column of Table 1.

    Parameters
    ----------
    design : str
        ``"PID"``, ``"PP"`` or ``"LQR"`` (any case).
    vehicle : Vehicle or str
        One of the paper's vehicles.

    Returns
    -------
    PrintedDesign

    Raises
    ------
    ValueError
        If the design or the vehicle is not in the table.
    TypeError
        If `design` is not a string or `vehicle` neither a Vehicle nor a string.
    """
    if not isinstance(design, str):
        raise TypeError(f"design must be one of {list(DESIGNS)}; got {design!r} ({type(design).__name__})")
    if not isinstance(vehicle, (str, Vehicle)):
        raise TypeError(f"vehicle must be a Vehicle or a name; got {vehicle!r} ({type(vehicle).__name__})")
    key = design.upper()
    if key not in TABLE1:
        raise ValueError(f"design must be one of {list(DESIGNS)}; got {design!r}")
    name = vehicle.name if isinstance(vehicle, Vehicle) else str(vehicle).upper()
    if name not in TABLE1[key]:
        raise ValueError(f"vehicle must be one of {sorted(TABLE1[key])}; got {vehicle!r}")
    return TABLE1[key][name]


@dataclass(frozen=True)
class ClosedLoop:
    """Linear closed loop of the FLC plus a PID-form outer loop, ``s**3 + a2 s**2 + a1 s + a0``.

    Attributes
    ----------
    a2, a1, a0 : float
        Coefficients: ``2 lam + kd/m`` [1/s], ``lam**2 + kp/m`` [1/s^2], ``ki/m`` [1/s^3].
    poles : ndarray, shape (3,)
        Eigenvalues of ``Aa - Ba K`` with ``K = [kp, kd, -ki]`` [1/s], sorted by real part, largest first.
    routh_stable : bool
        Whether ``a2 > 0``, ``a0 > 0`` and ``a2 a1 > a0`` (the Routh-Hurwitz test of a cubic).
    """

    a2: float
    a1: float
    a0: float
    poles: np.ndarray
    routh_stable: bool

    @property
    def stable(self) -> bool:
        """Whether every pole has a negative real part (from the eigenvalues)."""
        return bool(np.all(self.poles.real < 0))


def closed_loop(vehicle: Vehicle | str, lam: float, outer: PID | StateFeedback) -> ClosedLoop:
    """The linear closed loop (exact model, no saturation) of an outer loop on the FLC.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle; only its mass enters.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    outer : PID or StateFeedback
        The outer loop; its `law` gives the gains on ``r - z``, ``-z'`` and ``int(r - z) dt``.

    Returns
    -------
    ClosedLoop

    Raises
    ------
    ValueError
        If `lam` is not > 0 or the vehicle is unknown.
    TypeError
        If `outer` is neither a PID nor a StateFeedback.

    Notes
    -----
    The coefficients are the denominator of `rovlib.closed_loop_transfer` (the one closed-loop cubic; ``a0 = 0``
    without integral action); the poles are computed independently, as eigenvalues of the augmented system.
    """
    vehicle = get_vehicle(vehicle)
    if not isinstance(outer, (PID, StateFeedback)):
        raise TypeError(f"outer must be a PID or a StateFeedback; got {type(outer).__name__}")
    denominator = np.ravel(closed_loop_transfer(vehicle, lam, outer).den[0][0])
    a2, a1, a0 = (float(a) for a in [*denominator[1:], 0.0][:3])
    gains = outer.law
    sys = augment(error_model(vehicle, lam))
    poles = np.linalg.eigvals(sys.A - sys.B @ np.array([[gains.k_error, gains.k_speed, -gains.k_integral]]))
    poles = poles[np.argsort(-poles.real, kind="stable")]
    return ClosedLoop(a2=a2, a1=a1, a0=a0, poles=poles, routh_stable=bool(a2 > 0 and a0 > 0 and a2 * a1 > a0))


NOISE_READINGS = {
    "variance": "sigma**2 = 0.25 max|z| (read in m^2): sigma = sqrt(0.25 max|z|)",
    "std": "sigma = 0.25 max|z|",
    "variance-of-max": "sigma**2 = 0.25 max|z|**2: sigma = 0.5 max|z|",
}
"""Readings of the paper's "variance equal to 25 % of the measured maximum value", by name."""


def noise_std(max_depth: float, reading: str = "variance", fraction: float = 0.25) -> float:
    """Standard deviation of the depth noise under one reading of the paper's description.

    Parameters
    ----------
    max_depth : float
        The "measured maximum value": the largest depth of the run, > 0 [m].
    reading : str, optional
        A key of `NOISE_READINGS`: ``"variance"`` (default; ``sigma**2 = fraction * max_depth`` with the number
        taken in m^2), ``"std"`` (``sigma = fraction * max_depth``) or ``"variance-of-max"``
        (``sigma**2 = fraction * max_depth**2``).
    fraction : float, optional
        The paper's 25 %, as a fraction in (0, 1]; default 0.25.

    Returns
    -------
    float
        sigma [m].

    Raises
    ------
    ValueError
        If `max_depth` is not > 0, `fraction` is not in (0, 1], or `reading` is unknown.
    """
    max_depth = positive("max_depth", max_depth, "m")
    fraction = number("fraction", fraction, "fraction", low=0.0, high=1.0, low_open=True)
    if not isinstance(reading, str):
        raise TypeError(f"reading must be one of {list(NOISE_READINGS)}; got {reading!r}")
    if reading == "variance":
        return math.sqrt(fraction * max_depth)
    if reading == "std":
        return fraction * max_depth
    if reading == "variance-of-max":
        return math.sqrt(fraction) * max_depth
    raise ValueError(f"reading must be one of {list(NOISE_READINGS)}; got {reading!r}")


@dataclass(frozen=True)
class DesignResult:
    """One design simulated on the standard step.

    Attributes
    ----------
    label : str
        Row label, e.g. ``"PID / SIRI"``.
    vehicle : Vehicle
        The vehicle.
    outer : PID or StateFeedback
        The outer loop; ``outer.law`` holds its gains by name.
    closed_loop : ClosedLoop
        Its linear closed loop.
    metrics : StepMetrics
        Metrics of the simulated step (2 % band).
    printed_settling_time : float
        The paper's printed 2 % settling time of this design [s]; NaN when not attached.
    """

    label: str
    vehicle: Vehicle
    outer: PID | StateFeedback
    closed_loop: ClosedLoop
    metrics: StepMetrics
    printed_settling_time: float = math.nan


def compare_designs(designs: Mapping[tuple[str, str], PID | StateFeedback], lam: float, *, depth: float = 8.0,
                    t_final: float = 300.0, printed: bool = True) -> list[DesignResult]:
    """Simulate outer loops on the standard step, each beside Table 1's printed settling time.

    Parameters
    ----------
    designs : mapping
        ``{(design, vehicle name): outer loop}``, e.g. ``{("PID", "SIRI"): rl.PID(...)}``.
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    depth : float, optional
        Step size, > 0 [m]; default 8.
    t_final : float, optional
        Length of each run, > 0 [s]; default 300.
    printed : bool, optional
        Attach the paper's printed t_s (needs design names of `DESIGNS`); default True.

    Returns
    -------
    list of DesignResult
        One per design, in the order of `designs`; `rovlib.tables.design_results_table` tabulates them.

    Raises
    ------
    ValueError
        If `depth` or `t_final` is not > 0, or a vehicle or (with `printed`) a design is unknown.
    TypeError
        If `designs` is not a mapping or `printed` not a bool.
    """
    if not isinstance(designs, Mapping):
        raise TypeError(f"designs must be a mapping {{(design, vehicle name): outer loop}}; got "
                        f"{type(designs).__name__}")
    depth = positive("depth", depth, "m")
    boolean("printed", printed)
    results = []
    for (design, name), outer in designs.items():
        vehicle = get_vehicle(name)
        controller = Controller(vehicle, lam, outer)
        metrics = step_metrics(simulate(vehicle, controller, step(depth), t_final))
        printed_time = printed_design(design, vehicle).settling_time if printed else math.nan
        results.append(DesignResult(f"{design} / {vehicle.name}", vehicle, outer, closed_loop(vehicle, lam, outer),
                                    metrics, printed_time))
    return results
