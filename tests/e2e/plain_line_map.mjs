// Browser tests of the map with the plain line (issue 25 item 4; src/web/map_view.rs,
// plots::part_heat_map), registered by run.mjs: on the plain-line-iso3095 preset the map card offers
// "both", the crossing only, the plain line only and the crossing's excess; each is titled with the
// source in words, its table and CSV follow it (the CSV with the other parts as columns), and the
// excess at the receiver is the CLI's `crossvib map` there. Screenshots at 1280×800 and 390×844 to
// $SHOTS (default /tmp/crossvib-plmap-shots). A wheel flat's map: its receiver as the CLI's.
import fs from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { waitForResults } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const cli = path.join(repo, 'target/release/crossvib');
const shots = process.env.SHOTS || '/tmp/crossvib-plmap-shots';

const num = (t) => parseFloat(String(t).replace('−', '-'));

/** `crossvib map` of a preset at its receiver only: the JSON. */
function nativeMap(preset) {
  const p = spawnSync(cli, ['preset', preset], { encoding: 'utf8' });
  if (p.status !== 0) throw new Error(`crossvib preset ${preset}: ${p.stderr}`);
  const r = spawnSync(cli, ['map', '-', '--x', '0:0:1', '--y', '16:16:1'], { input: p.stdout, encoding: 'utf8', timeout: 300000, maxBuffer: 64 << 20 });
  if (r.status !== 0) throw new Error(`crossvib map ${preset}: exit ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

export function register(test, { sel, assert, eq, download }) {
  for (const [w, h] of [[1280, 800], [390, 844]]) {
    test(`plmap: the map of the plain line, the crossing only, both and the excess, titled in words, CSV with every part (${w}×${h})`, async ({ page, url, log }) => {
      if (!fs.existsSync(cli)) throw new Error(`missing ${cli}: scripts/e2e.sh builds it`);
      await page.setViewportSize({ width: w, height: h });
      await page.goto(url);
      await waitForResults(page);
      // The crossing alone: no choice of part.
      await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 90000 });
      assert(!(await page.$(sel('map-part'))), 'no part choice without the plain line');
      const v = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
      const fullMaps = () => page.evaluate(() => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length);
      const before = await fullMaps();
      await page.selectOption(sel('preset-select'), 'plain-line-iso3095');
      await page.waitForFunction((v) => window.crossvibTest.state().resultsVersion > v, v, { timeout: 120000 });
      await waitForResults(page, 120000);
      // The default grid's map of the new results (after the coarse one).
      await page.waitForFunction((n) => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length > n, before, { timeout: 180000 });
      await page.waitForFunction(() => !/previous scenario/.test(document.querySelector('[data-testid="map-status"]').textContent), null, { timeout: 120000 });
      await page.waitForSelector(sel('map-part'), { timeout: 120000 });
      const labels = await page.$$eval(`${sel('map-part')} option`, (o) => o.map((x) => x.textContent));
      eq(labels.join(' | '), 'both (crossing + plain line) | crossing only | plain line only | crossing\'s excess over plain line [dB]', 'parts');
      const caption = () => page.textContent(`${sel('card-map')} figcaption`);
      const title = await caption();
      assert(title.includes('both (crossing + plain line)') && title.includes('crossing + ISO 3095 limit roughness at 80 km/h'), `title: ${title}`);
      const atReceiver = async () => num(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
      const both = await atReceiver();
      const out = nativeMap('plain-line-iso3095');
      const at = (k) => out[k][out.receiver.index[0]][out.receiver.index[1]];
      assert(Math.abs(both - at('levels_db')) <= 0.1, `both at the receiver ${both} vs CLI ${at('levels_db')}`);
      fs.mkdirSync(shots, { recursive: true });
      const values = {};
      for (const [key, cliKey] of [['crossing_only', 'crossing_only_levels_db'], ['plain_line', 'plain_line_levels_db'], ['excess', 'crossing_excess_db']]) {
        await page.selectOption(sel('map-part'), key);
        await page.waitForFunction((t) => document.querySelector('[data-testid="card-map"] figcaption').textContent !== t, title);
        values[key] = await atReceiver();
        const d = Math.abs(values[key] - at(cliKey));
        log(`${key} at the receiver: app ${values[key].toFixed(3)}, CLI ${at(cliKey).toFixed(3)} (|Δ| ${d.toFixed(4)} dB)`);
        assert(d <= 0.1, `${key}: app ${values[key]} vs CLI ${at(cliKey)}`);
        const c = await caption();
        assert(c.endsWith(`crossing + ISO 3095 limit roughness at 80 km/h (21 × 31 receivers)`), `${key} title: ${c}`);
        const tcap = await page.textContent(`${sel('map-table')} caption`);
        assert(tcap.includes(key === 'excess' ? "crossing's excess over plain line [dB]" : key === 'plain_line' ? 'plain line only' : 'crossing only'), `table caption: ${tcap}`);
        if (key === 'excess') {
          await page.locator(sel('card-map')).scrollIntoViewIfNeeded();
          await page.locator(sel('card-map')).screenshot({ path: path.join(shots, `map-excess-${w}.png`) });
        }
      }
      assert(Math.abs(values.excess - (both - values.plain_line)) < 1e-6, `excess ${values.excess} = both ${both} − plain ${values.plain_line}`);
      // The CSV of the excess carries the other parts.
      const csv = await download(page, 'csv-map');
      const header = csv.text.split('\n')[0];
      for (const c of ['crossing\'s excess over plain line [dB]', 'both (crossing + plain line) [dB re', 'crossing only [dB re', 'plain line only [dB re', 'FTA special-trackwork adjustment [dB]']) assert(header.includes(c), `csv header lacks ${c}: ${header}`);
      eq(csv.text.trim().split('\n').length, 1 + 21 * 31, 'csv rows');
      const { sw, iw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, iw: window.innerWidth }));
      assert(sw <= iw, `page is ${sw}px wide in a ${iw}px viewport`);
      await page.selectOption(sel('map-part'), 'both');
    });
  }
  // A wheel flat on the map (issue 25): its impacts sit a revolution apart, centred on the
  // scenario's receiver, so the app's map there is the CLI's.
  for (const [w, h] of [[1280, 800], [390, 844]]) {
    test(`plmap: the map of a wheel flat, its receiver as the CLI's (${w}×${h})`, async ({ page, url, log }) => {
      if (!fs.existsSync(cli)) throw new Error(`missing ${cli}: scripts/e2e.sh builds it`);
      await page.setViewportSize({ width: w, height: h });
      await page.goto(url);
      await waitForResults(page);
      await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 90000 });
      const v = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
      const fullMaps = () => page.evaluate(() => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length);
      const before = await fullMaps();
      const t0 = Date.now();
      await page.selectOption(sel('preset-select'), 'wheel-flat-50mm-80kmh');
      await page.waitForFunction((v) => window.crossvibTest.state().resultsVersion > v, v, { timeout: 120000 });
      await waitForResults(page, 120000);
      await page.waitForFunction((n) => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length > n, before, { timeout: 300000 });
      await page.waitForFunction(() => !/previous scenario/.test(document.querySelector('[data-testid="map-status"]').textContent), null, { timeout: 120000 });
      log(`flat map on screen ${((Date.now() - t0) / 1000).toFixed(1)} s after the preset`);
      const caption = await page.textContent(`${sel('card-map')} figcaption`);
      assert(caption.startsWith('Vibration map: overall level') && caption.endsWith('(21 × 31 receivers)'), `title: ${caption}`);
      const level = num(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
      const out = nativeMap('wheel-flat-50mm-80kmh');
      const cliLevel = out.levels_db[out.receiver.index[0]][out.receiver.index[1]];
      log(`flat at the receiver: app ${level.toFixed(3)}, CLI ${cliLevel.toFixed(3)} dB`);
      assert(Math.abs(level - cliLevel) <= 0.1, `flat at the receiver: app ${level} vs CLI ${cliLevel}`);
      fs.mkdirSync(shots, { recursive: true });
      await page.locator(sel('card-map')).scrollIntoViewIfNeeded();
      await page.locator(sel('card-map')).screenshot({ path: path.join(shots, `map-flat-${w}.png`) });
      const { sw, iw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, iw: window.innerWidth }));
      assert(sw <= iw, `page is ${sw}px wide in a ${iw}px viewport`);
    });
  }
}
