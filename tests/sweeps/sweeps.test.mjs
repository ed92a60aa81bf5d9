// /api/v1/sweeps against the real server: create, progress, cancel, and a 50-run sweep that
// reports exactly 50 results (counted independently through GET /api/v1/runs?sweep_id=).
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { directClient, SpecValidator } from '../integration/lib/contract.mjs';
import { csvObjects } from '../integration/lib/csv.mjs';
import { closeAgents } from '../integration/lib/http.mjs';
import { waitFor } from '../integration/lib/util.mjs';
import { EELAB_BIN, integrityCheck, makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

let server, dir, api; // api: every answer checked against api/openapi.yaml
before(async () => {
  dir = makeTemp('eelab-sweeps-');
  server = await startServer({ db: path.join(dir, 'runs.db'), workers: 2 });
  api = directClient(server.base, await SpecValidator.load());
});
after(async () => {
  closeAgents();
  if (server) await server.stop();
  integrityCheck(path.join(dir, 'runs.db'));
  rmTemp(dir);
});

const json = (body) => ({ method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
const settled = (s) => s.status !== 'queued' && s.status !== 'running';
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
      return settled(s);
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

    // The results put each run on its grid point: 50 rows in grid order (alpha slowest), each
    // with the gait values that the run's own summary (GET /api/v1/runs) records.
    const res = (await api.get(`/api/v1/sweeps/${created.id}/results`)).json;
    assert.deepEqual(res.axes, [{ path: 'gait.alpha_deg', values: [20, 30, 40, 50, 60] },
      { path: 'gait.omega_deg_s', values: [60, 70, 80, 90, 100, 110, 120, 130, 140, 150] }]);
    assert.equal(res.rows.length, 50);
    const byId = new Map(runs.items.map((x) => [x.id, x]));
    res.rows.forEach((row, i) => {
      assert.equal(row.index, i);
      assert.deepEqual(row.point, { 'gait.alpha_deg': 20 + 10 * Math.floor(i / 10), 'gait.omega_deg_s': 60 + 10 * (i % 10) });
      const run = byId.get(row.run_id);
      assert.equal(run.alpha_deg, row.point['gait.alpha_deg']);
      assert.equal(run.omega_deg_s, row.point['gait.omega_deg_s']);
      assert.equal(row.energy_j, run.energy_j);
      assert.equal(row.cot, run.cot);
    });
    assert.equal(new Set(res.rows.map((r) => r.run_id)).size, 50);
    // The CSV form: the same rows, the same numbers.
    const csv = await api.get(`/api/v1/sweeps/${created.id}/results`, { headers: { Accept: 'text/csv' } });
    assert.equal(csv.headers['content-type'], 'text/csv; charset=utf-8');
    const table = csvObjects(csv.text).objects;
    assert.equal(table.length, 50);
    table.forEach((row, i) => {
      assert.equal(Number(row.index), res.rows[i].index);
      assert.equal(Number(row['gait.alpha_deg']), res.rows[i].point['gait.alpha_deg']);
      assert.equal(row.run_id, res.rows[i].run_id);
      assert.equal(Number(row.energy_j), res.rows[i].energy_j);
      assert.equal(Number(row.cot), res.rows[i].cot);
    });
    const badFormat = await api.get(`/api/v1/sweeps/${created.id}/results?format=xml`);
    assert.equal(badFormat.status, 422);
    assert.equal(badFormat.json.errors[0].field, 'format');
    const report = await api.get(`/api/v1/sweeps/${created.id}/report`);
    assert.equal(report.status, 404); // only paper studies have a report
    assert.equal(report.headers['content-type'], 'application/problem+json');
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
    const s = await waitSweep(created.id, settled);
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

  test('the paper study as a server sweep gives the report of `eelab paper --quick`', async () => {
    const r = await api.post('/api/v1/paper', { quick: true });
    assert.equal(r.status, 201);
    const created = r.json;
    assert.deepEqual(created.spec, { study: 'paper', quick: true });
    assert.equal(created.total, 83);
    assert.equal(created.report, `/api/v1/sweeps/${created.id}/report`);
    const early = await api.get(created.report);
    if (early.status !== 200) assert.equal(early.status, 409); // still running
    const done = await waitSweep(created.id, settled, 120000);
    assert.equal(done.status, 'completed');
    assert.equal(done.done, 83);
    const report = (await api.get(created.report)).json;

    // The same studies from the CLI, an independent path (no server, no database).
    const out = path.join(dir, 'paper-cli');
    execFileSync(EELAB_BIN, ['paper', '--quick', '--quiet', '--out', out]);
    const cli = JSON.parse(readFileSync(path.join(out, 'report.json'), 'utf8'));
    // Runs are deterministic whatever the threads (docs/sweeps.md), so every number is equal.
    for (const key of ['quick', 'runs', 'statuses', 'rov', 'tables', 'table_agreement', 'claims', 'solver', 'grids_origin'])
      assert.deepEqual(report[key], cli[key], key);
    const order = (x) => `${x.pattern}/${x.links}/${x.subfigure}/${x.alpha_deg}/${x.omega_deg_s}/${x.delta_deg}`;
    const sorted = (a) => [...a].sort((p, q) => order(p).localeCompare(order(q)));
    assert.deepEqual(sorted(report.snake_runs), sorted(cli.snake_runs));
    assert.equal(report.tables.length, 18);
    assert.equal(report.claims.length, 8);
    assert.match(report.markdown, /^# eelab paper/);

    // Every run is stored under the sweep, and the results put them back on the plan.
    const runs = await (await fetch(`${server.base}/api/v1/runs?sweep_id=${created.id}&limit=1`)).json();
    assert.equal(runs.total, 83);
    const res = (await api.get(`/api/v1/sweeps/${created.id}/results`)).json;
    assert.equal(res.rows.length, 83);
    const rovRow = res.rows.find((x) => x.point['thrust.tau[0]'] === 2000);
    assert.equal(rovRow.energy_j, cli.rov.paper_grid.find((x) => x.tau_x_n === 2000).energy_j);
  });

  test('bad paper requests are problem documents; a cancelled study has no report', async () => {
    let r = await api.post('/api/v1/paper', { quick: 'yes' });
    assert.equal(r.status, 422);
    assert.equal(r.headers['content-type'], 'application/problem+json');
    assert.deepEqual(r.json.errors, [{ field: 'quick', value: 'yes', limit: 'true or false' }]);
    r = await api.post('/api/v1/paper', { quick: true, fast: 1 });
    assert.equal(r.status, 422);
    assert.equal(r.json.errors[0].field, 'fast');
    r = await api.post('/api/v1/paper', undefined, { body: '{}', headers: { 'content-type': 'text/plain' } });
    assert.equal(r.status, 415);
    assert.equal((await api.get('/api/v1/sweeps/nope/report')).status, 404);
    assert.equal((await api.get('/api/v1/sweeps/nope/results')).status, 404);

    // No body and no media type is what a cross-site no-cors POST sends: refused, nothing starts.
    r = await api.call('POST', '/api/v1/paper');
    assert.equal(r.status, 415);
    // An empty application/json body: the full studies.
    const full = (await api.call('POST', '/api/v1/paper', { headers: { 'content-type': 'application/json' } })).json;
    assert.deepEqual(full.spec, { study: 'paper', quick: false });
    assert.equal(full.total, 479);
    assert.equal((await fetch(`${server.base}/api/v1/sweeps/${full.id}`, { method: 'DELETE' })).status, 200);
    const s = await waitSweep(full.id, settled);
    assert.equal(s.status, 'cancelled');
    const rep = await api.get(`/api/v1/sweeps/${full.id}/report`);
    assert.equal(rep.status, 404);
    assert.match(rep.json.detail, /cancelled/);
  });

  test('sweeps run one at a time in the order they came; a queued sweep can be cancelled', async () => {
    const body = (omegas, links = 4, distance = 1) => ({ base: { snake: { links }, stop: { distance_m: distance }, solver: { rtol: 1e-6 } },
      axes: [{ path: 'gait.omega_deg_s', values: omegas }] });
    // The first: 40 runs of a 20-link snake over 4 m (~80 ms each, measured with eelab sweep):
    // over a second of work, so that it is still running when the others come a few ms later.
    const first = (await api.post('/api/v1/sweeps', body(Array.from({ length: 40 }, (_, i) => 60 + 2 * i), 20, 4))).json;
    const second = (await api.post('/api/v1/sweeps', body([60, 70]))).json;
    const third = (await api.post('/api/v1/sweeps', body([80, 90]))).json;
    // --max-sweeps 1 (the default): while the first runs, the others wait.
    assert.equal(second.status, 'queued');
    assert.equal(third.status, 'queued');
    const c = await api.call('DELETE', `/api/v1/sweeps/${second.id}`);
    assert.equal(c.status, 200);
    const s2 = await waitSweep(second.id, settled);
    assert.equal(s2.status, 'cancelled');
    assert.equal(s2.done, 0);
    const s1 = await waitSweep(first.id, settled);
    const s3 = await waitSweep(third.id, settled);
    assert.equal(s1.status, 'completed');
    assert.equal(s3.status, 'completed');
    assert.equal(s3.done, 2);
    // FIFO: the third sweep's runs were all created after the first sweep's last run.
    const runsOf = async (id) => (await api.get(`/api/v1/runs?sweep_id=${id}&limit=500`)).json.items;
    const lastOfFirst = (await runsOf(first.id)).map((r) => r.created_at).sort().at(-1);
    const firstOfThird = (await runsOf(third.id)).map((r) => r.created_at).sort()[0];
    assert.ok(firstOfThird >= lastOfFirst, `${firstOfThird} >= ${lastOfFirst}`);
    assert.equal((await runsOf(second.id)).length, 0);
  });

  test('a sweep cut off by a server stop is resumed after the restart: every point once, none run twice', { timeout: 180000 }, async () => {
    const db = path.join(dir, 'resume.db');
    let srv = await startServer({ db, workers: 2 });
    let c = directClient(srv.base, api.validator ?? (await SpecValidator.load()));
    // 60 runs of a 20-link snake over 4 m at rtol 1e-8 (~80 ms each with eelab sweep): over two
    // seconds of work on two threads, so the stop lands mid-sweep.
    const created = (await c.post('/api/v1/sweeps', {
      base: { snake: { links: 20 }, stop: { distance_m: 4 }, output: { rate_hz: 0 } },
      axes: [{ path: 'gait.omega_deg_s', range: { from: 60, to: 178, step: 2 } }],
    })).json;
    assert.equal(created.total, 60);
    const t0 = Date.now();
    for (;;) { // until a few runs are stored
      const s = (await c.get(`/api/v1/sweeps/${created.id}`)).json;
      if (s.done >= 3 || Date.now() - t0 > 60000) break;
      await sleep(20);
    }
    const stopped = await srv.stop();
    assert.equal(stopped.code, 0);
    closeAgents();
    srv = await startServer({ db, workers: 2 });
    c = directClient(srv.base, await SpecValidator.load());
    try {
      const before = (await c.get(`/api/v1/sweeps/${created.id}`)).json;
      assert.equal(before.status, 'cancelled');
      assert.ok(before.done > 0 && before.done < 60, `done ${before.done}`);
      assert.match(before.message, /server stopped/);
      const kept = (await c.get(`/api/v1/sweeps/${created.id}/results`)).json.rows;
      const r = await c.post(`/api/v1/sweeps/${created.id}/resume`);
      assert.equal(r.status, 200, r.text);
      const t1 = Date.now();
      let s;
      for (;;) {
        s = (await c.get(`/api/v1/sweeps/${created.id}`)).json;
        if (settled(s) || Date.now() - t1 > 120000) break;
        await sleep(50);
      }
      assert.equal(s.status, 'completed');
      assert.equal(s.done, 60);
      assert.equal(s.message, '');
      const res = (await c.get(`/api/v1/sweeps/${created.id}/results`)).json;
      assert.deepEqual(res.rows.map((x) => x.index), [...Array(60).keys()]);
      // The runs from before the stop are kept as they were, and no point was run twice.
      for (const k of kept) assert.equal(res.rows[k.index].run_id, k.run_id);
      const runs = (await c.get(`/api/v1/runs?sweep_id=${created.id}&limit=500`)).json;
      assert.equal(runs.total, 60);
      assert.equal(new Set(runs.items.map((x) => x.omega_deg_s)).size, 60);
      // Nothing left: 409; a running or unknown sweep cannot be resumed either.
      const again = await c.post(`/api/v1/sweeps/${created.id}/resume`);
      assert.equal(again.status, 409);
      assert.match(again.json.detail, /every point/);
      assert.equal((await c.post('/api/v1/sweeps/nope/resume')).status, 404);

      // A purged run's point runs again; the counts come from what is stored, never above total.
      const gone = res.rows[17].run_id;
      assert.equal((await c.call('DELETE', `/api/v1/runs/${gone}?purge=true`)).status, 204);
      assert.equal((await c.post(`/api/v1/sweeps/${created.id}/resume`)).status, 200);
      const s4 = await waitFor(async () => {
        const x = (await c.get(`/api/v1/sweeps/${created.id}`)).json;
        return settled(x) ? x : null;
      });
      assert.equal(s4.status, 'completed');
      assert.equal(s4.done, 60);
      assert.equal(s4.progress, 1);
      const res2 = (await c.get(`/api/v1/sweeps/${created.id}/results`)).json;
      assert.equal(res2.rows.length, 60);
      assert.notEqual(res2.rows[17].run_id, gone);
      assert.equal(res2.rows[16].run_id, res.rows[16].run_id);

      // Two points with one request take a run each: purging one of them reruns exactly one.
      const dup = (await c.post('/api/v1/sweeps', {
        base: { snake: { links: 3 }, stop: { distance_m: 0.05 }, solver: { rtol: 1e-4, atol: 1e-4 }, output: { rate_hz: 0 } },
        axes: [{ path: 'gait.alpha_deg', values: [20, 20, 30] }],
      })).json;
      await waitFor(async () => settled((await c.get(`/api/v1/sweeps/${dup.id}`)).json));
      const dupRows = (await c.get(`/api/v1/sweeps/${dup.id}/results`)).json.rows;
      assert.equal(dupRows.length, 3);
      assert.equal((await c.call('DELETE', `/api/v1/runs/${dupRows[1].run_id}?purge=true`)).status, 204);
      assert.equal((await c.post(`/api/v1/sweeps/${dup.id}/resume`)).status, 200);
      const d2 = await waitFor(async () => {
        const x = (await c.get(`/api/v1/sweeps/${dup.id}`)).json;
        return settled(x) ? x : null;
      });
      assert.equal(d2.done, 3);
      assert.equal((await c.get(`/api/v1/runs?sweep_id=${dup.id}&limit=10`)).json.total, 3);
      const paper = (await c.post('/api/v1/paper', { quick: true })).json;
      assert.equal((await c.post(`/api/v1/sweeps/${paper.id}/resume`)).status, 409);
      await c.call('DELETE', `/api/v1/sweeps/${paper.id}`, { unchecked: true });
    } finally {
      closeAgents();
      await srv.stop();
      integrityCheck(db);
    }
  });
});
