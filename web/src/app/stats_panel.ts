// The model's name and statistics (the fixed stats-* test ids) with notes on repairs and warnings.
import type { MeshStats } from '../engine/types';
import { element } from './dom';
import { formatStats } from './stats_format';

export class StatsPanel {
  show(name: string, stats: MeshStats | null): void {
    element('model-name').textContent = stats ? name : 'No model';
    const rows = stats ? formatStats(stats) : null;
    for (const cell of document.querySelectorAll<HTMLElement>('#stats [data-testid^="stats-"]'))
      cell.textContent = rows?.fields[cell.dataset.testid!] ?? '–';
    element('stats-note').textContent = rows?.note ?? '';
  }
}
