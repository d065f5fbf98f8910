//! The `swirl` command line.

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use swirl::config::Config;
use swirl::init::{check_inside_container, random_positions};
use swirl::io::{picture, xyz};
use swirl::order::{DiskOrder, OrderAnalysis};
use swirl::run::{run_state_point, Observer, Sample};
use swirl::state::{Disks, World};

#[derive(Parser)]
#[command(
    name = "swirl",
    version,
    about = "Deterministic DEM engine for swirled dry and wet granular disks",
    long_about = "Deterministic DEM engine for swirled dry and wet granular disks.\n\n\
        The embedded default is the paper's first snapshot figure: dry disks, N = 250, \
        A = 7, P = 120, γ_b = 0.1, run for 10 cycles (the paper's protocol, 100 cycles, \
        with --paper). Every parameter can be changed with a TOML file (--config) and \
        --set key=value."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one state point and write summary.json, timeseries.csv and snapshots to --out.
    Run(RunArgs),
    /// Print the effective configuration as TOML that `swirl run --config` reads back.
    Config(ConfigArgs),
    /// Print per-disk q6, neighbour count and class of an (extended) XYZ file.
    Analyze(AnalyzeArgs),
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
    #[arg(long)]
    cycles: Option<u64>,
    /// Start from the disks of an (extended) XYZ file instead of a random placement:
    /// positions, and velocities and spins where the file has them. N is taken from the file.
    #[arg(long, value_name = "SNAPSHOT.xyz")]
    init: Option<PathBuf>,
    /// Output directory (created if needed).
    #[arg(long, short, default_value = "out")]
    out: PathBuf,
    /// No progress bar (it is also hidden when stderr is not a terminal).
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct AnalyzeArgs {
    /// The snapshot to analyse.
    file: PathBuf,
    /// Print JSON instead of CSV.
    #[arg(long)]
    json: bool,
    /// Classification settings, e.g. `--set order.cutoff=1.3` (see `swirl config`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run(args),
        Command::Config(args) => effective_config(&args, &[]).map(|c| {
            print!("{}", describe_config(&c));
        }),
        Command::Analyze(args) => analyze(args),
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

fn describe_config(c: &Config) -> String {
    format!(
        "# swirl configuration (paper defaults unless changed)\n\
         # derived: t_c = {:.6e}, dt = {:.6e}, {} steps per cycle, filling fraction {:.4}\n{}",
        c.contact_time().unwrap_or(f64::NAN),
        c.time_step(),
        c.steps_per_cycle(),
        c.filling_fraction(),
        c.to_toml()
    )
}

fn read_snapshot(path: &Path) -> Result<xyz::SnapshotDisks, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    xyz::read_frame(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn run(args: RunArgs) -> Result<(), String> {
    let mut extra = Vec::new();
    if let Some(c) = args.cycles {
        extra.push(format!("protocol.cycles={c}"));
    }
    let snapshot = args.init.as_deref().map(read_snapshot).transpose()?;
    if let Some(s) = &snapshot {
        extra.push(format!("system.disks={}", s.positions.len()));
    }
    let config = effective_config(&args.config, &extra)?;
    let (disks, initial_state) = match snapshot {
        Some(s) => {
            let path = args.init.as_ref().expect("snapshot implies --init");
            check_inside_container(&config, &s.positions)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            let mut disks = Disks::at_rest(
                s.positions,
                config.system.disk_diameter,
                config.system.disk_mass,
            );
            if let Some(v) = s.velocities {
                disks.velocity = v;
            }
            if let Some(w) = s.spins {
                disks.spin = w;
            }
            (disks, format!("snapshot {}", path.display()))
        }
        None => {
            let positions = random_positions(&config).map_err(|e| format!("initial state: {e}"))?;
            let disks = Disks::at_rest(
                positions,
                config.system.disk_diameter,
                config.system.disk_mass,
            );
            (disks, format!("random (seed {})", config.seed))
        }
    };

    fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    fs::write(args.out.join("config.toml"), describe_config(&config))
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:30} cycle {msg} | elapsed {elapsed_precise} | ETA {eta_precise}",
            )
            .expect("valid template"),
        );
        bar
    };
    let mut sink = FileSink::new(&args.out, &config, bar.clone())?;
    let summary = run_state_point(&config, disks, &initial_state, &mut sink)
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    bar.finish_and_clear();
    sink.finish()
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
    fs::write(args.out.join("summary.json"), json + "\n")
        .map_err(|e| format!("{}: {e}", args.out.display()))?;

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
    println!("wrote {}", args.out.display());
    Ok(())
}

/// Writes the time series as it goes and a snapshot (XYZ and PNG) at each snapshot cycle.
struct FileSink {
    dir: PathBuf,
    series: BufWriter<fs::File>,
    image_size: u32,
    period: f64,
    steps_per_cycle: u64,
    bar: ProgressBar,
}

impl FileSink {
    fn new(dir: &Path, config: &Config, bar: ProgressBar) -> Result<FileSink, String> {
        let path = dir.join("timeseries.csv");
        let file = fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut series = BufWriter::new(file);
        writeln!(
            series,
            "step,time,cycle,f_hex,f_sq,kinetic_energy,rotational_energy,contacts,wall_contacts,bridges"
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(FileSink {
            dir: dir.to_owned(),
            series,
            image_size: config.output.image_size,
            period: config.drive.period,
            steps_per_cycle: config.steps_per_cycle(),
            bar,
        })
    }

    fn finish(mut self) -> std::io::Result<()> {
        self.series.flush()
    }
}

impl Observer for FileSink {
    fn sample(&mut self, s: &Sample) -> std::io::Result<()> {
        writeln!(
            self.series,
            "{},{:.10},{:.6},{:.6},{:.6},{:.10e},{:.10e},{},{},{}",
            s.step,
            s.time,
            s.cycle,
            s.f_hex,
            s.f_sq,
            s.kinetic_energy,
            s.rotational_energy,
            s.contacts,
            s.wall_contacts,
            s.bridges
        )?;
        self.series.flush()
    }

    fn snapshot(&mut self, cycle: u64, world: &World, orders: &[DiskOrder]) -> std::io::Result<()> {
        let stem = self.dir.join(format!("snapshot-cycle-{cycle:04}"));
        fs::write(stem.with_extension("xyz"), xyz::write_frame(world, orders))?;
        let png =
            picture::render_png(world, orders, self.image_size).map_err(std::io::Error::other)?;
        fs::write(stem.with_extension("png"), png)
    }

    fn progress(&mut self, step: u64, total: u64) {
        if self.bar.is_hidden() {
            return;
        }
        self.bar.set_length(total);
        self.bar.set_position(step);
        let cycle = step as f64 / self.steps_per_cycle as f64;
        let cycles = total / self.steps_per_cycle;
        self.bar.set_message(format!(
            "{cycle:.2}/{cycles}, t = {:.1} | {:.0} steps/s",
            cycle * self.period,
            self.bar.per_sec()
        ));
    }
}

fn analyze(args: AnalyzeArgs) -> Result<(), String> {
    let config = Config::default()
        .with_overrides(&args.set)
        .map_err(|e| e.to_string())?;
    let snapshot = read_snapshot(&args.file)?;
    let orders = OrderAnalysis::default().analyze(&snapshot.positions, &config.order);
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let result = if args.json {
        let rows: Vec<serde_json::Value> = orders
            .iter()
            .enumerate()
            .map(|(i, o)| serde_json::json!({"id": i + 1, "q6": o.q6, "neighbors": o.neighbors, "class": o.class.name()}))
            .collect();
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&rows).expect("rows serialise")
        )
    } else {
        writeln!(out, "id,q6,neighbors,class").and_then(|_| {
            orders.iter().enumerate().try_for_each(|(i, o)| {
                writeln!(
                    out,
                    "{},{:.8},{},{}",
                    i + 1,
                    o.q6,
                    o.neighbors,
                    o.class.name()
                )
            })
        })
    };
    result.map_err(|e| format!("writing the analysis: {e}"))
}
