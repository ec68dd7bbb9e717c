import { describe, expect, it } from 'vitest';
import { deepestLevel, LEAF, MARKED, overlayLines } from '../../web/src/view/overlay_lines';

// A unit box at depth 0 split into two leaves at depth 1 (the right one marked), a plain and a
// marked segment, and two planes: a square at depth 0 and a triangle at depth 2.
const box = (cx: number, hx: number, depth: number, flags: number) => [
  cx,
  0,
  0,
  hx,
  0,
  0,
  0,
  1,
  0,
  0,
  0,
  1,
  depth,
  flags,
];
const overlay = {
  boxes: new Float32Array([...box(0, 1, 0, MARKED), ...box(-0.5, 0.5, 1, LEAF), ...box(0.5, 0.5, 1, LEAF | MARKED)]),
  segments: new Float32Array([0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 2, 2, 2, MARKED]),
  planes: new Float32Array([0, 0, 4, 0, -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 2, 0, 3, 0, 0, 0, 1, 0, 0, 0, 1, 0]),
};

describe('overlay lines', () => {
  it('draws the partition at the slider depth, marked parts in the second colour', () => {
    expect(deepestLevel(overlay)).toBe(3); // one below the deepest plane
    const top = overlayLines(overlay, 0);
    // The root box (12 edges, marked: a query opened it) and the segments; no plane is above depth 0.
    expect(top.plain.length).toBe(6);
    expect(top.marked.length).toBe(12 * 6 + 6);
    expect(top.fill.length).toBe(0);
    const one = overlayLines(overlay, 1);
    // The two leaves, one of them marked, and the marked root above them still; the square's
    // four sides and its two triangles.
    expect(one.plain.length).toBe(12 * 6 + 6 + 4 * 6);
    expect(one.marked.length).toBe(2 * 12 * 6 + 6);
    expect(one.fill.length).toBe(2 * 9);
    expect([...one.marked.subarray(72, 78)]).toEqual([0, -1, -1, 1, -1, -1]); // the marked leaf spans x from 0 to 1
    // Leaves above the depth stay; the triangle at depth 2 shows from depth 3.
    const deep = overlayLines(overlay, 3);
    expect(deep.marked.length).toBe(2 * 12 * 6 + 6);
    expect(deep.fill.length).toBe(3 * 9);
  });
});
