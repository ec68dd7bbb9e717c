// The 2D curve editor: a control polygon the user draws (click to add a point, drag to move one,
// Delete to remove the selected one) made into its Bézier, B-spline or NURBS curve by the core,
// with de Casteljau's or de Boor's construction of the point at the parameter slider drawn
// round by round. Weights (NURBS) show as the size of the points.
import type { CurveDrawing, CurveRequest } from '../engine/types';
import { curveSpecText, MAX_CURVE_POINTS, parseCurveSpec, type CurveKind } from '../shared/curve_spec';
import { formatNumber } from '../shared/format';
import { dot, NewestAnswer, nearestPoint, polyline } from './canvas_2d';
import { fillChoices, labelled } from './controls';
import type { Display } from './display';
import type { ViewInstance } from './registry';

const BACKGROUND = '#1b1f27';
const GRID = '#262c38';
const POLYGON = 'rgba(174, 187, 208, 0.55)';
const POINT = '#aebbd0';
const SELECTED = '#ffb347';
const CURVE = '#4fc3f7';
const ROUNDS = ['#7e8cff', '#b57bff', '#ff7bd5', '#ff8a65', '#ffd54f', '#aed581', '#4db6ac'];

/** A starting polygon, so the editor opens on a curve rather than on nothing. */
const START: [number, number][] = [
  [0.1, 0.2],
  [0.28, 0.78],
  [0.55, 0.85],
  [0.7, 0.25],
  [0.9, 0.6],
];

/** The start as a link would have it; links leave it out. */
const START_SPEC = curveSpecText({
  kind: 'bspline',
  degree: 3,
  t: 0.5,
  points: START,
  weights: START.map(() => 1),
});

export class CurveEditor implements ViewInstance {
  private canvas = document.createElement('canvas');
  private kind = document.createElement('select');
  private degree = document.createElement('input');
  private t = document.createElement('input');
  private weight = document.createElement('input');
  private note = document.createElement('span');
  private points: [number, number][] = START.map((p) => [p[0], p[1]]);
  private weights: number[] = START.map(() => 1);
  private selected = -1;
  private dragging = false;
  private drawing: CurveDrawing | null = null;
  private error = '';
  private answers = new NewestAnswer();
  /** The polygon as the link has it: what this editor last showed or said. */
  private spec = START_SPEC;

  constructor(
    container: HTMLElement,
    private curve: (request: CurveRequest) => Promise<CurveDrawing>,
    private changed: (spec: string) => void,
  ) {
    container.dataset.testid = 'curve-editor';
    container.classList.add('uv-panel', 'curve-editor');
    const title = document.createElement('h3');
    title.textContent = 'Curve editor ';
    this.note.className = 'note';
    this.note.dataset.testid = 'curve-note';
    title.appendChild(this.note);

    const controls = document.createElement('div');
    controls.className = 'curve-controls';
    fillChoices(
      this.kind,
      [
        ['bspline', 'B-spline'],
        ['bezier', 'Bézier'],
        ['nurbs', 'NURBS'],
      ],
      'curve-kind',
      'Kind of curve',
    );
    this.degree.type = 'number';
    this.degree.min = '1';
    this.degree.max = '9';
    this.degree.value = '3';
    this.degree.dataset.testid = 'curve-degree';
    this.degree.setAttribute('aria-label', 'Degree');
    this.t.type = 'range';
    this.t.min = '0';
    this.t.max = '1';
    this.t.step = '0.005';
    this.t.value = '0.5';
    this.t.dataset.testid = 'curve-t';
    this.t.setAttribute('aria-label', 'Parameter of the construction');
    this.weight.type = 'number';
    this.weight.min = '0.05';
    this.weight.max = '20';
    this.weight.step = '0.1';
    this.weight.dataset.testid = 'curve-weight';
    this.weight.setAttribute('aria-label', 'Weight of the selected point');
    const clear = document.createElement('button');
    clear.type = 'button';
    clear.textContent = 'Clear';
    clear.dataset.testid = 'curve-clear';
    clear.addEventListener('click', () => {
      this.points = [];
      this.weights = [];
      this.selected = -1;
      this.ask();
    });
    controls.append(
      labelled('Kind', this.kind),
      labelled('Degree', this.degree),
      labelled('t', this.t),
      labelled('Weight', this.weight),
      clear,
    );

    this.canvas.dataset.testid = 'curve-canvas';
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute(
      'aria-label',
      'Control polygon: click to add a point, drag to move it, Delete to remove the selected one',
    );
    container.append(title, controls, this.canvas);

    this.kind.addEventListener('change', () => this.ask());
    this.degree.addEventListener('input', () => this.ask());
    this.t.addEventListener('input', () => this.ask());
    this.weight.addEventListener('input', () => {
      const w = Number(this.weight.value);
      if (this.selected >= 0 && Number.isFinite(w)) {
        this.weights[this.selected] = w;
        this.ask();
      }
    });
    this.canvas.addEventListener('pointerdown', (e) => this.pointerDown(e));
    this.canvas.addEventListener('pointermove', (e) => {
      if (!this.dragging || this.selected < 0) return;
      this.points[this.selected] = this.toPlane(e);
      this.ask();
    });
    const stop = () => (this.dragging = false);
    this.canvas.addEventListener('pointerup', stop);
    this.canvas.addEventListener('pointercancel', stop);
    this.canvas.addEventListener('keydown', (e) => {
      if ((e.key === 'Delete' || e.key === 'Backspace') && this.selected >= 0) {
        this.points.splice(this.selected, 1);
        this.weights.splice(this.selected, 1);
        this.selected = Math.min(this.selected, this.points.length - 1);
        this.ask();
        e.preventDefault();
      }
    });
    this.ask();
  }

  update(display: Display): void {
    // A polygon from a link (or undo of the view): take it, else keep drawing our own.
    const wanted = display.curve || START_SPEC;
    if (wanted !== this.spec) {
      const spec = parseCurveSpec(wanted);
      if (typeof spec !== 'string') {
        this.kind.value = spec.kind;
        this.degree.value = String(spec.degree);
        this.t.value = String(spec.t);
        this.points = spec.points;
        this.weights = spec.weights;
        this.selected = -1;
        this.spec = wanted;
        this.ask();
        return;
      }
    }
    this.draw();
  }

  resize(): void {
    this.draw();
  }

  private pointerDown(e: PointerEvent): void {
    this.canvas.focus();
    const hit = this.hit(e);
    if (hit >= 0) {
      this.selected = hit;
    } else if (this.points.length < MAX_CURVE_POINTS) {
      this.points.push(this.toPlane(e));
      this.weights.push(1);
      this.selected = this.points.length - 1;
    }
    this.dragging = true;
    this.canvas.setPointerCapture?.(e.pointerId);
    this.ask();
  }

  /** The request for the current polygon, sent to the core; only the newest answer is drawn. */
  private ask(): void {
    this.weight.disabled = this.kind.value !== 'nurbs' || this.selected < 0;
    if (this.selected >= 0) this.weight.value = String(this.weights[this.selected]);
    const kind = this.kind.value as CurveKind;
    const degree = Math.min(9, Math.max(1, Math.round(Number(this.degree.value) || 3)));
    const t = Number(this.t.value);
    const spec = curveSpecText({ kind, degree, t, points: this.points, weights: this.weights });
    if (spec !== this.spec) {
      this.spec = spec;
      this.changed(spec === START_SPEC ? '' : spec);
    }
    const request: CurveRequest = {
      kind,
      degree,
      points: this.points.map((p) => [p[0], p[1]]),
      weights: this.weights.slice(),
      t,
      samples: 256,
    };
    this.answers.ask(
      this.curve(request),
      (drawing) => {
        this.drawing = drawing;
        this.error = '';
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

  private geometry(): { ratio: number; x: (u: number) => number; y: (v: number) => number } {
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    // The unit square, centred, as large as fits; y up.
    const size = Math.min(w, h);
    const ox = (w - size) / 2,
      oy = (h - size) / 2;
    return { ratio, x: (u) => ox + u * size, y: (v) => oy + (1 - v) * size };
  }

  private toPlane(e: PointerEvent): [number, number] {
    const r = this.canvas.getBoundingClientRect();
    const side = Math.min(r.width, r.height);
    const u = (e.clientX - r.left - (r.width - side) / 2) / side;
    const v = 1 - (e.clientY - r.top - (r.height - side) / 2) / side;
    return [clamp01(u), clamp01(v)];
  }

  private hit(e: PointerEvent): number {
    const r = this.canvas.getBoundingClientRect();
    const side = Math.min(r.width, r.height);
    const onScreen = this.points.map(([u, v]): [number, number] => [
      r.left + (r.width - side) / 2 + u * side,
      r.top + (r.height - side) / 2 + (1 - v) * side,
    ]);
    return nearestPoint(onScreen, e.clientX, e.clientY);
  }

  private draw(): void {
    if (this.canvas.clientWidth === 0) return;
    const g = this.canvas.getContext('2d');
    if (!g) return;
    const { ratio, x, y } = this.geometry();
    g.fillStyle = BACKGROUND;
    g.fillRect(0, 0, this.canvas.width, this.canvas.height);
    g.strokeStyle = GRID;
    g.lineWidth = ratio;
    for (let i = 0; i <= 10; ++i) {
      polyline(g, [
        [x(i / 10), y(0)],
        [x(i / 10), y(1)],
      ]);
      polyline(g, [
        [x(0), y(i / 10)],
        [x(1), y(i / 10)],
      ]);
    }
    const screen = (p: number[]): [number, number] => [x(p[0]), y(p[1])];
    g.strokeStyle = POLYGON;
    g.lineWidth = 1.5 * ratio;
    polyline(g, this.points.map(screen));
    const d = this.drawing;
    if (d) {
      // The rounds of the construction after the acting control points, each a polyline.
      d.construction.forEach((round, r) => {
        if (r === 0) return;
        g.strokeStyle = g.fillStyle = ROUNDS[(r - 1) % ROUNDS.length];
        g.lineWidth = 1.25 * ratio;
        polyline(g, round.map(screen));
        for (const p of round) dot(g, screen(p), 3 * ratio);
      });
      g.strokeStyle = CURVE;
      g.lineWidth = 2.5 * ratio;
      polyline(g, d.curve.map(screen));
      const last = d.construction[d.construction.length - 1];
      if (last?.length) {
        g.fillStyle = '#ffffff';
        dot(g, screen(last[0]), 5 * ratio);
      }
    }
    const nurbs = this.kind.value === 'nurbs';
    this.points.forEach((p, i) => {
      g.fillStyle = i === this.selected ? SELECTED : POINT;
      const weight = nurbs ? this.weights[i] : 1;
      dot(g, screen(p), Math.max(2, 4 + 2 * Math.log2(weight)) * ratio);
    });
    this.note.textContent = this.describe(d);
    this.canvas.dataset.points = String(this.points.length);
    this.canvas.dataset.rounds = String(d ? d.construction.length - 1 : 0);
  }

  private describe(d: CurveDrawing | null): string {
    const n = this.points.length;
    if (this.error) return `${n} points: ${this.error}`;
    if (!d) return '';
    const method = this.kind.value === 'bezier' ? "de Casteljau's" : "de Boor's";
    return `${n} points, degree ${d.degree}; ${method} construction at t = ${formatNumber(d.parameter)}`;
  }
}

function clamp01(x: number): number {
  return Math.min(1, Math.max(0, x));
}
