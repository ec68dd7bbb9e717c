// Cross-origin isolation for static hosts that cannot send headers (GitHub Pages and the like):
// this service worker serves the site's own responses again with COOP and COEP, so the page
// gets SharedArrayBuffer, the threaded core and the shared cancel flag. Registered by
// web/src/isolation.ts, which reloads the page once so that the worker serves it. A host that
// sends the headers itself never registers it.
self.addEventListener('install', () => self.skipWaiting());
self.addEventListener('activate', (event) => event.waitUntil(self.clients.claim()));

self.addEventListener('fetch', (event) => {
  const request = event.request;
  // Chromium throws on this combination, which devtools send; let the browser handle it.
  if (request.cache === 'only-if-cached' && request.mode !== 'same-origin') return;
  // Only the site's own files: requests to other origins (models fetched by URL) keep their CORS.
  if (new URL(request.url).origin !== self.location.origin) return;
  event.respondWith(
    fetch(request).then((response) => {
      if (response.status === 0) return response; // opaque: nothing to add to
      const headers = new Headers(response.headers);
      headers.set('Cross-Origin-Opener-Policy', 'same-origin');
      headers.set('Cross-Origin-Embedder-Policy', 'require-corp');
      headers.set('Cross-Origin-Resource-Policy', 'same-origin');
      return new Response(response.body, { status: response.status, statusText: response.statusText, headers });
    }),
  );
});
