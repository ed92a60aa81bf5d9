// View 2: a run live over the WebSocket stream — animation, plots, control, input sliders,
// reconnection with since=<last seq>, and the result when the run ends.
import { api, getRun, control, changeInputs, waitRun, TERMINAL, ApiError } from './api.js';
import { LivePlot } from './plot.js';
import { drawingOf } from './draw.js';
import { initSliders, showSliders, hideSliders, describeInputs } from './live-sliders.js';
import { quantities } from './quantities.js';
import { $, $$, h, fmt } from './util.js';

const STREAM_RATE_HZ = 30;
// The result panel: [key, label, unit] and each one's data-testid="result-…".
const RESULT_ROWS = quantities('energy_j', ['cot', 'Cost of transport'], 'mean_speed_m_s', 'time_s', 'distance_m', 'mean_power_w', 'energy_balance_residual');
const RESULT_IDS = ['energy', 'cot', 'speed', 'time', 'distance', 'power', 'residual'];
const MAX_TRAIL = 20000;
let plots;
let cur = null; // the run on screen
let drawPending = false;

function setConn(state, text) {
  const el = $('#conn');
  el.dataset.state = state;
  el.textContent = text;
}

function setStatus(status) {
  const el = $('#live-status');
  el.textContent = status;
  el.dataset.status = status;
  if (cur) cur.status = status;
  syncButtons();
}

function syncButtons() {
  const live = cur && !cur.ended && (cur.status === 'running' || cur.status === 'paused');
  $('#btn-pause').disabled = !live || cur.status === 'paused';
  $('#btn-resume').disabled = !live || cur.status !== 'paused';
  $('#btn-stop').disabled = !live;
  for (const s of $$('#view-live input[type=range]')) s.disabled = !live;
  // The speed of a paced run (hello.realtime_factor); an unpaced one runs as fast as it can.
  const paced = live && cur.rate !== null && cur.rate !== undefined;
  $('#live-rate').disabled = !paced;
  $('#btn-rate').disabled = !paced;
}

function message(text, isError = false) {
  const el = $('#live-msg');
  el.textContent = text;
  el.classList.toggle('error', isError);
}

function logEvent(ev) {
  const t = typeof ev.t_s === 'number' ? `t = ${ev.t_s.toFixed(2)} s` : '';
  let what = ev.event;
  if (ev.event === 'status') what = `status: ${ev.status}`;
  if (ev.event === 'stop' && ev.reason) what = `stop (${ev.reason})`;
  if (ev.event === 'rate') what = `speed ×${fmt(ev.realtime_factor)}`;
  if (ev.event === 'inputs') {
    const parts = describeInputs(ev);
    if (ev.blend_s !== undefined) parts.push(`blend ${fmt(ev.blend_s)} s`);
    what = `inputs: ${parts.join(', ') || 'unchanged'}`;
  }
  $('#event-log').append(h('li', { 'data-event': ev.event }, h('span', { class: 'muted' }, t), ' ', what));
  const log = $('#event-log');
  log.scrollTop = log.scrollHeight;
}

function onEvent(ev) {
  if (ev.event_seq !== undefined) {
    if (cur.events.has(ev.event_seq)) return; // replayed on every reconnect
    cur.events.add(ev.event_seq);
  }
  logEvent(ev);
  if (ev.event === 'pause') setStatus('paused');
  else if (ev.event === 'resume') setStatus('running');
  else if (ev.event === 'status') setStatus(ev.status);
  else if (ev.event === 'rate') {
    cur.rate = ev.realtime_factor;
    $('#live-rate').value = String(ev.realtime_factor);
  }
}

function normalize(f) {
  // Live snake frames: x_m, y_m, heading_deg, links; live ROV frames: pose; stored replays: the sample columns.
  const pose = f.pose || [f.x_m, f.y_m, f.z_m, f.roll_deg, f.pitch_deg, f.yaw_deg];
  return {
    t: f.t, seq: f.seq, x: pose[0], y: pose[1], z: pose[2] ?? 0, pitch_deg: pose[4], heading_deg: f.heading_deg ?? f.yaw_deg ?? pose[5],
    links: f.links, speed: f.speed_m_s, power: f.power_w, energy: f.energy_j, distance: f.distance_m, replayed: !!f.replayed,
  };
}

function onState(f) {
  if (cur.lastSeq !== null && f.seq <= cur.lastSeq) return; // already have it
  cur.lastSeq = f.seq;
  cur.frames++;
  const s = normalize(f);
  cur.latest = s;
  if (s.replayed) cur.replayed = true;
  cur.trail.push(drawingOf(cur.robot).trailPoint(s));
  if (cur.trail.length > MAX_TRAIL) cur.trail.splice(0, cur.trail.length - MAX_TRAIL);
  if (s.power !== undefined) plots.power.push(s.t, s.power);
  if (s.energy !== undefined) plots.energy.push(s.t, s.energy);
  if (s.speed !== undefined) plots.speed.push(s.t, s.speed);
  if (s.distance !== undefined) plots.distance.push(s.t, s.distance);
  requestDraw();
}

function requestDraw() {
  if (drawPending) return;
  drawPending = true;
  requestAnimationFrame(() => {
    drawPending = false;
    draw();
  });
}

function draw() {
  if (!cur) return;
  const canvas = $('#live-canvas');
  const s = cur.latest;
  if (s) {
    $('#ro-t').textContent = fmt(s.t);
    $('#ro-d').textContent = fmt(s.distance);
    $('#ro-v').textContent = fmt(s.speed);
    $('#ro-p').textContent = fmt(s.power);
    $('#ro-e').textContent = fmt(s.energy);
  }
  $('#ro-n').textContent = String(cur.frames);
  $('#ro-lag').textContent = cur.dropped ? `(${cur.dropped} dropped)` : '';
  const note = cur.replayed ? 'stored replay' : '';
  drawingOf(cur.robot).draw(canvas, cur, s, note);
}

function showResult(status, r) {
  const box = $('#live-result');
  const rows = [['Status', status, '', 'status'], ...RESULT_ROWS.map(([key, label, unit], i) => [label, r?.[key], unit, RESULT_IDS[i]])];
  $('#result-grid').replaceChildren(...rows.map(([k, v, unit, key]) => h('div', {},
    h('dt', {}, k), h('dd', { 'data-testid': `result-${key}` }, typeof v === 'number' ? fmt(v, 5) : (v ?? '—'), unit && unit !== '–' && typeof v === 'number' ? ` ${unit}` : ''))));
  if (r?.message) $('#result-grid').append(h('div', { class: 'wide' }, h('dt', {}, 'Message'), h('dd', {}, r.message)));
  box.hidden = false;
}

function onMessage(cur0, ev) {
  if (cur !== cur0) return;
  let m;
  try { m = JSON.parse(ev.data); } catch { return; }
  switch (m.type) {
    case 'hello':
      if (m.links) cur.nLinks = m.links;
      if (m.link_length_m) cur.linkLength = m.link_length_m;
      cur.rate = m.realtime_factor;
      if (typeof m.realtime_factor === 'number') $('#live-rate').value = String(m.realtime_factor);
      if (m.status === 'paused') setStatus('paused');
      syncButtons();
      break;
    case 'state': onState(m); break;
    case 'event': onEvent(m); break;
    case 'lag': cur.dropped += m.dropped || 0; requestDraw(); break;
    case 'summary':
      // Server race (RunManager::launch marks the run running before it registers its session): a
      // stream opened in that window gets the finished-run replay with a non-final status. Not the
      // end: the socket closes and we reconnect.
      if (!TERMINAL.has(m.status)) break;
      cur.ended = true;
      setStatus(m.status);
      showResult(m.status, m.result);
      requestDraw();
      break;
    case 'error': message(m.detail || m.problem?.detail || 'stream error', true); break;
    default: break;
  }
}

function connect() {
  const c = cur;
  if (!c || c.ended) return;
  const q = new URLSearchParams({ rate_hz: String(STREAM_RATE_HZ), since: String(c.lastSeq ?? -1) });
  const ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/api/v1/runs/${encodeURIComponent(c.id)}/stream?${q}`);
  c.ws = ws;
  setConn('connecting', c.attempts ? `reconnecting (since seq ${c.lastSeq ?? -1})…` : 'connecting…');
  ws.onopen = () => {
    if (cur !== c || c.ws !== ws) return;
    c.attempts = 0;
    c.connects++;
    setConn('open', c.connects > 1 ? `connected (reconnected ×${c.connects - 1})` : 'connected');
  };
  ws.onmessage = (ev) => { if (c.ws === ws) onMessage(c, ev); };
  ws.onclose = () => {
    if (cur !== c || c.ws !== ws) return;
    c.ws = null;
    if (c.ended) { setConn('closed', 'closed — run ended'); return; }
    c.attempts++;
    const delay = Math.min(5000, 250 * 2 ** Math.min(c.attempts, 5));
    setConn('retry', `disconnected — reconnecting in ${(delay / 1000).toFixed(1)} s`);
    c.retryTimer = setTimeout(connect, delay);
  };
}

function closeCurrent() {
  if (!cur) return;
  const c = cur;
  cur = null;
  hideSliders();
  clearTimeout(c.retryTimer);
  c.abort.abort();
  if (c.ws) { c.ws.onclose = null; c.ws.close(1000); }
}

function resetUi() {
  for (const p of Object.values(plots)) p.reset();
  $('#event-log').replaceChildren();
  $('#live-result').hidden = true;
  for (const id of ['#ro-t', '#ro-d', '#ro-v', '#ro-p', '#ro-e']) $(id).textContent = '—';
  $('#ro-n').textContent = '0';
  message('');
}

async function listRunning() {
  const box = $('#live-running');
  try {
    const page = await api('/api/v1/runs?status=running&limit=10');
    box.replaceChildren(...(page.items.length ? ['Running now: ', ...page.items.map((r, i) => [i ? ', ' : '', h('a', { href: `#/live/${r.id}` }, `${r.robot} ${r.id}`)])] : []));
  } catch { box.replaceChildren(); }
}

/** Shows run `id` (or the empty state without one). */
export async function openLive(id) {
  if (cur && cur.id === id) return;
  closeCurrent();
  $('#live-empty').hidden = !!id;
  $('#live-body').hidden = !id;
  $('#live-id').textContent = id || '—';
  if (!id) { setConn('idle', 'not connected'); setStatus('—'); listRunning(); return; }
  resetUi();
  const c = {
    id, robot: null, ws: null, lastSeq: null, frames: 0, dropped: 0, events: new Set(), ended: false, attempts: 0, connects: 0,
    trail: [], latest: null, nLinks: 10, linkLength: 0.28, status: '…', abort: new AbortController(), replayed: false,
  };
  cur = c;
  setStatus('…');
  setConn('connecting', 'loading run…');
  try {
    let run = await getRun(id);
    if (cur !== c) return;
    c.robot = run.robot;
    drawingOf(c.robot).setup(c, run.normalized_request);
    showSliders(run);
    setStatus(run.status);
    requestDraw();
    if (run.status === 'queued') {
      setConn('connecting', 'waiting for the run to start…');
      run = await waitRun(id, (r) => r.status !== 'queued', { signal: c.abort.signal });
      if (cur !== c) return;
      setStatus(run.status);
    }
    if (TERMINAL.has(run.status)) message('The run has ended: replaying its stored samples.');
    connect();
  } catch (err) {
    if (cur !== c || err.name === 'AbortError') return;
    setConn('closed', 'error');
    message(err instanceof ApiError && err.status === 404 ? `No run with id ${id}` : `Could not load the run: ${err.message}`, true);
  }
}

export function closeLive() { closeCurrent(); }

async function doControl(action) {
  if (!cur) return;
  const c = cur;
  try {
    await control(c.id, action);
    message(`${action} sent`);
  } catch (err) {
    if (cur === c) message(`${action} failed: ${err.message}`, true);
  }
}

async function sendInputs(body, what) {
  if (!cur || cur.ended) return;
  const c = cur;
  try {
    await changeInputs(c.id, body);
    message(`${what} sent`);
  } catch (err) {
    if (cur !== c) return;
    const detail = err instanceof ApiError && err.errors.length ? err.errors.map((e) => `${e.field}: ${e.limit}`).join('; ') : err.message;
    message(`${what} refused: ${detail}`, true);
  }
}

export function initLive() {
  plots = {
    power: new LivePlot($('#plot-power'), 'P', 'W'),
    energy: new LivePlot($('#plot-energy'), 'E', 'J'),
    speed: new LivePlot($('#plot-speed'), 'v', 'm/s'),
    distance: new LivePlot($('#plot-distance'), 'd', 'm'),
  };
  $('#btn-pause').addEventListener('click', () => doControl('pause'));
  $('#btn-resume').addEventListener('click', () => doControl('resume'));
  $('#btn-stop').addEventListener('click', () => doControl('stop'));
  $('#rate-form').addEventListener('submit', async (ev) => {
    ev.preventDefault();
    if (!cur || cur.ended) return;
    const c = cur, x = Number($('#live-rate').value);
    try {
      await control(c.id, 'rate', { realtime_factor: x });
      message(`speed ×${fmt(x)} sent`);
    } catch (err) {
      if (cur !== c) return;
      const detail = err instanceof ApiError && err.errors.length ? err.errors.map((e) => `${e.field}: ${e.limit}`).join('; ') : err.message;
      message(`speed refused: ${detail}`, true);
    }
  });
  initSliders($('#live-sliders'), sendInputs);
  new ResizeObserver(() => requestDraw()).observe($('#live-canvas'));
  syncButtons();
  // For the end-to-end tests: drop the socket as a network fault would.
  window.__eelab = { ...(window.__eelab || {}), dropStream: () => cur?.ws?.close(4000, 'test') };
}
