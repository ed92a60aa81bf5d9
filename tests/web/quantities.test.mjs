// web/js/quantities.js: the one list of result quantities, the "label (unit)" headers, the empty
// row and the stale-response guard. Expected labels and units are the result document's
// (docs/api.md: energy_j in J, mean_speed_m_s in m/s, cot dimensionless) written out by hand.
import './fake-dom.mjs';
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { RESULTS, quantities, unitSuffix, unitLabel, headerCell, emptyRow, newestOnly } from '../../web/js/quantities.js';

test('quantities() picks [key, label, unit] in the order asked, renamed where a view asks', () => {
  assert.deepEqual(quantities('energy_j', 'cot', 'mean_speed_m_s'), [['energy_j', 'Energy E', 'J'], ['cot', 'COT', '–'], ['mean_speed_m_s', 'Mean speed', 'm/s']]);
  assert.deepEqual(quantities(['mean_power_w', 'Mean P']), [['mean_power_w', 'Mean P', 'W']]);
  assert.throws(() => quantities('energy'), /no quantity energy/);
});

test('every quantity has a key named with its unit, a label and a unit', () => {
  const suffix = { m: '_m', s: '_s', J: '_j', W: '_w', 'm/s': '_m_s', kg: '_kg' };
  for (const [key, label, unit] of RESULTS) {
    assert.ok(label.length > 0, key);
    if (unit === '–') continue; // cot, the energy-balance residual
    assert.ok(key.endsWith(suffix[unit]), `${key} in ${unit}`);
  }
  assert.equal(new Set(RESULTS.map((q) => q[0])).size, RESULTS.length);
});

test('a header is the label and the unit in a span.unit; no unit, no span', () => {
  assert.equal(unitSuffix('J'), ' (J)');
  assert.equal(unitSuffix(''), '');
  const [label, unit] = unitLabel('Energy E', 'J');
  assert.equal(label, 'Energy E');
  assert.equal(unit.className, 'unit');
  assert.equal(unit.textContent, ' (J)');
  assert.equal(unitLabel('Status', '')[1], '');
  const th = headerCell('COT', '–', { title: 'cot' });
  assert.equal(th.tagName, 'TH');
  assert.equal(th.getAttribute('scope'), 'col');
  assert.equal(th.getAttribute('title'), 'cot');
  assert.equal(th.textContent, 'COT (–)');
});

test('the empty row spans every column with its reason', () => {
  const tr = emptyRow(5, 'No sweeps yet.');
  assert.equal(tr.tagName, 'TR');
  const [td] = tr.children;
  assert.equal(td.getAttribute('colspan'), '5');
  assert.equal(td.className, 'empty');
  assert.equal(td.textContent, 'No sweeps yet.');
});

test('the guard: only the newest request is fresh; cancel() makes every earlier one stale', async () => {
  const guard = newestOnly();
  const first = guard.begin();
  assert.equal(first(), true);
  const second = guard.begin();
  assert.equal(first(), false);
  assert.equal(second(), true);
  guard.cancel();
  assert.equal(second(), false);
  // Two requests whose answers arrive in the wrong order: only the newer one is shown.
  const shown = [];
  const request = (value, ms) => {
    const fresh = guard.begin();
    return new Promise((r) => setTimeout(r, ms)).then(() => { if (fresh()) shown.push(value); });
  };
  await Promise.all([request('old', 20), request('new', 1)]);
  assert.deepEqual(shown, ['new']);
  // Guards are independent of each other.
  const other = newestOnly();
  const a = guard.begin(), b = other.begin();
  other.begin();
  assert.equal(a(), true);
  assert.equal(b(), false);
});
