// Numbers as the panels, the legend and the plots show them. Shared by view/ and app/.

/** Integers with thousands separators; others to 4 significant digits, exponents when tiny or huge. */
export function formatNumber(v: number): string {
  if (!Number.isFinite(v)) return String(v);
  if (Number.isInteger(v)) return v.toLocaleString('en-US');
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(3);
  return Number(v.toPrecision(4)).toString();
}

/** A byte count as people read it: 940 B, 12.5 kB, 3.2 MB. */
export function formatBytes(n: number): string {
  if (n < 1000) return `${n} B`;
  const units = ['kB', 'MB', 'GB'];
  let v = n / 1000;
  let u = 0;
  while (v >= 1000 && u < units.length - 1) {
    v /= 1000;
    ++u;
  }
  return `${Number(v.toPrecision(3))} ${units[u]}`;
}
