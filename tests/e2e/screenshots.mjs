// Screenshots of the default view and of a comparison, at 1280×800 and on a phone-sized viewport.
// Usage: node screenshots.mjs DIST_DIR OUT_DIR [--readme]   (--readme also writes docs/screenshot.png,
// docs/screenshot-phone.png and docs/screenshot-assessment.png)
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, waitForResults } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = path.resolve(process.argv[2] || path.join(here, '../../dist'));
const out = path.resolve(process.argv[3] || path.join(here, 'screenshots-tmp'));
const readme = process.argv.includes('--readme');
const fixture = path.join(here, 'fixtures/synthetic-results.json');
fs.mkdirSync(out, { recursive: true });

const srv = await serve(dist);
const browser = await launch();
const shots = [];
for (const [name, viewport, scale] of [['desktop', { width: 1280, height: 800 }, 1], ['phone', { width: 390, height: 844 }, 2]]) {
  const ctx = await browser.newContext({ viewport, deviceScaleFactor: scale });
  // Every chart drawn, also below the screen (the full-page shots).
  await ctx.addInitScript(() => { window.crossvibPaintAll = true; });
  const page = await ctx.newPage();
  await page.goto(srv.url);
  await waitForResults(page);
  await page.waitForTimeout(300);
  await page.screenshot({ path: path.join(out, `${name}-default.png`) });
  if (readme && name === 'phone') {
    // The phone view as it opens (results first), for docs/.
    await page.screenshot({ path: path.join(here, '../../docs/screenshot-phone.png') });
  }
  await page.screenshot({ path: path.join(out, `${name}-default-full.png`), fullPage: true });
  shots.push(`${name}-default.png`);
  // The Assessment card on its own: time history with running RMS and limit lines, metrics, verdicts.
  const card = await page.$('[data-testid="card-assessment"]');
  await card.scrollIntoViewIfNeeded();
  await page.waitForTimeout(200);
  await card.screenshot({ path: path.join(out, `${name}-assessment.png`) });
  shots.push(`${name}-assessment.png`);
  if (readme && name === 'desktop') fs.copyFileSync(path.join(out, `${name}-assessment.png`), path.join(here, '../../docs/screenshot-assessment.png'));
  // The Map card once the default grid is in (it follows the results in a worker of its own).
  await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 60000 });
  await page.evaluate(() => document.querySelector('[data-testid="card-map"]').scrollIntoView());
  await page.waitForTimeout(300);
  await page.screenshot({ path: path.join(out, `${name}-map.png`) });
  await page.locator('[data-testid="card-map"]').screenshot({ path: path.join(out, `${name}-map-card.png`) });
  shots.push(`${name}-map.png`, `${name}-map-card.png`);
  if (readme && name === 'desktop') {
    await page.locator('[data-testid="chart-map"]').screenshot({ path: path.join(here, '../../docs/screenshot-map.png') });
  }
  await page.evaluate(() => window.scrollTo(0, 0));
  // A comparison: the seed's speed comparison, plus (while stages are missing) a pinned results file.
  await page.click('[data-testid="compare-speed"]');
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 1);
  await waitForResults(page);
  if (process.env.WITH_FIXTURE && fs.existsSync(fixture)) {
    await page.setInputFiles('[data-testid="open-results"]', fixture);
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 2);
  }
  await page.waitForTimeout(300);
  await page.evaluate(() => document.getElementById('results-top').scrollIntoView());
  await page.waitForTimeout(200);
  await page.screenshot({ path: path.join(out, `${name}-compare.png`) });
  await page.screenshot({ path: path.join(out, `${name}-compare-full.png`), fullPage: true });
  shots.push(`${name}-compare.png`);
  if (readme && name === 'desktop') {
    // The README shows the comparison with the ground spectrum in view.
    fs.mkdirSync(path.join(here, '../../docs'), { recursive: true });
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(here, '../../docs/screenshot.png') });
  }
  await ctx.close();
}
await browser.close();
await srv.close();
console.log(`screenshots in ${out}: ${shots.join(', ')}`);
