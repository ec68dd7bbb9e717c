// The message over the view: errors a user can act on, and plain information (a cancel, what a
// link needs). Whatever failed returns its error as a value; this only shows it.
import { PolylabError } from '../engine/types';
import { element } from './dom';

export class Notices {
  private root = element('error');
  private text = element('error-text');

  constructor() {
    element('error-close').addEventListener('click', () => this.clear());
  }

  /** Shows a failure; a cancel reads as information, not as an error. */
  error(error: unknown): void {
    const e = PolylabError.from(error);
    this.show(e.code === 'cancelled' ? 'Cancelled; the model is unchanged.' : e.message, e.code === 'cancelled');
  }

  /** The message shown, or '' if none. */
  message = '';

  info(message: string): void {
    this.show(message, true);
  }

  clear(): void {
    this.message = '';
    this.root.hidden = true;
    this.text.textContent = '';
  }

  private show(message: string, informational: boolean): void {
    this.message = message;
    this.text.textContent = message;
    this.root.classList.toggle('info', informational);
    this.root.hidden = false;
  }
}
