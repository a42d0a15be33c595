"""Chapter 11's sliding mode lab: the SMC on a true plant with depth noise, and the 2-DOF design on the same plant."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from .. import twodof
from .._validate import instance, nonnegative, number, positive, sequence_of
from ..optimal import minimum_time
from ..simulation import Response
from ..vehicles import get_vehicle
from .core import VEHICLE, LabDesign, LabRun, LabSettings, Parameter

if TYPE_CHECKING:
    from ..vehicles import Vehicle

__all__ = ["SMC_STEP", "SMC_T_FINAL", "SMC_SAMPLE_TIME", "SMC_SEED", "SMC_COMPARISON_MARGINS", "SMC_LATE",
           "smc_controller", "sliding_variable", "SlidingSummary", "sliding_summary", "SLIDING_MODE_LAB"]

SMC_STEP = 8.0
"""Step of the sliding mode lab [m], the chapter's."""

SMC_T_FINAL = 200.0
"""Run length of the sliding mode lab [s], the chapter's noise and sampling runs."""

SMC_SAMPLE_TIME = 0.1
"""Sample time of both runs of the sliding mode lab [s], as in the chapter's noise section: the depth noise is
sampled, and the two runs see the same noise sequence."""

SMC_SEED = 1
"""Seed of the sliding mode lab's depth noise (`rovlib.Sensor`)."""

SMC_COMPARISON_MARGINS = (0.1, 0.1)
"""Thrust and speed margins of the 2-DOF comparison run: the 2-DOF lab's defaults."""


def smc_controller(vehicle: Vehicle | str, lam: float, gain: float, boundary_layer: float, mass_spread: float,
                   drag_spread: float):
    """The lab's sliding mode controller: `rovlib.smc.sliding_mode`'s rules for the cruise speed, with the
    reader's slope and gain.

    The design's cruise speed follows from the speed limit, the boundary layer and the drag range; the slope is
    `lam`, the integral gain ``integral_ratio lam**2`` (the design's rule) and the disturbance bound the part of
    the switching gain at rest, ``K0 = D + eta m_max``, above ``eta m_max``.

    Parameters
    ----------
    vehicle : Vehicle or str
        The model.
    lam : float
        Slope of the surface, > 0 [1/s].
    gain : float
        Switching gain at rest ``K0 = D + eta m_max`` [N], above ``eta m_max``.
    boundary_layer : float
        Boundary layer phi, > 0 [m/s].
    mass_spread, drag_spread : float
        Half-widths of the designed ranges as fractions of the model, in [0, 1): ranges ``1 -+ spread``.

    Returns
    -------
    SlidingMode

    Raises
    ------
    ValueError
        If a value is out of range, the gain does not exceed ``eta m_max``, or the design has no room (its
        message).
    """
    return _smc_controller(get_vehicle(vehicle), lam, gain, boundary_layer, mass_spread, drag_spread)


def _smc_controller(vehicle: Vehicle, lam: float, gain: float, boundary_layer: float, mass_spread: float,
                    drag_spread: float):
    import inspect

    from .. import smc

    lam = positive("lam", lam, "1/s")
    mass_spread = number("mass_spread", mass_spread, low=0.0, high=0.95)
    drag_spread = number("drag_spread", drag_spread, low=0.0, high=0.95)
    defaults = inspect.signature(smc.sliding_mode).parameters
    eta, ratio = defaults["eta"].default, defaults["integral_ratio"].default
    mass_range, drag_range = (1.0 - mass_spread, 1.0 + mass_spread), (1.0 - drag_spread, 1.0 + drag_spread)
    floor = eta * vehicle.mass * mass_range[1]
    gain = number("gain", gain, "N", low=0.0, high=1e6)
    if gain <= floor:
        raise ValueError(f"gain must exceed eta m_max = {floor:.3g} N (the reaching rate times the heaviest "
                         f"mass); got {gain:g}")
    try:
        design = smc.sliding_mode(vehicle, mass_range=mass_range, drag_range=drag_range,
                                  disturbance_max=gain - floor, boundary_layer=boundary_layer, eta=eta,
                                  integral_ratio=ratio)
    except ValueError as err:       # the gain above eta m_max is the design's disturbance bound
        if "disturbance_max" not in str(err):
            raise
        raise ValueError(f"gain = {gain:g} N is too large for {vehicle.name}: {err}") from None
    return replace(design, lam=lam, k_integral=ratio * lam**2)


def sliding_variable(controller, response) -> np.ndarray:
    """The sliding variable ``s = w - w_des`` of a sliding mode run at its samples, from what the law read [m/s].

    Parameters
    ----------
    controller : SlidingMode
        The run's controller.
    response : Response
        Its run (`z_measured`, `w`, `integral`, `r`).

    Returns
    -------
    ndarray
    """
    from ..smc import SlidingMode
    instance("controller", controller, SlidingMode, "a SlidingMode")
    instance("response", response, Response, "a Response")
    return np.array([controller.command(z, w, i, r)[1] for z, w, i, r in
                     zip(response.z_measured.tolist(), response.w.tolist(), response.integral.tolist(),
                         response.r.tolist())])


SMC_LATE = 100.0
"""Start of the window over which the sliding mode lab measures chattering [s] (`rovlib.late_spread`'s default)."""


@dataclass(frozen=True)
class SlidingSummary:
    """The sliding variable of the lab's SMC run and the thrust activity of both runs.

    Attributes
    ----------
    s : ndarray
        Sliding variable of the SMC run at its samples [m/s] (`sliding_variable`).
    reach_time : float
        First sample time with ``|s| <= phi`` [s]; NaN if the run never reaches the layer.
    in_layer_pct : float
        Share of the samples from `SMC_LATE` on with ``|s| <= phi`` [%].
    thrust_std : tuple of float
        Standard deviation of the applied thrust from `SMC_LATE` on, per run [N] (`rovlib.late_spread`).
    """

    s: np.ndarray
    reach_time: float
    in_layer_pct: float
    thrust_std: tuple


def sliding_summary(controller, responses) -> SlidingSummary:
    """The `SlidingSummary` of the sliding mode lab's runs (the SMC's first).

    Parameters
    ----------
    controller : SlidingMode
        The SMC of the first run.
    responses : sequence of Response
        The lab's runs, the SMC's first.

    Returns
    -------
    SlidingSummary
    """
    from ..smc import SlidingMode
    instance("controller", controller, SlidingMode, "a SlidingMode")
    sequence_of("responses", responses, Response, "Response")
    from ..cycles import late_spread

    first = responses[0]
    s = sliding_variable(controller, first)
    inside = np.abs(s) <= controller.boundary_layer
    late = first.t >= SMC_LATE
    reach = float(first.t[np.argmax(inside)]) if inside.any() else math.nan
    return SlidingSummary(s, reach, float(100.0 * np.mean(inside[late])),
                          tuple(late_spread(r, SMC_LATE).thrust_std for r in responses))



def _sliding_mode_design(mass_spread: float, drag_spread: float, lam: float, gain: float, boundary_layer: float,
                         noise_std: float, mass_factor: float, drag_factor: float, vehicle: str) -> LabDesign:
    from ..parts import Sensor
    from ..references import step
    from ..vehicles import mismatched_plant

    vehicle = get_vehicle(vehicle)
    controller = _smc_controller(vehicle, lam, gain, boundary_layer, mass_spread, drag_spread)
    plant = mismatched_plant(vehicle, mass_factor, drag_factor)
    if plant.mass == vehicle.mass and plant.drag == vehicle.drag:
        plant = vehicle  # the exact model: the nominal vehicle itself
    sensor = Sensor(nonnegative("noise_std", noise_std, "m"), SMC_SEED)
    move = twodof.shaped_move(vehicle, SMC_STEP, *SMC_COMPARISON_MARGINS)
    comparison = twodof.two_dof_controller(vehicle, twodof.LAM)
    runs = (LabRun(controller, plant, step(SMC_STEP), SMC_SAMPLE_TIME, sensor),
            LabRun(comparison, plant, move.as_reference(), SMC_SAMPLE_TIME, sensor))
    return LabDesign(controller, SMC_T_FINAL, SMC_STEP, (plant, plant), ("sliding mode", "2-DOF"), SMC_SAMPLE_TIME,
                     move, minimum_time(vehicle, SMC_STEP).duration, False, runs=runs)


def _sliding_mode_initial(vehicle: Vehicle) -> dict:
    """The slope and the gain at rest of `rovlib.smc.sliding_mode`'s design of the vehicle, on the sliders' steps
    (the gain rounded up)."""
    from .. import smc

    design = smc.sliding_mode(vehicle)
    return {"lam": round(design.lam, 2), "gain": math.ceil(2.0 * (design.disturbance_max + design.eta *
                                                                  design.mass_max)) / 2.0}


SLIDING_MODE_LAB = LabSettings(
    name="sliding_mode", title="Sliding mode against 2-DOF on a true plant",
    parameters=(Parameter("mass_spread", "designed mass range ±", 0.2, low=0.0, high=0.5, step=0.05),
                Parameter("drag_spread", "designed drag range ±", 0.3, low=0.0, high=0.5, step=0.05),
                Parameter("lam", "surface slope λ", 0.73, "1/s", low=0.05, high=2.0, step=0.01),
                Parameter("gain", "switching gain at rest K₀", 10.5, "N", low=1.0, high=40.0, step=0.5),
                Parameter("boundary_layer", "boundary layer φ", 0.03, "m/s", low=0.003, high=0.3, step=0.05,
                          log=True),
                Parameter("noise_std", "depth noise σ", 0.02, "m", low=0.0, high=0.05, step=0.001),
                Parameter("mass_factor", "true mass m over the model's", 1.0, low=0.5, high=1.5, step=0.05),
                Parameter("drag_factor", "true drag c over the model's", 1.0, low=0.3, high=1.7, step=0.05),
                VEHICLE),
    design=_sliding_mode_design, initial=_sliding_mode_initial, readout="sliding_mode",
    legend=("sliding mode", "2-DOF"))
"""Sliding mode (chapter 11): the mass and drag ranges the SMC is designed for (``1 -+ spread``), the surface's
slope, the switching gain at rest ``K0 = D + eta m_max`` and the boundary layer (what it is designed for, then its
tuning), the depth noise, the true plant's mass and drag factors and the vehicle. Both runs, the SMC and the 2-DOF
design of chapter 8 (`SMC_COMPARISON_MARGINS`, lambda = `rovlib.twodof.LAM`), are sampled every `SMC_SAMPLE_TIME`
with the same seeded noise on the same plant."""
