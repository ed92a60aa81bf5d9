// Canvas drawings of the robots: the snake from above (x–y), the ROV from the side (x–z).

const BG = '#f4f8fb', GRID = '#dbe4ec', GRID_TEXT = '#6b7a89', TRAIL = '#e69f00', BODY = '#0b6e99', HEAD = '#d1495b';

/** Sizes the canvas backing store to its CSS size times the device pixel ratio; returns a 2D context in CSS px. */
function prepare(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(100, canvas.clientWidth || canvas.width), hgt = Math.max(100, canvas.clientHeight || canvas.height);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(hgt * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(hgt * dpr);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = BG;
  ctx.fillRect(0, 0, w, hgt);
  return { ctx, w, h: hgt };
}

/** World box → screen transform with equal scales; flipY: world up is screen up. */
function viewport(box, w, h, pad = 36) {
  const bw = Math.max(box.x1 - box.x0, 1e-6), bh = Math.max(box.y1 - box.y0, 1e-6);
  const s = Math.min((w - 2 * pad) / bw, (h - 2 * pad) / bh);
  const cx = (box.x0 + box.x1) / 2, cy = (box.y0 + box.y1) / 2;
  return { s, X: (x) => w / 2 + (x - cx) * s, Y: (y) => h / 2 - (y - cy) * s };
}

function niceStep(span) {
  const raw = span / 6, p = 10 ** Math.floor(Math.log10(raw)), m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function grid(ctx, v, w, h, unitX, unitY, fmtY = (y) => y, prefixY = '') {
  const step = niceStep(w / v.s);
  ctx.strokeStyle = GRID;
  ctx.lineWidth = 1;
  ctx.fillStyle = GRID_TEXT;
  ctx.font = '11px system-ui, sans-serif';
  // invert the transforms to find the visible world range
  const wx = (sx) => (sx - v.X(0)) / v.s, wy = (sy) => (v.Y(0) - sy) / v.s;
  for (let gx = Math.ceil(wx(0) / step) * step; gx <= wx(w); gx += step) {
    const sx = v.X(gx);
    ctx.beginPath(); ctx.moveTo(sx, 0); ctx.lineTo(sx, h); ctx.stroke();
    ctx.fillText(`${+gx.toFixed(3)} ${unitX}`, sx + 3, h - 4);
  }
  for (let gy = Math.ceil(wy(h) / step) * step; gy <= wy(0); gy += step) {
    const sy = v.Y(gy);
    ctx.beginPath(); ctx.moveTo(0, sy); ctx.lineTo(w, sy); ctx.stroke();
    if (sy > 40) ctx.fillText(`${prefixY}${+fmtY(gy).toFixed(3)} ${unitY}`, 4, sy - 3); // below the title
  }
}

function arrow(ctx, x0, y0, x1, y1, color, width = 2) {
  const a = Math.atan2(y1 - y0, x1 - x0), L = 9;
  ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = width;
  ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(x1, y1);
  ctx.lineTo(x1 - L * Math.cos(a - 0.4), y1 - L * Math.sin(a - 0.4));
  ctx.lineTo(x1 - L * Math.cos(a + 0.4), y1 - L * Math.sin(a + 0.4));
  ctx.closePath(); ctx.fill();
}

function polyline(ctx, pts, X, Y, color, width) {
  if (pts.length < 2) return;
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.lineJoin = 'round';
  ctx.beginPath();
  ctx.moveTo(X(pts[0][0]), Y(pts[0][1]));
  for (let i = 1; i < pts.length; i++) ctx.lineTo(X(pts[i][0]), Y(pts[i][1]));
  ctx.stroke();
}

const fmtNum = (x) => (typeof x === 'number' ? x.toFixed(2) : '—');

function label(ctx, text) {
  ctx.font = '12px system-ui, sans-serif';
  ctx.fillStyle = 'rgba(244, 248, 251, 0.85)';
  ctx.fillRect(4, 3, ctx.measureText(text).width + 8, 18);
  ctx.fillStyle = '#1d2b36';
  ctx.fillText(text, 8, 16);
}

/**
 * The snake from above. state: {links: [[x, y, θ_deg]...] | undefined, x, y, heading_deg};
 * trail: [[x, y]...] of the centre of mass; linkLength in m.
 */
export function drawSnake(canvas, { state, trail, linkLength = 0.28, nLinks = 10, note = '' }) {
  const { ctx, w, h } = prepare(canvas);
  const L = linkLength * nLinks;
  const pts = trail.slice();
  const segs = [];
  if (state?.links) {
    for (const [x, y, th] of state.links) {
      const c = Math.cos((th * Math.PI) / 180) * linkLength / 2, s = Math.sin((th * Math.PI) / 180) * linkLength / 2;
      segs.push([x - c, y - s, x + c, y + s]);
      pts.push([x - c, y - s], [x + c, y + s]);
    }
  }
  if (state) pts.push([state.x, state.y]);
  if (!pts.length) pts.push([0, 0]);
  const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  for (const [x, y] of pts) { box.x0 = Math.min(box.x0, x); box.x1 = Math.max(box.x1, x); box.y0 = Math.min(box.y0, y); box.y1 = Math.max(box.y1, y); }
  const minSpan = 1.2 * L;
  for (const [a, b] of [['x0', 'x1'], ['y0', 'y1']]) {
    const span = box[b] - box[a];
    if (span < minSpan) { const c = (box[a] + box[b]) / 2; box[a] = c - minSpan / 2; box[b] = c + minSpan / 2; }
  }
  const v = viewport(box, w, h);
  grid(ctx, v, w, h, 'm', 'm');
  polyline(ctx, trail, v.X, v.Y, TRAIL, 2);
  if (segs.length) {
    ctx.lineCap = 'round';
    ctx.strokeStyle = BODY;
    ctx.lineWidth = Math.max(4, Math.min(14, 0.09 * v.s));
    for (const [x0, y0, x1, y1] of segs) {
      ctx.beginPath(); ctx.moveTo(v.X(x0), v.Y(y0)); ctx.lineTo(v.X(x1), v.Y(y1)); ctx.stroke();
    }
    // Joints as small dots; the head is the end link further along the heading.
    ctx.fillStyle = '#ffffff';
    for (let i = 0; i + 1 < segs.length; i++) {
      ctx.beginPath(); ctx.arc(v.X(segs[i][2]), v.Y(segs[i][3]), 2, 0, 2 * Math.PI); ctx.fill();
    }
    const hd = ((state.heading_deg ?? 0) * Math.PI) / 180, ux = Math.cos(hd), uy = Math.sin(hd);
    const first = state.links[0], last = state.links[state.links.length - 1];
    const head = (last[0] - first[0]) * ux + (last[1] - first[1]) * uy >= 0 ? segs[segs.length - 1] : segs[0];
    const hx = (last[0] - first[0]) * ux + (last[1] - first[1]) * uy >= 0 ? [head[2], head[3]] : [head[0], head[1]];
    ctx.fillStyle = HEAD;
    ctx.beginPath(); ctx.arc(v.X(hx[0]), v.Y(hx[1]), Math.max(4, Math.min(9, 0.06 * v.s)), 0, 2 * Math.PI); ctx.fill();
  }
  if (state) {
    const hd = ((state.heading_deg ?? 0) * Math.PI) / 180, len = 0.35 * L;
    ctx.fillStyle = '#1d2b36';
    ctx.beginPath(); ctx.arc(v.X(state.x), v.Y(state.y), 3.5, 0, 2 * Math.PI); ctx.fill();
    arrow(ctx, v.X(state.x), v.Y(state.y), v.X(state.x + len * Math.cos(hd)), v.Y(state.y + len * Math.sin(hd)), HEAD);
  }
  label(ctx, `Snake robot, from above (x–y)${note ? ' — ' + note : ''}`);
}

/**
 * The ROV from the side: x to the right, depth z (NED, positive down) downward, so rising goes up.
 * state: {x, z, pitch_deg}; path: [[x, z]...].
 */
export function drawRov(canvas, { state, path, note = '' }) {
  const { ctx, w, h } = prepare(canvas);
  const BODY_L = 2.2, BODY_H = 1.2; // m, a schematic hull
  const pts = path.map(([x, z]) => [x, -z]);
  if (state) pts.push([state.x, -state.z]);
  if (!pts.length) pts.push([0, 0]);
  const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  for (const [x, y] of pts) { box.x0 = Math.min(box.x0, x); box.x1 = Math.max(box.x1, x); box.y0 = Math.min(box.y0, y); box.y1 = Math.max(box.y1, y); }
  box.x0 -= BODY_L; box.x1 += BODY_L; box.y0 -= BODY_L; box.y1 += BODY_L;
  const v = viewport(box, w, h);
  grid(ctx, v, w, h, 'm', 'm', (y) => -y, 'z = ');
  polyline(ctx, pts.slice(0, path.length), v.X, v.Y, TRAIL, 2);
  if (state) {
    const th = ((state.pitch_deg ?? 0) * Math.PI) / 180; // nose up for positive pitch
    ctx.save();
    ctx.translate(v.X(state.x), v.Y(-state.z));
    ctx.rotate(-th);
    const bw = BODY_L * v.s, bh = BODY_H * v.s;
    ctx.fillStyle = BODY;
    ctx.strokeStyle = '#073d55';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.roundRect ? ctx.roundRect(-bw / 2, -bh / 2, bw, bh, bh * 0.25) : ctx.rect(-bw / 2, -bh / 2, bw, bh);
    ctx.fill(); ctx.stroke();
    ctx.fillStyle = '#f2c14e'; // float block on top
    ctx.fillRect(-bw / 2 + 3, -bh / 2 + 3, bw - 6, bh * 0.28);
    ctx.fillStyle = '#ffffff'; // camera at the nose (+x)
    ctx.beginPath(); ctx.arc(bw / 2 - bh * 0.22, bh * 0.12, bh * 0.12, 0, 2 * Math.PI); ctx.fill();
    arrow(ctx, bw / 2, 0, bw / 2 + Math.max(24, 0.5 * bw), 0, HEAD);
    ctx.restore();
    ctx.fillStyle = '#1d2b36';
    ctx.font = '12px system-ui, sans-serif';
    ctx.fillText(`pitch θ = ${(state.pitch_deg ?? 0).toFixed(1)}°   depth z = ${fmtNum(state.z)} m`, w - 250, 16);
  }
  label(ctx, `ROV, from the side (x–z)${note ? ' — ' + note : ''}`);
}

/**
 * Each robot's drawing in the live view, by its registry name (GET /api/v1/robots): what it reads
 * from its run's request, the trail point of a state, and the picture.
 */
export const DRAWINGS = {
  snake: {
    setup: (cur, request) => {
      cur.nLinks = request?.snake?.links ?? 10;
      cur.linkLength = request?.snake?.link_length_m ?? 0.28;
    },
    trailPoint: (s) => [s.x, s.y],
    draw: (canvas, cur, s, note) => drawSnake(canvas, { state: s, trail: cur.trail, linkLength: cur.linkLength, nLinks: cur.nLinks,
      note: cur.replayed ? 'stored replay (link positions are not stored)' : note }),
  },
  rov: {
    setup: () => {},
    trailPoint: (s) => [s.x, s.z],
    draw: (canvas, cur, s, note) => drawRov(canvas, { state: s, path: cur.trail, note }),
  },
};
/** The drawing of a robot (the snake's for a name without one). */
export const drawingOf = (robot) => DRAWINGS[robot] ?? DRAWINGS.snake;
