// Stepping through a traced run (an operation run with trace=true, core/ops/trace.h): a slider
// over its decisions, step back and forward, play. At each decision the panel says what was
// decided and with which numbers, the view draws what the step drew and, for operations that
// change the model as they go, shows the model as it was then (a preview; the history keeps
// only the result). The worker holds the trace; each position is asked of it when shown.
import type { Engine, TraceFrame } from '../engine/engine';
import type { JsonValue, MeshArrays, Overlay, TraceInfo, TraceStepInfo } from '../engine/types';
import { formatNumber } from '../shared/format';
import { Signal } from '../shared/signal';
import { button, element, make } from './dom';

/** How long each step shows while playing, in ms. */
const PLAY_INTERVAL = 150;

export class TracePanel {
  /** The preview or the overlay changed. */
  readonly changed = new Signal<void>();
  /** The model at the decision shown, or null (the result itself, or a trace that keeps it). */
  preview: MeshArrays | null = null;
  /** What the decision shown drew, or null. */
  overlay: Overlay | null = null;
  private root = element('result-trace');
  private slider = make('input', {
    testid: 'trace-slider',
    attributes: { type: 'range', min: '0', step: '1', 'aria-label': 'Decision' },
  });
  private position = make('span', { className: 'note', testid: 'trace-position' });
  private shown = make('p', { className: 'note', testid: 'trace-model' });
  private note = make('p', { className: 'note', testid: 'trace-note' });
  private values = make('dl', { className: 'stats', testid: 'trace-values' });
  private play = button('▶', () => this.toggle(), { testid: 'trace-play', title: 'Play the decisions' });
  private trace: { model: number; info: TraceInfo } | null = null;
  private timer: ReturnType<typeof setInterval> | null = null;
  private wanted = -1; // the decision to show once the one being fetched is in
  private fetching = false;

  constructor(private engine: Engine) {
    this.root.append(
      make('div', { className: 'row' }, [make('strong', { text: 'Trace' }), this.position]),
      make('div', { className: 'row' }, [
        button('‹', () => this.stepBy(-1), { testid: 'trace-prev', title: 'The decision before' }),
        this.play,
        button('›', () => this.stepBy(1), { testid: 'trace-next', title: 'The next decision' }),
        this.slider,
      ]),
      this.note,
      this.values,
      this.shown,
    );
    this.slider.addEventListener('input', () => this.show(this.indexAt(Number(this.slider.value))));
    this.root.hidden = true;
  }

  /** Offers the trace of the run just made on `model` (none: the panel hides). */
  offer(model: number, info: TraceInfo | undefined): void {
    this.clear();
    if (!info || info.steps.length === 0) return;
    this.trace = { model, info };
    // Every decision when the model can be replayed to any, else the kept steps.
    const positions = info.replays_any_step ? info.offered : info.steps.length;
    this.slider.max = String(positions - 1);
    this.slider.value = String(positions - 1);
    this.root.hidden = false;
    this.describe(info.offered - 1);
    this.shown.textContent = 'The view shows the result.';
  }

  /** No trace (another step, an undo, a new model). */
  clear(): void {
    this.stop();
    this.trace = null;
    this.root.hidden = true;
    this.set(null, null);
  }

  /** The decision at slider position p. */
  private indexAt(p: number): number {
    const info = this.trace!.info;
    return info.replays_any_step ? p : info.steps[Math.min(p, info.steps.length - 1)].index;
  }

  private positionOf(index: number): number {
    const info = this.trace!.info;
    return info.replays_any_step ? index : info.steps.indexOf(stepAt(info, index));
  }

  /** To the kept step before or after the one shown. */
  private stepBy(delta: number): void {
    if (!this.trace) return;
    const info = this.trace.info;
    const shown = stepAt(info, this.indexAt(Number(this.slider.value)));
    const k = Math.max(0, Math.min(info.steps.length - 1, info.steps.indexOf(shown) + delta));
    this.show(info.steps[k].index);
  }

  private toggle(): void {
    if (this.timer) return this.stop();
    if (!this.trace) return;
    const info = this.trace.info;
    // From the start when at the end.
    if (stepAt(info, this.indexAt(Number(this.slider.value))) === info.steps.at(-1)) this.show(info.steps[0].index);
    this.play.textContent = '⏸';
    this.timer = setInterval(() => {
      if (this.fetching) return; // the last frame is not in yet: wait for it
      const shown = stepAt(info, this.indexAt(Number(this.slider.value)));
      if (shown === info.steps.at(-1)) return this.stop();
      this.stepBy(1);
    }, PLAY_INTERVAL);
  }

  private stop(): void {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    this.play.textContent = '▶';
  }

  /** Shows decision `index`: its words at once, its model and drawing when the worker has them. */
  private show(index: number): void {
    if (!this.trace) return;
    this.slider.value = String(this.positionOf(index));
    this.describe(index);
    this.wanted = index;
    if (!this.fetching) void this.fetch();
  }

  private async fetch(): Promise<void> {
    const trace = this.trace;
    this.fetching = true;
    try {
      while (trace && this.trace === trace && this.wanted >= 0) {
        const index = this.wanted;
        this.wanted = -1;
        let frame: TraceFrame;
        try {
          frame = await this.engine.traceFrame(trace.model, index);
        } catch (error) {
          this.note.textContent = `This step cannot be shown: ${(error as Error).message}`;
          return;
        }
        if (this.trace !== trace || this.wanted >= 0) continue; // moved on meanwhile
        // After the last decision the view shows the result as it was, nothing over it.
        const last = index >= trace.info.offered - 1;
        this.shown.textContent = last
          ? 'The view shows the result.'
          : frame.stats
            ? `The view shows the model then: ${
                frame.stats.faces > 0
                  ? `${formatNumber(frame.stats.faces)} faces`
                  : `${formatNumber(frame.stats.vertices)} points`
              }.`
            : '';
        this.set(last ? null : frame.arrays, last ? null : frame.overlay);
      }
    } finally {
      this.fetching = false;
    }
  }

  private describe(index: number): void {
    const info = this.trace!.info;
    const step = stepAt(info, index);
    this.position.textContent = `decision ${formatNumber(index + 1)} of ${formatNumber(info.offered)}${
      info.steps.length < info.offered ? ` (${formatNumber(info.steps.length)} kept)` : ''
    }`;
    this.note.textContent = step.index === index ? step.note : `after: ${step.note}`;
    const rows: HTMLElement[] = [];
    for (const [key, value] of Object.entries(step.values)) {
      const dd = make('dd', { text: valueText(value) });
      dd.dataset.value = key;
      rows.push(make('dt', { text: key.replace(/_/g, ' ') }), dd);
    }
    this.values.replaceChildren(...rows);
  }

  private set(preview: MeshArrays | null, overlay: Overlay | null): void {
    if (preview === this.preview && overlay === this.overlay) return;
    this.preview = preview;
    this.overlay = overlay;
    this.changed.emit();
  }
}

/** The kept step at or before decision `index` (the first for one before it). */
function stepAt(info: TraceInfo, index: number): TraceStepInfo {
  let lo = 0,
    hi = info.steps.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (info.steps[mid].index <= index) lo = mid;
    else hi = mid - 1;
  }
  return info.steps[lo];
}

function valueText(value: JsonValue): string {
  if (typeof value === 'number') return formatNumber(value);
  if (Array.isArray(value))
    return value.map((v) => (typeof v === 'number' ? formatNumber(v) : JSON.stringify(v))).join(', ');
  return typeof value === 'string' ? value : JSON.stringify(value);
}
