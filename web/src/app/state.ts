// The page state that matters (the model's source, the pipeline of operations, the view) as
// one serializable object, and its encoding in the URL hash.
//
// A hash looks like
//   #model=sample:bunny&step=smooth.taubin;iterations=10;lambda=0.5&step=mesh.normalize
//    &view=shading:flat;wireframe:1;field:filled
// Links come from anywhere, so decoding treats them as untrusted data: every field is checked
// against the operation registry and fixed vocabularies, and failures name what is wrong.
import type { OperationInfo, ParamInfo, ParamValue, SampleInfo } from '../engine/types';

export type ModelSource =
  { kind: 'sample'; name: string } | { kind: 'url'; url: string } | { kind: 'file'; name: string };

export interface Step {
  op: string;
  params: Record<string, ParamValue>;
}

export const COLORMAPS = ['viridis', 'coolwarm', 'magma', 'grey'] as const;
export type Colormap = (typeof COLORMAPS)[number];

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
  /** The UV layout panel beside the 3D view. */
  uv: boolean;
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

const MAX_SCENE = 8;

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
  camera: [],
};

const MAX_STEPS = 64;
const MAX_HASH = 16384;

export class LinkError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'LinkError';
  }
}

/** Checks and completes parameters against an operation's schema (shared by links and forms). */
export function validateParams(op: OperationInfo, given: Record<string, unknown>): Record<string, ParamValue> {
  const out: Record<string, ParamValue> = {};
  for (const p of op.params) out[p.name] = p.default;
  for (const [name, raw] of Object.entries(given)) {
    const spec = op.params.find((p) => p.name === name);
    if (!spec) {
      const known = op.params.map((p) => p.name).join(', ');
      throw new LinkError(
        `${op.name}: unknown parameter '${name.slice(0, 64)}'${known ? `; its parameters are ${known}` : ''}`,
      );
    }
    out[name] = checkValue(op.name, spec, raw);
  }
  return out;
}

function checkValue(op: string, spec: ParamInfo, raw: unknown): ParamValue {
  const fail = (what: string): never => {
    throw new LinkError(`${op}: parameter '${spec.name}' ${what} (got '${String(raw).slice(0, 64)}')`);
  };
  switch (spec.type) {
    case 'int':
    case 'float': {
      const v = typeof raw === 'number' ? raw : typeof raw === 'string' && raw.trim() !== '' ? Number(raw) : NaN;
      if (!Number.isFinite(v)) fail('must be a number');
      if (spec.type === 'int' && !Number.isInteger(v)) fail('must be a whole number');
      if ((spec.min !== undefined && v < spec.min) || (spec.max !== undefined && v > spec.max))
        fail(`must be between ${spec.min} and ${spec.max}`);
      return v;
    }
    case 'bool':
      if (raw === true || raw === 'true' || raw === '1') return true;
      if (raw === false || raw === 'false' || raw === '0') return false;
      return fail('must be true or false');
    case 'choice':
      if (typeof raw === 'string' && spec.choices?.includes(raw)) return raw;
      return fail(`must be one of ${spec.choices?.join(', ')}`);
    case 'text':
    case 'model':
      if (typeof raw !== 'string' || raw.length > 4096) fail('must be text');
      return raw as string;
  }
}

function encodeValue(v: ParamValue): string {
  return encodeURIComponent(typeof v === 'boolean' ? (v ? 'true' : 'false') : String(v));
}

/** The hash for a state (without the leading '#'). */
export function encodeState(state: LabState): string {
  const parts: string[] = [];
  const m = state.model;
  if (m.kind === 'sample') parts.push(`model=sample:${encodeURIComponent(m.name)}`);
  else if (m.kind === 'url') parts.push(`model=url:${encodeURIComponent(m.url)}`);
  else parts.push(`model=file:${encodeURIComponent(m.name)}`);
  for (const step of state.steps) {
    const params = Object.entries(step.params).map(([k, v]) => `;${encodeURIComponent(k)}=${encodeValue(v)}`);
    parts.push(`step=${encodeURIComponent(step.op)}${params.join('')}`);
  }
  for (const entry of state.scene ?? []) {
    const m = entry.model;
    if (m.kind === 'file') continue; // a local file cannot be opened from a link
    const where = m.kind === 'sample' ? `sample:${encodeURIComponent(m.name)}` : `url:${encodeURIComponent(m.url)}`;
    const matrix = entry.matrix ? `;matrix:${entry.matrix.map((x) => String(x)).join(',')}` : '';
    parts.push(`scene=${where}${entry.visible ? '' : ';hidden'}${matrix}`);
  }
  const v = state.view;
  const view: string[] = [];
  if (v.shading !== DEFAULT_VIEW.shading) view.push(`shading:${v.shading}`);
  if (v.wireframe) view.push('wireframe:1');
  if (v.pointSize !== DEFAULT_VIEW.pointSize) view.push(`points:${v.pointSize}`);
  if (v.field) view.push(`field:${encodeURIComponent(v.field)}`);
  if (v.colormap !== DEFAULT_VIEW.colormap) view.push(`colormap:${v.colormap}`);
  if (v.clamp !== DEFAULT_VIEW.clamp) view.push(`clamp:${v.clamp}`);
  if (v.directions) view.push('directions:1');
  if (v.normals) view.push('normals:1');
  if (v.checker) view.push('checker:1');
  if (v.uv) view.push('uv:1');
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
 * Parses and validates a hash. `operations` and `samples` come from the engine, so the link is
 * checked against what this build actually offers. Returns null for an empty hash.
 */
export function decodeState(hash: string, operations: OperationInfo[], samples: SampleInfo[]): LabState | null {
  const text = hash.startsWith('#') ? hash.slice(1) : hash;
  if (text.trim() === '') return null;
  if (text.length > MAX_HASH) throw new LinkError('the link is too long');
  let model: ModelSource | null = null;
  const steps: Step[] = [];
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
      steps.push(parseStep(value, operations, steps.length + 1));
    } else if (key === 'scene') {
      if (scene.length >= MAX_SCENE) throw new LinkError(`the link has more than ${MAX_SCENE} scene models`);
      const [where, ...flags] = value.split(';');
      const entry: SceneEntry = { model: parseModel(where, samples), visible: true };
      for (const f of flags) {
        if (f === 'hidden') entry.visible = false;
        else if (f.startsWith('matrix:')) {
          const m = f
            .slice(7)
            .split(',')
            .map((x) => (x.trim() === '' ? NaN : Number(x)));
          if (m.length !== 16 || !m.every(Number.isFinite))
            throw new LinkError("a scene model's matrix needs 16 numbers");
          entry.matrix = m;
        } else
          throw new LinkError(
            `a scene model's setting must be 'hidden' or 'matrix:...', not '${decodeComponent(f, 'scene').slice(0, 40)}'`,
          );
      }
      scene.push(entry);
    } else if (key === 'view') {
      parseView(value, view);
    } else {
      throw new LinkError(`the link has an unknown part '${decodeComponent(key, 'part').slice(0, 40)}'`);
    }
  }
  if (!model) throw new LinkError('the link does not say which model to open');
  return scene.length > 0 ? { model, steps, view, scene } : { model, steps, view };
}

function parseModel(value: string, samples: SampleInfo[]): ModelSource {
  const colon = value.indexOf(':');
  const kind = colon < 0 ? '' : value.slice(0, colon);
  const rest = decodeComponent(value.slice(colon + 1), 'model');
  if (kind === 'sample') {
    if (!samples.some((s) => s.name === rest))
      throw new LinkError(
        `the link names an unknown sample '${rest.slice(0, 40)}'; the samples are ${samples.map((s) => s.name).join(', ')}`,
      );
    return { kind: 'sample', name: rest };
  }
  if (kind === 'url') {
    let url: URL;
    try {
      url = new URL(rest);
    } catch {
      throw new LinkError(`the link's model URL is not a valid URL`);
    }
    if (url.protocol !== 'https:' && url.protocol !== 'http:')
      throw new LinkError('a model URL must start with http:// or https://');
    return { kind: 'url', url: url.href };
  }
  if (kind === 'file')
    throw new LinkError(`the link refers to a local file ('${rest.slice(0, 40)}') that cannot be opened from a link`);
  throw new LinkError("the link's model must be sample:NAME or url:ADDRESS");
}

function parseStep(value: string, operations: OperationInfo[], index: number): Step {
  const [rawName, ...rawParams] = value.split(';');
  const name = decodeComponent(rawName, 'operation');
  const op = operations.find((o) => o.name === name);
  if (!op) throw new LinkError(`step ${index} of the link uses an unknown operation '${name.slice(0, 64)}'`);
  const given: Record<string, string> = {};
  for (const raw of rawParams) {
    const eq = raw.indexOf('=');
    if (eq <= 0) throw new LinkError(`step ${index} (${name}) has a parameter without a value`);
    given[decodeComponent(raw.slice(0, eq), 'parameter')] = decodeComponent(raw.slice(eq + 1), 'parameter');
  }
  try {
    return { op: name, params: validateParams(op, given) };
  } catch (e) {
    throw new LinkError(`step ${index} of the link: ${(e as Error).message}`);
  }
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
