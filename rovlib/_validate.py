"""Argument checks shared by rovlib's public functions.

Each check raises a `ValueError` (a value out of range) or a `TypeError` (a value of the wrong type) that names the
parameter and the allowed range, so that bad input fails at the boundary, before any work, rather than deep inside
numpy, scipy or python-control. Booleans and strings are never numbers here: ``True`` is not a mass and ``"0.1"``
is not a gain.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["number", "positive", "nonnegative", "fraction", "integer", "boolean", "one_of", "finite_array",
           "seed", "grid_size", "flc_gain", "real_sequence", "instance", "distance", "sample_time_in_range",
           "depth", "mapping", "sequence_of", "text", "law_arguments", "metric", "MAX_GRID_POINTS", "MAX_ITEMS", "LAM_MIN", "LAM_MAX", "DISTANCE_RANGE", "SAMPLE_TIME_RANGE",
           "FORCE_MAX"]

MAX_GRID_POINTS = 2_000_000
"""Largest number of time samples a simulation or a design grid may ask for (about 50 MB of results)."""

LAM_MIN = 1e-6
"""Smallest FLC gain lambda [1/s]: a time constant of 11 days; smaller ones overflow the designs' time grids."""

LAM_MAX = 100.0
"""Largest FLC gain lambda [1/s]: a time constant of 10 ms, far beyond any thruster; larger ones only break the
numerics of the designs."""

DISTANCE_RANGE = (1e-9, 1e5)
"""Allowed size of a depth change [m]: from a nanometre to 100 km, nine times deeper than the deepest ocean."""

FORCE_MAX = 1e6
"""Largest size of a constant disturbance force [N]: a hundred tonnes-force, ten thousand times the book's thrusters;
larger ones overflow a run's fixed-step integration."""

MAX_ITEMS = 10_000
"""Largest number of entries of a sequence or a mapping a function takes (set points, grid ratios, designs): each
costs at least one closed-loop run."""


SAMPLE_TIME_RANGE = (1e-6, 1e4)
"""Allowed sample times [s] of the sampled-loop functions and the speed filter: from a microsecond to about three
hours."""


def _unit(unit: str) -> str:
    return f" [{unit}]" if unit else ""


def _is_real_scalar(value) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, numbers.Real):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"


def _as_float(name: str, value, unit: str = "") -> float:
    if not _is_real_scalar(value):
        raise TypeError(f"{name} must be a real number{_unit(unit)}; got {value!r} ({type(value).__name__})")
    return float(value)


def number(name: str, value, unit: str = "", *, low: float | None = None, high: float | None = None,
           low_open: bool = False, high_open: bool = False) -> float:
    """Return `value` as a finite float in the range ``[low, high]`` (open ends as asked), or raise."""
    x = _as_float(name, value, unit)
    below = low is not None and (x <= low if low_open else x < low)
    above = high is not None and (x >= high if high_open else x > high)
    if not math.isfinite(x) or below or above:
        raise ValueError(f"{name} must be a finite number{_range(low, high, low_open, high_open)}{_unit(unit)}; "
                         f"got {value!r}")
    return x


def _range(low, high, low_open, high_open) -> str:
    if low is not None and high is not None:
        return f" in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
    if low is not None:
        return f" {'>' if low_open else '>='} {low:g}"
    if high is not None:
        return f" {'<' if high_open else '<='} {high:g}"
    return ""


def metric(name: str, value, unit: str = "", *, low: float | None = None, high: float | None = None) -> float:
    """Return a measured value as a float: NaN (missing, as in python-control) or finite in ``[low, high]``."""
    x = _as_float(name, value, unit)
    return x if math.isnan(x) else number(name, x, unit, low=low, high=high)


def positive(name: str, value, unit: str = "") -> float:
    """Return `value` as a float, or raise if it is not a finite number > 0."""
    return number(name, value, unit, low=0.0, low_open=True)


def flc_gain(value, name: str = "lam") -> float:
    """Return the FLC gain lambda as a float in [LAM_MIN, LAM_MAX] [1/s], or raise."""
    return number(name, value, "1/s", low=LAM_MIN, high=LAM_MAX)


def sample_time_in_range(name: str, value) -> float:
    """Return a sample time [s] in `SAMPLE_TIME_RANGE`, or raise."""
    return number(name, value, "s", low=SAMPLE_TIME_RANGE[0], high=SAMPLE_TIME_RANGE[1])


def distance(name: str, value, *, signed: bool = False) -> float:
    """Return a depth change [m] whose size is in `DISTANCE_RANGE` (either sign if `signed`), or raise."""
    x = _as_float(name, value, "m")
    low, high = DISTANCE_RANGE
    if not (math.isfinite(x) and low <= (abs(x) if signed else x) <= high):
        size = "size " if signed else ""
        raise ValueError(f"{name} must be a finite depth change of {size}[{low:g}, {high:g}] [m]; got {value!r}")
    return x


def depth(name: str, value) -> float:
    """Return a depth [m] (positive down) within `DISTANCE_RANGE`'s largest change of the surface, or raise."""
    return number(name, value, "m", low=-DISTANCE_RANGE[1], high=DISTANCE_RANGE[1])


def text(name: str, value, *, optional: bool = False) -> str | None:
    """Return `value` if it is a string (or None, if `optional`), or raise a TypeError."""
    if value is None and optional:
        return None
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string{' or None' if optional else ''}; got {value!r} "
                        f"({type(value).__name__})")
    return value


def mapping(name: str, value, what: str, *, min_length: int = 1, max_length: int = MAX_ITEMS):
    """Return `value` if it is a mapping of `min_length` to `max_length` entries, or raise; `what` says of what."""
    from collections.abc import Mapping
    if not isinstance(value, Mapping):
        raise TypeError(f"{name} must be a mapping of {what}; got {value!r} ({type(value).__name__})")
    if not min_length <= len(value) <= max_length:
        raise ValueError(f"{name} must hold between {min_length} and {max_length:,} entries; got {len(value)}")
    return value


def sequence_of(name: str, value, types, what: str, *, min_length: int = 1, max_length: int = MAX_ITEMS) -> tuple:
    """Return `value` as a tuple if it is a sequence of `min_length` to `max_length` instances of `types`, or raise.

    A value that is not a sized collection (a list, a tuple, an array, a mapping's values; not a string or a
    mapping) is a `TypeError` naming `name`; an entry of another type a `TypeError` naming the entry (``name[i]``).
    """
    from collections.abc import Collection, Mapping
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Collection):
        raise TypeError(f"{name} must be a sequence of {what}; got {value!r} ({type(value).__name__})")
    if not min_length <= len(value) <= max_length:
        least = ("a non-empty sequence" if min_length == 1 else "a sequence" if min_length == 0 else
                 f"a sequence of at least {min_length} and")
        raise ValueError(f"{name} must be {least} of at most {max_length:,} {what}; got {len(value)}")
    items = tuple(value)
    for i, item in enumerate(items):
        instance(f"{name}[{i}]", item, types, what)
    return items


_LAW_ARGUMENTS = (("z", "m"), ("w", "m/s"), ("integral", "m s"), ("r", "m"), ("r_dot", "m/s"), ("r_ddot", "m/s^2"))


def law_arguments(*values) -> None:
    """Raise unless each of a law's arguments ``z, w, integral, r, r_dot, r_ddot`` is finite and real.

    For the public ``thrust_command`` of a law; `rovlib.simulate` calls the unchecked ``_thrust_command`` on its
    own (finite) states instead, so that the check costs nothing per step.
    """
    for (name, unit), value in zip(_LAW_ARGUMENTS, values):
        if not (isinstance(value, float) and math.isfinite(value)):
            finite_array(name, value, unit=unit)


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return `value` as a float, or raise if it is not a finite number >= 0."""
    return number(name, value, unit, low=0.0)


def fraction(name: str, value, unit: str = "fraction") -> float:
    """Return `value` as a float in the open interval (0, 1), or raise."""
    return number(name, value, unit, low=0.0, high=1.0, low_open=True, high_open=True)


def integer(name: str, value, *, low: int | None = None, high: int | None = None, advice: str = "") -> int:
    """Return `value` as an int in ``[low, high]``, or raise: a count is an int (or a numpy integer), never a float."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be an integer; got {value!r} ({type(value).__name__})")
    x = int(value)
    if (low is not None and x < low) or (high is not None and x > high):
        span = f" in [{low}, {high}]" if low is not None and high is not None else (
            f" >= {low}" if low is not None else (f" <= {high}" if high is not None else ""))
        raise ValueError(f"{name} must be an integer{span}; got {value!r}{'. ' + advice if advice else ''}")
    return x


def boolean(name: str, value) -> bool:
    """Return `value` if it is a bool, or raise a TypeError."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False; got {value!r} ({type(value).__name__})")
    return bool(value)


def one_of(name: str, value, options) -> str:
    """Return `value` if it is one of `options`, or raise."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of {list(options)}; got {value!r} ({type(value).__name__})")
    if value not in options:
        raise ValueError(f"{name} must be one of {list(options)}; got {value!r}")
    return value


def finite_array(name: str, value, shape: tuple[int, ...] | None = None, dtype=float, *, unit: str = "",
                 ravel: bool = False) -> np.ndarray:
    """Return `value` as an array of finite real (or, with ``dtype=complex``, complex) entries, or raise.

    Strings, None, booleans and (unless `dtype` is complex) complex numbers are a `TypeError`; a wrong shape or a
    non-finite entry is a `ValueError`.
    """
    if value is None or isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be an array of numbers{_unit(unit)}; got {value!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of numbers{_unit(unit)}; got {value!r}") from None
    allowed = "iufc" if np.dtype(dtype).kind == "c" else "iuf"
    if raw.dtype.kind not in allowed:
        kind = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "strings", "O": "objects"}.get(
            raw.dtype.kind, str(raw.dtype))
        raise TypeError(f"{name} must be an array of {'complex' if 'c' in allowed else 'real'} numbers"
                        f"{_unit(unit)}; got {kind}: {value!r}")
    if isinstance(value, (list, tuple)) and raw.dtype.kind in "iufc" and any(
            isinstance(x, (bool, np.bool_)) for x in np.asarray(value, dtype=object).ravel()):
        raise TypeError(f"{name} must be an array of numbers{_unit(unit)}, not booleans; got {value!r}")
    array = raw.astype(dtype)
    if ravel:
        array = np.ravel(array)
    if shape is not None and array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}; got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must contain only finite numbers; got {value!r}")
    return array


def real_sequence(name: str, value, unit: str = "", *, low: float | None = None, high: float | None = None,
                  low_open: bool = False, high_open: bool = False, min_length: int = 1,
                  max_length: int = MAX_GRID_POINTS) -> tuple[float, ...]:
    """Return a one-dimensional sequence of real numbers as a tuple of floats, each in ``[low, high]``, or raise.

    A scalar, a string, None or a nested sequence is a `TypeError`; too few or too many entries, or an entry out of
    range, a `ValueError` naming the entry (``name[i]``).
    """
    try:
        flat = not isinstance(value, (str, bytes, dict)) and hasattr(value, "__len__") and np.ndim(value) == 1
    except ValueError:                      # a ragged nesting
        flat = False
    if not flat:
        raise TypeError(f"{name} must be a sequence of real numbers{_unit(unit)}; got {value!r} "
                        f"({type(value).__name__})")
    if not min_length <= len(value) <= max_length:
        raise ValueError(f"{name} must hold between {min_length} and {max_length:,} numbers; got {len(value)}")
    return tuple(number(f"{name}[{i}]", x, unit, low=low, high=high, low_open=low_open, high_open=high_open)
                 for i, x in enumerate(value))


def instance(name: str, value, types, what: str):
    """Return `value` if it is an instance of `types`, or raise a TypeError saying it must be `what`."""
    if not isinstance(value, types):
        raise TypeError(f"{name} must be {what}; got {value!r} ({type(value).__name__})")
    return value


def seed(name: str, value) -> int | None:
    """Return `value` if it is None or an integer >= 0 (a seed of `numpy.random.default_rng`), or raise."""
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be None or an integer >= 0; got {value!r} ({type(value).__name__})")
    if value < 0:
        raise ValueError(f"{name} must be None or an integer >= 0; got {value!r}")
    return int(value)


def grid_size(name: str, count: float, advice: str, limit: int = MAX_GRID_POINTS) -> int:
    """Return `count` as an int, or raise if a grid of that many points exceeds `limit`; `advice` says what to change."""
    if not count <= limit:
        raise ValueError(f"{name}: this run needs {count:.3g} time samples, more than the limit of {limit:,}; "
                         f"{advice}")
    return int(count)
