"""ROV heave parameters: the three vehicles of the paper.

A `Vehicle` holds what the heave model ``m z'' + c z'|z'| + d = u`` and its limits need, in SI units. The paper gives
thrust limits in kilogram-force; they are converted to newtons here, once, with `KGF`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ._validate import number

__all__ = ["KGF", "Vehicle", "SIRI", "RRC", "NEROV", "VEHICLES", "get_vehicle", "mismatched_plant", "PARAMETER_RANGES",
           "FACTOR_RANGE"]

KGF = 9.80665
"""Newtons per kilogram-force (standard gravity) [N/kgf]."""

PARAMETER_RANGES = {"mass": (1e-6, 1e9, "kg"), "drag": (1e-12, 1e9, "kg/m"), "thrust_max": (1e-6, 1e9, "N"),
                    "speed_max": (1e-6, 1e6, "m/s")}
"""Allowed range and unit of each `Vehicle` parameter: far wider than any vehicle, narrow enough that the derived
quantities (terminal speed, time constants, squares of gains) stay finite in double precision."""

FACTOR_RANGE = (1e-3, 1e3)
"""Allowed true/model ratio of mass and drag in `mismatched_plant`."""


@dataclass(frozen=True)
class Vehicle:
    """Heave-axis parameters of a remotely operated vehicle.

    Parameters
    ----------
    name : str
        Short name, used in tables and legends.
    mass : float
        Rigid-body mass plus hydrodynamic added mass in heave, m [kg].
    drag : float
        Quadratic damping coefficient c in ``c z'|z'|`` [kg/m].
    thrust_max : float
        Largest vertical thrust the thrusters give, in either direction [N].
    speed_max : float
        Largest allowed vertical speed, a design specification [m/s].
    mass_factor, drag_factor : float, optional
        True mass and drag over those of `nominal`, each > 0; default 1. Set by `mismatched_plant`.
    nominal : Vehicle, optional
        The model this vehicle is a mismatched version of (the controller's model); default None, a vehicle that is
        its own model. Set by `mismatched_plant`.

    Raises
    ------
    ValueError
        If `mass`, `drag`, `thrust_max` or `speed_max` is not a finite number in its `PARAMETER_RANGES` (mass in
        [1e-6, 1e9] kg, drag in [1e-12, 1e9] kg/m, thrust_max in [1e-6, 1e9] N, speed_max in [1e-6, 1e6] m/s), or
        `name` is empty; if a factor differs from 1 without a `nominal`, or the mass and drag are not the
        nominal's times the factors.
    TypeError
        If `name` is not a string, a parameter is not a real number (``True`` is not a mass), or `nominal` is not a
        Vehicle.

    Examples
    --------
    >>> import rovlib as rl
    >>> round(rl.SIRI.thrust_max, 2)
    96.11
    """

    name: str
    mass: float
    drag: float
    thrust_max: float
    speed_max: float
    mass_factor: float = 1.0
    drag_factor: float = 1.0
    nominal: Vehicle | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a string; got {self.name!r} ({type(self.name).__name__})")
        if not self.name.strip():
            raise ValueError("name must be a non-empty string")
        for key, (low, high, unit) in PARAMETER_RANGES.items():
            object.__setattr__(self, key, number(key, getattr(self, key), unit, low=low, high=high))
        for key in ("mass_factor", "drag_factor"):
            object.__setattr__(self, key, number(key, getattr(self, key), "true/model ratio", low=0.0, low_open=True))
        if self.nominal is None:
            if (self.mass_factor, self.drag_factor) != (1.0, 1.0):
                raise ValueError("mass_factor and drag_factor must be 1 for a vehicle without a nominal model; "
                                 "use mismatched_plant")
        elif not isinstance(self.nominal, Vehicle):
            raise TypeError(f"nominal must be a Vehicle or None; got {type(self.nominal).__name__}")
        elif not (math.isclose(self.mass, self.mass_factor * self.nominal.mass, rel_tol=1e-12)
                  and math.isclose(self.drag, self.drag_factor * self.nominal.drag, rel_tol=1e-12)):
            raise ValueError("mass and drag must be the nominal model's times mass_factor and drag_factor")

    @property
    def terminal_speed(self) -> float:
        """Steady vertical speed under full thrust, ``sqrt(thrust_max / drag)`` [m/s]."""
        return math.sqrt(self.thrust_max / self.drag)

    @property
    def model(self) -> Vehicle:
        """The controller's model of this vehicle: `nominal`, or the vehicle itself if it has none."""
        return self if self.nominal is None else self.nominal

    @property
    def is_nominal(self) -> bool:
        """Whether the vehicle's mass and drag are its model's (both factors 1)."""
        return self.mass_factor == 1.0 and self.drag_factor == 1.0


# The numbers are the paper's (Sec. 2): SIRI from ARMTEC Tecnologia em Robótica, RRC from its ref. [7], NEROV from
# its ref. [8]. Thrust limits are printed in kgf.
SIRI = Vehicle("SIRI", mass=123.275, drag=72.5, thrust_max=9.8 * KGF, speed_max=0.5)
RRC = Vehicle("RRC", mass=115.0, drag=104.4, thrust_max=4.5 * KGF, speed_max=0.2)
NEROV = Vehicle("NEROV", mass=180.0, drag=150.0, thrust_max=3.0 * KGF, speed_max=0.6)

VEHICLES: dict[str, Vehicle] = {v.name: v for v in (SIRI, RRC, NEROV)}
"""The paper's three vehicles by name."""


def get_vehicle(vehicle: str | Vehicle, name: str = "vehicle") -> Vehicle:
    """Return a `Vehicle`, looking a name up in `VEHICLES`.

    Parameters
    ----------
    vehicle : str or Vehicle
        A vehicle, or one of the names ``"SIRI"``, ``"RRC"``, ``"NEROV"`` (any case).
    name : str, optional
        The parameter's name in error messages; default ``"vehicle"``.

    Returns
    -------
    Vehicle

    Raises
    ------
    ValueError
        If the name is not one of the known vehicles.
    TypeError
        If `vehicle` is neither a Vehicle nor a string.
    """
    if isinstance(vehicle, Vehicle):
        return vehicle
    if not isinstance(vehicle, str):
        raise TypeError(f"{name} must be a Vehicle or one of the names {sorted(VEHICLES)}; got {vehicle!r} "
                        f"({type(vehicle).__name__})")
    key = vehicle.upper()
    if key not in VEHICLES:
        raise ValueError(f"{name} must be one of {sorted(VEHICLES)} or a Vehicle; got {vehicle!r}")
    return VEHICLES[key]


def mismatched_plant(model: Vehicle | str, mass_factor: float, drag_factor: float) -> Vehicle:
    """The true plant whose mass and drag are the model's times the given factors (same limits).

    Parameters
    ----------
    model : Vehicle or str
        The controller's model.
    mass_factor, drag_factor : float
        True mass and drag over the model's, each in `FACTOR_RANGE` ([0.001, 1000]).

    Returns
    -------
    Vehicle
        Named like ``"SIRI (m x1.2, c x0.7)"``, with `mass_factor`, `drag_factor` and `nominal` (the model) set.

    Raises
    ------
    ValueError
        If a factor is not a finite number in `FACTOR_RANGE`, the mismatched mass or drag leaves the range of
        `Vehicle`, or the model is unknown.

    Examples
    --------
    >>> plant = mismatched_plant("SIRI", 1.2, 0.7)
    >>> plant.name, round(plant.mass / SIRI.mass, 2), plant.thrust_max == SIRI.thrust_max
    ('SIRI (m x1.2, c x0.7)', 1.2, True)
    >>> plant.mass_factor, plant.drag_factor, plant.nominal is SIRI
    (1.2, 0.7, True)
    """
    model = get_vehicle(model, "model")
    km, kc = (number(name, value, "true/model ratio", low=FACTOR_RANGE[0], high=FACTOR_RANGE[1])
              for name, value in (("mass_factor", mass_factor), ("drag_factor", drag_factor)))
    for name, field, factor in (("mass_factor", "mass", km), ("drag_factor", "drag", kc)):
        low, high, unit = PARAMETER_RANGES[field]
        if not low <= factor * getattr(model, field) <= high:
            raise ValueError(f"{name}: {factor:g} times the model's {field} is outside [{low:g}, {high:g}] {unit}")
    return Vehicle(f"{model.name} (m x{km:g}, c x{kc:g})", km * model.mass, kc * model.drag, model.thrust_max,
                   model.speed_max, mass_factor=km, drag_factor=kc, nominal=model)
