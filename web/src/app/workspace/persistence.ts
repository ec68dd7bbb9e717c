// Keeps the workspace in the browser as it changes: saves are debounced and run one at a time,
// so the store always holds the last completed state (a reload during a running operation
// brings back the state before it). The files the user opened are kept by content id.
import type { WorkspaceStore } from './store';
import type { SavedFile, Workspace } from './workspace';

export class Persistence {
  private timer: ReturnType<typeof setTimeout> | null = null;
  private chain: Promise<void> = Promise.resolve();
  /** Files opened in this page, so an export needs no store (and works without one). */
  private files = new Map<string, SavedFile>();
  /** Saves completed, for tests that wait for one. */
  saves = 0;

  constructor(
    private store: WorkspaceStore | null,
    private workspace: () => Workspace | null,
  ) {}

  get available(): boolean {
    return this.store !== null;
  }

  load(): Promise<Workspace | null> {
    return this.store ? this.store.load() : Promise.resolve(null);
  }

  /** Saves soon (changes in quick succession make one save). */
  schedule(): void {
    if (!this.store) return;
    if (this.timer) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = null;
      void this.flush();
    }, 250);
  }

  /** Saves now, after any save in progress. */
  flush(): Promise<void> {
    const store = this.store;
    const workspace = this.workspace();
    if (!store || !workspace) return this.chain;
    this.chain = this.chain
      .then(() => store.save(workspace))
      .then(() => void this.saves++)
      .catch((error: unknown) => console.warn('Polylab could not save the workspace in this browser:', error));
    return this.chain;
  }

  /** Keeps a file: in this page at once, and in the store in turn with the saves (flush waits). */
  saveFile(file: SavedFile): Promise<void> {
    this.files.set(file.id, file);
    const store = this.store;
    if (!store) return Promise.resolve();
    this.chain = this.chain
      .then(() => store.saveFile(file))
      .catch((error: unknown) => console.warn('Polylab could not keep the file in this browser:', error));
    return this.chain;
  }

  async file(id: string): Promise<SavedFile | undefined> {
    return this.files.get(id) ?? (await this.store?.file(id).catch(() => undefined));
  }
}
