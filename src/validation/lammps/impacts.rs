//! The two-body impacts in both engines, pair and flat wall, and their comparison table.

use super::*;

/// The LAMMPS input of one impact, beside the other validation files.
pub const IMPACT_INPUT: &str = include_str!("../../../validation/lammps/impact.in");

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
