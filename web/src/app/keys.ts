// Keyboard shortcuts: one table is both what the keys do and what the shortcut sheet (?) lists.
export interface Shortcut {
  /** As shown on the sheet: "Ctrl+Z", "F". */
  keys: string;
  description: string;
  /** Whether the key event is this shortcut. */
  matches: (event: KeyboardEvent) => boolean;
  /** Also while typing in a field (Ctrl+O, Escape). */
  whileTyping?: boolean;
  run: () => void;
}

export interface KeyActions {
  undo: () => void;
  redo: () => void;
  open: () => void;
  cancel: () => void;
  fit: () => void;
  toggleWireframe: () => void;
  toggleChecker: () => void;
  toggleUvs: () => void;
  toggleNormals: () => void;
  help: () => void;
  operations: () => void;
}

const mod = (e: KeyboardEvent) => e.ctrlKey || e.metaKey;
const plain = (key: string) => (e: KeyboardEvent) => !mod(e) && !e.altKey && e.key.toLowerCase() === key;

export function shortcuts(a: KeyActions): Shortcut[] {
  return [
    {
      keys: 'Ctrl+Z',
      description: 'Undo',
      matches: (e) => mod(e) && !e.shiftKey && e.key.toLowerCase() === 'z',
      run: a.undo,
    },
    {
      keys: 'Ctrl+Shift+Z or Ctrl+Y',
      description: 'Redo',
      matches: (e) => mod(e) && ((e.shiftKey && e.key.toLowerCase() === 'z') || e.key.toLowerCase() === 'y'),
      run: a.redo,
    },
    {
      keys: 'Ctrl+O',
      description: 'Open a file',
      matches: (e) => mod(e) && e.key.toLowerCase() === 'o',
      whileTyping: true,
      run: a.open,
    },
    {
      keys: 'Escape',
      description: 'Cancel the running operation',
      matches: (e) => e.key === 'Escape',
      whileTyping: true,
      run: a.cancel,
    },
    { keys: 'F', description: 'Fit the model in view', matches: plain('f'), run: a.fit },
    { keys: 'W', description: 'Wireframe on or off', matches: plain('w'), run: a.toggleWireframe },
    {
      keys: 'C',
      description: 'Checker texture on or off (models with UVs)',
      matches: plain('c'),
      run: a.toggleChecker,
    },
    { keys: 'U', description: 'UV layout on or off (models with UVs)', matches: plain('u'), run: a.toggleUvs },
    { keys: 'N', description: 'Normals on or off', matches: plain('n'), run: a.toggleNormals },
    { keys: 'R', description: 'The operations reference', matches: plain('r'), run: a.operations },
    { keys: '?', description: 'This sheet of shortcuts', matches: (e) => e.key === '?' && !mod(e), run: a.help },
  ];
}

/** Listens on the window; keys typed into fields stay the field's, except those marked. */
export function bindKeys(table: Shortcut[]): void {
  window.addEventListener('keydown', (event) => {
    const target = event.target as HTMLElement | null;
    const typing =
      !!target && (target.tagName === 'INPUT' || target.tagName === 'SELECT' || target.tagName === 'TEXTAREA');
    const shortcut = table.find((s) => s.matches(event));
    if (!shortcut || (typing && !shortcut.whileTyping)) return;
    if (shortcut.keys !== 'Escape') event.preventDefault();
    shortcut.run();
  });
}
