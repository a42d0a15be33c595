// Node tests of page.js's pure parts (no DOM): slider positions and the round axis limits.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {fromPosition, niceUp, toPosition} from "./page.js";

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
