// Store faults against the real `eelab serve` (issue 11, items 7 and 8): the write lock held by
// the sqlite3 CLI while runs end, a store on a full file system, a file system that turns
// read-only under the server, and a second server on the same database. In every case the
// server stays up, the run whose result cannot be written reads `failed` with the cause, and
// nothing acknowledged before changes. See docs/reliability.md ("Database faults").
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { after, describe, test } from 'node:test';

import { EELAB_BIN, LOOPBACK, makeTemp, rmTemp, skipOnPostgres, sleep, startServer } from '../integration/lib/procs.mjs';
import { api, finished, holdWriteLock, isRoot, mountExt4, mountTmpfs, sqlite, until, waitStatus } from './lib.mjs';

const QUICK = { stop: { max_time_s: 1 } };                        // ends in well under a second
const PACED = (s) => ({ realtime_factor: 1, stop: { max_time_s: s } }); // ends after s seconds of wall time
const temps = [];
after(() => temps.forEach(rmTemp));

async function post(base, body) {
  const r = await api(base, 'POST', '/api/v1/runs', body);
  assert.equal(r.status, 201, r.text);
  return r.json;
}
async function health(base) {
  return (await api(base, 'GET', '/api/v1/health')).status;
}
async function completedRun(base) {
  const run = await post(base, QUICK);
  const done = await waitStatus(base, run.id, finished);
  assert.ok(['completed', 'time_limit'].includes(done.status), JSON.stringify(done));
  return done;
}
function integrity(db) {
  return sqlite(db, 'PRAGMA integrity_check').map((r) => r[0]);
}

describe('store faults',
  skipOnPostgres('faults of the SQLite file: its file system full or read-only, its write lock held, the file damaged'), () => {
  test('the sqlite3 CLI holds BEGIN IMMEDIATE while a run ends: it reads failed, the server stays up, the failure is written when the lock goes', async (t) => {
    const dir = makeTemp('eelab-fault-busy-');
    temps.push(dir);
    const db = path.join(dir, 'runs.db');
    const server = await startServer({ db });
    try {
      const before = await completedRun(server.base);
      const run = await post(server.base, PACED(2));
      await waitStatus(server.base, run.id, (s) => s === 'running');
      // A sweep of many slow points, still running when the lock is taken.
      const sw = await api(server.base, 'POST', '/api/v1/sweeps', {
        base: { snake: { links: 20 }, stop: { distance_m: 4 } },
        axes: [{ path: 'gait.omega_deg_s', range: { from: 20, to: 60, step: 0.25 } }],
      });
      assert.equal(sw.status, 201, sw.text);
      const lock = await holdWriteLock(db);
      let lockedPost;
      try {
        // The run ends under the lock; its finish waits out the busy timeout (5 s) and fails.
        const failed = await waitStatus(server.base, run.id, finished, 30000);
        assert.equal(failed.status, 'failed', JSON.stringify(failed));
        t.diagnostic(`run: ${failed.message}`);
        assert.match(failed.message, /ended time_limit but its result could not be stored/);
        assert.match(failed.message, /write lock was held by another connection/);
        assert.equal(failed.result, null);
        assert.ok(failed.finished_at);
        assert.equal(await health(server.base), 200);
        assert.deepEqual(sqlite(db, `SELECT status FROM runs WHERE id = '${run.id}'`), [['running']]); // not in the file yet
        // A new run cannot be recorded meanwhile: 503 with the cause, never a 500 or a crash.
        lockedPost = await api(server.base, 'POST', '/api/v1/runs', QUICK);
        assert.equal(lockedPost.status, 503, lockedPost.text);
        assert.equal(lockedPost.json.title, 'Database busy');
        assert.ok(lockedPost.headers.get('retry-after'));
        // Reads go on under the lock.
        assert.deepEqual((await api(server.base, 'GET', `/api/v1/runs/${before.id}`)).json, before);
        // The sweep fails on the point it cannot store, and says so (its final status kept in memory too).
        const swDone = await until('the sweep to end', async () => {
          const r = await api(server.base, 'GET', `/api/v1/sweeps/${sw.json.id}`);
          return r.json && !['queued', 'running'].includes(r.json.status) ? r.json : null;
        }, 30000);
        assert.equal(swDone.status, 'failed', JSON.stringify(swDone));
        t.diagnostic(`sweep: ${swDone.message}`);
        assert.match(swDone.message, /a point could not be stored: the database's write lock was held/);
        assert.match(swDone.message, /resume runs the rest/);
      } finally {
        await lock.release();
      }
      // The failure reaches the file within a few retries; what GET says does not change.
      await until('the failure in the file', () => sqlite(db, `SELECT status FROM runs WHERE id = '${run.id}'`)[0]?.[0] === 'failed', 15000);
      await until('the sweep\'s status in the file', () => sqlite(db, `SELECT status FROM sweeps WHERE id = '${sw.json.id}'`)[0]?.[0] === 'failed', 15000);
      const [[msg, fin]] = sqlite(db, `SELECT message, finished_at FROM runs WHERE id = '${run.id}'`);
      const now = (await api(server.base, 'GET', `/api/v1/runs/${run.id}`)).json;
      assert.equal(msg, now.message);
      assert.equal(fin, now.finished_at);
      assert.deepEqual((await api(server.base, 'GET', `/api/v1/runs/${before.id}`)).json, before);
      await completedRun(server.base); // the store takes writes again
      const stop = await server.stop();
      assert.equal(stop.code, 0, server.stderr());
      assert.deepEqual(integrity(db), ['ok']);
    } finally {
      if (server.child.exitCode === null) await server.stop().catch(() => {});
    }
  });

  test('a store on a full file system (tmpfs, size=): the run with big samples reads failed, then the store goes on', { skip: !isRoot && 'needs root (mount -t tmpfs)' }, async (t) => {
    const dir = makeTemp('eelab-fault-full-');
    temps.push(dir);
    const fsys = mountTmpfs(dir, 8 * 1024 * 1024);
    let server;
    try {
      const db = path.join(dir, 'runs.db');
      server = await startServer({ db });
      const before = await completedRun(server.base);
      // Leave 256 kB free: far less than the samples of the next run (about 30 000 rows).
      const filler = path.join(dir, 'filler');
      fs.writeFileSync(filler, Buffer.alloc(Math.max(0, fsys.free() - 256 * 1024)));
      const big = await post(server.base, { stop: { max_time_s: 30 }, output: { rate_hz: 1000 } });
      const failed = await waitStatus(server.base, big.id, finished, 60000);
      assert.equal(failed.status, 'failed', JSON.stringify({ ...failed, normalized_request: undefined }));
      t.diagnostic(`run: ${failed.message}`);
      assert.match(failed.message, /could not be stored: the disk or the store's size limit is full/);
      assert.equal(failed.result, null);
      assert.equal(await health(server.base), 200);
      assert.deepEqual((await api(server.base, 'GET', `/api/v1/runs/${before.id}`)).json, before);
      // Room again: the failure is in the file (at once or after a retry), and new runs are stored.
      fs.rmSync(filler);
      await until('the failure in the file', () => sqlite(db, `SELECT status FROM runs WHERE id = '${big.id}'`)[0]?.[0] === 'failed', 15000);
      const after = await completedRun(server.base);
      assert.ok((await api(server.base, 'GET', `/api/v1/runs/${after.id}/samples`)).json.rows.length > 0);
      const stop = await server.stop();
      assert.equal(stop.code, 0, server.stderr());
      assert.deepEqual(integrity(db), ['ok']);
    } finally {
      if (server && server.child.exitCode === null) await server.stop().catch(() => {});
      fsys.umount();
    }
  });

  test('the file system turns read-only under the server (ext4, errors=remount-ro): the run reads failed, reads go on, the next start cancels it', { skip: !isRoot && 'needs root (a loop device)' }, async (t) => {
    const dir = makeTemp('eelab-fault-ro-');
    temps.push(dir);
    const mnt = path.join(dir, 'mnt');
    fs.mkdirSync(mnt);
    const disk = mountExt4(path.join(dir, 'disk.img'), mnt);
    let server;
    try {
      const db = path.join(mnt, 'runs.db');
      server = await startServer({ db });
      const before = await completedRun(server.base);
      const run = await post(server.base, PACED(2));
      await waitStatus(server.base, run.id, (s) => s === 'running');
      disk.fail();
      assert.ok(disk.readOnly(), 'the file system did not turn read-only');
      const failed = await waitStatus(server.base, run.id, finished, 30000);
      assert.equal(failed.status, 'failed', JSON.stringify(failed));
      t.diagnostic(`run: ${failed.message}`);
      assert.match(failed.message, /ended time_limit but its result could not be stored/);
      assert.equal(await health(server.base), 200);
      assert.deepEqual((await api(server.base, 'GET', `/api/v1/runs/${before.id}`)).json, before);
      const refused = await api(server.base, 'POST', '/api/v1/runs', QUICK);
      assert.equal(refused.status, 503, refused.text);
      t.diagnostic(`POST: ${refused.status} ${refused.json?.title}: ${refused.json?.detail}`);
      const stop = await server.stop();
      assert.equal(stop.code, 0, server.stderr());
      // Mounted again (writable): the completed run is intact, the unrecorded one reads cancelled.
      disk.remount();
      assert.deepEqual(integrity(db), ['ok']);
      server = await startServer({ db });
      assert.deepEqual((await api(server.base, 'GET', `/api/v1/runs/${before.id}`)).json, before);
      const later = (await api(server.base, 'GET', `/api/v1/runs/${run.id}`)).json;
      assert.equal(later.status, 'cancelled', JSON.stringify(later));
      await server.stop();
    } finally {
      if (server && server.child.exitCode === null) await server.stop().catch(() => {});
      disk.umount();
    }
  });

  test('a second eelab serve on the same database refuses to start and changes nothing in it', async () => {
    const dir = makeTemp('eelab-fault-lock-');
    temps.push(dir);
    const db = path.join(dir, 'runs.db');
    const first = await startServer({ db });
    try {
      const done = await completedRun(first.base);
      const run = await post(first.base, PACED(30));
      await waitStatus(first.base, run.id, (s) => s === 'running');
      await sleep(200);
      const bytes = () => ['', '-wal'].map((s) => (fs.existsSync(db + s) ? fs.readFileSync(db + s).toString('base64') : ''));
      const snapshot = bytes();
      const second = spawn(EELAB_BIN, ['serve', '--host', LOOPBACK, '--port', '0', '--db', db], { stdio: ['ignore', 'pipe', 'pipe'] });
      let out = '';
      let err = '';
      second.stdout.setEncoding('utf8').on('data', (c) => (out += c));
      second.stderr.setEncoding('utf8').on('data', (c) => (err += c));
      const exit = await until('the second server to exit', () => (second.exitCode !== null || second.signalCode !== null ? { code: second.exitCode } : null), 10000).catch((e) => {
        second.kill('SIGKILL');
        throw new Error(`${e.message}\nstdout: ${out}\nstderr: ${err}`);
      });
      assert.equal(exit.code, 1, err);
      assert.doesNotMatch(out, /listening/);
      assert.match(err, /another process \(pid \d+\) has it open/);
      assert.match(err, new RegExp(`${db.replace(/[.*+?^${}()|[\]\\/]/g, '\\$&')}\\.lock is locked`));
      assert.deepEqual(bytes(), snapshot, 'the second server changed the database');
      const still = (await api(first.base, 'GET', `/api/v1/runs/${run.id}`)).json;
      assert.equal(still.status, 'running');
      assert.equal((await api(first.base, 'GET', `/api/v1/runs/${done.id}`)).json.status, done.status);
      assert.equal((await api(first.base, 'POST', `/api/v1/runs/${run.id}/control`, { action: 'stop' })).status, 200);
    } finally {
      await first.stop();
    }
    // Once the first has stopped, the database opens again.
    const again = await startServer({ db });
    await again.stop();
  });
});
