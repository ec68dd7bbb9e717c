// Editing a spline surface's control net in the 3D view: after a spline.surface step, the net
// (the step's input) is drawn over the surface and its points can be dragged in the plane
// facing the camera. While a point moves the surface follows as a preview, tessellated by the
// core from the moved net; when it is let go, the moves become a mesh.move_vertices step before
// the spline.surface step, so undo, links and the CLI reproduce the edit.
import type { Engine } from '../engine/engine';
import type { MeshArrays, ParamValues } from '../engine/types';
import { formatNumber } from '../shared/format';
import { Signal } from '../shared/signal';
import type { NetOverlay } from '../view/display';
import type { Viewer } from '../view/viewer';
import { element, make } from './dom';

/** Moves by vertex index, as mesh.move_vertices takes them. */
export type Moves = Map<number, number[]>;

export function movesText(moves: Moves): string {
  return [...moves.entries()]
    .sort((a, b) => a[0] - b[0])
    .map(([i, p]) => `${i} ${p.map((x) => String(x)).join(' ')}`)
    .join(', ');
}

export function parseMoves(text: string): Moves {
  const numbers = text
    .split(/[\s,]+/)
    .filter((s) => s !== '')
    .map(Number);
  const moves: Moves = new Map();
  for (let i = 0; i + 3 < numbers.length; i += 4) moves.set(numbers[i], numbers.slice(i + 1, i + 4));
  return moves;
}

export class NetEditor {
  /** The overlay or the preview changed. */
  readonly changed = new Signal<void>();
  overlay: NetOverlay | null = null;
  preview: MeshArrays | null = null;
  private root = element('result-net');
  private toggle = make('input', { testid: 'net-edit', attributes: { type: 'checkbox' } });
  private note = make('span', { className: 'note', testid: 'net-note' });
  private step: { params: ParamValues; input: Uint8Array } | null = null;
  private net: { positions: Float32Array; edges: Uint32Array } | null = null;
  private moves: Moves = new Map();
  private dragging = -1;
  /** The points at the dragged one's place (patches that share a border point hold a copy
   * each, like the teapot's): they move together so the patches stay joined. */
  private together: number[] = [];
  /** The preview being computed, if any; `stale` asks for another once it is done. */
  private previewing: Promise<void> | null = null;
  private stale = false;

  constructor(
    private engine: Engine,
    private viewer: Viewer,
    /** Records the moves (a mesh.move_vertices step) and runs the step again on the moved net. */
    private commit: (moves: Moves) => Promise<void>,
  ) {
    this.root.append(
      make('label', { className: 'row', title: 'Drag the control points in the 3D view' }, [
        this.toggle,
        ' edit the control net',
      ]),
      make('div', { className: 'row' }, [this.note]),
    );
    this.root.hidden = true;
    this.toggle.addEventListener('change', () => this.show());
    // Capturing on the canvas's parent, so a press on a control point never reaches the orbit
    // controls on the canvas.
    const canvas = viewer.canvas;
    canvas.parentElement!.addEventListener('pointerdown', (e) => this.pointerDown(e), { capture: true });
    canvas.addEventListener('pointermove', (e) => this.pointerMove(e));
    canvas.addEventListener('pointerup', () => void this.pointerUp());
    canvas.addEventListener('pointercancel', () => void this.pointerUp());
  }

  /** Offers the net of a spline.surface step run on `input` (the snapshot before it). */
  async offer(operation: string, params: ParamValues, input: Uint8Array | undefined): Promise<void> {
    this.clear();
    if (operation !== 'spline.surface' || !input) return;
    const loaded = await this.engine.loadSnapshot(input);
    void this.engine.release(loaded.model).catch(() => undefined);
    this.step = { params, input };
    this.net = { positions: loaded.arrays.positions.slice(), edges: loaded.arrays.edges };
    this.root.hidden = false;
    this.show();
  }

  /** Where control point i shows on the page, while the net is edited (for scripts and tests). */
  pointOnScreen(i: number): { x: number; y: number } | null {
    const net = this.net;
    if (!this.editing || !net || i < 0 || 3 * i >= net.positions.length) return null;
    return this.viewer.screenPosition(net.positions.subarray(3 * i, 3 * i + 3));
  }

  /** No net (another step, an undo, a new model). */
  clear(): void {
    this.step = null;
    this.net = null;
    this.moves.clear();
    this.dragging = -1;
    this.viewer.orbiting = true;
    this.root.hidden = true;
    this.overlay = null;
    this.preview = null;
    this.changed.emit();
  }

  private get editing(): boolean {
    return this.toggle.checked && this.net !== null;
  }

  private show(): void {
    const net = this.net;
    this.overlay = this.editing && net ? { positions: net.positions, edges: net.edges, selected: this.dragging } : null;
    if (!this.editing) this.preview = null;
    const points = net ? net.positions.length / 3 : 0;
    this.note.textContent = this.editing
      ? `${formatNumber(points)} control points: drag one${this.moves.size ? `; ${this.moves.size} moved` : ''}`
      : '';
    this.changed.emit();
  }

  private pointerDown(e: PointerEvent): void {
    if (!this.editing || !this.net || e.button !== 0) return;
    const hit = this.viewer.pointNear(e.clientX, e.clientY, this.net.positions);
    if (hit < 0) return;
    e.stopPropagation();
    e.preventDefault();
    this.dragging = hit;
    const at = this.net.positions;
    this.together = [];
    for (let j = 0; j < at.length / 3; ++j)
      if (at[3 * j] === at[3 * hit] && at[3 * j + 1] === at[3 * hit + 1] && at[3 * j + 2] === at[3 * hit + 2])
        this.together.push(j);
    this.viewer.orbiting = false;
    this.viewer.canvas.setPointerCapture?.(e.pointerId);
    this.show();
  }

  private pointerMove(e: PointerEvent): void {
    const net = this.net;
    if (this.dragging < 0 || !net) return;
    const i = this.dragging;
    const anchor = [net.positions[3 * i], net.positions[3 * i + 1], net.positions[3 * i + 2]];
    const p = this.viewer.pointOnScreenPlane(e.clientX, e.clientY, anchor);
    if (!p) return;
    const positions = net.positions.slice();
    for (const j of this.together) positions.set(p, 3 * j);
    this.net = { ...net, positions };
    // Float32 places, as drawn: the step records exactly what the user saw.
    for (const j of this.together) this.moves.set(j, [positions[3 * j], positions[3 * j + 1], positions[3 * j + 2]]);
    this.show();
    this.refreshPreview();
  }

  private async pointerUp(): Promise<void> {
    if (this.dragging < 0) return;
    this.dragging = -1;
    this.viewer.orbiting = true;
    this.show();
    if (this.moves.size === 0) return;
    const moves = new Map(this.moves);
    await this.previewing;
    await this.commit(moves);
  }

  /** Tessellates the moved net in the worker, one request at a time, the newest moves winning. */
  private refreshPreview(): void {
    if (this.previewing) {
      this.stale = true;
      return;
    }
    const step = this.step;
    if (!step) return;
    this.previewing = this.previewOf(step).finally(() => (this.previewing = null));
  }

  private async previewOf(step: { params: ParamValues; input: Uint8Array }): Promise<void> {
    try {
      do {
        this.stale = false;
        const loaded = await this.engine.loadSnapshot(step.input);
        try {
          await this.engine.run(loaded.model, 'mesh.move_vertices', { moves: movesText(this.moves) });
          const run = await this.engine.run(loaded.model, 'spline.surface', step.params);
          if (this.step !== step || !this.editing) return;
          this.preview = run.arrays;
          this.changed.emit();
        } finally {
          void this.engine.release(loaded.model).catch(() => undefined);
        }
      } while (this.stale);
    } catch (e) {
      this.note.textContent = e instanceof Error ? e.message : String(e);
    }
  }
}
