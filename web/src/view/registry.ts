// The view registry: every view (the 3D view, the UV layout, plots, and later 2D canvases and
// step-through views) is declared once with where it goes, when it shows and how it is made.
// The view host mounts them; nothing else needs to know a view exists.
import type { Display } from './display';

/**
 * Where a view goes: 'main' shares the view area with the other main views; the others are
 * slots inside panels ('result' under an operation's figures, 'fields' in the colour panel).
 */
export type ViewSlot = 'main' | 'result' | 'fields';

export interface ViewInstance {
  /** Draws what `display` holds (called whenever it changes, only while the view shows). */
  update(display: Display): void;
  /** The view's size changed. */
  resize?(): void;
}

export interface ViewDefinition<V extends ViewInstance = ViewInstance> {
  id: string;
  title: string;
  slot: ViewSlot;
  /** Whether the view shows for this display. */
  when(display: Display): boolean;
  /** Builds the view inside its (empty) container. */
  create(container: HTMLElement): V;
}

export class ViewRegistry {
  private definitions: ViewDefinition[] = [];

  register<V extends ViewInstance>(definition: ViewDefinition<V>): void {
    if (this.definitions.some((d) => d.id === definition.id))
      throw new Error(`the view '${definition.id}' is registered twice`);
    this.definitions.push(definition);
  }

  get all(): readonly ViewDefinition[] {
    return this.definitions;
  }
}
