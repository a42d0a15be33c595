"""Chapter 10's real vehicle lab: a sampled controller, a noisy depth sensor, an estimated speed and a thruster with
a lag and a deadband."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from .._validate import instance, nonnegative, positive
from ..designs import closed_loop_transfer
from ..laws import Controller
from ..simulation import Response
from ..vehicles import get_vehicle
from .core import VEHICLE, LabDesign, LabRun, LabSettings, Parameter

if TYPE_CHECKING:
    from ..vehicles import Vehicle

__all__ = ["RV_STEP", "RV_T_FINAL", "RV_T_FINAL_NOISY", "RV_CYCLE_SINCE", "RV_SEED", "RV_CYCLE_MIN_AMPLITUDE",
           "RV_FAST_INTEGRAL", "real_vehicle_designs", "EstimatedRun", "estimated_run", "REAL_VEHICLE_LAB"]

RV_STEP = 8.0
"""Step of the real vehicle lab [m]."""

RV_T_FINAL = 1800.0
"""Run length of the real vehicle lab with an exact depth [s]: long enough for a deadband's limit cycle of about ten
minutes (chapter 10) to complete a whole period after `RV_CYCLE_SINCE`."""

RV_T_FINAL_NOISY = 200.0
"""Run length of the real vehicle lab with depth noise [s], as chapter 10's noise runs: a limit cycle is measured
only without noise (noise adds crossings of its own, `rovlib.limit_cycle`), and the seeded noise the static lab
reads is that of a 200 s run."""

RV_CYCLE_SINCE = 600.0
"""Start of the window in which the real vehicle lab looks for a limit cycle (`rovlib.limit_cycle`) [s]."""

RV_CYCLE_MIN_AMPLITUDE = 0.005
"""Smallest depth amplitude the real vehicle lab calls a limit cycle [m], half the specification's 1 cm."""

RV_SEED = 1
"""Seed of the real vehicle lab's depth noise (`rovlib.Sensor`); the sliding mode lab's."""

RV_FAST_INTEGRAL = "PP, integral pole -0.01"
"""The real vehicle lab's design that hunts in a deadband: chapter 10's pole placement with the book's two fast
poles and an integral pole at -0.01 1/s."""


@lru_cache(maxsize=8)
def _real_vehicle_designs(vehicle: str) -> dict:
    from ..designs import pole_placement as place
    from ..tuning import book_designs

    vehicle_ = get_vehicle(vehicle)
    designs = dict(book_designs(vehicle_))
    pp = designs["PP"]
    fast = np.sort(closed_loop_transfer(vehicle_, pp.lam, pp.outer).poles().real)[:2]
    designs[RV_FAST_INTEGRAL] = Controller(vehicle_, pp.lam, place(vehicle_, pp.lam, [*fast, -0.01]))
    return designs


def real_vehicle_designs(vehicle: Vehicle | str) -> dict:
    """The designs the real vehicle lab offers: `rovlib.book_designs` and chapter 10's `RV_FAST_INTEGRAL`.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.

    Returns
    -------
    dict of str to Controller
        Cached per vehicle (`rovlib.book_designs` builds the book's designs from the picks of its search).
    """
    return _real_vehicle_designs(get_vehicle(vehicle).name)


@dataclass(frozen=True)
class EstimatedRun:
    """What the real vehicle lab shows beyond the run: the controller's view of it and a limit cycle, if any.

    Attributes
    ----------
    estimate : Response
        The run as the law read and asked for it: `z` the depth it used, `w` the speed it used, `u` its command
        clipped to the thrust limit (`u` of the run is what the thruster delivered).
    cycle : MeasuredCycle or None
        The limit cycle `rovlib.limit_cycle` measures from `RV_CYCLE_SINCE` on, when the run has no noise and it
        completes a whole period of at least `RV_CYCLE_MIN_AMPLITUDE`; None otherwise.
    """

    estimate: object
    cycle: object


def estimated_run(sensor, response) -> EstimatedRun:
    """Re-run the sensor's estimator over a sampled run to recover the speed the law used, and look for a cycle.

    Parameters
    ----------
    sensor : Sensor
        The run's sensor.
    response : Response
        A sampled run of `rovlib.simulate` with that sensor.

    Returns
    -------
    EstimatedRun
    """
    from ..cycles import limit_cycle
    from ..parts import Sensor

    instance("sensor", sensor, Sensor, "a Sensor")
    instance("response", response, Response, "a Response")

    n, umax = len(response.t), response.vehicle.thrust_max
    noise = sensor.depth_noise(n)
    estimate = sensor.estimator(response.sample_time)
    z_used, w_used = np.empty(n), np.empty(n)
    previous = 0.0
    for k, (z, w, command) in enumerate(zip(response.z.tolist(), response.w.tolist(), response.u_cmd.tolist())):
        depth = z + float(noise[k])
        z_used[k], w_used[k] = (depth, w) if estimate is None else estimate(k, depth, w, previous)
        previous = min(max(command, -umax), umax)
    view = Response(t=response.t, z=z_used, w=w_used, u=np.clip(response.u_cmd, -umax, umax), u_cmd=response.u_cmd,
                    r=response.r, z_measured=z_used, integral=response.integral, vehicle=response.vehicle,
                    sample_time=response.sample_time, reference=response.reference)
    cycle = None
    if sensor.noise_std == 0.0:
        try:
            found = limit_cycle(response, RV_CYCLE_SINCE)
        except ValueError:
            found = None
        if found is not None and found.depth_amplitude >= RV_CYCLE_MIN_AMPLITUDE:
            cycle = found
    return EstimatedRun(view, cycle)


def _real_vehicle_design(design: str, sample_time: float, noise_std: float, estimator: str, lag: float,
                         deadband: float, vehicle: str) -> LabDesign:
    from ..digital import speed_sensor
    from ..parts import Thruster
    from ..references import step

    vehicle = get_vehicle(vehicle)
    designs = _real_vehicle_designs(vehicle.name)
    if design not in designs:
        raise ValueError(f"design must be one of {list(designs)}; got {design!r}")
    controller = designs[design]
    sample_time = positive("sample_time", sample_time, "s")
    noise_std = nonnegative("noise_std", noise_std, "m")
    sensor = speed_sensor(controller, estimator, sample_time, noise_std, RV_SEED)
    actuator = Thruster(deadband, lag)
    run = LabRun(controller, vehicle, step(RV_STEP), sample_time, sensor, actuator)
    t_final = RV_T_FINAL if noise_std == 0.0 else RV_T_FINAL_NOISY
    return LabDesign(controller, t_final, RV_STEP, (vehicle,), (vehicle.name,), sample_time, runs=(run,))


REAL_VEHICLE_LAB = LabSettings(
    name="real_vehicle", title="The real vehicle: sampling, depth noise, speed estimate, thruster",
    parameters=(Parameter("design", "design", "PP", options=("FLC", "PID", "PP", "LQR", RV_FAST_INTEGRAL)),
                Parameter("sample_time", "sample time T", 0.1, "s", low=0.1, high=2.0,
                          options=(0.1, 0.2, 0.5, 1.0, 2.0)),
                Parameter("noise_std", "depth noise σ", 0.02, "m", low=0.0, high=0.05,
                          options=(0.0, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05)),
                Parameter("estimator", "speed the law reads", "kalman", options=("measured", "difference", "kalman")),
                Parameter("lag", "thruster lag τ", 0.0, "s", low=0.0, high=1.0, step=0.05),
                Parameter("deadband", "thruster deadband δ", 0.0, "N", low=0.0, high=3.0, step=0.1),
                VEHICLE),
    design=_real_vehicle_design, readout="real_vehicle", legend=("vehicle", "as the controller reads and asks"))
"""The real vehicle (chapter 10): one of the book's designs (`real_vehicle_designs`) on its vehicle's 8 m step,
sampled every `sample_time` with seeded depth noise, the speed measured, a finite difference or a Kalman estimate
(`rovlib.digital.simulate_estimated`'s), through a thruster with a lag and a deadband (`rovlib.Thruster`), for
`RV_T_FINAL` (`RV_T_FINAL_NOISY` with noise); a limit cycle is measured when one appears (`estimated_run`)."""
