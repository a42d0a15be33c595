// The sliding mode law of the static labs (rovlib.smc.SlidingMode): the lab's controller, its command and the
// controller as a part of the sampled loop. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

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
