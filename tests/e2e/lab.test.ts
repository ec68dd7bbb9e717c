// The lab in Chromium: running operations from the generated panel, cancelling a long one,
// undo and redo, and links that reproduce a result in a new page.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { openBrowser, type Browser } from './browser';
import { bandObj, openFile, openPage as openPageOf, runFromPanel, runs, stat } from './page';
import { coverage, decodePng } from './png';

let browser: Browser;

const formatFaces = (n: number) => n.toLocaleString('en-US');

const openPage = (url: string) => openPageOf(browser, url);
const loadObj = openFile;

beforeAll(async () => {
  browser = await openBrowser();
});

afterAll(async () => {
  await browser?.close();
});

describe('operations from the panel', () => {
  it('runs an operation, shows its figures and field, and undoes and redoes it', async () => {
    const page = await openPage(inject('baseUrl'));
    await loadObj(page, 'band.obj', bandObj(64, 16));
    expect(await stat(page, 'boundary-loops')).toBe('2');
    await runFromPanel(page, 'mesh.fill_holes', { max_hole_edges: '100' });
    expect(await stat(page, 'boundary-loops')).toBe('0');
    expect(await stat(page, 'genus')).toBe('0');
    expect(await page.locator('[data-testid="figures"] [data-figure="holes_filled"]').textContent()).toBe('2');
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('filled');
    expect(await page.locator('[data-testid="legend"]').isVisible()).toBe(true);
    // The history: the page's first model, the band opened over it, and the step.
    const items = page.locator('[data-testid="history"] li');
    expect(await items.count()).toBe(3);
    expect(await items.nth(1).textContent()).toMatch(/open band\.obj/);
    expect(await items.nth(2).textContent()).toMatch(/mesh\.fill_holes.*max_hole_edges=100/);

    await page.click('[data-testid="undo"]');
    await expect.poll(() => stat(page, 'boundary-loops')).toBe('2');
    expect(await page.locator('[data-testid="legend"]').isVisible()).toBe(false);
    await page.click('[data-testid="redo"]');
    await expect.poll(() => stat(page, 'boundary-loops')).toBe('0');
    // The keyboard: Ctrl+Z and Ctrl+Shift+Z.
    await page.locator('[data-testid="viewport"]').focus();
    await page.keyboard.press('Control+z');
    await expect.poll(() => stat(page, 'boundary-loops')).toBe('2');
    await page.keyboard.press('Control+Shift+z');
    await expect.poll(() => stat(page, 'boundary-loops')).toBe('0');
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it('refuses out-of-range parameters with a message and runs nothing', async () => {
    const page = await openPage(inject('baseUrl'));
    await page.selectOption('[data-testid="op-select"]', 'mesh.fill_holes');
    await page.locator('[data-testid="param-max_hole_edges"]').fill('1');
    await page.click('[data-testid="op-run"]');
    const error = page.locator('[data-testid="error"]');
    await expect.poll(() => error.isVisible()).toBe(true);
    expect(await error.textContent()).toMatch(/max_hole_edges' must be between 3 and 2000/);
    expect(await page.locator('[data-testid="history"] li').count()).toBe(1);
    await page.close();
  });
});

describe('scripting and pictures', () => {
  it('exposes the API on window.polylab, with the page model as window.polylab.current', async () => {
    const page = await openPage(inject('baseUrl'));
    const result = await page.evaluate(async () => {
      const torus = await window.polylab.load('sample:torus');
      const genus = torus.stats().genus;
      const arrays = torus.toArrays();
      await torus.dispose();
      const run = await window.polylab.current!.run('mesh.normalize');
      return {
        genus,
        positions: arrays.positions.length,
        scale: run.figures.scale,
        ops: (await window.polylab.operations()).length,
      };
    });
    expect(result.genus).toBe(1);
    expect(result.positions).toBe(3 * 4608);
    expect(result.scale).toBeCloseTo(1 / 9.907325, 5);
    expect(result.ops).toBeGreaterThanOrEqual(7);
    // Running on the page's model updates the page: history and statistics.
    expect(await page.locator('[data-testid="history"] li').count()).toBe(2);
    expect(await stat(page, 'bbox')).toBe('1 × 0.975 × 0.761');
    await page.close();
  });

  it('saves the view as a PNG', async () => {
    const page = await openPage(inject('baseUrl'));
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="screenshot"]')]);
    expect(download.suggestedFilename()).toBe('bunny.png');
    const { readFileSync } = await import('node:fs');
    const png = readFileSync(await download.path());
    expect([...png.subarray(0, 8)]).toEqual([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
    // It is the view: the canvas's size, and the bunny where the view shows it, shaded.
    const saved = decodePng(png);
    const canvas = await page
      .locator('[data-testid="viewport"]')
      .evaluate((c: HTMLCanvasElement) => [c.width, c.height]);
    expect([saved.width, saved.height]).toEqual(canvas);
    // What the canvas holds now (an element screenshot would include what lies over it).
    const drawn = await page
      .locator('[data-testid="viewport"]')
      .evaluate((c: HTMLCanvasElement) => c.toDataURL('image/png').slice('data:image/png;base64,'.length));
    const shown = coverage(decodePng(Buffer.from(drawn, 'base64')));
    const file = coverage(saved);
    expect(file.foreground).toBeGreaterThan(0.08);
    expect(file.colors).toBeGreaterThan(150);
    expect(file.box.left).toBeGreaterThan(0.02);
    expect(file.box.right).toBeLessThan(0.98);
    expect(Math.abs(file.foreground - shown.foreground)).toBeLessThan(0.02);
    for (const side of ['left', 'right', 'top', 'bottom'] as const)
      expect(Math.abs(file.box[side] - shown.box[side])).toBeLessThan(0.02);
    await page.close();
  });
});

describe('curvature and smoothing', () => {
  it('shows a curvature field with its legend and draws principal directions', async () => {
    const page = await openPage(inject('baseUrl'));
    const loads = await page.evaluate(() => window.polylabApp.loads);
    await page.selectOption('[data-testid="sample-select"]', 'torus');
    await page.waitForFunction((n) => window.polylabApp.loads > n, loads);
    expect(await page.locator('[data-testid="directions-toggle"]').isVisible()).toBe(false);
    await runFromPanel(page, 'curvature.principal');
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('principal_max');
    await page.selectOption('[data-testid="field-select"]', 'principal_min');
    // k_min of a torus runs from -1/(R - r) inside to 1/(R + r) outside (with 2% clipped).
    expect(Number(await page.locator('[data-testid="legend-lo"]').textContent())).toBeLessThan(-1.4);
    expect(Number(await page.locator('[data-testid="legend-hi"]').textContent())).toBeGreaterThan(0.6);
    await page.check('[data-testid="directions-toggle"]');
    await runFromPanel(page, 'smooth.taubin', { iterations: '5' });
    expect(await page.locator('[data-testid="history"] li').count()).toBe(4); // bunny, torus, two steps
    expect(page.url()).toContain('directions:1');
    await page.close();
  });
});

describe('simplification and measures', () => {
  it('simplifies the bunny, measures the distance to the original, and the link reproduces both', async () => {
    const page = await openPage(inject('baseUrl'));
    expect(await stat(page, 'faces')).toBe('3,674');
    await runFromPanel(page, 'simplify.qem', { target_ratio: '0.1' });
    expect(await stat(page, 'faces')).toBe('366');
    const before = await runs(page);
    await page.selectOption('[data-testid="op-select"]', 'measure.distance');
    expect(await page.locator('[data-testid="param-reference"] option').allTextContents()).toEqual(
      expect.arrayContaining(['original', 'previous', 'sample:bunny']),
    );
    await page.selectOption('[data-testid="param-reference"]', 'original');
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((n) => window.polylabApp.runs > n, before, { timeout: 60_000 });
    const hausdorff = Number(
      await page.locator('[data-testid="figures"] [data-figure="hausdorff_ratio"]').textContent(),
    );
    expect(hausdorff).toBeGreaterThan(0.005);
    expect(hausdorff).toBeLessThan(0.015);
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('distance');
    expect(page.url()).toContain('reference');

    const again = await openPage(page.url());
    await again.waitForFunction(() => window.polylabApp.runs >= 2, null, { timeout: 60_000 });
    expect(await stat(again, 'faces')).toBe('366');
    expect(Number(await again.locator('[data-testid="figures"] [data-figure="hausdorff_ratio"]').textContent())).toBe(
      hausdorff,
    );
    await again.close();
    await page.close();
  });
});

describe('parametrization', () => {
  it('flattens the torus: UV layout, checker and seams, an OBJ with vt, and a link that reproduces it', async () => {
    const page = await openPage(inject('baseUrl'));
    const loads = await page.evaluate(() => window.polylabApp.loads);
    await page.selectOption('[data-testid="sample-select"]', 'torus');
    await page.waitForFunction((n) => window.polylabApp.loads > n, loads);
    expect(await page.locator('[data-testid="uv-toggle"]').isVisible()).toBe(false);
    await runFromPanel(page, 'param.lscm');
    const figure = (name: string) => page.locator(`[data-testid="figures"] [data-figure="${name}"]`).textContent();
    expect(await figure('flipped_triangles')).toBe('0');
    expect(Number(await figure('seam_edges'))).toBeGreaterThan(0);
    await expect.poll(() => page.locator('[data-testid="uv-panel"]').isVisible()).toBe(true);
    expect(await page.locator('[data-testid="uv-note"]').textContent()).toMatch(/9,216 triangles · \d+ seam edges$/);
    expect(await page.locator('[data-testid="checker-toggle"]').isChecked()).toBe(true);
    // The layout is drawn: many pixels differ from the panel's background.
    const drawn = await page.evaluate(() => {
      const c = document.querySelector<HTMLCanvasElement>('[data-testid="uv-view"]')!;
      const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] > 100) ++n;
      return n;
    });
    expect(drawn).toBeGreaterThan(5000);
    // The checker is what changes the picture: off shows the plain surface, on again the same checker.
    const viewport = () => page.locator('[data-testid="viewport"]').screenshot();
    const checkered = await viewport();
    await page.locator('[data-testid="checker-toggle"]').uncheck();
    await expect.poll(async () => (await viewport()).equals(checkered)).toBe(false);
    await page.locator('[data-testid="checker-toggle"]').check();
    await expect.poll(async () => (await viewport()).equals(checkered)).toBe(true);

    await page.selectOption('[data-testid="export-format"]', 'obj');
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.locator('[data-testid="export"]').click(),
    ]);
    const { readFileSync } = await import('node:fs');
    const obj = readFileSync(await download.path()).toString();
    expect(obj.split('\n').filter((l) => l.startsWith('vt ')).length).toBeGreaterThan(4608); // seams add corners
    expect(obj).toMatch(/\nf \d+\/\d+ \d+\/\d+ \d+\/\d+/);

    const again = await openPage(page.url());
    await again.waitForFunction(() => window.polylabApp.runs >= 1, null, { timeout: 60_000 });
    await expect.poll(() => again.locator('[data-testid="uv-panel"]').isVisible()).toBe(true);
    expect(await again.locator('[data-testid="checker-toggle"]').isChecked()).toBe(true);
    await again.close();
    await page.close();
  });
});

describe('point clouds', () => {
  it('estimates normals, shows them, reconstructs a watertight torus and undoes back to the points', async () => {
    const page = await openPage(inject('baseUrl'));
    const loads = await page.evaluate(() => window.polylabApp.loads);
    await page.selectOption('[data-testid="sample-select"]', 'points-torus');
    await page.waitForFunction((n) => window.polylabApp.loads > n, loads);
    expect(await stat(page, 'faces')).toBe('0');
    await runFromPanel(page, 'points.normals', { k: '12' });
    await page.locator('[data-testid="normals-toggle"]').check();
    expect(page.url()).toContain('normals:1');
    await runFromPanel(page, 'recon.level_set', { resolution: '64' });
    expect(Number((await stat(page, 'faces'))!.replace(/,/g, ''))).toBeGreaterThan(5000);
    expect(await stat(page, 'genus')).toBe('1');
    expect(await stat(page, 'boundary-loops')).toBe('0');
    await page.click('[data-testid="undo"]');
    await expect.poll(() => stat(page, 'faces')).toBe('0');
    await page.close();
  });
});

describe('reconstruction from a scan', () => {
  // A simulated single-view range scan, as a scanner's PLY: positions only, no normals.
  async function scanPly(sample: string): Promise<Buffer> {
    const { Polylab } = await import('../../web/src/api/node');
    const scan = await Polylab.load(`sample:${sample}`);
    const bytes = await scan.export('ply');
    await scan.dispose();
    return Buffer.from(bytes);
  }

  // Every progress text the page shows while `action` runs, and the page's own responsiveness
  // figures.
  async function watchProgress(page: Page): Promise<void> {
    await page.evaluate(() => {
      const seen: string[] = [];
      (window as unknown as { progressSeen: string[] }).progressSeen = seen;
      // Every text the bar showed, also those replaced before the observer ran (its records
      // keep the text nodes that were added).
      new MutationObserver((records) => {
        for (const r of records) for (const n of r.addedNodes) seen.push(n.textContent ?? '');
      }).observe(document.getElementById('progress-text')!, { childList: true, characterData: true, subtree: true });
    });
  }

  it('turns a dropped scan into a closed mesh in one operation, showing each stage', async () => {
    const page = await openPage(inject('baseUrl'));
    await page.locator('[data-testid="file-input"]').setInputFiles({
      name: 'torus-scan.ply',
      mimeType: 'application/octet-stream',
      buffer: await scanPly('scan-torus'),
    });
    await page.waitForFunction(() => window.polylabApp.current?.name === 'torus-scan.ply');
    const points = await stat(page, 'vertices');
    expect(await stat(page, 'faces')).toBe('0');
    await watchProgress(page);
    await runFromPanel(page, 'recon.poisson');
    expect(await stat(page, 'components')).toBe('1');
    expect(await stat(page, 'boundary-loops')).toBe('0');
    expect(await stat(page, 'genus')).toBe('1');
    const figure = (name: string) => page.locator(`[data-testid="figures"] [data-figure="${name}"]`).textContent();
    expect(await figure('normals_estimated')).toBe('true');
    expect(await figure('open_scan')).toBe('true');
    expect(await figure('advice')).toContain('density_trim');
    const seen: string[] = await page.evaluate(() => (window as unknown as { progressSeen: string[] }).progressSeen);
    for (const stage of [
      'orienting',
      'octree',
      'splatting the normals',
      'divergence',
      'solving depth 8 of 8',
      'extraction',
    ])
      expect(
        seen.some((t) => t.includes(stage)),
        `${stage} in ${seen.join(' | ')}`,
      ).toBe(true);
    // The progress never stalls long, so a cancel is seen soon in every stage.
    expect(await page.evaluate(() => window.polylabApp.metrics.maxProgressGapMs)).toBeLessThan(600);
    // Undo gives the points back.
    await page.click('[data-testid="undo"]');
    await expect.poll(() => stat(page, 'vertices')).toBe(points);
    await page.close();
  });

  it('cancels in every stage of the reconstruction and keeps the scan', async () => {
    const page = await openPage(inject('baseUrl'));
    await page.locator('[data-testid="file-input"]').setInputFiles({
      name: 'bunny-scan.ply',
      mimeType: 'application/octet-stream',
      buffer: await scanPly('scan-bunny'),
    });
    await page.waitForFunction(() => window.polylabApp.current?.name === 'bunny-scan.ply');
    const points = await stat(page, 'vertices');
    await page.selectOption('[data-testid="op-select"]', 'recon.poisson');
    await page.locator('[data-testid="param-depth"]').fill('9');
    for (const stage of [
      'orienting',
      'octree',
      'splatting',
      'divergence',
      'solving depth 8',
      'solving depth 9',
      'extraction',
    ]) {
      // Cancel as soon as the page shows the stage (an observer, not a poll, so short stages
      // are caught too).
      await page.evaluate((wanted) => {
        const text = document.getElementById('progress-text')!;
        const observer = new MutationObserver(() => {
          if ((text.textContent ?? '').includes(wanted)) {
            observer.disconnect();
            (document.querySelector('[data-testid="cancel"]') as HTMLButtonElement).click();
          }
        });
        observer.observe(text, { childList: true, characterData: true, subtree: true });
      }, stage);
      await page.click('[data-testid="op-run"]');
      await expect.poll(() => page.locator('[data-testid="progress"]').isVisible(), { timeout: 30_000 }).toBe(false);
      expect(await page.locator('[data-testid="error"]').textContent(), stage).toMatch(
        /Cancelled; the model is unchanged/,
      );
      expect(await stat(page, 'vertices')).toBe(points);
      expect(await stat(page, 'faces')).toBe('0');
      expect(await page.locator('[data-testid="history"] li').count()).toBe(2); // bunny, the scan
    }
    await page.close();
  });
});

describe('registration', () => {
  it('moves the bunny by clicked-style pairs, brings it back by ICP, plots the RMS and colours the residual', async () => {
    const page = await openPage(inject('baseUrl'));
    // 10 degrees about z and a shift: ICP from where the pairs put it iterates back (a coarse
    // start would land on the original at once, leaving no series to plot).
    await runFromPanel(page, 'register.pairs', {
      pairs:
        '0 0 0 > 0.1 0.2 0.3; 1 0 0 > 1.08480775 0.37364818 0.3; 0 1 0 > -0.07364818 1.18480775 0.3; 0 0 1 > 0.1 0.2 1.3',
    });
    const figure = (name: string) => page.locator(`[data-testid="figures"] [data-figure="${name}"]`).textContent();
    expect(Number(await figure('rotation_degrees'))).toBeCloseTo(10, 4);
    const moved = await stat(page, 'bbox');
    await page.selectOption('[data-testid="op-select"]', 'register.icp');
    await page.selectOption('[data-testid="param-target"]', 'original');
    const before = await runs(page);
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((n) => window.polylabApp.runs > n, before, { timeout: 60_000 });
    expect(Number(await figure('rms_ratio'))).toBeLessThan(1e-6);
    expect(await page.locator('[data-testid="figure-plot"]').isVisible()).toBe(true);
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('residual');
    // Discard puts the model back where the pairs had moved it.
    expect(await stat(page, 'bbox')).not.toBe(moved);
    await page.click('[data-testid="result-discard"]');
    await expect
      .poll(() => page.locator('[data-testid="history"] li.current').textContent())
      .toContain('register.pairs');
    // The statistics follow the history list once the model is shown.
    await expect.poll(() => stat(page, 'bbox')).toBe(moved);
    await page.close();
  });

  it('aligns a scene model onto the edited one, and the link keeps its pose', async () => {
    const page = await openPage(inject('baseUrl'));
    await runFromPanel(page, 'register.pairs', {
      pairs: '0 0 0 > 1 0.5 0; 1 0 0 > 1.97 0.74 0; 0 1 0 > 0.76 1.47 0; 0 0 1 > 1 0.5 1',
    });
    await page.selectOption('[data-testid="scene-add"]', 'points-bunny');
    await expect.poll(() => page.locator('[data-testid="scene-list"] li').count()).toBe(1);
    await page.click('[data-testid="scene-align"]');
    // The alignment takes about a second, more on a busy machine: longer than poll's default.
    await expect.poll(() => page.url(), { timeout: 60_000 }).toContain(';matrix:');
    // The scene cloud now sits on the moved bunny: aligning the bunny to it barely moves it.
    const check = async (p: Page) => {
      await p.selectOption('[data-testid="op-select"]', 'register.icp');
      await p.selectOption('[data-testid="param-target"]', 'scene:points-bunny');
      const before = await runs(p);
      await p.click('[data-testid="op-run"]');
      await p.waitForFunction((n) => window.polylabApp.runs > n, before, { timeout: 60_000 });
      return Number(await p.locator('[data-testid="figures"] [data-figure="rotation_degrees"]').textContent());
    };
    const link = page.url();
    expect(await check(page)).toBeLessThan(0.5);
    const again = await openPage(link);
    await again.waitForFunction(() => window.polylabApp.runs >= 1, null, { timeout: 60_000 });
    expect(await again.locator('[data-testid="scene-list"] li').count()).toBe(1);
    expect(await check(again)).toBeLessThan(0.5);
    await again.close();
    await page.close();
  });

  it('picks point pairs by clicking the model and then the scene model, and aligns by them', async () => {
    const page = await openPage(inject('baseUrl'));
    await page.selectOption('[data-testid="scene-add"]', 'bunny');
    await expect.poll(() => page.locator('[data-testid="scene-list"] li').count()).toBe(1);
    await page.click('[data-testid="pick-pairs"]');
    expect(await page.locator('[data-testid="pick-note"]').textContent()).toContain('click a point on the model');
    // The same spots on the model and on its copy in the scene: three pairs.
    const box = (await page.locator('[data-testid="viewport"]').boundingBox())!;
    const spots = [
      [0.5, 0.55],
      [0.42, 0.45],
      [0.58, 0.62],
    ];
    for (const [fx, fy] of spots)
      for (let twice = 0; twice < 2; ++twice) await page.mouse.click(box.x + fx * box.width, box.y + fy * box.height);
    // Picks on the model go through its BVH in the worker: their answers come a moment later.
    await expect.poll(() => page.locator('[data-testid="pick-note"]').textContent()).toBe('3 pairs: Run aligns them');
    expect(await page.locator('[data-testid="op-select"]').inputValue()).toBe('register.pairs');
    expect((await page.locator('[data-testid="param-pairs"]').inputValue()).split(';').length).toBe(3);
    const before = await runs(page);
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((n) => window.polylabApp.runs > n, before, { timeout: 60_000 });
    // Each spot picked on both copies: the alignment barely moves the model.
    expect(
      Number(await page.locator('[data-testid="figures"] [data-figure="rotation_degrees"]').textContent()),
    ).toBeLessThan(3);
    await page.close();
  });

  it('aligns to a model of the scene, and the link brings the scene back', async () => {
    const page = await openPage(inject('baseUrl'));
    await runFromPanel(page, 'register.pairs', {
      pairs: '0 0 0 > 1 0.5 0; 1 0 0 > 1.97 0.74 0; 0 1 0 > 0.76 1.47 0; 0 0 1 > 1 0.5 1',
    });
    await page.selectOption('[data-testid="scene-add"]', 'points-bunny');
    await expect.poll(() => page.locator('[data-testid="scene-list"] li').count()).toBe(1);
    await page.selectOption('[data-testid="op-select"]', 'register.icp');
    expect(await page.locator('[data-testid="param-target"]').inputValue()).toBe('scene:points-bunny');
    await page.selectOption('[data-testid="param-init"]', 'coarse');
    const before = await runs(page);
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((n) => window.polylabApp.runs > n, before, { timeout: 60_000 });
    // The scene's cloud samples the surface between the mesh's vertices: a small residual.
    const rms = Number(await page.locator('[data-testid="figures"] [data-figure="rms_ratio"]').textContent());
    expect(rms).toBeLessThan(2e-3);
    expect(
      Number(await page.locator('[data-testid="figures"] [data-figure="rotation_degrees"]').textContent()),
    ).toBeGreaterThan(10);
    await page.locator('[data-testid="scene-visible"]').uncheck();
    expect(page.url()).toContain('scene=sample:points-bunny;hidden');
    // A file joins the scene too: the link names it by content id, and this browser keeps it.
    await page
      .locator('[data-testid="scene-file"]')
      .setInputFiles({ name: 'band.obj', mimeType: 'text/plain', buffer: Buffer.from(bandObj(12, 2)) });
    await expect.poll(() => page.locator('[data-testid="scene-list"] li').count()).toBe(2);
    expect(page.url()).toMatch(/scene=file:band\.obj;id=[0-9a-f]{16};bytes=\d+/);

    const again = await openPage(page.url());
    await again.waitForFunction(() => window.polylabApp.runs >= 2, null, { timeout: 60_000 });
    await expect.poll(() => again.locator('[data-testid="scene-list"] li').count()).toBe(2);
    expect(await again.locator('[data-testid="scene-visible"]').first().isChecked()).toBe(false);
    expect(Number(await again.locator('[data-testid="figures"] [data-figure="rms_ratio"]').textContent())).toBe(rms);
    await again.close();
    await page.close();
  });
});

describe('subdivision', () => {
  it('subdivides, colours the curvature of the result, and browses the levels and the limit', async () => {
    const page = await openPage(inject('baseUrl'));
    await runFromPanel(page, 'subdivide.loop', { levels: '2' });
    expect(await stat(page, 'faces')).toBe('58,784'); // 3,674 x 16
    expect(await stat(page, 'genus')).toBe('0');
    const note = page.locator('[data-testid="subdivision-level-note"]');
    expect(await note.textContent()).toBe('level 2: 58,784 faces');
    const shown = async () => coverage(decodePng(await page.locator('[data-testid="viewport"]').screenshot()));
    const level = page.locator('[data-testid="subdivision-level"]');
    await level.fill('0');
    await expect.poll(() => note.textContent()).toBe('level 0: 3,674 faces');
    await level.fill('1');
    await expect.poll(() => note.textContent()).toBe('level 1: 14,696 faces');
    expect((await shown()).foreground).toBeGreaterThan(0.08);
    await page.check('[data-testid="subdivision-limit"]');
    await expect.poll(() => note.textContent()).toBe('level 1, on the limit surface: 14,696 faces');
    // The previews are not steps: the model and its history are the subdivision's.
    expect(await stat(page, 'faces')).toBe('58,784');
    expect(await page.locator('[data-testid="history"] li').count()).toBe(2);
    await page.uncheck('[data-testid="subdivision-limit"]');
    await level.fill('2');
    await expect.poll(() => note.textContent()).toBe('level 2 (the result)');
    await runFromPanel(page, 'curvature.mean');
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('mean_curvature');
    expect(await page.locator('[data-testid="result-levels"]').isVisible()).toBe(false);
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it('refines only where a field selects, and names a missing field', async () => {
    const page = await openPage(inject('baseUrl'));
    await runFromPanel(page, 'curvature.mean');
    // The bunny's ears and edges curve most: refine where the mean curvature is above 0.5.
    await runFromPanel(page, 'subdivide.loop', { levels: '2', selection: 'mean_curvature' });
    const faces = Number(String(await stat(page, 'faces')).replace(/,/g, ''));
    expect(faces).toBeGreaterThan(3674 + 1000);
    expect(faces).toBeLessThan(3674 * 16);
    expect(await stat(page, 'genus')).toBe('0');
    await runFromPanel(page, 'curvature.gaussian');
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('gaussian_curvature');
    await page.selectOption('[data-testid="op-select"]', 'subdivide.loop');
    await page.locator('[data-testid="param-selection"]').fill('ears');
    await page.click('[data-testid="op-run"]');
    await expect.poll(() => page.locator('[data-testid="error"]').textContent()).toMatch(/no field 'ears'/);
    expect(await stat(page, 'faces')).toBe(formatFaces(faces));
    await page.close();
  });

  it('refuses quads for Loop with a message and keeps the model', async () => {
    const page = await openPage(inject('baseUrl'));
    await runFromPanel(page, 'subdivide.catmull_clark');
    const before = await stat(page, 'faces');
    await page.selectOption('[data-testid="op-select"]', 'subdivide.loop');
    await page.click('[data-testid="op-run"]');
    await expect.poll(() => page.locator('[data-testid="error"]').textContent()).toMatch(/run mesh\.triangulate first/);
    expect(await stat(page, 'faces')).toBe(before);
    await page.close();
  });
});

describe('splines', () => {
  it("tessellates the teapot's Bézier patches and draws curves with their construction", async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:teapot-patches&view=curves:1`);
    await runFromPanel(page, 'spline.surface', { kind: 'bezier', samples: '16' });
    expect(await stat(page, 'faces')).toBe('16,384'); // 32 patches x 2 x 16 x 16
    expect(await page.locator('[data-testid="figures"] [data-figure="patches"]').textContent()).toBe('32');

    // The curve editor opens on a cubic B-spline of five points: three rounds of de Boor.
    const canvas = page.locator('[data-testid="curve-canvas"]');
    const note = page.locator('[data-testid="curve-note"]');
    await expect.poll(() => canvas.getAttribute('data-rounds')).toBe('3');
    const picture = () => canvas.evaluate((c: HTMLCanvasElement) => c.toDataURL());
    const box = (await canvas.boundingBox())!;
    const side = Math.min(box.width, box.height);
    const at = (u: number, v: number) => ({
      x: box.x + (box.width - side) / 2 + u * side,
      y: box.y + (box.height - side) / 2 + (1 - v) * side,
    });
    // Too few points for the degree: the editor says what to do.
    await page.click('[data-testid="curve-clear"]');
    for (const [u, v] of [
      [0.1, 0.1],
      [0.3, 0.9],
      [0.6, 0.9],
    ]) {
      const p = at(u, v);
      await page.mouse.click(p.x, p.y);
    }
    await expect.poll(() => note.textContent()).toMatch(/needs at least 4 control points: add 1/);
    const p4 = at(0.9, 0.2);
    await page.mouse.click(p4.x, p4.y);
    await expect.poll(() => note.textContent()).toMatch(/^4 points, degree 3; de Boor's/);
    // Bézier: de Casteljau with as many rounds as the degree; the slider moves the construction.
    await page.selectOption('[data-testid="curve-kind"]', 'bezier');
    await expect.poll(() => note.textContent()).toMatch(/de Casteljau's construction at t = 0\.5$/);
    const before = await picture();
    await page.locator('[data-testid="curve-t"]').fill('0.25');
    await expect.poll(() => note.textContent()).toMatch(/t = 0\.25$/);
    expect(await picture()).not.toBe(before);
    // Dragging a point moves the curve.
    const start = at(0.3, 0.9),
      end = at(0.4, 0.5);
    const moved = await picture();
    await page.mouse.move(start.x, start.y);
    await page.mouse.down();
    await page.mouse.move(end.x, end.y, { steps: 4 });
    await page.mouse.up();
    expect(await canvas.getAttribute('data-points')).toBe('4');
    await expect.poll(picture).not.toBe(moved);
    // NURBS: the selected point's weight pulls the curve.
    await page.selectOption('[data-testid="curve-kind"]', 'nurbs');
    const unweighted = await picture();
    await page.locator('[data-testid="curve-weight"]').fill('6');
    await expect.poll(picture).not.toBe(unweighted);
    await page.locator('[data-testid="curve-weight"]').fill('0');
    await expect.poll(() => note.textContent()).toMatch(/positive/);
    await page.locator('[data-testid="curve-weight"]').fill('6');
    // The link holds the polygon: a new page draws the same curve.
    await expect.poll(() => page.evaluate(() => location.hash)).toMatch(/curve:nurbs,3,0\.25,/);
    const again = await openPage(`${inject('baseUrl')}${await page.evaluate(() => location.hash)}`);
    await expect.poll(() => again.locator('[data-testid="curve-canvas"]').getAttribute('data-points')).toBe('4');
    expect(await again.locator('[data-testid="curve-kind"]').inputValue()).toBe('nurbs');
    expect(await again.locator('[data-testid="curve-note"]').textContent()).toBe(await note.textContent());
    expect(browser.errors).toEqual([]);
    await again.close();
    await page.close();
  });
});

describe('control nets', () => {
  it('drags a control point of a spline surface: the surface follows, and the edit is a step', async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:control-net`);
    await runFromPanel(page, 'spline.surface', { samples: '16' });
    expect(await stat(page, 'faces')).toBe('512');
    await page.check('[data-testid="net-edit"]');
    const note = page.locator('[data-testid="net-note"]');
    await expect.poll(() => note.textContent()).toBe('49 control points: drag one');
    const surface = () => page.evaluate(() => Array.from(window.polylabApp.current!.arrays.positions));
    const drag = async (point: number, dy: number) => {
      const at = (await page.evaluate((i) => window.polylabApp.netEditor.pointOnScreen(i), point))!;
      const before = await runs(page);
      await page.mouse.move(at.x, at.y);
      await page.mouse.down();
      for (let k = 1; k <= 5; ++k) await page.mouse.move(at.x, at.y + (dy * k) / 5);
      // While the point is held, the surface follows as a preview.
      await page.waitForFunction(() => window.polylabApp.netEditor.preview !== null);
      await page.mouse.up();
      // The moves are recorded, then the surface made again: two runs.
      await page.waitForFunction((n) => window.polylabApp.runs >= n + 2, before, { timeout: 30_000 });
    };
    const flat = await surface();
    await drag(24, -60);
    const moved = await surface();
    let most = 0;
    for (let i = 0; i < flat.length; ++i) most = Math.max(most, Math.abs(moved[i] - flat[i]));
    expect(most).toBeGreaterThan(0.05);
    expect(await stat(page, 'faces')).toBe('512');
    const steps = async () =>
      (await page.evaluate(() => window.polylabApp.state!.steps)).map((s) => `${s.op}:${String(s.params.moves ?? '')}`);
    expect((await steps()).map((s) => s.split(':')[0])).toEqual(['mesh.move_vertices', 'spline.surface']);
    // A second drag joins the first in one step.
    await drag(10, 40);
    const recorded = await steps();
    expect(recorded).toHaveLength(2);
    expect(recorded[0]).toMatch(/^mesh\.move_vertices:10 .*, 24 /);
    // Undo goes back to the moved net, the step before the surface.
    await page.click('[data-testid="undo"]');
    await expect.poll(() => stat(page, 'faces')).toBe('36');
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it("moves a teapot patch's corner with its copy in the next patch, so the patches stay joined", async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:teapot-patches`);
    await runFromPanel(page, 'spline.surface', { kind: 'bezier', samples: '4' });
    await page.check('[data-testid="net-edit"]');
    // Vertex 3 ends patch 0's first row; patch 1 (vertices 16 to 31) starts with the same point.
    const at = (await page.evaluate(() => window.polylabApp.netEditor.pointOnScreen(3)))!;
    const before = await runs(page);
    await page.mouse.move(at.x, at.y);
    await page.mouse.down();
    await page.mouse.move(at.x + 10, at.y - 30, { steps: 3 });
    await page.mouse.up();
    await page.waitForFunction((n) => window.polylabApp.runs >= n + 2, before, { timeout: 30_000 });
    const moves = await page.evaluate(() => String(window.polylabApp.state!.steps[0].params.moves));
    expect(moves.split(',').map((m) => m.trim().split(' ')[0])).toEqual(['3', '16']);
    await page.close();
  });
});

describe('cancel', () => {
  for (const [mode, url] of [
    ['shared flag (isolated page)', 'baseUrl'],
    ['worker restart (static host, sub-path)', 'subpathUrl'],
  ] as const) {
    it(`stops a long operation and leaves the model unchanged: ${mode}`, async () => {
      // The static host's isolating service worker is swapped for one that adds no headers (a
      // browser that ignores them): the page reloads once, then runs without isolation.
      const inert = 'self.addEventListener("activate", (e) => e.waitUntil(self.clients.claim()));';
      if (url === 'subpathUrl')
        await browser.context.route('**/isolation_sw.js', (r) =>
          r.fulfill({ contentType: 'text/javascript', body: inert }),
        );
      const page = await openPage(inject(url));
      const isolated = await page.evaluate(() => crossOriginIsolated);
      expect(isolated).toBe(url === 'baseUrl');
      if (url === 'subpathUrl')
        expect(await page.evaluate(() => navigator.serviceWorker.controller !== null)).toBe(true);
      await loadObj(page, 'wide-band.obj', bandObj(900, 3));
      const vertices = await stat(page, 'vertices');
      await page.selectOption('[data-testid="op-select"]', 'mesh.fill_holes');
      await page.locator('[data-testid="param-max_hole_edges"]').fill('2000');
      await page.click('[data-testid="op-run"]');
      // Wait until the operation reports progress, then cancel.
      await page.waitForFunction(
        () => Number((document.getElementById('progress-bar') as HTMLProgressElement).value) > 0,
        null,
        { timeout: 30_000 },
      );
      await page.click('[data-testid="cancel"]');
      await expect.poll(() => page.locator('[data-testid="progress"]').isVisible(), { timeout: 5_000 }).toBe(false);
      expect(await page.locator('[data-testid="error"]').textContent()).toMatch(/Cancelled; the model is unchanged/);
      expect(await stat(page, 'vertices')).toBe(vertices);
      expect(await stat(page, 'boundary-loops')).toBe('2');
      expect(await page.locator('[data-testid="history"] li').count()).toBe(2); // bunny, the band
      // The engine still works (after a restart the model was restored from its snapshot).
      await runFromPanel(page, 'mesh.normalize');
      expect(await stat(page, 'vertices')).toBe(vertices);
      await page.close();
      await browser.context.unrouteAll();
    });
  }
});

describe('links', () => {
  it('a copied link reproduces the result in a new page', async () => {
    const page = await openPage(inject('baseUrl'));
    const loads = await page.evaluate(() => window.polylabApp.loads);
    await page.selectOption('[data-testid="sample-select"]', 'noisy-torus');
    await page.waitForFunction((n) => window.polylabApp.loads > n, loads);
    await runFromPanel(page, 'mesh.normalize');
    await runFromPanel(page, 'mesh.clean', { merge_distance_ratio: '0.01' });
    await page.selectOption('[data-testid="shading-select"]', 'flat');
    await page.click('[data-testid="copy-link"]');
    const link = await page.locator('[data-testid="link-text"]').inputValue();
    expect(link).toContain('#model=sample:noisy-torus&step=mesh.normalize&step=mesh.clean;merge_distance_ratio=0.01');
    const want = await Promise.all(['vertices', 'faces', 'genus', 'bbox'].map((id) => stat(page, id)));

    const copy = await browser.context.newPage();
    await copy.goto(link);
    await copy.waitForFunction(() => window.polylabApp?.runs >= 2, null, { timeout: 30_000 });
    const got = await Promise.all(['vertices', 'faces', 'genus', 'bbox'].map((id) => stat(copy, id)));
    expect(got).toEqual(want);
    expect(await copy.locator('[data-testid="history"] li').count()).toBe(3);
    expect(await copy.locator('[data-testid="shading-select"]').inputValue()).toBe('flat');
    await page.close();
    await copy.close();
  });

  it('a hostile link is refused with a message and nothing of it reaches the page as HTML', async () => {
    const page = await browser.context.newPage();
    await page.goto(`${inject('baseUrl')}#model=sample:%3Cimg%20src%3Dx%20onerror%3Dalert(1)%3E`);
    await page.waitForFunction(() => window.polylabApp?.loads >= 1, null, { timeout: 30_000 });
    const error = page.locator('[data-testid="error"]');
    expect(await error.isVisible()).toBe(true);
    expect(await error.textContent()).toContain("unknown sample '<img src=x onerror=alert(1)>'");
    expect(await page.locator('img').count()).toBe(0);
    expect(await stat(page, 'vertices')).toBe('1,839'); // the default sample instead
    await page.goto(`${inject('baseUrl')}#model=sample:bunny&step=mesh.fill_holes;max_hole_edges=99999`);
    await page.waitForFunction(() => document.getElementById('error-text')?.textContent?.includes('max_hole_edges'));
    await page.close();
  });
});

describe('hulls and Delaunay', () => {
  it('runs the hull and the alpha shape of a scan from the panel', async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:points-bunny`);
    await runFromPanel(page, 'recon.alpha_shape');
    expect(await stat(page, 'faces')).toBe('39,072'); // as natively (tests/web/api.test.ts)
    expect(await page.locator('[data-testid="figures"] [data-figure="manifold"]').textContent()).toBe('true');
    await runFromPanel(page, 'hull.convex');
    expect(await stat(page, 'faces')).toBe('2,750');
    expect(await stat(page, 'genus')).toBe('0');
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it('triangulates points as they are clicked and dragged, and steps through the insertion', async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:points-bunny&view=delaunay:1`);
    const canvas = page.locator('[data-testid="delaunay-canvas"]');
    const data = (name: string) => canvas.getAttribute(`data-${name}`);
    const note = page.locator('[data-testid="delaunay-note"]');
    // It opens on twelve points: their triangulation and hull.
    await expect.poll(() => data('triangles')).not.toBe('0');
    expect(await data('points')).toBe('12');
    expect(await data('event')).toBe('finished');
    const box = (await canvas.boundingBox())!;
    const screen = async (u: number, v: number) => {
      const [cx, cy, scale] = (await data('transform'))!.split(',').map(Number);
      return { x: box.x + box.width / 2 + (u - cx) * scale, y: box.y + box.height / 2 + (cy - v) * scale };
    };
    const picture = () => canvas.evaluate((c: HTMLCanvasElement) => c.toDataURL());
    // A click adds a point: n points with h on the hull make 2n - h - 2 triangles.
    const added = await screen(0.5, 0.55);
    await page.mouse.click(added.x, added.y);
    await expect.poll(() => data('points')).toBe('13');
    await expect.poll(async () => Number(await data('triangles'))).toBe(2 * 13 - Number(await data('hull')) - 2);
    // Dragging it far out makes it a hull corner; the triangulation follows.
    const before = await picture();
    const out = await screen(1.3, 0.55);
    await page.mouse.move(added.x, added.y);
    await page.mouse.down();
    await page.mouse.move(out.x, out.y, { steps: 5 });
    await page.mouse.up();
    expect(await data('points')).toBe('13');
    await expect.poll(picture).not.toBe(before);
    await expect.poll(() => note.textContent()).toMatch(/^13 points: \d+ triangles, \d+ hull corners$/);
    // Voronoi cells: one per point.
    await page.check('[data-testid="delaunay-show-voronoi"]');
    await expect.poll(() => data('cells')).toBe('13');
    // A segment from point 0 to point 3 is kept as a constraint.
    await page.selectOption('[data-testid="delaunay-mode"]', 'segments');
    const a = await screen(0.12, 0.18),
      b = await screen(0.93, 0.5);
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move(b.x, b.y, { steps: 6 });
    await page.mouse.up();
    await expect.poll(() => data('segments')).toBe('1');
    expect(Number(await data('constraints'))).toBeGreaterThanOrEqual(1);
    // The step-through: the first step inserts the fourth point; stepping and playing move on.
    await page.click('[data-testid="delaunay-first"]');
    await expect.poll(() => data('event')).toBe('insert');
    expect(await data('step')).toBe('0');
    await expect
      .poll(() => page.locator('[data-testid="delaunay-step-text"]').textContent())
      .toMatch(/^Step 1 of \d+: point 3 /);
    await page.click('[data-testid="delaunay-next"]');
    await expect.poll(() => data('step')).toBe('1');
    await page.click('[data-testid="delaunay-play"]');
    await expect.poll(async () => Number(await data('step')), { timeout: 5000 }).toBeGreaterThan(2);
    await page.click('[data-testid="delaunay-play"]');
    const steps = Number(await data('steps'));
    expect(steps).toBeGreaterThan(10);
    await page.locator('[data-testid="delaunay-step"]').fill(String(steps));
    await expect.poll(() => data('event')).toBe('finished');
    // The link holds the points and the segment.
    await expect.poll(() => page.evaluate(() => location.hash)).toMatch(/delaunay:1;sites:[^&]*%3B0,3/);
    const again = await openPage(`${inject('baseUrl')}${await page.evaluate(() => location.hash)}`);
    const canvas2 = again.locator('[data-testid="delaunay-canvas"]');
    await expect.poll(() => canvas2.getAttribute('data-segments')).toBe('1');
    expect(await canvas2.getAttribute('data-points')).toBe('13');
    await again.close();
    // A link with fewer points than the view opens with: the old drawing is not drawn on them.
    const few = await openPage(`${inject('baseUrl')}#model=sample:points-bunny&view=delaunay:1;sites:0,0,1,0,0,1`);
    await expect.poll(() => few.locator('[data-testid="delaunay-canvas"]').getAttribute('data-triangles')).toBe('1');
    await few.close();
    // The model's vertices, seen from above; and Clear says what to do.
    await page.click('[data-testid="delaunay-from-model"]');
    await expect.poll(() => data('points')).toBe('2000');
    await expect.poll(() => note.textContent()).toMatch(/every 10th of the model's 20000 vertices/);
    expect(Number(await data('triangles'))).toBeGreaterThan(3000);
    await page.click('[data-testid="delaunay-clear"]');
    await expect.poll(() => note.textContent()).toMatch(/click to add points/);
    expect(browser.errors).toEqual([]);
    await page.close();
  });
});

describe('spatial structures', () => {
  it('draws a k-d tree level by level over a scan, and undo takes it away', async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:points-bunny`);
    const viewport = page.locator('[data-testid="viewport"]');
    const picture = () => viewport.evaluate((c: HTMLCanvasElement) => c.toDataURL());
    const plain = await picture();
    await runFromPanel(page, 'spatial.kdtree');
    expect(await page.locator('[data-testid="figures"] [data-figure="nodes"]').textContent()).toBe('4,095');
    const depth = page.locator('[data-testid="overlay-depth"]');
    expect(await depth.getAttribute('max')).toBe('11'); // 20,000 points in leaves of up to 16
    expect(await depth.inputValue()).toBe('3');
    await expect.poll(picture).not.toBe(plain);
    const level3 = await picture();
    await depth.fill('8');
    await expect.poll(() => page.locator('[data-testid="overlay-depth-value"]').textContent()).toBe('8');
    await expect.poll(picture).not.toBe(level3);
    await page.click('[data-testid="undo"]');
    await expect.poll(() => page.locator('#overlay-depth-label').isHidden()).toBe(true);
    await expect.poll(picture).toBe(plain);
    expect(browser.errors).toEqual([]);
    await page.close();
  });
  it('draws a BSP tree’s planes cell by cell, and a k-nearest search’s opened nodes in the second colour', async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:bunny`);
    const viewport = page.locator('[data-testid="viewport"]');
    const picture = () => viewport.evaluate((c: HTMLCanvasElement) => c.toDataURL());
    // Pixels of the marked colour (orange: red high, blue low), read back from the canvas.
    const orange = () =>
      viewport.evaluate(async (c: HTMLCanvasElement) => {
        const image = new Image();
        image.src = c.toDataURL();
        await image.decode();
        const copy = document.createElement('canvas');
        copy.width = image.width;
        copy.height = image.height;
        const g = copy.getContext('2d')!;
        g.drawImage(image, 0, 0);
        const d = g.getImageData(0, 0, copy.width, copy.height).data;
        let n = 0;
        for (let i = 0; i < d.length; i += 4) if (d[i] > 170 && d[i] - d[i + 2] > 90 && d[i + 1] > 80) ++n;
        return n;
      });
    const plain = await picture();
    await runFromPanel(page, 'spatial.bsp');
    const depth = page.locator('[data-testid="overlay-depth"]');
    expect(Number(await depth.getAttribute('max'))).toBeGreaterThan(8);
    await expect.poll(picture).not.toBe(plain);
    const level3 = await picture();
    await depth.fill('1'); // the root's plane only
    await expect.poll(picture).not.toBe(level3);
    expect(await orange()).toBe(0);
    await runFromPanel(page, 'points.knn', { k: '12' });
    expect(Number(await page.locator('[data-figure="query_nodes_visited"]').textContent())).toBeGreaterThan(2);
    await page.selectOption('[data-testid="field-select"]', ''); // the density's colours off
    await depth.fill((await depth.getAttribute('max')) as string);
    await expect.poll(orange).toBeGreaterThan(20);
    expect(browser.errors).toEqual([]);
    await page.close();
  });
});

describe('traces', () => {
  it('steps, plays and scrubs through a simplification’s collapses, showing the mesh at each', async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:bunny`);
    const viewport = page.locator('[data-testid="viewport"]');
    const picture = () => viewport.evaluate((c: HTMLCanvasElement) => c.toDataURL());
    await page.selectOption('[data-testid="op-select"]', 'simplify.qem');
    await page.check('[data-testid="param-trace"]');
    const n = await runs(page);
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((k) => window.polylabApp.runs > k, n, { timeout: 60_000 });
    const trace = page.locator('[data-testid="trace"]');
    await expect.poll(() => trace.isVisible()).toBe(true);
    const slider = page.locator('[data-testid="trace-slider"]');
    const note = page.locator('[data-testid="trace-note"]');
    expect(await slider.getAttribute('max')).toBe('1653'); // every collapse, as the CLI counts them
    const result = await picture();
    // The first collapse: the mesh after it shows, with the edge drawn.
    await slider.fill('0');
    await expect.poll(() => note.textContent()).toBe('collapse vertex 417 into 1531: 3672 faces left');
    await expect.poll(picture).not.toBe(result);
    await expect
      .poll(() => page.locator('[data-testid="trace-model"]').textContent())
      .toBe('The view shows the model then: 3,672 faces.'); // after the first collapse
    expect(await viewport.getAttribute('data-triangles')).toBe('3672');
    const first = await picture();
    expect(await page.locator('[data-testid="trace-values"] [data-value="faces"]').textContent()).toBe('3,672');
    await page.click('[data-testid="trace-next"]');
    await expect.poll(() => note.textContent()).toBe('collapse vertex 1085 into 1718: 3668 faces left');
    await page.click('[data-testid="trace-prev"]');
    await expect.poll(() => slider.inputValue()).toBe('0');
    await page.click('[data-testid="trace-play"]');
    await expect.poll(async () => Number(await slider.inputValue())).toBeGreaterThan(4);
    await page.click('[data-testid="trace-play"]'); // pause
    await expect.poll(picture).not.toBe(first);
    // The end is the result again; undo takes the trace away.
    await slider.fill('1653');
    await expect.poll(picture).toBe(result);
    expect(await viewport.getAttribute('data-triangles')).toBe('366');
    await page.click('[data-testid="undo"]');
    await expect.poll(() => trace.isHidden()).toBe(true);
    expect(browser.errors).toEqual([]);
    await page.close();
  });
});

describe('pipelines copied', () => {
  it('copies the steps as a command line and as a script that remakes the model in the page', async () => {
    const page = await openPage(
      `${inject('baseUrl')}#model=sample:bunny&step=smooth.taubin;iterations=5&step=simplify.qem;target_ratio=0.3`,
    );
    await expect.poll(() => stat(page, 'faces')).toBe('1,102');
    await page.click('[data-testid="copy-cli"]');
    const text = page.locator('[data-testid="pipeline-text"]');
    await expect
      .poll(() => text.inputValue())
      .toBe(
        'polylab run smooth.taubin --param iterations=5 --then simplify.qem --param target_ratio=0.3 sample:bunny result.ply',
      );
    await page.click('[data-testid="copy-script"]');
    await expect.poll(() => text.inputValue()).toContain('await model.run("simplify.qem", { target_ratio: 0.3 });');
    // The script, run with the page's own API, makes the model the page shows.
    const script = await text.inputValue();
    const faces = await page.evaluate(async (body) => {
      // eslint-disable-next-line @typescript-eslint/no-implied-eval -- running the copied script is the test
      const run = new Function('polylab', `return (async () => { ${body}\nreturn model.stats().faces; })();`) as (
        api: unknown,
      ) => Promise<number>;
      return run(window.polylab);
    }, script);
    expect(faces).toBe(1102);
    expect(browser.errors).toEqual([]);
    await page.close();
  });
});

describe('closest points', () => {
  it('draws segments from a scene model’s points to the mesh and colours the distance back', async () => {
    const page = await openPage(`${inject('baseUrl')}#model=sample:bunny`);
    await page.selectOption('[data-testid="scene-add"]', 'noisy-torus');
    await expect.poll(() => page.locator('[data-testid="scene-list"] li').count()).toBe(1);
    const viewport = page.locator('[data-testid="viewport"]');
    const picture = () => viewport.evaluate((c: HTMLCanvasElement) => c.toDataURL());
    await page.selectOption('[data-testid="op-select"]', 'spatial.closest_point');
    expect(await page.locator('[data-testid="param-other"]').inputValue()).toBe('scene:noisy-torus');
    const before = await picture();
    const n = await runs(page);
    await page.click('[data-testid="op-run"]');
    await page.waitForFunction((k) => window.polylabApp.runs > k, n, { timeout: 60_000 });
    const drawn = Number(
      (await page.locator('[data-testid="figures"] [data-figure="segments_drawn"]').textContent())!.replace(/,/g, ''),
    );
    expect(drawn).toBeGreaterThan(1000);
    expect(await page.locator('[data-testid="field-select"]').inputValue()).toBe('distance_to_other');
    // Without the colours, what differs from before the run is the segments.
    await page.selectOption('[data-testid="field-select"]', '');
    await expect.poll(picture).not.toBe(before);
    expect(browser.errors).toEqual([]);
    await page.close();
  });
});
