// Node tests of the readout's verdict words (page.js's brokenClause): the words of weblab/verdict-cases.json, written
// by hand and shared with rovlib's readout (tests/test_labs_readout_verdicts.py), and the digits rule at random.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import {shownNumber} from "./format.js";
import {brokenClause, halfDigit} from "./readout.js";

const table = JSON.parse(readFileSync(new URL("./verdict-cases.json", import.meta.url), "utf8"));
const metricOf = {"overshoot": "overshoot_pct", "speed": "peak_speed", "saturation": "saturated_fraction",
  "steady-state error": "steady_state_error", "settling": "settling_time"};

test("each broken clause reads as the hand-written words, with no exponent and no digit beyond the readout's", () => {
  for (const c of table.cases) {
    const metrics = {[metricOf[c.clause]]: c.value};
    const got = brokenClause(c.clause, metrics, table.specification, table.vehicle);
    assert.equal(got.text, c.text, JSON.stringify(c));
    assert.doesNotMatch(got.text, /\de[\u2212+-]?\d/);
    assert.equal(got.atLimit, c.text.includes("at the limit"));
  }
});

test("near the speed limit at random: the value shown is the value rounded; 'at the limit' iff it rounds to it", () => {
  let seed = 7;
  const random = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const limit = table.vehicle.speed_max;
  for (let i = 0; i < 2000; i++) {
    const value = limit + (random() - 0.2) * 10 ** -(2 + 4 * random());
    if (!(value > limit)) continue;
    const {text, atLimit} = brokenClause("speed", {peak_speed: value}, table.specification, table.vehicle);
    const shown = Number(text.match(/^peak speed (\d\.\d{3}) m\/s/)[1]);
    assert.ok(Math.abs(shown - value) <= 0.0005 + 1e-15, `${value}: ${text}`);
    assert.equal(atLimit, shown === limit, `${value}: ${text}`);
    if (atLimit) assert.ok(value - limit < Number(halfDigit(3)) + 1e-15, `${value}`);
    else assert.ok(shown > limit, `${value}: ${text}`);
  }
});

test("shownNumber: a true minus sign, and none on a value that rounds to zero", () => {
  assert.equal(shownNumber(-1.234, 2), "\u22121.23");
  assert.equal(shownNumber(-0.0001, 2), "0.00");
  assert.equal(shownNumber(0.5002, 3), "0.500");
  assert.equal(halfDigit(3), "0.0005");
});
