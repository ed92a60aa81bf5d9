// web/js/robots.js and web/js/sweep-axes.js: the registry (GET /api/v1/robots) as the views read it.
// The registry is tests/web/registry-fixture.mjs; the expected axes are the sweep form's of before
// the registry (tests/e2e/sweeps.spec.mjs lists the ROV's).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { loadRobots, scalars, shortTitle } from '../../web/js/robots.js';
import { loadAxes, axisFields, canonical, fieldOf, robotTitle, withUnit, valueText } from '../../web/js/sweep-axes.js';
import { REGISTRY } from './registry-fixture.mjs';

let fetches = 0;
let failNext = true;
globalThis.fetch = async (path) => {
  fetches++;
  assert.equal(path, '/api/v1/robots');
  if (failNext) { failNext = false; throw new TypeError('network down'); }
  return { status: 200, ok: true, headers: { get: () => 'application/json' }, json: async () => structuredClone(REGISTRY) };
};

test('the registry is fetched once; a failed fetch is tried again', async () => {
  await assert.rejects(loadRobots(), /network down/);
  const [a, b] = await Promise.all([loadRobots(), loadRobots()]);
  assert.equal(a, b);
  assert.equal(fetches, 2);
  assert.deepEqual(a.map((r) => r.name), ['snake', 'rov']);
  assert.deepEqual(a.map(shortTitle), ['Snake robot', 'ROV']);
});

test('scalars: one per field, a vector one per element with its part, no matrix', async () => {
  const [snake, rov] = await loadRobots();
  assert.deepEqual(scalars(snake).map((s) => s.path), ['snake.links', 'gait.pattern', 'gait.profile', 'gait.alpha_deg', 'gait.omega_deg_s', 'snake.kp', 'snake.current_m_s[0]']);
  const r = scalars(rov);
  assert.deepEqual(r.map((s) => s.path), [0, 1, 2, 3, 4, 5].map((i) => `thrust.tau[${i}]`).concat([0, 1, 2, 3, 4, 5].map((i) => `initial.pose[${i}]`)));
  assert.deepEqual([r[0].label, r[0].unit, r[0].symbol, r[0].index], ['τ₁ surge force X', 'N', 'τx', 0]);
  assert.deepEqual([r[4].label, r[4].unit, r[4].symbol], ['τ₅ pitch moment M', 'N·m', 'τM']);
  // The live view's slider: τx only; a field without entries has neither slider nor axis.
  assert.deepEqual(r.filter((s) => s.live).map((s) => [s.path, s.live.id]), [['thrust.tau[0]', 'taux']]);
  assert.equal(r[6].sweep, null);
  assert.equal(r[6].symbol, 'x'); // no symbol: its label
  const s = scalars(snake);
  assert.deepEqual(s.filter((x) => x.live).map((x) => [x.live.id, x.live.blend_s]), [['alpha', 0.5], ['omega', 0.5]]);
  assert.equal(s.find((x) => x.path === 'snake.kp').symbol, 'K_p');
});

test("the sweep axes: the registry's fields with sweep values, then the distance", async () => {
  await loadAxes();
  assert.deepEqual(axisFields('snake').map((f) => f.path), ['links', 'gait.pattern', 'gait.alpha_deg', 'gait.omega_deg_s', 'snake.kp', 'stop.distance_m']);
  assert.deepEqual(axisFields('rov').map((f) => f.path), ['thrust.tau[0]', 'thrust.tau[1]', 'thrust.tau[2]', 'thrust.tau[3]', 'thrust.tau[4]', 'thrust.tau[5]', 'stop.distance_m']);
  // A new form starts with α and ω for the snake, τx for the ROV.
  assert.deepEqual(axisFields('snake').filter((f) => f.def.first).map((f) => f.path), ['gait.alpha_deg', 'gait.omega_deg_s']);
  assert.deepEqual(axisFields('rov').filter((f) => f.def.first).map((f) => f.path), ['thrust.tau[0]']);
  assert.deepEqual(axisFields('rov')[0].def, { from: 1000, to: 4000, count: 4, first: true });
  assert.deepEqual(axisFields('snake').map((f) => f.type), ['int', 'string', 'num', 'num', 'num', 'num']);
});

test('an axis by its short or full path; an unknown path names itself', async () => {
  await loadAxes();
  assert.equal(canonical('links'), 'snake.links');
  assert.equal(canonical('gait.alpha_deg'), 'gait.alpha_deg');
  assert.equal(fieldOf('snake.links').sym, 'n');
  assert.equal(fieldOf('links'), fieldOf('snake.links'));
  assert.equal(fieldOf('thrust.tau[0]').name, 'τ₁ surge force X');
  assert.deepEqual(fieldOf('rov.mass_kg'), { path: 'rov.mass_kg', full: 'rov.mass_kg', name: 'rov.mass_kg', sym: 'rov.mass_kg', unit: '', type: 'num', def: {} });
  assert.equal(withUnit(fieldOf('gait.omega_deg_s')), 'ω (deg/s)');
  assert.equal(valueText(fieldOf('gait.omega_deg_s'), 90), '90 deg/s');
  assert.equal(valueText(fieldOf('links'), 10), '10'); // a count has no unit after it
  assert.equal(valueText(fieldOf('gait.pattern'), 'eel'), 'eel');
  assert.equal(robotTitle('rov'), 'ROV');
  assert.equal(robotTitle(undefined), 'Snake robot'); // a request without robot: the default, the first
  assert.equal(robotTitle('crab'), 'crab');
});
