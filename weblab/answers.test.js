// Node tests of answers.js (no DOM): hashes against Python's hashlib, the number, unit and bucket rules, every kind
// of part, mistakes, the design check on the lab's engine against rovlib, and the student spec's equal verdicts.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import jsep from "jsep";
import {answerHash, bucket, checkExercise, markSolved, parseNumber, progressKey, progressText, resetProgress,
  solvedIn, useExpressionParser} from "./answers.js";
import {runLab} from "./engine.js";
import {publicMetrics} from "./page.js";

const read = name => JSON.parse(readFileSync(new URL(name, import.meta.url), "utf8"));
const fixtures = read("./answers-fixtures.json");
const config = read("./fixtures.json").config;
const env = {config, runLab, metricsOf: publicMetrics};
const {spec, student} = fixtures;
useExpressionParser(jsep);

const check = (label, values, s = spec) => checkExercise(s, label, values, env);

test("PBKDF2 hashes are hashlib.pbkdf2_hmac's (salt with label, part and a point's index; unicode text)", async () => {
  for (const h of fixtures.hashes) {
    assert.equal(await answerHash(h.label, h.part, h.text, h.iterations, h.suffix), h.hex, JSON.stringify(h));
  }
});

test("buckets: floor(x / q + 0.5) as a decimal integer, never -0, exact for large values", () => {
  assert.equal(bucket(21.3, "0.1"), "213");
  assert.equal(bucket(21.349, "0.1"), "213");
  assert.equal(bucket(21.35, "0.1"), "214");
  assert.equal(bucket(-0.04, "0.1"), "0");
  assert.equal(bucket(-0.0, "1"), "0");
  assert.equal(bucket(-0.06, "0.1"), "-1");
  assert.equal(bucket(1e22, "1"), "10000000000000000000000");
  assert.equal(bucket(Infinity, "1"), null);
  assert.equal(bucket(NaN, "1"), null);
});

test("numbers are read with a sign, exponent, decimal comma or true minus, and a unit after them", () => {
  const cases = [["21.3", 21.3, ""], ["2.13e1", 21.3, ""], ["-0.5", -0.5, ""], ["+4", 4, ""], ["21,3", 21.3, ""],
    ["\u22120.5 m/s", -0.5, "m/s"], ["21300 ms", 21300, "ms"], [" 21.3s ", 21.3, "s"], [".5", 0.5, ""],
    ["1E-3 N", 0.001, "N"]];
  for (const [text, value, unit] of cases) assert.deepEqual(parseNumber(text), {value, unit}, text);
  for (const text of ["", "abc", "s 21", "--1", "e5"]) assert.equal(parseNumber(text), null, text);
});

test("a number part: right within its buckets, in another unit, with a decimal comma; not right outside", async () => {
  for (const text of ["21.3", "21,3", "2.13e1", "21.3 s", "21.25", "21.44", "0.355 min", "21300 ms", "21.3s"]) {
    const v = await check("ex-00-t95", text);
    assert.equal(v.correct, true, `${text}: ${v.feedback}`);
  }
  for (const text of ["21.46", "21.1", "-21.3", "213"]) {
    const v = await check("ex-00-t95", text);
    assert.equal(v.correct, false, text);
    assert.match(v.feedback, /^Not right/, text);
  }
});

test("a number part's feedback: a mistake, the right value in another unit, an unknown unit, no number", async () => {
  assert.equal((await check("ex-00-t95", "2.17")).feedback, "the drag is missing: that is m/(c v), one time constant");
  assert.equal((await check("ex-00-t95", "2,17 s")).feedback,
    "the drag is missing: that is m/(c v), one time constant");
  const ms = await check("ex-00-t95", "21300");
  assert.equal(ms.correct, false);
  assert.equal(ms.feedback, "Right in ms: the exercise asks for s.");
  const hours = await check("ex-00-t95", "21.3 h");
  assert.equal(hours.correct, false);
  assert.match(hours.feedback, /Unknown unit \u201ch\u201d: give the value in s or min or ms/);
  assert.match((await check("ex-00-t95", "twenty")).feedback, /no number read/);
  assert.equal((await check("ex-00-t95", "")).feedback, "Type a number in s.");
});

test("an expression part: equal formulas in any form and names through the aliases are right", async () => {
  const right = ["m/(c*lam)*atanh(0.95)", "m/(c*\u03bb)*artanh(0.95)", "atanh(0.95) * m / c / lambda",
    "m*(c*lam)^-1*atanh(0.95)", "m/(c*lam)*log((1 + 0.95)/(1 - 0.95))/2", "m/(c*lam)*atanh(0.95)*(-1)^2",
    "m/(c*lam)*atanh(0.95)*(2^3^2/2^9)", "m/(c*lam)*atanh(0.95)*(1 + 1e-9)", "exp(ln(m))/(c*lam)*atanh(0.95)"];
  for (const text of right) {
    const v = await check("ex-00-formula", text);
    assert.equal(v.correct, true, `${text}: ${v.feedback}`);
  }
  // -1^2 is -(1^2) as in Python; 2^3^2 is 2^(3^2)
  for (const text of ["m/(c*lam)*atanh(0.95)*-1^2", "m/(c*lam)*atanh(0.95)*2^3^2/2^6", "m/(c*lam)*atanh(0.9)",
    "m/(c*lam)*atanh(0.95)*(1 + 1e-4)"]) {
    const v = await check("ex-00-formula", text);
    assert.equal(v.correct, false, text);
  }
});

test("an expression part's feedback: a mistake, unknown names, parse errors, non-finite values", async () => {
  assert.equal((await check("ex-00-formula", "m/(c*lam)")).feedback, "one time constant: the artanh is missing");
  assert.equal((await check("ex-00-formula", "m/(q*lam)")).feedback, "Unknown symbol q: use m, c, lam.");
  assert.match((await check("ex-00-formula", "foo(m)")).feedback, /^Unknown function foo: use sqrt, exp/);
  assert.match((await check("ex-00-formula", "m/(c*")).feedback, /^Cannot read the formula/);
  assert.match((await check("ex-00-formula", "2 m")).feedback, /two terms side by side/);
  for (const text of ["m == c", "m.x", "'m'", "[m]", "m ? c : lam", "this"]) {
    const v = await check("ex-00-formula", text);
    assert.equal(v.correct, false, text);
    assert.match(v.feedback, /^(Cannot read|Not a number|Unknown)/, `${text}: ${v.feedback}`);
  }
  assert.match((await check("ex-00-formula", "m/(c - c)")).feedback, /no finite value at m = 123.3, c = 45.6/);
  assert.match((await check("ex-00-formula", "sqrt(-m)")).feedback, /no finite value/);
});

test("choice parts: one id or a list for a multiple choice, in any order; an option's feedback", async () => {
  assert.equal((await check("ex-00-pick", ["c", "a"])).correct, true);
  assert.equal((await check("ex-00-pick", ["a"])).correct, false);
  assert.equal((await check("ex-00-pick", ["a", "b", "c"])).feedback,
    "a negative gain puts the pole in the right half plane");
  assert.equal((await check("ex-00-pick", [])).feedback, "Choose one or more options.");
  assert.match((await check("ex-00-pick", ["z"])).feedback, /^No option z/);
});

test("a multi-part exercise: values by name or in the parts' order; each part judged on its own", async () => {
  const byName = await check("ex-00-speeds", {down: "1.234", up: "-0.987 m/s", helps: "a"});
  assert.equal(byName.correct, true);
  assert.equal(byName.feedback, "All 3 parts right.");
  const list = await check("ex-00-speeds", ["1.234", "0.987", "b"]);
  assert.deepEqual(list.parts.map(p => p.correct), [true, false, false]);
  assert.equal(list.parts[2].feedback, "the extra weight pulls down");
  assert.equal(list.feedback, "1 of 3 parts right.");
});

test("a design part is checked by the lab's engine: its verdict is rovlib's on the same setting", async () => {
  for (const point of fixtures.design) {
    const v = await check("ex-00-lab", {lam: point.lam});
    assert.equal(v.correct, point.meets, `lam = ${point.lam}: ${v.feedback}`);
  }
  const slow = await check("ex-00-lab", {lam: 0.07});
  assert.match(slow.feedback, /2 % settling time at most 60 s: reached 83\.3 s/);
  const saturated = await check("ex-00-lab", {setting: {lam: 0.4}});
  assert.match(saturated.feedback, /the thrust never saturates: reached 0\.1/);
  assert.doesNotMatch(saturated.feedback, /settling/);
  // the fixed vehicle and step win over the reader's: RRC, 8 m
  assert.equal((await check("ex-00-lab", {lam: 0.1, vehicle: "SIRI", step: 1})).correct, true);
  assert.equal((await check("ex-00-lab", spec.exercises[4].parts[0].key)).correct, true);
});

test("the student spec holds no key and gives every verdict the full spec gives", async () => {
  const text = JSON.stringify(student);
  assert.doesNotMatch(text, /"key"/);
  for (const e of student.exercises) for (const p of e.parts) for (const m of p.mistakes || []) assert.ok(!("value" in m));
  const cases = [["ex-00-t95", "21.3"], ["ex-00-t95", "2.17"], ["ex-00-t95", "21300"], ["ex-00-formula", "m/(c*lam)"],
    ["ex-00-formula", "m/(c*lam)*atanh(0.95)"], ["ex-00-pick", ["a", "c"]], ["ex-00-speeds", ["1.234", "1", "a"]],
    ["ex-00-lab", {lam: 0.2}]];
  for (const [label, values] of cases) assert.deepEqual(await check(label, values, student), await check(label, values));
});

test("progress: solved labels per edition and chapter, counted, reset", () => {
  const store = new Map();
  const storage = {getItem: k => store.get(k) ?? null, setItem: (k, v) => store.set(k, String(v)),
    removeItem: k => store.delete(k)};
  markSolved(storage, "full", "01-heave-model", "ex-01-t95");
  markSolved(storage, "full", "01-heave-model", "ex-01-t95");
  markSolved(storage, "full", "01-heave-model", "ex-01-heavy");
  assert.deepEqual([...solvedIn(storage, "full", "01-heave-model")], ["ex-01-heavy", "ex-01-t95"]);
  assert.equal(solvedIn(storage, "student", "01-heave-model").size, 0);
  assert.equal(progressText(solvedIn(storage, "full", "01-heave-model"), ["ex-01-t95", "ex-01-depth", "ex-01-heavy"]),
    "2 of 3 solved");
  store.set(progressKey("full", "02"), "{not json");
  assert.equal(solvedIn(storage, "full", "02").size, 0);
  resetProgress(storage, "full", "01-heave-model");
  assert.equal(solvedIn(storage, "full", "01-heave-model").size, 0);
});
