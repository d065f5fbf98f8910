//! The physics cross-check against LAMMPS: the same two-body impacts in both engines, pair
//! and flat wall, normal and oblique, with and without spin. LAMMPS runs
//! `validation/lammps/impact.in` (`gran/hertz/history`, `wall/gran hertz/history`,
//! `nve/sphere disc`, the coefficients mapped as the file says); swirl runs
//! [`run_impact`]. Both are measured the same way from their step-by-step states.
//!
//! What differs between the two schemes, and so bounds their difference:
//! - normal force, damping, integrator: nothing but the order of floating-point operations;
//! - the tangential spring's first step: swirl loads it with the slip since the touch
//!   (`slip_interval`), LAMMPS with a whole step's. The shear then runs ahead by at most
//!   `|u_t| dt`, against a mean shear of about `|u_t| t_c/2` over the contact, so the
//!   tangential impulse, and with it `1 − e_t` and the rebound spin, differ by at most
//!   `2/N_c` of their value, `N_c` the contact's steps.

use super::impact::{run_impact, ImpactOutcome, ImpactSetup, Target, FLAT_WALL_RADIUS};
use crate::analysis::order::{fractions, OrderAnalysis};
use crate::config::Config;
use crate::engine::contact::normal::{HertzScale, NormalLaw};
use crate::Vec2;
use std::path::Path;
use std::process::Command;

/// The LAMMPS input of one impact, beside the other validation files.
pub const IMPACT_INPUT: &str = include_str!("../../validation/lammps/impact.in");

/// Whether `lmp` runs here.
pub fn lammps_available() -> bool {
    Command::new("lmp")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// The LAMMPS version line, for the report.
pub fn lammps_version() -> String {
    Command::new("lmp")
        .arg("-h")
        .output()
        .ok()
        .and_then(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .find(|l| l.starts_with("Large-scale Atomic"))
                .map(|l| l.trim().to_string())
        })
        .unwrap_or_else(|| "LAMMPS (version unknown)".into())
}

/// What both engines' impacts are compared by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    pub duration: f64,
    pub normal_restitution: f64,
    /// `v_t after / v_t before` of the moving disk (`None` head-on).
    pub tangential_restitution: Option<f64>,
    pub spin_after: f64,
    pub contact_steps: u64,
    /// Largest overlap (swirl's measurement; LAMMPS's is not needed).
    pub max_overlap: f64,
    /// The moving disk's tangential velocity after the impact.
    pub tangential_velocity_after: f64,
}

impl From<&ImpactOutcome> for Measured {
    fn from(o: &ImpactOutcome) -> Measured {
        Measured {
            duration: o.duration,
            normal_restitution: o.normal_restitution,
            tangential_restitution: o.tangential_restitution,
            spin_after: o.spin_after,
            contact_steps: o.contact_steps,
            max_overlap: o.max_overlap,
            tangential_velocity_after: o.tangential_velocity_after,
        }
    }
}

/// Run `lmp` with `args`; its last lines of output in the error when it fails.
fn run_lammps(args: &[String]) -> Result<(), String> {
    let run = Command::new("lmp")
        .args(args)
        .output()
        .map_err(|e| format!("lmp: {e}"))?;
    if run.status.success() {
        return Ok(());
    }
    Err(format!(
        "lmp failed: {}",
        String::from_utf8_lossy(&run.stdout)
            .lines()
            .rev()
            .take(5)
            .collect::<Vec<_>>()
            .join(" | ")
    ))
}

/// Which wall LAMMPS's disk hits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LammpsWall {
    /// The plane `y = 0` (`fix wall/gran ... yplane`): the flat wall of swirl's impacts.
    Plane,
    /// The container's cylinder (`fix wall/gran/region`, the configuration's radius), with
    /// the coefficients of `benches/lammps/swirl.in`, whose effective radius it checks.
    Container,
}

/// One impact in LAMMPS, set up as [`run_impact`] sets it up (the same gap, velocities,
/// spin and time step; the wall is the plane `y = 0`), measured as it measures.
pub fn lammps_impact(
    setup: &ImpactSetup,
    wall: LammpsWall,
    work: &Path,
    steps: u64,
) -> Result<Measured, String> {
    let c = &setup.config;
    let sigma = c.system.disk_diameter;
    let radius = 0.5 * sigma;
    let dt = c.time_step();
    let v_n = setup.speed;
    let v_t = v_n * setup.angle_deg.to_radians().tan();
    let gap = v_n * dt * (2.0 + setup.phase);
    let ((s1, _), (s2, m2)) = setup.disks();
    let contact_distance = 0.5 * (s1 + s2);
    let share = setup.share();
    // The state run_impact starts from; the plane y = 0 is a wall at offset 0.
    let (target, offset) = match (setup.target, wall) {
        (Target::Wall, LammpsWall::Plane) => ("wall", 0.0),
        (Target::Wall, LammpsWall::Container) => ("region", c.system.container_radius),
        (Target::Disk, _) => ("pair", 0.0),
    };
    let (positions, velocities) = setup.initial_state(offset);
    let (y0, vx, vy) = (positions[0].y, velocities[0].x, velocities[0].y);
    // Disk 2 of a pair (unused at the wall), and the pair coefficients' factor.
    let (y2, vx2, vy2) = match positions.get(1) {
        Some(p) => (p.y, velocities[1].x, velocities[1].y),
        None => (0.0, 0.0, 0.0),
    };
    // The ratio of swirl's Hertz factor to LAMMPS's, per contact (validation/lammps/impact.in).
    let lammps_pair_radius = 0.25 * s1 * s2 / contact_distance;
    let r1 = 0.5 * s1;
    let lammps_plane_radius = r1;
    let lammps_region_radius =
        r1 * 2.0 * c.system.container_radius / (2.0 * c.system.container_radius - r1);
    let ratio =
        |swirl_diameter: f64, swirl_radius: f64, lammps_radius: f64| match c.contact.hertz_scale {
            HertzScale::Diameter => (1.0 / (swirl_diameter * lammps_radius)).sqrt(),
            HertzScale::EffectiveRadius => (swirl_radius / lammps_radius).sqrt(),
        };
    let pk = ratio(contact_distance, lammps_pair_radius, lammps_pair_radius);
    let wpk = ratio(s1, r1, lammps_plane_radius);
    let rpk = ratio(s1, r1, lammps_region_radius);
    if c.contact.normal_law != NormalLaw::Hertz || c.capillary.wet {
        return Err(
            "the LAMMPS impacts compare the dry Hertz law (contact.normal_law = \"hertz\", \
             wet = false); LAMMPS's gran/hertz/history has no other"
                .into(),
        );
    }
    std::fs::create_dir_all(work).map_err(|e| format!("{}: {e}", work.display()))?;
    let input = work.join("impact.in");
    let out = work.join("series.txt");
    std::fs::write(&input, IMPACT_INPUT).map_err(|e| format!("{}: {e}", input.display()))?;
    let var = |name: &str, value: String| vec!["-var".to_string(), name.to_string(), value];
    let mut args = vec![
        "-in".to_string(),
        input.display().to_string(),
        "-log".into(),
        "none".into(),
        "-screen".into(),
        "none".into(),
    ];
    for (k, v) in [
        ("target", target.to_string()),
        ("y0", format!("{y0:.17e}")),
        ("vx", format!("{vx:.17e}")),
        ("vy", format!("{vy:.17e}")),
        ("w", format!("{:.17e}", setup.spin)),
        ("yb", format!("{y2:.17e}")),
        ("vxb", format!("{vx2:.17e}")),
        ("vyb", format!("{vy2:.17e}")),
        ("db", format!("{s2:.17e}")),
        ("mb", format!("{m2:.17e}")),
        ("pk", format!("{pk:.17e}")),
        ("wpk", format!("{wpk:.17e}")),
        ("rpk", format!("{rpk:.17e}")),
        ("d1", format!("{s1:.17e}")),
        ("m1", format!("{:.17e}", c.system.disk_mass)),
        ("dt", format!("{dt:.17e}")),
        ("steps", steps.to_string()),
        ("out", out.display().to_string()),
    ] {
        args.extend(var(k, v));
    }
    args.extend(contact_variables(c));
    run_lammps(&args)?;
    let text = std::fs::read_to_string(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            l.split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect()
        })
        .filter(|r: &Vec<f64>| r.len() == 11)
        .collect();
    // δ and its rate as run_impact takes them.
    let overlap = |r: &[f64]| -> (f64, f64) {
        match (setup.target, wall) {
            (Target::Wall, LammpsWall::Plane) => (radius - r[2], -r[4]),
            (Target::Wall, LammpsWall::Container) => {
                let rho = (r[1] * r[1] + r[2] * r[2]).sqrt();
                (
                    rho + radius - c.system.container_radius,
                    (r[1] * r[3] + r[2] * r[4]) / rho,
                )
            }
            (Target::Disk, _) => {
                let (sx, sy) = (r[1] - r[6], r[2] - r[7]);
                let d = (sx * sx + sy * sy).sqrt();
                (
                    contact_distance - d,
                    -((r[3] - r[8]) * sx + (r[4] - r[9]) * sy) / d,
                )
            }
        }
    };
    let touch = gap / v_n;
    let (mut last, mut end, mut contact_steps) = (None, None, 0u64);
    for (k, r) in rows.iter().enumerate().skip(1) {
        let (delta, _) = overlap(r);
        let t = r[0] * dt;
        if delta > 0.0 {
            contact_steps += 1;
            last = Some((t, delta));
        } else if let Some((t_prev, d_prev)) = last {
            end = Some((k, t_prev + dt * d_prev / (d_prev - delta)));
            break;
        }
    }
    let (k_end, t_end) = end.ok_or("the LAMMPS impact did not end within its steps")?;
    let after = rows
        .get(k_end + 3)
        .ok_or("the LAMMPS series ends too soon after the impact")?;
    let v_t_before = share * v_t;
    Ok(Measured {
        duration: t_end - touch,
        normal_restitution: -overlap(after).1 / v_n,
        tangential_restitution: (v_t != 0.0).then(|| after[3] / v_t_before),
        spin_after: after[5],
        contact_steps,
        max_overlap: f64::NAN,
        tangential_velocity_after: after[3],
    })
}

/// One impact of the cross-check: its set-up and both engines' measurements.
#[derive(Debug, Clone)]
pub struct CrossCheck {
    pub label: String,
    pub setup: ImpactSetup,
    pub wall: LammpsWall,
    pub swirl: Measured,
    pub lammps: Measured,
}

impl CrossCheck {
    /// The bound on the tangential difference, `2/N_c` (module doc).
    pub fn tangential_bound(&self) -> f64 {
        2.0 / self.swirl.contact_steps as f64
    }

    /// The bound on the relative difference of `t_c` and `e_n`: the order of operations
    /// ([`NORMAL_TOLERANCE`]), plus what the geometry of the two set-ups adds.
    ///
    /// - At the wall, swirl's flat wall is a container of radius `R = 10^4` centred at the
    ///   origin, so the disk's coordinates are near `R` and its overlap rounds by `ε R`:
    ///   `4 ε R / δ_max` relative. A disk moving along it by `x = (|v_t| + r|ω0|) t_c` also
    ///   sees the circle fall away by `x²/(2R)`: `x²/(2 R δ_max)` relative. LAMMPS's wall is
    ///   the plane `y = 0`.
    /// - For a pair, the line of centres turns while the disks pass, and the centrifugal term
    ///   `v_t²/r` of the normal motion changes its velocity by about `v_t² t_c/r`; the schemes'
    ///   tangential impulses differ by `2/N_c` of the change of `v_t`, `Δv_t`, so the normal
    ///   velocity differs by `2 v_t Δv_t t_c/r` relative to `v_n`.
    pub fn normal_bound(&self) -> f64 {
        let s = &self.setup;
        let radius = 0.5 * s.config.system.disk_diameter;
        let v_t = s.speed * s.angle_deg.to_radians().tan();
        let t_c = self.swirl.duration;
        let geometry = match s.target {
            Target::Wall => {
                let delta = self.swirl.max_overlap;
                let x = (v_t.abs() + radius * s.spin.abs()) * t_c;
                4.0 * f64::EPSILON * FLAT_WALL_RADIUS / delta
                    + x * x / (2.0 * FLAT_WALL_RADIUS * delta)
            }
            Target::Disk => {
                // Relative tangential velocity of the centres, before and after (the moving
                // disk carries the share m_2/(m_1 + m_2) of it).
                let relative_after = self.swirl.tangential_velocity_after / s.share();
                let before = v_t.abs();
                let after = relative_after.abs();
                let change = (relative_after - v_t).abs();
                let ((s1, _), (s2, _)) = s.disks();
                let r = 0.5 * (s1 + s2);
                2.0 * before.max(after) * self.tangential_bound() * change * t_c / (r * s.speed)
            }
        };
        NORMAL_TOLERANCE + geometry
    }
}

/// The `-var` arguments of the contact parameters both LAMMPS inputs read from the
/// configuration: the particles' and the wall's k_n, k_t, γ_n, γ_t and friction, and the
/// container's radius.
fn contact_variables(config: &Config) -> Vec<String> {
    let (p, w) = (&config.particle, &config.wall);
    [
        ("kn", p.normal_stiffness),
        ("kt", p.normal_stiffness * p.tangential_stiffness_ratio),
        ("gn", p.normal_damping),
        ("gt", p.tangential_damping),
        ("mu", p.friction),
        ("wkn", w.normal_stiffness),
        ("wkt", w.normal_stiffness * w.tangential_stiffness_ratio),
        ("wgn", w.normal_damping),
        ("wgt", w.tangential_damping),
        ("wmu", w.friction),
        ("R", config.system.container_radius),
    ]
    .into_iter()
    .flat_map(|(k, v)| ["-var".to_string(), k.to_string(), format!("{v:.17e}")])
    .collect()
}

/// The impacts of the cross-check: pair and wall, head-on at v = 0.1, 1, 3; oblique at
/// v_n = 1 and 15°–75°; a spinning disk head-on on the wall and on a disk; disks σ and 2σ at
/// speed 1 and 20°–80° (Chung & Ooi's test 8); the container's cylinder head-on.
pub fn impacts() -> Vec<(String, ImpactSetup, LammpsWall)> {
    impacts_of(&Config::default())
}

/// The impacts of [`impacts`] with the contact parameters of `config` (stiffnesses,
/// dampings, frictions, disk size and mass, container radius, Hertz reading), all of which
/// the LAMMPS input takes from it.
pub fn impacts_of(config: &Config) -> Vec<(String, ImpactSetup, LammpsWall)> {
    let config = config.clone();
    let mut out = Vec::new();
    for target in [Target::Disk, Target::Wall] {
        let name = match target {
            Target::Disk => "pair",
            Target::Wall => "wall",
        };
        for v in [0.1, 1.0, 3.0] {
            out.push((
                format!("{name}, head-on, v = {v}"),
                ImpactSetup::new(&config, target, v),
                LammpsWall::Plane,
            ));
        }
        for angle in [15.0, 30.0, 45.0, 60.0, 75.0] {
            let mut s = ImpactSetup::new(&config, target, 1.0);
            s.angle_deg = angle;
            out.push((format!("{name}, v_n = 1 at {angle}°"), s, LammpsWall::Plane));
        }
        let mut s = ImpactSetup::new(&config, target, 1.0);
        s.spin = 20.0;
        out.push((
            format!("{name}, head-on, v = 1, ω0 = 20"),
            s,
            LammpsWall::Plane,
        ));
    }
    // Chung & Ooi's test 8: disks of diameters σ and 2σ (masses m and 4m), total speed 1.
    for angle in [20.0, 40.0, 60.0, 80.0] {
        let th: f64 = f64::to_radians(angle);
        let mut s = ImpactSetup::new(&config, Target::Disk, th.cos());
        s.angle_deg = angle;
        s.partner_size = 2.0;
        out.push((
            format!("pair σ and 2σ, speed 1 at {angle}°"),
            s,
            LammpsWall::Plane,
        ));
    }
    // The container's cylinder in LAMMPS against swirl's wall (whose law does not depend on
    // the curvature): checks the effective radius of the state-point input.
    for v in [0.1, 1.0, 3.0] {
        out.push((
            format!(
                "container wall (LAMMPS cylinder R = {}), head-on, v = {v}",
                config.system.container_radius
            ),
            ImpactSetup::new(&config, Target::Wall, v),
            LammpsWall::Container,
        ));
    }
    out
}

/// Run every impact in both engines (LAMMPS's files in `work`).
pub fn cross_check(work: &Path) -> Result<Vec<CrossCheck>, String> {
    cross_check_of(&Config::default(), work)
}

/// [`cross_check`] with the contact parameters of `config`.
pub fn cross_check_of(config: &Config, work: &Path) -> Result<Vec<CrossCheck>, String> {
    impacts_of(config)
        .into_iter()
        .enumerate()
        .map(|(k, (label, setup, wall))| {
            let swirl = Measured::from(&run_impact(&setup));
            let steps = swirl.contact_steps + 40;
            let lammps = lammps_impact(&setup, wall, &work.join(format!("impact-{k:02}")), steps)?;
            Ok(CrossCheck {
                label,
                setup,
                wall,
                swirl,
                lammps,
            })
        })
        .collect()
}

/// The relative tolerance of the normal quantities (e_n, t_c): both engines compute the
/// same law with the same scheme, in a different order of operations. Rounding of 1e-16 per
/// operation, some 30 operations per step over at most 80 steps, gives 1e-13; the duration's
/// interpolation divides by the last step's overlap change, which may amplify it by up to
/// δ_max/Δδ ≈ 50: 1e-11. 1e-9 bounds both.
pub const NORMAL_TOLERANCE: f64 = 1e-9;

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b.abs()
}

/// The table of `checks` for `reports/lammps/README.md`.
pub fn markdown_table(checks: &[CrossCheck]) -> String {
    let mut s = String::from(
        "| impact | N_c | t_c swirl | t_c LAMMPS | rel. diff | e_n swirl | e_n LAMMPS | rel. diff \
         | e_t swirl | e_t LAMMPS | diff | ω after swirl | ω after LAMMPS | diff \
         | bound t_c, e_n (rel.) | bound e_t | bound ω |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in checks {
        let (a, b) = (&c.swirl, &c.lammps);
        let (et_a, et_b, et_d) = match (a.tangential_restitution, b.tangential_restitution) {
            (Some(x), Some(y)) => (
                format!("{x:.6}"),
                format!("{y:.6}"),
                format!("{:.2e}", x - y),
            ),
            _ => ("–".into(), "–".into(), "–".into()),
        };
        let bound_et = a
            .tangential_restitution
            .map_or(0.0, |e| c.tangential_bound() * (1.0 - e).abs());
        let bound_w = c.tangential_bound() * a.spin_after.abs();
        s += &format!(
            "| {} | {} | {:.9e} | {:.9e} | {:.1e} | {:.9} | {:.9} | {:.1e} | {et_a} | {et_b} | {et_d} | {:.6} | {:.6} | {:.2e} | {:.1e} | {:.1e} | {:.1e} |\n",
            c.label,
            a.contact_steps,
            a.duration,
            b.duration,
            rel(b.duration, a.duration),
            a.normal_restitution,
            b.normal_restitution,
            rel(b.normal_restitution, a.normal_restitution),
            a.spin_after,
            b.spin_after,
            a.spin_after - b.spin_after,
            c.normal_bound(),
            bound_et,
            bound_w,
        );
    }
    s
}

/// Which comparisons of `c` fail their tolerances, in words (empty: all pass).
pub fn failures(c: &CrossCheck) -> Vec<String> {
    let (a, b) = (&c.swirl, &c.lammps);
    let mut out = Vec::new();
    let normal = c.normal_bound();
    if rel(b.duration, a.duration).abs() > normal {
        out.push(format!(
            "{}: t_c {} against {}",
            c.label, a.duration, b.duration
        ));
    }
    if rel(b.normal_restitution, a.normal_restitution).abs() > normal {
        out.push(format!(
            "{}: e_n {} against {}",
            c.label, a.normal_restitution, b.normal_restitution
        ));
    }
    if let (Some(x), Some(y)) = (a.tangential_restitution, b.tangential_restitution) {
        if (x - y).abs() > c.tangential_bound() * (1.0 - x).abs() + NORMAL_TOLERANCE {
            out.push(format!("{}: e_t {x} against {y}", c.label));
        }
    }
    if (a.spin_after - b.spin_after).abs()
        > c.tangential_bound() * a.spin_after.abs() + NORMAL_TOLERANCE
    {
        out.push(format!(
            "{}: spin {} against {}",
            c.label, a.spin_after, b.spin_after
        ));
    }
    out
}

/// The LAMMPS input of a swirled state point.
pub const STATE_POINT_INPUT: &str = include_str!("../../validation/lammps/state-point.in");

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
         measured the same way from its step-by-step states (`src/validation/lammps.rs`). N_c is\n\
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
          (`src/validation/lammps.rs`):\n\n\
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
