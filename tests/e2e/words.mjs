// Browser tests of issue 28 (the app's words and plots), registered by run.mjs; every test runs at
// 1280×800 and at 390×844. Names start with "words:" (scripts/e2e.sh words: runs them alone).
import zlib from 'node:zlib';
import { waitForResults } from './lib.mjs';

const VIEWPORTS = [['desktop', { width: 1280, height: 800 }], ['phone', { width: 390, height: 844 }]];

/** A share link (format s2) with these changes to the reference preset, built by hand. */
function link(changes) {
  const b64 = zlib.deflateRawSync(Buffer.from(JSON.stringify(changes))).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  const body = `s2.reference.${b64}`;
  return `${body}.${(zlib.crc32(body) >>> 0).toString(16).padStart(8, '0')}`;
}

export function register(test, { sel, assert, eq, download }) {
  const both = (name, fn, opts) => test(`words: ${name}`, async (ctx) => {
    for (const [size, viewport] of VIEWPORTS) {
      await ctx.page.setViewportSize(viewport);
      try { await fn({ ...ctx, size }); } catch (e) { e.message = `[${size}] ${e.message}`; throw e; }
    }
  }, opts);

  both('the verdict summary comes first: one line per standard, in words, with one margin unit each', async ({ page, url, size }) => {
    await page.goto(url);
    await waitForResults(page);
    const summary = page.locator(sel('verdict-summary'));
    await summary.waitFor();
    // Above the stage cards and the Assessment card; on a desktop inside the first screen.
    const top = (await summary.boundingBox()).y + await page.evaluate(() => window.scrollY);
    const card = await page.evaluate(() => document.querySelector('[data-testid="card-assessment"]').getBoundingClientRect().top + window.scrollY);
    assert(top < card, `summary at ${top}, card at ${card}`);
    if (size === 'desktop') assert(top < 800, `summary at ${top} px`);
    const lines = await page.$$eval(`${sel('verdict-line')}`, (ls) => ls.map((l) => ({ state: l.dataset.state, text: l.textContent })));
    const standards = await page.$$eval('[data-testid="assessment-criteria"] tbody tr td:first-child', (tds) => [...new Set(tds.map((t) => t.textContent))]);
    eq(lines.length, standards.length, 'one line per standard');
    // The reference case exceeds FTA category 2: not met, in dB; the others in per cent of the limit.
    const fta = lines.find((l) => /^FTA 2018/.test(l.text));
    assert(fta && fta.state === 'not-met' && /not met/.test(fta.text) && /\d dB above the limit/.test(fta.text), `FTA: ${fta && fta.text}`);
    for (const l of lines.filter((l) => !/^FTA/.test(l.text))) assert(/% of the limit|not applicable/.test(l.text) && !/dB (above|below)/.test(l.text), `margin unit: ${l.text}`);
    assert(lines.every((l) => !/limit ÷ value|NOT met|: met\b/.test(l.text)), 'no identifiers or mixed verdicts');
    assert(/free field/.test(await page.textContent(sel('verdict-where'))), 'where it is evaluated');
    // Sentences a resident reads: a capital letter, a full stop.
    assert(lines.every((l) => /[A-Z][^.]+\./.test(l.text)), 'sentences');
    // The link scrolls to the check's row in the Assessment card (the fragment keeps the scenario).
    const hash = await page.evaluate(() => location.hash);
    await page.locator(sel('verdict-link')).first().click();
    await page.waitForSelector('[data-testid="assessment-criteria"] tr[data-flash]');
    const inView = () => { const r = document.querySelector('[data-testid="assessment-criteria"] tr[data-flash]'); const b = r && r.getBoundingClientRect(); return !!b && b.bottom > 0 && b.top < window.innerHeight; };
    await page.waitForFunction(inView, null, { timeout: 2000 }).catch(async () => {
      throw new Error(`the row is not in view: ${await page.$eval('[data-testid="assessment-criteria"] tr[data-flash]', (r) => JSON.stringify(r.getBoundingClientRect()))}, scrollY ${await page.evaluate(() => window.scrollY)}`);
    });
    eq(await page.evaluate(() => location.hash), hash, 'fragment unchanged');
    // No night passages: DIN's night check is not applicable (not "met" beside a ratio below one).
    await page.click(sel('group-assessment') + ' > summary');
    await page.fill(sel('field-assessment.passages_night'), '0');
    await page.press(sel('field-assessment.passages_night'), 'Enter');
    await waitForResults(page);
    const rows = await page.$$eval('[data-testid="assessment-criteria"] tbody tr', (rs) => rs.map((r) => ({ state: r.dataset.state, text: r.textContent })));
    const night = rows.find((r) => /DIN 4150-2/.test(r.text) && /night/.test(r.text));
    assert(night && night.state === 'na' && /not applicable/.test(night.text) && !/% of the limit/.test(night.text), `night row: ${night && night.text}`);
    // On a phone no verdict is cut: every criteria cell fits the screen.
    if (size === 'phone') {
      const cut = await page.$$eval('[data-testid="assessment-criteria"] td', (tds) => tds.filter((t) => t.getBoundingClientRect().right > window.innerWidth + 1).length);
      eq(cut, 0, 'criteria cells beyond the screen');
    }
  });

  both('the time-history chart draws the signal solid with the limits that fit', async ({ page, url, size }) => {
    await page.goto(url);
    await waitForResults(page);
    const canvas = page.locator(sel('canvas-assessment-history'));
    await canvas.scrollIntoViewIfNeeded();
    const box = await canvas.boundingBox();
    assert(box.height >= 260, `chart height ${box.height}`);
    // The series of the chart: the velocity, its running RMS, KB_F and the two limits (both within
    // 1.5 × the signal in the reference case, so drawn, not named as above the plot).
    const csv = (await download(page, 'csv-assessment-history')).text;
    for (const s of ['velocity v(t)', '1 s running RMS velocity (FTA)', 'KB_F(t), 0.125 s (DIN 4150-2)', 'FTA limit 72 VdB as RMS velocity', 'DIN A_u by day']) assert(csv.includes(s), `series ${s}`);
    assert(!csv.includes('▲'), 'no limit above the plot in the reference case');
  });

  both('a link whose scenario cannot run opens for repair, the field named in words and marked', async ({ page, url }) => {
    // 16 samples 10 ns apart (issue 14): intact link, refused by the memory budget.
    const time = Array.from({ length: 16 }, (_, i) => i * 1e-8);
    await page.goto(`${url}#${link({ speed: 30, imported_force: { time, force: Array(16).fill(50000) } })}`);
    await page.waitForSelector(sel('banner'));
    const t = await page.textContent(sel('banner-text'));
    assert(/cannot run as it is/.test(t) && /Uploaded force history: /.test(t) && /sampled every 1\.000e-8 s/.test(t) && !/imported_force/.test(t), `banner: ${t}`);
    // The link's scenario is on screen (its speed), not the defaults; nothing runs.
    eq(await page.inputValue(sel('field-speed')), '108', 'the link\'s speed (30 m/s)');
    await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]')?.dataset.status === 'invalid');
    if (!(await page.isVisible(sel('force-summary')))) await page.click('[data-testid="group-force"] > summary');
    assert(await page.isVisible(sel('force-summary')), 'the uploaded force is shown for repair');
    // Removing the offending upload repairs it: the link's scenario runs.
    await page.click(sel('force-remove'));
    await waitForResults(page, 60000);
    eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'runs once repaired');
    eq(await page.inputValue(sel('field-speed')), '108', 'the speed is still the link\'s');
  }, { allowErrors: true });

  both('an implausible upload warns beside the verdicts and offers ×1000', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    // A 300 kN half-sine over 5 ms written in kN, without the static load.
    let csv = 't,F\n';
    for (let i = 0; i < 4000; i++) { const t = i * 1e-4; csv += `${t.toFixed(4)},${t >= 0.1 && t < 0.105 ? (300 * Math.sin(Math.PI * (t - 0.1) / 0.005)).toFixed(3) : 0}\n`; }
    if (!(await page.isVisible(sel('upload-force')))) await page.click('[data-testid="group-force"] > summary');
    await page.setInputFiles(sel('upload-force'), { name: 'force.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
    await page.waitForFunction(() => /kN/.test(document.querySelector('[data-testid="force-finding"]')?.textContent || ''), null, { timeout: 60000 });
    await waitForResults(page, 60000);
    const warnings = page.locator(sel('upload-warning'));
    try {
      await page.waitForFunction(() => document.querySelectorAll('[data-testid="upload-warning"]').length === 2, null, { timeout: 60000 });
    } catch (e) {
      throw new Error(`warnings: ${await warnings.count()}, status ${await page.getAttribute(sel('run-status'), 'data-status')}, lines ${await page.locator(sel('verdict-line')).count()}`);
    }
    const inSummary = await page.textContent(`${sel('verdict-summary')} ${sel('upload-warning')}`);
    assert(/implausible/.test(inSummary) && /look like kN/.test(inSummary), `summary warning: ${inSummary}`);
    assert(/look like kN/.test(await page.textContent(`${sel('card-assessment')} ${sel('upload-warning')}`)), 'card warning');
    await page.locator(`${sel('verdict-summary')} ${sel('upload-warning-fix')}`).click();
    // ×1000 gives the dynamic force without the static load: the next fix adds P0.
    await page.waitForFunction(() => /Add the static load/.test(document.querySelector('[data-testid="verdict-summary"] [data-testid="upload-warning-fix"]')?.textContent || ''), null, { timeout: 60000 });
    await page.locator(`${sel('verdict-summary')} ${sel('upload-warning-fix')}`).click();
    await waitForResults(page, 60000);
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="upload-warning"]').length === 0);
    eq(await warnings.count(), 0, 'warnings after the fix');
  });

  both('methods and inputs of the uncertainty panel read as words', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    await page.click('[data-testid="uncertainty"] > summary');
    const options = await page.$$eval('[data-testid="uncertainty"] select option', (os) => os.map((o) => o.textContent));
    assert(options.includes('Sobol indices') && options.includes('Morris screening') && !options.includes('sobol'), `options: ${options.join(' | ')}`);
    const rows = await page.$$eval('[data-testid^="unc-row-"] .unc-name', (ls) => ls.map((l) => l.textContent));
    assert(rows.length > 0 && rows.every((r) => !/[a-z]+\.[a-z_]+|\[\d\]/.test(r)), `rows: ${rows.join(' | ')}`);
  });
}
