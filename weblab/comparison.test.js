// Node tests of chapter 6's comparison lab (comparison.js) against rovlib: the three designs' laws of each gain set
// (Table 1 as printed, the paper's recipes, the book's tuned designs), their runs' metrics under each settling
// definition (rovlib.step_metrics' band and hold) and their verdicts. The expected values come from
// weblab/fixtures.json (weblab/make_fixtures.py: rovlib.labs.comparison.COMPARISON_LAB, rovlib.labs.settings.lab_runs),
// the paper's poles and the FLC's analytic step response.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {closedLoopPolynomial, lawCoefficients, polynomialRoots, runLab, simulate, stepMetrics} from "./engine.js";
import {readoutHtml} from "./readout.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config, rows = fixtures.comparison;
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);
// a run on the edge of a clause may fall either way: the largest thrust command within 1e-6 of the thrust limit
const onEdge = (row, k) => Math.abs(row.command_excess[k]) <= 1e-6;

test("the fixtures cover every gain set, definition and vehicle, settled and unsettled runs, and a hold that tells", () => {
  const feasible = rows.filter(r => r.metrics);
  for (const key of ["gains", "settling", "vehicle"]) {
    const seen = new Set(feasible.map(r => r.values[key]));
    const options = config.labs.comparison.parameters.find(p => p.name === key).options;
    assert.deepEqual([...seen].sort(), [...options].sort(), key);
  }
  const times = feasible.flatMap(r => r.metrics.map(m => m.settling_time));
  assert.ok(times.some(t => t === null) && times.some(t => t !== null));
  // the same runs measured without and with the hold: some settle only without it (a swing through the band)
  const key = r => `${r.values.gains}|${r.values.vehicle}|${r.values.step}|${r.band}`;
  const held = new Map(feasible.filter(r => r.hold > 0).map(r => [key(r), r]));
  const late = feasible.filter(r => r.hold === 0 && held.has(key(r))).flatMap(r => r.metrics.map((m, k) =>
    m.settling_time !== null && held.get(key(r)).metrics[k].settling_time === null));
  assert.ok(late.length >= 12 && late.some(x => x), "no run settles only without the hold");
  assert.ok(rows.filter(r => r.infeasible).length >= 2);
});

test("the comparison lab matches rovlib at every fixture point: laws, Table 1, metrics and verdicts of the three runs",
  () => {
    const failures = [];
    for (const row of rows.filter(r => r.metrics)) {
      const result = runLab(config, "comparison", row.values), where = JSON.stringify(row.values);
      if (!result.responses.length) { failures.push(`${where}: ${result.message}`); continue; }
      if (result.tFinal !== row.t_final) failures.push(`${where}: t_final`);
      if (result.labels.join() !== row.labels.join()) failures.push(`${where}: labels ${result.labels}`);
      if (result.printed.join() !== row.printed.join()) failures.push(`${where}: printed ${result.printed}`);
      if (result.specification.band !== row.band || result.specification.hold !== row.hold) {
        failures.push(`${where}: band, hold`);
      }
      row.laws.forEach((law, k) => {
        for (const [name, value] of Object.entries(law)) {
          if (!near(result.design.laws[row.labels[k]][name], value, 1e-9, 1e-12)) {
            failures.push(`${where}: ${row.labels[k]} law.${name} ${result.design.laws[row.labels[k]][name]} vs ${value}`);
          }
        }
      });
      result.plantMetrics.forEach((m, k) => {
        const py = row.metrics[k], name = `${where} ${row.labels[k]}`;
        if ((m.settling_time === null) !== (py.settling_time === null)) failures.push(`${name}: settled?`);
        else if (py.settling_time !== null && !near(m.settling_time, py.settling_time, 5e-3)) {
          failures.push(`${name}: settling ${m.settling_time} vs ${py.settling_time}`);
        }
        // the labs' agreement (CONTRIBUTING): 0.5 %, 0.02 percentage points, 0.005 of the run
        if (Math.abs(m.overshoot_pct - py.overshoot_pct) > 0.02) failures.push(`${name}: overshoot`);
        if (!near(m.peak_speed, py.peak_speed, 5e-3)) failures.push(`${name}: peak speed`);
        if (!near(m.peak_thrust, py.peak_thrust, 5e-3)) failures.push(`${name}: peak thrust`);
        if (Math.abs(m.saturated_fraction - py.saturated_fraction) > 5e-3) failures.push(`${name}: saturated`);
        if (!near(m.steady_state_error, py.steady_state_error, 5e-3, 1e-4)) failures.push(`${name}: error`);
        const kinds = result.plantViolations[k].map(v => v.clause), expected = row.violations[k].map(v => v.clause);
        if (kinds.join() !== expected.join() && !onEdge(row, k)) {
          failures.push(`${name}: violations ${kinds} vs ${expected}`);
        }
      });
      const meets = row.violations.every(v => v.length === 0);
      if (result.meets !== meets && !row.labels.some((_, k) => onEdge(row, k))) failures.push(`${where}: meets`);
    }
    assert.deepEqual(failures, []);
  });

test("an infeasible comparison setting gives a message naming the parameter, and no run", () => {
  for (const row of rows.filter(r => r.infeasible)) {
    const result = runLab(config, "comparison", row.values);
    assert.equal(result.metrics, null, JSON.stringify(row.values));
    assert.equal(result.meets, false);
    const name = row.infeasible.split(" ")[0];
    assert.ok(result.message.startsWith(`Infeasible setting: ${name} must be`), `${result.message} / ${row.infeasible}`);
  }
});

test("the recipes' pole placement puts the closed loop at the paper's poles, the printed gains are Table 1's", () => {
  const lab = config.labs.comparison;
  for (const name of Object.keys(config.vehicles)) {
    const vehicle = config.vehicles[name];
    const result = runLab(config, "comparison", {gains: "recipes", settling: "2 % band", step: 8, vehicle: name});
    const poles = polynomialRoots(closedLoopPolynomial(result.design.laws.PP)).map(p => p.re).sort((a, b) => a - b);
    [-38.2, -0.675, -0.625].forEach((p, k) => assert.ok(near(poles[k], p, 1e-9), `${name}: ${poles}`));
    const printed = runLab(config, "comparison", {gains: "printed", settling: "2 % band", step: 8, vehicle: name});
    for (const d of lab.comparison.designs) {
      const law = printed.design.laws[d], gains = lab.comparison.printed[name][d], m = vehicle.mass;
      // the FLC at lambda = 0.1 1/s plus K1 (Kp), K2 (Kd), Ki as printed
      assert.ok(near(law.k_error, m * 0.01 + gains.kp, 1e-12) && near(law.k_speed, 0.2 * m + gains.kd, 1e-12));
      assert.equal(law.k_integral, gains.ki);
    }
  }
});

test("a settling hold: the FLC alone settles at its analytic 2 % time, and counts as settled only with a shorter hold",
  () => {
    // critically damped: 1 - (1 + lam t) exp(-lam t) = 0.98 (rovlib.critically_damped_settling_time), by bisection
    const lam = 0.1, tFinal = 120;
    let lo = 0, hi = 200;
    for (let k = 0; k < 100; k++) {
      const mid = 0.5 * (lo + hi);
      if ((1 + lam * mid) * Math.exp(-lam * mid) > 0.02) lo = mid; else hi = mid;
    }
    const vehicle = config.vehicles.SIRI, run = simulate(vehicle, lawCoefficients(vehicle, lam), 8, tFinal, 0.2);
    const free = stepMetrics(run, vehicle, 0.02);
    assert.ok(Math.abs(free.settling_time - lo) < 1e-6, `${free.settling_time} vs ${lo}`);
    const margin = tFinal - lo;
    assert.ok(Math.abs(stepMetrics(run, vehicle, 0.02, margin - 0.5).settling_time - lo) < 1e-6);
    assert.equal(stepMetrics(run, vehicle, 0.02, margin + 0.5).settling_time, null);
  });

test("the readout sets each design's settling time beside Table 1's printed t_s, one labelled cell per design", () => {
  const values = {gains: "tuned", settling: "5 % band", step: 8, vehicle: "NEROV"};
  const result = runLab(config, "comparison", values);
  const {verdict, body} = readoutHtml("comparison", values, result, config.vehicles.NEROV, config);
  const printed = config.labs.comparison.comparison.printed.NEROV;
  for (const [k, d] of ["PID", "PP", "LQR"].entries()) {
    assert.ok(body.includes(`<td data-label="${d}">${printed[d].settling_time.toFixed(1)} s</td>`), d);
    const ts = result.plantMetrics[k].settling_time;
    assert.ok(body.includes(`<td data-label="${d}">${ts.toFixed(1)} s</td>`), `${d} ${ts}`);
    const meets = result.plantViolations[k].length === 0;
    assert.ok(verdict.includes(meets ? `${d} meets` : `${d} fails: `), `${d}: ${verdict}`);
    assert.ok(body.includes(meets ? `${d}: meets` : `${d}: does not meet`), d);
  }
  assert.ok(body.includes("within the 5 % band"));
  // Table 1's printed gains on SIRI: the unstable pole-placement set is named above the plots, each failing clause
  // in short there and with its limit under the table
  const table1 = {gains: "printed", settling: "2 % band", step: 8, vehicle: "SIRI"};
  const run = runLab(config, "comparison", table1);
  const shown = readoutHtml("comparison", table1, run, config.vehicles.SIRI, config);
  assert.ok(shown.verdict.includes("Unstable linear loop: PP.") && shown.verdict.includes("PP fails: overshoot"));
  assert.ok(shown.body.includes("PP: does not meet the paper\u2019s specification: overshoot"));
  assert.ok(shown.body.includes("> limit 1 %"));
});
