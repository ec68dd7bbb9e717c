// The exercise format (README, "Course mode"): one Markdown file of prose, formulas in $…$ and
// $$…$$ (KaTeX), and three kinds of fenced blocks:
//   ```polylab   a pipeline in the link syntax, shown as a live view with its figures
//   ```js        an editable cell run with the `polylab` API in scope; what it returns is shown
//   ```check     compares what the nearest js cell above returns with
//                  expect: <JSON value>   or   reference: <pipeline in the link syntax>
//                  tolerance: <number>    (relative; 1e-9 if not given)
// This module only parses; exercise_view.ts renders and runs.

export type Block =
  | { kind: 'markdown'; text: string }
  | { kind: 'polylab'; pipeline: string }
  | { kind: 'js'; code: string; index: number }
  | { kind: 'check'; check: CheckSpec; cell: number; index: number };

export type CheckSpec =
  | { compare: 'expect'; expect: unknown; tolerance: number }
  | { compare: 'reference'; reference: string; tolerance: number }
  | { compare: 'invalid'; error: string };

export const DEFAULT_TOLERANCE = 1e-9;

/** The exercise's blocks in order; js cells and checks numbered from 0, each check with the
 * js cell above it (-1: none). Fences use ``` or ~~~, three or more. */
export function parseExercise(source: string): Block[] {
  const blocks: Block[] = [];
  const lines = source.replace(/\r\n?/g, '\n').split('\n');
  let prose: string[] = [];
  let cells = 0,
    checks = 0;
  const flush = () => {
    if (prose.join('').trim()) blocks.push({ kind: 'markdown', text: prose.join('\n') });
    prose = [];
  };
  for (let i = 0; i < lines.length; ++i) {
    const open = /^(`{3,}|~{3,})\s*(polylab|js|javascript|check)\s*$/.exec(lines[i]);
    if (!open) {
      prose.push(lines[i]);
      continue;
    }
    const fence = open[1];
    const body: string[] = [];
    let j = i + 1;
    const closes = (line: string) => {
      const t = line.trim();
      return t.length >= fence.length && t === fence[0].repeat(t.length);
    };
    while (j < lines.length && !closes(lines[j])) body.push(lines[j++]);
    i = j; // past the closing fence (or the end)
    flush();
    const text = body.join('\n');
    const kind = open[2];
    if (kind === 'polylab') blocks.push({ kind: 'polylab', pipeline: text.trim() });
    else if (kind === 'check')
      blocks.push({ kind: 'check', check: parseCheck(text), cell: cells - 1, index: checks++ });
    else blocks.push({ kind: 'js', code: text, index: cells++ });
  }
  flush();
  return blocks;
}

/** A check block's lines `expect:`, `reference:`, `tolerance:`. */
export function parseCheck(text: string): CheckSpec {
  const fields = new Map<string, string>();
  for (const line of text.split('\n')) {
    if (!line.trim()) continue;
    const m = /^\s*(expect|reference|tolerance)\s*:\s*(.*)$/.exec(line);
    if (!m)
      return { compare: 'invalid', error: `a check line is expect:, reference: or tolerance:, not '${line.trim()}'` };
    fields.set(m[1], m[2].trim());
  }
  let tolerance = DEFAULT_TOLERANCE;
  if (fields.has('tolerance')) {
    tolerance = Number(fields.get('tolerance'));
    if (!(tolerance >= 0))
      return {
        compare: 'invalid',
        error: `tolerance must be a number of at least 0, not '${fields.get('tolerance')}'`,
      };
  }
  if (fields.has('expect') === fields.has('reference'))
    return { compare: 'invalid', error: 'a check has either expect: or reference:' };
  if (fields.has('reference')) return { compare: 'reference', reference: fields.get('reference')!, tolerance };
  try {
    return { compare: 'expect', expect: JSON.parse(fields.get('expect')!), tolerance };
  } catch {
    return { compare: 'invalid', error: `expect: is not a JSON value: ${fields.get('expect')}` };
  }
}

export interface Pipeline {
  model: string;
  steps: { op: string; params: Record<string, string> }[];
}

/** A pipeline in the link syntax: model=SOURCE&step=OP;NAME=VALUE;…&step=… (a leading # or
 * spaces and line breaks between the parts are allowed). */
export function parsePipeline(text: string): Pipeline {
  const parts = text
    .trim()
    .replace(/^#/, '')
    .split(/&|\n/)
    .map((p) => p.trim())
    .filter(Boolean);
  let model = '';
  const steps: Pipeline['steps'] = [];
  for (const part of parts) {
    const eq = part.indexOf('=');
    const key = eq < 0 ? part : part.slice(0, eq),
      value = eq < 0 ? '' : part.slice(eq + 1);
    if (key === 'model') model = decodeURIComponent(value);
    else if (key === 'step') {
      const [op, ...params] = value.split(';');
      const values: Record<string, string> = {};
      for (const p of params) {
        const at = p.indexOf('=');
        if (at < 1) throw new Error(`'${p}' in step ${op} is not NAME=VALUE`);
        values[decodeURIComponent(p.slice(0, at))] = decodeURIComponent(p.slice(at + 1));
      }
      steps.push({ op: decodeURIComponent(op), params: values });
    } else if (key !== 'view' && key !== 'scene') throw new Error(`'${part}' is not model=…, step=… or view=…`);
  }
  if (!model) throw new Error('the pipeline names no model (model=sample:NAME or an address)');
  return { model, steps };
}
