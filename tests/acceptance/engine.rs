//! The engine as a whole on small scenarios with known answers.

use crate::common;

use approx::assert_relative_eq;
use swirl::config::Config;
use swirl::protocol::init::random_positions;
use swirl::Vec2;

#[test]
fn container_starts_at_zero_a_and_moves_with_the_derivative_of_its_position() {
    let c = Config::default().container();
    assert_eq!(c.centre(0.0), Vec2::new(0.0, 7.0));
    // Central difference, h = 1e-4: error ~ h² |r'''| / 6 ≈ 2e-11 here.
    for t in [0.0, 13.0, 61.5, 119.0] {
        let h = 1e-4;
        let fd = (c.centre(t + h) - c.centre(t - h)) / (2.0 * h);
        assert!((fd - c.velocity(t)).norm() < 1e-9, "t = {t}");
    }
    assert_relative_eq!(
        c.velocity(5.0).norm(),
        2.0 * std::f64::consts::PI * 7.0 / 120.0,
        max_relative = 1e-14
    );
}

#[test]
fn random_start_is_inside_the_container_without_overlaps() {
    let config = Config::default();
    let p = random_positions(&config).unwrap();
    assert_eq!(p.len(), 250);
    let centre = Vec2::new(0.0, 7.0);
    for (i, a) in p.iter().enumerate() {
        assert!((a - centre).norm() <= 12.25 - 0.5);
        for b in &p[i + 1..] {
            assert!((a - b).norm() >= 1.0);
        }
    }
}

#[test]
fn an_unplaceable_configuration_fails_with_a_message() {
    let mut config = Config::default();
    config.system.disks = 480; // filling fraction 0.80, beyond random insertion (0.547)
    let e = random_positions(&config).unwrap_err();
    assert!(e.contains("above 0.547") && e.contains("--init"), "{e}");
}

#[test]
fn disks_at_rest_in_a_resting_container_stay_exactly_at_rest() {
    let mut config = Config::default();
    let (mut world, mut stepper) =
        common::still_container(&mut config, vec![Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0)]);
    let start = world.disks.position.clone();
    for _ in 0..1000 {
        stepper.step(&mut world);
    }
    assert_eq!(world.disks.position, start);
}

/// Two free disks meeting head-on at relative speed `v`; returns the relative velocity along
/// the line of centres after the encounter and the largest gap reached.
fn head_on(config: &mut Config, v: f64, steps: u64) -> (f64, f64, swirl::engine::state::World) {
    let (mut world, mut stepper) =
        common::still_container(config, vec![Vec2::new(-0.51, 0.0), Vec2::new(0.51, 0.0)]);
    world.disks.velocity[0] = Vec2::new(0.5 * v, 0.0);
    world.disks.velocity[1] = Vec2::new(-0.5 * v, 0.0);
    let mut touched = false;
    let mut max_gap_after: f64 = 0.0;
    for _ in 0..steps {
        stepper.step(&mut world);
        let gap = (world.disks.position[1] - world.disks.position[0]).norm() - 1.0;
        touched |= gap < 0.0;
        if touched {
            max_gap_after = max_gap_after.max(gap);
        }
    }
    let rel = world.disks.velocity[1].x - world.disks.velocity[0].x;
    (rel, max_gap_after, world)
}

#[test]
fn free_impact_conserves_momentum_to_round_off() {
    let mut config = Config::default();
    let (_, _, world) = head_on(&mut config, 1.0, 2000);
    let p: Vec2 = world.disks.velocity.iter().sum();
    assert!(p.norm() < 1e-12, "momentum {p:?}");
}

#[test]
fn wet_pair_at_unit_speed_is_captured_by_its_bridge() {
    // docs/VALIDATION.md §8: v_in = 1 is captured, largest gap 0.02437 (clamped Hertz + C);
    // tolerance 5 % of the gap, well above the dt = t_c/50 error of the separation speed (1e-3).
    let mut config = Config::default();
    config.capillary.wet = true;
    config.contact.clamp_normal = true;
    let (_, max_gap, world) = head_on(&mut config, 1.0, 40_000);
    assert!(max_gap < 0.1, "the bridge must hold (gap {max_gap})");
    assert_relative_eq!(max_gap, 0.02437, max_relative = 0.05);
    assert_eq!(world.pairs.bridges(), 1);
}

#[test]
fn wet_pair_at_three_units_escapes_at_the_speed_energy_balance_predicts() {
    // docs/VALIDATION.md §8: escapes at 2.177101 (accurate ODE); tolerance 1e-3 relative, the
    // velocity-Verlet error at dt = t_c/50 stated there.
    let mut config = Config::default();
    config.capillary.wet = true;
    config.contact.clamp_normal = true;
    let (rel, max_gap, world) = head_on(&mut config, 3.0, 10_000);
    assert!(max_gap > 0.1);
    assert_relative_eq!(rel, 2.177101, max_relative = 1e-3);
    assert_eq!(world.pairs.bridges(), 0);
}

#[test]
fn dry_pair_rebounds_with_the_viscoelastic_restitution() {
    // docs/VALIDATION.md §3: e(v = 1) = 0.9886093 unclamped (accurate ODE); tolerance 2e-4, the
    // velocity-Verlet error at dt = t_c/50 stated in §3.
    let mut config = Config::default();
    let (rel, _, _) = head_on(&mut config, 1.0, 2000);
    assert_relative_eq!(rel, 0.9886093, epsilon = 2e-4);
}

/// A disk larger than the configured diameter reaches its neighbours from further away: the
/// Verlet list's range follows the largest disk of the world, not `system.disk_diameter`.
/// (Before, the list cutoff was `1.0 + skin`, and this contact at centre distance 1.45 was
/// never seen: no force, not even a lost history.)
#[test]
fn a_large_disk_finds_a_neighbour_beyond_the_configured_diameter() {
    let mut config = Config::default();
    config.bottom.damping = 0.0; // only the contact force acts on disks at rest
    let centre = config.container().centre(0.0);
    let positions = vec![centre, centre + Vec2::new(1.45, 0.0)];
    let mut disks = swirl::engine::state::Disks::at_rest(positions, 1.0, 1.0);
    disks.diameter[0] = 2.0;
    disks.mass[0] = 4.0;
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    // Contact distance (2 + 1)/2 = 1.5: overlap 0.05, d = 1.5, Hertz force
    // sqrt(δ/d) k_n δ on disk 1 along +x (the disks are at rest, no dashpot).
    assert_eq!(stepper.stats.contacts, 1);
    let expected = (0.05f64 / 1.5).sqrt() * config.particle.normal_stiffness * 0.05;
    // δ = 1.5 − 1.45 carries the rounding of the positions (~1e-15 relative to 1.45,
    // ~3e-14 relative to δ), and the factor 3/2 of that in F.
    assert_relative_eq!(world.disks.force[1].x, expected, max_relative = 1e-12);
    assert_relative_eq!(world.disks.force[0].x, -expected, max_relative = 1e-12);
}

/// Two disks collide once and fly apart: the step statistics report one contact made and
/// one broken, and for wet disks one bridge formed (at the touch) and one ruptured (beyond
/// `r_crit`); an impact with a large tangential speed slides.
#[test]
fn step_statistics_count_one_collision_as_one_of_each_event() {
    for wet in [false, true] {
        let mut config = Config::default();
        config.drive.amplitude = 0.0;
        config.bottom.damping = 0.0;
        config.capillary.wet = wet;
        let centre = config.container().centre(0.0);
        let positions = vec![centre - Vec2::new(0.6, 0.0), centre + Vec2::new(0.6, 0.0)];
        let mut disks = swirl::engine::state::Disks::at_rest(positions, 1.0, 1.0);
        // Relative speed 10 along x and 8 across: the kinetic energy of the relative motion,
        // 0.5 m_eff |u|² = 41, is far above the bridge's work C r_crit = 1, so it cannot hold
        // them. With u_t ≠ 0 every impact starts sliding: the trial force k_t u_t t grows
        // linearly in the time since the touch, the Hertz limit μ k_n (u_n t)^{3/2}/sqrt(d)
        // only as t^{3/2}.
        disks.velocity[0] = Vec2::new(5.0, 4.0);
        disks.velocity[1] = Vec2::new(-5.0, -4.0);
        let mut world = config.world(disks);
        let mut stepper = config.stepper();
        stepper.prepare(&mut world);
        let (mut made, mut broken, mut formed, mut ruptured, mut slid) = (0, 0, 0, 0, 0);
        for _ in 0..20_000 {
            stepper.step(&mut world);
            let s = stepper.stats;
            made += s.contacts_made;
            broken += s.contacts_broken;
            formed += s.bridges_formed;
            ruptured += s.bridges_ruptured;
            slid += s.sliding;
        }
        let gap = (world.disks.position[0] - world.disks.position[1]).norm() - 1.0;
        assert!(
            gap > 0.2,
            "wet = {wet}: the disks separated beyond r_crit (gap {gap})"
        );
        assert_eq!((made, broken), (1, 1), "wet = {wet}");
        let bridges = if wet { (1, 1) } else { (0, 0) };
        assert_eq!((formed, ruptured), bridges, "wet = {wet}");
        assert!(slid > 0, "wet = {wet}: the contact slid");
        assert_eq!(stepper.stats.contacts, 0);
    }
}
