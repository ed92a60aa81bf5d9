// View 5: sweeps — a base run (the paper's preset with a few fields changed) and axes, the points
// run on the server (POST /api/v1/sweeps), their progress, and the results: COT and energy against
// the first numeric axis, a COT heat map for two axes, and a table with a link to each run.
import { presets, createSweep, getSweep, listSweeps, sweepResults, SWEEP_ACTIVE, ApiError } from './api.js';
import { SweepProgress } from './progress.js';
import { Heatmap } from './heatmap.js';
import { linePlot, AXIS } from './plot.js';
import { $, $$, h, fmt, shortId, setPath, showErrors } from './util.js';

// The fields an axis can sweep: [path, name, symbol (plots), unit, type, default values].
const FIELDS = {
  snake: [
    ['links', 'Links n', 'n', 'count', 'int', { list: '5, 10, 20' }],
    ['gait.pattern', 'Gait pattern', 'pattern', '', 'string', { list: 'lateral, eel' }],
    ['gait.alpha_deg', 'α amplitude', 'α', 'deg', 'num', { from: 20, to: 40, count: 3 }],
    ['gait.omega_deg_s', 'ω angular frequency', 'ω', 'deg/s', 'num', { from: 60, to: 180, count: 3 }],
    ['gait.delta_deg', 'δ phase offset', 'δ', 'deg', 'num', { from: 20, to: 60, count: 3 }],
    ['gait.gamma_deg', 'γ joint offset', 'γ', 'deg', 'num', { from: -10, to: 10, count: 3 }],
    ['snake.kp', 'kp joint gain', 'kp', 'N·m/rad', 'num', { from: 100, to: 300, count: 3 }],
    ['snake.kd', 'kd joint gain', 'kd', 'N·m·s/rad', 'num', { from: 2, to: 8, count: 3 }],
    ['stop.distance_m', 'Distance to travel', 'd', 'm', 'num', { from: 1, to: 4, count: 4 }],
  ],
  rov: [
    ['thrust.tau[0]', 'τ₁ surge force X', 'τx', 'N', 'num', { from: 1000, to: 4000, count: 4 }],
    ['thrust.tau[1]', 'τ₂ sway force Y', 'τy', 'N', 'num', { from: -500, to: 500, count: 3 }],
    ['thrust.tau[2]', 'τ₃ heave force Z', 'τz', 'N', 'num', { from: -500, to: 500, count: 3 }],
    ['thrust.tau[3]', 'τ₄ roll moment K', 'τK', 'N·m', 'num', { from: -100, to: 100, count: 3 }],
    ['thrust.tau[4]', 'τ₅ pitch moment M', 'τM', 'N·m', 'num', { from: -100, to: 100, count: 3 }],
    ['thrust.tau[5]', 'τ₆ yaw moment N', 'τN', 'N·m', 'num', { from: -100, to: 100, count: 3 }],
    ['stop.distance_m', 'Distance to travel', 'd', 'm', 'num', { from: 1, to: 4, count: 4 }],
  ],
};
const fieldList = (robot) => FIELDS[robot].map(([path, name, sym, unit, type, def]) => ({ path, name, sym, unit, type, def }));
// The server names a bare snake parameter by its full path in errors ("links" → "snake.links").
const canonical = (path) => (path === 'links' ? 'snake.links' : path);
const fieldOf = (path) => {
  for (const robot of ['snake', 'rov']) {
    const f = fieldList(robot).find((x) => x.path === path || canonical(x.path) === canonical(path));
    if (f) return f;
  }
  return { path, name: path, sym: path, unit: '', type: 'num', def: {} };
};
const withUnit = (f) => (f.unit ? `${f.sym} (${f.unit})` : f.sym);
const valueText = (f, v) => `${typeof v === 'number' ? fmt(v) : v}${f.unit && f.unit !== 'count' ? ` ${f.unit}` : ''}`;

const RESULT_COLUMNS = [
  ['time_s', 'Time', 's'], ['distance_m', 'Distance', 'm'], ['energy_j', 'Energy E', 'J'], ['cot', 'COT', '–'],
  ['mean_power_w', 'Mean power', 'W'], ['mean_speed_m_s', 'Mean speed', 'm/s'],
];

let form;
let rowSeq = 0;
let presetCache = null;
let progress;
let heatmap;
let cur = null; // the sweep on screen
let token = 0;

const robot = () => form.elements['sw-robot'].value;

/* ---------- the form ---------- */

function axisRows() { return $$('#sw-axis-list > li'); }

function unitSpan(f) { return f.unit ? `(${f.unit})` : ''; }

function setDefaults(row, f) {
  const { mode, from, to, count, list } = row.els;
  const d = f.def;
  mode.querySelector('option[value="range"]').disabled = f.type === 'string';
  mode.value = d.list !== undefined ? 'list' : 'range';
  from.value = d.from ?? '';
  to.value = d.to ?? '';
  count.value = d.count ?? 3;
  list.value = d.list ?? '';
}

function syncRow(row) {
  const f = fieldOf(row.els.path.value);
  const isList = row.els.mode.value === 'list';
  for (const el of $$('.unit[data-unit]', row)) el.textContent = el.dataset.unit === 'count' ? '(points)' : unitSpan(f);
  for (const el of $$('[data-range]', row)) el.hidden = isList;
  $('[data-list]', row).hidden = !isList;
  row.els.preview.textContent = previewText(row);
  syncCount();
}

/** The values of a row as the server would expand them (for the preview and the count only). */
function rowValues(row, mode = row.els.mode.value) {
  const { from, to, count, list } = row.els;
  if (mode === 'list') {
    const items = list.value.split(',').map((s) => s.trim()).filter((s) => s !== '');
    return items.length ? items : null;
  }
  const a = Number(from.value), b = Number(to.value), n = Number(count.value);
  if (from.value.trim() === '' || to.value.trim() === '' || !Number.isFinite(a) || !Number.isFinite(b) || !Number.isInteger(n) || n < 1) return null;
  if (n === 1) return [a];
  return Array.from({ length: n }, (_, i) => a + ((b - a) * i) / (n - 1));
}

function previewText(row) {
  const v = rowValues(row);
  if (!v) return '';
  const f = fieldOf(row.els.path.value);
  const one = (x) => fmt(Number.isFinite(Number(x)) ? Number(x) : x);
  const shown = v.length > 8 ? [...v.slice(0, 4).map(one), '…', ...v.slice(-2).map(one)] : v.map(one);
  return `${v.length} value${v.length === 1 ? '' : 's'}: ${shown.join(', ')}${f.unit && f.unit !== 'count' ? ` ${f.unit}` : ''}`;
}

function syncCount() {
  const rows = axisRows();
  const counts = rows.map((r) => rowValues(r)?.length ?? null);
  const out = $('#sw-count');
  if (!rows.length) out.textContent = 'Add an axis';
  else if (counts.some((c) => c === null)) out.textContent = '— points (an axis is incomplete)';
  else {
    const n = counts.reduce((a, b) => a * b, 1);
    out.textContent = `${n} point${n === 1 ? '' : 's'}${counts.length > 1 ? ` (${counts.join(' × ')})` : ''}`;
  }
  $('[data-testid="sweep-start"]', form).disabled = !rows.length;
}

function renumber() {
  axisRows().forEach((row, i) => {
    $('legend', row).textContent = `Axis ${i + 1}`;
    row.els.remove.setAttribute('aria-label', `Remove axis ${i + 1}`);
  });
  $('#sw-add-axis').disabled = axisRows().length >= fieldList(robot()).length;
}

function addAxis(path) {
  const k = ++rowSeq, id = (p) => `ax${k}-${p}`;
  const fields = fieldList(robot());
  const used = new Set(axisRows().map((r) => r.els.path.value));
  const f = fields.find((x) => x.path === path) || fields.find((x) => !used.has(x.path) && x.type === 'num') || fields[0];
  const els = {
    path: h('select', { id: id('path'), 'data-testid': 'axis-path', 'data-part': 'path' },
      ...fields.map((x) => h('option', { value: x.path }, `${x.name}${x.unit ? ` (${x.unit})` : ''}`))),
    mode: h('select', { id: id('mode'), 'data-testid': 'axis-mode', 'data-part': 'mode' },
      h('option', { value: 'range' }, 'range'), h('option', { value: 'list' }, 'list')),
    from: h('input', { id: id('from'), type: 'number', step: 'any', 'data-testid': 'axis-from', 'data-part': 'range.from' }),
    to: h('input', { id: id('to'), type: 'number', step: 'any', 'data-testid': 'axis-to', 'data-part': 'range.to' }),
    count: h('input', { id: id('count'), type: 'number', step: '1', min: '1', 'data-testid': 'axis-count', 'data-part': 'range.count' }),
    list: h('input', { id: id('list'), type: 'text', 'data-testid': 'axis-list', 'data-part': 'values', autocomplete: 'off', spellcheck: 'false', 'aria-describedby': id('preview') }),
    remove: h('button', { type: 'button', class: 'small danger', 'data-testid': 'axis-remove' }, 'Remove'),
    preview: h('p', { class: 'hint axis-preview', id: id('preview') }),
    errors: h('div', { class: 'axis-errors' }),
  };
  els.path.value = f.path;
  const lab = (for_, text, unit) => h('label', { for: for_ }, text, ' ', h('span', { class: 'unit', 'data-unit': unit }));
  const row = h('li', { class: 'axis-row', 'data-testid': 'sweep-axis' },
    h('fieldset', {},
      h('legend', {}, 'Axis'),
      h('div', { class: 'axis-grid' },
        h('div', { class: 'field f-path' }, h('label', { for: id('path') }, 'Field'), els.path),
        h('div', { class: 'field f-mode' }, h('label', { for: id('mode') }, 'Values as'), els.mode),
        h('div', { class: 'field', 'data-range': '' }, lab(id('from'), 'From', 'field'), els.from),
        h('div', { class: 'field', 'data-range': '' }, lab(id('to'), 'To', 'field'), els.to),
        h('div', { class: 'field', 'data-range': '' }, lab(id('count'), 'Count', 'count'), els.count),
        h('div', { class: 'field f-list', 'data-list': '' }, lab(id('list'), 'Values, comma-separated', 'field'), els.list),
        h('div', { class: 'f-remove' }, els.remove)),
      els.preview, els.errors));
  row.els = els;
  setDefaults(row, f);
  els.path.addEventListener('change', () => { setDefaults(row, fieldOf(els.path.value)); clearRowErrors(row); syncRow(row); });
  els.mode.addEventListener('change', () => {
    // A range switched to an empty list carries its values over.
    const v = rowValues(row, 'range');
    if (els.mode.value === 'list' && v && els.list.value.trim() === '') els.list.value = v.map((x) => fmt(x, 6)).join(', ');
    syncRow(row);
  });
  for (const el of [els.from, els.to, els.count, els.list]) el.addEventListener('input', () => syncRow(row));
  els.remove.addEventListener('click', () => {
    const next = row.nextElementSibling || row.previousElementSibling;
    row.remove();
    renumber();
    syncCount();
    (next ? next.els.path : $('#sw-add-axis')).focus();
  });
  $('#sw-axis-list').append(row);
  renumber();
  syncRow(row);
  return row;
}

function defaultAxes() {
  $('#sw-axis-list').replaceChildren();
  if (robot() === 'snake') { addAxis('gait.alpha_deg'); addAxis('gait.omega_deg_s'); } else addAxis('thrust.tau[0]');
}

function syncRobot() {
  for (const el of $$('#sw-base [data-robot]')) {
    const on = el.dataset.robot === robot();
    el.hidden = !on;
    for (const c of $$('input, select', el)) c.disabled = !on;
  }
  defaultAxes();
  clearErrors();
}

const baseControls = () => $$('#sw-base [data-path]').filter((el) => !el.disabled);

async function fillFromPreset() {
  try {
    presetCache = presetCache || await presets();
    const p = presetCache.snake;
    $('#sw-links').value = String(p.snake.links);
    $('#sw-pattern').value = p.gait.pattern;
    $('#sw-distance').value = String(p.stop.distance_m);
  } catch (err) {
    showErrors($('#sweep-errors'), [`Could not load the presets: ${err.message}`]);
  }
}

/** The sweep request: the preset with the base fields, no time series, and one entry per axis row. */
async function buildSpec() {
  presetCache = presetCache || await presets();
  const base = structuredClone(presetCache[robot()]);
  base.output = { ...(base.output || {}), rate_hz: 0 };
  for (const el of baseControls()) {
    const raw = el.value.trim();
    if (raw === '') continue;
    const v = el.dataset.type === 'string' ? raw : Number(raw);
    setPath(base, el.dataset.path, v);
    if (el.dataset.also) setPath(base, el.dataset.also, v);
  }
  const axes = axisRows().map((row) => {
    const { path, mode, from, to, count, list } = row.els;
    if (mode.value === 'list') {
      const values = list.value.split(',').map((s) => s.trim()).filter((s) => s !== '')
        .map((s) => (s !== '' && Number.isFinite(Number(s)) ? Number(s) : s));
      return { path: path.value, values };
    }
    const num = (el) => (el.value.trim() === '' || !Number.isFinite(Number(el.value)) ? null : Number(el.value));
    return { path: path.value, range: { from: num(from), to: num(to), count: num(count) } };
  });
  return { base, axes };
}

function clearRowErrors(row) {
  row.els.errors.replaceChildren();
  for (const el of $$('[aria-invalid]', row)) el.removeAttribute('aria-invalid');
  for (const el of $$('[data-part]', row)) el.removeAttribute('aria-describedby');
  row.els.list.setAttribute('aria-describedby', row.els.preview.id);
}

function clearErrors() {
  for (const row of axisRows()) clearRowErrors(row);
  for (const el of $$('#sw-base .field-error')) el.remove();
  for (const el of $$('#sw-base [aria-invalid]')) { el.removeAttribute('aria-invalid'); el.removeAttribute('aria-describedby'); }
  showErrors($('#sweep-errors'), []);
}

/**
 * Places each {field, value, limit} of a 422: "axes[i].range.from" and the like at that part of
 * row i, a field an axis sweeps beside that axis (the axis decides its value), a base field beside
 * its control; anything else in the box under the form.
 */
function placeErrors(err) {
  const rows = axisRows(), orphans = [];
  for (const e of err.errors) {
    const text = `${e.limit}${e.value !== undefined ? ` (got ${JSON.stringify(e.value)})` : ''}`;
    const m = /^axes\[(\d+)\](?:\.(.+))?$/.exec(e.field || '');
    let row = null, part = null;
    if (m && rows[Number(m[1])]) { row = rows[Number(m[1])]; part = m[2] || null; }
    if (!row) row = rows.find((r) => canonical(r.els.path.value) === canonical(e.field || '')) || null;
    if (row) {
      const mode = row.els.mode.value;
      const target = part ? $(`[data-part="${part === 'range.step' ? 'range.count' : part}"]`, row) || row.els.path
        : mode === 'list' ? row.els.list : row.els.from;
      const targets = part ? [target] : mode === 'list' ? [row.els.list] : [row.els.from, row.els.to, row.els.count];
      for (const t of targets) t.setAttribute('aria-invalid', 'true');
      const id = `err-${row.els.path.id}-${row.els.errors.childElementCount}`;
      row.els.errors.append(h('p', { class: 'field-error', id, 'data-testid': 'axis-error', 'data-error-for': e.field }, `${e.field}: ${text}`));
      target.setAttribute('aria-describedby', [row.els.preview.id, id].join(' '));
      continue;
    }
    const el = baseControls().find((c) => c.dataset.path === e.field || c.dataset.also === e.field);
    if (el) {
      const id = `err-${el.id}`;
      el.setAttribute('aria-invalid', 'true');
      el.setAttribute('aria-describedby', id);
      $(`#${id}`)?.remove();
      el.closest('.field').append(h('p', { class: 'field-error', id, 'data-testid': `error-${e.field}`, 'data-error-for': e.field }, text));
      continue;
    }
    orphans.push(`${e.field || 'request'}: ${text}`);
  }
  const head = `${err.problem.title || 'Error'} (HTTP ${err.status})${err.problem.detail ? `: ${err.problem.detail}` : ''}`;
  showErrors($('#sweep-errors'), [head, ...orphans]);
  $('[aria-invalid="true"]', form)?.focus();
}

async function submit(ev) {
  ev.preventDefault();
  clearErrors();
  const btn = $('[data-testid="sweep-start"]', form), status = $('#sw-status');
  if (!axisRows().length) { showErrors($('#sweep-errors'), ['Add at least one axis.']); return; }
  btn.disabled = true;
  status.textContent = 'Submitting…';
  try {
    const s = await createSweep(await buildSpec());
    status.textContent = `Sweep ${s.id} started: ${s.total} points`;
    location.hash = `#/sweeps/${s.id}`;
  } catch (err) {
    status.textContent = '';
    if (err instanceof ApiError) placeErrors(err);
    else showErrors($('#sweep-errors'), [`Could not reach the server: ${err.message}`]);
  } finally {
    btn.disabled = !axisRows().length;
  }
}

/* ---------- the list of sweeps ---------- */

function describeSpec(spec) {
  if (spec?.study === 'paper') return `the paper's studies${spec.quick ? ' (quick)' : ''}`;
  const robotName = spec?.base?.robot === 'rov' ? 'ROV' : 'snake';
  const axes = (spec?.axes || []).map((a) => `${fieldOf(a.path).sym} (${Array.isArray(a.values) ? a.values.length : '?'})`);
  return `${robotName}: ${axes.join(' × ') || 'no axes'}`;
}

const sweepHref = (s) => (s.spec?.study === 'paper' ? `#/paper/${s.id}` : `#/sweeps/${s.id}`);

let listSeq = 0; // only the newest list request's answer is shown

async function loadList() {
  const body = $('#sw-list-body');
  const my = ++listSeq;
  try {
    const { items } = await listSweeps();
    if (my !== listSeq) return;
    const rows = items.map((s) => h('tr', { 'data-testid': 'sweep-list-row', 'data-id': s.id, 'data-status': s.status, class: cur?.id === s.id ? 'current' : undefined },
      h('td', {}, h('a', { href: sweepHref(s), title: s.id, 'aria-label': `Open sweep ${s.id}: ${describeSpec(s.spec)}` }, describeSpec(s.spec)),
        h('div', { class: 'muted small' }, new Date(s.created_at).toLocaleString(undefined, { dateStyle: 'short', timeStyle: 'medium' }), ' · ', shortId(s.id))),
      h('td', { class: 'num' }, `${s.done}/${s.total}`, s.failed ? h('div', { class: 'muted small' }, `${s.failed} failed`) : ''),
      h('td', {}, h('span', { class: 'badge', 'data-status': s.status }, s.status))));
    if (!rows.length) rows.push(h('tr', {}, h('td', { colspan: 3, class: 'empty' }, 'No sweeps yet.')));
    body.replaceChildren(...rows);
  } catch (err) {
    if (my !== listSeq) return;
    body.replaceChildren(h('tr', {}, h('td', { colspan: 3, class: 'empty' }, `Could not list the sweeps: ${err.message}`)));
  }
}

/* ---------- one sweep: progress and results ---------- */

function clearResults() {
  for (const p of cur?.plots || []) p.destroy();
  $('#sweep-results').hidden = true;
  $('#sw-results-body').replaceChildren();
  showErrors($('#sweep-results-errors'), []);
}

function leaveCurrent() {
  token++;
  progress.clear();
  clearResults();
  cur = null;
}

async function show(id) {
  leaveCurrent();
  const my = token;
  $('#sweep-current').hidden = false;
  $('#sweep-id').textContent = id;
  $('#sweep-desc').textContent = 'Loading…';
  try {
    const s = await getSweep(id);
    if (my !== token) return;
    cur = { id, sweep: s, paper: s.spec?.study === 'paper', plots: [], plotKey: null, lastFetch: 0, fetching: false, again: false, shownDone: -1, shownStatus: null };
    const desc = $('#sweep-desc');
    desc.replaceChildren(`${describeSpec(s.spec)} · ${s.total} points · created ${new Date(s.created_at).toLocaleString()}`);
    if (cur.paper) desc.append(' · ', h('a', { href: `#/paper/${id}` }, 'open its report in the Paper view'));
    for (const tr of $$('#sw-list-body tr')) tr.classList.toggle('current', tr.dataset.id === id);
    progress.watch(id, s);
  } catch (err) {
    if (my !== token) return;
    $('#sweep-desc').textContent = err instanceof ApiError && err.status === 404 ? `No sweep with id ${id}.` : `Could not load the sweep: ${err.message}`;
  }
}

function onUpdate(s) {
  const c = cur;
  if (!c || c.id !== s.id) return;
  const wasActive = SWEEP_ACTIVE.has(c.sweep.status), active = SWEEP_ACTIVE.has(s.status);
  c.sweep = s;
  if (wasActive && !active) loadList();
  if (c.paper) return;
  // Results while it runs (at most every 1.5 s), and once more when it has stopped.
  const changed = s.done !== c.shownDone || s.status !== c.shownStatus;
  if (changed && (!active || Date.now() - c.lastFetch > 1500)) fetchResults();
}

async function fetchResults() {
  const c = cur;
  if (c.fetching) { c.again = true; return; }
  c.fetching = true;
  c.lastFetch = Date.now();
  try {
    const r = await sweepResults(c.id);
    if (cur !== c) return;
    c.shownDone = r.done;
    c.shownStatus = r.status;
    renderResults(c, r);
    showErrors($('#sweep-results-errors'), []);
  } catch (err) {
    if (cur === c) showErrors($('#sweep-results-errors'), [`Could not load the results: ${err.message}${err.status ? ` (HTTP ${err.status})` : ''}`]);
  } finally {
    c.fetching = false;
    if (c.again && cur === c) { c.again = false; fetchResults(); }
  }
}

const keyOf = (vals) => JSON.stringify(vals);
function product(lists) {
  return lists.reduce((acc, l) => acc.flatMap((a) => l.map((v) => [...a, v])), [[]]);
}
const sortedValues = (a) => (a.values.every((v) => typeof v === 'number') ? [...new Set(a.values)].sort((x, y) => x - y) : [...new Set(a.values)]);

const isNumeric = (a) => a.values.every((v) => typeof v === 'number');

function renderResults(c, r) {
  c.results = r;
  const axes = r.axes || [];
  const byPoint = new Map(r.rows.map((row) => [keyOf(axes.map((a) => row.point?.[a.path])), row]));
  // The x axis: the first numeric one, unless another was chosen in "Plot against".
  const numericAxes = axes.filter(isNumeric);
  if (!numericAxes.some((a) => a.path === c.xPath)) c.xPath = numericAxes[0]?.path ?? axes[0]?.path;
  const xi = Math.max(0, axes.findIndex((a) => a.path === c.xPath));
  const numeric = axes.length > 0 && isNumeric(axes[xi]);
  const xAxis = axes[xi], xf = xAxis ? fieldOf(xAxis.path) : null;
  const others = axes.filter((_, i) => i !== xi);
  const groups = product(others.map((a) => a.values));
  const pointOf = (x, g) => axes.map((_, i) => (i === xi ? x : g[i < xi ? i : i - 1]));
  $('#sweep-results').hidden = false;
  const pick = $('#sw-plot-x');
  $('#sw-plot-x-field').hidden = numericAxes.length < 2;
  if (pick.dataset.key !== `${r.sweep_id}`) {
    pick.replaceChildren(...numericAxes.map((a) => h('option', { value: a.path }, `${fieldOf(a.path).name}${fieldOf(a.path).unit ? ` (${fieldOf(a.path).unit})` : ''}`)));
    pick.dataset.key = r.sweep_id;
  }
  pick.value = c.xPath;

  // COT and energy against the first numeric axis, one series per value of the other axes.
  const note = $('#sw-plot-note');
  if (numeric) {
    const xs = sortedValues(xAxis);
    const key = `${r.sweep_id}:${c.xPath}:${xs.length}:${groups.length}`;
    const labels = groups.map((g) => (others.length ? others.map((a, k) => `${fieldOf(a.path).sym} = ${valueText(fieldOf(a.path), g[k])}`).join(', ') : null));
    if (c.plotKey !== key) {
      for (const p of c.plots) p.destroy();
      const series = (name) => labels.map((l) => ({ label: l || name, points: { show: true, size: 7 } }));
      // Past ten series a legend is more clutter than help: the heat map and the table name the points.
      // Tick labels with enough digits for a narrow range (uPlot's would repeat "0.06").
      const opts = (yLabel) => ({
        legend: { show: labels.length > 1 && labels.length <= 10 },
        axes: [{ ...AXIS, label: withUnit(xf), size: 40 }, { ...AXIS, label: yLabel, size: 64, values: (u, splits) => splits.map((v) => fmt(v, 4)) }],
      });
      c.plots = [
        linePlot($('#sw-plot-cot'), { xLabel: withUnit(xf), yLabel: 'COT (–)', height: 260, series: series('COT'), opts: opts('COT (–)') }),
        linePlot($('#sw-plot-energy'), { xLabel: withUnit(xf), yLabel: 'E (J)', height: 260, series: series('E'), opts: opts('E (J)') }),
      ];
      c.plotKey = key;
      $('#sw-plot-cot figcaption').textContent = `Cost of transport COT (–) against ${xf.name}${xf.unit ? ` (${xf.unit})` : ''}`;
      $('#sw-plot-energy figcaption').textContent = `Energy E (J) against ${xf.name}${xf.unit ? ` (${xf.unit})` : ''}`;
    }
    const col = (k) => groups.map((g) => xs.map((x) => {
      const row = byPoint.get(keyOf(pointOf(x, g)));
      return row && typeof row[k] === 'number' ? row[k] : null;
    }));
    const [cot, energy] = [col('cot'), col('energy_j')];
    c.plots[0].setData([xs, ...cot]);
    c.plots[1].setData([xs, ...energy]);
    for (const [el, ys] of [[$('#sw-plot-cot'), cot], [$('#sw-plot-energy'), energy]]) {
      el.dataset.series = String(groups.length);
      el.dataset.points = String(ys.flat().filter((v) => v !== null).length);
    }
    note.textContent = groups.length > 10 ? `${groups.length} series, one per ${others.length > 1 ? 'combination of ' : 'value of '}${others.map((a) => fieldOf(a.path).sym).join(', ')} (no legend: see the table).` : '';
  } else {
    note.textContent = 'No numeric axis to plot against: see the table.';
  }
  if (axes.length > 2) note.textContent = `${note.textContent} The heat map is drawn for sweeps of two axes.`.trim();
  $('.sweep-plots').hidden = !numeric;

  // The heat map for two axes.
  const fig = $('#sw-heat');
  fig.hidden = axes.length !== 2;
  if (axes.length === 2) {
    const yAxis = axes[1 - xi], yf = fieldOf(yAxis.path);
    const xs = sortedValues(xAxis), ys = sortedValues(yAxis);
    const cell = (i, j) => {
      const pt = xi === 0 ? [xs[i], ys[j]] : [ys[j], xs[i]];
      const row = byPoint.get(keyOf(pt));
      const where = `${xf.sym} = ${valueText(xf, xs[i])}, ${yf.sym} = ${valueText(yf, ys[j])}`;
      if (!row) return { state: 'pending', title: `${where}: ${SWEEP_ACTIVE.has(r.status) ? 'not finished yet' : 'not run'}` };
      if (row.status !== 'completed' || typeof row.cot !== 'number') return { state: 'failed', run_id: row.run_id, label: row.status === 'completed' ? 'no COT' : row.status, title: `${where}: ${row.status}${typeof row.cot === 'number' ? '' : ', no COT'} (run ${row.run_id})` };
      return { state: 'ok', value: row.cot, run_id: row.run_id, title: `${where}: COT ${fmt(row.cot)}, E ${fmt(row.energy_j)} J, ${fmt(row.time_s)} s, ${fmt(row.mean_speed_m_s)} m/s` };
    };
    $('#sw-heat-caption').textContent = `Cost of transport COT (–) over ${xf.name} and ${yf.name}: hover or focus a cell for its values, click it to open the run`;
    heatmap.set({ xs, ys, xLabel: withUnit(xf), yLabel: withUnit(yf), valueLabel: 'COT (–)', cells: cell });
  }

  renderTable(axes, r);
}

function renderTable(axes, r) {
  const head = [h('th', { scope: 'col' }, '#'),
    ...axes.map((a) => { const f = fieldOf(a.path); return h('th', { scope: 'col', title: a.path }, f.sym, f.unit && f.unit !== 'count' ? h('span', { class: 'unit' }, ` (${f.unit})`) : ''); }),
    h('th', { scope: 'col' }, 'Status'),
    ...RESULT_COLUMNS.map(([, name, unit]) => h('th', { scope: 'col' }, name, h('span', { class: 'unit' }, ` (${unit})`))),
    h('th', { scope: 'col' }, 'Run')];
  $('#sw-results-head').replaceChildren(...head);
  const rows = [...r.rows].sort((a, b) => a.index - b.index).map((row) => h('tr', { 'data-testid': 'sweep-result-row', 'data-index': row.index, 'data-status': row.status },
    h('td', { class: 'num' }, String(row.index)),
    ...axes.map((a) => { const v = row.point?.[a.path]; return h('td', { class: typeof v === 'number' ? 'num' : '' }, typeof v === 'number' ? fmt(v) : String(v ?? '—')); }),
    h('td', {}, h('span', { class: 'badge', 'data-status': row.status }, row.status)),
    ...RESULT_COLUMNS.map(([k]) => h('td', { class: 'num', 'data-col': k }, fmt(row[k]))),
    h('td', { class: 'nowrap' }, row.run_id ? h('a', { href: `#/live/${row.run_id}`, title: row.run_id, 'aria-label': `Open run ${row.run_id}` }, shortId(row.run_id)) : '—')));
  if (!rows.length) rows.push(h('tr', {}, h('td', { colspan: head.length, class: 'empty' }, 'No point has finished yet.')));
  $('#sw-results-body').replaceChildren(...rows);
  $('#sw-table-caption').textContent = `${r.rows.length} of ${r.total} points finished, in grid order`;
}

/* ---------- the view ---------- */

export function openSweeps(id) {
  loadList();
  if (!id) { leaveCurrent(); $('#sweep-current').hidden = true; return; }
  if (cur?.id === id && progress.id === id) return;
  show(id);
}

export function leaveSweeps() { leaveCurrent(); }

export function initSweeps() {
  form = $('#sweep-form');
  progress = new SweepProgress($('#sweep-progress-box'), { onUpdate, what: 'sweep' });
  heatmap = new Heatmap($('#sw-heat'), { onOpen: (cell) => { location.hash = `#/live/${cell.run_id}`; } });
  for (const r of form.elements['sw-robot']) r.addEventListener('change', syncRobot);
  $('#sw-add-axis').addEventListener('click', () => { const row = addAxis(); row.els.path.focus(); });
  $('#sw-refresh').addEventListener('click', loadList);
  $('#sw-plot-x').addEventListener('change', (e) => {
    if (!cur?.results) return;
    cur.xPath = e.target.value;
    renderResults(cur, cur.results);
  });
  form.addEventListener('submit', submit);
  syncRobot();
  fillFromPreset();
}
