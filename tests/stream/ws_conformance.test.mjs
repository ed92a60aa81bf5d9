// Raw-frame WebSocket conformance of the stream endpoint (RFC 6455), in the spirit of the
// Autobahn testsuite (which is Python 2 only and cannot be installed here). Each case opens a
// TCP connection to a live run's stream, upgrades by hand, sends crafted frames and checks the
// close code the server answers with (RFC 6455 §7.4.1) — and that the server survives.
import assert from 'node:assert/strict';
import crypto from 'node:crypto';
import net from 'node:net';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { makeTemp, rmTemp, startServer } from '../integration/lib/procs.mjs';

let server, dir, runId;

before(async () => {
  dir = makeTemp('eelab-ws-');
  server = await startServer({ db: path.join(dir, 'runs.db'), workers: 2 });
  // A long paced run to connect to.
  const r = await fetch(`${server.base}/api/v1/runs`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ realtime_factor: 1, stop: { distance_m: 100, max_time_s: 1000 }, output: { rate_hz: 5 } }),
  });
  runId = (await r.json()).id;
  for (let i = 0; i < 200; ++i) {
    const run = await (await fetch(`${server.base}/api/v1/runs/${runId}`)).json();
    if (run.status === 'running') break;
    await new Promise((res) => setTimeout(res, 10));
  }
});
after(async () => {
  if (runId) await fetch(`${server.base}/api/v1/runs/${runId}`, { method: 'DELETE' });
  if (server) await server.stop();
  rmTemp(dir);
});

// A client frame: fin, rsv (3 bits), opcode, payload; masked unless mask = false.
function frame({ fin = true, rsv = 0, opcode, payload = Buffer.alloc(0), mask = true }) {
  const len = payload.length;
  const head = [((fin ? 0x80 : 0) | (rsv << 4) | opcode) & 0xff];
  const m = mask ? 0x80 : 0;
  if (len < 126) head.push(m | len);
  else if (len < 65536) head.push(m | 126, len >> 8, len & 0xff);
  else throw new Error('test frames are small');
  const key = crypto.randomBytes(4);
  const body = Buffer.from(payload);
  if (mask) for (let i = 0; i < body.length; ++i) body[i] ^= key[i % 4];
  return Buffer.concat([Buffer.from(head), mask ? key : Buffer.alloc(0), body]);
}

// Parses server frames from a byte stream (server frames are never masked).
function parseFrames(buf) {
  const frames = [];
  let i = 0;
  while (i + 2 <= buf.length) {
    const b0 = buf[i], b1 = buf[i + 1];
    let len = b1 & 0x7f, off = i + 2;
    if (len === 126) {
      if (off + 2 > buf.length) break;
      len = buf.readUInt16BE(off);
      off += 2;
    } else if (len === 127) {
      if (off + 8 > buf.length) break;
      len = Number(buf.readBigUInt64BE(off));
      off += 8;
    }
    if (off + len > buf.length) break;
    frames.push({ fin: !!(b0 & 0x80), opcode: b0 & 0x0f, payload: buf.subarray(off, off + len) });
    i = off + len;
  }
  return { frames, rest: buf.subarray(i) };
}

// Opens a raw upgraded connection; returns { send, closeCode(), frames(), end }.
async function connect() {
  const sock = net.connect(server.port, '127.0.0.1');
  await new Promise((res, rej) => { sock.once('connect', res); sock.once('error', rej); });
  const key = crypto.randomBytes(16).toString('base64');
  sock.write(`GET /api/v1/runs/${runId}/stream?rate_hz=1 HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
             `Sec-WebSocket-Key: ${key}\r\nSec-WebSocket-Version: 13\r\n\r\n`);
  let buf = Buffer.alloc(0), upgraded = false;
  const received = [];
  let closed = false;
  const waiters = [];
  const notify = () => waiters.splice(0).forEach((w) => w());
  sock.on('data', (d) => {
    buf = Buffer.concat([buf, d]);
    if (!upgraded) {
      const end = buf.indexOf('\r\n\r\n');
      if (end < 0) return;
      const head = buf.subarray(0, end).toString();
      assert.match(head, /^HTTP\/1\.1 101/);
      const accept = crypto.createHash('sha1').update(key + '258EAFA5-E914-47DA-95CA-C5AB0DC85B11').digest('base64');
      assert.ok(head.toLowerCase().includes(`sec-websocket-accept: ${accept.toLowerCase()}`));
      upgraded = true;
      buf = buf.subarray(end + 4);
    }
    const { frames, rest } = parseFrames(buf);
    buf = rest;
    received.push(...frames);
    notify();
  });
  sock.on('close', () => { closed = true; notify(); });
  sock.on('error', () => {});
  const waitFor = (pred, ms = 5000) => new Promise((res, rej) => {
    const t0 = Date.now();
    const check = () => {
      const v = pred();
      if (v !== undefined) return res(v);
      if (closed || Date.now() - t0 > ms) return rej(new Error(`timed out; got opcodes ${received.map((f) => f.opcode)}`));
      waiters.push(check);
      setTimeout(check, 50);
    };
    check();
  });
  await waitFor(() => (upgraded ? true : undefined));
  return {
    send: (b) => sock.write(b),
    // The close code of the server's close frame.
    closeCode: () => waitFor(() => {
      const c = received.find((f) => f.opcode === 0x8);
      return c ? (c.payload.length >= 2 ? c.payload.readUInt16BE(0) : 1005) : undefined;
    }),
    waitFrame: (pred) => waitFor(() => received.find(pred)),
    end: () => sock.destroy(),
  };
}

async function expectClose(frames, code) {
  const c = await connect();
  for (const f of frames) c.send(f);
  assert.equal(await c.closeCode(), code);
  c.end();
}

describe('WebSocket conformance', () => {
  test('ping payload over 125 bytes: 1002', () => expectClose([frame({ opcode: 0x9, payload: Buffer.alloc(126, 1) })], 1002));
  test('non-zero RSV bits: 1002', () => expectClose([frame({ opcode: 0x1, rsv: 0b100, payload: Buffer.from('{}') })], 1002));
  test('reserved opcodes: 1002', async () => {
    for (const op of [0x3, 0x7, 0xb, 0xf]) await expectClose([frame({ opcode: op, payload: Buffer.from('x') })], 1002);
  });
  test('continuation with nothing to continue: 1002', () => expectClose([frame({ opcode: 0x0, payload: Buffer.from('x') })], 1002));
  test('invalid UTF-8 in a text frame: 1007', () => expectClose([frame({ opcode: 0x1, payload: Buffer.from([0xce, 0xba, 0xe1, 0xbd, 0xc0, 0x80]) })], 1007));
  test('close code 999: 1002', () => {
    const p = Buffer.alloc(2);
    p.writeUInt16BE(999);
    return expectClose([frame({ opcode: 0x8, payload: p })], 1002);
  });
  test('an unmasked client frame: 1002', () => expectClose([frame({ opcode: 0x1, payload: Buffer.from('{}'), mask: false })], 1002));

  test('a fragmented message with a ping between fragments: delivered whole, ping answered', async () => {
    const c = await connect();
    const text = Buffer.from('{"action":"bogus"}');
    c.send(frame({ fin: false, opcode: 0x1, payload: text.subarray(0, 7) }));
    c.send(frame({ opcode: 0x9, payload: Buffer.from('hello-ping') }));
    c.send(frame({ fin: true, opcode: 0x0, payload: text.subarray(7) }));
    const pong = await c.waitFrame((f) => f.opcode === 0xa);
    assert.equal(pong.payload.toString(), 'hello-ping');
    // The server parsed the whole message: it answers that "bogus" is no action.
    const reply = await c.waitFrame((f) => f.opcode === 0x1 && f.payload.toString().includes('"bogus"'));
    assert.match(reply.payload.toString(), /"type":"error"/);
    c.end();
  });

  test('the server survived every case', async () => {
    const h = await fetch(`${server.base}/api/v1/health`);
    assert.equal(h.status, 200);
    const run = await (await fetch(`${server.base}/api/v1/runs/${runId}`)).json();
    assert.equal(run.status, 'running');
  });
});
