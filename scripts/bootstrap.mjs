// Installs what is missing, and nothing else: Debian packages through apt-get (directly as
// root, through sudo otherwise) and npm packages from package-lock.json. Uses only Node's
// standard library, so it runs before `npm install`.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const DEBIAN_PACKAGES = [
  'cmake',
  'ninja-build',
  'g++',
  'libgtest-dev',
  'libeigen3-dev',
  'libnanoflann-dev',
  'libtinygltf-dev',
  'nlohmann-json3-dev',
  'libstb-dev',
  'emscripten',
  'chromium',
  'clang-format',
  // The sanitizer build and the fuzz targets: clang with its runtimes (ASan, UBSan, libFuzzer).
  'clang-14',
  'libclang-rt-14-dev',
  'llvm-14',
  'libcurl4-openssl-dev',
];

function log(message) {
  console.log(`[bootstrap] ${message}`);
}

function installed(pkg) {
  const r = spawnSync('dpkg-query', ['-W', '-f=${Status}', pkg], { encoding: 'utf8' });
  return r.status === 0 && r.stdout.includes('install ok installed');
}

function run(command, args, options = {}) {
  log(`${command} ${args.join(' ')}`);
  const r = spawnSync(command, args, { stdio: 'inherit', cwd: root, ...options });
  if (r.status !== 0) {
    throw new Error(`'${command} ${args.join(' ')}' failed with status ${r.status ?? r.signal}`);
  }
}

function ensureDebianPackages() {
  if (!existsSync('/usr/bin/dpkg-query')) {
    log('not a Debian system: make sure these are installed: ' + DEBIAN_PACKAGES.join(' '));
    return;
  }
  const missing = DEBIAN_PACKAGES.filter((p) => !installed(p));
  if (missing.length === 0) return;
  log(`missing Debian packages: ${missing.join(' ')}`);
  const env = { ...process.env, DEBIAN_FRONTEND: 'noninteractive' };
  const isRoot = typeof process.getuid === 'function' && process.getuid() === 0;
  const prefix = isRoot ? [] : ['sudo', '-n'];
  if (!isRoot && spawnSync('sudo', ['-n', 'true']).status !== 0) {
    console.error(
      `[bootstrap] cannot install packages without root. Please run:\n` +
        `  sudo apt-get update && sudo apt-get install -y ${missing.join(' ')}`,
    );
    process.exit(1);
  }
  const [cmd, ...rest] = [...prefix, 'apt-get'];
  run(cmd, [...rest, 'update', '-qq'], { env });
  run(cmd, [...rest, 'install', '-y', '-qq', ...missing], { env });
}

// npm packages: install when node_modules is missing or older than the lock file.
function ensureNpmPackages() {
  const lock = join(root, 'package-lock.json');
  const marker = join(root, 'node_modules', '.package-lock.json');
  if (existsSync(marker) && statSync(marker).mtimeMs >= statSync(lock).mtimeMs) {
    const wanted = JSON.parse(readFileSync(lock, 'utf8')).packages ?? {};
    const missing = Object.keys(wanted).filter((p) => p && !wanted[p].optional && !existsSync(join(root, p)));
    if (missing.length === 0) return;
  }
  run('npm', ['ci', '--no-audit', '--no-fund']);
}

try {
  ensureDebianPackages();
  ensureNpmPackages();
  execFileSync('node', ['--version']);
} catch (error) {
  console.error(`[bootstrap] ${error.message}`);
  process.exit(1);
}
