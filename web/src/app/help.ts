// Help in the page: the operations reference, generated from the registry (what each operation
// does, what it works on, which fields it keeps, its parameters with ranges and units, and the
// method's reference), and the sheet of keyboard shortcuts.
import type { OperationInfo, ParamInfo } from '../engine/types';
import { formatNumber } from '../shared/format';
import { button, make } from './dom';
import type { Shortcut } from './keys';
import { shownRange } from './op_panel';

const INPUT: Record<OperationInfo['input'], string> = {
  mesh: 'Works on meshes.',
  points: 'Works on point clouds.',
  any: 'Works on meshes and point clouds.',
};

function effectText(op: OperationInfo): string {
  if (op.effect === 'measures') return 'Leaves the geometry as it is, and the fields with it.';
  if (op.effect === 'reshapes')
    return op.keeps.length > 0
      ? `Moves the vertices: fields that described the old shape are dropped; the field named by ${op.keeps.join(', ')} stays.`
      : 'Moves the vertices: fields that described the old shape are dropped.';
  return 'Makes new geometry: the fields it does not write itself are dropped.';
}

function rangeText(p: ParamInfo): string {
  const parts: string[] = [p.type];
  if (p.choices) parts.push(p.choices.join(' | '));
  const range = shownRange(p);
  if (range) parts.push(`${formatNumber(range.min)} to ${formatNumber(range.max)}`);
  if (p.unit) parts.push(p.unit);
  return parts.join(', ');
}

function dialog(id: string, title: string): { root: HTMLDialogElement; body: HTMLElement } {
  const root = make('dialog', { className: 'help', testid: id, attributes: { 'aria-label': title } });
  const close = button('×', () => root.close(), { className: 'close', attributes: { 'aria-label': 'Close' } });
  const body = make('div', { className: 'help-body' });
  root.append(make('header', {}, [make('h2', { text: title }), close]), body);
  // A click on the backdrop closes it, as in most web tools.
  root.addEventListener('click', (e) => {
    if (e.target === root) root.close();
  });
  document.body.appendChild(root);
  return { root, body };
}

export class Help {
  private reference = dialog('ops-reference', 'Operations');
  private sheet = dialog('shortcuts', 'Keyboard shortcuts');
  private search = make('input', {
    testid: 'ops-search',
    attributes: {
      type: 'text',
      role: 'searchbox',
      placeholder: 'Find an operation, a parameter or a method',
      'aria-label': 'Find',
    },
  });

  constructor(operations: OperationInfo[], table: Shortcut[]) {
    const topics = new Map<string, OperationInfo[]>();
    for (const op of operations) topics.set(op.topic, [...(topics.get(op.topic) ?? []), op]);
    const sections = [...topics].map(([topic, ops]) =>
      make('section', {}, [make('h3', { text: topic }), ...ops.map((op) => this.operation(op))]),
    );
    this.reference.body.append(this.search, ...sections);
    this.search.addEventListener('input', () => this.filter());

    const rows = table.map((s) =>
      make('tr', {}, [make('td', {}, [make('kbd', { text: s.keys })]), make('td', { text: s.description })]),
    );
    this.sheet.body.append(make('table', { className: 'shortcuts' }, [make('tbody', {}, rows)]));
  }

  /** Opens the reference, scrolled to `name` if given. */
  showOperations(name?: string): void {
    this.sheet.root.close();
    if (!this.reference.root.open) this.reference.root.showModal();
    this.search.value = '';
    this.filter();
    const target = name ? this.reference.body.querySelector<HTMLElement>(`[data-op="${CSS.escape(name)}"]`) : null;
    if (target) {
      target.scrollIntoView({ block: 'start' });
      target.classList.add('highlight');
      setTimeout(() => target.classList.remove('highlight'), 1500);
    } else {
      this.search.focus();
    }
  }

  showShortcuts(): void {
    this.reference.root.close();
    if (this.sheet.root.open) this.sheet.root.close();
    else this.sheet.root.showModal();
  }

  private operation(op: OperationInfo): HTMLElement {
    const params =
      op.params.length === 0
        ? [make('p', { className: 'note', text: 'No parameters.' })]
        : [
            make('table', { className: 'params-table' }, [
              make('thead', {}, [
                make(
                  'tr',
                  {},
                  ['parameter', 'default', 'kind and range', 'what it does'].map((t) => make('th', { text: t })),
                ),
              ]),
              make(
                'tbody',
                {},
                op.params.map((p) =>
                  make('tr', {}, [
                    make('td', {}, [make('code', { text: p.name })]),
                    make('td', {
                      text:
                        p.type === 'model'
                          ? '–'
                          : typeof p.default === 'number'
                            ? formatNumber(p.default)
                            : String(p.default),
                    }),
                    make('td', { text: rangeText(p) }),
                    make('td', { text: p.help }),
                  ]),
                ),
              ),
            ]),
          ];
    const article = make('article', { className: 'op-entry' }, [
      make('h4', {}, [make('code', { text: op.name })]),
      make('p', { text: `${op.description}. ${INPUT[op.input]}` }),
      make('p', { className: 'note', text: effectText(op) }),
      ...params,
      make('p', { className: 'reference', text: `Method: ${op.reference}.` }),
    ]);
    article.dataset.op = op.name;
    article.dataset.text = [op.name, op.description, op.reference, ...op.params.map((p) => `${p.name} ${p.help}`)]
      .join(' ')
      .toLowerCase();
    return article;
  }

  private filter(): void {
    const words = this.search.value.toLowerCase().split(/\s+/).filter(Boolean);
    for (const article of this.reference.body.querySelectorAll<HTMLElement>('article')) {
      article.hidden = !words.every((w) => article.dataset.text!.includes(w));
    }
    for (const section of this.reference.body.querySelectorAll<HTMLElement>('section'))
      section.hidden = [...section.querySelectorAll('article')].every((a) => a.hidden);
  }
}
