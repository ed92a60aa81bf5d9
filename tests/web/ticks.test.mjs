// web/js/ticks.js: the 1, 2, 5 × 10^k ticks of every log axis of the dashboard. Expected values
// are listed by hand from the definition (every m × 10^k, m in {1, 2, 5}, inside the range).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import fc from 'fast-check';

import { logTicks, tickLabel, logRangeOf, niceBelow, niceAbove } from '../../web/js/ticks.js';

test("the paper view's COT range of issue 16 (0.0037 .. 2.9) gets 1-2-5 ticks, not 0.0037, 0.02, 0.55, 2.9", () => {
  assert.deepEqual(logTicks(0.0037, 2.9), [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2]);
  assert.deepEqual(logTicks(0.0037, 2.9).map(tickLabel), ['0.005', '0.01', '0.02', '0.05', '0.1', '0.2', '0.5', '1', '2']);
});

test('the values are exact decimals (1e-3, not 10 ** -3 = 0.0010000000000000002), the ends included', () => {
  assert.deepEqual(logTicks(0.001, 0.001), [0.001]);
  assert.equal(logTicks(0.001, 0.001)[0], 1e-3);
  assert.deepEqual(logTicks(0.2, 50), [0.2, 0.5, 1, 2, 5, 10, 20, 50]);
  assert.deepEqual(logTicks(50, 0.2), [0.2, 0.5, 1, 2, 5, 10, 20, 50]); // reversed bounds
});

test('too many for the room: the decades only, then every n-th decade', () => {
  // 0.01 .. 100: 13 values at 1-2-5, 5 decades.
  assert.equal(logTicks(0.01, 100, 13).length, 13);
  assert.deepEqual(logTicks(0.01, 100, 12), [0.01, 0.1, 1, 10, 100]);
  // 1e-6 .. 1e6: 13 decades > 10, so every 2nd (even exponents).
  assert.deepEqual(logTicks(1e-6, 1e6, 10), [1e-6, 1e-4, 1e-2, 1, 1e2, 1e4, 1e6]);
});

test('no ticks for a range that is not positive and finite', () => {
  for (const [a, b] of [[0, 1], [-1, 1], [NaN, 1], [1, Infinity], [null, 2]]) assert.deepEqual(logTicks(a, b), []);
});

test('labels: plain decimals from 1e-4 to below 1e5, exponents outside', () => {
  const cases = [[0.002, '0.002'], [0.5, '0.5'], [20, '20'], [5000, '5000'], [0.0001, '0.0001'], [50000, '50000'],
    [1e-5, '1e-5'], [2e-7, '2e-7'], [1e5, '1e5'], [2e6, '2e6']];
  for (const [v, s] of cases) assert.equal(tickLabel(v), s, String(v));
});

test('ranges snap out to 1-2-5 values, so every range has at least two ticks', () => {
  // 0.031 / 1.25 = 0.0248 -> 0.02; 0.034 * 1.25 = 0.0425 -> 0.05.
  assert.deepEqual(logRangeOf([0.031, 0.034]), [0.02, 0.05]);
  assert.deepEqual(logRangeOf([]), [0.01, 1]);
  assert.deepEqual(logRangeOf([0, -3, null]), [0.01, 1]);
  assert.equal(niceBelow(0.01), 0.01);
  assert.equal(niceAbove(0.01), 0.01);
  assert.equal(niceBelow(0.0199), 0.01);
  assert.equal(niceAbove(0.021), 0.05);
  assert.equal(niceAbove(6), 10);
  assert.equal(niceBelow(4.99), 2);
});

test('property: every tick is m × 10^k with m in {1, 2, 5}, inside the range, ascending; a padded range has two or more', () => {
  const positive = fc.double({ min: 1e-9, max: 1e9, noNaN: true });
  fc.assert(fc.property(positive, positive, fc.integer({ min: 2, max: 20 }), (a, b, n) => {
    const [lo, hi] = a < b ? [a, b] : [b, a];
    const t = logTicks(lo, hi, n);
    assert.ok(t.length <= n, `${t.length} ticks for at most ${n}`);
    for (let i = 0; i < t.length; i++) {
      const [m, e] = t[i].toExponential().split('e');
      assert.ok(['1', '2', '5'].includes(m), `${t[i]} has mantissa ${m}`);
      assert.equal(t[i], Number(`${m}e${e}`));
      assert.ok(t[i] >= lo * (1 - 1e-9) && t[i] <= hi * (1 + 1e-9));
      if (i) assert.ok(t[i] > t[i - 1]);
    }
    const [r0, r1] = logRangeOf([lo, hi]);
    assert.ok(r0 <= lo && r1 >= hi);
    assert.ok(logTicks(r0, r1, 100).length >= 2);
  }), { numRuns: 500, seed: 16 });
});
