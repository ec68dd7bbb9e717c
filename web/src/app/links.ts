// Links: the URL hash always holds the current state (so a reload or a copied link reproduces
// it), and a link that is opened is validated whole before anything runs, then replayed: the
// model, the scene, each step, the view. A link that starts from a file opens it from this
// browser's store; elsewhere it says which file to drop, and replays once the user drops it.
import type { Engine } from '../engine/engine';
import { PolylabError } from '../engine/types';
import { formatBytes } from '../shared/format';
import { element } from './dom';
import { decodeState, encodeState, LinkError, type LabState, type ModelSource } from './state';
import type { Outcome } from './task_runner';
import type { SampleInfo } from '../engine/types';

export interface LinkActions {
  /** Opens the link's model (a history entry), with the bytes for a file. */
  open(source: ModelSource, bytes?: Uint8Array): Promise<Outcome<void>>;
  /** The bytes of a file model from this browser's store. */
  fileBytes(source: ModelSource & { kind: 'file' }): Promise<Uint8Array | undefined>;
  /** Replaces the scene with the link's. */
  setScene(entries: NonNullable<LabState['scene']>): Promise<boolean>;
  run(operation: string, params: LabState['steps'][number]['params'], label: string): Promise<Outcome<unknown>>;
  /** Applies the link's view (and camera). */
  setView(view: LabState['view']): void;
  showError(error: unknown): void;
  showInfo(message: string): void;
}

/** A link waiting for its file to be dropped. */
interface PendingLink {
  state: LabState & { model: ModelSource & { kind: 'file' } };
}

export class Links {
  private written = '';
  private pending: PendingLink | null = null;

  constructor(
    private engine: Engine,
    private samples: SampleInfo[],
    private actions: LinkActions,
  ) {
    element('link-close').addEventListener('click', () => (element('link-popover').hidden = true));
  }

  /** Decodes and checks a hash (every step's parameters by the core). Throws a LinkError. */
  decode(hash: string): Promise<LabState | null> {
    return decodeState(hash, this.samples, (op, given) => this.engine.parseParams(op, given, true));
  }

  /** True if the hash is the one this page last wrote (a reload, not a new link). */
  isCurrent(hash: string): boolean {
    return hash === this.written && hash !== '';
  }

  /** Opens a link; false (with the message shown) if it cannot be opened. */
  async open(hash: string): Promise<boolean> {
    let state: LabState | null;
    try {
      state = await this.decode(hash);
    } catch (error) {
      this.actions.showError(error instanceof LinkError ? new PolylabError(error.message, 'input') : error);
      return false;
    }
    if (!state) return false;
    let bytes: Uint8Array | undefined;
    if (state.model.kind === 'file') {
      bytes = await this.actions.fileBytes(state.model);
      if (!bytes) {
        this.pending = { state: state as PendingLink['state'] };
        this.actions.showInfo(this.waitingMessage(state.model, state.steps.length));
        return false;
      }
    }
    return this.replay(state, bytes);
  }

  /** The link waiting for a file, if the file the user opens is that one (same name or content). */
  claim(name: string, id: string): LabState | null {
    const p = this.pending;
    if (!p || (p.state.model.name !== name && p.state.model.id !== id)) return null;
    this.pending = null;
    return p.state;
  }

  /** Opens the state's model (with `bytes` for a file), then its scene, steps and view. */
  async replay(state: LabState, bytes?: Uint8Array): Promise<boolean> {
    this.actions.setView(state.view);
    if (!(await this.actions.open(state.model, bytes)).ok) return false;
    if (!(await this.actions.setScene(state.scene ?? []))) return false;
    for (const [i, step] of state.steps.entries()) {
      const label = `step ${i + 1} of ${state.steps.length}: ${step.op}`;
      if (!(await this.actions.run(step.op, step.params, label)).ok) return false;
    }
    this.actions.setView(state.view);
    return true;
  }

  /** Writes the state into the URL hash (replacing the entry: the browser's Back is for pages). */
  write(state: LabState | null): void {
    if (!state) return;
    const hash = `#${encodeState(state)}`;
    if (hash !== location.hash) history.replaceState(null, '', hash);
    this.written = location.hash;
  }

  /** Shows the link in a popover (copied to the clipboard where allowed). */
  async copy(state: LabState | null): Promise<string> {
    this.write(state);
    const link = location.href;
    const text = element<HTMLInputElement>('link-text');
    text.value = link;
    let copied = false;
    try {
      await navigator.clipboard.writeText(link);
      copied = true;
    } catch {
      // No clipboard permission: the link stays selectable in the field.
    }
    const file = state?.model.kind === 'file' ? state.model : null;
    element('link-message').textContent = file
      ? `${copied ? 'Link copied. ' : ''}It starts from the file ${file.name}: this browser opens it as it is; elsewhere the link asks for that file and replays the steps once it is dropped.`
      : copied
        ? 'Link copied.'
        : 'Copy this link:';
    element('link-popover').hidden = false;
    text.focus();
    text.select();
    return link;
  }

  private waitingMessage(file: ModelSource & { kind: 'file' }, steps: number): string {
    const replay = steps === 0 ? 'to open it' : `to replay the link's ${steps} step${steps === 1 ? '' : 's'} on it`;
    return `This link starts from the file ${file.name} (${formatBytes(file.bytes)}), which this browser does not have. Drop that file here, or open it with Open…, ${replay}.`;
  }
}
