// Messages between WorkerEngine (client.ts) and the worker (worker.ts).
import type { LoadOptions } from './engine';
import type { CurveRequest, FieldLocation, FileFormat, ParamValue, PlanarRequest } from './types';

export type Request =
  | { kind: 'samples' }
  | { kind: 'operations' }
  | { kind: 'parseParams'; operation: string; given: Record<string, unknown>; asText: boolean }
  | { kind: 'curve'; request: CurveRequest }
  | { kind: 'planar'; request: PlanarRequest }
  | { kind: 'loadBytes'; bytes: Uint8Array; name: string; options: LoadOptions }
  | { kind: 'loadSample'; name: string; options: LoadOptions }
  | { kind: 'loadArrays'; positions: Float64Array; triangles: Uint32Array; options: LoadOptions }
  | { kind: 'loadSnapshot'; bytes: Uint8Array; options: LoadOptions }
  | {
      kind: 'run';
      model: number;
      operation: string;
      params: Record<string, ParamValue>;
      options: LoadOptions;
      /** An Int32Array(1) over shared memory: the page stores 1 in it to cancel. */
      cancelFlag?: Int32Array;
      references?: Record<string, Uint8Array>;
    }
  | { kind: 'field'; model: number; name: string }
  | { kind: 'pick'; model: number; origin: number[]; direction: number[] }
  | { kind: 'traceFrame'; model: number; index: number }
  | { kind: 'vectorField'; model: number; name: string }
  | { kind: 'setField'; model: number; name: string; values: Float32Array | Float64Array; location: FieldLocation }
  | { kind: 'exportModel'; model: number; format: FileFormat; binary: boolean }
  | { kind: 'snapshot'; model: number }
  | { kind: 'release'; model: number }
  | { kind: 'threads'; count?: number }
  | { kind: 'failNextRun' };

export interface RequestMessage {
  id: number;
  request: Request;
}

export type ResponseMessage =
  | { id: number; progress: { fraction: number; stage: string } }
  | { id: number; ok: true; result: unknown }
  | { id: number; ok: false; error: { message: string; code: string } };

/** The typed-array buffers inside a value, to hand over without copying. */
export function transferablesOf(value: unknown, out: Transferable[] = []): Transferable[] {
  if (ArrayBuffer.isView(value)) {
    if (value.buffer instanceof ArrayBuffer && !out.includes(value.buffer)) out.push(value.buffer);
  } else if (value && typeof value === 'object') {
    for (const v of Object.values(value)) transferablesOf(v, out);
  }
  return out;
}
