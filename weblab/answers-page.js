// The page side of the answer boxes: under each exercise (div.rov-answer[data-exercise], which book/_ext/answers.py
// puts there with the page's spec in script#rov-answers), one labelled box per part with its unit, radio buttons or
// checkboxes for a choice, a lab setting for a design; a Check button (and Enter), unlimited tries, hints one at a
// time, the verdict in words in a polite live region. Each box gets el.rovAnswer = {parts, check(values) -> Promise
// of the verdict, solved}. Progress is kept in localStorage per edition and chapter (progress.js).

import {checkExercise, exerciseOf, goalText, useExpressionParser} from "./answers.js";
import {markSolved, progressStorage, progressText, resetProgress, showChapterProgress, solvedIn} from "./progress.js";

let boxCount = 0;

/** A verdict as a sentence: "Right.", "Not right.", or "Not right: " and the feedback that says why. */
function inWords(verdict, spec) {
  const messages = spec.messages || {};
  const plain = verdict.correct ? messages.right ?? "right" : messages.wrong ?? "not right";
  if (verdict.feedback === plain) return verdict.correct ? "Right." : "Not right.";
  return `${verdict.correct ? "Right" : "Not right"}: ${verdict.feedback.replace(/\.$/, "")}.`;
}

function element(doc, tag, attributes = {}, ...children) {
  const node = doc.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === "class") node.className = value;
    else if (key === "text") node.textContent = value;
    else node.setAttribute(key, value === true ? "" : value);
  }
  node.append(...children);
  return node;
}

function labEnv(win) {
  const engine = win.ROV_LAB_ENGINE, config = win.ROV_LAB_CONFIG;
  if (!engine || !config) return null;
  if (win.ROV_LAB_NOISE && !config.noise) config.noise = win.ROV_LAB_NOISE;
  return {config, runLab: engine.runLab, metricsOf: engine.publicMetrics};
}

/** The controls of one part: {node, read(), write(value)}. */
function partControls(doc, part, id, win) {
  const unit = part.unit ? element(doc, "span", {class: "rov-answer-unit", text: part.unit}) : null;
  const feedback = element(doc, "p", {class: "rov-answer-feedback", id: `${id}-feedback`});
  if (part.kind === "number" || part.kind === "expression") {
    const input = element(doc, "input", {type: "text", id, name: part.name, "data-part": part.name, autocomplete: "off",
      spellcheck: "false", autocapitalize: "off", "aria-describedby": `${id}-feedback`,
      inputmode: part.kind === "number" ? "text" : undefined,
      placeholder: part.kind === "number" ? "a number" : part.symbols.join(", ")});
    const label = element(doc, "label", {for: id, text: part.prompt || part.name});
    const row = element(doc, "div", {class: "rov-answer-row"}, input, ...(unit ? [unit] : []));
    const node = element(doc, "div", {class: `rov-answer-part rov-answer-${part.kind}`}, label, row, feedback);
    if (part.kind === "expression") {
      node.insertBefore(element(doc, "p", {class: "rov-answer-note", text: `In ${part.symbols.join(", ")}; ` +
        "* for a product, ^ for a power."}), feedback);
    }
    return {node, feedback, focus: input, read: () => input.value, write: v => { input.value = v ?? ""; }};
  }
  if (part.kind === "choice") {
    const type = part.multiple ? "checkbox" : "radio";
    const boxes = [];
    const legend = element(doc, "legend", {text: part.prompt || part.name});
    const fieldset = element(doc, "fieldset", {class: "rov-answer-part rov-answer-choice", "data-part": part.name,
      "aria-describedby": `${id}-feedback`}, legend);
    part.options.forEach((option, i) => {
      const box = element(doc, "input", {type, id: `${id}-${i}`, name: `${id}-${part.name}`, value: option.id});
      boxes.push(box);
      fieldset.append(element(doc, "div", {class: "rov-answer-option"}, box,
        element(doc, "label", {for: `${id}-${i}`, text: option.text})));
    });
    fieldset.append(feedback);
    const read = () => {
      const chosen = boxes.filter(b => b.checked).map(b => b.value);
      return part.multiple ? chosen : chosen[0] ?? "";
    };
    const write = v => {
      const ids = Array.isArray(v) ? v.map(String) : [String(v)];
      for (const b of boxes) b.checked = ids.includes(b.value);
    };
    return {node: fieldset, feedback, focus: boxes[0], read, write};
  }
  if (part.kind === "design") return designControls(doc, part, id, win, feedback);
  throw new RangeError(`part ${part.name}: unknown kind ${part.kind}`);
}

function designControls(doc, part, id, win, feedback) {
  const config = win.ROV_LAB_CONFIG;
  const lab = config && config.labs[part.lab];
  const legend = element(doc, "legend", {text: part.prompt || part.name});
  const fieldset = element(doc, "fieldset", {class: "rov-answer-part rov-answer-design",
    "aria-describedby": `${id}-feedback`}, legend);
  const parameters = lab ? lab.parameters : [];
  const describe = name => parameters.find(p => p.name === name);
  const fixed = Object.entries(part.fixed).map(([name, value]) => {
    const p = describe(name);
    return `${p ? p.label.replace(/_(\w+)/g, "$1") : name} ${value}${p && p.unit ? ` ${p.unit}` : ""}`;
  });
  fieldset.append(element(doc, "p", {class: "rov-answer-note", text: `Goal: ${part.goal.map(c => goalText(c))
    .join("; ")}${fixed.length ? `, with ${fixed.join(", ")}` : ""}.`}));
  const inputs = {};
  const start = name => (part.defaults && name in part.defaults ? part.defaults[name] : describe(name)?.default);
  part.controls.forEach((name, i) => {
    const p = describe(name) || {name, label: name, unit: "", kind: "linear"};
    const inputId = `${id}-${i}`;
    let input;
    if (p.kind === "toggle") input = element(doc, "input", {type: "checkbox", id: inputId, name, "data-control": name});
    else if (p.kind === "choice") {
      input = element(doc, "select", {id: inputId, name, "data-control": name});
      for (const option of p.options) input.append(element(doc, "option", {value: option, text: option}));
    } else {
      input = element(doc, "input", {type: "text", inputmode: "decimal", id: inputId, name, "data-control": name,
        autocomplete: "off"});
    }
    inputs[name] = {p, input};
    const label = element(doc, "label", {for: inputId, text: p.label.replace(/_(\w+)/g, "$1")});
    const unit = p.unit ? element(doc, "span", {class: "rov-answer-unit", text: p.unit}) : null;
    fieldset.append(element(doc, "div", {class: "rov-answer-row rov-answer-control"}, label, input,
      ...(unit ? [unit] : [])));
  });
  const write = setting => {
    for (const [name, {p, input}] of Object.entries(inputs)) {
      if (!setting || !(name in setting)) continue;
      const v = setting[name];
      if (p.kind === "toggle") input.checked = !!v;
      else input.value = String(v);
    }
  };
  write(Object.fromEntries(part.controls.map(n => [n, start(n)])));
  const read = () => Object.fromEntries(Object.entries(inputs).map(([name, {p, input}]) => [name,
    p.kind === "toggle" ? input.checked : p.kind === "choice" ? input.value
      : input.value.trim() === "" ? NaN : Number(input.value.trim().replace(",", "."))]));
  const labDiv = doc.querySelector(`div.rov-lab[data-lab="${part.lab}"]`);
  if (labDiv) {
    const use = element(doc, "button", {type: "button", class: "rov-answer-button rov-answer-use",
      text: "Use the lab\u2019s setting"});
    use.addEventListener("click", () => {
      if (!labDiv.rovLab) return;
      const values = labDiv.rovLab.values();
      write(Object.fromEntries(part.controls.filter(n => n in values).map(n => [n, values[n]])));
      Object.values(inputs)[0]?.input.focus();
    });
    fieldset.append(use);
  }
  fieldset.append(feedback);
  return {node: fieldset, feedback, focus: Object.values(inputs)[0]?.input, read, write};
}

/** Build the answer box of `root` (div.rov-answer[data-exercise]) from the page's spec; root.rovAnswer. */
export function mountAnswer(root, spec, win, onSolved = () => {}) {
  const doc = root.ownerDocument, label = root.dataset.exercise;
  const exercise = exerciseOf(spec, label);
  const storage = progressStorage(win);
  const edition = spec.edition || "full";
  root.replaceChildren();
  if (!exercise) {
    root.dataset.state = "none";
    return null;
  }
  const prefix = `rov-answer-${++boxCount}`;
  const title = element(doc, "p", {class: "rov-answer-title", id: `${prefix}-title`, text: "Your answer"});
  const form = element(doc, "form", {class: "rov-answer-form", "aria-labelledby": `${prefix}-title`, novalidate: true});
  const controls = exercise.parts.map((part, i) => partControls(doc, part, `${prefix}-${i}`, win));
  form.append(title, ...controls.map(c => c.node));
  const hints = exercise.parts.flatMap(p => p.hints || []);
  const hintList = element(doc, "ol", {class: "rov-answer-hints"});
  const buttons = element(doc, "div", {class: "rov-answer-buttons"});
  const checkButton = element(doc, "button", {type: "submit", class: "rov-answer-button rov-answer-check",
    text: "Check"});
  buttons.append(checkButton);
  let shown = 0, hintButton = null;
  if (hints.length) {
    hintButton = element(doc, "button", {type: "button", class: "rov-answer-button rov-answer-hint",
      "aria-controls": `${prefix}-hints`, text: `Hint 1 of ${hints.length}`});
    hintList.id = `${prefix}-hints`;
    hintButton.addEventListener("click", () => {
      if (shown >= hints.length) return;
      const item = element(doc, "li", {tabindex: "-1"}, element(doc, "span", {class: "rov-answer-hint-number",
        text: `Hint ${shown + 1} of ${hints.length}: `}), hints[shown]);
      hintList.append(item);
      shown += 1;
      if (shown < hints.length) hintButton.textContent = `Hint ${shown + 1} of ${hints.length}`;
      else hintButton.hidden = true;
      item.focus();
    });
    buttons.append(hintButton);
  }
  const verdictLine = element(doc, "p", {class: "rov-answer-verdict", role: "status", "aria-live": "polite",
    "aria-atomic": "true"});
  form.append(buttons, hintList, verdictLine);
  root.append(form);

  const solvedNow = () => solvedIn(storage, edition, spec.chapter).has(label);
  const showSolved = () => { root.dataset.solved = String(solvedNow()); };
  showSolved();
  if (solvedNow()) verdictLine.textContent = "Solved before on this device.";

  async function run(values) {
    const env = labEnv(win) || {};
    checkButton.disabled = true;
    root.dataset.state = "checking";
    try {
      const verdict = await checkExercise(spec, label, values, env);
      const several = exercise.parts.length > 1;
      verdict.parts.forEach((p, i) => {
        controls[i].feedback.textContent = several ? inWords(p, spec) : "";
        controls[i].feedback.dataset.correct = String(p.correct);
      });
      if (verdict.correct) {
        markSolved(storage, edition, spec.chapter, label);
        onSolved();
      }
      showSolved();
      const words = several ? (verdict.correct ? `Right: all ${verdict.parts.length} parts.`
        : `Not yet: ${verdict.feedback}.`) : inWords(verdict, spec);
      // announced once: a region whose text is set again to the same words would stay silent
      verdictLine.textContent = "";
      await new Promise(resolve => setTimeout(resolve, 50));
      verdictLine.textContent = words;
      verdictLine.dataset.correct = String(verdict.correct);
      root.dataset.state = "checked";
      return verdict;
    } finally {
      checkButton.disabled = false;
    }
  }

  form.addEventListener("submit", event => {
    event.preventDefault();
    const values = Object.fromEntries(exercise.parts.map((p, i) => [p.name, controls[i].read()]));
    run(exercise.parts.length === 1 ? values[exercise.parts[0].name] : values).catch(err => {
      verdictLine.textContent = `Could not check: ${err.message}`;
      root.dataset.state = "error";
    });
  });

  const api = {
    parts: exercise.parts.map(p => ({name: p.name, kind: p.kind, unit: p.unit, ...("key" in p ? {key: p.key} : {})})),
    /** Fill the boxes with `values` (as rovlib.exercises.check takes them) and check: the verdict of Check. */
    check(values) {
      const names = exercise.parts.map(p => p.name);
      let byName;
      const keyed = values && typeof values === "object" && !Array.isArray(values);
      if (names.length === 1 && !(keyed && Object.keys(values).length === 1 && names[0] in values
          && (exercise.parts[0].kind !== "design" || typeof values[names[0]] === "object"))) {
        byName = {[names[0]]: values};
      } else if (Array.isArray(values)) byName = Object.fromEntries(names.map((n, i) => [n, values[i]]));
      else byName = values || {};
      exercise.parts.forEach((p, i) => { if (p.name in byName) controls[i].write(byName[p.name]); });
      return run(values);
    },
    get solved() { return solvedNow(); },
    label,
  };
  root.rovAnswer = api;
  root.dataset.state = "ready";
  return api;
}

function progressLine(doc, spec, labels, storage, refresh) {
  const text = element(doc, "span", {class: "rov-answer-count"});
  const reset = element(doc, "button", {type: "button", class: "rov-answer-button rov-answer-reset",
    text: "Reset this chapter\u2019s progress"});
  const line = element(doc, "p", {class: "rov-answer-progress"}, text, " ", reset);
  const update = () => { text.textContent = `Exercises: ${progressText(solvedIn(storage, spec.edition, spec.chapter), labels)}`; };
  reset.addEventListener("click", () => {
    resetProgress(storage, spec.edition, spec.chapter);
    refresh();
  });
  update();
  return {line, update};
}

/** Mount every answer box of the page from script#rov-answers; the chapter's progress at its exercises and in the
 *  sidebar. */
export function startAnswers(doc, win) {
  const data = doc.getElementById("rov-answers");
  if (!data) return [];
  const spec = JSON.parse(data.textContent);
  spec.edition = spec.edition || "full";
  if (win.jsep) useExpressionParser(win.jsep);
  const storage = progressStorage(win);
  const roots = [...doc.querySelectorAll("div.rov-answer[data-exercise]")];
  const labels = roots.map(r => r.dataset.exercise).filter(l => exerciseOf(spec, l));
  let progress = null;
  const index = win.ROV_ANSWERS_INDEX;
  const refresh = () => {
    if (progress) progress.update();
    if (index) showChapterProgress(doc, index, win);
    for (const r of roots) if (r.rovAnswer) r.dataset.solved = String(r.rovAnswer.solved);
  };
  const mounted = roots.map(root => mountAnswer(root, spec, win, refresh));
  if (roots.length && labels.length) {
    progress = progressLine(doc, spec, labels, storage, refresh);
    const first = roots[0].closest("div.exercise");
    const section = first && first.closest("section");
    const heading = section && section.querySelector(":scope > h2, :scope > h3, :scope > h1");
    if (heading) heading.after(progress.line);
    else if (first) first.before(progress.line);
  }
  refresh();
  return mounted;
}
