// The numerics of the book's static labs: plant, thrust law, designs, simulation, metrics. No DOM.
//
// A port of rovlib (vehicles -> designs -> law -> simulate -> step_metrics -> Specification.violations) for
// the reader's browser. Every number that is data (vehicles, slider ranges and defaults, the run-length rule,
// the specification, the output grid) comes from the configuration rovlib writes (rovlib/labs/web.py); this
// module holds only the formulas. The Node tests (engine.test.js) check it against traces and metrics that
// rovlib writes (make_fixtures.py).
//
// The thrust law mirrors rovlib's LawCoefficients (the one description of the law):
//   u_cmd = constant + c_hat w|w| + m_hat r'' + k_error (r - z) + k_speed (r' - w) + k_integral I
//   I' = (r - z) + k_antiwindup (u - u_cmd),     u = clip(u_cmd, -thrust_max, thrust_max)
// and the plant is m z'' + c z'|z'| = u, from rest at the surface (depth positive downwards).
//
// This file is an ES module for Node; the book serves it inside a classic script (book/_ext/weblab.py wraps it
// and page.js in one function), because browsers refuse module scripts on pages opened from file://.

import {runComparison} from "./comparison.js";   // chapter 6's lab (its own module)

// --- the thrust law ---------------------------------------------------------------------------------------------

/** The law's coefficients for the FLC of `model` at `lam` [1/s] plus outer gains (kp, kd, ki) on
 *  r - z, -z' and the integral of r - z; `antiWindup` adds back-calculation (rovlib.Controller). */
export function lawCoefficients(model, lam, gains = {kp: 0, kd: 0, ki: 0}, antiWindup = false) {
  const {kp, kd, ki} = gains;
  return {
    constant: 0,
    c_hat: model.drag,
    m_hat: model.mass,
    k_error: model.mass * lam * lam + kp,
    k_speed: 2 * model.mass * lam + kd,
    k_integral: ki,
    k_antiwindup: antiWindup && ki > 0 ? 1 / (ki * trackingTime(lam, gains)) : 0,
  };
}

/** Back-calculation time constant T_t [s]: sqrt(Ti Td), Ti without derivative action, 1/lam without kp. */
export function trackingTime(lam, {kp, kd, ki}) {
  if (ki <= 0) return Infinity;
  if (kp <= 0) return 1 / lam;
  const integralTime = kp / ki, derivativeTime = kd / kp;
  return derivativeTime > 0 ? Math.sqrt(integralTime * derivativeTime) : integralTime;
}

/** Outer gains (kp, kd, ki) of state feedback v = -K x_a on x_a = [z - r, z' - r', int(r - z)]. */
export function stateFeedbackGains(K) {
  return {kp: K[0], kd: K[1], ki: -K[2]};
}

// --- designs on the augmented error model ------------------------------------------------------------------------
// With the FLC and an exact model the augmented error state obeys x_a' = A x_a + B v with
// A = [[0, 1, 0], [-lam^2, -2 lam, 0], [-1, 0, 0]], B = [0, 1/m, 0]; under v = -K x_a its characteristic
// polynomial is s^3 + (2 lam + K1/m) s^2 + (lam^2 + K0/m) s - K2/m (rovlib.closed_loop_transfer).

/** Monic characteristic polynomial [1, a2, a1, a0] of the linear closed loop of a law (model exact); without
 *  integral action the second-order [1, a2, a1], as rovlib.closed_loop_transfer. */
export function closedLoopPolynomial(law) {
  const m = law.m_hat;
  const a2 = law.k_speed / m, a1 = law.k_error / m, a0 = law.k_integral / m;
  return a0 === 0 ? [1, a2, a1] : [1, a2, a1, a0];
}

/** Gains K placing the augmented loop's characteristic polynomial at s^3 + c2 s^2 + c1 s + c0. */
function gainsForPolynomial(mass, lam, c2, c1, c0) {
  return [mass * (c1 - lam * lam), mass * (c2 - 2 * lam), -mass * c0];
}

/** Pole placement (rovlib.pole_placement): a pair of natural frequency omegaN [rad/s] and damping zeta, and a
 *  real pole at -integralPole [1/s]. Returns {K, poles} or throws RangeError when a pole has Re >= 0. */
export function polePlacement(mass, lam, omegaN, zeta, integralPole) {
  const poles = pairPoles(omegaN, zeta, integralPole);
  const unstable = poles.filter(p => !(p.re < 0));
  if (unstable.length) {
    const listed = poles.map(formatPole).join(", ");
    throw new RangeError(`poles must all have a negative real part (Re < 0); got ${listed}`);
  }
  // (s^2 + 2 zeta omegaN s + omegaN^2)(s + p3), real or complex pair alike
  const c2 = 2 * zeta * omegaN + integralPole;
  const c1 = omegaN * omegaN + 2 * zeta * omegaN * integralPole;
  const c0 = omegaN * omegaN * integralPole;
  return {K: gainsForPolynomial(mass, lam, c2, c1, c0), poles};
}

/** The pair -zeta omegaN +- omegaN sqrt(zeta^2 - 1) and the real pole -integralPole, as {re, im}. */
export function pairPoles(omegaN, zeta, integralPole) {
  const d = zeta * zeta - 1;
  const pair = d >= 0
    ? [{re: -zeta * omegaN + omegaN * Math.sqrt(d), im: 0}, {re: -zeta * omegaN - omegaN * Math.sqrt(d), im: 0}]
    : [{re: -zeta * omegaN, im: omegaN * Math.sqrt(-d)}, {re: -zeta * omegaN, im: -omegaN * Math.sqrt(-d)}];
  return [...pair, {re: -integralPole, im: 0}];
}

/** LQR on the augmented model with Q = diag(qDepth, qSpeed, qIntegral), R > 0 (rovlib.lqr, control.lqr).
 *
 *  For one input the stabilizing Riccati solution is fixed by its closed-loop polynomial Dc(s), the stable
 *  spectral factor of Dc(s) Dc(-s) = D(s) D(-s) + N(-s)' Q N(s) / R, with D(s) = s (s + lam)^2 and
 *  N(s) = adj(sI - A) B = [s, s^2, -1]/m. Matching powers of s^2 (rho = 1/(R m^2)):
 *    c0^2 = rho qIntegral,  c2^2 - 2 c1 = 2 lam^2 + rho qSpeed,  c1^2 - 2 c2 c0 = lam^4 + rho qDepth.
 *  With c2 = sqrt(2 c1 + a), g(c1) = c1^2 - 2 c0 sqrt(2 c1 + a) - b is convex with g(0) < 0: its one positive
 *  root is found by Newton's method from the right, where it converges monotonically. Then K = R^-1 B' P;
 *  `riccati` gives P for a check of the residual. Throws RangeError when qIntegral = 0: the integrator, a pole at
 *  0 the cost does not see, cannot be stabilized. */
export function lqr(mass, lam, qDepth, qSpeed, qIntegral, R) {
  if (!(R > 0)) throw new RangeError(`R must be > 0 [1/N^2]; got ${R}`);
  if (!(qDepth >= 0 && qSpeed >= 0 && qIntegral >= 0)) {
    throw new RangeError("Q must be positive semidefinite (its diagonal >= 0)");
  }
  const rho = 1 / (R * mass * mass);
  const c0 = Math.sqrt(rho * qIntegral);
  if (!(c0 > 0)) {
    throw new RangeError(`Q, R: no stabilizing LQR solution for Q = diag(${qDepth}, ${qSpeed}, ${qIntegral}), ` +
      `R = ${R}; weight the integral state (Q[2, 2] > 0)`);
  }
  const a = 2 * lam * lam + rho * qSpeed, b = lam ** 4 + rho * qDepth;
  const g = c1 => c1 * c1 - 2 * c0 * Math.sqrt(2 * c1 + a) - b;
  let c1 = Math.max(1e-300, Math.sqrt(b));
  while (g(c1) <= 0) c1 *= 2;
  for (let k = 0; k < 200; k++) {
    const root = Math.sqrt(2 * c1 + a);
    const step = g(c1) / (2 * c1 - 2 * c0 / root);
    c1 -= step;
    if (!(Math.abs(step) > 1e-15 * c1)) break;
  }
  const c2 = Math.sqrt(2 * c1 + a);
  return {K: gainsForPolynomial(mass, lam, c2, c1, c0)};
}

/** The augmented model (A, B) of the error loop. */
export function augmentedModel(mass, lam) {
  return {A: [[0, 1, 0], [-lam * lam, -2 * lam, 0], [-1, 0, 0]], B: [0, 1 / mass, 0]};
}

/** P solving (A - B K)' P + P (A - B K) + Q + K' R K = 0 (a Lyapunov equation: with the LQR gains it is the
 *  Riccati solution); for checks of `lqr` against the Riccati residual. Q is a 3x3 array. */
export function lyapunovCost(A, B, K, Q, R) {
  const n = 3, Acl = A.map((row, i) => row.map((a, j) => a - B[i] * K[j]));
  const pairs = [];
  for (let i = 0; i < n; i++) for (let j = i; j < n; j++) pairs.push([i, j]);
  const M = pairs.map(() => new Array(pairs.length).fill(0));
  const rhs = pairs.map(([i, j]) => -(Q[i][j] + K[i] * R * K[j]));
  pairs.forEach(([p, q], col) => {
    // E = e_p e_q' + e_q e_p' (once on the diagonal); row (i, j) of Acl' E + E Acl
    pairs.forEach(([i, j], row) => {
      let v = 0;
      const E = (r, c) => ((r === p && c === q) || (r === q && c === p)) ? 1 : 0;
      for (let k = 0; k < n; k++) v += Acl[k][i] * E(k, j) + E(i, k) * Acl[k][j];
      M[row][col] = v;
    });
  });
  const x = solveLinear(M, rhs);
  const P = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  pairs.forEach(([i, j], k) => { P[i][j] = x[k]; P[j][i] = x[k]; });
  return P;
}

function solveLinear(M, b) {
  const n = b.length, A = M.map((row, i) => [...row, b[i]]);
  for (let c = 0; c < n; c++) {
    let pivot = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(A[r][c]) > Math.abs(A[pivot][c])) pivot = r;
    [A[c], A[pivot]] = [A[pivot], A[c]];
    for (let r = c + 1; r < n; r++) {
      const f = A[r][c] / A[c][c];
      for (let k = c; k <= n; k++) A[r][k] -= f * A[c][k];
    }
  }
  const x = new Array(n).fill(0);
  for (let r = n - 1; r >= 0; r--) {
    let s = A[r][n];
    for (let k = r + 1; k < n; k++) s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
  return x;
}

/** Ziegler-Nichols PID (the classic table Kp = 1.2 T / (K L), Ti = 2 L, Td = L / 2) from the L, T, K that
 *  rovlib.ziegler_nichols identified on the error model (1/m)/(s + lam0)^2 (config.ziegler_nichols). The model
 *  and the reading's time grid scale with 1/lam, so at `lam` L and T are lam0/lam times, K (lam0/lam)^2 times
 *  the identified values. Returns {L, T, K, pid: {kp, ki, kd}}. */
export function zieglerNichols(identified, lam0, lam) {
  const s = lam0 / lam;
  const L = identified.L * s, T = identified.T * s, K = identified.K * s * s;
  const kp = 1.2 * T / (K * L);
  return {L, T, K, pid: {kp, ki: kp / (2 * L), kd: kp * (0.5 * L)}};
}

// --- poles and the run length -----------------------------------------------------------------------------------

/** Roots of a real monic polynomial [1, a2, a1, a0] (a cubic) or [1, a1, a0], as {re, im}. */
export function polynomialRoots(coefficients) {
  const c = coefficients;
  if (c.length === 3) return quadraticRoots(c[1], c[2]);
  if (c[3] === 0) return [...quadraticRoots(c[1], c[2]), {re: 0, im: 0}];
  const [, a2, a1, a0] = c;
  // one real root by Newton from the Cauchy bound downwards/upwards (the cubic is monotone beyond it)
  const f = x => ((x + a2) * x + a1) * x + a0, df = x => (3 * x + 2 * a2) * x + a1;
  const bound = 1 + Math.max(Math.abs(a2), Math.abs(a1), Math.abs(a0));
  let lo = -bound, hi = bound;
  for (let k = 0; k < 200; k++) {
    const mid = 0.5 * (lo + hi);
    if (f(mid) > 0) hi = mid; else lo = mid;
    if (hi - lo <= 1e-12 * Math.max(1, Math.abs(mid))) break;
  }
  let x = 0.5 * (lo + hi);
  for (let k = 0; k < 3; k++) { const d = df(x); if (d !== 0) x -= f(x) / d; }
  // deflate: (s - x)(s^2 + b1 s + b0)
  const b1 = a2 + x, b0 = Math.abs(x) > 1 ? -a0 / x : a1 + x * b1;
  return [{re: x, im: 0}, ...quadraticRoots(b1, b0)];
}

function quadraticRoots(b, c) {
  const d = b * b - 4 * c;
  if (d >= 0) {
    const q = -0.5 * (b + (b >= 0 ? 1 : -1) * Math.sqrt(d));
    const r1 = q, r2 = q !== 0 ? c / q : 0;
    return [{re: r1, im: 0}, {re: r2, im: 0}];
  }
  return [{re: -b / 2, im: Math.sqrt(-d) / 2}, {re: -b / 2, im: -Math.sqrt(-d) / 2}];
}

/** Length of the run [s] by the rule rovlib writes (config.run_length: time_constants, travel_factor, ladder):
 *  time_constants over the slowest pole's speed (lam when a pole has Re >= 0) plus travel_factor times the
 *  full-thrust travel time |step| / terminal speed, rounded up the ladder (its last rung at most). */
export function runLength(rule, poles, step, vehicle, lam) {
  const travel = rule.travel_factor * Math.abs(step) / Math.sqrt(vehicle.thrust_max / vehicle.drag);
  const stable = poles.every(p => p.re < 0);
  const slowest = stable ? Math.min(...poles.map(p => -p.re)) : lam;
  const wanted = rule.time_constants / slowest + travel;
  return rule.ladder.find(t => t >= wanted) ?? rule.ladder[rule.ladder.length - 1];
}

// --- simulation ---------------------------------------------------------------------------------------------------

// Dormand-Prince 5(4) coefficients (Hairer, Norsett & Wanner), first same as last.
const C = [0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1];
const A = [[], [1 / 5], [3 / 40, 9 / 40], [44 / 45, -56 / 15, 32 / 9],
  [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
  [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
  [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]];
const E = [71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40];

/** Advance the three states `y` (in place) from `time` to `target` [s] by adaptive Dormand-Prince 5(4) steps
 *  with error control at `control.rtol`, `control.atol`; the last step is shortened to end on `target`.
 *  `rhs(t, y, out)` writes the derivatives; `k[0]` holds them at (time, y) on entry and at (target, y) on return
 *  (first same as last). `control` carries the step size `h` [s] and the counts `steps` and `calls` from one call
 *  to the next, and a scratch array `stage`. Returns `target`. */
function dormandPrince(rhs, y, k, time, target, control) {
  const {rtol, atol, stage} = control;
  let h = control.h;
  while (time < target) {
    const last = time + h >= target * (1 - 1e-14) || time + h >= target;
    const hs = last ? target - time : h;
    for (let s = 1; s < 7; s++) {
      for (let j = 0; j < 3; j++) {
        let acc = y[j];
        const a = A[s];
        for (let q = 0; q < s; q++) acc += hs * a[q] * k[q][j];
        stage[j] = acc;
      }
      rhs(time + C[s] * hs, stage, k[s]);
    }
    control.calls += 6;
    let err = 0;
    for (let j = 0; j < 3; j++) {
      let e = 0;
      for (let q = 0; q < 7; q++) e += E[q] * k[q][j];
      const scale = atol + rtol * Math.max(Math.abs(y[j]), Math.abs(stage[j]));
      err += (hs * e / scale) ** 2;
    }
    err = Math.sqrt(err / 3);
    if (!Number.isFinite(err)) throw new RangeError("the simulation produced non-finite values");
    const factor = err === 0 ? 5 : Math.min(5, Math.max(0.2, 0.9 * err ** -0.2));
    if (err <= 1) {
      time = last ? target : time + hs;
      y.set(stage); // the 7th stage is the 5th-order solution
      k[0].set(k[6]);
      control.steps++;
      // a step shortened to land on the target does not shrink the next one
      h = last && hs < h ? Math.max(h, hs * factor) : hs * factor;
    } else {
      h = hs * Math.max(0.2, factor);
    }
    if (control.steps > 5e6) throw new RangeError("the simulation needs too many steps");
  }
  control.h = h;
  return target;
}

/** Simulate a step of `step` [m] at t = 0 under `law` on `plant` ({mass, drag, thrust_max}) for `tFinal` [s],
 *  sampled every `dt` [s] (rovlib.simulate with a step reference, continuous time; `disturbance` is a constant
 *  force d [N] in m z'' + c z'|z'| + d = u, default none).
 *
 *  Adaptive Dormand-Prince 5(4) with error control at `rtol`, `atol`, every step ending on the output grid; a
 *  step across a saturation kink of the thrust or the w = 0 kink of the drag fails its error test and is
 *  retried shorter. Returns {t, z, w, u, u_cmd, r, integral} (Float64Arrays) and the number of RHS calls. */
export function simulate(plant, law, step, tFinal, dt, {rtol = 1e-10, atol = 1e-10, disturbance = 0} = {}) {
  const n = Math.round(tFinal / dt);
  const m = plant.mass, c = plant.drag, umax = plant.thrust_max, r = step;
  const {constant, c_hat, k_error, k_speed, k_integral, k_antiwindup} = law;
  const rhs = (time, y, out) => {
    const z = y[0], w = y[1];
    const drag = w * (w >= 0 ? w : -w);
    const uCmd = constant + c_hat * drag + k_error * (r - z) - k_speed * w + k_integral * y[2];
    const u = uCmd > umax ? umax : (uCmd < -umax ? -umax : uCmd);
    out[0] = w;
    out[1] = (u - c * drag - disturbance) / m;
    out[2] = (r - z) + k_antiwindup * (u - uCmd);
  };
  const t = new Float64Array(n + 1), z = new Float64Array(n + 1), w = new Float64Array(n + 1);
  const integral = new Float64Array(n + 1);
  const k = Array.from({length: 7}, () => new Float64Array(3));
  const y = new Float64Array(3);
  const control = {rtol, atol, h: Math.min(dt, 1e-3), steps: 0, calls: 1, stage: new Float64Array(3)};
  let time = 0;
  rhs(0, y, k[0]);
  for (let i = 1; i <= n; i++) {
    const target = i === n ? tFinal : i * tFinal / n;
    time = dormandPrince(rhs, y, k, time, target, control);
    t[i] = target; z[i] = y[0]; w[i] = y[1]; integral[i] = y[2];
  }
  const uCmd = new Float64Array(n + 1), u = new Float64Array(n + 1), ref = new Float64Array(n + 1).fill(r);
  const acceleration = new Float64Array(n + 1);
  for (let i = 0; i <= n; i++) {
    uCmd[i] = constant + c_hat * w[i] * Math.abs(w[i]) + k_error * (r - z[i]) - k_speed * w[i]
      + k_integral * integral[i];
    u[i] = Math.min(Math.max(uCmd[i], -umax), umax);
    acceleration[i] = (u[i] - c * w[i] * Math.abs(w[i]) - disturbance) / m;
    if (!Number.isFinite(uCmd[i]) || !Number.isFinite(z[i])) {
      throw new RangeError("the simulation produced non-finite values");
    }
  }
  return {t, z, w, u, u_cmd: uCmd, r: ref, integral, acceleration, calls: control.calls, steps: control.steps};
}

// --- metrics and the specification ---------------------------------------------------------------------------------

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

const digits = (x, n = 3) => (Number.isFinite(x) ? String(Number(x.toPrecision(n))) : String(x));

/** rovlib.Specification.violations: one {clause, value, limit, message} per broken clause, in the order of
 *  `spec.clauses` (config.specification: rovlib.Clause's values and the limits); [] when `spec` is met. The
 *  speed limit is the plant's. A missing metric (null, NaN) breaks its clause. Readers read `clause`; the
 *  message is for people. */
export function violations(spec, metrics, vehicle) {
  const m = metrics, missing = x => x === null || Number.isNaN(x);
  const checks = {
    "overshoot": [!(m.overshoot_pct <= spec.overshoot_max_pct), m.overshoot_pct, spec.overshoot_max_pct,
      () => `overshoot ${digits(m.overshoot_pct)} % > ${spec.overshoot_max_pct} %`],
    "speed": [!(m.peak_speed <= vehicle.speed_max), m.peak_speed, vehicle.speed_max,
      () => `speed: peak ${digits(m.peak_speed, 4)} m/s > limit ${vehicle.speed_max} m/s`],
    "saturation": [missing(m.saturated_fraction) || missing(m.peak_thrust) ||
      (!spec.allow_saturation && m.saturated_fraction > 0), m.saturated_fraction, 0,
    () => `saturation: thrust saturated ${digits(100 * m.saturated_fraction)} % of the run ` +
      `(limit ${digits(vehicle.thrust_max)} N)`],
    "steady-state error": [!(Math.abs(m.steady_state_error) <= spec.error_max), m.steady_state_error,
      spec.error_max, () => `steady-state error ${digits(m.steady_state_error)} m, |error| > ${spec.error_max} m`],
    "settling": [missing(m.settling_time), m.settling_time, spec.hold,
      () => `settling: not within the ${100 * spec.band} % band by the end of the run`],
  };
  return spec.clauses.filter(clause => checks[clause][0]).map(clause => {
    const [, value, limit, message] = checks[clause];
    return {clause, value, limit, message: message()};
  });
}

// --- the step labs ----------------------------------------------------------------------------------------------

export function formatPole(p) {
  const g = x => Number(x.toPrecision(3)).toString().replace("-", "\u2212");
  if (Math.abs(p.im) < 1e-12 * Math.max(1, Math.abs(p.re))) return g(p.re);
  return `${g(p.re)} ${p.im < 0 ? "\u2212" : "+"} ${g(Math.abs(p.im))}j`;
}

/** The response as rovlib measures it: with its accelerations when config.speed_between_samples, else without. */
export function measured(config, response) {
  return config.speed_between_samples ? response : {...response, acceleration: null, acceleration_before: null};
}

/** The designs of the labs by config.labs[lab].design: values (physical, by parameter name) and the lab's
 *  config -> {law, lam, model, summary fields}. Each throws RangeError for an infeasible setting. */
export const DESIGNS = {
  flc(values, model) {
    return {lam: values.lam, gains: {kp: 0, kd: 0, ki: 0}};
  },
  pid(values, model, lab, config) {
    const gains = {kp: values.kp, kd: values.kd, ki: values.ki};
    for (const [name, unit] of [["kp", "N/m"], ["ki", "N/(m s)"], ["kd", "N s/m"]]) {
      if (!(gains[name] >= 0)) throw new RangeError(`${name} must be >= 0 [${unit}]; got ${gains[name]}`);
    }
    const zn = zieglerNichols(config.ziegler_nichols.identified[model.name], config.ziegler_nichols.lam, values.lam);
    return {lam: values.lam, gains, antiWindup: !!values.anti_windup, zieglerNichols: zn};
  },
  pole_placement(values, model, lab) {
    const {K, poles} = polePlacement(model.mass, lab.lam, values.omega_n, values.zeta, values.integral_pole);
    return {lam: lab.lam, gains: stateFeedbackGains(K), K, placed: poles};
  },
  lqr(values, model, lab) {
    const {K} = lqr(model.mass, lab.lam, values.q_depth, values.q_speed, values.q_integral, values.R);
    return {lam: lab.lam, gains: stateFeedbackGains(K), K};
  },
};

/** Run one lab at `values` (physical, by the Python labs' keyword names): design, run length, simulate, measure.
 *  Returns {design, law, poles, tFinal, response, metrics, violations, meets, message}; for an infeasible setting
 *  response and metrics are null and message says why. */
/** Labs whose numerics live in a module of their own (weblab/open_loop.js), by config.labs[lab].design: each
 *  registers (config, lab, values) -> result here, and runLab calls it. */
export const LAB_RUNNERS = {};

export function runLab(config, labName, values) {
  const lab = config.labs[labName];
  const vehicle = config.vehicles[values.vehicle];
  if (!vehicle) throw new RangeError(`vehicle must be one of ${Object.keys(config.vehicles).join(", ")}`);
  if (LAB_RUNNERS[lab.design]) return LAB_RUNNERS[lab.design](config, lab, values);
  if (lab.design === "two_dof") return runTwoDof(config, lab, values);
  if (lab.design === "minimum_time") return runMinimumTime(config, lab, values);
  if (lab.design === "robustness") return runRobustness(config, lab, values);
  if (lab.design === "sliding_mode") return runSlidingMode(config, lab, values);
  if (lab.design === "real_vehicle") return runRealVehicle(config, lab, values);
  if (lab.design === "comparison") return runComparison(config, lab, values);
  let design;
  try {
    design = DESIGNS[lab.design](values, vehicle, lab, config);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {design: null, law: null, poles: null, tFinal: null, response: null, metrics: null, violations: [],
      meets: false, message: `Infeasible setting: ${err.message}.`};
  }
  const law = lawCoefficients(vehicle, design.lam, design.gains, design.antiWindup);
  const poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = runLength(config.run_length, poles, values.step, vehicle, design.lam);
  let message = "";
  if (poles.some(p => p.re >= 0)) {
    message = `Unstable linear loop: closed-loop poles ${poles.map(formatPole).join(", ")} (Re \u2265 0). ` +
      "The figure shows the saturated nonlinear simulation.";
  }
  let response;
  try {
    response = simulate(vehicle, law, values.step, tFinal, config.dt, config.solver);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {design, law, poles, tFinal, response: null, metrics: null, violations: [], meets: false,
      message: `${message} Simulation failed: ${err.message}`.trim()};
  }
  const metrics = stepMetrics(measured(config, response), vehicle, config.specification.band);
  const unmet = violations(config.specification, metrics, vehicle);
  return {design, law, poles, tFinal, response, metrics, violations: unmet, meets: unmet.length === 0, message};
}

// --- the 2-DOF lab: the minimum-time move with margins, fed forward -------------------------------------------------
// rovlib.optimal.minimum_time and rovlib.twodof.shaped_move. Under full thrust from rest the heave equation gives
// z' = v tanh(k t), z = (m/c) log cosh(k t), with v = sqrt(thrust/c), k = c v/m; braking from w0 (thrust and drag
// both oppose the motion) z' = v tan(atan(w0/v) - k t), which stops after atan(w0/v)/k having covered
// (m/2c) log(1 + w0^2/v^2).

function logCosh(x) {
  const a = Math.abs(x);
  return a + Math.log1p(Math.exp(-2 * a)) - Math.log(2);
}

/** The time-optimal rest-to-rest move over `distance` [m] > 0: full thrust, a cruise at speed_max when the arcs
 *  leave room for one (bang-cruise-bang), full reverse thrust. `model` ({mass, drag, thrust_max, speed_max})
 *  bounds the accelerating arc and the cruise, `brakeModel` ({mass, drag, thrust_max}) the braking arc (default
 *  `model`). Returns {model, brake, distance, duration, accelerate_time, cruise_time, brake_time, peak_speed,
 *  kind}. Throws RangeError for a distance that is not a finite number > 0. */
export function minimumTime(model, distance, brakeModel = model) {
  if (!(Number.isFinite(distance) && distance > 0)) {
    throw new RangeError(`distance must be a finite number > 0 [m]; got ${distance}`);
  }
  const a = model, b = brakeModel;
  const vA = Math.sqrt(a.thrust_max / a.drag), kA = a.drag * vA / a.mass;
  const vB = Math.sqrt(b.thrust_max / b.drag), kB = b.drag * vB / b.mass;
  const braking = speed => b.mass / (2 * b.drag) * Math.log1p((speed / vB) ** 2);
  const move = (accelerate, cruise, peak) => {
    const brake = Math.atan(peak / vB) / kB;
    return {model: a, brake: b, distance, duration: accelerate + cruise + brake, accelerate_time: accelerate,
      cruise_time: cruise, brake_time: brake, peak_speed: peak,
      kind: cruise > 0 ? "bang-cruise-bang" : "bang-bang"};
  };
  const speed = a.speed_max;
  if (speed < vA) {
    const y = Math.atanh(speed / vA);
    const arcs = a.mass / a.drag * logCosh(y) + braking(speed);
    if (arcs <= distance) return move(y / kA, (distance - arcs) / speed, speed);
  }
  // bang-bang: the accelerating arc's y = k t1 where it meets the braking arc (the gap grows with y)
  const gap = y => a.mass / a.drag * logCosh(y) + braking(vA * Math.tanh(y)) - distance;
  let lo = 0, hi = distance * a.drag / a.mass + Math.log(2) + 1;
  for (let k = 0; k < 200 && hi - lo > 1e-15 + 4 * Number.EPSILON * lo; k++) {
    const mid = 0.5 * (lo + hi);
    if (gap(mid) > 0) hi = mid; else lo = mid;
  }
  const y = 0.5 * (lo + hi);
  return move(y / kA, 0, vA * Math.tanh(y));
}

/** The move's phase at time t [s]: 0 at rest before, 1 accelerating, 2 cruising, 3 braking, 4 at rest after. */
export function movePhase(move, t) {
  if (t < 0) return 0;
  if (t >= move.duration) return 4;
  if (t < move.accelerate_time) return 1;
  return t < move.accelerate_time + move.cruise_time ? 2 : 3;
}

/** Depth [m], speed [m/s], acceleration [m/s^2] and thrust [N] of the move at t [s], on the arc of `phase`
 *  (default the phase at t; the simulation holds one arc over each interval between breaks). */
export function movePoint(move, t, phase = movePhase(move, t)) {
  const a = move.model, b = move.brake;
  if (phase === 0) return [0, 0, 0, 0];
  if (phase === 4) return [move.distance, 0, 0, 0];
  const vA = Math.sqrt(a.thrust_max / a.drag), kA = a.drag * vA / a.mass;
  if (phase === 1) {
    const speed = vA * Math.tanh(kA * t);
    return [a.mass / a.drag * logCosh(kA * t), speed, (a.thrust_max - a.drag * speed * speed) / a.mass,
      a.thrust_max];
  }
  const accelerated = a.mass / a.drag * logCosh(kA * move.accelerate_time);
  const cruiseEnd = move.accelerate_time + move.cruise_time;
  if (phase === 2) {
    return [accelerated + move.peak_speed * (t - move.accelerate_time), move.peak_speed, 0,
      a.drag * move.peak_speed ** 2];
  }
  const vB = Math.sqrt(b.thrust_max / b.drag), kB = b.drag * vB / b.mass;
  const theta0 = Math.atan(move.peak_speed / vB), theta = theta0 - kB * (t - cruiseEnd);
  const speed = vB * Math.tan(theta);
  const depth = accelerated + move.peak_speed * move.cruise_time + b.mass / b.drag *
    Math.log(Math.cos(theta) / Math.cos(theta0));
  return [depth, speed, -(b.thrust_max + b.drag * speed * speed) / b.mass, -b.thrust_max];
}

/** The times where the move's acceleration jumps [s]: 0, the ends of its arcs, its end (rovlib's breaks). */
export function moveBreaks(move) {
  const ends = [...new Set([move.accelerate_time, move.accelerate_time + move.cruise_time])].sort((x, y) => x - y);
  return [0, ...ends, move.duration];
}

/** The plants whose mass and drag differ from `vehicle`'s by the given factors, mass varying slowest
 *  (rovlib.mismatched_plants), each {name, mass, drag, thrust_max, speed_max, mass_factor, drag_factor}. */
export function mismatchedPlants(vehicle, massFactors, dragFactors) {
  return massFactors.flatMap(km => dragFactors.map(kc => ({
    name: `${vehicle.name} (m x${km}, c x${kc})`, mass: km * vehicle.mass, drag: kc * vehicle.drag,
    thrust_max: vehicle.thrust_max, speed_max: vehicle.speed_max, mass_factor: km, drag_factor: kc})));
}

function checkMargin(name, value) {
  if (!(Number.isFinite(value) && value >= 0 && value < 1)) {
    throw new RangeError(`${name} must be a finite number in [0, 1) (fraction of the limit); got ${value}`);
  }
  return value;
}

/** The fastest move that keeps the margins (fractions in [0, 1) of thrust_max and speed_max) for every plant
 *  of `plants` (default the vehicle alone): time-optimal for (max mass, max drag) while it accelerates and
 *  cruises, for (max mass, min drag) while it brakes (rovlib.twodof.shaped_move). */
export function shapedMove(vehicle, distance, thrustMargin, speedMargin, plants = [vehicle]) {
  checkMargin("thrust_margin", thrustMargin);
  checkMargin("speed_margin", speedMargin);
  const thrust = (1 - thrustMargin) * vehicle.thrust_max, speed = (1 - speedMargin) * vehicle.speed_max;
  const mass = Math.max(...plants.map(p => p.mass));
  const accelerate = {mass, drag: Math.max(...plants.map(p => p.drag)), thrust_max: thrust, speed_max: speed};
  const brake = {mass, drag: Math.min(...plants.map(p => p.drag)), thrust_max: thrust, speed_max: speed};
  return minimumTime(accelerate, distance, brake);
}

/** rovlib's output grid of a continuous-time run: 0, dt, 2 dt, ... and t_final (simulation._grid), with the
 *  `breaks` inside the run added as samples, those within rovlib's eps of a sample being that sample
 *  (simulation._with_breaks). */
export function outputGrid(tFinal, dt, breaks = []) {
  const n = Math.round(tFinal / dt);
  let grid;
  if (Math.abs(n * dt - tFinal) < 1e-9 * tFinal) {
    grid = Array.from({length: n + 1}, (_, i) => i * tFinal / n);
  } else {
    const count = Math.ceil(tFinal / dt);
    grid = [...Array.from({length: count}, (_, i) => i * dt).filter(t => t < tFinal), tFinal];
  }
  const eps = Math.max(1e-9 * dt, 1e-12 * tFinal);
  const off = breaks.filter(b => b > 0 && b < tFinal && grid.every(t => Math.abs(t - b) >= eps));
  return Float64Array.from([...grid, ...off].sort((x, y) => x - y));
}

/** Simulate `plant` under `law` following the shaped `move` as reference (r, r', r'' fed forward) for `tFinal`
 *  [s], sampled on rovlib's grid for `dt` [s] (rovlib.simulate with the move's Reference). Dormand-Prince 5(4)
 *  at `rtol`, `atol`; every step ends on the grid and on the move's breaks, and each interval between breaks
 *  holds one arc of the move, so no step straddles a jump of r''; `disturbance` as in `simulate`. Returns
 *  {t, z, w, u, u_cmd, r, integral}. */
export function simulateMove(plant, law, move, tFinal, dt, {rtol = 1e-10, atol = 1e-10, disturbance = 0} = {}) {
  const m = plant.mass, c = plant.drag, umax = plant.thrust_max;
  const {constant, c_hat, m_hat, k_error, k_speed, k_integral, k_antiwindup} = law;
  const command = (z, w, integral, p) => constant + c_hat * w * Math.abs(w) + m_hat * p[2] + k_error * (p[0] - z)
    + k_speed * (p[1] - w) + k_integral * integral;
  let phase = 0;
  const rhs = (time, y, out) => {
    const p = movePoint(move, time, phase), z = y[0], w = y[1];
    const uCmd = command(z, w, y[2], p);
    const u = uCmd > umax ? umax : (uCmd < -umax ? -umax : uCmd);
    out[0] = w;
    out[1] = (u - c * w * Math.abs(w) - disturbance) / m;
    out[2] = (p[0] - z) + k_antiwindup * (u - uCmd);
  };
  const grid = outputGrid(tFinal, dt, moveBreaks(move)), n = grid.length;
  const edges = [...moveBreaks(move).filter(b => b > 0 && b < tFinal), tFinal];
  const z = new Float64Array(n), w = new Float64Array(n), integral = new Float64Array(n);
  const k = Array.from({length: 7}, () => new Float64Array(3));
  const y = new Float64Array(3);
  const control = {rtol, atol, h: Math.min(dt, 1e-3), steps: 0, calls: 1, stage: new Float64Array(3)};
  let time = 0, next = 1, edge = 0;
  phase = movePhase(move, 0.5 * edges[0]);
  rhs(0, y, k[0]);
  while (next < n) {
    const target = Math.min(grid[next], edges[edge]);
    time = dormandPrince(rhs, y, k, time, target, control);
    if (target === grid[next]) {
      z[next] = y[0]; w[next] = y[1]; integral[next] = y[2];
      next++;
    }
    if (target === edges[edge] && edge < edges.length - 1) {
      edge++;
      phase = movePhase(move, 0.5 * (edges[edge - 1] + edges[edge]));
      rhs(time, y, k[0]);
    }
  }
  const uCmd = new Float64Array(n), u = new Float64Array(n), r = new Float64Array(n);
  const acceleration = new Float64Array(n), before = new Float64Array(n);
  const breaks = moveBreaks(move);
  const accelerationOn = (i, p) => {
    const thrust = Math.min(Math.max(command(z[i], w[i], integral[i], p), -umax), umax);
    return (thrust - c * w[i] * Math.abs(w[i]) - disturbance) / m;
  };
  for (let i = 0; i < n; i++) {
    const p = movePoint(move, grid[i]);
    r[i] = p[0];
    uCmd[i] = command(z[i], w[i], integral[i], p);
    u[i] = Math.min(Math.max(uCmd[i], -umax), umax);
    acceleration[i] = (u[i] - c * w[i] * Math.abs(w[i]) - disturbance) / m;
    // at a break r'' jumps: the left limit of z'' is on the arc that ends there (rovlib's acceleration_before)
    const at = breaks.indexOf(grid[i]);
    before[i] = at > 0 ? accelerationOn(i, movePoint(move, grid[i], movePhase(move,
      0.5 * (breaks[at - 1] + grid[i])))) : acceleration[i];
    if (!Number.isFinite(uCmd[i]) || !Number.isFinite(z[i])) {
      throw new RangeError("the simulation produced non-finite values");
    }
  }
  acceleration[n - 1] = before[n - 1];
  return {t: grid, z, w, u, u_cmd: uCmd, r, integral, acceleration, acceleration_before: before, breaks,
    calls: control.calls, steps: control.steps};
}

/** The 2-DOF lab (rovlib.labs.settings.TWO_DOF_LAB) at `values`: the shaped move (for the nominal plant, or for
 *  the nine mismatched plants when values.robust), the FLC with its slow integral, run on the nominal plant and
 *  on values.mismatch, measured and judged. Returns runLab's fields with responses, plantMetrics,
 *  plantViolations, labels, move and minimumTime; meets is true when both runs meet the specification. */
export function runTwoDof(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.two_dof;
  const plants = mismatchedPlants(vehicle, rule.mass_factors, rule.drag_factors);
  const index = lab.parameters.find(p => p.name === "mismatch").options.indexOf(values.mismatch);
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message});
  if (index < 0) return empty(`Infeasible setting: mismatch must be one of the nine plants; got ${values.mismatch}.`);
  if (!(values.lam > 0)) return empty(`Infeasible setting: lam must be a finite number > 0 [1/s]; got ${values.lam}.`);
  let move, minimum;
  try {
    move = shapedMove(vehicle, values.step, values.thrust_margin, values.speed_margin,
      values.robust ? plants : [vehicle]);
    minimum = minimumTime(vehicle, values.step).duration;
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const gains = {kp: 0, kd: 0, ki: rule.integral_ratio * vehicle.mass * values.lam ** 3};
  const law = lawCoefficients(vehicle, values.lam, gains);
  const poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = move.duration + rule.run_time_constants / values.lam;
  const runs = [vehicle, plants[index]];
  const labels = ["nominal plant", `mismatch ${values.mismatch}`];
  let responses;
  try {
    responses = runs.map(p => simulateMove(p, law, move, tFinal, rule.dt, config.solver));
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law, poles, tFinal};
  }
  const plantMetrics = responses.map((r, i) => stepMetrics(measured(config, r), runs[i], config.specification.band));
  const plantViolations = plantMetrics.map((m, i) => violations(config.specification, m, runs[i]));
  const design = {lam: values.lam, gains, move, minimumTime: minimum, plants: runs, labels, robust: !!values.robust};
  return {design, law, poles, tFinal, response: responses[0], metrics: plantMetrics[0], responses, plantMetrics,
    plantViolations, violations: plantViolations[0], meets: plantViolations.every(v => v.length === 0),
    message: "", move, minimumTime: minimum, labels, plants: runs};
}

// === the one loop: a sampled controller with pluggable parts (rovlib.simulation._sampled, rovlib.parts) ==========
// rovlib.simulate with a sample_time: at each sample k the sensor reads the depth plus the seeded noise rovlib drew
// (written into the configuration), an estimator may replace depth and speed (rovlib.KalmanSpeed,
// rovlib.DifferenceSpeed), the law gives the command, the thruster (rovlib.Thruster) turns it into a target thrust
// (deadband, limit) that a first-order lag may follow, the plant is advanced exactly over the hold, and the law's
// integral by forward Euler. A law is {thrustCommand(z, w, integral, r, rDot, rDdot), integralRate(z, w,
// integral, r, uCmd, u)}, as rovlib.parts.Law; a reference is {at(t) -> [r, r', r''], breaks, finalDepth}.

function logCoshRatio(x1, x0) {
  return x1 - x0 + Math.log1p(Math.exp(-2 * x1)) - Math.log1p(Math.exp(-2 * x0));
}

function logSinhRatio(x1, x0) {
  return x1 - x0 + Math.log(Math.expm1(-2 * x1) / Math.expm1(-2 * x0));
}

/** The exact solution of m w' = F - c w|w| over a hold of length h [s] with F constant [N] (rovlib's
 *  simulation._heave_step): returns [depth change [m], final speed [m/s]]. */
export function heaveStep(w0, force, mass, drag, h) {
  let sign = 1;
  if (force < 0) { sign = -1; w0 = -w0; force = -force; }
  const v = Math.sqrt(force / drag);
  if (v <= 1e-8 * Math.abs(w0) || force === 0) {
    if (w0 === 0) return [0, 0];
    const k = drag * Math.abs(w0) / mass;
    return [sign * Math.sign(w0) * mass / drag * Math.log1p(k * h), sign * w0 / (1 + k * h)];
  }
  const a = drag * v / mass, scale = mass / drag;
  let dz = 0;
  if (w0 < 0) {
    const toStop = Math.atan2(-w0, v), psi = Math.atan2(v, -w0);
    if (a * h <= toStop) {
      const left = toStop - a * h;
      const w = left < 0.25 * Math.PI ? -v * Math.tan(left) : -v / Math.tan(psi + a * h);
      return [sign * scale * Math.log(Math.sin(psi) / Math.sin(psi + a * h)), sign * w];
    }
    dz = scale * Math.log(Math.sin(psi));
    h -= toStop / a;
    w0 = 0;
  }
  if (w0 < v) {
    const phi = Math.atanh(w0 / v);
    return [sign * (dz + scale * logCoshRatio(phi + a * h, phi)), sign * v * Math.tanh(phi + a * h)];
  }
  if (w0 > v) {
    const phi = Math.atanh(v / w0);
    return [sign * (dz + scale * logSinhRatio(phi + a * h, phi)), sign * v / Math.tanh(phi + a * h)];
  }
  return [sign * (dz + v * h), sign * v];
}

/** The thrust a command asks of the thruster {deadband [N], lag [s], substeps}: the deadband, then the limit
 *  (rovlib.Thruster.target). */
export function thrusterTarget(actuator, uCmd, umax) {
  const d = actuator.deadband;
  if (d) uCmd = Math.abs(uCmd) <= d ? 0 : uCmd - Math.sign(uCmd) * d;
  return uCmd > umax ? umax : (uCmd < -umax ? -umax : uCmd);
}

/** A fresh estimator for one run of `sensor` ({estimator: "measured" | "difference" | "kalman", filter, drag}),
 *  or null when the law reads the noisy depth and the true speed (rovlib.Sensor.estimator). The Kalman filter is
 *  {A, B, gain} as rovlib.digital.speed_filter designs it (written into the configuration). */
export function estimatorFor(sensor, sampleTime) {
  if (!sensor || !sensor.estimator || sensor.estimator === "measured") return null;
  if (sensor.estimator === "difference") {
    let previous = 0;
    return (k, depth) => {
      const rate = k ? (depth - previous) / sampleTime : 0;
      previous = depth;
      return [depth, rate];
    };
  }
  if (sensor.estimator === "kalman") {
    const [[a00, a01], [a10, a11]] = sensor.filter.A, [b0, b1] = sensor.filter.B, [g0, g1] = sensor.filter.gain;
    const drag = sensor.drag || 0;
    let z = 0, w = 0;
    return (k, depth, speed, thrust) => {
      if (k) {
        const force = thrust - drag * w * Math.abs(w);
        [z, w] = [a00 * z + a01 * w + b0 * force, a10 * z + a11 * w + b1 * force];
      }
      const innovation = depth - z;
      z += g0 * innovation;
      w += g1 * innovation;
      return [z, w];
    };
  }
  throw new RangeError(`sensor.estimator must be measured, difference or kalman; got ${sensor.estimator}`);
}

/** The law of rovlib.LawCoefficients (lawCoefficients) as a rovlib.parts.Law. */
export function coefficientLaw(law) {
  const {constant, c_hat, m_hat, k_error, k_speed, k_integral, k_antiwindup} = law;
  return {
    thrustCommand: (z, w, integral, r, rDot, rDdot) => constant + c_hat * w * (w >= 0 ? w : -w) + m_hat * rDdot
      + k_error * (r - z) + k_speed * (rDot - w) + k_integral * integral,
    integralRate: (z, w, integral, r, uCmd, u) => (r - z) + k_antiwindup * (u - uCmd),
  };
}

/** A step to `depth` [m] at t = 0 (rovlib.step). */
export function stepReference(depth) {
  return {at: () => [depth, 0, 0], breaks: [0], finalDepth: depth};
}

/** The shaped move as a reference with r' and r'' (rovlib.MinimumTimeMove.as_reference). */
export function moveReference(move) {
  return {at: t => movePoint(move, t), breaks: moveBreaks(move), finalDepth: move.distance};
}

/** rovlib.simulate(plant, law, reference, tFinal, sample_time, sensor, actuator) with a constant disturbance:
 *  the one sampled loop. `options.noise` is the depth noise at each sample [m] (rovlib.Sensor.depth_noise; at
 *  least as many values as samples, or null for none), `options.sensor` the estimator (estimatorFor),
 *  `options.actuator` {deadband, lag, substeps} (default ideal), `options.disturbance` d [N]. Returns {t, z, w,
 *  u, u_cmd, r, z_measured, w_measured, integral, acceleration, acceleration_before, breaks}: the samples
 *  k sampleTime <= tFinal, the thrust delivered at each, z'' just after and just before each sample. */
export function simulateSampled(plant, law, reference, tFinal, sampleTime, options = {}) {
  const {noise = null, sensor = null, actuator = {deadband: 0, lag: 0, substeps: 10}, disturbance = 0} = options;
  if (!(sampleTime > 0) || !(sampleTime <= tFinal / 20)) {
    throw new RangeError(`sample_time must be > 0 and <= t_final/20 = ${tFinal / 20} s; got ${sampleTime}`);
  }
  const m = plant.mass, c = plant.drag, umax = plant.thrust_max;
  const n = Math.floor(tFinal / sampleTime * (1 + 1e-12)) + 1;
  if (noise && noise.length < n) throw new RangeError(`noise: ${noise.length} samples for a run of ${n}`);
  const estimate = estimatorFor(sensor, sampleTime);
  const ideal = !actuator.deadband && !actuator.lag, lag = actuator.lag || 0;
  const substeps = actuator.substeps || 10, hSub = sampleTime / substeps;
  const decay = lag ? Math.exp(-hSub / lag) : 0, meanFraction = lag ? 1 - lag / hSub * (1 - decay) : 0;
  const t = new Float64Array(n), z = new Float64Array(n), w = new Float64Array(n), u = new Float64Array(n);
  const uCmd = new Float64Array(n), r = new Float64Array(n), zUsed = new Float64Array(n);
  const wUsed = new Float64Array(n), integral = new Float64Array(n), thrustEnd = new Float64Array(n);
  let zk = 0, wk = 0, ik = 0, thrust = 0, previous = 0;
  for (let k = 0; k < n; k++) {
    const time = sampleTime * k, [rk, rDot, rDdot] = reference.at(time);
    t[k] = time; r[k] = rk; z[k] = zk; w[k] = wk; integral[k] = ik;
    const depth = zk + (noise ? noise[k] : 0);
    let used = [depth, wk];
    if (estimate) used = estimate(k, depth, wk, previous);
    zUsed[k] = used[0]; wUsed[k] = used[1];
    const command = law.thrustCommand(used[0], used[1], ik, rk, rDot, rDdot);
    uCmd[k] = command;
    previous = command > umax ? umax : (command < -umax ? -umax : command);
    const target = ideal ? previous : thrusterTarget(actuator, command, umax);
    if (!lag) thrust = target;
    u[k] = thrust;
    if (k + 1 === n) break;
    if (!lag) {
      const [dz, w1] = heaveStep(wk, target - disturbance, m, c, sampleTime);
      zk += dz; wk = w1;
    } else {
      for (let s = 0; s < substeps; s++) {
        const [dz, w1] = heaveStep(wk, thrust + (target - thrust) * meanFraction - disturbance, m, c, hSub);
        zk += dz; wk = w1;
        thrust = target + (thrust - target) * decay;
      }
    }
    thrustEnd[k] = thrust;
    ik += sampleTime * law.integralRate(used[0], used[1], ik, rk, command, previous);
    if (!Number.isFinite(zk) || !Number.isFinite(wk) || !Number.isFinite(ik) || !Number.isFinite(command)) {
      throw new RangeError("the simulation produced non-finite values; the loop is probably unstable");
    }
  }
  const after = new Float64Array(n), before = new Float64Array(n);
  for (let k = 0; k < n; k++) after[k] = (u[k] - c * w[k] * Math.abs(w[k]) - disturbance) / m;
  before[0] = after[0];
  for (let k = 1; k < n; k++) before[k] = (thrustEnd[k - 1] - c * w[k] * Math.abs(w[k]) - disturbance) / m;
  after[n - 1] = before[n - 1];
  return {t, z, w, u, u_cmd: uCmd, r, z_measured: zUsed, w_measured: wUsed, integral, acceleration: after,
    acceleration_before: before, breaks: reference.breaks};
}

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

// --- the sliding mode law (rovlib.smc.SlidingMode) ------------------------------------------------------------------

/** The lab's sliding mode controller (rovlib.labs.settings.smc_controller, rovlib.smc.sliding_mode's cruise
 *  rule): lam [1/s], gain K0 = D + eta m_max [N], boundary layer phi [m/s], ranges 1 -+ spread, with `rule`
 *  {eta, integral_ratio} from the configuration. Returns {lam, cruise_speed, boundary_layer, c_hat, m_hat,
 *  drag_spread, mass_spread, floor, k_integral, mass_max, disturbance_max, ...}; throws RangeError for a setting
 *  rovlib refuses. */
export function smcController(vehicle, values, rule) {
  const {lam, gain, boundary_layer: layer, mass_spread: dm, drag_spread: dc} = values;
  if (!(lam > 0)) throw new RangeError(`lam must be a finite number > 0 [1/s]; got ${lam}`);
  if (!(layer > 0)) throw new RangeError(`boundary_layer must be a finite number > 0 [m/s]; got ${layer}`);
  for (const [name, x] of [["mass_spread", dm], ["drag_spread", dc]]) {
    if (!(x >= 0 && x <= 0.95)) throw new RangeError(`${name} must be in [0, 0.95]; got ${x}`);
  }
  const massRange = [1 - dm, 1 + dm], dragRange = [1 - dc, 1 + dc];
  const massMax = vehicle.mass * massRange[1], eta = rule.eta;
  const floor = eta * massMax;
  if (!(gain > floor)) {
    throw new RangeError(`gain must exceed eta m_max = ${Number(floor.toPrecision(3))} N (the reaching rate times ` +
      `the heaviest mass); got ${gain}`);
  }
  const disturbanceMax = gain - floor;
  const dragMax = vehicle.drag * dragRange[1], dragMin = vehicle.drag * dragRange[0];
  const cruise = Math.min(0.95 * vehicle.speed_max - layer, Math.sqrt(0.6 * vehicle.thrust_max / dragMax));
  if (!(cruise > 0)) {
    throw new RangeError(`boundary_layer must be below 95 % of the speed limit (${vehicle.speed_max} m/s); got ` +
      `${layer}`);
  }
  const spare = vehicle.thrust_max - disturbanceMax - eta * massMax;
  if (!(0.5 * (spare + dragMin * cruise ** 2) / (massMax * cruise) > 0)) {
    // rovlib.labs.settings.smc_controller: the gain above eta m_max is the design's disturbance bound
    throw new RangeError(`gain = ${gain} N is too large for ${vehicle.name}: disturbance_max and eta leave no thrust ` +
      "to brake with; lower them");
  }
  return {lam, cruise_speed: cruise, boundary_layer: layer, mass_range: massRange, drag_range: dragRange,
    c_hat: vehicle.drag * (dragRange[0] + dragRange[1]) / 2, m_hat: vehicle.mass * (massRange[0] + massRange[1]) / 2,
    drag_spread: vehicle.drag * (dragRange[1] - dragRange[0]) / 2,
    mass_spread: vehicle.mass * (massRange[1] - massRange[0]) / 2, mass_max: massMax, eta,
    disturbance_max: disturbanceMax, floor: disturbanceMax + eta * massMax, k_integral: rule.integral_ratio * lam ** 2};
}

/** rovlib.smc.SlidingMode.command: [u_cmd [N], s [m/s], sigma' [m]] at the measured state. */
export function smcCommand(smc, z, w, sigma, r) {
  const {lam, k_integral: ki, cruise_speed: cruise, boundary_layer: layer, c_hat, m_hat, drag_spread,
    mass_spread, floor} = smc;
  const e = r - z, v = lam * e + ki * sigma, linear = Math.abs(v) < cruise;
  const wDes = linear ? v : Math.sign(v) * cruise;
  const aDes = linear ? ki * e - lam * w : 0;
  const s = w - wDes;
  const gain = drag_spread * w * w + mass_spread * Math.abs(aDes) + floor;
  let switching = s / layer;
  switching = switching < -1 ? -1 : (switching > 1 ? 1 : switching);
  return [c_hat * w * Math.abs(w) + m_hat * aDes - gain * switching, s, linear ? e : 0];
}

/** The sliding mode controller as a rovlib.parts.Law. */
export function slidingModeLaw(smc) {
  return {
    thrustCommand: (z, w, integral, r) => smcCommand(smc, z, w, integral, r)[0],
    integralRate: (z, w, integral, r) => smcCommand(smc, z, w, integral, r)[2],
  };
}

/** The sliding mode lab (rovlib.labs.settings.SLIDING_MODE_LAB) at `values`: the SMC on a step and the 2-DOF
 *  design on its shaped move, both sampled on the same true plant with the same noise (lab.sliding_mode: step,
 *  t_final, sample_time, late, margins, lam_2dof, integral_ratio_2dof, eta, integral_ratio; config.noise.unit,
 *  rovlib's seeded unit-normal samples, scaled by values.noise_std). Returns runTwoDof's fields, `late` [s] and
 *  `sliding` {s, reachTime, inLayerPct, thrustStd}. */
export function runSlidingMode(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.sliding_mode;
  const labels = lab.legend;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message, labels,
    sliding: null, late: rule.late});
  let smc, move;
  try {
    smc = smcController(vehicle, values, rule);
    for (const [name, x] of [["mass_factor", values.mass_factor], ["drag_factor", values.drag_factor]]) {
      if (!(x > 0)) throw new RangeError(`${name} must be a finite number > 0; got ${x}`);
    }
    if (!(values.noise_std >= 0)) throw new RangeError(`noise_std must be >= 0 [m]; got ${values.noise_std}`);
    move = shapedMove(vehicle, rule.step, rule.margins[0], rule.margins[1]);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const plant = {...vehicle, name: `${vehicle.name} (m x${values.mass_factor}, c x${values.drag_factor})`,
    mass: values.mass_factor * vehicle.mass, drag: values.drag_factor * vehicle.drag};
  const gains = {kp: 0, kd: 0, ki: rule.integral_ratio_2dof * vehicle.mass * rule.lam_2dof ** 3};
  const twoDof = lawCoefficients(vehicle, rule.lam_2dof, gains);
  const noise = depthNoise(config, values.noise_std);
  const minimum = minimumTime(vehicle, rule.step).duration;
  let responses;
  try {
    responses = [
      simulateSampled(plant, slidingModeLaw(smc), stepReference(rule.step), rule.t_final, rule.sample_time, {noise}),
      simulateSampled(plant, coefficientLaw(twoDof), moveReference(move), rule.t_final, rule.sample_time, {noise}),
    ];
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law: smc};
  }
  const plantMetrics = responses.map(r => stepMetrics(measured(config, r), plant, config.specification.band));
  const plantViolations = plantMetrics.map(m => violations(config.specification, m, plant));
  const first = responses[0], n = first.t.length, s = new Float64Array(n);
  let reach = null, late = 0, inside = 0;
  for (let i = 0; i < n; i++) {
    s[i] = smcCommand(smc, first.z_measured[i], first.w[i], first.integral[i], first.r[i])[1];
    const within = Math.abs(s[i]) <= smc.boundary_layer;
    if (within && reach === null) reach = first.t[i];
    if (first.t[i] >= rule.late) { late++; if (within) inside++; }
  }
  const sliding = {s, reachTime: reach, inLayerPct: 100 * inside / late,
    thrustStd: responses.map(r => lateStd(r.t, r.u, rule.late))};
  const design = {smc, move, minimumTime: minimum, plants: [plant, plant], labels, gains};
  return {design, law: smc, poles: null, tFinal: rule.t_final, response: responses[0], metrics: plantMetrics[0],
    responses, plantMetrics, plantViolations, violations: plantViolations[0],
    meets: plantViolations.every(v => v.length === 0), message: "", move, minimumTime: minimum, labels,
    plants: [plant, plant], sliding, late: rule.late};
}

// --- the real vehicle lab (rovlib.labs.settings.REAL_VEHICLE_LAB): the sampled loop with every part -------------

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

/** The depth noise of a sampled lab [m]: rovlib's seeded unit-normal samples (config.noise.unit, which the book
 *  serves in its own file, rov-lab-noise.js) times noiseStd [m]; null without noise. */
export function depthNoise(config, noiseStd) {
  if (!(noiseStd > 0)) return null;
  if (!config.noise) throw new Error("rov-lab: the seeded depth noise (rov-lab-noise.js) did not load");
  return config.noise.unit.map(x => noiseStd * x);
}

/** The steady-state Kalman filter of rovlib.digital.speed_filter at sample time T [s] for a model of mass [kg]:
 *  A = [[1, T], [0, 1]], B = [T^2/(2m), T/m] and the gain rovlib computed (control.dlqe; it depends on T and the
 *  noise only), from rule.kalman_gains["T|noise"], the noise tuned for at least 1 mm. */
export function speedFilter(rule, mass, T, noiseStd) {
  const key = `${T}|${Math.max(noiseStd, 1e-3)}`, gain = rule.kalman_gains[key];
  if (!gain) throw new RangeError(`no Kalman gain for sample_time ${T} s and noise_std ${noiseStd} m`);
  return {A: [[1, T], [0, 1]], B: [T * T / (2 * mass), T / mass], gain};
}

/** The real vehicle lab at `values`: the chosen design of config (its law's coefficients) on its vehicle, sampled
 *  with the seeded noise, the chosen speed estimate and thruster, measured and judged, and a limit cycle looked
 *  for when the depth is exact. Returns runLab's fields and `responses` [the run, the controller's view of it
 *  (the depth and speed it read, its command clipped)], `cycle` (limitCycle, or null) and `labels`. */
export function runRealVehicle(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.real_vehicle, labels = lab.legend;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    violations: [], meets: false, message, labels, cycle: null});
  const coefficients = rule.designs[values.vehicle][values.design];
  if (!coefficients) return empty(`Infeasible setting: design must be one of ${Object.keys(rule.designs.SIRI)}.`);
  const T = values.sample_time, noiseStd = values.noise_std;
  const tFinal = noiseStd === 0 ? rule.t_final : rule.t_final_noisy;
  let sensor = null;
  try {
    if (!(T > 0 && T <= Math.min(tFinal / 20, 1 / coefficients.lam))) {
      throw new RangeError(`sample_time must be <= min(t_final/20, 1/lam) = ${Math.min(tFinal / 20,
        1 / coefficients.lam)} s; got ${T}`);
    }
    if (!(noiseStd >= 0)) throw new RangeError(`noise_std must be >= 0 [m]; got ${noiseStd}`);
    if (!(values.lag >= 0 && values.deadband >= 0)) throw new RangeError("lag and deadband must be >= 0");
    if (values.estimator === "kalman") {
      sensor = {estimator: "kalman", filter: speedFilter(rule, vehicle.mass, T, noiseStd), drag: coefficients.c_hat};
    } else if (values.estimator === "difference" || values.estimator === "measured") {
      sensor = {estimator: values.estimator};
    } else {
      throw new RangeError(`estimator must be measured, difference or kalman; got ${values.estimator}`);
    }
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const poles = polynomialRoots(closedLoopPolynomial(coefficients));
  let message = "";
  if (poles.some(p => p.re >= 0)) {
    message = `Unstable linear loop: closed-loop poles ${poles.map(formatPole).join(", ")} (Re \u2265 0). ` +
      "The figure shows the saturated nonlinear simulation.";
  }
  const noise = depthNoise(config, noiseStd);
  const actuator = {deadband: values.deadband, lag: values.lag, substeps: 10};
  let run;
  try {
    run = simulateSampled(vehicle, coefficientLaw(coefficients), stepReference(rule.step), tFinal, T,
      {noise, sensor, actuator});
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`${message} Simulation failed: ${err.message}`.trim()), law: coefficients, poles, tFinal};
  }
  const metrics = stepMetrics(measured(config, run), vehicle, config.specification.band);
  const unmet = violations(config.specification, metrics, vehicle);
  const umax = vehicle.thrust_max;
  const view = {t: run.t, z: run.z_measured, w: run.w_measured, u_cmd: run.u_cmd, r: run.r,
    u: run.u_cmd.map(x => (x > umax ? umax : (x < -umax ? -umax : x)))};
  let cycle = null;
  if (noiseStd === 0) {
    const found = limitCycle(run, rule.cycle_since);
    if (found && found.depth_amplitude >= rule.cycle_min_amplitude) cycle = found;
  }
  if (cycle) {
    message = `${message} Limit cycle: the depth hunts by \u00b1${cycle.depth_amplitude.toFixed(3)} m with a ` +
      `period of ${cycle.period.toFixed(0)} s.`.trim();
    message = message.trim();
  }
  const design = {name: values.design, lam: coefficients.lam, sensor, actuator, sampleTime: T};
  return {design, law: coefficients, poles, tFinal, response: run, metrics, violations: unmet,
    meets: unmet.length === 0, message, responses: [run, view], labels, cycle};
}

// --- the minimum-time lab: the move within fractions of the limits, tracked by the 2-DOF feedback ----------------
// rovlib.labs.settings.MINIMUM_TIME_LAB: the move is shapedMove with margins 1 - fraction on the nominal plant alone;
// the feedback is the 2-DOF design's (FLC at config.labs.minimum_time.minimum_time.lam, integral ki = ratio m lam^3).

function checkFraction(name, value, high) {
  if (!(Number.isFinite(value) && value > 0 && value <= high)) {
    throw new RangeError(`${name} must be a finite number in (0, ${high}] (fraction of the limit); got ${value}`);
  }
  return value;
}

/** The minimum-time lab at `values` {thrust_fraction, speed_fraction, step, vehicle}: the move, its switch
 *  times, the vehicle's T_min at its full limits, and the 2-DOF feedback's run on the nominal plant, measured and
 *  judged. Returns runTwoDof's fields (one plant) with switchTimes; an infeasible setting gives a message. */
export function runMinimumTime(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.minimum_time;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message,
    switchTimes: null});
  let move, minimum;
  try {
    checkFraction("thrust_fraction", values.thrust_fraction, rule.max_fraction);
    checkFraction("speed_fraction", values.speed_fraction, rule.max_fraction);
    if (!(Number.isFinite(values.step) && values.step > 0)) {
      throw new RangeError(`step must be a finite number > 0 (the distance) [m]; got ${values.step}`);
    }
    move = shapedMove(vehicle, values.step, 1 - values.thrust_fraction, 1 - values.speed_fraction);
    minimum = minimumTime(vehicle, values.step).duration;
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const gains = {kp: 0, kd: 0, ki: rule.integral_ratio * vehicle.mass * rule.lam ** 3};
  const law = lawCoefficients(vehicle, rule.lam, gains);
  const poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = move.duration + rule.run_time_constants / rule.lam;
  const labels = [lab.label];
  let response;
  try {
    response = simulateMove(vehicle, law, move, tFinal, rule.dt, config.solver);
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law, poles, tFinal};
  }
  const metrics = stepMetrics(measured(config, response), vehicle, config.specification.band);
  const unmet = violations(config.specification, metrics, vehicle);
  const switchTimes = moveBreaks(move).slice(1, -1);
  const design = {lam: rule.lam, gains, move, minimumTime: minimum, plants: [vehicle], labels, switchTimes};
  return {design, law, poles, tFinal, response, metrics, responses: [response], plantMetrics: [metrics],
    plantViolations: [unmet], violations: unmet, meets: unmet.length === 0, message: "", move, minimumTime: minimum,
    labels, plants: [vehicle], switchTimes};
}

// --- the robustness lab: a book design on its nominal plant and on a true plant that is not its model -------------
// rovlib.labs.settings.ROBUSTNESS_LAB. The designs' laws come tuned from rovlib (config.labs.robustness.robustness
// .designs); the 2-DOF design follows its move, shaped for the nine plants with the margins rovlib found.

function checkNumber(name, value, unit, low, high) {
  if (!(Number.isFinite(value) && value >= low && value <= high)) {
    throw new RangeError(`${name} must be a finite number in [${low}, ${high}] [${unit}]; got ${value}`);
  }
  return value;
}

/** The robustness lab at `values` {design, mass_factor, drag_factor, disturbance, step, vehicle}: the design's law,
 *  runs on the nominal plant and on the true plant (mass and drag times the factors, the disturbance d [N] upwards
 *  in m z'' + c z'|z'| + d = u), measured and judged. Returns runTwoDof's fields (two plants) with designName and
 *  the true plant's factors; meets is true when both runs meet the specification. */
export function runRobustness(config, lab, values) {
  const vehicle = config.vehicles[values.vehicle], rule = lab.robustness;
  const empty = message => ({design: null, law: null, poles: null, tFinal: null, response: null, metrics: null,
    responses: [], plantMetrics: [], plantViolations: [], violations: [], meets: false, message});
  const tuned = rule.designs[values.vehicle][values.design];
  if (!tuned) return empty(`Infeasible setting: design must be one of ${Object.keys(rule.designs[values.vehicle])}.`);
  let plant, move = null, minimum;
  try {
    if (!(Number.isFinite(values.step) && values.step > 0)) {
      throw new RangeError(`step must be a finite number > 0 [m]; got ${values.step}`);
    }
    checkNumber("mass_factor", values.mass_factor, "true/model ratio", 1e-3, 1e3);
    checkNumber("drag_factor", values.drag_factor, "true/model ratio", 1e-3, 1e3);
    checkNumber("disturbance", values.disturbance, "N", -vehicle.thrust_max, vehicle.thrust_max);
    [plant] = mismatchedPlants(vehicle, [values.mass_factor], [values.drag_factor]);
    if (values.design === "2-DOF") {
      move = shapedMove(vehicle, values.step, tuned.thrust_margin, tuned.speed_margin,
        mismatchedPlants(vehicle, rule.mass_factors, rule.drag_factors));
    }
    minimum = minimumTime(vehicle, values.step).duration;
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return empty(`Infeasible setting: ${err.message}.`);
  }
  const law = tuned.law, poles = polynomialRoots(closedLoopPolynomial(law));
  const tFinal = move ? move.duration + rule.run_time_constants / tuned.lam : rule.run;
  const runs = [vehicle, plant], forces = [0, values.disturbance];
  const labels = ["nominal plant", `true plant (m x${values.mass_factor}, c x${values.drag_factor}, ` +
    `d = ${values.disturbance} N)`];
  let responses;
  try {
    responses = runs.map((p, k) => (move
      ? simulateMove(p, law, move, tFinal, rule.two_dof_dt, {...config.solver, disturbance: forces[k]})
      : simulate(p, law, values.step, tFinal, rule.dt, {...config.solver, disturbance: forces[k]})));
  } catch (err) {
    if (!(err instanceof RangeError)) throw err;
    return {...empty(`Simulation failed: ${err.message}`), law, poles, tFinal};
  }
  const plantMetrics = responses.map((r, i) => stepMetrics(measured(config, r), runs[i], config.specification.band));
  const plantViolations = plantMetrics.map((m, i) => violations(config.specification, m, runs[i]));
  const design = {lam: tuned.lam, move, minimumTime: minimum, plants: runs, labels, designName: values.design,
    tuned};
  return {design, law, poles, tFinal, response: responses[0], metrics: plantMetrics[0], responses, plantMetrics,
    plantViolations, violations: plantViolations[0], meets: plantViolations.every(v => v.length === 0),
    message: "", move, minimumTime: minimum, labels, plants: runs};
}
