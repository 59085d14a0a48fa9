// Screenshots of the uncertainty panel after a study compared with the 160 km/h preset, at
// 1280×800 and 390×844. Usage: node screenshots-uncertainty.mjs DIST_DIR OUT_DIR [--readme]
// (--readme also writes docs/screenshot-uncertainty.png).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, waitForResults } from './lib.mjs';
import { setupStudy, runStudy } from './uncertainty.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = path.resolve(process.argv[2] || path.join(here, '../../dist'));
const out = path.resolve(process.argv[3] || path.join(here, 'screenshots-tmp'));
const readme = process.argv.includes('--readme');
fs.mkdirSync(out, { recursive: true });
const srv = await serve(dist);
const browser = await launch();
for (const [name, viewport, scale] of [['desktop', { width: 1280, height: 800 }, 1], ['phone', { width: 390, height: 844 }, 2]]) {
  const ctx = await browser.newContext({ viewport, deviceScaleFactor: scale });
  // Every chart drawn, also below the screen (the full-page shots).
  await ctx.addInitScript(() => { window.crossvibPaintAll = true; });
  const page = await ctx.newPage();
  await page.goto(srv.url);
  await waitForResults(page);
  await setupStudy(page, { keep: ['wheel-lateral_offset', 'crossing-geometry-nose_tip_lowering'], samples: 48, seed: 1, method: 'morris' });
  await page.selectOption('[data-testid="unc-compare"]', 'speed-160');
  await runStudy(page, 600000);
  await page.waitForTimeout(300);
  for (const [what, id] of [['form', 'uncertainty'], ['bands', 'chart-uncertainty-bands'], ['force', 'chart-uncertainty-force'], ['roughness', 'chart-uncertainty-roughness'], ['sensitivity', 'chart-uncertainty-sensitivity']]) {
    await page.evaluate((id) => document.querySelector(`[data-testid="${id}"]`).scrollIntoView(), id);
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(out, `${name}-uncertainty-${what}.png`) });
  }
  await page.screenshot({ path: path.join(out, `${name}-uncertainty-full.png`), fullPage: true });
  if (readme && name === 'desktop') {
    await page.evaluate(() => document.querySelector('[data-testid="uncertainty"]').scrollIntoView());
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(here, '../../docs/screenshot-uncertainty.png') });
  }
  await ctx.close();
}
await browser.close();
await srv.close();
console.log(`uncertainty screenshots in ${out}`);
