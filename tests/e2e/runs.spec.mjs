// The runs table: filters, server-side sort, pages, tags and notes, delete, export and comparison.
import { test, expect, screenshot, finishedRun, api } from './fixtures.mjs';

const short = { stop: { distance_m: 1 } };
let runs;

test.beforeAll(async ({ request }) => {
  runs = [];
  for (const alpha of [20, 30, 45]) runs.push(await finishedRun(request, { ...short, gait: { alpha_deg: alpha, pattern: alpha === 45 ? 'eel' : 'lateral' } }));
  for (const r of runs) await api(request, 'PATCH', `/api/v1/runs/${r.id}`, { tags: ['e2e-runs'] });
});

const rowsOf = (page) => page.getByTestId('runs-table').getByTestId('run-row');

test('filter by tag and gait, sort on the server by COT, page with next_cursor', async ({ page }) => {
  await page.goto('/#/runs');
  const filters = page.getByTestId('runs-filters');
  await filters.getByLabel('Tag (exact)').fill('e2e-runs');
  await page.getByTestId('apply-filters').click();
  await expect(rowsOf(page)).toHaveCount(3);
  await expect(page.getByTestId('runs-count')).toHaveText('1–3 of 3 runs');

  // Ascending COT, then descending: the order is the server's.
  const byCot = [...runs].sort((a, b) => a.result.cot - b.result.cot).map((r) => r.id);
  await page.getByTestId('sort-cot').click();
  await expect(page.locator('th[data-col="cot"]')).toHaveAttribute('aria-sort', 'ascending');
  await expect.poll(() => rowsOf(page).evaluateAll((rs) => rs.map((r) => r.dataset.id))).toEqual(byCot);
  await page.getByTestId('sort-cot').click();
  await expect(page.locator('th[data-col="cot"]')).toHaveAttribute('aria-sort', 'descending');
  await expect.poll(() => rowsOf(page).evaluateAll((rs) => rs.map((r) => r.dataset.id))).toEqual([...byCot].reverse());

  // The export link carries the filter and the sort.
  const href = await page.getByTestId('export-csv').getAttribute('href');
  expect(href).toContain('tag=e2e-runs');
  expect(href).toContain('sort=-cot');
  const csv = await (await page.request.get(href)).text();
  expect(csv.trim().split(/\r\n/)).toHaveLength(4);

  // Two per page: next_cursor leads to the third run, and back.
  await page.getByLabel('Rows per page').selectOption('10');
  await page.evaluate(() => { const s = document.querySelector('#pg-limit'); s.append(new Option('2', '2')); s.value = '2'; s.dispatchEvent(new Event('change')); });
  await expect(rowsOf(page)).toHaveCount(2);
  await page.getByTestId('page-next').click();
  await expect(rowsOf(page)).toHaveCount(1);
  await expect(page.getByTestId('runs-count')).toHaveText('3–3 of 3 runs');
  await expect(page.getByTestId('page-next')).toBeDisabled();
  await page.getByTestId('page-prev').click();
  await expect(rowsOf(page)).toHaveCount(2);

  // Gait filter.
  await filters.getByLabel('Gait').selectOption('eel');
  await expect(rowsOf(page)).toHaveCount(1);
  await expect(rowsOf(page).first()).toHaveAttribute('data-id', runs[2].id);
  await screenshot(page, '07-runs-filtered');
});

test('tag and annotate a run (PATCH), then delete it', async ({ page, request }) => {
  const extra = await finishedRun(request, { ...short, gait: { alpha_deg: 25 } });
  await page.goto('/#/runs');
  const row = page.locator(`[data-testid="run-row"][data-id="${extra.id}"]`);
  await row.getByTestId('edit-run').click();
  await page.getByTestId('edit-tags').fill('baseline, e2e-edit');
  await page.getByTestId('edit-note').fill('α = 25°, short');
  await page.getByTestId('edit-save').click();
  await expect(row.locator('.tag')).toHaveText(['baseline', 'e2e-edit']);
  const doc = (await api(request, 'GET', `/api/v1/runs/${extra.id}`)).body;
  expect(doc.tags).toEqual(['baseline', 'e2e-edit']);
  expect(doc.note).toBe('α = 25°, short');

  await row.getByTestId('delete-run').click();
  await page.getByTestId('confirm-ok').click();
  await expect(row).toHaveCount(0);
  expect((await api(request, 'GET', `/api/v1/runs/${extra.id}`)).status).toBe(404);
});

test('compare two runs: overlaid power and energy, COT vs speed on log axes, differences', async ({ page }) => {
  await page.goto('/#/runs');
  await page.getByTestId('runs-filters').getByLabel('Tag (exact)').fill('e2e-runs');
  await page.getByTestId('apply-filters').click();
  await expect(rowsOf(page)).toHaveCount(3);
  for (const r of runs.slice(0, 2)) await page.locator(`[data-testid="run-row"][data-id="${r.id}"]`).getByTestId('select-run').check();
  await expect(page.getByTestId('compare-selected')).toHaveText('Compare selected (2)');
  await page.getByTestId('compare-selected').click();
  await expect(page).toHaveURL(new RegExp(`#/compare/${runs[0].id},${runs[1].id}`));
  await expect(page.getByTestId('compare-power')).toHaveAttribute('data-series', '2');
  await expect(page.getByTestId('compare-energy')).toHaveAttribute('data-series', '2');
  await expect(page.getByTestId('compare-scatter')).toHaveAttribute('data-series', '2');
  await expect(page.getByTestId('compare-power').locator('.u-legend .u-series')).toHaveCount(3); // x + 2 runs
  const table = page.getByTestId('compare-table');
  const alphaRow = table.locator('tr', { has: page.locator('th', { hasText: /^α/ }) });
  await expect(alphaRow.locator('td')).toHaveText(['20', /^30\s*Δ \+10 \(\+50 %\)/]);
  await expect(table.locator('tr', { has: page.locator('th', { hasText: /^COT/ }) }).locator('td').nth(1)).toContainText('Δ');
  await screenshot(page, '08-compare');
});
