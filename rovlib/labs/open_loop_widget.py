"""The open-loop lab as an ipywidgets lab: the run of `rovlib.simulate` drawn against the closed-form solution.

`OpenLoopLab` is a `rovlib.labs.Lab` whose run is `rovlib.simulate` of `rovlib.OpenLoop` from rest (no reference,
no specification: the open loop has none to meet), whose figure draws it with the closed form
(`rovlib.labs.open_loop.heave_from_rest`), the terminal speed and the speed limit band, and whose readout is
`rovlib.labs.open_loop.verdict_text`. The figure is small and redrawn whole on every change.
"""

from __future__ import annotations

import html
import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg

from .. import plotting
from ..simulation import simulate
from . import open_loop
from .readout import ERROR_COLOR
from .render import encode_png, nice_up
from .widget import Lab

__all__ = ["OpenLoopLab", "OpenLoopFigure"]


class OpenLoopFigure:
    """The open-loop lab's figure: depth, speed (with the terminal speed and the speed limit band) and thrust.

    Attributes
    ----------
    fig : matplotlib.figure.Figure
        The figure, not registered with pyplot.
    lines : dict
        The moving lines by name: ``z``, ``z_closed``, ``w``, ``w_closed``, ``terminal``, ``limit+``, ``limit-``,
        ``u``, ``u_max+``, ``u_max-``.
    """

    def __init__(self) -> None:
        fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7.5, 6.0), dpi=plotting.STYLE["figure.dpi"])
        plt.close(fig)
        self.fig, self.axes = fig, axes
        self.canvas = FigureCanvasAgg(fig)
        blue, vermillion, green = plotting.COLORS[:3]
        limit = dict(plotting.LIMIT)
        ax_z, ax_w, ax_u = axes
        self.lines = {
            "z": ax_z.plot([], [], color=blue, linewidth=2.0, label="rovlib.simulate")[0],
            "z_closed": ax_z.plot([], [], color=green, linewidth=1.6, linestyle="--", label="closed form")[0],
            "w": ax_w.plot([], [], color=blue, linewidth=1.8)[0],
            "w_closed": ax_w.plot([], [], color=green, linewidth=1.4, linestyle="--")[0],
            "terminal": ax_w.plot([], [], color=plotting.COLORS[3], linewidth=1.4, linestyle=":",
                                  label="terminal speed")[0],
            "limit+": ax_w.plot([], [], label="speed limit", **limit)[0],
            "limit-": ax_w.plot([], [], **limit)[0],
            "u": ax_u.plot([], [], color=blue, linewidth=1.6)[0],
            "u_max+": ax_u.plot([], [], color=vermillion, linewidth=1.0, linestyle=(0, (6, 2, 1, 2)),
                                label="thrust limit")[0],
            "u_max-": ax_u.plot([], [], color=vermillion, linewidth=1.0, linestyle=(0, (6, 2, 1, 2)))[0],
        }
        ax_z.set_ylabel("depth z [m]\n(positive down)")
        ax_w.set_ylabel("speed z' [m/s]")
        ax_u.set_ylabel("thrust u [N]")
        ax_u.set_xlabel("time t [s]")
        for ax in axes:
            ax.grid(True, alpha=0.3)
        fig.subplots_adjust(left=0.13, right=0.98, top=0.875, bottom=0.085, hspace=0.2)
        handles = [line for line in self.lines.values() if not line.get_label().startswith("_")]
        fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.945), ncol=len(handles), fontsize=8,
                   frameon=False, handlelength=1.8, columnspacing=1.0)
        fig.suptitle(open_loop.OPEN_LOOP_LAB.title, y=0.99, fontsize=11)

    def render(self, response, closed, summary, t_final: float) -> bytes:
        """Draw a run and its closed form and return the figure as PNG.

        Parameters
        ----------
        response : Response
            The `rovlib.simulate` run.
        closed : Response
            The closed form on its grid (`rovlib.labs.open_loop.closed_form_response`).
        summary : OpenLoopSummary
            The setting's summary (terminal speed, limits).
        t_final : float
            End of the time axis [s].

        Returns
        -------
        bytes
            The PNG file.
        """
        t, lines = response.t, self.lines
        ends = np.array([0.0, t_final])
        lines["z"].set_data(t, response.z)
        lines["z_closed"].set_data(t, closed.z)
        lines["w"].set_data(t, response.w)
        lines["w_closed"].set_data(t, closed.w)
        run = summary.closed_form
        lines["terminal"].set_data(ends, np.full(2, math.copysign(run.terminal_speed, run.net_force)))
        v_max, u_max = summary.vehicle.speed_max, response.vehicle.thrust_max
        lines["limit+"].set_data(ends, np.full(2, v_max))
        lines["limit-"].set_data(ends, np.full(2, -v_max))
        lines["u"].set_data(t, response.u)
        lines["u_max+"].set_data(ends, np.full(2, u_max))
        lines["u_max-"].set_data(ends, np.full(2, -u_max))
        ax_z, ax_w, ax_u = self.axes
        ax_z.set_xlim(0.0, t_final)
        deepest = float(np.max(np.abs(response.z)))
        reach = nice_up(1.02 * deepest) if deepest > 0 else 1.0
        ax_z.set_ylim(reach if response.z[-1] >= 0 else 0.04 * reach, -0.04 * reach if response.z[-1] >= 0 else -reach)
        w_max = 1.06 * max(summary.full_thrust_speed, run.terminal_speed, v_max)
        ax_w.set_ylim(-w_max, w_max)
        ax_u.set_ylim(-1.12 * u_max, 1.12 * u_max)
        self.canvas.draw()
        return encode_png(np.asarray(self.canvas.buffer_rgba()))


class OpenLoopLab(Lab):
    """The open-loop lab (`rovlib.labs.open_loop_lab`): a constant thrust from rest, simulated and in closed form.

    Parameters
    ----------
    vehicle : Vehicle or str, optional
        Initial vehicle; default SIRI.

    Attributes
    ----------
    closed_form : Response or None
        The closed-form run on the simulated run's grid; None after an infeasible setting.
    summary : OpenLoopSummary or None
        Terminal speed, t95 and whether the speed limit is reachable (`rovlib.labs.open_loop.open_loop_summary`).
    gap : float
        Largest ``|w_simulated - w_closed_form|`` of the latest run [m/s]; NaN after an infeasible setting.

    Notes
    -----
    The attributes of `rovlib.labs.Lab` hold as there, except that the open loop meets no specification: `metrics`
    and `plant_metrics` stay empty, `passed` is False and `poles` None.
    """

    def __init__(self, vehicle="SIRI") -> None:
        self.closed_form = self.summary = None
        self.gap = math.nan
        self._figure: OpenLoopFigure | None = None
        super().__init__(open_loop.OPEN_LOOP_LAB, vehicle)

    def run(self) -> None:
        """Run the lab at the controls' current values (setting a control does this already)."""
        values = self.values
        self.design = self.controller = self.t_final = self.response = self.closed_form = self.summary = None
        self.responses, self.gap, self.message = (), math.nan, ""
        try:
            design = self.settings.design(**values)
        except ValueError as err:
            self._show(f"Infeasible setting: {err}. The figure still shows the last feasible setting.")
            return
        self.design = design
        self.controller, self.t_final = design
        self.response = simulate(design.plants[0], design.controller, design.reference, design.t_final,
                                 dt=design.dt, disturbance=design.disturbances[0])
        self.closed_form = open_loop.closed_form_response(design, self.response)
        self.summary = open_loop.open_loop_summary(design)
        self.responses = (self.response, self.closed_form)
        self.gap = float(np.max(np.abs(self.response.w - self.closed_form.w)))
        if self._figure is None:
            self._figure = OpenLoopFigure()
        self.image.value = self._figure.render(self.response, self.closed_form, self.summary, self.t_final)
        self._show("")

    def _show(self, message: str) -> None:
        self.message = message
        if self.summary is None:
            self.readout.value = f'<p style="color:{ERROR_COLOR}"><b>{html.escape(message)}</b></p>'
            return
        verdict = open_loop.verdict_text(self.summary, self.t_final)
        self.readout.value = (f"<p><b>{html.escape(verdict)}</b></p><p>Applied thrust "
                              f"{self.summary.closed_form.thrust:.1f} N, disturbance "
                              f"{self.summary.closed_form.disturbance:.1f} N, run {self.t_final:g} s; "
                              f"rovlib.simulate against the closed form: largest speed gap {self.gap:.1e} m/s.</p>")
