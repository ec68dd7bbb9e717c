// Undo and redo: a list of entries, each with the state it leads to and an exact snapshot of the
// model after it, so going back restores the model without running anything again. Opening a
// model is an entry too (kind 'open'), so what came before stays reachable; the entries from one
// opening to the next form a segment, whose first entry is what "original" refers to.
import type { JsonValue, MeshStats } from '../engine/types';
import type { LabState } from './state';

export interface HistoryEntry {
  /** Unique and stable (the key of its snapshot in the browser's store). */
  id: string;
  kind: 'open' | 'step';
  /** What the step was, for the history list ("open bunny", "smooth.taubin"). */
  label: string;
  /** Its parameters as shown in the list. */
  detail: string;
  /** Seconds the step took. */
  seconds: number;
  state: LabState;
  snapshot: Uint8Array;
  stats: MeshStats;
  figures?: Record<string, JsonValue>;
}

export interface HistoryLimits {
  /** Most entries kept (older ones are dropped). */
  maxEntries: number;
  /** Snapshot bytes kept in all; the oldest entries go first, but never the current one. */
  maxBytes: number;
}

/** A random id of 16 hex digits. */
export function newId(): string {
  const words = crypto.getRandomValues(new Uint32Array(2));
  return [...words].map((w) => w.toString(16).padStart(8, '0')).join('');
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

  /** The opening the entry at `position` (default: the current one) belongs to. */
  opening(position = this.index): HistoryEntry | undefined {
    for (let i = Math.min(position, this.entries.length - 1); i >= 0; --i)
      if (this.entries[i].kind === 'open') return this.entries[i];
    return undefined;
  }

  /** The entry before the current one within its segment (what "previous" refers to). */
  previous(): HistoryEntry | undefined {
    const current = this.current;
    return current && current.kind === 'step' ? this.entries[this.index - 1] : undefined;
  }

  /** Replaces everything (restoring a saved workspace). */
  replace(entries: HistoryEntry[], position: number): void {
    this.entries = [...entries];
    this.index = Math.min(Math.max(position, entries.length > 0 ? 0 : -1), entries.length - 1);
  }

  /** Adds an entry after the current one; entries that were undone are discarded. */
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

  /**
   * Keeps within the limits: first whole segments before the current one go, oldest first;
   * then steps of the current segment after its opening (which "original" refers to).
   */
  private trim(): void {
    const over = () => this.entries.length > this.limits.maxEntries || this.bytes > this.limits.maxBytes;
    while (over()) {
      const opening = this.entries.indexOf(this.opening()!);
      if (opening > 0) {
        const next = this.entries.findIndex((e, i) => i > 0 && e.kind === 'open');
        const drop = next > 0 && next <= opening ? next : opening;
        this.entries.splice(0, drop);
        this.index -= drop;
      } else if (this.index - opening > 1) {
        this.entries.splice(opening + 1, 1);
        this.index--;
      } else {
        return;
      }
    }
  }
}
