// The Optimise view (issue 16 part 3) against the real server: the server's 422 beside each field
// it names; a small Pareto front (a 4-link snake over 0.5 m, 24 evaluations: seconds) with its
// live progress, drawn over a 3 × 3 grid already in the database, recoloured by range from the
// mission panel (the range recomputed here from each point's result with docs/mission.md's
// formula, and once by the server itself); a click on a front point opens that gait's run in the
// Live view; a constrained single objective; cancel.
import { test, expect, screenshot, api } from './fixtures.mjs';

const BASE = { snake: { links: 4 }, stop: { distance_m: 0.5 }, output: { rate_hz: 0 } };
const view = (page) => page.locator('#view-optimize');

async function waitSweep(request, id) {
  for (let i = 0; i < 300; i++) {
    const s = await api(request, 'GET', `/api/v1/sweeps/${id}`);
    if (!['queued', 'running'].includes(s.body.status)) return s.body;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`sweep ${id} did not finish in 30 s`);
}

async function waitOptimization(request, id) {
  for (let i = 0; i < 600; i++) {
    const o = await api(request, 'GET', `/api/v1/optimizations/${id}`);
    if (o.body.status !== 'running') return o.body;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`optimization ${id} did not finish in 60 s`);
}

/** Fills the form: a 4-link snake over 0.5 m and the given objective and budget. */
async function fill(page, { objective = 'pareto', evals = 24, population = 8, speedMin = '' } = {}) {
  await page.getByTestId('opt-links').fill('4');
  await page.getByTestId('opt-distance').fill('0.5');
  await page.getByTestId('opt-objective').selectOption(objective);
  await page.getByTestId('opt-evals').fill(String(evals));
  await page.getByTestId('opt-population').fill(String(population));
  await page.getByTestId('opt-speed-min').fill(String(speedMin));
}

// docs/mission.md, written out again here (not imported from web/js/mission.js).
function rangeOf(r, { battery_wh, hotel_w, propulsion_efficiency }) {
  const perMetre = r.energy_positive_j / propulsion_efficiency / r.distance_m + hotel_w / r.mean_speed_m_s;
  return (battery_wh * 3600) / perMetre;
}

/** The RGB of the front plot's canvas at a page point. */
async function pixelAt(page, { x, y }) {
  return page.getByTestId('opt-front-plot').locator('canvas').evaluate((c, [px, py]) => {
    const r = c.getBoundingClientRect();
    const k = c.width / r.width;
    const d = c.getContext('2d').getImageData(Math.round((px - r.left) * k), Math.round((py - r.top) * k), 1, 1).data;
    return [d[0], d[1], d[2]];
  }, [x, y]);
}
const near = (a, b, tol = 60) => Math.abs(a[0] - b[0]) + Math.abs(a[1] - b[1]) + Math.abs(a[2] - b[2]) <= tol;
const VIRIDIS_LOW = [0x44, 0x01, 0x54], VIRIDIS_HIGH = [0xfd, 0xe7, 0x25]; // heatmap.js's ends

test.describe('bad problems', () => {
  test.use({ allowedConsoleErrors: [/Failed to load resource: the server responded with a status of 422/] });

  test("the server's 422 errors appear beside the fields they name", async ({ page, request }) => {
    await page.goto('/#/optimize');
    await fill(page, { evals: 5, population: 9 });
    await page.getByTestId('opt-links').fill('1');
    const sent = page.waitForRequest((r) => r.url().endsWith('/api/v1/optimizations') && r.method() === 'POST');
    await page.getByTestId('opt-start').click();
    // The same document straight to the server: each error's limit must be beside its field.
    const problem = (await sent).postDataJSON();
    const direct = await api(request, 'POST', '/api/v1/optimizations', problem);
    expect(direct.status).toBe(422);
    expect(direct.body.errors.map((e) => e.field).sort()).toEqual(['base.snake.links', 'max_evaluations', 'method.population']);
    for (const e of direct.body.errors) {
      await expect(page.getByTestId(`opt-err-${e.field}`)).toContainText(e.limit);
      await expect(page.getByTestId(`opt-err-${e.field}`)).toBeVisible();
    }
    await expect(page.getByTestId('opt-links')).toHaveAttribute('aria-invalid', 'true');
    await expect(page.getByTestId('opt-errors')).toContainText('3 errors beside the fields');
    await expect(page).toHaveURL(/#\/optimize$/); // nothing started

    // Fixed; now the box: α min above its max, ω max beyond the field's limits.
    await fill(page);
    await page.getByTestId('opt-min-gait.alpha_deg').fill('70');
    await page.getByTestId('opt-max-gait.omega_deg_s').fill('5000'); // ω <= 3600 deg/s
    const sent2 = page.waitForRequest((r) => r.url().endsWith('/api/v1/optimizations') && r.method() === 'POST');
    await page.getByTestId('opt-start').click();
    const direct2 = await api(request, 'POST', '/api/v1/optimizations', (await sent2).postDataJSON());
    expect(direct2.status).toBe(422);
    expect(direct2.body.errors.map((e) => e.field).sort()).toEqual(['vary[0].min', 'vary[1].max']);
    await expect(page.getByTestId('opt-err-vary:gait.alpha_deg:min')).toContainText(direct2.body.errors.find((e) => e.field === 'vary[0].min').limit);
    await expect(page.getByTestId('opt-err-vary:gait.omega_deg_s:max')).toContainText(direct2.body.errors.find((e) => e.field === 'vary[1].max').limit);
    await expect(page.getByTestId('opt-err-base.snake.links')).toBeHidden(); // the earlier errors are gone
    await expect(page.getByTestId('opt-min-gait.alpha_deg')).toHaveAttribute('aria-invalid', 'true');
    await screenshot(page, '20-optimize-422');
  });
});

test('a Pareto front over the grid in the database: progress, range colours, a front point\'s run', async ({ page, request }) => {
  test.setTimeout(120_000);
  // A 3 × 3 grid of the same snake, already in the database.
  const sw = await api(request, 'POST', '/api/v1/sweeps', {
    base: BASE, axes: [{ path: 'gait.alpha_deg', values: [20, 40, 60] }, { path: 'gait.omega_deg_s', values: [60, 120, 180] }],
  });
  expect(sw.status, JSON.stringify(sw.body)).toBe(201);
  expect((await waitSweep(request, sw.body.id)).status).toBe('completed');

  await page.goto('/#/optimize');
  await fill(page);
  await page.getByTestId('opt-start').click();
  await expect(page).toHaveURL(/#\/optimize\/opt_\w+$/);
  const id = page.url().split('/').pop();
  const o = await waitOptimization(request, id);
  expect(o.status).toBe('completed');
  const res = o.result;

  // Progress: the bar at the evaluations done, the history plot holds every evaluation's best.
  await expect(page.getByTestId('opt-status')).toHaveText('completed');
  await expect(page.getByTestId('opt-progress')).toHaveAttribute('max', '24');
  await expect.poll(() => page.getByTestId('opt-progress').evaluate((p) => p.value)).toBe(res.summary.evaluations);
  await expect(page.getByTestId('opt-progress-text')).toContainText(`${res.summary.evaluations}/24 evaluations`);
  await expect(page.getByTestId('opt-history-plot')).toHaveAttribute('data-points', String(res.history.filter((b) => typeof b === 'number').length));

  // The front over the database: the grid's runs (and any other completed 4-link lateral run that is
  // not an evaluation), the optimisation's evaluations, the front itself.
  const fig = page.getByTestId('opt-front-plot');
  const front = res.pareto.filter((e) => e.result.cot > 0 && e.result.mean_speed_m_s > 0);
  expect(front.length).toBeGreaterThanOrEqual(3);
  await expect(fig).toHaveAttribute('data-front-points', String(front.length));
  const tagged = await api(request, 'GET', `/api/v1/runs?tag=${encodeURIComponent(o.runs_tag)}&status=completed&limit=500`);
  await expect(fig).toHaveAttribute('data-eval-points', String(tagged.body.total));
  const same = await api(request, 'GET', '/api/v1/runs?robot=snake&links=4&pattern=lateral&status=completed&limit=500');
  const grid = same.body.items.filter((r) => !r.tags.some((t) => t.startsWith('optimization:')));
  expect(grid.filter((r) => r.sweep_id === sw.body.id)).toHaveLength(9);
  await expect(fig).toHaveAttribute('data-grid-points', String(grid.length));
  // Its log axes tick at 1, 2, 5 × 10^k.
  for (const axis of ['data-ticks-x', 'data-ticks-y']) {
    const labels = (await fig.getAttribute(axis)).split(' ');
    expect(labels.length).toBeGreaterThanOrEqual(2);
    for (const l of labels) expect(l).toMatch(/^(0\.0*[125]|[125]0*|[125]e-?\d+)$/);
  }
  await expect(page.getByTestId('opt-front-row')).toHaveCount(res.pareto.length);

  // The mission panel's defaults (100 Wh, 5 W, η 0.5): each row's range from its result, by the formula.
  const rows = page.getByTestId('opt-front-row');
  const byHash = new Map(res.pareto.map((e) => [e.request_hash, e]));
  const checkRanges = async (m) => {
    for (const row of await rows.all()) {
      const e = byHash.get(await row.getAttribute('data-hash'));
      const want = rangeOf(e.result, m);
      await expect.poll(async () => Number(await row.locator('[data-col="range"]').getAttribute('data-value'))).toBeCloseTo(want, 6);
    }
  };
  const m0 = { battery_wh: 100, hotel_w: 5, propulsion_efficiency: 0.5 };
  await checkRanges(m0);
  // The server's own endurance figures for the first front point, with the same mission.
  const e0 = front[0];
  const withMission = await api(request, 'POST', '/api/v1/runs', { ...e0.request, mission: { ...m0, regeneration: false } });
  expect(withMission.status).toBe(201);
  let server = null;
  for (let i = 0; i < 100 && !server; i++) {
    const r = await api(request, 'GET', `/api/v1/runs/${withMission.body.id}`);
    if (r.body.status === 'completed') server = r.body.result.endurance;
    else await new Promise((res) => setTimeout(res, 100));
  }
  expect(server, 'the run with a mission finished').not.toBeNull();
  const shownRange = Number(await page.locator(`[data-testid="opt-front-row"][data-hash="${e0.request_hash}"] [data-col="range"]`).getAttribute('data-value'));
  expect(Math.abs(shownRange - server.range_m) / server.range_m).toBeLessThan(1e-9);

  // Recolouring: with no hotel load the longest range is the lowest COT (range ∝ 1 / COT); with
  // 50 W it moves to a fast gait. The longest-range point is drawn in the scale's top colour.
  const positions = async () => page.evaluate(() => window.__eelab.optFront());
  const longest = (m) => front.reduce((a, b) => (rangeOf(b.result, m) > rangeOf(a.result, m) ? b : a));
  const shortest = (m) => front.reduce((a, b) => (rangeOf(b.result, m) < rangeOf(a.result, m) ? b : a));
  for (const hotel of [0, 50]) {
    const m = { ...m0, hotel_w: hotel };
    await page.getByTestId('opt-mission-hotel_w').fill(String(hotel));
    await checkRanges(m);
    const pos = await positions();
    const hi = pos.find((p) => p.hash === longest(m).request_hash), lo = pos.find((p) => p.hash === shortest(m).request_hash);
    await expect.poll(() => pixelAt(page, hi).then((c) => near(c, VIRIDIS_HIGH))).toBe(true);
    await expect.poll(() => pixelAt(page, lo).then((c) => near(c, VIRIDIS_LOW))).toBe(true);
  }
  expect(longest({ ...m0, hotel_w: 0 }).request_hash).not.toBe(longest({ ...m0, hotel_w: 50 }).request_hash);
  await expect(page.getByTestId('opt-range-legend')).toContainText('range (km)');
  // A battery of 0 Wh is outside the mission's limits: said beside the field, nothing coloured.
  await page.getByTestId('opt-mission-battery_wh').fill('0');
  await expect(page.getByTestId('opt-err-base.mission.battery_wh')).toContainText('0 < x');
  await expect(page.getByTestId('opt-range-legend')).toContainText('no range');
  await page.getByTestId('opt-mission-battery_wh').fill('100');
  await screenshot(page, '21-optimize-front');

  // A click on a front point: that gait's run in the Live view, with its animation and power.
  await fig.scrollIntoViewIfNeeded(); // page.mouse clicks in the viewport
  const pick = (await positions()).find((p) => p.hash === front[Math.floor(front.length / 2)].request_hash);
  const picked = byHash.get(pick.hash);
  await page.mouse.click(pick.x, pick.y);
  await expect(page).toHaveURL(/#\/live\/\w+$/);
  const runId = page.url().split('/').pop();
  await expect(page.getByTestId('live-status')).toHaveText('completed', { timeout: 30_000 });
  await expect.poll(async () => Number(await page.getByTestId('frame-count').textContent())).toBeGreaterThan(5);
  await expect.poll(async () => Number(await page.getByTestId('power-plot').getAttribute('data-points'))).toBeGreaterThan(5);
  const run = (await api(request, 'GET', `/api/v1/runs/${runId}`)).body;
  for (const [path, v] of Object.entries(picked.x)) expect(run.normalized_request.gait[path.split('.')[1]]).toBe(v);
  expect(run.normalized_request.snake.links).toBe(4);
  // The same simulation with time series added: sampling does not change the integration (measured:
  // equal to the last bit), so the same COT to 1e-12.
  expect(Math.abs(run.result.cot - picked.result.cot) / picked.result.cot).toBeLessThan(1e-12);

  // Back to the optimisation: the same front; its row's button opens the same run (one per point).
  await page.goBack();
  await expect(page).toHaveURL(new RegExp(`#/optimize/${id}$`));
  await expect(page.getByTestId('opt-front-row')).toHaveCount(res.pareto.length);
  await page.locator(`[data-testid="opt-front-row"][data-hash="${pick.hash}"]`).getByTestId('opt-show-run').click();
  await expect(page).toHaveURL(new RegExp(`#/live/${runId}$`));
});

test('one objective under a speed constraint: the best gait meets it; cancel stops a long one', async ({ page, request }) => {
  test.setTimeout(90_000);
  await page.goto('/#/optimize');
  await fill(page, { objective: 'cot', evals: 20, speedMin: 0.1 });
  await page.getByTestId('opt-start').click();
  await expect(page).toHaveURL(/#\/optimize\/opt_\w+$/);
  const o = await waitOptimization(request, page.url().split('/').pop());
  expect(o.status).toBe('completed');
  expect(o.problem.constraints).toEqual([{ field: 'mean_speed_m_s', min: 0.1 }]);
  const best = o.result.best;
  expect(best.meets_constraints).toBe(true);
  await expect(page.getByTestId('opt-front-row')).toHaveCount(1);
  await expect(page.getByTestId('opt-front-row')).toHaveAttribute('data-hash', best.request_hash);
  await expect(page.getByTestId('opt-front-plot')).toHaveAttribute('data-front-points', '1');
  // The history is the best feasible COT so far: it never rises.
  const hist = o.result.history.filter((b) => typeof b === 'number');
  for (let i = 1; i < hist.length; i++) expect(hist[i]).toBeLessThanOrEqual(hist[i - 1]);
  await expect(page.getByTestId('opt-history-plot')).toHaveAttribute('data-points', String(hist.length));

  // A long one (10000 evaluations over 3 m) cancelled from the view once it has started.
  await page.goto('/#/optimize');
  await fill(page, { objective: 'cot', evals: 10000 });
  await page.getByTestId('opt-distance').fill('3');
  await page.getByTestId('opt-start').click();
  await expect(page).toHaveURL(/#\/optimize\/opt_\w+$/);
  await expect(page.getByTestId('opt-status')).toHaveText('running');
  await expect.poll(async () => page.getByTestId('opt-progress').evaluate((p) => p.value), { timeout: 30_000 }).toBeGreaterThan(0);
  // Live: the best-so-far plot grows while it runs (the optimisation polled).
  await expect.poll(async () => Number(await page.getByTestId('opt-history-plot').getAttribute('data-points')), { timeout: 30_000 }).toBeGreaterThan(0);
  await expect(page.getByTestId('opt-progress-text')).toContainText('ETA');
  await page.getByTestId('opt-cancel').click();
  await expect(page.getByTestId('opt-status')).toHaveText('cancelled', { timeout: 30_000 });
  await expect(page.getByTestId('opt-cancel')).toBeDisabled();
  await expect(view(page).getByTestId('opt-progress-text')).toContainText('/10000 evaluations');
});

test.describe('unknown ids', () => {
  test.use({ allowedConsoleErrors: [/Failed to load resource: the server responded with a status of 404/] });
  test('an unknown optimisation id says so', async ({ page }) => {
    await page.goto('/#/optimize/opt_none');
    await expect(page.getByTestId('opt-load-errors')).toContainText('No optimisation with id opt_none');
    await expect(page.getByTestId('opt-current')).toBeHidden();
  });
});
