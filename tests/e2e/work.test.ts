// Work survives: a reload brings back the workspace exactly (also in the middle of an
// operation), opening a model is undoable, links that start from a file open from this
// browser's store or ask for the file and replay once it is dropped, a workspace exported as a
// file opens elsewhere, fields that no longer describe the geometry go, and the help is there.
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { openBrowser, type Browser } from './browser';
import { bandObj, openFile, openPage as openPageOf, runFromPanel, stat } from './page';

let browser: Browser;

const history = (page: Page) => page.locator('[data-testid="history"] li');
const currentEntry = (page: Page) =>
  page.evaluate(() =>
    [...document.querySelectorAll('[data-testid="history"] li')].findIndex((li) => li.classList.contains('current')),
  );

const openPage = (url: string, on: Browser = browser) => openPageOf(on, url);
const run = runFromPanel;

/** Reloads once the workspace is saved; resolves when the page shows a model again. */
async function reload(page: Page) {
  await page.evaluate(() => window.polylabApp.flush());
  await page.reload();
  await page.waitForFunction(() => window.polylabApp?.loads >= 1, null, { timeout: 30_000 });
}

beforeAll(async () => {
  browser = await openBrowser();
});

afterAll(async () => {
  await browser?.close();
});

describe('the workspace', () => {
  it('opening a model is a step: undo brings back the model before', async () => {
    const page = await openPage(inject('baseUrl'));
    const loads = await page.evaluate(() => window.polylabApp.loads);
    await page.selectOption('[data-testid="sample-select"]', 'torus');
    await page.waitForFunction((n) => window.polylabApp.loads > n, loads);
    expect(await stat(page, 'genus')).toBe('1');
    await page.click('[data-testid="undo"]');
    await expect.poll(() => stat(page, 'vertices')).toBe('1,839');
    expect(await page.locator('[data-testid="model-name"], #model-name').first().textContent()).toBe('bunny');
    await page.click('[data-testid="redo"]');
    await expect.poll(() => stat(page, 'genus')).toBe('1');
    await page.close();
  });

  it('a reload brings back the history, the current step and the view, without running anything', async () => {
    const page = await openPage(inject('baseUrl'));
    await openFile(page, 'band.obj', Buffer.from(bandObj(64, 16)));
    await run(page, 'mesh.fill_holes', { max_hole_edges: '100' });
    await run(page, 'smooth.taubin', { iterations: '3' });
    await page.click('[data-testid="undo"]');
    await expect.poll(() => currentEntry(page)).toBe(2);
    await page.evaluate(() => window.polylabApp.view.set({ wireframe: true }));
    const url = page.url();
    await reload(page);
    expect(page.url()).toBe(url);
    expect(await history(page).count()).toBe(4); // bunny, band.obj, fill, smooth
    expect(await currentEntry(page)).toBe(2);
    expect(await stat(page, 'boundary-loops')).toBe('0');
    expect(await page.locator('[data-testid="wireframe-toggle"]').isChecked()).toBe(true);
    expect(await page.evaluate(() => window.polylabApp.runs)).toBe(0); // restored, not replayed
    await page.click('[data-testid="redo"]');
    await expect.poll(() => currentEntry(page)).toBe(3);
    // Back to the first model, across the opening of the band.
    await page.click('[data-testid="history"] li:first-child button');
    await expect.poll(() => stat(page, 'vertices')).toBe('1,839');
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it('a reload during a running operation brings back the state before it', async () => {
    const page = await openPage(inject('baseUrl'));
    await openFile(page, 'wide-band.obj', Buffer.from(bandObj(900, 3)));
    await page.evaluate(() => window.polylabApp.flush());
    await page.selectOption('[data-testid="op-select"]', 'mesh.fill_holes');
    await page.locator('[data-testid="param-max_hole_edges"]').fill('2000');
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction(
      () => Number((document.getElementById('progress-bar') as HTMLProgressElement).value) > 0,
      null,
      { timeout: 30_000 },
    );
    await page.reload();
    await page.waitForFunction(() => window.polylabApp?.loads >= 1, null, { timeout: 30_000 });
    expect(await history(page).count()).toBe(2);
    expect(await stat(page, 'boundary-loops')).toBe('2');
    expect(await page.locator('[data-testid="progress"]').isVisible()).toBe(false);
    await page.close();
  });

  it('exports the workspace as a file that opens after the work already there, and refuses a damaged one', async () => {
    const page = await openPage(inject('baseUrl'));
    await run(page, 'smooth.taubin', { iterations: '4' });
    if (await page.locator('[data-testid="toolbar-more"]').isVisible())
      await page.click('[data-testid="toolbar-more"]');
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('[data-testid="export-workspace"]'),
    ]);
    expect(download.suggestedFilename()).toBe('bunny.polylab');
    const { readFileSync } = await import('node:fs');
    const bytes = readFileSync(await download.path());
    const smoothed = await stat(page, 'bbox');
    await page.close();

    const other = await openPage(inject('baseUrl'));
    const loads = await other.evaluate(() => window.polylabApp.loads);
    await other.selectOption('[data-testid="sample-select"]', 'torus');
    await other.waitForFunction((n) => window.polylabApp.loads > n, loads);
    // A workspace cut off half way: a clear message, and the torus stays.
    await other.locator('[data-testid="file-input"]').setInputFiles({
      name: 'cut.polylab',
      mimeType: 'application/octet-stream',
      buffer: bytes.subarray(0, Math.floor(bytes.length / 2)),
    });
    await expect.poll(() => other.locator('[data-testid="error"]').textContent()).toMatch(/cut off/);
    expect(await stat(other, 'genus')).toBe('1');
    expect(await history(other).count()).toBe(2);
    await openFile(other, 'bunny.polylab', bytes);
    // bunny, torus, then the workspace's bunny and its step.
    expect(await history(other).count()).toBe(4);
    expect(await currentEntry(other)).toBe(3);
    expect(await stat(other, 'bbox')).toBe(smoothed);
    await other.click('[data-testid="undo"]');
    await other.click('[data-testid="undo"]');
    await expect.poll(() => stat(other, 'genus')).toBe('1'); // the torus is still reachable
    await other.close();
  });
});

describe('links from files', () => {
  it('open in this browser from its store, and elsewhere ask for the file and replay once it is dropped', async () => {
    const band = Buffer.from(bandObj(48, 12));
    const page = await openPage(inject('baseUrl'));
    await openFile(page, 'scan band.obj', band);
    await run(page, 'mesh.fill_holes', { max_hole_edges: '100' });
    const url = page.url();
    expect(url).toMatch(/model=file:scan%20band\.obj;id=[0-9a-f]{16};bytes=\d+&step=mesh\.fill_holes/);
    await page.close();

    // The same browser has the file.
    const same = await openPage(url);
    await same.waitForFunction(() => window.polylabApp.runs >= 1, null, { timeout: 60_000 });
    expect(await stat(same, 'boundary-loops')).toBe('0');
    await same.close();

    // Another browser asks for it, shows its default model meanwhile, and replays on the drop.
    const elsewhere = await openBrowser();
    try {
      const fresh = await openPage(url, elsewhere);
      const notice = fresh.locator('[data-testid="error"]');
      await expect
        .poll(() => notice.textContent())
        .toMatch(/starts from the file scan band\.obj .*Drop that file here/);
      expect(await stat(fresh, 'vertices')).toBe('1,839');
      await fresh
        .locator('[data-testid="file-input"]')
        .setInputFiles({ name: 'scan band.obj', mimeType: 'text/plain', buffer: band });
      await fresh.waitForFunction(() => window.polylabApp.runs >= 1, null, { timeout: 60_000 });
      expect(await stat(fresh, 'boundary-loops')).toBe('0');
      expect(fresh.url()).toBe(url);
    } finally {
      await elsewhere.close();
    }
  });
});

describe('fields follow the geometry', () => {
  it('a run that would not fit in 4 GB is refused with its estimate, one that runs out of memory restarts the engine; the model and history stay', async () => {
    const page = await openPage(inject('baseUrl'));
    const steps = await history(page).count();
    const error = page.locator('[data-testid="error"]');
    await page.selectOption('[data-testid="op-select"]', 'subdivide.loop');
    await page.locator('[data-testid="param-levels"]').fill('7');
    await page.click('[data-testid="op-run"]');
    await expect
      .poll(() => error.textContent())
      .toMatch(
        /this would need about [\d.]+ GB \(7 levels: [\d,]+ faces\), more than the [\d.]+ GB left of a browser tab's 4 GB/,
      );
    expect(await stat(page, 'faces')).toBe('3,674');
    expect(await history(page).count()).toBe(steps);
    // As if an estimate fell short: std::bad_alloc inside the next run, in the page's worker.
    await page.evaluate(() =>
      (
        window.polylabApp as unknown as { engine: { failNextRunForTests(): Promise<void> } }
      ).engine.failNextRunForTests(),
    );
    await page.locator('[data-testid="param-levels"]').fill('1');
    await page.click('[data-testid="op-run"]');
    await expect.poll(() => error.textContent()).toMatch(/out of memory.*the engine was restarted/);
    expect(await stat(page, 'faces')).toBe('3,674');
    expect(await history(page).count()).toBe(steps);
    await run(page, 'subdivide.loop', { levels: '1' });
    expect(await stat(page, 'faces')).toBe('14,696');
    expect(await history(page).count()).toBe(steps + 1);
    await page.click('[data-testid="undo"]');
    await expect.poll(() => stat(page, 'faces')).toBe('3,674');
    await page.close();
  });

  it('a remesh drops the curvature it no longer matches and says so; undo brings it back', async () => {
    const page = await openPage(inject('baseUrl'));
    await run(page, 'curvature.mean');
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('mean_curvature');
    await run(page, 'remesh.isotropic', { iterations: '2' });
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('');
    expect(await page.locator('[data-testid="legend"]').isVisible()).toBe(false);
    const options = await page.locator('[data-testid="field-select"] option').allTextContents();
    expect(options.some((o) => o.startsWith('mean_curvature'))).toBe(false);
    expect(await page.locator('[data-figure="fields_dropped"]').textContent()).toMatch(/mean_curvature/);
    await page.click('[data-testid="undo"]');
    await expect
      .poll(() => page.locator('[data-testid="field-select"] option').allTextContents())
      .toContain('mean_curvature (vertex)');
    await page.close();
  });
});

describe('help', () => {
  it('the operations reference covers every operation and finds by words; ? shows the shortcuts', async () => {
    const page = await openPage(inject('baseUrl'));
    const count = await page.evaluate(async () => (await window.polylab.operations()).length);
    await page.selectOption('[data-testid="op-select"]', 'smooth.taubin');
    await page.click('[data-testid="op-help"]');
    const reference = page.locator('[data-testid="ops-reference"]');
    expect(await reference.isVisible()).toBe(true);
    expect(await reference.locator('article').count()).toBe(count);
    const taubin = reference.locator('article[data-op="smooth.taubin"]');
    expect(await taubin.textContent()).toMatch(
      /Taubin lambda\|mu smoothing.*iterations.*1 to 1,000.*Method: Taubin 1995/s,
    );
    await page.fill('[data-testid="ops-search"]', 'poisson');
    const shown = reference.locator('article:visible');
    expect(await shown.count()).toBeGreaterThan(0);
    for (const text of await shown.allTextContents()) expect(text.toLowerCase()).toContain('poisson');
    await page.keyboard.press('Escape');
    expect(await reference.isVisible()).toBe(false);
    await page.locator('[data-testid="viewport"]').focus();
    await page.keyboard.press('?');
    const sheet = page.locator('[data-testid="shortcuts"]');
    expect(await sheet.isVisible()).toBe(true);
    expect(await sheet.textContent()).toMatch(/Ctrl\+Z.*Undo/s);
    await page.keyboard.press('Escape');
    expect(await sheet.isVisible()).toBe(false);
    await page.close();
  });
});
