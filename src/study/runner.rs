//! Independent state points on all cores.
//!
//! Each state point is a serial, deterministic run; a sweep only decides which thread runs
//! which point. Results come back in the order of the points, so a sweep gives the same
//! results whatever the thread count.

/// Run `job` on every point with `threads` worker threads (0: one per core) and return the
/// results in the order of `points`.
///
/// Each worker takes the next point not yet started, in the order of `points`, so a sweep
/// that lists its longest points first keeps every core busy to its end, and the few points
/// left to run in a sweep whose other points are kept (finished earlier) run side by side.
/// (Rayon's parallel iterator, used here before, hands a worker a run of consecutive points
/// that it works through alone.)
pub fn run_parallel<P, R, F>(points: &[P], threads: usize, job: F) -> Result<Vec<R>, String>
where
    P: Sync,
    R: Send,
    F: Fn(&P) -> R + Sync,
{
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
    .clamp(1, points.len().max(1));
    let next = AtomicUsize::new(0);
    let worker = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(point) = points.get(i) else {
                return done;
            };
            done.push((i, job(point)));
        }
    };
    let finished: Vec<Vec<(usize, R)>> = std::thread::scope(|scope| {
        let mut handles = Vec::with_capacity(threads);
        for n in 0..threads {
            let handle = std::thread::Builder::new()
                .name(format!("point-worker-{n}"))
                .spawn_scoped(scope, worker)
                .map_err(|e| format!("cannot start {threads} worker threads: {e}"))?;
            handles.push(handle);
        }
        // Every worker is joined before any result is looked at.
        let joined: Vec<_> = handles.into_iter().map(|h| h.join()).collect();
        joined
            .into_iter()
            .map(|j| j.map_err(|_| "a point's run panicked".to_string()))
            .collect::<Result<Vec<_>, String>>()
    })?;
    let mut results: Vec<Option<R>> = points.iter().map(|_| None).collect();
    for (i, r) in finished.into_iter().flatten() {
        results[i] = Some(r);
    }
    Ok(results
        .into_iter()
        .map(|r| r.expect("every point ran"))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::run_parallel;
    use std::sync::mpsc;
    use std::sync::Mutex;
    use std::time::Duration;

    /// The last two of twelve points can only finish if they run at the same time: each
    /// waits for the other to start. Ten instant points before them are what a sweep with
    /// kept points looks like. Under rayon's parallel iterator, used before, the last points
    /// went to one worker in a row, and the first of them waited in vain. The wait is a liveness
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

    /// The points start in their listed order (with one thread exactly; with several each
    /// worker takes the next), and the results come back in that order whatever the count.
    #[test]
    fn points_start_in_their_order_and_results_keep_it() {
        let points: Vec<u64> = (0..9).collect();
        for threads in [0, 1, 2, 3, 16] {
            let started = Mutex::new(Vec::new());
            let squares = run_parallel(&points, threads, |&p| {
                started.lock().unwrap().push(p);
                p * p
            })
            .unwrap();
            assert_eq!(squares, points.iter().map(|p| p * p).collect::<Vec<_>>());
            if threads == 1 {
                assert_eq!(*started.lock().unwrap(), points);
            }
        }
        assert_eq!(
            run_parallel(&[] as &[u64], 2, |&p| p).unwrap(),
            Vec::<u64>::new()
        );
    }
}
