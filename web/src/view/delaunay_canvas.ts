// Draws a PlanarDrawing on a 2D canvas: Voronoi cells, triangles, circumcircles, the hull, the
// constraints, the step's triangle, circle and edge, and the points. What to draw and where is
// the caller's (delaunay_view.ts); this module only paints.
import type { PlanarDrawing } from '../engine/types';
import { dot, polyline } from './canvas_2d';

export interface PlanarLayers {
  triangles: boolean;
  hull: boolean;
  voronoi: boolean;
  circles: boolean;
}

/** World to canvas pixels: x right, y up. */
export interface PlanarTransform {
  x(u: number): number;
  y(v: number): number;
  /** Canvas pixels per CSS pixel. */
  ratio: number;
}

const BACKGROUND = '#1b1f27';
const CELL_FILL = [
  'rgba(79,195,247,0.10)',
  'rgba(126,140,255,0.10)',
  'rgba(174,213,129,0.10)',
  'rgba(255,213,79,0.08)',
];
const CELL_EDGE = 'rgba(174, 213, 129, 0.75)';
const TRIANGLE_EDGE = 'rgba(174, 187, 208, 0.7)';
const CIRCLE = 'rgba(174, 187, 208, 0.18)';
const HULL = '#4fc3f7';
const CONSTRAINT = '#ffb347';
const STEP_FILL = 'rgba(255, 123, 213, 0.25)';
const STEP_EDGE = '#ff7bd5';
const FLIP_EDGE = '#ff5252';
const POINT = '#e8ecf3';
const WAITING = 'rgba(174, 187, 208, 0.35)';
const SELECTED = '#ffb347';

export function drawPlanar(
  g: CanvasRenderingContext2D,
  width: number,
  height: number,
  t: PlanarTransform,
  points: readonly [number, number][],
  segments: readonly [number, number][],
  d: PlanarDrawing | null,
  layers: PlanarLayers,
  selected: number,
  rubberBand: [[number, number], [number, number]] | null,
): void {
  g.fillStyle = BACKGROUND;
  g.fillRect(0, 0, width, height);
  const at = (i: number): [number, number] => [t.x(points[i][0]), t.y(points[i][1])];
  const px = (p: readonly number[]): [number, number] => [t.x(p[0]), t.y(p[1])];
  if (d && layers.voronoi) {
    d.cells.forEach((cell, c) => {
      g.fillStyle = CELL_FILL[d.sites[c] % CELL_FILL.length];
      g.strokeStyle = CELL_EDGE;
      g.lineWidth = t.ratio;
      polyline(g, cell.map(px), true, true);
    });
  }
  const radius = (r: number) => Math.abs(t.x(r) - t.x(0));
  if (d && layers.circles) {
    g.strokeStyle = CIRCLE;
    g.lineWidth = t.ratio;
    for (const c of d.circles) circle(g, px(c.centre), radius(c.radius));
  }
  if (d && layers.triangles) {
    g.strokeStyle = TRIANGLE_EDGE;
    g.lineWidth = t.ratio;
    for (const tri of d.triangles) polyline(g, [at(tri[0]), at(tri[1]), at(tri[2])], true, false);
  }
  if (d && layers.hull && d.hull.length > 1) {
    g.strokeStyle = HULL;
    g.lineWidth = 2 * t.ratio;
    polyline(g, d.hull.map(at), d.hull.length > 2, false);
  }
  if (d?.event) {
    const corners = d.event.triangle.filter((i) => i >= 0);
    g.fillStyle = STEP_FILL;
    g.strokeStyle = STEP_EDGE;
    g.lineWidth = 2 * t.ratio;
    if (corners.length === 3) polyline(g, corners.map(at), true, true);
    else if (corners.length === 2) polyline(g, corners.map(at));
    if (d.circle) {
      g.setLineDash([6 * t.ratio, 4 * t.ratio]);
      circle(g, px(d.circle.centre), radius(d.circle.radius));
      g.setLineDash([]);
    }
    if (d.event.kind === 'flip' || d.event.kind === 'split_edge') {
      const ends = d.event.edge.filter((i) => i >= 0);
      g.strokeStyle = FLIP_EDGE;
      g.lineWidth = 3 * t.ratio;
      if (ends.length === 2) polyline(g, ends.map(at));
    }
  }
  g.strokeStyle = CONSTRAINT;
  g.lineWidth = 3 * t.ratio;
  for (const [a, b] of segments) if (a < points.length && b < points.length) polyline(g, [at(a), at(b)]);
  if (rubberBand) {
    g.setLineDash([5 * t.ratio, 4 * t.ratio]);
    polyline(g, rubberBand.map(px));
    g.setLineDash([]);
  }
  // Points not yet inserted at this step are dim; the step's point is large.
  const inTriangulation = new Set<number>();
  if (d?.event) for (const tri of d.triangles) for (const i of tri) inTriangulation.add(i);
  points.forEach((_, i) => {
    const dim = d?.event && !inTriangulation.has(i);
    g.fillStyle = i === selected ? SELECTED : dim ? WAITING : POINT;
    dot(g, at(i), (i === selected ? 5 : 3.5) * t.ratio);
  });
  if (d?.event) {
    g.strokeStyle = STEP_EDGE;
    g.lineWidth = 2 * t.ratio;
    const [x, y] = at(d.event.point);
    g.beginPath();
    g.arc(x, y, 8 * t.ratio, 0, 2 * Math.PI);
    g.stroke();
  }
}

function circle(g: CanvasRenderingContext2D, centre: [number, number], radius: number): void {
  g.beginPath();
  g.arc(centre[0], centre[1], radius, 0, 2 * Math.PI);
  g.stroke();
}
