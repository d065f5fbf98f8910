//! Case 8: the q6 bond order against an independent evaluation of the spherical harmonics.

use super::super::CaseReport;
use crate::analysis::order::{fractions, q6_of_bonds, OrderAnalysis};
use crate::config::{Config, Order};
use crate::protocol::init::random_positions;
use crate::Vec2;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Associated Legendre function `P_l^m(x)` (Condon–Shortley phase), by the standard upward
/// recurrence in l (Press et al., Numerical Recipes §6.7). Independent of the engine's
/// closed form, which never evaluates a Legendre function.
pub fn legendre(l: usize, m: usize, x: f64) -> f64 {
    let mut pmm = 1.0;
    if m > 0 {
        let somx2 = ((1.0 - x) * (1.0 + x)).sqrt();
        let mut fact = 1.0;
        for _ in 0..m {
            pmm *= -fact * somx2;
            fact += 2.0;
        }
    }
    if l == m {
        return pmm;
    }
    let mut pmmp1 = x * (2 * m + 1) as f64 * pmm;
    if l == m + 1 {
        return pmmp1;
    }
    let mut pll = 0.0;
    for ll in (m + 2)..=l {
        pll = (x * (2 * ll - 1) as f64 * pmmp1 - (ll + m - 1) as f64 * pmm) / (ll - m) as f64;
        pmm = pmmp1;
        pmmp1 = pll;
    }
    pll
}

fn factorial(n: usize) -> f64 {
    (1..=n).map(|k| k as f64).product()
}

/// Steinhardt's `q_l` of a set of bond vectors from the spherical harmonics
/// `Y_lm(θ, φ) = sqrt((2l+1)/(4π) (l−m)!/(l+m)!) P_l^m(cos θ) e^{imφ}`, all m from −l to l
/// (`|Y_{l,−m}| = |Y_lm|`), with every bond at polar angle `theta`, φ from atan2.
pub fn steinhardt_q(l: usize, bonds: &[Vec2], theta: f64) -> f64 {
    let n = bonds.len() as f64;
    let mut sum = 0.0;
    for m in 0..=l {
        let norm = ((2 * l + 1) as f64 / (4.0 * PI) * factorial(l - m) / factorial(l + m)).sqrt();
        let p = legendre(l, m, theta.cos());
        let (mut re, mut im) = (0.0, 0.0);
        for b in bonds {
            let phi = b.y.atan2(b.x);
            re += norm * p * (m as f64 * phi).cos();
            im += norm * p * (m as f64 * phi).sin();
        }
        let q_lm_sq = (re * re + im * im) / (n * n);
        sum += if m == 0 { q_lm_sq } else { 2.0 * q_lm_sq };
    }
    (4.0 * PI / (2 * l + 1) as f64 * sum).sqrt()
}

fn at_degrees(angles: &[f64]) -> Vec<Vec2> {
    angles
        .iter()
        .map(|a| Vec2::new(a.to_radians().cos(), a.to_radians().sin()))
        .collect()
}

fn lattice(hexagonal: bool, rows: usize, noise: f64, rng: &mut ChaCha8Rng) -> Vec<Vec2> {
    let mut p = Vec::new();
    for i in 0..rows {
        for j in 0..rows {
            let (x, y) = if hexagonal {
                (
                    j as f64 + 0.5 * (i % 2) as f64,
                    i as f64 * 3f64.sqrt() / 2.0,
                )
            } else {
                (j as f64, i as f64)
            };
            let jitter = Vec2::new(rng.gen_range(-noise..=noise), rng.gen_range(-noise..=noise));
            p.push(Vec2::new(x, y) + jitter);
        }
    }
    p
}

/// Indices of lattice sites at least two spacings from the edge of a `rows × rows` patch.
fn interior(rows: usize) -> Vec<usize> {
    (0..rows * rows)
        .filter(|k| {
            let (i, j) = (k / rows, k % rows);
            i >= 2 && j >= 2 && i + 2 < rows && j + 2 < rows
        })
        .collect()
}

pub fn run(report: &mut CaseReport) {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    // The engine's closed form against the independent harmonics, random bond sets.
    let mut worst: f64 = 0.0;
    let sets = 2000;
    for _ in 0..sets {
        let n = rng.gen_range(1..=9);
        let bonds: Vec<Vec2> = (0..n)
            .map(|_| {
                let a = rng.gen_range(0.0..2.0 * PI);
                Vec2::new(a.cos(), a.sin()) * rng.gen_range(0.9..1.2)
            })
            .collect();
        worst = worst.max((q6_of_bonds(&bonds) - steinhardt_q(6, &bonds, PI / 2.0)).abs());
    }
    report.check(
        format!("max |q6 closed form − q6 from Y_6m| over {sets} random bond sets"),
        0.0,
        worst,
        "machine",
    );
    // θ = 0, the paper's literal reading, gives 1 for every structure (docs/MODEL.md).
    let square = at_degrees(&[0.0, 90.0, 180.0, 270.0]);
    report.check(
        "q6 of the square star at polar angle θ = 0 (the paper's literal text)",
        1.0,
        steinhardt_q(6, &square, 0.0),
        "machine",
    );

    // The paper's table, quoted to four digits.
    let hexagon = at_degrees(&[0.0, 60.0, 120.0, 180.0, 240.0, 300.0]);
    report.check(
        "q6 of a chain (2 bonds at 180°), paper: 1",
        1.0,
        q6_of_bonds(&at_degrees(&[0.0, 180.0])),
        "quoted_4_digits",
    );
    report.check(
        "q6 of the square star, paper: 0.5863",
        0.5863,
        q6_of_bonds(&square),
        "quoted_4_digits",
    );
    report.check(
        "q6 of the hexagonal star, paper: 0.7408",
        0.7408,
        q6_of_bonds(&hexagon),
        "quoted_4_digits",
    );
    // Closed-form stars (docs/VALIDATION.md §6) and docs/MODEL.md's degenerate motifs.
    report.check(
        "q6 of the 3-bond star = sqrt(562/1024)",
        (562.0f64 / 1024.0).sqrt(),
        q6_of_bonds(&at_degrees(&[0.0, 120.0, 240.0])),
        "machine",
    );
    report.check(
        "q6 of the 5-bond star = 5/16",
        5.0 / 16.0,
        q6_of_bonds(&at_degrees(&[0.0, 72.0, 144.0, 216.0, 288.0])),
        "machine",
    );
    for (angles, value) in [
        (&[0.0, 90.0][..], 0.5863),
        (&[0.0, 60.0][..], 0.8134),
        (&[0.0, 120.0][..], 0.8134),
        (&[0.0, 60.0, 120.0][..], 0.7408),
        (&[0.0, 60.0, 120.0, 180.0][..], 0.7596),
        (&[0.0, 60.0, 120.0, 180.0, 240.0][..], 0.7529),
    ] {
        report.check(
            format!("q6 of bonds at {angles:?}° (docs/MODEL.md: {value})"),
            value,
            q6_of_bonds(&at_degrees(angles)),
            "quoted_4_digits",
        );
    }

    // Invariance of the per-disk q6 under rotation, translation and relabelling.
    let rule = Order::default();
    let mut analysis = OrderAnalysis::default();
    let mut worst: f64 = 0.0;
    let trials = 50;
    for t in 0..trials {
        let positions = lattice(t % 2 == 0, 8, 0.08, &mut rng);
        let before = analysis.analyze(&positions, &rule);
        let angle = rng.gen_range(0.0..2.0 * PI);
        let shift = Vec2::new(rng.gen_range(-50.0..50.0), rng.gen_range(-50.0..50.0));
        let rot = nalgebra::Rotation2::new(angle);
        let mut order: Vec<usize> = (0..positions.len()).collect();
        order.shuffle(&mut rng);
        let moved: Vec<Vec2> = order.iter().map(|&k| rot * positions[k] + shift).collect();
        let after = analysis.analyze(&moved, &rule);
        for (new_index, &old_index) in order.iter().enumerate() {
            worst = worst.max((after[new_index].q6 - before[old_index].q6).abs());
        }
    }
    report.check(
        format!("max per-disk |Δq6| under rotation + translation + relabelling, {trials} patches"),
        0.0,
        worst,
        "invariance",
    );

    // Classification of lattices, perfect and noisy, and of a random gas.
    for (hexagonal, noise) in [(true, 0.0), (false, 0.0), (true, 0.01), (false, 0.01)] {
        let rows = 12;
        let positions = lattice(hexagonal, rows, noise, &mut rng);
        let orders = analysis.analyze(&positions, &rule);
        let inner = interior(rows);
        let hits = inner
            .iter()
            .filter(|&&k| {
                let class = orders[k].class;
                if hexagonal {
                    class == crate::analysis::order::OrderClass::Hexagonal
                } else {
                    class == crate::analysis::order::OrderClass::Square
                }
            })
            .count();
        let kind = if hexagonal { "hexagonal" } else { "square" };
        report.check(
            format!("fraction of interior disks classified {kind}, lattice with noise ±{noise}σ"),
            1.0,
            hits as f64 / inner.len() as f64,
            "lattice_classification",
        );
    }
    let mut gas = Config::default();
    gas.system.disks = 180; // filling fraction 0.30
    gas.seed = 8;
    let positions = random_positions(&gas).expect("a gas at filling fraction 0.3 places");
    let f = fractions(&analysis.analyze(&positions, &rule));
    report.check(
        "f_hex of a random gas at filling fraction 0.30",
        0.0,
        f.hexagonal,
        "gas_hexagonal",
    );
}
