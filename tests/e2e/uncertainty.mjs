// Browser tests of the uncertainty panel (src/web/uncertainty_view.rs), registered by run.mjs:
// the pool of workers gives the CLI's numbers for the same study and seed, Cancel, the study in
// the share link, and the comparison as distributions.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { waitForResults, openDataTable } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const cli = path.join(repo, 'target/release/crossvib');

/** The panel's state from its test hook. */
export const unc = (page) => page.evaluate(() => JSON.parse(window.crossvibTest.uncertainty()));

/** Opens the panel and keeps only the inputs in `keep` (row test ids) switched on. */
export async function setupStudy(page, { keep, samples, seed, method = 'lhs', workers }) {
  await page.click('[data-testid="uncertainty"] > summary');
  const ids = await page.$$eval('[data-testid^="unc-on-"]', (els) => els.map((e) => e.dataset.testid));
  for (const id of ids) {
    const box = page.locator(`[data-testid="${id}"]`);
    if (await box.isDisabled()) continue;
    const want = keep.includes(id.slice('unc-on-'.length));
    if ((await box.isChecked()) !== want) await box.click();
  }
  const fill = async (id, v) => { await page.fill(`[data-testid="${id}"]`, String(v)); await page.press(`[data-testid="${id}"]`, 'Enter'); };
  await fill('unc-samples', samples);
  await fill('unc-seed', seed);
  if (workers) await fill('unc-workers', workers);
  await page.selectOption('[data-testid="unc-method"]', method);
}

export async function runStudy(page, timeout = 120000) {
  await page.click('[data-testid="unc-run"]');
  // Polled every 250 ms, not every frame: the hook serializes every sample so far, and at 60 calls
  // a second that took the page's thread a core's share beside the pool (bench-uncertainty.mjs).
  await page.waitForFunction(() => JSON.parse(window.crossvibTest.uncertainty()).state === 'done', null, { timeout, polling: 250 });
  return unc(page);
}

/** `crossvib uncertainty` on `scenario` with the study of `out` (its inputs, samples, seed, method). */
function native(out) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'crossvib-unc-'));
  const file = path.join(dir, 'scenario.json');
  fs.writeFileSync(file, JSON.stringify(out.scenario));
  const vary = out.study.inputs.flatMap((i) => {
    const d = i.distribution;
    const text = d.kind === 'uniform' ? `uniform:${d.low}:${d.high}` : d.kind === 'normal' ? `normal:${d.mean}:${d.sd}`
      : d.kind === 'lognormal' ? `lognormal:${d.median}:${d.factor}` : `choice:${d.values.join(',')}`;
    return ['--vary', `${i.path}=${text}`];
  });
  const args = ['uncertainty', file, ...vary, '--samples', String(out.study.samples), '--seed', String(out.study.seed), '--method', out.study.method, '--threads', '2'];
  const r = spawnSync(cli, args, { encoding: 'utf8', timeout: 300000, maxBuffer: 256 << 20 });
  fs.rmSync(dir, { recursive: true, force: true });
  if (r.status !== 0) throw new Error(`${cli} ${args.join(' ')}: exit ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

/** The largest |a − b| over two lists of optional numbers (null must meet null). */
function maxDiff(a, b, what) {
  if (a.length !== b.length) throw new Error(`${what}: ${a.length} vs ${b.length} values`);
  let m = 0;
  a.forEach((x, i) => {
    if ((x === null) !== (b[i] === null)) throw new Error(`${what}[${i}]: ${x} vs ${b[i]}`);
    if (x !== null) m = Math.max(m, Math.abs(x - b[i]));
  });
  return m;
}

export function register(test, { sel, assert, eq, download }) {
  test('uncertainty: a geometry-only study on the worker pool gives the CLI\'s P5/P50/P95 for the same seed', async ({ page, url, log }) => {
    if (!fs.existsSync(cli)) throw new Error(`missing ${cli}: scripts/e2e.sh builds it (cargo build --release --bin crossvib)`);
    await page.goto(url);
    await waitForResults(page);
    await setupStudy(page, { keep: ['wheel-lateral_offset', 'crossing-geometry-nose_tip_lowering'], samples: 8, seed: 7, method: 'lhs', workers: 2 });
    const s = await runStudy(page);
    eq(s.total, 8, 'runs');
    eq(await page.getAttribute(sel('unc-progress'), 'aria-valuenow'), '8', 'aria-valuenow when done');
    eq(await page.getAttribute(sel('unc-progress'), 'aria-valuemax'), '8', 'aria-valuemax');
    assert(/8 runs in [\d.]+ s on 2 worker/.test(await page.textContent(sel('unc-status'))), await page.textContent(sel('unc-status')));
    // Both workers ran, and each served the ground transfer from its cache after its first run.
    const byWorker = {};
    for (const r of s.runs) (byWorker[r.worker] ||= []).push(r);
    eq(Object.keys(byWorker).length, 2, 'workers used');
    for (const [w, runs] of Object.entries(byWorker)) {
      runs.slice(1).forEach((r) => assert(r.cached.includes('ground_transfer') && r.cached.includes('receptance') && !r.cached.includes('geometry'), `worker ${w}, run ${r.index}: cached ${r.cached}`));
    }
    // The JSON export is the CLI's schema; the CLI on the same scenario and study gives the same numbers.
    const json = JSON.parse((await download(page, 'unc-json')).text);
    eq(json.schema, 'crossvib-uncertainty/1', 'exported schema');
    const app = s.outputs[0];
    const bands = (o) => JSON.stringify(['p5', 'p50', 'p95', 'mean'].map((p) => o.ground_bands[p]));
    eq(bands(json), bands(app), 'export = panel');
    const cliOut = native(app);
    eq(JSON.stringify(cliOut.study.inputs.map((i) => [i.path, i.distribution.kind, i.distribution.low, i.distribution.high])), JSON.stringify(app.study.inputs.map((i) => [i.path, i.distribution.kind, i.distribution.low, i.distribution.high])), 'study inputs');
    eq([cliOut.study.samples, cliOut.study.seed, cliOut.study.method].join(), [app.study.samples, app.study.seed, app.study.method].join(), 'study budget');
    eq(JSON.stringify(cliOut.band_hz), JSON.stringify(app.band_hz), 'bands');
    // The draws are the same to the last bit (same generator, same quantile functions).
    const sorted = (o) => JSON.stringify(Object.keys(o).sort().map((k) => [k, o[k]]));
    cliOut.samples.forEach((c, i) => eq(sorted(c.inputs), sorted(app.samples[i].inputs), `inputs of run ${i}`));
    let worst = 0;
    for (const p of ['p5', 'p50', 'p95', 'mean']) worst = Math.max(worst, maxDiff(app.ground_bands[p], cliOut.ground_bands[p], `ground_bands.${p}`));
    for (const k of ['overall_level_db', 'peak_force_n', 'highest_band[1]']) {
      for (const p of ['p5', 'p50', 'p95']) {
        const [a, b] = [app.key_numbers[k][p], cliOut.key_numbers[k][p]];
        const rel = k === 'peak_force_n' ? Math.abs(a - b) / Math.abs(b) * 100 : Math.abs(a - b);
        worst = Math.max(worst, rel);
      }
    }
    for (const q of ['force_bands', 'roughness_bands']) {
      assert(app[q].p50.length > 10, `${q}: ${app[q].p50.length} bands`);
      for (const p of ['p5', 'p50', 'p95', 'mean']) worst = Math.max(worst, maxDiff(app[q][p], cliOut[q][p], `${q}.${p}`));
    }
    eq(JSON.stringify(app.roughness_flagged_runs), JSON.stringify(cliOut.roughness_flagged_runs), 'flagged roughness bands');
    // The form said what Run would run; every assessment metric and each criterion's P(not met)
    // are the CLI's, and the panel's tables show them.
    assert(/This will run 8 chains: lhs: 8 runs/.test(await page.textContent(sel('unc-plan'))), await page.textContent(sel('unc-plan')));
    eq(app.plan.runs, 8, 'plan in the output');
    eq(JSON.stringify(app.metrics.map((m) => m.key)), JSON.stringify(cliOut.metrics.map((m) => m.key)), 'metrics');
    for (const [i, m] of app.metrics.entries()) {
      for (const p of ['p5', 'p50', 'p95']) {
        const [a, b] = [m[p], cliOut.metrics[i][p]];
        assert(a === b || Math.abs(a - b) <= 1e-9 * Math.abs(b), `${m.key}.${p}: ${a} vs ${b}`);
      }
    }
    eq(JSON.stringify(app.criteria.map((c) => [c.standard, c.runs, c.not_met])), JSON.stringify(cliOut.criteria.map((c) => [c.standard, c.runs, c.not_met])), 'criteria');
    eq(await page.locator(`${sel('unc-metrics')} tbody tr`).count(), app.metrics.length, 'metrics table rows');
    eq(await page.locator(`${sel('unc-criteria')} tbody tr`).count(), app.criteria.length, 'criteria table rows');
    const critCsv = (await download(page, 'unc-criteria-csv')).text.trim().split('\n');
    eq(critCsv.length, app.criteria.length + 1, 'criteria CSV rows');
    log(`largest browser-vs-CLI difference: ${worst.toExponential(2)} dB (or % of the force)`);
    // The force and roughness charts draw the bands, and their CSV has every percentile per band.
    for (const [id, unit, centres, spread] of [['uncertainty-force', 'force_level_dB_re_1_N', 'force_band_hz', 'force_bands'], ['uncertainty-roughness', 'roughness_dB_re_1um', 'roughness_band_m', 'roughness_bands']]) {
      assert(!(await page.getAttribute(sel(`chart-${id}`), 'class')).includes('empty'), `${id} has no data`);
      const csv = (await download(page, `csv-${id}`)).text;
      const lines = csv.trim().split('\n');
      assert(lines[0].endsWith(`,${unit}`), `${id} CSV header: ${lines[0]}`);
      for (const p of ['P5', 'P50', 'P95']) {
        // One row per band, in the output's order (a P50 left empty where a flagged band is drawn dotted).
        const rows = lines.filter((l) => l.split(',')[1] === p);
        eq(rows.length, app[centres].length, `${id} CSV ${p} rows`);
        let filled = 0;
        rows.forEach((r, k) => {
          const cell = r.split(',').at(-1);
          if (cell === '' && p === 'P50') return;
          filled += 1;
          const want = app[spread][p.toLowerCase()][k];
          assert(want !== null && Math.abs(Number(cell) - want) < 1e-9, `${id} CSV ${p} band ${k}: ${cell} vs ${want}`);
        });
        assert(filled > app[centres].length / 2, `${id} CSV ${p}: ${filled} values`);
      }
      assert(csv.includes('base scenario, one run'), `${id}: the current scenario's run as a reference`);
      await openDataTable(page, sel(`chart-${id}`));
      eq(await page.locator(`${sel(`chart-${id}`)} .data-table tbody tr`).count() > 3 * app[centres].length - 1, true, `${id} data table rows`);
    }
    // WASM and native run the same code on the same draws; only the platforms' sin/cos/exp may differ
    // in the last bit, which the chain carries to ~6e-12 dB (measured); the tolerance is 10x that.
    assert(worst < 1e-10, `browser and CLI differ by ${worst}`);
  });

  test('uncertainty: Cancel stops handing out runs; the progress bar counts the runs', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    await setupStudy(page, { keep: ['wheel-lateral_offset', 'speed', 'soil-0--shear_wave_speed'], samples: 40, seed: 3, method: 'lhs', workers: 1 });
    await page.click(sel('unc-run'));
    await page.waitForFunction(() => JSON.parse(window.crossvibTest.uncertainty()).done >= 2, null, { timeout: 60000 });
    const now = Number(await page.getAttribute(sel('unc-progress'), 'aria-valuenow'));
    assert(now >= 1 && now < 40, `aria-valuenow while running: ${now}`);
    await page.click(sel('unc-cancel'));
    const at = (await unc(page)).done;
    eq((await unc(page)).state, 'cancelled', 'state after Cancel');
    assert(/cancelled after \d+ of 40 runs/.test(await page.textContent(sel('unc-status'))), await page.textContent(sel('unc-status')));
    await page.waitForTimeout(2500);
    const later = (await unc(page)).done;
    assert(later <= at + 1, `runs went on after Cancel: ${at} → ${later}`);
    eq(await page.isEnabled(sel('unc-run')), true, 'Run enabled again');
  });

  test('uncertainty: the study travels in the share link; a damaged study part is refused with a reason', async ({ page, url, context }) => {
    await page.goto(url);
    await waitForResults(page);
    await setupStudy(page, { keep: ['wheel-lateral_offset'], samples: 3, seed: 11, method: 'lhs', workers: 1 });
    const first = await runStudy(page);
    const hash = await page.evaluate(() => location.hash);
    assert(/^#s2\.reference\.[0-9a-f]{8}~u1\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/.test(hash), `hash ${hash}`);
    // A fresh page from the link: the panel is open with the study, and runs it to the same numbers.
    const other = await context.newPage();
    await other.goto(`${url}${hash}`);
    await waitForResults(other);
    assert(await other.$eval(sel('uncertainty'), (d) => d.open), 'the panel opens for a link with a study');
    eq(await other.inputValue(sel('unc-samples')), '3', 'samples from the link');
    eq(await other.inputValue(sel('unc-seed')), '11', 'seed from the link');
    eq(await other.isChecked(sel('unc-on-speed')), false, 'speed not varied');
    assert(/This link holds an uncertainty study/.test(await other.textContent(sel('unc-status'))), 'says the study came from the link');
    const again = await runStudy(other);
    eq(JSON.stringify(again.outputs[0].ground_bands.p50), JSON.stringify(first.outputs[0].ground_bands.p50), 'same study, same numbers');
    // One character of the study part changed: the link is refused, the default scenario shown.
    const i = hash.indexOf('~u1.') + 8;
    const bad = hash.slice(0, i) + (hash[i] === 'A' ? 'B' : 'A') + hash.slice(i + 1);
    const third = await context.newPage();
    await third.goto(`${url}${bad}`);
    await third.waitForSelector(sel('banner'));
    const t = await third.textContent(sel('banner-text'));
    assert(/uncertainty study is damaged/.test(t), `banner: ${t}`);
    // A link without a study (every older link) still opens without a message.
    const fourth = await context.newPage();
    await fourth.goto(`${url}#s1.reference.q1YqSk1OzSxLLVKyqlZKySwuScxLTlWyMjLQM6jVUSouSE1NAfLM9cyRgUUtAA`);
    await waitForResults(fourth);
    eq(await fourth.inputValue('[data-testid="field-speed"]'), '100', 'format-1 link speed');
    eq(await fourth.$(sel('banner')), null, 'no banner for an old link');
  }, { allowErrors: true });

  test('uncertainty: compare as distributions draws two sets of bands and says where they are apart', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    await setupStudy(page, { keep: ['wheel-lateral_offset'], samples: 6, seed: 2, method: 'lhs', workers: 2 });
    await page.selectOption(sel('unc-compare'), 'speed-160');
    const s = await runStudy(page, 180000);
    eq(s.outputs.length, 2, 'two studies');
    eq(s.total, 12, 'runs of both');
    assert(s.outputs[1].scenario.speed > 44 && s.outputs[0].scenario.speed < 23, 'the second study runs on the 160 km/h preset');
    const text = await page.textContent(sel('unc-separation'));
    assert(/P5–P95 bands are apart in \d+ of \d+ bands/.test(text), text);
    const csv = (await download(page, 'csv-uncertainty-bands')).text;
    assert(csv.includes('160 km/h') && csv.includes(',P50,'), csv.slice(0, 300));
    // The sensitivity chart says why there is no ranking for a plain Latin hypercube.
    assert(/No ranking|Ranking/.test(await page.getAttribute(sel('canvas-uncertainty-sensitivity'), 'aria-label')), 'sensitivity chart label');
  });
}
