"""Chapter 1 helpers: the restoring vector against a numeric rotation, the open-loop plot against its data."""

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy as sp
from scipy.spatial.transform import Rotation

import rovlib as rl
from rovlib import plotting, symbolic


def test_restoring_forces_match_rotated_weight_and_buoyancy():
    rf = symbolic.restoring_forces()
    rng = np.random.default_rng(1)
    phi, theta, psi = rng.uniform(-1, 1, 3)
    W, B = 900.0, 880.0
    r_g, r_b = rng.normal(size=3) * 0.1, rng.normal(size=3) * 0.1
    to_body = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix().T
    f_g, f_b = to_body @ [0, 0, W], to_body @ [0, 0, -B]
    expected = -np.concatenate([f_g + f_b, np.cross(r_g, f_g) + np.cross(r_b, f_b)])
    values = {rf.weight: W, rf.buoyancy: B, **dict(zip(rf.angles, (phi, theta, psi))),
              **dict(zip(rf.r_g, r_g)), **dict(zip(rf.r_b, r_b))}
    np.testing.assert_allclose(np.array(rf.g.subs(values).evalf(), dtype=float).ravel(), expected, atol=1e-9)


def test_heave_restoring_force_needs_neutral_buoyancy():
    rf = symbolic.restoring_forces()
    level = {angle: 0 for angle in rf.angles}
    assert sp.simplify(rf.g[2].subs(level) + (rf.weight - rf.buoyancy)) == 0
    assert sp.simplify(rf.g.subs(rf.coincident_centres)[3:, 0]) == sp.zeros(3, 1)
    assert rf.g.subs(rf.neutral_buoyancy)[2] == 0


def test_plot_open_loop_draws_speeds_and_terminal_speeds():
    responses = [rl.simulate(v, rl.OpenLoop(v.thrust_max), 0.0, 30.0) for v in rl.VEHICLES.values()]
    fig = plotting.plot_open_loop(responses)
    lines = fig.axes[0].get_lines()
    assert len(lines) == 3 * len(responses)
    for k, (response, vehicle) in enumerate(zip(responses, rl.VEHICLES.values())):
        speed, terminal, limit = lines[3 * k: 3 * k + 3]
        np.testing.assert_array_equal(speed.get_ydata(), response.w)
        assert terminal.get_ydata()[0] == pytest.approx(math.sqrt(vehicle.thrust_max / vehicle.drag))
        assert limit.get_ydata()[0] == vehicle.speed_max
    plt.close(fig)
    with pytest.raises(ValueError, match="responses"):
        plotting.plot_open_loop([])
