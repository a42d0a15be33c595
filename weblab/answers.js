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
const NUMBER = /^\s*([+\-\u2212]?(?:\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE][+\-\u2212]?\d+)?)\s*(.*?)\s*$/s;
const MAX_TEXT = 500;

/** The feedback texts (rovlib.exercises.MESSAGES; a spec carries its own, which win). */
export const MESSAGES = {
  right: "right", wrong: "not right",
  unread: "could not read a number: type it as 21.3, 2.13e1 or 21.3 {unit}",
  unknown_unit: "unknown unit {given}: give the number in {unit}",
  other_unit: "right in {form}: the exercise asks for {unit}",
  fraction: "right as a fraction: the exercise asks for %",
  no_choice: "choose an option",
  expression: "could not read the expression: {error}",
  symbol: "unknown name {name}: use {names}",
  not_finite: "the expression is not finite at some values of its symbols",
  design: "does not meet the goal: {clauses}",
  infeasible: "the lab cannot run this setting: {error}",
  missing: "no answer given for {name}",
};

/** A message of `messages` with its {fields} filled in. */
export function say(messages, name, fields = {}) {
  return (messages[name] ?? MESSAGES[name]).replace(/\{(\w+)\}/g, (whole, key) => (key in fields ? fields[key] : whole));
}

/** x as Python's format(x, f".{digits}g"): "40", "0.143", "1.23e+03", "nan". */
export function formatG(x, digits = 6) {
  if (Number.isNaN(x)) return "nan";
  if (!Number.isFinite(x)) return x > 0 ? "inf" : "-inf";
  if (x === 0) return Object.is(x, -0) ? "-0" : "0";
  const [mantissa, exp] = x.toExponential(digits - 1).split("e");
  const e = Number(exp);
  const strip = t => (t.includes(".") ? t.replace(/\.?0+$/, "") : t);
  if (e >= -4 && e < digits) return strip(x.toFixed(Math.max(0, digits - 1 - e)));
  return `${strip(mantissa)}e${e < 0 ? "-" : "+"}${String(Math.abs(e)).padStart(2, "0")}`;
}

/** A reader's number, as rovlib.exercises.read_number: "21.3", "2.13e1", "-0.5", "+4", "21,3" (a decimal comma),
 *  a true minus sign, optionally followed by a unit ("21.3 s"; its spaces dropped). Returns {value, unit} (unit ""
 *  when none was typed) or null when no number can be read. */
export function parseNumber(text) {
  if (typeof text === "number") return Number.isFinite(text) ? {value: text, unit: ""} : null;
  if (typeof text !== "string" || text.length > MAX_TEXT) return null;
  const m = text.match(NUMBER);
  if (!m) return null;
  const value = Number(m[1].replace(/\u2212/g, "-").replace(",", "."));
  if (!Number.isFinite(value)) return null;
  return {value, unit: m[2].replace(/ /g, "")};
}

async function matches(label, name, b, hashes, iterations, suffix = "") {
  return b !== null && hashes.includes(await answerHash(label, name, b, iterations, suffix));
}

/** The verdict on a number part {name, unit, q, hashes, units, mistakes}: {correct, feedback}. */
export async function checkNumber(label, part, text, iterations, messages = MESSAGES) {
  const read = parseNumber(text);
  const unit = part.unit || "";
  if (read === null) return {correct: false, feedback: say(messages, "unread", {unit}).trim()};
  let x = read.value;
  const forms = part.units || [];
  if (read.unit && read.unit !== unit) {
    const form = forms.find(u => u.unit === read.unit);
    if (!form) return {correct: false, feedback: say(messages, "unknown_unit", {given: read.unit, unit: unit || "no unit"})};
    x /= form.per;
  }
  const b = bucket(x, part.q);
  if (await matches(label, part.name, b, part.hashes, iterations)) return {correct: true, feedback: say(messages, "right")};
  for (const mistake of part.mistakes || []) {
    // a mistake is recognised at its own step (three significant digits, or the key's precision if coarser)
    const near = mistake.q === undefined ? b : bucket(x, mistake.q);
    if (await matches(label, part.name, near, mistake.hashes, iterations)) return {correct: false, feedback: mistake.feedback};
  }
  if (!read.unit) {
    for (const form of forms) {
      if (await matches(label, part.name, bucket(x / form.per, part.q), part.hashes, iterations)) {
        const key = form.unit === "fraction" ? "fraction" : "other_unit";
        return {correct: false, feedback: say(messages, key, {form: form.unit, unit})};
      }
    }
  }
  return {correct: false, feedback: say(messages, "wrong")};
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

const BANNED = /__|[\[\]{};:'"`\\@=<>!&|~]|\blambda\b/;
const escape = text => text.replace(/[.*+?^${}()|[\]\\]/g, "\\$&");

/** Parse a reader's formula for an expression part {symbols, aliases}, as rovlib.exercises.parse_expression: the
 *  aliases replaced, a true minus, a middle dot or a times sign read as - and *, then jsep. Returns a function of a
 *  point {symbol: value}; throws a FormulaError whose message is the reader's feedback. */
export function parseFormula(text, part, messages = MESSAGES) {
  if (!jsepParser) {
    if (globalThis.jsep) useExpressionParser(globalThis.jsep);
    else throw new Error("the expression parser (jsep) did not load");
  }
  const unread = error => new FormulaError(say(messages, "expression", {error}));
  if (typeof text !== "string" || !text.trim() || text.length > MAX_TEXT) throw unread("type an expression");
  const symbols = part.symbols || [], aliases = part.aliases || {};
  let source = text;
  for (const other of Object.keys(aliases).sort((x, y) => y.length - x.length)) {
    const pattern = /^[A-Za-z_][A-Za-z0-9_]*$/.test(other) ? new RegExp(`\\b${escape(other)}\\b`, "g")
      : new RegExp(escape(other), "g");
    source = source.replace(pattern, ` ${aliases[other]} `);
  }
  source = source.replace(/\u2212/g, "-").replace(/\u00b7|\u00d7/g, "*");
  if (BANNED.test(source)) throw unread("only numbers, names, + - * / ^ and ( ) are allowed");
  let tree;
  try {
    tree = raisePowers(jsepParser(source));
  } catch (err) {
    throw unread(`${err.message.replace(/ at character \d+$/, "")}; write * for a product`);
  }
  const unknown = new Set(), calls = [];
  const build = node => {
    switch (node.type) {
      case GROUP:
        if (!node.expression) throw unread("empty parentheses");
        return build(node.expression);
      case "Literal":
        if (typeof node.value !== "number") throw unread(`${node.raw} is not a number`);
        return () => node.value;
      case "Identifier":
        if (symbols.includes(node.name)) return point => point[node.name];
        if (Object.hasOwn(CONSTANTS, node.name)) return () => CONSTANTS[node.name];
        unknown.add(node.name);
        return () => NaN;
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
        if (!name || symbols.includes(name) || !Object.hasOwn(FUNCTIONS, name)) {
          throw unread(`${name ?? "this"} is not a function; use ${Object.keys(FUNCTIONS).join(", ")}`);
        }
        if (node.arguments.length !== 1) throw unread(`${name} takes one argument`);
        const f = FUNCTIONS[name], arg = build(node.arguments[0]);
        calls.push(name);
        return p => f(arg(p));
      }
      case "Compound":
        throw unread("two terms side by side; write * for a product");
    }
    throw unread(node.operator ? `the operator ${node.operator} is not allowed` : "only numbers, names, + - * / ^ " +
      "and ( ) are allowed");
  };
  const formula = build(tree);
  if (unknown.size) {
    throw new FormulaError(say(messages, "symbol", {name: [...unknown].sort()[0], names: symbols.join(", ")}));
  }
  return formula;
}

async function pointsMatch(label, part, values, hashes, iterations) {
  for (let i = 0; i < values.length; i++) {
    const b = bucket(values[i], part.q[i]);
    if (b === null) return false;
    const suffix = `|${i}`;
    const found = await Promise.all([0, -1, 1].map(k => answerHash(label, part.name, shift(b, k), iterations, suffix)));
    if (!found.includes(hashes[i])) return false;
  }
  return true;
}

/** The verdict on an expression part {name, symbols, aliases, points, q, hashes, mistakes}. */
export async function checkExpression(label, part, text, iterations, messages = MESSAGES) {
  let formula;
  try {
    formula = parseFormula(text, part, messages);
  } catch (err) {
    if (!(err instanceof FormulaError)) throw err;
    return {correct: false, feedback: err.message};
  }
  const values = part.points.map(point => formula(point));
  if (!values.every(Number.isFinite)) return {correct: false, feedback: say(messages, "not_finite")};
  if (await pointsMatch(label, part, values, part.hashes, iterations)) {
    return {correct: true, feedback: say(messages, "right")};
  }
  for (const mistake of part.mistakes || []) {
    if (await pointsMatch(label, part, values, mistake.hashes, iterations)) return {correct: false, feedback: mistake.feedback};
  }
  return {correct: false, feedback: say(messages, "wrong")};
}

// --- choices ----------------------------------------------------------------------------------------------------

/** The verdict on a choice part {name, multiple, options, hash, feedback}: value an id or a list of ids. */
export async function checkChoice(label, part, value, iterations, messages = MESSAGES) {
  const chosen = typeof value === "string" ? [value] : Array.isArray(value) ? value.slice() : [];
  const ids = part.options.map(o => o.id);
  const said = part.feedback || {};
  if (!chosen.length || chosen.some(c => !ids.includes(c)) || (!part.multiple && chosen.length !== 1)) {
    return {correct: false, feedback: say(messages, "no_choice")};
  }
  if (await answerHash(label, part.name, [...chosen].sort().join(","), iterations) === part.hash) {
    return {correct: true, feedback: chosen.length === 1 ? said[chosen[0]] ?? say(messages, "right") : say(messages, "right")};
  }
  const first = chosen.find(c => Object.hasOwn(said, c));
  return {correct: false, feedback: first !== undefined ? said[first] : say(messages, "wrong")};
}

// --- designs ----------------------------------------------------------------------------------------------------

const OPS = {"<=": (a, b) => a <= b, "<": (a, b) => a < b, ">=": (a, b) => a >= b, ">": (a, b) => a > b,
  "==": (a, b) => a === b};

/** The full setting a design part runs, as rovlib.exercises.design_metrics: the lab's defaults for the fixed
 *  vehicle (the part's `defaults`, which the book adds from rovlib, else the configuration's), the part's fixed
 *  values, then the reader's values of its controls. Throws a RangeError naming a value that is not a control. */
export function designSetting(part, setting, config) {
  const lab = config.labs[part.lab];
  if (!lab) throw new RangeError(`design part ${part.name}: no lab ${part.lab}`);
  const unknown = Object.keys(setting).filter(n => !part.controls.includes(n)).sort();
  if (unknown.length) {
    throw new RangeError(`setting names '${unknown[0]}', which is not one of the controls ` +
      `[${part.controls.map(c => `'${c}'`).join(", ")}]`);
  }
  const values = Object.fromEntries(lab.parameters.map(p => [p.name, p.default]));
  Object.assign(values, part.defaults || {}, part.fixed);
  for (const p of lab.parameters) {
    if (!Object.hasOwn(setting, p.name)) continue;
    const v = setting[p.name];
    values[p.name] = p.kind === "toggle" ? Boolean(v) : p.kind === "choice" ? String(v) : Number(v);
  }
  return values;
}

/** The runs' metrics of a design part at a setting: [{overshoot_pct, settling_time, ..., meets}] (one a run of the
 *  lab), or throws a RangeError (a setting the lab cannot run). env: {config, runLab, metricsOf}. */
export function designMetrics(part, setting, env) {
  const result = env.runLab(env.config, part.lab, designSetting(part, setting, env.config));
  if (!result.response) throw new RangeError(result.message);
  const metrics = env.metricsOf(result);
  return metrics.plants ? metrics.plants : [metrics];
}

/** x as Python's f"{x:.{decimals}f}" ("nan", "inf" for those). */
function fixedText(x, decimals) {
  if (Number.isNaN(x)) return "nan";
  if (!Number.isFinite(x)) return x > 0 ? "inf" : "-inf";
  return x.toFixed(decimals);
}

/** A goal clause in words, as rovlib.exercises writes it: "settling time <= 60 s", and with the value a run
 *  reached, with one digit more than the goal and more while those would equal it, "settling time <= 60 s
 *  (reached 83.3 s)" ("fails the specification" for `meets`). */
export function goalText(clause, reached = undefined) {
  const unit = clause.unit ? ` ${clause.unit}` : "";
  if (clause.metric === "meets") return reached === undefined ? "meets the specification" : "fails the specification";
  const name = clause.metric.replace("_pct", "").replace(/_/g, " ");
  const goal = formatG(Number(clause.value));
  const text = `${name} ${clause.op} ${goal}${unit}`;
  if (reached === undefined) return text;
  const decimals = goal.includes("e") ? 3 : (goal.split(".")[1] || "").length;
  let shown = fixedText(reached, decimals + 1);
  for (let more = decimals + 2; more < decimals + 7; more++) {
    if (Number(shown) !== Number(goal)) break;
    shown = fixedText(reached, more);
  }
  return `${text} (reached ${shown}${unit})`;
}

/** The verdict on a design part {name, lab, fixed, controls, goal}: the reader's setting run by the lab's engine,
 *  as rovlib.exercises runs the lab. */
export function checkDesign(label, part, setting, env, messages = MESSAGES) {
  if (!plain(setting)) return {correct: false, feedback: say(messages, "missing", {name: part.name})};
  let runs;
  try {
    runs = designMetrics(part, setting, env);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {correct: false, feedback: say(messages, "infeasible", {error: err.message})};
  }
  const failing = [];
  for (const clause of part.goal) {
    const chosen = clause.run === "all" ? runs : [runs[clause.run ?? 0]];
    for (const metrics of chosen) {
      const value = metrics ? metrics[clause.metric] : null;
      const reached = value === null || value === undefined ? NaN : Number(value);
      if (!(Number.isFinite(reached) && OPS[clause.op](reached, Number(clause.value)))) {
        failing.push(goalText(clause, reached));
        break;
      }
    }
  }
  if (failing.length) return {correct: false, feedback: say(messages, "design", {clauses: failing.join("; ")})};
  return {correct: true, feedback: say(messages, "right")};
}

// --- exercises --------------------------------------------------------------------------------------------------

/** The exercise of `spec` labelled `label`, or undefined. */
export function exerciseOf(spec, label) {
  return spec.exercises.find(e => e.label === label);
}

function plain(x) {
  return x !== null && typeof x === "object" && !Array.isArray(x);
}

/** The values by part name, as rovlib.exercises.check reads them: for a one-part exercise the single value (or
 *  {name: value}), else an object by part name or a list in the parts' order. Throws a RangeError otherwise. */
export function valuesByPart(exercise, values) {
  const parts = exercise.parts, names = parts.map(p => p.name);
  const keys = plain(values) ? Object.keys(values) : [];
  const byName = keys.length === 1 && keys[0] === names[0] && (parts[0].kind !== "design" || plain(values[names[0]]));
  let given;
  if (parts.length === 1 && !byName) given = {[names[0]]: values};
  else if (plain(values)) given = {...values};
  else if (Array.isArray(values) && values.length === parts.length) given = Object.fromEntries(names.map((n, i) => [n, values[i]]));
  else throw new RangeError(`values must be an object with the parts ${names.join(", ")} (or a list of ${parts.length} answers)`);
  const unknown = Object.keys(given).filter(n => !names.includes(n)).sort();
  if (unknown.length) throw new RangeError(`values names ${unknown[0]}, not a part of ${exercise.label}: ${names.join(", ")}`);
  return given;
}

/** Check the exercise `label` of `spec` on the reader's values: {correct, parts: [{name, correct, feedback}],
 *  feedback}, the verdict rovlib.exercises.check gives. env: {config, runLab, metricsOf} for design parts. */
export async function checkExercise(spec, label, values, env = {}) {
  const exercise = exerciseOf(spec, label);
  if (!exercise) throw new RangeError(`no exercise ${label} in the spec of ${spec.chapter}`);
  const given = valuesByPart(exercise, values);
  const n = spec.iterations, messages = {...MESSAGES, ...(spec.messages || {})};
  const parts = [];
  for (const part of exercise.parts) {
    const value = given[part.name];
    let verdict;
    if (value === undefined || value === null) verdict = {correct: false, feedback: say(messages, "missing", {name: part.name})};
    else if (part.kind === "number") verdict = await checkNumber(label, part, value, n, messages);
    else if (part.kind === "expression") verdict = await checkExpression(label, part, value, n, messages);
    else if (part.kind === "choice") verdict = await checkChoice(label, part, value, n, messages);
    else if (part.kind === "design") verdict = checkDesign(label, part, value, env, messages);
    else throw new RangeError(`part ${part.name}: unknown kind ${part.kind}`);
    parts.push({name: part.name, ...verdict});
  }
  const right = parts.filter(p => p.correct).length, correct = right === parts.length;
  const feedback = parts.length === 1 ? parts[0].feedback
    : correct ? say(messages, "right") : `${right} of ${parts.length} right`;
  return {correct, parts, feedback};
}
