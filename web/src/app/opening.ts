// Where models come from: the file input and drops on the view (models, and workspace files),
// the sample list, and addresses. Files are kept in the browser's store by content id, so links
// and the workspace can name them; a file a pending link waits for replays that link. A
// workspace file is checked whole before anything changes, and its history is appended after
// the current entry, so the work before it stays reachable by undo.
import { checkBoundary } from '../engine/boundary_check';
import { PolylabError } from '../engine/types';
import { parseSourceText } from '../shared/source';
import { element } from './dom';
import { newId, type History } from './history';
import type { Links } from './links';
import type { Notices } from './notices';
import { encodeState, type ModelSource } from './state';
import type { Outcome } from './task_runner';
import { contentId } from './workspace/content_id';
import { decodeWorkspaceFile, encodeWorkspaceFile, isWorkspaceFile } from './workspace/file';
import type { Persistence } from './workspace/persistence';
import { filesOf, type SavedFile, type Workspace } from './workspace/workspace';

export interface OpeningActions {
  /** Opens a model as a new history entry. */
  open: (source: ModelSource, bytes?: Uint8Array) => Promise<Outcome<void>>;
  /** Replaces the workspace (history, scene, view) and shows it. */
  restore: (workspace: Workspace) => Promise<boolean>;
  /** The workspace as it is now, or null before anything is open. */
  workspace: () => Workspace | null;
  /** Shows an exercise (a .md file). */
  openExercise: (name: string, text: string) => void;
}

export class Opening {
  /** Set once the page knows its operations (links decode through them). */
  links: Links | null = null;

  constructor(
    private persistence: Persistence,
    private history: History,
    private notices: Notices,
    private actions: OpeningActions,
  ) {
    const fileInput = element<HTMLInputElement>('file-input');
    fileInput.addEventListener('change', () => {
      const file = fileInput.files?.[0];
      fileInput.value = '';
      if (file) void this.openFile(file);
    });
    const samples = element<HTMLSelectElement>('sample-select');
    samples.addEventListener('change', () => {
      if (samples.value) void actions.open({ kind: 'sample', name: samples.value });
    });
    element<HTMLFormElement>('open-url-form').addEventListener('submit', (event) => {
      event.preventDefault();
      const input = element<HTMLInputElement>('open-url');
      const source = parseSourceText(input.value);
      if (source?.kind !== 'url')
        return notices.error(new PolylabError('an address must start with http:// or https://', 'input'));
      void actions.open(source).then((outcome) => {
        if (outcome.ok) input.value = '';
      });
    });
    const views = element('views');
    views.addEventListener('dragover', (event) => {
      event.preventDefault();
      views.classList.add('dragging');
    });
    views.addEventListener('dragleave', () => views.classList.remove('dragging'));
    views.addEventListener('drop', (event) => {
      event.preventDefault();
      views.classList.remove('dragging');
      const file = event.dataTransfer?.files[0];
      if (file) void this.openFile(file);
    });
  }

  /** Opens a file the user gave: a workspace file, the file a pending link waits for, or a model. */
  async openFile(file: File): Promise<boolean> {
    const bytes = new Uint8Array(await file.arrayBuffer());
    if (/\.(md|markdown)$/i.test(file.name)) {
      this.actions.openExercise(file.name, new TextDecoder().decode(bytes));
      return true;
    }
    if (isWorkspaceFile(bytes)) return this.importWorkspace(bytes);
    const { source } = await this.fileSource(file, bytes);
    if (source.kind !== 'file') return false;
    const waiting = this.links?.claim(source.name, source.id);
    if (waiting && this.links) return this.links.replay({ ...waiting, model: source }, bytes);
    return (await this.actions.open(source, bytes)).ok;
  }

  /** A file as a model source, its bytes kept in the browser's store by content id. */
  async fileSource(file: File, read?: Uint8Array): Promise<{ source: ModelSource; bytes: Uint8Array }> {
    const bytes = read ?? new Uint8Array(await file.arrayBuffer());
    const id = contentId(bytes);
    // Kept in this page at once; the browser's store writes it meanwhile (opening need not wait).
    void this.persistence.saveFile({ id, name: file.name, bytes });
    return { source: { kind: 'file', name: file.name, id, bytes: bytes.byteLength }, bytes };
  }

  /** The bytes of a file model, from this page or the browser's store. */
  async fileBytes(source: ModelSource & { kind: 'file' }): Promise<Uint8Array | undefined> {
    return (await this.persistence.file(source.id))?.bytes;
  }

  /** The workspace as one file, with the files it starts from. */
  async workspaceFile(): Promise<Uint8Array> {
    const workspace = this.actions.workspace();
    if (!workspace) throw new PolylabError('there is nothing to save yet', 'input');
    const files: SavedFile[] = [];
    for (const id of filesOf(workspace)) {
      const file = await this.persistence.file(id);
      if (file) files.push(file);
    }
    return encodeWorkspaceFile(workspace, files);
  }

  /**
   * Opens a workspace file: each state is checked as a link is (its steps by the core's parser)
   * and each model's statistics against the core's schema, before anything changes.
   */
  private async importWorkspace(bytes: Uint8Array): Promise<boolean> {
    let imported: Workspace;
    let files: SavedFile[];
    try {
      ({ workspace: imported, files } = decodeWorkspaceFile(bytes));
      for (const [i, entry] of imported.entries.entries()) {
        try {
          if (this.links) await this.links.decode(`#${encodeState(entry.state)}`);
          checkBoundary('MeshStats', entry.stats);
        } catch (error) {
          throw new PolylabError(
            `this workspace file cannot be opened: step ${i + 1}: ${(error as Error).message}`,
            'input',
          );
        }
      }
    } catch (error) {
      this.notices.error(new PolylabError((error as Error).message, 'input'));
      return false;
    }
    // Files whose bytes do not match their id are left out (links would name the wrong file).
    for (const file of files) if (contentId(file.bytes) === file.id) await this.persistence.saveFile(file);
    const h = this.history;
    const kept = h.all.slice(0, h.position + 1);
    return this.actions.restore({
      entries: [...kept, ...imported.entries.map((e) => ({ ...e, id: newId() }))],
      position: kept.length + imported.position,
      scene: imported.scene.map((m) => ({ ...m, snapshotId: newId() })),
      view: imported.view,
    });
  }
}
