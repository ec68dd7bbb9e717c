// What the browser tests do to the page: open it, open a file, run an operation from the
// panel, read a statistic; and the open band they load to have holes to fill.
import type { Page } from 'playwright-core';
import type { Browser } from './browser';

// A band around a sphere's equator, open at both ends: two holes of n edges each.
export function bandObj(n: number, rings: number): string {
  const lines: string[] = [];
  for (let j = 0; j <= rings; ++j) {
    const theta = Math.PI * (0.3 + (0.4 * j) / rings);
    for (let i = 0; i < n; ++i) {
      const phi = (2 * Math.PI * i) / n;
      lines.push(
        `v ${(Math.sin(theta) * Math.cos(phi)).toFixed(6)} ${Math.cos(theta).toFixed(6)} ${(Math.sin(theta) * Math.sin(phi)).toFixed(6)}`,
      );
    }
  }
  const id = (i: number, j: number) => j * n + (i % n) + 1;
  for (let j = 0; j < rings; ++j)
    for (let i = 0; i < n; ++i) lines.push(`f ${id(i, j)} ${id(i + 1, j)} ${id(i + 1, j + 1)} ${id(i, j + 1)}`);
  return lines.join('\n') + '\n';
}

export const stat = (page: Page, id: string) => page.locator(`[data-testid="stats-${id}"]`).textContent();
export const runs = (page: Page) => page.evaluate(() => window.polylabApp.runs);

/** A new page of the browser at `url`, once it shows its first model. */
export async function openPage(browser: Browser, url: string): Promise<Page> {
  const page = await browser.context.newPage();
  await page.goto(url);
  await page.waitForFunction(() => window.polylabApp?.loads >= 1, null, { timeout: 30_000 });
  return page;
}

/** Opens a file through the file input and waits until it is shown. */
export async function openFile(page: Page, name: string, contents: string | Buffer): Promise<void> {
  const before = await page.evaluate(() => window.polylabApp.loads);
  const buffer = typeof contents === 'string' ? Buffer.from(contents) : contents;
  await page
    .locator('[data-testid="file-input"]')
    .setInputFiles({ name, mimeType: 'application/octet-stream', buffer });
  await page.waitForFunction((n) => window.polylabApp.loads > n, before);
}

/** Runs an operation from the panel with the given parameter texts and waits for it. */
export async function runFromPanel(page: Page, op: string, params: Record<string, string> = {}): Promise<void> {
  const before = await runs(page);
  await page.selectOption('[data-testid="op-select"]', op);
  for (const [name, value] of Object.entries(params)) {
    const field = page.locator(`[data-testid="param-${name}"]`);
    if ((await field.evaluate((e) => e.tagName)) === 'SELECT') await field.selectOption(value);
    else await field.fill(value);
  }
  await page.click('[data-testid="op-run"]');
  await page.waitForFunction((n) => window.polylabApp.runs > n, before, { timeout: 60_000 });
}
