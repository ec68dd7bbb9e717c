// Small DOM helpers: look up the page's fixed elements, and build new ones in one expression.

export function element<T extends HTMLElement = HTMLElement>(id: string): T {
  const e = document.getElementById(id);
  if (!e) throw new Error(`the page has no #${id}`);
  return e as T;
}

interface Options {
  className?: string;
  text?: string;
  testid?: string;
  title?: string;
  attributes?: Record<string, string>;
}

/** A new element with the given class, text, data-testid, title and attributes. */
export function make<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  options: Options = {},
  children: (Node | string)[] = [],
): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (options.className) e.className = options.className;
  if (options.text !== undefined) e.textContent = options.text;
  if (options.testid) e.dataset.testid = options.testid;
  if (options.title) e.title = options.title;
  for (const [k, v] of Object.entries(options.attributes ?? {})) e.setAttribute(k, v);
  e.append(...children);
  return e;
}

/** A button of type button. */
export function button(text: string, onClick: () => void, options: Options = {}): HTMLButtonElement {
  const b = make('button', { ...options, text, attributes: { type: 'button', ...options.attributes } });
  b.addEventListener('click', onClick);
  return b;
}
