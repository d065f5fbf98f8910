//! Cases 1–5: normal impacts of a pair and on the wall, oblique impacts on the wall.

use super::super::fit;
use super::super::impact::{run_impact, ImpactOutcome, ImpactSetup, Target};
use super::super::reference::{
    hertz_elastic, linear_impact, linear_max_overlap, normal_impact, rigid_sliding,
    synchronized_slip_ratio, viscoelastic_eta, viscoelastic_series, LinearEnding,
};
use super::super::{CaseReport, Figure, Series};
use crate::config::{Config, NormalLaw};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Contact phases for phase averages (docs/VALIDATION.md §1: 32 or more random phases).
pub const PHASES: usize = 64;

/// Impact speeds of the sweeps: 13 points, three per decade, from 1e-3 to 10.
pub fn sweep_speeds() -> Vec<f64> {
    (0..=12)
        .map(|k| 10f64.powf(-3.0 + k as f64 / 3.0))
        .collect()
}

fn phases() -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    (0..PHASES).map(|_| rng.gen::<f64>()).collect()
}

fn target_name(target: Target) -> &'static str {
    match target {
        Target::Disk => "pair",
        Target::Wall => "wall",
    }
}

fn linear_config(clamped: bool) -> Config {
    let mut c = Config::default();
    c.contact.normal_law = NormalLaw::Linear;
    c.contact.clamp_normal = clamped;
    c
}

/// Linear spring–dashpot, head-on, 64 contact phases, unclamped and clamped.
pub fn linear(report: &mut CaseReport, target: Target, figure_file: &str) {
    let name = target_name(target);
    let mut series = Vec::new();
    for (clamped, ending, label) in [
        (false, LinearEnding::Overlap, "unclamped"),
        (true, LinearEnding::Force, "clamped"),
    ] {
        let config = linear_config(clamped);
        let setup0 = ImpactSetup::new(&config, target, 1.0);
        let params = setup0.normal_contact();
        let (t_c, e) = linear_impact(
            params.stiffness,
            params.damping,
            params.effective_mass,
            ending,
        );
        let dt = config.time_step();
        let mut sum_e = 0.0;
        let mut worst_e: f64 = 0.0;
        let mut worst_steps: f64 = 0.0;
        let mut points = Vec::new();
        let mut sum_overlap = 0.0;
        for phase in phases() {
            let mut setup = setup0.clone();
            setup.phase = phase;
            let out = run_impact(&setup);
            sum_e += out.normal_restitution;
            sum_overlap += out.max_overlap;
            worst_e = worst_e.max((out.normal_restitution - e).abs());
            worst_steps = worst_steps.max((out.duration - t_c).abs() / dt);
            points.push((phase, out.normal_restitution));
        }
        let n = PHASES as f64;
        report.check(
            format!("e, {name}, {label}, mean of {PHASES} phases"),
            e,
            sum_e / n,
            "e_phase_average",
        );
        report.check(
            format!("e, {name}, {label}, worst single phase"),
            0.0,
            worst_e,
            "e_single",
        );
        report.check(
            format!("|t_c − t_c,ref|/dt, {name}, {label}, worst phase"),
            0.0,
            worst_steps,
            "duration_steps",
        );
        if !clamped {
            let d_max =
                linear_max_overlap(params.stiffness, params.damping, params.effective_mass, 1.0);
            report.check(
                format!("δ_max, {name}, mean of {PHASES} phases"),
                d_max,
                sum_overlap / n,
                "linear_max_overlap",
            );
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.push(Series {
            label: format!("engine, {label}"),
            points,
            line: false,
        });
        series.push(Series {
            label: format!(
                "e = exp(−γ t_c/2), ending at {}",
                if clamped {
                    "F = 0 (S&P 2007)"
                } else {
                    "δ = 0"
                }
            ),
            points: vec![(0.0, e), (1.0, e)],
            line: true,
        });
    }
    report.figures.push(Figure {
        file: figure_file.to_string(),
        title: format!("Linear spring–dashpot, {name}: e against the contact phase (dt = t_c/50)"),
        x_label: "contact phase within the first step".into(),
        y_label: "e".into(),
        log_x: false,
        log_y: false,
        series,
    });
}

fn hertz_config(damping: f64, clamped: bool, target: Target) -> Config {
    let mut c = Config::default();
    c.contact.clamp_normal = clamped;
    match target {
        Target::Disk => c.particle.normal_damping = damping,
        Target::Wall => c.wall.normal_damping = damping,
    }
    c
}

/// Undamped Hertz over the speed sweep: duration, largest overlap, e = 1, energy.
pub fn hertz_elastic_sweep(report: &mut CaseReport, target: Target, prefix: &str) {
    let name = target_name(target);
    let config = hertz_config(0.0, false, target);
    let mut measured_t = Vec::new();
    let mut analytic_t = Vec::new();
    let mut measured_d = Vec::new();
    let mut analytic_d = Vec::new();
    let mut e_err = Vec::new();
    for v in sweep_speeds() {
        let setup = ImpactSetup::new(&config, target, v);
        let p = setup.normal_contact();
        let (t_c, d_max) = hertz_elastic(p.stiffness, p.effective_mass, p.diameter, v);
        let out = run_impact(&setup);
        report.check(
            format!("t_c, {name}, v = {v:.3e}"),
            t_c,
            out.duration,
            "duration",
        );
        report.check(
            format!("δ_max, {name}, v = {v:.3e}"),
            d_max,
            out.max_overlap,
            "max_overlap",
        );
        report.check(
            format!("e, {name}, v = {v:.3e}"),
            1.0,
            out.normal_restitution,
            "restitution",
        );
        report.check(
            format!("E_after/E_before, {name}, v = {v:.3e}"),
            1.0,
            out.energy_after / out.energy_before,
            "energy",
        );
        measured_t.push((v, out.duration));
        analytic_t.push((v, t_c));
        measured_d.push((v, out.max_overlap));
        analytic_d.push((v, d_max));
        e_err.push((v, (out.normal_restitution - 1.0).abs().max(1e-16)));
    }
    // Hertz: t_c ∝ v^(−1/5). A fit that cannot be made reads NaN and fails the check.
    let (speeds, durations): (Vec<f64>, Vec<f64>) = measured_t.iter().copied().unzip();
    let exponent = fit::power_law(&speeds, &durations).map_or(f64::NAN, |f| f.exponent);
    report.check(
        format!("exponent of t_c(v), {name}, least squares over the sweep"),
        -0.2,
        exponent,
        "duration_exponent",
    );
    report.figures.push(Figure {
        file: format!("{prefix}-duration.svg"),
        title: format!("Undamped Hertz, {name}: contact duration and largest overlap"),
        x_label: "impact speed v".into(),
        y_label: "t_c,  δ_max".into(),
        log_x: true,
        log_y: true,
        series: vec![
            Series {
                label: "t_c, Hertz closed form".into(),
                points: analytic_t,
                line: true,
            },
            Series {
                label: "t_c, engine".into(),
                points: measured_t,
                line: false,
            },
            Series {
                label: "δ_max, Hertz closed form".into(),
                points: analytic_d,
                line: true,
            },
            Series {
                label: "δ_max, engine".into(),
                points: measured_d,
                line: false,
            },
        ],
    });
    report.figures.push(Figure {
        file: format!("{prefix}-restitution-error.svg"),
        title: format!("Undamped Hertz, {name}: |e − 1| of the engine (tolerance 2e-4)"),
        x_label: "impact speed v".into(),
        y_label: "|e − 1|".into(),
        log_x: true,
        log_y: true,
        series: vec![
            Series {
                label: "engine".into(),
                points: e_err,
                line: false,
            },
            Series {
                label: "tolerance".into(),
                points: vec![(1e-3, 2e-4), (10.0, 2e-4)],
                line: true,
            },
        ],
    });
}

/// The paper's damped Hertz law over the speed sweep, against the ODE and the series.
pub fn hertz_damped_sweep(report: &mut CaseReport, target: Target, prefix: &str) {
    let name = target_name(target);
    let mut engine = Vec::new();
    let mut ode = Vec::new();
    let mut series_long = Vec::new();
    let mut series_two = Vec::new();
    let mut errors = Vec::new();
    for clamped in [false, true] {
        let label = if clamped { "clamped" } else { "unclamped" };
        let config = hertz_config(60.0, clamped, target);
        for v in sweep_speeds() {
            let setup = ImpactSetup::new(&config, target, v);
            let p = setup.normal_contact();
            let reference = normal_impact(&p, v);
            let out = run_impact(&setup);
            report.check(
                format!("e, {name}, {label}, v = {v:.3e}"),
                reference.restitution,
                out.normal_restitution,
                "restitution",
            );
            let eta = viscoelastic_eta(p.stiffness, p.damping, p.effective_mass, p.diameter, v);
            let series = viscoelastic_series(eta, clamped, false);
            report.check(
                format!("series (h_k up to k = 8) against the ODE, {name}, {label}, η = {eta:.4}"),
                reference.restitution,
                series,
                "series",
            );
            if !clamped {
                engine.push((v, out.normal_restitution));
                ode.push((v, reference.restitution));
                series_long.push((v, series));
                series_two.push((v, viscoelastic_series(eta, false, true)));
                errors.push((
                    v,
                    (out.normal_restitution - reference.restitution)
                        .abs()
                        .max(1e-16),
                ));
            }
        }
    }
    // A damping strong enough for the clamp to matter (docs/VALIDATION.md §3, η = 0.3 at v = 1).
    let gamma = 1810.0 * if target == Target::Wall { 0.5 } else { 1.0 };
    for clamped in [false, true] {
        let config = hertz_config(gamma, clamped, target);
        let setup = ImpactSetup::new(&config, target, 1.0);
        let reference = normal_impact(&setup.normal_contact(), 1.0);
        let out = run_impact(&setup);
        report.check(
            format!(
                "e, {name}, γ_n = {gamma}, {}, v = 1",
                if clamped { "clamped" } else { "unclamped" }
            ),
            reference.restitution,
            out.normal_restitution,
            "restitution_strong_damping",
        );
    }
    report.figures.push(Figure {
        file: format!("{prefix}-restitution.svg"),
        title: format!("Damped Hertz (paper's law), {name}: e(v)"),
        x_label: "impact speed v".into(),
        y_label: "e".into(),
        log_x: true,
        log_y: false,
        series: vec![
            Series {
                label: "accurate ODE (DOP853, rtol 1e-13)".into(),
                points: ode,
                line: true,
            },
            Series {
                label: "series, h_k to k = 8".into(),
                points: series_long,
                line: true,
            },
            Series {
                label: "Ramírez et al. 1999, two terms".into(),
                points: series_two,
                line: true,
            },
            Series {
                label: "engine, dt = t_c/50".into(),
                points: engine,
                line: false,
            },
        ],
    });
    report.figures.push(Figure {
        file: format!("{prefix}-restitution-error.svg"),
        title: format!("Damped Hertz, {name}: |e_engine − e_ODE| (tolerance 2e-4)"),
        x_label: "impact speed v".into(),
        y_label: "|error of e|".into(),
        log_x: true,
        log_y: true,
        series: vec![
            Series {
                label: "engine".into(),
                points: errors,
                line: false,
            },
            Series {
                label: "tolerance".into(),
                points: vec![(1e-3, 2e-4), (10.0, 2e-4)],
                line: true,
            },
        ],
    });
}

/// Incidence angles of the oblique sweeps, in degrees.
pub fn oblique_angles() -> Vec<f64> {
    let mut a: Vec<f64> = (1..=17).map(|k| 5.0 * k as f64).collect();
    a.extend([56.0, 57.0, 58.0, 72.0]);
    a.sort_by(f64::total_cmp);
    a
}

/// An oblique impact on the wall at total speed 1 and incidence `angle` (degrees).
fn oblique(config: &Config, angle: f64, spin: f64) -> ImpactOutcome {
    let v_n = angle.to_radians().cos();
    let mut setup = ImpactSetup::new(config, Target::Wall, v_n);
    setup.angle_deg = angle;
    setup.spin = spin;
    run_impact(&setup)
}

/// Normal restitution of the wall contact at normal speed `v_n`, from the ODE.
fn wall_restitution(config: &Config, v_n: f64) -> f64 {
    let setup = ImpactSetup::new(config, Target::Wall, v_n);
    normal_impact(&setup.normal_contact(), v_n).restitution
}

/// The synchronized wall contact of docs/VALIDATION.md §4.2: `k_t = k_n/3`, `γ_t = γ_n/3`,
/// clamped normal force, μ = 0.5.
pub fn synchronized_config() -> Config {
    let mut c = Config::default();
    c.contact.clamp_normal = true;
    c.wall.tangential_stiffness_ratio = 1.0 / 3.0;
    c.wall.tangential_damping = c.wall.normal_damping / 3.0;
    c.wall.friction = 0.5;
    c
}

/// Oblique impacts: synchronized springs against exact theory, the engine's own wall
/// parameters against the fine-step table and rigid-body sliding, spin-only impacts, energy.
pub fn oblique_sweeps(report: &mut CaseReport) {
    let radius = 0.5;
    // (a) Synchronized springs: exact theory at every angle.
    let sync = synchronized_config();
    let mu = sync.wall.friction;
    let mut theory_et = Vec::new();
    let mut engine_et = Vec::new();
    let mut theory_w = Vec::new();
    let mut engine_w = Vec::new();
    for angle in oblique_angles() {
        let th = angle.to_radians();
        let e_n = wall_restitution(&sync, th.cos());
        let ratio = synchronized_slip_ratio(th, e_n, mu);
        // The impulse changes v_t by J/m and u by 3J/m: e_t = 1 − (1 − u'/u0)/3.
        let e_t = 1.0 - (1.0 - ratio) / 3.0;
        // With no initial spin, ω' r/2 = v_t' − v_t.
        let spin = 2.0 * (e_t - 1.0) * th.sin() / radius;
        let out = oblique(&sync, angle, 0.0);
        report.check(
            format!("e_t, synchronized, θ = {angle}°"),
            e_t,
            out.tangential_restitution.unwrap_or(f64::NAN),
            "sync_e_t",
        );
        report.check(
            format!("ω', synchronized, θ = {angle}°"),
            spin,
            out.spin_after,
            "sync_spin",
        );
        report.check(
            format!("kinetic energy after ≤ before, synchronized, θ = {angle}°"),
            out.energy_before,
            out.energy_after,
            "energy",
        );
        theory_et.push((angle, e_t));
        engine_et.push((angle, out.tangential_restitution.unwrap_or(f64::NAN)));
        theory_w.push((angle, spin));
        engine_w.push((angle, out.spin_after));
    }
    // The transition: the angle where sliding has changed u'/u0 by r = 1e-3 from the stick
    // value −e_n; theory: tan θ = 3μ / (1 − r/(1 + e_n)).
    let r = 1e-3;
    let residual = |angle: f64| -> f64 {
        let out = oblique(&sync, angle, 0.0);
        let e_n = wall_restitution(&sync, angle.to_radians().cos());
        out.slip_after / out.slip_before + e_n
    };
    let (mut lo, mut hi) = (50.0, 62.0);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > r {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let measured_angle = 0.5 * (lo + hi);
    let e_n = wall_restitution(&sync, measured_angle.to_radians().cos());
    let theory_angle = (3.0 * mu / (1.0 - r / (1.0 + e_n))).atan().to_degrees();
    report.check(
        "onset of sliding (u'/u0 + e_n = 1e-3), synchronized, degrees",
        theory_angle,
        measured_angle,
        "transition_angle",
    );
    report.notes.push(format!(
        "Synchronized springs: stick–slip transition at tan θ_c = 3μ, θ_c = {:.4}°; the engine's curve leaves the stick value by 1e-3 at {measured_angle:.4}° (theory {theory_angle:.4}°).",
        (3.0 * mu).atan().to_degrees()
    ));

    // (b) The engine's own wall parameters against docs/VALIDATION.md §4.3 (fine-step DEM).
    let engine_config = Config::default();
    let table: [(f64, f64, f64); 15] = [
        (5.0, 0.3696, -0.2198),
        (10.0, 0.3696, -0.4378),
        (20.0, 0.3699, -0.8620),
        (30.0, 0.3704, -1.2593),
        (40.0, 0.3715, -1.6158),
        (45.0, 0.3729, -1.7737),
        (50.0, 0.3767, -1.9099),
        (55.0, 0.3859, -2.0123),
        (60.0, 0.4274, -1.9835),
        (65.0, 0.5371, -1.6782),
        (70.0, 0.6386, -1.3586),
        (72.0, 0.6773, -1.2276),
        (75.0, 0.7338, -1.0285),
        (80.0, 0.8247, -0.6904),
        (85.0, 0.9130, -0.3468),
    ];
    let mu = engine_config.wall.friction;
    let mut table_et = Vec::new();
    let mut engine2_et = Vec::new();
    let mut sliding_et = Vec::new();
    for (angle, e_t_ref, spin_ref) in table {
        let out = oblique(&engine_config, angle, 0.0);
        let e_t = out.tangential_restitution.unwrap_or(f64::NAN);
        // Between tan θ = μγ_n/γ_t (45°) and the transition the contact slides in its first
        // steps, and the engine converges there at first order (see the case file).
        let onset = angle > 45.0 && angle < 58.0;
        let (tol_e, tol_w) = if onset {
            ("table_e_t_early_sliding", "table_spin_early_sliding")
        } else {
            ("table_e_t", "table_spin")
        };
        report.check(
            format!("e_t, paper's wall, θ = {angle}°"),
            e_t_ref,
            e_t,
            tol_e,
        );
        report.check(
            format!("ω', paper's wall, θ = {angle}°"),
            spin_ref,
            out.spin_after,
            tol_w,
        );
        report.check(
            format!("kinetic energy after ≤ before, paper's wall, θ = {angle}°"),
            out.energy_before,
            out.energy_after,
            "energy",
        );
        let th = angle.to_radians();
        let e_n = wall_restitution(&engine_config, th.cos());
        let (v_t_rigid, spin_rigid, _) = rigid_sliding(th.cos(), th.sin(), 0.0, radius, e_n, mu);
        if angle >= 65.0 {
            report.check(
                format!("e_t against rigid-body sliding, paper's wall, θ = {angle}°"),
                v_t_rigid / th.sin(),
                e_t,
                "sliding_e_t",
            );
            report.check(
                format!("ω' against rigid-body sliding, paper's wall, θ = {angle}°"),
                spin_rigid,
                out.spin_after,
                "sliding_spin",
            );
        }
        table_et.push((angle, e_t_ref));
        engine2_et.push((angle, e_t));
        if angle >= 55.0 {
            sliding_et.push((angle, v_t_rigid / th.sin()));
        }
    }
    // (c) Spin only (Chung & Ooi test 6 in 2D): v_t = 0, v_n = 1, β = −u'/u0 = x − 1.
    let e_n = wall_restitution(&engine_config, 1.0);
    for x in [0.25, 0.5, 1.0, 1.5] {
        let u0 = 3.0 * mu * (1.0 + e_n) / x;
        let mut setup = ImpactSetup::new(&engine_config, Target::Wall, 1.0);
        setup.spin = u0 / radius;
        let out = run_impact(&setup);
        report.check(
            format!("β = −u'/u0, spin only, x = {x}"),
            x - 1.0,
            -out.slip_after / out.slip_before,
            "spin_only_beta",
        );
        report.check(
            format!("kinetic energy after ≤ before, spin only, x = {x}"),
            out.energy_before,
            out.energy_after,
            "energy",
        );
    }
    report.figures.push(Figure {
        file: "oblique-synchronized.svg".into(),
        title: "Oblique wall impacts, synchronized springs (k_t = k_n/3): e_t and ω' against θ"
            .into(),
        x_label: "incidence angle θ from the normal (degrees)".into(),
        y_label: "e_t = v_t'/v_t,  ω'".into(),
        log_x: false,
        log_y: false,
        series: vec![
            Series {
                label: "e_t, exact theory (§4.2)".into(),
                points: theory_et,
                line: true,
            },
            Series {
                label: "e_t, engine".into(),
                points: engine_et,
                line: false,
            },
            Series {
                label: "ω', exact theory".into(),
                points: theory_w,
                line: true,
            },
            Series {
                label: "ω', engine".into(),
                points: engine_w,
                line: false,
            },
        ],
    });
    report.figures.push(Figure {
        file: "oblique-paper-wall.svg".into(),
        title: "Oblique wall impacts, the paper's wall (k_t = 2k_n/7, γ_t = 30, μ = 0.5): e_t"
            .into(),
        x_label: "incidence angle θ from the normal (degrees)".into(),
        y_label: "e_t = v_t'/v_t".into(),
        log_x: false,
        log_y: false,
        series: vec![
            Series {
                label: "impulse theory, gross sliding".into(),
                points: sliding_et,
                line: true,
            },
            Series {
                label: "rigid-body theory, stick (β_t = 0): 2/3".into(),
                points: vec![(5.0, 2.0 / 3.0), (85.0, 2.0 / 3.0)],
                line: true,
            },
            Series {
                label: "fine-step DEM (docs/VALIDATION.md §4.3)".into(),
                points: table_et,
                line: true,
            },
            Series {
                label: "engine, dt = t_c/50".into(),
                points: engine2_et,
                line: false,
            },
        ],
    });
}

/// The synchronized pair contact: case 05's springs on `[particle]`.
pub fn synchronized_pair_config() -> Config {
    let mut c = Config::default();
    c.contact.clamp_normal = true;
    c.particle.tangential_stiffness_ratio = 1.0 / 3.0;
    c.particle.tangential_damping = c.particle.normal_damping / 3.0;
    c.particle.friction = 0.5;
    c
}

/// The two terms by which a pair's oblique impact leaves the fixed-frame synchronized
/// theory, as a bound on `|u'/u0 − theory|` (the case file's `sync_slip_pair`): with `V` the
/// largest relative tangential velocity of the centres, the line of centres turns by
/// `Δφ ≈ ½ V t_c/d`; and it rotates at up to `Ω = V/d`, which with torque arms `σ/2` (not the
/// contact point's `r/2`) slips the contact by `Ω δ`, a shear error of `Ω δ t_c` against the
/// shear `(|u0|/v_n) δ`, that is `V t_c v_n/(d |u0|)`.
fn frame_terms(v: f64, u0: f64, v_n: f64, duration: f64, d: f64) -> f64 {
    0.5 * v * duration / d + v * duration * v_n / (d * u0)
}

/// Case 16: Chung & Ooi's tests 5 (wall, constant v_n, varying v_t) and 7 (two identical
/// disks, constant v_n, varying spin) with synchronized springs against the exact theory.
pub fn chung_ooi(report: &mut CaseReport) {
    // (a) Test 5.
    let sync = synchronized_config();
    let mu = sync.wall.friction;
    let v_n = 1.0;
    let e_n = wall_restitution(&sync, v_n);
    for v_t in [0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0] {
        let mut setup = ImpactSetup::new(&sync, Target::Wall, v_n);
        setup.angle_deg = (v_t / v_n).atan().to_degrees();
        let out = run_impact(&setup);
        let ratio = (-e_n).max(1.0 - 3.0 * mu * (1.0 + e_n) * v_n / v_t);
        report.check(
            format!("u'/u0, wall, v_n = 1, v_t = {v_t}"),
            ratio,
            out.slip_after / out.slip_before,
            "sync_slip",
        );
        report.check(
            format!("e_t, wall, v_n = 1, v_t = {v_t}"),
            1.0 - (1.0 - ratio) / 3.0,
            out.tangential_restitution.unwrap_or(f64::NAN),
            "sync_e_t",
        );
        report.check(
            format!("kinetic energy after ≤ before, wall, v_t = {v_t}"),
            out.energy_before,
            out.energy_after,
            "energy",
        );
    }
    // (b) Test 7.
    let pair = synchronized_pair_config();
    let mu = pair.particle.friction;
    let e_n = normal_impact(
        &ImpactSetup::new(&pair, Target::Disk, v_n).normal_contact(),
        v_n,
    )
    .restitution;
    let radius = 0.5 * pair.system.disk_diameter;
    let mut steps = 0;
    for x in [0.25, 0.5, 1.0, 1.5, 2.0, 4.0] {
        // |u0| = r ω0 with x = 3μ(1 + e_n) v_n/|u0|.
        let u0 = 3.0 * mu * (1.0 + e_n) * v_n / x;
        let mut setup = ImpactSetup::new(&pair, Target::Disk, v_n);
        setup.spin = u0 / radius;
        let out = run_impact(&setup);
        steps = out.contact_steps;
        let theory = (-e_n).max(1.0 - x);
        let measured = out.slip_after / out.slip_before;
        // What the fixed-frame theory misses for two free disks (the case file's
        // sync_slip_pair): the turn of the line of centres and the slip that its rotation
        // makes with arms σ/2.
        let turn = frame_terms(
            (u0 * (1.0 - theory) / 3.0).abs(),
            u0.abs(),
            v_n,
            out.duration,
            pair.system.disk_diameter,
        );
        report.check(
            format!(
                "|u'/u0 − theory| − frame terms, two disks, v_n = 1, spin with x = {x} \
                 (u'/u0 = {measured:.6} against {theory:.6}, frame terms {turn:.2e})"
            ),
            0.0,
            (measured - theory).abs() - turn,
            "sync_slip_pair",
        );
        report.check(
            format!("kinetic energy after ≤ before, two disks, x = {x}"),
            out.energy_before,
            out.energy_after,
            "energy",
        );
    }
    report.notes.push(format!(
        "e_n at v_n = 1: wall {:.6}, pair {e_n:.6} (ODE); the pair contact lasts {steps} steps.",
        wall_restitution(&sync, v_n)
    ));
}
