// The benchmark page in Chromium: a #bench link opens it over the lab with the environment, a
// run fills the table case by case with the same result sizes as the native reference and, the
// page being isolated, each case's time on one thread and the threads' speed-up; the report
// names every case, Stop stops, and Back returns to the lab, which still works.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { openBrowser, type Browser } from './browser';
import { openPage, runFromPanel, stat } from './page';

let browser: Browser;

beforeAll(async () => {
  browser = await openBrowser();
});

afterAll(async () => {
  await browser?.close();
});

describe('benchmark page', () => {
  it('runs chosen cases in this browser beside the native reference, and goes back to the lab', async () => {
    const page = await openPage(browser, `${inject('baseUrl')}#bench=delaunay,points.normals`);
    const bench = page.locator('[data-testid="bench"]');
    await expect.poll(() => bench.isVisible()).toBe(true);
    const cores = await page.evaluate(() => navigator.hardwareConcurrency);
    await expect
      .poll(() => page.locator('[data-testid="bench-environment"]').textContent())
      .toBe(`${cores} cores · cross-origin isolated: yes · threads: ${cores}, each case also timed on one`);
    const rows = page.locator('#bench-rows tr');
    expect(await rows.evaluateAll((r) => r.map((e) => e.getAttribute('data-case')))).toEqual([
      'points.normals_40k',
      'delaunay.triangulate_40k',
    ]);
    await page.click('[data-testid="bench-run"]');
    await expect
      .poll(() => rows.evaluateAll((r) => r.map((e) => e.getAttribute('data-status'))), { timeout: 60_000 })
      .toEqual(['done', 'done']);
    const cells = await rows.nth(1).locator('td').allTextContents();
    expect(cells[1]).toBe('39,574'); // the scan's points
    expect(cells[2]).toBe('79111 faces, as native');
    expect(Number(cells[4])).toBeGreaterThan(0); // warm ms
    expect(Number(cells[5])).toBeGreaterThan(0); // on one thread
    expect(cells[6]).toMatch(/^\d+\.\d\d×$/); // speed-up
    expect(cells[8]).toMatch(/^\d+\.\d\d×$/); // over native
    const report = await page.locator('[data-testid="bench-report"]').inputValue();
    expect(report).toContain('| points.normals_40k | 39574 | 39574 points, as native |');
    expect(report).toContain('| delaunay.triangulate_40k | 39574 | 79111 faces, as native |');
    expect(report).toMatch(/Geometric mean of browser\/native: \d+\.\d\d over 2 cases/);
    expect(report).toMatch(/Geometric mean of the threads' speed-up: \d+\.\d\d\./);
    expect(await page.locator('[data-testid="bench-status"]').textContent()).toMatch(
      /^Done: 2 cases\. This browser over native: \d+\.\d\d× \(geometric mean\)\. Threads over one: \d+\.\d\d×\.$/,
    );

    // Stop during a long case: the page says so and can run again.
    await page.evaluate(() => (location.hash = '#bench=smooth.taubin'));
    await expect.poll(() => rows.count()).toBe(1);
    await page.click('[data-testid="bench-run"]');
    await expect.poll(() => page.locator('[data-testid="bench-stop"]').isVisible()).toBe(true);
    await page.click('[data-testid="bench-stop"]');
    await expect
      .poll(() => page.locator('[data-testid="bench-status"]').textContent(), { timeout: 30_000 })
      .toBe('Stopped after 0 cases.');
    expect(await page.locator('[data-testid="bench-run"]').isEnabled()).toBe(true);

    // The lab under it is the lab as it started, and works.
    await page.click('[data-testid="bench-close"]');
    await expect.poll(() => bench.isHidden()).toBe(true);
    expect(await stat(page, 'faces')).toBe('3,674');
    await runFromPanel(page, 'subdivide.loop');
    expect(await stat(page, 'faces')).toBe('14,696');
    expect(page.url()).not.toContain('#bench');
    expect(browser.errors).toEqual([]);
    await page.close();
  });
});
