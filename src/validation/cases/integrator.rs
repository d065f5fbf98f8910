//! Case 9: velocity Verlet: order of convergence, energy, momentum.

use super::super::fit;
use super::super::reference::hertz_elastic;
use super::super::{CaseReport, Figure, Series};
use crate::config::Config;
use crate::engine::state::{Disks, World};
use crate::engine::step::Stepper;
use crate::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Two disks squeezed between each other and the wall of a small resting container, every
/// contact closed for the whole run, undamped and frictionless: a smooth conservative
/// system.
fn squeezed_config() -> Config {
    let mut c = Config::default();
    c.drive.amplitude = 0.0;
    c.bottom.damping = 0.0;
    for p in [&mut c.particle, &mut c.wall] {
        p.normal_damping = 0.0;
        p.tangential_damping = 0.0;
        p.friction = 0.0;
    }
    c.system.container_radius = 0.9985; // wall overlap 1e-3 at x = ±0.4995
    c.system.disks = 2;
    c
}

fn squeezed_world(config: &Config) -> (World, Stepper) {
    let mut disks = Disks::at_rest(
        vec![Vec2::new(-0.4995, 0.0), Vec2::new(0.4995, 0.0)],
        1.0,
        1.0,
    );
    disks.velocity = vec![Vec2::new(0.01, 0.004), Vec2::new(-0.006, -0.002)];
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    (world, stepper)
}

/// Kinetic energy plus the Hertz potential `(2/5) K δ^{5/2}`, `K = k_n/sqrt(d)`, of every
/// pair and wall contact.
fn total_energy(config: &Config, world: &World) -> f64 {
    let d = &world.disks;
    let mut e = d.kinetic_energy() + d.rotational_energy();
    let k_pair = config.particle.normal_stiffness;
    let k_wall = config.wall.normal_stiffness;
    let overlap = 1.0 - (d.position[0] - d.position[1]).norm();
    if overlap > 0.0 {
        e += 0.4 * k_pair * overlap.powf(2.5);
    }
    for p in &d.position {
        let w = p.norm() + 0.5 - config.system.container_radius;
        if w > 0.0 {
            e += 0.4 * k_wall * w.powf(2.5);
        }
    }
    e
}

pub fn run(report: &mut CaseReport) {
    // (a) Order of convergence on the smooth squeezed system: positions after a fixed time
    // at dt, dt/2, dt/4, dt/8 against dt/128.
    let base = squeezed_config();
    let dt0 = base.time_step();
    let steps0 = 2000u64;
    let final_state = |halvings: u32| -> Vec<f64> {
        let mut c = base.clone();
        c.numerics.time_step = Some(dt0 / 2f64.powi(halvings as i32));
        let (mut world, mut stepper) = squeezed_world(&c);
        for _ in 0..steps0 << halvings {
            stepper.step(&mut world);
        }
        let d = &world.disks;
        vec![
            d.position[0].x,
            d.position[0].y,
            d.position[1].x,
            d.position[1].y,
        ]
    };
    let reference = final_state(7);
    let errors: Vec<f64> = (0..4)
        .map(|h| {
            final_state(h)
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    for k in 1..errors.len() {
        report.check(
            format!(
                "error ratio, squeezed system, dt/{} → dt/{}",
                1 << (k - 1),
                1 << k
            ),
            4.0,
            errors[k - 1] / errors[k],
            "order_ratio",
        );
    }
    let steps: Vec<f64> = (0..errors.len()).map(|k| 0.5f64.powi(k as i32)).collect();
    // A fit that cannot be made (an error of exactly 0) reads NaN and fails the check.
    let order = fit::power_law(&steps, &errors).map_or(f64::NAN, |f| f.exponent);
    report.check(
        "order of convergence, squeezed system, least squares over dt0 … dt0/8",
        2.0,
        order,
        "fitted_order",
    );
    report.figures.push(Figure {
        file: "integrator-convergence.svg".into(),
        title: "Velocity Verlet, smooth squeezed system: position error after 2000 dt0".into(),
        x_label: "dt / dt0".into(),
        y_label: "max position error".into(),
        log_x: true,
        log_y: true,
        series: vec![
            Series {
                label: "engine".into(),
                points: errors
                    .iter()
                    .enumerate()
                    .map(|(k, e)| (0.5f64.powi(k as i32), *e))
                    .collect(),
                line: false,
            },
            Series {
                label: "second order, ∝ dt²".into(),
                points: (0..4)
                    .map(|k| (0.5f64.powi(k), errors[0] * 0.25f64.powi(k)))
                    .collect(),
                line: true,
            },
        ],
    });

    // (b) An undamped Hertz collision: the gap two contact times after the touch against the
    // exact v (t − t_touch − t_c) (e = 1 and Hertz's t_c), mean |error| over 8 contact phases.
    let collision = |halvings: i32| -> f64 {
        let dt = 2.0 * dt0 / 2f64.powi(halvings);
        (0..8)
            .map(|k| collision_gap_error(dt, (k as f64 + 0.5) / 8.0))
            .sum::<f64>()
            / 8.0
    };
    let gaps: Vec<f64> = (0..4).map(collision).collect();
    for k in 1..gaps.len() {
        report.check(
            format!(
                "error ratio of the gap after an undamped Hertz collision, {}dt0 → {}dt0",
                2.0 / f64::from(1 << (k - 1)),
                2.0 / f64::from(1 << k)
            ),
            4.0,
            gaps[k - 1] / gaps[k],
            "order_ratio",
        );
    }

    // (c) Bounded energy error over a long run of the squeezed system.
    let (mut world, mut stepper) = squeezed_world(&base);
    let e0 = total_energy(&base, &world);
    let mut worst: f64 = 0.0;
    let mut kinetic_max: f64 = 0.0;
    let long = 200_000u64;
    let mut first = 0.0;
    let mut last = 0.0;
    let window = long / 10;
    for k in 0..long {
        stepper.step(&mut world);
        let e = total_energy(&base, &world);
        worst = worst.max((e - e0).abs());
        kinetic_max = kinetic_max.max(world.disks.kinetic_energy());
        if k < window {
            first += e / window as f64;
        } else if k >= long - window {
            last += e / window as f64;
        }
    }
    report.check(
        format!("max |E − E0| / max KE over {long} steps"),
        0.0,
        worst / kinetic_max,
        "energy_fluctuation",
    );
    report.check(
        "energy drift: mean of the last tenth minus the first, / max KE",
        0.0,
        (last - first) / kinetic_max,
        "energy_drift",
    );

    // (d) Pair forces conserve momentum: a free cluster with friction and damping.
    let mut c = Config::default();
    c.drive.amplitude = 0.0;
    c.bottom.damping = 0.0;
    c.system.container_radius = 1e3;
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut positions = Vec::new();
    for i in 0..5 {
        for j in 0..4 {
            positions.push(Vec2::new(i as f64 * 1.02, j as f64 * 1.02));
        }
    }
    c.system.disks = positions.len();
    let mut disks = Disks::at_rest(positions, 1.0, 1.0);
    for k in 0..disks.len() {
        disks.velocity[k] = Vec2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
        disks.spin[k] = rng.gen_range(-2.0..2.0);
    }
    let p0: Vec2 = disks.velocity.iter().sum();
    let mut world = c.world(disks);
    let mut stepper = c.stepper();
    stepper.prepare(&mut world);
    let mut contacts = 0;
    for _ in 0..5000 {
        stepper.step(&mut world);
        contacts += stepper.stats.contacts;
    }
    let p1: Vec2 = world.disks.velocity.iter().sum();
    report.check(
        "|P(end) − P(0)|, 20 colliding disks with friction and damping, 5000 steps",
        0.0,
        (p1 - p0).norm(),
        "momentum",
    );
    report.notes.push(format!(
        "Momentum check: {contacts} contact-steps over the run; energy error relative to the largest kinetic energy {:.2e}; collision gap errors at 2, 1, 1/2, 1/4 dt0: {:?}; squeezed-system errors {:?}.",
        worst / kinetic_max,
        gaps.iter().map(|e| format!("{e:.3e}")).collect::<Vec<_>>(),
        errors.iter().map(|e| format!("{e:.3e}")).collect::<Vec<_>>()
    ));
}

/// Two undamped Hertz disks head-on at v = 1, touching at `(2 + phase) dt`: the engine's gap
/// at the step nearest two contact times later, minus the exact `v (t − t_touch − t_c)`.
fn collision_gap_error(dt: f64, phase: f64) -> f64 {
    let mut c = Config::default();
    c.particle.normal_damping = 0.0;
    c.drive.amplitude = 0.0;
    c.bottom.damping = 0.0;
    c.system.container_radius = 1e4;
    c.system.disks = 2;
    c.numerics.time_step = Some(dt);
    let (t_c, _) = hertz_elastic(c.particle.normal_stiffness, 0.5, 1.0, 1.0);
    let gap = dt * (2.0 + phase);
    let y = 0.5 * (1.0 + gap);
    let mut disks = Disks::at_rest(vec![Vec2::new(0.0, y), Vec2::new(0.0, -y)], 1.0, 1.0);
    disks.velocity = vec![Vec2::new(0.0, -0.5), Vec2::new(0.0, 0.5)];
    let mut world = c.world(disks);
    let mut stepper = c.stepper();
    stepper.prepare(&mut world);
    let steps = ((gap + 2.0 * t_c) / dt).round() as u64;
    for _ in 0..steps {
        stepper.step(&mut world);
    }
    let t = steps as f64 * dt;
    let measured = (world.disks.position[0] - world.disks.position[1]).norm() - 1.0;
    (measured - (t - gap - t_c)).abs()
}
