"""Chapter 12's MPC lab against independent oracles: `rl.simulate` of `rl.mpc_design` built here with the same
settings, the plan's constraints checked by direct arithmetic on its accelerations, and the thrust the closed loop
applied at the plan's sample."""

import dataclasses
import time

import numpy as np
import pytest

import rovlib as rl
from rovlib import labs
from rovlib.labs import mpc as mpc_lab
from rovlib.labs import settings, web
from rovlib.mpc import prediction_matrices


def _oracle(values):
    """The lab's run, built here from rovlib's public functions."""
    vehicle = rl.get_vehicle(values["vehicle"])
    T = values["sample_time"]
    design = rl.mpc_design(vehicle, 8.0, robust=values["robust"], sample_time=T,
                           horizon=round(values["horizon"] / T))
    design = dataclasses.replace(design, effort_weight=values["effort_weight"])
    plant = rl.mismatched_plant(vehicle, values["mass_factor"], values["drag_factor"])
    t_final = 10.0 * np.ceil((1.5 * rl.minimum_time(vehicle, 8.0).duration + 20.0) / 10.0)
    return design, rl.simulate(plant, design, rl.step(8.0), t_final, noise_std=values["noise_std"],
                               seed=1 if values["noise_std"] else None)


@pytest.mark.parametrize("changes", [{}, {"robust": True, "mass_factor": 0.8, "drag_factor": 0.7},
                                     {"noise_std": 0.01, "sample_time": 0.75, "horizon": 30.0},
                                     {"effort_weight": 1.0, "vehicle": "NEROV", "horizon": 28.5}])
def test_the_lab_run_is_rl_simulate_of_rl_mpc_design(changes):
    values = {**mpc_lab.MPC_LAB.defaults(), **changes}
    design = mpc_lab.MPC_LAB.design(**values)
    run = settings.simulate_runs(design)[0]
    oracle_design, oracle = _oracle(values)
    assert design.controller == oracle_design
    np.testing.assert_array_equal(run.z, oracle.z)
    np.testing.assert_array_equal(run.u, oracle.u)


def test_the_plan_meets_its_constraints_by_direct_arithmetic():
    for robust in (False, True):
        values = {**mpc_lab.MPC_LAB.defaults(), "robust": robust, "plan_time": 6.0}
        design = mpc_lab.MPC_LAB.design(**values)
        run = settings.simulate_runs(design)[0]
        plan = mpc_lab.plan_at(design, run)
        c, v = design.controller, rl.SIRI
        T, N = c.sample_time, c.horizon
        # the states by the recursion of the sampled double integrator, from the plan's accelerations
        z, w = [plan.z[0]], [plan.w[0]]
        for a in plan.v:
            z.append(z[-1] + T * w[-1] + T * T * a / 2)
            w.append(w[-1] + T * a)
        np.testing.assert_allclose(plan.z, z, atol=1e-9)
        np.testing.assert_allclose(plan.w, w, atol=1e-12)
        i = int(np.argmin(np.abs(run.t - 6.0)))
        trim = c.k_integral * run.integral[i]
        mid = np.array(w[:-1]) + T * plan.v / 2
        thrust = v.mass * plan.v + v.drag * mid * np.abs(mid) + trim
        np.testing.assert_allclose(plan.u, thrust, rtol=1e-12, atol=1e-9)
        # the thrust of each hold, m v + c w_mid|w_mid| + d_hat, within its (tightened) limit: the constraint on
        # the drag linearized along the plan's speeds holds it to rounding
        assert np.all(np.abs(thrust) <= c.thrust_limits * (1 + 1e-6))
        assert np.max(np.abs(w[1:])) <= v.speed_max * (1 + 1e-9)
        assert np.max(z) <= 8.0 + c.overshoot_allowance + 1e-9
        if not robust:  # the hard terminal constraint
            assert abs(z[-1] - 8.0) < 1e-6 and abs(w[-1]) < 1e-6
        assert plan.t[0] == pytest.approx(6.0) and len(plan.v) == N


def test_the_plans_first_hold_is_the_thrust_the_loop_applied():
    # the response's thrust at a sample is the thrust held from it on
    for t in (0.5, 1.0, 14.0):
        design = mpc_lab.MPC_LAB.design(**{**mpc_lab.MPC_LAB.defaults(), "plan_time": t})
        run = settings.simulate_runs(design)[0]
        plan = mpc_lab.plan_at(design, run)
        (at,), = np.nonzero(np.isclose(run.t, t, rtol=0, atol=1e-12))
        assert plan.u[0] == pytest.approx(float(run.u[at]), rel=1e-9)


def test_the_plan_cost_is_the_cost_by_its_definition():
    c = rl.mpc_design(rl.SIRI)
    plan = rl.mpc.predicted_plan(c, 1.0, 0.3, 8.0)
    expected = sum((z - 8.0) ** 2 for z in plan.z[1:]) * c.depth_weight + c.effort_weight * sum(plan.v ** 2)
    assert plan.cost == pytest.approx(expected, rel=1e-12)


def test_an_infeasible_setting_shows_a_message_and_no_exception():
    lab = labs.mpc_lab("RRC")
    before = lab.image.value
    lab.controls["sample_time"].value = 0.25   # 219 holds over 360 samples: refused
    assert lab.metrics is None and "Infeasible setting" in lab.message and "holds" in lab.message
    assert lab.image.value == before
    assert "Infeasible" in lab.readout.value


def test_the_lab_draws_previous_pinned_and_widens_its_axes():
    lab = labs.mpc_lab()
    assert lab.passed and lab.plan is not None
    limits = lab.limits
    lab.pin_button.value = True
    pinned = lab.pinned
    lab.controls["mass_factor"].value = 0.8
    assert lab.previous is not None and lab.pinned is pinned
    assert all(new[0] <= old[0] and new[1] >= old[1] for old, new in zip(limits[2:], lab.limits[2:]))
    text = lab.view()
    assert "the previous run" in text and "the pinned run" in text and "Three plots" in text
    assert not lab.passed and "does not meet" in lab.readout.value and "peak speed" in lab.readout.value


def test_a_redraw_stays_near_a_second_at_the_lab_defaults():
    lab = labs.mpc_lab("RRC")
    start = time.perf_counter()
    lab.controls["robust"].value = True
    # generous for a loaded, shared machine; MAX_WORK is sized for about a second
    assert time.perf_counter() - start < 5.0


def test_the_lab_is_registered_for_the_kernel_and_the_static_book():
    assert settings.LABS["mpc"] is mpc_lab.MPC_LAB
    entry = web.config()["labs"]["mpc"]
    assert entry["design"] == "mpc" and entry["mpc"]["step"] == mpc_lab.MPC_STEP
    assert "mpc" in web.NOISY_LABS
    # the served designs are rovlib's: the robust one's reserve is braking_margin's, on every vehicle
    for name, vehicle in rl.VEHICLES.items():
        assert entry["mpc"]["designs"][name]["robust"]["thrust_margin"] == rl.mpc.braking_margin(vehicle)
        assert entry["mpc"]["run_length"][name] == mpc_lab.run_length(vehicle)
    names = [p.name for p in mpc_lab.MPC_LAB.parameters]
    assert names == ["horizon", "effort_weight", "sample_time", "robust", "mass_factor", "drag_factor", "noise_std",
                     "plan_time", "vehicle"]


@pytest.mark.parametrize("name, value", [("horizon", -1.0), ("sample_time", "0.5"), ("robust", 1),
                                         ("vehicle", "X"), ("noise_std", -0.1), ("effort_weight", 0.0)])
def test_bad_settings_are_refused_naming_them(name, value):
    with pytest.raises((ValueError, TypeError), match=name):
        mpc_lab.MPC_LAB.design(**{**mpc_lab.MPC_LAB.defaults(), name: value})


def test_plan_at_refuses_what_is_not_a_lab_design_or_a_run():
    design = mpc_lab.MPC_LAB.design(**mpc_lab.MPC_LAB.defaults())
    with pytest.raises(TypeError, match="design"):
        mpc_lab.plan_at(object(), None)
    with pytest.raises(TypeError, match="response"):
        mpc_lab.plan_at(design, None)


def test_prediction_matches_the_plan_states():
    c = rl.mpc_design(rl.NEROV)
    plan = rl.mpc.predicted_plan(c, 2.0, 0.2, 8.0, start=5.0)
    Gz, Gw = prediction_matrices(c.sample_time, c.horizon)
    j = np.arange(1, c.horizon + 1)
    np.testing.assert_allclose(plan.z[1:], 2.0 + j * c.sample_time * 0.2 + Gz @ plan.v, atol=1e-12)
    np.testing.assert_allclose(plan.t, 5.0 + c.sample_time * np.arange(c.horizon + 1))


def test_a_horizon_shorter_than_the_move_is_said():
    lab = labs.mpc_lab()
    assert lab.message == ""
    lab.controls["horizon"].value = 12.0   # T_min is 16.6 s on SIRI
    assert "shorter than the minimum-time move" in lab.message and lab.metrics is not None
