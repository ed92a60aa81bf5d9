// The snake run: from the form with its defaults to the live view (frames, canvas, plots), control
// (pause, resume, α mid-run, stop), the reconnecting stream, and the result in the runs table.
import { test, expect, screenshot, pixelsNear } from './fixtures.mjs';

const BODY = [11, 110, 153], TRAIL = [230, 159, 0];
const points = async (page, id) => Number(await page.getByTestId(id).getAttribute('data-points'));

async function startSnake(page, { distance, rtf }) {
  await page.goto('/#/new');
  const form = page.getByTestId('run-form');
  await expect(form).toBeVisible();
  await form.getByLabel('Distance to travel').fill(String(distance));
  await form.getByLabel('Realtime factor').fill(String(rtf));
  await page.getByTestId('start-run').click();
  await expect(page).toHaveURL(/#\/live\/\w+/);
  return page.url().split('/').pop();
}

test('a snake run started from the form streams frames, completes and lands in the table with its COT', async ({ page }) => {
  await page.goto('/#/new');
  await screenshot(page, '01-new-run-snake');
  const id = await startSnake(page, { distance: 4, rtf: 4 });
  await expect(page.getByTestId('live-run-id')).toHaveText(id);
  await expect(page.getByTestId('conn-status')).toHaveAttribute('data-state', 'open');

  // Frames arrive: the plots grow and the canvas shows the snake's links and its trail.
  await expect.poll(() => points(page, 'power-plot')).toBeGreaterThan(5);
  const n1 = await points(page, 'power-plot');
  await expect.poll(() => points(page, 'power-plot')).toBeGreaterThan(n1);
  await expect.poll(() => points(page, 'energy-plot')).toBeGreaterThan(5);
  await expect.poll(() => pixelsNear(page, '[data-testid="live-canvas"]', BODY)).toBeGreaterThan(300);
  await expect.poll(() => pixelsNear(page, '[data-testid="live-canvas"]', TRAIL)).toBeGreaterThan(20);
  expect(Number(await page.getByTestId('frame-count').textContent())).toBeGreaterThan(0);
  await screenshot(page, '02-live-snake-running');

  // The end: summary with the result, the socket closed by the server.
  const result = page.getByTestId('run-result');
  await expect(result).toBeVisible({ timeout: 30_000 });
  await expect(page.getByTestId('live-status')).toHaveText('completed');
  await expect(page.getByTestId('conn-status')).toHaveAttribute('data-state', 'closed');
  for (const k of ['energy', 'cot', 'speed', 'time', 'residual']) await expect(result.getByTestId(`result-${k}`)).toHaveText(/\d/);
  const run = await (await page.request.get(`/api/v1/runs/${id}`)).json();
  expect(run.status).toBe('completed');
  expect(run.request.realtime_factor).toBe(4);
  expect(run.result.distance_m).toBeCloseTo(4, 3);
  await screenshot(page, '03-live-snake-completed');
  await page.setViewportSize({ width: 2200, height: 1100 }); // a wide monitor: plots in a third column
  await expect(page.getByTestId('power-plot').locator('canvas')).toBeVisible();
  await screenshot(page, '03b-live-snake-wide');
  await page.setViewportSize({ width: 1440, height: 900 });

  // The runs table has it, with the same COT (4 significant digits).
  await page.getByTestId('nav-runs').click();
  const row = page.locator(`[data-testid="run-row"][data-id="${id}"]`);
  await expect(row).toBeVisible();
  await expect(row.locator('td[data-col="cot"]')).toHaveText(String(Number(run.result.cot.toPrecision(4))));
  await expect(row).toHaveAttribute('data-status', 'completed');
});

test('pause, resume, α changed mid-run, a dropped stream reconnecting with since, and stop', async ({ page }) => {
  const id = await startSnake(page, { distance: 12, rtf: 1 });
  // 12 m (about 23 s at real time): long enough that the run is still going at the reconnect
  // below on a loaded machine (at 4 m it sometimes ended first; the test stops it at the end).
  const log = page.getByTestId('event-log');
  await expect(log.locator('li[data-event="status"]').first()).toContainText('running');
  await expect.poll(() => points(page, 'power-plot')).toBeGreaterThan(3);

  await page.getByTestId('pause').click();
  await expect(log.locator('li[data-event="pause"]')).toHaveCount(1);
  await expect(page.getByTestId('live-status')).toHaveText('paused');
  await expect(page.getByTestId('resume')).toBeEnabled();
  const paused = await (await page.request.get(`/api/v1/runs/${id}`)).json();
  expect(paused.progress.paused).toBe(true);
  const frozen = await points(page, 'power-plot');
  await page.waitForTimeout(600);
  expect(await points(page, 'power-plot')).toBe(frozen); // no new frames while paused

  await page.getByTestId('resume').click();
  await expect(log.locator('li[data-event="resume"]')).toHaveCount(1);
  await expect(page.getByTestId('live-status')).toHaveText('running');
  await expect.poll(() => points(page, 'power-plot')).toBeGreaterThan(frozen);

  // α from 30° to 45°: PATCH /inputs, and the stream's "inputs" event comes back.
  await page.getByTestId('slider-alpha').fill('45');
  await expect(log.locator('li[data-event="inputs"]')).toContainText('α = 45°');
  await screenshot(page, '04-live-snake-inputs');

  // Speed ×3: the rate event comes back and the simulated time runs about 3 times as fast
  // (the progress' t over 1.5 s of wall time; a wide band for a loaded machine).
  await expect(page.getByTestId('live-rate')).toBeEnabled();
  await page.getByTestId('live-rate').fill('3');
  await page.getByTestId('set-rate').click();
  await expect(log.locator('li[data-event="rate"]')).toContainText('×3');
  const simTime = async () => (await (await page.request.get(`/api/v1/runs/${id}`)).json()).progress.sim_time_s;
  const t1 = await simTime(), w1 = Date.now();
  await page.waitForTimeout(1500);
  const rate = (await simTime() - t1) / ((Date.now() - w1) / 1000);
  expect(rate).toBeGreaterThan(1.5);
  expect(rate).toBeLessThan(6);
  await page.getByTestId('live-rate').fill('1'); // back to real time, so the run is still going below
  await page.getByTestId('set-rate').click();
  await expect(log.locator('li[data-event="rate"]')).toHaveCount(2);

  // The connection drops; the page reconnects by itself with since=<last seq> and frames go on.
  const before = await points(page, 'power-plot');
  const wsUrls = [];
  page.on('websocket', (ws) => wsUrls.push(ws.url()));
  await page.evaluate(() => window.__eelab.dropStream());
  await expect(page.getByTestId('conn-status')).toContainText('reconnected');
  expect(wsUrls.some((u) => /since=\d+/.test(u) && !/since=-1/.test(u))).toBe(true);
  await expect.poll(() => points(page, 'power-plot')).toBeGreaterThan(before);
  await expect(log.locator('li[data-event="pause"]')).toHaveCount(1); // the replayed events are not duplicated

  await page.getByTestId('stop').click();
  await expect(page.getByTestId('run-result')).toBeVisible();
  await expect(page.getByTestId('live-status')).toHaveText('cancelled');
  const run = await (await page.request.get(`/api/v1/runs/${id}`)).json();
  expect(run.status).toBe('cancelled');
  expect(run.result.input_events?.some((e) => e.gait?.alpha_deg === 45)).toBe(true);
});
