"""Figures for the book: responses with their limits, the Ziegler-Nichols tangent, poles and the block diagram.

Colours follow the Okabe-Ito palette, which colour-blind readers can tell apart, and every limit is drawn with a
line style as well as a colour. Depth axes point down, as depth does.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import FancyBboxPatch

from ._validate import finite_array, instance, mapping, number, sequence_of, text
from .designs import ZieglerNichols
from .metrics import StepMetrics
from .simulation import Response

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .mpc import PredictedPlan
    from .twodof import TwoDofDesign

__all__ = ["COLORS", "STYLE", "ResponseFigure", "plot_response", "plot_responses", "plot_zn_tangent",
           "plot_poles", "plot_block_diagram", "plot_open_loop", "plot_metric_sweep", "plot_tracking",
           "plot_margin_frontier", "plot_plan"]

COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")
"""Okabe-Ito colours, blue first."""

LINESTYLES = ("-", "--", "-.", ":")

STYLE = {
    "figure.dpi": 80, "savefig.dpi": 80, "figure.figsize": (7.5, 4.5), "font.size": 10,
    "axes.prop_cycle": plt.cycler(color=COLORS[:6]), "axes.grid": True, "grid.alpha": 0.3,
    "legend.fontsize": 8.5, "legend.framealpha": 0.9,
}
"""Matplotlib settings of the book's figures: modest dpi, colour-blind-safe cycle."""

LIMIT = {"color": "#555555", "linestyle": (0, (5, 3)), "linewidth": 1.0}
SATURATION = {"color": COLORS[1], "alpha": 0.15, "linewidth": 0}


def _subplots(nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float], **kwargs) -> tuple[Figure, Axes]:
    """A new pyplot figure with the book's `STYLE`, like ``plt.subplots``.

    The figure is created outside the style's ``rc_context`` and only its axes inside: pyplot loads its backend
    with the first figure, and in Jupyter loading the inline backend switches interactive mode on; inside the
    context, leaving it would switch interactive mode off again and no later figure of the session would show.
    """
    fig = plt.figure(figsize=figsize, dpi=STYLE["figure.dpi"], layout="constrained")
    with plt.rc_context(STYLE):
        axes = fig.subplots(nrows, ncols, **kwargs)
    return fig, axes


@dataclass
class ResponseFigure:
    """A three-panel response figure (depth, speed, thrust) whose lines can be updated in place.

    Attributes
    ----------
    fig : matplotlib.figure.Figure
    axes : ndarray of Axes
        Depth, vertical speed and thrust axes.
    lines : dict
        Line artists by name, for `update`.
    """

    fig: Figure
    axes: np.ndarray
    lines: dict = field(default_factory=dict)

    def update(self, response: Response, limits: tuple | None = None) -> None:
        """Redraw with a new response: line data, limit lines, shading and axis ranges.

        Parameters
        ----------
        response : Response
            The new response; its vehicle's limits replace the old ones.
        limits : tuple, optional
            ``(xlim, zlim, wlim, ulim)``, each a ``(low, high)`` pair passed to ``set_xlim`` / ``set_ylim``
            (``zlim`` as ``(bottom, top)``, so a depth axis pointing down has ``bottom > top``). Default: fit the
            data and the vehicle's limits.
        """
        _fill_response(self, response, label=None, color=COLORS[0], first=False, limits=limits)


def _new_response_figure(title: str | None) -> ResponseFigure:
    fig, axes = _subplots(3, 1, sharex=True, figsize=(7.5, 6.0))
    axes[0].set_ylabel("depth z [m]\n(positive down)")
    axes[0].invert_yaxis()
    axes[1].set_ylabel("speed z' [m/s]")
    axes[2].set_ylabel("thrust u [N]")
    axes[2].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=11)
    return ResponseFigure(fig=fig, axes=axes)


def _fill_response(figure: ResponseFigure, response: Response, label, color, first: bool, linestyle="-",
                   limits: tuple | None = None) -> None:
    ax_z, ax_w, ax_u = figure.axes
    t, vehicle = response.t, response.vehicle
    lines = figure.lines
    if "r" not in lines:
        lines["r"], = ax_z.plot(t, response.r, color=COLORS[6], linestyle=(0, (2, 2)), linewidth=1.0,
                                label="reference r")
        for sign, key in ((1, "w+"), (-1, "w-")):
            lines[key] = ax_w.axhline(sign * vehicle.speed_max, **LIMIT, label="speed limit" if sign > 0 else None)
        for sign, key in ((1, "u+"), (-1, "u-")):
            lines[key] = ax_u.axhline(sign * vehicle.thrust_max, color=COLORS[1], linestyle="-.", linewidth=1.0,
                                      label="thrust limit" if sign > 0 else None)
    if first or "z" not in lines:
        if response.sample_time is not None and np.any(response.z_measured != response.z):
            ax_z.plot(t, response.z_measured, ".", color=COLORS[5], markersize=1.5, alpha=0.5,
                      label="measured depth", zorder=1)
        lines["z"], = ax_z.plot(t, response.z, color=color, linestyle=linestyle, linewidth=1.6,
                                label=label or "depth z", zorder=3)
        lines["w"], = ax_w.plot(t, response.w, color=color, linestyle=linestyle, linewidth=1.4, label=label)
        lines["u"], = ax_u.plot(t, response.u, color=color, linestyle=linestyle, linewidth=1.4,
                                label=label or "applied thrust")
    else:
        lines["r"].set_data(t, response.r)
        lines["z"].set_data(t, response.z)
        lines["w"].set_data(t, response.w)
        lines["u"].set_data(t, response.u)
        for key, value in (("w+", vehicle.speed_max), ("w-", -vehicle.speed_max),
                           ("u+", vehicle.thrust_max), ("u-", -vehicle.thrust_max)):
            lines[key].set_ydata([value, value])
    if "shade" in lines:
        lines.pop("shade").remove()
    saturated = np.abs(response.u_cmd) > vehicle.thrust_max
    lines["shade"] = ax_u.fill_between(t, -vehicle.thrust_max, vehicle.thrust_max, where=saturated, **SATURATION,
                                       label="saturated" if saturated.any() else None, step="mid")
    if limits is not None:
        xlim, *ylims = limits
        if tuple(ax_z.get_xlim()) != tuple(xlim):
            ax_z.set_xlim(*xlim)
        for ax, ylim in zip(figure.axes, ylims):
            if tuple(ax.get_ylim()) != tuple(ylim):
                ax.set_ylim(*ylim)
        return
    ax_z.set_xlim(t[0], t[-1])
    _autoscale(ax_z, [response.z, response.r], invert=True)
    _autoscale(ax_w, [response.w, [vehicle.speed_max, -vehicle.speed_max]])
    _autoscale(ax_u, [response.u, [vehicle.thrust_max, -vehicle.thrust_max]])


def _autoscale(ax, series, invert: bool = False) -> None:
    values = np.concatenate([np.ravel(s) for s in series])
    low, high = float(np.min(values)), float(np.max(values))
    pad = 0.08 * (high - low or 1.0)
    ax.set_ylim((high + pad, low - pad) if invert else (low - pad, high + pad))


def _legends(figure: ResponseFigure) -> None:
    for ax in figure.axes:
        handles, labels = ax.get_legend_handles_labels()
        if handles:
            ax.legend(loc="best")


def plot_response(response: Response, *, label: str | None = None, title: str | None = None) -> ResponseFigure:
    """Plot depth, vertical speed and thrust of one response against the vehicle's limits.

    The speed panel draws ``+-speed_max`` dashed; the thrust panel draws ``+-thrust_max`` dash-dotted and shades
    the times when the command exceeds it (the thrust is saturated).

    Parameters
    ----------
    response : Response
        A simulated response.
    label : str, optional
        Legend label of the response.
    title : str, optional
        Figure title.

    Returns
    -------
    ResponseFigure
    """
    instance("response", response, Response, "a Response (from rl.simulate)")
    text("label", label, optional=True)
    text("title", title, optional=True)
    figure = _new_response_figure(title)
    _fill_response(figure, response, label=label, color=COLORS[0], first=True)
    _legends(figure)
    return figure


def plot_responses(responses: Sequence[Response], labels: Sequence[str], *,
                   title: str | None = None) -> ResponseFigure:
    """Overlay several responses of the same vehicle, each with its own colour and line style.

    The depth panel's legend names the responses; the speed and thrust panels keep the same colours and list only
    their limits.

    Parameters
    ----------
    responses : sequence of Response
        Responses on the same vehicle.
    labels : sequence of str
        One legend label per response.
    title : str, optional
        Figure title.

    Returns
    -------
    ResponseFigure

    Raises
    ------
    ValueError
        If `responses` and `labels` differ in length, or `responses` is empty.
    """
    sequence_of("responses", responses, Response, "Response")
    sequence_of("labels", labels, str, "str")
    text("title", title, optional=True)
    if len(responses) != len(labels) or not responses:
        raise ValueError("responses and labels must be non-empty and of the same length")
    figure = _new_response_figure(title)
    ax_z, ax_w, ax_u = figure.axes
    for k, (response, label) in enumerate(zip(responses, labels)):
        style = {"color": COLORS[k % 6], "linestyle": LINESTYLES[k % 4]}
        if k == 0:
            _fill_response(figure, response, label=label, color=style["color"], first=True)
            figure.lines["w"].set_label("_nolegend_")
            figure.lines["u"].set_label("_nolegend_")
            continue
        ax_z.plot(response.t, response.z, linewidth=1.6, label=label, **style)
        ax_w.plot(response.t, response.w, linewidth=1.4, **style)
        ax_u.plot(response.t, response.u, linewidth=1.4, **style)
    _autoscale(ax_z, [r.z for r in responses] + [responses[0].r], invert=True)
    _autoscale(ax_w, [r.w for r in responses] + [[responses[0].vehicle.speed_max, -responses[0].vehicle.speed_max]])
    _autoscale(ax_u, [r.u for r in responses] + [[responses[0].vehicle.thrust_max, -responses[0].vehicle.thrust_max]])
    _legends(figure)
    return figure


def plot_zn_tangent(zn: ZieglerNichols, *, title: str | None = None):
    """Plot the step response read by Ziegler-Nichols with its inflection tangent, L and T marked.

    Parameters
    ----------
    zn : ZieglerNichols
        Result of `rovlib.ziegler_nichols`.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    instance("zn", zn, ZieglerNichols, "a ZieglerNichols (from rl.ziegler_nichols)")
    text("title", title, optional=True)
    fig, ax = _subplots(figsize=(7.5, 4.0))
    ax.plot(zn.time, zn.output, color=COLORS[0], linewidth=1.8, label="unit step response")
    tangent_t = np.array([zn.L, zn.L + zn.T])
    ax.plot(tangent_t, zn.slope * (tangent_t - zn.t_inflection) + zn.y_inflection, color=COLORS[1],
            linestyle="--", linewidth=1.4, label="tangent at the inflection")
    ax.plot([zn.t_inflection], [zn.y_inflection], "o", color=COLORS[1], label="inflection point")
    ax.axhline(zn.K, **LIMIT, label=f"process gain K = {zn.K:.3g} m/N")
    ax.annotate("", xy=(zn.L, 0.08 * zn.K), xytext=(0, 0.08 * zn.K), arrowprops={"arrowstyle": "<->"})
    ax.text(zn.L / 2, 0.11 * zn.K, "L", ha="center")
    ax.annotate("", xy=(zn.L + zn.T, 0.92 * zn.K), xytext=(zn.L, 0.92 * zn.K), arrowprops={"arrowstyle": "<->"})
    ax.text(zn.L + zn.T / 2, 0.95 * zn.K, "T", ha="center")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("depth per newton [m/N]")
    ax.set_ylim(0, 1.1 * zn.K)
    ax.set_xlim(0, zn.time[-1])
    ax.legend(loc="lower right")
    if title:
        ax.set_title(title)
    return fig


def plot_poles(poles: dict, *, title: str | None = None):
    """Plot sets of poles in the complex plane, one marker per set.

    Parameters
    ----------
    poles : dict of str to array_like
        Label to poles [1/s].
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    for name, values in mapping("poles", poles, "arrays of poles").items():
        finite_array(f"poles[{name!r}]", values, dtype=complex)
    text("title", title, optional=True)
    markers = ("x", "o", "s", "^", "D")
    fig, ax = _subplots(figsize=(6.5, 3.5))
    for k, (label, values) in enumerate(poles.items()):
        values = np.atleast_1d(np.asarray(values, dtype=complex))
        ax.plot(values.real, values.imag, markers[k % 5], color=COLORS[k % 6], markersize=8, label=label,
                markerfacecolor="none" if markers[k % 5] != "x" else None, markeredgewidth=1.6)
    ax.axvline(0, color="black", linewidth=0.8)
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [1/s]")
    ax.legend(loc="best")
    if title:
        ax.set_title(title)
    return fig


def plot_block_diagram():
    """Draw the control architecture (the paper's Figure 1, signs corrected).

    The reference r and the measured depth and speed feed both the FLC and the outer loop; their thrusts add,
    the sum saturates at ``+-thrust_max`` and drives the heave dynamics.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _subplots(figsize=(8.0, 3.2))
    ax.set_xlim(0, 10.4)
    ax.set_ylim(0, 4)
    ax.axis("off")

    def box(x, y, width, text):
        ax.add_patch(FancyBboxPatch((x - width / 2, y - 0.45), width, 0.9, boxstyle="round,pad=0.05",
                                    facecolor="#E8F1F8", edgecolor=COLORS[0]))
        ax.text(x, y, text, ha="center", va="center", fontsize=8)

    def arrow(start, end, text=None, offset=(0.0, 0.12)):
        ax.annotate("", xy=end, xytext=start, arrowprops={"arrowstyle": "->", "color": "black"})
        if text:
            ax.text((start[0] + end[0]) / 2 + offset[0], (start[1] + end[1]) / 2 + offset[1], text,
                    ha="center", fontsize=9)

    box(2.6, 3.0, 2.4, "outer loop\nPID or state feedback")
    box(2.6, 1.4, 2.4, "FLC\n$\\hat c z'|z'| + \\hat m(\\ddot r + 2\\lambda\\dot e + \\lambda^2 e)$")
    box(6.3, 2.2, 1.5, "saturation\n$\\pm$thrust_max")
    box(8.55, 2.2, 2.2, "ROV heave\n$m\\ddot z + c\\dot z|\\dot z| + d = u$")
    ax.add_patch(plt.Circle((4.75, 2.2), 0.18, facecolor="white", edgecolor="black"))
    ax.text(4.75, 2.2, "+", ha="center", va="center", fontsize=10)
    ax.text(0.15, 2.2, "r", fontsize=11, va="center")
    ax.plot([0.35, 0.8], [2.2, 2.2], color="black", linewidth=1)
    ax.plot([0.8, 0.8], [1.55, 3.15], color="black", linewidth=1)
    arrow((0.8, 3.15), (1.38, 3.15))
    arrow((0.8, 1.55), (1.38, 1.55))
    arrow((3.82, 3.0), (4.62, 2.33), "v", offset=(0.05, 0.2))
    arrow((3.82, 1.4), (4.62, 2.07), "$u_{FL}$", offset=(0.1, -0.35))
    arrow((4.93, 2.2), (5.53, 2.2))
    arrow((7.07, 2.2), (7.43, 2.2), "u", offset=(0.0, 0.15))
    arrow((9.67, 2.2), (10.35, 2.2), "z", offset=(0.0, 0.15))
    ax.plot([10.0, 10.0, 1.1, 1.1], [2.2, 0.35, 0.35, 2.85], color="black", linewidth=1)
    arrow((1.1, 2.85), (1.38, 2.85))
    arrow((1.1, 1.25), (1.38, 1.25))
    ax.text(5.5, 0.5, "measured $z$, $\\dot z$;   $e = r - z$", fontsize=8.5, ha="center")
    return fig


def plot_open_loop(responses: Sequence[Response], *, title: str | None = None):
    """Plot open-loop speed responses of several vehicles with their terminal speeds and speed limits.

    Each vehicle gets one colour. Its speed is a solid line; its terminal speed ``sqrt(|u|/c)`` (from the final
    applied thrust) is dotted and its speed limit dashed, so the three can be told apart without colour.

    Parameters
    ----------
    responses : sequence of Response
        Open-loop responses (e.g. `rovlib.OpenLoop` at full thrust), one per vehicle.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If `responses` is empty.
    """
    sequence_of("responses", responses, Response, "Response")
    text("title", title, optional=True)
    if not responses:
        raise ValueError("responses must hold at least one Response")
    fig, ax = _subplots(figsize=(7.5, 4.2))
    t_end = max(float(r.t[-1]) for r in responses)
    for k, response in enumerate(responses):
        vehicle, color = response.vehicle, COLORS[k % 6]
        terminal = float(np.sqrt(abs(response.u[-1]) / vehicle.drag))
        ax.plot(response.t, response.w, color=color, linestyle="-", linewidth=1.8, label=f"{vehicle.name} speed")
        ax.axhline(terminal, color=color, linestyle=":", linewidth=1.4,
                   label=f"{vehicle.name} terminal speed {terminal:.2f} m/s")
        ax.axhline(vehicle.speed_max, color=color, linestyle=(0, (6, 3)), linewidth=1.2,
                   label=f"{vehicle.name} speed limit {vehicle.speed_max:.2f} m/s")
    ax.set_xlim(0.0, t_end)
    ax.set_ylim(0.0, 1.1 * max(max(r.vehicle.speed_max, float(np.max(r.w))) for r in responses))
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("speed z' [m/s] (positive down)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=len(responses), fontsize=7.5)
    if title:
        ax.set_title(title)
    return fig


def plot_metric_sweep(parameters, metrics: Sequence[StepMetrics], *, xlabel: str, thrust_max: float | None = None,
                      title: str | None = None):
    """Plot step metrics against a design parameter: settling time, overshoot, peak thrust, saturated time.

    Parameters
    ----------
    parameters : array_like
        The scanned parameter, one value per entry of `metrics`.
    metrics : sequence of StepMetrics
        Metrics of each scanned design (e.g. ``[c.metrics for c in tuning.candidates]``).
    xlabel : str
        Label of the parameter axis.
    thrust_max : float, optional
        The vehicle's thrust limit [N], drawn in the peak-thrust panel.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Four panels sharing the parameter axis; unsettled runs leave gaps in the settling-time panel.

    Raises
    ------
    ValueError
        If `parameters` and `metrics` differ in length or are empty.
    """
    values = finite_array("parameters", parameters, ravel=True)
    if len(sequence_of("metrics", metrics, StepMetrics, "StepMetrics")) != values.size:
        raise ValueError(f"parameters and metrics must have the same length; got {values.size} and "
                         f"{len(metrics)}")
    text("xlabel", xlabel)
    if thrust_max is not None:
        number("thrust_max", thrust_max, "N", low=0.0, low_open=True)
    text("title", title, optional=True)
    x = np.ravel(np.asarray(parameters, dtype=float))
    if len(x) != len(metrics) or len(x) == 0:
        raise ValueError("parameters and metrics must be non-empty and of the same length")
    settling = [m.settling_time for m in metrics]
    panels = (("settling time [s]", settling), ("overshoot [%]", [m.overshoot_pct for m in metrics]),
              ("peak thrust [N]", [m.peak_thrust for m in metrics]),
              ("saturated time [%]", [100 * m.saturated_fraction for m in metrics]))
    fig, axes = _subplots(2, 2, sharex=True, figsize=(7.5, 4.8))
    for k, (ax, (label, values)) in enumerate(zip(axes.flat, panels)):
        ax.plot(x, values, marker="o", markersize=4, color=COLORS[k], linestyle=LINESTYLES[k % 4])
        ax.set_ylabel(label)
    if thrust_max is not None:
        axes[1, 0].axhline(thrust_max, **LIMIT, label="thrust limit")
        axes[1, 0].legend(loc="best")
    axes[0, 1].axhline(1.0, **LIMIT, label="1 % specification")
    axes[0, 1].legend(loc="best")
    for ax in axes[1]:
        ax.set_xlabel(xlabel)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def plot_tracking(responses: dict, *, title: str | None = None):
    """Depth and thrust of several designs on several vehicles, one column per vehicle (the paper's Figure 2).

    Parameters
    ----------
    responses : dict
        ``{vehicle name: {design label: Response}}``; every column shares the reference of its first response.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows: depth (axis pointing down, reference dotted) and applied thrust with the thrust limits.

    Raises
    ------
    ValueError
        If `responses` is empty or a vehicle has no responses.
    """
    for name, runs in mapping("responses", responses, "mappings of labels to Responses").items():
        for label, run in mapping(f"responses[{name!r}]", runs, "Responses").items():
            instance(f"responses[{name!r}][{label!r}]", run, Response, "a Response")
    text("title", title, optional=True)
    if not responses or any(not runs for runs in responses.values()):
        raise ValueError("responses must map each vehicle name to a non-empty {label: Response}")
    fig, axes = _subplots(2, len(responses), sharex=True, squeeze=False, figsize=(7.5, 4.8))
    for j, (name, runs) in enumerate(responses.items()):
        ax_z, ax_u = axes[0, j], axes[1, j]
        first = next(iter(runs.values()))
        for k, (label, response) in enumerate(runs.items()):
            style = {"color": COLORS[k % 6], "linestyle": LINESTYLES[k % 4], "linewidth": 1.2}
            ax_z.plot(response.t, response.z, label=label, **style)
            ax_u.plot(response.t, response.u, **style)
        ax_z.plot(first.t, first.r, color=COLORS[6], linestyle=":", linewidth=1.0, label="reference")
        for sign in (1, -1):
            ax_u.axhline(sign * first.vehicle.thrust_max, color=COLORS[1], linestyle="-.", linewidth=0.9)
        ax_z.invert_yaxis()
        ax_z.set_title(name, fontsize=10)
        ax_u.set_xlabel("time t [s]")
        ax_z.set_xlim(first.t[0], first.t[-1])
    axes[0, 0].set_ylabel("depth z [m]")
    axes[1, 0].set_ylabel("thrust u [N]")
    axes[0, 0].legend(loc="lower right", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def plot_margin_frontier(frontier: Sequence[TwoDofDesign], *, best: TwoDofDesign | None = None,
                         search_cap: float | None = None, title: str | None = None):
    """Plot the frontier of feasible 2-DOF margins and the worst settling ratio along it.

    Parameters
    ----------
    frontier : sequence of TwoDofDesign
        The designs of `rovlib.margin_frontier` (or any designs), one per thrust margin.
    best : TwoDofDesign, optional
        A design to mark in both panels (e.g. `rovlib.fastest_design`'s).
    search_cap : float, optional
        Largest thrust margin the search tried, drawn as a vertical line.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the smallest feasible speed margin against the thrust margin, the feasible region (above) shaded.
        Right: the worst ``t_s / T_min`` of those designs against the thrust margin.

    Raises
    ------
    ValueError
        If `frontier` is empty.
    """
    for name, design in [*((f"frontier[{i}]", d) for i, d in enumerate(sequence_of(
            "frontier", frontier, object, "TwoDofDesign"))), *((("best", best),) if best is not None else ())]:
        if not all(hasattr(design, a) for a in ("thrust_margin", "speed_margin", "settling_ratio")):
            raise TypeError(f"{name} must be a TwoDofDesign (its margins and settling ratio); got {design!r}")
    if search_cap is not None:
        number("search_cap", search_cap, "fraction", low=0.0)
    text("title", title, optional=True)
    if not frontier:
        raise ValueError("frontier must be a non-empty sequence of TwoDofDesign")
    thrust = np.array([d.thrust_margin for d in frontier])
    speed = np.array([d.speed_margin for d in frontier])
    ratio = np.array([np.nan if d.settling_ratio is None else d.settling_ratio for d in frontier])
    fig, (ax_m, ax_r) = _subplots(1, 2, sharex=True, figsize=(7.5, 3.4))
    top = max(float(speed.max()) * 1.4, float(speed.max()) + 0.02)
    ax_m.fill_between(thrust, speed, top, step="mid", color=COLORS[2], alpha=0.15, linewidth=0,
                      label="feasible: every plant meets the spec")
    ax_m.plot(thrust, speed, marker="o", markersize=4, color=COLORS[0], drawstyle="steps-mid",
              label="smallest feasible speed margin")
    ax_r.plot(thrust, ratio, marker="o", markersize=4, color=COLORS[0], label="worst t_s / T_min on the frontier")
    if best is not None:
        for ax, y in ((ax_m, best.speed_margin), (ax_r, best.settling_ratio)):
            ax.plot([best.thrust_margin], [y], marker="*", markersize=13, color=COLORS[1], linestyle="none",
                    label="fastest design")
    if search_cap is not None:
        for ax in (ax_m, ax_r):
            ax.axvline(search_cap, **LIMIT, label="end of the search")
    ax_m.set_ylim(0.0, top)
    ax_m.set_xlabel("thrust margin")
    ax_m.set_ylabel("speed margin")
    ax_r.set_xlabel("thrust margin")
    ax_r.set_ylabel("worst t_s / T_min")
    ax_m.legend(loc="upper right", fontsize=7)
    ax_r.legend(loc="upper right", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


BAND = {"color": "#555555", "alpha": 0.12, "linewidth": 0}
"""Shading of what a constraint forbids (beyond a limit) in `plot_plan`."""


def plot_plan(response: Response, plan: PredictedPlan | None, *, limits: tuple | None = None,
              previous: Response | None = None, pinned: Response | None = None, title: str | None = None,
              tightened: tuple | None = None) -> ResponseFigure:
    """A model predictive closed loop with the plan it made at one sample, and its constraints as bands.

    The closed loop is drawn solid, the plan (`rovlib.mpc.predicted_plan`) dashed with a marker at each sample,
    from the sample it was made at; the regions beyond the speed and thrust limits are shaded grey, and a
    tightened design's limits (`tightened`) are drawn dotted. A previous run is drawn faint and a pinned one in
    black, as the labs do.

    Parameters
    ----------
    response : Response
        The closed loop (`rovlib.simulate` of a `rovlib.ModelPredictive`).
    plan : PredictedPlan or None
        The plan to draw; None for none.
    limits : tuple, optional
        ``(xlim, zlim, wlim, ulim)`` as in `ResponseFigure.update`; default: fit the data and the limits.
    previous, pinned : Response, optional
        A faint earlier run and a pinned one.
    title : str, optional
        Figure title.
    tightened : tuple, optional
        ``(speed [m/s], thrust [N])``: the limits a tightened plan keeps, drawn dotted; default none.

    Returns
    -------
    ResponseFigure
    """
    from .mpc import PredictedPlan

    instance("response", response, Response, "a Response (from rl.simulate)")
    if plan is not None:
        instance("plan", plan, PredictedPlan, "a PredictedPlan (rovlib.mpc.predicted_plan) or None")
    for name, value in (("previous", previous), ("pinned", pinned)):
        if value is not None:
            instance(name, value, Response, "a Response or None")
    text("title", title, optional=True)
    if limits is not None:
        limits = tuple(finite_array("limits", limits, (4, 2)).tolist())
    if tightened is not None:
        tightened = tuple(finite_array("tightened", tightened, (2,)).tolist())
    figure = _new_response_figure(title)
    ax_z, ax_w, ax_u = figure.axes
    vehicle = response.vehicle
    ends = (0.0, float(response.t[-1]) if limits is None else limits[0][1])
    for ax, limit in ((ax_w, vehicle.speed_max), (ax_u, vehicle.thrust_max)):
        for sign in (1, -1):
            ax.fill_between(ends, sign * limit, sign * 1e3 * limit, **BAND,
                            label="beyond the limit" if sign > 0 and ax is ax_w else None)
    if tightened is not None:
        for ax, limit in ((ax_w, tightened[0]), (ax_u, tightened[1])):
            for sign in (1, -1):
                ax.plot(ends, (sign * limit,) * 2, color=COLORS[3], linestyle=":", linewidth=1.2,
                        label="tightened limit" if sign > 0 else None)
    for run, style, label in ((previous, {"color": COLORS[0], "alpha": 0.3}, "previous run"),
                              (pinned, {"color": COLORS[6], "alpha": 0.8}, "pinned run")):
        if run is not None:
            ax_z.plot(run.t, run.z, linewidth=1.2, label=label, **style)
            ax_w.plot(run.t, run.w, linewidth=1.0, **style)
            ax_u.plot(run.t, run.u, linewidth=1.0, **style)
    _fill_response(figure, response, label="closed loop", color=COLORS[0], first=True, limits=limits)
    if plan is not None:
        style = {"color": COLORS[1], "linestyle": "--", "marker": ".", "markersize": 4, "linewidth": 1.3}
        ax_z.plot(plan.t, plan.z, label=f"plan made at t = {plan.t[0]:.1f} s", **style)
        ax_w.plot(plan.t, plan.w, **style)
        ax_u.step(plan.t, np.append(plan.u, plan.u[-1]), where="post", color=COLORS[1], linestyle="--",
                  linewidth=1.3)
    if limits is None:
        _autoscale(ax_w, [response.w, [vehicle.speed_max, -vehicle.speed_max]])
        _autoscale(ax_u, [response.u, [vehicle.thrust_max, -vehicle.thrust_max]])
        ax_z.set_xlim(0.0, max(float(response.t[-1]), float(plan.t[-1]) if plan is not None else 0.0))
    _legends(figure)
    return figure
