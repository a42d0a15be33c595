"""Chapter 7's minimum-time lab: the minimum-time move within fractions of the limits, tracked by the 2-DOF
design's feedback."""

from __future__ import annotations

from .. import twodof
from .._validate import distance, number
from ..optimal import minimum_time
from ..vehicles import get_vehicle
from .core import TWO_DOF_DT, VEHICLE, LabDesign, LabSettings, Parameter

__all__ = ["MAX_FRACTION", "MINIMUM_TIME_LAB"]

MAX_FRACTION = 0.99
"""Largest fraction of the thrust and speed limits the minimum-time lab's move may use. At the full limits the
feedforward alone asks for the limit itself: the feedback has nothing left to correct with, and whether the run
saturates or passes the speed limit is decided by the integrator's rounding (by 1e-10 of the limit)."""


def _minimum_time_design(thrust_fraction: float, speed_fraction: float, step: float, vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    thrust_fraction = number("thrust_fraction", thrust_fraction, "fraction of thrust_max", low=0.0,
                             high=MAX_FRACTION, low_open=True)
    speed_fraction = number("speed_fraction", speed_fraction, "fraction of speed_max", low=0.0,
                            high=MAX_FRACTION, low_open=True)
    controller = twodof.two_dof_controller(vehicle)
    move = twodof.shaped_move(vehicle, step, 1.0 - thrust_fraction, 1.0 - speed_fraction)
    return LabDesign(controller, move.duration + twodof.RUN_TIME_CONSTANTS / controller.lam, move.as_reference(),
                     (vehicle,), ("2-DOF feedback",), TWO_DOF_DT, move, minimum_time(vehicle, step).duration)


MINIMUM_TIME_LAB = LabSettings(
    name="minimum_time", title="The minimum-time move, tracked by the 2-DOF feedback",
    parameters=(Parameter("thrust_fraction", "thrust fraction of u_max", 0.9, low=0.1,
                          high=MAX_FRACTION, step=0.01),
                Parameter("speed_fraction", "speed fraction of w_max", 0.9, low=0.1, high=MAX_FRACTION,
                          step=0.01),
                Parameter("step", "distance D", 8.0, "m", low=0.1, high=20.0, step=0.1), VEHICLE),
    design=_minimum_time_design, readout="plants")
"""The minimum-time move of chapter 7 within fractions of the thrust and speed limits (0.1 to `MAX_FRACTION` of
each), over a distance of 0.1 to 20 m, tracked on the nominal plant by the feedback of the book's 2-DOF design
(`rovlib.twodof.two_dof_controller` at `rovlib.twodof.LAM`). ``LabDesign.minimum_time`` is the vehicle's T_min at its
full limits, ``LabDesign.move`` the move at the lab's."""
