// The numerics of chapter 6's lab (rovlib.labs.comparison): Table 1's three designs, PID (Ziegler-Nichols), pole
// placement and LQR, on one vehicle's step, with the gains as printed, recomputed by the paper's recipes, or the
// book's tuned designs, measured with the chosen settling definition. No DOM. The designs are designs.js's; the data
// (Table 1, the paper's poles, the Bryson weights, the tuned laws, the definitions) come from the configuration
// rovlib writes (config.labs.comparison.comparison). An ES module for Node; book/_ext/weblab.py bundles it.

import {lawCoefficients, stateFeedbackGains} from "./laws.js";
import {closedLoopPolynomial, lqr, polePlacement, polynomialRoots, zieglerNichols} from "./designs.js";
import {simulate} from "./simulation.js";
import {stepMetrics} from "./metrics.js";
import {violations} from "./specification.js";

/** The three designs' laws of one gain set on `vehicle` ({PID, PP, LQR}, in rule.designs' order), as
 *  rovlib.labs.comparison.outer_loops: "printed" Table 1's K1, K2, Ki as kp, kd, ki; "recipes" Ziegler-Nichols'
 *  classic PID, pole placement at the paper's poles, LQR with the Bryson weights; "tuned" the book's laws. The
 *  printed and recipe designs sit on the FLC at the lab's lambda. Throws RangeError for an unknown gain set. */
export function comparisonLaws(config, lab, gains, vehicle) {
  const rule = lab.comparison, lam = lab.lam, name = vehicle.name;
  if (gains === "tuned") return Object.fromEntries(rule.designs.map(d => [d, rule.tuned[name][d].law]));
  if (gains === "printed") {
    return Object.fromEntries(rule.designs.map(d => [d, lawCoefficients(vehicle, lam, rule.printed[name][d])]));
  }
  if (gains !== "recipes") throw new RangeError(`gains must be one of printed, recipes, tuned; got ${gains}`);
  const zn = zieglerNichols(config.ziegler_nichols.identified[name], config.ziegler_nichols.lam, lam).pid;
  // the paper's three real poles as designs.js's pair (omega_n, zeta >= 1) and integral pole
  const [p1, p2, p3] = rule.recipe_poles, omegaN = Math.sqrt(p1 * p2), zeta = -(p1 + p2) / (2 * omegaN);
  const placed = polePlacement(vehicle.mass, lam, omegaN, zeta, -p3).K;
  const w = rule.recipe_lqr[name], optimal = lqr(vehicle.mass, lam, ...w.q, w.R).K;
  return {PID: lawCoefficients(vehicle, lam, zn), PP: lawCoefficients(vehicle, lam, stateFeedbackGains(placed)),
    LQR: lawCoefficients(vehicle, lam, stateFeedbackGains(optimal))};
}

/** The comparison lab at `values` {gains, settling, step, vehicle}: the three designs' runs of rule.run on the
 *  vehicle's step, each measured by stepMetrics with the definition's band and hold and judged by the paper's
 *  specification with that band and hold. Returns runRobustness's fields (three runs, labelled by design) with
 *  `printed` (Table 1's t_s of each design [s]), `specification` and `definition`; meets is true when all three
 *  meet the specification. */
export function runComparison(config, lab, values) {
  const rule = lab.comparison, vehicle = config.vehicles[values.vehicle];
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message, labels: rule.designs,
    printed: [], plants: []});
  const definition = rule.definitions[values.settling];
  let laws;
  try {
    if (!definition) {
      throw new RangeError(`settling must be one of ${Object.keys(rule.definitions).join(", ")}; got ` +
        `${values.settling}`);
    }
    if (!(Number.isFinite(values.step) && values.step > 0)) {
      throw new RangeError(`step must be a finite number > 0 [m]; got ${values.step}`);
    }
    laws = comparisonLaws(config, lab, values.gains, vehicle);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const [band, hold] = definition;
  const specification = {...config.specification, band, hold};
  const labels = rule.designs, plants = labels.map(() => vehicle), tFinal = rule.run;
  const poles = labels.map(d => polynomialRoots(closedLoopPolynomial(laws[d])));
  let responses;
  try {
    responses = labels.map(d => simulate(vehicle, laws[d], values.step, tFinal, rule.dt, config.solver));
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), tFinal};
  }
  const measure = r => (config.speed_between_samples ? r : {...r, acceleration: null, acceleration_before: null});
  const plantMetrics = responses.map(r => stepMetrics(measure(r), vehicle, band, hold));
  const plantViolations = plantMetrics.map(m => violations(specification, m, vehicle));
  const unstable = labels.filter((d, k) => poles[k].some(p => p.re >= 0));
  const message = unstable.length ? `Unstable linear loop: ${unstable.join(", ")} (a closed-loop pole with Re ` +
    "\u2265 0). The figure shows the saturated nonlinear simulation." : "";
  const design = {lam: lab.lam, gains: values.gains, laws, plants, labels, designName: "", definition: values.settling};
  return {design, law: laws.PID, poles: poles[0], designPoles: poles, tFinal, response: responses[0],
    metrics: plantMetrics[0], responses, plantMetrics, plantViolations, violations: plantViolations[0],
    meets: plantViolations.every(v => v.length === 0), message, labels, plants, specification,
    printed: labels.map(d => rule.printed[values.vehicle][d].settling_time), minimumTime: null};
}
