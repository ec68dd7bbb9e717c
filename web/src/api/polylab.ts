// The scripting API for course exercises and the browser console:
//
//   const model = await Polylab.load('sample:bunny');
//   const result = await model.run('mesh.fill_holes', { max_hole_edges: 100 });
//   console.log(model.stats().genus, result.figures);
//   const ply = await model.export('ply');
//
// The same module works in the browser (backed by the page's Web Worker) and in Node (backed
// by the wasm module in-process; see node.ts). Every failure is a PolylabError with a code.
import type { Engine, LoadedModel, RunOptions } from '../engine/engine';
import {
  PolylabError,
  type FieldLocation,
  type FileFormat,
  type MeshArrays,
  type MeshStats,
  type OperationInfo,
  type ParamValue,
  type RunInfo,
  type SampleInfo,
} from '../engine/types';

import { parseSourceText, urlFileName } from '../shared/source';

export { PolylabError } from '../engine/types';
export type {
  ErrorCode,
  FieldInfo,
  FileFormat,
  MeshArrays,
  MeshStats,
  OperationInfo,
  ParamInfo,
  ParamValue,
  RunInfo,
  SampleInfo,
} from '../engine/types';

/** Where a model comes from: 'sample:NAME' (or a bare sample name), an http(s) URL (also as
 * url:https://…, the older link form), a file path (Node only), or the file's bytes. */
export type Source = string | Uint8Array | ArrayBuffer | Blob;

/** Options for running an operation. */
export interface RunCallOptions {
  /** Called with the fraction done (0..1) and a stage text while the operation runs. */
  onProgress?: (fraction: number, stage: string) => void;
  /** Aborting cancels the operation; the model is left as it was. */
  signal?: AbortSignal;
}

/** A model (mesh or point cloud) held by the engine. */
export interface ModelLike {
  /** The name it was loaded under ("bunny", "scan.ply"). */
  readonly name: string;
  /** Statistics: vertices, faces, components, genus, bounding box, fields, ... */
  stats(): MeshStats;
  /**
   * Runs an operation from the registry (see Polylab.operations()) on this model. A parameter
   * that names another model (the reference of measure.distance) takes a sample name
   * ('sample:bunny') or another Model of the same Polylab.
   */
  run(operation: string, params?: Record<string, ParamValue | ModelLike>, options?: RunCallOptions): Promise<RunInfo>;
  /** Flat arrays for rendering (positions, normals, triangles, edges). */
  toArrays(): MeshArrays;
  /** Values of a scalar field, one per vertex or per face. */
  field(name: string): Promise<Float32Array>;
  /** A direction field (such as principal_direction_max): 3 numbers per vertex. */
  vectorField(name: string): Promise<Float32Array>;
  /** The model in a file format. */
  export(format: FileFormat, options?: { binary?: boolean }): Promise<Uint8Array>;
}

/** Reads the bytes a Source names; supplied per environment (fetch in browsers, fs in Node). */
export type SourceReader = (source: string) => Promise<{ bytes: Uint8Array; name: string }>;

export class Model implements ModelLike {
  private loaded: LoadedModel;
  private disposed = false;

  /** @internal Created by Polylab.load. */
  constructor(
    private engine: Engine,
    loaded: LoadedModel,
    readonly name: string,
  ) {
    this.loaded = loaded;
  }

  stats(): MeshStats {
    this.check();
    return this.loaded.stats;
  }

  async run(
    operation: string,
    params: Record<string, ParamValue | ModelLike> = {},
    options: RunCallOptions = {},
  ): Promise<RunInfo> {
    this.check();
    const values: Record<string, ParamValue> = {};
    const references: Record<string, Uint8Array> = {};
    for (const [key, value] of Object.entries(params)) {
      if (!(value instanceof Model)) {
        values[key] = value as ParamValue;
        continue;
      }
      if (value.engine !== this.engine)
        throw new PolylabError(`${operation}: '${key}' is a model of another Polylab instance`, 'input');
      value.check();
      const name = `model:${key}`;
      references[name] = await this.engine.snapshot(value.loaded.model);
      values[key] = name;
    }
    const runOptions: RunOptions = { onProgress: options.onProgress, signal: options.signal, references };
    const result = await this.engine.run(this.loaded.model, operation, values, runOptions);
    this.loaded = result;
    return {
      figures: result.figures,
      fields: result.fields,
      dropped_fields: result.dropped_fields,
      seconds: result.seconds,
      trace: result.trace,
    };
  }

  /** An independent copy (its fields too), as the model is now. */
  async clone(): Promise<Model> {
    this.check();
    const copy = await this.engine.loadSnapshot(await this.engine.snapshot(this.loaded.model));
    return new Model(this.engine, copy, this.name);
  }

  toArrays(): MeshArrays {
    this.check();
    return this.loaded.arrays;
  }

  field(name: string): Promise<Float32Array> {
    this.check();
    return this.engine.field(this.loaded.model, name);
  }

  vectorField(name: string): Promise<Float32Array> {
    this.check();
    return this.engine.vectorField(this.loaded.model, name);
  }

  /**
   * Sets a scalar field, one value per vertex or per face: for example a selection that the
   * smoothing operations take as their `selection` parameter.
   */
  async setField(name: string, values: ArrayLike<number>, location: FieldLocation = 'vertex'): Promise<void> {
    this.check();
    const v = values instanceof Float32Array || values instanceof Float64Array ? values : Float64Array.from(values);
    this.loaded = { ...this.loaded, stats: await this.engine.setField(this.loaded.model, name, v, location) };
  }

  export(format: FileFormat, options: { binary?: boolean } = {}): Promise<Uint8Array> {
    this.check();
    return this.engine.exportModel(this.loaded.model, format, options.binary ?? true);
  }

  /** Frees the model in the engine. */
  async dispose(): Promise<void> {
    if (this.disposed) return;
    this.disposed = true;
    await this.engine.release(this.loaded.model);
  }

  private check(): void {
    if (this.disposed) throw new PolylabError(`the model '${this.name}' was disposed`, 'input');
  }
}

/** The Polylab entry point. */
export class PolylabApi {
  private samplesCache: SampleInfo[] | null = null;

  constructor(
    private engineProvider: () => Engine | Promise<Engine>,
    private reader: SourceReader,
  ) {}

  /**
   * A model from arrays: positions (3 numbers per vertex) and triangles (3 vertex indices
   * each; none for a point cloud), such as a model's toArrays() with positions of one's own.
   */
  async fromArrays(positions: ArrayLike<number>, triangles: ArrayLike<number> = [], name = 'arrays'): Promise<Model> {
    const engine = await this.engineProvider();
    const p = Float64Array.from(positions);
    if (p.length % 3 !== 0 || !p.every(Number.isFinite))
      throw new PolylabError('positions must be finite numbers, 3 per vertex', 'input');
    const t = Uint32Array.from(triangles);
    if (t.some((i) => i >= p.length / 3))
      throw new PolylabError(`a triangle names a vertex beyond the ${p.length / 3} given`, 'input');
    return new Model(engine, await engine.loadArrays(p, t), name);
  }

  /** Loads a model: a sample, a URL, a file path (Node) or file bytes. */
  async load(source: Source, options: { name?: string } = {}): Promise<Model> {
    const engine = await this.engineProvider();
    if (typeof source === 'string') {
      const sample = source.startsWith('sample:') ? source.slice(7) : source;
      const samples = await this.samples();
      if (samples.some((s) => s.name === sample)) {
        return new Model(engine, await engine.loadSample(sample), options.name ?? sample);
      }
      if (source.startsWith('sample:')) {
        throw new PolylabError(
          `unknown sample '${sample}'; the samples are ${samples.map((s) => s.name).join(', ')}`,
          'input',
        );
      }
      // The one syntax for models (shared/source.ts): a plain address or the older url: form.
      const address = parseSourceText(source);
      const { bytes, name } = await this.reader(address?.kind === 'url' ? address.url : source);
      return new Model(engine, await engine.loadBytes(bytes, options.name ?? name), options.name ?? name);
    }
    const bytes =
      source instanceof Uint8Array
        ? source.slice()
        : source instanceof ArrayBuffer
          ? new Uint8Array(source.slice(0))
          : new Uint8Array(await source.arrayBuffer());
    const name = options.name ?? ((source as { name?: unknown }).name as string | undefined) ?? 'model.ply';
    return new Model(engine, await engine.loadBytes(bytes, name), name);
  }

  /** Every operation with its parameters (name, type, default, range, help). */
  async operations(): Promise<OperationInfo[]> {
    return (await this.engineProvider()).operations();
  }

  /** The threads the core's kernels use (1 where the page is not cross-origin isolated, and in
   * Node); a count sets it first (0: one per core). Results do not depend on it. */
  async threads(count?: number): Promise<number> {
    return (await this.engineProvider()).threads(count);
  }

  /** The built-in samples. */
  async samples(): Promise<SampleInfo[]> {
    if (!this.samplesCache) this.samplesCache = await (await this.engineProvider()).samples();
    return this.samplesCache;
  }
}

/** A SourceReader for browsers: fetches http(s) URLs (the server must allow CORS). */
export const fetchReader: SourceReader = async (source) => {
  let url: URL;
  try {
    url = new URL(source, typeof location !== 'undefined' ? location.href : undefined);
  } catch {
    throw new PolylabError(`'${source.slice(0, 80)}' is neither a sample nor a URL`, 'input');
  }
  if (url.protocol !== 'http:' && url.protocol !== 'https:') {
    throw new PolylabError(`only http(s) URLs can be loaded, not '${url.protocol}'`, 'input');
  }
  let response: Response;
  try {
    response = await fetch(url.href);
  } catch (error) {
    throw new PolylabError(
      `cannot fetch ${url.href}: ${(error as Error).message} (the server may not allow cross-origin requests)`,
      'io',
    );
  }
  if (!response.ok) throw new PolylabError(`cannot fetch ${url.href}: HTTP ${response.status}`, 'io');
  const name = urlFileName(url.href);
  return { bytes: new Uint8Array(await response.arrayBuffer()), name };
};
