// Course mode in Chromium: an exercise a teacher published on another host (served here over
// http with the CORS header a static host sends), its cells run, its checks pass and fail, a
// student's edits survive a reload, and a cell that never ends is stopped while the page goes
// on working.
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { openBrowser, type Browser } from './browser';
import { openPage, runFromPanel, stat } from './page';

const EXERCISE = `# A test exercise

Formulas render: $\\chi = V - E + F$.

\`\`\`js
return 6 * 7;
\`\`\`

\`\`\`check
expect: 42
\`\`\`

\`\`\`js
const m = await polylab.load('sample:bunny');
await m.run('smooth.taubin', { iterations: 3 });
return m;
\`\`\`

\`\`\`check
reference: model=sample:bunny&step=smooth.taubin;iterations=5
tolerance: 1e-6
\`\`\`

\`\`\`js
while (true) {}
\`\`\`

\`\`\`check
expect: 1
\`\`\`

\`\`\`js
return [typeof indexedDB, typeof localStorage, typeof caches];
\`\`\`
`;

let browser: Browser;
let server: Server;
let address = '';

beforeAll(async () => {
  browser = await openBrowser();
  server = createServer((req, res) => {
    const headers = { 'Access-Control-Allow-Origin': '*', 'Content-Type': 'text/markdown; charset=utf-8' };
    if (req.url === '/exercise.md') res.writeHead(200, headers).end(EXERCISE);
    else res.writeHead(404, headers).end('not found');
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  address = `http://127.0.0.1:${(server.address() as AddressInfo).port}/exercise.md`;
});

afterAll(async () => {
  await browser?.close();
  server?.close();
});

describe('course mode', () => {
  it('runs an exercise from another host: checks pass and fail, edits stay, a loop is stopped', async () => {
    const page = await openPage(browser, `${inject('baseUrl')}#exercise=${encodeURIComponent(address)}`);
    const exercise = page.locator('[data-testid="exercise"]');
    await expect.poll(() => exercise.isVisible()).toBe(true);
    expect(await page.locator('#exercise-title').textContent()).toBe('A test exercise');
    expect(await page.locator('.exercise-prose .katex').count()).toBe(1);
    const runButtons = page.locator('[data-testid="exercise-run"]');
    const checks = page.locator('[data-testid="exercise-check"]');
    const outputs = page.locator('[data-testid="exercise-output"]');
    expect(await checks.evaluateAll((c) => c.map((e) => (e as HTMLElement).dataset.status))).toEqual([
      'pending',
      'pending',
      'pending',
    ]);
    await runButtons.nth(0).click();
    await expect.poll(() => checks.nth(0).getAttribute('data-status')).toBe('pass');
    expect(await outputs.nth(0).textContent()).toBe('→ 42');
    // Three smoothing iterations are not five: fail, with the difference measured.
    await runButtons.nth(1).click();
    await expect.poll(() => checks.nth(1).getAttribute('data-status'), { timeout: 30_000 }).toBe('fail');
    expect(await checks.nth(1).textContent()).toMatch(/fail: relative difference [0-9.e+-]+ \(tolerance/);
    // Edited to five, it passes.
    const cell = page.locator('[data-testid="exercise-cell"]').nth(1);
    await cell.fill((await cell.inputValue()).replace('iterations: 3', 'iterations: 5'));
    await runButtons.nth(1).click();
    await expect.poll(() => checks.nth(1).getAttribute('data-status'), { timeout: 30_000 }).toBe('pass');
    // A loop that never ends: Stop ends it, and the cells run again after.
    await runButtons.nth(2).click();
    await expect.poll(() => runButtons.nth(2).textContent()).toBe('Stop');
    await page.waitForTimeout(500);
    await runButtons.nth(2).click();
    await expect.poll(() => outputs.nth(2).textContent()).toBe('Stopped.');
    expect(await checks.nth(2).getAttribute('data-status')).toBe('fail');
    // The page's storage (other exercises' work, the workspace) is out of a cell's reach.
    await runButtons.nth(3).click();
    await expect.poll(() => outputs.nth(3).textContent()).toBe('→ ["undefined","undefined","undefined"]');
    await page.locator('[data-testid="exercise-cell"]').nth(0).fill('return 6 * 8;');
    await runButtons.nth(0).click();
    await expect.poll(() => checks.nth(0).getAttribute('data-status')).toBe('fail');
    expect(await checks.nth(0).textContent()).toContain('expected 42, got 48');
    // A reload keeps the student's code and verdicts.
    await page.reload();
    await expect.poll(() => exercise.isVisible()).toBe(true);
    expect(await page.locator('[data-testid="exercise-cell"]').nth(0).inputValue()).toBe('return 6 * 8;');
    expect(await page.locator('[data-testid="exercise-check"]').nth(1).getAttribute('data-status')).toBe('pass');
    // The lab under it still works.
    await page.click('[data-testid="exercise-close"]');
    await expect.poll(() => exercise.isHidden()).toBe(true);
    await runFromPanel(page, 'subdivide.loop');
    expect(await stat(page, 'faces')).toBe('14,696');
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it('says why an exercise cannot be fetched, and the lab stays', async () => {
    const page = await openPage(
      browser,
      `${inject('baseUrl')}#exercise=${encodeURIComponent(address.replace('exercise', 'missing'))}`,
    );
    await expect.poll(() => page.locator('[data-testid="error"]').textContent()).toMatch(/404/);
    expect(await page.locator('[data-testid="exercise"]').isHidden()).toBe(true);
    expect(await stat(page, 'faces')).toBe('3,674');
    await page.close();
  });
});
