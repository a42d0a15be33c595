"""Exercises that check the reader's answer: the keys from a chapter's `Prose`, the checks, the verdicts.

Every exercise of the book has at least one checkable part. A chapter's last code cell builds its parts from the
numbers its prose states and publishes them::

    answers = rl.exercises.Answers(prose, "01-heave-model")
    answers.number("ex-01-t95", "t95", "ans_t95_siri", unit="s", prompt="t95 of SIRI")
    answers.publish()

Four kinds of part:

* **number**, with its unit: right when it rounds, at the precision the solution shows, to within one unit of the
  last digit of the key (or a relative tolerance); a number in another usual form of the unit (mm for m, a
  fraction for %) is accepted when the reader names the unit and pointed out when not; foreseeable mistakes (kgf
  for N, the paper's sign) have feedback of their own;
* **expression** in named symbols, right when it has the key's values at fixed points (as STACK and WeBWorK
  check), parsed with sympy;
* **choice** among options, one or several, each wrong option with its feedback;
* **design**: a lab setting that must meet a goal, checked by running the lab on it (`rovlib.labs.settings`).

`publish` displays the chapter's *spec*, a JSON document (mime type ``application/vnd.rovlib.answers+json``) that the
book's pages read (``book/_ext/answers.py``, ``weblab/answers.js``), and registers it for `check` in the kernel.
Every check, here and in the page, works from salted slow hashes only (PBKDF2-HMAC-SHA256 of the rounded values):
`student_spec` drops the keys in clear, and the student edition serves what remains, so both editions give the
same verdicts. A page cannot keep a secret from a determined reader: the hashes deter reading the answer, they
do not make an exam.

>>> from rovlib import Prose
>>> prose = Prose(glue=False)
>>> prose("answer", 21.34, ".1f")
>>> answers = Answers(prose, "00-demo")
>>> answers.number("ex-00-demo", "t", "answer", unit="s", prompt="the time")
>>> spec = answers.publish(display=False)
>>> check("ex-00-demo", "21.3 s").correct, check("ex-00-demo", "21.6").feedback
(True, 'not right')
>>> check("ex-00-demo", "21300").parts[0].feedback
'right in ms: the exercise asks for s'
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import re
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from .vehicles import KGF

__all__ = ["Answers", "Verdict", "PartVerdict", "check", "register", "spec_of", "student_spec", "MIME",
           "ITERATIONS", "UNIT_FORMS", "answer_widget"]

MIME = "application/vnd.rovlib.answers+json"
"""The mime type of a chapter's published spec."""

ITERATIONS = 20000
"""PBKDF2 iterations of every hash (a few milliseconds each, in Python and in a browser)."""

SALT = "rovlib-answers"
VERSION = 1
POINTS = 5
"""Points at which an expression is compared with its key."""
DIGITS = 6
"""Significant digits of an expression's value compared at each point."""
MISTAKE_DIGITS = 3
"""Significant digits to which a foreseeable wrong number is recognised (or the key's precision, if coarser)."""
MAX_TEXT = 500
"""Longest answer text read [characters]."""

UNIT_FORMS: dict[str, tuple[tuple[str, float], ...]] = {
    "m": (("mm", 1000.0), ("cm", 100.0), ("km", 1e-3)),
    "mm": (("m", 1e-3), ("cm", 0.1)),
    "cm": (("m", 1e-2), ("mm", 10.0)),
    "s": (("ms", 1000.0), ("min", 1 / 60)),
    "m/s": (("mm/s", 1000.0), ("cm/s", 100.0), ("km/h", 3.6)),
    "N": (("kgf", 1 / KGF), ("kN", 1e-3)),
    "kg": (("g", 1000.0),),
    "%": (("fraction", 0.01),),
}
"""The usual other forms of each unit: (form, how many of it make one of the unit)."""

MESSAGES = {
    "right": "right",
    "wrong": "not right",
    "unread": "could not read a number: type it as 21.3, 2.13e1 or 21.3 {unit}",
    "unknown_unit": "unknown unit {given}: give the number in {unit}",
    "other_unit": "right in {form}: the exercise asks for {unit}",
    "fraction": "right as a fraction: the exercise asks for %",
    "no_choice": "choose an option",
    "expression": "could not read the expression: {error}",
    "symbol": "unknown name {name}: use {names}",
    "not_finite": "the expression is not finite at some values of its symbols",
    "design": "does not meet the goal: {clauses}",
    "infeasible": "the lab cannot run this setting: {error}",
    "missing": "no answer given for {name}",
}
"""The feedback texts, shared with the page (the spec carries them)."""

FUNCTIONS = ("sqrt", "exp", "log", "ln", "abs", "sign", "sin", "cos", "tan", "sinh", "cosh", "tanh", "asinh",
             "acosh", "atanh", "artanh", "arsinh", "asin", "acos", "atan")
"""The functions an expression may use; constants ``pi`` and ``e``."""

_NUMBER = re.compile(r"\s*([+\-\u2212]?(?:\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE][+\-\u2212]?\d+)?)\s*(.*?)\s*")
_OPS = {"<=": np.less_equal, "<": np.less, ">=": np.greater_equal, ">": np.greater, "==": np.equal}
METRICS = ("overshoot_pct", "settling_time", "peak_speed", "peak_thrust", "saturated_fraction", "meets")
"""What a design goal may ask of a lab run."""

_REGISTRY: dict[str, dict] = {}


# --- hashes and buckets --------------------------------------------------------------------------------------------

def digest(label: str, part: str, text: str, iterations: int = ITERATIONS) -> str:
    """The salted slow hash of an answer's text: PBKDF2-HMAC-SHA256, 16 bytes, as hex.

    Parameters
    ----------
    label, part : str
        The exercise's label and the part's name: the salt is ``"rovlib-answers|label|part"``.
    text : str
        What is hashed (a bucket's integer, the chosen options).
    iterations : int, optional
        PBKDF2 iterations (`ITERATIONS`).

    Returns
    -------
    str
    """
    salt = f"{SALT}|{label}|{part}".encode()
    return hashlib.pbkdf2_hmac("sha256", text.encode(), salt, iterations, 16).hex()


def bucket(value: float, q: float) -> int:
    """The integer bucket of `value` at step `q`: ``floor(value / q + 0.5)``, never a negative zero."""
    return int(math.floor(value / q + 0.5)) + 0


def _key_step(text: str) -> float:
    """The step of the last digit of a number's text: ``"21.3"`` -> 0.1, ``"58"`` -> 1, ``"2.6e-03"`` -> 1e-4."""
    mantissa, _, exponent = text.strip().rstrip("%").lower().replace("\u2212", "-").partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _to_float(text: str) -> float:
    return float(text.strip().rstrip("%").replace("\u2212", "-").replace(",", "."))


def _short(value: Any, digits: int = 8) -> Any:
    """A real number at `digits` significant digits (a spec's JSON never holds 17-digit floats); others as given."""
    if isinstance(value, (bool, str)) or not isinstance(value, (int, float, np.integer, np.floating)):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    return float(format(float(value), f".{digits}g")) + 0.0


def _expression_step(value: float, digits: int = DIGITS) -> float:
    if value == 0.0 or not math.isfinite(value):
        return 1e-12
    return float(f"1e{math.floor(math.log10(abs(value))) - digits + 1}")


# --- reading answers --------------------------------------------------------------------------------------------

def read_number(text: Any) -> tuple[float, str]:
    """A reader's number and the unit written after it (``""`` for none).

    Parameters
    ----------
    text : str or real number
        As typed: ``"21.3"``, ``"2.13e1 s"``, ``"-0,5"`` (a decimal comma), or a number.

    Returns
    -------
    (float, str)

    Raises
    ------
    ValueError
        If no number can be read.
    """
    if isinstance(text, bool):
        raise ValueError("a number, not True or False")
    if isinstance(text, (int, float, np.integer, np.floating)):
        if not math.isfinite(float(text)):
            raise ValueError("a finite number")
        return float(text), ""
    if not isinstance(text, str) or len(text) > MAX_TEXT:
        raise ValueError("a number typed as text")
    found = _NUMBER.fullmatch(text)
    if found is None:
        raise ValueError("a number")
    return _to_float(found[1]), found[2].replace(" ", "")


_SYMPY_NAMES = None


def _sympy_names() -> dict:
    global _SYMPY_NAMES
    if _SYMPY_NAMES is None:
        import sympy as sp

        names = {name: getattr(sp, name) for name in FUNCTIONS if hasattr(sp, name)}
        names.update(ln=sp.log, artanh=sp.atanh, arsinh=sp.asinh, abs=sp.Abs, sign=sp.sign, pi=sp.pi, e=sp.E)
        _SYMPY_NAMES = names
    return _SYMPY_NAMES


def parse_expression(text: str, symbols: Sequence[str], aliases: Mapping[str, str] | None = None):
    """A reader's expression as a sympy expression in `symbols`.

    Parameters
    ----------
    text : str
        As typed, with ``^`` or ``**`` for powers and explicit ``*`` for products.
    symbols : sequence of str
        The names it may use.
    aliases : mapping of str to str, optional
        Other spellings of the names (``{"lambda": "lam", "λ": "lam"}``).

    Returns
    -------
    sympy.Expr

    Raises
    ------
    ValueError
        If it cannot be parsed or uses a name that is neither a symbol nor an allowed function.
    """
    import sympy as sp
    from sympy.parsing.sympy_parser import convert_xor, parse_expr, standard_transformations

    if not isinstance(text, str) or not text.strip() or len(text) > MAX_TEXT:
        raise ValueError(MESSAGES["expression"].format(error="type an expression"))
    aliases = dict(aliases or {})
    for other in sorted(aliases, key=len, reverse=True):
        if other.isidentifier() and other.isascii():
            text = re.sub(rf"\b{other}\b", f" {aliases[other]} ", text)
        else:
            text = text.replace(other, f" {aliases[other]} ")
    text = text.replace("\u2212", "-").replace("\u00b7", "*").replace("\u00d7", "*")
    local = {name: sp.Symbol(name) for name in symbols}
    for name, function in _sympy_names().items():
        local.setdefault(name, function)
    if re.search(r"__|[\[\]{};:'\"`\\@=<>!&|~]|\blambda\b", text):
        raise ValueError(MESSAGES["expression"].format(error="only numbers, names, + - * / ^ and ( ) are allowed"))
    try:
        expr = parse_expr(text, local_dict=local, global_dict={"Integer": sp.Integer, "Float": sp.Float,
                                                               "Rational": sp.Rational, "Symbol": sp.Symbol},
                          transformations=standard_transformations + (convert_xor,), evaluate=True)
    except Exception as err:  # noqa: BLE001 - a reader's typo: every parser error is feedback
        raise ValueError(MESSAGES["expression"].format(error=type(err).__name__)) from None
    if not isinstance(expr, sp.Expr):
        raise ValueError(MESSAGES["expression"].format(error="not an expression"))
    unknown = sorted(str(s) for s in expr.free_symbols if str(s) not in symbols)
    if unknown:
        raise ValueError(MESSAGES["symbol"].format(name=unknown[0], names=", ".join(symbols)))
    return expr


def _values_at(expr, points: Sequence[Mapping[str, float]]) -> list[float]:
    import sympy as sp

    values = []
    for point in points:
        value = expr.evalf(subs={sp.Symbol(k): v for k, v in point.items()})
        try:
            value = float(value)
        except (TypeError, ValueError):
            value = math.nan
        values.append(value)
    return values


# --- the spec --------------------------------------------------------------------------------------------------

def _part(spec: dict, label: str, name: str) -> dict:
    return next(p for e in spec["exercises"] if e["label"] == label for p in e["parts"] if p["name"] == name)


class Answers:
    """A chapter's checkable parts, built from its `Prose` and published for the book and the kernel.

    Parameters
    ----------
    prose : Prose
        The chapter's numbers: a number's key is one of them, at the precision the prose shows.
    chapter : str
        The chapter's file name without ``.ipynb`` (``"01-heave-model"``).
    iterations : int, optional
        PBKDF2 iterations of the hashes (`ITERATIONS`).
    """

    def __init__(self, prose, chapter: str, *, iterations: int = ITERATIONS) -> None:
        if not isinstance(chapter, str) or not re.fullmatch(r"\d\d-[a-z0-9-]+", chapter):
            raise ValueError(f"chapter must be a chapter's file name without .ipynb, such as '01-heave-model'; "
                             f"got {chapter!r}")
        if not isinstance(iterations, int) or not 1 <= iterations <= 10**6:
            raise ValueError(f"iterations must be an integer from 1 to 1000000, got {iterations!r}")
        self.prose = prose
        self.spec: dict = {"version": VERSION, "chapter": chapter, "edition": "full", "iterations": iterations,
                           "messages": dict(MESSAGES), "exercises": []}

    def _exercise(self, label: str) -> dict:
        if not isinstance(label, str) or not re.fullmatch(r"ex-\d\d-[a-z0-9-]+", label):
            raise ValueError(f"label must be an exercise's label such as 'ex-01-t95', got {label!r}")
        for exercise in self.spec["exercises"]:
            if exercise["label"] == label:
                return exercise
        exercise = {"label": label, "parts": []}
        self.spec["exercises"].append(exercise)
        return exercise

    def _add(self, label: str, part: dict) -> None:
        exercise = self._exercise(label)
        if not isinstance(part["name"], str) or not part["name"].isidentifier():
            raise ValueError(f"name must be a Python identifier, got {part['name']!r}")
        if any(p["name"] == part["name"] for p in exercise["parts"]):
            raise ValueError(f"name {part['name']!r} is already a part of {label}")
        exercise["parts"].append(part)

    def _hash(self, label: str, name: str, text: str) -> str:
        return digest(label, name, text, self.spec["iterations"])

    def number(self, label: str, name: str, key: str, *, unit: str, prompt: str, rel: float | None = None,
               width: int = 1, forms: Sequence[tuple[str, float]] | None = None,
               mistakes: Mapping[str, float] | None = None, hints: Sequence[str] = ()) -> None:
        """A number with its unit.

        Parameters
        ----------
        label : str
            The exercise's label.
        name : str
            The part's name (the answer's variable in an assignment).
        key : str
            The name of the `Prose` number that is the answer: its text sets the precision.
        unit : str
            The SI unit asked for (``""`` for a pure number).
        prompt : str
            What the box asks, in a few words.
        rel : float, optional
            A relative tolerance instead of one unit of the key's last digit.
        width : int, optional
            How many steps either side of the key are right (default 1).
        forms : sequence of (str, float), optional
            Other forms of the unit accepted when named (default `UNIT_FORMS` of `unit`).
        mistakes : mapping of str to float, optional
            Feedback for a foreseeable wrong value: ``{"kgf, not N": value}``, values in `unit`.
        hints : sequence of str, optional
            Hints revealed one at a time.
        """
        text = getattr(self.prose, key)
        value = _to_float(text)
        q = _key_step(text)
        if rel is not None:
            if not 0 < rel < 1:
                raise ValueError(f"rel must be between 0 and 1, got {rel!r}")
            q = 10.0 ** math.floor(math.log10(abs(value) * rel))
            width = max(1, round(abs(value) * rel / q))
        if not isinstance(width, int) or not 0 <= width <= 1000:
            raise ValueError(f"width must be an integer from 0 to 1000, got {width!r}")
        forms = UNIT_FORMS.get(unit, ()) if forms is None else tuple(forms)
        center = bucket(value, q)
        right = {center + k for k in range(-width, width + 1)}
        part = {"name": name, "kind": "number", "prompt": prompt, "unit": unit, "hints": list(hints), "key": text,
                "prose": key,
                "q": repr(q), "width": width,
                "hashes": [self._hash(label, name, str(b)) for b in sorted(right)],
                "units": [{"unit": form, "per": _short(per)} for form, per in forms], "mistakes": []}
        for feedback, wrong in (mistakes or {}).items():
            # a mistake is recognised to MISTAKE_DIGITS significant digits, or the key's precision if coarser
            wrong = float(wrong)
            q_wrong = max(q, _expression_step(wrong, MISTAKE_DIGITS))
            if abs(wrong - value) <= 1.5 * q_wrong:
                continue  # too close to the key to tell apart
            b = bucket(wrong, q_wrong)
            part["mistakes"].append({"value": format(wrong, ".6g"), "feedback": feedback, "q": repr(q_wrong),
                                     "hashes": [self._hash(label, name, str(b + k)) for k in (-1, 0, 1)]})
        self._add(label, part)

    def expression(self, label: str, name: str, key: str, *, symbols: Mapping[str, tuple[float, float]],
                   prompt: str, unit: str = "", aliases: Mapping[str, str] | None = None,
                   mistakes: Mapping[str, str] | None = None, hints: Sequence[str] = (), seed: int = 0) -> None:
        """An expression in named symbols, compared with `key` at `POINTS` fixed points.

        Parameters
        ----------
        label, name : str
            The exercise's label and the part's name.
        key : str
            The right expression, in the syntax a reader types (the solution's result).
        symbols : mapping of str to (float, float)
            Each symbol and the range its points are drawn from (positive ranges for physical quantities).
        prompt : str
            What the box asks.
        unit : str, optional
            The unit of the expression's value, shown beside the box.
        aliases : mapping of str to str, optional
            Other spellings (default: ``lambda`` and ``λ`` for ``lam`` when ``lam`` is a symbol).
        mistakes : mapping of str to str, optional
            Feedback for a foreseeable wrong expression: ``{"the sign of the drag term": "..."}``.
        hints : sequence of str, optional
            Hints revealed one at a time.
        seed : int, optional
            Seed of the points.
        """
        names = list(symbols)
        if aliases is None:
            aliases = {"lambda": "lam", "\u03bb": "lam"} if "lam" in symbols else {}
        rng = np.random.default_rng(seed)
        points = [{s: float(f"{rng.uniform(*symbols[s]):.4g}") for s in names} for _ in range(POINTS)]
        values = _values_at(parse_expression(key, names, aliases), points)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"key {key!r} is not finite at the points drawn from {dict(symbols)}")
        q = [_expression_step(v) for v in values]

        def hashes(vals: list[float]) -> list[str]:
            return [digest(label, f"{name}|{i}", str(bucket(v, qi)), self.spec["iterations"])
                    for i, (v, qi) in enumerate(zip(vals, q))]

        part = {"name": name, "kind": "expression", "prompt": prompt, "unit": unit, "hints": list(hints),
                "key": key, "symbols": names, "aliases": dict(aliases), "points": points,
                "q": [repr(x) for x in q], "hashes": hashes(values), "mistakes": []}
        for feedback, wrong in (mistakes or {}).items():
            wrong_values = _values_at(parse_expression(wrong, names, aliases), points)
            if all(math.isfinite(v) for v in wrong_values):
                part["mistakes"].append({"value": wrong, "feedback": feedback, "hashes": hashes(wrong_values)})
        self._add(label, part)

    def choice(self, label: str, name: str, *, options: Mapping[str, str], key: str | Sequence[str],
               prompt: str, feedback: Mapping[str, str] | None = None, hints: Sequence[str] = ()) -> None:
        """A choice among options, one (`key` a str) or several (`key` a sequence).

        Parameters
        ----------
        label, name : str
            The exercise's label and the part's name.
        options : mapping of str to str
            Each option's id and text.
        key : str or sequence of str
            The right option, or the right set of options.
        prompt : str
            The question.
        feedback : mapping of str to str, optional
            What a chosen option says (wrong options: why not).
        hints : sequence of str, optional
            Hints revealed one at a time.
        """
        multiple = not isinstance(key, str)
        keys = sorted(key) if multiple else [key]
        if not keys or any(k not in options for k in keys):
            raise ValueError(f"key must name options of {sorted(options)}, got {key!r}")
        part = {"name": name, "kind": "choice", "prompt": prompt, "unit": "", "hints": list(hints), "key": keys,
                "multiple": multiple, "options": [{"id": i, "text": t} for i, t in options.items()],
                "hash": self._hash(label, name, ",".join(keys)), "feedback": dict(feedback or {})}
        self._add(label, part)

    def design(self, label: str, name: str, *, lab: str, goal: Sequence[tuple], key: Mapping[str, Any],
               prompt: str, fixed: Mapping[str, Any] | None = None, controls: Sequence[str] | None = None,
               hints: Sequence[str] = ()) -> None:
        """A lab setting that must meet a goal, checked by running the lab.

        Parameters
        ----------
        label, name : str
            The exercise's label and the part's name.
        lab : str
            The lab (`rovlib.labs.settings.LABS`).
        goal : sequence of tuple
            Clauses ``(metric, op, value)`` or ``(metric, op, value, run)``: `metric` one of `METRICS`, `op` one
            of ``<= < >= > ==``, `run` the index of the lab's run (default 0) or ``"all"``.
        key : mapping
            A setting that meets the goal (checked here).
        prompt : str
            What the reader is to find.
        fixed : mapping, optional
            The lab's values the exercise fixes (the vehicle, the step).
        controls : sequence of str, optional
            The lab's controls the reader sets (default: all not fixed).
        hints : sequence of str, optional
            Hints revealed one at a time.
        """
        from .labs.settings import LABS

        if lab not in LABS:
            raise ValueError(f"lab must be one of {sorted(LABS)}, got {lab!r}")
        fixed = dict(fixed or {})
        names = [p.name for p in LABS[lab].parameters]
        controls = [n for n in names if n not in fixed] if controls is None else list(controls)
        clauses = []
        for clause in goal:
            metric, op, value, *run = clause
            if metric not in METRICS or op not in _OPS:
                raise ValueError(f"goal clause {clause!r}: metric must be one of {METRICS}, op one of {list(_OPS)}")
            unit = {"overshoot_pct": "%", "settling_time": "s", "peak_speed": "m/s", "peak_thrust": "N"}.get(metric,
                                                                                                           "")
            clauses.append({"metric": metric, "op": op, "value": _short(value), "unit": unit,
                            "run": run[0] if run else 0})
        part = {"name": name, "kind": "design", "prompt": prompt, "unit": "", "hints": list(hints), "lab": lab,
                "fixed": {k: _short(v) for k, v in fixed.items()}, "controls": controls, "goal": clauses,
                "key": {k: _short(v, 6) for k, v in key.items()}}
        verdict = _check_design(part, part["key"])
        if not verdict[0]:
            raise ValueError(f"key {dict(key)!r} does not meet the goal of {label}: {verdict[1]}")
        self._add(label, part)

    def publish(self, display: bool = True) -> dict:
        """Register the chapter's exercises for `check` and display the spec (the book's pages read it).

        Parameters
        ----------
        display : bool, optional
            Whether to display the spec as the cell's output (default True).

        Returns
        -------
        dict
            The spec (full edition).
        """
        register(self.spec)
        if display:
            from IPython.display import display as show

            n = len(self.spec["exercises"])
            parts = sum(len(e["parts"]) for e in self.spec["exercises"])
            show({MIME: self.spec, "text/plain": f"{n} exercises, {parts} checkable parts"}, raw=True)
        return self.spec


def register(spec: Mapping) -> None:
    """Make a spec's exercises known to `check` (a chapter's `Answers.publish`, or a spec read from a file).

    Parameters
    ----------
    spec : mapping
        A full or student spec.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        If `spec` is not a spec of this version.
    """
    if not isinstance(spec, Mapping) or spec.get("version") != VERSION or "exercises" not in spec:
        raise ValueError(f"spec must be a rovlib answers spec of version {VERSION}")
    for exercise in spec["exercises"]:
        _REGISTRY[exercise["label"]] = {"exercise": exercise, "iterations": spec["iterations"],
                                        "messages": spec.get("messages", MESSAGES)}


def spec_of(notebook: Mapping) -> dict | None:
    """The spec a chapter published, read from the notebook's stored outputs.

    Parameters
    ----------
    notebook : mapping
        A notebook (`nbformat`, or its JSON read as a dict).

    Returns
    -------
    dict or None
        The full spec, or None when no cell published one.

    Raises
    ------
    TypeError
        If `notebook` is not a mapping of cells.
    """
    if not isinstance(notebook, Mapping) or not isinstance(notebook.get("cells", []), (list, tuple)):
        raise TypeError(f"notebook must be a notebook (a mapping with a list of cells); got {type(notebook).__name__}")
    for cell in notebook.get("cells", []):
        if not isinstance(cell, Mapping):
            raise TypeError(f"notebook must hold cells that are mappings; got a {type(cell).__name__}")
        for output in cell.get("outputs", []) if cell.get("cell_type") == "code" else []:
            data = output.get("data", {})
            if MIME in data:
                value = data[MIME]
                return json.loads(value) if isinstance(value, str) else copy.deepcopy(dict(value))
    return None


def student_spec(spec: Mapping) -> dict:
    """The spec without a key in clear: every part's ``key`` and every mistake's ``value`` removed.

    Parameters
    ----------
    spec : mapping
        A full spec.

    Returns
    -------
    dict

    Raises
    ------
    ValueError
        If `spec` is not a spec of this version.
    """
    if not isinstance(spec, Mapping) or spec.get("version") != VERSION or not isinstance(
            spec.get("exercises"), (list, tuple)):
        raise ValueError(f"spec must be a rovlib answers spec of version {VERSION}")
    student = copy.deepcopy(dict(spec))
    student["edition"] = "student"
    for exercise in student["exercises"]:
        for part in exercise["parts"]:
            part.pop("key", None)
            for mistake in part.get("mistakes", ()):
                mistake.pop("value", None)
    return student


# --- checking --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PartVerdict:
    """The verdict on one part.

    Attributes
    ----------
    name : str
        The part's name.
    correct : bool
        Whether the answer is right.
    feedback : str
        The verdict in words.
    """

    name: str
    correct: bool
    feedback: str


@dataclass(frozen=True)
class Verdict:
    """The verdict on an exercise: right when every part is.

    Attributes
    ----------
    correct : bool
        Whether every part is right.
    parts : tuple of PartVerdict
        Each part's verdict, in the parts' order.
    feedback : str
        The verdict in words.
    """

    correct: bool
    parts: tuple[PartVerdict, ...]
    feedback: str


def _check_number(part: dict, label: str, value: Any, iterations: int, messages: dict) -> tuple[bool, str]:
    try:
        x, given = read_number(value)
    except ValueError:
        return False, messages["unread"].format(unit=part["unit"]).strip()
    q, unit = float(part["q"]), part["unit"]
    forms = {f["unit"]: f["per"] for f in part["units"]}
    if given and given != unit:
        if given not in forms:
            return False, messages["unknown_unit"].format(given=given, unit=unit or "no unit")
        x /= forms[given]

    def h(v: float) -> str:
        return digest(label, part["name"], str(bucket(v, q)), iterations)

    if h(x) in part["hashes"]:
        return True, messages["right"]
    for mistake in part["mistakes"]:
        q_wrong = float(mistake.get("q", part["q"]))
        if digest(label, part["name"], str(bucket(x, q_wrong)), iterations) in mistake["hashes"]:
            return False, mistake["feedback"]
    if not given:
        for form, per in forms.items():
            if h(x / per) in part["hashes"]:
                key = "fraction" if form == "fraction" else "other_unit"
                return False, messages[key].format(form=form, unit=unit)
    return False, messages["wrong"]


def _check_expression(part: dict, label: str, value: Any, iterations: int, messages: dict) -> tuple[bool, str]:
    try:
        expr = parse_expression(value, part["symbols"], part["aliases"])
    except ValueError as err:
        return False, str(err)
    values = _values_at(expr, part["points"])
    if not all(math.isfinite(v) for v in values):
        return False, messages["not_finite"]

    def matches(hashes: list[str]) -> bool:
        for i, (v, q) in enumerate(zip(values, part["q"])):
            b = bucket(v, float(q))
            if not any(digest(label, f"{part['name']}|{i}", str(b + k), iterations) == hashes[i] for k in (0, -1, 1)):
                return False
        return True

    if matches(part["hashes"]):
        return True, messages["right"]
    for mistake in part["mistakes"]:
        if matches(mistake["hashes"]):
            return False, mistake["feedback"]
    return False, messages["wrong"]


def _check_choice(part: dict, label: str, value: Any, iterations: int, messages: dict) -> tuple[bool, str]:
    chosen = [value] if isinstance(value, str) else list(value) if isinstance(value, (list, tuple, set)) else []
    ids = [o["id"] for o in part["options"]]
    if not chosen or any(c not in ids for c in chosen) or (not part["multiple"] and len(chosen) != 1):
        return False, messages["no_choice"]
    if digest(label, part["name"], ",".join(sorted(chosen)), iterations) == part["hash"]:
        return True, part["feedback"].get(chosen[0], messages["right"]) if len(chosen) == 1 else messages["right"]
    for c in chosen:
        if c in part["feedback"]:
            return False, part["feedback"][c]
    return False, messages["wrong"]


def design_metrics(part: Mapping, setting: Mapping) -> list[dict]:
    """The metrics of each run of a design part's lab at a reader's setting (the lab's defaults for the rest).

    Parameters
    ----------
    part : mapping
        A design part of a spec.
    setting : mapping
        The reader's values of the part's controls.

    Returns
    -------
    list of dict
        Each run's `METRICS`, in the lab's order of runs.

    Raises
    ------
    ValueError
        If the setting names another control, or the lab refuses it.
    """
    from .labs.settings import LABS, lab_runs
    from .specification import PAPER_SPECIFICATION

    lab = LABS[part["lab"]]
    unknown = sorted(set(setting) - set(part["controls"]))
    if unknown:
        raise ValueError(f"setting names {unknown[0]!r}, which is not one of the controls {part['controls']}")
    values = {**lab.defaults(part["fixed"].get("vehicle", "SIRI")), **part["fixed"], **setting}
    design = lab.design(**values)
    spec = design.specification or PAPER_SPECIFICATION   # a lab's own band and hold (the comparison lab)
    _, metrics = lab_runs(design, spec)
    violations = [spec.violations(m) for m in metrics]
    return [{"overshoot_pct": m.overshoot_pct, "settling_time": m.settling_time, "peak_speed": m.peak_speed,
             "peak_thrust": m.peak_thrust, "saturated_fraction": m.saturated_fraction, "meets": not v}
            for m, v in zip(metrics, violations)]


def _clause_text(clause: dict, reached: float | None = None) -> str:
    unit = f" {clause['unit']}" if clause["unit"] else ""
    name = clause["metric"].replace("_pct", "").replace("_", " ")
    if clause["metric"] == "meets":
        return "meets the specification" if reached is None else "fails the specification"
    goal = f"{clause['value']:g}"
    text = f"{name} {clause['op']} {goal}{unit}"
    if reached is None:
        return text
    decimals = len(goal.partition(".")[2]) if "e" not in goal else 3
    shown = f"{reached:.{decimals + 1}f}"
    for more in range(decimals + 2, decimals + 7):
        if float(shown) != float(goal):
            break
        shown = f"{reached:.{more}f}"  # the goal's digits cannot tell the reached value from the goal
    return f"{text} (reached {shown}{unit})"


def _check_design(part: dict, setting: Any, messages: dict = MESSAGES) -> tuple[bool, str]:
    if not isinstance(setting, Mapping):
        return False, messages["missing"].format(name=part["name"])
    try:
        runs = design_metrics(part, setting)
    except (ValueError, TypeError) as err:
        return False, messages["infeasible"].format(error=err)
    failing = []
    for clause in part["goal"]:
        chosen = runs if clause["run"] == "all" else [runs[clause["run"]]]
        for metrics in chosen:
            reached = float(metrics[clause["metric"]])
            if not (math.isfinite(reached) and _OPS[clause["op"]](reached, float(clause["value"]))):
                failing.append(_clause_text(clause, reached))
                break
    if failing:
        return False, messages["design"].format(clauses="; ".join(failing))
    return True, messages["right"]


_CHECKS = {"number": _check_number, "expression": _check_expression, "choice": _check_choice}


def check(label: str, values: Any) -> Verdict:
    """Check a reader's answer to an exercise, with the verdict and feedback the book's page gives.

    Parameters
    ----------
    label : str
        The exercise's label (``"ex-08-disturbance"``); run the chapter first, whose last cell publishes its
        exercises (or `register` a spec).
    values : str, number, mapping or sequence
        One part's answer, or a dict of answers by part name (or a list in the parts' order): a number as typed
        (``"21.3"``, ``"21.3 s"``) or a float, an expression as text, an option id (or a list of ids), a lab
        setting as a dict.

    Returns
    -------
    Verdict

    Raises
    ------
    ValueError
        If `label` names no registered exercise, or `values` does not give each part.
    """
    if label not in _REGISTRY:
        raise ValueError(f"label {label!r} names no exercise known yet: run the chapter's cells (its last cell "
                         f"publishes its exercises); known: {sorted(_REGISTRY)[:5]}...")
    entry = _REGISTRY[label]
    parts, messages = entry["exercise"]["parts"], entry["messages"]
    names = [p["name"] for p in parts]
    by_name = isinstance(values, Mapping) and set(values) == {names[0]} and (
        parts[0]["kind"] != "design" or isinstance(values[names[0]], Mapping))
    if len(parts) == 1 and not by_name:
        given = {names[0]: values}
    elif isinstance(values, Mapping):
        given = dict(values)
    elif isinstance(values, (list, tuple)) and len(values) == len(parts):
        given = dict(zip(names, values))
    else:
        raise ValueError(f"values must be a dict with the parts {names} (or a list of {len(parts)} answers)")
    unknown = sorted(set(given) - {p["name"] for p in parts})
    if unknown:
        raise ValueError(f"values names {unknown[0]!r}, not a part of {label}: {[p['name'] for p in parts]}")
    verdicts = []
    for part in parts:
        if part["name"] not in given or given[part["name"]] is None:
            verdicts.append(PartVerdict(part["name"], False, messages["missing"].format(name=part["name"])))
            continue
        value = given[part["name"]]
        if part["kind"] == "design":
            ok, text = _check_design(part, value, messages)
        else:
            ok, text = _CHECKS[part["kind"]](part, label, value, entry["iterations"], messages)
        verdicts.append(PartVerdict(part["name"], ok, text))
    correct = all(v.correct for v in verdicts)
    if len(verdicts) == 1:
        feedback = verdicts[0].feedback
    else:
        feedback = messages["right"] if correct else f"{sum(v.correct for v in verdicts)} of {len(verdicts)} right"
    return Verdict(correct, tuple(verdicts), feedback)


def answer_widget(label: str):
    """A small ipywidgets form for an exercise: a box per part, a Check button and the verdict.

    Parameters
    ----------
    label : str
        A registered exercise's label.

    Returns
    -------
    ipywidgets.VBox
    """
    import ipywidgets as widgets

    if label not in _REGISTRY:
        raise ValueError(f"label {label!r} names no exercise known yet: run the chapter's cells first")
    parts = _REGISTRY[label]["exercise"]["parts"]
    boxes = {}
    for part in parts:
        description = f"{part['prompt']}" + (f" [{part['unit']}]" if part["unit"] else "")
        if part["kind"] == "choice":
            options = [(o["text"], o["id"]) for o in part["options"]]
            box = (widgets.SelectMultiple if part["multiple"] else widgets.RadioButtons)(options=options,
                                                                                        description="")
        elif part["kind"] == "design":
            box = widgets.Text(placeholder="{" + ", ".join(f'"{c}": ...' for c in part["controls"]) + "}")
        else:
            box = widgets.Text(placeholder=part["unit"])
        boxes[part["name"]] = (widgets.Label(description), box)
    button, out = widgets.Button(description="Check"), widgets.HTML()

    def on_click(_):
        values = {}
        for name, (_, box) in boxes.items():
            value = box.value
            part = next(p for p in parts if p["name"] == name)
            if part["kind"] == "design":
                try:
                    value = json.loads(value or "{}")
                except json.JSONDecodeError:
                    value = None
            values[name] = list(value) if isinstance(value, tuple) else value
        verdict = check(label, values)
        out.value = "<br>".join(f"{p.name}: {'✓' if p.correct else '✗'} {p.feedback}" for p in verdict.parts)

    button.on_click(on_click)
    return widgets.VBox([w for pair in boxes.values() for w in pair] + [button, out])
