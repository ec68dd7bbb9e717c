// Shareable links: encoding and decoding of the page state, including hostile hashes.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import {
  decodeState,
  DEFAULT_VIEW,
  encodeState,
  LinkError,
  validateParams,
  type LabState,
} from '../../web/src/app/state';
import { History } from '../../web/src/app/history';
import { loadCore } from '../../web/src/engine/core';
import type { MeshStats, OperationInfo, SampleInfo } from '../../web/src/engine/types';

let operations: OperationInfo[];
let samples: SampleInfo[];

beforeAll(async () => {
  const core = await loadCore({
    wasmBinary: readFileSync(new URL('../../web/src/engine/generated/polylab.wasm', import.meta.url)),
  });
  operations = core.operations();
  samples = core.samples();
});

const decode = (hash: string) => decodeState(hash, operations, samples);
const failure = (hash: string) => {
  try {
    decode(hash);
  } catch (e) {
    expect(e).toBeInstanceOf(LinkError);
    return (e as Error).message;
  }
  throw new Error(`no error for ${hash}`);
};

describe('links', () => {
  it('round-trip a state with steps, parameters and view settings', () => {
    const fill = operations.find((o) => o.name === 'mesh.fill_holes')!;
    const state: LabState = {
      model: { kind: 'sample', name: 'noisy-torus' },
      steps: [
        {
          op: 'mesh.clean',
          params: validateParams(
            operations.find((o) => o.name === 'mesh.clean')!,
            { merge_distance_ratio: 0.001 },
          ),
        },
        { op: 'mesh.fill_holes', params: validateParams(fill, { max_hole_edges: 42, fair: false }) },
      ],
      view: {
        ...DEFAULT_VIEW,
        shading: 'flat',
        wireframe: true,
        normals: true,
        checker: true,
        uv: true,
        field: 'filled',
        colormap: 'coolwarm',
        clamp: 5,
        camera: [1, 2, 3, 0, 0, 0, 40],
      },
    };
    const hash = encodeState(state);
    expect(hash).toMatch(
      /^model=sample:noisy-torus&step=mesh\.clean;merge_distance_ratio=0\.001&step=mesh\.fill_holes;max_hole_edges=42;refine=true;fair=false&view=/,
    );
    expect(decode(`#${hash}`)).toEqual(state);
  });

  it('round-trip the scene models and refuse unknown scene settings', () => {
    const state: LabState = {
      model: { kind: 'sample', name: 'bunny' },
      steps: [],
      view: { ...DEFAULT_VIEW, camera: [] },
      scene: [
        {
          model: { kind: 'sample', name: 'points-bunny' },
          visible: true,
          matrix: [0.1 + 0.2, -1, 0, 1e-17, 1, 0, 0, 2, 0, 0, 1, -3.25, 0, 0, 0, 1],
        },
        { model: { kind: 'url', url: 'https://example.org/a.ply' }, visible: false },
      ],
    };
    const hash = encodeState(state);
    expect(hash).toContain('scene=sample:points-bunny;matrix:');
    expect(decode(`#${hash}`)).toEqual(state);
    expect(() => decode('#model=sample:bunny&scene=sample:bunny;glowing')).toThrow(/hidden/);
    expect(() => decode('#model=sample:bunny&scene=sample:bunny;matrix:1,2,3')).toThrow(/16 numbers/);
    expect(() => decode('#model=sample:bunny&scene=sample:teapot')).toThrow(/unknown sample/);
  });

  it('encode URLs and odd characters so they survive', () => {
    const state: LabState = {
      model: { kind: 'url', url: 'https://example.org/models/a&b;c=d.ply?x=1#frag' },
      steps: [],
      view: { ...DEFAULT_VIEW, camera: [] },
    };
    expect(decode(encodeState(state))?.model).toEqual(state.model);
  });

  it('an empty hash means no state', () => {
    expect(decode('')).toBeNull();
    expect(decode('#')).toBeNull();
  });

  it('reject hostile or broken hashes with a clear message', () => {
    expect(failure('#model=sample:teapot')).toMatch(/unknown sample 'teapot'; the samples are bunny/);
    expect(failure('#model=sample:bunny&step=mesh.explode')).toMatch(
      /step 1 of the link uses an unknown operation 'mesh.explode'/,
    );
    expect(failure('#model=sample:bunny&step=mesh.fill_holes;max_hole_edges=0')).toMatch(
      /max_hole_edges' must be between 3 and 2000/,
    );
    expect(failure('#model=sample:bunny&step=mesh.fill_holes;max_hole_edges=1e999')).toMatch(/must be a number/);
    expect(failure('#model=sample:bunny&step=mesh.fill_holes;max_hole_edges=3.5')).toMatch(/whole number/);
    expect(failure('#model=sample:bunny&step=mesh.normals;weighting=%3Cscript%3E')).toMatch(
      /must be one of angle, area/,
    );
    expect(failure('#model=sample:bunny&step=mesh.normals;evil=1')).toMatch(/unknown parameter 'evil'/);
    expect(failure('#model=url:javascript:alert(1)')).toMatch(/must start with http/);
    expect(failure('#model=url:not a url')).toMatch(/not a valid URL/);
    expect(failure('#model=file:secret.ply')).toMatch(/local file/);
    expect(failure('#step=mesh.normalize')).toMatch(/does not say which model/);
    expect(failure('#model=sample:bunny&model=sample:torus')).toMatch(/more than one model/);
    expect(failure('#model=sample:bunny&admin=1')).toMatch(/unknown part 'admin'/);
    expect(failure('#model=sample:bunny&view=shading:%3Cimg%20src=x%3E')).toMatch(/shading must be smooth or flat/);
    expect(failure('#model=sample:bunny&view=field:%3Cb%3E')).toMatch(/field name is not valid/);
    expect(failure('#model=sample:bunny&view=camera:1,2,3')).toMatch(/camera must be 7 numbers/);
    expect(failure('#model=sample:bunny&view=clamp:99')).toMatch(/between 0 and 25/);
    expect(failure('#model=sample:%E0%A4%A')).toMatch(/not properly encoded/);
    expect(failure(`#model=sample:bunny${'&step=mesh.normalize'.repeat(65)}`)).toMatch(/more than 64 steps/);
    expect(failure(`#model=sample:bunny&view=field:${'x'.repeat(20000)}`)).toMatch(/too long/);
    expect(failure('#model=sample:bunny&step')).toMatch(/part without a value/);
    expect(failure('#model=sample:bunny&step=mesh.normals;weighting')).toMatch(/parameter without a value/);
  });
});

describe('history', () => {
  const stats = {} as MeshStats;
  const entry = (label: string, bytes = 10) => ({
    label,
    detail: '',
    seconds: 0,
    stats,
    state: { model: { kind: 'sample', name: 'bunny' }, steps: [], view: DEFAULT_VIEW } as LabState,
    snapshot: new Uint8Array(bytes),
  });

  it('undoes and redoes over at least 20 steps and drops redone steps on a new one', () => {
    const h = new History();
    h.reset(entry('open'));
    for (let i = 1; i <= 25; ++i) h.push(entry(`step ${i}`));
    for (let i = 0; i < 25; ++i) expect(h.undo()).toBeDefined();
    expect(h.current?.label).toBe('open');
    expect(h.canUndo).toBe(false);
    expect(h.redo()?.label).toBe('step 1');
    h.push(entry('branch'));
    expect(h.canRedo).toBe(false);
    expect(h.all.map((e) => e.label)).toEqual(['open', 'step 1', 'branch']);
    expect(h.go(0)?.label).toBe('open');
    expect(h.go(7)).toBeUndefined();
  });

  it('keeps its memory within the limits, dropping the oldest steps first', () => {
    const h = new History({ maxEntries: 100, maxBytes: 1000 });
    h.reset(entry('open', 300));
    for (let i = 0; i < 10; ++i) h.push(entry(`step ${i}`, 300));
    expect(h.bytes).toBeLessThanOrEqual(1000);
    expect(h.all.length).toBe(3);
    expect(h.all[0].label).toBe('open'); // the opened model stays, for "original"
    expect(h.current?.label).toBe('step 9');
    const g = new History({ maxEntries: 21, maxBytes: 1e9 });
    g.reset(entry('open'));
    for (let i = 0; i < 40; ++i) g.push(entry(`step ${i}`));
    expect(g.all.length).toBe(21);
  });
});
