// The page's side of the cell worker: one run at a time per worker, and Stop ends the worker
// (the only way to stop a loop that never yields); the next run starts a fresh one.
import type { CellReply, CellRequest, CellTask } from './cell_protocol';

type Pending = { resolve: (r: CellReply) => void; reject: (e: Error) => void };

export class CellRunner {
  private worker: Worker | null = null;
  private pending = new Map<number, Pending>();
  private nextId = 1;

  constructor(
    private create: () => Worker = () => new Worker(new URL('./cell_worker.ts', import.meta.url), { type: 'module' }),
  ) {}

  /** Whether something runs now. */
  get busy(): boolean {
    return this.pending.size > 0;
  }

  run(request: CellTask): Promise<CellReply> {
    const worker = this.ensure();
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      const message: CellRequest = { ...request, id };
      worker.postMessage(message);
    });
  }

  /** Ends the worker: what runs is stopped with an error saying so. */
  stop(): void {
    this.worker?.terminate();
    this.worker = null;
    const pending = [...this.pending.values()];
    this.pending.clear();
    for (const p of pending) p.reject(new Error('stopped'));
  }

  dispose(): void {
    this.stop();
  }

  private ensure(): Worker {
    if (this.worker) return this.worker;
    const worker = this.create();
    worker.onmessage = (event: MessageEvent<CellReply>) => {
      const p = this.pending.get(event.data.id);
      if (!p) return;
      this.pending.delete(event.data.id);
      p.resolve(event.data);
    };
    worker.onerror = (event) => {
      event.preventDefault();
      const pending = [...this.pending.values()];
      this.pending.clear();
      this.worker = null;
      worker.terminate();
      for (const p of pending) p.reject(new Error(event.message || 'the cell worker failed'));
    };
    this.worker = worker;
    return worker;
  }
}
