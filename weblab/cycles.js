// What a sampled run does late (rovlib.cycles): the spread of a signal and the limit cycle of the depth. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

/** Standard deviation (numpy.std, population) of `values` at the samples t >= since [s]
 *  (rovlib.late_spread's thrust_std for the applied thrust). */
export function lateStd(t, values, since) {
  let count = 0, sum = 0;
  for (let i = 0; i < t.length; i++) if (t[i] >= since) { count++; sum += values[i]; }
  const mean = sum / count;
  let squares = 0;
  for (let i = 0; i < t.length; i++) if (t[i] >= since) squares += (values[i] - mean) ** 2;
  return Math.sqrt(squares / count);
}

/** rovlib.limit_cycle over the samples t >= since [s]: {period [s], depth_amplitude [m], command_amplitude [N],
 *  centre [m], cycles}, or null when the depth completes no whole cycle (fewer than two upward crossings of its
 *  centre, the midpoint of its excursion). */
export function limitCycle(response, since) {
  const {t, z, u_cmd: uCmd} = response;
  let first = t.findIndex(x => x >= since);
  if (first < 0 || t.length - first < 2) return null;
  let zMax = -Infinity, zMin = Infinity, uMax = -Infinity, uMin = Infinity;
  for (let i = first; i < t.length; i++) {
    zMax = Math.max(zMax, z[i]); zMin = Math.min(zMin, z[i]);
    uMax = Math.max(uMax, uCmd[i]); uMin = Math.min(uMin, uCmd[i]);
  }
  const centre = 0.5 * (zMax + zMin), crossings = [];
  for (let i = first; i < t.length - 1; i++) {
    const a = z[i] - centre, b = z[i + 1] - centre;
    if (a < 0 && b >= 0) crossings.push(t[i] - a * (t[i + 1] - t[i]) / (b - a));
  }
  if (crossings.length < 2) return null;
  const cycles = crossings.length - 1;
  return {period: (crossings[cycles] - crossings[0]) / cycles, depth_amplitude: 0.5 * (zMax - zMin),
    command_amplitude: 0.5 * (uMax - uMin), centre, cycles};
}
