// The 2D Delaunay view: a point set the user clicks together (or takes from the model, seen
// from above), with its convex hull, Delaunay triangulation, constraints, circumcircles and
// Voronoi cells as the core computes them, following live as points are added and dragged.
// Below it, a step-through of the same points inserted one by one with Lawson's flips: step,
// play and a slider, the step's triangle and circumcircle drawn. Pan by dragging the
// background, zoom with the wheel or two fingers.
import type { PlanarDrawing, PlanarEvent, PlanarRequest } from '../engine/types';
import { MAX_LINKED_SITES, MAX_PLANAR_POINTS, parsePlanarSpec, planarSpecText } from '../shared/planar_spec';
import { NewestAnswer, nearestPoint } from './canvas_2d';
import { button, fillChoices } from './controls';
import { drawPlanar, type PlanarLayers } from './delaunay_canvas';
import type { Display } from './display';
import type { ViewInstance } from './registry';

const CLICK_SLOP = 4; // CSS pixels a click may move and stay a click
const PLAY_INTERVAL = 400; // ms per step

/** The points the view opens with, so it shows a triangulation rather than nothing. */
const START: [number, number][] = [
  [0.12, 0.18],
  [0.42, 0.08],
  [0.8, 0.14],
  [0.93, 0.5],
  [0.7, 0.9],
  [0.3, 0.86],
  [0.06, 0.56],
  [0.38, 0.45],
  [0.62, 0.38],
  [0.55, 0.66],
  [0.24, 0.66],
  [0.8, 0.62],
];
const START_SPEC = planarSpecText({ points: START, segments: [] });

type Gesture =
  | { kind: 'press'; x: number; y: number; point: number } // not yet a drag
  | { kind: 'move'; point: number }
  | { kind: 'segment'; from: number; to: [number, number] }
  | { kind: 'pan'; x: number; y: number }
  | { kind: 'pinch'; distance: number };

export class DelaunayView implements ViewInstance {
  private canvas = document.createElement('canvas');
  private mode = document.createElement('select');
  private layerBoxes: Record<keyof PlanarLayers, HTMLInputElement> = {
    triangles: checkbox(true),
    hull: checkbox(true),
    voronoi: checkbox(false),
    circles: checkbox(false),
  };
  private slider = document.createElement('input');
  private play = button('▶', 'delaunay-play', 'Play the insertion');
  private stepText = document.createElement('p');
  private note = document.createElement('span');
  private points: [number, number][] = START.map((p) => [p[0], p[1]]);
  private segments: [number, number][] = [];
  private selected = -1;
  private gesture: Gesture | null = null;
  private pointers = new Map<number, [number, number]>();
  /** World centre and CSS pixels per world unit. */
  private centre: [number, number] = [0.5, 0.5];
  private scale = 0;
  /** Fit the points in view at the next draw the canvas has a size for. */
  private fitPending = true;
  /** The user panned or zoomed since the last fit (a resize then keeps their view). */
  private viewMoved = false;
  /** The insertion step shown, or -1 for the finished triangulation. */
  private step = -1;
  private timer: ReturnType<typeof setInterval> | null = null;
  private drawing: PlanarDrawing | null = null;
  /** How many points the drawing is of: one of fewer or more points cannot be drawn on these. */
  private drawingPoints = 0;
  private error = '';
  private answers = new NewestAnswer();
  private spec = START_SPEC;
  private model: Display['model'] = null;

  constructor(
    container: HTMLElement,
    private planar: (request: PlanarRequest) => Promise<PlanarDrawing>,
    private changed: (spec: string) => void,
  ) {
    container.dataset.testid = 'delaunay-view';
    container.classList.add('uv-panel', 'curve-editor', 'delaunay-view');
    const title = document.createElement('h3');
    title.textContent = 'Delaunay 2D ';
    this.note.className = 'note';
    this.note.dataset.testid = 'delaunay-note';
    title.appendChild(this.note);

    fillChoices(
      this.mode,
      [
        ['points', 'Add points'],
        ['segments', 'Draw segments'],
      ],
      'delaunay-mode',
      'What a click or drag does',
    );
    const random = button('Random', 'delaunay-random', 'Add 30 random points in view');
    random.addEventListener('click', () => this.addRandom(30));
    const fromModel = button('From model', 'delaunay-from-model', "The model's vertices seen from above (x, y)");
    fromModel.addEventListener('click', () => this.takeModel());
    const clear = button('Clear', 'delaunay-clear', 'Remove every point');
    clear.addEventListener('click', () => this.setPoints([], []));
    const fit = button('Fit', 'delaunay-fit', 'Fit the points in view');
    fit.addEventListener('click', () => {
      this.fitPending = true;
      this.ask();
    });
    const controls = document.createElement('div');
    controls.className = 'curve-controls';
    controls.append(this.mode, random, fromModel, clear, fit);
    const names: Record<keyof PlanarLayers, string> = {
      triangles: 'Triangles',
      hull: 'Hull',
      voronoi: 'Voronoi',
      circles: 'Circles',
    };
    for (const key of Object.keys(names) as (keyof PlanarLayers)[]) {
      const box = this.layerBoxes[key];
      box.dataset.testid = `delaunay-show-${key}`;
      box.addEventListener('change', () => (key === 'circles' ? this.ask() : this.draw()));
      const label = document.createElement('label');
      label.append(box, ` ${names[key]}`);
      controls.appendChild(label);
    }

    const stepper = document.createElement('div');
    stepper.className = 'curve-controls';
    const first = button('|◀', 'delaunay-first', 'Back to the first step');
    const previous = button('◀', 'delaunay-prev', 'One step back');
    const next = button('▶|', 'delaunay-next', 'One step on');
    first.addEventListener('click', () => this.goTo(0));
    previous.addEventListener('click', () => this.goTo(this.shownStep() - 1));
    next.addEventListener('click', () => this.goTo(this.shownStep() + 1));
    this.play.addEventListener('click', () => this.togglePlay());
    this.slider.type = 'range';
    this.slider.min = '0';
    this.slider.step = '1';
    this.slider.dataset.testid = 'delaunay-step';
    this.slider.setAttribute('aria-label', 'Step of the insertion with flips');
    this.slider.addEventListener('input', () => this.goTo(Number(this.slider.value), false));
    stepper.append(first, previous, this.play, next, this.slider);
    this.stepText.className = 'note delaunay-step-text';
    this.stepText.dataset.testid = 'delaunay-step-text';

    this.canvas.dataset.testid = 'delaunay-canvas';
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute(
      'aria-label',
      'Point set: click to add a point, drag one to move it, Delete to remove it; drag the background to pan, wheel to zoom',
    );
    container.append(title, controls, this.canvas, stepper, this.stepText);

    this.canvas.addEventListener('pointerdown', (e) => this.pointerDown(e));
    this.canvas.addEventListener('pointermove', (e) => this.pointerMove(e));
    this.canvas.addEventListener('pointerup', (e) => this.pointerUp(e));
    this.canvas.addEventListener('pointercancel', (e) => {
      this.pointers.delete(e.pointerId);
      this.gesture = null;
      this.draw();
    });
    this.canvas.addEventListener('wheel', (e) => this.wheel(e), { passive: false });
    this.canvas.addEventListener('keydown', (e) => {
      if ((e.key === 'Delete' || e.key === 'Backspace') && this.selected >= 0) {
        this.removePoint(this.selected);
        e.preventDefault();
      }
    });
    this.ask();
  }

  update(display: Display): void {
    this.model = display.model;
    const wanted = display.sites || START_SPEC;
    if (wanted !== this.spec) {
      const spec = parsePlanarSpec(wanted);
      if (typeof spec !== 'string') {
        this.spec = wanted;
        this.setPoints(spec.points, spec.segments);
        return;
      }
    }
    this.draw();
  }

  resize(): void {
    if (!this.viewMoved) this.fitPending = true;
    this.ask();
  }

  private setPoints(points: [number, number][], segments: [number, number][]): void {
    this.points = points;
    this.segments = segments;
    this.selected = -1;
    this.fitPending = true;
    this.edited();
  }

  /** The point set changed: back to the finished triangulation, and tell the link. */
  private edited(): void {
    this.error = '';
    this.stopPlay();
    this.step = -1;
    const spec = planarSpecText({ points: this.points, segments: this.segments });
    if (spec !== this.spec) {
      this.spec = spec;
      this.changed(spec === START_SPEC ? '' : spec);
    }
    this.ask();
  }

  private addRandom(count: number): void {
    const [x0, y0, x1, y1] = this.visibleBox();
    const room = MAX_PLANAR_POINTS - this.points.length;
    for (let i = 0; i < Math.min(count, room); ++i) {
      const u = 0.05 + 0.9 * Math.random(),
        v = 0.05 + 0.9 * Math.random();
      this.points.push([x0 + u * (x1 - x0), y0 + v * (y1 - y0)]);
    }
    this.edited();
  }

  private takeModel(): void {
    const positions = this.model?.arrays.positions;
    if (!positions || positions.length === 0) {
      this.error = 'open a model first: its vertices become the points';
      this.draw();
      return;
    }
    const n = positions.length / 3;
    const stride = Math.ceil(n / MAX_PLANAR_POINTS);
    const points: [number, number][] = [];
    for (let i = 0; i < n; i += stride) points.push([positions[3 * i], positions[3 * i + 1]]);
    this.setPoints(points, []);
    if (stride > 1) this.error = `every ${stride}th of the model's ${n} vertices (the view takes ${MAX_PLANAR_POINTS})`;
  }

  private removePoint(i: number): void {
    this.points.splice(i, 1);
    this.segments = this.segments
      .filter(([a, b]) => a !== i && b !== i)
      .map(([a, b]) => [a > i ? a - 1 : a, b > i ? b - 1 : b]);
    this.selected = -1;
    this.edited();
  }

  private shownStep(): number {
    const steps = this.drawing?.steps ?? 0;
    return this.step < 0 ? steps : this.step;
  }

  private goTo(step: number, stop = true): void {
    if (stop) this.stopPlay();
    const steps = this.drawing?.steps ?? 0;
    const s = Math.max(0, Math.min(steps, Math.round(step)));
    this.step = s >= steps ? -1 : s;
    this.ask();
  }

  private togglePlay(): void {
    if (this.timer) {
      this.stopPlay();
      return;
    }
    if (this.step < 0) this.step = 0;
    this.play.textContent = '⏸';
    this.play.dataset.playing = 'true';
    this.ask();
    this.timer = setInterval(() => {
      if (this.step < 0) this.stopPlay();
      else this.goTo(this.step + 1, false);
    }, PLAY_INTERVAL);
  }

  private stopPlay(): void {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    this.play.textContent = '▶';
    this.play.dataset.playing = 'false';
  }

  // Pointer gestures: press a point to drag it (or, drawing segments, to run a segment from
  // it); press the background to pan, or click it to add a point; two fingers pinch to zoom.

  private pointerDown(e: PointerEvent): void {
    this.canvas.focus();
    this.canvas.setPointerCapture?.(e.pointerId);
    this.pointers.set(e.pointerId, [e.clientX, e.clientY]);
    if (this.pointers.size === 2) {
      this.gesture = { kind: 'pinch', distance: this.pinchDistance() };
      return;
    }
    const point = this.hit(e);
    if (point >= 0) this.selected = point;
    this.gesture = { kind: 'press', x: e.clientX, y: e.clientY, point };
    this.draw();
  }

  private pointerMove(e: PointerEvent): void {
    if (!this.pointers.has(e.pointerId)) return;
    this.pointers.set(e.pointerId, [e.clientX, e.clientY]);
    const g = this.gesture;
    if (!g) return;
    if (g.kind === 'pinch') {
      const distance = this.pinchDistance();
      if (g.distance > 0) this.zoomAt(this.pinchCentre(), distance / g.distance);
      g.distance = distance;
      return;
    }
    if (g.kind === 'press') {
      if (Math.hypot(e.clientX - g.x, e.clientY - g.y) < CLICK_SLOP) return;
      if (g.point < 0) this.gesture = { kind: 'pan', x: g.x, y: g.y };
      else if (this.mode.value === 'segments') this.gesture = { kind: 'segment', from: g.point, to: this.toWorld(e) };
      else this.gesture = { kind: 'move', point: g.point };
    }
    const now = this.gesture!;
    if (now.kind === 'move') {
      this.points[now.point] = this.toWorld(e);
      this.edited();
    } else if (now.kind === 'segment') {
      now.to = this.toWorld(e);
      this.draw();
    } else if (now.kind === 'pan') {
      this.centre = [
        this.centre[0] - (e.clientX - now.x) / this.scale,
        this.centre[1] + (e.clientY - now.y) / this.scale,
      ];
      now.x = e.clientX;
      now.y = e.clientY;
      this.viewMoved = true;
      this.ask();
    }
  }

  private pointerUp(e: PointerEvent): void {
    this.pointers.delete(e.pointerId);
    const g = this.gesture;
    this.gesture = null;
    if (!g) return;
    if (g.kind === 'press' && g.point < 0 && this.mode.value === 'points') {
      if (this.points.length < MAX_PLANAR_POINTS) {
        this.points.push(this.toWorld(e));
        this.selected = this.points.length - 1;
        this.edited();
      } else {
        this.error = `the view takes up to ${MAX_PLANAR_POINTS} points`;
      }
    } else if (g.kind === 'segment') {
      const to = this.hit(e);
      const known = this.segments.some(([a, b]) => (a === g.from && b === to) || (a === to && b === g.from));
      if (to >= 0 && to !== g.from && !known) {
        this.segments.push([g.from, to]);
        this.edited();
      }
    } else if (g.kind === 'pinch' && this.pointers.size === 1) {
      return; // the other finger lifts next
    }
    this.draw();
  }

  private wheel(e: WheelEvent): void {
    e.preventDefault();
    this.zoomAt([e.clientX, e.clientY], Math.exp(-e.deltaY * 0.0015));
  }

  private zoomAt(client: [number, number], factor: number): void {
    const before = this.clientToWorld(client[0], client[1]);
    this.scale = Math.min(1e9, Math.max(1e-9, this.scale * factor));
    this.viewMoved = true;
    const after = this.clientToWorld(client[0], client[1]);
    this.centre = [this.centre[0] + before[0] - after[0], this.centre[1] + before[1] - after[1]];
    this.ask();
  }

  private pinchDistance(): number {
    const [a, b] = [...this.pointers.values()];
    return Math.hypot(a[0] - b[0], a[1] - b[1]);
  }

  private pinchCentre(): [number, number] {
    const [a, b] = [...this.pointers.values()];
    return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
  }

  /** Fits the points (or the unit square) in view when asked to and the canvas has a size. */
  private fitIfNeeded(): void {
    const r = this.canvas.getBoundingClientRect();
    if (!this.fitPending || r.width === 0 || r.height === 0) return;
    this.fitPending = false;
    this.viewMoved = false;
    let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
    for (const [x, y] of this.points.length > 1 ? this.points : [[0, 0] as const, [1, 1] as const]) {
      x0 = Math.min(x0, x);
      y0 = Math.min(y0, y);
      x1 = Math.max(x1, x);
      y1 = Math.max(y1, y);
    }
    const size = Math.max(x1 - x0, y1 - y0, 1e-9);
    this.centre = [(x0 + x1) / 2, (y0 + y1) / 2];
    this.scale = (0.88 * Math.min(r.width, r.height)) / size;
  }

  private clientToWorld(cx: number, cy: number): [number, number] {
    const r = this.canvas.getBoundingClientRect();
    return [
      this.centre[0] + (cx - r.left - r.width / 2) / this.scale,
      this.centre[1] - (cy - r.top - r.height / 2) / this.scale,
    ];
  }

  private toWorld(e: PointerEvent): [number, number] {
    return this.clientToWorld(e.clientX, e.clientY);
  }

  private visibleBox(): [number, number, number, number] {
    this.fitIfNeeded();
    if (!(this.scale > 0) || !Number.isFinite(this.scale)) return [0, 0, 1, 1]; // not laid out yet
    const r = this.canvas.getBoundingClientRect();
    const [x0, y1] = this.clientToWorld(r.left, r.top);
    const [x1, y0] = this.clientToWorld(r.right, r.bottom);
    return [x0, y0, x1, y1];
  }

  private hit(e: PointerEvent): number {
    const r = this.canvas.getBoundingClientRect();
    const onScreen = this.points.map(([x, y]): [number, number] => [
      r.left + r.width / 2 + (x - this.centre[0]) * this.scale,
      r.top + r.height / 2 - (y - this.centre[1]) * this.scale,
    ]);
    return nearestPoint(onScreen, e.clientX, e.clientY);
  }

  /** Asks the core for the drawing of the current points and step; only the newest is drawn. */
  private ask(): void {
    const request: PlanarRequest = {
      points: this.points.map((p) => [p[0], p[1]]),
      segments: this.segments.map((s) => [s[0], s[1]]),
      step: this.step,
      box: this.visibleBox(),
      circles: this.layerBoxes.circles.checked,
    };
    this.answers.ask(
      this.planar(request),
      (drawing) => {
        this.drawing = drawing;
        this.drawingPoints = request.points.length;
        this.draw();
      },
      (message) => {
        this.drawing = null;
        this.error = message;
        this.draw();
      },
    );
    this.draw();
  }

  private draw(): void {
    if (this.canvas.clientWidth === 0) return;
    const g = this.canvas.getContext('2d');
    if (!g) return;
    this.fitIfNeeded();
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    const s = this.scale * ratio;
    const transform = {
      ratio,
      x: (u: number) => w / 2 + (u - this.centre[0]) * s,
      y: (v: number) => h / 2 - (v - this.centre[1]) * s,
    };
    const layers = {
      triangles: this.layerBoxes.triangles.checked,
      hull: this.layerBoxes.hull.checked,
      voronoi: this.layerBoxes.voronoi.checked,
      circles: this.layerBoxes.circles.checked,
    };
    const g0 = this.gesture;
    const rubberBand: [[number, number], [number, number]] | null =
      g0?.kind === 'segment' ? [this.points[g0.from], g0.to] : null;
    const d = this.drawingPoints === this.points.length ? this.drawing : null;
    drawPlanar(g, w, h, transform, this.points, this.segments, d, layers, this.selected, rubberBand);

    const steps = d?.steps ?? 0;
    this.slider.max = String(steps);
    this.slider.value = String(this.shownStep());
    this.slider.disabled = steps === 0;
    this.note.textContent = this.describe(d);
    this.stepText.textContent = d ? describeStep(d) : '';
    const c = this.canvas.dataset;
    c.points = String(this.points.length);
    c.segments = String(this.segments.length);
    c.triangles = String(d?.triangles.length ?? 0);
    c.hull = String(d?.hull.length ?? 0);
    c.cells = String(d?.cells.length ?? 0);
    c.constraints = String(d?.constraints.length ?? 0);
    c.step = String(d?.step ?? 0);
    c.steps = String(steps);
    c.event = d?.event?.kind ?? 'finished';
    // World to CSS pixels from the canvas centre: x = (u - cx) * scale, y = (cy - v) * scale.
    c.transform = `${this.centre[0]},${this.centre[1]},${this.scale}`;
  }

  private describe(d: PlanarDrawing | null): string {
    const n = this.points.length;
    if (this.error) return `${n} points: ${this.error}`;
    if (!d) return '';
    if (d.note) return `${n} points: ${d.note}`;
    const m = this.segments.length;
    const segments = m ? `, ${m} segment${m === 1 ? '' : 's'}` : '';
    const unlinked = this.spec.length > MAX_LINKED_SITES ? ' (too many points for the link)' : '';
    return `${n} points${segments}: ${d.triangles.length} triangles, ${d.hull.length} hull corners${unlinked}`;
  }
}

/** What the step shown decided, in words. */
function describeStep(d: PlanarDrawing): string {
  if (!d.event) return d.steps ? `Finished: ${d.steps} steps of insertion and flips. Press ▶ to watch them.` : '';
  const e: PlanarEvent = d.event;
  const at = `Step ${d.step + 1} of ${d.steps}: `;
  const tri = `(${e.triangle.join(', ')})`;
  // A ghost triangle stands for the outside beyond one hull edge: its two finite corners.
  const ghost = e.triangle.includes(-1);
  const hullEdge = e.triangle.filter((i) => i >= 0).join('–');
  const edge = `${e.edge[0]}–${e.edge[1]}`;
  switch (e.kind) {
    case 'insert':
      return ghost
        ? `${at}point ${e.point} lies outside the hull, beyond its edge ${hullEdge}: the outside there splits, and the point joins the hull.`
        : `${at}point ${e.point} lands in triangle ${tri}, which splits in three.`;
    case 'split_edge':
      return `${at}point ${e.point} lies on the edge ${edge}: the triangles beside it split in four.`;
    case 'flip':
      return ghost
        ? `${at}point ${e.point} lies beyond the hull edge ${hullEdge} as seen from the new point: the hull grows round it.`
        : `${at}point ${e.point} lies inside the circumcircle of ${tri}: the edge ${edge} is not Delaunay and flips.`;
    case 'duplicate':
      return `${at}point ${e.point} is at the place of point ${e.edge[0]}: it is left out.`;
  }
}

function checkbox(checked: boolean): HTMLInputElement {
  const box = document.createElement('input');
  box.type = 'checkbox';
  box.checked = checked;
  return box;
}
