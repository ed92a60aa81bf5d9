// The ROV run drawn from the side, and the snake-vs-ROV comparison of the paper's presets.
import { test, expect, screenshot, pixelsNear } from './fixtures.mjs';

const BODY = [11, 110, 153], TRAIL = [230, 159, 0];

test('an ROV run from the form draws its x–z path and pitch and ends with a result', async ({ page }) => {
  await page.goto('/#/new');
  await page.getByTestId('robot-rov').check();
  const form = page.getByTestId('run-form');
  await expect(form.getByLabel('τ₁ surge force X')).toBeVisible();
  await expect(form.getByLabel('α amplitude')).toBeHidden();
  await form.getByLabel('Distance to travel').fill('2');
  await form.getByLabel('Realtime factor').fill('2');
  await page.getByTestId('start-run').click();
  await expect(page).toHaveURL(/#\/live\//);
  await expect(page.getByTestId('slider-taux')).toBeVisible();
  await expect(page.getByTestId('slider-alpha')).toBeHidden();
  await expect.poll(() => pixelsNear(page, '[data-testid="live-canvas"]', TRAIL)).toBeGreaterThan(30);
  await expect.poll(() => pixelsNear(page, '[data-testid="live-canvas"]', BODY)).toBeGreaterThan(300);
  await screenshot(page, '09-live-rov');
  await expect(page.getByTestId('run-result')).toBeVisible({ timeout: 30_000 });
  await expect(page.getByTestId('live-status')).toHaveText('completed');
  await expect(page.getByTestId('result-cot')).toHaveText(/\d/);
  expect(Number(await page.getByTestId('distance-plot').getAttribute('data-points'))).toBeGreaterThan(10);
  await screenshot(page, '10-live-rov-completed');
});

test('snake vs ROV: both presets over the same distance, side by side', async ({ page }) => {
  await page.goto('/#/versus');
  await page.locator('#versus-form').getByLabel('Distance').fill('2');
  await page.getByTestId('versus-start').click();
  const table = page.getByTestId('versus-table');
  await expect(table).toBeVisible({ timeout: 30_000 });
  for (const robot of ['snake', 'rov']) {
    await expect(table.getByTestId(`versus-${robot}-status`)).toHaveText('completed');
    for (const k of ['energy_j', 'cot', 'time_s', 'mean_power_w']) await expect(table.getByTestId(`versus-${robot}-${k}`)).toHaveText(/^-?\d/);
    await expect(table.getByTestId(`versus-${robot}-distance_m`)).toHaveText('2');
  }
  await screenshot(page, '11-versus');
});
