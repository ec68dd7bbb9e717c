// A minimal typed event: modules announce a change, and whoever cares subscribes, so panels
// need not know about each other.
export class Signal<T> {
  private listeners = new Set<(value: T) => void>();

  /** Calls `listener` on every emit; returns the function that unsubscribes it. */
  subscribe(listener: (value: T) => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  emit(value: T): void {
    for (const listener of [...this.listeners]) listener(value);
  }
}
