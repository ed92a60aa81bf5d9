// Integration tests of `eelab serve` (project issue 4), run by `node --test`.
//
// Every suite starts the real server on an ephemeral loopback port with a temporary database,
// and sends its requests through Prism's validating proxy (lib/contract.mjs says how Prism's
// findings become failures):
//   api    - `prism proxy api/openapi.yaml SERVER --errors`: request and response validation;
//   loose  - the same with --validate-request false, for requests the spec itself refuses (the
//            tests first check that `api` refuses them too), so the server's answer to them is
//            still checked against the spec;
//   direct - straight to the server, checked with openapi-backend, only for what Prism cannot
//            carry: malformed JSON (Prism never answers it), paths and methods the spec does not
//            have, static files, and bit-for-bit reads (Prism re-serialises JSON, -0 becomes 0).
// Expected values come from independent sources: `eelab simulate` for results, samples and
// normalized requests; reference filters and sorts written here for lists; the sqlite3 CLI for
// the 10 000-run walk and for integrity checks; js-yaml for openapi.json.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { bitDiff, countNumbers } from './lib/bits.mjs';
import { assertProblem, directClient, loadSpec, prismClient, SpecValidator } from './lib/contract.mjs';
import { parseCsv, csvObjects } from './lib/csv.mjs';
import { closeAgents, request } from './lib/http.mjs';
import {
  EELAB_BIN, REPO, eelabVersion, integrityCheck, makeTemp, rmTemp, simulateCli, skipOnPostgres, sleep, sqliteJson, sqliteWrite,
  startPrism, startServer,
} from './lib/procs.mjs';
import { randomTag, referenceSort, TERMINAL, waitFor, waitRun } from './lib/util.mjs';

const SPEC = loadSpec();
const RUNS = '/api/v1/runs';

// A run that takes minutes: a 2-link snake cannot swim, so it runs to its time limit.
const SLOW = { robot: 'snake', snake: { links: 2 }, stop: { max_time_s: 1000000 }, output: { rate_hz: 0 } };
// A run that takes about a millisecond.
const TINY = { robot: 'rov', stop: { distance_m: 0.01 }, output: { rate_hz: 0 } };

async function stopAndCheck(server, prisms = []) {
  for (const p of prisms) await p?.stop();
  const r = await server.stop({ timeoutMs: 15000 });
  assert.equal(r.code, 0, `eelab serve exit code (signal ${r.signal}) after SIGTERM\n${server.stderr()}`);
  assert.equal(integrityCheck(server.db), 'ok', 'sqlite3 PRAGMA integrity_check');
  return r;
}

async function create(api, body, opts = {}) {
  const r = await api.post(RUNS, body, opts);
  assert.equal(r.status, 201, `POST ${JSON.stringify(body)}: ${r.text.slice(0, 400)}`);
  assert.equal(r.headers.location, `${RUNS}/${r.json.id}`, 'Location');
  return r.json;
}

function numbersInText(text) {
  return (String(text).match(/[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?/g) ?? []).map(Number);
}

// The leaf schema of a dotted request field in the spec (e.g. "snake.links").
function specField(dotted) {
  let s = SPEC.components.schemas.RunRequest;
  for (const part of dotted.split('.')) s = s.properties[part];
  return s;
}

// ------------------------------------------------------------------------------------------------
describe('eelab serve, through Prism', () => {
  let tmp, webRoot, server, prismStrict, prismLoose, api, loose, direct, validator;
  const corpus = { tag: randomTag('corpus'), runs: [] }; // the completed runs of the filter tests

  before(async () => {
    tmp = makeTemp();
    webRoot = path.join(tmp, 'web');
    fs.mkdirSync(path.join(webRoot, 'sub'), { recursive: true });
    fs.writeFileSync(path.join(webRoot, 'index.html'), '<!doctype html><title>eelab</title>index\n');
    fs.writeFileSync(path.join(webRoot, 'app.js'), 'export const x = 1;\n');
    fs.writeFileSync(path.join(webRoot, 'sub', 'page.txt'), 'sub page\n');
    fs.writeFileSync(path.join(tmp, 'secret.txt'), 'TOP-SECRET-OUTSIDE-THE-ROOT\n');
    fs.symlinkSync(path.join(tmp, 'secret.txt'), path.join(webRoot, 'link.txt'));
    validator = await SpecValidator.load();
    server = await startServer({ db: path.join(tmp, 'main.db'), workers: 2, args: ['--web-root', webRoot] });
    [prismStrict, prismLoose] = await Promise.all([
      startPrism({ upstream: server.base }),
      startPrism({ upstream: server.base, validateRequest: false }),
    ]);
    api = prismClient(prismStrict.base);
    loose = prismClient(prismLoose.base);
    direct = directClient(server.base, validator);
  });

  after(async () => {
    await prismStrict?.stop();
    await prismLoose?.stop();
    if (server?.child.exitCode === null) await server.stop().catch(() => {});
    rmTemp(tmp);
  });

  test('meta: health, version, presets and openapi.json agree with independent sources', async () => {
    const h = await api.get('/api/v1/health');
    assert.equal(h.status, 200);
    assert.equal(h.json.status, 'ok');
    assert.equal(h.json.workers, 2);

    const v = await api.get('/api/v1/version');
    const [, cli] = eelabVersion().split(' ');
    assert.equal(`${v.json.release}+${v.json.commit}`, cli, 'GET /version = eelab --version');

    const p = await direct.get('/api/v1/presets');
    await api.get('/api/v1/presets');
    for (const [name, req] of [['snake', {}], ['rov', { robot: 'rov' }]]) {
      const { code, result } = await simulateCli(req, { printRequest: true });
      assert.equal(code, 0);
      assert.deepEqual(bitDiff(p.json[name], result), [], `preset ${name} = eelab simulate --print-request`);
    }

    const o = await api.get('/api/v1/openapi.json');
    assert.deepEqual(o.json, SPEC, 'openapi.json = api/openapi.yaml read by js-yaml (rebuild the server after editing it)');
  });

  test('POST creates snake and ROV runs (201 + Location); polled to completion, result = eelab simulate bit for bit', async (t) => {
    const cases = [
      { name: 'paper snake (defaults)', body: {} },
      { name: 'custom-gait snake in a current, rk45', body: {
        snake: { links: 6, current_m_s: [0.05, -0.02] },
        gait: { pattern: 'custom', profile: [1, 0.8, 0.6, 0.4, 0.2], alpha_deg: 25 },
        stop: { distance_m: 0.5 }, solver: { method: 'rk45' } } },
      { name: 'paper ROV (defaults)', body: { robot: 'rov' } },
      { name: 'ROV, adams, surge thrust, rigid-body Coriolis', body: {
        robot: 'rov', rov: { coriolis: 'rigid_body' }, thrust: { tau: [3000, 0, 0, 0, 0, 0] },
        stop: { distance_m: 2, metric: 'x' }, solver: { method: 'adams' }, output: { rate_hz: 20 } } },
    ];
    const created = [];
    for (const c of cases) {
      const run = await create(api, c.body);
      assert.ok(['queued', 'running'].includes(run.status), `fresh run status ${run.status}`);
      assert.deepEqual(run.request, c.body, 'request as given');
      assert.equal(run.result, null);
      assert.deepEqual(run.links, { self: `${RUNS}/${run.id}`, samples: `${RUNS}/${run.id}/samples` });
      created.push({ ...c, id: run.id, first: run });
    }
    for (const c of created) {
      const done = await waitRun(api, c.id);
      const samplesCsv = path.join(tmp, `cli-${c.id}.csv`);
      const [cli, norm] = await Promise.all([simulateCli(c.body, { samplesCsv }), simulateCli(c.body, { printRequest: true })]);
      assert.equal(cli.code, 0, cli.stderr);
      assert.equal(done.status, cli.result.status, `${c.name}: status`);
      assert.ok(done.started_at && done.finished_at && done.finished_at >= done.started_at, 'timestamps');
      // Bit for bit: read straight from the server (Prism re-serialises numbers: -0 would become 0).
      const raw = await direct.get(`${RUNS}/${c.id}`);
      assert.deepEqual(bitDiff(raw.json.result, cli.result), [], `${c.name}: REST result = eelab simulate`);
      assert.deepEqual(bitDiff(raw.json.normalized_request, norm.result), [], `${c.name}: normalized_request`);
      assert.equal(raw.json.request_hash, cli.result.request_hash);
      t.diagnostic(`${c.name}: ${countNumbers(cli.result)} result numbers identical, status ${done.status}`);

      // Samples: JSON rows = the CLI's CSV, bit for bit; CSV = JSON; every=N keeps r % N == 0 and the last.
      const cliRows = csvObjects(fs.readFileSync(samplesCsv, 'utf8'));
      const sj = await direct.get(`${RUNS}/${c.id}/samples`);
      assert.deepEqual(sj.json.columns, cliRows.header, 'sample columns');
      assert.deepEqual(bitDiff(sj.json.rows, cliRows.rows.map((r) => r.map(Number))), [], `${c.name}: samples = eelab simulate --samples`);
      assert.ok(sj.json.rows.length > 10, `${c.name}: ${sj.json.rows.length} samples`);
      for (const every of [1, 3, 1000, 1000000]) {
        const want = sj.json.rows.filter((_, i, a) => i % every === 0 || i === a.length - 1);
        const j = await api.get(`${RUNS}/${c.id}/samples?every=${every}`);
        assert.equal(j.status, 200);
        assert.equal(j.json.rows.length, want.length, `every=${every} (JSON)`);
        const jd = await direct.get(`${RUNS}/${c.id}/samples?every=${every}`);
        assert.deepEqual(bitDiff(jd.json.rows, want), [], `every=${every} rows`);
        const csv = await api.get(`${RUNS}/${c.id}/samples?format=csv&every=${every}`);
        assert.match(csv.headers['content-type'], /^text\/csv/);
        const [header, ...rows] = parseCsv(csv.text);
        assert.deepEqual(header, sj.json.columns, 'CSV header');
        assert.deepEqual(bitDiff(rows.map((r) => r.map(Number)), want), [], `every=${every} (CSV)`);
      }
      const byAccept = await api.get(`${RUNS}/${c.id}/samples`, { headers: { Accept: 'text/csv' } });
      assert.match(byAccept.headers['content-type'], /^text\/csv/, 'Accept: text/csv selects CSV');
      assert.equal(parseCsv(byAccept.text).length, sj.json.rows.length + 1);
    }
  });

  test('Idempotency-Key: a repeat returns the same run (200), another request with the key is a 409', async () => {
    const key = randomTag('idem');
    const body = { robot: 'rov', stop: { distance_m: 0.05 }, output: { rate_hz: 0 } };
    const first = await create(api, body, { headers: { 'Idempotency-Key': key } });
    const again = await api.post(RUNS, body, { headers: { 'Idempotency-Key': key } });
    assert.equal(again.status, 200, again.text);
    assert.equal(again.json.id, first.id);
    // The same normalized request, written differently (a default spelled out): the same run.
    const same = await api.post(RUNS, { ...body, solver: { method: 'radau' } }, { headers: { 'Idempotency-Key': key } });
    assert.equal(same.status, 200, same.text);
    assert.equal(same.json.id, first.id);
    const other = await api.post(RUNS, { ...body, stop: { distance_m: 0.06 } }, { headers: { 'Idempotency-Key': key } });
    const p = assertProblem(other, 409, 'same key, other request');
    assert.match(p.detail, new RegExp(first.id));
    const fresh = await create(api, body, { headers: { 'Idempotency-Key': `${key}-2` } });
    assert.notEqual(fresh.id, first.id, 'another key makes another run');
    const long = 'k'.repeat(201);
    await api.post(RUNS, body, { headers: { 'Idempotency-Key': long }, refused: true });
    const tooLong = assertProblem(await loose.post(RUNS, body, { headers: { 'Idempotency-Key': long } }), 422);
    assert.equal(tooLong.errors[0].field, 'Idempotency-Key');
    await waitRun(api, first.id);
    await waitRun(api, fresh.id);
  });

  test('list: every filter = a reference filter over the run documents, in the default order', async (t) => {
    const bodies = [
      { snake: { links: 4 }, gait: { pattern: 'lateral' }, stop: { distance_m: 0.2 } },
      { snake: { links: 6 }, gait: { pattern: 'eel' }, stop: { distance_m: 0.2 } },
      { snake: { links: 8 }, gait: { pattern: 'lateral', alpha_deg: 40 }, stop: { distance_m: 0.3 } },
      { gait: { pattern: 'eel' }, stop: { distance_m: 0.3 } },
      { snake: { links: 6 }, gait: { omega_deg_s: 90 }, stop: { distance_m: 0.2 }, solver: { method: 'rk45' } },
      { robot: 'rov', stop: { distance_m: 0.5 }, output: { rate_hz: 0 } },
      { robot: 'rov', thrust: { tau: [4000, 0, 0, 0, 0, 0] }, stop: { distance_m: 0.5 }, output: { rate_hz: 0 } },
      { snake: { links: 2 }, stop: { max_time_s: 2 }, output: { rate_hz: 0 } }, // time_limit, a tiny distance
    ];
    const notes = ['', 'Fig-3 KEYWORD run, with "quotes"\nand a second line', '', 'plain', '', 'keyword in an rov note', '', ''];
    for (const b of bodies) corpus.runs.push((await create(api, b)).id);
    const docs = [];
    for (const [i, id] of corpus.runs.entries()) {
      await waitRun(api, id);
      const tags = [corpus.tag, ...(i % 3 === 0 ? [`${corpus.tag}-third`] : []), ...(i === 4 ? ['Fig-3'] : [])];
      const r = await api.patch(`${RUNS}/${id}`, { tags, note: notes[i] });
      assert.equal(r.status, 200, r.text);
      docs.push(r.json);
    }
    const byCreated = referenceSort('-created_at', (d) => d.created_at);
    const ids = (list) => list.map((d) => d.id);
    // Every query but the second-tag one is restricted to the corpus by its tag.
    const expectList = async (query, pred, what) => {
      const want = docs.filter(pred).sort(byCreated);
      const r = await api.get(query.startsWith('tag=') ? `${RUNS}?${query}` : `${RUNS}?tag=${encodeURIComponent(corpus.tag)}&${query}`);
      assert.equal(r.status, 200, `${what}: ${r.text.slice(0, 300)}`);
      assert.deepEqual(ids(r.json.items), ids(want), `${what}: ${query}`);
      assert.equal(r.json.total, want.length, `${what}: total`);
      assert.equal(r.json.next_cursor, null);
      return want.length;
    };
    const cots = docs.map((d) => d.result.cot).filter((c) => c !== null).sort((a, b) => a - b);
    const energies = docs.map((d) => d.result.energy_j).sort((a, b) => a - b);
    const speeds = docs.map((d) => d.result.mean_speed_m_s).sort((a, b) => a - b);
    const mid = (a) => a[Math.floor(a.length / 2)];
    const res = (d) => d.result;
    const counts = {
      all: await expectList('limit=500', () => true, 'tag'),
      robot: await expectList('robot=rov', (d) => d.robot === 'rov', 'robot'),
      status: await expectList('status=time_limit', (d) => d.status === 'time_limit', 'status'),
      completed: await expectList('status=completed', (d) => d.status === 'completed', 'status'),
      links: await expectList('links=6', (d) => d.normalized_request.snake?.links === 6, 'links'),
      pattern: await expectList('pattern=eel', (d) => d.normalized_request.gait?.pattern === 'eel', 'pattern'),
      cot_max: await expectList(`cot_max=${mid(cots)}`, (d) => res(d).cot !== null && res(d).cot <= mid(cots), 'cot_max'),
      energy: await expectList(`energy_j_min=${mid(energies)}`, (d) => res(d).energy_j >= mid(energies), 'energy_j_min'),
      speed: await expectList(`mean_speed_m_s_min=${mid(speeds)}`, (d) => res(d).mean_speed_m_s >= mid(speeds), 'mean_speed_m_s_min'),
      speedRange: await expectList(`mean_speed_m_s_min=${speeds[1]}&mean_speed_m_s_max=${speeds[speeds.length - 2]}`,
        (d) => res(d).mean_speed_m_s >= speeds[1] && res(d).mean_speed_m_s <= speeds[speeds.length - 2], 'speed range'),
      tag2: await expectList(`tag=${corpus.tag}-third`, (d) => d.tags.includes(`${corpus.tag}-third`), 'second tag'),
      q: await expectList('q=keyword', (d) => /keyword/i.test(d.note) || d.tags.some((x) => /keyword/i.test(x)), 'q in notes'),
      qTag: await expectList('q=fig-3', (d) => /fig-3/i.test(d.note) || d.tags.some((x) => /fig-3/i.test(x)), 'q in tags'),
      // LIKE's wildcards are literal characters in q.
      qPercent: await expectList('q=%25', (d) => d.note.includes('%') || d.tags.some((x) => x.includes('%')), 'q=%'),
      qUnderscore: await expectList('q=_', (d) => d.note.includes('_') || d.tags.some((x) => x.includes('_')), 'q=_'),
      qQuote: await expectList('q=%22quotes%22', (d) => d.note.includes('"quotes"'), 'q with quotes'),
      after: await expectList(`created_after=${encodeURIComponent(docs[2].created_at)}`, (d) => d.created_at > docs[2].created_at, 'created_after'),
      before: await expectList(`created_before=${encodeURIComponent(docs[2].created_at)}`, (d) => d.created_at < docs[2].created_at, 'created_before'),
      combined: await expectList(`robot=snake&cot_max=${mid(cots)}&pattern=lateral`,
        (d) => d.robot === 'snake' && res(d).cot !== null && res(d).cot <= mid(cots) && d.normalized_request.gait.pattern === 'lateral', 'combined'),
      method: await expectList('solver_method=rk45', (d) => d.normalized_request.solver.method === 'rk45', 'solver_method'),
      none: await expectList('cot_min=1e300', () => false, 'empty'),
    };
    t.diagnostic(`matches per filter: ${JSON.stringify(counts)}`);
    assert.ok(counts.robot > 0 && counts.robot < counts.all && counts.cot_max > 0 && counts.cot_max < counts.all, 'filters that select');
    // The summaries carry the result's numbers unchanged.
    const page = await direct.get(`${RUNS}?tag=${corpus.tag}&limit=500`);
    for (const s of page.json.items) {
      const d = docs.find((x) => x.id === s.id);
      assert.deepEqual(bitDiff([s.cot, s.energy_j, s.mean_speed_m_s, s.time_s, s.distance_m],
        [d.result.cot, d.result.energy_j, d.result.mean_speed_m_s, d.result.time_s, d.result.distance_m]), []);
    }
    corpus.docs = docs;
  });

  test('list: sort=-cot, sort=links, sort=id = a reference sort (ties by id, nulls last), paged with the cursor', async () => {
    const docs = corpus.docs;
    for (const [sort, val] of [
      ['-cot', (d) => d.result.cot], ['cot', (d) => d.result.cot], ['links', (d) => d.normalized_request.snake?.links ?? null],
      ['-links', (d) => d.normalized_request.snake?.links ?? null], ['-id', (d) => d.id], ['-energy_j', (d) => d.result.energy_j],
    ]) {
      const want = [...docs].sort(referenceSort(sort, val)).map((d) => d.id);
      const got = [];
      let cursor = null;
      let pages = 0;
      do {
        const r = await api.get(`${RUNS}?tag=${corpus.tag}&sort=${sort}&limit=3${cursor ? `&cursor=${encodeURIComponent(cursor)}` : ''}`);
        assert.equal(r.status, 200, r.text);
        assert.equal(r.json.total, docs.length);
        assert.equal(r.json.limit, 3);
        got.push(...r.json.items.map((s) => s.id));
        cursor = r.json.next_cursor;
        pages += 1;
      } while (cursor && pages < 100);
      assert.deepEqual(got, want, `sort=${sort}`);
    }
    // A cursor belongs to its sort.
    const first = await api.get(`${RUNS}?tag=${corpus.tag}&sort=-cot&limit=2`);
    const wrong = await api.get(`${RUNS}?tag=${corpus.tag}&sort=cot&cursor=${encodeURIComponent(first.json.next_cursor)}`);
    assert.equal(assertProblem(wrong, 422).errors[0].field, 'cursor');
    // The robot filter takes a registered robot (GET /api/v1/robots); anything else is a 422
    // naming the field, the value and the registry's names (the store itself keeps any name).
    const robots = await api.get('/api/v1/robots');
    const names = robots.json.robots.map((r) => r.name);
    assert.ok(names.length >= 2, JSON.stringify(names));
    const unknown = assertProblem(await loose.get(`${RUNS}?robot=auv`), 422).errors[0];
    assert.deepEqual([unknown.field, unknown.value, unknown.limit], ['robot', 'auv', `one of ${names.join(', ')}`]);
  });

  test('export: CSV (one header row, RFC 4180) and JSON Lines, one row per run = total', async () => {
    const docs = corpus.docs;
    const list = await direct.get(`${RUNS}?tag=${corpus.tag}&limit=500`);
    const csv = await api.get(`${RUNS}/export?tag=${corpus.tag}`);
    assert.equal(csv.status, 200);
    assert.match(csv.headers['content-type'], /^text\/csv/);
    const { header, rows, objects } = csvObjects(csv.text);
    assert.equal(rows.length, list.json.total, 'CSV rows = total');
    assert.equal(rows.filter((r) => r.join(',') === header.join(',')).length, 0, 'exactly one header row');
    assert.equal(new Set(header).size, header.length, 'no repeated column');
    for (const k of ['id', 'status', 'robot', 'cot', 'energy_j', 'tags', 'note', 'request.robot']) assert.ok(header.includes(k), `column ${k}`);
    assert.deepEqual(objects.map((o) => o.id), list.json.items.map((s) => s.id), 'CSV order = list order');
    for (const o of objects) {
      const d = docs.find((x) => x.id === o.id);
      assert.equal(o.note, d.note, 'note survives CSV quoting (commas, quotes, line breaks)');
      assert.deepEqual(JSON.parse(o.tags), d.tags);
      assert.equal(o.robot, d.robot);
      assert.equal(o['request.robot'], d.normalized_request.robot);
      if (d.result.cot === null) assert.equal(o.cot, '');
      else assert.deepEqual(bitDiff(Number(o.cot), d.result.cot), [], 'cot text');
      assert.deepEqual(bitDiff(Number(o.energy_j), d.result.energy_j), []);
      if (d.robot === 'snake') assert.equal(Number(o['request.snake.links']), d.normalized_request.snake.links);
      else assert.equal(o['request.snake.links'], '');
    }
    const all = await api.get(`${RUNS}/export?format=csv`);
    const total = (await api.get(RUNS)).json.total;
    assert.equal(parseCsv(all.text).length - 1, total, 'unfiltered CSV rows = total');

    const jl = await api.get(`${RUNS}/export?format=jsonl&tag=${corpus.tag}&sort=-cot`);
    assert.match(jl.headers['content-type'], /^application\/x-ndjson/);
    assert.ok(jl.text.endsWith('\n'));
    const lines = jl.text.slice(0, -1).split('\n').map((l) => JSON.parse(l));
    assert.equal(lines.length, docs.length);
    assert.deepEqual(lines.map((l) => l.id), [...docs].sort(referenceSort('-cot', (d) => d.result.cot)).map((d) => d.id));
    for (const l of lines) {
      const d = docs.find((x) => x.id === l.id);
      assert.deepEqual(bitDiff(l.result, d.result), [], 'jsonl result');
      assert.deepEqual(l.request, d.normalized_request, 'jsonl request (normalized)');
    }
    await api.get(`${RUNS}/export?format=xml`, { refused: true });
    assertProblem(await loose.get(`${RUNS}/export?format=xml`), 422);
    assert.equal(assertProblem(await api.get(`${RUNS}/export?limit=5`), 422).errors[0].field, 'limit');
  });

  test('PATCH sets tags and note; fields not given stay; 404, 400, 415 and 422 as problems', async () => {
    const id = corpus.runs[0];
    const r1 = await api.patch(`${RUNS}/${id}`, { tags: ['b', 'a', 'b'], note: 'first' });
    assert.equal(r1.status, 200);
    assert.deepEqual(r1.json.tags, ['b', 'a'], 'duplicates dropped, order kept');
    const r2 = await api.patch(`${RUNS}/${id}`, { note: 'second' });
    assert.deepEqual(r2.json.tags, ['b', 'a'], 'tags stay');
    assert.equal(r2.json.note, 'second');
    const r3 = await api.patch(`${RUNS}/${id}`, { tags: [] });
    assert.deepEqual(r3.json.tags, []);
    assert.equal(r3.json.note, 'second');
    const g = await api.get(`${RUNS}/${id}`);
    assert.deepEqual([g.json.tags, g.json.note], [[], 'second'], 'committed');
    const restored = corpus.docs.find((d) => d.id === id);
    await api.patch(`${RUNS}/${id}`, { tags: restored.tags, note: restored.note });

    assertProblem(await api.patch(`${RUNS}/no-such-run`, { note: 'x' }), 404);
    for (const bad of [{}, { tags: 'a' }, { tags: [1] }, { note: 5 }, { colour: 'red' }, { tags: ['x'.repeat(65)] },
      { tags: Array.from({ length: 33 }, (_, i) => `t${i}`) }, { tags: ['tab\there'] }, { note: 'n'.repeat(10001) }, [1]]) {
      await api.patch(`${RUNS}/${id}`, bad, { refused: true });
      const p = assertProblem(await loose.patch(`${RUNS}/${id}`, bad), 422, JSON.stringify(bad).slice(0, 80));
      assert.ok(p.errors?.length >= 1, 'the bad field is listed');
    }
    assertProblem(await loose.call('PATCH', `${RUNS}/${id}`, { body: 'note=x', headers: { 'Content-Type': 'text/plain' } }), 415);
    assertProblem(await direct.call('PATCH', `${RUNS}/${id}`, { body: '{"note":', headers: { 'Content-Type': 'application/json' } }), 400);
  });

  test('live session: control (pause, resume, stop) and input changes of a paced run; the stream endpoint wants a WebSocket', async () => {
    const run = await create(api, { gait: { pattern: 'lateral' }, realtime_factor: 1, output: { rate_hz: 20 } });
    await waitRun(api, run.id, (r) => r.status === 'running' && r.progress, { what: 'paced run running' });
    const paused = await api.post(`${RUNS}/${run.id}/control`, { action: 'pause' });
    assert.equal(paused.status, 200, paused.text);
    await waitRun(api, run.id, (r) => r.progress?.paused === true, { timeoutMs: 5000, what: 'paused' });
    assertProblem(await api.post(`${RUNS}/${run.id}/control`, { action: 'pause' }), 409, 'pause twice');
    assert.equal((await api.post(`${RUNS}/${run.id}/control`, { action: 'resume' })).status, 200);
    const ev = await api.patch(`${RUNS}/${run.id}/inputs`, { gait: { alpha_deg: 20 }, blend_s: 0.2 });
    assert.equal(ev.status, 200, ev.text);
    assert.equal(ev.json.event, 'inputs');
    assert.equal(ev.json.gait.alpha_deg, 20);
    await api.patch(`${RUNS}/${run.id}/inputs`, { gait: { alpha_deg: 500 } }, { refused: true });
    assert.equal(assertProblem(await loose.patch(`${RUNS}/${run.id}/inputs`, { gait: { alpha_deg: 500 } }), 422).errors[0].field, 'gait.alpha_deg');
    await api.post(`${RUNS}/${run.id}/control`, { action: 'jump' }, { refused: true });
    assertProblem(await loose.post(`${RUNS}/${run.id}/control`, { action: 'jump' }), 422);
    assertProblem(await api.get(`${RUNS}/${run.id}/stream`), 426, 'plain GET of the stream');
    const ws = await direct.get(`${RUNS}/${run.id}/stream`); // Upgrade is hop-by-hop: Prism drops it
    assert.match(String(ws.headers.upgrade), /websocket/i);
    const stop = await api.post(`${RUNS}/${run.id}/control`, { action: 'stop' });
    assert.equal(stop.status, 200, stop.text);
    const done = await waitRun(api, run.id, undefined, { timeoutMs: 10000 });
    assert.equal(done.status, 'cancelled');
    assert.ok(done.result.input_events.some((e) => e.gait?.alpha_deg === 20), 'the input change is in the result');
    assertProblem(await api.post(`${RUNS}/${run.id}/control`, { action: 'resume' }), 409, 'control of a finished run');
    assertProblem(await api.patch(`${RUNS}/${run.id}/inputs`, { gait: { alpha_deg: 10 } }), 409, 'inputs of a finished run');
  });

  test('DELETE cancels a running and a queued run (200), 409 for finished/unfinished, purges a finished one (204)', async () => {
    const a = await create(api, SLOW);
    const b = await create(api, SLOW);
    await waitRun(api, a.id, (r) => r.status === 'running', { what: 'first slow run running' });
    await waitRun(api, b.id, (r) => r.status === 'running', { what: 'second slow run running' });
    const q = await create(api, SLOW); // both workers busy: this one waits
    assert.equal((await api.get(`${RUNS}/${q.id}`)).json.status, 'queued');
    const h = await api.get('/api/v1/health');
    assert.deepEqual([h.json.running, h.json.queued], [2, 1], 'health counts');

    const dq = await api.delete(`${RUNS}/${q.id}`);
    assert.equal(dq.status, 200, dq.text);
    assert.equal(dq.json.status, 'cancelled', 'a queued run is cancelled at once');
    assert.equal(dq.json.result, null);

    const running = await api.get(`${RUNS}/${a.id}`);
    assert.ok(running.json.progress && running.json.progress.sim_time_s >= 0, 'a running run shows progress');
    assertProblem(await api.get(`${RUNS}/${a.id}/samples`), 409, 'samples of a running run');
    assertProblem(await api.delete(`${RUNS}/${a.id}?purge=true`), 409, 'purge of a running run');
    const da = await api.delete(`${RUNS}/${a.id}`);
    assert.equal(da.status, 200, da.text);
    assert.ok(['running', 'cancelled'].includes(da.json.status));
    assert.equal((await api.delete(`${RUNS}/${b.id}`)).status, 200);
    const ca = await waitRun(api, a.id, undefined, { timeoutMs: 10000, what: 'cancelled run' });
    assert.equal(ca.status, 'cancelled');
    assert.equal(ca.result?.status ?? 'cancelled', 'cancelled');
    await waitRun(api, b.id, undefined, { timeoutMs: 10000 });

    assertProblem(await api.delete(`${RUNS}/${a.id}`), 409, 'cancel of a finished run');
    await api.delete(`${RUNS}/${a.id}?purge=yes`, { refused: true });
    assertProblem(await loose.delete(`${RUNS}/${a.id}?purge=yes`), 422);
    for (const id of [a.id, q.id]) {
      const del = await api.delete(`${RUNS}/${id}?purge=true`);
      assert.equal(del.status, 204, del.text);
      assert.equal(del.text, '');
      assertProblem(await api.get(`${RUNS}/${id}`), 404, 'purged');
      assertProblem(await api.delete(`${RUNS}/${id}?purge=true`), 404, 'purged twice');
    }
  });

  test('204 No Content carries no Content-Length', async () => {
    const run = await create(api, TINY);
    await waitRun(api, run.id);
    const r = await direct.delete(`${RUNS}/${run.id}?purge=true`); // straight: Prism writes its own headers
    assert.equal(r.status, 204);
    assert.equal(r.headers['content-length'], undefined);
  });

  test('samples: 404 unknown run, 422 bad every and format', async () => {
    const id = corpus.runs[1];
    assertProblem(await api.get(`${RUNS}/nope/samples`), 404);
    for (const q of ['every=0', 'every=-1', 'every=1000001', 'every=x', 'every=1.5', 'format=xml', 'format=CSV']) {
      await api.get(`${RUNS}/${id}/samples?${q}`, { refused: true });
      const p = assertProblem(await loose.get(`${RUNS}/${id}/samples?${q}`), 422, q);
      assert.equal(p.errors[0].field, q.split('=')[0]);
    }
    // An empty value: Prism reads it as absent and forwards it; the server refuses an empty every.
    assert.equal(assertProblem(await loose.get(`${RUNS}/${id}/samples?every=`), 422).errors[0].field, 'every');
  });

  test('400: malformed JSON (straight to the server: Prism never answers malformed JSON)', async () => {
    for (const text of ['{"robot": "snake",', '{robot: 1}', '[1, 2', '', 'nul']) {
      const p = assertProblem(await direct.call('POST', RUNS, { body: text, headers: { 'Content-Type': 'application/json' } }), 400, text);
      assert.equal(p.type, '/problems/malformed-json');
    }
  });

  test('404 and 405 (with Allow) as problem documents', async () => {
    assertProblem(await api.get(`${RUNS}/0000000000000000000000000X`), 404);
    assertProblem(await direct.get('/api/v1/nothing-here', { unchecked: true }), 404);
    await api.get('/api/v1/nothing-here', { prism: 'NO_PATH_MATCHED_ERROR' });
    for (const [method, target, allow] of [
      ['PUT', `${RUNS}/abc`, ['DELETE', 'GET', 'PATCH']],
      ['DELETE', RUNS, ['GET', 'POST']],
      ['POST', '/api/v1/health', ['GET']],
      ['PATCH', `${RUNS}/abc/samples`, ['GET']],
    ]) {
      await api.call(method, target, { prism: 'NO_METHOD_MATCHED_ERROR' }); // the spec has no such operation either
      const r = await request(server.base, method, target);
      assertProblem(r, 405, `${method} ${target}`);
      assert.deepEqual(String(r.headers.allow).split(/,\s*/).filter((m) => m !== 'HEAD').sort(), allow, `Allow of ${target}`);
    }
  });

  // POSTs a body with chunked transfer coding straight to the server (Prism would forward it with a
  // Content-Length). A lost answer (a connection reset) is retried, at most twice.
  async function chunked(method, target, body, t) {
    const headers = { 'Content-Type': 'application/json', 'Transfer-Encoding': 'chunked', 'Content-Length': undefined };
    for (let attempt = 1; ; ++attempt) {
      try {
        return await direct.call(method, target, { body, headers, keepAlive: false });
      } catch (e) {
        if (attempt >= 3 || !['EPIPE', 'ECONNRESET'].includes(e.code)) throw e;
        t?.diagnostic(`${method} ${target}: answer lost (${e.code}), retried`);
      }
    }
  }

  test('413: a chunked body over 1 MiB (straight to the server: Prism forwards every body with a Content-Length)', async (t) => {
    const big = JSON.stringify({ robot: 'snake', pad: 'x'.repeat(1100000) });
    assertProblem(await chunked('POST', RUNS, big, t), 413, 'chunked POST');
    assertProblem(await chunked('PATCH', `${RUNS}/${corpus.runs[0]}`, JSON.stringify({ note: 'n'.repeat(1100000) }), t), 413, 'chunked PATCH');
    const under = JSON.stringify({ ...TINY, pad: 'x'.repeat(1000000) }); // under the limit: read, then refused for the field
    assert.equal(assertProblem(await chunked('POST', RUNS, under, t), 422).errors[0].field, 'pad');
  });

  test('413: every one of 30 oversized requests gets its answer', async () => {
    const big = JSON.stringify({ robot: 'snake', pad: 'x'.repeat(1100000) });
    const headers = { 'Content-Type': 'application/json', 'Transfer-Encoding': 'chunked', 'Content-Length': undefined };
    for (let i = 0; i < 30; ++i) assertProblem(await direct.call('POST', RUNS, { body: big, headers, keepAlive: false }), 413, `request ${i}`);
  });

  test('413: a body over 1 MiB with its Content-Length', async () => {
    const big = JSON.stringify({ robot: 'snake', pad: 'x'.repeat(1100000) });
    assertProblem(await loose.call('POST', RUNS, { body: big, headers: { 'Content-Type': 'application/json' } }), 413, 'POST');
    assertProblem(await loose.patch(`${RUNS}/${corpus.runs[0]}`, { note: 'n'.repeat(1100000) }), 413, 'PATCH');
  });

  test('415: a body that is not application/json', async () => {
    for (const ct of ['text/plain', 'application/x-www-form-urlencoded', undefined]) {
      const headers = ct ? { 'Content-Type': ct } : {};
      await api.call('POST', RUNS, { body: '{}', headers, refused: true });
      const p = assertProblem(await loose.call('POST', RUNS, { body: '{}', headers }), 415, String(ct));
      assert.equal(p.type, '/problems/unsupported-media-type');
    }
    const ok = await create(api, TINY, { headers: { 'Content-Type': 'application/json; charset=utf-8' } });
    await waitRun(api, ok.id);
  });

  test('422: every bad field is listed with its value and a limit that agrees with the spec', async () => {
    const body = {
      snake: { links: 1, kp: -1, link_length_m: 0 },
      gait: { alpha_deg: 500, wobble: 1 },
      stop: { distance_m: -4 },
      solver: { method: 'euler', rtol: 1 },
    };
    const refused = await api.post(RUNS, body, { refused: true });
    assert.ok(refused.prismValidation.length >= 5, 'the spec refuses it as well');
    const p = assertProblem(await loose.post(RUNS, body), 422);
    assert.equal(p.type, '/problems/invalid-fields');
    const want = {
      'snake.links': 1, 'snake.kp': -1, 'snake.link_length_m': 0, 'gait.alpha_deg': 500, 'gait.wobble': 1,
      'stop.distance_m': -4, 'solver.method': 'euler', 'solver.rtol': 1,
    };
    assert.deepEqual(Object.fromEntries(p.errors.map((e) => [e.field, e.value])), want, 'every bad field, with its value');
    for (const e of p.errors) {
      assert.ok(typeof e.limit === 'string' && e.limit.length > 0, `${e.field}: a limit`);
      if (e.field === 'gait.wobble') continue;
      const s = specField(e.field);
      if (s.enum) for (const opt of s.enum) assert.ok(e.limit.includes(`"${opt}"`), `${e.field}: limit names ${opt}`);
      const nums = numbersInText(e.limit);
      for (const bound of ['minimum', 'maximum', 'exclusiveMinimum', 'exclusiveMaximum'])
        if (s[bound] !== undefined) assert.ok(nums.includes(s[bound]), `${e.field}: limit "${e.limit}" names the spec's ${bound} ${s[bound]}`);
    }
    for (const e of p.errors) assert.ok(p.detail.includes(e.field), `detail names ${e.field}`);
  });

  test('422: what the spec cannot express, through the strict proxy', async () => {
    const cases = [
      [{ snake: { links: 5 }, gait: { pattern: 'custom', profile: [1, 1] } }, 'gait.profile'],
      [{ robot: 'rov', initial: { pose: [0, 0, 0, 400, 0, 0] } }, 'initial.pose[3]'],
      [{ robot: 'rov', rov: { M: Array.from({ length: 6 }, (_, i) => Array.from({ length: 6 }, (_, j) => (i === j ? -1 : 0))) } }, 'rov.M'],
    ];
    for (const [body, field] of cases) {
      const p = assertProblem(await api.post(RUNS, body), 422, field);
      assert.ok(p.errors.some((e) => e.field === field), `${field} listed: ${JSON.stringify(p.errors)}`);
    }
    for (const [q, field] of [['cot_min=2&cot_max=1', 'cot_min'], ['cursor=abc', 'cursor'], ['colour=red', 'colour'],
      ['created_after=2024-02-30', 'created_after'], ['include=everything', 'include']]) {
      const r = q.startsWith('include') ? await loose.get(`${RUNS}?${q}`) : await api.get(`${RUNS}?${q}`);
      assert.equal(assertProblem(r, 422, q).errors[0].field, field);
    }
  });

  test('static files from --web-root; traversal out of the root is refused', async () => {
    const index = await request(server.base, 'GET', '/');
    assert.equal(index.status, 200);
    assert.match(index.headers['content-type'], /^text\/html/);
    assert.equal(index.text, fs.readFileSync(path.join(webRoot, 'index.html'), 'utf8'));
    const js = await request(server.base, 'GET', '/app.js');
    assert.match(js.headers['content-type'], /^text\/javascript/);
    assert.equal((await request(server.base, 'GET', '/sub/page.txt')).text, 'sub page\n');
    const etag = index.headers.etag;
    assert.ok(etag);
    assert.equal((await request(server.base, 'GET', '/', { headers: { 'If-None-Match': etag } })).status, 304);
    for (const target of ['/../secret.txt', '/sub/../../secret.txt', '/%2e%2e/secret.txt', '/..%2fsecret.txt',
      '/sub/%2E%2E/%2E%2E/secret.txt', '/./../secret.txt', '/link.txt', '/%00', `/${'../'.repeat(8)}etc/passwd`,
      '/sub/..%5c..%5csecret.txt']) {
      const r = await request(server.base, 'GET', target);
      assert.ok(r.status === 404 || r.status === 400, `${target}: ${r.status}`);
      assert.ok(!r.text.includes('TOP-SECRET') && !r.text.includes('root:'), `${target} leaked a file`);
      assertProblem(r, r.status, target);
    }
    const post = await request(server.base, 'POST', '/index.html', { body: 'x' });
    assertProblem(post, 405);
    assert.match(post.headers.allow, /GET/);
    assertProblem(await direct.get('/api/v1/index.html', { unchecked: true }), 404, 'API paths are never static');
  });

  test('SIGTERM: exit 0, and the database passes integrity_check', async () => {
    const r = await stopAndCheck(server, [prismStrict, prismLoose]);
    assert.ok(r.ms < 5000, `stopped in ${r.ms} ms`);
  });
});

// ------------------------------------------------------------------------------------------------
describe('a full queue: --workers 1 --max-queued 1', () => {
  let tmp, server, prism, api;
  before(async () => {
    tmp = makeTemp();
    server = await startServer({ db: path.join(tmp, 'queue.db'), workers: 1, args: ['--max-queued', '1'] });
    prism = await startPrism({ upstream: server.base });
    api = prismClient(prism.base);
  });
  after(async () => {
    await prism?.stop();
    if (server?.child.exitCode === null) await server.stop().catch(() => {});
    rmTemp(tmp);
  });

  test('503 with Retry-After while one run runs and one waits; accepted again once there is room', async () => {
    const a = await create(api, SLOW);
    await waitRun(api, a.id, (r) => r.status === 'running');
    const b = await create(api, SLOW);
    assert.equal((await api.get(`${RUNS}/${b.id}`)).json.status, 'queued');
    const full = await api.post(RUNS, TINY);
    const p = assertProblem(full, 503);
    assert.match(full.headers['retry-after'], /^\d+$/, 'Retry-After in seconds');
    assert.ok(Number(full.headers['retry-after']) >= 1);
    assert.equal(p.type, '/problems/queue-full');
    const listed = await api.get(`${RUNS}?limit=500`);
    assert.equal(listed.json.total, 2, 'the refused request left no run behind');
    assert.equal((await api.delete(`${RUNS}/${b.id}`)).json.status, 'cancelled');
    const c = await create(api, TINY); // room again
    await api.delete(`${RUNS}/${a.id}`);
    assert.equal((await waitRun(api, c.id)).status, 'completed');
  });

  test('SIGTERM: exit 0, integrity ok', async () => {
    await stopAndCheck(server, [prism]);
  });
});

// ------------------------------------------------------------------------------------------------
describe('--auth-token-file: writes need the bearer token', () => {
  let tmp, server, prism, api, direct;
  const token = 'integration-test-token-0123456789';
  before(async () => {
    tmp = makeTemp();
    const file = path.join(tmp, 'token');
    fs.writeFileSync(file, `${token}\n`, { mode: 0o600 });
    server = await startServer({ db: path.join(tmp, 'auth.db'), args: ['--auth-token-file', file] });
    prism = await startPrism({ upstream: server.base });
    api = prismClient(prism.base);
    direct = directClient(server.base, await SpecValidator.load());
  });
  after(async () => {
    await prism?.stop();
    if (server?.child.exitCode === null) await server.stop().catch(() => {});
    rmTemp(tmp);
  });

  test('401 + WWW-Authenticate on POST, PATCH and DELETE without or with a wrong token; reads stay open', async () => {
    const good = { Authorization: `Bearer ${token}` };
    for (const headers of [{}, { Authorization: 'Bearer wrong-token-wrong-token' }, { Authorization: `Bearer ${token}x` }]) {
      const r = await api.post(RUNS, TINY, { headers });
      assertProblem(r, 401, JSON.stringify(headers));
      assert.match(r.headers['www-authenticate'], /^Bearer/);
    }
    // An Authorization that is not a bearer token: Prism refuses it itself (the spec allows none
    // or a bearer token), so the server's own answer is read directly.
    for (const headers of [{ Authorization: token }, { Authorization: `Basic ${token}` }]) {
      await api.post(RUNS, TINY, { headers, prism: 'UNAUTHORIZED' });
      const r = await direct.post(RUNS, TINY, { headers });
      assertProblem(r, 401, JSON.stringify(headers));
      assert.match(r.headers['www-authenticate'], /^Bearer/);
    }
    assert.equal((await api.get(`${RUNS}?limit=5`)).json.total, 0, 'nothing was created');
    const run = await create(api, TINY, { headers: good });
    await waitRun(api, run.id);
    assertProblem(await api.patch(`${RUNS}/${run.id}`, { note: 'x' }), 401);
    assertProblem(await api.delete(`${RUNS}/${run.id}?purge=true`), 401);
    assert.equal((await api.patch(`${RUNS}/${run.id}`, { note: 'x' }, { headers: good })).status, 200);
    for (const target of [`${RUNS}/${run.id}`, RUNS, '/api/v1/health', '/api/v1/presets', `${RUNS}/${run.id}/samples`])
      assert.equal((await api.get(target)).status, 200, `GET ${target} without a token`);
    assert.equal((await api.delete(`${RUNS}/${run.id}?purge=true`, { headers: good })).status, 204);
  });

  test('the bearer scheme is case-insensitive', async () => {
    const r = await direct.post(RUNS, TINY, { headers: { Authorization: `bearer ${token}` } });
    assert.equal(r.status, 201, r.text);
    await waitRun(direct, r.json.id);
  });

  test('SIGTERM: exit 0, integrity ok', async () => {
    await stopAndCheck(server, [prism]);
  });
});

// ------------------------------------------------------------------------------------------------
describe('SIGTERM in the middle of a run', () => {
  let tmp, server, prism;
  after(async () => {
    await prism?.stop();
    if (server?.child.exitCode === null) await server.stop().catch(() => {});
    rmTemp(tmp);
  });

  test('exit 0 within a few seconds; after a restart on the same database the runs read cancelled', async (t) => {
    tmp = makeTemp();
    const db = path.join(tmp, 'stop.db');
    server = await startServer({ db, workers: 1 });
    prism = await startPrism({ upstream: server.base });
    let api = prismClient(prism.base);
    const done = await create(api, TINY);
    await waitRun(api, done.id);
    const running = await create(api, SLOW);
    await waitRun(api, running.id, (r) => r.status === 'running');
    const queued = await create(api, SLOW);
    await sleep(200);
    const stopped = await stopAndCheck(server, [prism]);
    t.diagnostic(`stopped in ${stopped.ms} ms`);
    assert.ok(stopped.ms < 5000, `SIGTERM to exit: ${stopped.ms} ms`);

    server = await startServer({ db, workers: 1 });
    prism = await startPrism({ upstream: server.base });
    api = prismClient(prism.base);
    for (const id of [running.id, queued.id]) {
      const r = await api.get(`${RUNS}/${id}`);
      assert.equal(r.json.status, 'cancelled', `${id} after the restart`);
      assert.ok(r.json.finished_at);
    }
    assert.equal((await api.get(`${RUNS}/${done.id}`)).json.status, 'completed', 'a finished run stays');
    assert.equal((await api.get('/api/v1/health')).json.queued, 0, 'nothing is resumed');
    await stopAndCheck(server, [prism]);
  });

  test('after a crash (SIGKILL) mid-run, the restart marks the unfinished runs cancelled', async () => {
    const db = path.join(tmp, 'crash.db');
    server = await startServer({ db, workers: 1 });
    prism = await startPrism({ upstream: server.base });
    let api = prismClient(prism.base);
    const running = await create(api, SLOW);
    await waitRun(api, running.id, (r) => r.status === 'running');
    const queued = await create(api, SLOW);
    await prism.stop();
    const killed = await server.stop({ signal: 'SIGKILL' });
    assert.equal(killed.signal, 'SIGKILL');
    assert.equal(integrityCheck(db), 'ok', 'integrity after the crash');

    server = await startServer({ db, workers: 1 });
    prism = await startPrism({ upstream: server.base });
    api = prismClient(prism.base);
    for (const id of [running.id, queued.id]) assert.equal((await api.get(`${RUNS}/${id}`)).json.status, 'cancelled', id);
    assert.match(server.stderr(), /2 run\(s\) left unfinished .* marked cancelled/);
    await stopAndCheck(server, [prism]);
  });
});

// ------------------------------------------------------------------------------------------------
describe('pagination over 10 000 runs (seeded with eelab_db_seed)',
  skipOnPostgres('eelab_db_seed writes a SQLite file, and the reference reads it with the sqlite3 CLI'), () => {
  let tmp, server, prism, api, direct, db;
  const SEED = path.join(path.dirname(EELAB_BIN), 'eelab_db_seed');
  const N = 10000;

  before(async () => {
    tmp = makeTemp();
    db = path.join(tmp, 'seeded.db');
    // Seeding 10 000 runs through POST takes over a minute here (each run commits three writes,
    // the workers wait for the last two); the project's seeding tool writes them in seconds.
    const { spawnSync } = await import('node:child_process');
    const s = spawnSync(SEED, ['--runs', String(N), '--db', db, '--skip-layout', '--keep', '--repeat', '1', '--durability', 'normal'],
      { encoding: 'utf8', timeout: 120000 });
    assert.equal(s.status, 0, `${SEED}: ${s.stderr}`);
    server = await startServer({ db, workers: 2 });
    prism = await startPrism({ upstream: server.base });
    api = prismClient(prism.base);
    direct = directClient(server.base, await SpecValidator.load());
    for (let i = 0; i < 10; ++i) await create(api, { ...TINY, stop: { distance_m: 0.01 + i * 0.001 } });
    await waitFor(async () => {
      const h = (await api.get('/api/v1/health')).json;
      return h.queued === 0 && h.running === 0;
    }, { what: 'the seeding runs to finish' });
  });
  after(async () => {
    await prism?.stop();
    if (server?.child.exitCode === null) await server.stop().catch(() => {});
    rmTemp(tmp);
  });

  // The reference: every run as the sqlite3 CLI reads it, sorted here.
  function oracle(where = '1') {
    return sqliteJson(db, `SELECT id, cot, created_at, links FROM runs WHERE ${where}`);
  }

  async function walk(query, limit) {
    const ids = [];
    let cursor = null;
    let total = null;
    let pages = 0;
    do {
      const r = await api.get(`${RUNS}?${query}&limit=${limit}${cursor ? `&cursor=${encodeURIComponent(cursor)}` : ''}`);
      assert.equal(r.status, 200, r.text.slice(0, 300));
      if (total === null) total = r.json.total;
      assert.equal(r.json.total, total, 'total is the same on every page');
      assert.ok(r.json.items.length <= limit);
      if (r.json.next_cursor) assert.equal(r.json.items.length, limit, 'only the last page is short');
      ids.push(...r.json.items.map((s) => s.id));
      cursor = r.json.next_cursor;
      pages += 1;
    } while (cursor && pages < 1000);
    return { ids, total, pages };
  }

  test('sort=-cot, limit=500: the pages concatenated = the reference order, no duplicates, total right', async (t) => {
    const rows = oracle();
    assert.equal(rows.length, N + 10);
    const want = rows.sort(referenceSort('-cot', (r) => r.cot)).map((r) => r.id);
    const t0 = Date.now();
    const got = await walk('sort=-cot', 500);
    t.diagnostic(`${got.pages} pages in ${Date.now() - t0} ms through Prism; ${rows.filter((r) => r.cot === null).length} runs without cot`);
    assert.equal(got.total, want.length);
    assert.equal(new Set(got.ids).size, got.ids.length, 'no duplicates');
    assert.deepEqual(got.ids, want);
  });

  test('default sort (-created_at) with limit=337, and sort=links on snake runs: = the reference order', async () => {
    const all = oracle();
    const a = await walk('', 337);
    assert.deepEqual(a.ids, all.sort(referenceSort('-created_at', (r) => r.created_at)).map((r) => r.id));
    const snakes = oracle("robot = 'snake'");
    const b = await walk('robot=snake&sort=links', 500);
    assert.equal(b.total, snakes.length);
    assert.deepEqual(b.ids, snakes.sort(referenceSort('links', (r) => r.links)).map((r) => r.id));
  });

  test('export over every run: one header row, rows = total; JSON Lines the same', async () => {
    const total = (await api.get(`${RUNS}?limit=1`)).json.total;
    const csv = await api.get(`${RUNS}/export`);
    const records = parseCsv(csv.text);
    assert.equal(records.length - 1, total, 'CSV rows = total');
    const header = records[0].join('\u0000');
    assert.equal(records.filter((r) => r.join('\u0000') === header).length, 1, 'exactly one header row');
    assert.ok(records.every((r) => r.length === records[0].length), 'every row as wide as the header');
    const idCol = records[0].indexOf('id');
    assert.equal(new Set(records.slice(1).map((r) => r[idCol])).size, total, 'each run once');
    const jl = await direct.get(`${RUNS}/export?format=jsonl`);
    assert.equal(jl.text.split('\n').filter(Boolean).length, total);
  });

  // The server keeps written pages while the store has not changed (server/list_page_cache.hpp):
  // a page asked again must show at once whatever was committed since, by this server or by
  // another process writing the file.
  test('a page asked again shows at once what was written since: PATCH, a new run, DELETE, the sqlite3 CLI', async () => {
    const url = `${RUNS}?limit=20`;
    const page = async () => {
      const r = await direct.get(url);
      assert.equal(r.status, 200, r.text.slice(0, 300));
      return r.json;
    };
    const item = (p, id) => p.items.find((i) => i.id === id);
    const p0 = await page();
    assert.deepEqual(await page(), p0, 'the same page while nothing was written');
    const [a, b] = p0.items.map((i) => i.id);

    assert.equal((await api.patch(`${RUNS}/${a}`, { note: 'patched' })).status, 200);
    assert.equal(item(await page(), a).note, 'patched', 'PATCH');

    sqliteWrite(db, `UPDATE runs SET note = 'by another process' WHERE id = '${b}'`);
    assert.equal(item(await page(), b).note, 'by another process', 'a write by another process');

    const made = await create(api, TINY);
    await waitRun(api, made.id);
    const p1 = await page();
    assert.equal(p1.total, p0.total + 1, 'a new run');
    assert.equal(p1.items[0].id, made.id);
    assert.equal(p1.items[0].status, 'completed');

    assert.equal((await api.delete(`${RUNS}/${made.id}?purge=true`)).status, 204);
    const p2 = await page();
    assert.equal(p2.total, p0.total, 'DELETE');
    assert.equal(item(p2, made.id), undefined);
  });

  test('SIGTERM: exit 0, integrity ok', async () => {
    await stopAndCheck(server, [prism]);
    closeAgents();
  });
});
