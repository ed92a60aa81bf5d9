// The server's problem+json field errors appear beside the fields they name.
import { test, expect, screenshot } from './fixtures.mjs';

test.use({ allowedConsoleErrors: [/Failed to load resource: the server responded with a status of 422/] });

test('α = 500 shows the server\'s limit beside the α field', async ({ page }) => {
  await page.goto('/#/new');
  const form = page.getByTestId('run-form');
  const alpha = form.getByLabel('α amplitude');
  await alpha.fill('500');
  await form.getByLabel('Distance to travel').fill('-1');
  await page.getByTestId('start-run').click();
  const err = form.locator('.field', { has: page.locator('#f-alpha') }).locator('.field-error');
  await expect(err).toHaveText(/-180 <= alpha_deg <= 180.*500/);
  await expect(alpha).toHaveAttribute('aria-invalid', 'true');
  await expect(alpha).toBeFocused();
  await expect(form.locator('.field', { has: page.locator('#f-distance') }).locator('.field-error')).toContainText('0 < distance_m');
  await expect(page.getByTestId('form-errors')).toContainText('HTTP 422');
  await expect(page).toHaveURL(/#\/new/); // no run was started
  await screenshot(page, '05-new-run-errors');

  // Fixing the value clears the errors on the next submit and starts the run.
  await alpha.fill('30');
  await form.getByLabel('Distance to travel').fill('0.5');
  await form.getByLabel('Realtime factor').fill('');
  await page.getByTestId('start-run').click();
  await expect(page).toHaveURL(/#\/live\//);
  await expect(page.getByTestId('run-result')).toBeVisible();
});

test('the paper\'s preset fills the form from GET /api/v1/presets', async ({ page }) => {
  await page.goto('/#/new');
  const form = page.getByTestId('run-form');
  await form.getByLabel('α amplitude').fill('12');
  await form.getByLabel('Links').fill('3');
  await page.getByTestId('load-preset').click();
  await expect(form.getByLabel('α amplitude')).toHaveValue('30');
  await expect(form.getByLabel('Links')).toHaveValue('10');
  await page.getByTestId('robot-rov').check();
  await page.getByTestId('load-preset').click();
  await expect(form.getByLabel('τ₁ surge force X')).toHaveValue('2000');
  await expect(form.getByLabel('w heave')).toHaveValue('-2');
  await expect(form.getByLabel('Distance metric')).toHaveValue('rise');
  await screenshot(page, '06-new-run-rov');
});

test('every control has a label, and the form works from the keyboard', async ({ page }) => {
  await page.goto('/#/new');
  for (const hash of ['#/new', '#/live', '#/runs', '#/versus']) {
    await page.evaluate((h) => { location.hash = h; }, hash);
    const unlabelled = await page.evaluate(() => [...document.querySelectorAll('input, select, textarea')]
      .filter((el) => !(el.labels?.length || el.getAttribute('aria-label')))
      .map((el) => el.id || el.name || el.outerHTML));
    expect(unlabelled, `on ${hash}`).toEqual([]);
  }
  await page.evaluate(() => { location.hash = '#/new'; });
  // Keyboard only: choose the ROV with the arrow keys, then submit with Enter from a field.
  await page.getByTestId('robot-snake').focus();
  await page.keyboard.press('ArrowDown');
  await expect(page.getByTestId('robot-rov')).toBeChecked();
  await expect(page.getByLabel('τ₁ surge force X')).toBeVisible();
  await page.getByLabel('Distance to travel').focus();
  await page.keyboard.press('Control+A');
  await page.keyboard.type('0.5');
  await page.getByLabel('Realtime factor').fill('');
  await page.getByLabel('Distance to travel').press('Enter');
  await expect(page).toHaveURL(/#\/live\//);
  await expect(page.getByTestId('live-status')).toHaveText('completed');
});

test('a custom gait: the profile field appears with links − 1 factors, a wrong length is the server\'s error beside it', async ({ page }) => {
  await page.goto('/#/new');
  const form = page.getByTestId('run-form');
  const profile = form.getByLabel('Amplitude profile');
  await expect(profile).toBeHidden();
  await form.getByLabel('Links').fill('4');
  await form.getByLabel('Gait pattern').selectOption('custom');
  await expect(profile).toBeVisible();
  await expect(profile).toHaveValue('1, 1, 1'); // links − 1 ones: lateral undulation
  // Two numbers for three joints: the server names gait.profile and its length.
  await profile.fill('1, 0.5');
  await page.getByTestId('start-run').click();
  const err = form.locator('.field', { has: page.locator('#f-profile') }).locator('.field-error');
  await expect(err).toContainText('3');
  await expect(profile).toHaveAttribute('aria-invalid', 'true');
  await expect(page).toHaveURL(/#\/new/);
  // A tapering profile runs; the stored request carries it.
  await profile.fill('1, 0.75, 0.5');
  await form.getByLabel('Distance to travel').fill('0.3');
  await form.getByLabel('Realtime factor').fill('');
  await page.getByTestId('start-run').click();
  await expect(page).toHaveURL(/#\/live\//);
  await expect(page.getByTestId('run-result')).toBeVisible();
  const id = decodeURIComponent(page.url().split('#/live/')[1]);
  const run = await (await page.request.get(`/api/v1/runs/${id}`)).json();
  expect(run.request.gait.pattern).toBe('custom');
  expect(run.request.gait.profile).toEqual([1, 0.75, 0.5]);
  // Back to lateral undulation: the profile is neither shown nor sent.
  await page.goto('/#/new');
  await form.getByLabel('Gait pattern').selectOption('lateral');
  await expect(profile).toBeHidden();
});
