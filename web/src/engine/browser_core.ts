// Loads the core inside a browser worker. A page that is cross-origin isolated has
// SharedArrayBuffer, and gets the pthreads build (its kernels share work out over the cores,
// core/parallel); any other page gets the single-threaded build. Both give the same bits.
import wasmUrl from './generated/polylab.wasm?url';
import threadsWasmUrl from './generated/polylab_threads.wasm?url';
import threadsModuleUrl from './generated/polylab_threads.mjs?url';
import threadsWorkerSource from './generated/polylab_threads.worker.js?raw';
import type createPolylabModule from './generated/polylab_threads.mjs';
import { loadCore, type Core } from './core';

/** Whether this page may use the pthreads build (shared memory needs cross-origin isolation). */
export function threadsAvailable(): boolean {
  return typeof SharedArrayBuffer !== 'undefined' && globalThis.crossOriginIsolated === true;
}

/** The pthreads build where the page allows it, unless `threads` is false. */
export async function loadBrowserCore(threads = threadsAvailable()): Promise<Core> {
  if (!threads || !threadsAvailable()) {
    return loadCore({ locateFile: (path) => (path.endsWith('.wasm') ? wasmUrl : path) });
  }
  // The threaded glue is loaded from its own file, not bundled into this worker: each pthread's
  // worker imports that same file (mainScriptUrlOrBlob), and a bundled copy would be this worker.
  const moduleUrl = new URL(threadsModuleUrl, self.location.href).href;
  const { default: createModule } = (await import(/* @vite-ignore */ moduleUrl)) as {
    default: typeof createPolylabModule;
  };
  // The pthread workers' script, as a blob: Vite's dev server would rewrite the file into a
  // module, which a classic worker cannot load. A blob worker has this page's origin.
  const workerUrl = URL.createObjectURL(new Blob([threadsWorkerSource], { type: 'text/javascript' }));
  return loadCore({
    createModule,
    mainScriptUrlOrBlob: moduleUrl,
    locateFile: (path) =>
      path.endsWith('.wasm')
        ? new URL(threadsWasmUrl, self.location.href).href
        : path.endsWith('.js')
          ? workerUrl
          : path,
  });
}
