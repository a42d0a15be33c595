// The page side of the static labs: controls, three uPlot panels and the readout of each div.rov-lab.
//
// mountLab(root, config, uPlot) builds one lab inside `root` (a div.rov-lab with data-lab = flc, pid,
// pole_placement, lqr or two_dof) from the configuration rovlib writes (rovlib/labs/web.py), and sets root.rovLab =
// {set(values) -> Promise of metrics, values(), result}. Every control is a labelled <input type=range> (the
// exponent for a logarithmic slider, the index for a stepped one), a <select name=vehicle> or a checkbox; moving
// one re-runs the lab (engine.js) and redraws. The readout is an aria-live region whose data-* attributes carry
// the metrics. The 2-DOF lab runs two plants, the nominal one and a chosen mismatch: its panels draw both runs
// and its readout sets them side by side. mountAll(document, config, uPlot) mounts every lab of a page.

import {formatPole, runLab, zieglerNichols} from "./engine.js";

const NICE = [1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10];

/** Smallest round number (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten) >= value > 0. */
export function niceUp(value) {
  const exponent = Math.floor(Math.log10(value)), mantissa = value / 10 ** exponent;
  return NICE.find(n => n >= mantissa * (1 - 1e-12)) * 10 ** exponent;
}

const fmt = (x, digits = 3) => {
  if (x === null || x === undefined || !Number.isFinite(x)) return String(x);
  const text = Math.abs(x) >= 1e-3 && Math.abs(x) < 1e5 ? String(Number(x.toPrecision(digits)))
    : x === 0 ? "0" : x.toExponential(digits - 1).replace("e+", "e");
  return text.replace(/^-/, "\u2212");
};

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

function buildControl(parameter, id, value, config) {
  const wrap = element("div", {class: `rov-lab-control rov-lab-${parameter.kind}`});
  if (parameter.kind === "choice") {
    const select = element("select", {id, name: parameter.name});
    for (const option of parameter.options) {
      const v = config.vehicles[option];
      select.append(element("option", {value: option, text: v ? `${option} (m = ${fmt(v.mass, 4)} kg, ` +
        `thrust \u2264 ${fmt(v.thrust_max, 3)} N, speed \u2264 ${fmt(v.speed_max)} m/s)` : option}));
    }
    select.value = value;
    wrap.append(element("label", {for: id, text: parameter.description}), select);
    return {wrap, input: select, read: () => select.value, write: v => { select.value = v; }};
  }
  if (parameter.kind === "toggle") {
    const box = element("input", {type: "checkbox", id, name: parameter.name});
    box.checked = !!value;
    const hint = parameter.name === "anti_windup" ? " (back-calculation)" : "";
    wrap.append(box, element("label", {for: id, text: ` ${parameter.description}${hint}`}));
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
  const label = element("label", {for: id, text: parameter.description});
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

function makeCharts(uPlot, container, palette, width, view, labels = null) {
  // view: {limits, thrustMax}, read by the scales' ranges and the saturation fill on every redraw; `labels`
  // names two runs (the 2-DOF lab: nominal plant, mismatch), drawn as rovlib's lab figure draws them
  const [blue, vermillion] = palette.colors, black = palette.colors[6], green = palette.colors[2];
  const second = labels ? [labels[1]] : [];
  const other = {stroke: green, dash: [6, 3]};
  const limitDash = [5, 3], thrustDash = [6, 2, 1, 2], hidden = "rov-lab-nolegend";
  const chart = (title, yLabel, key, series, dir = 1) => {
    const target = element("div", {class: "rov-lab-plot", role: "img", "aria-label": `${title}: live plot`});
    container.append(target);
    return new uPlot({
      width, height: 150, title, legend: {show: true, live: false},
      cursor: {show: false}, select: {show: false},
      scales: {x: {time: false, range: () => view.limits.x}, y: {range: () => view.limits[key], dir}},
      axes: [{label: "time t [s]", size: 34, labelSize: 14}, {label: yLabel, size: 58, labelSize: 14}],
      series: [{label: "t", class: hidden}, ...series],
    }, [[0, 1], ...series.map(() => [0, 0])], target);
  };
  const depth = chart("Depth (positive down)", "depth z [m]", "z", [
    {label: "reference r", stroke: black, dash: [2, 2], width: 1},
    {label: labels ? `depth z, ${labels[0]}` : "depth z", stroke: blue, width: 2},
    ...second.map(label => ({label: `depth z, ${label}`, ...other, width: 2})),
  ], -1);
  const speed = chart("Vertical speed", "speed z\u2032 [m/s]", "w", [
    {label: labels ? `speed, ${labels[0]}` : "speed z\u2032", stroke: blue, width: 1.6},
    ...second.map(label => ({label: `speed, ${label}`, ...other, width: 1.6})),
    {label: "speed limit", stroke: palette.limit, dash: limitDash, width: 1},
    {label: "speed limit", stroke: palette.limit, dash: limitDash, width: 1, class: hidden},
  ]);
  const alpha = Math.round(255 * palette.saturation_alpha).toString(16).padStart(2, "0");
  const thrust = chart("Thrust", "thrust u [N]", "u", [
    {label: "saturated", stroke: palette.saturation + alpha, width: 0, fill: palette.saturation + alpha,
      fillTo: () => -view.thrustMax, spanGaps: false, points: {show: false}},
    {label: labels ? `thrust, ${labels[0]}` : "applied thrust u", stroke: blue, width: 1.6},
    ...second.map(label => ({label: `thrust, ${label}`, ...other, width: 1.6})),
    {label: "thrust limit", stroke: vermillion, dash: thrustDash, width: 1},
    {label: "thrust limit", stroke: vermillion, dash: thrustDash, width: 1, class: hidden},
  ]);
  return {depth, speed, thrust};
}

// --- readout ----------------------------------------------------------------------------------------------------

function mark(ok) {
  return ok ? '<b class="rov-lab-pass">\u2713 pass</b>' : '<b class="rov-lab-fail">\u2717 fail</b>';
}

function summary(labName, values, result, vehicle, config) {
  const d = result.design, law = result.law;
  if (!d) return "";
  const poles = result.poles.map(formatPole).join(", ");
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

function twoDofReadoutHtml(values, result, vehicle, config) {
  // rovlib.labs.readout.plants_html: the two runs side by side, each clause marked pass or fail
  const parts = [];
  if (result.message) parts.push(`<p class="rov-lab-message"><b>\u26a0 ${result.message}</b></p>`);
  const runs = result.plantMetrics, spec = config.specification;
  if (runs && runs.length) {
    const tMin = result.minimumTime;
    const failed = result.plantViolations.map(v => new Set(v.map(x => x.clause)));
    const cell = (k, text, clause) => `${text}${clause ? " " + mark(!failed[k].has(clause)) : ""}`;
    const rows = [
      ["t<sub>s</sub> / T<sub>min</sub>", "as small as possible",
        runs.map(m => m.settling_time === null ? "\u2013" : (m.settling_time / tMin).toFixed(3)), null],
      ["2 % settling time", `within the ${100 * spec.band} % band by the end of the run`,
        runs.map(m => m.settling_time === null ? "not settled" : `${m.settling_time.toFixed(2)} s`), "settling"],
      ["overshoot", `\u2264 ${spec.overshoot_max_pct} %`, runs.map(m => `${m.overshoot_pct.toFixed(2)} %`),
        "overshoot"],
      ["peak speed / limit", `\u2264 ${vehicle.speed_max} m/s (${vehicle.name} limit)`,
        runs.map(m => `${(m.peak_speed / vehicle.speed_max).toFixed(3)} (${m.peak_speed.toFixed(3)} m/s)`), "speed"],
      ["peak thrust / limit", `thrust limit ${vehicle.thrust_max.toFixed(1)} N`,
        runs.map(m => (m.peak_thrust / vehicle.thrust_max).toFixed(3)), null],
      ["thrust saturated", spec.allow_saturation ? "allowed" : "never",
        runs.map(m => m.saturated_fraction > 0 ? `${(100 * m.saturated_fraction).toFixed(1)} % of the run` : "never"),
        spec.allow_saturation ? null : "saturation"],
      ["final error", `|e<sub>ss</sub>| \u2264 ${100 * spec.error_max} cm`,
        runs.map(m => `${(100 * m.steady_state_error).toFixed(2)} cm`), "steady-state error"],
    ];
    const labels = result.labels;
    parts.push('<table class="rov-lab-table rov-lab-plants"><thead><tr><th scope="col">metric</th>' +
      '<th scope="col">paper\u2019s specification</th>' +
      labels.map(l => `<th scope="col">${l}</th>`).join("") + "</tr></thead><tbody>" +
      rows.map(([name, limit, texts, clause]) => `<tr><th scope="row">${name}</th><td>${limit}</td>` +
        texts.map((text, k) => `<td>${cell(k, text, clause)}</td>`).join("") + "</tr>").join("") +
      "</tbody></table>");
    const verdicts = labels.map((label, k) => result.plantViolations[k].length === 0
      ? `${label}: meets the paper\u2019s specification.`
      : `${label}: fails it: ${result.plantViolations[k].map(x => x.message).join("; ")}.`);
    parts.push(`<p class="rov-lab-verdict">${verdicts.join(" ")}</p>`);
  }
  const d = result.design;
  if (d) {
    const move = d.move;
    parts.push(`<p class="rov-lab-summary">${vehicle.name}, ${fmt(values.step)} m move, T<sub>min</sub> = ` +
      `${result.minimumTime.toFixed(2)} s, run of ${result.tFinal.toFixed(0)} s. Reference: the ${move.kind} move ` +
      `for ${d.robust ? "the nine mismatched plants" : "the nominal plant"}, T = ${move.duration.toFixed(2)} s, ` +
      `thrust \u2264 ${move.model.thrust_max.toFixed(1)} N, speed \u2264 ${move.model.speed_max.toFixed(3)} m/s. ` +
      `Feedback: FLC \u03bb = ${fmt(values.lam)} 1/s with an integral k<sub>i</sub> = ${fmt(d.gains.ki)} ` +
      "N/(m s).</p>");
  }
  return parts.join("");
}

function readoutHtml(labName, values, result, vehicle, config) {
  if (labName === "two_dof") return twoDofReadoutHtml(values, result, vehicle, config);
  const parts = [];
  if (result.message) parts.push(`<p class="rov-lab-message"><b>\u26a0 ${result.message}</b></p>`);
  const m = result.metrics, spec = config.specification;
  if (m) {
    const failed = new Set(result.violations.map(x => x.clause));
    const settling = m.settling_time !== null ? `${m.settling_time.toFixed(1)} s`
      : `not settled within ${result.tFinal} s`;
    const rows = [
      ["overshoot", `${m.overshoot_pct.toFixed(2)} %`, `\u2264 ${spec.overshoot_max_pct} %`,
        mark(!failed.has("overshoot"))],
      ["steady-state error", `${(100 * m.steady_state_error).toFixed(2)} cm`,
        `|e<sub>ss</sub>| \u2264 ${100 * spec.error_max} cm`, mark(!failed.has("steady-state error"))],
      ["peak speed", `${m.peak_speed.toFixed(3)} m/s`, `\u2264 ${vehicle.speed_max} m/s (${vehicle.name} limit)`,
        mark(!failed.has("speed"))],
      ["2 % settling time", settling, "as short as possible", m.settling_time === null ? mark(false) : ""],
      ["peak thrust", `${m.peak_thrust.toFixed(1)} N`, `thrust limit ${vehicle.thrust_max.toFixed(1)} N`, ""],
      ["thrust saturated",
        m.saturated_fraction > 0 ? `${(100 * m.saturated_fraction).toFixed(1)} % of the run` : "never",
        spec.allow_saturation ? "allowed" : "never", spec.allow_saturation ? "" : mark(!failed.has("saturation"))],
    ];
    parts.push('<table class="rov-lab-table"><thead><tr><th scope="col">metric</th><th scope="col">value</th>' +
      '<th scope="col">paper\u2019s specification</th><th scope="col">verdict</th></tr></thead><tbody>' +
      rows.map(([name, value, limit, verdict]) =>
        `<tr><th scope="row">${name}</th><td>${value}</td><td>${limit}</td><td>${verdict}</td></tr>`).join("") +
      "</tbody></table>");
    parts.push(`<p class="rov-lab-verdict">${result.meets ? "Meets the paper\u2019s specification."
      : "Fails the paper\u2019s specification: " + result.violations.map(x => x.message).join("; ") + "."}</p>`);
  }
  parts.push(`<p class="rov-lab-summary">${summary(labName, values, result, vehicle, config)}</p>`);
  return parts.join("");
}

function publicMetrics(result) {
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
      settling_ratio: p.settling_time === null ? null : p.settling_time / result.minimumTime,
      violations: result.plantViolations[k].slice()}));
    metrics.settling_ratio = metrics.plants.length ? metrics.plants[0].settling_ratio : null;
  }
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
    classic = element("button", {type: "button", class: "rov-lab-button",
      text: "Set k_p, k_i, k_d to the Ziegler\u2013Nichols gains of this vehicle and \u03bb"});
    form.append(classic);
  }
  const plots = element("div", {class: "rov-lab-plots"});
  const readout = element("div", {class: "rov-lab-readout", "aria-live": "polite", role: "status",
    "aria-atomic": "true"});
  root.append(heading, form, plots, readout);
  const width = () => Math.max(240, Math.floor(plots.clientWidth || root.clientWidth || 600));
  const view = {limits: {x: [0, 1], z: [0, 1], w: [-1, 1], u: [-1, 1]}, thrustMax: 1};
  const twoRuns = lab.design === "two_dof";
  const charts = makeCharts(uPlot, plots, config.palette, width(), view, lab.legend || null);
  let result = null;

  function draw(runs, vehicle, tFinal) {
    const {t, r} = runs[0], n = t.length;
    view.limits = limitsFor(runs, vehicle, twoRuns ? niceUp(tFinal) : tFinal);  // as rovlib's 2-DOF lab
    view.thrustMax = vehicle.thrust_max;
    const filled = value => new Float64Array(n).fill(value);
    const saturated = Array.from(t, (_, i) => (runs.some(run => Math.abs(run.u_cmd[i]) > vehicle.thrust_max)
      ? vehicle.thrust_max : null));
    charts.depth.setData([t, r, ...runs.map(run => run.z)]);
    charts.speed.setData([t, ...runs.map(run => run.w), filled(vehicle.speed_max), filled(-vehicle.speed_max)]);
    charts.thrust.setData([t, saturated, ...runs.map(run => run.u), filled(vehicle.thrust_max),
      filled(-vehicle.thrust_max)]);
    if (twoRuns) {
      const [a, b] = result.plantMetrics, name = result.labels[1];
      const ts = x => (x.settling_time === null ? "none" : `${x.settling_time.toFixed(2)} s`);
      charts.depth.root.setAttribute("aria-label", `Depth against the shaped reference over ${tFinal.toFixed(0)} s` +
        `: nominal plant settling ${ts(a)}, overshoot ${a.overshoot_pct.toFixed(2)} %; ${name} settling ${ts(b)}, ` +
        `overshoot ${b.overshoot_pct.toFixed(2)} %`);
      charts.speed.root.setAttribute("aria-label", `Vertical speed: peak ${a.peak_speed.toFixed(3)} m/s (nominal) ` +
        `and ${b.peak_speed.toFixed(3)} m/s (${name}) against the limit ${vehicle.speed_max} m/s`);
      charts.thrust.root.setAttribute("aria-label", `Thrust: saturated ${(100 * a.saturated_fraction).toFixed(1)}` +
        ` % (nominal) and ${(100 * b.saturated_fraction).toFixed(1)} % (${name}) of the run, limit ` +
        `${vehicle.thrust_max.toFixed(1)} N`);
      return;
    }
    const m = result.metrics;
    charts.depth.root.setAttribute("aria-label", `Depth against the reference over ${tFinal} s: step ` +
      `${fmt(values.step)} m, overshoot ${m.overshoot_pct.toFixed(2)} %, settling ${m.settling_time ?? "none"} s`);
    charts.speed.root.setAttribute("aria-label", `Vertical speed over ${tFinal} s: peak ${m.peak_speed.toFixed(3)}` +
      ` m/s against the limit ${vehicle.speed_max} m/s`);
    charts.thrust.root.setAttribute("aria-label", `Thrust over ${tFinal} s: peak ${m.peak_thrust.toFixed(1)} N, ` +
      `limit ${vehicle.thrust_max.toFixed(1)} N, saturated ${(100 * m.saturated_fraction).toFixed(1)} % of the run`);
  }

  function update() {
    const start = performance.now();
    const vehicle = config.vehicles[values.vehicle];
    result = runLab(config, labName, values);
    if (result.response) draw(result.responses || [result.response], vehicle, result.tFinal);
    readout.innerHTML = readoutHtml(labName, values, result, vehicle, config);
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
  const onInput = name => () => {
    const c = controls[name];
    values[name] = c.read();
    if (c.show) c.show(values[name]);
    if (!pending) pending = requestAnimationFrame(() => { pending = null; update(); });
  };
  for (const name of Object.keys(controls)) {
    const input = controls[name].input;
    input.addEventListener(input.type === "range" ? "input" : "change", onInput(name));
  }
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
      const metrics = update();
      return afterDraw().then(() => metrics);
    },
    values: () => ({...values}),
    get result() { return result; },
    get charts() { return charts; },
    lastUpdateMs: 0,
    labName,
  };
  root.rovLab = api;

  const resize = () => {
    const w = width();
    for (const chart of Object.values(charts)) if (chart.width !== w) chart.setSize({width: w, height: 150});
  };
  if (typeof ResizeObserver !== "undefined") new ResizeObserver(resize).observe(plots);
  update();
  return api;
}

/** Mount every div.rov-lab of `doc`. */
export function mountAll(doc, config, uPlot) {
  return [...doc.querySelectorAll("div.rov-lab[data-lab]")].map(root => mountLab(root, config, uPlot));
}
