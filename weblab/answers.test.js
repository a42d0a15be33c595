// Node tests of answers.js (no DOM): hashes against Python's hashlib, the number, unit and bucket rules, every kind
// of part, mistakes, the design check on the lab's engine against rovlib, and the student spec's equal verdicts.
import {test} from "node:test";
import assert from "node:assert/strict";
import {readFileSync} from "node:fs";
import jsep from "jsep";
import {answerHash, bucket, checkExercise, formatG, parseNumber, useExpressionParser} from "./answers.js";
import {markSolved, progressKey, progressText, resetProgress, solvedIn} from "./progress.js";
import {runLab} from "./engine.js";
import {publicMetrics} from "./readout.js";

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
    ["1E-3 N", 0.001, "N"], ["2 m / s", 2, "m/s"], [4, 4, ""]];
  for (const [text, value, unit] of cases) assert.deepEqual(parseNumber(text), {value, unit}, String(text));
  for (const text of ["", "abc", "s 21", "--1", "e5", Infinity, "x".repeat(501)]) assert.equal(parseNumber(text), null);
});

test("formatG writes numbers as Python's format(x, '.Ng')", () => {
  const cases = [[83.34, 3, "83.3"], [40, 6, "40"], [0.142857, 3, "0.143"], [1234.5, 3, "1.23e+03"], [1e-5, 6, "1e-05"],
    [116.67, 3, "117"], [0, 6, "0"], [NaN, 3, "nan"], [-2.5e-7, 3, "-2.5e-07"], [123456789, 6, "1.23457e+08"]];
  for (const [x, digits, text] of cases) assert.equal(formatG(x, digits), text, `${x}`);
});

// The parser's own error words (sympy's TokenError, jsep's message) differ; the verdict and the message's start agree.
const parseError = /^could not read the expression: (?!only numbers|type an expression)/;

for (const [edition, s] of [["full", spec], ["student", student]]) {
  test(`every case gives rovlib.exercises.check's verdict and feedback (${edition} spec)`, async () => {
    for (const c of fixtures.cases) {
      const v = await check(c.label, c.values, s);
      const what = `${c.label} ${JSON.stringify(c.values)}`;
      assert.equal(v.correct, c.correct, `${what}: ${v.feedback}`);
      assert.deepEqual(v.parts.map(p => p.correct), c.parts.map(p => p.correct), what);
      v.parts.forEach((p, i) => {
        const expected = c.parts[i].feedback;
        if (parseError.test(expected)) assert.match(p.feedback, /^could not read the expression: /, what);
        else assert.equal(p.feedback, expected, what);
      });
      if (!parseError.test(c.feedback)) assert.equal(v.feedback, c.feedback, what);
    }
  });
}

test("values that name no part, or too few answers, are an error, as in Python", async () => {
  await assert.rejects(check("ex-00-speeds", {down: "1", sideways: "2"}), /values names sideways/);
  await assert.rejects(check("ex-00-speeds", ["1", "2"]), /values must be an object/);
});

test("a design part is checked by the lab's engine: its verdict is rovlib's on the same setting", async () => {
  for (const point of fixtures.design) {
    const v = await check("ex-00-lab", {lam: point.lam});
    assert.equal(v.correct, point.meets, `lam = ${point.lam}: ${v.feedback}`);
  }
  assert.equal((await check("ex-00-lab", spec.exercises.at(-1).parts[0].key)).correct, true);
});

test("the student spec holds no key", () => {
  assert.doesNotMatch(JSON.stringify(student), /"key"/);
  for (const e of student.exercises) for (const p of e.parts) for (const m of p.mistakes || []) assert.ok(!("value" in m));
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
