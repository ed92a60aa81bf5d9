// The helpers the integration tests rely on: the CSV parser (RFC 4180 cases), the bit-for-bit
// comparison and the reference sort.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { bitDiff } from './lib/bits.mjs';
import { csvObjects, parseCsv } from './lib/csv.mjs';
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
