"""Interactive labs: move a design parameter and watch thrust, speed and settling time respond.

Each builder returns a `Lab` whose controls (``lab.controls``, by parameter name) re-run it on every change: it
designs the controller, simulates a step (the 2-DOF lab: a shaped move, on the nominal plant and a mismatched
one), measures it with `rovlib.step_metrics` and redraws one three-panel figure
(depth against the reference, vertical speed against its limit, thrust with the saturation band shaded) above a
readout that checks the run against `rovlib.PAPER_SPECIFICATION` (``lab.specification``; ``lab.passed``).

The package's modules:

* `rovlib.labs.core`: what a lab is (`rovlib.labs.core.LabSettings`, its parameters, the design it runs, the run
  length) and how it runs (`rovlib.labs.core.lab_runs`);
* one module per lab, or per concept where labs share one, each built on the core: `rovlib.labs.step_labs` (the
  FLC alone and its PID, pole-placement and LQR outer loops), `rovlib.labs.minimum_time`, `rovlib.labs.two_dof`,
  `rovlib.labs.robustness`, `rovlib.labs.real_vehicle`, `rovlib.labs.sliding_mode` and
  `rovlib.labs.comparison` (chapter 6's lab: Table 1's three designs side by side), and `rovlib.labs.mpc`
  (chapter 12's: model predictive control, the plan beside the closed loop; registered by this package);
* `rovlib.labs.settings`: the labs as data under one name and their registry `rovlib.labs.settings.LABS`, the
  single source of the ipywidgets labs and of the static JavaScript labs;
* `rovlib.labs.controls`: one ipywidgets control per parameter;
* `rovlib.labs.render`: the figure, its axis limits and the blitting PNG renderer;
* `rovlib.labs.readout`: the HTML readout (formatting only);
* `rovlib.labs.widget`: `Lab`;
* `rovlib.labs.open_loop` and `rovlib.labs.open_loop_widget`: chapter 1's open-loop lab (its settings and closed
  form; its `Lab`, which draws the run against the closed form);
* `rovlib.labs.web`: the configuration of the static JavaScript labs of the HTML book (``weblab/``).
"""

from __future__ import annotations

from .settings import (COMPARISON_LAB, FLC_LAB, LQR_LAB, MINIMUM_TIME_LAB, OPEN_LOOP_LAB, PID_LAB,
                       POLE_PLACEMENT_LAB, REAL_VEHICLE_LAB, ROBUSTNESS_LAB, SLIDING_MODE_LAB, TWO_DOF_LAB)
from .widget import Lab
from . import settings
from .mpc import MPC_LAB

# chapter 12's lab: its module's widget builds on settings, so it is registered here
settings.LABS[MPC_LAB.name] = MPC_LAB

__all__ = ["Lab", "flc_lab", "pid_lab", "pole_placement_lab", "lqr_lab", "two_dof_lab", "minimum_time_lab",
           "robustness_lab", "real_vehicle_lab", "sliding_mode_lab", "open_loop_lab", "comparison_lab",
           "mpc_lab"]


def flc_lab(vehicle: str = "SIRI") -> Lab:
    """The FLC alone: move lambda and the step size, and watch the thrust saturate and the speed cross its limit.

    Controls: ``lam`` (0.02 to 1 1/s), ``step`` (1 to 20 m) and ``vehicle``. The initial thrust demand is
    ``m lam**2 r``, so for an 8 m step SIRI saturates from lambda of about 0.31 1/s on; the peak speed of the
    unsaturated loop is ``r lam / e``.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle, one of ``"SIRI"``, ``"RRC"``, ``"NEROV"``; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(FLC_LAB, vehicle)


def pid_lab(vehicle: str = "SIRI") -> Lab:
    """FLC plus a PID outer loop, starting at the Ziegler-Nichols gains of the initial vehicle at lambda = 0.1.

    Controls: ``kp`` (0 to 60 N/m), ``ki`` (0 to 12 N/(m s)), ``kd`` (0 to 100 N s/m), ``lam`` (0.02 to
    0.5 1/s), ``step``, ``vehicle`` and an ``anti_windup`` toggle (back-calculation, see `rovlib.Controller`). The
    readout also gives the Ziegler-Nichols gains for the current vehicle and lambda. A large ``ki`` with little
    ``kp`` or ``kd`` makes the linear loop unstable (Routh: ``a2 a1 < a0``); the lab says so and shows the
    saturated simulation.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(PID_LAB, vehicle)


def pole_placement_lab(vehicle: str = "SIRI") -> Lab:
    """FLC plus pole-placement state feedback, the poles set as a pair (omega_n, zeta) and an integral pole.

    Controls: ``omega_n`` (0.01 to 2 rad/s, log), ``zeta`` (-0.2 to 2), ``integral_pole`` (the third pole's
    speed ``-p3``, 0.01 to 50 1/s, log), ``step`` and ``vehicle``. A pair and a real pole, rather than three
    real-pole sliders, because the pair's two numbers map onto the two things a reader tunes: zeta the shape
    (overshoot), omega_n the speed (and with it the thrust demand, which grows as omega_n**2); the third pole
    sets how fast the integral state acts. zeta >= 1 gives two real poles, so every real-pole set is reachable,
    the paper's ``[-0.625, -0.675, -38.2]`` included (omega_n 0.65, zeta 1.0, p3 38). zeta <= 0 puts the pair
    on or right of the imaginary axis: `rovlib.pole_placement` refuses, and the lab shows its message. The
    closed-loop poles do not depend on lambda (fixed at 0.1): only the gains do.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(POLE_PLACEMENT_LAB, vehicle)


def lqr_lab(vehicle: str = "SIRI") -> Lab:
    """FLC plus LQR state feedback: log-scale controls for the diagonal of Q and for R.

    Controls (1-2-5 steps): ``q_depth`` [1/m^2] and ``q_speed`` [s^2/m^2] from 0 and 1e-4 to 1e2,
    ``q_integral`` [1/(m s)^2] from 0 and 1e-6 to 1e1, ``R`` [1/N^2] from 1e-6 to 1, then ``step`` and
    ``vehicle``. Only the ratio of Q to R matters. ``q_integral = 0`` leaves the integrator, a pole at 0, unseen
    by the cost: no stabilizing solution exists, and the lab shows `rovlib.lqr`'s message. Lambda is fixed at 0.1.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(LQR_LAB, vehicle)


def two_dof_lab(vehicle: str = "SIRI") -> Lab:
    """The 2-DOF design of chapter 8: a shaped minimum-time move fed forward through the FLC, integral feedback.

    Controls: ``thrust_margin`` (0 to 0.5) and ``speed_margin`` (0 to 0.3), the fractions of the thrust and speed
    limits the shaped move keeps free (`rovlib.twodof.shaped_move`); ``lam`` (0.1 to 4 1/s, log); ``step`` (the
    distance, 1 to 20 m); ``vehicle``; ``mismatch``, the plant shown next to the nominal one (true mass and drag
    over the model's, one of the nine `rovlib.mismatched_plants`); and ``robust``, whether the move is shaped for
    all nine plants. Each run is `rovlib.simulate` of the design's controller and reference on one plant, as
    `rovlib.twodof.two_dof_design` checks it; the readout gives t_s / T_min, the overshoot and the peak speed of
    both runs, marked against `rovlib.PAPER_SPECIFICATION`. ``lab.passed`` is True when both runs meet it.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(TWO_DOF_LAB, vehicle)


# --- the minimum-time move (chapter 7) and robustness (chapter 9) --------------------------------------------------

def minimum_time_lab(vehicle: str = "SIRI") -> Lab:
    """The minimum-time move of chapter 7 within fractions of the limits, tracked by the 2-DOF design's feedback.

    Controls: ``thrust_fraction`` and ``speed_fraction`` (0.1 to 0.99), the fractions of the vehicle's thrust and
    speed limits the move may use; ``step`` (the distance, 0.1 to 20 m) and ``vehicle``. The move is
    `rovlib.minimum_time` of the vehicle with those limits (`rovlib.twodof.shaped_move` with margins
    ``1 - fraction``): bang-cruise-bang, or bang-bang when the speed limit is out of reach. The run is
    `rovlib.simulate` of the FLC at `rovlib.twodof.LAM` with its slow integral following the move on the nominal
    plant. The readout gives the move's arcs, switch times and duration T, the vehicle's T_min at its full limits,
    and the run's t_s / T_min and metrics against `rovlib.PAPER_SPECIFICATION`.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(MINIMUM_TIME_LAB, vehicle)


def robustness_lab(vehicle: str = "SIRI") -> Lab:
    """One of the book's designs on a true plant that is not its model, next to its run on the nominal plant.

    Controls: ``design`` (``"FLC"``, ``"PID"``, ``"PP"``, ``"LQR"``: `rovlib.book_designs`; ``"2-DOF"``: the robust
    design of `rovlib.fastest_design`), ``mass_factor`` (0.6 to 1.4) and ``drag_factor`` (0.5 to 1.5), the true
    plant's mass and drag over the model's (chapter 9's atlas ranges), ``disturbance`` (a constant upward force,
    -10 to 10 N, on the true plant), ``step`` and ``vehicle``. The step designs run for 300 s; the 2-DOF design
    follows its move, shaped for the nine `rovlib.mismatched_plants` with the margins of its 8 m search. Each run is
    `rovlib.simulate`; the readout sets them side by side against `rovlib.PAPER_SPECIFICATION`, and says where the
    true plant sits on chapter 9's mismatch map. ``lab.passed`` is True when both runs meet it. The book's designs are
    built from the picks their searches store (`rovlib.tuning.BOOK_PICKS`, `rovlib.twodof.FASTEST_MARGINS`).

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(ROBUSTNESS_LAB, vehicle)


# --- sliding mode (chapter 11) ------------------------------------------------------------------------------------

def sliding_mode_lab(vehicle: str = "SIRI") -> Lab:
    """Sliding mode control of chapter 11 against chapter 8's 2-DOF design, on a true plant with depth noise.

    Controls: ``mass_spread`` and ``drag_spread`` (the ranges ``1 -+ spread`` the SMC is designed for, 0 to 0.5),
    ``lam`` (the surface's slope, 0.05 to 2 1/s), ``gain`` (the switching gain at rest ``K0 = D + eta m_max``,
    1 to 40 N), ``boundary_layer`` (phi, 0.003 to 0.3 m/s, log), ``noise_std`` (depth noise,
    0 to 5 cm), ``mass_factor`` and ``drag_factor`` (the true plant over the model, 0.5 to 1.5 and 0.3 to 1.7) and
    ``vehicle``. The cruise speed follows `rovlib.smc.sliding_mode`'s rule (`rovlib.labs.settings.smc_controller`).
    Both runs are `rovlib.simulate` of an 8 m step over 200 s, sampled every 0.1 s with the same seeded noise on the
    same plant: the SMC on a step, the 2-DOF design (margins 0.1, lambda 1 1/s) on its shaped move. The readout
    gives both runs' metrics against `rovlib.PAPER_SPECIFICATION`, the sliding variable (when it first enters the
    layer, how much of the late run it stays there; ``lab.sliding``) and the thrust's standard deviation after
    100 s, the chattering. ``lab.passed`` is True when both runs meet the specification.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(SLIDING_MODE_LAB, vehicle)


# --- the real vehicle (chapter 10) --------------------------------------------------------------------------------

def real_vehicle_lab(vehicle: str = "SIRI") -> Lab:
    """One of the book's designs on a real vehicle: a sampled controller, a noisy depth sensor, an estimated speed
    and a thruster with a lag and a deadband.

    Controls: ``design`` (the book's FLC, PID, PP, LQR and chapter 10's pole placement with an integral pole at
    -0.01 1/s, `rovlib.labs.settings.real_vehicle_designs`), ``sample_time`` (0.05 to 2 s), ``noise_std`` (0 to
    5 cm), ``estimator`` (the speed the law reads: ``"measured"``, ``"difference"`` or ``"kalman"``, as
    `rovlib.digital.simulate_estimated`), ``lag`` (0 to 1 s), ``deadband`` (0 to 3 N) and ``vehicle``. The run is
    `rovlib.simulate` of an 8 m step for 1800 s with these parts; the figure draws it and, dashed, what the
    controller read (depth, speed) and asked for (the command), and the readout marks a limit cycle
    (`rovlib.limit_cycle`, noise-free runs) when one appears (``lab.estimated``).

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(REAL_VEHICLE_LAB, vehicle)


# --- the heave model in open loop (chapter 1) ----------------------------------------------------------------------

def open_loop_lab(vehicle: str = "SIRI") -> Lab:
    """The heave model in open loop: a constant thrust from rest, simulated and against its closed-form solution.

    Controls: ``thrust_fraction`` (the thrust over the vehicle's limit, -1 to 1, positive downwards),
    ``disturbance`` (a constant trim force d, -20 to 20 N, positive upwards), ``mass_factor`` and ``drag_factor``
    (the true plant's mass and drag over the model's, 0.5 to 1.5) and ``vehicle``. The run is `rovlib.simulate` of
    `rovlib.OpenLoop` from rest on the true plant; the figure draws it against the closed form of
    ``m z'' + c z'|z'| + d = u`` (`rovlib.labs.open_loop.heave_from_rest`: ``z' = v tanh(k t)``,
    ``z = (m/c) log cosh(k t)``), the terminal speed ``v = sqrt(|u - d|/c)`` and the speed limit band; the readout
    gives v, the time to 95 % of it and whether full thrust reaches the speed limit (NEROV's never does).

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
        An `rovlib.labs.open_loop_widget.OpenLoopLab`.
    """
    from .open_loop_widget import OpenLoopLab

    return OpenLoopLab(vehicle)


# --- the comparison of Table 1 (chapter 6) --------------------------------------------------------------------------

def comparison_lab(vehicle: str = "SIRI") -> Lab:
    """Table 1's three designs, PID (Ziegler-Nichols), pole placement and LQR, side by side on one vehicle.

    Controls: ``gains`` (``"printed"``: Table 1 as printed; ``"recipes"``: the paper's recipes recomputed;
    ``"tuned"``: the book's designs, `rovlib.labs.comparison.GAIN_SETS`), ``settling`` (the settling-time
    definition, `rovlib.labs.comparison.SETTLING_DEFINITIONS`: the 2 % or 5 % band, with or without chapter 6's
    rule that a run has settled only when it has stayed in the band for the last 10 s), ``step`` and ``vehicle``.
    The three runs are `rovlib.simulate` of the step for 300 s, measured by `rovlib.step_metrics` with the
    definition's band and hold; the readout sets each design's settling time, overshoot and peak thrust beside
    Table 1's printed t_s and judges each against `rovlib.PAPER_SPECIFICATION` with that band and hold
    (``lab.specification``). ``lab.passed`` is True when all three meet it. ``"tuned"`` builds the
    book's designs from the picks their search stores (`rovlib.tuning.BOOK_PICKS`).

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    return Lab(COMPARISON_LAB, vehicle)


# --- model predictive control (chapter 12) ---------------------------------------------------------------------------

def mpc_lab(vehicle: str = "SIRI") -> Lab:
    """Model predictive control of chapter 12: the closed loop and the plan it makes at one instant.

    Controls: ``horizon`` (N T, 2 to 80 s; the lab plans ``round(horizon / sample_time)`` holds, within
    `rovlib.labs.mpc.MAX_WORK`), ``effort_weight`` (rho, 1e-3 to 10 s^4/m^2, log), ``sample_time`` (0.25 to 1 s),
    ``robust`` (the tightened design of `rovlib.mpc_design`), ``mass_factor`` and ``drag_factor`` (the true plant
    over the model, 0.6 to 1.4 and 0.5 to 1.5), ``noise_std`` (depth noise, 0 to 5 cm, seeded), ``plan_time``
    (the instant whose plan is drawn) and ``vehicle``. The run is `rovlib.simulate` of an 8 m step; the figure
    draws it with the plan (`rovlib.mpc.predicted_plan`) and the constraints as bands, the previous run faint and a
    pinned one; the readout gives the verdict against `rovlib.PAPER_SPECIFICATION` and the plan's extremes. A
    setting with too many holds, or one the design refuses, shows a message. The HTML book runs the same lab in the
    browser (``weblab/mpc_lab.js``).

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    MpcLab
    """
    from .mpc import MpcLab

    return MpcLab(vehicle)
