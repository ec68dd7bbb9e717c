// Course mode: an exercise (exercise_doc.ts) as a page over the lab. Prose and formulas are
// rendered (markdown-it, KaTeX; raw HTML stays text), polylab blocks become live, orbitable
// views with their figures, js blocks editable cells with Run (Stop while running), and check
// blocks say pass, fail or pending (data-status) with the difference measured. A student's
// edits, outputs and verdicts are kept in this browser's storage, per exercise.
import katexPlugin from '@vscode/markdown-it-katex';
import 'katex/dist/katex.min.css';
import MarkdownIt from 'markdown-it';
import { formatNumber } from '../../shared/format';
import { Viewer } from '../../view/viewer';
import { button, element, make } from '../dom';
import type { CellReply } from './cell_protocol';
import { CellRunner } from './cell_runner';
import { compare, isModelValue, type CellValue } from './compare';
import { parseExercise, type Block, type CheckSpec } from './exercise_doc';

// The plugin is CommonJS: bundlers hand it over as the module or as its default export.
const katex = (katexPlugin as unknown as { default?: typeof katexPlugin }).default ?? katexPlugin;
const markdown = new MarkdownIt({ html: false, linkify: true }).use(katex);

interface Saved {
  cells: Record<number, string>;
  outputs: Record<number, string>;
  checks: Record<number, { status: string; message: string }>;
}

interface Cell {
  index: number;
  original: string;
  editor: HTMLTextAreaElement;
  run: HTMLButtonElement;
  output: HTMLElement;
  value?: CellValue;
}

interface Check {
  index: number;
  cell: number;
  spec: CheckSpec;
  root: HTMLElement;
  message: HTMLElement;
}

export class ExerciseView {
  private root = element('exercise');
  private body = element('exercise-body');
  private runner = new CellRunner();
  private cells: Cell[] = [];
  private checks: Check[] = [];
  private viewers: Viewer[] = [];
  private key = '';
  private saved: Saved = { cells: {}, outputs: {}, checks: {} };

  constructor(private actions: { openPipeline: (pipeline: string) => void; closed: () => void }) {
    element('exercise-close').addEventListener('click', () => this.close());
  }

  get open(): boolean {
    return !this.root.hidden;
  }

  /** Shows an exercise's text; `key` names it in storage (its address, or file:NAME). */
  show(key: string, source: string): void {
    this.clear();
    this.key = key;
    this.saved = load(key);
    element('exercise-source').textContent = key;
    const blocks = parseExercise(source);
    for (const block of blocks) this.body.append(this.render(block));
    const heading = this.body.querySelector('h1');
    element('exercise-title').textContent = heading?.textContent ?? 'Exercise';
    this.root.hidden = false;
    void this.showViews();
  }

  close(): void {
    this.clear();
    this.root.hidden = true;
    this.actions.closed();
  }

  private clear(): void {
    this.runner.stop();
    for (const v of this.viewers) v.dispose();
    this.viewers = [];
    this.cells = [];
    this.checks = [];
    this.body.replaceChildren();
  }

  private render(block: Block): HTMLElement {
    switch (block.kind) {
      case 'markdown': {
        const div = make('div', { className: 'exercise-prose' });
        div.innerHTML = markdown.render(block.text); // markdown-it escapes raw HTML (html: false)
        return div;
      }
      case 'polylab': {
        const div = make('div', { className: 'exercise-view', testid: 'exercise-view' });
        div.dataset.pipeline = block.pipeline;
        div.append(
          make('div', { className: 'row' }, [
            make('code', { text: block.pipeline }),
            button('Open in the lab', () => this.actions.openPipeline(block.pipeline), { testid: 'exercise-open' }),
          ]),
          make('div', { className: 'exercise-canvas' }),
          make('dl', { className: 'stats exercise-figures' }),
        );
        return div;
      }
      case 'js':
        return this.renderCell(block.index, block.code);
      case 'check':
        return this.renderCheck(block.index, block.cell, block.check);
    }
  }

  private renderCell(index: number, code: string): HTMLElement {
    const editor = make('textarea', {
      className: 'exercise-code',
      testid: 'exercise-cell',
      attributes: { spellcheck: 'false', 'aria-label': `Cell ${index + 1}` },
    });
    editor.value = this.saved.cells[index] ?? code;
    editor.rows = Math.min(24, Math.max(3, editor.value.split('\n').length + 1));
    editor.addEventListener('input', () => {
      this.saved.cells[index] = editor.value;
      save(this.key, this.saved);
    });
    const output = make('pre', { className: 'exercise-output', testid: 'exercise-output' });
    output.textContent = this.saved.outputs[index] ?? '';
    const cell: Cell = { index, original: code, editor, output, run: undefined as unknown as HTMLButtonElement };
    cell.run = button('Run', () => void this.runCell(cell), { testid: 'exercise-run' });
    const reset = button(
      'Reset',
      () => {
        editor.value = code;
        delete this.saved.cells[index];
        save(this.key, this.saved);
      },
      { title: 'Back to the exercise’s code' },
    );
    this.cells.push(cell);
    return make('div', { className: 'exercise-cell' }, [
      editor,
      make('div', { className: 'row' }, [cell.run, reset]),
      output,
    ]);
  }

  private renderCheck(index: number, cell: number, spec: CheckSpec): HTMLElement {
    const what =
      spec.compare === 'expect'
        ? `expects ${JSON.stringify(spec.expect)}`
        : spec.compare === 'reference'
          ? `compares with ${spec.reference}`
          : spec.error;
    const message = make('span', { className: 'exercise-check-message' });
    const root = make('div', { className: 'exercise-check', testid: 'exercise-check' }, [
      make('strong', { text: 'Check' }),
      make('span', {
        className: 'note',
        text: ` ${what}${spec.compare !== 'invalid' ? ` (tolerance ${spec.tolerance})` : ''}`,
      }),
      message,
    ]);
    const saved = this.saved.checks[index];
    this.setStatus(
      { index, cell, spec, root, message },
      (saved?.status as 'pass' | 'fail') ?? 'pending',
      saved?.message ?? 'run the cell above',
    );
    this.checks.push({ index, cell, spec, root, message });
    return root;
  }

  private setStatus(check: Check, status: 'pass' | 'fail' | 'pending', text: string): void {
    check.root.dataset.status = status;
    check.message.textContent = ` ${status}: ${text.replace(/^(pass|fail): /, '')}`;
    if (status !== 'pending') {
      this.saved.checks[check.index] = { status, message: text };
      save(this.key, this.saved);
    }
  }

  private async runCell(cell: Cell): Promise<void> {
    if (cell.run.textContent === 'Stop') {
      this.runner.stop();
      return;
    }
    for (const c of this.cells) c.run.disabled = c !== cell;
    cell.run.textContent = 'Stop';
    cell.output.textContent = 'running…';
    cell.output.classList.remove('error');
    let reply: CellReply;
    try {
      reply = await this.runner.run({ kind: 'cell', code: cell.editor.value });
    } catch (error) {
      reply = {
        id: 0,
        ok: false,
        logs: [],
        error: (error as Error).message === 'stopped' ? 'Stopped.' : (error as Error).message,
      };
    } finally {
      cell.run.textContent = 'Run';
      for (const c of this.cells) c.run.disabled = false;
    }
    const lines = [...reply.logs];
    if (reply.ok) {
      if (reply.value !== undefined) lines.push(`→ ${describe(reply.value)}`);
    } else lines.push(reply.error ?? 'failed');
    cell.output.textContent = lines.join('\n');
    cell.output.classList.toggle('error', !reply.ok);
    cell.value = reply.ok ? reply.value : undefined;
    this.saved.outputs[cell.index] = cell.output.textContent;
    save(this.key, this.saved);
    for (const check of this.checks.filter((c) => c.cell === cell.index))
      await this.evaluate(check, reply.ok, cell.value);
  }

  private async evaluate(check: Check, ran: boolean, value: CellValue | undefined): Promise<void> {
    if (check.spec.compare === 'invalid') return this.setStatus(check, 'fail', check.spec.error);
    if (!ran) return this.setStatus(check, 'fail', 'the cell above failed');
    let expected: unknown;
    if (check.spec.compare === 'expect') expected = check.spec.expect;
    else {
      this.setStatus(check, 'pending', 'computing the reference…');
      try {
        const reply = await this.runner.run({ kind: 'pipeline', pipeline: check.spec.reference, arrays: false });
        if (!reply.ok) return this.setStatus(check, 'fail', `the reference does not run: ${reply.error}`);
        expected = reply.value;
      } catch (error) {
        return this.setStatus(check, 'fail', (error as Error).message);
      }
    }
    const verdict = compare(value, expected, check.spec.tolerance);
    this.setStatus(check, verdict.pass ? 'pass' : 'fail', verdict.message);
  }

  /** Runs every polylab block's pipeline and shows its model and figures. */
  private async showViews(): Promise<void> {
    const key = this.key;
    for (const div of [...this.body.querySelectorAll<HTMLElement>('.exercise-view')]) {
      const figures = div.querySelector('dl')!;
      let reply: CellReply;
      try {
        reply = await this.runner.run({ kind: 'pipeline', pipeline: div.dataset.pipeline ?? '', arrays: true });
      } catch {
        return; // stopped, or another exercise opened
      }
      if (this.key !== key) return;
      if (!reply.ok || !reply.arrays) {
        figures.replaceChildren(make('dd', { className: 'error', text: reply.error ?? 'no model' }));
        continue;
      }
      const viewer = new Viewer(div.querySelector<HTMLElement>('.exercise-canvas')!);
      viewer.canvas.dataset.testid = 'exercise-canvas';
      viewer.setModel(reply.arrays);
      this.viewers.push(viewer);
      const rows: HTMLElement[] = [];
      for (const [k, v] of Object.entries(reply.figures ?? {})) {
        if (typeof v !== 'number' && typeof v !== 'boolean' && typeof v !== 'string') continue;
        rows.push(
          make('dt', { text: k.replace(/_/g, ' ') }),
          make('dd', { text: typeof v === 'number' ? formatNumber(v) : String(v) }),
        );
      }
      figures.replaceChildren(...rows);
    }
  }
}

function describe(v: CellValue): string {
  if (isModelValue(v)) return `a model: ${formatNumber(v.vertices)} vertices, ${formatNumber(v.faces)} faces`;
  const text = JSON.stringify(v, (_k, x: unknown) => (typeof x === 'number' ? Number(x.toPrecision(10)) : x));
  return text.length > 2000 ? `${text.slice(0, 2000)}…` : text;
}

const PREFIX = 'polylab.exercise:';

function load(key: string): Saved {
  try {
    const raw = localStorage.getItem(PREFIX + key);
    if (raw) return { cells: {}, outputs: {}, checks: {}, ...(JSON.parse(raw) as Partial<Saved>) };
  } catch {
    // Unreadable or unavailable storage: start afresh.
  }
  return { cells: {}, outputs: {}, checks: {} };
}

function save(key: string, saved: Saved): void {
  try {
    localStorage.setItem(PREFIX + key, JSON.stringify(saved));
  } catch {
    // Full or unavailable: the work stays on the page.
  }
}
