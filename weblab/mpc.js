// Model predictive depth control in the browser: rovlib.mpc.ModelPredictive's law, built from the same numbers
// (a design's parameters, as rovlib.mpc.mpc_design makes them; weblab/make_mpc_fixtures.py writes them with
// `design_parameters`), solved with weblab/qp.js and run by engine.js's one sampled loop (simulateSampled) as the
// sampled laws of chapters 10 and 11 are. rovlib/mpc.py derives the formulation; this file restates its code:
// the condensed prediction of the feedback-linearized plant, the thrust constraint linearized along the predicted
// speeds (the drag of each hold at its middle), up to `iterations` solves per sample, the terminal constraint, and the
// robust design's tightening, soft constraints and conditional integral.
import {factorize, solveQP} from "./qp.js";

/** rovlib.mpc.prediction_matrices: [Gz, Gw], each N x N row-major Float64Array, Gz[j-1, i] = T^2 (j - i - 1/2)
 *  and Gw[j-1, i] = T for i < j. */
export function predictionMatrices(T, N) {
  const Gz = new Float64Array(N * N), Gw = new Float64Array(N * N);
  for (let j = 1; j <= N; j++) {
    for (let i = 0; i < j; i++) {
      Gz[(j - 1) * N + i] = T * T * (j - i - 0.5);
      Gw[(j - 1) * N + i] = T;
    }
  }
  return [Gz, Gw];
}

/** A model predictive controller from a design's parameters {model: {mass, drag, thrust_max, speed_max},
 *  sample_time, horizon, robust, thrust_margin, speed_margin, depth_weight, speed_weight, effort_weight,
 *  k_integral, integral_band, overshoot_allowance, mass_error, drag_error, iterations, linearization_tolerance,
 *  slack_weight, tightening_samples, integral_speed} (rovlib.mpc.ModelPredictive's fields and the module's constants).
 *  Returns {design, problem(z, w, r, trim, speeds, soft), plan(z, w, r, trim), command(z, w, integral, r),
 *  integralRate(z, w, integral, r), law, stats, lastPlan}; `stats` counts the QPs solved, the failed ones and the
 *  solver's iterations, `lastPlan()` is the plan (accelerations) behind the last command, null if none was found,
 *  and `firstActiveSets()` what its first sample's QPs ended on, {horizon, sets}, for another controller's option
 *  `start` (a warm start of its first sample: its QPs' iterations change, not their optima). */
// What a design's QPs share and its linearizations do not change, by what it depends on: the prediction, the two
// Hessians and their factors (a redraw that keeps the sample time, horizon and weights reuses them).
const hessians = new Map();
function designHessians(T, N, qz, qw, rho, slackWeight) {
  const key = [T, N, qz, qw, rho, slackWeight].join("|");
  let cached = hessians.get(key);
  if (cached) return cached;
  const [Gz, Gw] = predictionMatrices(T, N);
  // the Hessian 2 (qz Gz'Gz + qw Gw'Gw + rho I)
  const H = new Float64Array(N * N);
  for (let a = 0; a < N; a++) {
    for (let b = a; b < N; b++) {
      let sz = 0, sw = 0;
      for (let j = 0; j < N; j++) { sz += Gz[j * N + a] * Gz[j * N + b]; sw += Gw[j * N + a] * Gw[j * N + b]; }
      const v = 2 * (qz * sz + qw * sw + (a === b ? rho : 0));
      H[a * N + b] = v; H[b * N + a] = v;
    }
  }
  // the soft problem's Hessian: H, then 2 slackWeight on the two slacks
  const n = N + 2, Hsoft = new Float64Array(n * n);
  for (let a = 0; a < N; a++) for (let b = 0; b < N; b++) Hsoft[a * n + b] = H[a * N + b];
  Hsoft[N * n + N] = Hsoft[(N + 1) * n + N + 1] = 2 * slackWeight;
  // every QP of the design has one of these two Hessians: factorize each once
  cached = {Gz, Gw, H, Hsoft, factors: new Map([[H, factorize(H, N)], [Hsoft, factorize(Hsoft, n)]])};
  if (hessians.size >= 8) hessians.delete(hessians.keys().next().value);
  hessians.set(key, cached);
  return cached;
}

export function modelPredictive(design, {start = null} = {}) {
  const {model, sample_time: T, horizon: N, robust} = design;
  const m = model.mass, c = model.drag, umax = model.thrust_max;
  const qz = design.depth_weight, qw = design.speed_weight, rho = design.effort_weight;
  const slackWeight = design.slack_weight;
  const {Gz, Gw, H, Hsoft, factors} = designHessians(T, N, qz, qw, rho, slackWeight);
  // the speed at the middle of hold j: w_0 + (Midpoint V)_j, the rows of Gw shifted down one, plus T/2 on the diagonal
  const Mid = new Float64Array(N * N);
  for (let j = 1; j < N; j++) for (let i = 0; i < N; i++) Mid[j * N + i] = Gw[(j - 1) * N + i];
  for (let j = 0; j < N; j++) Mid[j * N + j] += 0.5 * T;
  const uLim = new Float64Array(N);
  for (let j = 0; j < N; j++) {
    uLim[j] = umax * (1 - design.thrust_margin * Math.min(1, j / design.tightening_samples));
  }
  const wLim = (1 - design.speed_margin) * model.speed_max;
  const n = N + 2;
  const stats = {qps: 0, failed: 0, iterations: 0};

  // Each sample's QPs are written into one of two QPs kept for the controller, the hard one and the soft one (the
  // robust design's are all soft); what does not depend on the sample is written here once: the speed rows, the
  // robust rows' coefficients, the terminal equalities and the soft problem's slack columns and terminal rows. A
  // sample writes the linear term, the thrust rows (linearized along its speeds), the overshoot rows when the side
  // of the target changes, and the bounds.
  const rows = 5 * N + (robust ? 4 : 0), softRows = rows + 6;
  const E = new Float64Array(2 * N);
  for (let i = 0; i < N; i++) { E[i] = Gz[(N - 1) * N + i]; E[N + i] = Gw[(N - 1) * N + i]; }
  const hard = {H, f: new Float64Array(N), A: new Float64Array(rows * N), b: new Float64Array(rows), E, e: [0, 0],
    n: N, side: 0};
  const softQP = {H: Hsoft, f: new Float64Array(n), A: new Float64Array(softRows * n), b: new Float64Array(softRows),
    E: new Float64Array(0), e: [], n, side: 0};
  for (const [qp, stride] of [[hard, N], [softQP, n]]) {
    const A = qp.A;
    for (let j = 0; j < N; j++) {
      for (let i = 0; i <= j; i++) {
        A[(2 * N + j) * stride + i] = Gw[j * N + i];
        A[(3 * N + j) * stride + i] = -Gw[j * N + i];
      }
    }
    if (robust) {
      const me = design.mass_error, o = 5 * N;
      A[o * stride] = T * (1 + me); A[(o + 1) * stride] = T * (1 - me);
      A[(o + 2) * stride] = -T * (1 + me); A[(o + 3) * stride] = -T * (1 - me);
    }
  }
  // soft speed, overshoot and terminal constraints: slack s_w on the speed and overshoot rows (and the robust speed
  // rows), s_t on the terminal rows
  for (let k = 2 * N; k < rows; k++) softQP.A[k * n + N] = -1;
  for (let t = 0; t < 2; t++) {
    for (let i = 0; i < N; i++) {
      softQP.A[(rows + t) * n + i] = E[t * N + i];
      softQP.A[(rows + 2 + t) * n + i] = -E[t * N + i];
    }
    softQP.A[(rows + t) * n + N + 1] = -1;
    softQP.A[(rows + 2 + t) * n + N + 1] = -1;
  }
  softQP.A[(rows + 4) * n + N] = -1;
  softQP.A[(rows + 5) * n + N + 1] = -1;
  softQP.f[N] = softQP.f[N + 1] = slackWeight;
  const zFree = new Float64Array(N);

  // rovlib.mpc.ModelPredictive.problem, written into the hard or the soft QP kept (and returned)
  function build(z, w, r, trim, speeds, soft) {
    const qp = soft || robust ? softQP : hard, stride = qp.n, {f, A, b} = qp;
    for (let j = 0; j < N; j++) zFree[j] = z + (j + 1) * T * w;
    for (let i = 0; i < N; i++) {
      let v = 0;
      for (let j = 0; j < N; j++) v += qz * (zFree[j] - r) * Gz[j * N + i] + qw * w * Gw[j * N + i];
      f[i] = 2 * v;
    }
    const side = r >= z ? 1 : -1;
    if (qp.side !== side) {
      for (let j = 0; j < N; j++) for (let i = 0; i <= j; i++) A[(4 * N + j) * stride + i] = side * Gz[j * N + i];
      qp.side = side;
    }
    for (let j = 0; j < N; j++) {
      const wHat = speeds ? speeds[j] : w;
      const slope = 2 * Math.abs(wHat);
      const offset = c * (wHat * Math.abs(wHat) + slope * (w - wHat)) + trim;
      // Mid is lower triangular: the thrust rows' entries past the diagonal stay zero
      for (let i = 0, o = j * stride, o2 = (N + j) * stride; i <= j; i++) {
        const thrust = (i === j ? m : 0) + c * slope * Mid[j * N + i];
        A[o + i] = thrust;
        A[o2 + i] = -thrust;
      }
      b[j] = uLim[j] - offset;
      b[N + j] = uLim[j] + offset;
      b[2 * N + j] = wLim - w;
      b[3 * N + j] = wLim + w;
      b[4 * N + j] = side * (r - zFree[j]) + design.overshoot_allowance;
    }
    if (robust) {
      const drift = T * design.drag_error * c * w * w / m, o = 5 * N;
      b[o] = b[o + 1] = wLim - w - drift;
      b[o + 2] = b[o + 3] = wLim + w - drift;
    }
    const e0 = r - zFree[N - 1], e1 = -w;
    if (qp === hard) { hard.e[0] = e0; hard.e[1] = e1; return qp; }
    b[rows] = e0; b[rows + 1] = e1;
    b[rows + 2] = -e0; b[rows + 3] = -e1;
    return qp;
  }

  /** rovlib.mpc.ModelPredictive.problem: the QP {H, f, A, b, E, e} of one sample (row-major Float64Arrays). */
  function problem(z, w, r, trim = 0, speeds = null, soft = false) {
    const qp = build(z, w, r, trim, speeds, soft);
    return {H: qp.H, f: qp.f.slice(), A: qp.A.slice(), b: qp.b.slice(), E: qp.E.slice(), e: qp.e.slice(), n: qp.n};
  }

  // The warm start: the inequalities active at an optimum of a like QP. The first linearization of a sample (along
  // the speed measured, held) differs from the later ones (along the predicted speeds), and so do their active
  // sets: each linearization starts from the same linearization's of the previous sample, shifted by one hold (row
  // j of a per-hold block becomes row j - 1: the plan shifted by one hold is the next sample's natural guess), or,
  // where there is none, from the previous linearization's of this sample. The rows beyond the five blocks (the
  // robust rows of the next sample, the soft problem's) keep their indices; the hard problem's rows are the first
  // rows of the soft one, so one index serves both.
  // A controller can also start its first sample from another's (`start`, what its `firstActiveSets` gave): a
  // redraw of a lab that keeps the vehicle, the design and the sample time plans the same first move; another
  // horizon maps each per-hold block's rows onto the new blocks (the rows past the shorter horizon dropped).
  const previous = [], current = [];
  let first = start && start.sets ? start.sets.map(set => set && resized(set, start.horizon)) : null, firstSets = null;
  function resized(set, horizon) {
    if (horizon === N) return set;
    const out = [];
    for (const i of set) {
      if (i >= 5 * horizon) out.push(i - 5 * horizon + 5 * N);
      else if (i % horizon < N) out.push(Math.floor(i / horizon) * N + i % horizon);
    }
    return out;
  }
  const shifted = active => {
    const out = [];
    for (const i of active) {
      if (i >= 5 * N) out.push(i);
      else if (i % N !== 0) out.push(i - 1);
    }
    return out;
  };

  function solve(qp, guess) {
    stats.qps++;
    const result = solveQP(qp, {factor: factors.get(qp.H), activeSet: guess});
    stats.iterations += result.iterations;
    if (result.status !== "optimal") { stats.failed++; return null; }
    return result;
  }

  /** rovlib.mpc.ModelPredictive.plan: the planned accelerations after up to `iterations` linearizations (fewer
   *  once the predicted speeds are those linearized along, within linearization_tolerance), or null. */
  function plan(z, w, r, trim = 0) {
    let speeds = null, V = null, soft = false;
    current.length = 0;
    for (let it = 0; it < design.iterations; it++) {
      const guess = first ? first[it] || (it ? current[it - 1] : null)
        : previous[it] ? shifted(previous[it]) : (it ? current[it - 1] : null);
      let result = solve(build(z, w, r, trim, speeds, soft), guess);
      if (result === null && !soft) {
        soft = true;
        result = solve(build(z, w, r, trim, speeds, soft), guess);
      }
      if (result === null) break;
      current[it] = result.activeSet;
      V = result.x.slice(0, N);
      const predicted = new Float64Array(N);
      let change = 0;
      for (let j = 0; j < N; j++) {
        let v = w;
        for (let i = 0; i <= j; i++) v += Mid[j * N + i] * V[i];
        predicted[j] = v;
        change = Math.max(change, Math.abs(v - (speeds ? speeds[j] : w)));
      }
      speeds = predicted;
      if (change <= design.linearization_tolerance * model.speed_max) break;   // the next QP would be this one
    }
    for (let it = 0; it < design.iterations; it++) previous[it] = current[it];
    if (!firstSets) firstSets = current.slice();
    first = null;
    return V;
  }

  /** The thrust command [N]: m v_0 + c w_mid|w_mid| + d_hat, clipped (rovlib's ModelPredictive._command). */
  function command(z, w, integral, r) {
    const trim = design.k_integral * integral;
    const V = plan(z, w, r, trim);
    last = V;
    let v;
    if (V === null) v = w ? -Math.sign(w) * umax / m : 0;   // no plan: brake to rest
    else v = V[0];
    const mid = w + 0.5 * T * v;
    const u = m * v + c * mid * Math.abs(mid) + trim;
    return u > umax ? umax : (u < -umax ? -umax : u);
  }

  /** rovlib.mpc.ModelPredictive.integral_rate: r - z within the band of the target and below the speed fraction. */
  function integralRate(z, w, integral, r) {
    const err = r - z;
    const near = Math.abs(err) < design.integral_band && Math.abs(w) < design.integral_speed * model.speed_max;
    return design.k_integral && near ? err : 0;
  }

  let last = null;
  const law = {thrustCommand: (z, w, integral, r) => command(z, w, integral, r), integralRate};
  return {design, problem, plan, command, integralRate, law, stats, lastPlan: () => last,
    firstActiveSets: () => (firstSets ? {horizon: N, sets: firstSets} : null)};
}

/** rovlib.mpc.predicted_plan from planned accelerations V (a controller's `plan`, or null): {t, z, w, v, u, cost}
 *  of the plan made at time `start` [s] from depth z [m], speed w [m/s] with the trim `trim` [N], on the model;
 *  null for null. t, z and w have N + 1 entries (the first the state the plan starts from), v and u N. */
export function predictedPlan(design, V, z, w, r, trim = 0, start = 0) {
  if (V === null) return null;
  const N = design.horizon, T = design.sample_time, {mass, drag} = design.model;
  const t = new Float64Array(N + 1), zs = new Float64Array(N + 1), ws = new Float64Array(N + 1);
  const u = new Float64Array(N), v = Float64Array.from(V.slice(0, N));
  t[0] = start; zs[0] = z; ws[0] = w;
  let cost = 0;
  for (let j = 0; j < N; j++) {
    // one hold of the double integrator: exact for the held acceleration
    t[j + 1] = start + (j + 1) * T;
    zs[j + 1] = zs[j] + T * ws[j] + 0.5 * T * T * v[j];
    ws[j + 1] = ws[j] + T * v[j];
    const mid = ws[j] + 0.5 * T * v[j];
    u[j] = mass * v[j] + drag * mid * Math.abs(mid) + trim;
    cost += design.depth_weight * (zs[j + 1] - r) ** 2 + design.speed_weight * ws[j + 1] ** 2 +
      design.effort_weight * v[j] ** 2;
  }
  return {t, z: zs, w: ws, v, u, cost};
}
