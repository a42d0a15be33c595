"""Chapter 12's lab: model predictive control, the plan made at one sample beside the closed loop it steers.

The lab designs `rovlib.mpc_design` for a vehicle and an 8 m step with the reader's horizon (in seconds, so that
the number of holds is ``round(horizon / sample_time)``), effort weight, sample time and tightening (``robust``),
runs it with `rovlib.simulate` on a true plant (the model's mass and drag times the reader's factors) with seeded
depth noise, and draws the run with the plan `rovlib.mpc.predicted_plan` makes at a chosen instant, from the state
the controller read then (`rovlib.plotting.plot_plan`): the constraints as bands, the previous run faint, a pinned
run in black, fixed axes that only widen. The readout states the verdict against `rovlib.PAPER_SPECIFICATION` in
words (`rovlib.labs.readout.clause_text`) and checks the plan's constraints.

The static HTML book runs the same lab in the browser (``weblab/mpc_lab.js``, with the law of ``weblab/mpc.js``),
from the configuration `rovlib.labs.web` serves: `MPC_LAB` is in `rovlib.labs.settings.LABS`. A redraw re-runs
the whole closed loop (one QP of N variables solved up to `rovlib.mpc.ITERATIONS` times per sample), so the lab
refuses more than `MAX_WORK`: a longer horizon or a shorter sample time shows a message, and RRC starts at 0.75 s.
"""

from __future__ import annotations

import html
import io
import math
from dataclasses import dataclass, replace

import matplotlib.pyplot as plt
import numpy as np

from .. import plotting
from .._validate import boolean, instance, integer, number
from ..metrics import step_metrics
from ..mpc import PredictedPlan, mpc_design, predicted_plan
from ..optimal import minimum_time
from ..parts import Sensor
from ..references import step as step_reference
from ..specification import PAPER_SPECIFICATION
from ..vehicles import get_vehicle, mismatched_plant
from .readout import ERROR_COLOR, clause_text
from .settings import LabDesign, LabRun, LabSettings, Parameter, VEHICLE, simulate_runs
from .widget import Lab

__all__ = ["MPC_STEP", "MAX_WORK", "MPC_SEED", "run_length", "MpcDesign", "MPC_LAB", "plan_at", "MpcLab"]

MPC_STEP = 8.0
"""The lab's step [m]: the paper's test."""

MAX_WORK = 1e6
"""Most work a setting may ask for, ``holds**2 * samples`` (holds ``round(horizon / sample_time)``, samples
``run_length / sample_time``): a dense QP's cost grows about as its variables squared, and at this much a redraw
takes about a second on the machine of ``bench/README.md`` (RRC at T = 0.5 s, 108 holds, asks for 2.1e6)."""

MPC_SEED = 1
"""Seed of the lab's depth noise (`rovlib.Sensor`)."""


def run_length(vehicle) -> float:
    """The lab's run length for a vehicle: ``1.5 T_min + 20 s`` rounded up to 10 s [s] (fixed per vehicle, so the
    time axis holds still while the sliders move).

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle.

    Returns
    -------
    float
        Seconds.
    """
    vehicle = get_vehicle(vehicle)
    return 10.0 * math.ceil((1.5 * minimum_time(vehicle, MPC_STEP).duration + 20.0) / 10.0)


@dataclass(frozen=True)
class MpcDesign(LabDesign):
    """The MPC lab's `LabDesign`: its one run, and the instant whose plan it shows.

    Attributes
    ----------
    plan_time : float
        The time of the sample whose plan the lab shows [s] (the nearest sample within the run).
    noise_std : float
        Depth noise of the run [m].
    """

    plan_time: float = 0.0
    noise_std: float = 0.0


def _mpc_design(horizon: float, effort_weight: float, sample_time: float, robust: bool, mass_factor: float,
                drag_factor: float, noise_std: float, plan_time: float, vehicle: str) -> MpcDesign:
    model = get_vehicle(vehicle)
    horizon = number("horizon", horizon, "s", low=0.0, high=1e4, low_open=True)
    sample_time = number("sample_time", sample_time, "s", low=0.0, high=10.0, low_open=True)
    effort_weight = number("effort_weight", effort_weight, "s^4/m^2", low=1e-12, high=1e12)
    robust = boolean("robust", robust)
    noise_std = number("noise_std", noise_std, "m", low=0.0, high=1.0)
    plan_time = number("plan_time", plan_time, "s", low=0.0, high=1e4)
    holds = round(horizon / sample_time)
    work = holds * holds * run_length(model) / sample_time
    if work > MAX_WORK:
        raise ValueError(f"{holds} holds over {run_length(model) / sample_time:.0f} samples is {work:.2g} units of "
                         f"work (holds squared times samples), more than the lab's {MAX_WORK:.0e}: a redraw would be "
                         "slow; shorten the horizon or lengthen the sample time")
    holds = integer("horizon / sample_time", holds, low=2)
    controller = replace(mpc_design(model, MPC_STEP, robust=robust, sample_time=sample_time, horizon=holds),
                         effort_weight=effort_weight)
    plant = mismatched_plant(model, mass_factor, drag_factor)
    sensor = Sensor(noise_std, MPC_SEED) if noise_std > 0 else None
    reference = step_reference(MPC_STEP)
    run = LabRun(controller, plant, reference, sample_time=sample_time, sensor=sensor)
    return MpcDesign(controller, run_length(model), MPC_STEP, (plant,), ("MPC",), sample_time, runs=(run,),
                     plan_time=min(plan_time, run_length(model)), noise_std=noise_std)


def _initial(vehicle) -> dict:
    # the default design at the shortest of these sample times whose redraw stays within MAX_WORK
    for sample_time in (0.5, 0.75, 1.0):
        design = mpc_design(vehicle, MPC_STEP, sample_time=sample_time)
        if design.horizon ** 2 * run_length(vehicle) / sample_time <= MAX_WORK:
            break
    return {"horizon": design.horizon * sample_time, "sample_time": sample_time}


MPC_LAB = LabSettings(
    name="mpc", title="Model predictive control: the plan and the closed loop",
    parameters=(Parameter("horizon", "horizon N T", 23.0, "s", low=2.0, high=80.0, step=0.25),
                Parameter("effort_weight", "effort weight ρ", 1e-2, "s^4/m^2", low=1e-3, high=10.0, step=0.5,
                          log=True),
                Parameter("sample_time", "sample time T", 0.5, "s", low=0.25, high=1.0, step=0.05),
                Parameter("robust", "tightened (robust)", False, options=(False, True)),
                Parameter("mass_factor", "true mass / model", 1.0, low=0.6, high=1.4, step=0.05),
                Parameter("drag_factor", "true drag / model", 1.0, low=0.5, high=1.5, step=0.05),
                Parameter("noise_std", "depth noise σ", 0.0, "m", low=0.0, high=0.05, step=0.005),
                Parameter("plan_time", "plan shown at t", 4.0, "s", low=0.0, high=90.0, step=0.5),
                VEHICLE),
    design=_mpc_design, initial=_initial, readout="mpc", legend=("MPC",))
"""Chapter 12's lab: horizon [s], effort weight, sample time, tightening, the true plant's mass and drag factors,
depth noise, the instant whose plan is shown, and the vehicle (in the kernel and, ``weblab/mpc_lab.js``, the HTML
book)."""


def plan_at(design: MpcDesign, response) -> PredictedPlan | None:
    """The plan the lab's controller makes at the sample nearest `design.plan_time`, from what it read then.

    Parameters
    ----------
    design : MpcDesign
        The lab's design.
    response : Response
        Its run (`rovlib.simulate`).

    Returns
    -------
    PredictedPlan or None
        The plan from the measured depth, the speed and the trim estimate ``k_i sigma`` at that sample; None when
        no QP of that sample is feasible.
    """
    from ..simulation import Response

    instance("design", design, MpcDesign, "an MpcDesign (the MPC lab's design)")
    instance("response", response, Response, "a Response (the design's run, rovlib.simulate)")
    controller = design.controller
    T = controller.sample_time
    k = min(round(design.plan_time / T), int(math.floor(response.t[-1] / T + 1e-9)))
    i = int(np.argmin(np.abs(response.t - k * T)))
    return predicted_plan(controller, float(response.z_measured[i]), float(response.w[i]), design.step,
                          trim=controller.k_integral * float(response.integral[i]), start=k * T)


class MpcLab(Lab):
    """The MPC lab (`rovlib.labs.mpc_lab`): the closed loop and the plan made at one instant.

    Parameters
    ----------
    vehicle : Vehicle or str, optional
        Initial vehicle; default SIRI.

    Attributes
    ----------
    plan : PredictedPlan or None
        The plan shown; None when infeasible or after an infeasible setting.
    previous : Response or None
        The run before the latest change, drawn faint.
    pinned : Response or None
        The pinned run, drawn in black until unpinned.
    limits : tuple or None
        The axes' limits ``(xlim, zlim, wlim, ulim)``: they widen to hold a run and never shrink until `refit`.

    Notes
    -----
    The attributes of `rovlib.labs.Lab` hold as there (`response`, `metrics`, `passed`, `message`); `poles` is None
    (the law is not linear).
    """

    def __init__(self, vehicle="SIRI") -> None:
        import ipywidgets as widgets

        self.plan = self.previous = self.pinned = self.limits = None
        self.pin_button = widgets.ToggleButton(value=False, description="Pin this run")
        self.refit_button = widgets.Button(description="Refit the axes")
        super().__init__(MPC_LAB, vehicle)
        self.pin_button.observe(self._pin, names="value")
        self.refit_button.on_click(lambda _: self.refit())
        self.children = (*self.controls.values(), widgets.HBox([self.pin_button, self.refit_button]), self.readout,
                         self.image)

    def _pin(self, change) -> None:
        self.pinned = self.response if change["new"] else None
        self._draw()

    def refit(self) -> None:
        """Fit the axes to the current runs again (they otherwise only widen).

        Returns
        -------
        None
        """
        self.limits = None
        self._draw()

    def run(self) -> None:
        """Run the lab at the controls' current values (setting a control does this already)."""
        values = self.values
        if self.response is not None:
            self.previous = self.response
        self.design = self.controller = self.t_final = self.response = self.metrics = self.plan = None
        self.responses, self.plant_metrics, self.message = (), (), ""
        try:
            design = self.settings.design(**values)
            responses = simulate_runs(design)
        except ValueError as err:
            self._show(f"Infeasible setting: {err}. The figure still shows the last feasible setting.")
            return
        self.design, self.controller, self.t_final = design, design.controller, design.t_final
        self.responses = responses
        self.response = responses[0]
        self.metrics = step_metrics(self.response)
        self.plant_metrics = (self.metrics,)
        self.plan = plan_at(design, self.response)
        tmin = minimum_time(design.controller.model, design.step).duration
        if design.controller.horizon * design.controller.sample_time < tmin:
            self.message = (f"The horizon, {design.controller.horizon} holds of {design.controller.sample_time:g} s, "
                            f"is shorter than the minimum-time move (T_min = {tmin:.1f} s): the first plan cannot "
                            "reach the target, and the design falls back to soft constraints.")
        if self.plan is None:
            self.message = (f"{self.message} No plan at t = {design.plan_time:g} s: every QP of that sample is "
                            "infeasible; the controller brakes to rest there.").strip()
        if self.limits is not None and self.limits[0][1] != design.t_final:
            self.limits = None   # another vehicle: another time axis
        self._draw()
        self._show(self.message)

    def _needed(self) -> tuple:
        r, v = self.response, self.response.vehicle
        z = [r.z, [0.0, self.design.step]] + ([self.plan.z] if self.plan is not None else [])
        low, high = min(float(np.min(s)) for s in z), max(float(np.max(s)) for s in z)
        pad = 0.06 * (high - low)
        w = max(1.15 * v.speed_max, 1.05 * float(np.max(np.abs(r.w))))
        u = 1.2 * v.thrust_max
        return ((0.0, self.design.t_final), (high + pad, low - pad), (-w, w), (-u, u))

    def _draw(self) -> None:
        if self.response is None:
            return
        needed = self._needed()
        if self.limits is None:
            self.limits = needed
        else:
            old = self.limits
            self.limits = (needed[0], (max(old[1][0], needed[1][0]), min(old[1][1], needed[1][1])),
                           *((min(o[0], n[0]), max(o[1], n[1])) for o, n in zip(old[2:], needed[2:])))
        c = self.controller
        tightened = ((c.speed_limit, float(c.thrust_limits[-1])) if c.robust else None)
        # runs of another vehicle have another run length: only runs of this time axis are drawn with it
        previous = self.previous if self.previous is not None and self.previous.t[-1] == self.response.t[-1] else None
        pinned = self.pinned if self.pinned is not None and self.pinned.t[-1] == self.response.t[-1] else None
        figure = plotting.plot_plan(self.response, self.plan, limits=self.limits, previous=previous, pinned=pinned,
                                    title=self.settings.title, tightened=tightened)
        buffer = io.BytesIO()
        figure.fig.savefig(buffer, format="png")
        plt.close(figure.fig)
        self.image.value = buffer.getvalue()

    def view(self) -> str:
        """What the plots show, in words: the shared time axis, the traces of the depth plot, the other axes.

        Returns
        -------
        str
        """
        if self.limits is None:
            return "No run yet: " + self.message
        traces = ["the closed loop", "the reference"]
        if self.plan is not None:
            traces.append(f"the plan made at t = {self.plan.t[0]:.1f} s")
        if self.previous is not None:
            traces.append("the previous run")
        if self.pinned is not None:
            traces.append("the pinned run")
        (t0, t1), (zb, zt), (wl, wh), (ul, uh) = self.limits
        return (f"Three plots share the time axis from {t0:g} to {t1:g} s. The depth plot draws {len(traces)} "
                f"traces ({', '.join(traces)}) from {zt:.2f} to {zb:.2f} m, positive down. The speed plot runs "
                f"from {wl:.2f} to {wh:.2f} m/s, the thrust plot from {ul:.1f} to {uh:.1f} N; beyond the limits "
                "is shaded.")

    def _show(self, message: str) -> None:
        self.message = message
        parts = []
        if message:
            parts.append(f'<p style="color:{ERROR_COLOR}"><b>&#9888; {html.escape(message)}</b></p>')
        if self.metrics is None:
            self.readout.value = "".join(parts)
            return
        m, c = self.metrics, self.controller
        broken = PAPER_SPECIFICATION.violations(m)
        verdict = ("meets the paper's specification" if not broken else "does not meet the paper's specification: "
                   + "; ".join(clause_text(v, m) for v in broken))
        tmin = minimum_time(c.model, self.design.step).duration
        plant = self.response.vehicle
        parts.append(f"<p><b>The run {html.escape(verdict)}.</b> {c.model.name}, {self.design.step:g} m step on a "
                     f"plant with mass ×{plant.mass / c.model.mass:.2f}, drag ×{plant.drag / c.model.drag:.2f}"
                     f"{f', depth noise {self.design.noise_std:g} m' if self.design.noise_std else ''}: settling "
                     f"time {m.settling_time:.1f} s = {m.settling_time / tmin:.3f} T<sub>min</sub>, peak speed "
                     f"{m.peak_speed:.3f} m/s, peak thrust {m.peak_thrust:.1f} N.</p>")
        if self.plan is not None:
            p = self.plan
            parts.append(f"<p>Plan at t = {p.t[0]:.1f} s: {c.horizon} holds of {c.sample_time:g} s, cost "
                         f"{p.cost:.3g}; its largest speed {np.max(np.abs(p.w)):.3f} m/s (plan limit "
                         f"{c.speed_limit:.3f}), its largest thrust {np.max(np.abs(p.u)):.1f} N (limit "
                         f"{c.model.thrust_max:.1f}); it ends at {p.z[-1]:.3f} m, {p.w[-1]:.3f} m/s.</p>")
        self.readout.value = "".join(parts)
