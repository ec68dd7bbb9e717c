// The worker that runs an exercise's cells: its own wasm core and `polylab` API, apart from
// the page's engine, so a cell's infinite loop is stopped by ending this worker (the page and
// its models go on). The storage the page keeps (other exercises' work, the workspace) is
// taken out of reach before any cell runs. Messages: cell_protocol.ts.
/// <reference lib="webworker" />
import { fetchReader, Model, PolylabApi } from '../../api/polylab';
import { loadBrowserCore } from '../../engine/browser_core';
import { LocalEngine } from '../../engine/engine';
import type { CellValue, ModelValue } from './compare';
import type { CellReply, CellRequest } from './cell_protocol';
import { parsePipeline } from './exercise_doc';

const scope = self as unknown as DedicatedWorkerGlobalScope;
for (const name of ['indexedDB', 'caches', 'localStorage', 'sessionStorage', 'cookieStore'])
  Object.defineProperty(scope, name, { value: undefined, configurable: false, writable: false });

// Single-threaded: exercises are small, and a second pool of workers would compete with the page's.
const engine = loadBrowserCore(false).then((core) => new LocalEngine(core));
const polylab = new PolylabApi(() => engine, fetchReader);

function modelValue(m: Model): ModelValue {
  const stats = m.stats();
  return { kind: 'model', vertices: stats.vertices, faces: stats.faces, positions: Array.from(m.toArrays().positions) };
}

/** What a cell returned, as plain data (models by their positions). */
function cellValue(v: unknown, depth = 0): CellValue | undefined {
  if (depth > 20) return '…';
  if (v === undefined) return undefined;
  if (v === null || typeof v === 'boolean' || typeof v === 'number' || typeof v === 'string') return v;
  if (typeof v === 'bigint') return Number(v);
  if (v instanceof Model) return modelValue(v);
  if (ArrayBuffer.isView(v) && !(v instanceof DataView)) return Array.from(v as unknown as ArrayLike<number>);
  if (Array.isArray(v)) return v.map((x) => cellValue(x, depth + 1) ?? null);
  if (typeof v === 'object') {
    const out: Record<string, CellValue> = {};
    for (const [k, x] of Object.entries(v)) {
      const c = cellValue(x, depth + 1);
      if (c !== undefined) out[k] = c;
    }
    return out;
  }
  return typeof v === 'function' ? '(a function)' : typeof v === 'symbol' ? v.toString() : null;
}

function text(v: unknown): string {
  if (typeof v === 'string') return v;
  try {
    return JSON.stringify(cellValue(v)) ?? String(v);
  } catch {
    return String(v);
  }
}

/** Runs a pipeline in the link syntax; the model at its end. */
async function runPipeline(source: string): Promise<{ model: Model; figures: Record<string, unknown> }> {
  const pipeline = parsePipeline(source);
  const e = await engine;
  const model = await polylab.load(pipeline.model);
  let figures: Record<string, unknown> = {};
  for (const step of pipeline.steps) {
    const params = await e.parseParams(step.op, step.params, true);
    figures = (await model.run(step.op, params)).figures;
  }
  return { model, figures };
}

type AsyncFunctionConstructor = new (...args: string[]) => (...args: unknown[]) => Promise<unknown>;
const AsyncFunction = (Object.getPrototypeOf(async () => undefined) as { constructor: AsyncFunctionConstructor })
  .constructor;

scope.onmessage = async (event: MessageEvent<CellRequest>) => {
  const request = event.data;
  const logs: string[] = [];
  const reply = (r: Omit<CellReply, 'id' | 'logs'>) => {
    const message: CellReply = { id: request.id, logs, ...r };
    scope.postMessage(message);
  };
  try {
    if (request.kind === 'cell') {
      const log = (...args: unknown[]) => logs.push(args.map(text).join(' '));
      const console = { log, info: log, warn: log, error: log };
      const run = new AsyncFunction('polylab', 'console', `'use strict';\n${request.code}`);
      const value = await run(polylab, console);
      reply({ ok: true, value: cellValue(value) });
    } else {
      const { model, figures } = await runPipeline(request.pipeline);
      const value = modelValue(model);
      const arrays = request.arrays ? model.toArrays() : undefined;
      await model.dispose();
      reply({ ok: true, value, figures: cellValue(figures) as Record<string, CellValue>, arrays });
    }
  } catch (error) {
    reply({ ok: false, error: error instanceof Error ? error.message : String(error) });
  }
};
