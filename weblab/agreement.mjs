// Print how closely the engine matches rovlib over the fixtures (the worst case of each metric) and how long a
// run (design, simulate, measure) takes in Node: `node weblab/agreement.mjs`. bench/weblab.py prints it too.
import {readFileSync} from "node:fs";
import {runLab} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const worst = {overshoot_pct: 0, settling_time: 0, peak_speed: 0, peak_thrust: 0, saturated_fraction: 0};
let points = 0, verdicts = 0, agree = 0;
const times = [];
for (const [lab, rows] of Object.entries(fixtures.points)) {
  for (const row of rows) {
    const start = performance.now();
    const result = runLab(fixtures.config, lab, row.values);
    times.push(performance.now() - start);
    points++;
    if (!row.metrics || !result.metrics) continue;
    verdicts++;
    if (result.meets === (row.violations.length === 0)) agree++;
    for (const key of ["peak_speed", "peak_thrust"]) {
      worst[key] = Math.max(worst[key], Math.abs(result.metrics[key] - row.metrics[key]) / Math.abs(row.metrics[key]));
    }
    worst.overshoot_pct = Math.max(worst.overshoot_pct, Math.abs(result.metrics.overshoot_pct - row.metrics.overshoot_pct));
    worst.saturated_fraction = Math.max(worst.saturated_fraction,
      Math.abs(result.metrics.saturated_fraction - row.metrics.saturated_fraction));
    if (row.metrics.settling_time !== null && result.metrics.settling_time !== null) {
      worst.settling_time = Math.max(worst.settling_time, Math.abs(result.metrics.settling_time - row.metrics.settling_time));
    }
  }
}
times.sort((a, b) => a - b);
console.log(`engine vs rovlib over ${points} fixture points (${verdicts} simulated): worst |d overshoot| ` +
  `${worst.overshoot_pct.toExponential(1)} pp, |d settling| ${worst.settling_time.toExponential(1)} s, ` +
  `peak speed ${worst.peak_speed.toExponential(1)} rel, peak thrust ${worst.peak_thrust.toExponential(1)} rel, ` +
  `|d saturated fraction| ${worst.saturated_fraction.toExponential(1)}; verdict agrees ${agree}/${verdicts}`);
console.log(`engine run in Node (design + simulate + metrics): median ${times[times.length >> 1].toFixed(2)} ms, ` +
  `max ${times[times.length - 1].toFixed(2)} ms`);

const twoDof = {overshoot_pct: 0, settling_time: 0, peak_speed: 0, minimum_time: 0};
let runs = 0, agreeRuns = 0;
const twoDofTimes = [];
for (const row of fixtures.two_dof.points) {
  const start = performance.now();
  const result = runLab(fixtures.config, "two_dof", row.values);
  twoDofTimes.push(performance.now() - start);
  twoDof.minimum_time = Math.max(twoDof.minimum_time, Math.abs(result.minimumTime - row.minimum_time) / row.minimum_time);
  result.plantMetrics.forEach((m, k) => {
    const py = row.metrics[k];
    runs++;
    if ((result.plantViolations[k].length === 0) === (row.violations[k].length === 0)) agreeRuns++;
    twoDof.overshoot_pct = Math.max(twoDof.overshoot_pct, Math.abs(m.overshoot_pct - py.overshoot_pct));
    twoDof.peak_speed = Math.max(twoDof.peak_speed, Math.abs(m.peak_speed - py.peak_speed) / py.peak_speed);
    if (m.settling_time !== null && py.settling_time !== null) {
      twoDof.settling_time = Math.max(twoDof.settling_time, Math.abs(m.settling_time - py.settling_time));
    }
  });
}
twoDofTimes.sort((a, b) => a - b);
console.log(`2-DOF lab vs rovlib over ${fixtures.two_dof.points.length} fixture points (${runs} runs): T_min ` +
  `${twoDof.minimum_time.toExponential(1)} rel, |d overshoot| ${twoDof.overshoot_pct.toExponential(1)} pp, ` +
  `|d settling| ${twoDof.settling_time.toExponential(1)} s, peak speed ${twoDof.peak_speed.toExponential(1)} rel; ` +
  `verdict agrees ${agreeRuns}/${runs}; run in Node (two plants) median ` +
  `${twoDofTimes[twoDofTimes.length >> 1].toFixed(2)} ms, max ${twoDofTimes[twoDofTimes.length - 1].toFixed(2)} ms`);

// --- the sliding mode lab (chapter 11): the same worst cases over its fixture points, both runs ------------------
const smc = {overshoot_pct: 0, settling_time: 0, peak_speed: 0, peak_thrust: 0, thrust_std: 0};
let smcRuns = 0, smcAgree = 0;
const smcTimes = [];
for (const row of fixtures.sliding_mode.points) {
  const start = performance.now();
  const result = runLab(fixtures.config, "sliding_mode", row.values);
  smcTimes.push(performance.now() - start);
  if (row.error) continue;
  result.plantMetrics.forEach((m, k) => {
    const py = row.metrics[k];
    smcRuns++;
    if ((result.plantViolations[k].length === 0) === (row.violations[k].length === 0)) smcAgree++;
    smc.overshoot_pct = Math.max(smc.overshoot_pct, Math.abs(m.overshoot_pct - py.overshoot_pct));
    for (const key of ["peak_speed", "peak_thrust"]) {
      smc[key] = Math.max(smc[key], Math.abs(m[key] - py[key]) / py[key]);
    }
    if (m.settling_time !== null && py.settling_time !== null) {
      smc.settling_time = Math.max(smc.settling_time, Math.abs(m.settling_time - py.settling_time));
    }
    smc.thrust_std = Math.max(smc.thrust_std, Math.abs(result.sliding.thrustStd[k] - row.thrust_std[k]) /
      Math.max(row.thrust_std[k], 1e-9));
  });
}
smcTimes.sort((a, b) => a - b);
console.log(`sliding mode lab vs rovlib over ${fixtures.sliding_mode.points.length} fixture points (${smcRuns} runs): ` +
  `|d overshoot| ${smc.overshoot_pct.toExponential(1)} pp, |d settling| ${smc.settling_time.toExponential(1)} s, ` +
  `peak speed ${smc.peak_speed.toExponential(1)} rel, peak thrust ${smc.peak_thrust.toExponential(1)} rel, thrust ` +
  `std ${smc.thrust_std.toExponential(1)} rel; verdict agrees ${smcAgree}/${smcRuns}; run in Node (two sampled ` +
  `runs) median ${smcTimes[smcTimes.length >> 1].toFixed(2)} ms, max ${smcTimes[smcTimes.length - 1].toFixed(2)} ms`);

// --- the real vehicle lab (chapter 10) ---------------------------------------------------------------------------
const rv = {overshoot_pct: 0, settling_time: 0, peak_speed: 0, peak_thrust: 0, period: 0};
let rvRuns = 0, rvAgree = 0;
const rvTimes = [];
for (const row of fixtures.real_vehicle.points) {
  const start = performance.now();
  const result = runLab(fixtures.config, "real_vehicle", row.values);
  rvTimes.push(performance.now() - start);
  if (row.error) continue;
  const m = result.metrics, py = row.metrics;
  rvRuns++;
  if ((result.violations.length === 0) === (row.violations.length === 0) && (result.cycle === null) ===
    (row.cycle === null)) rvAgree++;
  rv.overshoot_pct = Math.max(rv.overshoot_pct, Math.abs(m.overshoot_pct - py.overshoot_pct));
  for (const key of ["peak_speed", "peak_thrust"]) rv[key] = Math.max(rv[key], Math.abs(m[key] - py[key]) / py[key]);
  if (m.settling_time !== null && py.settling_time !== null) {
    rv.settling_time = Math.max(rv.settling_time, Math.abs(m.settling_time - py.settling_time));
  }
  if (row.cycle && result.cycle) {
    rv.period = Math.max(rv.period, Math.abs(result.cycle.period - row.cycle.period) / row.cycle.period);
  }
}
rvTimes.sort((a, b) => a - b);
console.log(`real vehicle lab vs rovlib over ${fixtures.real_vehicle.points.length} fixture points: |d overshoot| ` +
  `${rv.overshoot_pct.toExponential(1)} pp, |d settling| ${rv.settling_time.toExponential(1)} s, peak speed ` +
  `${rv.peak_speed.toExponential(1)} rel, peak thrust ${rv.peak_thrust.toExponential(1)} rel, limit-cycle period ` +
  `${rv.period.toExponential(1)} rel; verdict and limit cycle agree ${rvAgree}/${rvRuns}; run in Node median ` +
  `${rvTimes[rvTimes.length >> 1].toFixed(2)} ms, max ${rvTimes[rvTimes.length - 1].toFixed(2)} ms`);
