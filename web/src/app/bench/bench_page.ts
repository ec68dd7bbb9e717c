// The benchmark page (#bench, or #bench=PREFIX,PREFIX for some cases): a page over the lab that
// runs the standard suite (suite.ts) in this browser, with progress and Stop, and shows each
// case's cold and warm times beside this build's native reference, the environment (cores,
// cross-origin isolation, threads), with threads each case's time on one thread and the
// speed-up, and a report to copy.
import type { PolylabApi } from '../../api/polylab';
import { element, make } from '../dom';
import {
  geometricMeanRatio,
  geometricMeanSpeedup,
  REFERENCE,
  reportText,
  resultText,
  runSuite,
  selectCases,
  type BenchEnvironment,
  type CaseResult,
  type SuiteCase,
} from './suite';

const PREFIX = '#bench';

export class BenchPage {
  private root = element('bench');
  private table = element<HTMLTableSectionElement>('bench-rows');
  private status = element('bench-status');
  private bar = element<HTMLProgressElement>('bench-progress');
  private runButton = element<HTMLButtonElement>('bench-run');
  private stopButton = element<HTMLButtonElement>('bench-stop');
  private report = element<HTMLTextAreaElement>('bench-report');
  private cases: SuiteCase[] = [];
  private results: CaseResult[] = [];
  private abort: AbortController | null = null;
  /** The core's threads, asked once the page opens (1 until then). */
  private threads = 1;

  constructor(
    private api: PolylabApi,
    private actions: { closed: () => void },
  ) {
    element('bench-close').addEventListener('click', () => this.close());
    this.runButton.addEventListener('click', () => void this.run());
    this.stopButton.addEventListener('click', () => this.abort?.abort());
    element('bench-copy').addEventListener('click', () => {
      void navigator.clipboard?.writeText(this.report.value).catch(() => undefined);
      this.report.select();
    });
  }

  /** The case prefixes a hash asks for ([] for the whole suite), or null if it is no bench hash. */
  static address(hash: string): string[] | null {
    if (hash === PREFIX) return [];
    if (!hash.startsWith(`${PREFIX}=`)) return null;
    return decodeURIComponent(hash.slice(PREFIX.length + 1)).split(',');
  }

  get open(): boolean {
    return !this.root.hidden;
  }

  show(prefixes: string[]): void {
    this.cases = selectCases(prefixes);
    this.results = [];
    element('bench-environment').textContent = this.environmentText();
    void this.api.threads().then((threads) => {
      this.threads = threads;
      element('bench-environment').textContent = this.environmentText();
      element('bench-table').dataset.threads = threads > 1 ? 'on' : 'off';
    });
    this.table.replaceChildren(...this.cases.map((c) => this.row(c)));
    this.report.value = '';
    this.status.textContent =
      this.cases.length === 0
        ? `No case starts with ${prefixes.join(' or ')}.`
        : `${this.cases.length} cases; about a minute in a desktop browser.`;
    this.runButton.disabled = this.cases.length === 0;
    this.root.hidden = false;
    this.runButton.focus();
  }

  close(): void {
    this.abort?.abort();
    this.root.hidden = true;
    this.actions.closed();
  }

  private environment(): BenchEnvironment {
    return {
      userAgent: navigator.userAgent,
      cores: navigator.hardwareConcurrency ?? 1,
      crossOriginIsolated: globalThis.crossOriginIsolated === true,
      threads: this.threads,
    };
  }

  private environmentText(): string {
    const e = this.environment();
    return `${e.cores} cores · cross-origin isolated: ${e.crossOriginIsolated ? 'yes' : 'no'} · threads: ${e.threads === 1 ? 'off (one thread)' : `${e.threads}, each case also timed on one`}`;
  }

  private row(c: SuiteCase): HTMLTableRowElement {
    const cell = (text: string, className = 'number') => make('td', { className, text });
    const native = REFERENCE[c.name]?.native_ms;
    return make('tr', { attributes: { 'data-case': c.name } }, [
      make('td', { title: c.what }, [make('code', { text: c.name }), make('small', { text: c.what })]),
      cell('–', 'number elements'),
      cell('–', 'result'),
      cell('–', 'number cold'),
      cell('–'),
      cell('–', 'number one-thread'),
      cell('–', 'number speedup'),
      cell(native === undefined ? '–' : native.toFixed(1)),
      cell('–'),
    ]);
  }

  private fill(r: CaseResult): void {
    const row = this.table.querySelector(`tr[data-case="${CSS.escape(r.name)}"]`);
    if (!row) return;
    const cells = row.querySelectorAll('td');
    cells[1].textContent = r.elements.toLocaleString('en-US');
    cells[2].textContent = resultText(r);
    cells[3].textContent = r.coldMs.toFixed(1);
    cells[4].textContent = r.warmMs.toFixed(1);
    if (r.oneThreadMs !== undefined && r.speedup !== undefined) {
      cells[5].textContent = r.oneThreadMs.toFixed(1);
      cells[6].textContent = `${r.speedup.toFixed(2)}×`;
    }
    cells[8].textContent = r.ratio === undefined ? '–' : `${r.ratio.toFixed(2)}×`;
    row.setAttribute('data-status', r.sameAsNative === false ? 'differs' : 'done');
  }

  private async run(): Promise<void> {
    this.abort = new AbortController();
    this.runButton.disabled = true;
    this.stopButton.hidden = false;
    this.results = [];
    this.table.replaceChildren(...this.cases.map((c) => this.row(c)));
    try {
      await runSuite(this.api, this.cases, REFERENCE, {
        signal: this.abort.signal,
        onProgress: (p) => {
          this.bar.value = p.fraction;
          this.status.textContent = p.stage;
        },
        done: (r) => {
          this.results.push(r);
          this.fill(r);
        },
      });
      const mean = geometricMeanRatio(this.results);
      const speedup = geometricMeanSpeedup(this.results);
      this.status.textContent =
        `Done: ${this.results.length} cases.` +
        (mean === undefined ? '' : ` This browser over native: ${mean.toFixed(2)}× (geometric mean).`) +
        (speedup === undefined ? '' : ` Threads over one: ${speedup.toFixed(2)}×.`);
    } catch (error) {
      this.status.textContent = this.abort.signal.aborted
        ? `Stopped after ${this.results.length} cases.`
        : `Failed: ${(error as Error).message}`;
    } finally {
      this.report.value = reportText(this.results, this.environment(), REFERENCE);
      this.runButton.disabled = false;
      this.stopButton.hidden = true;
      this.abort = null;
    }
  }
}
