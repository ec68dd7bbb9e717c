// Mounts the registered views into their slots and keeps them in step with the display: a view
// shows while its `when` holds, and the main views share the view area side by side (or one
// above the other in a tall area), each framed in its own pane.
import type { Display } from './display';
import type { ViewDefinition, ViewInstance, ViewRegistry, ViewSlot } from './registry';

interface Mounted {
  definition: ViewDefinition;
  pane: HTMLElement;
  instance: ViewInstance;
}

export class ViewHost {
  private mounted: Mounted[] = [];
  private display: Display | null = null;

  constructor(
    registry: ViewRegistry,
    private slots: Record<ViewSlot, HTMLElement>,
  ) {
    for (const definition of registry.all) {
      const pane = document.createElement('div');
      pane.className = `view-pane view-pane-${definition.slot}`;
      pane.dataset.view = definition.id;
      pane.hidden = true;
      slots[definition.slot].appendChild(pane);
      this.mounted.push({ definition, pane, instance: definition.create(pane) });
    }
    const main = slots.main;
    new ResizeObserver(() => this.arrangeMain()).observe(main);
  }

  /** The instance of a registered view, to call what only it offers (fit, pick, screenshot). */
  get<V extends ViewInstance>(id: string): V {
    const m = this.mounted.find((v) => v.definition.id === id);
    if (!m) throw new Error(`no view '${id}' is registered`);
    return m.instance as V;
  }

  /** Whether a view is showing. */
  isShown(id: string): boolean {
    return this.mounted.some((m) => m.definition.id === id && !m.pane.hidden);
  }

  update(display: Display): void {
    this.display = display;
    let layoutChanged = false;
    for (const m of this.mounted) {
      const shown = m.definition.when(display);
      if (m.pane.hidden === shown) {
        m.pane.hidden = !shown;
        layoutChanged = true;
      }
    }
    if (layoutChanged) this.arrangeMain();
    for (const m of this.mounted) if (!m.pane.hidden) this.draw(m, display);
  }

  /** One view failing to draw must not stop the others, nor the operation that changed them. */
  private draw(m: Mounted, display: Display): void {
    try {
      m.instance.update(display);
    } catch (error) {
      console.error(`the ${m.definition.title} could not be drawn:`, error);
    }
  }

  /** Landscape areas put the main views side by side; portrait ones stack them. */
  private arrangeMain(): void {
    const main = this.slots.main;
    main.classList.toggle('stacked', main.clientHeight > main.clientWidth);
    for (const m of this.mounted) {
      if (m.pane.hidden) continue;
      m.instance.resize?.();
      // A view that was hidden missed the updates: draw it now.
      if (this.display) this.draw(m, this.display);
    }
  }
}
