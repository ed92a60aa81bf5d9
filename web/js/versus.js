// View 4: the paper's snake and ROV presets over the same distance, side by side.
import { presets, createRun, waitRun, TERMINAL } from './api.js';
import { $, h, fmt, showErrors } from './util.js';

const ROWS = [
  ['Status', 'status', ''], ['Energy E', 'energy_j', 'J'], ['Cost of transport', 'cot', '–'], ['Time', 'time_s', 's'],
  ['Mean power', 'mean_power_w', 'W'], ['Mean speed', 'mean_speed_m_s', 'm/s'], ['Distance', 'distance_m', 'm'], ['Mass', 'mass_kg', 'kg'],
];

let busy = false;

function render(snake, rov) {
  const t = $('#versus-table');
  t.tBodies[0].replaceChildren(...ROWS.map(([name, key, unit]) => {
    const a = key === 'status' ? snake.status : snake.result?.[key];
    const b = key === 'status' ? rov.status : rov.result?.[key];
    const ratio = typeof a === 'number' && typeof b === 'number' && a !== 0 ? `${fmt(b / a, 3)} ×` : '';
    return h('tr', { 'data-key': key }, h('th', { scope: 'row' }, name, unit ? h('span', { class: 'unit' }, ` (${unit})`) : ''),
      h('td', { class: 'num', 'data-testid': `versus-snake-${key}` }, typeof a === 'number' ? fmt(a, 5) : (a ?? '—')),
      h('td', { class: 'num', 'data-testid': `versus-rov-${key}` }, typeof b === 'number' ? fmt(b, 5) : (b ?? '—')),
      h('td', { class: 'num' }, ratio));
  }));
  t.tBodies[0].append(h('tr', {}, h('th', { scope: 'row' }, 'Runs'),
    h('td', {}, h('a', { href: `#/live/${snake.id}` }, snake.id)), h('td', {}, h('a', { href: `#/live/${rov.id}` }, rov.id)), h('td', {})));
  t.hidden = false;
}

async function run(ev) {
  ev.preventDefault();
  if (busy) return;
  busy = true;
  const btn = $('[data-testid="versus-start"]');
  const status = $('#versus-status');
  btn.disabled = true;
  showErrors($('#versus-errors'), []);
  try {
    const d = Number($('#v-distance').value);
    const p = await presets();
    const reqs = ['snake', 'rov'].map((k) => ({ ...p[k], stop: { ...p[k].stop, distance_m: d } }));
    status.textContent = 'Running both presets…';
    const created = await Promise.all(reqs.map((r) => createRun(r)));
    const done = await Promise.all(created.map((r) => waitRun(r.id, (x) => TERMINAL.has(x.status), { intervalMs: 250 })));
    render(done[0], done[1]);
    status.textContent = `Done: ${d} m each`;
  } catch (err) {
    status.textContent = '';
    const msgs = err.errors?.length ? err.errors.map((e) => `${e.field}: ${e.limit} (got ${JSON.stringify(e.value)})`) : [err.message];
    showErrors($('#versus-errors'), msgs);
  } finally {
    busy = false;
    btn.disabled = false;
  }
}

export function initVersus() {
  $('#versus-form').addEventListener('submit', run);
}
