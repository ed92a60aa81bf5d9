// The Sweeps view: a two-axis snake sweep built in the form, its progress to 100 %, the COT and
// energy plots, the heat map and the results table; the server's 422 beside the axis it names; the
// cancel of a longer sweep; and the axes editor itself (labels, keyboard, ROV fields, the count).
import { test, expect, screenshot, inkedPixels } from './fixtures.mjs';

const view = (page) => page.locator('#view-sweeps');
const axis = (page, i) => view(page).getByTestId('sweep-axis').nth(i);

/** The base and axes of a sweep in the form; axes: [{path, list} | {path, from, to, count}]. */
async function fillSweep(page, { links, distance, tol, axes }) {
  const form = page.getByTestId('sweep-form');
  await expect(form.locator('#sw-links')).toHaveValue('10'); // the preset has arrived
  if (links !== undefined) await form.getByLabel('Links').fill(String(links));
  await form.getByLabel('Distance').fill(String(distance));
  await form.getByLabel('Tolerance').fill(String(tol));
  // Start from one row, then add as many as needed.
  while (await view(page).getByTestId('sweep-axis').count() > 1) await axis(page, 0).getByTestId('axis-remove').click();
  for (let i = 0; i < axes.length; i++) {
    if (i > 0) await page.getByTestId('sweep-add-axis').click();
    const row = axis(page, i), a = axes[i];
    await row.getByLabel('Field').selectOption(a.path);
    if (a.list !== undefined) {
      await row.getByLabel('Values as').selectOption('list');
      await row.getByLabel('Values, comma-separated').fill(a.list);
    } else {
      await row.getByLabel('Values as').selectOption('range');
      await row.getByLabel('From').fill(String(a.from));
      await row.getByLabel('To').fill(String(a.to));
      await row.getByLabel('Count').fill(String(a.count));
    }
  }
}

async function startSweep(page) {
  await page.getByTestId('sweep-start').click();
  await expect(page).toHaveURL(/#\/sweeps\/\w+/);
  const id = page.url().split('/').pop();
  await expect(view(page).getByTestId('sweep-id')).toHaveText(id);
  return id;
}

const progressOf = (page) => view(page).getByTestId('sweep-progress').evaluate((p) => ({ value: p.value, max: p.max }));

test('a 2 × 2 snake sweep from the form runs to 100 %, then plots COT and energy, a heat map and a table', async ({ page }) => {
  test.setTimeout(120_000);
  await page.goto('/#/sweeps');
  await fillSweep(page, {
    links: 3, distance: 0.5, tol: 1e-4,
    axes: [{ path: 'gait.alpha_deg', list: '20, 40' }, { path: 'gait.omega_deg_s', from: 90, to: 150, count: 2 }],
  });
  await expect(page.getByTestId('sweep-count')).toHaveText('4 points (2 × 2)');
  await expect(axis(page, 1).locator('.axis-preview')).toHaveText('2 values: 90, 150 deg/s');
  const id = await startSweep(page);

  // The bar fills up: value = done, max = total = 4.
  await expect.poll(() => progressOf(page), { timeout: 90_000 }).toEqual({ value: 4, max: 4 });
  await expect(view(page).getByTestId('sweep-status')).toHaveText('completed');
  await expect(view(page).getByTestId('sweep-progress-text')).toHaveText(/^4\/4 done, 0 failed/);
  await expect(view(page).getByTestId('sweep-cancel')).toBeHidden();
  const sweep = await (await page.request.get(`/api/v1/sweeps/${id}`)).json();
  expect(sweep.status).toBe('completed');
  expect(sweep.spec.base.solver.rtol).toBe(1e-4);
  expect(sweep.spec.base.output.rate_hz).toBe(0);
  expect(sweep.spec.axes.map((a) => a.path)).toEqual(['gait.alpha_deg', 'gait.omega_deg_s']);

  // COT and energy against α, one series per ω; both drawn.
  for (const t of ['sweep-cot-plot', 'sweep-energy-plot']) {
    const fig = view(page).getByTestId(t);
    await expect(fig).toHaveAttribute('data-points', '4');
    await expect(fig).toHaveAttribute('data-series', '2');
    await expect(fig.locator('.u-legend .u-series')).toHaveCount(3); // x + ω = 90 and ω = 150
    await expect.poll(() => inkedPixels(page, `[data-testid="${t}"] canvas`)).toBeGreaterThan(500);
  }
  await expect(view(page).getByTestId('sweep-cot-plot').locator('.u-legend')).toContainText('ω = 90 deg/s');

  // The heat map: 4 coloured cells, a legend, and a cell's values on hover.
  const heat = view(page).getByTestId('sweep-heatmap');
  await expect(view(page).getByTestId('sweep-heatmap-figure')).toHaveAttribute('data-cells', '4');
  await expect.poll(() => inkedPixels(page, '[data-testid="sweep-heatmap"]')).toBeGreaterThan(5000);
  const blank = await heat.evaluate((c) => c.toDataURL().length);
  expect(blank).toBeGreaterThan(3000);
  await expect(view(page).getByTestId('sweep-heatmap-legend')).toContainText('COT');
  const box = await heat.boundingBox();
  await heat.hover({ position: { x: box.width * 0.75, y: box.height * 0.3 } });
  await expect(view(page).getByTestId('sweep-heatmap-tip')).toBeVisible();
  await expect(view(page).getByTestId('sweep-heatmap-tip')).toHaveText(/α = \d+ deg, ω = \d+ deg\/s: COT \d/);
  // …and from the keyboard: the first arrow selects the bottom-left cell, the next moves right.
  await heat.focus();
  await page.keyboard.press('ArrowUp');
  await expect(view(page).getByTestId('sweep-heatmap-tip')).toHaveText(/^α = 20 deg, ω = 90 deg\/s: COT \d/);
  await page.keyboard.press('ArrowRight');
  await expect(view(page).getByTestId('sweep-heatmap-tip')).toHaveText(/^α = 40 deg, ω = 90 deg\/s: COT \d/);
  await heat.blur();

  // The table: one row per point, in grid order, each with its COT and a link to its run.
  const rows = view(page).getByTestId('sweep-results-table').getByTestId('sweep-result-row');
  await expect(rows).toHaveCount(4);
  await expect(rows.locator('td[data-col="cot"]')).toHaveText([/^0\.\d/, /^0\.\d/, /^0\.\d/, /^0\.\d/]);
  expect(await rows.evaluateAll((rs) => rs.map((r) => r.dataset.index))).toEqual(['0', '1', '2', '3']);
  const results = await (await page.request.get(`/api/v1/sweeps/${id}/results`)).json();
  await expect(rows.first().locator('a')).toHaveAttribute('href', `#/live/${results.rows[0].run_id}`);

  // The list of sweeps has it; the screenshot shows the finished sweep.
  await expect(view(page).locator(`[data-testid="sweep-list-row"][data-id="${id}"]`)).toContainText('completed');
  await page.mouse.move(0, 0);
  await screenshot(page, '12-sweep-completed');

  // Reopening it from the list after another view shows the same results.
  await page.getByTestId('nav-runs').click();
  await page.getByTestId('nav-sweeps').click();
  await expect(view(page).getByTestId('sweep-current')).toBeHidden();
  await view(page).locator(`[data-testid="sweep-list-row"][data-id="${id}"] a`).click();
  await expect(page).toHaveURL(new RegExp(`#/sweeps/${id}$`));
  await expect(rows).toHaveCount(4);
  await expect(view(page).getByTestId('sweep-status')).toHaveText('completed');

  // A wide monitor.
  await page.setViewportSize({ width: 2200, height: 1100 });
  await expect.poll(() => inkedPixels(page, '[data-testid="sweep-heatmap"]')).toBeGreaterThan(5000);
  await screenshot(page, '12b-sweep-wide');
  await page.setViewportSize({ width: 1440, height: 900 });

  // A heat-map cell opens its run.
  await heat.click({ position: { x: box.width * 0.75, y: box.height * 0.3 } });
  await expect(page).toHaveURL(/#\/live\/\w+/);
  await expect(page.getByTestId('live-status')).toHaveText('completed');
});

test.describe('errors', () => {
  test.use({ allowedConsoleErrors: [/Failed to load resource: the server responded with a status of 422/] });

  test("α = 500 on an axis: the server's 422 appears beside that axis, nothing starts", async ({ page }) => {
    await page.goto('/#/sweeps');
    await fillSweep(page, {
      links: 3, distance: 0.5, tol: 1e-4,
      axes: [{ path: 'gait.omega_deg_s', from: 90, to: 150, count: 2 }, { path: 'gait.alpha_deg', list: '20, 500' }],
    });
    await page.getByTestId('sweep-start').click();
    const err = axis(page, 1).getByTestId('axis-error');
    await expect(err).toHaveText(/gait\.alpha_deg: -180 <= alpha_deg <= 180 .*got 500/);
    await expect(axis(page, 0).getByTestId('axis-error')).toHaveCount(0);
    const list = axis(page, 1).getByLabel('Values, comma-separated');
    await expect(list).toHaveAttribute('aria-invalid', 'true');
    await expect(list).toBeFocused();
    await expect(page.getByTestId('sweep-errors')).toContainText('HTTP 422');
    await expect(page).toHaveURL(/#\/sweeps$/);
    await screenshot(page, '13-sweep-422');

    // A range with count 0 is named by the server as that axis too; a base field beside its control.
    await list.fill('20, 40');
    await axis(page, 0).getByLabel('Count').fill('0');
    await page.getByTestId('sweep-form').getByLabel('Distance').fill('-1');
    await page.getByTestId('sweep-start').click();
    await expect(axis(page, 0).getByTestId('axis-error')).toContainText('count');
    await expect(axis(page, 1).getByTestId('axis-error')).toHaveCount(0);

    await axis(page, 0).getByLabel('Count').fill('2');
    await page.getByTestId('sweep-start').click();
    await expect(page.getByTestId('sweep-form').locator('.field', { has: page.locator('#sw-distance') }).locator('.field-error')).toContainText('0 < distance_m');
    await expect(page.locator('#sw-distance')).toHaveAttribute('aria-invalid', 'true');
    await expect(page).toHaveURL(/#\/sweeps$/);
  });
});

test('cancel a longer sweep: it stops with status cancelled and keeps its finished points', async ({ page }) => {
  test.setTimeout(120_000);
  await page.goto('/#/sweeps');
  // 40 snake runs of 100 m each: far longer than the cancel takes.
  await fillSweep(page, {
    distance: 100, tol: 1e-8,
    axes: [{ path: 'links', list: '10, 20' }, { path: 'gait.alpha_deg', from: 20, to: 40, count: 20 }],
  });
  await expect(page.getByTestId('sweep-count')).toHaveText('40 points (2 × 20)');
  const id = await startSweep(page);
  await expect(view(page).getByTestId('sweep-status')).toHaveText('running');
  await expect(view(page).getByTestId('sweep-progress-text')).toContainText(/runs\/s.*ETA/);
  // Once a first point has finished (a fraction of the whole), cancel.
  await expect.poll(() => progressOf(page).then((p) => p.value), { timeout: 60_000 }).toBeGreaterThan(0);
  await page.getByTestId('sweep-cancel').click();
  await expect(view(page).getByTestId('sweep-status')).toHaveText('cancelled', { timeout: 30_000 });
  await expect(view(page).getByTestId('sweep-cancel')).toBeHidden();
  const { value, max } = await progressOf(page);
  expect(max).toBe(40);
  expect(value).toBeLessThan(40);
  const sweep = await (await page.request.get(`/api/v1/sweeps/${id}`)).json();
  expect(sweep.status).toBe('cancelled');
  // The finished points are shown; the others are drawn as not run.
  expect(sweep.done).toBeGreaterThan(0);
  await expect(view(page).getByTestId('sweep-results-table').getByTestId('sweep-result-row')).toHaveCount(sweep.done);
  await expect(view(page).getByTestId('sweep-cot-plot')).toHaveAttribute('data-points', String(sweep.done));
  await expect(view(page).getByTestId('sweep-heatmap-figure')).toHaveAttribute('data-cells', '40');
  await expect(view(page).locator(`[data-testid="sweep-list-row"][data-id="${id}"]`)).toContainText('cancelled');
  await screenshot(page, '14-sweep-cancelled');
});

test('the axes editor: a label on every control, keyboard use, the ROV fields and the live count', async ({ page }) => {
  await page.goto('/#/sweeps');
  await expect(view(page).getByTestId('sweep-axis')).toHaveCount(2);
  await expect(page.getByTestId('sweep-count')).toHaveText('9 points (3 × 3)');
  for (const hash of ['#/sweeps', '#/paper']) {
    await page.evaluate((h) => { location.hash = h; }, hash);
    const unlabelled = await page.evaluate(() => [...document.querySelectorAll('.view:not([hidden]) :is(input, select, textarea, progress, canvas[tabindex])')]
      .filter((el) => !(el.labels?.length || el.getAttribute('aria-label')))
      .map((el) => el.id || el.outerHTML));
    expect(unlabelled, `on ${hash}`).toEqual([]);
  }
  await page.evaluate(() => { location.hash = '#/sweeps'; });

  // A range switched to a list carries its values over.
  await axis(page, 0).getByLabel('Values as').selectOption('list');
  await expect(axis(page, 0).getByLabel('Values, comma-separated')).toHaveValue('20, 30, 40');
  await axis(page, 0).getByLabel('Values as').selectOption('range');

  // Keyboard: add an axis, choose its field, switch it to a list, type values; the count follows.
  await page.getByTestId('sweep-add-axis').focus();
  await page.keyboard.press('Enter');
  const third = axis(page, 2);
  await expect(third.getByLabel('Field')).toBeFocused();
  await third.getByLabel('Field').selectOption('gait.pattern');
  await expect(third.getByLabel('Values as')).toHaveValue('list');
  await expect(third.getByLabel('Values, comma-separated')).toHaveValue('lateral, eel');
  await expect(page.getByTestId('sweep-count')).toHaveText('18 points (3 × 3 × 2)');
  await third.getByLabel('Values, comma-separated').focus();
  await page.keyboard.press('End');
  await page.keyboard.type(', custom');
  await expect(page.getByTestId('sweep-count')).toHaveText('27 points (3 × 3 × 3)');
  await expect(third.locator('legend')).toHaveText('Axis 3');
  await expect(third.getByLabel('From')).toBeHidden();
  await screenshot(page, '15-sweep-axes-editor');

  // Removing the first axis renumbers the rest and moves the focus on.
  await axis(page, 0).getByRole('button', { name: 'Remove axis 1' }).press('Enter');
  await expect(view(page).getByTestId('sweep-axis')).toHaveCount(2);
  await expect(axis(page, 0).locator('legend')).toHaveText('Axis 1');
  await expect(axis(page, 0).getByLabel('Field')).toBeFocused();
  await expect(page.getByTestId('sweep-count')).toHaveText('9 points (3 × 3)');
  await axis(page, 0).getByLabel('Count').fill('');
  await expect(page.getByTestId('sweep-count')).toContainText('incomplete');

  // The ROV: thrust and distance fields, no snake base fields.
  await page.getByTestId('sweep-robot-rov').check();
  await expect(page.locator('#sw-links')).toBeHidden();
  await expect(page.getByTestId('sweep-form').getByLabel('Distance')).toBeVisible();
  await expect(view(page).getByTestId('sweep-axis')).toHaveCount(1);
  const options = await axis(page, 0).getByLabel('Field').locator('option').evaluateAll((os) => os.map((o) => o.value));
  expect(options).toEqual(['thrust.tau[0]', 'thrust.tau[1]', 'thrust.tau[2]', 'thrust.tau[3]', 'thrust.tau[4]', 'thrust.tau[5]', 'stop.distance_m']);
  await expect(axis(page, 0).locator('label[for$="-from"]')).toHaveText('From (N)');
  await expect(page.getByTestId('sweep-count')).toHaveText('4 points');
  await screenshot(page, '16-sweep-rov-form');
});
