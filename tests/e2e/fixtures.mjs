// Shared fixtures: baseURL from the global setup, a page that fails its test on any uncaught
// exception, unhandled rejection or console error (a test may allow specific console errors,
// e.g. the browser's own "Failed to load resource: ... 422" for a request that is meant to fail),
// and helpers for the REST API and screenshots. Any request to another host fails the test too.
import { test as base, expect } from '@playwright/test';
import { mkdirSync } from 'node:fs';

export const test = base.extend({
  baseURL: async ({}, use) => { await use(process.env.EELAB_URL); },
  allowedConsoleErrors: [[], { option: true }],
  page: async ({ page, allowedConsoleErrors }, use) => {
    const problems = [];
    page.on('pageerror', (err) => problems.push(`pageerror: ${err.message}`));
    // The page loads nothing from outside the server.
    const origin = new URL(process.env.EELAB_URL);
    page.on('request', (req) => {
      const u = new URL(req.url());
      if (u.host !== origin.host && u.protocol !== 'data:' && !(u.protocol === 'blob:' && u.pathname.startsWith(origin.origin))) problems.push(`request outside the server: ${req.url()}`);
    });
    page.on('console', (msg) => {
      if (msg.type() !== 'error') return;
      const text = msg.text();
      if (allowedConsoleErrors.some((re) => re.test(text))) return;
      problems.push(`console error: ${text}`);
    });
    await page.addInitScript(() => {
      window.addEventListener('unhandledrejection', (e) => console.error(`unhandledrejection: ${e.reason?.stack || e.reason}`));
    });
    await use(page);
    expect(problems, 'the page logged errors').toEqual([]);
  },
});

export { expect };

/** A REST call against the server under test. */
export async function api(request, method, path, body) {
  const res = await request.fetch(`${process.env.EELAB_URL}${path}`, { method, data: body, headers: body ? { 'content-type': 'application/json' } : {} });
  const text = await res.text();
  return { status: res.status(), body: text ? JSON.parse(text) : null };
}

/** Creates a run over the API and waits for it to finish; returns the run document. */
export async function finishedRun(request, req) {
  const created = await api(request, 'POST', '/api/v1/runs', req);
  expect(created.status, JSON.stringify(created.body)).toBe(201);
  for (let i = 0; i < 300; i++) {
    const r = await api(request, 'GET', `/api/v1/runs/${created.body.id}`);
    if (!['queued', 'running'].includes(r.body.status)) return r.body;
    await new Promise((res) => setTimeout(res, 100));
  }
  throw new Error(`run ${created.body.id} did not finish`);
}

export async function screenshot(page, name) {
  mkdirSync('test-results/screenshots', { recursive: true });
  await page.screenshot({ path: `test-results/screenshots/${name}.png`, fullPage: true });
}

/** How many canvas pixels differ from the canvas's corner (background) colour. */
export async function inkedPixels(page, selector) {
  return page.locator(selector).evaluate((c) => {
    const ctx = c.getContext('2d');
    const { data } = ctx.getImageData(0, 0, c.width, c.height);
    const [r0, g0, b0] = [data[0], data[1], data[2]];
    let n = 0;
    for (let i = 0; i < data.length; i += 4) if (Math.abs(data[i] - r0) + Math.abs(data[i + 1] - g0) + Math.abs(data[i + 2] - b0) > 30) n++;
    return n;
  });
}

/** Pixels of a given colour (within tol) on a canvas: a drawn body or trail. */
export async function pixelsNear(page, selector, [r, g, b], tol = 40) {
  return page.locator(selector).evaluate((c, [r, g, b, tol]) => {
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) if (Math.abs(data[i] - r) + Math.abs(data[i + 1] - g) + Math.abs(data[i + 2] - b) < tol) n++;
    return n;
  }, [r, g, b, tol]);
}
