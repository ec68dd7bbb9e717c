// The operation panel, generated from the registry: a list of operations grouped by topic and a
// parameter form (sliders and number fields within range, checkboxes, choices) with defaults
// and help. Nothing about an operation is written here: it all comes from OperationInfo, and
// the form's text is checked by the core's parser (Engine.parseParams), not here.
import type { OperationInfo, ParamInfo, ParamValue } from '../engine/types';
import { formatNumber } from '../shared/format';

/**
 * A parameter's range as a user reads it, or null when it has none worth showing (the core
 * bounds free coordinates by huge numbers only to keep them finite).
 */
export function shownRange(p: ParamInfo): { min: number; max: number } | null {
  if (p.min === undefined || p.max === undefined) return null;
  return Math.max(Math.abs(p.min), Math.abs(p.max)) >= 1e12 ? null : { min: p.min, max: p.max };
}

export class OperationPanel {
  private operations: OperationInfo[] = [];
  /** Choices for parameters naming another model. */
  modelChoices: string[] = ['original', 'previous'];
  private readers = new Map<string, () => unknown>();
  private writers = new Map<string, (v: ParamValue) => void>();

  constructor(
    private select: HTMLSelectElement,
    private description: HTMLElement,
    private reference: HTMLElement,
    private form: HTMLElement,
  ) {
    this.select.addEventListener('change', () => this.buildForm());
  }

  setOperations(operations: OperationInfo[]): void {
    this.operations = operations;
    this.select.replaceChildren();
    const topics = new Map<string, HTMLOptGroupElement>();
    for (const op of operations) {
      let group = topics.get(op.topic);
      if (!group) {
        group = document.createElement('optgroup');
        group.label = op.topic;
        topics.set(op.topic, group);
        this.select.appendChild(group);
      }
      const option = new Option(op.name, op.name);
      option.title = op.description;
      group.appendChild(option);
    }
    this.buildForm();
  }

  get selected(): OperationInfo | undefined {
    return this.operations.find((o) => o.name === this.select.value);
  }

  /** Selects an operation and fills its form with the given parameters. */
  show(name: string, params: Record<string, ParamValue> = {}): void {
    this.select.value = name;
    this.buildForm();
    for (const [k, v] of Object.entries(params)) this.writers.get(k)?.(v);
  }

  /** Rebuilds the form (the model choices changed), keeping what the user entered. */
  refresh(): void {
    const kept = new Map<string, unknown>();
    for (const [name, read] of this.readers) kept.set(name, read());
    this.buildForm();
    for (const [name, value] of kept) this.writers.get(name)?.(value as ParamValue);
  }

  /** The form's values as text, for the core's parser. */
  text(): Record<string, string> {
    const given: Record<string, string> = {};
    for (const [name, read] of this.readers) given[name] = String(read());
    return given;
  }

  private buildForm(): void {
    const op = this.selected;
    this.readers.clear();
    this.writers.clear();
    this.form.replaceChildren();
    this.description.textContent = op
      ? `${op.description}.${op.input === 'points' ? ' Works on point clouds.' : op.input === 'mesh' ? ' Works on meshes.' : ''}`
      : '';
    this.reference.textContent = op ? `Method: ${op.reference}.` : '';
    if (!op) return;
    if (op.params.length === 0) {
      const none = document.createElement('p');
      none.className = 'note';
      none.textContent = 'No parameters.';
      this.form.appendChild(none);
    }
    for (const p of op.params) this.form.appendChild(this.field(p));
  }

  private field(p: ParamInfo): HTMLElement {
    const row = document.createElement('div');
    row.className = 'param';
    const label = document.createElement('label');
    label.textContent = p.name.replace(/_/g, ' ');
    label.title = p.help;
    const id = `param-${p.name}`;
    label.htmlFor = id;
    row.appendChild(label);
    const help = document.createElement('small');
    help.textContent = p.help + (p.unit ? ` (${p.unit})` : '');
    if (p.type === 'bool') {
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.id = id;
      box.dataset.testid = id;
      box.checked = p.default === true;
      row.insertBefore(box, label);
      row.classList.add('param-bool');
      this.readers.set(p.name, () => box.checked);
      this.writers.set(p.name, (v) => (box.checked = v === true));
    } else if (p.type === 'choice' || p.type === 'model') {
      const select = document.createElement('select');
      select.id = id;
      select.dataset.testid = id;
      for (const c of p.type === 'model' ? this.modelChoices : (p.choices ?? [])) select.add(new Option(c, c));
      select.value = p.type === 'model' ? this.modelChoices[0] : String(p.default);
      row.appendChild(select);
      this.readers.set(p.name, () => select.value);
      this.writers.set(p.name, (v) => (select.value = String(v)));
    } else if (p.type === 'int' || p.type === 'float') {
      const number = document.createElement('input');
      number.type = 'number';
      number.id = id;
      number.dataset.testid = id;
      number.value = String(p.default);
      number.step = p.type === 'int' ? '1' : 'any';
      if (p.min !== undefined) number.min = String(p.min);
      if (p.max !== undefined) number.max = String(p.max);
      const line = document.createElement('div');
      line.className = 'param-line';
      const range = shownRange(p);
      if (range) {
        // The slider spans the range; for wide ranges of positive values it is logarithmic so
        // small values stay reachable.
        const slider = document.createElement('input');
        slider.type = 'range';
        slider.dataset.testid = `${id}-slider`;
        slider.setAttribute('aria-label', `${p.name} slider`);
        slider.tabIndex = -1;
        const log = range.min > 0 && range.max / range.min > 1000;
        const toSlider = (v: number) => (log ? Math.log(v) : v);
        const fromSlider = (s: number) => (log ? Math.exp(s) : s);
        slider.min = String(toSlider(range.min));
        slider.max = String(toSlider(range.max));
        slider.step = p.type === 'int' && !log ? '1' : 'any';
        slider.value = String(toSlider(Number(p.default)));
        slider.addEventListener('input', () => {
          let v = fromSlider(Number(slider.value));
          v = p.type === 'int' ? Math.round(v) : Number(v.toPrecision(3));
          number.value = String(v);
        });
        number.addEventListener('input', () => {
          const v = Number(number.value);
          if (Number.isFinite(v)) slider.value = String(toSlider(Math.min(range.max, Math.max(range.min, v))));
        });
        line.appendChild(slider);
        this.writers.set(p.name, (v) => {
          number.value = String(v);
          slider.value = String(toSlider(Number(v)));
        });
      } else {
        this.writers.set(p.name, (v) => (number.value = String(v)));
      }
      line.appendChild(number);
      row.appendChild(line);
      if (range) help.textContent += ` · ${formatNumber(range.min)} to ${formatNumber(range.max)}`;
      this.readers.set(p.name, () => number.value);
    } else {
      const text = document.createElement('input');
      text.type = 'text';
      text.id = id;
      text.dataset.testid = id;
      text.value = String(p.default);
      text.placeholder = '';
      row.appendChild(text);
      this.readers.set(p.name, () => text.value);
      this.writers.set(p.name, (v) => (text.value = String(v)));
    }
    row.appendChild(help);
    return row;
  }
}
