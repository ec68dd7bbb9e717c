// The view settings as one serializable value (links and the workspace store it), with a
// signal for the modules that show or edit them.
import { Signal } from '../shared/signal';
import { DEFAULT_VIEW, type ViewState } from './state';

export class ViewStateModel {
  readonly changed = new Signal<ViewState>();
  private state: ViewState = { ...DEFAULT_VIEW, camera: [] };

  get value(): ViewState {
    return this.state;
  }

  set(change: Partial<ViewState>): void {
    this.state = { ...this.state, ...change };
    this.changed.emit(this.state);
  }
}
