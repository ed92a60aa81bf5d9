// /api/v1/sweeps against the real server: create, progress, cancel, and a 50-run sweep that
// reports exactly 50 results (counted independently through GET /api/v1/runs?sweep_id=).
import assert from 'node:assert/strict';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

let server, dir;
before(async () => {
  dir = makeTemp('eelab-sweeps-');
  server = await startServer({ db: path.join(dir, 'runs.db'), workers: 2 });
});
after(async () => {
  if (server) await server.stop();
  rmTemp(dir);
});

const json = (body) => ({ method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
async function waitSweep(id, pred, ms = 60000) {
  const t0 = Date.now();
  for (;;) {
    const s = await (await fetch(`${server.base}/api/v1/sweeps/${id}`)).json();
    if (pred(s)) return s;
    if (Date.now() - t0 > ms) throw new Error(`sweep ${id}: ${JSON.stringify(s)}`);
    await sleep(50);
  }
}

describe('sweeps', () => {
  test('a sweep of 50 runs reports exactly 50 results', async () => {
    const r = await fetch(`${server.base}/api/v1/sweeps`, json({
      base: { snake: { links: 4 }, stop: { distance_m: 0.3 }, solver: { rtol: 1e-6 } },
      axes: [{ path: 'gait.alpha_deg', values: [20, 30, 40, 50, 60] }, { path: 'gait.omega_deg_s', range: { from: 60, to: 150, step: 10 } }],
    }));
    assert.equal(r.status, 201);
    assert.match(r.headers.get('location'), /^\/api\/v1\/sweeps\//);
    const created = await r.json();
    assert.equal(created.total, 50);
    const seen = new Set();
    const done = await waitSweep(created.id, (s) => {
      seen.add(s.done);
      return s.status !== 'running';
    });
    assert.equal(done.status, 'completed');
    assert.equal(done.done, 50);
    assert.equal(done.failed, 0);
    assert.equal(done.progress, 1);
    const runs = await (await fetch(`${server.base}/api/v1/runs?sweep_id=${created.id}&limit=500`)).json();
    assert.equal(runs.total, 50);
    assert.equal(runs.items.length, 50);
    // Every grid point once: the 50 (alpha, omega) pairs are distinct.
    assert.equal(new Set(runs.items.map((x) => `${x.alpha_deg}/${x.omega_deg_s}`)).size, 50);
    assert.ok(runs.items.every((x) => x.status === 'completed' && x.sweep_id === created.id));
  });

  test('cancel stops a running sweep and keeps its finished runs', async () => {
    const r = await fetch(`${server.base}/api/v1/sweeps`, json({
      // 161 runs of a 20-link snake: several seconds of work, so the cancel lands mid-sweep.
      base: { snake: { links: 20 }, stop: { distance_m: 4 } },
      axes: [{ path: 'gait.omega_deg_s', range: { from: 20, to: 60, step: 0.25 } }],
    }));
    const created = await r.json();
    assert.equal(created.total, 161);
    await sleep(300);
    const c = await fetch(`${server.base}/api/v1/sweeps/${created.id}`, { method: 'DELETE' });
    assert.equal(c.status, 200);
    const s = await waitSweep(created.id, (x) => x.status !== 'running');
    assert.equal(s.status, 'cancelled');
    assert.ok(s.done < s.total);
    const runs = await (await fetch(`${server.base}/api/v1/runs?sweep_id=${created.id}&limit=500`)).json();
    assert.equal(runs.total, s.done);
    assert.equal((await fetch(`${server.base}/api/v1/sweeps/${created.id}`, { method: 'DELETE' })).status, 409);
  });

  test('invalid sweeps are problem documents', async () => {
    let r = await fetch(`${server.base}/api/v1/sweeps`, json({ base: {}, axes: [{ path: 'gait.alpha_deg', values: [500] }] }));
    assert.equal(r.status, 422);
    assert.equal(r.headers.get('content-type'), 'application/problem+json');
    assert.equal((await r.json()).errors[0].field, 'gait.alpha_deg');
    r = await fetch(`${server.base}/api/v1/sweeps`, json({ base: {}, axes: [{ path: 'gait.alpha_deg', range: { from: 10, to: 0, step: 1 } }] }));
    assert.equal(r.status >= 400 && r.status < 500, true);
    r = await fetch(`${server.base}/api/v1/sweeps`, { method: 'POST', headers: { 'content-type': 'text/plain' }, body: '{}' });
    assert.equal(r.status, 415);
    assert.equal((await fetch(`${server.base}/api/v1/sweeps/nope`)).status, 404);
  });
});
