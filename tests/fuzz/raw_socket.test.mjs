// Raw-socket fuzzer against the real `eelab serve` on loopback (node:net, no HTTP or WebSocket
// library in between): mutated request lines, headers, chunked bodies and JSON bodies, and
// WebSocket frames on /api/v1/runs/{id}/stream after a real handshake (unmasked frames, bad
// opcodes, reserved bits, oversize and 64-bit lengths, fragmented or oversize control frames,
// continuation without a start, invalid UTF-8 in text frames, odd close codes, hostile JSON
// messages). After every batch the server must still be running and answer /api/v1/health.
// The test fails on any crash (the server process exiting) or any 5xx answer other than a 503
// with Retry-After (a full queue or the connection limit). A crash is recorded with its input
// and the server's stderr, the batch replayed case by case on a fresh server to find the single
// reproducer (printed, also as base64), and fuzzing continues (at most 3 crashes per run).
//
// Bounded: RAW_FUZZ_CASES cases (default 600) and RAW_FUZZ_SECONDS (default 90) of wall time,
// whichever comes first. RAW_FUZZ_SEED repeats a run (the seed is printed).
// RAW_FUZZ_TLS=1: the server runs with --tls-cert/--tls-key (a throwaway self-signed certificate
// from `openssl req -x509`); the same cases go through a TLS connection, and one case in five is
// instead garbage on the TCP connection where the ClientHello belongs (random bytes, a real
// ClientHello cut short or with bytes flipped, a record header with a false length).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import https from 'node:https';
import net from 'node:net';
import path from 'node:path';
import tls from 'node:tls';
import { after, before, test } from 'node:test';

import { LOOPBACK, makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';
import { drawing, rng } from './lib/rng.mjs';

const TLS = process.env.RAW_FUZZ_TLS === '1';
const SEED = Number(process.env.RAW_FUZZ_SEED ?? (Date.now() % 2 ** 31));
const MAX_CASES = Number(process.env.RAW_FUZZ_CASES ?? 600);
const MAX_SECONDS = Number(process.env.RAW_FUZZ_SECONDS ?? 90);
const BATCH = 20;
// By hand, to explore past issue 11 item 1 until it is fixed (never in CI): no invalid UTF-8.
const NO_BAD_UTF8 = process.env.RAW_FUZZ_NO_INVALID_UTF8 === '1';
const noBad = (xs) => (NO_BAD_UTF8 ? xs.filter((x) => !/%(FF|C3%28|FE)|\xff|\xc0|\xfe/i.test(x)) : xs);

const rand = rng(SEED);
const { int, pick } = drawing(rand);
const randomBytes = (n) => Buffer.from(Array.from({ length: n }, () => int(256)));

let server, dir;
let finishedId = null;
let liveId = null;
const crashes = [];
const fiveXX = [];

let tlsArgs = []; // --tls-cert/--tls-key with RAW_FUZZ_TLS=1
let clientHello = null; // what Node's TLS client sends first (RAW_FUZZ_TLS=1)

// One request over HTTP or HTTPS (the certificate is the test's own: not verified), JSON back.
function api(method, target, body, timeoutMs = 5000) {
  return new Promise((resolve, reject) => {
    const req = (TLS ? https : http).request(`${server.base}${target}`, {
      method, agent: false, rejectUnauthorized: false,
      headers: body ? { 'content-type': 'application/json' } : {},
    }, (res) => {
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (c) => (text += c));
      res.on('end', () => {
        let json = null;
        try { json = JSON.parse(text); } catch { /* not JSON */ }
        resolve({ status: res.statusCode, body: json });
      });
    });
    req.setTimeout(timeoutMs, () => req.destroy(new Error('timeout')));
    req.once('error', reject);
    req.end(body ? JSON.stringify(body) : undefined);
  });
}

async function start() {
  server = await startServer({ db: path.join(dir, `runs-${crashes.length}.db`), workers: 2, args: ['--stall-timeout-s', '2', ...tlsArgs] });
  const r = await api('POST', '/api/v1/runs', { robot: 'rov', stop: { distance_m: 0.01 }, output: { rate_hz: 10 } });
  assert.equal(r.status, 201, JSON.stringify(r.body));
  finishedId = r.body.id;
  for (let i = 0; i < 200; ++i) {
    const g = await api('GET', `/api/v1/runs/${finishedId}`);
    if (!['queued', 'running'].includes(g.body.status)) break;
    await sleep(50);
  }
  await ensureLive();
}

// A paced run that stays live for the WebSocket cases (a fuzzed "stop" may end it: made again).
async function ensureLive() {
  if (liveId) {
    const g = await api('GET', `/api/v1/runs/${liveId}`).catch(() => null);
    if (g && g.body && g.body.status === 'running') return;
  }
  const r = await api('POST', '/api/v1/runs', { robot: 'snake', realtime_factor: 0.05, stop: { max_time_s: 1000 }, output: { rate_hz: 20 } });
  liveId = r.status === 201 ? r.body.id : null;
  for (let i = 0; liveId && i < 100; ++i) {
    const g = await api('GET', `/api/v1/runs/${liveId}`);
    if (g.body.status === 'running') return;
    await sleep(50);
  }
}

// ---- HTTP cases -------------------------------------------------------------------------

const INVALID_UTF8 = ['\xff', '\xc3\x28', '\xe2\x82', '\xf0\x28\x8c\xbc', '\xed\xa0\x80', '\xc0\xaf'];
const utf8Bad = () => (NO_BAD_UTF8 ? Buffer.from('\u00e9') : Buffer.from(pick(INVALID_UTF8), 'latin1'));

function jsonBody() {
  const runs = [
    () => Buffer.from(JSON.stringify({ robot: 'rov', stop: { distance_m: 0.01 }, output: { rate_hz: 0 } })),
    () => Buffer.from('['.repeat(1 + int(3000)) + ']'.repeat(int(3000))),
    () => Buffer.from('{"robot": "snake", "stop": {"max_time_s": 1e400}}'),
    () => Buffer.concat([Buffer.from('{"robot": "'), utf8Bad(), Buffer.from('"}')]),
    () => Buffer.concat([Buffer.from('{"tags": ["'), utf8Bad(), Buffer.from('"], "note": "x"}')]),
    () => Buffer.from(JSON.stringify({ base: { robot: 'rov' }, axes: [{ path: pick(['thrust.tau[200000000]', 'thrust.tau[6]', 'links', 'x'.repeat(300)]), values: [1] }] })),
    () => Buffer.from(JSON.stringify({ robot: 'snake', output: { rate_hz: 1e6 }, stop: { max_time_s: 1e6 } })),
    () => Buffer.from(JSON.stringify({ action: pick(['pause', 'resume', 'stop', 'rate', 'x']), realtime_factor: pick([0, -1, 1e308, 'a', null]) })),
    () => Buffer.from(JSON.stringify({ gait: { alpha_deg: pick([1e400, -1, 'x', null, 20]) } }).replace('null', '1e400')),
    () => randomBytes(int(200)),
    () => Buffer.from('"' + 'a'.repeat(int(5000)) + '"'),
  ];
  return pick(runs)();
}

function target() {
  const ids = [finishedId, liveId ?? 'x', '01ZZZZZZZZZZZZZZZZZZZZZZZZ', '%FF', '%C3%28', '..%2F..', '%', '%zz', 'a'.repeat(3000)];
  const id = pick(noBad(ids));
  const t = pick(noBad([
    '/api/v1/health',
    '/api/v1/runs',
    `/api/v1/runs/${id}`,
    `/api/v1/runs/${id}/samples?format=${pick(['csv', 'json', '%FF', ''])}`,
    `/api/v1/runs/${id}/control`,
    `/api/v1/runs/${id}/inputs`,
    `/api/v1/runs/${id}/stream?since=${pick(['-1', '0', '99999999999999999999', '%FF'])}`,
    `/api/v1/runs?sort=${pick(['-created_at', 'distance_m', '%FF', 'x'])}&limit=${pick(['1', '0', '-1', '1e9', '%FF'])}&cursor=${pick(['', 'WyJ4Il0', '%FF%FE', '____'])}`,
    `/api/v1/runs/export?format=${pick(['csv', 'jsonl', '%FF'])}&tag=%FF`,
    '/api/v1/sweeps',
    `/api/v1/sweeps/${id}/results`,
    '/api/v1/paper',
    '/index.html',
    '/../../etc/passwd',
    `/${'%2e%2e/'.repeat(int(5))}x`,
    '*',
    'http://127.0.0.1/api/v1/health',
  ]));
  let b = Buffer.from(t, 'latin1');
  if (rand() < 0.2) b = Buffer.concat([b, Buffer.from(pick(['?', '&', '#']) + 'q='), utf8Bad()]);
  if (rand() < 0.1) b = mutate(b);
  return b;
}

function mutate(buf) {
  const b = Buffer.from(buf);
  const n = 1 + int(4);
  for (let i = 0; i < n && b.length; ++i) {
    const at = int(b.length);
    switch (int(4)) {
      case 0: b[at] = int(256); break;
      case 1: b[at] ^= 1 << int(8); break;
      case 2: b[at] = pick([0, 10, 13, 32, 58, 37, 0xff, 0x80]); break;
      default: b[at] = 0x30 + int(10);
    }
  }
  return b;
}

function httpCase() {
  const method = pick(['GET', 'POST', 'PATCH', 'DELETE', 'HEAD', 'PUT', 'OPTIONS', 'get', 'G\x00T', 'X'.repeat(100), 'CONNECT']);
  const version = pick(['HTTP/1.1', 'HTTP/1.1', 'HTTP/1.0', 'HTTP/2.0', 'HTTP/1.', 'http/1.1', '']);
  const body = ['POST', 'PATCH', 'PUT'].includes(method) || rand() < 0.1 ? jsonBody() : Buffer.alloc(0);
  const headers = [`Host: ${pick(['127.0.0.1', 'evil.example', '', '127.0.0.1:1'])}`];
  if (rand() < 0.8) headers.push(`Content-Type: ${pick(['application/json', 'application/problem+json', 'text/plain', NO_BAD_UTF8 ? 'application/json' : 'application/json; charset=\xff', ''])}`);
  const chunked = body.length > 0 && rand() < 0.35;
  if (chunked) headers.push(pick(['Transfer-Encoding: chunked', 'Transfer-Encoding: gzip, chunked', 'Transfer-Encoding: chunked, chunked']));
  else if (body.length > 0 || rand() < 0.2) {
    const len = pick([body.length, body.length, body.length + 10, Math.max(0, body.length - 1), -1, '18446744073709551616', '0x10', `${body.length}, ${body.length}`]);
    headers.push(`Content-Length: ${len}`);
    if (rand() < 0.1) headers.push(`Content-Length: ${body.length + 1}`);
  }
  if (rand() < 0.2) headers.push(`Idempotency-Key: ${pick(noBad(['k', 'x'.repeat(300), '\xff\xfe']))}`);
  if (rand() < 0.15) headers.push(`X-Big: ${'a'.repeat(pick([100, 17000, 70000]))}`);
  if (rand() < 0.1) headers.push(pick(['NoColon', ': empty-name', 'Bad Name: x', 'X: a\rb', 'X-\x00: y', `Authorization: Bearer ${NO_BAD_UTF8 ? 'x' : '\xff'}`]));
  if (rand() < 0.1) headers.push('Expect: 100-continue');
  if (rand() < 0.1) headers.push('Connection: close');
  let payload = body;
  if (chunked) {
    const parts = [];
    let rest = body;
    while (rest.length) {
      const n = Math.min(rest.length, 1 + int(400));
      const size = pick([n.toString(16), n.toString(16), `${n.toString(16)};ext=1`, 'zz', 'ffffffffffffffffff', (n + 5).toString(16), `-${n}`]);
      parts.push(Buffer.from(`${size}\r\n`, 'latin1'), rest.subarray(0, n), Buffer.from(pick(['\r\n', '\r\n', '\n', '', 'XX']), 'latin1'));
      rest = rest.subarray(n);
    }
    parts.push(Buffer.from(pick(['0\r\n\r\n', '0\r\nTrailer: x\r\n\r\n', '0\r\n', '', '1\r\n']), 'latin1'));
    payload = Buffer.concat(parts);
  }
  const head = Buffer.concat([
    Buffer.from(`${method} `, 'latin1'),
    target(),
    Buffer.from(` ${version}\r\n${headers.join('\r\n')}\r\n\r\n`, 'latin1'),
  ]);
  let bytes = Buffer.concat([head, payload]);
  if (rand() < 0.15) bytes = mutate(bytes);
  if (rand() < 0.1) bytes = Buffer.concat([bytes, bytes]);  // pipelined
  if (rand() < 0.05) bytes = bytes.subarray(0, int(bytes.length));  // truncated
  return { kind: 'http', bytes };
}

// ---- WebSocket cases --------------------------------------------------------------------

function frame({ fin = true, rsv = 0, opcode = 1, payload = Buffer.alloc(0), mask = true, lengthOverride = null }) {
  const b0 = (fin ? 0x80 : 0) | (rsv << 4) | (opcode & 0x0f);
  const len = lengthOverride ?? payload.length;
  let header;
  if (len < 126 && lengthOverride === null) {
    header = Buffer.from([b0, (mask ? 0x80 : 0) | len]);
  } else if (len < 65536 && rand() < 0.5) {
    header = Buffer.alloc(4);
    header[0] = b0;
    header[1] = (mask ? 0x80 : 0) | 126;
    header.writeUInt16BE(len & 0xffff, 2);
  } else {
    header = Buffer.alloc(10);
    header[0] = b0;
    header[1] = (mask ? 0x80 : 0) | 127;
    header.writeBigUInt64BE(BigInt(len), 2);
  }
  if (!mask) return Buffer.concat([header, payload]);
  const key = randomBytes(4);
  const masked = Buffer.from(payload);
  for (let i = 0; i < masked.length; ++i) masked[i] ^= key[i % 4];
  return Buffer.concat([header, key, masked]);
}

function closePayload(code, reason = Buffer.alloc(0)) {
  const b = Buffer.alloc(2);
  b.writeUInt16BE(code);
  return Buffer.concat([b, reason]);
}

function wsMessage() {
  return pick([
    () => Buffer.from('{"action": "pause"}'),
    () => Buffer.from('{"action": "resume"}'),
    () => Buffer.from('{"action": "rate", "realtime_factor": 2}'),
    () => Buffer.from('1e400'),
    () => Buffer.from('{"action": "rate", "realtime_factor": 1e400}'),
    () => Buffer.from('['.repeat(1 + int(20000))),
    () => Buffer.concat([Buffer.from('{"action": "'), utf8Bad(), Buffer.from('"}')]),
    () => Buffer.concat([Buffer.from('{"inputs": {"gait": {"pattern": "'), utf8Bad(), Buffer.from('"}}}')]),
    () => Buffer.from('{"inputs": {"gait": {"alpha_deg": 1e400}}}'),
    () => Buffer.from('{"inputs": {"thrust": {"tau": [1,2,3]}}}'),
    () => Buffer.from(JSON.stringify({ inputs: { gait: { alpha_deg: 20 + int(20) }, blend_s: rand() } })),
    () => Buffer.from('not json'),
    () => randomBytes(int(300)),
  ])();
}

function wsFrames() {
  const frames = [];
  const n = 1 + int(6);
  for (let i = 0; i < n; ++i) {
    const msg = wsMessage();
    switch (int(12)) {
      case 0: frames.push(frame({ payload: msg, mask: false })); break;  // unmasked client frame
      case 1: frames.push(frame({ payload: msg, rsv: 1 + int(7) })); break;  // reserved bits
      case 2: frames.push(frame({ payload: msg, opcode: pick([3, 4, 5, 6, 7, 11, 12, 15]) })); break;
      case 3: frames.push(frame({ payload: msg.subarray(0, 4), lengthOverride: pick([2 ** 31, 2 ** 53, 70000, 65 * 1024, 126]) })); break;
      case 4: frames.push(frame({ opcode: 9, fin: false, payload: Buffer.from('p') })); break;  // fragmented ping
      case 5: frames.push(frame({ opcode: 9, payload: randomBytes(126 + int(100)) })); break;  // control > 125
      case 6: frames.push(frame({ opcode: 0, payload: msg })); break;  // continuation with no start
      case 7: {  // a fragmented message (sometimes with a control frame in the middle, which is legal)
        const cut = int(msg.length + 1);
        frames.push(frame({ fin: false, payload: msg.subarray(0, cut) }));
        if (rand() < 0.5) frames.push(frame({ opcode: 9, payload: Buffer.from('mid') }));
        frames.push(frame({ opcode: 0, payload: msg.subarray(cut) }));
        break;
      }
      case 8: frames.push(frame({ opcode: 8, payload: closePayload(pick([0, 999, 1000, 1004, 1005, 1006, 1007, 1015, 2999, 3000, 4999, 5000, 65535]), rand() < 0.3 ? utf8Bad() : Buffer.from('bye')) })); break;
      case 9: frames.push(frame({ opcode: 8, payload: Buffer.from([3]) })); break;  // 1-byte close payload
      case 10: frames.push(frame({ opcode: 2, payload: msg })); break;  // binary
      default: frames.push(frame({ payload: msg }));  // a well-formed text frame
    }
  }
  let bytes = Buffer.concat(frames);
  if (rand() < 0.1) bytes = mutate(bytes);
  return bytes;
}

function wsCase() {
  const id = rand() < 0.6 ? (liveId ?? finishedId) : pick(noBad([finishedId, '%FF', '01ZZZZZZZZZZZZZZZZZZZZZZZZ']));
  const query = pick(noBad(['', '?since=-1', '?fields=pose', '?encoding=msgpack', '?rate_hz=240', '?rate_hz=%FF']));
  const key = pick(['dGhlIHNhbXBsZSBub25jZQ==', 'short', '']);
  const version = pick(['13', '13', '13', '8', '']);
  const handshake = Buffer.from(
    `GET /api/v1/runs/${id}/stream${query} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n` +
      `Sec-WebSocket-Version: ${version}\r\nSec-WebSocket-Key: ${key}\r\n\r\n`,
    'latin1',
  );
  return { kind: 'ws', handshake, frames: wsFrames() };
}

// ---- TLS handshake cases (RAW_FUZZ_TLS=1): bytes where the ClientHello belongs -------------

function handshakeCase() {
  const record = (length, body) => {
    const h = Buffer.from([0x16, 0x03, pick([0, 1, 3, 4]), 0, 0]);
    h.writeUInt16BE(length, 3);
    return Buffer.concat([h, body]);
  };
  const bytes = pick([
    () => randomBytes(1 + int(2000)),
    () => clientHello.subarray(0, 1 + int(clientHello.length - 1)),
    () => mutate(clientHello),
    () => record(pick([0, 1, 40, 0x4000, 0x4001, 0xffff]), randomBytes(int(400))),
    () => Buffer.concat([clientHello, randomBytes(int(600))]),
    () => Buffer.concat([record(2, Buffer.from([0x15, 0x02])), clientHello]), // an alert first
  ])();
  return { kind: 'handshake', bytes };
}

function captureClientHello() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer((s) => s.once('data', (d) => { resolve(d); s.destroy(); srv.close(); }));
    srv.once('error', reject);
    srv.listen(0, LOOPBACK, () => {
      tls.connect({ host: LOOPBACK, port: srv.address().port, servername: 'localhost', rejectUnauthorized: false }).on('error', () => {});
    });
  });
}

// ---- running a case ----------------------------------------------------------------------

// A connection to the server: TLS with RAW_FUZZ_TLS=1 (the case's bytes then go inside it),
// plain TCP otherwise and for the handshake cases.
function connect(c) {
  if (TLS && c.kind !== 'handshake')
    return tls.connect({ host: LOOPBACK, port: server.port, servername: 'localhost', rejectUnauthorized: false });
  return net.connect({ host: LOOPBACK, port: server.port });
}

function exchange(c, waitMs = 800) {
  return new Promise((resolve) => {
    const sock = connect(c);
    const chunks = [];
    let sentFrames = false;
    const done = () => {
      clearTimeout(timer);
      sock.destroy();
      resolve(Buffer.concat(chunks));
    };
    const timer = setTimeout(done, waitMs);
    sock.on(TLS && c.kind !== 'handshake' ? 'secureConnect' : 'connect', () => sock.write(c.kind === 'ws' ? c.handshake : c.bytes));
    sock.on('data', (d) => {
      chunks.push(d);
      if (c.kind === 'ws' && !sentFrames && Buffer.concat(chunks).includes('\r\n\r\n')) {
        sentFrames = true;
        if (/^HTTP\/1\.1 101/.test(Buffer.concat(chunks).toString('latin1'))) sock.write(c.frames);
      }
    });
    sock.on('error', done);
    sock.on('close', done);
  });
}

function statuses(reply) {
  const text = reply.toString('latin1');
  const out = [];
  for (const m of text.matchAll(/HTTP\/1\.[01] (\d{3})[^\r\n]*\r\n((?:[^\r\n]+\r\n)*)\r\n/g))
    out.push({ status: Number(m[1]), retryAfter: /\r?\nretry-after:/i.test(`\n${m[2]}`), head: m[0].slice(0, 200) });
  return out;
}

const bytesOf = (c) => (c.kind === 'ws' ? Buffer.concat([c.handshake, c.frames]) : c.bytes);
function describe(c) {
  const bytes = bytesOf(c);
  return `${c.kind} ${bytes.length} bytes: ${JSON.stringify(bytes.subarray(0, 300).toString('latin1'))}`;
}

async function healthy() {
  if (server.child.exitCode !== null || server.child.signalCode !== null) return false;
  try {
    return (await api('GET', '/api/v1/health', undefined, 3000)).status === 200;
  } catch {
    return false;
  }
}

before(async () => {
  dir = makeTemp('eelab-rawfuzz-');
  console.log(`raw-socket fuzzer${TLS ? ' (TLS)' : ''}: seed ${SEED} (RAW_FUZZ_SEED=${SEED} repeats it), at most ${MAX_CASES} cases / ${MAX_SECONDS} s`);
  if (TLS) {
    const [cert, key] = [path.join(dir, 'cert.pem'), path.join(dir, 'key.pem')];
    const gen = spawnSync('openssl', ['req', '-x509', '-newkey', 'ec', '-pkeyopt', 'ec_paramgen_curve:prime256v1', '-nodes', '-days', '1',
      '-subj', '/CN=localhost', '-keyout', key, '-out', cert], { encoding: 'utf8', timeout: 60000 });
    assert.equal(gen.status, 0, gen.stderr);
    assert.ok(fs.existsSync(cert));
    tlsArgs = ['--tls-cert', cert, '--tls-key', key];
    clientHello = await captureClientHello();
  }
  await start();
});
after(async () => {
  if (server) await server.stop().catch(() => {});
  rmTemp(dir);
});

test('no raw request or WebSocket frame crashes the server or gets a 5xx', { timeout: (MAX_SECONDS + 120) * 1000 }, async () => {
  const t0 = Date.now();
  let cases = 0;
  const kinds = { http: 0, ws: 0, handshake: 0 };
  let answered = 0, upgraded = 0; // cases that got an HTTP answer, and a 101 (the cases reached the server)
  while (cases < MAX_CASES && Date.now() - t0 < MAX_SECONDS * 1000) {
    const batch = [];
    for (let i = 0; i < BATCH && cases < MAX_CASES; ++i, ++cases)
      batch.push(TLS && rand() < 0.2 ? handshakeCase() : rand() < 0.55 ? httpCase() : wsCase());
    // A few connections at once: the io threads see interleaved bad input.
    for (let i = 0; i < batch.length; i += 4) {
      const group = batch.slice(i, i + 4);
      const replies = await Promise.all(group.map((c) => exchange(c)));
      group.forEach((c, k) => {
        kinds[c.kind] += 1;
        if (statuses(replies[k]).length > 0) answered += 1;
        if (/^HTTP\/1\.1 101/.test(replies[k].toString('latin1'))) upgraded += 1;
        for (const s of statuses(replies[k]))
          if (s.status >= 500 && !(s.status === 503 && s.retryAfter)) fiveXX.push({ status: s.status, head: s.head, input: describe(c), b64: bytesOf(c).toString('base64') });
      });
    }
    if (!(await healthy())) {
      await sleep(300);
      const exit = { code: server.child.exitCode, signal: server.child.signalCode };
      const stderr = server.stderr().split('\n').filter((l) => l.trim()).slice(-3).join('\n');
      await server.stop({ signal: 'SIGKILL' }).catch(() => {});
      // Which case was it? Replay the batch one case at a time on a fresh server.
      liveId = null;
      await start();
      let culprit = null;
      for (const c of batch) {
        if (c.kind === 'ws') c.handshake = Buffer.from(c.handshake.toString('latin1').replace(/\/runs\/01[0-9A-Z]{24}\//, `/runs/${liveId ?? finishedId}/`), 'latin1');
        await exchange(c);
        if (!(await healthy())) {
          culprit = c;
          await sleep(300);
          await server.stop({ signal: 'SIGKILL' }).catch(() => {});
          liveId = null;
          await start();
          break;
        }
      }
      crashes.push({ afterCases: cases, exit, stderr, culprit });
      console.log(`CRASH in the batch ending at case ${cases}: exit ${JSON.stringify(exit)}: ${stderr}\n  ` +
        (culprit ? `reproducer (alone on a fresh server): ${describe(culprit)}\n  base64: ${bytesOf(culprit).toString('base64')}` : 'no single case of the batch reproduces it alone'));
      if (crashes.length >= 3) break;
    } else if (cases % (BATCH * 5) === 0) {
      await ensureLive();
    }
  }
  console.log(`raw-socket fuzzer${TLS ? ' (TLS)' : ''}: ${cases} cases (${kinds.http} HTTP, ${kinds.ws} WebSocket, ${kinds.handshake} handshake) in ${((Date.now() - t0) / 1000).toFixed(1)} s, ` +
    `${crashes.length} crash(es), ${fiveXX.length} 5xx answer(s), ${answered} answered, ${upgraded} upgraded, seed ${SEED}`);
  for (const f of fiveXX.slice(0, 10)) console.log(`5xx: ${f.head.split('\r\n')[0]} <- ${f.input}\n  base64: ${f.b64}`);
  assert.equal(crashes.length, 0, `${crashes.length} crash(es); seed ${SEED}`);
  // Not fuzzing into a void (a TLS layer that refused everything, say): many cases got answers.
  assert.ok(answered > (kinds.http + kinds.ws) / 4 && upgraded > 0, `${answered} answered, ${upgraded} upgraded; seed ${SEED}`);
  assert.equal(fiveXX.length, 0, `${fiveXX.length} 5xx answer(s); seed ${SEED}`);
});
