// Node tests of page.js's pure parts (no DOM): slider positions and the round axis limits.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {fromPosition, toPosition} from "./controls.js";
import {alignRuns, drawnSeries, niceUp, widenLimits} from "./plots.js";
import {announcement} from "./readout.js";

const config = JSON.parse(readFileSync(new URL("./fixtures.json", import.meta.url), "utf8")).config;

test("every slider position maps to its physical value and back (log sliders hold the exponent)", () => {
  for (const lab of Object.values(config.labs)) {
    for (const p of lab.parameters) {
      if (p.kind === "stops") {
        p.options.forEach((stop, i) => {
          assert.equal(toPosition(p, stop), i);
          assert.equal(fromPosition(p, String(i)), stop);
        });
      } else if (p.kind === "log") {
        for (const value of [p.low, p.default, p.high]) {
          assert.ok(Math.abs(fromPosition(p, String(toPosition(p, value))) - value) <= 1e-12 * value);
        }
        assert.equal(toPosition(p, 10), 1);
      } else if (p.kind === "linear") {
        assert.equal(fromPosition(p, String(toPosition(p, p.default))), p.default);
      }
    }
  }
});

test("a value between two stops goes to the nearer one", () => {
  const R = config.labs.lqr.parameters.find(p => p.name === "R");
  const i = R.options.indexOf(0.001);
  assert.equal(toPosition(R, 0.0011), i);
  assert.equal(toPosition(R, 0.0019), i + 1);
});

test("niceUp: the next of 1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten", () => {
  const cases = [[1, 1], [1.01, 1.25], [7.9, 8], [8.01, 10], [0.0123, 0.0125], [23, 25], [1e-3, 1e-3]];
  for (const [value, expected] of cases) assert.ok(Math.abs(niceUp(value) - expected) < 1e-12 * expected, `${value}`);
});

test("widenLimits: the axes drawn never shrink, and widen to hold a run that needs more", () => {
  const shown = {x: [0, 300], z: [-0.4, 10.4], w: [-0.6, 0.6]};
  assert.deepEqual(widenLimits(shown, {x: [0, 150], z: [-0.3, 8.3], w: [-0.6, 0.6]}), shown);  // a shorter run
  assert.deepEqual(widenLimits(shown, {x: [0, 600], z: [-2, 9], w: [-0.5, 0.7]}),
    {x: [0, 600], z: [-2, 10.4], w: [-0.6, 0.7]});
  assert.deepEqual(widenLimits(null, {x: [0, 150]}), {x: [0, 150]});               // a refit: the run's own axes
  const fitted = {x: [0, 1]};
  assert.notEqual(widenLimits(null, fitted).x, fitted.x);                        // a copy, not the caller's array
});

test("alignRuns: a shorter grid that is a prefix pads with undefined; other grids merge on their union", () => {
  const long = [[0, 1, 2, 3], [10, 11, 12, 13]], short = [[0, 1], [5, 6]];
  assert.deepEqual(alignRuns([long, short]), [[0, 1, 2, 3], [10, 11, 12, 13], [5, 6, undefined, undefined]]);
  assert.deepEqual(alignRuns([short, long]), [[0, 1, 2, 3], [5, 6, undefined, undefined], [10, 11, 12, 13]]);
  const merged = alignRuns([[[0, 2, 4], [1, null, 3]], [[0, 1, 4, 5], [7, 8, 9, 10]]]);
  assert.deepEqual(merged, [[0, 1, 2, 4, 5], [1, undefined, null, 3, undefined], [7, 8, undefined, 9, 10]]);
  const one = [[0, 1], [2, 3]];
  assert.equal(alignRuns([one]), one);
});

test("drawnSeries counts the series with a finite value, not the empty or all-null ones", () => {
  assert.equal(drawnSeries([[0, 1], [1, 2], [null, null], [], [undefined, 3], [NaN, NaN]]), 2);
});

test("three designs side by side are announced in one sentence naming each design's broken clauses", () => {
  const metrics = {overshoot_pct: 77.7, settling_time: null, peak_speed: 1.15, peak_thrust: 96, saturated_fraction: 0.04,
    steady_state_error: 0.27};
  const result = {labels: ["PID", "PP", "LQR"], plantMetrics: [metrics, metrics, metrics],
    plantViolations: [[{clause: "overshoot"}, {clause: "speed"}, {clause: "saturation"}, {clause: "steady-state error"}],
      [{clause: "overshoot"}, {clause: "settling"}], []]};
  const line = announcement("comparison", result, config.vehicles.SIRI, config);
  assert.equal(line, "PID fails on overshoot, speed, saturation, error; PP fails on overshoot, settling; " +
    "LQR meets the specification.");
  assert.ok(line.length <= 240);
});
