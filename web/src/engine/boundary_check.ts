// Runtime checks of the JSON the core sends (statistics, the catalogue, run results), against
// the schema the core itself emits (generated/boundary.ts). A mismatch means the page and the
// wasm module come from different builds, and is reported as such rather than trusted.
import { SCHEMA, type BoundaryTypes } from './generated/boundary';
import { PolylabError } from './types';

type SchemaType =
  | string
  | { ref: string }
  | { enum: readonly string[] }
  | { one_of: readonly SchemaType[] }
  | { array: SchemaType }
  | { record: SchemaType }
  | { object: readonly { name: string; type: SchemaType; optional?: boolean }[] };

const TYPES = SCHEMA as unknown as Record<string, { type: SchemaType }>;

/** The first way `value` differs from `type`, as "PATH: what", or null. */
function mismatch(type: SchemaType, value: unknown, path: string): string | null {
  if (typeof type === 'string') {
    const ok =
      type === 'json' ||
      (type === 'int' && Number.isInteger(value)) ||
      (type === 'number' && typeof value === 'number') ||
      (type === 'bool' && typeof value === 'boolean') ||
      (type === 'string' && typeof value === 'string');
    return ok ? null : `${path}: expected ${type}, got ${JSON.stringify(value)?.slice(0, 60)}`;
  }
  if ('ref' in type) return mismatch(TYPES[type.ref].type, value, path);
  if ('enum' in type)
    return type.enum.includes(value as string)
      ? null
      : `${path}: '${String(value)}' is not one of ${type.enum.join(', ')}`;
  if ('one_of' in type)
    return type.one_of.some((t) => mismatch(t, value, path) === null) ? null : `${path}: unexpected ${typeof value}`;
  if ('array' in type) {
    if (!Array.isArray(value)) return `${path}: expected an array`;
    for (let i = 0; i < value.length; ++i) {
      const m = mismatch(type.array, value[i], `${path}[${i}]`);
      if (m) return m;
    }
    return null;
  }
  if (typeof value !== 'object' || value === null || Array.isArray(value)) return `${path}: expected an object`;
  const object = value as Record<string, unknown>;
  if ('record' in type) {
    for (const [key, v] of Object.entries(object)) {
      const m = mismatch(type.record, v, `${path}.${key}`);
      if (m) return m;
    }
    return null;
  }
  for (const member of type.object) {
    if (!(member.name in object)) {
      if (member.optional) continue;
      return `${path}: missing '${member.name}'`;
    }
    const m = mismatch(member.type, object[member.name], `${path}.${member.name}`);
    if (m) return m;
  }
  const unknown = Object.keys(object).find((key) => !type.object.some((m) => m.name === key));
  return unknown === undefined ? null : `${path}: '${unknown}' is not in the schema`;
}

/** Parses the core's JSON as the boundary type `name`; throws if it does not conform. */
export function parseBoundary<K extends keyof BoundaryTypes>(name: K, json: string): BoundaryTypes[K] {
  return checkBoundary(name, JSON.parse(json));
}

/** `value` as the boundary type `name`; throws if it does not conform. */
export function checkBoundary<K extends keyof BoundaryTypes>(name: K, value: unknown): BoundaryTypes[K] {
  const m = mismatch({ ref: name }, value, name);
  if (m) throw new PolylabError(`the engine sent data this page does not expect (${m}); reload the page`, 'internal');
  return value as BoundaryTypes[K];
}

/** Parses the core's JSON as a list of the boundary type `name`; throws if it does not conform. */
export function parseBoundaryList<K extends keyof BoundaryTypes>(name: K, json: string): BoundaryTypes[K][] {
  const value: unknown = JSON.parse(json);
  if (!Array.isArray(value))
    throw new PolylabError(`the engine sent data this page does not expect (${name} list)`, 'internal');
  return value.map((item) => checkBoundary(name, item));
}
