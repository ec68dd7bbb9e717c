// Property-based fuzzing (fast-check) of what a user or a link hands the page: link decoding and
// the scripting API's argument checks. Whatever arrives, the answer is a valid state or a
// LinkError / PolylabError with a message, and a model a refused run was given is unchanged.
import fc from 'fast-check';
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { nodeEngine, Polylab, PolylabError, type Model } from '../../web/src/api/node';
import { decodeState, encodeState, LinkError, type LabState } from '../../web/src/app/state';
import { loadCore, type Core } from '../../web/src/engine/core';
import type { OperationInfo, ParamInfo, ParamValue, SampleInfo } from '../../web/src/engine/types';
import { COLORMAPS } from '../../web/src/view/colormap';

let core: Core;
let samples: SampleInfo[];
let operations: OperationInfo[];

beforeAll(async () => {
  core = await loadCore({
    wasmBinary: readFileSync(new URL('../../web/src/engine/generated/polylab.wasm', import.meta.url)),
  });
  samples = core.samples();
  operations = core.operations().filter((op) => op.params.every((p) => p.type !== 'model'));
});

afterAll(async () => {
  expect((await nodeEngine()).modelCount).toBe(0);
});

const decode = (hash: string) =>
  decodeState(hash, samples, (op, given) => Promise.resolve(core.parseParams(op, given, true)));

/** A value within a parameter's schema. */
function valueOf(p: ParamInfo): fc.Arbitrary<ParamValue> {
  switch (p.type) {
    case 'int':
      return fc.integer({ min: p.min ?? -1000, max: p.max ?? 1000 });
    case 'float':
      return fc.double({ min: p.min ?? -1e6, max: p.max ?? 1e6, noNaN: true, noDefaultInfinity: true });
    case 'bool':
      return fc.boolean();
    case 'choice':
      return fc.constantFrom(...(p.choices ?? ['']));
    default:
      return fc.string({ maxLength: 12 });
  }
}

/** A step: an operation with some of its parameters set, as the core fills them in. */
const step = () =>
  fc.integer({ min: 0, max: 10_000 }).chain((i) => {
    const op = operations[i % operations.length];
    const given = fc.record(Object.fromEntries(op.params.map((p) => [p.name, valueOf(p)])), {
      requiredKeys: [],
    });
    return given.map((g) => ({ op: op.name, params: core.parseParams(op.name, g, false) }));
  });

const view = () =>
  fc.record({
    shading: fc.constantFrom('smooth' as const, 'flat' as const),
    wireframe: fc.boolean(),
    pointSize: fc.constantFrom(1, 2, 3, 4, 6, 8),
    field: fc.constantFrom('', 'mean_curvature', 'distance'),
    colormap: fc.constantFrom(...COLORMAPS),
    clamp: fc.integer({ min: 0, max: 25 }),
    directions: fc.boolean(),
    normals: fc.boolean(),
    checker: fc.boolean(),
    uv: fc.boolean(),
    curves: fc.boolean(),
    curve: fc.constant(''),
    delaunay: fc.boolean(),
    sites: fc.constant(''),
    camera: fc.constantFrom<number[]>([], [1, 2, 3, 0, 0, 0, 45]),
  });

const state = (): fc.Arbitrary<LabState> =>
  fc.record({
    model: fc.constantFrom(...samples.map((s) => ({ kind: 'sample' as const, name: s.name }))),
    steps: fc.array(step(), { maxLength: 5 }),
    view: view(),
  });

/** Decoding a hash: a state, null for an empty one, or a LinkError with a message. */
async function decodedOrRefused(hash: string): Promise<LabState | null | 'refused'> {
  try {
    return await decode(hash);
  } catch (e) {
    expect(e).toBeInstanceOf(LinkError);
    expect((e as Error).message.length).toBeGreaterThan(10);
    return 'refused';
  }
}

describe('links, fuzzed', () => {
  it('every state this build can be in survives its link', async () => {
    await fc.assert(
      fc.asyncProperty(state(), async (s) => {
        expect(await decode(encodeState(s))).toEqual(s);
      }),
      { numRuns: 300 },
    );
  });

  it('any text as a hash is a state or a LinkError, and a state it gives survives its own link', async () => {
    const piece = fc.oneof(
      fc.constantFrom('model=', 'step=', 'scene=', 'view=', '&', ';', '=', '%', '%E0%A4%A', ':', ',', 'sample:bunny'),
      fc.constantFrom(...['smooth.taubin', 'iterations=3', 'camera:1,2,3', 'file:a.ply', 'id=0123456789abcdef']),
      fc.string({ maxLength: 8, unit: 'grapheme' }),
    );
    const hash = fc.oneof(
      fc.string({ maxLength: 200, unit: 'binary' }),
      fc.array(piece, { maxLength: 30 }).map((p) => p.join('')),
    );
    await fc.assert(
      fc.asyncProperty(hash, async (h) => {
        const decoded = await decodedOrRefused(h);
        if (decoded && decoded !== 'refused') expect(await decode(encodeState(decoded))).toEqual(decoded);
      }),
      { numRuns: 2000 },
    );
  });

  it('a valid link with a character changed is a state or a LinkError', async () => {
    const mutated = fc
      .tuple(state(), fc.nat(), fc.string({ minLength: 0, maxLength: 3, unit: 'binary' }), fc.nat({ max: 3 }))
      .map(([s, at, insert, cut]) => {
        const hash = encodeState(s);
        const i = at % (hash.length + 1);
        return hash.slice(0, i) + insert + hash.slice(i + cut);
      });
    await fc.assert(
      fc.asyncProperty(mutated, async (h) => void (await decodedOrRefused(h))),
      { numRuns: 1000 },
    );
  });
});

describe('the scripting API, fuzzed', () => {
  const anyValue = fc.oneof(
    fc.double(),
    fc.integer(),
    fc.boolean(),
    fc.string({ maxLength: 20, unit: 'binary' }),
    fc.constantFrom(null, undefined, NaN, Infinity, -Infinity, -0, 1e308, '1e999', 'true', '', [], {}, [1, 2]),
  );

  it('a run with any parameters either runs or is refused with an input error, leaving the model as it was', async () => {
    const model: Model = await Polylab.load('sample:bunny');
    const names = operations.filter((o) => o.input !== 'points').map((o) => o.name);
    const call = fc.record({
      operation: fc.oneof(fc.constantFrom(...names), fc.string({ maxLength: 16 })),
      params: fc.dictionary(
        fc.oneof(
          fc.constantFrom('iterations', 'levels', 'lambda', 'selection', 'target_ratio', 'k', 'trace'),
          fc.string({ maxLength: 8 }),
        ),
        anyValue,
        { maxKeys: 4 },
      ),
    });
    try {
      const before = model.stats();
      await fc.assert(
        fc.asyncProperty(call, async ({ operation, params }) => {
          // Cheap runs only: an accepted call is checked by parseParams alone when it would be slow.
          try {
            core.parseParams(operation, params, false);
          } catch (e) {
            expect(e).toBeInstanceOf(PolylabError);
            expect((e as PolylabError).code).toBe('input');
            const refused = await model.run(operation, params as Record<string, ParamValue>).then(
              () => null,
              (error: unknown) => error,
            );
            expect(refused).toBeInstanceOf(PolylabError);
            expect((refused as PolylabError).code).toBe('input');
            expect((refused as PolylabError).message).toMatch(/\w{3}/);
            expect(model.stats()).toEqual(before);
          }
        }),
        { numRuns: 400 },
      );
    } finally {
      await model.dispose();
    }
  });

  it('meshes from any arrays are built or refused with a message, never half made', () => {
    const meshes = core.liveObjects();
    const numbers = fc.array(fc.oneof(fc.double(), fc.integer({ min: -2, max: 40 })), { maxLength: 60 });
    fc.assert(
      fc.property(numbers, numbers, numbers, (positions, indices, offsets) => {
        try {
          const mesh = core.meshFromArrays(
            positions,
            indices.map((i) => Math.abs(Math.trunc(i)) % 2 ** 32),
            offsets.map((o) => Math.abs(Math.trunc(o)) % 2 ** 32),
          );
          try {
            expect(mesh.stats().vertices).toBe(positions.length / 3);
          } finally {
            mesh.delete();
          }
        } catch (e) {
          expect(e).toBeInstanceOf(PolylabError);
          expect((e as PolylabError).message.length).toBeGreaterThan(10);
        }
        expect(core.liveObjects()).toBe(meshes);
      }),
      { numRuns: 2000 },
    );
  });
});
