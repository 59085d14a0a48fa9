//! Helpers the benchmarks share.

/// User + system CPU time of this process [ms], from /proc/self/stat (clock ticks of 10 ms).
#[allow(dead_code)] // not every benchmark reads it
pub fn cpu_ms() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return f64::NAN };
    let Some(rest) = stat.rsplit(')').next() else { return f64::NAN };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
    (tick(11) + tick(12)) * 10.0
}

/// The minimum wall time of `reps` calls of `f` [ms] (the figure to compare on a shared machine).
#[allow(dead_code)] // not every benchmark times this way
pub fn min_ms<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    (0..reps)
        .map(|_| {
            let t = std::time::Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

/// CPU time of the calling thread [ms], from /proc/thread-self/schedstat.
#[allow(dead_code)]
pub fn thread_cpu_ms() -> f64 {
    schedstat_ms(std::path::Path::new("/proc/thread-self/schedstat"))
}

fn schedstat_ms(path: &std::path::Path) -> f64 {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.split_whitespace().next().and_then(|v| v.parse::<u64>().ok()).map_or(f64::NAN, |ns| ns as f64 * 1e-6)
}

/// CPU time of the live threads of this process [ms], from /proc/self/task/*/schedstat (ns; a
/// thread that has exited is not counted, so compare readings around work on one thread pool).
#[allow(dead_code)]
pub fn tasks_cpu_ms() -> f64 {
    let Ok(dir) = std::fs::read_dir("/proc/self/task") else { return f64::NAN };
    dir.flatten().map(|t| schedstat_ms(&t.path().join("schedstat"))).sum()
}
