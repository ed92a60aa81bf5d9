// View 3: the run database — filters, server-side sort, keyset pages, tags and notes, delete,
// selection for comparison and CSV export of the filter.
import { api, patchRun, deleteRun, TERMINAL, ApiError } from './api.js';
import { quantities, unitLabel, emptyRow, newestOnly } from './quantities.js';
import { $, $$, h, fmt, shortId, showErrors } from './util.js';

// [key, header, unit, sortable]; the results (all sortable) under short headers.
const COLUMNS = [
  ['id', 'Run', '', true], ['created_at', 'Created', '', true], ['robot', 'Robot', '', false], ['status', 'Status', '', false],
  ['links', 'Links', '', true], ['pattern', 'Gait', '', false], ['alpha_deg', 'α', 'deg', true], ['omega_deg_s', 'ω', 'deg/s', true],
  ['delta_deg', 'δ', 'deg', true], ['gamma_deg', 'γ', 'deg', true], ['tau_x_n', 'τx', 'N', true],
  ...quantities('distance_m', 'time_s', ['energy_j', 'Energy'], 'cot', ['mean_power_w', 'Mean P'], 'mean_speed_m_s',
    ['energy_balance_residual', 'Residual']).map((q) => [...q, true]),
  ['tags', 'Tags', '', false], ['note', 'Note', '', false],
];

const state = { sort: '-created_at', limit: 50, cursors: [null], page: 0, selected: new Map(), items: [], nextCursor: null };
let refreshTimer = null;

function filters() {
  const p = new URLSearchParams();
  for (const el of $('#runs-filters').elements) {
    if (!el.name || el.value.trim() === '') continue;
    p.set(el.name, el.value.trim());
  }
  return p;
}

function listQuery() {
  const p = filters();
  p.set('sort', state.sort);
  p.set('limit', String(state.limit));
  const cursor = state.cursors[state.page];
  if (cursor) p.set('cursor', cursor);
  return p;
}

function renderHead() {
  const key = state.sort.replace(/^-/, ''), desc = state.sort.startsWith('-');
  const cells = [h('th', { scope: 'col' }, h('span', { class: 'sr-only' }, 'Select'))];
  for (const [k, title, unit, sortable] of COLUMNS) {
    const label = unitLabel(title, unit);
    const sortState = k === key ? (desc ? 'descending' : 'ascending') : 'none';
    cells.push(h('th', { scope: 'col', 'aria-sort': sortable ? sortState : undefined, 'data-col': k },
      sortable ? h('button', { type: 'button', class: 'sort', 'data-testid': `sort-${k}`, onclick: () => sortBy(k) }, ...label,
        h('span', { class: 'arrow', 'aria-hidden': 'true' }, k === key ? (desc ? ' ▼' : ' ▲') : '')) : label));
  }
  cells.push(h('th', { scope: 'col' }, 'Actions'));
  $('#runs-head').replaceChildren(...cells);
}

function sortBy(k) {
  const key = state.sort.replace(/^-/, '');
  // A new column sorts ascending (for COT: the most efficient run first); a second click reverses it.
  state.sort = key === k ? (state.sort.startsWith('-') ? k : `-${k}`) : k;
  state.cursors = [null];
  state.page = 0;
  load();
}

function cell(run, k) {
  const v = run[k];
  switch (k) {
    case 'id': return h('td', { class: 'nowrap' }, h('a', { href: `#/live/${run.id}`, title: run.id }, shortId(run.id)));
    case 'created_at': return h('td', { class: 'nowrap' }, v ? new Date(v).toLocaleString(undefined, { dateStyle: 'short', timeStyle: 'medium' }) : '—');
    case 'status': return h('td', {}, h('span', { class: 'badge', 'data-status': v }, v));
    case 'tags': return h('td', {}, ...(v || []).map((t) => h('span', { class: 'tag' }, t)));
    case 'note': return h('td', { class: 'note', title: v || '' }, v || '');
    default: return h('td', { class: typeof v === 'number' ? 'num' : '', 'data-col': k }, typeof v === 'number' ? fmt(v) : (v ?? '—'));
  }
}

function renderBody() {
  const rows = state.items.map((run) => {
    const box = h('input', { type: 'checkbox', 'aria-label': `Select run ${run.id}`, 'data-testid': 'select-run' });
    box.checked = state.selected.has(run.id);
    box.disabled = !TERMINAL.has(run.status);
    box.addEventListener('change', () => {
      if (box.checked) state.selected.set(run.id, run); else state.selected.delete(run.id);
      syncCompare();
    });
    const finished = TERMINAL.has(run.status);
    return h('tr', { 'data-testid': 'run-row', 'data-id': run.id, 'data-status': run.status },
      h('td', {}, box), ...COLUMNS.map(([k]) => cell(run, k)),
      h('td', { class: 'nowrap' },
        h('button', { type: 'button', class: 'small', 'data-testid': 'edit-run', 'aria-label': `Tags and note of run ${run.id}`, onclick: () => edit(run) }, 'Tag / note'),
        ' ',
        h('button', { type: 'button', class: 'small danger', 'data-testid': 'delete-run', 'aria-label': `${finished ? 'Delete' : 'Cancel'} run ${run.id}`, onclick: () => remove(run) }, finished ? 'Delete' : 'Cancel')));
  });
  if (!rows.length) rows.push(emptyRow(COLUMNS.length + 2, 'No runs match these filters.'));
  $('#runs-body').replaceChildren(...rows);
}

function syncCompare() {
  const n = state.selected.size;
  const b = $('#btn-compare');
  b.disabled = n < 2;
  b.textContent = `Compare selected (${n})`;
}

function syncPager(total) {
  const from = total ? state.page * state.limit + 1 : 0, to = state.page * state.limit + state.items.length;
  $('#runs-count').textContent = `${from}–${to} of ${total} run${total === 1 ? '' : 's'}`;
  $('#pg-first').disabled = state.page === 0;
  $('#pg-prev').disabled = state.page === 0;
  $('#pg-next').disabled = !state.nextCursor;
  const ex = filters();
  ex.set('sort', state.sort);
  $('#export-csv').href = `/api/v1/runs/export?format=csv&${ex}`;
}

const listing = newestOnly(); // quick clicks can overtake each other

export async function load() {
  clearTimeout(refreshTimer);
  const fresh = listing.begin();
  try {
    const page = await api(`/api/v1/runs?${listQuery()}`);
    if (!fresh()) return;
    // The header (sort marks) is redrawn with the rows, not before the fetch: one layout, not two
    // (scripts/bench-dashboard.mjs, docs/benchmarks.md).
    renderHead();
    state.items = page.items;
    state.nextCursor = page.next_cursor;
    showErrors($('#runs-errors'), []);
    renderBody();
    syncPager(page.total);
    // Keep unfinished runs fresh while the view is open.
    if (page.items.some((r) => !TERMINAL.has(r.status)) && !$('#view-runs').hidden) refreshTimer = setTimeout(load, 1500);
  } catch (err) {
    if (!fresh()) return;
    const msgs = err instanceof ApiError && err.errors.length ? err.errors.map((e) => `${e.field}: ${e.limit} (got ${JSON.stringify(e.value)})`) : [err.message];
    showErrors($('#runs-errors'), msgs);
    for (const e of err.errors || []) $(`#runs-filters [name="${e.field}"]`)?.setAttribute('aria-invalid', 'true');
  }
}

function edit(run) {
  const dlg = $('#dlg-edit');
  $('#edit-id').textContent = run.id;
  $('#edit-tags').value = (run.tags || []).join(', ');
  $('#edit-note').value = run.note || '';
  showErrors($('#edit-errors'), []);
  dlg.returnValue = '';
  dlg.showModal();
  dlg.onclose = async () => {
    if (dlg.returnValue !== 'save') return;
    const tags = $('#edit-tags').value.split(',').map((t) => t.trim()).filter(Boolean);
    try {
      await patchRun(run.id, { tags, note: $('#edit-note').value });
      load();
    } catch (err) {
      showErrors($('#runs-errors'), [`Could not save run ${run.id}: ${err.errors?.map((e) => `${e.field}: ${e.limit}`).join('; ') || err.message}`]);
    }
  };
}

function confirmDialog(text, okLabel) {
  const dlg = $('#dlg-confirm');
  $('#confirm-text').textContent = text;
  $('[data-testid="confirm-ok"]', dlg).textContent = okLabel;
  dlg.returnValue = '';
  dlg.showModal();
  return new Promise((resolve) => { dlg.onclose = () => resolve(dlg.returnValue === 'ok'); });
}

async function remove(run) {
  const finished = TERMINAL.has(run.status);
  const ok = await confirmDialog(finished ? `Delete run ${run.id} with its samples? This cannot be undone.` : `Cancel run ${run.id}?`, finished ? 'Delete' : 'Cancel run');
  if (!ok) return;
  try {
    await deleteRun(run.id, finished);
    state.selected.delete(run.id);
    syncCompare();
    load();
  } catch (err) {
    showErrors($('#runs-errors'), [`Could not delete run ${run.id}: ${err.message}`]);
  }
}

export function initRuns() {
  const form = $('#runs-filters');
  const restart = () => { state.cursors = [null]; state.page = 0; for (const el of $$('[aria-invalid]', form)) el.removeAttribute('aria-invalid'); load(); };
  form.addEventListener('submit', (e) => { e.preventDefault(); restart(); });
  form.addEventListener('reset', () => setTimeout(restart, 0));
  for (const sel of $$('select', form)) sel.addEventListener('change', restart);
  $('#pg-next').addEventListener('click', () => {
    if (!state.nextCursor) return;
    state.cursors[state.page + 1] = state.nextCursor;
    state.page++;
    load();
  });
  $('#pg-prev').addEventListener('click', () => { if (state.page > 0) { state.page--; load(); } });
  $('#pg-first').addEventListener('click', () => { state.page = 0; load(); });
  $('#pg-limit').addEventListener('change', (e) => { state.limit = Number(e.target.value); state.cursors = [null]; state.page = 0; load(); });
  $('#btn-refresh').addEventListener('click', load);
  $('#btn-compare').addEventListener('click', () => { location.hash = `#/compare/${[...state.selected.keys()].join(',')}`; });
  syncCompare();
}

export function leaveRuns() { clearTimeout(refreshTimer); }
