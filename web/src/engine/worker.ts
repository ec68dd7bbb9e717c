// The Web Worker that owns the wasm module; worker_handler.ts answers its requests.
/// <reference lib="webworker" />
import { loadBrowserCore } from './browser_core';
import { LocalEngine } from './engine';
import type { RequestMessage } from './protocol';
import { answer } from './worker_handler';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const ready = loadBrowserCore().then((core) => new LocalEngine(core));

scope.onmessage = async (event: MessageEvent<RequestMessage>) => {
  await answer(await ready, event.data, (message, transfer) => scope.postMessage(message, transfer));
};
