// View 1: the run form. Every control carries data-path, the dotted name the server uses for the
// field (and in its problem+json errors), so requests are built and errors placed generically.
// The robot choice and each robot's fields (labels, units, defaults, limits) are rendered from
// GET /api/v1/robots, the server's robot registry; only the common fields are in index.html.
import { createRun, presets, ApiError } from './api.js';
import { loadRobots } from './robots.js';
import { $, $$, h, getPath, setPath, showErrors } from './util.js';

let form;
let registry = [];  // GET /api/v1/robots → robots

const robot = () => form.elements.robot?.value ?? '';
const unitText = (unit) => (unit ? h('span', { class: 'unit' }, `(${unit})`) : null);
const limits = (f) => ({ min: f.minimum ?? undefined, max: f.maximum ?? undefined });

/** One control of a robot's field, in the form's markup (ids f-<key>, data-path = the request path). */
function renderField(f) {
  const id = `f-${f.key}`;
  const label = h('label', { for: id }, `${f.label} `, unitText(f.unit));
  if (f.type === 'vector') {
    const box = h('div', { class: 'vector', id: f.key, role: 'group', 'aria-label': f.legend },
      h('p', { class: 'vector-legend' }, f.legend));
    f.parts.forEach((part, i) => {
      const fid = `${id}-${i}`, path = `${f.path}[${i}]`;
      box.append(h('div', { class: 'field' },
        h('label', { for: fid }, `${part.label} `, unitText(part.unit)),
        h('input', { id: fid, name: path, type: 'number', step: 'any', value: f.default?.[i], ...limits(f), dataset: { path } })));
    });
    return box;
  }
  if (f.type === 'choice') {
    const select = h('select', { id, name: f.path, dataset: { path: f.path, type: 'string' } },
      f.choices.map((c) => h('option', { value: c.value, selected: c.value === f.default }, c.label)));
    return h('div', { class: 'field' }, label, select);
  }
  if (f.type === 'list') {
    return h('div', { class: 'field field-wide', id: `field-${f.key}`, hidden: Boolean(f.when) }, label,
      h('input', { id, name: f.path, type: 'text', inputmode: 'decimal', autocomplete: 'off', disabled: Boolean(f.when),
        dataset: { path: f.path, type: 'list' } }));
  }
  const integer = f.type === 'integer';
  return h('div', { class: 'field' }, label,
    h('input', { id, name: f.path, type: 'number', step: integer ? '1' : 'any', value: f.default, ...limits(f),
      dataset: integer ? { path: f.path, type: 'int' } : { path: f.path } }));
}

/** The robot choice and one fieldset per robot (fs-<name>, data-robot), before the common fields. */
function renderRobots(list) {
  registry = list;
  const toggle = $('#robot-toggle'), grid = $('#form-grid'), common = $('#fs-common');
  list.forEach((r, i) => {
    toggle.append(h('label', {}, h('input', { type: 'radio', name: 'robot', value: r.name, checked: i === 0, dataset: { testid: `robot-${r.name}` } }), ` ${r.title}`));
    const fs = h('fieldset', { id: `fs-${r.name}`, dataset: { robot: r.name }, hidden: i > 0, disabled: i > 0 },
      h('legend', {}, r.title), r.fields.filter((f) => f.form).map(renderField));
    grid.insertBefore(fs, common);
  });
}

function syncRobot() {
  for (const fs of $$('fieldset[data-robot]', form)) {
    const on = fs.dataset.robot === robot();
    fs.hidden = !on;
    fs.disabled = !on;
  }
}

/** Fields present only when another field has a value (the snake's profile for the custom pattern); a
 *  list that appears empty starts with its registry length of fill values (links − 1 ones = lateral undulation). */
function syncConditional() {
  for (const r of registry) {
    if (r.name !== robot()) continue;
    for (const f of r.fields.filter((x) => x.form && x.when)) {
      const box = $(`#field-${f.key}`), input = $(`#f-${f.key}`);
      if (!box || !input) continue;
      const on = $(`[data-path="${f.when.path}"]`, $(`#fs-${r.name}`))?.value === f.when.equals;
      box.hidden = !on;
      input.disabled = !on;
      if (on && f.length_from && input.value.trim() === '') {
        const n = Number($(`[data-path="${f.length_from.path}"]`, $(`#fs-${r.name}`))?.value) + f.length_from.offset;
        if (Number.isInteger(n) && n >= 1) input.value = Array(n).fill(f.length_from.fill).join(', ');
      }
    }
  }
}

const activeControls = () => $$('[data-path]', form).filter((el) => !el.matches(':disabled'));

/** The run request from the enabled controls; empty fields are left to the server's defaults. */
export function buildRequest() {
  const req = { robot: robot() };
  for (const el of activeControls()) {
    const raw = el.value.trim();
    if (raw === '') continue;
    const type = el.dataset.type;
    // A list is sent as typed: a word that is not a number reaches the server (and its error) as a string.
    const number = (x) => (x !== '' && Number.isFinite(Number(x)) ? Number(x) : x);
    const v = type === 'string' ? raw : type === 'list' ? raw.split(',').map((x) => number(x.trim())) : Number(raw);
    setPath(req, el.dataset.path, v);
  }
  // A partly filled vector is an error the server reports per index; unset indices become null.
  return req;
}

function clearErrors() {
  for (const el of $$('.field-error', form)) el.remove();
  for (const el of $$('[aria-invalid]', form)) {
    el.removeAttribute('aria-invalid');
    if (el.dataset.hint) el.setAttribute('aria-describedby', el.dataset.hint); else el.removeAttribute('aria-describedby');
  }
  showErrors($('#form-errors'), []);
}

/** Places each {field, value, limit} next to the control whose data-path is field. */
function placeErrors(err) {
  const orphans = [];
  for (const e of err.errors) {
    // gait.profile[3] belongs to the gait.profile control.
    const el = activeControls().find((c) => c.dataset.path === e.field || e.field.startsWith(`${c.dataset.path}[`));
    const text = `${e.limit}${e.value !== undefined ? ` (got ${JSON.stringify(e.value)})` : ''}`;
    if (!el) { orphans.push(`${e.field || 'request'}: ${text}`); continue; }
    const id = `err-${el.id}`;
    el.setAttribute('aria-invalid', 'true');
    el.dataset.hint = el.dataset.hint ?? (el.getAttribute('aria-describedby') || '');
    el.setAttribute('aria-describedby', `${el.dataset.hint} ${id}`.trim());
    el.closest('.field').append(h('p', { class: 'field-error', id, 'data-error-for': e.field, 'data-testid': `error-${e.field}` }, text));
  }
  const head = `${err.problem.title || 'Error'} (HTTP ${err.status})${err.problem.detail && !err.errors.length ? `: ${err.problem.detail}` : ''}`;
  showErrors($('#form-errors'), [head, ...orphans]);
  const first = $('[aria-invalid="true"]', form);
  if (first) first.focus();
}

async function submit(ev) {
  ev.preventDefault();
  clearErrors();
  const status = $('#form-status');
  const btn = $('[data-testid="start-run"]', form);
  btn.disabled = true;
  status.textContent = 'Submitting…';
  try {
    const run = await createRun(buildRequest());
    status.textContent = `Run ${run.id} ${run.status}`;
    location.hash = `#/live/${run.id}`;
  } catch (err) {
    status.textContent = '';
    if (err instanceof ApiError) placeErrors(err);
    else showErrors($('#form-errors'), [`Could not reach the server: ${err.message}`]);
  } finally {
    btn.disabled = false;
  }
}

async function loadPreset() {
  const status = $('#form-status');
  try {
    const p = (await presets())[robot()];
    for (const el of activeControls()) {
      const v = getPath(p, el.dataset.path);
      if (v !== undefined && v !== null) el.value = Array.isArray(v) ? v.join(', ') : String(v);
    }
    syncConditional();
    clearErrors();
    status.textContent = `Loaded the paper's ${registry.find((r) => r.name === robot())?.title ?? robot()} preset`;
  } catch (err) {
    showErrors($('#form-errors'), [`Could not load the presets: ${err.message}`]);
  }
}

export async function initNewRun() {
  form = $('#run-form');
  const start = $('[data-testid="start-run"]', form);
  start.disabled = true;  // until the robots' fields are there
  form.addEventListener('submit', submit);
  $('#load-preset').addEventListener('click', loadPreset);
  try {
    renderRobots(await loadRobots());
  } catch (err) {
    showErrors($('#form-errors'), [`Could not load the robot types: ${err.message}`]);
    return;
  }
  syncRobot();
  for (const r of form.elements.robot instanceof RadioNodeList ? form.elements.robot : [form.elements.robot])
    r.addEventListener('change', () => { syncRobot(); syncConditional(); clearErrors(); });
  form.addEventListener('change', (ev) => { if (ev.target.closest('fieldset[data-robot]')) syncConditional(); });
  syncConditional();
  start.disabled = false;
}
