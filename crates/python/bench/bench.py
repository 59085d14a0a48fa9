"""The Python package's costs (`make bench-python`; not a test: the figures depend on the machine).

1. The Python call over the native run: `crossvib.run(s)`'s wall time against the chain's own
   wall time inside it (Results `timing_ms.total`, measured in Rust), fresh chain each call,
   the median of the per-call ratios; the scenario crosses as JSON, Results stay native.
2. A 64-sample study (`crossvib.study.uncertainty`) on a LocalCluster of one and of two worker
   processes (one thread each, rayon held to one thread per worker so that a worker is a core),
   the same chunks of 8 runs, the best of `--repeat` timings each.
"""

import argparse
import json
import statistics
import time

import crossvib
import crossvib.study


def call_overhead(repeat: int) -> dict:
    s = crossvib.defaults()
    crossvib.run(s)  # warm the page cache and the allocator
    ratios, walls, natives = [], [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = crossvib.run(s)
        wall = (time.perf_counter() - t0) * 1e3
        native = r.section("timing_ms")["total"]
        walls.append(wall)
        natives.append(native)
        ratios.append(wall / native)
    return {"runs": repeat, "median_wall_ms": statistics.median(walls), "median_native_ms": statistics.median(natives), "median_overhead_pct": (statistics.median(ratios) - 1) * 100}


def _cpu_s() -> float:
    import resource

    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def study_speedup(samples: int, repeat: int) -> dict:
    from distributed import Client, LocalCluster

    vary = {"wheel.lateral_offset": "uniform:-0.003:0.003", "crossing.geometry.nose_tip_lowering": "normal:0.005:0.0005"}
    best, cores = {}, {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, env={"RAYON_NUM_THREADS": "1"}) as cluster, Client(cluster) as client:
            client.wait_for_workers(workers)
            times = []
            for k in range(repeat):
                cpu0 = sum(client.run(_cpu_s).values())
                t0 = time.perf_counter()
                # A new seed each repeat: Dask would otherwise serve the pure tasks from memory.
                res = crossvib.study.uncertainty(crossvib.defaults(), vary, samples, seed=100 + k, method="lhs", client=client, chunk=8)
                times.append(time.perf_counter() - t0)
                assert res.to_dict()["runs"] == samples
                # The cores the workers got: their CPU seconds over the wall time.
                cores[workers] = (sum(client.run(_cpu_s).values()) - cpu0) / times[-1]
            best[workers] = min(times)
    return {"samples": samples, "one_worker_s": best[1], "two_workers_s": best[2], "speedup": best[1] / best[2], "cores_one": cores[1], "cores_two": cores[2]}


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--calls", type=int, default=15)
    p.add_argument("--samples", type=int, default=64)
    p.add_argument("--repeat", type=int, default=2)
    a = p.parse_args()
    c = call_overhead(a.calls)
    print(f"python call: median {c['median_wall_ms']:.1f} ms, native chain {c['median_native_ms']:.1f} ms, overhead {c['median_overhead_pct']:+.2f} % (budget 5 %)")
    s = study_speedup(a.samples, a.repeat)
    print(f"study of {s['samples']} samples: one worker {s['one_worker_s']:.2f} s, two workers {s['two_workers_s']:.2f} s, speed-up {s['speedup']:.2f}x (budget 1.6x); the workers got {s['cores_one']:.2f} and {s['cores_two']:.2f} cores")
    print(json.dumps({"call": c, "study": s}))
