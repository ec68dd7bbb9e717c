// The model being edited and its history: opening models (an undoable step like any other),
// running operations, and moving through the history by exact snapshots. Everything runs as a
// task (progress, cancel) and reports its outcome as a value; the app shows the result.
import { fetchReader } from '../api/polylab';
import type { Engine, LoadedModel, RunResult } from '../engine/engine';
import {
  PolylabError,
  type MeshArrays,
  type MeshStats,
  type Overlay,
  type ParamValues,
  type RunInfo,
} from '../engine/types';
import { formatNumber } from '../shared/format';
import { History, newId, type HistoryEntry } from './history';
import { describeSource, type LabState, type ModelSource, type ViewState } from './state';
import type { Outcome, TaskRunner } from './task_runner';

export interface CurrentModel {
  name: string;
  /** The engine's handle. */
  model: number;
  stats: MeshStats;
  arrays: MeshArrays;
  /** Values of the fields the last run produced, so showing them needs no round trip. */
  fieldValues: Map<string, Float32Array>;
}

function paramText(params: ParamValues): string {
  return Object.entries(params)
    .map(([k, v]) => `${k}=${typeof v === 'number' ? formatNumber(v) : String(v)}`)
    .join(', ');
}

export class Session {
  readonly history = new History();
  current: CurrentModel | null = null;
  /** Counts openings: the views fit a newly opened model and keep the camera otherwise. */
  opening = 0;
  /** Milliseconds the engine took for the last open (reading, parsing, building, arrays). */
  lastOpenMs = 0;

  constructor(
    private engine: Engine,
    private tasks: TaskRunner,
    /** The view settings each new history entry records. */
    private view: () => ViewState,
  ) {}

  /** Opens a model as a new history entry; the entries before it stay (undo goes back). */
  open(source: ModelSource, bytes?: Uint8Array): Promise<Outcome<void>> {
    const name = describeSource(source);
    return this.tasks.run(`Loading ${name}…`, false, async () => {
      const started = performance.now();
      const loaded = await this.load(source, bytes);
      const seconds = (performance.now() - started) / 1000;
      this.lastOpenMs = seconds * 1000;
      const state: LabState = { model: source, steps: [], view: this.view() };
      this.history.push({
        id: newId(),
        kind: 'open',
        label: `open ${name}`,
        detail: source.kind === 'url' ? source.url : '',
        seconds,
        state,
        snapshot: loaded.snapshot!,
        stats: loaded.stats,
      });
      this.opening++;
      this.adopt(name, loaded, new Map());
    });
  }

  /** Loads a model without touching the history (the scene's models use this too). */
  async load(source: ModelSource, bytes?: Uint8Array): Promise<LoadedModel> {
    if (source.kind === 'sample') return this.engine.loadSample(source.name, { snapshot: true });
    if (source.kind === 'url') {
      const fetched = await fetchReader(source.url);
      return this.engine.loadBytes(fetched.bytes, fetched.name, { snapshot: true });
    }
    if (!bytes) throw new PolylabError(`the file '${source.name}' is not available here`, 'input');
    // The engine takes the bytes over: hand it a copy, so the caller can still keep them.
    return this.engine.loadBytes(bytes.slice(), source.name, { snapshot: true });
  }

  /**
   * Runs an operation on the current model and records it in the history. Parameters given as
   * text (a form, a link) are parsed by the core inside the task, so the page shows it at once
   * and a bad value fails like any other input. `references` gives the snapshots of the models
   * the parsed parameters name.
   */
  run(
    operation: string,
    given: ParamValues | Record<string, string>,
    options: {
      label?: string;
      asText?: boolean;
      references?: (params: ParamValues) => Record<string, Uint8Array>;
    } = {},
  ): Promise<Outcome<RunInfo>> {
    const label = options.label ?? `${operation}…`;
    return this.tasks.run(label, true, async (signal, progress) => {
      const current = this.current;
      if (!current) throw new PolylabError('open a model first', 'input');
      const params = options.asText ? await this.engine.parseParams(operation, given, true) : given;
      const result: RunResult = await this.engine.run(current.model, operation, params, {
        signal,
        snapshot: true,
        references: options.references?.(params),
        onProgress: (fraction, stage) => progress(fraction, `${options.label ?? operation}: ${stage}`),
      });
      const before = this.history.current!;
      const state: LabState = {
        ...before.state,
        steps: [...before.state.steps, { op: operation, params }],
        view: this.view(),
      };
      this.history.push({
        id: newId(),
        kind: 'step',
        label: operation,
        detail: paramText(params),
        seconds: result.seconds,
        state,
        snapshot: result.snapshot!,
        stats: result.stats,
        figures: result.figures,
      });
      const info: RunInfo & { overlay: Overlay } = {
        figures: result.figures,
        fields: result.fields,
        dropped_fields: result.dropped_fields,
        seconds: result.seconds,
        trace: result.trace,
        overlay: result.overlay,
      };
      this.adopt(current.name, result, new Map(Object.entries(result.fieldValues)));
      return info;
    });
  }

  undo(): Promise<Outcome<void>> {
    return this.moveTo(this.history.position - 1);
  }

  redo(): Promise<Outcome<void>> {
    return this.moveTo(this.history.position + 1);
  }

  /** Shows history entry `index` by loading its snapshot. */
  async moveTo(index: number): Promise<Outcome<void>> {
    const from = this.history.position;
    if (index === from || index < 0 || index >= this.history.all.length)
      return { ok: false, error: new PolylabError('there is no such step in the history', 'input') };
    const entry = this.history.go(index)!;
    const outcome = await this.showEntry(entry, this.history.opening(from) !== this.history.opening(index));
    if (!outcome.ok) this.history.go(from);
    return outcome;
  }

  /** Replaces the whole history (a restored or imported workspace) and shows its current entry. */
  async replace(entries: HistoryEntry[], position: number): Promise<Outcome<void>> {
    const previous = { entries: [...this.history.all], position: this.history.position };
    this.history.replace(entries, position);
    const outcome = await this.showEntry(this.history.current!, true);
    if (!outcome.ok) this.history.replace(previous.entries, previous.position);
    return outcome;
  }

  private showEntry(entry: HistoryEntry, newOpening: boolean): Promise<Outcome<void>> {
    return this.tasks.run('Restoring…', false, async () => {
      const loaded = await this.engine.loadSnapshot(entry.snapshot);
      if (newOpening) this.opening++;
      this.adopt(describeSource(entry.state.model), loaded, new Map());
    });
  }

  /** Snapshots for the model parameters that name the history ("original", "previous"). */
  historyReference(name: string): Uint8Array | undefined {
    if (name === 'original') return this.history.opening()?.snapshot;
    if (name === 'previous') return this.history.previous()?.snapshot;
    return undefined;
  }

  /** Makes `loaded` the current model and frees the one before it. */
  private adopt(name: string, loaded: LoadedModel, fieldValues: Map<string, Float32Array>): void {
    const previous = this.current;
    this.current = { name, model: loaded.model, stats: loaded.stats, arrays: loaded.arrays, fieldValues };
    // Freed in the background: nothing waits for it.
    if (previous && previous.model !== loaded.model) void this.engine.release(previous.model).catch(() => undefined);
  }
}
