// Small helpers shared by the views.

export const $ = (sel, root = document) => root.querySelector(sel);
export const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

/** Creates an element: h('td', {class: 'num'}, 'text', child, ...). */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') el.className = v;
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else if (v === true) el.setAttribute(k, '');
    else el.setAttribute(k, String(v));
  }
  for (const c of children.flat()) if (c !== undefined && c !== null && c !== false) el.append(c instanceof Node ? c : String(c));
  return el;
}

/** A number for display: 4 significant digits, exponent for very small/large, '—' for null. */
export function fmt(v, digits = 4) {
  if (v === null || v === undefined || v === '' || Number.isNaN(v)) return '—';
  if (typeof v !== 'number') return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-3) return v.toExponential(digits - 2);
  return Number(v.toPrecision(digits)).toString();
}

// Dotted paths as the server names fields: "gait.alpha_deg", "thrust.tau[0]".
function tokens(path) {
  const out = [];
  for (const part of path.split('.')) {
    const m = part.match(/^([^[\]]+)((?:\[\d+\])*)$/);
    if (!m) { out.push(part); continue; }
    out.push(m[1]);
    for (const idx of m[2].matchAll(/\[(\d+)\]/g)) out.push(Number(idx[1]));
  }
  return out;
}

export function getPath(obj, path) {
  let cur = obj;
  for (const t of tokens(path)) {
    if (cur === null || cur === undefined) return undefined;
    cur = cur[t];
  }
  return cur;
}

export function setPath(obj, path, value) {
  const ts = tokens(path);
  let cur = obj;
  ts.forEach((t, i) => {
    if (i === ts.length - 1) { cur[t] = value; return; }
    if (cur[t] === undefined) cur[t] = typeof ts[i + 1] === 'number' ? [] : {};
    cur = cur[t];
  });
  return obj;
}

export const shortId = (id) => (id && id.length > 10 ? `${id.slice(0, 4)}…${id.slice(-6)}` : id);

export function showErrors(box, messages) {
  box.replaceChildren(...messages.map((m) => h('p', {}, m)));
  box.hidden = messages.length === 0;
}
