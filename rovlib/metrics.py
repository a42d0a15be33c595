"""Step-response metrics: what `rovlib.Specification` checks.

The paper asks for at most 1 % overshoot, zero steady-state error and a vertical speed below each vehicle's limit,
with the shortest settling time. `step_metrics` measures all of these on a `Response`, with the plant's limits, so
that `rovlib.Specification.violations` can judge them.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import brentq

from ._validate import flc_gain, fraction, nonnegative, number, positive
from .simulation import Response

__all__ = ["StepMetrics", "step_metrics", "reach_time", "rms_deviation", "critically_damped_settling_time"]


@dataclass(frozen=True)
class StepMetrics:
    """Metrics of one step response.

    Attributes
    ----------
    overshoot_pct : float
        Peak beyond the target, in percent of the step size.
    settling_time : float or None
        Time after which the depth stays within the band around the target [s]; None unless the depth has been
        inside the band for more than `hold` when the run ends (not settled in the run).
    rise_time : float or None
        Time from 10 % to 90 % of the step [s]; None if the depth never reaches 90 %.
    steady_state_error : float
        Target minus the final depth [m].
    peak_speed : float
        Largest ``|z'|`` [m/s].
    speed_limit_exceeded : bool
        Whether `peak_speed` exceeds `speed_max`.
    peak_thrust : float
        Largest applied ``|u|`` [N].
    speed_max : float
        The plant's speed limit [m/s].
    thrust_max : float
        The plant's thrust limit [N].
    saturated_fraction : float
        Fraction of the run during which the commanded thrust exceeds `thrust_max`, in [0, 1].
    band : float
        Settling band used, as a fraction of the step size.
    step_size : float
        Target minus initial depth [m].
    hold : float
        Settling hold used, >= 0 [s]: settled means inside the band for more than `hold` when the run ends.
    """

    overshoot_pct: float
    settling_time: float | None
    rise_time: float | None
    steady_state_error: float
    peak_speed: float
    speed_limit_exceeded: bool
    peak_thrust: float
    saturated_fraction: float
    band: float
    step_size: float
    speed_max: float
    thrust_max: float
    hold: float


def _settled(settling_time, run_end, hold):
    """The settling rule: inside the band for more than `hold` [s] when the run ends at `run_end` [s].

    `settling_time` [s] is the time after which the depth stays in the band (NaN where it never enters it); works
    elementwise on arrays. With ``hold = 0`` a run that enters the band only at its last sample has not settled.
    """
    return run_end - settling_time > hold


def _step(response: Response, target) -> tuple[float, float, float]:
    """Target, initial depth and step size [m] of a response; the target defaults to the reference's final depth."""
    if target is None:
        target = response.reference.final_depth if response.reference is not None else float(response.r[-1])
    target = number("target", target, "m")
    z0 = float(response.z[0])
    size = target - z0
    if size == 0:
        raise ValueError(f"target: the step size (target minus initial depth) must be nonzero; got target = "
                         f"{target!r} m from z = {z0!r} m")
    return target, z0, size


def step_metrics(response: Response, target: float | None = None, band: float = 0.02,
                 hold: float = 0.0) -> StepMetrics:
    """Measure a step response.

    Parameters
    ----------
    response : Response
        A simulated step response starting from the surface.
    target : float, optional
        Depth the step goes to [m]; default the reference's `final_depth` (the last reference sample for a
        response built without a reference).
    band : float, optional
        Settling band as a fraction of the step size, 0 < band < 1; default 0.02 (the 2 % settling time).
    hold : float, optional
        Settling hold, >= 0 [s]: the run has settled only if the depth has been inside the band for more than
        `hold` when it ends; default 0 (inside the band for more than the last sample).

    Returns
    -------
    StepMetrics

    Raises
    ------
    ValueError
        If `band` is not in (0, 1), `hold` is negative, `target` is not finite, or the step size (target minus
        initial depth) is zero.
    TypeError
        If `response` is not a `Response`, or `target`, `band` or `hold` is not a real number.

    Notes
    -----
    Overshoot, settling and rise time come from `control.step_info` on the depth relative to its initial value;
    the settling time is kept only if the depth has been inside the band for more than `hold` at the end.
    The saturated fraction weights each sample by its share of the time grid.
    """
    if not isinstance(response, Response):
        raise TypeError(f"response must be a Response (from rl.simulate); got {type(response).__name__}")
    band = fraction("band", band, "fraction of the step")
    hold = nonnegative("hold", hold, "s")
    target, z0, size = _step(response, target)
    y = response.z - z0
    reached = np.any(np.sign(size) * (y - 0.9 * size) >= 0)
    if reached:
        info = control.step_info(y, response.t, yfinal=size, SettlingTimeThreshold=band)
        overshoot = float(info["Overshoot"])
        settling = float(info["SettlingTime"])
        settling = settling if _settled(settling, float(response.t[-1]), hold) else None
        rise = float(info["RiseTime"])
    else:
        overshoot, settling, rise = 0.0, None, None
    weights = np.gradient(response.t)
    saturated = np.abs(response.u_cmd) > response.vehicle.thrust_max
    peak_speed = float(np.max(np.abs(response.w)))
    return StepMetrics(
        overshoot_pct=overshoot, settling_time=settling, rise_time=rise,
        steady_state_error=target - float(response.z[-1]), peak_speed=peak_speed,
        speed_limit_exceeded=peak_speed > response.vehicle.speed_max,
        peak_thrust=float(np.max(np.abs(response.u))),
        saturated_fraction=float(np.sum(weights * saturated) / np.sum(weights)), band=band, step_size=size,
        speed_max=response.vehicle.speed_max, thrust_max=response.vehicle.thrust_max, hold=hold)


def reach_time(response: Response, fraction: float, target: float | None = None) -> float | None:
    """Time of the first sample at which the depth has covered `fraction` of the step.

    Parameters
    ----------
    response : Response
        A simulated step response.
    fraction : float
        Part of the step, > 0 (0.98: the first sample at or beyond 98 % of the way to the target).
    target : float, optional
        Depth the step goes to [m]; default as `step_metrics`.

    Returns
    -------
    float or None
        The sample's time [s]; None if the depth never gets that far in the run.

    Raises
    ------
    ValueError
        If `fraction` is not > 0, `target` is not finite, or the step size is zero.
    TypeError
        If `response` is not a `Response`.

    Examples
    --------
    >>> import rovlib as rl
    >>> round(reach_time(rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, 0.1), 8.0, 100.0), 0.98), 2)
    58.35
    """
    if not isinstance(response, Response):
        raise TypeError(f"response must be a Response (from rl.simulate); got {type(response).__name__}")
    fraction = positive("fraction", fraction, "fraction of the step")
    _, z0, size = _step(response, target)
    reached = np.sign(size) * (response.z - z0 - fraction * size) >= 0
    return float(response.t[np.argmax(reached)]) if np.any(reached) else None


def rms_deviation(response: Response, baseline: Response) -> float:
    """Root mean square of the depth difference between two runs on the same time grid [m].

    Parameters
    ----------
    response : Response
        A run, for example with measurement noise.
    baseline : Response
        The run to compare with, for example the same loop without noise, on the same time grid.

    Returns
    -------
    float
        ``sqrt(mean((z - z_baseline)**2))`` over the samples [m] (the true depths, not the measured ones).

    Raises
    ------
    ValueError
        If the two runs are not sampled at the same times.
    TypeError
        If either is not a `Response`.
    """
    for name, value in (("response", response), ("baseline", baseline)):
        if not isinstance(value, Response):
            raise TypeError(f"{name} must be a Response (from rl.simulate); got {type(value).__name__}")
    if response.t.shape != baseline.t.shape or not np.array_equal(response.t, baseline.t):
        raise ValueError(f"baseline must be sampled at the response's times; got {len(baseline.t)} samples to "
                         f"{float(baseline.t[-1]):g} s against {len(response.t)} to {float(response.t[-1]):g} s")
    return float(np.sqrt(np.mean((response.z - baseline.z) ** 2)))


def critically_damped_settling_time(lam: float, band: float = 0.02) -> float:
    """Settling time of the critically damped FLC loop, ``e'' + 2 lam e' + lam**2 e = 0``, after a step.

    The step response ``1 - (1 + lam t) exp(-lam t)`` rises monotonically, so it settles when
    ``(1 + x) exp(-x) = band`` with ``x = lam t``.

    Parameters
    ----------
    lam : float
        FLC gain lambda in [1e-6, 100] [1/s].
    band : float, optional
        Settling band as a fraction of the step, 0 < band < 1; default 0.02.

    Returns
    -------
    float
        Settling time [s].

    Raises
    ------
    ValueError
        If `lam` is not in [1e-6, 100] or `band` is not in (0, 1).

    Examples
    --------
    >>> round(critically_damped_settling_time(0.1), 1)
    58.3
    """
    lam = flc_gain(lam)
    band = fraction("band", band, "fraction of the step")
    return brentq(lambda x: (1.0 + x) * np.exp(-x) - band, 0.0, 1e3) / lam
