// A workspace: everything a reload must bring back exactly, as one plain value. The browser's
// store (store.ts) and the exported workspace file (file.ts) both hold this, so there is one
// schema for both.
import type { HistoryEntry } from '../history';
import type { ModelSource, ViewState } from '../state';

/** A scene model as saved: its arrays are rebuilt from the snapshot. */
export interface SavedSceneModel {
  key: string;
  source: ModelSource;
  snapshot: Uint8Array;
  snapshotId: string;
  visible: boolean;
  color: number;
  matrix: number[] | null;
}

/** A file the user opened, by content id (links name it by that id). */
export interface SavedFile {
  id: string;
  name: string;
  bytes: Uint8Array;
}

export interface Workspace {
  entries: HistoryEntry[];
  position: number;
  scene: SavedSceneModel[];
  view: ViewState;
}

/** The content ids of the files a workspace's history and scene come from. */
export function filesOf(workspace: Workspace): string[] {
  const ids = new Set<string>();
  for (const e of workspace.entries) if (e.state.model.kind === 'file') ids.add(e.state.model.id);
  for (const m of workspace.scene) if (m.source.kind === 'file') ids.add(m.source.id);
  return [...ids];
}
