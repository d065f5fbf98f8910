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
    // One rayon job per point. By default rayon hands a worker a run of consecutive points
    // that it then works through alone, so when most points of a sweep are kept (finished
    // earlier) the few left to run could share one worker while the other cores idle.
    Ok(pool.install(|| points.par_iter().with_max_len(1).map(&job).collect()))
}

#[cfg(test)]
mod tests {
    use super::run_parallel;
    use std::sync::mpsc;
    use std::sync::Mutex;
    use std::time::Duration;

    /// The last two of twelve points can only finish if they run at the same time: each
    /// waits for the other to start. Ten instant points before them are what a sweep with
    /// kept points looks like. Before points were one job each, rayon gave the last points
    /// to one worker in a row, and the first of them waited in vain. The wait is a liveness
    /// bound (so that the test fails rather than hangs), not a measure of speed.
    #[test]
    fn the_points_left_to_run_run_side_by_side_on_two_threads() {
        let (tx_a, rx_a) = mpsc::channel::<()>();
        let (tx_b, rx_b) = mpsc::channel::<()>();
        // Whichever of the two starts first takes one end pair, the other the crossed pair.
        let ends = Mutex::new(vec![(tx_a, rx_b), (tx_b, rx_a)]);
        let points: Vec<usize> = (0..12).collect();
        let met = run_parallel(&points, 2, |&i| {
            if i < 10 {
                return true;
            }
            let (tell, hear) = ends.lock().unwrap().pop().unwrap();
            tell.send(()).unwrap();
            hear.recv_timeout(Duration::from_secs(60)).is_ok()
        })
        .unwrap();
        assert_eq!(met, vec![true; 12]);
    }
}
