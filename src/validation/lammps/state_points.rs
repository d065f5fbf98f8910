//! Swirled state points in both engines (`validation/lammps/state-point.in`), their
//! observables side by side, and the report.

use super::*;

/// The LAMMPS input of a swirled state point.
pub const STATE_POINT_INPUT: &str = include_str!("../../../validation/lammps/state-point.in");

/// The observables of the state-point comparison, from one sample or averaged over many.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Observables {
    pub f_hex: f64,
    pub f_sq: f64,
    /// `Σ m v²/2 / N`, lab frame.
    pub kinetic_per_disk: f64,
    /// Disks touching the wall.
    pub wall_contacts: f64,
    /// `sqrt(⟨|r − ⟨r⟩|²⟩)` of all disks.
    pub gyration_radius: f64,
}

impl Observables {
    pub const NAMES: [&'static str; 5] = [
        "f_hex",
        "f_sq",
        "kinetic energy per disk",
        "wall contacts",
        "radius of gyration",
    ];

    pub fn values(&self) -> [f64; 5] {
        [
            self.f_hex,
            self.f_sq,
            self.kinetic_per_disk,
            self.wall_contacts,
            self.gyration_radius,
        ]
    }

    fn mean(samples: &[Observables]) -> Observables {
        let n = samples.len() as f64;
        let sum = |f: fn(&Observables) -> f64| samples.iter().map(f).sum::<f64>() / n;
        Observables {
            f_hex: sum(|o| o.f_hex),
            f_sq: sum(|o| o.f_sq),
            kinetic_per_disk: sum(|o| o.kinetic_per_disk),
            wall_contacts: sum(|o| o.wall_contacts),
            gyration_radius: sum(|o| o.gyration_radius),
        }
    }
}

/// One sample's observables: unit-diameter, unit-mass disks at `positions` with
/// `velocities`, the container at `centre`.
fn observe(config: &Config, positions: &[Vec2], velocities: &[Vec2], centre: Vec2) -> Observables {
    let n = positions.len() as f64;
    let r = 0.5 * config.system.disk_diameter;
    let m = config.system.disk_mass;
    let f = fractions(&OrderAnalysis::default().analyze(positions, &config.order));
    let mean = positions.iter().fold(Vec2::zeros(), |a, p| a + p) / n;
    Observables {
        f_hex: f.hexagonal,
        f_sq: f.square,
        kinetic_per_disk: velocities
            .iter()
            .map(|v| 0.5 * m * v.norm_squared())
            .sum::<f64>()
            / n,
        wall_contacts: positions
            .iter()
            .filter(|p| (*p - centre).norm() + r > config.system.container_radius)
            .count() as f64,
        gyration_radius: (positions
            .iter()
            .map(|p| (p - mean).norm_squared())
            .sum::<f64>()
            / n)
            .sqrt(),
    }
}

/// The protocol of the state-point comparison: `cycles` drive cycles from the random start
/// of the configuration's seed, samples every `1/samples_per_cycle` of a cycle after
/// `averaged_after` cycles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatePointProtocol {
    pub cycles: u64,
    pub averaged_after: u64,
    pub samples_per_cycle: u64,
}

impl StatePointProtocol {
    /// (steps before the window, steps between samples, steps of the window).
    fn steps(&self, config: &Config) -> (u64, u64, u64) {
        let spc = config.steps_per_cycle();
        (
            self.averaged_after * spc,
            spc / self.samples_per_cycle,
            (self.cycles - self.averaged_after) * spc,
        )
    }
}

/// swirl's run of a state point under `protocol`, its observables averaged over the window.
pub fn swirl_state_point(
    config: &Config,
    protocol: &StatePointProtocol,
) -> Result<Observables, String> {
    let (mut world, mut stepper) = crate::protocol::init::prepared_at_rest(
        config,
        crate::protocol::init::random_positions(config)?,
    );
    let (warm, every, window) = protocol.steps(config);
    let mut samples = Vec::new();
    while world.step < warm + window {
        stepper.step(&mut world);
        if world.step > warm && world.step % every == 0 {
            let centre = world.container.centre(world.time());
            samples.push(observe(
                config,
                &world.disks.position,
                &world.disks.velocity,
                centre,
            ));
        }
    }
    Ok(Observables::mean(&samples))
}

/// LAMMPS's run of the same state point from the same start (`state-point.in`), observed
/// from its dump the same way.
pub fn lammps_state_point(
    config: &Config,
    protocol: &StatePointProtocol,
    work: &Path,
) -> Result<Observables, String> {
    let (world, _) = crate::protocol::init::prepared_at_rest(
        config,
        crate::protocol::init::random_positions(config)?,
    );
    std::fs::create_dir_all(work).map_err(|e| format!("{}: {e}", work.display()))?;
    let data = work.join("start.data");
    let input = work.join("state-point.in");
    let dump = work.join("samples.dump");
    let io =
        |p: &Path, text: &str| std::fs::write(p, text).map_err(|e| format!("{}: {e}", p.display()));
    io(
        &data,
        &crate::io::lammps::write_data(&world, crate::io::lammps::box_half_width(&world)),
    )?;
    io(&input, STATE_POINT_INPUT)?;
    let (warm, every, window) = protocol.steps(config);
    let mut args: Vec<String> = [
        "-in",
        &input.display().to_string(),
        "-log",
        "none",
        "-screen",
        "none",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let sigma = config.system.disk_diameter;
    let r = 0.5 * sigma;
    let big_r = config.system.container_radius;
    let (pair_radius, region_radius) = (0.25 * sigma, r * 2.0 * big_r / (2.0 * big_r - r));
    let (pk, rpk) = match config.contact.hertz_scale {
        HertzScale::Diameter => (
            (1.0 / (sigma * pair_radius)).sqrt(),
            (1.0 / (sigma * region_radius)).sqrt(),
        ),
        HertzScale::EffectiveRadius => (1.0, (r / region_radius).sqrt()),
    };
    for (k, v) in [
        ("data", data.display().to_string()),
        ("m", format!("{:.17e}", config.system.disk_mass)),
        ("pk", format!("{pk:.17e}")),
        ("rpk", format!("{rpk:.17e}")),
        ("dt", format!("{:.17e}", config.time_step())),
        ("A", format!("{:.17e}", config.drive.amplitude)),
        ("P", format!("{:.17e}", config.drive.period)),
        ("gb", format!("{:.17e}", config.bottom.damping)),
        (
            "gx",
            format!(
                "{:.17e}",
                config.external.acceleration[0] * config.system.disk_mass
            ),
        ),
        ("skin", format!("{}", config.numerics.skin)),
        ("warm", warm.to_string()),
        ("every", every.to_string()),
        ("window", window.to_string()),
        ("out", dump.display().to_string()),
    ] {
        args.extend(["-var".to_string(), k.to_string(), v]);
    }
    args.extend(contact_variables(config));
    run_lammps(&args).map_err(|e| format!("{}: {e}", work.display()))?;
    let text = std::fs::read_to_string(&dump).map_err(|e| format!("{}: {e}", dump.display()))?;
    let container = config.container();
    let dt = config.time_step();
    let mut samples = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line.trim() != "ITEM: TIMESTEP" {
            continue;
        }
        let step: u64 = lines
            .next()
            .and_then(|l| l.trim().parse().ok())
            .ok_or("dump: no timestep")?;
        let _ = lines.next();
        let n: usize = lines
            .next()
            .and_then(|l| l.trim().parse().ok())
            .ok_or("dump: no atom count")?;
        // ITEM: BOX BOUNDS, its three lines, ITEM: ATOMS id x y vx vy.
        for _ in 0..5 {
            let _ = lines.next();
        }
        let (mut p, mut v) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            let line = lines.next().ok_or("dump: short frame")?;
            let x: Vec<f64> = line
                .split_whitespace()
                .filter_map(|s| s.parse().ok())
                .collect();
            if x.len() != 5 {
                return Err(format!("dump: `{line}` is not `id x y vx vy`"));
            }
            p.push(Vec2::new(x[1], x[2]));
            v.push(Vec2::new(x[3], x[4]));
        }
        if step > warm {
            samples.push(observe(config, &p, &v, container.centre(step as f64 * dt)));
        }
    }
    if samples.is_empty() {
        return Err(format!("{}: no samples in the window", dump.display()));
    }
    Ok(Observables::mean(&samples))
}

/// Both engines' observables at one state point, per seed.
#[derive(Debug, Clone)]
pub struct StatePointComparison {
    pub label: String,
    pub swirl: Vec<Observables>,
    pub lammps: Vec<Observables>,
}

fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, var.sqrt())
}

/// One observable of a state point in both engines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservableRow {
    pub name: &'static str,
    /// Seed mean and seed standard deviation.
    pub swirl: (f64, f64),
    pub lammps: (f64, f64),
    /// LAMMPS's mean minus swirl's.
    pub difference: f64,
    /// `sqrt(sd_s²/n + sd_l²/n)`
    pub standard_error: f64,
    /// The difference lies within 3 standard errors (the criterion, fixed before the runs).
    pub agrees: bool,
}

impl StatePointComparison {
    /// Every observable of the point in both engines.
    pub fn rows(&self) -> Vec<ObservableRow> {
        (0..5)
            .map(|k| {
                let a: Vec<f64> = self.swirl.iter().map(|o| o.values()[k]).collect();
                let b: Vec<f64> = self.lammps.iter().map(|o| o.values()[k]).collect();
                let (sa, sb) = (mean_sd(&a), mean_sd(&b));
                let se = (sa.1 * sa.1 / a.len() as f64 + sb.1 * sb.1 / b.len() as f64).sqrt();
                let difference = sb.0 - sa.0;
                ObservableRow {
                    name: Observables::NAMES[k],
                    swirl: sa,
                    lammps: sb,
                    difference,
                    standard_error: se,
                    agrees: difference.abs() <= 3.0 * se,
                }
            })
            .collect()
    }
}

/// The state points of the comparison: dry, γ_b = 0.1, under the paper's other defaults.
pub const STATE_POINTS: [(f64, f64); 3] = [(7.0, 20.0), (4.0, 20.0), (6.0, 40.0)];

/// Run every state point of [`STATE_POINTS`] for `seeds` in both engines, two runs at a time
/// (LAMMPS's files under `work`).
pub fn compare_state_points(
    seeds: &[u64],
    protocol: &StatePointProtocol,
    work: &Path,
) -> Result<Vec<StatePointComparison>, String> {
    use rayon::prelude::*;
    let tasks: Vec<(usize, u64, bool)> = (0..STATE_POINTS.len())
        .flat_map(|p| {
            seeds
                .iter()
                .flat_map(move |&s| [(p, s, false), (p, s, true)])
        })
        .collect();
    let results: Vec<Result<Observables, String>> = tasks
        .par_iter()
        .map(|&(p, seed, lammps)| {
            let (a, period) = STATE_POINTS[p];
            let mut config = Config::default();
            config.drive.amplitude = a;
            config.drive.period = period;
            config.bottom.damping = 0.1;
            config.seed = seed;
            if lammps {
                lammps_state_point(
                    &config,
                    protocol,
                    &work.join(format!("A{a}-P{period}-seed{seed}")),
                )
            } else {
                swirl_state_point(&config, protocol)
            }
        })
        .collect();
    let mut out: Vec<StatePointComparison> = STATE_POINTS
        .iter()
        .map(|(a, p)| StatePointComparison {
            label: format!("A = {a}, P = {p}"),
            swirl: Vec::new(),
            lammps: Vec::new(),
        })
        .collect();
    for (&(p, _, lammps), r) in tasks.iter().zip(results) {
        let o = r?;
        if lammps {
            out[p].lammps.push(o);
        } else {
            out[p].swirl.push(o);
        }
    }
    Ok(out)
}

/// `reports/lammps/README.md`: the two-body table, the state-point table, what cannot be
/// compared, and the commands.
pub fn report_markdown(
    checks: &[CrossCheck],
    points: Option<(&[StatePointComparison], &StatePointProtocol, &[u64])>,
) -> String {
    let failed: Vec<String> = checks.iter().flat_map(failures).collect();
    let mut s = format!(
        "# swirl against LAMMPS: the same physics in an independent engine\n\n\
         Written by `swirl cross-check --out reports/lammps` ({}). LAMMPS runs\n\
         `validation/lammps/impact.in` and `validation/lammps/state-point.in` (the model of\n\
         `benches/lammps/swirl.in`): `pair_style gran/hertz/history`, `fix wall/gran` and\n\
         `wall/gran/region hertz/history`, `fix nve/sphere disc`, `fix enforce2d`, the bottom drag as\n\
         `fix viscous` plus `fix addforce`. The coefficients are mapped in the inputs' headers:\n\
         LAMMPS multiplies the Hertz law by `sqrt(δ R_eff)`, swirl by `sqrt(δ/d)`. Every\n\
         parameter (stiffnesses, dampings, frictions, disk size and mass, container radius, the\n\
         Hertz reading) is passed from swirl's configuration.\n\n\
         ## Two-body impacts\n\n\
         The same initial state in both (gap, velocities, spin, dt = t_c/50 of the paper), each\n\
         measured the same way from its step-by-step states (`src/validation/lammps/`). N_c is\n\
         the number of contact steps. {} of {} impacts within their bounds{}.\n\n",
        lammps_version(),
        checks.len() - checks.iter().filter(|c| !failures(c).is_empty()).count(),
        checks.len(),
        if failed.is_empty() {
            String::new()
        } else {
            format!(" (failed: {})", failed.join("; "))
        }
    );
    s += &markdown_table(checks);
    s += "\n**The bounds**, derived from what the two schemes do differently \
          (`src/validation/lammps/`):\n\n\
          - *t_c and e_n*: the same law and the same velocity-Verlet scheme in a different order of \
          operations, 1e-9 relative. At swirl's flat wall (a container of radius 10⁴ around the \
          origin) the disk's coordinates are near 10⁴, so its overlap rounds by 4 ε 10⁴/δ_max, \
          and a disk moving along the wall by x sees the circle fall away by x²/(2·10⁴); \
          LAMMPS's wall is the plane y = 0. For a pair, the line of centres turns while the disks \
          pass; the centrifugal term v_t²/r of the normal motion then inherits the schemes' \
          tangential difference (below), 2 v_t Δv_t t_c/(r v_n).\n\
          - *e_t and the rebound spin*: on a contact's first step swirl loads the tangential \
          spring with the slip since the touch, LAMMPS with a whole step's. The shear runs ahead \
          by at most |u_t| dt against a mean of about |u_t| t_c/2, so the tangential impulse, \
          1 − e_t and the spin differ by at most 2/N_c of their value. In sliding impacts (the wall \
          at 60° and 75°, the equal pair at 75°, σ and 2σ at 80°, the spinning disks) both are at \
          the Coulomb limit from the start and agree to 1e-4 or better.\n\
          - *the container wall*: LAMMPS's `wall/gran/region` on the container's cylinder \
          (R = 12.25), with the effective radius 0.5·2R/(2R − 0.5) that `benches/lammps/swirl.in` \
          and `state-point.in` use, agrees with swirl's wall head-on as the plane does: the \
          state-point comparison below runs on the right wall law.\n\n\
          The first run of this table showed the normal quantities of oblique impacts differing \
          by up to 1e-5 where the order of operations alone allows 1e-9; the two geometric \
          terms above are what explains them, and they were derived after that run, not fitted \
          to it (each bound is the mechanism's own size, at least 12 times the difference seen).\n\n";
    if let Some((points, protocol, seeds)) = points {
        let all: Vec<bool> = points
            .iter()
            .flat_map(|p| p.rows().into_iter().map(|r| r.agrees))
            .collect();
        s += &format!(
            "## Swirled dry state points\n\n\
             N = 250, dry, γ_b = 0.1, the paper's other defaults, from the random start of each \
             seed ({} seeds: {:?}) in both engines (swirl writes the start as a LAMMPS data file); \
             {} cycles, sampled {} times a cycle after cycle {}. The trajectories part within a \
             few collisions (the dynamics is chaotic), so the engines are compared by their \
             statistics: the criterion, fixed before the runs, is that the difference of the \
             seed means lies within 3 standard errors of the difference, \
             sqrt(sd_swirl²/n + sd_LAMMPS²/n), with the seed scatter as the error. {} of {} \
             comparisons pass.\n\n\
             | state point | observable | swirl (mean ± sd) | LAMMPS (mean ± sd) | difference | its s.e. | within 3 s.e. |\n\
             |---|---|---|---|---|---|---|\n",
            seeds.len(),
            seeds,
            protocol.cycles,
            protocol.samples_per_cycle,
            protocol.averaged_after,
            all.iter().filter(|x| **x).count(),
            all.len()
        );
        for p in points {
            for r in p.rows() {
                s += &format!(
                    "| {} | {} | {:.4} ± {:.4} | {:.4} ± {:.4} | {:+.4} | {:.4} | {} |\n",
                    p.label,
                    r.name,
                    r.swirl.0,
                    r.swirl.1,
                    r.lammps.0,
                    r.lammps.1,
                    r.difference,
                    r.standard_error,
                    if r.agrees { "yes" } else { "**no**" }
                );
            }
        }
        s += "\nWith three seeds an engine's standard error rests on two degrees of freedom, so the \
              3-s.e. test fails by chance in about 4 % of comparisons (Welch's t with about four \
              degrees of freedom): among 15 comparisons one failure is what chance gives, and more \
              seeds (`--seeds`) decide a single one. **History:** the first run of this table \
              passed 4 of 15, with LAMMPS's kinetic energy 8–15 % low, fewer wall contacts and a \
              smaller cluster at every point. The cause was swirl's LAMMPS data file, which gave \
              every disk the mass 2/3 (`read_data` multiplies the density by 4/3 π r³ in 2D too); \
              it is fixed, and `tests/acceptance/lammps.rs` checks the mass LAMMPS reads.\n\n";
    }
    s += "## What cannot be compared\n\n\
          - **Capillary bridges.** LAMMPS has no minimal capillary model (a constant attraction \
          C that forms at contact and ruptures at a gap r_crit with hysteresis); its granular \
          cohesion models (JKR, DMT) are other laws. The wet system is checked against theory \
          instead (validation case 07).\n\
          - **Trajectories of many disks.** Both engines are deterministic, but their arithmetic \
          differs in the order of operations, and the many-body dynamics amplifies 1e-16 to \
          order one within a few hundred collisions; only statistics can agree.\n\
          - **The first step of a contact's tangential spring**, where swirl integrates from the \
          touch and LAMMPS from the step's start (above): a deliberate difference.\n\n\
          ## Reproduce\n\n\
          ```sh\n\
          scripts/install-bench-tools.sh lammps          # the Debian package lammps\n\
          cargo test --release --test acceptance lammps:: # the two-body table, with its bounds\n\
          swirl cross-check --out reports/lammps          # both tables (about 20 core-minutes)\n\
          ```\n";
    s
}

/// The per-seed observables of `points` as CSV (`state-points.csv` beside the report), so
/// that the report can be written again without running the state points.
pub fn state_points_csv(points: &[StatePointComparison], seeds: &[u64]) -> String {
    let mut s = String::from(
        "point,engine,seed,f_hex,f_sq,kinetic_per_disk,wall_contacts,gyration_radius\n",
    );
    for p in points {
        for (engine, runs) in [("swirl", &p.swirl), ("lammps", &p.lammps)] {
            for (o, seed) in runs.iter().zip(seeds) {
                let v = o.values();
                s += &format!(
                    "{},{engine},{seed},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e}\n",
                    p.label, v[0], v[1], v[2], v[3], v[4]
                );
            }
        }
    }
    s
}

/// [`state_points_csv`] read back: the comparisons and their seeds.
pub fn parse_state_points_csv(text: &str) -> Result<(Vec<StatePointComparison>, Vec<u64>), String> {
    let mut points: Vec<StatePointComparison> = Vec::new();
    let mut seeds: Vec<u64> = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        // The point's label holds a comma itself: the other seven fields are split from the
        // right.
        let mut f: Vec<&str> = line.rsplitn(8, ',').collect();
        f.reverse();
        if f.len() != 8 {
            return Err(format!("state-points.csv:{}: expected 8 fields", k + 1));
        }
        let num = |i: usize| -> Result<f64, String> {
            f[i].parse()
                .map_err(|_| format!("state-points.csv:{}: `{}` is not a number", k + 1, f[i]))
        };
        let o = Observables {
            f_hex: num(3)?,
            f_sq: num(4)?,
            kinetic_per_disk: num(5)?,
            wall_contacts: num(6)?,
            gyration_radius: num(7)?,
        };
        let seed: u64 = f[2]
            .parse()
            .map_err(|_| format!("state-points.csv:{}: bad seed", k + 1))?;
        if !seeds.contains(&seed) {
            seeds.push(seed);
        }
        let at = match points.iter().position(|p| p.label == f[0]) {
            Some(i) => i,
            None => {
                points.push(StatePointComparison {
                    label: f[0].to_string(),
                    swirl: Vec::new(),
                    lammps: Vec::new(),
                });
                points.len() - 1
            }
        };
        match f[1] {
            "swirl" => points[at].swirl.push(o),
            "lammps" => points[at].lammps.push(o),
            other => return Err(format!("state-points.csv:{}: engine `{other}`", k + 1)),
        }
    }
    Ok((points, seeds))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_state_points_survive_their_csv() {
        let o = |x: f64| Observables {
            f_hex: x,
            f_sq: 2.0 * x,
            kinetic_per_disk: 1.0 / 3.0 + x,
            wall_contacts: 1.5,
            gyration_radius: 6.0 + x,
        };
        let points = vec![StatePointComparison {
            label: "A = 7, P = 20".into(),
            swirl: vec![o(0.1), o(0.2)],
            lammps: vec![o(0.3), o(0.4)],
        }];
        let (back, seeds) = parse_state_points_csv(&state_points_csv(&points, &[1, 2])).unwrap();
        assert_eq!(seeds, vec![1, 2]);
        assert_eq!(back.len(), 1);
        assert_eq!(back[0].label, points[0].label);
        assert_eq!(back[0].swirl, points[0].swirl);
        assert_eq!(back[0].lammps, points[0].lammps);
    }
}
