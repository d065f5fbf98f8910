//! Running a sweep: its plan from a sweep file or from `--vary`, every chosen point on all
//! cores (`point::run_point` each), and the results files.

use crate::config::Config;
use crate::io::atomic::write_atomic;
use crate::io::folder_lock::{Attempt, FolderLock, Holder};
use crate::protocol::run::{Estimate, RunSummary};
use crate::study::point::{run_point, PointOutcome};
use crate::study::runner::run_parallel;
use crate::study::{self, Fidelity, Plan, Point, ResultRow, Shard, SweepFile};
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// The plan of a sweep file's text at `fidelity` (default: paper); `seeds` replace the
/// file's when given.
pub fn plan_from_file(
    text: &str,
    origin: &str,
    seeds: &[u64],
    fidelity: Option<Fidelity>,
) -> Result<(Plan, SweepFile), String> {
    let mut file = SweepFile::parse(text, origin)?;
    if !seeds.is_empty() {
        file.seeds = seeds.to_vec();
        file.quick.seeds = None;
    }
    let plan = file.plan(fidelity.unwrap_or(Fidelity::Paper));
    Ok((plan, file))
}

/// The plan of `--vary KEY=V1,V2,…` axes (every combination) and `seeds`, at `fidelity`
/// (default: the configuration as given).
pub fn plan_from_vary(
    vary: &[String],
    seeds: &[u64],
    fidelity: Option<Fidelity>,
) -> Result<Plan, String> {
    let mut axes = Vec::new();
    for item in vary {
        let (key, values) = item
            .split_once('=')
            .ok_or_else(|| format!("--vary {item}: expected KEY=V1,V2,..., e.g. --vary A=5,7"))?;
        let values: Vec<String> = values
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(str::to_owned)
            .collect();
        if values.is_empty() {
            return Err(format!("--vary {item}: no values"));
        }
        axes.push(
            values
                .iter()
                .map(|v| vec![format!("{}={v}", key.trim())])
                .collect::<Vec<_>>(),
        );
    }
    let fidelity = fidelity.unwrap_or(Fidelity::AsGiven);
    let common = study::fidelity_sets(fidelity, &Default::default());
    Ok(Plan::grid(
        "swirl sweep --vary",
        fidelity,
        common,
        &axes,
        seeds,
    ))
}

/// Refuse a `--set` of a key the grid varies: it would silently replace the points' own
/// values.
pub fn refuse_varied_sets(plan: &Plan, sets: &[String]) -> Result<(), String> {
    for item in sets {
        let Some((key, _)) = item.split_once('=') else {
            continue;
        };
        let Ok(path) = crate::config::resolve_key(key.trim()) else {
            continue;
        };
        for p in &plan.points {
            for own in p.own_sets() {
                let own_key = own.split_once('=').map_or(own.as_str(), |(k, _)| k);
                if crate::config::resolve_key(own_key).is_ok_and(|q| q == path) {
                    return Err(format!(
                        "--set {item}: `{}` is varied by the sweep (point {} sets {own}); \
                         change the sweep file or the --vary values instead",
                        path.join("."),
                        p.name
                    ));
                }
            }
        }
    }
    Ok(())
}

/// How the points run.
pub struct RunOptions<'a> {
    /// Points at once.
    pub jobs: usize,
    pub checkpoint_every: Option<u64>,
    /// Set by a signal: every running point stops at a step boundary with a checkpoint.
    pub stop: &'a AtomicBool,
    /// What an interrupted point's error tells the user to do.
    pub resume_hint: &'a str,
    /// This process as the point locks name it (the command line).
    pub holder: &'a str,
    /// Hears of each point that another process is running, before this one waits for it.
    pub waiting: &'a (dyn Fn(&Point, &Holder) + Sync),
}

/// Run the points `chosen` (indices into `plan.points`, configurations in `configs`) into
/// `out`/points/NAME, `jobs` at a time; `done` hears of each as it ends. The results come
/// in the order of `chosen`, whatever the thread count.
///
/// Each point is locked while it runs (`io::folder_lock`), so several processes can work on
/// one sweep folder (a job array given one folder, a sweep started twice): a process runs
/// the points no other holds, then waits for those others hold, which it then finds
/// finished and keeps (or, if their holder died, continues from their checkpoints). Every
/// point runs once, and every process ends with all results.
pub fn run_points(
    plan: &Plan,
    configs: &[Config],
    chosen: &[usize],
    out: &Path,
    options: &RunOptions,
    done: &(dyn Fn(&Point, PointOutcome, &RunSummary) + Sync),
) -> Result<Vec<Result<RunSummary, String>>, String> {
    let point_dir = |i: usize| out.join("points").join(&plan.points[i].name);
    let run_locked = |i: usize, lock: FolderLock| -> Result<RunSummary, String> {
        let point = &plan.points[i];
        let dir = point_dir(i);
        let result = run_point(
            &configs[i],
            &dir,
            options.checkpoint_every,
            options.stop,
            options.resume_hint,
        );
        drop(lock);
        // A point not begun (the sweep was stopped first) leaves no folder behind: the lock
        // made it, and it is removed only while empty.
        let _ = std::fs::remove_dir(&dir);
        let (outcome, summary) = result.map_err(|e| format!("point {}: {e}", point.name))?;
        done(point, outcome, &summary);
        Ok(summary)
    };
    // First the points no other process holds; the others' are left for the second pass.
    let first = run_parallel(chosen, options.jobs, |&i| {
        match FolderLock::try_acquire(&point_dir(i), options.holder) {
            Ok(Attempt::Acquired(lock)) => Some(run_locked(i, lock)),
            Ok(Attempt::Busy(_)) => None,
            Err(e) => Some(Err(format!("point {}: {e}", plan.points[i].name))),
        }
    })?;
    let held: Vec<usize> = chosen
        .iter()
        .zip(&first)
        .filter(|(_, r)| r.is_none())
        .map(|(&i, _)| i)
        .collect();
    let second = run_parallel(&held, options.jobs, |&i| {
        let point = &plan.points[i];
        FolderLock::acquire_waiting(&point_dir(i), options.holder, options.stop, &|h| {
            (options.waiting)(point, h)
        })
        .map_err(|e| format!("point {}: {e}", point.name))
        .and_then(|lock| run_locked(i, lock))
    })?;
    let mut second = second.into_iter();
    Ok(first
        .into_iter()
        .map(|r| r.unwrap_or_else(|| second.next().expect("one result per held point")))
        .collect())
}

/// One finished point in sweep.json: only what does not depend on the machine.
#[derive(serde::Serialize)]
struct SweepResult<'a> {
    point: &'a [String],
    folder: String,
    f_hex: Estimate,
    f_sq: Estimate,
    steps: u64,
    checksum: String,
}

/// What [`write_results`] wrote.
pub struct WrittenResults {
    /// `results.csv`, or the shard's `results-shard-K-of-N.csv`.
    pub file_name: String,
    /// Finished points.
    pub rows: usize,
    /// The errors of the points that did not finish.
    pub failed: Vec<String>,
}

/// Write the results of `chosen` (as [`run_points`] returned them) into `out`: the results
/// file (the shard's, with `shard`) and, for a whole sweep, `sweep.json`.
pub fn write_results(
    out: &Path,
    plan: &Plan,
    chosen: &[usize],
    results: &[Result<RunSummary, String>],
    shard: Option<Shard>,
) -> Result<WrittenResults, String> {
    let io_err = |e: std::io::Error| format!("{}: {e}", out.display());
    let mut finished = Vec::new();
    let mut rows = Vec::new();
    let mut failed = Vec::new();
    for (&i, result) in chosen.iter().zip(results) {
        let point = &plan.points[i];
        match result {
            Ok(s) => {
                rows.push(ResultRow::new(point, plan.fidelity, s));
                finished.push(SweepResult {
                    point: point.own_sets(),
                    folder: format!("points/{}", point.name),
                    f_hex: s.f_hex,
                    f_sq: s.f_sq,
                    steps: s.steps,
                    checksum: s.checksum.clone(),
                });
            }
            Err(e) => failed.push(e.clone()),
        }
    }
    let file_name = match shard {
        Some(shard) => shard.file_name(),
        None => "results.csv".to_owned(),
    };
    write_atomic(&out.join(&file_name), study::results_csv(&rows).as_bytes()).map_err(io_err)?;
    if shard.is_none() {
        let json = serde_json::to_string_pretty(&serde_json::json!({
            "points": plan.points.len(),
            "finished": finished.len(),
            "results": finished,
        }))
        .expect("results serialise");
        write_atomic(&out.join("sweep.json"), (json + "\n").as_bytes()).map_err(io_err)?;
    }
    Ok(WrittenResults {
        file_name,
        rows: rows.len(),
        failed,
    })
}
