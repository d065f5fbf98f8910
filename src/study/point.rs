//! One point of a sweep: keep it, reclassify it, continue it or start it, and what the
//! sweep will cost before it runs.
//!
//! A point's folder is a run folder (`protocol::run_folder`). Its `summary.json` for the
//! same configuration means it is finished and kept; one whose configuration differs only in
//! `[order]` is reclassified from its kept `frames.txt` (the trajectory does not depend on
//! the classifier); otherwise it continues from its checkpoint when that was written for the
//! same configuration, and starts from its random placement when not. A summary or
//! checkpoint written under another `numerics.max_overlap` counts as this configuration's
//! when its largest overlaps pass this configuration's health limits: the limit decides only
//! whether a run stops, and that run did not.

use crate::analysis::record::OrderRecord;
use crate::config::{Config, Scheme};
use crate::io::atomic::write_atomic;
use crate::io::order_record;
use crate::protocol::checkpoint;
use crate::protocol::run::{RunProgress, RunSummary};
use crate::protocol::run_folder::{describe_config, random_start, run_in_folder};
use crate::study::{particle_steps, passed_health_of, reclassify, same_dynamics, OrderSource};
use std::fs;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// What happened to a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointOutcome {
    /// Its summary was already there, for this configuration.
    Kept,
    /// Its summary was recomputed from its kept frames under a new `[order]`.
    Reclassified,
    /// It ran (from its checkpoint or from the start) to the end.
    Finished,
}

impl PointOutcome {
    pub fn verb(self) -> &'static str {
        match self {
            PointOutcome::Kept => "kept",
            PointOutcome::Reclassified => "reclassified",
            PointOutcome::Finished => "finished",
        }
    }
}

/// Bring the point in `dir` to its end under `config` (see the module doc). `stop` ends it
/// early with a checkpoint; `resume_hint` is the command the error message offers then.
pub fn run_point(
    config: &Config,
    dir: &Path,
    checkpoint_every: Option<u64>,
    stop: &AtomicBool,
    resume_hint: &str,
) -> Result<(PointOutcome, RunSummary), String> {
    if let Some(finished) = finished_summary(config, dir) {
        if finished.rewrite {
            write_summary(dir, config, &finished.summary)?;
        }
        write_order_record(dir, config)?;
        return Ok((finished.outcome, finished.summary));
    }
    // A point whose turn comes after the stop signal is left as it is (no folder, or its
    // checkpoint untouched), rather than begun for one step and checkpointed.
    if stop.load(Ordering::Relaxed) {
        return Err(format!(
            "not started: the sweep was stopped first; to run it: {resume_hint}"
        ));
    }
    let progress = match resumable_checkpoint(config, dir) {
        Some(p) => p,
        None => random_start(config)?,
    };
    let mut summary = run_in_folder(
        progress,
        dir,
        true,
        checkpoint_every,
        stop,
        resume_hint,
        true,
    )?;
    write_order_record(dir, config)?;
    if config.order.scheme == Scheme::TimeAveraged {
        // The samples were read by the windows; the reading of the whole window needs the
        // record of the finished run.
        let frames = fs::read_to_string(dir.join("frames.txt"))
            .map_err(|e| format!("{}: {e}", dir.join("frames.txt").display()))?;
        summary = reclassify(&summary, config, OrderSource::Frames(&frames)).ok_or_else(|| {
            format!(
                "{}: the frames do not cover the averaging window",
                dir.display()
            )
        })?;
        write_summary(dir, config, &summary)?;
    }
    // The summary now stands for the point; its last checkpoint (some cycles before the end,
    // for this configuration only) can no longer be resumed by anything.
    let stale = dir.join(checkpoint::FILE_NAME);
    match fs::remove_file(&stale) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(format!("{}: {e}", stale.display()))
        }
        _ => {}
    }
    Ok((PointOutcome::Finished, summary))
}

/// The share of the run of `config` that is still to do in `dir`, for the estimate printed
/// before a sweep: 0 for a point that is kept or reclassified, the part after its checkpoint
/// for one that continues, 1 for one that starts. The same decisions as [`run_point`].
pub fn remaining_share(config: &Config, dir: &Path) -> f64 {
    if finished_summary(config, dir).is_some() {
        return 0.0;
    }
    match resumable_checkpoint(config, dir) {
        Some(p) => 1.0 - p.world.step as f64 / p.total_steps().max(1) as f64,
        None => 1.0,
    }
}

/// The summary of the point in `dir` if it is finished for `config` (kept, or reclassified
/// from its frames or order record), without writing anything; `None` if it has to run.
pub fn finished(config: &Config, dir: &Path) -> Option<RunSummary> {
    finished_summary(config, dir).map(|f| f.summary)
}

fn read_summary(dir: &Path) -> Option<RunSummary> {
    let text = fs::read_to_string(dir.join("summary.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// A finished point's summary for `config`.
struct Finished {
    outcome: PointOutcome,
    summary: RunSummary,
    /// The summary on disk names another configuration and is to be rewritten.
    rewrite: bool,
}

/// The summary of `config` from the point's finished run, kept or reclassified from its
/// frames; `None` when the point has to run.
fn finished_summary(config: &Config, dir: &Path) -> Option<Finished> {
    let summary = read_summary(dir)?;
    let finished = |outcome, summary, rewrite| Finished {
        outcome,
        summary,
        rewrite,
    };
    if summary.config == *config {
        return Some(finished(PointOutcome::Kept, summary, false));
    }
    if summary.config.order == config.order
        && same_dynamics(&summary.config, config)
        && passed_health_of(config, &summary.extremes)
    {
        let kept = RunSummary {
            config: config.clone(),
            ..summary
        };
        return Some(finished(PointOutcome::Kept, kept, true));
    }
    let new = match fs::read_to_string(dir.join("frames.txt")) {
        Ok(frames) => reclassify(&summary, config, OrderSource::Frames(&frames)),
        Err(_) => {
            let bytes = fs::read(dir.join(order_record::FILE_NAME)).ok()?;
            let record = order_record::decode(&bytes).ok()?;
            reclassify(&summary, config, OrderSource::Record(&record))
        }
    };
    new.map(|new| finished(PointOutcome::Reclassified, new, true))
}

/// The point's checkpoint when it was written for the dynamics of `config`, ready to
/// continue under `config`.
fn resumable_checkpoint(config: &Config, dir: &Path) -> Option<RunProgress> {
    let bytes = fs::read(dir.join(checkpoint::FILE_NAME)).ok()?;
    let mut progress = checkpoint::decode(&bytes).ok()?;
    let fits = progress.config.order == config.order
        && same_dynamics(&progress.config, config)
        && passed_health_of(config, &progress.extremes);
    fits.then(|| {
        progress.config = config.clone();
        progress
    })
}

/// Rewrite a point's `config.toml` and `summary.json` for `config` (a kept or reclassified
/// summary), atomically.
fn write_summary(dir: &Path, config: &Config, summary: &RunSummary) -> Result<(), String> {
    let json = serde_json::to_string_pretty(summary).expect("summary serialises");
    write_atomic(&dir.join("config.toml"), describe_config(config).as_bytes())
        .and_then(|()| write_atomic(&dir.join("summary.json"), (json + "\n").as_bytes()))
        .map_err(|e| format!("{}: {e}", dir.display()))
}

/// Write the finished point's `order-record.bin` from its kept frames (at its own cutoff),
/// unless the frames are not here or a record of them already is.
fn write_order_record(dir: &Path, config: &Config) -> Result<(), String> {
    let path = dir.join(order_record::FILE_NAME);
    if path.exists() || !dir.join("frames.txt").exists() {
        return Ok(());
    }
    match order_records(dir, config, &[config.order.cutoff]) {
        Ok(mut records) => write_atomic(&path, &order_record::encode(&records.remove(0)))
            .map_err(|e| format!("{}: {e}", path.display())),
        Err(why) => {
            // A point continued from a checkpoint without its earlier frames still finishes.
            eprintln!("{}: no order record written: {why}", dir.display());
            Ok(())
        }
    }
}

/// The order records of the finished point in `dir` for each of `cutoffs`: built from its
/// kept frames where they are here (any cutoff), else its `order-record.bin` (its own
/// cutoff only). The frames must cover the averaging window of `config`.
pub fn order_records(
    dir: &Path,
    config: &Config,
    cutoffs: &[f64],
) -> Result<Vec<OrderRecord>, String> {
    let per_cycle = config.protocol.samples_per_cycle as usize;
    let frames_path = dir.join("frames.txt");
    if let Ok(text) = fs::read_to_string(&frames_path) {
        let frames = crate::io::frames::parse_frames(&text);
        let expected = crate::protocol::run::averaged_cycles(config) as usize * per_cycle;
        if frames.len() != expected {
            return Err(format!(
                "{} holds {} whole frames, the averaging window has {expected} samples",
                frames_path.display(),
                frames.len()
            ));
        }
        return cutoffs
            .iter()
            .map(|&c| OrderRecord::from_frames(&frames, c, per_cycle))
            .collect();
    }
    let path = dir.join(order_record::FILE_NAME);
    let bytes = fs::read(&path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => "no frames.txt and no order record".to_string(),
        _ => format!("{}: {e}", path.display()),
    })?;
    let record = order_record::decode(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(vec![record])
}

/// Cost per particle-step of a sweep point, dry and wet, for the estimate printed before a
/// sweep: measured by `scripts/cost-rates.sh` on the 2-core development machine with nothing
/// else running, two calibration points side by side (one per core, as a sweep runs them),
/// each a whole `swirl run` of 10 cycles from its random start, sampling and output
/// included: the default dry point (A = 7, P = 120) and the wet maximum (A = 9.5, P = 55),
/// whose bridged cluster forms in the first three cycles. The model was then checked
/// against the wall time of sweeps of other points (`reports/performance.md`, "Cost
/// model"). The force kernels alone run faster (`swirl bench` on the benchmark states, one
/// process); these, not those, are what a study should plan with.
pub const NS_PER_PARTICLE_STEP_DRY: f64 = 13.6;
pub const NS_PER_PARTICLE_STEP_WET: f64 = 43.2;

/// Estimated core-hours of running `configs` to their end.
pub fn estimated_core_hours(configs: &[&Config]) -> f64 {
    configs
        .iter()
        .map(|c| {
            let ns = if c.capillary.wet {
                NS_PER_PARTICLE_STEP_WET
            } else {
                NS_PER_PARTICLE_STEP_DRY
            };
            particle_steps(c) * ns * 1e-9
        })
        .sum::<f64>()
        / 3600.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-cycle point of 20 gently driven disks: a fraction of a second to run.
    fn small_point() -> Config {
        let mut config = Config::default();
        config.system.disks = 20;
        config.protocol.cycles = 1;
        config.drive.period = 2.0;
        config.drive.amplitude = 0.2;
        config
    }

    #[test]
    fn a_finished_point_is_kept_and_one_with_a_new_classifier_is_reclassified() {
        let dir = std::env::temp_dir().join(format!("swirl-point-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let mut config = small_point();
        let stop = AtomicBool::new(false);
        let (first, ran) = run_point(&config, &dir, None, &stop, "again").unwrap();
        assert_eq!(first, PointOutcome::Finished);
        let (second, kept) = run_point(&config, &dir, None, &stop, "again").unwrap();
        assert_eq!(second, PointOutcome::Kept);
        assert_eq!(kept.checksum, ran.checksum);
        config.order.window = 0.05;
        let (third, re) = run_point(&config, &dir, None, &stop, "again").unwrap();
        assert_eq!(third, PointOutcome::Reclassified);
        assert_eq!(re.checksum, ran.checksum, "the trajectory is not rerun");
        let _ = fs::remove_dir_all(&dir);
    }

    /// A point that ran to its end keeps its summary, not the checkpoint it wrote on the way.
    #[test]
    fn a_finished_point_leaves_no_checkpoint() {
        let dir = std::env::temp_dir().join(format!("swirl-point-done-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let mut config = small_point();
        config.protocol.cycles = 2;
        let stop = AtomicBool::new(false);
        let (outcome, _) = run_point(&config, &dir, Some(1), &stop, "again").unwrap();
        assert_eq!(outcome, PointOutcome::Finished);
        assert!(dir.join("summary.json").exists());
        assert!(!dir.join(checkpoint::FILE_NAME).exists());
        let _ = fs::remove_dir_all(&dir);
    }

    /// After the stop signal a finished point is still kept, but a point still to run is
    /// not begun: no folder, no checkpoint, and an error that says how to go on.
    #[test]
    fn after_a_stop_a_point_still_to_run_is_not_begun() {
        let dir = std::env::temp_dir().join(format!("swirl-point-stop-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let config = small_point();
        let stop = AtomicBool::new(false);
        let (_, ran) = run_point(&config, &dir, None, &stop, "again").unwrap();
        stop.store(true, Ordering::Relaxed);
        let (kept, summary) = run_point(&config, &dir, None, &stop, "again").unwrap();
        assert_eq!(kept, PointOutcome::Kept);
        assert_eq!(summary.checksum, ran.checksum);
        let fresh = dir.join("fresh");
        let err = run_point(&config, &fresh, None, &stop, "run it again").unwrap_err();
        assert!(
            err.contains("not started") && err.contains("run it again"),
            "{err}"
        );
        assert!(!fresh.exists(), "nothing is written for a point not begun");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_point_run_under_another_overlap_limit_is_kept_only_if_it_passed_this_one() {
        let dir = std::env::temp_dir().join(format!("swirl-point-limit-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let mut config = Config::default();
        // Violent enough for wall and pair contacts within one cycle.
        config.system.disks = 100;
        config.protocol.cycles = 1;
        config.drive.period = 5.0;
        config.drive.amplitude = 3.0;
        config.numerics.max_overlap = 0.05;
        let stop = AtomicBool::new(false);
        let (_, ran) = run_point(&config, &dir, None, &stop, "again").unwrap();
        let deepest = ran
            .extremes
            .max_pair_overlap
            .max(ran.extremes.max_wall_overlap);
        assert!(deepest > 0.0, "the test needs contacts");
        // A larger limit, and a smaller one the run still passed: the same run.
        for limit in [0.134, 1.001 * deepest] {
            config.numerics.max_overlap = limit;
            let (outcome, kept) = run_point(&config, &dir, None, &stop, "again").unwrap();
            assert_eq!(outcome, PointOutcome::Kept, "limit {limit}");
            assert_eq!(kept.checksum, ran.checksum);
            assert_eq!(kept.config, config, "the summary now names the new limit");
        }
        // A limit the run went beyond: it would have stopped, so it runs again (and stops).
        config.numerics.max_overlap = 0.999 * deepest;
        let again = run_point(&config, &dir, None, &stop, "again");
        assert!(again.is_err(), "{:?}", again.map(|r| (r.0, r.1.extremes)));
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_share_left_is_one_for_a_new_point_its_rest_after_a_checkpoint_and_none_when_done() {
        let dir = std::env::temp_dir().join(format!("swirl-point-left-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let config = small_point();
        assert_eq!(remaining_share(&config, &dir), 1.0);
        // A checkpoint a quarter of the way (only its step counter matters here).
        let mut progress = random_start(&config).unwrap();
        progress.world.step = progress.total_steps() / 4;
        let done = progress.world.step as f64 / progress.total_steps() as f64;
        fs::write(
            dir.join(checkpoint::FILE_NAME),
            checkpoint::encode(&progress),
        )
        .unwrap();
        assert_eq!(remaining_share(&config, &dir), 1.0 - done);
        // Another trajectory's checkpoint is not continued: the point starts again.
        let mut other = config.clone();
        other.drive.amplitude = 0.3;
        assert_eq!(remaining_share(&other, &dir), 1.0);
        fs::remove_file(dir.join(checkpoint::FILE_NAME)).unwrap();
        run_point(&config, &dir, None, &AtomicBool::new(false), "again").unwrap();
        assert_eq!(remaining_share(&config, &dir), 0.0);
        let mut reclassified = config.clone();
        reclassified.order.window = 0.05;
        assert_eq!(remaining_share(&reclassified, &dir), 0.0, "no new run");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_estimate_is_particle_steps_times_the_measured_rate() {
        let c = Config::default();
        let hours = estimated_core_hours(&[&c]);
        assert_eq!(
            hours,
            particle_steps(&c) * NS_PER_PARTICLE_STEP_DRY * 1e-9 / 3600.0
        );
    }
}
