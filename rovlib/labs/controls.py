"""Slider factories: one ipywidgets control per `Parameter` of a lab.

The kind of control follows from the parameter: options that are strings give a dropdown, booleans a checkbox,
numbers a stepped slider over those stops; a logarithmic range gives an `ipywidgets.FloatLogSlider` and a linear
one an `ipywidgets.FloatSlider`.
"""

from __future__ import annotations

import math
from typing import Sequence

import ipywidgets as widgets

from .._validate import instance, number, positive, sequence_of
from .core import Parameter

__all__ = ["control", "controls", "label_width", "stop_label"]

_CHAR_WIDTH = 0.6
"""A generous average width of one label character in the widgets' sans-serif font [em]."""
_LONG_LABEL = 24
"""Labels longer than this [characters] take their own width instead of widening every slider's label column."""
_TRACK_WIDTH = 22
"""Width of a slider's track and readout after its label [em]."""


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
    number("value", value)
    if value == 0:
        return "0"
    return f"{value:.0e}".replace("e+0", "e").replace("e-0", "e-")


def label_width(parameters: Sequence[Parameter]) -> float:
    """The width of a lab's label column: room for its longest label that is not a long one [em].

    Parameters
    ----------
    parameters : sequence of Parameter
        The lab's parameters.

    Returns
    -------
    float
        At least 10 em.

    Examples
    --------
    >>> from rovlib.labs.settings import POLE_PLACEMENT_LAB
    >>> label_width(POLE_PLACEMENT_LAB.parameters)
    15.0
    """
    sequence_of("parameters", parameters, Parameter, "Parameter")
    short = [len(p.description) for p in parameters if len(p.description) <= _LONG_LABEL]
    return float(max(10, math.ceil(_CHAR_WIDTH * max(short, default=0) + 1)))


def control(parameter: Parameter, label: float = 10.0) -> widgets.ValueWidget:
    """The widget for one parameter, at its default.

    Parameters
    ----------
    parameter : Parameter
        The parameter.
    label : float, optional
        Width of the label column [em] (default 10), as `label_width` gives it for the lab; a label longer than
        fits a column takes the width of its own text.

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
    instance("parameter", parameter, Parameter, "a Parameter")
    positive("label", label, "em")
    p = parameter
    long = len(p.description) > _LONG_LABEL
    common = {"description": p.description, "style": {"description_width": "initial" if long else f"{label:g}em"}}
    slider = {"width": f"{label + _TRACK_WIDTH:g}em"}
    if p.options:
        if all(isinstance(o, bool) for o in p.options):
            return widgets.Checkbox(value=bool(p.default), indent=not long, **common)
        if all(isinstance(o, str) for o in p.options):
            return widgets.Dropdown(options=list(p.options), value=p.default, **common)
        return widgets.SelectionSlider(options=[(stop_label(o), o) for o in p.options], value=p.default,
                                       layout=slider, **common)
    if p.low is None or p.high is None or p.step is None:
        raise ValueError(f"parameter {p.name!r}: a slider needs low, high and step; got {p!r}")
    if p.log:
        return widgets.FloatLogSlider(value=p.default, base=10, min=math.log10(p.low), max=math.log10(p.high),
                                      step=p.step, readout_format=".3g", layout=slider, **common)
    return widgets.FloatSlider(value=p.default, min=p.low, max=p.high, step=p.step, continuous_update=True,
                               readout_format=".3g", layout=slider, **common)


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
    sequence_of("parameters", parameters, Parameter, "Parameter")
    width = label_width(parameters)
    return {p.name: control(p, width) for p in parameters}
