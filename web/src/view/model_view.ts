// The 3D view as a registered view: the Three.js viewer and the field legend over it, redrawn
// from the display piece by piece (only what changed is rebuilt).
import { overlayLines } from './overlay_lines';
import { fieldColors, fieldRange } from './colormap';
import type { Display, DisplayedField } from './display';
import { FieldLegend } from './field_legend';
import type { ViewInstance } from './registry';
import { Viewer } from './viewer';

export class ModelView implements ViewInstance {
  readonly viewer: Viewer;
  private legend: FieldLegend;
  private shown: Partial<Display> = {};
  private opening = -1;
  private shownArrays: Display['preview'] | undefined = undefined;

  constructor(container: HTMLElement) {
    this.viewer = new Viewer(container);
    this.legend = new FieldLegend(container);
  }

  update(display: Display): void {
    const v = this.viewer;
    const model = display.model;
    const arrays = display.preview ?? model?.arrays;
    if (arrays !== this.shownArrays) {
      if (model && arrays) v.setModel(arrays, model.opening === this.opening);
      else v.clearModel();
      this.shownArrays = arrays;
      this.opening = model?.opening ?? -1;
      // A new geometry has none of the old colours or overlays.
      this.shown.field = undefined;
      this.shown.overlays = undefined;
    }
    this.shown.model = model;
    if (display.settings !== this.shown.settings) v.apply(display.settings);
    this.shown.settings = display.settings;
    if (!sameField(display.field, this.shown.field)) this.showField(display.field);
    this.shown.field = display.field;
    if (display.overlays !== this.shown.overlays) v.showDirections(display.overlays);
    this.shown.overlays = display.overlays;
    if (display.scene !== this.shown.scene) v.setScene(display.scene);
    this.shown.scene = display.scene;
    if (display.pairs !== this.shown.pairs || display.pairSize !== this.shown.pairSize)
      v.setPairMarkers(display.pairs, display.pairSize);
    this.shown.pairs = display.pairs;
    if (display.overlay?.data !== this.shown.overlay?.data || display.overlay?.depth !== this.shown.overlay?.depth)
      v.setLines(display.overlay ? overlayLines(display.overlay.data, display.overlay.depth) : null);
    this.shown.overlay = display.overlay;
    if (display.net !== this.shown.net) v.setNet(display.net);
    this.shown.net = display.net;
    this.shown.pairSize = display.pairSize;
  }

  private showField(field: DisplayedField | null): void {
    if (!field) {
      this.viewer.showColors(null, 'vertex');
      this.legend.hide();
      return;
    }
    const range = fieldRange(field.values, field.clamp);
    this.viewer.showColors(fieldColors(field.values, range, field.colormap), field.location);
    this.legend.show(`${field.name} (${field.location})`, range, field.colormap, field.clamp);
  }
}

function sameField(a: DisplayedField | null | undefined, b: DisplayedField | null | undefined): boolean {
  if (!a || !b) return a === b;
  return a.values === b.values && a.colormap === b.colormap && a.clamp === b.clamp && a.location === b.location;
}
