"""rovlib: depth control of remotely operated vehicles by feedback linearization.

The companion library of the book. Data flows one way; each arrow is an import::

    vehicles -> laws <- designs              (designs return the outer loops that laws define)
    vehicles -> estimation -> parts          (the Kalman speed filter, then the sensor that runs it)
    references, laws, parts -> simulation -> metrics -> specification
    designs, simulation, metrics, specification -> tuning, paper
    optimal, twodof -> mpc                    (model predictive control, a law with its own sample time)
    tables, prose, plotting                   (presentation: they format the results they are given)
    labs                                      (the interactive front end: designs, simulates, presents)

`laws` owns the control law (`LawCoefficients`); `simulation` only reads it; `specification` says once what
"meets the paper's specification" means; `tuning` finds the fastest feasible member of each design family
(`book_designs`).

>>> import rovlib as rl
>>> controller = rl.Controller(rl.SIRI, lam=0.1)
>>> response = rl.simulate(rl.SIRI, controller, rl.step(2.0), t_final=100.0)
>>> round(float(response.z[-1]), 2)
2.0
"""

from . import exercises
from .batch import BatchMetrics, BatchResponse, simulate_batch
from .cycles import LateSpread, MeasuredCycle, late_spread, limit_cycle
from .designs import (FLCStepLimits, LQRDesign, ZieglerNichols, augment, bryson_weights, closed_loop_transfer,
                      error_model, flc_step_limits, lqr, pole_placement, ziegler_nichols)
from .laws import PID, Controller, LawCoefficients, OpenLoop, StateFeedback
from .mpc import ModelPredictive, mpc_design
from .optimal import MinimumTimeMove, minimum_time
from .parts import DifferenceSpeed, KalmanSpeed, Law, Sensor, Thruster
from .prose import Prose
from .metrics import StepMetrics, critically_damped_settling_time, step_metrics
from .references import Reference, Staircase, Trajectory, staircase, step, trajectory
from .simulation import Response, simulate
from .specification import PAPER_SPECIFICATION, Clause, Specification, Violation
from .twodof import (MarginScan, TwoDofDesign, fastest_design, margin_frontier, margin_scan,
                     mismatched_plants)
from .tuning import Candidate, Tuning, book_designs, book_tunings, fastest_feasible
from .vehicles import KGF, NEROV, RRC, SIRI, VEHICLES, Vehicle, get_vehicle, mismatched_plant

__all__ = [
    "KGF", "Vehicle", "SIRI", "RRC", "NEROV", "VEHICLES", "get_vehicle", "mismatched_plant",
    "Reference", "Staircase", "Trajectory", "step", "staircase", "trajectory",
    "LawCoefficients", "PID", "StateFeedback", "Controller", "OpenLoop",
    "error_model", "augment", "ZieglerNichols", "ziegler_nichols", "pole_placement", "LQRDesign", "lqr",
    "bryson_weights", "FLCStepLimits", "flc_step_limits", "closed_loop_transfer",
    "Response", "simulate", "Law", "Sensor", "KalmanSpeed", "DifferenceSpeed", "Thruster",
    "BatchMetrics", "BatchResponse", "simulate_batch",
    "StepMetrics", "step_metrics", "critically_damped_settling_time",
    "LateSpread", "late_spread", "MeasuredCycle", "limit_cycle",
    "Specification", "PAPER_SPECIFICATION", "Clause", "Violation",
    "Candidate", "Tuning", "fastest_feasible", "book_tunings", "book_designs",
    "MinimumTimeMove", "minimum_time",
    "ModelPredictive", "mpc_design",
    "Prose",
    "TwoDofDesign", "fastest_design", "margin_frontier", "MarginScan", "margin_scan", "mismatched_plants",
]
