"""Loop transfer functions and margins against analytic results and separately computed margins."""

import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq

import rovlib as rl
from rovlib.frequency import loop_transfer, margins, noise_to_thrust, sensitivity_functions

LAM = 0.1


def designs():
    siri = rl.SIRI
    return [
        rl.Controller(siri, LAM, rl.pole_placement(siri, LAM, [-0.2, -0.25, -0.3])),
        rl.Controller(rl.RRC, LAM, rl.PID(kp=0.6, ki=0.05, kd=1.0)),
        rl.Controller(rl.NEROV, LAM, rl.lqr(rl.NEROV, LAM, np.diag([10.0, 1.0, 1.0]), 1.0)),
    ]


def augmented_poles(controller, plant):
    """Eigenvalues of the closed loop on x = [z, w, int(r - z)], written out from the law (r = 0)."""
    law = controller.law
    A = np.array([[0.0, 1.0, 0.0],
                  [-law.k_error / plant.mass, -law.k_speed / plant.mass, law.k_integral / plant.mass],
                  [-1.0, 0.0, 0.0]])
    return np.sort_complex(np.linalg.eigvals(A))


@pytest.mark.parametrize("break_at", ["thrust", "outer"])
@pytest.mark.parametrize("index", range(3))
def test_one_plus_loop_zeros_are_closed_loop_poles(index, break_at):
    controller = designs()[index]
    for plant in (controller.model, rl.Vehicle("heavy", 1.3 * controller.model.mass, 1.0, 10.0, 1.0)):
        S, _ = sensitivity_functions(loop_transfer(controller, plant, break_at=break_at))
        np.testing.assert_allclose(np.sort_complex(S.poles()), augmented_poles(controller, plant), atol=1e-7)


def test_flc_alone_margins_are_analytic():
    # L = (2 lam s + lam^2) / s^2: |L| = 1 at w^2 = lam^2 (2 + sqrt 5), PM = atan(2 w / lam); Mt = 2 / sqrt(3).
    result = margins(loop_transfer(rl.Controller(rl.SIRI, LAM)))
    w_gc = LAM * math.sqrt(2 + math.sqrt(5))
    assert result.gain_crossover == pytest.approx(w_gc, rel=1e-6)
    assert result.phase_margin == pytest.approx(math.degrees(math.atan(2 * w_gc / LAM)), rel=1e-6)
    assert math.isinf(result.gain_margin)
    assert result.complementary_peak == pytest.approx(2 / math.sqrt(3), rel=1e-5)
    assert result.sensitivity_peak <= 1.0 + 1e-9


@pytest.mark.parametrize("index", range(3))
def test_thrust_loop_lower_gain_margin_is_analytic(index):
    # L = (a s^2 + b s + c) / (m s^3) crosses -180 deg at w^2 = c / a with |L| = a b / (m c).
    controller = designs()[index]
    law, m = controller.law, controller.model.mass
    a, b, c = law.k_speed, law.k_error, law.k_integral
    result = margins(loop_transfer(controller))
    assert result.gain_margin == pytest.approx(m * c / (a * b), rel=1e-6)
    assert result.phase_crossover == pytest.approx(math.sqrt(c / a), rel=1e-6)


@pytest.mark.parametrize("break_at", ["thrust", "outer"])
@pytest.mark.parametrize("index", range(3))
def test_phase_and_disk_margins_match_direct_computation(index, break_at):
    loop = loop_transfer(designs()[index], break_at=break_at)
    num, den = (np.ravel(x) for x in (loop.num[0][0], loop.den[0][0]))

    def response(w):
        return np.polyval(num, 1j * w) / np.polyval(den, 1j * w)

    w = np.logspace(-5, 4, 400001)
    mag = np.abs(response(w))
    k = np.flatnonzero(np.diff(np.sign(mag - 1)))[0]
    w_gc = brentq(lambda x: abs(response(x)) - 1, w[k], w[k + 1], xtol=1e-14)
    phase_margin = 180 + math.degrees(np.angle(response(w_gc)))
    result = margins(loop)
    assert result.phase_margin == pytest.approx(phase_margin % 360, abs=1e-4)
    alpha = 1 / np.max(np.abs(1 / (1 + response(w)) - 0.5))
    assert result.disk_margin == pytest.approx(alpha, rel=1e-3)
    assert result.sensitivity_peak == pytest.approx(np.max(np.abs(1 / (1 + response(w)))), rel=1e-3)


def test_sensitivities_sum_to_one():
    S, T = sensitivity_functions(loop_transfer(designs()[0]))
    w = np.logspace(-3, 2, 50)
    np.testing.assert_allclose(S(1j * w) + T(1j * w), 1.0, atol=1e-9)


def test_noise_to_thrust_high_frequency_gain_is_k_error():
    controller = designs()[1]
    gain = noise_to_thrust(controller)
    assert abs(gain(1j * 1e5)) == pytest.approx(controller.law.k_error, rel=1e-3)
    # At DC the integral rejects constant sensor offsets from the thrust: S has a triple zero at s = 0.
    assert abs(gain(1j * 1e-6)) < 1e-6


def test_rejects_bad_input():
    flc = rl.Controller(rl.SIRI, LAM)
    with pytest.raises(ValueError, match="break_at"):
        loop_transfer(flc, break_at="sensor")
    with pytest.raises(ValueError, match="outer"):
        loop_transfer(flc, break_at="outer")
    with pytest.raises(TypeError, match="plant"):
        loop_transfer(flc, "SIRI")
    with pytest.raises(ValueError, match="unstable"):
        margins(control.tf([1.0], [1.0, -1.0, -2.0]))
    with pytest.raises(TypeError, match="loop must be a SISO control.TransferFunction"):
        margins(np.ones(3))


def test_bandwidth_of_the_flc_alone_is_exact():
    # T = (2 lam s + lam^2) / (s + lam)^2: |T(j w)|^2 = 1/2 at (w / lam)^2 = 3 + sqrt(10).
    controller = rl.book_designs(rl.SIRI)["FLC"]
    found = margins(loop_transfer(controller)).bandwidth
    assert found == pytest.approx(controller.lam * math.sqrt(3 + math.sqrt(10)), rel=1e-9)
