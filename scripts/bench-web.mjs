#!/usr/bin/env node
// Web benchmark (not a test): in headless Chromium, the time from navigation to the first complete
// results, from an edit (a number typed and committed) to updated plots, per edit kind (speed, crossing
// geometry, soil), and from the edit to the first plots of the partial results (stages 0–2, drawn while
// stage 3 runs); the CPU time of Chromium's threads per edit and for the first results; the same
// edits on a worker alone; a first and a repeat visit in one on-disk profile; the download sizes of
// dist/. Serves dist/ (build it first: trunk build --release --offline).
// Usage: node scripts/bench-web.mjs [DIST] [RUNS] [WORKER_RUNS]
// Diagnosis only: BENCH_JS_FLAGS (V8 flags), BENCH_MAP_EVENTS=1 (per edit: the map's events and the
// busy worker threads), BENCH_SCENARIO (the default scenario's JSON instead of `crossvib defaults`),
// BENCH_PROFILE=N (a CPU profile of the page's main thread over the first page's edits, through CDP's
// Profiler: per edit kind, the N functions with the most self and total time; wasm functions carry
// names only in a build that keeps them, e.g. trunk's data-keep-debug).
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { execFileSync } from 'node:child_process';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const lib = await import(path.join(here, '../tests/e2e/lib.mjs'));
const dist = path.resolve(process.argv[2] || path.join(here, '../dist'));
const runs = Number(process.argv[3] || 7);
const workerRuns = Number(process.argv[4] || 7);

// CPU time [ms] of this benchmark's Chromium per thread, by kind (tests/e2e/cpu.mjs): the workers'
// threads, the processes' main threads (the page's and the browser's) and the rest (V8's compile
// threads among them); unlike wall clock, it does not grow with the other programs' load (much).
const { cpuMs } = await import(path.join(here, '../tests/e2e/cpu.mjs'));
// CPU time since the sample `a`, by kind of thread; a thread that ended since counts nothing (its
// time is lost), one that started counts in full. `busy`: worker threads that ran more than 5 ms.
const cpuSince = (a) => {
  const out = { worker: 0, main: 0, other: 0, busy: 0 };
  for (const [t, [kind, ms]] of cpuMs()) {
    const d = ms - ((a.get(t) || [kind, 0])[1]);
    out[kind] += d;
    if (kind === 'worker' && d > 5) out.busy++;
  }
  return out;
};

// BENCH_PROFILE: self and total time [ms] per function (name and script) of a CDP CPU profile.
function profileTop(profile, n) {
  const byId = new Map(profile.nodes.map((x) => [x.id, x]));
  const parent = new Map();
  for (const x of profile.nodes) for (const c of x.children || []) parent.set(c, x.id);
  const key = (x) => `${x.callFrame.functionName || '(anonymous)'} ${(x.callFrame.url || '').split('/').pop()}`.trim();
  const self = new Map(), total = new Map();
  profile.samples.forEach((id, i) => {
    const dt = (profile.timeDeltas[i + 1] ?? 0) / 1000;
    const x = byId.get(id);
    self.set(key(x), (self.get(key(x)) || 0) + dt);
    const seen = new Set();
    for (let y = id; y !== undefined; y = parent.get(y)) { const k = key(byId.get(y)); if (!seen.has(k)) { seen.add(k); total.set(k, (total.get(k) || 0) + dt); } }
  });
  const top = (m) => [...m].sort((a, b) => b[1] - a[1]).slice(0, n).map(([k, ms]) => `    ${ms.toFixed(1).padStart(8)} ms  ${k}`).join('\n');
  return `  self time:\n${top(self)}\n  total time:\n${top(total)}`;
}
const profiles = [];
const median = (a) => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]; };
const fmt = (a) => `median ${median(a).toFixed(0)} ms (min ${Math.min(...a).toFixed(0)}, max ${Math.max(...a).toFixed(0)}, n = ${a.length})`;

const srv = await lib.serve(dist);
// BENCH_JS_FLAGS (diagnosis, never the fix): V8 flags, e.g. "--no-liftoff" (every function compiled
// by TurboFan up front) to tell how much of a figure is code still in the baseline tier.
const jsFlags = process.env.BENCH_JS_FLAGS ? [`--js-flags=${process.env.BENCH_JS_FLAGS}`] : [];
const browser = await lib.launch(jsFlags);
// The edits, each committed like a user does (a value typed into its number box): the speed (stages
// 1–3 and the assessment rerun), the crossing geometry (every stage) and the soil (stage 3 and the
// assessment). Three values each, back and forth so that no edit is a cache hit.
const EDITS = [
  ['speed', 'field-speed', [100, 120, 90]],
  ['geometry', 'field-crossing.geometry.nose_tip_lowering', [0.004, 0.008, 0.006]],
  ['soil', 'soil-0-shear_wave_speed', [170, 210, 180]],
];
const first = [], firstWall = [], edit = [], chain = [], editChain = [], early = [], partialReply = [], request = [], doneReply = [], stages = {};
const byKind = {};
const firstCpu = { worker: [], main: [], other: [] };
for (let i = 0; i < runs; i++) {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await ctx.newPage();
  const c0 = cpuMs();
  const t0 = Date.now();
  await page.goto(srv.url);
  await lib.waitForResults(page, 60000);
  firstWall.push(Date.now() - t0);
  const c = cpuSince(c0);
  for (const w of Object.keys(firstCpu)) firstCpu[w].push(c[w]);
  const s = await page.evaluate(() => window.crossvibTest.state());
  first.push(s.firstResultsMs); // performance.now() at the first results: ms since navigation start
  chain.push(s.lastRunMs);
  // Edits: commit a new value and wait for the results of that version and a repaint after them.
  const cdp = process.env.BENCH_PROFILE && i === 0 ? await ctx.newCDPSession(page) : null;
  if (cdp) { await cdp.send('Profiler.enable'); await cdp.send('Profiler.setSamplingInterval', { interval: 250 }); }
  for (const [kind, field, values] of EDITS) {
  if (cdp) await cdp.send('Profiler.start');
  for (const v of values) {
    const c0 = cpuMs();
    const dt = await page.evaluate(async ([field, v]) => {
      const box = document.querySelector(`[data-testid="${field}"]`);
      if (!box) throw new Error(`no field ${field}`);
      const t = performance.now();
      box.value = String(v);
      box.dispatchEvent(new Event('change', { bubbles: true }));
      const want = window.crossvibTest.state().version;
      let partial = null;
      await new Promise((resolve, reject) => {
        const until = performance.now() + 30000;
        const tick = () => {
          const s = window.crossvibTest.state();
          if (partial === null && s.partialVersion === want && s.lastPaintMs > t) partial = s.lastPaintMs - t;
          if (s.resultsVersion === want && s.lastPaintMs > t) resolve();
          else if (performance.now() > until) reject(new Error('timeout'));
          else requestAnimationFrame(tick);
        };
        tick();
      });
      const s = window.crossvibTest.state();
      // From the app's event log: the partial reply, and the last chart painted for it before the
      // complete reply came (the rAF polling above may miss that moment).
      const ev = (s.events || []).filter((e) => e[1] === want);
      const pi = ev.findIndex((e) => e[0] === 'partial');
      const di = ev.findIndex((e) => e[0] === 'done');
      const painted = pi < 0 ? [] : ev.slice(pi + 1, di < 0 ? undefined : di).filter((e) => e[0].startsWith('paint:')).map((e) => e[2] - t);
      return {
        total: s.lastPaintMs - t,
        run: s.lastRunMs,
        early: painted.length ? Math.max(...painted) : partial,
        partialReply: pi < 0 ? null : ev[pi][2] - t,
        request: ev.findIndex((e) => e[0] === 'request') < 0 ? null : ev[ev.findIndex((e) => e[0] === 'request')][2] - t,
        doneReply: di < 0 ? null : ev[di][2] - t,
        timing: JSON.parse(s.timingJson || '{}'),
        // The map's events during the edit (a map running beside the edit's run).
        maps: (s.events || []).filter((e) => e[0].startsWith('map:') && e[2] > t).map((e) => e[0]),
      };
    }, [field, v]);
    const c = cpuSince(c0);
    if (process.env.BENCH_MAP_EVENTS) console.error(`${kind} ${v}: map events ${dt.maps.join(' ') || 'none'}; workers busy ${c.busy}`);
    const k = (byKind[kind] ||= { edit: [], run: [], stages: {}, cpu: { worker: [], main: [], other: [], busy: [] } });
    for (const w of Object.keys(k.cpu)) k.cpu[w].push(c[w]);
    k.edit.push(dt.total);
    k.run.push(dt.run);
    for (const [st, ms] of Object.entries(dt.timing)) (k.stages[st] ||= []).push(ms);
    if (kind !== 'speed') continue; // the overall figures below: speed edits, as before
    edit.push(dt.total);
    editChain.push(dt.run);
    if (dt.early !== null) early.push(dt.early);
    if (dt.partialReply !== null) partialReply.push(dt.partialReply);
    if (dt.request !== null) request.push(dt.request);
    if (dt.doneReply !== null) doneReply.push(dt.doneReply);
    for (const [k, ms] of Object.entries(dt.timing)) (stages[k] ||= []).push(ms);
  }
  if (cdp) profiles.push([kind, values.length, (await cdp.send('Profiler.stop')).profile]);
  }
  await ctx.close();
}
// The worker's whole chain without a cache, as `cargo bench --bench chain` runs it natively ("chain,
// all stages, no cache"): a worker started the app's way (its loader script) on a blank page of the
// same origin, one warm-up run (compilation and tier-up), then `runs` runs on fresh chains.
const blank = await browser.newPage();
await blank.goto(srv.url + 'blank-page-for-the-worker-benchmark');
// The same edits on a worker alone (no page drawing or decoding beside it): its cached chain as in
// the app, the messages as the app receives them (progress, partial, rest), CPU time of the worker
// threads per edit; `cargo bench --bench edit` is the native counterpart.
const alone = [];
{
  // The default scenario, as the CLI writes it (the same source tree), or from BENCH_SCENARIO.
  const base = JSON.parse(process.env.BENCH_SCENARIO ? fs.readFileSync(process.env.BENCH_SCENARIO, 'utf8')
    : execFileSync('cargo', ['run', '--release', '--quiet', '-p', 'crossvib-cli', '--', 'defaults'], { cwd: path.join(here, '..'), encoding: 'utf8' }));
  await blank.evaluate(async () => {
    const js = new URL('./worker.js', location.href).href, wasm = new URL('./worker_bg.wasm', location.href).href;
    const src = `importScripts(${JSON.stringify(js)});\nwasm_bindgen({ module_or_path: ${JSON.stringify(wasm)} });\n`;
    const w = new Worker(URL.createObjectURL(new Blob([src], { type: 'application/javascript' })));
    await new Promise((resolve) => { w.onmessage = (ev) => { if (typeof ev.data === 'string' && JSON.parse(ev.data).kind === 'ready') resolve(); }; });
    window.benchWorker = w;
  });
  const set = (o, p, v) => { const k = p.replace(/\[(\d+)\]/g, '.$1').split('.'); let x = o; for (const q of k.slice(0, -1)) x = x[q]; x[k[k.length - 1]] = v; };
  const SI = { speed: (v) => v / 3.6 };
  const runs = [['first', null, null], ...EDITS.flatMap(([kind, field, values]) => values.map((v) => [kind, field, v]))];
  let id = 1;
  for (const [kind, field, v] of runs) {
    const sc = structuredClone(base);
    if (field) set(sc, { 'field-speed': 'speed', 'field-crossing.geometry.nose_tip_lowering': 'crossing.geometry.nose_tip_lowering', 'soil-0-shear_wave_speed': 'soil[0].shear_wave_speed' }[field], (SI[kind] || ((x) => x))(v));
    const c0 = cpuMs();
    const ms = await blank.evaluate(([text, id]) => new Promise((resolve, reject) => {
      const w = window.benchWorker, t = performance.now();
      w.onmessage = (ev) => {
        if (typeof ev.data === 'string') { const m = JSON.parse(ev.data); if (m.kind === 'failed' || m.kind === 'bad_request') reject(new Error(ev.data)); return; }
        const b = new Uint8Array(ev.data.buffer || ev.data);
        if (b[8] !== 1) resolve(performance.now() - t); // not the Partial: the last message of the run
      };
      w.postMessage(text);
    }), [JSON.stringify({ kind: 'run', id, scenario: sc }), id]);
    id++;
    alone.push([kind, ms, cpuSince(c0).worker]);
  }
  await blank.evaluate(() => window.benchWorker.terminate());
}
const bench = await blank.evaluate(async (runs) => {
  const js = new URL('./worker.js', location.href).href, wasm = new URL('./worker_bg.wasm', location.href).href;
  const src = `importScripts(${JSON.stringify(js)});\nwasm_bindgen({ module_or_path: ${JSON.stringify(wasm)} });\n`;
  const w = new Worker(URL.createObjectURL(new Blob([src], { type: 'application/javascript' })));
  const reply = (kind) => new Promise((resolve, reject) => {
    w.onmessage = (ev) => {
      if (typeof ev.data !== 'string') return;
      const m = JSON.parse(ev.data);
      if (m.kind === kind) resolve(m);
      else if (m.kind === 'failed' || m.kind === 'panic' || m.kind === 'bad_request') reject(new Error(ev.data));
    };
  });
  await reply('ready');
  w.postMessage(JSON.stringify({ kind: 'bench', id: 1, runs: 1 }));
  const warm = await reply('bench');
  w.postMessage(JSON.stringify({ kind: 'bench', id: 2, runs }));
  const m = await reply('bench');
  // A long train (cargo bench --bench chain: "chain, 20 vehicle(s), no cache").
  w.postMessage(JSON.stringify({ kind: 'bench', id: 3, runs: 3, vehicles: 20 }));
  const long = await reply('bench');
  // The plain line's share (issue 25: at most 20 % of a run): the preset with ISO 3095 roughness.
  w.postMessage(JSON.stringify({ kind: 'bench', id: 4, runs, plain_line: true }));
  const plain = await reply('bench');
  // The building's share (issue 22: at most 10 % of a run): the apartment block by a table method
  // and by the physical one (whose footprint average the worker computes in turn, one thread).
  const housed = {};
  for (const [method, i] of [['din45672_3', 5], ['physical', 6]]) {
    w.postMessage(JSON.stringify({ kind: 'bench', id: i, runs, building: method }));
    housed[method] = (await reply('bench')).total_ms;
  }
  w.terminate();
  return { warm: warm.total_ms[0], warmStages: warm.stages_ms, total: m.total_ms, stages: m.stages_ms, long: long.total_ms, plain: plain.total_ms, housed };
}, workerRuns);
await blank.close();
await browser.close();
await srv.close();
// A first and a repeat visit in one profile kept on disk, served cacheably (as a static host does):
// whether the HTTP cache and V8's wasm code cache (compiled, tiered-up code) serve the second visit.
// Between the two the first page stays open a while (V8 writes the code cache once enough code is
// optimized) and is closed.
const visits = [];
{
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'crossvib-bench-profile-'));
  const cached = await lib.serve(dist, { cache: true });
  const ctx = await lib.launchPersistent(dir, jsFlags);
  for (let i = 0; i < 2; i++) {
    const page = await ctx.newPage();
    const c0 = cpuMs();
    await page.goto(cached.url);
    await lib.waitForResults(page, 60000);
    const s = await page.evaluate(() => window.crossvibTest.state());
    visits.push({ first: s.firstResultsMs, run: s.lastRunMs, cpu: cpuSince(c0).worker });
    if (i === 0) await new Promise((r) => setTimeout(r, 5000));
    await page.close();
  }
  await ctx.close();
  await cached.close();
  fs.rmSync(dir, { recursive: true, force: true });
}
console.log(`navigation → first complete results (in-page clock): ${fmt(first)}`);
console.log(`navigation → first complete results (wall clock, incl. page load): ${fmt(firstWall)}`);
console.log(`  of which the first worker run (request → reply): ${fmt(chain)}`);
console.log(`  CPU time, navigation → first complete results (medians, ms): worker threads ${median(firstCpu.worker).toFixed(0)}, main threads ${median(firstCpu.main).toFixed(0)}, other threads ${median(firstCpu.other).toFixed(0)}`);
for (const [i, v] of visits.entries()) console.log(`${i ? 'repeat' : 'first'} visit (one profile on disk, cacheable server): navigation → first complete results ${v.first.toFixed(0)} ms; first worker run ${v.run.toFixed(0)} ms; CPU of the worker threads ${v.cpu.toFixed(0)} ms`);
console.log(`edit → updated plots: ${fmt(edit)}`);
console.log(`  of which the worker run (request → reply): ${fmt(editChain)}`);
console.log(`edit → partial plots (stages 0–2 drawn, stage 3 still running): ${early.length ? fmt(early) : 'none seen'}`);
console.log(`  of which edit → partial reply received: ${partialReply.length ? fmt(partialReply) : 'none seen'}`);
if (request.length) console.log(`  edit → request sent to the worker: ${fmt(request)}; edit → complete reply received: ${fmt(doneReply)}`);
console.log(`  worker stage timings on the edits (wasm): ${Object.entries(stages).map(([k, v]) => `${k} ${median(v).toFixed(0)}`).join(', ')} ms (medians)`);
for (const [kind, k] of Object.entries(byKind)) {
  console.log(`edit latency, ${kind} edit → updated plots: ${fmt(k.edit)}; worker run ${fmt(k.run)}`);
  console.log(`  CPU time per edit (medians, ms): worker threads ${median(k.cpu.worker).toFixed(0)}, main threads ${median(k.cpu.main).toFixed(0)}, other threads ${median(k.cpu.other).toFixed(0)}; worker threads busy (> 5 ms) ${median(k.cpu.busy)}`);
  console.log(`  its stages (medians, ms): ${Object.entries(k.stages).filter(([st]) => st !== 'total').map(([st, v]) => `${st} ${median(v).toFixed(0)}`).join(', ')}`);
}
for (const [kind, n, p] of profiles) console.log(`profile of the page's main thread, ${n} ${kind} edits (BENCH_PROFILE):\n${profileTop(p, Number(process.env.BENCH_PROFILE) || 25)}`);
// What a first visit downloads: each wasm and script of dist/, raw and gzip -9.
for (const f of fs.readdirSync(dist).filter((f) => /\.(wasm|js)$/.test(f)).sort()) {
  const b = fs.readFileSync(path.join(dist, f));
  console.log(`download: ${f} ${(b.length / 1e6).toFixed(2)} MB (gzip ${(zlib.gzipSync(b, { level: 9 }).length / 1e6).toFixed(2)} MB)`);
}
const minOf = (a) => Math.min(...a);
console.log(`worker: whole chain, no cache (fresh chain per run, after one warm-up run of ${bench.warm.toFixed(0)} ms): ${fmt(bench.total)}`);
console.log(`  the warm-up run's stages (ms): ${Object.entries(bench.warmStages).map(([k, v]) => `${k} ${v[0].toFixed(1)}`).join(', ')}`);
console.log(`  stages (min ms): ${Object.entries(bench.stages).map(([k, v]) => `${k} ${minOf(v).toFixed(1)}`).join(', ')}`);
console.log(`worker: 20 vehicles, no cache: ${fmt(bench.long)}`);
console.log(`worker: with the plain line (plain-line-iso3095), no cache: ${fmt(bench.plain)}; the plain line adds ${(100 * (median(bench.plain) / median(bench.total) - 1)).toFixed(1)} % (medians), ${(100 * (minOf(bench.plain) / minOf(bench.total) - 1)).toFixed(1)} % (minima)`);
for (const [method, t] of Object.entries(bench.housed)) {
  console.log(`worker: with a building (apartment block, ${method}), no cache: ${fmt(t)}; the building adds ${(100 * (median(t) / median(bench.total) - 1)).toFixed(1)} % (medians), ${(100 * (minOf(t) / minOf(bench.total) - 1)).toFixed(1)} % (minima)`);
}
for (const kind of [...new Set(alone.map((a) => a[0]))]) {
  const a = alone.filter((x) => x[0] === kind);
  console.log(`worker alone (no page beside it), ${kind}${kind === 'first' ? ' run' : ' edit'} → last message: ${fmt(a.map((x) => x[1]))}; CPU of the worker threads median ${median(a.map((x) => x[2])).toFixed(0)} ms`);
}
console.log('  compare with "chain, all stages, no cache", its stages and "chain, 20 vehicle(s)" in `cargo bench --bench chain` (make bench-side prints both)');
