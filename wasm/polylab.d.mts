// Hand-written types of the Emscripten module built from wasm/bindings.cpp. Copied next to the
// generated polylab.mjs by the build. Only web/src/engine/core.ts imports the module.

/** core/ops/overlay.h: boxes (centre, three half axes, depth, flags: 14 numbers each),
 * segments (two points, flags: 7 each), planes (depth, flags, n, n corners). Flags: 1 leaf, 2 marked. */
export interface WasmOverlay {
  boxes: Float32Array;
  segments: Float32Array;
  planes: Float32Array;
}

export interface WasmMesh {
  clone(): WasmMesh;
  statsJson(): string;
  vertexCount(): number;
  faceCount(): number;
  positions(): Float32Array;
  normals(): Float32Array;
  colors(): Float32Array;
  triangulation(): { triangles: Uint32Array; faces: Uint32Array; uvs: Float32Array };
  /** Texture seams: 2 vertex indices per edge where the corner UVs differ across it. */
  seams(): Uint32Array;
  edges(): Uint32Array;
  exportBytes(format: string, binary: boolean): Uint8Array;
  /** The first hit of a ray, through the mesh's BVH: [x, y, z, t, face], or empty. */
  pick(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): Float64Array;
  /** What the last run drew over the model (core/ops/overlay.h); empty arrays if nothing. */
  overlay(): WasmOverlay;
  /** What the last traced run drew at the kept step at or before decision `index`. */
  traceOverlay(index: number): WasmOverlay;
  /** The model after decision `index` of the last traced run, or null if it does not change. */
  traceModel(index: number): WasmMesh | null;
  /** Runs an operation; params is a JSON object; progress returns true to cancel. Returns JSON. */
  run(
    name: string,
    params: string,
    progress: ((fraction: number, stage: string) => boolean) | undefined,
    references: Record<string, WasmMesh> | undefined,
  ): string;
  field(name: string): Float32Array;
  vectorField(name: string): Float32Array;
  setField(name: string, values: Float32Array | Float64Array, location: 'vertex' | 'face'): void;
  snapshot(): Uint8Array;
  delete(): void;
  isDeleted(): boolean;
}

export interface WasmMeshStatic {
  fromBytes(bytes: Uint8Array, name: string): WasmMesh;
  fromArrays(positions: Float64Array | Float32Array, offsets: Uint32Array, indices: Uint32Array): WasmMesh;
  fromSample(name: string): WasmMesh;
  fromSnapshot(bytes: Uint8Array): WasmMesh;
}

export interface PolylabWasmModule {
  Mesh: WasmMeshStatic;
  samplesJson(): string;
  operationsJson(): string;
  /** The boundary schema (core/ops/boundary_schema.h) as JSON. */
  schemaJson(): string;
  /** The registry's parameter check: given (JSON object; values as text when asText) -> every
   * parameter's value, defaults filled in, as JSON. Throws InputError naming what is wrong. */
  parseParams(operation: string, given: string, asText: boolean): string;
  /** The curve editor's drawing (CurveDrawing JSON) of a CurveRequest (JSON). */
  curveDrawingJson(request: string): string;
  planarDrawingJson(request: string): string;
  /** Mesh objects created and not yet deleted. */
  liveMeshCount(): number;
  /** Bytes of the heap allocated and not freed (mallinfo's uordblks). */
  heapBytesInUse(): number;
  /** For tests: the next Mesh.run throws std::bad_alloc, as a run out of memory does. */
  failNextRunForWantOfMemory(): void;
  /** core/parallel's thread count: 1 in the build without pthreads. */
  threadCount(): number;
  /** Sets it (0: as many as the cores); the results do not depend on it. */
  setThreadCount(count: number): void;
  HEAPU8: Uint8Array;
}

export interface ModuleOptions {
  wasmBinary?: ArrayBuffer | Uint8Array;
  locateFile?: (path: string, prefix: string) => string;
  /** The threads build: where its pthread workers import this module from. */
  mainScriptUrlOrBlob?: string;
}

export default function createPolylabModule(options?: ModuleOptions): Promise<PolylabWasmModule>;
