//! The run folder: what `swirl run` and each point of `swirl sweep` write, and the loop
//! that fills it.
//!
//! | file | written |
//! |---|---|
//! | `config.toml` | at the start: the configuration, with t_c, dt and steps per cycle |
//! | `columns.md` | at the start: every column and field of these files with its unit ([`COLUMNS_MD`]) |
//! | `container.xyz` | at the start, with `output.frame = "container"`: the wall as a ring of markers |
//! | `timeseries.csv` | every 2 s, at each checkpoint and at the end ([`SERIES_HEADER`]) |
//! | `snapshot-cycle-NNNN.xyz` / `.png` | at the configured cycles and the last |
//! | `frames.txt` | sweeps: positions at every sample of the averaging window |
//! | `checkpoint.json` | with `--checkpoint-every`, and when stopped by a signal |
//! | `summary.json` | at the end ([`RunSummary`]) |
//! | `last-good-state.xyz` | when a health check stops the run |
//!
//! Every file is written atomically (`io::atomic`); a run starting in a folder removes the
//! `.partial` files a kill left there.

use crate::analysis::order::{DiskOrder, OrderAnalysis};
use crate::config::Config;
use crate::engine::state::{Container, Disks, World};
use crate::io::atomic::{naming, write_atomic};
use crate::io::{picture, xyz};
use crate::protocol::checkpoint;
use crate::protocol::init::{check_inside_container, random_positions};
use crate::protocol::run::{
    run as continue_run, Observer, RunControl, RunOutcome, RunProgress, RunSummary, Sample,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// `config.toml` of a run folder: the configuration with its derived numbers on top.
pub fn describe_config(c: &Config) -> String {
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

/// A run about to start from the configured random placement.
pub fn random_start(config: &Config) -> Result<RunProgress, String> {
    let positions = random_positions(config).map_err(|e| format!("initial state: {e}"))?;
    let disks = Disks::at_rest(
        positions,
        config.system.disk_diameter,
        config.system.disk_mass,
    );
    Ok(RunProgress::start(
        config,
        disks,
        &format!("random (seed {})", config.seed),
    ))
}

/// The checkpoint of the run folder `dir`, for `swirl run --resume`.
pub fn read_checkpoint(dir: &Path) -> Result<RunProgress, String> {
    let path = dir.join(checkpoint::FILE_NAME);
    let bytes = fs::read(&path).map_err(|e| {
        format!(
            "{}: {e}; --resume needs the output folder of a run started with \
             --checkpoint-every (or one stopped by Ctrl-C or SIGTERM)",
            path.display()
        )
    })?;
    checkpoint::decode(&bytes).map_err(|e| format!("{}: {e}", path.display()))
}

/// A run about to start from the disks of a snapshot read from `path`, with its
/// velocities and spins when it has them; disks outside the container are refused.
pub fn snapshot_start(
    config: &Config,
    snapshot: xyz::SnapshotDisks,
    path: &Path,
) -> Result<RunProgress, String> {
    check_inside_container(config, &snapshot.positions)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut disks = Disks::at_rest(
        snapshot.positions,
        config.system.disk_diameter,
        config.system.disk_mass,
    );
    if let Some(v) = snapshot.velocities {
        disks.velocity = v;
    }
    if let Some(w) = snapshot.spins {
        disks.spin = w;
    }
    Ok(RunProgress::start(
        config,
        disks,
        &format!("snapshot {}", path.display()),
    ))
}

/// Run or continue `progress` with its outputs in `out`: config.toml, the time series,
/// snapshots, checkpoints and summary.json, each written atomically. An interruption or a
/// failed health check is an error that says what happened and how to go on.
pub fn run_in_folder(
    progress: RunProgress,
    out: &Path,
    quiet: bool,
    checkpoint_every: Option<u64>,
    stop: &AtomicBool,
    resume_hint: &str,
    keep_frames: bool,
) -> Result<RunSummary, String> {
    let config = progress.config.clone();
    let io_err = |e: std::io::Error| format!("{}: {e}", out.display());

    fs::create_dir_all(out).map_err(io_err)?;
    // Temporary files of writes a kill interrupted: never read, removed here (one run writes
    // a run folder at a time).
    for entry in fs::read_dir(out).map_err(io_err)?.flatten() {
        if entry.file_name().to_string_lossy().ends_with(".partial") {
            let _ = fs::remove_file(entry.path());
        }
    }
    write_atomic(
        &out.join("config.toml"),
        describe_config(&config).as_bytes(),
    )
    .map_err(io_err)?;
    write_atomic(&out.join("columns.md"), COLUMNS_MD.as_bytes()).map_err(io_err)?;
    if config.output.frame == crate::config::Frame::Container {
        write_atomic(
            &out.join("container.xyz"),
            container_ring_xyz(config.system.container_radius).as_bytes(),
        )
        .map_err(io_err)?;
    }
    let bar = if quiet || !std::io::stderr().is_terminal() {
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
    let mut sink = FileSink::new(out, &config, bar.clone(), &progress.samples);
    if keep_frames {
        sink.keep_frames(progress.world.step == 0).map_err(io_err)?;
    }
    sink.keep_trajectory(config.output.trajectory_per_cycle, progress.world.step)
        .map_err(io_err)?;
    let control = RunControl {
        checkpoint_every,
        stop: Some(stop),
    };
    // A write that fails while the run goes on (a full disk) stops it; what is on disk stays
    // whole (atomic writes), and the message says how to go on.
    let stopped = |e: std::io::Error| {
        let checkpoint = out.join(checkpoint::FILE_NAME);
        let next = if checkpoint.exists() {
            format!(
                "its last checkpoint is {}; once the cause is mended (space freed), continue \
                 with: {resume_hint}",
                checkpoint.display()
            )
        } else {
            "it has no checkpoint to continue from (--checkpoint-every keeps one); once the \
             cause is mended, start it again"
                .to_string()
        };
        format!("the run stopped: could not write {e}; {next}")
    };
    let outcome = continue_run(progress, &mut sink, control).map_err(stopped)?;
    bar.finish_and_clear();
    sink.write_series().map_err(stopped)?;
    let summary = match outcome {
        RunOutcome::Finished(summary) => summary,
        RunOutcome::Interrupted(p) => {
            return Err(format!(
                "interrupted at step {} of {} (cycle {:.3}); the checkpoint is in {}; \
                 continue with: {resume_hint}",
                p.world.step,
                p.total_steps(),
                p.world.cycles(),
                out.join(checkpoint::FILE_NAME).display(),
            ))
        }
        RunOutcome::Unhealthy { problem, last_good } => {
            let orders = OrderAnalysis::default().analyze(&last_good.disks.position, &config.order);
            let path = out.join("last-good-state.xyz");
            write_atomic(
                &path,
                xyz::write_frame(&last_good, &orders, config.output.frame).as_bytes(),
            )
            .map_err(io_err)?;
            return Err(format!(
                "the run stopped at {problem}. The last good state (step {}, the last sample \
                 before) is in {}",
                last_good.step,
                path.display()
            ));
        }
    };
    let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
    let path = out.join("summary.json");
    write_atomic(&path, (json + "\n").as_bytes()).map_err(|e| stopped(naming(&path, e)))?;
    Ok(*summary)
}

/// Keeps the time series and writes it atomically (at most every two seconds while running,
/// at every checkpoint and at the end); writes each snapshot (XYZ and PNG) and each
/// checkpoint atomically.
pub struct FileSink {
    dir: PathBuf,
    rows: Vec<String>,
    last_write: std::time::Instant,
    image_size: u32,
    container: Container,
    time_step: f64,
    steps_per_cycle: u64,
    bar: ProgressBar,
    /// `frames.txt`, appended to at every sample of the averaging window (sweeps only).
    frames: Option<fs::File>,
    /// `trajectory.xyz` and the number of samples between its frames.
    trajectory: Option<(fs::File, u64)>,
    samples_per_cycle: u64,
    /// The state point in the paper's symbols, for the pictures' captions.
    label: String,
    /// The frame of the XYZ files' positions and velocities (`output.frame`).
    xyz_frame: crate::config::Frame,
}

/// The state point of `config` in the paper's symbols: `dry, N = 250, A = 7, P = 120, γ_b = 0.1, seed 1`.
pub fn state_point_label(config: &Config) -> String {
    format!(
        "{}, N = {}, A = {}, P = {}, γ_b = {}, seed {}",
        if config.capillary.wet { "wet" } else { "dry" },
        config.system.disks,
        config.drive.amplitude,
        config.drive.period,
        config.bottom.damping,
        config.seed
    )
}

/// The multi-frame extended XYZ file of `output.trajectory_per_cycle`.
pub const TRAJECTORY: &str = "trajectory.xyz";

/// The frames of a trajectory's text up to and including `step`, whole frames only (a kill
/// may have cut the last one, a resumed run goes on from an earlier step).
pub fn trajectory_up_to(text: &str, step: u64) -> String {
    let mut kept = String::with_capacity(text.len());
    let mut lines = text.lines();
    while let Some(count) = lines.next() {
        let Ok(n) = count.trim().parse::<usize>() else {
            break;
        };
        let Some(comment) = lines.next() else { break };
        let frame_step = comment
            .split_whitespace()
            .find_map(|kv| kv.strip_prefix("step="))
            .and_then(|v| v.parse::<u64>().ok());
        let body: Vec<&str> = lines.by_ref().take(n).collect();
        match frame_step {
            Some(s) if s <= step && body.len() == n => {
                kept.push_str(count);
                kept.push('\n');
                kept.push_str(comment);
                kept.push('\n');
                for line in body {
                    kept.push_str(line);
                    kept.push('\n');
                }
            }
            _ => break,
        }
    }
    kept
}

/// The columns of `timeseries.csv`. States are those of the sampled step; the four event
/// columns count the events since the previous sample.
/// `columns.md` of a run folder: what every column of `timeseries.csv`, every field of
/// `summary.json` and every snapshot column is, with its unit, beside the files themselves.
pub const COLUMNS_MD: &str = "# What the files of this run folder hold, with units

Units: σ = m = g = 1 (disk diameter, disk mass, gravity). Time t0 = sqrt(σ/g), velocity
sqrt(gσ), energy mgσ, spin 1/t0. P and t are in t0, A and R in σ. Positions and velocities
are in the lab frame (the container's centre moves on a circle of radius A about the origin)
unless the configuration says `output.frame = \"container\"`; every XYZ frame says which in
its `frame` key.

## timeseries.csv (one row per sample)
| column | unit | what |
|---|---|---|
| step | 1 | time steps since the start |
| time | t0 | t |
| cycle | 1 | t/P, drive cycles |
| f_hex, f_sq | 1 | fraction of disks classified hexagonal, square (the configuration's `[order]`) |
| kinetic_energy | mgσ | translational kinetic energy Σ m v²/2, lab frame (mostly the container's carried motion) |
| rotational_energy | mgσ | Σ I ω²/2 |
| contacts, wall_contacts | 1 | disk pairs, disk–wall pairs in contact at this step |
| bridges | 1 | capillary bridges at this step (wet disks) |
| sliding, wall_sliding | 1 | of those contacts, the ones at the Coulomb limit |
| contacts_made, contacts_broken, bridges_formed, bridges_ruptured | 1 | events since the previous sample |

## summary.json
| field | unit | what |
|---|---|---|
| config | | the whole configuration (as config.toml) |
| time_step, contact_time | t0 | dt and the Hertz contact time t_c (dt = t_c / steps_per_contact) |
| steps_per_cycle, steps, cycles, averaged_cycles, samples | 1 | counts; the averaging window is the last averaged_cycles cycles |
| f_hex, f_sq | 1 | mean over the window, standard_error over per-cycle block means, blocks |
| extremes.max_pair_overlap, extremes.max_wall_overlap | σ | the largest overlaps of the run |
| extremes.max_disks_outside, max_contacts, max_bridges | 1 | the most at one step |
| neighbor_rebuilds, lost_history | 1 | neighbour-list rebuilds; pair histories lost (must be 0) |
| wall_time_seconds | s | wall-clock time of this machine |
| ns_per_particle_step | ns | wall time per disk per step |
| steps_per_second | 1/s | |
| checksum | | SHA-256 of the final state: equal runs have equal checksums |

## snapshot-cycle-NNNN.xyz (extended XYZ: OVITO, ASE)
| column | unit | what |
|---|---|---|
| species | | X, a placeholder element |
| id | 1 | disk number from 1 |
| pos | σ | position (z = 0), in the frame its `frame` key names |
| velo | sqrt(gσ) | velocity, same frame |
| momenta | m sqrt(gσ) | m · velo |
| omega | 1/t0 | angular velocity (0, 0, spin) |
| radius, masses | σ, m | |
| q6 | 1 | the bond-order parameter |
| neighbors | 1 | neighbours within the cutoff |
| class | 1 | 0 disordered, 1 hexagonal, 2 square |

The comment line gives Time (t0), cycle (t/P), step, frame, container_centre (σ, lab frame),
container_velocity (sqrt(gσ), lab frame) and container_radius (σ). With
`output.frame = \"container\"` the run also writes container.xyz, a ring of markers on the
wall in that frame: load it in OVITO beside the snapshots to see the container.
";

/// `container.xyz`: a ring of marker particles on the container's wall, in the container's
/// frame (centre at the origin), for OVITO beside container-frame snapshots.
pub fn container_ring_xyz(radius: f64) -> String {
    // About one marker per σ of circumference, each a tenth of σ across.
    let n = (2.0 * std::f64::consts::PI * radius).ceil() as usize;
    let mut text = format!(
        "{n}\nProperties=species:S:1:pos:R:3:radius:R:1 frame=container \
         container_radius={radius} pbc=\"F F F\"\n"
    );
    for k in 0..n {
        let phi = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        text.push_str(&format!(
            "W {:.6} {:.6} 0 0.05\n",
            radius * phi.cos(),
            radius * phi.sin()
        ));
    }
    text
}

pub const SERIES_HEADER: &str = "step,time,cycle,f_hex,f_sq,kinetic_energy,rotational_energy,\
contacts,wall_contacts,bridges,sliding,wall_sliding,contacts_made,contacts_broken,\
bridges_formed,bridges_ruptured";

/// One row of `timeseries.csv`.
pub fn series_row(s: &Sample) -> String {
    format!(
        "{},{:.10},{:.6},{:.6},{:.6},{:.10e},{:.10e},{},{},{},{},{},{},{},{},{}",
        s.step,
        s.time,
        s.cycle,
        s.f_hex,
        s.f_sq,
        s.kinetic_energy,
        s.rotational_energy,
        s.contacts,
        s.wall_contacts,
        s.bridges,
        s.sliding,
        s.wall_sliding,
        s.events.contacts_made,
        s.events.contacts_broken,
        s.events.bridges_formed,
        s.events.bridges_ruptured
    )
}

impl FileSink {
    /// A sink writing into `dir`, holding the rows of `samples` already taken.
    pub fn new(dir: &Path, config: &Config, bar: ProgressBar, samples: &[Sample]) -> FileSink {
        FileSink {
            dir: dir.to_owned(),
            rows: samples.iter().map(series_row).collect(),
            last_write: std::time::Instant::now(),
            image_size: config.output.image_size,
            xyz_frame: config.output.frame,
            container: config.container(),
            time_step: config.time_step(),
            steps_per_cycle: config.steps_per_cycle(),
            bar,
            frames: None,
            trajectory: None,
            samples_per_cycle: config.protocol.samples_per_cycle,
            label: state_point_label(config),
        }
    }

    /// Append `per_cycle` frames per cycle to `trajectory.xyz`: a fresh run (`step` 0)
    /// starts it anew, a continued one keeps the whole frames up to `step`.
    pub fn keep_trajectory(&mut self, per_cycle: u64, step: u64) -> std::io::Result<()> {
        if per_cycle == 0 {
            return Ok(());
        }
        let path = self.dir.join(TRAJECTORY);
        let kept = if step == 0 {
            String::new()
        } else {
            trajectory_up_to(&fs::read_to_string(&path).unwrap_or_default(), step)
        };
        write_atomic(&path, kept.as_bytes()).map_err(|e| naming(&path, e))?;
        let file = fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| naming(&path, e))?;
        self.trajectory = Some((file, self.samples_per_cycle / per_cycle));
        Ok(())
    }

    /// Keep the averaging window's frames in `frames.txt`: a fresh start empties the file, a
    /// continued run appends to it (after ending a line a kill may have cut).
    pub fn keep_frames(&mut self, fresh: bool) -> std::io::Result<()> {
        use std::io::{Read, Seek, SeekFrom};
        let path = self.dir.join("frames.txt");
        let mut file = fs::OpenOptions::new()
            .create(true)
            .read(true)
            .append(true)
            .open(&path)?;
        if fresh {
            file.set_len(0)?;
        } else if file.metadata()?.len() > 0 {
            let mut last = [0u8; 1];
            file.seek(SeekFrom::End(-1))?;
            file.read_exact(&mut last)?;
            if last[0] != b'\n' {
                file.write_all(b"\n")?;
            }
        }
        self.frames = Some(file);
        Ok(())
    }

    /// Write `timeseries.csv` atomically.
    pub fn write_series(&mut self) -> std::io::Result<()> {
        let mut text = String::with_capacity(100 * (self.rows.len() + 1));
        text.push_str(SERIES_HEADER);
        text.push('\n');
        for row in &self.rows {
            text.push_str(row);
            text.push('\n');
        }
        self.last_write = std::time::Instant::now();
        let path = self.dir.join("timeseries.csv");
        write_atomic(&path, text.as_bytes()).map_err(|e| naming(&path, e))
    }
}

impl Observer for FileSink {
    fn sample(&mut self, s: &Sample) -> std::io::Result<()> {
        self.rows.push(series_row(s));
        if self.last_write.elapsed().as_secs_f64() > 2.0 {
            self.write_series()?;
        }
        Ok(())
    }

    fn sampled_state(
        &mut self,
        index: u64,
        world: &World,
        orders: &[DiskOrder],
    ) -> std::io::Result<()> {
        match &mut self.trajectory {
            Some((file, every)) if (index % self.samples_per_cycle + 1).is_multiple_of(*every) => {
                file.write_all(xyz::write_frame(world, orders, self.xyz_frame).as_bytes())
                    .map_err(|e| naming(&self.dir.join(TRAJECTORY), e))
            }
            _ => Ok(()),
        }
    }

    fn frame(&mut self, world: &World) -> std::io::Result<()> {
        match &mut self.frames {
            Some(file) => file
                .write_all(crate::io::frames::frame_text(world).as_bytes())
                .map_err(|e| naming(&self.dir.join("frames.txt"), e)),
            None => Ok(()),
        }
    }

    fn snapshot(&mut self, cycle: u64, world: &World, orders: &[DiskOrder]) -> std::io::Result<()> {
        let stem = self.dir.join(format!("snapshot-cycle-{cycle:04}"));
        let path = stem.with_extension("xyz");
        write_atomic(
            &path,
            xyz::write_frame(world, orders, self.xyz_frame).as_bytes(),
        )
        .map_err(|e| naming(&path, e))?;
        let f = crate::analysis::order::fractions(orders);
        let caption = picture::Caption {
            lines: vec![
                self.label.clone(),
                format!(
                    "t/P = {cycle}   f_hex = {:.3}   f_sq = {:.3}",
                    f.hexagonal, f.square
                ),
            ],
            legend: true,
        };
        let png = picture::render_png(world, orders, self.image_size, &caption)
            .map_err(std::io::Error::other)?;
        let path = stem.with_extension("png");
        write_atomic(&path, &png).map_err(|e| naming(&path, e))
    }

    fn checkpoint(&mut self, progress: &crate::protocol::run::RunProgress) -> std::io::Result<()> {
        // The series first: a checkpoint never points past the rows on disk.
        self.rows = progress.samples.iter().map(series_row).collect();
        self.write_series()?;
        let path = self.dir.join(crate::protocol::checkpoint::FILE_NAME);
        write_atomic(&path, &crate::protocol::checkpoint::encode(progress))
            .map_err(|e| naming(&path, e))
    }
    fn progress(&mut self, step: u64, total: u64) {
        if self.bar.is_hidden() {
            return;
        }
        self.bar.set_length(total);
        self.bar.set_position(step);
        let time = step as f64 * self.time_step;
        let cycles = total / self.steps_per_cycle;
        self.bar.set_message(format!(
            "{:.2}/{cycles}, t = {time:.1} | {:.0} steps/s",
            self.container.cycles(time),
            self.bar.per_sec()
        ));
    }
}
