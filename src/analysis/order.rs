//! Local bond order: the per-disk q6 of the paper's appendix, read in the plane.
//!
//! With the polar angle of every bond at `θ = π/2` (the paper's "θ = 0" would give
//! `q6 = 1` for any structure) only even `m` survive, and with
//! `ψ_m = (1/N_b) Σ_j exp(i m φ_ij)`
//! `q6 = sqrt((100 + 210|ψ_2|² + 252|ψ_4|² + 462|ψ_6|²) / 1024)` (docs/VALIDATION.md §6).
//! The powers `exp(i m φ)` come from the bond's unit vector by complex multiplication, so
//! no transcendental function is needed.

use crate::config::{Order, Scheme};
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

/// q6, neighbour count, symmetry and class of one disk.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DiskOrder {
    pub q6: f64,
    pub neighbors: usize,
    /// `|ψ_6| ≥ |ψ_4|`: the bonds have more six-fold than four-fold symmetry (what the
    /// two-stage reading asks of a crystalline disk).
    pub hexagonal_symmetry: bool,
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

/// The local order of one disk as a rule reads it: q6, neighbour count, and whether its
/// bonds are more six-fold than four-fold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bonds {
    pub q6: f64,
    pub neighbors: usize,
    pub hexagonal_symmetry: bool,
}

/// The q6 cells of the nearest-value reading: square from `square_low` to `split`,
/// hexagonal from `split` to `hexagonal_high`; the chain value 1 owns the rest above, and
/// below `square_low` (as far below the square value as `split` is above it) is disordered.
pub fn nearest_cells(rule: &Order) -> (f64, f64, f64) {
    let (s, h) = (rule.square_q6, rule.hexagonal_q6);
    let split = 0.5 * (s + h);
    (s - (split - s), split, 0.5 * (h + 1.0))
}

/// The q6 values at which a rule's reading of an instantaneous sample changes class (the
/// scheme's boundaries; neighbour conditions aside).
pub fn q6_boundaries(rule: &Order) -> Vec<f64> {
    let (h, s, w) = (rule.hexagonal_q6, rule.square_q6, rule.window);
    match rule.scheme {
        Scheme::Windows | Scheme::TwoStage | Scheme::TimeAveraged => {
            vec![s - w, s + w, h - w, h + w]
        }
        Scheme::Nearest => {
            let (low, split, high) = nearest_cells(rule);
            vec![low, split, high]
        }
    }
}

/// The class a rule gives one disk at one sample (a time-averaged rule reads the sample by
/// its windows; the averaging is done over a whole record, `analysis::record`). The neighbour
/// conditions (`min_neighbors`, `hexagonal_min_neighbors`, `square_exactly_four`) apply to
/// every scheme: a disk whose q6 says hexagonal or square but whose count does not is
/// disordered.
pub fn classify(disk: Bonds, rule: &Order) -> OrderClass {
    use OrderClass::{Disordered, Hexagonal, Square};
    let n = disk.neighbors;
    if n < rule.min_neighbors {
        return Disordered;
    }
    let within = |centre: f64| (disk.q6 - centre).abs() <= rule.window;
    let by_q6 = match rule.scheme {
        Scheme::Windows | Scheme::TimeAveraged => {
            if within(rule.hexagonal_q6) {
                Hexagonal
            } else if within(rule.square_q6) {
                Square
            } else {
                Disordered
            }
        }
        Scheme::Nearest => {
            let (low, split, high) = nearest_cells(rule);
            if disk.q6 >= split && disk.q6 < high {
                Hexagonal
            } else if disk.q6 >= low && disk.q6 < split {
                Square
            } else {
                Disordered
            }
        }
        Scheme::TwoStage => {
            if !(within(rule.hexagonal_q6) || within(rule.square_q6)) {
                Disordered
            } else if disk.hexagonal_symmetry {
                Hexagonal
            } else {
                Square
            }
        }
    };
    let admitted = match by_q6 {
        Hexagonal => n >= rule.hexagonal_min_neighbors,
        Square => !rule.square_exactly_four || n == 4,
        Disordered => true,
    };
    if admitted {
        by_q6
    } else {
        Disordered
    }
}

/// The readings of the paper's classification text, by name (docs/MODEL.md, "The readings
/// of the classification"); every one with cutoff 1.2 σ and `N_b ≥ 3`.
pub const READINGS: [&str; 5] = [
    "coordination",
    "q6-value",
    "nearest",
    "two-stage",
    "time-averaged",
];

/// The rule of a named reading.
pub fn reading(name: &str) -> Result<Order, String> {
    let coordination = Order::coordination();
    let q6_value = Order {
        hexagonal_min_neighbors: 3,
        square_exactly_four: false,
        ..coordination.clone()
    };
    Ok(match name {
        "coordination" => coordination,
        "q6-value" => q6_value,
        "nearest" => Order {
            scheme: Scheme::Nearest,
            ..q6_value
        },
        "two-stage" => Order {
            scheme: Scheme::TwoStage,
            ..q6_value
        },
        "time-averaged" => Order {
            scheme: Scheme::TimeAveraged,
            ..q6_value
        },
        other => {
            return Err(format!(
                "unknown reading {other:?}: one of {}",
                READINGS.join(", ")
            ))
        }
    })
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
    let neighbours = format!("neighbours within {} σ", rule.cutoff);
    match rule.scheme {
        Scheme::Windows => format!(
            "hexagonal |q6 − {}| ≤ {} with ≥ {hexagonal} neighbours, square |q6 − {}| ≤ {} \
             with {square}, {neighbours}",
            rule.hexagonal_q6, rule.window, rule.square_q6, rule.window
        ),
        Scheme::Nearest => {
            let (low, split, high) = nearest_cells(rule);
            format!(
                "the nearest reference value: hexagonal {split:.5} ≤ q6 < {high:.5} with ≥ \
                 {hexagonal} neighbours, square {low:.5} ≤ q6 < {split:.5} with {square}, \
                 {neighbours}"
            )
        }
        Scheme::TwoStage => format!(
            "crystalline |q6 − {}| ≤ {w} or |q6 − {}| ≤ {w}, then hexagonal where |ψ6| ≥ |ψ4| \
             (with ≥ {hexagonal} neighbours), square otherwise (with {square}), {neighbours}",
            rule.hexagonal_q6,
            rule.square_q6,
            w = rule.window
        ),
        Scheme::TimeAveraged => format!(
            "each disk's q6 averaged over the window's samples with ≥ {} neighbours: hexagonal \
             |q6 − {}| ≤ {} with ≥ {hexagonal} neighbours on average, square |q6 − {}| ≤ {} \
             with {square}, {neighbours}",
            rule.min_neighbors, rule.hexagonal_q6, rule.window, rule.square_q6, rule.window
        ),
    }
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
                let bonds = Bonds {
                    q6: q6_from_sums(self.sums[i], self.counts[i]),
                    neighbors: self.counts[i],
                    hexagonal_symmetry: self.sums[i][2].norm_sqr() >= self.sums[i][1].norm_sqr(),
                };
                DiskOrder {
                    q6: bonds.q6,
                    neighbors: bonds.neighbors,
                    hexagonal_symmetry: bonds.hexagonal_symmetry,
                    class: classify(bonds, rule),
                }
            })
            .collect()
    }
}

impl DiskOrder {
    pub fn bonds(&self) -> Bonds {
        Bonds {
            q6: self.q6,
            neighbors: self.neighbors,
            hexagonal_symmetry: self.hexagonal_symmetry,
        }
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
