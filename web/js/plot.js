// uPlot helpers: plots that follow their container's width and batch updates per frame.
import uPlot from '../vendor/uplot-1.6.32/uPlot.esm.js';

export { uPlot };
export const PALETTE = ['#0b6e99', '#d1495b', '#2a9d4b', '#e69f00', '#7b4fb3', '#3d5a80', '#b5651d', '#009e9e'];

const AXIS = { stroke: '#44505c', grid: { stroke: '#e3e8ee', width: 1 }, ticks: { stroke: '#cfd6de', width: 1 } };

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
