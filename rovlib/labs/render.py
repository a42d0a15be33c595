"""Drawing a lab: the figure, its axis limits, and a blitting renderer that turns a response into PNG bytes.

A new three-panel figure costs far more to build and render than a simulation (about 160 ms against a few ms), and
most of a full redraw goes on tick labels and legends, which do not change while a slider moves. A lab therefore
builds its figure once and, on each change, updates the line data in place (`rovlib.plotting.ResponseFigure.update`),
snaps the axis limits to a short ladder of round values (`axis_limits`), and *blits*: the figure without its
moving lines (axes, ticks, labels, legend, limit lines) is rendered once per distinct set of limits and cached; a
change restores that background and draws only the moving artists (reference, depth, speed, thrust, saturation
shading, and the runs on further plants a lab compares) before encoding the pixels as PNG with Pillow
(`encode_png`). Snapped limits also keep the axes still
while a slider is dragged, which makes changes easier to see. ``bench/labs.py`` measures the result in a real
kernel.
"""

from __future__ import annotations

import io
import math
from collections import OrderedDict
from typing import TYPE_CHECKING, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.patches import Patch
from matplotlib.transforms import Bbox
from PIL import Image

from .. import plotting
from .._validate import instance, number, positive, sequence_of, text
from ..simulation import Response

if TYPE_CHECKING:
    from matplotlib.text import Text

__all__ = ["nice_up", "axis_limits", "encode_png", "LabFigure", "Renderer"]

_NICE = (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)
_BACKGROUNDS = 24
_MOVING = ("shade", "r", "z", "w", "u")


def nice_up(value: float) -> float:
    """Smallest round number (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten) >= `value`.

    Parameters
    ----------
    value : float
        A number > 0.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If `value` is not a finite number > 0.

    Examples
    --------
    >>> nice_up(8.2), nice_up(0.031), nice_up(400.0)
    (10.0, 0.04, 400.0)
    """
    if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value) and value > 0):
        raise ValueError(f"value must be a finite number > 0; got {value!r}")
    exponent = math.floor(math.log10(value))
    mantissa = value / 10.0**exponent
    return next(n for n in _NICE if n >= mantissa * (1 - 1e-12)) * 10.0**exponent


def axis_limits(responses: Sequence[Response], t_final: float) -> tuple:
    """Axis limits ``(xlim, zlim, wlim, ulim)`` that depend on as little as possible, so the axes stay still.

    Speed and thrust axes are fixed per vehicle: the thrust is clipped at ``+-thrust_max``, and from rest a clipped
    thrust can never push the speed past the terminal speed ``sqrt(thrust_max/c)``, so ``+-max(terminal speed,
    speed_max)`` holds every response. The depth axis (pointing down) spans the surface to the next round depth
    (`nice_up`) below the deepest point, at most five step sizes (deeper excursions of an unstable loop are
    clipped), and goes above the surface only when the vehicle rises above it.

    Parameters
    ----------
    responses : sequence of Response
        Responses of one vehicle that share the axes.
    t_final : float
        End of the time axis [s].

    Returns
    -------
    tuple
        ``((0, t_final), (z_bottom, z_top), (-w, w), (-u, u))`` [s, m, m/s, N]; ``z_bottom > z_top`` because
        depth points down.
    """
    sequence_of("responses", responses, Response, "Response")
    positive("t_final", t_final, "s")
    vehicle = responses[0].vehicle
    step = max(float(np.max(np.abs(r.r))) for r in responses) or 1.0
    deepest = max(step, max(float(np.max(r.z)) for r in responses))
    highest = -min(float(np.min(r.z)) for r in responses)
    z_high = min(nice_up(1.02 * deepest), nice_up(5.0 * step))
    z_low = -min(nice_up(1.02 * highest), nice_up(2.0 * step)) if highest > 0.02 * step else 0.0
    w_max = 1.06 * max(vehicle.terminal_speed, vehicle.speed_max)
    u_max = 1.12 * vehicle.thrust_max
    z_pad = 0.04 * (z_high - z_low)
    return ((0.0, t_final), (z_high + z_pad, z_low - z_pad), (-w_max, w_max), (-u_max, u_max))


def encode_png(rgba: np.ndarray) -> bytes:
    """Encode an RGBA pixel array as an RGB PNG with Pillow, at zlib's fastest level (line art compresses well).

    Parameters
    ----------
    rgba : ndarray of uint8, shape (height, width, 4)
        Pixels, e.g. ``numpy.asarray(canvas.buffer_rgba())``.

    Returns
    -------
    bytes
        The PNG file.
    """
    instance("rgba", rgba, np.ndarray, "an array of shape (height, width, 4) of uint8")
    if rgba.ndim != 3 or rgba.shape[2] != 4 or rgba.dtype != np.uint8 or 0 in rgba.shape:
        raise ValueError(f"rgba must be an array of shape (height, width, 4) of uint8; got shape {rgba.shape}, "
                         f"{rgba.dtype}")
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba[:, :, :3])).save(buffer, format="PNG", compress_level=1)
    return buffer.getvalue()


def _runs(responses: Response | Sequence[Response]) -> tuple[Response, ...]:
    if isinstance(responses, Response):
        return (responses,)
    return sequence_of("response", responses, Response, "Response")


class LabFigure:
    """A lab's `rovlib.plotting.ResponseFigure` with one legend above the panels and a title it can change.

    Parameters
    ----------
    response : Response or sequence of Response
        The first response drawn, or one per plant of a lab that compares plants (the first is the nominal one,
        drawn as `rovlib.plotting.plot_response` does; each further one gets its own colour and line style).
    title : str
        Title above the legend.
    labels : sequence of str, optional
        A legend label per response, when there are several; default none.
    top : float, optional
        Top of the panels as a fraction of the figure height; default 0.875.
    title_size : float, optional
        Font size of the title [pt]; default 11.

    Attributes
    ----------
    response_figure : rovlib.plotting.ResponseFigure
        The three panels and their lines, updated in place.
    fig : matplotlib.figure.Figure
        The figure, not registered with pyplot: the inline backend never displays it on its own.
    title : matplotlib.text.Text
        The title artist (``set_text`` changes it).
    others : list of tuple of Line2D
        The depth, speed and thrust lines of each response after the first.
    """

    def __init__(self, response: Response | Sequence[Response], title: str, labels: Sequence[str] | None = None,
                 *, top: float = 0.875, title_size: float = 11.0) -> None:
        text("title", title)
        if labels is not None:
            sequence_of("labels", labels, str, "str")
        number("top", top, low=0.0, high=1.0, low_open=True)
        positive("title_size", title_size, "pt")
        runs = _runs(response)
        several = len(runs) > 1 and labels is not None
        self.response_figure = figure = plotting.plot_response(runs[0], label=labels[0] if several else None)
        self.fig = fig = figure.fig
        plt.close(fig)
        self.others = []
        for k, run in enumerate(runs[1:], start=1):
            style = {"color": plotting.COLORS[k + 1], "linestyle": plotting.LINESTYLES[k % 4]}
            ax_z, ax_w, ax_u = figure.axes
            self.others.append((ax_z.plot(run.t, run.z, linewidth=1.6, label=labels[k] if several else None,
                                          zorder=2, **style)[0],
                                ax_w.plot(run.t, run.w, linewidth=1.4, **style)[0],
                                ax_u.plot(run.t, run.u, linewidth=1.4, **style)[0]))
        handles, seen = [], set()
        for ax in figure.axes:
            if ax.get_legend() is not None:
                ax.get_legend().remove()
            for h, label in zip(*ax.get_legend_handles_labels()):
                if label != "saturated" and label not in seen:
                    seen.add(label)
                    handles.append(h)
        handles.append(Patch(**plotting.SATURATION, label="saturated"))
        fig.set_layout_engine(None)
        fig.subplots_adjust(left=0.13, right=0.98, top=top, bottom=0.085, hspace=0.2)
        fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, top + 0.07),
                   ncol=len(handles) if len(handles) <= 7 else (len(handles) + 1) // 2, fontsize=8, frameon=False,
                   handlelength=1.8, columnspacing=1.0)
        self.title: Text = fig.suptitle(title, y=0.99, fontsize=title_size)

    @property
    def moving(self) -> list:
        """The artists that change with the response: saturation shading, reference, depth, speed, thrust (and
        the lines of the further responses)."""
        return [self.response_figure.lines[key] for key in _MOVING] + [line for lines in self.others
                                                                      for line in lines]

    def update(self, responses: Sequence[Response], limits: tuple) -> None:
        """Put new responses (as many as the figure was built with) into the lines, and set the axis limits.

        Parameters
        ----------
        responses : sequence of Response
            The first is drawn as `rovlib.plotting.ResponseFigure.update` draws it; the others into `others`. With
            several, the thrust panel shades the times when any of them saturates (they share a time grid).
        limits : tuple
            ``(xlim, zlim, wlim, ulim)`` (`axis_limits`).
        """
        self.response_figure.update(responses[0], limits)
        for run, (z, w, u) in zip(responses[1:], self.others):
            z.set_data(run.t, run.z)
            w.set_data(run.t, run.w)
            u.set_data(run.t, run.u)
        if self.others:
            lines, first = self.response_figure.lines, responses[0]
            u_max = first.vehicle.thrust_max
            saturated = np.any([np.abs(run.u_cmd) > u_max for run in responses], axis=0)
            lines.pop("shade").remove()
            lines["shade"] = self.response_figure.axes[2].fill_between(
                first.t, -u_max, u_max, where=saturated, **plotting.SATURATION, step="mid")


class Renderer:
    """Renders a lab's figure to PNG bytes by blitting over cached backgrounds (see the module notes).

    The figure is cut into horizontal bands: the legend and title on top, then one band per panel, holding the
    panel with its tick labels and axis label. Each panel's band is cached by its own limits (and the limit lines
    it shows), so a change that moves only the speed axis redraws only that panel, and a change that moves no axis
    redraws nothing but the moving artists.

    Parameters
    ----------
    response : Response or sequence of Response
        The first response, which builds the figure; or one per plant of a lab that compares plants.
    title : str
        Title of the figure.
    labels : sequence of str, optional
        Legend labels of the responses, when there are several.

    Attributes
    ----------
    figure : LabFigure
        The figure drawn.
    canvas : matplotlib.backends.backend_agg.FigureCanvasAgg
        Its canvas; ``numpy.asarray(canvas.buffer_rgba())`` holds the last rendered pixels.
    """

    def __init__(self, response: Response | Sequence[Response], title: str,
                 labels: Sequence[str] | None = None) -> None:
        text("title", title)
        if labels is not None:
            sequence_of("labels", labels, str, "str")
        self.figure = LabFigure(response, title, labels)
        fig = self.figure.fig
        self.canvas = FigureCanvasAgg(fig)
        width, height = fig.bbox.width, fig.bbox.height
        axes = self.figure.response_figure.axes
        boxes = [ax.get_position() for ax in axes]
        cuts = [1.0, boxes[0].y1 + 0.025, (boxes[0].y0 + boxes[1].y1) / 2, (boxes[1].y0 + boxes[2].y1) / 2, 0.0]
        self._bands = [Bbox.from_extents(0, low * height, width, high * height) for high, low in zip(cuts, cuts[1:])]
        self._cache: list[OrderedDict] = [OrderedDict() for _ in axes]
        self._top = None

    def render(self, response: Response | Sequence[Response], t_final: float) -> bytes:
        """Draw `response` on a time axis to `t_final` [s] and return the figure as PNG.

        Parameters
        ----------
        response : Response or sequence of Response
            The response to show, or as many as the figure was built with; the (first) vehicle sets the limit
            lines.
        t_final : float
            End of the time axis [s].

        Returns
        -------
        bytes
            The PNG file.
        """
        figure, canvas = self.figure, self.canvas
        axes = figure.response_figure.axes
        runs = _runs(response)
        limits = axis_limits(runs, t_final)
        figure.update(runs, limits)
        moving = figure.moving
        for artist in moving:
            artist.set_animated(True)
        vehicle = runs[0].vehicle
        keys = [(limits[0], limits[1]), (limits[0], limits[2], vehicle.speed_max),
                (limits[0], limits[3], vehicle.thrust_max)]
        if self._top is None:
            canvas.draw()
            self._top = canvas.copy_from_bbox(self._bands[0])
            for cache, key, band in zip(self._cache, keys, self._bands[1:]):
                cache[key] = canvas.copy_from_bbox(band)
        missing = [k for k, key in enumerate(keys) if key not in self._cache[k]]
        if missing:
            renderer = canvas.get_renderer()
            renderer.clear()
            figure.fig.patch.draw(renderer)
            for k in missing:
                axes[k].draw(renderer)
                self._cache[k][keys[k]] = canvas.copy_from_bbox(self._bands[k + 1])
                if len(self._cache[k]) > _BACKGROUNDS:
                    self._cache[k].popitem(last=False)
        canvas.restore_region(self._top)
        for cache, key in zip(self._cache, keys):
            cache.move_to_end(key)
            canvas.restore_region(cache[key])
        for artist in moving:
            artist.axes.draw_artist(artist)
        return encode_png(np.asarray(canvas.buffer_rgba()))

    def full_redraw(self) -> np.ndarray:
        """Draw the whole figure afresh, moving artists included, and return its RGB pixels (a check of blitting).

        Returns
        -------
        ndarray of uint8, shape (height, width, 3)
        """
        for artist in self.figure.moving:
            artist.set_animated(False)
        self.canvas.draw()
        pixels = np.array(self.canvas.buffer_rgba())[:, :, :3]
        for artist in self.figure.moving:
            artist.set_animated(True)
        return pixels
