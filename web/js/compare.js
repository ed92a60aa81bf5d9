// View 3b: several finished runs side by side — overlaid P(t) and E(t) from their stored samples,
// COT against mean speed on log axes, and a table of their parameters and results.
import { getRun, samples } from './api.js';
import { linePlot, uPlot, PALETTE, logAxis, logRange } from './plot.js';
import { quantities, unitLabel, newestOnly } from './quantities.js';
import { $, h, fmt, shortId, getPath, showErrors } from './util.js';

let plots = [];
const opening = newestOnly();

// [label, path, unit]: the parameters, then every result.
const ROWS = [
  ['Robot', 'robot', ''], ['Status', 'status', ''],
  ['Links', 'normalized_request.snake.links', ''], ['Gait', 'normalized_request.gait.pattern', ''],
  ['α', 'normalized_request.gait.alpha_deg', 'deg'], ['ω', 'normalized_request.gait.omega_deg_s', 'deg/s'],
  ['δ', 'normalized_request.gait.delta_deg', 'deg'], ['γ', 'normalized_request.gait.gamma_deg', 'deg'],
  ['τx', 'normalized_request.thrust.tau[0]', 'N'], ['Solver', 'normalized_request.solver.method', ''],
  ['rtol', 'normalized_request.solver.rtol', '–'],
  ...quantities('distance_m', 'time_s', 'energy_j', 'cot', 'mean_power_w', 'mean_speed_m_s', 'max_speed_m_s', 'energy_balance_residual')
    .map(([key, name, unit]) => [name, `result.${key}`, unit]),
];

const label = (run) => `${run.robot} ${shortId(run.id)}`;

function clear() {
  for (const p of plots) p.destroy();
  plots = [];
}

function overlay(el, runs, tables, col, yLabel) {
  const data = uPlot.join(tables.map((t) => [t.x, t[col]]));
  const u = linePlot(el, { yLabel, height: 240, series: runs.map((r) => ({ label: label(r) })), opts: { legend: { show: true } } });
  u.setData(data);
  el.dataset.series = String(runs.length);
  plots.push(u);
}

function scatter(el, runs) {
  const pts = runs.map((r, i) => ({ i, x: r.result?.mean_speed_m_s, y: r.result?.cot })).filter((p) => p.x > 0 && p.y > 0);
  const xs = [...new Set(pts.map((p) => p.x))].sort((a, b) => a - b);
  const data = [xs, ...runs.map((_, i) => xs.map((x) => (pts.find((p) => p.i === i && p.x === x)?.y ?? null)))];
  const u = linePlot(el, {
    xLabel: 'mean speed (m/s)', yLabel: 'COT (–)', height: 240,
    series: runs.map((r, i) => ({ label: label(r), paths: () => null, points: { show: true, size: 11, fill: PALETTE[i % PALETTE.length] } })),
    opts: {
      legend: { show: true },
      axes: [logAxis('mean speed (m/s)', 40), logAxis('COT (–)', 60)],
      // Log axes padded around the points (uPlot's default would widen a narrow range to whole decades).
      scales: { x: { time: false, distr: 3, log: 10, range: logRange(pts.map((p) => p.x)) }, y: { distr: 3, log: 10, range: logRange(pts.map((p) => p.y)) } },
    },
  });
  u.setData(data);
  el.dataset.series = String(pts.length);
  plots.push(u);
}

function table(runs) {
  const t = $('#compare-table');
  const head = h('tr', {}, h('th', { scope: 'col' }, 'Quantity'),
    ...runs.map((r, i) => h('th', { scope: 'col' }, h('span', { class: 'swatch', style: `background:${PALETTE[i % PALETTE.length]}` }), ' ',
      h('a', { href: `#/live/${r.id}` }, label(r)), i ? ' (Δ vs first)' : ' (baseline)')));
  t.tHead.replaceChildren(head);
  t.tBodies[0].replaceChildren(...ROWS.map(([name, path, unit]) => {
    const base = getPath(runs[0], path);
    return h('tr', {}, h('th', { scope: 'row' }, ...unitLabel(name, unit)),
      ...runs.map((r, i) => {
        const v = getPath(r, path);
        if (typeof v !== 'number') return h('td', {}, v ?? '—');
        let delta = '';
        if (i && typeof base === 'number' && Math.abs(v - base) > 1e-9 * Math.max(Math.abs(v), Math.abs(base))) {
          const rel = base !== 0 ? ` (${v > base ? '+' : ''}${fmt((100 * (v - base)) / Math.abs(base), 3)} %)` : '';
          delta = `Δ ${v > base ? '+' : ''}${fmt(v - base)}${rel}`;
        }
        return h('td', { class: 'num' }, fmt(v, 5), delta ? h('div', { class: 'delta' }, delta) : '');
      }));
  }));
}

export async function openCompare(ids) {
  const fresh = opening.begin();
  clear();
  showErrors($('#compare-errors'), []);
  if (ids.length < 2) { showErrors($('#compare-errors'), ['Select at least two finished runs in the Runs view.']); return; }
  try {
    const runs = await Promise.all(ids.map((id) => getRun(id)));
    const tables = await Promise.all(runs.map(async (r) => {
      const every = Math.max(1, Math.ceil(((r.result?.time_s || 0) * (r.normalized_request?.output?.rate_hz || 50)) / 3000));
      const s = await samples(r.id, every);
      const ci = (n) => s.columns.indexOf(n);
      return { x: s.rows.map((row) => row[ci('t_s')]), p: s.rows.map((row) => row[ci('power_w')]), e: s.rows.map((row) => row[ci('energy_j')]) };
    }));
    if (!fresh()) return;
    overlay($('#cmp-power'), runs, tables, 'p', 'P (W)');
    overlay($('#cmp-energy'), runs, tables, 'e', 'E (J)');
    scatter($('#cmp-scatter'), runs);
    table(runs);
  } catch (err) {
    if (fresh()) showErrors($('#compare-errors'), [`Could not load the runs: ${err.message}`]);
  }
}

export function leaveCompare() { opening.cancel(); clear(); }
