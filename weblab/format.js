// Numbers as the static labs show them: a few significant digits or fixed decimals, with a true minus sign.
//
// An ES module for Node; book/_ext/weblab.py bundles it with the labs' other modules into one classic script.

const minus = text => text.replace(/^-/, "\u2212");
export const fmt = (x, digits = 3) => {
  if (x === null || x === undefined || !Number.isFinite(x)) return String(x);
  const text = Math.abs(x) >= 1e-3 && Math.abs(x) < 1e5 ? String(Number(x.toPrecision(digits)))
    : x === 0 ? "0" : x.toExponential(digits - 1).replace("e+", "e");
  return minus(text);
};

/** x with `decimals` decimals and a true minus sign. */
export const fixed = (x, decimals) => minus(x.toFixed(decimals));

/** `value` with `decimals` decimals and a true minus sign, as a readout shows it; a value that rounds to zero is
 *  written without a sign (never "\u22120.00"). */
export function shownNumber(value, decimals) {
  return Number(value.toFixed(decimals)) === 0 ? Math.abs(value).toFixed(decimals) : fixed(value, decimals);
}
