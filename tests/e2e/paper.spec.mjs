// The Paper view: the paper's studies in quick mode from the button, their progress to 100 %, and
// the report — Tables 2 and 3 against the paper's, the ROV against τx, COT against mean speed for
// both robots, the claims with their verdicts and report.md; #/paper alone reopens the newest one.
import { test, expect, screenshot, inkedPixels } from './fixtures.mjs';

const view = (page) => page.locator('#view-paper');

// The plot's log axes tick at 1, 2, 5 × 10^k (web/js/ticks.js; issue 16 saw 0.0037, 0.02, 0.55,
// 2.9): the labels drawn, as the plot leaves them on its figure (data-ticks-x, data-ticks-y).
async function expectOneTwoFiveTicks(fig) {
  for (const axis of ['data-ticks-x', 'data-ticks-y']) {
    const labels = (await fig.getAttribute(axis)).split(' ');
    expect(labels.length, axis).toBeGreaterThanOrEqual(3);
    for (const l of labels) expect(l, `${axis}: ${labels.join(' ')}`).toMatch(/^(0\.0*[125]|[125]0*|[125]e-?\d+)$/);
    const v = labels.map(Number);
    for (let i = 1; i < v.length; i++) expect(v[i]).toBeGreaterThan(v[i - 1]);
  }
}

test("quick mode: progress to 100 %, then Tables 2-3, the ROV, COT vs speed, the claims and report.md", async ({ page }) => {
  test.setTimeout(240_000);
  await page.goto('/#/paper');
  await expect(page.getByTestId('paper-quick')).toBeChecked();
  await page.getByTestId('paper-start').click();
  await expect(page).toHaveURL(/#\/paper\/\w+/);
  const id = page.url().split('/').pop();

  // The same progress component as the Sweeps view: value = done, max = total = 83.
  const bar = view(page).getByTestId('sweep-progress');
  await expect(bar).toHaveAttribute('max', '83');
  await expect.poll(() => bar.evaluate((p) => ({ value: p.value, max: p.max })), { timeout: 200_000 }).toEqual({ value: 83, max: 83 });
  await expect(view(page).getByTestId('sweep-status')).toHaveText('completed');
  await expect(view(page).getByTestId('sweep-progress-text')).toHaveText(/^83\/83 done, 0 failed/);

  const report = page.getByTestId('paper-report');
  await expect(report).toBeVisible({ timeout: 30_000 });
  await expect(page.getByTestId('paper-quick-warning')).toBeVisible();
  await expect(page.getByTestId('paper-meta')).toContainText('83');
  const doc = await (await page.request.get(`/api/v1/sweeps/${id}/report`)).json();
  expect(doc.quick).toBe(true);

  // Tables 2 and 3: n = 5, 10, 20 × sub-figures a, b, c, each with the paper's value, eelab's and Δ.
  for (const [t, pattern] of [[2, 'lateral'], [3, 'eel']]) {
    const table = page.getByTestId(`paper-table-${t}`);
    await expect(table.locator('caption')).toContainText(`Table ${t}`);
    const rows = table.getByTestId('paper-table-row');
    await expect(rows).toHaveCount(9);
    expect(await rows.evaluateAll((rs) => rs.map((r) => `${r.dataset.links}${r.dataset.subfigure}`)))
      .toEqual(['5a', '5b', '5c', '10a', '10b', '10c', '20a', '20b', '20c']);
    for (const k of ['max_es_j', 'min_es_j', 'max_cot', 'min_cot']) {
      await expect(rows.locator(`td[data-col="paper-${k}"]`)).toHaveText(Array(9).fill(/^\d/));
      await expect(rows.locator(`td[data-col="eelab-${k}"]`)).toHaveText(Array(9).fill(/^\d/));
    }
    await expect(rows.locator('td.delta-cell')).toHaveText(Array(36).fill(/^[+−]?\d.* %$/));
    // The first row's numbers are the report's.
    const e = doc.tables.find((x) => x.table === t && x.links === 5 && x.subfigure === 'a');
    expect(e.pattern).toBe(pattern);
    await expect(rows.first().locator('td[data-col="eelab-max_es_j"]')).toHaveText(String(Number(e.eelab.max_es_j.toPrecision(4))));
  }
  await expect(page.getByTestId('paper-agreement')).toContainText('Median |Δ| over the 72 entries');

  // The ROV: energy and COT against τx (fine grid and the paper's grid), and the printed values.
  for (const t of ['paper-rov-energy', 'paper-rov-cot']) {
    await expect(page.getByTestId(t)).toHaveAttribute('data-series', '2');
    await expect.poll(() => inkedPixels(page, `[data-testid="${t}"] canvas`)).toBeGreaterThan(500);
  }
  await expect(page.getByTestId('paper-rov-table').locator('tbody tr')).toHaveCount(4);
  await expect(page.getByTestId('paper-rov-table').locator('tbody tr').first()).toContainText(/40\.\d+ ×/);

  // COT against mean speed on log axes: 6 snake series (n × pattern) and the ROV.
  const cs = page.getByTestId('paper-cot-speed');
  await expect(cs).toHaveAttribute('data-series', '7');
  await expect(cs).toHaveAttribute('data-points', String(doc.snake_runs.length + doc.rov.fine_grid.length));
  await expect(cs.locator('.u-legend .u-series')).toHaveCount(8);
  await expect.poll(() => inkedPixels(page, '[data-testid="paper-cot-speed"] canvas')).toBeGreaterThan(2000);
  await expectOneTwoFiveTicks(cs);

  // The claims: 8 verdicts, each PASS or FAIL, as in the report.
  const claims = page.getByTestId('paper-claims').getByTestId('paper-claim');
  await expect(claims).toHaveCount(8);
  await expect(claims.locator('.verdict')).toHaveText(doc.claims.map((c) => (c.pass ? 'PASS' : 'FAIL')));
  await expect(claims.first()).toContainText('eel-like');

  // report.md: in a <details> and as a download.
  const details = page.getByTestId('paper-markdown');
  await details.locator('summary').click();
  await expect(page.locator('#paper-md')).toContainText('# eelab paper');
  await expect(page.locator('#paper-md')).toContainText('Quick mode');
  const download = page.getByTestId('paper-download');
  await expect(download).toHaveAttribute('href', /^blob:/);
  await expect(download).toHaveAttribute('download', 'report.md');
  const md = await download.evaluate(async (a) => (await fetch(a.href)).text());
  expect(md).toBe(doc.markdown);
  await details.locator('summary').click();
  await screenshot(page, '17-paper-quick');
  await page.setViewportSize({ width: 2200, height: 1100 });
  await expect.poll(() => inkedPixels(page, '[data-testid="paper-cot-speed"] canvas')).toBeGreaterThan(2000);
  await expectOneTwoFiveTicks(cs); // again with more room
  await screenshot(page, '17b-paper-wide');
  await page.setViewportSize({ width: 1440, height: 900 });

  // The Sweeps list leads to it; #/paper without an id shows the newest completed study.
  await page.getByTestId('nav-sweeps').click();
  const row = page.locator(`#view-sweeps [data-testid="sweep-list-row"][data-id="${id}"]`);
  await expect(row).toContainText("the paper's studies (quick)");
  await row.locator('a').click();
  await expect(page).toHaveURL(new RegExp(`#/paper/${id}$`));
  await expect(page.getByTestId('paper-claims').getByTestId('paper-claim')).toHaveCount(8);
  await page.getByTestId('nav-sweeps').click();
  await page.getByTestId('nav-paper').click();
  await expect(page).toHaveURL(new RegExp(`#/paper/${id}$`));
  await expect(page.getByTestId('paper-table-2').getByTestId('paper-table-row')).toHaveCount(9);
  await expect(page.getByTestId('sweep-progress')).toHaveCount(1); // only the view on screen has a bar
});
