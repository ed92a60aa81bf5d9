// Child processes of the tests: `eelab serve`, Prism's validating proxy, `eelab simulate`.
// Every process started here is registered, so that a test that throws still leaves nothing
// running: the registry is killed when the test process exits. Loopback only.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
export const EELAB_BIN = process.env.EELAB_BIN
  ? path.resolve(process.env.EELAB_BIN)
  : path.join(REPO, 'build-contract', 'eelab');
export const SPEC_PATH = path.join(REPO, 'api', 'openapi.yaml');
const PRISM_CLI = path.join(REPO, 'node_modules', '@stoplight', 'prism-cli', 'dist', 'index.js');
export const LOOPBACK = '127.0.0.1';

const live = new Set();
process.on('exit', () => {
  for (const child of live) {
    try {
      child.kill('SIGKILL');
    } catch {
      // already gone
    }
  }
  if (ON_POSTGRES) dropPgDatabases();
});

// --- PostgreSQL instead of SQLite files (scripts/test-postgres.sh) ---------------------------------
// With EELAB_TEST_PG_URL set (postgresql://user@host:port/postgres, e.g. scripts/pg-harness.sh url),
// every `db` path a test gives startServer() becomes a fresh, empty database eelab_it_<pid>_<n> on
// that server, created with psql when the path is first used: the same path is the same database
// again (restarts "on the same database" keep working), another path is another database. The
// databases are dropped when the test process exits. integrityCheck() then runs pg_amcheck on the
// database; sqliteJson() and a path that is already a file (seeded with eelab_db_seed) refuse, so
// the tests that need a SQLite file must skip on PostgreSQL (skipOnPostgres() gives the option).
export const PG_URL = process.env.EELAB_TEST_PG_URL || '';
export const ON_POSTGRES = PG_URL !== '';
const PG_BIN = process.env.EELAB_PG_BIN || '/usr/lib/postgresql/15/bin';
const pgDatabases = new Map(); // db path -> { name, url }
let pgCounter = 0;

// `describe(name, skipOnPostgres('why'), fn)`: skipped, with the reason, when on PostgreSQL.
export function skipOnPostgres(reason) {
  return { skip: ON_POSTGRES ? `SQLite only: ${reason}` : false };
}

function pgTool(tool, args, what) {
  const exe = fs.existsSync(path.join(PG_BIN, tool)) ? path.join(PG_BIN, tool) : tool;
  const r = spawnSync(exe, args, {
    encoding: 'utf8',
    timeout: 60000,
    env: { ...process.env, PGCONNECT_TIMEOUT: '5', PGOPTIONS: '-c client_min_messages=warning' },
  });
  if (r.error) throw new Error(`${what}: ${exe}: ${r.error.message}`);
  return r;
}

export function psql(url, sql) {
  const r = pgTool('psql', ['-X', '-q', '-v', 'ON_ERROR_STOP=1', '-d', url, '-c', sql], 'psql');
  if (r.status !== 0)
    throw new Error(`EELAB_TEST_PG_URL=${redactUrl(url)}: psql -c '${sql}' failed (${r.status ?? r.signal}): ${r.stderr}`);
  return r.stdout;
}

export function redactUrl(url) {
  return String(url).replace(/^([a-z]+:\/\/[^:@/]*):[^@/]*@/, '$1@');
}

// postgresql://user@host:port/db?x -> the same URL naming database `name`.
export function withDatabase(url, name) {
  const u = new URL(url);
  u.pathname = `/${name}`;
  return u.toString();
}

// What `--db` gets for the path `db`: the path itself, or on PostgreSQL its database's URL.
export function dbTarget(db) {
  if (!ON_POSTGRES) return db;
  let entry = pgDatabases.get(db);
  if (!entry) {
    if (fs.existsSync(db))
      throw new Error(`${db} is a file made before the server started (a seeded SQLite database?): ` +
        'this test needs SQLite; skip it on PostgreSQL (skipOnPostgres)');
    const name = `eelab_it_${process.pid}_${pgCounter++}`;
    psql(PG_URL, `DROP DATABASE IF EXISTS ${name} WITH (FORCE)`);
    psql(PG_URL, `CREATE DATABASE ${name}`);
    entry = { name, url: withDatabase(PG_URL, name) };
    pgDatabases.set(db, entry);
  }
  return entry.url;
}

function dropPgDatabases() {
  for (const { name } of pgDatabases.values()) {
    try {
      psql(PG_URL, `DROP DATABASE IF EXISTS ${name} WITH (FORCE)`);
    } catch {
      // the server may be gone already; scripts/pg-harness.sh stop removes everything
    }
  }
  pgDatabases.clear();
}

function register(child) {
  live.add(child);
  child.once('exit', () => live.delete(child));
  return child;
}

// Keeps the last `max` characters a stream produced (for failure messages).
function tail(stream, max = 20000) {
  const buf = { text: '' };
  stream.setEncoding('utf8');
  stream.on('data', (chunk) => {
    buf.text = (buf.text + chunk).slice(-max);
  });
  return buf;
}

export function sleep(ms) {
  return new Promise((resolve) => setTimeout(resolve, ms));
}

// A fresh temporary folder; remove it with rmTemp().
export function makeTemp(prefix = 'eelab-it-') {
  return fs.mkdtempSync(path.join(os.tmpdir(), prefix));
}
export function rmTemp(dir) {
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
}

export function assertBinary() {
  if (!fs.existsSync(EELAB_BIN))
    throw new Error(`${EELAB_BIN} does not exist: build it (scripts/test-integration.sh does) or set EELAB_BIN`);
}

function waitExit(child, ms) {
  return new Promise((resolve) => {
    if (child.exitCode !== null || child.signalCode !== null) {
      resolve({ code: child.exitCode, signal: child.signalCode });
      return;
    }
    const timer = setTimeout(() => resolve(null), ms);
    child.once('exit', (code, signal) => {
      clearTimeout(timer);
      resolve({ code, signal });
    });
  });
}

// Starts `eelab serve --port 0` on loopback and resolves once it printed its port (and scheme:
// https with --tls-cert/--tls-key).
// `db` is a file path; on PostgreSQL (EELAB_TEST_PG_URL) its database's URL is passed instead.
// Returns { base, port, db, target, child, stop(), stderr() }. stop() sends SIGTERM and resolves with
// { code, signal, ms } (SIGKILL and a throw after timeoutMs).
export async function startServer({ db, workers = 2, args = [], env = {}, startTimeoutMs = 20000 } = {}) {
  assertBinary();
  const target = dbTarget(db);
  const argv = ['serve', '--host', LOOPBACK, '--port', '0', '--db', target, '--workers', String(workers), ...args];
  const child = register(
    spawn(EELAB_BIN, argv, {
      cwd: os.tmpdir(), // no ./web here: the static root is what the test passes
      stdio: ['ignore', 'pipe', 'pipe'],
      env: { ...process.env, ...env },
    }),
  );
  const err = tail(child.stderr);
  let scheme = 'http';
  const port = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`eelab serve did not print its port in ${startTimeoutMs} ms\n${err.text}`)), startTimeoutMs);
    child.stdout.setEncoding('utf8');
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const m = /eelab serve: listening on (https?):\/\/127\.0\.0\.1:(\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        scheme = m[1];
        resolve(Number(m[2]));
      }
    });
    child.once('exit', (code, signal) => {
      clearTimeout(timer);
      reject(new Error(`eelab serve exited (${code ?? signal}) before listening: ${argv.map(redactUrl).join(' ')}\n${err.text}`));
    });
  });
  child.stdout.resume();
  const server = {
    base: `${scheme}://${LOOPBACK}:${port}`,
    port,
    db,
    target,
    child,
    stderr: () => err.text,
    async stop({ signal = 'SIGTERM', timeoutMs = 10000 } = {}) {
      const t0 = Date.now();
      if (child.exitCode === null && child.signalCode === null) child.kill(signal);
      const r = await waitExit(child, timeoutMs);
      if (!r) {
        child.kill('SIGKILL');
        await waitExit(child, 5000);
        throw new Error(`eelab serve did not stop within ${timeoutMs} ms of ${signal}\n${err.text}`);
      }
      return { ...r, ms: Date.now() - t0 };
    },
  };
  return server;
}

// A TCP port that was free a moment ago on loopback (for Prism, which needs a number).
export function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.unref();
    srv.once('error', reject);
    srv.listen(0, LOOPBACK, () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

async function httpReady(url, deadline) {
  while (Date.now() < deadline) {
    const ok = await new Promise((resolve) => {
      const sock = net.connect({ host: LOOPBACK, port: Number(new URL(url).port) });
      sock.once('connect', () => {
        sock.destroy();
        resolve(true);
      });
      sock.once('error', () => resolve(false));
    });
    if (ok) return true;
    await sleep(100);
  }
  return false;
}

// Prism's validating proxy in front of `upstream`:
//   prism proxy api/openapi.yaml UPSTREAM --errors --port P   (+ --validate-request false if asked)
// With --errors, Prism answers a request that violates the spec with its own 422 (the request
// is then not forwarded) and a response that violates it with a 500 "VIOLATIONS" problem; every
// violation, errors and warnings, is also listed in the sl-violations response header.
export async function startPrism({ upstream, validateRequest = true, startTimeoutMs = 60000 } = {}) {
  for (let attempt = 0; ; ++attempt) {
    const port = await freePort();
    const argv = [PRISM_CLI, 'proxy', SPEC_PATH, upstream, '--errors', '--host', LOOPBACK, '--port', String(port),
      '--verboseLevel', 'warn'];
    if (!validateRequest) argv.push('--validate-request', 'false');
    const child = register(spawn(process.execPath, argv, { cwd: REPO, stdio: ['ignore', 'pipe', 'pipe'] }));
    const out = tail(child.stdout);
    const err = tail(child.stderr);
    const base = `http://${LOOPBACK}:${port}`;
    const exited = new Promise((resolve) => child.once('exit', () => resolve(false)));
    const ready = await Promise.race([httpReady(base, Date.now() + startTimeoutMs), exited]);
    if (ready) {
      return {
        base,
        port,
        child,
        log: () => out.text + err.text,
        async stop() {
          if (child.exitCode === null && child.signalCode === null) child.kill('SIGTERM');
          if (!(await waitExit(child, 5000))) {
            child.kill('SIGKILL');
            await waitExit(child, 5000);
          }
        },
      };
    }
    child.kill('SIGKILL');
    await waitExit(child, 5000);
    if (attempt >= 2) throw new Error(`Prism did not start on ${base}:\n${out.text}\n${err.text}`);
  }
}

// `eelab simulate -` on a request; resolves with { code, result (parsed stdout), stderr }.
export function simulateCli(request, { samplesCsv, printRequest = false } = {}) {
  assertBinary();
  const args = ['simulate', '-'];
  if (samplesCsv) args.push('--samples', samplesCsv);
  if (printRequest) args.push('--print-request');
  return new Promise((resolve, reject) => {
    const child = register(spawn(EELAB_BIN, args, { stdio: ['pipe', 'pipe', 'pipe'] }));
    let stdout = '';
    let stderr = '';
    child.stdout.setEncoding('utf8');
    child.stderr.setEncoding('utf8');
    child.stdout.on('data', (c) => (stdout += c));
    child.stderr.on('data', (c) => (stderr += c));
    child.once('error', reject);
    child.once('exit', (code) => {
      let result = null;
      try {
        result = stdout.trim() ? JSON.parse(stdout) : null;
      } catch (e) {
        reject(new Error(`eelab simulate printed no JSON (${e.message}): ${stdout.slice(0, 200)} ${stderr}`));
        return;
      }
      resolve({ code, result, stdout, stderr });
    });
    child.stdin.end(JSON.stringify(request));
  });
}

export function eelabVersion() {
  const r = spawnSync(EELAB_BIN, ['--version'], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`eelab --version failed: ${r.stderr}`);
  return r.stdout.trim(); // "eelab 0.1.0+abcdef012345"
}

// sqlite3 DB "PRAGMA integrity_check" (the sqlite3 CLI, independent of the server); "ok" when it
// passes. On PostgreSQL: pg_amcheck (heap and B-tree checks, amcheck installed on demand into
// pg_catalog) on the path's database, "ok" when it finds nothing.
export function integrityCheck(db) {
  if (ON_POSTGRES) {
    const entry = pgDatabases.get(db);
    if (!entry) throw new Error(`integrityCheck(${db}): no server ran on this path, so it has no PostgreSQL database`);
    const r = pgTool('pg_amcheck', ['--install-missing', entry.url], 'pg_amcheck');
    const out = (r.stdout + r.stderr).trim();
    return r.status === 0 && out === '' ? 'ok' : `pg_amcheck exit ${r.status ?? r.signal}: ${out}`;
  }
  const r = spawnSync('sqlite3', [db, 'PRAGMA integrity_check'], { encoding: 'utf8' });
  if (r.error) throw r.error;
  return (r.stdout + r.stderr).trim();
}

// A write through the sqlite3 CLI: another process changing the server's database file.
export function sqliteWrite(db, sql) {
  if (ON_POSTGRES) throw new Error('sqliteWrite writes a SQLite file: skip this test on PostgreSQL (skipOnPostgres)');
  const r = spawnSync('sqlite3', ['-cmd', '.timeout 5000', db, sql], { encoding: 'utf8' });
  if (r.error) throw r.error;
  if (r.status !== 0) throw new Error(`sqlite3 failed: ${r.stderr}`);
}

// A read-only query through the sqlite3 CLI, rows as objects (sqlite3 -json).
export function sqliteJson(db, sql) {
  if (ON_POSTGRES) throw new Error('sqliteJson reads a SQLite file: skip this test on PostgreSQL (skipOnPostgres)');
  const r = spawnSync('sqlite3', ['-readonly', '-json', db, sql], { encoding: 'utf8', maxBuffer: 256 << 20 });
  if (r.error) throw r.error;
  if (r.status !== 0) throw new Error(`sqlite3 failed: ${r.stderr}`);
  return r.stdout.trim() ? JSON.parse(r.stdout) : [];
}
