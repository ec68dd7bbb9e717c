// A small line chart of a per-iteration figure (an ICP run's RMS, say) on a log scale, so the
// convergence of an iterative method can be seen at a glance.
const LINE = '#8fb8ff';
const AXIS = '#4a5466';
const TEXT = '#9aa4b5';

export function drawFigurePlot(canvas: HTMLCanvasElement, title: string, values: number[]): void {
  const ratio = Math.min(window.devicePixelRatio || 1, 2);
  const width = Math.max(1, Math.round((canvas.clientWidth || 240) * ratio));
  const height = Math.max(1, Math.round((canvas.clientHeight || 90) * ratio));
  canvas.width = width;
  canvas.height = height;
  const g = canvas.getContext('2d');
  if (!g) return;
  g.clearRect(0, 0, width, height);
  const positive = values.filter((v) => v > 0 && Number.isFinite(v));
  if (values.length < 2 || positive.length === 0) return;
  const lo = Math.log10(Math.min(...positive)),
    hi = Math.log10(Math.max(...positive));
  const span = Math.max(hi - lo, 1e-9);
  const left = 4 * ratio,
    right = width - 4 * ratio,
    top = 14 * ratio,
    bottom = height - 4 * ratio;
  g.strokeStyle = AXIS;
  g.lineWidth = ratio;
  g.strokeRect(left, top, right - left, bottom - top);
  g.fillStyle = TEXT;
  g.font = `${10 * ratio}px sans-serif`;
  g.fillText(`${title} (log scale, ${values.length} iterations)`, left, 10 * ratio);
  g.strokeStyle = LINE;
  g.lineWidth = 1.5 * ratio;
  g.beginPath();
  values.forEach((v, i) => {
    const x = left + ((right - left) * i) / (values.length - 1);
    const t = v > 0 ? (Math.log10(v) - lo) / span : 0;
    const y = bottom - t * (bottom - top);
    if (i === 0) g.moveTo(x, y);
    else g.lineTo(x, y);
  });
  g.stroke();
}
