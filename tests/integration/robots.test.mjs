// GET /api/v1/robots (api/robot_registry.hpp) against the real server, through Prism's validating
// proxy and checked directly against api/openapi.yaml: one entry per preset, each field's default
// the preset's value at its path, and a value past a field's maximum refused by POST /runs with a
// 422 naming that field.
import assert from 'node:assert/strict';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { assertProblem, directClient, prismClient, SpecValidator } from './lib/contract.mjs';
import { closeAgents } from './lib/http.mjs';
import { makeTemp, rmTemp, startPrism, startServer } from './lib/procs.mjs';

// The value at a dotted request path ("snake.current_m_s[0]").
function at(obj, dotted) {
  let cur = obj;
  for (const t of dotted.replace(/\[(\d+)\]/g, '.$1').split('.')) cur = cur?.[t];
  return cur;
}
function setAt(obj, dotted, value) {
  const parts = dotted.replace(/\[(\d+)\]/g, '.$1').split('.');
  let cur = obj;
  for (const t of parts.slice(0, -1)) cur = cur[t];
  cur[parts.at(-1)] = value;
}

describe('GET /api/v1/robots', () => {
  let tmp, server, prism, api, direct;
  before(async () => {
    tmp = makeTemp();
    server = await startServer({ db: path.join(tmp, 'robots.db'), workers: 1 });
    prism = await startPrism({ upstream: server.base });
    api = prismClient(prism.base);
    direct = directClient(server.base, await SpecValidator.load());
  });
  after(async () => {
    await prism?.stop();
    if (server?.child.exitCode === null) await server.stop().catch(() => {});
    await closeAgents();
    rmTemp(tmp);
  });

  test('one entry per preset, the defaults are the presets\', the limits are the parser\'s', async () => {
    const r = await api.get('/api/v1/robots');
    assert.equal(r.status, 200);
    const d = await direct.get('/api/v1/robots');
    assert.deepEqual(d.json, r.json, 'the same document through Prism and directly');
    const presets = (await direct.get('/api/v1/presets')).json;
    assert.deepEqual(r.json.robots.map((x) => x.name).sort(), Object.keys(presets).sort());
    for (const robot of r.json.robots) {
      const preset = presets[robot.name];
      assert.equal(preset.robot, robot.name);
      for (const s of robot.sections) assert.ok(s in preset, `${robot.name}: section ${s} in its preset`);
      assert.equal(preset.stop.metric, robot.default_metric);
      for (const f of robot.fields) {
        if (!f.when) assert.deepEqual(f.default, at(preset, f.path), `${robot.name} ${f.path}: default = preset`);
        if (f.when || typeof f.maximum !== 'number') continue;
        // Past the maximum (of the first element for a vector): the server's 422 names the field.
        const field = f.type === 'vector' ? `${f.path}[0]` : f.path;
        const body = structuredClone(preset);
        body.output.rate_hz = 0;
        setAt(body, field, f.type === 'integer' ? Math.floor(f.maximum) + 1 : f.maximum + 1);
        const res = await direct.post('/api/v1/runs', body);
        assertProblem(res, 422);
        assert.ok(res.json.errors.some((e) => e.field === field), `${robot.name} ${field}: ${res.text.slice(0, 300)}`);
      }
    }
  });

  test("the dashboard hints (symbol, sweep, base, live) lie inside each field's own limits", async () => {
    const { robots } = (await direct.get('/api/v1/robots')).json;
    const inside = (f, v, what) => {
      if (typeof f.minimum === 'number') assert.ok(f.exclusive_minimum ? v > f.minimum : v >= f.minimum, `${what} ${v} >= ${f.minimum}`);
      if (typeof f.maximum === 'number') assert.ok(f.exclusive_maximum ? v < f.maximum : v <= f.maximum, `${what} ${v} <= ${f.maximum}`);
    };
    const ids = new Set();
    let sliders = 0, axes = 0;
    for (const robot of robots) {
      for (const f of robot.fields) {
        const n = f.type === 'vector' ? f.parts.length : 1;
        const each = (v) => (f.type === 'vector' ? (assert.equal(v.length, n, `${f.path}: one per element`), v) : [v]);
        if (f.symbol !== undefined) each(f.symbol).forEach((x) => assert.equal(typeof x, 'string'));
        if (f.sweep !== undefined) {
          for (const s of each(f.sweep).filter(Boolean)) {
            axes++;
            const what = `${robot.name} ${f.path} sweep`;
            if ('list' in s) {
              for (const v of s.list.split(',').map((x) => x.trim())) {
                if (f.type === 'choice') assert.ok(f.choices.some((c) => c.value === v), `${what}: ${v} is a choice`);
                else inside(f, Number(v), what);
              }
            } else {
              inside(f, s.from, what); inside(f, s.to, what);
              assert.ok(Number.isInteger(s.count) && s.count >= 2, `${what}: count`);
            }
          }
        }
        if (f.base !== undefined && f.base !== true) for (const c of f.base.choices) assert.ok(f.choices.some((x) => x.value === c), `${f.path} base ${c}`);
        if (f.live !== undefined) {
          for (const l of each(f.live).filter(Boolean)) {
            sliders++;
            inside(f, l.min, `${f.path} slider`); inside(f, l.max, `${f.path} slider`);
            assert.ok(l.step > 0 && l.min < l.max, `${f.path} slider range`);
            assert.ok(!ids.has(l.id), `slider id ${l.id} is unique`);
            ids.add(l.id);
          }
        }
      }
    }
    // The snake's four gait sliders and the ROV's τx; the sweep form's axes.
    assert.deepEqual([...ids].sort(), ['alpha', 'delta', 'gamma', 'omega', 'taux']);
    assert.ok(sliders === 5 && axes >= 10, `${sliders} sliders, ${axes} axes`);
  });
});
