//! The fast pair pass (`src/engine/forces/pair_pass.rs`) is the scalar pair law, bit for bit: lane by lane
//! against `pair_interaction`, and as a whole pass against the plain loop over the list.

use proptest::prelude::*;
use swirl::config::{Config, NormalLaw};
use swirl::engine::contact::*;
use swirl::engine::forces::pair_pass::{evaluate_one, PairPass};
use swirl::engine::history::PairEntry;
use swirl::engine::state::Disks;
use swirl::engine::stats::StepStats;
use swirl::Vec2;

const DT: f64 = 4.443882e-5;

fn laws(hertz: bool, clamp: bool, wet: bool) -> ContactModel {
    let mut c = Config::default();
    c.contact.normal_law = if hertz {
        NormalLaw::Hertz
    } else {
        NormalLaw::Linear
    };
    c.contact.clamp_normal = clamp;
    c.particle.tangential_damping = 30.0; // exercise the tangential dashpot too
    c.capillary.wet = wet;
    c.pair_model()
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

fn pair_strategy() -> impl Strategy<Value = (PairKinematics, PairHistory)> {
    (
        0.0..std::f64::consts::TAU,
        // surface gap from deep overlap to beyond the bridge range
        -0.05..0.15f64,
        (-3.0..3.0f64, -3.0..3.0f64),
        (-20.0..20.0f64, -20.0..20.0f64),
        (0.8..1.2f64, 0.8..1.2f64),
        // shear before: often exactly zero (a fresh contact), else anything up to sliding
        prop_oneof![Just(0.0), -2e-3..2e-3f64],
        any::<bool>(),
    )
        .prop_map(|(angle, gap, v, w, (di, dj), shear, bridge)| {
            let r = 0.5 * (di + dj) + gap;
            let pair = PairKinematics {
                separation: Vec2::new(r * angle.cos(), r * angle.sin()),
                relative_velocity: Vec2::new(v.0, v.1),
                spin_i: w.0,
                spin_j: w.1,
                diameter_i: di,
                diameter_j: dj,
                effective_mass: 0.5,
            };
            let history = PairHistory {
                shear_displacement: shear,
                bridge,
                contact: false,
            };
            (pair, history)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]
    #[test]
    fn one_lane_equals_the_scalar_law(
        (pair, history) in pair_strategy(),
        hertz in any::<bool>(),
        clamp in any::<bool>(),
        wet in any::<bool>(),
    ) {
        let laws = laws(hertz, clamp, wet);
        let expected = pair_interaction(&laws, &pair, history, DT);
        let (force, ti, tj, h, overlap, contact) = evaluate_one(&laws, &pair, history, DT);
        prop_assert!(same(force.x, expected.force_on_i.x) && same(force.y, expected.force_on_i.y),
            "force {force:?} vs {:?}", expected.force_on_i);
        prop_assert!(same(ti, expected.torque_i) && same(tj, expected.torque_j));
        prop_assert!(same(h.shear_displacement, expected.history.shear_displacement));
        prop_assert_eq!(h.bridge, expected.history.bridge);
        prop_assert!(same(overlap, expected.overlap));
        prop_assert_eq!(contact, expected.in_contact);
    }
}

/// The plain loop the pass replaces: every candidate in key order through the scalar law.
fn reference_pass(
    laws: &ContactModel,
    entries: &mut [PairEntry],
    disks: &mut Disks,
    dt: f64,
) -> StepStats {
    let mut stats = StepStats::default();
    let d = disks;
    for entry in entries.iter_mut() {
        let (i, j) = (entry.lo as usize, entry.hi as usize);
        let separation = d.position[i] - d.position[j];
        let contact_distance = 0.5 * (d.diameter[i] + d.diameter[j]);
        let limit = contact_distance + laws.reach();
        if separation.norm_squared() > limit * limit {
            stats.contacts_broken += usize::from(entry.history.contact);
            stats.bridges_ruptured += usize::from(entry.history.bridge);
            entry.history = PairHistory::default();
            continue;
        }
        let pair = PairKinematics {
            separation,
            relative_velocity: d.velocity[i] - d.velocity[j],
            spin_i: d.spin[i],
            spin_j: d.spin[j],
            diameter_i: d.diameter[i],
            diameter_j: d.diameter[j],
            effective_mass: d.mass[i] * d.mass[j] / (d.mass[i] + d.mass[j]),
        };
        let out = pair_interaction(laws, &pair, entry.history, dt);
        d.force[i] += out.force_on_i;
        d.force[j] -= out.force_on_i;
        d.torque[i] += out.torque_i;
        d.torque[j] += out.torque_j;
        if out.in_contact {
            stats.contacts += 1;
            stats.max_pair_overlap = stats.max_pair_overlap.max(out.overlap / contact_distance);
        }
        stats.sliding += usize::from(out.sliding);
        let (before, after) = (entry.history, out.history);
        stats.contacts_made += usize::from(after.contact && !before.contact);
        stats.contacts_broken += usize::from(!after.contact && before.contact);
        stats.bridges += usize::from(after.bridge);
        stats.bridges_formed += usize::from(after.bridge && !before.bridge);
        stats.bridges_ruptured += usize::from(!after.bridge && before.bridge);
        entry.history = out.history;
    }
    stats
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// A jammed random packing of 20 to 300 disks with random velocities, spins and
    /// histories: many groups of lanes and a partial last one, pairs in and out of reach,
    /// every alternative of the law, disks of one size or of several.
    #[test]
    fn whole_pass_equals_the_plain_loop(
        seed_positions in prop::collection::vec((0.0..14.0f64, 0.0..14.0f64), 20..300),
        seed_motion in prop::collection::vec((-2.0..2.0f64, -2.0..2.0f64, -5.0..5.0f64), 300),
        shear in prop::collection::vec(prop_oneof![Just(0.0), -1e-3..1e-3f64], 3000),
        bridge in prop::collection::vec(any::<bool>(), 3000),
        contact in prop::collection::vec(any::<bool>(), 3000),
        hertz in any::<bool>(),
        clamp in any::<bool>(),
        wet in any::<bool>(),
        alike in any::<bool>(),
    ) {
        let laws = laws(hertz, clamp, wet);
        let positions: Vec<Vec2> = seed_positions.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let n = positions.len();
        let mut disks = Disks::at_rest(positions, 1.0, 1.0);
        for (i, motion) in seed_motion.iter().take(n).enumerate() {
            disks.velocity[i] = Vec2::new(motion.0, motion.1);
            disks.spin[i] = motion.2;
            // Disks of several sizes and masses, or all alike (the pass then splats the
            // sizes and the effective mass instead of gathering them).
            if !alike {
                disks.diameter[i] = 0.9 + 0.2 * (i % 3) as f64 / 2.0;
                disks.mass[i] = 1.0 + 0.5 * (i % 2) as f64;
            }
        }
        let pairs = swirl::engine::neighbors::pairs_within_brute_force(&disks.position, 1.3 + laws.reach());
        let mut entries: Vec<PairEntry> = pairs
            .iter()
            .enumerate()
            .map(|(k, &(lo, hi))| PairEntry {
                lo,
                hi,
                history: PairHistory {
                    shear_displacement: shear[k % shear.len()],
                    bridge: bridge[k % bridge.len()],
                    contact: contact[k % contact.len()],
                },
            })
            .collect();
        let mut pass = PairPass::default();
        pass.rebuild(&entries, &disks, laws.reach());

        let mut expected_entries = entries.clone();
        let mut expected_disks = disks.clone();
        let expected = reference_pass(&laws, &mut expected_entries, &mut expected_disks, DT);

        let mut stats = StepStats::default();
        pass.run(&laws, &mut entries, &mut disks, DT, true, &mut stats);
        prop_assert_eq!(stats, expected);
        for i in 0..n {
            prop_assert!(same(disks.force[i].x, expected_disks.force[i].x), "disk {i}");
            prop_assert!(same(disks.force[i].y, expected_disks.force[i].y), "disk {i}");
            prop_assert!(same(disks.torque[i], expected_disks.torque[i]), "disk {i}");
        }
        for (a, b) in entries.iter().zip(&expected_entries) {
            prop_assert!(same(a.history.shear_displacement, b.history.shear_displacement));
            prop_assert_eq!(a.history.bridge, b.history.bridge);
            prop_assert_eq!(a.history.contact, b.history.contact);
        }
    }
}
