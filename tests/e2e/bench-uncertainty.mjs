// Wall time of a 64-run geometry-only uncertainty study in the app (wheelset lateral offset
// ±5 mm and nose-tip lowering ±1 mm, Latin hypercube, seed 1) on 1 worker and on the pool, with
// the CPU time of Chromium's threads during the study (each worker thread that ran more than
// 20 ms: the pool's and, were it running, the map's; the page's main threads; the rest).
// Usage (after trunk build --release --offline): node bench-uncertainty.mjs DIST_DIR [workers...]
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, waitForResults } from './lib.mjs';
import { setupStudy, runStudy } from './uncertainty.mjs';
import { cpuMs, cpuSince } from './cpu.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = path.resolve(process.argv[2] || path.join(here, '../../dist'));
const counts = process.argv.slice(3).map(Number);
const srv = await serve(dist);
const browser = await launch();
const page0 = await browser.newPage();
await page0.goto(srv.url);
const cores = await page0.evaluate(() => navigator.hardwareConcurrency);
await page0.close();
const walls = [];
for (const workers of counts.length ? counts : [1, Math.min(4, Math.max(1, cores))]) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await context.newPage();
  await page.goto(srv.url);
  await waitForResults(page);
  await setupStudy(page, { keep: ['wheel-lateral_offset', 'crossing-geometry-nose_tip_lowering'], samples: 64, seed: 1, method: 'lhs', workers });
  const c0 = cpuMs();
  const s = await runStudy(page, 600000);
  const cpu = cpuSince(c0);
  walls.push([workers, s.ms]);
  const perRun = s.runs.map((r) => r.ms).sort((a, b) => a - b);
  console.log(`workers ${workers} (hardwareConcurrency ${cores}): 64 runs in ${(s.ms / 1000).toFixed(2)} s; per run in the worker: median ${perRun[32].toFixed(0)} ms, first ${s.runs.filter((r) => r.cached.length === 0).map((r) => r.ms.toFixed(0)).join('/') || 'none'} ms (uncached)`);
  const sum = (k) => cpu.filter((t) => t[1] === k).reduce((a, t) => a + t[2], 0);
  const busy = cpu.filter((t) => t[1] === 'worker' && t[2] > 20).map((t) => t[2]).sort((a, b) => b - a);
  console.log(`  CPU during the study (ms): worker threads [${busy.map((v) => v.toFixed(0)).join(', ')}], main threads ${sum('main').toFixed(0)}, other threads ${sum('other').toFixed(0)}`);
  await context.close();
}
if (walls.length === 2) console.log(`speed-up ${walls[1][0]} workers against ${walls[0][0]}: ${(walls[0][1] / walls[1][1]).toFixed(2)}x (wall)`);
await browser.close();
await srv.close();
