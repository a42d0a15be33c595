"""Interactive labs: move a design parameter and watch thrust, speed and settling time respond.

Each builder returns a `Lab`, an `ipywidgets.interactive` whose sliders are its ``kwargs_widgets``. Setting a
slider's value re-runs the lab synchronously: it designs the controller, simulates an ``r``-metre step, measures it
with `rovlib.step_metrics` and redraws one three-panel figure (depth against the reference, vertical speed against
its limit, thrust with the saturation band shaded) into an `ipywidgets.Image`. A readout (`ipywidgets.HTML`) under
the figure lists overshoot, 2 % settling time, peak speed, peak thrust and the saturated fraction, each of the
paper's specifications marked pass or fail. An infeasible setting (a pole with Re >= 0, an LQR that cannot be
stabilized) shows its message in red and leaves the sliders alive; an unstable linear loop is simulated anyway and
flagged.

The book is also read as static HTML, with no kernel behind the sliders. Each lab therefore has a *scrubber*:
frames precomputed over the lab's key parameter, as a `matplotlib.animation` JavaScript player that runs in the
browser.

Speed
-----
A new three-panel figure costs far more to build and render than a simulation (about 160 ms against a few ms), and
most of a full redraw goes on tick labels and legends, which do not change while a slider moves. A lab therefore
builds its figure once and, on each change, updates the line data in place (`ResponseFigure.update`), snaps the
axis limits to a short ladder of round values, and *blits*: the figure without its moving lines (axes, ticks,
labels, legend, limit lines) is rendered once per distinct set of limits and cached; a change restores that
background and draws only the moving artists (reference, depth, speed, thrust, saturation shading) before encoding
the pixels as PNG. Snapped limits also keep the axes still while a slider is dragged, which makes changes easier
to see. ``bench/labs.py`` measures the result in a real kernel.
"""

from __future__ import annotations

import math
import struct
import zlib
from collections import OrderedDict
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Sequence

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import HTML
from matplotlib.animation import FuncAnimation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.patches import Patch
from matplotlib.transforms import Bbox

from . import plotting
from .designs import closed_loop_transfer, lqr, pole_placement, ziegler_nichols
from .laws import PID, Controller
from .metrics import StepMetrics, step_metrics
from .simulation import Response, simulate
from .tables import format_poles
from .vehicles import VEHICLES, Vehicle, get_vehicle

__all__ = ["OVERSHOOT_MAX_PCT", "ERROR_MAX", "Lab", "flc_lab", "pid_lab", "pole_placement_lab", "lqr_lab",
           "flc_scrubber", "pid_scrubber", "pole_placement_scrubber", "lqr_scrubber"]

OVERSHOOT_MAX_PCT = 1.0
"""The paper's overshoot specification, at most 1 % of the step [%]."""

ERROR_MAX = 1e-2
"""Tolerance of the paper's "zero steady-state error": ``|r - z|`` at the end of the run at most 1 cm [m]."""

LAM = 0.1
"""FLC gain of the state-feedback labs, the paper's lambda [1/s]. Their closed-loop poles do not depend on it."""

DT = 0.2
"""Output grid of the lab simulations [s]: fine enough for the metrics, small enough to stay fast."""

_T_LADDER = (30.0, 60.0, 120.0, 240.0, 480.0)
_PASS, _FAIL, _ERROR = "#009E73", "#D55E00", "#B00020"
_BACKGROUNDS = 24


@dataclass(frozen=True)
class _Setting:
    """One point of a lab: what to simulate, and a line describing the design."""

    vehicle: Vehicle
    controller: Controller
    step: float
    summary: str


# --- design helpers ---------------------------------------------------------------------------------------------

def _closed_loop_poles(controller: Controller) -> np.ndarray:
    """Poles of the linear loop FLC + outer loop with an exact model [1/s] (`rovlib.closed_loop_transfer`)."""
    return closed_loop_transfer(controller.model, controller.lam, controller.outer).poles()


def _run_length(setting: _Setting, poles: np.ndarray) -> float:
    """Length of the run [s]: 8 time constants of the slowest pole plus 1.5 times the full-thrust travel time."""
    travel = 1.5 * abs(setting.step) / setting.vehicle.terminal_speed
    stable = poles[poles.real < 0]
    slowest = float(np.min(-stable.real)) if len(stable) == len(poles) else setting.controller.lam
    wanted = 8.0 / slowest + travel
    return next((t for t in _T_LADDER if t >= wanted), _T_LADDER[-1])


@lru_cache(maxsize=64)
def _zn_pid(vehicle: str, lam: float) -> PID:
    """Ziegler-Nichols PID of `vehicle` at `lam`, cached: the readout shows it on every change of the PID lab."""
    return ziegler_nichols(vehicle, lam).pid


def _pair_poles(omega_n: float, zeta: float, integral_pole: float) -> list[complex]:
    """A pole pair of natural frequency `omega_n` and damping `zeta`, and a real pole at ``-integral_pole``."""
    root = omega_n * np.sqrt(complex(zeta**2 - 1.0))
    pair = [-zeta * omega_n + root, -zeta * omega_n - root]
    if zeta >= 1:
        pair = [p.real for p in pair]
    return [*pair, -integral_pole]


def _fmt_gains(controller: Controller) -> str:
    outer = controller.outer.law
    kp, kd, ki = outer.k_error, outer.k_speed, outer.k_integral
    return f"outer-loop gains k<sub>p</sub> = {kp:.3g} N/m, k<sub>d</sub> = {kd:.3g} N s/m, k<sub>i</sub> = {ki:.3g} N/(m s)"


# --- the figure -------------------------------------------------------------------------------------------------

_NICE = (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


def _nice_up(value: float) -> float:
    """Smallest round number (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten) >= `value` > 0."""
    exponent = math.floor(math.log10(value))
    mantissa = value / 10.0**exponent
    return next(n for n in _NICE if n >= mantissa * (1 - 1e-12)) * 10.0**exponent


def _limits(responses: Sequence[Response], t_final: float) -> tuple:
    """Axis limits ``(xlim, zlim, wlim, ulim)`` that depend on as little as possible, so the axes stay still.

    Speed and thrust axes are fixed per vehicle: the thrust is clipped at ``+-thrust_max``, and from rest a
    clipped thrust can never push the speed past the terminal speed ``sqrt(thrust_max/c)``, so ``+-max(terminal
    speed, speed_max)`` holds every response. The depth axis (pointing down) spans the surface to the next round
    depth (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten) below the deepest point, at most five step
    sizes (deeper excursions of an unstable loop are clipped), and goes above the surface only when the vehicle
    rises above it.
    """
    vehicle = responses[0].vehicle
    step = max(float(np.max(np.abs(r.r))) for r in responses) or 1.0
    deepest = max(step, max(float(np.max(r.z)) for r in responses))
    highest = -min(float(np.min(r.z)) for r in responses)
    z_high = min(_nice_up(1.02 * deepest), _nice_up(5.0 * step))
    z_low = -min(_nice_up(1.02 * highest), _nice_up(2.0 * step)) if highest > 0.02 * step else 0.0
    w_max = 1.06 * max(vehicle.terminal_speed, vehicle.speed_max)
    u_max = 1.12 * vehicle.thrust_max
    z_pad = 0.04 * (z_high - z_low)
    return ((0.0, t_final), (z_high + z_pad, z_low - z_pad), (-w_max, w_max), (-u_max, u_max))


def _png(rgba: np.ndarray) -> bytes:
    """Encode an RGBA pixel array as an RGB PNG: no row filter, fastest zlib level (line art compresses well)."""
    height, width = rgba.shape[:2]
    rows = np.zeros((height, 1 + 3 * width), dtype=np.uint8)
    rows[:, 1:] = rgba[:, :, :3].reshape(height, 3 * width)

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows.tobytes(), 1))
            + chunk(b"IEND", b""))


def _lab_figure(response: Response, title: str, top: float = 0.875) -> plotting.ResponseFigure:
    """A `ResponseFigure` with one legend above the panels (never under a moving line) and a fixed layout.

    The figure is removed from pyplot's registry, so the inline backend never displays it on its own.
    """
    figure = plotting.plot_response(response, title=title)
    fig = figure.fig
    plt.close(fig)
    handles = []
    for ax in figure.axes:
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        handles += [h for h, label in zip(*ax.get_legend_handles_labels()) if label != "saturated"]
    handles.append(Patch(**plotting.SATURATION, label="saturated"))
    fig.set_layout_engine(None)
    fig.subplots_adjust(left=0.13, right=0.98, top=top, bottom=0.085, hspace=0.2)
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, top + 0.07), ncol=len(handles),
               fontsize=8, frameon=False, handlelength=1.8, columnspacing=1.0)
    if fig._suptitle is not None:
        fig._suptitle.set_y(0.99)
    return figure


class _Renderer:
    """Renders a lab's figure to PNG bytes by blitting over cached backgrounds (see the module's Speed notes).

    The figure is cut into horizontal bands: the legend and title on top, then one band per panel, holding the
    panel with its tick labels and axis label. Each panel's band is cached by its own limits (and the limit lines
    it shows), so a change that moves only the speed axis redraws only that panel, and a change that moves no axis
    redraws nothing but the moving artists.
    """

    def __init__(self, response: Response, title: str) -> None:
        self.figure = _lab_figure(response, title)
        fig = self.figure.fig
        self.canvas = FigureCanvasAgg(fig)
        width, height = fig.bbox.width, fig.bbox.height
        boxes = [ax.get_position() for ax in self.figure.axes]
        cuts = [1.0, boxes[0].y1 + 0.025, (boxes[0].y0 + boxes[1].y1) / 2, (boxes[1].y0 + boxes[2].y1) / 2, 0.0]
        self.bands = [Bbox.from_extents(0, low * height, width, high * height) for high, low in zip(cuts, cuts[1:])]
        self.cache: list[OrderedDict] = [OrderedDict() for _ in self.figure.axes]
        self.top = None

    def _moving(self) -> list:
        lines = self.figure.lines
        return [lines[key] for key in ("shade", "r", "z", "w", "u")]

    def render(self, response: Response, t_final: float) -> bytes:
        figure, canvas = self.figure, self.canvas
        limits = _limits([response], t_final)
        figure.update(response, limits)
        moving = self._moving()
        for artist in moving:
            artist.set_animated(True)
        vehicle = response.vehicle
        keys = [(limits[0], limits[1]), (limits[0], limits[2], vehicle.speed_max),
                (limits[0], limits[3], vehicle.thrust_max)]
        if self.top is None:
            canvas.draw()
            self.top = canvas.copy_from_bbox(self.bands[0])
            for cache, key, band in zip(self.cache, keys, self.bands[1:]):
                cache[key] = canvas.copy_from_bbox(band)
        missing = [k for k, key in enumerate(keys) if key not in self.cache[k]]
        if missing:
            renderer = canvas.get_renderer()
            renderer.clear()
            figure.fig.patch.draw(renderer)
            for k in missing:
                figure.axes[k].draw(renderer)
                self.cache[k][keys[k]] = canvas.copy_from_bbox(self.bands[k + 1])
                if len(self.cache[k]) > _BACKGROUNDS:
                    self.cache[k].popitem(last=False)
        canvas.restore_region(self.top)
        for cache, key in zip(self.cache, keys):
            cache.move_to_end(key)
            canvas.restore_region(cache[key])
        for artist in moving:
            artist.axes.draw_artist(artist)
        return _png(np.asarray(canvas.buffer_rgba()))


# --- the readout ------------------------------------------------------------------------------------------------

def _checks(metrics: StepMetrics, vehicle: Vehicle) -> dict[str, bool]:
    return {"overshoot": metrics.overshoot_pct <= OVERSHOOT_MAX_PCT,
            "steady-state error": abs(metrics.steady_state_error) <= ERROR_MAX,
            "speed limit": metrics.peak_speed <= vehicle.speed_max}


def _mark(ok: bool) -> str:
    return (f'<b style="color:{_PASS}">&#10003; pass</b>' if ok else f'<b style="color:{_FAIL}">&#10007; fail</b>')


def _readout_html(setting: _Setting, metrics: StepMetrics | None, checks: dict, message: str,
                  t_final: float | None) -> str:
    rows = []
    if metrics is not None:
        v = setting.vehicle
        settling = (f"{metrics.settling_time:.1f} s" if metrics.settling_time is not None
                    else f"not settled within {t_final:.0f} s")
        saturated = (f"{100 * metrics.saturated_fraction:.1f} % of the run" if metrics.saturated_fraction > 0
                     else "never")
        rows = [
            ("overshoot", f"{metrics.overshoot_pct:.2f} %", f"&le; {OVERSHOOT_MAX_PCT:g} %", _mark(checks["overshoot"])),
            ("steady-state error", f"{100 * metrics.steady_state_error:.2f} cm",
             f"|e<sub>ss</sub>| &le; {100 * ERROR_MAX:g} cm", _mark(checks["steady-state error"])),
            ("peak speed", f"{metrics.peak_speed:.3f} m/s", f"&le; {v.speed_max:g} m/s ({v.name} limit)",
             _mark(checks["speed limit"])),
            ("2 % settling time", settling, "as short as possible", ""),
            ("peak thrust", f"{metrics.peak_thrust:.1f} N", f"thrust limit {v.thrust_max:.1f} N", ""),
            ("thrust saturated", saturated, "", f'<b style="color:{_FAIL}">saturates</b>'
             if metrics.saturated_fraction > 0 else ""),
        ]
    cells = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td><td>{c}</td><td>{d}</td></tr>"
                    for a, b, c, d in rows)
    table = (f"<table style='border-collapse:collapse;font-size:90%'><tr><th style='text-align:left'>metric</th>"
             f"<th>value</th><th style='text-align:left'>paper's specification</th><th></th></tr>{cells}</table>"
             if rows else "")
    parts = []
    if message:
        parts.append(f'<p style="color:{_ERROR}"><b>&#9888; {message}</b></p>')
    if metrics is not None:
        failed = [name for name, ok in checks.items() if not ok]
        verdict = ("Meets the paper's specification." if not failed and metrics.settling_time is not None
                   else "Fails the paper's specification: " + ", ".join(failed or ["not settled"]) + ".")
        parts.append(f"<p><b>{verdict}</b> {setting.vehicle.name}, {setting.step:g} m step, "
                     f"run of {t_final:.0f} s.</p>")
    parts.append(table)
    parts.append(f"<p style='font-size:85%'>{setting.summary if setting else ''}</p>")
    return "".join(parts)


# --- the lab ----------------------------------------------------------------------------------------------------

class _Engine:
    """The callback of a lab: design, simulate, measure, draw, report. Never raises a rovlib `ValueError`."""

    def __init__(self, design: Callable[..., _Setting], title: str) -> None:
        self.design = design
        self.title = title
        self.renderer: _Renderer | None = None
        self.image = widgets.Image(format="png", layout=widgets.Layout(max_width="100%", height="auto"))
        self.readout = widgets.HTML()
        self.setting: _Setting | None = None
        self.response: Response | None = None
        self.metrics: StepMetrics | None = None
        self.checks: dict[str, bool] = {}
        self.message = ""
        self.t_final: float | None = None
        self.poles: np.ndarray | None = None

    def run(self, **values) -> None:
        """Run the lab at the widgets' `values`."""
        self.metrics, self.checks, self.message, self.response = None, {}, "", None
        try:
            self.setting = setting = self.design(**values)
        except ValueError as err:
            self.setting = None
            self._report(f"Infeasible setting: {err}. The figure still shows the last feasible setting.")
            return
        self.poles = _closed_loop_poles(setting.controller)
        self.t_final = _run_length(setting, self.poles)
        if np.any(self.poles.real >= 0):
            self.message = (f"Unstable linear loop: closed-loop poles {format_poles(self.poles)} (Re &ge; 0). "
                            "The figure shows the saturated nonlinear simulation.")
        try:
            response = simulate(setting.vehicle, setting.controller, setting.step, self.t_final, dt=DT)
            metrics = step_metrics(response)
        except ValueError as err:
            self._report(f"{self.message} Simulation failed: {err}".strip())
            return
        self.response, self.metrics = response, metrics
        self.checks = _checks(metrics, setting.vehicle)
        if self.renderer is None:
            self.renderer = _Renderer(response, self.title)
        self.image.value = self.renderer.render(response, self.t_final)
        self._report(self.message)

    def _report(self, message: str) -> None:
        self.message = message
        self.readout.value = _readout_html(self.setting, self.metrics, self.checks, message, self.t_final)


class Lab(widgets.interactive):
    """An interactive lab: sliders, one figure (an `ipywidgets.Image`) and a readout (an `ipywidgets.HTML`).

    Built by `flc_lab`, `pid_lab`, `pole_placement_lab` and `lqr_lab`. The sliders are ``kwargs_widgets``;
    setting one's ``value`` re-runs the lab synchronously. The latest results are attributes, for tests and for
    readers who want the numbers.

    Parameters
    ----------
    design : callable
        Maps the widgets' values (keyword arguments) to a setting; raises `ValueError` for an infeasible one.
    controls : dict of str to ipywidgets.ValueWidget
        The sliders, by keyword.
    title : str
        Title of the figure.

    Attributes
    ----------
    metrics : StepMetrics or None
        Metrics of the latest response; None when the latest setting was infeasible.
    checks : dict of str to bool
        The paper's specifications by name (``"overshoot"``, ``"steady-state error"``, ``"speed limit"``): met?
    passed : bool
        Whether all specifications are met and the depth settled.
    message : str
        The latest warning or error ("" if none).
    response : Response or None
        The latest simulated response.
    setting_summary : str
        The design line of the readout (gains, poles).
    t_final : float or None
        Length of the latest run [s].
    figure : ResponseFigure or None
        The figure, updated in place.
    image : ipywidgets.Image
        The figure as PNG.
    readout : ipywidgets.HTML
        The readout.
    """

    def __init__(self, design: Callable[..., _Setting], controls: dict, title: str) -> None:
        self._engine = _Engine(design, title)
        super().__init__(self._engine.run, **controls)
        self.children = (*self.children, self._engine.image, self._engine.readout)

    @property
    def metrics(self) -> StepMetrics | None:
        return self._engine.metrics

    @property
    def checks(self) -> dict[str, bool]:
        return dict(self._engine.checks)

    @property
    def passed(self) -> bool:
        m = self._engine.metrics
        return bool(m is not None and all(self._engine.checks.values()) and m.settling_time is not None)

    @property
    def message(self) -> str:
        return self._engine.message

    @property
    def response(self) -> Response | None:
        return self._engine.response

    @property
    def controller(self) -> Controller | None:
        return self._engine.setting.controller if self._engine.setting else None

    @property
    def setting_summary(self) -> str:
        return self._engine.setting.summary if self._engine.setting else ""

    @property
    def t_final(self) -> float | None:
        return self._engine.t_final

    @property
    def figure(self) -> plotting.ResponseFigure | None:
        return self._engine.renderer.figure if self._engine.renderer else None

    @property
    def image(self) -> widgets.Image:
        return self._engine.image

    @property
    def readout(self) -> widgets.HTML:
        return self._engine.readout

    @property
    def controls(self) -> dict:
        """The sliders by keyword."""
        return {w._kwarg: w for w in self.kwargs_widgets}


# --- widgets shared by the labs ---------------------------------------------------------------------------------

_STYLE = {"description_width": "10em"}
_LAYOUT = {"width": "32em"}


def _slider(description: str, low: float, high: float, step: float, value: float) -> widgets.FloatSlider:
    return widgets.FloatSlider(value=value, min=low, max=high, step=step, description=description,
                               continuous_update=True, style=_STYLE, layout=_LAYOUT, readout_format=".3g")


def _log_slider(description: str, low: float, high: float, value: float) -> widgets.FloatLogSlider:
    return widgets.FloatLogSlider(value=value, base=10, min=math.log10(low), max=math.log10(high), step=0.05,
                                  description=description, style=_STYLE, layout=_LAYOUT, readout_format=".3g")


def _weight_slider(description: str, low_exponent: int, high_exponent: int, value: float,
                   zero: bool) -> widgets.SelectionSlider:
    """A log-scale slider over 1-2-5 steps, with 0 as its lowest stop when `zero`."""
    stops = [m * 10.0**k for k in range(low_exponent, high_exponent) for m in (1, 2, 5)] + [10.0**high_exponent]
    options = ([("0", 0.0)] if zero else []) + [(f"{s:.0e}".replace("e+0", "e").replace("e-0", "e-"), s)
                                                for s in stops]
    value = min(stops, key=lambda s: abs(math.log10(s / value)))
    return widgets.SelectionSlider(options=options, value=value, description=description, style=_STYLE,
                                   layout=_LAYOUT)


def _common(vehicle: str, step: float = 8.0) -> dict:
    vehicle = get_vehicle(vehicle).name
    return {"step": _slider("step size r [m]", 1.0, 20.0, 0.5, step),
            "vehicle": widgets.Dropdown(options=list(VEHICLES), value=vehicle, description="vehicle",
                                        style=_STYLE)}


# --- the four labs ----------------------------------------------------------------------------------------------

def _flc_setting(lam: float, step: float, vehicle: str) -> _Setting:
    v = VEHICLES[vehicle]
    return _Setting(v, Controller(v, lam), step, f"FLC alone: both error poles at &minus;&lambda; = &minus;{lam:.3g} "
                    f"1/s; initial thrust demand m &lambda;<sup>2</sup> r = {v.mass * lam**2 * step:.1f} N.")


def flc_lab(vehicle: str = "SIRI") -> Lab:
    """The FLC alone: move lambda and the step size, and watch the thrust saturate and the speed cross its limit.

    Sliders: ``lam`` (0.02 to 1 1/s), ``step`` (1 to 20 m) and ``vehicle``. The initial thrust demand is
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
    controls = {"lam": _slider("FLC gain λ [1/s]", 0.02, 1.0, 0.01, LAM), **_common(vehicle)}
    return Lab(_flc_setting, controls, "FLC alone")


def pid_lab(vehicle: str = "SIRI") -> Lab:
    """FLC plus a PID outer loop, starting at the Ziegler-Nichols gains of the initial vehicle at lambda = 0.1.

    Sliders: ``kp`` (0 to 60 N/m), ``ki`` (0 to 12 N/(m s)), ``kd`` (0 to 100 N s/m), ``lam`` (0.02 to 0.5 1/s),
    ``step``, ``vehicle`` and an ``anti_windup`` toggle (back-calculation, see `Controller`). The readout also
    gives the Ziegler-Nichols gains for the current vehicle and lambda. A large ``ki`` with little ``kp`` or
    ``kd`` makes the linear loop unstable (Routh: ``a2 a1 < a0``); the lab says so and shows the saturated
    simulation.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    zn = ziegler_nichols(vehicle, LAM).pid
    controls = {"kp": _slider("k_p [N/m]", 0.0, 60.0, 0.5, round(zn.kp, 1)),
                "ki": _slider("k_i [N/(m s)]", 0.0, 12.0, 0.05, round(zn.ki, 2)),
                "kd": _slider("k_d [N s/m]", 0.0, 100.0, 0.5, round(zn.kd, 1)),
                "lam": _slider("FLC gain λ [1/s]", 0.02, 0.5, 0.01, LAM), **_common(vehicle),
                "anti_windup": widgets.Checkbox(value=False, description="anti-windup", style=_STYLE)}

    def design(kp, ki, kd, lam, step, vehicle, anti_windup) -> _Setting:
        v = VEHICLES[vehicle]
        table = _zn_pid(v.name, lam)
        controller = Controller(v, lam, PID(kp, ki, kd), anti_windup=anti_windup)
        return _Setting(v, controller, step, f"{_fmt_gains(controller)}. Ziegler&ndash;Nichols for {v.name} at "
                        f"&lambda; = {lam:.3g}: k<sub>p</sub> = {table.kp:.3g}, k<sub>i</sub> = {table.ki:.3g}, "
                        f"k<sub>d</sub> = {table.kd:.3g}. Linear closed-loop poles: "
                        f"{format_poles(_closed_loop_poles(controller))} 1/s.")

    return Lab(design, controls, "FLC + PID")


def _pp_setting(omega_n: float, zeta: float, integral_pole: float, step: float, vehicle: str,
                scale: float = 1.0) -> _Setting:
    v = VEHICLES[vehicle]
    poles = scale * np.asarray(_pair_poles(omega_n, zeta, integral_pole))
    controller = Controller(v, LAM, pole_placement(v, LAM, poles))  # raises ValueError if the poles are not placed
    return _Setting(v, controller, step, f"Poles {format_poles(poles)} 1/s; {_fmt_gains(controller)}.")


def pole_placement_lab(vehicle: str = "SIRI") -> Lab:
    """FLC plus pole-placement state feedback, the poles set as a pair (omega_n, zeta) and an integral pole.

    Sliders: ``omega_n`` (0.01 to 2 rad/s, log), ``zeta`` (-0.2 to 2), ``integral_pole`` (the third pole's
    speed ``-p3``, 0.01 to 50 1/s, log), ``step`` and ``vehicle``. A pair and a real pole, rather than three
    real-pole sliders, because the pair's two numbers map onto the two things a reader tunes: zeta the shape
    (overshoot), omega_n the speed (and with it the thrust demand, which grows as omega_n**2); the third pole
    sets how fast the integral state acts. zeta >= 1 gives two real poles, so every real-pole set is reachable,
    the paper's ``[-0.625, -0.675, -38.2]`` included (omega_n 0.65, zeta 1.0, p3 38). zeta <= 0 puts the pair
    on or right of the imaginary axis: `pole_placement` refuses, and the lab shows its message. The closed-loop
    poles do not depend on lambda (fixed at 0.1): only the gains do.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    controls = {"omega_n": _log_slider("pair ω_n [rad/s]", 0.01, 2.0, 0.1),
                "zeta": _slider("pair damping ζ", -0.2, 2.0, 0.05, 1.0),
                "integral_pole": _log_slider("integral pole −p₃ [1/s]", 0.01, 50.0, 0.1), **_common(vehicle)}
    return Lab(_pp_setting, controls, "FLC + pole placement")


_Q_HAT = (1.0, 1.0, 0.01)


def _lqr_setting(q_depth: float, q_speed: float, q_integral: float, R: float, step: float,
                 vehicle: str) -> _Setting:
    v = VEHICLES[vehicle]
    design = lqr(v, LAM, [q_depth, q_speed, q_integral], R)
    controller = Controller(v, LAM, design)
    return _Setting(v, controller, step, f"Q = diag({q_depth:.3g}, {q_speed:.3g}, {q_integral:.3g}), R = {R:.3g}; "
                    f"LQR poles {format_poles(design.poles)} 1/s; {_fmt_gains(controller)}.")


def lqr_lab(vehicle: str = "SIRI") -> Lab:
    """FLC plus LQR state feedback: log-scale sliders for the diagonal of Q and for R.

    Sliders (1-2-5 steps): ``q_depth`` [1/m^2] and ``q_speed`` [s^2/m^2] from 0 and 1e-4 to 1e2,
    ``q_integral`` [1/(m s)^2] from 0 and 1e-6 to 1e1, ``R`` [1/N^2] from 1e-6 to 1, then ``step`` and
    ``vehicle``. Only the ratio of Q to R matters. ``q_integral = 0`` leaves the integrator, a pole at 0, unseen
    by the cost: no stabilizing solution exists, and the lab shows `lqr`'s message. Lambda is fixed at 0.1.

    Parameters
    ----------
    vehicle : str, optional
        Initial vehicle; default SIRI.

    Returns
    -------
    Lab
    """
    controls = {"q_depth": _weight_slider("Q depth [1/m²]", -4, 2, _Q_HAT[0], zero=True),
                "q_speed": _weight_slider("Q speed [s²/m²]", -4, 2, _Q_HAT[1], zero=True),
                "q_integral": _weight_slider("Q integral [1/(m s)²]", -6, 1, _Q_HAT[2], zero=True),
                "R": _weight_slider("R [1/N²]", -6, 0, 1e-3, zero=False), **_common(vehicle)}
    return Lab(_lqr_setting, controls, "FLC + LQR")


# --- scrubbers for the static book ------------------------------------------------------------------------------

def _scrubber(frames: Sequence[tuple[str, _Setting]], title: str, dpi: int) -> HTML:
    """Precompute the frames' responses on a common time axis and fixed limits, and return a JS player."""
    runs = []
    for label, setting in frames:
        runs.append((label, setting, _run_length(setting, _closed_loop_poles(setting.controller))))
    t_final = max(run[2] for run in runs)
    responses = [simulate(s.vehicle, s.controller, s.step, t_final, dt=DT) for _, s, _ in runs]
    metrics = [step_metrics(r) for r in responses]
    figure = _lab_figure(responses[0], title, top=0.83)
    limits = _limits(responses, t_final)

    def draw(k: int):
        figure.update(responses[k], limits)
        m, v = metrics[k], responses[k].vehicle
        settling = f"{m.settling_time:.0f} s" if m.settling_time is not None else "not settled"
        verdict = "meets spec" if all(_checks(m, v).values()) and m.settling_time is not None else "fails spec"
        figure.fig._suptitle.set_text(
            f"{title}, {runs[k][0]}\novershoot {m.overshoot_pct:.1f} %, settling {settling}, peak speed "
            f"{m.peak_speed:.2f} m/s (limit {v.speed_max:g}), saturated {100 * m.saturated_fraction:.0f} % "
            f"of the run: {verdict}")
        return []

    figure.fig._suptitle.set_fontsize(9.5)
    animation = FuncAnimation(figure.fig, draw, frames=len(responses), interval=700, repeat=False)
    with plt.rc_context({"savefig.dpi": dpi}):
        html = animation.to_jshtml(fps=1.5, default_mode="once")
    plt.close(figure.fig)
    return HTML(html)


def flc_scrubber(vehicle: str = "SIRI", *, dpi: int = 60) -> HTML:
    """Static lab for the FLC alone: frames over lambda (0.05 to 1 1/s), an 8 m step.

    Parameters
    ----------
    vehicle : str, optional
        Vehicle; default SIRI.
    dpi : int, optional
        Resolution of the frames; default 60.

    Returns
    -------
    IPython.display.HTML
        A matplotlib `to_jshtml` player; it runs in a browser without a kernel.
    """
    lams = (0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.45, 0.7, 1.0)
    return _scrubber([(f"λ = {lam:g} 1/s", _flc_setting(lam, 8.0, get_vehicle(vehicle).name)) for lam in lams],
                     "FLC alone", dpi)


def pid_scrubber(vehicle: str = "SIRI", *, dpi: int = 60) -> HTML:
    """Static lab for the Ziegler-Nichols PID: frames over a scale of all three gains (Ti and Td kept).

    Scale 0.1 to 2 of the Ziegler-Nichols gains at lambda = 0.1, an 8 m step, no anti-windup.

    Parameters
    ----------
    vehicle : str, optional
        Vehicle; default SIRI.
    dpi : int, optional
        Resolution of the frames; default 60.

    Returns
    -------
    IPython.display.HTML
        A matplotlib `to_jshtml` player.
    """
    v = get_vehicle(vehicle)
    zn = ziegler_nichols(v, LAM).pid
    frames = []
    for scale in (0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.4, 2.0):
        controller = Controller(v, LAM, PID(scale * zn.kp, scale * zn.ki, scale * zn.kd))
        frames.append((f"k_p = {scale:g} × Ziegler–Nichols ({scale * zn.kp:.3g} N/m)",
                       _Setting(v, controller, 8.0, "")))
    return _scrubber(frames, "FLC + PID", dpi)


def pole_placement_scrubber(vehicle: str = "SIRI", *, dpi: int = 60) -> HTML:
    """Static lab for pole placement: frames over a pole-speed scale s, all three poles at ``-0.1 s`` (triple).

    Scale 0.25 to 4, so the triple pole moves from -0.025 to -0.4 1/s; an 8 m step.

    Parameters
    ----------
    vehicle : str, optional
        Vehicle; default SIRI.
    dpi : int, optional
        Resolution of the frames; default 60.

    Returns
    -------
    IPython.display.HTML
        A matplotlib `to_jshtml` player.
    """
    name = get_vehicle(vehicle).name
    scales = (0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0)
    return _scrubber([(f"poles × {s:g} (triple pole at {-0.1 * s:.3g} 1/s)",
                       _pp_setting(0.1, 1.0, 0.1, 8.0, name, scale=s)) for s in scales], "FLC + pole placement", dpi)


def lqr_scrubber(vehicle: str = "SIRI", *, dpi: int = 60) -> HTML:
    """Static lab for LQR: frames over log10(q/r), with ``Q = (q/r) diag(1, 1, 0.01)`` and ``R = 1``.

    log10(q/r) from 0 to 5 in steps of 0.5; an 8 m step.

    Parameters
    ----------
    vehicle : str, optional
        Vehicle; default SIRI.
    dpi : int, optional
        Resolution of the frames; default 60.

    Returns
    -------
    IPython.display.HTML
        A matplotlib `to_jshtml` player.
    """
    name = get_vehicle(vehicle).name
    frames = []
    for exponent in np.arange(0.0, 5.01, 0.5):
        rho = 10.0**exponent
        frames.append((f"log10(q/r) = {exponent:.1f}",
                       _lqr_setting(rho * _Q_HAT[0], rho * _Q_HAT[1], rho * _Q_HAT[2], 1.0, 8.0, name)))
    return _scrubber(frames, "FLC + LQR", dpi)
