// Browser tests of the Source panel (src/web/source_view.rs), registered by run.mjs: the plain-line
// toggle on the default crossing gives the excess chart, whose bands are the CLI's `crossvib run`
// of the plain-line-iso3095 preset; an edited offset survives the share link; a measured CSV is
// uploaded (and one in mm is flagged); the wheel-flat and joint presets run end to end with titles
// that name them. Screenshots at 1280×800 and 390×844 to $SHOTS (default /tmp/crossvib-plapp-shots).
import fs from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { waitForResults, linkWritten } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const cli = path.join(repo, 'target/release/crossvib');
const shots = process.env.SHOTS || '/tmp/crossvib-plapp-shots';

const num = (t) => parseFloat(String(t).replace('−', '-'));

/** `crossvib run` of a preset: its Results JSON. */
function native(preset) {
  const p = spawnSync(cli, ['preset', preset], { encoding: 'utf8' });
  if (p.status !== 0) throw new Error(`crossvib preset ${preset}: ${p.stderr}`);
  const r = spawnSync(cli, ['run', '-'], { input: p.stdout, encoding: 'utf8', timeout: 300000, maxBuffer: 256 << 20 });
  if (r.status !== 0) throw new Error(`crossvib run ${preset}: exit ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

/** The rows (scenario, series, band, value) of a chart's data table. */
const tableRows = (page, sel, id) => page.$$eval(`${sel(`chart-${id}`)} tbody tr`, (r) => r.map((x) => [...x.children].map((c) => c.textContent)));

async function rerun(page, before) {
  await page.waitForFunction((v) => window.crossvibTest.state().version > v, before);
  await waitForResults(page, 120000);
}

const version = (page) => page.evaluate(() => window.crossvibTest.state().version);

export function register(test, { sel, assert, eq }) {
  for (const [w, h] of [[1280, 800], [390, 844]]) {
    test(`plapp roughness: the plain line on the crossing gives the CLI's excess; an edited offset survives the link; a measured CSV uploads (${w}×${h})`, async ({ page, browser, url, log }) => {
      if (!fs.existsSync(cli)) throw new Error(`missing ${cli}: scripts/e2e.sh builds it`);
      await page.setViewportSize({ width: w, height: h });
      await page.goto(url);
      await waitForResults(page);
      assert(!(await page.$(sel('chart-crossing-excess'))), 'no excess chart without plain line');
      eq(await page.textContent(sel('source-words')), 'crossing at 80 km/h', 'source in words');
      let v = await version(page);
      await page.check(sel('plain-line-toggle'));
      await rerun(page, v);
      await page.waitForSelector(sel('chart-crossing-excess'));
      eq(await page.inputValue(sel('preset-select')), 'plain-line-iso3095', 'the toggle gives the preset');
      eq(await page.textContent(sel('source-words')), 'crossing + ISO 3095 limit roughness at 80 km/h', 'source in words');
      for (const id of ['ground-levels', 'crossing-excess', 'contact-force-time']) {
        const t = await page.textContent(`${sel(`chart-${id}`)} figcaption`);
        assert(t.endsWith(': crossing + ISO 3095 limit roughness at 80 km/h'), `${id} title: ${t}`);
      }
      // The excess per band against the CLI (the table shows 4 significant digits).
      const rows = await tableRows(page, sel, 'crossing-excess');
      const excess = rows.filter((r) => r[1] === 'excess over plain line').map((r) => num(r[3]));
      const out = native('plain-line-iso3095');
      const cliExcess = out.plain_line.crossing_excess_db;
      eq(excess.length, cliExcess.length, 'excess bands');
      let m = 0;
      excess.forEach((x, i) => { assert(Number.isFinite(x) && x >= 0, `band ${i}: ${x}`); m = Math.max(m, Math.abs(x - cliExcess[i])); });
      log(`excess bands: max |app − CLI| = ${m.toFixed(4)} dB over ${excess.length} bands; largest ${Math.max(...excess).toFixed(2)} dB`);
      assert(m <= 0.006, `excess off by ${m} dB`);
      const fta = rows.filter((r) => r[0] === 'reference').map((r) => num(r[3]));
      assert(fta.length === 2 && fta[0] === out.plain_line.fta_special_trackwork_db, `FTA line ${fta}`);
      const ground = await tableRows(page, sel, 'ground-levels');
      for (const s of ['crossing + plain line', 'crossing only', 'plain line']) {
        const vals = ground.filter((r) => r[1] === s).map((r) => num(r[3]));
        assert(vals.length === cliExcess.length && vals.every(Number.isFinite), `ground series ${s}: ${vals.length}`);
      }
      const { sw, iw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, iw: window.innerWidth }));
      assert(sw <= iw, `page is ${sw}px wide in a ${iw}px viewport`);
      fs.mkdirSync(shots, { recursive: true });
      await page.locator(sel('card-ground')).scrollIntoViewIfNeeded();
      await page.locator(sel('card-ground')).screenshot({ path: path.join(shots, `ground-${w}.png`) });
      // An edited offset: the share link reopens it.
      v = await version(page);
      await page.fill(sel('field-excitation.roughness.level_offset_db'), '-6');
      await page.press(sel('field-excitation.roughness.level_offset_db'), 'Enter');
      await rerun(page, v);
      eq(await page.textContent(sel('source-words')), 'crossing + ISO 3095 limit −6 dB roughness at 80 km/h', 'edited source in words');
      await page.waitForFunction(() => location.hash.startsWith('#s2.'));
      await page.locator(sel('group-source')).screenshot({ path: path.join(shots, `source-${w}.png`) });
      await linkWritten(page);
      const link = await page.evaluate(() => location.href);
      const other = await browser.newPage();
      await other.setViewportSize({ width: w, height: h });
      await other.goto(link);
      await waitForResults(other, 120000);
      eq(await other.inputValue(sel('field-excitation.roughness.level_offset_db')), '-6', 'reopened offset');
      assert(await other.isChecked(sel('plain-line-toggle')), 'reopened plain line');
      await other.waitForSelector(sel('chart-crossing-excess'));
      await other.close();
      // A measured spectrum: read, in use, runs; the excess stays finite.
      v = await version(page);
      await page.selectOption(sel('field-excitation.roughness.spectrum'), 'measured');
      await page.setInputFiles(sel('upload-roughness'), { name: 'survey.csv', mimeType: 'text/csv', buffer: Buffer.from('wavelength [m]; level [dB re 1 um]\n0,4; 12\n0,1; 2\n0,025; -6\n0,00315; -12\n') });
      await page.waitForFunction(() => /4 bands/.test(document.querySelector('[data-testid="roughness-read"]')?.textContent || ''));
      await rerun(page, v);
      assert(/In use: 4 bands, λ = 0.00315 … 0.4 m/.test(await page.textContent(sel('roughness-in-use'))), 'in use');
      eq(await page.textContent(sel('source-words')), 'crossing + measured roughness at 80 km/h', 'measured in words');
      const measured = (await tableRows(page, sel, 'crossing-excess')).filter((r) => r[1] === 'excess over plain line').map((r) => num(r[3]));
      assert(measured.length === cliExcess.length && measured.every((x) => Number.isFinite(x) && x >= 0), `measured excess ${measured}`);
      eq((await page.$$(sel('roughness-finding'))).length, 0, 'no findings on a plausible survey');
      // Wavelengths in mm: flagged, and refused by the bound at the panel.
      await page.setInputFiles(sel('upload-roughness'), { name: 'mm.csv', mimeType: 'text/csv', buffer: Buffer.from('400, 12\n100, 2\n3.15, -12\n') });
      await page.waitForSelector(sel('roughness-finding'));
      assert(/in mm\? Divide them by 1000/.test(await page.textContent(sel('roughness-finding'))), 'mm finding');
      assert(/wavelengths_m\[0\]/.test(await page.textContent(sel('group-source'))), 'bound named in the panel');
      await page.locator(sel('group-source')).screenshot({ path: path.join(shots, `source-upload-${w}.png`) });
      // A file that is not a spectrum is refused by its line.
      await page.setInputFiles(sel('upload-roughness'), { name: 'bad.csv', mimeType: 'text/csv', buffer: Buffer.from('0.1, 2\n0.05, x\n') });
      await page.waitForSelector(sel('roughness-read-error'));
      assert(/bad.csv: excitation.roughness: line 2, column 2/.test(await page.textContent(sel('roughness-read-error'))), 'refusal named');
    });
  }

  for (const [preset, words] of [['wheel-flat-50mm-80kmh', 'wheel flat 50 mm at 80 km/h'], ['dipped-joint', 'dipped rail joint (15 mrad) at 80 km/h']]) {
    test(`plapp sources: the ${preset} preset runs end to end and the titles name it`, async ({ page, url, log }) => {
      await page.setViewportSize({ width: 1280, height: 800 });
      await page.goto(url);
      await waitForResults(page);
      const v = await version(page);
      await page.selectOption(sel('preset-select'), preset);
      await rerun(page, v);
      eq(await page.textContent(sel('source-words')), words, 'source in words');
      for (const id of ['ground-levels', 'contact-force-time', 'assessment-history']) {
        const t = await page.textContent(`${sel(`chart-${id}`)} figcaption`);
        assert(t.endsWith(`: ${words}`), `${id} title: ${t}`);
      }
      const total = (await tableRows(page, sel, 'ground-levels')).filter((r) => r[1] === 'total').map((r) => num(r[3]));
      assert(total.length > 10 && total.every(Number.isFinite), `ground total ${total.length}`);
      const forces = (await tableRows(page, sel, 'contact-force-time')).map((r) => num(r[3])).filter(Number.isFinite);
      assert(forces.length > 10, 'contact force drawn');
      log(`${preset}: ${total.length} ground bands, largest ${Math.max(...total).toFixed(1)} dB`);
      fs.mkdirSync(shots, { recursive: true });
      await page.locator(sel('group-source')).screenshot({ path: path.join(shots, `${preset}-source.png`) });
    });
  }
}
