// The only module that touches the wasm module: a thin, typed wrapper with argument checks
// before entering wasm and typed errors on the way out.
import createPolylabModule, { type PolylabWasmModule, type WasmMesh } from './generated/polylab.mjs';
import { checkBoundary, parseBoundary, parseBoundaryList } from './boundary_check';
import {
  FILE_FORMATS,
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

/** Where a ray meets a model: the point, its parameter along the ray, the face. */
export interface PickHit {
  point: number[];
  distance: number;
  face: number;
}

/** Called with progress; return true to cancel. */
export type ProgressCallback = (fraction: number, stage: string) => boolean | void;

export interface CoreOptions {
  /** The wasm bytes (Node, tests); in the browser use locateFile instead. */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /** Maps 'polylab.wasm' (and the threads build's worker script) to its URL. */
  locateFile?: (path: string, prefix: string) => string;
  /** The module's factory: the single-threaded build's unless given (browser_core.ts). */
  createModule?: typeof createPolylabModule;
  /** The threads build: the URL its pthread workers import the module from. */
  mainScriptUrlOrBlob?: string;
}

function call<T>(f: () => T): T {
  try {
    return f();
  } catch (error) {
    throw PolylabError.from(error);
  }
}

/** A mesh or point cloud held by the core. Call delete() when done with it. */
export class CoreMesh {
  constructor(private handle: WasmMesh | null) {}

  /** @internal */
  get live(): WasmMesh {
    if (!this.handle) throw new PolylabError('this model was already deleted', 'internal');
    return this.handle;
  }

  stats(): MeshStats {
    return parseBoundary(
      'MeshStats',
      call(() => this.live.statsJson()),
    );
  }

  arrays(): MeshArrays {
    const m = this.live;
    return call(() => {
      const t = m.triangulation();
      return {
        positions: m.positions(),
        normals: m.normals(),
        colors: m.colors(),
        triangles: t.triangles,
        triangleFaces: t.faces,
        edges: m.edges(),
        uvs: t.uvs,
        seams: m.seams(),
      };
    });
  }

  export(format: FileFormat, binary = true): Uint8Array {
    if (!FILE_FORMATS.includes(format)) throw new PolylabError(`unknown export format '${format}'`, 'input');
    return call(() => this.live.exportBytes(format, binary));
  }

  /** Runs a registered operation on this mesh (atomically: on error or cancel it is unchanged). */
  run(
    operation: string,
    params: Record<string, ParamValue> = {},
    progress?: ProgressCallback,
    references: Record<string, CoreMesh> = {},
  ): RunInfo {
    const callback = progress ? (f: number, stage: string) => progress(f, stage) === true : undefined;
    const others: Record<string, WasmMesh> = {};
    for (const [name, mesh] of Object.entries(references)) others[name] = mesh.live;
    return parseBoundary(
      'RunInfo',
      call(() => this.live.run(operation, JSON.stringify(params), callback, others)),
    );
  }

  /** Values of a scalar field, one per vertex or per face. */
  field(name: string): Float32Array {
    return call(() => this.live.field(name));
  }

  /** A direction field: 3 numbers per vertex. */
  vectorField(name: string): Float32Array {
    return call(() => this.live.vectorField(name));
  }

  /** Sets a scalar field from one value per vertex or face (a selection for smoothing, say). */
  setField(name: string, values: ArrayLike<number>, location: FieldLocation): void {
    const v = values instanceof Float64Array || values instanceof Float32Array ? values : Float64Array.from(values);
    call(() => this.live.setField(name, v, location));
  }

  /** An exact image of the model, to restore it later with Core.meshFromSnapshot. */
  snapshot(): Uint8Array {
    return call(() => this.live.snapshot());
  }

  clone(): CoreMesh {
    return new CoreMesh(call(() => this.live.clone()));
  }

  /** What the last run drew over the model: a structure's boxes or planes, found segments. */
  overlay(): Overlay {
    return call(() => this.live.overlay());
  }

  /** What the last traced run drew at the kept step at or before decision `index`. */
  traceOverlay(index: number): Overlay {
    return call(() => this.live.traceOverlay(index));
  }

  /** The model after decision `index` of the last traced run, or null if the run does not
   * change it along the way. */
  traceModel(index: number): CoreMesh | null {
    const handle = call(() => this.live.traceModel(index));
    return handle ? new CoreMesh(handle) : null;
  }

  /** The first point where the ray origin + t direction (t > 0) meets the surface, or null. */
  pick(origin: readonly number[], direction: readonly number[]): PickHit | null {
    if (origin.length !== 3 || direction.length !== 3 || ![...origin, ...direction].every(Number.isFinite))
      throw new PolylabError('a ray is an origin and a direction of 3 finite numbers each', 'input');
    const [ox, oy, oz] = origin,
      [dx, dy, dz] = direction;
    const hit = call(() => this.live.pick(ox, oy, oz, dx, dy, dz));
    return hit.length ? { point: [hit[0], hit[1], hit[2]], distance: hit[3], face: hit[4] } : null;
  }

  delete(): void {
    if (this.handle) {
      this.handle.delete();
      this.handle = null;
    }
  }

  get deleted(): boolean {
    return this.handle === null;
  }
}

/** The loaded core module. */
export class Core {
  constructor(readonly module: PolylabWasmModule) {}

  samples(): SampleInfo[] {
    return parseBoundaryList('SampleInfo', this.module.samplesJson());
  }

  meshFromBytes(bytes: Uint8Array, name: string): CoreMesh {
    if (!(bytes instanceof Uint8Array)) throw new PolylabError('file contents must be a Uint8Array', 'input');
    if (bytes.length === 0) throw new PolylabError(`'${name}' is empty`, 'io');
    return new CoreMesh(call(() => this.module.Mesh.fromBytes(bytes, name)));
  }

  meshFromSnapshot(bytes: Uint8Array): CoreMesh {
    return new CoreMesh(call(() => this.module.Mesh.fromSnapshot(bytes)));
  }

  operations(): OperationInfo[] {
    return parseBoundaryList('OperationInfo', this.module.operationsJson());
  }

  /**
   * The registry's check of an operation's parameters (the only implementation there is):
   * `given` as JSON values, or with `asText` as the text of a form or a link. Returns every
   * parameter's value with the defaults filled in; throws an input error naming what is wrong.
   */
  parseParams(operation: string, given: Record<string, unknown>, asText: boolean): ParamValues {
    const json = call(() => this.module.parseParams(operation, JSON.stringify(given), asText));
    const values = JSON.parse(json) as Record<string, unknown>;
    for (const value of Object.values(values)) checkBoundary('ParamValue', value);
    return values as ParamValues;
  }

  /** The curve editor's drawing of a control polygon (core/splines/curve_drawing.h). */
  curve(request: CurveRequest): CurveDrawing {
    return parseBoundary(
      'CurveDrawing',
      call(() => this.module.curveDrawingJson(JSON.stringify(request))),
    );
  }

  /** The 2D Delaunay view's drawing of a point set (core/delaunay/planar_drawing.h). */
  planar(request: PlanarRequest): PlanarDrawing {
    return parseBoundary(
      'PlanarDrawing',
      call(() => this.module.planarDrawingJson(JSON.stringify(request))),
    );
  }

  meshFromSample(name: string): CoreMesh {
    return new CoreMesh(call(() => this.module.Mesh.fromSample(name)));
  }

  /**
   * A mesh from flat arrays: positions (3 per vertex), faceOffsets (the start of each face in
   * indices, plus the end; empty for triangles), indices.
   */
  meshFromArrays(
    positions: ArrayLike<number>,
    indices: ArrayLike<number> = [],
    faceOffsets: ArrayLike<number> = [],
  ): CoreMesh {
    if (positions.length % 3 !== 0) throw new PolylabError('positions must hold 3 numbers per vertex', 'input');
    const p =
      positions instanceof Float64Array || positions instanceof Float32Array ? positions : Float64Array.from(positions);
    const i = indices instanceof Uint32Array ? indices : Uint32Array.from(indices);
    const o = faceOffsets instanceof Uint32Array ? faceOffsets : Uint32Array.from(faceOffsets);
    return new CoreMesh(call(() => this.module.Mesh.fromArrays(p, o, i)));
  }

  /** Live C++ objects, for leak checks in tests. */
  liveObjects(): number {
    return this.module.liveMeshCount();
  }

  /** For tests: the next run throws std::bad_alloc, as one out of memory does. */
  failNextRunForWantOfMemory(): void {
    this.module.failNextRunForWantOfMemory();
  }

  /** The threads the kernels use (1 in the single-threaded build); a count sets it first (0: as
   * many as the cores). The results do not depend on it. */
  threads(count?: number): number {
    if (count !== undefined) this.module.setThreadCount(count);
    return this.module.threadCount();
  }

  /** Bytes of the wasm heap in use (allocated and not freed), for leak checks in tests. */
  heapBytesInUse(): number {
    return this.module.heapBytesInUse();
  }
}

export async function loadCore(options: CoreOptions = {}): Promise<Core> {
  const { createModule = createPolylabModule, ...moduleOptions } = options;
  return new Core(await createModule(moduleOptions));
}
