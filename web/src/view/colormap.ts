// Colour maps for scalar fields, with percentile clamping and histograms. Pure functions, so
// they are tested in Node.

/** The colour maps a field can be shown in. */
export const COLORMAPS = ['viridis', 'coolwarm', 'magma', 'grey'] as const;
export type Colormap = (typeof COLORMAPS)[number];

// Control points (evenly spaced in [0, 1]) of each map; colours are interpolated linearly.
// viridis and magma after van der Walt and Smith's matplotlib maps; coolwarm after Moreland 2009.
const STOPS: Record<Colormap, number[][]> = {
  viridis: [
    [0.267, 0.005, 0.329],
    [0.283, 0.141, 0.458],
    [0.254, 0.265, 0.53],
    [0.207, 0.372, 0.553],
    [0.164, 0.471, 0.558],
    [0.128, 0.567, 0.551],
    [0.135, 0.659, 0.518],
    [0.267, 0.749, 0.441],
    [0.478, 0.821, 0.318],
    [0.741, 0.873, 0.15],
    [0.993, 0.906, 0.144],
  ],
  coolwarm: [
    [0.23, 0.299, 0.754],
    [0.348, 0.466, 0.888],
    [0.484, 0.622, 0.975],
    [0.619, 0.744, 0.999],
    [0.754, 0.83, 0.961],
    [0.865, 0.865, 0.865],
    [0.958, 0.78, 0.688],
    [0.969, 0.658, 0.537],
    [0.932, 0.519, 0.406],
    [0.847, 0.353, 0.282],
    [0.706, 0.016, 0.15],
  ],
  magma: [
    [0.001, 0.0, 0.014],
    [0.092, 0.064, 0.238],
    [0.232, 0.06, 0.437],
    [0.379, 0.098, 0.502],
    [0.522, 0.144, 0.504],
    [0.665, 0.186, 0.483],
    [0.811, 0.227, 0.433],
    [0.932, 0.329, 0.378],
    [0.987, 0.52, 0.381],
    [0.998, 0.712, 0.477],
    [0.987, 0.991, 0.75],
  ],
  grey: [
    [0.08, 0.08, 0.08],
    [0.92, 0.92, 0.92],
  ],
};

/** RGB in [0, 1] for t in [0, 1] (clamped). */
export function colormapColor(map: Colormap, t: number, out: number[] = [0, 0, 0]): number[] {
  const stops = STOPS[map];
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  const f = x - i;
  for (let k = 0; k < 3; ++k) out[k] = stops[i][k] * (1 - f) + stops[i + 1][k] * f;
  return out;
}

export interface FieldRange {
  /** The values' extremes (NaN ignored). */
  min: number;
  max: number;
  /** The range the colours span: the clamp percentiles. */
  lo: number;
  hi: number;
}

/** The range of a field with `clampPercent` percent of the values clipped at each end. */
export function fieldRange(values: ArrayLike<number>, clampPercent: number): FieldRange {
  const finite: number[] = [];
  for (let i = 0; i < values.length; ++i) if (Number.isFinite(values[i])) finite.push(values[i]);
  if (finite.length === 0) return { min: 0, max: 0, lo: 0, hi: 0 };
  finite.sort((a, b) => a - b);
  const at = (q: number) => finite[Math.min(finite.length - 1, Math.max(0, Math.round(q * (finite.length - 1))))];
  const p = Math.min(25, Math.max(0, clampPercent)) / 100;
  return { min: finite[0], max: finite[finite.length - 1], lo: at(p), hi: at(1 - p) };
}

/** One RGB triple per value; values outside [lo, hi] take the end colours, NaN is grey. */
export function fieldColors(values: ArrayLike<number>, range: FieldRange, map: Colormap): Float32Array {
  const out = new Float32Array(values.length * 3);
  const span = range.hi - range.lo;
  const rgb = [0, 0, 0];
  for (let i = 0; i < values.length; ++i) {
    const v = values[i];
    if (!Number.isFinite(v)) {
      out.set([0.5, 0.5, 0.5], 3 * i);
      continue;
    }
    colormapColor(map, span > 0 ? (v - range.lo) / span : 0.5, rgb);
    out[3 * i] = rgb[0];
    out[3 * i + 1] = rgb[1];
    out[3 * i + 2] = rgb[2];
  }
  return out;
}

/** Counts of values in `bins` equal bins over [lo, hi]; values outside go to the end bins. */
export function histogram(values: ArrayLike<number>, lo: number, hi: number, bins: number): number[] {
  const counts = new Array<number>(bins).fill(0);
  const span = hi - lo;
  for (let i = 0; i < values.length; ++i) {
    const v = values[i];
    if (!Number.isFinite(v)) continue;
    const b = span > 0 ? Math.floor(((v - lo) / span) * bins) : Math.floor(bins / 2);
    counts[Math.min(bins - 1, Math.max(0, b))]++;
  }
  return counts;
}
