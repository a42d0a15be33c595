"""Chapter 8's 2-DOF lab: a shaped reference fed forward through the FLC, integral feedback, on the nominal plant
and a mismatched one."""

from __future__ import annotations

from .. import twodof
from .._validate import boolean, distance
from ..optimal import minimum_time
from ..vehicles import get_vehicle
from .core import TWO_DOF_DT, VEHICLE, LabDesign, LabSettings, Parameter

__all__ = ["MISMATCHES", "TWO_DOF_LAB"]

MISMATCHES = tuple(f"m x{km:g}, c x{kc:g}" for km in twodof.MASS_FACTORS for kc in twodof.DRAG_FACTORS)
"""The 2-DOF lab's choice of mismatch: true mass and drag over the model's, in the order of
`rovlib.mismatched_plants` (whose plants are named ``"SIRI (m x1.2, c x0.7)"``)."""



def _two_dof_design(thrust_margin: float, speed_margin: float, lam: float, step: float, vehicle: str,
                    mismatch: str, robust: bool) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    robust = boolean("robust", robust)
    if mismatch not in MISMATCHES:
        raise ValueError(f"mismatch must be one of {list(MISMATCHES)}; got {mismatch!r}")
    controller = twodof.two_dof_controller(vehicle, lam)
    plants = twodof.mismatched_plants(vehicle)
    move = twodof.shaped_move(vehicle, step, thrust_margin, speed_margin, plants=plants if robust else None)
    plant = plants[MISMATCHES.index(mismatch)]
    return LabDesign(controller, move.duration + twodof.RUN_TIME_CONSTANTS / controller.lam, move.as_reference(),
                     (vehicle, plant), ("nominal plant", f"mismatch {mismatch}"), TWO_DOF_DT, move,
                     minimum_time(vehicle, step).duration, robust)


TWO_DOF_LAB = LabSettings(
    name="two_dof", title="2-DOF: shaped reference + FLC + integral",
    parameters=(Parameter("thrust_margin", "thrust margin μ_u", 0.1, low=0.0, high=twodof.MAX_THRUST_MARGIN,
                          step=twodof.MARGIN_STEP),
                Parameter("speed_margin", "speed margin μ_w", 0.1, low=0.0, high=twodof.MAX_SPEED_MARGIN,
                          step=twodof.MARGIN_STEP),
                Parameter("lam", "FLC gain λ", twodof.LAM, "1/s", low=0.1, high=4.0, step=0.05, log=True),
                Parameter("step", "distance D", 8.0, "m", low=1.0, high=20.0, step=0.5), VEHICLE,
                Parameter("mismatch", "mismatched plant: true mass m and drag c over the model's", "m x1.2, c x0.7",
                          options=MISMATCHES),
                Parameter("robust", "reference shaped for the nine plants", False, options=(False, True))),
    design=_two_dof_design, readout="plants", legend=("nominal plant", "mismatched plant"))
"""2-DOF: the thrust and speed margins of the shaped move (fractions of the limits, up to the search's bounds in
`rovlib.twodof`), lambda (0.1 to 4 1/s, log), the distance, the vehicle, the mismatched plant shown next to the
nominal one and whether the move is shaped for all nine plants (`rovlib.twodof.shaped_move`)."""
