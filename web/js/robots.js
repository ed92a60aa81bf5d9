// The robot registry as the dashboard reads it: GET /api/v1/robots (each robot's name, title and
// fields with labels, units, defaults and limits), fetched once. The new-run form, the sweep
// form (robots, base fields, axes), the live view's sliders and the snake-vs-ROV table are
// rendered from it.
//
// Beyond the form, each field may carry (api/robot_registry.hpp, RobotField; a vector: one per
// element, null where none): symbol (the short name of plots and the event log, "α"), sweep (the
// values a new sweep axis starts with: {from, to, count} or {list}, first: on a new form), base
// (a base field of the sweep form: true or {choices}), live (its slider in the live view: {min,
// max, step, id, blend_s, label}) and axis (the sweep's short name of the axis).
import { robots as fetchRobots } from './api.js';

let loading = null;

/** The registry's robots, [{name, title, fields: [...]}], each field with the entries above. */
export function loadRobots() {
  loading = loading || fetchRobots().then(({ robots }) => robots);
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
