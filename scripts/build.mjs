// Builds the native targets (library, CLI, tests, benchmarks) and/or the wasm module, each in
// its own folder under build/. Incremental: configuring happens once, ninja does the rest.
// Usage: node scripts/build.mjs [native] [wasm] [sanitize]   (native and wasm when none is given)
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { writeBoundaryTypes } from './generate_types.mjs';

export const root = join(dirname(fileURLToPath(import.meta.url)), '..');
export const nativeDir = join(root, 'build', 'native');
export const wasmDir = join(root, 'build', 'wasm');
export const wasmThreadsDir = join(root, 'build', 'wasm-threads');
// clang with AddressSanitizer + UndefinedBehaviorSanitizer: the native tests and the fuzz targets.
export const sanitizeDir = join(root, 'build', 'sanitize');
// Unity builds (CMake's UNITY_BUILD, batches of files compiled as one) for the native, sanitized
// and threaded builds: the core's files share Eigen's templates, parsed and instantiated once per
// batch instead of once per file. The plain wasm build compiles each file alone, so a file that
// leans on another's includes or names still fails somewhere.
const unity = '-DCMAKE_UNITY_BUILD=ON';

function run(command, args, env = process.env) {
  console.log(`[build] ${command} ${args.join(' ')}`);
  const r = spawnSync(command, args, { stdio: 'inherit', cwd: root, env });
  if (r.status !== 0) {
    console.error(`[build] '${command}' failed`);
    process.exit(r.status ?? 1);
  }
}

export function buildNative() {
  if (!existsSync(join(nativeDir, 'build.ninja'))) {
    run('cmake', ['-S', root, '-B', nativeDir, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release', unity]);
  }
  run('ninja', ['-C', nativeDir]);
}

export function buildSanitize(targets = []) {
  if (!existsSync(join(sanitizeDir, 'build.ninja'))) {
    run('cmake', [
      '-S',
      root,
      '-B',
      sanitizeDir,
      '-G',
      'Ninja',
      '-DCMAKE_BUILD_TYPE=Release',
      '-DCMAKE_CXX_COMPILER=clang++-14',
      '-DPOLYLAB_SANITIZE=ON',
      unity,
    ]);
  }
  run('ninja', ['-C', sanitizeDir, ...targets]);
}

function buildWasmIn(dir, options) {
  // Emscripten 3.1.6 on Debian needs acorn from Debian's node modules (TOOLCHAIN.md).
  const env = { ...process.env, NODE_PATH: '/usr/share/nodejs', EM_FROZEN_CACHE: '1' };
  if (!existsSync(join(dir, 'build.ninja'))) {
    run(
      'emcmake',
      [
        'cmake',
        '-S',
        root,
        '-B',
        dir,
        '-G',
        'Ninja',
        '-DCMAKE_BUILD_TYPE=Release',
        '-DCMAKE_CROSSCOMPILING_EMULATOR=/usr/bin/node',
        ...options,
      ],
      env,
    );
  }
  run('ninja', ['-C', dir], env);
}

/** Both web builds: without threads (any page, Node, Vitest) and with pthreads (pages that are
 * cross-origin isolated), then the boundary types generated from the first. */
export async function buildWasm() {
  buildWasmIn(wasmDir, []);
  buildWasmIn(wasmThreadsDir, ['-DPOLYLAB_WASM_THREADS=ON', unity]);
  await writeBoundaryTypes(join(root, 'web', 'src', 'engine', 'generated'));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const targets = process.argv.slice(2);
  if (targets.length === 0 || targets.includes('native')) buildNative();
  if (targets.length === 0 || targets.includes('wasm')) await buildWasm();
  if (targets.includes('sanitize')) buildSanitize();
}
