//! A sweep folder: its plan, its results files (whole or shards), its point folders, and
//! what is made from them (the merged results, the figures, the frames for reclassifying).
//!
//! ```text
//! DIR/plan.json                     the grid (a folder holds one sweep, never two)
//! DIR/sweep.toml                    the sweep file, when the sweep came from one
//! DIR/results.csv                   one row per finished point (or results-shard-K-of-N.csv)
//! DIR/sweep.json                    the finished points' checksums
//! DIR/points/NAME/                  each point's run folder (protocol::run_folder)
//! ```

use crate::config::Config;
use crate::io::atomic::write_atomic;
use crate::protocol::run::RunSummary;
use crate::study::{self, Plan, PlotSpec, ResultRow, SweepFile};
use std::fs;
use std::path::{Path, PathBuf};

/// Write DIR/plan.json, or check that the folder already holds this very plan: results of
/// another sweep are never mixed in or overwritten.
pub fn claim_folder(out: &Path, plan: &Plan) -> Result<(), String> {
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

/// For a refined sweep (`swirl sweep --refine`), whose plan grows by rounds: write
/// DIR/plan.json unless the folder holds this plan or a longer one that begins with it, and
/// refuse a plan that differs from the folder's where both have points (another sweep, or a
/// refinement planned from other results).
pub fn claim_refined_folder(out: &Path, plan: &Plan) -> Result<(), String> {
    let path = out.join("plan.json");
    if let Ok(existing) = fs::read_to_string(&path) {
        let held: Plan =
            serde_json::from_str(&existing).map_err(|e| format!("{}: {e}", path.display()))?;
        let n = held.points.len().min(plan.points.len());
        if held.title != plan.title
            || held.fidelity != plan.fidelity
            || held.points[..n] != plan.points[..n]
        {
            let first = (0..n).find(|&i| held.points[i] != plan.points[i]);
            let at = first.map_or(String::new(), |i| {
                format!(
                    " (point {i}: {} there, {} here)",
                    held.points[i].name, plan.points[i].name
                )
            });
            return Err(format!(
                "{} holds another sweep or refinement (`{}` at {} fidelity){at}; its finished \
                 points would not match this one. Use another --out, or remove the folder.",
                out.display(),
                held.title,
                held.fidelity.name()
            ));
        }
        if held.points.len() >= plan.points.len() {
            return Ok(());
        }
    }
    let json = serde_json::to_string_pretty(plan).expect("plans serialise") + "\n";
    write_atomic(&path, json.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

/// Every results file of a sweep folder: results.csv and the shards'.
pub fn results_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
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

pub fn read_plan(dir: &Path) -> Result<Plan, String> {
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

/// What [`merge_folders`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The joined results.csv.
    pub path: PathBuf,
    pub rows: usize,
    pub points: usize,
    pub files: usize,
    /// Points of the plan without a row yet.
    pub missing: Vec<String>,
}

/// Join the results files of `dirs` (folders of one sweep) in grid order into
/// `out`/results.csv (default: the first folder). Folders of different sweeps are refused;
/// what is there is written even when points are missing.
pub fn merge_folders(dirs: &[PathBuf], out: Option<&Path>) -> Result<Merged, String> {
    let plan = read_plan(&dirs[0])?;
    let mut sources = Vec::new();
    for dir in dirs {
        let other = read_plan(dir)?;
        if other != plan {
            return Err(format!(
                "{} and {} hold different sweeps (their plan.json differ)",
                dirs[0].display(),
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
    let out = out.map_or_else(|| dirs[0].clone(), Path::to_path_buf);
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    if out != dirs[0] {
        for name in ["plan.json", "sweep.toml"] {
            if let Ok(bytes) = fs::read(dirs[0].join(name)) {
                write_atomic(&out.join(name), &bytes)
                    .map_err(|e| format!("{}: {e}", out.display()))?;
            }
        }
    }
    let path = out.join("results.csv");
    write_atomic(&path, study::results_csv(&rows).as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let missing: Vec<String> = plan
        .points
        .iter()
        .filter(|p| !rows.iter().any(|r| r.index == p.index))
        .map(|p| p.name.clone())
        .collect();
    Ok(Merged {
        path,
        rows: rows.len(),
        points: plan.points.len(),
        files,
        missing,
    })
}

/// DIR/results.csv, parsed.
pub fn read_results(dir: &Path) -> Result<Vec<ResultRow>, String> {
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

/// DIR/sweep.toml, parsed.
pub fn read_sweep_file(dir: &Path) -> Result<SweepFile, String> {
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
pub fn point_config(point_dir: &Path) -> Result<Config, String> {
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
pub fn point_label(name: &str) -> String {
    name.split('_')
        .filter(|p| !p.starts_with("seed="))
        .map(|p| p.replacen('=', " = ", 1))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Draw the figures of the sweep in `dir` (its sweep file's `[plot]`, from results.csv and,
/// for snapshot panels, the points' snapshots) into `out` (default: `dir`); returns the
/// files written.
pub fn plot_folder(dir: &Path, out: Option<&Path>) -> Result<Vec<PathBuf>, String> {
    use crate::study::PlotKind;
    if dir.join("timeseries.csv").is_file() && !dir.join("sweep.toml").exists() {
        return plot_run(dir, out);
    }
    if !dir.is_dir() {
        return Err(format!(
            "{}: no such folder; `swirl plot DIR` draws a sweep folder or a run folder (the \
             --out of swirl sweep or swirl run)",
            dir.display()
        ));
    }
    if !dir.join("sweep.toml").exists() {
        if dir.join("plan.json").exists() {
            return plot_vary_sweep(dir, out);
        }
        return Err(format!(
            "{}: neither a sweep folder (sweep.toml) nor a run folder (timeseries.csv)",
            dir.display()
        ));
    }
    let file = read_sweep_file(dir)?;
    let spec = file.plot.clone().ok_or_else(|| {
        format!(
            "{}: the sweep file has no [plot] section",
            dir.join("sweep.toml").display()
        )
    })?;
    let rows = read_results(dir)?;
    if rows.is_empty() {
        return Err(format!(
            "{}: no finished points to draw",
            dir.join("results.csv").display()
        ));
    }
    let out = out.map_or_else(|| dir.to_path_buf(), Path::to_path_buf);
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let refined = match &file.refine {
        Some(r) => {
            let lattice = file.lattice(&dir.join("sweep.toml").display().to_string())?;
            let fidelity = study::Fidelity::parse(&rows[0].fidelity)?;
            let progress = file.refinement_progress(r, &lattice, fidelity, &rows);
            Some(crate::study::plot::Refined::of(
                r, &lattice, &rows, &progress,
            ))
        }
        None => None,
    };
    let mut files = crate::study::plot::figures_refined(
        &spec,
        &rows,
        &file.title,
        &file.paper,
        refined.as_ref(),
    )?;
    if spec.kind == PlotKind::Snapshots {
        files.push(snapshot_panel(dir, &spec, &rows, &file.title)?);
    }
    let mut written = Vec::new();
    for f in &files {
        let path = out.join(&f.name);
        write_atomic(&path, &f.contents).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// The figures of a sweep made with `--vary` (no sweep file, no [plot] section), drawn by
/// its varied keys: f_hex and f_sq against the last key, one curve per value of the other.
fn plot_vary_sweep(dir: &Path, out: Option<&Path>) -> Result<Vec<PathBuf>, String> {
    let plan = read_plan(dir)?;
    let mut keys: Vec<String> = Vec::new();
    for p in &plan.points {
        for s in p.own_sets() {
            let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k).trim();
            if key != "seed" && !keys.iter().any(|k| k == key) {
                keys.push(key.to_owned());
            }
        }
    }
    let rows = read_results(dir)?;
    if rows.is_empty() {
        return Err(format!(
            "{}: no finished points to draw",
            dir.join("results.csv").display()
        ));
    }
    if let Some(k) = keys.iter().find(|k| rows[0].get(k).is_none()) {
        return Err(format!(
            "{}: the sweep varies `{k}`, which results.csv has no column for; the numbers are \
             in {}, and a sweep file with a [plot] section can draw it",
            dir.display(),
            dir.join("results.csv").display()
        ));
    }
    let (x, series) = match keys.as_slice() {
        [] => {
            return Err(format!(
                "{}: the sweep varies nothing but seeds; `swirl plot` needs a varied key",
                dir.display()
            ))
        }
        [x] => (x.clone(), "N".to_owned()),
        [series, x] => (x.clone(), series.clone()),
        _ => {
            return Err(format!(
                "{}: the sweep varies {} keys ({}); `swirl plot` draws one or two, so a sweep \
                 file with a [plot] section is needed to say which go on the axes",
                dir.display(),
                keys.len(),
                keys.join(", ")
            ))
        }
    };
    let spec = PlotSpec {
        kind: crate::study::PlotKind::Curves,
        x: Some(x),
        y: None,
        series: Some(series),
        quantities: vec!["f_hex".into(), "f_sq".into()],
        cycles: Vec::new(),
        ordered_contour: None,
    };
    let out = out.map_or_else(|| dir.to_path_buf(), Path::to_path_buf);
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut written = Vec::new();
    for f in crate::study::plot::figures(&spec, &rows, &plan.title)? {
        let path = out.join(&f.name);
        write_atomic(&path, &f.contents).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

fn snapshot_panel(
    dir: &Path,
    spec: &PlotSpec,
    rows: &[ResultRow],
    title: &str,
) -> Result<crate::study::plot::FigureFile, String> {
    use crate::analysis::order::{fractions, OrderAnalysis};
    use crate::engine::state::Disks;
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
    let mut tiles: Vec<Vec<Option<crate::study::plot::Tile>>> = Vec::new();
    for row in rows {
        let point_dir = dir.join("points").join(&row.point);
        if !point_dir.is_dir() {
            return Err(format!(
                "{}: not here; the snapshot panels are drawn from each point's snapshots, which \
                 this folder does not keep (the figure already in it was drawn where they were; \
                 rerun the sweep to draw it again)",
                point_dir.display()
            ));
        }
        let config = point_config(&point_dir)?;
        let mut line = Vec::new();
        for &cycle in &cycles {
            let path = point_dir.join(format!("snapshot-cycle-{cycle:04}.xyz"));
            let Ok(text) = fs::read_to_string(&path) else {
                line.push(None);
                continue;
            };
            let snap = crate::io::xyz::read_frame(&text)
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
            let png = crate::io::picture::render_png(
                &world,
                &orders,
                460,
                &crate::io::picture::Caption::none(),
            )?;
            line.push(Some((
                png,
                format!("f_hex = {:.2}, f_sq = {:.2}", f.hexagonal, f.square),
            )));
        }
        tiles.push(line);
    }
    // Rows of one state point with several seeds say which seed they are.
    let several_seeds = rows.windows(2).any(|w| w[0].seed != w[1].seed);
    let labels: Vec<String> = rows
        .iter()
        .map(|r| match several_seeds {
            true => format!("{}, seed {}", point_label(&r.point), r.seed),
            false => point_label(&r.point),
        })
        .collect();
    let svg = crate::study::plot::snapshot_panel_svg(
        title,
        &crate::study::plot::fidelity_line(rows),
        &labels,
        &cycles,
        &|r, c| tiles[r][c].clone(),
    );
    Ok(crate::study::plot::FigureFile {
        name: "snapshots.svg".into(),
        contents: svg.into_bytes(),
    })
}

/// Every point with kept frames in the sweep folders `dirs`, its fractions measured under
/// each of `classifiers`; and a line for each folder or point skipped (no results, no
/// frames).
pub fn measure_folders(
    dirs: &[PathBuf],
    classifiers: &[crate::study::sensitivity::Classifier],
) -> Result<(Vec<crate::study::sensitivity::PointFractions>, Vec<String>), String> {
    use crate::study::sensitivity::PointFractions;
    let mut skipped = Vec::new();
    let mut points: Vec<PointFractions> = Vec::new();
    for dir in dirs {
        let Ok(rows) = read_results(dir) else {
            skipped.push(format!("skipping {}: no results.csv", dir.display()));
            continue;
        };
        let sweep = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut cutoffs: Vec<f64> = classifiers.iter().map(|c| c.cutoff).collect();
        cutoffs.sort_by(f64::total_cmp);
        cutoffs.dedup();
        for row in rows {
            let point_dir = dir.join("points").join(&row.point);
            let config = match point_config(&point_dir) {
                Ok(config) => config,
                Err(why) => {
                    skipped.push(format!("skipping {}: {why}", point_dir.display()));
                    continue;
                }
            };
            let records = match crate::study::point::order_records(&point_dir, &config, &cutoffs) {
                Ok(records) => records,
                Err(why) => {
                    skipped.push(format!("skipping {}: {why}", point_dir.display()));
                    continue;
                }
            };
            points.push(PointFractions::measure(
                &sweep,
                row,
                &records,
                &config.order,
                classifiers,
            )?);
        }
    }
    Ok((points, skipped))
}

/// The time series of one run folder (`swirl run --out DIR`): order, energies and contacts
/// against t/P, three SVG figures.
pub fn plot_run(dir: &Path, out: Option<&Path>) -> Result<Vec<PathBuf>, String> {
    let path = dir.join("timeseries.csv");
    let text = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
        match row {
            Ok(r) if r.len() == header.len() => rows.push(r),
            _ => {
                return Err(format!(
                    "{}:{}: not a row of numbers",
                    path.display(),
                    k + 2
                ))
            }
        }
    }
    if rows.is_empty() {
        return Err(format!("{}: no samples yet", path.display()));
    }
    let config = fs::read_to_string(dir.join("config.toml"))
        .ok()
        .and_then(|t| Config::from_toml(&t, "config.toml").ok());
    let state = config
        .as_ref()
        .map_or_else(String::new, crate::protocol::run_folder::state_point_label);
    // The averaging window: the last cycles of the configured run, shaded on the figures.
    let window = config.as_ref().map(|c| {
        let end = c.protocol.cycles as f64;
        (end - crate::protocol::run::averaged_cycles(c) as f64, end)
    });
    let subtitle = match window {
        Some((a, b)) => format!(
            "{}; shaded: the averaging window, t/P from {a} to {b}; t0 = sqrt(σ/g)",
            dir.display()
        ),
        None => dir.display().to_string(),
    };
    let figures = [
        (
            "timeseries-order.svg",
            vec![("f_hex", "f_hex"), ("f_sq", "f_sq")],
            "fraction of disks",
            "order",
        ),
        (
            "timeseries-energy.svg",
            vec![
                ("kinetic_energy", "translational"),
                ("rotational_energy", "rotational"),
            ],
            "kinetic energy / mgσ (lab frame)",
            "kinetic energy",
        ),
        (
            "timeseries-contacts.svg",
            vec![
                ("contacts", "contacts"),
                ("wall_contacts", "wall contacts"),
                ("bridges", "bridges"),
                ("sliding", "sliding"),
            ],
            "number",
            "contacts and bridges",
        ),
    ];
    let out = out.map_or_else(|| dir.to_path_buf(), Path::to_path_buf);
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut written = Vec::new();
    let column = |name: &str| header.iter().position(|h| *h == name);
    let cycle = column("cycle").ok_or_else(|| format!("{}: no cycle column", path.display()))?;
    for (file, quantities, y_label, what) in figures {
        let series: Vec<(&str, Vec<(f64, f64)>)> = quantities
            .iter()
            .filter_map(|(q, label)| {
                column(q).map(|c| (*label, rows.iter().map(|r| (r[cycle], r[c])).collect()))
            })
            .collect();
        let title = if state.is_empty() {
            format!("{what} against t/P")
        } else {
            format!("{state}: {what} against t/P")
        };
        let svg = crate::study::plot::timeseries_svg(&series, y_label, &title, &subtitle, window);
        let path = out.join(file);
        write_atomic(&path, svg.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
        // The same figure as a picture.
        let png = crate::study::plot::timeseries_png(&series, y_label, &title, &subtitle, window)?;
        let path = out.join(file.replace(".svg", ".png"));
        write_atomic(&path, &png).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}
