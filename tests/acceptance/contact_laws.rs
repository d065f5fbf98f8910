//! Each contact law alone: signs, symmetry, Newton's third law, truncation, hysteresis.

use approx::assert_relative_eq;
use proptest::prelude::*;
use swirl::config::{Config, NormalLaw};
use swirl::engine::contact::*;
use swirl::Vec2;

fn paper_pair_laws(wet: bool) -> ContactModel {
    let mut c = Config::default();
    c.capillary.wet = wet;
    c.pair_model()
}

fn wall_law(clamp: bool) -> ContactModel {
    let mut c = Config::default();
    c.contact.clamp_normal = clamp;
    c.wall_model()
}

const DT: f64 = 4.443882e-5;

#[test]
fn hertz_normal_force_at_rest_is_k_delta_to_the_three_halves() {
    let law = paper_pair_laws(false).spring_dashpot;
    let delta: f64 = 1e-3;
    let f = normal_force(&law, law.contact_factor(delta, 1.0, 0.25), delta, 0.0, 0.5);
    // sqrt(δ/d) k_n δ with d = 1; exact up to rounding.
    assert_relative_eq!(f, 1e6 * delta * delta.sqrt(), max_relative = 1e-15);
}

/// A resting contact of two unit disks (or a unit disk on the wall, `partner = None`)
/// at overlap `δ` with stored shear `ξ`.
fn resting_contact(overlap: f64, wall: bool) -> ContactGeometry {
    ContactGeometry {
        overlap,
        normal_x: 1.0,
        normal_y: 0.0,
        normal_velocity: 0.0,
        tangential_velocity: 0.0,
        effective_mass: if wall { 1.0 } else { 0.5 },
        diameter: 1.0,
        effective_radius: if wall { 0.5 } else { 0.25 },
        arm_i: 0.5,
        arm_j: if wall { 0.0 } else { 0.5 },
    }
}

#[test]
fn effective_radius_reading_of_the_hertz_factor_is_sqrt_delta_r_eff() {
    // The paper's sqrt(δ/d) against LAMMPS's sqrt(δ R_eff): at σ = 1 the factor is
    // sqrt(δ/4) for a pair (R_eff = 1/4) and sqrt(δ/2) on the wall (R_eff = R_i = 1/2), so
    // the resting force is k_n δ^{3/2} times 1/2 and 1/sqrt(2).
    let delta: f64 = 1e-3;
    for (wall, ratio) in [(false, 0.5), (true, 0.5f64.sqrt())] {
        let mut c = Config::default();
        let paper = if wall { c.wall_model() } else { c.pair_model() };
        c.contact.hertz_scale = HertzScale::EffectiveRadius;
        let lammps = if wall { c.wall_model() } else { c.pair_model() };
        let g = resting_contact(delta, wall);
        let before = ContactMemory::default();
        let f_paper = paper.evaluate(&g, before, DT).force_x;
        let f_lammps = lammps.evaluate(&g, before, DT).force_x;
        assert_relative_eq!(f_paper, 1e6 * delta.powf(1.5), max_relative = 1e-14);
        assert_relative_eq!(f_lammps, ratio * f_paper, max_relative = 1e-14);
        // Both springs and both dashpots carry the factor: the tangential force too.
        let sheared = ContactMemory {
            shear_displacement: 1e-5,
            bridge: false,
        };
        let t_paper = paper.evaluate(&g, sheared, DT).force_y;
        let t_lammps = lammps.evaluate(&g, sheared, DT).force_y;
        assert_relative_eq!(t_lammps, ratio * t_paper, max_relative = 1e-14);
    }
    // The geometry builders give R_eff: R_i R_j/(R_i + R_j) for a pair, R_i at the wall.
    let pair = pair_geometry(0.99, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.4, 0.5);
    assert_relative_eq!(pair.effective_radius, 0.5 * 0.7 / 1.2, max_relative = 1e-15);
}

#[test]
fn total_friction_load_makes_a_resting_bridged_contact_frictionless() {
    // A wet pair at rest where the elastic force balances the bridge: k δ^{3/2} = C.
    let mut c = Config::default();
    c.capillary.wet = true;
    let strength = c.capillary.strength;
    let delta = (strength / c.particle.normal_stiffness).powf(2.0 / 3.0);
    let g = resting_contact(delta, false);
    let bridged = ContactMemory {
        shear_displacement: 1e-2,
        bridge: true,
    };
    let elastic = c.pair_model();
    c.capillary.friction_load = FrictionLoad::Total;
    let total = c.pair_model();
    let mu = c.particle.friction;
    let e = elastic.evaluate(&g, bridged, DT);
    let t = total.evaluate(&g, bridged, DT);
    // The normal force on i is F_n − C ≈ 0 under both readings.
    assert!(e.force_x.abs() < 1e-9 * strength && t.force_x == e.force_x);
    // Elastic load: the Coulomb limit is μ F_n = μ C, and the spring
    // (k_t ξ sqrt(δ) ≈ 61 > μ C) is truncated to it.
    assert!(e.sliding && t.sliding);
    assert_relative_eq!(e.force_y.abs(), mu * strength, max_relative = 1e-9);
    // Total load: the limit is μ |F_n − C|, nearly zero.
    assert!(t.force_y.abs() < 1e-9 * mu * strength, "{}", t.force_y);
}

#[test]
fn linear_normal_law_has_no_square_root_factor() {
    let c = Config::default();
    let mut c = c;
    c.contact.normal_law = NormalLaw::Linear;
    let law = c.spring_dashpot(&c.particle);
    assert_eq!(law.contact_factor(1e-3, 1.0, 0.25), 1.0);
    assert_relative_eq!(
        normal_force(&law, 1.0, 1e-3, -2.0, 0.5),
        1e3 + 60.0,
        max_relative = 1e-15
    );
}

#[test]
fn normal_damping_repels_on_approach_and_can_attract_on_separation_unless_clamped() {
    let free = wall_law(false).spring_dashpot;
    let clamped = wall_law(true).spring_dashpot;
    let delta = 1e-6;
    let factor = free.contact_factor(delta, 1.0, 0.5);
    // Approaching (u_n < 0): damping adds repulsion.
    assert!(
        normal_force(&free, factor, delta, -1.0, 1.0)
            > normal_force(&free, factor, delta, 0.0, 1.0)
    );
    // Separating fast at tiny overlap: k δ = 1 < γ m u_n = 60, the raw force is attractive.
    assert!(normal_force(&free, factor, delta, 1.0, 1.0) < 0.0);
    assert_eq!(normal_force(&clamped, factor, delta, 1.0, 1.0), 0.0);
}

#[test]
fn tangential_spring_sticks_below_the_coulomb_limit() {
    let law = paper_pair_laws(false).spring_dashpot;
    let out = tangential_force(&law, 0.01, 0.0, 1e-3, 0.5, 10.0, DT);
    assert!(!out.sliding);
    assert_relative_eq!(out.shear_displacement, 1e-3 * DT, max_relative = 1e-15);
    assert_relative_eq!(
        out.force,
        -0.01 * law.tangential_stiffness * 1e-3 * DT,
        max_relative = 1e-15
    );
}

#[test]
fn tangential_force_is_truncated_at_mu_times_the_whole_normal_force() {
    let law = wall_law(false).spring_dashpot;
    let f_n = -2.0; // an attractive normal force still limits friction by |F_n|
    let out = tangential_force(&law, 0.01, 1.0, 0.5, 1.0, f_n, DT);
    assert!(out.sliding);
    assert_relative_eq!(out.force.abs(), law.friction * 2.0, max_relative = 1e-15);
    assert!(
        out.force < 0.0,
        "a positive shear displacement pulls back along −t"
    );
}

#[test]
fn friction_torque_opposes_the_spin_of_a_disk_rubbing_a_resting_one() {
    let laws = paper_pair_laws(false);
    let pair = PairKinematics {
        separation: Vec2::new(0.999, 0.0),
        relative_velocity: Vec2::zeros(),
        spin_i: 2.0,
        spin_j: 0.0,
        diameter_i: 1.0,
        diameter_j: 1.0,
        effective_mass: 0.5,
    };
    let out = pair_interaction(&laws, &pair, PairHistory::default(), DT);
    assert!(out.in_contact);
    assert!(
        out.torque_i < 0.0,
        "torque {} must brake ω_i = 2",
        out.torque_i
    );
    assert_eq!(
        out.torque_i, out.torque_j,
        "equal disks get the same torque, same sign"
    );
    assert!(out.force_on_i.x > 0.0, "overlapping disks repel");
}

#[test]
fn separated_dry_pair_feels_nothing_and_forgets_its_shear() {
    let laws = paper_pair_laws(false);
    let pair = PairKinematics {
        separation: Vec2::new(0.0, 1.05),
        relative_velocity: Vec2::new(1.0, 0.0),
        spin_i: 0.0,
        spin_j: 0.0,
        diameter_i: 1.0,
        diameter_j: 1.0,
        effective_mass: 0.5,
    };
    let history = PairHistory {
        shear_displacement: 1e-4,
        bridge: false,
        contact: true,
    };
    let out = pair_interaction(&laws, &pair, history, DT);
    assert_eq!(out.force_on_i.norm(), 0.0);
    assert!(out.history.is_empty());
}

#[test]
fn bridge_forms_only_at_contact_holds_until_the_critical_gap_then_stays_broken() {
    let law = BridgeLaw {
        strength: 10.0,
        rupture_distance: 0.1,
        friction_load: FrictionLoad::Elastic,
    };
    // Approach inside r_crit without having touched: nothing.
    let b = bridge_force(&law, 0.05, false);
    assert!(!b.bridge && b.attraction == 0.0);
    // Contact forms the bridge.
    let b = bridge_force(&law, -1e-4, b.bridge);
    assert!(b.bridge && b.attraction == 10.0);
    // Separated but within r_crit: still pulling with C.
    let b = bridge_force(&law, 0.099, b.bridge);
    assert!(b.bridge && b.attraction == 10.0);
    // Beyond r_crit: ruptured.
    let b = bridge_force(&law, 0.1001, b.bridge);
    assert!(!b.bridge && b.attraction == 0.0);
    // Coming back inside r_crit does not re-form it.
    let b = bridge_force(&law, 0.05, b.bridge);
    assert!(!b.bridge);
}

#[test]
fn live_bridge_pulls_a_separated_pair_together_along_the_line_of_centres() {
    let laws = paper_pair_laws(true);
    let pair = PairKinematics {
        separation: Vec2::new(0.0, 1.05),
        relative_velocity: Vec2::zeros(),
        spin_i: 0.0,
        spin_j: 0.0,
        diameter_i: 1.0,
        diameter_j: 1.0,
        effective_mass: 0.5,
    };
    let live = PairHistory {
        shear_displacement: 0.0,
        bridge: true,
        contact: false,
    };
    let out = pair_interaction(&laws, &pair, live, DT);
    assert_relative_eq!(out.force_on_i.y, -10.0, max_relative = 1e-15);
    assert_eq!(out.force_on_i.x, 0.0);
    assert!(out.history.bridge);
    let fresh = pair_interaction(&laws, &pair, PairHistory::default(), DT);
    assert_eq!(
        fresh.force_on_i.norm(),
        0.0,
        "no bridge before the first contact"
    );
}

#[test]
fn wall_pushes_a_disk_back_towards_the_container_centre() {
    let disk = WallKinematics {
        position: Vec2::new(3.0, 11.7501),
        velocity: Vec2::new(0.0, 0.0),
        spin: 0.0,
        diameter: 1.0,
        mass: 1.0,
        container_centre: Vec2::new(3.0, 0.0),
        container_velocity: Vec2::zeros(),
        container_radius: 12.25,
    };
    let c = wall_contact(&wall_law(false), &disk, 0.0, DT).expect("touches the wall");
    assert_relative_eq!(c.overlap, 1e-4, max_relative = 1e-9);
    assert!(c.force.y < 0.0 && c.force.x.abs() < 1e-12);
    let inside = WallKinematics {
        position: Vec2::new(3.0, 11.0),
        ..disk
    };
    assert!(wall_contact(&wall_law(false), &inside, 0.0, DT).is_none());
}

#[test]
fn moving_wall_drags_a_touching_disk_along_with_it() {
    // Container moving in +x; disk pressed against its top: friction pulls the disk in +x.
    let disk = WallKinematics {
        position: Vec2::new(0.0, 11.7501),
        velocity: Vec2::zeros(),
        spin: 0.0,
        diameter: 1.0,
        mass: 1.0,
        container_centre: Vec2::zeros(),
        container_velocity: Vec2::new(1.0, 0.0),
        container_radius: 12.25,
    };
    let c = wall_contact(&wall_law(false), &disk, 0.0, DT).unwrap();
    assert!(c.force.x > 0.0, "force {:?}", c.force);
}

#[test]
fn bottom_drag_pulls_towards_the_bottoms_velocity() {
    let f = bottom_drag(0.1, 2.0, Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0));
    assert_relative_eq!(f, Vec2::new(-0.2, 0.2), max_relative = 1e-15);
}

fn kinematics() -> impl Strategy<Value = PairKinematics> {
    (
        0.0f64..std::f64::consts::TAU,
        0.95f64..1.0,
        -3.0f64..3.0,
        -3.0f64..3.0,
        -5.0f64..5.0,
        -5.0f64..5.0,
    )
        .prop_map(|(angle, r, vx, vy, wi, wj)| PairKinematics {
            separation: Vec2::new(r * libm::cos(angle), r * libm::sin(angle)),
            relative_velocity: Vec2::new(vx, vy),
            spin_i: wi,
            spin_j: wj,
            diameter_i: 1.0,
            diameter_j: 1.0,
            effective_mass: 0.5,
        })
}

proptest! {
    #[test]
    fn pair_forces_obey_newtons_third_law(pair in kinematics(), shear in -1e-3f64..1e-3, wet: bool) {
        let laws = paper_pair_laws(wet);
        let history = PairHistory {
            shear_displacement: shear,
            bridge: wet,
            contact: true,
        };
        let ij = pair_interaction(&laws, &pair, history, DT);
        let swapped = PairKinematics {
            separation: -pair.separation,
            relative_velocity: -pair.relative_velocity,
            spin_i: pair.spin_j,
            spin_j: pair.spin_i,
            diameter_i: pair.diameter_j,
            diameter_j: pair.diameter_i,
            effective_mass: pair.effective_mass,
        };
        let ji = pair_interaction(&laws, &swapped, history, DT);
        prop_assert!((ij.force_on_i + ji.force_on_i).norm() <= 1e-12 * ij.force_on_i.norm().max(1.0));
        prop_assert!((ij.torque_i - ji.torque_j).abs() <= 1e-12 * ij.torque_i.abs().max(1.0));
        prop_assert_eq!(ij.history.bridge, ji.history.bridge);
    }

    #[test]
    fn friction_never_exceeds_mu_times_the_normal_force(
        factor in 0.0f64..0.2,
        shear in -1e-2f64..1e-2,
        slip in -10.0f64..10.0,
        f_n in -50.0f64..500.0,
        wall: bool,
    ) {
        let law = if wall { wall_law(false) } else { paper_pair_laws(false) }.spring_dashpot;
        let m_eff = if wall { 1.0 } else { 0.5 };
        let out = tangential_force(&law, factor, shear, slip, m_eff, f_n, DT);
        let limit = law.friction * f_n.abs();
        prop_assert!(out.force.abs() <= limit * (1.0 + 1e-12), "|F_t| = {} > μ|F_n| = {}", out.force.abs(), limit);
        if out.sliding && factor > 0.0 {
            // The rescaled shear reproduces exactly the truncated force through the law.
            let again = factor * (-law.tangential_stiffness * out.shear_displacement
                - law.tangential_damping * m_eff * slip);
            prop_assert!((again - out.force).abs() <= 1e-9 * limit.max(1e-12));
        }
    }
}
