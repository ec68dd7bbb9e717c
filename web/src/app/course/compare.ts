// How a check compares what a cell returned with what it expects: numbers, arrays of them
// (nested, typed), objects by key, text and booleans exactly, and models by their positions.
// The difference is relative, number by number: |got - expected| / |expected| (absolute where
// the expected is 0; for a model, over its largest coordinate), the largest reported with the
// verdict; 1e-9 asks for nine digits.

/** What a cell's returned value becomes when it leaves the worker (cell_worker.ts). */
export type CellValue = null | boolean | number | string | CellValue[] | { [key: string]: CellValue } | ModelValue;

export interface ModelValue {
  kind: 'model';
  vertices: number;
  faces: number;
  /** 3 per vertex. */
  positions: number[];
}

export function isModelValue(v: unknown): v is ModelValue {
  return typeof v === 'object' && v !== null && !Array.isArray(v) && (v as { kind?: unknown }).kind === 'model';
}

export interface Verdict {
  pass: boolean;
  /** The relative difference measured (Infinity when the shapes differ). */
  difference: number;
  /** In words, for the student. */
  message: string;
}

/** Flattens numbers out of a value in a fixed order; null where the value holds other things. */
function numbers(value: unknown, out: number[] = []): number[] | null {
  if (typeof value === 'number') out.push(value);
  else if (Array.isArray(value)) {
    for (const v of value) if (!numbers(v, out)) return null;
  } else if (isModelValue(value)) out.push(...value.positions);
  else return null;
  return out;
}

function shape(value: unknown): string {
  if (Array.isArray(value)) return `[${value.map(shape).join(',')}]`;
  if (isModelValue(value)) return `model(${value.vertices})`;
  return typeof value === 'number' ? 'n' : JSON.stringify(value);
}

export function compare(got: unknown, expected: unknown, tolerance: number): Verdict {
  if (got === undefined)
    return { pass: false, difference: Infinity, message: 'the cell returned nothing (end it with return …)' };
  const a = numbers(got),
    b = numbers(expected);
  if (a && b) {
    if (shape(got) !== shape(expected)) {
      const what = isModelValue(expected) ? `a model of ${expected.vertices} vertices` : `${b.length} numbers`;
      return {
        pass: false,
        difference: Infinity,
        message: `expected ${what}, got ${isModelValue(got) ? `a model of ${got.vertices} vertices` : `${a.length} numbers`}`,
      };
    }
    // Numbers each relative to the one expected (absolute where that is 0), so a small value
    // beside a large one is held to its own digits; a model's positions relative to its size.
    const size = isModelValue(expected) ? Math.max(...b.map(Math.abs)) : 0;
    let difference = 0;
    for (let i = 0; i < a.length; ++i) {
      const d = Math.abs(a[i] - b[i]),
        scale = size || Math.abs(b[i]);
      difference = Math.max(difference, scale > 0 ? d / scale : d);
    }
    if (a.some((x) => !Number.isFinite(x)) && !a.every((x, i) => Object.is(x, b[i])))
      return { pass: false, difference: Infinity, message: 'the result holds a value that is not a finite number' };
    const pass = difference <= tolerance;
    // A few numbers are worth naming; a model's positions are not.
    const values = !pass && b.length <= 6 ? `expected ${JSON.stringify(expected)}, got ${JSON.stringify(got)}: ` : '';
    return {
      pass,
      difference,
      message: `${pass ? 'pass' : 'fail'}: ${values}relative difference ${difference.toPrecision(3)} (tolerance ${tolerance})`,
    };
  }
  if (
    typeof expected === 'object' &&
    expected !== null &&
    !Array.isArray(expected) &&
    typeof got === 'object' &&
    got !== null &&
    !Array.isArray(got)
  ) {
    const keys = Object.keys(expected);
    let worst: Verdict = { pass: true, difference: 0, message: '' };
    for (const key of keys) {
      if (!(key in got)) return { pass: false, difference: Infinity, message: `the result has no '${key}'` };
      const v = compare((got as Record<string, unknown>)[key], (expected as Record<string, unknown>)[key], tolerance);
      if (!v.pass) return { ...v, message: `${key}: ${v.message}` };
      if (v.difference > worst.difference) worst = v;
    }
    return {
      pass: true,
      difference: worst.difference,
      message: `pass: relative difference ${worst.difference.toPrecision(3)} (tolerance ${tolerance})`,
    };
  }
  const same = JSON.stringify(got) === JSON.stringify(expected);
  return {
    pass: same,
    difference: same ? 0 : Infinity,
    message: same ? 'pass: equal' : `fail: expected ${JSON.stringify(expected)}, got ${JSON.stringify(got)}`,
  };
}
