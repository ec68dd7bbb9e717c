// Messages between the exercise page (cell_runner.ts) and its cell worker (cell_worker.ts).
import type { MeshArrays } from '../../engine/types';
import type { CellValue } from './compare';

export type CellTask =
  | { kind: 'cell'; code: string }
  /** Runs a pipeline in the link syntax (a polylab block, a check's reference). */
  | { kind: 'pipeline'; pipeline: string; arrays: boolean };

export type CellRequest = CellTask & { id: number };

export interface CellReply {
  id: number;
  ok: boolean;
  /** What the cell printed with console.log. */
  logs: string[];
  /** What it returned (undefined: nothing), or the pipeline's model. */
  value?: CellValue;
  figures?: Record<string, CellValue>;
  arrays?: MeshArrays;
  error?: string;
}
