// View 1: the run form. Every control carries data-path, the dotted name the server uses for the
// field (and in its problem+json errors), so requests are built and errors placed generically.
import { createRun, presets, ApiError } from './api.js';
import { $, $$, h, getPath, setPath, showErrors } from './util.js';

const VECTORS = {
  'rov-tau': { path: 'thrust.tau', legend: 'Thrust τ, body frame', values: [2000, 0, 0, 0, 0, 0],
    parts: [['τ₁ surge force X', 'N'], ['τ₂ sway force Y', 'N'], ['τ₃ heave force Z', 'N'],
      ['τ₄ roll moment K', 'N·m'], ['τ₅ pitch moment M', 'N·m'], ['τ₆ yaw moment N', 'N·m']] },
  'rov-pose': { path: 'initial.pose', legend: 'Initial pose (NED)', values: [0, 0, 0, 0, 0, 0],
    parts: [['x north', 'm'], ['y east', 'm'], ['z down', 'm'], ['roll φ', 'deg'], ['pitch θ', 'deg'], ['yaw ψ', 'deg']] },
  'rov-vel': { path: 'initial.velocity', legend: 'Initial velocity, body frame', values: [0, 0, -2, 0, 0, 0],
    parts: [['u surge', 'm/s'], ['v sway', 'm/s'], ['w heave', 'm/s'], ['p roll rate', 'deg/s'], ['q pitch rate', 'deg/s'], ['r yaw rate', 'deg/s']] },
};

let form;

function buildVectors() {
  for (const [id, spec] of Object.entries(VECTORS)) {
    const box = document.getElementById(id);
    box.append(h('p', { class: 'vector-legend' }, spec.legend));
    spec.parts.forEach(([name, unit], i) => {
      const fid = `f-${id}-${i}`, path = `${spec.path}[${i}]`;
      box.append(h('div', { class: 'field' },
        h('label', { for: fid }, `${name} `, h('span', { class: 'unit' }, `(${unit})`)),
        h('input', { id: fid, name: path, type: 'number', step: 'any', value: spec.values[i], dataset: { path } })));
    });
  }
}

const robot = () => form.elements.robot.value;

function syncRobot() {
  for (const fs of $$('fieldset[data-robot]', form)) {
    const on = fs.dataset.robot === robot();
    fs.hidden = !on;
    fs.disabled = !on;
  }
}

/** The profile field is there only for the custom pattern; it starts as links − 1 ones (= lateral undulation). */
function syncPattern() {
  const custom = $('#f-pattern').value === 'custom';
  const box = $('#field-profile'), input = $('#f-profile');
  box.hidden = !custom;
  input.disabled = !custom;
  const links = Number($('#f-links').value);
  if (custom && input.value.trim() === '' && Number.isInteger(links) && links >= 2)
    input.value = Array(links - 1).fill(1).join(', ');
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
    syncPattern();
    clearErrors();
    status.textContent = `Loaded the paper's ${robot() === 'rov' ? 'ROV' : 'snake'} preset`;
  } catch (err) {
    showErrors($('#form-errors'), [`Could not load the presets: ${err.message}`]);
  }
}

export function initNewRun() {
  form = $('#run-form');
  buildVectors();
  syncRobot();
  for (const r of form.elements.robot) r.addEventListener('change', () => { syncRobot(); clearErrors(); });
  $('#f-pattern').addEventListener('change', syncPattern);
  syncPattern();
  form.addEventListener('submit', submit);
  $('#load-preset').addEventListener('click', loadPreset);
}
