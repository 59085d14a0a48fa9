// Browser tests of the Building card (src/web/building_view.rs), registered by run.mjs: a preset
// gives the path figure and its table, whose floor levels are the CLI's `crossvib run --building`
// Results building bands; the Assessment card says indoors; the share link reopens the building;
// at 1280×800 and 390×844 (screenshots to $SHOTS, default /tmp/crossvib-building-shots).
import fs from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { waitForResults, linkWritten, openDataTable } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const cli = path.join(repo, 'target/release/crossvib');
const shots = process.env.SHOTS || '/tmp/crossvib-building-shots';
const PRESET = 'apartment_block_concrete';

/** `crossvib run --building PRESET` on the default scenario: its Results JSON. */
function native(preset) {
  const r = spawnSync(cli, ['run', '--building', preset], { encoding: 'utf8', timeout: 300000, maxBuffer: 256 << 20 });
  if (r.status !== 0) throw new Error(`${cli} run --building ${preset}: exit ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

const num = (t) => parseFloat(String(t).replace('−', '-'));

export function register(test, { sel, assert, eq }) {
  for (const [w, h] of [[1280, 800], [390, 844]]) {
    test(`building: a preset gives the path figure whose floor bands are the CLI's; the assessment says indoors; the link reopens it (${w}×${h})`, async ({ page, browser, url, log }) => {
      if (!fs.existsSync(cli)) throw new Error(`missing ${cli}: scripts/e2e.sh builds it`);
      await page.setViewportSize({ width: w, height: h });
      await page.goto(url);
      await waitForResults(page);
      eq(await page.inputValue(sel('building-preset')), 'none', 'no building by default');
      assert(/Evaluated: free field/.test(await page.textContent(sel('assessment-at'))), 'free field before');
      await page.selectOption(sel('building-preset'), PRESET);
      await page.waitForFunction(() => window.crossvibTest.state().resultsVersion > 1);
      await waitForResults(page, 60000);
      await page.waitForSelector(sel('chart-building-path'));
      const floorRows = () => [...document.querySelectorAll('[data-testid="chart-building-path"] tbody tr')].filter((tr) => tr.children[1] && tr.children[1].textContent === 'floor').length;
      try {
        await page.waitForFunction(floorRows, null, { timeout: 90000 });
      } catch (e) {
        const card = await page.textContent(sel('card-building'));
        const heads = await page.$$eval(`${sel('chart-building-path')} tr`, (r) => r.slice(0, 4).map((x) => x.textContent));
        throw new Error(`no floor rows: status ${await page.getAttribute(sel('run-status'), 'data-status')}, rows ${JSON.stringify(heads)}, card: ${card.slice(0, 600)}`);
      }
      assert(await page.isVisible(sel('building-editors')), 'editors shown');
      // The table: rows (scenario, series, band, level); the floor rows against the CLI.
      const rows = await page.$$eval(`${sel('chart-building-path')} tbody tr`, (r) => r.map((x) => [...x.children].map((c) => c.textContent)));
      const floor = rows.filter((r) => r[1] === 'floor').map((r) => num(r[3]));
      const free = rows.filter((r) => r[1] === 'free field (ground surface)').map((r) => num(r[3]));
      const out = native(PRESET);
      const b = out.building;
      const cliFloor = b.cases[b.worst_case].floor_db;
      eq(floor.length, cliFloor.length, 'floor bands');
      let m = 0;
      floor.forEach((v, i) => { m = Math.max(m, Math.abs(v - cliFloor[i])); });
      let mf = 0;
      free.forEach((v, i) => { mf = Math.max(mf, Math.abs(v - b.free_field_db[i])); });
      log(`floor bands: max |app − CLI| = ${m.toFixed(4)} dB over ${floor.length} bands (table shows 4 significant digits); free field ${mf.toFixed(4)} dB`);
      assert(m <= 0.006 && mf <= 0.006, `floor off by ${m} dB, free field by ${mf} dB`);
      // The canvas is drawn (not blank).
      const inked = await page.$eval(sel('canvas-building-path'), (c) => { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] < 200) n++; return n; });
      assert(inked > 2000, `path canvas mostly blank (${inked})`);
      assert(await page.isVisible(sel('chart-building-history')), 'floor history chart');
      // Indoors, with the free field's values beside.
      const at = await page.textContent(sel('assessment-at'));
      assert(/Evaluated: indoors/.test(at) && at.includes(out.assessment_at), `assessment-at: ${at} vs CLI ${out.assessment_at}`);
      assert((await page.$$(sel('free-field-value'))).length > 3, 'free-field column');
      // The Assessment chart draws the floor's record (the one assessed), the free field's beside it.
      const hist = sel('chart-assessment-history');
      assert(/indoors/.test(await page.textContent(`${hist} figcaption`)), 'assessment chart titled indoors');
      await openDataTable(page, hist);
      const series = await page.$$eval(`${hist} .data-table tbody tr`, (r) => [...new Set(r.map((x) => x.children[1] && x.children[1].textContent))]);
      for (const s of ['floor velocity v(t), indoors', 'free-field velocity v(t)', '1 s running RMS velocity (FTA), indoors', 'KB_F(t), 0.125 s (DIN 4150-2), indoors']) {
        assert(series.includes(s), `assessment chart series ${s}: ${JSON.stringify(series)}`);
      }
      // No horizontal scrolling.
      const { sw, iw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, iw: window.innerWidth }));
      assert(sw <= iw, `page is ${sw}px wide in a ${iw}px viewport`);
      fs.mkdirSync(shots, { recursive: true });
      await page.locator(sel('card-building')).scrollIntoViewIfNeeded();
      await page.locator(sel('card-building')).screenshot({ path: path.join(shots, `building-${w}.png`) });
      await page.locator(sel('card-assessment')).screenshot({ path: path.join(shots, `assessment-${w}.png`) });
      // The share link reopens the building.
      await page.waitForFunction(() => location.hash.startsWith('#s2.'));
      await linkWritten(page);
      const link = await page.evaluate(() => location.href);
      const other = await browser.newPage();
      await other.setViewportSize({ width: w, height: h });
      await other.goto(link);
      await waitForResults(other, 60000);
      eq(await other.inputValue(sel('building-preset')), PRESET, 'reopened preset');
      assert(/Evaluated: indoors/.test(await other.textContent(sel('assessment-at'))), 'reopened indoors');
      await other.close();
      // Further floor natural frequencies, edited in the card (the building is then no preset): one
      // case each, the worst named, as the CLI.
      const further = sel('building-further-fe');
      eq(await page.inputValue(further), '31.5', 'the preset\'s further f_e');
      const before = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
      await page.fill(further, '20, 40');
      await page.press(further, 'Enter');
      await page.waitForFunction((v) => window.crossvibTest.state().resultsVersion > v, before);
      await waitForResults(page, 60000);
      await page.waitForFunction(() => { const e = document.querySelector('[data-testid="building-cases"]'); return e && /40 Hz/.test(e.textContent); }, null, { timeout: 90000 });
      const file = path.join(fs.mkdtempSync('/tmp/crossvib-building-'), 'building.json');
      fs.writeFileSync(file, JSON.stringify({ ...out.scenario.receiver.building, floor_natural_frequencies_hz: [20, 40] }));
      const edited = native(file).building;
      const casesText = await page.textContent(sel('building-cases'));
      eq(edited.cases.length, 3, 'CLI cases');
      for (const [i, c] of edited.cases.entries()) {
        const fe = String(c.floor_natural_frequency_hz);
        const m = casesText.match(new RegExp(`${fe.replace('.', '\\.')} Hz ([0-9.e−-]+)( \\(worst)?`));
        assert(m, `case ${fe} Hz missing in "${casesText}"`);
        const kb = num(m[1]);
        assert(Math.abs(kb / c.din_clause_7.kb_fmax - 1) < 0.006, `KB_Fmax at ${fe} Hz: app ${kb}, CLI ${c.din_clause_7.kb_fmax}`);
        eq(Boolean(m[2]), i === edited.worst_case, `worst case mark at ${fe} Hz`);
      }
      log(`further f_e 20, 40 Hz: ${casesText}`);
      // A value out of bounds is named at its field, and "No building" returns to the free field.
      await page.fill(sel('field-receiver.building.floor_natural_frequency_hz'), '500');
      await page.press(sel('field-receiver.building.floor_natural_frequency_hz'), 'Enter');
      await page.waitForFunction(() => document.querySelector('[data-testid="building-editors"] .errors'));
      await page.selectOption(sel('building-preset'), 'none');
      await waitForResults(page, 60000);
      assert(/Evaluated: free field/.test(await page.textContent(sel('assessment-at'))), 'free field after');
      assert(!/indoors/.test(await page.textContent(`${hist} figcaption`)), 'assessment chart back to the receiver');
    });
  }
}
