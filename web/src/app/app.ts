// The lab page's composition root: it makes the panels, the views and the session, and wires
// them together. What each part does lives in its module; here is only who tells whom. The
// display the views draw is derived from the session, the view settings, the field panel, the
// scene and the last result (refresh), and every change is written to the URL hash and saved
// in the browser's workspace store.
import type { ModelLike } from '../api/polylab';
import type { Engine, RunResult } from '../engine/engine';
import {
  PolylabError,
  type CurveRequest,
  type PlanarRequest,
  type FileFormat,
  type OperationInfo,
  type ParamValues,
  type RunInfo,
  type SampleInfo,
} from '../engine/types';
import { builtinViews } from '../view/builtin_views';
import type { DirectionOverlay, Display, PointPair } from '../view/display';
import type { ModelView } from '../view/model_view';
import { deepestLevel } from '../view/overlay_lines';
import { ViewHost } from '../view/view_host';
import { element } from './dom';
import { ExportPanel } from './export_panel';
import { FieldPanel } from './field_panel';
import { Help } from './help';
import { HistoryPanel } from './history_panel';
import { bindKeys, shortcuts } from './keys';
import { Layout } from './layout';
import { LevelsPanel } from './levels_panel';
import { fetchReader, PolylabApi } from '../api/polylab';
import { BenchPage } from './bench/bench_page';
import { CourseMode } from './course/course_mode';
import { PipelinePanel } from './pipeline_panel';
import { TracePanel } from './trace_panel';
import { movesText, NetEditor, parseMoves, type Moves } from './net_editor';
import { Links } from './links';
import { Notices } from './notices';
import { OperationPanel } from './op_panel';
import { Opening } from './opening';
import { Picking } from './picking';
import { ResultPanel } from './result_panel';
import { ScenePanel } from './scene_panel';
import { Session, type CurrentModel } from './session';
import { encodeState, type LabState, type ModelSource, type SceneEntry, type ViewState } from './state';
import { StatsPanel } from './stats_panel';
import { TaskRunner, type Outcome } from './task_runner';
import { ViewControls } from './view_controls';
import { ViewStateModel } from './view_state';
import { Persistence } from './workspace/persistence';
import type { WorkspaceStore } from './workspace/store';
import type { Workspace } from './workspace/workspace';

const NO_PAIRS: PointPair[] = [];
const NO_OVERLAYS: DirectionOverlay[] = [];

/** The state's model, steps and scene as text: two states with the same text are the same work. */
function workText(state: LabState): string {
  return encodeState({ ...state, view: { ...state.view, camera: [] } }).replace(/&view=.*$/, '');
}

export class App {
  readonly notices = new Notices();
  readonly tasks = new TaskRunner(this.notices);
  readonly view = new ViewStateModel();
  readonly session: Session;
  readonly layout = new Layout();
  operations: OperationInfo[] = [];
  samples: SampleInfo[] = [];
  /** Completed loads and runs, so scripts can wait for one. */
  loads = 0;
  runs = 0;
  /** Milliseconds from the start of the last open to its first frame on screen, and where they
   * went: worker (read, parse, build, arrays), scene setup, first frame. */
  lastLoadMs = 0;
  lastLoadPhases = { engine: 0, scene: 0, frame: 0 };
  private views: ViewHost;
  private model: ModelView;
  private operationPanel: OperationPanel;
  private fields: FieldPanel;
  private stats = new StatsPanel();
  private historyPanel: HistoryPanel;
  private result: ResultPanel;
  private levels: LevelsPanel;
  private trace: TracePanel;
  private course: CourseMode;
  private bench: BenchPage;
  /** Public for scripts and tests that drag control points. */
  readonly netEditor: NetEditor;
  private scene: ScenePanel;
  private picking: Picking;
  private viewControls: ViewControls;
  private links!: Links;
  private help!: Help;
  private persistence: Persistence;
  private opening: Opening;

  constructor(
    private engine: Engine,
    store: WorkspaceStore | null,
  ) {
    this.session = new Session(engine, this.tasks, () => this.view.value);
    const services = {
      curve: (request: CurveRequest) => engine.curve(request),
      curveChanged: (spec: string) => this.view.set({ curve: spec }),
      planar: (request: PlanarRequest) => engine.planar(request),
      sitesChanged: (spec: string) => this.view.set({ sites: spec }),
    };
    this.views = new ViewHost(builtinViews(services), {
      main: element('views'),
      result: element('result-views'),
      fields: element('field-views'),
    });
    this.model = this.views.get<ModelView>('model');
    this.model.viewer.onCameraChange = () => this.view.set({ camera: this.model.viewer.getCamera() });
    this.operationPanel = new OperationPanel(
      element('op-select'),
      element('op-description'),
      element('op-reference'),
      element('op-params'),
    );
    this.fields = new FieldPanel(engine, this.view);
    this.viewControls = new ViewControls(this.view, () => this.model.viewer.fitView());
    this.historyPanel = new HistoryPanel(this.session.history, {
      undo: () => void this.moveTo(this.session.history.position - 1),
      redo: () => void this.moveTo(this.session.history.position + 1),
      go: (index) => void this.moveTo(index),
    });
    this.result = new ResultPanel(
      () => void this.moveTo(this.session.history.position - 1),
      () => this.refresh(),
    );
    this.levels = new LevelsPanel(engine, this.tasks);
    this.levels.changed.subscribe(() => this.refresh());
    this.trace = new TracePanel(engine);
    this.trace.changed.subscribe(() => this.refresh());
    this.netEditor = new NetEditor(engine, this.model.viewer, (moves) => this.editNet(moves));
    this.netEditor.changed.subscribe(() => this.refresh());
    this.scene = new ScenePanel(engine, this.session, this.tasks, {
      fileBytes: (source) => this.opening.fileBytes(source),
      fileSource: (file) => this.opening.fileSource(file),
      showAlignment: (key, result) => this.showResult(`register.icp of ${key}`, result, false),
      showError: (error) => this.notices.error(error),
    });
    this.picking = new Picking(this.model.viewer.canvas, {
      pick: (x, y, on) => this.pick(x, y, on),
      hasVisibleScene: () => this.scene.models.some((m) => m.visible),
      offer: (pairs) => {
        this.operationPanel.show('register.pairs', { pairs });
        this.layout.reveal('panel-operation');
      },
    });
    new ExportPanel(engine, this.session, this.tasks, {
      screenshot: () => this.model.viewer.screenshot(),
      workspaceFile: () => this.opening.workspaceFile(),
    });
    this.persistence = new Persistence(store, () => this.workspace());
    this.opening = new Opening(this.persistence, this.session.history, this.notices, {
      open: (source, bytes) => this.open(source, bytes),
      restore: (workspace) => this.restoreWorkspace(workspace),
      workspace: () => this.workspace(),
      openExercise: (name, text) => this.course.openText(name, text),
    });
    this.course = new CourseMode(this.notices, {
      openPipeline: (pipeline) => {
        this.course.close();
        location.hash = pipeline.startsWith('#') ? pipeline : `#${pipeline}`;
      },
      // Back to the lab: the link says the lab's state again.
      closed: () => this.changed(),
    });
    // The benchmark runs its own models on the same worker, through the scripting API.
    this.bench = new BenchPage(new PolylabApi(() => engine, fetchReader), { closed: () => this.changed() });

    this.view.changed.subscribe(() => this.changed());
    this.fields.changed.subscribe(() => this.refresh());
    this.picking.changed.subscribe(() => this.refresh());
    this.scene.changed.subscribe(() => {
      this.picking.sceneChanged();
      this.updateModelChoices();
      this.changed();
    });
    this.tasks.busyChanged.subscribe((busy) => {
      for (const id of ['op-run', 'file-input', 'sample-select', 'export', 'export-workspace'])
        element<HTMLButtonElement>(id).disabled = busy;
      this.historyPanel.show(busy);
    });
    element('op-run').addEventListener('click', () => void this.runFromPanel());
    element('op-help').addEventListener('click', () => this.help.showOperations(this.operationPanel.selected?.name));
    element('copy-link').addEventListener('click', () => void this.links.copy(this.state));
    new PipelinePanel(
      () => this.state,
      () => this.operations,
    );
    this.refresh();
  }

  /** Loads what the page needs, then brings back this tab's workspace, opens the link in the
   * address, or shows the default sample. */
  async start(defaultSample = 'bunny'): Promise<void> {
    [this.samples, this.operations] = await Promise.all([this.engine.samples(), this.engine.operations()]);
    const sampleSelect = element<HTMLSelectElement>('sample-select');
    const placeholder = new Option('choose…', '');
    placeholder.disabled = true;
    sampleSelect.replaceChildren(placeholder);
    for (const s of this.samples) {
      const option = new Option(s.name, s.name);
      option.title = s.description;
      sampleSelect.add(option);
    }
    this.scene.setSamples(this.samples);
    this.operationPanel.setOperations(this.operations);
    this.updateModelChoices();
    const table = shortcuts({
      undo: () => void this.moveTo(this.session.history.position - 1),
      redo: () => void this.moveTo(this.session.history.position + 1),
      open: () => element('file-input').click(),
      cancel: () => this.tasks.cancel(),
      fit: () => this.model.viewer.fitView(),
      toggleWireframe: () => this.view.set({ wireframe: !this.view.value.wireframe }),
      toggleChecker: () => this.model.viewer.hasUvs && this.view.set({ checker: !this.view.value.checker }),
      toggleUvs: () => this.model.viewer.hasUvs && this.view.set({ uv: !this.view.value.uv }),
      toggleNormals: () => this.fields.toggleNormals(),
      help: () => this.help.showShortcuts(),
      operations: () => this.help.showOperations(this.operationPanel.selected?.name),
    });
    this.help = new Help(this.operations, table);
    element('shortcuts-button').addEventListener('click', () => this.help.showShortcuts());
    bindKeys(table);
    this.links = new Links(this.engine, this.samples, {
      open: (source, bytes) => this.open(source, bytes),
      fileBytes: (source) => this.opening.fileBytes(source),
      setScene: (entries) => this.setScene(entries),
      run: (operation, params, label) => this.run(operation, params, { label }),
      setView: (view) => this.setView(view),
      showError: (error) => this.notices.error(error),
      showInfo: (message) => this.notices.info(message),
    });
    this.opening.links = this.links;
    window.addEventListener('hashchange', () => {
      const exercise = CourseMode.address(location.hash);
      const bench = BenchPage.address(location.hash);
      if (exercise) void this.course.openAddress(exercise);
      else if (bench) this.bench.show(bench);
      else if (!this.links.isCurrent(location.hash)) void this.links.open(location.hash);
    });
    // An exercise link opens the exercise over the lab, which starts as it would without it.
    const exercise = CourseMode.address(location.hash);
    if (exercise) {
      history.replaceState(null, '', location.pathname + location.search);
      void this.course.openAddress(exercise).then((ok) => {
        if (ok) history.replaceState(null, '', `#exercise=${encodeURIComponent(exercise)}`);
      });
    }

    // So does the benchmark's, whose link stays: it is no lab state.
    const bench = BenchPage.address(location.hash);
    if (bench) this.bench.show(bench);

    const saved = await this.persistence.load();
    const restored = saved ? await this.restoreWorkspace(saved) : false;
    const hash = location.hash.length > 1 && !bench ? location.hash : '';
    if (hash && restored) {
      // A reload shows the workspace as it was; a different link opens after it (undo goes back).
      const linked = await this.links.decode(hash).catch(() => null);
      if (linked && workText(linked) === workText(this.state!)) return this.setView(linked.view);
    }
    if (hash && (await this.links.open(hash))) return;
    if (!this.session.current) {
      // Nothing to show (or a link that cannot be opened): the default sample, and the link's
      // message stays visible.
      const message = this.notices.message;
      await this.open({ kind: 'sample', name: defaultSample });
      if (message) this.notices.info(message);
    }
  }

  // --- the edited model

  /** Opens a model as a new history entry. */
  async open(source: ModelSource, bytes?: Uint8Array): Promise<Outcome<void>> {
    const started = performance.now();
    const outcome = await this.session.open(source, bytes);
    if (!outcome.ok) return outcome;
    const engineDone = performance.now();
    this.result.hide();
    this.levels.clear();
    this.trace.clear();
    this.netEditor.clear();
    this.view.set({ camera: [] });
    await this.showCurrent();
    element<HTMLSelectElement>('sample-select').value = source.kind === 'sample' ? source.name : '';
    const shown = performance.now();
    await this.model.viewer.nextFrame();
    this.lastLoadMs = performance.now() - started;
    this.lastLoadPhases = { engine: engineDone - started, scene: shown - engineDone, frame: performance.now() - shown };
    this.loads++;
    return outcome;
  }

  /**
   * Runs an operation on the edited model: parameters as values, or as text (`asText`) for the
   * core to parse. Model parameters name the scene's models or the history's.
   */
  async run(
    operation: string,
    params: ParamValues | Record<string, string>,
    options: { label?: string; asText?: boolean } = {},
  ): Promise<Outcome<RunInfo>> {
    const outcome = await this.session.run(operation, params, {
      ...options,
      references: (values) => this.references(operation, values),
    });
    if (!outcome.ok) return outcome;
    const info = outcome.value;
    // Show the first field the operation made; a parametrization shows its checker and layout.
    let field: string | undefined = info.fields[0]?.name;
    if (operation.startsWith('param.') && (this.session.current?.arrays.uvs.length ?? 0) > 0) {
      field = '';
      this.view.set({ checker: true, uv: true });
    }
    await this.showCurrent(field);
    this.showResult(operation, info, operation.startsWith('register.'));
    const step = this.session.history.current?.state.steps.at(-1);
    const input = this.session.history.previous()?.snapshot;
    this.levels.offer(operation, step?.params ?? {}, input, this.session.current?.stats.faces ?? 0);
    if (this.session.current) this.trace.offer(this.session.current.model, info.trace);
    await this.netEditor.offer(operation, step?.params ?? {}, input);
    this.runs++;
    return outcome;
  }

  /** Goes to a history entry (undo, redo, a click in the list). */
  async moveTo(index: number): Promise<Outcome<void>> {
    if (this.tasks.busy || index < 0 || index >= this.session.history.all.length)
      return { ok: false, error: new PolylabError('there is no such step in the history', 'input') };
    const outcome = await this.session.moveTo(index);
    if (outcome.ok) {
      this.result.hide();
      this.levels.clear();
      this.trace.clear();
      this.netEditor.clear();
      await this.showCurrent();
    }
    return outcome;
  }

  /**
   * Records control points dragged in the net editor: the spline.surface step is run again on
   * the net moved by a mesh.move_vertices step (one step for all the moves: those of a
   * move_vertices step just before are merged in).
   */
  private async editNet(moves: Moves): Promise<void> {
    const history = this.session.history;
    const steps = history.current?.state.steps ?? [];
    const surface = steps.at(-1);
    if (!surface || surface.op !== 'spline.surface') return;
    const before = history.all[history.position - 1];
    const earlier = steps.at(-2);
    let back = 1,
      merged = moves;
    if (earlier?.op === 'mesh.move_vertices' && before?.kind === 'step' && before.label === 'mesh.move_vertices') {
      merged = new Map([...parseMoves(String(earlier.params.moves)), ...moves]);
      back = 2;
    }
    if (!(await this.moveTo(history.position - back)).ok) return;
    if (!(await this.run('mesh.move_vertices', { moves: movesText(merged) })).ok) return;
    await this.run('spline.surface', surface.params);
  }

  /** Runs what the operation panel shows (its text checked by the core's parser). */
  private async runFromPanel(): Promise<void> {
    const op = this.operationPanel.selected;
    if (op) await this.run(op.name, this.operationPanel.text(), { asText: true });
  }

  /** Snapshots for the parameters naming another model: the scene's, "original", "previous". */
  private references(operation: string, params: ParamValues): Record<string, Uint8Array> {
    const op = this.operations.find((o) => o.name === operation);
    const out: Record<string, Uint8Array> = {};
    for (const p of op?.params ?? []) {
      if (p.type !== 'model') continue;
      const name = String(params[p.name] ?? '');
      const snapshot = this.scene.reference(name) ?? this.session.historyReference(name);
      if (snapshot) out[name] = snapshot;
      else if (name === 'previous')
        throw new PolylabError(`${operation}: there is no previous step to compare with`, 'input');
    }
    return out;
  }

  /**
   * The point under a click: on the edited mesh through its BVH in the core (a ray cast costs
   * O(log n) there, however large the mesh), on point clouds and scene models through the view.
   */
  private async pick(x: number, y: number, on: 'model' | 'scene'): Promise<number[] | null> {
    const current = this.session.current;
    if (on === 'scene' || !current || current.stats.faces === 0) return this.model.viewer.pick(x, y, on);
    const { origin, direction } = this.model.viewer.rayAt(x, y);
    try {
      const hit = await this.engine.pick(current.model, origin, direction);
      return hit?.point ?? null;
    } catch {
      return this.model.viewer.pick(x, y, on); // the worker is restarting: the view can tell
    }
  }

  /** Shows the session's current model in the panels and views. */
  private async showCurrent(field?: string): Promise<void> {
    const current = this.session.current;
    this.stats.show(current?.name ?? '', current?.stats ?? null);
    this.viewControls.setModel((current?.arrays.uvs.length ?? 0) > 0, current?.stats.point_cloud ?? false);
    element('drop-hint').hidden = !!current;
    this.historyPanel.show(this.tasks.busy);
    await this.fields.setModel(current, field);
    this.changed();
  }

  private showResult(operation: string, info: RunInfo | RunResult, offerDiscard: boolean): void {
    this.result.show(operation, info, { offerDiscard });
    this.layout.reveal('result-section');
    this.refresh();
  }

  // --- the scene and the view

  private async setScene(entries: SceneEntry[]): Promise<boolean> {
    this.scene.clear();
    for (const entry of entries) {
      const bytes = entry.model.kind === 'file' ? await this.opening.fileBytes(entry.model) : undefined;
      const outcome = await this.scene.add(entry.model, { visible: entry.visible, bytes, matrix: entry.matrix });
      if (!outcome.ok) return false;
    }
    return true;
  }

  private updateModelChoices(): void {
    this.operationPanel.modelChoices = [
      ...this.scene.models.map((m) => m.key),
      'original',
      'previous',
      ...this.samples.map((s) => `sample:${s.name}`),
    ];
    this.operationPanel.refresh();
  }

  private setView(view: ViewState): void {
    this.view.set({ ...view });
    if (view.camera.length === 7) this.model.viewer.setCamera(view.camera);
  }

  /** Something a link or the workspace keeps changed: redraw, write the hash, save. */
  private changed(): void {
    this.refresh();
    if (!this.links) return; // still starting
    if (!this.course.open && !this.bench.open) this.links.write(this.state); // an open page keeps its link
    this.persistence.schedule();
  }

  /** Derives the display from the parts and hands it to the views. */
  private refresh(): void {
    const current = this.session.current;
    const previewed = this.levels.preview?.arrays ?? this.netEditor.preview ?? this.trace.preview;
    const display: Display = {
      model: current
        ? { arrays: current.arrays, stats: current.stats, name: current.name, opening: this.session.opening }
        : null,
      // A preview's geometry is not the model's: its fields and overlays do not fit it.
      preview: previewed,
      settings: this.viewControls.settings,
      field: previewed ? null : this.fields.displayed,
      overlays: previewed ? NO_OVERLAYS : this.fields.overlays,
      net: this.netEditor.overlay,
      scene: this.scene.display,
      pairs: this.picking.active ? this.picking.pairs : NO_PAIRS,
      pairSize: 0.006 * (current?.stats.bbox.diagonal ?? 1),
      uv: this.view.value.uv,
      curves: this.view.value.curves,
      curve: this.view.value.curve,
      delaunay: this.view.value.delaunay,
      sites: this.view.value.sites,
      result: this.result.result,
      // A traced step's drawing replaces the result's.
      overlay: this.trace.overlay
        ? { data: this.trace.overlay, depth: deepestLevel(this.trace.overlay) }
        : this.result.overlay,
    };
    this.views.update(display);
  }

  /** The state of the current history entry with the live view settings and the scene. */
  get state(): LabState | null {
    const entry = this.session.history.current;
    if (!entry) return null;
    const scene = this.scene.entries;
    return { ...entry.state, view: { ...this.view.value }, ...(scene.length > 0 ? { scene } : {}) };
  }

  // --- the workspace

  private workspace(): Workspace | null {
    const h = this.session.history;
    if (h.all.length === 0) return null;
    return { entries: [...h.all], position: h.position, scene: this.scene.saved, view: { ...this.view.value } };
  }

  /** Brings back a saved workspace exactly: history, scene, view. */
  private async restoreWorkspace(workspace: Workspace): Promise<boolean> {
    const outcome = await this.session.replace(workspace.entries, workspace.position);
    if (!outcome.ok) return false;
    if (workspace.scene.length > 0) await this.scene.restore(workspace.scene);
    this.setView(workspace.view);
    await this.showCurrent();
    await this.model.viewer.nextFrame();
    this.loads++;
    this.persistence.schedule();
    return true;
  }

  // --- for scripts and tests

  get current(): CurrentModel | null {
    return this.session.current;
  }

  get metrics(): TaskRunner['metrics'] {
    return this.tasks.metrics;
  }

  /** Saves now (tests wait for it before reloading). */
  flush(): Promise<void> {
    return this.persistence.flush();
  }

  get saves(): number {
    return this.persistence.saves;
  }

  /** The current model for the console API (window.polylab.current). */
  currentModel(): ModelLike | null {
    const current = this.session.current;
    if (!current) return null;
    const model = () => this.session.current!;
    return {
      name: current.name,
      stats: () => model().stats,
      run: async (operation: string, params: Record<string, unknown> = {}) => {
        const parsed = await this.engine.parseParams(operation, params, false);
        const outcome = await this.run(operation, parsed);
        if (!outcome.ok) throw outcome.error;
        return outcome.value;
      },
      toArrays: () => model().arrays,
      field: (name: string) => this.engine.field(model().model, name),
      vectorField: (name: string) => this.engine.vectorField(model().model, name),
      export: (format: FileFormat, options: { binary?: boolean } = {}) =>
        this.engine.exportModel(model().model, format, options.binary ?? true),
    };
  }
}
