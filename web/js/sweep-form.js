// The sweep form (View 5): the robot, a base run (the paper's preset with a few fields changed)
// and the axes, each a range or a list over one of the robot's fields (sweep-axes.js), with a live
// point count; POST /api/v1/sweeps, and the server's 422 placed beside the axis or field it names.
import { presets, createSweep, ApiError } from './api.js';
import { axisFields, canonical, fieldOf, loadAxes } from './sweep-axes.js';
import { shortTitle } from './robots.js';
import { $, $$, h, fmt, getPath, setPath, showErrors } from './util.js';

let form;
let rowSeq = 0;
let presetCache = null;

const robot = () => form.elements['sw-robot']?.value;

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
  $('#sw-add-axis').disabled = axisRows().length >= axisFields(robot()).length;
}

function addAxis(path) {
  const k = ++rowSeq, id = (p) => `ax${k}-${p}`;
  const fields = axisFields(robot());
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
  for (const f of axisFields(robot()).filter((x) => x.def.first)) addAxis(f.path);
  renumber();
  syncCount();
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

/** The base fields marked data-preset get the chosen robot's preset values. */
async function fillFromPreset() {
  try {
    presetCache = presetCache || await presets();
    const p = presetCache[robot()];
    for (const el of $$('#sw-base [data-preset]')) {
      const v = getPath(p, el.dataset.path);
      if (v !== undefined && v !== null) el.value = String(v);
    }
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

/** A robot's base field (its `base` entry, robots.js): id sw-<key>, data-path, the preset's value. */
function baseField(r, f) {
  const id = `sw-${f.key}`;
  const label = h('label', { for: id }, `${f.label}`, f.unit ? [' ', h('span', { class: 'unit' }, `(${f.unit})`)] : '');
  const control = f.type === 'choice'
    ? h('select', { id, 'data-path': f.path, 'data-preset': true, 'data-type': 'string' },
      ...f.choices.filter((c) => !f.base.choices || f.base.choices.includes(c.value)).map((c) => h('option', { value: c.value, selected: c.value === f.default }, c.label)))
    : h('input', { id, 'data-path': f.path, 'data-preset': true, type: 'number', step: f.type === 'integer' ? '1' : 'any', value: f.default });
  return h('div', { class: 'field', 'data-robot': r.name }, label, control);
}

/** The robot choice (the first checked) and each robot's base fields, before the common ones. */
function renderRobots(list) {
  const toggle = $('#sw-robot-toggle'), base = $('#sw-base'), common = $('#sw-base > .field');
  list.forEach((r, i) => {
    const radio = h('input', { type: 'radio', name: 'sw-robot', value: r.name, checked: i === 0, 'data-testid': `sweep-robot-${r.name}` });
    radio.addEventListener('change', syncRobot);
    toggle.append(h('label', {}, radio, ` ${shortTitle(r)}`));
    for (const f of r.fields.filter((x) => x.base)) base.insertBefore(baseField(r, f), common);
  });
}

/** Wires the form; the robots, their base fields and the axes once the registry is there. */
export function initSweepForm() {
  form = $('#sweep-form');
  $('#sw-add-axis').addEventListener('click', () => { const row = addAxis(); row.els.path.focus(); });
  form.addEventListener('submit', submit);
  $('#sw-add-axis').disabled = true; // until the robots are there
  syncCount();
  loadAxes().then((list) => {
    renderRobots(list);
    syncRobot();
    fillFromPreset();
  }, (err) => showErrors($('#sweep-errors'), [`Could not load the robot types: ${err.message}`]));
}
