// The history list with Undo and Redo: every opening and every step, with its parameters and
// time; clicking an entry goes back (or forward) to it.
import { formatNumber } from '../shared/format';
import { element, make } from './dom';
import type { History } from './history';

export class HistoryPanel {
  private list = element('history');
  private undoButton = element<HTMLButtonElement>('undo');
  private redoButton = element<HTMLButtonElement>('redo');

  constructor(
    private history: History,
    actions: { undo: () => void; redo: () => void; go: (index: number) => void },
  ) {
    this.undoButton.addEventListener('click', actions.undo);
    this.redoButton.addEventListener('click', actions.redo);
    this.list.addEventListener('click', (event) => {
      const item = (event.target as HTMLElement).closest<HTMLElement>('li[data-index]');
      if (item) actions.go(Number(item.dataset.index));
    });
  }

  show(busy: boolean): void {
    const h = this.history;
    this.undoButton.disabled = busy || !h.canUndo;
    this.redoButton.disabled = busy || !h.canRedo;
    this.list.replaceChildren(
      ...h.all.map((entry, i) => {
        const title = make('span', { className: 'history-label', text: entry.label });
        const time = make('span', {
          className: 'history-time',
          text: `${formatNumber(Number(entry.seconds.toPrecision(2)))} s`,
        });
        const b = make('button', { attributes: { type: 'button' } }, [title, time]);
        if (entry.detail) b.append(make('small', { text: entry.detail }));
        const item = make('li', { className: entry.kind }, [b]);
        item.dataset.index = String(i);
        item.classList.toggle('current', i === h.position);
        item.classList.toggle('undone', i > h.position);
        return item;
      }),
    );
  }
}
