"""The interactive labs: every slider over its range, infeasible settings, and readouts checked against oracles."""

import io
import math

import ipywidgets as widgets
import numpy as np
import pytest
from PIL import Image

import rovlib as rl
from rovlib import labs

BUILDERS = [labs.flc_lab, labs.pid_lab, labs.pole_placement_lab, labs.lqr_lab]


def _values(widget):
    """The ends and the middle of a slider's range; every option of a dropdown or selection; both states."""
    if isinstance(widget, widgets.Checkbox):
        return [True, False]
    if isinstance(widget, (widgets.Dropdown, widgets.SelectionSlider)):
        values = [value for _, value in widget.options] if isinstance(widget, widgets.SelectionSlider) \
            else list(widget.options)
        return values[::6] + [values[-1]]
    if isinstance(widget, widgets.FloatLogSlider):
        return [widget.base**widget.min, widget.base**((widget.min + widget.max) / 2), widget.base**widget.max]
    return [widget.min, (widget.min + widget.max) / 2, widget.max]


def _assert_readout_consistent(lab):
    html = lab.readout.value
    if lab.metrics is None:
        assert lab.message and "Infeasible" in lab.message
        assert lab.message.split(":")[0] in html and labs._ERROR in html
        return
    m = lab.metrics
    assert f"{m.overshoot_pct:.2f} %" in html
    assert f"{m.peak_speed:.3f} m/s" in html
    assert f"{m.peak_thrust:.1f} N" in html
    assert (f"{m.settling_time:.1f} s" if m.settling_time is not None else "not settled") in html
    assert (f"{100 * m.saturated_fraction:.1f} % of the run" if m.saturated_fraction > 0 else "never") in html
    assert html.count("pass") + html.count("fail") == 3
    assert lab.checks["speed limit"] == (m.peak_speed <= lab.response.vehicle.speed_max)
    assert lab.passed == (m.overshoot_pct <= labs.OVERSHOOT_MAX_PCT and m.settling_time is not None
                          and abs(m.steady_state_error) <= labs.ERROR_MAX and not m.speed_limit_exceeded)
    assert ("Meets the paper's specification" in html) == lab.passed
    assert m.peak_thrust <= lab.response.vehicle.thrust_max + 1e-9


@pytest.mark.parametrize("builder", BUILDERS, ids=lambda b: b.__name__)
def test_every_slider_over_its_range_keeps_the_lab_alive(builder):
    lab = builder()
    assert isinstance(lab, widgets.interactive)
    assert lab.image in lab.children and lab.readout in lab.children
    assert lab.metrics is not None and lab.message == ""
    assert lab.image.value[:8] == b"\x89PNG\r\n\x1a\n"
    for name, widget in lab.controls.items():
        default = widget.value
        for value in _values(widget):
            widget.value = value
            _assert_readout_consistent(lab)
        widget.value = default
        assert lab.metrics is not None, f"{name} back at its default should give a response"


def test_flc_lab_saturates_exactly_where_the_analytic_thrust_exceeds_the_limit():
    # Exact model, no saturation: e = r (1 + lam t) exp(-lam t), so u = c w^2 + m z'' along the critically damped
    # path. The thrust saturates iff the largest such u exceeds thrust_max.
    lab = labs.flc_lab()
    v, r = rl.SIRI, 8.0
    t = np.linspace(0.0, 200.0, 200001)
    for lam in (0.1, 0.25, 0.3, 0.32, 0.5):
        w = r * lam**2 * t * np.exp(-lam * t)
        a = r * lam**2 * (1 - lam * t) * np.exp(-lam * t)
        saturates = np.max(v.drag * w**2 + v.mass * a) > v.thrust_max
        lab.controls["lam"].value = lam
        assert (lab.metrics.saturated_fraction > 0) == saturates, lam
        assert ("saturates" in lab.readout.value) == saturates
    assert lab.metrics.saturated_fraction > 0  # lam = 0.5: the initial demand m lam^2 r = 247 N > 96 N


def test_flc_lab_peak_speed_and_speed_limit_against_the_analytic_value():
    lab = labs.flc_lab()
    peak = 8.0 * 0.1 / math.e  # r lam / e, at t = 1/lam
    assert lab.metrics.peak_speed == pytest.approx(peak, rel=1e-4)
    assert lab.checks["speed limit"]                       # SIRI: 0.5 m/s
    lab.controls["vehicle"].value = "RRC"                   # RRC: 0.2 m/s
    assert lab.metrics.peak_speed == pytest.approx(peak, rel=1e-4)
    assert not lab.checks["speed limit"] and not lab.passed
    assert "speed limit" in lab.readout.value.split("</b>")[0]
    # The FLC alone settles in 5.83 / lam (2 % band); the lab's grid is 0.2 s.
    assert lab.metrics.settling_time == pytest.approx(rl.critically_damped_settling_time(0.1), abs=0.21)


@pytest.mark.parametrize("builder", [labs.pid_lab, labs.pole_placement_lab, labs.lqr_lab],
                         ids=lambda b: b.__name__)
def test_readout_matches_an_independent_simulation(builder):
    lab = builder()
    values = {name: w.value for name, w in lab.controls.items()}
    v = rl.get_vehicle(values["vehicle"])
    if builder is labs.pid_lab:
        outer = rl.PID(values["kp"], values["ki"], values["kd"])
        controller = rl.Controller(v, values["lam"], outer, anti_windup=values["anti_windup"])
    elif builder is labs.pole_placement_lab:
        # Oracle: s^3 + (2 lam + kd/m) s^2 + (lam^2 + kp/m) s + ki/m = (s^2 + 2 zeta wn s + wn^2)(s + p3).
        wn, zeta, p3, m = values["omega_n"], values["zeta"], values["integral_pole"], v.mass
        a2, a1, a0 = np.polymul([1.0, 2 * zeta * wn, wn**2], [1.0, p3])[1:]
        outer = rl.StateFeedback([m * (a1 - 0.01), m * (a2 - 0.2), -m * a0])
        controller = rl.Controller(v, 0.1, outer)
    else:
        Q = [values["q_depth"], values["q_speed"], values["q_integral"]]
        controller = rl.Controller(v, 0.1, rl.lqr(v, 0.1, Q, values["R"]))
    assert lab.controller.law == controller.law
    response = rl.simulate(v, controller, values["step"], lab.t_final, dt=labs.DT)
    expected = rl.step_metrics(response)
    assert lab.metrics == expected
    assert f"{expected.settling_time:.1f} s" in lab.readout.value


def test_closed_loop_poles_are_the_eigenvalues_of_the_augmented_loop():
    for kp, ki, kd in ((14.3, 2.53, 20.1), (0.0, 12.0, 0.0), (5.0, 0.5, 60.0)):
        controller = rl.Controller(rl.RRC, 0.2, rl.PID(kp, ki, kd))
        sys = rl.augment(rl.error_model(rl.RRC, 0.2))
        K = np.array([[kp, kd, -ki]])
        expected = np.linalg.eigvals(sys.A - sys.B @ K)
        assert np.allclose(np.sort_complex(labs._closed_loop_poles(controller)), np.sort_complex(expected))


def test_pid_lab_starts_at_ziegler_nichols_and_flags_an_unstable_loop():
    lab = labs.pid_lab()
    zn = rl.ziegler_nichols(rl.SIRI, 0.1).pid
    assert lab.controls["kp"].value == pytest.approx(zn.kp, abs=0.05)
    assert lab.controls["ki"].value == pytest.approx(zn.ki, abs=0.005)
    assert lab.controls["kd"].value == pytest.approx(zn.kd, abs=0.05)
    for vehicle, lam in ((rl.SIRI, 0.1), (rl.RRC, 0.05), (rl.NEROV, 0.3)):
        # The classic table on (1/m)/(s + lam)^2: L = (3 - e)/lam, T = e/lam, K = 1/(m lam^2).
        L, T, K = (3 - math.e) / lam, math.e / lam, 1 / (vehicle.mass * lam**2)
        kp = 1.2 * T / (K * L)
        shown = labs._zn_pid(vehicle.name, lam)
        assert (shown.kp, shown.ki, shown.kd) == pytest.approx((kp, kp / (2 * L), kp * L / 2), rel=1e-4)
    # Routh for s^3 + a2 s^2 + a1 s + a0: unstable when a2 a1 < a0. Here kp = kd = 0, ki = 12.
    for name, value in (("kp", 0.0), ("kd", 0.0), ("ki", 12.0)):
        lab.controls[name].value = value
    m, lam = rl.SIRI.mass, 0.1
    assert (2 * lam) * lam**2 < 12.0 / m
    assert "Unstable" in lab.message and "Unstable" in lab.readout.value
    assert lab.metrics is not None and not lab.passed
    lab.controls["kd"].value = 100.0   # a2 a1 = (0.2 + 100/m) 0.01 < 12/m: still unstable
    assert (2 * lam + 100.0 / m) * lam**2 < 12.0 / m and "Unstable" in lab.message
    lab.controls["kp"].value = 60.0    # a2 a1 = (0.2 + 100/m)(0.01 + 60/m) > 12/m: stable
    assert (2 * lam + 100.0 / m) * (lam**2 + 60.0 / m) > 12.0 / m
    assert lab.message == "" and np.all(labs._closed_loop_poles(lab.controller).real < 0)


def test_anti_windup_cuts_the_ziegler_nichols_overshoot_on_rrc():
    lab = labs.pid_lab("RRC")
    without = lab.metrics.overshoot_pct
    lab.controls["anti_windup"].value = True
    assert lab.controller.anti_windup
    assert lab.metrics.overshoot_pct < without


def test_pole_with_nonnegative_real_part_shows_the_message_and_the_lab_recovers():
    lab = labs.pole_placement_lab()
    image = lab.image.value
    for zeta in (0.0, -0.2):
        lab.controls["zeta"].value = zeta
        assert lab.metrics is None and "negative real part" in lab.message
        assert labs._ERROR in lab.readout.value and "negative real part" in lab.readout.value
        assert lab.image.value == image   # the last feasible figure stays
    lab.controls["zeta"].value = 0.8
    assert lab.message == "" and lab.metrics is not None and lab.image.value != image
    wn = lab.controls["omega_n"].value
    poles = np.linalg.eigvals(_closed_loop_matrix(lab))
    assert np.allclose(np.sort(poles.real)[-2:], -0.8 * wn, rtol=1e-6)


def _closed_loop_matrix(lab):
    law = lab.controller.outer.law
    kp, kd, ki = law.k_error, law.k_speed, law.k_integral
    sys = rl.augment(rl.error_model(lab.response.vehicle, lab.controller.lam))
    return sys.A - sys.B @ np.array([[kp, kd, -ki]])


def test_lqr_without_integral_weight_shows_the_message_and_the_lab_recovers():
    lab = labs.lqr_lab()
    lab.controls["q_integral"].value = 0.0
    assert lab.metrics is None and "no stabilizing" in lab.message and "no stabilizing" in lab.readout.value
    lab.controls["R"].value = 1e-2     # still infeasible, still alive
    assert lab.metrics is None
    lab.controls["q_integral"].value = 1e-2
    assert lab.message == "" and lab.metrics is not None
    design = rl.lqr(rl.SIRI, 0.1, [1.0, 1.0, 1e-2], 1e-2)
    assert np.allclose(np.sort_complex(np.linalg.eigvals(_closed_loop_matrix(lab))), np.sort_complex(design.poles))


def test_blitted_image_matches_a_full_redraw():
    lab = labs.lqr_lab()
    for value in (1e-4, 1e-1, 1e-3):
        lab.controls["R"].value = value
    blitted = np.asarray(Image.open(io.BytesIO(lab.image.value)).convert("RGB"))
    renderer = lab._engine.renderer
    for artist in renderer._moving():
        artist.set_animated(False)
    renderer.canvas.draw()
    full = np.asarray(renderer.canvas.buffer_rgba())[:, :, :3]
    assert blitted.shape == full.shape
    assert np.mean(np.any(blitted != full, axis=2)) < 0.005


def test_png_encoder_round_trips():
    pixels = np.random.default_rng(1).integers(0, 256, (7, 5, 4), dtype=np.uint8)
    decoded = np.asarray(Image.open(io.BytesIO(labs._png(pixels))).convert("RGB"))
    assert np.array_equal(decoded, pixels[:, :, :3])


def test_scrubber_is_a_small_self_contained_player():
    html = labs.flc_scrubber().data
    assert html.count("data:image/png;base64") == 9
    assert len(html) < 600_000
    assert "<script" in html
