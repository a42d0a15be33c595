// Node tests of the robustness lab's engine against rovlib: the book's designs (their laws written by rovlib into
// the configuration), run on the nominal plant and on a true plant with other mass and drag and a trim
// disturbance; metrics, verdicts and the messages of infeasible settings. Every expected value comes from
// weblab/fixtures.json (weblab/make_fixtures.py: rovlib.labs.settings.ROBUSTNESS_LAB, rovlib.simulate with the
// disturbance, rovlib.step_metrics).
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {lawCoefficients, runLab, simulate} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config, rows = fixtures.robustness;
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);
// a run on the edge of a clause may fall either way (see twodof.test.js): peak speed within 1e-7 of the limit, or
// the largest thrust command within 1e-6 of the thrust limit
const onEdge = (row, k, vehicle) => Math.abs(row.metrics[k].peak_speed - vehicle.speed_max) <= 1e-7 *
  vehicle.speed_max || Math.abs(row.command_excess[k]) <= 1e-6;

test("the fixtures cover every design and vehicle, passing and failing true plants, and infeasible settings", () => {
  const feasible = rows.filter(r => r.metrics);
  assert.ok(feasible.length >= 30);
  for (const design of ["FLC", "PID", "PP", "LQR", "2-DOF"]) {
    assert.ok(feasible.some(r => r.values.design === design), design);
  }
  assert.deepEqual([...new Set(feasible.map(r => r.values.vehicle))].sort(), ["NEROV", "RRC", "SIRI"]);
  assert.ok(feasible.some(r => r.violations[1].length) && feasible.some(r => !r.violations[1].length));
  assert.ok(feasible.some(r => r.values.disturbance > 0) && feasible.some(r => r.values.disturbance < 0));
  assert.ok(rows.filter(r => r.infeasible).length >= 3);
});

test("a constant disturbance enters the heave equation as rovlib's d: the FLC alone settles d / k_error short", () => {
  // m z'' + c z'|z'| + d = u: at rest the FLC's spring k_error = m lam^2 balances d (chapter 9)
  const vehicle = config.vehicles.SIRI, law = lawCoefficients(vehicle, 0.5), d = 3;
  const run = simulate(vehicle, law, 2, 120, 0.2, {...config.solver, disturbance: d});
  const offset = 2 - run.z[run.z.length - 1];
  assert.ok(Math.abs(offset - d / law.k_error) <= 1e-6, `${offset} vs ${d / law.k_error}`);
  const still = simulate(vehicle, law, 2, 120, 0.2, config.solver);
  assert.ok(Math.abs(still.z[still.z.length - 1] - 2) <= 1e-6);
});

test("the robustness lab matches rovlib at every fixture point: law, run length, both runs' metrics, verdicts", () => {
  const failures = [];
  for (const row of rows.filter(r => r.metrics)) {
    const result = runLab(config, "robustness", row.values), where = JSON.stringify(row.values);
    if (!result.responses.length) { failures.push(`${where}: ${result.message}`); continue; }
    if (!near(result.tFinal, row.t_final, 1e-12)) failures.push(`${where}: t_final`);
    if (!near(result.minimumTime, row.minimum_time, 1e-12)) failures.push(`${where}: T_min`);
    if (result.labels.join() !== row.labels.join()) failures.push(`${where}: labels ${result.labels}`);
    if ((result.move === null) !== (row.move === null)) failures.push(`${where}: move?`);
    else if (row.move && !near(result.move.duration, row.move.duration, 1e-12)) failures.push(`${where}: move`);
    for (const [name, value] of Object.entries(row.law)) {
      if (!near(result.law[name], value, 1e-12, 1e-12)) failures.push(`${where}: law.${name}`);
    }
    result.plantMetrics.forEach((m, k) => {
      const py = row.metrics[k], plant = result.plants[k];
      if ((m.settling_time === null) !== (py.settling_time === null)) failures.push(`${where}: settled? ${k}`);
      else if (py.settling_time !== null && Math.abs(m.settling_time - py.settling_time) > 1e-3) {
        failures.push(`${where}: settling ${m.settling_time} vs ${py.settling_time}, plant ${k}`);
      }
      if (Math.abs(m.overshoot_pct - py.overshoot_pct) > 1e-4) failures.push(`${where}: overshoot, plant ${k}`);
      // a true plant far off its model can saturate most of a 300 s run and oscillate: the two integrators
      // (rtol 1e-10) then part by up to 1e-5 of the final error (still 500 times inside the labs' agreement of
      // 0.5 %); the peak speed, not refined across a saturation switch on either side, agrees to 1e-8
      if (!near(m.peak_speed, py.peak_speed, 1e-6)) failures.push(`${where}: peak speed, plant ${k}`);
      if (!near(m.peak_thrust, py.peak_thrust, 1e-6)) failures.push(`${where}: peak thrust, plant ${k}`);
      if (Math.abs(m.saturated_fraction - py.saturated_fraction) > 2e-3 && !onEdge(row, k, plant)) {
        failures.push(`${where}: saturated ${m.saturated_fraction} vs ${py.saturated_fraction}, plant ${k}`);
      }
      if (!near(m.steady_state_error, py.steady_state_error, 1e-5, 1e-6)) failures.push(`${where}: error, ${k}`);
      const kinds = result.plantViolations[k].map(v => v.clause), expected = row.violations[k].map(v => v.clause);
      if (kinds.join() !== expected.join() && !onEdge(row, k, plant)) {
        failures.push(`${where}: violations ${kinds} vs ${expected}, plant ${k}`);
      }
    });
    const meets = row.violations.every(v => v.length === 0);
    if (result.meets !== meets && !result.plants.some((p, k) => onEdge(row, k, p))) {
      failures.push(`${where}: meets ${result.meets} vs ${meets}`);
    }
  }
  assert.deepEqual(failures, []);
});

test("an infeasible robustness setting gives a message naming the parameter, not numbers", () => {
  for (const row of rows.filter(r => r.infeasible)) {
    const result = runLab(config, "robustness", row.values);
    assert.equal(result.metrics, null, JSON.stringify(row.values));
    assert.equal(result.meets, false);
    const name = row.infeasible.split(" ")[0];
    assert.ok(result.message.startsWith(`Infeasible setting: ${name} must be`),
      `${result.message} / ${row.infeasible}`);
  }
});
