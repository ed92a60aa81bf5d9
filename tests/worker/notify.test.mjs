// Store events on PostgreSQL (db/store_events.hpp, db/internal/postgres_listener.hpp,
// server/run_watch.hpp): two front ends (`eelab serve --workers 0`) on one database and an
// `eelab worker` in another process. A stream opened on a front end for a run that is queued
// waits; the worker's commit reaches both front ends through LISTEN/NOTIFY and each stream ends
// with the run's summary. The slow poll behind the events is set to 10 minutes here
// (--event-poll-ms 600000), so a summary within seconds of the commit can only have come from a
// notification. Then the listen connections are killed (pg_terminate_backend): the servers
// reconnect and the next run is heard as promptly. Without EELAB_TEST_PG_URL it is skipped,
// saying so (scripts/test-postgres.sh sets it).
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import WebSocket from 'ws';

import { EELAB_BIN, ON_POSTGRES, makeTemp, psql, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

const POLL_MS = 600000;  // the fallback poll: far longer than any test step
const PROMPT_MS = 3000;  // "promptly": a notification, not the poll (200 times shorter)
const REQUEST = { gait: { alpha_deg: 30 }, stop: { distance_m: 0.3 } };

let dir;
before(() => { dir = makeTemp('eelab-notify-'); });
after(() => rmTemp(dir));

function startWorker(url) {
  const child = spawn(EELAB_BIN, ['worker', '--db', url, '--poll-ms', '50', '--jobs', '1', '--exit-when-idle', '1'], { stdio: ['ignore', 'ignore', 'pipe'] });
  let stderr = '';
  child.stderr.setEncoding('utf8');
  child.stderr.on('data', (c) => (stderr += c));
  return new Promise((resolve) => child.once('exit', (code) => resolve({ code, stderr })));
}

// A stream of run `id` on `server`: every message with the time it arrived, until it closes.
function stream(server, id) {
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/api/v1/runs/${id}/stream`);
  const messages = [];
  let helloSeen;
  const hello = new Promise((resolve) => { helloSeen = resolve; });
  const done = new Promise((resolve, reject) => {
    ws.on('message', (data) => {
      const m = { ...JSON.parse(data.toString()), at: Date.now() };
      messages.push(m);
      if (m.type === 'hello') helloSeen(m);
    });
    ws.on('close', (code) => resolve({ code, messages }));
    ws.on('error', reject);
  });
  return { hello, done };
}

const metric = async (server, name) => {
  const text = await (await fetch(`${server.base}/metrics`)).text();
  const m = new RegExp(`^${name} (\\S+)$`, 'm').exec(text);
  return m ? Number(m[1]) : NaN;
};
const listeners = (url) => Number(/n=(\d+)/.exec(psql(url, "SELECT 'n=' || count(*) FROM pg_stat_activity WHERE application_name = 'eelab-listen' AND datname = current_database()"))[1]);

describe('store events through LISTEN/NOTIFY: front ends hear of their workers', { skip: ON_POSTGRES ? false : 'needs EELAB_TEST_PG_URL (scripts/test-postgres.sh)' }, () => {
  let a, b;
  before(async () => {
    const db = path.join(dir, 'shared.db');  // one PostgreSQL database for both (procs.mjs dbTarget)
    a = await startServer({ db, workers: 0, args: ['--event-poll-ms', String(POLL_MS)] });
    b = await startServer({ db, workers: 0, args: ['--event-poll-ms', String(POLL_MS)] });
    assert.equal(a.target, b.target);
  });
  after(async () => { await a?.stop(); await b?.stop(); });

  // Posts a run to front end A, opens its stream on A and B while it is queued, starts a worker,
  // and returns the run as stored and each stream's latency from the worker's finish to its summary.
  async function runThroughWorker(t, label) {
    const posted = await fetch(`${a.base}/api/v1/runs`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(REQUEST) });
    assert.equal(posted.status, 201, await posted.clone().text());
    const run = await posted.json();
    assert.equal(run.status, 'queued');
    const streams = [stream(a, run.id), stream(b, run.id)];
    for (const s of streams) assert.equal((await s.hello).status, 'queued', 'the stream of a queued run waits (no 409)');
    const worker = startWorker(a.target);
    const ends = await Promise.all(streams.map((s) => s.done));
    const w = await worker;
    assert.equal(w.code, 0, w.stderr);
    const stored = await (await fetch(`${a.base}/api/v1/runs/${run.id}`)).json();
    assert.equal(stored.status, 'completed');
    // finished_at is the worker's clock (this machine) just before its transaction commits.
    const finished = Date.parse(stored.finished_at);
    const latencies = ends.map((end, i) => {
      const summary = end.messages.find((m) => m.type === 'summary');
      assert.ok(summary, `stream ${i}: no summary in ${JSON.stringify(end.messages)}`);
      assert.equal(summary.status, 'completed');
      assert.equal(summary.result.distance_m, stored.result.distance_m, 'the summary is the stored result');
      assert.equal(end.code, 1000);
      return summary.at - finished;
    });
    t.diagnostic(`${label}: worker finish -> summary on front end A ${latencies[0]} ms, on B ${latencies[1]} ms (poll every ${POLL_MS} ms)`);
    for (const l of latencies) assert.ok(l < PROMPT_MS, `${label}: the summary came ${l} ms after the worker's finish: not by notification`);
    return { run, latencies };
  }

  test('a worker\'s result reaches the streams of both front ends at once', async (t) => {
    const before = await metric(a, 'eelab_store_events_total');
    await runThroughWorker(t, 'first run');
    // queued (insert), running (claim), completed (finish): at least these three were heard
    assert.ok(await metric(a, 'eelab_store_events_total') >= before + 3);
    assert.equal(await metric(a, 'eelab_streams_waiting'), 0);
  });

  test('the listen connections killed: both servers reconnect and hear the next run as promptly', async (t) => {
    assert.equal(listeners(a.target), 2, 'one listen connection per front end');
    psql(a.target, "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE application_name = 'eelab-listen' AND datname = current_database()");
    const t0 = Date.now();
    for (;;) {
      if (/listen connection is back/.test(a.stderr()) && /listen connection is back/.test(b.stderr()) && listeners(a.target) === 2) break;
      assert.ok(Date.now() - t0 < 20000, `the servers did not reconnect in 20 s:\n${a.stderr()}\n${b.stderr()}`);
      await sleep(50);
    }
    t.diagnostic(`both listen connections back ${Date.now() - t0} ms after pg_terminate_backend`);
    await runThroughWorker(t, 'after reconnecting');
  });

  // Neither front end may keep a finished run's document or a list page that the other has
  // changed since (server/run_service.cpp: no document cache on a shared store).
  test('a finished run PATCHed, then DELETEd, on one front end reads so at once on the other', async () => {
    const list = await (await fetch(`${b.base}/api/v1/runs?status=completed&limit=1`)).json();
    assert.equal(list.items.length, 1, 'a completed run from the tests above');
    const id = list.items[0].id;
    const onB = async () => fetch(`${b.base}/api/v1/runs/${id}`);
    assert.equal((await onB()).status, 200);
    assert.equal((await onB()).status, 200);  // twice: a cache would hold it now
    const patch = await fetch(`${a.base}/api/v1/runs/${id}`, { method: 'PATCH', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ note: 'patched on A' }) });
    assert.equal(patch.status, 200);
    assert.equal((await (await onB()).json()).note, 'patched on A');
    const page = await (await fetch(`${b.base}/api/v1/runs?status=completed&limit=1`)).json();
    assert.equal(page.items[0].note, 'patched on A', 'the list page on B');
    assert.equal((await fetch(`${a.base}/api/v1/runs/${id}?purge=true`, { method: 'DELETE' })).status, 204);
    assert.equal((await onB()).status, 404);
  });
});
