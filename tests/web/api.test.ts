// The scripting API in Node, and the engine's operations: progress, cancel, atomicity, fields.
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { nodeEngine, Polylab, PolylabError } from '../../web/src/api/node';
import { fieldColors, fieldRange, histogram } from '../../web/src/view/colormap';

afterAll(async () => {
  expect((await nodeEngine()).modelCount).toBe(0); // every test disposed what it loaded
});

// A UV sphere with its top cut off: one hole of n edges.
function cappedSphereObj(n: number, rings: number): string {
  const lines: string[] = [];
  for (let j = 0; j <= rings; ++j) {
    const theta = (Math.PI * 0.5 * j) / rings + Math.PI * 0.25; // a band between two holes
    for (let i = 0; i < n; ++i) {
      const phi = (2 * Math.PI * i) / n;
      lines.push(`v ${Math.sin(theta) * Math.cos(phi)} ${Math.cos(theta)} ${Math.sin(theta) * Math.sin(phi)}`);
    }
  }
  const id = (i: number, j: number) => j * n + (i % n) + 1;
  for (let j = 0; j < rings; ++j)
    for (let i = 0; i < n; ++i) lines.push(`f ${id(i, j)} ${id(i + 1, j)} ${id(i + 1, j + 1)} ${id(i, j + 1)}`);
  return lines.join('\n') + '\n';
}

describe('Polylab API in Node', () => {
  it('loads from an address, plain or in the url: form, and names the model after its file', async () => {
    const { createServer } = await import('node:http');
    const off = 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n';
    const server = createServer((req, res) =>
      req.url === '/models/tetra%20one.off' ? res.end(off) : res.writeHead(404).end(),
    );
    await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
    const base = `http://127.0.0.1:${(server.address() as { port: number }).port}`;
    try {
      for (const source of [`${base}/models/tetra%20one.off`, `url:${base}/models/tetra%20one.off`]) {
        const model = await Polylab.load(source);
        expect(model.name).toBe('tetra one.off');
        expect(model.stats().faces).toBe(4);
        await model.dispose();
      }
      await expect(Polylab.load(`${base}/missing.off`)).rejects.toThrow(/HTTP 404/);
    } finally {
      server.close();
    }
  });

  it('loads samples, runs operations, reports stats, arrays and exports', async () => {
    const model = await Polylab.load('sample:bunny');
    expect(model.name).toBe('bunny');
    expect(model.stats().vertices).toBe(1839);
    const r = await model.run('mesh.normalize');
    expect(r.figures.scale).toBeCloseTo(1 / 9.907325, 6);
    const s = model.stats();
    expect(Math.max(...s.bbox.max.map((m, i) => m - s.bbox.min[i]))).toBeCloseTo(1, 12);
    const arrays = model.toArrays();
    expect(arrays.positions.length).toBe(3 * 1839);
    const ply = await model.export('ply');
    expect(new TextDecoder().decode(ply.subarray(0, 3))).toBe('ply');
    await model.dispose();
    await model.dispose();
    expect(() => model.stats()).toThrow(/disposed/);
    // Node runs the single-threaded build, whatever count is asked for.
    expect(await Polylab.threads()).toBe(1);
    expect(await Polylab.threads(4)).toBe(1);
  });

  it('loads files, bytes and bare sample names, with typed errors', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'polylab-api-'));
    const path = join(dir, 'box.obj');
    writeFileSync(path, 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n');
    const fromPath = await Polylab.load(path);
    expect(fromPath.name).toBe('box.obj');
    expect(fromPath.stats().faces).toBe(1);
    const fromBytes = await Polylab.load(new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'), {
      name: 't.obj',
    });
    expect(fromBytes.stats().faces).toBe(1);
    const torus = await Polylab.load('torus');
    expect(torus.stats().genus).toBe(1);
    for (const m of [fromPath, fromBytes, torus]) await m.dispose();

    await expect(Polylab.load('sample:teapot')).rejects.toThrow(/unknown sample 'teapot'/);
    await expect(Polylab.load(join(dir, 'missing.ply'))).rejects.toMatchObject({ code: 'io' });
    const e = await Polylab.load(new TextEncoder().encode('ply\nformat ascii 1.0\n'), { name: 'x.ply' }).catch(
      (x: unknown) => x,
    );
    expect(e).toBeInstanceOf(PolylabError);
    expect((e as PolylabError).code).toBe('io');
  });

  it('runs atomically: a failed or cancelled run leaves the model as it was', async () => {
    const model = await Polylab.load(new TextEncoder().encode(cappedSphereObj(300, 30)), { name: 'capped.obj' });
    const before = model.stats();
    expect(before.boundary_loops).toBe(2);
    await expect(model.run('mesh.fill_holes', { max_hole_edges: 1 })).rejects.toThrow(/between 3 and 2000/);
    await expect(model.run('mesh.fill_holez')).rejects.toThrow(/did you mean mesh.fill_holes/);
    // Cancel from the progress callback once the operation is under way.
    const fractions: number[] = [];
    const controller = new AbortController();
    const run = model.run(
      'mesh.fill_holes',
      {},
      {
        signal: controller.signal,
        onProgress: (f) => {
          fractions.push(f);
          if (fractions.length === 3) controller.abort();
        },
      },
    );
    await expect(run).rejects.toMatchObject({ code: 'cancelled' });
    expect(fractions.length).toBeGreaterThanOrEqual(3);
    expect(model.stats()).toEqual(before);
    // And without cancelling, progress rises to 1 and the holes close.
    const seen: number[] = [];
    const result = await model.run('mesh.fill_holes', {}, { onProgress: (f) => seen.push(f) });
    expect(seen.at(-1)).toBe(1);
    for (let i = 1; i < seen.length; ++i) expect(seen[i]).toBeGreaterThanOrEqual(seen[i - 1]);
    expect(result.figures.holes_filled).toBe(2);
    expect(model.stats().boundary_loops).toBe(0);
    expect(model.stats().genus).toBe(0);
    expect(result.fields).toEqual([{ name: 'filled', location: 'face' }]);
    const filled = await model.field('filled');
    expect(filled.length).toBe(model.stats().faces);
    expect(filled.filter((v) => v === 1).length).toBe(result.figures.faces_added);
    await model.dispose();
  });

  it('computes curvature fields and direction fields', async () => {
    const sphere = await Polylab.load('sample:sphere');
    const r = await sphere.run('curvature.mean');
    const h = r.figures.mean_curvature as { median: number };
    expect(h.median).toBeCloseTo(1, 3);
    const p = await sphere.run('curvature.principal', { ring: 2 });
    expect(p.fields.map((f) => f.name)).toEqual(['principal_max', 'principal_min', 'shape_index', 'curvedness']);
    expect(sphere.stats().vector_fields).toEqual(['principal_direction_max', 'principal_direction_min']);
    const d = await sphere.vectorField('principal_direction_max');
    expect(d.length).toBe(3 * sphere.stats().vertices);
    await expect(sphere.vectorField('nope')).rejects.toThrow(/no direction field 'nope'/);
    await sphere.dispose();
  });

  it('smooths only a selection set from a script', async () => {
    const m = await Polylab.load('sample:noisy-sphere');
    const before = m.toArrays().positions.slice();
    const n = m.stats().vertices;
    // Select the upper half (y > 0).
    const selection = Array.from({ length: n }, (_, i) => (before[3 * i + 1] > 0 ? 1 : 0));
    await m.setField('upper', selection);
    expect(m.stats().fields).toContainEqual({ name: 'upper', location: 'vertex' });
    const r = await m.run('smooth.taubin', { iterations: 20, selection: 'upper' });
    expect(r.figures.max_displacement_ratio).toBeGreaterThan(0);
    const after = m.toArrays().positions;
    let movedBelow = 0,
      movedAbove = 0;
    for (let i = 0; i < n; ++i) {
      const moved =
        after[3 * i] !== before[3 * i] ||
        after[3 * i + 1] !== before[3 * i + 1] ||
        after[3 * i + 2] !== before[3 * i + 2];
      if (selection[i]) movedAbove += moved ? 1 : 0;
      else movedBelow += moved ? 1 : 0;
    }
    expect(movedBelow).toBe(0);
    expect(movedAbove).toBeGreaterThan(0.9 * selection.filter(Boolean).length);
    await expect(m.setField('bad name', [1], 'vertex')).rejects.toThrow(/without spaces/);
    await expect(m.setField('short', [1, 2], 'vertex')).rejects.toThrow(/one value per vertex/);
    await m.dispose();
  });

  it('simplifies, remeshes and measures against another model from a script', async () => {
    const bunny = await Polylab.load('sample:bunny');
    const small = await Polylab.load('sample:bunny');
    const r = await small.run('simplify.qem', { target_ratio: 0.1 });
    expect(r.figures.faces_after).toBe(366);
    // A Model as the reference, or the same sample by name: the same figures.
    const byModel = await small.run('measure.distance', { reference: bunny });
    const bySample = await small.run('measure.distance', { reference: 'sample:bunny' });
    expect(byModel.figures.hausdorff_ratio).toBe(bySample.figures.hausdorff_ratio);
    expect(byModel.figures.hausdorff_ratio as number).toBeLessThan(0.015);
    expect((await small.field('distance')).length).toBe(small.stats().vertices);
    await expect(small.run('measure.distance', { reference: 'sample:nothing' })).rejects.toThrow(/nothing/);
    expect(small.stats().faces).toBe(366); // a failed run changes nothing

    const remeshed = await bunny.run('remesh.isotropic', { edge_length_ratio: 0.02, feature_angle: 0 });
    expect(remeshed.figures.mean_edge_length as number).toBeGreaterThan(
      0.9 * (remeshed.figures.target_edge_length as number),
    );
    expect(remeshed.figures.mean_edge_length as number).toBeLessThan(
      1.1 * (remeshed.figures.target_edge_length as number),
    );
    const quality = await bunny.run('measure.quality');
    expect(quality.figures.min_angle as number).toBeGreaterThan(20);
    expect((quality.figures.valence_histogram as number[]).length).toBe(13);
    const flips = await bunny.run('optimize.flips', { energy: 'valence' });
    expect(flips.figures.energy_after as number).toBeLessThanOrEqual(flips.figures.energy_before as number);
    for (const m of [bunny, small]) await m.dispose();
  });

  it('flattens a closed surface from a script: per-corner UVs, seams, distortion and OBJ vt', async () => {
    const torus = await Polylab.load('sample:torus');
    const before = torus.toArrays();
    expect(before.uvs.length).toBe(0);
    expect(before.seams.length).toBe(0);
    const r = await torus.run('param.mean_value', { boundary: 'square' });
    expect(r.figures.flipped_triangles).toBe(0);
    expect(r.figures.charts).toBe(1);
    const a = torus.toArrays();
    expect(a.uvs.length).toBe(6 * torus.stats().faces);
    expect(a.uvs.reduce((m, u) => Math.min(m, u), 1)).toBeGreaterThanOrEqual(0);
    expect(a.uvs.reduce((m, u) => Math.max(m, u), 0)).toBeLessThanOrEqual(1);
    expect(a.seams.length).toBe(2 * (r.figures.seam_edges as number));
    expect((await torus.field('angle_distortion')).length).toBe(torus.stats().faces);
    const obj = new TextDecoder().decode(await torus.export('obj'));
    expect(obj).toContain('\nvt ');
    await expect(torus.run('param.arap', { iterations: 0 })).rejects.toThrow(/iterations/);
    expect(torus.toArrays().uvs).toEqual(a.uvs); // a refused run changes nothing
    await torus.dispose();
  });

  it('turns a point cloud into a watertight mesh from a script, and refuses a mesh for point operations', async () => {
    const cloud = await Polylab.load('sample:points-sphere');
    const before = cloud.stats().vertices;
    await expect(cloud.run('points.downsample', { voxel_ratio: 0 })).rejects.toThrow(/voxel_ratio/);
    const r = await cloud.run('recon.rbf', { resolution: 48 });
    expect(r.figures.genus).toBe(0);
    expect(r.figures.boundary_loops).toBe(0);
    expect(cloud.stats().faces).toBeGreaterThan(1000);
    const gyroid = await Polylab.load('sample:sphere');
    const g = await gyroid.run('iso.marching_cubes', { field: 'torus', resolution: 40 });
    expect(g.figures.genus).toBe(1);
    await expect(gyroid.run('points.normals')).rejects.toThrow(/point clouds/);
    expect(before).toBe(20000);
    for (const m of [cloud, gyroid]) await m.dispose();
  });

  it('gives the native core’s hulls, triangulations, refinements, cells, alpha shapes and neighbour distances', async () => {
    // The figures the native CLI prints for the same runs on sample:points-bunny: every
    // decision is an exact predicate, and ties break by index, so the two agree exactly.
    const cases: [string, Record<string, number | string>, Record<string, number | boolean>][] = [
      ['hull.convex', {}, { hull_vertices: 1377, faces: 2750 }],
      ['delaunay.triangulate', {}, { triangles: 39931 }],
      ['delaunay.refine', { min_angle: 25, max_area_ratio: 0.0001 }, { triangles: 109755, new_points: 35620 }],
      ['delaunay.voronoi', {}, { cells: 20000, vertices: 40002 }],
      ['recon.alpha_shape', {}, { faces: 39072, vertices: 19538, tetrahedra: 133856, manifold: true }],
      ['points.knn', {}, { tree_nodes: 4095, tree_depth: 11, nodes_visited_per_query: 28.6122 }],
    ];
    for (const [op, params, figures] of cases) {
      const model = await Polylab.load('sample:points-bunny');
      const r = await model.run(op, params);
      expect(r.figures, op).toMatchObject(figures);
      await model.dispose();
    }
    const r = await Polylab.load('sample:points-bunny');
    const refined = await r.run('delaunay.refine', { min_angle: 25, max_area_ratio: 0.0001 });
    expect(refined.figures.min_angle as number).toBeGreaterThanOrEqual(25);
    await expect(r.run('delaunay.refine', { min_angle: 40 })).rejects.toThrow(/min_angle/);
    expect(r.stats().faces).toBe(109755); // the refused run changed nothing
    await r.dispose();
    // The k-th neighbour distances to the last bit.
    const cloud = await Polylab.load('sample:points-bunny');
    const knn = await cloud.run('points.knn');
    expect((knn.figures.knn_distance as Record<string, number>).mean).toBe(0.16376495959657436);
    expect((knn.figures.density as Record<string, number>).median).toBe(95.99073094684536);
    await cloud.dispose();
  });

  it('lists the operations with their schemas', async () => {
    const ops = await Polylab.operations();
    const fill = ops.find((o) => o.name === 'mesh.fill_holes')!;
    expect(fill.topic).toBe('mesh');
    expect(fill.params[0]).toMatchObject({ name: 'max_hole_edges', type: 'int', default: 500, min: 3, max: 2000 });
    expect(ops.find((o) => o.name === 'mesh.normals')!.params[0].choices).toEqual(['angle', 'area']);
  });
});

describe('colour maps', () => {
  it('clamp to percentiles and map the ends to the ends of the map', () => {
    const values = Float32Array.from({ length: 101 }, (_, i) => i);
    values[100] = 1e6; // an outlier
    const r = fieldRange(values, 2);
    expect(r.min).toBe(0);
    expect(r.max).toBe(1e6);
    expect(r.lo).toBe(2);
    expect(r.hi).toBe(98);
    const colors = fieldColors(values, r, 'grey');
    expect(colors[0]).toBeCloseTo(0.08, 5); // below lo: the first colour
    expect(colors[3 * 100]).toBeCloseTo(0.92, 5); // the outlier: the last colour
    expect(colors[3 * 50]).toBeCloseTo(0.5, 2);
    expect(histogram(values, r.lo, r.hi, 4)).toEqual([26, 24, 24, 27]);
    expect(fieldRange([NaN, 1, 2], 0)).toMatchObject({ min: 1, max: 2 });
  });
});
