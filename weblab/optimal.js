// The time-optimal rest-to-rest move of the static labs (rovlib.optimal.minimum_time): its arcs in closed form.
// No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

// Under full thrust from rest the heave equation gives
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
