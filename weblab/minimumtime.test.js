// Node tests of the minimum-time lab's engine against rovlib: the move within fractions of the limits (arcs,
// switch times, duration), the vehicle's T_min, the 2-DOF feedback's law and run length, the run's metrics and
// verdict, and the messages of infeasible settings. Every expected value comes from weblab/fixtures.json
// (weblab/make_fixtures.py, from rovlib.labs.settings.MINIMUM_TIME_LAB, rovlib.simulate and rovlib.step_metrics).
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {runLab} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config, rows = fixtures.minimum_time;
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);

test("the fixtures cover both kinds of move and infeasible settings", () => {
  const feasible = rows.filter(r => r.metrics);
  assert.ok(feasible.length >= 24);
  assert.deepEqual([...new Set(feasible.map(r => r.move.kind))].sort(), ["bang-bang", "bang-cruise-bang"]);
  assert.ok(rows.filter(r => r.infeasible).length >= 3);
});

test("the minimum-time lab matches rovlib at every fixture point: move, switch times, T_min, law, metrics", () => {
  const failures = [];
  for (const row of rows.filter(r => r.metrics)) {
    const result = runLab(config, "minimum_time", row.values), where = JSON.stringify(row.values);
    if (!result.response) { failures.push(`${where}: ${result.message}`); continue; }
    for (const key of ["duration", "accelerate_time", "cruise_time", "brake_time", "peak_speed"]) {
      if (!near(result.move[key], row.move[key], 1e-12, 1e-12)) failures.push(`${where}: move.${key}`);
    }
    if (result.move.kind !== row.move.kind) failures.push(`${where}: kind ${result.move.kind}`);
    if (result.switchTimes.length !== row.move.switch_times.length ||
        result.switchTimes.some((t, i) => !near(t, row.move.switch_times[i], 1e-12, 1e-12))) {
      failures.push(`${where}: switch times ${result.switchTimes} vs ${row.move.switch_times}`);
    }
    if (!near(result.minimumTime, row.minimum_time, 1e-12)) failures.push(`${where}: T_min`);
    if (!near(result.tFinal, row.t_final, 1e-12)) failures.push(`${where}: t_final`);
    for (const [name, value] of Object.entries(row.law)) {
      if (!near(result.law[name], value, 1e-12, 1e-12)) failures.push(`${where}: law.${name}`);
    }
    const m = result.metrics, py = row.metrics;
    if ((m.settling_time === null) !== (py.settling_time === null)) failures.push(`${where}: settled?`);
    else if (py.settling_time !== null && Math.abs(m.settling_time - py.settling_time) > 1e-4) {
      failures.push(`${where}: settling ${m.settling_time} vs ${py.settling_time}`);
    }
    if (Math.abs(m.overshoot_pct - py.overshoot_pct) > 1e-5) failures.push(`${where}: overshoot`);
    if (!near(m.peak_speed, py.peak_speed, 1e-7)) failures.push(`${where}: peak speed`);
    if (!near(m.peak_thrust, py.peak_thrust, 1e-6)) failures.push(`${where}: peak thrust`);
    if (Math.abs(m.saturated_fraction - py.saturated_fraction) > 1e-3) failures.push(`${where}: saturated`);
    if (Math.abs(m.steady_state_error - py.steady_state_error) > 1e-7) failures.push(`${where}: error`);
    const kinds = result.violations.map(v => v.clause).join(), expected = row.violations.map(v => v.clause).join();
    if (kinds !== expected) failures.push(`${where}: violations ${kinds} vs ${expected}`);
    if (result.meets !== (row.violations.length === 0)) failures.push(`${where}: meets`);
  }
  assert.deepEqual(failures, []);
});

test("an infeasible minimum-time setting gives rovlib's reason, not numbers", () => {
  for (const row of rows.filter(r => r.infeasible)) {
    const result = runLab(config, "minimum_time", row.values);
    assert.equal(result.metrics, null, JSON.stringify(row.values));
    assert.equal(result.meets, false);
    assert.match(result.message, /^Infeasible setting: /);
    const name = row.infeasible.split(" ")[0];   // rovlib names the parameter first
    assert.ok(result.message.startsWith(`Infeasible setting: ${name} must be`),
      `${result.message} / ${row.infeasible}`);
  }
});

test("a run of the minimum-time lab takes a few milliseconds", () => {
  const values = {thrust_fraction: 0.5, speed_fraction: 0.9, step: 20, vehicle: "RRC"};
  runLab(config, "minimum_time", values);
  const times = [];
  for (let k = 0; k < 15; k++) {
    const start = performance.now();
    runLab(config, "minimum_time", {...values, thrust_fraction: 0.5 + 0.03 * k});
    times.push(performance.now() - start);
  }
  times.sort((a, b) => a - b);
  assert.ok(times[7] < 40, `median ${times[7].toFixed(1)} ms`);
});
