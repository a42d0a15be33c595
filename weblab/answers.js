// The checking side of the book's answer boxes, with no DOM: the rules of rovlib.exercises in JavaScript.
//
// A chapter publishes its answers' spec (rovlib.exercises.Answers.publish; book/_ext/answers.py embeds it in the
// page). Every check works from the spec's hashes only, so the full edition (keys in clear) and the student edition
// (no keys) give the same verdict. A text is hashed as PBKDF2-HMAC-SHA256(password = the text, salt =
// "rovlib-answers|label|part" [+ "|i" for an expression's point i], spec.iterations, 16 bytes), in hex (WebCrypto:
// the page and Node 20 alike).
//
// checkExercise(spec, label, values, env) resolves to {correct, parts: [{name, correct, feedback}], feedback}:
// numbers and expressions as typed strings, a choice's id (or ids), a design's setting {control: value}. A design
// is run by the lab's own engine, which env brings ({config, runLab, metricsOf}: engine.js, page.js).
// Expressions are parsed by jsep (pinned in package.json; useExpressionParser) and evaluated here on a whitelist.

export const ANSWERS_MIME = "application/vnd.rovlib.answers+json";

const encoder = new TextEncoder();
const hashCache = new Map();

/** hex(PBKDF2-HMAC-SHA256(text, "rovlib-answers|label|part" + suffix, iterations, 16 bytes)). */
export function answerHash(label, part, text, iterations, suffix = "") {
  const salt = `rovlib-answers|${label}|${part}${suffix}`;
  const key = `${iterations}\u0000${salt}\u0000${text}`;
  if (!hashCache.has(key)) {
    const subtle = globalThis.crypto.subtle;
    hashCache.set(key, subtle.importKey("raw", encoder.encode(text), "PBKDF2", false, ["deriveBits"])
      .then(material => subtle.deriveBits({name: "PBKDF2", hash: "SHA-256", salt: encoder.encode(salt), iterations},
        material, 128))
      .then(bits => [...new Uint8Array(bits)].map(b => b.toString(16).padStart(2, "0")).join("")));
  }
  return hashCache.get(key);
}

/** The bucket of x for the step q (a float): floor(x / q + 0.5) as a decimal integer ("0", never "-0"), or null
 *  when it is not finite. */
export function bucket(x, q) {
  const b = Math.floor(x / Number(q) + 0.5);
  if (!Number.isFinite(b)) return null;
  return BigInt(b).toString();
}

const shift = (b, by) => (BigInt(b) + BigInt(by)).toString();
const MINUS = /[\u2212\u2013]/g;
const NUMBER = /^([+-]?)(\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE]([+-]?\d+))?(.*)$/;
const squash = unit => unit.replace(/\s+/g, "");

/** A reader's number: "21.3", "2.13e1", "-0.5", "+4", "21,3" (decimal comma), a true minus sign, optionally followed
 *  by a unit ("21.3 s"). Returns {value, unit} (unit "" when none was typed) or null when the text starts with no
 *  number. */
export function parseNumber(text) {
  const m = String(text).trim().replace(MINUS, "-").match(NUMBER);
  if (!m) return null;
  const value = Number(`${m[1]}${m[2].replace(",", ".")}${m[3] === undefined ? "" : "e" + m[3]}`);
  if (!Number.isFinite(value)) return null;
  return {value, unit: m[4].trim()};
}

function unitName(unit) {
  return unit ? ` ${unit}` : "";
}

async function matches(label, name, b, hashes, iterations, suffix = "") {
  return b !== null && hashes.includes(await answerHash(label, name, b, iterations, suffix));
}

async function mistakeFor(label, part, iterations, test) {
  for (const mistake of part.mistakes || []) if (await test(mistake)) return mistake.feedback;
  return null;
}

/** The verdict on a number part {name, unit, q, hashes, units, mistakes}: {correct, feedback}. */
export async function checkNumber(label, part, text, iterations) {
  const read = parseNumber(text);
  const asked = part.unit || "";
  if (read === null) {
    const example = `21.3${unitName(asked)}`;
    return {correct: false, feedback: String(text).trim() === "" ? `Type a number${asked ? ` in ${asked}` : ""}.`
      : `Not right: no number read in \u201c${String(text).trim()}\u201d; type a number such as ${example} ` +
        "(a decimal comma works too)."};
  }
  let x = read.value;
  if (read.unit && squash(read.unit) !== squash(asked)) {
    const other = (part.units || []).find(u => squash(u.unit) === squash(read.unit));
    if (!other) {
      const known = [asked, ...(part.units || []).map(u => u.unit)].filter(Boolean);
      return {correct: false, feedback: `Unknown unit \u201c${read.unit}\u201d: ` +
        (known.length ? `give the value in ${known.join(" or ")}.` : "this answer has no unit; type the number alone.")};
    }
    x = read.value / other.per;
  }
  const b = bucket(x, part.q);
  if (b === null) return {correct: false, feedback: "Not right: that number is too large to check."};
  if (await matches(label, part.name, b, part.hashes, iterations)) return {correct: true, feedback: "Right."};
  const mistake = await mistakeFor(label, part, iterations,
    m => matches(label, part.name, b, m.hashes, iterations));
  if (mistake) return {correct: false, feedback: mistake};
  if (!read.unit) {
    for (const other of part.units || []) {
      if (await matches(label, part.name, bucket(read.value / other.per, part.q), part.hashes, iterations)) {
        return {correct: false, feedback: `Right in ${other.unit}: the exercise asks for ${asked}.`};
      }
    }
  }
  return {correct: false, feedback: `Not right: ${read.value}${unitName(read.unit || asked)} is not the answer.`};
}

// --- expressions ------------------------------------------------------------------------------------------------

const FUNCTIONS = {
  sqrt: Math.sqrt, exp: Math.exp, log: Math.log, ln: Math.log, abs: Math.abs, sign: Math.sign,
  sin: Math.sin, cos: Math.cos, tan: Math.tan, sinh: Math.sinh, cosh: Math.cosh, tanh: Math.tanh,
  asinh: Math.asinh, acosh: Math.acosh, atanh: Math.atanh, artanh: Math.atanh, arsinh: Math.asinh,
  asin: Math.asin, acos: Math.acos, atan: Math.atan,
};
const CONSTANTS = {pi: Math.PI, e: Math.E};
const GROUP = "RovGroup";
let jsepParser = null;

/** Give the module its expression parser: jsep (the pinned npm package), with ^ read as power (right-associative,
 *  as **) and parentheses kept in the tree, so that -x^2 reads -(x^2) as in Python while (-x)^2 stays. */
export function useExpressionParser(jsep) {
  if (jsepParser === jsep) return;
  jsep.addBinaryOp("^", jsep.binary_ops["**"], true);
  jsep.hooks.add("gobble-token", function group(env) {
    if (this.code === 40) env.node = {type: GROUP, expression: this.gobbleGroup()};  // "("
  });
  jsepParser = jsep;
}

class FormulaError extends Error {}

function raisePowers(node) {
  // jsep binds a prefix sign tighter than ^: -x^2 -> -(x^2), as in mathematics and Python
  if (!node || typeof node !== "object") return node;
  for (const key of ["left", "right", "argument", "expression"]) if (node[key]) node[key] = raisePowers(node[key]);
  if (node.arguments) node.arguments = node.arguments.map(raisePowers);
  if (node.type === "BinaryExpression" && (node.operator === "^" || node.operator === "**")
      && node.left.type === "UnaryExpression") {
    const inner = raisePowers({...node, left: node.left.argument});
    return {type: "UnaryExpression", operator: node.left.operator, argument: inner, prefix: true};
  }
  return node;
}

/** Parse a reader's formula for an expression part {symbols, aliases}: a function of a point {symbol: value}.
 *  Throws an Error whose message is the reader's feedback (a parse error, an unknown name or function). */
export function parseFormula(text, part) {
  if (!jsepParser) {
    if (globalThis.jsep) useExpressionParser(globalThis.jsep);
    else throw new Error("the expression parser (jsep) did not load");
  }
  const symbols = part.symbols || [], aliases = part.aliases || {};
  const useList = `use ${symbols.join(", ")}`;
  const source = String(text).trim();
  if (!source) throw new FormulaError(`Type a formula in ${symbols.join(", ")}.`);
  let tree;
  try {
    tree = raisePowers(jsepParser(source.replace(MINUS, "-").replace(/\u00b7|\u00d7/g, "*")));
  } catch (err) {
    throw new FormulaError(`Cannot read the formula: ${err.message.replace(/ at character \d+$/, "")}. ` +
      "Write * for a product and ^ or ** for a power.");
  }
  const names = name => {
    const resolved = Object.hasOwn(aliases, name) ? aliases[name] : name;
    if (symbols.includes(resolved)) return point => point[resolved];
    if (Object.hasOwn(CONSTANTS, resolved)) return () => CONSTANTS[resolved];
    throw new FormulaError(`Unknown symbol ${name}: ${useList}.`);
  };
  const build = node => {
    switch (node.type) {
      case GROUP:
        if (!node.expression) throw new FormulaError("Empty parentheses.");
        return build(node.expression);
      case "Literal":
        if (typeof node.value !== "number") throw new FormulaError(`Not a number: ${node.raw}.`);
        return () => node.value;
      case "Identifier": return names(node.name);
      case "UnaryExpression": {
        const f = build(node.argument);
        if (node.operator === "-") return p => -f(p);
        if (node.operator === "+") return f;
        break;
      }
      case "BinaryExpression": {
        const a = build(node.left), b = build(node.right);
        switch (node.operator) {
          case "+": return p => a(p) + b(p);
          case "-": return p => a(p) - b(p);
          case "*": return p => a(p) * b(p);
          case "/": return p => a(p) / b(p);
          case "^": case "**": return p => a(p) ** b(p);
        }
        break;
      }
      case "CallExpression": {
        const name = node.callee.type === "Identifier" ? node.callee.name : null;
        if (!name || !Object.hasOwn(FUNCTIONS, name)) {
          throw new FormulaError(`Unknown function ${name ?? "call"}: use ${Object.keys(FUNCTIONS).join(", ")}.`);
        }
        if (node.arguments.length !== 1) throw new FormulaError(`${name} takes one argument.`);
        const f = FUNCTIONS[name], arg = build(node.arguments[0]);
        return p => f(arg(p));
      }
      case "Compound":
        throw new FormulaError("Cannot read the formula: two terms side by side. Write * for a product.");
    }
    const what = node.operator ? `the operator ${node.operator}` : "this kind of term";
    throw new FormulaError(`Cannot read the formula: ${what} is not allowed; use + - * / ^ and functions.`);
  };
  return build(tree);
}

async function pointsMatch(label, part, values, hashes, iterations) {
  for (let i = 0; i < values.length; i++) {
    const b = bucket(values[i], part.q[i]);
    if (b === null) return false;
    const suffix = `|${i}`;
    const found = await Promise.all([-1, 0, 1].map(k => answerHash(label, part.name, shift(b, k), iterations, suffix)));
    if (!found.includes(hashes[i])) return false;
  }
  return true;
}

/** The verdict on an expression part {name, symbols, aliases, points, q, hashes, mistakes}. */
export async function checkExpression(label, part, text, iterations) {
  let formula;
  try {
    formula = parseFormula(text, part);
  } catch (err) {
    if (!(err instanceof FormulaError)) throw err;
    return {correct: false, feedback: err.message};
  }
  const values = part.points.map(point => formula(point));
  const bad = values.findIndex(v => !Number.isFinite(v));
  if (bad >= 0) {
    const at = Object.entries(part.points[bad]).map(([k, v]) => `${k} = ${v}`).join(", ");
    return {correct: false, feedback: `Not right: the formula has no finite value at ${at}.`};
  }
  if (await pointsMatch(label, part, values, part.hashes, iterations)) return {correct: true, feedback: "Right."};
  const mistake = await mistakeFor(label, part, iterations,
    m => pointsMatch(label, part, values, m.hashes, iterations));
  return {correct: false, feedback: mistake ?? "Not right: the formula differs from the answer."};
}

// --- choices ----------------------------------------------------------------------------------------------------

/** The verdict on a choice part {name, multiple, options, hash, feedback}: value an id or a list of ids. */
export async function checkChoice(label, part, value, iterations) {
  const chosen = (Array.isArray(value) ? value : value === null || value === undefined || value === "" ? [] : [value])
    .map(String);
  const ids = part.options.map(o => o.id);
  const unknown = chosen.find(id => !ids.includes(id));
  if (unknown !== undefined) return {correct: false, feedback: `No option ${unknown}: one of ${ids.join(", ")}.`};
  if (!chosen.length) return {correct: false, feedback: part.multiple ? "Choose one or more options." : "Choose an option."};
  if (!part.multiple && chosen.length > 1) return {correct: false, feedback: "Choose one option."};
  const text = [...new Set(chosen)].sort().join(",");
  if (await answerHash(label, part.name, text, iterations) === part.hash) return {correct: true, feedback: "Right."};
  const said = ids.find(id => chosen.includes(id) && part.feedback && part.feedback[id]);
  return {correct: false, feedback: said ? part.feedback[said] : "Not right."};
}

// --- designs ----------------------------------------------------------------------------------------------------

const OPS = {"<=": (a, b) => a <= b, "<": (a, b) => a < b, ">=": (a, b) => a >= b, ">": (a, b) => a > b,
  "==": (a, b) => a === b};

/** The full setting a design part runs: the lab's defaults, then the part's fixed values, then the reader's values
 *  of the part's controls (numbers, a toggle's boolean or a choice's option, as the lab's parameters are). */
export function designSetting(part, setting, config) {
  const lab = config.labs[part.lab];
  if (!lab) throw new RangeError(`design part ${part.name}: no lab ${part.lab}`);
  const values = Object.fromEntries(lab.parameters.map(p => [p.name, p.default]));
  Object.assign(values, part.fixed);
  for (const p of lab.parameters) {
    if (!part.controls.includes(p.name) || !setting || !Object.hasOwn(setting, p.name)) continue;
    const v = setting[p.name];
    values[p.name] = p.kind === "toggle" ? Boolean(v) : p.kind === "choice" ? String(v) : Number(v);
  }
  return values;
}

function shown(value, limit) {
  // three significant digits, more while the value would look equal to the goal's limit without being it
  if (typeof value !== "number") return String(value);
  if (!Number.isFinite(value)) return String(value);
  let k = value === 0 ? 0 : Math.max(0, 2 - Math.floor(Math.log10(Math.abs(value))));
  while (k < 12 && value !== limit && Number(value.toFixed(k)) === limit) k += 1;
  return value.toFixed(k).replace(/^-/, "\u2212");
}

/** The runs' metrics of a design part's setting: [{metric: value, ...}] (one entry a run of the lab). */
export function designMetrics(part, setting, env) {
  const values = designSetting(part, setting, env.config);
  const result = env.runLab(env.config, part.lab, values);
  const metrics = env.metricsOf(result);
  return metrics.plants ? metrics.plants : [metrics];
}

/** The verdict on a design part {name, lab, fixed, controls, goal}: the reader's setting run by the lab's engine. */
export function checkDesign(label, part, setting, env) {
  const runs = designMetrics(part, setting, env);
  const failing = [];
  for (const clause of part.goal) {
    const which = clause.run === "all" ? runs.map((_, k) => k) : [clause.run ?? 0];
    for (const k of which) {
      const reached = runs[k] ? runs[k][clause.metric] : undefined;
      const ok = typeof reached === "boolean" || typeof reached === "number" ? OPS[clause.op](reached, clause.value)
        : false;
      if (!ok) {
        const unit = clause.unit ? ` ${clause.unit}` : "";
        const run = which.length > 1 || (clause.run ?? 0) !== 0 ? ` (run ${k + 1})` : "";
        failing.push(`${clause.text || `${clause.metric} ${clause.op} ${clause.value}`}${run}: reached ` +
          `${reached === null || reached === undefined ? "nothing (no run)" : shown(reached, clause.value) + unit}`);
      }
    }
  }
  return failing.length ? {correct: false, feedback: `Not yet: ${failing.join("; ")}.`}
    : {correct: true, feedback: "Right: the setting meets every goal."};
}

// --- exercises --------------------------------------------------------------------------------------------------

/** The exercise of `spec` labelled `label`, or undefined. */
export function exerciseOf(spec, label) {
  return spec.exercises.find(e => e.label === label);
}

const plain = x => x !== null && typeof x === "object" && !Array.isArray(x);

/** The values by part name: for a one-part exercise the single value (or {name: value}), else an object by part
 *  name or a list in the parts' order. */
export function valuesByPart(exercise, values) {
  const parts = exercise.parts;
  if (parts.length === 1) {
    const [{name, kind}] = parts;
    const keyed = plain(values) && Object.keys(values).length === 1 && Object.hasOwn(values, name)
      && (kind !== "design" || plain(values[name]));
    return {[name]: keyed ? values[name] : values};
  }
  if (Array.isArray(values)) return Object.fromEntries(parts.map((p, i) => [p.name, values[i]]));
  return plain(values) ? values : {};
}

/** Check the exercise `label` of `spec` on the reader's values: {correct, parts: [{name, correct, feedback}],
 *  feedback}. env: {config, runLab, metricsOf} for design parts. */
export async function checkExercise(spec, label, values, env = {}) {
  const exercise = exerciseOf(spec, label);
  if (!exercise) throw new RangeError(`no exercise ${label} in the spec of ${spec.chapter}`);
  const byName = valuesByPart(exercise, values);
  const n = spec.iterations;
  const parts = [];
  for (const part of exercise.parts) {
    const value = byName[part.name];
    let verdict;
    if (part.kind === "number") verdict = await checkNumber(label, part, value ?? "", n);
    else if (part.kind === "expression") verdict = await checkExpression(label, part, value ?? "", n);
    else if (part.kind === "choice") verdict = await checkChoice(label, part, value, n);
    else if (part.kind === "design") verdict = checkDesign(label, part, value || {}, env);
    else throw new RangeError(`part ${part.name}: unknown kind ${part.kind}`);
    parts.push({name: part.name, ...verdict});
  }
  const right = parts.filter(p => p.correct).length;
  const correct = right === parts.length;
  const feedback = parts.length === 1 ? parts[0].feedback
    : correct ? `All ${parts.length} parts right.` : `${right} of ${parts.length} parts right.`;
  return {correct, parts, feedback};
}

// --- progress (localStorage; nothing leaves the machine) ----------------------------------------------------------

/** The storage key of a chapter's progress in one edition. */
export const progressKey = (edition, chapter) => `rov-answers:${edition}:${chapter}`;

/** The labels solved in a chapter (a Set), from `storage` (localStorage or any {getItem, setItem, removeItem}). */
export function solvedIn(storage, edition, chapter) {
  try {
    const saved = JSON.parse(storage.getItem(progressKey(edition, chapter)) || "[]");
    return new Set(Array.isArray(saved) ? saved.filter(x => typeof x === "string") : []);
  } catch {
    return new Set();
  }
}

/** Record `label` solved in a chapter. */
export function markSolved(storage, edition, chapter, label) {
  const solved = solvedIn(storage, edition, chapter);
  solved.add(label);
  try {
    storage.setItem(progressKey(edition, chapter), JSON.stringify([...solved].sort()));
  } catch {
    // storage full or refused (a private window): the page still checks, it only forgets
  }
}

/** Forget a chapter's progress. */
export function resetProgress(storage, edition, chapter) {
  try {
    storage.removeItem(progressKey(edition, chapter));
  } catch {
    // refused storage holds nothing to clear
  }
}

/** "3 of 4 solved" for the labels of a chapter. */
export function progressText(solved, labels) {
  const n = labels.filter(l => solved.has(l)).length;
  return `${n} of ${labels.length} solved`;
}
