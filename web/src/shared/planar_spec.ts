// The 2D Delaunay view's point set as text, for links: `x,y,x,y,…;i,j,i,j,…`, the points and
// then the segments between them by index (6 significant digits, so a link stays short); `-`
// for no points, since links leave out the set the view opens with.

export interface PlanarSpec {
  points: [number, number][];
  segments: [number, number][];
}

export const MAX_PLANAR_POINTS = 2000;
/** A point set whose text is longer stays out of links, which are kept under 16 kB. */
export const MAX_LINKED_SITES = 8000;

const short = (x: number) => String(Number(x.toPrecision(6)));

export function planarSpecText(s: PlanarSpec): string {
  if (s.points.length === 0) return '-';
  const points = s.points.flatMap((p) => [short(p[0]), short(p[1])]).join(',');
  const segments = s.segments.flatMap((e) => [String(e[0]), String(e[1])]).join(',');
  return segments ? `${points};${segments}` : points;
}

/** The point set the text describes, or an error message saying what is wrong with it. */
export function parsePlanarSpec(text: string): PlanarSpec | string {
  if (text === '-') return { points: [], segments: [] };
  const [pointText, segmentText = '', ...rest] = text.split(';');
  if (rest.length) return 'a point set is points, then ; and segments';
  const numbers = pointText ? pointText.split(',').map(Number) : [];
  if (!numbers.every(Number.isFinite) || numbers.length % 2 !== 0) return 'a point set is pairs of numbers x, y';
  if (numbers.length / 2 > MAX_PLANAR_POINTS) return `a point set has up to ${MAX_PLANAR_POINTS} points`;
  const points: [number, number][] = [];
  for (let i = 0; i < numbers.length; i += 2) points.push([numbers[i], numbers[i + 1]]);
  const ends = segmentText ? segmentText.split(',').map(Number) : [];
  if (ends.length % 2 !== 0 || !ends.every((i) => Number.isInteger(i) && i >= 0 && i < points.length))
    return 'segments are pairs of indices of the points';
  const segments: [number, number][] = [];
  for (let i = 0; i < ends.length; i += 2) segments.push([ends[i], ends[i + 1]]);
  return { points, segments };
}
