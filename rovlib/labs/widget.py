"""`Lab`, the interactive lab: sliders, one figure and a readout, re-run on every change.

Setting a control's value re-runs the lab synchronously: it designs the controller (the lab's
`rovlib.labs.settings.LabSettings.design`, which gives a `rovlib.labs.settings.LabDesign`), simulates the design's
reference on each of its plants (the controller's model in the step labs; the nominal plant and a chosen mismatch
in the 2-DOF lab), measures each run with `rovlib.step_metrics`, checks it against `rovlib.PAPER_SPECIFICATION`,
redraws the figure (`rovlib.labs.render`) and the readout (`rovlib.labs.readout`). An infeasible setting shows its
message in red and leaves the controls alive; an unstable linear loop is simulated anyway and flagged.

The lab is a plain `ipywidgets.VBox` that observes its controls: no output area, so nothing is printed, in a
notebook or outside one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import ipywidgets as widgets
import numpy as np

from ..specification import PAPER_SPECIFICATION
from ..tables import format_poles
from . import readout
from .controls import controls as make_controls
from .render import Renderer, nice_up
from .._validate import instance
from .settings import LabSettings, closed_loop_poles, estimated_run, lab_runs, sliding_summary

from ..laws import Controller

if TYPE_CHECKING:
    from ..metrics import StepMetrics
    from ..simulation import Response
    from ..specification import Specification
    from ..vehicles import Vehicle
    from .settings import LabDesign

__all__ = ["Lab"]


class Lab(widgets.VBox):
    """An interactive lab: its controls, the figure (an `ipywidgets.Image`) and a readout (an `ipywidgets.HTML`).

    Built by `rovlib.labs.flc_lab`, `pid_lab`, `pole_placement_lab`, `lqr_lab` and `two_dof_lab`. Setting a
    control's ``value`` re-runs the lab synchronously; the attributes below then hold the latest results.

    Parameters
    ----------
    settings : LabSettings
        The lab (`rovlib.labs.settings`).
    vehicle : Vehicle or str, optional
        Initial vehicle; default SIRI.

    Attributes
    ----------
    settings : LabSettings
        The lab's parameters and design.
    controls : dict of str to ipywidgets.ValueWidget
        The controls by parameter name: the public way to move a slider (``lab.controls["lam"].value = 0.2``).
    specification : Specification
        The specification the lab applies: `rovlib.PAPER_SPECIFICATION`, or the latest design's
        (`rovlib.labs.settings.LabDesign.specification`: the comparison lab's settling band and hold).
    design : LabDesign or None
        The latest design (controller, reference, plants, run length); None when the setting was infeasible.
    controller : Controller or None
        The latest controller; None when the latest setting was infeasible.
    t_final : float or None
        Length of the latest run [s].
    poles : ndarray or None
        Linear closed-loop poles of the latest controller [1/s].
    response : Response or None
        The latest simulated response on the first (nominal) plant.
    metrics : StepMetrics or None
        Its metrics; None when the latest setting was infeasible.
    responses : tuple of Response
        The latest responses, one per plant of the design (empty when infeasible).
    plant_metrics : tuple of StepMetrics
        Their metrics, in the same order.
    estimated : EstimatedRun or None
        The real vehicle lab's view of the latest run (the speed the law read, a limit cycle); None in the others.
    sliding : SlidingSummary or None
        The sliding mode lab's sliding variable and thrust activity of the latest runs; None in the other labs.
    message : str
        The latest warning or error ("" if none).
    image : ipywidgets.Image
        The figure as PNG; after an infeasible setting it keeps the last feasible one.
    readout : ipywidgets.HTML
        The readout.
    """

    def __init__(self, settings: LabSettings, vehicle: Vehicle | str = "SIRI") -> None:
        self.settings = instance("settings", settings, LabSettings, "a LabSettings (rovlib.labs.settings.LABS)")
        self.controls = make_controls(settings.parameters_for(vehicle))
        self.specification: Specification = PAPER_SPECIFICATION
        self.image = widgets.Image(format="png", layout=widgets.Layout(max_width="100%", height="auto"))
        self.readout = widgets.HTML()
        self.design: LabDesign | None = None
        self.controller: Controller | None = None
        self.t_final: float | None = None
        self.poles: np.ndarray | None = None
        self.response: Response | None = None
        self.metrics: StepMetrics | None = None
        self.responses: tuple[Response, ...] = ()
        self.plant_metrics: tuple[StepMetrics, ...] = ()
        self.sliding = self.estimated = None
        self.message = ""
        self._renderer: Renderer | None = None
        super().__init__(children=[*self.controls.values(), self.image, self.readout])
        for control in self.controls.values():
            control.observe(self._changed, names="value")
        self.run()

    @property
    def values(self) -> dict:
        """The controls' current values, by parameter name."""
        return {name: control.value for name, control in self.controls.items()}

    @property
    def passed(self) -> bool:
        """Whether every run of the latest setting meets `specification` (for a step lab, its one run:
        ``not specification.violations(metrics)``)."""
        return bool(self.plant_metrics) and not any(self.specification.violations(m) for m in self.plant_metrics)

    def _changed(self, change) -> None:
        self.run()

    def run(self) -> None:
        """Run the lab at the controls' current values (setting a control does this already)."""
        values = self.values
        self.design = self.controller = self.t_final = self.poles = self.response = self.metrics = None
        self.responses, self.plant_metrics = (), ()
        self.sliding = self.estimated = None
        self.message = ""
        try:
            design = self.settings.design(**values)
        except ValueError as err:
            self._report(values, f"Infeasible setting: {err}. The figure still shows the last feasible setting.")
            return
        self.design = design
        self.specification = design.specification or PAPER_SPECIFICATION
        self.controller, self.t_final = design
        self.poles = closed_loop_poles(self.controller) if isinstance(self.controller, Controller) else None
        if self.poles is not None and np.any(self.poles.real >= 0):
            self.message = (f"Unstable linear loop: closed-loop poles {format_poles(self.poles)} 1/s (Re ≥ 0). "
                            "The figure shows the saturated nonlinear simulation.")
        if self.settings.readout == "comparison":   # three designs: name those that are unstable
            from .comparison import unstable_designs

            unstable = unstable_designs(design)
            self.message = (f"Unstable linear loop: {', '.join(unstable)} (a closed-loop pole with Re ≥ 0). The "
                            "figure shows the saturated nonlinear simulation." if unstable else "")
        try:
            responses, metrics = lab_runs(design, self.specification)
        except ValueError as err:
            self._report(values, f"{self.message} Simulation failed: {err}".strip())
            return
        self.responses, self.plant_metrics = responses, metrics
        self.response, self.metrics = responses[0], metrics[0]
        if self.settings.readout == "sliding_mode":
            self.sliding = sliding_summary(self.controller, responses)
        drawn = responses
        if self.settings.readout == "real_vehicle":
            # the run and the controller's view of it (depth and speed it read, the command), drawn as two runs
            self.estimated = estimated_run(design.runs[0].sensor, responses[0])
            drawn = (responses[0], self.estimated.estimate)
            if self.estimated.cycle is not None:
                cycle = self.estimated.cycle
                self.message = (f"{self.message} Limit cycle: the depth hunts by ±{cycle.depth_amplitude:.3f} m "
                                f"with a period of {cycle.period:.0f} s.").strip()
        if self._renderer is None:
            self._renderer = Renderer(drawn, self.settings.title, self.settings.legend or None)
        # a shaped move's run length varies with every slider: its time axis ends at a round time instead, so
        # the axes (and the cached backgrounds) hold still
        t_axis = self.t_final if design.move is None else nice_up(self.t_final)
        self.image.value = self._renderer.render(drawn, t_axis)
        self._report(values, self.message)

    def _report(self, values: dict, message: str) -> None:
        self.message = message
        if self.settings.readout == "comparison":
            from .comparison import comparison_html

            self.readout.value = comparison_html(
                design=self.design, metrics=self.plant_metrics,
                violations=[self.specification.violations(m) for m in self.plant_metrics], message=message)
            return
        if self.settings.readout in ("plants", "sliding_mode"):
            self._report_plants(message)
            return
        summary = ""
        if self.controller is not None:
            classic = self.settings.classic(**values) if self.settings.classic else None
            step = values["step"] if "step" in values else self.design.step
            initial = float(self.controller.thrust_command(0.0, 0.0, 0.0, step))
            summary = readout.design_summary(self.controller, self.poles, initial, classic)
            if self.settings.readout == "real_vehicle":
                summary += " " + readout.real_vehicle_summary(self.design, self.estimated)
        violations = self.specification.violations(self.metrics) if self.metrics is not None else []
        vehicle = self.controller.model if self.controller is not None else None
        limits = readout.specification_limits(self.specification, vehicle) if vehicle is not None else {}
        self.readout.value = readout.readout_html(
            metrics=self.metrics, violations=violations, limits=limits, vehicle=vehicle,
            step=values["step"] if "step" in values else (self.design.step if self.design else None),
            t_final=self.t_final, message=message, summary=summary)

    def _report_plants(self, message: str) -> None:
        design = self.design
        violations = [self.specification.violations(m) for m in self.plant_metrics]
        limits = readout.specification_limits(self.specification, design.plants[0]) if design is not None else {}
        if design is None:
            summary = ""
        elif self.settings.readout == "sliding_mode":
            summary = readout.sliding_mode_summary(design, self.sliding)
        else:
            summary = readout.SUMMARIES[self.settings.name](design)
        self.readout.value = readout.plants_html(
            design=design, metrics=self.plant_metrics, violations=violations, limits=limits, message=message,
            summary=summary)
