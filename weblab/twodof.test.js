// Node tests of the 2-DOF lab's engine against rovlib: the minimum-time move (closed form, with and without a
// brake model), the shaped move with margins, runs on the nominal and the mismatched plants, metrics and verdicts.
// Every expected value comes from weblab/fixtures.json (weblab/make_fixtures.py, from rovlib).
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {
  lawCoefficients, minimumTime, mismatchedPlants, moveBreaks, movePoint, outputGrid, runLab, shapedMove, simulateMove,

} from "./engine.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config, lab = config.labs.two_dof, cases = fixtures.two_dof;

const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);
// A run on the edge of a clause may fall either way: its peak speed within 1e-7 of the limit, or its largest
// thrust command within 1e-6 of the thrust limit (a move without thrust margin, followed exactly on the nominal
// plant, asks for the limit itself, and rounding decides which samples exceed it).
const onEdge = (row, k, vehicle) => Math.abs(row.metrics[k].peak_speed - vehicle.speed_max) <= 1e-7 *
  vehicle.speed_max || Math.abs(row.command_excess[k]) <= 1e-6;

test("minimumTime: duration and arcs are rovlib.minimum_time's, bang-bang and bang-cruise-bang, brake model", () => {
  const kinds = new Set();
  for (const c of cases.minimum_time) {
    const vehicle = config.vehicles[c.vehicle];
    const move = c.brake === null ? minimumTime(vehicle, c.distance)
      : shapedMove(vehicle, c.distance, c.thrust_margin, c.speed_margin,
        mismatchedPlants(vehicle, lab.two_dof.mass_factors, lab.two_dof.drag_factors));
    kinds.add(`${c.brake}:${c.kind}`);
    assert.equal(move.kind, c.kind, JSON.stringify(c));
    for (const key of ["duration", "accelerate_time", "cruise_time", "brake_time", "peak_speed"]) {
      assert.ok(near(move[key], c[key], 1e-12, 1e-12), `${key} ${move[key]} vs ${c[key]}: ${JSON.stringify(c)}`);
    }
  }
  assert.deepEqual([...kinds].sort(), ["null:bang-bang", "null:bang-cruise-bang", "robust:bang-bang",
    "robust:bang-cruise-bang"]);
});

test("the move's arcs join: depth and speed continuous, at rest at both ends, the distance covered", () => {
  for (const c of cases.minimum_time) {
    const vehicle = config.vehicles[c.vehicle];
    const move = minimumTime(vehicle, c.distance);
    const joins = [[move.accelerate_time, 1, move.cruise_time > 0 ? 2 : 3]];
    if (move.cruise_time > 0) joins.push([move.accelerate_time + move.cruise_time, 2, 3]);
    for (const [t, before, after] of joins) {
      const left = movePoint(move, t, before), right = movePoint(move, t, after);
      assert.ok(Math.abs(left[0] - right[0]) <= 1e-9 * c.distance && Math.abs(left[1] - right[1]) <= 1e-9,
        `${JSON.stringify(c)}: arcs ${before}, ${after} at ${t}: ${left} vs ${right}`);
    }
    const end = movePoint(move, move.duration, 3);
    assert.ok(Math.abs(end[0] - c.distance) <= 1e-9 * c.distance && Math.abs(end[1]) <= 1e-9, JSON.stringify(c));
  }
  assert.throws(() => minimumTime(config.vehicles.SIRI, 0), RangeError);
  assert.throws(() => shapedMove(config.vehicles.SIRI, 8, 1, 0), /thrust_margin/);
  assert.throws(() => shapedMove(config.vehicles.SIRI, 8, 0, -0.1), /speed_margin/);
});

test("the output grid is rovlib's, with the move's breaks and a final sample at t_final", () => {
  for (const c of cases.traces) {
    const values = c.values, vehicle = config.vehicles[values.vehicle];
    const plants = mismatchedPlants(vehicle, lab.two_dof.mass_factors, lab.two_dof.drag_factors);
    const move = shapedMove(vehicle, values.step, values.thrust_margin, values.speed_margin,
      values.robust ? plants : [vehicle]);
    const grid = outputGrid(c.t_final, lab.two_dof.dt, moveBreaks(move));
    assert.equal(grid.length, c.t[0].length);
    grid.forEach((t, i) => assert.ok(Math.abs(t - c.t[0][i]) <= 1e-9, `${i}`));
  }
});

test("2-DOF runs follow rovlib's LSODA traces on both plants to 1e-6 m", () => {
  for (const c of cases.traces) {
    const values = c.values, vehicle = config.vehicles[values.vehicle];
    const plants = mismatchedPlants(vehicle, lab.two_dof.mass_factors, lab.two_dof.drag_factors);
    const plant = plants[lab.parameters.find(p => p.name === "mismatch").options.indexOf(values.mismatch)];
    const move = shapedMove(vehicle, values.step, values.thrust_margin, values.speed_margin,
      values.robust ? plants : [vehicle]);
    const law = lawCoefficients(vehicle, values.lam,
      {kp: 0, kd: 0, ki: lab.two_dof.integral_ratio * vehicle.mass * values.lam ** 3});
    [vehicle, plant].forEach((p, k) => {
      const run = simulateMove(p, law, move, c.t_final, lab.two_dof.dt, config.solver);
      let dz = 0, dw = 0, dr = 0;
      for (let i = 0; i < run.t.length; i++) {
        dz = Math.max(dz, Math.abs(run.z[i] - c.z[k][i]));
        dw = Math.max(dw, Math.abs(run.w[i] - c.w[k][i]));
        dr = Math.max(dr, Math.abs(run.r[i] - c.r[k][i]));
      }
      assert.ok(dz <= 1e-6 && dw <= 1e-6 && dr <= 1e-9, `${p.name}: |dz| ${dz}, |dw| ${dw}, |dr| ${dr}`);
    });
  }
});

test("the 2-DOF lab matches rovlib at every fixture point: move, law, run length, metrics, verdicts", () => {
  const failures = [];
  assert.ok(cases.points.length >= 20);
  assert.ok(cases.points.filter(r => !r.command_excess.some(x => Math.abs(x) <= 1e-6)).length >= 20);
  assert.ok(cases.points.some(r => r.violations[1].length) && cases.points.some(r => !r.violations[1].length));
  for (const row of cases.points) {
    const result = runLab(config, "two_dof", row.values);
    const where = JSON.stringify(row.values);
    if (!result.responses.length) { failures.push(`${where}: ${result.message}`); continue; }
    for (const key of ["duration", "accelerate_time", "cruise_time", "brake_time", "peak_speed"]) {
      if (!near(result.move[key], row.move[key], 1e-12, 1e-12)) failures.push(`${where}: move.${key}`);
    }
    if (!near(result.minimumTime, row.minimum_time, 1e-12)) failures.push(`${where}: T_min`);
    if (!near(result.tFinal, row.t_final, 1e-12)) failures.push(`${where}: t_final`);
    for (const [name, value] of Object.entries(row.law)) {
      if (!near(result.law[name], value, 1e-12, 1e-12)) failures.push(`${where}: law.${name}`);
    }
    result.plantMetrics.forEach((m, k) => {
      const py = row.metrics[k], plant = result.plants[k];
      if ((m.settling_time === null) !== (py.settling_time === null)) failures.push(`${where}: settled? plant ${k}`);
      // the band crossing of two integrators at rtol 1e-10: the depth agrees to 1e-8 m, the time to 1e-4 s
      else if (py.settling_time !== null && Math.abs(m.settling_time - py.settling_time) > 1e-4) {
        failures.push(`${where}: settling ${m.settling_time} vs ${py.settling_time}, plant ${k}`);
      }
      if (Math.abs(m.overshoot_pct - py.overshoot_pct) > 1e-5) failures.push(`${where}: overshoot, plant ${k}`);
      if (!near(m.peak_speed, py.peak_speed, 1e-7)) failures.push(`${where}: peak speed, plant ${k}`);
      if (!near(m.peak_thrust, py.peak_thrust, 1e-6)) failures.push(`${where}: peak thrust, plant ${k}`);
      if (Math.abs(m.saturated_fraction - py.saturated_fraction) > 2e-3 && !onEdge(row, k, plant)) {
        failures.push(`${where}: saturated, ${k}`);
      }
      if (Math.abs(m.steady_state_error - py.steady_state_error) > 1e-7) failures.push(`${where}: error, ${k}`);
      const kinds = result.plantViolations[k].map(v => v.clause), expected = row.violations[k].map(v => v.clause);
      if (kinds.join() !== expected.join() && !onEdge(row, k, plant)) {
        failures.push(`${where}: violations ${kinds} vs ${expected}, plant ${k}`);
      }
    });
    const meets = row.violations.every(v => v.length === 0);
    if (result.meets !== meets && !result.plants.some((plant, k) => onEdge(row, k, plant))) {
      failures.push(`${where}: meets ${result.meets} vs ${meets}`);
    }
  }
  assert.deepEqual(failures, []);
});

test("an infeasible 2-DOF setting gives a message, not numbers", () => {
  const values = {...Object.fromEntries(lab.parameters.map(p => [p.name, p.default]))};
  for (const bad of [{thrust_margin: 1}, {speed_margin: -0.5}, {lam: 0}, {step: 0}, {mismatch: "m x2, c x1"}]) {
    const result = runLab(config, "two_dof", {...values, ...bad});
    assert.equal(result.metrics, null, JSON.stringify(bad));
    assert.match(result.message, /^Infeasible setting: /);
    assert.equal(result.meets, false);
  }
});
