// Plain data types shared by the engine, the worker protocol, the API and the UI. The types of
// the JSON the core sends (statistics, the catalogue, run results, samples) are generated from
// the core's schema (generated/boundary.ts); the flat arrays are the bindings' own.
import type { ParamValue } from './generated/boundary';

export type {
  CurveDrawing,
  CurveRequest,
  Effect,
  FieldInfo,
  FieldLocation,
  InputKind,
  JsonValue,
  MeshStats,
  OperationInfo,
  PlanarCircle,
  PlanarDrawing,
  PlanarEvent,
  PlanarEventKind,
  PlanarRequest,
  ParamInfo,
  ParamType,
  ParamValue,
  RunInfo,
  SampleInfo,
  TraceInfo,
  TraceStepInfo,
} from './generated/boundary';

/** What a run drew over the model (core/ops/overlay.h; view/overlay_lines.ts reads it). */
export interface Overlay {
  /** Centre, three half axes, depth, flags: 14 numbers per box. */
  boxes: Float32Array;
  /** Two points, flags: 7 numbers per segment. */
  segments: Float32Array;
  /** Depth, flags, corner count n, n corners: per convex polygon. */
  planes: Float32Array;
}

/** Parameter values by name, as an operation runs with them. */
export type ParamValues = Record<string, ParamValue>;

/** Flat arrays ready for a Three.js BufferGeometry. */
export interface MeshArrays {
  /** 3 per vertex. */
  positions: Float32Array;
  /** 3 per vertex, unit length. */
  normals: Float32Array;
  /** 3 per vertex (RGB in [0, 1]), or empty. */
  colors: Float32Array;
  /** 3 vertex indices per triangle; polygons are triangulated for display. */
  triangles: Uint32Array;
  /** For each triangle, the index of the model face it belongs to (for per-face fields). */
  triangleFaces: Uint32Array;
  /** 2 vertex indices per edge of the polygons. */
  edges: Uint32Array;
  /** UVs of the triangle corners, 6 per triangle (in the order of `triangles`), or empty. */
  uvs: Float32Array;
  /** 2 vertex indices per texture-seam edge (where corner UVs differ across the edge). */
  seams: Uint32Array;
}

/** The file formats Polylab reads and writes, by extension. */
export const FILE_FORMATS = ['ply', 'obj', 'off', 'stl', 'glb', 'gltf', 'xyz'] as const;
export type FileFormat = (typeof FILE_FORMATS)[number];

/** Kinds of failure, from the core's exception types. */
export type ErrorCode = 'io' | 'input' | 'cancelled' | 'out-of-memory' | 'internal';

/** Every failure Polylab reports, with a message a user can act on. */
export class PolylabError extends Error {
  readonly code: ErrorCode;
  constructor(message: string, code: ErrorCode) {
    super(message);
    this.name = 'PolylabError';
    this.code = code;
  }

  /** Maps an Error thrown by the wasm module (its name says which C++ exception) to a code. */
  static from(error: unknown): PolylabError {
    if (error instanceof PolylabError) return error;
    const name = error instanceof Error ? error.name : '';
    const message = error instanceof Error ? error.message : String(error);
    const codes: Record<string, ErrorCode> = {
      IoError: 'io',
      InputError: 'input',
      Cancelled: 'cancelled',
      OutOfMemory: 'out-of-memory',
    };
    return new PolylabError(message, codes[name] ?? 'internal');
  }
}
