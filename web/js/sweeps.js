// View 5: sweeps — the form (sweep-form.js) runs the points on the server (POST /api/v1/sweeps);
// the list of past sweeps (sweep-list.js); one sweep's progress (progress.js) and its results
// (sweep-results.js), fetched while it runs and once more when it stops.
import { getSweep, sweepResults, SWEEP_ACTIVE, ApiError } from './api.js';
import { SweepProgress } from './progress.js';
import { Heatmap } from './heatmap.js';
import { initSweepForm } from './sweep-form.js';
import { loadList, describeSpec } from './sweep-list.js';
import { renderResults } from './sweep-results.js';
import { loadAxes } from './sweep-axes.js';
import { newestOnly } from './quantities.js';
import { $, $$, h, showErrors } from './util.js';

let progress;
let heatmap;
let cur = null; // the sweep on screen
const opening = newestOnly();

/* ---------- one sweep: progress and results ---------- */

function clearResults() {
  for (const p of cur?.plots || []) p.destroy();
  $('#sweep-results').hidden = true;
  $('#sw-results-body').replaceChildren();
  showErrors($('#sweep-results-errors'), []);
}

function leaveCurrent() {
  opening.cancel();
  progress.clear();
  clearResults();
  cur = null;
}

async function show(id) {
  leaveCurrent();
  const fresh = opening.begin();
  $('#sweep-current').hidden = false;
  $('#sweep-id').textContent = id;
  $('#sweep-desc').textContent = 'Loading…';
  try {
    const [s] = await Promise.all([getSweep(id), loadAxes().catch(() => {})]);
    if (!fresh()) return;
    cur = { id, sweep: s, paper: s.spec?.study === 'paper', plots: [], plotKey: null, lastFetch: 0, fetching: false, again: false, shownDone: -1, shownStatus: null };
    const desc = $('#sweep-desc');
    desc.replaceChildren(`${describeSpec(s.spec)} · ${s.total} points · created ${new Date(s.created_at).toLocaleString()}`);
    if (cur.paper) desc.append(' · ', h('a', { href: `#/paper/${id}` }, 'open its report in the Paper view'));
    for (const tr of $$('#sw-list-body tr')) tr.classList.toggle('current', tr.dataset.id === id);
    progress.watch(id, s);
  } catch (err) {
    if (!fresh()) return;
    $('#sweep-desc').textContent = err instanceof ApiError && err.status === 404 ? `No sweep with id ${id}.` : `Could not load the sweep: ${err.message}`;
  }
}

function onUpdate(s) {
  const c = cur;
  if (!c || c.id !== s.id) return;
  const wasActive = SWEEP_ACTIVE.has(c.sweep.status), active = SWEEP_ACTIVE.has(s.status);
  c.sweep = s;
  if (wasActive && !active) loadList(c.id);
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
    renderResults(c, r, heatmap);
    showErrors($('#sweep-results-errors'), []);
  } catch (err) {
    if (cur === c) showErrors($('#sweep-results-errors'), [`Could not load the results: ${err.message}${err.status ? ` (HTTP ${err.status})` : ''}`]);
  } finally {
    c.fetching = false;
    if (c.again && cur === c) { c.again = false; fetchResults(); }
  }
}

/* ---------- the view ---------- */

export function openSweeps(id) {
  loadList(id || null);
  if (!id) { leaveCurrent(); $('#sweep-current').hidden = true; return; }
  if (cur?.id === id && progress.id === id) return;
  show(id);
}

export function leaveSweeps() { leaveCurrent(); }

export function initSweeps() {
  progress = new SweepProgress($('#sweep-progress-box'), { onUpdate, what: 'sweep' });
  heatmap = new Heatmap($('#sw-heat'), { onOpen: (cell) => { location.hash = `#/live/${cell.run_id}`; } });
  $('#sw-refresh').addEventListener('click', () => loadList(cur?.id));
  $('#sw-plot-x').addEventListener('change', (e) => {
    if (!cur?.results) return;
    cur.xPath = e.target.value;
    renderResults(cur, cur.results, heatmap);
  });
  initSweepForm();
}
