"""Precomputed players for the static book: each lab's figure over a few settings, playable without a kernel.

The book is also read as static HTML, with no kernel behind the sliders. Each lab therefore has a *scrubber*:
frames precomputed over the lab's key parameter (designed by the lab's own `rovlib.labs.settings` entry), on a
common time axis and fixed limits, as a `matplotlib.animation` JavaScript player that runs in the browser.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import HTML
from matplotlib.animation import FuncAnimation

from ..metrics import step_metrics
from ..simulation import simulate
from ..specification import PAPER_SPECIFICATION
from ..vehicles import get_vehicle
from .render import LabFigure, axis_limits
from .settings import DT, FLC_LAB, LAM, LQR_LAB, PID_LAB, POLE_PLACEMENT_LAB, ziegler_nichols_pid

if TYPE_CHECKING:
    from .settings import LabSettings

__all__ = ["flc_scrubber", "pid_scrubber", "pole_placement_scrubber", "lqr_scrubber"]

_STEP = 8.0


def _scrubber(lab: LabSettings, frames: Sequence[tuple[str, dict]], dpi: int) -> HTML:
    """Design and simulate each frame's values, then return a JS player of the responses on shared axes."""
    designs = [lab.design(**values) for _, values in frames]
    t_final = max(t for _, t in designs)
    responses = [simulate(c.model, c, values["step"], t_final, dt=DT)
                 for (c, _), (_, values) in zip(designs, frames)]
    metrics = [step_metrics(r, band=PAPER_SPECIFICATION.band) for r in responses]
    figure = LabFigure(responses[0], lab.title, top=0.83, title_size=9.5)
    limits = axis_limits(responses, t_final)

    def draw(k: int):
        figure.response_figure.update(responses[k], limits)
        m, v = metrics[k], responses[k].vehicle
        settling = f"{m.settling_time:.0f} s" if m.settling_time is not None else "not settled"
        verdict = "fails spec" if PAPER_SPECIFICATION.violations(m) else "meets spec"
        figure.title.set_text(
            f"{lab.title}, {frames[k][0]}\novershoot {m.overshoot_pct:.1f} %, settling {settling}, peak speed "
            f"{m.peak_speed:.2f} m/s (limit {v.speed_max:g}), saturated {100 * m.saturated_fraction:.0f} % "
            f"of the run: {verdict}")
        return []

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
    name = get_vehicle(vehicle).name
    lams = (0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.45, 0.7, 1.0)
    return _scrubber(FLC_LAB, [(f"λ = {lam:g} 1/s", {"lam": lam, "step": _STEP, "vehicle": name}) for lam in lams],
                     dpi)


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
    name = get_vehicle(vehicle).name
    zn = ziegler_nichols_pid(name, LAM)
    frames = [(f"k_p = {s:g} × Ziegler–Nichols ({s * zn.kp:.3g} N/m)",
               {"kp": s * zn.kp, "ki": s * zn.ki, "kd": s * zn.kd, "lam": LAM, "step": _STEP, "vehicle": name,
                "anti_windup": False})
              for s in (0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.4, 2.0)]
    return _scrubber(PID_LAB, frames, dpi)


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
    frames = [(f"poles × {s:g} (triple pole at {-0.1 * s:.3g} 1/s)",
               {"omega_n": 0.1 * s, "zeta": 1.0, "integral_pole": 0.1 * s, "step": _STEP, "vehicle": name})
              for s in scales]
    return _scrubber(POLE_PLACEMENT_LAB, frames, dpi)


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
    frames = [(f"log10(q/r) = {e:.1f}", {"q_depth": 10.0**e, "q_speed": 10.0**e, "q_integral": 0.01 * 10.0**e,
                                          "R": 1.0, "step": _STEP, "vehicle": name})
              for e in np.arange(0.0, 5.01, 0.5)]
    return _scrubber(LQR_LAB, frames, dpi)
