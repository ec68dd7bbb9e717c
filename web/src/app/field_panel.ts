// "Colour by": which field is shown in colour (with its colour map and clipping), and the
// direction overlays (principal directions, normals). It fetches what it shows from the engine
// and hands the views a DisplayedField and overlays; the list always holds exactly the fields
// the current model has, so a field dropped by an operation disappears with its colours.
import type { Engine } from '../engine/engine';
import type { FieldInfo } from '../engine/types';
import { Signal } from '../shared/signal';
import type { Colormap } from '../view/colormap';
import type { DirectionOverlay, DisplayedField } from '../view/display';
import { element } from './dom';
import type { CurrentModel } from './session';
import { DEFAULT_VIEW } from './state';
import type { ViewStateModel } from './view_state';

export class FieldPanel {
  /** The shown field or overlays changed. */
  readonly changed = new Signal<void>();
  displayed: DisplayedField | null = null;
  overlays: DirectionOverlay[] = [];
  private model: CurrentModel | null = null;
  private cache = new Map<string, Float32Array>();
  private select = element<HTMLSelectElement>('field-select');
  private colormap = element<HTMLSelectElement>('colormap-select');
  private clamp = element<HTMLInputElement>('field-clamp');
  private directions = element<HTMLInputElement>('directions-toggle');
  private normals = element<HTMLInputElement>('normals-toggle');
  /** Guards against an older fetch finishing after a newer one. */
  private generation = 0;

  constructor(
    private engine: Engine,
    private view: ViewStateModel,
  ) {
    this.select.addEventListener('change', () => view.set({ field: this.select.value }));
    this.colormap.addEventListener('change', () => view.set({ colormap: this.colormap.value as Colormap }));
    this.clamp.addEventListener('change', () => {
      const v = Number(this.clamp.value);
      view.set({ clamp: Number.isFinite(v) ? Math.min(25, Math.max(0, v)) : DEFAULT_VIEW.clamp });
    });
    this.directions.addEventListener('change', () => view.set({ directions: this.directions.checked }));
    this.normals.addEventListener('change', () => view.set({ normals: this.normals.checked }));
    view.changed.subscribe(() => void this.refresh());
  }

  /**
   * A new current model (or none): its field list, cached values, and what can be overlaid.
   * `field`, if given, is the field to show now ('' for none).
   */
  async setModel(model: CurrentModel | null, field?: string): Promise<void> {
    this.model = model;
    this.cache = new Map(model?.fieldValues ?? []);
    const fields = model?.stats.fields ?? [];
    this.select.replaceChildren(new Option('none', ''));
    for (const f of fields) this.select.add(new Option(`${f.name} (${f.location})`, f.name));
    // A field the model does not have is not shown (an operation dropped it, say).
    const wanted = field ?? this.view.value.field;
    const shown = fields.some((f) => f.name === wanted) ? wanted : '';
    if (shown !== this.view.value.field) this.view.set({ field: shown });
    await this.refresh();
  }

  /** Toggles the normals overlay (the N key), where the model has normals to show. */
  toggleNormals(): void {
    if (!element('normals-row').hidden) this.view.set({ normals: !this.view.value.normals });
  }

  private async refresh(): Promise<void> {
    const generation = ++this.generation;
    const v = this.view.value;
    this.select.value = v.field;
    this.colormap.value = v.colormap;
    this.clamp.value = String(v.clamp);
    this.directions.checked = v.directions;
    this.normals.checked = v.normals;
    const model = this.model;
    const hasDirections = model?.stats.vector_fields.includes('principal_direction_max') ?? false;
    const hasNormals = !!model && (model.stats.attributes.normals || model.stats.faces > 0);
    element('directions-row').hidden = !hasDirections;
    element('normals-row').hidden = !hasNormals;

    let field: DisplayedField | null;
    let overlays: DirectionOverlay[];
    try {
      const info = model?.stats.fields.find((f) => f.name === v.field);
      field = model && info ? await this.fieldOf(model, info, v.colormap, v.clamp) : null;
      overlays = model ? await this.overlaysOf(model, hasDirections && v.directions, hasNormals && v.normals) : [];
    } catch (error) {
      // The model was replaced while its values were on the way: the newer refresh shows it.
      if (generation !== this.generation) return;
      throw error;
    }
    if (generation !== this.generation) return;
    const overlaysChanged =
      overlays.length !== this.overlays.length || overlays.some((o, i) => o.directions !== this.overlays[i].directions);
    if (field === this.displayed && !overlaysChanged) return;
    this.displayed = field;
    if (overlaysChanged) this.overlays = overlays;
    this.changed.emit();
  }

  private async fieldOf(
    model: CurrentModel,
    info: FieldInfo,
    colormap: Colormap,
    clamp: number,
  ): Promise<DisplayedField> {
    const values = this.cache.get(info.name) ?? (await this.engine.field(model.model, info.name));
    this.cache.set(info.name, values);
    const d = this.displayed;
    if (d && d.values === values && d.colormap === colormap && d.clamp === clamp) return d;
    return { name: info.name, location: info.location, values, colormap, clamp };
  }

  private async overlaysOf(model: CurrentModel, directions: boolean, normals: boolean): Promise<DirectionOverlay[]> {
    const overlays: DirectionOverlay[] = [];
    if (directions) {
      const vector = async (name: string) => {
        const key = `direction:${name}`;
        const values = this.cache.get(key) ?? (await this.engine.vectorField(model.model, name));
        this.cache.set(key, values);
        return values;
      };
      const [max, min] = await Promise.all([vector('principal_direction_max'), vector('principal_direction_min')]);
      const length = 0.8 * model.stats.edge_length.mean;
      overlays.push(
        { directions: max, color: 0xff9a3c, length, centred: true },
        { directions: min, color: 0x4fd6ff, length, centred: true },
      );
    }
    if (normals) {
      const length = model.stats.faces > 0 ? 1.5 * model.stats.edge_length.mean : 0.008 * model.stats.bbox.diagonal;
      overlays.push({ directions: model.arrays.normals, color: 0xb8f06a, length, centred: false });
    }
    return overlays;
  }
}
