// `npm run bench`: the same benchmark program natively and in wasm under Node, side by side in
// one run (the machine is shared and noisy: compare ratios), plus the browser: the time from
// choosing a 1M-triangle binary PLY to its first frame on screen.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { cpus, tmpdir } from 'node:os';
import { join } from 'node:path';
import { delaunatorSquare, meshoptimizerSimplify, quickhull3dBall } from './bench_peers.mjs';
import { buildNative, buildWasm, nativeDir, root, wasmDir } from './build.mjs';

const filter = process.argv[2] ?? '';

function ninja(dir, target) {
  const env = { ...process.env, NODE_PATH: '/usr/share/nodejs' };
  const r = spawnSync('ninja', ['-C', dir, target], { stdio: 'inherit', env });
  if (r.status !== 0) process.exit(1);
}

// Native runs on one thread unless told otherwise: the wasm build has one, and its ratios compare
// like with like; the threads table below measures what a second thread gives.
function runCases(command, args, threads = 1) {
  const env = { ...process.env, POLYLAB_THREADS: String(threads) };
  const r = spawnSync(command, args, { encoding: 'utf8', maxBuffer: 1 << 26, env });
  if (r.status !== 0) {
    console.error(r.stderr);
    process.exit(1);
  }
  return r.stdout
    .split('\n')
    .filter((l) => l.startsWith('{'))
    .map((l) => JSON.parse(l));
}

async function browserLoad(file) {
  const { build, preview } = await import('vite');
  const { chromium } = await import('playwright-core');
  const configFile = join(root, 'vite.config.ts');
  await build({ configFile, logLevel: 'warn' });
  const server = await preview({ configFile, preview: { port: 0, host: '127.0.0.1' }, logLevel: 'warn' });
  const profile = mkdtempSync(join(tmpdir(), 'polylab-bench-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1200, height: 800 },
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--use-angle=swiftshader',
      '--enable-unsafe-swiftshader',
    ],
  });
  const times = [];
  let responsiveness;
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    await page.goto(`http://127.0.0.1:${server.httpServer.address().port}/`);
    // Waits until a load of `name` has completed (its first frame is on screen).
    const loaded = async (name, action) => {
      const before = await page.evaluate(() => window.polylabApp.loads);
      await action();
      await page.waitForFunction(
        ([n, expected]) => window.polylabApp.loads > n && window.polylabApp.current?.name === expected,
        [before, name],
        { timeout: 60_000 },
      );
    };
    await page.waitForFunction(() => window.polylabApp?.loads >= 1);
    // Responsiveness: progress reports while a long operation runs, and how soon a cancel
    // gives the model back (the band has two holes of 900 edges: a long Liepa triangulation).
    const band = [];
    for (let j = 0; j <= 3; ++j)
      for (let i = 0; i < 900; ++i) {
        const t = Math.PI * (0.3 + (0.4 * j) / 3),
          p = (2 * Math.PI * i) / 900;
        band.push(`v ${Math.sin(t) * Math.cos(p)} ${Math.cos(t)} ${Math.sin(t) * Math.sin(p)}`);
      }
    for (let j = 0; j < 3; ++j)
      for (let i = 0; i < 900; ++i) {
        const id = (a, b) => b * 900 + (a % 900) + 1;
        band.push(`f ${id(i, j)} ${id(i + 1, j)} ${id(i + 1, j + 1)} ${id(i, j + 1)}`);
      }
    await loaded('band.obj', () =>
      page
        .locator('[data-testid="file-input"]')
        .setInputFiles({ name: 'band.obj', mimeType: 'text/plain', buffer: Buffer.from(band.join('\n')) }),
    );
    await page.selectOption('[data-testid="op-select"]', 'mesh.fill_holes');
    await page.locator('[data-testid="param-max_hole_edges"]').fill('2000');
    const cancels = [],
      gaps = [];
    for (let i = 0; i < 3; ++i) {
      await page.click('[data-testid="op-run"]');
      await page.waitForTimeout(1500);
      await page.click('[data-testid="cancel"]');
      await page.waitForFunction(() => document.getElementById('progress').hidden);
      const m = await page.evaluate(() => window.polylabApp.metrics);
      cancels.push(m.cancelLatencyMs);
      gaps.push(m.maxProgressGapMs);
    }
    responsiveness = { cancelMs: Math.max(...cancels), progressGapMs: Math.max(...gaps) };
    for (let i = 0; i < 3; ++i) {
      await loaded('cube', () => page.locator('[data-testid="sample-select"]').selectOption('cube'));
      await loaded('torus_1M.ply', () => page.locator('[data-testid="file-input"]').setInputFiles(file));
      const shown = await page.locator('[data-testid="stats-vertices"]').textContent();
      if (shown !== '500,000') throw new Error(`the browser shows ${shown} vertices, expected 500,000`);
      times.push(await page.evaluate(() => window.polylabApp.lastLoadMs));
      if (process.env.VERBOSE) console.log(await page.evaluate(() => window.polylabApp.lastLoadPhases));
    }
  } finally {
    await context.close();
    await server.close();
    rmSync(profile, { recursive: true, force: true });
  }
  times.sort((a, b) => a - b);
  return { loadMs: times[1], ...responsiveness };
}

buildNative();
await buildWasm();
ninja(nativeDir, 'polylab_bench');
ninja(wasmDir, 'polylab_bench');
const native = runCases(join(nativeDir, 'polylab_bench'), [filter]);
const wasm = runCases(process.execPath, ['--no-experimental-fetch', join(wasmDir, 'polylab_bench.cjs'), filter]);

// Cold: the first run in a fresh process, as a user meets it (cases that prepare their inputs).
function cold(command, args, name) {
  const r = runCases(command, [...args, '--cold', name]);
  return r[0]?.cold_ms;
}
const rows = native.map((n) => {
  const w = wasm.find((x) => x.case === n.case);
  const row = {
    case: n.case,
    items: n.items,
    unit: n.unit,
    native_ms: n.ms,
    wasm_ms: w?.ms,
    native_min_ms: n.min_ms,
    wasm_min_ms: w?.min_ms,
    ratio: w ? w.ms / n.ms : undefined,
    figures: { native: n.figures, wasm: w?.figures },
  };
  if (n.cold) {
    row.native_cold_ms = cold(join(nativeDir, 'polylab_bench'), [], n.case);
    row.wasm_cold_ms = cold(process.execPath, ['--no-experimental-fetch', join(wasmDir, 'polylab_bench.cjs')], n.case);
  }
  return row;
});

// Threads: the kernels that run chunks in parallel (core/parallel), natively on 2 threads
// against 1, in the same session.
const THREADED =
  /taubin|laplacian|points\.normals|curvature\.principal|distance|register\.icp|marching_cubes|recon\.rbf|remesh/;
const threaded = rows
  .filter((r) => THREADED.test(r.case) && !r.case.startsWith('growth.'))
  .map((r) => {
    const two = runCases(join(nativeDir, 'polylab_bench'), [r.case], 2).find((x) => x.case === r.case);
    return { case: r.case, one_ms: r.native_ms, two_ms: two?.ms };
  });

let browser;
let peers = [];
const inputs = mkdtempSync(join(tmpdir(), 'polylab-inputs-'));
spawnSync(join(nativeDir, 'polylab_bench'), ['--write', inputs], { stdio: 'inherit' });
if ('io.read_ply_binary_1M'.includes(filter) || filter === '')
  browser = await browserLoad(join(inputs, 'torus_1M.ply'));
if ('simplify.qem'.includes(filter) || filter.startsWith('simplify') || filter === '') {
  // The same input file as polylab_bench's simplify cases, errors measured by the same code.
  peers = await meshoptimizerSimplify(join(inputs, 'bumpy_1.3M.ply'), [0.1, 0.01], join(nativeDir, 'polylab'), inputs);
  peers.push(
    ...(await meshoptimizerSimplify(join(inputs, 'bunny.ply'), [0.1], join(nativeDir, 'polylab'), inputs, 'bunny_')),
  );
}
// The npm peers of the hull and Delaunay cases, on the same points.
const sideBySide = [];
if ('hull.convex_3d_1M_ball'.includes(filter) || filter.startsWith('hull') || filter === '')
  sideBySide.push({
    ours: 'hull.convex_3d_1M_ball',
    what: '3D hull of 1M points in a ball',
    peer: await quickhull3dBall(join(inputs, 'ball_1M.f64')),
    name: 'quickhull3d',
  });
if ('delaunay.2d_1M_uniform'.includes(filter) || filter.startsWith('delaunay') || filter === '')
  sideBySide.push({
    ours: 'delaunay.2d_1M_uniform',
    what: '2D Delaunay of 1M points in a square',
    peer: await delaunatorSquare(join(inputs, 'square_1M.f64')),
    name: 'delaunator',
  });
rmSync(inputs, { recursive: true, force: true });

// The reference figures of the browser benchmark (#bench divides its own times by them): the
// suite's native and wasm-under-Node times from this run, merged into the committed file so that
// a filtered run updates only its cases.
function writeSuiteReference(suiteRows) {
  if (suiteRows.length === 0) return;
  const path = join(root, 'bench', 'suite_reference.json');
  const reference = existsSync(path) ? JSON.parse(readFileSync(path, 'utf8')) : { cases: {} };
  const commit = spawnSync('git', ['rev-parse', '--short', 'HEAD'], { cwd: root, encoding: 'utf8' }).stdout.trim();
  for (const r of suiteRows)
    reference.cases[r.case.slice('suite.'.length)] = {
      native_ms: r.native_ms,
      native_cold_ms: r.native_cold_ms,
      wasm_node_ms: r.wasm_ms,
      wasm_node_cold_ms: r.wasm_cold_ms,
      faces: r.figures.native?.faces,
      vertices: r.figures.native?.vertices,
      date: new Date().toISOString().slice(0, 10),
      commit,
      machine: `${cpus()[0]?.model ?? 'unknown'}, ${cpus().length} cores`,
    };
  const about =
    'Reference figures of the browser benchmark (bench/suite.json), written by npm run bench: warm is the median of the repeats, cold the first run in a fresh process; the app shows its own times over these.';
  writeFileSync(path, JSON.stringify({ about, cases: reference.cases }, null, 2) + '\n');
}

// A case's reported figures, compactly: "flipped 0, angle_distortion_mean 0.0123".
const figureText = (f) =>
  Object.entries(f ?? {})
    .map(([k, v]) => `${k} ${Number.isInteger(v) ? v : Number(v.toPrecision(3))}`)
    .join(', ');
const fmt = (v, d = 1) => (v === undefined ? '–' : v.toFixed(d));
const lines = [
  'Warm: median of the repeats in one process; cold: the first run in a fresh process.',
  '',
  '| case | size | native ms | wasm ms | wasm/native | cold native ms | cold wasm ms | cold wasm/native | wasm Mitems/s | figures (wasm) |',
  '|---|---|---:|---:|---:|---:|---:|---:|---:|---|',
  ...rows
    .filter((r) => !r.case.startsWith('growth.'))
    .map(
      (r) =>
        `| ${r.case} | ${(r.items / 1e6).toFixed(2)}M ${r.unit} | ${fmt(r.native_ms)} | ${fmt(r.wasm_ms)} | ${fmt(r.ratio, 2)} | ${fmt(r.native_cold_ms)} | ${fmt(r.wasm_cold_ms)} | ${fmt(r.wasm_cold_ms && r.native_cold_ms ? r.wasm_cold_ms / r.native_cold_ms : undefined, 2)} | ${fmt(r.wasm_ms ? r.items / r.wasm_ms / 1e3 : undefined, 2)} | ${figureText(r.figures.wasm ?? r.figures.native)} |`,
    ),
];
if (peers.length > 0) {
  const pct = (v) => (v === undefined ? '–' : v.toExponential(2));
  lines.push(
    '',
    'Simplification side by side: the 1.3M-triangle bumpy sphere (1pct, 10pct), the bunny, a 25k-face torus (error: fraction of the bbox diagonal, symmetric):',
    '',
    '| method | faces | warm ms | cold ms | Hausdorff | RMS |',
    '|---|---:|---:|---:|---:|---:|',
  );
  for (const r of rows.filter((x) => x.case.startsWith('simplify.qem'))) {
    for (const [where, ms, coldMs, f] of [
      ['native', r.native_ms, r.native_cold_ms, r.figures.native],
      ['wasm', r.wasm_ms, r.wasm_cold_ms, r.figures.wasm],
    ]) {
      if (f)
        lines.push(
          `| Polylab ${r.case.replace('simplify.', '')} (${where}) | ${f.faces} | ${fmt(ms)} | ${fmt(coldMs)} | ${pct(f.hausdorff_ratio)} | ${pct(f.rms_ratio)} |`,
        );
    }
  }
  for (const p of peers)
    lines.push(
      `| ${p.case} (npm, wasm) | ${p.faces} | ${fmt(p.ms)} | ${fmt(p.cold_ms)} | ${pct(p.hausdorff_ratio)} | ${pct(p.rms_ratio)} |`,
    );
  // Issue 19's aims: Polylab's wasm time at or below meshoptimizer's, RMS at most 0.75 of its,
  // Hausdorff no worse.
  const pairs = [
    ['simplify.qem_10pct_1.3M', '10pct'],
    ['simplify.qem_1pct_1.3M', '1pct'],
    ['simplify.qem_bunny_10pct_quadric', 'bunny_10pct'],
  ];
  lines.push(
    '',
    'Against meshoptimizer (npm, wasm), same run: Polylab wasm over each meshoptimizer method',
    '',
    '| case | meshoptimizer | warm time ratio | cold time ratio | RMS ratio | Hausdorff ratio |',
    '|---|---|---:|---:|---:|---:|',
  );
  for (const [ours, label] of pairs) {
    const r = rows.find((x) => x.case === ours);
    const f = r?.figures.wasm;
    for (const method of ['simplify', 'simplifyWithUpdate']) {
      const p = peers.find((x) => x.case === `meshoptimizer.${method}_${label}`);
      if (!p || !f || !r.wasm_ms) continue;
      lines.push(
        `| ${ours} | ${method} | ${fmt(r.wasm_ms / p.ms, 2)} | ${fmt(r.wasm_cold_ms && p.cold_ms ? r.wasm_cold_ms / p.cold_ms : undefined, 2)} | ${fmt(f.rms_ratio / p.rms_ratio, 2)} | ${fmt(f.hausdorff_ratio / p.hausdorff_ratio, 2)} |`,
      );
    }
  }
}
for (const { ours: name, what, peer, name: peerName } of sideBySide) {
  const ours = rows.find((r) => r.case === name);
  const count = (f) => f?.faces ?? f?.triangles;
  lines.push(
    '',
    `${what}, side by side (warm: median; cold: first call):`,
    '',
    '| | faces | warm ms | cold ms | warm / Polylab wasm |',
    '|---|---:|---:|---:|---:|',
  );
  if (ours) {
    lines.push(
      `| Polylab (native) | ${count(ours.figures.native)} | ${fmt(ours.native_ms)} | ${fmt(ours.native_cold_ms)} | ${fmt(ours.native_ms / ours.wasm_ms, 2)} |`,
    );
    lines.push(
      `| Polylab (wasm) | ${count(ours.figures.wasm)} | ${fmt(ours.wasm_ms)} | ${fmt(ours.wasm_cold_ms)} | 1.00 |`,
    );
  }
  lines.push(
    `| ${peerName} (npm, JS) | ${peer.faces} | ${fmt(peer.ms)} | ${fmt(peer.cold_ms)} | ${ours ? fmt(peer.ms / ours.wasm_ms, 2) : '–'} |`,
  );
}
// Cost growth: each kernel at three sizes; the exponent of time against size, fitted by least
// squares on the logarithms, and between the two largest sizes (where caches stop helping).
const growth = new Map();
for (const r of rows.filter((x) => x.case.startsWith('growth.'))) {
  const kernel = r.case.slice('growth.'.length, r.case.lastIndexOf('/'));
  if (!growth.has(kernel)) growth.set(kernel, []);
  growth.get(kernel).push(r);
}
function growthExponent(points) {
  const xs = points.map((p) => Math.log(p.n)),
    ys = points.map((p) => Math.log(p.ms));
  const mx = xs.reduce((a, b) => a + b, 0) / xs.length,
    my = ys.reduce((a, b) => a + b, 0) / ys.length;
  let sxy = 0,
    sxx = 0;
  for (let i = 0; i < xs.length; ++i) {
    sxy += (xs[i] - mx) * (ys[i] - my);
    sxx += (xs[i] - mx) ** 2;
  }
  return sxy / sxx;
}
if (growth.size > 0) {
  lines.push(
    '',
    "Cost growth: time against size at three sizes (warm medians); the exponent fitted over all three, and between the two largest. Flagged: above the method's own by more than 0.2.",
    '',
    '| kernel | sizes | native ms | wasm ms | exponent native (last) | exponent wasm (last) | method | |',
    '|---|---|---|---|---:|---:|---:|---|',
  );
  for (const [kernel, rs] of growth) {
    const expected = rs[0].figures.native?.expected_exponent ?? 1;
    const of = (key) => rs.map((r) => ({ n: r.items, ms: r[key] })).filter((p) => p.ms > 0);
    const fit = (key) => {
      const p = of(key);
      if (p.length < 2) return undefined;
      return { all: growthExponent(p), last: growthExponent(p.slice(-2)) };
    };
    // The fastest repeat: the first run at a size pays for growing the heap (wasm) or for
    // fresh pages (native), which the fit is not about.
    const native = fit('native_min_ms'),
      wasm = fit('wasm_min_ms');
    const text = (f) => (f ? `${f.all.toFixed(2)} (${f.last.toFixed(2)})` : '–');
    const over = [native, wasm].some((f) => f && f.all > expected + 0.2);
    lines.push(
      `| ${kernel} | ${rs.map((r) => r.case.slice(r.case.lastIndexOf('/') + 1)).join(', ')} ${rs[0].unit} | ${rs.map((r) => fmt(r.native_min_ms, 0)).join(', ')} | ${rs.map((r) => fmt(r.wasm_min_ms, 0)).join(', ')} | ${text(native)} | ${text(wasm)} | ${expected} | ${over ? 'above' : ''} |`,
    );
  }
}
if (threaded.length > 0) {
  lines.push(
    '',
    `Threads, natively (warm medians; this machine has ${cpus().length} cores):`,
    '',
    '| case | 1 thread ms | 2 threads ms | speed-up |',
    '|---|---:|---:|---:|',
    ...threaded.map(
      (t) =>
        `| ${t.case} | ${fmt(t.one_ms)} | ${fmt(t.two_ms)} | ${fmt(t.two_ms ? t.one_ms / t.two_ms : undefined, 2)} |`,
    ),
  );
}
if (browser !== undefined) {
  lines.push(
    '',
    `Browser (Chromium, SwiftShader): 1M-triangle binary PLY from file input to first frame: ${browser.loadMs.toFixed(0)} ms (median of 3).`,
  );
  lines.push(
    `Browser, mesh.fill_holes on two 900-edge holes: longest gap between progress reports ${browser.progressGapMs.toFixed(0)} ms; cancel to model back ${browser.cancelMs.toFixed(0)} ms (worst of 3).`,
  );
}
console.log('\n' + lines.join('\n'));
writeSuiteReference(rows.filter((r) => r.case.startsWith('suite.')));
mkdirSync(join(root, 'bench', 'results'), { recursive: true });
writeFileSync(
  join(root, 'bench', 'results', 'latest.json'),
  JSON.stringify({ date: new Date().toISOString(), rows, peers, sideBySide, threaded, browser }, null, 2),
);
