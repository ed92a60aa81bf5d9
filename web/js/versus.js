// View 4: the paper's preset of every robot in the registry (the snake and the ROV) over the same
// distance, side by side, each relative to the first.
import { presets, createRun, waitRun, TERMINAL } from './api.js';
import { quantities, unitLabel } from './quantities.js';
import { loadRobots, shortTitle } from './robots.js';
import { $, h, fmt, showErrors } from './util.js';

// [key, label, unit]: the status, then the results.
const ROWS = [
  ['status', 'Status', ''],
  ...quantities('energy_j', ['cot', 'Cost of transport'], 'time_s', 'mean_power_w', 'mean_speed_m_s', 'distance_m', 'mass_kg'),
];

let busy = false;

const cellOf = (v) => h('td', { class: 'num' }, typeof v === 'number' ? fmt(v, 5) : (v ?? '—'));

/** One column per robot (runs[i] of robots[i]), then each robot after the first relative to the first. */
function render(robots, runs) {
  const t = $('#versus-table');
  const [base, ...others] = robots.map((r, i) => ({ r, run: runs[i] }));
  t.tHead.replaceChildren(h('tr', {}, h('th', { scope: 'col' }, 'Quantity'), ...robots.map((r) => h('th', { scope: 'col' }, shortTitle(r))),
    ...others.map(({ r }) => h('th', { scope: 'col' }, `${shortTitle(r)} / ${base.r.name}`))));
  t.caption.textContent = `Same distance; ${robots.map((r) => `${shortTitle(r)} metric ${r.default_metric}`).join(', ')} (the presets')`;
  const valueOf = (run, key) => (key === 'status' ? run.status : run.result?.[key]);
  t.tBodies[0].replaceChildren(...ROWS.map(([key, name, unit]) => {
    const a = valueOf(base.run, key);
    return h('tr', { 'data-key': key }, h('th', { scope: 'row' }, ...unitLabel(name, unit)),
      ...robots.map((r, i) => {
        const td = cellOf(valueOf(runs[i], key));
        td.dataset.testid = `versus-${r.name}-${key}`;
        return td;
      }),
      ...others.map(({ run }) => {
        const b = valueOf(run, key);
        return h('td', { class: 'num' }, typeof a === 'number' && typeof b === 'number' && a !== 0 ? `${fmt(b / a, 3)} ×` : '');
      }));
  }));
  t.tBodies[0].append(h('tr', {}, h('th', { scope: 'row' }, 'Runs'),
    ...runs.map((x) => h('td', {}, h('a', { href: `#/live/${x.id}` }, x.id))), ...others.map(() => h('td', {}))));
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
    const [robots, p] = await Promise.all([loadRobots(), presets()]);
    const reqs = robots.map(({ name }) => ({ ...p[name], stop: { ...p[name].stop, distance_m: d } }));
    status.textContent = robots.length === 2 ? 'Running both presets…' : `Running the ${robots.length} presets…`;
    const created = await Promise.all(reqs.map((r) => createRun(r)));
    const done = await Promise.all(created.map((r) => waitRun(r.id, (x) => TERMINAL.has(x.status), { intervalMs: 250 })));
    render(robots, done);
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
