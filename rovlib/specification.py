"""The paper's design specification, once: what "meets the specification" means everywhere in rovlib.

The paper asks for at most 1 % overshoot, null steady-state error and a vertical speed within each vehicle's limit,
designing "avoiding saturation of physical limitations", with the shortest settling time. A finite run can only
check that the error has become small: `Specification.error_max` says how small. Metrics, tuning, the labs, the
two-degree-of-freedom designs and the batch runs all apply `PAPER_SPECIFICATION` (or an explicit other instance).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from ._validate import boolean, fraction, nonnegative, number
from .metrics import StepMetrics

__all__ = ["Clause", "Violation", "Specification", "PAPER_SPECIFICATION"]


class Clause(enum.Enum):
    """The clauses of a `Specification`, in the order `Specification.violations` reports them.

    Each value is the clause's name as the messages and the readouts write it.
    """

    OVERSHOOT = "overshoot"
    SPEED = "speed"
    SATURATION = "saturation"
    STEADY_STATE_ERROR = "steady-state error"
    SETTLING = "settling"


@dataclass(frozen=True)
class Violation:
    """One broken clause of a `Specification`.

    Attributes
    ----------
    clause : Clause
        The clause broken; readers of a verdict read this, never the message.
    value : float
        What was measured: overshoot [%], peak speed [m/s], saturated fraction of the run, steady-state error
        [m], or the settling time [s] (NaN: not settled in the run). NaN wherever the metric is missing.
    limit : float
        The clause's limit in the same unit: the largest overshoot [%], the plant's speed limit [m/s], 0 (no
        saturation), the largest ``|error|`` [m], or the settling hold [s].
    message : str
        The verdict for people, starting with the clause's name (``clause.value``).
    """

    clause: Clause
    value: float
    limit: float
    message: str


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
    >>> [v.clause.value for v in rl.PAPER_SPECIFICATION.violations(m)]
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

    def violations(self, metrics: StepMetrics) -> list[Violation]:
        """What `metrics` breaks; empty when the specification is met.

        One `Violation` per broken clause, in the order of `Clause`: overshoot, speed, saturation, steady-state
        error, settling (not settled in the run). A metric that is NaN (missing) breaks its clause: a NaN
        overshoot, peak speed or steady-state error, a NaN saturated fraction or peak thrust (saturation, even
        when saturation is allowed), a NaN settling time.

        Parameters
        ----------
        metrics : StepMetrics
            Metrics measured with this specification's `band` and `hold`.

        Returns
        -------
        list of Violation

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
            raise ValueError(f"metrics were measured with hold = {metrics.hold!r} s, the specification's hold is "
                             f"{self.hold!r} s: measure with rl.step_metrics(response, hold={self.hold!r})")
        m, broken = metrics, []
        if not m.overshoot_pct <= self.overshoot_max_pct:
            broken.append(Violation(Clause.OVERSHOOT, m.overshoot_pct, self.overshoot_max_pct,
                                    f"overshoot {m.overshoot_pct:.3g} % > {self.overshoot_max_pct:g} %"))
        if not m.peak_speed <= m.speed_max:
            broken.append(Violation(Clause.SPEED, m.peak_speed, m.speed_max,
                                    f"speed: peak {m.peak_speed:.4g} m/s > limit {m.speed_max:g} m/s"))
        unknown = math.isnan(m.saturated_fraction) or math.isnan(m.peak_thrust)
        if unknown or (not self.allow_saturation and m.saturated_fraction > 0):
            broken.append(Violation(Clause.SATURATION, m.saturated_fraction, 0.0,
                                    f"saturation: thrust saturated {100 * m.saturated_fraction:.3g} % of the run "
                                    f"(limit {m.thrust_max:.3g} N)" if not unknown else
                                    "saturation: the thrust is not known (NaN)"))
        if not abs(m.steady_state_error) <= self.error_max:
            broken.append(Violation(Clause.STEADY_STATE_ERROR, m.steady_state_error, self.error_max,
                                    f"steady-state error {m.steady_state_error:.3g} m, |error| > {self.error_max:g} m"))
        if math.isnan(m.settling_time):
            held = f" for more than {self.hold:g} s" if self.hold > 0 else ""
            broken.append(Violation(Clause.SETTLING, m.settling_time, self.hold,
                                    f"settling: not within the {100 * self.band:g} % band{held} by the end of the run"))
        return broken

    def met(self, metrics: StepMetrics) -> bool:
        """Whether `metrics` meets every clause: ``not self.violations(metrics)``."""
        return not self.violations(metrics)


PAPER_SPECIFICATION = Specification()
"""The paper's specification: overshoot <= 1 %, ``|final error| <= 1 cm``, the speed limit, no saturation, 2 % band."""
