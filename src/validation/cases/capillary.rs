//! Case 7: capillary bridges: hysteresis, no wall bridges, and the escape threshold.

use super::super::reference::{normal_impact, NormalContact};
use super::super::CaseReport;
use crate::config::Config;
use crate::engine::state::Disks;
use crate::Vec2;

fn wet_config() -> Config {
    let mut c = Config::default();
    c.capillary.wet = true;
    c.contact.clamp_normal = true;
    c.drive.amplitude = 0.0;
    c.bottom.damping = 0.0;
    c.system.container_radius = 1e4;
    c
}

/// Two wet disks on the x axis whose surface gap is driven along a script of target gaps at
/// speed 1 (velocities imposed every step, so the forces do not move them). Returns, per
/// leg, the bridge count and the largest and smallest force magnitude on disk 0 over the
/// leg's last steps.
fn scripted_pair(config: &Config, gaps: &[f64]) -> Vec<(usize, f64, f64)> {
    let mut c = config.clone();
    c.system.disks = 2;
    let x = 0.5 + 0.5 * gaps[0];
    let disks = Disks::at_rest(vec![Vec2::new(-x, 0.0), Vec2::new(x, 0.0)], 1.0, 1.0);
    let mut world = c.world(disks);
    let mut stepper = c.stepper();
    stepper.prepare(&mut world);
    let dt = world.time_step;
    let speed = 1.0;
    let mut legs = Vec::new();
    let mut gap = gaps[0];
    for &target in &gaps[1..] {
        let steps = ((target - gap).abs() / (speed * dt)).ceil() as u64;
        let w = (target - gap) / (steps as f64 * dt);
        let (mut max_f, mut min_f) = (0.0f64, f64::INFINITY);
        for k in 0..steps {
            world.disks.velocity[0] = Vec2::new(-0.5 * w, 0.0);
            world.disks.velocity[1] = Vec2::new(0.5 * w, 0.0);
            stepper.step(&mut world);
            // Judge the leg by its last quarter, where the gap is near its target.
            if 4 * k >= 3 * steps {
                let f = world.disks.force[0].norm();
                max_f = max_f.max(f);
                min_f = min_f.min(f);
            }
        }
        gap = (world.disks.position[1] - world.disks.position[0]).norm() - 1.0;
        legs.push((world.pairs.bridges(), max_f, min_f));
    }
    legs
}

/// A head-on wet collision of two disks at relative speed `v`: whether the bridge still
/// holds half a time unit later (long enough to pass r_crit at any escaping speed here).
fn wet_impact_captured(config: &Config, v: f64) -> bool {
    let mut c = config.clone();
    let dt = c.time_step();
    let y = 0.5 * (1.0 + 2.5 * v * dt);
    c.system.disks = 2;
    let mut disks = Disks::at_rest(vec![Vec2::new(0.0, y), Vec2::new(0.0, -y)], 1.0, 1.0);
    disks.velocity = vec![Vec2::new(0.0, -0.5 * v), Vec2::new(0.0, 0.5 * v)];
    let mut world = c.world(disks);
    let mut stepper = c.stepper();
    stepper.prepare(&mut world);
    for _ in 0..((0.5 / dt) as u64) {
        stepper.step(&mut world);
    }
    world.pairs.bridges() == 1
}

/// Critical impact speed from the ODE of the clamped Hertz contact with the attraction C
/// throughout, and after the contact the energy balance `½ m_eff v_s² = C r_crit`.
fn critical_speed_reference(config: &Config, m_eff: f64) -> f64 {
    let contact = NormalContact {
        law: config.contact.normal_law,
        stiffness: config.particle.normal_stiffness,
        damping: config.particle.normal_damping,
        effective_mass: m_eff,
        diameter: 1.0,
        clamped: true,
        attraction: config.capillary.strength,
    };
    let escape =
        (2.0 * config.capillary.strength * config.capillary.rupture_distance / m_eff).sqrt();
    let (mut lo, mut hi) = (0.5 * escape, 2.0 * escape);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if normal_impact(&contact, mid).separation_speed > escape {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

pub fn run(report: &mut CaseReport) {
    let config = wet_config();
    let c = config.capillary.strength;
    let r_crit = config.capillary.rupture_distance;

    // Hysteresis script: near without touching, touch, pull to 0.05, to just below and just
    // above r_crit, back near, touch again, pull to 0.05.
    let gaps = [
        0.5, 0.05, 0.5, -0.0005, 0.05, 0.099, 0.101, 0.05, -0.0005, 0.05,
    ];
    let legs = scripted_pair(&config, &gaps);
    let names = [
        "approach to gap 0.05 without touching: no bridge, no force",
        "back to 0.5",
        "touch: a bridge forms",
        "pull apart to gap 0.05: the bridge holds with force C",
        "to gap 0.099 < r_crit: still C",
        "to gap 0.101 > r_crit: ruptured, no force",
        "back to gap 0.05 without touching: still nothing",
        "touch again: a new bridge",
        "pull apart to gap 0.05: force C again",
    ];
    let expect_bridge = [0, 0, 1, 1, 1, 0, 0, 1, 1];
    for (k, ((bridges, max_f, min_f), name)) in legs.iter().zip(names).enumerate() {
        report.check(
            format!("bridges, {name}"),
            expect_bridge[k] as f64,
            *bridges as f64,
            "exact_count",
        );
        match k {
            0 | 5 | 6 => report.check(format!("largest |F|, {name}"), 0.0, *max_f, "exact_force"),
            3 | 4 | 8 => {
                report.check(format!("largest |F|, {name}"), c, *max_f, "bridge_force");
                report.check(format!("smallest |F|, {name}"), c, *min_f, "bridge_force");
            }
            _ => {}
        }
    }

    // No wall bridges: a wet disk pressed into the wall and pulled 0.05 away feels nothing.
    let mut one = config.clone();
    one.system.disks = 1;
    let y = -(1e4 - 0.5) - 1e-4;
    let disks = Disks::at_rest(vec![Vec2::new(0.0, y)], 1.0, 1.0);
    let mut world = one.world(disks);
    let mut stepper = one.stepper();
    stepper.prepare(&mut world);
    let dt = world.time_step;
    let steps = (0.0501 / dt).ceil() as u64;
    for _ in 0..steps {
        world.disks.velocity[0] = Vec2::new(0.0, 1.0);
        stepper.step(&mut world);
    }
    report.check(
        "|F| on a wet disk 0.05 from the wall after touching it",
        0.0,
        world.disks.force[0].norm(),
        "exact_force",
    );

    // Escape threshold of a colliding pair.
    let reference = critical_speed_reference(&config, 0.5);
    report.check(
        "critical impact speed (ODE + energy balance), against docs/VALIDATION.md §8",
        2.027787,
        reference,
        "reference_cross_check",
    );
    let (mut lo, mut hi) = (0.5 * reference, 2.0 * reference);
    for _ in 0..14 {
        let mid = 0.5 * (lo + hi);
        if wet_impact_captured(&config, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    report.check(
        "critical impact speed of a wet pair, engine (bisection)",
        reference,
        0.5 * (lo + hi),
        "critical_speed",
    );
    report.check_true(
        "captured at 0.99 v*",
        wet_impact_captured(&config, 0.99 * reference),
    );
    report.check_true(
        "escapes at 1.01 v*",
        !wet_impact_captured(&config, 1.01 * reference),
    );
    report.notes.push(format!(
        "Escape speed from contact, energy balance: sqrt(2 C r_crit / m_eff) = {:.6} for a pair; critical impact speed with the contact's losses {reference:.6}.",
        (2.0 * c * r_crit / 0.5).sqrt()
    ));
}
