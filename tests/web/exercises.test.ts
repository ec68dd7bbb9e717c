// The exercises shipped in public/exercises/: each is in the Course menu, each view's pipeline
// runs, and each check fails on the code the student starts from and passes on a solution
// (tests/web/exercise_solutions/), so no check passes by itself and none asks the impossible.
import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { EXERCISES } from '../../web/src/app/course/exercises';
import { parseExercise } from '../../web/src/app/course/exercise_doc';
import { runExercise } from './exercise_runner';

const dir = new URL('../../public/exercises/', import.meta.url);
const solutions = new URL('./exercise_solutions/', import.meta.url);

describe('the shipped exercises', () => {
  it('are all in the Course menu', () => {
    const files = readdirSync(dir).filter((f) => f.endsWith('.md'));
    expect(EXERCISES.map((e) => e.file).sort()).toEqual(files.sort());
  });

  for (const { file } of EXERCISES)
    it(`${file}: its checks fail as handed out and pass when solved`, async () => {
      const source = readFileSync(new URL(file, dir), 'utf8');
      const solved = parseExercise(readFileSync(new URL(file, solutions), 'utf8'))
        .filter((b) => b.kind === 'js')
        .map((b) => (b.kind === 'js' ? b.code : ''));
      const cells = parseExercise(source).filter((b) => b.kind === 'js').length;
      expect(solved.length).toBe(cells);
      const before = await runExercise(source);
      expect(before.length).toBeGreaterThan(0);
      for (const v of before) expect(v.pass, v.message).toBe(false);
      const after = await runExercise(source, solved);
      for (const v of after) expect(v.pass, v.message).toBe(true);
    }, 120_000);
});
