// CPU time [ms] of the Chromium launched by this node process, per thread, from
// /proc/*/task/*/schedstat (the time on a CPU; unlike the wall clock it hardly grows with the
// other programs' load): Map of "pid/tid" → [kind, ms], kind "worker" (a Web Worker's thread,
// "DedicatedWorker…"), "main" (the processes' main threads, the page's among them) or "other".
import fs from 'node:fs';

export function cpuMs() {
  const parent = new Map();
  for (const d of fs.readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try { const st = fs.readFileSync(`/proc/${d}/stat`, 'utf8'); parent.set(Number(d), Number(st.slice(st.lastIndexOf(')') + 2).split(' ')[1])); } catch { /* gone */ }
  }
  const ours = (p) => { for (let i = 0; i < 64 && p > 1; i++) { if (p === process.pid) return true; p = parent.get(p) || 0; } return false; };
  const threads = new Map();
  for (const pid of parent.keys()) {
    if (pid === process.pid || !ours(pid)) continue;
    let tasks = [];
    try { tasks = fs.readdirSync(`/proc/${pid}/task`); } catch { continue; }
    for (const t of tasks) {
      try {
        const name = fs.readFileSync(`/proc/${pid}/task/${t}/comm`, 'utf8').trim();
        const ns = Number(fs.readFileSync(`/proc/${pid}/task/${t}/schedstat`, 'utf8').split(' ')[0]);
        threads.set(`${pid}/${t}`, [name.startsWith('DedicatedWorker') ? 'worker' : name === 'chromium' ? 'main' : 'other', ns / 1e6]);
      } catch { /* gone */ }
    }
  }
  return threads;
}

// Per thread, the CPU time since the sample `a` [ms] ([key, kind, ms]; a thread that started since
// counts in full, one that ended counts nothing).
export function cpuSince(a) {
  return [...cpuMs()].map(([t, [kind, ms]]) => [t, kind, ms - ((a.get(t) || [kind, 0])[1])]);
}
