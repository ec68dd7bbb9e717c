// A pipeline copied as a command line and as a script: both run (the native CLI, the Node
// API on the wasm core) and give the same model.
import { execSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { Polylab } from '../../web/src/api/node';
import { cliCommand, jsScript } from '../../web/src/app/pipeline_text';
import { DEFAULT_VIEW, type LabState } from '../../web/src/app/state';

const cli = new URL('../../build/native/polylab', import.meta.url).pathname;

// A noisy scan smoothed, simplified, measured against the original, then aligned to a scene
// model posed off to the side (a rotation and a shift), with a parameter that needs quoting.
const state: LabState = {
  model: { kind: 'sample', name: 'noisy-bunny' },
  steps: [
    { op: 'smooth.taubin', params: { iterations: 5, lambda: 0.5, mu: -0.53 } },
    { op: 'simplify.qem', params: { target_ratio: 0.4, track_distance: 'off' } },
    { op: 'measure.distance', params: { reference: 'original', samples: 2000 } },
    { op: 'register.icp', params: { target: 'scene:bunny', trim_fraction: 0.1, max_iterations: 30 } },
  ],
  view: DEFAULT_VIEW,
  scene: [
    {
      model: { kind: 'sample', name: 'bunny' },
      visible: true,
      matrix: [0.995, -0.0998, 0, 0.3, 0.0998, 0.995, 0, -0.2, 0, 0, 1, 0.1, 0, 0, 0, 1],
    },
  ],
};

describe('pipelines copied', () => {
  it('as a command line and as a script give the same model', async () => {
    expect(existsSync(cli), 'the native CLI is built').toBe(true);
    const operations = await Polylab.operations();
    const command = cliCommand(state, operations, 'out.ply');
    expect(command).toContain('polylab run mesh.transform');
    expect(command).toContain('--then simplify.qem --param target_ratio=0.4');
    expect(command).toContain("--param 'matrix=0.995 -0.0998");
    const dir = mkdtempSync(join(tmpdir(), 'polylab-pipeline-'));
    execSync(command.replace(/(^|&&\n)polylab /g, `$1${cli} `), { cwd: dir, stdio: 'pipe' });

    const script = jsScript(state, operations);
    expect(script).toContain('const original = await model.clone();');
    expect(script).toContain("await scene_bunny.run('mesh.transform'");
    // eslint-disable-next-line @typescript-eslint/no-implied-eval -- running the copied script is the test
    const run = new Function('polylab', `return (async () => { ${script}\nreturn model; })();`) as (
      p: typeof Polylab,
    ) => Promise<Awaited<ReturnType<typeof Polylab.load>>>;
    const scripted = await run(Polylab);

    const fromCli = await Polylab.load(readFileSync(join(dir, 'out.ply')), { name: 'out.ply' });
    const a = fromCli.stats(),
      b = scripted.stats();
    expect(a.vertices).toBe(b.vertices);
    expect(a.faces).toBe(b.faces);
    expect(b.faces).toBeLessThan(0.41 * 3674);
    // The same positions (the CLI's file holds them in single precision).
    const p = fromCli.toArrays().positions,
      q = scripted.toArrays().positions;
    let worst = 0;
    for (let i = 0; i < p.length; ++i) worst = Math.max(worst, Math.abs(p[i] - q[i]));
    expect(worst).toBeLessThan(1e-5 * b.bbox.diagonal);
    // And the alignment moved it onto the posed target: far from where it started.
    const start = await Polylab.load('sample:noisy-bunny');
    const first = start.toArrays().positions;
    expect(Math.abs(first[0] - q[0]) + Math.abs(first[1] - q[1])).toBeGreaterThan(0.05);
    for (const m of [fromCli, scripted, start]) await m.dispose();
  });
});
