// Browser tests of the three building transfer methods (din45672_3, fta, physical), registered by
// run.mjs: on the default scenario with a building preset, each method chosen in the Building card
// gives the indoor metrics the CLI gives; a pinned result compares indoors, its free field beside it;
// at 1280×800 and 390×844 (screenshots to $SHOTS, default /tmp/crossvib-building-methods-shots).
import fs from 'node:fs';
import path from 'node:path';
import { waitForResults } from './lib.mjs';

const shots = process.env.SHOTS || '/tmp/crossvib-building-methods-shots';
const PRESET = 'apartment_block_concrete';

// The CLI's numbers (run once, 2026-12-24, on this tree; the physical method's again after the
// footprint band solved with the transfer functions, 2026-12-25, b0284ee, and with the foundation's 4-point fine panels, 2026-12-25): the preset's building with its method
// replaced,
//   crossvib run --building apartment_block_concrete | jq '.scenario.receiver.building | .method="M"' > M.json
//   crossvib assess --json --building M.json
// and `crossvib assess --json` (no building) for the free field. Values: [L_V,max in VdB re 1 µin/s,
// FTA ground-borne noise in dBA, KB_Fmax in mm/s]; each method's worst case, f_e = 31.5 Hz.
const CLI = {
  din45672_3: [73.20158764663236, 53.20158764663236, 0.15283515969568123],
  fta: [65.78241766800295, 45.78241766800295, 0.0667561904524565],
  physical: [54.2217729164564, 19.221772916456402, 0.019026523683136173],
};
const FREE_FIELD = [73.78241766800296, 53.782417668002964, 0.16768396901679494];
const ROWS = ['Maximum 1 s running RMS velocity level L_V', 'Ground-borne noise estimate', 'KB_Fmax'];
const AT = 'indoors (floor of storey 2, f_e = 31.5 Hz)';
// The table shows five significant digits (verdicts::num): relative error ≤ 5e-5 of the value.
const close = (app, cli) => Math.abs(app - cli) <= 5.01e-5 * Math.abs(cli) + 1e-12;

const num = (t) => parseFloat(String(t).replace('−', '-'));

/** The metrics table: its header cells and, per metric of ROWS, the row's cells after the name. */
async function metrics(page) {
  return page.$eval('[data-testid="assessment-metrics"]', (t, names) => {
    const heads = [...t.querySelectorAll('thead th')].map((h) => h.textContent);
    const rows = [...t.querySelectorAll('tbody tr')];
    const caption = t.querySelector('caption').textContent;
    return {
      caption, heads, rows: names.map((n) => {
        const r = rows.find((x) => x.querySelector('th').textContent.startsWith(n));
        return r ? [...r.querySelectorAll('td')].map((c) => c.textContent) : null;
      }),
    };
  }, ROWS);
}

/** The column `head` of the metrics table as [L_V, noise, KB_Fmax]. */
function column(m, head) {
  const i = m.heads.indexOf(head);
  if (i < 1) throw new Error(`no column "${head}" in ${JSON.stringify(m.heads)}`);
  return m.rows.map((r) => num(r[i - 1]));
}

function expectClose(assert, got, want, what) {
  got.forEach((v, i) => assert(close(v, want[i]), `${what}, ${ROWS[i]}: app ${v}, CLI ${want[i]}`));
}

export function register(test, { sel, assert, eq }) {
  for (const [w, h] of [[1280, 800], [390, 844]]) {
    test(`building_methods: each method's indoor metrics are the CLI's; a pinned result compares indoors with its free field beside (${w}×${h})`, async ({ page, url, log }) => {
      await page.setViewportSize({ width: w, height: h });
      await page.goto(url);
      await waitForResults(page);
      // Pin the free-field result first: the comparison then holds a result without a building.
      await page.click(sel('pin'));
      await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 1);
      const freePin = await page.inputValue('[data-testid="pin-item"] input');
      const rerun = async (act) => {
        const before = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
        await act();
        await page.waitForFunction((v) => window.crossvibTest.state().resultsVersion > v, before, { timeout: 90000 });
        await waitForResults(page, 90000);
      };
      await rerun(() => page.selectOption(sel('building-preset'), PRESET));
      for (const method of ['din45672_3', 'fta', 'physical']) {
        if (await page.inputValue(sel('field-receiver.building.method')) !== method) {
          await rerun(() => page.selectOption(sel('field-receiver.building.method'), method));
        }
        eq(await page.inputValue(sel('field-receiver.building.method')), method, 'method chosen');
        const at = await page.textContent(sel('assessment-at'));
        assert(at.includes(`Evaluated: ${AT}`), `${method}: ${at}`);
        const m = await metrics(page);
        expectClose(assert, column(m, 'current, indoors'), CLI[method], `${method} indoors`);
        expectClose(assert, column(m, 'free field'), FREE_FIELD, `${method} free field`);
        expectClose(assert, column(m, freePin), FREE_FIELD, `${method}: the pinned free-field result`);
        log(`${method}: indoors ${column(m, 'current, indoors').join(', ')} (free field ${column(m, 'free field').join(', ')})`);
        if (method === 'din45672_3') {
          await page.locator(sel('card-building')).scrollIntoViewIfNeeded();
          fs.mkdirSync(shots, { recursive: true });
          await page.locator(sel('card-building')).screenshot({ path: path.join(shots, `building-${method}-${w}.png`) });
        }
      }
      // Pin the physical method's result; with FTA's current, the table compares indoors: the pin's
      // floor values (its column says indoors) and its free field beside them.
      await page.click(sel('pin'));
      await page.waitForFunction(() => document.querySelectorAll('[data-testid="pin-item"]').length === 2);
      const physPin = await page.$$eval('[data-testid="pin-item"] input', (e) => e[1].value);
      await rerun(() => page.selectOption(sel('field-receiver.building.method'), 'fta'));
      const m = await metrics(page);
      assert(/indoors/.test(m.caption), `caption: ${m.caption}`);
      const heads = ['metric', 'current, indoors', 'free field', freePin, `${physPin}, indoors`, `${physPin}, free field`, 'unit', 'standard'];
      eq(JSON.stringify(m.heads), JSON.stringify(heads), 'comparison columns');
      expectClose(assert, column(m, 'current, indoors'), CLI.fta, 'current (fta) indoors');
      expectClose(assert, column(m, `${physPin}, indoors`), CLI.physical, 'pinned physical indoors');
      expectClose(assert, column(m, `${physPin}, free field`), FREE_FIELD, 'pinned physical free field');
      expectClose(assert, column(m, freePin), FREE_FIELD, 'pinned free field');
      // Back to no building: the pinned building's column still says indoors, the current's does not.
      await rerun(() => page.selectOption(sel('building-preset'), 'none'));
      const n = await metrics(page);
      assert(n.heads.includes('current') && n.heads.includes(`${physPin}, indoors`), `heads without a building: ${JSON.stringify(n.heads)}`);
      expectClose(assert, column(n, 'current'), FREE_FIELD, 'current free field');
      expectClose(assert, column(n, `${physPin}, indoors`), CLI.physical, 'pinned physical indoors, current free field');
      await rerun(() => page.selectOption(sel('building-preset'), PRESET));
      await rerun(() => page.selectOption(sel('field-receiver.building.method'), 'fta'));
      const { sw, iw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, iw: window.innerWidth }));
      assert(sw <= iw, `page is ${sw}px wide in a ${iw}px viewport`);
      await page.locator(sel('assessment-metrics')).scrollIntoViewIfNeeded();
      await page.locator(sel('assessment-metrics')).screenshot({ path: path.join(shots, `comparison-${w}.png`) });
    });
  }

  // The map's metric "as if this building stood here" by the physical method: each point takes its
  // own footprint average, so at the receiver it is the single run's indoor L_V (it was the plane
  // wave's sinc, 15 dB below), and the map's results carry no warning about it.
  test('building_methods: the map by the physical method reads the indoor L_V at the receiver', async ({ page, url, log }) => {
    await page.goto(url);
    await waitForResults(page);
    const before = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
    await page.selectOption(sel('building-preset'), PRESET);
    await page.waitForFunction((v) => window.crossvibTest.state().resultsVersion > v, before, { timeout: 90000 });
    await waitForResults(page, 90000);
    const again = await page.evaluate(() => window.crossvibTest.state().resultsVersion);
    await page.selectOption(sel('field-receiver.building.method'), 'physical');
    await page.waitForFunction((v) => window.crossvibTest.state().resultsVersion > v, again, { timeout: 90000 });
    await waitForResults(page, 90000);
    const single = column(await metrics(page), 'current, indoors')[0];
    assert(close(single, CLI.physical[0]), `the single run's indoor L_V ${single} against the CLI's ${CLI.physical[0]}`);
    const maps = () => page.evaluate(() => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length);
    await page.waitForFunction(() => window.crossvibTest.state().events.some((e) => e[0] === 'map:1:2'), null, { timeout: 90000 });
    const n0 = await maps();
    await page.selectOption(sel('map-band'), 'metric:fta_lv_max_vdb');
    await page.waitForFunction((n) => window.crossvibTest.state().events.filter((e) => e[0] === 'map:1:2').length > n, n0, { timeout: 120000 });
    const atReceiver = num(await page.getAttribute(sel('map-at-receiver'), 'data-level'));
    log(`physical: map L_V at the receiver ${atReceiver}, single run ${single}`);
    assert(Math.abs(atReceiver - single) <= 0.1, `map L_V at the receiver ${atReceiver} vs the single run's indoor ${single}`);
    const card = await page.textContent(sel('card-map'));
    assert(!/plane wave/.test(card), 'the map card warns of no plane-wave simplification');
    // The card says the metric is indoors, by which method; the overall level is not.
    const indoors = await page.textContent(sel('map-indoors'));
    assert(/^Indoors: .*storey 2 .*Physical \(teaching model\).*free field/.test(indoors), `indoor note: ${indoors}`);
    await page.selectOption(sel('map-band'), 'overall');
    await page.waitForFunction(() => !document.querySelector('[data-testid="map-indoors"]'), null, { timeout: 10000 });
  });
}
