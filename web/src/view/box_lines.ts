// A spatial structure's boxes as line segments for the 3D view: the partition of space at one
// depth of the tree (the nodes at that depth, and the leaves above it), so the slider walks
// down the tree level by level.

/** Numbers per box: lo xyz, hi xyz, depth, leaf (1 or 0). */
export const BOX_STRIDE = 8;

/** The deepest level among the boxes (0 for none). */
export function deepestLevel(boxes: Float32Array): number {
  let deepest = 0;
  for (let b = 6; b < boxes.length; b += BOX_STRIDE) deepest = Math.max(deepest, boxes[b]);
  return deepest;
}

/** The twelve edges of every box of the partition at `depth`, two points (6 numbers) each. */
export function boxEdges(boxes: Float32Array, depth: number): Float32Array {
  const chosen: number[] = [];
  for (let b = 0; b + BOX_STRIDE <= boxes.length; b += BOX_STRIDE) {
    const level = boxes[b + 6],
      leaf = boxes[b + 7] === 1;
    if (level === depth || (leaf && level < depth)) chosen.push(b);
  }
  const out = new Float32Array(chosen.length * 12 * 6);
  let o = 0;
  for (const b of chosen) {
    const lo = [boxes[b], boxes[b + 1], boxes[b + 2]],
      hi = [boxes[b + 3], boxes[b + 4], boxes[b + 5]];
    const corner = (i: number) => [i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]];
    // Corners differing in one bit are joined: 4 edges along each axis.
    for (let i = 0; i < 8; ++i)
      for (const bit of [1, 2, 4])
        if (!(i & bit)) {
          out.set(corner(i), o);
          out.set(corner(i | bit), o + 3);
          o += 6;
        }
  }
  return out;
}
