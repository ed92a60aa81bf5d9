// uPlot helpers: plots that follow their container's width and batch updates per frame.
import uPlot from '../vendor/uplot-1.6.32/uPlot.esm.js';
import { logTicks, tickLabel, logRangeOf } from './ticks.js';

export { uPlot };
export const PALETTE = ['#0b6e99', '#d1495b', '#2a9d4b', '#e69f00', '#7b4fb3', '#3d5a80', '#b5651d', '#009e9e'];

export const AXIS = { stroke: '#44505c', grid: { stroke: '#e3e8ee', width: 1 }, ticks: { stroke: '#cfd6de', width: 1 } };

function widthOf(el) {
  return Math.max(200, Math.floor(el.clientWidth || el.getBoundingClientRect().width || 400));
}

/** A line plot in `el` (a <figure>): xLabel, series [{label, stroke}], optional extra uPlot options. */
export function linePlot(el, { xLabel = 't (s)', yLabel = '', series, height = 190, opts = {} }) {
  el.querySelector('.uplot')?.remove();
  const options = {
    width: widthOf(el),
    height,
    scales: { x: { time: false } },
    legend: { show: series.length > 1 || opts.legend?.show === true },
    cursor: { drag: { x: true, y: false } },
    axes: [{ ...AXIS, label: xLabel, size: 40 }, { ...AXIS, label: yLabel, size: 60 }],
    series: [{ label: xLabel }, ...series.map((s, i) => ({ stroke: PALETTE[i % PALETTE.length], width: 1.5, spanGaps: true, ...s }))],
    ...opts,
  };
  const empty = [[], ...series.map(() => [])];
  const u = new uPlot(options, empty, el);
  const ro = new ResizeObserver(() => {
    const w = widthOf(el);
    if (Math.abs(w - u.width) > 2) u.setSize({ width: w, height });
  });
  ro.observe(el);
  const destroy = u.destroy.bind(u);
  u.destroy = () => { ro.disconnect(); destroy(); };
  return u;
}

// Log axes: ticks at 1, 2, 5 × 10^k (ticks.js, the one helper of every log plot), as many as the
// axis has room for, and a range padded around the data out to the next such values (uPlot's
// default would widen it to whole decades). The labels drawn are also left on the plot's figure
// as data-ticks-x / data-ticks-y (space-separated), for the tests and for a screen reader's
// neighbour text.
export const logSplits = (u, axisIdx, min, max) => {
  const horizontal = axisIdx === 0;
  const px = (horizontal ? u.bbox?.width : u.bbox?.height) / (window.devicePixelRatio || 1) || (horizontal ? u.width : u.height);
  // All of 1, 2, 5 when 1 -> 2 (the closest pair, 0.3 of a decade) has room for a label, else the
  // decades when a decade has, else as many decades as there is room for.
  const gap = horizontal ? 44 : 20, decades = Math.log10(max / min), perDecade = px / decades;
  const most = perDecade * Math.log10(2) >= gap ? Infinity : perDecade >= gap ? Math.floor(decades) + 1 : Math.max(2, Math.floor(px / gap));
  return logTicks(min, max, most);
};
export const logValues = (u, splits, axisIdx) => {
  const labels = splits.map(tickLabel);
  const fig = u.root?.parentElement;
  if (fig?.dataset) fig.dataset[axisIdx === 0 ? 'ticksX' : 'ticksY'] = labels.join(' ');
  return labels;
};
export function logRange(vals) {
  return (u, min, max) => logRangeOf([...vals, min, max]);
}
/** uPlot axes options for a log axis with the ticks above. */
export const logAxis = (label, size) => ({ ...AXIS, label, size, splits: logSplits, values: logValues, filter: (u, splits) => splits });

/**
 * Point sets of several series ([[x, y], ...] each) on one sorted x array, null where a series has
 * no point: uPlot's data for a scatter plot.
 */
export function joinPoints(sets) {
  const xs = [...new Set(sets.flatMap((s) => s.map((p) => p[0])))].sort((a, b) => a - b);
  const at = new Map(xs.map((x, i) => [x, i]));
  return [xs, ...sets.map((s) => {
    const y = new Array(xs.length).fill(null);
    for (const [x, v] of s) y[at.get(x)] = v;
    return y;
  })];
}

/**
 * A live line plot of one y against t, appended to point by point and redrawn at most once per
 * animation frame. el.dataset.points tells how many points it holds.
 */
export class LivePlot {
  constructor(el, label, yLabel) {
    this.el = el;
    this.x = [];
    this.y = [];
    this.u = linePlot(el, { yLabel, series: [{ label }] });
    this.pending = false;
  }
  push(x, y) {
    this.x.push(x);
    this.y.push(y);
    if (!this.pending) {
      this.pending = true;
      requestAnimationFrame(() => this.flush());
    }
  }
  flush() {
    this.pending = false;
    this.u.setData([this.x, this.y]);
    this.el.dataset.points = String(this.x.length);
  }
  reset() {
    this.x = [];
    this.y = [];
    this.flush();
  }
  destroy() { this.u.destroy(); }
}
