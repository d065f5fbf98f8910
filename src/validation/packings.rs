//! Reference packings for judging the q6 classifier, none of them made by the engine's
//! dynamics: lattices with thermal noise, an equilibrium hard-disk fluid (Metropolis Monte
//! Carlo), a jammed bidisperse packing (FIRE energy minimisation) and the random gas of the
//! engine's initial condition. Every packing except the gas lies in a periodic box, and its
//! disks are classified with their periodic images (no edge effects).
//!
//! Lengths are in disk diameters σ = 1 (the mean diameter for the bidisperse packing).

use crate::analysis::order::{DiskOrder, OrderAnalysis};
use crate::config::Order;
use crate::Vec2;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Disks in a periodic rectangular box `[0, box.x) × [0, box.y)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicPacking {
    pub positions: Vec<Vec2>,
    pub diameters: Vec<f64>,
    pub size: Vec2,
}

impl PeriodicPacking {
    /// Area fraction `Σ π d²/4 / (L_x L_y)`.
    pub fn area_fraction(&self) -> f64 {
        self.diameters.iter().map(|d| PI * d * d / 4.0).sum::<f64>() / (self.size.x * self.size.y)
    }

    /// The minimum-image separation `b − a`.
    pub fn separation(&self, a: Vec2, b: Vec2) -> Vec2 {
        let mut d = b - a;
        d.x -= self.size.x * (d.x / self.size.x).round();
        d.y -= self.size.y * (d.y / self.size.y).round();
        d
    }

    /// Per-disk q6 and class of every disk, its neighbours taken across the periodic
    /// boundary: the box is tiled 3 × 3 and the centre copy's disks are reported.
    pub fn orders(&self, rule: &Order, analysis: &mut OrderAnalysis) -> Vec<DiskOrder> {
        let n = self.positions.len();
        let mut tiled = Vec::with_capacity(9 * n);
        // The centre copy first, so that its disks are the first n.
        for (i, j) in [
            (0, 0),
            (-1, -1),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ] {
            let shift = Vec2::new(i as f64 * self.size.x, j as f64 * self.size.y);
            tiled.extend(self.positions.iter().map(|p| p + shift));
        }
        let mut orders = analysis.analyze(&tiled, rule);
        orders.truncate(n);
        orders
    }
}

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.gen::<f64>(); // in (0, 1]
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// The two lattices of the classifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lattice {
    Hexagonal,
    Square,
}

/// A periodic lattice of touching disks (spacing σ), `cells` sites along each row and
/// `cells` rows (`cells` even, so that the hexagonal rows close), each site displaced by
/// independent Gaussian noise of standard deviation `noise` per coordinate.
pub fn noisy_lattice(
    lattice: Lattice,
    cells: usize,
    noise: f64,
    rng: &mut ChaCha8Rng,
) -> PeriodicPacking {
    assert!(
        cells.is_multiple_of(2),
        "the hexagonal rows need an even count"
    );
    let row_height = match lattice {
        Lattice::Hexagonal => 3f64.sqrt() / 2.0,
        Lattice::Square => 1.0,
    };
    let mut positions = Vec::with_capacity(cells * cells);
    for row in 0..cells {
        let offset = match lattice {
            Lattice::Hexagonal => 0.5 * (row % 2) as f64,
            Lattice::Square => 0.0,
        };
        for col in 0..cells {
            let site = Vec2::new(col as f64 + offset, row as f64 * row_height);
            let jitter = Vec2::new(noise * normal(rng), noise * normal(rng));
            positions.push(site + jitter);
        }
    }
    PeriodicPacking {
        diameters: vec![1.0; positions.len()],
        positions,
        size: Vec2::new(cells as f64, cells as f64 * row_height),
    }
}

/// Equilibrium hard disks (σ = 1) at area fraction `phi` in a periodic square box: `k × k`
/// disks start on a square lattice and make single-disk Metropolis moves (uniform in a square
/// of half-width `step`, refused on any overlap; Metropolis et al., J. Chem. Phys. 21:1087
/// (1953)). During the `burn_in` sweeps the step is adjusted towards an acceptance of one
/// half, then frozen; after them a configuration is kept every `spacing` sweeps until
/// `samples` are kept.
pub fn hard_disk_fluid(
    k: usize,
    phi: f64,
    burn_in: usize,
    samples: usize,
    spacing: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<PeriodicPacking> {
    let n = k * k;
    let side = (n as f64 * PI / 4.0 / phi).sqrt();
    let lattice_spacing = side / k as f64;
    assert!(
        lattice_spacing >= 1.0,
        "area fraction {phi} does not fit a square start"
    );
    let mut packing = PeriodicPacking {
        positions: (0..n)
            .map(|i| Vec2::new((i % k) as f64 + 0.5, (i / k) as f64 + 0.5) * lattice_spacing)
            .collect(),
        diameters: vec![1.0; n],
        size: Vec2::new(side, side),
    };
    let mut step = 0.5 * (lattice_spacing - 1.0).max(0.05);
    let mut kept = Vec::with_capacity(samples);
    let mut sweep = 0;
    while kept.len() < samples {
        let mut accepted = 0usize;
        for _ in 0..n {
            let i = rng.gen_range(0..n);
            let trial = packing.positions[i]
                + Vec2::new(rng.gen_range(-step..=step), rng.gen_range(-step..=step));
            let trial = Vec2::new(trial.x.rem_euclid(side), trial.y.rem_euclid(side));
            let free = (0..n).all(|j| {
                j == i
                    || packing
                        .separation(trial, packing.positions[j])
                        .norm_squared()
                        >= 1.0
            });
            if free {
                packing.positions[i] = trial;
                accepted += 1;
            }
        }
        sweep += 1;
        if sweep <= burn_in {
            let rate = accepted as f64 / n as f64;
            step *= if rate > 0.5 { 1.05 } else { 0.95 };
            step = step.min(0.5 * side);
        } else if (sweep - burn_in).is_multiple_of(spacing) {
            kept.push(packing.clone());
        }
    }
    kept
}

/// A jammed packing of `n` disks, half of diameter `1/1.2` and half `1.4/1.2` (the 1 : 1.4
/// mixture that does not crystallise, O'Hern et al., PRE 68:011306 (2003); mean diameter 1),
/// or all of diameter 1 with `bidisperse = false`: random positions in a periodic square box
/// at area fraction `phi` (above jamming, ≈ 0.84 for the mixture), relaxed to a minimum of
/// the harmonic overlap energy `Σ (1 − r/d_ij)²/2` by FIRE (Bitzek et al., PRL 97:170201
/// (2006)) until the largest force is below `1e-10`, or after `max_steps`.
pub fn jammed_packing(
    n: usize,
    phi: f64,
    bidisperse: bool,
    rng: &mut ChaCha8Rng,
) -> PeriodicPacking {
    let diameters: Vec<f64> = (0..n)
        .map(|i| match (bidisperse, i % 2) {
            (true, 0) => 1.0 / 1.2,
            (true, _) => 1.4 / 1.2,
            (false, _) => 1.0,
        })
        .collect();
    let area: f64 = diameters.iter().map(|d| PI * d * d / 4.0).sum();
    let side = (area / phi).sqrt();
    let mut packing = PeriodicPacking {
        positions: (0..n)
            .map(|_| Vec2::new(rng.gen_range(0.0..side), rng.gen_range(0.0..side)))
            .collect(),
        diameters,
        size: Vec2::new(side, side),
    };
    fire_minimise(&mut packing, 1e-10, 100_000);
    packing
}

/// Pairs that may overlap before any disk moves `skin/2`: centre distance below
/// `d_ij + skin`, by minimum image.
fn candidate_pairs(packing: &PeriodicPacking, skin: f64, pairs: &mut Vec<(usize, usize, f64)>) {
    pairs.clear();
    let n = packing.positions.len();
    for i in 0..n {
        for j in i + 1..n {
            let d = 0.5 * (packing.diameters[i] + packing.diameters[j]);
            let r = packing.separation(packing.positions[i], packing.positions[j]);
            if r.norm_squared() < (d + skin) * (d + skin) {
                pairs.push((i, j, d));
            }
        }
    }
}

/// Forces `−∇U` of the harmonic overlap energy over the candidate pairs, and the largest
/// force component.
fn overlap_forces(
    packing: &PeriodicPacking,
    pairs: &[(usize, usize, f64)],
    forces: &mut [Vec2],
) -> f64 {
    forces.iter_mut().for_each(|f| *f = Vec2::zeros());
    for &(i, j, d) in pairs {
        let r = packing.separation(packing.positions[i], packing.positions[j]);
        let dist = r.norm();
        if dist < d && dist > 0.0 {
            // U = (1 − r/d)²/2, so |F| = (1 − r/d)/d along the bond.
            let push = r * ((1.0 - dist / d) / d / dist);
            forces[i] -= push;
            forces[j] += push;
        }
    }
    forces
        .iter()
        .map(|f| f.x.abs().max(f.y.abs()))
        .fold(0.0, f64::max)
}

/// FIRE with the standard parameters of Bitzek et al. (2006), unit masses, a Verlet list
/// with skin 0.3 rebuilt whenever a disk has moved half of it.
fn fire_minimise(packing: &mut PeriodicPacking, force_tolerance: f64, max_steps: usize) {
    let n = packing.positions.len();
    let (dt_max, n_min, f_inc, f_dec, alpha_start, f_alpha) = (0.1, 5, 1.1, 0.5, 0.1, 0.99);
    let skin = 0.3;
    let mut dt = 0.01;
    let mut alpha = alpha_start;
    let mut since_negative = 0;
    let mut velocities = vec![Vec2::zeros(); n];
    let mut forces = vec![Vec2::zeros(); n];
    let mut pairs = Vec::new();
    let mut moved = vec![Vec2::zeros(); n];
    candidate_pairs(packing, skin, &mut pairs);
    overlap_forces(packing, &pairs, &mut forces);
    for _ in 0..max_steps {
        // Semi-implicit Euler step.
        let mut farthest: f64 = 0.0;
        for i in 0..n {
            velocities[i] += forces[i] * dt;
            let step = velocities[i] * dt;
            moved[i] += step;
            farthest = farthest.max(moved[i].norm_squared());
            let p = packing.positions[i] + step;
            packing.positions[i] = Vec2::new(
                p.x.rem_euclid(packing.size.x),
                p.y.rem_euclid(packing.size.y),
            );
        }
        if farthest > 0.25 * skin * skin {
            candidate_pairs(packing, skin, &mut pairs);
            moved.iter_mut().for_each(|m| *m = Vec2::zeros());
        }
        let largest = overlap_forces(packing, &pairs, &mut forces);
        if largest < force_tolerance {
            return;
        }
        let power: f64 = velocities.iter().zip(&forces).map(|(v, f)| v.dot(f)).sum();
        let v_norm = velocities
            .iter()
            .map(|v| v.norm_squared())
            .sum::<f64>()
            .sqrt();
        let f_norm = forces.iter().map(|f| f.norm_squared()).sum::<f64>().sqrt();
        for (v, f) in velocities.iter_mut().zip(&forces) {
            *v = *v * (1.0 - alpha) + *f * (alpha * v_norm / f_norm.max(f64::MIN_POSITIVE));
        }
        if power > 0.0 {
            since_negative += 1;
            if since_negative > n_min {
                dt = (dt * f_inc).min(dt_max);
                alpha *= f_alpha;
            }
        } else {
            since_negative = 0;
            dt *= f_dec;
            alpha = alpha_start;
            velocities.iter_mut().for_each(|v| *v = Vec2::zeros());
        }
    }
}

/// A hexagon-shaped crystallite of touching disks with its free surface: `shells` rings
/// around a centre disk, `1 + 3 shells (shells + 1)` disks, each displaced by Gaussian noise
/// of standard deviation `noise` per coordinate. The geometry of the swirled system's ordered
/// clusters, whose surface disks have 3 or 4 neighbours at lattice angles.
pub fn crystallite(shells: i32, noise: f64, rng: &mut ChaCha8Rng) -> Vec<Vec2> {
    let mut positions = Vec::new();
    for a in -shells..=shells {
        for b in -shells..=shells {
            if (a + b).abs() > shells {
                continue;
            }
            let site = Vec2::new(a as f64 + 0.5 * b as f64, b as f64 * 3f64.sqrt() / 2.0);
            positions.push(site + Vec2::new(noise * normal(rng), noise * normal(rng)));
        }
    }
    positions
}

/// A periodic polycrystal of touching hexagonal grains: `grains` centres placed uniformly in
/// a square box of side `side`, each grain the triangular lattice (spacing σ) at a random
/// orientation and offset inside its Voronoi cell (minimum image), and a disk closer than
/// 0.9σ to one already kept removed (the grain boundaries). Returns the packing and the grain
/// of every disk. The grain boundaries of the paper's wet snapshots at P = 95 are what it
/// stands for.
pub fn polycrystal(
    side: f64,
    grains: usize,
    rng: &mut ChaCha8Rng,
) -> (PeriodicPacking, Vec<usize>) {
    let size = Vec2::new(side, side);
    let box_of = PeriodicPacking {
        positions: Vec::new(),
        diameters: Vec::new(),
        size,
    };
    let centres: Vec<Vec2> = (0..grains)
        .map(|_| Vec2::new(rng.gen::<f64>() * side, rng.gen::<f64>() * side))
        .collect();
    let nearest = |p: Vec2| {
        (0..grains)
            .min_by(|&a, &b| {
                let da = box_of.separation(centres[a], p).norm();
                let db = box_of.separation(centres[b], p).norm();
                da.total_cmp(&db)
            })
            .expect("at least one grain")
    };
    let (mut positions, mut grain_of) = (Vec::new(), Vec::new());
    let reach = (side / 2.0 / (3f64.sqrt() / 2.0)).ceil() as i32 + 2;
    for (g, &c) in centres.iter().enumerate() {
        let angle: f64 = rng.gen::<f64>() * PI / 3.0;
        let (s, co) = angle.sin_cos();
        let offset = Vec2::new(rng.gen::<f64>(), rng.gen::<f64>());
        for a in -2 * reach..=2 * reach {
            for b in -reach..=reach {
                let local =
                    Vec2::new(a as f64 + 0.5 * b as f64, b as f64 * 3f64.sqrt() / 2.0) + offset;
                let rotated = Vec2::new(co * local.x - s * local.y, s * local.x + co * local.y);
                if rotated.x.abs() >= side / 2.0 || rotated.y.abs() >= side / 2.0 {
                    continue;
                }
                let p = c + rotated;
                if nearest(p) != g {
                    continue;
                }
                let wrapped = Vec2::new(p.x.rem_euclid(side), p.y.rem_euclid(side));
                let clear = positions
                    .iter()
                    .all(|&q| box_of.separation(q, wrapped).norm() >= 0.9);
                if clear {
                    positions.push(wrapped);
                    grain_of.push(g);
                }
            }
        }
    }
    let packing = PeriodicPacking {
        diameters: vec![1.0; positions.len()],
        positions,
        size,
    };
    (packing, grain_of)
}

/// The same packing with every disk displaced by independent Gaussian noise of standard
/// deviation `noise` per coordinate (one "instant" of disks vibrating about fixed sites).
pub fn jittered(packing: &PeriodicPacking, noise: f64, rng: &mut ChaCha8Rng) -> PeriodicPacking {
    PeriodicPacking {
        positions: packing
            .positions
            .iter()
            .map(|&p| p + Vec2::new(noise * normal(rng), noise * normal(rng)))
            .collect(),
        ..packing.clone()
    }
}
