// The page state that matters (the model's source, the pipeline of operations, the view, the
// scene) as one serializable object, and its encoding in the URL hash.
//
// A hash looks like
//   #model=sample:bunny&step=smooth.taubin;iterations=10;lambda=0.5&step=mesh.normalize
//    &view=shading:flat;wireframe:1;field:filled
// and the model may also be a plain address (model=https://host/scan.ply), the older
// model=url:https://…, or a file (model=file:scan.ply;id=…;bytes=…), which opens from this
// browser's store of opened files. Links come from anywhere, so decoding treats them as
// untrusted: the structure, samples and view are checked here, and every step's parameters by
// the core's own parser (the `parse` argument), and failures name what is wrong.
import type { ParamValue, ParamValues, SampleInfo } from '../engine/types';
import { curveSpecText, parseCurveSpec } from '../shared/curve_spec';
import { MAX_LINKED_SITES, parsePlanarSpec, planarSpecText } from '../shared/planar_spec';
import { parseSourceText, urlFileName } from '../shared/source';
import { COLORMAPS, type Colormap } from '../view/colormap';

export type ModelSource =
  | { kind: 'sample'; name: string }
  | { kind: 'url'; url: string }
  /** A file the user opened: `id` is a hash of its bytes (workspace/content_id.ts). */
  | { kind: 'file'; name: string; id: string; bytes: number };

export interface Step {
  op: string;
  params: ParamValues;
}

export interface ViewState {
  shading: 'smooth' | 'flat';
  wireframe: boolean;
  pointSize: number;
  /** The scalar field shown as colours, or '' for none. */
  field: string;
  colormap: Colormap;
  /** Percent clipped at each end of the field's range (0..25). */
  clamp: number;
  /** Draw the principal directions, if the model has them. */
  directions: boolean;
  /** Draw the normals as short segments. */
  normals: boolean;
  /** A checkerboard texture through the model's UVs. */
  checker: boolean;
  /** The UV layout beside the 3D view. */
  uv: boolean;
  /** The 2D curve editor beside the 3D view. */
  curves: boolean;
  /** The curve editor's polygon (shared/curve_spec.ts), or '' for the one it starts with. */
  curve: string;
  /** The 2D Delaunay view beside the 3D view. */
  delaunay: boolean;
  /** Its point set (shared/planar_spec.ts), or '' for the one it starts with. */
  sites: string;
  /** Camera position and target (7 numbers with the vertical field of view), or empty. */
  camera: number[];
}

/** A model shown beside the edited one (a target to align to, a scan to merge). */
export interface SceneEntry {
  model: ModelSource;
  visible: boolean;
  /** Its pose: a 4x4 row-major matrix applied after loading (absent: as loaded). */
  matrix?: number[];
}

export interface LabState {
  model: ModelSource;
  steps: Step[];
  view: ViewState;
  /** The other models of the scene, in the order they were added (not part of the history). */
  scene?: SceneEntry[];
}

export const DEFAULT_VIEW: ViewState = {
  shading: 'smooth',
  wireframe: false,
  pointSize: 2,
  field: '',
  colormap: 'viridis',
  clamp: 2,
  directions: false,
  normals: false,
  checker: false,
  uv: false,
  curves: false,
  curve: '',
  delaunay: false,
  sites: '',
  camera: [],
};

const MAX_STEPS = 64;
const MAX_SCENE = 8;
const MAX_HASH = 16384;

export class LinkError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'LinkError';
  }
}

/** The core's check of an operation's parameters given as text (Engine.parseParams). */
export type ParamParser = (operation: string, given: Record<string, string>) => Promise<ParamValues>;

/** URI-encodes text but keeps what reads well in an address bar (: / @ ,). */
function encodeText(s: string): string {
  return encodeURIComponent(s).replace(/%3A/gi, ':').replace(/%2F/gi, '/').replace(/%40/g, '@').replace(/%2C/gi, ',');
}

function encodeValue(v: ParamValue): string {
  return encodeText(typeof v === 'boolean' ? (v ? 'true' : 'false') : String(v));
}

function encodeSource(m: ModelSource): string {
  if (m.kind === 'sample') return `sample:${encodeText(m.name)}`;
  if (m.kind === 'url') return encodeText(m.url);
  return `file:${encodeText(m.name)};id=${m.id};bytes=${m.bytes}`;
}

/** The hash for a state (without the leading '#'). */
export function encodeState(state: LabState): string {
  const parts: string[] = [`model=${encodeSource(state.model)}`];
  for (const step of state.steps) {
    const params = Object.entries(step.params).map(([k, v]) => `;${encodeText(k)}=${encodeValue(v)}`);
    parts.push(`step=${encodeText(step.op)}${params.join('')}`);
  }
  for (const entry of state.scene ?? []) {
    const matrix = entry.matrix ? `;matrix:${entry.matrix.map((x) => String(x)).join(',')}` : '';
    parts.push(`scene=${encodeSource(entry.model)}${entry.visible ? '' : ';hidden'}${matrix}`);
  }
  const v = state.view;
  const view: string[] = [];
  if (v.shading !== DEFAULT_VIEW.shading) view.push(`shading:${v.shading}`);
  if (v.wireframe) view.push('wireframe:1');
  if (v.pointSize !== DEFAULT_VIEW.pointSize) view.push(`points:${v.pointSize}`);
  if (v.field) view.push(`field:${encodeText(v.field)}`);
  if (v.colormap !== DEFAULT_VIEW.colormap) view.push(`colormap:${v.colormap}`);
  if (v.clamp !== DEFAULT_VIEW.clamp) view.push(`clamp:${v.clamp}`);
  if (v.directions) view.push('directions:1');
  if (v.normals) view.push('normals:1');
  if (v.checker) view.push('checker:1');
  if (v.uv) view.push('uv:1');
  if (v.curves) view.push('curves:1');
  if (v.curve) view.push(`curve:${encodeText(v.curve)}`);
  if (v.delaunay) view.push('delaunay:1');
  if (v.sites && v.sites.length <= MAX_LINKED_SITES) view.push(`sites:${encodeText(v.sites)}`);
  if (v.camera.length === 7) view.push(`camera:${v.camera.map((x) => Number(x.toPrecision(6))).join(',')}`);
  if (view.length) parts.push(`view=${view.join(';')}`);
  return parts.join('&');
}

function decodeComponent(s: string, what: string): string {
  try {
    return decodeURIComponent(s);
  } catch {
    throw new LinkError(`the link's ${what} is not properly encoded`);
  }
}

/**
 * Parses and validates a hash against what this build offers: its samples, and its operations
 * through `parse`. Returns null for an empty hash.
 */
export async function decodeState(hash: string, samples: SampleInfo[], parse: ParamParser): Promise<LabState | null> {
  const text = hash.startsWith('#') ? hash.slice(1) : hash;
  if (text.trim() === '') return null;
  if (text.length > MAX_HASH) throw new LinkError('the link is too long');
  let model: ModelSource | null = null;
  const steps: { op: string; given: Record<string, string> }[] = [];
  const scene: SceneEntry[] = [];
  const view: ViewState = { ...DEFAULT_VIEW, camera: [] };
  for (const part of text.split('&')) {
    if (part === '') continue;
    const eq = part.indexOf('=');
    if (eq < 0)
      throw new LinkError(`the link has a part without a value: '${decodeComponent(part, 'part').slice(0, 40)}'`);
    const key = part.slice(0, eq);
    const value = part.slice(eq + 1);
    if (key === 'model') {
      if (model) throw new LinkError('the link names more than one model');
      model = parseModel(value, samples);
    } else if (key === 'step') {
      if (steps.length >= MAX_STEPS) throw new LinkError(`the link has more than ${MAX_STEPS} steps`);
      steps.push(parseStep(value, steps.length + 1));
    } else if (key === 'scene') {
      if (scene.length >= MAX_SCENE) throw new LinkError(`the link has more than ${MAX_SCENE} scene models`);
      scene.push(parseSceneEntry(value, samples));
    } else if (key === 'view') {
      parseView(value, view);
    } else {
      throw new LinkError(`the link has an unknown part '${decodeComponent(key, 'part').slice(0, 40)}'`);
    }
  }
  if (!model) throw new LinkError('the link does not say which model to open');
  const checked: Step[] = [];
  for (const [i, step] of steps.entries()) {
    try {
      checked.push({ op: step.op, params: await parse(step.op, step.given) });
    } catch (e) {
      throw new LinkError(`step ${i + 1} of the link: ${(e as Error).message}`);
    }
  }
  return scene.length > 0 ? { model, steps: checked, view, scene } : { model, steps: checked, view };
}

/** A model named in a link: sample:NAME, an http(s) address (plain or url:), or file:NAME;… */
function parseModel(value: string, samples: SampleInfo[]): ModelSource {
  const [head, ...flags] = value.split(';');
  const text = decodeComponent(head, 'model');
  if (text.startsWith('file:')) return parseFile(text.slice(5), flags);
  if (flags.length > 0) throw new LinkError("the link's model has settings only a file takes");
  const source = parseSourceText(text);
  if (!source) {
    if (text.startsWith('url:') || /^[a-z]+:\/\//i.test(text))
      throw new LinkError('a model address must start with http:// or https://');
    throw new LinkError("the link's model must be sample:NAME, an http(s):// address or file:NAME");
  }
  if (source.kind === 'sample' && !samples.some((s) => s.name === source.name))
    throw new LinkError(
      `the link names an unknown sample '${source.name.slice(0, 40)}'; the samples are ${samples.map((s) => s.name).join(', ')}`,
    );
  return source;
}

function parseFile(name: string, flags: string[]): ModelSource {
  let id = '';
  let bytes = NaN;
  for (const f of flags) {
    if (f.startsWith('id=') && /^[0-9a-f]{16,64}$/.test(f.slice(3))) id = f.slice(3);
    else if (f.startsWith('bytes=') && /^\d{1,13}$/.test(f.slice(6))) bytes = Number(f.slice(6));
    else throw new LinkError(`the link's file has an unknown setting '${decodeComponent(f, 'file').slice(0, 40)}'`);
  }
  if (!id || !Number.isFinite(bytes) || name.length === 0 || name.length > 255)
    throw new LinkError(`the link's file '${name.slice(0, 40)}' needs its id and size`);
  return { kind: 'file', name, id, bytes };
}

function parseSceneEntry(value: string, samples: SampleInfo[]): SceneEntry {
  // The model's own settings (a file's id and size) come first, then the scene's.
  const parts = value.split(';');
  const sceneFlags = parts.filter((p) => p === 'hidden' || p.startsWith('matrix:'));
  const model = parseModel(parts.filter((p) => !sceneFlags.includes(p)).join(';'), samples);
  const entry: SceneEntry = { model, visible: true };
  for (const f of sceneFlags) {
    if (f === 'hidden') entry.visible = false;
    else {
      const m = f
        .slice(7)
        .split(',')
        .map((x) => (x.trim() === '' ? NaN : Number(x)));
      if (m.length !== 16 || !m.every(Number.isFinite)) throw new LinkError("a scene model's matrix needs 16 numbers");
      entry.matrix = m;
    }
  }
  return entry;
}

function parseStep(value: string, index: number): { op: string; given: Record<string, string> } {
  const [rawName, ...rawParams] = value.split(';');
  const op = decodeComponent(rawName, 'operation');
  const given: Record<string, string> = {};
  for (const raw of rawParams) {
    const eq = raw.indexOf('=');
    if (eq <= 0) throw new LinkError(`step ${index} (${op.slice(0, 64)}) has a parameter without a value`);
    given[decodeComponent(raw.slice(0, eq), 'parameter')] = decodeComponent(raw.slice(eq + 1), 'parameter');
  }
  return { op, given };
}

function parseView(value: string, view: ViewState): void {
  for (const item of value.split(';')) {
    if (!item) continue;
    const colon = item.indexOf(':');
    const key = colon < 0 ? item : item.slice(0, colon);
    const raw = decodeComponent(colon < 0 ? '' : item.slice(colon + 1), 'view');
    const number = (min: number, max: number) => {
      const v = Number(raw);
      if (raw === '' || !Number.isFinite(v) || v < min || v > max)
        throw new LinkError(`the link's view setting ${key} must be between ${min} and ${max}`);
      return v;
    };
    switch (key) {
      case 'shading':
        if (raw !== 'smooth' && raw !== 'flat') throw new LinkError("the link's shading must be smooth or flat");
        view.shading = raw;
        break;
      case 'wireframe':
      case 'directions':
      case 'normals':
      case 'checker':
      case 'uv':
      case 'curves':
      case 'delaunay':
        view[key] = raw === '1' || raw === 'true';
        break;
      case 'points':
        view.pointSize = number(1, 20);
        break;
      case 'field':
        if (!/^[A-Za-z0-9_.-]{0,64}$/.test(raw)) throw new LinkError("the link's field name is not valid");
        view.field = raw;
        break;
      case 'colormap':
        if (!(COLORMAPS as readonly string[]).includes(raw))
          throw new LinkError(`the link's colour map must be one of ${COLORMAPS.join(', ')}`);
        view.colormap = raw as Colormap;
        break;
      case 'clamp':
        view.clamp = number(0, 25);
        break;
      case 'curve': {
        const spec = parseCurveSpec(raw);
        if (typeof spec === 'string') throw new LinkError(`the link's curve is not valid: ${spec}`);
        view.curve = curveSpecText(spec);
        break;
      }
      case 'sites': {
        const spec = parsePlanarSpec(raw);
        if (typeof spec === 'string') throw new LinkError(`the link's point set is not valid: ${spec}`);
        view.sites = planarSpecText(spec);
        break;
      }
      case 'camera': {
        const values = raw.split(',').map(Number);
        if (values.length !== 7 || !values.every(Number.isFinite) || values[6] <= 0 || values[6] >= 180)
          throw new LinkError("the link's camera must be 7 numbers (position, target, field of view)");
        view.camera = values;
        break;
      }
      default:
        throw new LinkError(`the link has an unknown view setting '${key.slice(0, 40)}'`);
    }
  }
}

/** A short name for a source, for titles and the history ("bunny", "scan.ply"). */
export function describeSource(source: ModelSource): string {
  return source.kind === 'url' ? urlFileName(source.url) : source.name;
}
