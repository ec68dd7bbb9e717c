// Runs an exercise as a student would, in Node: each js cell with the polylab API in scope
// (or the code given for it instead), each check against the cell above, as the page does
// (web/src/app/course/: the cell worker's values, the same comparison).
import { Polylab, nodeEngine } from '../../web/src/api/node';
import { compare, type Verdict } from '../../web/src/app/course/compare';
import { parseExercise, parsePipeline } from '../../web/src/app/course/exercise_doc';

type Loaded = Awaited<ReturnType<typeof Polylab.load>>;

/** A value as a check sees it: a model by its positions. */
function plain(v: unknown): unknown {
  if (v && typeof v === 'object' && 'toArrays' in v) {
    const m = v as Loaded;
    return {
      kind: 'model',
      vertices: m.stats().vertices,
      faces: m.stats().faces,
      positions: Array.from(m.toArrays().positions),
    };
  }
  if (ArrayBuffer.isView(v)) return Array.from(v as unknown as ArrayLike<number>);
  return v;
}

/** Every check's verdict, in order; `cells` replaces the code of the js cells it has. */
export async function runExercise(source: string, cells: string[] = []): Promise<Verdict[]> {
  const engine = await nodeEngine();
  const results: unknown[] = [];
  const verdicts: Verdict[] = [];
  for (const block of parseExercise(source)) {
    if (block.kind === 'js') {
      const code = cells[block.index] ?? block.code;
      try {
        // eslint-disable-next-line @typescript-eslint/no-implied-eval -- running a cell is the point
        const run = new Function('polylab', `return (async () => { ${code}\n})();`) as (
          api: typeof Polylab,
        ) => Promise<unknown>;
        results[block.index] = plain(await run(Polylab));
      } catch (error) {
        results[block.index] = { error: (error as Error).message };
      }
    } else if (block.kind === 'check') {
      let expected: unknown;
      if (block.check.compare === 'expect') expected = block.check.expect;
      else if (block.check.compare === 'reference') {
        const pipeline = parsePipeline(block.check.reference);
        const model = await Polylab.load(pipeline.model);
        for (const step of pipeline.steps)
          await model.run(step.op, await engine.parseParams(step.op, step.params, true));
        expected = plain(model);
      } else {
        verdicts.push({ pass: false, difference: Infinity, message: block.check.error });
        continue;
      }
      verdicts.push(compare(results[block.cell], expected, block.check.tolerance));
    } else if (block.kind === 'polylab') {
      // The view's pipeline must run.
      const pipeline = parsePipeline(block.pipeline);
      const model = await Polylab.load(pipeline.model);
      for (const step of pipeline.steps) await model.run(step.op, await engine.parseParams(step.op, step.params, true));
    }
  }
  return verdicts;
}
