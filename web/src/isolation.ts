// Makes the page cross-origin isolated where its host does not (a plain static host): installs
// public/isolation_sw.js, which adds COOP and COEP to the site's responses, and reloads once so
// the page is served through it. Isolation gives the threaded core (engine/browser_core.ts) and
// the shared cancel flag (engine/client.ts); without it the app runs single-threaded and cancels
// by restarting its worker, so every failure here is only logged.
const RELOADED = 'polylab-isolation-reload';

/** Resolves when the page may start: isolated, or not to be isolated. A page it reloads never
 * resolves (the reload replaces it). */
export async function isolatePage(): Promise<void> {
  if (globalThis.crossOriginIsolated || !window.isSecureContext || !('serviceWorker' in navigator)) return;
  try {
    const registration = await navigator.serviceWorker.register(new URL('isolation_sw.js', document.baseURI));
    // Served through the worker and still not isolated: this browser does not take the headers.
    if (navigator.serviceWorker.controller) return;
    // One reload per tab session, so a worker that never takes control cannot loop the page.
    if (sessionStorage.getItem(RELOADED)) return;
    await activated(registration);
    sessionStorage.setItem(RELOADED, '1');
    location.reload();
    await new Promise<never>(() => undefined);
  } catch (error) {
    console.info(`cross-origin isolation is not available here: ${(error as Error).message}`);
  }
}

function activated(registration: ServiceWorkerRegistration): Promise<void> {
  const worker = registration.installing ?? registration.waiting ?? registration.active;
  if (!worker || worker.state === 'activated') return Promise.resolve();
  return new Promise((resolve) => {
    worker.addEventListener('statechange', () => {
      if (worker.state === 'activated') resolve();
    });
  });
}
