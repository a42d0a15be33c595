// Node tests of the real vehicle lab's engine against rovlib: the sampled loop with a noisy sensor, a speed
// estimate (measured, finite difference, Kalman) and a thruster with a lag and a deadband, its metrics and verdicts,
// the depth and speed the law read, and the limit cycle it marks. Every expected value comes from
// weblab/fixtures.json (weblab/make_fixtures.py, from rovlib) unless said otherwise.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {depthNoise, limitCycle, runLab} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config, cases = fixtures.real_vehicle;
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);

test("real vehicle lab: each run's metrics, verdict and limit cycle agree with rovlib at every fixture point", () => {
  let cycles = 0, estimators = new Set();
  for (const row of cases.points) {
    const where = JSON.stringify(row.values);
    const result = runLab(config, "real_vehicle", row.values);
    if (row.error) {
      assert.equal(result.response, null, where);
      assert.match(result.message, /^Infeasible setting: /, where);
      continue;
    }
    estimators.add(row.values.estimator);
    assert.equal(result.tFinal, row.t_final, where);
    for (const key of ["k_error", "k_speed", "k_integral", "c_hat"]) assert.equal(result.law[key], row.law[key]);
    const got = result.metrics, expected = row.metrics;
    if (expected.settling_time === null) assert.equal(got.settling_time, null, where);
    else assert.ok(near(got.settling_time, expected.settling_time, 0.005, 0.05), `${where}: t_s`);
    assert.ok(Math.abs(got.overshoot_pct - expected.overshoot_pct) <= 0.02, `${where}: overshoot`);
    assert.ok(near(got.peak_speed, expected.peak_speed, 0.005), `${where}: peak speed`);
    assert.ok(near(got.peak_thrust, expected.peak_thrust, 0.005), `${where}: peak thrust`);
    assert.ok(Math.abs(got.saturated_fraction - expected.saturated_fraction) <= 0.005, `${where}: saturated`);
    assert.ok(Math.abs(got.steady_state_error - expected.steady_state_error) <= 1e-4, `${where}: final error`);
    assert.deepEqual(result.violations.map(v => v.clause), row.violations.map(v => v.clause), `${where}: verdict`);
    assert.equal(result.cycle === null, row.cycle === null, `${where}: limit cycle`);
    if (row.cycle) {
      cycles++;
      assert.ok(near(result.cycle.period, row.cycle.period, 1e-6), `${where}: period`);
      assert.ok(near(result.cycle.depth_amplitude, row.cycle.depth_amplitude, 1e-6), `${where}: amplitude`);
      assert.ok(near(result.cycle.command_amplitude, row.cycle.command_amplitude, 1e-6), `${where}: command`);
      assert.equal(result.cycle.cycles, row.cycle.cycles);
      assert.match(result.message, /Limit cycle/);
    }
  }
  assert.ok(cycles >= 2, `${cycles} limit cycles among the fixture points`);
  assert.deepEqual([...estimators].sort(), ["difference", "kalman", "measured"]);
});

test("real vehicle lab: the depth and speed the law read follow rovlib's sample by sample (each estimator)", () => {
  for (const trace of cases.traces) {
    const result = runLab(config, "real_vehicle", trace.values);
    const [run, view] = result.responses;
    assert.equal(run.t.length, trace.t.length);
    for (let i = 0; i < run.t.length; i++) {
      assert.ok(near(run.z[i], trace.z[i], 1e-7, 1e-9), `${trace.values.estimator} z[${i}]`);
      assert.ok(near(run.u[i], trace.u[i], 1e-6, 1e-7), `${trace.values.estimator} u[${i}]`);
      assert.ok(near(view.z[i], trace.z_used[i], 1e-7, 1e-9), `${trace.values.estimator} depth read [${i}]`);
      assert.ok(near(view.w[i], trace.w_used[i], 1e-6, 1e-8), `${trace.values.estimator} speed read [${i}]`);
    }
  }
});

test("limitCycle measures a sampled sinusoid exactly (rovlib.limit_cycle's docstring example)", () => {
  const t = Float64Array.from({length: 10001}, (_, i) => i * 0.1);
  const z = t.map(x => 8 + 0.25 * Math.sin(2 * Math.PI * x / 120)), uCmd = t.map(() => 0);
  const cycle = limitCycle({t, z, u_cmd: uCmd}, 100);
  assert.ok(near(cycle.period, 120, 1e-6) && near(cycle.depth_amplitude, 0.25, 1e-6) && cycle.cycles === 7);
  assert.equal(limitCycle({t, z: t.map(() => 8), u_cmd: uCmd}, 100), null);
});

test("real vehicle lab: a setting rovlib refuses says why", () => {
  const values = {...Object.fromEntries(config.labs.real_vehicle.parameters.map(p => [p.name, p.default]))};
  assert.match(runLab(config, "real_vehicle", {...values, estimator: "psychic"}).message, /estimator must be/);
  assert.match(runLab(config, "real_vehicle", {...values, design: "PD"}).message, /design must be one of/);
  assert.match(runLab(config, "real_vehicle", {...values, sample_time: 50}).message, /sample_time must be/);
});

test("the sampled labs read their noise from the configuration, and say so when the page did not load it", () => {
  const noisy = cases.points.find(row => !row.error && row.values.noise_std > 0);
  assert.ok(noisy, "a fixture point with noise");
  const {noise, ...bare} = config;  // a page without rov-lab-noise.js
  assert.deepEqual(depthNoise(config, 0.01), noise.unit.map(x => 0.01 * x));
  assert.equal(depthNoise(bare, 0), null);
  assert.throws(() => runLab(bare, "real_vehicle", noisy.values), /rov-lab-noise\.js/);
  assert.throws(() => runLab(bare, "sliding_mode", {...config.labs.sliding_mode.parameters.reduce(
    (v, p) => ({...v, [p.name]: p.default}), {}), noise_std: 0.01}), /rov-lab-noise\.js/);
});
