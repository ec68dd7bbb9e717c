// The lab page: binds the toolbar, the panels and the viewer to the engine, keeps the history
// for undo and redo, and mirrors the state in the URL hash. The UI never blocks: every load,
// operation and export runs in the worker, with progress and a Cancel button.
import type { ModelLike, RunCallOptions } from '../api/polylab';
import { fetchReader } from '../api/polylab';
import type { Engine, LoadedModel, RunResult } from '../engine/engine';
import {
  PolylabError,
  type FileFormat,
  type MeshArrays,
  type MeshStats,
  type OperationInfo,
  type ParamValue,
  type RunInfo,
  type SampleInfo,
} from '../engine/types';
import { fieldColors, fieldRange } from '../view/colormap';
import { FieldLegend } from '../view/field_legend';
import { drawFigurePlot } from '../view/figure_plot';
import { UvView } from '../view/uv_view';
import { Viewer } from '../view/viewer';
import { History, type HistoryEntry } from './history';
import { OperationPanel } from './op_panel';
import {
  DEFAULT_VIEW,
  decodeState,
  encodeState,
  LinkError,
  type Colormap,
  type LabState,
  type ModelSource,
  type SceneEntry,
  type ViewState,
} from './state';
import { formatNumber, formatStats } from './stats_format';

function element<T extends HTMLElement>(id: string): T {
  const e = document.getElementById(id);
  if (!e) throw new Error(`the page has no #${id}`);
  return e as T;
}

export interface CurrentModel {
  name: string;
  /** The engine's handle. */
  model: number;
  stats: MeshStats;
  arrays: MeshArrays;
}

function describeSource(source: ModelSource): string {
  return source.kind === 'sample'
    ? source.name
    : source.kind === 'url'
      ? decodeURIComponent(source.url.split('/').pop() || source.url)
      : source.name;
}

function paramText(params: Record<string, ParamValue>): string {
  return Object.entries(params)
    .map(([k, v]) => `${k}=${typeof v === 'number' ? formatNumber(v) : String(v)}`)
    .join(', ');
}

/** A model of the scene beside the edited one. */
interface SceneModel {
  key: string; // the name operations refer to it by, scene:NAME
  source: ModelSource;
  snapshot: Uint8Array;
  arrays: MeshArrays;
  visible: boolean;
  color: number;
  matrix: number[] | null; // its pose relative to the source (row-major 4x4)
}

/** The product a * b of row-major 4x4 matrices. */
function multiply4(a: number[], b: number[]): number[] {
  const out = new Array<number>(16).fill(0);
  for (let r = 0; r < 4; ++r)
    for (let c = 0; c < 4; ++c) for (let k = 0; k < 4; ++k) out[4 * r + c] += a[4 * r + k] * b[4 * k + c];
  return out;
}

const SCENE_COLORS = [0xf0a35e, 0x6ad0a8, 0xd57ad6, 0xe8d25a, 0x7fb2ff];

export class App {
  readonly viewer: Viewer;
  readonly history = new History();
  current: CurrentModel | null = null;
  operations: OperationInfo[] = [];
  samples: SampleInfo[] = [];
  view: ViewState = { ...DEFAULT_VIEW, camera: [] };
  /** Milliseconds from the start of the last load to its first frame on screen. */
  lastLoadMs = 0;
  /** Where that time went: worker (read, parse, build, arrays), scene setup, first frame. */
  lastLoadPhases = { engine: 0, scene: 0, frame: 0 };
  /** Completed loads and runs, so scripts can wait for one. */
  loads = 0;
  runs = 0;
  /** Responsiveness of the last run: the longest gap between progress reports, and the time
   * from a cancel to the model being back in the user's hands (for npm run bench). */
  metrics = { maxProgressGapMs: 0, cancelLatencyMs: 0 };
  private lastProgressAt = 0;
  private cancelledAt = 0;
  private busy = false;
  private abort: AbortController | null = null;
  private panel: OperationPanel;
  private legend: FieldLegend;
  private fieldCache = new Map<string, Float32Array>();
  private writtenHash = '';
  private uvView: UvView;
  private baseModelChoices: string[] = [];
  /** Point pairs being picked in the view (model point, then its place on a scene model). */
  private picking = false;
  private pairs: { from: number[]; to?: number[] }[] = [];
  /** The scene's other models: shown, and offered as references (scene:NAME) to operations. */
  private scene: SceneModel[] = [];

  constructor(private engine: Engine) {
    this.viewer = new Viewer(element('view'));
    this.uvView = new UvView(element<HTMLCanvasElement>('uv-view'));
    this.viewer.onCameraChange = () => {
      this.view.camera = this.viewer.getCamera();
      this.writeHash();
    };
    this.panel = new OperationPanel(element('op-select'), element('op-description'), element('op-params'));
    this.legend = new FieldLegend(
      element('legend'),
      element('legend-title'),
      element('histogram'),
      element('legend-bar'),
      element('legend-lo'),
      element('legend-hi'),
    );
    this.bindToolbar();
    this.bindPanels();
    this.bindDragAndDrop();
    this.bindKeys();
    this.updateHistoryUi();
  }

  async start(defaultSample = 'bunny'): Promise<void> {
    [this.samples, this.operations] = await Promise.all([this.engine.samples(), this.engine.operations()]);
    const select = element<HTMLSelectElement>('sample-select');
    const placeholder = new Option('choose…', '');
    placeholder.disabled = true;
    select.add(placeholder);
    for (const s of this.samples) {
      const option = new Option(s.name, s.name);
      option.title = s.description;
      select.add(option);
    }
    // Every sample can be a reference or a target (registration aligns to point clouds too).
    this.baseModelChoices = ['original', 'previous', ...this.samples.map((s) => `sample:${s.name}`)];
    this.panel.modelChoices = [...this.baseModelChoices];
    element('result-apply').addEventListener('click', () => (element('result-choice').hidden = true));
    element('result-discard').addEventListener('click', () => {
      element('result-choice').hidden = true;
      void this.undo();
    });
    element('pick-pairs').addEventListener('click', () => this.setPicking(!this.picking));
    // A click (not a drag) in the view picks a point while picking pairs.
    let down: { x: number; y: number } | null = null;
    this.viewer.canvas.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY }));
    this.viewer.canvas.addEventListener('pointerup', (e) => {
      if (this.picking && down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 4)
        this.pickAt(e.clientX, e.clientY);
      down = null;
    });
    const sceneFile = element<HTMLInputElement>('scene-file');
    sceneFile.addEventListener('change', () => {
      const file = sceneFile.files?.[0];
      if (file) void this.addSceneModel({ kind: 'file', name: file.name }, true, file);
      sceneFile.value = '';
    });
    const sceneAdd = element<HTMLSelectElement>('scene-add');
    for (const sample of this.samples) sceneAdd.add(new Option(sample.name, sample.name));
    sceneAdd.addEventListener('change', () => {
      const name = sceneAdd.value;
      sceneAdd.value = '';
      if (name) void this.addSceneModel({ kind: 'sample', name });
    });
    this.panel.setOperations(this.operations);
    window.addEventListener('hashchange', () => {
      if (location.hash !== this.writtenHash) void this.openLink(location.hash);
    });
    if (location.hash.length > 1) {
      if (await this.openLink(location.hash)) return;
      // A link that cannot be opened: show the default sample, and keep the message visible.
      const message = element('error').hidden ? '' : (element('error-text').textContent ?? '');
      if (!this.current) await this.openSample(defaultSample);
      if (message) this.showError(new PolylabError(message, 'input'));
      return;
    }
    await this.openSample(defaultSample);
  }

  // --- opening models

  async openSample(name: string): Promise<boolean> {
    return this.open({ kind: 'sample', name }, () => this.load({ kind: 'sample', name }));
  }

  async openFile(file: File): Promise<boolean> {
    return this.open({ kind: 'file', name: file.name }, () => this.load({ kind: 'file', name: file.name }, file));
  }

  async openUrl(url: string): Promise<boolean> {
    return this.open({ kind: 'url', url }, () => this.load({ kind: 'url', url }));
  }

  /** Loads a sample, a URL or a file (given as `file` for the file kind) with its snapshot. */
  private async load(source: ModelSource, file?: File): Promise<LoadedModel> {
    if (source.kind === 'sample') return this.engine.loadSample(source.name, { snapshot: true });
    if (source.kind === 'url') {
      const { bytes, name } = await fetchReader(source.url);
      return this.engine.loadBytes(bytes, name, { snapshot: true });
    }
    return this.engine.loadBytes(new Uint8Array(await file!.arrayBuffer()), file!.name, { snapshot: true });
  }

  private openSource(source: ModelSource): Promise<boolean> {
    if (source.kind === 'sample') return this.openSample(source.name);
    if (source.kind === 'url') return this.openUrl(source.url);
    return Promise.resolve(false);
  }

  /** Loads a model; on failure the current model stays as it was and the message is shown. */
  private async open(source: ModelSource, loader: () => Promise<LoadedModel>): Promise<boolean> {
    const name = describeSource(source);
    return this.task(`Loading ${name}…`, false, async () => {
      const started = performance.now();
      const loaded = await loader();
      const engineDone = performance.now();
      const state: LabState = { model: source, steps: [], view: this.view };
      this.history.reset({
        label: `open ${name}`,
        detail: '',
        seconds: (engineDone - started) / 1000,
        state,
        snapshot: loaded.snapshot!,
        stats: loaded.stats,
      });
      await this.show(name, loaded, false);
      const sampleSelect = element<HTMLSelectElement>('sample-select');
      sampleSelect.value = source.kind === 'sample' ? source.name : '';
      element('result-section').hidden = true;
      const uploaded = performance.now();
      await this.viewer.nextFrame();
      this.lastLoadMs = performance.now() - started;
      this.lastLoadPhases = {
        engine: engineDone - started,
        scene: uploaded - engineDone,
        frame: performance.now() - uploaded,
      };
      this.loads++;
    });
  }

  /** Shows a model the engine holds and releases the one shown before. */
  private async show(name: string, loaded: LoadedModel, keepCamera: boolean): Promise<void> {
    const previous = this.current;
    this.current = { name, model: loaded.model, stats: loaded.stats, arrays: loaded.arrays };
    this.fieldCache.clear();
    if ('fieldValues' in loaded) {
      for (const [k, v] of Object.entries((loaded as RunResult).fieldValues)) this.fieldCache.set(k, v);
    }
    this.viewer.setModel(loaded.arrays, keepCamera);
    this.showUvs(loaded.arrays);
    this.showStats(name, loaded.stats);
    this.updateFieldList();
    await this.applyField();
    await this.applyDirections();
    element('drop-hint').hidden = true;
    // Freed in the background: nothing waits for it.
    if (previous && previous.model !== loaded.model) void this.engine.release(previous.model).catch(() => undefined);
    this.updateHistoryUi();
    this.writeHash();
  }

  // --- operations

  /** Runs an operation on the current model and records it in the history. */
  async runOperation(operation: string, params: Record<string, ParamValue>, label?: string): Promise<RunInfo | null> {
    const current = this.current;
    if (!current) {
      this.showError(new PolylabError('open a model first', 'input'));
      return null;
    }
    let info: RunInfo | null = null;
    const ok = await this.task(label ?? `${operation}…`, true, async (signal) => {
      const references = this.references(operation, params);
      const result = await this.engine.run(current.model, operation, params, {
        signal,
        snapshot: true,
        references,
        onProgress: (fraction, stage) => this.progress(fraction, `${label ?? operation}: ${stage}`),
      });
      const before = this.history.current!;
      const state: LabState = {
        ...before.state,
        steps: [...before.state.steps, { op: operation, params }],
        view: this.view,
      };
      this.history.push({
        label: operation,
        detail: paramText(params),
        seconds: result.seconds,
        state,
        snapshot: result.snapshot!,
        stats: result.stats,
        figures: result.figures,
      });
      // Show the first field an operation produced; a new parametrization shows its UVs.
      if (result.fields.length > 0) this.view.field = result.fields[0].name;
      // (the checker alone: field colours would tint it; the distortion fields stay listed).
      if (operation.startsWith('param.') && result.arrays.uvs.length > 0)
        this.view = { ...this.view, field: '', checker: true, uv: true };
      await this.show(current.name, result, true);
      this.showFigures(operation, result);
      info = {
        figures: result.figures,
        fields: result.fields,
        dropped_fields: result.dropped_fields,
        seconds: result.seconds,
      };
      this.runs++;
    });
    return ok ? info : null;
  }

  /** Snapshots for the model parameters that name steps of the history. */
  private references(operation: string, params: Record<string, ParamValue>): Record<string, Uint8Array> {
    const op = this.operations.find((o) => o.name === operation);
    const out: Record<string, Uint8Array> = {};
    for (const p of op?.params ?? []) {
      if (p.type !== 'model') continue;
      const name = String(params[p.name] ?? '');
      const member = this.scene.find((m) => m.key === name);
      if (member) out[name] = member.snapshot;
      else if (name === 'original') out.original = this.history.all[0].snapshot;
      else if (name === 'previous') {
        const before = this.history.all[this.history.position - 1];
        if (!before) throw new PolylabError(`${operation}: there is no previous step to compare with`, 'input');
        out.previous = before.snapshot;
      }
    }
    return out;
  }

  cancel(): void {
    if (!this.abort) return;
    this.cancelledAt = performance.now();
    this.abort.abort();
  }

  // --- history

  async undo(): Promise<void> {
    if (this.history.canUndo) await this.restore(() => this.history.undo());
  }

  async redo(): Promise<void> {
    if (this.history.canRedo) await this.restore(() => this.history.redo());
  }

  async goTo(index: number): Promise<void> {
    if (index !== this.history.position) await this.restore(() => this.history.go(index));
  }

  private async restore(move: () => HistoryEntry | undefined): Promise<void> {
    if (this.busy) return;
    const from = this.history.position;
    const entry = move();
    if (!entry || !this.current) return;
    const ok = await this.task('Restoring…', false, async () => {
      const loaded = await this.engine.loadSnapshot(entry.snapshot);
      await this.show(this.current!.name, loaded, true);
      element('result-section').hidden = true;
    });
    if (!ok) this.history.go(from);
    this.updateHistoryUi();
  }

  // --- links

  /** The state of the current history entry with the live view settings and the scene. */
  get state(): LabState | null {
    const entry = this.history.current;
    if (!entry) return null;
    const scene: SceneEntry[] = this.scene.map((m) => ({
      model: m.source,
      visible: m.visible,
      ...(m.matrix ? { matrix: m.matrix } : {}),
    }));
    return { ...entry.state, view: { ...this.view }, ...(scene.length > 0 ? { scene } : {}) };
  }

  /** Opens a link: validates all of it first, then loads the model and runs its steps. */
  async openLink(hash: string): Promise<boolean> {
    let state: LabState | null;
    try {
      state = decodeState(hash, this.operations, this.samples);
    } catch (error) {
      this.showError(error instanceof LinkError ? new PolylabError(error.message, 'input') : error);
      return false;
    }
    if (!state) return false;
    this.view = { ...state.view };
    this.applyViewSettings();
    if (!(await this.openSource(state.model))) return false;
    this.clearScene();
    for (const entry of state.scene ?? [])
      if (!(await this.addSceneModel(entry.model, entry.visible, undefined, entry.matrix))) return false;
    for (const [i, step] of state.steps.entries()) {
      const label = `step ${i + 1} of ${state.steps.length}: ${step.op}`;
      if (!(await this.runOperation(step.op, step.params, label))) return false;
    }
    this.view = { ...state.view };
    this.applyViewSettings();
    if (state.view.camera.length === 7) this.viewer.setCamera(state.view.camera);
    await this.applyField();
    await this.applyDirections();
    this.writeHash();
    return true;
  }

  private writeHash(): void {
    const state = this.state;
    if (!state) return;
    const hash = `#${encodeState(state)}`;
    if (hash !== location.hash) history.replaceState(null, '', hash);
    this.writtenHash = location.hash;
  }

  async copyLink(): Promise<string> {
    this.writeHash();
    const link = location.href;
    const text = element<HTMLInputElement>('link-text');
    text.value = link;
    const message = element('link-message');
    const local = this.history.current?.state.model.kind === 'file';
    let copied = false;
    try {
      await navigator.clipboard.writeText(link);
      copied = true;
    } catch {
      // No clipboard permission: the link stays selectable in the field.
    }
    message.textContent = local
      ? 'This model came from a local file, which a link cannot carry; the link opens the file name only.'
      : copied
        ? 'Link copied.'
        : 'Copy this link:';
    element('link-popover').hidden = false;
    text.focus();
    text.select();
    return link;
  }

  // --- fields

  private async applyDirections(): Promise<void> {
    const current = this.current;
    const available = current?.stats.vector_fields.includes('principal_direction_max') ?? false;
    element('directions-row').hidden = !available;
    const hasNormals = (current?.stats.attributes.normals ?? false) || (current?.stats.faces ?? 0) > 0;
    element('normals-row').hidden = !current || !hasNormals;
    if (!current) return this.viewer.showDirections([]);
    const fields: Parameters<Viewer['showDirections']>[0] = [];
    if (available && this.view.directions) {
      const [max, min] = await Promise.all([
        this.engine.vectorField(current.model, 'principal_direction_max'),
        this.engine.vectorField(current.model, 'principal_direction_min'),
      ]);
      const length = 0.8 * current.stats.edge_length.mean;
      fields.push(
        { directions: max, color: 0xff9a3c, length, centred: true },
        { directions: min, color: 0x4fd6ff, length, centred: true },
      );
    }
    if (hasNormals && this.view.normals) {
      const box = current.stats.bbox;
      const length = current.stats.faces > 0 ? 1.5 * current.stats.edge_length.mean : 0.008 * box.diagonal;
      fields.push({ directions: current.arrays.normals, color: 0xb8f06a, length, centred: false });
    }
    this.viewer.showDirections(fields);
  }

  private updateFieldList(): void {
    const select = element<HTMLSelectElement>('field-select');
    const fields = this.current?.stats.fields ?? [];
    select.replaceChildren(new Option('none', ''));
    for (const f of fields) select.add(new Option(`${f.name} (${f.location})`, f.name));
    if (!fields.some((f) => f.name === this.view.field)) this.view.field = '';
    select.value = this.view.field;
  }

  private async applyField(): Promise<void> {
    const current = this.current;
    const info = current?.stats.fields.find((f) => f.name === this.view.field);
    if (!current || !info) {
      this.viewer.showColors(null, 'vertex');
      this.legend.hide();
      return;
    }
    let values = this.fieldCache.get(info.name);
    if (!values) {
      values = await this.engine.field(current.model, info.name);
      this.fieldCache.set(info.name, values);
    }
    const range = fieldRange(values, this.view.clamp);
    this.viewer.showColors(fieldColors(values, range, this.view.colormap), info.location);
    this.legend.show(`${info.name} (${info.location})`, values, range, this.view.colormap, this.view.clamp);
  }

  // --- export and screenshot

  async exportCurrent(format: FileFormat): Promise<void> {
    const current = this.current;
    if (!current) return this.showError(new PolylabError('there is no model to export', 'input'));
    await this.task(`Writing ${format.toUpperCase()}…`, false, async () => {
      const bytes = await this.engine.exportModel(current.model, format, true);
      this.download(
        new Blob([bytes as BlobPart], { type: 'application/octet-stream' }),
        `${this.baseName()}.${format}`,
      );
    });
  }

  screenshot(): void {
    const url = this.viewer.screenshot();
    const link = document.createElement('a');
    link.href = url;
    link.download = `${this.baseName()}.png`;
    document.body.appendChild(link);
    link.click();
    link.remove();
  }

  private baseName(): string {
    return (this.current?.name ?? 'model').replace(/\.[^.]*$/, '') || 'model';
  }

  private download(blob: Blob, name: string): void {
    const url = URL.createObjectURL(blob);
    const link = document.createElement('a');
    link.href = url;
    link.download = name;
    document.body.appendChild(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10_000);
  }

  // --- messages and progress

  showError(error: unknown): void {
    const e = PolylabError.from(error);
    element('error-text').textContent = e.code === 'cancelled' ? 'Cancelled; the model is unchanged.' : e.message;
    element('error').classList.toggle('info', e.code === 'cancelled');
    element('error').hidden = false;
  }

  clearError(): void {
    element('error').hidden = true;
    element('error-text').textContent = '';
  }

  /**
   * Runs one job at a time with the progress bar shown (and Cancel when it can be cancelled).
   * Returns false if it failed or was cancelled; the message is shown.
   */
  private async task(
    text: string,
    cancellable: boolean,
    job: (signal: AbortSignal) => Promise<void>,
  ): Promise<boolean> {
    if (this.busy) {
      this.showError(new PolylabError('please wait: the previous job is still running', 'input'));
      return false;
    }
    this.busy = true;
    this.clearError();
    this.abort = new AbortController();
    this.metrics = { maxProgressGapMs: 0, cancelLatencyMs: 0 };
    this.lastProgressAt = performance.now();
    this.cancelledAt = 0;
    element('progress').hidden = false;
    element('cancel').hidden = !cancellable;
    this.progress(null, text);
    this.setControlsEnabled(false);
    try {
      await job(this.abort.signal);
      return true;
    } catch (error) {
      this.showError(error);
      return false;
    } finally {
      if (this.cancelledAt) this.metrics.cancelLatencyMs = performance.now() - this.cancelledAt;
      this.busy = false;
      this.abort = null;
      element('progress').hidden = true;
      this.setControlsEnabled(true);
      this.updateHistoryUi();
    }
  }

  private progress(fraction: number | null, text: string): void {
    const now = performance.now();
    if (fraction !== null)
      this.metrics.maxProgressGapMs = Math.max(this.metrics.maxProgressGapMs, now - this.lastProgressAt);
    this.lastProgressAt = now;
    const bar = element<HTMLProgressElement>('progress-bar');
    if (fraction === null) bar.removeAttribute('value');
    else bar.value = fraction;
    element('progress-text').textContent = text;
  }

  private setControlsEnabled(enabled: boolean): void {
    for (const id of ['op-run', 'file-input', 'sample-select', 'export'])
      element<HTMLButtonElement>(id).disabled = !enabled;
  }

  // --- panels

  private showStats(name: string, stats: MeshStats): void {
    element('model-name').textContent = name;
    const rows = formatStats(stats);
    for (const [testid, text] of Object.entries(rows.fields)) {
      const cell = document.querySelector<HTMLElement>(`[data-testid="${testid}"]`);
      if (cell) cell.textContent = text;
    }
    element('stats-note').textContent = rows.note;
    element('point-size-label').hidden = !stats.point_cloud;
  }

  private showFigures(operation: string, result: RunInfo): void {
    element('result-section').hidden = false;
    element('result-title').textContent = `${operation} · ${formatNumber(Number(result.seconds.toPrecision(3)))} s`;
    const list = element('figures');
    list.replaceChildren();
    for (const [key, value] of Object.entries(result.figures)) {
      const dt = document.createElement('dt');
      dt.textContent = key.replace(/_/g, ' ');
      const dd = document.createElement('dd');
      dd.dataset.figure = key;
      if (typeof value === 'number') dd.textContent = formatNumber(value);
      else if (Array.isArray(value))
        dd.textContent = value.map((v) => (typeof v === 'number' ? formatNumber(v) : JSON.stringify(v))).join(', ');
      else if (value && typeof value === 'object') {
        const o = value as Record<string, unknown>;
        dd.textContent =
          'min' in o
            ? `${formatNumber(Number(o.min))} … ${formatNumber(Number(o.max))} (median ${formatNumber(Number(o.median))})`
            : JSON.stringify(o);
      } else dd.textContent = String(value);
      // Sentences (advice, warnings) read across the panel, under their name.
      const long = typeof value === 'string' && value.length > 24;
      dt.classList.toggle('wide', long);
      dd.classList.toggle('wide', long);
      list.append(dt, dd);
    }
    // An alignment is offered to keep or to throw away (the latter is an undo).
    element('result-choice').hidden = !operation.startsWith('register.');
    // Per-iteration figures (ICP's RMS) are drawn as a convergence plot.
    const plot = element<HTMLCanvasElement>('figure-plot');
    const series = Object.entries(result.figures).find(
      ([key, v]) => key.endsWith('_per_iteration') && Array.isArray(v) && v.length > 1,
    );
    plot.hidden = !series;
    if (series) drawFigurePlot(plot, series[0].replace(/_/g, ' '), (series[1] as unknown[]).map(Number));
  }

  private updateHistoryUi(): void {
    element<HTMLButtonElement>('undo').disabled = this.busy || !this.history.canUndo;
    element<HTMLButtonElement>('redo').disabled = this.busy || !this.history.canRedo;
    const list = element('history');
    list.replaceChildren();
    this.history.all.forEach((entry, i) => {
      const item = document.createElement('li');
      item.classList.toggle('current', i === this.history.position);
      item.classList.toggle('undone', i > this.history.position);
      const button = document.createElement('button');
      button.type = 'button';
      const title = document.createElement('span');
      title.className = 'history-label';
      title.textContent = entry.label;
      const time = document.createElement('span');
      time.className = 'history-time';
      time.textContent = `${formatNumber(Number(entry.seconds.toPrecision(2)))} s`;
      button.append(title, time);
      if (entry.detail) {
        const detail = document.createElement('small');
        detail.textContent = entry.detail;
        button.append(detail);
      }
      button.addEventListener('click', () => void this.goTo(i));
      item.appendChild(button);
      list.appendChild(item);
    });
  }

  private applyViewSettings(): void {
    element<HTMLSelectElement>('shading-select').value = this.view.shading;
    element<HTMLInputElement>('wireframe-toggle').checked = this.view.wireframe;
    element<HTMLInputElement>('point-size').value = String(this.view.pointSize);
    element<HTMLSelectElement>('colormap-select').value = this.view.colormap;
    element<HTMLInputElement>('field-clamp').value = String(this.view.clamp);
    element<HTMLInputElement>('directions-toggle').checked = this.view.directions;
    element<HTMLInputElement>('normals-toggle').checked = this.view.normals;
    element<HTMLInputElement>('checker-toggle').checked = this.view.checker;
    element<HTMLInputElement>('uv-toggle').checked = this.view.uv;
    this.viewer.apply({
      shading: this.view.shading,
      wireframe: this.view.wireframe,
      pointSize: this.view.pointSize,
      checker: this.view.checker,
    });
    element('uv-panel').hidden = !(this.view.uv && this.viewer.hasUvs);
  }

  private setView(change: Partial<ViewState>): void {
    this.view = { ...this.view, ...change };
    this.applyViewSettings();
    this.writeHash();
  }

  private bindToolbar(): void {
    const fileInput = element<HTMLInputElement>('file-input');
    fileInput.addEventListener('change', () => {
      const file = fileInput.files?.[0];
      if (file) void this.openFile(file);
      fileInput.value = '';
    });
    const samples = element<HTMLSelectElement>('sample-select');
    samples.addEventListener('change', () => {
      if (samples.value) void this.openSample(samples.value);
    });
    const shading = element<HTMLSelectElement>('shading-select');
    shading.addEventListener('change', () => this.setView({ shading: shading.value === 'flat' ? 'flat' : 'smooth' }));
    const wire = element<HTMLInputElement>('wireframe-toggle');
    wire.addEventListener('change', () => this.setView({ wireframe: wire.checked }));
    const checker = element<HTMLInputElement>('checker-toggle');
    checker.addEventListener('change', () => this.setView({ checker: checker.checked }));
    const uv = element<HTMLInputElement>('uv-toggle');
    uv.addEventListener('change', () => this.setView({ uv: uv.checked }));
    const pointSize = element<HTMLInputElement>('point-size');
    pointSize.addEventListener('input', () => this.setView({ pointSize: Number(pointSize.value) }));
    element('fit-view').addEventListener('click', () => this.viewer.fitView());
    element('screenshot').addEventListener('click', () => this.screenshot());
    const format = element<HTMLSelectElement>('export-format');
    element('export').addEventListener('click', () => void this.exportCurrent(format.value as FileFormat));
    element('copy-link').addEventListener('click', () => void this.copyLink());
    element('link-close').addEventListener('click', () => (element('link-popover').hidden = true));
    element('error-close').addEventListener('click', () => this.clearError());
    element('cancel').addEventListener('click', () => this.cancel());
  }

  private bindPanels(): void {
    element('op-run').addEventListener('click', () => {
      const op = this.panel.selected;
      if (!op) return;
      let params: Record<string, ParamValue>;
      try {
        params = this.panel.values();
      } catch (error) {
        return this.showError(new PolylabError((error as Error).message, 'input'));
      }
      void this.runOperation(op.name, params);
    });
    element('undo').addEventListener('click', () => void this.undo());
    element('redo').addEventListener('click', () => void this.redo());
    const field = element<HTMLSelectElement>('field-select');
    field.addEventListener('change', () => {
      this.view.field = field.value;
      void this.applyField().then(() => this.writeHash());
    });
    const colormap = element<HTMLSelectElement>('colormap-select');
    colormap.addEventListener('change', () => {
      this.view.colormap = colormap.value as Colormap;
      void this.applyField().then(() => this.writeHash());
    });
    const directions = element<HTMLInputElement>('directions-toggle');
    directions.addEventListener('change', () => {
      this.view.directions = directions.checked;
      void this.applyDirections().then(() => this.writeHash());
    });
    const normals = element<HTMLInputElement>('normals-toggle');
    normals.addEventListener('change', () => {
      this.view.normals = normals.checked;
      void this.applyDirections().then(() => this.writeHash());
    });
    const clamp = element<HTMLInputElement>('field-clamp');
    clamp.addEventListener('change', () => {
      const v = Number(clamp.value);
      this.view.clamp = Number.isFinite(v) ? Math.min(25, Math.max(0, v)) : DEFAULT_VIEW.clamp;
      clamp.value = String(this.view.clamp);
      void this.applyField().then(() => this.writeHash());
    });
  }

  private bindDragAndDrop(): void {
    const view = element('view');
    view.addEventListener('dragover', (event) => {
      event.preventDefault();
      view.classList.add('dragging');
    });
    view.addEventListener('dragleave', () => view.classList.remove('dragging'));
    view.addEventListener('drop', (event) => {
      event.preventDefault();
      view.classList.remove('dragging');
      const file = event.dataTransfer?.files[0];
      if (file) void this.openFile(file);
    });
  }

  private bindKeys(): void {
    window.addEventListener('keydown', (event) => {
      const target = event.target as HTMLElement | null;
      const typing =
        target && (target.tagName === 'INPUT' || target.tagName === 'SELECT' || target.tagName === 'TEXTAREA');
      const mod = event.ctrlKey || event.metaKey;
      const key = event.key.toLowerCase();
      if (mod && key === 'z' && !typing) {
        event.preventDefault();
        void (event.shiftKey ? this.redo() : this.undo());
        return;
      }
      if (mod && key === 'y' && !typing) {
        event.preventDefault();
        void this.redo();
        return;
      }
      if (mod && key === 'o') {
        event.preventDefault();
        element<HTMLInputElement>('file-input').click();
        return;
      }
      if (event.key === 'Escape' && this.busy) this.cancel();
      if (typing || mod || event.altKey) return;
      if (key === 'f') this.viewer.fitView();
      if (key === 'w') {
        const wire = element<HTMLInputElement>('wireframe-toggle');
        wire.checked = !wire.checked;
        this.setView({ wireframe: wire.checked });
      }
      if (key === 'c' && this.viewer.hasUvs) this.setView({ checker: !this.view.checker });
      if (key === 'n' && !element('normals-row').hidden) {
        this.view.normals = !this.view.normals;
        element<HTMLInputElement>('normals-toggle').checked = this.view.normals;
        void this.applyDirections().then(() => this.writeHash());
      }
      if (key === 'u' && this.viewer.hasUvs) this.setView({ uv: !this.view.uv });
    });
  }

  // --- scene

  /** Adds a model to the scene (a sample, a URL or a file); it stays there until removed. */
  async addSceneModel(source: ModelSource, visible = true, file?: File, matrix?: number[]): Promise<boolean> {
    if (source.kind === 'file' && !file) return false;
    const base = source.kind === 'sample' ? source.name : describeSource(source);
    let key = `scene:${base}`;
    for (let n = 2; this.scene.some((m) => m.key === key); ++n) key = `scene:${base}-${n}`;
    return this.task(`adding ${base} to the scene…`, false, async () => {
      let loaded = await this.load(source, file);
      if (matrix) {
        // a pose from a link
        const placed = await this.engine.run(
          loaded.model,
          'mesh.transform',
          { matrix: matrix.join(' ') },
          { snapshot: true },
        );
        loaded = { ...loaded, arrays: placed.arrays, snapshot: placed.snapshot, stats: placed.stats };
      }
      // The snapshot is all the scene keeps of it in the engine.
      void this.engine.release(loaded.model).catch(() => undefined);
      this.scene.push({
        key,
        source,
        snapshot: loaded.snapshot!,
        arrays: loaded.arrays,
        visible,
        color: SCENE_COLORS[this.scene.length % SCENE_COLORS.length],
        matrix: matrix ?? null,
      });
      this.updateScene();
    });
  }

  /** Moves a scene model onto the edited one (coarse alignment, then point-to-plane ICP). */
  async alignSceneModel(key: string): Promise<boolean> {
    const member = this.scene.find((m) => m.key === key);
    const current = this.history.current;
    if (!member || !current) return false;
    return this.task(`aligning ${key} to the model…`, true, async (signal) => {
      const loaded = await this.engine.loadSnapshot(member.snapshot);
      try {
        const result = await this.engine.run(
          loaded.model,
          'register.icp',
          { target: 'current', init: 'coarse' },
          {
            signal,
            snapshot: true,
            references: { current: current.snapshot },
            onProgress: (fraction, stage) => this.progress(fraction, `aligning ${key}: ${stage}`),
          },
        );
        const t = result.figures.transform as number[];
        member.matrix = multiply4(t, member.matrix ?? [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
        member.snapshot = result.snapshot!;
        member.arrays = result.arrays;
        this.showFigures(`register.icp of ${key}`, result);
        element('result-choice').hidden = true; // undo does not reach the scene: no discard
      } finally {
        void this.engine.release(loaded.model).catch(() => undefined);
      }
      this.updateScene();
    });
  }

  removeSceneModel(key: string): void {
    this.scene = this.scene.filter((m) => m.key !== key);
    this.updateScene();
  }

  /** Starts or stops picking point pairs in the 3D view. */
  setPicking(on: boolean): void {
    this.picking = on && this.scene.some((m) => m.visible);
    this.pairs = [];
    const button = element('pick-pairs');
    button.setAttribute('aria-pressed', String(this.picking));
    button.classList.toggle('active', this.picking);
    this.updatePairs();
  }

  private pickAt(clientX: number, clientY: number): void {
    const open = this.pairs.length > 0 && !this.pairs[this.pairs.length - 1].to;
    const point = this.viewer.pick(clientX, clientY, open ? 'scene' : 'model');
    if (!point) return;
    if (open) this.pairs[this.pairs.length - 1].to = point;
    else this.pairs.push({ from: point });
    this.updatePairs();
  }

  // The markers, the note, and (with three or more pairs) register.pairs ready to run.
  private updatePairs(): void {
    const size = 0.006 * (this.current?.stats.bbox.diagonal ?? 1);
    this.viewer.setPairMarkers(this.picking ? this.pairs : [], size);
    const complete = this.pairs.filter((p) => p.to);
    const open = this.pairs.length > complete.length;
    element('pick-note').textContent = !this.picking
      ? ''
      : open
        ? 'now click where it belongs on a scene model'
        : complete.length < 3
          ? `click a point on the model (${complete.length} of 3 pairs)`
          : `${complete.length} pairs: Run aligns them`;
    if (this.picking && complete.length >= 3) {
      const text = complete
        .map(
          (p) => `${p.from.map((x) => x.toPrecision(7)).join(' ')} > ${p.to!.map((x) => x.toPrecision(7)).join(' ')}`,
        )
        .join('; ');
      this.panel.show('register.pairs', { pairs: text });
    }
  }

  private clearScene(): void {
    this.scene = [];
    this.updateScene();
  }

  private updateScene(): void {
    this.viewer.setScene(this.scene.map((m) => ({ arrays: m.arrays, color: m.color, visible: m.visible })));
    const list = element('scene-list');
    list.replaceChildren();
    for (const m of this.scene) {
      const item = document.createElement('li');
      item.dataset.key = m.key;
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = `#${m.color.toString(16).padStart(6, '0')}`;
      const visible = document.createElement('input');
      visible.type = 'checkbox';
      visible.checked = m.visible;
      visible.dataset.testid = 'scene-visible';
      visible.title = 'Show this model';
      visible.addEventListener('change', () => {
        m.visible = visible.checked;
        this.updateScene();
      });
      const name = document.createElement('span');
      name.className = 'name';
      name.textContent = m.key.slice('scene:'.length);
      const remove = document.createElement('button');
      remove.type = 'button';
      remove.textContent = '×';
      remove.title = 'Remove from the scene';
      remove.dataset.testid = 'scene-remove';
      remove.addEventListener('click', () => this.removeSceneModel(m.key));
      const align = document.createElement('button');
      align.type = 'button';
      align.textContent = 'Align';
      align.title = 'Move this model onto the edited one (coarse alignment, then ICP)';
      align.dataset.testid = 'scene-align';
      align.addEventListener('click', () => void this.alignSceneModel(m.key));
      item.append(visible, swatch, name, align, remove);
      list.appendChild(item);
    }
    this.panel.modelChoices = [...this.scene.map((m) => m.key), ...this.baseModelChoices];
    this.panel.refresh();
    element('pick-row').hidden = this.scene.length === 0;
    if (this.picking && !this.scene.some((m) => m.visible)) this.setPicking(false);
    this.writeHash();
  }

  /** Fills the UV layout panel and enables the UV toggles when the model has UVs. */
  private showUvs(arrays: MeshArrays): void {
    const has = arrays.uvs.length > 0;
    // The UV toggles only show for models with UVs.
    for (const id of ['checker-toggle', 'uv-toggle']) {
      const toggle = element<HTMLInputElement>(id);
      toggle.disabled = !has;
      toggle.parentElement!.hidden = !has;
    }
    element('uv-panel').hidden = !(has && this.view.uv);
    const flipped = this.uvView.setModel(has ? arrays : null);
    const seams = arrays.seams.length / 2;
    element('uv-note').textContent = has
      ? `${formatNumber(arrays.uvs.length / 6)} triangles · ${formatNumber(seams)} seam edges` +
        (flipped > 0 ? ` · ${formatNumber(flipped)} flipped` : '')
      : '';
    this.applyViewSettings();
  }

  /** The current model for the console API (window.polylab.current). */
  currentModel(): ModelLike | null {
    const current = this.current;
    if (!current) return null;
    const engine = this.engine;
    return {
      name: current.name,
      stats: () => this.current!.stats,
      run: async (operation: string, params: Record<string, ParamValue> = {}, _options?: RunCallOptions) => {
        const op = this.operations.find((o) => o.name === operation);
        if (!op) throw new PolylabError(`unknown operation '${operation}'`, 'input');
        const info = await this.runOperation(operation, params);
        if (!info) throw new PolylabError(element('error-text').textContent || 'the operation failed', 'input');
        return info;
      },
      toArrays: () => this.current!.arrays,
      field: (name: string) => engine.field(this.current!.model, name),
      vectorField: (name: string) => engine.vectorField(this.current!.model, name),
      export: (format: FileFormat, options: { binary?: boolean } = {}) =>
        engine.exportModel(this.current!.model, format, options.binary ?? true),
    };
  }
}
