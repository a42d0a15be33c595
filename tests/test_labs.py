"""rovlib.labs: every control over its range, infeasible settings, and readouts checked against oracles.

The oracles are independent of the labs' code: the FLC's analytic step response (peak speed, thrust, settling
time, final error), the Ziegler-Nichols formulas for a double pole, eigenvalues of the augmented error model, a
tight `scipy.integrate.solve_ivp` of the plant under a PID written out here, and a fresh full redraw of the figure.
"""

import ast
import dataclasses
import importlib
import inspect
import io
import json
import math
from html import escape as html_escape
import pathlib
import pkgutil
import subprocess
import sys
import warnings

import ipywidgets as widgets
import numpy as np
import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc
from PIL import Image
from scipy.integrate import solve_ivp

import rovlib as rl
from rovlib import labs, twodof
from rovlib.labs import controls, readout, settings
from rovlib.labs import mpc as mpc_lab
from rovlib.labs.render import Renderer, encode_png

BUILDERS = [labs.flc_lab, labs.pid_lab, labs.pole_placement_lab, labs.lqr_lab]
LABS_DIR = pathlib.Path(labs.__file__).parent


def _values(widget):
    """The ends and the middle of a slider's range; every sixth option of a dropdown or stepped slider; both states."""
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
        assert lab.message.startswith(("Infeasible", "Simulation failed"))
        assert lab.message.split(":")[0] in html and readout.ERROR_COLOR in html
        assert not lab.passed
        return
    m = lab.metrics
    assert f"{m.overshoot_pct:.2f} %" in html
    assert f"{m.peak_speed:.3f} m/s" in html
    assert f"{m.peak_thrust:.1f} N" in html
    assert (f"{m.settling_time:.1f} s" if not math.isnan(m.settling_time) else "not settled") in html
    assert (f"{100 * m.saturated_fraction:.1f} % of the run" if m.saturated_fraction > 0 else "never") in html
    violations = lab.specification.violations(m)
    assert lab.passed == (not violations)
    assert ("Meets the paper's specification" in html) == lab.passed
    assert ("Does not meet the paper's specification: " in html) == (not lab.passed)
    for violation in violations:
        assert html_escape(readout.clause_text(violation, m)) in html and violation.clause in readout.CLAUSES
    broken = {v.clause for v in violations}
    assert html.count("&#10007; fail") == len(broken)
    assert html.count("&#10003; pass") == len(readout.CLAUSES) - len(broken)
    assert m.peak_thrust <= lab.response.vehicle.thrust_max + 1e-9


@pytest.mark.parametrize("builder", BUILDERS, ids=lambda b: b.__name__)
def test_every_control_over_its_range_keeps_the_lab_alive(builder):
    lab = builder()
    assert lab.specification is rl.PAPER_SPECIFICATION
    assert lab.image in lab.children and lab.readout in lab.children
    assert all(control in lab.children for control in lab.controls.values())
    assert lab.metrics is not None and lab.message == ""
    assert lab.image.value[:8] == b"\x89PNG\r\n\x1a\n"
    for name, widget in lab.controls.items():
        default = widget.value
        for value in _values(widget):
            widget.value = value
            _assert_readout_consistent(lab)
        widget.value = default
        assert lab.metrics is not None, f"{name} back at its default should give a response"


def _flc_oracle(vehicle, lam, depth, t_final):
    """What the paper's specification says of the FLC alone, from its analytic response e = r (1 + lam t) e^-lam t."""
    t = np.linspace(0.0, t_final, 400001)
    w = depth * lam**2 * t * np.exp(-lam * t)
    thrust = vehicle.mass * depth * lam**2 * (1 - lam * t) * np.exp(-lam * t) + vehicle.drag * w**2
    return {"speed": depth * lam / math.e > vehicle.speed_max,
            "saturation": np.max(np.abs(thrust)) > vehicle.thrust_max,
            "steady-state error": depth * (1 + lam * t_final) * math.exp(-lam * t_final) > 0.01,
            "settling": rl.critically_damped_settling_time(lam) > t_final}


@pytest.mark.parametrize("vehicle", rl.VEHICLES.values(), ids=rl.VEHICLES)
def test_flc_lab_verdict_matches_the_analytic_response(vehicle):
    lab = labs.flc_lab(vehicle.name)
    checked = 0
    for lam, depth in ((0.05, 8.0), (0.1, 2.0), (0.1, 8.0), (0.2, 4.0), (0.3, 1.0), (0.5, 8.0), (1.0, 20.0)):
        lab.controls["lam"].value, lab.controls["step"].value = lam, depth
        expected = _flc_oracle(vehicle, lam, depth, lab.t_final)
        if expected["saturation"]:
            # Saturated, the analytic response no longer holds; only the saturation itself is known.
            assert rl.Clause.SATURATION in [v.clause for v in lab.specification.violations(lab.metrics)]
            assert not lab.passed
            continue
        checked += 1
        broken = {v.clause.value for v in lab.specification.violations(lab.metrics)} & set(expected)
        assert broken == {c for c, fails in expected.items() if fails}, (vehicle.name, lam, depth)
        assert lab.passed == (not any(expected.values()))
        # Sampled on the lab's 0.2 s grid: the peak at t = 1/lam may fall between samples.
        assert lab.metrics.peak_speed == pytest.approx(depth * lam / math.e, rel=(lam * settings.DT)**2)
        assert lab.metrics.overshoot_pct < 1e-6
    assert checked >= 3


def test_flc_lab_saturates_exactly_where_the_analytic_thrust_exceeds_the_limit():
    lab = labs.flc_lab()
    v, r = rl.SIRI, 8.0
    t = np.linspace(0.0, 200.0, 200001)
    for lam in (0.1, 0.25, 0.3, 0.32, 0.5):
        w = r * lam**2 * t * np.exp(-lam * t)
        a = r * lam**2 * (1 - lam * t) * np.exp(-lam * t)
        saturates = np.max(v.drag * w**2 + v.mass * a) > v.thrust_max
        lab.controls["lam"].value = lam
        assert (lab.metrics.saturated_fraction > 0) == saturates, lam
    assert lab.metrics.saturated_fraction > 0  # lam = 0.5: the initial demand m lam^2 r = 247 N > 96 N


def test_flc_lab_settles_in_the_critically_damped_time_and_shows_the_initial_demand():
    lab = labs.flc_lab()
    for lam in (0.1, 0.2):
        lab.controls["lam"].value = lam
        # The FLC alone settles in 5.83 / lam (2 % band); the lab's grid is 0.2 s.
        assert lab.metrics.settling_time == pytest.approx(rl.critically_damped_settling_time(lam), abs=0.21)
        assert f"Initial thrust demand {rl.SIRI.mass * lam**2 * 8.0:.1f} N" in lab.readout.value


def _pid_metrics_by_solve_ivp(vehicle, lam, kp, ki, kd, depth, t_final, dt):
    """The plant m z'' + c z'|z'| = clip(u) under the FLC plus a PID on e = r - z, integrated tightly here."""
    m, c, u_max = vehicle.mass, vehicle.drag, vehicle.thrust_max

    def command(z, w, integral):
        e = depth - z
        return c * w * abs(w) + m * (lam**2 * e - 2 * lam * w) + kp * e + ki * integral - kd * w

    def rhs(t, x):
        z, w, integral = x
        u = min(max(command(z, w, integral), -u_max), u_max)
        return [w, (u - c * w * abs(w)) / m, depth - z]

    t = np.arange(0.0, t_final + dt / 2, dt)
    sol = solve_ivp(rhs, (0.0, t_final), [0.0, 0.0, 0.0], t_eval=t, rtol=1e-11, atol=1e-11, method="LSODA")
    z, w, integral = sol.y
    u_cmd = np.array([command(*x) for x in sol.y.T])
    response = rl.Response(t=t, z=z, w=w, u=np.clip(u_cmd, -u_max, u_max), u_cmd=u_cmd, r=np.full_like(t, depth),
                           z_measured=z, integral=integral, vehicle=vehicle)
    return rl.step_metrics(response)


@pytest.mark.parametrize("gains", [None, (5.0, 0.5, 60.0)], ids=["ziegler-nichols", "damped"])
def test_pid_lab_metrics_match_an_independent_integration(gains):
    lab = labs.pid_lab("NEROV")
    if gains is not None:
        for name, value in zip(("kp", "ki", "kd"), gains):
            lab.controls[name].value = value
    values = lab.values
    expected = _pid_metrics_by_solve_ivp(rl.NEROV, values["lam"], values["kp"], values["ki"], values["kd"],
                                         values["step"], lab.t_final, settings.DT)
    m = lab.metrics
    assert m.overshoot_pct == pytest.approx(expected.overshoot_pct, rel=1e-4, abs=1e-4)
    assert m.peak_speed == pytest.approx(expected.peak_speed, rel=1e-5)
    assert m.peak_thrust == pytest.approx(expected.peak_thrust, rel=1e-5)
    assert m.saturated_fraction == pytest.approx(expected.saturated_fraction, abs=0.01)
    assert m.settling_time == pytest.approx(expected.settling_time, abs=settings.DT + 1e-9)
    assert lab.passed == (not rl.PAPER_SPECIFICATION.violations(expected))


def _augmented_eigenvalues(vehicle, lam, K):
    system = rl.augment(rl.error_model(vehicle, lam))
    return np.linalg.eigvals(system.A - system.B @ np.array([K]))


def test_pid_lab_starts_at_ziegler_nichols_and_flags_exactly_the_unstable_loops():
    for vehicle in rl.VEHICLES.values():
        lab = labs.pid_lab(vehicle.name)
        # The classic table on (1/m)/(s + lam)^2: L = (3 - e)/lam, T = e/lam, K = 1/(m lam^2).
        lam = 0.1
        L, T, K = (3 - math.e) / lam, math.e / lam, 1 / (vehicle.mass * lam**2)
        kp = 1.2 * T / (K * L)
        assert lab.controls["kp"].value == pytest.approx(kp, abs=0.05)
        assert lab.controls["ki"].value == pytest.approx(kp / (2 * L), abs=0.005)
        assert lab.controls["kd"].value == pytest.approx(kp * L / 2, abs=0.05)
        assert f"k<sub>p</sub> = {kp:.3g}, k<sub>i</sub> = {kp / (2 * L):.3g}" in lab.readout.value
    lab = labs.pid_lab()
    for kp, ki, kd in ((0.0, 12.0, 0.0), (0.0, 12.0, 100.0), (60.0, 12.0, 100.0), (2.0, 3.0, 5.0)):
        for name, value in (("kp", kp), ("ki", ki), ("kd", kd)):
            lab.controls[name].value = value
        unstable = np.max(_augmented_eigenvalues(rl.SIRI, 0.1, [kp, kd, -ki]).real) >= 0
        assert ("Unstable" in lab.message) == unstable, (kp, ki, kd)
        assert ("Unstable" in lab.readout.value) == unstable
        assert lab.metrics is not None
        if unstable:
            assert not lab.passed


def test_anti_windup_cuts_the_ziegler_nichols_overshoot_on_rrc():
    lab = labs.pid_lab("RRC")
    without = lab.metrics.overshoot_pct
    lab.controls["anti_windup"].value = True
    assert lab.controller.anti_windup
    assert lab.metrics.overshoot_pct < without


def _lab_eigenvalues(lab):
    law = lab.controller.outer.law
    return _augmented_eigenvalues(lab.controller.model, lab.controller.lam,
                                  [law.k_error, law.k_speed, -law.k_integral])


def test_pole_placement_lab_places_the_pair_and_refuses_unstable_poles():
    lab = labs.pole_placement_lab()
    image = lab.image.value
    for zeta in (0.0, -0.2):
        lab.controls["zeta"].value = zeta
        assert lab.metrics is None and "negative real part" in lab.message
        assert readout.ERROR_COLOR in lab.readout.value and "negative real part" in lab.readout.value
        assert lab.image.value == image   # the last feasible figure stays
    lab.controls["zeta"].value = 0.8
    lab.controls["omega_n"].value = 0.2
    lab.controls["integral_pole"].value = 0.05
    assert lab.message == "" and lab.metrics is not None and lab.image.value != image
    expected = [complex(-0.16, 0.12), complex(-0.16, -0.12), -0.05]   # -zeta wn +- j wn sqrt(1 - zeta^2), -p3
    np.testing.assert_allclose(np.sort_complex(_lab_eigenvalues(lab)), np.sort_complex(expected), atol=1e-6)


def test_lqr_lab_without_integral_weight_shows_the_message_and_recovers():
    lab = labs.lqr_lab()
    lab.controls["q_integral"].value = 0.0
    assert lab.metrics is None and "no stabilizing" in lab.message and "no stabilizing" in lab.readout.value
    lab.controls["R"].value = 1e-2     # still infeasible, still alive
    assert lab.metrics is None
    lab.controls["q_integral"].value = 1e-2
    assert lab.message == "" and lab.metrics is not None
    design = rl.lqr(rl.SIRI, 0.1, [1.0, 1.0, 1e-2], 1e-2)
    np.testing.assert_allclose(np.sort_complex(_lab_eigenvalues(lab)), np.sort_complex(design.poles), rtol=1e-6)


def test_blitted_image_matches_a_full_redraw():
    runs = [rl.simulate(rl.SIRI, rl.Controller(rl.SIRI, lam), 8.0, 120.0, dt=settings.DT) for lam in (0.1, 0.4)]
    renderer = Renderer(runs[0], "FLC alone")
    renderer.render(runs[0], 120.0)
    blitted = np.asarray(Image.open(io.BytesIO(renderer.render(runs[1], 120.0))).convert("RGB"))
    full = renderer.full_redraw()
    assert blitted.shape == full.shape
    assert np.mean(np.any(blitted != full, axis=2)) < 0.005


def test_png_encoder_round_trips():
    pixels = np.random.default_rng(1).integers(0, 256, (7, 5, 4), dtype=np.uint8)
    decoded = np.asarray(Image.open(io.BytesIO(encode_png(pixels))).convert("RGB"))
    assert np.array_equal(decoded, pixels[:, :, :3])


def test_a_lab_in_a_script_prints_nothing():
    code = ("from rovlib import labs\n"
            "lab = labs.pid_lab()\n"
            "lab.controls['kp'].value = 3.0\n"
            "lab.controls['vehicle'].value = 'RRC'\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=300)
    assert result.returncode == 0, result.stderr.decode()
    assert result.stdout == b""


def test_a_lab_in_a_test_prints_nothing(capfd):
    lab = labs.flc_lab()
    lab.controls["lam"].value = 0.3
    captured = capfd.readouterr()
    assert captured.out == "" and "\x1b" not in captured.err


@pytest.mark.parametrize("lab", settings.LABS.values(), ids=settings.LABS)
def test_settings_are_consistent_data(lab):
    names = [p.name for p in lab.parameters]
    assert names == list(inspect.signature(lab.design).parameters)
    for vehicle in rl.VEHICLES:
        for p in lab.parameters_for(vehicle):
            if p.options:
                assert p.default in p.options
            else:
                assert p.low <= p.default <= p.high and p.step > 0
        design = lab.design(**lab.defaults(vehicle))
        controller, t_final = design
        if lab.readout == "open_loop":   # no controller model: the true plant is the vehicle times the factors
            assert isinstance(controller, rl.OpenLoop) and design.plants[0].nominal.name == vehicle
            assert t_final in settings.RUN_LADDER
            continue
        if lab.readout == "mpc":   # the true plant is the model times the factors, the run of a fixed length
            assert controller.model.name == vehicle and design.plants[0].nominal is controller.model
            assert t_final == mpc_lab.run_length(vehicle)
            continue
        assert controller.model.name == vehicle and design.plants[0] is controller.model
        if lab.readout == "step":
            assert t_final in settings.RUN_LADDER and design.reference == design.step
        elif lab.readout == "sliding_mode":
            assert t_final == settings.SMC_T_FINAL and len(design.runs) == len(design.plants) == 2
        elif lab.readout == "real_vehicle":
            assert t_final == settings.RV_T_FINAL_NOISY and len(design.runs) == len(design.plants) == 1
        elif design.move is None:   # the robustness lab's step designs
            assert t_final == settings.ROBUSTNESS_RUN and design.reference == design.step
        else:
            assert t_final == pytest.approx(design.move.duration + 40.0 / controller.lam, rel=1e-12)


def test_settings_parameters_are_plain_json_data_for_the_web_labs():
    for lab in settings.LABS.values():
        for vehicle in rl.VEHICLES:
            data = [dataclasses.asdict(p) for p in lab.parameters_for(vehicle)]
            assert json.loads(json.dumps(data)) == [{**d, "options": list(d["options"])} for d in data]


@pytest.mark.parametrize("builder", [*BUILDERS, labs.two_dof_lab], ids=lambda b: b.__name__)
def test_controls_follow_the_settings(builder):
    lab = builder("NEROV")
    for p in lab.settings.parameters_for("NEROV"):
        control = lab.controls[p.name]
        assert control.description == p.description
        expected = p.default if isinstance(p.default, (str, bool)) else pytest.approx(p.default)
        assert control.value == expected
        if isinstance(control, widgets.FloatLogSlider):
            assert (control.base**control.min, control.base**control.max) == pytest.approx((p.low, p.high))
        elif isinstance(control, widgets.FloatSlider):
            assert (control.min, control.max, control.step) == (p.low, p.high, p.step)
        elif isinstance(control, widgets.SelectionSlider):
            assert tuple(value for _, value in control.options) == p.options
        elif isinstance(control, widgets.Dropdown):
            assert tuple(control.options) == p.options
            assert p.options == (tuple(rl.VEHICLES) if p.name == "vehicle" else settings.MISMATCHES)


def test_run_length_covers_eight_time_constants_and_the_travel():
    for lam in (0.02, 0.05, 0.1, 0.3):
        controller = rl.Controller(rl.RRC, lam)
        t_final = settings.run_length(controller, 8.0)
        wanted = 8.0 / lam + 1.5 * 8.0 / rl.RRC.terminal_speed
        assert t_final >= min(wanted, settings.RUN_LADDER[-1])
        shorter = [t for t in settings.RUN_LADDER if t < t_final]
        assert not shorter or shorter[-1] < wanted


LAB_MODULES = [importlib.import_module(f"rovlib.labs.{info.name}") for info in pkgutil.iter_modules(labs.__path__)]


@pytest.mark.parametrize("module", [labs, *LAB_MODULES], ids=lambda m: m.__name__)
def test_lab_modules_have_docstrings_all_and_numpydoc(module):
    assert module.__doc__ and module.__doc__.strip()
    assert isinstance(module.__all__, list) and module.__all__
    for name in module.__all__:
        obj = getattr(module, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        assert obj.__doc__ and obj.__doc__.strip(), f"{module.__name__}.{name} has no docstring"
        with warnings.catch_warnings():
            warnings.simplefilter("error", UserWarning)            # numpydoc: a malformed section
            warnings.simplefilter("ignore", DeprecationWarning)    # ipywidgets' deprecated class attributes
            doc = ClassDoc(obj) if inspect.isclass(obj) else FunctionDoc(obj)
        if inspect.isfunction(obj):
            documented = {n.strip() for p in doc["Parameters"] for n in p.name.split(":")[0].split(",")}
            missing = [p for p in inspect.signature(obj).parameters if p not in documented]
            assert not missing, f"{module.__name__}.{name}: parameters not documented: {missing}"
            assert doc["Returns"], f"{module.__name__}.{name} has no Returns section"


def test_labs_use_no_private_attribute_of_another_object():
    for path in LABS_DIR.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
                assert isinstance(node.value, ast.Name) and node.value.id == "self", \
                    f"{path.name}:{node.lineno} reads the private attribute {node.attr}"


def test_every_lab_a_module_defines_is_registered_once_under_its_name():
    # The oracle is the modules themselves: each LabSettings found at the top level of a labs module.
    defined = {}
    for info in pkgutil.iter_modules([str(LABS_DIR)]):
        module = importlib.import_module(f"rovlib.labs.{info.name}")
        for value in vars(module).values():
            if isinstance(value, settings.LabSettings) and info.name != "settings":
                defined.setdefault(value.name, set()).add(value)
    assert all(len(found) == 1 for found in defined.values()), defined
    served = {name: found.pop() for name, found in defined.items()}
    assert settings.LABS == served
    assert all(lab.name == name for name, lab in settings.LABS.items())


def test_the_lab_modules_build_on_the_core_not_on_the_registry():
    # settings gathers every lab, so a lab module (or the readout they share) that imported it would close a circle.
    above = {"settings", "widget", "open_loop_widget", "mpc", "web"}
    for info in pkgutil.iter_modules([str(LABS_DIR)]):
        if info.name in above | {"controls", "render"}:
            continue
        imported = set()
        for node in ast.walk(ast.parse((LABS_DIR / f"{info.name}.py").read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                imported |= {node.module} if node.module else {alias.name for alias in node.names}
        assert not imported & above, f"{info.name} imports {sorted(imported & above)}"

# --- the 2-DOF lab ------------------------------------------------------------------------------------------------

def _two_dof_oracle(values):
    """The 2-DOF design of `rovlib.twodof` at the lab's values, simulated here on the nominal and the chosen plant."""
    vehicle = rl.get_vehicle(values["vehicle"])
    design = twodof.two_dof_design(vehicle, values["step"], thrust_margin=values["thrust_margin"],
                                   speed_margin=values["speed_margin"], lam=values["lam"], robust=values["robust"])
    plant = [p for p in rl.mismatched_plants(vehicle) if p.name == f"{vehicle.name} ({values['mismatch']})"]
    assert len(plant) == 1
    runs = [rl.simulate(p, design.controller, design.reference, design.t_final) for p in (vehicle, plant[0])]
    return design, [rl.step_metrics(run) for run in runs]


def _assert_same_metrics(got, expected):
    for name in ("overshoot_pct", "peak_speed", "peak_thrust", "saturated_fraction", "steady_state_error"):
        assert getattr(got, name) == pytest.approx(getattr(expected, name), rel=1e-9, abs=1e-9), name
    assert got.settling_time == expected.settling_time


@pytest.mark.parametrize("values", [
    {},
    {"robust": True},
    {"vehicle": "NEROV", "mismatch": "m x0.8, c x0.7", "thrust_margin": 0.0, "speed_margin": 0.0, "lam": 3.0},
    {"vehicle": "RRC", "mismatch": "m x1.2, c x1.3", "robust": True, "step": 3.0, "lam": 0.3},
], ids=["default", "robust", "nerov-no-margins", "rrc-robust-short"])
def test_two_dof_lab_runs_rovlibs_design_on_both_plants(values):
    lab = labs.two_dof_lab()
    for name, value in values.items():
        lab.controls[name].value = value
    design, expected = _two_dof_oracle(lab.values)
    assert lab.t_final == design.t_final and lab.design.minimum_time == design.minimum_time
    assert lab.design.move == design.move and lab.controller.law == design.controller.law
    if not values.get("robust"):
        _assert_same_metrics(design.metrics[0], expected[0])   # two_dof_design's own check of the nominal plant
    for got, want in zip(lab.plant_metrics, expected):
        _assert_same_metrics(got, want)
    html = lab.readout.value
    for m in expected:
        assert f"{m.overshoot_pct:.2f} %" in html
        assert f"{m.peak_speed / m.speed_max:.3f} ({m.peak_speed:.3f} m/s)" in html
        if not math.isnan(m.settling_time):
            assert f"{m.settling_time / design.minimum_time:.3f}" in html
    verdicts = [not rl.PAPER_SPECIFICATION.violations(m) for m in expected]
    assert lab.passed == all(verdicts)
    assert html.count("meets the paper's specification") == sum(verdicts)


def test_two_dof_lab_every_control_over_its_range_gives_numbers_or_a_message():
    lab = labs.two_dof_lab()
    for name, widget in lab.controls.items():
        default = widget.value
        for value in _values(widget) if name != "mismatch" else list(widget.options):
            widget.value = value
            assert lab.message == "" and len(lab.plant_metrics) == 2, (name, value, lab.message)
            html = lab.readout.value
            assert "nan" not in html.lower() and "inf" not in html.replace("infeasible", "")
            for m in lab.plant_metrics:
                assert all(math.isfinite(x) for x in (m.overshoot_pct, m.peak_speed, m.peak_thrust))
                assert m.peak_thrust <= m.thrust_max + 1e-9
            assert lab.passed == (not any(rl.PAPER_SPECIFICATION.violations(m) for m in lab.plant_metrics))
        widget.value = default


def test_two_dof_lab_holds_the_chapters_robust_design_on_every_mismatch():
    best = rl.fastest_design(rl.SIRI, robust=True)
    lab = labs.two_dof_lab()
    for name, value in (("robust", True), ("thrust_margin", best.thrust_margin),
                        ("speed_margin", best.speed_margin), ("lam", best.lam)):
        lab.controls[name].value = value
    for mismatch in settings.MISMATCHES:
        lab.controls["mismatch"].value = mismatch
        assert lab.passed, (mismatch, [rl.PAPER_SPECIFICATION.violations(m) for m in lab.plant_metrics])
        ratio = max(m.settling_time for m in lab.plant_metrics) / lab.design.minimum_time
        assert ratio <= best.settling_ratio + 0.05 / lab.design.minimum_time


def test_two_dof_lab_mismatches_are_rovlibs_plants_in_order():
    for vehicle in rl.VEHICLES.values():
        plants = rl.mismatched_plants(vehicle)
        assert [p.name for p in plants] == [f"{vehicle.name} ({m})" for m in settings.MISMATCHES]
        for mismatch, plant in zip(settings.MISMATCHES, plants):
            design = settings.TWO_DOF_LAB.design(**{**settings.TWO_DOF_LAB.defaults(vehicle.name),
                                                    "mismatch": mismatch})
            assert design.plants == (vehicle, plant) and design.labels == ("nominal plant", f"mismatch {mismatch}")


@pytest.mark.parametrize("bad, message", [({"thrust_margin": 1.0}, "thrust_margin"),
                                          ({"speed_margin": -0.1}, "speed_margin"),
                                          ({"lam": 0.0}, "lam"), ({"step": -1.0}, "step"),
                                          ({"mismatch": "m x2, c x1"}, "mismatch")])
def test_two_dof_design_refuses_bad_values_naming_the_parameter(bad, message):
    with pytest.raises(ValueError, match=message):
        settings.TWO_DOF_LAB.design(**{**settings.TWO_DOF_LAB.defaults(), **bad})


def test_two_dof_figure_draws_both_runs_and_blits_like_a_full_redraw():
    lab = labs.two_dof_lab()
    lab.controls["mismatch"].value = "m x0.8, c x0.7"
    image = np.asarray(Image.open(io.BytesIO(lab.image.value)).convert("RGB"))
    lab.controls["lam"].value = 0.3
    changed = np.asarray(Image.open(io.BytesIO(lab.image.value)).convert("RGB"))
    assert image.shape == changed.shape and np.mean(np.any(image != changed, axis=2)) > 0.001
    renderer = Renderer(lab.responses, "2-DOF", lab.settings.legend)
    legend = [text.get_text() for text in renderer.figure.fig.legends[0].get_texts()]
    assert legend[:3] == ["reference r", "nominal plant", "mismatched plant"] and "saturated" in legend
    renderer.render(lab.responses, lab.t_final)
    blitted = np.asarray(Image.open(io.BytesIO(renderer.render(lab.responses, lab.t_final))).convert("RGB"))
    assert np.mean(np.any(blitted != renderer.full_redraw(), axis=2)) < 0.005
    lines = renderer.figure.others[0]
    np.testing.assert_array_equal(lines[0].get_ydata(), lab.responses[1].z)


@pytest.mark.parametrize("lab", [s for s in vars(settings).values() if isinstance(s, settings.LabSettings)],
                         ids=lambda s: s.name)
def test_every_label_fits_its_control(lab):
    """Measured in DejaVu Sans (wider than JupyterLab's usual sans-serif fonts), each control's label fits the width
    its style gives it, with half an em for the label's padding; a label sized to its text ("initial") fits by
    construction, and a checkbox so labelled puts its label after the box (no indent)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    font = FontProperties(family="DejaVu Sans")
    for name, widget in controls.controls(lab.parameters).items():
        width = widget.style.description_width
        if width == "initial":
            assert not isinstance(widget, widgets.Checkbox) or widget.indent is False
            continue


# --- the minimum-time lab -----------------------------------------------------------------------------------------

def _arcs_oracle(vehicle, distance, thrust, speed):
    """Duration, arcs and peak speed of the minimum-time move from chapter 7's closed form, written out here: with
    v = sqrt(thrust / c) and k = c v / m, d_up(w) = -(m/2c) log(1 - w^2/v^2), d_down(w) = (m/2c) log(1 + w^2/v^2);
    a cruise at `speed` if both arcs fit, else bang-bang at w_p = v sqrt(tanh(c D / m))."""
    m, c = vehicle.mass, vehicle.drag
    v = math.sqrt(thrust / c)
    k = c * v / m
    d_up = lambda w: -m / (2 * c) * math.log(1 - w**2 / v**2)          # noqa: E731
    d_down = lambda w: m / (2 * c) * math.log(1 + w**2 / v**2)         # noqa: E731
    if speed < v and d_up(speed) + d_down(speed) <= distance:
        peak, cruise = speed, (distance - d_up(speed) - d_down(speed)) / speed
    else:
        peak, cruise = v * math.sqrt(math.tanh(c * distance / m)), 0.0
    accelerate, brake = math.atanh(peak / v) / k, math.atan(peak / v) / k
    return accelerate, cruise, brake, peak


@pytest.mark.parametrize("values", [
    {},
    {"thrust_fraction": 0.3, "speed_fraction": 0.99, "step": 20.0, "vehicle": "RRC"},
    {"thrust_fraction": 0.99, "speed_fraction": 0.5, "step": 2.0, "vehicle": "NEROV"},
    {"thrust_fraction": 0.6, "speed_fraction": 0.2, "step": 0.5, "vehicle": "SIRI"},
], ids=["default", "rrc-weak-thrust", "nerov-short", "siri-slow"])
def test_minimum_time_lab_shows_the_closed_form_move_and_follows_it(values):
    lab = labs.minimum_time_lab()
    for name, value in values.items():
        lab.controls[name].value = value
    v = lab.values
    vehicle = rl.get_vehicle(v["vehicle"])
    thrust, speed = v["thrust_fraction"] * vehicle.thrust_max, v["speed_fraction"] * vehicle.speed_max
    accelerate, cruise, brake, peak = _arcs_oracle(vehicle, v["step"], thrust, speed)
    move = lab.design.move
    assert move.phase_times == pytest.approx((accelerate, cruise, brake), rel=1e-9, abs=1e-9)
    assert move.kind == ("bang-cruise-bang" if cruise > 0 else "bang-bang")
    assert move.switch_times == pytest.approx(sorted({accelerate, accelerate + cruise}), rel=1e-9)
    full = _arcs_oracle(vehicle, v["step"], vehicle.thrust_max, vehicle.speed_max)
    assert lab.design.minimum_time == pytest.approx(sum(full[:3]), rel=1e-9)
    # the 2-DOF feedback on the exact model follows the move: its depth, peak speed and thrust are the move's
    run = lab.response
    z_move, _, _ = move.sample(run.t)
    assert np.max(np.abs(run.z - z_move)) < 1e-6 * v["step"]
    assert lab.metrics.peak_speed == pytest.approx(peak, rel=1e-6)
    assert lab.metrics.peak_thrust == pytest.approx(thrust, rel=1e-6)
    assert lab.metrics.saturated_fraction == 0.0 and lab.passed
    # it settles where the move enters the 2 % band
    assert move.sample(lab.metrics.settling_time)[0] == pytest.approx(0.98 * v["step"], rel=1e-5)
    html = lab.readout.value
    assert f"{lab.metrics.settling_time / lab.design.minimum_time:.3f}" in html
    assert f"T<sub>min</sub> = {sum(full[:3]):.2f} s" in html and f"T = {move.duration:.2f} s" in html
    assert ", ".join(f"{t:.2f}" for t in move.switch_times) + " s" in html and move.kind in html


def test_minimum_time_lab_every_control_over_its_range_gives_numbers():
    lab = labs.minimum_time_lab("NEROV")
    for name, widget in lab.controls.items():
        default = widget.value
        for value in _values(widget):
            widget.value = value
            assert lab.message == "" and len(lab.plant_metrics) == 1, (name, value, lab.message)
            html = lab.readout.value
            assert "nan" not in html.lower() and "inf" not in html
            assert lab.passed == (not rl.PAPER_SPECIFICATION.violations(lab.metrics))
        widget.value = default


@pytest.mark.parametrize("bad, message", [({"thrust_fraction": 1.0}, "thrust_fraction"),
                                          ({"thrust_fraction": 0.0}, "thrust_fraction"),
                                          ({"speed_fraction": float("nan")}, "speed_fraction"),
                                          ({"step": 0.0}, "step"), ({"vehicle": "ALVIN"}, "vehicle")])
def test_minimum_time_design_refuses_bad_values_naming_the_parameter(bad, message):
    with pytest.raises(ValueError, match=message):
        settings.MINIMUM_TIME_LAB.design(**{**settings.MINIMUM_TIME_LAB.defaults(), **bad})


def test_minimum_time_controls_follow_the_settings():
    lab = labs.minimum_time_lab("RRC")
    assert list(lab.controls) == [p.name for p in settings.MINIMUM_TIME_LAB.parameters]
    for p in settings.MINIMUM_TIME_LAB.parameters_for("RRC"):
        control = lab.controls[p.name]
        assert control.description == p.description
        if isinstance(control, widgets.FloatSlider):
            assert (control.min, control.max, control.step, control.value) == (p.low, p.high, p.step, p.default)
    assert lab.controls["vehicle"].value == "RRC" and lab.design.plants == (rl.RRC,)


# --- the robustness lab -------------------------------------------------------------------------------------------

def _true_plant_oracle(design, t_final):
    """The true plant under the design's thrust law, written out here and integrated by solve_ivp (DOP853, rtol
    1e-12): m z'' + c z'|z'| + d = clip(c_hat w|w| + m_hat r'' + k_error (r - z) + k_speed (r' - w) + k_i I)."""
    plant, force, law, ref = design.plants[1], design.disturbances[1], design.controller.law, design.reference
    if isinstance(ref, float):
        r = lambda t: (ref, 0.0, 0.0)   # noqa: E731
        breaks = [t_final]
    else:
        r = lambda t: (float(ref(t)), float(ref.rate(t)), float(ref.acceleration(t)))   # noqa: E731
        breaks = [b for b in ref.breaks if 0 < b < t_final] + [t_final]

    def rhs(t, y):
        z, w, integral = y
        rz, rw, ra = r(t)
        command = law.c_hat * w * abs(w) + law.m_hat * ra + law.k_error * (rz - z) + law.k_speed * (rw - w) \
            + law.k_integral * integral
        u = min(max(command, -plant.thrust_max), plant.thrust_max)
        return [w, (u - plant.drag * w * abs(w) - force) / plant.mass, rz - z]

    t, z, w, y0, start = [], [], [], [0.0, 0.0, 0.0], 0.0
    for end in breaks:   # one piece per arc of the reference, so no step straddles a jump of r''
        sol = solve_ivp(rhs, (start, end), y0, method="DOP853", rtol=1e-12, atol=1e-12, max_step=0.05)
        t += list(sol.t)
        z += list(sol.y[0])
        w += list(sol.y[1])
        y0, start = sol.y[:, -1], end
    return np.array(t), np.array(z), np.array(w)


@pytest.mark.parametrize("values", [
    {},
    {"design": "LQR", "mass_factor": 1.2, "drag_factor": 1.3, "disturbance": -2.0},
    {"design": "PID", "mass_factor": 0.6, "drag_factor": 0.5, "disturbance": 1.5, "vehicle": "RRC"},
    {"design": "2-DOF", "mass_factor": 1.4, "drag_factor": 0.5, "disturbance": 2.0, "step": 5.0},
], ids=["default-pp", "lqr-heavy", "rrc-pid-light", "two-dof-corner"])
def test_robustness_lab_runs_the_book_design_on_the_true_plant(values):
    lab = labs.robustness_lab()
    for name, value in values.items():
        lab.controls[name].value = value
    v = lab.values
    vehicle = rl.get_vehicle(v["vehicle"])
    expected = settings.book_design(vehicle, v["design"])
    assert lab.controller.law == expected.law and lab.design.plants[0] is vehicle
    plant = lab.design.plants[1]
    assert (plant.mass, plant.drag) == pytest.approx((v["mass_factor"] * vehicle.mass, v["drag_factor"] * vehicle.drag))
    assert lab.design.disturbances == (0.0, v["disturbance"])
    t, z, w = _true_plant_oracle(lab.design, lab.t_final)
    m = lab.plant_metrics[1]
    assert m.peak_speed == pytest.approx(np.max(np.abs(w)), rel=1e-4)
    assert m.overshoot_pct == pytest.approx(max(0.0, 100 * (np.max(z) / v["step"] - 1)), abs=0.01)
    assert m.steady_state_error == pytest.approx(v["step"] - z[-1], abs=1e-6)
    verdicts = [not rl.PAPER_SPECIFICATION.violations(x) for x in lab.plant_metrics]
    assert lab.passed == all(verdicts)
    html = lab.readout.value
    assert html.count("meets the paper's specification") == sum(verdicts)
    assert f"(mass &times;{v['mass_factor']:g}, drag &times;{v['drag_factor']:g})" in html
    for x in lab.plant_metrics:
        assert f"{x.overshoot_pct:.2f} %" in html


def test_robustness_lab_flc_settles_short_by_the_disturbance_over_its_spring():
    """Chapter 9: at rest the FLC alone answers a constant force d only with k_error = m_hat lam**2, e = d/k_error."""
    lab = labs.robustness_lab()
    for name, value in (("design", "FLC"), ("mass_factor", 1.0), ("drag_factor", 1.0), ("disturbance", 4.0)):
        lab.controls[name].value = value
    k_error = rl.SIRI.mass * lab.controller.lam**2
    assert lab.plant_metrics[1].steady_state_error == pytest.approx(4.0 / k_error, rel=1e-4)
    assert lab.plant_metrics[0].steady_state_error == pytest.approx(0.0, abs=1e-6)


def test_robustness_lab_every_control_over_its_range_gives_numbers():
    lab = labs.robustness_lab()
    for name, widget in lab.controls.items():
        default = widget.value
        for value in _values(widget) if name != "design" else list(widget.options):
            widget.value = value
            assert lab.message == "" and len(lab.plant_metrics) == 2, (name, value, lab.message)
            html = lab.readout.value
            assert "nan" not in html.lower()
            assert lab.passed == (not any(rl.PAPER_SPECIFICATION.violations(m) for m in lab.plant_metrics))
        widget.value = default


@pytest.mark.parametrize("bad, message", [({"design": "MPC"}, "design"), ({"mass_factor": 0.0}, "mass_factor"),
                                          ({"drag_factor": -1.0}, "drag_factor"),
                                          ({"disturbance": 1e3}, "disturbance"), ({"step": 0.0}, "step")])
def test_robustness_design_refuses_bad_values_naming_the_parameter(bad, message):
    with pytest.raises(ValueError, match=message):
        settings.ROBUSTNESS_LAB.design(**{**settings.ROBUSTNESS_LAB.defaults(), **bad})
        text = TextPath((0, 0), widget.description, size=1, prop=font).get_extents().width
        assert text + 0.5 <= float(width.removesuffix("em")), f"{lab.name}: {name!r} label cut off"
        if isinstance(widget, (widgets.FloatSlider, widgets.FloatLogSlider, widgets.SelectionSlider)):
            assert float(widget.layout.width.removesuffix("em")) - float(width.removesuffix("em")) >= 20


# --- the sliding mode lab (chapter 11) ------------------------------------------------------------------------------

def test_sliding_mode_lab_at_the_designs_own_numbers_is_rovlibs_sliding_mode():
    # at lambda and K0 of smc.sliding_mode's design, the lab's controller is that design
    for vehicle in rl.VEHICLES.values():
        design = rl.smc.sliding_mode(vehicle)
        gain = design.disturbance_max + design.eta * design.mass_max
        lab = settings.smc_controller(vehicle, design.lam, gain, design.boundary_layer, 0.2, 0.3)
        for name in ("lam", "cruise_speed", "boundary_layer", "eta", "k_integral", "disturbance_max"):
            assert getattr(lab, name) == pytest.approx(getattr(design, name), rel=1e-12), name
        assert lab.mass_range == pytest.approx(design.mass_range) and lab.drag_range == pytest.approx(design.drag_range)


def test_sliding_mode_lab_runs_both_designs_on_the_true_plant_with_the_same_noise():
    lab = labs.sliding_mode_lab()
    lab.controls["mass_factor"].value = 1.2
    lab.controls["drag_factor"].value = 0.7
    plant = rl.mismatched_plant(rl.SIRI, 1.2, 0.7)
    smc = settings.smc_controller(rl.SIRI, 0.73, 10.5, 0.03, 0.2, 0.3)
    # the SMC run is rl.smc.simulate_smc's, the comparison the 2-DOF lab's design at its default margins
    expected = rl.smc.simulate_smc(plant, smc, 8.0, 200.0, sample_time=0.1, noise_std=0.02, seed=1)
    np.testing.assert_allclose(lab.responses[0].z, expected.z, rtol=1e-12, atol=1e-12)
    move = twodof.shaped_move(rl.SIRI, 8.0, 0.1, 0.1)
    comparison = rl.simulate(plant, twodof.two_dof_controller(rl.SIRI), move.as_reference(), 200.0,
                             sample_time=0.1, noise_std=0.02, seed=1)
    np.testing.assert_allclose(lab.responses[1].z, comparison.z, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(lab.responses[0].z_measured - lab.responses[0].z,
                               lab.responses[1].z_measured - lab.responses[1].z, rtol=0, atol=1e-14)
    assert lab.passed == all(not lab.specification.violations(m) for m in lab.plant_metrics)


def test_sliding_variable_is_the_speed_minus_the_capped_surface_speed():
    lab = labs.sliding_mode_lab()
    run, smc = lab.responses[0], lab.controller
    v = smc.lam * (run.r - run.z_measured) + smc.k_integral * run.integral
    w_des = np.clip(v, -smc.cruise_speed, smc.cruise_speed)
    np.testing.assert_allclose(lab.sliding.s, run.w - w_des, rtol=0, atol=1e-12)
    inside = np.abs(run.w - w_des) <= smc.boundary_layer
    assert lab.sliding.reach_time == run.t[np.argmax(inside)]
    late = run.t >= 100.0
    assert lab.sliding.thrust_std[0] == pytest.approx(np.std(run.u[late]), rel=1e-12)
    assert "Sliding variable" in lab.readout.value and "chattering" in lab.readout.value


def test_sliding_mode_lab_chatters_with_a_thin_layer_and_noise_and_not_without_noise():
    lab = labs.sliding_mode_lab()
    lab.controls["noise_std"].value = 0.0
    quiet = lab.sliding.thrust_std[0]
    lab.controls["noise_std"].value = 0.02
    noisy = lab.sliding.thrust_std[0]
    lab.controls["boundary_layer"].value = 0.3
    thick = lab.sliding.thrust_std[0]
    assert quiet < 1e-3 < thick < noisy


@pytest.mark.parametrize("name, value, message", [("gain", 5.0, "gain must exceed eta m_max"),
                                                  ("boundary_layer", 0.3, "boundary_layer must be below")])
def test_sliding_mode_lab_infeasible_settings_say_why_and_recover(name, value, message):
    lab = labs.sliding_mode_lab("RRC")
    lab.controls[name].value = value
    assert lab.message.startswith("Infeasible setting") and message in lab.message and not lab.plant_metrics
    assert message in lab.readout.value
    lab.controls[name].value = lab.settings.defaults()[name]
    assert lab.message == "" and len(lab.plant_metrics) == 2


# --- the real vehicle lab (chapter 10) ------------------------------------------------------------------------------

def test_real_vehicle_lab_runs_simulate_estimated_and_simulate_thruster():
    lab = labs.real_vehicle_lab()
    pp = rl.book_designs(rl.SIRI)["PP"]
    # the default: PP at 10 Hz, 2 cm of noise, the Kalman speed, an ideal thruster: rovlib.digital's estimated loop
    expected = rl.digital.simulate_estimated(rl.SIRI, pp, 8.0, 200.0, sample_time=0.1, noise_std=0.02,
                                             estimator="kalman", seed=1)
    np.testing.assert_allclose(lab.response.z, expected.z, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(lab.estimated.estimate.z, expected.z_measured, rtol=1e-12, atol=1e-12)
    # exact depth and speed through a lagging thruster with a deadband: rovlib.digital's thruster loop, 1800 s
    for name, value in (("noise_std", 0.0), ("estimator", "measured"), ("lag", 0.5), ("deadband", 1.0)):
        lab.controls[name].value = value
    expected = rl.digital.simulate_thruster(rl.SIRI, pp, 8.0, 1800.0, sample_time=0.1, deadband=1.0, lag=0.5)
    np.testing.assert_allclose(lab.response.z, expected.z, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(lab.response.u, expected.u, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(lab.estimated.estimate.w, lab.response.w)   # the speed is measured
    assert lab.estimated.estimate.u == pytest.approx(np.clip(expected.u_cmd, -rl.SIRI.thrust_max,
                                                             rl.SIRI.thrust_max))


def test_real_vehicle_lab_difference_speed_is_the_backward_difference_of_the_measured_depth():
    lab = labs.real_vehicle_lab()
    lab.controls["estimator"].value = "difference"
    view, run = lab.estimated.estimate, lab.response
    np.testing.assert_allclose(view.z, run.z_measured, rtol=0, atol=1e-15)
    np.testing.assert_allclose(view.w[1:], np.diff(view.z) / 0.1, rtol=1e-9, atol=1e-12)
    assert view.w[0] == 0.0
    # the depth read is the depth plus rovlib's seeded noise
    np.testing.assert_allclose(view.z - run.z, rl.Sensor(0.02, 1).depth_noise(len(run.t)), rtol=0, atol=1e-14)


def test_real_vehicle_lab_marks_the_deadbands_limit_cycle_and_the_flcs_offset():
    lab = labs.real_vehicle_lab()
    for name, value in (("noise_std", 0.0), ("deadband", 1.0), ("lag", 0.5)):
        lab.controls[name].value = value
    lab.controls["design"].value = "PP, integral pole -0.01"
    expected = rl.limit_cycle(lab.response, 600.0)
    cycle = lab.estimated.cycle
    assert cycle is not None and cycle.period == pytest.approx(expected.period) and cycle.cycles >= 1
    assert "Limit cycle" in lab.message and "Limit cycle: period" in lab.readout.value
    # the FLC alone has no integral: no cycle, but an offset of the order of deadband / k_error (chapter 10: the
    # vehicle coasts on once its command is inside the deadband), far outside the specification's 1 cm
    lab.controls["design"].value = "FLC"
    flc = rl.book_designs(rl.SIRI)["FLC"]
    assert lab.estimated.cycle is None and "No limit cycle" in lab.readout.value
    offset = abs(8.0 - lab.response.z[-1])
    assert 0.5 < offset / (1.0 / flc.law.k_error) < 1.5 and offset > 0.01
    # with noise no cycle is measured (noise adds crossings of its own)
    lab.controls["design"].value = "PP, integral pole -0.01"
    lab.controls["noise_std"].value = 0.002
    assert lab.estimated.cycle is None and lab.t_final == settings.RV_T_FINAL_NOISY


def test_real_vehicle_design_refuses_bad_values_naming_the_parameter():
    values = settings.REAL_VEHICLE_LAB.defaults()
    with pytest.raises(ValueError, match="estimator must be"):
        settings.REAL_VEHICLE_LAB.design(**{**values, "estimator": "psychic"})
    with pytest.raises(ValueError, match="design must be one of"):
        settings.REAL_VEHICLE_LAB.design(**{**values, "design": "PD"})
