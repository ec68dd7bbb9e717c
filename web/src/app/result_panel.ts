// The last operation's result: its figures (counts, errors, per-field summaries), the fields it
// dropped, the plots registered for results (view slot 'result'), and for alignments the
// choice to keep the result or to discard it (an undo).
import type { JsonValue, Overlay, RunInfo } from '../engine/types';
import { formatNumber } from '../shared/format';
import { deepestLevel, isEmptyOverlay } from '../view/overlay_lines';
import { element, make } from './dom';

function figureText(key: string, value: JsonValue): string {
  // A series per iteration reads as where it starts and ends; the plot shows all of it.
  if (key.endsWith('_per_iteration') && Array.isArray(value) && value.length > 1) {
    const first = value[0],
      last = value[value.length - 1];
    if (typeof first === 'number' && typeof last === 'number')
      return `${formatNumber(first)} → ${formatNumber(last)} (${value.length} values)`;
  }
  if (typeof value === 'number') return formatNumber(value);
  if (Array.isArray(value))
    return value.map((v) => (typeof v === 'number' ? formatNumber(v) : JSON.stringify(v))).join(', ');
  if (value && typeof value === 'object') {
    const o = value as Record<string, JsonValue>;
    if (typeof o.min === 'number' && typeof o.max === 'number')
      return `${formatNumber(o.min)} … ${formatNumber(o.max)} (median ${formatNumber(Number(o.median))})`;
    return JSON.stringify(o);
  }
  return String(value);
}

export class ResultPanel {
  /** What the result's plots show. */
  result: { operation: string; info: RunInfo } | null = null;
  private section = element('result-section');
  private choice = element('result-choice');

  constructor(discard: () => void, changed: () => void) {
    this.depth.addEventListener('input', () => {
      if (!this.overlay) return;
      this.overlay = { data: this.overlay.data, depth: Number(this.depth.value) };
      element('overlay-depth-value').textContent = this.depth.value;
      changed();
    });
    element('result-apply').addEventListener('click', () => (this.choice.hidden = true));
    element('result-discard').addEventListener('click', () => {
      this.choice.hidden = true;
      discard();
    });
  }

  /** Where the registered result plots go. */
  get slot(): HTMLElement {
    return element('result-views');
  }

  hide(): void {
    this.section.hidden = true;
    this.result = null;
    this.overlay = null;
  }

  /** What the last result drew over the model, at the depth of its tree the slider shows. */
  overlay: { data: Overlay; depth: number } | null = null;
  private depth = element<HTMLInputElement>('overlay-depth');

  show(operation: string, info: RunInfo & { overlay?: Overlay }, options: { offerDiscard: boolean }): void {
    this.result = { operation, info };
    // A tree's boxes or planes: the slider walks its levels, starting a few down.
    const overlay = info.overlay && !isEmptyOverlay(info.overlay) ? info.overlay : null;
    const deepest = overlay ? deepestLevel(overlay) : 0;
    const start = Math.min(deepest, 3);
    this.overlay = overlay ? { data: overlay, depth: start } : null;
    element('overlay-depth-label').hidden = deepest === 0;
    this.depth.max = String(deepest);
    this.depth.value = String(start);
    element('overlay-depth-value').textContent = String(start);
    this.section.hidden = false;
    element('result-title').textContent = `${operation} · ${formatNumber(Number(info.seconds.toPrecision(3)))} s`;
    const rows: HTMLElement[] = [];
    const add = (key: string, text: string) => {
      const dt = make('dt', { text: key.replace(/_/g, ' ') });
      const dd = make('dd', { text });
      dd.dataset.figure = key;
      // Sentences (advice, warnings) read across the panel, under their name.
      const wide = text.length > 24 && !/^[\d.,\s…()e+-]+$/.test(text);
      dt.classList.toggle('wide', wide);
      dd.classList.toggle('wide', wide);
      rows.push(dt, dd);
    };
    for (const [key, value] of Object.entries(info.figures)) add(key, figureText(key, value));
    if (info.dropped_fields.length > 0)
      add('fields_dropped', `${info.dropped_fields.join(', ')} (they described the geometry before)`);
    element('figures').replaceChildren(...rows);
    this.choice.hidden = !options.offerDiscard;
  }
}
