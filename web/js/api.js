// Thin client for eelab's REST API. Errors are problem+json documents (RFC 9457).

export class ApiError extends Error {
  constructor(status, problem) {
    super(problem?.detail || problem?.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem || {};
    this.errors = Array.isArray(problem?.errors) ? problem.errors : [];
  }
}

export async function api(path, { method = 'GET', body, signal, headers = {} } = {}) {
  const init = { method, signal, headers: { accept: 'application/json', ...headers } };
  if (body !== undefined) {
    init.headers['content-type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const res = await fetch(path, init);
  if (res.status === 204) return null;
  const ct = res.headers.get('content-type') || '';
  const data = ct.includes('json') ? await res.json() : await res.text();
  if (!res.ok) throw new ApiError(res.status, typeof data === 'object' ? data : { title: res.statusText, detail: String(data) });
  return data;
}

export const TERMINAL = new Set(['completed', 'time_limit', 'diverged', 'failed', 'cancelled']);

export const getRun = (id) => api(`/api/v1/runs/${encodeURIComponent(id)}`);
export const createRun = (req) => api('/api/v1/runs', { method: 'POST', body: req });
export const presets = () => api('/api/v1/presets');
export const robots = () => api('/api/v1/robots');
export const control = (id, action, extra = {}) => api(`/api/v1/runs/${encodeURIComponent(id)}/control`, { method: 'POST', body: { action, ...extra } });
export const changeInputs = (id, body) => api(`/api/v1/runs/${encodeURIComponent(id)}/inputs`, { method: 'PATCH', body });
export const patchRun = (id, body) => api(`/api/v1/runs/${encodeURIComponent(id)}`, { method: 'PATCH', body });
export const samples = (id, every = 1) => api(`/api/v1/runs/${encodeURIComponent(id)}/samples?every=${every}`);
export function deleteRun(id, purge) {
  return api(`/api/v1/runs/${encodeURIComponent(id)}${purge ? '?purge=true' : ''}`, { method: 'DELETE' });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Polls a run until pred(run) holds; returns the run. */
export async function waitRun(id, pred, { intervalMs = 200, timeoutMs = 600000, signal } = {}) {
  const t0 = Date.now();
  for (;;) {
    const run = await getRun(id);
    if (pred(run)) return run;
    if (signal?.aborted) throw new DOMException('aborted', 'AbortError');
    if (Date.now() - t0 > timeoutMs) throw new Error(`run ${id} still ${run.status} after ${timeoutMs / 1000} s`);
    await sleep(intervalMs);
  }
}

// Sweeps (docs/sweeps.md) and the paper's studies, which run as a sweep.
const sweepPath = (id) => `/api/v1/sweeps/${encodeURIComponent(id)}`;
export const createSweep = (spec) => api('/api/v1/sweeps', { method: 'POST', body: spec });
export const getSweep = (id) => api(sweepPath(id));
export const listSweeps = () => api('/api/v1/sweeps');
export const cancelSweep = (id) => api(sweepPath(id), { method: 'DELETE' });
export const sweepResults = (id) => api(`${sweepPath(id)}/results`);
export const startPaper = (quick) => api('/api/v1/paper', { method: 'POST', body: { quick } });
export const paperReport = (id) => api(`${sweepPath(id)}/report`);
/** A sweep that may still change: its progress is worth polling. */
export const SWEEP_ACTIVE = new Set(['queued', 'running']);

// Optimisations (docs/optimization.md).
const optPath = (id) => `/api/v1/optimizations/${encodeURIComponent(id)}`;
export const createOptimization = (problem) => api('/api/v1/optimizations', { method: 'POST', body: problem });
export const getOptimization = (id) => api(optPath(id));
export const cancelOptimization = (id) => api(optPath(id), { method: 'DELETE' });
