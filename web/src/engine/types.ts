// Plain data types shared by the engine, the worker protocol, the API and the UI.

/** Statistics of a model, as computed by the core (core/mesh/stats.h). */
export interface MeshStats {
  vertices: number;
  edges: number;
  faces: number;
  components: number;
  boundary_loops: number;
  genus: number;
  euler_characteristic: number;
  manifold: boolean;
  point_cloud: boolean;
  triangle_mesh: boolean;
  max_face_degree: number;
  isolated_vertices: number;
  bbox: { min: number[]; max: number[]; diagonal: number };
  area: number;
  volume?: number;
  edge_length: { min: number; max: number; mean: number; stddev: number };
  attributes: { normals: boolean; colors: boolean; texcoords: boolean };
  /** Scalar fields on the model (curvature, distance, ...). */
  fields: FieldInfo[];
  /** Direction fields on the vertices (principal directions), by name. */
  vector_fields: string[];
  repairs: {
    non_manifold_edges: number;
    inconsistent_edges: number;
    non_manifold_vertices: number;
    added_vertices: number;
    degenerate_faces: number;
  };
  /** What the file reader skipped or could not read (a file that ends early, unknown elements). */
  warnings: string[];
}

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

export type FieldLocation = 'vertex' | 'face';

export interface FieldInfo {
  name: string;
  location: FieldLocation;
}

export type ParamType = 'int' | 'float' | 'bool' | 'choice' | 'text' | 'model';
export type ParamValue = number | boolean | string;

/** One parameter of an operation, from the core's registry. */
export interface ParamInfo {
  name: string;
  type: ParamType;
  default: ParamValue;
  min?: number;
  max?: number;
  choices?: string[];
  unit?: string;
  help: string;
}

/** One operation of the core's registry. */
export interface OperationInfo {
  name: string;
  topic: string;
  description: string;
  /** What it works on: 'mesh', 'points' or 'any'. */
  input: 'mesh' | 'points' | 'any';
  params: ParamInfo[];
}

/** What an operation reports besides the changed model. */
export interface RunInfo {
  /** Figures such as counts and errors; per produced field its min, max, mean and median. */
  figures: Record<string, unknown>;
  /** Fields the operation wrote. */
  fields: FieldInfo[];
  seconds: number;
}

export interface SampleInfo {
  name: string;
  description: string;
  pointCloud: boolean;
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
