// Native TLS of `eelab serve --tls-cert FILE --tls-key FILE` (issue 15) against the real binary on
// loopback: a throwaway self-signed certificate made with `openssl req -x509`, HTTPS reads and a
// write with the token, TLS 1.2 and 1.3 but not 1.1, a WSS stream, plain HTTP and garbage or truncated ClientHellos on the TLS
// port (refused, the server stays up and answers), a client that sends nothing (dropped within
// the header timeout, 10 s, while other clients are served), the start-up refusals (bad files,
// a key that is not the certificate's, one of the two options alone, a token off loopback without
// TLS). Every wait is bounded; nothing listens beyond loopback (the refusal of 0.0.0.0 comes before
// the store is opened, and so before any bind).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import https from 'node:https';
import net from 'node:net';
import path from 'node:path';
import tls from 'node:tls';
import { after, before, describe, test } from 'node:test';
import WebSocket from 'ws';

import { EELAB_BIN, LOOPBACK, REPO, makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';
import { waitFor } from '../integration/lib/util.mjs';

const TOKEN = 'tls-test-token-0123456789';
const HEADER_TIMEOUT_S = 10; // ServerConfig::header_timeout (server/server_config.hpp)
let dir, server, ca;

function openssl(args) {
  const r = spawnSync('openssl', args, { encoding: 'utf8', timeout: 60000 });
  assert.equal(r.status, 0, `openssl ${args.join(' ')}: ${r.stderr}`);
}

// A P-256 key and its self-signed certificate for localhost and 127.0.0.1.
function makePair(name) {
  openssl(['req', '-x509', '-newkey', 'ec', '-pkeyopt', 'ec_paramgen_curve:prime256v1', '-nodes', '-days', '1',
    '-subj', '/CN=localhost', '-addext', 'subjectAltName=DNS:localhost,IP:127.0.0.1',
    '-keyout', path.join(dir, `${name}-key.pem`), '-out', path.join(dir, `${name}-cert.pem`)]);
  return { cert: path.join(dir, `${name}-cert.pem`), key: path.join(dir, `${name}-key.pem`) };
}

function request(method, p, { body, headers = {}, timeoutMs = 20000 } = {}) {
  return new Promise((resolve, reject) => {
    const req = https.request({ host: LOOPBACK, port: server.port, method, path: p, ca, servername: 'localhost', agent: false, headers },
      (res) => {
        let text = '';
        res.setEncoding('utf8');
        res.on('data', (c) => (text += c));
        res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, text }));
      });
    req.setTimeout(timeoutMs, () => req.destroy(new Error(`${method} ${p}: no answer in ${timeoutMs} ms`)));
    req.once('error', reject);
    req.end(body);
  });
}

// The run once it has finished (GET over HTTPS every 50 ms, at most 10 s).
const finished = (id) => waitFor(async () => {
  const run = JSON.parse((await request('GET', `/api/v1/runs/${id}`)).text);
  return run.finished_at ? run : null;
}, { timeoutMs: 10000, what: `run ${id} to finish` });

const alive = () => server.child.exitCode === null && server.child.signalCode === null;

// Writes `bytes` on a plain TCP connection to the TLS port; resolves with what came back and how
// the connection ended (or 'open' after waitMs).
function rawExchange(bytes, waitMs = 3000) {
  return new Promise((resolve) => {
    const sock = net.connect({ host: LOOPBACK, port: server.port });
    const chunks = [];
    const t0 = Date.now();
    let ended = 'open';
    const done = () => {
      clearTimeout(timer);
      sock.destroy();
      resolve({ reply: Buffer.concat(chunks), ended, ms: Date.now() - t0 });
    };
    const timer = setTimeout(done, waitMs);
    sock.on('connect', () => bytes.length && sock.write(bytes));
    sock.on('data', (d) => chunks.push(d));
    sock.on('error', () => { ended = 'error'; done(); });
    sock.on('close', () => { if (ended === 'open') ended = 'closed'; done(); });
  });
}

// A TLS record header (handshake, TLS 1.0 record version) claiming `length` bytes, then `body`.
function record(length, body) {
  const h = Buffer.from([0x16, 0x03, 0x01, 0, 0]);
  h.writeUInt16BE(length, 3);
  return Buffer.concat([h, body]);
}

// The first bytes a real client sends (a ClientHello), taken from Node's own TLS client.
function realClientHello() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer((s) => {
      s.once('data', (d) => { resolve(d); s.destroy(); srv.close(); });
    });
    srv.listen(0, LOOPBACK, () => {
      const c = tls.connect({ host: LOOPBACK, port: srv.address().port, servername: 'localhost', rejectUnauthorized: false });
      c.on('error', () => {});
    });
    srv.once('error', reject);
  });
}

before(async () => {
  dir = makeTemp('eelab-tls-');
  const good = makePair('good');
  makePair('other');
  ca = fs.readFileSync(good.cert);
  fs.writeFileSync(path.join(dir, 'token'), `${TOKEN}\n`);
  server = await startServer({ db: path.join(dir, 't.db'), args: ['--tls-cert', good.cert, '--tls-key', good.key,
    '--auth-token-file', path.join(dir, 'token'), '--web-root', path.join(REPO, 'web')] });
});

after(async () => {
  if (server) await server.stop().catch(() => {});
  rmTemp(dir);
});

describe('HTTPS and WSS on the TLS port', () => {
  test('it says https; health, the dashboard and the run API over HTTPS (the certificate is verified)', async () => {
    assert.match(server.base, /^https:\/\/127\.0\.0\.1:\d+$/);
    const health = await request('GET', '/api/v1/health');
    assert.equal(health.status, 200, health.text);
    assert.equal(JSON.parse(health.text).status, 'ok');
    const page = await request('GET', '/');
    assert.equal(page.status, 200);
    assert.match(page.headers['content-type'], /text\/html/);
    const json = { 'content-type': 'application/json' };
    const denied = await request('POST', '/api/v1/runs', { body: '{}', headers: json });
    assert.equal(denied.status, 401, denied.text);
    const made = await request('POST', '/api/v1/runs', { body: '{"stop": {"distance_m": 0.2}}',
      headers: { ...json, authorization: `Bearer ${TOKEN}` } });
    assert.equal(made.status, 201, made.text);
    const { id } = JSON.parse(made.text);
    const run = await finished(id);
    assert.equal(run.id, id);
    assert.equal(run.status, 'completed', JSON.stringify(run));
  });

  test('an unknown certificate authority is refused by the client (the server really presents the certificate)', async () => {
    await assert.rejects(
      new Promise((resolve, reject) => {
        https.get({ host: LOOPBACK, port: server.port, path: '/api/v1/health', agent: false }, resolve).once('error', reject);
      }),
      /self[- ]signed|unable to verify|certificate/i,
    );
  });

  test('TLS 1.2 and 1.3 are accepted, TLS 1.1 is refused by the server (a protocol_version alert)', async () => {
    // The client allows the old versions (security level 0), so the refusal is the server's: an
    // alert it sends ("tlsv1 alert protocol version", read by the client), not a client-side error.
    const hello = (minVersion, maxVersion) => new Promise((resolve) => {
      const c = tls.connect({ host: LOOPBACK, port: server.port, servername: 'localhost', ca, minVersion, maxVersion,
        ciphers: 'DEFAULT:@SECLEVEL=0' });
      c.setTimeout(10000, () => { c.destroy(); resolve({ error: 'timeout' }); });
      c.once('secureConnect', () => { const v = c.getProtocol(); c.end(); resolve({ version: v }); });
      c.once('error', (e) => resolve({ error: e.message }));
    });
    assert.deepEqual(await hello('TLSv1.3', 'TLSv1.3'), { version: 'TLSv1.3' });
    assert.deepEqual(await hello('TLSv1.2', 'TLSv1.2'), { version: 'TLSv1.2' });
    const old = await hello('TLSv1', 'TLSv1.1');
    assert.match(old.error ?? '', /alert protocol version/i, JSON.stringify(old));
    assert.ok(alive());
  });

  test('a WSS stream: the replay of a finished run arrives whole, hello to summary', async () => {
    const made = await request('POST', '/api/v1/runs', { body: '{"stop": {"distance_m": 0.3}, "output": {"rate_hz": 50}}',
      headers: { 'content-type': 'application/json', authorization: `Bearer ${TOKEN}` } });
    assert.equal(made.status, 201, made.text);
    const { id } = JSON.parse(made.text);
    const run = await finished(id);
    assert.equal(run.status, 'completed');
    // The independent count: the stored samples, read over HTTPS.
    const samples = JSON.parse((await request('GET', `/api/v1/runs/${id}/samples`)).text).rows.length;
    assert.ok(samples > 10, `${samples} samples`);
    const ws = new WebSocket(`wss://127.0.0.1:${server.port}/api/v1/runs/${id}/stream?since=-1`, { ca });
    const kinds = {};
    const closed = await new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error(`no close in 20 s: ${JSON.stringify(kinds)}`)), 20000);
      ws.on('message', (data) => {
        const msg = JSON.parse(String(data));
        kinds[msg.type] = (kinds[msg.type] || 0) + 1;
      });
      ws.once('close', (code) => { clearTimeout(timer); resolve(code); });
      ws.once('error', (e) => { clearTimeout(timer); reject(e); });
    });
    assert.equal(closed, 1000, 'closed normally after the summary');
    assert.equal(kinds.hello, 1);
    assert.equal(kinds.summary, 1);
    assert.equal(kinds.state, samples, JSON.stringify(kinds)); // one state frame per stored sample
  });
});

describe('what is not TLS on the TLS port', () => {
  test('plain HTTP gets no HTTP answer, the connection is closed, the server stays up', async () => {
    const r = await rawExchange(Buffer.from(`GET /api/v1/health HTTP/1.1\r\nHost: ${LOOPBACK}\r\n\r\n`));
    assert.notEqual(r.ended, 'open', 'the server closed the connection');
    assert.ok(!r.reply.toString('latin1').includes('HTTP/1.1 200'), r.reply.toString('latin1'));
    assert.ok(alive());
    assert.equal((await request('GET', '/api/v1/health')).status, 200);
  });

  test('a burst of garbage and truncated ClientHellos (200, 20 at a time) leaves the server healthy', async () => {
    const hello = await realClientHello();
    assert.equal(hello[0], 0x16, 'a TLS handshake record');
    let seed = 7;
    const next = () => ((seed = (seed * 1103515245 + 12345) % 2 ** 31) / 2 ** 31);
    const bytes = (n) => Buffer.from(Array.from({ length: n }, () => Math.floor(next() * 256)));
    const cases = [];
    for (let i = 0; i < 200; ++i) {
      switch (i % 5) {
        case 0: cases.push(bytes(1 + Math.floor(next() * 2000))); break; // random bytes
        case 1: cases.push(hello.subarray(0, 1 + Math.floor(next() * (hello.length - 1)))); break; // a real hello, cut short
        case 2: { // a real hello with a few bytes flipped
          const b = Buffer.from(hello);
          for (let k = 0; k < 4; ++k) b[5 + Math.floor(next() * (b.length - 5))] ^= 1 + Math.floor(next() * 255);
          cases.push(b);
          break;
        }
        case 3: cases.push(record(0xffff, bytes(Math.floor(next() * 300)))); break; // a record longer than what follows
        default: cases.push(record(40, bytes(40))); // a whole record, garbage inside
      }
    }
    const endings = { closed: 0, error: 0, open: 0 };
    for (let i = 0; i < cases.length; i += 20) {
      const rs = await Promise.all(cases.slice(i, i + 20).map((c) => rawExchange(c, 500)));
      for (const r of rs) endings[r.ended] += 1;
      assert.ok(alive(), `the server exited after case ${i}: ${server.stderr()}`);
    }
    console.log(`garbage handshakes: ${JSON.stringify(endings)}`);
    // Whole garbage is refused at once (the server closes); the truncated ones wait for the
    // rest of their record until the header timeout, so some are still open after 500 ms.
    assert.ok(endings.closed + endings.error >= 80, JSON.stringify(endings));
    assert.equal((await request('GET', '/api/v1/health')).status, 200);
  });

  test(`a client that sends nothing is dropped within the header timeout (${HEADER_TIMEOUT_S} s), and does not hold an io thread`,
    { timeout: (HEADER_TIMEOUT_S + 20) * 1000 }, async () => {
      // More silent connections than io threads (2), and one stopped halfway through its hello.
      const hello = await realClientHello();
      const silent = Array.from({ length: 8 }, (_, i) => rawExchange(i === 0 ? hello.subarray(0, 20) : Buffer.alloc(0), (HEADER_TIMEOUT_S + 5) * 1000));
      await sleep(300);
      const t0 = Date.now();
      const health = await request('GET', '/api/v1/health', { timeoutMs: 5000 });
      assert.equal(health.status, 200);
      assert.ok(Date.now() - t0 < 3000, `health took ${Date.now() - t0} ms with silent clients open`);
      const rs = await Promise.all(silent);
      for (const r of rs) {
        assert.notEqual(r.ended, 'open', 'still open after the header timeout + 5 s');
        assert.ok(r.ms >= (HEADER_TIMEOUT_S - 1) * 1000, `dropped after ${r.ms} ms, before the header timeout`);
        assert.equal(r.reply.length, 0, 'nothing is sent to a client that did not finish its hello');
      }
      assert.ok(alive());
    });
});

describe('start-up refusals (exit 2 before the store is opened)', () => {
  // Runs `eelab serve ARGS` (loopback, port 0, a db file of its own); returns status, stderr and
  // whether the db file was made.
  function serve(args, env = {}) {
    const db = path.join(dir, `refused-${crypto.randomUUID()}.db`);
    const r = spawnSync(EELAB_BIN, ['serve', '--port', '0', '--db', db, '--workers', '1', ...args],
      { encoding: 'utf8', timeout: 20000, env: { ...process.env, ...env } });
    return { status: r.status, stderr: r.stderr, dbMade: fs.existsSync(db) };
  }
  const goodCert = () => path.join(dir, 'good-cert.pem');
  const goodKey = () => path.join(dir, 'good-key.pem');

  test('one of --tls-cert / --tls-key alone', () => {
    let r = serve(['--tls-cert', goodCert()]);
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, /--tls-cert needs --tls-key/);
    r = serve(['--tls-key', goodKey()]);
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, /--tls-key needs --tls-cert/);
    r = serve([], { EELAB_TLS_CERT: goodCert() }); // the environment variable counts as the option
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, /--tls-cert needs --tls-key/);
    assert.equal(r.dbMade, false);
  });

  test('unreadable, not PEM, an encrypted key, and a key that is not the certificate\'s', () => {
    const garbage = path.join(dir, 'garbage.pem');
    fs.writeFileSync(garbage, 'not a certificate\n');
    // A key with a pass phrase: refused, never a prompt on the terminal (spawnSync's stdin is a pipe).
    const encrypted = path.join(dir, 'encrypted-key.pem');
    openssl(['pkey', '-in', goodKey(), '-aes256', '-passout', 'pass:secret-phrase', '-out', encrypted]);
    const cases = [
      [['--tls-cert', path.join(dir, 'missing.pem'), '--tls-key', goodKey()], /--tls-cert = \\".*missing\.pem\\": cannot read it/],
      [['--tls-cert', goodCert(), '--tls-key', path.join(dir, 'missing.pem')], /--tls-key = \\".*missing\.pem\\": cannot read it/],
      [['--tls-cert', garbage, '--tls-key', goodKey()], /--tls-cert = \\".*garbage\.pem\\": not a PEM certificate/],
      [['--tls-cert', goodCert(), '--tls-key', garbage], /--tls-key = \\".*garbage\.pem\\": not an unencrypted PEM private key/],
      [['--tls-cert', goodCert(), '--tls-key', path.join(dir, 'other-key.pem')], /is not the private key of --tls-cert/],
      [['--tls-cert', goodCert(), '--tls-key', encrypted], /--tls-key = \\".*encrypted-key\.pem\\": not an unencrypted PEM private key/],
    ];
    for (const [args, message] of cases) {
      const r = serve(args);
      assert.equal(r.status, 2, `${args.join(' ')}: ${r.stderr}`);
      assert.match(r.stderr, message);
      assert.doesNotMatch(r.stderr, /terminate|Aborted|Segmentation/);
      assert.equal(r.dbMade, false, 'refused before the store is opened');
    }
  });

  test('a token off loopback without TLS is refused (the old rule too); --insecure is named', () => {
    let r = serve(['--host', '0.0.0.0', '--auth-token-file', path.join(dir, 'token')]);
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, /clear text/);
    assert.match(r.stderr, /--tls-cert FILE --tls-key FILE/);
    assert.match(r.stderr, /--insecure/);
    assert.equal(r.dbMade, false, 'refused before the store is opened, so before any bind');
    r = serve(['--host', '0.0.0.0']);
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, /--auth-token-file FILE, or --insecure/);
    assert.equal(r.dbMade, false);
  });
});
