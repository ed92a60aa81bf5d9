// A small HTTP/1.1 client on node:http (loopback only): exact bytes out, exact bytes in.
import http from 'node:http';

const agent = new http.Agent({ keepAlive: true, maxSockets: 64 });

function isLoopback(url) {
  const host = new URL(url).hostname;
  return host === '127.0.0.1' || host === 'localhost' || host === '[::1]' || host.startsWith('127.');
}

// request(base, method, target, { json, body, headers, timeoutMs, keepAlive })
//   json: a value sent as JSON (Content-Type application/json unless headers say otherwise)
//   body: a string or Buffer sent as is
//   target: the request target as sent (path and query, no normalisation)
// Resolves with { status, headers (lower-case names), text, json (when the body is JSON), ms }.
export function request(base, method, target, { json, body, headers = {}, timeoutMs = 30000, keepAlive = true } = {}) {
  if (!isLoopback(base)) throw new Error(`refusing a non-loopback target ${base}`);
  const url = new URL(base);
  const hdrs = { ...headers };
  let payload = body;
  if (json !== undefined) {
    payload = JSON.stringify(json);
    if (!Object.keys(hdrs).some((k) => k.toLowerCase() === 'content-type')) hdrs['Content-Type'] = 'application/json';
  }
  if (payload !== undefined) payload = Buffer.isBuffer(payload) ? payload : Buffer.from(payload, 'utf8');
  // A header given as undefined is left out (e.g. 'Content-Length': undefined for a chunked body).
  if (payload !== undefined && !Object.keys(hdrs).some((k) => k.toLowerCase() === 'content-length'))
    hdrs['Content-Length'] = String(payload.length);
  for (const k of Object.keys(hdrs)) if (hdrs[k] === undefined) delete hdrs[k];
  const t0 = performance.now();
  return new Promise((resolve, reject) => {
    let answered = false; // a write error after the response arrived (server closed early) is not a failure
    const req = http.request(
      {
        host: url.hostname,
        port: url.port,
        method,
        path: target,
        headers: hdrs,
        agent: keepAlive ? agent : false,
        timeout: timeoutMs,
      },
      (res) => {
        answered = true;
        const chunks = [];
        res.on('data', (c) => chunks.push(c));
        res.on('end', () => {
          const raw = Buffer.concat(chunks);
          const text = raw.toString('utf8');
          const out = { status: res.statusCode, headers: res.headers, text, raw, ms: performance.now() - t0 };
          const ct = String(res.headers['content-type'] ?? '');
          if (/json/i.test(ct) && !/ndjson/i.test(ct) && text.length > 0) {
            try {
              out.json = JSON.parse(text);
            } catch (e) {
              out.jsonError = e.message;
            }
          }
          resolve(out);
        });
        res.on('error', reject);
      },
    );
    req.on('timeout', () => req.destroy(new Error(`${method} ${base}${target}: no answer in ${timeoutMs} ms`)));
    req.on('error', (e) => {
      if (!answered) reject(e);
    });
    if (payload !== undefined) req.write(payload);
    req.end();
  });
}

// A client bound to one base URL, with the usual verbs.
export function client(base, defaults = {}) {
  const call = (method, target, opts = {}) =>
    request(base, method, target, { ...defaults, ...opts, headers: { ...(defaults.headers ?? {}), ...(opts.headers ?? {}) } });
  return {
    base,
    call,
    get: (t, o) => call('GET', t, o),
    post: (t, json, o = {}) => call('POST', t, { json, ...o }),
    patch: (t, json, o = {}) => call('PATCH', t, { json, ...o }),
    delete: (t, o) => call('DELETE', t, o),
  };
}

// Sends raw bytes on a fresh TCP connection and returns what came back before the server closed
// it (or after `waitMs`): for requests node:http refuses to send.
export async function rawExchange(base, bytes, waitMs = 3000) {
  if (!isLoopback(base)) throw new Error(`refusing a non-loopback target ${base}`);
  const net = await import('node:net');
  const url = new URL(base);
  return new Promise((resolve, reject) => {
    const sock = net.connect({ host: url.hostname, port: Number(url.port) });
    const chunks = [];
    const timer = setTimeout(() => sock.destroy(), waitMs);
    sock.on('connect', () => sock.write(bytes));
    sock.on('data', (c) => chunks.push(c));
    sock.on('error', (e) => {
      clearTimeout(timer);
      if (chunks.length) resolve(Buffer.concat(chunks).toString('utf8'));
      else reject(e);
    });
    sock.on('close', () => {
      clearTimeout(timer);
      resolve(Buffer.concat(chunks).toString('utf8'));
    });
  });
}

export function closeAgents() {
  agent.destroy();
}
