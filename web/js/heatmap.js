// A heat map on a canvas for a two-axis sweep: one cell per grid point coloured by a value (COT),
// tick labels on both axes, a colour legend, values in the cells when they fit, and a tooltip on
// hover or keyboard focus (arrow keys move, Enter opens the cell's run). Cells without a value are
// drawn distinctly: hatched grey for points not finished yet, a red cross (and the status) for
// points that did not complete or have no COT.
import { h, fmt } from './util.js';
import { logTicks, tickLabel } from './ticks.js';

// Viridis, sampled.
const STOPS = ['#440154', '#414487', '#2a788e', '#22a884', '#7ad151', '#fde725'];
const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
const STOPS_RGB = STOPS.map(rgb);
const FONT = '12px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';
const INK = '#1d2b36', MUTED = '#5f6f7e';

export function colour(t) {
  const x = Math.min(1, Math.max(0, t)) * (STOPS.length - 1);
  const i = Math.min(STOPS.length - 2, Math.floor(x)), f = x - i;
  const [a, b] = [STOPS_RGB[i], STOPS_RGB[i + 1]];
  return a.map((v, k) => Math.round(v + f * (b[k] - v)));
}
const css = ([r, g, b]) => `rgb(${r},${g},${b})`;
const light = ([r, g, b]) => 0.299 * r + 0.587 * g + 0.114 * b > 150;

/** The colour scale of a set of values: linear, or logarithmic when they span more than a decade. */
export function scaleOf(values) {
  const v = values.filter((x) => typeof x === 'number' && Number.isFinite(x));
  if (!v.length) return null;
  const min = Math.min(...v), max = Math.max(...v);
  const log = min > 0 && max / min > 10;
  const f = log ? Math.log : (x) => x;
  const span = f(max) - f(min);
  return { min, max, log, t: (x) => (span > 0 ? (f(x) - f(min)) / span : 0.5), at: (t) => (log ? min * (max / min) ** t : min + t * (max - min)) };
}

export class Heatmap {
  /**
   * fig: a container with a canvas[data-testid=sweep-heatmap], a .heat-tip and a .heat-legend.
   * onOpen(cell) when a cell is clicked or Enter is pressed on it.
   */
  constructor(fig, { onOpen } = {}) {
    this.fig = fig;
    this.canvas = fig.querySelector('canvas');
    this.tip = fig.querySelector('.heat-tip');
    this.legend = fig.querySelector('.heat-legend');
    this.onOpen = onOpen;
    this.data = null;
    this.focus = null;
    this.layout = null;
    this.canvas.addEventListener('mousemove', (e) => this.hover(e));
    this.canvas.addEventListener('mouseleave', () => { if (!this.kbd) this.hideTip(); });
    this.canvas.addEventListener('click', (e) => { const c = this.cellAt(e); if (c?.cell?.run_id) this.onOpen?.(c.cell); });
    this.canvas.addEventListener('keydown', (e) => this.key(e));
    this.canvas.addEventListener('blur', () => { this.kbd = false; this.focus = null; this.hideTip(); this.draw(); });
    this.ro = new ResizeObserver(() => this.draw());
    this.ro.observe(this.canvas.parentElement);
  }

  /**
   * data: {xs: [label values], ys: [...], xLabel, yLabel, valueLabel, cells: (i, j) => {value, state: 'ok'|'pending'|'failed', label, title, run_id}}
   * xs run left to right, ys bottom to top.
   */
  set(data) {
    this.data = data;
    this.scale = scaleOf(data.xs.flatMap((_, i) => data.ys.map((__, j) => data.cells(i, j)).filter((c) => c.state === 'ok').map((c) => c.value)));
    this.canvas.setAttribute('aria-label', `Heat map of ${data.valueLabel} over ${data.xLabel} and ${data.yLabel}; the table below lists the same values. Arrow keys move between cells.`);
    this.renderLegend();
    this.draw();
  }

  renderLegend() {
    const s = this.scale;
    const grad = `linear-gradient(to right, ${STOPS.join(', ')})`;
    // A log scale gets its ticks at 1, 2, 5 × 10^k (ticks.js), a linear one five even steps.
    const at = (v, text) => h('span', { style: `left:${s.t(v) * 100}%` }, text);
    const ticks = !s ? [] : s.log ? logTicks(s.min, s.max, 7).map((v) => at(v, tickLabel(v)))
      : [0, 0.25, 0.5, 0.75, 1].map((t) => at(s.at(t), fmt(s.at(t), 3)));
    this.legend.replaceChildren(
      h('div', { class: 'heat-scale' },
        h('span', { class: 'heat-scale-label' }, `${this.data.valueLabel}${s?.log ? ' (log scale)' : ''}`),
        h('div', { class: 'heat-bar-wrap' }, h('div', { class: 'heat-bar', style: `background:${grad}` }), h('div', { class: 'heat-ticks' }, ...ticks))),
      h('span', { class: 'heat-key' }, h('span', { class: 'heat-swatch pending', 'aria-hidden': 'true' }), 'not finished yet'),
      h('span', { class: 'heat-key' }, h('span', { class: 'heat-swatch failed', 'aria-hidden': 'true' }), 'not completed / no COT'));
  }

  draw() {
    const d = this.data;
    if (!d) return;
    const c = this.canvas, dpr = window.devicePixelRatio || 1;
    const W = Math.max(280, Math.floor(c.parentElement.clientWidth || 600));
    const ctx = c.getContext('2d');
    ctx.font = FONT;
    const nx = d.xs.length, ny = d.ys.length;
    const yTickW = Math.max(...d.ys.map((v) => ctx.measureText(fmt(v)).width), 10);
    const left = Math.ceil(yTickW + 34), right = 12, top = 10, bottom = 46;
    const cw = (W - left - right) / nx;
    const ch = Math.min(56, Math.max(26, 360 / ny));
    const H = Math.ceil(top + ch * ny + bottom);
    if (c.width !== Math.round(W * dpr) || c.height !== Math.round(H * dpr)) {
      c.width = Math.round(W * dpr);
      c.height = Math.round(H * dpr);
      c.style.height = `${H}px`;
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, W, H);
    ctx.font = FONT;
    this.layout = { left, top, cw, ch, nx, ny };
    const showText = cw >= 46 && ch >= 20;
    for (let i = 0; i < nx; i++) {
      for (let j = 0; j < ny; j++) {
        const cell = d.cells(i, j);
        const x = left + i * cw, y = top + (ny - 1 - j) * ch;
        if (cell.state === 'ok' && this.scale) {
          const col = colour(this.scale.t(cell.value));
          ctx.fillStyle = css(col);
          ctx.fillRect(x, y, cw, ch);
          if (showText) {
            ctx.fillStyle = light(col) ? INK : '#ffffff';
            ctx.textAlign = 'center';
            ctx.textBaseline = 'middle';
            ctx.fillText(fmt(cell.value, 3), x + cw / 2, y + ch / 2);
          }
        } else if (cell.state === 'failed') {
          ctx.fillStyle = '#fbe3e1';
          ctx.fillRect(x, y, cw, ch);
          ctx.strokeStyle = '#b3261e';
          ctx.lineWidth = 2;
          ctx.beginPath();
          ctx.moveTo(x + 6, y + 6); ctx.lineTo(x + cw - 6, y + ch - 6);
          ctx.moveTo(x + cw - 6, y + 6); ctx.lineTo(x + 6, y + ch - 6);
          ctx.stroke();
          if (showText && cell.label) {
            const w = ctx.measureText(cell.label).width + 8;
            ctx.fillStyle = '#fbe3e1';
            ctx.fillRect(x + cw / 2 - w / 2, y + ch / 2 - 8, w, 16);
            ctx.fillStyle = '#b3261e';
            ctx.textAlign = 'center';
            ctx.textBaseline = 'middle';
            ctx.fillText(cell.label, x + cw / 2, y + ch / 2);
          }
        } else {
          ctx.fillStyle = '#eef1f4';
          ctx.fillRect(x, y, cw, ch);
          ctx.save();
          ctx.beginPath();
          ctx.rect(x, y, cw, ch);
          ctx.clip();
          ctx.strokeStyle = '#c9d2db';
          ctx.lineWidth = 1;
          ctx.beginPath();
          for (let k = -ch; k < cw; k += 8) { ctx.moveTo(x + k, y + ch); ctx.lineTo(x + k + ch, y); }
          ctx.stroke();
          ctx.restore();
        }
      }
    }
    // Cell borders, then the focused cell.
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 1;
    for (let i = 0; i <= nx; i++) { ctx.beginPath(); ctx.moveTo(left + i * cw, top); ctx.lineTo(left + i * cw, top + ny * ch); ctx.stroke(); }
    for (let j = 0; j <= ny; j++) { ctx.beginPath(); ctx.moveTo(left, top + j * ch); ctx.lineTo(left + nx * cw, top + j * ch); ctx.stroke(); }
    if (this.focus) {
      const [i, j] = this.focus;
      ctx.strokeStyle = '#f2a900';
      ctx.lineWidth = 3;
      ctx.strokeRect(left + i * cw + 1.5, top + (ny - 1 - j) * ch + 1.5, cw - 3, ch - 3);
    }
    // Tick labels and axis titles.
    ctx.fillStyle = INK;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const every = Math.max(1, Math.ceil(44 / cw));
    d.xs.forEach((v, i) => { if (i % every === 0) ctx.fillText(fmt(v), left + (i + 0.5) * cw, top + ny * ch + 5); });
    ctx.fillStyle = MUTED;
    ctx.fillText(d.xLabel, left + (nx * cw) / 2, top + ny * ch + 24);
    ctx.fillStyle = INK;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    const everyY = Math.max(1, Math.ceil(16 / ch));
    d.ys.forEach((v, j) => { if (j % everyY === 0) ctx.fillText(fmt(v), left - 6, top + (ny - 1 - j + 0.5) * ch); });
    ctx.save();
    ctx.translate(12, top + (ny * ch) / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillStyle = MUTED;
    ctx.fillText(d.yLabel, 0, 0);
    ctx.restore();
    this.fig.dataset.cells = String(nx * ny);
  }

  cellAt(e) {
    const L = this.layout;
    if (!L) return null;
    const r = this.canvas.getBoundingClientRect();
    const x = e.clientX - r.left, y = e.clientY - r.top;
    const i = Math.floor((x - L.left) / L.cw), row = Math.floor((y - L.top) / L.ch);
    if (i < 0 || i >= L.nx || row < 0 || row >= L.ny) return null;
    const j = L.ny - 1 - row;
    return { i, j, cell: this.data.cells(i, j) };
  }

  hover(e) {
    const c = this.cellAt(e);
    if (!c) { this.hideTip(); this.canvas.title = ''; this.canvas.style.cursor = ''; return; }
    this.canvas.title = c.cell.title;
    this.canvas.style.cursor = c.cell.run_id ? 'pointer' : '';
    this.showTip(c.i, c.j);
  }

  showTip(i, j) {
    const L = this.layout, cell = this.data.cells(i, j);
    this.tip.textContent = cell.title;
    this.tip.hidden = false;
    const x = L.left + (i + 0.5) * L.cw, y = L.top + (L.ny - 1 - j) * L.ch;
    const w = this.canvas.clientWidth;
    this.tip.style.left = `${Math.min(Math.max(4, x - 120), w - 244)}px`;
    this.tip.style.top = `${Math.max(0, y - 8)}px`;
    this.tip.style.transform = 'translateY(-100%)';
  }

  hideTip() { this.tip.hidden = true; }

  key(e) {
    const L = this.layout;
    if (!L) return;
    const moves = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    if (moves[e.key]) {
      e.preventDefault();
      const [i, j] = this.focus || [0, 0];
      const [di, dj] = this.focus ? moves[e.key] : [0, 0];
      this.focus = [Math.min(L.nx - 1, Math.max(0, i + di)), Math.min(L.ny - 1, Math.max(0, j + dj))];
      this.kbd = true;
      this.draw();
      this.showTip(...this.focus);
    } else if (e.key === 'Enter' && this.focus) {
      const cell = this.data.cells(...this.focus);
      if (cell.run_id) this.onOpen?.(cell);
    } else if (e.key === 'Escape') {
      this.hideTip();
    }
  }

  destroy() { this.ro.disconnect(); }
}
