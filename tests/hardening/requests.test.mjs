// Hardening (issue 11): one request from anyone must not take the server down, and browsers
// from elsewhere get nothing in. Each case is what a careless script or a hostile page sends,
// against the real `eelab serve` on loopback with a temporary database; after each, the server
// must still answer /api/v1/health. Expected statuses and limits are the ones docs/reliability.md
// documents.
import assert from 'node:assert/strict';
import { after, before, beforeEach, describe, test } from 'node:test';
import path from 'node:path';

import { rawExchange } from '../integration/lib/http.mjs';
import { makeTemp, rmTemp, startServer } from '../integration/lib/procs.mjs';

let server, dir;

let generation = 0;
const start = async () => startServer({ db: path.join(dir, `runs-${generation++}.db`), workers: 2 });
before(async () => {
  dir = makeTemp('eelab-hard-');
  server = await start();
});
// A case that killed the server must not decide the next one: each case starts on a live server.
beforeEach(async () => {
  const up = await fetch(`${server.base}/api/v1/health`).then((r) => r.ok, () => false);
  if (!up) {
    await server.stop({ signal: 'SIGKILL' }).catch(() => {});
    server = await start();
  }
});
after(async () => {
  if (server) await server.stop();
  rmTemp(dir);
});

async function alive() {
  assert.equal(server.child.exitCode, null, `the server exited:\n${server.stderr()}`);
  assert.equal(server.child.signalCode, null, `the server died:\n${server.stderr()}`);
  const r = await fetch(`${server.base}/api/v1/health`);
  assert.equal(r.status, 200);
}

function statusOf(raw) {
  const m = /^HTTP\/1\.1 (\d{3})/.exec(raw);
  return m ? Number(m[1]) : 0;
}

async function problem(res, status) {
  assert.equal(res.status, status, await res.clone().text());
  assert.match(res.headers.get('content-type') ?? '', /^application\/problem\+json/);
  return res.json();
}

const json = (body, headers = {}) => ({ method: 'POST', headers: { 'content-type': 'application/json', ...headers }, body });

describe('invalid UTF-8 (item 1)', () => {
  test('in a WebSocket upgrade target: a 4xx problem, not an abort', async () => {
    const raw = await rawExchange(server.base, 'GET /api/v1/runs/%FF/stream HTTP/1.1\r\nHost: 127.0.0.1\r\n' +
      'Connection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\n' +
      'Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n');
    const s = statusOf(raw);
    assert.ok(s >= 400 && s < 500, raw);
    assert.match(raw, /application\/problem\+json/);
    await alive();
  });

  test('in a path, a query and an Idempotency-Key', async () => {
    await problem(await fetch(`${server.base}/api/v1/runs/%C3%28`), 400);
    await problem(await fetch(`${server.base}/api/v1/runs?status=%FF%FE`), 400);
    const raw = await rawExchange(server.base, Buffer.concat([
      Buffer.from('POST /api/v1/runs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nIdempotency-Key: '),
      Buffer.from([0xff, 0xfe, 0x80]),
      Buffer.from('\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{}'),
    ]));
    const s = statusOf(raw);
    assert.ok(s < 500 && s > 0, raw);
    await alive();
  });

  test('in a JSON string of a body: 400 malformed JSON', async () => {
    const body = Buffer.concat([Buffer.from('{"tags": ["'), Buffer.from([0xc3, 0x28]), Buffer.from('"]}')]);
    await problem(await fetch(`${server.base}/api/v1/runs`, json(body)), 400);
    await alive();
  });
});

describe('JSON depth and numbers (items 2, 3)', () => {
  test('200 000 nested arrays in a body: 400 naming the depth limit, no crash', async () => {
    const body = '['.repeat(200000) + ']'.repeat(200000);
    const p = await problem(await fetch(`${server.base}/api/v1/runs`, json(body)), 400);
    assert.match(p.detail, /deeper than the limit of 64/);
    await alive();
  });

  test('64 levels still parse (the request is then judged on its fields)', async () => {
    const body = '{"tags":' + '['.repeat(63) + ']'.repeat(63) + '}';
    const r = await fetch(`${server.base}/api/v1/runs`, json(body));
    assert.equal(r.status, 422, await r.text());
  });

  test('a number out of double range (1e400): 400, not an exception', async () => {
    const p = await problem(await fetch(`${server.base}/api/v1/runs`, json('{"snake": {"kp": 1e400}}')), 400);
    assert.match(p.detail, /1e400|overflow|out of range/i);
    await alive();
  });
});

describe('sizes bounded at validation (items 4, 5)', () => {
  test('a sweep axis path with a huge index: 422 naming the bound', async () => {
    const spec = { base: { robot: 'rov' }, axes: [{ path: 'thrust.tau[200000000]', values: [1, 2] }] };
    const p = await problem(await fetch(`${server.base}/api/v1/sweeps`, json(JSON.stringify(spec))), 422);
    assert.ok(p.errors.some((e) => /over the limit of 255/.test(e.limit)), JSON.stringify(p));
    await alive();
  });

  test('samples over 200 000 rows (rate_hz × max_time_s): 422 on output.rate_hz', async () => {
    const req = { output: { rate_hz: 1000 }, stop: { max_time_s: 1e6 } };
    const p = await problem(await fetch(`${server.base}/api/v1/runs`, json(JSON.stringify(req))), 422);
    const e = p.errors.find((x) => x.field === 'output.rate_hz');
    assert.ok(e, JSON.stringify(p));
    assert.equal(e.value, 1000);
    assert.match(e.limit, /200000 samples/);
  });

  test('at the bound it is accepted (rate 200 Hz × 1000 s)', async () => {
    const req = { output: { rate_hz: 200 }, stop: { max_time_s: 1000, distance_m: 0.01 } };
    const r = await fetch(`${server.base}/api/v1/runs`, json(JSON.stringify(req)));
    assert.equal(r.status, 201, await r.text());
  });
});

describe('sample export in pieces (item 6)', () => {
  test('15 000 samples: CSV and JSON are chunked, whole, and end at the run\'s end', async () => {
    const r = await fetch(`${server.base}/api/v1/runs`, json(JSON.stringify({ output: { rate_hz: 1000 }, stop: { distance_m: 8, max_time_s: 100 } })));
    assert.equal(r.status, 201, await r.clone().text());
    const { id } = await r.json();
    let run;
    for (let i = 0; i < 600; ++i) {
      run = await (await fetch(`${server.base}/api/v1/runs/${id}`)).json();
      if (run.finished_at) break;
      await new Promise((res) => setTimeout(res, 100));
    }
    assert.equal(run.status, 'completed');
    const csv = await fetch(`${server.base}/api/v1/runs/${id}/samples?format=csv`);
    assert.equal(csv.headers.get('transfer-encoding'), 'chunked');
    const lines = (await csv.text()).trim().split('\n');
    const doc = await (await fetch(`${server.base}/api/v1/runs/${id}/samples?format=json`)).json();
    // 1000 Hz over the run's time_s (about 15 s): a sample every 1 ms from t = 0, and the last at the end.
    assert.ok(Math.abs(doc.rows.length - (Math.floor(run.result.time_s * 1000) + 1)) <= 1, `${doc.rows.length} rows`);
    assert.equal(lines.length, doc.rows.length + 1);
    assert.deepEqual(lines[0].split(','), doc.columns);
    assert.ok(Math.abs(doc.rows.at(-1)[0] - run.result.time_s) < 1e-9, `${doc.rows.at(-1)[0]} vs ${run.result.time_s}`);
    assert.equal(Number(lines.at(-1).split(',')[0]), doc.rows.at(-1)[0]);
  });
});

describe('who gets in (item 15)', () => {
  test('DNS rebinding: a Host that is not a name of this server gets 403', async () => {
    const raw = await rawExchange(server.base, 'GET /api/v1/runs HTTP/1.1\r\nHost: evil.example:8080\r\nConnection: close\r\n\r\n');
    assert.equal(statusOf(raw), 403, raw);
    for (const host of ['localhost:1', '127.0.0.1', '[::1]:9']) {
      const ok = await rawExchange(server.base, `GET /api/v1/health HTTP/1.1\r\nHost: ${host}\r\nConnection: close\r\n\r\n`);
      assert.equal(statusOf(ok), 200, `${host}: ${ok}`);
    }
  });

  test('a cross-site POST (Origin elsewhere) starts nothing: 403', async () => {
    const before = (await (await fetch(`${server.base}/api/v1/runs`)).json()).items.length;
    const p = await problem(await fetch(`${server.base}/api/v1/runs`, json('{}', { origin: 'http://evil.example' })), 403);
    assert.match(p.detail, /evil\.example/);
    const after = (await (await fetch(`${server.base}/api/v1/runs`)).json()).items.length;
    assert.equal(after, before);
    // The server's own origin may.
    const own = await fetch(`${server.base}/api/v1/runs`, json('{"stop": {"distance_m": 0.01}}', { origin: server.base }));
    assert.equal(own.status, 201, await own.text());
  });

  test('an empty POST /api/v1/paper without application/json is 415 (a no-cors POST starts nothing)', async () => {
    const r = await fetch(`${server.base}/api/v1/paper`, { method: 'POST' });
    await problem(r, 415);
    const plain = await fetch(`${server.base}/api/v1/paper`, { method: 'POST', headers: { 'content-type': 'text/plain' } });
    await problem(plain, 415);
    const sweeps = (await (await fetch(`${server.base}/api/v1/sweeps`)).json()).items ?? [];
    assert.equal(sweeps.length, 0);
  });

  test('a WebSocket upgrade from another origin gets 403', async () => {
    const raw = await rawExchange(server.base, 'GET /api/v1/runs/x/stream HTTP/1.1\r\nHost: 127.0.0.1\r\n' +
      'Origin: http://evil.example\r\nConnection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\n' +
      'Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n');
    assert.equal(statusOf(raw), 403, raw);
  });
});
