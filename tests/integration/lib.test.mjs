// The helpers the integration tests rely on: the CSV parser (RFC 4180 cases), the bit-for-bit
// comparison, the reference sort, and the mapping of database paths to PostgreSQL databases.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { test } from 'node:test';

import { bitDiff } from './lib/bits.mjs';
import { csvObjects, parseCsv } from './lib/csv.mjs';
import { dbTarget, makeTemp, ON_POSTGRES, PG_URL, redactUrl, rmTemp, withDatabase } from './lib/procs.mjs';
import { referenceSort } from './lib/util.mjs';

test('plain records, CRLF and LF, final line break optional', () => {
  assert.deepEqual(parseCsv('a,b\r\n1,2\r\n'), [['a', 'b'], ['1', '2']]);
  assert.deepEqual(parseCsv('a,b\n1,2'), [['a', 'b'], ['1', '2']]);
  assert.deepEqual(parseCsv(''), []);
});

test('empty fields, including a trailing one', () => {
  assert.deepEqual(parseCsv('a,,c\r\n,,\r\n'), [['a', '', 'c'], ['', '', '']]);
  assert.deepEqual(parseCsv('x,\r\n'), [['x', '']]);
});

test('quoted fields with commas, quotes and line breaks', () => {
  assert.deepEqual(parseCsv('"a,b","say ""hi""","line1\r\nline2"\r\n'), [['a,b', 'say "hi"', 'line1\r\nline2']]);
  assert.deepEqual(parseCsv('"",x\r\n'), [['', 'x']]);
  assert.deepEqual(parseCsv('"["tag"]"'.replace('"["tag"]"', '"[""tag""]"')), [['["tag"]']]);
});

test('malformed CSV is refused', () => {
  assert.throws(() => parseCsv('a"b,c\r\n'), SyntaxError);
  assert.throws(() => parseCsv('"abc\r\n'), SyntaxError);
  assert.throws(() => parseCsv('"a"b,c\r\n'), SyntaxError);
  assert.throws(() => parseCsv('a\rb\r\n'), SyntaxError);
});

test('csvObjects checks the width of every row', () => {
  assert.deepEqual(csvObjects('h1,h2\r\n1,2\r\n').objects, [{ h1: '1', h2: '2' }]);
  assert.throws(() => csvObjects('h1,h2\r\n1\r\n'), /row 1 has 1 fields/);
});

test('bitDiff: equal values, and every kind of difference', () => {
  assert.deepEqual(bitDiff({ a: [1, 0.1, null, 'x'], b: { c: true } }, { b: { c: true }, a: [1, 0.1, null, 'x'] }), []);
  assert.equal(bitDiff(0, -0).length, 1, '0 and -0 differ');
  assert.equal(bitDiff(0.1 + 0.2, 0.3).length, 1, 'one ulp differs');
  assert.equal(bitDiff({ a: 1 }, { a: 1, b: 2 }).length, 1, 'a missing key');
  assert.equal(bitDiff([1, 2], [1, 2, 3]).length, 1, 'a shorter array');
  assert.equal(bitDiff({ a: '1' }, { a: 1 }).length, 1, 'a string is not a number');
});

test('referenceSort: ties by id in the sort direction, nulls last both ways', () => {
  const rows = [{ id: 'b', v: 1 }, { id: 'a', v: 1 }, { id: 'c', v: null }, { id: 'd', v: 0 }];
  assert.deepEqual([...rows].sort(referenceSort('v', (r) => r.v)).map((r) => r.id), ['d', 'a', 'b', 'c']);
  assert.deepEqual([...rows].sort(referenceSort('-v', (r) => r.v)).map((r) => r.id), ['b', 'a', 'd', 'c']);
});

test('redactUrl drops the password only; withDatabase replaces the database name only', () => {
  assert.equal(redactUrl('postgresql://lab:s3cret@db.example:5433/eelab'), 'postgresql://lab@db.example:5433/eelab');
  assert.equal(redactUrl('postgresql://lab@db.example/eelab'), 'postgresql://lab@db.example/eelab');
  assert.equal(redactUrl('/tmp/x/runs.db'), '/tmp/x/runs.db');
  assert.equal(withDatabase('postgresql://postgres@127.0.0.1:5432/postgres', 'eelab_it_1_0'),
    'postgresql://postgres@127.0.0.1:5432/eelab_it_1_0');
  assert.equal(withDatabase('postgresql://u@h:1/postgres?sslmode=disable', 'x'), 'postgresql://u@h:1/x?sslmode=disable');
});

test('dbTarget: a path itself on SQLite; on PostgreSQL one fresh database per path, the same one again for the same path', () => {
  const dir = makeTemp();
  try {
    const a = path.join(dir, 'a.db');
    const b = path.join(dir, 'b.db');
    if (!ON_POSTGRES) {
      assert.equal(dbTarget(a), a);
      return;
    }
    const ua = dbTarget(a);
    assert.equal(dbTarget(a), ua);
    const ub = dbTarget(b);
    assert.notEqual(ub, ua);
    for (const u of [ua, ub]) {
      assert.match(u, /^postgresql:\/\/.*\/eelab_it_\d+_\d+$/);
      // The database exists and is empty (psql, independent of the helper).
      const r = spawnSync('/usr/lib/postgresql/15/bin/psql', ['-X', '-At', '-d', u, '-c',
        "SELECT count(*) FROM information_schema.tables WHERE table_schema = 'public'"], { encoding: 'utf8', timeout: 30000 });
      assert.equal(r.status, 0, r.stderr);
      assert.equal(r.stdout.trim(), '0');
    }
    const host = PG_URL.slice(0, PG_URL.lastIndexOf('/'));  // the same server as EELAB_TEST_PG_URL
    assert.ok(ua.startsWith(`${host}/`) && ub.startsWith(`${host}/`), `${ua} ${ub} on ${redactUrl(PG_URL)}`);
  } finally {
    rmTemp(dir);
  }
});
