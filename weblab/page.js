// The page side of the static labs: controls, three uPlot panels and the readout of each div.rov-lab.
//
// mountLab(root, config, uPlot) builds one lab inside `root` (a div.rov-lab with data-lab = flc, pid,
// pole_placement, lqr, two_dof, ... or open_loop) from the configuration rovlib writes (rovlib/labs/web.py), and sets root.rovLab =
// {set(values) -> Promise of metrics, values(), view(), result}. Every control is a labelled <input type=range> (the
// exponent for a logarithmic slider, the index for a stepped one), a <select name=vehicle> or a checkbox; moving
// one re-runs the lab (engine.js) and redraws. The axes widen and never shrink while controls move (a button refits
// them); the run before the change under way is drawn faint (the ghost), and a button pins a run for comparison.
// The verdict, in words and in the digits the readout shows, stands above the plots; the readout's data-* attributes
// carry the metrics. The 2-DOF lab runs two plants, the nominal one and a chosen mismatch: its panels draw both runs
// and its readout sets them side by side. mountAll(document, config, uPlot) mounts every lab of a page.

import {formatPole, runLab, zieglerNichols} from "./engine.js";
// open_loop.js registers the open-loop lab with runLab when it loads
import {runOpenLoop} from "./open_loop.js";

// A violation from the engine names its clause as the configuration does ("overshoot", "speed", ...).
const violationKind = v => v.clause;

const NICE = [1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10];

/** Smallest round number (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten) >= value > 0. */
export function niceUp(value) {
  const exponent = Math.floor(Math.log10(value)), mantissa = value / 10 ** exponent;
  return NICE.find(n => n >= mantissa * (1 - 1e-12)) * 10 ** exponent;
}

const minus = text => text.replace(/^-/, "\u2212");
const fmt = (x, digits = 3) => {
  if (x === null || x === undefined || !Number.isFinite(x)) return String(x);
  const text = Math.abs(x) >= 1e-3 && Math.abs(x) < 1e5 ? String(Number(x.toPrecision(digits)))
    : x === 0 ? "0" : x.toExponential(digits - 1).replace("e+", "e");
  return minus(text);
};
/** x with `decimals` decimals and a true minus sign. */
const fixed = (x, decimals) => minus(x.toFixed(decimals));

/** `value` with `decimals` decimals and a true minus sign, as a readout shows it; a value that rounds to zero is
 *  written without a sign (never "\u22120.00"). */
export function shownNumber(value, decimals) {
  return Number(value.toFixed(decimals)) === 0 ? Math.abs(value).toFixed(decimals) : fixed(value, decimals);
}

/** A verdict's comparison in the digits its readout shows: `value` with `decimals` decimals against the upper
 *  limit `limit` (on |value| when `magnitude`). Returns {shown, over, atLimit}: the text shown, whether the value
 *  breaks the limit, and whether it breaks it by less than the shown digits can tell (the shown value is the
 *  limit: the run is "at the limit"). */
export function shownComparison(value, limit, decimals, magnitude = false) {
  const size = magnitude ? Math.abs(value) : value;
  const over = size > limit;
  return {shown: shownNumber(value, decimals), over, atLimit: over && !(Number(size.toFixed(decimals)) > limit)};
}

/** Half a unit of the last of `decimals` decimals: the most a value shown at the limit can be over it by. */
export function halfDigit(decimals) {
  return (0.5 * 10 ** -decimals).toFixed(decimals + 1);
}

/** One broken upper limit in words, in the digits the readout shows. `value` has `decimals` decimals and is followed
 *  by `valueUnit` (default `unit`), the limit by `unit`; `over` is the comparison (default " > limit L"), `at` the
 *  limit's name when the run misses it by less than the last digit shown (default "limit L"), `note` a remark in
 *  parentheses. "peak speed 0.612 m/s > limit 0.5 m/s"; at the limit: "peak speed 0.500 m/s, at the limit 0.5 m/s
 *  (over it by less than 0.0005 m/s)". Returns {text, sentence, atLimit}; rovlib.labs.readout.clause_text writes
 *  the same words. */
export function verdictWords({name, value, limit, decimals, unit, valueUnit = unit, over = null, at = null,
  note = "", magnitude = false}) {
  const c = shownComparison(value, limit, decimals, magnitude);
  const u = unit ? ` ${unit}` : "", vu = valueUnit ? ` ${valueUnit}` : "";
  const head = `${name} ${c.shown}${vu}`;
  if (c.atLimit) {
    return {text: `${head}, at the ${at ?? `limit ${limit}`}${u} (over it by less than ${halfDigit(decimals)}${u}` +
      `${note ? `; ${note}` : ""})`, sentence: `${head}, at the limit`, atLimit: true};
  }
  return {text: `${head}${over ?? ` > limit ${limit}`}${u}${note ? ` (${note})` : ""}`, sentence: head,
    atLimit: false};
}

/** Text with TeX-like subscripts ("k_p", "\u03c9_n") as DOM nodes: k<sub>p</sub>, which a screen reader reads as
 *  "k p" instead of "k underscore p". */
export function subscripted(text) {
  const nodes = [];
  let rest = text;
  for (let m = rest.match(/_(\w+)/); m; m = rest.match(/_(\w+)/)) {
    if (m.index) nodes.push(document.createTextNode(rest.slice(0, m.index)));
    const sub = document.createElement("sub");
    sub.textContent = m[1];
    nodes.push(sub);
    rest = rest.slice(m.index + m[0].length);
  }
  if (rest) nodes.push(document.createTextNode(rest));
  return nodes;
}

// --- controls ---------------------------------------------------------------------------------------------------

/** Position of a range input for a physical value, and back. */
export function toPosition(parameter, value) {
  if (parameter.kind === "log") return Math.log10(value);
  if (parameter.kind === "stops") {
    // the nearest stop on the log scale the stops follow (0, when a stop, only for values <= 0)
    const distance = s => (s > 0 && value > 0 ? Math.abs(Math.log10(s / value))
      : (s === value || (s <= 0 && value <= 0) ? 0 : Infinity));
    let best = 0;
    parameter.options.forEach((s, i) => { if (distance(s) < distance(parameter.options[best])) best = i; });
    return best;
  }
  return value;
}

export function fromPosition(parameter, position) {
  const p = Number(position);
  if (parameter.kind === "log") return 10 ** p;
  if (parameter.kind === "stops") return parameter.options[Math.round(p)];
  return p;
}

function clampValue(parameter, value) {
  if (parameter.kind === "stops") {
    const options = parameter.options;
    return Math.min(Math.max(value, options[0]), options[options.length - 1]);
  }
  return Math.min(Math.max(value, parameter.low), parameter.high);
}

function valueText(parameter, value) {
  return `${fmt(value)}${parameter.unit ? " " + parameter.unit : ""}`;
}

function element(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === "class") node.className = value;
    else if (key === "text") node.textContent = value;
    else node.setAttribute(key, value);
  }
  node.append(...children);
  return node;
}

let labCount = 0;

/** A lab narrower than this [px] is laid out for a phone: its controls folded at first, its plots lower. */
export const PHONE_WIDTH = 576;

/** Height of a plot [px] of a given width, its axes included: 230 (a data height of 165 px); on a phone 150, or
 *  120 in a lab of `count` > 3 plots (the sliding mode lab), so that a lab stays within 1.3 screens. */
export function plotHeight(width, count = 3) {
  return width >= 380 ? 230 : count > 3 ? 120 : 150;
}

/** Milliseconds after the last change before the lab's one-line summary is announced. */
export const ANNOUNCE_MS = 500;

function watchTheme(charts) {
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

function printable(root, charts) {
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

function buildControl(parameter, id, value, config) {
  const wrap = element("div", {class: `rov-lab-control rov-lab-${parameter.kind}`});
  if (parameter.kind === "choice") {
    // a vehicle's mass and limits in a line under its select, which then stays as narrow as the names
    const select = element("select", {id, name: parameter.name});
    const vehicles = parameter.options.every(option => config.vehicles[option]);
    for (const option of parameter.options) select.append(element("option", {value: option, text: option}));
    select.value = value;
    wrap.append(element("label", {for: id}, ...subscripted(parameter.description)), select);
    const note = vehicles ? element("span", {class: "rov-lab-note", id: `${id}-note`}) : null;
    const describe = () => {
      const v = config.vehicles[select.value];
      note.textContent = `m = ${fmt(v.mass, 4)} kg, thrust \u2264 ${fmt(v.thrust_max, 3)} N, speed \u2264 ` +
        `${fmt(v.speed_max)} m/s`;
    };
    if (note) {
      select.setAttribute("aria-describedby", note.id);
      wrap.append(note);
      describe();
      select.addEventListener("change", describe);
    }
    return {wrap, input: select, read: () => select.value,
      write: v => { select.value = v; if (note) describe(); }};
  }
  if (parameter.kind === "toggle") {
    const box = element("input", {type: "checkbox", id, name: parameter.name});
    box.checked = !!value;
    const hint = parameter.name === "anti_windup" ? " (back-calculation)" : "";
    wrap.append(box, element("label", {for: id}, ...subscripted(` ${parameter.description}${hint}`)));
    return {wrap, input: box, read: () => box.checked, write: v => { box.checked = !!v; }};
  }
  const range = element("input", {type: "range", id, name: parameter.name});
  if (parameter.kind === "log") {
    range.min = Math.log10(parameter.low); range.max = Math.log10(parameter.high); range.step = parameter.step;
  } else if (parameter.kind === "stops") {
    range.min = 0; range.max = parameter.options.length - 1; range.step = 1;
  } else {
    range.min = parameter.low; range.max = parameter.high; range.step = parameter.step;
  }
  const output = element("output", {for: id, "aria-hidden": "true"});
  const label = element("label", {for: id}, ...subscripted(parameter.description));
  wrap.append(label, range, output);
  const show = v => {
    output.textContent = valueText(parameter, v);
    range.setAttribute("aria-valuetext", valueText(parameter, v));
  };
  return {
    wrap, input: range, output,
    read: () => fromPosition(parameter, range.value),
    write: v => { range.value = String(toPosition(parameter, v)); show(v); },
    show,
  };
}

// --- plots ------------------------------------------------------------------------------------------------------

function limitsFor(responses, vehicle, tFinal) {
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

function makeCharts(uPlot, container, palette, width, view, labels = null) {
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
  const depth = chart("Depth (positive down)", "depth z [m]", "z", [
    {...ghost}, {...pinned},
    ...runs.map(run => ({label: runLabel("depth z", "depth z", run), ...runStyle(run), width: 2,
      data: {run}})),
    {label: "reference r", stroke: ink, dash: [2, 2], width: 1.2, data: "r"},
  ], -1);
  const speed = chart("Vertical speed", "speed z\u2032 [m/s]", "w", [
    {...ghost}, {...pinned},
    ...runs.map(run => ({label: runLabel("speed", "speed z\u2032", run), ...runStyle(run), width: 1.6,
      data: {run}})),
    {label: "speed limit", stroke: limitColor, dash: limitDash, width: 1, data: "limit+"},
    {label: "speed limit", stroke: limitColor, dash: limitDash, width: 1, class: hidden, data: "limit-"},
  ]);
  const alpha = Math.round(255 * palette.saturation_alpha).toString(16).padStart(2, "0");
  const thrust = chart("Thrust", "thrust u [N]", "u", [
    {label: "saturated", stroke: palette.saturation + alpha, width: 0, fill: palette.saturation + alpha,
      fillTo: () => -view.thrustMax, spanGaps: false, points: {show: false}, data: "sat"},
    {...ghost}, {...pinned},
    ...runs.map(run => ({label: runLabel("thrust", "applied thrust u", run), ...runStyle(run), width: 1.6,
      data: {run}})),
    {label: "thrust limit", stroke: vermillion, dash: thrustDash, width: 1, data: "limit+"},
    {label: "thrust limit", stroke: vermillion, dash: thrustDash, width: 1, class: hidden, data: "limit-"},
  ]);
  return {depth, speed, thrust};
}

// --- readout ----------------------------------------------------------------------------------------------------

function mark(ok) {
  return ok ? '<b class="rov-lab-pass">\u2713 pass</b>' : '<b class="rov-lab-fail">\u2717 fail</b>';
}

const NO_RUN = "\u2013";

/** What a violation (engine.js's message, read by its kind) breaks, with the digits that show it: the value and
 *  the limit it passes. Returns {text, sentence}: `text` for the readout, `sentence` a short spoken clause. */
export function brokenClause(kind, metrics, spec, vehicle) {
  const m = metrics;
  if (kind === "overshoot") {
    return verdictWords({name: "overshoot", value: m.overshoot_pct, limit: spec.overshoot_max_pct, decimals: 2,
      unit: "%"});
  }
  if (kind === "speed") {
    return verdictWords({name: "peak speed", value: m.peak_speed, limit: vehicle.speed_max, decimals: 3,
      unit: "m/s"});
  }
  if (kind === "saturation") {
    return verdictWords({name: "thrust saturated", value: 100 * m.saturated_fraction, limit: 0, decimals: 1,
      unit: "%", valueUnit: "% of the run", note: `thrust limit ${fixed(vehicle.thrust_max, 1)} N`});
  }
  if (kind === "steady-state error") {
    const limit = 100 * spec.error_max;
    return verdictWords({name: "steady-state error", value: 100 * m.steady_state_error, limit, decimals: 2,
      unit: "cm", over: `, |e| > ${limit}`, at: `limit |e| = ${limit}`, magnitude: true});
  }
  if (kind === "settling") {
    return {text: `not within the ${100 * spec.band} % band by the end of the run`, sentence: "not settled",
      atLimit: false};
  }
  return {text: kind, sentence: kind, atLimit: false};
}

function clauses(violations, metrics, spec, vehicle) {
  return violations.map(v => brokenClause(violationKind(v), metrics, spec, vehicle));
}

function summary(labName, values, result, vehicle, config) {
  const d = result.design, law = result.law;
  if (!d) return "";
  const poles = result.poles.map(formatPole).join(", ");
  if (labName === "real_vehicle") return realVehicleSummary(values, result, poles);
  const gains = `outer-loop gains k<sub>p</sub> = ${fmt(d.gains.kp)} N/m, k<sub>d</sub> = ${fmt(d.gains.kd)} N s/m, ` +
    `k<sub>i</sub> = ${fmt(d.gains.ki)} N/(m s)`;
  if (labName === "flc") {
    return `FLC alone: both error poles at \u2212\u03bb = ${fmt(-values.lam)} 1/s; initial thrust demand ` +
      `m \u03bb<sup>2</sup> r = ${fmt(vehicle.mass * values.lam ** 2 * values.step)} N.`;
  }
  if (labName === "pid") {
    const zn = d.zieglerNichols.pid;
    return `${gains}. Ziegler\u2013Nichols for ${vehicle.name} at \u03bb = ${fmt(values.lam)}: ` +
      `k<sub>p</sub> = ${fmt(zn.kp)}, k<sub>i</sub> = ${fmt(zn.ki)}, k<sub>d</sub> = ${fmt(zn.kd)}. ` +
      `Linear closed-loop poles: ${poles} 1/s.`;
  }
  if (labName === "pole_placement") return `Poles ${d.placed.map(formatPole).join(", ")} 1/s; ${gains}.`;
  return `Q = diag(${fmt(values.q_depth)}, ${fmt(values.q_speed)}, ${fmt(values.q_integral)}), ` +
    `R = ${fmt(values.R)}; LQR poles ${poles} 1/s; ${gains}.`;
}

function twoDofReadoutHtml(values, result, vehicle, config, labName = "two_dof") {
  // rovlib.labs.readout.plants_html: the two runs side by side, each clause marked pass or fail; the same rows
  // with dashes when the setting is infeasible, so that the layout stays
  const parts = [];
  let verdict;
  const spec = config.specification;
  const labels = result.labels && result.labels.length ? result.labels
    : config.labs[labName].legend || (labName === "two_dof" ? ["nominal plant", "mismatch"]
      : [config.labs[labName].label]);
  const runs = result.plantMetrics && result.plantMetrics.length ? result.plantMetrics : null;
  const tMin = result.minimumTime;
  const failed = runs ? result.plantViolations.map(v => new Set(v.map(violationKind))) : null;
  const cell = (k, text, clause) => `${text}${clause && runs ? " " + mark(!failed[k].has(clause)) : ""}`;
  const each = f => (runs ? runs.map(f) : labels.map(() => NO_RUN));
  const speedMax = vehicle.speed_max;
  const rows = [
    ["t<sub>s</sub> / T<sub>min</sub>", "as small as possible",
      each(m => (m.settling_time === null ? NO_RUN : (m.settling_time / tMin).toFixed(3))), null],
    ["2 % settling time", `within the ${100 * spec.band} % band by the end of the run`,
      each(m => (m.settling_time === null ? "not settled" : `${m.settling_time.toFixed(2)} s`)), "settling"],
    ["overshoot", `\u2264 ${spec.overshoot_max_pct} %`,
      each(m => `${shownNumber(m.overshoot_pct, 2)} %`), "overshoot"],
    ["peak speed / limit", `\u2264 ${speedMax} m/s (${vehicle.name} limit)`,
      each(m => `${shownNumber(m.peak_speed / speedMax, 3)} ` +
        `(${shownNumber(m.peak_speed, 3)} m/s)`), "speed"],
    ["peak thrust / limit", `thrust limit ${fixed(vehicle.thrust_max, 1)} N`,
      each(m => fixed(m.peak_thrust / vehicle.thrust_max, 3)), null],
    ["thrust saturated", spec.allow_saturation ? "allowed" : "never",
      each(m => (m.saturated_fraction > 0 ? `${shownNumber(100 * m.saturated_fraction, 1)} % of the run` : "never")),
      spec.allow_saturation ? null : "saturation"],
    ["final error", `|e<sub>ss</sub>| \u2264 ${100 * spec.error_max} cm`,
      each(m => `${shownNumber(100 * m.steady_state_error, 2)} cm`),
      "steady-state error"],
  ];
  parts.push('<div class="rov-lab-scroll"><table class="rov-lab-table rov-lab-plants"><thead><tr>' +
    '<th scope="col">metric</th><th scope="col">paper\u2019s specification</th>' +
    labels.map(l => `<th scope="col">${l}</th>`).join("") + "</tr></thead><tbody>" +
    rows.map(([name, limit, texts, clause]) => `<tr><th scope="row">${name}</th><td>${limit}</td>` +
      texts.map((text, k) => `<td data-label="${labels[k]}">${cell(k, text, clause)}</td>`).join("") + "</tr>")
      .join("") +
    "</tbody></table></div>");
  if (runs) {
    const verdicts = labels.map((label, k) => result.plantViolations[k].length === 0
      ? `${label}: meets the paper\u2019s specification.`
      : `${label}: does not meet the paper\u2019s specification: ` +
        `${clauses(result.plantViolations[k], runs[k], spec, vehicle).map(c => c.text).join("; ")}.`);
    verdict = `<p class="rov-lab-verdict">${verdicts.join(" ")}</p>`;
  } else {
    verdict = `<p class="rov-lab-verdict rov-lab-message"><b>\u26a0 ${result.message || "No run."}</b></p>`;
  }
  const d = result.design;
  if (labName === "sliding_mode") {
    parts.push(`<p class="rov-lab-summary">${d ? slidingSummary(result) : ""}</p>`);
  } else if (d && labName === "minimum_time") {
    parts.push(`<p class="rov-lab-summary">${moveSummaryHtml(result, vehicle)}</p>`);
  } else if (d && labName === "robustness") {
    parts.push(`<p class="rov-lab-summary">${robustnessSummaryHtml(values, result, vehicle, config)}</p>`);
  } else if (d) {
    const move = d.move;
    parts.push(`<p class="rov-lab-summary">${vehicle.name}, ${fmt(values.step)} m move, T<sub>min</sub> = ` +
      `${result.minimumTime.toFixed(2)} s, run of ${result.tFinal.toFixed(0)} s. Reference: the ${move.kind} move ` +
      `for ${d.robust ? "the nine mismatched plants" : "the nominal plant"}, T = ${move.duration.toFixed(2)} s, ` +
      `thrust \u2264 ${move.model.thrust_max.toFixed(1)} N, speed \u2264 ${move.model.speed_max.toFixed(3)} m/s. ` +
      `Feedback: FLC \u03bb = ${fmt(values.lam)} 1/s with an integral k<sub>i</sub> = ${fmt(d.gains.ki)} ` +
      "N/(m s).</p>");
  } else {
    parts.push('<p class="rov-lab-summary"></p>');
  }
  return {verdict, body: parts.join("")};
}

// --- the sliding mode lab: its summary line and the sliding variable's panel (rovlib.labs.readout) ------------------

// --- the real vehicle lab: its summary line (rovlib.labs.readout.real_vehicle_summary) ---------------------------

function realVehicleSummary(values, result, poles) {
  const law = result.law, d = result.design, a = d.actuator;
  const speed = {kalman: "a Kalman estimate", difference: "a finite difference"}[values.estimator] || "measured";
  const cycle = result.cycle;
  return `${values.design}: k<sub>error</sub> = ${fmt(law.k_error)} N/m, k<sub>speed</sub> = ${fmt(law.k_speed)} ` +
    `N s/m, k<sub>integral</sub> = ${fmt(law.k_integral)} N/(m s); linear closed-loop poles ${poles} 1/s. ` +
    `Sampled every ${fmt(d.sampleTime)} s; depth noise ${fmt(1e3 * values.noise_std)} mm; speed ${speed}; ` +
    `thruster lag ${fmt(a.lag)} s, deadband ${fmt(a.deadband)} N. ` + (result.response === null ? "" : cycle === null
    ? "No limit cycle." : `Limit cycle: period ${cycle.period.toFixed(0)} s, depth amplitude ` +
      `${cycle.depth_amplitude.toFixed(3)} m, command amplitude ${cycle.command_amplitude.toFixed(2)} N.`);
}

function slidingSummary(result) {
  // rovlib.labs.readout.sliding_mode_summary
  const c = result.design.smc, sliding = result.sliding;
  const parts = [`SMC: \u03bb = ${fmt(c.lam)} 1/s, cruise v<sub>c</sub> = ${c.cruise_speed.toFixed(3)} m/s, ` +
    `\u03c6 = ${fmt(c.boundary_layer)} m/s, K<sub>0</sub> = ${fmt(c.floor)} N, noise gain ` +
    `\u03bbK<sub>0</sub>/\u03c6 = ${(c.lam * c.floor / c.boundary_layer).toFixed(0)} N/m; designed for mass ` +
    `\u00d7${c.mass_range[0].toFixed(2)}\u2013${c.mass_range[1].toFixed(2)}, drag ` +
    `\u00d7${c.drag_range[0].toFixed(2)}\u2013${c.drag_range[1].toFixed(2)}.`];
  if (sliding) {
    const reach = sliding.reachTime === null ? "never" : `at ${sliding.reachTime.toFixed(1)} s`;
    parts.push(`Sliding variable: in the layer |s| \u2264 \u03c6 first ${reach}, ` +
      `${sliding.inLayerPct.toFixed(0)} % of the time after ${result.late} s. Thrust std after ${result.late} s ` +
      `(chattering): ${sliding.thrustStd[0].toFixed(3)} N (SMC), ${sliding.thrustStd[1].toFixed(3)} N (2-DOF).`);
  }
  return parts.join(" ");
}

function slidingChart(uPlot, container, palette, width, view) {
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

/** The readout of a run: {verdict, body}, the verdict (and any warning) in words, shown above the plots, and the
 *  table and design line under them. */
export function readoutHtml(labName, values, result, vehicle, config) {
  if (labName === "open_loop") return openLoopReadoutHtml(result);
  if (labName === "two_dof") return twoDofReadoutHtml(values, result, vehicle, config);
  if (labName === "sliding_mode") return twoDofReadoutHtml(values, result, vehicle, config, labName);
  if (labName === "minimum_time") return twoDofReadoutHtml(values, result, vehicle, config, labName);
  if (labName === "robustness") return twoDofReadoutHtml(values, result, vehicle, config, labName);
  if (labName === "comparison") return comparisonReadoutHtml(values, result, vehicle, config);
  const parts = [];
  const m = result.metrics, spec = config.specification;
  const warning = result.message && m ? `<p class="rov-lab-message"><b>\u26a0 ${result.message}</b></p>` : "";
  const failed = new Set(result.violations.map(violationKind));
  const verdict = ok => (m ? mark(ok) : NO_RUN);
  const shown = f => (m ? f(m) : NO_RUN);
  const rows = [
    ["overshoot", shown(x => `${shownNumber(x.overshoot_pct, 2)} %`),
      `\u2264 ${spec.overshoot_max_pct} %`, verdict(!failed.has("overshoot"))],
    ["steady-state error", shown(x => `${shownNumber(100 * x.steady_state_error, 2)} cm`),
    `|e<sub>ss</sub>| \u2264 ${100 * spec.error_max} cm`, verdict(!failed.has("steady-state error"))],
    ["peak speed", shown(x => `${shownNumber(x.peak_speed, 3)} m/s`),
      `\u2264 ${vehicle.speed_max} m/s (${vehicle.name} limit)`, verdict(!failed.has("speed"))],
    ["2 % settling time", shown(x => (x.settling_time !== null ? `${x.settling_time.toFixed(1)} s`
      : `not settled within ${result.tFinal} s`)), "as short as possible",
    m && m.settling_time === null ? mark(false) : ""],
    ["peak thrust", shown(x => `${fixed(x.peak_thrust, 1)} N`), `thrust limit ${fixed(vehicle.thrust_max, 1)} N`, ""],
    ["thrust saturated", shown(x => (x.saturated_fraction > 0
      ? `${shownNumber(100 * x.saturated_fraction, 1)} % of the run` : "never")),
    spec.allow_saturation ? "allowed" : "never", spec.allow_saturation ? "" : verdict(!failed.has("saturation"))],
  ];
  parts.push('<div class="rov-lab-scroll"><table class="rov-lab-table"><thead><tr><th scope="col">metric</th>' +
    '<th scope="col">value</th><th scope="col">paper\u2019s specification</th><th scope="col">verdict</th></tr>' +
    "</thead><tbody>" + rows.map(([name, value, limit, v]) =>
    `<tr><th scope="row">${name}</th><td>${value}</td><td class="rov-lab-limit">${limit}</td><td>${v}</td></tr>`)
      .join("") +
    "</tbody></table></div>");
  const words = m ? `${warning}<p class="rov-lab-verdict">${result.meets ? "Meets the paper\u2019s specification."
    : "Does not meet the paper\u2019s specification: " + clauses(result.violations, m, spec, vehicle).map(c => c.text)
      .join("; ") + "."}</p>`
    : `<p class="rov-lab-verdict rov-lab-message"><b>\u26a0 ${result.message || "No run."}</b></p>`;
  parts.push(`<p class="rov-lab-summary">${summary(labName, values, result, vehicle, config)}</p>`);
  return {verdict: words, body: parts.join("")};
}

/** The one line a screen reader hears after the reader pauses: the verdict and what failed, at most two
 *  sentences (one per plant in the 2-DOF lab). */
export function announcement(labName, result, vehicle, config) {
  const spec = config.specification;
  const firstSentence = text => (text.match(/^.*?[.!?](?=\s+[A-Z]|$)/) || [text])[0];
  if (labName === "open_loop") {
    return result.openLoop ? openLoopVerdict(result.openLoop, result.tFinal) : `No run: ${result.message}`;
  }
  if (result.plantMetrics && result.plantMetrics.length > 2) {
    // three designs side by side (the comparison lab): one sentence, each design's broken clauses by name
    const kinds = {overshoot: "overshoot", speed: "speed", saturation: "saturation", "steady-state error": "error",
      settling: "settling"};
    return result.labels.map((label, k) => {
      const broken = result.plantViolations[k].map(v => kinds[violationKind(v)] || violationKind(v));
      return broken.length ? `${label} fails on ${broken.join(", ")}` : `${label} meets the specification`;
    }).join("; ") + ".";
  }
  if (result.plantMetrics && result.plantMetrics.length) {
    return result.labels.map((label, k) => {
      const broken = clauses(result.plantViolations[k], result.plantMetrics[k], spec, vehicle);
      return broken.length ? `${label[0].toUpperCase()}${label.slice(1)} fails: ` +
        `${broken.map(c => c.sentence).join(", ")}.` : `${label[0].toUpperCase()}${label.slice(1)} meets the ` +
        "specification.";
    }).join(" ");
  }
  if (!result.metrics) return `No run: ${firstSentence(result.message || "infeasible setting.")}`;
  const broken = clauses(result.violations, result.metrics, spec, vehicle);
  const verdict = broken.length ? `Fails: ${broken.map(c => c.sentence).join(", ")}.`
    : "Meets the specification.";
  if (result.cycle) return `${verdict} Limit cycle, period ${result.cycle.period.toFixed(0)} s.`;
  return result.message ? `Unstable linear loop. ${verdict}` : verdict;
}

export function publicMetrics(result) {
  const m = result.metrics;
  const metrics = {
    overshoot_pct: m ? m.overshoot_pct : null, settling_time: m ? m.settling_time : null,
    peak_speed: m ? m.peak_speed : null, peak_thrust: m ? m.peak_thrust : null,
    saturated_fraction: m ? m.saturated_fraction : null, meets: result.meets,
    steady_state_error: m ? m.steady_state_error : null, violations: result.violations.slice(),
    t_final: result.tFinal, message: result.message,
  };
  if (result.plantMetrics) {
    // the 2-DOF lab: each run, nominal plant first; `meets` is true when both meet the specification
    metrics.minimum_time = result.minimumTime ?? null;
    metrics.plants = result.plantMetrics.map((p, k) => ({
      label: result.labels[k], ...p, meets: result.plantViolations[k].length === 0,
      settling_ratio: p.settling_time === null || !result.minimumTime ? null : p.settling_time / result.minimumTime,
      violations: result.plantViolations[k].slice()}));
    metrics.settling_ratio = metrics.plants.length ? metrics.plants[0].settling_ratio : null;
  }
  if (result.cycle !== undefined) {
    // the real vehicle lab: the limit cycle (rovlib.limit_cycle), null when none appears
    metrics.limit_cycle = result.cycle ? {...result.cycle} : null;
  }
  if (result.sliding !== undefined) {
    // the sliding mode lab: the SMC run's sliding variable and both runs' chattering (rovlib's lab.sliding)
    const s = result.sliding;
    metrics.reach_time = s ? s.reachTime : null;
    metrics.in_layer_pct = s ? s.inLayerPct : null;
    metrics.thrust_std = s ? s.thrustStd.slice() : null;
    metrics.cruise_speed = result.design ? result.design.smc.cruise_speed : null;
  }
  if (result.switchTimes !== undefined) moveMetrics(metrics, result);
  if (result.openLoop !== undefined) openLoopMetrics(metrics, result);
  if (result.design && result.design.designName) metrics.design = result.design.designName;
  if (result.printed !== undefined) metrics.printed = result.printed.slice();   // the comparison lab: Table 1's t_s
  return metrics;
}

// --- one lab ----------------------------------------------------------------------------------------------------

/** Build the lab of `root` (div.rov-lab[data-lab]) and attach root.rovLab. */
export function mountLab(root, config, uPlot) {
  const labName = root.dataset.lab, lab = config.labs[labName];
  if (!lab) throw new Error(`rov-lab: unknown data-lab ${JSON.stringify(labName)}`);
  const index = ++labCount, prefix = `rov-lab-${index}`;
  const values = {};
  for (const p of lab.parameters) values[p.name] = p.default;
  root.replaceChildren();
  root.setAttribute("role", "group");
  root.setAttribute("aria-label", `${lab.title}: live lab`);
  const heading = element("p", {class: "rov-lab-title", id: `${prefix}-title`, text: `${lab.title}: live lab`});
  const form = element("form", {class: "rov-lab-controls", "aria-labelledby": `${prefix}-title`});
  form.addEventListener("submit", event => event.preventDefault());
  const controls = {};
  for (const p of lab.parameters) {
    controls[p.name] = {parameter: p, ...buildControl(p, `${prefix}-${p.name}`, values[p.name], config)};
    form.append(controls[p.name].wrap);
    if (controls[p.name].show) controls[p.name].write(values[p.name]);
  }
  let classic = null;
  if (lab.design === "pid") {
    classic = element("button", {type: "button", class: "rov-lab-button"},
      ...subscripted("Set k_p, k_i, k_d to the Ziegler\u2013Nichols gains of this vehicle and \u03bb"));
    form.append(classic);
  }
  const plots = element("div", {class: "rov-lab-plots"});
  const overlay = element("p", {class: "rov-lab-overlay", "aria-hidden": "true"});
  plots.append(overlay);
  // the readout is not live (a screen reader would read all of it on every change); a separate, visually hidden
  // polite region gets one short line after the reader pauses (ANNOUNCE_MS)
  const readout = element("div", {class: "rov-lab-readout"});
  const announcer = element("p", {class: "rov-lab-announce", role: "status", "aria-live": "polite",
    "aria-atomic": "true"});
  const printNote = element("p", {class: "rov-lab-print-note"});
  // the verdict in words above the plots, with the buttons that compare runs; the controls beside them where the
  // lab is wide (page.css), foldable above them on a phone
  const status = element("div", {class: "rov-lab-status"});
  const pin = element("button", {type: "button", class: "rov-lab-button", "aria-pressed": "false",
    text: "Pin this run"});
  const refit = element("button", {type: "button", class: "rov-lab-button", text: "Refit the axes"});
  const tools = element("div", {class: "rov-lab-tools"}, pin, refit);
  const fold = element("details", {class: "rov-lab-fold", open: ""},
    element("summary", {text: `Controls (${lab.parameters.length})`}), form);
  // the readout's table and the design line fold too: on a phone they start folded, under the verdict and plots
  const more = element("details", {class: "rov-lab-more", open: ""},
    element("summary", {text: "Readout: each metric against the specification, and the design"}), readout);
  const main = element("div", {class: "rov-lab-main"}, status, tools, plots, more);
  root.append(heading, element("div", {class: "rov-lab-body"}, fold, main), announcer, printNote);
  if (root.clientWidth && root.clientWidth < PHONE_WIDTH) fold.open = more.open = false;
  const width = () => Math.max(240, Math.floor(plots.clientWidth || root.clientWidth || 600));
  const view = {limits: {x: [0, 1], z: [0, 1], w: [-1, 1], u: [-1, 1], s: [-1, 1]}, thrustMax: 1,
    noisySecond: lab.design === "sliding_mode" || lab.design === "real_vehicle",
    plotCount: lab.design === "sliding_mode" ? 4 : 3};
  const twoRuns = lab.design === "two_dof" || lab.design === "sliding_mode" || lab.design === "robustness" ||
    lab.design === "comparison";
  const moveRun = lab.design === "minimum_time";
  const charts = makeCharts(uPlot, plots, config.palette, width(), view, lab.legend || null);
  if (lab.design === "sliding_mode") charts.sliding = slidingChart(uPlot, plots, config.palette, width(), view);
  if (lab.design === "open_loop") openLoopCharts(charts, config.palette);
  let result = null;

  function setting() {
    // the run's setting in words, for the plots' names and the printed figure's caption
    return lab.parameters.map(p => {
      const v = values[p.name];
      if (p.kind === "toggle") return `${p.label} ${v ? "on" : "off"}`;
      if (p.kind === "choice") return p.name === "vehicle" ? v : `${p.name} ${v}`;
      return `${p.label.replace(/_(\w+)/g, "$1")} = ${valueText(p, v)}`;
    }).join(", ");
  }

  function describe(vehicle, tFinal) {
    describeRuns(vehicle, tFinal);
    // a screen reader hears what else the depth plot draws: the previous run (the ghost) and the pinned run
    const also = [];
    const said = x => {
      const m = x.metrics;
      const ts = m.settling_time === null ? "not settled" : `settling ${m.settling_time.toFixed(1)} s`;
      return m.overshoot_pct === null ? x.setting : `${x.setting}: ${ts}, overshoot ${fixed(m.overshoot_pct, 2)} %`;
    };
    if (result.response && compare.base) also.push(`the previous run (faint), at ${said(compare.base)}`);
    if (result.response && compare.pinned) also.push(`the pinned run (dotted), at ${said(compare.pinned)}`);
    if (also.length) {
      const target = charts.depth.rovTarget;
      target.setAttribute("aria-label", `${target.getAttribute("aria-label")}. Also drawn: ${also.join("; ")}`);
    }
  }

  function describeRuns(vehicle, tFinal) {
    const run = setting();
    const named = (chart, text) => chart.rovTarget.setAttribute("aria-label", text);
    if (!result.response) {
      for (const [chart, title] of [[charts.depth, "Depth"], [charts.speed, "Vertical speed"],
        [charts.thrust, "Thrust"], [charts.sliding, "Sliding variable"]]) {
        if (chart) named(chart, `${title}: no run at ${run} (${result.message})`);
      }
      return;
    }
    if (moveRun) {
      describeMove(named, charts, result, run, vehicle, tFinal);
      return;
    }
    if (lab.design === "robustness") {
      describeRobustness(named, charts, result, run, vehicle, tFinal);
      return;
    }
    if (lab.design === "open_loop") {
      describeOpenLoop(named, charts, result, run, tFinal);
      return;
    }
    if (lab.design === "comparison") {
      describeComparison(named, charts, result, run, vehicle, tFinal);
      return;
    }
    if (charts.sliding) {
      const s = result.sliding, [a, b] = result.plantMetrics, [sa, sb] = s.thrustStd;
      const ts = x => (x.settling_time === null ? "not settled" : `settling ${x.settling_time.toFixed(1)} s`);
      named(charts.depth, `Depth over ${tFinal.toFixed(0)} s, ${run}: sliding mode ${ts(a)}, overshoot ` +
        `${fixed(a.overshoot_pct, 2)} %; 2-DOF ${ts(b)}, overshoot ${fixed(b.overshoot_pct, 2)} %`);
      named(charts.speed, `Vertical speed, ${run}: peak ${shownNumber(a.peak_speed, 3)} m/s ` +
        `(sliding mode) and ${shownNumber(b.peak_speed, 3)} m/s (2-DOF) against the limit ` +
        `${vehicle.speed_max} m/s`);
      named(charts.thrust, `Thrust, ${run}: standard deviation after ${result.late} s ${sa.toFixed(2)} N ` +
        `(sliding mode) and ${sb.toFixed(2)} N (2-DOF), saturated ${fixed(100 * a.saturated_fraction, 1)} % and ` +
        `${fixed(100 * b.saturated_fraction, 1)} % of the run`);
      named(charts.sliding, `Sliding variable of the sliding mode run, ${run}: inside the layer ` +
        `\u00b1${fmt(values.boundary_layer)} m/s ${s.inLayerPct.toFixed(0)} % of the time after ${result.late} s`);
      return;
    }
    if (twoRuns) {
      const [a, b] = result.plantMetrics, name = result.labels[1];
      const ts = x => (x.settling_time === null ? "not settled" : `settling ${x.settling_time.toFixed(2)} s`);
      named(charts.depth, `Depth against the shaped reference over ${tFinal.toFixed(0)} s, ${run}: nominal plant ` +
        `${ts(a)}, overshoot ${fixed(a.overshoot_pct, 2)} %; ${name} ${ts(b)}, overshoot ` +
        `${fixed(b.overshoot_pct, 2)} %`);
      const speed = x => shownNumber(x.peak_speed, 3);
      named(charts.speed, `Vertical speed, ${run}: peak ${speed(a)} m/s (nominal) and ${speed(b)} m/s (${name}) ` +
        `against the limit ${vehicle.speed_max} m/s`);
      named(charts.thrust, `Thrust, ${run}: saturated ${fixed(100 * a.saturated_fraction, 1)} % (nominal) and ` +
        `${fixed(100 * b.saturated_fraction, 1)} % (${name}) of the run, limit ${fixed(vehicle.thrust_max, 1)} N`);
      return;
    }
    const m = result.metrics;
    const settled = m.settling_time === null ? "not settled" : `settling ${m.settling_time.toFixed(1)} s`;
    const hunting = result.cycle ? `; limit cycle of \u00b1${result.cycle.depth_amplitude.toFixed(3)} m, period ` +
      `${result.cycle.period.toFixed(0)} s` : "";
    named(charts.depth, `Depth against the reference over ${tFinal} s, ${run}: overshoot ` +
      `${fixed(m.overshoot_pct, 2)} %, ${settled}${hunting}`);
    named(charts.speed, `Vertical speed over ${tFinal} s, ${run}: peak ${shownNumber(m.peak_speed, 3)}` +
      ` m/s against ` +
      `the limit ${vehicle.speed_max} m/s`);
    named(charts.thrust, `Thrust over ${tFinal} s, ${run}: peak ${fixed(m.peak_thrust, 1)} N, limit ` +
      `${fixed(vehicle.thrust_max, 1)} N, saturated ${fixed(100 * m.saturated_fraction, 1)} % of the run`);
  }

  // What the plots compare: `base`, the run before the change under way (drawn faint: the ghost), and `pinned`, a
  // run the reader keeps. Each is {t, z, w, u, r, tEnd} of a lab's first run. `fit` is the axes the runs drawn
  // ask for; `shown` the axes drawn, which widen and never shrink until the reader refits them.
  const compare = {base: null, pinned: null, current: null};
  const axes = {shown: null};
  const traceOf = (run, tEnd) => ({t: run.t, z: run.z, w: run.w, u: run.u, r: run.r, tEnd, setting: setting(),
    metrics: publicMetrics(result)});

  function draw(runs, vehicle, tFinal) {
    const {t, r} = runs[0];
    // as rovlib's labs of a shaped move
    const tEnd = (twoRuns || moveRun) && result.move ? niceUp(tFinal) : tFinal;
    const others = {ghost: compare.base, pinned: compare.pinned};
    const fitRuns = compare.pinned ? [...runs, compare.pinned] : runs;
    const fitted = limitsFor(fitRuns, result.openLoop ? openLoopFit(result.openLoop) : vehicle,
      Math.max(tEnd, compare.pinned ? compare.pinned.tEnd : 0));
    if (charts.sliding) {
      const phi = values.boundary_layer;
      fitted.s = [-niceUp(5 * phi), niceUp(5 * phi)];
    }
    axes.shown = widenLimits(axes.shown, fitted);
    view.limits = axes.shown;
    view.thrustMax = vehicle.thrust_max;
    const xEnd = view.limits.x[1];
    const saturated = Array.from(t, (_, i) => (runs.some(run => Math.abs(run.u_cmd[i]) > vehicle.thrust_max)
      ? vehicle.thrust_max : null));
    const columns = (chart, quantity, limit) => {
      // the lab's own series on its grid, the ghost and the pinned run on theirs, then all on one grid that reaches
      // the end of the time axis (the limit lines span it)
      const own = chart.rovSeries.filter(key => key === "r" || key === "sat" || (key && key.run !== undefined));
      const traces = chart.rovSeries.filter(key => key && key.trace && others[key.trace]);
      const tables = [[t, ...own.map(key => (key === "r" ? r : key === "sat" ? saturated : runs[key.run][quantity]))],
        ...traces.map(key => [others[key.trace].t, others[key.trace][quantity]])];
      let [x, ...ys] = alignRuns(tables);
      if (x.length && x[x.length - 1] < xEnd) {
        x = [...x, xEnd];
        ys = ys.map(y => [...y, undefined]);
      }
      const column = new Map([...own, ...traces].map((key, i) => [key, ys[i]]));
      const filled = value => new Float64Array(x.length).fill(value);
      return [x, ...chart.rovSeries.map(key => (key === "limit+" ? filled(limit) : key === "limit-" ? filled(-limit)
        : key === "terminal" ? filled(terminalSpeed(result.openLoop)) : column.get(key) || []))];
    };
    charts.depth.setData(columns(charts.depth, "z", 0));
    charts.speed.setData(columns(charts.speed, "w", vehicle.speed_max));
    charts.thrust.setData(columns(charts.thrust, "u", vehicle.thrust_max));
    if (charts.sliding) {
      const phi = values.boundary_layer, n = t.length;
      const filled = value => new Float64Array(n).fill(value);
      charts.sliding.setData([t, result.sliding.s, filled(phi), filled(-phi)]);
    }
    compare.current = traceOf(runs[0], tEnd);
    showLegends();
  }

  function showLegends() {
    // the ghost's and the pinned run's legend entries show only while they are drawn
    for (const chart of [charts.depth, charts.speed, charts.thrust]) {
      const rows = [...chart.root.querySelectorAll(".u-legend .u-series")];
      chart.series.forEach((series, i) => {
        const key = chart.rovSeries[i - 1];
        if (!key || !key.trace) return;
        const row = rows.find(el => el.querySelector(".u-label")?.textContent === series.label);
        const y = chart.data[i];
        // hidden in place where the lab is wide, so that the plots below keep their place (page.css)
        if (row) row.classList.toggle("rov-lab-absent", !(y && Array.prototype.some.call(y, v => Number.isFinite(v))));
      });
    }
  }

  function clear() {
    // an infeasible setting: no lines (the axes stay), and the message over the plots
    for (const chart of Object.values(charts)) chart.setData([[], ...chart.rovSeries.map(() => [])]);
    showLegends();
  }

  function redraw() {
    // the same run, with what it is compared with (after a pin, an unpin or a refit)
    const vehicle = config.vehicles[values.vehicle];
    if (result.response) draw(result.responses || [result.response], vehicle, result.tFinal);
    else clear();
  }

  /** A change begins: the run drawn now becomes the ghost (kept through a slider's drag, until its release). */
  function beginChange() {
    if (compare.current) compare.base = compare.current;
  }

  const held = new Map([[readout, 0], [status, 0]]);
  function holdLayout() {
    // the readout and the verdict above the plots never shrink while the reader moves the sliders (an infeasible
    // setting has fewer lines): the plots stay where they are
    for (const [box, height] of held) {
      box.style.minHeight = "";
      const h = Math.max(height, box.offsetHeight);
      held.set(box, h);
      if (h) box.style.minHeight = `${h}px`;
    }
  }

  let announceTimer = null;
  function announceLater(vehicle) {
    if (announceTimer !== null) clearTimeout(announceTimer);
    const line = announcement(labName, result, vehicle, config);
    announceTimer = setTimeout(() => {
      announceTimer = null;
      announcer.textContent = line;
    }, ANNOUNCE_MS);
  }

  function update(announce = true) {
    const start = performance.now();
    const vehicle = config.vehicles[values.vehicle];
    result = runLab(config, labName, values);
    if (result.response) draw(result.responses || [result.response], vehicle, result.tFinal);
    else clear();
    overlay.textContent = result.response ? "" : `No run: ${result.message}`;
    describe(vehicle, result.tFinal);
    const shown = readoutHtml(labName, values, result, vehicle, config);
    status.innerHTML = shown.verdict;
    readout.innerHTML = shown.body;
    holdLayout();
    printNote.textContent = `Printed at ${setting()}. The live lab, with its sliders, is on this page of the ` +
      `HTML book: ${location.href.split("#")[0]}`;
    if (announce) announceLater(vehicle);
    const m = publicMetrics(result);
    const data = {overshootPct: m.overshoot_pct, settlingTime: m.settling_time, peakSpeed: m.peak_speed,
      peakThrust: m.peak_thrust, saturatedFraction: m.saturated_fraction};
    if (m.plants) {
      const other = m.plants[1] || {};
      Object.assign(data, {settlingRatio: m.settling_ratio, mismatchSettlingRatio: other.settling_ratio ?? null,
        mismatchOvershootPct: other.overshoot_pct ?? null, mismatchPeakSpeed: other.peak_speed ?? null,
        mismatchMeets: other.meets ?? null});
    }
    for (const [key, value] of Object.entries(data)) readout.dataset[key] = value === null ? "" : String(value);
    readout.dataset.meets = String(m.meets);
    root.dataset.state = result.response ? "ready" : "infeasible";
    api.lastUpdateMs = performance.now() - start;
    return m;
  }

  const afterDraw = () => new Promise(resolve => queueMicrotask(resolve));  // uPlot commits in a microtask
  let pending = null;
  let gesture = false;
  const onInput = name => () => {
    if (!gesture) { beginChange(); gesture = true; }
    const c = controls[name];
    values[name] = c.read();
    if (c.show) c.show(values[name]);
    if (!pending) pending = requestAnimationFrame(() => { pending = null; update(); });
  };
  for (const name of Object.keys(controls)) {
    const input = controls[name].input;
    input.addEventListener(input.type === "range" ? "input" : "change", onInput(name));
    input.addEventListener("change", () => { gesture = false; });  // a slider released, a key, a choice made
  }
  pin.addEventListener("click", () => {
    compare.pinned = compare.pinned ? null : compare.current;
    pin.textContent = compare.pinned ? "Unpin" : "Pin this run";
    pin.setAttribute("aria-pressed", String(!!compare.pinned));
    redraw();
    describe(config.vehicles[values.vehicle], result.tFinal);
    if (announceTimer !== null) clearTimeout(announceTimer);   // the verdict pending from the last change is stale
    announceTimer = null;
    announcer.textContent = compare.pinned ? `Pinned the run at ${compare.pinned.setting}; it stays drawn, dotted, ` +
      "until it is unpinned" : "Unpinned the run";
  });
  refit.addEventListener("click", () => { axes.shown = null; redraw(); });
  if (classic) {
    classic.addEventListener("click", () => {
      const zn = zieglerNichols(config.ziegler_nichols.identified[values.vehicle], config.ziegler_nichols.lam,
        values.lam).pid;
      api.set({kp: zn.kp, ki: zn.ki, kd: zn.kd});
    });
  }

  const api = {
    /** Set parameters (physical values by name; clamped to the sliders' ranges), re-run, redraw. Resolves to
     *  the metrics {overshoot_pct, settling_time, peak_speed, peak_thrust, saturated_fraction, meets, ...}. */
    set(newValues) {
      for (const [name, value] of Object.entries(newValues)) {
        const c = controls[name];
        if (!c) return Promise.reject(new RangeError(`rovLab.set: unknown parameter ${name}`));
        const p = c.parameter;
        let v = value;
        if (p.kind === "choice") {
          if (!p.options.includes(v)) {
            return Promise.reject(new RangeError(`rovLab.set: ${name} must be one of ${p.options}`));
          }
        } else if (p.kind === "toggle") v = !!v;
        else {
          v = Number(v);
          if (!Number.isFinite(v)) return Promise.reject(new RangeError(`rovLab.set: ${name} must be a number`));
          v = clampValue(p, v);
        }
        values[name] = v;
        c.write(v);
      }
      if (pending) { cancelAnimationFrame(pending); pending = null; }
      if (!gesture) beginChange();
      const metrics = update();
      return afterDraw().then(() => metrics);
    },
    values: () => ({...values}),
    /** What the plots show: {time: [start, end] (the shared time axis [s]), traces (the series the depth plot
     *  draws: runs, reference, ghost, pinned run), depth [m], speed [m/s], thrust [N] (each plot's other axis,
     *  [low, high]; sliding [m/s] in the sliding mode lab), ghost, pinned (whether each is drawn)}. */
    view() {
      const l = view.limits, shown = key => [l[key][0], l[key][1]];
      const drawn = trace => charts.depth.rovSeries.some((key, i) => key && key.trace === trace &&
        drawnSeries([null, charts.depth.data[i + 1]]) > 0);
      return {time: shown("x"), traces: drawnSeries(charts.depth.data), depth: shown("z"), speed: shown("w"),
        thrust: shown("u"), ...(charts.sliding ? {sliding: shown("s")} : {}), ghost: drawn("ghost"),
        pinned: drawn("pinned")};
    },
    get result() { return result; },
    get charts() { return charts; },
    lastUpdateMs: 0,
    labName,
  };
  root.rovLab = api;

  const resize = () => {
    if (root.clientWidth >= PHONE_WIDTH) fold.open = more.open = true;  // wide: nothing folds (page.css)
    const w = width();
    for (const chart of Object.values(charts)) {
      const h = plotHeight(w, view.plotCount);
      if (chart.width !== w || chart.height !== h) chart.setSize({width: w, height: h});
    }
  };
  if (typeof ResizeObserver !== "undefined") new ResizeObserver(resize).observe(plots);
  window.addEventListener("resize", () => { for (const box of held.keys()) held.set(box, 0); holdLayout(); });
  watchTheme(Object.values(charts));
  printable(root, Object.values(charts));
  update(false);
  return api;
}

/** Mount every div.rov-lab of `doc`. */
export function mountAll(doc, config, uPlot) {
  return [...doc.querySelectorAll("div.rov-lab[data-lab]")].map(root => mountLab(root, config, uPlot));
}

// --- the minimum-time lab ---------------------------------------------------------------------------------------

/** rovlib.labs.readout.move_summary: the move's arcs, switch times and duration against T_min, the feedback. */
function moveSummaryHtml(result, vehicle) {
  const move = result.move, d = result.design, limits = move.model;
  const arcs = move.cruise_time > 0
    ? `full thrust for ${move.accelerate_time.toFixed(2)} s, a cruise of ${move.cruise_time.toFixed(2)} s at ` +
      `${move.peak_speed.toFixed(3)} m/s, full reverse thrust for ${move.brake_time.toFixed(2)} s`
    : `full thrust for ${move.accelerate_time.toFixed(2)} s up to ${move.peak_speed.toFixed(3)} m/s, full reverse ` +
      `thrust for ${move.brake_time.toFixed(2)} s`;
  return `The ${move.kind} move within thrust \u2264 ${limits.thrust_max.toFixed(1)} N ` +
    `(${(limits.thrust_max / vehicle.thrust_max).toFixed(2)} u<sub>max</sub>) and speed \u2264 ` +
    `${limits.speed_max.toFixed(3)} m/s (${(limits.speed_max / vehicle.speed_max).toFixed(2)} w<sub>max</sub>): ` +
    `${arcs}; the thrust switches at t = ${result.switchTimes.map(t => t.toFixed(2)).join(", ")} s. It takes ` +
    `T = ${move.duration.toFixed(2)} s, ${(move.duration / result.minimumTime).toFixed(3)} T<sub>min</sub> ` +
    `(T<sub>min</sub> = ${result.minimumTime.toFixed(2)} s at the full limits). Feedback: the 2-DOF design\u2019s ` +
    `FLC \u03bb = ${fmt(d.lam)} 1/s with an integral k<sub>i</sub> = ${fmt(d.gains.ki)} N/(m s).`;
}

/** The plots' names of the minimum-time lab: the move, its switch times, the run against it. */
function describeMove(named, charts, result, run, vehicle, tFinal) {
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

/** The minimum-time lab's own fields of rovLab.set's result: the move's kind, duration and switch times. */
function moveMetrics(metrics, result) {
  const move = result.move || null;
  Object.assign(metrics, {switch_times: move ? result.switchTimes.slice() : null,
    move_duration: move ? move.duration : null, move_kind: move ? move.kind : null});
}

// --- the robustness lab -------------------------------------------------------------------------------------------

/** rovlib.labs.readout.robustness_summary: the design and its law, the true plant, its point on the mismatch map. */
function robustnessSummaryHtml(values, result, vehicle, config) {
  const d = result.design, law = result.law, plant = result.plants[1], rule = config.labs.robustness.robustness;
  const what = (d.move ? `the book\u2019s robust 2-DOF design, its ${d.move.kind} move shaped for the nine plants, ` +
    `T = ${d.move.duration.toFixed(2)} s` : `the book\u2019s ${d.designName}`) +
    `, FLC \u03bb = ${fmt(d.lam)} 1/s; thrust law gains k<sub>error</sub> = ${fmt(law.k_error, 4)} N/m, ` +
    `k<sub>speed</sub> = ${fmt(law.k_speed, 4)} N s/m, k<sub>integral</sub> = ${fmt(law.k_integral, 4)} N/(m s)`;
  const force = values.disturbance;
  const trim = force !== 0 ? `a trim disturbance of ${fixed(force, 1)} N (${force > 0 ? "up" : "down"})`
    : "no trim disturbance";
  const span = list => [Math.min(...list), Math.max(...list)];
  const masses = span(rule.mass_factors), drags = span(rule.drag_factors);
  const box = values.mass_factor >= masses[0] && values.mass_factor <= masses[1] && values.drag_factor >= drags[0] &&
    values.drag_factor <= drags[1] ? "inside" : "outside";
  return `Design: ${what}; its model is the nominal ${vehicle.name} (m = ${fmt(vehicle.mass, 4)} kg, c = ` +
    `${fmt(vehicle.drag, 4)} kg/m). True plant: m = ${fmt(plant.mass, 4)} kg, c = ${fmt(plant.drag, 4)} kg/m, ` +
    `${trim}. On chapter 9\u2019s mismatch map this is the point (mass \u00d7${fmt(values.mass_factor)}, drag ` +
    `\u00d7${fmt(values.drag_factor)}), ${box} the box of the nine plants (mass \u00d7${masses[0]}\u2013` +
    `${masses[1]}, drag \u00d7${drags[0]}\u2013${drags[1]}).` + mapSvg(values, rule, result.meets, masses, drags);
}

/** A small picture of chapter 9's mismatch map: its axes (the sliders' ranges), the nine plants' box and the true
 *  plant's point, marked pass or fail (both runs meet the specification, or not). Decorative: the text says it. */
function mapSvg(values, rule, meets, masses, drags) {
  const w = 150, h = 110, pad = 22, [m0, m1] = [0.6, 1.4], [c0, c1] = [0.5, 1.5];
  const x = km => pad + (km - m0) / (m1 - m0) * (w - pad - 6);
  const y = kc => h - pad - (kc - c0) / (c1 - c0) * (h - pad - 6);
  const cls = meets ? "rov-lab-pass" : "rov-lab-fail";
  return ` <svg class="rov-lab-map" width="${w}" height="${h}" viewBox="0 0 ${w} ${h}" aria-hidden="true">` +
    `<rect x="${x(m0)}" y="${y(c1)}" width="${x(m1) - x(m0)}" height="${y(c0) - y(c1)}" fill="none" ` +
    `stroke="currentColor" stroke-width="1"/>` +
    `<rect x="${x(masses[0])}" y="${y(drags[1])}" width="${x(masses[1]) - x(masses[0])}" ` +
    `height="${y(drags[0]) - y(drags[1])}" fill="none" stroke="currentColor" stroke-dasharray="3 2"/>` +
    `<circle class="${cls}" cx="${x(values.mass_factor)}" cy="${y(values.drag_factor)}" r="4" fill="currentColor"/>` +
    `<text x="${w / 2}" y="${h - 4}" font-size="9" text-anchor="middle" fill="currentColor">mass \u00d7${m0}\u2013` +
    `${m1}</text><text x="8" y="${(h - pad) / 2}" font-size="9" text-anchor="middle" fill="currentColor" ` +
    `transform="rotate(-90 8 ${(h - pad) / 2})">drag \u00d7${c0}\u2013${c1}</text></svg>`;
}

/** The plots' names of the robustness lab: both runs and the true plant. */
function describeRobustness(named, charts, result, run, vehicle, tFinal) {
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

// --- the open-loop lab (chapter 1; numerics in open_loop.js) ------------------------------------------------------

/** The open-loop lab's verdict in words (rovlib.labs.open_loop.verdict_text, word for word). */
export function openLoopVerdict(summary, tFinal) {
  const run = summary.closed, limit = summary.vehicle.speed_max, speed = v => `${shownNumber(v, 3)} m/s`;
  let first;
  if (run.rate === 0) first = "No net force (u = d): the vehicle stays at rest.";
  else {
    const side = run.terminal_speed > limit ? "above" : "within", way = run.net_force > 0 ? "down" : "up";
    const late = summary.runT95 * run.t95 <= tFinal ? "" : ` (the run of ${tFinal} s ends before it settles)`;
    first = `Terminal speed ${speed(run.terminal_speed)} ${way}, ${side} the speed limit ${limit} m/s; 95 % of it ` +
      `after ${shownNumber(run.t95, 1)} s${late}.`;
  }
  const second = summary.limitReachable
    ? `At full thrust the terminal speed is ${speed(summary.fullThrustSpeed)}: the speed limit is reachable, from a ` +
      `thrust fraction of ${shownNumber(summary.limitFraction, 3)} on.`
    : `At full thrust the terminal speed is ${speed(summary.fullThrustSpeed)}, below the speed limit ${limit} m/s: ` +
      `${summary.vehicle.name} cannot reach its speed limit.`;
  return `${first} ${second}`;
}

function openLoopReadoutHtml(result) {
  if (!result.openLoop) {
    return {verdict: `<p class="rov-lab-verdict rov-lab-message"><b>\u26a0 ${result.message || "No run."}</b></p>`,
      body: ""};
  }
  const s = result.openLoop, c = s.closed, v = s.vehicle, speed = x => `${shownNumber(x, 3)} m/s`;
  const rows = [
    ["terminal speed \u221a(|u \u2212 d|/c)", speed(c.terminal_speed), `speed limit ${v.speed_max} m/s`,
      c.terminal_speed > v.speed_max ? "above" : "within"],
    ["time to 95 % of it", Number.isFinite(c.t95) ? `${shownNumber(c.t95, 1)} s` : NO_RUN, `run ${result.tFinal} s`,
      ""],
    ["terminal speed at full thrust", speed(s.fullThrustSpeed), `speed limit ${v.speed_max} m/s`,
      s.limitReachable ? "reachable" : "out of reach"],
    ["simulation against the closed form", `${result.gap.toExponential(1)} m/s`, "largest speed gap", ""],
  ];
  const table = '<div class="rov-lab-scroll"><table class="rov-lab-table"><thead><tr><th scope="col">quantity</th>' +
    '<th scope="col">value</th><th scope="col">against</th><th scope="col">verdict</th></tr></thead><tbody>' +
    rows.map(([name, value, limit, word]) => `<tr><th scope="row">${name}</th><td>${value}</td>` +
      `<td class="rov-lab-limit">${limit}</td><td>${word}</td></tr>`).join("") + "</tbody></table></div>";
  return {verdict: `<p class="rov-lab-verdict">${openLoopVerdict(s, result.tFinal)}</p>`,
    body: `${table}<p class="rov-lab-summary">True plant m = ${fixed(s.plant.mass, 1)} kg, c = ` +
      `${fixed(s.plant.drag, 1)} kg/m; applied thrust u = ${fixed(c.thrust, 1)} N, disturbance d = ` +
      `${fixed(c.disturbance, 1)} N.</p>`};
}

function openLoopMetrics(metrics, result) {
  const s = result.openLoop;
  metrics.terminal_speed = s ? s.closed.terminal_speed : null;
  metrics.t95 = s && Number.isFinite(s.closed.t95) ? s.closed.t95 : null;
  metrics.full_thrust_speed = s ? s.fullThrustSpeed : null;
  metrics.limit_reachable = s ? s.limitReachable : null;
  metrics.limit_fraction = s && Number.isFinite(s.limitFraction) ? s.limitFraction : null;
  metrics.speed_gap = s ? result.gap : null;
}

/** A vehicle for the axes of an open-loop run: its true drag, and a thrust that holds the full thrust and the
 *  disturbance together, so that the speed axis holds any terminal speed of the setting. */
function openLoopFit(summary) {
  const p = summary.plant;
  return {...summary.vehicle, drag: p.drag, thrust_max: p.thrust_max + Math.abs(summary.closed.disturbance)};
}

/** The signed terminal speed of an open-loop setting [m/s] (0 with no net force). */
function terminalSpeed(summary) {
  return Math.sign(summary.closed.net_force) * summary.closed.terminal_speed;
}

function openLoopCharts(charts, palette) {
  // the open loop follows no reference: the depth plot draws none; the speed plot adds the terminal speed
  const depth = charts.depth, r = depth.rovSeries.indexOf("r");
  depth.delSeries(r + 1);
  depth.rovSeries.splice(r, 1);
  const speed = charts.speed;
  speed.addSeries({label: "terminal speed", stroke: palette.colors[3], dash: [1, 3], width: 1.6}, speed.series.length);
  speed.rovSeries.push("terminal");
}

function describeOpenLoop(named, charts, result, run, tFinal) {
  const s = result.openLoop, c = s.closed, last = result.response.z.length - 1;
  named(charts.depth, `Depth over ${tFinal} s, ${run}: simulated and closed form, ${shownNumber(result.response.z[last],
    2)} m at the end`);
  named(charts.speed, `Vertical speed, ${run}: terminal speed ${shownNumber(c.terminal_speed, 3)} m/s, 95 % of it ` +
    `after ${Number.isFinite(c.t95) ? `${shownNumber(c.t95, 1)} s` : "never (no net force)"}, against the speed ` +
    `limit ${s.vehicle.speed_max} m/s`);
  named(charts.thrust, `Thrust, ${run}: constant ${fixed(c.thrust, 1)} N, limit ${fixed(s.plant.thrust_max, 1)} N`);
}

// --- the comparison lab (chapter 6) -----------------------------------------------------------------------------

/** rovlib.labs.comparison.comparison_html: each design's settling time under the chosen definition beside Table 1's
 *  printed t_s, its overshoot, peak thrust and saturated share, one column per design (stacked on a phone). */
function comparisonReadoutHtml(values, result, vehicle, config) {
  const labels = result.labels, runs = result.plantMetrics.length ? result.plantMetrics : null;
  const spec = result.specification || config.specification;
  const each = f => (runs ? runs.map(f) : labels.map(() => NO_RUN));
  const settled = m => m.settling_time !== null;
  const rows = [
    [`t<sub>s</sub>, ${values.settling}`, each(m => (settled(m) ? `${m.settling_time.toFixed(1)} s` : "not settled"))],
    ["Table 1\u2019s printed t<sub>s</sub>", runs ? result.printed.map(p => `${p.toFixed(1)} s`) : each(null)],
    ["simulated minus printed", each((m, k) => (settled(m) ? `${shownNumber(m.settling_time - result.printed[k], 1)} s`
      : NO_RUN))],
    ["overshoot", each(m => `${shownNumber(m.overshoot_pct, 2)} %`)],
    ["peak thrust", each(m => `${fixed(m.peak_thrust, 1)} N (${fixed(m.peak_thrust / vehicle.thrust_max, 2)} of the ` +
      "limit)")],
    ["thrust saturated", each(m => (m.saturated_fraction > 0 ? `${shownNumber(100 * m.saturated_fraction, 1)} % of ` +
      "the run" : "never"))],
  ];
  const table = '<div class="rov-lab-scroll"><table class="rov-lab-table rov-lab-plants rov-lab-comparison"><thead>' +
    '<tr><th scope="col">metric</th>' + labels.map(l => `<th scope="col">${l}</th>`).join("") + "</tr></thead><tbody>" +
    rows.map(([name, texts]) => `<tr><th scope="row">${name}</th>` +
      texts.map((text, k) => `<td data-label="${labels[k]}">${text}</td>`).join("") + "</tr>").join("") +
    "</tbody></table></div>";
  let verdict, words = "";
  if (runs) {
    // above the plots, short: each design's verdict and what it breaks (the spoken clauses); under the table, the
    // words with their limits (rovlib.labs.readout.clause_text)
    const unstable = labels.filter((_, k) => result.designPoles[k].some(p => p.re >= 0));
    const warning = unstable.length ? `<b class="rov-lab-message">\u26a0 Unstable linear loop: ${unstable.join(", ")}.` +
      "</b> " : "";
    const broken = k => clauses(result.plantViolations[k], runs[k], spec, vehicle);
    verdict = `<p class="rov-lab-verdict">${warning}` + labels.map((label, k) => (broken(k).length === 0
      ? `${label} meets the paper\u2019s specification.`
      : `${label} fails: ${broken(k).map(c => c.sentence).join(", ")}.`)).join(" ") + "</p>";
    words = '<p class="rov-lab-summary">' + labels.map((label, k) => (broken(k).length === 0
      ? `${label}: meets the paper\u2019s specification.`
      : `${label}: does not meet the paper\u2019s specification: ${broken(k).map(c => c.text).join("; ")}.`))
      .join(" ") + "</p>";
  } else {
    verdict = `<p class="rov-lab-verdict rov-lab-message"><b>\u26a0 ${result.message || "No run."}</b></p>`;
  }
  const gains = {printed: "Table 1\u2019s gains as printed (K<sub>1</sub>, K<sub>2</sub>, K<sub>i</sub> read as " +
    "k<sub>p</sub>, k<sub>d</sub>, k<sub>i</sub>)", recipes: "the paper\u2019s recipes recomputed: " +
    "Ziegler\u2013Nichols\u2019 classic table, the paper\u2019s poles \u22120.625, \u22120.675, \u221238.2 1/s, " +
    "Bryson\u2019s weights at \u03c1 = 1", tuned: "the book\u2019s designs, tuned to meet the specification"};
  const line = runs ? `${vehicle.name}, ${fmt(values.step)} m step, run of ${result.tFinal.toFixed(0)} s; settled: ` +
    `within the ${100 * spec.band} % band by the end of the run` +
    (spec.hold ? `, in it for more than the last ${spec.hold} s` : "") +
    `. Gains: ${gains[values.gains]}; FLC \u03bb = ${fmt(result.design.lam)} 1/s.` : "";
  return {verdict, body: `${table}${words}<p class="rov-lab-summary">${line}</p>`};
}

/** The plots' names of the comparison lab: the three designs' settling, overshoot, speed and thrust. */
function describeComparison(named, charts, result, run, vehicle, tFinal) {
  const each = f => result.labels.map((label, k) => `${label} ${f(result.plantMetrics[k])}`).join("; ");
  const ts = m => (m.settling_time === null ? "not settled" : `settling ${m.settling_time.toFixed(1)} s`);
  named(charts.depth, `Depth of the three designs over ${tFinal.toFixed(0)} s, ${run}: ` +
    each(m => `${ts(m)}, overshoot ${fixed(m.overshoot_pct, 2)} %`));
  named(charts.speed, `Vertical speed, ${run}: peak ` + each(m => `${shownNumber(m.peak_speed, 3)} m/s`) +
    `, against the limit ${vehicle.speed_max} m/s`);
  named(charts.thrust, `Thrust, ${run}: peak ` + each(m => `${fixed(m.peak_thrust, 1)} N`) +
    `, limit ${fixed(vehicle.thrust_max, 1)} N`);
}
