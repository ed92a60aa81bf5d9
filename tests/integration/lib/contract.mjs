// Checking answers against api/openapi.yaml.
//
// Through Prism (`prism proxy ... --errors`): Prism validates the request and, once forwarded,
// the response. What it reports, and how this file turns it into test failures:
//   - a response that violates the spec: Prism replaces it with its own 500 problem of type
//     https://stoplight.io/prism/errors#VIOLATIONS (its `validation` lists the violations);
//   - a response whose status code the operation does not list: only a *warning* (the response
//     passes unchanged, even with --errors), visible in the `sl-violations` header;
//   - every violation, errors and warnings, in the `sl-violations` response header (JSON);
//   - a request that violates the spec: Prism answers 422 UNPROCESSABLE_ENTITY itself and does
//     not forward it; a path or method the spec lacks: 404/405 NO_PATH/NO_METHOD_MATCHED_ERROR.
// checkPrism() fails on any of these, warnings included, unless the test says it expects
// Prism's own answer.
//
// Directly (for what Prism cannot carry: malformed JSON, which Prism never answers, and paths
// outside the spec), checkDirect() does the same checks with openapi-backend's validators.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import * as yaml from 'js-yaml';
import OpenAPIBackend from 'openapi-backend';

import { client } from './http.mjs';
import { SPEC_PATH } from './procs.mjs';

export const PRISM_ERROR = 'https://stoplight.io/prism/errors#';

export class ContractViolation extends assert.AssertionError {
  constructor(message) {
    super({ message });
    this.name = 'ContractViolation';
  }
}

export function loadSpec() {
  return yaml.load(fs.readFileSync(SPEC_PATH, 'utf8'));
}

export function slViolations(res) {
  const h = res.headers['sl-violations'];
  if (!h) return [];
  const text = String(h);
  try {
    return JSON.parse(text);
  } catch {
    return [{ severity: 'Error', message: text.slice(0, 2000) }]; // "Too many violations! ..." (truncated)
  }
}

export function prismAnswerType(res) {
  const t = res.json?.type;
  return typeof t === 'string' && t.startsWith(PRISM_ERROR) ? t.slice(PRISM_ERROR.length) : null;
}

function describe(res, what) {
  return `${what} -> ${res.status} ${String(res.text).slice(0, 600)}`;
}

// Fails unless the response came from the server and Prism found nothing wrong with it.
export function checkPrism(res, what) {
  const v = slViolations(res);
  if (v.length) throw new ContractViolation(`${what}: Prism reports spec violations: ${JSON.stringify(v)}\n${describe(res, what)}`);
  const own = prismAnswerType(res);
  if (own) throw new ContractViolation(`${what}: Prism answered itself (${own}): ${JSON.stringify(res.json)}`);
  return res;
}

// Fails unless Prism refused the request as violating the spec (422 UNPROCESSABLE_ENTITY, not
// forwarded). Returns Prism's list of what it found.
export function checkRefusedByPrism(res, what) {
  const own = prismAnswerType(res);
  if (own !== 'UNPROCESSABLE_ENTITY' || res.status !== 422)
    throw new ContractViolation(`${what}: expected the spec to refuse this request (Prism 422), got ${describe(res, what)}`);
  assert.ok(Array.isArray(res.json.validation) && res.json.validation.length > 0, `${what}: Prism's 422 lists nothing`);
  return res.json.validation;
}

// A client through Prism: every call is checked with checkPrism(), except that
//   opts.refused = true  expects checkRefusedByPrism() instead,
//   opts.prism = 'NO_METHOD_MATCHED_ERROR' (etc.) expects that answer of Prism's own.
export function prismClient(base, defaults = {}) {
  const c = client(base, defaults);
  const call = async (method, target, opts = {}) => {
    const { refused, prism, ...rest } = opts;
    const res = await c.call(method, target, rest);
    const what = `${method} ${target} (via Prism)`;
    if (refused) {
      res.prismValidation = checkRefusedByPrism(res, what);
    } else if (prism) {
      const own = prismAnswerType(res);
      if (own !== prism) throw new ContractViolation(`${what}: expected Prism's own ${prism}, got ${describe(res, what)}`);
    } else {
      checkPrism(res, what);
    }
    return res;
  };
  return {
    base,
    call,
    get: (t, o) => call('GET', t, o),
    post: (t, json, o = {}) => call('POST', t, { json, ...o }),
    patch: (t, json, o = {}) => call('PATCH', t, { json, ...o }),
    delete: (t, o) => call('DELETE', t, o),
  };
}

// Statuses any request can get (see info.description): they must be problem documents.
const GENERAL = new Set([400, 405, 408, 431, 503]);

function mediaBase(ct) {
  return String(ct ?? '').split(';')[0].trim().toLowerCase();
}

// openapi-backend over api/openapi.yaml: operation lookup, request and response validation.
export class SpecValidator {
  static async load() {
    const definition = loadSpec();
    const api = new OpenAPIBackend({
      definition: structuredClone(definition),
      strict: false,
      quick: true, // no OAS 3.0 validation of the document (it is 3.1; Spectral lints it)
      validate: true,
      coerceTypes: true,
      ajvOpts: { strict: false, allErrors: true },
      customizeAjv: (ajv) => {
        // RFC 3339 date-time, as the server writes it (and as Prism checks it).
        ajv.addFormat('date-time', /^\d{4}-\d{2}-\d{2}[Tt]\d{2}:\d{2}:\d{2}(\.\d+)?([Zz]|[+-]\d{2}:\d{2})$/);
        ajv.addFormat('date', /^\d{4}-\d{2}-\d{2}$/);
        return ajv;
      },
    });
    await api.init();
    return new SpecValidator(api, definition);
  }

  constructor(api, definition) {
    this.api = api;
    this.definition = definition;
  }

  operation(method, target) {
    const url = new URL(target, 'http://127.0.0.1');
    return this.api.router.matchOperation({ method: method.toLowerCase(), path: url.pathname, headers: {}, query: {} });
  }

  // Errors of a request against the spec ([] when it is valid).
  requestErrors({ method, target, headers = {}, body }) {
    const op = this.operation(method, target);
    if (!op) return [`no operation for ${method} ${target}`];
    const url = new URL(target, 'http://127.0.0.1');
    const query = {};
    for (const [k, v] of url.searchParams) query[k] = v;
    const r = this.api.validator.validateRequest(
      { method: method.toLowerCase(), path: url.pathname, query, headers: { 'content-type': 'application/json', ...headers }, body },
      op,
    );
    return r.valid ? [] : r.errors.map((e) => `${e.instancePath || ''} ${e.message}`);
  }

  // Problems of a response to (method, target) against the spec ([] when it conforms).
  responseErrors(method, target, res) {
    const op = this.operation(method, target);
    if (!op) return [`no operation for ${method} ${target}`];
    const responses = op.responses ?? {};
    const key = String(res.status);
    const spec = responses[key] ?? responses[`${key[0]}XX`] ?? responses.default;
    const errors = [];
    const ct = mediaBase(res.headers['content-type']);
    if (!spec) {
      if (!GENERAL.has(res.status)) return [`status ${res.status} is not documented for ${op.operationId}`];
      if (ct !== 'application/problem+json') errors.push(`general status ${res.status} is not a problem document (${ct})`);
      errors.push(...problemErrors(res));
      return errors;
    }
    const content = spec.content ?? {};
    const types = Object.keys(content);
    if (types.length === 0) {
      if (res.text.length) errors.push(`${op.operationId} ${key} has no body in the spec, got ${res.text.length} bytes`);
      return errors;
    }
    if (!types.includes(ct)) errors.push(`${op.operationId} ${key}: Content-Type ${ct} is not one of ${types.join(', ')}`);
    if (ct.endsWith('json') && ct !== 'application/x-ndjson') {
      if (res.json === undefined) errors.push(`${op.operationId} ${key}: body is not JSON (${res.jsonError})`);
      else {
        const validate = this.compiled(op, spec === responses[key] ? key : `${key[0]}XX`, ct);
        if (validate && !validate(res.json))
          errors.push(...validate.errors.map((e) => `${op.operationId} ${key}: body${e.instancePath} ${e.message}`));
      }
    }
    return errors;
  }

  // A compiled validator of one response body (openapi-backend dereferenced the definition in init()).
  compiled(op, status, ct) {
    this.cache ??= new Map();
    const k = `${op.operationId} ${status} ${ct}`;
    if (!this.cache.has(k)) {
      const schema = op.responses[status]?.content?.[ct]?.schema;
      this.cache.set(k, schema ? this.api.validator.getAjv('responseValidator').compile(schema) : null);
    }
    return this.cache.get(k);
  }
}

export function problemErrors(res) {
  const p = res.json;
  const errs = [];
  if (!p || typeof p !== 'object') return ['no problem document'];
  if (typeof p.type !== 'string') errs.push('problem.type is not a string');
  if (typeof p.title !== 'string') errs.push('problem.title is not a string');
  if (p.status !== res.status) errs.push(`problem.status ${p.status} != HTTP ${res.status}`);
  return errs;
}

// Asserts a response is a problem document of `status` (RFC 9457 fields, matching status).
export function assertProblem(res, status, what = '') {
  assert.equal(res.status, status, `${what} expected ${status}, got ${res.status}: ${res.text.slice(0, 400)}`);
  assert.equal(mediaBase(res.headers['content-type']), 'application/problem+json', `${what} content-type`);
  assert.deepEqual(problemErrors(res), [], `${what} problem document`);
  return res.json;
}

// A client straight to the server whose every answer is checked against the spec with
// openapi-backend (when the path is an API path the spec has).
export function directClient(base, validator, defaults = {}) {
  const c = client(base, defaults);
  const call = async (method, target, opts = {}) => {
    const { unchecked, ...rest } = opts;
    const res = await c.call(method, target, rest);
    if (!unchecked) {
      const errs = validator.responseErrors(method, target, res);
      if (errs.length) throw new ContractViolation(`${method} ${target} (direct): ${errs.join('; ')}\n${describe(res, method)}`);
    }
    return res;
  };
  return {
    base,
    call,
    get: (t, o) => call('GET', t, o),
    post: (t, json, o = {}) => call('POST', t, { json, ...o }),
    patch: (t, json, o = {}) => call('PATCH', t, { json, ...o }),
    delete: (t, o) => call('DELETE', t, o),
  };
}
