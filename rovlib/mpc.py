"""Model predictive depth control: a constrained optimal move, planned again at every sample.

The law is a `rovlib.parts.Law` with a sample time of its own, which `rovlib.simulate` runs at that sample time.
At each sample ``t_k = k T`` it plans the next `horizon` holds on a model, applies the first and plans again.

**Prediction model.** The law's thrust is the feedback linearization of the heave model
``m z'' + c z'|z'| + d = u``::

    u = m_hat v + c_hat w|w| + d_hat,

so that on the model the depth is a double integrator ``z'' = v``. With v held over each sample (zero-order hold)
its exact discretization is, for the state ``x = (z, w)`` [m, m/s],

    x_(j+1) = A x_j + B v_j,     A = [[1, T], [0, 1]],     B = [T**2 / 2, T],

and over the horizon the states are affine in the stacked accelerations ``V = (v_0 .. v_(N-1))`` [m/s^2]:
``w_j = w_0 + T sum_(i<j) v_i`` and ``z_j = z_0 + j T w_0 + T**2 sum_(i<j) (j - i - 1/2) v_i`` (the *condensed*
prediction, `prediction_matrices`).

**Cost.** ``J = sum_(j=1..N) [q_z (z_j - r)**2 + q_w w_j**2] + rho sum_(j<N) v_j**2`` with a heavy depth weight
and a light effort weight: the plan rides the constraints, as the minimum-time move of `rovlib.optimal` does.

**Constraints.**

* *Thrust*, ``|m_hat v_j + c_hat w_j|w_j| + d_hat| <= u_lim``: the set of allowed v depends on the speed. A box
  ``|v| <= (thrust_max - c w_max**2) / m`` holds at every admissible speed, but it is conservative: at rest the
  thruster could give ``thrust_max / m``, and while braking from a downward speed the drag helps, allowing
  ``(thrust_max + c w**2) / m``; the box throws both away and makes the move slower. Instead the drag is linearized
  along the predicted speeds ``w_hat_j``, ``w|w| ~ w_hat|w_hat| + 2 |w_hat| (w - w_hat)``, which keeps the
  constraint linear in V (w_j is affine in V). The drag of hold j is taken at the middle of the hold,
  ``w_j + T v_j / 2``, which the thrust then also uses: over a hold the true speed, and with it the drag, changes.
  The QP is solved up to `ITERATIONS` times per sample, each time linearized along the previous solution's
  predicted speeds (the first time along the measured speed held), so the law keeps no state between samples; it
  stops early when a solution's speeds are those it was linearized along (within `LINEARIZATION_TOLERANCE`), as
  the next QP would be the same one: at rest, after one solve.
* *Speed*, ``|w_j| <= w_lim`` for j = 1..N. Under a constant thrust the speed is monotone over a hold, so the speed
  between samples stays between its values at the samples: the limit at the samples is the limit in continuous
  time.
* *No overshoot*: the plan stays on its side of the target, ``(r - z_j) sign(r - z_0) >= -a`` with a small
  allowance a (`OVERSHOOT_ALLOWANCE`): a quadratic cost alone would trade a little overshoot for a faster approach.
* *Terminal*: ``z_N = r`` and ``w_N = 0``, at the target at rest.

A nominal QP found infeasible (after a disturbance, say) is solved again with the soft constraints below.

**Why the loop is stable** (nominal model, no disturbance). With the terminal constraint, the plan found at t_k,
shifted by one sample and completed with ``v = 0`` (at rest at the target, which needs no thrust and meets every
constraint), is feasible at t_(k+1): the problem stays feasible. Its cost is the optimal one minus the first stage,
so the optimal cost, which is zero only at rest at the target, decreases along the closed loop by at least that
stage: it is a Lyapunov function, and the vehicle reaches the target at rest. The horizon must be long enough for
the first plan to exist: by default it covers the minimum-time move `rovlib.minimum_time` with some spare
(`HORIZON_FACTOR`).

**Robust design** (``robust=True``), for true masses and drags off the model by the factors of
`rovlib.twodof.MASS_FACTORS` and `rovlib.twodof.DRAG_FACTORS`:

* *tightening*: the hold applied now may use the whole thrust limit, the later holds of the plan keep a reserve
  growing to `braking_margin` of it over `TIGHTENING_SAMPLES` holds, so that the plan brakes early enough for the
  heaviest, least draggy plant and the next samples' plans have thrust left to correct with; the speed at the next
  sample is kept within the limit for every mass and drag of the ranges (the change ``T v_0`` off by up to
  ``m_hat / m_min - 1``, plus the drag the model cancels and the true vehicle does not), the later speeds within
  ``(1 - ROBUST_SPEED_MARGIN)`` of it;
* *soft constraints*: the speed and terminal constraints get a slack variable with a large penalty
  (`SLACK_WEIGHT`), so the QP is feasible from any state (an unexpected speed, a disturbance);
* *offset-free action*: a trim estimate ``d_hat = k_i sigma`` from the law's integral state, a conditional
  integral ``sigma' = r - z`` that runs only within `integral_band` of the target and below `INTEGRAL_SPEED` of
  the speed limit (it cannot wind up during the move). At rest off the target the integral keeps moving
  ``d_hat``, so a constant disturbance leaves no offset; the effort weight (1e-2, not less) keeps the
  loop near the target from ringing on a light plant (at 1e-3 SIRI x0.8, drag x0.7, under a 5 N disturbance
  chatters between the thrust limits).

**Results** (8 m step, sample time 0.5 s, the one simulator, `rovlib.step_metrics` on the continuous response;
tests/test_mpc.py checks them): nominal settling time 0.964, 0.974 and 0.934 T_min on SIRI, RRC and NEROV (the 2 %
band is entered before the move ends), every limit kept; robust, on the nine mismatched plants, at most 1.077,
1.058 and 1.061 T_min, every clause of `rovlib.PAPER_SPECIFICATION` met.

The thrust applied is ``m_hat v_0 + c_hat w|w| + d_hat``, clipped to the plant's limit (the QP already keeps it
within the limit; the clip guards against a failed solve). Each QP is dense and small (N variables, about 4 N
inequalities) and is solved by DAQP, the dual active-set solver pinned in ``environment.txt``; `solve_qp` is that
call, and `QuadraticProgram` the problem it takes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._validate import boolean, integer, nonnegative, number, positive, distance as check_distance
from .optimal import minimum_time
from .twodof import DRAG_FACTORS, MASS_FACTORS
from .vehicles import Vehicle, get_vehicle

__all__ = ["ModelPredictive", "mpc_design", "prediction_matrices", "QuadraticProgram", "solve_qp", "ITERATIONS",
           "LINEARIZATION_TOLERANCE", "HORIZON_FACTOR", "MAX_HORIZON", "SLACK_WEIGHT", "braking_margin",
           "ROBUST_SPEED_MARGIN", "TIGHTENING_SAMPLES", "INTEGRAL_SPEED", "INTEGRAL_GAIN", "INTEGRAL_BAND", "OVERSHOOT_ALLOWANCE",
           "PRIMAL_TOLERANCE", "NOMINAL_SPEED_MARGIN", "PredictedPlan", "predicted_plan"]

ITERATIONS = 3
"""Most QP solves per sample, each linearizing the drag along the previous solve's predicted speeds."""

LINEARIZATION_TOLERANCE = 1e-10
"""The solves of a sample stop when the predicted speeds differ from those the QP was linearized along by at most
this fraction of the speed limit (a later QP would be the same one, to rounding)."""

HORIZON_FACTOR = 1.3
"""Default horizon: this many times the minimum-time move ``T_min`` (`rovlib.minimum_time`), plus two samples."""

MAX_HORIZON = 400
"""Longest horizon [samples]: the QP has one variable per sample."""

SLACK_WEIGHT = 1e5
"""Penalty on the slack of a soft constraint (linear and quadratic), per unit of the constraint."""

ROBUST_SPEED_MARGIN = 0.02
"""Fraction of the speed limit the robust design keeps in reserve."""

TIGHTENING_SAMPLES = 4
"""Holds over which the robust design's thrust reserve grows from none (the hold applied now) to its full size."""

INTEGRAL_SPEED = 0.05
"""The conditional integral runs only below this fraction of the speed limit (and within its band)."""

OVERSHOOT_ALLOWANCE = 0.002
"""How far past the target the plan may go, as a fraction of the design's distance (the specification allows
1 %); a little room keeps the constraints of a vehicle at rest at the target from all being active at once."""

INTEGRAL_GAIN = 0.2
"""The robust design's integral gain over the model mass, ``k_i / m`` [1/s^3]: a slow pole well below the loop's."""

INTEGRAL_BAND = 0.01
"""The conditional integral runs only within this fraction of the design's distance of the target."""

NOMINAL_SPEED_MARGIN = 1e-6
"""The nominal design's speed reserve, a fraction of the limit: the thrust's drag term is the model's at the middle
of each hold, so the true speed at the end of a hold may differ from the plan's by rounding."""

PRIMAL_TOLERANCE = 1e-10
"""DAQP's primal feasibility tolerance (its default 1e-6 would let a plan cruise 1e-6 m/s over the speed limit)."""

_INFINITY = 1e30


def prediction_matrices(sample_time: float, horizon: int) -> tuple[np.ndarray, np.ndarray]:
    """The condensed prediction of the sampled double integrator ``z'' = v`` with a zero-order hold.

    Parameters
    ----------
    sample_time : float
        Hold length T, in [1e-6, 1e4] s.
    horizon : int
        Number of holds N, in [1, `MAX_HORIZON`].

    Returns
    -------
    (Gz, Gw) : tuple of ndarray, each (N, N)
        Row j - 1 gives ``z_j`` [m] and ``w_j`` [m/s] for j = 1..N as ``Gz @ V`` and ``Gw @ V`` plus the free
        response ``z_0 + j T w_0`` and ``w_0``, with ``V`` the accelerations held [m/s^2]:
        ``Gz[j-1, i] = T**2 (j - i - 1/2)`` and ``Gw[j-1, i] = T`` for i < j, zero otherwise.

    Raises
    ------
    ValueError, TypeError
        If `sample_time` or `horizon` is out of range or of the wrong type.

    Examples
    --------
    >>> Gz, Gw = prediction_matrices(1.0, 2)
    >>> Gz.tolist(), Gw.tolist()
    ([[0.5, 0.0], [1.5, 0.5]], [[1.0, 0.0], [1.0, 1.0]])
    """
    T = number("sample_time", sample_time, "s", low=1e-6, high=1e4)
    N = integer("horizon", horizon, low=1, high=MAX_HORIZON)
    j = np.arange(1, N + 1)[:, None]
    i = np.arange(N)[None, :]
    below = i < j
    return np.where(below, T * T * (j - i - 0.5), 0.0), np.where(below, T, 0.0)


@dataclass(frozen=True)
class QuadraticProgram:
    """A dense QP: minimize ``x' H x / 2 + f' x`` subject to ``A x <= b`` and ``E x = e``.

    Attributes
    ----------
    H : ndarray (n, n)
        Symmetric positive definite Hessian.
    f : ndarray (n,)
        Linear cost.
    A, b : ndarray (p, n), (p,)
        Inequality constraints.
    E, e : ndarray (q, n), (q,)
        Equality constraints (q may be 0).
    """

    H: np.ndarray
    f: np.ndarray
    A: np.ndarray
    b: np.ndarray
    E: np.ndarray
    e: np.ndarray


def solve_qp(problem: QuadraticProgram) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Solve a `QuadraticProgram` with DAQP.

    Parameters
    ----------
    problem : QuadraticProgram

    Returns
    -------
    (x, multipliers_inequality, multipliers_equality) or None
        The optimum and the Lagrange multipliers (``>= 0`` for the inequalities, such that
        ``H x + f + A' mu + E' nu = 0``); None if DAQP reports the problem infeasible or fails.

    Raises
    ------
    TypeError
        If `problem` is not a QuadraticProgram.
    """
    import daqp

    if not isinstance(problem, QuadraticProgram):
        raise TypeError(f"problem must be a QuadraticProgram; got {type(problem).__name__}")
    q = len(problem.e)
    A = np.ascontiguousarray(np.vstack([problem.E, problem.A]))
    upper = np.concatenate([problem.e, problem.b])
    lower = np.concatenate([problem.e, np.full(len(problem.b), -_INFINITY)])
    sense = np.zeros(len(upper), dtype=np.int32)
    sense[:q] = 5
    x, _, flag, info = daqp.solve(np.ascontiguousarray(problem.H), np.ascontiguousarray(problem.f), A, upper, lower,
                                  sense, primal_tol=PRIMAL_TOLERANCE)
    if flag < 1:
        return None
    lam = np.asarray(info["lam"], dtype=float)
    return np.asarray(x, dtype=float), lam[q:], lam[:q]


@dataclass(frozen=True)
class ModelPredictive:
    """A model predictive depth controller: the law and the sample time `rovlib.simulate` runs it at.

    Build it with `mpc_design`; the module docstring derives the formulation. Every field is checked as
    `mpc_design` checks its arguments (weights in [1e-12, 1e12], `speed_weight` from 0, margins in [0, 1),
    `k_integral`, `integral_band` and `overshoot_allowance` in [0, 1e9], the errors in [0, 10]).

    Parameters
    ----------
    model : Vehicle
        The model the law predicts with (its mass and drag) and whose limits it keeps.
    sample_time : float
        Sample time T [s]; `rovlib.simulate` runs the law at it.
    horizon : int
        Holds planned at each sample, N.
    robust : bool
        Whether the design is the robust one (tightening, soft constraints, integral action).
    thrust_margin, speed_margin : float
        Fractions of the thrust and speed limits kept in reserve.
    depth_weight, speed_weight, effort_weight : float
        q_z [1/m^2], q_w [s^2/m^2] and rho [s^4/m^2] of the cost.
    k_integral : float
        Gain of the trim estimate ``d_hat = k_integral sigma`` [N/(m s)]; 0 without integral action.
    integral_band : float
        Depth error within which the integral runs [m].
    overshoot_allowance : float
        How far past the target the plan may go [m].
    mass_error, drag_error : float
        Largest relative error of the model's mass seen from its acceleration, ``m_hat / m_min - 1``, and of its
        drag, ``(c_hat - c_min) / m_min * m_hat / c_hat``: what the robust speed rows of the next sample allow for.
    """

    model: Vehicle
    sample_time: float
    horizon: int
    robust: bool
    thrust_margin: float
    speed_margin: float
    depth_weight: float = 1.0
    speed_weight: float = 0.0
    effort_weight: float = 1e-2
    k_integral: float = 0.0
    integral_band: float = 0.0
    overshoot_allowance: float = 0.0
    mass_error: float = 0.0
    drag_error: float = 0.0
    _prediction: tuple = field(default=None, init=False, repr=False, compare=False)
    _midpoint: np.ndarray = field(default=None, init=False, repr=False, compare=False)
    _hessian: np.ndarray = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", get_vehicle(self.model, "model"))
        m = self.model
        time_scale = m.mass / math.sqrt(m.drag * m.thrust_max)
        object.__setattr__(self, "sample_time", number("sample_time", self.sample_time, "s", low=0.0,
                                                       high=time_scale, low_open=True))
        object.__setattr__(self, "horizon", integer("horizon", self.horizon, low=2, high=MAX_HORIZON))
        object.__setattr__(self, "robust", boolean("robust", self.robust))
        for name in ("thrust_margin", "speed_margin"):
            object.__setattr__(self, name, number(name, getattr(self, name), "fraction of the limit", low=0.0,
                                                  high=1.0, high_open=True))
        for name, unit in (("depth_weight", "1/m^2"), ("effort_weight", "s^4/m^2")):
            object.__setattr__(self, name, number(name, getattr(self, name), unit, low=1e-12, high=1e12))
        object.__setattr__(self, "speed_weight", number("speed_weight", self.speed_weight, "s^2/m^2", low=0.0,
                                                        high=1e12))
        for name, unit in (("k_integral", "N/(m s)"), ("integral_band", "m"), ("overshoot_allowance", "m")):
            object.__setattr__(self, name, number(name, getattr(self, name), unit, low=0.0, high=1e9))
        for name in ("mass_error", "drag_error"):
            object.__setattr__(self, name, number(name, getattr(self, name), "fraction", low=0.0, high=10.0))
        object.__setattr__(self, "_prediction", prediction_matrices(self.sample_time, self.horizon))
        Gw = self._prediction[1]
        # The speed at the middle of hold j, w_0 + M @ V: the speed at its start plus half its change.
        Gz = self._prediction[0]
        object.__setattr__(self, "_hessian", 2.0 * (self.depth_weight * Gz.T @ Gz + self.speed_weight * Gw.T @ Gw
                                                    + self.effort_weight * np.eye(self.horizon)))
        object.__setattr__(self, "_midpoint", np.vstack([np.zeros((1, self.horizon)), Gw[:-1]])
                           + 0.5 * self.sample_time * np.eye(self.horizon))

    @property
    def law(self) -> ModelPredictive:
        """The law `rovlib.simulate` calls: the controller itself (a `rovlib.parts.Law`)."""
        return self

    @property
    def time_scale(self) -> float:
        """The model's speed time constant ``m / sqrt(c thrust_max)`` [s]: the longest sample time allowed."""
        m = self.model
        return m.mass / math.sqrt(m.drag * m.thrust_max)

    @property
    def thrust_limits(self) -> np.ndarray:
        """The thrust the plan may ask for at each hold j = 0..N-1 [N]: ``thrust_max`` at j = 0, then a reserve
        growing to ``thrust_margin thrust_max`` over `TIGHTENING_SAMPLES` holds: the feedback of later samples
        spends it on what the model got wrong."""
        j = np.arange(self.horizon)
        return self.model.thrust_max * (1.0 - self.thrust_margin * np.minimum(1.0, j / TIGHTENING_SAMPLES))

    @property
    def speed_limit(self) -> float:
        """The speed the plan may reach, ``(1 - speed_margin) speed_max`` [m/s]."""
        return (1.0 - self.speed_margin) * self.model.speed_max

    def problem(self, z: float, w: float, r: float, trim: float = 0.0, speeds=None, soft: bool = False
                ) -> QuadraticProgram:
        """The QP of one sample: variables V (N accelerations [m/s^2]), then, if robust, two slacks.

        Parameters
        ----------
        z, w : float
            Measured depth [m] and speed [m/s].
        r : float
            Target depth [m].
        trim : float, optional
            Trim estimate d_hat [N]; default 0.
        speeds : array_like (N,), optional
            Speeds ``w_hat_0 .. w_hat_(N-1)`` at the middle of each hold to linearize the drag along [m/s];
            default `w` at every hold. The thrust of hold j is ``m_hat v_j + c_hat w_mid|w_mid| + d_hat`` with
            ``w_mid = w_j + T v_j / 2``, the model's drag at the middle of the hold.
        soft : bool, optional
            Soft constraints even in a nominal design (its fallback when the hard QP is infeasible); default
            False.

        Returns
        -------
        QuadraticProgram
        """
        Gz, Gw = self._prediction
        N, T = self.horizon, self.sample_time
        m, c = self.model.mass, self.model.drag
        j = np.arange(1, N + 1)
        z_free, w_free = z + j * T * w, np.full(N, float(w))
        qz, qw = self.depth_weight, self.speed_weight
        H = self._hessian
        f = 2.0 * (qz * (z_free - r) @ Gz + qw * w_free @ Gw)
        w_hat = np.full(N, float(w)) if speeds is None else np.array(speeds, dtype=float)
        slope = 2.0 * np.abs(w_hat)
        thrust = m * np.eye(N) + c * slope[:, None] * self._midpoint
        offset = c * (w_hat * np.abs(w_hat) + slope * (w - w_hat)) + trim
        u_lim, w_lim = self.thrust_limits, self.speed_limit
        side = 1.0 if r >= z else -1.0  # no overshoot: the plan stays on this side of the target
        A = [thrust, -thrust, Gw, -Gw, side * Gz]
        b = [u_lim - offset, u_lim + offset, w_lim - w_free, w_lim + w_free,
             side * (r - z_free) + self.overshoot_allowance]
        if self.robust:
            # The speed the TRUE vehicle reaches at the next sample, whatever its mass and drag in the ranges: the
            # change T v_0 off by up to a fraction `mass_error`, plus the drag the model cancels and it does not.
            T = self.sample_time
            drift = T * self.drag_error * self.model.drag * w * w / self.model.mass
            row = np.zeros((4, N))
            row[:, 0] = T * np.array([1.0 + self.mass_error, 1.0 - self.mass_error,
                                      -(1.0 + self.mass_error), -(1.0 - self.mass_error)])
            A.append(row)
            b.append(np.array([w_lim - w - drift] * 2 + [w_lim + w - drift] * 2))
        A, b = np.vstack(A), np.concatenate(b)
        E = np.vstack([Gz[-1], Gw[-1]])
        e = np.array([r - z_free[-1], -w_free[-1]])
        if not (soft or self.robust):
            return QuadraticProgram(H, f, A, b, E, e)
        # Soft speed, overshoot and terminal constraints: slack s_w on the speed and overshoot rows, s_t on the
        # terminal rows.
        n = N + 2
        H_soft = np.zeros((n, n))
        H_soft[:N, :N] = H
        H_soft[N, N] = H_soft[N + 1, N + 1] = 2.0 * SLACK_WEIGHT
        f_soft = np.concatenate([f, [SLACK_WEIGHT, SLACK_WEIGHT]])
        speed_rows = np.zeros((len(b), 2))
        speed_rows[2 * N:, 0] = -1.0  # the speed and overshoot rows, and the robust speed rows
        terminal = np.vstack([E, -E])
        A_soft = np.vstack([np.hstack([A, speed_rows]),
                            np.hstack([terminal, np.tile([[0.0, -1.0]], (4, 1))]),
                            np.hstack([np.zeros((2, N)), -np.eye(2)])])
        b_soft = np.concatenate([b, e, -e, [0.0, 0.0]])
        return QuadraticProgram(H_soft, f_soft, A_soft, b_soft, np.zeros((0, n)), np.zeros(0))

    def plan(self, z: float, w: float, r: float, trim: float = 0.0) -> np.ndarray | None:
        """The planned accelerations ``v_0 .. v_(N-1)`` [m/s^2] after up to `ITERATIONS` linearizations (fewer once
        the predicted speeds are those linearized along, within `LINEARIZATION_TOLERANCE`); None if a QP failed
        (infeasible)."""
        Gz, Gw = self._prediction
        speeds, V = None, None
        soft = False
        for _ in range(ITERATIONS):
            solution = solve_qp(self.problem(z, w, r, trim, speeds, soft))
            if solution is None and not soft:
                soft = True
                solution = solve_qp(self.problem(z, w, r, trim, speeds, soft))
            if solution is None:
                return V
            V = solution[0][:self.horizon]
            predicted = w + self._midpoint @ V
            change = np.max(np.abs(predicted - (w if speeds is None else speeds)))
            speeds = predicted
            if change <= LINEARIZATION_TOLERANCE * self.model.speed_max:
                break
        return V

    def _command(self, z: float, w: float, integral: float, r: float) -> float:
        trim = self.k_integral * integral
        V = self.plan(z, w, r, trim)
        m = self.model
        if V is None:  # no plan: brake to rest with the largest thrust the limit allows
            v = -math.copysign(m.thrust_max, w) / m.mass if w else 0.0
        else:
            v = float(V[0])
        mid = w + 0.5 * self.sample_time * v
        u = m.mass * v + m.drag * mid * abs(mid) + trim
        return min(max(u, -m.thrust_max), m.thrust_max)

    def thrust_command(self, z, w, integral, r, r_dot=0.0, r_ddot=0.0):
        """Thrust [N]: ``m_hat v_0 + c_hat w|w| + d_hat`` clipped to the thrust limit, v_0 the plan's first hold.

        Parameters
        ----------
        z, w : float or array_like
            Measured depth [m] and speed [m/s].
        integral : float or array_like
            The conditional integral sigma [m s].
        r, r_dot, r_ddot : float or array_like
            Target depth [m]; its rate and acceleration are not used (the law plans its own move to r).

        Returns
        -------
        float or ndarray
            ``u_cmd`` [N], an array for array arguments.
        """
        if all(isinstance(x, float) for x in (z, w, integral, r)):
            return self._command(z, w, integral, r)
        z, w, integral, r = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (z, w, integral, r)))
        return np.vectorize(self._command, otypes=[float])(z, w, integral, r)

    def integral_rate(self, z, w, integral, r, u_cmd, u):
        """Rate of the conditional integral [m]: ``r - z`` within `integral_band` of the target, else 0.

        Parameters
        ----------
        z, w, integral, r : float
            As in `thrust_command`.
        u_cmd, u : float
            The command and its clip [N] (not used).

        Returns
        -------
        float
            ``d sigma / dt`` [m].
        """
        e = r - z
        near = abs(e) < self.integral_band and abs(w) < INTEGRAL_SPEED * self.model.speed_max
        return e if self.k_integral and near else 0.0

    def check_reference(self, reference) -> None:
        """Refuse a reference that is not piecewise constant: the law plans its own move to a set point.

        Raises
        ------
        ValueError
            If `reference` is not a step or a staircase.
        """
        from .references import Staircase

        if not isinstance(reference, Staircase):
            raise ValueError("reference must be a step or a staircase (rl.step, rl.staircase): the model "
                             "predictive law plans its own move to each set point")


def mpc_design(vehicle: Vehicle | str, distance: float = 8.0, *, robust: bool = False, sample_time: float = 0.5,
               horizon: int | None = None) -> ModelPredictive:
    """A model predictive depth controller for a vehicle and a move.

    Parameters
    ----------
    vehicle : Vehicle or str
        The model (mass, drag) and the limits (thrust, speed) the controller plans with.
    distance : float, optional
        The depth change the default horizon is sized for, in [1e-9, 1e5] m; default 8.
    robust : bool, optional
        If True: tightened limits (`ROBUST_THRUST_MARGIN`, `ROBUST_SPEED_MARGIN`), soft speed and terminal
        constraints, and integral action, for the mismatched plants of `rovlib.twodof.mismatched_plants`. Default
        False: the nominal design, hard constraints, no reserve, no integral.
    sample_time : float, optional
        Sample time T, > 0 and at most the vehicle's speed time constant ``m / sqrt(c thrust_max)`` [s]; default
        0.5.
    horizon : int, optional
        Holds planned at each sample, in [2, `MAX_HORIZON`]; default None: ``ceil(HORIZON_FACTOR T_min / T) + 2``,
        which covers the minimum-time move (`rovlib.minimum_time`) over `distance`.

    Returns
    -------
    ModelPredictive

    Raises
    ------
    ValueError
        If a number is out of range (the default horizon too: a long move with a short sample time).
    TypeError
        If `vehicle` is neither a Vehicle nor a name, `robust` is not a bool, or a number is not a real number
        (`horizon`: not an integer).

    Examples
    --------
    >>> import rovlib as rl
    >>> from rovlib.mpc import mpc_design
    >>> design = mpc_design(rl.SIRI)
    >>> design.sample_time, design.horizon
    (0.5, 46)
    """
    model = get_vehicle(vehicle)
    distance = check_distance("distance", distance)
    robust = boolean("robust", robust)
    time_scale = model.mass / math.sqrt(model.drag * model.thrust_max)
    sample_time = number("sample_time", sample_time, "s", low=0.0, high=time_scale, low_open=True)
    if horizon is None:
        steps = HORIZON_FACTOR * minimum_time(model, distance).duration / sample_time + 2.0
        if not steps <= MAX_HORIZON:
            raise ValueError(f"distance and sample_time: the default horizon, {HORIZON_FACTOR:g} T_min / "
                             f"sample_time + 2 = {steps:.4g} samples, must be at most {MAX_HORIZON}; shorten the "
                             f"move, raise sample_time or give a horizon")
        horizon = int(math.ceil(steps))
    else:
        horizon = integer("horizon", horizon, low=2, high=MAX_HORIZON)
    allowance = OVERSHOOT_ALLOWANCE * distance
    if not robust:
        return ModelPredictive(model, sample_time, horizon, False, 0.0, NOMINAL_SPEED_MARGIN,
                               overshoot_allowance=allowance)
    return ModelPredictive(model, sample_time, horizon, True, braking_margin(model), ROBUST_SPEED_MARGIN,
                           k_integral=INTEGRAL_GAIN * model.mass, integral_band=INTEGRAL_BAND * distance,
                           overshoot_allowance=allowance, mass_error=1.0 / min(MASS_FACTORS) - 1.0,
                           drag_error=(1.0 - min(DRAG_FACTORS)) / min(MASS_FACTORS))


def braking_margin(vehicle: Vehicle | str) -> float:
    """The thrust reserve of the robust design: the fraction of the limit its plans keep, so that every plant
    brakes at least as hard as planned.

    Parameters
    ----------
    vehicle : Vehicle or str
        The model.

    Returns
    -------
    float
        ``mu``, in [0, 1).

    Notes
    -----
    Braking from the speed ``w = min(speed_max, terminal_speed)`` the plan counts on the deceleration
    ``((1 - mu) u_max + c w**2) / m``; the heaviest, least draggy plant of `rovlib.twodof.MASS_FACTORS` and
    `rovlib.twodof.DRAG_FACTORS` gives ``(u_max + c_lo w**2) / m_hi`` at full thrust. ``mu`` makes them equal:
    ``mu = 1 - (m / m_hi) (1 + c_lo w**2 / u_max) + c w**2 / u_max``. A vehicle whose braking leans on its drag
    (NEROV cruises at its terminal speed, where the drag equals the thrust limit) needs the largest reserve.

    Examples
    --------
    >>> import rovlib as rl
    >>> round(braking_margin(rl.SIRI), 3), round(braking_margin(rl.NEROV), 3)
    (0.245, 0.583)
    """
    m = get_vehicle(vehicle)
    w = min(m.speed_max, m.terminal_speed)
    share = m.drag * w * w / m.thrust_max
    mu = 1.0 - (1.0 + min(DRAG_FACTORS) * share) / max(MASS_FACTORS) + share
    return min(max(mu, 0.0), 0.9)


@dataclass(frozen=True)
class PredictedPlan:
    """What a model predictive controller plans at one sample, on its model: the holds and the states they give.

    Attributes
    ----------
    t : ndarray (N + 1,)
        The sample times ``t_k + j T``, j = 0..N [s].
    z, w : ndarray (N + 1,)
        Predicted depth [m] and speed [m/s] at those times (the first is the state the plan starts from).
    v : ndarray (N,)
        The planned accelerations of the holds [m/s^2].
    u : ndarray (N,)
        The thrust of each hold, ``m_hat v_j + c_hat w_mid|w_mid| + d_hat`` with ``w_mid = w_j + T v_j / 2`` [N].
    cost : float
        The plan's cost ``sum_(j=1..N) [q_z (z_j - r)**2 + q_w w_j**2] + rho sum_(j<N) v_j**2``.
    """

    t: np.ndarray
    z: np.ndarray
    w: np.ndarray
    v: np.ndarray
    u: np.ndarray
    cost: float


def predicted_plan(controller: ModelPredictive, z: float, w: float, r: float, *, trim: float = 0.0,
                   start: float = 0.0) -> PredictedPlan | None:
    """The plan `ModelPredictive.plan` makes from one state, with the trajectory it predicts on the model.

    Parameters
    ----------
    controller : ModelPredictive
        The controller (`mpc_design`).
    z, w : float
        Depth [m] and speed [m/s] the plan starts from, within 1e5 m and 1e3 m/s.
    r : float
        Target depth [m], within 1e5 m.
    trim : float, optional
        Trim estimate d_hat [N], within 1e6 N; default 0.
    start : float, optional
        Time of the sample [s], in [0, 1e7]; default 0.

    Returns
    -------
    PredictedPlan or None
        None if no plan was found (every QP infeasible).

    Raises
    ------
    TypeError
        If `controller` is not a ModelPredictive or a number is not a real number.
    ValueError
        If a number is out of range.

    Examples
    --------
    >>> import rovlib as rl
    >>> plan = predicted_plan(mpc_design(rl.SIRI), 0.0, 0.0, 8.0)
    >>> round(float(plan.z[-1]), 6), abs(float(plan.w[-1])) < 1e-9
    (8.0, True)
    """
    if not isinstance(controller, ModelPredictive):
        raise TypeError(f"controller must be a ModelPredictive (rl.mpc_design); got {type(controller).__name__}")
    z = number("z", z, "m", low=-1e5, high=1e5)
    w = number("w", w, "m/s", low=-1e3, high=1e3)
    r = number("r", r, "m", low=-1e5, high=1e5)
    trim = number("trim", trim, "N", low=-1e6, high=1e6)
    start = number("start", start, "s", low=0.0, high=1e7)
    V = controller.plan(z, w, r, trim)
    if V is None:
        return None
    N, T = controller.horizon, controller.sample_time
    Gz, Gw = prediction_matrices(T, N)
    j = np.arange(1, N + 1)
    zs = np.concatenate([[z], z + j * T * w + Gz @ V])
    ws = np.concatenate([[w], w + Gw @ V])
    mid = ws[:-1] + 0.5 * T * V
    m = controller.model
    u = m.mass * V + m.drag * mid * np.abs(mid) + trim
    cost = float(controller.depth_weight * np.sum((zs[1:] - r) ** 2) + controller.speed_weight * np.sum(ws[1:] ** 2)
                 + controller.effort_weight * np.sum(V ** 2))
    return PredictedPlan(start + T * np.arange(N + 1), zs, ws, np.asarray(V, dtype=float), u, cost)
