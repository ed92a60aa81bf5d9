// GET /metrics (server/metrics.hpp) against the real `eelab serve` on loopback: the text passes
// `promtool check metrics` (Debian's prometheus), and the values follow what the test did —
// runs ended by status, answers by class, WebSocket clients, an active sweep's points, the
// histograms' counts.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { after, before, test } from 'node:test';
import WebSocket from 'ws';

import { makeTemp, ON_POSTGRES, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

let dir, server;
before(async () => {
  dir = makeTemp('eelab-metrics-');
  server = await startServer({ db: path.join(dir, 'm.db'), workers: 1 });
});
after(async () => {
  if (server) await server.stop();
  rmTemp(dir);
});

const post = (p, body) => fetch(`${server.base}${p}`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
async function metrics() {
  const r = await fetch(`${server.base}/metrics`);
  assert.equal(r.status, 200);
  assert.match(r.headers.get('content-type'), /^text\/plain; version=0\.0\.4/);
  return r.text();
}
function value(text, series) {
  const line = text.split('\n').find((l) => l.startsWith(`${series} `));
  assert.ok(line, `no ${series} in\n${text}`);
  return Number(line.slice(series.length + 1));
}
async function waitFinished(id) {
  for (let i = 0; i < 600; ++i) {
    const run = await (await fetch(`${server.base}/api/v1/runs/${id}`)).json();
    if (run.finished_at) return run;
    await sleep(50);
  }
  throw new Error(`run ${id} did not finish`);
}

test('promtool accepts the text, and the values follow the runs, answers, streams and sweeps', async () => {
  const before = await metrics();
  const promtool = spawnSync('promtool', ['check', 'metrics'], { input: before, encoding: 'utf8' });
  assert.equal(promtool.status, 0, `promtool: ${promtool.stdout}${promtool.stderr}`);
  const base = {
    completed: value(before, 'eelab_runs_finished_total{status="completed"}'),
    cancelled: value(before, 'eelab_runs_finished_total{status="cancelled"}'),
    c4: value(before, 'eelab_http_responses_total{code="4xx"}'),
    wall: value(before, 'eelab_run_wall_seconds_count'),
  };

  // Two runs that complete, a slow one cancelled while it runs, and two 404s.
  const ids = [];
  for (const body of [{ robot: 'rov', stop: { distance_m: 0.5 } }, { stop: { distance_m: 0.2 } }]) {
    const r = await post('/api/v1/runs', body);
    assert.equal(r.status, 201);
    ids.push((await r.json()).id);
  }
  for (const id of ids) assert.equal((await waitFinished(id)).status, 'completed');
  const slow = await (await post('/api/v1/runs', { snake: { links: 100 }, stop: { max_time_s: 100 }, realtime_factor: 1 })).json();
  for (let i = 0; i < 2; ++i) assert.equal((await fetch(`${server.base}/api/v1/runs/no-such-run-${i}`)).status, 404);

  // A WebSocket on the paced run: one client while it is open.
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/api/v1/runs/${slow.id}/stream`);
  await new Promise((resolve, reject) => { ws.once('open', resolve); ws.once('error', reject); });
  await sleep(200);
  const during = await metrics();
  assert.equal(value(during, 'eelab_stream_clients'), 1);
  assert.equal(value(during, 'eelab_paced_sessions'), 1);
  ws.close();
  await fetch(`${server.base}/api/v1/runs/${slow.id}`, { method: 'DELETE' });
  assert.equal((await waitFinished(slow.id)).status, 'cancelled');

  // A sweep that stays active: its points appear by state.
  const sweep = await (await post('/api/v1/sweeps', {
    base: { snake: { links: 100 }, stop: { max_time_s: 100 } },
    axes: [{ path: 'gait.alpha_deg', values: [10, 20, 30] }],
  })).json();
  await sleep(300);
  const mid = await metrics();
  assert.equal(value(mid, `eelab_sweep_points{sweep_id="${sweep.id}",state="total"}`), 3);
  assert.ok(value(mid, 'eelab_sweeps_active') >= 1);
  await fetch(`${server.base}/api/v1/sweeps/${sweep.id}`, { method: 'DELETE' });

  for (let i = 0; i < 100 && value(await metrics(), 'eelab_stream_clients') !== 0; ++i) await sleep(50);
  const end = await metrics();
  assert.equal(value(end, 'eelab_stream_clients'), 0);
  assert.equal(value(end, 'eelab_runs_finished_total{status="completed"}') - base.completed, 2);
  assert.equal(value(end, 'eelab_runs_finished_total{status="cancelled"}') - base.cancelled, 1);
  assert.ok(value(end, 'eelab_http_responses_total{code="4xx"}') - base.c4 >= 2);
  // Every run that ended after a simulation was timed: the two completed and the cancelled one.
  assert.equal(value(end, 'eelab_run_wall_seconds_count') - base.wall, 3);
  assert.equal(value(end, 'eelab_store_write_seconds_count'), value(end, 'eelab_run_wall_seconds_count'));
  const check = spawnSync('promtool', ['check', 'metrics'], { input: end, encoding: 'utf8' });
  assert.equal(check.status, 0, `promtool: ${check.stdout}${check.stderr}`);
});

test('deploy/prometheus/prometheus.yml is a valid scrape configuration of /metrics', () => {
  const config = path.join(path.dirname(new URL(import.meta.url).pathname), '../../deploy/prometheus/prometheus.yml');
  const r = spawnSync('promtool', ['check', 'config', config], { encoding: 'utf8' });
  assert.equal(r.status, 0, `${r.stdout}${r.stderr}`);
});

// The run list's kept pages (server/list_page_cache.hpp): on SQLite the same page asked twice is
// read from the store once, and a write in between makes the next one a store read again. The
// PostgreSQL store has no list_version (db/store.hpp), so there every page is read.
test('eelab_list_pages_total: a page asked again comes from the cache until the store changes', async () => {
  const tag = `pages-${process.pid}-${Date.now()}`;
  const r = await post('/api/v1/runs', { robot: 'rov', stop: { distance_m: 0.01 } });
  assert.equal(r.status, 201);
  const { id } = await r.json();
  assert.equal((await waitFinished(id)).status, 'completed');
  const patch = (body) => fetch(`${server.base}/api/v1/runs/${id}`, {
    method: 'PATCH', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body),
  });
  assert.equal((await patch({ tags: [tag] })).status, 200);
  const count = async () => {
    const m = await metrics();
    return { cache: value(m, 'eelab_list_pages_total{source="cache"}'), store: value(m, 'eelab_list_pages_total{source="store"}') };
  };
  const list = async () => {
    const res = await fetch(`${server.base}/api/v1/runs?tag=${tag}`);
    assert.equal(res.status, 200);
    return res.json();
  };
  const c0 = await count();
  const first = await list();
  const second = await list();
  assert.deepEqual(second, first);
  const c1 = await count();
  assert.deepEqual([c1.store - c0.store, c1.cache - c0.cache], ON_POSTGRES ? [2, 0] : [1, 1],
    'one read, one answer from the cache (SQLite); two reads (PostgreSQL)');
  assert.equal((await patch({ note: 'changed' })).status, 200);
  assert.equal((await list()).items[0].note, 'changed');
  const c2 = await count();
  assert.deepEqual([c2.store - c1.store, c2.cache - c1.cache], [1, 0], 'read from the store after the write');
});
