// What the views show, as one plain object the app derives from its state: the model and its
// arrays, the view settings, the field in colour, overlays, the scene, the last result. Views
// are functions of it (they redraw what changed), so a new view needs nothing but this and its
// registration (builtin_views.ts).
import type { FieldLocation, MeshArrays, MeshStats, Overlay, RunInfo } from '../engine/types';
import type { Colormap } from './colormap';

export type Shading = 'smooth' | 'flat';

export interface ViewSettings {
  shading: Shading;
  wireframe: boolean;
  /** Point size in CSS pixels, for point clouds. */
  pointSize: number;
  /** A checkerboard texture through the model's UVs, if it has them. */
  checker: boolean;
}

export interface DisplayedModel {
  /** Changes whenever the geometry does (a new object per load, run or restore). */
  arrays: MeshArrays;
  stats: MeshStats;
  name: string;
  /** Changes when a different model is opened (views fit it then; a run keeps the camera). */
  opening: number;
}

/** A scalar field shown in colour. */
export interface DisplayedField {
  name: string;
  location: FieldLocation;
  values: Float32Array;
  colormap: Colormap;
  /** Percent clipped at each end of the range. */
  clamp: number;
}

/** Segments drawn at the vertices: directions (centred, no sign) or normals (from the vertex). */
export interface DirectionOverlay {
  directions: Float32Array;
  color: number;
  length: number;
  centred: boolean;
}

export interface SceneModelDisplay {
  arrays: MeshArrays;
  color: number;
  visible: boolean;
}

/** A control net drawn over the model: its edges and points, one of them picked out. */
export interface NetOverlay {
  /** 3 per point. */
  positions: Float32Array;
  /** 2 point indices per edge. */
  edges: Uint32Array;
  /** The point being dragged, or -1. */
  selected: number;
}

export interface PointPair {
  from: number[];
  to?: number[];
}

export interface Display {
  model: DisplayedModel | null;
  /** Geometry shown in place of the model's for a while (a subdivision level), or null. */
  preview: MeshArrays | null;
  settings: ViewSettings;
  field: DisplayedField | null;
  overlays: DirectionOverlay[];
  scene: SceneModelDisplay[];
  /** Point pairs being picked, and the size of their markers (model units). */
  pairs: PointPair[];
  pairSize: number;
  /** The UV layout is asked for (shown when the model has UVs). */
  uv: boolean;
  /** The curve editor is asked for, with its polygon (shared/curve_spec.ts; '' to start). */
  curves: boolean;
  curve: string;
  /** The 2D Delaunay view is asked for, with its points (shared/planar_spec.ts; '' to start). */
  delaunay: boolean;
  sites: string;
  /** What the last run drew over the model (view/overlay_lines.ts) and the depth of its tree
   * shown, or null. */
  overlay: { data: Overlay; depth: number } | null;
  /** The control net being edited, or null. */
  net: NetOverlay | null;
  /** The last operation's result, for its plots. */
  result: { operation: string; info: RunInfo } | null;
}

export const EMPTY_DISPLAY: Display = {
  model: null,
  preview: null,
  settings: { shading: 'smooth', wireframe: false, pointSize: 2, checker: false },
  field: null,
  overlays: [],
  scene: [],
  pairs: [],
  pairSize: 0,
  uv: false,
  curves: false,
  curve: '',
  delaunay: false,
  sites: '',
  overlay: null,
  net: null,
  result: null,
};

/** The per-iteration series of a result worth plotting (ICP's RMS, say), or null. */
export function iterationSeries(result: Display['result']): { name: string; values: number[] } | null {
  if (!result) return null;
  for (const [key, value] of Object.entries(result.info.figures)) {
    if (!key.endsWith('_per_iteration') || !Array.isArray(value) || value.length < 2) continue;
    const values = value.map(Number);
    if (values.every(Number.isFinite)) return { name: key.replace(/_per_iteration$/, '').replace(/_/g, ' '), values };
  }
  return null;
}
