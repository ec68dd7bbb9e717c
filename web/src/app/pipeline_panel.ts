// Copying the pipeline (History's Copy as command, Copy as script): the text of
// pipeline_text.ts in a popover over the view, selected and on the clipboard.
import type { OperationInfo } from '../engine/types';
import { element } from './dom';
import { cliCommand, jsScript } from './pipeline_text';
import type { LabState } from './state';

export class PipelinePanel {
  private popover = element('pipeline-popover');
  private text = element<HTMLTextAreaElement>('pipeline-text');

  constructor(state: () => LabState | null, operations: () => OperationInfo[]) {
    element('copy-cli').addEventListener('click', () => {
      const s = state();
      if (s) void this.show(cliCommand(s, operations()), 'a command line for the polylab CLI');
    });
    element('copy-script').addEventListener('click', () => {
      const s = state();
      if (s) void this.show(jsScript(s, operations()), 'a script for the JS API (the console’s polylab)');
    });
    element('pipeline-close').addEventListener('click', () => (this.popover.hidden = true));
  }

  private async show(text: string, what: string): Promise<void> {
    this.text.value = text;
    let copied = false;
    try {
      await navigator.clipboard.writeText(text);
      copied = true;
    } catch {
      // No clipboard permission: the text stays selectable.
    }
    element('pipeline-message').textContent = `${copied ? 'Copied: ' : 'Copy this: '}${what}.`;
    this.popover.hidden = false;
    this.text.focus();
    this.text.select();
  }
}
