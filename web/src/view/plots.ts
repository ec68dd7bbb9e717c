// Plots with axes, values and read-outs on hover (uPlot): the convergence of an iterative
// operation (a per-iteration figure such as ICP's RMS, on a log scale when it spans decades)
// and the histogram of the field shown in colour.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { formatNumber } from '../shared/format';
import { colormapColor, fieldRange, histogram } from './colormap';
import { iterationSeries, type Display, type DisplayedField } from './display';
import type { ViewInstance } from './registry';

const AXIS = '#8d97a7';
const GRID = 'rgba(141, 151, 167, 0.15)';
const LINE = '#8fb8ff';
const HEIGHT = 150;

function axis(label: string): uPlot.Axis {
  return {
    label,
    stroke: AXIS,
    grid: { stroke: GRID, width: 1 },
    ticks: { stroke: GRID, width: 1 },
    font: '11px system-ui, sans-serif',
    labelFont: '11px system-ui, sans-serif',
    size: 52,
    labelSize: 16,
    values: (_u, splits) => splits.map((v) => formatNumber(v)),
  };
}

/** A uPlot chart that follows its container's width. */
abstract class Plot implements ViewInstance {
  protected chart: uPlot | null = null;
  protected root = document.createElement('div');

  constructor(container: HTMLElement, testid: string) {
    this.root.className = 'plot';
    this.root.dataset.testid = testid;
    container.appendChild(this.root);
    // Panels open and close (tabs, the phone's sheet): follow the width the plot gets.
    new ResizeObserver(() => {
      if (this.chart && this.root.clientWidth > 0 && Math.abs(this.chart.width - this.width()) > 1) this.resize();
    }).observe(this.root);
  }

  abstract update(display: Display): void;

  resize(): void {
    this.chart?.setSize({ width: this.width(), height: HEIGHT });
  }

  protected width(): number {
    return Math.max(160, this.root.clientWidth || 240);
  }

  protected replace(options: Omit<uPlot.Options, 'width' | 'height'>, data: uPlot.AlignedData): void {
    this.chart?.destroy();
    this.chart = new uPlot({ ...options, width: this.width(), height: HEIGHT }, data, this.root);
  }
}

/** The per-iteration figure of the last result: value against iteration. */
export class ConvergencePlot extends Plot {
  private shown: Display['result'] = null;

  update(display: Display): void {
    if (display.result === this.shown) return;
    this.shown = display.result;
    const series = iterationSeries(display.result);
    if (!series) return;
    const positive = series.values.every((v) => v > 0);
    const spans = positive && Math.max(...series.values) / Math.min(...series.values) > 100;
    this.replace(
      {
        title: undefined,
        scales: { x: { time: false }, y: { distr: spans ? 3 : 1 } },
        axes: [axis('iteration'), axis(series.name + (spans ? ' (log)' : ''))],
        series: [
          { label: 'iteration', value: (_u, v) => (v == null ? '–' : String(v)) },
          {
            label: series.name,
            stroke: LINE,
            width: 1.5,
            points: { show: series.values.length <= 40 },
            value: (_u, v) => (v == null ? '–' : formatNumber(v)),
          },
        ],
        legend: { live: true },
        cursor: { drag: { x: false, y: false } },
      },
      [series.values.map((_, i) => i + 1), series.values],
    );
  }
}

/** The distribution of the field in colour over its colour range, bars in the map's colours. */
export class FieldHistogram extends Plot {
  private shown: DisplayedField | null = null;

  update(display: Display): void {
    const field = display.field;
    if (
      !field ||
      (this.shown &&
        this.shown.values === field.values &&
        this.shown.colormap === field.colormap &&
        this.shown.clamp === field.clamp)
    )
      return;
    this.shown = field;
    const range = fieldRange(field.values, field.clamp);
    const bins = 40;
    const counts = histogram(field.values, range.lo, range.hi, bins);
    const width = (range.hi - range.lo) / bins;
    const centres = counts.map((_, b) => range.lo + (b + 0.5) * width);
    const rgb = [0, 0, 0];
    const colour = (b: number) => {
      colormapColor(field.colormap, (b + 0.5) / bins, rgb);
      return `rgb(${rgb.map((c) => Math.round(c * 255)).join(',')})`;
    };
    const bars = uPlot.paths.bars!({ size: [0.95, 100], align: 0 });
    this.replace(
      {
        scales: {
          x: { time: false, range: () => [range.lo, range.hi > range.lo ? range.hi : range.lo + 1] },
          y: { range: (_u, _lo, hi) => [0, Math.max(1, hi) * 1.05] },
        },
        axes: [axis(`${field.name} (ends clipped ${field.clamp}%)`), axis('count')],
        series: [
          {
            label: field.name,
            value: (_u, v) => (v == null ? '–' : `${formatNumber(v - width / 2)} … ${formatNumber(v + width / 2)}`),
          },
          {
            label: 'count',
            paths: bars,
            stroke: (_u, _i) => AXIS,
            fill: (u) => {
              // One colour per bar: a gradient across the plot with the map's colours.
              // (a plot laid out while hidden has no box yet)
              if (!Number.isFinite(u.bbox.left) || !Number.isFinite(u.bbox.width)) return colour(bins >> 1);
              const g = u.ctx.createLinearGradient(u.bbox.left, 0, u.bbox.left + u.bbox.width, 0);
              for (let b = 0; b < bins; ++b) g.addColorStop(b / (bins - 1), colour(b));
              return g;
            },
            width: 0,
            points: { show: false },
            value: (_u, v) => (v == null ? '–' : formatNumber(v)),
          },
        ],
        legend: { live: true },
        cursor: { drag: { x: false, y: false } },
      },
      [centres, counts],
    );
  }
}
