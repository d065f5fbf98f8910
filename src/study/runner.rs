//! Independent state points on all cores.
//!
//! Each state point is a serial, deterministic run; a sweep only decides which thread runs
//! which point. Results come back in the order of the points, so a sweep gives the same
//! results whatever the thread count.

/// Run `job` on every point with `threads` worker threads (0: one per core) and return the
/// results in the order of `points`.
pub fn run_parallel<P, R, F>(points: &[P], threads: usize, job: F) -> Result<Vec<R>, String>
where
    P: Sync,
    R: Send,
    F: Fn(&P) -> R + Sync,
{
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} worker threads: {e}"))?;
    Ok(pool.install(|| points.par_iter().map(&job).collect()))
}
