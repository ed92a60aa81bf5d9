// The dashboard's entry point: hash routes #/new, #/live/ID, #/runs, #/compare/ID,ID, #/versus,
// #/sweeps[/ID], #/optimize[/ID], #/paper[/ID].
import { api } from './api.js';
import { initNewRun } from './newrun.js';
import { initLive, openLive, closeLive } from './live.js';
import { initRuns, load as loadRuns, leaveRuns } from './runs.js';
import { openCompare, leaveCompare } from './compare.js';
import { initVersus } from './versus.js';
import { initSweeps, openSweeps, leaveSweeps } from './sweeps.js';
import { initPaper, openPaper, leavePaper } from './paper.js';
import { initOptimize, openOptimize, leaveOptimize } from './optimize.js';
import { $, $$ } from './util.js';

let current = null;

function route() {
  const [view = 'new', arg = ''] = location.hash.replace(/^#\/?/, '').split('/');
  const name = ['new', 'live', 'runs', 'compare', 'versus', 'sweeps', 'optimize', 'paper'].includes(view) ? view : 'new';
  for (const s of $$('main > .view')) s.hidden = s.dataset.view !== name;
  for (const a of $$('.tabs a')) {
    const on = a.dataset.view === name || (name === 'compare' && a.dataset.view === 'runs');
    if (on) a.setAttribute('aria-current', 'page'); else a.removeAttribute('aria-current');
  }
  if (current === 'live' && name !== 'live') closeLive();
  if (current === 'runs' && name !== 'runs') leaveRuns();
  if (current === 'compare' && name !== 'compare') leaveCompare();
  if (current === 'sweeps' && name !== 'sweeps') leaveSweeps();
  if (current === 'paper' && name !== 'paper') leavePaper();
  if (current === 'optimize' && name !== 'optimize') leaveOptimize();
  if (name === 'live') {
    openLive(decodeURIComponent(arg));
    if (arg) $('.tabs a[data-view="live"]').href = `#/live/${arg}`; // the tab returns to the last run shown
  }
  if (name === 'runs') loadRuns();
  if (name === 'sweeps') openSweeps(decodeURIComponent(arg));
  if (name === 'paper') openPaper(decodeURIComponent(arg));
  if (name === 'optimize') openOptimize(decodeURIComponent(arg));
  if (name === 'compare') openCompare(arg.split(',').filter(Boolean).map(decodeURIComponent));
  if (current !== name) document.title = `eelab — ${$(`.tabs a[data-view="${name === 'compare' ? 'runs' : name}"]`).textContent}`;
  current = name;
}

async function serverInfo() {
  try {
    const v = await api('/api/v1/version');
    $('#server-info').textContent = `server ${v.release} (${v.commit})`;
  } catch {
    $('#server-info').textContent = 'server unreachable';
  }
}

initNewRun();
initLive();
initRuns();
initVersus();
initSweeps();
initPaper();
initOptimize();
window.addEventListener('hashchange', route);
route();
serverInfo();
