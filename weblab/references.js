// The references the sampled loop follows (rovlib.references): a step, and a shaped move with r' and r''. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {moveBreaks, movePoint} from "./optimal.js";

/** A step to `depth` [m] at t = 0 (rovlib.step). */
export function stepReference(depth) {
  return {at: () => [depth, 0, 0], breaks: [0], finalDepth: depth};
}

/** The shaped move as a reference with r' and r'' (rovlib.MinimumTimeMove.as_reference). */
export function moveReference(move) {
  return {at: t => movePoint(move, t), breaks: moveBreaks(move), finalDepth: move.distance};
}
