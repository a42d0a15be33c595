// The DOM helpers of the static labs' page modules: an element from its attributes, subscripted text.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

/** Text with TeX-like subscripts ("k_p", "\u03c9_n") as DOM nodes: k<sub>p</sub>, which a screen reader reads as
 *  "k p" instead of "k underscore p". */
export function subscripted(text) {
  const nodes = [];
  let rest = text;
  for (let m = rest.match(/_(\w+)/); m; m = rest.match(/_(\w+)/)) {
    if (m.index) nodes.push(document.createTextNode(rest.slice(0, m.index)));
    const sub = document.createElement("sub");
    sub.textContent = m[1];
    nodes.push(sub);
    rest = rest.slice(m.index + m[0].length);
  }
  if (rest) nodes.push(document.createTextNode(rest));
  return nodes;
}

export function element(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === "class") node.className = value;
    else if (key === "text") node.textContent = value;
    else node.setAttribute(key, value);
  }
  node.append(...children);
  return node;
}
