// The wasm module in Node through its JavaScript wrapper: the same facts the native tests
// check, typed errors, and no leaked C++ objects.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { checkBoundary } from '../../web/src/engine/boundary_check';
import { loadCore, type Core, type CoreMesh } from '../../web/src/engine/core';
import { LocalEngine } from '../../web/src/engine/engine';
import { FILE_FORMATS, PolylabError } from '../../web/src/engine/types';

let core: Core;
let baseline = 0;
const text = (s: string) => new TextEncoder().encode(s);

beforeAll(async () => {
  core = await loadCore({
    wasmBinary: readFileSync(new URL('../../web/src/engine/generated/polylab.wasm', import.meta.url)),
  });
  baseline = core.liveObjects();
});

afterAll(() => {
  expect(core.liveObjects()).toBe(baseline); // every test deleted what it created
});

function using<T>(mesh: CoreMesh, f: (m: CoreMesh) => T): T {
  try {
    return f(mesh);
  } finally {
    mesh.delete();
  }
}

function thrown(f: () => unknown): PolylabError {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(PolylabError);
    return e as PolylabError;
  }
  throw new Error('expected an error');
}

describe('samples', () => {
  it('lists every sample with mesh and point-cloud kinds', () => {
    const names = core.samples().map((s) => s.name);
    expect(names).toEqual(expect.arrayContaining(['bunny', 'sphere', 'torus', 'cube', 'noisy-sphere', 'points-bunny']));
  });

  it('builds the same bunny as the native core', () => {
    using(core.meshFromSample('bunny'), (m) => {
      const s = m.stats();
      expect([s.vertices, s.edges, s.faces]).toEqual([1839, 5511, 3674]);
      expect(s.genus).toBe(0);
      expect(s.euler_characteristic).toBe(2);
      expect(s.boundary_loops).toBe(0);
      expect(s.manifold).toBe(true);
      expect(s.bbox.min[0]).toBeCloseTo(-4.958475, 5);
    });
  });

  it('has the topology of the shapes it names', () => {
    using(core.meshFromSample('torus'), (m) => expect(m.stats().genus).toBe(1));
    using(core.meshFromSample('sphere'), (m) => {
      const s = m.stats();
      expect(s.genus).toBe(0);
      // An inscribed icosphere with 20k faces: area within 0.2% of 4 pi.
      expect(Math.abs(s.area - 4 * Math.PI) / (4 * Math.PI)).toBeLessThan(2e-3);
    });
    using(core.meshFromSample('points-torus'), (m) => {
      const s = m.stats();
      expect(s.point_cloud).toBe(true);
      expect(s.faces).toBe(0);
      expect(s.vertices).toBe(20000);
    });
  });
});

describe('arrays for Three.js', () => {
  it('have consistent lengths and in-range indices', () => {
    using(core.meshFromSample('cube'), (m) => {
      const s = m.stats();
      const a = m.arrays();
      expect(a.positions).toBeInstanceOf(Float32Array);
      expect(a.positions.length).toBe(3 * s.vertices);
      expect(a.normals.length).toBe(3 * s.vertices);
      expect(a.triangles.length).toBe(3 * s.faces);
      expect(a.edges.length).toBe(2 * s.edges);
      expect(Math.max(...a.triangles)).toBeLessThan(s.vertices);
      for (let i = 0; i < a.normals.length; i += 3) {
        expect(Math.hypot(a.normals[i], a.normals[i + 1], a.normals[i + 2])).toBeCloseTo(1, 5);
      }
    });
  });

  it('triangulate polygons for display but keep polygon edges for the wireframe', () => {
    const obj = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 2 5 6 3\n';
    using(core.meshFromBytes(text(obj), 'quads.obj'), (m) => {
      const s = m.stats();
      expect(s.faces).toBe(2);
      expect(s.triangle_mesh).toBe(false);
      const a = m.arrays();
      expect(a.triangles.length).toBe(3 * 4);
      expect(a.edges.length).toBe(2 * 7);
    });
  });
});

describe('construction from arrays', () => {
  it('builds a tetrahedron and reports non-manifold repairs', () => {
    const p = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1];
    using(core.meshFromArrays(p, [0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2]), (m) => {
      const s = m.stats();
      expect([s.vertices, s.edges, s.faces, s.genus]).toEqual([4, 6, 4, 0]);
      expect(s.volume).toBeCloseTo(1 / 6, 12);
    });
    // A bowtie: two triangles sharing only vertex 0.
    using(core.meshFromArrays([0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0], [0, 1, 2, 0, 3, 4]), (m) => {
      const s = m.stats();
      expect(s.manifold).toBe(false);
      expect(s.repairs.non_manifold_vertices).toBe(1);
      expect(s.components).toBe(2);
    });
  });

  it('rejects bad arrays before and inside wasm with clear messages', () => {
    expect(thrown(() => core.meshFromArrays([0, 0], [])).message).toMatch(/3 numbers per vertex/);
    const e = thrown(() => core.meshFromArrays([0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 1, 7]));
    expect(e.code).toBe('input');
    expect(e.message).toBe('face 0 uses vertex 7 but there are only 3 vertices');
  });
});

describe('files', () => {
  it('round-trips every format', () => {
    using(core.meshFromSample('bunny'), (bunny) => {
      for (const format of FILE_FORMATS) {
        const bytes = bunny.export(format);
        expect(bytes.length).toBeGreaterThan(100);
        using(core.meshFromBytes(bytes, `bunny.${format}`), (back) => {
          const s = back.stats();
          expect(s.vertices).toBe(1839);
          if (format !== 'xyz') expect(s.faces).toBe(3674);
        });
      }
    });
  });

  it('turns broken files into typed errors that name the problem', () => {
    const bad = [
      ['v 0 0 0\nv 1 0\n', 'x.obj', /OBJ line 2: expected a z coordinate/],
      [
        'ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\n',
        'x.ply',
        /before the first of the 99,999,999,999 vertices it declares/,
      ],
      ['{"asset":', 'x.gltf', /glTF/],
      ['1 2 3\n1 2\n', 'x.xyz', /XYZ line 2/],
    ] as const;
    for (const [content, name, message] of bad) {
      const e = thrown(() => core.meshFromBytes(text(content), name));
      expect(e.code).toBe('io');
      expect(e.message).toMatch(message);
    }
    expect(thrown(() => core.meshFromBytes(new Uint8Array(), 'empty.ply')).message).toMatch(/empty/);
    expect(thrown(() => core.meshFromBytes(text('hello'), 'x.docx')).message).toMatch(/unknown file type/);
  });

  it('loads what a file cut off holds, and its statistics say where it ends', () => {
    using(core.meshFromBytes(text('OFF\n3 1 0\n0 0 0\n1 0 0\n'), 'x.off'), (m) => {
      const s = m.stats();
      expect(s.vertices).toBe(2);
      expect(s.point_cloud).toBe(true);
      expect(s.warnings).toEqual([
        'OFF: the file ends inside its vertex block (line 4); loaded 2 of its 3 vertices as a point cloud',
      ]);
    });
  });

  it('refuses to export a point cloud as STL', () => {
    using(core.meshFromSample('points-cube'), (m) => {
      expect(thrown(() => m.export('stl')).message).toMatch(/STL holds triangles only/);
      expect(new TextDecoder().decode(m.export('xyz')).split('\n').length).toBe(20001);
    });
  });
});

describe('objects', () => {
  it('clone is independent and delete is idempotent', () => {
    const a = core.meshFromSample('cube');
    const b = a.clone();
    a.delete();
    a.delete();
    expect(a.deleted).toBe(true);
    expect(thrown(() => a.stats()).message).toMatch(/already deleted/);
    expect(b.stats().vertices).toBe(2402);
    b.delete();
  });

  it('LocalEngine frees released models', async () => {
    const engine = new LocalEngine(core);
    const before = core.liveObjects();
    const one = await engine.loadSample('sphere');
    const two = await engine.loadBytes(text('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'), 't.obj');
    expect(core.liveObjects()).toBe(before + 2);
    expect(two.stats.faces).toBe(1);
    await expect(engine.loadBytes(text('garbage'), 'x.ply')).rejects.toThrow(/PLY/);
    expect(core.liveObjects()).toBe(before + 2);
    await engine.release(one.model);
    await engine.release(one.model);
    expect(engine.modelCount).toBe(1);
    engine.dispose();
    expect(core.liveObjects()).toBe(before);
  });
});

describe('the typed boundary', () => {
  it('checks what the core sends against the schema the core emits', () => {
    // Every sample's statistics and the whole catalogue pass the generated checks...
    for (const s of core.samples())
      using(core.meshFromSample(s.name), (m) => expect(m.stats().vertices).toBeGreaterThan(0));
    const ops = core.operations();
    expect(ops.every((op) => op.reference.length > 0 && ['measures', 'reshapes', 'rebuilds'].includes(op.effect))).toBe(
      true,
    );
    // ...and data that differs from the schema by one key is refused, naming the key.
    const stats = using(core.meshFromSample('cube'), (m) => JSON.parse(m.live.statsJson()) as Record<string, unknown>);
    expect(checkBoundary('MeshStats', stats).faces).toBe(stats.faces);
    const renamed = { ...stats, boundaryLoops: stats.boundary_loops };
    expect(() => checkBoundary('MeshStats', renamed)).toThrow(/'boundaryLoops' is not in the schema/);
    const { genus: _genus, ...missing } = stats;
    expect(() => checkBoundary('MeshStats', missing)).toThrow(/missing 'genus'/);
    expect(() => checkBoundary('OperationInfo', { ...ops[0], effect: 'moves' })).toThrow(/'moves' is not one of/);
  });

  it('parses parameters with the core, as text (forms, links) or as JSON values (scripts)', () => {
    const fromText = core.parseParams('smooth.taubin', { iterations: '12', fix_boundary: 'true' }, true);
    expect(fromText).toMatchObject({ iterations: 12, fix_boundary: true, lambda: 0.5, selection: '' });
    expect(core.parseParams('smooth.taubin', { iterations: 12 }, false).iterations).toBe(12);
    const message = (f: () => unknown) => {
      try {
        f();
      } catch (e) {
        return (e as PolylabError).message;
      }
      return '';
    };
    // The same words as the CLI (core/ops/params.cpp), in every way a value can be wrong.
    expect(message(() => core.parseParams('smooth.taubin', { iterations: '2.5' }, true))).toBe(
      "smooth.taubin: parameter 'iterations' must be a whole number (got '2.5')",
    );
    expect(message(() => core.parseParams('smooth.taubin', { iterations: '5000' }, true))).toBe(
      "smooth.taubin: parameter 'iterations' must be between 1 and 1000 (got 5000)",
    );
    expect(message(() => core.parseParams('smooth.taubin', { iterations: '12' }, false))).toBe(
      'smooth.taubin: parameter \'iterations\' must be a whole number (got "12")',
    );
    expect(message(() => core.parseParams('smooth.taubin', { lamda: '0.5' }, true))).toMatch(
      /unknown parameter 'lamda'; its parameters are iterations, lambda/,
    );
    expect(message(() => core.parseParams('smooth.taubn', {}, true))).toMatch(
      /unknown operation 'smooth.taubn'; did you mean smooth.taubin/,
    );
  });
});

describe('the 2D Delaunay view', () => {
  // The square with a point inside, as the native PlanarDrawing test has it.
  const square: [number, number][] = [
    [0, 0],
    [1, 0],
    [1, 1],
    [0, 1],
    [0.5, 0.4],
  ];
  const draw = (step: number, segments: [number, number][] = []) =>
    core.planar({ points: square, segments, step, box: [0, 0, 1, 1], circles: true });

  it('draws the triangulation, hull, cells and each step of the insertion as the native core does', () => {
    const finished = draw(-1, [[0, 2]]);
    expect(finished.triangles).toHaveLength(4);
    expect(finished.hull).toEqual([0, 1, 2, 3]);
    expect(finished.constraints).toEqual([[0, 2]]);
    expect(finished.cells).toHaveLength(5);
    expect(finished.circles).toHaveLength(4);
    expect(finished.step).toBe(finished.steps);
    expect(finished.event).toBeUndefined();
    expect(draw(0).event).toEqual({ kind: 'insert', point: 3, triangle: [0, 2, -1], edge: [0, 0] });
    const inner = draw(1);
    expect(inner.event?.kind).toBe('insert');
    expect(inner.circle?.radius).toBeCloseTo(Math.SQRT1_2, 15);
    const flip = draw(2);
    expect(flip.event).toMatchObject({ kind: 'flip', point: 3 });
    expect(flip.cells).toHaveLength(0);
  });

  it('says what it cannot draw, and refuses a malformed request', () => {
    expect(
      draw(-1, [
        [0, 2],
        [1, 3],
      ]).note,
    ).toMatch(/cross/);
    expect(core.planar({ points: [[0, 0]], segments: [], step: -1, box: [0, 0, 1, 1], circles: false }).note).toMatch(
      /needs 3/,
    );
    expect(
      thrown(() => core.planar({ points: [[0, NaN]], segments: [], step: -1, box: [0, 0, 1, 1], circles: false }))
        .message,
    ).toMatch(/not a number|planar request/);
  });
});

describe('picking', () => {
  it('finds the first triangle on a ray through the BVH, as brute force does', () => {
    using(core.meshFromSample('bunny'), (m) => {
      const { positions: p, triangles } = m.arrays();
      const sub = (a: number, b: number) => [
        p[3 * a] - p[3 * b],
        p[3 * a + 1] - p[3 * b + 1],
        p[3 * a + 2] - p[3 * b + 2],
      ];
      const cross = (u: number[], v: number[]) => [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
      ];
      const dot = (u: number[], v: number[]) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
      // Moller-Trumbore over every triangle (positions are single precision here: loose t).
      const brute = (o: number[], d: number[]) => {
        let best = Infinity;
        for (let t = 0; t < triangles.length; t += 3) {
          const [a, b, c] = [triangles[t], triangles[t + 1], triangles[t + 2]];
          const e1 = sub(b, a),
            e2 = sub(c, a),
            h = cross(d, e2),
            det = dot(e1, h);
          if (Math.abs(det) < 1e-300) continue;
          const s = [o[0] - p[3 * a], o[1] - p[3 * a + 1], o[2] - p[3 * a + 2]];
          const u = dot(s, h) / det;
          if (u < 0 || u > 1) continue;
          const q = cross(s, e1);
          const v = dot(d, q) / det;
          if (v < 0 || u + v > 1) continue;
          const hit = dot(e2, q) / det;
          if (hit > 0) best = Math.min(best, hit);
        }
        return best;
      };
      const box = m.stats().bbox;
      const centre = [0, 1, 2].map((k) => (box.min[k] + box.max[k]) / 2);
      let hits = 0;
      for (let ray = 0; ray < 40; ++ray) {
        const a = (2 * Math.PI * ray) / 40;
        const origin = [
          centre[0] + 3 * box.diagonal * Math.cos(a),
          centre[1] + 0.05 * ray - 1,
          centre[2] + 3 * box.diagonal * Math.sin(a),
        ];
        const target = [centre[0] + 0.01 * ray, centre[1], centre[2]];
        const length = Math.hypot(...target.map((x, k) => x - origin[k]));
        const direction = target.map((x, k) => (x - origin[k]) / length);
        const hit = m.pick(origin, direction);
        const expected = brute(origin, direction);
        if (!Number.isFinite(expected)) {
          expect(hit).toBeNull();
          continue;
        }
        ++hits;
        expect(hit!.distance).toBeCloseTo(expected, 4);
        expect(hit!.face).toBeGreaterThanOrEqual(0);
      }
      expect(hits).toBeGreaterThan(20);
      // A ray that misses, and a ray that is not one.
      expect(m.pick([centre[0], centre[1] + 10 * box.diagonal, centre[2]], [0, 1, 0])).toBeNull();
      expect(() => m.pick([0, 0], [0, 0, 1])).toThrow(/a ray is/);
    });
    using(core.meshFromSample('points-bunny'), (m) => expect(m.pick([0, 0, 10], [0, 0, -1])).toBeNull());
  });
});

describe('traces', () => {
  it('replay simplify.qem to its result at any face count, with the native core’s decisions', async () => {
    const engine = new LocalEngine(core);
    const plain = await engine.loadSample('bunny');
    const untraced = await engine.run(plain.model, 'simplify.qem', {});
    expect(untraced.trace).toBeUndefined();
    const { model } = await engine.loadSample('bunny');
    const r = await engine.run(model, 'simplify.qem', { trace: true });
    const trace = r.trace!;
    // What the native CLI prints for the same run (polylab run simplify.qem sample:bunny
    // --param trace=true --json): 1654 collapses, every other one kept.
    expect(trace.offered).toBe(1654);
    expect(trace.steps.length).toBe(827);
    expect(trace.steps[1]).toMatchObject({ index: 2, note: 'collapse vertex 1085 into 1718: 3668 faces left' });
    expect(trace.replays_any_step).toBe(true);
    // The last decision replayed is the result, to the bit; any count in between has its faces.
    const last = await engine.traceFrame(model, trace.offered - 1);
    expect(last.stats!.faces).toBe(untraced.stats.faces);
    expect(last.arrays!.positions).toEqual(untraced.arrays.positions);
    expect(last.arrays!.triangles).toEqual(untraced.arrays.triangles);
    const middle = await engine.traceFrame(model, 1000);
    expect(middle.stats!.faces).toBe(3674 - 2 * 1001);
    // The collapsed edge drawn, marked, and where its vertex went.
    expect(middle.overlay.segments.length).toBe(14);
    expect(middle.overlay.segments[6]).toBe(2);
    engine.dispose();
  });
});
