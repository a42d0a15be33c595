"""The paper's design specification, once: what "meets the specification" means everywhere in rovlib.

The paper asks for at most 1 % overshoot, null steady-state error and a vertical speed within each vehicle's limit,
designing "avoiding saturation of physical limitations", with the shortest settling time. A finite run can only
check that the error has become small: `Specification.error_max` says how small. Metrics, tuning, the labs, the
two-degree-of-freedom designs and the batch runs all apply `PAPER_SPECIFICATION` (or an explicit other instance).
"""

from __future__ import annotations

from dataclasses import dataclass

from ._validate import boolean, fraction, nonnegative, number
from .metrics import StepMetrics

__all__ = ["Specification", "PAPER_SPECIFICATION"]


@dataclass(frozen=True)
class Specification:
    """Design goals for a depth step, checked on its `rovlib.StepMetrics`.

    Parameters
    ----------
    overshoot_max_pct : float, optional
        Largest overshoot, in percent of the step, in [0, 100]; default 1 (the paper's 1 %).
    error_max : float, optional
        Largest ``|steady-state error|`` at the end of the run, > 0 [m]; default 0.01 (1 cm).
    allow_saturation : bool, optional
        Whether the thrust may saturate; default False (the paper designs "avoiding saturation").
    band : float, optional
        Settling band, a fraction of the step in (0, 1); default 0.02. The metrics must be measured with it.
    hold : float, optional
        Settling hold, >= 0 [s]: the depth must have been inside the band for more than `hold` when the run ends
        (`rovlib.step_metrics`); default 0. The metrics must be measured with it.

    Raises
    ------
    ValueError
        If a limit is out of its range or not finite (NaN included).
    TypeError
        If a limit is not a real number or `allow_saturation` is not a bool.

    Notes
    -----
    The speed limit is the plant's (`rovlib.StepMetrics.speed_max`), so one specification serves every vehicle.

    Examples
    --------
    >>> import rovlib as rl
    >>> m = rl.step_metrics(rl.simulate(rl.RRC, rl.Controller(rl.RRC, 0.1), 8.0, 300.0))
    >>> [v.split(":")[0] for v in rl.PAPER_SPECIFICATION.violations(m)]
    ['speed']
    """

    overshoot_max_pct: float = 1.0
    error_max: float = 0.01
    allow_saturation: bool = False
    band: float = 0.02
    hold: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "overshoot_max_pct",
                           number("overshoot_max_pct", self.overshoot_max_pct, "%", low=0.0, high=100.0))
        object.__setattr__(self, "error_max", number("error_max", self.error_max, "m", low=0.0, low_open=True))
        boolean("allow_saturation", self.allow_saturation)
        object.__setattr__(self, "band", fraction("band", self.band, "fraction of the step"))
        object.__setattr__(self, "hold", nonnegative("hold", self.hold, "s"))

    def violations(self, metrics: StepMetrics) -> list[str]:
        """What `metrics` breaks, in words; empty when the specification is met.

        Each message starts with the clause it breaks: ``"overshoot"``, ``"speed"``, ``"saturation"``,
        ``"steady-state error"`` or ``"settling"`` (not settled in the run), in that order.

        Parameters
        ----------
        metrics : StepMetrics
            Metrics measured with this specification's `band` and `hold`.

        Returns
        -------
        list of str

        Raises
        ------
        TypeError
            If `metrics` is not a `StepMetrics`.
        ValueError
            If `metrics` was measured with another settling band or hold.
        """
        if not isinstance(metrics, StepMetrics):
            raise TypeError(f"metrics must be a StepMetrics (from rl.step_metrics); got {type(metrics).__name__}")
        if abs(metrics.band - self.band) > 1e-12:
            raise ValueError(f"metrics were measured with band = {metrics.band:g}, the specification's band is "
                             f"{self.band:g}: measure with rl.step_metrics(response, band={self.band:g})")
        if metrics.hold != self.hold:
            raise ValueError(f"metrics were measured with hold = {metrics.hold:g} s, the specification's hold is "
                             f"{self.hold:g} s: measure with rl.step_metrics(response, hold={self.hold:g})")
        broken = []
        if not metrics.overshoot_pct <= self.overshoot_max_pct:
            broken.append(f"overshoot {metrics.overshoot_pct:.3g} % > {self.overshoot_max_pct:g} %")
        if metrics.peak_speed > metrics.speed_max:
            broken.append(f"speed: peak {metrics.peak_speed:.3g} m/s > limit {metrics.speed_max:g} m/s")
        if not self.allow_saturation and metrics.saturated_fraction > 0:
            broken.append(f"saturation: thrust saturated {100 * metrics.saturated_fraction:.3g} % of the run "
                          f"(limit {metrics.thrust_max:.3g} N)")
        if not abs(metrics.steady_state_error) <= self.error_max:
            broken.append(f"steady-state error {metrics.steady_state_error:.3g} m, |error| > {self.error_max:g} m")
        if metrics.settling_time is None:
            held = f" for more than {self.hold:g} s" if self.hold > 0 else ""
            broken.append(f"settling: not within the {100 * self.band:g} % band{held} by the end of the run")
        return broken

    def met(self, metrics: StepMetrics) -> bool:
        """Whether `metrics` meets every clause: ``not self.violations(metrics)``."""
        return not self.violations(metrics)


PAPER_SPECIFICATION = Specification()
"""The paper's specification: overshoot <= 1 %, ``|final error| <= 1 cm``, the speed limit, no saturation, 2 % band."""
