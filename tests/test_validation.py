"""Bad input gets a clear error naming the parameter and its range, raised before any work (issue 8, section 8)."""

import math

import numpy as np
import pytest

import rovlib as rl
import rovlib.paper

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


# --- issue 8, section 8, one test per bullet ------------------------------------------------------------------

def test_nan_tolerances_are_refused():
    for name in ("rtol", "atol"):
        with pytest.raises(ValueError, match=rf"{name} must be a finite number in \[1e-13, 0.001\]"):
            rl.simulate(rl.SIRI, flc(), 2.0, 100.0, **{name: math.nan})


def test_atol_zero_is_refused_with_its_range():
    with pytest.raises(ValueError, match=r"atol must be a finite number in \[1e-13, 0.001\]"):
        rl.simulate(rl.SIRI, flc(), 2.0, 100.0, atol=0.0)


def test_poles_not_asked_for_are_refused():
    # Two copies of one complex pole and one conjugate: not a conjugate-symmetric set.
    with pytest.raises(ValueError, match="needs its own conjugate"):
        rl.pole_placement("SIRI", LAM, [-0.1 + 0.1j, -0.1 - 0.1j, -0.1 + 0.1j])


def test_a_complex_pole_with_a_tiny_imaginary_part_and_no_conjugate_is_refused():
    with pytest.raises(ValueError, match="needs its own conjugate"):
        rl.pole_placement("SIRI", LAM, [-0.1 + 1e-9j, -0.2, -0.3])


def test_a_nearly_conjugate_pair_is_placed_as_an_exact_pair():
    K = rl.pole_placement("SIRI", LAM, [-0.1 + 0.1j, -0.1 - (0.1 + 1e-12) * 1j, -0.3]).K
    assert np.all(np.isreal(K))


def test_nan_target_is_refused():
    response = rl.simulate(rl.SIRI, flc(), 2.0, 100.0)
    with pytest.raises(ValueError, match="target must be a finite number"):
        rl.step_metrics(response, target=math.nan)


@pytest.mark.parametrize("kwargs, match", [
    ({"dt": 200.0}, r"dt must be <= min\(t_final/20, 1/lam/4\) = 2.5 s"),
    ({"sample_time": 60.0}, r"sample_time must be <= min\(t_final/20, 1/lam\) = 5 s"),
])
def test_grids_coarser_than_the_dynamics_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rl.simulate(rl.SIRI, flc(), 2.0, 100.0, **kwargs)


def test_a_sampled_run_does_not_overrun_t_final():
    response = rl.simulate(rl.SIRI, flc(), 2.0, 100.0, sample_time=3.0)
    assert response.t[-1] <= 100.0


def test_steps_below_the_integrator_resolution_are_refused():
    with pytest.raises(ValueError, match=r"reference: a depth change of 1e-12 m is below 1e4 \* atol"):
        rl.simulate(rl.SIRI, flc(), 1e-12, 100.0)


@pytest.mark.parametrize("kwargs, match", [
    ({"t_final": 1e12}, "dt: this run needs 2e\\+13 time samples, more than the limit of 2,000,000; raise dt"),
    ({"dt": 1e-6}, "dt: this run needs 1e\\+08 time samples"),
    ({"sample_time": 1e-6}, "sample_time: this run needs 1e\\+08 time samples, more than the limit of 200,000"),
])
def test_huge_grids_are_refused_before_any_work(kwargs, match):
    arguments = {"t_final": 100.0, **kwargs}
    with pytest.raises(ValueError, match=match):
        rl.simulate(rl.SIRI, flc(), 2.0, arguments.pop("t_final"), **arguments)


def test_ziegler_nichols_points_are_bounded():
    with pytest.raises(ValueError, match=r"points must be an integer in \[100, 1000000\].*use fewer points"):
        rl.ziegler_nichols(rl.SIRI, LAM, points=1e12)
    with pytest.raises(TypeError, match="points must be an integer"):
        rl.ziegler_nichols(rl.SIRI, LAM, points="4001")


def test_huge_lambda_is_refused_before_pole_placement():
    with pytest.raises(ValueError, match=r"lam must be a finite number in \[1e-06, 100\] \[1/s\]"):
        rl.pole_placement(rl.SIRI, 1e6, [-1.0, -2.0, -3.0])


@pytest.mark.parametrize("call", [
    lambda: rl.closed_loop_transfer("SIRI", "0.1"),
    lambda: rl.Controller(rl.SIRI, "0.1"),
    lambda: rl.PID("0.1"),
    lambda: rl.step("8"),
    lambda: rl.simulate(rl.SIRI, flc(), 2.0, "100"),
    lambda: rl.simulate(rl.SIRI, flc(), 2.0, 100.0, dt="0.05"),
    lambda: rl.Vehicle("X", "100", 1.0, 1.0, 1.0),
    lambda: rl.lqr(rl.SIRI, LAM, ["1", "1", "1"], 1.0),
    lambda: rl.Specification(error_max="0.01"),
])
def test_numbers_given_as_strings_are_a_type_error(call):
    with pytest.raises(TypeError, match="must be a real number|must be an array of"):
        call()


@pytest.mark.parametrize("disturbance, match", [
    (lambda t: np.array([1.0, 2.0]), "must return one real number"),
    (lambda t: "3 N", "must return one real number"),
    (lambda t: 1.0 + 2.0j, "must return one real number"),
])
def test_disturbance_callables_must_return_one_real_number(disturbance, match):
    with pytest.raises(TypeError, match=match):
        rl.simulate(rl.SIRI, flc(), 2.0, 100.0, disturbance=disturbance)


def test_a_disturbance_that_goes_wrong_later_is_reported_with_its_time():
    with pytest.raises(TypeError, match=r"disturbance\(t\) must return one real number \[N\]; at t = "):
        rl.simulate(rl.SIRI, flc(), 2.0, 100.0, disturbance=lambda t: 0.0 if t < 50 else "storm")


@pytest.mark.parametrize("seed, error", [("1", TypeError), (1.5, TypeError), (True, TypeError), (-1, ValueError)])
def test_bad_seeds(seed, error):
    with pytest.raises(error, match="seed must be None or an integer >= 0"):
        rl.simulate(rl.SIRI, flc(), 2.0, 100.0, sample_time=0.1, noise_std=0.1, seed=seed)


@pytest.mark.parametrize("call, match", [
    (lambda: rl.OpenLoop(None), "thrust must be a real number"),
    (lambda: rl.StateFeedback("abc"), "K must be an array of numbers"),
    (lambda: rl.staircase(None), "points must be a sequence"),
    (lambda: rl.simulate(rl.SIRI, flc(), None, 100.0), "reference must be a Reference"),
    (lambda: rl.step_metrics(None), "response must be a Response"),
    (lambda: rl.simulate(None, flc(), 2.0, 100.0), "plant must be a Vehicle"),
    (lambda: rl.Controller(None, LAM), "model must be a Vehicle"),
])
def test_none_and_wrong_types_are_a_type_error_naming_the_parameter(call, match):
    with pytest.raises(TypeError, match=match):
        call()


def test_lqr_message_does_not_blame_the_integral_weight_when_it_is_set():
    with pytest.raises(ValueError) as info:
        rl.lqr(rl.SIRI, LAM, [1e30, 1.0, 1.0], 1e-30)
    assert "Q[2, 2] > 0" not in str(info.value) and "scale Q and R" in str(info.value)
    with pytest.raises(ValueError, match=r"weight the integral state \(Q\[2, 2\] > 0\)"):
        rl.lqr(rl.SIRI, LAM, [1.0, 1.0, 0.0], 1.0)


def test_pole_placement_message_names_the_spread_not_repeated_poles():
    with pytest.raises(ValueError, match=r"poles must have magnitudes in \[1e-08, 10000\] 1/s"):
        rl.pole_placement(rl.SIRI, LAM, [-1e12, -0.2, -0.3])


def test_nan_reference_depth_is_refused_naming_the_depth():
    with pytest.raises(ValueError, match="depth must be a finite number"):
        rl.step(math.nan)
    with pytest.raises(ValueError, match="reference must be a finite number"):
        rl.simulate(rl.SIRI, flc(), math.nan, 100.0)
    with pytest.raises(ValueError, match="points: depth must be a finite number"):
        rl.staircase([(0.0, 1.0), (10.0, math.nan)])


@pytest.mark.parametrize("call", [
    lambda: rl.Vehicle("X", True, 1.0, 1.0, 1.0),
    lambda: rl.step(True),
    lambda: rl.simulate(rl.SIRI, flc(), True, 100.0),
    lambda: rl.lqr(rl.SIRI, LAM, [True, 1.0, 1.0], 1.0),
    lambda: rl.PID(True),
    lambda: rl.pole_placement(rl.SIRI, LAM, [True, -2.0, -3.0]),
])
def test_true_is_never_a_number(call):
    with pytest.raises(TypeError):
        call()


def test_vehicle_name_must_be_a_string():
    with pytest.raises(TypeError, match="name must be a string"):
        rl.Vehicle(None, 100.0, 50.0, 40.0, 0.5)
    with pytest.raises(ValueError, match="name must be a non-empty string"):
        rl.Vehicle("  ", 100.0, 50.0, 40.0, 0.5)


def test_specification_refuses_nan_limits():
    with pytest.raises(ValueError, match="overshoot_max_pct must be a finite number"):
        rl.Specification(overshoot_max_pct=math.nan)


def test_tuning_refuses_bad_scans():
    with pytest.raises(ValueError, match="parameters must hold between 1 and 10 000 values"):
        rl.fastest_feasible(rl.SIRI, LAM, lambda s: None, [])
    with pytest.raises(ValueError, match="depth must be"):
        rl.fastest_feasible(rl.SIRI, LAM, lambda s: None, [1.0], depth=0.0)
    with pytest.raises(TypeError, match="family must return a PID, a StateFeedback or a Controller"):
        rl.fastest_feasible(rl.SIRI, LAM, lambda s: None, [1.0])
    with pytest.raises(TypeError, match="family must be a callable"):
        rl.fastest_feasible(rl.SIRI, LAM, None, [1.0])


@pytest.mark.parametrize("call, error, match", [
    (lambda: rl.paper.printed_design(None, "SIRI"), TypeError, "design must be one of"),
    (lambda: rl.paper.printed_design("PID", 3), TypeError, "vehicle must be a Vehicle or a name"),
    (lambda: rl.paper.noise_std(8.0, None), TypeError, "reading must be one of"),
    (lambda: rl.paper.noise_std(math.nan), ValueError, "max_depth must be a finite number > 0"),
    (lambda: rl.paper.compare_designs([rl.PID(1.0)], LAM), TypeError, "designs must be a mapping"),
    (lambda: rl.paper.closed_loop(rl.SIRI, "0.1", rl.PID(1.0)), TypeError, "lam must be a real number"),
    (lambda: rl.augment(None), TypeError, "sys must be a control.StateSpace"),
    (lambda: rl.bryson_weights(rl.SIRI, 0.0, 1e-4), ValueError, "speed_rate must be a finite number > 0"),
    (lambda: rl.book_designs(rl.SIRI, lam=math.nan), ValueError, "lam must be a finite number"),
    (lambda: rl.get_vehicle(None), TypeError, "vehicle must be a Vehicle or one of the names"),
])
def test_paper_designs_and_lookup_refuse_bad_input(call, error, match):
    with pytest.raises(error, match=match):
        call()
