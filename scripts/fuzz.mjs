// `npm run fuzz`: runs every libFuzzer target of tests/fuzz (one per reader, one for the CLI's
// parameters, one for snapshots) for a given time, from its seed corpus and dictionary, in the
// ASan + UBSan build.
// Usage: node scripts/fuzz.mjs [--seconds N | --runs N] [--timeout S] [TARGET...]
//        (TARGET: obj, ply_binary, ...; --timeout raises the 1 s limit for a long run on a busy
//        machine, where the limit measures wall time; each run prints its slowest input's time).
// Limits, as the hardening issue sets them: no input may take over 1 s (-timeout), allocate over
// 1 GB at once (-malloc_limit_mb) or hold 2 GB in all (-rss_limit_mb). A finding is saved under
// build/sanitize/fuzz/artifacts/ and printed with the command that replays it; the exit status is 1.
import { spawn, spawnSync } from 'node:child_process';
import { mkdirSync, readdirSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { buildSanitize, root, sanitizeDir } from './build.mjs';

export const FUZZ_TARGETS = [
  'obj',
  'off',
  'ply_ascii',
  'ply_binary',
  'stl',
  'gltf',
  'glb',
  'xyz',
  'run_args',
  'snapshot',
];
const seeds = join(root, 'tests', 'fuzz', 'corpus');
const work = join(sanitizeDir, 'fuzz');

// The CLI target's dictionary is the catalogue itself, so it never goes stale.
function writeRunArgsDictionary(path) {
  const r = spawnSync(join(sanitizeDir, 'polylab'), ['ops', '--json'], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`polylab ops --json failed: ${r.stderr}`);
  const ops = JSON.parse(r.stdout);
  const words = new Set(['--param', '-p', '--then', '--json', '--quiet', '--ascii', 'sample:bunny']);
  for (const w of ['true', 'false', 'original', 'previous', '1e308', '-0', 'nan', 'inf', '0x10', '.ply', '.glb'])
    words.add(w);
  for (const op of ops) {
    words.add(op.name);
    for (const p of op.params) {
      words.add(`${p.name}=`);
      for (const c of p.choices ?? []) words.add(c);
    }
  }
  const quoted = [...words].map((w) => JSON.stringify(w));
  writeFileSync(path, `# written by scripts/fuzz.mjs from polylab ops --json\n${quoted.join('\n')}\n`);
}

// Runs a target to its end, its stderr collected (libFuzzer reports there).
function runTarget(command, args, env) {
  return new Promise((resolve) => {
    const child = spawn(command, args, { env, stdio: ['ignore', 'ignore', 'pipe'] });
    const chunks = [];
    child.stderr.on('data', (c) => chunks.push(c));
    child.on('close', (status) => resolve({ status, stderr: Buffer.concat(chunks).toString('utf8') }));
  });
}

async function fuzzOne(name, budget) {
  const corpus = join(work, 'corpus', name);
  const artifacts = join(work, 'artifacts');
  mkdirSync(corpus, { recursive: true });
  mkdirSync(artifacts, { recursive: true });
  const dictionary =
    name === 'run_args' ? join(work, 'run_args.dict') : join(root, 'tests', 'fuzz', 'dict', `${name}.dict`);
  const args = [
    budget.runs ? `-runs=${budget.runs}` : `-max_total_time=${budget.seconds}`,
    `-timeout=${budget.timeout}`,
    '-malloc_limit_mb=1024',
    '-rss_limit_mb=2048',
    '-max_len=65536',
    `-dict=${dictionary}`,
    `-artifact_prefix=${artifacts}/${name}-`,
    '-print_final_stats=1',
    corpus,
    join(seeds, name),
  ];
  const started = Date.now();
  const env = {
    ...process.env,
    UBSAN_OPTIONS: 'print_stacktrace=1',
    ASAN_SYMBOLIZER_PATH: '/usr/bin/llvm-symbolizer-14',
  };
  const r = await runTarget(join(sanitizeDir, `fuzz_${name}`), args, env);
  const log = r.stderr ?? '';
  const stat = (key) => Number((log.match(new RegExp(`stat::${key}:\\s+(\\d+)`)) ?? [])[1] ?? NaN);
  const result = {
    name,
    ok: r.status === 0,
    runs: stat('number_of_executed_units'),
    execPerSecond: stat('average_exec_per_sec'),
    peakMb: stat('peak_rss_mb'),
    slowestSeconds: stat('slowest_unit_time_sec'),
    corpus: readdirSync(corpus).length,
    seconds: (Date.now() - started) / 1000,
  };
  if (!result.ok) {
    console.error(log.split('\n').slice(-60).join('\n'));
    const artifact = (log.match(/Test unit written to (\S+)/) ?? [])[1];
    result.replay = artifact ? `${join(sanitizeDir, `fuzz_${name}`)} ${artifact}` : '';
  }
  return result;
}

// One target per core at a time: each is one process on one thread, so a wall-time budget
// (and the 1 s limit per input) still measures one core's work.
export async function fuzz(targets, budget) {
  buildSanitize(['polylab', ...targets.map((t) => `fuzz_${t}`)]);
  mkdirSync(work, { recursive: true });
  writeRunArgsDictionary(join(work, 'run_args.dict'));
  const results = [];
  let next = 0;
  const lane = async () => {
    while (next < targets.length) {
      const r = await fuzzOne(targets[next++], budget);
      console.log(
        `[fuzz] ${r.name.padEnd(10)} ${r.ok ? 'clean' : 'FINDING'}  ${String(r.runs).padStart(11)} runs  ` +
          `${String(r.execPerSecond).padStart(7)}/s  slowest ${r.slowestSeconds} s  peak ${r.peakMb} MB  ` +
          `corpus ${r.corpus}  ${r.seconds.toFixed(0)} s`,
      );
      if (r.replay) console.log(`[fuzz] replay: ${r.replay}`);
      results.push(r);
    }
  };
  await Promise.all(Array.from({ length: Math.max(1, Math.min(cpus().length, targets.length)) }, lane));
  return results;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const argv = process.argv.slice(2);
  const budget = { seconds: 60, runs: 0, timeout: 1 };
  const targets = [];
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--seconds') budget.seconds = Number(argv[++i]);
    else if (argv[i] === '--runs') budget.runs = Number(argv[++i]);
    else if (argv[i] === '--timeout') budget.timeout = Number(argv[++i]);
    else if (FUZZ_TARGETS.includes(argv[i])) targets.push(argv[i]);
    else {
      console.error(`fuzz: unknown argument '${argv[i]}' (targets: ${FUZZ_TARGETS.join(', ')})`);
      process.exit(2);
    }
  }
  const results = await fuzz(targets.length ? targets : FUZZ_TARGETS, budget);
  process.exit(results.every((r) => r.ok) ? 0 : 1);
}
