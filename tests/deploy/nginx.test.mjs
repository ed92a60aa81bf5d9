// deploy/nginx/eelab.conf for real: Debian's nginx terminates TLS (a self-signed certificate made
// with openssl) in front of `eelab serve` on loopback with a write token. HTTPS reads and writes,
// the token rule, the Host and Origin checks with the public name, and a WebSocket (WSS) stream
// through the proxy. Loopback only; every wait is bounded.
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import https from 'node:https';
import net from 'node:net';
import path from 'node:path';
import { after, before, test } from 'node:test';
import WebSocket from 'ws';

import { REPO, freePort, makeTemp, rmTemp, sleep, startServer } from '../integration/lib/procs.mjs';

const TOKEN = 'nginx-test-token-0123456789';
let dir, server, nginx, port, ca;

function request(method, p, { body, headers = {} } = {}) {
  return new Promise((resolve, reject) => {
    const req = https.request({ host: '127.0.0.1', port, method, path: p, ca, servername: 'localhost',
      headers: { host: `localhost:${port}`, ...headers } }, (res) => {
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (c) => (text += c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, text }));
    });
    req.setTimeout(20000, () => req.destroy(new Error('timeout')));
    req.once('error', reject);
    req.end(body);
  });
}

before(async () => {
  dir = makeTemp('eelab-nginx-');
  // A self-signed certificate for localhost and 127.0.0.1.
  const gen = spawnSync('openssl', ['req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-days', '1', '-subj', '/CN=localhost',
    '-addext', 'subjectAltName=DNS:localhost,IP:127.0.0.1', '-keyout', path.join(dir, 'key.pem'), '-out', path.join(dir, 'cert.pem')],
  { encoding: 'utf8', timeout: 60000 });
  assert.equal(gen.status, 0, gen.stderr);
  ca = fs.readFileSync(path.join(dir, 'cert.pem'));
  fs.writeFileSync(path.join(dir, 'token'), `${TOKEN}\n`);
  port = await freePort();
  server = await startServer({ db: path.join(dir, 'n.db'), args: ['--auth-token-file', path.join(dir, 'token'),
    '--allowed-hosts', `localhost:${port}`, '--allowed-origins', `https://localhost:${port}`] });
  // deploy/nginx/eelab.conf with this test's name, port, certificate and upstream.
  const site = fs.readFileSync(path.join(REPO, 'deploy/nginx/eelab.conf'), 'utf8')
    .replace('listen 443 ssl;', `listen 127.0.0.1:${port} ssl;`)
    .replace('server_name lab.example.org;', 'server_name localhost;')
    .replace('/etc/ssl/certs/lab.example.org.pem', path.join(dir, 'cert.pem'))
    .replace('/etc/ssl/private/lab.example.org.key', path.join(dir, 'key.pem'))
    .replace('proxy_pass http://127.0.0.1:8080;', `proxy_pass http://127.0.0.1:${server.port};`);
  assert.ok(site.includes(`proxy_pass http://127.0.0.1:${server.port};`), 'the upstream line of deploy/nginx/eelab.conf changed');
  fs.writeFileSync(path.join(dir, 'site.conf'), site);
  fs.writeFileSync(path.join(dir, 'nginx.conf'), `daemon off;
worker_processes 1;
pid ${dir}/nginx.pid;
error_log ${dir}/error.log warn;
events { worker_connections 64; }
http {
  access_log ${dir}/access.log;
  client_body_temp_path ${dir}/body; proxy_temp_path ${dir}/proxy;
  fastcgi_temp_path ${dir}/fcgi; uwsgi_temp_path ${dir}/uwsgi; scgi_temp_path ${dir}/scgi;
  include ${dir}/site.conf;
}
`);
  const check = spawnSync('nginx', ['-t', '-p', dir, '-c', path.join(dir, 'nginx.conf')], { encoding: 'utf8' });
  assert.equal(check.status, 0, `nginx -t: ${check.stderr}`);
  nginx = spawn('nginx', ['-p', dir, '-c', path.join(dir, 'nginx.conf')], { stdio: 'ignore' });
  for (let i = 0; i < 100; ++i) {
    const open = await new Promise((resolve) => {
      const s = net.connect(port, '127.0.0.1', () => { s.destroy(); resolve(true); });
      s.once('error', () => resolve(false));
    });
    if (open) return;
    await sleep(100);
  }
  throw new Error(`nginx did not listen: ${fs.existsSync(path.join(dir, 'error.log')) ? fs.readFileSync(path.join(dir, 'error.log'), 'utf8') : ''}`);
});

after(async () => {
  if (nginx) {
    nginx.kill('SIGTERM');
    await new Promise((resolve) => { nginx.once('exit', resolve); setTimeout(resolve, 5000); });
  }
  if (server) await server.stop();
  rmTemp(dir);
});

test('HTTPS through nginx: reads, a write with the token (and without: 401), a foreign Host: 403', async () => {
  const health = await request('GET', '/api/v1/health');
  assert.equal(health.status, 200, health.text);
  const json = { 'content-type': 'application/json', origin: `https://localhost:${port}` };
  const denied = await request('POST', '/api/v1/runs', { body: '{}', headers: json });
  assert.equal(denied.status, 401, denied.text);
  const made = await request('POST', '/api/v1/runs', { body: '{"stop": {"distance_m": 0.2}}', headers: { ...json, authorization: `Bearer ${TOKEN}` } });
  assert.equal(made.status, 201, made.text);
  const foreign = await request('GET', '/api/v1/health', { headers: { host: 'evil.example' } });
  assert.equal(foreign.status, 403, foreign.text);
  const crossSite = await request('POST', '/api/v1/runs', { body: '{}', headers: { ...json, origin: 'https://evil.example', authorization: `Bearer ${TOKEN}` } });
  assert.equal(crossSite.status, 403, crossSite.text);
});

test('a WSS stream through nginx: the replay of a finished run arrives whole', async () => {
  const made = await request('POST', '/api/v1/runs', { body: '{"stop": {"distance_m": 0.3}, "output": {"rate_hz": 50}}',
    headers: { 'content-type': 'application/json', authorization: `Bearer ${TOKEN}` } });
  assert.equal(made.status, 201, made.text);
  const { id } = JSON.parse(made.text);
  let run;
  for (let i = 0; i < 200; ++i) {
    run = JSON.parse((await request('GET', `/api/v1/runs/${id}`)).text);
    if (run.finished_at) break;
    await sleep(50);
  }
  assert.equal(run.status, 'completed');
  const samples = JSON.parse((await request('GET', `/api/v1/runs/${id}/samples`)).text).rows.length;
  const ws = new WebSocket(`wss://localhost:${port}/api/v1/runs/${id}/stream?since=-1`, { ca, headers: { origin: `https://localhost:${port}` } });
  const kinds = {};
  await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no summary frame in 20 s: ${JSON.stringify(kinds)}`)), 20000);
    ws.on('message', (data) => {
      const msg = JSON.parse(String(data));
      kinds[msg.type] = (kinds[msg.type] || 0) + 1;
      if (msg.type === 'summary') { clearTimeout(timer); resolve(); }
    });
    ws.once('error', (e) => { clearTimeout(timer); reject(e); });
  });
  ws.close();
  assert.equal(kinds.hello, 1);
  assert.equal(kinds.state, samples, JSON.stringify(kinds));  // one state frame per stored sample
});
