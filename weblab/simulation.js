// The static labs' simulators (rovlib.simulation): the continuous-time run of a step or a shaped move (adaptive
// Dormand-Prince 5(4) on rovlib's output grid) and the one sampled loop with its pluggable parts. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {moveBreaks, movePhase, movePoint} from "./optimal.js";
import {estimatorFor, thrusterTarget} from "./parts.js";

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
