// One job at a time (a load, a run, a restore, an export) with the progress bar shown and a
// Cancel button when it can be cancelled. A job's outcome is a value: its result, or the error
// it failed with (already shown to the user), so callers never read messages back from the page.
import { PolylabError } from '../engine/types';
import { Signal } from '../shared/signal';
import { element } from './dom';
import type { Notices } from './notices';

export type Outcome<T> = { ok: true; value: T } | { ok: false; error: PolylabError };

export type Progress = (fraction: number | null, text: string) => void;

export class TaskRunner {
  /** Emits true when a job starts and false when it ends. */
  readonly busyChanged = new Signal<boolean>();
  /** Responsiveness of the last job: the longest gap between progress reports, and the time
   * from a cancel to the model being back in the user's hands (for npm run bench). */
  metrics = { maxProgressGapMs: 0, cancelLatencyMs: 0 };
  private running = false;
  private abort: AbortController | null = null;
  private lastProgressAt = 0;
  private cancelledAt = 0;
  private box = element('progress');
  private bar = element<HTMLProgressElement>('progress-bar');
  private text = element('progress-text');
  private cancelButton = element('cancel');

  constructor(private notices: Notices) {
    this.cancelButton.addEventListener('click', () => this.cancel());
  }

  get busy(): boolean {
    return this.running;
  }

  async run<T>(
    text: string,
    cancellable: boolean,
    job: (signal: AbortSignal, progress: Progress) => Promise<T>,
  ): Promise<Outcome<T>> {
    if (this.running) {
      const error = new PolylabError('please wait: the previous job is still running', 'input');
      this.notices.error(error);
      return { ok: false, error };
    }
    this.running = true;
    this.notices.clear();
    this.abort = new AbortController();
    this.metrics = { maxProgressGapMs: 0, cancelLatencyMs: 0 };
    this.lastProgressAt = performance.now();
    this.cancelledAt = 0;
    this.box.hidden = false;
    this.cancelButton.hidden = !cancellable;
    const progress: Progress = (fraction, message) => this.progress(fraction, message);
    progress(null, text);
    this.busyChanged.emit(true);
    try {
      return { ok: true, value: await job(this.abort.signal, progress) };
    } catch (error) {
      const e = PolylabError.from(error);
      this.notices.error(e);
      return { ok: false, error: e };
    } finally {
      if (this.cancelledAt) this.metrics.cancelLatencyMs = performance.now() - this.cancelledAt;
      this.running = false;
      this.abort = null;
      this.box.hidden = true;
      this.busyChanged.emit(false);
    }
  }

  cancel(): void {
    if (!this.abort) return;
    this.cancelledAt = performance.now();
    this.abort.abort();
  }

  private progress(fraction: number | null, text: string): void {
    const now = performance.now();
    if (fraction !== null)
      this.metrics.maxProgressGapMs = Math.max(this.metrics.maxProgressGapMs, now - this.lastProgressAt);
    this.lastProgressAt = now;
    if (fraction === null) this.bar.removeAttribute('value');
    else this.bar.value = fraction;
    this.text.textContent = text;
  }
}
