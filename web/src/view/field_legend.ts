// The legend of a scalar field: a histogram of its values over the colour range, the colour
// bar beneath, and the range's ends as numbers.
import type { Colormap } from '../app/state';
import { formatNumber } from '../app/stats_format';
import { colormapColor, histogram, type FieldRange } from './colormap';

export class FieldLegend {
  constructor(
    private root: HTMLElement,
    private title: HTMLElement,
    private histogramCanvas: HTMLCanvasElement,
    private bar: HTMLCanvasElement,
    private lo: HTMLElement,
    private hi: HTMLElement,
  ) {}

  hide(): void {
    this.root.hidden = true;
  }

  show(name: string, values: ArrayLike<number>, range: FieldRange, map: Colormap, clamp: number): void {
    this.root.hidden = false;
    this.title.textContent = clamp > 0 ? `${name} (${clamp}% clipped at each end)` : name;
    this.lo.textContent = formatNumber(range.lo);
    this.hi.textContent = formatNumber(range.hi);
    this.lo.title = `minimum ${formatNumber(range.min)}`;
    this.hi.title = `maximum ${formatNumber(range.max)}`;

    const bar = this.bar.getContext('2d');
    if (bar) {
      const w = this.bar.width,
        h = this.bar.height;
      const rgb = [0, 0, 0];
      for (let x = 0; x < w; ++x) {
        colormapColor(map, x / (w - 1), rgb);
        bar.fillStyle = `rgb(${rgb.map((c) => Math.round(c * 255)).join(',')})`;
        bar.fillRect(x, 0, 1, h);
      }
    }
    const g = this.histogramCanvas.getContext('2d');
    if (g) {
      const w = this.histogramCanvas.width,
        h = this.histogramCanvas.height;
      const bins = 48;
      const counts = histogram(values, range.lo, range.hi, bins);
      const top = Math.max(1, ...counts);
      g.clearRect(0, 0, w, h);
      const rgb = [0, 0, 0];
      for (let b = 0; b < bins; ++b) {
        const bh = Math.round((counts[b] / top) * (h - 2));
        colormapColor(map, (b + 0.5) / bins, rgb);
        g.fillStyle = `rgb(${rgb.map((c) => Math.round(c * 255)).join(',')})`;
        g.fillRect(Math.floor((b * w) / bins), h - bh, Math.ceil(w / bins) - 1, bh);
      }
    }
  }
}
