"""The static labs' configuration: what the JavaScript labs of the HTML book read, written from rovlib's settings.

The book's static labs (the ``weblab/`` folder: ``laws.js`` to ``labs.js`` for the numerics, ``controls.js``,
``plots.js``, ``readout.js`` and ``page.js`` for the page) run the heave loop in the reader's browser. They
restate none of the lab's data: `config` gathers it from
`rovlib.labs.settings` (slider names, labels, units, ranges, steps, defaults, logarithmic or stepped sliders, the
fixed lambda of the state-feedback labs, the output grid and the run-length rule; the 2-DOF lab's feedback
rule, run length and mismatch factors from `rovlib.twodof`), `rovlib.vehicles` (mass, drag,
limits), `rovlib.PAPER_SPECIFICATION` (the pass/fail limits), `rovlib.ziegler_nichols` (the identified L, T, K)
and `rovlib.plotting` (the palette), and the book's Sphinx extension (``book/_ext/weblab.py``) writes it into
the built book as ``rov-lab-config.js``, its seeded noise as ``rov-lab-noise.js`` (loaded only by the pages of
`NOISY_LABS`).

Formats only: nothing here designs or simulates, except reading the Ziegler-Nichols identification once per
vehicle. The fixtures of the JavaScript tests (``weblab/make_fixtures.py``) embed the same configuration.
"""

from __future__ import annotations

import inspect
import json
import math

from .. import plotting, smc, twodof
from ..designs import ziegler_nichols
from ..parts import Sensor
from ..specification import PAPER_SPECIFICATION, Clause
from ..vehicles import VEHICLES
from . import settings

__all__ = ["DT", "NOISY_LABS", "SOLVER", "config", "config_script", "noise_script", "mpc_parameters"]

DT = settings.DT
"""Output grid of the labs [s] (`rovlib.labs.settings.DT`)."""

SOLVER = {"rtol": 1e-10, "atol": 1e-10}
"""Tolerances of the JavaScript integrator: those of `rovlib.simulate`."""

NOISY_LABS = tuple(name for name, lab in settings.LABS.items()
                   if any(p.name == "noise_std" for p in lab.parameters_for("SIRI")))
"""The labs that read the seeded depth noise (``config()["noise"]``): those with a ``noise_std`` slider. Only their
pages load `noise_script`."""

_DESIGNS = {"flc": "flc", "pid": "pid", "pole_placement": "pole_placement", "lqr": "lqr", "two_dof": "two_dof"}
_DESIGNS["sliding_mode"] = "sliding_mode"  # chapter 11's lab
_DESIGNS["real_vehicle"] = "real_vehicle"  # chapter 10's lab
_DESIGNS["minimum_time"] = "minimum_time"
_DESIGNS["robustness"] = "robustness"
_DESIGNS["open_loop"] = "open_loop"  # chapter 1's lab
_DESIGNS["comparison"] = "comparison"  # chapter 6's lab
_DESIGNS["mpc"] = "mpc"  # chapter 12's lab


def _two_dof() -> dict:
    """What the JavaScript 2-DOF lab needs beyond its sliders: the feedback's rule, the run length, the grid and
    the mismatch factors (`rovlib.twodof`, `rovlib.labs.settings.TWO_DOF_DT`)."""
    return {"integral_ratio": twodof.INTEGRAL_RATIO, "run_time_constants": twodof.RUN_TIME_CONSTANTS,
            "dt": settings.TWO_DOF_DT, "mass_factors": list(twodof.MASS_FACTORS),
            "drag_factors": list(twodof.DRAG_FACTORS)}


# --- the sampled labs: the seeded noise and the sliding mode lab's rules --------------------------------------------

def _noise_samples() -> int:
    """Samples of the longest noisy sampled run of a static lab: how much of the seeded noise sequence they read."""
    noise_free = min(o for o in _parameter_of("real_vehicle", "sample_time").options)
    from . import mpc

    shortest = _parameter_of("mpc", "sample_time").low
    runs = ((settings.SMC_T_FINAL, settings.SMC_SAMPLE_TIME), (settings.RV_T_FINAL_NOISY, noise_free),
            *((mpc.run_length(v), shortest) for v in VEHICLES.values()))
    return max(int(math.floor(t / T * (1.0 + 1e-12))) + 1 for t, T in runs)


def _parameter_of(lab: str, name: str) -> settings.Parameter:
    return next(p for p in settings.LABS[lab].parameters if p.name == name)


def _law_numbers(controller) -> dict:
    law = controller.law
    return {name: float(getattr(law, name)) for name in
            ("constant", "c_hat", "m_hat", "k_error", "k_speed", "k_integral", "k_antiwindup")}


def _real_vehicle() -> dict:
    """What the JavaScript real vehicle lab needs beyond its sliders: the run (`rovlib.labs.settings`'s RV_*), each
    vehicle's designs as their laws' coefficients (`rovlib.labs.settings.real_vehicle_designs`: the book's designs
    come from a tuning search, which the page does not repeat), and the Kalman gains of
    `rovlib.estimation.speed_filter` at each sample time and noise stop (tuned for at least 1 mm), keyed
    ``"T|noise"``; the filter's A and B follow from T and the model's mass."""
    from ..estimation import speed_filter

    designs = {v: {name: {**_law_numbers(c), "lam": c.lam} for name, c in settings.real_vehicle_designs(v).items()}
               for v in VEHICLES}
    gains = {}
    for T in _parameter_of("real_vehicle", "sample_time").options:
        for noise in _parameter_of("real_vehicle", "noise_std").options:
            tuned = max(noise, 1e-3)
            gains[f"{T:g}|{tuned:g}"] = speed_filter("SIRI", T, tuned).gain.tolist()
    if settings.RV_SEED != settings.SMC_SEED:
        raise ValueError("the sampled labs must share their noise's seed: the configuration holds one sequence")
    return {"step": settings.RV_STEP, "t_final": settings.RV_T_FINAL, "t_final_noisy": settings.RV_T_FINAL_NOISY,
            "cycle_since": settings.RV_CYCLE_SINCE, "cycle_min_amplitude": settings.RV_CYCLE_MIN_AMPLITUDE,
            "designs": designs, "kalman_gains": gains}


def _noise() -> dict:
    """The depth noise the sampled labs add, as `rovlib.Sensor` draws it: ``seed`` and ``unit``, the first samples of
    ``numpy.random.default_rng(seed).normal(0, 1, n)``. `rovlib.Sensor(noise_std, seed)` draws
    ``normal(0, noise_std, n)``, which is ``noise_std`` times these, bit for bit, and a shorter run reads a
    prefix of them."""
    return {"seed": settings.SMC_SEED, "unit": Sensor(1.0, settings.SMC_SEED).depth_noise(_noise_samples()).tolist()}


def _sliding_mode() -> dict:
    """What the JavaScript sliding mode lab needs beyond its sliders: the run (`rovlib.labs.settings`'s SMC_*),
    the SMC design's eta and integral ratio (`rovlib.smc.sliding_mode`'s defaults), and the 2-DOF comparison's
    margins, lambda and integral ratio (`rovlib.twodof`)."""
    defaults = inspect.signature(smc.sliding_mode).parameters
    return {"step": settings.SMC_STEP, "t_final": settings.SMC_T_FINAL, "sample_time": settings.SMC_SAMPLE_TIME,
            "late": settings.SMC_LATE, "eta": defaults["eta"].default,
            "integral_ratio": defaults["integral_ratio"].default, "margins": list(settings.SMC_COMPARISON_MARGINS),
            "lam_2dof": twodof.LAM, "integral_ratio_2dof": twodof.INTEGRAL_RATIO}
def _minimum_time() -> dict:
    """What the JavaScript minimum-time lab needs beyond its sliders: the 2-DOF feedback's lambda and integral rule,
    the run length, the grid and the largest fraction of the limits (`rovlib.twodof`, `rovlib.labs.settings`)."""
    return {"lam": twodof.LAM, "integral_ratio": twodof.INTEGRAL_RATIO,
            "run_time_constants": twodof.RUN_TIME_CONSTANTS, "dt": settings.TWO_DOF_DT,
            "max_fraction": settings.MAX_FRACTION}


def _robustness() -> dict:
    """What the JavaScript robustness lab needs: each vehicle's book designs as the coefficients of their laws
    (`rovlib.labs.settings.book_design`, tuned here by rovlib once per process), the robust 2-DOF design's margins,
    the run lengths and grids, and the nine plants' factors its move is shaped for."""
    designs = {}
    for vehicle in VEHICLES:
        designs[vehicle] = {}
        for name in settings.ROBUSTNESS_DESIGNS:
            controller = settings.book_design(vehicle, name)
            entry = {"lam": controller.lam, "law": _law_numbers(controller)}
            if name == "2-DOF":
                best = twodof.fastest_design(vehicle, robust=True)
                entry.update(thrust_margin=best.thrust_margin, speed_margin=best.speed_margin)
            designs[vehicle][name] = entry
    return {"designs": designs, "run": settings.ROBUSTNESS_RUN, "dt": settings.DT, "two_dof_dt": settings.TWO_DOF_DT,
            "run_time_constants": twodof.RUN_TIME_CONSTANTS, "mass_factors": list(twodof.MASS_FACTORS),
            "drag_factors": list(twodof.DRAG_FACTORS)}


def _open_loop() -> dict:
    """What the JavaScript open-loop lab needs beyond its sliders: the grid, the run-length rule, the share of the
    terminal speed whose time it gives and the smallest target (`rovlib.labs.open_loop`)."""
    from . import open_loop

    return {"dt": open_loop.OPEN_LOOP_DT, "run_t95": open_loop.RUN_T95, "ladder": list(settings.RUN_LADDER),
            "speed_fraction": open_loop.SPEED_FRACTION, "min_target": open_loop.MIN_TARGET}


def _comparison() -> dict:
    """What the JavaScript comparison lab (chapter 6) needs: the run, the settling definitions as (band, hold),
    Table 1 as printed, the recipes' data (the paper's poles; each vehicle's Bryson weights, from
    `rovlib.bryson_weights`) and each vehicle's tuned designs as the coefficients of their laws
    (`rovlib.book_designs`, a tuning search the page does not repeat). The recipes' Ziegler-Nichols PID is the
    configuration's ``ziegler_nichols`` identification."""
    from .. import paper
    from ..designs import bryson_weights
    from . import comparison as lab

    weights = {}
    for name, vehicle in VEHICLES.items():
        q, r = bryson_weights(vehicle, vehicle.speed_max / lab.RECIPE_DEPTH, lab.RECIPE_INTEGRAL_RATE,
                              lab.RECIPE_RHO, depth=lab.RECIPE_DEPTH)
        weights[name] = {"q": [float(x) for x in q], "R": float(r)}
    tuned = {name: {d: {"lam": c.lam, "law": _law_numbers(c)} for d, c in lab.outer_loops(name, "tuned").items()}
             for name in VEHICLES}
    printed = {name: {d: {"kp": p.kp, "kd": p.kd, "ki": p.ki, "settling_time": p.settling_time}
                      for d in paper.DESIGNS for p in [paper.printed_design(d, name)]} for name in VEHICLES}
    return {"run": lab.COMPARISON_RUN, "dt": settings.DT, "designs": list(paper.DESIGNS),
            "definitions": {k: list(v) for k, v in lab.SETTLING_DEFINITIONS.items()}, "printed": printed,
            "recipe_poles": list(lab.RECIPE_POLES), "recipe_lqr": weights, "tuned": tuned}


def mpc_parameters(design) -> dict:
    """A model predictive controller as the JavaScript law (``weblab/mpc.js``) builds it: its fields and the
    constants of `rovlib.mpc` it uses.

    Parameters
    ----------
    design : rovlib.mpc.ModelPredictive
        The controller (`rovlib.mpc_design`).

    Returns
    -------
    dict
        ``model`` (name, mass [kg], drag [kg/m], thrust_max [N], speed_max [m/s]), the fields of
        `rovlib.mpc.ModelPredictive` by name (SI units) and ``iterations``, ``linearization_tolerance``,
        ``slack_weight``, ``tightening_samples`` and ``integral_speed`` (`rovlib.mpc`'s ITERATIONS,
        LINEARIZATION_TOLERANCE, SLACK_WEIGHT, TIGHTENING_SAMPLES, INTEGRAL_SPEED).

    Raises
    ------
    TypeError
        If `design` is not a ModelPredictive.
    """
    from .. import mpc
    from .._validate import instance

    instance("design", design, mpc.ModelPredictive, "a ModelPredictive (rl.mpc_design)")
    v = design.model
    fields = ("sample_time", "horizon", "robust", "thrust_margin", "speed_margin", "depth_weight", "speed_weight",
              "effort_weight", "k_integral", "integral_band", "overshoot_allowance", "mass_error", "drag_error")
    return {"model": {"name": v.name, "mass": v.mass, "drag": v.drag, "thrust_max": v.thrust_max,
                      "speed_max": v.speed_max},
            **{name: getattr(design, name) for name in fields},
            "iterations": mpc.ITERATIONS, "linearization_tolerance": mpc.LINEARIZATION_TOLERANCE,
            "slack_weight": mpc.SLACK_WEIGHT,
            "tightening_samples": mpc.TIGHTENING_SAMPLES, "integral_speed": mpc.INTEGRAL_SPEED}


def _mpc() -> dict:
    """What the JavaScript MPC lab (chapter 12) needs beyond its sliders: the step, the band it measures with, the
    work limit, the true plant's factor range, and per vehicle the run length, the minimum-time move's duration
    and the nominal and robust designs of `rovlib.mpc_design` (`mpc_parameters`; the lab replaces the sample
    time, the horizon and the effort weight)."""
    from ..metrics import step_metrics
    from ..mpc import mpc_design
    from ..optimal import minimum_time
    from ..vehicles import FACTOR_RANGE
    from . import mpc as lab

    band = inspect.signature(step_metrics).parameters["band"].default
    designs = {name: {kind: mpc_parameters(mpc_design(v, lab.MPC_STEP, robust=kind == "robust"))
                      for kind in ("nominal", "robust")} for name, v in VEHICLES.items()}
    return {"step": lab.MPC_STEP, "band": band, "max_work": lab.MAX_WORK, "factor_range": list(FACTOR_RANGE),
            "run_length": {name: lab.run_length(v) for name, v in VEHICLES.items()},
            "minimum_time": {name: minimum_time(v, lab.MPC_STEP).duration for name, v in VEHICLES.items()},
            "designs": designs}


def _parameter(parameter: settings.Parameter) -> dict:
    entry = {"name": parameter.name, "label": parameter.label, "unit": parameter.unit,
             "description": parameter.description, "default": parameter.default}
    if parameter.options and all(isinstance(o, bool) for o in parameter.options):
        entry["kind"] = "toggle"
    elif parameter.options and all(isinstance(o, str) for o in parameter.options):
        entry.update(kind="choice", options=list(parameter.options))
    elif parameter.options:
        entry.update(kind="stops", options=[float(o) for o in parameter.options])
    else:
        entry.update(kind="log" if parameter.log else "linear", low=float(parameter.low),
                     high=float(parameter.high), step=float(parameter.step))
    return entry


def _ziegler_nichols() -> dict:
    """The identified L, T, K of each vehicle at the labs' lambda, and the lambda they were read at.

    The error model ``(1/m)/(s + lam)**2`` and the reading's time grid ``[0, 12/lam]`` both scale with ``1/lam``,
    so L and T scale as ``1/lam`` and K as ``1/lam**2``: the JavaScript rescales these to the slider's lambda.
    """
    points = inspect.signature(ziegler_nichols).parameters["points"].default
    out = {}
    for name in VEHICLES:
        zn = ziegler_nichols(name, settings.LAM)
        out[name] = {"L": zn.L, "T": zn.T, "K": zn.K}
    return {"lam": settings.LAM, "points": points, "identified": out}


def _speed_between_samples() -> bool:
    """Whether `rovlib.simulate` reports the accelerations at its samples, from which `rovlib.step_metrics` finds
    the speed's peaks between samples; the JavaScript measures as rovlib does."""
    from ..laws import Controller
    from ..simulation import simulate

    return simulate(VEHICLES["SIRI"], Controller("SIRI", 0.1), 1.0, 2.0, dt=0.1).acceleration_after is not None


def config() -> dict:
    """The configuration of the static labs, as JSON-ready data.

    Returns
    -------
    dict
        ``vehicles`` (name to mass [kg], drag [kg/m], thrust_max [N], speed_max [m/s]), ``specification``
        (overshoot_max_pct [%], error_max [m], allow_saturation, band, hold [s], and ``clauses``: the values of
        `rovlib.Clause` in their order, which the JavaScript verdicts name), ``dt`` [s], ``solver`` (rtol, atol),
        ``speed_between_samples`` (whether the measure refines the speed between samples, as `rovlib.step_metrics`
        does when `rovlib.simulate` reports its accelerations), ``run_length`` (time_constants, travel_factor,
        ladder [s]), ``ziegler_nichols`` (see above),
        ``palette`` (`rovlib.plotting.COLORS`, limit and saturation styles) and ``labs``: for each lab its
        ``title``, ``design`` (the family the JavaScript designs), ``lam`` [1/s] (fixed lambda of the
        state-feedback labs) and ``parameters`` (name, label, unit, description, default, kind ``linear``,
        ``log``, ``stops``, ``choice`` or ``toggle``, with low, high, step or options), with the defaults of
        the initial vehicle SIRI and, for the PID lab, ``initial`` defaults of every vehicle; the 2-DOF lab adds
        ``legend`` (the names of its two runs in the plots) and ``two_dof`` (integral_ratio, run_time_constants,
        dt [s], mass_factors, drag_factors); the minimum-time lab ``label`` (the name of its run) and
        ``minimum_time`` (lam [1/s], integral_ratio, run_time_constants, dt [s], max_fraction); the robustness lab
        ``legend`` and ``robustness`` (``designs``: per vehicle and design its lam [1/s], law coefficients and, for
        the 2-DOF design, thrust_margin and speed_margin; run [s], dt [s], two_dof_dt [s], run_time_constants,
        mass_factors, drag_factors); the sliding mode lab ``legend`` and ``sliding_mode`` (step [m], t_final,
        sample_time, late [s], eta [m/s^2], integral_ratio, margins, lam_2dof [1/s], integral_ratio_2dof); the real
        vehicle lab ``real_vehicle``; the open-loop lab ``legend`` and ``open_loop`` (dt [s], run_t95, ladder [s],
        speed_fraction, min_target [m]); the comparison lab ``legend`` and ``comparison`` (run [s], dt [s], designs,
        definitions: name to [band, hold [s]], printed: Table 1 per vehicle and design, recipe_poles [1/s],
        recipe_lqr: per vehicle q and R, tuned: per vehicle and design lam [1/s] and law coefficients); the MPC
        lab ``legend`` and ``mpc`` (step [m], band, max_work, factor_range, and per vehicle run_length [s],
        minimum_time [s] and the nominal and robust designs, `mpc_parameters`); and ``noise``
        (seed, unit: the seeded unit-normal depth noise the sampled labs
        scale by their noise_std).
    """
    return {**_served(), "noise": _noise()}


def _served() -> dict:
    """`config` without its ``noise``: what every page with a lab loads."""
    spec = PAPER_SPECIFICATION
    labs = {}
    for name, lab in settings.LABS.items():
        entry = {"title": lab.title, "design": _DESIGNS[name], "lam": settings.LAM,
                 "parameters": [_parameter(p) for p in lab.parameters_for("SIRI")]}
        if lab.initial is not None:
            entry["initial"] = {v: lab.initial(VEHICLES[v]) for v in VEHICLES}
        if lab.legend:
            entry["legend"] = list(lab.legend)
        if name == "two_dof":
            entry["two_dof"] = _two_dof()
        if name == "sliding_mode":
            entry["sliding_mode"] = _sliding_mode()
        if name == "real_vehicle":
            entry["real_vehicle"] = _real_vehicle()
        if name == "minimum_time":
            entry.update(label=lab.design(**lab.defaults()).labels[0], minimum_time=_minimum_time())
        if name == "robustness":
            entry["robustness"] = _robustness()
        if name == "open_loop":
            entry["open_loop"] = _open_loop()
        if name == "comparison":
            entry["comparison"] = _comparison()
        if name == "mpc":
            entry["mpc"] = _mpc()
        labs[name] = entry
    return {
        "version": 1,
        "vehicles": {v.name: {"name": v.name, "mass": v.mass, "drag": v.drag, "thrust_max": v.thrust_max,
                              "speed_max": v.speed_max} for v in VEHICLES.values()},
        "specification": {"overshoot_max_pct": spec.overshoot_max_pct, "error_max": spec.error_max,
                          "allow_saturation": spec.allow_saturation, "band": spec.band, "hold": spec.hold,
                          "clauses": [clause.value for clause in Clause]},
        "dt": settings.DT,
        "solver": dict(SOLVER),
        "speed_between_samples": _speed_between_samples(),
        "run_length": {"time_constants": settings.TIME_CONSTANTS, "travel_factor": settings.TRAVEL_FACTOR,
                       "ladder": list(settings.RUN_LADDER)},
        "ziegler_nichols": _ziegler_nichols(),
        "palette": {"colors": list(plotting.COLORS), "limit": plotting.LIMIT["color"],
                    "saturation": plotting.SATURATION["color"], "saturation_alpha": plotting.SATURATION["alpha"]},
        "labs": labs,
    }


def config_script() -> str:
    """`config` without its ``noise`` as a classic script that sets ``window.ROV_LAB_CONFIG`` (loads from
    ``file://`` as well). The noise is most of the configuration's weight and only `NOISY_LABS` read it: their
    pages load `noise_script` too.

    Returns
    -------
    str
        JavaScript source.
    """
    return ("// Written by rovlib.labs.web.config_script() when the book is built; do not edit.\n"
            f"window.ROV_LAB_CONFIG = {_json(_served())};\n")


def noise_script() -> str:
    """``config()["noise"]`` as a classic script that sets ``window.ROV_LAB_NOISE``, which the labs' script puts
    back as the configuration's ``noise``.

    Returns
    -------
    str
        JavaScript source.
    """
    return ("// Written by rovlib.labs.web.noise_script() when the book is built; do not edit.\n"
            f"window.ROV_LAB_NOISE = {_json(_noise())};\n")


def _json(value: object) -> str:
    return json.dumps(value, ensure_ascii=False, separators=(",", ":"))
