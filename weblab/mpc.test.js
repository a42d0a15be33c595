// Node tests of the QP solver (qp.js) and the model predictive law (mpc.js) against rovlib: the QPs rovlib.mpc
// builds, DAQP's optima of the book's QPs, and whole closed loops of rovlib.simulate. Every expected value comes
// from weblab/mpc-fixtures.json (weblab/make_mpc_fixtures.py, from rovlib) unless said otherwise.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {solveQP} from "./qp.js";
import {modelPredictive, predictionMatrices} from "./mpc.js";
import {simulateSampled, stepReference, stepMetrics} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./mpc-fixtures.json", import.meta.url), "utf8"));
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);
const maxAbs = xs => xs.reduce((m, x) => Math.max(m, Math.abs(x)), 0);

test("the prediction is the sampled double integrator (rovlib.mpc.prediction_matrices' example)", () => {
  const [Gz, Gw] = predictionMatrices(1, 2);
  assert.deepEqual(Array.from(Gz), [0.5, 0, 1.5, 0.5]);
  assert.deepEqual(Array.from(Gw), [1, 0, 1, 1]);
});

test("the QP of a sample is rovlib's, entry by entry (nominal and robust, soft)", () => {
  for (const {design, args, qp} of fixtures.problems) {
    const js = modelPredictive(fixtures.designs[design]).problem(args.z, args.w, args.r, args.trim, args.speeds,
      args.soft);
    const n = qp.f.length;
    for (const key of ["H", "A", "E"]) {
      const rows = qp[key];
      assert.equal(js[key].length, rows.length * n, `${design} ${key}: size`);
      rows.forEach((row, i) => row.forEach((x, j) => {
        const got = js[key][i * n + j];
        assert.ok(near(got, x, 1e-12, 1e-12), `${design} ${key}[${i}, ${j}]: ${got} vs ${x}`);
      }));
    }
    for (const key of ["f", "b", "e"]) {
      assert.equal(js[key].length, qp[key].length, `${design} ${key}: size`);
      qp[key].forEach((x, i) => assert.ok(near(js[key][i], x, 1e-12, 1e-12), `${design} ${key}[${i}]`));
    }
  }
});

test("the solver meets the KKT conditions on a QP rovlib builds (its multipliers, an independent check)", () => {
  const {design, args} = fixtures.problems[1];
  const qp = modelPredictive(fixtures.designs[design]).problem(args.z, args.w, args.r, args.trim, args.speeds, true);
  const result = solveQP(qp), {x, multipliers: mu} = result, n = qp.f.length, p = qp.b.length;
  assert.equal(result.status, "optimal");
  for (let i = 0; i < p; i++) {
    let ax = 0;
    for (let j = 0; j < n; j++) ax += qp.A[i * n + j] * x[j];
    assert.ok(ax - qp.b[i] <= 1e-9, `row ${i} violated by ${ax - qp.b[i]}`);
    assert.ok(mu[i] >= 0 && Math.abs(mu[i] * (qp.b[i] - ax)) < 1e-8, `row ${i}: complementarity`);
  }
  for (let j = 0; j < n; j++) {
    let g = qp.f[j];
    for (let k = 0; k < n; k++) g += qp.H[j * n + k] * x[k];
    for (let i = 0; i < p; i++) g += qp.A[i * n + j] * mu[i];
    assert.ok(Math.abs(g) < 1e-7 * Math.max(1, maxAbs(qp.f)), `stationarity ${j}: ${g}`);
  }
});

test("infeasibility is a result, not an exception", () => {
  // x <= -1 and x >= 1
  const r = solveQP({H: [[2]], f: [0], A: [[1], [-1]], b: [-1, -1]});
  assert.equal(r.status, "infeasible");
  assert.equal(r.x, null);
  for (const activeSet of [[0], [1], [0, 1], [1, 0, 1]]) {
    assert.equal(solveQP({H: [[2]], f: [0], A: [[1], [-1]], b: [-1, -1]}, {activeSet}).status, "infeasible");
  }
  assert.equal(solveQP({H: [[1, 0], [0, -1]], f: [0, 0]}).status, "not-convex");
  assert.equal(solveQP({H: [[1, 0], [0, 1]], f: [0, 0], E: [[1, 1], [2, 2]], e: [1, 2]}).status, "dependent");
  // the equalities with the inequalities: min x^2 + y^2, x + y = 1, x <= 0.2  ->  (0.2, 0.8)
  const s = solveQP({H: [[2, 0], [0, 2]], f: [0, 0], A: [[1, 0]], b: [0.2], E: [[1, 1]], e: [1]});
  assert.ok(near(s.x[0], 0.2, 1e-14) && near(s.x[1], 0.8, 1e-14), `${s.x}`);
});

test("the book's QPs along each design's move: the optimum is DAQP's", () => {
  // Measured against the acceleration the thrust limit gives, u_max / m (the QP's variables are accelerations):
  // the nominal designs' optima agree with DAQP's to 3e-8 of it, the robust designs' to 4e-7 (their Hessians, with
  // the slack weight, are the worst conditioned: the costs still agree to 1e-10 of their size and both points are
  // feasible to 1e-10, so what differs is a flat valley of the cost, not the solver's answer).
  const worst = {};
  for (const c of fixtures.qps) {
    const design = fixtures.designs[c.design];
    const qp = modelPredictive(design).problem(c.args.z, c.args.w, c.args.r, c.args.trim, c.args.speeds, c.args.soft);
    const result = solveQP(qp);
    assert.equal(result.status, c.x === null ? "infeasible" : "optimal", c.design);
    if (c.x === null) continue;
    const scale = design.model.thrust_max / design.model.mass;
    const gap = maxAbs(c.x.map((x, i) => result.x[i] - x)) / scale;
    assert.ok(gap < (design.robust ? 1e-6 : 1e-7), `${c.design} at z = ${c.args.z}: |x - x_DAQP| = ${gap} u_max/m`);
    const first = fixtures.qps.find(q => q.design === c.design).objective;
    assert.ok(Math.abs(result.objective - c.objective) < 1e-9 * Math.abs(first), `${c.design}: cost`);
    worst[c.design] = Math.max(worst[c.design] || 0, gap);
  }
  assert.equal(Object.keys(worst).length, 6);
});

test("a warm start changes the iterations, not the optimum: DAQP's from a neighbour's active set or a wrong guess",
  () => {
  // The guesses: the active set of the QP before it in the list (what the law passes), every thrust row of both
  // signs (infeasible together: the start must drop them), and every row.
  let previous = null, fewer = 0, warmCount = 0;
  for (const c of fixtures.qps) {
    if (c.x === null) continue;
    const design = fixtures.designs[c.design], N = design.horizon;
    const qp = modelPredictive(design).problem(c.args.z, c.args.w, c.args.r, c.args.trim, c.args.speeds, c.args.soft);
    const cold = solveQP(qp), p = qp.b.length;
    const guesses = [Array.from({length: 2 * N}, (_, i) => i), Array.from({length: p}, (_, i) => i)];
    if (previous && previous.design === c.design) guesses.unshift(previous.activeSet);
    const scale = design.model.thrust_max / design.model.mass;
    for (const activeSet of guesses) {
      const warm = solveQP(qp, {activeSet});
      assert.equal(warm.status, "optimal", c.design);
      const gap = maxAbs(c.x.map((x, i) => warm.x[i] - x)) / scale;
      assert.ok(gap < (design.robust ? 1e-6 : 1e-7), `${c.design} at z = ${c.args.z}: |x - x_DAQP| = ${gap} u_max/m`);
    }
    if (previous && previous.design === c.design) {
      warmCount++;
      if (solveQP(qp, {activeSet: previous.activeSet}).iterations < cold.iterations) fewer++;
    }
    previous = {design: c.design, activeSet: cold.activeSet};
  }
  assert.ok(warmCount > 0 && fewer >= warmCount / 2,
    `the neighbour's active set saved iterations in ${fewer} of ${warmCount} QPs`);
});

test("a first sample started from another controller's active sets runs the same loop, with fewer iterations", () => {
  // the fixtures' first run (SIRI's nominal design): rovlib's thrust at every sample is the oracle, as below
  const run = fixtures.runs[0], design = fixtures.designs[run.design];
  const first = modelPredictive(design);
  simulateSampled(run.plant, first.law, stepReference(run.distance), run.t_final, design.sample_time);
  // the same design, and a horizon 10 holds longer (the sets mapped onto its blocks)
  for (const started of [modelPredictive(design, {start: first.firstActiveSets()}),
    modelPredictive({...design, horizon: design.horizon + 10}, {start: first.firstActiveSets()})]) {
    const js = simulateSampled(run.plant, started.law, stepReference(run.distance), run.t_final, design.sample_time);
    if (started.design.horizon === design.horizon) {
      run.u.forEach((u, k) => assert.ok(near(js.u[k], u, 0, 1e-4 * run.plant.thrust_max), `u[${k}]`));
      assert.ok(started.stats.iterations < first.stats.iterations,
        `${started.stats.iterations} iterations, not fewer than ${first.stats.iterations}`);
    } else {
      // a longer horizon: not rovlib's design, but a run that reaches the target
      assert.ok(Math.abs(js.z[js.z.length - 1] - run.distance) < 0.01 * run.distance);
    }
  }
});

test("whole closed loops: the thrust at every sample and the metrics are rovlib's", () => {
  const names = ["overshoot_pct", "settling_time", "peak_speed", "peak_thrust", "saturated_fraction",
    "steady_state_error"];
  for (const run of fixtures.runs) {
    const design = fixtures.designs[run.design], controller = modelPredictive(design);
    const js = simulateSampled(run.plant, controller.law, stepReference(run.distance), run.t_final,
      design.sample_time, {disturbance: run.disturbance});
    const label = `${run.design} on ${run.plant.name}${run.disturbance ? `, d = ${run.disturbance} N` : ""}`;
    assert.equal(js.t.length, run.t.length, label);
    run.u.forEach((u, k) => assert.ok(near(js.u[k], u, 0, 1e-4 * run.plant.thrust_max),
      `${label}: u[${k}] = ${js.u[k]} vs ${u}`));
    run.z.forEach((z, k) => assert.ok(near(js.z[k], z, 0, 1e-7), `${label}: z[${k}]`));
    const metrics = stepMetrics(js, run.plant, run.band, run.hold);
    for (const name of names) {
      const expected = run.metrics[name];
      if (expected === null) { assert.equal(metrics[name], null, `${label}: ${name}`); continue; }
      assert.ok(near(metrics[name], expected, 1e-6, 1e-7), `${label}: ${name} ${metrics[name]} vs ${expected}`);
    }
  }
});
