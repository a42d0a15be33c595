"""rovlib.plotting: each figure draws exactly the data and limits it is given, and importing it changes nothing.

The responses are built from the FLC's analytic step response, so what each line should hold is known without the
code under test.
"""

import math
import os
import subprocess
import sys

import matplotlib.pyplot as plt
import numpy as np
import pytest

import rovlib as rl
from rovlib import plotting


@pytest.fixture
def analytic_response(make_response):
    """``(vehicle, lam, depth, t_final, dt) -> Response``: the exact FLC step ``e = r (1 + lam t) exp(-lam t)``.

    The thrust is what that path takes, ``m z'' + c z'|z'|``; the conftest builder clips it to the limit.
    """
    def build(vehicle, lam, depth, t_final=100.0, dt=0.5):
        t = np.arange(0.0, t_final + dt / 2, dt)
        z = depth * (1.0 - (1.0 + lam * t) * np.exp(-lam * t))
        w = depth * lam**2 * t * np.exp(-lam * t)
        u_cmd = vehicle.mass * depth * lam**2 * (1.0 - lam * t) * np.exp(-lam * t) + vehicle.drag * w * np.abs(w)
        return make_response(t, z, vehicle=vehicle, u_cmd=u_cmd, r=np.full_like(t, depth))
    return build


def test_importing_plotting_does_not_switch_the_backend():
    code = ("import matplotlib.pyplot as plt\n"
            "calls = []\n"
            "plt.switch_backend = lambda *args, **kwargs: calls.append(args)\n"
            "import rovlib.plotting\n"
            "assert not calls, calls\n"
            "print('ok')\n")
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"


def test_plot_response_draws_the_response_its_limits_and_the_saturated_times(analytic_response):
    vehicle, lam, depth = rl.SIRI, 0.5, 8.0      # initial demand m lam^2 r = 247 N > 96 N: saturates early
    response = analytic_response(vehicle, lam, depth, t_final=40.0, dt=0.1)
    figure = plotting.plot_response(response, title="t")
    lines = figure.lines
    for key, data in (("r", response.r), ("z", response.z), ("w", response.w), ("u", response.u)):
        np.testing.assert_array_equal(lines[key].get_xdata(), response.t)
        np.testing.assert_array_equal(lines[key].get_ydata(), data)
    assert [lines[k].get_ydata()[0] for k in ("w+", "w-", "u+", "u-")] == [
        vehicle.speed_max, -vehicle.speed_max, vehicle.thrust_max, -vehicle.thrust_max]
    # Saturated while m lam^2 r (1 - lam t) e^{-lam t} + c w^2 > thrust_max: the shading covers those times only.
    saturated = response.t[np.abs(response.u_cmd) > vehicle.thrust_max]
    assert saturated.size and saturated[0] == 0.0
    x = np.concatenate([path.vertices[:, 0] for path in lines["shade"].get_paths()])
    assert x.min() >= -0.05 - 1e-12 and x.max() <= saturated[-1] + 0.05 + 1e-12
    bottom, top = figure.axes[0].get_ylim()
    assert bottom > top   # depth points down


def test_update_replaces_the_data_and_applies_the_limits(analytic_response):
    figure = plotting.plot_response(analytic_response(rl.SIRI, 0.1, 8.0))
    other = analytic_response(rl.RRC, 0.2, 3.0, t_final=60.0)
    limits = ((0.0, 60.0), (4.0, -0.5), (-0.3, 0.3), (-80.0, 80.0))
    figure.update(other, limits)
    np.testing.assert_array_equal(figure.lines["z"].get_ydata(), other.z)
    np.testing.assert_array_equal(figure.lines["u"].get_ydata(), other.u)
    assert figure.lines["w+"].get_ydata()[0] == rl.RRC.speed_max
    assert figure.lines["u-"].get_ydata()[0] == -rl.RRC.thrust_max
    assert tuple(figure.axes[0].get_xlim()) == (0.0, 60.0)
    for ax, expected in zip(figure.axes, limits[1:]):
        assert tuple(ax.get_ylim()) == expected


def test_plot_responses_overlays_each_response_and_checks_its_arguments(analytic_response):
    runs = [analytic_response(rl.NEROV, lam, 8.0) for lam in (0.05, 0.1, 0.2)]
    figure = plotting.plot_responses(runs, ["a", "b", "c"])
    depth_lines = {line.get_label(): line for line in figure.axes[0].get_lines()}
    for label, run in zip("abc", runs):
        np.testing.assert_array_equal(depth_lines[label].get_ydata(), run.z)
    with pytest.raises(ValueError, match="same length"):
        plotting.plot_responses(runs, ["a"])
    with pytest.raises(ValueError, match="non-empty"):
        plotting.plot_responses([], [])


def test_zn_tangent_crosses_zero_at_L_and_the_gain_at_L_plus_T():
    # Oracle: for (1/m)/(s + lam)^2 the tangent at the inflection (t = 1/lam) gives L = (3 - e)/lam,
    # T = e/lam and K = 1/(m lam^2).
    vehicle, lam = rl.RRC, 0.1
    L, T, K = (3 - math.e) / lam, math.e / lam, 1 / (vehicle.mass * lam**2)
    fig = plotting.plot_zn_tangent(rl.ziegler_nichols(vehicle, lam))
    step, tangent = fig.axes[0].get_lines()[:2]
    np.testing.assert_allclose(tangent.get_xdata(), [L, L + T], rtol=1e-4)
    np.testing.assert_allclose(tangent.get_ydata(), [0.0, K], atol=1e-4 * K)
    t, y = step.get_xdata(), step.get_ydata()
    exact = K * (1 - (1 + lam * t) * np.exp(-lam * t))
    np.testing.assert_allclose(y, exact, atol=1e-6 * K)


def test_plot_poles_puts_each_marker_at_its_pole():
    poles = {"pair": [-0.1 + 0.2j, -0.1 - 0.2j], "real": [-0.5]}
    fig = plotting.plot_poles(poles)
    markers = {line.get_label(): line for line in fig.axes[0].get_lines()}
    for label, values in poles.items():
        np.testing.assert_array_equal(markers[label].get_xdata(), np.real(values))
        np.testing.assert_array_equal(markers[label].get_ydata(), np.imag(values))


def test_plot_open_loop_draws_speeds_terminal_speeds_and_limits():
    responses = [rl.simulate(v, rl.OpenLoop(v.thrust_max), 0.0, 30.0) for v in rl.VEHICLES.values()]
    fig = plotting.plot_open_loop(responses)
    lines = fig.axes[0].get_lines()
    assert len(lines) == 3 * len(responses)
    for k, (response, vehicle) in enumerate(zip(responses, rl.VEHICLES.values())):
        speed, terminal, limit = lines[3 * k: 3 * k + 3]
        np.testing.assert_array_equal(speed.get_ydata(), response.w)
        assert terminal.get_ydata()[0] == pytest.approx(math.sqrt(vehicle.thrust_max / vehicle.drag))
        assert limit.get_ydata()[0] == vehicle.speed_max
    with pytest.raises(ValueError, match="responses"):
        plotting.plot_open_loop([])


def test_plot_metric_sweep_shows_the_metrics_it_is_given(analytic_response):
    lams = (0.05, 0.1, 0.2)
    metrics = [rl.step_metrics(analytic_response(rl.SIRI, lam, 8.0, t_final=200.0, dt=0.05)) for lam in lams]
    fig = plotting.plot_metric_sweep(lams, metrics, xlabel="λ [1/s]", thrust_max=rl.SIRI.thrust_max)
    settling, overshoot, thrust, saturated = (ax.get_lines()[0] for ax in fig.axes)
    np.testing.assert_allclose(settling.get_ydata(), [rl.critically_damped_settling_time(lam) for lam in lams],
                               atol=0.06)
    np.testing.assert_array_equal(settling.get_xdata(), lams)
    np.testing.assert_allclose(overshoot.get_ydata(), 0.0, atol=1e-9)
    np.testing.assert_allclose(thrust.get_ydata(), [m.peak_thrust for m in metrics])
    assert fig.axes[2].get_lines()[1].get_ydata()[0] == rl.SIRI.thrust_max
    with pytest.raises(ValueError):
        plotting.plot_metric_sweep([1.0], [], xlabel="x")


def test_plot_tracking_has_one_column_per_vehicle(analytic_response):
    runs = {name: {"slow": analytic_response(v, 0.05, 8.0), "fast": analytic_response(v, 0.1, 8.0)}
            for name, v in (("SIRI", rl.SIRI), ("RRC", rl.RRC))}
    fig = plotting.plot_tracking(runs)
    assert len(fig.axes) == 4
    depth_rrc = {line.get_label(): line for line in fig.axes[1].get_lines()}
    np.testing.assert_array_equal(depth_rrc["fast"].get_ydata(), runs["RRC"]["fast"].z)
    thrust_limits = [line.get_ydata()[0] for line in fig.axes[3].get_lines()[2:]]
    assert thrust_limits == [rl.RRC.thrust_max, -rl.RRC.thrust_max]
    with pytest.raises(ValueError):
        plotting.plot_tracking({})


def test_block_diagram_labels_every_signal():
    fig = plotting.plot_block_diagram()
    texts = {text.get_text() for text in fig.axes[0].texts}
    assert {"r", "v", "u", "z", "$u_{FL}$", "+"} <= texts


def test_plot_margin_frontier_draws_the_margins_and_ratios_it_is_given():
    from types import SimpleNamespace

    designs = [SimpleNamespace(thrust_margin=t, speed_margin=s, settling_ratio=r)
               for t, s, r in ((0.0, 0.11, 1.08), (0.25, 0.09, 1.07), (0.5, 0.05, 1.05))]
    fig = plotting.plot_margin_frontier(designs, best=designs[2], search_cap=0.5, title="t")
    left, right = fig.axes
    frontier = [line for line in left.lines if line.get_label() == "smallest feasible speed margin"][0]
    np.testing.assert_array_equal(frontier.get_xdata(), [0.0, 0.25, 0.5])
    np.testing.assert_array_equal(frontier.get_ydata(), [0.11, 0.09, 0.05])
    ratios = [line for line in right.lines if line.get_label().startswith("worst")][0]
    np.testing.assert_array_equal(ratios.get_ydata(), [1.08, 1.07, 1.05])
    star = [line for line in right.lines if line.get_label() == "fastest design"][0]
    assert (star.get_xdata()[0], star.get_ydata()[0]) == (0.5, 1.05)
    cap = [line for line in left.lines if line.get_label() == "end of the search"][0]
    assert cap.get_xdata()[0] == 0.5
    plt.close(fig)
    with pytest.raises(ValueError, match="frontier must be a non-empty"):
        plotting.plot_margin_frontier([])
