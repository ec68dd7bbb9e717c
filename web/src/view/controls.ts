// Small form controls the 2D views build their toolbars from.

/** Fills a select with [value, label] choices and names it for tests and screen readers. */
export function fillChoices(
  select: HTMLSelectElement,
  choices: [string, string][],
  testid: string,
  label: string,
): void {
  for (const [value, text] of choices) {
    const o = document.createElement('option');
    o.value = value;
    o.textContent = text;
    select.appendChild(o);
  }
  select.dataset.testid = testid;
  select.setAttribute('aria-label', label);
}

export function button(text: string, testid: string, title: string): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.title = title;
  b.setAttribute('aria-label', title);
  b.dataset.testid = testid;
  return b;
}

export function labelled(text: string, input: HTMLElement): HTMLLabelElement {
  const label = document.createElement('label');
  label.append(`${text} `, input);
  return label;
}
