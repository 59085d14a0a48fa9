// Shared helpers of the browser tests, the screenshots and the benchmark: a static server for
// dist/ on a free local port, and Chromium launched exactly as ../shared/docs/toolchain.md says.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

const MIME = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm', '.css': 'text/css; charset=utf-8', '.svg': 'image/svg+xml', '.png': 'image/png',
  '.json': 'application/json', '.ico': 'image/x-icon', '.txt': 'text/plain; charset=utf-8',
};

/** Serves `root` on 127.0.0.1 at a free port; resolves to { url, close }. `plain`: content types
 *  without a charset, as a plain static server sends them (the pages must declare UTF-8 themselves). */
export function serve(rootDir, { plain = false, cache = false } = {}) {
  const root = path.resolve(rootDir);
  const server = http.createServer((req, res) => {
    const u = new URL(req.url, 'http://x');
    let p = path.normalize(decodeURIComponent(u.pathname)).replace(/^(\.\.[/\\])+/, '');
    let file = path.join(root, p);
    if (!file.startsWith(path.resolve(root))) { res.writeHead(403); res.end(); return; }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, data) => {
      if (err) { res.writeHead(404, { 'content-type': 'text/plain' }); res.end('not found'); return; }
      let type = MIME[path.extname(file)] || 'application/octet-stream';
      if (plain) type = type.split(';')[0];
      // `cache`: cacheable as a static host serves (GitHub Pages: max-age=600 and an ETag), so that a
      // repeat visit can use the browser's HTTP and wasm code caches (the benchmark's repeat visit).
      const etag = `"${data.length}-${Math.round(fs.statSync(file).mtimeMs)}"`;
      if (cache && req.headers['if-none-match'] === etag) { res.writeHead(304, { etag, 'cache-control': 'max-age=600' }); res.end(); return; }
      res.writeHead(200, cache ? { 'content-type': type, 'cache-control': 'max-age=600', etag } : { 'content-type': type, 'cache-control': 'no-store' });
      res.end(data);
    });
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({ url: `http://127.0.0.1:${port}/`, close: () => new Promise((r) => server.close(r)) });
    });
  });
}

/** Debian's Chromium with the flags that keep it off the network (toolchain.md); `extraArgs` for
 *  diagnosis only (the benchmark's `--js-flags=…`). */
export function launch(extraArgs = []) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', ...extraArgs],
  });
}

/** Chromium as `launch` starts it, with a profile kept in `userDataDir` (a browser context that has
 *  an on-disk HTTP and code cache, unlike `launch`'s contexts): the benchmark's repeat visit. */
export function launchPersistent(userDataDir, extraArgs = []) {
  return chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    viewport: { width: 1280, height: 800 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', ...extraArgs],
  });
}

/** Waits until the app shows results for the scenario on screen. */
/** Resolves once the link of the results on screen is written: the app writes it from a timer it
 *  sets in the animation frame after the results arrive (src/web/state.rs, `link_after_frame`); a
 *  frame and timers queued after `waitForResults` run after those. */
export async function linkWritten(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => setTimeout(() => setTimeout(r, 0), 0))));
}

/** Opens the data table of the chart `chart` (a selector): the app makes a table's rows while it
 * is open only. */
export async function openDataTable(page, chart) {
  await page.$eval(`${chart} details.data-table`, (d) => { d.open = true; });
  await page.waitForSelector(`${chart} details.data-table table`, { state: 'attached' });
}

export async function waitForResults(page, timeout = 30000) {
  await page.waitForFunction(() => {
    const s = window.crossvibTest && window.crossvibTest.state();
    return s && s.resultsVersion > 0 && s.resultsVersion === s.version;
  }, null, { timeout });
}
