// GET /api/v1/optimizations/{id}/stream (WebSocket) against the real server: a progress frame on
// connecting and after each batch of evaluations, evaluations never decreasing, then exactly one
// summary whose progress equals what GET /api/v1/optimizations/{id} reports once it has ended,
// and a normal close (1000); refusals for an unknown id and an unknown parameter; a message from
// the client gets an error reply.
import assert from 'node:assert/strict';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import WebSocket from 'ws';

import { client, closeAgents } from '../integration/lib/http.mjs';
import { makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

let server, dir, api;
before(async () => {
  dir = makeTemp('eelab-optimization-stream-');
  server = await startServer({ db: path.join(dir, 'runs.db'), workers: 1 });
  api = client(server.base);
});
after(async () => {
  closeAgents();
  if (server) await server.stop();
  rmTemp(dir);
});

// A 4-link snake over 2 m, 48 evaluations on one worker: long enough (about a second) to connect
// while it runs, short enough for a test.
const PROBLEM = {
  base: { snake: { links: 4 }, stop: { distance_m: 2 }, output: { rate_hz: 0 } },
  vary: [{ path: 'gait.alpha_deg', min: 10, max: 60 }, { path: 'gait.omega_deg_s', min: 30, max: 210 }],
  objective: 'cot',
  max_evaluations: 48,
  seed: 3,
};

const wsUrl = (p) => server.base.replace(/^http/, 'ws') + p;

// Every frame until the server closes (or until `ms` pass), with the close code; sends `send` on open.
function collect(id, { ms = 60000, send } = {}) {
  return new Promise((resolve, reject) => {
    const frames = [];
    const ws = new WebSocket(wsUrl(`/api/v1/optimizations/${id}/stream`));
    const timer = setTimeout(() => {
      ws.terminate();
      reject(new Error(`not closed within ${ms} ms; frames: ${JSON.stringify(frames.slice(-3))}`));
    }, ms);
    ws.on('open', () => send && ws.send(send));
    ws.on('message', (data) => frames.push(JSON.parse(data.toString())));
    ws.on('close', (code) => {
      clearTimeout(timer);
      resolve({ frames, code });
    });
    ws.on('error', (e) => {
      clearTimeout(timer);
      reject(e);
    });
  });
}

function refusedStatus(url) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url);
    const timer = setTimeout(() => reject(new Error('no answer')), 10000);
    ws.on('unexpected-response', (_req, res) => {
      clearTimeout(timer);
      resolve(res.statusCode);
      res.resume();
      ws.terminate();
    });
    ws.on('open', () => {
      clearTimeout(timer);
      ws.close();
      reject(new Error('the upgrade was accepted'));
    });
    ws.on('error', () => {});
  });
}

describe('optimization stream', () => {
  test('progress frames, then one summary equal to the finished resource, then a normal close', async () => {
    const r = await api.post('/api/v1/optimizations', PROBLEM);
    assert.equal(r.status, 201, r.text);
    const { frames, code } = await collect(r.json.id, { send: '{"action":"stop"}' });
    assert.equal(code, 1000);
    assert.match(frames.find((f) => f.type === 'error')?.detail ?? '', /read-only/, JSON.stringify(frames.slice(0, 3)));
    const summaries = frames.filter((f) => f.type === 'summary');
    assert.equal(summaries.length, 1, JSON.stringify(frames.map((f) => f.type)));
    assert.equal(frames.at(-1).type, 'summary');
    const progress = frames.filter((f) => f.type === 'progress');
    let last = -1;
    for (const f of progress) {
      assert.equal(f.id, r.json.id);
      assert.equal(f.status, 'running');
      assert.equal(f.progress.max_evaluations, 48);
      assert.ok(f.progress.evaluations >= last, `evaluations went from ${last} to ${f.progress.evaluations}`);
      last = f.progress.evaluations;
    }
    // The summary is sent after the resource says it has ended.
    const done = await api.get(`/api/v1/optimizations/${r.json.id}`);
    assert.equal(done.json.status, 'completed');
    const s = summaries[0];
    assert.equal(s.status, 'completed');
    assert.equal(s.links.self, `/api/v1/optimizations/${r.json.id}`);
    assert.deepEqual(s.progress, done.json.progress);
    assert.ok(s.progress.evaluations >= last);
    console.log(`# ${progress.length} progress frame(s), then the summary at ${s.progress.evaluations} evaluations`);
  });

  test('a client that connects after the end gets the summary at once, then a normal close', async () => {
    const r = await api.post('/api/v1/optimizations', { ...PROBLEM, max_evaluations: 10 });
    assert.equal(r.status, 201, r.text);
    for (let i = 0; i < 600; i++) {
      if ((await api.get(`/api/v1/optimizations/${r.json.id}`)).json.status !== 'running') break;
      await sleep(100);
    }
    const { frames, code } = await collect(r.json.id);
    assert.equal(code, 1000);
    assert.deepEqual(frames.map((f) => f.type), ['summary']);
    assert.equal(frames[0].progress.evaluations, 10);
  });

  test('an unknown optimization is 404, an unknown parameter 422', async () => {
    assert.equal(await refusedStatus(wsUrl('/api/v1/optimizations/opt_nope/stream')), 404);
    const r = await api.post('/api/v1/optimizations', { ...PROBLEM, max_evaluations: 10 });
    assert.equal(await refusedStatus(wsUrl(`/api/v1/optimizations/${r.json.id}/stream?rate_hz=5`)), 422);
  });
});
