// Soak: mixed load against the real `eelab serve` on loopback for SOAK_MINUTES (default 2),
// sampling the server's resident memory (VmRSS) and open files (/proc/PID/fd) every
// SOAK_SAMPLE_S seconds (default 10; 60 for the 30-minute run). The load: tiny and small runs
// with their samples (JSON and CSV), small sweeps with their results, WebSocket streams of live
// (paced) runs and replays of finished ones, exports and paged lists, and bad requests
// (malformed JSON, invalid fields, unknown ids, garbage bytes on raw sockets).
//
// Fails (exit 1) when, after the warm-up (the first quarter, at least 30 s):
//   - RSS grows by more than SOAK_MAX_RSS_GROWTH_MIB (default 64) between the end of the warm-up
//     and the end of the run (both measured with the load paused for 3 s), or
//   - the open-file count, measured the same way, grows by more than SOAK_MAX_FD_GROWTH (default 8),
//   - or the server dies, or answers anything with a 5xx other than 503 + Retry-After.
// Prints every sample and the counts of each kind of request.
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import WebSocket from 'ws';

import { LOOPBACK, makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

const MINUTES = Number(process.env.SOAK_MINUTES ?? 2);
const SAMPLE_S = Number(process.env.SOAK_SAMPLE_S ?? (MINUTES >= 10 ? 60 : 10));
const MAX_RSS_GROWTH_MIB = Number(process.env.SOAK_MAX_RSS_GROWTH_MIB ?? 64);
const MAX_FD_GROWTH = Number(process.env.SOAK_MAX_FD_GROWTH ?? 8);
const WARMUP_S = Math.max(30, (MINUTES * 60) / 4);

const counts = {};
const failures = [];
const count = (k) => (counts[k] = (counts[k] ?? 0) + 1);
let server;
let paused = false;

function proc(pid) {
  const status = fs.readFileSync(`/proc/${pid}/status`, 'utf8');
  const rssKiB = Number(/VmRSS:\s+(\d+)/.exec(status)[1]);
  const threads = Number(/Threads:\s+(\d+)/.exec(status)[1]);
  const fds = fs.readdirSync(`/proc/${pid}/fd`).length;
  return { rssMiB: rssKiB / 1024, fds, threads };
}

async function call(kind, method, target, body, { raw = false, headers = {} } = {}) {
  const init = { method, signal: AbortSignal.timeout(30000), headers: { ...headers } };
  if (body !== undefined) {
    init.headers['content-type'] ??= 'application/json';
    init.body = raw ? body : JSON.stringify(body);
  }
  let r;
  try {
    r = await fetch(`${server.base}${target}`, init);
  } catch (e) {
    failures.push(`${kind}: ${method} ${target}: ${e.message}`);
    return { status: 0, body: null };
  }
  const text = await r.text();
  count(`${kind} ${r.status}`);
  if (r.status >= 500 && !(r.status === 503 && r.headers.get('retry-after')))
    failures.push(`${kind}: ${method} ${target} answered ${r.status}: ${text.slice(0, 300)}`);
  let doc = null;
  try {
    doc = JSON.parse(text);
  } catch {
    // CSV, JSON Lines
  }
  return { status: r.status, body: doc, text };
}

async function waitDone(id, ms = 60000) {
  const t0 = Date.now();
  while (Date.now() - t0 < ms) {
    const r = await call('poll', 'GET', `/api/v1/runs/${id}`);
    if (r.body && !['queued', 'running'].includes(r.body.status)) return r.body;
    await sleep(100);
  }
  return null;
}

const finished = [];  // ids of finished runs, for replays and samples

async function runsLoop(stopAt) {
  while (Date.now() < stopAt) {
    if (paused) { await sleep(200); continue; }
    const body = Math.random() < 0.5
      ? { robot: 'rov', stop: { distance_m: 0.05 }, output: { rate_hz: 20 } }
      : { robot: 'snake', snake: { links: 4 }, stop: { distance_m: 0.05, max_time_s: 5 }, output: { rate_hz: 50 } };
    const r = await call('run', 'POST', '/api/v1/runs', body);
    if (r.status === 201) {
      const done = await waitDone(r.body.id);
      if (done) {
        finished.push(done.id);
        if (finished.length > 200) finished.shift();
        await call('samples', 'GET', `/api/v1/runs/${done.id}/samples?format=${Math.random() < 0.5 ? 'json' : 'csv'}`);
        await call('patch', 'PATCH', `/api/v1/runs/${done.id}`, { tags: ['soak'], note: 'soak' });
        if (Math.random() < 0.3) await call('delete', 'DELETE', `/api/v1/runs/${done.id}?purge=true`).then(() => finished.pop());
      }
    } else {
      await sleep(200);
    }
  }
}

async function sweepsLoop(stopAt) {
  while (Date.now() < stopAt) {
    if (paused) { await sleep(200); continue; }
    const r = await call('sweep', 'POST', '/api/v1/sweeps', {
      base: { robot: 'rov', stop: { distance_m: 0.02 }, output: { rate_hz: 0 } },
      axes: [{ path: 'thrust.tau[0]', values: [1, 2, 3] }, { path: 'thrust.tau[1]', values: [0, 0.5] }],
    });
    if (r.status === 201) {
      for (let i = 0; i < 300 && Date.now() < stopAt; ++i) {
        const s = await call('sweep-poll', 'GET', `/api/v1/sweeps/${r.body.id}`);
        if (s.body && !['queued', 'running'].includes(s.body.status)) break;
        await sleep(100);
      }
      await call('sweep-results', 'GET', `/api/v1/sweeps/${r.body.id}/results?format=${Math.random() < 0.5 ? 'csv' : 'json'}`);
    }
    await sleep(500);
  }
}

function stream(id, query, ms) {
  return new Promise((resolve) => {
    const ws = new WebSocket(`ws://${LOOPBACK}:${server.port}/api/v1/runs/${id}/stream${query}`);
    let frames = 0;
    const timer = setTimeout(() => ws.close(), ms);
    ws.on('message', (data) => {
      frames += 1;
      if (frames === 3 && Math.random() < 0.3) ws.send(JSON.stringify({ action: 'pause' }));
      if (frames === 6) ws.send(JSON.stringify({ action: 'resume' }));
    });
    ws.on('unexpected-response', (_req, res) => {
      count(`stream ${res.statusCode}`);
      if (res.statusCode >= 500 && res.statusCode !== 503) failures.push(`stream ${id}: ${res.statusCode}`);
      clearTimeout(timer);
      resolve(frames);
    });
    ws.on('error', () => {});
    ws.on('close', () => {
      clearTimeout(timer);
      count('stream closed');
      resolve(frames);
    });
  });
}

async function streamsLoop(stopAt) {
  while (Date.now() < stopAt) {
    if (paused) { await sleep(200); continue; }
    if (Math.random() < 0.5 && finished.length) {
      await stream(finished[Math.floor(Math.random() * finished.length)], '?since=-1&fields=pose', 3000);
    } else {
      const r = await call('live', 'POST', '/api/v1/runs', { robot: 'snake', realtime_factor: 4, stop: { max_time_s: 4 }, output: { rate_hz: 30 } });
      if (r.status === 201) {
        await sleep(100);
        await stream(r.body.id, Math.random() < 0.5 ? '' : '?encoding=msgpack', 1500);
        await call('stop', 'POST', `/api/v1/runs/${r.body.id}/control`, { action: 'stop' });
      }
    }
  }
}

async function exportsLoop(stopAt) {
  while (Date.now() < stopAt) {
    if (paused) { await sleep(200); continue; }
    await call('export', 'GET', `/api/v1/runs/export?format=${Math.random() < 0.5 ? 'csv' : 'jsonl'}&tag=soak`);
    let cursor = '';
    for (let page = 0; page < 5; ++page) {
      const r = await call('list', 'GET', `/api/v1/runs?limit=20&sort=-created_at${cursor ? `&cursor=${cursor}` : ''}`);
      if (!r.body || !r.body.next_cursor) break;
      cursor = encodeURIComponent(r.body.next_cursor);
    }
    await call('health', 'GET', '/api/v1/health');
    await sleep(300);
  }
}

function rawGarbage() {
  return new Promise((resolve) => {
    const sock = net.connect({ host: LOOPBACK, port: server.port });
    const timer = setTimeout(() => sock.destroy(), 1000);
    sock.on('connect', () => sock.write(pick([
      'GARBAGE\r\n\r\n',
      'GET /api/v1/runs/%FF HTTP/1.1\r\nHost: x\r\n\r\n',
      'POST /api/v1/runs HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\n{',  // a body that never completes
      'GET / HTTP/1.1\r\n',  // headers that never end
    ])));
    sock.on('data', () => {});
    sock.on('error', () => {});
    sock.on('close', () => {
      clearTimeout(timer);
      count('raw');
      resolve();
    });
  });
}
const pick = (xs) => xs[Math.floor(Math.random() * xs.length)];

async function badLoop(stopAt) {
  while (Date.now() < stopAt) {
    if (paused) { await sleep(200); continue; }
    await call('bad', 'POST', '/api/v1/runs', '{"robot": ', { raw: true });
    await call('bad', 'POST', '/api/v1/runs', { robot: 'snake', snake: { links: 1000 }, nope: 1 });
    await call('bad', 'POST', '/api/v1/runs', 'x', { raw: true, headers: { 'content-type': 'text/plain' } });
    await call('bad', 'GET', '/api/v1/runs/01ZZZZZZZZZZZZZZZZZZZZZZZZ');
    await call('bad', 'GET', '/api/v1/runs?sort=nope&limit=-1');
    await call('bad', 'POST', '/api/v1/sweeps', { base: {}, axes: [{ path: 'links', values: [] }] });
    await rawGarbage();
    await sleep(200);
  }
}

async function quietSample() {
  paused = true;
  await sleep(3000);  // in-flight requests end, keep-alive sockets idle
  const s = proc(server.child.pid);
  paused = false;
  return s;
}

async function main() {
  const dir = makeTemp('eelab-soak-');
  let ok = false;
  try {
    server = await startServer({ db: path.join(dir, 'runs.db'), workers: 2, args: ['--stall-timeout-s', '3'] });
    const t0 = Date.now();
    const stopAt = t0 + MINUTES * 60 * 1000;
    const idle = proc(server.child.pid);
    console.log(`soak: ${MINUTES} min, samples every ${SAMPLE_S} s, warm-up ${WARMUP_S} s; bounds: RSS +${MAX_RSS_GROWTH_MIB} MiB, fds +${MAX_FD_GROWTH} after the warm-up`);
    console.log(`soak: idle at start: RSS ${idle.rssMiB.toFixed(1)} MiB, ${idle.fds} fds, ${idle.threads} threads`);
    const loops = [runsLoop, runsLoop, sweepsLoop, streamsLoop, streamsLoop, exportsLoop, badLoop].map((f) => f(stopAt));
    const samples = [];
    let warm = null;
    console.log('   t_s   rss_MiB   fds  threads');
    while (Date.now() < stopAt) {
      await sleep(Math.min(SAMPLE_S * 1000, Math.max(0, stopAt - Date.now())));
      if (server.child.exitCode !== null || server.child.signalCode !== null) {
        failures.push(`the server exited: ${server.child.exitCode ?? server.child.signalCode}\n${server.stderr().slice(-1500)}`);
        break;
      }
      const t = (Date.now() - t0) / 1000;
      let s;
      if (!warm && t >= WARMUP_S) {
        s = await quietSample();
        warm = { t, ...s };
      } else {
        s = proc(server.child.pid);
      }
      samples.push({ t, ...s });
      console.log(`${t.toFixed(0).padStart(6)} ${s.rssMiB.toFixed(1).padStart(9)} ${String(s.fds).padStart(5)} ${String(s.threads).padStart(8)}${warm && warm.t === t ? '  (end of warm-up, quiet)' : ''}`);
    }
    await Promise.all(loops);
    let end = null;
    if (server.child.exitCode === null && server.child.signalCode === null) {
      await sleep(3000);
      end = proc(server.child.pid);
      console.log(`soak: end (quiet): RSS ${end.rssMiB.toFixed(1)} MiB, ${end.fds} fds, ${end.threads} threads; max RSS ${Math.max(...samples.map((s) => s.rssMiB)).toFixed(1)} MiB, max fds ${Math.max(...samples.map((s) => s.fds))}`);
    }
    console.log(`soak: requests: ${Object.entries(counts).sort().map(([k, v]) => `${k}=${v}`).join(' ')}`);
    if (!warm) failures.push('no sample after the warm-up (SOAK_MINUTES too short?)');
    if (warm && end) {
      const drss = end.rssMiB - warm.rssMiB, dfd = end.fds - warm.fds;
      console.log(`soak: growth after the warm-up: RSS ${drss >= 0 ? '+' : ''}${drss.toFixed(1)} MiB (bound ${MAX_RSS_GROWTH_MIB}), fds ${dfd >= 0 ? '+' : ''}${dfd} (bound ${MAX_FD_GROWTH})`);
      if (drss > MAX_RSS_GROWTH_MIB) failures.push(`RSS grew by ${drss.toFixed(1)} MiB after the warm-up (bound ${MAX_RSS_GROWTH_MIB} MiB)`);
      if (dfd > MAX_FD_GROWTH) failures.push(`open files grew by ${dfd} after the warm-up (bound ${MAX_FD_GROWTH})`);
    }
    ok = failures.length === 0;
  } finally {
    if (server) await server.stop({ timeoutMs: 20000 }).catch((e) => failures.push(`stop: ${e.message}`));
    rmTemp(dir);
  }
  if (!ok || failures.length) {
    console.log(`soak: FAILED (${failures.length}):\n  ${failures.slice(0, 20).join('\n  ')}`);
    process.exit(1);
  }
  console.log('soak: ok');
}

await main();
