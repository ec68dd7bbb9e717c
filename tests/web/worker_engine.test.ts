// WorkerEngine (the page's engine) against the real worker handler behind a fake Worker in
// Node: cancelling by restart, then restoring every model under its own handle.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { WorkerEngine } from '../../web/src/engine/client';
import { loadCore, type Core } from '../../web/src/engine/core';
import { LocalEngine } from '../../web/src/engine/engine';
import type { RequestMessage, ResponseMessage } from '../../web/src/engine/protocol';
import { answer } from '../../web/src/engine/worker_handler';

let core: Core;

beforeAll(async () => {
  core = await loadCore({
    wasmBinary: readFileSync(new URL('../../web/src/engine/generated/polylab.wasm', import.meta.url)),
  });
});

/** A Worker whose messages are answered by worker_handler.ts one macrotask later. Terminating
 * drops what it has not answered yet, as a real worker's termination does. */
class FakeWorker {
  onmessage: ((event: MessageEvent<ResponseMessage>) => void) | null = null;
  onerror: ((event: ErrorEvent) => void) | null = null;
  private engine = new LocalEngine(core);
  private terminated = false;

  postMessage(message: RequestMessage): void {
    const copy = structuredClone(message);
    setTimeout(() => {
      if (this.terminated) return;
      void answer(this.engine, copy, (response) => {
        if (!this.terminated) setTimeout(() => this.onmessage?.({ data: response } as MessageEvent<ResponseMessage>));
      });
    });
  }

  terminate(): void {
    this.terminated = true;
    this.engine.dispose();
  }
}

describe('WorkerEngine', () => {
  it('cancels by restarting the worker and keeps every model, even when asked at once after', async () => {
    const engine = new WorkerEngine(() => new FakeWorker() as unknown as Worker);
    expect(engine.cancelMode).toBe('restart');
    // Two models, the first released: after a restart the second one has another worker handle.
    const first = await engine.loadSample('sphere');
    const second = await engine.loadSample('torus', { snapshot: true });
    await engine.release(first.model);
    const abort = new AbortController();
    let asked: Promise<[Uint8Array, Uint8Array]> | null = null;
    const run = engine.run(
      second.model,
      'smooth.taubin',
      { iterations: 50 },
      {
        signal: abort.signal,
        onProgress: () => {
          if (asked) return;
          abort.abort();
          // Asked in the same tick as the cancel: must wait for the restore, not use a stale handle.
          asked = Promise.all([engine.snapshot(second.model), engine.exportModel(second.model, 'off')]);
        },
      },
    );
    await expect(run).rejects.toMatchObject({ code: 'cancelled' });
    expect(asked).not.toBeNull();
    const [snapshot, stats] = await asked!;
    expect(engine.restarts).toBe(1);
    expect(snapshot).toEqual(second.snapshot);
    expect(new TextDecoder().decode(stats.slice(0, 3))).toBe('OFF');
    engine.dispose();
  });

  it('recovers from a run out of memory with a new worker and every model as it was', async () => {
    const engine = new WorkerEngine(() => new FakeWorker() as unknown as Worker);
    const meshesBefore = core.liveObjects();
    const model = await engine.loadSample('bunny', { snapshot: true });
    const other = await engine.loadSample('torus', { snapshot: true });
    core.module.failNextRunForWantOfMemory(); // as std::bad_alloc deep in an operation
    const failed = engine.run(model.model, 'subdivide.loop', { levels: 2 });
    await expect(failed).rejects.toMatchObject({ code: 'out-of-memory' });
    await expect(failed).rejects.toThrow(/out of memory.*the engine was restarted; every model is as it was before/);
    expect(engine.restarts).toBe(1);
    expect(await engine.snapshot(model.model)).toEqual(model.snapshot);
    expect(await engine.snapshot(other.model)).toEqual(other.snapshot);
    const after = await engine.run(model.model, 'subdivide.loop', { levels: 1 });
    expect(after.stats.faces).toBe(4 * 3674);
    engine.dispose();
    expect(core.liveObjects()).toBe(meshesBefore);
  });

  it(
    'runs 1,000 operations in a row within 10% of the heap after the first 10, deleting every Mesh',
    { timeout: 120_000 },
    async () => {
      const engine = new WorkerEngine(() => new FakeWorker() as unknown as Worker);
      const meshesBefore = core.liveObjects();
      const loaded = await engine.loadSample('bunny', { snapshot: true });
      const original = loaded.snapshot!;
      // Ten steps that leave the model as large as they found it: fields, a trace, a reference
      // model, a refused run, and a subdivision simplified back.
      const cycle: [string, Record<string, string | number | boolean>][] = [
        ['smooth.taubin', { iterations: 2 }],
        ['curvature.mean', {}],
        ['mesh.normals', {}],
        ['subdivide.loop', { levels: 1 }],
        ['simplify.qem', { target_faces: 3674, track_distance: 'off', trace: true }],
        ['measure.distance', { reference: 'original', samples: 10000 }],
        ['smooth.laplacian', { iterations: 1, selection: 'no such selection' }],
        ['remesh.isotropic', { edge_length_ratio: 0.02, iterations: 1 }],
        ['points.sample', { count: 3000 }],
        ['recon.poisson', { depth: 5 }],
      ];
      let afterFirstTen = 0;
      let meshesDuring = 0;
      for (let round = 0; round < 100; ++round) {
        for (const [operation, params] of cycle) {
          await engine
            .run(loaded.model, operation, params, { snapshot: true, references: { original } })
            .catch((e: unknown) => expect((e as { code: string }).code).toBe('input'));
        }
        if (round === 0) {
          afterFirstTen = core.heapBytesInUse();
          meshesDuring = core.liveObjects();
          expect(meshesDuring).toBe(meshesBefore + 1); // the model itself, no reference left over
        }
        expect(core.liveObjects()).toBe(meshesDuring);
      }
      const afterThousand = core.heapBytesInUse();
      console.log(`heap in use after 10 operations ${afterFirstTen} B, after 1,000 ${afterThousand} B`);
      expect(afterThousand).toBeLessThanOrEqual(1.1 * afterFirstTen);
      await engine.release(loaded.model);
      engine.dispose();
      expect(core.liveObjects()).toBe(meshesBefore);
    },
  );
});
