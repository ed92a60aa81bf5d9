// Helpers of the store fault tests (issue 11, items 7 and 8): the sqlite3 CLI as a second
// process on the same database, small file systems made for one test (tmpfs with size=, ext4 on
// a loop device), polling with a bound. Root is needed for the file systems; those tests say
// so and skip otherwise. Loopback only; every wait is bounded.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { sleep } from '../integration/lib/procs.mjs';

export const isRoot = typeof process.getuid === 'function' && process.getuid() === 0;

export async function api(base, method, target, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['content-type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const r = await fetch(base + target, init);
  const text = await r.text();
  let json;
  try {
    json = JSON.parse(text);
  } catch {
    json = undefined;
  }
  return { status: r.status, json, text, headers: r.headers };
}

// Polls fn() every `every` ms until it returns a truthy value or `ms` have passed (then throws).
export async function until(what, fn, ms = 20000, every = 50) {
  const end = Date.now() + ms;
  let last;
  while (Date.now() < end) {
    last = await fn();
    if (last) return last;
    await sleep(every);
  }
  throw new Error(`timed out after ${ms} ms waiting for ${what} (last: ${JSON.stringify(last)})`);
}

export async function waitStatus(base, id, pred, ms = 30000) {
  return until(`run ${id}`, async () => {
    const r = await api(base, 'GET', `/api/v1/runs/${id}`);
    return r.status === 200 && pred(r.json.status) ? r.json : null;
  }, ms);
}
export const finished = (s) => !['queued', 'running'].includes(s);

// One query through the sqlite3 CLI, read-only, in a process of its own (rows as arrays).
export function sqlite(db, sql) {
  const r = spawnSync('sqlite3', ['-readonly', '-separator', '\t', db, sql], { encoding: 'utf8', timeout: 20000 });
  if (r.status !== 0) throw new Error(`sqlite3 ${sql}: ${r.stderr}`);
  return r.stdout.split('\n').filter((l) => l.length).map((l) => l.split('\t'));
}

// The sqlite3 CLI holding the database's write lock (BEGIN IMMEDIATE) until release().
export async function holdWriteLock(db) {
  const child = spawn('sqlite3', [db], { stdio: ['pipe', 'pipe', 'pipe'] });
  let out = '';
  let err = '';
  child.stdout.setEncoding('utf8').on('data', (c) => (out += c));
  child.stderr.setEncoding('utf8').on('data', (c) => (err += c));
  child.stdin.write(".timeout 5000\nBEGIN IMMEDIATE;\nSELECT 'lock-held';\n");
  await until('sqlite3 to take the write lock', () => out.includes('lock-held') || err, 10000);
  if (err) throw new Error(`sqlite3 could not take the lock: ${err}`);
  return {
    child,
    async release() {
      child.stdin.end('ROLLBACK;\n.quit\n');
      await until('sqlite3 to exit', () => child.exitCode !== null, 10000);
    },
  };
}

function run(cmd, args) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', timeout: 30000 });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')}: ${r.stderr || r.stdout}`);
  return r.stdout;
}

// A tmpfs of `size` bytes mounted on `dir` (root only). resize(bytes) changes its size live.
export function mountTmpfs(dir, size) {
  run('mount', ['-t', 'tmpfs', '-o', `size=${size},mode=0755`, 'tmpfs', dir]);
  return {
    resize: (bytes) => run('mount', ['-o', `remount,size=${bytes}`, dir]),
    umount: () => spawnSync('umount', ['-l', dir]),
    free: () => {
      const s = fs.statfsSync(dir);
      return s.bavail * s.bsize;
    },
  };
}

// ext4 in an image file on a loop device, mounted with errors=remount-ro (root only).
// fail() makes the kernel treat it as damaged: from then on every write fails with EROFS,
// as on a disk that went bad. remount() unmounts it and mounts it again (writable).
export function mountExt4(image, dir, mb = 16) {
  fs.writeFileSync(image, '');
  fs.truncateSync(image, mb * 1024 * 1024);
  run('mkfs.ext4', ['-q', '-F', image]);
  const mount = () => run('mount', ['-o', 'loop,errors=remount-ro', image, dir]);
  mount();
  const device = () => {
    const line = fs.readFileSync('/proc/mounts', 'utf8').split('\n').find((l) => l.split(' ')[1] === dir);
    if (!line) throw new Error(`${dir} is not mounted`);
    return path.basename(line.split(' ')[0]);
  };
  return {
    fail: () => fs.writeFileSync(`/sys/fs/ext4/${device()}/trigger_fs_error`, '1'),
    readOnly: () => / (ro|[^ ]*emergency_ro)[ ,]/.test(fs.readFileSync('/proc/mounts', 'utf8').split('\n').find((l) => l.split(' ')[1] === dir) ?? ''),
    remount: () => {
      run('umount', [dir]);
      spawnSync('e2fsck', ['-f', '-y', image], { encoding: 'utf8', timeout: 30000 });
      mount();
    },
    umount: () => spawnSync('umount', [dir]),
  };
}
