"""Sliding mode control: reaching condition (sympy and sampled plants), an independent solve_ivp loop, analytics."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib.smc import SlidingMode, simulate_smc, sliding_derivation, sliding_mode


def test_reaching_margin_is_a_sum_of_nonnegative_terms():
    d = sliding_derivation()
    S = d.symbols
    w, a, dc, dct, dm, dmt, D, dist, eta = (S[k] for k in ("w", "a", "Delta_c", "delta_c", "Delta_m", "delta_m",
                                                          "D", "d", "eta"))
    terms = ((dc * w**2 + dct * w * sp.Abs(w)) + (dm * sp.Abs(a) + dmt * a) + (D + dist)
             + eta * (S["m_max"] - S["mhat"] - dmt))
    assert sp.simplify(d.margin - terms) == 0
    rng = np.random.default_rng(1)
    f = sp.lambdify(list(S.values()), d.margin)
    for _ in range(200):
        values = dict(w=rng.normal(0, 1), a=rng.normal(0, 1), s=1.0, phi=0.1, mhat=100.0, chat=70.0,
                      Delta_m=20.0, Delta_c=20.0, D=3.0, eta=0.05, m_max=120.0)
        values.update(delta_m=rng.uniform(-20, 20), delta_c=rng.uniform(-20, 20), d=rng.uniform(-3, 3))
        assert f(*[values[k] for k in S]) >= -1e-12


def written_out(plant, smc, depth, force):
    """The closed loop from the module's formulas, independently of SlidingMode.command."""
    lam, vc, phi, ki = smc.lam, smc.cruise_speed, smc.boundary_layer, smc.k_integral
    m_hat = smc.model.mass * sum(smc.mass_range) / 2
    c_hat = smc.model.drag * sum(smc.drag_range) / 2
    dm = smc.model.mass * (smc.mass_range[1] - smc.mass_range[0]) / 2
    dc = smc.model.drag * (smc.drag_range[1] - smc.drag_range[0]) / 2

    def rhs(t, y):
        z, w, sigma = y
        e = depth - z
        v = lam * e + ki * sigma
        inside = abs(v) < vc
        a = ki * e - lam * w if inside else 0.0
        s = w - (v if inside else math.copysign(vc, v))
        K = dc * w * w + dm * abs(a) + smc.disturbance_max + smc.eta * smc.model.mass * smc.mass_range[1]
        u = c_hat * w * abs(w) + m_hat * a - K * np.clip(s / phi, -1, 1)
        u = np.clip(u, -plant.thrust_max, plant.thrust_max)
        return [w, (u - plant.drag * w * abs(w) - force) / plant.mass, e if inside else 0.0]
    return rhs


@pytest.mark.parametrize("name", ["SIRI", "RRC", "NEROV"])
def test_continuous_simulation_matches_tight_solve_ivp(name):
    vehicle = rl.get_vehicle(name)
    smc = sliding_mode(vehicle)
    plant = rl.Vehicle("plant", 1.15 * vehicle.mass, 0.75 * vehicle.drag, vehicle.thrust_max, vehicle.speed_max)
    force = 0.2 * rl.KGF
    response = simulate_smc(plant, smc, 8.0, 120.0, disturbance=force, dt=0.25)
    sol = solve_ivp(written_out(plant, smc, 8.0, force), (0, 120.0), [0, 0, 0], method="DOP853", rtol=1e-11,
                    atol=1e-11, t_eval=response.t, max_step=0.01)
    assert np.max(np.abs(sol.y[0] - response.z)) < 1e-5


@pytest.mark.parametrize("mass, drag, force", [(0.8, 0.7, 0.3), (1.2, 1.3, -0.3), (1.2, 0.7, 0.3), (1.0, 1.0, 0.0)])
def test_admissible_plants_stay_in_the_layer_and_under_the_speed_limit(mass, drag, force):
    vehicle = rl.SIRI
    smc = sliding_mode(vehicle)
    plant = rl.Vehicle("plant", mass * vehicle.mass, drag * vehicle.drag, vehicle.thrust_max, vehicle.speed_max)
    run = simulate_smc(plant, smc, 8.0, 150.0, disturbance=force * rl.KGF, dt=0.02)
    s = np.array([smc.command(z, w, sig, 8.0)[1] for z, w, sig in zip(run.z, run.w, run.integral)])
    entered = np.flatnonzero(np.abs(s) <= smc.boundary_layer)[0]
    assert np.all(np.abs(s[entered:]) <= smc.boundary_layer * (1 + 1e-6))
    assert np.max(np.abs(run.w)) <= smc.cruise_speed + smc.boundary_layer
    assert np.max(np.abs(run.u_cmd)) < vehicle.thrust_max


def test_on_the_surface_the_error_decays_at_lam():
    smc = SlidingMode(rl.SIRI, lam=0.3, cruise_speed=0.4, boundary_layer=0.02)
    run = simulate_smc(rl.SIRI, smc, 8.0, 80.0, dt=0.1)
    e = 8.0 - run.z
    window = (e < 0.5 * smc.knee) & (e > 1e-3)
    slope = np.polyfit(run.t[window], np.log(e[window]), 1)[0]
    assert slope == pytest.approx(-smc.lam, rel=1e-3)


def test_sampled_converges_to_continuous():
    smc = sliding_mode(rl.RRC)
    continuous = simulate_smc(rl.RRC, smc, 8.0, 100.0, dt=0.1)
    sampled = simulate_smc(rl.RRC, smc, 8.0, 100.0, sample_time=0.005)
    assert np.max(np.abs(sampled.z[::20] - continuous.z)) < 2e-3


def test_noise_is_seeded_and_measured_depth_carries_it():
    smc = sliding_mode(rl.SIRI)
    a = simulate_smc(rl.SIRI, smc, 8.0, 20.0, sample_time=0.1, noise_std=0.01, seed=3)
    b = simulate_smc(rl.SIRI, smc, 8.0, 20.0, sample_time=0.1, noise_std=0.01, seed=3)
    np.testing.assert_array_equal(a.z, b.z)
    assert np.std(a.z_measured - a.z) == pytest.approx(0.01, rel=0.2)


def test_integral_removes_a_constant_disturbance():
    smc = sliding_mode(rl.SIRI)
    plain = SlidingMode(rl.SIRI, smc.lam, smc.cruise_speed, smc.boundary_layer, smc.mass_range, smc.drag_range,
                        smc.disturbance_max, smc.eta, 0.0)
    force = 0.3 * rl.KGF
    with_integral = simulate_smc(rl.SIRI, smc, 8.0, 400.0, disturbance=force, dt=0.25)
    without = simulate_smc(rl.SIRI, plain, 8.0, 400.0, disturbance=force, dt=0.25)
    assert abs(8.0 - with_integral.z[-1]) < 1e-3
    # Without it the layer leaves e = phi d / (K lam), K = D + eta m_max at rest.
    gain = plain.disturbance_max + plain.eta * plain.mass_max
    assert 8.0 - without.z[-1] == pytest.approx(plain.boundary_layer * force / (gain * plain.lam), rel=1e-3)


def test_rejects_bad_input():
    with pytest.raises(ValueError, match="lam"):
        SlidingMode(rl.SIRI, lam=0.0, cruise_speed=0.4, boundary_layer=0.02)
    with pytest.raises(ValueError, match="mass_range"):
        SlidingMode(rl.SIRI, lam=0.5, cruise_speed=0.4, boundary_layer=0.02, mass_range=(1.2, 1.4))
    with pytest.raises(ValueError, match="boundary_layer"):
        sliding_mode(rl.RRC, boundary_layer=0.5)
    with pytest.raises(TypeError, match="SlidingMode"):
        simulate_smc(rl.SIRI, rl.Controller(rl.SIRI, 0.1), 8.0, 10.0)
    with pytest.raises(ValueError, match="noise_std"):
        simulate_smc(rl.SIRI, sliding_mode(rl.SIRI), 8.0, 10.0, noise_std=0.01)


def test_validation_is_the_drivers():
    controller = sliding_mode(rl.SIRI)
    with pytest.raises(TypeError, match="seed"):  # checked with zero noise too
        simulate_smc(rl.SIRI, controller, 8.0, 20.0, sample_time=0.1, seed="7")
    with pytest.raises(TypeError, match="reference"):
        simulate_smc(rl.SIRI, controller, True, 20.0)
    with pytest.raises(ValueError, match="reference"):  # no feedforward of r' and r''
        simulate_smc(rl.SIRI, controller, rl.minimum_time(rl.SIRI, 8.0).as_reference(), 60.0)
    for kwargs, name in (({"t_final": 1e12}, "dt"), ({"t_final": 100.0, "dt": 1e-9}, "dt"),
                         ({"t_final": 100.0, "sample_time": 1e-7}, "sample_time")):
        with pytest.raises(ValueError, match=name):
            simulate_smc(rl.SIRI, controller, 8.0, **kwargs)


def test_the_law_runs_through_a_lagging_thruster_in_the_one_driver():
    # The SMC is a law like the others: rl.simulate takes it with any part. Oracle: the written-out loop with the
    # thrust as a fourth state, lag u' = clip(u_cmd) - u.
    vehicle, lag = rl.SIRI, 0.3
    smc = sliding_mode(vehicle)
    closed = written_out(vehicle, smc, 8.0, 0.0)

    def rhs(t, y):
        z, w, sigma, u = y
        # The written-out law's clipped thrust, recovered from its acceleration at the same state.
        u_target = closed(t, [z, w, sigma])[1] * vehicle.mass + vehicle.drag * w * abs(w)
        return [w, (u - vehicle.drag * w * abs(w)) / vehicle.mass, closed(t, [z, w, sigma])[2], (u_target - u) / lag]

    run = rl.simulate(vehicle, smc, 8.0, 60.0, dt=0.1, actuator=rl.Thruster(lag=lag), rtol=1e-9, atol=1e-9)
    sol = solve_ivp(rhs, (0, 60.0), [0, 0, 0, 0], method="DOP853", rtol=1e-11, atol=1e-11, t_eval=run.t,
                    max_step=0.01)
    assert np.max(np.abs(sol.y[0] - run.z)) < 1e-5
