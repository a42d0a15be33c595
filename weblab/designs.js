// The designs of the static labs (rovlib.designs): pole placement, LQR and Ziegler-Nichols on the augmented error
// model, and the closed loop's poles. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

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

export function formatPole(p) {
  const g = x => Number(x.toPrecision(3)).toString().replace("-", "\u2212");
  if (Math.abs(p.im) < 1e-12 * Math.max(1, Math.abs(p.re))) return g(p.re);
  return `${g(p.re)} ${p.im < 0 ? "\u2212" : "+"} ${g(Math.abs(p.im))}j`;
}
