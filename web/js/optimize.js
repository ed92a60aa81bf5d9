// View 7: gait optimisation (docs/optimization.md, issue 16 part 3). The box and objective form
// (POST /api/v1/optimizations; the server's 422 beside each field it names), live progress (the
// optimisation polled: best so far against evaluations), the Pareto front of COT against speed
// over the runs already in the database for the same robot (front.js), a mission panel that
// recolours the front by range (mission.js, the formula of docs/mission.md), and a click on a
// front point that shows that gait's run in the Live view (animation and power).
import { api, createOptimization, getOptimization, cancelOptimization, ApiError } from './api.js';
import { linePlot } from './plot.js';
import { FrontPlot } from './front.js';
import { endurance, missionErrors, MISSION_DEFAULTS } from './mission.js';
import { duration } from './progress.js';
import { quantities, unitLabel, unitSuffix, newestOnly } from './quantities.js';
import { $, h, fmt, getPath, showErrors } from './util.js';

const POLL_MS = 250;
const MAX_POLLS = 4 * 3600 * 4; // four hours of polling at most
const PAGE = 500, MAX_PAGES = 4; // at most 2000 runs per overlay
const REPLAY_RATE_HZ = 50; // the evaluations are run without time series; a replay has them

const PARAMS = [
  { path: 'gait.alpha_deg', sym: 'α', name: 'α amplitude', unit: 'deg', min: 10, max: 60, on: true },
  { path: 'gait.omega_deg_s', sym: 'ω', name: 'ω angular frequency', unit: 'deg/s', min: 30, max: 210, on: true },
  { path: 'gait.delta_deg', sym: 'δ', name: 'δ phase offset', unit: 'deg', min: 10, max: 90, on: true },
  { path: 'gait.gamma_deg', sym: 'γ', name: 'γ joint offset', unit: 'deg', min: -10, max: 10, on: false },
];
const OBJECTIVES = [
  ['pareto', 'Pareto front: lowest COT and highest speed', ['cot', '-mean_speed_m_s']],
  ['cot', 'lowest COT', 'cot'],
  ['energy_j', 'lowest energy E', 'energy_j'],
  ['mean_power_w', 'lowest mean power', 'mean_power_w'],
  ['-mean_speed_m_s', 'highest mean speed', '-mean_speed_m_s'],
  ['-endurance.range_m', 'longest range (the mission panel’s figures)', '-endurance.range_m'],
];
const FRONT_COLUMNS = quantities('mean_speed_m_s', 'cot');
const MISSION_FIELDS = [
  ['battery_wh', 'Battery', 'Wh', 'any'], ['hotel_w', 'Hotel load', 'W', 'any'], ['propulsion_efficiency', 'Propulsion efficiency η', '–', 'any'],
];

let els = null;      // the view's elements
let fields = null;   // error key -> {input, err}
const following = newestOnly(); // the optimisation on screen: replies for an earlier one are dropped
let shown = null;    // {id, doc, front, varied}
let history = [];    // [[evaluations, best]]
let historyPlot = null, front = null;
let varyRows = [];   // the path of vary[i] as last sent

/* ---------- the form ---------- */

function field(key, id, label, unit, input) {
  const err = h('p', { class: 'field-error', id: `${id}-err`, 'data-testid': `opt-err-${key}`, hidden: true });
  input.id = id;
  input.setAttribute('aria-describedby', err.id);
  fields.set(key, { input, err });
  return h('div', { class: 'field' }, h('label', { for: id }, ...unitLabel(label, unit)), input, err);
}
const num = (value, attrs = {}) => h('input', { type: 'number', step: 'any', value, ...attrs });

function buildForm() {
  const boxRows = PARAMS.map((p, i) => {
    const on = h('input', { type: 'checkbox', id: `opt-on-${i}`, checked: p.on, 'data-testid': `opt-vary-${p.path}` });
    const err = h('p', { class: 'field-error', id: `opt-box-${i}-err`, hidden: true, 'data-testid': `opt-err-vary:${p.path}:path` });
    fields.set(`vary:${p.path}:path`, { input: on, err });
    const row = h('fieldset', { class: 'opt-box-row', 'data-path': p.path },
      h('legend', {}, h('label', { for: on.id }, on, ` ${p.name} `, h('span', { class: 'unit' }, `(${p.unit})`))),
      field(`vary:${p.path}:min`, `opt-min-${i}`, 'min', p.unit, num(p.min, { 'data-testid': `opt-min-${p.path}` })),
      field(`vary:${p.path}:max`, `opt-max-${i}`, 'max', p.unit, num(p.max, { 'data-testid': `opt-max-${p.path}` })), err);
    on.addEventListener('change', () => { for (const x of row.querySelectorAll('input[type=number]')) x.disabled = !on.checked; });
    for (const x of row.querySelectorAll('input[type=number]')) x.disabled = !on.checked;
    return row;
  });
  const pattern = h('select', {}, h('option', { value: 'lateral' }, 'lateral undulation'), h('option', { value: 'eel' }, 'eel-like'));
  const objective = h('select', { 'data-testid': 'opt-objective' }, ...OBJECTIVES.map(([v, label]) => h('option', { value: v }, label)));
  els.form.replaceChildren(
    h('fieldset', { class: 'opt-base' }, h('legend', {}, 'Snake'),
      field('base.snake.links', 'opt-links', 'Links', 'count', num(10, { step: 1, 'data-testid': 'opt-links' })),
      field('base.gait.pattern', 'opt-pattern', 'Gait pattern', '', pattern),
      field('base.stop.distance_m', 'opt-distance', 'Distance per evaluation', 'm', num(4, { 'data-testid': 'opt-distance' }))),
    h('fieldset', { class: 'opt-box' }, h('legend', {}, 'Box: the gait parameters searched'), ...boxRows),
    h('fieldset', { class: 'opt-objective' }, h('legend', {}, 'Objective and budget'),
      field('objective', 'opt-objective', 'Objective', '', objective),
      field('constraint', 'opt-speed-min', 'Mean speed at least', 'm/s; empty: no constraint', num('', { 'data-testid': 'opt-speed-min' })),
      field('max_evaluations', 'opt-evals', 'Evaluations at most', 'simulations, 10..10000', num(100, { step: 1, 'data-testid': 'opt-evals' })),
      field('method.population', 'opt-population', 'Population', 'Pareto front: a multiple of 4', num(24, { step: 4, 'data-testid': 'opt-population' })),
      field('seed', 'opt-seed', 'Seed', '', num(1, { step: 1, 'data-testid': 'opt-seed' }))),
    els.errors,
    h('div', { class: 'actions' }, h('button', { type: 'submit', class: 'primary', 'data-testid': 'opt-start' }, 'Start optimisation'), els.status));
}

function buildMission() {
  els.mission.replaceChildren(h('h3', {}, 'Mission'),
    h('p', { class: 'hint' }, 'Recolours the front by range on this battery (docs/mission.md); the longest-range objective sends these figures.'),
    ...MISSION_FIELDS.map(([k, label, unit]) => field(`base.mission.${k}`, `opt-m-${k}`, label, unit, num(MISSION_DEFAULTS[k], { 'data-testid': `opt-mission-${k}` }))),
    h('label', { class: 'check' }, h('input', { type: 'checkbox', id: 'opt-m-regeneration', 'data-testid': 'opt-mission-regeneration' }), ' regeneration (negative power charges the battery)'));
  els.mission.addEventListener('input', () => recolour());
}

function mission() {
  const m = Object.fromEntries(MISSION_FIELDS.map(([k]) => [k, $(`#opt-m-${k}`).value === '' ? NaN : Number($(`#opt-m-${k}`).value)]));
  m.regeneration = $('#opt-m-regeneration').checked;
  return m;
}

const value = (id) => ($(id).value === '' ? null : Number($(id).value));

function problemOf() {
  const base = { snake: { links: value('#opt-links') }, gait: { pattern: $('#opt-pattern').value }, stop: { distance_m: value('#opt-distance') }, output: { rate_hz: 0 } };
  const rows = PARAMS.map((p, i) => ({ p, i })).filter(({ i }) => $(`#opt-on-${i}`).checked);
  varyRows = rows.map(({ p }) => p.path);
  const problem = {
    base,
    vary: rows.map(({ p, i }) => ({ path: p.path, min: value(`#opt-min-${i}`), max: value(`#opt-max-${i}`) })),
    max_evaluations: value('#opt-evals'),
    seed: value('#opt-seed'),
  };
  const obj = OBJECTIVES.find(([v]) => v === $('#opt-objective').value)[2];
  if (Array.isArray(obj)) { problem.objectives = obj; problem.method = { population: value('#opt-population') }; } else problem.objective = obj;
  if (obj === '-endurance.range_m') base.mission = mission();
  const vmin = value('#opt-speed-min');
  if (vmin !== null) problem.constraints = [{ field: 'mean_speed_m_s', min: vmin }];
  return problem;
}

/** The field of the form a server error names ("vary[1].max", "base.snake.links", "objectives[0]"). */
function keyOf(name) {
  const v = name.match(/^vary\[(\d+)\](?:\.(min|max|path))?/);
  if (v) return varyRows[Number(v[1])] ? `vary:${varyRows[Number(v[1])]}:${v[2] || 'path'}` : null;
  if (/^objectives?\b/.test(name)) return 'objective';
  if (name.startsWith('constraints')) return 'constraint';
  if (name === 'vary' && varyRows.length === 0) return null;
  return fields.has(name) ? name : null;
}

function clearFieldErrors() {
  for (const { input, err } of fields.values()) { err.hidden = true; err.textContent = ''; input.removeAttribute('aria-invalid'); }
  showErrors(els.errors, []);
}

function setFieldError(key, text) {
  const f = fields.get(key);
  f.err.textContent = f.err.hidden ? text : `${f.err.textContent}; ${text}`;
  f.err.hidden = false;
  f.input.setAttribute('aria-invalid', 'true');
}

function showProblem(err) {
  const rest = [];
  for (const e of err.errors) {
    const key = keyOf(e.field || '');
    const text = `${e.limit}${e.value !== undefined ? ` (got ${JSON.stringify(e.value)})` : ''}`;
    if (key) setFieldError(key, text); else rest.push(`${e.field}: ${text}`);
  }
  const beside = err.errors.length - rest.length;
  showErrors(els.errors, [`The server refused the problem (HTTP ${err.status})${beside ? `: ${beside} error${beside > 1 ? 's' : ''} beside the fields` : `: ${err.message}`}.`, ...rest]);
}

async function start(ev) {
  ev.preventDefault();
  clearFieldErrors();
  const btn = els.form.querySelector('[data-testid="opt-start"]');
  btn.disabled = true;
  els.status.textContent = 'Starting…';
  try {
    const o = await createOptimization(problemOf());
    els.status.textContent = `Optimisation ${o.id} started`;
    location.hash = `#/optimize/${o.id}`;
  } catch (err) {
    els.status.textContent = '';
    if (err instanceof ApiError && err.errors.length) showProblem(err);
    else showErrors(els.errors, [`Could not start the optimisation: ${err.message}${err.status ? ` (HTTP ${err.status})` : ''}`]);
  } finally {
    btn.disabled = false;
  }
}

/** The form shows the problem of the optimisation on screen. */
function fillForm(problem) {
  const base = problem.base || {};
  $('#opt-links').value = getPath(base, 'snake.links') ?? 10;
  $('#opt-pattern').value = getPath(base, 'gait.pattern') ?? 'lateral';
  $('#opt-distance').value = getPath(base, 'stop.distance_m') ?? 4;
  PARAMS.forEach((p, i) => {
    const v = (problem.vary || []).find((x) => x.path === p.path);
    $(`#opt-on-${i}`).checked = !!v;
    $(`#opt-on-${i}`).dispatchEvent(new Event('change'));
    if (v) { $(`#opt-min-${i}`).value = v.min; $(`#opt-max-${i}`).value = v.max; }
  });
  const obj = problem.objectives ? 'pareto' : problem.objective;
  if (OBJECTIVES.some(([v]) => v === obj)) $('#opt-objective').value = obj;
  const c = (problem.constraints || []).find((x) => x.field === 'mean_speed_m_s' && typeof x.min === 'number');
  $('#opt-speed-min').value = c ? c.min : '';
  $('#opt-evals').value = problem.max_evaluations;
  $('#opt-seed').value = problem.seed;
  if (problem.method?.population) $('#opt-population').value = problem.method.population;
}

/* ---------- one optimisation: progress, history, front ---------- */

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const firstObjective = (p) => (p.objectives ? p.objectives[0] : p.objective);

function renderProgress(o) {
  const p = o.progress;
  els.badge.textContent = o.status;
  els.badge.dataset.status = o.status;
  els.bar.max = p.max_evaluations;
  els.bar.value = Math.min(p.evaluations, p.max_evaluations);
  const parts = [`${p.evaluations}/${p.max_evaluations} evaluations`, `best ${firstObjective(o.problem)} ${fmt(p.best)}`, `${duration(p.elapsed_s)} elapsed`];
  if (o.status === 'running') parts.push(`ETA ${typeof p.eta_s === 'number' ? duration(p.eta_s) : '—'}`);
  if (p.cache_hits) parts.push(`${p.cache_hits} cache hits`);
  els.progressText.textContent = parts.join(', ');
  els.cancel.disabled = o.status !== 'running';
  els.message.textContent = o.message || '';
  if (o.status === 'running' && typeof p.best === 'number' && p.evaluations > 0) {
    const last = history[history.length - 1];
    if (!last || last[0] !== p.evaluations) history.push([p.evaluations, p.best]);
  }
  if (o.status !== 'running' && o.result?.history) {
    history = o.result.history.map((b, i) => [i + 1, b]).filter(([, b]) => typeof b === 'number');
  }
  historyPlot.setData([history.map((x) => x[0]), history.map((x) => x[1])]);
  els.historyFig.dataset.points = String(history.length);
  els.historyFig.querySelector('figcaption').textContent = `Best ${firstObjective(o.problem)} so far against evaluations`;
}

/** Every run of a listing (`query` without limit and cursor), MAX_PAGES pages at most. */
async function allRuns(query, fresh) {
  const items = [];
  let cursor = null;
  for (let i = 0; i < MAX_PAGES; i++) {
    const page = await api(`/api/v1/runs?${query}&limit=${PAGE}${cursor ? `&cursor=${encodeURIComponent(cursor)}` : ''}`);
    if (!fresh()) return null;
    items.push(...page.items);
    cursor = page.next_cursor;
    if (!cursor) break;
  }
  return items;
}

function frontOf(result) {
  const pt = (e, request, res, extra = {}) => ({ hash: e.request_hash, x: e.x, request, result: res, speed: res?.mean_speed_m_s, cot: res?.cot, index: e.index, ...extra });
  if (Array.isArray(result.pareto)) return result.pareto.filter((e) => e.result).map((e) => pt(e, e.request, e.result));
  return result.best?.result ? [pt(result.best, result.best.request, result.best.result, { index: result.best.evaluation?.index, best: true })] : [];
}

async function renderResult(o, fresh) {
  const varied = (o.problem.vary || []).map((v) => v.path);
  const base = o.problem.base || {};
  const links = getPath(base, 'snake.links') ?? 10, pattern = getPath(base, 'gait.pattern') ?? 'lateral';
  const filters = ['robot=snake', 'status=completed'];
  if (!varied.some((p) => p === 'links' || p === 'snake.links')) filters.push(`links=${links}`);
  if (!varied.includes('gait.pattern')) filters.push(`pattern=${pattern}`);
  const pts = frontOf(o.result || {});
  shown.front = pts;
  shown.varied = varied;
  els.results.hidden = false;
  try {
    const [db, evals] = await Promise.all([allRuns(filters.join('&'), fresh), allRuns(`tag=${encodeURIComponent(o.runs_tag)}&status=completed`, fresh)]);
    if (!fresh() || !db || !evals) return;
    const mine = (r) => (r.tags || []).some((t) => t.startsWith('optimization:'));
    const xy = (r) => [r.mean_speed_m_s, r.cot];
    front.set({ grid: db.filter((r) => !mine(r)).map(xy), evals: evals.map(xy), front: pts, gridLabel: `runs in the database (snake, n = ${links}, ${pattern})` });
    els.frontNote.textContent = `${pts.length} gait${pts.length === 1 ? '' : 's'} on the ${pts.length > 1 ? 'front' : 'answer'}; ${evals.length} evaluations; ${db.filter((r) => !mine(r)).length} other runs of the same snake from the database.`;
  } catch (err) {
    if (fresh()) showErrors(els.resultErrors, [`Could not load the runs to draw: ${err.message}`]);
  }
  renderTable(pts, varied);
  recolour();
}

function renderTable(pts, varied) {
  const sorted = [...pts].sort((a, b) => a.speed - b.speed);
  const param = (path) => PARAMS.find((p) => p.path === path);
  els.tableHead.replaceChildren(h('tr', {},
    ...[...FRONT_COLUMNS.map(([, label, unit]) => `${label}${unitSuffix(unit)}`), ...varied.map((p) => (param(p) ? `${param(p).sym}${unitSuffix(param(p).unit)}` : p)),
      'Range (km)', 'Endurance (h)', 'Hotel share', 'Run'].map((t) => h('th', { scope: 'col' }, t))));
  els.tableBody.replaceChildren(...sorted.map((p) => h('tr', { 'data-testid': 'opt-front-row', 'data-hash': p.hash },
    h('td', { class: 'num' }, fmt(p.speed)), h('td', { class: 'num' }, fmt(p.cot)),
    ...varied.map((path) => h('td', { class: 'num' }, fmt(p.x?.[path]))),
    h('td', { class: 'num', 'data-col': 'range' }), h('td', { class: 'num', 'data-col': 'endurance' }), h('td', { class: 'num', 'data-col': 'hotel' }),
    h('td', {}, h('button', { type: 'button', class: 'small', 'data-testid': 'opt-show-run', onclick: () => showRun(p) }, 'Show run')))));
  els.tableCaption.textContent = pts.length > 1 ? 'The Pareto front, slowest first: no other evaluation is both cheaper and faster' : 'The best gait (re-simulated at the base request\'s tolerance)';
}

/** Range, endurance and hotel share of every front point under the mission panel's figures. */
function recolour() {
  const m = mission(), bad = missionErrors(m);
  for (const [k] of MISSION_FIELDS) {
    const f = fields.get(`base.mission.${k}`);
    f.err.hidden = !bad[k];
    f.err.textContent = bad[k] || '';
    if (bad[k]) f.input.setAttribute('aria-invalid', 'true'); else f.input.removeAttribute('aria-invalid');
  }
  if (!shown?.front) return;
  const ok = Object.keys(bad).length === 0;
  const figures = new Map(shown.front.map((p) => [p, ok ? endurance(p.result, m) : null]));
  front.colourByPoint((p) => figures.get(p)?.range_m ?? null);
  for (const row of els.tableBody.rows) {
    const p = shown.front.find((x) => x.hash === row.dataset.hash);
    const f = figures.get(p);
    const cell = (col, text, v) => { const c = row.querySelector(`[data-col="${col}"]`); c.textContent = text; c.dataset.value = v ?? ''; };
    cell('range', fmt(f?.range_m == null ? null : f.range_m / 1000), f?.range_m);
    cell('endurance', fmt(f?.endurance_s == null ? null : f.endurance_s / 3600), f?.endurance_s);
    cell('hotel', f?.hotel_share == null ? '—' : `${fmt(100 * f.hotel_share, 3)} %`, f?.hotel_share);
  }
}

/** That gait's run, with its time series, in the Live view (one run per point: Idempotency-Key). */
async function showRun(p) {
  front.select(p);
  const req = structuredClone(p.request);
  req.output = { ...(req.output || {}), rate_hz: REPLAY_RATE_HZ };
  els.resultStatus.textContent = 'Starting the run…';
  try {
    const run = await api('/api/v1/runs', { method: 'POST', body: req, headers: { 'Idempotency-Key': `${shown.id}/${p.hash}` } });
    location.hash = `#/live/${run.id}`;
  } catch (err) {
    els.resultStatus.textContent = '';
    showErrors(els.resultErrors, [`Could not start the run: ${err.message}`]);
  }
}

async function follow(id, fresh) {
  history = [];
  for (let i = 0; i < MAX_POLLS; i++) {
    let o;
    try {
      o = await getOptimization(id);
    } catch (err) {
      if (!fresh()) return;
      els.current.hidden = true;
      showErrors(els.loadErrors, [err instanceof ApiError && err.status === 404
        ? `No optimisation with id ${id}: the server keeps them in memory, so a restart forgets them (their runs stay, tagged optimization:${id}).`
        : `Could not load the optimisation: ${err.message}`]);
      return;
    }
    if (!fresh()) return;
    if (i === 0) { shown.doc = o; fillForm(o.problem); }
    renderProgress(o);
    if (o.status !== 'running') { await renderResult(o, fresh); return; }
    await sleep(POLL_MS);
  }
}

function clearCurrent() {
  front?.destroy();
  els.current.hidden = true;
  els.results.hidden = true;
  els.tableBody.replaceChildren();
  showErrors(els.loadErrors, []);
  showErrors(els.resultErrors, []);
  els.resultStatus.textContent = '';
  shown = null;
}

export function openOptimize(id) {
  if (id && shown?.id === id) return;
  const fresh = following.begin();
  clearCurrent();
  if (!id) return;
  shown = { id };
  els.current.hidden = false;
  els.currentId.textContent = id;
  follow(id, fresh);
}

export function leaveOptimize() {
  following.cancel();
  clearCurrent();
}

export function initOptimize() {
  const root = $('#optimize-root');
  fields = new Map();
  els = {
    form: h('form', { id: 'opt-form', 'data-testid': 'opt-form', novalidate: true }),
    errors: h('div', { class: 'form-errors', role: 'alert', 'data-testid': 'opt-errors', hidden: true }),
    status: h('span', { class: 'hint', 'aria-live': 'polite' }),
    mission: h('section', { class: 'panel opt-mission', 'data-testid': 'opt-mission', 'aria-label': 'Mission' }),
    loadErrors: h('div', { class: 'form-errors', role: 'alert', 'data-testid': 'opt-load-errors', hidden: true }),
    currentId: h('code', { 'data-testid': 'opt-id' }, '—'),
    badge: h('span', { class: 'badge', 'data-testid': 'opt-status' }, '…'),
    bar: h('progress', { id: 'opt-bar', 'data-testid': 'opt-progress', max: 1, value: 0 }),
    progressText: h('span', { 'data-testid': 'opt-progress-text', 'aria-live': 'polite' }),
    message: h('span', { class: 'hint', role: 'status' }),
    cancel: h('button', { type: 'button', class: 'danger', 'data-testid': 'opt-cancel' }, 'Cancel optimisation'),
    historyFig: h('figure', { class: 'plot', 'data-testid': 'opt-history-plot', 'data-points': '0' }, h('figcaption', {}, 'Best so far against evaluations')),
    frontFig: h('figure', { class: 'plot', 'data-testid': 'opt-front-plot' }, h('figcaption', {}, 'COT (–) against mean speed (m/s), log axes; click a front point for its run')),
    legend: h('div', { class: 'heat-legend', 'data-testid': 'opt-range-legend' }),
    frontNote: h('p', { class: 'hint', 'data-testid': 'opt-front-note' }),
    resultErrors: h('div', { class: 'form-errors', role: 'alert', hidden: true }),
    resultStatus: h('span', { class: 'hint', role: 'status' }),
    tableCaption: h('caption', {}),
    tableHead: h('thead'),
    tableBody: h('tbody'),
  };
  els.results = h('div', { class: 'opt-results', hidden: true }, els.frontFig, els.legend, els.frontNote, els.resultErrors, els.resultStatus,
    h('div', { class: 'table-wrap' }, h('table', { 'data-testid': 'opt-front-table' }, els.tableCaption, els.tableHead, els.tableBody)));
  els.current = h('section', { class: 'opt-current', 'data-testid': 'opt-current', hidden: true, 'aria-label': 'The optimisation' },
    h('h3', {}, 'Optimisation ', els.currentId, ' ', els.badge),
    h('div', { class: 'progress-row' }, h('label', { for: 'opt-bar', class: 'sr-only' }, 'Evaluations done'), els.bar, els.cancel),
    h('p', { class: 'progress-line' }, els.progressText, ' ', els.message),
    els.historyFig, els.results);
  root.replaceChildren(h('div', { class: 'opt-top' }, els.form, els.mission), els.loadErrors, els.current);
  buildForm();
  buildMission();
  els.form.addEventListener('submit', start);
  els.cancel.addEventListener('click', async () => {
    if (!shown?.id) return;
    try { await cancelOptimization(shown.id); els.message.textContent = 'cancel requested'; } catch (err) { els.message.textContent = `cancel failed: ${err.message}`; }
  });
  historyPlot = linePlot(els.historyFig, { xLabel: 'evaluations', yLabel: 'best so far', series: [{ label: 'best so far', points: { show: true, size: 4 } }] });
  front = new FrontPlot(els.frontFig, els.legend, { onPick: (p) => showRun(p) });
  // For the end-to-end tests: where the front points are on the page.
  window.__eelab = { ...(window.__eelab || {}), optFront: () => front.positions().map(({ x, y, point }) => ({ x, y, hash: point.hash })) };
}
