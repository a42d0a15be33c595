// Node tests of the sampled loop and the sliding mode lab's engine against rovlib: the exact constant-thrust step
// (against rovlib's and against a fine Runge-Kutta integration), the SMC's design rule, whole runs on the true
// plant with rovlib's seeded noise, metrics, verdicts and the sliding variable. Every expected value comes from
// weblab/fixtures.json (weblab/make_fixtures.py, from rovlib) unless said otherwise.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {heaveStep, runLab, simulateSampled, coefficientLaw, lawCoefficients, stepReference, lateStd,
  estimatorFor, thrusterTarget} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config, cases = fixtures.sliding_mode;
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);

test("heaveStep is rovlib's exact hold step on every branch", () => {
  for (const c of cases.heave_steps) {
    const [dz, w] = heaveStep(c.w0, c.force, c.mass, c.drag, c.h);
    assert.ok(near(dz, c.dz, 1e-12, 1e-14) && near(w, c.w, 1e-12, 1e-14),
      `${JSON.stringify(c)}: got ${dz}, ${w}`);
  }
});

/** z and w after h [s] of m w' = F - c w|w| from (0, w0), by classical RK4 with n steps (an independent oracle). */
function rk4Hold(w0, force, m, c, h, n) {
  const f = w => (force - c * w * Math.abs(w)) / m, dt = h / n;
  let z = 0, w = w0;
  for (let i = 0; i < n; i++) {
    const k1 = f(w), k2 = f(w + 0.5 * dt * k1), k3 = f(w + 0.5 * dt * k2), k4 = f(w + dt * k3);
    z += dt / 6 * (w + 2 * (w + 0.5 * dt * k1) + 2 * (w + 0.5 * dt * k2) + (w + dt * k3));
    w += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return [z, w];
}

test("heaveStep solves m w' = F - c w|w| (an independent RK4 at 1e5 steps)", () => {
  for (const [w0, force, h] of [[-0.8, 40, 5], [0.6, -90, 1], [1.5, 3, 2], [0.2, 96, 0.5], [-0.3, -5, 3]]) {
    const [z, w] = rk4Hold(w0, force, 123.275, 72.5, h, 100000);
    const [dz, w1] = heaveStep(w0, force, 123.275, 72.5, h);
    assert.ok(near(w1, w, 1e-9, 1e-11), `w: ${w1} vs ${w}`);
    assert.ok(near(dz, z, 1e-9, 1e-11), `dz: ${dz} vs ${z}`);
  }
});

test("the sampled loop is the zero-order hold of the law (an FLC on SIRI, each hold by an independent RK4)", () => {
  const plant = config.vehicles.SIRI, law = lawCoefficients(plant, 0.3), h = 0.2, r = 8;
  const run = simulateSampled(plant, coefficientLaw(law), stepReference(r), 40, h);
  let z = 0, w = 0;
  for (let k = 0; k < run.t.length; k++) {
    assert.ok(near(run.z[k], z, 1e-9, 1e-10) && near(run.w[k], w, 1e-9, 1e-10), `k = ${k}`);
    const command = law.c_hat * w * Math.abs(w) + law.k_error * (r - z) - law.k_speed * w;
    const u = Math.min(Math.max(command, -plant.thrust_max), plant.thrust_max);
    assert.ok(near(run.u[k], u, 1e-9, 1e-9), `u[${k}]`);
    const [dz, w1] = rk4Hold(w, u, plant.mass, plant.drag, h, 200);
    z += dz; w = w1;
  }
});

test("the parts: deadband and limit, difference and Kalman estimators as rovlib.parts defines them", () => {
  assert.equal(thrusterTarget({deadband: 2}, 1.5, 10), 0);
  assert.equal(thrusterTarget({deadband: 2}, -5, 10), -3);
  assert.equal(thrusterTarget({deadband: 2}, 50, 10), 10);
  const difference = estimatorFor({estimator: "difference"}, 0.5);
  assert.deepEqual(difference(0, 1.0, 9, 0), [1.0, 0]);
  assert.deepEqual(difference(1, 2.0, 9, 0), [2.0, 2.0]);
  const kalman = estimatorFor({estimator: "kalman", filter: {A: [[1, 0.1], [0, 1]], B: [0.005, 0.1],
    gain: [0.5, 0.25]}}, 0.1);
  assert.deepEqual(kalman(0, 2.0, 0, 0), [1.0, 0.5]);
  const [z1, w1] = kalman(1, 2.0, 0, 10);  // predict 1 + 0.05 + 0.05 = 1.1, 0.5 + 1 = 1.5; innovation 0.9
  assert.ok(near(z1, 1.1 + 0.45, 1e-12) && near(w1, 1.5 + 0.225, 1e-12));
  assert.equal(lateStd(Float64Array.from([0, 1, 2, 3]), Float64Array.from([9, 1, 3, 1]), 1), Math.sqrt(8 / 9));
});

test("the configuration's noise is rovlib's seeded unit normal, long enough for the lab's run", () => {
  const rule = config.labs.sliding_mode.sliding_mode;
  assert.ok(config.noise.unit.length >= Math.floor(rule.t_final / rule.sample_time) + 1);
  const mean = config.noise.unit.reduce((a, b) => a + b, 0) / config.noise.unit.length;
  assert.ok(Math.abs(mean) < 0.1);
});

test("sliding mode lab: design, both runs' metrics and verdicts agree with rovlib at every fixture point", () => {
  let feasible = 0, infeasible = 0;
  for (const row of cases.points) {
    const result = runLab(config, "sliding_mode", row.values);
    const where = JSON.stringify(row.values);
    if (row.error) {
      infeasible++;
      assert.equal(result.response, null, where);
      assert.match(result.message, /^Infeasible setting: /, where);
      assert.ok(result.message.includes(row.error.split(" ")[0]), `${where}: ${result.message} vs ${row.error}`);
      continue;
    }
    feasible++;
    assert.equal(result.message, "", where);
    assert.ok(near(result.design.smc.cruise_speed, row.cruise_speed, 1e-12), where);
    assert.ok(near(result.design.smc.k_integral, row.k_integral, 1e-12), where);
    assert.ok(near(result.design.smc.floor, row.gain, 1e-12), where);
    assert.ok(near(result.minimumTime, row.minimum_time, 1e-12), where);
    // A loop that chatters (sampled beyond its boundary layer's stability limit, T > 2 phi m / K0 with the true
    // mass: chapter 11's estimate) is a chaotic sequence of thrust switches: last-bit differences of the libm
    // (tanh, atanh, log1p in the exact hold step) reorder its switches, and with them its overshoot (the peak falls in the chatter), saturated
    // share and final sample. Its verdict, settling time and peaks agree as required; those three within 0.5
    // points, 0.02 and its spread. Every other run agrees within the lab's tolerances.
    const rule = config.labs.sliding_mode.sliding_mode, v = row.values;
    const beyond = rule.sample_time > 2 * v.boundary_layer * v.mass_factor * config.vehicles[v.vehicle].mass / v.gain;
    row.metrics.forEach((expected, k) => {
      const got = result.plantMetrics[k], chaotic = k === 0 && beyond;
      if (expected.settling_time === null) assert.equal(got.settling_time, null, `${where} run ${k}`);
      else assert.ok(near(got.settling_time, expected.settling_time, 0.005, 0.05), `${where} run ${k}: t_s`);
      assert.ok(Math.abs(got.overshoot_pct - expected.overshoot_pct) <= (chaotic ? 0.5 : 0.02),
        `${where} run ${k}: overshoot`);
      assert.ok(near(got.peak_speed, expected.peak_speed, 0.005), `${where} run ${k}: peak speed`);
      assert.ok(near(got.peak_thrust, expected.peak_thrust, 0.005), `${where} run ${k}: peak thrust`);
      assert.ok(Math.abs(got.saturated_fraction - expected.saturated_fraction) <= (chaotic ? 0.02 : 0.005),
        `${where} run ${k}: saturated`);
      if (!chaotic) {
        assert.ok(Math.abs(got.steady_state_error - expected.steady_state_error) <= 1e-4, `${where} run ${k}`);
      }
      assert.deepEqual(result.plantViolations[k].map(v => v.clause), row.violations[k].map(v => v.clause),
        `${where} run ${k}: verdict`);
    });
    assert.equal(result.meets, row.violations.every(v => v.length === 0), where);
    if (row.reach_time === null) assert.equal(result.sliding.reachTime, null, where);
    else assert.ok(Math.abs(result.sliding.reachTime - row.reach_time) <= 0.11, `${where}: reach time`);
    // the late statistics: within 0.5 percentage point and 0.5 %; of a loop that chatters (sampled beyond its
    // layer's stability limit, as above) within 3 points and 3 %: its late samples are a chaotic sequence,
    // which last-bit differences of the libm reorder (its step metrics above still agree as required)
    const chatters = beyond;
    assert.ok(Math.abs(result.sliding.inLayerPct - row.in_layer_pct) <= (chatters ? 3 : 0.5), `${where}: in layer`);
    row.thrust_std.forEach((x, k) => assert.ok(near(result.sliding.thrustStd[k], x, k === 0 && chatters ? 0.03
      : 0.005, 1e-6), `${where}: thrust std ${k}`));
  }
  assert.ok(feasible >= 15 && infeasible >= 3, `${feasible} feasible, ${infeasible} infeasible`);
});

test("sliding mode lab: the traces (depth, speed, thrust, integral, sliding variable) follow rovlib's sample by sample",
  () => {
    for (const trace of cases.traces) {
      const result = runLab(config, "sliding_mode", trace.values);
      result.responses.forEach((run, k) => {
        assert.equal(run.t.length, trace.t[k].length);
        for (let i = 0; i < run.t.length; i++) {
          assert.ok(near(run.z[i], trace.z[k][i], 1e-6, 1e-7), `run ${k} z[${i}]`);
          assert.ok(near(run.w[i], trace.w[k][i], 1e-6, 1e-7), `run ${k} w[${i}]`);
          assert.ok(near(run.u[i], trace.u[k][i], 1e-5, 1e-5), `run ${k} u[${i}]`);
        }
      });
      for (let i = 0; i < trace.s.length; i++) assert.ok(near(result.sliding.s[i], trace.s[i], 1e-5, 1e-7), `s[${i}]`);
    }
  });
