// Hardening of the WebSocket stream (issue 11, items 3, 6, 14, 17, 18), against the real
// `eelab serve` on loopback. A paced run (realtime_factor) gives a live session that lasts;
// every test stops what it started.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { after, before, describe, test } from 'node:test';
import path from 'node:path';
import WebSocket from 'ws';

import { request } from '../integration/lib/http.mjs';
import { makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

const TOKEN = 'hardening-token-0123456789';
let dir;
before(() => {
  dir = makeTemp('eelab-hard-ws-');
  fs.writeFileSync(path.join(dir, 'token'), TOKEN);
});
after(() => rmTemp(dir));

const PACED = { realtime_factor: 1, stop: { distance_m: 4 }, output: { rate_hz: 50 } };

async function post(server, body, token) {
  const headers = { 'content-type': 'application/json' };
  if (token) headers.authorization = `Bearer ${token}`;
  const r = await fetch(`${server.base}/api/v1/runs`, { method: 'POST', headers, body: JSON.stringify(body) });
  assert.equal(r.status, 201, await r.clone().text());
  return r.json();
}
async function getRun(server, id) {
  return (await fetch(`${server.base}/api/v1/runs/${id}`)).json();
}
async function waitStatus(server, id, ok, ms = 60000) {
  const t0 = Date.now();
  for (;;) {
    const run = await getRun(server, id);
    if (ok(run.status)) return run;
    if (Date.now() - t0 > ms) throw new Error(`run ${id} still ${run.status}`);
    await sleep(50);
  }
}
async function stopRun(server, id, token) {
  const headers = { 'content-type': 'application/json' };
  if (token) headers.authorization = `Bearer ${token}`;
  await fetch(`${server.base}/api/v1/runs/${id}/control`, { method: 'POST', headers, body: '{"action":"stop"}' });
}

// Opens a stream; collects its text messages as parsed JSON.
function open(server, id, query = '', opts = {}) {
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/api/v1/runs/${id}/stream${query}`, opts);
  const messages = [];
  ws.on('message', (data, binary) => {
    if (!binary) messages.push(JSON.parse(data.toString()));
  });
  ws.on('error', () => {});
  const closed = new Promise((resolve) => ws.on('close', (code) => resolve(code)));
  const opened = new Promise((resolve, reject) => {
    ws.once('open', resolve);
    ws.once('unexpected-response', (_req, res) => reject(new Error(`upgrade refused: ${res.statusCode}`)));
  });
  return { ws, messages, closed, opened };
}
async function until(pred, ms = 10000, what = 'condition') {
  const t0 = Date.now();
  while (!pred()) {
    if (Date.now() - t0 > ms) throw new Error(`timed out waiting for ${what}`);
    await sleep(20);
  }
}

describe('WebSocket messages that used to escape the handler (item 3)', () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 'm.db') }); });
  after(async () => server && server.stop());

  test('1e400 and 100 000 nested arrays get error frames; the connection and the server stay', async () => {
    const run = await post(server, PACED);
    await waitStatus(server, run.id, (s) => s === 'running');
    const c = open(server, run.id, '?rate_hz=5');
    await c.opened;
    c.ws.send('1e400');
    await until(() => c.messages.some((m) => m.type === 'error' && /1e400|overflow/.test(m.detail)), 5000, 'the 1e400 error');
    c.ws.send('['.repeat(30000) + ']'.repeat(30000));
    await until(() => c.messages.some((m) => m.type === 'error' && /deeper than the limit of 64/.test(m.detail)), 5000, 'the depth error');
    assert.equal(c.ws.readyState, WebSocket.OPEN);
    assert.equal((await fetch(`${server.base}/api/v1/health`)).status, 200);
    c.ws.close();
    await stopRun(server, run.id);
  });
});

describe('control actions need the write token (item 14)', () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 't.db'), args: ['--auth-token-file', path.join(dir, 'token')] }); });
  after(async () => server && server.stop());

  test('a stream without the token cannot stop the run; with {"auth"} it can', async () => {
    const run = await post(server, PACED, TOKEN);
    await waitStatus(server, run.id, (s) => s === 'running');
    const c = open(server, run.id, '?rate_hz=5');
    await c.opened;
    c.ws.send(JSON.stringify({ action: 'stop' }));
    await until(() => c.messages.some((m) => m.type === 'error' && m.status === 401), 5000, 'the 401 error frame');
    await sleep(300);
    assert.equal((await getRun(server, run.id)).status, 'running', 'the run must not have stopped');
    c.ws.send(JSON.stringify({ auth: 'wrong-token-wrong-token' }));
    await until(() => c.messages.some((m) => m.type === 'auth' && m.ok === false), 5000, 'auth refused');
    c.ws.send(JSON.stringify({ auth: TOKEN }));
    await until(() => c.messages.some((m) => m.type === 'auth' && m.ok === true), 5000, 'auth accepted');
    c.ws.send(JSON.stringify({ action: 'stop' }));
    const done = await waitStatus(server, run.id, (s) => s !== 'running');
    assert.equal(done.status, 'cancelled');
    await c.closed;
  });

  test('a stream opened with Authorization: Bearer may send control actions', async () => {
    const run = await post(server, PACED, TOKEN);
    await waitStatus(server, run.id, (s) => s === 'running');
    const c = open(server, run.id, '?rate_hz=5', { headers: { authorization: `Bearer ${TOKEN}` } });
    await c.opened;
    c.ws.send(JSON.stringify({ action: 'pause' }));
    await until(() => c.messages.some((m) => m.type === 'control' && m.action === 'pause' && m.ok), 5000, 'pause ok');
    c.ws.close();
    await stopRun(server, run.id, TOKEN);
  });
});

describe('inbound limits (item 17)', () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 'l.db'), args: ['--stall-timeout-s', '3'] }); });
  after(async () => server && server.stop());

  test('a burst of 250 messages: those over the rate get "too many messages"', async () => {
    const run = await post(server, PACED);
    await waitStatus(server, run.id, (s) => s === 'running');
    const c = open(server, run.id, '?rate_hz=1&fields=pose');
    await c.opened;
    for (let i = 0; i < 250; ++i) c.ws.send('{"nothing": 1}');
    await until(() => c.messages.some((m) => m.type === 'error' && /too many messages/.test(m.detail)), 5000, 'the rate error');
    c.ws.close();
    await stopRun(server, run.id);
  });

  test('a client that sends but never reads is closed (its messages do not reset the stall clock)', async () => {
    const run = await post(server, PACED);
    await waitStatus(server, run.id, (s) => s === 'running');
    const c = open(server, run.id, '?rate_hz=30');
    await c.opened;
    c.ws._socket.pause(); // reads nothing from now on: no pong either
    const chatter = setInterval(() => c.ws.send('{"inputs": {}}'), 300);
    const t0 = Date.now();
    const outcome = await Promise.race([c.closed.then(() => 'closed'), sleep(15000).then(() => 'open')]);
    clearInterval(chatter);
    assert.equal(outcome, 'closed', 'a non-reading client kept its connection for 15 s (stall timeout 3 s)');
    assert.ok(Date.now() - t0 < 15000);
    c.ws.terminate();
    await stopRun(server, run.id);
  });
});

describe('WebSocket connections count against --max-connections (item 18)', () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 'c.db'), args: ['--max-connections', '3'] }); });
  after(async () => server && server.stop());
  // Every request here on a connection of its own, closed after it: only the streams stay open.
  const once = (method, target, json) => request(server.base, method, target, { json, keepAlive: false, headers: { connection: 'close' } });

  test('three open streams fill a limit of 3: the next HTTP request gets 503', async () => {
    const run = (await once('POST', '/api/v1/runs', PACED)).json;
    for (let i = 0; i < 400 && (await once('GET', `/api/v1/runs/${run.id}`)).json.status !== 'running'; ++i) await sleep(50);
    await sleep(1500); // a closed HTTP connection is drained for up to 1 s before its slot is free
    const streams = [0, 1, 2].map(() => open(server, run.id, '?rate_hz=1'));
    await Promise.all(streams.map((s) => s.opened));
    await sleep(200);
    const r = await once('GET', '/api/v1/health');
    assert.equal(r.status, 503, 'the limit must hold for WebSocket connections too');
    for (const s of streams) s.ws.close();
    await Promise.all(streams.map((s) => s.closed));
    await sleep(300);
    assert.equal((await once('GET', '/api/v1/health')).status, 200);
    await once('POST', `/api/v1/runs/${run.id}/control`, { action: 'stop' });
  });
});

describe('replay of a finished run is paced, not dropped (item 6)', () => {
  let server;
  before(async () => { server = await startServer({ db: path.join(dir, 'r.db') }); });
  after(async () => server && server.stop());

  test('since=-1 replays every stored sample in order, with no lag, to a slow reader', async () => {
    const run = await post(server, { stop: { distance_m: 2 }, output: { rate_hz: 200 } });
    const done = await waitStatus(server, run.id, (s) => !['queued', 'running'].includes(s));
    assert.equal(done.status, 'completed');
    const samples = await (await fetch(`${server.base}/api/v1/runs/${run.id}/samples`, { headers: { accept: 'application/json' } })).json();
    const rows = samples.rows?.length ?? samples.values?.length ?? samples.n_rows;
    assert.ok(rows > 500, `want a replay longer than the queue (256 frames), got ${rows} rows`);
    const c = open(server, run.id, '?since=-1&fields=pose');
    await c.opened;
    // Read slowly at first: the server must wait for the client, not drop frames.
    c.ws._socket.pause();
    await sleep(1500);
    assert.equal((await fetch(`${server.base}/api/v1/health`)).status, 200, 'health during a replay');
    c.ws._socket.resume();
    await c.closed;
    const states = c.messages.filter((m) => m.type === 'state');
    assert.equal(c.messages.filter((m) => m.type === 'lag').length, 0, 'no frame may be dropped in a replay');
    assert.equal(states.length, rows);
    states.forEach((m, i) => assert.equal(m.seq, i));
    assert.equal(c.messages.at(-1).type, 'summary');
  });
});
