"""Robustness atlas: step metrics of fixed designs over a grid of true/model mass and drag ratios.

Each design keeps the model it was designed on; the true plant's mass and drag are the model's times a ratio.
`robustness_atlases` runs every design on every grid point in one `simulate_batch` call, and `plot_atlas` draws
the maps. The module computes the maps; the figure function only draws what it is given.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np

from ._validate import MAX_ITEMS, distance as check_distance, finite_array, grid_size, instance, number, positive
from .batch import MAX_BATCH_STEPS, MAX_BATCH_WORK, simulate_batch
from .laws import Controller
from .plotting import COLORS, STYLE
from .specification import PAPER_SPECIFICATION, Clause, Specification
from .vehicles import FACTOR_RANGE, Vehicle, mismatched_plant

__all__ = ["Atlas", "robustness_atlases", "plot_atlas"]


@dataclass(frozen=True)
class Atlas:
    """Step metrics of one design over a mass x drag grid of true/model ratios.

    Attributes
    ----------
    name : str
        The design's name.
    model : Vehicle
        The vehicle the design was made for (ratio 1, 1).
    mass_ratios, drag_ratios : ndarray
        True/model ratios of mass (rows) and drag (columns).
    overshoot_pct, settling_time, peak_speed, saturated_fraction, steady_state_error : ndarray
        Metrics, shape ``(len(mass_ratios), len(drag_ratios))``; settling time NaN where not settled [%, s, m/s,
        fraction, m].
    met : ndarray of bool
        Whether the specification holds at each grid point.
    failures : ndarray of object
        At each grid point, the tuple of `rovlib.Clause` it breaks, in the order of `rovlib.Clause`; empty where
        `met`.
    """

    name: str
    model: Vehicle
    mass_ratios: np.ndarray
    drag_ratios: np.ndarray
    overshoot_pct: np.ndarray
    settling_time: np.ndarray
    peak_speed: np.ndarray
    saturated_fraction: np.ndarray
    steady_state_error: np.ndarray
    met: np.ndarray
    failures: np.ndarray

    def failed_clauses(self) -> tuple[Clause, ...]:
        """The clauses broken anywhere on the grid, in the order of `rovlib.Clause`."""
        broken = {clause for point in self.failures.flat for clause in point}
        return tuple(c for c in Clause if c in broken)

    def worst(self, metric: str) -> tuple[float, float, float]:
        """Largest value of `metric` on the grid and where: ``(value, mass_ratio, drag_ratio)``.

        An unsettled run counts as an infinite settling time.
        """
        values = getattr(self, metric)
        values = np.where(np.isnan(values), np.inf, values) if metric == "settling_time" else values
        i, j = np.unravel_index(np.argmax(values), values.shape)
        return float(values[i, j]), float(self.mass_ratios[i]), float(self.drag_ratios[j])


_BATCH_DT = 0.1
"""Grid of the batch's metrics [s] (`rovlib.simulate_batch`'s default)."""


def _clauses(violations) -> tuple[Clause, ...]:
    broken = {v.clause for v in violations}
    return tuple(c for c in Clause if c in broken)


def robustness_atlases(designs: Mapping[str, object], mass_ratios, drag_ratios, *, depth: float = 8.0,
                       t_final: float = 200.0, disturbance: float = 0.0, specification=None) -> dict[str, Atlas]:
    """Run every design over a grid of true/model mass and drag ratios, in one batch.

    Parameters
    ----------
    designs : mapping of str to Controller
        Named controllers; each keeps its own model.
    mass_ratios, drag_ratios : array_like
        True/model ratios of mass and drag, each in `rovlib.vehicles.FACTOR_RANGE`; at most 10 000 pairs.
    depth : float, optional
        Step depth, of size in [1e-9, 1e5] m; default 8.
    t_final : float, optional
        Run length, > 0 [s], at most `rovlib.batch.MAX_BATCH_STEPS` steps of the batch's 0.1 s; default 200. The
        runs (designs times grid points) times their steps may be at most `rovlib.batch.MAX_BATCH_WORK`.
    disturbance : float, optional
        Constant disturbance force on every run [N]; default 0.
    specification : Specification, optional
        What `Atlas.met` checks; default `rovlib.PAPER_SPECIFICATION`.

    Returns
    -------
    dict of str to Atlas

    Raises
    ------
    ValueError
        If `designs` is empty, a ratio is out of range, or `depth`, `t_final` or `disturbance` is.
    TypeError
        If `designs` is not a mapping of names to Controllers, or `specification` is not a Specification.
    """
    instance("designs", designs, Mapping, "a mapping of names to Controllers, e.g. {'FLC': controller}")
    if len(designs) == 0:
        raise ValueError("designs must name at least one controller")
    for name, controller in designs.items():
        instance(f"designs[{name!r}]", controller, Controller, "a Controller")
    masses = finite_array("mass_ratios", mass_ratios, ravel=True)
    drags = finite_array("drag_ratios", drag_ratios, ravel=True)
    low, high = FACTOR_RANGE
    for name, ratios in (("mass_ratios", masses), ("drag_ratios", drags)):
        if ratios.size == 0 or np.any(ratios < low) or np.any(ratios > high):
            raise ValueError(f"{name} must be non-empty, each in [{low:g}, {high:g}]; got {ratios.tolist()}")
    depth = check_distance("depth", depth, signed=True)
    t_final = positive("t_final", t_final, "s")
    grid_size("t_final", t_final / _BATCH_DT, f"the batch steps every {_BATCH_DT} s; shorten t_final",
              MAX_BATCH_STEPS)
    if masses.size * drags.size > MAX_ITEMS:
        raise ValueError(f"mass_ratios, drag_ratios: a grid of {masses.size} x {drags.size} ratios is more than the "
                         f"limit of {MAX_ITEMS:,} points a design")
    runs = len(designs) * masses.size * drags.size
    if runs * t_final / _BATCH_DT > MAX_BATCH_WORK:
        raise ValueError(f"designs, mass_ratios, drag_ratios, t_final: {runs:,} runs of {t_final / _BATCH_DT:,.0f} "
                         f"steps of {_BATCH_DT} s are more than the limit of {MAX_BATCH_WORK:,} run-steps; use a "
                         f"coarser grid or shorter runs")
    disturbance = number("disturbance", disturbance, "N")
    spec = PAPER_SPECIFICATION if specification is None else instance("specification", specification, Specification,
                                                                      "a Specification or None")
    plants, controllers = [], []
    for controller in designs.values():
        for a in masses:
            for b in drags:
                plants.append(mismatched_plant(controller.model, float(a), float(b)))
                controllers.append(controller)
    batch = simulate_batch(plants, controllers, depth, t_final, disturbance=disturbance, dt=_BATCH_DT,
                           output_dt=t_final, band=spec.band, hold=spec.hold)
    metrics = batch.metrics()
    broken = [_clauses(violations) for violations in metrics.violations(spec)]
    met = np.array([not b for b in broken], dtype=bool)
    failures = np.empty(len(broken), dtype=object)
    failures[:] = broken
    shape = (len(designs), len(masses), len(drags))
    atlases = {}
    for k, (name, controller) in enumerate(designs.items()):
        def grid(values):
            return np.asarray(values).reshape(shape)[k]
        atlases[name] = Atlas(
            name=name, model=controller.model, mass_ratios=masses, drag_ratios=drags,
            overshoot_pct=grid(metrics.overshoot_pct), settling_time=grid(metrics.settling_time),
            peak_speed=grid(metrics.peak_speed), saturated_fraction=grid(metrics.saturated_fraction),
            steady_state_error=grid(metrics.steady_state_error), met=grid(met), failures=grid(failures))
    return atlases


_PANELS = {
    # label, colour map, limit drawn as a contour, top of the colour scale
    "overshoot_pct": ("overshoot [%]", "viridis", 1.0, lambda finite, atlas: 10.0),
    "settling_time": ("settling time [s]", "cividis", None, lambda finite, atlas: 3.0 * np.median(finite)),
    "peak_speed": ("peak speed [m/s]", "magma", "speed_max", lambda finite, atlas: 2.0 * atlas.model.speed_max),
}


def plot_atlas(atlases: Sequence[Atlas], metrics: Sequence[str] = tuple(_PANELS), *, title: str | None = None):
    """Maps of metrics over the mass x drag grid: one row per metric, one column per design.

    Each row shares one colour scale, capped so that a few runaway runs do not wash out the rest: overshoot at
    10 %, peak speed at twice the speed limit, settling time at three times its median (values beyond show in
    the top colour; unsettled runs are left white). The specification's limit (1 % overshoot, the speed limit) is
    drawn as a dashed contour, the nominal point (1, 1) as a white cross, and the grid points that fail the
    specification are hatched.

    Parameters
    ----------
    atlases : sequence of Atlas
        The designs to show, in order.
    metrics : sequence of str, optional
        Any of ``"overshoot_pct"``, ``"settling_time"``, ``"peak_speed"``; default all three.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If `atlases` or `metrics` is empty or a metric is unknown.
    TypeError
        If `atlases` is not a sequence of Atlas, `metrics` not a sequence of names, or `title` not a string.
    """
    if isinstance(atlases, (str, bytes, Atlas, Mapping)) or not hasattr(atlases, "__iter__"):
        raise TypeError(f"atlases must be a sequence of Atlas; got {atlases!r} ({type(atlases).__name__})")
    atlases = tuple(atlases)
    if len(atlases) == 0:
        raise ValueError("atlases must not be empty")
    if isinstance(metrics, (str, bytes, Mapping)) or not hasattr(metrics, "__iter__"):
        raise TypeError(f"metrics must be a sequence of names among {sorted(_PANELS)}; got {metrics!r}")
    metrics = tuple(metrics)
    if len(metrics) == 0:
        raise ValueError(f"metrics must name at least one of {sorted(_PANELS)}")
    for metric in metrics:
        if metric not in _PANELS:
            raise ValueError(f"metrics must be among {sorted(_PANELS)}; got {metric!r}")
    if title is not None:
        instance("title", title, str, "a string or None")
    for i, atlas in enumerate(atlases):
        instance(f"atlases[{i}]", atlas, Atlas, "an Atlas (from robustness_atlases)")
    with plt.rc_context({**STYLE, "axes.grid": False}):
        fig, axes = plt.subplots(len(metrics), len(atlases), figsize=(2.1 * len(atlases) + 1.2,
                                 2.0 * len(metrics) + 0.6), sharex=True, sharey=True, layout="constrained",
                                 squeeze=False)
    for row, metric in enumerate(metrics):
        label, cmap, limit, top = _PANELS[metric]
        values = [getattr(a, metric) for a in atlases]
        finite = np.concatenate([v[np.isfinite(v)] for v in values])
        low = float(finite.min()) if finite.size else 0.0
        high = max(min(float(finite.max()), top(finite, atlases[0])), low + 1e-9) if finite.size else 1.0
        for col, (atlas, value) in enumerate(zip(atlases, values)):
            ax = axes[row, col]
            mesh = ax.pcolormesh(atlas.drag_ratios, atlas.mass_ratios, value, cmap=cmap, vmin=low, vmax=high,
                                 shading="nearest")
            level = atlas.model.speed_max if limit == "speed_max" else limit
            surface = min(value.shape) >= 2          # a contour needs a grid of at least 2 x 2
            if surface and level is not None and np.nanmin(value) < level < np.nanmax(value):
                ax.contour(atlas.drag_ratios, atlas.mass_ratios, value, levels=[level], colors="white",
                           linestyles="--", linewidths=1.2)
            if surface:
                ax.contourf(atlas.drag_ratios, atlas.mass_ratios, (~atlas.met).astype(float), levels=[0.5, 1.5],
                            colors="none", hatches=["///"])
            ax.plot(1.0, 1.0, marker="+", color="white", markersize=10, markeredgewidth=2)
            if row == 0:
                ax.set_title(atlas.name, fontsize=10)
            if row == len(metrics) - 1:
                ax.set_xlabel("true/model drag")
            if col == 0:
                ax.set_ylabel("true/model mass")
        extend = "max" if finite.size and finite.max() > high else "neither"
        fig.colorbar(mesh, ax=axes[row, :], label=label, shrink=0.9, extend=extend)
    if title:
        fig.suptitle(title, fontsize=11, color=COLORS[-1])
    return fig
