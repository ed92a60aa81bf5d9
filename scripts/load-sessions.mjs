#!/usr/bin/env node
// Load test of live sessions (loopback only, bounded): N paced sessions at realtime_factor 1,
// each streamed to one WebSocket client at 30 Hz, for D seconds. Reports frame latency
// (client receive time − the server's wall_ms stamp, same clock), how far sessions fall behind
// real time (progress.behind_s), dropped frames, and the server's memory (VmRSS) over time.
//
//   node scripts/load-sessions.mjs [--sessions 200] [--seconds 20] [--bin build/eelab]
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import WebSocket from 'ws';

const arg = (name, def) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : def;
};
const N = Number(arg('sessions', 200)), SECONDS = Number(arg('seconds', 20)), BIN = arg('bin', 'build/eelab');
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'eelab-load-'));
const child = spawn(BIN, ['serve', '--port', '0', '--db', path.join(dir, 'runs.db'), '--workers', '2', '--max-sessions', String(N + 10)],
                    { stdio: ['ignore', 'pipe', 'inherit'] });
const port = await new Promise((res, rej) => {
  let out = '';
  child.stdout.on('data', (d) => {
    out += d;
    const m = /listening on http:\/\/127\.0\.0\.1:(\d+)/.exec(out);
    if (m) res(Number(m[1]));
  });
  child.on('exit', () => rej(new Error('server exited')));
});
const base = `http://127.0.0.1:${port}`;
const rss = () => Number(/VmRSS:\s+(\d+)/.exec(fs.readFileSync(`/proc/${child.pid}/status`, 'utf8'))[1]) / 1024;
const rss0 = rss();

const ids = [];
for (let i = 0; i < N; ++i) {
  const r = await fetch(`${base}/api/v1/runs`, {
    method: 'POST', headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ realtime_factor: 1, stop: { distance_m: 1000, max_time_s: SECONDS + 30 }, gait: { omega_deg_s: 60 } }),
  });
  if (r.status !== 201) throw new Error(`POST ${i}: ${r.status} ${await r.text()}`);
  ids.push((await r.json()).id);
}
const latencies = [];
let frames = 0, dropped = 0, closed = 0;
const sockets = ids.map((id) => {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/api/v1/runs/${id}/stream?rate_hz=30&fields=pose,energy`);
  ws.on('message', (data) => {
    const now = Date.now();
    const m = JSON.parse(data.toString());
    if (m.type === 'state') {
      frames++;
      if (m.wall_ms) latencies.push(now - m.wall_ms);
    } else if (m.type === 'lag') dropped += m.dropped;
  });
  ws.on('close', () => closed++);
  ws.on('error', () => {});
  return ws;
});
const rssSamples = [];
const behind = [];
const t0 = Date.now();
while (Date.now() - t0 < SECONDS * 1000) {
  await new Promise((r) => setTimeout(r, 2000));
  rssSamples.push(rss());
  const sample = await Promise.all(ids.filter((_, i) => i % 20 === 0).map(async (id) => (await (await fetch(`${base}/api/v1/runs/${id}`)).json()).progress?.behind_s ?? 0));
  behind.push(...sample);
}
const q = (arr, p) => {
  const s = [...arr].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor(p * s.length))] : NaN;
};
const runs = await Promise.all(ids.slice(0, 5).map(async (id) => (await fetch(`${base}/api/v1/runs/${id}`)).json()));
const simT = runs.map((r) => r.progress?.sim_time_s ?? 0);
for (const ws of sockets) ws.close();
for (const id of ids) await fetch(`${base}/api/v1/runs/${id}`, { method: 'DELETE' });
child.kill('SIGTERM');
await new Promise((r) => child.on('exit', r));
fs.rmSync(dir, { recursive: true, force: true });
const wall = (Date.now() - t0) / 1000;
console.log(JSON.stringify({
  sessions: N, seconds: SECONDS, frames, frames_per_s: Math.round(frames / SECONDS),
  latency_ms: { p50: q(latencies, 0.5), p99: q(latencies, 0.99), max: q(latencies, 1) },
  behind_s: { p50: q(behind, 0.5), p99: q(behind, 0.99), max: q(behind, 1) },
  sim_time_s_of_5_runs: simT, dropped_frames: dropped, closed_early: closed - 0,
  rss_mb: { start: Math.round(rss0), samples: rssSamples.map(Math.round) }, wall_s: wall,
}, null, 1));
