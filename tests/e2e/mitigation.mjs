// Browser tests of the Mitigation card (src/web/mitigation_view.rs), registered by run.mjs: three
// measures run in the card's worker give the CLI's `crossvib mitigate` numbers for the same scenario,
// the IL chart, its table and CSV (with units), the ranking and the tables before/after, "Apply to
// the scenario" puts the measure in the share link, at 1280×800 and 390×844; the card's choice
// travels in the share link (`~m1.…`) and comes back when the link opens, a damaged part is refused.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { waitForResults, openDataTable } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const cli = path.join(repo, 'target/release/crossvib');
const MEASURES = ['soft_usp', 'ubm', 'speed_limit'];

const mit = (page) => page.evaluate(() => JSON.parse(window.crossvibTest.mitigation()));

/** `crossvib mitigate` on `scenario` with `measures` (fast mode, ranked by FTA L_V,max). */
function native(scenario, measures) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'crossvib-mit-'));
  const file = path.join(dir, 'scenario.json');
  fs.writeFileSync(file, JSON.stringify(scenario));
  const args = ['mitigate', file, ...measures.flatMap((m) => ['--measure', m]), '--mode', 'fast', '--rank-by', 'fta_lv_max_vdb'];
  const r = spawnSync(cli, args, { encoding: 'utf8', timeout: 300000, maxBuffer: 64 << 20 });
  fs.rmSync(dir, { recursive: true, force: true });
  if (r.status !== 0) throw new Error(`${cli} ${args.join(' ')}: exit ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

async function choose(page, sel, keys) {
  for (const id of await page.$$eval('[data-testid^="measure-"][type="checkbox"]', (els) => els.map((e) => e.dataset.testid))) {
    const box = page.locator(`[data-testid="${id}"]`);
    const want = keys.includes(id.slice('measure-'.length));
    if ((await box.isChecked()) !== want) await box.click();
  }
}

export function register(test, { sel, assert, eq, download }) {
  test('mitigation: three measures give the CLI\'s insertion loss, ranking and verdicts; IL chart, table and CSV with units; apply puts a measure in the link; desktop and phone', async ({ page, url, log }) => {
    if (!fs.existsSync(cli)) throw new Error(`missing ${cli}: scripts/e2e.sh builds it (cargo build --release --bin crossvib)`);
    await page.goto(url);
    await waitForResults(page);
    await page.locator(sel('card-mitigation')).scrollIntoViewIfNeeded();
    await choose(page, sel, MEASURES);
    const t0 = Date.now();
    await page.click(sel('mitigation-run'));
    await page.waitForFunction(() => /^(done|failed)/.test(JSON.parse(window.crossvibTest.mitigation()).state), null, { timeout: 240000 });
    const app = await mit(page);
    eq(app.state, 'done', 'study state');
    log(`three measures in ${((Date.now() - t0) / 1000).toFixed(1)} s in the browser`);
    const o = app.output;
    eq(JSON.stringify(o.measures.map((m) => m.name)), JSON.stringify(MEASURES), 'measures run');
    eq(JSON.stringify(o.measures.map((m) => m.mode)), JSON.stringify(['fast', 'fast', 'full']), 'modes');

    // The CLI on the same scenario: the same numbers (wasm and native differ in the last bits only).
    const c = native(app.scenario, MEASURES);
    eq(JSON.stringify(c.band_hz), JSON.stringify(o.band_hz), 'bands');
    let worst = 0;
    o.measures.forEach((m, i) => {
      eq(m.insertion_loss_db.length, c.measures[i].insertion_loss_db.length, `${m.name}: bands`);
      m.insertion_loss_db.forEach((v, j) => { worst = Math.max(worst, Math.abs(v - c.measures[i].insertion_loss_db[j])); });
      worst = Math.max(worst, Math.abs(m.overall_insertion_loss_db - c.measures[i].overall_insertion_loss_db));
      eq(JSON.stringify(m.criteria.map((x) => [x.met_before, x.met_after])), JSON.stringify(c.measures[i].criteria.map((x) => [x.met_before, x.met_after])), `${m.name}: verdicts`);
    });
    log(`largest |IL(app) − IL(CLI)| = ${worst.toExponential(2)} dB`);
    assert(worst < 1e-6, `IL differs from the CLI by ${worst} dB`);
    eq(JSON.stringify(o.ranking.map((r) => r.name)), JSON.stringify(c.ranking.map((r) => r.name)), 'ranking');

    // The page shows those numbers: the ranking table, and the chart's data table per band.
    for (const r of c.ranking) {
      const shown = parseFloat(await page.getAttribute(`${sel(`rank-${r.name}`)} td[data-value]`, 'data-value'));
      assert(Math.abs(shown - r.reduction) < 1e-6, `rank ${r.name}: ${shown} vs CLI ${r.reduction}`);
    }
    await page.click(`${sel('chart-mitigation-il')} details.data-table > summary`);
    await page.waitForSelector(`${sel('chart-mitigation-il')} details.data-table table`, { state: 'attached' });
    const rows = await page.$$eval(`${sel('chart-mitigation-il')} tbody tr`, (trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
    const usp = rows.filter((r) => r[0] === 'soft_usp');
    eq(usp.length, o.band_hz.length, 'soft_usp rows in the data table');
    const ci = c.measures[0].insertion_loss_db;
    usp.forEach((r, j) => {
      const v = parseFloat(r[3].replace('−', '-'));
      assert(Math.abs(v - ci[j]) <= Math.max(0.06, 1e-3 * Math.abs(ci[j])), `band ${r[2]}: table ${r[3]} vs CLI ${ci[j]}`);
    });
    assert((await page.$$(`${sel('mitigation-metrics')} tbody tr`)).length >= 5, 'metrics table');
    assert((await page.$$(`${sel('mitigation-criteria')} tbody tr`)).length >= 1, 'criteria table');
    assert(/exceeded|met/.test(await page.textContent(sel('mitigation-criteria'))), 'verdicts in words');

    // CSV export with units.
    const csv = await download(page, 'csv-mitigation-il');
    const header = csv.text.split('\n')[0];
    assert(/band_centre_Hz/.test(header) && /insertion_loss_dB/.test(header), `csv header: ${header}`);
    eq(csv.text.trim().split('\n').filter((l) => l.startsWith('ubm,')).length, o.band_hz.length, 'ubm rows in the CSV');

    fs.mkdirSync(path.join(here, 'screenshots-tmp'), { recursive: true });
    await page.locator(sel('card-mitigation')).screenshot({ path: path.join(here, 'screenshots-tmp', 'mitigation-1280.png') });

    // Phone: the card fits (its tables scroll inside their wrappers).
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(300);
    const [sw, iw] = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
    assert(sw <= iw, `page is ${sw}px wide in a ${iw}px viewport`);
    await page.locator(sel('card-mitigation')).screenshot({ path: path.join(here, 'screenshots-tmp', 'mitigation-390.png') });
    await page.setViewportSize({ width: 1280, height: 800 });

    // Apply the best measure: its fields enter the scenario and so the share link.
    const before = await page.evaluate(() => location.hash);
    await page.click(sel(`apply-${o.ranking[0].name}`));
    await page.waitForFunction((h) => location.hash !== h, before, { timeout: 10000 });
    await waitForResults(page, 120000);
  });

  test('mitigation: the chosen measures, an edited value, the mode and the metric travel in the share link; a damaged part is refused', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    await page.locator(sel('card-mitigation')).scrollIntoViewIfNeeded();
    assert(!(await page.evaluate(() => location.hash)).includes('~m'), 'the defaults add no part to the link');
    await choose(page, sel, ['ubm', 'resilient_baseplate', 'moveable_point', 'lighter_unsprung']);
    for (const [id, v] of [['measure-ubm-stiffness_n_per_m3', '3.5e7'], ['measure-resilient_baseplate-mass_kg', '12']]) {
      const field = page.locator(sel(id));
      await field.fill(v);
      await field.press('Enter');
      await field.blur();
    }
    await page.selectOption(sel('mitigation-mode'), 'full');
    await page.selectOption(sel('mitigation-rank-by'), 'overall_insertion_loss');
    await page.waitForFunction(() => /~m1\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/.test(location.hash), null, { timeout: 10000 });
    const link = await page.evaluate(() => location.href);

    // Opened afresh: the card shows the linked choice, and nothing runs by itself.
    await page.goto('about:blank');
    await page.goto(link);
    await waitForResults(page);
    for (const k of ['soft_usp', 'ubm', 'soft_rail_pads', 'resilient_baseplate', 'moveable_point', 'speed_limit', 'lighter_unsprung']) {
      eq(await page.isChecked(sel(`measure-${k}`)), ['ubm', 'resilient_baseplate', 'moveable_point', 'lighter_unsprung'].includes(k), `${k} chosen`);
    }
    eq(await page.inputValue(sel('measure-ubm-stiffness_n_per_m3')), '3.5e7', 'edited value');
    eq(await page.inputValue(sel('measure-resilient_baseplate-mass_kg')), '12', 'edited baseplate mass');
    eq(await page.inputValue(sel('measure-resilient_baseplate-lower_pad_stiffness_n_per_m')), '20e6', 'unedited baseplate pad');
    eq(await page.inputValue(sel('measure-ubm-loss_factor')), '0.15', 'unedited value');
    eq(await page.inputValue(sel('mitigation-mode')), 'full', 'mode');
    eq(await page.inputValue(sel('mitigation-rank-by')), 'overall_insertion_loss', 'rank metric');
    assert(await page.isVisible(sel('mitigation-from-link')), 'the card says the choice came with the link');
    eq((await mit(page)).state, 'idle', 'the study is not run by itself');
    eq(await page.evaluate(() => location.href), link, 'the link is kept as opened');

    // One changed character in the mitigation part: refused with a reason, the scenario kept.
    const i = link.lastIndexOf('~m1.') + 8;
    const bad = link.slice(0, i) + (link[i] === 'A' ? 'B' : 'A') + link.slice(i + 1);
    await page.goto('about:blank');
    await page.goto(bad);
    await page.waitForSelector(sel('banner-text'));
    const text = await page.textContent(sel('banner-text'));
    assert(/could not be opened/.test(text) && /mitigation study is damaged/.test(text), `banner: ${text}`);
    eq(await page.isChecked(sel('measure-soft_usp')), true, 'the card keeps its defaults');
  });
}
