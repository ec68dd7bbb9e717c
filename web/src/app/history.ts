// Undo and redo: a list of steps, each with the state it leads to and an exact snapshot of the
// model after it, so going back restores the model without running anything again.
import type { MeshStats } from '../engine/types';
import type { LabState } from './state';

export interface HistoryEntry {
  /** What the step was, for the history list ("open bunny", "smooth.taubin"). */
  label: string;
  /** Its parameters as shown in the list. */
  detail: string;
  /** Seconds the step took. */
  seconds: number;
  state: LabState;
  snapshot: Uint8Array;
  stats: MeshStats;
  figures?: Record<string, unknown>;
}

export interface HistoryLimits {
  /** Most entries kept (older ones are dropped). */
  maxEntries: number;
  /** Snapshot bytes kept in all; the oldest entries go first, but never the current one. */
  maxBytes: number;
}

export class History {
  private entries: HistoryEntry[] = [];
  private index = -1;

  constructor(private limits: HistoryLimits = { maxEntries: 100, maxBytes: 1 << 30 }) {}

  get current(): HistoryEntry | undefined {
    return this.entries[this.index];
  }
  get position(): number {
    return this.index;
  }
  get all(): readonly HistoryEntry[] {
    return this.entries;
  }
  get canUndo(): boolean {
    return this.index > 0;
  }
  get canRedo(): boolean {
    return this.index < this.entries.length - 1;
  }
  get bytes(): number {
    return this.entries.reduce((sum, e) => sum + e.snapshot.byteLength, 0);
  }

  /** Starts over with a newly opened model. */
  reset(entry: HistoryEntry): void {
    this.entries = [entry];
    this.index = 0;
  }

  /** Adds a step after the current one; steps that were undone are discarded. */
  push(entry: HistoryEntry): void {
    this.entries.splice(this.index + 1);
    this.entries.push(entry);
    this.index = this.entries.length - 1;
    this.trim();
  }

  undo(): HistoryEntry | undefined {
    if (!this.canUndo) return undefined;
    return this.entries[--this.index];
  }

  redo(): HistoryEntry | undefined {
    if (!this.canRedo) return undefined;
    return this.entries[++this.index];
  }

  /** Moves to entry i (clicking the list). */
  go(i: number): HistoryEntry | undefined {
    if (i < 0 || i >= this.entries.length) return undefined;
    this.index = i;
    return this.entries[i];
  }

  /** Drops the oldest steps after the opened model (which "original" refers to) first. */
  private trim(): void {
    while (
      this.entries.length > 2 &&
      this.index > 1 &&
      (this.entries.length > this.limits.maxEntries || this.bytes > this.limits.maxBytes)
    ) {
      this.entries.splice(1, 1);
      this.index--;
    }
  }
}
