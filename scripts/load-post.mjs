// POST throughput helper of scripts/load-server.sh (loopback only, bounded in count).
//   node scripts/load-post.mjs BASE_URL REQUEST_JSON COUNT CONCURRENCY
// Posts COUNT copies of the request with CONCURRENCY connections (a 503 is retried after its
// Retry-After), then waits until the server is idle. Prints one JSON line:
//   accepted, refused_503, post_s (first POST to last 201), done_s (first POST to idle),
//   accept_per_s, runs_per_s (completed runs per second over done_s), statuses.
import http from 'node:http';

const [base, bodyText, countText, concText] = process.argv.slice(2);
const url = new URL(base);
if (!['127.0.0.1', 'localhost', '::1'].includes(url.hostname)) throw new Error('loopback only');
const body = Buffer.from(bodyText);
const count = Number(countText);
const concurrency = Number(concText);
const agent = new http.Agent({ keepAlive: true, maxSockets: concurrency });

function call(method, path, payload) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: url.hostname, port: url.port, method, path, agent,
      headers: payload ? { 'Content-Type': 'application/json', 'Content-Length': payload.length } : {} }, (res) => {
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (c) => (text += c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, text }));
    });
    req.setTimeout(60000, () => req.destroy(new Error('timeout')));
    req.on('error', reject);
    req.end(payload);
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
let next = 0;
let accepted = 0;
let refused = 0;
const ids = [];
const t0 = performance.now();
let tLast = t0;
await Promise.all(Array.from({ length: concurrency }, async () => {
  while (next < count) {
    next += 1;
    for (let attempt = 0; attempt < 1000; ++attempt) {
      const r = await call('POST', '/api/v1/runs', body);
      if (r.status === 201) {
        accepted += 1;
        ids.push(JSON.parse(r.text).id);
        tLast = performance.now();
        break;
      }
      if (r.status === 503) {
        refused += 1;
        await sleep(1000 * Number(r.headers['retry-after'] ?? 1) / 20);
        continue;
      }
      throw new Error(`POST: ${r.status} ${r.text.slice(0, 200)}`);
    }
  }
}));
const deadline = Date.now() + 600000;
for (;;) {
  const h = JSON.parse((await call('GET', '/api/v1/health')).text);
  if (h.queued === 0 && h.running === 0) break;
  if (Date.now() > deadline) throw new Error('the runs did not finish in 10 minutes');
  await sleep(20);
}
const tDone = performance.now();
const statuses = {};
for (const id of ids.slice(0, 50)) {
  const s = JSON.parse((await call('GET', `/api/v1/runs/${id}`)).text).status;
  statuses[s] = (statuses[s] ?? 0) + 1;
}
agent.destroy();
const postS = (tLast - t0) / 1000;
const doneS = (tDone - t0) / 1000;
console.log(JSON.stringify({ accepted, refused_503: refused, post_s: postS, done_s: doneS,
  accept_per_s: accepted / postS, runs_per_s: accepted / doneS, statuses_of_first_50: statuses }));
