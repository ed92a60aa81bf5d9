// A sweep's progress, shared by the Sweeps and Paper views: a <progress> bar (value = done, max =
// total), "done/total, failed, runs/s, ETA" as a live region, the status badge and a Cancel button,
// and the poller (GET /api/v1/sweeps/{id} every ~500 ms while the sweep runs). stop() ends the
// polling and clear() removes the bar, so only the view on screen shows one.
import { getSweep, cancelSweep, SWEEP_ACTIVE, ApiError } from './api.js';
import { h, fmt } from './util.js';

const POLL_MS = 500;
let seq = 0;

/** A duration for people: "45 s", "3 min 20 s", "1 h 5 min". */
export function duration(s) {
  if (typeof s !== 'number' || !Number.isFinite(s)) return '—';
  if (s < 60) return `${s < 10 ? fmt(s, 2) : Math.round(s)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${Math.round(s - 60 * m)} s`;
  return `${Math.floor(m / 60)} h ${m % 60} min`;
}

export function progressText(s) {
  const parts = [`${s.done}/${s.total} done`, `${s.failed} failed`];
  if (SWEEP_ACTIVE.has(s.status)) {
    parts.push(typeof s.runs_per_s === 'number' ? `${fmt(s.runs_per_s, 3)} runs/s` : '— runs/s');
    parts.push(`ETA ${typeof s.eta_s === 'number' ? duration(s.eta_s) : '—'}`);
  }
  return parts.join(', ');
}

export class SweepProgress {
  /** box: the element to render into; onUpdate(sweep) on every poll, onEnd(sweep) once it stops running. */
  constructor(box, { onUpdate, onEnd, what = 'sweep' } = {}) {
    this.box = box;
    this.onUpdate = onUpdate;
    this.onEnd = onEnd;
    this.what = what;
    this.id = null;
    this.token = 0;
    this.timer = null;
    this.els = null;
  }

  build(id) {
    const pid = `sweep-progress-${++seq}`;
    const els = {
      badge: h('span', { class: 'badge', 'data-testid': 'sweep-status' }, '…'),
      bar: h('progress', { id: pid, 'data-testid': 'sweep-progress', max: 1, value: 0 }),
      text: h('span', { class: 'progress-text', 'data-testid': 'sweep-progress-text', 'aria-live': 'polite' }, ''),
      cancel: h('button', { type: 'button', class: 'danger', 'data-testid': 'sweep-cancel', onclick: () => this.cancel() }, `Cancel ${this.what}`),
      msg: h('span', { class: 'hint', role: 'status' }, ''),
    };
    this.box.replaceChildren(h('div', { class: 'sweep-progress' },
      h('div', { class: 'progress-head' }, h('label', { for: pid }, `Progress of ${this.what} `, h('code', {}, id)), els.badge),
      h('div', { class: 'progress-row' }, els.bar, els.cancel),
      h('p', { class: 'progress-line' }, els.text, ' ', els.msg)));
    this.els = els;
  }

  render(s) {
    const { badge, bar, text, cancel } = this.els;
    badge.textContent = s.status;
    badge.dataset.status = s.status;
    bar.max = Math.max(1, s.total);
    bar.value = Math.min(s.done, s.total);
    bar.dataset.status = s.status;
    text.textContent = progressText(s);
    const active = SWEEP_ACTIVE.has(s.status);
    cancel.hidden = !active;
    if (!active) cancel.disabled = true;
  }

  /** Shows sweep `id` (optionally its document, already fetched) and polls it while it runs. */
  watch(id, first) {
    this.stop();
    this.id = id;
    this.build(id);
    const my = ++this.token;
    if (first) this.step(my, first); else this.tick(my);
  }

  step(my, s) {
    this.render(s);
    this.onUpdate?.(s);
    if (my !== this.token) return; // onUpdate may have moved on
    if (SWEEP_ACTIVE.has(s.status)) this.timer = setTimeout(() => this.tick(my), POLL_MS);
    else this.onEnd?.(s);
  }

  async tick(my) {
    try {
      const s = await getSweep(this.id);
      if (my !== this.token) return;
      this.els.msg.textContent = '';
      this.step(my, s);
    } catch (err) {
      if (my !== this.token) return;
      if (err instanceof ApiError && err.status === 404) { this.els.msg.textContent = `No sweep with id ${this.id}`; return; }
      this.els.msg.textContent = `Could not read the progress (${err.message}); retrying…`;
      this.timer = setTimeout(() => this.tick(my), 4 * POLL_MS);
    }
  }

  async cancel() {
    const my = this.token, { cancel, msg } = this.els;
    cancel.disabled = true;
    msg.textContent = 'Cancelling…';
    try {
      const s = await cancelSweep(this.id);
      if (my !== this.token) return;
      msg.textContent = 'Cancellation requested: the runs in flight are interrupted.';
      this.render(s);
    } catch (err) {
      if (my !== this.token) return;
      msg.textContent = err instanceof ApiError && err.status === 409 ? `The ${this.what} is no longer running.` : `Cancel failed: ${err.message}`;
    }
  }

  /** Stops polling (leaving the view); the bar stays until clear(). */
  stop() {
    this.token++;
    clearTimeout(this.timer);
    this.timer = null;
  }

  clear() {
    this.stop();
    this.id = null;
    this.els = null;
    this.box.replaceChildren();
  }
}
