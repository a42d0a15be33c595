"""The labs as data: their parameters, their designs and the length of their runs, and the registry `LABS`.

This module is the single source of what the labs are. The ipywidgets labs (`rovlib.labs.widget`) build their
sliders from it, and the static JavaScript labs of the HTML book their configuration (`rovlib.labs.web`). It
gathers, under one name, what the modules it is built from define:

* `rovlib.labs.core`: what a lab is (`Parameter`, `LabSettings`), what it runs (`LabDesign`, `LabRun`), the rules
  every lab shares (`run_length`, the output grids) and how a lab runs (`lab_runs`);
* one module per lab, or per concept where labs share one: `rovlib.labs.step_labs` (the FLC alone and its PID,
  pole-placement and LQR outer loops), `rovlib.labs.minimum_time`, `rovlib.labs.two_dof`,
  `rovlib.labs.robustness`, `rovlib.labs.sliding_mode` and `rovlib.labs.real_vehicle`, and chapter 1's and
  chapter 6's `rovlib.labs.open_loop` and `rovlib.labs.comparison`.

>>> controller, t_final = FLC_LAB.design(lam=0.1, step=8.0, vehicle="SIRI")
>>> controller.lam, t_final
(0.1, 120.0)
"""

from __future__ import annotations

from .comparison import COMPARISON_LAB
from .core import (DT, LAM, READOUTS, RUN_LADDER, STEP, TIME_CONSTANTS, TRAVEL_FACTOR, TWO_DOF_DT, VEHICLE, LabDesign,
                   LabRun, LabSettings, Parameter, closed_loop_poles, lab_runs, run_length, simulate_runs, step_design)
from .minimum_time import MAX_FRACTION, MINIMUM_TIME_LAB
from .open_loop import OPEN_LOOP_LAB
from .real_vehicle import (REAL_VEHICLE_LAB, RV_CYCLE_MIN_AMPLITUDE, RV_CYCLE_SINCE, RV_FAST_INTEGRAL, RV_SEED,
                           RV_STEP, RV_T_FINAL, RV_T_FINAL_NOISY, EstimatedRun, estimated_run, real_vehicle_designs)
from .robustness import ROBUSTNESS_DESIGNS, ROBUSTNESS_LAB, ROBUSTNESS_RUN, book_design
from .sliding_mode import (SLIDING_MODE_LAB, SMC_COMPARISON_MARGINS, SMC_LATE, SMC_SAMPLE_TIME, SMC_SEED, SMC_STEP,
                           SMC_T_FINAL, SlidingSummary, sliding_summary, sliding_variable, smc_controller)
from .step_labs import (FLC_LAB, LQR_LAB, PID_LAB, POLE_PLACEMENT_LAB, pair_poles, weight_stops,
                        ziegler_nichols_pid)
from .two_dof import MISMATCHES, TWO_DOF_LAB

__all__ = ["Parameter", "LabDesign", "LabRun", "LabSettings", "READOUTS", "lab_runs", "LAM", "DT", "TWO_DOF_DT",
           "RUN_LADDER",
           "TIME_CONSTANTS", "TRAVEL_FACTOR", "MISMATCHES", "closed_loop_poles", "run_length", "step_design",
           "pair_poles", "weight_stops", "ziegler_nichols_pid", "FLC_LAB", "PID_LAB", "POLE_PLACEMENT_LAB", "LQR_LAB",
           "TWO_DOF_LAB", "LABS", "MAX_FRACTION", "MINIMUM_TIME_LAB", "ROBUSTNESS_DESIGNS", "ROBUSTNESS_RUN",
           "book_design", "ROBUSTNESS_LAB", "SMC_STEP", "SMC_T_FINAL", "SMC_SAMPLE_TIME", "SMC_SEED",
           "SMC_COMPARISON_MARGINS", "SMC_LATE", "simulate_runs", "smc_controller", "sliding_variable",
           "SlidingSummary", "sliding_summary", "SLIDING_MODE_LAB", "RV_STEP", "RV_T_FINAL", "RV_T_FINAL_NOISY",
           "RV_CYCLE_SINCE", "RV_SEED", "RV_CYCLE_MIN_AMPLITUDE", "real_vehicle_designs",
           "EstimatedRun", "estimated_run", "REAL_VEHICLE_LAB"]

LABS = {lab.name: lab for lab in (FLC_LAB, PID_LAB, POLE_PLACEMENT_LAB, LQR_LAB, TWO_DOF_LAB, MINIMUM_TIME_LAB,
                                  ROBUSTNESS_LAB, SLIDING_MODE_LAB, REAL_VEHICLE_LAB, OPEN_LOOP_LAB, COMPARISON_LAB)}
"""The labs by name: the static JavaScript labs' (`rovlib.labs.web`). Chapter 12's MPC lab (`rovlib.labs.mpc`, whose
widget builds on this module) is added to it by `rovlib.labs` as the package loads."""
