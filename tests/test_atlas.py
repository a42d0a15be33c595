"""Robustness atlas: grid points against single rl.simulate runs on the mismatched plant."""

import numpy as np
import pytest

import rovlib as rl
from rovlib.atlas import plot_atlas, robustness_atlases
from rovlib.vehicles import mismatched_plant

LAM = 0.1


@pytest.fixture(scope="module")
def atlases():
    designs = {"FLC": rl.Controller(rl.SIRI, LAM), "PID": rl.Controller(rl.SIRI, LAM, rl.PID(0.6, 0.05, 1.0))}
    return designs, robustness_atlases(designs, [0.8, 1.2], [0.7, 1.0, 1.3], t_final=150.0)


def test_mismatched_plant_scales_mass_and_drag_only():
    plant = mismatched_plant(rl.RRC, 1.2, 0.7)
    assert plant.mass == pytest.approx(1.2 * rl.RRC.mass) and plant.drag == pytest.approx(0.7 * rl.RRC.drag)
    assert plant.thrust_max == rl.RRC.thrust_max and plant.speed_max == rl.RRC.speed_max


@pytest.mark.parametrize("name", ["FLC", "PID"])
@pytest.mark.parametrize("i, j", [(0, 0), (1, 2), (0, 1)])
def test_grid_point_matches_a_single_simulation(atlases, name, i, j):
    designs, maps = atlases
    atlas = maps[name]
    plant = mismatched_plant(rl.SIRI, atlas.mass_ratios[i], atlas.drag_ratios[j])
    expected = rl.step_metrics(rl.simulate(plant, designs[name], rl.step(8.0), 150.0))
    assert atlas.overshoot_pct[i, j] == pytest.approx(expected.overshoot_pct, abs=0.05)
    assert atlas.peak_speed[i, j] == pytest.approx(expected.peak_speed, abs=1e-3)
    assert atlas.settling_time[i, j] == pytest.approx(expected.settling_time, abs=0.05)
    assert atlas.met[i, j] == rl.PAPER_SPECIFICATION.met(expected)


def test_worst_reports_value_and_place(atlases):
    atlas = atlases[1]["FLC"]
    value, mass, drag = atlas.worst("peak_speed")
    assert value == pytest.approx(atlas.peak_speed.max())
    assert (mass, drag) == (0.8, 0.7)  # lighter and less drag: fastest


def test_plot_atlas_draws_one_panel_per_design_and_metric(atlases):
    fig = plot_atlas(list(atlases[1].values()))
    assert len([ax for ax in fig.axes if ax.get_label() != "<colorbar>"]) == 6


def test_rejects_bad_input():
    flc = {"FLC": rl.Controller(rl.SIRI, LAM)}
    with pytest.raises(ValueError, match="designs"):
        robustness_atlases({}, [1.0], [1.0])
    with pytest.raises(ValueError, match="mass_ratios"):
        robustness_atlases(flc, [0.0, 1.0], [1.0])
    with pytest.raises(ValueError, match="metrics"):
        plot_atlas([object()], ["rise_time"])


def test_failures_name_the_broken_clauses(atlases):
    designs, maps = atlases
    atlas = maps["FLC"]
    plant = mismatched_plant(rl.SIRI, 0.8, 0.7)
    violations = rl.PAPER_SPECIFICATION.violations(rl.step_metrics(rl.simulate(plant, designs["FLC"], 8.0, 150.0)))
    assert atlas.failures[0, 0] == tuple(v.clause for v in violations)
    assert all(isinstance(c, rl.Clause) for c in atlas.failed_clauses())
