"""What a closed loop does once the step is over: its spread at rest, and a limit cycle's period and amplitude.

`rovlib.step_metrics` judges the step. Late in a run two other questions matter. How much does the loop still move
at rest (the thrust activity that sensor noise causes, the depth error left)? `late_spread` measures it over the
samples from a given time on. And if the loop hunts (a thruster deadband against an integrator), how long and how
large is the cycle? `limit_cycle` measures it on the late part of a run, for comparison with the describing
function's prediction (`rovlib.digital.predict_limit_cycle`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import nonnegative
from .simulation import Response

__all__ = ["LateSpread", "late_spread", "MeasuredCycle", "limit_cycle"]


@dataclass(frozen=True)
class LateSpread:
    """How much a run still moves from time `since` on.

    Attributes
    ----------
    thrust_std : float
        Standard deviation of the applied thrust `u` [N].
    depth_error_rms : float
        Root mean square of the depth error ``r - z`` [m]: an offset left by a slow integral counts in it.
    depth_std : float
        Standard deviation of the depth `z` about its own mean over the window [m].
    since : float
        Start of the window [s].
    samples : int
        Number of samples in the window.
    """

    thrust_std: float
    depth_error_rms: float
    depth_std: float
    since: float
    samples: int


@dataclass(frozen=True)
class MeasuredCycle:
    """A limit cycle measured on a simulated run.

    Attributes
    ----------
    period : float
        Mean time between successive upward crossings of `centre` by the depth [s].
    depth_amplitude : float
        Half the depth's peak-to-peak excursion over the window [m].
    command_amplitude : float
        Half the thrust command's peak-to-peak excursion over the window [N].
    centre : float
        Middle of the depth's excursion, ``(max + min) / 2`` [m]; the crossings are counted at this level.
    cycles : int
        Number of whole periods between the first and the last upward crossing.
    since : float
        Start of the window [s].
    """

    period: float
    depth_amplitude: float
    command_amplitude: float
    centre: float
    cycles: int
    since: float


def _window(response, since):
    if not isinstance(response, Response):
        raise TypeError(f"response must be a Response (from rl.simulate); got {type(response).__name__}")
    since = nonnegative("since", since, "s")
    late = response.t >= since
    if np.count_nonzero(late) < 2:
        raise ValueError(f"since must leave at least two samples of the run, which ends at "
                         f"{float(response.t[-1]):g} s; got {since!r}")
    for name in ("z", "u", "u_cmd", "r"):
        if not np.all(np.isfinite(getattr(response, name)[late])):
            raise ValueError(f"response.{name} must be finite from since = {since:g} s on")
    return since, late


def late_spread(response: Response, since: float = 100.0) -> LateSpread:
    """Thrust activity and depth error of a run from time `since` on.

    Parameters
    ----------
    response : Response
        A simulated run.
    since : float, optional
        Start of the window, >= 0 [s]; default 100 (after the 8 m step of the book's designs has settled).

    Returns
    -------
    LateSpread

    Raises
    ------
    TypeError
        If `response` is not a `Response` or `since` is not a real number.
    ValueError
        If `since` is negative or leaves fewer than two samples, or the window holds a non-finite value.

    Notes
    -----
    Each sample counts once (the runs it serves are on uniform grids). The error's RMS measures what the loop
    leaves, noise and offset together; to measure noise as noise, compare with the same run without noise
    (`rovlib.metrics.rms_deviation`) or read `depth_std`.

    Examples
    --------
    >>> import rovlib as rl
    >>> run = rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), rl.step(8.0), 200.0)
    >>> spread = late_spread(run, since=150.0)
    >>> spread.thrust_std < 1e-3, round(spread.depth_error_rms, 4)
    (True, 0.0)
    """
    since, late = _window(response, since)
    z = response.z[late]
    return LateSpread(thrust_std=float(np.std(response.u[late])),
                      depth_error_rms=float(np.sqrt(np.mean((response.r[late] - z) ** 2))),
                      depth_std=float(np.std(z)), since=since, samples=int(np.count_nonzero(late)))


def limit_cycle(response: Response, since: float) -> MeasuredCycle:
    """Period and amplitude of the oscillation a run settles into, measured from time `since` on.

    Parameters
    ----------
    response : Response
        A simulated run that hunts (noise-free: noise would add crossings of its own).
    since : float
        Start of the window, >= 0 [s]: late enough for the start-up transient to have died out.

    Returns
    -------
    MeasuredCycle

    Raises
    ------
    TypeError
        If `response` is not a `Response` or `since` is not a real number.
    ValueError
        If `since` is negative or leaves fewer than two samples, the window holds a non-finite value, or the depth
        does not complete one whole cycle (two upward crossings of its centre) in it: run longer.

    Notes
    -----
    The crossing times are interpolated linearly between samples, so the period is resolved far below the sample
    time. The amplitudes are the extremes of the samples, which for a cycle many samples long are its peaks.

    Examples
    --------
    >>> import numpy as np, rovlib as rl
    >>> t = np.linspace(0.0, 1000.0, 10001)
    >>> z = 8.0 + 0.25 * np.sin(2 * np.pi * t / 120.0)
    >>> run = rl.Response(t=t, z=z, w=np.gradient(z, t), u=0 * t, u_cmd=0 * t, r=8.0 + 0 * t, z_measured=z,
    ...                   integral=0 * t, vehicle=rl.SIRI)
    >>> cycle = limit_cycle(run, since=100.0)
    >>> round(cycle.period, 3), round(cycle.depth_amplitude, 3), cycle.cycles
    (120.0, 0.25, 7)
    """
    since, late = _window(response, since)
    t, z = response.t[late], response.z[late]
    centre = 0.5 * (float(np.max(z)) + float(np.min(z)))
    above = z - centre
    up = np.flatnonzero((above[:-1] < 0) & (above[1:] >= 0))
    if len(up) < 2:
        raise ValueError(f"response: the depth completes no whole cycle after since = {since:g} s (found "
                         f"{len(up)} upward crossing(s) of its centre {centre:.6g} m); run longer or start the "
                         f"window earlier")
    crossings = t[up] - above[up] * (t[up + 1] - t[up]) / (above[up + 1] - above[up])
    cycles = len(crossings) - 1
    command = response.u_cmd[late]
    return MeasuredCycle(period=float((crossings[-1] - crossings[0]) / cycles),
                         depth_amplitude=float(0.5 * np.ptp(z)), command_amplitude=float(0.5 * np.ptp(command)),
                         centre=centre, cycles=cycles, since=since)
