//! `swirl sweep`, `swirl merge`, `swirl plot` and `swirl sensitivity`: studies of many state
//! points, on one machine or as the shards of a Slurm job array.

use super::{effective_config, SweepArgs};
use super::{MergeArgs, PlotArgs, SensitivityArgs};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use swirl::config::Config;
use swirl::io::atomic::write_atomic;
use swirl::study::point::{
    estimated_core_hours, remaining_share, NS_PER_PARTICLE_STEP_DRY, NS_PER_PARTICLE_STEP_WET,
};
use swirl::study::{self, folder, Plan, SweepFile};

/// The plan of a sweep command: from its file at its fidelity, or from --vary.
/// The line a sweep prints as a point ends: what happened to it, its fractions, its time.
pub(super) fn point_line(
    point: &study::Point,
    outcome: swirl::study::point::PointOutcome,
    s: &swirl::protocol::run::RunSummary,
) -> String {
    format!(
        "{} {}: f_hex = {:.3}, f_sq = {:.3} ({:.0} s)",
        outcome.verb(),
        point.name,
        s.f_hex.mean,
        s.f_sq.mean,
        s.wall_time_seconds
    )
}

/// A flag that SIGINT and SIGTERM set: every running point stops at a step boundary with a
/// checkpoint.
pub(super) fn stop_on_signals() -> Result<Arc<AtomicBool>, String> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .map_err(|e| format!("cannot install the signal handler: {e}"))?;
    }
    Ok(stop)
}

/// Points at once: `--jobs`, or one per core.
pub(super) fn jobs_of(args: &SweepArgs) -> usize {
    args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        usize::from,
    )
}

pub(super) fn sweep_plan(args: &SweepArgs) -> Result<(Plan, Option<SweepFile>), String> {
    let (mut plan, file) = match &args.file {
        Some(path) => {
            let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let (plan, file) = study::sweep::plan_from_file(
                &text,
                &path.display().to_string(),
                &args.seeds,
                args.fidelity,
            )?;
            (plan, Some(file))
        }
        None => (
            study::sweep::plan_from_vary(&args.vary, &args.seeds, args.fidelity)?,
            None,
        ),
    };
    if let Some(c) = args.cycles {
        plan.insert_common(&[format!("protocol.cycles={c}")]);
    }
    Ok((plan, file))
}

pub fn sweep(args: SweepArgs) -> Result<(), String> {
    if args.refine {
        return super::refine::sweep_refined(&args);
    }
    let (plan, file) = sweep_plan(&args)?;
    study::sweep::refuse_varied_sets(&plan, &args.config.set)?;
    // Every point's configuration is checked before any runs.
    let configs: Vec<Config> = plan
        .points
        .iter()
        .map(|p| {
            effective_config(&args.config, &p.sets).map_err(|e| format!("point {}: {e}", p.name))
        })
        .collect::<Result<_, _>>()?;
    let chosen: Vec<usize> = match args.shard {
        Some(shard) => plan.shard(shard).iter().map(|p| p.index).collect(),
        None => (0..plan.points.len()).collect(),
    };
    let cost: f64 = chosen
        .iter()
        .map(|&i| study::particle_steps(&configs[i]))
        .sum();
    let wet = chosen.iter().filter(|&&i| configs[i].capillary.wet).count();
    let chosen_configs: Vec<&Config> = chosen.iter().map(|&i| &configs[i]).collect();
    // What is left after the finished points and the checkpoints already in the folder.
    let (left_steps, left_hours) = chosen.iter().fold((0.0, 0.0), |(steps, hours), &i| {
        let dir = args.out.join("points").join(&plan.points[i].name);
        let share = remaining_share(&configs[i], &dir);
        (
            steps + study::particle_steps(&configs[i]) * share,
            hours + estimated_core_hours(&[&configs[i]]) * share,
        )
    });
    let estimate = format!(
        "{}: {} of {} points at {} fidelity, {:.2e} particle-steps (about {:.2} core-hours \
         at {} ns per dry and {} ns per wet particle-step; {wet} wet), {:.2e} of them still to \
         run (about {:.2} core-hours)",
        plan.title,
        chosen.len(),
        plan.points.len(),
        plan.fidelity.name(),
        cost,
        estimated_core_hours(&chosen_configs),
        NS_PER_PARTICLE_STEP_DRY,
        NS_PER_PARTICLE_STEP_WET,
        left_steps,
        left_hours,
    );
    if args.estimate {
        println!("{estimate}");
        return Ok(());
    }
    if args.reclassify {
        let to_run: Vec<&str> = chosen
            .iter()
            .filter(|&&i| {
                let dir = args.out.join("points").join(&plan.points[i].name);
                remaining_share(&configs[i], &dir) > 0.0
            })
            .map(|&i| plan.points[i].name.as_str())
            .collect();
        if !to_run.is_empty() {
            return Err(format!(
                "--reclassify runs nothing, but {} point(s) have no finished run that this \
                 [order] can be read from (no summary of the same dynamics, or no frames or \
                 order record that reads it exactly): {}; drop --reclassify to run them",
                to_run.len(),
                to_run.join(", ")
            ));
        }
    } else {
        eprintln!("{estimate}");
    }

    let io_err = |e: std::io::Error| format!("{}: {e}", args.out.display());
    fs::create_dir_all(&args.out).map_err(io_err)?;
    folder::claim_folder(&args.out, &plan)?;
    if let (Some(path), Some(_)) = (&args.file, &file) {
        let text = fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        write_atomic(&args.out.join("sweep.toml"), &text).map_err(io_err)?;
    }

    if let Some(tasks) = args.slurm {
        return write_slurm_script(&args, tasks);
    }
    let stop = stop_on_signals()?;
    let jobs = jobs_of(&args);
    let bar = if std::io::stderr().is_terminal() {
        let bar =
            ProgressBar::with_draw_target(Some(chosen.len() as u64), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:30} {pos}/{len} points | elapsed {elapsed_precise} | ETA {eta_precise} {msg}",
            )
            .expect("valid template"),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let log = Mutex::new(());
    let holder = crate::command_line();
    let options = study::sweep::RunOptions {
        jobs,
        checkpoint_every: args.checkpoint_every,
        stop: &stop,
        resume_hint: "run the same swirl sweep command again (finished points are kept)",
        holder: &holder,
        waiting: &|point, holder| {
            let _guard = log.lock();
            bar.suspend(|| eprintln!("waiting for {}: it is running in {holder}", point.name));
        },
    };
    let results = study::sweep::run_points(
        &plan,
        &configs,
        &chosen,
        &args.out,
        &options,
        &|point, outcome, s| {
            let _guard = log.lock();
            bar.inc(1);
            bar.suspend(|| eprintln!("{}", point_line(point, outcome, s)));
        },
    )?;
    bar.finish_and_clear();
    let written = study::sweep::write_results(&args.out, &plan, &chosen, &results, args.shard)?;
    let (rows, failed) = (written.rows, written.failed);
    let results_file = written.file_name;
    println!(
        "{} of {} points finished; results in {}",
        rows,
        chosen.len(),
        args.out.join(&results_file).display()
    );
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} point(s) did not finish:\n  {}",
            failed.len(),
            failed.join("\n  ")
        ))
    }
}

fn absolute(path: &Path) -> Result<PathBuf, String> {
    std::path::absolute(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// DIR/sweep.sbatch (`study::slurm`), for this very sweep command with `--shard` added by
/// each array task.
pub(super) fn write_slurm_script(args: &SweepArgs, tasks: u64) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the swirl binary: {e}"))?;
    let out = absolute(&args.out)?;
    let mut words: Vec<String> = vec![exe.display().to_string(), "sweep".into()];
    if let Some(f) = &args.file {
        words.push(absolute(f)?.display().to_string());
    }
    if let Some(f) = args.fidelity {
        words.push(format!("--fidelity={}", f.name()));
    }
    if args.refine {
        words.push("--refine".into());
    }
    if let Some(c) = &args.config.config {
        words.push(format!("--config={}", absolute(c)?.display()));
    }
    if args.config.paper {
        words.push("--paper".into());
    }
    for s in &args.config.set {
        words.push(format!("--set={s}"));
    }
    for v in &args.vary {
        words.push(format!("--vary={v}"));
    }
    if !args.seeds.is_empty() {
        let seeds: Vec<String> = args.seeds.iter().map(u64::to_string).collect();
        words.push(format!("--seeds={}", seeds.join(",")));
    }
    if let Some(c) = args.cycles {
        words.push(format!("--cycles={c}"));
    }
    if let Some(c) = args.checkpoint_every {
        words.push(format!("--checkpoint-every={c}"));
    }
    words.push(format!("--out={}", out.display()));
    let job = study::slurm::JobArray {
        tasks,
        cpus: args.slurm_cpus,
        time: args.slurm_time.clone(),
        options: args.slurm_options.clone(),
    };
    let path = study::slurm::write_job_array(&exe, &out, &words, &job)?;
    if args.refine {
        println!(
            "wrote {}\nsubmit:  sbatch {}   (one refinement round per submission)\nthen:    \
             submit it again after each round until `{} sweep FILE --refine --estimate --out {}` \
             says the refinement has converged, then {} merge {}",
            path.display(),
            path.display(),
            exe.display(),
            out.display(),
            exe.display(),
            out.display()
        );
    } else {
        println!(
            "wrote {}\nsubmit:  sbatch {}\nthen:    {} merge {}",
            path.display(),
            path.display(),
            exe.display(),
            out.display()
        );
    }
    Ok(())
}

pub fn merge(args: MergeArgs) -> Result<(), String> {
    let m = folder::merge_folders(&args.dirs, args.out.as_deref())?;
    println!(
        "merged {} of {} points from {} file(s) into {}",
        m.rows,
        m.points,
        m.files,
        m.path.display()
    );
    if m.missing.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} point(s) have no results yet: {}",
            m.missing.len(),
            m.missing.join(", ")
        ))
    }
}

pub fn plot(args: PlotArgs) -> Result<(), String> {
    for path in folder::plot_folder(&args.dir, args.out.as_deref())? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// `--regions`: each folder as a map (its sweep file's `[refine]` and coarse grid, its
/// points dry or wet alike), and the table of their regions.
fn regions(
    dirs: &[PathBuf],
    points: &[swirl::study::sensitivity::PointFractions],
    classifiers: &[swirl::study::sensitivity::Classifier],
) -> Result<String, String> {
    use swirl::study::regions::{regions_table, Map};
    let mut maps = Vec::new();
    for dir in dirs {
        let origin = dir.join("sweep.toml").display().to_string();
        if !dir.join("sweep.toml").exists() {
            return Err(format!(
                "{origin}: no such file; --regions reads maps made with `swirl sweep FILE \
                 --refine`, whose folder keeps its sweep file"
            ));
        }
        let file = folder::read_sweep_file(dir)?;
        let spec = file.refine.clone().ok_or_else(|| {
            format!(
                "{origin}: --regions reads maps made with `swirl sweep --refine`, and this sweep \
                 file has no [refine] section"
            )
        })?;
        let name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let own: Vec<_> = points.iter().filter(|p| p.sweep == name).collect();
        let Some(first) = own.first() else {
            return Err(format!(
                "{}: no finished point to read as a map",
                dir.display()
            ));
        };
        let wet = first.row.wet;
        if let Some(other) = own.iter().find(|p| p.row.wet != wet) {
            return Err(format!(
                "{}: {} is {} but {} is {}; a map is all dry or all wet",
                dir.display(),
                first.row.point,
                if wet { "wet" } else { "dry" },
                other.row.point,
                if other.row.wet { "wet" } else { "dry" }
            ));
        }
        // The refinement's progress, replayed from the results as the sweep ran them (the
        // reading the refinement follows), so that an unfinished map is not judged.
        let lattice = file.lattice(&origin)?;
        let fidelity = study::Fidelity::parse(&first.row.fidelity)?;
        let progress =
            file.refinement_progress(&spec, &lattice, fidelity, own.iter().map(|p| &p.row));
        maps.push(Map {
            name,
            wet,
            spec,
            lattice,
            progress,
            points: own,
        });
    }
    regions_table(&maps, classifiers)
}

pub fn sensitivity(args: SensitivityArgs) -> Result<(), String> {
    use swirl::analysis::order::{reading, READINGS};
    use swirl::config::Scheme;
    use swirl::study::sensitivity::{score, states, Classifier};
    let mut classifiers = Vec::new();
    if !args.readings.is_empty() {
        let names: Vec<&str> = if args.readings.iter().any(|r| r == "all") {
            READINGS.to_vec()
        } else {
            args.readings.iter().map(String::as_str).collect()
        };
        for name in names {
            classifiers.push(Classifier::from_order(&reading(name)?));
        }
    }
    let schemes = args
        .schemes
        .iter()
        .map(|s| Scheme::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    let grid_cutoffs: &[f64] = if args.readings.is_empty() {
        &args.cutoffs
    } else {
        &[]
    };
    for &cutoff in grid_cutoffs {
        for &window in &args.windows {
            for &min_neighbors in &args.min_neighbors {
                for &hexagonal_min_neighbors in &args.hexagonal_min_neighbors {
                    for &square_exactly_four in &args.square_exactly_four {
                        for &scheme in &schemes {
                            classifiers.push(Classifier {
                                cutoff,
                                window,
                                min_neighbors,
                                hexagonal_min_neighbors,
                                square_exactly_four,
                                scheme,
                            });
                        }
                    }
                }
            }
        }
    }
    for c in &classifiers {
        c.check()?;
    }
    let (points, skipped) = folder::measure_folders(&args.dirs, &classifiers)?;
    for line in skipped {
        eprintln!("{line}");
    }
    if points.is_empty() {
        return Err(
            "no finished point with frames.txt or an order record in the given sweep folders"
                .into(),
        );
    }
    let default = Classifier::from_order(&Config::default().order);
    let (mut table, csv) = score(&points, &classifiers, &default);
    let (pooled, states_csv) = states(&points, &classifiers);
    table.push('\n');
    table.push_str(&pooled);
    if let Some(spec) = &args.maxima {
        let parts: Vec<&str> = spec.split(':').collect();
        let (x, series, quantity) = match parts[..] {
            [x, series] => (x, series, "f_hex"),
            [x, series, q @ ("f_hex" | "f_sq")] => (x, series, q),
            _ => {
                return Err(format!(
                    "--maxima {spec}: expected X:SERIES or X:SERIES:f_hex|f_sq (e.g. P:gamma_b)"
                ))
            }
        };
        table.push('\n');
        table.push_str(&swirl::study::maxima::maxima_table(
            &points,
            &classifiers,
            x,
            series,
            quantity,
        )?);
    }
    if args.regions {
        table.push('\n');
        table.push_str(&regions(&args.dirs, &points, &classifiers)?);
    }
    print!("{table}");
    if let Some(out) = &args.out {
        fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
        for (name, text) in [
            ("README.md", &table),
            ("points.csv", &csv),
            ("states.csv", &states_csv),
        ] {
            let path = out.join(name);
            write_atomic(&path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    Ok(())
}
