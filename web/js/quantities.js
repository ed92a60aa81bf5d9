// The quantities the views show, once: [key, label, unit] of a run's results (the keys of the
// result document, of the store's summary and of a sweep's result rows), the "label (unit)" of a
// column or row header, the placeholder row of an empty table, and the guard that drops the answer
// of a request overtaken by a newer one (quick clicks, a view left while its fetch was under way).
import { h } from './util.js';

/** A run's results: [key, label, unit]; '–' marks a dimensionless number, '' a value without unit. */
export const RESULTS = [
  ['distance_m', 'Distance', 'm'], ['time_s', 'Time', 's'], ['energy_j', 'Energy E', 'J'], ['cot', 'COT', '–'],
  ['mean_power_w', 'Mean power', 'W'], ['mean_speed_m_s', 'Mean speed', 'm/s'], ['max_speed_m_s', 'Max speed', 'm/s'],
  ['energy_balance_residual', 'Energy-balance residual', '–'], ['mass_kg', 'Mass', 'kg'],
];
const BY_KEY = new Map(RESULTS.map((q) => [q[0], q]));

/**
 * The quantities of `keys`, in that order, as [key, label, unit]; a key may come as [key, label] to
 * name it differently in one view (a narrow column: 'Mean P'). An unknown key is an error (a typo
 * would otherwise show an empty column).
 */
export function quantities(...keys) {
  return keys.map((k) => {
    const [key, label] = Array.isArray(k) ? k : [k];
    const q = BY_KEY.get(key);
    if (!q) throw new Error(`quantities: no quantity ${key}`);
    return [key, label ?? q[1], q[2]];
  });
}

/** " (unit)" after a label, or '' for a quantity without unit. */
export const unitSuffix = (unit) => (unit ? ` (${unit})` : '');

/** A header's content: the label, then the unit in a span.unit ("Energy E (J)"). */
export const unitLabel = (label, unit) => [label, unit ? h('span', { class: 'unit' }, unitSuffix(unit)) : ''];

/** A header cell: <th scope=col|row>label <span class=unit>(unit)</span></th>. */
export const headerCell = (label, unit, attrs = {}) => h('th', { scope: 'col', ...attrs }, ...unitLabel(label, unit));

/** The one row of a table without rows: a cell over all `columns` saying why. */
export const emptyRow = (columns, text) => h('tr', {}, h('td', { colspan: columns, class: 'empty' }, text));

/**
 * The stale-response guard: `const fresh = guard.begin()` before a request, `if (!fresh()) return`
 * after each await. A later begin() or a cancel() (the view left) makes every earlier `fresh` false.
 */
export function newestOnly() {
  let seq = 0;
  return {
    begin() { const my = ++seq; return () => my === seq; },
    cancel() { seq++; },
  };
}
