// `npm test`: builds native and wasm, then runs every test layer: GoogleTest under ctest (in
// Release, then again under ASan + UBSan), short runs of every fuzz target, the TypeScript type
// check, Vitest against the wasm module in Node, and the end-to-end tests in Debian's Chromium.
// Exits non-zero if any layer fails.
import { spawnSync } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { buildNative, buildSanitize, buildWasm, nativeDir, root, sanitizeDir } from './build.mjs';

// Read by the sanitized binaries only: full stacks, symbolized by Debian's llvm-14.
process.env.UBSAN_OPTIONS = 'print_stacktrace=1';
process.env.ASAN_SYMBOLIZER_PATH = '/usr/bin/llvm-symbolizer-14';

const started = Date.now();
buildNative();
await buildWasm();
buildSanitize();

// Under the sanitizers every test runs except these few, which repeat code the others cover on
// inputs large enough to take minutes there (`npm run sanitize` runs them all).
const SANITIZER_SKIPPED_TESTS = [
  'Reconstruction.RbfAndLevelSetRebuildSampledSurfaces',
  'ScanReconstruction.ScansMergedAroundAnObjectGiveItsSurfaceWithinHalfAPercent',
  'ScanReconstruction.OneScanGivesOneComponentWithEachMethod',
  'Remesh.ClosedSurfacesReachTargetValenceAndAngles',
  'Qem.DistanceTrackingLowersTheErrorAndReportsIt',
  'Pipelines.GiveTheSameFiguresEveryRunAndSayWhyTheyStopped',
  // Runs eight kernels three times each to compare thread counts; each kernel's own tests run
  // under the sanitizers, and threads are TSan's (build/tsan).
  'Parallel.KernelsGiveTheSameBitsOnOneTwoAndThreeThreads',
  // Runs nine operations to completion at their small settings after each refusal (80 s there);
  // the refusal itself is arithmetic, and the operations run in RunOperation and AwkwardInputs.
  'MemoryBudget.OperationsThatWouldNotFitAreRefusedWithTheEstimateBeforeTheyStart',
];

// The project's own C++ (third-party code comes from packages and is not in the tree).
function cppSources(dir) {
  return readdirSync(join(root, dir), { withFileTypes: true, recursive: true })
    .filter((e) => e.isFile() && /\.(h|cpp)$/.test(e.name))
    .map((e) => join(e.parentPath ?? e.path, e.name));
}

const node = process.execPath;
const steps = [
  [
    'C++ format (clang-format)',
    'clang-format',
    ['--dry-run', '-Werror', ...['core', 'wasm', 'cli', 'tests', 'bench'].flatMap(cppSources)],
  ],
  [
    'TypeScript format (prettier)',
    node,
    [join(root, 'node_modules/prettier/bin/prettier.cjs'), '--check', '--log-level', 'warn', '.'],
  ],
  ['TypeScript lint (eslint)', node, [join(root, 'node_modules/eslint/bin/eslint.js'), '--max-warnings', '0', '.']],
  ['native tests (ctest)', 'ctest', ['--test-dir', nativeDir, '--output-on-failure', '-j', '2']],
  [
    'native tests under ASan + UBSan (ctest)',
    'ctest',
    ['--test-dir', sanitizeDir, '--output-on-failure', '-j', '2', '-E', `^(${SANITIZER_SKIPPED_TESTS.join('|')})$`],
  ],
  ['fuzz targets, 5 s each', node, [join(root, 'scripts/fuzz.mjs'), '--seconds', '5']],
  ['type check (tsc)', node, [join(root, 'node_modules/typescript/bin/tsc'), '--noEmit', '-p', root]],
  [
    'wasm and API tests (vitest)',
    node,
    [join(root, 'node_modules/vitest/vitest.mjs'), 'run', '--config', 'vitest.config.ts'],
  ],
  [
    'browser tests (vitest + chromium)',
    node,
    [join(root, 'node_modules/vitest/vitest.mjs'), 'run', '--config', 'vitest.e2e.config.ts'],
  ],
];
const failed = [];
for (const [name, command, args] of steps) {
  console.log(`\n[test] ${name}`);
  const t = Date.now();
  const r = spawnSync(command, args, { stdio: 'inherit', cwd: root });
  console.log(`[test] ${name}: ${r.status === 0 ? 'passed' : 'FAILED'} in ${((Date.now() - t) / 1000).toFixed(1)} s`);
  if (r.status !== 0) failed.push(name);
}
const total = ((Date.now() - started) / 1000).toFixed(0);
if (failed.length) {
  console.error(`\n[test] FAILED: ${failed.join(', ')} (${total} s)`);
  process.exit(1);
}
console.log(`\n[test] all passed (${total} s)`);
