// The live view's input sliders: one group per robot of the registry (robots.js), a slider per
// field a running session takes in PATCH /inputs (its `live` entry: range, step, id, blend), set
// from the run's normalized request; a change is sent as {<path>: value} (a vector element as the
// whole vector), and the stream's "inputs" events are described for the event log.
import { loadRobots, scalars } from './robots.js';
import { h, fmt, getPath, setPath } from './util.js';

const SHORT_UNIT = { deg: '°', 'deg/s': '°/s' };
const unitAfter = (unit) => SHORT_UNIT[unit] ?? (unit ? ` ${unit}` : '');

let ready = Promise.resolve();
const groups = new Map(); // robot name -> {el, items: [{x, input, output}]}
let shown = null; // {robot, vectors: path -> the vector as last sent, last: path -> value}

function debounce(fn, ms) {
  let t;
  return (...a) => { clearTimeout(t); t = setTimeout(() => fn(...a), ms); };
}

/** The PATCH /inputs body that sets x to v (null without a run on screen). */
function bodyOf(x, v) {
  if (!shown) return null;
  if (x.index === null) {
    const body = setPath({}, x.path, v);
    if (x.live.blend_s !== undefined) body.blend_s = x.live.blend_s;
    return body;
  }
  const vector = shown.vectors.get(x.field.path);
  if (!vector) return null;
  vector[x.index] = v;
  return setPath({}, x.field.path, vector.slice());
}

function slider(x, send) {
  const id = `s-${x.live.id}`;
  const value = x.index === null ? x.field.default : x.field.default?.[x.index];
  const input = h('input', { type: 'range', id, min: x.live.min, max: x.live.max, step: x.live.step, value: value ?? x.live.min,
    disabled: true, 'data-testid': `slider-${x.live.id}` });
  const output = h('output', { for: id, id: `o-${x.live.id}` }, String(input.value));
  input.addEventListener('input', () => { output.value = input.value; });
  input.addEventListener('change', debounce(() => {
    const body = bodyOf(x, Number(input.value));
    if (body) send(body, `${x.symbol} = ${input.value}${unitAfter(x.unit)}`);
  }, 200));
  const el = h('div', { class: 'slider' }, h('label', { for: id }, `${x.live.label ?? x.label} `, h('span', { class: 'unit' }, `(${x.unit})`)), input, output);
  return { x, input, output, el };
}

/** Renders the groups into box once the registry is there; send(body, what) sends a change. */
export function initSliders(box, send) {
  ready = loadRobots().then((list) => {
    for (const r of list) {
      const items = scalars(r).filter((x) => x.live).map((x) => slider(x, send));
      const el = h('div', { class: 'sliders', id: `sliders-${r.name}`, hidden: true }, ...items.map((i) => i.el));
      box.append(el);
      groups.set(r.name, { el, items });
    }
  }, () => {}); // without the registry there are no sliders (the run form says why)
}

/** Shows the group of run.robot with the values of its normalized request. */
export function showSliders(run) {
  const me = { robot: run.robot, vectors: new Map(), last: new Map() };
  shown = me;
  ready.then(() => {
    if (shown !== me) return;
    const req = run.normalized_request || {};
    for (const [name, g] of groups) g.el.hidden = name !== run.robot;
    for (const { x, input, output } of groups.get(run.robot)?.items || []) {
      if (x.index !== null && !me.vectors.has(x.field.path)) me.vectors.set(x.field.path, [...(getPath(req, x.field.path) || [])]);
      const v = getPath(req, x.path);
      me.last.set(x.path, v);
      if (typeof v !== 'number') continue;
      input.min = String(Math.min(Number(input.min), v));
      input.max = String(Math.max(Number(input.max), v));
      input.value = String(v);
      output.value = String(v);
    }
  });
}

export function hideSliders() { shown = null; }

/** The parts of an "inputs" event the log shows: each slider field that changed, each vector sent. */
export function describeInputs(ev) {
  const parts = [];
  if (!shown) return parts;
  const vectors = new Set();
  for (const { x } of groups.get(shown.robot)?.items || []) {
    if (x.index !== null) {
      const v = getPath(ev, x.field.path);
      if (Array.isArray(v) && !vectors.has(x.field.path)) parts.push(`${x.field.label} = [${v.map((e) => fmt(e)).join(', ')}] ${x.field.unit}`);
      vectors.add(x.field.path);
      continue;
    }
    const v = getPath(ev, x.path);
    if (v !== undefined && shown.last.has(x.path) && v !== shown.last.get(x.path)) parts.push(`${x.symbol} = ${fmt(v)}${unitAfter(x.unit)}`);
    if (v !== undefined) shown.last.set(x.path, v);
  }
  return parts;
}
