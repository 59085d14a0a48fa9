// Browser tests of issue 28's remaining cases, registered by run.mjs beside words.mjs: the speed
// trend where FTA's verdict changes, drag-to-zoom on the time-history chart, the Assessment card and
// the sensitivity chart in words, and Cancel as the user's own act. Names start with "words3:".
import { waitForResults } from './lib.mjs';
import { setupStudy, runStudy } from './uncertainty.mjs';
import { bothSizes } from './words.mjs';

/** Rows of the velocity in the time-history chart's CSV: [t, v]. */
async function velocityRows(page, download) {
  const rows = (await download(page, 'csv-assessment-history')).text.trim().split('\n').filter((r) => r.includes(',velocity v(t),'));
  return rows.map((r) => r.split(',').slice(-2).map(Number)).filter(([t]) => Number.isFinite(t));
}

const num = (s) => parseFloat(String(s).replace('−', '-'));
// Texts of an SVG chart with three letters or more (titles, axis labels, legend entries; not the
// tick numbers) that appear more than once: a legend that repeats an entry.
const repeated = (svg) => {
  const texts = [...svg.matchAll(/<text[^>]*>([\s\S]*?)<\/text>/g)].map((m) => m[1].replace(/<[^>]+>/g, '').replace(/&amp;/g, '&').replace(/&lt;/g, '<').replace(/&gt;/g, '>').trim());
  const count = {};
  for (const t of texts.filter((t) => (t.match(/[A-Za-z]/g) || []).length >= 3)) count[t] = (count[t] || 0) + 1;
  return Object.entries(count).filter(([, n]) => n > 1).map(([t, n]) => `${t} ×${n}`);
};

export function register(test, { sel, assert, eq, download }) {
  const both = bothSizes(test, 'words3');

  both('the speed comparison says, in the two results\' numbers, why FTA\'s verdict changes', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    // Nothing to explain without a second result.
    eq(await page.locator(sel('speed-trend')).count(), 0, 'no note without a pin');
    await page.click(sel('compare-speed'));
    await page.waitForFunction(() => /^#s2\.speed-160\./.test(location.hash));
    await waitForResults(page, 60000);
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 1);
    const note = page.locator(sel('speed-trend'));
    await note.waitFor({ timeout: 10000 });
    const text = await note.textContent();
    assert(/Why the faster train meets FTA's vibration limit although its peak force is higher/.test(text), `title: ${text}`);
    // The numbers are the results': L_V of both (the metrics table's current and pinned columns),
    // the verdict lines' states.
    const lv = await page.$$eval('[data-testid="assessment-metrics"] tbody tr', (rs) => rs.map((r) => [...r.children].map((c) => c.textContent)).find((r) => /L_V/.test(r[0]) && /RMS velocity/.test(r[0])));
    const [fast, slow] = [num(lv[1]), num(lv[2])];
    assert(fast < 72 && slow > 72, `L_V current ${fast}, pinned ${slow}`);
    assert(text.includes(`L_V is ${slow.toFixed(1)} VdB at 80 km/h and ${fast.toFixed(1)} VdB at 160 km/h`), `L_V in the note: ${text}`);
    assert(/the vibration check is not met at 80 km\/h and met at 160 km\/h/.test(text), `verdicts: ${text}`);
    // The criteria table agrees: FTA's vibration check is met at 160 km/h (its noise check is not).
    const row = await page.$$eval('[data-testid="assessment-criteria"] tbody tr', (rs) => rs.map((r) => [r.dataset.state, r.textContent]).find((r) => /FTA 2018/.test(r[1]) && /ground-borne vibration/.test(r[1])));
    eq(row[0], 'met', 'the current (160 km/h) FTA vibration row');
    // Peak forces: the 80 km/h case's 238 kN and the 160 km/h case's 339 kN (seed Fig. 4a-b).
    assert(/peak force is 339 kN against 238 kN at 80 km\/h/.test(text), `forces: ${text}`);
    // Why: the 1 s window holds (nearly) all of each passage's energy, and the band that carried most
    // of it at 80 km/h falls.
    const m = /which holds (\d+) % of the passage's energy at 80 km\/h and (\d+) % at 160 km\/h/.exec(text);
    assert(m && +m[1] >= 80 && +m[2] >= 80, `window shares: ${text}`);
    const b = /energy at the receiver is ([\d.]+) dB lower: the (\d+) Hz band, which carried (\d+) % of it at 80 km\/h, is ([\d.]+) dB lower/.exec(text);
    assert(b && +b[4] > +b[1], `band: ${text}`);
    // The same note in the Assessment card, beside the criteria.
    eq(await page.textContent(sel('speed-trend-card')), text, 'the card\'s note');
    // Unpinned, there is nothing to compare.
    await page.click(sel('unpin-all'));
    await page.waitForFunction(() => !document.querySelector('[data-testid="speed-trend"]'));
  });

  test('words3: a mouse drag across the time-history chart zooms to that time range; reset goes back', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    const canvas = page.locator(sel('canvas-assessment-history'));
    await canvas.scrollIntoViewIfNeeded();
    const passage = await velocityRows(page, download);
    const [t0, t1] = [passage[0][0], passage.at(-1)[0]];
    const box = await canvas.boundingBox();
    const y = box.y + box.height * 0.4;
    // A click is not a drag: nothing changes.
    await page.mouse.click(box.x + box.width * 0.5, y);
    eq(await page.getAttribute(sel('history-zoom-0'), 'aria-pressed'), 'true', 'still the passage after a click');
    // Drag from 40 % to 60 % of the canvas's width.
    await page.mouse.move(box.x + box.width * 0.4, y);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.5, y, { steps: 4 });
    assert(await page.isVisible(sel('selection-assessment-history')), 'the selection is drawn while dragging');
    await page.mouse.move(box.x + box.width * 0.6, y, { steps: 4 });
    await page.mouse.up();
    await page.waitForSelector(sel('history-drag-range'));
    const [, a, b] = /selected: ([−\d.e-]+) … ([−\d.e-]+) s/.exec(await page.textContent(sel('history-drag-range'))).map(num);
    // The plot spans less than the canvas (axis labels on the left): 20 % of the canvas is a bit
    // more than 20 % of the time axis, inside the passage.
    assert(a > t0 && b < t1 && b - a > 0.2 * (t1 - t0) && b - a < 0.3 * (t1 - t0), `selected ${a} … ${b} of ${t0} … ${t1}`);
    eq(await page.getAttribute(sel('history-zoom-0'), 'aria-pressed'), 'false', 'no button pressed for a dragged range');
    const zoomed = await velocityRows(page, download);
    const [z0, z1] = [zoomed[0][0], zoomed.at(-1)[0]];
    const step = passage[1][0] - passage[0][0];
    assert(z0 >= a - step && z1 <= b + step && z1 - z0 > 0.9 * (b - a), `chart ${z0} … ${z1} for ${a} … ${b}`);
    // Dragging again within the zoomed chart narrows further.
    await page.mouse.move(box.x + box.width * 0.3, y);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.7, y, { steps: 5 });
    await page.mouse.up();
    await page.waitForFunction((w) => { const m = /selected: ([−\d.e-]+) … ([−\d.e-]+) s/.exec(document.querySelector('[data-testid="history-drag-range"]').textContent); return m && parseFloat(m[2].replace('−', '-')) - parseFloat(m[1].replace('−', '-')) < w; }, b - a);
    // Reset: the passage again, with its button pressed.
    await page.click(sel('history-zoom-reset'));
    eq(await page.getAttribute(sel('history-zoom-0'), 'aria-pressed'), 'true', 'the passage after reset');
    const back = await velocityRows(page, download);
    assert(Math.abs(back[0][0] - t0) < 1e-9 && Math.abs(back.at(-1)[0] - t1) < 1e-9, `back to ${back[0][0]} … ${back.at(-1)[0]}`);
    eq(await page.locator(sel('history-zoom-reset')).count(), 0, 'no reset without a dragged range');
  });

  both('the time-history chart on the phone keeps its buttons (a finger scrolls, it does not drag)', async ({ page, url, size }) => {
    await page.goto(url);
    await waitForResults(page);
    await page.locator(sel('history-zoom')).scrollIntoViewIfNeeded();
    const buttons = await page.$$eval('[data-testid^="history-zoom-"]', (bs) => bs.map((b) => b.textContent));
    assert(buttons.includes('passage') && buttons.includes('0.2 s at the peak'), `buttons: ${buttons}`);
    // The canvas does not take the page's touch scrolling.
    const touch = await page.$eval(sel('canvas-assessment-history'), (c) => getComputedStyle(c).touchAction);
    assert(touch === 'auto' || /pan-y/.test(touch), `touch-action ${touch} (${size})`);
  });

  both('the Assessment card reads in words: no backticks, repository paths or field names', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    const text = await page.$eval(sel('card-assessment'), (c) => {
      const copy = c.cloneNode(true);
      // The chart's data table holds the CSV's series names; the prose is what is checked.
      copy.querySelectorAll('.data-table, canvas').forEach((e) => e.remove());
      return copy.innerText;
    });
    for (const raw of ['`', 'docs/', 'src/', '.md', 'source_confirmed', 'assessment.', '::']) assert(!text.includes(raw), `"${raw}" in the card: …${text.slice(Math.max(0, text.indexOf(raw) - 80), text.indexOf(raw) + 40)}…`);
    // Field names (two words or more joined by _); a formula's a_w is a symbol.
    const ids = text.match(/\b[a-z]{2,}_[a-z]{2,}(?:_[a-z0-9]+)*\b/g) || [];
    eq(ids.join(', '), '', 'snake_case identifiers in the card');
  });

  both('the sensitivity chart and its ranking name the inputs in words', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    await setupStudy(page, { keep: ['wheel-lateral_offset', 'crossing-geometry-nose_tip_lowering'], samples: 6, seed: 3, method: 'morris', workers: 2 });
    await runStudy(page, 180000);
    const chart = sel('chart-uncertainty-sensitivity');
    await page.locator(chart).scrollIntoViewIfNeeded();
    const title = await page.textContent(`${chart} figcaption`);
    // A title in words ("What moves the overall ground level"), not a metric key.
    assert(/^(What moves|Which input)/.test(title) && !/_/.test(title), `title: ${title}`);
    const fields = await page.$$eval('[data-testid="uncertainty-ranking"] tbody td:nth-child(2)', (tds) => tds.map((t) => t.textContent));
    assert(fields.length === 2 && fields.every((f) => !/[._[\]]/.test(f) && /[a-z] [a-z]/i.test(f)), `fields: ${fields.join(' | ')}`);
    const caption = await page.textContent('[data-testid="uncertainty-ranking"] caption');
    assert(/Morris/.test(caption) && !/\bmorris\b/.test(caption), `caption: ${caption}`);
    // The chart's axis names the inputs as the table does (its CSV holds the names drawn).
    const csv = (await download(page, 'csv-uncertainty-sensitivity')).text;
    for (const f of fields) assert(csv.includes(f), `"${f}" not on the chart: ${csv.split('\n').slice(0, 4).join(' / ')}`);
    assert(!/wheel\.lateral_offset|nose_tip_lowering/.test(csv), 'a field path on the chart');
    // Its legend names each entry once (the SVG export draws what the canvas draws).
    const svg = (await download(page, 'svg-uncertainty-sensitivity')).text;
    eq(repeated(svg).join(', '), '', 'legend entries drawn twice on the sensitivity chart');
  });

  both('the validation figures name each curve once in their legends', async ({ page, url }) => {
    await page.goto(url);
    await page.click(`${sel('validation-panel')} summary`);
    await page.waitForSelector(`${sel('validation-figure')} img`);
    const srcs = await page.$$eval(`${sel('validation-figure')} img`, (imgs) => imgs.map((i) => i.src));
    assert(srcs.length >= 40, `${srcs.length} figures`);
    const bad = await page.evaluate(async (list) => {
      const out = [];
      for (const src of list) out.push([src.split('/').pop(), await (await fetch(src)).text()]);
      return out;
    }, srcs);
    const repeats = bad.map(([name, svg]) => [name, repeated(svg)]).filter(([, r]) => r.length).map(([name, r]) => `${name}: ${r.join(', ')}`);
    eq(repeats.join(' | '), '', 'figures whose legend repeats an entry');
  });

  both('Cancel reads as the user\'s own act, not as a failure', async ({ page, url }) => {
    await page.goto(url);
    await waitForResults(page);
    await page.click(sel('group-vehicle') + ' > summary');
    await page.fill(sel('field-vehicle.vehicles'), '20');
    await page.press(sel('field-vehicle.vehicles'), 'Enter');
    await page.waitForFunction(() => document.querySelector('[data-testid="run-status"]').dataset.status === 'running', null, { timeout: 10000 });
    await page.click(sel('cancel'));
    await page.waitForFunction(() => /You cancelled this run/.test(document.querySelector('[data-testid="status-text"]')?.textContent || ''), null, { timeout: 10000 });
    const cls = await page.getAttribute('.run-status .status-line', 'class');
    assert(!cls.includes('bad'), `styled as a failure: ${cls}`);
    const colour = await page.$eval(sel('status-text'), (e) => getComputedStyle(e).color);
    const [r, g] = colour.match(/\d+/g).map(Number);
    assert(!(r > 150 && g < 90), `red text: ${colour}`);
    assert(!/failed|error/i.test(await page.textContent(sel('status-text'))), 'no failure wording');
  }, { allowErrors: true });
}
