// Typeset TeX into MathJax 3's CommonHTML at build time (book/_ext/build_math.py runs it), so that no math engine
// ships to the reader. One JSON request per input line, one JSON answer per output line:
//   {"page": fontURL}                       start a page (its fonts are at fontURL, relative to the page)
//   {"tex": "...", "display": true|false}   -> {"html": "<mjx-container ...>...</mjx-container>"} or {"error": "..."}
//   {"css": true}                           -> {"css": "..."}: the style sheet of the page's formulas so far
// The formulas get MathJax's assistive MathML (mjx-assistive-mml), as the browser component adds it.
"use strict";
const readline = require("node:readline");
const {mathjax} = require("mathjax-full/js/mathjax.js");
const {TeX} = require("mathjax-full/js/input/tex.js");
const {CHTML} = require("mathjax-full/js/output/chtml.js");
const {liteAdaptor} = require("mathjax-full/js/adaptors/liteAdaptor.js");
const {RegisterHTMLHandler} = require("mathjax-full/js/handlers/html.js");
const {AssistiveMmlHandler} = require("mathjax-full/js/a11y/assistive-mml.js");
const {AllPackages} = require("mathjax-full/js/input/tex/AllPackages.js");

// The browser's MathJax scales each formula to the x-height of the text around it; in Node there is no text to
// measure, so the scale is that of the book's system-ui text (x-height 0.53 em on the common system fonts)
// against MathJax's TeX font (0.442 em).
const SCALE = 0.53 / 0.442;
const adaptor = liteAdaptor();
AssistiveMmlHandler(RegisterHTMLHandler(adaptor));
const packages = AllPackages.filter(name => !["bussproofs", "autoload", "require", "noundefined"].includes(name));
let doc = null, output = null;

function startPage(fontURL) {
  output = new CHTML({fontURL, adaptiveCSS: true});
  doc = mathjax.document("", {InputJax: new TeX({packages}), OutputJax: output});
}

function answer(request) {
  if (request.page !== undefined) { startPage(request.page); return {ok: true}; }
  if (request.css) return {css: adaptor.textContent(output.styleSheet(doc))};
  const node = doc.convert(request.tex, {display: !!request.display, em: 16, ex: 8.5, scale: SCALE, containerWidth: 1280});
  const error = adaptor.tags(node, "mjx-merror")[0];
  if (error) return {error: adaptor.getAttribute(error, "data-mjx-error") || adaptor.textContent(error)};
  return {html: adaptor.outerHTML(node)};
}

const lines = readline.createInterface({input: process.stdin});
lines.on("line", line => {
  let reply;
  try { reply = answer(JSON.parse(line)); } catch (e) { reply = {error: String(e && e.message || e)}; }
  process.stdout.write(JSON.stringify(reply) + "\n");
});
