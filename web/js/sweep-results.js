// A sweep's results (View 5): COT and energy against a numeric axis (one series per value of the
// other axes), a COT heat map for two axes (heatmap.js), and the table with a link to each run.
import { SWEEP_ACTIVE } from './api.js';
import { linePlot, AXIS } from './plot.js';
import { fieldOf, withUnit, valueText } from './sweep-axes.js';
import { quantities, unitSuffix, headerCell, emptyRow } from './quantities.js';
import { $, h, fmt, shortId } from './util.js';

const RESULT_COLUMNS = quantities('time_s', 'distance_m', 'energy_j', 'cot', 'mean_power_w', 'mean_speed_m_s');

const keyOf = (vals) => JSON.stringify(vals);
function product(lists) {
  return lists.reduce((acc, l) => acc.flatMap((a) => l.map((v) => [...a, v])), [[]]);
}
const sortedValues = (a) => (a.values.every((v) => typeof v === 'number') ? [...new Set(a.values)].sort((x, y) => x - y) : [...new Set(a.values)]);

const isNumeric = (a) => a.values.every((v) => typeof v === 'number');

/**
 * Draws the results r of sweep c (the view's {plots, plotKey, xPath, ...}, kept between calls so
 * the plots are only rebuilt when their shape changes): COT and energy against the chosen numeric
 * axis, the heat map for two axes, the table.
 */
export function renderResults(c, r, heatmap) {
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
    pick.replaceChildren(...numericAxes.map((a) => h('option', { value: a.path }, `${fieldOf(a.path).name}${unitSuffix(fieldOf(a.path).unit)}`)));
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
      $('#sw-plot-cot figcaption').textContent = `Cost of transport COT (–) against ${xf.name}${unitSuffix(xf.unit)}`;
      $('#sw-plot-energy figcaption').textContent = `Energy E (J) against ${xf.name}${unitSuffix(xf.unit)}`;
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
    ...axes.map((a) => { const f = fieldOf(a.path); return headerCell(f.sym, f.unit === 'count' ? '' : f.unit, { title: a.path }); }),
    h('th', { scope: 'col' }, 'Status'),
    ...RESULT_COLUMNS.map(([, name, unit]) => headerCell(name, unit)),
    h('th', { scope: 'col' }, 'Run')];
  $('#sw-results-head').replaceChildren(...head);
  const rows = [...r.rows].sort((a, b) => a.index - b.index).map((row) => h('tr', { 'data-testid': 'sweep-result-row', 'data-index': row.index, 'data-status': row.status },
    h('td', { class: 'num' }, String(row.index)),
    ...axes.map((a) => { const v = row.point?.[a.path]; return h('td', { class: typeof v === 'number' ? 'num' : '' }, typeof v === 'number' ? fmt(v) : String(v ?? '—')); }),
    h('td', {}, h('span', { class: 'badge', 'data-status': row.status }, row.status)),
    ...RESULT_COLUMNS.map(([k]) => h('td', { class: 'num', 'data-col': k }, fmt(row[k]))),
    h('td', { class: 'nowrap' }, row.run_id ? h('a', { href: `#/live/${row.run_id}`, title: row.run_id, 'aria-label': `Open run ${row.run_id}` }, shortId(row.run_id)) : '—')));
  if (!rows.length) rows.push(emptyRow(head.length, 'No point has finished yet.'));
  $('#sw-results-body').replaceChildren(...rows);
  $('#sw-table-caption').textContent = `${r.rows.length} of ${r.total} points finished, in grid order`;
}
