#!/usr/bin/env node
// Web benchmark (not a test): navigation → first complete results (the app's in-page clock) for one
// or more builds, alternating between them navigation by navigation (a fresh browser context each,
// so every one is a first visit), so that a drifting machine hits each build alike. Prints per build
// the median, the minimum, each figure, and the app's event times request / partial / done [ms].
// Usage: node scripts/bench-nav.mjs N DIST [DIST…]   (build each with trunk build --release --offline)
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const lib = await import(path.join(here, '../tests/e2e/lib.mjs'));
const n = Number(process.argv[2] || 5);
const dists = process.argv.slice(3).map((d) => path.resolve(d));
if (!dists.length) dists.push(path.join(here, '../dist'));
const servers = await Promise.all(dists.map((d) => lib.serve(d)));
const browser = await lib.launch([]);
const figures = dists.map(() => []);
const events = dists.map(() => []);
for (let i = 0; i < n; i++) {
  for (let j = 0; j < dists.length; j++) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await ctx.newPage();
    await page.goto(servers[j].url);
    await lib.waitForResults(page, 60000);
    const s = await page.evaluate(() => window.crossvibTest.state());
    figures[j].push(s.firstResultsMs);
    const at = (k) => { const e = (s.events || []).find((x) => x[0] === k); return e ? e[2].toFixed(0) : '-'; };
    events[j].push(`${at('request')}/${at('partial')}/${at('done')}`);
    await ctx.close();
  }
}
const median = (a) => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]; };
dists.forEach((d, j) => {
  console.log(`${d}: navigation → first complete results median ${median(figures[j]).toFixed(0)} ms (min ${Math.min(...figures[j]).toFixed(0)}, n = ${n}): ${figures[j].map((x) => x.toFixed(0)).join(' ')}`);
  console.log(`  request/partial/done [ms]: ${events[j].join(' ')}`);
});
await browser.close();
process.exit(0);
