// A spatial structure's boxes as line segments for the 3D view: the partition of space at one
// depth of the tree (the nodes at that depth, and the leaves above it), so the slider walks
// down the tree level by level. Boxes may be oriented (an OBB tree's).

/** Numbers per box: centre xyz, three half axes xyz, depth, leaf (1 or 0). */
export const BOX_STRIDE = 14;

/** The deepest level among the boxes (0 for none). */
export function deepestLevel(boxes: Float32Array): number {
  let deepest = 0;
  for (let b = 12; b < boxes.length; b += BOX_STRIDE) deepest = Math.max(deepest, boxes[b]);
  return deepest;
}

/** The twelve edges of every box of the partition at `depth`, two points (6 numbers) each. */
export function boxEdges(boxes: Float32Array, depth: number): Float32Array {
  const chosen: number[] = [];
  for (let b = 0; b + BOX_STRIDE <= boxes.length; b += BOX_STRIDE) {
    const level = boxes[b + 12],
      leaf = boxes[b + 13] === 1;
    if (level === depth || (leaf && level < depth)) chosen.push(b);
  }
  const out = new Float32Array(chosen.length * 12 * 6);
  let o = 0;
  for (const b of chosen) {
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
