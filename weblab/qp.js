// A dense convex QP solver for the static labs: minimize x'Hx/2 + f'x subject to A x <= b and E x = e, the shape
// of rovlib.mpc.QuadraticProgram, by the dual active-set method of Goldfarb and Idnani (Math. Programming 27,
// 1983): start from the unconstrained minimum, add the most violated constraint, step in the primal and the dual
// space, drop a constraint whose multiplier would turn negative. The factors are those of the paper: H = L L',
// J = L^-T, and the active constraints' J' N = [R; 0] kept up to date by Givens rotations. Every iterate is dual
// feasible, so the first primal feasible one is the optimum; a constraint that cannot be satisfied shows as a
// step of infinite length, which the solver reports as a result ({status: "infeasible"}), never by throwing.
//
// H must be symmetric positive definite (a Cholesky factor is taken), as rovlib.mpc's Hessians are.

const EPS = Number.EPSILON;

/** The lower Cholesky factor of the n x n matrix H (row-major Float64Array), in place in a copy; null if H is not
 *  positive definite. */
function cholesky(H, n) {
  const L = new Float64Array(n * n);
  for (let j = 0; j < n; j++) {
    let d = H[j * n + j];
    for (let k = 0; k < j; k++) d -= L[j * n + k] * L[j * n + k];
    if (!(d > 0)) return null;
    const ljj = Math.sqrt(d);
    L[j * n + j] = ljj;
    for (let i = j + 1; i < n; i++) {
      let s = H[i * n + j];
      for (let k = 0; k < j; k++) s -= L[i * n + k] * L[j * n + k];
      L[i * n + j] = s / ljj;
    }
  }
  return L;
}

// The solver's working arrays, one set per problem size (n variables, p inequalities), reused and cleared by each
// solve: a sequence of QPs of one size allocates them once.
const workspaces = new Map();
function workspace(n, p) {
  const key = `${n},${p}`;
  let w = workspaces.get(key);
  if (!w) {
    w = {Jt: new Float64Array(n * n), R: new Float64Array(n * n), d: new Float64Array(n), z: new Float64Array(n),
      r: new Float64Array(n + 1), u: new Float64Array(n + 1), active: new Int32Array(n + 1),
      uOld: new Float64Array(n + 1), activeOld: new Int32Array(n + 1), xOld: new Float64Array(n),
      s: new Float64Array(p), np: new Float64Array(n), inactive: new Int32Array(p), allowed: new Uint8Array(p),
      y: new Float64Array(n), g: new Float64Array(n), seen: new Uint8Array(p), nonzero: new Int32Array(n)};
    if (workspaces.size > 16) workspaces.clear();
    workspaces.set(key, w);
  }
  for (const name of ["R", "d", "z", "r", "u", "active", "uOld", "activeOld", "xOld", "s", "np", "inactive",
    "allowed", "seen"]) w[name].fill(0);
  return w;
}

// A factor's equality factors (solveQP), with the equalities they were made for.
const equalityFactors = new WeakMap();
function sameEntries(a, b, length) {
  for (let i = 0; i < length; i++) if (a[i] !== b[i]) return false;
  return a.length === length;
}

function flat(rows, n, name) {
  const m = rows.length, out = new Float64Array(m * n);
  for (let i = 0; i < m; i++) {
    const row = rows[i];
    if (row.length !== n) throw new RangeError(`${name}: row ${i} has ${row.length} entries, not ${n}`);
    for (let j = 0; j < n; j++) out[i * n + j] = row[j];
  }
  return out;
}

/** The factors the solver starts from, {L, J, Jt}: H = L L', J = L^-T and its transpose Jt = L^-1 (row-major
 *  Float64Arrays; the solver works on Jt, whose rows are J's columns); null if H (n x n, an array of rows or a
 *  row-major Float64Array) is not positive definite. */
export function factorize(H, n) {
  const Hf = H instanceof Float64Array ? H : flat(H, n, "H");
  const L = cholesky(Hf, n);
  if (!L) return null;
  const J = new Float64Array(n * n), Jt = new Float64Array(n * n);
  for (let j = 0; j < n; j++) {
    // column j of L^-1 solves L y = e_j by forward substitution; it is row j of J = L^-T
    const y = new Float64Array(n);
    y[j] = 1 / L[j * n + j];
    for (let i = j + 1; i < n; i++) {
      let s = 0;
      for (let k = j; k < i; k++) s -= L[i * n + k] * y[k];
      y[i] = s / L[i * n + i];
    }
    for (let i = 0; i < n; i++) { J[j * n + i] = y[i]; Jt[i * n + j] = y[i]; }
  }
  return {L, J, Jt};
}

/** Solve the QP {H, f, A, b, E, e}: H an n x n array of rows (or a row-major Float64Array), f length n, A p x n
 *  and b length p, E q x n and e length q (either may be empty or absent). Options: maxIterations (default
 *  10 (n + p + q)) and primalTolerance (default 1e-10, rovlib.mpc.PRIMAL_TOLERANCE, DAQP's in rovlib): an
 *  inequality is violated when a_i' x - b_i exceeds it, and the solver stops when none is; `factor`, H's
 *  factors from `factorize` (a sequence of QPs with one Hessian factorizes it once); `activeSet`, the indices of
 *  the inequalities guessed active at the optimum (a similar QP's `activeSet`): a warm start, which changes the
 *  iterations it takes, not the optimum.
 *
 *  Returns {status, x, multipliers, equalityMultipliers, iterations, objective, activeSet}: status "optimal",
 *  "infeasible" (no x meets the constraints; x is then null), "dependent" (the equalities are linearly
 *  dependent), "not-convex" (H is not positive definite) or "iteration-limit". The multipliers are >= 0 for the
 *  inequalities, and with the equalities' they satisfy H x + f + A' mu + E' nu = 0, as rovlib.mpc.solve_qp's;
 *  activeSet lists the inequalities active at the end (Int32Array of row indices; null when x is). */
export function solveQP({H, f, A = [], b = [], E = [], e = []}, options = {}) {
  const {maxIterations, primalTolerance = 1e-10} = options, tolerance = primalTolerance;
  const n = f.length, p = b.length, q = e.length;
  const Hf = H instanceof Float64Array ? H : flat(H, n, "H");
  const Af = A instanceof Float64Array ? A : flat(A, n, "A");
  const Ef = E instanceof Float64Array ? E : flat(E, n, "E");
  const fail = (status, iterations = 0) => ({status, x: null, multipliers: null, equalityMultipliers: null,
    iterations, objective: NaN, activeSet: null});
  const factor = options.factor || factorize(Hf, n);
  if (!factor) return fail("not-convex");
  const {L} = factor, work = workspace(n, p), Jt = work.Jt;   // row j of Jt is column j of J
  if (factor.Jt) Jt.set(factor.Jt);
  else for (let k = 0; k < n; k++) for (let j = 0; j < n; j++) Jt[j * n + k] = factor.J[k * n + j];
  // the unconstrained minimum x = -H^-1 f
  const x = new Float64Array(n);
  {
    const y = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      let s = -f[i];
      for (let k = 0; k < i; k++) s -= L[i * n + k] * y[k];
      y[i] = s / L[i * n + i];
    }
    for (let i = n - 1; i >= 0; i--) {
      let s = y[i];
      for (let k = i + 1; k < n; k++) s -= L[k * n + i] * x[k];
      x[i] = s / L[i * n + i];
    }
  }
  const {R, d, z, r, u, active, uOld, activeOld, xOld, s, np, inactive, allowed, nonzero} = work;
  let iq = 0, rNorm = 1, iterations = 0, nonzeros = 0;
  const limit = maxIterations ?? 10 * (n + p + q);

  // Constraint c (0..q-1 an equality, q + i the inequality i) in the form n_c' x + c0 >= 0 (= 0): the
  // inequality a_i' x <= b_i is -a_i' x + b_i >= 0, the equality E_k x = e_k is -E_k x + e_k = 0. Its nonzero
  // entries are listed (rovlib.mpc's rows are about half zeros), for J' n_c.
  const normal = (c, out) => {
    const M = c < q ? Ef : Af, o = (c < q ? c : c - q) * n;
    nonzeros = 0;
    for (let j = 0; j < n; j++) {
      const v = -M[o + j];
      out[j] = v;
      if (v !== 0) nonzero[nonzeros++] = j;
    }
  };
  const slackOf = i => {   // b_i - a_i' x, in four independent sums (the pass over every row is the longest loop)
    let v0 = 0, v1 = 0, v2 = 0, v3 = 0, j = 0;
    const o = i * n;
    for (; j + 3 < n; j += 4) {
      v0 += Af[o + j] * x[j]; v1 += Af[o + j + 1] * x[j + 1];
      v2 += Af[o + j + 2] * x[j + 2]; v3 += Af[o + j + 3] * x[j + 3];
    }
    for (; j < n; j++) v0 += Af[o + j] * x[j];
    return b[i] - ((v0 + v1) + (v2 + v3));
  };
  const dot = (a, c, m = n) => { let v = 0; for (let i = 0; i < m; i++) v += a[i] * c[i]; return v; };
  const computeD = () => {          // d = J' np, over np's nonzero entries
    for (let i = 0; i < n; i++) {
      let v = 0;
      for (let t = 0, o = i * n; t < nonzeros; t++) { const k = nonzero[t]; v += Jt[o + k] * np[k]; }
      d[i] = v;
    }
  };
  const updateZ = () => {           // z = J2 d2, J2 the columns iq.. of J
    z.fill(0);
    for (let j = iq; j < n; j++) {
      const dj = d[j];
      for (let k = 0, o = j * n; k < n; k++) z[k] += Jt[o + k] * dj;
    }
  };
  const updateR = () => {           // r = R^-1 d1, R the leading iq x iq block
    for (let i = iq - 1; i >= 0; i--) {
      let v = d[i];
      for (let j = i + 1; j < iq; j++) v -= R[i * n + j] * r[j];
      r[i] = v / R[i * n + i];
    }
  };
  const addConstraint = () => {     // rotate d to (d_0 .. d_iq, 0 ..), J alongside; false if degenerate
    for (let j = n - 1; j >= iq + 1; j--) {
      let cc = d[j - 1], ss = d[j];
      const h = Math.hypot(cc, ss);
      if (h === 0) continue;
      d[j] = 0;
      ss /= h; cc /= h;
      if (cc < 0) { cc = -cc; ss = -ss; d[j - 1] = -h; } else d[j - 1] = h;
      const xny = ss / (1 + cc);
      for (let k = 0, o1 = (j - 1) * n, o2 = j * n; k < n; k++) {
        const t1 = Jt[o1 + k], t2 = Jt[o2 + k];
        const a = t1 * cc + t2 * ss;
        Jt[o1 + k] = a;
        Jt[o2 + k] = xny * (t1 + a) - t2;
      }
    }
    iq++;
    for (let i = 0; i < iq; i++) R[i * n + iq - 1] = d[i];
    if (Math.abs(d[iq - 1]) <= EPS * rNorm) return false;
    rNorm = Math.max(rNorm, Math.abs(d[iq - 1]));
    return true;
  };
  const deleteConstraint = c => {   // drop the active constraint c, restore R upper triangular
    let qq = -1;
    for (let i = q; i < iq; i++) if (active[i] === c) { qq = i; break; }
    if (qq < 0) return;
    for (let i = qq; i < iq - 1; i++) {
      active[i] = active[i + 1];
      u[i] = u[i + 1];
      for (let j = 0; j < n; j++) R[j * n + i] = R[j * n + i + 1];
    }
    active[iq - 1] = active[iq];
    u[iq - 1] = u[iq];
    active[iq] = 0; u[iq] = 0;
    for (let j = 0; j < iq; j++) R[j * n + iq - 1] = 0;
    iq--;
    if (iq === 0) return;
    for (let j = qq; j < iq; j++) {
      let cc = R[j * n + j], ss = R[(j + 1) * n + j];
      const h = Math.hypot(cc, ss);
      if (h === 0) continue;
      cc /= h; ss /= h;
      R[(j + 1) * n + j] = 0;
      if (cc < 0) { R[j * n + j] = -h; cc = -cc; ss = -ss; } else R[j * n + j] = h;
      const xny = ss / (1 + cc);
      for (let k = j + 1; k < iq; k++) {
        const t1 = R[j * n + k], t2 = R[(j + 1) * n + k];
        const a = t1 * cc + t2 * ss;
        R[j * n + k] = a;
        R[(j + 1) * n + k] = xny * (t1 + a) - t2;
      }
      for (let k = 0, o1 = j * n, o2 = (j + 1) * n; k < n; k++) {
        const t1 = Jt[o1 + k], t2 = Jt[o2 + k];
        const a = t1 * cc + t2 * ss;
        Jt[o1 + k] = a;
        Jt[o2 + k] = xny * (a + t1) - t2;
      }
    }
  };

  // The equalities, one by one: a full step onto each. What their factors are depends on H and E only, not on the
  // steps: kept with `factor`, they serve the next QP with the same Hessian and the same E, whose steps are then
  // replayed from them.
  const kept = q ? equalityFactors.get(factor) : null;
  if (kept && sameEntries(kept.E, Ef, q * n)) {
    for (let c = 0; c < q; c++) {
      const {np: nc, z: zc, r: rc, zn, zz} = kept.steps[c];
      let t2 = 0;
      if (Math.abs(zz) > EPS) t2 = (-dot(nc, x) - e[c]) / zn;
      for (let k = 0; k < n; k++) x[k] += t2 * zc[k];
      u[iq] = t2;
      for (let k = 0; k < iq; k++) u[k] -= t2 * rc[k];
      active[iq] = c;
      iq++;
    }
    Jt.set(kept.Jt); R.set(kept.R); rNorm = kept.rNorm;
  } else {
    const steps = [];
    for (let c = 0; c < q; c++) {
      normal(c, np);
      computeD(); updateZ(); updateR();
      let t2 = 0;
      const zn = dot(z, np), zz = dot(z, z);
      if (Math.abs(zz) > EPS) t2 = (-dot(np, x) - e[c]) / zn;
      for (let k = 0; k < n; k++) x[k] += t2 * z[k];
      u[iq] = t2;
      for (let k = 0; k < iq; k++) u[k] -= t2 * r[k];
      steps.push({np: np.slice(), z: z.slice(), r: r.slice(0, iq), zn, zz});
      active[iq] = c;
      if (!addConstraint()) return fail("dependent", iterations);
    }
    if (q && options.factor) {
      equalityFactors.set(factor, {E: Ef.slice(0, q * n), steps, Jt: Jt.slice(), R: R.slice(), rNorm});
    }
  }

  // The optimum of the final active set, recomputed from the factors: with x = J y, J' N = [R; 0] makes the
  // active constraints R' y_1 = -c_0 and the cost |y|^2 / 2 + (J' f)' y, so y_1 = -R^-T c_0, y_2 = -J_2' f, and
  // R u = y_1 + J_1' f. It removes what the many steps x += t z accumulated in rounding.
  const polish = () => {
    const {y, g} = work;
    for (let j = 0; j < n; j++) {
      let v = 0;
      for (let k = 0, o = j * n; k < n; k++) v += Jt[o + k] * f[k];
      g[j] = v;
    }
    for (let k = 0; k < iq; k++) {
      const c = active[k];
      let v = -(c < q ? e[c] : b[c - q]);
      for (let j = 0; j < k; j++) v -= R[j * n + k] * y[j];
      y[k] = v / R[k * n + k];
    }
    for (let j = iq; j < n; j++) y[j] = -g[j];
    x.fill(0);
    for (let j = 0; j < n; j++) {
      const yj = y[j];
      for (let k = 0, o = j * n; k < n; k++) x[k] += Jt[o + k] * yj;
    }
    for (let i = iq - 1; i >= 0; i--) {
      let v = y[i] + g[i];
      for (let j = i + 1; j < iq; j++) v -= R[i * n + j] * u[j];
      u[i] = v / R[i * n + i];
    }
  };

  const finish = status => {
    if (status === "optimal" && options.polish !== false && !polished) polish();
    const multipliers = new Float64Array(p), equalityMultipliers = new Float64Array(q);
    for (let k = 0; k < iq; k++) {
      if (active[k] < q) equalityMultipliers[active[k]] = u[k]; else multipliers[active[k] - q] = u[k];
    }
    let objective = 0;
    for (let i = 0; i < n; i++) {
      let hx = 0;
      for (let j = 0; j < n; j++) hx += Hf[i * n + j] * x[j];
      objective += x[i] * (0.5 * hx + f[i]);
    }
    const activeSet = new Int32Array(iq - q);
    for (let k = q; k < iq; k++) activeSet[k - q] = active[k] - q;
    return {status, x, multipliers, equalityMultipliers, iterations, objective, activeSet};
  };

  // A warm start: the guessed inequalities made active one by one (without stepping: polish() then gives the
  // optimum on their intersection and its multipliers), a dependent one skipped; then, while a multiplier is
  // negative, the most negative dropped. What is left is dual feasible with x its optimum, the state the method
  // keeps at every iteration, so it goes on from there; a wrong guess costs iterations, never the optimum.
  const guess = options.activeSet;
  let polished = false;   // x and u are polish()'s for the active set as it is
  if (guess && guess.length) {
    const {seen} = work;
    for (const i of guess) {
      if (!(i >= 0 && i < p) || seen[i] || iq >= n) continue;
      seen[i] = 1;
      const c = q + i;
      normal(c, np);
      computeD();
      u[iq] = 0;
      active[iq] = c;
      if (!addConstraint()) deleteConstraint(c);
    }
    if (iq > q) {
      for (;;) {
        polish();
        let worst = 0, drop = -1;
        for (let k = q; k < iq; k++) if (u[k] < worst) { worst = u[k]; drop = active[k]; }
        if (drop < 0) { polished = true; break; }
        deleteConstraint(drop);
      }
    }
  }

  for (let i = 0; i < p; i++) { inactive[i] = i; allowed[i] = 1; }
  outer: for (;;) {
    if (++iterations > limit) return finish("iteration-limit");
    for (let i = q; i < iq; i++) inactive[active[i] - q] = -1;
    for (let i = 0; i < p; i++) {
      allowed[i] = 1;
      s[i] = slackOf(i);
    }
    uOld.set(u); activeOld.set(active); xOld.set(x);
    // step 2: the most violated constraint not yet active
    choose: for (;;) {
      let worst = -tolerance, ip = -1;
      for (let i = 0; i < p; i++) if (s[i] < worst && inactive[i] !== -1 && allowed[i]) { worst = s[i]; ip = i; }
      if (ip < 0) return finish("optimal");
      polished = false;
      const c = q + ip;
      normal(c, np);
      u[iq] = 0;
      active[iq] = c;
      for (;;) {
        if (++iterations > limit) return finish("iteration-limit");
        computeD(); updateZ(); updateR();
        // the dual step: the first active inequality whose multiplier reaches zero
        let l = -1, t1 = Infinity;
        for (let k = q; k < iq; k++) {
          if (r[k] > 0 && u[k] / r[k] < t1) { t1 = u[k] / r[k]; l = active[k]; }
        }
        // the primal step: onto the constraint
        let t2 = Infinity;
        if (Math.abs(dot(z, z)) > EPS) {
          t2 = -s[ip] / dot(z, np);
          if (!(t2 >= 0)) t2 = Infinity;
        }
        const t = Math.min(t1, t2);
        if (t === Infinity) return fail("infeasible", iterations);
        if (t2 === Infinity) {   // a step in the dual space only: drop constraint l
          for (let k = 0; k < iq; k++) u[k] -= t * r[k];
          u[iq] += t;
          inactive[l - q] = l - q;
          deleteConstraint(l);
          continue;
        }
        for (let k = 0; k < n; k++) x[k] += t * z[k];
        for (let k = 0; k < iq; k++) u[k] -= t * r[k];
        u[iq] += t;
        if (t === t2) {          // a full step: the constraint becomes active
          if (!addConstraint()) {
            allowed[ip] = 0;
            deleteConstraint(c);
            for (let i = 0; i < p; i++) inactive[i] = i;
            for (let i = q; i < iq; i++) {
              active[i] = activeOld[i]; u[i] = uOld[i]; inactive[active[i] - q] = -1;
            }
            x.set(xOld);
            continue choose;
          }
          inactive[ip] = -1;
          continue outer;
        }
        // a partial step: drop constraint l, then try again to reach the violated one
        inactive[l - q] = l - q;
        deleteConstraint(l);
        s[ip] = slackOf(ip);
      }
    }
  }
}
