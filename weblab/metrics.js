// rovlib.step_metrics for the static labs (rovlib.metrics): overshoot, settling time, peak speed and thrust,
// saturation and steady-state error of a step response, the response refined between samples. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

/** The cubic Hermite through (0, y0), (h, y1) with slopes d0, d1 at t = s h (rovlib.metrics._hermite). */
function hermite(y0, y1, d0, d1, h, s) {
  const s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (3 * s2 - 2 * s3) * y1 + (s3 - s2) * h * d1;
}

/** Where in (0, 1) the cubic's slope vanishes, on an interval whose end slopes have opposite signs, or -1. */
function turningPoint(y0, y1, d0, d1, h) {
  if (!(d0 * d1 < 0)) return -1;
  const a = 6 * (y0 - y1) + 3 * h * (d0 + d1), b = 6 * (y1 - y0) - h * (4 * d0 + 2 * d1), c = h * d0;
  const root = Math.sqrt(Math.max(b * b - 4 * a * c, 0)), q = -0.5 * (b + (b >= 0 ? root : -root));
  const first = q / a;
  return Math.min(1, Math.max(0, first > 0 && first < 1 ? first : c / q));
}

/** -1, 0 or +1: the commanded thrust [N] clipped at -thrustMax, not clipped, or at +thrustMax
 *  (rovlib.metrics._saturation). */
const saturation = (uCmd, thrustMax) => (Math.abs(uCmd) > thrustMax ? Math.sign(uCmd) : 0);

/** rovlib.step_metrics of a step response from the surface, with its definitions: the depth between samples is
 *  the cubic Hermite with slopes w, the speed the cubic Hermite with slopes `response.acceleration` (z'' at each
 *  sample, its right limit) and `response.acceleration_before` (left limits; default the same) when given, not
 *  refined on an interval that holds a break or across which the thrust enters or leaves saturation (a kink of z'').
 *  Overshoot [%] from the largest depth, turning points included; settling time [s], the
 *  crossing of the band after the last sample or turning point outside it (null unless the last sample is
 *  inside), null too unless the run ends more than `hold` [s] after it (rovlib.step_metrics' hold, default 0);
 *  peak speed [m/s]; peak thrust [N] and saturated fraction at the samples; the steady-state error [m]. */
export function stepMetrics(response, plant, band, hold = 0) {
  const {t, z, w, u, u_cmd: uCmd} = response, n = t.length, a = response.acceleration;
  const ab = response.acceleration_before || a;   // left limits of z'' (they differ from a at a break)
  // an interval holding a break of the reference (z'' jumps there) is not refined: its ends only
  const kinked = new Uint8Array(n);
  for (const b of response.breaks || []) {
    for (let i = 0; i < n - 1; i++) if (t[i] < b && b < t[i + 1]) kinked[i] = 1;
  }
  const size = response.r[n - 1] - z[0], sign = Math.sign(size), target = response.r[n - 1];
  const threshold = band * Math.abs(size), outside = depth => Math.abs(depth - target) >= threshold;
  let reached = false, peak = -Infinity, last = null;   // last: [interval, s] of the last point outside
  for (let i = 0; i < n; i++) {
    if (sign * ((z[i] - z[0]) - 0.9 * size) >= 0) reached = true;
    peak = Math.max(peak, sign * (z[i] - z[0]));
    if (i < n - 1) {
      if (outside(z[i])) last = [i, 0];
      const s = kinked[i] ? -1 : turningPoint(z[i], z[i + 1], w[i], w[i + 1], t[i + 1] - t[i]);
      if (s >= 0) {
        const depth = hermite(z[i], z[i + 1], w[i], w[i + 1], t[i + 1] - t[i], s);
        peak = Math.max(peak, sign * (depth - z[0]));
        if (sign * (depth - z[0]) >= 0.9 * Math.abs(size)) reached = true;
        if (outside(depth)) last = [i, s];
      }
    }
  }
  let overshoot = 0, settling = null;
  if (reached) {
    overshoot = peak > Math.abs(size) ? 100 * (peak - Math.abs(size)) / Math.abs(size) : 0;
    if (!outside(z[n - 1])) {
      const [i, from] = last, h = t[i + 1] - t[i];
      let lo = from, hi = 1;
      for (let k = 0; k < 60; k++) {
        const mid = 0.5 * (lo + hi);
        if (outside(hermite(z[i], z[i + 1], w[i], w[i + 1], h, mid))) lo = mid; else hi = mid;
      }
      settling = t[i] + 0.5 * (lo + hi) * h;
      if (!(t[n - 1] - settling > hold)) settling = null;   // rovlib.metrics._settled
    }
  }
  let peakSpeed = 0, peakThrust = 0, saturated = 0, total = 0;
  for (let i = 0; i < n; i++) {
    peakSpeed = Math.max(peakSpeed, Math.abs(w[i]));
    if (a && i < n - 1 && !kinked[i]
        && saturation(uCmd[i], plant.thrust_max) === saturation(uCmd[i + 1], plant.thrust_max)) {
      const h = t[i + 1] - t[i], s = turningPoint(w[i], w[i + 1], a[i], ab[i + 1], h);
      if (s >= 0) peakSpeed = Math.max(peakSpeed, Math.abs(hermite(w[i], w[i + 1], a[i], ab[i + 1], h, s)));
    }
    peakThrust = Math.max(peakThrust, Math.abs(u[i]));
    // np.gradient(t): one-sided at the ends, central inside
    const weight = i === 0 ? t[1] - t[0] : (i === n - 1 ? t[n - 1] - t[n - 2] : 0.5 * (t[i + 1] - t[i - 1]));
    total += weight;
    if (saturation(uCmd[i], plant.thrust_max) !== 0) saturated += weight;
  }
  return {
    overshoot_pct: overshoot, settling_time: settling, peak_speed: peakSpeed, peak_thrust: peakThrust,
    saturated_fraction: saturated / total, steady_state_error: response.r[n - 1] - z[n - 1],
  };
}
