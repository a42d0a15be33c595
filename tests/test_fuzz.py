"""Property-based tests of every public signature: any value of any parameter is refused at once, or answered.

The public API is read from ``__all__`` of `rovlib` and of each public module, so a function is fuzzed from the day
it lands: `test_every_public_callable_is_fuzzed` fails until it has a valid call in `BASELINES` (or is a result
record, listed in `RESULTS`). For each parameter of each call, hypothesis puts any value in its place (None,
booleans, strings, NaN, infinities, huge and tiny numbers, arrays of the wrong shape, objects of other types, and
the numbers in between) and the call must, within `TIME_BOUND`, either

* raise a `ValueError` or a `TypeError` whose message names that parameter as the caller spelled it, or
* return a result whose numbers are finite, except where the docstring of the result (its class's attribute, or
  the function's Returns section) says that a number may be NaN or infinite.

Anything else fails: another exception escaping from numpy, scipy or python-control, an error naming another
parameter, a silent NaN, or a run that takes longer than the bound (a size without a cap). The examples are
derandomized and no database is kept, so the suite draws the same values on every run.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import importlib
import inspect
import math
import pkgutil
import re
import signal
import time
import typing

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from numpydoc.docscrape import ClassDoc, FunctionDoc

import rovlib as rl

TIME_BOUND = 10.0
"""Longest a call may take with any value of one parameter [s]: the caps on sizes make every run shorter."""

EXAMPLES = 8
"""Values tried for each parameter of each public callable."""

SLOW_EXAMPLES = 3
"""Values tried for each parameter of the callables in `SLOW`, whose valid calls take a second or more."""

SLOW = {"rovlib.tuning.book_tunings", "rovlib.tuning.book_designs", "rovlib.tuning.fastest_feasible",
        "rovlib.twodof.fastest_design", "rovlib.twodof.margin_frontier", "rovlib.labs.widget.Lab",
        "rovlib.labs.robustness.book_design", "rovlib.labs.real_vehicle.real_vehicle_designs",
        "rovlib.labs.web.config",
        "rovlib.atlas.plot_atlas", "rovlib.plotting.plot_margin_frontier", "rovlib.paper.compare_designs",
        "rovlib.labs.mpc.MpcLab",
        *(f"rovlib.labs.{name}_lab" for name in ("flc", "pid", "pole_placement", "lqr", "two_dof", "minimum_time",
                                                "robustness", "sliding_mode", "real_vehicle", "open_loop",
                                                "comparison", "mpc"))}


# --- the public API, from __all__ ----------------------------------------------------------------------------------

def _public_modules():
    modules = [rl]
    for info in pkgutil.walk_packages(rl.__path__, "rovlib."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            modules.append(importlib.import_module(info.name))
    return modules


def public_api() -> dict[str, object]:
    """Every function and class that `rovlib` or one of its public modules lists in ``__all__``, by its home."""
    api = {}
    for module in _public_modules():
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                api[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return api


RESULTS = {
    # What rovlib returns: records of what it computed, built by rovlib from validated input.
    "rovlib.atlas.Atlas", "rovlib.batch.BatchMetrics", "rovlib.batch.BatchResponse", "rovlib.cycles.LateSpread",
    "rovlib.cycles.MeasuredCycle", "rovlib.designs.FLCStepLimits", "rovlib.designs.LQRDesign",
    "rovlib.designs.ZieglerNichols", "rovlib.digital.LimitCycle", "rovlib.frequency.Margins",
    "rovlib.labs.real_vehicle.EstimatedRun", "rovlib.labs.core.LabDesign", "rovlib.labs.core.LabRun",
    "rovlib.labs.sliding_mode.SlidingSummary", "rovlib.metrics.StepMetrics", "rovlib.mpc.QuadraticProgram",
    "rovlib.mpc.PredictedPlan",
    "rovlib.labs.mpc.MpcDesign", "rovlib.optimal.MinimumTimeMove",
    "rovlib.optimal.TranscribedMove", "rovlib.paper.ClosedLoop", "rovlib.paper.DesignResult",
    "rovlib.paper.PrintedDesign", "rovlib.plotting.ResponseFigure", "rovlib.simulation.Response",
    "rovlib.smc.SlidingDerivation", "rovlib.specification.Violation", "rovlib.symbolic.AugmentedDerivation",
    "rovlib.symbolic.ErrorDynamics", "rovlib.symbolic.ReferenceTransfer", "rovlib.symbolic.RestoringForces",
    "rovlib.symbolic.RiccatiSolution", "rovlib.symbolic.StateSpaceDerivation", "rovlib.tuning.Candidate",
    "rovlib.tuning.ScaleBounds", "rovlib.tuning.Tuning", "rovlib.twodof.MarginScan", "rovlib.twodof.TwoDofDesign",
    "rovlib.exercises.PartVerdict", "rovlib.exercises.Verdict", "rovlib.labs.comparison.ComparisonDesign",
    "rovlib.labs.open_loop.HeaveFromRest", "rovlib.labs.open_loop.OpenLoopSummary",
    # Not called: a protocol, an abstract base and an enumeration.
    "rovlib.parts.Law", "rovlib.references.Reference", "rovlib.specification.Clause",
}


# --- a valid call of each, whose parameters the tests replace one at a time ------------------------------------------

@functools.cache
def objects() -> dict:
    """Valid arguments, built once."""
    import rovlib.labs.settings as settings
    from rovlib import digital, estimation, frequency, paper, smc

    flc = rl.Controller(rl.SIRI, 0.1)
    pid = rl.PID(1.0, 0.01, 10.0)
    run = rl.simulate(rl.SIRI, flc, 2.0, 60.0)
    metrics = rl.step_metrics(run)
    loop = frequency.loop_transfer(flc)
    zn = rl.ziegler_nichols(rl.SIRI, 0.1, points=401)
    closed = paper.closed_loop(rl.SIRI, 0.1, pid)
    design = settings.step_design(flc, 2.0)
    sliding = smc.SlidingMode(rl.SIRI, 0.2, 0.4, 0.05)
    open_loop = settings.LABS["open_loop"].design(**settings.LABS["open_loop"].defaults())
    open_loop_run = rl.simulate(open_loop.plants[0], open_loop.controller, open_loop.reference, open_loop.t_final,
                                dt=open_loop.dt, disturbance=open_loop.disturbances[0])
    comparison = settings.LABS["comparison"].design(**settings.LABS["comparison"].defaults())
    from rovlib.labs import mpc as mpc_lab

    mpc_design = mpc_lab.MPC_LAB.design(**mpc_lab.MPC_LAB.defaults())
    mpc_lab_run = settings.simulate_runs(mpc_design)[0]
    mpc_controller = rl.mpc_design(rl.SIRI, 2.0)
    return dict(flc=flc, pid=pid, run=run, metrics=metrics, loop=loop, zn=zn, closed=closed, design=design,
                sliding=sliding, filter=estimation.speed_filter(rl.SIRI, 0.1, 0.01),
                move=rl.minimum_time(rl.SIRI, 2.0), limits=rl.flc_step_limits(rl.SIRI, 0.1),
                parameter=settings.Parameter("lam", "FLC gain", 0.1, "1/s", 0.01, 1.0, 0.01),
                sf=rl.StateFeedback([1.0, 20.0, 0.01]), digital=digital,
                tuning=rl.Tuning(None, (rl.Candidate(1.0, flc, None, metrics, ()),), "x"),
                open_loop=open_loop, open_loop_run=open_loop_run, comparison=comparison,
                mpc_design=mpc_design, mpc_lab_run=mpc_lab_run,
                mpc_run=rl.simulate(rl.SIRI, mpc_controller, 2.0, 20.0),
                mpc_plan=rl.mpc.predicted_plan(mpc_controller, 0.0, 0.0, 2.0))


def _baselines() -> dict[str, typing.Callable[[], tuple[tuple, dict]]]:
    o = objects
    f = lambda *a, **k: lambda: (a, k)          # noqa: E731  (a call's arguments, built when the test runs)
    return {
        # vehicles
        "rovlib.vehicles.Vehicle": f("X", 100.0, 50.0, 40.0, 0.5),
        "rovlib.vehicles.get_vehicle": f("SIRI"),
        "rovlib.vehicles.mismatched_plant": f("SIRI", 1.2, 0.8),
        # references
        "rovlib.references.Staircase": f((0.0, 10.0), (1.0, 2.0)),
        "rovlib.references.Trajectory": f(np.sin, np.cos, np.sin, (), 0.0),
        "rovlib.references.step": f(2.0, 1.0),
        # model predictive control
        "rovlib.mpc.mpc_design": f(rl.SIRI, 2.0, robust=True, sample_time=0.5, horizon=20),
        "rovlib.mpc.ModelPredictive": f(rl.SIRI, 0.5, 20, True, 0.2, 0.02, 1.0, 0.0, 0.01, 1.0, 0.1, 0.01, 0.25,
                                        0.375),
        "rovlib.mpc.prediction_matrices": f(0.5, 10),
        "rovlib.mpc.solve_qp": lambda: ((rl.mpc_design(rl.SIRI, 2.0).problem(0.0, 0.0, 2.0),), {}),
        "rovlib.mpc.braking_margin": f(rl.SIRI),
        "rovlib.mpc.predicted_plan": f(rl.mpc_design(rl.SIRI, 2.0), 0.0, 0.0, 2.0, trim=0.0, start=0.0),
        "rovlib.plotting.plot_plan": lambda: ((o()["mpc_run"], o()["mpc_plan"]), dict(title=None)),
        "rovlib.labs.mpc.run_length": f("SIRI"),
        "rovlib.labs.mpc.plan_at": lambda: ((o()["mpc_design"], o()["mpc_lab_run"]), {}),
        "rovlib.labs.mpc.MpcLab": f("SIRI"),
        "rovlib.references.staircase": f([(0.0, 1.0), (10.0, 2.0)]),
        "rovlib.references.trajectory": f(np.sin, np.cos, np.sin, breaks=(), final_depth=0.0),
        # laws
        "rovlib.laws.LawCoefficients": f(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 0.0),
        "rovlib.laws.PID": f(1.0, 0.1, 10.0),
        "rovlib.laws.StateFeedback": f([1.0, 20.0, 0.01]),
        "rovlib.laws.Controller": f(rl.SIRI, 0.1, rl.PID(1.0), False, "corrected"),
        "rovlib.laws.OpenLoop": f(10.0),
        # designs
        "rovlib.designs.error_model": f("SIRI", 0.1),
        "rovlib.designs.augment": lambda: ((rl.error_model("SIRI", 0.1),), {}),
        "rovlib.designs.ziegler_nichols": f("SIRI", 0.1, points=401),
        "rovlib.designs.pole_placement": f("SIRI", 0.1, [-0.3, -0.35, -1.0]),
        "rovlib.designs.lqr": f("SIRI", 0.1, [1.0, 1.0, 0.01], 1e-4),
        "rovlib.designs.bryson_weights": f("SIRI", 0.4, 5e-4, 1.0, depth=8.0),
        "rovlib.designs.flc_step_limits": f("SIRI", 0.1),
        "rovlib.designs.closed_loop_transfer": f("SIRI", 0.1, rl.PID(1.0)),
        # simulation and its parts
        "rovlib.simulation.simulate": lambda: ((rl.SIRI, o()["flc"], 2.0, 60.0), dict(
            sample_time=None, noise_std=0.0, seed=None, disturbance=0.0, dt=0.05, rtol=1e-10, atol=1e-10,
            sensor=None, actuator=None)),
        "rovlib.parts.Sensor": f(0.01, 1),
        "rovlib.parts.KalmanSpeed": lambda: ((0.01, 1), dict(filter=o()["filter"], drag=0.0)),
        "rovlib.parts.DifferenceSpeed": f(0.01, 1),
        "rovlib.parts.Thruster": f(0.5, 0.2, 10),
        "rovlib.estimation.SpeedFilter": lambda: ((), {k: getattr(o()["filter"], k) for k in (
            "A", "B", "C", "gain", "sample_time", "noise_std", "acceleration_std")}),
        "rovlib.estimation.speed_filter": f("SIRI", 0.1, 0.01, 0.01),
        "rovlib.batch.simulate_batch": lambda: (([rl.SIRI, rl.RRC], [o()["flc"], o()["flc"]], 2.0, 60.0), dict(
            disturbance=None, dt=0.1, output_dt=None, band=0.02, hold=0.0)),
        # metrics, cycles, specification
        "rovlib.metrics.step_metrics": lambda: ((o()["run"],), dict(target=None, band=0.02, hold=0.0)),
        "rovlib.metrics.critically_damped_settling_time": f(0.1, 0.02),
        "rovlib.metrics.reach_time": lambda: ((o()["run"], 0.9), dict(target=None)),
        "rovlib.metrics.rms_deviation": lambda: ((o()["run"], o()["run"]), {}),
        "rovlib.cycles.late_spread": lambda: ((o()["run"], 30.0), {}),
        "rovlib.cycles.limit_cycle": lambda: ((rl.digital.simulate_thruster(
            rl.SIRI, o()["flc"], 2.0, 200.0, sample_time=0.1, deadband=2.0, lag=0.5), 100.0), {}),
        "rovlib.specification.Specification": f(1.0, 0.01, False, 0.02, 0.0),
        # tuning
        "rovlib.tuning.fastest_feasible": lambda: (("SIRI", 0.1, rl.tuning.pid_family("SIRI", 0.1), [0.0, 1.0]),
                                                   dict(depth=2.0, t_final=100.0, dt=0.1)),
        "rovlib.tuning.book_tunings": f("SIRI", 0.1),
        "rovlib.tuning.book_designs": f("SIRI", 0.1),
        "rovlib.tuning.flc_family": f("SIRI"),
        "rovlib.tuning.pid_family": f("SIRI", 0.1),
        "rovlib.tuning.pole_placement_family": f("SIRI", 0.1, (1.0, 1.05, 0.004)),
        "rovlib.tuning.pole_scale_bounds": f("SIRI", 8.0, (1.0, 1.05)),
        "rovlib.tuning.lqr_family": f("SIRI", 0.1, 0.4, 2e-4),
        # minimum time, two degrees of freedom
        "rovlib.optimal.minimum_time": f("SIRI", 2.0, brake_model=None),
        "rovlib.optimal.direct_transcription": f("SIRI", 2.0, intervals=20, substeps=None),
        "rovlib.optimal.settling_bound": f("SIRI", 2.0, overshoot=0.01, band=0.02),
        "rovlib.twodof.fastest_design": f("SIRI", 2.0, robust=False, lam=1.0, max_thrust_margin=0.5),
        "rovlib.twodof.margin_frontier": f("SIRI", 2.0, robust=False, lam=1.0, max_thrust_margin=0.5),
        "rovlib.twodof.margin_scan": f("SIRI", 2.0, thrust_margins=[0.1], speed_margins=[0.1], robust=False, lam=1.0),
        "rovlib.twodof.mismatched_plants": f("SIRI", (0.8, 1.2), (1.0,)),
        "rovlib.twodof.shaped_move": f("SIRI", 2.0, 0.1, 0.1, plants=None),
        "rovlib.twodof.two_dof_controller": f("SIRI", 1.0),
        "rovlib.twodof.two_dof_design": f("SIRI", 2.0, thrust_margin=0.1, speed_margin=0.1, lam=1.0, robust=False),
        # robustness, frequency, digital
        "rovlib.atlas.robustness_atlases": lambda: (({"FLC": o()["flc"]}, [1.0, 1.2], [1.0]), dict(
            depth=2.0, t_final=100.0, disturbance=0.0, specification=None)),
        "rovlib.atlas.plot_atlas": lambda: ((list(rl.atlas.robustness_atlases({"FLC": o()["flc"]}, [1.0, 1.2], [1.0, 1.2],
                                                                               depth=2.0, t_final=100.0).values()),),
                                            dict(metrics=("overshoot_pct",), title=None)),
        "rovlib.frequency.loop_transfer": lambda: ((o()["flc"], None), dict(break_at="thrust")),
        "rovlib.frequency.sensitivity_functions": lambda: ((o()["loop"],), {}),
        "rovlib.frequency.noise_to_thrust": lambda: ((o()["flc"], None), {}),
        "rovlib.frequency.margins": lambda: ((o()["loop"], None), {}),
        "rovlib.frequency.frequency_grid": lambda: ((o()["loop"], 200), {}),
        "rovlib.digital.sampled_loop": lambda: ((o()["flc"], None), dict(sample_time=0.1)),
        "rovlib.digital.largest_sample_time": lambda: ((o()["flc"], None), dict(upper=10.0)),
        "rovlib.digital.sampled_loop_with_lag": lambda: ((o()["flc"], None), dict(sample_time=0.1, lag=0.1)),
        "rovlib.digital.largest_sample_time_with_lag": lambda: ((o()["flc"], None), dict(lag=0.1, upper=10.0)),
        "rovlib.digital.speed_sensor": lambda: ((o()["flc"], "kalman", 0.1, 0.01, 1), {}),
        "rovlib.digital.simulate_estimated": lambda: ((rl.SIRI, o()["flc"], 2.0, 60.0), dict(
            sample_time=0.1, noise_std=0.01, estimator="kalman", seed=1, disturbance=0.0)),
        "rovlib.digital.deadband_describing_function": f([1.0, 2.0], 0.5),
        "rovlib.digital.predict_limit_cycle": lambda: ((o()["flc"], None), dict(deadband=2.0, lag=0.5)),
        "rovlib.digital.simulate_thruster": lambda: ((rl.SIRI, o()["flc"], 2.0, 60.0), dict(
            sample_time=0.1, deadband=0.5, lag=0.2, substeps=10, disturbance=0.0)),
        # sliding mode
        "rovlib.smc.SlidingMode": f(rl.SIRI, 0.2, 0.4, 0.05, (0.8, 1.2), (0.7, 1.3), 1.0, 0.05, 0.0),
        "rovlib.smc.sliding_mode": f("SIRI", mass_range=(0.8, 1.2), drag_range=(0.7, 1.3), disturbance_max=1.0,
                                     boundary_layer=0.03, eta=0.05, integral_ratio=0.01),
        "rovlib.smc.simulate_smc": lambda: ((rl.SIRI, o()["sliding"], 2.0, 60.0), dict(
            sample_time=None, noise_std=0.0, seed=None, disturbance=0.0, dt=0.05)),
        # the paper
        "rovlib.paper.printed_design": f("PID", "SIRI"),
        "rovlib.paper.closed_loop": lambda: (("SIRI", 0.1, o()["pid"]), {}),
        "rovlib.paper.noise_std": f(8.0, "variance", 0.25),
        "rovlib.paper.compare_designs": lambda: (({("PID", "SIRI"): o()["pid"]}, 0.1), dict(
            depth=2.0, t_final=60.0, printed=False)),
        # presentation
        "rovlib.prose.Prose": f(glue=False),
        "rovlib.prose.format_value": f(1.5, ".2f"),
        "rovlib.tables.Table": f(("a", "b"), [(1.0, 2.0)], (".1f", ".2f"), "caption"),
        "rovlib.tables.fmt": f(1.5, ".3g"),
        "rovlib.tables.format_poles": f([-1.0, -0.5 + 0.5j, -0.5 - 0.5j]),
        "rovlib.tables.vehicle_table": f([rl.SIRI, rl.RRC]),
        "rovlib.tables.ziegler_nichols_table": lambda: (({"SIRI": o()["zn"]},), {}),
        "rovlib.tables.tuning_table": lambda: (({"SIRI": o()["tuning"]},), dict(
            labels=("vehicle",), parameter=None, poles=None)),
        "rovlib.tables.metrics_table": lambda: (({"FLC": o()["metrics"]},), dict(caption=None)),
        "rovlib.tables.settling_table": lambda: (({0.1: [o()["metrics"]]}, {0.1: [58.3]}), {}),
        "rovlib.tables.step_limits_table": lambda: (({"SIRI": o()["limits"]}, {"SIRI": o()["metrics"]},
                                                     rl.PAPER_SPECIFICATION), dict(claimed_depth=3.0, caption=None)),
        "rovlib.tables.state_feedback_table": lambda: (({"SIRI": o()["sf"]},), dict(caption=None)),
        "rovlib.tables.candidates_table": lambda: ((o()["tuning"],), dict(parameter="parameter", caption=None)),
        "rovlib.tables.printed_table": lambda: (({"PID": {"SIRI": rl.paper.printed_design("PID", "SIRI")}},),
                                                dict(caption=None)),
        "rovlib.tables.routh_table": lambda: (({("PID", "SIRI"): o()["closed"]},), dict(caption=None)),
        "rovlib.tables.design_results_table": lambda: ((rl.paper.compare_designs(
            {("PID", "SIRI"): o()["pid"]}, 0.1, depth=2.0, t_final=60.0, printed=False),), dict(caption=None)),
        "rovlib.plotting.plot_response": lambda: ((o()["run"],), dict(label=None, title=None)),
        "rovlib.plotting.plot_responses": lambda: (([o()["run"], o()["run"]], ["a", "b"]), dict(title=None)),
        "rovlib.plotting.plot_zn_tangent": lambda: ((o()["zn"],), dict(title=None)),
        "rovlib.plotting.plot_poles": f({"FLC": np.array([-0.1, -0.1])}, title=None),
        "rovlib.plotting.plot_block_diagram": f(),
        "rovlib.plotting.plot_open_loop": lambda: (([o()["run"]],), dict(title=None)),
        "rovlib.plotting.plot_metric_sweep": lambda: (([0.1, 0.2], [o()["metrics"], o()["metrics"]]), dict(
            xlabel="lambda [1/s]", thrust_max=None, title=None)),
        "rovlib.plotting.plot_tracking": lambda: (({"SIRI": {"FLC": o()["run"]}},), dict(title=None)),
        "rovlib.plotting.plot_margin_frontier": lambda: ((rl.margin_frontier("SIRI", 2.0),), dict(
            best=None, search_cap=None, title=None)),
        # symbolic derivations: no parameters to fuzz, but each must still run
        "rovlib.symbolic.flc_error_dynamics": f("corrected"),
        "rovlib.symbolic.error_state_space": f(),
        "rovlib.symbolic.augmented_system": f(),
        "rovlib.symbolic.riccati_error_model": f(),
        "rovlib.symbolic.restoring_forces": f(),
        "rovlib.symbolic.paper_error_state_space": f(),
        "rovlib.symbolic.reference_transfer": f(),
        "rovlib.smc.sliding_derivation": f(),
        "rovlib.printing.latex_width": f(r"\frac{a}{b} + c^{2}"),
        "rovlib.printing.book_latex": f(sp.Symbol("m") * sp.Symbol("lambda") + 1, 20.0),
        "rovlib.printing.init_printing": f(20.0),
        # the labs
        "rovlib.labs.widget.Lab": lambda: ((rl.labs.settings.FLC_LAB, "SIRI"), {}),
        **{f"rovlib.labs.{name}_lab": f("SIRI") for name in (
            "flc", "pid", "pole_placement", "lqr", "two_dof", "minimum_time", "robustness", "sliding_mode",
            "real_vehicle", "open_loop", "comparison", "mpc")},
        "rovlib.labs.open_loop_widget.OpenLoopLab": f("SIRI"),
        "rovlib.labs.open_loop_widget.OpenLoopFigure": f(),
        "rovlib.labs.open_loop.heave_from_rest": f(rl.SIRI, 50.0, 0.0),
        "rovlib.labs.open_loop.thrust_for_speed": f(rl.SIRI, 0.3, 0.0),
        "rovlib.labs.open_loop.run_length": f(20.0),
        "rovlib.labs.open_loop.open_loop_summary": lambda: ((o()["open_loop"],), {}),
        "rovlib.labs.open_loop.closed_form_response": lambda: ((o()["open_loop"], o()["open_loop_run"]), {}),
        "rovlib.labs.open_loop.verdict_text": lambda: ((rl.labs.open_loop.open_loop_summary(o()["open_loop"]),
                                                        60.0), {}),
        "rovlib.labs.comparison.outer_loops": f(rl.SIRI, "printed"),
        "rovlib.labs.comparison.unstable_designs": lambda: ((o()["comparison"],), {}),
        "rovlib.labs.comparison.comparison_html": lambda: ((), dict(
            design=o()["comparison"], metrics=[o()["metrics"]] * 3, violations=[[], [], []], message="")),
        "rovlib.labs.controls.control": lambda: ((o()["parameter"], 10.0), {}),
        "rovlib.labs.controls.controls": lambda: (([o()["parameter"]],), {}),
        "rovlib.labs.controls.label_width": lambda: (([o()["parameter"]],), {}),
        "rovlib.labs.controls.stop_label": f(0.01),
        "rovlib.labs.readout.specification_limits": f(rl.PAPER_SPECIFICATION, rl.SIRI),
        "rovlib.labs.readout.shown_number": f(0.5002, 3),
        "rovlib.labs.readout.clause_text": lambda: ((rl.Violation(rl.Clause.SPEED, 0.5002, 0.5, "speed"),
                                                     o()["metrics"]), {}),
        "rovlib.labs.readout.readout_html": lambda: ((), dict(
            metrics=o()["metrics"], violations=[], limits=rl.labs.readout.specification_limits(
                rl.PAPER_SPECIFICATION, rl.SIRI), vehicle=rl.SIRI, step=2.0, t_final=60.0, message="", summary="")),
        "rovlib.labs.readout.design_summary": lambda: ((o()["flc"], np.array([-0.1, -0.1]), 10.0, None), {}),
        "rovlib.labs.readout.plants_html": lambda: ((), dict(
            design=None, metrics=[o()["metrics"]], violations=[[]], limits=rl.labs.readout.specification_limits(
                rl.PAPER_SPECIFICATION, rl.SIRI), message="", summary="")),
        "rovlib.labs.readout.two_dof_summary": lambda: ((rl.labs.settings.TWO_DOF_LAB.design(
            **rl.labs.settings.TWO_DOF_LAB.defaults()),), {}),
        "rovlib.labs.readout.move_summary": lambda: ((rl.labs.settings.MINIMUM_TIME_LAB.design(
            **rl.labs.settings.MINIMUM_TIME_LAB.defaults()),), {}),
        "rovlib.labs.readout.robustness_summary": lambda: ((rl.labs.settings.ROBUSTNESS_LAB.design(
            **rl.labs.settings.ROBUSTNESS_LAB.defaults()),), {}),
        "rovlib.labs.readout.sliding_mode_summary": lambda: _sliding_summary_call(),
        "rovlib.labs.readout.real_vehicle_summary": lambda: _real_vehicle_summary_call(),
        "rovlib.labs.render.nice_up": f(3.2),
        "rovlib.labs.render.axis_limits": lambda: (([o()["run"]], 60.0), {}),
        "rovlib.labs.render.encode_png": f(np.zeros((4, 4, 4), dtype=np.uint8)),
        "rovlib.labs.render.LabFigure": lambda: ((o()["run"], "title", None), dict(top=0.875, title_size=11.0)),
        "rovlib.labs.render.Renderer": lambda: ((o()["run"], "title", None), {}),
        "rovlib.labs.core.Parameter": f("lam", "FLC gain", 0.1, "1/s", 0.01, 1.0, 0.01, False, ()),
        "rovlib.labs.core.LabSettings": lambda: (("x", "title", (o()["parameter"],), lambda **k: None), {}),
        "rovlib.labs.core.closed_loop_poles": lambda: ((o()["flc"],), {}),
        "rovlib.labs.core.run_length": lambda: ((o()["flc"], 2.0), {}),
        "rovlib.labs.core.step_design": lambda: ((o()["flc"], 2.0), {}),
        "rovlib.labs.step_labs.pair_poles": f(0.5, 0.7, 0.05),
        "rovlib.labs.step_labs.weight_stops": f(-2, 2, zero=True),
        "rovlib.labs.step_labs.ziegler_nichols_pid": f("SIRI", 0.1),
        "rovlib.labs.robustness.book_design": f("SIRI", "FLC"),
        "rovlib.labs.core.simulate_runs": lambda: ((o()["design"],), {}),
        "rovlib.labs.sliding_mode.smc_controller": f("SIRI", 0.2, 20.0, 0.05, 0.2, 0.3),
        "rovlib.labs.sliding_mode.sliding_variable": lambda: ((o()["sliding"], o()["run"]), {}),
        "rovlib.labs.sliding_mode.sliding_summary": lambda: ((o()["sliding"], [o()["run"]]), {}),
        "rovlib.labs.real_vehicle.real_vehicle_designs": f("SIRI"),
        "rovlib.labs.real_vehicle.estimated_run": lambda: ((rl.Sensor(), o()["run"]), {}),
        "rovlib.labs.web.config": f(),
        "rovlib.labs.core.lab_runs": lambda: ((o()["design"],), dict(specification=None)),
        # checkable exercises
        "rovlib.exercises.Answers": lambda: ((_exercise_prose(), "99-fuzz"), dict(iterations=10)),
        "rovlib.exercises.check": lambda: _registered(("ex-99-fuzz", {"t": "21.3", "which": "b"})),
        "rovlib.exercises.answer_widget": lambda: _registered(("ex-99-fuzz",)),
        "rovlib.exercises.register": lambda: ((_exercise_spec(),), {}),
        "rovlib.exercises.spec_of": lambda: (({"cells": []},), {}),
        "rovlib.exercises.student_spec": lambda: ((_exercise_spec(),), {}),
        "rovlib.labs.web.config_script": f(),
        "rovlib.labs.web.mpc_parameters": lambda: ((rl.mpc_design("SIRI"),), {}),
        "rovlib.labs.web.noise_script": f(),
    }


def _exercise_prose():
    prose = rl.Prose(glue=False)
    prose("t95", 21.34, ".1f")
    return prose


@functools.cache
def _exercise_spec() -> dict:
    """A published spec of one exercise with a number and a choice, registered for `check`."""
    answers = rl.exercises.Answers(_exercise_prose(), "99-fuzz", iterations=10)
    answers.number("ex-99-fuzz", "t", "t95", unit="s", prompt="t95", mistakes={"the drag is missing": 30.0})
    answers.choice("ex-99-fuzz", "which", options={"a": "mass", "b": "drag"}, key="b", prompt="Which?")
    return answers.publish(display=False)


def _registered(args: tuple) -> tuple[tuple, dict]:
    rl.exercises.register(_exercise_spec())
    return args, {}


def _sliding_summary_call():
    s = rl.labs.settings
    design = s.SLIDING_MODE_LAB.design(**s.SLIDING_MODE_LAB.defaults())
    runs = s.simulate_runs(design)
    return (design, s.sliding_summary(design.controller, runs)), {}


def _real_vehicle_summary_call():
    s = rl.labs.settings
    design = s.REAL_VEHICLE_LAB.design(**s.REAL_VEHICLE_LAB.defaults())
    run = design.runs[0]
    response = s.simulate_runs(design)[0]
    return (design, s.estimated_run(run.sensor, response)), {}


BASELINES = _baselines()


# --- any value -------------------------------------------------------------------------------------------------------

class _Other:
    """An object of a type no parameter takes."""

    def __repr__(self) -> str:
        return "<other>"


SPECIAL = [None, True, False, 0, -1, 2, 10**9, 10**30, -(10**30), 0.0, -0.0, 0.5, -1.0, 1e-300, 5e-324, 1e300,
           -1e300, math.nan, math.inf, -math.inf, 1.5 + 2j, "", "x", b"x", (), [math.nan], [[1.0, 2.0], [3.0]],
           {}, {"x": 1.0}, np.array([]), np.zeros((3, 3)), np.float64(math.nan), np.int64(3), _Other(),
           lambda *args, **kwargs: math.nan, rl.PID(1.0)]

ANY = st.one_of(
    st.sampled_from(SPECIAL),
    st.floats(),
    st.integers(),
    st.text(max_size=6),
    st.lists(st.floats(), max_size=4),
    st.tuples(st.floats(), st.floats()),
)


# --- the checks --------------------------------------------------------------------------------------------------------

class _OverTime(BaseException):
    """Raised by the timer; a BaseException, so that no ``except Exception`` in the library swallows it."""


def _alarm(signum, frame):
    raise _OverTime


def _names(message: str, parameter: str) -> bool:
    return re.search(rf"(?<![\w.]){re.escape(parameter)}(?!\w)", message) is not None


@functools.cache
def _nonfinite_allowed(cls) -> frozenset[str]:
    """The attributes that the docstring of `cls` says may be NaN or infinite."""
    try:
        doc = ClassDoc(cls, config={"show_class_members": False})
    except Exception:
        return frozenset()
    allowed = set()
    for section in ("Attributes", "Parameters"):
        for item in doc[section]:
            text = " ".join(item.desc).lower()
            if "nan" in text or "inf" in text:
                allowed |= {name.strip() for name in item.name.split(",")}
    return frozenset(allowed)


def _returns_may_be_nonfinite(function) -> bool:
    try:
        doc = FunctionDoc(function)
    except Exception:
        return False
    text = " ".join(" ".join(item.desc) + " " + item.type for item in doc["Returns"]).lower()
    return "nan" in text or "inf" in text


def _nonfinite(value, allowed: bool, path: str, depth: int = 0) -> list[str]:
    """Paths to numbers in `value` that are not finite where the documentation does not allow it."""
    if depth > 3:
        return []
    if isinstance(value, (bool, np.bool_, str, bytes, enum.Enum)):
        return []
    if isinstance(value, (float, np.floating, complex, np.complexfloating)):
        return [] if allowed or np.isfinite(value) else [f"{path} = {value!r}"]
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc" and not allowed and value.size and not np.all(np.isfinite(value)):
            return [f"{path} holds non-finite numbers"]
        return []
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        documented = _nonfinite_allowed(type(value))
        return [bad for field in dataclasses.fields(value) for bad in _nonfinite(
            getattr(value, field.name), field.name in documented, f"{path}.{field.name}", depth + 1)]
    if isinstance(value, (list, tuple)):
        return [bad for i, item in enumerate(value[:50]) for bad in _nonfinite(item, allowed, f"{path}[{i}]",
                                                                                depth + 1)]
    if isinstance(value, dict):
        return [bad for key, item in list(value.items())[:50] for bad in _nonfinite(item, allowed, f"{path}[{key!r}]",
                                                                                    depth + 1)]
    return []


def _cases():
    api = public_api()
    for name in sorted(BASELINES):
        obj = api.get(name)
        if obj is None:
            continue
        for parameter in inspect.signature(obj).parameters.values():
            if parameter.kind not in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD):
                yield pytest.param(name, parameter.name, id=f"{name.removeprefix('rovlib.')}:{parameter.name}")


def _call_with(obj, baseline: dict, parameter: str, value):
    arguments = {**baseline, parameter: value}
    positional = [arguments.pop(p.name) for p in inspect.signature(obj).parameters.values()
                  if p.kind == p.POSITIONAL_ONLY and p.name in arguments]
    return positional, arguments


def test_every_public_callable_is_fuzzed():
    api = set(public_api())
    missing = sorted(api - RESULTS - set(BASELINES))
    assert not missing, f"give these a valid call in BASELINES (or list a result record in RESULTS): {missing}"
    stale = sorted((set(BASELINES) | RESULTS) - api)
    assert not stale, f"no longer public: {stale}"


def test_the_public_api_is_read_from_all():
    # The listing finds what the package and its modules export, and nothing private.
    api = public_api()
    assert api["rovlib.simulation.simulate"] is rl.simulate
    assert api["rovlib.estimation.speed_filter"] is rl.estimation.speed_filter
    assert "rovlib.labs.robustness.book_design" in api
    assert not any(part.startswith("_") for name in api for part in name.split("."))


@pytest.mark.parametrize("name, parameter", list(_cases()))
def test_any_value_is_refused_naming_the_parameter_or_answered(name, parameter):
    import matplotlib.pyplot as plt

    obj = public_api()[name]
    args, kwargs = BASELINES[name]()
    baseline = dict(inspect.signature(obj).bind_partial(*args, **kwargs).arguments)
    previous = signal.signal(signal.SIGALRM, _alarm)

    @settings(max_examples=SLOW_EXAMPLES if name in SLOW else EXAMPLES, deadline=None, derandomize=True,
              database=None, phases=(Phase.explicit, Phase.generate), report_multiple_bugs=False,
              suppress_health_check=list(HealthCheck))
    @given(value=ANY)
    def check(value):
        positional, arguments = _call_with(obj, baseline, parameter, value)
        start = time.perf_counter()
        signal.setitimer(signal.ITIMER_REAL, TIME_BOUND)
        try:
            result = obj(*positional, **arguments)
        except (ValueError, TypeError) as error:
            assert _names(str(error), parameter), (
                f"{name}({parameter}={value!r}) raised {type(error).__name__} that does not name {parameter!r}: "
                f"{error}")
            return
        except _OverTime:
            pytest.fail(f"{name}({parameter}={value!r}) ran for more than {TIME_BOUND:g} s")
        except Exception as error:                  # noqa: BLE001  (the failure this test exists to find)
            pytest.fail(f"{name}({parameter}={value!r}) raised {type(error).__name__}: {error}")
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            plt.close("all")
        allowed = inspect.isfunction(obj) and _returns_may_be_nonfinite(obj)
        bad = _nonfinite(result, allowed, "result")
        assert not bad, f"{name}({parameter}={value!r}) returned non-finite numbers: {bad}"
        assert time.perf_counter() - start < TIME_BOUND

    try:
        check()
    finally:
        signal.signal(signal.SIGALRM, previous)
