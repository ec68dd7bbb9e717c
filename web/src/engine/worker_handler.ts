// What the worker does with each request: adapts protocol messages to LocalEngine calls. Kept
// apart from worker.ts (which only wires it to `self`) so tests can run the same handler behind
// a fake worker in Node.
import type { LocalEngine } from './engine';
import { transferablesOf, type Request, type RequestMessage, type ResponseMessage } from './protocol';
import { PolylabError } from './types';

/** Sends a response, handing over the buffers in `transfer`. */
export type Post = (message: ResponseMessage, transfer: Transferable[]) => void;

function perform(engine: LocalEngine, id: number, request: Request, post: Post): Promise<unknown> {
  switch (request.kind) {
    case 'samples':
      return engine.samples();
    case 'operations':
      return engine.operations();
    case 'parseParams':
      return engine.parseParams(request.operation, request.given, request.asText);
    case 'curve':
      return engine.curve(request.request);
    case 'planar':
      return engine.planar(request.request);
    case 'loadBytes':
      return engine.loadBytes(request.bytes, request.name, request.options);
    case 'loadSample':
      return engine.loadSample(request.name, request.options);
    case 'loadArrays':
      return engine.loadArrays(request.positions, request.triangles, request.options);
    case 'loadSnapshot':
      return engine.loadSnapshot(request.bytes, request.options);
    case 'run': {
      const flag = request.cancelFlag;
      return engine.run(request.model, request.operation, request.params, {
        ...request.options,
        references: request.references,
        onProgress: (fraction, stage) => post({ id, progress: { fraction, stage } }, []),
        shouldCancel: flag ? () => Atomics.load(flag, 0) !== 0 : undefined,
      });
    }
    case 'field':
      return engine.field(request.model, request.name);
    case 'pick':
      return engine.pick(request.model, request.origin, request.direction);
    case 'traceFrame':
      return engine.traceFrame(request.model, request.index);
    case 'vectorField':
      return engine.vectorField(request.model, request.name);
    case 'setField':
      return engine.setField(request.model, request.name, request.values, request.location);
    case 'snapshot':
      return engine.snapshot(request.model);
    case 'exportModel':
      return engine.exportModel(request.model, request.format, request.binary);
    case 'release':
      return engine.release(request.model);
    case 'threads':
      return engine.threads(request.count);
    case 'failNextRun':
      return engine.failNextRunForTests();
  }
}

/** Answers one request: its result (buffers transferred) or its error as code and message. */
export async function answer(engine: LocalEngine, message: RequestMessage, post: Post): Promise<void> {
  const { id, request } = message;
  try {
    const result = await perform(engine, id, request, post);
    post({ id, ok: true, result }, transferablesOf(result));
  } catch (error) {
    const e = PolylabError.from(error);
    post({ id, ok: false, error: { message: e.message, code: e.code } }, []);
  }
}
