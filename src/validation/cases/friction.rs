//! Case 6: Coulomb friction with the tangential spring.

use super::super::{CaseReport, Figure, Series};
use crate::config::Config;
use crate::engine::contact::{tangential_force, wall_contact, ContactModel, WallKinematics};
use crate::engine::state::Disks;
use crate::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random contact states tried for `|F_t| ≤ μ|F_n|`.
pub const RANDOM_STATES: usize = 100_000;

const R_BIG: f64 = 1e4;

/// A disk held at the bottom of a huge resting container, pressed into the wall with
/// overlap `δ0`, and the wall moved along x by `s(t)`: the wall contact law alone, with the
/// engine's step and the disk's rotation locked.
struct HeldDisk {
    law: ContactModel,
    overlap: f64,
    shear: f64,
    dt: f64,
}

impl HeldDisk {
    fn new(config: &Config, load: f64) -> HeldDisk {
        let law = config.wall_model();
        // sqrt(δ/d) k_n δ = F_N
        let overlap = (load * config.system.disk_diameter.sqrt()
            / law.spring_dashpot.normal_stiffness)
            .powf(2.0 / 3.0);
        HeldDisk {
            law,
            overlap,
            shear: 0.0,
            dt: config.time_step(),
        }
    }

    /// One step with the wall displaced by `s` and moving at `v`; returns
    /// `(F_t along the wall's motion, F_n, sliding, overlap)`.
    fn step(&mut self, s: f64, v: f64) -> (f64, f64, bool, f64) {
        let disk = WallKinematics {
            position: Vec2::new(0.0, -(R_BIG - 0.5 + self.overlap)),
            velocity: Vec2::zeros(),
            spin: 0.0,
            diameter: 1.0,
            mass: 1.0,
            container_centre: Vec2::new(s, 0.0),
            container_velocity: Vec2::new(v, 0.0),
            container_radius: R_BIG,
        };
        let c = wall_contact(&self.law, &disk, self.shear, self.dt)
            .expect("the disk is pressed into the wall");
        self.shear = c.shear_displacement;
        // Project on the contact's own normal and tangent (the wall's centre has moved).
        let offset = disk.position - disk.container_centre;
        let normal = -offset / offset.norm();
        let tangent = Vec2::new(-normal.y, normal.x);
        (
            c.force.dot(&tangent),
            c.force.dot(&normal),
            c.sliding,
            c.overlap,
        )
    }
}

pub fn run(report: &mut CaseReport) {
    let config = Config::default();
    let mu = config.wall.friction;
    let load = 1.0;

    // (a) |F_t| ≤ μ|F_n| on random contact states.
    let law = config.spring_dashpot(&config.wall);
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut worst: f64 = 0.0;
    for _ in 0..RANDOM_STATES {
        let factor = rng.gen_range(0.0..0.2);
        let shear = rng.gen_range(-1e-2..1e-2);
        let slip = rng.gen_range(-10.0..10.0);
        let m_eff = rng.gen_range(0.1..2.0);
        let f_n = rng.gen_range(-100.0..1000.0);
        let out = tangential_force(&law, factor, shear, slip, m_eff, f_n, config.time_step());
        worst = worst.max(out.force.abs() - mu * f_n.abs());
    }
    report.check(
        format!("max(|F_t| − μ|F_n|) over {RANDOM_STATES} random contact states"),
        0.0,
        worst,
        "coulomb_bound",
    );

    // (b) Steady sliding under a constant load: |F_t| = μ F_n.
    let mut held = HeldDisk::new(&config, load);
    let dt = held.dt;
    let v = 1.0;
    let mut last = (0.0, 0.0, false, 0.0);
    for k in 1..=2000 {
        let t = k as f64 * dt;
        last = held.step(v * t, v);
    }
    report.check(
        "|F_t|/(μ F_n), wall sliding at V = 1",
        1.0,
        last.0.abs() / (mu * last.1),
        "sliding_force",
    );
    report.check_true("the contact is sliding at V = 1", last.2);

    // (c, d) Slow drive: the spring sticks, F_t = f(k_t s + γ_t m V), until the onset at
    // s_c = ξ_c − γ_t m V/k_t with ξ_c = μ F_n/(f k_t).
    let mut held = HeldDisk::new(&config, load);
    let v = 1e-3;
    let f = held.overlap.sqrt();
    let k_t = held.law.spring_dashpot.tangential_stiffness;
    let gamma_t = held.law.spring_dashpot.tangential_damping;
    let xi_c = mu * load / (f * k_t);
    let onset_ref = xi_c - gamma_t * v / k_t;
    let mut worst_stick: f64 = 0.0;
    let mut onset = f64::NAN;
    for k in 1..2_000_000u64 {
        let s = v * k as f64 * dt;
        let (f_t, _, sliding, overlap) = held.step(s, v);
        if sliding {
            onset = s;
            break;
        }
        // The contact factor of the actual overlap (the curved wall's overlap changes by
        // s²/2R as it moves).
        let spring_dashpot = overlap.sqrt() * (k_t * s + gamma_t * v);
        worst_stick = worst_stick.max((f_t.abs() - spring_dashpot).abs() / spring_dashpot);
    }
    report.check(
        "sticking: max |F_t − f(k_t s + γ_t m V)| / F_t before the onset",
        0.0,
        worst_stick,
        "stick_force",
    );
    report.check(
        "wall travel at slip onset, V = 1e-3",
        onset_ref,
        onset,
        "slip_onset",
    );

    // (e) Hysteresis under an oscillating wall: W = 4 μ F_n (A − ξ_c) per cycle.
    let mut held = HeldDisk::new(&config, load);
    let amplitude = 1e-3;
    let period = 10.0;
    let steps = (period / dt).round() as u64;
    let omega = 2.0 * std::f64::consts::PI / period;
    let mut work = 0.0;
    let mut loop_points = Vec::new();
    let mut s_prev = 0.0;
    for k in 1..=2 * steps {
        let t = k as f64 * dt;
        let s = amplitude * (omega * t).sin();
        let (f_t, _, _, _) = held.step(s, amplitude * omega * (omega * t).cos());
        if k > steps {
            work += f_t * (s - s_prev);
            if k.is_multiple_of(500) {
                loop_points.push((s, f_t));
            }
        }
        s_prev = s;
    }
    let w_ref = 4.0 * mu * load * (amplitude - xi_c);
    report.check(
        "dissipated work per cycle, A = 1e-3, T = 10",
        w_ref,
        work.abs(),
        "loop_work",
    );
    report.figures.push(Figure {
        file: "friction-loop.svg".into(),
        title: "Tangential force against wall displacement, A = 1e-3, T = 10, μ = 0.5, F_n = 1"
            .into(),
        x_label: "wall displacement s".into(),
        y_label: "F_t".into(),
        log_x: false,
        log_y: false,
        series: vec![
            Series {
                label: "analytic parallelogram (slope f k_t, plateaus ±μF_n)".into(),
                points: parallelogram(amplitude, xi_c, mu * load),
                line: true,
            },
            Series {
                label: "engine".into(),
                points: loop_points,
                line: false,
            },
        ],
    });

    // (f) Slide to roll on a floor under gravity (the engine's full step).
    slide_to_roll(report);
}

/// The analytic loop: from (−A, −μF) up the elastic slope to +μF, along to +A, back down.
fn parallelogram(a: f64, xi_c: f64, limit: f64) -> Vec<(f64, f64)> {
    vec![
        (-a, limit),
        (-a + 2.0 * xi_c, -limit),
        (a, -limit),
        (a - 2.0 * xi_c, limit),
        (-a, limit),
    ]
}

fn slide_to_roll(report: &mut CaseReport) {
    let mut config = Config::default();
    config.drive.amplitude = 0.0;
    config.bottom.damping = 0.0;
    config.system.container_radius = 1e5;
    config.external.acceleration = [0.0, -1.0];
    config.system.disks = 1;
    let g = 1.0;
    let mu = config.wall.friction;
    let radius = 0.5;
    let v0 = 1.0;
    let overlap = (g / config.wall.normal_stiffness).powf(2.0 / 3.0);
    let y = -(config.system.container_radius - radius + overlap);
    let mut disks = Disks::at_rest(vec![Vec2::new(0.0, y)], 1.0, 1.0);
    disks.velocity[0] = Vec2::new(v0, 0.0);
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    let end = (2.0 / world.time_step).round() as u64;
    let mut t_roll = f64::NAN;
    let (mut sum_v, mut sum_w, mut sum_e, mut n) = (0.0, 0.0, 0.0, 0.0);
    let mut track = Vec::new();
    while world.step < end {
        stepper.step(&mut world);
        let d = &world.disks;
        let t = world.time();
        let u = d.velocity[0].x + d.spin[0] * radius;
        if t_roll.is_nan() && u.abs() < 1e-3 {
            t_roll = t;
        }
        if t >= 1.0 {
            sum_v += d.velocity[0].x;
            sum_w += d.spin[0];
            sum_e += d.kinetic_energy() + d.rotational_energy();
            n += 1.0;
        }
        if world.step.is_multiple_of(200) {
            track.push((t, d.velocity[0].x));
        }
    }
    // Sliding decelerates the slip at 3μg: |u| < 1e-3 is reached (v0 − 1e-3)/(3μg) after the start.
    report.check(
        "time at which |u| < 1e-3 (sliding ends)",
        (v0 - 1e-3) / (3.0 * mu * g),
        t_roll,
        "roll_time",
    );
    report.check(
        "rolling speed, mean over 1 ≤ t ≤ 2",
        2.0 * v0 / 3.0,
        sum_v / n,
        "roll_average",
    );
    report.check(
        "rolling spin, mean over 1 ≤ t ≤ 2",
        -2.0 * v0 / (3.0 * radius),
        sum_w / n,
        "roll_average",
    );
    report.check(
        "kinetic energy when rolling, mean over 1 ≤ t ≤ 2",
        v0 * v0 / 3.0,
        sum_e / n,
        "roll_average",
    );
    report.figures.push(Figure {
        file: "friction-slide-to-roll.svg".into(),
        title: "Slide to roll on a floor, v0 = 1, μ = 0.5, g = 1".into(),
        x_label: "t".into(),
        y_label: "v_x".into(),
        log_x: false,
        log_y: false,
        series: vec![
            Series {
                label: "theory: v0 − μg t, then 2v0/3".into(),
                points: vec![
                    (0.0, v0),
                    (v0 / (3.0 * mu * g), 2.0 * v0 / 3.0),
                    (2.0, 2.0 * v0 / 3.0),
                ],
                line: true,
            },
            Series {
                label: "engine".into(),
                points: track,
                line: false,
            },
        ],
    });
}
