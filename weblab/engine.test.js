// Node tests of the labs' engine against rovlib: `node --test weblab/` (make test runs them).
// Every expected value comes from weblab/fixtures.json, written by weblab/make_fixtures.py from rovlib; the
// Riccati check uses the residual of the equation itself.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {
  augmentedModel, closedLoopPolynomial, lawCoefficients, lqr, lyapunovCost, polePlacement, polynomialRoots,
  runLab, simulate, stateFeedbackGains, stepMetrics, violations, zieglerNichols,
} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config;
const LABS = ["flc", "pid", "pole_placement", "lqr"];

// The tolerances: 0.5 % relative (or 0.05 s / 1e-3 absolute near zero), 0.02 percentage points of
// overshoot, 0.005 of saturated fraction, and the same verdict. The peak speed, measured by the same rule on both
// sides (no refinement of the speed across a saturation switch), agrees to 1e-6 relative (3e-8 holds).
const clauseOf = v => v.clause;

test("verdicts name the configuration's clauses, in its order, with rovlib's limits", () => {
  const spec = config.specification, vehicle = config.vehicles.SIRI;
  assert.deepEqual(spec.clauses, ["overshoot", "speed", "saturation", "steady-state error", "settling"]);
  const good = {overshoot_pct: 0.5, peak_speed: 0.4, peak_thrust: 10, saturated_fraction: 0, steady_state_error: 0,
    settling_time: 50};
  assert.deepEqual(violations(spec, good, vehicle), []);
  const bad = {overshoot_pct: 2, peak_speed: 0.6, peak_thrust: 10, saturated_fraction: 0.1, steady_state_error: 0.5,
    settling_time: null};
  const found = violations(spec, bad, vehicle);
  assert.deepEqual(found.map(clauseOf), spec.clauses);
  assert.deepEqual(found.map(v => v.limit), [spec.overshoot_max_pct, vehicle.speed_max, 0, spec.error_max, spec.hold]);
  found.forEach(v => assert.ok(v.message.startsWith(v.clause), v.message));
  // a missing (NaN) metric never passes
  assert.deepEqual(violations(spec, {...good, peak_speed: NaN}, vehicle).map(clauseOf), ["speed"]);
});

function close(actual, expected, {rel = 0.005, abs = 1e-3} = {}) {
  return Math.abs(actual - expected) <= Math.max(rel * Math.abs(expected), abs);
}

function metricErrors(js, py) {
  const errors = [];
  if (!(Math.abs(js.overshoot_pct - py.overshoot_pct) <= 0.02)) errors.push("overshoot_pct");
  if ((js.settling_time === null) !== (py.settling_time === null)) errors.push("settling_time (settled?)");
  else if (py.settling_time !== null && !close(js.settling_time, py.settling_time, {abs: 0.05})) {
    errors.push("settling_time");
  }
  if (!close(js.peak_speed, py.peak_speed, {rel: 1e-6, abs: 0})) errors.push("peak_speed");
  if (!close(js.peak_thrust, py.peak_thrust)) errors.push("peak_thrust");
  if (!(Math.abs(js.saturated_fraction - py.saturated_fraction) <= 0.005)) errors.push("saturated_fraction");
  return errors;
}

test("the fixtures cover every lab with at least 20 points, three vehicles, saturation, instability", () => {
  for (const lab of LABS) {
    const rows = fixtures.points[lab];
    assert.ok(rows.length >= 20, `${lab}: ${rows.length} points`);
    assert.equal(new Set(rows.map(r => r.values.vehicle)).size, 3, lab);
    assert.ok(rows.some(r => r.metrics && r.metrics.saturated_fraction > 0.3), `${lab}: heavy saturation`);
  }
  assert.ok(fixtures.points.pid.some(r => r.unstable), "an unstable PID setting");
  assert.ok(fixtures.points.pole_placement.some(r => r.infeasible), "an infeasible pole placement");
  assert.ok(fixtures.points.lqr.some(r => r.infeasible), "an LQR without stabilizing solution");
  const verdicts = LABS.flatMap(lab => fixtures.points[lab].filter(r => r.metrics)
    .map(r => r.violations.length === 0));
  assert.ok(verdicts.includes(true) && verdicts.includes(false), "points that pass and points that fail");
});

for (const lab of LABS) {
  test(`${lab} lab: law, run length, metrics and verdict match rovlib at every fixture point`, () => {
    const failures = [];
    for (const row of fixtures.points[lab]) {
      const result = runLab(config, lab, row.values);
      const where = JSON.stringify(row.values);
      if (row.infeasible) {
        if (result.metrics !== null || !/^Infeasible/.test(result.message)) {
          failures.push(`${where}: should be infeasible`);
        }
        continue;
      }
      if (result.metrics === null) { failures.push(`${where}: JS says ${result.message}`); continue; }
      for (const [name, value] of Object.entries(row.law)) {
        if (!close(result.law[name], value, {rel: 1e-6, abs: 1e-9 * Math.max(1, Math.abs(value))})) {
          failures.push(`${where}: law.${name} ${result.law[name]} vs ${value}`);
        }
      }
      if (result.tFinal !== row.t_final) failures.push(`${where}: t_final ${result.tFinal} vs ${row.t_final}`);
      const errors = metricErrors(result.metrics, row.metrics);
      if (errors.length) {
        failures.push(`${where}: ${errors.join(", ")}: ${JSON.stringify(result.metrics)} vs ` +
          JSON.stringify(row.metrics));
      }
      if (result.meets !== (row.violations.length === 0)) {
        failures.push(`${where}: meets ${result.meets} vs ${row.violations}`);
      }
      const kinds = result.violations.map(clauseOf), expected = row.violations.map(clauseOf);
      if (kinds.join() !== expected.join()) failures.push(`${where}: violations ${kinds} vs ${expected}`);
      if ((result.message.startsWith("Unstable")) !== row.unstable) failures.push(`${where}: unstable flag`);
    }
    assert.deepEqual(failures, []);
  });
}

test("the integrator follows rovlib's LSODA traces (rtol 1e-10) to 1e-6 of the step", () => {
  for (const trace of fixtures.traces) {
    const values = trace.values, vehicle = config.vehicles[values.vehicle];
    const row = fixtures.points[trace.lab].find(r => JSON.stringify(r.values) === JSON.stringify(values));
    const response = simulate(vehicle, row.law, values.step, trace.t_final, config.dt, config.solver);
    assert.equal(response.t.length, trace.t.length);
    let worst = 0, worstW = 0;
    for (let i = 0; i < trace.t.length; i++) {
      worst = Math.max(worst, Math.abs(response.z[i] - trace.z[i]));
      worstW = Math.max(worstW, Math.abs(response.w[i] - trace.w[i]));
      assert.ok(Math.abs(response.t[i] - trace.t[i]) < 1e-9);
    }
    assert.ok(worst <= 1e-6 * values.step, `${trace.lab} ${JSON.stringify(values)}: max |dz| ${worst}`);
    assert.ok(worstW <= 1e-6, `${trace.lab}: max |dw| ${worstW}`);
  }
});

test("LQR gains match control.lqr to 1e-6 relative and solve the Riccati equation", () => {
  for (const c of fixtures.lqr) {
    const mass = config.vehicles[c.vehicle].mass;
    const {K} = lqr(mass, c.lam, ...c.Q, c.R);
    const norm = Math.hypot(...c.K);
    K.forEach((k, i) => assert.ok(Math.abs(k - c.K[i]) <= 1e-6 * norm, `${JSON.stringify(c)}: K ${K}`));
    // Riccati residual A'P + PA - P B B'P / R + Q with P from the closed loop's Lyapunov equation
    const {A, B} = augmentedModel(mass, c.lam);
    const Q = [[c.Q[0], 0, 0], [0, c.Q[1], 0], [0, 0, c.Q[2]]];
    const P = lyapunovCost(A, B, K, Q, c.R);
    const PB = P.map(row => row.reduce((s, p, j) => s + p * B[j], 0));
    PB.forEach((v, i) => assert.ok(Math.abs(v / c.R - K[i]) <= 1e-6 * norm, "K = R^-1 B'P"));
    let scale = 0, worst = 0;
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) {
      let r = Q[i][j] - PB[i] * PB[j] / c.R;
      for (let k = 0; k < 3; k++) r += A[k][i] * P[k][j] + P[i][k] * A[k][j];
      worst = Math.max(worst, Math.abs(r));
      scale = Math.max(scale, Math.abs(Q[i][j]), Math.abs(PB[i] * PB[j] / c.R));
      assert.ok(Math.abs(P[i][j] - c.P[i][j]) <= 1e-6 * Math.max(...c.P.flat().map(Math.abs)), "P");
    }
    assert.ok(worst <= 1e-8 * scale, `Riccati residual ${worst} of ${scale}`);
  }
  assert.throws(() => lqr(100, 0.1, 1, 1, 0, 1e-3), RangeError);
});

test("pole placement gains match rovlib.pole_placement and place the poles", () => {
  for (const c of fixtures.pole_placement) {
    const mass = config.vehicles[c.vehicle].mass;
    const {K, poles} = polePlacement(mass, c.lam, c.omega_n, c.zeta, c.integral_pole);
    const norm = Math.hypot(...c.K);
    K.forEach((k, i) => assert.ok(Math.abs(k - c.K[i]) <= 1e-6 * norm, `${JSON.stringify(c)}: ${K}`));
    const law = lawCoefficients({mass, drag: 1}, c.lam, stateFeedbackGains(K));
    const roots = polynomialRoots(closedLoopPolynomial(law));
    for (const p of poles) {
      const nearest = Math.min(...roots.map(r => Math.hypot(r.re - p.re, r.im - p.im)));
      assert.ok(nearest <= 1e-5 * Math.max(1, Math.hypot(p.re, p.im)), `pole ${p.re}+${p.im}j placed`);
    }
  }
  assert.throws(() => polePlacement(100, 0.1, 0.1, 0, 0.1), RangeError);
});

test("Ziegler-Nichols gains match rovlib.ziegler_nichols at every lambda", () => {
  const zn = config.ziegler_nichols;
  for (const c of fixtures.ziegler_nichols) {
    const result = zieglerNichols(zn.identified[c.vehicle], zn.lam, c.lam);
    for (const key of ["L", "T", "K"]) {
      assert.ok(close(result[key], c[key], {rel: 1e-9, abs: 0}), `${key} ${JSON.stringify(c)}`);
    }
    for (const key of ["kp", "ki", "kd"]) assert.ok(close(result.pid[key], c[key], {rel: 1e-9, abs: 0}), key);
  }
});

test("polynomial roots: cubic and quadratic, real and complex", () => {
  const sorted = r => r.map(p => [p.re, p.im]).sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  // (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6
  sorted(polynomialRoots([1, 6, 11, 6])).forEach(([re, im], i) => {
    assert.ok(Math.abs(re + 3 - i) < 1e-12 && im === 0);
  });
  // (s - 0.5)(s^2 + 0.2 s + 4)
  const r = sorted(polynomialRoots([1, -0.3, 3.9, -2]));
  assert.ok(Math.abs(r[0][0] + 0.1) < 1e-12 && Math.abs(Math.abs(r[0][1]) - Math.sqrt(3.99)) < 1e-12);
  assert.ok(Math.abs(r[2][0] - 0.5) < 1e-12);
  // a0 = 0: a root at the origin; s^2 + 2 s + 1
  assert.ok(sorted(polynomialRoots([1, 2, 1, 0])).some(([re, im]) => re === 0 && im === 0));
  sorted(polynomialRoots([1, 2, 1])).forEach(([re]) => assert.ok(Math.abs(re + 1) < 1e-7));
});

test("settling is the band crossing and needs the last sample inside the band, as rovlib.step_metrics", () => {
  // The FLC step 1 - (1 + lam t) exp(-lam t) on a 0.05 s grid, with its exact speed, enters the 2 % band once,
  // at the analytic x / lam, (1 + x) exp(-x) = 0.02, found here by bisection.
  const lam = 0.1, dt = 0.05, f = x => (1 + x) * Math.exp(-x) - 0.02;
  let lo = 1, hi = 20;
  for (let i = 0; i < 100; i++) [lo, hi] = f((lo + hi) / 2) > 0 ? [(lo + hi) / 2, hi] : [lo, (lo + hi) / 2];
  const first = Math.ceil(lo / lam / dt);
  const run = n => {
    const t = Array.from({length: n + 1}, (_, i) => i * dt);
    const z = t.map(s => 1 - (1 + lam * s) * Math.exp(-lam * s));
    const w = t.map(s => lam * lam * s * Math.exp(-lam * s));
    const zeros = t.map(() => 0);
    return {t, z, w, u: zeros, u_cmd: zeros, r: t.map(() => 1)};
  };
  const plant = {thrust_max: 100};
  assert.equal(stepMetrics(run(first - 1), plant, 0.02).settling_time, null);
  assert.ok(Math.abs(stepMetrics(run(first), plant, 0.02).settling_time - lo / lam) < 1e-6);
});
