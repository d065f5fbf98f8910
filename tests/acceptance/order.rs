//! q6 values of docs/MODEL.md and docs/VALIDATION.md §6, and the classification rule.

use approx::assert_relative_eq;
use swirl::analysis::order::{
    classify, fractions, q6_of_bonds, reading, Bonds, OrderAnalysis, OrderClass,
};
use swirl::analysis::record::OrderRecord;
use swirl::config::Order;
use swirl::Vec2;

fn star(bonds: usize, first_angle_deg: f64) -> Vec<Vec2> {
    (0..bonds)
        .map(|k| {
            let a = (first_angle_deg + 360.0 * k as f64 / bonds as f64).to_radians();
            Vec2::new(libm::cos(a), libm::sin(a))
        })
        .collect()
}

fn at_degrees(angles: &[f64]) -> Vec<Vec2> {
    angles
        .iter()
        .map(|a| Vec2::new(libm::cos(a.to_radians()), libm::sin(a.to_radians())))
        .collect()
}

// Closed forms of docs/VALIDATION.md §6; tolerance 1e-12 (rounding of the bond angles).
const TOL: f64 = 1e-12;

#[test]
fn regular_stars_give_the_closed_form_q6() {
    let hex = (562.0f64 / 1024.0).sqrt();
    assert_relative_eq!(q6_of_bonds(&star(1, 17.0)), 1.0, max_relative = TOL);
    assert_relative_eq!(q6_of_bonds(&star(2, 17.0)), 1.0, max_relative = TOL);
    assert_relative_eq!(q6_of_bonds(&star(3, 17.0)), hex, max_relative = TOL);
    assert_relative_eq!(
        q6_of_bonds(&star(4, 17.0)),
        (352.0f64 / 1024.0).sqrt(),
        max_relative = TOL
    );
    assert_relative_eq!(q6_of_bonds(&star(5, 17.0)), 5.0 / 16.0, max_relative = TOL);
    assert_relative_eq!(q6_of_bonds(&star(6, 17.0)), hex, max_relative = TOL);
    assert_relative_eq!(q6_of_bonds(&star(7, 17.0)), 5.0 / 16.0, max_relative = TOL);
    assert_relative_eq!(q6_of_bonds(&star(8, 17.0)), 5.0 / 16.0, max_relative = TOL);
}

#[test]
fn degenerate_bond_sets_of_model_md() {
    // Two bonds at 90°, at 60° and 120°.
    assert_relative_eq!(
        q6_of_bonds(&at_degrees(&[0.0, 90.0])),
        0.5863,
        epsilon = 5e-5
    );
    assert_relative_eq!(
        q6_of_bonds(&at_degrees(&[0.0, 60.0])),
        0.8134,
        epsilon = 5e-5
    );
    assert_relative_eq!(
        q6_of_bonds(&at_degrees(&[0.0, 120.0])),
        0.8134,
        epsilon = 5e-5
    );
    // Three, four, five adjacent hexagon sites.
    assert_relative_eq!(
        q6_of_bonds(&at_degrees(&[0.0, 60.0, 120.0])),
        0.7408,
        epsilon = 5e-5
    );
    assert_relative_eq!(
        q6_of_bonds(&at_degrees(&[0.0, 60.0, 120.0, 180.0])),
        0.7596,
        epsilon = 5e-5
    );
    assert_relative_eq!(
        q6_of_bonds(&at_degrees(&[0.0, 60.0, 120.0, 180.0, 240.0])),
        0.7529,
        epsilon = 5e-5
    );
}

#[test]
fn q6_is_invariant_under_rotation_and_bond_length() {
    let bonds = at_degrees(&[3.0, 71.0, 130.0, 222.0]);
    let rotated: Vec<Vec2> = bonds
        .iter()
        .map(|b| {
            let (s, c) = libm::sincos(0.7);
            Vec2::new(c * b.x - s * b.y, s * b.x + c * b.y) * 1.13
        })
        .collect();
    assert_relative_eq!(
        q6_of_bonds(&bonds),
        q6_of_bonds(&rotated),
        max_relative = TOL
    );
}

#[test]
fn lattice_interiors_are_classified_hexagonal_and_square() {
    let rule = Order::default();
    // Triangular lattice, spacing 1.0: the centre has six neighbours within 1.2.
    let mut tri = Vec::new();
    for a in -3i32..=3 {
        for b in -3i32..=3 {
            tri.push(Vec2::new(
                a as f64 + 0.5 * b as f64,
                b as f64 * 3f64.sqrt() / 2.0,
            ));
        }
    }
    let orders = OrderAnalysis::default().analyze(&tri, &rule);
    let centre = tri.iter().position(|p| p.norm() < 1e-9).unwrap();
    assert_eq!(orders[centre].neighbors, 6);
    assert_eq!(orders[centre].class, OrderClass::Hexagonal);
    // Square lattice, spacing 1.0: diagonals at 1.414 lie outside the 1.2 cutoff.
    let mut sq = Vec::new();
    for a in -3i32..=3 {
        for b in -3i32..=3 {
            sq.push(Vec2::new(a as f64, b as f64));
        }
    }
    let orders = OrderAnalysis::default().analyze(&sq, &rule);
    let centre = sq.iter().position(|p| p.norm() < 1e-9).unwrap();
    assert_eq!(orders[centre].neighbors, 4);
    assert_eq!(orders[centre].class, OrderClass::Square);
    // Corner disks have two neighbours: disordered by the minimum neighbour count.
    let corner = sq.iter().position(|p| p.x == 3.0 && p.y == 3.0).unwrap();
    assert_eq!(orders[corner].class, OrderClass::Disordered);
    let f = fractions(&orders);
    assert!(f.square > 0.0 && f.hexagonal == 0.0);
}

/// The class of a disk with the given q6 and neighbour count, its bonds six-fold.
fn class_of(q6: f64, neighbors: usize, rule: &Order) -> OrderClass {
    classify(
        Bonds {
            q6,
            neighbors,
            hexagonal_symmetry: true,
        },
        rule,
    )
}

#[test]
fn classification_windows_and_neighbour_counts() {
    // The default rule (validation case 13): windows ±0.03, a hexagonal disk needs six
    // neighbours or more, a square one exactly four.
    let rule = Order::default();
    let w = rule.window;
    assert_eq!(
        (w, rule.hexagonal_min_neighbors, rule.square_exactly_four),
        (0.03, 6, true)
    );
    assert_eq!(
        class_of(0.7408 + w - 0.001, 6, &rule),
        OrderClass::Hexagonal
    );
    assert_eq!(
        class_of(0.7408 + w + 0.001, 6, &rule),
        OrderClass::Disordered
    );
    assert_eq!(class_of(0.5863 - w + 0.001, 4, &rule), OrderClass::Square);
    assert_eq!(
        class_of(0.5863 - w - 0.001, 4, &rule),
        OrderClass::Disordered
    );
    // The neighbour counts: a surface disk with three bonds at lattice angles (q6 = 0.7408
    // exactly) is not hexagonal; four bonds at 90° with a fifth neighbour are not square.
    assert_eq!(class_of(0.7408, 3, &rule), OrderClass::Disordered);
    assert_eq!(class_of(0.7408, 5, &rule), OrderClass::Disordered);
    assert_eq!(class_of(0.7408, 7, &rule), OrderClass::Hexagonal);
    assert_eq!(class_of(0.5863, 5, &rule), OrderClass::Disordered);
    assert_eq!(class_of(0.5863, 3, &rule), OrderClass::Disordered);
    // The earlier rule, N_b ≥ 3 for both: the same surface disk reads hexagonal.
    let earlier = Order {
        window: 0.07,
        hexagonal_min_neighbors: 3,
        square_exactly_four: false,
        ..Order::default()
    };
    assert_eq!(class_of(0.7408, 3, &earlier), OrderClass::Hexagonal);
    assert_eq!(class_of(0.5863, 5, &earlier), OrderClass::Square);
    // Between the windows, and below the minimum neighbour count.
    assert_eq!(class_of(0.6635, 6, &earlier), OrderClass::Disordered);
    assert_eq!(class_of(0.7408, 2, &earlier), OrderClass::Disordered);
    assert_eq!(class_of(0.3125, 8, &rule), OrderClass::Disordered);
}

/// The nearest reading's cells end half-way between the reference values (the square cell as
/// far below 0.5863 as above it); the two-stage reading takes the symmetry from ψ6 against ψ4
/// once q6 says crystalline.
#[test]
fn the_nearest_and_two_stage_readings_have_their_stated_boundaries() {
    let nearest = reading("nearest").unwrap();
    let split = 0.5 * (0.5863 + 0.7408);
    for (q6, class) in [
        (0.5863 - (split - 0.5863) - 1e-4, OrderClass::Disordered),
        (0.5863 - (split - 0.5863) + 1e-4, OrderClass::Square),
        (split - 1e-4, OrderClass::Square),
        (split + 1e-4, OrderClass::Hexagonal),
        (0.5 * (0.7408 + 1.0) - 1e-4, OrderClass::Hexagonal),
        (0.5 * (0.7408 + 1.0) + 1e-4, OrderClass::Disordered),
    ] {
        assert_eq!(class_of(q6, 5, &nearest), class, "q6 {q6}");
    }
    let two_stage = reading("two-stage").unwrap();
    let disk = |q6, hexagonal_symmetry| Bonds {
        q6,
        neighbors: 4,
        hexagonal_symmetry,
    };
    // A hexagonal-window q6 with four-fold bonds is square; a square-window q6 with six-fold
    // bonds is hexagonal; between the windows it is not crystalline.
    assert_eq!(
        classify(disk(0.7408, false), &two_stage),
        OrderClass::Square
    );
    assert_eq!(
        classify(disk(0.5863, true), &two_stage),
        OrderClass::Hexagonal
    );
    assert_eq!(
        classify(disk(0.66, true), &two_stage),
        OrderClass::Disordered
    );
    // Four bonds on adjacent hexagon sites (q6 = 0.7596): six-fold.
    let bonds: Vec<Vec2> = (0..4)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 3.0;
            Vec2::new(a.cos(), a.sin())
        })
        .collect();
    let mut positions = vec![Vec2::new(0.0, 0.0)];
    positions.extend(bonds.iter().copied());
    let orders = OrderAnalysis::default().analyze(&positions, &two_stage);
    assert!((orders[0].q6 - 0.7596).abs() < 1e-4);
    assert!(orders[0].hexagonal_symmetry);
    assert_eq!(orders[0].class, OrderClass::Hexagonal);
}

/// The time-averaged reading: a disk alternating between a perfect hexagonal star and a
/// perfect square star averages to the middle of the two values, which no window holds.
#[test]
fn the_time_averaged_reading_classifies_each_disks_mean() {
    let star = |k: usize| -> Vec<Vec2> {
        let mut p = vec![Vec2::new(0.0, 0.0)];
        p.extend((0..k).map(|j| {
            let a = j as f64 * 2.0 * std::f64::consts::PI / k as f64;
            Vec2::new(a.cos(), a.sin())
        }));
        // Pad to seven disks far away so that every frame has the same disks.
        while p.len() < 7 {
            p.push(Vec2::new(100.0 * p.len() as f64, 0.0));
        }
        p
    };
    let hexagonal: Vec<(u64, Vec<Vec2>)> = (1..=4).map(|s| (s, star(6))).collect();
    let alternating: Vec<(u64, Vec<Vec2>)> = (1..=4)
        .map(|s| (s, star(if s % 2 == 0 { 6 } else { 4 })))
        .collect();
    let rule = reading("time-averaged").unwrap();
    let classes = |frames: &[(u64, Vec<Vec2>)]| {
        OrderRecord::from_frames(frames, 1.2, 2)
            .unwrap()
            .time_averaged_classes(&rule)[0]
    };
    assert_eq!(classes(&hexagonal), OrderClass::Hexagonal);
    assert_eq!(classes(&alternating), OrderClass::Disordered);
}
