// The scene: other models shown beside the edited one (a target to align to, a scan to merge),
// each offered to operations as scene:NAME. They are not part of the history; the link and the
// workspace keep them with their poses.
import type { Engine, RunResult } from '../engine/engine';
import { PolylabError, type MeshArrays, type SampleInfo } from '../engine/types';
import { parseSourceText } from '../shared/source';
import { Signal } from '../shared/signal';
import type { SceneModelDisplay } from '../view/display';
import { button, element, make } from './dom';
import { newId } from './history';
import type { Session } from './session';
import { describeSource, type ModelSource, type SceneEntry } from './state';
import type { Outcome, TaskRunner } from './task_runner';
import type { SavedSceneModel } from './workspace/workspace';

/** A scene model: as saved (its name scene:NAME, source, snapshot, pose), and its arrays. */
export interface SceneModel extends SavedSceneModel {
  arrays: MeshArrays;
}

const SCENE_COLORS = [0xf0a35e, 0x6ad0a8, 0xd57ad6, 0xe8d25a, 0x7fb2ff];
const IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

/** The product a * b of row-major 4x4 matrices. */
function multiply4(a: number[], b: number[]): number[] {
  const out = new Array<number>(16).fill(0);
  for (let r = 0; r < 4; ++r)
    for (let c = 0; c < 4; ++c) for (let k = 0; k < 4; ++k) out[4 * r + c] += a[4 * r + k] * b[4 * k + c];
  return out;
}

export class ScenePanel {
  readonly changed = new Signal<void>();
  models: SceneModel[] = [];
  /** What the 3D view draws (a new array on every change). */
  display: SceneModelDisplay[] = [];
  private list = element('scene-list');

  constructor(
    private engine: Engine,
    private session: Session,
    private tasks: TaskRunner,
    private actions: {
      /** The bytes of a file model (from the browser's store), for files named by links. */
      fileBytes: (source: ModelSource & { kind: 'file' }) => Promise<Uint8Array | undefined>;
      /** A file the user picked, as a source (kept in the browser's store) and its bytes. */
      fileSource: (file: File) => Promise<{ source: ModelSource; bytes: Uint8Array }>;
      /** An alignment's result, to show like an operation's. */
      showAlignment: (key: string, result: RunResult) => void;
      showError: (error: unknown) => void;
    },
  ) {
    const sampleSelect = element<HTMLSelectElement>('scene-add');
    sampleSelect.addEventListener('change', () => {
      const name = sampleSelect.value;
      sampleSelect.value = '';
      if (name) void this.add({ kind: 'sample', name });
    });
    const fileInput = element<HTMLInputElement>('scene-file');
    fileInput.addEventListener('change', () => {
      const file = fileInput.files?.[0];
      fileInput.value = '';
      if (file) void this.actions.fileSource(file).then(({ source, bytes }) => this.add(source, { bytes }));
    });
    const address = element<HTMLFormElement>('scene-url-form');
    address.addEventListener('submit', (event) => {
      event.preventDefault();
      const input = element<HTMLInputElement>('scene-url');
      const source = parseSourceText(input.value);
      if (source?.kind !== 'url')
        return this.actions.showError(new PolylabError('an address must start with http:// or https://', 'input'));
      input.value = '';
      void this.add(source);
    });
  }

  /** Offers the samples in the Add list. */
  setSamples(samples: SampleInfo[]): void {
    const select = element<HTMLSelectElement>('scene-add');
    select.replaceChildren(new Option('sample…', ''), ...samples.map((s) => new Option(s.name, s.name)));
  }

  /** The scene as links and the workspace record it. */
  get entries(): SceneEntry[] {
    return this.models.map((m) => ({ model: m.source, visible: m.visible, ...(m.matrix ? { matrix: m.matrix } : {}) }));
  }

  reference(name: string): Uint8Array | undefined {
    return this.models.find((m) => m.key === name)?.snapshot;
  }

  /** Adds a model; a matrix (from a link) poses it. Files need their bytes. */
  add(
    source: ModelSource,
    options: { visible?: boolean; bytes?: Uint8Array; matrix?: number[] } = {},
  ): Promise<Outcome<void>> {
    const base = describeSource(source);
    let key = `scene:${base}`;
    for (let n = 2; this.models.some((m) => m.key === key); ++n) key = `scene:${base}-${n}`;
    return this.tasks.run(`adding ${base} to the scene…`, false, async () => {
      const bytes = options.bytes ?? (source.kind === 'file' ? await this.actions.fileBytes(source) : undefined);
      let loaded = await this.session.load(source, bytes);
      try {
        if (options.matrix) {
          const placed = await this.engine.run(
            loaded.model,
            'mesh.transform',
            { matrix: options.matrix.join(' ') },
            { snapshot: true },
          );
          loaded = { ...loaded, arrays: placed.arrays, snapshot: placed.snapshot, stats: placed.stats };
        }
      } finally {
        // The snapshot is all the scene keeps of it in the engine.
        void this.engine.release(loaded.model).catch(() => undefined);
      }
      this.models.push({
        key,
        source,
        snapshot: loaded.snapshot!,
        snapshotId: newId(),
        arrays: loaded.arrays,
        visible: options.visible ?? true,
        color: SCENE_COLORS[this.models.length % SCENE_COLORS.length],
        matrix: options.matrix ?? null,
      });
      this.update();
    });
  }

  /** Replaces the scene by saved models (a restored or imported workspace), as they were. */
  restore(saved: SavedSceneModel[]): Promise<Outcome<void>> {
    return this.tasks.run('Restoring the scene…', false, async () => {
      const models: SceneModel[] = [];
      for (const m of saved) {
        const loaded = await this.engine.loadSnapshot(m.snapshot);
        void this.engine.release(loaded.model).catch(() => undefined);
        models.push({ ...m, arrays: loaded.arrays });
      }
      this.models = models;
      this.update();
    });
  }

  /** The scene as the workspace saves it. */
  get saved(): SavedSceneModel[] {
    return this.models.map(({ arrays: _arrays, ...m }) => m);
  }

  clear(): void {
    this.models = [];
    this.update();
  }

  remove(key: string): void {
    this.models = this.models.filter((m) => m.key !== key);
    this.update();
  }

  /** Moves a scene model onto the edited one (coarse alignment, then point-to-plane ICP). */
  align(key: string): Promise<Outcome<void>> {
    return this.tasks.run(`aligning ${key} to the model…`, true, async (signal, progress) => {
      const member = this.models.find((m) => m.key === key);
      const current = this.session.history.current;
      if (!member || !current) return;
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
            onProgress: (fraction, stage) => progress(fraction, `aligning ${key}: ${stage}`),
          },
        );
        const t = result.figures.transform as number[];
        member.matrix = multiply4(t, member.matrix ?? IDENTITY);
        member.snapshot = result.snapshot!;
        member.snapshotId = newId();
        member.arrays = result.arrays;
        this.actions.showAlignment(key, result);
      } finally {
        void this.engine.release(loaded.model).catch(() => undefined);
      }
      this.update();
    });
  }

  private update(): void {
    this.display = this.models.map((m) => ({ arrays: m.arrays, color: m.color, visible: m.visible }));
    this.list.replaceChildren(...this.models.map((m) => this.item(m)));
    element('pick-row').hidden = this.models.length === 0;
    this.changed.emit();
  }

  private item(m: SceneModel): HTMLElement {
    const visible = make('input', {
      testid: 'scene-visible',
      title: 'Show this model',
      attributes: { type: 'checkbox' },
    });
    visible.checked = m.visible;
    visible.addEventListener('change', () => {
      m.visible = visible.checked;
      this.update();
    });
    const swatch = make('span', { className: 'swatch' });
    swatch.style.background = `#${m.color.toString(16).padStart(6, '0')}`;
    const align = button('Align', () => void this.align(m.key), {
      testid: 'scene-align',
      title: 'Move this model onto the edited one (coarse alignment, then ICP)',
    });
    const remove = button('×', () => this.remove(m.key), { testid: 'scene-remove', title: 'Remove from the scene' });
    const item = make('li', {}, [
      visible,
      swatch,
      make('span', { className: 'name', text: m.key.slice('scene:'.length) }),
      align,
      remove,
    ]);
    item.dataset.key = m.key;
    return item;
  }
}
