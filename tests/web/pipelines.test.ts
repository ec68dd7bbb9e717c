// The same answer in the browser and natively (issue 18): the pipelines of
// tests/pipelines/pipelines.json run here in wasm and, through the native test
// Pipelines.GiveTheSameFiguresEveryRunAndSayWhyTheyStopped, natively; counts, flags and texts
// must agree exactly and numbers to 1e-9 relative.
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { nodeEngine, Polylab, type Model } from '../../web/src/api/node';

type Json = null | boolean | number | string | Json[] | { [key: string]: Json };
interface Pipeline {
  name: string;
  input: string;
  steps: [string, Record<string, string | number | boolean>][];
}

const root = join(__dirname, '..', '..');
const pipelines = (
  JSON.parse(readFileSync(join(root, 'tests/pipelines/pipelines.json'), 'utf8')) as {
    pipelines: Pipeline[];
  }
).pipelines;

function withoutTimes(figures: { [key: string]: Json }): { [key: string]: Json } {
  const out: { [key: string]: Json } = {};
  for (const [key, value] of Object.entries(figures)) {
    if (key.includes('seconds')) continue;
    out[key] = value && typeof value === 'object' && !Array.isArray(value) ? withoutTimes(value) : value;
  }
  return out;
}

/** Where two records differ beyond the tolerance, as paths with both values ([] when they agree). */
export function differences(a: Json, b: Json, path: string, out: string[] = []): string[] {
  if (typeof a === 'number' && typeof b === 'number') {
    const scale = Math.max(Math.abs(a), Math.abs(b));
    if (Math.abs(a - b) > 1e-9 * scale && scale > 1e-12) out.push(`${path}: ${a} vs ${b}`);
  } else if (Array.isArray(a) && Array.isArray(b) && a.length === b.length) {
    a.forEach((x, i) => differences(x, b[i], `${path}[${i}]`, out));
  } else if (a && b && typeof a === 'object' && typeof b === 'object' && !Array.isArray(a) && !Array.isArray(b)) {
    const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
    for (const k of keys) differences(a[k] ?? null, b[k] ?? null, `${path}.${k}`, out);
  } else if (JSON.stringify(a) !== JSON.stringify(b)) {
    out.push(`${path}: ${JSON.stringify(a)?.slice(0, 80)} vs ${JSON.stringify(b)?.slice(0, 80)}`);
  }
  return out;
}

function nativeRecords(): { [name: string]: Json } {
  const dir = join(root, 'build', 'native');
  const r = spawnSync(join(dir, 'polylab_tests'), ['--gtest_filter=Pipelines.*'], { cwd: dir, encoding: 'utf8' });
  if (r.error) throw r.error;
  if (r.status !== 0) throw new Error(`the native pipelines failed:\n${r.stdout.slice(-3000)}`);
  return JSON.parse(readFileSync(join(dir, 'pipelines.native.json'), 'utf8')) as { [name: string]: Json };
}

afterAll(async () => {
  expect((await nodeEngine()).modelCount).toBe(0);
});

describe('pipelines natively and in wasm', () => {
  it('give the same counts and figures', { timeout: 300_000 }, async () => {
    const native = nativeRecords();
    const results = new Map<string, Model>();
    const mismatches: string[] = [];
    try {
      for (const pipeline of pipelines) {
        const model = await Polylab.load(`sample:${pipeline.input}`);
        results.set(pipeline.name, model);
        const steps: Json[] = [{ operation: 'load', figures: model.stats() as unknown as Json }];
        for (const [operation, params] of pipeline.steps) {
          const values: Record<string, string | number | boolean | Model> = {};
          for (const [k, v] of Object.entries(params))
            values[k] = typeof v === 'string' && v.startsWith('@') ? results.get(v.slice(1))! : v;
          const r = await model.run(operation, values);
          steps.push({ operation, figures: withoutTimes(r.figures) });
        }
        const positions = model.toArrays().positions;
        let order = 0;
        for (let i = 0; i < positions.length / 3; ++i)
          order += ((i % 97) + 1) * (positions[3 * i] + 2 * positions[3 * i + 1] + 3 * positions[3 * i + 2]);
        const record: Json = { steps, stats: model.stats() as unknown as Json, vertex_order: order };
        differences(native[pipeline.name] ?? null, record, pipeline.name, mismatches);
      }
    } finally {
      for (const m of results.values()) await m.dispose();
    }
    expect(mismatches).toEqual([]);
  });
});
