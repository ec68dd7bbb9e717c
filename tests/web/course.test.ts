// The exercise format and how checks compare: parsing blocks, checks and pipelines, and
// verdicts on numbers, arrays, objects and models.
import { describe, expect, it } from 'vitest';
import { compare } from '../../web/src/app/course/compare';
import { parseCheck, parseExercise, parsePipeline } from '../../web/src/app/course/exercise_doc';

/** A check that does not parse: its error (fails the test if it parsed). */
function invalid(spec: ReturnType<typeof parseCheck>): string {
  expect(spec.compare).toBe('invalid');
  return spec.compare === 'invalid' ? spec.error : '';
}

describe('the exercise format', () => {
  it('splits prose, views, cells and checks, each check with the cell above it', () => {
    const blocks = parseExercise(
      '# T\n\ntext $x$\n\n```polylab\nmodel=sample:bunny\n```\n\n```check\nexpect: 1\n```\n\n```js\nreturn 1;\n```\n\n````check\nexpect: [1, 2]\ntolerance: 1e-3\n````\n\n~~~js\nconst a = "```";\nreturn a;\n~~~\nend\n',
    );
    // Blank lines between blocks make no prose block.
    expect(blocks.map((b) => b.kind)).toEqual(['markdown', 'polylab', 'check', 'js', 'check', 'js', 'markdown']);
    expect(blocks[2]).toMatchObject({ kind: 'check', cell: -1, index: 0 });
    expect(blocks[4]).toMatchObject({
      kind: 'check',
      cell: 0,
      index: 1,
      check: { compare: 'expect', expect: [1, 2], tolerance: 1e-3 },
    });
    expect(blocks[5]).toMatchObject({ kind: 'js', index: 1, code: 'const a = "```";\nreturn a;' });
    expect(blocks.at(-1)).toMatchObject({ kind: 'markdown', text: 'end\n' });
  });

  it('says what is wrong with a check', () => {
    expect(invalid(parseCheck('expect: [1,'))).toContain('not a JSON value');
    expect(invalid(parseCheck('tolerance: -1\nexpect: 1'))).toContain('tolerance');
    expect(parseCheck('expect: 1\nreference: model=sample:bunny')).toMatchObject({ compare: 'invalid' });
    expect(invalid(parseCheck('expected: 1'))).toContain("'expected: 1'");
    expect(parseCheck('reference: model=sample:torus')).toEqual({
      compare: 'reference',
      reference: 'model=sample:torus',
      tolerance: 1e-9,
    });
  });

  it('reads pipelines in the link syntax', () => {
    expect(parsePipeline('#model=sample:bunny&step=smooth.taubin;iterations=5&step=mesh.normalize')).toEqual({
      model: 'sample:bunny',
      steps: [
        { op: 'smooth.taubin', params: { iterations: '5' } },
        { op: 'mesh.normalize', params: {} },
      ],
    });
    expect(
      parsePipeline('model=sample:torus\nstep=mesh.transform;matrix=1%200%200%200%200%201').steps[0].params.matrix,
    ).toBe('1 0 0 0 0 1');
    expect(() => parsePipeline('step=mesh.normalize')).toThrow(/names no model/);
    expect(() => parsePipeline('model=sample:bunny&stp=x')).toThrow(/stp=x/);
  });
});

describe('checks', () => {
  const model = (positions: number[]) => ({
    kind: 'model' as const,
    vertices: positions.length / 3,
    faces: 0,
    positions,
  });

  it('compare numbers relatively, within the tolerance', () => {
    expect(compare(1 + 1e-12, 1, 1e-9).pass).toBe(true);
    expect(compare(1 + 1e-6, 1, 1e-9).message).toContain('expected 1, got 1.000001');
    expect(
      compare(
        [
          [1, 2],
          [3, 4],
        ],
        [
          [1, 2],
          [3, 4.0000001],
        ],
        1e-6,
      ).pass,
    ).toBe(true);
    expect(compare([1, 2, 3], [1, 2], 1).pass).toBe(false); // another shape
    expect(compare(NaN, 1, 1).pass).toBe(false);
    expect(compare(undefined, 1, 1).message).toContain('returned nothing');
  });

  it('compare objects by key, text exactly, and models by position', () => {
    expect(compare({ genus: 1, chi: 0, extra: 'x' }, { genus: 1, chi: 0 }, 0).pass).toBe(true);
    expect(compare({ genus: 2 }, { genus: 1 }, 0).message).toContain('genus');
    expect(compare({}, { genus: 1 }, 0).message).toContain("no 'genus'");
    expect(compare('abc', 'abc', 0).pass).toBe(true);
    expect(compare(true, false, 0).pass).toBe(false);
    const a = model([0, 0, 0, 1, 0, 0, 0, 2, 0]);
    expect(compare(a, model([0, 0, 0, 1, 0, 0, 0, 2, 1e-12]), 1e-9).pass).toBe(true);
    const off = compare(a, model([0, 0, 0, 1, 0, 0, 0, 2.2, 0]), 1e-9);
    expect(off.pass).toBe(false);
    expect(off.difference).toBeCloseTo(0.2 / 2.2, 12);
    expect(compare(a, model([0, 0, 0, 1, 0, 0]), 1).message).toContain('a model of 2 vertices');
  });
});

describe("the README's example exercise", () => {
  it('passes every check when run as written', async () => {
    const { readFileSync } = await import('node:fs');
    const { runExercise } = await import('./exercise_runner');
    const readme = readFileSync(new URL('../../README.md', import.meta.url), 'utf8');
    const verdicts = await runExercise(/````markdown\n([\s\S]*?)\n````/.exec(readme)![1]);
    expect(verdicts.length).toBe(2);
    for (const v of verdicts) expect(v.pass, v.message).toBe(true);
  });
});
