// rovlib.Specification.violations for the static labs (rovlib.specification): the clauses a run's metrics break.
// No DOM.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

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
