// What the 2D canvas views (the curve editor, the Delaunay view) share: picking the point
// nearest the pointer, drawing polylines and dots, and asking the core so that only the newest
// answer is drawn.

/** CSS pixels a pointer may be from a point and still pick it. */
export const HIT_RADIUS = 12;

/** The index of the point (in client coordinates) nearest (x, y) within HIT_RADIUS, or -1. */
export function nearestPoint(points: readonly [number, number][], x: number, y: number): number {
  let best = -1,
    bestDistance = HIT_RADIUS;
  points.forEach(([px, py], i) => {
    const d = Math.hypot(x - px, y - py);
    if (d < bestDistance) {
      best = i;
      bestDistance = d;
    }
  });
  return best;
}

export function polyline(
  g: CanvasRenderingContext2D,
  pts: readonly [number, number][],
  closed = false,
  fill = false,
): void {
  if (pts.length < 2) return;
  g.beginPath();
  g.moveTo(pts[0][0], pts[0][1]);
  for (const p of pts.slice(1)) g.lineTo(p[0], p[1]);
  if (closed) g.closePath();
  if (fill) g.fill();
  g.stroke();
}

export function dot(g: CanvasRenderingContext2D, p: readonly [number, number], radius: number): void {
  g.beginPath();
  g.arc(p[0], p[1], Math.max(radius, 1), 0, 2 * Math.PI);
  g.fill();
}

/**
 * Requests answered in order, of which only the newest is delivered: a drag asks on every
 * move, and an older answer arriving late must not be drawn over a newer one.
 */
export class NewestAnswer {
  private asked = 0;

  ask<T>(answer: Promise<T>, done: (value: T) => void, failed: (message: string) => void): void {
    const ticket = ++this.asked;
    answer.then(
      (value) => {
        if (ticket === this.asked) done(value);
      },
      (e: unknown) => {
        if (ticket === this.asked) failed(e instanceof Error ? e.message : String(e));
      },
    );
  }
}
