// The scripting API in Node: the wasm module runs in-process (no worker), loaded from the
// build output next to the engine. File paths and http(s) URLs can be loaded.
//
//   import { Polylab } from './web/src/api/node';
//   const model = await Polylab.load('sample:torus');
import { readFile } from 'node:fs/promises';
import { basename } from 'node:path';
import { loadCore } from '../engine/core';
import { LocalEngine } from '../engine/engine';
import { fetchReader, PolylabApi, PolylabError, type SourceReader } from './polylab';

export * from './polylab';

let engine: Promise<LocalEngine> | null = null;

/** The shared in-process engine (created on first use). */
export function nodeEngine(): Promise<LocalEngine> {
  if (!engine) {
    const wasm = new URL('../engine/generated/polylab.wasm', import.meta.url);
    engine = readFile(wasm)
      .then((bytes) => loadCore({ wasmBinary: bytes }))
      .then((core) => new LocalEngine(core));
  }
  return engine;
}

const nodeReader: SourceReader = async (source) => {
  if (/^https?:\/\//.test(source)) return fetchReader(source);
  try {
    return { bytes: new Uint8Array(await readFile(source)), name: basename(source) };
  } catch (error) {
    throw new PolylabError(`cannot read '${source}': ${(error as Error).message}`, 'io');
  }
};

export const Polylab = new PolylabApi(nodeEngine, nodeReader);
