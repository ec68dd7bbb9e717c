// The 2D UV layout: every triangle's edges drawn in texture space over the unit square, with
// flipped (negatively oriented) triangles filled red so folds stand out.
import type { MeshArrays } from '../engine/types';
import { formatNumber } from '../shared/format';
import type { Display } from './display';
import type { ViewInstance } from './registry';

const BACKGROUND = '#1b1f27';
const SQUARE = '#3a4252';
const EDGE = 'rgba(174, 187, 208, 0.75)';
const FLIPPED = 'rgba(255, 90, 54, 0.85)';

/** Triangles whose UVs wind clockwise (folds), by index. */
export function flippedTriangles(uv: Float32Array): number[] {
  const flipped: number[] = [];
  for (let t = 0; t < uv.length / 6; ++t) {
    const o = 6 * t;
    if ((uv[o + 2] - uv[o]) * (uv[o + 5] - uv[o + 1]) - (uv[o + 3] - uv[o + 1]) * (uv[o + 4] - uv[o]) <= 0)
      flipped.push(t);
  }
  return flipped;
}

export class UvView implements ViewInstance {
  private canvas = document.createElement('canvas');
  private note = document.createElement('span');
  private arrays: MeshArrays | null = null;

  constructor(container: HTMLElement) {
    container.dataset.testid = 'uv-panel';
    container.classList.add('uv-panel');
    const title = document.createElement('h3');
    title.textContent = 'UV layout ';
    this.note.className = 'note';
    this.note.dataset.testid = 'uv-note';
    title.appendChild(this.note);
    this.canvas.dataset.testid = 'uv-view';
    this.canvas.setAttribute('aria-label', 'Triangles in texture space; flipped ones in red');
    container.append(title, this.canvas);
  }

  update(display: Display): void {
    const arrays = display.model?.arrays ?? null;
    if (arrays === this.arrays) return;
    this.arrays = arrays;
    this.draw();
  }

  resize(): void {
    this.draw();
  }

  private draw(): void {
    const canvas = this.canvas;
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    const side = Math.min(canvas.clientWidth, canvas.clientHeight || canvas.clientWidth);
    const size = Math.max(1, Math.round(side * ratio));
    if (canvas.width !== size || canvas.height !== size) canvas.width = canvas.height = size;
    const g = canvas.getContext('2d');
    if (!g) return;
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
    const a = this.arrays;
    const uv = a && a.uvs.length > 0 ? a.uvs : null;
    if (!uv || !a) {
      this.note.textContent = '';
      return;
    }
    const n = uv.length / 6;
    const path = (triangles: Iterable<number>) => {
      g.beginPath();
      for (const t of triangles) {
        const o = 6 * t;
        g.moveTo(x(uv[o]), y(uv[o + 1]));
        g.lineTo(x(uv[o + 2]), y(uv[o + 3]));
        g.lineTo(x(uv[o + 4]), y(uv[o + 5]));
        g.closePath();
      }
    };
    path(Array.from({ length: n }, (_, t) => t));
    g.strokeStyle = EDGE;
    g.lineWidth = Math.max(0.5, ratio * (n > 20000 ? 0.35 : 0.75));
    g.stroke();
    const flipped = flippedTriangles(uv);
    if (flipped.length > 0) {
      path(flipped);
      g.fillStyle = FLIPPED;
      g.fill();
    }
    const seams = a.seams.length / 2;
    this.note.textContent =
      `${formatNumber(n)} triangles · ${formatNumber(seams)} seam edges` +
      (flipped.length > 0 ? ` · ${formatNumber(flipped.length)} flipped` : '');
  }
}
