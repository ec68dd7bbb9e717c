// The curve editor's polygon as text, for links: `KIND,DEGREE,T,x,y,w,x,y,w,…` with the
// points in the editor's unit square and their weights (used by NURBS; the core says what is
// wrong with a weight that is not positive, so such a link still opens).

export type CurveKind = 'bspline' | 'bezier' | 'nurbs';

export interface CurveSpec {
  kind: CurveKind;
  degree: number;
  t: number;
  points: [number, number][];
  weights: number[];
}

const KINDS: readonly CurveKind[] = ['bspline', 'bezier', 'nurbs'];
export const MAX_CURVE_POINTS = 64;

const short = (x: number) => String(Number(x.toFixed(4)));

export function curveSpecText(c: CurveSpec): string {
  const numbers = c.points.flatMap((p, i) => [short(p[0]), short(p[1]), short(c.weights[i] ?? 1)]);
  return [c.kind, String(c.degree), short(c.t), ...numbers].join(',');
}

/** The spec the text describes, or an error message saying what is wrong with it. */
export function parseCurveSpec(text: string): CurveSpec | string {
  const parts = text.split(',');
  const kind = parts[0] as CurveKind;
  if (!KINDS.includes(kind)) return `a curve is ${KINDS.join(', ')}`;
  const numbers = parts.slice(1).map(Number);
  if (numbers.length < 2 || !numbers.every(Number.isFinite)) return 'a curve needs its degree, t and points as numbers';
  const [degree, t] = numbers;
  if (!Number.isInteger(degree) || degree < 1 || degree > 9) return "a curve's degree is 1 to 9";
  if (t < 0 || t > 1) return "a curve's t is 0 to 1";
  const rest = numbers.slice(2);
  if (rest.length % 3 !== 0 || rest.length / 3 > MAX_CURVE_POINTS)
    return `a curve has up to ${MAX_CURVE_POINTS} points of x, y and weight`;
  const points: [number, number][] = [];
  const weights: number[] = [];
  for (let i = 0; i < rest.length; i += 3) {
    if (rest[i] < 0 || rest[i] > 1 || rest[i + 1] < 0 || rest[i + 1] > 1)
      return "a curve's points lie in the unit square";
    points.push([rest[i], rest[i + 1]]);
    weights.push(rest[i + 2]);
  }
  return { kind, degree, t, points, weights };
}
