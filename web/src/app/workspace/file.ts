// The workspace as one file anyone can drop on the page: "POLYLABW", a little-endian uint32
// header length, the header (UTF-8 JSON: the history without its snapshots, the scene, the view,
// the files' names and ids, and where each binary part lies), then the binary parts (snapshots
// and the files' bytes) one after another. A file from anywhere is untrusted: decoding checks
// its structure, and the caller checks the states and statistics against the core.
import type { HistoryEntry } from '../history';
import type { SavedFile, Workspace } from './workspace';

const MAGIC = 'POLYLABW';
const VERSION = 1;

interface Part {
  offset: number;
  length: number;
}

interface Header {
  format: 'polylab-workspace';
  version: number;
  position: number;
  view: Workspace['view'];
  entries: (Omit<HistoryEntry, 'snapshot'> & { snapshot: Part })[];
  scene: (Omit<Workspace['scene'][number], 'snapshot'> & { snapshot: Part })[];
  files: { id: string; name: string; bytes: Part }[];
}

export class WorkspaceFileError extends Error {
  constructor(message: string) {
    super(`this workspace file cannot be opened: ${message}`);
    this.name = 'WorkspaceFileError';
  }
}

/** True if the bytes start like a workspace file. */
export function isWorkspaceFile(bytes: Uint8Array): boolean {
  return bytes.length >= 12 && new TextDecoder().decode(bytes.subarray(0, 8)) === MAGIC;
}

export function encodeWorkspaceFile(workspace: Workspace, files: SavedFile[]): Uint8Array {
  const parts: Uint8Array[] = [];
  let offset = 0;
  const part = (bytes: Uint8Array): Part => {
    parts.push(bytes);
    offset += bytes.byteLength;
    return { offset: offset - bytes.byteLength, length: bytes.byteLength };
  };
  const header: Header = {
    format: 'polylab-workspace',
    version: VERSION,
    position: workspace.position,
    view: workspace.view,
    entries: workspace.entries.map((e) => ({ ...e, snapshot: part(e.snapshot) })),
    scene: workspace.scene.map((m) => ({ ...m, snapshot: part(m.snapshot) })),
    files: files.map((f) => ({ id: f.id, name: f.name, bytes: part(f.bytes) })),
  };
  const json = new TextEncoder().encode(JSON.stringify(header));
  const out = new Uint8Array(12 + json.byteLength + offset);
  out.set(new TextEncoder().encode(MAGIC), 0);
  new DataView(out.buffer).setUint32(8, json.byteLength, true);
  out.set(json, 12);
  let at = 12 + json.byteLength;
  for (const p of parts) {
    out.set(p, at);
    at += p.byteLength;
  }
  return out;
}

export function decodeWorkspaceFile(bytes: Uint8Array): { workspace: Workspace; files: SavedFile[] } {
  if (!isWorkspaceFile(bytes)) throw new WorkspaceFileError('it does not start with POLYLABW');
  const length = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(8, true);
  if (12 + length > bytes.length) throw new WorkspaceFileError('it is cut off inside its header');
  let header: Header;
  try {
    header = JSON.parse(new TextDecoder().decode(bytes.subarray(12, 12 + length))) as Header;
  } catch {
    throw new WorkspaceFileError('its header is not valid JSON');
  }
  if (header?.format !== 'polylab-workspace') throw new WorkspaceFileError('its header is not a workspace');
  if (header.version !== VERSION)
    throw new WorkspaceFileError(`it is version ${header.version}; this page reads ${VERSION}`);
  const body = 12 + length;
  const slice = (p: Part, what: string): Uint8Array => {
    if (
      !p ||
      !Number.isInteger(p.offset) ||
      !Number.isInteger(p.length) ||
      p.offset < 0 ||
      p.length < 0 ||
      body + p.offset + p.length > bytes.length
    )
      throw new WorkspaceFileError(`${what} lies outside the file (is it cut off?)`);
    return bytes.slice(body + p.offset, body + p.offset + p.length);
  };
  if (!Array.isArray(header.entries) || header.entries.length === 0) throw new WorkspaceFileError('it has no history');
  if (!Array.isArray(header.scene) || !Array.isArray(header.files))
    throw new WorkspaceFileError('its scene or files are missing');
  const position = header.position;
  if (!Number.isInteger(position) || position < 0 || position >= header.entries.length)
    throw new WorkspaceFileError('its current step is not in its history');
  const entries = header.entries.map((e, i) => {
    if (
      typeof e?.label !== 'string' ||
      typeof e.detail !== 'string' ||
      typeof e.seconds !== 'number' ||
      (e.kind !== 'open' && e.kind !== 'step')
    )
      throw new WorkspaceFileError(`step ${i + 1} of its history is damaged`);
    return { ...e, snapshot: slice(e.snapshot, `step ${i + 1}'s model`) };
  });
  if (entries[0].kind !== 'open') throw new WorkspaceFileError('its history does not start by opening a model');
  const scene = header.scene.map((m, i) => ({ ...m, snapshot: slice(m.snapshot, `scene model ${i + 1}`) }));
  const files = header.files.map((f, i) => {
    if (typeof f?.id !== 'string' || typeof f.name !== 'string')
      throw new WorkspaceFileError(`file ${i + 1} is damaged`);
    return { id: f.id, name: f.name, bytes: slice(f.bytes, `the file ${f.name}`) };
  });
  return { workspace: { entries, position, scene, view: header.view }, files };
}
