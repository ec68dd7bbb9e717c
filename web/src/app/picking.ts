// Picking point pairs in the 3D view: a click on the model, then a click where it belongs on a
// scene model; with three or more pairs, register.pairs is filled in, ready to run.
import { Signal } from '../shared/signal';
import type { PointPair } from '../view/display';
import { element } from './dom';

export class Picking {
  readonly changed = new Signal<void>();
  pairs: PointPair[] = [];
  private on = false;
  private picks: Promise<void> = Promise.resolve();
  private toggle = element('pick-pairs');
  private note = element('pick-note');

  constructor(
    canvas: HTMLCanvasElement,
    private actions: {
      /** The point under a click on the model or on a visible scene model. */
      pick: (x: number, y: number, on: 'model' | 'scene') => Promise<number[] | null>;
      hasVisibleScene: () => boolean;
      /** Fills register.pairs with the pairs' text. */
      offer: (pairsText: string) => void;
    },
  ) {
    this.toggle.addEventListener('click', () => this.set(!this.on));
    // A click (not a drag) in the view picks a point while picking.
    let down: { x: number; y: number } | null = null;
    canvas.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY }));
    canvas.addEventListener('pointerup', (e) => {
      if (this.on && down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 4) {
        const [x, y] = [e.clientX, e.clientY];
        // One pick after the other: each decides from the pairs the one before left.
        this.picks = this.picks.then(() => this.pickAt(x, y));
      }
      down = null;
    });
  }

  get active(): boolean {
    return this.on;
  }

  set(on: boolean): void {
    this.on = on && this.actions.hasVisibleScene();
    this.pairs = [];
    this.toggle.setAttribute('aria-pressed', String(this.on));
    this.toggle.classList.toggle('active', this.on);
    this.update();
  }

  /** Stops picking when no scene model is left to pick on. */
  sceneChanged(): void {
    if (this.on && !this.actions.hasVisibleScene()) this.set(false);
  }

  private async pickAt(x: number, y: number): Promise<void> {
    const open = this.pairs.length > 0 && !this.pairs[this.pairs.length - 1].to;
    const point = await this.actions.pick(x, y, open ? 'scene' : 'model');
    if (!point || !this.on) return;
    if (open) this.pairs = [...this.pairs.slice(0, -1), { ...this.pairs[this.pairs.length - 1], to: point }];
    else this.pairs = [...this.pairs, { from: point }];
    this.update();
  }

  private update(): void {
    const complete = this.pairs.filter((p) => p.to);
    const open = this.pairs.length > complete.length;
    this.note.textContent = !this.on
      ? ''
      : open
        ? 'now click where it belongs on a scene model'
        : complete.length < 3
          ? `click a point on the model (${complete.length} of 3 pairs)`
          : `${complete.length} pairs: Run aligns them`;
    if (this.on && complete.length >= 3) {
      const text = complete
        .map(
          (p) => `${p.from.map((x) => x.toPrecision(7)).join(' ')} > ${p.to!.map((x) => x.toPrecision(7)).join(' ')}`,
        )
        .join('; ');
      this.actions.offer(text);
    }
    this.changed.emit();
  }
}
