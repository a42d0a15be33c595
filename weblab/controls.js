// The static labs' controls: a labelled <input type=range> per parameter (the exponent for a logarithmic slider,
// the index for a stepped one), a <select name=vehicle> or a checkbox, and the slider positions of physical values.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {fmt} from "./format.js";
import {element, subscripted} from "./dom.js";

/** Position of a range input for a physical value, and back. */
export function toPosition(parameter, value) {
  if (parameter.kind === "log") return Math.log10(value);
  if (parameter.kind === "stops") {
    // the nearest stop on the log scale the stops follow (0, when a stop, only for values <= 0)
    const distance = s => (s > 0 && value > 0 ? Math.abs(Math.log10(s / value))
      : (s === value || (s <= 0 && value <= 0) ? 0 : Infinity));
    let best = 0;
    parameter.options.forEach((s, i) => { if (distance(s) < distance(parameter.options[best])) best = i; });
    return best;
  }
  return value;
}

export function fromPosition(parameter, position) {
  const p = Number(position);
  if (parameter.kind === "log") return 10 ** p;
  if (parameter.kind === "stops") return parameter.options[Math.round(p)];
  return p;
}

export function clampValue(parameter, value) {
  if (parameter.kind === "stops") {
    const options = parameter.options;
    return Math.min(Math.max(value, options[0]), options[options.length - 1]);
  }
  return Math.min(Math.max(value, parameter.low), parameter.high);
}

export function valueText(parameter, value) {
  return `${fmt(value)}${parameter.unit ? " " + parameter.unit : ""}`;
}

export function buildControl(parameter, id, value, config) {
  const wrap = element("div", {class: `rov-lab-control rov-lab-${parameter.kind}`});
  if (parameter.kind === "choice") {
    // a vehicle's mass and limits in a line under its select, which then stays as narrow as the names
    const select = element("select", {id, name: parameter.name});
    const vehicles = parameter.options.every(option => config.vehicles[option]);
    for (const option of parameter.options) select.append(element("option", {value: option, text: option}));
    select.value = value;
    wrap.append(element("label", {for: id}, ...subscripted(parameter.description)), select);
    const note = vehicles ? element("span", {class: "rov-lab-note", id: `${id}-note`}) : null;
    const describe = () => {
      const v = config.vehicles[select.value];
      note.textContent = `m = ${fmt(v.mass, 4)} kg, thrust \u2264 ${fmt(v.thrust_max, 3)} N, speed \u2264 ` +
        `${fmt(v.speed_max)} m/s`;
    };
    if (note) {
      select.setAttribute("aria-describedby", note.id);
      wrap.append(note);
      describe();
      select.addEventListener("change", describe);
    }
    return {wrap, input: select, read: () => select.value,
      write: v => { select.value = v; if (note) describe(); }};
  }
  if (parameter.kind === "toggle") {
    const box = element("input", {type: "checkbox", id, name: parameter.name});
    box.checked = !!value;
    const hint = parameter.name === "anti_windup" ? " (back-calculation)" : "";
    wrap.append(box, element("label", {for: id}, ...subscripted(` ${parameter.description}${hint}`)));
    return {wrap, input: box, read: () => box.checked, write: v => { box.checked = !!v; }};
  }
  const range = element("input", {type: "range", id, name: parameter.name});
  if (parameter.kind === "log") {
    range.min = Math.log10(parameter.low); range.max = Math.log10(parameter.high); range.step = parameter.step;
  } else if (parameter.kind === "stops") {
    range.min = 0; range.max = parameter.options.length - 1; range.step = 1;
  } else {
    range.min = parameter.low; range.max = parameter.high; range.step = parameter.step;
  }
  const output = element("output", {for: id, "aria-hidden": "true"});
  const label = element("label", {for: id}, ...subscripted(parameter.description));
  wrap.append(label, range, output);
  const show = v => {
    output.textContent = valueText(parameter, v);
    range.setAttribute("aria-valuetext", valueText(parameter, v));
  };
  return {
    wrap, input: range, output,
    read: () => fromPosition(parameter, range.value),
    write: v => { range.value = String(toPosition(parameter, v)); show(v); },
    show,
  };
}
