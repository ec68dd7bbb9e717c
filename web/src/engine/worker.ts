// The Web Worker that owns the wasm module. It only adapts messages to LocalEngine calls.
/// <reference lib="webworker" />
import wasmUrl from './generated/polylab.wasm?url';
import { loadCore } from './core';
import { LocalEngine } from './engine';
import { transferablesOf, type Request, type RequestMessage, type ResponseMessage } from './protocol';
import { PolylabError } from './types';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const ready = loadCore({ locateFile: (path) => (path.endsWith('.wasm') ? wasmUrl : path) }).then(
  (core) => new LocalEngine(core),
);

async function handle(engine: LocalEngine, id: number, request: Request): Promise<unknown> {
  switch (request.kind) {
    case 'samples':
      return engine.samples();
    case 'operations':
      return engine.operations();
    case 'loadBytes':
      return engine.loadBytes(request.bytes, request.name, request.options);
    case 'loadSample':
      return engine.loadSample(request.name, request.options);
    case 'loadSnapshot':
      return engine.loadSnapshot(request.bytes, request.options);
    case 'run': {
      const flag = request.cancelFlag;
      return engine.run(request.model, request.operation, request.params, {
        ...request.options,
        references: request.references,
        onProgress: (fraction, stage) => scope.postMessage({ id, progress: { fraction, stage } } satisfies ResponseMessage),
        shouldCancel: flag ? () => Atomics.load(flag, 0) !== 0 : undefined,
      });
    }
    case 'field':
      return engine.field(request.model, request.name);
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
  }
}

scope.onmessage = async (event: MessageEvent<RequestMessage>) => {
  const { id, request } = event.data;
  try {
    const result = await handle(await ready, id, request);
    scope.postMessage({ id, ok: true, result } satisfies ResponseMessage, transferablesOf(result));
  } catch (error) {
    const e = PolylabError.from(error);
    scope.postMessage({ id, ok: false, error: { message: e.message, code: e.code } } satisfies ResponseMessage);
  }
};
