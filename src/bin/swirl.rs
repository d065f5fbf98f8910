//! The `swirl` command line.

use clap::{Args, Parser, Subcommand};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use swirl::analysis::order::OrderAnalysis;
use swirl::config::Config;
use swirl::io::atomic::write_atomic;
use swirl::io::xyz;
use swirl::protocol::init::{check_inside_container, random_positions};
use swirl::protocol::run_folder::{
    describe_config, random_start, read_checkpoint, run_in_folder, snapshot_start,
};

#[path = "swirl/refine.rs"]
mod refine;
#[path = "swirl/study.rs"]
mod study;
use study::{merge, plot, sensitivity, sweep};

#[derive(Parser)]
#[command(
    name = "swirl",
    version,
    about = "Deterministic DEM engine for swirled dry and wet granular disks",
    long_about = "Deterministic DEM engine for swirled dry and wet granular disks.\n\n\
        The embedded default is the paper's first snapshot figure: dry disks, N = 250, \
        A = 7, P = 120, γ_b = 0.1, run for 10 cycles (the paper's protocol, 100 cycles, \
        with --paper). Every parameter can be changed with a TOML file (--config) and \
        --set key=value.",
    after_help = "Examples:\n  \
        swirl run                                   # the default state point into ./out\n  \
        swirl run --set wet=true --set A=9.5 --set P=55 --paper --out wet\n  \
        swirl plot out                              # the run's time series\n  \
        swirl validate                              # the validation suite and its report\n  \
        swirl <COMMAND> --help                      # each command's options and examples"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one state point and write summary.json, timeseries.csv and snapshots to --out.
    #[command(
        after_help = "Examples:\n  swirl run                                    # the default state point, 10 cycles, into ./out\n  swirl run --paper --out a7-p120              # the paper's protocol (100 cycles, last 80 averaged)\n  swirl run --set wet=true --set A=9.5 --set P=55 --trajectory 4\n  swirl run --init out/snapshot-cycle-0010.xyz --cycles 5 --out more\n  swirl run --resume a7-p120                   # after Ctrl-C or a kill"
    )]
    Run(RunArgs),
    /// Print the effective configuration as TOML that `swirl run --config` reads back.
    #[command(
        after_help = "Examples:\n  swirl config                                 # every key with its default\n  swirl config --set wet=true --set A=9.5 > wet.toml && swirl run --config wet.toml"
    )]
    Config(ConfigArgs),
    /// Print per-disk q6, neighbour count and class of an (extended) XYZ file, or of a run's order record: each disk's share of the samples in each class and its time average.
    #[command(
        after_help = "Examples:\n  swirl analyze out/snapshot-cycle-0010.xyz    # fractions first, then one CSV row per disk\n  swirl analyze out/snapshot-cycle-0010.xyz --json --set order.cutoff=1.3\n  swirl analyze sweep/points/A=5_P=15_seed=1/order-record.bin --reading q6-value\n                                               # how long each disk stays hexagonal"
    )]
    Analyze(AnalyzeArgs),
    /// Run the validation suite and write its report (README.md and its figures, SVG and PNG).
    #[command(
        after_help = "Examples:\n  swirl validate                               # every case; writes reports/validation/README.md\n  swirl validate --out /tmp/report"
    )]
    Validate(ValidateArgs),
    /// One two-disk or disk–wall impact with the engine, next to its reference.
    #[command(
        after_help = "Examples:\n  swirl collide --law hertz --speed 1          # head-on pair, next to the closed form\n  swirl collide --law hertz --wall --speed 1 --angle 60 --json"
    )]
    Collide(CollideArgs),
    /// Time K steps of a standard system: ns per particle-step, steps per second, contacts
    /// per disk and the time split between neighbour search, pair forces, wall and
    /// integration.
    #[command(
        after_help = "Examples:\n  swirl bench --scenario pressed-pile --steps 20000\n  swirl bench --sweep 4 --threads 2"
    )]
    Bench(BenchArgs),
    /// Run a grid of state points (a sweep file, or every combination of --vary values and
    /// --seeds) on all cores, or one --shard of it, or write a Slurm job array (--slurm).
    /// Finished points are kept, so rerunning the same command after a crash or Ctrl-C only
    /// runs what is missing. Writes DIR/points/<point>/, DIR/results.csv and DIR/sweep.json.
    #[command(
        after_help = "Examples:\n  swirl sweep validation/paper/dry-damping.toml --fidelity quick --out dry-damping\n  swirl sweep --vary A=5,7,9.5 --vary P=55,80 --seeds 1,2 --cycles 10 --out grid\n  swirl sweep validation/paper/dry-diagram.toml --shard 2/4 --out dry-diagram\n  swirl sweep validation/paper/dry-diagram.toml --refine --out dry-map   # coarse grid, then along the contour"
    )]
    Sweep(SweepArgs),
    /// Join the results of a sweep's shards (from one folder or several) into results.csv.
    #[command(
        after_help = "Examples:\n  swirl merge dry-diagram                      # joins results-shard-*.csv into results.csv"
    )]
    Merge(MergeArgs),
    /// Draw a sweep's figure (curves, diagram or snapshot panels) from its results, without
    /// running anything.
    #[command(
        after_help = "Examples:\n  swirl plot dry-damping                       # a sweep's figure, from its results.csv\n  swirl plot out                               # a run's time series (order, energies, contacts)"
    )]
    Plot(PlotArgs),
    /// Reclassify the finished points of sweeps (from their order records or kept frames)
    /// under other readings, q6 windows, cutoffs and neighbour conditions, and score each
    /// against the paper's reported numbers.
    #[command(
        after_help = "Examples:\n  swirl sensitivity reports/paper/quick/dry-diagram --windows 0.03,0.05,0.07\n  swirl sensitivity reports/paper/paper/wet-maximum --readings all\n  swirl sensitivity reports/paper/paper/dry-maximum-fine reports/paper/paper/dry-damping-paper --readings all --maxima P:gamma_b\n  swirl sensitivity reports/paper/paper/dry-diagram reports/paper/paper/wet-diagram --readings all --regions"
    )]
    Sensitivity(SensitivityArgs),
    /// Run the physics cross-check against LAMMPS (two-body impacts and swirled state
    /// points in both engines) and write its report. Needs `lmp`.
    #[command(
        name = "cross-check",
        after_help = "Examples:\n  swirl cross-check --out reports/lammps          # both tables (about 20 core-minutes)\n  swirl cross-check --impacts-only --out /tmp/lammps"
    )]
    CrossCheck(CrossCheckArgs),
}

#[derive(Args)]
struct CrossCheckArgs {
    /// Report directory (created if needed).
    #[arg(short, long, default_value = "reports/lammps")]
    out: PathBuf,
    /// Only the two-body impacts (seconds); the state points are taken from the
    /// state-points.csv the last full run left in --out, when there is one.
    #[arg(long)]
    impacts_only: bool,
    /// Seeds of every state point.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    seeds: Vec<u64>,
}

#[derive(Args)]
struct SweepArgs {
    /// A sweep file (validation/paper/*.toml): fixed settings, axes, seeds, the quick
    /// protocol and the figure. Without it, the grid comes from --vary.
    #[arg(value_name = "SWEEP.toml")]
    file: Option<PathBuf>,
    /// `paper`: 100 cycles averaged over the last 80, dt = t_c/50, the file's full grid (the
    /// default with a sweep file). `quick`: the file's [quick] protocol and coarser grid.
    #[arg(long, value_parser = swirl::study::Fidelity::parse)]
    fidelity: Option<swirl::study::Fidelity>,
    #[command(flatten)]
    config: ConfigArgs,
    /// A parameter and its values, `--vary A=5,7,9.5` (keys as for --set); repeat it for
    /// more parameters.
    #[arg(long, value_name = "KEY=V1,V2,...", conflicts_with = "file")]
    vary: Vec<String>,
    /// Seeds run at every point, `--seeds 1,2,3` (default: the sweep file's, or the
    /// configured seed).
    #[arg(long, value_delimiter = ',')]
    seeds: Vec<u64>,
    /// Number of drive cycles of every point (overrides the fidelity's).
    #[arg(long, value_parser = at_least_one_cycle)]
    cycles: Option<u64>,
    /// Output folder (created if needed).
    #[arg(long, short, default_value = "sweep")]
    out: PathBuf,
    /// State points run at once (default: one per core).
    #[arg(long, alias = "threads", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
    /// Checkpoint every point at the end of every this many cycles.
    #[arg(long, value_name = "CYCLES", value_parser = clap::value_parser!(u64).range(1..))]
    checkpoint_every: Option<u64>,
    /// Run only slice K of N of the grid (points K, K+N, K+2N, …); its results go to
    /// DIR/results-shard-K-of-N.csv, which `swirl merge DIR` joins.
    #[arg(long, value_name = "K/N", value_parser = swirl::study::Shard::parse)]
    shard: Option<swirl::study::Shard>,
    /// Refine the contour of the sweep file's [refine] section: run its coarse grid, then
    /// round by round the points it adds where neighbours straddle the contour, until the
    /// contour is placed to the stated resolution and error. With --shard, one round's slice
    /// per command (run it again for the next round). DIR/refinement.md says why each point
    /// was added.
    #[arg(long, requires = "file", conflicts_with = "reclassify")]
    refine: bool,
    /// Do not run: print what the sweep costs and how much of it is still to run in DIR (its
    /// finished points and checkpoints taken off), and write nothing.
    #[arg(long, conflicts_with = "slurm")]
    estimate: bool,
    /// Run nothing: keep the finished points and reclassify them under this configuration's
    /// `[order]` from their order records or frames; refused, naming them, if any point
    /// would have to run.
    #[arg(long, conflicts_with_all = ["slurm", "estimate"])]
    reclassify: bool,
    /// Do not run: write DIR/sweep.sbatch, a Slurm job array of TASKS shards of this sweep.
    #[arg(long, value_name = "TASKS", value_parser = clap::value_parser!(u64).range(1..))]
    slurm: Option<u64>,
    /// CPUs per array task of --slurm (each runs that many points at once).
    #[arg(long, default_value_t = 1, requires = "slurm")]
    slurm_cpus: u16,
    /// Time limit per array task of --slurm, as sbatch reads it (e.g. 04:00:00).
    #[arg(long, requires = "slurm")]
    slurm_time: Option<String>,
    /// Extra `#SBATCH` lines of --slurm, e.g. `--slurm-option=--partition=short`.
    #[arg(long = "slurm-option", requires = "slurm")]
    slurm_options: Vec<String>,
}

#[derive(Args)]
struct MergeArgs {
    /// Sweep folders whose results (results.csv and results-shard-*.csv) are joined.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where the joined results.csv goes (default: the first folder).
    #[arg(long, short)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct PlotArgs {
    /// A sweep folder (with results.csv and sweep.toml).
    dir: PathBuf,
    /// Where the figures go (default: the sweep folder).
    #[arg(long, short)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct SensitivityArgs {
    /// Sweep folders whose points kept frames.txt or an order record (`order-record.bin`:
    /// its own cutoff only).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Neighbour cutoffs r_q to try.
    #[arg(long, value_delimiter = ',', default_value = "1.1,1.2,1.3,1.4")]
    cutoffs: Vec<f64>,
    /// Half-widths of the q6 windows to try (0.077 is the widest at which the hexagonal
    /// and square windows do not overlap).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.01,0.02,0.03,0.05,0.07"
    )]
    windows: Vec<f64>,
    /// Minimum neighbour counts to try.
    #[arg(long, value_delimiter = ',', default_value = "2,3,4")]
    min_neighbors: Vec<usize>,
    /// Neighbour counts a hexagonal disk needs at least, to try (6: the triangular lattice's
    /// six).
    #[arg(long, value_delimiter = ',', default_value = "3")]
    hexagonal_min_neighbors: Vec<usize>,
    /// Whether a square disk needs exactly four neighbours, to try (`false,true` for both).
    #[arg(long, value_delimiter = ',', default_value = "false")]
    square_exactly_four: Vec<bool>,
    /// Schemes to try: windows, nearest, two-stage, time-averaged.
    #[arg(long, value_delimiter = ',', default_value = "windows")]
    schemes: Vec<String>,
    /// Instead of the grid above, the named readings of the paper's text: coordination,
    /// q6-value, nearest, two-stage, time-averaged, or `all`.
    #[arg(long, value_delimiter = ',')]
    readings: Vec<String>,
    /// Where each curve of f_hex has its maximum and how it moves from one curve to the next
    /// (`X:SERIES`, e.g. `P:gamma_b`; `X:SERIES:f_sq` for f_sq), under every rule: the maximum
    /// set within two combined seed errors of the largest mean, as in
    /// validation/paper/criteria.md.
    #[arg(long, value_name = "X:SERIES")]
    maxima: Option<String>,
    /// The folders are (P, A) maps made with `swirl sweep --refine` (one dry, one wet): under
    /// every rule, the verdicts on their regions (where the disordered and hexagonal places
    /// lie, the rise of square order, the wet region's shift, the wet maximum) and each map's
    /// extents along its coarse rows, as in validation/paper/criteria.md.
    #[arg(long)]
    regions: bool,
    /// Write the table (Markdown) and the per-point numbers (CSV) here.
    #[arg(long, short)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct BenchArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// One of the benchmark scenarios (src/bench/scenario.rs): random-start, clustered,
    /// wet-cluster, pressed-pile, wet-maximum. Without it (and without --init): the configured state point
    /// from its random start.
    #[arg(long, conflicts_with = "init")]
    scenario: Option<String>,
    /// Start from the disks of an (extended) XYZ file, at rest. N is taken from the file.
    #[arg(long, value_name = "SNAPSHOT.xyz")]
    init: Option<PathBuf>,
    /// Steps to time.
    #[arg(long, default_value_t = 20_000)]
    steps: u64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Instead of one system: time N independent state points of the configured system
    /// (seeds seed, seed+1, …; --steps each) on one thread and on --threads.
    #[arg(long, value_name = "N", conflicts_with_all = ["scenario", "init"])]
    sweep: Option<usize>,
    /// Worker threads of --sweep (default: one per core).
    #[arg(long, requires = "sweep")]
    threads: Option<usize>,
    /// Keep the prepared scenario states in this folder and reuse them (the benches use
    /// target/bench-states).
    #[arg(long, value_name = "DIR", requires = "scenario")]
    state_cache: Option<PathBuf>,
    /// Also write the starting state as a LAMMPS data file (for benches/lammps/compare.sh).
    #[arg(long, value_name = "FILE")]
    lammps_data: Option<PathBuf>,
    /// Leave out the second, timed pass that splits the time by stage: the run is then the
    /// plain steps alone (scripts/instruction-gate.sh counts their instructions).
    #[arg(long)]
    no_split: bool,
}

#[derive(Args)]
struct ValidateArgs {
    /// Report directory (created if needed).
    #[arg(long, short, default_value = "reports/validation")]
    out: PathBuf,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum LawArg {
    Hertz,
    Linear,
}

#[derive(Args)]
struct CollideArgs {
    /// Normal force law.
    #[arg(long, value_enum, default_value = "hertz")]
    law: LawArg,
    /// Clamp the normal force at zero (no attraction at the end of the contact).
    #[arg(long)]
    clamp: bool,
    /// Hit the resting wall instead of an identical free disk.
    #[arg(long)]
    wall: bool,
    /// Normal approach speed (relative speed for a pair).
    #[arg(long)]
    speed: f64,
    /// Incidence angle from the normal in degrees (tangential velocity = speed · tan angle).
    #[arg(long, default_value_t = 0.0)]
    angle: f64,
    /// Initial spin of the moving disk.
    #[arg(long, default_value_t = 0.0)]
    spin: f64,
    /// Where in a step the contact begins, in [0, 1).
    #[arg(long, default_value_t = 0.5)]
    phase: f64,
    /// Override parameters, e.g. `--set wall.friction=0.3` (see `swirl config`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct ConfigArgs {
    /// TOML configuration file; fields it leaves out keep the paper's defaults.
    #[arg(long, short)]
    config: Option<PathBuf>,
    /// Override one field: `--set A=9.5`, `--set drive.period=55`, `--set wet=true`. Keys are
    /// dotted paths or the paper's symbols A, P, N, R, gamma_b, wet, C, r_crit, seed, cycles.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// The paper's protocol: 100 cycles, averaged over the last 80.
    #[arg(long)]
    paper: bool,
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Number of drive cycles (the same as --set cycles=N).
    #[arg(long, value_parser = at_least_one_cycle)]
    cycles: Option<u64>,
    /// Start from the disks of an (extended) XYZ file instead of a random placement:
    /// positions, and velocities and spins where the file has them. N is taken from the file.
    /// A snapshot holds no contact history: the tangential springs start at zero and the
    /// capillary bridges exist only where disks touch, so a wet pile loses its bridges across
    /// gaps. To continue a run exactly, use --resume with its checkpoint.
    #[arg(long, value_name = "SNAPSHOT.xyz")]
    init: Option<PathBuf>,
    /// Output directory (created if needed).
    #[arg(long, short, default_value = "out")]
    out: PathBuf,
    /// No progress bar (it is also hidden when stderr is not a terminal).
    #[arg(long, short)]
    quiet: bool,
    /// Write a checkpoint (DIR/checkpoint.swirl, atomically) at the end of every this many
    /// cycles. Ctrl-C and SIGTERM always write one before stopping.
    #[arg(long, value_name = "CYCLES", value_parser = clap::value_parser!(u64).range(1..))]
    checkpoint_every: Option<u64>,
    /// Continue the run whose output folder is DIR from its checkpoint; the result is bit for
    /// bit that of the uninterrupted run.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["init", "out"])]
    resume: Option<PathBuf>,
    /// Replace the run that --out already holds: its files (summary, checkpoint, snapshots,
    /// pictures, series, frames, figures) are removed before the new run starts. Without it a
    /// folder holding a run is refused, so that two runs are never mixed in one folder.
    #[arg(long, conflicts_with = "resume")]
    replace: bool,
    /// Also write DIR/trajectory.xyz, FRAMES frames per drive cycle in one extended XYZ file
    /// that OVITO plays as an animation (the same as --set output.trajectory_per_cycle=FRAMES;
    /// FRAMES must divide protocol.samples_per_cycle, 20 by default).
    #[arg(long, value_name = "FRAMES", value_parser = clap::value_parser!(u64).range(1..))]
    trajectory: Option<u64>,
}

#[derive(Args)]
struct AnalyzeArgs {
    /// The snapshot to analyse (extended XYZ), or a run's order record (order-record.bin).
    file: PathBuf,
    /// Print JSON instead of CSV.
    #[arg(long)]
    json: bool,
    /// Classification settings, e.g. `--set order.cutoff=1.3` (see `swirl config`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print the radial profile in this many rings of equal width from the container's
    /// centre to its wall (disks, area fraction, f_hex, f_sq, mean speed, mean speed left after
    /// the best rigid motion of all disks) instead of the per-disk rows; needs the container in the
    /// comment line, as swirl writes it, unless `--about cluster`.
    #[arg(long, value_name = "RINGS", value_parser = clap::value_parser!(u32).range(1..=1000))]
    radial: Option<u32>,
    /// Centre of the radial profile: the container's (`container`), or the disks' centroid
    /// out to the farthest disk (`cluster`: a cluster's core against its surface).
    #[arg(long, value_enum, default_value_t = RadialCentre::Container, requires = "radial")]
    about: RadialCentre,
    /// Classify by a named reading of the paper's text (coordination, q6-value, nearest,
    /// two-stage; docs/MODEL.md) instead of the configured rule.
    #[arg(long, value_name = "READING")]
    reading: Option<String>,
    /// Print the connected clusters of hexagonal and of square disks (two disks of a class
    /// joined when closer than the cutoff) instead of the per-disk rows.
    #[arg(long, conflicts_with = "radial")]
    clusters: bool,
}

/// Where `swirl analyze --radial` measures from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum RadialCentre {
    Container,
    Cluster,
}

/// `--cycles N`: a whole number of drive cycles, at least one.
pub fn at_least_one_cycle(text: &str) -> Result<u64, String> {
    match text.parse::<u64>() {
        Ok(0) => Err("a run needs at least one drive cycle".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{text}` is not a whole number of cycles")),
    }
}

/// `--set A 9.5` (two arguments) would reach clap as a stray `9.5`; say what was meant.
fn set_without_equals(args: &[String]) -> Option<String> {
    args.windows(2).find_map(|w| {
        (w[0] == "--set" && !w[1].contains('=')).then(|| {
            format!(
                "--set takes KEY=VALUE as one argument, e.g. `--set A=9.5` or \
                 `--set drive.period=55`; got `--set {}`",
                w[1]
            )
        })
    })
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    if let Some(message) = set_without_equals(&argv) {
        eprintln!("swirl: error: {message}");
        return ExitCode::from(2);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run(args),
        Command::Config(args) => effective_config(&args, &[]).map(|c| {
            print!("{}", describe_config(&c));
        }),
        Command::Analyze(args) => analyze(args),
        Command::Validate(args) => validate(args),
        Command::Collide(args) => collide(args),
        Command::Bench(args) => bench(args),
        Command::Sweep(args) => sweep(args),
        Command::Merge(args) => merge(args),
        Command::Plot(args) => plot(args),
        Command::Sensitivity(args) => sensitivity(args),
        Command::CrossCheck(args) => cross_check(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("swirl: error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Defaults, then the file, then `--paper`, then the extra settings, then `--set`.
fn effective_config(args: &ConfigArgs, extra: &[String]) -> Result<Config, String> {
    let base = match &args.config {
        Some(path) => {
            let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Config::from_toml(&text, &path.display().to_string()).map_err(|e| e.to_string())?
        }
        None => Config::default(),
    };
    let mut sets: Vec<String> = Vec::new();
    if args.paper {
        sets.push("protocol.cycles=100".into());
        sets.push("protocol.average_fraction=0.8".into());
    }
    sets.extend(extra.iter().cloned());
    sets.extend(args.set.iter().cloned());
    base.with_overrides(&sets).map_err(|e| e.to_string())
}

fn read_snapshot(path: &Path) -> Result<xyz::SnapshotDisks, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    xyz::read_frame(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn run(args: RunArgs) -> Result<(), String> {
    use swirl::protocol::checkpoint;
    if args.resume.is_none()
        && effective_config(&args.config, &[])?.order.scheme == swirl::config::Scheme::TimeAveraged
    {
        return Err(
            "order.scheme = \"time-averaged\" reads a finished run's order record, \
                    which sweeps keep and `swirl run` does not: run the point as a sweep \
                    (`swirl sweep`), or run it under another scheme and reclassify"
                .into(),
        );
    }
    // Ctrl-C and SIGTERM only raise this flag; the run stops at the next step boundary.
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .map_err(|e| format!("cannot install the signal handler: {e}"))?;
    }

    // One process per run folder: the lock is held until the run ends.
    let out = args.resume.clone().unwrap_or_else(|| args.out.clone());
    if args.resume.is_some() && !out.is_dir() {
        return Err(format!(
            "{}: no such run folder; --resume needs the output folder of a run started with \
             --checkpoint-every (or one stopped by Ctrl-C or SIGTERM)",
            out.display()
        ));
    }
    let _lock = lock_run_folder(&out)?;
    let (progress, out) = if let Some(dir) = &args.resume {
        let progress = read_checkpoint(dir)?;
        let path = dir.join(checkpoint::FILE_NAME);
        let c = &args.config;
        if c.config.is_some() || !c.set.is_empty() || c.paper || args.cycles.is_some() {
            let mut extra = Vec::new();
            if let Some(n) = args.cycles {
                extra.push(format!("protocol.cycles={n}"));
            }
            let asked = effective_config(c, &extra)?;
            if let Some(key) = checkpoint::first_difference(&asked, &progress.config) {
                return Err(format!(
                    "{}: the checkpoint was written for a different configuration (`{key}` \
                     differs); resume without --config/--set, or start a new run",
                    path.display()
                ));
            }
        }
        (progress, dir.clone())
    } else {
        let mut extra = Vec::new();
        if let Some(c) = args.cycles {
            extra.push(format!("protocol.cycles={c}"));
        }
        if let Some(f) = args.trajectory {
            extra.push(format!("output.trajectory_per_cycle={f}"));
        }
        let snapshot = args.init.as_deref().map(read_snapshot).transpose()?;
        if let Some(s) = &snapshot {
            extra.push(format!("system.disks={}", s.positions.len()));
        }
        let config = effective_config(&args.config, &extra)?;
        let progress = match (snapshot, &args.init) {
            (Some(s), Some(path)) => {
                if config.capillary.wet {
                    eprintln!(
                        "warning: {} starts a wet run without its bridges: a snapshot keeps \
                         positions, velocities and spins, not the tangential springs or the \
                         bridges across gaps, which are lost; to continue a run exactly use \
                         swirl run --resume DIR",
                        path.display()
                    );
                }
                snapshot_start(&config, s, path)?
            }
            _ => random_start(&config)?,
        };
        // Only now, with the configuration and the snapshot read (either may be a file of the
        // old run), is the folder's old run refused or removed.
        clear_or_refuse_run_folder(&out, args.replace)?;
        (progress, args.out.clone())
    };
    let summary = run_in_folder(
        progress,
        &out,
        args.quiet,
        args.checkpoint_every,
        &stop,
        &format!("swirl run --resume {}", out.display()),
        false,
    )?;

    let err = |e: Option<f64>| e.map_or("n/a".to_string(), |e| format!("{e:.3}"));
    println!(
        "{} steps ({} cycles) in {:.1} s: {:.1} ns per particle-step",
        summary.steps, summary.cycles, summary.wall_time_seconds, summary.ns_per_particle_step
    );
    println!(
        "f_hex = {:.3} ± {}, f_sq = {:.3} ± {} over the last {} cycles",
        summary.f_hex.mean,
        err(summary.f_hex.standard_error),
        summary.f_sq.mean,
        err(summary.f_sq.standard_error),
        summary.averaged_cycles
    );
    println!(
        "largest overlap {:.2e} σ (pairs), {:.2e} σ (wall); disks outside the container: {}",
        summary.extremes.max_pair_overlap,
        summary.extremes.max_wall_overlap,
        summary.extremes.max_disks_outside
    );
    println!("checksum {}", summary.checksum);
    print!("{}", describe_outputs(&out));
    if let Some(note) = stationarity_note(&out, &summary) {
        eprintln!("{note}");
    }
    Ok(())
}

/// A note when f_hex still changes across the averaging window (the first half of its
/// per-cycle means against the second, `statistics::Drift`), as it does after the default 10
/// cycles: the mean printed is then not the state point's long-time value.
fn stationarity_note(out: &Path, summary: &swirl::protocol::run::RunSummary) -> Option<String> {
    let text = fs::read_to_string(out.join("timeseries.csv")).ok()?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next()?.split(',').collect();
    let cycle = header.iter().position(|h| *h == "cycle")?;
    let f_hex = header.iter().position(|h| *h == "f_hex")?;
    let first = summary.cycles.saturating_sub(summary.averaged_cycles);
    let mut blocks: Vec<(f64, usize)> = vec![(0.0, 0); summary.averaged_cycles as usize];
    for line in lines {
        let row: Vec<&str> = line.split(',').collect();
        let (Some(c), Some(f)) = (
            row.get(cycle).and_then(|v| v.parse::<f64>().ok()),
            row.get(f_hex).and_then(|v| v.parse::<f64>().ok()),
        ) else {
            continue;
        };
        // A sample at t/P in (k − 1, k] belongs to cycle k.
        let k = (c - 1e-9).ceil() as u64;
        if k > first && k <= summary.cycles {
            let b = &mut blocks[(k - first - 1) as usize];
            b.0 += f;
            b.1 += 1;
        }
    }
    let means: Vec<f64> = blocks
        .iter()
        .filter(|b| b.1 > 0)
        .map(|b| b.0 / b.1 as f64)
        .collect();
    let drift = swirl::analysis::statistics::Drift::of_blocks(&means)?;
    drift.is_resolved().then(|| {
        format!(
            "note: f_hex is still {} across the averaging window ({:.3} over its first half, \
             {:.3} over its second, ± {:.3}): the run has not reached a steady state, so its \
             mean is not the state point's long-time value. The paper's protocol (--paper) runs \
             100 cycles and averages the last 80; `swirl plot {}` shows the time series.",
            if drift.second_half > drift.first_half {
                "rising"
            } else {
                "falling"
            },
            drift.first_half,
            drift.second_half,
            drift.error,
            out.display()
        )
    })
}

/// The command line as typed, with the program named `swirl`, for a lock file.
fn command_line() -> String {
    let mut words: Vec<String> = std::env::args().skip(1).collect();
    words.insert(0, "swirl".into());
    words.join(" ")
}

/// Lock the run folder `out` for this process (`io::folder_lock`), saying so when it takes
/// over from a killed holder.
fn lock_run_folder(out: &Path) -> Result<swirl::io::folder_lock::FolderLock, String> {
    let lock = swirl::io::folder_lock::FolderLock::acquire(out, &command_line())?;
    if let Some(previous) = lock.previous_holder() {
        eprintln!(
            "note: {} was last held by {previous}, which ended without releasing it (killed?); \
             taking it over",
            out.display()
        );
    }
    Ok(lock)
}

/// A run folder's own files: what `swirl run` and `swirl plot` write into it.
fn is_run_file(name: &str) -> bool {
    matches!(
        name,
        "config.toml"
            | "summary.json"
            | "timeseries.csv"
            | "checkpoint.swirl"
            | "frames.txt"
            | "trajectory.xyz"
            | "last-good-state.xyz"
            | "order-record.bin"
            | "columns.md"
            | "container.xyz"
    ) || (name.starts_with("snapshot-cycle-") && (name.ends_with(".xyz") || name.ends_with(".png")))
        || (name.starts_with("timeseries-") && name.ends_with(".svg"))
        || name.ends_with(".partial")
}

/// Refuse to start a new run in `out` when it holds one (its files would mix with the new
/// run's), unless `replace`, which removes those files first. Other files are left alone.
fn clear_or_refuse_run_folder(out: &Path, replace: bool) -> Result<(), String> {
    let io_err = |e: std::io::Error| format!("{}: {e}", out.display());
    let mut found: Vec<PathBuf> = fs::read_dir(out)
        .map_err(io_err)?
        .flatten()
        .filter(|e| is_run_file(&e.file_name().to_string_lossy()))
        .map(|e| e.path())
        .collect();
    found.sort();
    if found.is_empty() {
        return Ok(());
    }
    if !replace {
        let what = if out.join("checkpoint.swirl").exists() && !out.join("summary.json").exists() {
            format!(
                "an unfinished run (continue it with swirl run --resume {})",
                out.display()
            )
        } else {
            "another run".to_string()
        };
        return Err(format!(
            "{} holds {what}: {} of its files, e.g. {}; use another --out, or --replace to \
             remove them and start afresh",
            out.display(),
            found.len(),
            found[0].display()
        ));
    }
    for path in &found {
        fs::remove_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// What a run folder holds, one line a file, for the end of `swirl run`.
fn describe_outputs(dir: &Path) -> String {
    let what = |name: &str| -> Option<&'static str> {
        Some(match name {
            "summary.json" => "the run's results: f_hex, f_sq, extremes, checksum, configuration",
            "config.toml" => "the configuration, as `swirl run --config` reads it back",
            "columns.md" => "what every column and field of these files is, with its unit",
            "container.xyz" => {
                "the container wall as a ring of markers (container frame, for OVITO)"
            }
            "timeseries.csv" => {
                "f_hex, f_sq, energies, contacts, bridges at every sample (`swirl plot` draws it)"
            }
            "trajectory.xyz" => "every trajectory frame, one extended XYZ file (OVITO plays it)",
            "checkpoint.swirl" => "the state to continue from (`swirl run --resume`)",
            "last-good-state.xyz" => "the last healthy state before the run stopped",
            _ if name.ends_with(".xyz") => {
                "snapshot: extended XYZ for OVITO and ASE (`swirl analyze` reads it)"
            }
            _ if name.ends_with(".png") => "snapshot picture, coloured by class",
            _ if name.ends_with(".svg") => "figure",
            _ => return None,
        })
    };
    let mut names: Vec<String> = fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| what(n).is_some())
        .collect();
    names.sort();
    let mut text = format!("wrote {}:\n", dir.display());
    let width = names.iter().map(String::len).max().unwrap_or(0);
    for n in &names {
        text.push_str(&format!("  {n:width$}  {}\n", what(n).unwrap_or_default()));
    }
    text
}

fn analyze(args: AnalyzeArgs) -> Result<(), String> {
    let config = Config::default()
        .with_overrides(&args.set)
        .map_err(|e| e.to_string())?;
    let mut config = config;
    let bytes = fs::read(&args.file).map_err(|e| format!("{}: {e}", args.file.display()))?;
    if swirl::io::order_record::is_order_record(&bytes) {
        if let Some(name) = &args.reading {
            config.order = swirl::analysis::order::reading(name)?;
        }
        return analyze_record(&args, &bytes, &config.order);
    }
    if let Some(name) = &args.reading {
        if name == "time-averaged" {
            return Err(
                "the time-averaged reading needs a run's order record, not one \
                        snapshot: swirl sensitivity DIR --readings time-averaged"
                    .into(),
            );
        }
        config.order = swirl::analysis::order::reading(name)?;
    }
    let snapshot = std::str::from_utf8(&bytes)
        .map_err(|_| "not text: neither an XYZ snapshot nor an order record".to_string())
        .and_then(|text| xyz::read_frame(text).map_err(|e| e.to_string()))
        .map_err(|e| format!("{}: {e}", args.file.display()))?;
    let orders = OrderAnalysis::default().analyze(&snapshot.positions, &config.order);
    let f = swirl::analysis::order::fractions(&orders);
    let n = orders.len();
    let count =
        |c: swirl::analysis::order::OrderClass| orders.iter().filter(|o| o.class == c).count();
    use swirl::analysis::order::OrderClass::{Disordered, Hexagonal, Square};
    let rule = swirl::analysis::order::describe_rule(&config.order);
    let radial = match args.radial {
        None => None,
        Some(rings) => {
            let (centre, radius) = match args.about {
                RadialCentre::Cluster => swirl::analysis::radial::cluster_circle(
                    &snapshot.positions,
                    config.system.disk_diameter,
                ),
                RadialCentre::Container => snapshot.container.ok_or_else(|| {
                    format!(
                        "{}: --radial needs the container's centre and radius in the comment \
                         line (container_centre=\"x y\" container_radius=R, as swirl writes \
                         them), or --about cluster",
                        args.file.display()
                    )
                })?,
            };
            Some(swirl::analysis::radial::radial_profile(
                &snapshot.positions,
                snapshot.velocities.as_deref(),
                &orders,
                centre,
                radius,
                config.system.disk_diameter,
                rings as usize,
            ))
        }
    };
    // q6 is undefined for a disk without neighbours: null in JSON, empty in CSV.
    let q6 = |o: &swirl::analysis::order::DiskOrder| (o.neighbors > 0).then_some(o.q6);
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let clusters = |class| {
        swirl::analysis::clusters::cluster_sizes(
            &snapshot.positions,
            &orders,
            class,
            config.order.cutoff,
        )
    };
    if args.clusters {
        let (hex, sq) = (clusters(Hexagonal), clusters(Square));
        let text = if args.json {
            serde_json::to_string_pretty(&serde_json::json!({
                "disks": n, "rule": rule, "f_hex": f.hexagonal, "f_sq": f.square,
                "hexagonal_clusters": hex, "square_clusters": sq,
            }))
            .expect("sizes serialise")
        } else {
            let list = |v: &[usize]| v.iter().map(usize::to_string).collect::<Vec<_>>().join(" ");
            format!(
                "# {n} disks, {rule}\nclass,disks,clusters,largest,sizes\nhexagonal,{},{},{},{}\n\
                 square,{},{},{},{}",
                count(Hexagonal),
                hex.len(),
                hex.first().copied().unwrap_or(0),
                list(&hex),
                count(Square),
                sq.len(),
                sq.first().copied().unwrap_or(0),
                list(&sq)
            )
        };
        return writeln!(out, "{text}").map_err(|e| format!("stdout: {e}"));
    }
    let result = if args.json {
        let rows: Vec<serde_json::Value> = orders
            .iter()
            .enumerate()
            .map(|(i, o)| serde_json::json!({"id": i + 1, "q6": q6(o), "neighbors": o.neighbors, "class": o.class.name()}))
            .collect();
        let mut doc = serde_json::json!({
            "disks": n,
            "f_hex": f.hexagonal,
            "f_sq": f.square,
            "f_disordered": count(Disordered) as f64 / n as f64,
            "rule": rule,
            "per_disk": rows,
        });
        if let Some(rings) = &radial {
            doc["radial"] = rings
                .iter()
                .map(|r| {
                    serde_json::json!({
                        "r_inner": r.r_inner, "r_outer": r.r_outer, "disks": r.disks,
                        "area_fraction": r.area_fraction, "f_hex": r.f_hex, "f_sq": r.f_sq,
                        "mean_speed": r.mean_speed, "non_rigid_speed": r.non_rigid_speed,
                    })
                })
                .collect();
        }
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&doc).expect("rows serialise")
        )
    } else {
        let head = writeln!(
            out,
            "# {n} disks: f_hex = {:.4} ({} hexagonal), f_sq = {:.4} ({} square), {} disordered\n# {rule}",
            f.hexagonal,
            count(Hexagonal),
            f.square,
            count(Square),
            count(Disordered)
        );
        if let Some(rings) = &radial {
            head.and_then(|_| {
                writeln!(
                    out,
                    "r_inner,r_outer,disks,area_fraction,f_hex,f_sq,mean_speed,non_rigid_speed"
                )
            })
            .and_then(|_| {
                rings.iter().try_for_each(|r| {
                    writeln!(
                        out,
                        "{:.4},{:.4},{},{:.4},{:.4},{:.4},{},{}",
                        r.r_inner,
                        r.r_outer,
                        r.disks,
                        r.area_fraction,
                        r.f_hex,
                        r.f_sq,
                        r.mean_speed.map_or(String::new(), |v| format!("{v:.6}")),
                        r.non_rigid_speed
                            .map_or(String::new(), |v| format!("{v:.6}"))
                    )
                })
            })
        } else {
            head.and_then(|_| writeln!(out, "id,q6,neighbors,class"))
                .and_then(|_| {
                    orders.iter().enumerate().try_for_each(|(i, o)| {
                        writeln!(
                            out,
                            "{},{},{},{}",
                            i + 1,
                            q6(o).map_or(String::new(), |q| format!("{q:.8}")),
                            o.neighbors,
                            o.class.name()
                        )
                    })
                })
        }
    };
    result.map_err(|e| format!("writing the analysis: {e}"))
}

/// `swirl analyze order-record.bin`: every disk over the run's averaging window, how long
/// the rule classes it hexagonal and square and what its time average reads as.
fn analyze_record(
    args: &AnalyzeArgs,
    bytes: &[u8],
    rule: &swirl::config::Order,
) -> Result<(), String> {
    let name = args.file.display();
    if args.radial.is_some() || args.clusters {
        return Err(format!(
            "{name} is an order record: it holds each disk's q6 and neighbour count, not the \
             positions --radial and --clusters need (give them a snapshot, snapshot-cycle-*.xyz)"
        ));
    }
    let record = swirl::io::order_record::decode(bytes).map_err(|e| format!("{name}: {e}"))?;
    if let Some(why) = record.refuses(rule) {
        return Err(format!("{name}: {why}"));
    }
    let disks = record.persistence(rule);
    let n = disks.len().max(1) as f64;
    let mean = |share: fn(&swirl::analysis::record::DiskPersistence) -> f64| {
        disks.iter().map(share).sum::<f64>() / n
    };
    let (f_hex, f_sq) = (mean(|d| d.hexagonal), mean(|d| d.square));
    use swirl::analysis::order::OrderClass::{Hexagonal, Square};
    let averaged = |c| disks.iter().filter(|d| d.time_averaged == c).count() as f64 / n;
    let mut shares: Vec<f64> = disks.iter().map(|d| d.hexagonal).collect();
    shares.sort_by(f64::total_cmp);
    let quantile = |q: f64| {
        shares
            .get(((shares.len() as f64 - 1.0) * q).round() as usize)
            .copied()
            .unwrap_or(0.0)
    };
    let most = disks.iter().filter(|d| 2.0 * d.hexagonal > 1.0).count();
    let (first, last) = (
        record.steps.first().copied().unwrap_or(0),
        record.steps.last().copied().unwrap_or(0),
    );
    let rule_text = swirl::analysis::order::describe_rule(rule);
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let written = if args.json {
        let rows: Vec<serde_json::Value> = disks
            .iter()
            .enumerate()
            .map(|(i, d)| {
                serde_json::json!({
                    "id": i + 1, "samples_counted": d.average.counted,
                    "mean_q6": d.average.q6, "mean_neighbors": d.average.neighbors,
                    "hexagonal_share": d.hexagonal, "square_share": d.square,
                    "time_averaged_class": d.time_averaged.name(),
                })
            })
            .collect();
        let doc = serde_json::json!({
            "disks": record.disks, "samples": record.samples(), "first_step": first,
            "last_step": last, "cutoff": record.cutoff, "rule": rule_text,
            "f_hex": f_hex, "f_sq": f_sq,
            "time_averaged_f_hex": averaged(Hexagonal), "time_averaged_f_sq": averaged(Square),
            "hexagonal_at_most_samples": most,
            "hexagonal_share_quantiles": {"0.1": quantile(0.1), "0.5": quantile(0.5), "0.9": quantile(0.9)},
            "per_disk": rows,
        });
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&doc).expect("rows serialise")
        )
    } else {
        writeln!(
            out,
            "# order record: {} disks, {} samples (steps {first}–{last}), cutoff {} σ; {rule_text}\n\
             # over the samples: f_hex = {f_hex:.4}, f_sq = {f_sq:.4}; time-averaged: f_hex = {:.4}, f_sq = {:.4}\n\
             # a disk's hexagonal share of the samples: {:.2} / {:.2} / {:.2} at the 10th / 50th / 90th \
             percentile of the disks; {most} disks hexagonal at more than half of them\n\
             id,samples_counted,mean_q6,mean_neighbors,hexagonal_share,square_share,time_averaged_class",
            record.disks,
            record.samples(),
            record.cutoff,
            averaged(Hexagonal),
            averaged(Square),
            quantile(0.1),
            quantile(0.5),
            quantile(0.9),
        )
        .and_then(|_| {
            disks.iter().enumerate().try_for_each(|(i, d)| {
                let opt = |v: Option<f64>, digits: usize| {
                    v.map_or(String::new(), |v| format!("{v:.digits$}"))
                };
                writeln!(
                    out,
                    "{},{},{},{},{:.4},{:.4},{}",
                    i + 1,
                    d.average.counted,
                    opt(d.average.q6, 6),
                    opt(d.average.neighbors, 3),
                    d.hexagonal,
                    d.square,
                    d.time_averaged.name()
                )
            })
        })
    };
    written.map_err(|e| format!("writing the analysis: {e}"))
}

fn validate(args: ValidateArgs) -> Result<(), String> {
    use swirl::validation::report::{run_all, write_report};
    let results = run_all(|title| eprintln!("done: {title}"));
    let command = format!("swirl validate --out {}", args.out.display());
    let all_passed = write_report(&args.out, &results, &command)
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    let total: usize = results.iter().map(|(r, _)| r.checks.len()).sum();
    let failed: Vec<String> = results
        .iter()
        .flat_map(|(r, _)| {
            r.checks
                .iter()
                .filter(|c| !c.passed())
                .map(|c| c.to_string())
        })
        .collect();
    println!(
        "{} of {total} checks passed in {} cases; report: {}",
        total - failed.len(),
        results.len(),
        args.out.join("README.md").display()
    );
    if all_passed {
        Ok(())
    } else {
        Err(format!(
            "{} checks failed:\n{}",
            failed.len(),
            failed.join("\n")
        ))
    }
}

fn collide(args: CollideArgs) -> Result<(), String> {
    use swirl::config::NormalLaw;
    use swirl::validation::collide::{collide, CollideRequest};
    let mut config = Config::default()
        .with_overrides(&args.set)
        .map_err(|e| e.to_string())?;
    config.contact.normal_law = match args.law {
        LawArg::Hertz => NormalLaw::Hertz,
        LawArg::Linear => NormalLaw::Linear,
    };
    config.contact.clamp_normal = args.clamp;
    config.validate().map_err(|e| e.to_string())?;
    let request = CollideRequest {
        wall: args.wall,
        speed: args.speed,
        angle_deg: args.angle,
        spin: args.spin,
        phase: args.phase,
    };
    let collision = collide(&config, &request)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&collision.report).expect("JSON")
        );
    } else {
        print!("{}", collision.table);
    }
    Ok(())
}

fn bench(args: BenchArgs) -> Result<(), String> {
    use swirl::bench::scenario::Scenario;
    if let Some(points) = args.sweep {
        if points == 0 {
            return Err("--sweep needs at least one state point".into());
        }
        let threads = match args.threads {
            Some(0) => return Err("--threads must be at least 1".into()),
            Some(t) => t,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        let config = effective_config(&args.config, &[])?;
        let report = swirl::bench::sweep_bench(&config, points, args.steps, threads)?;
        print_report(args.json, &report, report.table());
        return Ok(());
    }
    let (system, world, stepper) = if let Some(name) = &args.scenario {
        let scenario = Scenario::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
            format!(
                "unknown scenario '{name}'; choose one of {}",
                names.join(", ")
            )
        })?;
        if args.config.config.is_some() || !args.config.set.is_empty() || args.config.paper {
            return Err(format!(
                "the scenario '{name}' fixes its own configuration (src/bench/scenario.rs); \
                 --config and --set apply to the default state point or to --init"
            ));
        }
        let (_, world, stepper) = match &args.state_cache {
            Some(dir) => scenario.build_cached(dir),
            None => scenario.build(),
        };
        (name.clone(), world, stepper)
    } else {
        let snapshot = args.init.as_deref().map(read_snapshot).transpose()?;
        let extra: Vec<String> = snapshot
            .iter()
            .map(|s| format!("system.disks={}", s.positions.len()))
            .collect();
        let config = effective_config(&args.config, &extra)?;
        let (positions, system) = match snapshot {
            Some(s) => {
                let path = args.init.as_ref().expect("snapshot implies --init");
                check_inside_container(&config, &s.positions)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                (s.positions, path.display().to_string())
            }
            None => (
                random_positions(&config).map_err(|e| format!("initial state: {e}"))?,
                "default".to_owned(),
            ),
        };
        let (world, stepper) = swirl::protocol::init::prepared_at_rest(&config, positions);
        (system, world, stepper)
    };
    if let Some(path) = &args.lammps_data {
        let half_width = swirl::io::lammps::box_half_width(&world);
        write_atomic(
            path,
            swirl::io::lammps::write_data(&world, half_width).as_bytes(),
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let report = swirl::bench::bench(&system, &world, &stepper, args.steps, !args.no_split);
    print_report(args.json, &report, report.table());
    Ok(())
}

/// A report as pretty JSON or as its table.
fn print_report(json: bool, report: &impl serde::Serialize, table: String) {
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(report).expect("reports serialise")
        );
    } else {
        print!("{table}");
    }
}

fn cross_check(args: CrossCheckArgs) -> Result<(), String> {
    use swirl::validation::lammps::{
        compare_state_points, cross_check, lammps_available, parse_state_points_csv,
        report_markdown, state_points_csv, StatePointProtocol,
    };
    if !lammps_available() {
        return Err("LAMMPS (lmp) is not installed: scripts/install-bench-tools.sh lammps".into());
    }
    let work = std::env::temp_dir().join(format!("swirl-cross-check-{}", std::process::id()));
    eprintln!("two-body impacts in both engines …");
    let checks = cross_check(&work.join("impacts"))?;
    let protocol = StatePointProtocol {
        cycles: 10,
        averaged_after: 5,
        samples_per_cycle: 20,
    };
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let saved = args.out.join("state-points.csv");
    let (points, seeds) = if args.impacts_only {
        // The state points of the last full run, when it left them.
        match std::fs::read_to_string(&saved) {
            Ok(text) => {
                let (p, s) = parse_state_points_csv(&text)?;
                eprintln!("state points from {} (not run again)", saved.display());
                (Some(p), s)
            }
            Err(_) => (None, args.seeds.clone()),
        }
    } else {
        eprintln!(
            "state points in both engines ({} seeds, two runs at a time) …",
            args.seeds.len()
        );
        let p = compare_state_points(&args.seeds, &protocol, &work.join("points"))?;
        swirl::io::atomic::write_atomic(&saved, state_points_csv(&p, &args.seeds).as_bytes())
            .map_err(|e| format!("{}: {e}", saved.display()))?;
        (Some(p), args.seeds.clone())
    };
    let text = report_markdown(
        &checks,
        points.as_deref().map(|p| (p, &protocol, seeds.as_slice())),
    );
    let path = args.out.join("README.md");
    swirl::io::atomic::write_atomic(&path, text.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let _ = std::fs::remove_dir_all(&work);
    println!("wrote {}", path.display());
    Ok(())
}
