// The numerics of chapter 12's lab (rovlib.labs.mpc): a model predictive controller designed for a vehicle and an
// 8 m step with the reader's horizon (in seconds: round(horizon / T) holds), effort weight, sample time and
// tightening, run by engine.js's one sampled loop on a true plant (the model's mass and drag times the reader's
// factors) with the seeded depth noise, and the plan it made at a chosen sample, from what it read then. No DOM.
// The law is mpc.js's; the designs' other numbers (margins, integral action, constants) come from the
// configuration rovlib writes (config.labs.mpc.mpc, rovlib.labs.web.mpc_parameters). An ES module for Node;
// book/_ext/weblab.py bundles it.

import {LAB_RUNNERS, depthNoise, measured} from "./labs.js";
import {simulateSampled} from "./simulation.js";
import {stepMetrics} from "./metrics.js";
import {stepReference} from "./references.js";
import {violations} from "./specification.js";
import {modelPredictive, predictedPlan} from "./mpc.js";

/** x >= 10 in Python's {:.Ng} exponent form for `digits` significant digits: 2e+07, 1.5e+06. */
function pythonExponent(x, digits) {
  const [mantissa, power] = Number(x.toPrecision(digits)).toExponential().split("e");
  return `${mantissa}e${power[0]}${power.slice(1).padStart(2, "0")}`;
}

/** The design's parameters at `values` (rovlib.labs.mpc's _mpc_design: rovlib.mpc.mpc_design with the horizon
 *  round(horizon / sample_time) holds and the effort weight replaced), for mpc.js's modelPredictive. Throws
 *  RangeError naming the parameter for a value out of range or a setting over the lab's work limit. */
export function mpcLabDesign(rule, values) {
  const base = rule.designs[values.vehicle]?.[values.robust ? "robust" : "nominal"];
  if (!base) throw new RangeError(`vehicle must be one of ${Object.keys(rule.designs).join(", ")}`);
  const check = (name, value, unit, low, high, lowOpen = false) => {
    if (typeof value !== "number" || !(lowOpen ? value > low : value >= low) || !(value <= high)) {
      throw new RangeError(`${name} must be in ${lowOpen ? "(" : "["}${low}, ${high}] ${unit}; got ${value}`);
    }
  };
  check("horizon", values.horizon, "s", 0, 1e4, true);
  check("sample_time", values.sample_time, "s", 0, 10, true);
  check("effort_weight", values.effort_weight, "s^4/m^2", 1e-12, 1e12);
  check("noise_std", values.noise_std, "m", 0, 1);
  check("plan_time", values.plan_time, "s", 0, 1e4);
  for (const name of ["mass_factor", "drag_factor"]) {
    check(name, values[name], "true/model ratio", ...rule.factor_range);
  }
  if (typeof values.robust !== "boolean") throw new RangeError(`robust must be true or false; got ${values.robust}`);
  const T = values.sample_time, holds = Math.round(values.horizon / T), runLength = rule.run_length[values.vehicle];
  const work = holds * holds * runLength / T;
  if (work > rule.max_work) {
    throw new RangeError(`${holds} holds over ${(runLength / T).toFixed(0)} samples is ${pythonExponent(work, 2)} ` +
      `units of work (holds squared times samples), more than the lab's ${pythonExponent(rule.max_work, 1)}: a ` +
      "redraw would be slow; shorten the horizon or lengthen the sample time");
  }
  if (holds < 2) throw new RangeError(`horizon / sample_time must be >= 2 holds; got ${holds}`);
  const model = base.model, limit = model.mass / Math.sqrt(model.drag * model.thrust_max);
  check("sample_time", T, "s (the vehicle's speed time constant m / sqrt(c thrust_max))", 0, limit, true);
  return {...base, sample_time: T, horizon: holds, effort_weight: values.effort_weight};
}

// The first sample's active sets of the last run of each vehicle, design and sample time: the next redraw's first
// sample starts from them (mpc.js's `start`), which changes how many solver iterations it takes, not its plan.
const starts = new Map();

/** The MPC lab at `values` {horizon [s], effort_weight, sample_time [s], robust, mass_factor, drag_factor,
 *  noise_std [m], plan_time [s], vehicle}: the run on the true plant, its metrics and verdict, and the plan made at
 *  the sample nearest plan_time (rovlib.labs.mpc.plan_at) with the constraints it kept. Returns runLab's fields
 *  and {plan ({t, z, w, v, u, cost} or null), limits ({speed, thrust, tightenedThrust} of the plan [m/s, N]),
 *  plant, minimumTime [s], qps, iterations (the QPs solved and the solver's iterations)}. An infeasible setting
 *  gives response null and a message. */
export function runMpc(config, lab, values) {
  const rule = lab.mpc;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    violations: [], meets: false, message, plan: null, limits: null, plant: null, minimumTime: null, qps: 0,
    iterations: 0});
  let design;
  try {
    design = mpcLabDesign(rule, values);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}. The figure still shows the last feasible setting.`);
  }
  const model = design.model, T = design.sample_time, tFinal = rule.run_length[values.vehicle];
  const plant = {name: `${model.name} (m x${values.mass_factor}, c x${values.drag_factor})`,
    mass: values.mass_factor * model.mass, drag: values.drag_factor * model.drag, thrust_max: model.thrust_max,
    speed_max: model.speed_max, mass_factor: values.mass_factor, drag_factor: values.drag_factor};
  const startKey = `${values.vehicle}|${design.robust}|${T}`;
  const controller = modelPredictive(design, {start: starts.get(startKey) || null});
  // the plan of the sample shown is the one the law made then: kept as the run passes that sample
  const last = Math.floor(tFinal / T + 1e-9), shown = Math.min(Math.round(Math.min(values.plan_time, tFinal) / T),
    last);
  let calls = 0, planned = null;
  const law = {
    thrustCommand: (z, w, integral, r) => {
      const u = controller.law.thrustCommand(z, w, integral, r);
      if (calls++ === shown) planned = {V: controller.lastPlan(), z, w, trim: design.k_integral * integral};
      return u;
    },
    integralRate: controller.law.integralRate,
  };
  let run;
  try {
    run = simulateSampled(plant, law, stepReference(rule.step), tFinal, T, {noise: depthNoise(config,
      values.noise_std)});
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), tFinal};
  }
  // as the kernel lab measures: rovlib.step_metrics with its default band and no hold
  starts.set(startKey, controller.firstActiveSets());
  const metrics = stepMetrics(measured(config, run), plant, rule.band, 0);
  const unmet = violations(config.specification, metrics, plant);
  const plan = planned && predictedPlan(design, planned.V, planned.z, planned.w, rule.step, planned.trim,
    shown * T);
  const minimumTime = rule.minimum_time[values.vehicle];
  let message = "";
  if (design.horizon * T < minimumTime) {
    message = `The horizon, ${design.horizon} holds of ${T} s, is shorter than the minimum-time move (T_min = ` +
      `${minimumTime.toFixed(1)} s): the first plan cannot reach the target, and the design falls back to soft ` +
      "constraints.";
  }
  if (plan === null) {
    message = `${message} No plan at t = ${Math.min(values.plan_time, tFinal)} s: every QP of that sample is ` +
      "infeasible; the controller brakes to rest there.".trim();
    message = message.trim();
  }
  const speedLimit = (1 - design.speed_margin) * model.speed_max;
  const limits = {speed: speedLimit, thrust: model.thrust_max,
    tightenedThrust: design.robust ? model.thrust_max * (1 - design.thrust_margin *
      Math.min(1, (design.horizon - 1) / design.tightening_samples)) : null};
  return {design, law: controller.law, poles: null, tFinal, response: run, metrics, violations: unmet,
    meets: unmet.length === 0, message, plan, limits, plant, minimumTime, qps: controller.stats.qps,
    iterations: controller.stats.iterations};
}

LAB_RUNNERS.mpc = runMpc;

/** The plan of a result as a trace the plots draw beside the run ({t, z, w, u} on the plan's N + 1 sample times,
 *  the thrust of each hold at its start and the last hold's repeated at the end); null without a plan. */
export function planTrace(result) {
  const p = result.plan;
  if (!p) return null;
  const u = new Float64Array(p.t.length);
  u.set(p.u);
  u[u.length - 1] = p.u[p.u.length - 1];
  return {t: p.t, z: p.z, w: p.w, u};
}

/** The readout's design line (rovlib.labs.mpc.MpcLab's plan paragraph): the plan shown, its cost, its largest
 *  speed and thrust against the limits it planned with, and where it ends. */
export function mpcSummary(result) {
  const d = result.design, p = result.plan;
  const head = `${d.model.name} model, ${d.horizon} holds of ${d.sample_time} s` +
    `${d.robust ? ", tightened (robust)" : ""}; T<sub>min</sub> = ${result.minimumTime.toFixed(1)} s.`;
  if (!p) return `${head} No plan at the instant shown.`;
  let w = 0, u = 0;
  for (const x of p.w) w = Math.max(w, Math.abs(x));
  for (const x of p.u) u = Math.max(u, Math.abs(x));
  return `${head} Plan at t = ${p.t[0].toFixed(1)} s: cost ${Number(p.cost.toPrecision(3))}; its largest speed ` +
    `${w.toFixed(3)} m/s (plan limit ${result.limits.speed.toFixed(3)}), its largest thrust ${u.toFixed(1)} N ` +
    `(limit ${result.limits.thrust.toFixed(1)}); it ends at ${p.z[p.z.length - 1].toFixed(3)} m, ` +
    `${p.w[p.w.length - 1].toFixed(3)} m/s.`;
}
