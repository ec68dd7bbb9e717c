// The 2D UV layout: every triangle's edges drawn in texture space over the unit square, with
// flipped (negatively oriented) triangles filled red so folds stand out.
import type { MeshArrays } from '../engine/types';

const BACKGROUND = '#1b1f27';
const SQUARE = '#3a4252';
const EDGE = 'rgba(174, 187, 208, 0.75)';
const FLIPPED = 'rgba(255, 90, 54, 0.85)';

export class UvView {
  private arrays: MeshArrays | null = null;

  constructor(private canvas: HTMLCanvasElement) {
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  /** Shows the UVs of `arrays` (or clears the view). Returns the number of flipped triangles. */
  setModel(arrays: MeshArrays | null): number {
    this.arrays = arrays && arrays.uvs.length > 0 ? arrays : null;
    return this.draw();
  }

  private draw(): number {
    const canvas = this.canvas;
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    const size = Math.max(
      1,
      Math.round(Math.min(canvas.clientWidth, canvas.clientHeight || canvas.clientWidth) * ratio),
    );
    if (canvas.width !== size || canvas.height !== size) canvas.width = canvas.height = size;
    const g = canvas.getContext('2d');
    if (!g) return 0;
    g.fillStyle = BACKGROUND;
    g.fillRect(0, 0, size, size);
    const margin = 0.04 * size,
      scale = size - 2 * margin;
    // UV (0, 0) at the bottom left, as in texture space.
    const x = (u: number) => margin + u * scale;
    const y = (v: number) => margin + (1 - v) * scale;
    g.strokeStyle = SQUARE;
    g.lineWidth = ratio;
    g.strokeRect(x(0), y(1), scale, scale);
    const uv = this.arrays?.uvs;
    if (!uv) return 0;
    const n = uv.length / 6;
    const flipped: number[] = [];
    g.beginPath();
    for (let t = 0; t < n; ++t) {
      const o = 6 * t;
      const u0 = uv[o],
        v0 = uv[o + 1],
        u1 = uv[o + 2],
        v1 = uv[o + 3],
        u2 = uv[o + 4],
        v2 = uv[o + 5];
      if ((u1 - u0) * (v2 - v0) - (v1 - v0) * (u2 - u0) <= 0) flipped.push(t);
      g.moveTo(x(u0), y(v0));
      g.lineTo(x(u1), y(v1));
      g.lineTo(x(u2), y(v2));
      g.closePath();
    }
    g.strokeStyle = EDGE;
    g.lineWidth = Math.max(0.5, ratio * (n > 20000 ? 0.35 : 0.75));
    g.stroke();
    if (flipped.length > 0) {
      g.beginPath();
      for (const t of flipped) {
        const o = 6 * t;
        g.moveTo(x(uv[o]), y(uv[o + 1]));
        g.lineTo(x(uv[o + 2]), y(uv[o + 3]));
        g.lineTo(x(uv[o + 4]), y(uv[o + 5]));
        g.closePath();
      }
      g.fillStyle = FLIPPED;
      g.fill();
    }
    return flipped.length;
  }
}
