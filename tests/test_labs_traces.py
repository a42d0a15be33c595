"""The kernel labs that compare runs draw them apart: by colour and by line style, each named in the legend.

The oracle is matplotlib's own record of what it draws (each line's colour, dash pattern and the legend's texts) and
the Okabe-Ito palette as its authors publish it.
"""

from __future__ import annotations

import matplotlib.colors as mcolors
import pytest

from rovlib import labs

OKABE_ITO = {"#000000", "#e69f00", "#56b4e9", "#009e73", "#f0e442", "#0072b2", "#d55e00", "#cc79a7"}
BUILDERS = {"two_dof": labs.two_dof_lab, "robustness": labs.robustness_lab, "sliding_mode": labs.sliding_mode_lab,
            "real_vehicle": labs.real_vehicle_lab}


@pytest.mark.parametrize("name", list(BUILDERS))
def test_each_run_has_its_own_colour_and_dash_and_a_legend_entry(name: str) -> None:
    lab = BUILDERS[name]()
    figure = lab._renderer.figure
    first = figure.response_figure.lines
    legend = [t.get_text() for t in figure.fig.legends[0].get_texts()]
    for label in lab.settings.legend:
        assert any(label in text for text in legend), (label, legend)
    for nominal, other in zip((first["z"], first["w"], first["u"]), figure.others[0]):
        colours = [mcolors.to_hex(line.get_color()) for line in (nominal, other)]
        assert set(colours) <= OKABE_ITO and colours[0] != colours[1], colours
        assert nominal.get_linestyle() == "-" and other.get_linestyle() not in ("-", "None"), (
            nominal.get_linestyle(), other.get_linestyle())
