"""Chapter 9's robustness lab: one of the book's designs on a true plant that is not its model."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .. import twodof
from .._validate import distance, number, one_of
from ..laws import Controller
from ..optimal import minimum_time
from ..tuning import book_designs
from ..vehicles import get_vehicle, mismatched_plant
from .core import DT, STEP, TWO_DOF_DT, VEHICLE, LabDesign, LabSettings, Parameter

if TYPE_CHECKING:
    from ..vehicles import Vehicle

__all__ = ["ROBUSTNESS_DESIGNS", "ROBUSTNESS_RUN", "book_design", "ROBUSTNESS_LAB"]

ROBUSTNESS_DESIGNS = ("FLC", "PID", "PP", "LQR", "2-DOF")
"""The designs of the robustness lab: `rovlib.book_designs` (the FLC alone and the fastest PID, pole-placement and
LQR outer loops), and the robust 2-DOF design of chapter 8 (`rovlib.fastest_design` with ``robust=True``)."""

ROBUSTNESS_RUN = 300.0
"""Length of the robustness lab's step runs [s]: that of chapter 9's small robustness atlas."""


def book_design(vehicle: Vehicle | str, name: str) -> Controller:
    """One of the book's designs of a vehicle, by the robustness lab's name, cached by rovlib.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle, the design's model.
    name : str
        One of `ROBUSTNESS_DESIGNS`.

    Returns
    -------
    Controller
        ``rovlib.book_designs(vehicle)[name]``, or for ``"2-DOF"`` the controller of
        ``rovlib.fastest_design(vehicle, robust=True)``.

    Raises
    ------
    ValueError
        If the vehicle or the name is unknown.
    """
    return _book_design(get_vehicle(vehicle), one_of("name", name, ROBUSTNESS_DESIGNS))


def _book_design(vehicle: Vehicle, name: str) -> Controller:
    return twodof.fastest_design(vehicle, robust=True).controller if name == "2-DOF" else book_designs(vehicle)[name]


def _robustness_design(design: str, mass_factor: float, drag_factor: float, disturbance: float, step: float,
                       vehicle: str) -> LabDesign:
    vehicle = get_vehicle(vehicle)
    step = distance("step", step)
    mass_factor = number("mass_factor", mass_factor, "true/model ratio", low=0.0, low_open=True, high=1e3)
    drag_factor = number("drag_factor", drag_factor, "true/model ratio", low=0.0, low_open=True, high=1e3)
    disturbance = number("disturbance", disturbance, "N", low=-vehicle.thrust_max, high=vehicle.thrust_max)
    controller = _book_design(vehicle, one_of("design", design, ROBUSTNESS_DESIGNS))
    plant = mismatched_plant(vehicle, mass_factor, drag_factor)
    label = f"true plant (m x{mass_factor:g}, c x{drag_factor:g}, d = {disturbance:g} N)"
    if design == "2-DOF":
        best = twodof.fastest_design(vehicle, robust=True)
        move = twodof.shaped_move(vehicle, step, best.thrust_margin, best.speed_margin,
                                  plants=twodof.mismatched_plants(vehicle))
        t_final, reference, dt = move.duration + twodof.RUN_TIME_CONSTANTS / controller.lam, move.as_reference(), \
            TWO_DOF_DT
    else:
        move, t_final, reference, dt = None, ROBUSTNESS_RUN, float(step), DT
    return LabDesign(controller, t_final, reference, (vehicle, plant), ("nominal plant", label), dt, move,
                     minimum_time(vehicle, step).duration, design == "2-DOF", disturbances=(0.0, disturbance),
                     design_name=design)


ROBUSTNESS_LAB = LabSettings(
    name="robustness", title="A book design on a plant that is not its model",
    parameters=(Parameter("design", "design of the book", "PP", options=ROBUSTNESS_DESIGNS),
                Parameter("mass_factor", "true mass over the model's", 0.8, low=0.6, high=1.4, step=0.05),
                Parameter("drag_factor", "true drag over the model's", 0.7, low=0.5, high=1.5, step=0.05),
                Parameter("disturbance", "trim disturbance d (up)", 0.0, "N", low=-10.0, high=10.0, step=0.1),
                STEP, VEHICLE),
    design=_robustness_design, readout="plants", legend=("nominal plant", "true plant"))
"""Robustness: one of `ROBUSTNESS_DESIGNS` of the vehicle, run on its nominal plant and on a true plant whose mass
and drag are the model's times the factors (chapter 9's atlas ranges: 0.6 to 1.4 and 0.5 to 1.5), with a constant
disturbance d (upwards, -10 to 10 N: a vehicle trimmed light has d > 0), the step (the 2-DOF design's move over
it, shaped for the nine plants with the margins of its 8 m search) and the vehicle."""
