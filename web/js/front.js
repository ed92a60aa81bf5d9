// The Optimise view's plot: COT against mean speed on log axes (ticks at 1, 2, 5 × 10^k) with the
// runs already in the database for the same robot (grey), the optimisation's own evaluations
// (pale blue) and its Pareto front (or its best point) as a line whose points are coloured by a
// value per point (the range under the mission panel's figures), with a colour legend. A click on
// a front point calls onPick(point). The figure's data-grid-points, data-eval-points and
// data-front-points tell what is drawn.
import { linePlot, joinPoints, logAxis, logRange } from './plot.js';
import { colour, scaleOf } from './heatmap.js';
import { logTicks, tickLabel } from './ticks.js';
import { h, fmt } from './util.js';

const INK = '#1d2b36', NO_VALUE = '#9aa7b3';
const rgb = ([r, g, b]) => `rgb(${r},${g},${b})`;
const PICK_PX = 12;

export class FrontPlot {
  /** fig: a <figure>; legend: an element for the colour legend; onPick(point) on a click. */
  constructor(fig, legend, { onPick, valueLabel = 'range (km)', valueScale = 1e-3 } = {}) {
    this.fig = fig;
    this.legend = legend;
    this.onPick = onPick;
    this.valueLabel = valueLabel;
    this.valueScale = valueScale;
    this.u = null;
    this.front = [];
    this.values = [];
    this.valueOf = null;
    this.selected = null;
  }

  destroy() {
    this.u?.destroy();
    this.u = null;
    this.legend.replaceChildren();
  }

  /** grid, evals: [[speed, cot], ...]; front: [{speed, cot, ...}] (drawn in order of speed). */
  set({ grid, evals, front, gridLabel }) {
    this.destroy();
    const pos = (pts) => pts.filter(([x, y]) => x > 0 && y > 0);
    grid = pos(grid);
    evals = pos(evals);
    this.front = front.filter((p) => p.speed > 0 && p.cot > 0).sort((a, b) => a.speed - b.speed);
    const all = [...grid, ...evals, ...this.front.map((p) => [p.speed, p.cot])];
    const dot = (fill, size) => ({ paths: () => null, points: { show: true, size, width: 0, fill, stroke: fill } });
    this.u = linePlot(this.fig, {
      xLabel: 'mean speed (m/s)', yLabel: 'COT (–)', height: 380,
      series: [
        { label: gridLabel, stroke: '#8e9ba7', fill: '#a3afba', ...dot('#a3afba', 6) },
        { label: "this optimisation's evaluations", stroke: '#7fb3d0', fill: '#a9cde2', ...dot('#a9cde2', 5) },
        { label: this.front.length > 1 ? 'Pareto front (points coloured by range)' : 'best gait', stroke: INK, width: 1.5, points: { show: false } },
      ],
      opts: {
        legend: { show: true },
        axes: [logAxis('mean speed (m/s)', 40), logAxis('COT (–)', 60)],
        scales: { x: { time: false, distr: 3, log: 10, range: logRange(all.map((p) => p[0])) }, y: { distr: 3, log: 10, range: logRange(all.map((p) => p[1])) } },
        hooks: { draw: [(u) => this.drawFront(u)] },
      },
    });
    this.u.setData(joinPoints([grid, evals, this.front.map((p) => [p.speed, p.cot])]));
    this.u.over.addEventListener('click', (e) => {
      const p = this.pointAt(e.clientX, e.clientY);
      if (p) this.onPick?.(p);
    });
    Object.assign(this.fig.dataset, { gridPoints: grid.length, evalPoints: evals.length, frontPoints: this.front.length });
    this.colourByPoint(this.valueOf || (() => null));
  }

  /** The colour values by point object, whatever order the caller holds them in. */
  colourByPoint(valueOf) {
    this.valueOf = valueOf;
    this.values = this.front.map((p) => valueOf(p));
    this.scale = scaleOf(this.values);
    this.renderLegend();
    this.u?.redraw(false, false);
  }

  fillOf(i) {
    const v = this.values[i];
    return typeof v === 'number' && this.scale ? rgb(colour(this.scale.t(v))) : NO_VALUE;
  }

  drawFront(u) {
    const ctx = u.ctx, dpr = window.devicePixelRatio || 1;
    ctx.save();
    this.front.forEach((p, i) => {
      const x = u.valToPos(p.speed, 'x', true), y = u.valToPos(p.cot, 'y', true);
      ctx.beginPath();
      ctx.arc(x, y, (p === this.selected ? 8 : 6) * dpr, 0, 2 * Math.PI);
      ctx.fillStyle = this.fillOf(i);
      ctx.fill();
      ctx.lineWidth = (p === this.selected ? 2.5 : 1) * dpr;
      ctx.strokeStyle = INK;
      ctx.stroke();
    });
    ctx.restore();
  }

  /** Page coordinates of the front points (for the tests and for keyboard-free clicking). */
  positions() {
    if (!this.u) return [];
    const r = this.u.over.getBoundingClientRect();
    return this.front.map((p) => ({ x: r.left + this.u.valToPos(p.speed, 'x'), y: r.top + this.u.valToPos(p.cot, 'y'), point: p }));
  }

  pointAt(clientX, clientY) {
    let best = null, bestD = PICK_PX;
    for (const { x, y, point } of this.positions()) {
      const d = Math.hypot(x - clientX, y - clientY);
      if (d <= bestD) { best = point; bestD = d; }
    }
    return best;
  }

  select(p) {
    this.selected = p;
    this.u?.redraw(false, false);
  }

  renderLegend() {
    const s = this.scale;
    if (!s) { this.legend.replaceChildren(h('span', { class: 'muted' }, 'no range to colour by (set a valid mission)')); return; }
    const stops = [0, 0.2, 0.4, 0.6, 0.8, 1].map((t) => rgb(colour(t))).join(', ');
    const k = this.valueScale;
    const at = (v, text) => h('span', { style: `left:${s.t(v) * 100}%` }, text);
    const ticks = s.log ? logTicks(s.min, s.max, 6).map((v) => at(v, tickLabel(v * k)))
      : (s.max > s.min ? [0, 0.25, 0.5, 0.75, 1] : [0.5]).map((t) => at(s.at(t), fmt(s.at(t) * k, 3)));
    this.legend.replaceChildren(h('div', { class: 'heat-scale' },
      h('span', { class: 'heat-scale-label' }, `${this.valueLabel}${s.log ? ' (log scale)' : ''}`),
      h('div', { class: 'heat-bar-wrap' }, h('div', { class: 'heat-bar', style: `background:linear-gradient(to right, ${stops})` }), h('div', { class: 'heat-ticks' }, ...ticks))));
  }
}
