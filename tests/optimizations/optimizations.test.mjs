// /api/v1/optimizations against the real server, every request through Prism's validating proxy
// (request and response checked against api/openapi.yaml): start, progress, the result, the
// evaluations stored as tagged runs (counted independently through GET /api/v1/runs?tag=), the
// best result against `eelab simulate` of the best request, 422 for bad problems, cancel, 404/409.
import assert from 'node:assert/strict';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { assertProblem, prismClient } from '../integration/lib/contract.mjs';
import { closeAgents } from '../integration/lib/http.mjs';
import { integrityCheck, makeTemp, rmTemp, simulateCli, sleep, startPrism, startServer } from '../integration/lib/procs.mjs';

let server, prism, dir, api;
before(async () => {
  dir = makeTemp('eelab-optimizations-');
  server = await startServer({ db: path.join(dir, 'runs.db'), workers: 2 });
  prism = await startPrism({ upstream: server.base });
  api = prismClient(prism.base);
});
after(async () => {
  closeAgents();
  await prism?.stop();
  if (server) await server.stop();
  integrityCheck(path.join(dir, 'runs.db'));
  rmTemp(dir);
});

// A 4-link snake over 0.5 m: each run takes milliseconds.
const SMALL = {
  base: { snake: { links: 4 }, stop: { distance_m: 0.5 }, output: { rate_hz: 0 } },
  vary: [{ path: 'gait.alpha_deg', min: 10, max: 60 }, { path: 'gait.omega_deg_s', min: 30, max: 210 }],
  objective: 'cot',
  constraints: [{ field: 'mean_speed_m_s', min: 0.15 }],
  max_evaluations: 40,
  seed: 2,
};

async function waitDone(id, ms = 60000) {
  const t0 = Date.now();
  for (;;) {
    const r = await api.get(`/api/v1/optimizations/${id}`);
    assert.equal(r.status, 200);
    if (r.json.status !== 'running') return r.json;
    if (Date.now() - t0 > ms) throw new Error(`optimization ${id} still running: ${JSON.stringify(r.json.progress)}`);
    await sleep(100);
  }
}

describe('optimizations', () => {
  test('a small optimization: result, tagged runs, and the best run reproduced by eelab simulate', async () => {
    const r = await api.post('/api/v1/optimizations', SMALL);
    assert.equal(r.status, 201, r.text);
    assert.equal(r.headers.location, `/api/v1/optimizations/${r.json.id}`);
    assert.equal(r.json.progress.max_evaluations, 40);
    const done = await waitDone(r.json.id);
    assert.equal(done.status, 'completed', JSON.stringify(done.message));
    const res = done.result;
    assert.ok(res.best, 'a feasible best point');
    assert.equal(res.best.meets_constraints, true);
    assert.ok(res.best.result.mean_speed_m_s >= 0.15);
    assert.equal(done.progress.evaluations, res.summary.evaluations);
    assert.ok(res.summary.evaluations <= 40);
    assert.equal(res.evaluations.length, res.summary.evaluations);
    assert.equal(res.history.length, res.summary.evaluations);
    // Every evaluation is a stored run with the optimization's tag (counted by the run store).
    const runs = await api.get(`/api/v1/runs?tag=${encodeURIComponent(done.runs_tag)}&limit=500`);
    assert.equal(runs.status, 200);
    assert.equal(runs.json.total, res.summary.evaluations);
    assert.deepEqual(new Set(runs.json.items.map((x) => x.request_hash)), new Set(res.evaluations.map((e) => e.request_hash)));
    // The best result is the run of the best request: `eelab simulate` gives the same COT.
    const sim = await simulateCli(res.best.request);
    assert.equal(sim.code, 0, sim.stderr);
    assert.equal(sim.result.cot, res.best.result.cot);
    // Finished: cancelling is a conflict.
    assertProblem(await api.delete(`/api/v1/optimizations/${r.json.id}`), 409);
  });

  test('bad problems are 422 naming every bad field; unknown ids are 404', async () => {
    // Valid for the schema, refused by the server: unknown path, min >= max, a bound outside
    // the field's limits, an objective needing a mission.
    const bad = {
      ...SMALL,
      vary: [{ path: 'gait.nope', min: 1, max: 2 }, { path: 'gait.omega_deg_s', min: 200, max: 100 },
        { path: 'gait.alpha_deg', min: 10, max: 500 }],
      objective: '-endurance.range_m',
    };
    const p = assertProblem(await api.post('/api/v1/optimizations', bad), 422);
    assert.deepEqual(p.errors.map((e) => e.field).sort(), ['objective', 'vary[0].path', 'vary[1].min', 'vary[2].max']);
    for (const e of p.errors) assert.ok(e.limit.length > 0 && 'value' in e);
    assertProblem(await api.get('/api/v1/optimizations/opt_none'), 404);
    assertProblem(await api.delete('/api/v1/optimizations/opt_none'), 404);
  });

  test('cancel stops a long optimization; its result holds the evaluations so far', async () => {
    const long = { ...SMALL, base: { ...SMALL.base, stop: { distance_m: 3 } }, max_evaluations: 10000 };
    const r = await api.post('/api/v1/optimizations', long);
    assert.equal(r.status, 201);
    const t0 = Date.now();
    while ((await api.get(`/api/v1/optimizations/${r.json.id}`)).json.progress.evaluations < 5) {
      assert.ok(Date.now() - t0 < 30000, 'no evaluations after 30 s');
      await sleep(50);
    }
    const c = await api.delete(`/api/v1/optimizations/${r.json.id}`);
    assert.equal(c.status, 200);
    const done = await waitDone(r.json.id);
    assert.equal(done.status, 'cancelled');
    assert.ok(done.result.summary.evaluations >= 5 && done.result.summary.evaluations < 10000);
    assert.equal(done.result.summary.cancelled, true);
  });
});
