// The workspace kept in the browser (IndexedDB, here fake-indexeddb) and exported as a file:
// what is saved comes back exactly, snapshots no longer used are deleted, a damaged or cut-off
// file is refused with a message that says so, and content ids depend on the bytes only.
import 'fake-indexeddb/auto';
import { beforeAll, describe, expect, it } from 'vitest';
import type { HistoryEntry } from '../../web/src/app/history';
import { DEFAULT_VIEW } from '../../web/src/app/state';
import { contentId } from '../../web/src/app/workspace/content_id';
import { decodeWorkspaceFile, encodeWorkspaceFile, isWorkspaceFile } from '../../web/src/app/workspace/file';
import { WorkspaceStore } from '../../web/src/app/workspace/store';
import type { Workspace } from '../../web/src/app/workspace/workspace';
import type { MeshStats } from '../../web/src/engine/types';

// The store keeps this tab's workspace id in sessionStorage.
beforeAll(() => {
  const items = new Map<string, string>();
  (globalThis as { sessionStorage?: unknown }).sessionStorage = {
    getItem: (k: string) => items.get(k) ?? null,
    setItem: (k: string, v: string) => void items.set(k, v),
  };
});

function entry(id: string, kind: HistoryEntry['kind'], bytes: number[]): HistoryEntry {
  return {
    id,
    kind,
    label: kind === 'open' ? 'open bunny' : 'smooth.taubin',
    detail: '',
    seconds: 0.5,
    stats: { vertices: bytes.length } as MeshStats,
    state: { model: { kind: 'sample', name: 'bunny' }, steps: [], view: DEFAULT_VIEW },
    snapshot: new Uint8Array(bytes),
  };
}

const workspace = (): Workspace => ({
  entries: [entry('a1', 'open', [1, 2, 3]), entry('b2', 'step', [4, 5])],
  position: 1,
  scene: [
    {
      key: 'scene:torus',
      source: { kind: 'sample', name: 'torus' },
      snapshot: new Uint8Array([9, 9]),
      snapshotId: 's1',
      visible: false,
      color: 0xff0000,
      matrix: null,
    },
  ],
  view: { ...DEFAULT_VIEW, wireframe: true, camera: [1, 2, 3, 0, 0, 0, 40] },
});

describe('the browser store', () => {
  it('brings a saved workspace back exactly, and deletes snapshots it no longer uses', async () => {
    const store = (await WorkspaceStore.open())!;
    expect(store).not.toBeNull();
    await store.save(workspace());
    const loaded = await store.load();
    expect(loaded).toEqual(workspace());
    // A new history without b2: its snapshot goes.
    const next = workspace();
    next.entries = [next.entries[0], entry('c3', 'step', [7])];
    await store.save(next);
    expect(await store.load()).toEqual(next);
    const keys = await new Promise<IDBValidKey[]>((resolve) => {
      const open = indexedDB.open('polylab', 1);
      open.onsuccess = () => {
        const r = open.result.transaction('snapshots').objectStore('snapshots').getAllKeys();
        r.onsuccess = () => resolve(r.result);
      };
    });
    expect(keys.sort()).toEqual(['a1', 'c3', 's1']);
  });

  it('keeps files by content id', async () => {
    const store = (await WorkspaceStore.open())!;
    const bytes = new TextEncoder().encode('OFF\n0 0 0\n');
    await store.saveFile({ id: contentId(bytes), name: 'empty.off', bytes });
    expect(await store.file(contentId(bytes))).toEqual({ id: contentId(bytes), name: 'empty.off', bytes });
    expect(await store.file('0000000000000000')).toBeUndefined();
  });
});

describe('the workspace file', () => {
  it('round-trips the history, the scene, the view and the files', () => {
    const files = [{ id: 'f00d', name: 'scan.ply', bytes: new Uint8Array([1, 2, 3, 4, 5]) }];
    const bytes = encodeWorkspaceFile(workspace(), files);
    expect(isWorkspaceFile(bytes)).toBe(true);
    expect(decodeWorkspaceFile(bytes)).toEqual({ workspace: workspace(), files });
  });

  it('refuses a cut-off or damaged file with a message that says what is wrong', () => {
    const bytes = encodeWorkspaceFile(workspace(), []);
    expect(() => decodeWorkspaceFile(bytes.subarray(0, bytes.length - 1))).toThrow(
      /outside the file \(is it cut off\?\)/,
    );
    expect(() => decodeWorkspaceFile(bytes.subarray(0, 40))).toThrow(/cut off inside its header/);
    // Changes the header in place (same length, so every offset stays right).
    const damaged = (from: string, to: string) => {
      const out = bytes.slice();
      const at = Buffer.from(out).indexOf(from);
      expect(at).toBeGreaterThan(0);
      out.set(new TextEncoder().encode(to), at);
      return out;
    };
    expect(() => decodeWorkspaceFile(damaged('"position":1', '"position":7'))).toThrow(
      /current step is not in its history/,
    );
    expect(() => decodeWorkspaceFile(damaged('"kind":"open"', '"kind":"oops"'))).toThrow(
      /step 1 of its history is damaged/,
    );
    expect(() => decodeWorkspaceFile(damaged('"version":1', '"version":9'))).toThrow(/version 9/);
    expect(isWorkspaceFile(new TextEncoder().encode('ply\nformat ascii 1.0\n'))).toBe(false);
  });
});

describe('content ids', () => {
  it('depend on every byte and on the length, and nothing else', () => {
    const a = new Uint8Array(1001).map((_, i) => (i * 7) & 255);
    const b = a.slice();
    b[1000] ^= 1;
    expect(contentId(a)).toMatch(/^[0-9a-f]{16}$/);
    expect(contentId(a)).toBe(contentId(a.slice()));
    expect(contentId(b)).not.toBe(contentId(a));
    expect(contentId(a.subarray(0, 1000))).not.toBe(contentId(a));
    expect(contentId(new Uint8Array(8))).not.toBe(contentId(new Uint8Array(9)));
  });
});
