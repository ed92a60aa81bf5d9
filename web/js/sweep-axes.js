// The fields a sweep axis can vary, per robot: the registry's fields that carry sweep defaults
// (robots.js), one per vector element, then the common ones of the form. Each as {path (as the
// axis names it), full (the request path the server's errors use), name, sym (plots), unit, type
// ('int' | 'num' | 'string'), def (the values a new axis starts with)}.
import { loadRobots, scalars, shortTitle } from './robots.js';
import { fmt } from './util.js';

const COMMON = [{ path: 'stop.distance_m', full: 'stop.distance_m', name: 'Distance to travel', sym: 'd', unit: 'm', type: 'num', def: { from: 1, to: 4, count: 4 } }];
const TYPE = { integer: 'int', choice: 'string' };
let catalogue = new Map(); // robot name -> its axis fields
let registry = [];

/** Waits for the registry (robots.js fetches it once); afterwards axisFields and fieldOf know every robot's fields. */
export function loadAxes() {
  return loadRobots().then((list) => {
    registry = list;
    catalogue = new Map(list.map((r) => [r.name, [
      ...scalars(r).filter((s) => s.sweep).map((s) => ({
        path: s.field.axis ?? s.path, full: s.path, name: s.label, sym: s.symbol, unit: s.unit, type: TYPE[s.type] ?? 'num', def: s.sweep,
      })),
      ...COMMON]]));
    return list;
  });
}

/** A request's robot as the views name it ("Snake robot"); without one, the server's default (the first). */
export function robotTitle(name) {
  const r = registry.find((x) => x.name === name) ?? (name ? null : registry[0]);
  return r ? shortTitle(r) : name ?? '';
}

export const axisFields = (robot) => catalogue.get(robot) ?? COMMON;

const known = () => [...catalogue.values()].flat();
/** The server names an axis by its full path in errors ("links" → "snake.links"). */
export const canonical = (path) => known().find((f) => f.path === path)?.full ?? path;

export function fieldOf(path) {
  const full = canonical(path);
  return known().find((f) => f.full === full) ?? { path, full: path, name: path, sym: path, unit: '', type: 'num', def: {} };
}

/** "α (deg)" for a plot axis. */
export const withUnit = (f) => (f.unit ? `${f.sym} (${f.unit})` : f.sym);
/** "90 deg", "10" (a count has no unit after it), "eel". */
export const valueText = (f, v) => `${typeof v === 'number' ? fmt(v) : v}${f.unit && f.unit !== 'count' ? ` ${f.unit}` : ''}`;
