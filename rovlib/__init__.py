"""rovlib: depth control of remotely operated vehicles by feedback linearization.

The companion library of the book. Data flows one way::

    vehicles -> designs -> laws (controllers) -> simulation -> metrics, plotting

>>> import rovlib as rl
>>> controller = rl.Controller(rl.SIRI, lam=0.1)
>>> response = rl.simulate(rl.SIRI, controller, rl.step(2.0), t_final=100.0)
>>> round(float(response.z[-1]), 2)
2.0
"""

from .designs import (FLCStepLimits, LQRDesign, ZieglerNichols, augment, closed_loop_transfer, error_model,
                      flc_step_limits, lqr, pole_placement, ziegler_nichols)
from .laws import PID, Controller, OpenLoop, StateFeedback
from .metrics import StepMetrics, critically_damped_settling_time, step_metrics
from .references import Reference, staircase, step
from .simulation import Response, simulate
from .vehicles import KGF, NEROV, RRC, SIRI, VEHICLES, Vehicle, get_vehicle

__all__ = [
    "KGF", "Vehicle", "SIRI", "RRC", "NEROV", "VEHICLES", "get_vehicle",
    "Reference", "step", "staircase",
    "PID", "StateFeedback", "Controller", "OpenLoop",
    "error_model", "augment", "ZieglerNichols", "ziegler_nichols", "pole_placement", "LQRDesign", "lqr",
    "FLCStepLimits", "flc_step_limits", "closed_loop_transfer",
    "Response", "simulate",
    "StepMetrics", "step_metrics", "critically_damped_settling_time",
]
