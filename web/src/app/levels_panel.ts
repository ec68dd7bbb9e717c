// Browsing the levels of a subdivision: after a subdivide.* step, a slider shows the input
// (level 0), every level up to the one run, and for Loop and Catmull-Clark the limit surface,
// as a preview in the 3D view. The previews are computed in the worker from the step's input
// and cached; the history keeps only the step itself.
import type { Engine } from '../engine/engine';
import type { MeshArrays, ParamValues } from '../engine/types';
import { formatNumber } from '../shared/format';
import { Signal } from '../shared/signal';
import { element, make } from './dom';
import type { TaskRunner } from './task_runner';

/** Schemes whose limit surface subdivide.limit evaluates, by operation. */
const LIMITS: Record<string, string> = { 'subdivide.loop': 'loop', 'subdivide.catmull_clark': 'catmull_clark' };

export interface Preview {
  arrays: MeshArrays;
  label: string;
}

export class LevelsPanel {
  /** The preview changed (null: the step's own result). */
  readonly changed = new Signal<Preview | null>();
  preview: Preview | null = null;
  private root = element('result-levels');
  private slider = make('input', {
    testid: 'subdivision-level',
    attributes: { type: 'range', min: '0', step: '1', 'aria-label': 'Subdivision level' },
  });
  private limit = make('input', { testid: 'subdivision-limit', attributes: { type: 'checkbox' } });
  private limitLabel = make('label', { title: 'The limit surface: every vertex moved to its limit position' }, [
    this.limit,
    ' limit',
  ]);
  private note = make('span', { className: 'note', testid: 'subdivision-level-note' });
  private step: { operation: string; params: ParamValues; input: Uint8Array; levels: number } | null = null;
  private cache = new Map<string, Preview>();

  constructor(
    private engine: Engine,
    private tasks: TaskRunner,
  ) {
    this.root.append(
      make('label', { className: 'row' }, ['Level ', this.slider]),
      make('div', { className: 'row' }, [this.limitLabel, this.note]),
    );
    this.slider.addEventListener('input', () => void this.show());
    this.limit.addEventListener('change', () => void this.show());
    this.root.hidden = true;
  }

  /** Offers the levels of a subdivision step run on `input` (the snapshot before it). */
  offer(operation: string, params: ParamValues, input: Uint8Array | undefined, faces: number): void {
    this.clear();
    const levels = Number(params.levels);
    if (!operation.startsWith('subdivide.') || !input || !Number.isInteger(levels)) return;
    this.step = { operation, params, input, levels };
    this.slider.max = String(levels);
    this.slider.value = String(levels);
    this.limit.checked = false;
    this.limitLabel.hidden = !(operation in LIMITS);
    this.note.textContent = `level ${levels}: ${formatNumber(faces)} faces`;
    this.root.hidden = false;
  }

  /** Back to the step's own result, and no slider (another step, an undo, a new model). */
  clear(): void {
    this.step = null;
    this.cache.clear();
    this.root.hidden = true;
    this.setPreview(null);
  }

  private async show(): Promise<void> {
    const step = this.step;
    if (!step) return;
    const level = Number(this.slider.value);
    const limit = this.limit.checked && step.operation in LIMITS;
    if (level === step.levels && !limit) {
      this.setPreview(null);
      this.note.textContent = `level ${level} (the result)`;
      return;
    }
    const key = `${level}${limit ? ':limit' : ''}`;
    let preview = this.cache.get(key);
    if (!preview) {
      const outcome = await this.tasks.run(`level ${level}${limit ? ', limit' : ''}…`, true, async (signal) => {
        const loaded = await this.engine.loadSnapshot(step.input);
        try {
          let arrays = loaded.arrays;
          let faces = loaded.stats.faces;
          if (level > 0) {
            const run = await this.engine.run(
              loaded.model,
              step.operation,
              { ...step.params, levels: level },
              { signal },
            );
            arrays = run.arrays;
            faces = run.stats.faces;
          }
          if (limit) {
            const run = await this.engine.run(
              loaded.model,
              'subdivide.limit',
              { scheme: LIMITS[step.operation] },
              { signal },
            );
            arrays = run.arrays;
          }
          return {
            arrays,
            label: `level ${level}${limit ? ', on the limit surface' : ''}: ${formatNumber(faces)} faces`,
          };
        } finally {
          void this.engine.release(loaded.model).catch(() => undefined);
        }
      });
      if (!outcome.ok || this.step !== step) return;
      preview = outcome.value;
      this.cache.set(key, preview);
    }
    // The slider may have moved on while this level was computed.
    if (key !== `${this.slider.value}${this.limit.checked && step.operation in LIMITS ? ':limit' : ''}`) return;
    this.note.textContent = preview.label;
    this.setPreview(preview);
  }

  private setPreview(preview: Preview | null): void {
    if (preview === this.preview) return;
    this.preview = preview;
    this.changed.emit(preview);
  }
}
