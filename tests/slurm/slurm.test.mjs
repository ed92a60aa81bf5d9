// A sweep spread over a real single-node Slurm cluster (scripts/slurm-harness.sh) and a real
// PostgreSQL (EELAB_TEST_PG_URL, scripts/pg-harness.sh): `eelab sweep … --db … --slurm 8 --wait`
// queues 200 points and submits an 8-task job array of `eelab worker`; one task is killed
// (scancel --signal=KILL) mid-run. Every point must end exactly once, completed, with the result
// `eelab sweep` computes locally for the same point, bit for bit. scripts/test-slurm.sh runs it.
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { csvObjects } from '../integration/lib/csv.mjs';
import { EELAB_BIN, ON_POSTGRES, dbTarget, makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

const SLURM_CONF = process.env.SLURM_CONF || '';
const skip = !ON_POSTGRES || !SLURM_CONF ? 'needs EELAB_TEST_PG_URL and SLURM_CONF (scripts/test-slurm.sh)' : false;
// 20 × 10 = 200 points of the paper's snake over 0.4 m (a few hundred ms each).
const AXES = ['gait.alpha_deg=10:57.5:2.5', 'gait.omega_deg_s=60:150:10'];
const SETS = ['--set', 'stop.distance_m=0.4', '--set', 'snake.links=6'];
let dir;
before(() => { dir = makeTemp('eelab-slurm-'); });
after(() => rmTemp(dir));

test('200 points through an 8-task Slurm array, one task killed: every point once, equal to a local sweep', { skip, timeout: 600000 }, async () => {
  const server = await startServer({ db: path.join(dir, 'lab.db'), workers: 0 });  // the dashboard's view of the sweep
  const url = dbTarget(path.join(dir, 'lab.db'));
  try {
    const child = spawn(EELAB_BIN, ['sweep', '--preset', 'snake', ...AXES, ...SETS, '--db', url, '--slurm', '8',
      '--worker-idle-s', '3', '--wait', `--sbatch-arg=--output=${dir}/task-%A_%a.out`],
    { env: { ...process.env, SLURM_CONF }, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    child.stdout.setEncoding('utf8').on('data', (c) => (out += c));
    child.stderr.setEncoding('utf8').on('data', (c) => (err += c));
    const exited = new Promise((resolve) => child.once('exit', (code) => resolve(code)));
    // The sweep id is the first line, at once: the dashboard shows its progress.
    for (let i = 0; i < 200 && !out.includes('\n'); ++i) await sleep(50);
    const sweepId = out.split('\n')[0];
    assert.match(sweepId, /^[0-9A-Z]{26}$/, `stdout: ${out} stderr: ${err}`);
    const first = await (await fetch(`${server.base}/api/v1/sweeps/${sweepId}`)).json();
    assert.equal(first.total, 200);
    // Kill one task of the array once it is running a point.
    const job = (err.match(/Slurm job array (\d+)/) || [])[1] || await (async () => {
      for (let i = 0; i < 100; ++i) {
        const m = err.match(/Slurm job array (\d+)/);
        if (m) return m[1];
        await sleep(100);
      }
      return null;
    })();
    assert.ok(job, err);
    let killed = false;
    for (let i = 0; i < 200 && !killed; ++i) {
      const q = spawnSync('squeue', ['-h', '-j', job, '-t', 'RUNNING', '-o', '%i'], { env: { ...process.env, SLURM_CONF }, encoding: 'utf8' });
      const running = q.stdout.split('\n').filter((l) => /_\d+$/.test(l.trim()));
      if (running.length > 0) {
        await sleep(500);
        const c = spawnSync('scancel', ['--signal=KILL', running[0].trim()], { env: { ...process.env, SLURM_CONF }, encoding: 'utf8' });
        assert.equal(c.status, 0, c.stderr);
        killed = true;
      } else {
        await sleep(100);
      }
    }
    assert.ok(killed, 'no array task was seen running');
    const code = await exited;
    assert.equal(code, 0, `eelab sweep --wait: ${out}\n${err}`);
    assert.match(out, /completed: 200 of 200 points ended, 200 completed, 0 failed/);

    // Every point once: 200 runs of the sweep, each completed, 200 distinct request hashes.
    const runs = [];
    for (let cursor = null; ;) {
      const page = await (await fetch(`${server.base}/api/v1/runs?sweep_id=${sweepId}&limit=100${cursor ? `&cursor=${cursor}` : ''}`)).json();
      runs.push(...page.items);
      if (!page.next_cursor) break;
      cursor = page.next_cursor;
    }
    assert.equal(runs.length, 200);
    assert.ok(runs.every((r) => r.status === 'completed'));
    const byHash = new Map(runs.map((r) => [r.request_hash, r]));
    assert.equal(byHash.size, 200);
    const sweep = await (await fetch(`${server.base}/api/v1/sweeps/${sweepId}`)).json();
    assert.equal(sweep.status, 'completed');
    assert.equal(sweep.done, 200);

    // The same sweep locally: every result equal, bit for bit.
    const local = spawnSync(EELAB_BIN, ['sweep', '--preset', 'snake', ...AXES, ...SETS, '--jobs', '2', '--quiet'], { encoding: 'utf8', timeout: 300000, maxBuffer: 64 << 20 });
    assert.equal(local.status, 0, local.stderr);
    const rows = csvObjects(local.stdout).objects;
    assert.equal(rows.length, 200);
    for (const row of rows) {
      const run = byHash.get(row.request_hash);
      assert.ok(run, `point ${row.index} (${row.request_hash}) has no run`);
      assert.equal(run.energy_j, Number(row.energy_j), `point ${row.index} energy`);
      assert.equal(run.distance_m, Number(row.distance_m), `point ${row.index} distance`);
    }
    // What the tasks said (a re-queue shows only when the kill fell inside a point).
    const logs = fs.readdirSync(dir).filter((f) => f.startsWith('task-')).map((f) => fs.readFileSync(path.join(dir, f), 'utf8')).join('');
    const stored = (logs.match(/ stored$/gm) || []).length;
    const requeued = (logs.match(/re-queued/g) || []).length;
    console.log(`# ${stored} results stored by the tasks (200 points; a killed task's last one may be lost and re-run), ${requeued} re-queue message(s)`);
    assert.ok(stored >= 200, `only ${stored} results stored`);
  } finally {
    await server.stop();
  }
});
