// The list of past sweeps (View 5), newest first, each with its axes, progress and status.
import { listSweeps } from './api.js';
import { fieldOf, loadAxes, robotTitle } from './sweep-axes.js';
import { emptyRow, newestOnly } from './quantities.js';
import { $, h, shortId } from './util.js';

/** "Snake robot: α (3) × ω (3)", "the paper's studies (quick)". */
export function describeSpec(spec) {
  if (spec?.study === 'paper') return `the paper's studies${spec.quick ? ' (quick)' : ''}`;
  const robotName = robotTitle(spec?.base?.robot);
  const axes = (spec?.axes || []).map((a) => `${fieldOf(a.path).sym} (${Array.isArray(a.values) ? a.values.length : '?'})`);
  return `${robotName}: ${axes.join(' × ') || 'no axes'}`;
}

const sweepHref = (s) => (s.spec?.study === 'paper' ? `#/paper/${s.id}` : `#/sweeps/${s.id}`);

const listing = newestOnly();

/** Lists the newest sweeps; the one with id currentId is marked. */
export async function loadList(currentId) {
  const body = $('#sw-list-body');
  const fresh = listing.begin();
  try {
    await loadAxes().catch(() => {}); // without the registry the axes are named by their paths
    const { items } = await listSweeps();
    if (!fresh()) return;
    const rows = items.map((s) => h('tr', { 'data-testid': 'sweep-list-row', 'data-id': s.id, 'data-status': s.status, class: currentId === s.id ? 'current' : undefined },
      h('td', {}, h('a', { href: sweepHref(s), title: s.id, 'aria-label': `Open sweep ${s.id}: ${describeSpec(s.spec)}` }, describeSpec(s.spec)),
        h('div', { class: 'muted small' }, new Date(s.created_at).toLocaleString(undefined, { dateStyle: 'short', timeStyle: 'medium' }), ' · ', shortId(s.id))),
      h('td', { class: 'num' }, `${s.done}/${s.total}`, s.failed ? h('div', { class: 'muted small' }, `${s.failed} failed`) : ''),
      h('td', {}, h('span', { class: 'badge', 'data-status': s.status }, s.status))));
    if (!rows.length) rows.push(emptyRow(3, 'No sweeps yet.'));
    body.replaceChildren(...rows);
  } catch (err) {
    if (!fresh()) return;
    body.replaceChildren(emptyRow(3, `Could not list the sweeps: ${err.message}`));
  }
}
