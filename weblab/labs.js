// The labs of the book's static labs (rovlib.labs.settings): each lab's design, run length, runs, metrics and
// verdict at the values of its controls, from the configuration rovlib writes (rovlib/labs/web.py). runLab is
// the one entry; open_loop.js and comparison.js hold the numerics of chapters 1 and 6's labs. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {runComparison} from "./comparison.js";
import {coefficientLaw, lawCoefficients, stateFeedbackGains} from "./laws.js";
import {closedLoopPolynomial, formatPole, lqr, polePlacement, polynomialRoots, zieglerNichols} from "./designs.js";
import {simulate, simulateMove, simulateSampled} from "./simulation.js";
import {stepMetrics} from "./metrics.js";
import {violations} from "./specification.js";
import {minimumTime, moveBreaks} from "./optimal.js";
import {mismatchedPlants, shapedMove} from "./twodof.js";
import {moveReference, stepReference} from "./references.js";
import {lateStd, limitCycle} from "./cycles.js";
import {slidingModeLaw, smcCommand, smcController} from "./smc.js";

// --- the step labs ---------------------------------------------------------------------------------------------------

/** Length of the run [s] by the rule rovlib writes (config.run_length: time_constants, travel_factor, ladder):
 *  time_constants over the slowest pole's speed (lam when a pole has Re >= 0) plus travel_factor times the
 *  full-thrust travel time |step| / terminal speed, rounded up the ladder (its last rung at most). */
export function runLength(rule, poles, step, vehicle, lam) {
  const travel = rule.travel_factor * Math.abs(step) / Math.sqrt(vehicle.thrust_max / vehicle.drag);
  const stable = poles.every(p => p.re < 0);
  const slowest = stable ? Math.min(...poles.map(p => -p.re)) : lam;
  const wanted = rule.time_constants / slowest + travel;
  return rule.ladder.find(t => t >= wanted) ?? rule.ladder[rule.ladder.length - 1];
}

/** The response as rovlib measures it: with its accelerations when config.speed_between_samples, else without. */
export function measured(config, response) {
  return config.speed_between_samples ? response : {...response, acceleration: null, acceleration_before: null};
}

/** The designs of the labs by config.labs[lab].design: values (physical, by parameter name) and the lab's
 *  config -> {law, lam, model, summary fields}. Each throws RangeError for an infeasible setting. */
export const DESIGNS = {
  flc(values, model) {
    return {lam: values.lam, gains: {kp: 0, kd: 0, ki: 0}};
  },
  pid(values, model, lab, config) {
    const gains = {kp: values.kp, kd: values.kd, ki: values.ki};
    for (const [name, unit] of [["kp", "N/m"], ["ki", "N/(m s)"], ["kd", "N s/m"]]) {
      if (!(gains[name] >= 0)) throw new RangeError(`${name} must be >= 0 [${unit}]; got ${gains[name]}`);
    }
    const zn = zieglerNichols(config.ziegler_nichols.identified[model.name], config.ziegler_nichols.lam, values.lam);
    return {lam: values.lam, gains, antiWindup: !!values.anti_windup, zieglerNichols: zn};
  },
  pole_placement(values, model, lab) {
    const {K, poles} = polePlacement(model.mass, lab.lam, values.omega_n, values.zeta, values.integral_pole);
    return {lam: lab.lam, gains: stateFeedbackGains(K), K, placed: poles};
  },
  lqr(values, model, lab) {
    const {K} = lqr(model.mass, lab.lam, values.q_depth, values.q_speed, values.q_integral, values.R);
    return {lam: lab.lam, gains: stateFeedbackGains(K), K};
  },
};

/** Labs whose numerics live in a module of their own (weblab/open_loop.js), by config.labs[lab].design: each
 *  registers (config, lab, values) -> result here, and runLab calls it. */
export const LAB_RUNNERS = {};

/** Run one lab at `values` (physical, by the Python labs' keyword names): design, run length, simulate, measure.
 *  Returns {design, law, poles, tFinal, response, metrics, violations, meets, message}; for an infeasible setting
 *  response and metrics are null and message says why. */
export function runLab(config, labName, values) {
  const lab = config.labs[labName];
  const vehicle = config.vehicles[values.vehicle];
  if (!vehicle) throw new RangeError(`vehicle must be one of ${Object.keys(config.vehicles).join(", ")}`);
  if (LAB_RUNNERS[lab.design]) return LAB_RUNNERS[lab.design](config, lab, values);
  if (lab.design === "two_dof") return runTwoDof(config, lab, values);
  if (lab.design === "minimum_time") return runMinimumTime(config, lab, values);
  if (lab.design === "robustness") return runRobustness(config, lab, values);
  if (lab.design === "sliding_mode") return runSlidingMode(config, lab, values);
  if (lab.design === "real_vehicle") return runRealVehicle(config, lab, values);
  if (lab.design === "comparison") return runComparison(config, lab, values);
  let design;
  try {
    design = DESIGNS[lab.design](values, vehicle, lab, config);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {design: null, law: null, poles: null, tFinal: null, response: null, metrics: null, violations: [],
      meets: false, message: `Infeasible setting: ${err.message}.`};
  }
  const law = lawCoefficients(vehicle, design.lam, design.gains, design.antiWindup);
  const poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = runLength(config.run_length, poles, values.step, vehicle, design.lam);
  let message = "";
  if (poles.some(p => p.re >= 0)) {
    message = `Unstable linear loop: closed-loop poles ${poles.map(formatPole).join(", ")} (Re \u2265 0). ` +
      "The figure shows the saturated nonlinear simulation.";
  }
  let response;
  try {
    response = simulate(vehicle, law, values.step, tFinal, config.dt, config.solver);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {design, law, poles, tFinal, response: null, metrics: null, violations: [], meets: false,
      message: `${message} Simulation failed: ${err.message}`.trim()};
  }
  const metrics = stepMetrics(measured(config, response), vehicle, config.specification.band);
  const unmet = violations(config.specification, metrics, vehicle);
  return {design, law, poles, tFinal, response, metrics, violations: unmet, meets: unmet.length === 0, message};
}

// --- the 2-DOF lab ---------------------------------------------------------------------------------------------------

/** The 2-DOF lab (rovlib.labs.settings.TWO_DOF_LAB) at `values`: the shaped move (for the nominal plant, or for
 *  the nine mismatched plants when values.robust), the FLC with its slow integral, run on the nominal plant and
 *  on values.mismatch, measured and judged. Returns runLab's fields with responses, plantMetrics,
 *  plantViolations, labels, move and minimumTime; meets is true when both runs meet the specification. */
export function runTwoDof(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.two_dof;
  const plants = mismatchedPlants(vehicle, rule.mass_factors, rule.drag_factors);
  const index = lab.parameters.find(p => p.name === "mismatch").options.indexOf(values.mismatch);
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message});
  if (index < 0) return empty(`Infeasible setting: mismatch must be one of the nine plants; got ${values.mismatch}.`);
  if (!(values.lam > 0)) return empty(`Infeasible setting: lam must be a finite number > 0 [1/s]; got ${values.lam}.`);
  let move, minimum;
  try {
    move = shapedMove(vehicle, values.step, values.thrust_margin, values.speed_margin,
      values.robust ? plants : [vehicle]);
    minimum = minimumTime(vehicle, values.step).duration;
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const gains = {kp: 0, kd: 0, ki: rule.integral_ratio * vehicle.mass * values.lam ** 3};
  const law = lawCoefficients(vehicle, values.lam, gains);
  const poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = move.duration + rule.run_time_constants / values.lam;
  const runs = [vehicle, plants[index]];
  const labels = ["nominal plant", `mismatch ${values.mismatch}`];
  let responses;
  try {
    responses = runs.map(p => simulateMove(p, law, move, tFinal, rule.dt, config.solver));
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law, poles, tFinal};
  }
  const plantMetrics = responses.map((r, i) => stepMetrics(measured(config, r), runs[i], config.specification.band));
  const plantViolations = plantMetrics.map((m, i) => violations(config.specification, m, runs[i]));
  const design = {lam: values.lam, gains, move, minimumTime: minimum, plants: runs, labels, robust: !!values.robust};
  return {design, law, poles, tFinal, response: responses[0], metrics: plantMetrics[0], responses, plantMetrics,
    plantViolations, violations: plantViolations[0], meets: plantViolations.every(v => v.length === 0),
    message: "", move, minimumTime: minimum, labels, plants: runs};
}

// --- the sliding mode lab --------------------------------------------------------------------------------------------

/** The sliding mode lab (rovlib.labs.settings.SLIDING_MODE_LAB) at `values`: the SMC on a step and the 2-DOF
 *  design on its shaped move, both sampled on the same true plant with the same noise (lab.sliding_mode: step,
 *  t_final, sample_time, late, margins, lam_2dof, integral_ratio_2dof, eta, integral_ratio; config.noise.unit,
 *  rovlib's seeded unit-normal samples, scaled by values.noise_std). Returns runTwoDof's fields, `late` [s] and
 *  `sliding` {s, reachTime, inLayerPct, thrustStd}. */
export function runSlidingMode(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.sliding_mode;
  const labels = lab.legend;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message, labels,
    sliding: null, late: rule.late});
  let smc, move;
  try {
    smc = smcController(vehicle, values, rule);
    for (const [name, x] of [["mass_factor", values.mass_factor], ["drag_factor", values.drag_factor]]) {
      if (!(x > 0)) throw new RangeError(`${name} must be a finite number > 0; got ${x}`);
    }
    if (!(values.noise_std >= 0)) throw new RangeError(`noise_std must be >= 0 [m]; got ${values.noise_std}`);
    move = shapedMove(vehicle, rule.step, rule.margins[0], rule.margins[1]);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const plant = {...vehicle, name: `${vehicle.name} (m x${values.mass_factor}, c x${values.drag_factor})`,
    mass: values.mass_factor * vehicle.mass, drag: values.drag_factor * vehicle.drag};
  const gains = {kp: 0, kd: 0, ki: rule.integral_ratio_2dof * vehicle.mass * rule.lam_2dof ** 3};
  const twoDof = lawCoefficients(vehicle, rule.lam_2dof, gains);
  const noise = depthNoise(config, values.noise_std);
  const minimum = minimumTime(vehicle, rule.step).duration;
  let responses;
  try {
    responses = [
      simulateSampled(plant, slidingModeLaw(smc), stepReference(rule.step), rule.t_final, rule.sample_time, {noise}),
      simulateSampled(plant, coefficientLaw(twoDof), moveReference(move), rule.t_final, rule.sample_time, {noise}),
    ];
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law: smc};
  }
  const plantMetrics = responses.map(r => stepMetrics(measured(config, r), plant, config.specification.band));
  const plantViolations = plantMetrics.map(m => violations(config.specification, m, plant));
  const first = responses[0], n = first.t.length, s = new Float64Array(n);
  let reach = null, late = 0, inside = 0;
  for (let i = 0; i < n; i++) {
    s[i] = smcCommand(smc, first.z_measured[i], first.w[i], first.integral[i], first.r[i])[1];
    const within = Math.abs(s[i]) <= smc.boundary_layer;
    if (within && reach === null) reach = first.t[i];
    if (first.t[i] >= rule.late) { late++; if (within) inside++; }
  }
  const sliding = {s, reachTime: reach, inLayerPct: 100 * inside / late,
    thrustStd: responses.map(r => lateStd(r.t, r.u, rule.late))};
  const design = {smc, move, minimumTime: minimum, plants: [plant, plant], labels, gains};
  return {design, law: smc, poles: null, tFinal: rule.t_final, response: responses[0], metrics: plantMetrics[0],
    responses, plantMetrics, plantViolations, violations: plantViolations[0],
    meets: plantViolations.every(v => v.length === 0), message: "", move, minimumTime: minimum, labels,
    plants: [plant, plant], sliding, late: rule.late};
}

// --- the real vehicle lab: the sampled loop with every part ----------------------------------------------------------

/** The depth noise of a sampled lab [m]: rovlib's seeded unit-normal samples (config.noise.unit, which the book
 *  serves in its own file, rov-lab-noise.js) times noiseStd [m]; null without noise. */
export function depthNoise(config, noiseStd) {
  if (!(noiseStd > 0)) return null;
  if (!config.noise) throw new Error("rov-lab: the seeded depth noise (rov-lab-noise.js) did not load");
  return config.noise.unit.map(x => noiseStd * x);
}

/** The steady-state Kalman filter of rovlib.digital.speed_filter at sample time T [s] for a model of mass [kg]:
 *  A = [[1, T], [0, 1]], B = [T^2/(2m), T/m] and the gain rovlib computed (control.dlqe; it depends on T and the
 *  noise only), from rule.kalman_gains["T|noise"], the noise tuned for at least 1 mm. */
export function speedFilter(rule, mass, T, noiseStd) {
  const key = `${T}|${Math.max(noiseStd, 1e-3)}`, gain = rule.kalman_gains[key];
  if (!gain) throw new RangeError(`no Kalman gain for sample_time ${T} s and noise_std ${noiseStd} m`);
  return {A: [[1, T], [0, 1]], B: [T * T / (2 * mass), T / mass], gain};
}

/** The real vehicle lab at `values`: the chosen design of config (its law's coefficients) on its vehicle, sampled
 *  with the seeded noise, the chosen speed estimate and thruster, measured and judged, and a limit cycle looked
 *  for when the depth is exact. Returns runLab's fields and `responses` [the run, the controller's view of it
 *  (the depth and speed it read, its command clipped)], `cycle` (limitCycle, or null) and `labels`. */
export function runRealVehicle(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.real_vehicle, labels = lab.legend;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    violations: [], meets: false, message, labels, cycle: null});
  const coefficients = rule.designs[values.vehicle][values.design];
  if (!coefficients) return empty(`Infeasible setting: design must be one of ${Object.keys(rule.designs.SIRI)}.`);
  const T = values.sample_time, noiseStd = values.noise_std;
  const tFinal = noiseStd === 0 ? rule.t_final : rule.t_final_noisy;
  let sensor = null;
  try {
    if (!(T > 0 && T <= Math.min(tFinal / 20, 1 / coefficients.lam))) {
      throw new RangeError(`sample_time must be <= min(t_final/20, 1/lam) = ${Math.min(tFinal / 20,
        1 / coefficients.lam)} s; got ${T}`);
    }
    if (!(noiseStd >= 0)) throw new RangeError(`noise_std must be >= 0 [m]; got ${noiseStd}`);
    if (!(values.lag >= 0 && values.deadband >= 0)) throw new RangeError("lag and deadband must be >= 0");
    if (values.estimator === "kalman") {
      sensor = {estimator: "kalman", filter: speedFilter(rule, vehicle.mass, T, noiseStd), drag: coefficients.c_hat};
    } else if (values.estimator === "difference" || values.estimator === "measured") {
      sensor = {estimator: values.estimator};
    } else {
      throw new RangeError(`estimator must be measured, difference or kalman; got ${values.estimator}`);
    }
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const poles = polynomialRoots(closedLoopPolynomial(coefficients));
  let message = "";
  if (poles.some(p => p.re >= 0)) {
    message = `Unstable linear loop: closed-loop poles ${poles.map(formatPole).join(", ")} (Re \u2265 0). ` +
      "The figure shows the saturated nonlinear simulation.";
  }
  const noise = depthNoise(config, noiseStd);
  const actuator = {deadband: values.deadband, lag: values.lag, substeps: 10};
  let run;
  try {
    run = simulateSampled(vehicle, coefficientLaw(coefficients), stepReference(rule.step), tFinal, T,
      {noise, sensor, actuator});
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`${message} Simulation failed: ${err.message}`.trim()), law: coefficients, poles, tFinal};
  }
  const metrics = stepMetrics(measured(config, run), vehicle, config.specification.band);
  const unmet = violations(config.specification, metrics, vehicle);
  const umax = vehicle.thrust_max;
  const view = {t: run.t, z: run.z_measured, w: run.w_measured, u_cmd: run.u_cmd, r: run.r,
    u: run.u_cmd.map(x => (x > umax ? umax : (x < -umax ? -umax : x)))};
  let cycle = null;
  if (noiseStd === 0) {
    const found = limitCycle(run, rule.cycle_since);
    if (found && found.depth_amplitude >= rule.cycle_min_amplitude) cycle = found;
  }
  if (cycle) {
    message = `${message} Limit cycle: the depth hunts by \u00b1${cycle.depth_amplitude.toFixed(3)} m with a ` +
      `period of ${cycle.period.toFixed(0)} s.`.trim();
    message = message.trim();
  }
  const design = {name: values.design, lam: coefficients.lam, sensor, actuator, sampleTime: T};
  return {design, law: coefficients, poles, tFinal, response: run, metrics, violations: unmet,
    meets: unmet.length === 0, message, responses: [run, view], labels, cycle};
}

// rovlib.labs.settings.MINIMUM_TIME_LAB: the move is shapedMove with margins 1 - fraction on the nominal plant alone;
// the feedback is the 2-DOF design's (FLC at config.labs.minimum_time.minimum_time.lam, integral ki = ratio m lam^3).

// --- the minimum-time lab --------------------------------------------------------------------------------------------

function checkFraction(name, value, high) {
  if (!(Number.isFinite(value) && value > 0 && value <= high)) {
    throw new RangeError(`${name} must be a finite number in (0, ${high}] (fraction of the limit); got ${value}`);
  }
  return value;
}

/** The minimum-time lab at `values` {thrust_fraction, speed_fraction, step, vehicle}: the move, its switch
 *  times, the vehicle's T_min at its full limits, and the 2-DOF feedback's run on the nominal plant, measured and
 *  judged. Returns runTwoDof's fields (one plant) with switchTimes; an infeasible setting gives a message. */
export function runMinimumTime(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.minimum_time;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message,
    switchTimes: null});
  let move, minimum;
  try {
    checkFraction("thrust_fraction", values.thrust_fraction, rule.max_fraction);
    checkFraction("speed_fraction", values.speed_fraction, rule.max_fraction);
    if (!(Number.isFinite(values.step) && values.step > 0)) {
      throw new RangeError(`step must be a finite number > 0 (the distance) [m]; got ${values.step}`);
    }
    move = shapedMove(vehicle, values.step, 1 - values.thrust_fraction, 1 - values.speed_fraction);
    minimum = minimumTime(vehicle, values.step).duration;
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const gains = {kp: 0, kd: 0, ki: rule.integral_ratio * vehicle.mass * rule.lam ** 3};
  const law = lawCoefficients(vehicle, rule.lam, gains);
  const poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = move.duration + rule.run_time_constants / rule.lam;
  const labels = [lab.label];
  let response;
  try {
    response = simulateMove(vehicle, law, move, tFinal, rule.dt, config.solver);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law, poles, tFinal};
  }
  const metrics = stepMetrics(measured(config, response), vehicle, config.specification.band);
  const unmet = violations(config.specification, metrics, vehicle);
  const switchTimes = moveBreaks(move).slice(1, -1);
  const design = {lam: rule.lam, gains, move, minimumTime: minimum, plants: [vehicle], labels, switchTimes};
  return {design, law, poles, tFinal, response, metrics, responses: [response], plantMetrics: [metrics],
    plantViolations: [unmet], violations: unmet, meets: unmet.length === 0, message: "", move, minimumTime: minimum,
    labels, plants: [vehicle], switchTimes};
}

// rovlib.labs.settings.ROBUSTNESS_LAB. The designs' laws come tuned from rovlib (config.labs.robustness.robustness
// .designs); the 2-DOF design follows its move, shaped for the nine plants with the margins rovlib found.

// --- the robustness lab ----------------------------------------------------------------------------------------------

function checkNumber(name, value, unit, low, high) {
  if (!(Number.isFinite(value) && value >= low && value <= high)) {
    throw new RangeError(`${name} must be a finite number in [${low}, ${high}] [${unit}]; got ${value}`);
  }
  return value;
}

/** The robustness lab at `values` {design, mass_factor, drag_factor, disturbance, step, vehicle}: the design's law,
 *  runs on the nominal plant and on the true plant (mass and drag times the factors, the disturbance d [N] upwards
 *  in m z'' + c z'|z'| + d = u), measured and judged. Returns runTwoDof's fields (two plants) with designName and
 *  the true plant's factors; meets is true when both runs meet the specification. */
export function runRobustness(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.robustness;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message});
  const tuned = rule.designs[values.vehicle][values.design];
  if (!tuned) return empty(`Infeasible setting: design must be one of ${Object.keys(rule.designs[values.vehicle])}.`);
  let plant, move = null, minimum;
  try {
    if (!(Number.isFinite(values.step) && values.step > 0)) {
      throw new RangeError(`step must be a finite number > 0 [m]; got ${values.step}`);
    }
    checkNumber("mass_factor", values.mass_factor, "true/model ratio", 1e-3, 1e3);
    checkNumber("drag_factor", values.drag_factor, "true/model ratio", 1e-3, 1e3);
    checkNumber("disturbance", values.disturbance, "N", -vehicle.thrust_max, vehicle.thrust_max);
    [plant] = mismatchedPlants(vehicle, [values.mass_factor], [values.drag_factor]);
    if (values.design === "2-DOF") {
      move = shapedMove(vehicle, values.step, tuned.thrust_margin, tuned.speed_margin,
        mismatchedPlants(vehicle, rule.mass_factors, rule.drag_factors));
    }
    minimum = minimumTime(vehicle, values.step).duration;
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const law = tuned.law, poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = move ? move.duration + rule.run_time_constants / tuned.lam : rule.run;
  const runs = [vehicle, plant], forces = [0, values.disturbance];
  const labels = ["nominal plant", `true plant (m x${values.mass_factor}, c x${values.drag_factor}, ` +
    `d = ${values.disturbance} N)`];
  let responses;
  try {
    responses = runs.map((p, k) => (move
      ? simulateMove(p, law, move, tFinal, rule.two_dof_dt, {...config.solver, disturbance: forces[k]})
      : simulate(p, law, values.step, tFinal, rule.dt, {...config.solver, disturbance: forces[k]})));
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law, poles, tFinal};
  }
  const plantMetrics = responses.map((r, i) => stepMetrics(measured(config, r), runs[i], config.specification.band));
  const plantViolations = plantMetrics.map((m, i) => violations(config.specification, m, runs[i]));
  const design = {lam: tuned.lam, move, minimumTime: minimum, plants: runs, labels, designName: values.design,
    tuned};
  return {design, law, poles, tFinal, response: responses[0], metrics: plantMetrics[0], responses, plantMetrics,
    plantViolations, violations: plantViolations[0], meets: plantViolations.every(v => v.length === 0),
    message: "", move, minimumTime: minimum, labels, plants: runs};
}
