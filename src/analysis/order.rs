//! Local bond order: the per-disk q6 of the paper's appendix, read in the plane.
//!
//! With the polar angle of every bond at `θ = π/2` (the paper's "θ = 0" would give
//! `q6 = 1` for any structure) only even `m` survive, and with
//! `ψ_m = (1/N_b) Σ_j exp(i m φ_ij)`
//! `q6 = sqrt((100 + 210|ψ_2|² + 252|ψ_4|² + 462|ψ_6|²) / 1024)` (docs/VALIDATION.md §6).
//! The powers `exp(i m φ)` come from the bond's unit vector by complex multiplication, so
//! no transcendental function is needed.

use crate::config::Order;
use crate::engine::neighbors::CellGrid;
use crate::Vec2;
use nalgebra::Complex;
use serde::{Deserialize, Serialize};

/// Local structure of a disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OrderClass {
    Hexagonal,
    Square,
    Disordered,
}

impl OrderClass {
    pub fn name(self) -> &'static str {
        match self {
            OrderClass::Hexagonal => "hexagonal",
            OrderClass::Square => "square",
            OrderClass::Disordered => "disordered",
        }
    }
}

/// q6, neighbour count and class of one disk.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DiskOrder {
    pub q6: f64,
    pub neighbors: usize,
    pub class: OrderClass,
}

/// Fractions of hexagonal and square disks, `N_hex/N` and `N_sq/N`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrderFractions {
    pub hexagonal: f64,
    pub square: f64,
}

/// q6 of a disk from the sums `S_m = Σ_j exp(i m φ_j)` for m = 2, 4, 6 over its `N_b` bonds.
fn q6_from_sums(sums: [Complex<f64>; 3], bonds: usize) -> f64 {
    if bonds == 0 {
        return 0.0;
    }
    let n = bonds as f64;
    let psi_sq = |s: Complex<f64>| s.norm_sqr() / (n * n);
    ((100.0 + 210.0 * psi_sq(sums[0]) + 252.0 * psi_sq(sums[1]) + 462.0 * psi_sq(sums[2])) / 1024.0)
        .sqrt()
}

/// `[z², z⁴, z⁶]` for the unit bond `z = exp(iφ)`.
#[inline]
fn even_powers(bond: Vec2) -> [Complex<f64>; 3] {
    let z = Complex::new(bond.x, bond.y) / bond.norm();
    let z2 = z * z;
    let z4 = z2 * z2;
    [z2, z4, z4 * z2]
}

/// q6 of a centre with the given bond vectors (any lengths, none zero).
///
/// ```
/// use swirl::Vec2;
/// // Four bonds at right angles: the square value sqrt(352/1024).
/// let square = [Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0), Vec2::new(-1.0, 0.0), Vec2::new(0.0, -1.0)];
/// assert!((swirl::analysis::order::q6_of_bonds(&square) - (352.0f64 / 1024.0).sqrt()).abs() < 1e-12);
/// ```
pub fn q6_of_bonds(bonds: &[Vec2]) -> f64 {
    let mut sums = [Complex::new(0.0, 0.0); 3];
    for &b in bonds {
        for (s, p) in sums.iter_mut().zip(even_powers(b)) {
            *s += p;
        }
    }
    q6_from_sums(sums, bonds.len())
}

/// The classification rule: windows around the hexagonal and square q6 values, a minimum
/// neighbour count for both classes, and the neighbour counts each class needs
/// (`hexagonal_min_neighbors`, `square_exactly_four`).
pub fn classify(q6: f64, neighbors: usize, rule: &Order) -> OrderClass {
    let hexagonal_count = neighbors >= rule.hexagonal_min_neighbors;
    let square_count = !rule.square_exactly_four || neighbors == 4;
    if neighbors < rule.min_neighbors {
        OrderClass::Disordered
    } else if (q6 - rule.hexagonal_q6).abs() <= rule.window {
        if hexagonal_count {
            OrderClass::Hexagonal
        } else {
            OrderClass::Disordered
        }
    } else if (q6 - rule.square_q6).abs() <= rule.window && square_count {
        OrderClass::Square
    } else {
        OrderClass::Disordered
    }
}

/// The rule in words: `hexagonal |q6 − 0.7408| ≤ 0.03 with ≥ 6 neighbours, square
/// |q6 − 0.5863| ≤ 0.03 with exactly 4, neighbours within 1.2 σ, at least 3`.
pub fn describe_rule(rule: &Order) -> String {
    let hexagonal = rule.hexagonal_min_neighbors.max(rule.min_neighbors);
    let square = if rule.square_exactly_four {
        "exactly 4".to_string()
    } else {
        format!("≥ {}", rule.min_neighbors)
    };
    format!(
        "hexagonal |q6 − {}| ≤ {} with ≥ {hexagonal} neighbours, square |q6 − {}| ≤ {} with \
         {square}, neighbours within {} σ",
        rule.hexagonal_q6, rule.window, rule.square_q6, rule.window, rule.cutoff
    )
}

/// Reusable q6 analysis of a configuration.
#[derive(Debug, Default, Clone)]
pub struct OrderAnalysis {
    grid: CellGrid,
    pairs: Vec<(u32, u32)>,
    sums: Vec<[Complex<f64>; 3]>,
    counts: Vec<usize>,
}

impl OrderAnalysis {
    /// q6, neighbour count and class of every disk; neighbours are the disks whose centres
    /// lie closer than `rule.cutoff`.
    pub fn analyze(&mut self, positions: &[Vec2], rule: &Order) -> Vec<DiskOrder> {
        let n = positions.len();
        self.grid
            .pairs_within(positions, rule.cutoff, &mut self.pairs);
        self.sums.clear();
        self.sums.resize(n, [Complex::new(0.0, 0.0); 3]);
        self.counts.clear();
        self.counts.resize(n, 0);
        for &(i, j) in &self.pairs {
            let (i, j) = (i as usize, j as usize);
            // Even powers are the same for the bond i→j and j→i.
            let powers = even_powers(positions[j] - positions[i]);
            for (k, power) in powers.into_iter().enumerate() {
                self.sums[i][k] += power;
                self.sums[j][k] += power;
            }
            self.counts[i] += 1;
            self.counts[j] += 1;
        }
        (0..n)
            .map(|i| {
                let q6 = q6_from_sums(self.sums[i], self.counts[i]);
                DiskOrder {
                    q6,
                    neighbors: self.counts[i],
                    class: classify(q6, self.counts[i], rule),
                }
            })
            .collect()
    }
}

/// Fractions of each ordered class among all disks.
pub fn fractions(orders: &[DiskOrder]) -> OrderFractions {
    let n = orders.len().max(1) as f64;
    let count = |c| orders.iter().filter(|o| o.class == c).count() as f64;
    OrderFractions {
        hexagonal: count(OrderClass::Hexagonal) / n,
        square: count(OrderClass::Square) / n,
    }
}
