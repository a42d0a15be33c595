"""The control laws: their coefficients against closed-loop eigenvalues and the plant they invert."""

import math

import control
import numpy as np
import pytest

import rovlib as rl


def linearized_loop(law, mass):
    """Closed loop of an exact-model law around rest, states [z, w, int(r - z)], from the law's numbers alone.

    With c_hat = c the drag cancels exactly; the rest is linear: m w' = k_error (r - z) - k_speed w + k_integral I.
    """
    return np.array([[0.0, 1.0, 0.0],
                     [-law.k_error / mass, -law.k_speed / mass, law.k_integral / mass],
                     [-1.0, 0.0, 0.0]])


@pytest.mark.parametrize("poles", [[-0.2, -0.25, -0.3], [-0.625, -0.675, -38.2], [-0.3, -0.1 + 0.1j, -0.1 - 0.1j]])
@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_state_feedback_law_has_the_placed_eigenvalues(vehicle, poles, lam):
    law = rl.Controller(vehicle, lam, rl.pole_placement(vehicle, lam, poles)).law
    eigenvalues = np.linalg.eigvals(linearized_loop(law, vehicle.mass))
    np.testing.assert_allclose(np.sort_complex(eigenvalues), np.sort_complex(np.asarray(poles, dtype=complex)),
                               rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_pid_law_has_the_poles_of_the_pid_feedback_loop(vehicle, lam):
    # Oracle: python-control's feedback of the PID transfer function around the linearized plant (1/m)/(s + lam)^2.
    pid = rl.PID(kp=3.0, ki=0.4, kd=12.0)
    s = control.tf("s")
    loop = control.feedback((pid.kp + pid.ki / s + pid.kd * s) * (1 / vehicle.mass) / (s + lam) ** 2, 1)
    law = rl.Controller(vehicle, lam, pid).law
    eigenvalues = np.linalg.eigvals(linearized_loop(law, vehicle.mass))
    np.testing.assert_allclose(np.sort_complex(eigenvalues), np.sort_complex(loop.poles()), rtol=1e-6)


def test_flc_alone_is_critically_damped_and_the_printed_sign_is_not(lam):
    corrected = rl.Controller(rl.NEROV, lam).law
    printed = rl.Controller(rl.NEROV, lam, sign="printed").law
    np.testing.assert_allclose(np.linalg.eigvals(linearized_loop(corrected, rl.NEROV.mass)[:2, :2]), [-lam, -lam],
                               atol=1e-6)
    roots = np.sort(np.linalg.eigvals(linearized_loop(printed, rl.NEROV.mass)[:2, :2]).real)
    np.testing.assert_allclose(roots, np.sort([lam * (1 - math.sqrt(2)), lam * (1 + math.sqrt(2))]), rtol=1e-9)


@pytest.mark.parametrize("outer", [None, rl.PID(2.0, 0.1, 5.0), rl.StateFeedback([1.0, 3.0, -0.05])])
def test_on_the_reference_the_law_is_the_inverse_plant(outer, lam):
    # With z = r, w = r' and no integral, the command is exactly the thrust the plant needs to follow r:
    # m r'' + c r'|r'|, whatever the feedback gains.
    t = np.linspace(0.0, 40.0, 81)
    r, r_dot, r_ddot = 3.0 * np.sin(0.1 * t), 0.3 * np.cos(0.1 * t), -0.03 * np.sin(0.1 * t)
    controller = rl.Controller(rl.RRC, lam, outer)
    u = controller.thrust_command(r, r_dot, np.zeros_like(t), r, r_dot, r_ddot)
    np.testing.assert_allclose(u, rl.RRC.mass * r_ddot + rl.RRC.drag * r_dot * np.abs(r_dot), rtol=1e-12,
                               atol=1e-12)


def test_thrust_command_takes_floats_and_arrays_alike(lam):
    law = rl.Controller(rl.SIRI, lam, rl.PID(1.0, 0.2, 3.0)).law
    scalar = law.thrust_command(1.0, 0.2, 3.0, 2.0, 0.1, 0.01)
    array = law.thrust_command([1.0, 1.0], [0.2, 0.2], [3.0, 3.0], [2.0, 2.0], [0.1, 0.1], [0.01, 0.01])
    assert isinstance(scalar, float) and array.shape == (2,)
    assert array[0] == pytest.approx(scalar, rel=1e-15)


def test_open_loop_law_is_a_constant():
    controller = rl.OpenLoop(12.5)
    assert controller.law == rl.LawCoefficients(constant=12.5)
    np.testing.assert_array_equal(controller.thrust_command(np.zeros(3), np.ones(3), np.zeros(3), np.ones(3)),
                                  np.full(3, 12.5))


def test_anti_windup_gain_only_with_integral_action(lam):
    assert rl.Controller(rl.SIRI, lam, rl.PID(1.0, 0.0, 1.0), anti_windup=True).law.k_antiwindup == 0.0
    assert rl.Controller(rl.SIRI, lam, rl.PID(1.0, 0.1, 1.0)).law.k_antiwindup == 0.0
    guarded = rl.Controller(rl.SIRI, lam, rl.PID(4.0, 0.25, 1.0), anti_windup=True).law
    # T_t = sqrt(Ti Td) = sqrt(16 s * 0.25 s) = 2 s: k_aw = 1 / (ki T_t) = 2 m/N.
    assert guarded.k_antiwindup == pytest.approx(2.0)


def test_model_is_the_controllers_vehicle(lam):
    light = rl.Vehicle("light SIRI", 0.7 * rl.SIRI.mass, rl.SIRI.drag, rl.SIRI.thrust_max, rl.SIRI.speed_max)
    law = rl.Controller(light, lam).law
    assert (law.m_hat, law.c_hat) == (light.mass, light.drag)
    assert rl.Controller("nerov", lam).model is rl.NEROV
