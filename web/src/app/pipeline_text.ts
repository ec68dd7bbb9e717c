// A pipeline (the page's model, its steps and the scene models they name) as a command line for
// the polylab CLI and as a script for the JS API, so a result made in the browser can be made
// again in a terminal, a course exercise or a notebook (tests/web/pipeline_text.test.ts runs
// both and compares them). Model parameters keep their meaning: original and previous as the
// CLI has them, a scene model by its source, posed as in the scene.
import type { OperationInfo, ParamValue } from '../engine/types';
import { describeSource, type LabState, type ModelSource } from './state';

/** How a model is named on the command line and to Polylab.load. */
function sourceText(source: ModelSource): string {
  if (source.kind === 'sample') return `sample:${source.name}`;
  if (source.kind === 'url') return source.url;
  return source.name; // a file the user opened: it is theirs, where they keep it
}

/** The scene's models under the names the page gives them (scene:NAME, scene:NAME-2, ...). */
function sceneByKey(state: LabState): Map<string, { source: ModelSource; matrix?: number[]; index: number }> {
  const keys = new Map<string, { source: ModelSource; matrix?: number[]; index: number }>();
  (state.scene ?? []).forEach((entry, index) => {
    const base = describeSource(entry.model);
    let key = `scene:${base}`;
    for (let n = 2; keys.has(key); ++n) key = `scene:${base}-${n}`;
    keys.set(key, { source: entry.model, matrix: entry.matrix, index });
  });
  return keys;
}

/** A step's parameters that differ from their defaults (the rest need not be said). */
function given(operations: OperationInfo[], op: string, params: Record<string, ParamValue>): [string, ParamValue][] {
  const info = operations.find((o) => o.name === op);
  return Object.entries(params).filter(([name, value]) => {
    const spec = info?.params.find((p) => p.name === name);
    return !spec || JSON.stringify(spec.default) !== JSON.stringify(value);
  });
}

function modelParams(operations: OperationInfo[], op: string): Set<string> {
  const info = operations.find((o) => o.name === op);
  return new Set((info?.params ?? []).filter((p) => p.type === 'model').map((p) => p.name));
}

/** A word for a POSIX shell: quoted unless it is plain. */
function shellWord(text: string): string {
  return /^[\w@%+=:,./-]+$/.test(text) ? text : `'${text.replace(/'/g, `'\\''`)}'`;
}

function valueText(value: ParamValue): string {
  return typeof value === 'string' ? value : JSON.stringify(value);
}

/**
 * The pipeline as shell commands: `polylab run OP --param NAME=VALUE --then ... IN OUT` (or
 * `polylab convert` with no steps), preceded by one command per posed scene model it names.
 */
export function cliCommand(state: LabState, operations: OperationInfo[], output = 'result.ply'): string {
  const scene = sceneByKey(state);
  const lines: string[] = [];
  const posed = new Map<string, string>(); // scene key -> the file its posed copy goes to
  const words: string[] = [];
  state.steps.forEach((step, k) => {
    words.push(k === 0 ? 'run' : '--then', step.op);
    const models = modelParams(operations, step.op);
    for (const [name, value] of given(operations, step.op, step.params)) {
      let text = valueText(value);
      const entry = models.has(name) ? scene.get(text) : undefined;
      if (entry) {
        if (!entry.matrix) text = sourceText(entry.source);
        else {
          if (!posed.has(text)) {
            const file = `scene-${entry.index + 1}.ply`;
            posed.set(text, file);
            lines.push(
              [
                'polylab',
                'run',
                'mesh.transform',
                '--param',
                `matrix=${entry.matrix.join(' ')}`,
                sourceText(entry.source),
                file,
              ]
                .map(shellWord)
                .join(' '),
            );
          }
          text = posed.get(text)!;
        }
      }
      words.push('--param', `${name}=${text}`);
    }
  });
  const main = state.steps.length === 0 ? ['convert'] : words;
  lines.push(['polylab', ...main, sourceText(state.model), output].map(shellWord).join(' '));
  return lines.join(' &&\n');
}

/** A JS identifier from a model name. */
function identifier(text: string): string {
  const word = text.replace(/[^A-Za-z0-9]+/g, '_').replace(/^_+|_+$/g, '');
  return /^[A-Za-z_]/.test(word) ? word : `m_${word}`;
}

/**
 * The pipeline as a script for the JS API (`polylab` in the page's console, the Node API's
 * Polylab): load, run each step, and `model` holds the result.
 */
export function jsScript(state: LabState, operations: OperationInfo[]): string {
  const scene = sceneByKey(state);
  const lines = [`const model = await polylab.load(${JSON.stringify(sourceText(state.model))});`];
  const referencesOriginal = state.steps.some((s) =>
    [...modelParams(operations, s.op)].some((name) => s.params[name] === 'original'),
  );
  if (referencesOriginal) lines.push('const original = await model.clone();');
  const loaded = new Map<string, string>(); // scene key -> variable
  state.steps.forEach((step, k) => {
    const models = modelParams(operations, step.op);
    const args: string[] = [];
    for (const [name, value] of given(operations, step.op, step.params)) {
      let expression = JSON.stringify(value);
      if (models.has(name) && typeof value === 'string') {
        const entry = scene.get(value);
        if (value === 'original') expression = 'original';
        else if (value === 'previous') {
          expression = `previous${k + 1}`;
          lines.push(`const ${expression} = await model.clone();`);
        } else if (entry) {
          if (!loaded.has(value)) {
            const variable = identifier(value);
            loaded.set(value, variable);
            lines.push(`const ${variable} = await polylab.load(${JSON.stringify(sourceText(entry.source))});`);
            if (entry.matrix)
              lines.push(
                `await ${variable}.run('mesh.transform', { matrix: ${JSON.stringify(entry.matrix.join(' '))} });`,
              );
          }
          expression = loaded.get(value)!;
        }
      }
      args.push(`${/^[A-Za-z_]\w*$/.test(name) ? name : JSON.stringify(name)}: ${expression}`);
    }
    lines.push(`await model.run(${JSON.stringify(step.op)}${args.length ? `, { ${args.join(', ')} }` : ''});`);
  });
  lines.push('model.stats();');
  return lines.join('\n');
}
