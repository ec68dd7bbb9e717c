// The engine interface: models live in the core, addressed by number. LocalEngine runs the core
// in this thread (Node, tests, and inside the worker); WorkerEngine (client.ts) forwards the same
// calls to a Web Worker so the page never blocks.
import type { Core, CoreMesh, PickHit } from './core';
import {
  PolylabError,
  type CurveDrawing,
  type CurveRequest,
  type PlanarDrawing,
  type PlanarRequest,
  type FieldLocation,
  type FileFormat,
  type MeshArrays,
  type MeshStats,
  type OperationInfo,
  type Overlay,
  type ParamValue,
  type ParamValues,
  type RunInfo,
  type SampleInfo,
} from './types';

/** What a load returns: a handle to the model in the engine, its statistics and arrays. */
export interface LoadedModel {
  model: number;
  stats: MeshStats;
  arrays: MeshArrays;
  /** An exact image of the model (when asked for), to restore it with loadSnapshot. */
  snapshot?: Uint8Array;
}

/** A run's result: the changed model (same handle), what the operation reported, and the
 * values of the fields it produced. */
export interface RunResult extends LoadedModel, RunInfo {
  fieldValues: Record<string, Float32Array>;
  /** What to draw over the model: a structure's boxes or planes, found segments. */
  overlay: Overlay;
}

/** A traced run at one decision (Engine.traceFrame). */
export interface TraceFrame {
  overlay: Overlay;
  /** The model after that decision; null when the run does not change it along the way. */
  arrays: MeshArrays | null;
  stats: MeshStats | null;
}

export interface RunOptions {
  /** Called with the fraction done (0..1, rising) and a stage text, at most every 50 ms. */
  onProgress?: (fraction: number, stage: string) => void;
  /** Aborting cancels the run; the model stays as it was. */
  signal?: AbortSignal;
  /** Polled while the operation runs (how a worker reads its shared cancel flag). */
  shouldCancel?: () => boolean;
  /** Other models that model parameters may name (besides sample:NAME), as snapshots. */
  references?: Record<string, Uint8Array>;
}

export interface LoadOptions {
  /** Include a snapshot in the result. */
  snapshot?: boolean;
}

export interface Engine {
  samples(): Promise<SampleInfo[]>;
  operations(): Promise<OperationInfo[]>;
  /** The core's check of an operation's parameters (see Core.parseParams). */
  parseParams(operation: string, given: Record<string, unknown>, asText: boolean): Promise<ParamValues>;
  /** A control polygon's curve and its construction (see Core.curve). */
  curve(request: CurveRequest): Promise<CurveDrawing>;
  /** A point set's hull, triangulation, Voronoi cells and insertion steps (see Core.planar). */
  planar(request: PlanarRequest): Promise<PlanarDrawing>;
  loadBytes(bytes: Uint8Array, name: string, options?: LoadOptions): Promise<LoadedModel>;
  loadSample(name: string, options?: LoadOptions): Promise<LoadedModel>;
  loadSnapshot(bytes: Uint8Array, options?: LoadOptions): Promise<LoadedModel>;
  /** A model from positions (3 per vertex) and triangles (3 indices each; empty: points). */
  loadArrays(positions: Float64Array, triangles: Uint32Array, options?: LoadOptions): Promise<LoadedModel>;
  run(
    model: number,
    operation: string,
    params: Record<string, ParamValue>,
    options?: RunOptions & LoadOptions,
  ): Promise<RunResult>;
  field(model: number, name: string): Promise<Float32Array>;
  /** Where a ray first meets the model's surface, through its BVH (see CoreMesh.pick). */
  pick(model: number, origin: number[], direction: number[]): Promise<PickHit | null>;
  /** The model's last traced run at decision `index`: what it drew, and the model then. */
  traceFrame(model: number, index: number): Promise<TraceFrame>;
  vectorField(model: number, name: string): Promise<Float32Array>;
  /** Sets a scalar field; returns the model's updated statistics. */
  setField(
    model: number,
    name: string,
    values: Float32Array | Float64Array,
    location: FieldLocation,
  ): Promise<MeshStats>;
  exportModel(model: number, format: FileFormat, binary?: boolean): Promise<Uint8Array>;
  /** An exact image of the model, to pass to another run as a reference. */
  snapshot(model: number): Promise<Uint8Array>;
  /** Frees the model's C++ object. Idempotent. */
  release(model: number): Promise<void>;
  /** The threads the core's kernels use (1 in the single-threaded build); a count sets it
   * first (0: as many as the cores). Results do not depend on it. */
  threads(count?: number): Promise<number>;
  /** For tests: the next run fails as one out of memory does (std::bad_alloc in the core). */
  failNextRunForTests(): Promise<void>;
  /** Stops the engine and frees everything. */
  dispose(): void;
}

export class LocalEngine implements Engine {
  private models = new Map<number, CoreMesh>();
  private nextId = 1;

  constructor(private core: Core) {}

  async samples(): Promise<SampleInfo[]> {
    return this.core.samples();
  }

  async operations(): Promise<OperationInfo[]> {
    return this.core.operations();
  }

  async parseParams(operation: string, given: Record<string, unknown>, asText: boolean): Promise<ParamValues> {
    return this.core.parseParams(operation, given, asText);
  }

  async curve(request: CurveRequest): Promise<CurveDrawing> {
    return this.core.curve(request);
  }

  async planar(request: PlanarRequest): Promise<PlanarDrawing> {
    return this.core.planar(request);
  }

  async loadBytes(bytes: Uint8Array, name: string, options: LoadOptions = {}): Promise<LoadedModel> {
    return this.adopt(this.core.meshFromBytes(bytes, name), options);
  }

  async loadSample(name: string, options: LoadOptions = {}): Promise<LoadedModel> {
    return this.adopt(this.core.meshFromSample(name), options);
  }

  async loadArrays(positions: Float64Array, triangles: Uint32Array, options: LoadOptions = {}): Promise<LoadedModel> {
    if (triangles.length % 3 !== 0) throw new PolylabError('triangles must hold 3 vertex indices each', 'input');
    const offsets = Uint32Array.from({ length: triangles.length / 3 + 1 }, (_, f) => 3 * f);
    return this.adopt(this.core.meshFromArrays(positions, triangles, triangles.length ? offsets : []), options);
  }

  async loadSnapshot(bytes: Uint8Array, options: LoadOptions = {}): Promise<LoadedModel> {
    return this.adopt(this.core.meshFromSnapshot(bytes), options);
  }

  async run(
    model: number,
    operation: string,
    params: Record<string, ParamValue>,
    options: RunOptions & LoadOptions = {},
  ): Promise<RunResult> {
    const mesh = this.get(model);
    if (options.signal?.aborted) throw new PolylabError('cancelled', 'cancelled');
    const references: Record<string, CoreMesh> = {};
    let info: RunInfo;
    try {
      for (const [name, bytes] of Object.entries(options.references ?? {}))
        references[name] = this.core.meshFromSnapshot(bytes);
      info = mesh.run(
        operation,
        params,
        (fraction, stage) => {
          options.onProgress?.(fraction, stage);
          return options.signal?.aborted === true || options.shouldCancel?.() === true;
        },
        references,
      );
    } finally {
      for (const r of Object.values(references)) r.delete();
    }
    const fieldValues: Record<string, Float32Array> = {};
    for (const f of info.fields) fieldValues[f.name] = mesh.field(f.name);
    return {
      ...this.describe(model, mesh, options),
      ...info,
      fieldValues,
      overlay: mesh.overlay(),
    };
  }

  async field(model: number, name: string): Promise<Float32Array> {
    return this.get(model).field(name);
  }

  async pick(model: number, origin: number[], direction: number[]): Promise<PickHit | null> {
    return this.get(model).pick(origin, direction);
  }

  async traceFrame(model: number, index: number): Promise<TraceFrame> {
    const mesh = this.get(model);
    const overlay = mesh.traceOverlay(index);
    const then = mesh.traceModel(index);
    if (!then) return { overlay, arrays: null, stats: null };
    try {
      return { overlay, arrays: then.arrays(), stats: then.stats() };
    } finally {
      then.delete();
    }
  }

  async vectorField(model: number, name: string): Promise<Float32Array> {
    return this.get(model).vectorField(name);
  }

  async setField(
    model: number,
    name: string,
    values: Float32Array | Float64Array,
    location: FieldLocation,
  ): Promise<MeshStats> {
    const mesh = this.get(model);
    mesh.setField(name, values, location);
    return mesh.stats();
  }

  async exportModel(model: number, format: FileFormat, binary = true): Promise<Uint8Array> {
    return this.get(model).export(format, binary);
  }

  /** An exact image of the model (see Core.meshFromSnapshot). */
  async snapshot(model: number): Promise<Uint8Array> {
    return this.get(model).snapshot();
  }

  async threads(count?: number): Promise<number> {
    return this.core.threads(count);
  }

  async failNextRunForTests(): Promise<void> {
    this.core.failNextRunForWantOfMemory();
  }

  async release(model: number): Promise<void> {
    this.models.get(model)?.delete();
    this.models.delete(model);
  }

  dispose(): void {
    for (const m of this.models.values()) m.delete();
    this.models.clear();
  }

  /** Number of models held, for leak checks. */
  get modelCount(): number {
    return this.models.size;
  }

  private get(model: number): CoreMesh {
    const m = this.models.get(model);
    if (!m) throw new PolylabError(`model ${model} does not exist (it may have been released)`, 'internal');
    return m;
  }

  private describe(model: number, mesh: CoreMesh, options: LoadOptions): LoadedModel {
    return {
      model,
      stats: mesh.stats(),
      arrays: mesh.arrays(),
      snapshot: options.snapshot ? mesh.snapshot() : undefined,
    };
  }

  private adopt(mesh: CoreMesh, options: LoadOptions): LoadedModel {
    try {
      const model = this.nextId++;
      const loaded = this.describe(model, mesh, options);
      this.models.set(model, mesh);
      return loaded;
    } catch (error) {
      mesh.delete();
      throw error;
    }
  }
}
