// The served app in Chromium: it opens with a sample shown, loads files through the file input,
// reports errors without losing the model, and exports what it shows.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { openBrowser, type Browser } from './browser';
import { coverage, decodePng } from './png';

let browser: Browser;
const stat = (id: string) => browser.page.locator(`[data-testid="stats-${id}"]`);

async function viewportCoverage() {
  const png = await browser.page.locator('[data-testid="viewport"]').screenshot();
  return coverage(decodePng(png));
}

beforeAll(async () => {
  browser = await openBrowser();
  await browser.page.goto(inject('baseUrl'));
});

afterAll(async () => {
  await browser?.close();
});

describe('the lab page', () => {
  it('opens with the bunny shown', async () => {
    await expect.poll(() => stat('vertices').textContent(), { timeout: 30_000 }).toBe('1,839');
    expect(await stat('faces').textContent()).toBe('3,674');
    expect(await stat('genus').textContent()).toBe('0');
    expect(await stat('boundary-loops').textContent()).toBe('0');
    const c = await viewportCoverage();
    // The bunny fills a good part of the view and is shaded (many distinct colours), not a
    // blank or single-colour canvas.
    expect(c.foreground).toBeGreaterThan(0.08);
    expect(c.colors).toBeGreaterThan(200);
  });

  it('loads a file through the file input', async () => {
    // A quad-meshed open box (a cube without its top): 8 vertices, 5 quads, 1 boundary loop.
    const obj = [
      'v 0 0 0',
      'v 1 0 0',
      'v 1 1 0',
      'v 0 1 0',
      'v 0 0 1',
      'v 1 0 1',
      'v 1 1 1',
      'v 0 1 1',
      'f 1 4 3 2',
      'f 1 2 6 5',
      'f 2 3 7 6',
      'f 3 4 8 7',
      'f 4 1 5 8',
      '',
    ].join('\n');
    await browser.page.locator('[data-testid="file-input"]').setInputFiles({
      name: 'box.obj',
      mimeType: 'text/plain',
      buffer: Buffer.from(obj),
    });
    await expect.poll(() => stat('vertices').textContent()).toBe('8');
    expect(await stat('faces').textContent()).toBe('5');
    expect(await stat('components').textContent()).toBe('1');
    expect(await stat('boundary-loops').textContent()).toBe('1');
    expect(await stat('genus').textContent()).toBe('0');
    expect((await viewportCoverage()).foreground).toBeGreaterThan(0.05);
  });

  it('loads a file dropped on the view', async () => {
    const off = 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n';
    await browser.page.evaluate((text) => {
      const data = new DataTransfer();
      data.items.add(new File([text], 'tetra.off'));
      document
        .getElementById('views')!
        .dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }));
    }, off);
    await expect.poll(() => stat('vertices').textContent()).toBe('4');
    expect(await stat('faces').textContent()).toBe('4');
    expect(await stat('boundary-loops').textContent()).toBe('0');
  });

  it('shows a clear error for a broken file and keeps the model', async () => {
    await browser.page.locator('[data-testid="file-input"]').setInputFiles({
      name: 'broken.ply',
      mimeType: 'application/octet-stream',
      buffer: Buffer.from(
        'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0\n',
      ),
    });
    const error = browser.page.locator('[data-testid="error"]');
    await expect.poll(() => error.isVisible()).toBe(true);
    expect(await error.textContent()).toMatch(/PLY line 9/);
    expect(await stat('vertices').textContent()).toBe('4'); // the tetrahedron is still there
  });

  it('switches samples, including point clouds', async () => {
    await browser.page.selectOption('[data-testid="sample-select"]', 'torus');
    await expect.poll(() => stat('genus').textContent()).toBe('1');
    expect(await browser.page.locator('[data-testid="error"]').isVisible()).toBe(false);
    await browser.page.selectOption('[data-testid="sample-select"]', 'points-sphere');
    await expect.poll(() => stat('vertices').textContent()).toBe('20,000');
    expect(await stat('faces').textContent()).toBe('0');
    expect((await viewportCoverage()).foreground).toBeGreaterThan(0.03);
  });

  it('exports the model as a download', async () => {
    await browser.page.selectOption('[data-testid="sample-select"]', 'cube');
    await expect.poll(() => stat('vertices').textContent()).toBe('2,402');
    await browser.page.selectOption('[data-testid="export-format"]', 'ply');
    const [download] = await Promise.all([
      browser.page.waitForEvent('download'),
      browser.page.locator('[data-testid="export"]').click(),
    ]);
    expect(download.suggestedFilename()).toBe('cube.ply');
    const path = await download.path();
    const { readFileSync } = await import('node:fs');
    const bytes = readFileSync(path);
    expect(bytes.subarray(0, 4).toString()).toBe('ply\n');
    expect(bytes.toString('latin1')).toContain('element vertex 2402');
    expect(browser.errors).toEqual([]);
  });
});
