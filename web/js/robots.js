// The robot registry as the dashboard reads it: GET /api/v1/robots (each robot's name, title and
// fields with labels, units, defaults and limits), fetched once. The new-run form, the sweep
// form (robots, base fields, axes), the live view's sliders and the snake-vs-ROV table are
// rendered from it.
//
// Four things per field the registry does not serve yet are added here, by request path, where a
// field lacks them (the server's value wins once it sends one; then delete the entry):
//   symbol  the short name of plots, legends and the event log ("α"); a vector: one per element
//   sweep   the values a new sweep axis over it starts with: {from, to, count} or {list}, and
//           first: true on the axes a new sweep form starts with; a vector: one per element (null:
//           not an axis)
//   base    a base field of the sweep form (the preset's value, changeable): true, or {choices}
//           to offer only some of a choice's values
//   live    a slider in the live view (a field a running session's PATCH /inputs takes):
//           {min, max, step, id, blend_s, label (when not the field's)}; a vector: one per element
//           (null: no slider)
import { robots as fetchRobots } from './api.js';

const ANGLE = (min, max, step) => ({ min, max, step, blend_s: 0.5 });
const PENDING = {
  'snake.links': { symbol: 'n', sweep: { list: '5, 10, 20' }, axis: 'links', base: true }, // axis: the sweep's short name (docs/sweeps.md)
  'gait.pattern': { symbol: 'pattern', sweep: { list: 'lateral, eel' }, base: { choices: ['lateral', 'eel'] } },
  'gait.alpha_deg': { symbol: 'α', sweep: { from: 20, to: 40, count: 3, first: true }, live: { ...ANGLE(0, 90, 1), id: 'alpha' } },
  'gait.omega_deg_s': { symbol: 'ω', sweep: { from: 60, to: 180, count: 3, first: true }, live: { ...ANGLE(10, 360, 5), id: 'omega' } },
  'gait.delta_deg': { symbol: 'δ', sweep: { from: 20, to: 60, count: 3 }, live: { ...ANGLE(0, 180, 1), id: 'delta' } },
  'gait.gamma_deg': { symbol: 'γ', sweep: { from: -10, to: 10, count: 3 }, live: { ...ANGLE(-30, 30, 1), id: 'gamma' } },
  'snake.kp': { symbol: 'kp', sweep: { from: 100, to: 300, count: 3 } },
  'snake.kd': { symbol: 'kd', sweep: { from: 2, to: 8, count: 3 } },
  'thrust.tau': {
    symbol: ['τx', 'τy', 'τz', 'τK', 'τM', 'τN'],
    sweep: [{ from: 1000, to: 4000, count: 4, first: true }, ...Array(2).fill({ from: -500, to: 500, count: 3 }), ...Array(3).fill({ from: -100, to: 100, count: 3 })],
    live: [{ min: -5000, max: 5000, step: 100, id: 'taux', label: 'τx surge thrust' }, null, null, null, null, null],
  },
};

let loading = null;

/** The registry's robots, [{name, title, fields: [...]}], each field with the entries above. */
export function loadRobots() {
  loading = loading || fetchRobots().then(({ robots }) => robots.map((r) => ({
    ...r, fields: r.fields.map((f) => ({ ...PENDING[f.path], ...f })),
  })));
  loading.catch(() => { loading = null; }); // a failed fetch is tried again next time
  return loading;
}

/** The robot's title without its parenthesis: "Snake robot", "ROV". */
export const shortTitle = (r) => r.title.replace(/\s*\(.*\)\s*$/, '');

/**
 * A robot's fields one scalar at a time, as {path, key, label, symbol, unit, type, field, index,
 * sweep, live}: a vector's elements become thrust.tau[0], thrust.tau[1], ... with their parts'
 * labels and units; matrices are left out.
 */
export function scalars(r) {
  return r.fields.flatMap((f) => {
    if (f.type === 'matrix') return [];
    if (f.type !== 'vector') return [{ path: f.path, key: f.key, label: f.label, symbol: f.symbol ?? f.label, unit: f.unit, type: f.type, field: f, index: null, sweep: f.sweep ?? null, live: f.live ?? null }];
    const at = (v, i) => (Array.isArray(v) ? v[i] ?? null : null);
    return (f.parts || []).map((p, i) => ({
      path: `${f.path}[${i}]`, key: `${f.key}-${i}`, label: p.label, symbol: at(f.symbol, i) ?? p.label, unit: p.unit, type: 'number',
      field: f, index: i, sweep: at(f.sweep, i), live: at(f.live, i),
    }));
  });
}
