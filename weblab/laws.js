// The thrust law of the book's static labs (rovlib.laws): its coefficients from a design, and the law as a part of
// the sampled loop. No DOM.
//
// The thrust law mirrors rovlib's LawCoefficients (the one description of the law):
//   u_cmd = constant + c_hat w|w| + m_hat r'' + k_error (r - z) + k_speed (r' - w) + k_integral I
//   I' = (r - z) + k_antiwindup (u - u_cmd),     u = clip(u_cmd, -thrust_max, thrust_max)
// and the plant is m z'' + c z'|z'| = u, from rest at the surface (depth positive downwards).
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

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

/** The law of rovlib.LawCoefficients (lawCoefficients) as a rovlib.parts.Law. */
export function coefficientLaw(law) {
  const {constant, c_hat, m_hat, k_error, k_speed, k_integral, k_antiwindup} = law;
  return {
    thrustCommand: (z, w, integral, r, rDot, rDdot) => constant + c_hat * w * (w >= 0 ? w : -w) + m_hat * rDdot
      + k_error * (r - z) + k_speed * (rDot - w) + k_integral * integral,
    integralRate: (z, w, integral, r, uCmd, u) => (r - z) + k_antiwindup * (u - uCmd),
  };
}
