// Hardening of threads and blocking (issue 11, items 10-13), against the real `eelab serve` on
// loopback. The slow work is real: an export of a seeded store, and a snake whose one slice
// (1 s of simulated time: 200 links at rtol 1e-12) takes tens of seconds of CPU.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import { after, before, describe, test } from 'node:test';
import path from 'node:path';

import { EELAB_BIN, makeTemp, rmTemp, skipOnPostgres, sleep, startServer } from '../integration/lib/procs.mjs';

const SLOW_SLICE = { snake: { links: 200 }, solver: { rtol: 1e-12, atol: 1e-12 }, stop: { max_time_s: 100 }, output: { rate_hz: 0 } };
let dir;
before(() => { dir = makeTemp('eelab-hard-th-'); });
after(() => rmTemp(dir));

const jsonPost = (body) => ({ method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
async function post(server, body) {
  const r = await fetch(`${server.base}/api/v1/runs`, jsonPost(body));
  assert.equal(r.status, 201, await r.clone().text());
  return r.json();
}
async function waitStatus(server, id, ok, ms = 60000) {
  const t0 = Date.now();
  for (;;) {
    const run = await (await fetch(`${server.base}/api/v1/runs/${id}`)).json();
    if (ok(run.status)) return run;
    if (Date.now() - t0 > ms) throw new Error(`run ${id} still ${run.status}`);
    await sleep(50);
  }
}
// How many of the process's threads are runnable (state R: on a core or waiting for one) now.
function runnableThreads(pid) {
  let n = 0;
  for (const tid of fs.readdirSync(`/proc/${pid}/task`)) {
    try {
      const f = fs.readFileSync(`/proc/${pid}/task/${tid}/stat`, 'utf8');
      if (f[f.lastIndexOf(')') + 2] === 'R') ++n;
    } catch { /* the thread ended */ }
  }
  return n;
}
// CPU seconds the process has used (utime + stime from /proc, clock ticks of 100 Hz).
function cpuSeconds(pid) {
  const f = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
  const fields = f.slice(f.lastIndexOf(')') + 2).split(' ');
  return (Number(fields[11]) + Number(fields[12])) / 100;
}

describe('no handler blocks an io thread (item 10)',
  skipOnPostgres('the 30 000 runs to export are seeded into a SQLite file by eelab_db_seed'), () => {
  let server;
  before(async () => {
    const db = path.join(dir, 'seeded.db');
    const seed = path.join(path.dirname(EELAB_BIN), 'eelab_db_seed');
    const r = spawnSync(seed, ['--runs', '30000', '--db', db, '--skip-layout', '--keep', '--repeat', '1'], { encoding: 'utf8', timeout: 300000 });
    assert.equal(r.status, 0, `eelab_db_seed failed: ${r.stderr}`);
    server = await startServer({ db, args: ['--io-threads', '2'] });
  });
  after(async () => server && server.stop());

  test('two slow exports in parallel: health still answers, before either export ends', async () => {
    // The machine's own scheduling delay, measured first on the idle server: on a loaded shared
    // machine every answer waits for a core, whoever blocks or not.
    const idle = [];
    for (let i = 0; i < 5; ++i) {
      const t0 = performance.now();
      assert.equal((await fetch(`${server.base}/api/v1/health`, { headers: { connection: 'close' } })).status, 200);
      idle.push(performance.now() - t0);
    }
    let exportsDone = 0;
    const exports = [0, 1].map(() =>
      fetch(`${server.base}/api/v1/runs/export?format=csv`).then(async (r) => {
        assert.equal(r.status, 200);
        await r.arrayBuffer();
        exportsDone++;
      }));
    await sleep(100); // both exports are on their way
    const latencies = [];
    for (let i = 0; i < 5; ++i) {
      const t0 = performance.now();
      const h = await fetch(`${server.base}/api/v1/health`, { headers: { connection: 'close' } });
      latencies.push(performance.now() - t0);
      assert.equal(h.status, 200);
      if (exportsDone) break;
    }
    const doneWhenHealthy = exportsDone;
    await Promise.all(exports);
    const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
    console.log(`# health latency idle (ms): ${idle.map((x) => x.toFixed(1)).join(' ')}; during two exports: ${latencies.map((x) => x.toFixed(1)).join(' ')}`);
    assert.equal(doneWhenHealthy, 0, 'health waited for an export');
    // The 50 ms on the median probe, plus twice the machine's own delay (about 2 ms on a
    // quiet machine, so the bound is then about 54 ms; a waiting io thread would add the export's
    // seconds). docs/reliability.md records the figures.
    const bound = 50 + 2 * median(idle);
    assert.ok(median(latencies) < bound, `health took ${latencies.map((x) => x.toFixed(1)).join(', ')} ms (bound ${bound.toFixed(1)})`);
  });

  test('an export is sent in pieces as it is made (item 6): JSON Lines of every run, chunked', async () => {
    const total = (await (await fetch(`${server.base}/api/v1/runs?limit=1`)).json()).total;
    const r = await fetch(`${server.base}/api/v1/runs/export?format=jsonl`);
    assert.equal(r.status, 200);
    assert.equal(r.headers.get('transfer-encoding'), 'chunked');
    assert.equal(r.headers.get('content-length'), null);
    const ids = new Set();
    let lines = 0;
    for (const line of (await r.text()).split('\n')) {
      if (!line) continue;
      ids.add(JSON.parse(line).id);
      ++lines;
    }
    assert.equal(lines, total);
    assert.equal(ids.size, total);
  });
});

describe('a stop does not wait for a whole slice (item 11)', () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 'slice.db'), workers: 1 }); });
  after(async () => server && server.stop());

  test('stop during a slice of tens of seconds answers 200 and the run is cancelled at once', async () => {
    const run = await post(server, SLOW_SLICE);
    await waitStatus(server, run.id, (s) => s === 'running');
    await sleep(500); // inside the first slice
    const t0 = Date.now();
    const r = await fetch(`${server.base}/api/v1/runs/${run.id}/control`, jsonPost({ action: 'stop' }));
    const ms = Date.now() - t0;
    assert.equal(r.status, 200, await r.clone().text());
    assert.equal((await r.json()).status, 'cancelled');
    assert.ok(ms < 9000, `stop took ${ms} ms`);
  });
});

describe('one CPU budget for runs and sweeps (item 12)', () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 'cpu.db'), workers: 1 }); });
  after(async () => server && server.stop());

  test('with --workers 1, a sweep and a run together use about one core', async () => {
    const run = await post(server, SLOW_SLICE);
    const sweep = await fetch(`${server.base}/api/v1/sweeps`, jsonPost({
      base: { ...SLOW_SLICE, stop: { max_time_s: 0.5 } },
      axes: [{ path: 'snake.kp', values: [200, 201, 202, 203] }],
    }));
    assert.equal(sweep.status, 201, await sweep.clone().text());
    const sw = await sweep.json();
    await waitStatus(server, run.id, (s) => s === 'running');
    await sleep(1000);
    const c0 = cpuSeconds(server.child.pid), t0 = performance.now();
    await sleep(4000);
    const cores = (cpuSeconds(server.child.pid) - c0) / ((performance.now() - t0) / 1000);
    console.log(`# cores used with --workers 1 (a run and a sweep): ${cores.toFixed(2)}`);
    assert.ok(cores < 1.35, `${cores.toFixed(2)} cores with --workers 1`);
    // Independent of the machine's load: a runnable thread waiting for a core still reads R, so
    // two simulations at once show as two R threads however busy the cores are.
    const counts = [];
    for (let i = 0; i < 120; ++i) {
      counts.push(runnableThreads(server.child.pid));
      await sleep(25);
    }
    const twoOrMore = counts.filter((n) => n >= 2).length / counts.length;
    console.log(`# runnable threads with --workers 1: max ${Math.max(...counts)}, >= 2 in ${(100 * twoOrMore).toFixed(0)} % of ${counts.length} samples`);
    assert.ok(twoOrMore < 0.1, `two or more threads runnable in ${(100 * twoOrMore).toFixed(0)} % of the samples`);
    await fetch(`${server.base}/api/v1/sweeps/${sw.id}`, { method: 'DELETE' });
    await fetch(`${server.base}/api/v1/runs/${run.id}/control`, jsonPost({ action: 'stop' }));
  });
});

describe('a second SIGTERM exits at once (item 13)', () => {
  test('the first drains (--finish-on-stop waits for the run), the second ends the process', async () => {
    const server = await startServer({ db: path.join(dir, 'sig.db'), workers: 1, args: ['--finish-on-stop'] });
    try {
      const run = await post(server, SLOW_SLICE);
      await waitStatus(server, run.id, (s) => s === 'running');
      server.child.kill('SIGTERM');
      await sleep(1000);
      assert.equal(server.child.exitCode, null, 'the first SIGTERM must drain, not exit');
      const t0 = Date.now();
      server.child.kill('SIGTERM');
      const exited = await Promise.race([
        new Promise((resolve) => server.child.once('exit', () => resolve(true))),
        sleep(5000).then(() => false),
      ]);
      assert.ok(exited, 'the second SIGTERM did not end the process within 5 s');
      assert.ok(Date.now() - t0 < 5000);
    } finally {
      await server.stop({ signal: 'SIGKILL' }).catch(() => {});
    }
  });
});

describe('boolean environment variables are parsed strictly (item 16)', () => {
  for (const [name, value] of [['EELAB_INSECURE', ''], ['EELAB_FINISH_ON_STOP', 'maybe'], ['EELAB_AUTH_READS', 'nope']]) {
    test(`${name}=${JSON.stringify(value)} is an error at start`, () => {
      const r = spawnSync(EELAB_BIN, ['serve', '--port', '0', '--db', path.join(dir, 'b.db')], {
        env: { ...process.env, [name]: value }, encoding: 'utf8', timeout: 5000,
      });
      assert.equal(r.status, 2, `exit ${r.status} ${r.signal ?? ''}: ${r.stderr}`);
      assert.match(r.stderr, new RegExp(`${name}.*1, true, yes, on, 0, false, no, off`));
    });
  }
});
