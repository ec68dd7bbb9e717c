// Getting results out: the model in a file format, the view as a PNG, and the whole workspace
// as one file (workspace/file.ts) that anyone can drop on the page.
import type { Engine } from '../engine/engine';
import { PolylabError, type FileFormat } from '../engine/types';
import { element } from './dom';
import type { Session } from './session';
import type { Outcome, TaskRunner } from './task_runner';

/** Saves what an address holds (a blob's, a data URL) under a name, as a download. */
function save(href: string, name: string): void {
  const link = document.createElement('a');
  link.href = href;
  link.download = name;
  document.body.appendChild(link);
  link.click();
  link.remove();
}

function download(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  save(url, name);
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

export class ExportPanel {
  constructor(
    private engine: Engine,
    private session: Session,
    private tasks: TaskRunner,
    private actions: { screenshot: () => string; workspaceFile: () => Promise<Uint8Array> },
  ) {
    const format = element<HTMLSelectElement>('export-format');
    element('export').addEventListener('click', () => void this.exportModel(format.value as FileFormat));
    element('screenshot').addEventListener('click', () => this.screenshot());
    element('export-workspace').addEventListener('click', () => void this.exportWorkspace());
  }

  exportModel(format: FileFormat): Promise<Outcome<void>> {
    return this.tasks.run(`Writing ${format.toUpperCase()}…`, false, async () => {
      const current = this.session.current;
      if (!current) throw new PolylabError('there is no model to export', 'input');
      const bytes = await this.engine.exportModel(current.model, format, true);
      download(new Blob([bytes as BlobPart], { type: 'application/octet-stream' }), `${this.baseName()}.${format}`);
    });
  }

  exportWorkspace(): Promise<Outcome<void>> {
    return this.tasks.run('Writing the workspace…', false, async () => {
      const bytes = await this.actions.workspaceFile();
      download(new Blob([bytes as BlobPart], { type: 'application/octet-stream' }), `${this.baseName()}.polylab`);
    });
  }

  screenshot(): void {
    save(this.actions.screenshot(), `${this.baseName()}.png`);
  }

  private baseName(): string {
    return (this.session.current?.name ?? 'model').replace(/\.[^.]*$/, '') || 'model';
  }
}
