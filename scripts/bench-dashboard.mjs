#!/usr/bin/env node
// Benchmark of the dashboard's Runs view (web/js/runs.js) over a large run store, in real
// Chromium, loopback only and bounded in time. Speed is measured here, never asserted in a test.
//
//   node scripts/bench-dashboard.mjs [--runs 100000] [--repeat 7] [--db FILE [--reuse]]
//        [--seed-bin PATH] [--bin build/eelab] [--web-root web] [--timeout 600] [--json FILE]
//
// 1. Seeds a temporary database with eelab_db_seed (build-bench/, build/ or build-db/, or
//    --seed-bin; `--durability normal --skip-layout`, so seeding 100 000 runs takes ~1.5 min).
//    --db FILE seeds into FILE and keeps it; --db FILE --reuse uses an existing seeded FILE
//    (the server marks the runs the seed left queued/running as cancelled on its first start).
// 2. Starts `eelab serve --port 0 --host 127.0.0.1 --db FILE --web-root web`.
// 3. In Chromium (Debian's /usr/bin/chromium through @playwright/test) times, with
//    performance.now() in the page, each operation of the Runs view from its trigger (navigation,
//    click, change) until the rows are in the DOM and until the next frame after that:
//    first render (cold: a new browser context loading /#/runs; warm: #/new -> #/runs in the
//    loaded app), next page (cursor), sort by COT (header click: ascending, then descending),
//    filters (robot = snake by its select, then a COT range by Apply), the free-text search "ke"
//    and its next page, and the same sort and next page with the robot + COT filter on. Every
//    operation runs once as a warm-up (reported apart), then
//    --repeat times. The /api/v1/runs?... URLs the page fetched are then fetched again from Node
//    (fetch + JSON parse), so the ratio browser / API shows what the browser adds.
// 4. Prints Markdown tables (median, min, max in ms) and the machine load (`uptime`).
//
// Everything is bounded by --timeout seconds (default 600); the server, the browser and the
// temporary files are removed at the end, on error, on timeout and on Ctrl-C.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from '@playwright/test';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const USAGE = `usage: node scripts/bench-dashboard.mjs [--runs N] [--repeat N] [--db FILE] [--reuse]
       [--seed-bin PATH] [--bin PATH] [--web-root DIR] [--timeout S] [--json FILE]

  --runs N        runs to seed (100000)
  --repeat N      timed repetitions of each operation, after one warm-up (7)
  --db FILE       seed into FILE and keep it (default: a temporary file, removed at the end)
  --reuse         with --db: use the existing seeded FILE, do not seed
  --seed-bin PATH eelab_db_seed (build-bench/, build/ or build-db/eelab_db_seed, the first found)
  --bin PATH      eelab (build/eelab)
  --web-root DIR  dashboard files (web)
  --timeout S     total time limit in seconds (600)
  --json FILE     also write every sample as JSON`;

// --- arguments -----------------------------------------------------------------------------------
const opts = { runs: 100000, repeat: 7, db: null, reuse: false, seedBin: null, bin: 'build/eelab', webRoot: 'web', timeout: 600, json: null };
{
  const a = process.argv.slice(2);
  const value = (i) => {
    if (i + 1 >= a.length) { console.error(`${a[i]} needs a value\n${USAGE}`); process.exit(2); }
    return a[i + 1];
  };
  const positive = (name, v) => {
    const n = Number(v);
    if (!Number.isInteger(n) || n < 1) { console.error(`${name} must be a positive integer (got ${v})`); process.exit(2); }
    return n;
  };
  for (let i = 0; i < a.length; ++i) {
    switch (a[i]) {
      case '--runs': opts.runs = positive('--runs', value(i)); ++i; break;
      case '--repeat': opts.repeat = positive('--repeat', value(i)); ++i; break;
      case '--db': opts.db = path.resolve(value(i)); ++i; break;
      case '--reuse': opts.reuse = true; break;
      case '--seed-bin': opts.seedBin = value(i); ++i; break;
      case '--bin': opts.bin = value(i); ++i; break;
      case '--web-root': opts.webRoot = value(i); ++i; break;
      case '--timeout': opts.timeout = positive('--timeout', value(i)); ++i; break;
      case '--json': opts.json = path.resolve(value(i)); ++i; break;
      case '-h': case '--help': console.log(USAGE); process.exit(0); break;
      default: console.error(`unknown argument ${a[i]}\n${USAGE}`); process.exit(2);
    }
  }
  if (opts.reuse && !opts.db) { console.error('--reuse needs --db FILE'); process.exit(2); }
  if (opts.reuse && !fs.existsSync(opts.db)) { console.error(`--reuse: ${opts.db} does not exist`); process.exit(2); }
}
const fromRoot = (p) => (path.isAbsolute(p) ? p : path.join(ROOT, p));
const BIN = fromRoot(opts.bin), WEB = fromRoot(opts.webRoot);
const SEED_BIN = opts.seedBin ? fromRoot(opts.seedBin)
  : ['build-bench', 'build', 'build-db'].map((d) => path.join(ROOT, d, 'eelab_db_seed')).find((p) => fs.existsSync(p));
for (const [what, p] of [['eelab', BIN], ['web root', WEB]]) if (!fs.existsSync(p)) { console.error(`${what} not found: ${p}`); process.exit(2); }
if (!opts.reuse && !SEED_BIN) { console.error('eelab_db_seed not found in build-bench/, build/ or build-db/ (give --seed-bin)'); process.exit(2); }

// --- resources and their cleanup -------------------------------------------------------------------
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'eelab-bench-dash-'));
const DB = opts.db ?? path.join(tmp, 'runs.db');
let seeder = null, server = null, browser = null, cleaning = null;
const log = (...m) => console.error(`[${((performance.now()) / 1000).toFixed(1)} s]`, ...m);

function killChild(child, name) {
  if (!child || child.exitCode !== null || child.signalCode !== null) return Promise.resolve();
  return new Promise((resolve) => {
    const hard = setTimeout(() => { log(`${name} did not stop on SIGTERM: SIGKILL`); child.kill('SIGKILL'); }, 5000);
    child.once('exit', () => { clearTimeout(hard); resolve(); });
    child.kill('SIGTERM');
  });
}
function cleanup() {
  cleaning ??= (async () => {
    if (browser) await Promise.race([browser.close().catch(() => {}), new Promise((r) => setTimeout(r, 5000))]);
    await killChild(server, 'eelab serve');
    await killChild(seeder, 'eelab_db_seed');
    fs.rmSync(tmp, { recursive: true, force: true });
  })();
  return cleaning;
}
let stopping = false;
async function fail(msg, code = 1) {
  // Once stopping, the errors the cleanup itself causes (the seed or the browser killed) are not news.
  if (stopping) return new Promise(() => {});
  stopping = true;
  console.error(`bench-dashboard: ${msg}`);
  await cleanup();
  process.exit(code);
}
const deadline = setTimeout(() => fail(`total time limit of ${opts.timeout} s reached`, 124), opts.timeout * 1000);
for (const sig of ['SIGINT', 'SIGTERM', 'SIGHUP']) process.on(sig, () => fail(`${sig}: stopped`, 130));
process.on('unhandledRejection', (e) => fail(e?.stack || String(e)));

// --- helpers -------------------------------------------------------------------------------------------
const uptime = () => { try { return execFileSync('uptime', { encoding: 'utf8' }).trim(); } catch { return `load average ${os.loadavg().map((x) => x.toFixed(2)).join(', ')}`; } };
const sorted = (xs) => [...xs].sort((a, b) => a - b);
function stats(xs) {
  const s = sorted(xs.filter((x) => Number.isFinite(x)));
  if (!s.length) return null;
  const mid = s.length >> 1;
  return { median: s.length % 2 ? s[mid] : (s[mid - 1] + s[mid]) / 2, min: s[0], max: s[s.length - 1], n: s.length };
}
const f = (x) => (x == null ? '–' : x >= 100 ? x.toFixed(0) : x >= 10 ? x.toFixed(1) : x.toFixed(2));
const fmtStats = (s) => (s ? `**${f(s.median)}** (${f(s.min)}–${f(s.max)})` : '–');

function runChild(cmd, args, logFile) {
  const out = fs.openSync(logFile, 'w');
  const child = spawn(cmd, args, { stdio: ['ignore', out, out] });
  fs.closeSync(out);
  return child;
}

async function main() {
  // --- 1. seed ----------------------------------------------------------------------------------------------
  const result = { started: new Date().toISOString(), opts: { ...opts, db: opts.db ?? '(temporary)' }, load: {}, seed: null, ops: [] };
  result.load.start = uptime();
  log(result.load.start);
  if (!opts.reuse) {
    log(`seeding ${opts.runs} runs into ${DB} with ${path.relative(ROOT, SEED_BIN)}`);
    const seedLog = path.join(tmp, 'seed.log');
    const t0 = performance.now();
    seeder = runChild(SEED_BIN, ['--runs', String(opts.runs), '--db', DB, '--durability', 'normal', '--skip-layout', '--repeat', '1', '--keep'], seedLog);
    const code = await new Promise((resolve) => seeder.on('exit', (c, s) => resolve(c ?? s)));
    seeder = null;
    const text = fs.readFileSync(seedLog, 'utf8');
    if (code !== 0) await fail(`eelab_db_seed exited with ${code}:\n${text.slice(-3000)}`);
    const line = /^([\d.]+ s, \d+ runs\/s.*)$/m.exec(text)?.[1] ?? '';
    result.seed = { wall_s: (performance.now() - t0) / 1000, line, file_mb: fs.statSync(DB).size / 1e6 };
    log(`seeded in ${result.seed.wall_s.toFixed(1)} s (${line}); ${result.seed.file_mb.toFixed(0)} MB`);
  }

  // --- 2. server ---------------------------------------------------------------------------------------------
  const serverLog = path.join(tmp, 'server.log');
  let base;
  {
    const t0 = performance.now();
    server = spawn(BIN, ['serve', '--port', '0', '--host', '127.0.0.1', '--db', DB, '--web-root', WEB], { stdio: ['ignore', 'pipe', fs.openSync(serverLog, 'w')] });
    const port = await new Promise((resolve, reject) => {
      let out = '';
      const onData = (d) => {
        out += d;
        const m = /listening on http:\/\/127\.0\.0\.1:(\d+)/.exec(out);
        if (m) { server.stdout.off('data', onData); server.stdout.resume(); resolve(Number(m[1])); }
      };
      server.stdout.on('data', onData);
      server.once('exit', (c, s) => reject(new Error(`eelab serve exited (${c ?? s}) before listening:\n${out}\n${fs.readFileSync(serverLog, 'utf8')}`)));
    }).catch((e) => fail(e.message));
    base = `http://127.0.0.1:${port}`;
    result.server_start_ms = performance.now() - t0;
    const version = await (await fetch(`${base}/api/v1/version`)).json();
    result.version = version;
    log(`server ${version.release} (${version.commit}) on ${base}, started in ${result.server_start_ms.toFixed(0)} ms; ${fs.readFileSync(serverLog, 'utf8').trim()}`);
    const first = await (await fetch(`${base}/api/v1/runs?limit=1`)).json();
    result.total_runs = first.total;
    if (first.total < 1) await fail(`the database has no runs (${DB})`);
  }

  // --- 3. the browser --------------------------------------------------------------------------------------
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM_BIN || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync',
      // Loopback only: every host name fails to resolve; the dashboard is fetched from 127.0.0.1 by address.
      '--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1'],
  });
  result.browser = `Chromium ${browser.version()}`;
  const CONTEXT = { viewport: { width: 1440, height: 900 }, baseURL: base };

  // In the page: runs `trigger`, then resolves when #runs-body has been replaced with rows (the
  // MutationObserver fires after the synchronous render, renderBody + syncPager) and when the next
  // frame after that has been produced (requestAnimationFrame, then a task after the frame).
  // Also returns the resource timing of the /api/v1/runs? request made in between.
  const IN_PAGE = () => {
    window.__bench = (trigger) => new Promise((resolve) => {
      const body = document.querySelector('#runs-body');
      performance.clearResourceTimings();
      let frames = 0, counting = true;  // frames begun between the trigger and the rows
      const tick = () => { if (counting) { frames++; requestAnimationFrame(tick); } };
      requestAnimationFrame(tick);
      const obs = new MutationObserver(() => {
        const rows = body.querySelectorAll('tr[data-testid="run-row"]');
        const empty = body.querySelector('td.empty');
        if (!rows.length && !empty) return;
        const dom = performance.now();
        counting = false;
        obs.disconnect();
        requestAnimationFrame(() => setTimeout(() => {
          const frame = performance.now();
          const api = performance.getEntriesByType('resource').filter((e) => e.name.includes('/api/v1/runs?')).pop();
          resolve({
            dom: dom - t0, frame: frame - t0, rows: rows.length, count: document.querySelector('#runs-count').textContent,
            first: rows[0]?.dataset.id ?? null, url: api?.name ?? null, fetch: api ? api.responseEnd - api.startTime : null,
            fetchStart: api ? api.startTime - t0 : null, afterFetch: api ? dom - api.responseEnd : null,
            bytes: api?.encodedBodySize ?? null, frames,
          });
        }, 0));
      });
      obs.observe(body, { childList: true });
      const t0 = performance.now();
      switch (trigger.op) {
        case 'hash': location.hash = trigger.hash; break;
        case 'click': document.querySelector(trigger.sel).click(); break;
        case 'select': { const s = document.querySelector(trigger.sel); s.value = trigger.value; s.dispatchEvent(new Event('change')); break; }
        case 'fill-submit':
          for (const [sel, v] of Object.entries(trigger.values)) document.querySelector(sel).value = v;
          document.querySelector('[data-testid="apply-filters"]').click();
          break;
        default: throw new Error(`unknown trigger ${trigger.op}`);
      }
    });
  };
  // Cold start: from navigation start (performance.now() = 0) until the first rows and the next frame.
  const COLD_INIT = () => {
    const obs = new MutationObserver(() => {
      const rows = document.querySelectorAll('#runs-body tr[data-testid="run-row"]');
      if (!rows.length) return;
      const dom = performance.now();
      obs.disconnect();
      requestAnimationFrame(() => setTimeout(() => {
        const nav = performance.getEntriesByType('navigation')[0];
        const api = performance.getEntriesByType('resource').filter((e) => e.name.includes('/api/v1/runs?')).pop();
        window.__benchCold = {
          dom, frame: performance.now(), rows: rows.length, count: document.querySelector('#runs-count').textContent,
          url: api?.name ?? null, fetch: api ? api.responseEnd - api.startTime : null, fetchStart: api?.startTime ?? null,
          afterFetch: api ? dom - api.responseEnd : null,
          domContentLoaded: nav?.domContentLoadedEventEnd ?? null, bytes: api?.encodedBodySize ?? null,
        };
      }, 0));
    });
    obs.observe(document, { childList: true, subtree: true });
  };

  const ops = new Map();  // name -> { name, note, warm: sample, samples: [] }
  function record(name, note, sample, warm) {
    if (!ops.has(name)) { const o = { name, note, warm: null, samples: [] }; ops.set(name, o); result.ops.push(o); }
    const o = ops.get(name);
    if (warm) o.warm = sample; else o.samples.push(sample);
    return sample;
  }
  const reps = opts.repeat + 1;  // the first of each is the warm-up
  const isWarm = (i) => i === 0;

  // 3a. first render, cold: a new context (empty HTTP cache) loads /#/runs.
  log('first render, cold');
  for (let i = 0; i < reps; ++i) {
    const ctx = await browser.newContext(CONTEXT);
    try {
      await ctx.addInitScript(COLD_INIT);
      const page = await ctx.newPage();
      page.setDefaultTimeout(30000);
      const t0 = performance.now();
      await page.goto('/#/runs', { waitUntil: 'commit' });
      await page.waitForFunction(() => window.__benchCold, null, { timeout: 30000, polling: 10 });
      const wall = performance.now() - t0;
      const s = await page.evaluate(() => window.__benchCold);
      record('first render, cold (new context, load /#/runs)', 'from navigation start', { ...s, wall }, isWarm(i));
    } finally {
      await ctx.close();
    }
  }

  // One page for everything else.
  const ctx = await browser.newContext(CONTEXT);
  const page = await ctx.newPage();
  page.setDefaultTimeout(30000);
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto('/#/new');
  await page.evaluate(IN_PAGE);
  const run = async (trigger) => {
    const t0 = performance.now();
    const s = await page.evaluate((t) => window.__bench(t), trigger);
    return { ...s, wall: performance.now() - t0 };
  };
  const untimed = (trigger) => run(trigger);
  const sortOf = () => page.evaluate(() => document.querySelector('#runs-head th[aria-sort="ascending"], #runs-head th[aria-sort="descending"]')?.dataset.col
    + ':' + document.querySelector('#runs-head th[aria-sort="ascending"], #runs-head th[aria-sort="descending"]')?.getAttribute('aria-sort'));

  // 3b. first render, warm: #/new -> #/runs in the loaded app (modules cached, state kept).
  log('first render, warm');
  for (let i = 0; i < reps; ++i) {
    await page.evaluate(() => { location.hash = '#/new'; });
    await page.waitForFunction(() => document.querySelector('#view-runs').hidden);
    record('first render, warm (#/new → #/runs)', 'hashchange', await run({ op: 'hash', hash: '#/runs' }), isWarm(i));
  }

  // 3c. next page (cursor), default sort, pages 2.. in a row.
  log('next page');
  for (let i = 0; i < reps; ++i) record('next page (cursor), default sort', 'click "Next page"', await run({ op: 'click', sel: '#pg-next' }), isWarm(i));
  await untimed({ op: 'click', sel: '#pg-first' });

  // Sort by COT: from another column, one click = ascending, a second = descending.
  async function sortCot(prefix) {
    for (let i = 0; i < reps; ++i) {
      await untimed({ op: 'click', sel: '[data-testid="sort-id"]' });
      record(`${prefix}sort by COT ascending`, 'header click', await run({ op: 'click', sel: '[data-testid="sort-cot"]' }), isWarm(i));
      record(`${prefix}sort by COT descending`, 'second header click', await run({ op: 'click', sel: '[data-testid="sort-cot"]' }), isWarm(i));
    }
    const s = await sortOf();
    if (s !== 'cot:descending') throw new Error(`after sorting: ${s}`);
  }
  log('sort');
  await sortCot('');

  // Back to the default sort (newest first) for the filters: created_at ascending, then descending.
  await untimed({ op: 'click', sel: '[data-testid="sort-created_at"]' });
  await untimed({ op: 'click', sel: '[data-testid="sort-created_at"]' });
  log('filters');
  const COT = { min: '0.1', max: '0.5' };
  for (let i = 0; i < reps; ++i) {
    await untimed({ op: 'click', sel: '#runs-filters button[type="reset"]' });
    record('filter robot = snake (select)', 'change event', await run({ op: 'select', sel: '#q-robot', value: 'snake' }), isWarm(i));
    record(`+ COT ${COT.min}–${COT.max} (Apply)`, 'submit', await run({ op: 'fill-submit', values: { '#q-cotmin': COT.min, '#q-cotmax': COT.max } }), isWarm(i));
  }
  // The free-text search with two characters: the store's slowest list query (a scan of the text
  // index, docs/database.md), and its next page (the count is computed again on every page).
  const SEARCH = 'ke';
  for (let i = 0; i < reps; ++i) {
    await untimed({ op: 'click', sel: '#runs-filters button[type="reset"]' });
    record(`search tags & notes "${SEARCH}" (Apply)`, 'submit', await run({ op: 'fill-submit', values: { '#q-q': SEARCH } }), isWarm(i));
    record(`search "${SEARCH}": next page (cursor)`, 'click "Next page"', await run({ op: 'click', sel: '#pg-next' }), isWarm(i));
  }
  await untimed({ op: 'click', sel: '#runs-filters button[type="reset"]' });
  await untimed({ op: 'fill-submit', values: { '#q-robot': 'snake', '#q-cotmin': COT.min, '#q-cotmax': COT.max } });
  log('filtered sort and next page');
  await sortCot('filtered: ');
  for (let i = 0; i < reps; ++i) record('filtered: next page (cursor), sort -cot', 'click "Next page"', await run({ op: 'click', sel: '#pg-next' }), isWarm(i));
  if (pageErrors.length) throw new Error(`errors in the page: ${pageErrors.join('; ')}`);
  await ctx.close();
  await browser.close();
  browser = null;

  // --- 4. the same URLs from Node ---------------------------------------------------------------------------
  log('API from Node');
  async function timeFetch(url) {
    const t0 = performance.now();
    const res = await fetch(url, { headers: { accept: 'application/json' } });
    const body = await res.json();
    const ms = performance.now() - t0;
    if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
    return { ms, items: body.items.length, total: body.total };
  }
  const ROUNDS = 3;
  for (const o of result.ops) {
    const urls = o.samples.map((s) => s.url).filter(Boolean);
    o.api = [];
    if (!urls.length) continue;
    await timeFetch(urls[0]);  // warm
    for (let r = 0; r < ROUNDS; ++r) for (const u of urls) o.api.push(await timeFetch(u));
    o.total = o.api[0].total;
  }
  result.load.end = uptime();
  log(result.load.end);

  // --- report ------------------------------------------------------------------------------------------------
  const short = (u) => {
    if (!u) return '–';
    const q = new URL(u).searchParams;
    if (q.has('cursor')) q.set('cursor', '…');
    return `\`${decodeURIComponent(q.toString())}\``;
  };
  const lines = [];
  lines.push(`${result.total_runs} runs in the database; ${result.browser}; eelab ${result.version.release} (${result.version.commit}); ` +
    `${opts.repeat} timed repetitions per operation after one warm-up; API: the same URLs × ${ROUNDS} from Node (fetch + JSON parse).`);
  if (result.seed) lines.push(`Seeding: ${result.seed.wall_s.toFixed(1)} s wall (${result.seed.line}), ${result.seed.file_mb.toFixed(0)} MB.`);
  lines.push(`Server start (open + quick_check + unfinished runs cancelled): ${result.server_start_ms.toFixed(0)} ms.`);
  lines.push(`Load at the start: \`${result.load.start}\`; at the end: \`${result.load.end}\`.`, '');
  lines.push('| operation (ms: median (min–max)) | rows in DOM | next frame | its fetch in the browser | response end → rows in DOM | same URL from Node | browser (frame) / API | warm-up (frame) | rows, total |');
  lines.push('|---|---|---|---|---|---|---|---|---|');
  const col = (o, k) => stats(o.samples.map((s) => s[k]));
  for (const o of result.ops) {
    const frame = col(o, 'frame'), api = stats(o.api.map((a) => a.ms));
    const s0 = o.samples[0] ?? {};
    lines.push(`| ${o.name} | ${fmtStats(col(o, 'dom'))} | ${fmtStats(frame)} | ${fmtStats(col(o, 'fetch'))} | ${fmtStats(col(o, 'afterFetch'))} | ` +
      `${fmtStats(api)} | ${frame && api ? `${(frame.median / api.median).toFixed(1)}×` : '–'} | ${f(o.warm?.frame)} | ${s0.rows ?? '–'}, ${o.total ?? '–'} |`);
  }
  lines.push('', '| operation | URL fetched by the page (first repetition) | response bytes | fetch started after the trigger (ms, median) | frames begun before the rows (median) |', '|---|---|---|---|---|');
  for (const o of result.ops) lines.push(`| ${o.name} | ${short(o.samples[0]?.url)} | ${o.samples[0]?.bytes ?? '–'} | ${f(col(o, 'fetchStart')?.median)} | ${col(o, 'frames')?.median ?? '–'} |`);
  const cold = ops.get('first render, cold (new context, load /#/runs)');
  if (cold) lines.push('', `Cold load: DOMContentLoaded at ${f(stats(cold.samples.map((s) => s.domContentLoaded))?.median)} ms (median); ` +
    `wall clock around Playwright's goto + wait: ${f(stats(cold.samples.map((s) => s.wall))?.median)} ms.`);
  console.log(lines.join('\n'));
  if (opts.json) fs.writeFileSync(opts.json, JSON.stringify(result, null, 2));

}

try {
  await main();
} catch (e) {
  await fail(e?.stack || String(e));
}
clearTimeout(deadline);
await cleanup();
