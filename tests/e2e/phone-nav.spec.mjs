// The navigation at phone width (issue 16): at 390 × 844 every tab lies inside the viewport (the
// tab bar used to run off the right edge and cut off "Paper"), and a click on each opens its view.
import { test, expect, screenshot } from './fixtures.mjs';

test.use({ viewport: { width: 390, height: 844 } });

test('at 390 × 844 every tab is on screen and opens its view', async ({ page }) => {
  await page.goto('/#/new');
  const tabs = page.locator('.tabs a');
  const names = await tabs.evaluateAll((as) => as.map((a) => a.dataset.view));
  expect(names).toEqual(['new', 'live', 'runs', 'versus', 'sweeps', 'optimize', 'paper']);
  // Nothing in the header runs past the right edge.
  const header = await page.locator('header.top').evaluate((el) => ({ scroll: el.scrollWidth, client: el.clientWidth }));
  expect(header.scroll).toBeLessThanOrEqual(header.client);
  for (const name of [...names].reverse()) { // the last tab first: it was the one cut off
    const tab = page.getByTestId(`nav-${name}`);
    const box = await tab.boundingBox();
    expect(box, `tab ${name}`).not.toBeNull();
    expect(box.x, `tab ${name} starts on screen`).toBeGreaterThanOrEqual(0);
    expect(box.x + box.width, `tab ${name} ends on screen`).toBeLessThanOrEqual(390);
    expect(box.y + box.height).toBeLessThanOrEqual(844);
    await tab.click(); // a real click at the tab's centre, no scrolling forced
    // A view may open on its latest item (the paper view on the newest report in the store): #/paper/ID.
    await expect(page).toHaveURL(new RegExp(`#/${name}(/[^/]+)?$`));
    await expect(page.locator(`main > section.view[data-view="${name}"]`)).toBeVisible();
    await expect(tab).toHaveAttribute('aria-current', 'page');
  }
  await screenshot(page, '22-phone-nav');
});
