// The page side of the static labs: mounts each div.rov-lab with its controls, plots and readout.
//
// mountLab(root, config, uPlot) builds one lab inside `root` (a div.rov-lab with data-lab = flc, pid,
// pole_placement, lqr, two_dof, ... or open_loop) from the configuration rovlib writes (rovlib/labs/web.py), and
// sets root.rovLab = {set(values) -> Promise of metrics, values(), view(), result}. Moving a control (controls.js)
// re-runs the lab (labs.js) and redraws (plots.js). The axes widen and never shrink while controls move (a button
// refits them); the run before the change under way is drawn faint (the ghost), and a button pins a run for
// comparison. The verdict, in words and in the digits the readout shows (readout.js), stands above the plots; the
// readout's data-* attributes carry the metrics. The 2-DOF lab runs two plants, the nominal one and a chosen
// mismatch: its panels draw both runs and its readout sets them side by side. mountAll(document, config, uPlot)
// mounts every lab of a page.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {zieglerNichols} from "./designs.js";
import {runLab} from "./labs.js";
import {fixed, fmt, shownNumber} from "./format.js";
import {element, subscripted} from "./dom.js";
import {buildControl, clampValue, valueText} from "./controls.js";
import {alignRuns, describeComparison, describeMove, describeOpenLoop, describeRobustness, drawnSeries, limitsFor,
  makeCharts, niceUp, openLoopCharts, openLoopFit, plotHeight, printable, slidingChart, terminalSpeed, watchTheme,
  widenLimits} from "./plots.js";
import {announcement, publicMetrics, readoutHtml} from "./readout.js";
// open_loop.js registers the open-loop lab with runLab when it loads, mpc_lab.js chapter 12's
import {runOpenLoop} from "./open_loop.js";
import {planTrace} from "./mpc_lab.js";

let labCount = 0;

/** A lab narrower than this [px] is laid out for a phone: its controls folded at first, its plots lower. */
export const PHONE_WIDTH = 576;

/** Milliseconds after the last change before the lab's one-line summary is announced. */
export const ANNOUNCE_MS = 500;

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
    plotCount: lab.design === "sliding_mode" ? 4 : 3, plan: lab.design === "mpc"};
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
    const others = {ghost: compare.base, pinned: compare.pinned, plan: view.plan ? planTrace(result) : null};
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
