// The one syntax for naming a model, shared by links, the scene, the scripting API and (in C++)
// the CLI: `sample:NAME`, a plain `http(s)://…` address, or the older link form `url:http…`.

export type SourceText = { kind: 'sample'; name: string } | { kind: 'url'; url: string };

/** What `text` names, or null if it is neither a sample reference nor an http(s) address. */
export function parseSourceText(text: string): SourceText | null {
  const t = text.trim();
  if (t.startsWith('sample:')) return { kind: 'sample', name: t.slice(7) };
  const address = t.startsWith('url:') ? t.slice(4) : t;
  if (!/^https?:\/\//i.test(address)) return null;
  let url: URL;
  try {
    url = new URL(address);
  } catch {
    return null;
  }
  return url.protocol === 'http:' || url.protocol === 'https:' ? { kind: 'url', url: url.href } : null;
}

/** The file name an address ends in, decoded ("scan.ply" for https://host/a/scan.ply?v=2). */
export function urlFileName(url: string): string {
  try {
    return decodeURIComponent(new URL(url).pathname.split('/').pop() || '') || 'model.ply';
  } catch {
    return 'model.ply';
  }
}
