// Browser tests of issue 28 (the app's words and plots), registered by run.mjs; every test runs at
// 1280×800 and at 390×844. Names start with "words:" (scripts/e2e.sh words: runs them alone).
import zlib from 'node:zlib';
import { waitForResults } from './lib.mjs';

const VIEWPORTS = [['desktop', { width: 1280, height: 800 }], ['phone', { width: 390, height: 844 }]];

/** A test that runs `fn` at 1280×800 and then at 390×844 (its name prefixed, a failure says where). */
export function bothSizes(test, prefix) {
  return (name, fn, opts) => test(`${prefix}: ${name}`, async (ctx) => {
    for (const [size, viewport] of VIEWPORTS) {
      await ctx.page.setViewportSize(viewport);
      try { await fn({ ...ctx, size }); } catch (e) { e.message = `[${size}] ${e.message}`; throw e; }
    }
  }, opts);
}

/** A share link (format s2) with these changes to the reference preset, built by hand. */
function link(changes) {
  const b64 = zlib.deflateRawSync(Buffer.from(JSON.stringify(changes))).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  const body = `s2.reference.${b64}`;
  return `${body}.${(zlib.crc32(body) >>> 0).toString(16).padStart(8, '0')}`;
}

/** A digest of the time-history chart's pixels (to see that it was redrawn). */
async function canvasPixels(page) {
  return page.$eval('[data-testid="canvas-assessment-history"]', (c) => c.toDataURL().length + ':' + c.toDataURL().slice(-200));
}

export function register(test, { sel, assert, eq, download }) {
  const both = bothSizes(test, 'words');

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

  both('the map: sibling metrics without a new map, receivers as the CSV counts them, a legend of what is drawn, touch words', async ({ page, url, size }) => {
    await page.goto(url);
    await waitForResults(page);
    const events = (name) => page.evaluate((n) => window.crossvibTest.state().events.filter((e) => e[0] === n).length, name);
    await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 90000 });
    // The status counts the receivers as the CSV has them (one row each).
    const status = await page.textContent(sel('map-status'));
    const m = /(\d+) receivers \((\d+) along × (\d+) across the track\)/.exec(status);
    assert(m && +m[1] === m[2] * m[3], `status: ${status}`);
    const rows = (await download(page, 'csv-map')).text.trim().split('\n').length - 1;
    eq(rows, +m[1], 'CSV rows = receivers in the status');
    // L_V, then L_A: the second comes with the first (the same running RMS), no new map.
    const n0 = await events('map:1:2');
    await page.selectOption(sel('map-band'), 'metric:fta_lv_max_vdb');
    await page.waitForFunction((n) => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length > n, n0, { timeout: 90000 });
    const n1 = await events('map:1:2');
    const s0 = await events('map:sibling');
    await page.selectOption(sel('map-band'), 'metric:fta_ground_borne_noise_dba');
    await page.waitForFunction(() => /L_A/.test(document.querySelector('[data-testid="canvas-map"]').getAttribute('aria-label')), null, { timeout: 5000 });
    await page.waitForTimeout(300);
    eq(await events('map:1:2'), n1, 'no new map for L_A after L_V');
    eq(await events('map:sibling'), s0 + 1, 'shown from the sibling grid');
    assert(/dBA/.test(await page.textContent(sel('map-at-receiver'))), 'L_A in dBA');
    const la = +(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
    const metricRows = await page.$$eval('[data-testid="assessment-metrics"] tbody tr', (rs) => rs.map((r) => [r.querySelector('th')?.textContent || '', r.querySelector('td')?.textContent || '']));
    const single = parseFloat(metricRows.find((r) => /Ground-borne noise estimate/.test(r[0]))[1].replace('−', '-'));
    assert(Math.abs(la - single) <= 0.06, `map L_A at the receiver ${la} vs the assessment's ${single}`);
    // PPV: the legend names the criterion only when its contour lies on the map.
    await page.selectOption(sel('map-band'), 'metric:ppv_mm_per_s');
    await page.waitForFunction((n) => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length > n, n1, { timeout: 90000 });
    await page.waitForFunction(() => /PPV|Peak particle/.test(document.querySelector('[data-testid="canvas-map"]').getAttribute('aria-label')));
    const legend = (await page.getAttribute(sel('canvas-map'), 'data-legend')).split(',');
    const met = await page.textContent(sel('map-met'));
    const limit = parseFloat(/([\d.]+) mm\/s met/.exec(met)[1]);
    const values = await page.$$eval(`${sel('map-table')} tbody tr`, (rs) => rs.flatMap((r) => [...r.cells].slice(1).map((c) => parseFloat(c.textContent))).filter((v) => Number.isFinite(v)));
    const crosses = Math.min(...values) < limit && Math.max(...values) > limit;
    eq(legend.includes('criterion'), crosses, `criterion in the legend [${legend}] (limit ${limit}, values ${Math.min(...values)}–${Math.max(...values)})`);
    assert(legend.includes('receiver'), `legend ${legend}`);
    // A finger: the hint says tap, not Enter.
    if (size === 'phone') {
      const cdp = await page.context().newCDPSession(page);
      await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 5 });
      try {
        await page.focus(sel('canvas-map'));
        const hint = await page.textContent(sel('map-hover'));
        assert(/tap to move the receiver here/.test(hint) && !/Enter/.test(hint), `hint: ${hint}`);
        // Leaving the map: the idle hint in a finger's words too.
        await page.$eval(sel('canvas-map'), (c) => c.blur());
        assert(/^Tap the map/.test(await page.textContent(sel('map-hover'))), `idle hint: ${await page.textContent(sel('map-hover'))}`);
      } finally {
        await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: false });
      }
    }
  });

  test('words: touch targets on the phone are at least 24 × 24 px (WCAG 2.2 SC 2.5.8)', async ({ page, url }) => {
    await page.setViewportSize({ width: 390, height: 844 });
    await page.goto(url);
    await waitForResults(page);
    await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 90000 });
    // Every disclosure open, so that every control is laid out.
    await page.evaluate(() => document.querySelectorAll('details').forEach((d) => { d.open = true; }));
    await page.waitForTimeout(500);
    const small = await page.evaluate(() => {
      const q = 'button, select, input, textarea, summary, a[href], label.file.button, [role=button], [tabindex]:not([tabindex="-1"])';
      const visible = (e) => { const r = e.getBoundingClientRect(); const s = getComputedStyle(e); return r.width > 0 && r.height > 0 && s.visibility !== 'hidden' && s.display !== 'none'; };
      const targets = [...document.querySelectorAll(q)].filter((e) => visible(e)
        // A file input inside its label button: the label is the target.
        && !(e.matches('input') && e.closest('label.file.button'))
        && e.type !== 'hidden'
        // The SC's inline exception: a link within a sentence.
        && !(e.matches('a') && getComputedStyle(e).display === 'inline'));
      const rects = targets.map((e) => e.getBoundingClientRect());
      const out = [];
      targets.forEach((e, i) => {
        const r = rects[i];
        if (r.width >= 24 - 0.01 && r.height >= 24 - 0.01) return;
        // The SC's spacing exception: a 24 px circle on the target's centre meets no other target.
        const cx = r.left + r.width / 2, cy = r.top + r.height / 2;
        const clear = rects.every((o, j) => j === i || Math.hypot(Math.max(o.left - cx, 0, cx - o.right), Math.max(o.top - cy, 0, cy - o.bottom)) >= 12);
        if (!clear) out.push(`${e.tagName.toLowerCase()}${e.dataset.testid ? `[${e.dataset.testid}]` : ''} "${(e.textContent || e.value || '').trim().slice(0, 24)}" ${r.width.toFixed(0)}×${r.height.toFixed(0)}`);
      });
      return { n: targets.length, out };
    });
    assert(small.n > 100, `only ${small.n} targets found`);
    assert(small.out.length === 0, `${small.out.length} of ${small.n} targets under 24 px: ${small.out.slice(0, 20).join('; ')}`);
  });

  both('the model and validation pages show formulas as math and no source names', async ({ page, url }) => {
    for (const doc of ['model', 'validation']) {
      await page.goto(`${url}?doc=${doc}`);
      await page.waitForSelector('main.doc h1');
      const n = await page.$$eval('main.doc math', (m) => m.length);
      assert(n >= 10, `${doc}: ${n} formulas`);
      // Chromium lays MathML out: a superscript sits above its base's baseline.
      const raised = await page.$eval('main.doc math msup', (m) => m.children[1].getBoundingClientRect().top < m.children[0].getBoundingClientRect().top);
      assert(raised, `${doc}: the superscript is not raised`);
      const prose = await page.$eval('main.doc', (m) => { const c = m.cloneNode(true); c.querySelectorAll('pre, code').forEach((e) => e.remove()); return c.textContent; });
      for (const raw of ['^{', '_{', 'src/', '::']) assert(!prose.includes(raw), `${doc}: "${raw}" on the page: …${prose.slice(Math.max(0, prose.indexOf(raw) - 60), prose.indexOf(raw) + 40)}…`);
    }
  });

  both('the time-history chart zooms to the peak and back', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    const zoom = page.locator(sel('history-zoom'));
    await zoom.scrollIntoViewIfNeeded();
    const range = async () => {
      // The velocity's rows: scenario,velocity v(t),t_s,mm_per_s.
      const rows = (await download(page, 'csv-assessment-history')).text.trim().split('\n').filter((r) => r.includes(',velocity v(t),'));
      const t = rows.map((r) => parseFloat(r.split(',').at(-2))).filter((v) => Number.isFinite(v));
      return [Math.min(...t), Math.max(...t), t.length];
    };
    const before = await canvasPixels(page);
    const [a0, b0, n0] = await range();
    eq(await page.getAttribute(sel('history-zoom-0'), 'aria-pressed'), 'true', 'the passage by default');
    await page.click(sel('history-zoom-2'));
    await page.waitForFunction(() => document.querySelector('[data-testid="history-zoom-2"]').getAttribute('aria-pressed') === 'true');
    const [a, b, n] = await range();
    assert(b - a < 0.3 && n < n0 && a >= a0 - 0.01 && b <= b0 + 0.01, `0.2 s window: ${a}…${b} (${n} rows; passage ${a0}…${b0}, ${n0} rows)`);
    assert((await canvasPixels(page)) !== before, 'the chart is redrawn');
    // The box of each zoom button is a touch target on the phone.
    for (const box of await page.$$eval('[data-testid^="history-zoom-"]', (bs) => bs.map((b) => b.getBoundingClientRect().height))) assert(box >= 24 || page.viewportSize().width > 600, `button height ${box}`);
    await page.click(sel('history-zoom-0'));
    const [c, d] = await range();
    assert(Math.abs(c - a0) < 1e-9 && Math.abs(d - b0) < 1e-9, `back to the passage: ${c}…${d}`);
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
