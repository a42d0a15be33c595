// The static labs' plots: the uPlot panels (depth, speed, thrust; the sliding variable's), their axes, which
// widen and never shrink while controls move, the runs aligned on one time axis, the theme's colours, the printed
// figure, and the plots' names for a screen reader.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {fixed, shownNumber} from "./format.js";
import {element} from "./dom.js";

const NICE = [1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10];

/** Smallest round number (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten) >= value > 0. */
export function niceUp(value) {
  const exponent = Math.floor(Math.log10(value)), mantissa = value / 10 ** exponent;
  return NICE.find(n => n >= mantissa * (1 - 1e-12)) * 10 ** exponent;
}

/** Height of a plot [px] of a given width, its axes included: 230 (a data height of 165 px); on a phone 150, or
 *  120 in a lab of `count` > 3 plots (the sliding mode lab), so that a lab stays within 1.3 screens. */
export function plotHeight(width, count = 3) {
  return width >= 380 ? 230 : count > 3 ? 120 : 150;
}

export function watchTheme(charts) {
  // the theme's colour-mode switch sets data-theme on <html>: redraw with the new ink, and restyle the legend
  // markers, which uPlot colours once
  const repaint = () => {
    for (const chart of charts) {
      const rows = [...chart.root.querySelectorAll(".u-legend .u-series")];
      chart.series.forEach((series, i) => {
        // the legend's rows, found by their labels (uPlot writes no row for the x series here)
        const row = rows.find(r => r.querySelector(".u-label")?.textContent === series.label);
        const marker = row && row.querySelector(".u-marker");
        if (i > 0 && marker && series.width > 0) marker.style.borderColor = series.stroke(chart, i);
      });
      chart.redraw(false, true);
    }
  };
  if (typeof MutationObserver !== "undefined") {
    new MutationObserver(repaint).observe(document.documentElement, {attributes: true, attributeFilter: ["data-theme"]});
  }
  repaint();
}

export function printable(root, charts) {
  // Printed, a lab is its figure at the current setting: each plot's canvas as an image that scales to the paper
  // (the sliders are hidden by page.css's print rules), with a line saying where the live lab is.
  window.addEventListener("beforeprint", () => {
    for (const chart of charts) {
      if (chart.rovTarget && chart.rovTarget.classList.contains("rov-lab-print-skip")) continue;
      const wrap = chart.root.querySelector(".u-wrap");
      const image = element("img", {class: "rov-lab-print-figure", alt: "", src: chart.ctx.canvas.toDataURL()});
      wrap.after(image);
    }
    root.classList.add("rov-lab-printing");
  });
  window.addEventListener("afterprint", () => {
    root.classList.remove("rov-lab-printing");
    for (const image of root.querySelectorAll(".rov-lab-print-figure")) image.remove();
  });
}

export function limitsFor(responses, vehicle, tFinal) {
  // Axes that move as little as possible (as rovlib's lab figure): speed and thrust fixed per vehicle, depth
  // from the surface to the next round depth below the deepest point of any run (at most five steps).
  const response = responses[0];
  const step = Math.abs(response.r[response.r.length - 1]) || 1;
  let deepest = step, highest = 0;
  for (const run of responses) {
    for (const z of run.z) { if (z > deepest) deepest = z; if (-z > highest) highest = -z; }
  }
  const zHigh = Math.min(niceUp(1.02 * deepest), niceUp(5 * step));
  const zLow = highest > 0.02 * step ? -Math.min(niceUp(1.02 * highest), niceUp(2 * step)) : 0;
  const terminal = Math.sqrt(vehicle.thrust_max / vehicle.drag);
  const wMax = 1.06 * Math.max(terminal, vehicle.speed_max), uMax = 1.12 * vehicle.thrust_max;
  const pad = 0.04 * (zHigh - zLow);
  return {x: [0, tFinal], z: [zLow - pad, zHigh + pad], w: [-wMax, wMax], u: [-uMax, uMax]};
}

/** Axis limits that never shrink: each of `fitted`'s [low, high] widened to hold `shown`'s (the limits drawn so
 *  far), so that moving a control keeps the axes still or widens them; null `shown` gives `fitted`. */
export function widenLimits(shown, fitted) {
  const out = {};
  for (const [key, [low, high]] of Object.entries(fitted)) {
    const old = shown && shown[key];
    out[key] = old ? [Math.min(old[0], low), Math.max(old[1], high)] : [low, high];
  }
  return out;
}

/** Tables [x, ...ys], each on its own ascending grid x, put on one grid: [x, ...every y], x the union of the grids
 *  and each y undefined where its table has no point (uPlot draws a line over undefined and breaks it only at null).
 *  Runs of one lab share the output grid, so one grid is usually a prefix of the other: then the union is the longer
 *  grid and no point is added. */
export function alignRuns(tables) {
  if (tables.length === 1) return tables[0];
  let longest = tables[0][0];
  for (const [x] of tables) if (x.length > longest.length) longest = x;
  const isPrefix = x => { for (let i = 0; i < x.length; i++) if (x[i] !== longest[i]) return false; return true; };
  if (tables.every(([x]) => isPrefix(x))) {
    const n = longest.length;
    const pad = y => { const out = Array.from(y); while (out.length < n) out.push(undefined); return out; };
    return [longest, ...tables.flatMap(([x, ...ys]) => ys.map(y => (x.length === n ? y : pad(y))))];
  }
  const grid = [...new Set(tables.flatMap(([x]) => Array.from(x)))].sort((a, b) => a - b);
  const at = new Map(grid.map((v, i) => [v, i]));
  return [grid, ...tables.flatMap(([x, ...ys]) => ys.map(y => {
    const out = new Array(grid.length).fill(undefined);
    for (let i = 0; i < x.length; i++) out[at.get(x[i])] = y[i];
    return out;
  }))];
}

/** How many series of a uPlot chart's data draw something: those with a finite value. */
export function drawnSeries(data) {
  return data.slice(1).filter(y => y && Array.prototype.some.call(y, v => typeof v === "number" && Number.isFinite(v)))
    .length;
}

/** The page's colour for a CSS custom property of the theme, read when a plot draws (light or dark mode). */
function themeColor(name, fallback) {
  const value = typeof getComputedStyle === "function"
    ? getComputedStyle(document.documentElement).getPropertyValue(name).trim() : "";
  return value || fallback;
}

const isDark = () => document.documentElement.dataset.theme === "dark";

// Ink for axes, tick labels and the reference line, a faint grid, and the limit lines: the theme's text colour and
// greys that keep 3:1 or more against the page in either mode.
const ink = () => themeColor("--pst-color-text-base", isDark() ? "#ced6dd" : "#222832");
const grid = () => (isDark() ? "rgba(206, 214, 221, 0.16)" : "rgba(0, 0, 0, 0.08)");

export function makeCharts(uPlot, container, palette, width, view, labels = null) {
  // view: {limits, thrustMax}, read by the scales' ranges and the saturation fill on every redraw; `labels`
  // names two runs (the 2-DOF lab: nominal plant, mismatch), drawn as rovlib's lab figure draws them: the
  // mismatched run first (dashed, under), the nominal run over it, the reference on top. Each series has a `data`
  // key that draw() fills: "r" (reference), "run" with `run` (0 nominal, 1 mismatch), "limit+", "limit-", "sat".
  const [blue, vermillion] = palette.colors, green = palette.colors[2];
  const limitColor = () => (isDark() ? "#a3acb5" : palette.limit);
  const runs = labels ? labels.map((_, k) => labels.length - 1 - k) : [0];   // the first run drawn last, on top
  // the second run differs from the first in colour and in dash (Okabe-Ito bluish green, dashed, under the blue
  // solid first run); on a noisy run (the sampled labs) with a longer dash, which the canvas draws faster
  const noisy = !!(view.noisySecond);
  // a third run (chapter 6's three designs): Okabe-Ito orange, dash-dotted
  const runStyle = run => (run === 2 ? {stroke: palette.colors[4], dash: [8, 3, 2, 3]} : run === 1
    ? (noisy ? {stroke: green, dash: [10, 4]} : {stroke: green, dash: [6, 3]}) : {stroke: blue});
  const runLabel = (prefix, plain, run) => (labels ? `${prefix}, ${labels[run]}` : plain);
  const limitDash = [5, 3], thrustDash = [6, 2, 1, 2], hidden = "rov-lab-nolegend";
  const axis = label => ({label, stroke: ink, grid: {stroke: grid, width: 1}, ticks: {stroke: grid, width: 1},
    labelSize: 14});
  const chart = (title, yLabel, key, series, dir = 1) => {
    const target = element("div", {class: "rov-lab-plot", role: "img", "aria-label": `${title}: live plot`});
    container.append(target);
    const plot = new uPlot({
      width, height: plotHeight(width, view.plotCount), title, legend: {show: true, live: false},
      cursor: {show: false}, select: {show: false},
      scales: {x: {time: false, range: () => view.limits.x}, y: {range: () => view.limits[key], dir}},
      axes: [{...axis("time t [s]"), size: 34}, {...axis(yLabel), size: 58}],
      series: [{label: "t", class: hidden}, ...series],
    }, [[0, 1], ...series.map(() => [0, 0])], target);
    plot.rovTarget = target;
    plot.rovSeries = series.map(s => s.data);
    return plot;
  };
  // the previous run (faint, under everything) and a pinned run (reddish purple, dotted), drawn for comparison
  const faint = () => (isDark() ? "rgba(206, 214, 221, 0.45)" : "rgba(34, 40, 50, 0.3)");
  const ghost = {label: "previous run", stroke: faint, width: 1.6, data: {trace: "ghost"}};
  const pinned = {label: "pinned run", stroke: palette.colors[3], dash: [2, 3], width: 1.8, data: {trace: "pinned"}};
  // the MPC lab's plan at the instant shown (Okabe-Ito orange, dash-dotted), on its own sample times
  const plan = view.plan ? [{label: "plan at the instant shown", stroke: palette.colors[4], dash: [8, 3, 2, 3],
    width: 1.8, data: {trace: "plan"}}] : [];
  const depth = chart("Depth (positive down)", "depth z [m]", "z", [
    {...ghost}, {...pinned}, ...plan,
    ...runs.map(run => ({label: runLabel("depth z", "depth z", run), ...runStyle(run), width: 2,
      data: {run}})),
    {label: "reference r", stroke: ink, dash: [2, 2], width: 1.2, data: "r"},
  ], -1);
  const speed = chart("Vertical speed", "speed z\u2032 [m/s]", "w", [
    {...ghost}, {...pinned}, ...plan,
    ...runs.map(run => ({label: runLabel("speed", "speed z\u2032", run), ...runStyle(run), width: 1.6,
      data: {run}})),
    {label: "speed limit", stroke: limitColor, dash: limitDash, width: 1, data: "limit+"},
    {label: "speed limit", stroke: limitColor, dash: limitDash, width: 1, class: hidden, data: "limit-"},
  ]);
  const alpha = Math.round(255 * palette.saturation_alpha).toString(16).padStart(2, "0");
  const thrust = chart("Thrust", "thrust u [N]", "u", [
    {label: "saturated", stroke: palette.saturation + alpha, width: 0, fill: palette.saturation + alpha,
      fillTo: () => -view.thrustMax, spanGaps: false, points: {show: false}, data: "sat"},
    {...ghost}, {...pinned}, ...plan,
    ...runs.map(run => ({label: runLabel("thrust", "applied thrust u", run), ...runStyle(run), width: 1.6,
      data: {run}})),
    {label: "thrust limit", stroke: vermillion, dash: thrustDash, width: 1, data: "limit+"},
    {label: "thrust limit", stroke: vermillion, dash: thrustDash, width: 1, class: hidden, data: "limit-"},
  ]);
  return {depth, speed, thrust};
}

export function slidingChart(uPlot, container, palette, width, view) {
  // the SMC run's sliding variable s = w - w_des against the boundary layer +-phi; the axis spans a few layers,
  // so the chattering inside the layer shows (the reaching phase runs off the axis)
  const target = element("div", {class: "rov-lab-plot rov-lab-print-skip", role: "img",
    "aria-label": "Sliding variable: live plot"});
  container.append(target);
  const axis = label => ({label, stroke: ink, grid: {stroke: grid, width: 1}, ticks: {stroke: grid, width: 1},
    labelSize: 14});
  const series = [
    {label: "sliding variable s", stroke: palette.colors[0], width: 1.4, data: "s"},
    {label: "boundary layer \u00b1\u03c6", stroke: palette.colors[1], dash: [6, 2, 1, 2], width: 1, data: "phi+"},
    {label: "boundary layer", stroke: palette.colors[1], dash: [6, 2, 1, 2], width: 1, class: "rov-lab-nolegend",
      data: "phi-"},
  ];
  const plot = new uPlot({
    width, height: plotHeight(width, view.plotCount), title: "Sliding variable (SMC run)",
    legend: {show: true, live: false},
    cursor: {show: false}, select: {show: false},
    scales: {x: {time: false, range: () => view.limits.x}, y: {range: () => view.limits.s}},
    axes: [{...axis("time t [s]"), size: 34}, {...axis("s [m/s]"), size: 58}],
    series: [{label: "t", class: "rov-lab-nolegend"}, ...series],
  }, [[0, 1], ...series.map(() => [0, 0])], target);
  plot.rovTarget = target;
  plot.rovSeries = series.map(x => x.data);
  return plot;
}

// --- the minimum-time lab --------------------------------------------------------------------------------------------

/** The plots' names of the minimum-time lab: the move, its switch times, the run against it. */
export function describeMove(named, charts, result, run, vehicle, tFinal) {
  const m = result.metrics, move = result.move;
  const ts = m.settling_time === null ? "not settled" : `settling ${m.settling_time.toFixed(2)} s`;
  named(charts.depth, `Depth against the ${move.kind} move of ${move.duration.toFixed(2)} s (T_min ` +
    `${result.minimumTime.toFixed(2)} s) over ${tFinal.toFixed(0)} s, ${run}: ${ts}, overshoot ` +
    `${fixed(m.overshoot_pct, 2)} %`);
  named(charts.speed, `Vertical speed, ${run}: peak ${shownNumber(m.peak_speed, 3)} m/s against the ` +
    `limit ${vehicle.speed_max} m/s`);
  named(charts.thrust, `Thrust, ${run}: switches at ${result.switchTimes.map(t => t.toFixed(2)).join(", ")} s, ` +
    `peak ${fixed(m.peak_thrust, 1)} N, limit ${fixed(vehicle.thrust_max, 1)} N, saturated ` +
    `${fixed(100 * m.saturated_fraction, 1)} % of the run`);
}

// --- the robustness lab ----------------------------------------------------------------------------------------------

/** The plots' names of the robustness lab: both runs and the true plant. */
export function describeRobustness(named, charts, result, run, vehicle, tFinal) {
  const [a, b] = result.plantMetrics;
  const ts = x => (x.settling_time === null ? "not settled" : `settling ${x.settling_time.toFixed(1)} s`);
  named(charts.depth, `Depth over ${tFinal.toFixed(0)} s, ${run}: nominal plant ${ts(a)}, overshoot ` +
    `${fixed(a.overshoot_pct, 2)} %; true plant ${ts(b)}, overshoot ${fixed(b.overshoot_pct, 2)} %`);
  const speed = x => shownNumber(x.peak_speed, 3);
  named(charts.speed, `Vertical speed, ${run}: peak ${speed(a)} m/s (nominal) and ${speed(b)} m/s (true plant) ` +
    `against the limit ${vehicle.speed_max} m/s`);
  named(charts.thrust, `Thrust, ${run}: saturated ${fixed(100 * a.saturated_fraction, 1)} % (nominal) and ` +
    `${fixed(100 * b.saturated_fraction, 1)} % (true plant) of the run, limit ${fixed(vehicle.thrust_max, 1)} N`);
}

// --- the open-loop lab -----------------------------------------------------------------------------------------------

/** A vehicle for the axes of an open-loop run: its true drag, and a thrust that holds the full thrust and the
 *  disturbance together, so that the speed axis holds any terminal speed of the setting. */
export function openLoopFit(summary) {
  const p = summary.plant;
  return {...summary.vehicle, drag: p.drag, thrust_max: p.thrust_max + Math.abs(summary.closed.disturbance)};
}

/** The signed terminal speed of an open-loop setting [m/s] (0 with no net force). */
export function terminalSpeed(summary) {
  return Math.sign(summary.closed.net_force) * summary.closed.terminal_speed;
}

export function openLoopCharts(charts, palette) {
  // the open loop follows no reference: the depth plot draws none; the speed plot adds the terminal speed
  const depth = charts.depth, r = depth.rovSeries.indexOf("r");
  depth.delSeries(r + 1);
  depth.rovSeries.splice(r, 1);
  const speed = charts.speed;
  speed.addSeries({label: "terminal speed", stroke: palette.colors[3], dash: [1, 3], width: 1.6}, speed.series.length);
  speed.rovSeries.push("terminal");
}

export function describeOpenLoop(named, charts, result, run, tFinal) {
  const s = result.openLoop, c = s.closed, last = result.response.z.length - 1;
  named(charts.depth, `Depth over ${tFinal} s, ${run}: simulated and closed form, ${shownNumber(result.response.z[last],
    2)} m at the end`);
  named(charts.speed, `Vertical speed, ${run}: terminal speed ${shownNumber(c.terminal_speed, 3)} m/s, 95 % of it ` +
    `after ${Number.isFinite(c.t95) ? `${shownNumber(c.t95, 1)} s` : "never (no net force)"}, against the speed ` +
    `limit ${s.vehicle.speed_max} m/s`);
  named(charts.thrust, `Thrust, ${run}: constant ${fixed(c.thrust, 1)} N, limit ${fixed(s.plant.thrust_max, 1)} N`);
}

// --- the comparison lab ----------------------------------------------------------------------------------------------

/** The plots' names of the comparison lab: the three designs' settling, overshoot, speed and thrust. */
export function describeComparison(named, charts, result, run, vehicle, tFinal) {
  const each = f => result.labels.map((label, k) => `${label} ${f(result.plantMetrics[k])}`).join("; ");
  const ts = m => (m.settling_time === null ? "not settled" : `settling ${m.settling_time.toFixed(1)} s`);
  named(charts.depth, `Depth of the three designs over ${tFinal.toFixed(0)} s, ${run}: ` +
    each(m => `${ts(m)}, overshoot ${fixed(m.overshoot_pct, 2)} %`));
  named(charts.speed, `Vertical speed, ${run}: peak ` + each(m => `${shownNumber(m.peak_speed, 3)} m/s`) +
    `, against the limit ${vehicle.speed_max} m/s`);
  named(charts.thrust, `Thrust, ${run}: peak ` + each(m => `${fixed(m.peak_thrust, 1)} N`) +
    `, limit ${fixed(vehicle.thrust_max, 1)} N`);
}
