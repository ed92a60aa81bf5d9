// Live sessions and the WebSocket stream (GET /api/v1/runs/{id}/stream), against the real
// `eelab serve` on loopback with a temporary database. Expected values come from the server's
// own stored record (samples, result) or from wall-clock arithmetic with the tolerance stated.
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import path from 'node:path';
import WebSocket from 'ws';

import { makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

let server, dir;

before(async () => {
  dir = makeTemp('eelab-stream-');
  server = await startServer({ db: path.join(dir, 'runs.db'), workers: 2, args: ['--stall-timeout-s', '3'] });
});
after(async () => {
  if (server) await server.stop();
  rmTemp(dir);
});

async function post(body) {
  const r = await fetch(`${server.base}/api/v1/runs`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
  assert.equal(r.status, 201, await r.clone().text());
  return r.json();
}
async function getRun(id) {
  return (await fetch(`${server.base}/api/v1/runs/${id}`)).json();
}
async function waitDone(id, ms = 60000) {
  const t0 = Date.now();
  for (;;) {
    const run = await getRun(id);
    if (!['queued', 'running'].includes(run.status)) return run;
    if (Date.now() - t0 > ms) throw new Error(`run ${id} still ${run.status}`);
    await sleep(50);
  }
}
async function waitRunning(id) {
  for (let i = 0; i < 400; ++i) {
    const run = await getRun(id);
    if (run.status === 'running') return run;
    await sleep(10);
  }
  throw new Error(`run ${id} never ran`);
}
async function control(id, action) {
  const r = await fetch(`${server.base}/api/v1/runs/${id}/control`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ action }) });
  return { status: r.status, body: await r.json() };
}

// Collects every message of a stream until it closes; `onMessage` may act on them.
function stream(id, query = '', onMessage = () => {}) {
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/api/v1/runs/${id}/stream${query}`);
  const messages = [];
  const done = new Promise((resolve, reject) => {
    ws.on('message', (data, binary) => {
      const m = binary ? data : JSON.parse(data.toString());
      messages.push(m);
      onMessage(m, ws);
    });
    ws.on('close', (code, reason) => resolve({ code, reason: reason.toString(), messages }));
    ws.on('error', reject);
  });
  return { ws, messages, done };
}
const states = (ms) => ms.filter((m) => m.type === 'state');

describe('stream', () => {
  test('seq increases, energy equals the stored samples, summary equals the stored result', async () => {
    const run = await post({ realtime_factor: 8, stop: { distance_m: 1.5 }, output: { rate_hz: 50 } });
    await waitRunning(run.id);
    const { messages, code } = await stream(run.id, '?rate_hz=240&since=-1').done;
    assert.equal(code, 1000);
    assert.equal(messages[0].type, 'hello');
    assert.equal(messages[0].links, 10);
    const st = states(messages);
    assert.ok(st.length > 20, `only ${st.length} state frames`);
    for (let i = 1; i < st.length; ++i) assert.ok(st[i].seq > st[i - 1].seq, `seq ${st[i].seq} after ${st[i - 1].seq}`);
    // With since=-1 and rate_hz above the run's output rate, every sample arrives: seq 0..N-1.
    st.forEach((f, i) => assert.equal(f.seq, i));
    const samples = await (await fetch(`${server.base}/api/v1/runs/${run.id}/samples`)).json();
    const e = samples.columns.indexOf('energy_j');
    assert.equal(st.length, samples.rows.length);
    st.forEach((f, i) => assert.equal(f.energy_j, samples.rows[i][e], `energy at seq ${i}`));
    const summary = messages.find((m) => m.type === 'summary');
    const stored = await getRun(run.id);
    assert.deepStrictEqual(summary.result, stored.result);
    assert.equal(messages.at(-1).type, 'summary');
    // Snake frames carry the link positions for drawing.
    assert.equal(st[0].links.length, 10);
  });

  test('a paced run takes sim time / realtime_factor in wall time, with a client that never reads', async () => {
    const run = await post({ realtime_factor: 4, stop: { distance_m: 2.2 } });
    await waitRunning(run.id);
    const t0 = Date.now();
    const stalled = new WebSocket(`ws://127.0.0.1:${server.port}/api/v1/runs/${run.id}/stream?rate_hz=240&fields=links`);
    stalled.on('open', () => stalled._socket.pause()); // never reads again
    stalled.on('error', () => {});
    const reader = stream(run.id, '?rate_hz=30');
    const { messages } = await reader.done;
    const wall = (Date.now() - t0) / 1000;
    const result = messages.find((m) => m.type === 'summary').result;
    const expected = result.time_s / 4;
    // Tolerance 10 % (the issue's), measured from when the run was seen running.
    assert.ok(Math.abs(wall - expected) <= 0.1 * expected, `wall ${wall} s, expected ${expected} s`);
    const st = states(messages);
    for (let i = 1; i < st.length; ++i) assert.ok(st[i].seq > st[i - 1].seq);
    // 30 Hz decimation of a 50 Hz run: about 25 frames per sim second (every other sample, at most 30).
    assert.ok(st.length <= 30 * result.time_s + 3, `${st.length} frames over ${result.time_s} s`);
    stalled.terminate();
  });

  test('pause and resume shift the end by the paused time', async () => {
    const run = await post({ realtime_factor: 4, stop: { distance_m: 2 } });
    await waitRunning(run.id);
    const t0 = Date.now();
    const s = stream(run.id, '?rate_hz=10');
    await sleep(300);
    assert.equal((await control(run.id, 'pause')).status, 200);
    const paused = await getRun(run.id);
    assert.equal(paused.progress.paused, true);
    await sleep(1000);
    assert.equal((await control(run.id, 'pause')).status, 409); // already paused
    assert.equal((await control(run.id, 'resume')).status, 200);
    const { messages } = await s.done;
    const wall = (Date.now() - t0) / 1000;
    const result = messages.find((m) => m.type === 'summary').result;
    const expected = result.time_s / 4 + 1.0; // paused for 1 s
    assert.ok(Math.abs(wall - expected) <= 0.1 * expected + 0.1, `wall ${wall} s, expected ${expected} s`);
    const evs = messages.filter((m) => m.type === 'event').map((m) => m.event);
    assert.ok(evs.includes('pause') && evs.includes('resume'), JSON.stringify(evs));
  });

  test('rate changes a paced session\'s speed with no jump in simulated time; bad rates are refused', async () => {
    // At 1x for ~0.8 s, then 8x to the end. The frames carry wall_ms: the slope of t against
    // wall time is the rate (tolerance: a factor 2 around 1 and 8, wide for a loaded machine).
    const run = await post({ realtime_factor: 1, stop: { distance_m: 1.2 } });
    await waitRunning(run.id);
    const s = stream(run.id, '?rate_hz=20');
    await sleep(800);
    const set = async (body) => {
      const r = await fetch(`${server.base}/api/v1/runs/${run.id}/control`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
      return { status: r.status, body: await r.json() };
    };
    assert.equal((await set({ action: 'rate' })).status, 422); // realtime_factor required
    assert.equal((await set({ action: 'rate', realtime_factor: 0 })).status, 422);
    assert.equal((await set({ action: 'rate', realtime_factor: 5000 })).status, 422);
    assert.equal((await set({ action: 'pause', realtime_factor: 2 })).status, 422); // only with rate
    const ok = await set({ action: 'rate', realtime_factor: 8 });
    assert.equal(ok.status, 200, JSON.stringify(ok.body));
    const { messages } = await s.done;
    const ev = messages.find((m) => m.type === 'event' && m.event === 'rate');
    assert.ok(ev, 'a rate event');
    assert.equal(ev.realtime_factor, 8);
    const st = states(messages).filter((f) => !f.replayed && typeof f.wall_ms === 'number');
    const slope = (fs) => (fs.at(-1).t - fs[0].t) / ((fs.at(-1).wall_ms - fs[0].wall_ms) / 1000);
    const before = st.filter((f) => f.t < ev.t_s - 0.1), after = st.filter((f) => f.t > ev.t_s + 0.3);
    assert.ok(before.length > 5 && after.length > 5, `${before.length} frames before, ${after.length} after`);
    const r1 = slope(before), r8 = slope(after);
    assert.ok(r1 > 0.5 && r1 < 2, `rate before ${r1}`);
    assert.ok(r8 > 4 && r8 < 16, `rate after ${r8}`);
    // Continuity: at 20 Hz no gap between frames is much more than 1/20 s of simulated time.
    for (let i = 1; i < st.length; ++i) assert.ok(st[i].t - st[i - 1].t < 0.2, `jump ${st[i - 1].t} -> ${st[i].t}`);
    // An unpaced run has no rate; neither has a finished one.
    assert.equal((await set({ action: 'rate', realtime_factor: 2 })).status, 409);
  });

  test('a gait change mid-run shows in the frames and the stored events, and replays', async () => {
    const request = { realtime_factor: 6, stop: { distance_m: 2 } };
    const run = await post(request);
    await waitRunning(run.id);
    let changed = false;
    const s = stream(run.id, '?rate_hz=50', (m, ws) => {
      if (m.type === 'state' && m.t > 0.5 && !changed) {
        changed = true;
        ws.send(JSON.stringify({ inputs: { gait: { alpha_deg: 45 }, blend_s: 0.3 } }));
      }
    });
    const { messages } = await s.done;
    const ev = messages.find((m) => m.type === 'event' && m.event === 'inputs');
    assert.ok(ev, 'no inputs event');
    assert.equal(ev.gait.alpha_deg, 45);
    const stored = await getRun(run.id);
    assert.equal(stored.result.input_events.length, 1);
    assert.equal(stored.result.input_events[0].gait.alpha_deg, 45);
    assert.equal(stored.result.input_events[0].t_s, ev.t_s);
    // The joint amplitude grows after the change: max |φ| over the frames after the blend.
    const st = states(messages);
    const amp = (fs) => Math.max(...fs.flatMap((f) => f.joints_deg.map(Math.abs)));
    const beforeAmp = amp(st.filter((f) => f.t < ev.t_s));
    const afterAmp = amp(st.filter((f) => f.t > ev.t_s + 1.0));
    assert.ok(afterAmp > beforeAmp * 1.2, `amplitude ${beforeAmp} -> ${afterAmp}`);
    // Replaying the request with the recorded events gives the same result (no pacing).
    const replay = await post({ ...stored.normalized_request, events: stored.result.input_events });
    const done = await waitDone(replay.id);
    assert.equal(done.result.energy_j, stored.result.energy_j);
    assert.equal(done.result.time_s, stored.result.time_s);
  });

  test('reconnect with since misses no sequence number; a late subscriber gets the summary', async () => {
    const run = await post({ realtime_factor: 4, stop: { distance_m: 1.5 } });
    await waitRunning(run.id);
    const first = stream(run.id, '?rate_hz=240');
    await sleep(400);
    first.ws.close();
    await first.done;
    const got = states(first.messages);
    assert.ok(got.length > 0);
    const last = got.at(-1).seq;
    const second = await stream(run.id, `?rate_hz=240&since=${last}`).done;
    const more = states(second.messages);
    assert.equal(more[0].seq, last + 1, 'the first frame after reconnecting follows the last one seen');
    for (let i = 1; i < more.length; ++i) assert.equal(more[i].seq, more[i - 1].seq + 1);
    // After the end: hello + summary (and, with since, the stored samples after it).
    const late = await stream(run.id).done;
    assert.deepEqual(late.messages.map((m) => m.type), ['hello', 'summary']);
    const lateSince = await stream(run.id, '?since=10').done;
    assert.equal(states(lateSince.messages)[0].seq, 11);
  });

  test('msgpack encoding and field selection', async () => {
    const run = await post({ realtime_factor: 8, stop: { distance_m: 0.5 } });
    await waitRunning(run.id);
    const { messages } = await stream(run.id, '?encoding=msgpack&fields=energy').done;
    assert.ok(messages.length > 2);
    assert.ok(Buffer.isBuffer(messages[0])); // binary frames
    const r = await fetch(`${server.base}/api/v1/runs/${run.id}/stream?rate_hz=999`);
    assert.equal(r.status, 426); // not an upgrade
  });

  test('bad stream parameters are refused before the upgrade', async () => {
    const run = await post({ stop: { distance_m: 0.1 } });
    await waitDone(run.id);
    await new Promise((resolve) => {
      const ws = new WebSocket(`ws://127.0.0.1:${server.port}/api/v1/runs/${run.id}/stream?rate_hz=999`);
      ws.on('unexpected-response', (req, res) => {
        assert.equal(res.statusCode, 422);
        resolve();
      });
      ws.on('error', () => {});
    });
  });
});
