// The browser benchmark's runner: the standard suite (bench/suite.json, the same cases
// polylab_bench runs natively as suite.*) run through the scripting API in this browser, each
// time set beside this build's reference (bench/suite_reference.json, written by npm run bench).
// A case loads a sample, runs its prepare steps untimed, then times its operation on a fresh copy
// of the prepared model: the first run (cold) and the median of the repeats (warm), both as the
// core's own time (RunInfo.seconds), which is what the native reference measures too. Where the
// core runs on several threads, the repeats are timed again on one, for the threads' speed-up
// (the native reference is one thread's).
import type { Model, ParamValue, PolylabApi } from '../../api/polylab';
import suiteFile from '../../../../bench/suite.json';
import referenceFile from '../../../../bench/suite_reference.json';

type Step = [string, Record<string, ParamValue>];

export interface SuiteCase {
  name: string;
  what: string;
  input: string;
  prepare: Step[];
  operation: Step;
  repeats: number;
}

export interface ReferenceFigures {
  native_ms: number;
  native_cold_ms?: number;
  wasm_node_ms?: number;
  /** The native result's size: a browser run that differs has not computed the same thing. */
  faces: number;
  vertices: number;
  date: string;
  commit: string;
  machine: string;
}

export type Reference = Record<string, ReferenceFigures>;

export interface CaseResult {
  name: string;
  what: string;
  /** Faces of the prepared model, or its points for a cloud. */
  elements: number;
  /** The result's faces and vertices. */
  faces: number;
  vertices: number;
  /** Whether the result has the native reference's size (undefined without a reference). */
  sameAsNative?: boolean;
  coldMs: number;
  warmMs: number;
  nativeMs?: number;
  /** Warm time here over the native reference's warm time. */
  ratio?: number;
  /** With threads: the warm time on one thread, and that over the warm time on all. */
  oneThreadMs?: number;
  speedup?: number;
}

export const SUITE = suiteFile.cases as unknown as SuiteCase[];
export const REFERENCE = referenceFile.cases as unknown as Reference;

/** The cases whose names start with one of the given prefixes (all for none). */
export function selectCases(prefixes: string[], suite: SuiteCase[] = SUITE): SuiteCase[] {
  const wanted = prefixes.map((p) => p.trim()).filter((p) => p.length > 0);
  return wanted.length === 0 ? suite : suite.filter((c) => wanted.some((p) => c.name.startsWith(p)));
}

function median(values: number[]): number {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
}

export interface SuiteProgress {
  /** Fraction of the suite done, 0..1. */
  fraction: number;
  /** What runs now: "simplify.qem_235k_10pct: run 2 of 3". */
  stage: string;
}

/**
 * Runs the cases one after another. `done` is called with each case's result as it finishes;
 * aborting the signal cancels the running operation and rejects with its error. Every model the
 * runner makes is disposed, whatever happens.
 */
export async function runSuite(
  api: PolylabApi,
  cases: SuiteCase[],
  reference: Reference,
  options: { onProgress?: (p: SuiteProgress) => void; done?: (r: CaseResult) => void; signal?: AbortSignal } = {},
): Promise<CaseResult[]> {
  const results: CaseResult[] = [];
  const threads = await api.threads();
  const passes = threads > 1 ? 2 : 1; // all threads, then one
  const units = cases.reduce((sum, c) => sum + 1 + passes * c.repeats, 0);
  let unitsDone = 0;
  const report = (stage: string) => options.onProgress?.({ fraction: unitsDone / units, stage });
  const run = { signal: options.signal };
  const models: Model[] = [];
  try {
    for (const c of cases) {
      report(`${c.name}: preparing`);
      const prepared = await api.load(`sample:${c.input}`);
      models.push(prepared);
      for (const [operation, params] of c.prepare) await prepared.run(operation, params, run);
      unitsDone += 1;
      const stats = prepared.stats();
      let output = stats;
      // The repeats' times on the threads the core has now.
      const timeRepeats = async (on: string) => {
        const times: number[] = [];
        for (let r = 0; r < c.repeats; ++r) {
          report(`${c.name}: run ${r + 1} of ${c.repeats}${on}`);
          const copy = await prepared.clone();
          models.push(copy);
          const [operation, params] = c.operation;
          times.push((await copy.run(operation, params, run)).seconds * 1000);
          output = copy.stats();
          await copy.dispose();
          unitsDone += 1;
        }
        return times;
      };
      const times = await timeRepeats(passes > 1 ? ` on ${threads} threads` : '');
      let oneThreadMs: number | undefined;
      if (passes > 1) {
        await api.threads(1);
        try {
          oneThreadMs = median(await timeRepeats(' on one thread'));
        } finally {
          await api.threads(threads);
        }
      }
      await prepared.dispose();
      const native = reference[c.name];
      const warm = median(times);
      const result: CaseResult = {
        name: c.name,
        what: c.what,
        elements: stats.faces > 0 ? stats.faces : stats.vertices,
        faces: output.faces,
        vertices: output.vertices,
        sameAsNative: native ? native.faces === output.faces && native.vertices === output.vertices : undefined,
        coldMs: times[0],
        warmMs: warm,
        nativeMs: native?.native_ms,
        ratio: native ? warm / native.native_ms : undefined,
        oneThreadMs,
        speedup: oneThreadMs === undefined ? undefined : oneThreadMs / warm,
      };
      results.push(result);
      options.done?.(result);
    }
    report('done');
    return results;
  } finally {
    for (const m of models) await m.dispose(); // disposing twice is a no-op
  }
}

/** Where the suite ran: what a report needs to be compared with another. */
export interface BenchEnvironment {
  userAgent: string;
  cores: number;
  crossOriginIsolated: boolean;
  threads: number;
}

const fixed = (v: number | undefined, digits: number) => (v === undefined ? '–' : v.toFixed(digits));

function geometricMean(values: (number | undefined)[]): number | undefined {
  const known = values.filter((r): r is number => r !== undefined);
  return known.length === 0 ? undefined : Math.exp(known.reduce((s, r) => s + Math.log(r), 0) / known.length);
}

/** The geometric mean of the browser/native ratios (undefined without any). */
export function geometricMeanRatio(results: CaseResult[]): number | undefined {
  return geometricMean(results.map((r) => r.ratio));
}

/** The geometric mean of the threads' speed-ups (undefined without threads). */
export function geometricMeanSpeedup(results: CaseResult[]): number | undefined {
  return geometricMean(results.map((r) => r.speedup));
}

/** A result's size, and whether native gave the same ("23514 faces, as native"). */
export function resultText(r: CaseResult): string {
  const size = r.faces > 0 ? `${r.faces} faces` : `${r.vertices} points`;
  return r.sameAsNative === undefined ? size : r.sameAsNative ? `${size}, as native` : `${size}, NOT as native`;
}

/** The results as a Markdown table with the environment, to paste into an issue or a note. */
export function reportText(results: CaseResult[], environment: BenchEnvironment, reference: Reference): string {
  const refs = results.map((r) => reference[r.name]).filter((r): r is ReferenceFigures => r !== undefined);
  const referenceLine =
    refs.length > 0
      ? `Native reference: ${refs[0].machine}, commit ${refs[0].commit}, ${refs[0].date}.`
      : 'No native reference for these cases.';
  const lines = [
    `Polylab browser benchmark, ${new Date().toISOString().slice(0, 10)}`,
    `Browser: ${environment.userAgent}`,
    `Cores: ${environment.cores}; cross-origin isolated: ${environment.crossOriginIsolated ? 'yes' : 'no'}; threads: ${environment.threads}`,
    referenceLine,
    "Times are the core's own (ms); warm: the median of the repeats; cold: the first run; 1 thread: the warm time on one thread, and the speed-up of all over it.",
    '',
    '| case | elements | result | cold ms | warm ms | 1 thread ms | speed-up | native ms | browser/native |',
    '|---|---:|---|---:|---:|---:|---:|---:|---:|',
    ...results.map(
      (r) =>
        `| ${r.name} | ${r.elements} | ${resultText(r)} | ${fixed(r.coldMs, 1)} | ${fixed(r.warmMs, 1)} | ${fixed(r.oneThreadMs, 1)} | ${fixed(r.speedup, 2)} | ${fixed(r.nativeMs, 1)} | ${fixed(r.ratio, 2)} |`,
    ),
  ];
  const mean = geometricMeanRatio(results);
  if (mean !== undefined)
    lines.push(
      '',
      `Geometric mean of browser/native: ${mean.toFixed(2)} over ${results.filter((r) => r.ratio).length} cases.`,
    );
  const speedup = geometricMeanSpeedup(results);
  if (speedup !== undefined) lines.push(`Geometric mean of the threads' speed-up: ${speedup.toFixed(2)}.`);
  return lines.join('\n');
}
