// The views Polylab has, registered in one place: a new view is one module and one entry here.
import type { CurveDrawing, CurveRequest, PlanarDrawing, PlanarRequest } from '../engine/types';
import { CurveEditor } from './curve_editor';
import { DelaunayView } from './delaunay_view';
import { iterationSeries } from './display';
import { ModelView } from './model_view';
import { ConvergencePlot, FieldHistogram } from './plots';
import { ViewRegistry } from './registry';
import { UvView } from './uv_view';

/** What views need from the engine. */
export interface ViewServices {
  curve(request: CurveRequest): Promise<CurveDrawing>;
  /** The curve editor's polygon changed (for the link). */
  curveChanged(spec: string): void;
  planar(request: PlanarRequest): Promise<PlanarDrawing>;
  /** The Delaunay view's point set changed (for the link). */
  sitesChanged(spec: string): void;
}

export function builtinViews(services: ViewServices): ViewRegistry {
  const views = new ViewRegistry();
  views.register({
    id: 'model',
    title: '3D view',
    slot: 'main',
    when: () => true,
    create: (container) => new ModelView(container),
  });
  views.register({
    id: 'uv',
    title: 'UV layout',
    slot: 'main',
    when: (d) => d.uv && (d.model?.arrays.uvs.length ?? 0) > 0,
    create: (container) => new UvView(container),
  });
  views.register({
    id: 'curves',
    title: 'Curve editor',
    slot: 'main',
    when: (d) => d.curves,
    create: (container) =>
      new CurveEditor(
        container,
        (request) => services.curve(request),
        (spec) => services.curveChanged(spec),
      ),
  });
  views.register({
    id: 'delaunay',
    title: 'Delaunay 2D',
    slot: 'main',
    when: (d) => d.delaunay,
    create: (container) =>
      new DelaunayView(
        container,
        (request) => services.planar(request),
        (spec) => services.sitesChanged(spec),
      ),
  });
  views.register({
    id: 'convergence',
    title: 'Convergence',
    slot: 'result',
    when: (d) => iterationSeries(d.result) !== null,
    create: (container) => new ConvergencePlot(container, 'figure-plot'),
  });
  views.register({
    id: 'histogram',
    title: 'Histogram of the field',
    slot: 'fields',
    when: (d) => d.field !== null,
    create: (container) => new FieldHistogram(container, 'histogram'),
  });
  return views;
}
