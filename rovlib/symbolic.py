"""Symbolic derivations with sympy: the closed-loop error dynamics, the augmented system and the Riccati solution.

The book derives every law rather than copying it from the paper. Each function here starts from the heave model
``m z'' + c z'|z'| = u`` and the control law, and returns sympy objects that the chapters display.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = [
    "SYMBOLS", "ErrorDynamics", "flc_error_dynamics", "StateSpaceDerivation", "error_state_space",
    "AugmentedDerivation", "augmented_system", "RiccatiSolution", "riccati_error_model",
    "RestoringForces", "restoring_forces",
    "paper_error_state_space", "ReferenceTransfer", "reference_transfer",
]

t, p, s = sp.symbols("t p s")
m, c, lam, v = sp.symbols("m c lambda v", positive=True)
SYMBOLS = {"t": t, "p": p, "s": s, "m": m, "c": c, "lam": lam, "v": v}
"""The sympy symbols used throughout: time t, characteristic variable p, Laplace variable s, mass m, drag c,
FLC gain lambda and outer-loop thrust v."""


@dataclass(frozen=True)
class ErrorDynamics:
    """Closed-loop error dynamics of the FLC substituted into the plant.

    Attributes
    ----------
    law : sympy.Expr
        The thrust u as a function of z(t), r(t) and their derivatives.
    ode : sympy.Eq
        The resulting ODE in the error e(t) = r(t) - z(t), as ``e'' = ...``.
    characteristic : sympy.Expr
        Its characteristic polynomial in p.
    roots : list of sympy.Expr
        Roots of the characteristic polynomial (with multiplicity).
    """

    law: sp.Expr
    ode: sp.Eq
    characteristic: sp.Expr
    roots: list


def flc_error_dynamics(sign: str = "corrected") -> ErrorDynamics:
    """Substitute the FLC into ``m z'' + c z'|z'| = u`` and derive the error ODE.

    Parameters
    ----------
    sign : {"corrected", "printed"}
        ``"corrected"``: ``u = c z'|z'| + m (r'' + 2 lam e' + lam**2 e)``. ``"printed"``: the paper's Eq. 5,
        ``u = c z'|z'| + m (r'' - 2 lam e' - lam**2 e)``, with its own definition ``e = r - z``.

    Returns
    -------
    ErrorDynamics

    Raises
    ------
    ValueError
        If `sign` is neither ``"corrected"`` nor ``"printed"``.
    """
    if sign not in ("corrected", "printed"):
        raise ValueError(f"sign must be 'corrected' or 'printed'; got {sign!r}")
    z, r, e = sp.Function("z")(t), sp.Function("r")(t), sp.Function("e")(t)
    error = r - z
    k = 1 if sign == "corrected" else -1
    law = c * z.diff(t) * sp.Abs(z.diff(t)) + m * (r.diff(t, 2) + k * (2 * lam * error.diff(t) + lam**2 * error))
    z_ddot = sp.solve(sp.Eq(m * sp.Symbol("zdd") + c * z.diff(t) * sp.Abs(z.diff(t)), law), sp.Symbol("zdd"))[0]
    e_ddot = sp.simplify((r.diff(t, 2) - z_ddot).subs(z, r - e).doit())
    characteristic = sp.expand(p**2 - e_ddot.subs({e.diff(t, 2): p**2, e.diff(t): p, e: 1}))
    roots = [root for root, count in sp.roots(characteristic, p).items() for _ in range(count)]
    return ErrorDynamics(law=law, ode=sp.Eq(e.diff(t, 2), e_ddot), characteristic=characteristic, roots=roots)


@dataclass(frozen=True)
class StateSpaceDerivation:
    """The error model derived symbolically: ``x' = A x + B v``, ``y = C x``.

    Attributes
    ----------
    A, B, C : sympy.Matrix
        Matrices in the states `states`.
    states : tuple of sympy.Symbol
        ``(z - r, z' - r')``, written ``x1, x2``.
    rates : sympy.Matrix
        The derived ``[x1', x2']`` before reading off A and B.
    """

    A: sp.Matrix
    B: sp.Matrix
    C: sp.Matrix
    states: tuple
    rates: sp.Matrix


def error_state_space() -> StateSpaceDerivation:
    """Derive the error model (paper Eq. 6) from the plant and the corrected FLC plus an outer thrust v.

    Returns
    -------
    StateSpaceDerivation
        With ``x1 = z - r`` and ``x2 = z' - r'``: ``A = [[0, 1], [-lam**2, -2 lam]]``, ``B = [0, 1/m]``.
    """
    z, w, r, r_dot, r_ddot = sp.symbols("z w r rdot rddot", real=True)
    x1, x2 = sp.symbols("x1 x2", real=True)
    u_fl = c * w * sp.Abs(w) + m * (r_ddot + 2 * lam * (r_dot - w) + lam**2 * (r - z))
    z_ddot = (u_fl + v - c * w * sp.Abs(w)) / m
    rates = sp.Matrix([w - r_dot, z_ddot - r_ddot]).subs({z: x1 + r, w: x2 + r_dot})
    rates = sp.simplify(rates)
    A = rates.jacobian([x1, x2])
    B = rates.jacobian([v])
    return StateSpaceDerivation(A=A, B=B, C=sp.Matrix([[1, 0]]), states=(x1, x2), rates=rates)


@dataclass(frozen=True)
class AugmentedDerivation:
    """The integrator-augmented system under state feedback ``v = -K x_a``.

    Attributes
    ----------
    A, B : sympy.Matrix
        ``Aa = [[A, 0], [-C, 0]]`` and ``Ba = [B; 0]``.
    gains : tuple of sympy.Symbol
        ``(k1, k2, k3)``.
    controllability : sympy.Matrix
        ``[Ba, Aa Ba, Aa^2 Ba]``.
    characteristic : sympy.Expr
        ``det(s I - (Aa - Ba K))``, expanded in s.
    pole_gains : dict
        Gains that give the characteristic polynomial ``(s - p1)(s - p2)(s - p3)``, in the symbols `poles`.
    poles : tuple of sympy.Symbol
        ``(p1, p2, p3)``.
    """

    A: sp.Matrix
    B: sp.Matrix
    gains: tuple
    controllability: sp.Matrix
    characteristic: sp.Expr
    pole_gains: dict
    poles: tuple


def augmented_system() -> AugmentedDerivation:
    """Augment the derived error model with ``int(r - z) dt`` and derive its closed-loop polynomial (Eq. 8).

    Returns
    -------
    AugmentedDerivation
    """
    model = error_state_space()
    A = sp.Matrix(sp.BlockMatrix([[model.A, sp.zeros(2, 1)], [-model.C, sp.zeros(1, 1)]]))
    B = sp.Matrix.vstack(model.B, sp.zeros(1, 1))
    gains = sp.symbols("k1 k2 k3", real=True)
    K = sp.Matrix([gains])
    controllability = sp.Matrix.hstack(B, A * B, A * A * B)
    characteristic = sp.expand((s * sp.eye(3) - (A - B * K)).det())
    poles = sp.symbols("p1 p2 p3")
    desired = sp.expand((s - poles[0]) * (s - poles[1]) * (s - poles[2]))
    equations = [sp.Eq(characteristic.coeff(s, n), desired.coeff(s, n)) for n in range(3)]
    pole_gains = sp.solve(equations, gains, dict=True)[0]
    return AugmentedDerivation(A=A, B=B, gains=gains, controllability=controllability,
                               characteristic=characteristic, pole_gains=pole_gains, poles=poles)


@dataclass(frozen=True)
class RiccatiSolution:
    """Symbolic LQR solution of the two-state error model with ``Q = diag(q1, q2)`` and scalar R.

    Attributes
    ----------
    P : sympy.Matrix
        The stabilizing (positive definite) solution of ``A^T P + P A - P B R^-1 B^T P + Q = 0``.
    K : sympy.Matrix
        ``R^-1 B^T P``.
    equations : list of sympy.Expr
        The three independent entries of the Riccati equation, each = 0.
    weights : tuple of sympy.Symbol
        ``(q1, q2, R)``.
    root : sympy.Expr
        ``sqrt(R lam**4 m**2 + q1)``, the square root that every entry of P and K contains.
    """

    P: sp.Matrix
    K: sp.Matrix
    equations: list
    weights: tuple
    root: sp.Expr


def riccati_error_model() -> RiccatiSolution:
    """Solve the algebraic Riccati equation of the error model in closed form.

    The paper's Eq. 10 prints ``P B^-1 B' P``; the term is ``P B R^-1 B^T P`` (B is not square). Entry (1, 1) gives
    p12, then (2, 2) gives p22 and (1, 2) gives p11; at each step the root that makes P positive definite is kept.

    Returns
    -------
    RiccatiSolution
    """
    model = error_state_space()
    q1, q2, R = sp.symbols("q1 q2 R", positive=True)
    p11, p12, p22 = sp.symbols("p11 p12 p22", real=True)
    P = sp.Matrix([[p11, p12], [p12, p22]])
    A, B = model.A, model.B
    residual = A.T * P + P * A - P * B * B.T * P / R + sp.diag(q1, q2)
    equations = [sp.expand(residual[0, 0]), sp.expand(residual[0, 1]), sp.expand(residual[1, 1])]
    probe = {q1: 1, q2: 1, R: 1, m: 1, lam: sp.Rational(1, 10)}

    def positive_root(equation, unknown, known):
        roots = sp.solve(equation.subs(known), unknown)
        return next(root for root in roots if root.subs(probe).evalf() > 0)

    known = {}
    known[p12] = positive_root(equations[0], p12, known)
    known[p22] = positive_root(equations[2], p22, known)
    known[p11] = sp.solve(equations[1].subs(known), p11)[0]
    P = P.subs(known)
    return RiccatiSolution(P=P, K=sp.simplify(B.T * P / R), equations=equations, weights=(q1, q2, R),
                           root=sp.sqrt(R * lam**4 * m**2 + q1))


@dataclass(frozen=True)
class RestoringForces:
    """Fossen's restoring forces and moments ``g(eta)`` of a submerged vehicle, in body axes.

    Attributes
    ----------
    g : sympy.Matrix, shape (6, 1)
        ``[X, Y, Z, K, M, N]``: forces [N] and moments [N m] that appear as ``+ g`` on the left of paper Eq. 1.
    weight, buoyancy : sympy.Symbol
        W and B [N].
    r_g, r_b : tuple of sympy.Symbol
        Centres of gravity and buoyancy ``(x, y, z)`` in body axes [m] (z down).
    angles : tuple of sympy.Symbol
        Roll, pitch and yaw ``(phi, theta, psi)`` [rad].
    coincident_centres : dict
        Substitution ``r_b = r_g = 0``: both centres at the body origin (the paper's second and third assumptions).
    neutral_buoyancy : dict
        Substitution ``B = W``.
    """

    g: sp.Matrix
    weight: sp.Symbol
    buoyancy: sp.Symbol
    r_g: tuple
    r_b: tuple
    angles: tuple
    coincident_centres: dict
    neutral_buoyancy: dict


def restoring_forces() -> RestoringForces:
    """Derive the restoring vector ``g(eta)`` from the weight W at r_g and the buoyancy B at r_b.

    The weight points down and the buoyancy up in the inertial frame (z down); rotated into body axes by the
    roll-pitch-yaw matrix they give ``g = -[f_g + f_b; r_g x f_g + r_b x f_b]`` (Fossen 2011, Sec. 4.1).

    Returns
    -------
    RestoringForces
        In heave, ``g[2] = -(W - B) cos(theta) cos(phi)``: the paper's ``g = -(W - B)`` at zero attitude.
    """
    W, B = sp.symbols("W B", positive=True)
    phi, theta, psi = sp.symbols("phi theta psi", real=True)
    r_g = sp.symbols("x_g y_g z_g", real=True)
    r_b = sp.symbols("x_b y_b z_b", real=True)
    rx = sp.Matrix([[1, 0, 0], [0, sp.cos(phi), -sp.sin(phi)], [0, sp.sin(phi), sp.cos(phi)]])
    ry = sp.Matrix([[sp.cos(theta), 0, sp.sin(theta)], [0, 1, 0], [-sp.sin(theta), 0, sp.cos(theta)]])
    rz = sp.Matrix([[sp.cos(psi), -sp.sin(psi), 0], [sp.sin(psi), sp.cos(psi), 0], [0, 0, 1]])
    to_body = (rz * ry * rx).T
    f_g, f_b = to_body * sp.Matrix([0, 0, W]), to_body * sp.Matrix([0, 0, -B])
    moments = sp.Matrix(r_g).cross(f_g) + sp.Matrix(r_b).cross(f_b)
    g = sp.simplify(-sp.Matrix.vstack(f_g + f_b, moments))
    coincident = {**{q: 0 for q in r_b}, **{q: 0 for q in r_g}}
    return RestoringForces(g=g, weight=W, buoyancy=B, r_g=tuple(r_g), r_b=tuple(r_b), angles=(phi, theta, psi),
                           coincident_centres=coincident, neutral_buoyancy={B: W})


def paper_error_state_space() -> StateSpaceDerivation:
    """Derive the error model in the paper's states ``[z_d - z, (z_d - z)']`` (its Eq. 6 coordinates).

    The same plant, corrected FLC and outer thrust v as `error_state_space`, with ``x1 = r - z`` and
    ``x2 = r' - z'``. A shows the same ``[[0, 1], [-lam**2, -2 lam]]`` (the error dynamics are linear and
    homogeneous), but ``B = [0, -1/m]``: a downward thrust v reduces ``r - z``. The paper prints ``B = [0, 1/m]``.

    Returns
    -------
    StateSpaceDerivation
        With ``x1 = r - z`` and ``x2 = r' - z'``; `states` are the symbols ``x1, x2``.
    """
    z, w, r, r_dot, r_ddot = sp.symbols("z w r rdot rddot", real=True)
    x1, x2 = sp.symbols("x1 x2", real=True)
    u_fl = c * w * sp.Abs(w) + m * (r_ddot + 2 * lam * (r_dot - w) + lam**2 * (r - z))
    z_ddot = (u_fl + v - c * w * sp.Abs(w)) / m
    rates = sp.Matrix([r_dot - w, r_ddot - z_ddot]).subs({z: r - x1, w: r_dot - x2})
    rates = sp.simplify(rates)
    return StateSpaceDerivation(A=rates.jacobian([x1, x2]), B=rates.jacobian([v]), C=sp.Matrix([[1, 0]]),
                                states=(x1, x2), rates=rates)


@dataclass(frozen=True)
class ReferenceTransfer:
    """The transfer function from the reference depth r to the depth z under the FLC and state feedback.

    Attributes
    ----------
    transfer : sympy.Expr
        ``Z/R`` in s, m, lambda and the gains ``k1, k2, k3`` of ``v = -K x_a``.
    transfer_poles : sympy.Expr
        ``Z/R`` with the gains that place the closed-loop poles at ``p1, p2, p3`` (`AugmentedDerivation.pole_gains`).
    numerator, denominator : sympy.Expr
        Numerator and denominator of `transfer_poles`, expanded in s; the denominator is monic.
    zero : sympy.Expr
        The zero of `transfer_poles`, in ``p1, p2, p3``.
    gains, poles : tuple of sympy.Symbol
        ``(k1, k2, k3)`` and ``(p1, p2, p3)``.
    """

    transfer: sp.Expr
    transfer_poles: sp.Expr
    numerator: sp.Expr
    denominator: sp.Expr
    zero: sp.Expr
    gains: tuple
    poles: tuple


def reference_transfer() -> ReferenceTransfer:
    """Derive ``Z/R`` of plant + corrected FLC + integral state feedback, and its zero.

    For a piecewise-constant reference (``r' = r'' = 0``) the drag cancels and
    ``z'' = lam**2 (r - z) - 2 lam z' + v/m`` with ``v = -k1 (z - r) - k2 z' - k3 int(r - z) dt``. In the Laplace
    domain (zero initial state) ``z -> Z``, ``z' -> s Z``, ``int(r - z) dt -> (R - Z)/s``; solving for Z gives Z/R.

    Returns
    -------
    ReferenceTransfer
        The zero is ``p1 p2 p3 / (p1 p2 + p1 p3 + p2 p3) = 1 / (1/p1 + 1/p2 + 1/p3)``.
    """
    augmented = augmented_system()
    k1, k2, k3 = augmented.gains
    z, w, r, integral, Z, R = sp.symbols("z w r integral Z R", real=True)
    u_fl = c * w * sp.Abs(w) + m * (2 * lam * (0 - w) + lam**2 * (r - z))
    outer = -k1 * (z - r) - k2 * w - k3 * integral
    z_ddot = sp.simplify((u_fl + outer - c * w * sp.Abs(w)) / m)
    laplace = {z: Z, w: s * Z, r: R, integral: (R - Z) / s}
    transfer = sp.factor(sp.solve(sp.Eq(s**2 * Z, z_ddot.subs(laplace)), Z)[0] / R)
    transfer_poles = sp.factor(sp.simplify(transfer.subs(augmented.pole_gains)))
    numerator, denominator = sp.fraction(sp.cancel(transfer_poles))
    leading = sp.Poly(denominator, s).LC()
    numerator, denominator = sp.expand(numerator / leading), sp.expand(denominator / leading)
    zero = sp.solve(numerator, s)[0]
    return ReferenceTransfer(transfer=transfer, transfer_poles=transfer_poles, numerator=numerator,
                             denominator=denominator, zero=zero, gains=augmented.gains, poles=augmented.poles)
