"""Slider factories: one ipywidgets control per `Parameter` of a lab.

The kind of control follows from the parameter: options that are strings give a dropdown, booleans a checkbox,
numbers a stepped slider over those stops; a logarithmic range gives an `ipywidgets.FloatLogSlider` and a linear
one an `ipywidgets.FloatSlider`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Sequence

import ipywidgets as widgets

if TYPE_CHECKING:
    from .settings import Parameter

__all__ = ["control", "controls", "stop_label"]

_STYLE = {"description_width": "10em"}
_LAYOUT = {"width": "32em"}


def stop_label(value: float) -> str:
    """The label of a stop of a stepped slider: ``"0"``, ``"1e-4"``, ``"2e1"``.

    Parameters
    ----------
    value : float
        The stop.

    Returns
    -------
    str

    Examples
    --------
    >>> stop_label(0.0), stop_label(2e-4), stop_label(50.0)
    ('0', '2e-4', '5e1')
    """
    if value == 0:
        return "0"
    return f"{value:.0e}".replace("e+0", "e").replace("e-0", "e-")


def control(parameter: Parameter) -> widgets.ValueWidget:
    """The widget for one parameter, at its default.

    Parameters
    ----------
    parameter : Parameter
        The parameter.

    Returns
    -------
    ipywidgets.ValueWidget
        Dropdown, Checkbox, SelectionSlider, FloatLogSlider or FloatSlider; its ``description`` is the parameter's
        label and unit.

    Raises
    ------
    ValueError
        If a continuous parameter has no range or step.
    """
    p = parameter
    common = {"description": p.description, "style": _STYLE}
    if p.options:
        if all(isinstance(o, bool) for o in p.options):
            return widgets.Checkbox(value=bool(p.default), **common)
        if all(isinstance(o, str) for o in p.options):
            return widgets.Dropdown(options=list(p.options), value=p.default, **common)
        return widgets.SelectionSlider(options=[(stop_label(o), o) for o in p.options], value=p.default,
                                       layout=_LAYOUT, **common)
    if p.low is None or p.high is None or p.step is None:
        raise ValueError(f"parameter {p.name!r}: a slider needs low, high and step; got {p!r}")
    if p.log:
        return widgets.FloatLogSlider(value=p.default, base=10, min=math.log10(p.low), max=math.log10(p.high),
                                      step=p.step, readout_format=".3g", layout=_LAYOUT, **common)
    return widgets.FloatSlider(value=p.default, min=p.low, max=p.high, step=p.step, continuous_update=True,
                               readout_format=".3g", layout=_LAYOUT, **common)


def controls(parameters: Sequence[Parameter]) -> dict[str, widgets.ValueWidget]:
    """One widget per parameter, by parameter name, in order.

    Parameters
    ----------
    parameters : sequence of Parameter
        The lab's parameters.

    Returns
    -------
    dict of str to ipywidgets.ValueWidget
    """
    return {p.name: control(p) for p in parameters}
