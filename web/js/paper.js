// View 6: the paper's studies (POST /api/v1/paper, a sweep on the server) and their report: Tables
// 2-3 against the paper's, the ROV over τx against its printed values, COT against mean speed for
// both robots, the claims with their verdicts and the full report.md.
import { getSweep, listSweeps, startPaper, paperReport, SWEEP_ACTIVE, ApiError } from './api.js';
import { SweepProgress, duration } from './progress.js';
import { linePlot, joinPoints, logAxis, logRange, PALETTE } from './plot.js';
import { unitLabel, newestOnly } from './quantities.js';
import { $, h, fmt, shortId, showErrors } from './util.js';

const Es = (w) => [`${w} E`, h('sub', {}, 's')];
const QUANTITIES = [['max_es_j', () => Es('max'), 'J'], ['min_es_j', () => Es('min'), 'J'], ['max_cot', () => ['max COT'], '–'], ['min_cot', () => ['min COT'], '–']];
const PATTERN = { lateral: 'lateral undulation', eel: 'eel-like motion' };

let progress;
let plots = [];
const study = newestOnly(); // the study on screen: a reply for an earlier one is dropped
let shownId = null;
let downloadUrl = null;

const isPaper = (s) => s?.spec?.study === 'paper';

function status(text) { $('#paper-status').textContent = text; }

function clearReport() {
  for (const p of plots) p.destroy();
  plots = [];
  $('#paper-report').hidden = true;
  if (downloadUrl) { URL.revokeObjectURL(downloadUrl); downloadUrl = null; }
}

function leave() {
  study.cancel();
  shownId = null;
  progress.clear();
  clearReport();
  $('#paper-empty').hidden = true;
  showErrors($('#paper-errors'), []);
  syncStart(false);
}

function syncStart(running) {
  const btn = $('[data-testid="paper-start"]');
  btn.disabled = running;
  btn.title = running ? 'A study is running: wait for it or cancel it' : '';
}

/* ---------- the report ---------- */

const delta = (e, p) => (typeof e === 'number' && typeof p === 'number' && p !== 0 ? (e - p) / p : null);
function deltaCell(d) {
  if (d === null) return h('td', { class: 'num delta-cell' }, '—');
  const a = Math.abs(d);
  return h('td', { class: 'num delta-cell', 'data-size': a <= 0.15 ? 'small' : a <= 0.4 ? 'medium' : 'large' }, `${d > 0 ? '+' : d < 0 ? '−' : ''}${fmt(100 * a, 3)} %`);
}

function renderTable(el, n, entries) {
  const rows = entries.filter((e) => e.table === n).sort((a, b) => a.links - b.links || a.subfigure.localeCompare(b.subfigure));
  const pattern = rows[0]?.pattern;
  el.replaceChildren(
    h('caption', {}, `Table ${n} — ${PATTERN[pattern] || pattern || ''}`),
    h('thead', {},
      h('tr', {}, h('th', { scope: 'col', rowspan: 2 }, 'n'), h('th', { scope: 'col', rowspan: 2 }, 'Fig.'),
        ...QUANTITIES.map(([, name, unit]) => h('th', { scope: 'colgroup', colspan: 3, class: 'group' }, ...name(), ...unitLabel('', unit)))),
      h('tr', {}, ...QUANTITIES.flatMap(() => [h('th', { scope: 'col', class: 'sub' }, 'paper'), h('th', { scope: 'col', class: 'sub' }, 'eelab'), h('th', { scope: 'col', class: 'sub' }, 'Δ')]))),
    h('tbody', {}, ...rows.map((e) => h('tr', { 'data-testid': 'paper-table-row', 'data-links': e.links, 'data-subfigure': e.subfigure },
      h('th', { scope: 'row', class: 'num' }, String(e.links)),
      h('td', { title: `sub-figure (${e.subfigure})` }, `(${e.subfigure}) `, h('span', { class: 'muted' }, e.figure)),
      ...QUANTITIES.flatMap(([k]) => {
        const p = e.paper?.[k], v = e.eelab?.[k];
        return [h('td', { class: 'num', 'data-col': `paper-${k}` }, fmt(p)), h('td', { class: 'num', 'data-col': `eelab-${k}` }, fmt(v)), deltaCell(delta(v, p))];
      })))));
}

function rovPlot(el, yKey, yLabel, rov) {
  const fine = [...(rov.fine_grid || [])].sort((a, b) => a.tau_x_n - b.tau_x_n);
  const grid = [...(rov.paper_grid || [])].sort((a, b) => a.tau_x_n - b.tau_x_n);
  const u = linePlot(el, {
    xLabel: 'τx (N)', yLabel, height: 240,
    series: [
      { label: 'eelab, fine grid', points: { show: true, size: 5 } },
      { label: "eelab, the paper's grid", fill: PALETTE[1], paths: () => null, points: { show: true, size: 11, fill: PALETTE[1] } },
    ],
    opts: { legend: { show: true } },
  });
  u.setData(joinPoints([fine.map((r) => [r.tau_x_n, r[yKey]]), grid.map((r) => [r.tau_x_n, r[yKey]])]));
  el.dataset.series = '2';
  plots.push(u);
}

function renderRov(rov) {
  rovPlot($('#paper-rov-energy'), 'energy_j', 'E (J)', rov);
  rovPlot($('#paper-rov-cot'), 'cot', 'COT (–)', rov);
  const grid = [...(rov.paper_grid || [])].sort((a, b) => a.tau_x_n - b.tau_x_n);
  const lo = grid[0], hi = grid[grid.length - 1], p = rov.paper || {};
  const ratio = (a, b) => (typeof a === 'number' && typeof b === 'number' && b !== 0 ? a / b : null);
  const at = (r) => (r ? ` (τx = ${fmt(r.tau_x_n)} N)` : '');
  const rows = [
    ['Minimum energy E (J)', p.energy_min_j, lo?.energy_j, rov.factor_at_min_tau, at(lo)],
    ['Maximum energy E (J)', p.energy_max_j, hi?.energy_j, rov.factor_at_max_tau, at(hi)],
    ['Minimum COT (–)', p.cot_min, lo?.cot, ratio(p.cot_min, lo?.cot), at(lo)],
    ['Maximum COT (–)', p.cot_max, hi?.cot, ratio(p.cot_max, hi?.cot), at(hi)],
  ];
  $('#paper-rov-table').tBodies[0].replaceChildren(...rows.map(([name, paper, eelab, factor, where]) => h('tr', {},
    h('th', { scope: 'row' }, name), h('td', { class: 'num' }, fmt(paper, 5)),
    h('td', { class: 'num' }, fmt(eelab, 5), h('span', { class: 'muted' }, where)), h('td', { class: 'num' }, factor === null || factor === undefined ? '—' : `${fmt(factor, 4)} ×`))));
  const note = [];
  if (typeof rov.factor_at_min_tau === 'number') note.push(`The paper's printed energies are about ${fmt(rov.factor_at_min_tau, 3)} times eelab's physical integral ∫τ·ν dt.`);
  if (typeof rov.min_cot_physical === 'number') note.push(`eelab's lowest physical ROV COT: ${fmt(rov.min_cot_physical)}.`);
  if (p.source) note.push(`Printed values: ${p.source}.`);
  $('#paper-rov-note').textContent = note.join(' ');
}

function renderCotSpeed(report) {
  const el = $('#paper-cot-speed');
  const sets = [], series = [];
  const positive = (pts) => pts.filter(([x, y]) => x > 0 && y > 0).sort((a, b) => a[0] - b[0]);
  // One colour per n; lateral undulation filled, eel-like motion hollow; the ROV large, orange.
  for (const pattern of ['lateral', 'eel']) {
    [5, 10, 20].forEach((n, k) => {
      const pts = positive((report.snake_runs || []).filter((r) => r.links === n && r.pattern === pattern).map((r) => [r.mean_speed_m_s, r.cot]));
      sets.push(pts);
      const colour = PALETTE[k];
      // (fill only marks the legend: without paths nothing is filled on the plot)
      series.push({ label: `snake n = ${n}, ${pattern}`, stroke: colour, fill: pattern === 'eel' ? undefined : colour, paths: () => null,
        points: { show: true, size: pattern === 'eel' ? 8 : 7, width: 1.5, stroke: colour, fill: pattern === 'eel' ? '#ffffff' : colour } });
    });
  }
  const rov = positive((report.rov?.fine_grid || []).map((r) => [r.mean_speed_m_s, r.cot]));
  sets.push(rov);
  series.push({ label: 'ROV (fine τx grid)', stroke: '#1d2b36', fill: '#e69f00', paths: () => null, points: { show: true, size: 12, fill: '#e69f00', stroke: '#1d2b36', width: 1.5 } });
  const xs = sets.flat().map((p) => p[0]), ys = sets.flat().map((p) => p[1]);
  const u = linePlot(el, {
    xLabel: 'mean speed (m/s)', yLabel: 'COT (–)', height: 360, series,
    opts: {
      legend: { show: true },
      axes: [logAxis('mean speed (m/s)', 40), logAxis('COT (–)', 60)],
      scales: { x: { time: false, distr: 3, log: 10, range: logRange(xs) }, y: { distr: 3, log: 10, range: logRange(ys) } },
    },
  });
  u.setData(joinPoints(sets));
  el.dataset.series = String(sets.filter((s) => s.length).length);
  el.dataset.points = String(xs.length);
  plots.push(u);
}

function renderClaims(claims) {
  const against = { printed: "against the paper's printed ROV values", physical: "against eelab's physical ROV values" };
  $('#paper-claims').replaceChildren(...(claims || []).map((c) => h('li', { 'data-testid': 'paper-claim', 'data-id': c.id, 'data-pass': String(!!c.pass) },
    h('span', { class: 'verdict', 'data-pass': String(!!c.pass) }, c.pass ? 'PASS' : 'FAIL'), ' ',
    // The claim's text names its number, "(1) eel-like better for …"; add it where it does not.
    c.claim?.startsWith(`(${c.id})`) ? [h('span', { class: 'claim-id' }, `(${c.id})`), c.claim.slice(`(${c.id})`.length)] : [h('span', { class: 'claim-id' }, `(${c.id})`), ' ', c.claim],
    c.against ? h('span', { class: 'muted' }, ` — ${against[c.against] || `against ${c.against}`}`) : '')));
}

function renderMeta(id, r) {
  const statuses = Object.entries(r.statuses || {}).map(([k, v]) => `${k} ${v}`).join(', ');
  const items = [
    ['Study', h('a', { href: `#/sweeps/${id}`, title: id }, `sweep ${shortId(id)}`), r.quick ? ' (quick)' : ' (full)'],
    ['eelab version', r.version], ['Generated', r.generated_at],
    ['Runs', `${r.runs}${statuses ? ` (${statuses})` : ''}`], ['Wall time', duration(r.wall_time_s)],
    ['Solver', r.solver], ['Grids and published values', r.grids_origin],
  ];
  $('#paper-meta').replaceChildren(...items.map(([k, ...v]) => h('div', {}, h('dt', {}, k), h('dd', {}, ...v.map((x) => x ?? '—')))));
}

function renderReport(id, r) {
  clearReport();
  $('#paper-report').hidden = false; // visible first, so the plots get their width
  $('#paper-quick-warning').hidden = !r.quick;
  renderMeta(id, r);
  renderTable($('#paper-table-2'), 2, r.tables || []);
  renderTable($('#paper-table-3'), 3, r.tables || []);
  const ag = r.table_agreement || {};
  $('#paper-agreement').textContent = typeof ag.median_abs_rel === 'number' ? `Median |Δ| over the ${ag.entries} entries: ${fmt(100 * ag.median_abs_rel, 3)} %.` : '';
  renderRov(r.rov || {});
  renderCotSpeed(r);
  renderClaims(r.claims);
  $('#paper-md').textContent = r.markdown || '';
  downloadUrl = URL.createObjectURL(new Blob([r.markdown || ''], { type: 'text/markdown;charset=utf-8' }));
  $('#paper-download').href = downloadUrl;
}

/* ---------- one study ---------- */

async function loadReport(id, fresh) {
  status('Loading the report…');
  try {
    const r = await paperReport(id);
    if (!fresh()) return;
    renderReport(id, r);
    status('');
  } catch (err) {
    if (!fresh()) return;
    status('');
    showErrors($('#paper-errors'), [`Could not load the report: ${err.message}${err.status ? ` (HTTP ${err.status})` : ''}`]);
  }
}

function onEnd(fresh, s) {
  if (!fresh()) return;
  syncStart(false);
  if (s.status === 'completed') loadReport(s.id, fresh);
  else showErrors($('#paper-errors'), [`The study ended ${s.status}: it has no report. Run it again.`]);
}

async function show(id, fresh, first) {
  shownId = id;
  try {
    const s = first || await getSweep(id);
    if (!fresh()) return;
    if (!isPaper(s)) {
      $('#paper-empty').hidden = false;
      $('#paper-empty').replaceChildren(`Sweep ${id} is not a paper study: `, h('a', { href: `#/sweeps/${id}` }, 'open it in the Sweeps view'), '.');
      return;
    }
    syncStart(SWEEP_ACTIVE.has(s.status));
    progress.onUpdate = (x) => { if (fresh()) syncStart(SWEEP_ACTIVE.has(x.status)); };
    progress.onEnd = (x) => onEnd(fresh, x);
    progress.watch(id, s);
  } catch (err) {
    if (!fresh()) return;
    showErrors($('#paper-errors'), [err instanceof ApiError && err.status === 404 ? `No sweep with id ${id}.` : `Could not load the study: ${err.message}`]);
  }
}

/** Without an id: the newest completed paper study, if any. */
async function showNewest(fresh) {
  try {
    const { items } = await listSweeps();
    // Also when the user has navigated on and the hashchange is still queued: replaceState
    // below would otherwise overwrite the newer URL.
    if (!fresh() || !/^#\/paper\/?$/.test(location.hash)) return;
    const papers = items.filter(isPaper);
    const done = papers.find((s) => s.status === 'completed');
    const running = papers.find((s) => SWEEP_ACTIVE.has(s.status));
    if (done) {
      history.replaceState(null, '', `#/paper/${done.id}`);
      show(done.id, fresh, done);
      return;
    }
    const empty = $('#paper-empty');
    empty.hidden = false;
    empty.replaceChildren('No completed paper study yet: run one with the button above.',
      ...(running ? [' One is running: ', h('a', { href: `#/paper/${running.id}` }, 'follow its progress'), '.'] : []));
  } catch (err) {
    if (fresh()) showErrors($('#paper-errors'), [`Could not list the sweeps: ${err.message}`]);
  }
}

async function start(ev) {
  ev.preventDefault();
  const btn = $('[data-testid="paper-start"]');
  btn.disabled = true;
  showErrors($('#paper-errors'), []);
  status('Starting…');
  try {
    const s = await startPaper($('#p-quick').checked);
    status(`Study ${s.id} started: ${s.total} runs`);
    location.hash = `#/paper/${s.id}`;
  } catch (err) {
    status('');
    btn.disabled = false;
    const msgs = err.errors?.length ? err.errors.map((e) => `${e.field}: ${e.limit}`) : [];
    showErrors($('#paper-errors'), [`Could not start the study: ${err.message}${err.status ? ` (HTTP ${err.status})` : ''}`, ...msgs]);
  }
}

export function openPaper(id) {
  if (id && id === shownId) return;
  leave();
  const fresh = study.begin();
  if (id) show(id, fresh); else showNewest(fresh);
}

export function leavePaper() { leave(); }

export function initPaper() {
  progress = new SweepProgress($('#paper-progress-box'), { what: 'study' });
  $('#paper-form').addEventListener('submit', start);
}
