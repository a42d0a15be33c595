"""Bad input gets a clear error naming the parameter and its range, raised before any work (issue 8, section 8)."""

import math

import numpy as np
import pytest

import rovlib as rl

LAM = 0.1


def flc(vehicle=rl.SIRI):
    return rl.Controller(vehicle, LAM)


# --- simulate ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, match", [
    ({"t_final": 0.0}, r"t_final must be a finite number > 0 \[s\]"),
    ({"t_final": -5.0}, "t_final must be"),
    ({"sample_time": 0.0}, r"sample_time must be a finite number > 0 \[s\]"),
    ({"sample_time": -0.1}, "sample_time must be"),
    ({"noise_std": 0.1}, "noise_std > 0 needs a sample_time"),
    ({"noise_std": -0.1, "sample_time": 0.1}, "noise_std must be a finite number >= 0"),
    ({"dt": 0.0}, "dt must be"),
    ({"disturbance": math.nan}, "disturbance must be a finite number"),
])
def test_bad_simulation_arguments(kwargs, match):
    arguments = {"t_final": 10.0, **kwargs}
    t_final = arguments.pop("t_final")
    with pytest.raises(ValueError, match=match):
        rl.simulate(rl.SIRI, flc(), 1.0, t_final, **arguments)


def test_bad_controller_type_and_gains():
    with pytest.raises(TypeError, match="controller must be a Controller or an OpenLoop"):
        rl.simulate(rl.SIRI, rl.PID(1.0), 1.0, 10.0)
    with pytest.raises(TypeError, match="outer must be None, a PID or a StateFeedback"):
        rl.Controller(rl.SIRI, LAM, outer=[1, 2, 3])
    with pytest.raises(ValueError, match="kp must be a finite number >= 0"):
        rl.PID(-1.0)
    with pytest.raises(ValueError, match=r"K must have shape \(3,\)"):
        rl.StateFeedback([1.0, 2.0])
    with pytest.raises(ValueError, match="sign must be one of"):
        rl.Controller(rl.SIRI, LAM, sign="minus")


def test_nonfinite_disturbance_function_fails_before_work():
    with pytest.raises(ValueError, match=r"disturbance\(t\) must return a finite force \[N\]"):
        rl.simulate(rl.SIRI, flc(), 1.0, 10.0, disturbance=lambda t: math.nan)


def test_bad_staircases():
    with pytest.raises(ValueError, match="strictly increasing"):
        rl.staircase([(0.0, 1.0), (0.0, 2.0)])
    with pytest.raises(ValueError, match=r"non-empty sequence of \(time \[s\], depth \[m\]\) pairs"):
        rl.staircase([])
