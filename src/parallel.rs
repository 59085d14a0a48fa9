//! Work in parallel natively (rayon threads) and in turn in the browser's worker, which has one
//! thread: one place for the `cfg(target_arch = "wasm32")` split.

/// Maps the items in parallel natively (rayon) and in order in the browser's worker.
#[cfg(not(target_arch = "wasm32"))]
pub fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    items.par_iter().map(f).collect()
}

#[cfg(target_arch = "wasm32")]
pub fn par_map<T, R>(items: &[T], f: impl Fn(&T) -> R) -> Vec<R> {
    items.iter().map(f).collect()
}

/// `a` on a rayon thread beside `main` on the calling thread (which may report progress) natively,
/// one after the other in the browser's worker. `a`'s result is `None` only if it did not run.
#[cfg(not(target_arch = "wasm32"))]
pub fn beside<A: Send, B>(a: impl FnOnce() -> A + Send, main: impl FnOnce() -> B) -> (Option<A>, B) {
    let mut out = None;
    // The scope returns once its spawned work is done.
    let b = rayon::in_place_scope(|sc| {
        sc.spawn(|_| out = Some(a()));
        main()
    });
    (out, b)
}

#[cfg(target_arch = "wasm32")]
pub fn beside<A, B>(a: impl FnOnce() -> A, main: impl FnOnce() -> B) -> (Option<A>, B) {
    (Some(a()), main())
}

/// `a` and `b` in parallel natively (`rayon::join`), one after the other in the browser's worker.
#[cfg(not(target_arch = "wasm32"))]
pub fn join<A: Send, B: Send>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B + Send) -> (A, B) {
    rayon::join(a, b)
}

#[cfg(target_arch = "wasm32")]
pub fn join<A, B>(a: impl FnOnce() -> A, b: impl FnOnce() -> B) -> (A, B) {
    (a(), b())
}
