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
use swirl::protocol::run::RunSummary;
use swirl::study::point::{
    estimated_core_hours, run_point, NS_PER_PARTICLE_STEP_DRY, NS_PER_PARTICLE_STEP_WET,
};
use swirl::study::{self, Fidelity, Plan, ResultRow, SweepFile};

/// One finished point in sweep.json: only what does not depend on the machine.
#[derive(serde::Serialize)]
struct SweepResult<'a> {
    point: &'a [String],
    folder: String,
    f_hex: swirl::protocol::run::Estimate,
    f_sq: swirl::protocol::run::Estimate,
    steps: u64,
    checksum: String,
}

/// The plan of a sweep command: from its file at its fidelity, or from --vary.
fn sweep_plan(args: &SweepArgs) -> Result<(Plan, Option<SweepFile>), String> {
    let mut extra: Vec<String> = Vec::new();
    let (mut plan, file) = match &args.file {
        Some(path) => {
            let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let mut file = SweepFile::parse(&text, &path.display().to_string())?;
            if !args.seeds.is_empty() {
                file.seeds = args.seeds.clone();
                file.quick.seeds = None;
            }
            let fidelity = args.fidelity.unwrap_or(Fidelity::Paper);
            (file.plan(fidelity), Some(file))
        }
        None => {
            let mut axes = Vec::new();
            for item in &args.vary {
                let (key, values) = item.split_once('=').ok_or_else(|| {
                    format!("--vary {item}: expected KEY=V1,V2,..., e.g. --vary A=5,7")
                })?;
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
            let fidelity = args.fidelity.unwrap_or(Fidelity::AsGiven);
            let common = study::fidelity_sets(fidelity, &Default::default());
            let plan = Plan::grid("swirl sweep --vary", fidelity, common, &axes, &args.seeds);
            (plan, None)
        }
    };
    if let Some(c) = args.cycles {
        extra.push(format!("protocol.cycles={c}"));
    }
    for p in &mut plan.points {
        // After the fidelity and the file's settings, before the point's own values.
        let at = p.sets.len() - p.own;
        for (k, e) in extra.iter().enumerate() {
            p.sets.insert(at + k, e.clone());
        }
    }
    Ok((plan, file))
}

pub fn sweep(args: SweepArgs) -> Result<(), String> {
    let (plan, file) = sweep_plan(&args)?;
    // A --set of a key the grid varies would silently replace the point's own value.
    for item in &args.config.set {
        let Some((key, _)) = item.split_once('=') else {
            continue;
        };
        let Ok(path) = swirl::config::resolve_key(key.trim()) else {
            continue;
        };
        for p in &plan.points {
            for own in p.own_sets() {
                let own_key = own.split_once('=').map_or(own.as_str(), |(k, _)| k);
                if swirl::config::resolve_key(own_key).is_ok_and(|q| q == path) {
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
    // Every point's configuration is checked before any runs.
    let configs: Vec<Config> = plan
        .points
        .iter()
        .map(|p| {
            effective_config(&args.config, &p.sets).map_err(|e| format!("point {}: {e}", p.name))
        })
        .collect::<Result<_, _>>()?;
    let io_err = |e: std::io::Error| format!("{}: {e}", args.out.display());
    fs::create_dir_all(&args.out).map_err(io_err)?;
    claim_folder(&args.out, &plan)?;
    if let (Some(path), Some(_)) = (&args.file, &file) {
        let text = fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        write_atomic(&args.out.join("sweep.toml"), &text).map_err(io_err)?;
    }
    if let Some(tasks) = args.slurm {
        return write_slurm_script(&args, tasks);
    }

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
    eprintln!(
        "{}: {} of {} points at {} fidelity, {:.2e} particle-steps (about {:.2} core-hours \
         at {} ns per dry and {} ns per wet particle-step; {wet} wet)",
        plan.title,
        chosen.len(),
        plan.points.len(),
        plan.fidelity.name(),
        cost,
        estimated_core_hours(&chosen_configs),
        NS_PER_PARTICLE_STEP_DRY,
        NS_PER_PARTICLE_STEP_WET,
    );

    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .map_err(|e| format!("cannot install the signal handler: {e}"))?;
    }
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        usize::from,
    );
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
    let folder = |i: usize| args.out.join("points").join(&plan.points[i].name);
    let hint = "run the same swirl sweep command again (finished points are kept)";
    let results =
        swirl::study::runner::run_parallel(&chosen, jobs, |&i| -> Result<RunSummary, String> {
            let point = &plan.points[i];
            let config = &configs[i];
            let dir = folder(i);
            let report = |what: &str, s: &RunSummary| {
                let _guard = log.lock();
                bar.inc(1);
                bar.suspend(|| {
                    eprintln!(
                        "{what} {}: f_hex = {:.3}, f_sq = {:.3} ({:.0} s)",
                        point.name, s.f_hex.mean, s.f_sq.mean, s.wall_time_seconds
                    )
                });
            };
            let (outcome, summary) = run_point(config, &dir, args.checkpoint_every, &stop, hint)
                .map_err(|e| format!("point {}: {e}", point.name))?;
            report(outcome.verb(), &summary);
            Ok(summary)
        })?;
    bar.finish_and_clear();

    let mut finished = Vec::new();
    let mut rows = Vec::new();
    let mut failed = Vec::new();
    for (&i, result) in chosen.iter().zip(&results) {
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
    let results_file = match args.shard {
        Some(shard) => shard.file_name(),
        None => "results.csv".to_owned(),
    };
    write_atomic(
        &args.out.join(&results_file),
        study::results_csv(&rows).as_bytes(),
    )
    .map_err(io_err)?;
    if args.shard.is_none() {
        let json = serde_json::to_string_pretty(&serde_json::json!({
            "points": plan.points.len(),
            "finished": finished.len(),
            "results": finished,
        }))
        .expect("results serialise");
        write_atomic(&args.out.join("sweep.json"), (json + "\n").as_bytes()).map_err(io_err)?;
    }
    println!(
        "{} of {} points finished; results in {}",
        rows.len(),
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

/// Write DIR/plan.json, or check that the folder already holds this very plan: results of
/// another sweep are never mixed in or overwritten.
fn claim_folder(out: &Path, plan: &Plan) -> Result<(), String> {
    let path = out.join("plan.json");
    let json = serde_json::to_string_pretty(plan).expect("plans serialise") + "\n";
    if let Ok(existing) = fs::read_to_string(&path) {
        if existing != json {
            let other = serde_json::from_str::<Plan>(&existing)
                .map(|p| format!("`{}` at {} fidelity", p.title, p.fidelity.name()))
                .unwrap_or_else(|_| "an unreadable plan".into());
            return Err(format!(
                "{} holds another sweep ({other}); its finished points would not match this \
                 one. Use another --out, or remove the folder.",
                out.display()
            ));
        }
        return Ok(());
    }
    write_atomic(&path, json.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

fn absolute(path: &Path) -> Result<PathBuf, String> {
    std::path::absolute(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// A shell word, quoted when it needs to be.
fn shell_word(word: &str) -> String {
    if !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-=,:+".contains(c))
    {
        word.to_owned()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// DIR/sweep.sbatch: a job array whose task K runs `swirl sweep … --shard K/TASKS` into the
/// same folder (a shared file system), then `swirl merge DIR` joins the shards.
fn write_slurm_script(args: &SweepArgs, tasks: u64) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the swirl binary: {e}"))?;
    let out = absolute(&args.out)?;
    let mut words: Vec<String> = vec![exe.display().to_string(), "sweep".into()];
    if let Some(f) = &args.file {
        words.push(absolute(f)?.display().to_string());
    }
    if let Some(f) = args.fidelity {
        words.push(format!("--fidelity={}", f.name()));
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
    let command: Vec<String> = words.iter().map(|w| shell_word(w)).collect();
    let logs = out.join("slurm");
    fs::create_dir_all(&logs).map_err(|e| format!("{}: {e}", logs.display()))?;
    let mut script = format!(
        "#!/bin/bash\n\
         # Written by `swirl sweep --slurm`: {tasks} array tasks, task K runs shard K/{tasks}\n\
         # of the sweep into {out} (which every node must see). When all are done:\n\
         #   {exe} merge {out}\n\
         #SBATCH --job-name=swirl-sweep\n\
         #SBATCH --array=1-{tasks}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --output={logs}/task-%a.log\n",
        out = out.display(),
        exe = exe.display(),
        cpus = args.slurm_cpus,
        logs = logs.display(),
    );
    if let Some(t) = &args.slurm_time {
        script.push_str(&format!("#SBATCH --time={t}\n"));
    }
    for o in &args.slurm_options {
        script.push_str(&format!("#SBATCH {o}\n"));
    }
    script.push_str(&format!(
        "set -euo pipefail\n\
         exec {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{tasks}\" --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\"\n",
        command.join(" ")
    ));
    let path = out.join("sweep.sbatch");
    write_atomic(&path, script.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    println!(
        "wrote {}\nsubmit:  sbatch {}\nthen:    {} merge {}",
        path.display(),
        path.display(),
        exe.display(),
        out.display()
    );
    Ok(())
}

/// Every results file of a sweep folder: results.csv and the shards'.
fn results_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                n == "results.csv" || (n.starts_with("results-shard-") && n.ends_with(".csv"))
            })
        })
        .collect();
    files.sort();
    Ok(files)
}

fn read_plan(dir: &Path) -> Result<Plan, String> {
    let path = dir.join("plan.json");
    let text = fs::read_to_string(&path).map_err(|e| {
        format!(
            "{}: {e} (is {} a swirl sweep folder?)",
            path.display(),
            dir.display()
        )
    })?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

pub fn merge(args: MergeArgs) -> Result<(), String> {
    let plan = read_plan(&args.dirs[0])?;
    let mut sources = Vec::new();
    for dir in &args.dirs {
        let other = read_plan(dir)?;
        if other != plan {
            return Err(format!(
                "{} and {} hold different sweeps (their plan.json differ)",
                args.dirs[0].display(),
                dir.display()
            ));
        }
        for file in results_files(dir)? {
            let text = fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
            let origin = file.display().to_string();
            let rows = study::parse_results(&text, &origin)?;
            sources.push((origin, rows));
        }
    }
    let files = sources.len();
    let rows = study::merge_rows(sources)?;
    let out = args.out.clone().unwrap_or_else(|| args.dirs[0].clone());
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    if out != args.dirs[0] {
        for name in ["plan.json", "sweep.toml"] {
            if let Ok(bytes) = fs::read(args.dirs[0].join(name)) {
                write_atomic(&out.join(name), &bytes)
                    .map_err(|e| format!("{}: {e}", out.display()))?;
            }
        }
    }
    let path = out.join("results.csv");
    write_atomic(&path, study::results_csv(&rows).as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let missing: Vec<&str> = plan
        .points
        .iter()
        .filter(|p| !rows.iter().any(|r| r.index == p.index))
        .map(|p| p.name.as_str())
        .collect();
    println!(
        "merged {} of {} points from {files} file(s) into {}",
        rows.len(),
        plan.points.len(),
        path.display()
    );
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} point(s) have no results yet: {}",
            missing.len(),
            missing.join(", ")
        ))
    }
}

fn read_results(dir: &Path) -> Result<Vec<ResultRow>, String> {
    let path = dir.join("results.csv");
    let text = fs::read_to_string(&path).map_err(|e| {
        format!(
            "{}: {e} (run `swirl sweep … --out {}` first, or `swirl merge` for shards)",
            path.display(),
            dir.display()
        )
    })?;
    study::parse_results(&text, &path.display().to_string())
}

fn read_sweep_file(dir: &Path) -> Result<SweepFile, String> {
    let path = dir.join("sweep.toml");
    let text = fs::read_to_string(&path).map_err(|e| {
        format!(
            "{}: {e} (swirl plot draws sweeps made from a sweep file)",
            path.display()
        )
    })?;
    SweepFile::parse(&text, &path.display().to_string())
}

/// The configuration a point ran with (its summary.json, else its config.toml).
fn point_config(point_dir: &Path) -> Result<Config, String> {
    let summary = point_dir.join("summary.json");
    if let Ok(text) = fs::read_to_string(&summary) {
        if let Ok(s) = serde_json::from_str::<RunSummary>(&text) {
            return Ok(s.config);
        }
    }
    let path = point_dir.join("config.toml");
    let text = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    Config::from_toml(&text, &path.display().to_string()).map_err(|e| e.to_string())
}

/// "A = 7, P = 120" from a point name "A=7_P=120_seed=1".
fn point_label(name: &str) -> String {
    name.split('_')
        .filter(|p| !p.starts_with("seed="))
        .map(|p| p.replacen('=', " = ", 1))
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn plot(args: PlotArgs) -> Result<(), String> {
    use swirl::study::PlotKind;
    let file = read_sweep_file(&args.dir)?;
    let spec = file.plot.clone().ok_or_else(|| {
        format!(
            "{}: the sweep file has no [plot] section",
            args.dir.join("sweep.toml").display()
        )
    })?;
    let rows = read_results(&args.dir)?;
    if rows.is_empty() {
        return Err(format!(
            "{}: no finished points to draw",
            args.dir.join("results.csv").display()
        ));
    }
    let out = args.out.clone().unwrap_or_else(|| args.dir.clone());
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut files = swirl::study::plot::figures(&spec, &rows, &file.title)?;
    if spec.kind == PlotKind::Snapshots {
        files.push(snapshot_panel(&args.dir, &spec, &rows, &file.title)?);
    }
    for f in &files {
        let path = out.join(&f.name);
        write_atomic(&path, &f.contents).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn snapshot_panel(
    dir: &Path,
    spec: &swirl::study::PlotSpec,
    rows: &[ResultRow],
    title: &str,
) -> Result<swirl::study::plot::FigureFile, String> {
    use swirl::analysis::order::{fractions, OrderAnalysis};
    use swirl::engine::state::Disks;
    // The figure's cycles that the runs reached, and each run's last cycle (the paper's
    // "after 100 cycles" is the last snapshot at any fidelity).
    let longest = rows.iter().map(|r| r.cycles).max().unwrap_or(0);
    let mut cycles: Vec<u64> = spec
        .cycles
        .iter()
        .copied()
        .filter(|&c| c <= longest)
        .chain(rows.iter().map(|r| r.cycles))
        .collect();
    cycles.sort_unstable();
    cycles.dedup();
    let mut tiles: Vec<Vec<Option<swirl::study::plot::Tile>>> = Vec::new();
    for row in rows {
        let point_dir = dir.join("points").join(&row.point);
        let config = point_config(&point_dir)?;
        let mut line = Vec::new();
        for &cycle in &cycles {
            let path = point_dir.join(format!("snapshot-cycle-{cycle:04}.xyz"));
            let Ok(text) = fs::read_to_string(&path) else {
                line.push(None);
                continue;
            };
            let snap = swirl::io::xyz::read_frame(&text)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            let orders = OrderAnalysis::default().analyze(&snap.positions, &config.order);
            let f = fractions(&orders);
            let disks = Disks::at_rest(
                snap.positions,
                config.system.disk_diameter,
                config.system.disk_mass,
            );
            let mut world = config.world(disks);
            world.step = cycle * config.steps_per_cycle();
            let png = swirl::io::picture::render_png(&world, &orders, 460)?;
            line.push(Some((
                png,
                format!("f_hex = {:.2}, f_sq = {:.2}", f.hexagonal, f.square),
            )));
        }
        tiles.push(line);
    }
    let labels: Vec<String> = rows.iter().map(|r| point_label(&r.point)).collect();
    let svg = swirl::study::plot::snapshot_panel_svg(
        title,
        &swirl::study::plot::fidelity_line(rows),
        &labels,
        &cycles,
        &|r, c| tiles[r][c].clone(),
    );
    Ok(swirl::study::plot::FigureFile {
        name: "snapshots.svg".into(),
        contents: svg.into_bytes(),
    })
}

pub fn sensitivity(args: SensitivityArgs) -> Result<(), String> {
    use swirl::study::sensitivity::{score, Classifier, PointFractions};
    let mut classifiers = Vec::new();
    for &cutoff in &args.cutoffs {
        for &window in &args.windows {
            for &min_neighbors in &args.min_neighbors {
                classifiers.push(Classifier {
                    cutoff,
                    window,
                    min_neighbors,
                });
            }
        }
    }
    for c in &classifiers {
        c.check()?;
    }
    let mut points: Vec<PointFractions> = Vec::new();
    for dir in &args.dirs {
        let Ok(rows) = read_results(dir) else {
            eprintln!("skipping {}: no results.csv", dir.display());
            continue;
        };
        let sweep = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        for row in rows {
            let path = dir.join("points").join(&row.point).join("frames.txt");
            let Ok(text) = fs::read_to_string(&path) else {
                eprintln!("skipping {}: no frames", path.display());
                continue;
            };
            let frames = swirl::io::frames::parse_frames(&text);
            if frames.is_empty() {
                continue;
            }
            let config = point_config(&dir.join("points").join(&row.point))?;
            points.push(PointFractions::measure(
                &sweep,
                row,
                &frames,
                &config.order,
                &classifiers,
            ));
        }
    }
    if points.is_empty() {
        return Err("no point with frames.txt found in the given sweep folders".into());
    }
    let default = Classifier::from_order(&Config::default().order);
    let (table, csv) = score(&points, &classifiers, &default);
    print!("{table}");
    if let Some(out) = &args.out {
        fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
        for (name, text) in [("README.md", &table), ("points.csv", &csv)] {
            let path = out.join(name);
            write_atomic(&path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    Ok(())
}
