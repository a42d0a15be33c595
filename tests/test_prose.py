"""rovlib.prose: the prose's numbers are the text myst-nb's glue role would show, without negative zeros."""

import math

import numpy as np
import pytest
from myst_nb.core.variables import format_plain_text

from rovlib.prose import Prose, format_value

CASES = [(0.973123, ".3f"), (31.25, ".1f"), (5.4399, ".3g"), (0.0734, ".2g"), (0.7412, ".0%"), (0.125, ".1%"),
         (1234.5, ".0f"), (3.2e-5, ".1e"), (7, "d"), (12, ""), (0.5, ""), ("SIRI and RRC", ""), ("12%", "s"),
         (np.float64(2.345678), ".2f"), (np.int64(9), "d"), (np.float32(0.25), ".2f"), (True, "")]


@pytest.mark.parametrize("value, spec", CASES)
def test_text_is_what_the_glue_role_shows(value, spec):
    # The oracle: myst-nb's own formatting of a glued value's text/plain (the {glue:text} role of the book).
    plain = repr(value.item() if isinstance(value, np.generic) else value)
    assert format_value(value, spec) == format_plain_text(plain, spec)


@pytest.mark.parametrize("value, spec, text", [(-0.0004, ".3f", "0.000"), (-0.0, ".1f", "0.0"),
                                               (-0.004, ".0%", "0%"), (-1e-9, ".2g", "-1e-09"),
                                               (-0.26, ".1f", "-0.3")])
def test_no_negative_zero(value, spec, text):
    assert format_value(value, spec) == text


def test_prose_keeps_the_text_by_name_and_replaces_it_on_rerun():
    prose = Prose(glue=False)
    assert prose("speed", 0.31494, ".2f") is None
    assert prose.speed == "0.31"
    prose("speed", 0.4, ".2f")
    assert (prose.speed, prose.names) == ("0.40", ("speed",))


def test_prose_glues_the_same_text(monkeypatch):
    glued = {}
    monkeypatch.setattr("myst_nb.glue", lambda name, value, display=True: glued.update({name: (value, display)}))
    prose = Prose()
    prose("ratio", 1.0487, ".3f")
    assert glued == {"ratio": ("1.049", False)}


@pytest.mark.parametrize("value, spec, match", [
    (math.nan, ".2f", "value must be finite"), (math.inf, ".0f", "value must be finite"),
    ("ten", ".2f", "value must be a real number"), (None, ".2f", "value must be a real number"),
    (2.5, "d", "value must be a whole number"),
    (1.0, ".2q", "spec must end in one of"), (True, ".1f", "value must be a real number")])
def test_bad_values_and_specs_name_the_problem(value, spec, match):
    with pytest.raises(ValueError, match=match):
        format_value(value, spec)


def test_spec_must_be_a_string():
    with pytest.raises(TypeError, match="spec must be a format spec string"):
        format_value(1.0, 2)


@pytest.mark.parametrize("name", ["ans_os_0.68", "2fast", "_hidden", "names", "", 3])
def test_names_must_be_attribute_names(name):
    with pytest.raises(ValueError, match="name must"):
        Prose(glue=False)(name, 1.0, ".1f")


def test_unknown_name_says_which_cell_to_run():
    prose = Prose(glue=False)
    with pytest.raises(AttributeError, match="'tmin' has been stated"):
        prose.tmin


def test_attributes_are_set_only_by_calling():
    prose = Prose(glue=False)
    with pytest.raises(AttributeError, match="prose\\(name, value, spec\\)"):
        prose.speed = "0.31"
