// web/js/live-sliders.js: the live view's sliders from the registry (tests/web/registry-fixture.mjs)
// and the entries of robots.js. Expected bodies are the PATCH /inputs shapes of docs/streaming.md
// ({"gait": {...}, "blend_s"}, {"thrust": {"tau": [6 numbers]}}); the log texts are the event log's
// ("α = 45°", as tests/e2e/live-snake.spec.mjs reads it).
import './fake-dom.mjs';
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { serveRegistry } from './registry-fixture.mjs';
import { initSliders, showSliders, hideSliders, describeInputs } from '../../web/js/live-sliders.js';

const tick = (ms = 0) => new Promise((r) => setTimeout(r, ms));
const find = (el, pred) => (pred(el) ? el : (el.children || []).filter((c) => typeof c === 'object').map((c) => find(c, pred)).find(Boolean));
const byTestId = (root, id) => find(root, (el) => el.getAttribute?.('data-testid') === id);

serveRegistry();
const box = document.createElement('div');
const sent = [];
initSliders(box, (body, what) => sent.push([body, what]));

test('one group per robot, a slider per field with a live entry', async () => {
  await tick();
  assert.deepEqual(box.children.map((g) => g.getAttribute('id')), ['sliders-snake', 'sliders-rov']);
  assert.ok(byTestId(box.children[0], 'slider-alpha'));
  assert.ok(byTestId(box.children[0], 'slider-omega'));
  assert.equal(byTestId(box.children[0], 'slider-taux'), undefined);
  const taux = byTestId(box.children[1], 'slider-taux');
  assert.deepEqual([taux.getAttribute('min'), taux.getAttribute('max'), taux.getAttribute('step')], ['-5000', '5000', '100']);
  assert.equal(find(box.children[1], (el) => el.tagName === 'LABEL').textContent, 'τx surge thrust (N)');
});

test('a snake run: its group shown, a change sent as its gait value with the blend, the log names what changed', async () => {
  showSliders({ robot: 'snake', normalized_request: { gait: { alpha_deg: 30, omega_deg_s: 120 } } });
  await tick();
  assert.deepEqual(box.children.map((g) => g.hidden), [false, true]);
  const alpha = byTestId(box, 'slider-alpha');
  alpha.value = '45';
  alpha.fire('change');
  await tick(250); // the change is debounced by 200 ms
  assert.deepEqual(sent.pop(), [{ gait: { alpha_deg: 45 }, blend_s: 0.5 }, 'α = 45°']);
  const ev = (alpha_deg, omega_deg_s) => ({ event: 'inputs', gait: { pattern: 'lateral', alpha_deg, omega_deg_s }, blend_s: 0.5 });
  assert.deepEqual(describeInputs(ev(45, 120)), ['α = 45°']);
  assert.deepEqual(describeInputs(ev(45, 120)), []); // nothing changed since
  assert.deepEqual(describeInputs(ev(45, 150)), ['ω = 150°/s']);
});

test('an ROV run: τx sent as the whole thrust vector, the log shows the vector', async () => {
  showSliders({ robot: 'rov', normalized_request: { thrust: { tau: [2000, 0, 10, 0, 0, 0] } } });
  await tick();
  assert.deepEqual(box.children.map((g) => g.hidden), [true, false]);
  const taux = byTestId(box, 'slider-taux');
  taux.value = '2500';
  taux.fire('change');
  await tick(250);
  assert.deepEqual(sent.pop(), [{ thrust: { tau: [2500, 0, 10, 0, 0, 0] } }, 'τx = 2500 N']);
  assert.deepEqual(describeInputs({ event: 'inputs', thrust: { tau: [2500, 0, 10, 0, 0, 0] } }), ['Thrust τ = [2500, 0, 10, 0, 0, 0] N, N, N, N·m, N·m, N·m']);
});

test('without a run on screen nothing is sent or described', async () => {
  hideSliders();
  const taux = byTestId(box, 'slider-taux');
  taux.value = '3000';
  taux.fire('change');
  await tick(250);
  assert.deepEqual(sent, []);
  assert.deepEqual(describeInputs({ event: 'inputs', thrust: { tau: [3000, 0, 0, 0, 0, 0] } }), []);
});
