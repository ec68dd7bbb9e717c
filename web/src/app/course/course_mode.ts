// Course mode's ways in: a link #exercise=ADDRESS (an exercise a teacher published anywhere
// static, or one of public/exercises/), a dropped or opened .md file, and the Course menu of
// the exercises shipped with Polylab.
import { PolylabError } from '../../engine/types';
import { element } from '../dom';
import type { Notices } from '../notices';
import { EXERCISES } from './exercises';
import { ExerciseView } from './exercise_view';

const PREFIX = '#exercise=';

export class CourseMode {
  private view: ExerciseView;

  constructor(
    private notices: Notices,
    actions: { openPipeline: (pipeline: string) => void; closed: () => void },
  ) {
    this.view = new ExerciseView(actions);
    const menu = element<HTMLSelectElement>('course-select');
    for (const e of EXERCISES) menu.add(new Option(e.title, e.file));
    menu.addEventListener('change', () => {
      if (menu.value) location.hash = `${PREFIX}exercises/${menu.value}`;
      menu.value = '';
    });
  }

  /** The exercise address a hash names, or null. */
  static address(hash: string): string | null {
    return hash.startsWith(PREFIX) ? decodeURIComponent(hash.slice(PREFIX.length)) : null;
  }

  get open(): boolean {
    return this.view.open;
  }

  /** Fetches and shows the exercise at an address (relative to the page, or absolute). */
  async openAddress(address: string): Promise<boolean> {
    let text: string;
    try {
      const url = new URL(address, location.href);
      if (url.protocol !== 'http:' && url.protocol !== 'https:')
        throw new PolylabError(`an exercise's address is http(s), not ${url.protocol}`, 'input');
      const response = await fetch(url);
      if (!response.ok) throw new PolylabError(`${url.href} answered ${response.status} ${response.statusText}`, 'io');
      text = await response.text();
    } catch (error) {
      this.notices.error(
        error instanceof PolylabError
          ? error
          : new PolylabError(
              `cannot fetch the exercise ${address}: ${(error as Error).message} (its host must allow cross-origin requests)`,
              'io',
            ),
      );
      return false;
    }
    this.view.show(address, text);
    return true;
  }

  /** Shows an exercise from a file the user gave. */
  openText(name: string, text: string): void {
    this.view.show(`file:${name}`, text);
  }

  close(): void {
    if (this.view.open) this.view.close();
  }
}
