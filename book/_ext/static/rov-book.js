// The book's accessibility fixes for markup that the toolchain draws in the browser, where a stylesheet cannot reach
// (checked by tests/browser/test_accessibility.py; the stylesheet is rov-book.css):
// - a table or formula that scrolls sideways (a wide result table, a long formula on a phone) becomes a named,
//   focusable region, so that a keyboard can reach and scroll it (axe: scrollable-region-focusable);
// - the sliders of a lab's widget snapshot (ipywidgets) are named by their labels (axe: aria-input-field-name), and
//   its figure gets alt text (ipywidgets' Image has no alt attribute);
// - the frame slider of a lab's player (matplotlib's Animation.to_jshtml) gets a name (axe: label).
(function () {
  "use strict";
  const SCROLLERS = ".bd-article .cell_output .output, .bd-article .cell_output table, .bd-article span.math, " +
    ".bd-article div.math, .bd-article div.math > mjx-container[display='true'], " +
    ".bd-article .pst-scrollable-table-container, .bd-article .rov-lab-scroll";
  const LAB_FIGURE_ALT = "The lab's figure for the setting of its sliders: depth, vertical speed and thrust " +
    "against time, with their limits";

  function regionName(element) {
    const table = element.matches("table") ? element : element.querySelector("table");
    if (table) {
      const caption = table.caption ? table.caption.textContent.trim() : "";
      const lab = element.closest(".rov-lab") ? "The lab's readout table" : "Table";
      return (caption || lab) + " (scrolls sideways)";
    }
    return "Formula (scrolls sideways)";
  }

  function scrollingAncestor(table) {
    for (let e = table.parentElement; e && !e.matches(".bd-article"); e = e.parentElement) {
      if (["auto", "scroll"].includes(getComputedStyle(e).overflowX)) return e;
    }
    return null;
  }

  /** The elements under `root` that may scroll sideways. */
  function scrollerCandidates(root) {
    const candidates = new Set(root.querySelectorAll(SCROLLERS));
    for (const table of root.querySelectorAll(".bd-article table")) {
      const region = scrollingAncestor(table);
      if (region) candidates.add(region);
    }
    return candidates;
  }

  function markScrollers(candidates) {
    // every measurement before any change: a change between two reads would lay the page out again for each
    const measured = [...candidates].map(element => {
      // a formula's box hides its overflow (the theme) until marked; 4 px is more than an accent's overhang
      const math = element.matches("span.math");
      return [element, element.scrollWidth > element.clientWidth + (math ? 4 : 1) &&
        (math || ["auto", "scroll"].includes(getComputedStyle(element).overflowX))];
    });
    for (const [element, scrolls] of measured) {
      if (scrolls && !element.classList.contains("rov-scrolls")) {
        element.classList.add("rov-scrolls");
        element.tabIndex = 0;
        // an element with a role of its own (a lab's live region, say) keeps it: only the name is added
        if (!element.hasAttribute("role")) {
          element.setAttribute("role", "region");
          element.dataset.rovRegion = "";
        }
        if (!element.hasAttribute("aria-label")) {
          element.setAttribute("aria-label", regionName(element));
          element.dataset.rovLabel = "";
        }
      } else if (!scrolls && element.classList.contains("rov-scrolls")) {
        element.classList.remove("rov-scrolls");
        element.removeAttribute("tabindex");
        if ("rovRegion" in element.dataset) {
          element.removeAttribute("role");
          delete element.dataset.rovRegion;
        }
        if ("rovLabel" in element.dataset) {
          element.removeAttribute("aria-label");
          delete element.dataset.rovLabel;
        }
      }
    }
  }

  // A table cell that holds one number or word (no space) never breaks across lines: on a phone its table scrolls
  // sideways instead (rov-book.css), so that 0.00302 never reads as 0.003 / 02.
  function keepTokensWhole() {
    for (const cell of document.querySelectorAll(".bd-article table td:not(.rov-token), " +
      ".bd-article table th:not(.rov-token)")) {
      const text = cell.textContent.trim();
      if (text && !/\s/.test(text)) cell.classList.add("rov-token");
    }
  }

  function nameWidgets() {
    for (const slider of document.querySelectorAll(".bd-article .widget-slider")) {
      const label = slider.querySelector(".widget-label");
      const text = label ? label.textContent.trim() : "";
      for (const handle of slider.querySelectorAll("[role='slider']:not([aria-label])")) {
        handle.setAttribute("aria-label", text || "Lab parameter");
      }
    }
    for (const image of document.querySelectorAll(".bd-article img.widget-image:not([alt])")) {
      image.setAttribute("alt", LAB_FIGURE_ALT);
    }
    for (const input of document.querySelectorAll(".bd-article input.anim-slider:not([aria-label])")) {
      input.setAttribute("aria-label", "Frame of the lab's player: move to step through the precomputed settings");
    }
  }

  // What to look at again: the whole article (on load, a font, a resize) or only the labs whose content changed.
  // The article is measured one section per task, so that a lab answers a key press between two sections: a section
  // the browser has not laid out yet (rov-book.css: content-visibility) is laid out when it is measured. While work
  // is queued, <html data-rov-scrollers> is "pending"; then "marked" (the browser tests wait for it).
  let pending = null, whole = false, queue = [];
  const labs = new Set();
  function update(scope) {
    if (scope instanceof Element) labs.add(scope);
    else whole = true;
    document.documentElement.dataset.rovScrollers = "pending";
    if (pending !== null) return;
    // a timer, not an animation frame: a page in the background gets no frames, and its boxes must be marked too
    pending = window.setTimeout(() => {
      pending = null;
      nameWidgets();
      keepTokensWhole();
      const roots = whole ? sections() : [...labs];
      whole = false;
      labs.clear();
      const started = queue.length > 0;
      for (const root of roots) if (!queue.includes(root)) queue.push(root);
      if (!started) nextSection();
    }, 0);
  }

  function sections() {
    const article = document.querySelector(".bd-article");
    if (!article) return [];
    const parts = [...article.querySelectorAll(":scope > section > section")];
    return parts.length ? [article, ...parts] : [article];
  }

  function nextSection() {
    const root = queue.shift();
    if (root === undefined) {
      if (pending === null) document.documentElement.dataset.rovScrollers = "marked";
      return;
    }
    // the article's own text first (its subsections are their own tasks)
    const candidates = [...scrollerCandidates(root)].filter(element => root.matches(".bd-article")
      ? !element.closest(".bd-article > section > section") : true);
    markScrollers(candidates);
    if (queue.length) window.setTimeout(nextSection, 0);
    else if (pending === null) document.documentElement.dataset.rovScrollers = "marked";
  }

  function start() {
    update();
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) MathJax.startup.promise.then(update);
    // the formulas come typeset in the page (book/_ext/build_math.py); they take their width when their fonts load
    if (document.fonts) {
      document.fonts.ready.then(update);
      document.fonts.addEventListener("loadingdone", update);
    }
    const article = document.querySelector(".bd-article");
    if (article) {
      new MutationObserver(records => {
        for (const record of records) update(record.target.closest(".rov-lab") || undefined);
      }).observe(article, {childList: true, subtree: true});
    }
    window.addEventListener("resize", update);
    // before the theme's own load handler (this script comes first): lay every section out (rov-book.css)
    const loaded = () => {
      document.documentElement.classList.add("rov-loaded");
      update();
    };
    if (document.readyState === "complete") loaded();
    else window.addEventListener("load", loaded);
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
