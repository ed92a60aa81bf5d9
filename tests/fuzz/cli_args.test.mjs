// Command-line fuzzer: the real eelab binary (and the programs it runs for serve and optimize)
// started with generated argument lists. Each case is a command (simulate, sweep, paper, worker,
// optimize, serve, or none) and up to 9 arguments drawn from the command's own options (read
// from its --help, so a new option is fuzzed without touching this file), --set PATH=VALUE and
// sweep axes over request fields, and values that have broken command lines elsewhere: empty,
// huge and non-numeric numbers, 5000-character strings, invalid UTF-8 bytes, a directory,
// /dev/zero, missing files, files of the wrong kind, a PostgreSQL URL that refuses at once.
// Arguments go through a NUL-separated file and execv (tests/fuzz/exec_args.py), so any byte but
// NUL reaches eelab as given.
//
// A case fails when the process:
//   - ends on a signal (an abort or a crash), or exceeds 8 GiB of address space (RLIMIT_AS: an
//     unbounded read then aborts with bad_alloc);
//   - exits with a code eelab does not document (0, 1, 2, 3), or 1 without a message;
//   - exits 2 without an RFC 9457 problem document on stderr (a 4xx status, a title, a detail);
//   - has not ended after CLI_FUZZ_CASE_SECONDS (30) — for `serve`, a server that started is
//     expected to run: after 3 s it gets SIGTERM and must exit 0 within 15 s.
// Bounded runs: simulate and sweep get --set stop.max_time_s=0.2 last (sweep axes stay small but
// for the ones that must be refused), paper runs its quick grids unless the case drops --quick
// (then 479 runs, a few seconds). Loopback only: serve always gets --port 0 first and never
// --insecure, so a non-loopback --host is refused (no usable token and certificate exist);
// --slurm is never given. Every case runs in its own empty directory with no EELAB_* variables.
//
// Bounded: CLI_FUZZ_CASES cases (default 300) and CLI_FUZZ_SECONDS (default 90) of wall time,
// whichever comes first. CLI_FUZZ_SEED repeats a run (the seed is printed). EELAB_BIN: the
// binary (default build/eelab). CLI_FUZZ_AS_LIMIT_GIB=0 lifts the address-space limit, for a
// binary built with AddressSanitizer (build-fuzz/eelab): its abort on an error is then the
// finding.
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { after, before, test } from 'node:test';

import { drawing, rng } from './lib/rng.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const REPO = path.resolve(HERE, '../..');
const BIN = path.resolve(process.env.EELAB_BIN ?? path.join(REPO, 'build', 'eelab'));
const SEED = Number(process.env.CLI_FUZZ_SEED ?? Date.now() % 2 ** 31);
const MAX_CASES = Number(process.env.CLI_FUZZ_CASES ?? 300);
const MAX_SECONDS = Number(process.env.CLI_FUZZ_SECONDS ?? 90);
const CASE_SECONDS = Number(process.env.CLI_FUZZ_CASE_SECONDS ?? 30);
const EXEC = path.join(HERE, 'exec_args.py');
// The system's Python when there is one: a pyenv shim on PATH costs more than most cases.
const PYTHON = fs.existsSync('/usr/bin/python3') ? '/usr/bin/python3' : 'python3';
const DOCUMENTED_EXITS = new Set([0, 1, 2, 3]);

const rand = rng(SEED);
const { int, pick, chance } = drawing(rand);

let dir;
const options = {}; // command -> its options, from --help

const COMMANDS = ['simulate', 'sweep', 'paper', 'worker', 'optimize', 'serve'];
const FIELDS = ['links', 'snake.links', 'gait.alpha_deg', 'gait.omega_deg_s', 'gait.delta_deg', 'gait.pattern',
  'solver.method', 'solver.rtol', 'solver.atol', 'stop.distance_m', 'stop.max_time_s', 'stop.metric', 'robot',
  'thrust.tau[0]', 'thrust.tau[5]', 'thrust.tau[99999999]', 'tags', 'output.rate_hz', 'snake', 'gait', 'a.b.c',
  '', '[0]', 'gait.alpha_deg[0]'];
const NUMBERS = ['0', '1', '2', '-1', '0.5', '1e-9', '1e999', '-0', 'nan', 'inf', '-inf', '0x10', ' 7', '7 ', '+3',
  '99999999999999999999', '9223372036854775808', '-9223372036854775809', '1e308', '4.9e-324', '00012', '1_000'];
const WORDS = ['snake', 'rov', 'radau', 'bdf', 'adams', 'rk45', 'lateral', 'eel', 'csv', 'jsonl', 'fail', 'row',
  'true', 'null', '[]', '{}', '"x"', 'é', '\u{1F40D}', '\uFFFD', '127.0.0.1', '::1', 'localhost', '0.0.0.0',
  '10.0.0.1', 'example.invalid', '*', 'http://x:1', ',', '=', '-', '--', '---', '-h'];
const AXIS_VALUES = ['1,2', '2,3', '10:30:10', '10:30#3', '1:1e9:1e-9', '0:1#1000000', ',,,', '', '1:', ':',
  '#', '5:1:1', '1:5:-1', '1:5:0', 'nan:1:1', '[1,2]', '"a","b"', 'lateral,eel', 'x'];
const INVALID_UTF8 = [Buffer.from([0xff]), Buffer.from([0xc3, 0x28]), Buffer.from([0xe2, 0x82]),
  Buffer.from([0xf0, 0x9f, 0x90]), Buffer.from([0xed, 0xa0, 0x80]), Buffer.from([0xc0, 0xaf])];
const PG_REFUSED = 'postgresql://eelab@127.0.0.1:1/eelab?connect_timeout=2';

function paths() {
  return [path.join(dir, 'request.json'), path.join(dir, 'sweep.json'), path.join(dir, 'broken.json'),
    path.join(dir, 'deep.json'), path.join(dir, 'problem.json'), path.join(dir, 'empty.json'), dir, '/dev/zero',
    '/dev/null', path.join(dir, 'missing.json'), path.join(dir, 'rows.csv'), path.join(dir, 'rows.jsonl'), path.join(dir, 'out'), '/proc/self/mem',
    'relative.json', '-', PG_REFUSED, 'postgresql://', 'sqlite:x.db', path.join(dir, 'runs.db')];
}

// One argument: a string, or a Buffer (raw bytes, possibly invalid UTF-8).
function value() {
  switch (int(8)) {
    case 0: return pick(NUMBERS);
    case 1: return pick(WORDS);
    case 2: return pick(paths());
    case 3: return pick(INVALID_UTF8);
    case 4: return 'a'.repeat(pick([1, 100, 5000]));
    case 5: return Buffer.concat([Buffer.from(pick(WORDS)), pick(INVALID_UTF8)]);
    case 6: return Buffer.from(Array.from({ length: 1 + int(12) }, () => 1 + int(255))); // any byte but NUL
    default: return String(int(1000));
  }
}
function setting() {
  const v = chance(0.7) ? pick([...NUMBERS, ...WORDS]) : value();
  return Buffer.concat([Buffer.from(pick(FIELDS) + '='), Buffer.from(v)]);
}
function axis() {
  return `${pick(FIELDS)}=${pick(AXIS_VALUES)}`;
}

function generate() {
  const roll = int(20);
  if (roll === 0) return [pick(['--version', '--help', 'help', 'version', '-h', '', 'bogus', '--bogus'])];
  const cmd = pick(COMMANDS);
  const args = [cmd];
  if (cmd === 'serve') args.push('--port', '0');
  if (cmd === 'paper' && chance(0.9)) args.push('--quick');
  if (cmd === 'paper' && chance(0.8)) args.push('--out', path.join(dir, 'out'));
  if ((cmd === 'simulate' || cmd === 'sweep') && chance(0.5)) args.push('--preset', pick(['snake', 'rov']));
  const n = int(10);
  for (let i = 0; i < n; i++) {
    const r = rand();
    const opts = options[cmd] ?? [];
    if (r < 0.55 && opts.length) {
      args.push(pick(opts));
      if (chance(0.8)) args.push(value());
    } else if (r < 0.7) {
      args.push('--set', setting());
    } else if (r < 0.8 && cmd === 'sweep') {
      args.push(axis());
    } else if (r < 0.9) {
      args.push(pick(paths()));
    } else {
      args.push(value());
    }
  }
  if (cmd === 'simulate' || cmd === 'sweep') args.push('--set', 'stop.max_time_s=0.2');
  return args;
}

const show = (a) => (Buffer.isBuffer(a) ? `<${a.toString('hex')}>` : JSON.stringify(a));

// Problem document on stderr: from the first line that starts with '{' to the end.
function problemOf(stderr) {
  const at = stderr.search(/^\{/m);
  if (at < 0) return null;
  try {
    return JSON.parse(stderr.slice(at));
  } catch {
    return null;
  }
}

function runCase(args, n) {
  const work = path.join(dir, `case-${n}`);
  fs.mkdirSync(work);
  const argFile = path.join(dir, 'args');
  fs.writeFileSync(argFile, Buffer.concat([BIN, ...args].flatMap((a, i) => [i ? Buffer.from([0]) : Buffer.alloc(0), Buffer.from(a)])));
  const env = Object.fromEntries(Object.entries(process.env).filter(([k]) => !k.startsWith('EELAB_')));
  env.HOME = work;
  const serving = args[0] === 'serve';
  return new Promise((resolve) => {
    const child = spawn(PYTHON, ['-S', EXEC, argFile], { cwd: work, env, stdio: ['pipe', 'pipe', 'pipe'] });
    let out = '', err = '', stopped = false;
    const keep = (s, chunk) => (s.length < 1 << 20 ? s + chunk.toString('latin1') : s);
    child.stdout.on('data', (c) => (out = keep(out, c)));
    child.stderr.on('data', (c) => (err = keep(err, c)));
    child.stdin.on('error', () => {});
    child.stdin.end(chance(0.5) ? fs.readFileSync(path.join(dir, 'request.json')) : '');
    const deadline = setTimeout(() => {
      if (serving) {
        stopped = true;
        child.kill('SIGTERM');
        setTimeout(() => child.kill('SIGKILL'), 15000).unref();
      } else {
        child.kill('SIGKILL');
      }
    }, (serving ? 3 : CASE_SECONDS) * 1000);
    child.on('close', (code, signal) => {
      clearTimeout(deadline);
      fs.rmSync(work, { recursive: true, force: true });
      resolve({ code, signal, out, err, stopped });
    });
  });
}

function verdict(args, r) {
  if (r.stopped) return r.code === 0 ? null : `a started server did not exit 0 on SIGTERM (code ${r.code}, signal ${r.signal})`;
  if (r.signal) return `ended on ${r.signal}${r.signal === 'SIGKILL' ? ` (not done after ${CASE_SECONDS} s)` : ''}`;
  if (!DOCUMENTED_EXITS.has(r.code)) return `exit code ${r.code}`;
  if (r.code === 1 && r.err.trim() === '') return 'exit 1 without a message';
  if (r.code === 2) {
    const p = problemOf(r.err);
    if (!p) return 'exit 2 without a problem document on stderr';
    if (!(Number.isInteger(p.status) && p.status >= 400 && p.status < 500)) return `problem status ${p.status}`;
    if (typeof p.title !== 'string' || !(typeof p.detail === 'string' || Array.isArray(p.errors)))
      return 'problem without title and detail';
  }
  return null;
}

before(() => {
  assert.ok(fs.existsSync(BIN), `${BIN} is missing (scripts/build.sh)`);
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'eelab-cli-fuzz-'));
  fs.writeFileSync(path.join(dir, 'request.json'), JSON.stringify({ robot: 'snake', stop: { distance_m: 0.05 } }));
  fs.writeFileSync(path.join(dir, 'sweep.json'),
    JSON.stringify({ base: { robot: 'snake', stop: { max_time_s: 0.2 } }, axes: [{ path: 'links', values: [3, 4] }] }));
  fs.writeFileSync(path.join(dir, 'broken.json'), '{"robot": "snake", ');
  fs.writeFileSync(path.join(dir, 'deep.json'), '['.repeat(100000));
  fs.writeFileSync(path.join(dir, 'problem.json'), JSON.stringify({ base: { robot: 'snake' }, variables: [] }));
  fs.writeFileSync(path.join(dir, 'empty.json'), '');
  fs.writeFileSync(path.join(dir, 'rows.csv'), 'index,status\n1,completed\n"unterminated');
  fs.writeFileSync(path.join(dir, 'rows.jsonl'), '{"request_hash": "x", "status": 5}\n{"request_hash": "y"');
  for (const cmd of COMMANDS) {
    const h = spawnSync(BIN, [cmd, '--help'], { encoding: 'utf8', timeout: 20000 });
    assert.equal(h.status, 0, `${cmd} --help: ${h.stderr}`);
    options[cmd] = [...new Set(h.stdout.match(/(?<=^|[\s,(])--[a-z][a-z0-9-]*/g) ?? [])]
      .filter((o) => !['--insecure', '--slurm', '--help'].includes(o));
    assert.ok(options[cmd].length > 0, `no options found in ${cmd} --help`);
  }
});

after(() => {
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

test(`command-line fuzzer (seed ${SEED}, at most ${MAX_CASES} cases or ${MAX_SECONDS} s)`, async () => {
  console.log(`cli fuzz: seed ${SEED} (CLI_FUZZ_SEED=${SEED} repeats it); options per command: ` +
    COMMANDS.map((c) => `${c} ${options[c].length}`).join(', '));
  const t0 = Date.now();
  const findings = [];
  const exits = {};
  const slow = [];
  let n = 0;
  while (n < MAX_CASES && Date.now() - t0 < MAX_SECONDS * 1000) {
    const args = generate();
    const c0 = Date.now();
    const r = await runCase(args, n++);
    const ms = Date.now() - c0;
    if (ms > 2000 && !r.stopped) slow.push(`${(ms / 1000).toFixed(1)} s (exit ${r.code}): eelab ${args.map(show).join(' ').slice(0, 300)}`);
    const key = r.stopped ? 'served' : r.signal ? r.signal : `exit ${r.code}`;
    exits[key] = (exits[key] ?? 0) + 1;
    const why = verdict(args, r);
    if (why) {
      findings.push(why);
      console.log(`FINDING: ${why}\n  eelab ${args.map(show).join(' ')}\n  stderr: ${r.err.slice(0, 600)}`);
    }
  }
  const s = ((Date.now() - t0) / 1000).toFixed(1);
  console.log(`cli fuzz: ${n} cases in ${s} s, ${findings.length} findings; ` +
    Object.entries(exits).map(([k, v]) => `${k}: ${v}`).join(', '));
  if (slow.length) console.log(`cases over 2 s (runs that were valid):\n  ${slow.join('\n  ')}`);
  assert.ok(n >= Math.min(MAX_CASES, 20), `only ${n} cases ran`);
  assert.deepEqual(findings, [], `${findings.length} findings (seed ${SEED})`);
});
