// Node tests of chapter 12's static lab (weblab/mpc_lab.js) against the kernel lab (rovlib.labs.mpc): at each of
// the fixtures' settings, the run's thrust and depth at every sample, its metrics and verdict, and the plan shown,
// or the refusal of a setting over the work limit. Every expected value comes from weblab/mpc-fixtures.json
// (weblab/make_mpc_fixtures.py: the kernel lab's design, rovlib.simulate, rovlib.step_metrics,
// rovlib.labs.mpc.plan_at); the configuration is the static labs' (weblab/fixtures.json).
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {runLab} from "./engine.js";
import "./mpc_lab.js";

const read = name => JSON.parse(readFileSync(new URL(name, import.meta.url), "utf8"));
const lab = read("./mpc-fixtures.json").lab, base = read("./fixtures.json").config;
const config = base;
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);

test("the fixtures cover every vehicle, both designs, noise, a mismatched plant, a short horizon and a refusal", () => {
  const cases = lab.cases;
  assert.deepEqual([...new Set(cases.map(c => c.values.vehicle))].sort(), ["NEROV", "RRC", "SIRI"]);
  assert.ok(cases.some(c => c.values.robust) && cases.some(c => !c.values.robust));
  assert.ok(cases.some(c => c.values.noise_std > 0 && c.values.mass_factor !== 1));
  assert.ok(cases.some(c => c.violations && c.violations.length > 0) && cases.some(c => c.error));
  // the static labs' seeded noise is the kernel lab's: the same seed, the same draws; and the configuration served
  // is the one the fixtures were made with
  assert.deepEqual(base.noise.unit.slice(0, lab.noise.length), lab.noise);
  assert.deepEqual(base.labs.mpc.mpc, lab.mpc);
});

test("the static lab's run, verdict and plan are the kernel lab's at every setting", () => {
  const names = ["overshoot_pct", "settling_time", "peak_speed", "peak_thrust", "saturated_fraction",
    "steady_state_error"];
  for (const c of lab.cases) {
    const result = runLab(config, "mpc", c.values), where = JSON.stringify(c.values);
    if (c.error) {
      assert.equal(result.response, null, where);
      assert.ok(result.message.includes(c.error), `${where}: ${result.message}`);
      continue;
    }
    assert.equal(result.design.horizon, c.holds, where);
    const u = result.response.u, z = result.response.z, umax = result.plant.thrust_max;
    assert.equal(u.length, c.u.length, where);
    c.u.forEach((x, k) => assert.ok(near(u[k], x, 0, 1e-4 * umax), `${where}: u[${k}] = ${u[k]} vs ${x}`));
    c.z.forEach((x, k) => assert.ok(near(z[k], x, 0, 1e-6), `${where}: z[${k}] = ${z[k]} vs ${x}`));
    for (const name of names) {
      const expected = c.metrics[name];
      if (expected === null) { assert.equal(result.metrics[name], null, `${where}: ${name}`); continue; }
      assert.ok(near(result.metrics[name], expected, 1e-5, 1e-6), `${where}: ${name} ${result.metrics[name]} vs ` +
        `${expected}`);
    }
    assert.deepEqual(result.violations.map(v => v.clause), c.violations, where);
    if (c.plan === null) { assert.equal(result.plan, null, where); continue; }
    const p = result.plan;
    assert.equal(p.t[0], c.plan.t[0], where);
    assert.equal(p.z.length, c.plan.z.length, where);
    c.plan.z.forEach((x, j) => assert.ok(near(p.z[j], x, 0, 1e-6), `${where}: plan z[${j}] = ${p.z[j]} vs ${x}`));
    c.plan.w.forEach((x, j) => assert.ok(near(p.w[j], x, 0, 1e-7), `${where}: plan w[${j}]`));
    c.plan.u.forEach((x, j) => assert.ok(near(p.u[j], x, 0, 1e-4 * umax), `${where}: plan u[${j}]`));
    assert.ok(near(p.cost, c.plan.cost, 1e-6, 1e-9), `${where}: plan cost ${p.cost} vs ${c.plan.cost}`);
  }
});

test("a setting out of range is refused by name, before any run", () => {
  const values = lab.cases[0].values;
  for (const [name, value] of [["sample_time", 0], ["horizon", -1], ["effort_weight", 0], ["noise_std", 2],
    ["mass_factor", 0], ["robust", "yes"]]) {
    const result = runLab(config, "mpc", {...values, [name]: value});
    assert.equal(result.response, null, name);
    assert.match(result.message, new RegExp(`^Infeasible setting: ${name} must be`), name);
  }
});
