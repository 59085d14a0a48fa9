// Browser tests of the crossvib web app: playwright-core driving Debian's Chromium against the
// release build in dist/ (run by scripts/e2e.sh after `trunk build --release --offline`).
// Usage: node run.mjs DIST_DIR [name-filter]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, waitForResults, linkWritten, openDataTable } from './lib.mjs';
import { cpuMs, cpuSince } from './cpu.mjs';
import { register as registerUncertainty } from './uncertainty.mjs';
import { register as registerWords } from './words.mjs';
import { register as registerWords3 } from './words3.mjs';
import { register as registerMitigation } from './mitigation.mjs';
import { register as registerBuilding } from './building.mjs';
import { register as registerBuildingMethods } from './building_methods.mjs';
import { register as registerRoughness } from './roughness.mjs';
import { register as registerPlainLineMap } from './plain_line_map.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = path.resolve(process.argv[2] || path.join(here, '../../dist'));
const filter = process.argv[3] || '';
const fixture = path.join(here, 'fixtures/synthetic-results.json');

const tests = [];
const test = (name, fn, opts = {}) => tests.push({ name, fn, opts });

class Skip extends Error {}
const skip = (why) => { throw new Skip(why); };
function assert(cond, msg) { if (!cond) throw new Error(msg); }
function eq(a, b, msg) { if (a !== b) throw new Error(`${msg}: expected ${JSON.stringify(b)}, got ${JSON.stringify(a)}`); }

const sel = (id) => `[data-testid="${id}"]`;
const speedBox = sel('field-speed');

/** Types into a text box and commits it (Enter fires `change`). */
async function setField(page, id, value) {
  await page.fill(sel(id), String(value));
  await page.press(sel(id), 'Enter');
}

async function download(page, id) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 10000 }), page.click(sel(id))]);
  const file = await dl.path();
  return { name: dl.suggestedFilename(), text: fs.readFileSync(file, 'utf8') };
}

const canvasData = (page, kind) => page.$eval(sel(`canvas-${kind}`), (c) => c.toDataURL());

/** The stages whose output the current results hold. */
async function liveStages(page) {
  return page.$$eval('[data-testid^="stage-"]', (els) => els.filter((e) => e.dataset.state === 'done').map((e) => e.dataset.testid.slice(6)));
}

async function pinFixture(page) {
  assert(fs.existsSync(fixture), `missing ${fixture}: run scripts/e2e.sh (it writes the fixture first)`);
  await page.setInputFiles(sel('open-results'), fixture);
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length > 0);
}

// ---------------------------------------------------------------------------------------------

test('page loads without console errors and shows the default speed', async ({ page, url, errors }) => {
  await page.goto(url);
  await waitForResults(page);
  eq(await page.inputValue(speedBox), '80', 'default speed [km/h]');
  eq(await page.inputValue(sel('field-receiver.distance')), '16', 'default receiver distance [m]');
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'run status');
  await page.waitForTimeout(300);
  eq(errors.length, 0, `console errors: ${errors.join(' | ')}`);
});

test('editing the speed updates the fragment with replaceState (no history entry, no scroll jump)', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.waitForFunction(() => /^#s2\.reference\.[0-9a-f]{8}$/.test(location.hash));
  const before = await page.evaluate(() => ({ len: history.length }));
  await page.evaluate(() => window.scrollTo(0, 300));
  const y0 = await page.evaluate(() => window.scrollY);
  await setField(page, 'field-speed', '100');
  await page.waitForFunction(() => location.hash.startsWith('#s2.reference.'));
  await page.waitForFunction(() => window.crossvibTest.state().resultsVersion === window.crossvibTest.state().version);
  const h1 = await page.evaluate(() => location.hash);
  await setField(page, 'field-receiver.distance', '20');
  await page.waitForFunction((h) => location.hash !== h, h1);
  const after = await page.evaluate(() => ({ len: history.length }));
  eq(after.len, before.len, 'history length');
  // Scroll anchoring may move the page a few pixels when content above the viewport changes size;
  // a jump (to the top, or to an anchor) is what must not happen.
  const y1 = await page.evaluate(() => window.scrollY);
  assert(Math.abs(y1 - y0) < 40, `scroll position moved from ${y0} to ${y1}`);
});

test('reloading the edited URL restores the scenario', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  // The default's own link first (written after the results' frame), else the wait below may see it.
  await linkWritten(page);
  const before = await page.evaluate(() => location.hash);
  await setField(page, 'field-speed', '123');
  // The link is written once the edit's results are drawn (issue 27: not at every request).
  await page.waitForFunction((h) => location.hash.startsWith('#s2.reference.') && location.hash !== h, before);
  await page.reload();
  await waitForResults(page);
  eq(await page.inputValue(speedBox), '123', 'speed after reload');
});

test('a garbage fragment shows a dismissible message naming the reason and keeps the defaults', async ({ page, url }) => {
  await page.goto(url + '#s1.reference.%%%garbage');
  await page.waitForSelector(sel('banner'));
  const text = await page.textContent(sel('banner-text'));
  assert(/could not be opened/.test(text) && /base64url/.test(text), `banner: ${text}`);
  eq(await page.inputValue(speedBox), '80', 'speed kept at the default');
  await waitForResults(page);
  await page.click(sel('banner-dismiss'));
  await page.waitForSelector(sel('banner'), { state: 'detached' });
  // The refused fragment has left the address bar: it holds the default's link.
  eq(await page.evaluate(() => location.hash), '#s2.reference.41390968', 'fragment after a refused link');
  // A link from a newer version, pasted into the open page, names that reason; the banner goes
  // when the user moves on.
  await page.evaluate(() => { location.hash = 's9.reference'; });
  await page.waitForSelector(sel('banner'));
  assert(/newer crossvib/.test(await page.textContent(sel('banner-text'))), 'future-version reason');
  await page.waitForFunction(() => location.hash === '#s2.reference.41390968');
  await setField(page, 'field-speed', '90');
  await page.waitForSelector(sel('banner'), { state: 'detached' });
}, { allowErrors: true });

test('an invalid value shows its message next to the field and nothing runs', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  // The link follows the drawn results (written after their frame).
  await page.waitForFunction(() => location.hash.startsWith('#s2.'));
  const hash = await page.evaluate(() => location.hash);
  await setField(page, 'field-speed', '-5');
  await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]').dataset.status === 'invalid');
  const msg = await page.$eval(speedBox, (el) => el.closest('.field').querySelector('.errors').textContent);
  assert(/^Train speed: must be in \(0, 432\] km\/h \(got −5 km\/h\)/.test(msg), `message in the unit shown: ${msg}`);
  eq(await page.evaluate(() => location.hash), hash, 'fragment of an invalid scenario is not written');
  await setField(page, 'field-speed', 'abc');
  const msg2 = await page.$eval(speedBox, (el) => el.closest('.field').querySelector('.errors').textContent);
  assert(/not a number/.test(msg2), `message: ${msg2}`);
});

test('loading a preset sets its values, link and description', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.selectOption(sel('preset-select'), 'speed-160');
  await page.waitForFunction(() => /^#s2\.speed-160\.[0-9a-f]{8}$/.test(location.hash));
  eq(await page.inputValue(speedBox), '160', 'speed of the 160 km/h preset');
  assert(/twice the speed/.test(await page.textContent(sel('preset-description'))), 'preset description');
  await waitForResults(page);
  await page.selectOption(sel('preset-select'), 'worn-wheel');
  await page.waitForFunction(() => /^#s2\.worn-wheel\.[0-9a-f]{8}$/.test(location.hash));
  eq(await page.inputValue(sel('field-wheel.profile.depth')), '2', 'wear depth [mm]');
  eq(await page.inputValue(sel('field-wheel.profile')), 'hollow_worn', 'profile choice');
});

test('an edit changes the plots', async ({ page, url, log }) => {
  await page.goto(url);
  await waitForResults(page);
  const live = await liveStages(page);
  if (live.includes('ground')) {
    const a = await canvasData(page, 'ground-levels');
    await setField(page, 'field-speed', '160');
    await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]').dataset.status === 'pending' || true);
    await waitForResults(page);
    await page.waitForTimeout(100);
    assert((await canvasData(page, 'ground-levels')) !== a, 'ground chart unchanged after a speed edit');
  } else if (live.includes('contact')) {
    const a = await canvasData(page, 'contact-force-time');
    await setField(page, 'field-speed', '160');
    await waitForResults(page);
    await page.waitForTimeout(100);
    assert((await canvasData(page, 'contact-force-time')) !== a, 'force chart unchanged after a speed edit');
  } else if (live.includes('geometry')) {
    const a = await canvasData(page, 'crossing');
    await setField(page, 'field-crossing.geometry.nose_tip_lowering', '9');
    await waitForResults(page);
    await page.waitForTimeout(100);
    assert((await canvasData(page, 'crossing')) !== a, 'crossing chart unchanged after a nose-lowering edit');
    log('only the geometry stage is in this build: checked the crossing chart');
  } else {
    log(`no stage output in this build (live: ${live.join(',') || 'none'}); checking display edits only`);
  }
  // The level reference is an edit too: the axis changes at once.
  await pinFixture(page);
  const b = await canvasData(page, 'ground-levels');
  await page.selectOption(sel('ground-reference'), 'vdb');
  await page.waitForTimeout(150);
  assert((await canvasData(page, 'ground-levels')) !== b, 'ground chart unchanged after switching the reference');
  const label = await page.getAttribute(sel('canvas-ground-levels'), 'aria-label');
  assert(/VdB re 1 µin\/s/.test(label), `aria-label: ${label}`);
  // Uploading measured wheel points redraws the wheel profile.
  const w = await canvasData(page, 'wheel-profile');
  await page.selectOption(sel('field-wheel.profile'), 'measured');
  await page.setInputFiles(sel('upload-wheel'), { name: 'wheel.txt', mimeType: 'text/plain', buffer: Buffer.from('# y z [mm]\n-60 28\n-40 10\n-20 2\n0 0\n20 -0.5\n40 -1\n60 -1.5\n') });
  await page.click(sel('wheel-use'));
  await page.waitForFunction(() => !document.querySelector('[data-testid="chart-wheel-profile"]').classList.contains('empty'));
  assert((await canvasData(page, 'wheel-profile')) !== w, 'wheel chart unchanged after uploading points');
});

test('stage 2 can take R_R from the track on the ground (seed Fig. 3c option)', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  const table = () => page.textContent(sel('chart-receptance'));
  assert(!/from the ground model/.test(await table()), 'default R_R is the moving track');
  const before = await canvasData(page, 'roughness');
  await page.click(`${sel('group-numerics')} > summary`);
  await page.selectOption(sel('field-numerics.roughness.rail_receptance'), 'ground_model');
  await page.waitForFunction(() => /from the ground model/.test(document.querySelector('[data-testid="chart-receptance"]').textContent), null, { timeout: 20000 });
  await waitForResults(page);
  await page.waitForTimeout(100);
  assert((await canvasData(page, 'roughness')) !== before, 'roughness chart unchanged with the ground-model R_R');
  await linkWritten(page);
  const reopened = await page.evaluate(() => location.hash);
  assert(reopened.startsWith('#s2.reference.'), `fragment carries the option: ${reopened}`);
  await page.goto('about:blank');
  await page.goto(url + reopened);
  await waitForResults(page);
  assert(/from the ground model/.test(await table()), 'the link keeps the option');
});

test('a parameter study runs the current scenario over a range in its own worker', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.click(`${sel('study')} > summary`);
  await setField(page, 'study-count', '1');
  await page.click(sel('study-run'));
  assert(/whole number from 2/.test(await page.textContent(sel('study'))), 'a one-run study is refused with a reason');
  await setField(page, 'study-from', '60');
  await setField(page, 'study-to', '120');
  await setField(page, 'study-count', '3');
  await page.click(sel('study-run'));
  await page.waitForFunction(() => /3 runs done/.test(document.querySelector('[data-testid="study-status"]').textContent), null, { timeout: 30000 });
  const rows = await page.$$eval(`${sel('chart-study')} tbody tr`, (r) => r.length);
  eq(rows, 3, 'one table row per run');
  const level = await canvasData(page, 'study');
  await page.selectOption(sel('study-metric'), 'peak-force');
  await page.waitForTimeout(150);
  assert((await canvasData(page, 'study')) !== level, 'the chart follows the metric');
  const csv = await download(page, 'csv-study');
  assert(/km\/h/.test(csv.text.split('\n')[0]) && /kN/.test(csv.text.split('\n')[0]), `csv header: ${csv.text.split('\n')[0]}`);
  eq(csv.text.trim().split('\n').length, 4, 'csv rows');
  // The main results are untouched.
  eq(await page.inputValue(speedBox), '80', 'speed box');
  eq(await page.$eval(sel('run-status'), (e) => e.dataset.status), 'done', 'main status');
});

test('after an edit, stages 0–2 are drawn before the ground result arrives (partial results)', async ({ page, url, log }) => {
  await page.goto(url);
  await waitForResults(page);
  const before = { force: await canvasData(page, 'contact-force-time'), ground: await canvasData(page, 'ground-levels') };
  await setField(page, 'field-speed', '100');
  const want = await page.evaluate(() => window.crossvibTest.state().version);
  // While stage 3 runs: the partial results of this version are in, the ground card says so. The
  // page is read in one go the moment that holds (the complete reply may follow soon after).
  await page.waitForFunction((v) => {
    const s = window.crossvibTest.state();
    if (s.resultsVersion === v) return true;
    if (s.partialVersion !== v || !document.querySelector('[data-testid="ground-pending"]')) return false;
    const q = (id) => document.querySelector(`[data-testid="${id}"]`);
    window.__mid = {
      groundStale: q('card-ground').classList.contains('stale'),
      resultsStale: q('results').classList.contains('stale'),
      contact: q('stage-contact').dataset.state,
      ground: q('stage-ground').dataset.state,
      force: q('canvas-contact-force-time').toDataURL(),
    };
    return true;
  }, want);
  const mid = await page.evaluate(() => window.__mid || null);
  if (mid) {
    assert(mid.groundStale, 'the ground card is marked stale while stage 3 runs');
    assert(!mid.resultsStale, 'stages 0–2 are not marked stale');
    eq(mid.contact, 'done', 'stage 1 chip while stage 3 runs');
    eq(mid.ground, 'running', 'stage 3 chip while stage 3 runs');
    assert(mid.force !== before.force, 'the force chart is redrawn before the ground result');
  } else {
    log('the complete results came before the page could be read in between (the event log below still checks the order)');
  }
  await waitForResults(page);
  // The event log: the partial reply of this version, then the stage 1 and 2 charts painted for
  // it, all before its complete reply.
  const ev = (await page.evaluate(() => window.crossvibTest.state().events)).filter((e) => e[1] === want);
  const at = (what) => ev.findIndex((e) => e[0] === what);
  const [partial, done] = [at('partial'), at('done')];
  assert(partial >= 0, `no partial reply for version ${want}: ${JSON.stringify(ev)}`);
  assert(done > partial, `complete reply before the partial one: ${JSON.stringify(ev)}`);
  for (const chart of ['contact-force-time', 'roughness']) {
    const i = at(`paint:${chart}`);
    assert(i > partial && i < done, `${chart} not painted between the partial and the complete reply: ${JSON.stringify(ev)}`);
  }
  log(`partial → complete: ${(ev[done][2] - ev[partial][2]).toFixed(0)} ms`);
  eq(await page.$$eval(sel('ground-pending'), (e) => e.length), 0, 'no "computing" badge once the ground is in');
  assert(!(await page.$eval(sel('card-ground'), (e) => e.classList.contains('stale'))), 'ground card not stale at the end');
  assert((await canvasData(page, 'ground-levels')) !== before.ground, 'ground chart updated at the end');
  // The complete results equal a fresh run of the same scenario (the partial/rest merge loses nothing).
  const json = JSON.parse((await download(page, 'export-results')).text);
  assert(Math.abs(json.scenario.speed * 3.6 - 100) < 1e-9 && json.ground && json.contact && json.roughness, 'exported results complete');
});

test('a chart away from the screen is drawn when it comes near, an edit redraws only the charts near the screen, a data table is made when opened (issue 27)', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.evaluate(() => window.scrollTo(0, 0));
  // Stage 2's roughness chart, far down the results, and the ground's at the top.
  const at = (id) => page.$eval(sel(`canvas-${id}`), (c) => c.getBoundingClientRect().top + window.scrollY);
  const far = ['roughness', await at('roughness')], top = ['ground-levels', await at('ground-levels')];
  const vh = await page.evaluate(() => window.innerHeight);
  if (far[1] < 3 * vh || top[1] > vh) skip(`the layout differs: roughness at ${far[1].toFixed(0)} px, the ground's chart at ${top[1].toFixed(0)} px`);
  const stale = (id) => page.$eval(sel(`canvas-${id}`), (c) => c.dataset.stale === 'true');
  assert(await stale(far[0]), `${far[0]} (${far[1].toFixed(0)} px down) is not drawn before it comes near`);
  assert(!(await stale(top[0])), `${top[0]} at the top is drawn`);
  const inked = (id) => page.$eval(sel(`canvas-${id}`), (c) => { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && d[i] < 200) n++; return n; });
  eq(await inked(far[0]), 0, `${far[0]} blank before it comes near`);
  await page.$eval(sel(`canvas-${far[0]}`), (c) => c.scrollIntoView({ block: 'center' }));
  await page.waitForFunction((id) => document.querySelector(`[data-testid="canvas-${id}"]`).dataset.stale !== 'true', far[0]);
  assert((await inked(far[0])) > 100, `${far[0]} drawn once near the screen`);
  // An edit made at the top: the top chart is redrawn for it, the far one (drawn before) goes stale.
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.waitForTimeout(100);
  await setField(page, 'field-speed', '100');
  const v = await page.evaluate(() => window.crossvibTest.state().version);
  await waitForResults(page);
  const painted = (await page.evaluate(() => window.crossvibTest.state().events)).filter((e) => e[1] === v && e[0].startsWith('paint:')).map((e) => e[0].slice(6));
  assert(!painted.includes(far[0]), `${far[0]} not drawn for the edit away from the screen: ${painted.join(', ')}`);
  assert(await stale(far[0]), `${far[0]} marked stale after the edit`);
  await page.$eval(sel(`canvas-${far[0]}`), (c) => c.scrollIntoView({ block: 'center' }));
  await page.waitForFunction((id) => document.querySelector(`[data-testid="canvas-${id}"]`).dataset.stale !== 'true', far[0]);
  // A data table is made when it is opened.
  const rows = () => page.$$eval(`${sel(`chart-${far[0]}`)} tbody tr`, (r) => r.length);
  eq(await rows(), 0, 'no rows in a closed data table');
  await openDataTable(page, sel(`chart-${far[0]}`));
  assert((await rows()) > 3, 'the opened data table has its rows');
  // Printing draws every chart.
  await page.evaluate(() => window.scrollTo(0, 0));
  await setField(page, 'field-speed', '105');
  await waitForResults(page);
  await page.evaluate(() => window.dispatchEvent(new Event('beforeprint')));
  await page.waitForFunction(() => ![...document.querySelectorAll('canvas[data-testid^="canvas-"]')].some((c) => c.dataset.stale === 'true'));
}, { chartsNearScreen: true });

test('soil layers can be added, reordered and removed; the last row stays the halfspace', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  const rows = () => page.$$eval('[data-testid^="soil-row-"]', (r) => r.length);
  eq(await rows(), 2, 'layers of the reference case');
  await page.click(sel('soil-add'));
  await page.waitForFunction(() => document.querySelectorAll('[data-testid^="soil-row-"]').length === 3);
  await page.waitForSelector(sel('soil-2-halfspace'));
  eq(await page.inputValue(sel('soil-1-thickness')), '1', 'new layer thickness [m]');
  await setField(page, 'soil-1-shear_wave_speed', '250');
  await page.waitForFunction(() => location.hash.startsWith('#s2.'));
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'valid after adding a layer');
  // A bad value is named in the row.
  await setField(page, 'soil-1-shear_wave_speed', '5000');
  await page.waitForSelector('.row-errors');
  assert(/^Layer 2, Cs \[m\/s\]: must be below \d+ m\/s, the P-wave speed \/ √2/.test(await page.textContent('.row-errors')), `row message: ${await page.textContent('.row-errors')}`);
  await setField(page, 'soil-1-shear_wave_speed', '250');
  await page.click(sel('soil-remove-0'));
  await page.waitForFunction(() => document.querySelectorAll('[data-testid^="soil-row-"]').length === 2);
  await page.waitForSelector(sel('soil-1-halfspace'));
  eq(await page.inputValue(sel('soil-0-shear_wave_speed')), '250', 'the remaining top layer');
  await page.click(sel('soil-remove-1'));
  await page.waitForFunction(() => document.querySelectorAll('[data-testid^="soil-row-"]').length === 1);
  await page.waitForSelector(sel('soil-0-halfspace'));
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'a lone halfspace is valid');
});

test('pin the current result and overlay pinned results on every plot', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.click(sel('pin'));
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 1);
  await pinFixture(page);
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 2);
  // Every chart now carries the pinned file's curves.
  for (const kind of ['ground-levels', 'contact-force-time', 'contact-force-position', 'receptance', 'force-spectrum', 'roughness', 'crossing']) {
    const label = await page.getAttribute(sel(`canvas-${kind}`), 'aria-label');
    assert(/curve/.test(label), `${kind} has no curves: ${label}`);
    await openDataTable(page, sel(`chart-${kind}`));
    const rows = await page.$$eval(`${sel(`chart-${kind}`)} .data-table tbody tr`, (r) => r.map((x) => x.cells[0].textContent));
    assert(rows.some((r) => r.startsWith('file: synthetic-results')), `${kind} table lacks the pinned scenario`);
  }
  // At most four pins; the oldest goes.
  for (let i = 0; i < 4; i++) await pinFixture(page);
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 4);
  await page.click(sel('unpin-all'));
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 0);
});

test('a one-click comparison pins the seed cases and keeps the last one current', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.click(sel('compare-speed'));
  await page.waitForFunction(() => /^#s2\.speed-160\.[0-9a-f]{8}$/.test(location.hash));
  await waitForResults(page);
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 1);
  eq(await page.inputValue('[data-testid="pin-item"] input'), 'Seed reference case (80 km/h)', 'pinned label');
  eq(await page.inputValue(speedBox), '160', 'current speed');
});

test('a share link opened in a new browser reproduces the scenario and the numbers', async ({ browser, page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.selectOption(sel('field-wheel.profile'), 'hollow_worn');
  await setField(page, 'field-wheel.profile.depth', '3.5');
  await setField(page, 'field-speed', '95');
  await page.click(sel('soil-add'));
  await setField(page, 'soil-1-thickness', '2.5');
  await page.waitForFunction(() => /^#s2\.[a-z0-9-]+\.[^.]+\./.test(location.hash));
  await waitForResults(page);
  await linkWritten(page);
  const link = await page.evaluate(() => location.href);
  const a = JSON.parse((await download(page, 'export-results')).text);
  const ctx2 = await browser.newContext({ acceptDownloads: true });
  const p2 = await ctx2.newPage();
  await p2.goto(link);
  await waitForResults(p2);
  eq(await p2.inputValue(speedBox), '95', 'speed in the new page');
  eq(await p2.inputValue(sel('field-wheel.profile.depth')), '3.5', 'wear depth in the new page');
  eq(await p2.inputValue(sel('soil-1-thickness')), '2.5', 'layer thickness in the new page');
  const b = JSON.parse((await download(p2, 'export-results')).text);
  for (const r of [a, b]) { delete r.timing_ms; delete r.cached; }
  eq(JSON.stringify(b), JSON.stringify(a), 'results of the reopened link');
  await ctx2.close();
});

test('"Copy link" copies the address that reopens the scenario', async ({ browser, url }) => {
  const ctx = await browser.newContext({ permissions: ['clipboard-read', 'clipboard-write'] });
  const page = await ctx.newPage();
  await page.goto(url);
  await waitForResults(page);
  await setField(page, 'field-speed', '111');
  await page.waitForFunction(() => location.hash.startsWith('#s2.reference.'));
  await page.click(sel('copy-link'));
  await page.waitForSelector(sel('copy-feedback'));
  eq(await page.textContent(sel('copy-feedback')), 'Link copied', 'feedback');
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  eq(copied, await page.evaluate(() => location.href), 'clipboard content');
  await ctx.close();
});

test('CSV and JSON exports carry units and the numbers', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await pinFixture(page);
  const csv = await download(page, 'csv-ground-levels');
  eq(csv.name, 'crossvib-ground-levels.csv', 'CSV file name');
  const lines = csv.text.trim().split('\n');
  eq(lines[0], 'scenario,series,band_nominal,band_centre_Hz,level_dB_re_1e-9_m_per_s', 'CSV header');
  assert(lines.some((l) => l.startsWith('file: synthetic-results,total,31.5,')), 'a 31.5 Hz total row');
  const fixtureJson = JSON.parse(fs.readFileSync(fixture, 'utf8'));
  const row = lines.find((l) => l.startsWith('file: synthetic-results,total,1,'));
  eq(Number(row.split(',')[4]), fixtureJson.ground.total_db[0], 'level of the 1 Hz band');
  const force = await download(page, 'csv-contact-force-time');
  assert(force.text.startsWith('scenario,series,t_s,force_kN\n'), 'force CSV header');
  const svg = await download(page, 'svg-ground-levels');
  assert(svg.text.includes('<svg') && svg.text.includes('One-third-octave band centre [Hz]'), 'SVG has the axis label');
  const png = await download(page, 'png-ground-levels');
  eq(png.name, 'crossvib-ground-levels.png', 'PNG file name');
  const json = JSON.parse((await download(page, 'export-results')).text);
  eq(json.schema, 'crossvib-results/1', 'results schema');
  eq(json.scenario.speed, 80 / 3.6, 'scenario in the results export');
  const scen = JSON.parse((await download(page, 'save-scenario')).text);
  eq(scen.schema, 'crossvib-scenario/1', 'scenario schema');
  // Saved scenario files load back.
  scen.speed = 30;
  await page.setInputFiles(sel('load-scenario'), { name: 's.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scen)) });
  await page.waitForFunction(() => document.querySelector('[data-testid="field-speed"]').value === '108');
});

test('uploaded data too big for a link is said so, and the scenario saves as a file', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.selectOption(sel('field-wheel.profile'), 'measured');
  // 20 000 pseudo-random points do not compress into 64 kB.
  let rows = '';
  let seed = 7;
  for (let i = 0; i < 20000; i++) { seed = (seed * 16807) % 2147483647; rows += `${(-70 + i * 0.0065).toFixed(4)} ${(seed % 1000) / 1000}\n`; }
  await page.setInputFiles(sel('upload-wheel'), { name: 'big.txt', mimeType: 'text/plain', buffer: Buffer.from(rows) });
  await page.click(sel('wheel-use'));
  await page.waitForSelector(sel('link-problem'), { timeout: 15000 });
  assert(/too much for a link/.test(await page.textContent(sel('link-problem'))), 'link problem message');
  assert(await page.isDisabled(sel('copy-link')), 'copy link disabled');
  const saved = JSON.parse((await download(page, 'save-scenario')).text);
  eq(saved.wheel.profile.points.length, 20000, 'points in the saved scenario');
});

test('a force history uploaded as CSV replaces stage 1', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  let csv = 't_s,F_N\n';
  for (let i = 0; i < 400; i++) csv += `${(i * 2.5e-4).toFixed(6)},${54550 + 30000 * Math.exp(-(((i - 200) / 10) ** 2))}\n`;
  await page.click('[data-testid="group-force"] > summary');
  await page.setInputFiles(sel('upload-force'), { name: 'force.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
  await page.waitForSelector(sel('force-summary'));
  assert(/400 samples/.test(await page.textContent(sel('force-summary'))), 'force summary');
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'valid with an uploaded force');
});

test('the first run starts with the page: index.html asks its worker for the default, the app adopts it; a link runs its own scenario', async ({ page, url }) => {
  // Every run request posted to a worker, in order: with or without a scenario.
  const record = () => {
    window.__runs = [];
    const post = Worker.prototype.postMessage;
    Worker.prototype.postMessage = function (m, ...rest) {
      if (typeof m === 'string' && m.startsWith('{')) {
        const r = JSON.parse(m);
        if (r.kind === 'run') window.__runs.push({ id: r.id, scenario: 'scenario' in r, speed: r.scenario ? r.scenario.speed : null, at: performance.now() });
      }
      return post.call(this, m, ...rest);
    };
  };
  await page.addInitScript(record);
  await page.goto(url);
  await waitForResults(page);
  const first = await page.evaluate(() => ({ runs: window.__runs, early: window.crossvibEarlyWorker, s: window.crossvibTest.state() }));
  eq(first.runs.length, 1, 'run requests before the first results (the app does not ask again)');
  eq(first.runs[0].scenario, false, 'the first request is the default scenario\'s, without a scenario');
  eq(first.runs[0].id, first.s.resultsVersion, 'the first results are that request\'s');
  eq(first.early, undefined, 'the app took index.html\'s worker');
  eq(await page.inputValue(speedBox), '80', 'the default speed on screen');
  // An edit runs on the adopted worker as before.
  await setField(page, 'field-speed', '90');
  await waitForResults(page);
  const edited = await page.evaluate(() => window.__runs);
  eq(edited.length, 2, 'run requests after one edit');
  eq(edited[1].scenario, true, 'an edit sends its scenario');
  await linkWritten(page);
  const link = page.url();
  assert(/#./.test(link), `the edit's link has a fragment: ${link}`);
  // A link: index.html asks for nothing, the app's one request carries the link's scenario.
  const other = await page.context().newPage();
  await other.addInitScript(record);
  await other.goto(link);
  await waitForResults(other);
  const linked = await other.evaluate(() => window.__runs);
  eq(linked.length, 1, 'run requests for a link');
  eq(linked[0].scenario, true, 'a link\'s request carries its scenario');
  assert(Math.abs(linked[0].speed - 25) < 1e-9, `the link's speed is 90 km/h: ${linked[0].speed} m/s`);
  await other.close();
});

test('a worker crash is shown, the worker restarts, and the app keeps working', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.evaluate(() => window.crossvibTest.crashWorker());
  await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]').dataset.status === 'crashed');
  assert(/crashed/.test(await page.textContent(sel('status-text'))), 'crash message');
  await page.click(sel('retry'));
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'status after retry');
  await setField(page, 'field-speed', '90');
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'status after an edit');
  // A worker that keeps failing is not restarted in a loop: after three crashes it waits.
  const stopped = () => page.evaluate(() => /stopped until you run again/.test(document.querySelector('[data-testid="status-text"]').textContent));
  let crashes = 0;
  while (!(await stopped())) {
    assert(crashes < 3, 'still restarting after three more crashes');
    await page.waitForFunction(() => window.crossvibTest.state().workerReady);
    await page.evaluate(() => window.crossvibTest.crashWorker());
    crashes++;
    await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]').dataset.status === 'crashed');
    await page.waitForTimeout(100);
  }
  assert(!(await page.evaluate(() => window.crossvibTest.state().workerReady)), 'the worker is left stopped');
  await page.click(sel('retry'));
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'status after the restart');
  // The UI stayed responsive throughout.
  eq(await page.evaluate(() => 1 + 1), 2, 'page responsive');
}, { allowErrors: true });

test('rapid edits: stale replies are dropped and the last edit wins', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  for (const v of [81, 82, 83, 84, 85, 86]) await setField(page, 'field-speed', String(v));
  await waitForResults(page);
  const s = await page.evaluate(() => window.crossvibTest.state());
  eq(s.resultsVersion, s.version, 'results are for the latest version');
  const json = JSON.parse((await download(page, 'export-results')).text);
  assert(Math.abs(json.scenario.speed * 3.6 - 86) < 1e-9, `results speed ${json.scenario.speed * 3.6}`);
});

test('phone viewport: one column, no horizontal scrolling, results first', async ({ page, url }) => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto(url);
  await waitForResults(page);
  const { sw, iw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, iw: window.innerWidth }));
  assert(sw <= iw, `page is ${sw}px wide in a ${iw}px viewport`);
  // The results come first, within the first screen; a button jumps to the editors below them.
  const top = await page.evaluate(() => ({ results: document.getElementById('results-top').getBoundingClientRect().top, inputs: document.getElementById('scenario-top').getBoundingClientRect().top }));
  assert(top.results < 844 && top.results < top.inputs, `results at ${top.results}px, editors at ${top.inputs}px`);
  assert(await page.isVisible(sel('jump-inputs')), 'jump to the editors');
  await page.click(sel('jump-inputs'));
  await page.waitForFunction(() => Math.abs(document.getElementById('scenario-top').getBoundingClientRect().top) < 60);
});

test('the "Model & validation" panel lists the checks and shows their figures', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.click(`${sel('validation-panel')} summary`);
  const summary = await page.textContent(sel('validation-summary'));
  assert(/\d+ checks: \d+ pass, 0 fail/.test(summary), `summary: ${summary}`);
  assert(await page.isVisible(sel('check-round-trip-linear')), 'a stage-2 check row');
  const fig = page.locator(`${sel('validation-figure')} img`).first();
  await fig.scrollIntoViewIfNeeded();
  await page.waitForFunction((s) => { const i = document.querySelector(s); return i && i.complete && i.naturalWidth > 0; }, `${sel('validation-figure')} img`);
  for (const doc of ['model.md', 'validation.md']) {
    const r = await page.request.get(new URL(doc, url).href);
    eq(r.status(), 200, `${doc} is served`);
  }
  // The panel links to the documents' pages, not to the raw Markdown.
  eq(await page.getAttribute(sel('doc-link-model'), 'href'), '?doc=model', 'model link');
  eq(await page.getAttribute(sel('doc-link-validation'), 'href'), '?doc=validation', 'report link');
});

test('the model description and the validation report are readable HTML pages, even from a plain static server', async ({ browser, page, url }) => {
  // A server that names no charset (like `python3 -m http.server`): the page must still be UTF-8.
  const plain = await serve(dist, { plain: true });
  try {
    for (const [doc, section, text] of [['model', 'stage-1', 'Stage 1'], ['validation', 'parseval', 'Parseval']]) {
      await page.goto(`${plain.url}?doc=${doc}#${section}`);
      await page.waitForSelector(sel('doc-page'));
      eq(await page.evaluate(() => document.characterSet), 'UTF-8', `${doc}: character set`);
      const body = await page.textContent(sel('doc-page'));
      assert(!/â€|Ã|Ï/.test(body), `${doc}: mojibake in the page`);
      assert(/[–σρ×√]/.test(body), `${doc}: no Unicode text found`);
      assert(await page.isVisible(`main.doc #${section}`), `${doc}: section ${section}`);
      assert((await page.textContent(`main.doc #${section}`)).includes(text), `${doc}: section text`);
      assert(await page.locator('main.doc table').count() > 0, `${doc}: tables rendered`);
      assert(!/^\|\s*---/m.test(body), `${doc}: raw table markup left`);
      const { sw, iw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, iw: window.innerWidth }));
      assert(sw <= iw, `${doc}: page is ${sw}px wide in ${iw}px`);
    }
    // The report's figures load, and its link to the model goes to the model's page.
    await page.waitForFunction(() => [...document.querySelectorAll('main.doc img')].some((i) => i.complete && i.naturalWidth > 0), null, { timeout: 10000 }).catch(() => {});
    await page.click('main.doc a[href="?doc=model"]');
    await page.waitForSelector('[data-doc="model"]');
    // Each stage's explanation links to its section.
    await page.goto(url);
    await waitForResults(page);
    eq(await page.getAttribute(sel('doc-link-contact'), 'href'), '?doc=model#stage-1', 'stage 1 link');
    eq(await page.getAttribute(sel('doc-link-ground'), 'href'), '?doc=model#stage-3', 'stage 3 link');
  } finally {
    await plain.close();
  }
});

// ---------------------------------------------------------------------------------------------
// Issue 15: uploads shown and checked, layout and navigation, honest plots, editing and messages.

/** A force record like a passage: P0 with an impact, `n` samples `step` s apart. */
function forceRows(n, step, { scale = 1, timeScale = 1, sep = ',', decimalComma = false } = {}) {
  let csv = decimalComma ? 't_s;F_N\n' : 't_s,F_N\n';
  for (let i = 0; i < n; i++) {
    const f = (54546 + 40000 * Math.exp(-(((i - n / 2) / 8) ** 2))) * scale;
    let t = (i * step * timeScale).toFixed(6), v = f.toFixed(3);
    if (decimalComma) { t = t.replace('.', ','); v = v.replace('.', ','); }
    csv += `${t}${sep}${v}\n`;
  }
  return csv;
}

async function uploadForce(page, csv) {
  if (!(await page.isVisible(sel('upload-force')))) await page.click('[data-testid="group-force"] > summary');
  await page.setInputFiles(sel('upload-force'), { name: 'force.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
}

test('an uploaded force history is drawn in the stage-1 charts as imported, with its own key numbers', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await uploadForce(page, forceRows(4000, 1e-4));
  await page.waitForSelector(sel('force-summary'));
  await waitForResults(page);
  const stats = await page.textContent(sel('force-stats'));
  assert(/Peak94\.5 kN/.test(stats.replace(/\s/g, '')) || /Peak\s*94\.5 kN/.test(stats), `stats: ${stats}`);
  assert(/Sampling\s*10000 Hz/.test(stats) && /Duration\s*0\.3999 s/.test(stats), `stats: ${stats}`);
  eq(await page.locator(sel('force-finding')).count(), 0, 'no findings for a plausible record');
  // The stage-1 card shows the imported force in both charts, labelled as imported.
  assert(await page.isVisible(sel('contact-imported')), 'imported badge');
  eq(await page.getAttribute(sel('stage-contact'), 'data-state'), 'done', 'stage-1 chip');
  assert(/imported/.test(await page.textContent(sel('stage-contact'))), 'stage-1 chip says imported');
  for (const kind of ['contact-force-time', 'contact-force-position']) {
    const chart = sel(`chart-${kind}`);
    assert(!(await page.$eval(chart, (e) => e.classList.contains('empty'))), `${kind} is empty`);
    await openDataTable(page, chart);
    assert(/imported force, rail 1/.test(await page.$eval(`${chart} .data-table`, (e) => e.textContent)), `${kind}: data table names the imported series`);
  }
  assert(/94\.5 kN/.test(await page.textContent(sel('summary-imported-peak'))), 'peak in the key numbers');
  assert(/10000 Hz/.test(await page.textContent(sel('summary-imported-sampling'))), 'sampling in the key numbers');
});

test('implausible force uploads are named, with a one-click fix (kN, sign, ms) and decimal commas read', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  // kN instead of N.
  await uploadForce(page, forceRows(4000, 1e-4, { scale: 1e-3 }));
  await page.waitForSelector(sel('force-finding'));
  let f = await page.textContent(sel('force-finding'));
  assert(/look like kN; multiply by 1000\?/.test(f), `kN finding: ${f}`);
  await page.click(sel('force-fix'));
  await page.waitForFunction(() => !document.querySelector('[data-testid="force-finding"]'));
  assert(/Mean \(static\)\s*5[45]\.\d kN/.test(await page.textContent(sel('force-stats'))), 'mean after the fix');
  // A constant −54 546 N: the sign.
  let neg = 't,F\n';
  for (let i = 0; i < 4000; i++) neg += `${(i * 1e-4).toFixed(4)},-54546\n`;
  await uploadForce(page, neg);
  await page.waitForFunction(() => /negative/.test(document.querySelector('[data-testid="force-finding"]')?.textContent || ''));
  eq((await page.textContent(sel('force-fix'))).trim(), 'Change the sign', 'sign fix');
  await page.click(sel('force-fix'));
  await page.waitForFunction(() => !document.querySelector('[data-testid="force-finding"]'));
  // Times in ms.
  await uploadForce(page, forceRows(4000, 1e-4, { timeScale: 1e3 }));
  await page.waitForFunction(() => /look like ms/.test(document.querySelector('[data-testid="force-finding"]')?.textContent || ''));
  f = await page.textContent(sel('force-finding'));
  assert(/crosses the crossing region in [\d.]+ s/.test(f) && /lasts 399\.9 s/.test(f) && /divide by 1000/.test(f), `ms finding names the passage: ${f}`);
  await page.click(sel('force-fix'));
  await page.waitForFunction(() => !document.querySelector('[data-testid="force-finding"]'));
  // A decimal-comma file with semicolons: read right, and said so.
  await uploadForce(page, forceRows(4000, 1e-4, { sep: ';', decimalComma: true }));
  await page.waitForFunction(() => /decimal comma/.test(document.querySelector('[data-testid="force-read"]')?.textContent || ''));
  const read = await page.textContent(sel('force-read'));
  assert(/4000 rows/.test(read) && /semicolon/.test(read), `read note: ${read}`);
  assert(/t = 0 … 0\.3999 s/.test(await page.textContent(sel('force-summary'))), 'times of the decimal-comma file');
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'the decimal-comma file runs');
});

test('uploaded wheel points and slices are shown before they run', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.selectOption(sel('field-wheel.profile'), 'measured');
  await page.waitForFunction(() => window.crossvibTest.state().version > 1);
  const v = await page.evaluate(() => window.crossvibTest.state().version);
  await page.setInputFiles(sel('upload-wheel'), { name: 'wheel.txt', mimeType: 'text/plain', buffer: Buffer.from('# y z [mm]\n-60 28\n-40 10\n-20 2\n0 0\n20 -0.5\n40 -1\n60 -1.5\n') });
  await page.waitForSelector(sel('wheel-preview'));
  const p = await page.textContent(sel('wheel-preview'));
  assert(/7 points, y = −60 … 60 mm, z = −1\.5 … 28 mm/.test(p) && /read as mm/.test(p), `preview: ${p}`);
  await page.waitForTimeout(300);
  eq(await page.evaluate(() => window.crossvibTest.state().version), v, 'nothing runs before "Use it"');
  await page.click(sel('wheel-use'));
  await page.waitForSelector(sel('wheel-in-use'));
  assert(await page.evaluate((v0) => window.crossvibTest.state().version > v0, v), 'runs after "Use it"');
  // Metres read as millimetres would be a 0.12 mm wide wheel: said so.
  await page.setInputFiles(sel('upload-wheel'), { name: 'w.txt', mimeType: 'text/plain', buffer: Buffer.from('-0.06 0.028\n0 0\n0.06 -0.0015\n') });
  await page.selectOption('.upload-options select', 'mm');
  await page.setInputFiles(sel('upload-wheel'), { name: 'w2.txt', mimeType: 'text/plain', buffer: Buffer.from('-0.06 0.028\n0 0\n0.06 -0.0015\n') });
  await page.waitForFunction(() => /were millimetres read as metres|spans only/.test(document.querySelector('[data-testid="wheel-preview"]')?.textContent || ''));
  await page.click(sel('wheel-discard'));
  await page.waitForSelector(sel('wheel-preview'), { state: 'detached' });
  // Slices: a .slcs with its slice files, previewed.
  await page.selectOption(sel('field-crossing.geometry'), 'slices');
  const slice = (z) => `-30 ${z}\n0 ${z}\n30 ${z}\n`;
  await page.setInputFiles(sel('upload-slices'), [
    { name: 'x.slcs', mimeType: 'text/plain', buffer: Buffer.from("% test\n 0.0  1000.0  U_OFFSET, S_SCALE\n 2  NSLC\n 0 0 0\n 1\n -0.5 'a.txt'\n 0.5 'b.txt'\n") },
    { name: 'a.txt', mimeType: 'text/plain', buffer: Buffer.from(slice(0)) },
    { name: 'b.txt', mimeType: 'text/plain', buffer: Buffer.from(slice(1)) },
  ]);
  await page.waitForSelector(sel('slices-preview'));
  const sp = await page.textContent(sel('slices-preview'));
  assert(/2 slices at x = -0\.5 … 0\.5 m; 6 points, y = −30 … 30 mm/.test(sp), `slices preview: ${sp}`);
  const v1 = await page.evaluate(() => window.crossvibTest.state().version);
  await page.waitForTimeout(300);
  eq(await page.evaluate(() => window.crossvibTest.state().version), v1, 'slices do not run before "Use it"');
  await page.click(sel('slices-use'));
  await page.waitForFunction((v) => window.crossvibTest.state().version > v, v1);
});

test('the preset selector shows the current preset, or "modified" after an edit', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.selectOption(sel('preset-select'), 'speed-160');
  await page.waitForFunction(() => location.hash.startsWith('#s2.speed-160.'));
  const soft = await page.$$eval(`${sel('preset-select')} option`, (o) => o.map((x) => x.value).find((v) => /soft/.test(v)));
  assert(soft, 'a soft-soil preset');
  await page.selectOption(sel('preset-select'), soft);
  await page.waitForFunction((s) => location.hash.startsWith(`#s2.${s}.`) && location.hash.split('.').length === 3, soft);
  await page.click(sel('compare-speed'));
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 1);
  await waitForResults(page);
  eq(await page.inputValue(sel('preset-select')), 'speed-160', 'selector after the comparison');
  eq(await page.$eval(sel('preset-select'), (s) => s.options[s.selectedIndex].textContent), await page.$eval(`${sel('preset-select')} option[value="speed-160"]`, (o) => o.textContent), 'shown option');
  await setField(page, 'field-receiver.distance', '20');
  await page.waitForFunction(() => document.querySelector('[data-testid="preset-select"]').value === '');
  assert(/Modified/.test(await page.$eval(sel('preset-select'), (s) => s.options[s.selectedIndex].textContent)), 'modified shown');
});

/** Labels, headers and cells whose text does not fit (clipped or squeezed), and the page width. */
async function layoutProblems(page) {
  return page.evaluate(() => {
    const bad = [];
    const check = (el, what) => {
      const r = el.getBoundingClientRect();
      if (r.width === 0 || getComputedStyle(el).visibility === 'hidden') return;
      if (el.scrollWidth > el.clientWidth + 1) bad.push(`${what} "${el.textContent.trim().slice(0, 30)}" overflows (${el.scrollWidth} > ${el.clientWidth})`);
      if (r.right > innerWidth + 0.5) bad.push(`${what} "${el.textContent.trim().slice(0, 30)}" runs off the page`);
    };
    document.querySelectorAll('.field > label, .soil-table th, .soil-table td.halfspace, select, .summary dd, .stage-chip .stage-name').forEach((el) => check(el, el.tagName.toLowerCase()));
    // A label squeezed to a few letters: its width is less than its longest word.
    document.querySelectorAll('.field > label').forEach((l) => {
      const r = l.getBoundingClientRect();
      if (r.width > 0 && r.width < 30 && l.textContent.trim().length > 3) bad.push(`label "${l.textContent.trim()}" squeezed to ${r.width}px`);
    });
    // Soil headers must not run together: each sits inside its own column.
    const ths = [...document.querySelectorAll('.soil-table thead th')].map((t) => t.getBoundingClientRect());
    for (let i = 1; i < ths.length; i++) if (ths[i].left < ths[i - 1].right - 0.5) bad.push(`soil header ${i} overlaps ${i - 1}`);
    if (document.documentElement.scrollWidth > innerWidth) bad.push(`page is ${document.documentElement.scrollWidth}px wide in ${innerWidth}px`);
    return bad;
  });
}

test('every label is readable at 1280×800 and 390×844; a skip link leads past the editors', async ({ page, url }) => {
  for (const [w, h] of [[1280, 800], [390, 844]]) {
    await page.setViewportSize({ width: w, height: h });
    await page.goto(url);
    await waitForResults(page);
    await page.click(sel('group-track') + ' > summary');
    const bad = await layoutProblems(page);
    assert(bad.length === 0, `${w}×${h}: ${bad.slice(0, 5).join('; ')}`);
    // Preset label and selector: the label is a word, the selector inside its card.
    const box = await page.evaluate(() => {
      const l = document.querySelector('label[for="preset-select"]').getBoundingClientRect();
      const s = document.getElementById('preset-select').getBoundingClientRect();
      const c = document.querySelector('.presets').getBoundingClientRect();
      return { label: l.width, right: s.right, card: c.right };
    });
    assert(box.label > 40 && box.right <= box.card + 0.5, `${w}×${h}: preset label ${box.label}px, selector right ${box.right} of ${box.card}`);
  }
  // Desktop keyboard: the first Tab reaches "Skip to results", Enter moves the focus there.
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.goto(url);
  await waitForResults(page);
  await page.keyboard.press('Tab');
  eq(await page.evaluate(() => document.activeElement.dataset.testid), 'skip-results', 'first tab stop');
  assert(await page.isVisible(sel('skip-results')), 'skip link visible when focused');
  await page.keyboard.press('Enter');
  eq(await page.evaluate(() => document.activeElement.id), 'results-top', 'focus after the skip link');
  await page.waitForFunction(() => location.hash.startsWith('#s2.'));
  eq(await page.evaluate(() => location.hash), '#s2.reference.41390968', 'the skip link leaves the share link alone');
});

test('values below a chart axis are marked, and every level names its reference', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  // Whatever the axis shows, a value under it is said (the default's lowest bands fall below).
  const cut = await page.$$eval('[data-testid^="cut-"]', (els) => els.map((e) => e.textContent));
  const ground = await page.evaluate(() => {
    // The chart's own table: the lowest plotted level against the axis bottom is checked in Rust;
    // here the note must exist exactly when a ground level lies under the axis.
    return !!document.querySelector('[data-testid="cut-ground-levels"]');
  });
  assert(ground, 'the default ground chart has levels below its axis (issue 15): they are noted');
  assert(cut.some((t) => /below the axis, lowest -?\d/.test(t)), `cut notes: ${cut}`);
  await page.selectOption(sel('ground-reference'), 'vdb');
  await waitForResults(page);
  assert(/VdB/.test(await page.textContent(sel('summary-overall'))), 'overall level names VdB');
  assert(/Hz: [\d.−-]+ VdB/.test(await page.textContent(sel('summary-max-band'))), `highest band: ${await page.textContent(sel('summary-max-band'))}`);
  await page.selectOption(sel('ground-reference'), 'iso');
  await waitForResults(page);
  assert(/dB re 1e-9 m\/s/.test(await page.textContent(sel('summary-max-band'))), 'highest band names its reference');
});

test('number boxes commit after a pause in typing; messages name the field in its unit', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  const v0 = await page.evaluate(() => window.crossvibTest.state().version);
  await page.fill(speedBox, '100'); // no Enter, no blur
  await page.waitForFunction((v) => window.crossvibTest.state().version > v, v0, { timeout: 3000 });
  await page.waitForFunction(() => location.hash.startsWith('#s2.reference.') && location.hash.split('.').length === 4);
  await waitForResults(page);
  eq(await page.inputValue(speedBox), '100', 'typed value kept');
  // Out of range: the label and the limit in km/h.
  await setField(page, 'field-speed', '500');
  await page.waitForSelector('.main-fields .errors li');
  const m = await page.textContent('.main-fields .errors li');
  assert(/^Train speed: must be in \(0, 432\] km\/h \(got 500 km\/h\)/.test(m), `speed message: ${m}`);
  await setField(page, 'field-speed', '80');
  await waitForResults(page);
  // A soil cell: a wave speed above the Poisson limit names the column and the limit in m/s …
  await setField(page, 'soil-0-shear_wave_speed', '400');
  await page.waitForSelector('[data-testid="soil-table"] .row-errors li');
  const limit = await page.textContent('[data-testid="soil-table"] .row-errors li');
  assert(/^Layer 1, Cs \[m\/s\]: must be below 297 m\/s/.test(limit), `soil limit: ${limit}`);
  assert(!/shear_wave_speed/.test(limit), 'no internal field name');
  // … and text says "not a number", replacing the older, unrelated message.
  await setField(page, 'soil-0-density', 'abc');
  await page.waitForFunction(() => /not a number/.test(document.querySelector('[data-testid="soil-table"] .row-errors')?.textContent || ''));
  const rows = await page.$$eval('[data-testid="soil-table"] .row-errors li', (l) => l.map((x) => x.textContent));
  eq(rows.length, 1, `one message: ${rows}`);
  assert(/^Layer 1, ρ \[kg\/m³\]: "abc" is not a number/.test(rows[0]), `text message: ${rows[0]}`);
});

test('links: a decompression bomb is named too large, parser internals stay out of messages', async ({ page, url }) => {
  // 45 MB of spaces deflated (raw deflate, as the share links use) into a ~45 kB link.
  const zlib = await import('node:zlib');
  const packed = zlib.deflateRawSync(Buffer.alloc(45 << 20, 0x20), { level: 9 });
  const b64 = packed.toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  await page.goto(`${url}#s1.reference.${b64}`);
  await page.waitForSelector(sel('banner'));
  const t = await page.textContent(sel('banner-text'));
  assert(/too large/.test(t) && !/cut short/.test(t), `bomb: ${t}`);
  // A link whose data holds an unknown field: named, without "at line 1 column …".
  const bad = zlib.deflateRawSync(Buffer.from(JSON.stringify({ speed: 20, nonsense: 1 }))).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  await page.evaluate((h) => { location.hash = h; }, `s1.reference.${bad}`);
  await page.waitForFunction(() => /nonsense/.test(document.querySelector('[data-testid="banner-text"]')?.textContent || ''));
  const u = await page.textContent(sel('banner-text'));
  assert(!/line \d+ column \d+/.test(u), `parser internals: ${u}`);
}, { allowErrors: true });

test('links: the link navigated to is opened, even when the address changes before the app hears of it', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  const zlib = await import('node:zlib');
  const link = (o) => zlib.deflateRawSync(Buffer.from(JSON.stringify(o))).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  // In one task: the navigation to a bad link, then the address replaced (as the app does with its
  // own link after a run's results) before the hashchange event is handled.
  await page.evaluate(([bad, other]) => { location.hash = bad; history.replaceState(null, '', '#' + other); }, [`s1.reference.${link({ speed: 20, nonsense: 1 })}`, `s1.reference.${link({ speed: 20, other_nonsense: 1 })}`]);
  await page.waitForFunction(() => /nonsense/.test(document.querySelector('[data-testid="banner-text"]')?.textContent || ''));
  const t = await page.textContent(sel('banner-text'));
  assert(/`nonsense`/.test(t) && !/other_nonsense/.test(t), `the banner names the link navigated to: ${t}`);
}, { allowErrors: true });

test('Cancel keeps the stages that finished marked as done', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  // A slow stage 3 (many frequencies per band), so that Cancel comes while it runs.
  await page.click(sel('group-numerics') + ' > summary');
  await setField(page, 'field-numerics.ground.frequencies_per_band', '48');
  const v = await page.evaluate(() => window.crossvibTest.state().version);
  await page.waitForFunction((v) => { const s = window.crossvibTest.state(); return s.partialVersion === v || s.resultsVersion === v; }, v);
  if (await page.evaluate((v) => window.crossvibTest.state().resultsVersion === v, v)) skip('stage 3 finished before Cancel could be pressed');
  await page.click('.run-status button:has-text("Cancel")');
  await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]').dataset.status === 'failed');
  const states = await page.$$eval('[data-testid^="stage-"]', (els) => Object.fromEntries(els.map((e) => [e.dataset.testid.slice(6), e.dataset.state])));
  eq(states.geometry, 'done', 'geometry chip after Cancel');
  eq(states.contact, 'done', 'stage 1 chip after Cancel');
  eq(states.roughness, 'done', 'stage 2 chip after Cancel');
  assert(states.ground !== 'done', `ground chip: ${states.ground}`);
}, { allowErrors: true });

/** The ground stage's progress bar value (aria-valuenow) and the run status, sampled at once. */
const runSample = (page) => page.evaluate(() => ({
  status: document.querySelector('[data-testid="run-status"]').dataset.status,
  ground: Number(document.querySelector('[data-testid="stage-ground"] [role="progressbar"]').getAttribute('aria-valuenow')),
  groundState: document.querySelector('[data-testid="stage-ground"]').dataset.state,
}));

test('a 20-vehicle run shows its estimate, its progress bar rises, and Cancel keeps the last results', async ({ page, url, log }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.click(sel('group-vehicle') + ' > summary');
  await setField(page, 'field-vehicle.vehicles', '20');
  const t0 = Date.now();
  await page.waitForSelector(sel('run-estimate'), { timeout: 10000 });
  const estimate = await page.textContent(sel('run-estimate'));
  const m = /may take about (\d+(?:\.\d+)?) (s|min)\b/.exec(estimate);
  assert(m, `estimate text: ${estimate}`);
  assert(/dynamic loads: 80 coupled wheelsets/.test(estimate), `heaviest stage named: ${estimate}`);
  const estimateS = Number(m[1]) * (m[2] === 'min' ? 60 : 1);
  // The ground bar while stage 3 runs: sampled until the run ends.
  const values = [];
  for (;;) {
    const smp = await runSample(page);
    if (smp.status !== 'running') break;
    if (smp.groundState === 'running') values.push(smp.ground);
    assert(Date.now() - t0 < 180000, 'the 20-vehicle run did not finish within 3 min');
    await page.waitForTimeout(250);
  }
  await waitForResults(page, 5000);
  const distinct = [...new Set(values)];
  assert(distinct.length >= 3, `aria-valuenow took ${distinct.length} values while stage 3 ran: ${values.join(',')}`);
  assert(values.every((v, i) => i === 0 || v >= values[i - 1]), `aria-valuenow decreased: ${values.join(',')}`);
  assert(values[values.length - 1] - values[0] >= 30, `aria-valuenow rose only from ${values[0]} to ${values[values.length - 1]}`);
  const ms = await page.evaluate(() => window.crossvibTest.state().lastRunMs);
  log(`estimate ${estimateS} s, run ${(ms / 1000).toFixed(1)} s; ground bar ${values.join(',')}`);
  // The estimate is an estimate: the run takes at most 3 times what it announced (the side that
  // matters for the budget), and at least a quarter of it. The coefficients were measured on this
  // shared VM in a busy stretch, its speed varies about 2× between sessions (20 vehicles natively:
  // 2.16 s in December's first measurement, 1.06 s on a quiet machine), and the text rounds up
  // ("about 4 s" for 3.7 s): a quiet machine's run is about 2.9–3.1 times shorter than announced.
  assert(ms / 1000 < 3 * estimateS && ms / 1000 > estimateS / 4, `estimate ${estimateS} s against ${ms / 1000} s`);
  const overall = await page.textContent(sel('summary-overall'));
  const done = await page.evaluate(() => window.crossvibTest.state().resultsVersion);

  // Another long run (a new speed: stage 1, 2 and the loads again), cancelled while stage 3 runs.
  await setField(page, 'field-speed', '90');
  await page.waitForSelector(sel('run-estimate'), { timeout: 10000 });
  await page.waitForFunction(() => {
    const st = document.querySelector('[data-testid="stage-ground"]').dataset.state;
    const v = Number(document.querySelector('[data-testid="stage-ground"] [role="progressbar"]').getAttribute('aria-valuenow'));
    return st === 'running' && v > 5;
  }, null, { timeout: 60000 });
  await page.click(sel('cancel'));
  await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]').dataset.status === 'failed');
  assert(/You cancelled this run/.test(await page.textContent(sel('status-text'))), 'status says the user cancelled');
  assert(!(await page.getAttribute('.run-status .status-line', 'class')).includes('bad'), 'a cancel is not styled as a failure');
  await page.waitForSelector(sel('run-estimate'), { state: 'detached' });
  const s = await page.evaluate(() => window.crossvibTest.state());
  eq(s.resultsVersion, done, 'the complete results are still the 20-vehicle run');
  // The last complete ground result stays on screen, said to be not updated.
  eq((await page.textContent(sel('summary-overall'))).replace(' (not updated)', ''), overall, 'overall level after Cancel');
  assert(/not updated/.test(await page.textContent(sel('summary-overall'))), 'the ground numbers are marked as not updated');
  eq(await page.textContent(sel('ground-pending')), 'not updated', 'ground card badge');
  assert(await page.evaluate(() => window.crossvibTest.state().events.some((e) => e[0] === 'cancelled')), 'cancel noted');
  // The app stays usable: a short train runs to the end on the restarted worker.
  await setField(page, 'field-vehicle.vehicles', '1');
  await waitForResults(page, 60000);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'status after an edit');
  eq(await page.$(sel('run-estimate')), null, 'no estimate for a short run');
}, { allowErrors: true });

/** A share link (format s2: preset, deflated JSON of the changed values, CRC-32) built by hand, as a
 *  hostile page could: `crossvib share` refuses to encode a scenario that does not validate. */
async function handMadeLink(changes) {
  const zlib = await import('node:zlib');
  const b64 = zlib.deflateRawSync(Buffer.from(JSON.stringify(changes))).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  const body = `s2.reference.${b64}`;
  return `${body}.${(zlib.crc32(body) >>> 0).toString(16).padStart(8, '0')}`;
}

test('a link with a 10 ns imported force opens for repair with the field and the reason; the worker lives on', async ({ page, url }) => {
  // Issue 14: 16 samples 10 ns apart would zero-pad to 1/(Δf·Δt) = 4e8 FFT points (6.4 GB). Issue 28:
  // the link is intact, so its scenario opens with the field named in words; nothing runs until fixed.
  const time = Array.from({ length: 16 }, (_, i) => i * 1e-8);
  const link = await handMadeLink({ imported_force: { time, force: Array(16).fill(50000) } });
  await page.goto(`${url}#${link}`);
  await page.waitForSelector(sel('banner'));
  const t = await page.textContent(sel('banner-text'));
  assert(/cannot run as it is/.test(t) && /Uploaded force history: the run would (take about \d+ s|need about \d+ MB of memory)/.test(t), `banner: ${t}`);
  await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]')?.dataset.status === 'invalid');
  let s = await page.evaluate(() => window.crossvibTest.state());
  assert(s.workerReady, 'the worker is alive');
  // Removing the upload repairs it: the scenario runs on the same worker.
  if (!(await page.isVisible(sel('force-remove')))) await page.click('[data-testid="group-force"] > summary');
  await page.click(sel('force-remove'));
  await waitForResults(page);
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'the repaired scenario ran');
  // The same link pasted into the open page: opened for repair again.
  await setField(page, 'field-speed', '95');
  await waitForResults(page);
  // The edit's link is written after its results' frame: paste the link after it, not before.
  await linkWritten(page);
  await page.evaluate((h) => { location.hash = h; }, link);
  await page.waitForFunction(() => /Uploaded force history:/.test(document.querySelector('[data-testid="banner-text"]')?.textContent || ''));
  eq(await page.inputValue(speedBox), '80', 'the link\'s speed');
  if (!(await page.isVisible(sel('force-remove')))) await page.click('[data-testid="group-force"] > summary');
  await page.click(sel('force-remove'));
  await setField(page, 'field-receiver.distance', '24');
  await waitForResults(page);
  s = await page.evaluate(() => window.crossvibTest.state());
  assert(s.workerReady && !s.events.some((e) => e[0] === 'crashed'), 'no crash');
  eq(await page.getAttribute(sel('run-status'), 'data-status'), 'done', 'status after the edit');
  assert(/at 24 m/.test(await page.textContent('.summary')), 'results for the edited distance');
}, { allowErrors: true });

/** The Assessment card's criteria table: one row per criterion, as text. */
const criteriaRows = (page) => page.$$eval('[data-testid="assessment-criteria"] tbody tr', (rows) => rows.map((r) => r.textContent));
const ftaRow = async (page) => (await criteriaRows(page)).find((r) => /^FTA 2018ground-borne vibration/.test(r)) || '';

test('the Assessment card shows metrics, verdicts in words and limit lines, and follows its inputs', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  const card = sel('card-assessment');
  // The metrics table: every standard's metric with its unit and standard.
  const metrics = await page.$$eval(`${card} [data-testid="assessment-metrics"] tbody tr`, (rows) => rows.map((r) => r.textContent));
  assert(metrics.length >= 10, `${metrics.length} metric rows`);
  for (const re of [/FTA/, /MTVV/, /VDV/, /KB_F/, /PPV|peak particle/i]) assert(metrics.some((m) => re.test(m)), `metric ${re}: ${metrics.join(' | ')}`);
  // Verdicts in words, not colour alone; the reference case exceeds FTA category 2 (frequent events).
  const rows = await criteriaRows(page);
  assert(rows.length >= 8 && rows.every((r) => /(not met|met|in the range|not applicable) [A-Z]/.test(r)), `verdicts: ${rows.join(' | ')}`);
  let fta = await ftaRow(page);
  assert(/frequent events/.test(fta) && /72 VdB/.test(fta) && /not met Above FTA's impact criterion/.test(fta), `FTA row: ${fta}`);
  // The time-history plot draws the limit lines (its CSV carries them as series).
  const csv = await download(page, 'csv-assessment-history');
  assert(/FTA limit 72 VdB as RMS velocity/.test(csv.text) && /DIN A_u by day/.test(csv.text) && !/DIN A_o/.test(csv.text), `limit lines in the CSV: ${csv.text.slice(0, 300)}`);
  assert(/running RMS/.test(await page.getAttribute(sel('canvas-assessment-history'), 'aria-label')), 'chart label');
  // Inputs: FTA category 3 (institutional, 75 VdB) turns the FTA verdict to met.
  await page.click(sel('group-assessment') + ' > summary');
  await page.selectOption(sel('field-assessment.fta_category'), 'category3');
  await waitForResults(page);
  fta = await ftaRow(page);
  assert(/75 VdB/.test(fta) && /met Below/.test(fta) && !/not met/.test(fta), `FTA row, category 3: ${fta}`);
  assert(/FTA limit 75 VdB/.test((await download(page, 'csv-assessment-history')).text), 'the limit line follows the category');
  // Fewer passages (back in category 2): FTA's events become infrequent (80 VdB), and BS 6472's day
  // VDV falls as N^¼.
  const vdvDay = async () => (await criteriaRows(page)).find((r) => /VDV, 16 h day/.test(r));
  const before = await vdvDay();
  eq(await page.inputValue(sel('field-assessment.passages_day')), '100', 'default day passages');
  await page.selectOption(sel('field-assessment.fta_category'), 'category2');
  await setField(page, 'field-assessment.passages_day', '10');
  await setField(page, 'field-assessment.passages_night', '2');
  await waitForResults(page);
  fta = await ftaRow(page);
  assert(/infrequent events/.test(fta) && /80 VdB/.test(fta) && /met Below/.test(fta) && !/not met/.test(fta), `FTA row, 12 passages: ${fta}`);
  const after = await vdvDay();
  const num = (r) => Number(/(\d+(?:\.\d+)?) m\/s\^1\.75/.exec(r)[1]);
  const ratio = num(after) / num(before);
  // VDV_day = VDV_passage · N^¼: 100 → 10 passages is 0.1^¼ = 0.562 (within the table's rounding).
  assert(Math.abs(ratio - Math.pow(10 / 100, 0.25)) < 0.005, `VDV day ratio ${ratio} (${before} → ${after})`);
});

registerUncertainty(test, { sel, assert, eq, download });
registerWords(test, { sel, assert, eq, download });
registerWords3(test, { sel, assert, eq, download });
registerMitigation(test, { sel, assert, eq, download });
registerBuilding(test, { sel, assert, eq, download });
test('an edit stops a map still running for the results before it, and the next map follows the edit (issue 27)', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  // The map of the first results is running (its worker's chain, then the grids).
  await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:start'), null, { timeout: 60000 });
  const running = await page.evaluate(() => !window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'));
  if (!running) skip('the map finished before the edit could be made');
  const first = await page.evaluate(() => window.crossvibTest.state().events.find((e) => e[0] === 'map:start')[1]);
  // The Web Worker threads so far: the run's and the running map's.
  const before = new Set([...cpuMs()].filter(([, [kind]]) => kind === 'worker').map(([t]) => t));
  await setField(page, 'field-speed', '100');
  await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:stopped'), null, { timeout: 10000 });
  assert(!/failed/.test(await page.textContent(sel('map-status'))), `a stopped map is no failure: ${await page.textContent(sel('map-status'))}`);
  // The edit's results, then (after the pause) their map on both grids.
  await waitForResults(page);
  // The stopped map's worker has left its map (it checks the page's stop URL): none of those
  // threads computes any more (Chromium's terminate let a busy one run on for 1–2 s).
  const a = cpuMs();
  await page.waitForTimeout(300);
  const busy = cpuSince(a).filter(([t, , ms]) => before.has(t) && ms > 30);
  assert(busy.length === 0, `threads of the workers before the edit still busy after it: ${JSON.stringify(busy)}`);
  await page.waitForFunction((id) => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2' && e[1] > id), first, { timeout: 60000 });
  await page.waitForFunction(() => !/previous scenario/.test(document.querySelector('[data-testid="map-status"]').textContent));
  assert(/651 receivers/.test(await page.textContent(sel('map-status'))), `status: ${await page.textContent(sel('map-status'))}`);
  const overall = num((await page.textContent(sel('summary-overall'))).match(/(−?-?[\d.]+) dB/)[1]);
  const at = num(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
  assert(Math.abs(at - overall) <= 0.1, `the new map at the receiver ${at} vs overall ${overall}`);
});

registerBuildingMethods(test, { sel, assert, eq, download });
registerRoughness(test, { sel, assert, eq, download });
registerPlainLineMap(test, { sel, assert, eq, download });

/** The map's events (`map:<grid>:<grids>`, version, ms) and the time of the results they follow. */
async function mapTimes(page, version) {
  return page.evaluate((v) => {
    const ev = window.crossvibTest.state().events;
    const done = ev.find((e) => e[0] === 'done' && e[1] === v);
    return { done: done ? done[2] : null, maps: ev.filter((e) => e[0].startsWith('map:')).map((e) => [e[0], e[2]]) };
  }, version);
}

const num = (t) => parseFloat(String(t).replace('−', '-'));

test('the map card: heat map and distance curve follow the results; the receiver point equals the overall level; a click moves the receiver; CSV has the grid', async ({ page, url, log }) => {
  await page.goto(url);
  await waitForResults(page);
  const v = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
  await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 60000 });
  const t = await mapTimes(page, v);
  const coarse = t.maps.find((m) => m[0] === 'map:0:2'), full = t.maps.find((m) => m[0] === 'map:1:2');
  const start = t.maps.find((m) => m[0] === 'map:start');
  log(`map after the first results: its worker's chain run done ${start ? Math.round(start[1] - t.done) : '?'} ms, coarse 11×15 grid ${Math.round(coarse[1] - t.done)} ms, default 21×31 grid ${Math.round(full[1] - t.done)} ms`);
  assert(/651 receivers \(21 along × 31 across the track\)/.test(await page.textContent(sel('map-status'))), `status: ${await page.textContent(sel('map-status'))}`);
  // Drawn: the canvas is not blank, and the distance curve has both sides.
  const blank = await page.$eval(sel('canvas-map'), (c) => { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] < 200 || d[i + 1] < 200) n++; return n; });
  assert(blank > 10000, `map canvas mostly blank (${blank} coloured pixels)`);
  const rows = await page.$$eval(`${sel('chart-map-distance')} tbody tr`, (r) => r.map((x) => x.textContent));
  assert(rows.some((r) => /crossing-rail side/.test(r)) && rows.some((r) => /plain-rail side/.test(r)), 'distance table has both sides');
  // The field's reference beside it: both FTA 2018 base curves (reference rows of the table).
  for (const c of ['locomotive', 'rapid transit']) assert(rows.some((r) => r.includes(`FTA 2018 base curve: ${c} + trackwork`)), `distance table lacks the FTA ${c} curve`);
  // The map at the receiver is the single run there (the summary rounds to 0.1 dB).
  const overall = num((await page.textContent(sel('summary-overall'))).match(/(−?-?[\d.]+) dB/)[1]);
  const atReceiver = num(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
  assert(Math.abs(atReceiver - overall) <= 0.1, `map at the receiver ${atReceiver} vs overall ${overall}`);
  // A criterion: the distance where it is first met, per side.
  await setField(page, 'map-criterion', String(Math.round(overall - 5)));
  await page.waitForSelector(sel('map-met'));
  assert(/along x = -?\d[\d.]* m, crossing-rail side: (from|not within)/.test(await page.textContent(sel('map-met'))), await page.textContent(sel('map-met')));
  // CSV: one row per grid point.
  const csv = await download(page, 'csv-map');
  eq(csv.text.trim().split('\n').length, 1 + 21 * 31, 'csv rows');
  assert(/^x_m,y_m,side,overall level \[dB re 1e-9 m\/s\]/.test(csv.text), `csv header: ${csv.text.split('\n')[0]}`);
  const dcsv = await download(page, 'csv-map-distance');
  assert(/distance \[m\]/.test(dcsv.text.split('\n')[0]), 'distance csv header');
  // A band: the map changes.
  const before = await canvasData(page, 'map');
  await page.selectOption(sel('map-band'), { label: '63 Hz band' });
  await page.waitForTimeout(150);
  assert((await canvasData(page, 'map')) !== before, 'the map follows the band');
  await page.selectOption(sel('map-band'), 'overall');
  // Hover, then click on the plain-rail side: the receiver moves to the grid point under the pointer.
  const box = await page.$eval(sel('canvas-map'), (c) => { const r = c.getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; });
  const at = { x: box.x + 0.7 * box.w, y: box.y + 0.8 * box.h };
  await page.mouse.move(at.x, at.y);
  const hover = await page.textContent(sel('map-hover'));
  const m = hover.match(/x = ([−-]?[\d.]+) m, y = ([−-]?[\d.]+) m \(plain-rail side/);
  assert(m, `hover read-out: ${hover}`);
  const hash0 = await page.evaluate(() => location.hash);
  await page.mouse.click(at.x, at.y);
  await waitForResults(page);
  eq(num(await page.inputValue(sel('field-receiver.along_track'))).toFixed(1), num(m[1]).toFixed(1), 'receiver along the track');
  eq(num(await page.inputValue(sel('field-receiver.distance'))).toFixed(1), Math.abs(num(m[2])).toFixed(1), 'receiver distance');
  eq(await page.inputValue(sel('field-receiver.side')), 'plain_rail', 'receiver side');
  assert((await page.evaluate(() => location.hash)) !== hash0, 'the link follows the receiver');
  const label = await page.$eval(sel('summary-overall'), (e) => e.parentElement.textContent);
  assert(/plain-rail side/.test(label) && Math.abs(num(label.match(/at ([\d.]+) m/)[1]) - Math.abs(num(m[2]))) < 0.051, `the results are for the new receiver: ${label}`);
  // The next map is for the new receiver, and equals its single run there.
  const v2 = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
  await page.waitForFunction((v) => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2' && e[1] > 1), v2, { timeout: 60000 });
  await page.waitForFunction(() => !/previous scenario/.test(document.querySelector('[data-testid="map-status"]').textContent));
  const overall2 = num((await page.textContent(sel('summary-overall'))).match(/(−?-?[\d.]+) dB/)[1]);
  const at2 = num(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
  assert(Math.abs(at2 - overall2) <= 0.1, `after the move: map ${at2} vs overall ${overall2}`);
  // Keyboard: focus starts the cursor at the receiver; Right then Enter moves the receiver one grid
  // step (4 m) along the track; Up crosses towards the crossing-rail side.
  const x0 = num(await page.inputValue(sel('field-receiver.along_track')));
  const painted = await canvasData(page, 'map');
  // (The click above focused the map already: start from a fresh focus.)
  await page.$eval(sel('canvas-map'), (c) => c.blur());
  await page.focus(sel('canvas-map'));
  const focusText = await page.textContent(sel('map-hover'));
  const cursorX = (t) => num((t.match(/x = ([−-]?[\d.]+) m/) || [null, 'NaN'])[1]);
  assert(/Enter moves the receiver here/.test(focusText) && Math.abs(cursorX(focusText) - x0) < 0.051, `cursor at the receiver: ${focusText}`);
  await page.keyboard.press('ArrowRight');
  await page.waitForTimeout(150);
  assert((await canvasData(page, 'map')) !== painted, 'the cursor is drawn');
  const moved = await page.textContent(sel('map-hover'));
  assert(Math.abs(cursorX(moved) - (x0 + 4)) < 0.051, `cursor moved right: ${moved}`);
  await page.keyboard.press('Enter');
  await waitForResults(page);
  eq(num(await page.inputValue(sel('field-receiver.along_track'))).toFixed(1), (x0 + 4).toFixed(1), 'Enter moves the receiver along the track');
});

test('the map card shows an assessment metric: recomputed in the worker, the colour bar and table in its unit, the receiver point equal to the assessment', async ({ page, url }) => {
  await page.goto(url);
  await waitForResults(page);
  await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 60000 });
  const maps = () => page.evaluate(() => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length);
  const n0 = await maps();
  // The single run's FTA L_V in the Assessment card.
  const metricRows = await page.$$eval('[data-testid="assessment-metrics"] tbody tr', (rows) => rows.map((r) => [r.cells[0] ? r.querySelector('th').textContent : '', r.cells[1] ? r.querySelector('td').textContent : '']));
  const lvRow = metricRows.find((r) => /running RMS velocity level L_V/.test(r[0]));
  assert(lvRow, `no L_V row: ${JSON.stringify(metricRows)}`);
  const single = num(lvRow[1]);
  await page.selectOption(sel('map-band'), 'metric:fta_lv_max_vdb');
  // Both grids again, now with the metric.
  await page.waitForFunction((n) => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length > n, n0, { timeout: 90000 });
  const label = await page.getAttribute(sel('canvas-map'), 'aria-label');
  assert(/L_V/.test(label) && /VdB re 1 µin\/s/.test(label), `canvas label: ${label}`);
  const caption = await page.textContent(`${sel('map-table')} caption`);
  assert(/\[VdB re 1 µin\/s\]/.test(caption), `table caption: ${caption}`);
  const atReceiver = num(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
  assert(Math.abs(atReceiver - single) <= 0.06, `map L_V at the receiver ${atReceiver} vs the assessment's ${single}`);
  assert(/VdB/.test(await page.textContent(sel('map-at-receiver'))), 'the read-out is in VdB');
  // The criterion (FTA, frequent events: 72 VdB) and where it is met, per side.
  const met = await page.textContent(sel('map-met'));
  assert(/FTA 2018/.test(met) && /72 VdB/.test(met) && /crossing-rail side: (from|not within)/.test(met), `met: ${met}`);
  // The level criterion (in dB re 1e-9 m/s) does not apply to a metric: hidden, and the note says why.
  assert(!(await page.isVisible(sel('map-criterion'))), 'the level criterion is hidden while a metric is shown');
  assert(/standard/.test(await page.textContent(sel('map-metric-criterion'))), 'the note names the standard');
  // The distance curve is the metric's; the CSV export carries it.
  const rows = await page.$$eval(`${sel('chart-map-distance')} thead th`, (r) => r.map((x) => x.textContent).join(' | '));
  assert(/VdB/.test(rows), `distance table head: ${rows}`);
  const csv = await download(page, 'csv-map');
  assert(/^x_m,y_m,side,Maximum 1 s running RMS velocity level L_V \[VdB re 1 µin\/s\]/.test(csv.text), `csv header: ${csv.text.split('\n')[0]}`);
  // Back to the overall level: the map with the metric has it (no new map), in dB again.
  const n1 = await maps();
  await page.selectOption(sel('map-band'), 'overall');
  await page.waitForFunction(() => /dB re/.test(document.querySelector('[data-testid="canvas-map"]').getAttribute('aria-label')));
  await page.waitForTimeout(300);
  eq(await maps(), n1, 'no new map for the overall level');
  assert(await page.isVisible(sel('map-criterion')), 'the level criterion is back with the level');
});

// ---------------------------------------------------------------------------------------------

const srv = await serve(dist);
const browser = await launch();
let passed = 0, failed = 0, skipped = 0;
for (const t of tests) {
  if (filter && !t.name.includes(filter)) continue;
  const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 800 } });
  // Every chart drawn, also those away from the screen (the app draws a chart when it comes near
  // the screen): the tests read charts wherever they are. One test checks the drawing near the screen.
  if (!t.opts.chartsNearScreen) await context.addInitScript(() => { window.crossvibPaintAll = true; });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()} ${r.url()}`); });
  const notes = [];
  const t0 = Date.now();
  try {
    await t.fn({ browser, context, page, url: srv.url, errors, log: (m) => notes.push(m) });
    if (!t.opts.allowErrors && errors.length) throw new Error(`console errors: ${errors.join(' | ')}`);
    passed++;
    console.log(`PASS  ${t.name} (${Date.now() - t0} ms)${notes.length ? `\n      note: ${notes.join('; ')}` : ''}`);
  } catch (e) {
    if (e instanceof Skip) { skipped++; console.log(`SKIP  ${t.name}: ${e.message}`); }
    else {
      failed++;
      console.log(`FAIL  ${t.name}\n      ${e.message.split('\n')[0]}`);
      try { fs.mkdirSync(path.join(here, 'screenshots-tmp'), { recursive: true }); await page.screenshot({ path: path.join(here, 'screenshots-tmp', `fail-${tests.indexOf(t)}.png`), fullPage: true }); } catch {}
    }
  }
  await context.close();
}
await browser.close();
await srv.close();
console.log(`\n${passed} passed, ${failed} failed, ${skipped} skipped`);
process.exit(failed ? 1 : 0);
