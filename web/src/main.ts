import './style.css';
import { fetchReader, PolylabApi, type ModelLike } from './api/polylab';
import { App } from './app/app';
import { WorkspaceStore } from './app/workspace/store';
import { WorkerEngine } from './engine/client';
import { isolatePage } from './isolation';

// Before the engine starts: it chooses its build by whether the page is isolated.
await isolatePage();

const engine = new WorkerEngine();

/** The scripting API for the console: window.polylab.load(...), window.polylab.current. */
class PagePolylab extends PolylabApi {
  constructor(private app: App) {
    super(() => engine, fetchReader);
  }

  /** The model shown on the page; running operations on it updates the view and history. */
  get current(): ModelLike | null {
    return this.app.currentModel();
  }
}

declare global {
  interface Window {
    polylab: PagePolylab;
    polylabApp: App;
  }
}

const app = new App(engine, await WorkspaceStore.open());
window.polylab = new PagePolylab(app);
window.polylabApp = app;
void app.start();
