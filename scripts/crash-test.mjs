// Crash test of `eelab serve` (issue 11, item 9; docs/reliability.md "Database faults").
//
// Cycles of: start the server on one temporary database (loopback, --port 0), load it with runs
// (unpaced and paced) and small sweeps from several concurrent clients, kill -9 it at a random
// moment (sometimes before it listens, during recovery), read the killed database with the
// sqlite3 CLI, start it again and check:
//   - every run the server ever answered `completed` (or any other terminal status) is present
//     with the same document, byte for byte;
//   - every run whose POST was answered 201 exists;
//   - every run and sweep the killed file held queued/running now reads `cancelled`;
//   - PRAGMA integrity_check and foreign_key_check are clean (while the server runs).
// Prints the seed first (CRASH_SEED=<n> replays the same kill delays and request choices; how
// the 4 clients interleave still depends on timing), the counts at the end, and
// exits 1 on any failed check. CRASH_SABOTAGE=1 checks the checker: after the third kill it
// deletes one run the server answered as finished (with the sqlite3 CLI), which must fail. Bounded: CRASH_CYCLES cycles (default 50) and CRASH_BUDGET_S
// seconds (default 300; fewer cycles than CRASH_MIN_CYCLES, default = CRASH_CYCLES, fail).
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const BIN = path.resolve(process.env.EELAB_BIN ?? 'build/eelab');
const CYCLES = Number(process.env.CRASH_CYCLES ?? 50);
const MIN_CYCLES = Number(process.env.CRASH_MIN_CYCLES ?? CYCLES);
const BUDGET_MS = Number(process.env.CRASH_BUDGET_S ?? 300) * 1000;
const SABOTAGE = process.env.CRASH_SABOTAGE === '1';
const SEED = Number(process.env.CRASH_SEED ?? Math.floor(Math.random() * 2 ** 31));
const CLIENTS = 4;
const HOST = '127.0.0.1';

console.log(`crash-test: seed ${SEED} (CRASH_SEED=${SEED} replays), ${CYCLES} cycles, budget ${BUDGET_MS / 1000} s, ${BIN}`);
if (!fs.existsSync(BIN)) {
  console.error(`crash-test: ${BIN} does not exist (build the eelab target or set EELAB_BIN)`);
  process.exit(2);
}

// mulberry32: a small seeded generator, so that a seed replays the same schedule.
let state = SEED >>> 0;
function rand() {
  state = (state + 0x6d2b79f5) >>> 0;
  let t = state;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
}
const between = (a, b) => a + (b - a) * rand();
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'eelab-crash-'));
const db = path.join(dir, 'runs.db');
const failures = [];
function fail(msg) {
  failures.push(msg);
  console.error(`crash-test: FAIL ${msg}`);
}

// --- what the server told us ---------------------------------------------------------------
const completed = new Map(); // run id -> its document (JSON text) as first answered in a terminal status
const acked = new Set(); // runs answered 201
const ackedSweeps = new Set();
const counts = {
  cycles: 0, kills_before_listening: 0, runs_posted: 0, runs_acked: 0, runs_refused: 0, sweeps_acked: 0,
  completed_seen: 0, other_terminal_seen: 0, terminal_rechecked: 0, interrupted_runs: 0, interrupted_sweeps: 0, request_errors: 0,
};

async function call(base, method, target, body) {
  const init = { method, headers: {}, signal: AbortSignal.timeout(10000) };
  if (body !== undefined) {
    init.headers['content-type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const r = await fetch(base + target, init);
  const text = await r.text();
  return { status: r.status, text, json: text && /json/.test(r.headers.get('content-type') ?? '') ? JSON.parse(text) : undefined };
}

function sqlite(sql) {
  const r = spawnSync('sqlite3', ['-readonly', '-separator', '\t', db, sql], { encoding: 'utf8', timeout: 30000 });
  if (r.status !== 0) throw new Error(`sqlite3 ${sql}: ${r.stderr}`);
  return r.stdout.split('\n').filter((l) => l.length).map((l) => l.split('\t'));
}

// --- the server --------------------------------------------------------------------------------
function spawnServer() {
  const child = spawn(BIN, ['serve', '--host', HOST, '--port', '0', '--db', db, '--workers', '2'], {
    stdio: ['ignore', 'pipe', 'pipe'],
    cwd: dir,
  });
  let err = '';
  child.stderr.setEncoding('utf8').on('data', (c) => (err = (err + c).slice(-20000)));
  const port = new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`no port in 20 s\n${err}`)), 20000);
    child.stdout.setEncoding('utf8').on('data', (c) => {
      out += c;
      const m = /listening on http:\/\/127\.0\.0\.1:(\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve(Number(m[1]));
      }
    });
    child.once('exit', (code, sig) => {
      clearTimeout(timer);
      reject(new Error(`exited (${code ?? sig}) before listening\n${err}`));
    });
  });
  port.catch(() => {});
  return { child, port, stderr: () => err };
}
function killNow(child) {
  return new Promise((resolve) => {
    if (child.exitCode !== null || child.signalCode !== null) return resolve();
    child.once('exit', () => resolve());
    child.kill('SIGKILL');
  });
}

// --- load --------------------------------------------------------------------------------------
function runBody() {
  const x = rand();
  if (x < 0.35) return { snake: { links: 4 }, stop: { distance_m: Math.round(between(0.1, 0.4) * 100) / 100 }, solver: { rtol: 1e-6 }, gait: { alpha_deg: Math.round(between(20, 60)) } };
  if (x < 0.55) return { stop: { max_time_s: Math.round(between(0.2, 3) * 10) / 10 } };
  if (x < 0.75) return { robot: 'rov', thrust: { tau: [Math.round(between(500, 3000)), 0, 0, 0, 0, 0] }, stop: { distance_m: 0.5, max_time_s: 20 } };
  return { realtime_factor: Math.round(between(4, 20)), stop: { max_time_s: Math.round(between(1, 6)) } };
}
function sweepBody() {
  const n = 2 + Math.floor(rand() * 4);
  return {
    base: { snake: { links: 4 }, stop: { distance_m: 0.2 }, solver: { rtol: 1e-6 } },
    axes: [{ path: 'gait.alpha_deg', values: Array.from({ length: n }, (_, i) => 20 + 5 * i) }],
  };
}

async function recordIfCompleted(base, id) {
  const r = await call(base, 'GET', `/api/v1/runs/${id}`);
  if (r.status !== 200 || ['queued', 'running'].includes(r.json.status)) return;
  const text = JSON.stringify(r.json);
  const prev = completed.get(id);
  if (prev === undefined) {
    completed.set(id, text);
    if (r.json.status === 'completed') counts.completed_seen++;
    else counts.other_terminal_seen++;
  } else if (prev !== text) {
    fail(`run ${id} answered ${r.json.status} twice with different documents`);
  }
}

let alive = false; // false once the kill is sent: the clients stop
async function client(base) {
  const mine = [];
  while (alive) {
    try {
      const x = rand();
      if (x < 0.55) {
        counts.runs_posted++;
        const r = await call(base, 'POST', '/api/v1/runs', runBody());
        if (r.status === 201) {
          acked.add(r.json.id);
          mine.push(r.json.id);
          counts.runs_acked++;
        } else if (r.status === 503 || r.status === 429) counts.runs_refused++;
        else fail(`POST /api/v1/runs answered ${r.status}: ${r.text.slice(0, 300)}`);
      } else if (x < 0.62) {
        const r = await call(base, 'POST', '/api/v1/sweeps', sweepBody());
        if (r.status === 201) {
          ackedSweeps.add(r.json.id);
          counts.sweeps_acked++;
        } else if (r.status !== 503) fail(`POST /api/v1/sweeps answered ${r.status}: ${r.text.slice(0, 300)}`);
      } else if (x < 0.85 && mine.length) {
        await recordIfCompleted(base, mine[Math.floor(rand() * mine.length)]);
      } else {
        // The newest runs (sweep runs among them): every completed one is recorded.
        const r = await call(base, 'GET', `/api/v1/runs?limit=50${rand() < 0.5 ? '&status=completed' : ''}`);
        if (r.status === 200)
          for (const it of r.json.items) if (!completed.has(it.id) && !['queued', 'running'].includes(it.status)) await recordIfCompleted(base, it.id);
      }
    } catch {
      counts.request_errors++; // the kill lands mid-request: expected
      await sleep(5);
    }
  }
}

// --- checks after a restart --------------------------------------------------------------------
async function verify(base, interruptedRuns, interruptedSweeps) {
  for (const [id, text] of completed) {
    const r = await call(base, 'GET', `/api/v1/runs/${id}`);
    if (r.status !== 200) fail(`completed run ${id} answered ${r.status} after restart`);
    else if (JSON.stringify(r.json) !== text) fail(`completed run ${id} changed after restart:\n  was ${text.slice(0, 400)}\n  now ${JSON.stringify(r.json).slice(0, 400)}`);
    else counts.terminal_rechecked++;
  }
  // Every acknowledged run exists (one page of ids at a time, not one request each).
  const present = new Set();
  let cursor;
  for (let page = 0; page < 1000; ++page) {
    const r = await call(base, 'GET', `/api/v1/runs?limit=500&sort=id${cursor ? `&cursor=${encodeURIComponent(cursor)}` : ''}`);
    if (r.status !== 200) {
      fail(`GET /api/v1/runs answered ${r.status}`);
      break;
    }
    for (const it of r.json.items) present.add(it.id);
    cursor = r.json.next_cursor;
    if (!cursor) break;
  }
  for (const id of acked) if (!present.has(id)) fail(`run ${id} was acknowledged (201) but is missing after restart`);
  for (const id of interruptedRuns) {
    const r = await call(base, 'GET', `/api/v1/runs/${id}`);
    if (r.status !== 200 || r.json.status !== 'cancelled' || !/server stopped before the run finished/.test(r.json.message ?? ''))
      fail(`run ${id} was left unfinished by the kill but reads ${r.status} ${r.json?.status} ${r.json?.message}`);
  }
  for (const id of interruptedSweeps) {
    const r = await call(base, 'GET', `/api/v1/sweeps/${id}`);
    if (r.status !== 200 || r.json.status !== 'cancelled') fail(`sweep ${id} was left unfinished by the kill but reads ${r.status} ${r.json?.status}`);
  }
  for (const id of ackedSweeps) {
    const r = await call(base, 'GET', `/api/v1/sweeps/${id}`);
    if (r.status !== 200) fail(`sweep ${id} was acknowledged (201) but answers ${r.status} after restart`);
  }
  const integrity = sqlite('PRAGMA integrity_check').map((r) => r[0]);
  if (integrity.length !== 1 || integrity[0] !== 'ok') fail(`integrity_check: ${integrity.join('; ')}`);
  const fk = sqlite('PRAGMA foreign_key_check');
  if (fk.length) fail(`foreign_key_check: ${fk.length} violations`);
}

// What the killed file holds unfinished (read before the restart, without changing it).
function unfinishedInFile() {
  if (!fs.existsSync(db)) return { runs: [], sweeps: [] };
  try {
    return {
      runs: sqlite("SELECT id FROM runs WHERE status IN ('queued', 'running')").map((r) => r[0]),
      sweeps: sqlite("SELECT id FROM sweeps WHERE status IN ('queued', 'running')").map((r) => r[0]),
    };
  } catch (e) {
    if (/no such table/.test(e.message)) return { runs: [], sweeps: [] }; // killed before the schema existed
    throw e;
  }
}

// --- main --------------------------------------------------------------------------------------
const t0 = Date.now();
let pending = { runs: [], sweeps: [] };
let srv;
try {
  for (let cycle = 0; cycle < CYCLES && Date.now() - t0 < BUDGET_MS; ++cycle) {
    srv = spawnServer();
    if (rand() < 0.1) {
      // Killed at once, maybe before it listens: during recovery or mark_unfinished_as_cancelled.
      await sleep(between(0, 120));
      const listened = await Promise.race([srv.port.then(() => true, () => false), sleep(0).then(() => false)]);
      if (!listened) counts.kills_before_listening++;
      await killNow(srv.child);
      const now = unfinishedInFile();
      // Whatever it cancelled before dying is cancelled; what is left stays for the next start.
      pending = { runs: [...new Set([...pending.runs, ...now.runs])], sweeps: [...new Set([...pending.sweeps, ...now.sweeps])] };
      counts.cycles++;
      continue;
    }
    let port;
    try {
      port = await srv.port;
    } catch (e) {
      fail(`cycle ${cycle}: the server did not start: ${e.message}`);
      break;
    }
    const base = `http://${HOST}:${port}`;
    await verify(base, pending.runs, pending.sweeps);
    counts.interrupted_runs += pending.runs.length;
    counts.interrupted_sweeps += pending.sweeps.length;
    const loadMs = between(100, 1500);
    alive = true;
    const clients = Array.from({ length: CLIENTS }, () => client(base));
    await sleep(loadMs); // the kill lands while the clients are mid-flight
    alive = false;
    await killNow(srv.child);
    await Promise.all(clients);
    pending = unfinishedInFile();
    counts.cycles++;
    if (SABOTAGE && counts.cycles === 3 && completed.size) {
      const victim = [...completed.keys()][0];
      spawnSync('sqlite3', [db, `DELETE FROM runs WHERE id = '${victim}'`], { timeout: 30000 });
      console.log(`crash-test: sabotage: deleted run ${victim} from the file`);
    }
    if (failures.length) break;
  }
  // The last start: everything checked once more, then a clean stop.
  srv = spawnServer();
  const port = await srv.port;
  const base = `http://${HOST}:${port}`;
  await verify(base, pending.runs, pending.sweeps);
  counts.interrupted_runs += pending.runs.length;
  counts.interrupted_sweeps += pending.sweeps.length;
  const totals = sqlite('SELECT status, count(*) FROM runs GROUP BY status ORDER BY status');
  srv.child.kill('SIGTERM');
  await new Promise((r) => srv.child.once('exit', r));
  const secs = ((Date.now() - t0) / 1000).toFixed(1);
  console.log(`crash-test: ${counts.cycles} cycles in ${secs} s (seed ${SEED})`);
  console.log(`crash-test: ${JSON.stringify(counts)}`);
  console.log(`crash-test: runs in the store by status: ${totals.map(([s, n]) => `${s} ${n}`).join(', ')}`);
  if (counts.cycles < MIN_CYCLES) fail(`only ${counts.cycles} cycles in the budget (at least ${MIN_CYCLES} wanted)`);
  if (counts.completed_seen === 0) fail('no run was seen completed: the load did not exercise the store');
  if (counts.interrupted_runs === 0) fail('no run was interrupted by a kill: the kills did not land under load');
} catch (e) {
  fail(`crash-test aborted: ${e.stack ?? e}${srv ? `\nserver stderr:\n${srv.stderr()}` : ''}`);
} finally {
  if (srv && srv.child.exitCode === null && srv.child.signalCode === null) srv.child.kill('SIGKILL');
  if (failures.length === 0) fs.rmSync(dir, { recursive: true, force: true });
  else console.error(`crash-test: the database is kept in ${dir}`);
}
if (failures.length) {
  console.error(`crash-test: ${failures.length} failure(s); replay with CRASH_SEED=${SEED}`);
  process.exit(1);
}
console.log('crash-test: ok');
