// Property tests (fast-check) of POST /api/v1/sweeps and POST /api/v1/paper with invalid bodies:
// a sweep is built from valid axes plus exactly one defect (a malformed path, an empty or
// out-of-range value list, a bad range, a duplicated field, too many points, an unknown key,
// a wrong type), placed at a random position. Every answer must be a 4xx problem document that
// conforms to api/openapi.yaml and, where the defect has a field, names it; no invalid request
// may create a sweep or a run; the server stays up and its database is intact.
// Bounded: a fixed number of requests to a loopback server. Reproduce with FUZZ_SEED=<seed>.
import assert from 'node:assert/strict';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import fc from 'fast-check';

import { problemErrors, SpecValidator } from '../integration/lib/contract.mjs';
import { closeAgents, request } from '../integration/lib/http.mjs';
import { integrityCheck, makeTemp, rmTemp, startServer } from '../integration/lib/procs.mjs';

const SEED = Number(process.env.FUZZ_SEED ?? Date.now() % 2147483647);
const COUNTS = { sweeps: 300, paper: 100 };

let tmp, server, validator;

// ---- valid parts -------------------------------------------------------------------------------
const BASE = { robot: 'snake', snake: { links: 3 }, stop: { distance_m: 0.01 }, output: { rate_hz: 0 }, solver: { rtol: 1e-4, atol: 1e-4 } };
const validAxis = fc.oneof(
  fc.record({ path: fc.constant('gait.alpha_deg'), values: fc.uniqueArray(fc.integer({ min: 10, max: 60 }), { minLength: 1, maxLength: 2 }) }),
  fc.record({ path: fc.constant('gait.omega_deg_s'), range: fc.record({ from: fc.constant(60), to: fc.constant(90), count: fc.integer({ min: 1, max: 2 }) }) })
    .map((a) => (a.range.count === 1 ? { path: a.path, range: { from: 60, to: 60, count: 1 } } : a)),
  fc.record({ path: fc.constant('gait.pattern'), values: fc.constantFrom(['lateral'], ['eel'], 'lateral,eel') }),
);
// At most one axis per field (two valid axes on the same field would be a second defect).
const validAxes = fc.uniqueArray(validAxis, { maxLength: 2, selector: (a) => a.path });

// ---- defects: [mutate(body, at), field the problem must name (null: any)] -----------------------
const word = fc.stringMatching(/^[a-z_]{1,10}$/);
const notObject = fc.oneof(fc.integer(), fc.string({ maxLength: 6 }), fc.boolean(), fc.constant([1, 2]));
const axisDefect = (make, field) => ({ make, field });
const defects = fc.oneof(
  // (b[k] = 1 with k = '__proto__' would set the prototype, not a key: defineProperty makes it a key.)
  word.filter((k) => k !== 'base' && k !== 'axes').map((k) => ({ top: (b) => { Object.defineProperty(b, k, { value: 1, enumerable: true }); }, field: k })),
  notObject.map((v) => ({ top: (b) => { b.base = v; }, field: 'base' })),
  fc.oneof(fc.string({ maxLength: 5 }), fc.integer(), fc.constant({ path: 'links' })).map((v) => ({ top: (b) => { b.axes = v; }, field: 'axes' })),
  fc.constant({ top: (b) => { b.axes = []; }, field: 'axes' }),
  notObject.map((v) => axisDefect(() => v, (i) => `axes[${i}]`)),
  fc.constantFrom('', 'gait..alpha_deg', '.links', 'gait.alpha_deg[', 'thrust.tau[x]', 'gait.').map((p) => axisDefect(() => ({ path: p, values: [1] }), (i) => `axes[${i}].path`)),
  fc.constantFrom('gait.alpah_deg', 'snake.lnks', 'solver.rtoll').map((p) => axisDefect(() => ({ path: p, values: [1] }), () => p)),
  fc.constant(axisDefect(() => ({ path: 'gait.delta_deg', values: [] }), (i) => `axes[${i}].values`)),
  // |δ| <= 360 (api/run_request_json.cpp)
  fc.oneof(fc.double({ min: 361, max: 1e6, noNaN: true }), fc.double({ min: -1e6, max: -361, noNaN: true }))
    .map((v) => axisDefect(() => ({ path: 'gait.delta_deg', values: [30, v] }), () => 'gait.delta_deg')),
  fc.constant(axisDefect(() => ({ path: 'gait.delta_deg', range: { from: 10, to: 20, step: 0 } }), () => 'gait.delta_deg')),
  fc.constant(axisDefect(() => ({ path: 'gait.delta_deg', range: { from: 20, to: 10, step: 5 } }), () => 'gait.delta_deg')),
  fc.constant(axisDefect(() => ({ path: 'gait.delta_deg', range: { from: 10, to: 20 } }), (i) => `axes[${i}].range`)),
  fc.constant(axisDefect(() => ({ path: 'gait.delta_deg', values: [1], range: { from: 1, to: 2, step: 1 } }), (i) => `axes[${i}]`)),
  fc.constant(axisDefect(() => ({ path: 'gait.delta_deg', range: { from: 0, to: 1, count: 0 } }), () => 'gait.delta_deg')),
  notObject.filter((v) => typeof v !== 'number').map((v) => axisDefect(() => ({ path: 'gait.delta_deg', range: { from: v, to: 2, step: 1 } }), null)),
  fc.constant(axisDefect(() => ({ path: 'gait.delta_deg', values: [1], vals: 2 }), null)),
  // The same field twice, in two spellings.
  fc.constant({ dup: true, field: 'snake.links' }),
  // More points than the server runs in one sweep (20 000) or the engine accepts (100 000).
  fc.integer({ min: 150, max: 400 }).map((c) => ({ top: (b) => {
    b.axes = [{ path: 'gait.alpha_deg', range: { from: 1, to: 60, count: c } }, { path: 'gait.omega_deg_s', range: { from: 30, to: 120, count: c } }];
  }, field: 'axes' })),
);

function build(axes, defect, at) {
  const body = { base: structuredClone(BASE), axes: structuredClone(axes) };
  if (defect.top) {
    defect.top(body);
    return { body, field: defect.field };
  }
  if (defect.dup) {
    body.axes = body.axes.filter((a) => !/links/.test(a.path));
    body.axes.splice(Math.min(at, body.axes.length), 0, { path: 'links', values: [3] }, { path: 'snake.links', values: [4] });
    return { body, field: defect.field };
  }
  const i = Math.min(at, body.axes.length);
  body.axes.splice(i, 0, defect.make());
  return { body, field: defect.field ? defect.field(i) : null };
}

// ---- checks ------------------------------------------------------------------------------------
function check4xx(method, target, res, field, what) {
  assert.ok(res.status >= 400 && res.status < 500, `${what}: expected a 4xx, got ${res.status} ${res.text.slice(0, 300)}`);
  assert.equal(String(res.headers['content-type']).split(';')[0], 'application/problem+json', `${what}: content-type`);
  assert.deepEqual(problemErrors(res), [], `${what}: problem document`);
  assert.deepEqual(validator.responseErrors(method, target, res), [], `${what}: the answer does not conform to the spec`);
  if (field !== null && field !== undefined) {
    const fields = (res.json.errors ?? []).map((e) => e.field);
    assert.ok(fields.some((f) => f === field || f.startsWith(`${field}.`) || f.startsWith(`${field}[`)),
      `${what}: the problem names ${JSON.stringify(fields)}, not ${field}: ${res.text.slice(0, 300)}`);
  }
}

describe('fuzzing the sweep endpoints with invalid input', () => {
  before(async () => {
    tmp = makeTemp('eelab-sweepfuzz-');
    validator = await SpecValidator.load();
    server = await startServer({ db: path.join(tmp, 'fuzz.db'), workers: 1 });
  });
  after(async () => {
    closeAgents();
    if (server) await server.stop();
    if (tmp) {
      integrityCheck(path.join(tmp, 'fuzz.db'));
      rmTemp(tmp);
    }
  });

  test('POST /api/v1/sweeps: one defect in an otherwise valid sweep -> a 4xx problem naming it', { timeout: 180000 }, async (t) => {
    t.diagnostic(`FUZZ_SEED=${SEED}`);
    await fc.assert(
      fc.asyncProperty(validAxes, defects, fc.nat({ max: 2 }), async (axes, defect, at) => {
        const { body, field } = build(axes, defect, at);
        const res = await request(server.base, 'POST', '/api/v1/sweeps', { json: body });
        check4xx('POST', '/api/v1/sweeps', res, field, JSON.stringify(body).slice(0, 300));
      }),
      { numRuns: COUNTS.sweeps, seed: SEED },
    );
    // Not JSON, the wrong media type.
    let res = await request(server.base, 'POST', '/api/v1/sweeps', { body: '{"axes": [', headers: { 'Content-Type': 'application/json' } });
    check4xx('POST', '/api/v1/sweeps', res, null, 'truncated JSON');
    assert.equal(res.status, 400);
    res = await request(server.base, 'POST', '/api/v1/sweeps', { body: '{}', headers: { 'Content-Type': 'text/plain' } });
    check4xx('POST', '/api/v1/sweeps', res, null, 'text/plain');
    assert.equal(res.status, 415);
  });

  test('POST /api/v1/paper: anything but {"quick": true|false} -> a 4xx problem naming the field', { timeout: 120000 }, async (t) => {
    t.diagnostic(`FUZZ_SEED=${SEED}`);
    const badQuick = fc.oneof(fc.integer(), fc.string({ maxLength: 6 }), fc.constant(null), fc.constant([true]), fc.constant({ v: true }));
    const bodies = fc.oneof(
      badQuick.map((q) => ({ body: { quick: q }, field: 'quick' })),
      word.filter((k) => k !== 'quick').map((k) => ({ body: { quick: true, [k]: 1 }, field: k })),
      fc.oneof(fc.integer(), fc.string({ maxLength: 6 }), fc.constant([1])).map((v) => ({ body: v, field: null })),
    );
    await fc.assert(
      fc.asyncProperty(bodies, async ({ body, field }) => {
        const res = await request(server.base, 'POST', '/api/v1/paper', { json: body });
        check4xx('POST', '/api/v1/paper', res, field, JSON.stringify(body));
      }),
      { numRuns: COUNTS.paper, seed: SEED },
    );
  });

  test('no invalid request created a sweep or a run; the server is up', async () => {
    const sweeps = await request(server.base, 'GET', '/api/v1/sweeps');
    assert.equal(sweeps.status, 200);
    assert.equal(sweeps.json.items.length, 0, JSON.stringify(sweeps.json.items[0] ?? {}).slice(0, 300));
    const runs = await request(server.base, 'GET', '/api/v1/runs?limit=1');
    assert.equal(runs.json.total, 0);
    assert.equal((await request(server.base, 'GET', '/api/v1/health')).status, 200);
  });
});
