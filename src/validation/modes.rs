//! Normal modes of a prestressed frictional packing: the linearised many-body force
//! assembly, written here from the contact laws independently of the engine's force passes,
//! its mass-weighted dynamical matrix, and its eigenmodes (faer's self-adjoint solver).
//!
//! Coordinates are `x, y, θ` of every disk (`3N`). Around a static state with every
//! tangential spring at rest, a contact contributes three rank-one terms to the stiffness
//! matrix `K`, each `c g gᵀ` with a constraint vector `g`:
//!
//! - the normal spring, `c = dF_n/dδ` (`3/2 f k_n` for Hertz, `k_n` linear), `g·Δ = −Δδ`
//!   (`g = (n, 0, −n, 0)` for a pair, `(n, 0)` at the wall);
//! - the tangential spring, `c = f k_t`, `g·Δ = ξ` (`g = (t, −a_i, −t, −a_j)`, `(t, −a_i)`);
//! - the prestress, `c = −F_n/r` for a pair (a repulsive force turns away from a sideways
//!   displacement) and `+F_n/ρ` at the wall (its force turns towards the container's centre),
//!   `g = (t, 0, −t, 0)` and `(t, 0)`.
//!
//! with `n` from the partner to disk i, `t = ẑ × n`, arms `a = σ/2`, and `f` the Hertz factor.

use crate::config::Config;
use crate::engine::contact::pair::PairHistory;
use crate::engine::contact::{normal_force, normal_stiffness, SpringDashpot};
use crate::engine::history::PairEntry;
use crate::engine::state::{Disks, World};
use crate::engine::step::Stepper;
use crate::Vec2;
use faer::{Mat, Side};

/// One contact's part of the stiffness matrix: rank-one terms `coefficient · g gᵀ`, each
/// `g` given by its non-zero entries `(coordinate, value)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearContact {
    /// Disk i and, for a pair, disk j (i < j, the engine's `lo` and `hi`).
    pub disks: (usize, Option<usize>),
    /// `δ` at the static state.
    pub overlap: f64,
    /// `F_n` at the static state.
    pub normal_force: f64,
    pub normal: (f64, Vec<(usize, f64)>),
    pub tangential: (f64, Vec<(usize, f64)>),
    pub prestress: (f64, Vec<(usize, f64)>),
}

impl LinearContact {
    /// `ξ` of the tangential spring after the displacement `u` (linear order).
    pub fn shear(&self, u: &[f64]) -> f64 {
        self.tangential.1.iter().map(|&(k, g)| g * u[k]).sum()
    }

    /// `Δδ` after the displacement `u` (linear order).
    pub fn overlap_change(&self, u: &[f64]) -> f64 {
        -self.normal.1.iter().map(|&(k, g)| g * u[k]).sum::<f64>()
    }
}

/// Every touching contact of `world` (pairs by brute force, `i < j`, and the wall), with
/// the laws of `config`, linearised.
pub fn linear_contacts(world: &World, config: &Config) -> Vec<LinearContact> {
    let d = &world.disks;
    let pair = config.pair_model().spring_dashpot;
    let wall = config.wall_model().spring_dashpot;
    let centre = world.container.centre(world.time());
    let mut out = Vec::new();
    let terms = |law: &SpringDashpot, overlap: f64, diameter: f64, r_eff: f64| {
        let f = law.contact_factor(overlap, diameter, r_eff);
        let force = normal_force(law, f, overlap, 0.0, 1.0);
        let normal = normal_stiffness(law.law, law.normal_stiffness, f);
        (force, normal, f * law.tangential_stiffness)
    };
    for i in 0..d.len() {
        for j in i + 1..d.len() {
            let s = d.position[i] - d.position[j];
            let r = s.norm();
            let contact = 0.5 * (d.diameter[i] + d.diameter[j]);
            if r >= contact {
                continue;
            }
            let n = s / r;
            let t = Vec2::new(-n.y, n.x);
            let overlap = contact - r;
            let r_eff = 0.25 * d.diameter[i] * d.diameter[j] / contact;
            let (force, k_normal, k_tangential) = terms(&pair, overlap, contact, r_eff);
            let (a_i, a_j) = (0.5 * d.diameter[i], 0.5 * d.diameter[j]);
            let (xi, xj) = (3 * i, 3 * j);
            let along = |v: Vec2| vec![(xi, v.x), (xi + 1, v.y), (xj, -v.x), (xj + 1, -v.y)];
            let mut tangential = along(t);
            tangential.extend([(xi + 2, -a_i), (xj + 2, -a_j)]);
            out.push(LinearContact {
                disks: (i, Some(j)),
                overlap,
                normal_force: force,
                normal: (k_normal, along(n)),
                tangential: (k_tangential, tangential),
                prestress: (-force / r, along(t)),
            });
        }
        let s = d.position[i] - centre;
        let rho = s.norm();
        let overlap = rho + 0.5 * d.diameter[i] - world.container.radius;
        if overlap > 0.0 {
            let n = s / -rho;
            let t = Vec2::new(-n.y, n.x);
            let (force, k_normal, k_tangential) =
                terms(&wall, overlap, d.diameter[i], 0.5 * d.diameter[i]);
            let xi = 3 * i;
            out.push(LinearContact {
                disks: (i, None),
                overlap,
                normal_force: force,
                normal: (k_normal, vec![(xi, n.x), (xi + 1, n.y)]),
                tangential: (
                    k_tangential,
                    vec![(xi, t.x), (xi + 1, t.y), (xi + 2, -0.5 * d.diameter[i])],
                ),
                prestress: (force / rho, vec![(xi, t.x), (xi + 1, t.y)]),
            });
        }
    }
    out
}

/// The stiffness matrix `K` (`3N × 3N`) of `contacts`; `prestress = false` leaves out the
/// geometric terms (to show what they do).
pub fn stiffness_matrix(contacts: &[LinearContact], dofs: usize, prestress: bool) -> Mat<f64> {
    let mut k = Mat::<f64>::zeros(dofs, dofs);
    for c in contacts {
        let mut terms = vec![&c.normal, &c.tangential];
        if prestress {
            terms.push(&c.prestress);
        }
        for (coefficient, g) in terms {
            for &(a, ga) in g {
                for &(b, gb) in g {
                    k[(a, b)] += coefficient * ga * gb;
                }
            }
        }
    }
    k
}

/// The masses of the coordinates: `m, m, I = m σ²/8` per disk.
pub fn coordinate_masses(disks: &Disks) -> Vec<f64> {
    (0..disks.len())
        .flat_map(|i| [disks.mass[i], disks.mass[i], disks.inertia(i)])
        .collect()
}

/// Eigenvalues `λ = ω²` (ascending) and eigenvectors (columns) of the mass-weighted
/// dynamical matrix `D = M^(−1/2) K M^(−1/2)`.
pub fn normal_modes(k: &Mat<f64>, masses: &[f64]) -> (Vec<f64>, Mat<f64>) {
    let n = masses.len();
    let d = Mat::from_fn(n, n, |a, b| k[(a, b)] / (masses[a] * masses[b]).sqrt());
    let eigen = d
        .self_adjoint_eigen(Side::Lower)
        .expect("a symmetric real matrix has an eigendecomposition");
    let values = (0..n).map(|a| eigen.S()[a]).collect();
    (values, eigen.U().to_owned())
}

/// The seven-disk hexagonal flower pressed into a circular wall: one disk at the centre,
/// six around it at `r = σ − δ_p`, every pair contact at overlap `δ_p` and every wall
/// contact carrying twice the pair force (the balance of a ring disk: `F` from the centre,
/// `2 F cos 60°` from its two neighbours, outwards; `F_w` inwards), so the state is static
/// with every tangential spring at rest. The container is at rest (`A = 0`), and damping,
/// drag and the bridge are off. Returns the configuration and the world.
pub fn pressed_flower(base: &Config, pair_overlap: f64) -> (Config, World) {
    let mut config = base.clone();
    config.drive.amplitude = 0.0;
    config.bottom.damping = 0.0;
    config.capillary.wet = false;
    for c in [&mut config.particle, &mut config.wall] {
        c.normal_damping = 0.0;
        c.tangential_damping = 0.0;
    }
    let sigma = config.system.disk_diameter;
    let pair = config.pair_model().spring_dashpot;
    let wall = config.wall_model().spring_dashpot;
    let force = |law: &SpringDashpot, overlap: f64, r_eff: f64| {
        normal_force(
            law,
            law.contact_factor(overlap, sigma, r_eff),
            overlap,
            0.0,
            1.0,
        )
    };
    let target = 2.0 * force(&pair, pair_overlap, 0.25 * sigma);
    // F_w(δ_w) = 2 F_p by bisection: the wall force grows with the overlap.
    let (mut lo, mut hi) = (0.0, sigma);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if force(&wall, mid, 0.5 * sigma) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let wall_overlap = 0.5 * (lo + hi);
    let ring = sigma - pair_overlap;
    config.system.disks = 7;
    config.system.container_radius = ring + 0.5 * sigma - wall_overlap;
    let mut positions = vec![Vec2::zeros()];
    for k in 0..6 {
        let (s, c) = libm::sincos(std::f64::consts::FRAC_PI_3 * k as f64);
        positions.push(Vec2::new(ring * c, ring * s));
    }
    let disks = Disks::at_rest(positions, sigma, config.system.disk_mass);
    let world = config.world(disks);
    (config, world)
}

/// `world` displaced by `u` (`x, y, θ` per disk), at rest, with every tangential spring
/// holding the shear of the linear theory (`ξ = g_t·u`), so that `u` is measured from the
/// state where the springs are at rest.
pub fn displaced(world: &World, contacts: &[LinearContact], u: &[f64]) -> World {
    let mut w = world.clone();
    for i in 0..w.disks.len() {
        w.disks.position[i] += Vec2::new(u[3 * i], u[3 * i + 1]);
        w.disks.angle[i] += u[3 * i + 2];
        w.disks.velocity[i] = Vec2::zeros();
        w.disks.spin[i] = 0.0;
        w.disks.wall_shear[i] = 0.0;
    }
    let mut entries = Vec::new();
    for c in contacts {
        match c.disks {
            (i, Some(j)) => entries.push(PairEntry {
                lo: i as u32,
                hi: j as u32,
                history: PairHistory {
                    shear_displacement: c.shear(u),
                    bridge: false,
                    contact: true,
                },
            }),
            (i, None) => w.disks.wall_shear[i] = c.shear(u),
        }
    }
    entries.sort_by_key(|e| (e.lo, e.hi));
    w.pairs.entries = entries;
    w
}

/// The engine's generalised forces `(F_x, F_y, τ)` per disk in `world`, as its first force
/// evaluation computes them.
pub fn engine_forces(world: &World, config: &Config) -> Vec<f64> {
    let mut w = world.clone();
    let mut stepper = config.stepper();
    stepper.prepare(&mut w);
    (0..w.disks.len())
        .flat_map(|i| [w.disks.force[i].x, w.disks.force[i].y, w.disks.torque[i]])
        .collect()
}

/// Displacements and velocities of the engine's run from `start` for `steps` steps, as
/// `3N` vectors relative to `reference` (its positions and angles), every step (step 0
/// included).
pub fn trajectory(
    start: &World,
    reference: &World,
    config: &Config,
    steps: usize,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut w = start.clone();
    let mut stepper: Stepper = config.stepper();
    stepper.prepare(&mut w);
    let n = w.disks.len();
    let record = |w: &World| -> (Vec<f64>, Vec<f64>) {
        let d = &w.disks;
        let r = &reference.disks;
        let u = (0..n)
            .flat_map(|i| {
                let p = d.position[i] - r.position[i];
                [p.x, p.y, d.angle[i] - r.angle[i]]
            })
            .collect();
        let v = (0..n)
            .flat_map(|i| [d.velocity[i].x, d.velocity[i].y, d.spin[i]])
            .collect();
        (u, v)
    };
    let (mut us, mut vs) = (Vec::with_capacity(steps + 1), Vec::with_capacity(steps + 1));
    for step in 0..=steps {
        if step > 0 {
            stepper.step(&mut w);
        }
        let (u, v) = record(&w);
        us.push(u);
        vs.push(v);
    }
    (us, vs)
}
