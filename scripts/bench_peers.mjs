// The npm peers that issues name, measured in the same run as Polylab on the same input files,
// with their errors measured by the same code as Polylab's (`polylab run measure.distance`).
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { register } from 'node:module';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { performance } from 'node:perf_hooks';

// Reads the binary PLY that `polylab_bench --write` makes (x y z; uchar-int triangles).
export function readTrianglePly(file) {
  const bytes = readFileSync(file);
  const end = bytes.indexOf('end_header\n') + 'end_header\n'.length;
  const header = bytes.subarray(0, end).toString('latin1');
  const vertices = Number(/element vertex (\d+)/.exec(header)[1]);
  const faces = Number(/element face (\d+)/.exec(header)[1]);
  // Coordinates are doubles, or floats where that loses nothing (the writer's choice).
  const type = /property (float|double) x\nproperty \1 y\nproperty \1 z\nelement face/.exec(header)?.[1];
  if (type === undefined) throw new Error(`${file}: not the layout polylab_bench writes`);
  const size = type === 'double' ? 8 : 4;
  const view = new DataView(bytes.buffer, bytes.byteOffset + end);
  const positions = new Float32Array(3 * vertices);
  for (let i = 0; i < 3 * vertices; ++i)
    positions[i] = size === 8 ? view.getFloat64(8 * i, true) : view.getFloat32(4 * i, true);
  const indices = new Uint32Array(3 * faces);
  let at = 3 * size * vertices;
  for (let f = 0; f < faces; ++f, at += 13) {
    if (view.getUint8(at) !== 3) throw new Error(`${file}: face ${f} is not a triangle`);
    for (let k = 0; k < 3; ++k) indices[3 * f + k] = view.getInt32(at + 1 + 4 * k, true);
  }
  return { positions, indices };
}

function writeObj(file, positions, indices) {
  const lines = [];
  for (let i = 0; i < positions.length; i += 3) lines.push(`v ${positions[i]} ${positions[i + 1]} ${positions[i + 2]}`);
  for (let i = 0; i < indices.length; i += 3)
    lines.push(`f ${indices[i] + 1} ${indices[i + 1] + 1} ${indices[i + 2] + 1}`);
  writeFileSync(file, lines.join('\n') + '\n');
}

// Symmetric Hausdorff and RMS distance (fractions of the diagonal) through the native CLI.
export function measureDistance(cli, file, reference, samples = 200000) {
  const r = spawnSync(
    cli,
    ['run', 'measure.distance', file, '--param', `reference=${reference}`, '--param', `samples=${samples}`, '--json'],
    { encoding: 'utf8' },
  );
  if (r.status !== 0) throw new Error(`measure.distance failed: ${r.stderr}`);
  const figures = JSON.parse(r.stdout);
  return { hausdorff_ratio: figures.hausdorff_ratio, rms_ratio: figures.rms_ratio };
}

// One meshoptimizer simplification (npm, WebAssembly) of `mesh` to `ratio` of its triangles:
// `simplify` keeps vertices where they are (what three.js's SimplifyModifier runs),
// `simplifyWithUpdate` also moves them to better places. The time is from arrays in memory to
// arrays out, as polylab_bench times Polylab's.
async function meshoptimizerOnce(mesh, ratio, method) {
  const { MeshoptSimplifier } = await import('meshoptimizer');
  await MeshoptSimplifier.ready;
  const target = 3 * Math.floor((ratio * mesh.indices.length) / 3);
  const indices = mesh.indices.slice();
  const positions = mesh.positions.slice();
  const t0 = performance.now();
  let simplified;
  if (method === 'simplify') {
    simplified = MeshoptSimplifier.simplify(indices, positions, 3, target, 1.0)[0];
  } else {
    const [count] = MeshoptSimplifier.simplifyWithUpdate(
      indices,
      positions,
      3,
      new Float32Array(0),
      0,
      [],
      null,
      target,
      1.0,
    );
    simplified = indices.subarray(0, count);
  }
  return { ms: performance.now() - t0, indices: simplified, positions };
}

// meshoptimizer's simplifier on the benchmark mesh to each ratio, by each method. Warm is the
// median of three calls after a first one in this process; cold is the first call in a fresh
// Node process (this file run with --meshopt-cold), as polylab_bench --cold measures Polylab.
export async function meshoptimizerSimplify(input, ratios, cli, scratch, label = '') {
  const mesh = readTrianglePly(input);
  const rows = [];
  for (const ratio of ratios) {
    for (const method of ['simplify', 'simplifyWithUpdate']) {
      const child = spawnSync(
        process.execPath,
        [fileURLToPath(import.meta.url), '--meshopt-cold', input, String(ratio), method],
        {
          encoding: 'utf8',
        },
      );
      if (child.status !== 0) throw new Error(`meshoptimizer cold run failed: ${child.stderr}`);
      const cold = JSON.parse(child.stdout);
      const times = [];
      let result;
      for (let repeat = 0; repeat < 4; ++repeat) {
        result = await meshoptimizerOnce(mesh, ratio, method);
        if (repeat > 0) times.push(result.ms);
      }
      times.sort((a, b) => a - b);
      const out = join(scratch, `meshopt_${label}${method}_${ratio}.obj`);
      writeObj(out, result.positions, result.indices);
      rows.push({
        case: `meshoptimizer.${method}_${label}${ratio * 100}pct`,
        ms: times[1],
        cold_ms: cold.ms,
        faces: result.indices.length / 3,
        ...measureDistance(cli, out, input),
      });
    }
  }
  return rows;
}

if (process.argv[1] === fileURLToPath(import.meta.url) && process.argv[2] === '--meshopt-cold') {
  const [input, ratio, method] = process.argv.slice(3);
  const { ms } = await meshoptimizerOnce(readTrianglePly(input), Number(ratio), method);
  console.log(JSON.stringify({ ms }));
}

// quickhull3d (npm, JavaScript) on the million points in a ball that polylab_bench's hull case
// uses (raw doubles): warm is the median of 3 calls, cold the first call in this process.
export async function quickhull3dBall(file) {
  register('./extensionless_hook.mjs', import.meta.url);
  const { default: qh } = await import('quickhull3d');
  const bytes = readFileSync(file);
  const xyz = new Float64Array(bytes.buffer, bytes.byteOffset, bytes.length / 8);
  const points = [];
  for (let i = 0; i < xyz.length; i += 3) points.push([xyz[i], xyz[i + 1], xyz[i + 2]]);
  const times = [];
  let faces = [];
  for (let repeat = 0; repeat < 4; ++repeat) {
    const t0 = performance.now();
    faces = qh(points);
    times.push(performance.now() - t0);
  }
  const warm = times.slice(1).sort((a, b) => a - b);
  return { case: 'quickhull3d_1M_ball', ms: warm[1], cold_ms: times[0], faces: faces.length };
}

// delaunator (npm, JavaScript) on the million points in a square of polylab_bench's Delaunay
// case: warm is the median of 3 calls, cold the first call in this process.
export async function delaunatorSquare(file) {
  const { default: Delaunator } = await import('delaunator');
  const bytes = readFileSync(file);
  const xy = new Float64Array(bytes.buffer, bytes.byteOffset, bytes.length / 8).slice();
  const times = [];
  let triangles = 0;
  for (let repeat = 0; repeat < 4; ++repeat) {
    const t0 = performance.now();
    triangles = new Delaunator(xy).triangles.length / 3;
    times.push(performance.now() - t0);
  }
  const warm = times.slice(1).sort((a, b) => a - b);
  return { case: 'delaunator_1M_uniform', ms: warm[1], cold_ms: times[0], faces: triangles };
}
