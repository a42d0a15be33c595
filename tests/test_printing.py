"""The book's notation for sympy results: the dots are sympy's derivatives, and the broken lines lose nothing."""

from __future__ import annotations

import collections
import re

import pytest
import sympy as sp

from rovlib import printing, smc, symbolic

t = sp.Symbol("t")
z, r = sp.Function("z")(t), sp.Function("r")(t)


def _flat(latex: str) -> collections.Counter:
    """The characters of a formula, with the line-breaking markup and the delimiters' sizing taken out.

    The order of terms and factors is sympy's printer's business: compared as a multiset, a dropped or doubled term
    shows, a reordering does not.
    """
    for markup in (r"\begin{aligned}", r"\end{aligned}", r"\left.", r"\right.", r"\left", r"\right", r"\quad",
                   "&", r"\\"):
        latex = latex.replace(markup, "")
    return collections.Counter(re.sub(r"[\s+]", "", latex))


def _lines(latex: str) -> list[str]:
    return latex.removeprefix(r"\begin{aligned}").removesuffix(r"\end{aligned}").split(r"\\")


def test_time_derivatives_are_written_as_dots():
    """sympy's own printer on the same expression, with the derivatives replaced by symbols named by their dots."""
    expr = 3 * z.diff(t, 2) + z.diff(t) * sp.Abs(z.diff(t)) - r
    dotted = expr.subs({z.diff(t, 2): sp.Symbol(r"\ddot{z}"), z.diff(t): sp.Symbol(r"\dot{z}"), z: sp.Symbol("z"),
                        r: sp.Symbol("r")})
    assert _flat(printing.book_latex(expr)) == _flat(sp.latex(dotted))
    assert [printing.book_latex(e) for e in (z, z.diff(t), z.diff(t, 2))] == ["z", r"\dot{z}", r"\ddot{z}"]


def test_other_derivatives_keep_sympy_form():
    x = sp.Symbol("x")
    f = sp.Function("f")(t, x)
    assert printing.book_latex(f.diff(x)) == sp.latex(f.diff(x))


LONG = [symbolic.flc_error_dynamics("printed").law, smc.sliding_derivation().margin,
        smc.sliding_derivation().law, symbolic.restoring_forces().g[4],
        sp.Eq(sp.Symbol("u"), sp.Add(*sp.symbols("a0:30")))]


@pytest.mark.parametrize("expr", LONG, ids=range(len(LONG)))
@pytest.mark.parametrize("width", [20.0, printing.WIDTH])
def test_long_formulas_break_into_lines_within_the_width_and_lose_nothing(expr, width):
    broken = printing.book_latex(expr, width)
    whole = printing.book_latex(expr, 200.0)
    assert _flat(broken) == _flat(whole)
    lines = _lines(broken)
    assert len(lines) >= 2
    if width == printing.WIDTH:  # at a narrower width a single term of a sum may be wider than the line
        assert all(printing.latex_width(line) <= width for line in lines), lines
    assert broken.count(r"\left") == broken.count(r"\right")


def test_a_formula_that_fits_is_left_on_one_line():
    expr = symbolic.flc_error_dynamics("corrected").ode
    assert printing.book_latex(expr) == printing.book_latex(expr, 200.0)
    assert r"\begin{aligned}" not in printing.book_latex(expr)


def test_matrix_entries_break_within_their_column():
    g = symbolic.restoring_forces().g
    latex = printing.book_latex(g)
    assert latex.startswith(r"\left[\begin{matrix}") and latex.endswith(r"\end{matrix}\right]")
    assert latex.count(r"\begin{aligned}") >= 2
    assert _flat(latex) == _flat(printing.book_latex(g, 200.0))


def test_width_estimate_reads_fractions_and_scripts():
    w = printing.latex_width
    assert w(r"\frac{a}{bcd}") == pytest.approx(w(r"\frac{abc}{d}")) == pytest.approx(w(r"\frac{a}{b}") + 2 * w("b"))
    assert w("x^{2}") - w("x") == pytest.approx(w("x_{2}") - w("x")) and w("x^{23}") > w("x^{2}")
    assert w(r"\left(a + b\right)") > w("a + b")
    assert w("a + b + c") > w("a + b")


def test_bad_input_is_refused():
    with pytest.raises(TypeError, match="expr"):
        printing.book_latex("x + 1")
    with pytest.raises(ValueError, match="width"):
        printing.book_latex(sp.Symbol("x"), 1.0)
    with pytest.raises(TypeError, match="latex"):
        printing.latex_width(3)


def test_init_printing_outside_ipython_does_nothing():
    assert printing.init_printing() is None
    with pytest.raises(ValueError, match="width"):
        printing.init_printing(width=0.0)


def test_riccati_root_is_the_square_root_in_every_entry():
    ric = symbolic.riccati_error_model()
    q1, _, R = ric.weights
    lam, m = symbolic.SYMBOLS["lam"], symbolic.SYMBOLS["m"]
    assert sp.simplify(ric.root**2 - (R * lam**4 * m**2 + q1)) == 0
    sigma = sp.Symbol("sigma", positive=True)
    for entry in (ric.P[0, 1], ric.P[1, 1], ric.K[0, 0], ric.K[0, 1]):
        short = entry.subs(ric.root, sigma)
        assert short.has(sigma) and not short.has(ric.root)
        assert sp.simplify(short.subs(sigma, ric.root) - entry) == 0
