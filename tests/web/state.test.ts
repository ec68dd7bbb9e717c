// Shareable links: encoding and decoding of the page state, including hostile hashes.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { decodeState, DEFAULT_VIEW, encodeState, LinkError, type LabState } from '../../web/src/app/state';
import { History, type HistoryEntry } from '../../web/src/app/history';
import { loadCore, type Core } from '../../web/src/engine/core';
import type { MeshStats, ParamValues, SampleInfo } from '../../web/src/engine/types';

let core: Core;
let samples: SampleInfo[];

beforeAll(async () => {
  core = await loadCore({
    wasmBinary: readFileSync(new URL('../../web/src/engine/generated/polylab.wasm', import.meta.url)),
  });
  samples = core.samples();
});

// Links check every step's parameters with the core's own parser, as the page does.
const decode = (hash: string) =>
  decodeState(hash, samples, (op, given) => Promise.resolve(core.parseParams(op, given, true)));
const params = (op: string, given: Record<string, unknown>): ParamValues => core.parseParams(op, given, false);
const failure = async (hash: string) => {
  try {
    await decode(hash);
  } catch (e) {
    expect(e).toBeInstanceOf(LinkError);
    return (e as Error).message;
  }
  throw new Error(`no error for ${hash}`);
};

describe('links', () => {
  it('round-trip a state with steps, parameters and view settings', async () => {
    const state: LabState = {
      model: { kind: 'sample', name: 'noisy-torus' },
      steps: [
        { op: 'mesh.clean', params: params('mesh.clean', { merge_distance_ratio: 0.001 }) },
        { op: 'mesh.fill_holes', params: params('mesh.fill_holes', { max_hole_edges: 42, fair: false }) },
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
        curves: true,
        curve: 'nurbs,2,0.25,0.1,0.2,1,0.5,0.9,2.5,0.9,0.1,1',
        delaunay: true,
        sites: '0.1,0.2,0.5,0.9,-3,1e-7;0,2',
        camera: [1, 2, 3, 0, 0, 0, 40],
      },
    };
    const hash = encodeState(state);
    expect(hash).toContain('curves:1;curve:nurbs,2,0.25,0.1,0.2,1,0.5,0.9,2.5,0.9,0.1,1');
    expect(hash).toContain('delaunay:1;sites:0.1,0.2,0.5,0.9,-3,1e-7%3B0,2');
    expect(await failure('#model=sample:bunny&view=sites:0.1,0.2,0.5')).toMatch(/point set is not valid: .*pairs/);
    expect(await failure('#model=sample:bunny&view=sites:0,0,1,1%3B0,2')).toMatch(/indices of the points/);
    // A point set too long for a link stays out of it.
    const many = Array.from({ length: 1000 }, (_, i) => `${i / 1000},0.123456`).join(',');
    expect(encodeState({ ...state, view: { ...state.view, sites: many } })).not.toContain('sites:');
    // No points at all is not the set the view opens with.
    const none = { ...state, view: { ...state.view, sites: '-' } };
    expect(encodeState(none)).toContain('sites:-');
    expect(await decode(`#${encodeState(none)}`)).toEqual(none);
    expect(await failure('#model=sample:bunny&view=curve:spiral,3,0.5')).toMatch(/curve is not valid: a curve is/);
    expect(await failure('#model=sample:bunny&view=curve:bspline,3,0.5,2,0,1')).toMatch(/unit square/);
    expect(hash).toMatch(
      /^model=sample:noisy-torus&step=mesh\.clean;merge_distance_ratio=0\.001&step=mesh\.fill_holes;fair=false;max_hole_edges=42;refine=true&view=/,
    );
    expect(await decode(`#${hash}`)).toEqual(state);
  });

  it('round-trip the scene models and refuse unknown scene settings', async () => {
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
    expect(await decode(`#${hash}`)).toEqual(state);
    await expect(decode('#model=sample:bunny&scene=sample:bunny;glowing')).rejects.toThrow(/only a file takes/);
    await expect(decode('#model=sample:bunny&scene=sample:bunny;matrix:1,2,3')).rejects.toThrow(/16 numbers/);
    await expect(decode('#model=sample:bunny&scene=sample:teapot')).rejects.toThrow(/unknown sample/);
  });

  it('encode URLs and odd characters so they survive, and read plain addresses', async () => {
    const state: LabState = {
      model: { kind: 'url', url: 'https://example.org/models/a&b;c=d.ply?x=1#frag' },
      steps: [],
      view: { ...DEFAULT_VIEW, camera: [] },
    };
    expect((await decode(encodeState(state)))?.model).toEqual(state.model);
    // One syntax: the plain address, and the older url: form, name the same model.
    const plain = await decode('#model=https://example.org/scan.ply&step=mesh.normalize');
    const older = await decode('#model=url:https%3A%2F%2Fexample.org%2Fscan.ply&step=mesh.normalize');
    expect(plain?.model).toEqual({ kind: 'url', url: 'https://example.org/scan.ply' });
    expect(older).toEqual(plain);
    expect(encodeState(plain!)).toBe('model=https://example.org/scan.ply&step=mesh.normalize');
  });

  it('round-trip a model from a file by its name, content id and size', async () => {
    const state: LabState = {
      model: { kind: 'file', name: 'my scan (2).ply', id: '0123456789abcdef', bytes: 123456 },
      steps: [{ op: 'mesh.normalize', params: params('mesh.normalize', {}) }],
      view: { ...DEFAULT_VIEW, camera: [] },
      scene: [{ model: { kind: 'file', name: 'b.obj', id: 'fedcba9876543210', bytes: 7 }, visible: false }],
    };
    const hash = encodeState(state);
    expect(hash).toMatch(/^model=file:my%20scan%20\(2\)\.ply;id=0123456789abcdef;bytes=123456&/);
    expect(await decode(hash)).toEqual(state);
  });

  it('an empty hash means no state', async () => {
    expect(await decode('')).toBeNull();
    expect(await decode('#')).toBeNull();
  });

  it('reject hostile or broken hashes with a clear message', async () => {
    expect(await failure('#model=sample:teapot')).toMatch(/unknown sample 'teapot'; the samples are bunny/);
    expect(await failure('#model=sample:bunny&step=mesh.explode')).toMatch(
      /step 1 of the link: unknown operation 'mesh.explode'/,
    );
    expect(await failure('#model=sample:bunny&step=mesh.fill_holes;max_hole_edges=0')).toMatch(
      /max_hole_edges' must be between 3 and 2000/,
    );
    expect(await failure('#model=sample:bunny&step=mesh.fill_holes;max_hole_edges=1e999')).toMatch(/whole number/);
    expect(await failure('#model=sample:bunny&step=mesh.clean;merge_distance_ratio=1e999')).toMatch(/must be a number/);
    expect(await failure('#model=sample:bunny&step=mesh.fill_holes;max_hole_edges=3.5')).toMatch(/whole number/);
    expect(await failure('#model=sample:bunny&step=mesh.normals;weighting=%3Cscript%3E')).toMatch(
      /must be one of angle, area/,
    );
    expect(await failure('#model=sample:bunny&step=mesh.normals;evil=1')).toMatch(/unknown parameter 'evil'/);
    expect(await failure('#model=url:javascript:alert(1)')).toMatch(/must start with http/);
    expect(await failure('#model=url:not a url')).toMatch(/must start with http/);
    expect(await failure('#model=ftp://example.org/a.ply')).toMatch(/must start with http/);
    expect(await failure('#model=file:secret.ply')).toMatch(/needs its id and size/);
    expect(await failure('#model=file:a.ply;id=0123456789abcdef;bytes=1;owner=me')).toMatch(
      /unknown setting 'owner=me'/,
    );
    expect(await failure('#step=mesh.normalize')).toMatch(/does not say which model/);
    expect(await failure('#model=sample:bunny&model=sample:torus')).toMatch(/more than one model/);
    expect(await failure('#model=sample:bunny&admin=1')).toMatch(/unknown part 'admin'/);
    expect(await failure('#model=sample:bunny&view=shading:%3Cimg%20src=x%3E')).toMatch(
      /shading must be smooth or flat/,
    );
    expect(await failure('#model=sample:bunny&view=field:%3Cb%3E')).toMatch(/field name is not valid/);
    expect(await failure('#model=sample:bunny&view=camera:1,2,3')).toMatch(/camera must be 7 numbers/);
    expect(await failure('#model=sample:bunny&view=clamp:99')).toMatch(/between 0 and 25/);
    expect(await failure('#model=sample:%E0%A4%A')).toMatch(/not properly encoded/);
    expect(await failure(`#model=sample:bunny${'&step=mesh.normalize'.repeat(65)}`)).toMatch(/more than 64 steps/);
    expect(await failure(`#model=sample:bunny&view=field:${'x'.repeat(20000)}`)).toMatch(/too long/);
    expect(await failure('#model=sample:bunny&step')).toMatch(/part without a value/);
    expect(await failure('#model=sample:bunny&step=mesh.normals;weighting')).toMatch(/parameter without a value/);
  });
});

describe('history', () => {
  const stats = {} as MeshStats;
  let n = 0;
  const entry = (label: string, bytes = 10, kind: HistoryEntry['kind'] = 'step'): HistoryEntry => ({
    id: String(++n),
    kind,
    label,
    detail: '',
    seconds: 0,
    stats,
    state: { model: { kind: 'sample', name: 'bunny' }, steps: [], view: DEFAULT_VIEW },
    snapshot: new Uint8Array(bytes),
  });
  const open = (label: string, bytes = 10) => entry(label, bytes, 'open');

  it('undoes and redoes over at least 20 steps and drops redone steps on a new one', () => {
    const h = new History();
    h.push(open('open'));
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

  it('makes opening a model a step: undo goes back to the model before, "original" follows the segment', () => {
    const h = new History();
    h.push(open('open bunny'));
    h.push(entry('smooth'));
    h.push(open('open torus'));
    h.push(entry('simplify'));
    expect(h.opening()?.label).toBe('open torus');
    expect(h.previous()?.label).toBe('open torus');
    h.undo();
    expect(h.previous()).toBeUndefined(); // an opening has no previous step of its own
    h.undo();
    expect(h.current?.label).toBe('smooth');
    expect(h.opening()?.label).toBe('open bunny');
    expect(h.previous()?.label).toBe('open bunny');
  });

  it('keeps its memory within the limits: older models go first, then the oldest steps', () => {
    const h = new History({ maxEntries: 100, maxBytes: 1000 });
    h.push(open('open', 300));
    for (let i = 0; i < 10; ++i) h.push(entry(`step ${i}`, 300));
    expect(h.bytes).toBeLessThanOrEqual(1000);
    expect(h.all.length).toBe(3);
    expect(h.all[0].label).toBe('open'); // the opened model stays, for "original"
    expect(h.current?.label).toBe('step 9');
    const g = new History({ maxEntries: 21, maxBytes: 1e9 });
    g.push(open('open'));
    for (let i = 0; i < 40; ++i) g.push(entry(`step ${i}`));
    expect(g.all.length).toBe(21);
    // A second model: the first one's whole segment goes before any of the current one's steps.
    const k = new History({ maxEntries: 5, maxBytes: 1e9 });
    k.push(open('first'));
    for (let i = 0; i < 3; ++i) k.push(entry(`a${i}`));
    k.push(open('second'));
    k.push(entry('b0'));
    k.push(entry('b1'));
    expect(k.all.map((e) => e.label)).toEqual(['second', 'b0', 'b1']);
    expect(k.current?.label).toBe('b1');
  });
});
