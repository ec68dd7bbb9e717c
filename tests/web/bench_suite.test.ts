// The browser benchmark's runner (web/src/app/bench/suite.ts) in Node on the wasm module: each
// repeat starts from a fresh copy of the prepared model, the figures are the core's times set
// beside the reference, every model is disposed, and every case of the standard suite runs in
// wasm to the result size its committed native reference records.
import { afterAll, describe, expect, it } from 'vitest';
import { nodeEngine, Polylab } from '../../web/src/api/node';
import {
  REFERENCE,
  reportText,
  runSuite,
  selectCases,
  SUITE,
  type Reference,
  type SuiteCase,
} from '../../web/src/app/bench/suite';

afterAll(async () => {
  expect((await nodeEngine()).modelCount).toBe(0);
});

const environment = { userAgent: 'vitest', cores: 2, crossOriginIsolated: false, threads: 1 };

describe('browser benchmark suite', () => {
  it('times each repeat on a fresh copy and divides by the reference', async () => {
    const halve: SuiteCase = {
      name: 'halve',
      what: 'QEM to half, three times',
      input: 'bunny',
      prepare: [['subdivide.loop', { levels: 1 }]],
      operation: ['simplify.qem', { target_ratio: 0.5 }],
      repeats: 3,
    };
    const reference: Reference = {
      halve: { native_ms: 2, faces: 7348, vertices: 3676, date: '', commit: 'abc', machine: 'here' },
    };
    const progress: number[] = [];
    const [r] = await runSuite(Polylab, [halve], reference, { onProgress: (p) => progress.push(p.fraction) });
    expect(r.elements).toBe(4 * 3674); // the prepared model: one Loop level of the 3674-face bunny
    expect(r.faces).toBe(7348); // half of it, not a half of a half of a half
    expect(r.sameAsNative).toBe(true);
    expect(r.warmMs).toBeGreaterThan(0);
    expect(r.ratio).toBeCloseTo(r.warmMs / 2, 12);
    expect(progress[progress.length - 1]).toBe(1);
    expect(progress.every((p, i) => i === 0 || p >= progress[i - 1])).toBe(true);

    const text = reportText([r], environment, reference);
    expect(text).toContain('| halve | 14696 | 7348 faces, as native |');
    expect(text).toContain('Native reference: here, commit abc');
  });

  it('stops at an abort and disposes what it made', async () => {
    const controller = new AbortController();
    const cases = selectCases(['smooth.taubin']);
    expect(cases.map((c) => c.name)).toEqual(['smooth.taubin_50_235k']);
    const running = runSuite(Polylab, cases, REFERENCE, {
      signal: controller.signal,
      onProgress: (p) => {
        if (p.stage.includes('run 1')) controller.abort();
      },
    });
    await expect(running).rejects.toThrow();
    // afterAll checks that no model is left
  });

  it('runs every standard case in wasm to the result size of its native reference', { timeout: 180_000 }, async () => {
    const once = SUITE.map((c) => ({ ...c, repeats: 1 }));
    const results = await runSuite(Polylab, once, REFERENCE);
    const differing = results
      .filter((r) => r.sameAsNative !== true)
      .map((r) => `${r.name}: ${r.faces} faces ${r.vertices} vertices, native ${JSON.stringify(REFERENCE[r.name])}`);
    expect(differing).toEqual([]); // a reference older than the code: npm run bench suite.
    expect(results.length).toBe(SUITE.length);
  });
});
