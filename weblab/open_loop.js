// The open-loop lab's numerics (chapter 1; rovlib.labs.open_loop): a constant thrust from rest, simulated by the
// engine's one simulator and in closed form. No DOM.
//
// From rest under a constant net force F = u - d, with s = sign(F), the heave equation m z'' + c z'|z'| + d = u
// gives z' = s v tanh(k t) and z = s (m/c) log cosh(k t), with v = sqrt(|F|/c) and k = sqrt(|F| c)/m; the speed
// reaches 95 % of v at t95 = atanh(0.95)/k.

import {simulate} from "./simulation.js";
import {stepMetrics} from "./metrics.js";
import {LAB_RUNNERS, measured} from "./labs.js";

/** The closed-form run from rest of `plant` ({mass, drag, thrust_max}) under the thrust `thrust` [N] (clipped to
 *  the limit) and the disturbance `disturbance` [N]: {thrust, disturbance, net_force, terminal_speed [m/s],
 *  rate [1/s], t95 [s] (NaN with no net force), speed(t), depth(t)} (rovlib.labs.open_loop.heave_from_rest). */
export function heaveFromRest(plant, thrust, disturbance = 0, speedFraction = 0.95) {
  const u = Math.min(Math.max(thrust, -plant.thrust_max), plant.thrust_max);
  const force = u - disturbance, size = Math.abs(force), sign = force < 0 ? -1 : 1;
  const rate = Math.sqrt(size * plant.drag) / plant.mass, v = Math.sqrt(size / plant.drag);
  const scale = plant.mass / plant.drag;
  return {
    thrust: u, disturbance, net_force: force, terminal_speed: v, rate,
    t95: rate > 0 ? Math.atanh(speedFraction) / rate : NaN,
    speed: t => sign * v * Math.tanh(rate * t),
    depth: t => { const x = rate * t; return sign * scale * (x + Math.log1p(Math.exp(-2 * x)) - Math.LN2); },
  };
}

/** The run length [s]: the first of `ladder` covering `runT95` t95, else the last; the first for NaN. */
export function openLoopRunLength(t95, rule) {
  if (Number.isNaN(t95)) return rule.ladder[0];
  return rule.ladder.find(t => t >= rule.run_t95 * t95) ?? rule.ladder[rule.ladder.length - 1];
}

/** What the readout says of a setting (rovlib.labs.open_loop.open_loop_summary): {vehicle, plant, closed,
 *  fullThrustSpeed, limitReachable, limitFraction (NaN when out of reach), runT95 (the run-length rule's)}. */
export function openLoopSummary(vehicle, values, rule) {
  const plant = {...vehicle, mass: values.mass_factor * vehicle.mass, drag: values.drag_factor * vehicle.drag};
  const d = values.disturbance, u = values.thrust_fraction * vehicle.thrust_max;
  const closed = heaveFromRest(plant, u, d, rule.speed_fraction);
  const direction = u >= 0 ? 1 : -1;
  const full = heaveFromRest(plant, direction * plant.thrust_max, d, rule.speed_fraction);
  const reachable = full.terminal_speed >= vehicle.speed_max && full.net_force * direction > 0;
  const needed = d + plant.drag * direction * vehicle.speed_max * vehicle.speed_max;
  return {vehicle, plant, closed, fullThrustSpeed: full.terminal_speed, limitReachable: reachable,
    limitFraction: reachable ? direction * needed / plant.thrust_max : NaN, runT95: rule.run_t95};
}

/** The open-loop lab's result, shaped as runLab's: the engine's simulation of the constant thrust on the true
 *  plant and the closed form on its grid (`responses`), the summary (`openLoop`), and the run's metrics against
 *  the closed form's depth at its end (rovlib's design takes it as the reference; none below `min_target`). */
export function runOpenLoop(config, lab, values) {
  const rule = lab.open_loop, vehicle = config.vehicles[values.vehicle];
  for (const [name, low, high] of [["thrust_fraction", -1, 1], ["mass_factor", 1e-3, 1e3],
    ["drag_factor", 1e-3, 1e3], ["disturbance", -100, 100]]) {
    const v = values[name];
    if (!(Number.isFinite(v) && v >= low && v <= high)) {
      return {design: null, tFinal: null, response: null, metrics: null, violations: [], meets: false,
        openLoop: null, message: `Infeasible setting: ${name} must be in [${low}, ${high}]; got ${v}.`};
    }
  }
  const summary = openLoopSummary(vehicle, values, rule), closed = summary.closed;
  const tFinal = openLoopRunLength(closed.t95, rule);
  const end = closed.depth(tFinal), target = Math.abs(end) >= rule.min_target ? end : 0;
  const law = {constant: values.thrust_fraction * vehicle.thrust_max, c_hat: 0, m_hat: 0, k_error: 0, k_speed: 0,
    k_integral: 0, k_antiwindup: 0};
  const response = simulate(summary.plant, law, target, tFinal, rule.dt, {...config.solver,
    disturbance: values.disturbance});
  const n = response.t.length, speed = new Float64Array(n), depth = new Float64Array(n);
  for (let i = 0; i < n; i++) { speed[i] = closed.speed(response.t[i]); depth[i] = closed.depth(response.t[i]); }
  const closedRun = {...response, z: depth, w: speed, u: new Float64Array(n).fill(closed.thrust),
    u_cmd: new Float64Array(n).fill(law.constant), acceleration: null, acceleration_before: null};
  let gap = 0;
  for (let i = 0; i < n; i++) gap = Math.max(gap, Math.abs(response.w[i] - speed[i]));
  const metrics = target !== 0 ? stepMetrics(measured(config, response), summary.plant, config.specification.band)
    : null;
  return {design: {law, target}, law, poles: null, tFinal, response, responses: [response, closedRun], metrics,
    violations: [], meets: false, message: "", openLoop: summary, gap, labels: lab.legend};
}

LAB_RUNNERS.open_loop = runOpenLoop;
