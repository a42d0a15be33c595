"""References: steps and staircases (piecewise constant) and smooth trajectories."""

import numpy as np
import pytest

import rovlib as rl


def test_step_and_staircase_values_rates_and_breaks():
    ref = rl.staircase([(0.0, 2.0), (100.0, 5.0), (150.0, -1.0)])
    t = np.array([0.0, 50.0, 99.999, 100.0, 149.0, 150.0, 1e4])
    np.testing.assert_array_equal(ref(t), [2.0, 2.0, 2.0, 5.0, 5.0, -1.0, -1.0])
    np.testing.assert_array_equal(ref.rate(t), np.zeros(7))
    np.testing.assert_array_equal(ref.acceleration(t), np.zeros(7))
    assert ref.breaks == (0.0, 100.0, 150.0) and ref.final_depth == -1.0
    late = rl.step(8.0, time=5.0)
    assert float(late(4.999)) == 0.0 and float(late(5.0)) == 8.0 and late.breaks == (5.0,)
    assert isinstance(late, rl.Reference) and isinstance(late, rl.Staircase)


def test_trajectory_evaluates_its_callables_and_broadcasts_constants():
    ref = rl.trajectory(lambda t: 0.5 * t**2, lambda t: t, lambda t: 1.0, breaks=[3.0], final_depth=4.5)
    t = np.array([0.0, 1.0, 2.0])
    np.testing.assert_allclose(ref(t), [0.0, 0.5, 2.0])
    np.testing.assert_allclose(ref.rate(t), t)
    np.testing.assert_allclose(ref.acceleration(t), [1.0, 1.0, 1.0])
    assert ref.breaks == (3.0,) and ref.final_depth == 4.5
    assert np.shape(ref.acceleration(2.0)) == ()
    assert isinstance(ref, rl.Reference) and isinstance(ref, rl.Trajectory)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"position": None}, TypeError, "position must be a callable"),
    ({"rate": lambda t: "fast"}, TypeError, "rate must be an array of numbers"),
    ({"acceleration": lambda t: np.full(t.shape, np.nan)}, ValueError, "acceleration must contain only finite"),
    ({"position": lambda t: np.zeros(5)}, ValueError, "vectorised"),
    ({"position": lambda t: [float(x) for x in t if x > 10]}, ValueError, "vectorised"),
    ({"breaks": (5.0, 2.0)}, ValueError, "breaks must be >= 0 and strictly increasing"),
    ({"breaks": (-1.0,)}, ValueError, "breaks must be"),
    ({"final_depth": float("nan")}, ValueError, "final_depth must be a finite number"),
    ({"final_depth": "8"}, TypeError, "final_depth must be a real number"),
])
def test_bad_trajectories_are_refused(kwargs, error, match):
    arguments = {"position": lambda t: t, "rate": lambda t: np.ones_like(t), "acceleration": lambda t: 0.0 * t,
                 "breaks": (), "final_depth": 1.0, **kwargs}
    position, rate, acceleration = arguments.pop("position"), arguments.pop("rate"), arguments.pop("acceleration")
    with pytest.raises(error, match=match):
        rl.trajectory(position, rate, acceleration, **arguments)
