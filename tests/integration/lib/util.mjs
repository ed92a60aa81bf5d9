// Small helpers shared by the integration and contract tests.
import assert from 'node:assert/strict';

import { sleep } from './procs.mjs';

export const TERMINAL = new Set(['completed', 'time_limit', 'diverged', 'failed', 'cancelled']);

// Polls `fn` until it returns a truthy value; throws after timeoutMs.
export async function waitFor(fn, { timeoutMs = 30000, intervalMs = 50, what = 'condition' } = {}) {
  const deadline = Date.now() + timeoutMs;
  let last;
  for (;;) {
    last = await fn();
    if (last) return last;
    if (Date.now() > deadline) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await sleep(intervalMs);
  }
}

// Polls GET /api/v1/runs/{id} until the run's status satisfies `pred`; returns the run.
export async function waitRun(api, id, pred = (r) => TERMINAL.has(r.status), { timeoutMs = 60000, what } = {}) {
  return waitFor(
    async () => {
      const r = await api.get(`/api/v1/runs/${id}`);
      assert.equal(r.status, 200, `GET run ${id}: ${r.text.slice(0, 300)}`);
      return pred(r.json) ? r.json : null;
    },
    { timeoutMs, intervalMs: 40, what: what ?? `run ${id}` },
  );
}

// A reference comparator for the server's sort: `field` ascending (or descending with a leading
// "-"), ties by id in the same direction, nulls last in either direction.
export function referenceSort(sort, valueOf) {
  const desc = sort.startsWith('-');
  const dir = desc ? -1 : 1;
  return (a, b) => {
    const va = valueOf(a);
    const vb = valueOf(b);
    const na = va === null || va === undefined;
    const nb = vb === null || vb === undefined;
    if (na !== nb) return na ? 1 : -1;
    if (!na && va !== vb) return (va < vb ? -1 : 1) * dir;
    return (a.id < b.id ? -1 : a.id > b.id ? 1 : 0) * dir;
  };
}

export function randomTag(prefix) {
  return `${prefix}-${Math.random().toString(36).slice(2, 10)}`;
}
