// Starts the real server once for the suite: `eelab serve` (EELAB_BIN, default build/eelab) on a free
// loopback port (--port 0; the port is read from its first line), a temporary database and --web-root web.
// It builds nothing. The URL reaches the tests as EELAB_URL; the returned function stops the server.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';

export default async function globalSetup() {
  const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
  const bin = path.resolve(root, process.env.EELAB_BIN || 'build/eelab');
  if (!existsSync(bin)) throw new Error(`eelab binary not found at ${bin}: build it first or set EELAB_BIN`);
  const dir = mkdtempSync(path.join(tmpdir(), 'eelab-e2e-'));
  const child = spawn(bin, ['serve', '--port', '0', '--host', '127.0.0.1', '--db', path.join(dir, 'e2e.db'), '--web-root', path.join(root, 'web'), '--workers', '2'],
    { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`eelab serve did not start in 15 s:\n${log}`)), 15_000);
    const onData = (chunk) => {
      log += chunk;
      const m = log.match(/listening on (http:\/\/127\.0\.0\.1:\d+)/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', (c) => { log += c; });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`eelab serve exited (${code}):\n${log}`)); });
  });
  child.stdout.removeAllListeners('data');
  child.stdout.resume();
  child.stderr.resume();
  child.removeAllListeners('exit');
  process.env.EELAB_URL = url;
  return async () => {
    await new Promise((resolve) => {
      if (child.exitCode !== null) return resolve();
      child.once('exit', resolve);
      child.kill('SIGTERM');
      setTimeout(() => { if (child.exitCode === null) child.kill('SIGKILL'); }, 5000).unref();
    });
    rmSync(dir, { recursive: true, force: true });
  };
}
