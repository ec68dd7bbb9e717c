// The toolbar's view settings: shading, wireframe, point size, the checker and the UV layout
// (offered only for models with UVs), the curve editor, the Delaunay view, and Fit.
import type { ViewSettings } from '../view/display';
import { element } from './dom';
import type { ViewStateModel } from './view_state';

export class ViewControls {
  private shading = element<HTMLSelectElement>('shading-select');
  private wireframe = element<HTMLInputElement>('wireframe-toggle');
  private checker = element<HTMLInputElement>('checker-toggle');
  private uv = element<HTMLInputElement>('uv-toggle');
  private curves = element<HTMLInputElement>('curve-toggle');
  private delaunay = element<HTMLInputElement>('delaunay-toggle');
  private pointSize = element<HTMLInputElement>('point-size');
  private settingsValue: ViewSettings;

  constructor(
    private view: ViewStateModel,
    fit: () => void,
  ) {
    this.settingsValue = this.settingsOf();
    this.shading.addEventListener('change', () =>
      view.set({ shading: this.shading.value === 'flat' ? 'flat' : 'smooth' }),
    );
    this.wireframe.addEventListener('change', () => view.set({ wireframe: this.wireframe.checked }));
    this.checker.addEventListener('change', () => view.set({ checker: this.checker.checked }));
    this.uv.addEventListener('change', () => view.set({ uv: this.uv.checked }));
    this.curves.addEventListener('change', () => view.set({ curves: this.curves.checked }));
    this.delaunay.addEventListener('change', () => view.set({ delaunay: this.delaunay.checked }));
    this.pointSize.addEventListener('input', () => view.set({ pointSize: Number(this.pointSize.value) }));
    element('fit-view').addEventListener('click', fit);
    view.changed.subscribe(() => this.show());
  }

  /** The settings the 3D view draws with (a new object only when one of them changes). */
  get settings(): ViewSettings {
    const next = this.settingsOf();
    const s = this.settingsValue;
    if (
      next.shading !== s.shading ||
      next.wireframe !== s.wireframe ||
      next.pointSize !== s.pointSize ||
      next.checker !== s.checker
    )
      this.settingsValue = next;
    return this.settingsValue;
  }

  /** Offers the UV toggles only for models with UVs, and the point size only for clouds. */
  setModel(hasUvs: boolean, pointCloud: boolean): void {
    for (const toggle of [this.checker, this.uv]) {
      toggle.disabled = !hasUvs;
      toggle.parentElement!.hidden = !hasUvs;
    }
    element('point-size-label').hidden = !pointCloud;
  }

  private settingsOf(): ViewSettings {
    const v = this.view.value;
    return { shading: v.shading, wireframe: v.wireframe, pointSize: v.pointSize, checker: v.checker };
  }

  private show(): void {
    const v = this.view.value;
    this.shading.value = v.shading;
    this.wireframe.checked = v.wireframe;
    this.pointSize.value = String(v.pointSize);
    this.checker.checked = v.checker;
    this.uv.checked = v.uv;
    this.curves.checked = v.curves;
    this.delaunay.checked = v.delaunay;
  }
}
