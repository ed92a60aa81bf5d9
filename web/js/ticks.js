// Ticks of a logarithmic axis at 1, 2, 5 × 10^k: the one helper every log plot of the dashboard
// uses (plot.js's logAxis and logRange, the heat map's log colour legend). No DOM and no uPlot
// here, so tests/web/ticks.test.mjs runs it in Node.

const MANTISSAS = [1, 2, 5];

/** 10^k exactly as a decimal literal gives it (10 ** -3 is 0.0010000000000000002). */
const pow10 = (k) => Number(`1e${k}`);

/** The 1-2-5 values m × 10^k within [min, max] (both > 0), ascending, exact decimals. */
function candidates(min, max, mantissas) {
  const out = [];
  for (let k = Math.floor(Math.log10(min)) - 1; k <= Math.ceil(Math.log10(max)) + 1; k++)
    for (const m of mantissas) {
      const v = Number(`${m}e${k}`);
      // A relative slack so an end that is itself a tick (0.01 from a rounded range) counts.
      if (v >= min * (1 - 1e-9) && v <= max * (1 + 1e-9)) out.push(v);
    }
  return out;
}

/**
 * Tick values for a log axis over [min, max]: every 1, 2, 5 × 10^k inside it; when that is more
 * than maxTicks, only the 1 × 10^k; when even those are too many, every n-th decade. Empty for a
 * range that is not positive and finite.
 */
export function logTicks(min, max, maxTicks = 10) {
  if (!(min > 0 && max > 0 && Number.isFinite(min) && Number.isFinite(max))) return [];
  if (min > max) [min, max] = [max, min];
  const all = candidates(min, max, MANTISSAS);
  if (all.length <= maxTicks) return all;
  const decades = candidates(min, max, [1]);
  if (decades.length <= maxTicks) return decades;
  const every = Math.ceil(decades.length / Math.max(1, maxTicks));
  return decades.filter((v) => ((Math.round(Math.log10(v)) % every) + every) % every === 0);
}

/** A tick's label: 0.002, 0.5, 20, 5000, and 1e-5, 2e6 outside 1e-4..1e5. */
export function tickLabel(v) {
  if (!(v > 0 && Number.isFinite(v))) return String(v);
  if (v >= 1e-4 && v < 1e5) return String(Number(v.toPrecision(6)));
  return Number(v.toPrecision(6)).toExponential().replace('e+', 'e');
}

/** The largest 1-2-5 value at or below x, and the smallest at or above (x > 0). */
export function niceBelow(x) {
  const k = Math.floor(Math.log10(x));
  for (let kk = k + 1; kk >= k - 1; kk--)
    for (const m of [5, 2, 1]) { const v = Number(`${m}e${kk}`); if (v <= x * (1 + 1e-12)) return v; }
  return pow10(k - 1);
}
export function niceAbove(x) {
  const k = Math.floor(Math.log10(x));
  for (let kk = k - 1; kk <= k + 1; kk++)
    for (const m of [1, 2, 5]) { const v = Number(`${m}e${kk}`); if (v >= x * (1 - 1e-12)) return v; }
  return pow10(k + 2);
}

/**
 * The range of a log axis around positive values: padded by `pad` on both sides, then out to the
 * next 1-2-5 values, so both ends are ticks and every range has at least two. [0.01, 1] when
 * there is no positive value.
 */
export function logRangeOf(values, pad = 1.25) {
  const v = values.filter((x) => typeof x === 'number' && x > 0 && Number.isFinite(x));
  if (!v.length) return [0.01, 1];
  const lo = Math.min(...v), hi = Math.max(...v);
  return [niceBelow(lo / pad), niceAbove(hi * pad)];
}
