// The page on a phone, a laptop and a desktop: the model is drawn whole and large in the space
// it gets, nothing scrolls sideways, and every control can be reached (on a phone through the
// tabs and the panel sheet). Screenshots of each size are written for a person to look at.
import { mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { openBrowser, type Browser } from './browser';
import { coverage, decodePng } from './png';

let browser: Browser;
const shots = join(tmpdir(), 'polylab-screens');

beforeAll(async () => {
  browser = await openBrowser();
  mkdirSync(shots, { recursive: true });
});

afterAll(async () => {
  await browser?.close();
});

async function pageAt(width: number, height: number): Promise<Page> {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width, height });
  await page.goto(inject('baseUrl'));
  await page.waitForFunction(() => window.polylabApp?.loads >= 1, null, { timeout: 30_000 });
  return page;
}

/** The canvas's share of the window, and what its pixels show. */
async function viewport(page: Page) {
  const canvas = page.locator('[data-testid="viewport"]');
  const box = (await canvas.boundingBox())!;
  const size = page.viewportSize()!;
  return {
    share: (box.width * box.height) / (size.width * size.height),
    pixels: coverage(decodePng(await canvas.screenshot())),
  };
}

/** Whether the element is inside the window (so a user can reach it without scrolling sideways). */
async function inWindow(page: Page, testid: string): Promise<boolean> {
  const box = await page.locator(`[data-testid="${testid}"]`).boundingBox();
  const size = page.viewportSize()!;
  return (
    !!box &&
    box.x >= 0 &&
    box.y >= 0 &&
    box.x + box.width <= size.width + 0.5 &&
    box.y + box.height <= size.height + 0.5
  );
}

const noSidewaysScroll = (page: Page) => page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth);

describe('layout', () => {
  for (const [name, width, height, mode, minShare] of [
    ['small phone', 360, 640, 'narrow', 0.7],
    ['phone', 390, 844, 'narrow', 0.8],
    ['laptop', 800, 600, 'medium', 0.5],
    ['desktop', 1400, 900, 'wide', 0.45],
  ] as const) {
    it(`${name} (${width}x${height}): the model is drawn whole and large, and nothing scrolls sideways`, async () => {
      const page = await pageAt(width, height);
      expect(await page.evaluate(() => document.body.dataset.layout)).toBe(mode);
      await page.screenshot({ path: join(shots, `${name}.png`) });
      const v = await viewport(page);
      expect(v.share).toBeGreaterThan(minShare);
      // The bunny is shaded, fills a good part of the view, and is fitted: it touches no edge,
      // and spans most of the narrower side (a portrait phone too).
      expect(v.pixels.foreground).toBeGreaterThan(0.08);
      expect(v.pixels.colors).toBeGreaterThan(150);
      const b = v.pixels.box;
      expect(b.left).toBeGreaterThan(0.005);
      expect(b.top).toBeGreaterThan(0.005);
      expect(b.right).toBeLessThan(0.995);
      expect(b.bottom).toBeLessThan(0.995);
      expect(Math.max(b.right - b.left, b.bottom - b.top)).toBeGreaterThan(0.5);
      expect(await noSidewaysScroll(page)).toBe(true);
      for (const id of ['sample-select', 'copy-link', 'shortcuts-button']) expect(await inWindow(page, id)).toBe(true);
      await page.close();
    });
  }

  it('phone: the panels open as a sheet from the tabs, run an operation, and close again', async () => {
    const page = await pageAt(390, 844);
    expect(await page.locator('[data-testid="op-run"]').isVisible()).toBe(false);
    await page.click('[data-testid="tab-operate"]');
    expect(await page.evaluate(() => document.body.dataset.sheet)).toBe('open');
    await page.selectOption('[data-testid="op-select"]', 'curvature.mean');
    expect(await inWindow(page, 'op-run')).toBe(true);
    const runs = await page.evaluate(() => window.polylabApp.runs);
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((n) => window.polylabApp.runs > n, runs, { timeout: 60_000 });
    await page.click('[data-testid="tab-view"]');
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('mean_curvature');
    expect(await page.locator('[data-testid="histogram"]').isVisible()).toBe(true);
    expect(await noSidewaysScroll(page)).toBe(true);
    await page.screenshot({ path: join(shots, 'phone-sheet.png') });
    await page.click('[data-testid="sheet-close"]');
    expect(await page.evaluate(() => document.body.dataset.sheet)).toBe('closed');
    // The legend is over the view, inside the window.
    expect(await inWindow(page, 'legend')).toBe(true);
    // The history and stats are a tab away; the toolbar's other controls behind More.
    await page.click('[data-testid="tab-model"]');
    expect(await page.locator('[data-testid="undo"]').isVisible()).toBe(true);
    expect(await page.locator('[data-testid="stats-vertices"]').isVisible()).toBe(true);
    await page.click('[data-testid="sheet-close"]');
    expect(await page.locator('[data-testid="export"]').isVisible()).toBe(false);
    await page.click('[data-testid="toolbar-more"]');
    expect(await inWindow(page, 'export')).toBe(true);
    expect(await inWindow(page, 'export-format')).toBe(true);
    expect(await noSidewaysScroll(page)).toBe(true);
    await page.screenshot({ path: join(shots, 'phone-more.png') });
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it('laptop: the UV layout shares the view area with the 3D view, and the energy plot reads out values', async () => {
    const page = await pageAt(800, 600);
    const loads = await page.evaluate(() => window.polylabApp.loads);
    await page.selectOption('[data-testid="sample-select"]', 'torus');
    await page.waitForFunction((n) => window.polylabApp.loads > n, loads);
    await page.click('[data-testid="tab-operate"]');
    await page.selectOption('[data-testid="op-select"]', 'param.arap');
    const runs = await page.evaluate(() => window.polylabApp.runs);
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((n) => window.polylabApp.runs > n, runs, { timeout: 60_000 });
    const uv = page.locator('[data-testid="uv-view"]');
    expect(await uv.isVisible()).toBe(true);
    const uvPixels = coverage(decodePng(await uv.screenshot()));
    expect(uvPixels.foreground).toBeGreaterThan(0.1);
    const v = await viewport(page);
    expect(v.pixels.foreground).toBeGreaterThan(0.05);
    expect(await noSidewaysScroll(page)).toBe(true);
    // ARAP's energy per iteration, with axes; hovering reads out an iteration and its energy.
    const plot = page.locator('[data-testid="figure-plot"]');
    await plot.scrollIntoViewIfNeeded();
    expect(await plot.isVisible()).toBe(true);
    expect(await plot.locator('.u-axis').count()).toBe(2);
    expect(await plot.textContent()).toMatch(/iteration.*energy/s);
    const over = (await plot.locator('.u-over').boundingBox())!;
    await page.mouse.move(over.x + over.width / 2, over.y + over.height / 2);
    const readOut = await plot.locator('.u-legend .u-value').allTextContents();
    expect(readOut.length).toBe(2);
    expect(Number(readOut[0])).toBeGreaterThan(1);
    expect(Number(readOut[1].replace(/,/g, ''))).toBeGreaterThan(0);
    await page.screenshot({ path: join(shots, 'laptop-uv.png') });
    await page.close();
  });
});
