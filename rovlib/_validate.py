"""Argument checks shared by rovlib's public functions.

Each check raises a `ValueError` that names the parameter and the allowed range, so that bad input fails at the
boundary rather than deep inside numpy, scipy or python-control.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["positive", "nonnegative", "finite_array"]


def positive(name: str, value: float, unit: str = "") -> float:
    """Return `value` as a float, or raise if it is not a finite number > 0."""
    number = _as_float(name, value)
    if not number > 0 or math.isinf(number):
        raise ValueError(f"{name} must be a finite number > 0{_unit(unit)}; got {value!r}")
    return number


def nonnegative(name: str, value: float, unit: str = "") -> float:
    """Return `value` as a float, or raise if it is not a finite number >= 0."""
    number = _as_float(name, value)
    if not number >= 0 or math.isinf(number):
        raise ValueError(f"{name} must be a finite number >= 0{_unit(unit)}; got {value!r}")
    return number


def finite_array(name: str, value, shape: tuple[int, ...] | None = None, dtype=float) -> np.ndarray:
    """Return `value` as an array of finite entries, optionally of a given shape."""
    try:
        array = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers; got {value!r}") from None
    if shape is not None and array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}; got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must contain only finite numbers; got {value!r}")
    return array


def _as_float(name: str, value) -> float:
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a number; got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number; got {value!r}") from None


def _unit(unit: str) -> str:
    return f" [{unit}]" if unit else ""
