// The page's layout on every screen. Wide screens show the panels in two docks beside the
// views; medium ones one dock with tabs; on a phone the views fill the screen and the panels are
// a sheet over them, opened from a tab bar at the bottom. The toolbar's less used controls fold
// into a "More" row on smaller screens. Panels are moved between docks, never rebuilt, so they
// keep their state and listeners.
import { element } from './dom';

export type LayoutMode = 'wide' | 'medium' | 'narrow';
export type Tab = 'operate' | 'model' | 'view';

const WIDE = 1100;
const NARROW = 700;
/** Panels by id: their tab, and their dock and order on wide screens. */
const PANELS: { id: string; tab: Tab; wide: 'left' | 'right' }[] = [
  { id: 'panel-stats', tab: 'model', wide: 'left' },
  { id: 'panel-operation', tab: 'operate', wide: 'left' },
  { id: 'result-section', tab: 'operate', wide: 'left' },
  { id: 'panel-fields', tab: 'view', wide: 'right' },
  { id: 'panel-scene', tab: 'view', wide: 'right' },
  { id: 'panel-history', tab: 'model', wide: 'right' },
];
const TAB_ORDER: Tab[] = ['operate', 'model', 'view'];

export class Layout {
  mode: LayoutMode = 'wide';
  tab: Tab = 'operate';
  /** On a phone: whether the panel sheet is open. */
  sheetOpen = false;
  private left = element('dock-left');
  private right = element('dock-right');
  private tabs = element('panel-tabs');
  private arranged = false;

  constructor() {
    for (const tab of TAB_ORDER) {
      const b = element(`tab-${tab}`);
      b.addEventListener('click', () =>
        this.select(tab, this.mode !== 'narrow' || !(this.sheetOpen && this.tab === tab)),
      );
    }
    element('toolbar-more').addEventListener('click', () => {
      const toolbar = element('toolbar');
      const open = !toolbar.classList.contains('expanded');
      toolbar.classList.toggle('expanded', open);
      element('toolbar-more').setAttribute('aria-expanded', String(open));
    });
    element('sheet-close').addEventListener('click', () => this.select(this.tab, false));
    window.addEventListener('resize', () => this.arrange());
    this.arrange();
  }

  /** Shows a tab's panels (on a phone, opens or closes the sheet with them). */
  select(tab: Tab, open = true): void {
    this.tab = tab;
    this.sheetOpen = this.mode === 'narrow' ? open : true;
    this.apply();
  }

  /** Makes sure a panel can be seen (its tab selected), e.g. the operation form for a pick. */
  reveal(panelId: string): void {
    const panel = PANELS.find((p) => p.id === panelId);
    if (panel && this.mode !== 'wide' && this.tab !== panel.tab)
      this.select(panel.tab, this.mode === 'narrow' ? this.sheetOpen : true);
  }

  private arrange(): void {
    const width = window.innerWidth;
    const mode: LayoutMode = width >= WIDE ? 'wide' : width >= NARROW ? 'medium' : 'narrow';
    if (mode === this.mode && this.arranged) return this.apply();
    this.mode = mode;
    this.arranged = true;
    if (mode === 'wide') {
      for (const p of PANELS) (p.wide === 'left' ? this.left : this.right).appendChild(element(p.id));
    } else {
      for (const tab of TAB_ORDER)
        for (const p of PANELS.filter((q) => q.tab === tab)) this.left.appendChild(element(p.id));
    }
    // Medium screens show the tabs at the top of the dock; phones in a bar at the bottom.
    if (mode === 'medium') this.left.prepend(this.tabs);
    else document.body.insertBefore(this.tabs, this.left.parentElement!.nextSibling);
    if (mode === 'narrow') this.sheetOpen = false;
    // A phone's first toolbar row has no room for the Course menu: it goes under More.
    const course = element('course-select');
    if (mode === 'narrow') element('toolbar-secondary').prepend(course);
    else element('copy-link').before(course);
    this.apply();
  }

  private apply(): void {
    document.body.dataset.layout = this.mode;
    document.body.dataset.sheet = this.mode === 'narrow' && this.sheetOpen ? 'open' : 'closed';
    this.tabs.hidden = this.mode === 'wide';
    this.right.hidden = this.mode !== 'wide';
    for (const p of PANELS) element(p.id).classList.toggle('off-tab', this.mode !== 'wide' && p.tab !== this.tab);
    for (const tab of TAB_ORDER) {
      const b = element(`tab-${tab}`);
      const selected = tab === this.tab && (this.mode !== 'narrow' || this.sheetOpen);
      b.setAttribute('aria-selected', String(selected));
      b.classList.toggle('active', selected);
    }
  }
}
