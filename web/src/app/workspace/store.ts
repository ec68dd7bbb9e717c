// The workspace kept in the browser (IndexedDB), so a reload restores it exactly: the history
// with its snapshots, the scene, the view, and the bytes of the files the user opened (links
// from file-based work find them there). Each tab has its own workspace (its id lives in the
// tab's sessionStorage, which survives reloads); files are shared by content id.
import type { HistoryEntry } from '../history';
import type { SavedFile, SavedSceneModel, Workspace } from './workspace';

const DB_NAME = 'polylab';
const MAX_WORKSPACES = 8;
/** Files kept in all, least recently used first out. */
const MAX_FILE_BYTES = 1.5e9;

type StoredEntry = Omit<HistoryEntry, 'snapshot'> & { snapshot: string };
type StoredScene = Omit<SavedSceneModel, 'snapshot'>;
interface StoredWorkspace {
  id: string;
  savedAt: number;
  position: number;
  entries: StoredEntry[];
  scene: StoredScene[];
  view: Workspace['view'];
}
interface StoredFile extends SavedFile {
  usedAt: number;
}

function request<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error ?? new Error('IndexedDB request failed'));
  });
}

function done(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    tx.onerror = () => reject(tx.error ?? new Error('IndexedDB transaction failed'));
    tx.onabort = () => reject(tx.error ?? new Error('IndexedDB transaction aborted'));
  });
}

export class WorkspaceStore {
  /** Snapshot ids already written by this tab's workspace. */
  private written = new Set<string>();

  private constructor(
    private db: IDBDatabase,
    readonly workspaceId: string,
  ) {}

  /** Opens the store for this tab, or null where IndexedDB is not available (private modes). */
  static async open(): Promise<WorkspaceStore | null> {
    if (typeof indexedDB === 'undefined') return null;
    try {
      const opening = indexedDB.open(DB_NAME, 1);
      opening.onupgradeneeded = () => {
        const db = opening.result;
        db.createObjectStore('workspaces', { keyPath: 'id' });
        db.createObjectStore('snapshots');
        db.createObjectStore('files', { keyPath: 'id' });
      };
      const db = await request(opening);
      let id = sessionStorage.getItem('polylab-workspace');
      if (!id) {
        id = crypto.getRandomValues(new Uint32Array(2)).reduce((s, w) => s + w.toString(16).padStart(8, '0'), '');
        sessionStorage.setItem('polylab-workspace', id);
      }
      return new WorkspaceStore(db, id);
    } catch {
      return null;
    }
  }

  /** This tab's workspace as last saved, or null. */
  async load(): Promise<Workspace | null> {
    const tx = this.db.transaction(['workspaces', 'snapshots'], 'readonly');
    const stored = (await request(tx.objectStore('workspaces').get(this.workspaceId))) as StoredWorkspace | undefined;
    if (!stored) return null;
    const snapshots = tx.objectStore('snapshots');
    const read = async (id: string) => {
      const bytes = (await request(snapshots.get(id))) as Uint8Array | undefined;
      if (!bytes) throw new Error(`snapshot ${id} is missing`);
      this.written.add(id);
      return bytes;
    };
    try {
      const entries = await Promise.all(stored.entries.map(async (e) => ({ ...e, snapshot: await read(e.snapshot) })));
      const scene = await Promise.all(stored.scene.map(async (m) => ({ ...m, snapshot: await read(m.snapshotId) })));
      return { entries, position: stored.position, scene, view: stored.view };
    } catch {
      return null; // a damaged record: start afresh rather than show half of it
    }
  }

  /** Saves the workspace: new snapshots only, then the record; snapshots it no longer uses go. */
  async save(workspace: Workspace): Promise<void> {
    const tx = this.db.transaction(['workspaces', 'snapshots'], 'readwrite');
    const snapshots = tx.objectStore('snapshots');
    const used = new Set<string>();
    const put = (id: string, bytes: Uint8Array) => {
      used.add(id);
      if (!this.written.has(id)) snapshots.put(bytes, id);
    };
    const entries: StoredEntry[] = workspace.entries.map((e) => {
      put(e.id, e.snapshot);
      return { ...e, snapshot: e.id };
    });
    const scene: StoredScene[] = workspace.scene.map(({ snapshot, ...m }) => {
      put(m.snapshotId, snapshot);
      return m;
    });
    for (const id of this.written) if (!used.has(id)) snapshots.delete(id);
    const record: StoredWorkspace = {
      id: this.workspaceId,
      savedAt: Date.now(),
      position: workspace.position,
      entries,
      scene,
      view: workspace.view,
    };
    tx.objectStore('workspaces').put(record);
    await done(tx);
    this.written = used;
    await this.dropOldWorkspaces();
  }

  async saveFile(file: SavedFile): Promise<void> {
    const tx = this.db.transaction('files', 'readwrite');
    tx.objectStore('files').put({ ...file, usedAt: Date.now() } satisfies StoredFile);
    await done(tx);
    await this.dropOldFiles();
  }

  async file(id: string): Promise<SavedFile | undefined> {
    const tx = this.db.transaction('files', 'readwrite');
    const files = tx.objectStore('files');
    const file = (await request(files.get(id))) as StoredFile | undefined;
    if (file) files.put({ ...file, usedAt: Date.now() });
    await done(tx);
    return file ? { id: file.id, name: file.name, bytes: file.bytes } : undefined;
  }

  /** Keeps the most recently saved workspaces of all tabs (with their snapshots). */
  private async dropOldWorkspaces(): Promise<void> {
    const tx = this.db.transaction(['workspaces', 'snapshots'], 'readwrite');
    const all = (await request(tx.objectStore('workspaces').getAll())) as StoredWorkspace[];
    all.sort((a, b) => b.savedAt - a.savedAt);
    for (const old of all.slice(MAX_WORKSPACES)) {
      if (old.id === this.workspaceId) continue;
      for (const e of old.entries) tx.objectStore('snapshots').delete(e.snapshot);
      for (const m of old.scene) tx.objectStore('snapshots').delete(m.snapshotId);
      tx.objectStore('workspaces').delete(old.id);
    }
    await done(tx);
  }

  private async dropOldFiles(): Promise<void> {
    const tx = this.db.transaction('files', 'readwrite');
    const all = (await request(tx.objectStore('files').getAll())) as StoredFile[];
    all.sort((a, b) => b.usedAt - a.usedAt);
    let total = 0;
    for (const f of all) {
      total += f.bytes.byteLength;
      if (total > MAX_FILE_BYTES && f !== all[0]) tx.objectStore('files').delete(f.id);
    }
    await done(tx);
  }
}
