// The sampled loop's parts (rovlib.parts): the thruster's target thrust and the speed estimators. No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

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
