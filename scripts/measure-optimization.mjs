// The measurements of docs/optimization.md (issue 16), with the real eelab binary:
//   node scripts/measure-optimization.mjs noise|methods|acceptance|pareto|range [--jobs N] [--bin build/eelab]
// noise       COT against solver tolerance at the n = 10 lateral optimum, and its roughness along
//             a short line through it (residual of a quadratic fit), per rtol;
// methods     the problem with each NLopt global method (+ the local polish) and several
//             seeds: evaluations to reach within 1 % of the best COT any run found;
// acceptance  per n (5, 10, 20) and pattern (lateral, eel): the optimum against the best point of
//             a 5x5x5 grid over the same box meeting the constraint (both at rtol 1e-8);
// pareto      NSGA-II's COT-speed front against the 5x5x5 grid (--evals N, default 300);
// range       the range-optimal gait for several hotel loads.
// Prints Markdown tables on stdout. Bounded: a fixed list of runs, each a child process.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const args = process.argv.slice(2);
const what = args[0];
const opt = (name, def) => (args.includes(name) ? args[args.indexOf(name) + 1] : def);
const bin = opt('--bin', 'build/eelab');
const jobs = opt('--jobs', '2');
const dir = mkdtempSync(join(tmpdir(), 'eelab-measure-'));
process.on('exit', () => rmSync(dir, { recursive: true, force: true }));

const box = [
  { path: 'gait.alpha_deg', min: 10, max: 60 },
  { path: 'gait.omega_deg_s', min: 30, max: 210 },
  { path: 'gait.delta_deg', min: 10, max: 90 },
];
const base = (n, pattern) => ({ snake: { links: n }, gait: { pattern }, output: { rate_hz: 0 } });
const problem = (n, pattern, extra = {}) => ({
  base: base(n, pattern), vary: box, objective: 'cot',
  constraints: [{ field: 'mean_speed_m_s', min: 0.3 }], max_evaluations: 300, seed: 1, ...extra,
});

function optimize(p) {
  const file = join(dir, 'problem.json');
  writeFileSync(file, JSON.stringify(p));
  return JSON.parse(execFileSync(bin, ['optimize', file, '--quiet', '--jobs', jobs], { maxBuffer: 1 << 28 }).toString());
}
function simulate(request) {
  const file = join(dir, 'request.json');
  writeFileSync(file, JSON.stringify(request));
  return JSON.parse(execFileSync(bin, ['simulate', file]).toString());
}
const fmt = (x, d = 5) => (x === null || x === undefined ? '–' : Number(x).toPrecision(d));

if (what === 'noise') {
  const best = optimize(problem(10, 'lateral')).best;
  const x = best.x;
  console.log(`Optimum (n = 10, lateral): alpha ${fmt(x['gait.alpha_deg'])}°, omega ${fmt(x['gait.omega_deg_s'])}°/s, delta ${fmt(x['gait.delta_deg'])}°\n`);
  const ref = simulate({ ...best.request, solver: { ...best.request.solver, rtol: 1e-11, atol: 1e-11 } }).cot;
  console.log('| rtol = atol | COT at the optimum | relative error vs rtol 1e-11 | roughness along alpha ±0.5° (rms residual of a quadratic fit, relative) | right-hand-side evaluations of one run |');
  console.log('|---|---|---|---|---|');
  for (const tol of [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]) {
    const req = (alpha) => ({ ...best.request, gait: { ...best.request.gait, alpha_deg: alpha }, solver: { ...best.request.solver, rtol: tol, atol: tol } });
    const run = simulate(req(x['gait.alpha_deg']));
    const centre = run.cot;
    // 11 points from -0.5° to +0.5°; least-squares quadratic in s = offset.
    const pts = [];
    for (let i = -5; i <= 5; i++) pts.push([i * 0.1, simulate(req(x['gait.alpha_deg'] + i * 0.1)).cot]);
    const S = (f) => pts.reduce((a, p) => a + f(p), 0);
    const m = [[S(() => 1), S((p) => p[0]), S((p) => p[0] ** 2)], [S((p) => p[0]), S((p) => p[0] ** 2), S((p) => p[0] ** 3)], [S((p) => p[0] ** 2), S((p) => p[0] ** 3), S((p) => p[0] ** 4)]];
    const r = [S((p) => p[1]), S((p) => p[0] * p[1]), S((p) => p[0] ** 2 * p[1])];
    const det = (a) => a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    const D = det(m);
    const c = [0, 1, 2].map((k) => det(m.map((row, i) => row.map((v, j) => (j === k ? r[i] : v)))) / D);
    const rms = Math.sqrt(S((p) => (p[1] - (c[0] + c[1] * p[0] + c[2] * p[0] ** 2)) ** 2) / pts.length);
    console.log(`| ${tol} | ${fmt(centre, 8)} | ${fmt(Math.abs(centre - ref) / ref, 2)} | ${fmt(rms / ref, 2)} | ${run.solver.rhs_evals} |`);
  }
} else if (what === 'methods') {
  const runs = [];
  // Each global method with 70, 40 or 20 % of the budget and COBYLA polishes (multi-start) for the
  // rest, and alone (100 % global, no polish); DIRECT-L and MLSL-LDS are deterministic (one seed).
  const variants = [['auto', 0.7], ['auto', 0.4], ['auto', 0.2], ['none', 1.0]];
  for (const global of ['crs2_lm', 'direct_l', 'isres', 'mlsl_lds'])
    for (const [local, share] of variants)
      for (const seed of global === 'direct_l' || global === 'mlsl_lds' ? [1] : [1, 2, 3]) {
        const out = optimize(problem(10, 'lateral', { seed, method: { global, local, global_share: share } }));
        runs.push({ global, local: `${local} (global ${share * 100} %)`, seed, out });
      }
  const bestFound = Math.min(...runs.map((r) => r.out.history.filter((h) => h !== null).at(-1) ?? Infinity));
  console.log(`Best COT found by any run (evaluation tolerance): ${fmt(bestFound, 6)}\n`);
  console.log('| global | local | seed | evaluations | evaluations to within 1 % of the best | best COT (evaluations) | best COT re-simulated at 1e-8 | alpha, omega, delta |');
  console.log('|---|---|---|---|---|---|---|---|');
  for (const { global, local, seed, out } of runs) {
    const k = out.history.findIndex((h) => h !== null && h <= bestFound * 1.01);
    const last = out.history.filter((h) => h !== null).at(-1);
    const x = out.best ? out.best.x : {};
    console.log(`| ${global} | ${local} | ${seed} | ${out.summary.evaluations} | ${k < 0 ? 'not reached' : k + 1} | ${fmt(last, 6)} | ${fmt(out.best?.objectives?.cot, 6)} | ${fmt(x['gait.alpha_deg'], 4)}, ${fmt(x['gait.omega_deg_s'], 4)}, ${fmt(x['gait.delta_deg'], 4)} |`);
  }
} else if (what === 'acceptance') {
  const ns = (opt('--links', '5,10,20')).split(',').map(Number);
  const patterns = (opt('--patterns', 'lateral,eel')).split(',');
  console.log('| n | pattern | optimum COT (rtol 1e-8) | alpha, omega, delta | speed [m/s] | best 5x5x5 grid COT (speed >= 0.3) | grid point | grid points meeting the constraint | optimum better by | evaluations |');
  console.log('|---|---|---|---|---|---|---|---|---|---|');
  for (const n of ns)
    for (const pattern of patterns) {
      const out = optimize(problem(n, pattern));
      const csv = execFileSync(bin, ['sweep', '-', '--quiet', '--jobs', jobs, '--format', 'jsonl',
        ...box.map((b) => `${b.path}=${b.min}:${b.max}#5`)], { input: JSON.stringify(base(n, pattern)), maxBuffer: 1 << 28 }).toString();
      const rows = csv.trim().split('\n').map((l) => JSON.parse(l)).filter((r) => r.status === 'completed' && r.mean_speed_m_s >= 0.3 && r.cot !== null);
      const g = rows.reduce((a, r) => (!a || r.cot < a.cot ? r : a), null);
      const b = out.best;
      const x = b ? b.x : {};
      const better = b && g ? `${((1 - b.objectives.cot / g.cot) * 100).toFixed(1)} %` : '–';
      console.log(`| ${n} | ${pattern} | ${fmt(b?.objectives?.cot)} | ${fmt(x['gait.alpha_deg'], 4)}, ${fmt(x['gait.omega_deg_s'], 4)}, ${fmt(x['gait.delta_deg'], 4)} | ${fmt(b?.result?.mean_speed_m_s, 4)} | ${fmt(g?.cot)} | ${g ? Object.values(g.axes).join(', ') : '–'} | ${rows.length} | ${better} | ${out.summary.evaluations} |`);
    }
} else if (what === 'pareto') {
  // COT against speed (n = 10, lateral): NSGA-II's front against the 5x5x5 grid, both at the
  // evaluation tolerance (1e-6), so that the comparison is at one tolerance.
  const out = optimize({ base: base(10, 'lateral'), vary: box, objectives: ['cot', '-mean_speed_m_s'], max_evaluations: Number(opt('--evals', '300')), seed: 1 });
  const gridBase = { ...base(10, 'lateral'), solver: { rtol: 1e-6, atol: 1e-6 } };
  const rows = execFileSync(bin, ['sweep', '-', '--quiet', '--jobs', jobs, '--format', 'jsonl', ...box.map((b) => `${b.path}=${b.min}:${b.max}#5`)],
    { input: JSON.stringify(gridBase), maxBuffer: 1 << 28 }).toString().trim().split('\n').map((l) => JSON.parse(l)).filter((r) => r.status === 'completed');
  const front = out.pareto;
  const dominatedBy = (f) => rows.filter((g) => g.cot <= f.objectives.cot && g.mean_speed_m_s >= f.objectives['-mean_speed_m_s'] &&
    (g.cot < f.objectives.cot || g.mean_speed_m_s > f.objectives['-mean_speed_m_s'])).length;
  const gridFront = rows.filter((g) => !rows.some((h) => h.cot <= g.cot && h.mean_speed_m_s >= g.mean_speed_m_s && (h.cot < g.cot || h.mean_speed_m_s > g.mean_speed_m_s)));
  const gridDominated = gridFront.filter((g) => front.some((f) => f.objectives.cot <= g.cot && f.objectives['-mean_speed_m_s'] >= g.mean_speed_m_s &&
    (f.objectives.cot < g.cot || f.objectives['-mean_speed_m_s'] > g.mean_speed_m_s))).length;
  console.log(`NSGA-II front: ${front.length} gaits from ${out.summary.evaluations} evaluations (population ${out.optimizer.population}, ${out.optimizer.generations} generations); front points dominated by a grid point: ${front.filter((f) => dominatedBy(f) > 0).length}; grid's own front: ${gridFront.length} points, of which the NSGA-II front dominates ${gridDominated}.\n`);
  console.log('The front points no grid point dominates:\n');
  console.log('| COT | speed [m/s] | alpha, omega, delta |');
  console.log('|---|---|---|');
  const dominated = new Set(front.filter((f) => dominatedBy(f) > 0));
  for (const f of front) if (!dominated.has(f)) console.log(`| ${fmt(f.objectives.cot, 4)} | ${fmt(f.objectives['-mean_speed_m_s'], 4)} | ${fmt(f.x['gait.alpha_deg'], 3)}, ${fmt(f.x['gait.omega_deg_s'], 4)}, ${fmt(f.x['gait.delta_deg'], 3)} |`);
} else if (what === 'range') {
  // The longest range on a 100 Wh battery (eta 0.5) against the hotel load: the speed of the
  // range-optimal gait rises with the hotel load (n = 10, lateral, no speed constraint).
  console.log('| hotel load [W] | range [km] | endurance [h] | speed [m/s] | COT | hotel share | alpha, omega, delta |');
  console.log('|---|---|---|---|---|---|---|');
  for (const hotel of [0.5, 2, 5, 20]) {
    const out = optimize({ base: { ...base(10, 'lateral'), mission: { battery_wh: 100, hotel_w: hotel, propulsion_efficiency: 0.5 } },
      vary: box, objective: '-endurance.range_m', max_evaluations: 300, seed: 1 });
    const r = out.best.result, x = out.best.x;
    console.log(`| ${hotel} | ${fmt(r.endurance.range_m / 1000, 4)} | ${fmt(r.endurance.endurance_s / 3600, 4)} | ${fmt(r.mean_speed_m_s, 3)} | ${fmt(r.cot, 4)} | ${fmt(r.endurance.hotel_share, 3)} | ${fmt(x['gait.alpha_deg'], 3)}, ${fmt(x['gait.omega_deg_s'], 4)}, ${fmt(x['gait.delta_deg'], 3)} |`);
  }
} else {
  console.error('usage: node scripts/measure-optimization.mjs noise|methods|acceptance|pareto|range [--jobs N] [--bin build/eelab]');
  process.exit(2);
}
