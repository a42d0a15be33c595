// The static labs' readout (rovlib.labs.readout): the verdict in words and in the digits the readout shows, the
// readout's tables and summary lines, the announcement of a new run and the metrics rovLab.set returns.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {formatPole} from "./designs.js";
import {fixed, fmt, shownNumber} from "./format.js";
import {mpcSummary} from "./mpc_lab.js";

// A violation from the engine names its clause as the configuration does ("overshoot", "speed", ...).
const violationKind = v => v.clause;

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

// --- the step labs ---------------------------------------------------------------------------------------------------

function mark(ok) {
  return ok ? '<b class="rov-lab-pass">\u2713 pass</b>' : '<b class="rov-lab-fail">\u2717 fail</b>';
}

const NO_RUN = "\u2013";

/** What a violation (specification.js's message, read by its kind) breaks, with the digits that show it: the value and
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
  if (labName === "mpc") return mpcSummary(result);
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

// --- the 2-DOF lab ---------------------------------------------------------------------------------------------------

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

// --- the real vehicle and sliding mode labs: their summary lines -----------------------------------------------------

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

// --- every lab -------------------------------------------------------------------------------------------------------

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
  if (labName === "mpc") return result.message ? `${verdict} ${firstSentence(result.message)}` : verdict;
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

// --- the minimum-time lab --------------------------------------------------------------------------------------------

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

/** The minimum-time lab's own fields of rovLab.set's result: the move's kind, duration and switch times. */
function moveMetrics(metrics, result) {
  const move = result.move || null;
  Object.assign(metrics, {switch_times: move ? result.switchTimes.slice() : null,
    move_duration: move ? move.duration : null, move_kind: move ? move.kind : null});
}

// --- the robustness lab ----------------------------------------------------------------------------------------------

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

// --- the open-loop lab (chapter 1; numerics in open_loop.js) ---------------------------------------------------------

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

// --- the comparison lab (chapter 6) ----------------------------------------------------------------------------------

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
