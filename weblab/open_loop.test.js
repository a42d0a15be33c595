// Node tests of the open-loop lab's engine (weblab/open_loop.js) against rovlib: run length, target, metrics, the
// closed form's terminal speed and t95, the full-thrust speed, whether the speed limit is reachable, and the verdict's
// words. Every expected value comes from weblab/fixtures.json (weblab/make_fixtures.py: rovlib.labs.open_loop,
// rovlib.simulate of rovlib.OpenLoop, rovlib.step_metrics).
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {runLab} from "./engine.js";
import {openLoopVerdict, publicMetrics} from "./readout.js";

const fixtures = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8"));
const config = fixtures.config, rows = fixtures.open_loop.points;
const near = (a, b, rel, abs = 0) => Math.abs(a - b) <= Math.max(rel * Math.abs(b), abs);

test("the fixtures cover every vehicle, both directions, a reachable and an unreachable limit, no net force", () => {
  assert.ok(rows.length >= 24);
  assert.deepEqual([...new Set(rows.map(r => r.values.vehicle))].sort(), ["NEROV", "RRC", "SIRI"]);
  assert.ok(rows.some(r => r.values.thrust_fraction < 0) && rows.some(r => r.values.thrust_fraction > 0));
  assert.ok(rows.some(r => r.limit_reachable) && rows.some(r => !r.limit_reachable));
  assert.ok(rows.some(r => r.metrics === null) && rows.some(r => r.t_final === 480));
  const nerov = rows.find(r => r.values.vehicle === "NEROV" && r.values.thrust_fraction === 0.5);
  assert.equal(nerov.limit_reachable, false);
});

test("the engine's run and closed form agree with rovlib at every point", () => {
  for (const row of rows) {
    const result = runLab(config, "open_loop", row.values);
    const s = result.openLoop, where = JSON.stringify(row.values);
    assert.equal(result.tFinal, row.t_final, where);
    assert.ok(near(result.design.target, row.target, 1e-12, 1e-12), where);
    assert.ok(near(s.closed.terminal_speed, row.terminal_speed, 1e-12), where);
    if (row.t95 === null) assert.ok(Number.isNaN(s.closed.t95), where);
    else assert.ok(near(s.closed.t95, row.t95, 1e-12), where);
    assert.ok(near(s.fullThrustSpeed, row.full_thrust_speed, 1e-12), where);
    assert.equal(s.limitReachable, row.limit_reachable, where);
    if (row.limit_fraction === null) assert.ok(Number.isNaN(s.limitFraction), where);
    else assert.ok(near(s.limitFraction, row.limit_fraction, 1e-12), where);
    const last = result.response.z.length - 1;
    assert.ok(near(result.response.z[last], row.final.z, 1e-7, 1e-9), `${where}: z ${result.response.z[last]}`);
    assert.ok(near(result.response.w[last], row.final.w, 1e-7, 1e-10), `${where}: w ${result.response.w[last]}`);
    assert.ok(result.gap < 1e-7, `${where}: the simulation is ${result.gap} m/s from the closed form`);
    if (row.metrics === null) assert.equal(result.metrics, null, where);
    else assert.ok(near(result.metrics.peak_speed, row.metrics.peak_speed, 5e-3), where);
    assert.equal(openLoopVerdict(s, result.tFinal), row.verdict, where);
  }
});

test("publicMetrics carries the terminal speed, t95 and the reachability the answer boxes read", () => {
  const row = rows.find(r => r.metrics !== null && r.limit_reachable);
  const m = publicMetrics(runLab(config, "open_loop", row.values));
  assert.ok(near(m.terminal_speed, row.terminal_speed, 1e-12) && near(m.peak_speed, row.metrics.peak_speed, 5e-3));
  assert.equal(m.limit_reachable, true);
});

test("an out-of-range setting is a message, not an exception", () => {
  const result = runLab(config, "open_loop", {...rows[0].values, thrust_fraction: 1.5});
  assert.equal(result.response, null);
  assert.match(result.message, /thrust_fraction must be in \[-1, 1\]/);
});

test("a run too short for its t95 says so, in rovlib's words", () => {
  const row = rows.find(r => r.verdict.includes("ends before it settles"));
  assert.ok(row && row.t_final === 480, "the fixtures hold a run that ends before 4 t95");
  const result = runLab(config, "open_loop", row.values);
  assert.equal(openLoopVerdict(result.openLoop, result.tFinal), row.verdict);
});
