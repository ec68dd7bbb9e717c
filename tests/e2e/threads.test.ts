// Threads in Chromium: a static host that sends no headers gets cross-origin isolation from the
// site's service worker (after one reload), so the page runs the pthreads core on every core and
// cancels through the shared flag; a page without isolation runs the single-threaded core. Both
// give the same bytes for kernels that share work out (Taubin's passes, the quadric fits of
// principal curvature, the plane fits of point normals). Each page has its own browser profile,
// as two visitors would.
import { createHash } from 'node:crypto';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { openBrowser, type Browser } from './browser';
import { openPage } from './page';

/** A digest of each result's binary PLY, run through the page's scripting API. */
async function digests(page: Awaited<ReturnType<typeof openPage>>): Promise<string[]> {
  const files = await page.evaluate(async () => {
    const api = window.polylab;
    const out: number[][] = [];
    const bunny = await api.load('sample:bunny');
    await bunny.run('subdivide.loop');
    await bunny.run('smooth.taubin', { iterations: 20 });
    out.push(Array.from(await bunny.export('ply')));
    await bunny.run('curvature.principal');
    out.push(Array.from(await bunny.export('ply')));
    const scan = await api.load('sample:bunny');
    await scan.run('points.scan');
    await scan.run('points.normals');
    out.push(Array.from(await scan.export('ply')));
    await bunny.dispose();
    await scan.dispose();
    return out;
  });
  return files.map((bytes) => createHash('sha256').update(Buffer.from(bytes)).digest('hex'));
}

const threadsOf = (page: Awaited<ReturnType<typeof openPage>>) => page.evaluate(() => window.polylab.threads());

let isolatedBrowser: Browser;
let plainBrowser: Browser;

beforeAll(async () => {
  [isolatedBrowser, plainBrowser] = await Promise.all([openBrowser(), openBrowser()]);
});

afterAll(async () => {
  await Promise.all([isolatedBrowser?.close(), plainBrowser?.close()]);
});

describe('threads', () => {
  it('a static host is isolated by the service worker and its threads give the single thread’s bytes', async () => {
    // Without the service worker (a browser that refuses it), the static host is not isolated.
    await plainBrowser.context.route('**/isolation_sw.js', (r) => r.fulfill({ status: 404, body: '' }));
    const plain = await openPage(plainBrowser, inject('subpathUrl'));
    expect(await plain.evaluate(() => crossOriginIsolated)).toBe(false);
    expect(await threadsOf(plain)).toBe(1);
    const single = await digests(plain);

    const page = await openPage(isolatedBrowser, inject('subpathUrl'));
    expect(await page.evaluate(() => crossOriginIsolated)).toBe(true);
    expect(await page.evaluate(() => navigator.serviceWorker.controller?.scriptURL)).toMatch(/isolation_sw\.js$/);
    const cores = await page.evaluate(() => navigator.hardwareConcurrency);
    expect(await threadsOf(page)).toBe(cores);
    expect(await digests(page)).toEqual(single);
    // More threads than the pool has workers (one per core): those it can start share the
    // chunks out differently, and the bytes are still the same.
    expect(await page.evaluate((n) => window.polylab.threads(n), cores + 2)).toBe(cores + 2);
    expect(await digests(page)).toEqual(single);
    expect(isolatedBrowser.errors).toEqual([]);
    await page.close();
    await plain.close();
  });
});
