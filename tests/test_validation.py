"""Bad input gets a clear error naming the parameter and its range, raised before any work; edge cases get the right
answer, checked against an independent one."""

import dataclasses
import math

import control
import numpy as np
import pytest

import rovlib as rl
import rovlib.atlas
import rovlib.digital
import rovlib.frequency
import rovlib.labs.settings
import rovlib.optimal
import rovlib.paper
import rovlib.prose
import rovlib.smc
import rovlib.tuning
import rovlib.twodof
import rovlib.estimation
import rovlib.labs.readout
import rovlib.labs.render
import rovlib.plotting
import rovlib.tables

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


# --- tolerances, grids and types of the simulator --------------------------------------------------------------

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
    with pytest.raises(ValueError, match=r"points must be an integer in \[100, 100000\].*use fewer points"):
        rl.ziegler_nichols(rl.SIRI, LAM, points=10**12)
    for points in ("4001", 1e6, 4001.0):               # a count is an int: a float is refused, even a whole one
        with pytest.raises(TypeError, match="points must be an integer"):
            rl.ziegler_nichols(rl.SIRI, LAM, points=points)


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
    (lambda: rl.bryson_weights(rl.SIRI, 0.0, 1e-4), ValueError,
     r"speed_rate must be a finite number in \[1e-08, 10000\]"),
    (lambda: rl.book_designs(rl.SIRI, lam=math.nan), ValueError, "lam must be a finite number"),
    (lambda: rl.get_vehicle(None), TypeError, "vehicle must be a Vehicle or one of the names"),
])
def test_paper_designs_and_lookup_refuse_bad_input(call, error, match):
    with pytest.raises(error, match=match):
        call()


# --- hangs and huge allocations: one cap on the work of a grid -------------------------------------------------

MOVE = rl.minimum_time(rl.SIRI, 8.0)


@pytest.mark.parametrize("kwargs", [{"dt": 1e-9}, {"t_final": 1e12}])
def test_minimum_time_response_grids_are_capped(kwargs):
    with pytest.raises(ValueError, match=r"t_final / dt: this run needs .* more than the limit of 2,000,000; raise dt"):
        MOVE.response(**kwargs)


def test_sampling_a_move_is_capped_and_refuses_nan():
    with pytest.raises(ValueError, match=r"t: this run needs 1e\+07 time samples"):
        MOVE.sample(np.zeros(10**7))
    with pytest.raises(ValueError, match="t must contain only finite numbers"):
        MOVE.sample([1.0, math.nan])
    with pytest.raises(TypeError, match="t must be an array of"):
        MOVE.acceleration("20")


@pytest.mark.parametrize("vehicle", list(rl.VEHICLES.values()))
def test_vectorised_move_matches_an_integration_of_its_own_thrust(vehicle):
    from scipy.integrate import solve_ivp

    move = rl.minimum_time(vehicle, 8.0)
    ends = [0.0, move.accelerate_time, move.accelerate_time + move.cruise_time, move.duration]
    thrusts = [vehicle.thrust_max, vehicle.drag * move.peak_speed**2, -vehicle.thrust_max]
    state, times, depths, speeds = [0.0, 0.0], [], [], []
    for (start, stop), u in zip(zip(ends[:-1], ends[1:]), thrusts):
        if stop <= start:
            continue
        grid = np.linspace(start, stop, 50)
        arc = solve_ivp(lambda t, y: [y[1], (u - vehicle.drag * y[1] * abs(y[1])) / vehicle.mass], (start, stop),
                        state, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=grid)
        times.append(grid), depths.append(arc.y[0]), speeds.append(arc.y[1])
        state = arc.y[:, -1]
    t = np.concatenate(times)
    z, w, _ = move.sample(t)
    assert np.max(np.abs(z - np.concatenate(depths))) < 1e-8
    assert np.max(np.abs(w - np.concatenate(speeds))) < 1e-9
    scalar = np.array([move.as_reference()(float(s)) for s in t])       # the simulator's scalar path
    assert np.max(np.abs(scalar - z)) < 1e-12


@pytest.mark.parametrize("kwargs, error, match", [
    ({"intervals": 100000}, ValueError, r"intervals must be an integer in \[10, 200\]"),
    ({"substeps": 10**9}, ValueError, r"substeps must be an integer in \[\d+, \d+\]"),
    ({"substeps": 1}, ValueError, r"substeps must be an integer in \[2, 40\].*diverge"),
    ({"intervals": math.nan}, TypeError, "intervals must be an integer"),
    ({"substeps": None, "intervals": None}, TypeError, "intervals must be an integer"),
])
def test_direct_transcription_work_is_bounded(kwargs, error, match):
    with pytest.raises(error, match=match):
        rl.optimal.direct_transcription("SIRI", 8.0, **kwargs)


def test_a_long_transcription_is_refused_not_returned_diverged():
    # 500 m: the fixed RK4 step of the default grid would be 5 s, far above the speed's time constant (0.74 s).
    with pytest.raises(ValueError, match=r"distance: this run needs .* transcribe a shorter move"):
        rl.optimal.direct_transcription("SIRI", 500.0)


def test_a_tiny_transcription_finds_the_double_integrator_time():
    # D = 1 nm: drag is negligible, so T = 2 sqrt(D m / thrust_max), the bang-bang of the double integrator.
    numeric = rl.optimal.direct_transcription("SIRI", 1e-9, intervals=20)
    expected = 2.0 * math.sqrt(1e-9 * rl.SIRI.mass / rl.SIRI.thrust_max)
    assert numeric.success and numeric.duration == pytest.approx(expected, rel=1e-6)


def test_an_unconverged_transcription_raises(monkeypatch):
    from scipy.optimize import OptimizeResult

    def gives_up(fun, x0, **_):
        return OptimizeResult(x=np.asarray(x0, dtype=float), success=False, message="Iteration limit reached")

    monkeypatch.setattr(rl.optimal, "minimize", gives_up)
    with pytest.raises(RuntimeError, match="SLSQP did not converge .*Iteration limit reached"):
        rl.optimal.direct_transcription("SIRI", 8.0, intervals=10)


def test_atlas_run_length_is_capped():
    with pytest.raises(ValueError, match=r"t_final: this run needs 1e\+07 time samples"):
        rl.atlas.robustness_atlases({"FLC": flc()}, [1.0], [1.0], t_final=1e6)


def test_frequency_grid_size_is_capped_and_typed():
    L = rl.frequency.loop_transfer(flc())
    with pytest.raises(ValueError, match=r"points: this run needs 1e\+09 time samples"):
        rl.frequency.frequency_grid(L, 10**9)
    with pytest.raises(TypeError, match="points must be an integer"):
        rl.frequency.frequency_grid(L, "20")
    with pytest.raises(TypeError, match="loop must be a SISO control.TransferFunction"):
        rl.frequency.frequency_grid(None)


def test_a_huge_format_width_is_refused():
    with pytest.raises(ValueError, match="spec must ask for a width and a precision of at most 100"):
        rl.prose.format_value(1.0, "2000000000.2f")
    assert rl.prose.format_value(1.0, ">8.2f") == "    1.00"


# --- silent wrong answers ----------------------------------------------------------------------------------------

def _dense_peaks(L):
    S, T = rl.frequency.sensitivity_functions(L)
    w = np.logspace(-9, 9, 200001)
    return float(np.abs(S(1j * w)).max()), w, np.abs(T(1j * w))


def test_margins_find_a_crossover_far_above_the_poles_and_zeros():
    # k_speed = 1005 N s/m on 123 kg: the crossover is at 8.15 rad/s, the loop's only nonzero corner at 5e-5 rad/s.
    L = rl.frequency.loop_transfer(rl.Controller(rl.SIRI, 0.02, rl.PID(0.0, 0.0, 1000.0)))
    m = rl.frequency.margins(L)
    law = rl.Controller(rl.SIRI, 0.02, rl.PID(0.0, 0.0, 1000.0)).law
    assert m.gain_crossover == pytest.approx(law.k_speed / rl.SIRI.mass, rel=1e-6)
    dense, w, t_mag = _dense_peaks(L)
    assert 1.0 <= m.sensitivity_peak and m.sensitivity_peak >= dense * (1 - 1e-12)
    first_below = w[np.argmax(t_mag < 1 / math.sqrt(2))]
    assert math.isfinite(m.bandwidth) and m.bandwidth == pytest.approx(first_below, rel=1e-3)
    assert m.bandwidth == pytest.approx(control.bandwidth(control.feedback(L, 1), dbdrop=20 * math.log10(0.5**0.5)),
                                        rel=1e-6)


def test_margins_of_random_loops_against_python_control_and_a_dense_grid():
    rng = np.random.default_rng(7)
    checked = 0
    while checked < 25:
        vehicle = rl.Vehicle("v", 10 ** rng.uniform(0, 3), 10.0, 100.0, 1.0)
        gains = 10 ** rng.uniform(-3, 3, 3) * (rng.random(3) < 0.8)
        L = rl.frequency.loop_transfer(rl.Controller(vehicle, 10 ** rng.uniform(-2, 0.5), rl.PID(*gains)))
        try:
            m = rl.frequency.margins(L)
        except ValueError:                     # an unstable closed loop has no margins
            continue
        checked += 1
        dense, _, _ = _dense_peaks(L)
        _, _, sm, _, _, _ = control.stability_margins(L, returnall=True)
        oracle = max(1.0 / np.min(sm), 1.0) if len(sm) else 1.0   # no stationary point: sup |S| = |S(j inf)| = 1
        assert m.sensitivity_peak >= 1.0
        assert m.sensitivity_peak == pytest.approx(oracle, rel=1e-8)
        assert m.sensitivity_peak >= dense * (1 - 1e-12)
        T = control.feedback(L, 1)
        assert math.isfinite(m.bandwidth)
        assert m.bandwidth == pytest.approx(control.bandwidth(T, dbdrop=20 * math.log10(0.5**0.5)), rel=1e-6)


def _mp_minimum_time(vehicle, distance):
    """The single-model bang-bang duration at 40 digits: cosh(2y) = exp(2 c D / m), T = (y + atan(tanh y)) / k."""
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 40
    m, c, u, D = (mpmath.mpf(x) for x in (vehicle.mass, vehicle.drag, vehicle.thrust_max, distance))
    y = mpmath.acosh(mpmath.e ** (2 * c * D / m)) / 2
    return float((y + mpmath.atan(mpmath.tanh(y))) / (c * mpmath.sqrt(u / c) / m))


@pytest.mark.parametrize("vehicle, distance", [
    (rl.Vehicle("light", 1000.0, 1e-9, 10.0, 100.0), 0.01),   # c D / m = 1e-14
    (rl.Vehicle("light", 1000.0, 1e-9, 10.0, 100.0), 10.0),   # c D / m = 1e-11
    (rl.SIRI, 1e-9),
    (rl.SIRI, 1e-5),
])
def test_minimum_time_of_short_moves_is_accurate(vehicle, distance):
    move = rl.minimum_time(vehicle, distance)
    assert move.kind == "bang-bang"
    assert move.duration == pytest.approx(_mp_minimum_time(vehicle, distance), rel=1e-12)
    assert move.duration == pytest.approx(2 * math.sqrt(distance * vehicle.mass / vehicle.thrust_max), rel=1e-5)


def test_a_speed_filter_refuses_another_sample_time():
    speed_filter = rl.digital.speed_filter(rl.SIRI, 0.05, 0.01)
    assert speed_filter.check_sample_time(0.05) == 0.05
    with pytest.raises(ValueError, match=r"sample_time: the speed filter was designed for a sample time of 0.05 s"):
        speed_filter.check_sample_time(0.1)


@pytest.mark.parametrize("field", ["constant", "c_hat", "m_hat", "k_error", "k_speed", "k_integral", "k_antiwindup"])
def test_law_coefficients_refuse_nan(field):
    with pytest.raises(ValueError, match=rf"{field} must be a finite number"):
        rl.LawCoefficients(**{field: math.nan})
    with pytest.raises(TypeError, match=rf"{field} must be a real number"):
        rl.LawCoefficients(**{field: True})


@pytest.mark.parametrize("lab", ["flc", "pid", "pole_placement", "lqr", "two_dof"])
@pytest.mark.parametrize("step", [math.nan, math.inf, 0.0])
def test_lab_designs_refuse_a_nan_infinite_or_zero_step(lab, step):
    settings = rl.labs.settings.LABS[lab]
    with pytest.raises(ValueError, match="step must be a finite depth change"):
        settings.design(**{**settings.defaults(), "step": step})


def test_margin_scan_validates_before_work_even_on_an_empty_grid():
    with pytest.raises(ValueError, match="lam must be"):
        rl.margin_scan("SIRI", thrust_margins=[], speed_margins=[0.1], lam=-1.0)
    with pytest.raises(ValueError, match="thrust_margins must hold at least one margin"):
        rl.margin_scan("SIRI", thrust_margins=[], speed_margins=[0.1])
    with pytest.raises(ValueError, match=r"speed_margins\[1\] must be a finite number in \[0, 1\)"):
        rl.margin_scan("SIRI", thrust_margins=[0.1], speed_margins=[0.1, 1.5])


@pytest.mark.parametrize("call, match", [
    (lambda: rl.critically_damped_settling_time(1e-320), r"lam must be a finite number in \[1e-06, 100\]"),
    (lambda: rl.Vehicle("X", 1e300, 1.0, 1.0, 1.0), r"mass must be a finite number in \[1e-06, 1e\+09\] \[kg\]"),
    (lambda: rl.Vehicle("X", 100.0, 1e-320, 1.0, 1.0), r"drag must be a finite number in \[1e-12, 1e\+09\]"),
    (lambda: rl.Vehicle("X", 100.0, 1.0, 1e300, 1.0), r"thrust_max must be a finite number in"),
    (lambda: rl.mismatched_plant("SIRI", 1e300, 1.0), r"mass_factor must be a finite number in \[0.001, 1000\]"),
    (lambda: rl.ziegler_nichols(rl.SIRI, 1e-320), r"lam must be a finite number in \[1e-06, 100\]"),
    (lambda: rl.flc_step_limits(rl.SIRI, 1e-320), r"lam must be a finite number in \[1e-06, 100\]"),
])
def test_extremes_that_overflowed_to_inf_are_refused(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_critically_damped_settling_time_against_its_closed_form():
    lam = 1e-6                                     # the smallest gain: the answer is finite and scales as 1 / lam
    t = rl.critically_damped_settling_time(lam)
    x = lam * t
    assert (1 + x) * math.exp(-x) == pytest.approx(0.02, rel=1e-10) and math.isfinite(t)


# --- errors that name the parameter ------------------------------------------------------------------------------

@pytest.mark.parametrize("call, error, match", [
    (lambda: rl.mismatched_plants("SIRI", 1.2), TypeError, "mass_factors must be a sequence of real numbers"),
    (lambda: rl.mismatched_plants("SIRI", (1.0,), [math.nan]), ValueError, r"drag_factors\[0\] must be a finite"),
    (lambda: rl.twodof.shaped_move("SIRI", 8.0, 0.1, 0.1, plants=[]), ValueError, "plants must hold at least one"),
    (lambda: rl.twodof.shaped_move("SIRI", 8.0, 0.1, 0.1, plants=1.0), TypeError, "plants must be a sequence"),
    (lambda: rl.frequency.margins(rl.frequency.loop_transfer(flc()), []), ValueError,
     "omega must hold at least two frequencies"),
    (lambda: rl.frequency.margins(rl.frequency.loop_transfer(flc()), 3.0), ValueError,
     "omega must hold at least two frequencies"),
    (lambda: rl.frequency.loop_transfer(None), TypeError, "controller must be a Controller"),
    (lambda: rl.frequency.noise_to_thrust("SIRI"), TypeError, "controller must be a Controller"),
    (lambda: rl.atlas.robustness_atlases([flc()], [1.0], [1.0]), TypeError, "designs must be a mapping"),
    (lambda: rl.atlas.robustness_atlases({"FLC": rl.PID(1.0)}, [1.0], [1.0]), TypeError,
     r"designs\['FLC'\] must be a Controller"),
    (lambda: rl.atlas.robustness_atlases({"FLC": flc()}, [1.0], [1.0], depth="20"), TypeError,
     "depth must be a real number"),
    (lambda: rl.twodof.two_dof_controller("SIRI", lam=1e300), ValueError, "lam must be a finite number in"),
    (lambda: rl.bryson_weights(rl.SIRI, 1e-200, 1e-4), ValueError, r"speed_rate must be a finite number in \[1e-08"),
    (lambda: rl.digital.speed_filter(rl.SIRI, 1e-300, 0.01), ValueError,
     r"sample_time must be a finite number in \[1e-06, 10000\]"),
    (lambda: rl.digital.speed_filter(rl.SIRI, 0.1, 1e-12, 10.0), ValueError, "tracking index"),
    (lambda: rl.digital.speed_filter(None, 0.1, 0.01), TypeError, "model must be a Vehicle"),
    (lambda: rl.digital.sampled_loop(flc(), 3.0, sample_time=0.1), TypeError, "plant must be a Vehicle"),
    (lambda: rl.digital.deadband_describing_function(True, 1.0), TypeError, "amplitude must be an array"),
    (lambda: rl.minimum_time("SIRI", 8.0, brake_model="xyz"), ValueError, "brake_model must be one of"),
    (lambda: rl.smc.SlidingMode(rl.SIRI, 0.5, 0.4, 0.05, mass_range=(True, 2)), TypeError,
     r"mass_range\[0\] must be a real number"),
    (lambda: rl.smc.SlidingMode(rl.SIRI, 0.5, 0.4, 0.05, mass_range=1.2), TypeError,
     "mass_range must be a sequence of real numbers"),
    (lambda: rl.smc.SlidingMode("ROV", 0.5, 0.4, 0.05), ValueError, "model must be one of"),
    (lambda: rl.smc.sliding_mode(rl.SIRI, eta=None), TypeError, "eta must be a real number"),
    (lambda: rl.smc.sliding_mode(rl.SIRI, disturbance_max=math.nan), ValueError, "disturbance_max must be"),
    (lambda: rl.tuning.lqr_family(rl.SIRI, math.nan, 0.4), ValueError, "lam must be"),
    (lambda: rl.labs.settings.weight_stops(0, 10**9, zero=True), ValueError, r"high_exponent must be an integer"),
    (lambda: rl.labs.settings.pair_poles(0.5, 1e300, 2.0), ValueError, r"zeta must be a finite number in"),
    (lambda: rl.labs.settings.run_length(None, 8.0), TypeError, "controller must be a Controller"),
    (lambda: rl.labs.settings.ziegler_nichols_pid([], 0.1), TypeError, "vehicle must be a Vehicle"),
    (lambda: rl.labs.settings.LQR_LAB.design(**{**rl.labs.settings.LQR_LAB.defaults(), "q_depth": -1.0}),
     ValueError, "q_depth must be a finite number >= 0"),
    (lambda: rl.labs.settings.TWO_DOF_LAB.design(**{**rl.labs.settings.TWO_DOF_LAB.defaults(), "robust": 1.0}),
     TypeError, "robust must be True or False"),
    (lambda: rl.atlas.plot_atlas([object()]), TypeError, r"atlases\[0\] must be an Atlas"),
])
def test_errors_name_the_parameter_the_caller_passed(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_a_fast_two_dof_design_chooses_its_own_output_grid():
    # lam = 6 1/s asks for a grid finer than simulate's default 0.05 s; the design picks it instead of failing.
    design = rl.twodof.two_dof_design("SIRI", 8.0, thrust_margin=0.1, speed_margin=0.1, lam=6.0)
    check = rl.step_metrics(rl.simulate(rl.SIRI, design.controller, design.reference, design.t_final, dt=0.01))
    assert design.metrics[0].settling_time == pytest.approx(check.settling_time, abs=0.05)
    assert design.metrics[0].peak_speed == pytest.approx(check.peak_speed, rel=1e-3)


# --- the cases of a new user's tries: refused at once, naming the parameter --------------------------------------

def _refused_at_once(call, error, match, bound=1.0):
    import time

    start = time.perf_counter()
    with pytest.raises(error, match=match):
        call()
    assert time.perf_counter() - start < bound, "refused only after work"


@pytest.mark.parametrize("call, error, match", [
    (lambda: rl.margin_scan("SIRI", thrust_margins=np.linspace(0, 0.5, 3000), speed_margins=np.linspace(0, 0.5, 3000)),
     ValueError, r"thrust_margins, speed_margins: a grid of 3000 x 3000 .* limit of 400 runs"),
    (lambda: rl.margin_scan("SIRI", thrust_margins=np.linspace(0, 0.5, 30), speed_margins=[0.1, 0.2], robust=True),
     ValueError, r"checked on 9 plant\(s\) each, needs more than the limit of 400 runs"),
    (lambda: rl.atlas.robustness_atlases({"FLC": flc()}, np.linspace(0.5, 2, 2000), np.linspace(0.5, 2, 2000)),
     ValueError, r"mass_ratios, drag_ratios: a grid of 2000 x 2000 ratios is more than the limit of 10,000"),
    (lambda: rl.staircase([(float(i), 1.0) for i in range(10**6)]), ValueError, r"points must be .* at most 10,000"),
    (lambda: rl.Staircase(tuple(range(20000)), (1.0,) * 20000), ValueError, "times must hold between 1 and 10,000"),
    (lambda: rl.ziegler_nichols(rl.SIRI, LAM, points=1e6), TypeError, r"points must be an integer; got 1000000.0"),
    (lambda: rl.ziegler_nichols(rl.SIRI, LAM, points=10**6), ValueError, r"points must be an integer in \[100, 100000\]"),
    (lambda: rl.simulate_batch([rl.SIRI], [flc()], 8.0, 1e6, dt=1e-3), ValueError,
     "t_final / dt: this run needs 1e\\+09 time samples, more than the limit of 20,000"),
    (lambda: rl.simulate_batch([rl.SIRI] * 10000, [flc()] * 10000, 8.0, 1900.0,
                                     output_dt=1900.0), ValueError,
     r"plants, controllers, t_final / dt: 10000 runs of 19,000 RK4 steps are more than the limit of 100,000,000"),
    (lambda: rl.fastest_design("SIRI", 5000.0), ValueError, "distance must be at most MAX_SEARCH_DISTANCE = 200 m"),
])
def test_unbounded_work_is_refused_at_once(call, error, match):
    _refused_at_once(call, error, match)


def test_silent_wrong_answers_are_refused():
    response = rl.simulate(rl.SIRI, flc(), 8.0, 300.0)
    metrics = rl.step_metrics(response)
    with pytest.raises(ValueError, match="times must be a finite number >= 0"):
        rl.Staircase((math.nan,), (1.0,))
    with pytest.raises(ValueError, match=r"depths must be a finite number in \[-100000, 100000\]"):
        rl.Staircase((0.0,), (math.inf,))
    with pytest.raises(ValueError, match="settling_time must be a finite number >= 0"):
        dataclasses.replace(metrics, settling_time=-5.0)
    with pytest.raises(ValueError, match=r"target: the step size .* must be of size \[1e-09, 100000\]"):
        rl.step_metrics(response, target=1e-300)
    with pytest.raises(ValueError, match=r"hold must be a finite number in \[0, 300\) \[s\]"):
        rl.step_metrics(response, hold=1e300)
    with pytest.raises(ValueError, match=r"fraction must be a finite number in \(0, 2\]"):
        rl.metrics.reach_time(response, fraction=1e300)
    for law in (flc(), flc().law, rl.OpenLoop(1.0), rl.smc.sliding_mode(rl.SIRI)):
        with pytest.raises(ValueError, match="z must contain only finite numbers"):
            law.thrust_command(math.nan, 0.0, 0.0, 1.0)
        with pytest.raises(ValueError, match="r_ddot must contain only finite numbers"):
            law.thrust_command(np.zeros(3), 0.0, 0.0, 1.0, 0.0, [0.0, math.inf, 0.0])
    # The checked and the simulators' unchecked command are one law: equal on finite arguments.
    law = rl.Controller(rl.SIRI, LAM, rl.PID(2.0, 0.1, 30.0)).law
    args = (1.5, -0.2, 3.0, 2.0, 0.1, 0.01)
    expected = (law.c_hat * -0.2 * 0.2 + law.m_hat * 0.01 + law.k_error * 0.5 + law.k_speed * 0.3
                + law.k_integral * 3.0)
    assert law.thrust_command(*args) == pytest.approx(expected, rel=1e-14)
    assert law._thrust_command(*args) == law.thrust_command(*args)


@pytest.mark.parametrize("call, error, match", [
    (lambda: rl.simulate(rl.SIRI, flc(), 1e300, 300.0), ValueError, r"reference must be a finite number in"),
    (lambda: rl.step(1e300), ValueError, r"depth must be a finite number in \[-100000, 100000\] \[m\]"),
    (lambda: rl.smc.simulate_smc(None, rl.smc.sliding_mode(rl.SIRI), 2.0, 60.0), TypeError, "vehicle must be"),
    (lambda: rl.labs.settings.book_design("SIRI", "nonsense"), ValueError, "name must be one of"),
    (lambda: rl.digital.sampled_loop_with_lag(flc(), 0, sample_time=0.1, lag=0.1), TypeError, "plant must be"),
    (lambda: rl.digital.largest_sample_time_with_lag(flc(), lag=3000.0), ValueError, "controller, lag: the loop"),
    (lambda: rl.optimal.settling_bound("SIRI", 8.0, overshoot=3e16), ValueError, r"overshoot must be .* \[0, 1\]"),
    (lambda: rl.estimation.speed_filter(rl.SIRI, 0.1, 0.01, 28652.0), ValueError, "acceleration_std must be"),
    (lambda: rl.tables.fmt(1.0, "v"), ValueError, "spec must be a format specification"),
    (lambda: rl.tables.metrics_table(None), TypeError, "metrics must be a mapping"),
    (lambda: rl.plotting.plot_response(None), TypeError, "response must be a Response"),
    (lambda: rl.plotting.plot_metric_sweep([0.1], [], xlabel="x"), ValueError, "metrics must be a non-empty"),
    (lambda: rl.labs.readout.specification_limits(None, rl.SIRI), TypeError, "specification must be"),
    (lambda: rl.labs.render.encode_png(np.zeros((2, 2))), ValueError, r"rgba must be an array of shape"),
])
def test_errors_from_deep_inside_are_raised_at_the_boundary(call, error, match):
    _refused_at_once(call, error, match, bound=5.0)


def test_a_diverging_candidate_is_infeasible_not_an_error():
    # A derivative gain of 1e16 N s/m: the loop is far too stiff for the integrator, so that candidate fails alone.
    tuning = rl.fastest_feasible(rl.SIRI, LAM, lambda kd: rl.PID(0.0, 0.0, kd), [0.0, 1e16], depth=2.0,
                                 t_final=100.0)
    good, bad = tuning.candidates
    assert good.feasible and tuning.best is good
    assert bad.metrics is None and "integration failed" in bad.error and not bad.feasible
