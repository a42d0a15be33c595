"""The book's notation for sympy results: dots for time derivatives, and lines a phone's column can hold.

sympy writes ``Derivative(z(t), t)`` as ``\\frac{d}{d t} z{\\left(t \\right)}`` and one long expression on one line,
which a phone's 358 px column cannot show without scrolling. `book_latex` writes the same expression in the paper's
notation (``\\dot z``, ``\\ddot z``, ``z`` for ``z(t)``) and, where it is still wider than `width` letters, breaks it
into the lines of an ``aligned`` environment: after an ``=``, between the terms of a sum and inside the
parentheses of a product with a sum. `init_printing` makes it the LaTeX that IPython shows for every sympy result
of a notebook, as `sympy.init_printing` does for sympy's own printer; the plain-text form is left alone.

The width of a formula is estimated from its LaTeX (`latex_width`), in letter widths of the typeset formula: a
measure good to about a tenth, which the book's phone test checks on the rendered pages.
"""

from __future__ import annotations

import re

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.latex import LatexPrinter

from ._validate import number

__all__ = ["WIDTH", "latex_width", "book_latex", "init_printing"]

WIDTH = 33.0
"""Widest line `book_latex` writes by default, in letter widths (`latex_width`): at most 320 px at the book's
size, within a 390 px phone's column (358 px, less in an admonition)."""

_W = {"letter": 1.0, "other": 0.85, "operator": 3.1, "script": 1.0, "command": 2.35, "symbol": 0.85,
      "delimiter": 0.25, "sqrt": 2.3, "frac": 0.45, "quad": 1.4, "thin": 0.35}
"""Widths of the pieces of a formula, in units of a letter's width: fitted to the widths MathJax gave 23 of the
book's formulas at 390 px (8.0 to 9.7 px a unit)."""
_COMMAND = re.compile(r"\\([A-Za-z]+|.)")
_DROPPED = {"left", "right", "displaystyle", "operatorname", "mathrm", "text", "limits", "quad", "qquad", "hat",
            "dot", "ddot", "tilde", "bar", "mathbf", "boldsymbol", "begin", "end"}


def latex_width(latex: str) -> float:
    """Estimated width of a formula as MathJax typesets it, in letter widths.

    Parameters
    ----------
    latex : str
        The formula, as sympy's printer writes it.

    Returns
    -------
    float
        The width in letter widths (about 9 px at the book's size): a binary operator or relation with its spaces
        about three, a sub- or superscript as much as its text, a command such as ``\\lambda`` two and a third, a
        fraction its wider part; ``\\left``, ``\\right`` and the accents count nothing of their own.

    Raises
    ------
    TypeError
        If `latex` is not a string.
    """
    if not isinstance(latex, str):
        raise TypeError(f"latex must be a str; got {type(latex).__name__}")
    return _width(latex, 0)[0]


def _group(text: str, start: int) -> tuple[str, int]:
    """The braced group at `start` (or the single token there) and the index after it."""
    if start >= len(text):
        return "", start
    if text[start] != "{":
        match = _COMMAND.match(text, start)
        end = match.end() if match else start + 1
        return text[start:end], end
    depth = 0
    for index in range(start, len(text)):
        depth += {"{": 1, "}": -1}.get(text[index], 0)
        if depth == 0:
            return text[start + 1:index], index + 1
    return text[start + 1:], len(text)


def _width(text: str, start: int) -> tuple[float, int]:
    width, index = 0.0, start
    while index < len(text):
        char = text[index]
        if char == "}":
            return width, index + 1
        if char == "{":
            inner, index = _group(text, index)
            width += _width(inner, 0)[0]
        elif char in "^_":
            inner, index = _group(text, index + 1)
            width += _W['script'] * _width(inner, 0)[0]
        elif char == "\\":
            match = _COMMAND.match(text, index)
            name, index = match.group(1), match.end()
            if name == "frac":
                top, index = _group(text, index)
                bottom, index = _group(text, index)
                width += max(_width(top, 0)[0], _width(bottom, 0)[0]) + _W['frac']
            elif name == "sqrt":
                if index < len(text) and text[index] == "[":
                    index = text.index("]", index) + 1
                inner, index = _group(text, index)
                width += _width(inner, 0)[0] + _W['sqrt']
            elif name in ("left", "right"):
                index += 1 if index < len(text) and text[index] in "(|[." else 0
                width += _W['delimiter']
            elif name in ("begin", "end"):
                index = _group(text, index)[1]
            elif name in (",", ";", ":", "!", " "):
                width += _W['thin']
            elif name == "\\":
                pass
            elif name in ("quad", "qquad"):
                width += _W['quad'] * (2 if name == "qquad" else 1)
            elif name not in _DROPPED:
                width += _W['command'] if len(name) > 1 else _W['symbol']
        elif char in "+-=<>":
            width += _W['operator']
        elif char in " &":
            pass
        else:
            width += _W['letter'] if char.isalpha() else _W['other']
            index += 1
            continue
        if char in "+-=<> &":
            index += 1
    return width, index


class _BookPrinter(LatexPrinter):
    """sympy's LaTeX printer in the book's notation: ``\\dot z`` for ``dz/dt``, ``z`` for ``z(t)``."""

    def _print_Derivative(self, expr):
        function, variables = expr.expr, expr.variables
        if isinstance(function, AppliedUndef) and len(function.args) == 1 and set(variables) == set(function.args) \
                and len(variables) <= 2:
            accent = ("dot", "ddot")[len(variables) - 1]
            return rf"\{accent}{{{self._print(function.func(sp.Symbol('_')))}}}"
        return super()._print_Derivative(expr)

    def _print_Function(self, expr, exp=None):
        if isinstance(expr, AppliedUndef) and len(expr.args) == 1 and isinstance(expr.args[0], sp.Symbol):
            name = self._deal_with_super_sub(expr.func.__name__)
            return name if exp is None else f"{name}^{{{exp}}}"
        return super()._print_Function(expr, exp)


_PRINTER = _BookPrinter()


def _latex(expr) -> str:
    return _PRINTER.doprint(expr)


def _terms(expr) -> list:
    """The terms of a sum in the order sympy's printer writes them."""
    return list(_PRINTER._as_ordered_terms(expr))


def _signed(term) -> tuple[str, str]:
    """A term of a sum as its sign and the LaTeX of its magnitude."""
    text = _latex(term)
    if text.startswith("- "):
        return "-", text[2:]
    if text.startswith("-"):
        return "-", text[1:]
    return "+", text


def _sum_lines(terms, width: float, first: str = "", depth: int = 0) -> list[str]:
    """Terms of a sum filled greedily into lines of at most `width`; `first` opens the first line."""
    lines, line, placed = [], first, 0
    for index, term in enumerate(terms):
        sign, text = _signed(term)
        piece = (("- " if sign == "-" else "") + text) if index == 0 else f" {sign} {text}"
        placed += 1
        if placed > 1 and latex_width(line + piece) > width:
            placed = 1
            magnitude = -term if sign == "-" else term
            broken = _lines(magnitude, width, f"{line} {sign} ", depth)
            if len(broken) > 1 and latex_width(broken[0]) <= width:
                lines.extend(broken[:-1])
                line = broken[-1]
                continue
            lines.append(line)
            opening = rf"\quad {sign} "
            if latex_width(opening + text) > width:
                broken = _lines(magnitude, width, opening, depth)
                lines.extend(broken[:-1])
                line = broken[-1]
            else:
                line = opening + text
        else:
            line += piece
    lines.append(line)
    return lines


def _lines(expr, width: float, first: str = "", depth: int = 0) -> list[str]:
    """`expr` as lines of at most `width` where it can be broken, after `first`.

    A sum breaks between its terms; a product with one sum and no denominator inside the parentheses of that sum,
    when no enclosing parentheses are broken already (`depth` 0).
    """
    text = _latex(expr)
    if latex_width(first + text) <= width:
        return [first + text]
    if isinstance(expr, sp.Add):
        return _sum_lines(_terms(expr), width, first, depth)
    if isinstance(expr, sp.Mul) and depth == 0:
        sums = [f for f in expr.args if isinstance(f, sp.Add)]
        fraction = any(f.is_Pow and f.exp.is_negative for f in expr.args) or any(f.is_Rational and f.q != 1
                                                                               for f in expr.args)
        if len(sums) == 1 and not fraction:
            inner = sums[0]
            rest = sp.Mul(*[f for f in expr.args if f is not inner])
            head = "" if rest == 1 else ("- " if rest == -1 else _latex(rest) + " ")
            if rest.could_extract_minus_sign() and rest != -1:
                head = "- " + _latex(-rest) + " "
            lines = _sum_lines(_terms(inner), width - 1.0, first + head + r"\left(", 1)
            if len(lines) == 1:
                return [lines[0] + r"\right)"]
            return ([lines[0] + r"\right."] + [r"\left." + line + r"\right." for line in lines[1:-1]]
                    + [r"\left." + lines[-1] + r"\right)"])
    return [first + text]


def _aligned(lines: list[str], relation: str = "&") -> str:
    if len(lines) == 1:
        return relation.replace("&", "") + lines[0]
    body = [f"{relation}{lines[0]}"] + [f"&{line}" for line in lines[1:]]
    return r"\begin{aligned}" + r" \\ ".join(body) + r"\end{aligned}"


def book_latex(expr, width: float = WIDTH) -> str:
    """LaTeX of a sympy result in the book's notation, broken into lines no wider than `width` where it can be.

    Parameters
    ----------
    expr : sympy.Basic or sympy.MatrixBase
        The result to show.
    width : float, optional
        Widest line, in letter widths (`latex_width`), in [8, 200]; default `WIDTH`.

    Returns
    -------
    str
        The LaTeX, without math delimiters: one line where the formula fits, else an ``aligned`` environment
        (an equation breaks after its ``=``; a matrix breaks each entry within its column's share of `width`).
        A single factor wider than `width` stays whole.

    Raises
    ------
    TypeError
        If `expr` is not a sympy object.
    ValueError
        If `width` is out of range.
    """
    if not isinstance(expr, (sp.Basic, sp.MatrixBase)):
        raise TypeError(f"expr must be a sympy expression or matrix; got {type(expr).__name__}")
    width = number("width", width, low=8.0, high=200.0)
    if isinstance(expr, sp.MatrixBase):
        share = max(width / max(expr.cols, 1) - 1.5, 6.0)
        rows = [" & ".join(_aligned(_lines(expr[i, j], share)) if latex_width(_latex(expr[i, j])) > share
                           else _latex(expr[i, j]) for j in range(expr.cols)) for i in range(expr.rows)]
        return r"\left[\begin{matrix}" + r"\\".join(rows) + r"\end{matrix}\right]"
    if isinstance(expr, sp.Equality):
        lhs = _latex(expr.lhs)
        if latex_width(_latex(expr)) <= width:
            return _latex(expr)
        return _aligned(_lines(expr.rhs, width - latex_width(f"{lhs} =")), f"{lhs} &= ")
    return _aligned(_lines(expr, width))


def init_printing(width: float = WIDTH) -> None:
    """Show every sympy result of this IPython session through `book_latex`.

    Parameters
    ----------
    width : float, optional
        Widest line, in letter widths (`latex_width`), in [8, 200]; default `WIDTH`.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        If `width` is out of range.

    Notes
    -----
    Registers a ``text/latex`` formatter for sympy expressions and matrices with the running IPython shell, the
    hook `sympy.init_printing` uses; outside IPython it does nothing. The plain-text form is unchanged.
    """
    width = number("width", width, low=8.0, high=200.0)
    try:
        from IPython import get_ipython
    except ImportError:
        return
    shell = get_ipython()
    if shell is None:
        return
    formatter = shell.display_formatter.formatters["text/latex"]

    def show(expr):
        return rf"$\displaystyle {book_latex(expr, width)}$"

    for kind in (sp.Basic, sp.MatrixBase):
        formatter.for_type(kind, show)
