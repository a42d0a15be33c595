// The shaped move of the 2-DOF design (rovlib.twodof): the minimum-time move with margins for a set of
// mismatched plants. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

import {minimumTime} from "./optimal.js";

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
