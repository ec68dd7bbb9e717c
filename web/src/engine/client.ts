// WorkerEngine: the Engine interface over a Web Worker, as promises. Large arrays cross as
// transferables (no copy).
//
// Cancelling a running operation: a wasm call cannot see messages while it runs, so where the
// page is cross-origin isolated the worker polls a flag in shared memory (Atomics); elsewhere
// (a static host without COOP/COEP headers) the worker is terminated and a new one started.
// The engine keeps the latest snapshot of every model it holds, so after a restart each model
// is restored under the same handle: callers never notice, and nothing is lost.
import type { PickHit } from './core';
import type { Engine, LoadedModel, LoadOptions, RunOptions, RunResult, TraceFrame } from './engine';
import { transferablesOf, type Request, type ResponseMessage } from './protocol';
import {
  PolylabError,
  type ErrorCode,
  type CurveDrawing,
  type CurveRequest,
  type PlanarDrawing,
  type PlanarRequest,
  type FieldLocation,
  type FileFormat,
  type MeshStats,
  type OperationInfo,
  type ParamValue,
  type ParamValues,
  type SampleInfo,
} from './types';

interface Pending {
  resolve: (v: unknown) => void;
  reject: (e: Error) => void;
  onProgress?: (fraction: number, stage: string) => void;
}

export class WorkerEngine implements Engine {
  private worker!: Worker;
  private pending = new Map<number, Pending>();
  private nextRequest = 1;
  /** Engine handle -> the worker's handle and the model's latest snapshot. */
  private models = new Map<number, { local: number; snapshot: Uint8Array }>();
  private nextModel = 1;
  private restoring: Promise<void> = Promise.resolve();
  /** Number of times the worker was restarted: to cancel an operation, or after a failure. */
  restarts = 0;

  constructor(
    private createWorker: () => Worker = () => new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' }),
  ) {
    this.start();
  }

  /** Cancels by shared flag when the page is cross-origin isolated, else by restarting. */
  get cancelMode(): 'shared-flag' | 'restart' {
    return typeof SharedArrayBuffer !== 'undefined' && globalThis.crossOriginIsolated ? 'shared-flag' : 'restart';
  }

  private start(): void {
    this.worker = this.createWorker();
    this.worker.onmessage = (event: MessageEvent<ResponseMessage>) => {
      const message = event.data;
      const waiter = this.pending.get(message.id);
      if (!waiter) return;
      if ('progress' in message) {
        waiter.onProgress?.(message.progress.fraction, message.progress.stage);
        return;
      }
      this.pending.delete(message.id);
      if (message.ok) waiter.resolve(message.result);
      else waiter.reject(new PolylabError(message.error.message, message.error.code as ErrorCode));
    };
    this.worker.onerror = (event) => {
      event.preventDefault();
      const error = new PolylabError(`the engine failed: ${event.message || 'the worker could not start'}`, 'internal');
      for (const w of this.pending.values()) w.reject(error);
      this.pending.clear();
    };
  }

  /** After a run out of memory, or a failure inside the core, the worker's heap is spent (wasm
   * memory never shrinks) or may be broken: a new worker gets every model back as it was before
   * the run, and the error says so. */
  private recoverFrom(error: unknown): unknown {
    if (!(error instanceof PolylabError) || (error.code !== 'out-of-memory' && error.code !== 'internal')) return error;
    this.restart();
    return new PolylabError(`${error.message} (the engine was restarted; every model is as it was before)`, error.code);
  }

  /** Terminates the worker (cancelling whatever runs) and restores every model in a new one. */
  private restart(): void {
    this.worker.terminate();
    this.restarts++;
    const cancelled = new PolylabError('cancelled', 'cancelled');
    for (const w of this.pending.values()) w.reject(cancelled);
    this.pending.clear();
    this.start();
    const models = [...this.models.entries()];
    this.restoring = (async () => {
      for (const [handle, entry] of models) {
        const loaded = await this.send<LoadedModel>(
          { kind: 'loadSnapshot', bytes: entry.snapshot, options: {} },
          false,
        );
        this.models.set(handle, { local: loaded.model, snapshot: entry.snapshot });
      }
    })();
  }

  private send<T>(request: Request, transfer: boolean, onProgress?: Pending['onProgress']): Promise<T> {
    const id = this.nextRequest++;
    return new Promise<T>((resolve, reject) => {
      this.pending.set(id, { resolve: resolve as (v: unknown) => void, reject, onProgress });
      this.worker.postMessage({ id, request }, transfer ? transferablesOf(request) : []);
    });
  }

  /** Waits for any restore after a restart, then sends. */
  private async call<T>(request: Request, transfer = false, onProgress?: Pending['onProgress']): Promise<T> {
    await this.restoring;
    return this.send<T>(request, transfer, onProgress);
  }

  /** The worker's handle for a model, read only after any restore: a handle read before it
   * belongs to the terminated worker. */
  private async local(model: number): Promise<number> {
    await this.restoring;
    const entry = this.models.get(model);
    if (!entry) throw new PolylabError(`model ${model} does not exist (it may have been released)`, 'internal');
    return entry.local;
  }

  private adopt(loaded: LoadedModel, keepSnapshot: boolean): LoadedModel {
    const handle = this.nextModel++;
    this.models.set(handle, { local: loaded.model, snapshot: loaded.snapshot! });
    return { ...loaded, model: handle, snapshot: keepSnapshot ? loaded.snapshot : undefined };
  }

  samples(): Promise<SampleInfo[]> {
    return this.call({ kind: 'samples' });
  }

  operations(): Promise<OperationInfo[]> {
    return this.call({ kind: 'operations' });
  }

  parseParams(operation: string, given: Record<string, unknown>, asText: boolean): Promise<ParamValues> {
    return this.call({ kind: 'parseParams', operation, given, asText });
  }

  curve(request: CurveRequest): Promise<CurveDrawing> {
    return this.call({ kind: 'curve', request });
  }

  planar(request: PlanarRequest): Promise<PlanarDrawing> {
    return this.call({ kind: 'planar', request });
  }

  async loadBytes(bytes: Uint8Array, name: string, options: LoadOptions = {}): Promise<LoadedModel> {
    // The bytes are handed to the worker (transferred): the caller's copy becomes empty.
    const loaded = await this.call<LoadedModel>({ kind: 'loadBytes', bytes, name, options: { snapshot: true } }, true);
    return this.adopt(loaded, options.snapshot === true);
  }

  async loadArrays(positions: Float64Array, triangles: Uint32Array, options: LoadOptions = {}): Promise<LoadedModel> {
    const loaded = await this.call<LoadedModel>({
      kind: 'loadArrays',
      positions,
      triangles,
      options: { snapshot: true },
    });
    return this.adopt(loaded, options.snapshot === true);
  }

  async loadSample(name: string, options: LoadOptions = {}): Promise<LoadedModel> {
    const loaded = await this.call<LoadedModel>({ kind: 'loadSample', name, options: { snapshot: true } });
    return this.adopt(loaded, options.snapshot === true);
  }

  async loadSnapshot(bytes: Uint8Array, options: LoadOptions = {}): Promise<LoadedModel> {
    // Copied, not transferred: snapshots are kept by their owners (the history).
    const loaded = await this.call<LoadedModel>({ kind: 'loadSnapshot', bytes, options: {} });
    return this.adopt({ ...loaded, snapshot: bytes }, options.snapshot === true);
  }

  async run(
    model: number,
    operation: string,
    params: Record<string, ParamValue>,
    options: RunOptions & LoadOptions = {},
  ): Promise<RunResult> {
    const local = await this.local(model);
    // Checked after the wait: an abort during a restore had no listener to hear it.
    if (options.signal?.aborted) throw new PolylabError('cancelled', 'cancelled');
    const shared = this.cancelMode === 'shared-flag';
    const cancelFlag = shared ? new Int32Array(new SharedArrayBuffer(4)) : undefined;
    const onAbort = () => {
      if (cancelFlag) Atomics.store(cancelFlag, 0, 1);
      else this.restart();
    };
    options.signal?.addEventListener('abort', onAbort, { once: true });
    try {
      const result = await this.send<RunResult>(
        {
          kind: 'run',
          model: local,
          operation,
          params,
          options: { snapshot: true },
          cancelFlag,
          references: options.references,
        },
        false,
        options.onProgress,
      );
      const entry = this.models.get(model);
      if (entry) entry.snapshot = result.snapshot!;
      return { ...result, model, snapshot: options.snapshot ? result.snapshot : undefined };
    } catch (error) {
      throw this.recoverFrom(error);
    } finally {
      options.signal?.removeEventListener('abort', onAbort);
    }
  }

  async field(model: number, name: string): Promise<Float32Array> {
    return this.send({ kind: 'field', model: await this.local(model), name }, false);
  }

  async pick(model: number, origin: number[], direction: number[]): Promise<PickHit | null> {
    return this.send({ kind: 'pick', model: await this.local(model), origin, direction }, false);
  }

  async traceFrame(model: number, index: number): Promise<TraceFrame> {
    return this.send({ kind: 'traceFrame', model: await this.local(model), index }, false);
  }

  async vectorField(model: number, name: string): Promise<Float32Array> {
    return this.send({ kind: 'vectorField', model: await this.local(model), name }, false);
  }

  /** Also refreshes the snapshot kept for restarts, so the field survives one. */
  async setField(
    model: number,
    name: string,
    values: Float32Array | Float64Array,
    location: FieldLocation,
  ): Promise<MeshStats> {
    const local = await this.local(model);
    const stats = await this.send<MeshStats>({ kind: 'setField', model: local, name, values, location }, false);
    const snapshot = await this.send<Uint8Array>({ kind: 'snapshot', model: local }, false);
    const entry = this.models.get(model);
    if (entry) entry.snapshot = snapshot;
    return stats;
  }

  async exportModel(model: number, format: FileFormat, binary = true): Promise<Uint8Array> {
    return this.send({ kind: 'exportModel', model: await this.local(model), format, binary }, false);
  }

  async snapshot(model: number): Promise<Uint8Array> {
    return this.send<Uint8Array>({ kind: 'snapshot', model: await this.local(model) }, false);
  }

  threads(count?: number): Promise<number> {
    return this.call<number>({ kind: 'threads', count });
  }

  async failNextRunForTests(): Promise<void> {
    await this.call({ kind: 'failNextRun' });
  }

  async release(model: number): Promise<void> {
    await this.restoring;
    const entry = this.models.get(model);
    if (!entry) return;
    this.models.delete(model);
    await this.call({ kind: 'release', model: entry.local });
  }

  dispose(): void {
    this.worker.terminate();
    const error = new PolylabError('the engine was stopped', 'cancelled');
    for (const w of this.pending.values()) w.reject(error);
    this.pending.clear();
    this.models.clear();
  }
}
