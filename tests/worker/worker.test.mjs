// `eelab worker` and `eelab serve --workers 0` (cli/worker_command.cpp, db/job_queue.hpp) against
// a real PostgreSQL (scripts/test-postgres.sh sets EELAB_TEST_PG_URL; without it the PostgreSQL
// tests are skipped, saying so) and real processes: runs posted to a front end are run by two
// workers, each result equal to `eelab simulate` of the same request to the last bit; a worker
// killed with SIGKILL mid-run has its run re-run once by another; a DELETE cancels a worker's run.
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { EELAB_BIN, ON_POSTGRES, makeTemp, rmTemp, simulateCli, sleep, startServer } from '../integration/lib/procs.mjs';

// Long enough to be running when the DELETE or the SIGKILL comes: 20 s of a 200-link snake at
// 1e-10 take about 1.7 s with the default radau (3 s took 0.38 s; with bdf, the default before,
// 1.04 s); the distance is out of reach, so the time limit ends it.
const SLOW = {
  snake: { links: 200 }, solver: { rtol: 1e-10, atol: 1e-10 }, stop: { distance_m: 100, max_time_s: 20 }, output: { rate_hz: 0 },
};
let dir;
before(() => { dir = makeTemp('eelab-worker-'); });
after(() => rmTemp(dir));

const post = (server, body) => fetch(`${server.base}/api/v1/runs`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
const getRun = async (server, id) => (await fetch(`${server.base}/api/v1/runs/${id}`)).json();

// A worker process; resolves `exited` with its code and stderr.
function startWorker(url, args = []) {
  const child = spawn(EELAB_BIN, ['worker', '--db', url, '--poll-ms', '50', ...args], { stdio: ['ignore', 'ignore', 'pipe'] });
  let stderr = '';
  child.stderr.setEncoding('utf8');
  child.stderr.on('data', (c) => (stderr += c));
  const exited = new Promise((resolve) => child.once('exit', (code, signal) => resolve({ code, signal, stderr })));
  return { child, exited, stderr: () => stderr };
}
async function waitFor(what, ok, ms = 120000) {
  const t0 = Date.now();
  for (;;) {
    const v = await ok();
    if (v) return v;
    if (Date.now() - t0 > ms) throw new Error(`timed out waiting for ${what}`);
    await sleep(100);
  }
}

test('--workers 0 needs a PostgreSQL store: with a SQLite file it is an error at start', () => {
  const r = spawnSync(EELAB_BIN, ['serve', '--port', '0', '--workers', '0', '--db', path.join(dir, 'x.db')], { encoding: 'utf8', timeout: 20000 });
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, /--workers 0.*PostgreSQL/);
  const w = spawnSync(EELAB_BIN, ['worker', '--db', path.join(dir, 'x.db')], { encoding: 'utf8', timeout: 20000 });
  assert.equal(w.status, 1, w.stderr);
  assert.match(w.stderr, /PostgreSQL/);
});

describe('a front end and its workers on PostgreSQL', { skip: ON_POSTGRES ? false : 'needs EELAB_TEST_PG_URL (scripts/test-postgres.sh)' }, () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 'front.db'), workers: 0 }); });
  after(async () => server && server.stop());

  test('two workers run every queued run; each result equals eelab simulate bit for bit', async () => {
    const requests = [10, 20, 30, 40, 50, 60].map((a, i) => (i % 3 === 2
      ? { robot: 'rov', thrust: { tau: [1000 + 100 * i, 0, 0, 0, 0, 0] }, stop: { distance_m: 1 } }
      : { gait: { alpha_deg: a }, stop: { distance_m: 0.5 } }));
    const ids = [];
    for (const body of requests) {
      const r = await post(server, body);
      assert.equal(r.status, 201, await r.clone().text());
      const doc = await r.json();
      assert.equal(doc.status, 'queued');
      ids.push(doc.id);
    }
    await sleep(300);
    for (const id of ids) assert.equal((await getRun(server, id)).status, 'queued', 'a front end runs nothing itself');
    const workers = [startWorker(server.target, ['--jobs', '1', '--exit-when-idle', '2']), startWorker(server.target, ['--jobs', '1', '--exit-when-idle', '2'])];
    const ends = await Promise.all(workers.map((w) => w.exited));
    for (const e of ends) assert.equal(e.code, 0, e.stderr);
    const stored = ends.map((e) => (e.stderr.match(/ stored$/gm) || []).length);
    assert.equal(stored[0] + stored[1], ids.length, `stored by each worker: ${stored}`);
    for (let i = 0; i < ids.length; ++i) {
      const run = await getRun(server, ids[i]);
      assert.equal(run.status, 'completed');
      const cli = await simulateCli(requests[i]);
      assert.equal(cli.code, 0, cli.stderr);
      // Bit for bit: the same request, the same binary, the same numbers.
      for (const k of ['energy_j', 'distance_m', 'time_s', 'cot', 'mean_power_w'])
        assert.equal(run.result[k], cli.result[k], `${ids[i]} ${k}`);
    }
  });

  test('a worker killed mid-run: another re-queues the run and runs it once more', async () => {
    const run = await (await post(server, SLOW)).json();
    const a = startWorker(server.target, ['--jobs', '1']);
    await waitFor('the run to start on worker A', async () => (await getRun(server, run.id)).status === 'running');
    a.child.kill('SIGKILL');
    await a.exited;
    assert.equal((await getRun(server, run.id)).status, 'running', 'the killed worker\'s run is still marked running');
    const b = startWorker(server.target, ['--jobs', '1', '--exit-when-idle', '2']);
    const end = await b.exited;
    assert.equal(end.code, 0, end.stderr);
    assert.match(end.stderr, /1 run\(s\) of ended workers re-queued/);
    assert.match(end.stderr, new RegExp(`run ${run.id} \\(attempt 2\\) stored`));
    const done = await getRun(server, run.id);
    assert.equal(done.status, 'time_limit');
    assert.ok(done.result && done.result.time_s >= 3 - 1e-9, JSON.stringify(done.result));
  });

  test('a DELETE on the front end cancels the run a worker is running; the worker stops it', async () => {
    const run = await (await post(server, SLOW)).json();
    const w = startWorker(server.target, ['--jobs', '1', '--exit-when-idle', '1']);
    await waitFor('the run to start', async () => (await getRun(server, run.id)).status === 'running');
    const t0 = Date.now();
    const del = await fetch(`${server.base}/api/v1/runs/${run.id}`, { method: 'DELETE' });
    assert.equal(del.status, 200);
    assert.equal((await getRun(server, run.id)).status, 'cancelled');
    const end = await w.exited;
    assert.equal(end.code, 0, end.stderr);
    assert.match(end.stderr, /was cancelled on the front end/);
    assert.ok(Date.now() - t0 < 15000, `the worker took ${Date.now() - t0} ms to notice`);
    assert.equal((await getRun(server, run.id)).result, null);
  });

  test('a front end refuses paced sessions (409): they need a server with workers', async () => {
    const r = await post(server, { realtime_factor: 1 });
    assert.equal(r.status, 409);
    assert.match((await r.json()).detail, /--workers 0/);
  });
});
