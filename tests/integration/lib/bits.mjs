// Bit-for-bit comparison of parsed JSON values: every number must be the same IEEE 754 double
// (so 0 and -0 differ), every key present on both sides, arrays of the same length.

const view = new DataView(new ArrayBuffer(8));
export function doubleBits(x) {
  view.setFloat64(0, x);
  return view.getBigUint64(0).toString(16).padStart(16, '0');
}

// Returns the list of differences (empty when identical), each "path: detail".
export function bitDiff(actual, expected, path = '$', out = []) {
  if (typeof expected === 'number' || typeof actual === 'number') {
    if (typeof actual !== 'number' || typeof expected !== 'number') out.push(`${path}: ${JSON.stringify(actual)} vs ${JSON.stringify(expected)}`);
    else if (doubleBits(actual) !== doubleBits(expected))
      out.push(`${path}: ${actual} (0x${doubleBits(actual)}) vs ${expected} (0x${doubleBits(expected)})`);
    return out;
  }
  if (Array.isArray(expected) || Array.isArray(actual)) {
    if (!Array.isArray(actual) || !Array.isArray(expected)) {
      out.push(`${path}: array vs non-array`);
      return out;
    }
    if (actual.length !== expected.length) out.push(`${path}: length ${actual.length} vs ${expected.length}`);
    for (let i = 0; i < Math.min(actual.length, expected.length); ++i) bitDiff(actual[i], expected[i], `${path}[${i}]`, out);
    return out;
  }
  if (expected && typeof expected === 'object') {
    if (!actual || typeof actual !== 'object') {
      out.push(`${path}: ${JSON.stringify(actual)} vs an object`);
      return out;
    }
    const keys = new Set([...Object.keys(actual), ...Object.keys(expected)]);
    for (const k of keys) {
      if (!(k in actual)) out.push(`${path}.${k}: missing`);
      else if (!(k in expected)) out.push(`${path}.${k}: unexpected`);
      else bitDiff(actual[k], expected[k], `${path}.${k}`, out);
    }
    return out;
  }
  if (actual !== expected) out.push(`${path}: ${JSON.stringify(actual)} vs ${JSON.stringify(expected)}`);
  return out;
}

// Counts the numbers in a JSON value (to report how much was compared).
export function countNumbers(v) {
  if (typeof v === 'number') return 1;
  if (Array.isArray(v)) return v.reduce((s, x) => s + countNumbers(x), 0);
  if (v && typeof v === 'object') return Object.values(v).reduce((s, x) => s + countNumbers(x), 0);
  return 0;
}
