// What an operation drew over the model (core/ops/overlay.h) as lines for the 3D view. Boxes
// show the partition of space at one depth of their tree (the nodes at that depth, and the
// leaves above it), planes the cuts above that depth (the cells at it), so the depth slider
// walks down the tree level by level. Marked boxes and segments (the nodes a query opened, a
// rejected match) go in the second colour, marked boxes at every level down to the depth. Boxes may be oriented (an OBB tree's).
import type { Overlay } from '../engine/types';

/** Numbers per box: centre xyz, three half axes xyz, depth, flags. */
export const BOX_STRIDE = 14;
/** Numbers per segment: two points, flags. */
export const SEGMENT_STRIDE = 7;
/** Flag bits (core/ops/overlay.h). */
export const LEAF = 1;
export const MARKED = 2;

export interface OverlayLines {
  /** Segments, two points (6 numbers) each, in the first colour and in the second. */
  plain: Float32Array;
  marked: Float32Array;
  /** Triangles (9 numbers each) filling the planes, drawn faintly. */
  fill: Float32Array;
}

export function isEmptyOverlay(o: Overlay): boolean {
  return o.boxes.length === 0 && o.segments.length === 0 && o.planes.length === 0;
}

/** Calls visit(offset, corners) for each polygon of the planes. */
function eachPolygon(planes: Float32Array, visit: (at: number, corners: number) => void): void {
  for (let at = 0; at + 3 <= planes.length; at += 3 + 3 * planes[at + 2]) visit(at, planes[at + 2]);
}

/** The deepest level the slider reaches: the deepest box, or one below the deepest plane. */
export function deepestLevel(o: Overlay): number {
  let deepest = 0;
  for (let b = 12; b < o.boxes.length; b += BOX_STRIDE) deepest = Math.max(deepest, o.boxes[b]);
  eachPolygon(o.planes, (at) => (deepest = Math.max(deepest, o.planes[at] + 1)));
  return deepest;
}

/** The overlay's lines at `depth` of its tree. */
export function overlayLines(o: Overlay, depth: number): OverlayLines {
  const plain: number[] = [],
    marked: number[] = [],
    fill: number[] = [];
  const boxes = o.boxes;
  for (let b = 0; b + BOX_STRIDE <= boxes.length; b += BOX_STRIDE) {
    const level = boxes[b + 12],
      flags = boxes[b + 13];
    // Marked boxes (a query's path) show at every level down to the depth.
    const shown = flags & MARKED ? level <= depth : level === depth || (flags & LEAF && level < depth);
    if (!shown) continue;
    const out = flags & MARKED ? marked : plain;
    // Corner i is the centre plus or minus each half axis, by the bits of i.
    const corner = (i: number) =>
      [0, 1, 2].map(
        (k) =>
          boxes[b + k] +
          (i & 1 ? 1 : -1) * boxes[b + 3 + k] +
          (i & 2 ? 1 : -1) * boxes[b + 6 + k] +
          (i & 4 ? 1 : -1) * boxes[b + 9 + k],
      );
    // Corners differing in one bit are joined: four edges along each axis.
    for (let i = 0; i < 8; ++i) for (const bit of [1, 2, 4]) if (!(i & bit)) out.push(...corner(i), ...corner(i | bit));
  }
  const s = o.segments;
  for (let at = 0; at + SEGMENT_STRIDE <= s.length; at += SEGMENT_STRIDE)
    (s[at + 6] & MARKED ? marked : plain).push(...s.subarray(at, at + 6));
  const p = o.planes;
  eachPolygon(p, (at, n) => {
    if (p[at] >= depth) return;
    const out = p[at + 1] & MARKED ? marked : plain;
    const c = (i: number) => p.subarray(at + 3 + 3 * (i % n), at + 6 + 3 * (i % n));
    for (let i = 0; i < n; ++i) out.push(...c(i), ...c(i + 1));
    for (let i = 1; i + 1 < n; ++i) fill.push(...c(0), ...c(i), ...c(i + 1));
  });
  return { plain: new Float32Array(plain), marked: new Float32Array(marked), fill: new Float32Array(fill) };
}
