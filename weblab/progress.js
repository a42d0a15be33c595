// The reader's progress through the exercises: which are solved, per edition and chapter, in localStorage (nothing
// leaves the machine), and the "3 of 4 solved" of each chapter in the sidebar's table of contents. No DOM but in
// showChapterProgress; the book serves this module on every page with the chapters' index
// (book/_ext/answers.py), and in the answer boxes' script.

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

/** localStorage, or null where the browser refuses it (a file:// page in some browsers, a strict private window). */
export function storageOf(win) {
  try {
    const storage = win.localStorage;
    return storage && typeof storage.getItem === "function" ? storage : null;
  } catch {
    return null;
  }
}

const MEMORY = new Map();
const memory = {getItem: k => MEMORY.get(k) ?? null, setItem: (k, v) => MEMORY.set(k, String(v)),
  removeItem: k => MEMORY.delete(k)};

/** The storage progress is kept in: localStorage, else this page's memory. */
export function progressStorage(win) {
  return storageOf(win) || memory;
}

/** Write each chapter's "n of N solved" after its entry in the sidebar's table of contents (index: {edition,
 *  chapters: [{page, chapter, labels}]}, from the book). Idempotent: called again, it updates the counts. */
export function showChapterProgress(doc, index, win) {
  const storage = progressStorage(win);
  const links = [...doc.querySelectorAll(".bd-sidebar-primary nav a.reference.internal, nav.bd-docs-nav a.reference")];
  for (const chapter of index.chapters) {
    if (!chapter.labels.length) continue;
    const path = `/${chapter.page}.html`;
    const text = progressText(solvedIn(storage, index.edition, chapter.chapter), chapter.labels);
    for (const link of links) {
      let target;
      try {
        target = new URL(link.getAttribute("href"), doc.baseURI).pathname;
      } catch {
        continue;
      }
      if (!target.endsWith(path)) continue;
      let badge = link.querySelector(".rov-answer-toc");
      if (!badge) {
        badge = doc.createElement("span");
        badge.className = "rov-answer-toc";
        link.append(" ", badge);
      }
      badge.textContent = text;
    }
  }
}
