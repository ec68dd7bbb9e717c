// The legend of a field shown in colour, over the 3D view: its name, the colour bar, and the
// values at the bar's ends (the field's histogram is a plot of its own, in the colour panel).
import { formatNumber } from '../shared/format';
import { colormapColor, type Colormap, type FieldRange } from './colormap';

export class FieldLegend {
  private root = document.createElement('div');
  private title = document.createElement('div');
  private bar = document.createElement('canvas');
  private lo = document.createElement('span');
  private hi = document.createElement('span');

  constructor(container: HTMLElement) {
    this.root.className = 'legend';
    this.root.dataset.testid = 'legend';
    this.root.hidden = true;
    this.title.className = 'legend-title';
    this.bar.width = 240;
    this.bar.height = 10;
    this.lo.dataset.testid = 'legend-lo';
    this.hi.dataset.testid = 'legend-hi';
    const labels = document.createElement('div');
    labels.className = 'legend-labels';
    labels.append(this.lo, this.hi);
    this.root.append(this.title, this.bar, labels);
    container.appendChild(this.root);
  }

  hide(): void {
    this.root.hidden = true;
  }

  show(name: string, range: FieldRange, map: Colormap, clamp: number): void {
    this.root.hidden = false;
    this.title.textContent = clamp > 0 ? `${name} (${clamp}% clipped at each end)` : name;
    this.lo.textContent = formatNumber(range.lo);
    this.hi.textContent = formatNumber(range.hi);
    this.lo.title = `minimum ${formatNumber(range.min)}`;
    this.hi.title = `maximum ${formatNumber(range.max)}`;
    const g = this.bar.getContext('2d');
    if (!g) return;
    const rgb = [0, 0, 0];
    for (let x = 0; x < this.bar.width; ++x) {
      colormapColor(map, x / (this.bar.width - 1), rgb);
      g.fillStyle = `rgb(${rgb.map((c) => Math.round(c * 255)).join(',')})`;
      g.fillRect(x, 0, 1, this.bar.height);
    }
  }
}
