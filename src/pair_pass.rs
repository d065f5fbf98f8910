//! The pair-force pass: every candidate pair's contact and bridge forces, fast.
//!
//! The law itself is [`crate::contact::pair_interaction`], a small pure function tested
//! alone. This module applies the same arithmetic to many pairs at once, in three stages:
//!
//! 1. **Select**: one tight loop over the Verlet list keeps the pairs within interaction
//!    range, gathering their geometry, velocities and history into a batch of
//!    [`BATCH`] lanes (one array per quantity);
//! 2. **Law**: a branch-free loop over the lanes evaluates the pair law with its `if`s as
//!    selects, so the compiler can vectorise it (built for AVX2 when the CPU has it; IEEE
//!    `+ − × ÷ sqrt` give the same bits in a vector lane as in a scalar register, and Rust
//!    never fuses a multiply-add). The two rare branches that need a division, a contact's
//!    first step and a sliding contact, are only detected there: those lanes are redone by
//!    `pair_interaction` itself;
//! 3. **Apply**: the forces, torques, counters and new histories go back in key order.
//!
//! The result is the scalar law bit for bit (a proptest in `tests/pair_pass.rs` compares
//! every output with `pair_interaction` on random pairs), and the order of the force sums
//! is the one of the scalar loop, so the bits of a run are unchanged.

use crate::contact::{pair_interaction, PairHistory, PairKinematics, PairLaws};
use crate::history::PairEntry;
use crate::state::Disks;
use crate::step::ForceStats;
use crate::Vec2;

/// Lanes of one batch.
pub const BATCH: usize = 64;

/// Constants of each candidate pair, computed once per neighbour rebuild (the same
/// expressions the scalar loop evaluates every step).
#[derive(Debug, Clone, Default)]
pub struct PairConstants {
    /// `((σ_i + σ_j)/2 + reach)²`: beyond it the pair cannot interact.
    pub limit_sq: Vec<f64>,
    /// `m_i m_j / (m_i + m_j)`
    pub effective_mass: Vec<f64>,
}

impl PairConstants {
    pub fn rebuild(&mut self, entries: &[PairEntry], disks: &Disks, reach: f64) {
        self.limit_sq.clear();
        self.effective_mass.clear();
        for e in entries {
            let (i, j) = (e.lo as usize, e.hi as usize);
            let limit = 0.5 * (disks.diameter[i] + disks.diameter[j]) + reach;
            self.limit_sq.push(limit * limit);
            let (mi, mj) = (disks.mass[i], disks.mass[j]);
            self.effective_mass.push(mi * mj / (mi + mj));
        }
    }

    pub fn len(&self) -> usize {
        self.limit_sq.len()
    }

    pub fn is_empty(&self) -> bool {
        self.limit_sq.is_empty()
    }
}

/// One batch: inputs and outputs of up to [`BATCH`] pairs, one array per quantity.
#[derive(Debug, Clone)]
pub struct Batch {
    len: usize,
    entry: [u32; BATCH],
    // inputs
    sx: [f64; BATCH],
    sy: [f64; BATCH],
    vx: [f64; BATCH],
    vy: [f64; BATCH],
    spin_i: [f64; BATCH],
    spin_j: [f64; BATCH],
    diameter_i: [f64; BATCH],
    diameter_j: [f64; BATCH],
    effective_mass: [f64; BATCH],
    shear: [f64; BATCH],
    /// 1.0 when a bridge existed before the step.
    bridge: [f64; BATCH],
    // outputs
    fx: [f64; BATCH],
    fy: [f64; BATCH],
    torque_i: [f64; BATCH],
    torque_j: [f64; BATCH],
    shear_after: [f64; BATCH],
    bridge_after: [f64; BATCH],
    overlap: [f64; BATCH],
    /// `δ / ((σ_i + σ_j)/2)`
    relative_overlap: [f64; BATCH],
    in_contact: [f64; BATCH],
    /// 1.0 for a lane the scalar law must redo.
    exact: [f64; BATCH],
}

impl Default for Batch {
    fn default() -> Self {
        let z = [0.0; BATCH];
        Batch {
            len: 0,
            entry: [0; BATCH],
            sx: z,
            sy: z,
            vx: z,
            vy: z,
            spin_i: z,
            spin_j: z,
            diameter_i: z,
            diameter_j: z,
            effective_mass: z,
            shear: z,
            bridge: z,
            fx: z,
            fy: z,
            torque_i: z,
            torque_j: z,
            shear_after: z,
            bridge_after: z,
            overlap: z,
            relative_overlap: z,
            in_contact: z,
            exact: z,
        }
    }
}

/// The constants and the batch buffer of the pass; no allocation once sized.
#[derive(Debug, Clone, Default)]
pub struct PairPass {
    pub constants: PairConstants,
    batch: Box<Batch>,
}

impl PairPass {
    /// Recompute the per-pair constants for a new candidate list.
    pub fn rebuild(&mut self, entries: &[PairEntry], disks: &Disks, reach: f64) {
        self.constants.rebuild(entries, disks, reach);
    }

    /// Add every pair's forces and torques to `disks` (which the caller has cleared), in
    /// key order, count contacts and bridges into `stats`, and with `advance` store the new
    /// histories (pairs out of range lose theirs). The constants must be those of `entries`.
    pub fn run(
        &mut self,
        laws: &PairLaws,
        entries: &mut [PairEntry],
        disks: &mut Disks,
        time_step: f64,
        advance: bool,
        stats: &mut ForceStats,
    ) {
        pair_pass(
            laws,
            entries,
            &self.constants,
            disks,
            time_step,
            advance,
            &mut self.batch,
            stats,
        );
    }
}

#[allow(clippy::too_many_arguments)]
fn pair_pass(
    laws: &PairLaws,
    entries: &mut [PairEntry],
    constants: &PairConstants,
    disks: &mut Disks,
    time_step: f64,
    advance: bool,
    batch: &mut Batch,
    stats: &mut ForceStats,
) {
    // Slices of one known length, so that one check per index covers every array.
    let n_disks = disks.len();
    let Disks {
        position,
        velocity,
        spin,
        diameter,
        force,
        torque,
        ..
    } = disks;
    let position = &position[..n_disks];
    let velocity = &velocity[..n_disks];
    let spin = &spin[..n_disks];
    let diameter = &diameter[..n_disks];
    let force = &mut force[..n_disks];
    let torque = &mut torque[..n_disks];
    let limit_sq = &constants.limit_sq[..entries.len()];
    let effective_mass = &constants.effective_mass[..entries.len()];
    batch.len = 0;
    for k in 0..entries.len() {
        let entry = &mut entries[k];
        let (i, j) = (entry.lo as usize, entry.hi as usize);
        assert!(
            i < n_disks && j < n_disks,
            "pair ({i}, {j}) of {n_disks} disks"
        );
        let sx = position[i].x - position[j].x;
        let sy = position[i].y - position[j].y;
        // `!(r² > limit²)`, as the scalar loop: a NaN distance is not skipped.
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must count as within
        let within = !(sx * sx + sy * sy > limit_sq[k]);
        if !within {
            if advance && !entry.history.is_empty() {
                entry.history = PairHistory::default();
            }
            continue;
        }
        // `batch.len < BATCH` always holds here (the batch is emptied when full); the
        // `min` lets the compiler drop the checks of the lane writes.
        let n = batch.len.min(BATCH - 1);
        batch.entry[n] = k as u32;
        batch.sx[n] = sx;
        batch.sy[n] = sy;
        batch.vx[n] = velocity[i].x - velocity[j].x;
        batch.vy[n] = velocity[i].y - velocity[j].y;
        batch.spin_i[n] = spin[i];
        batch.spin_j[n] = spin[j];
        batch.diameter_i[n] = diameter[i];
        batch.diameter_j[n] = diameter[j];
        batch.effective_mass[n] = effective_mass[k];
        batch.shear[n] = entry.history.shear_displacement;
        batch.bridge[n] = if entry.history.bridge { 1.0 } else { 0.0 };
        batch.len = n + 1;
        if batch.len == BATCH {
            evaluate(laws, time_step, batch);
            apply(batch, entries, force, torque, advance, stats);
            batch.len = 0;
        }
    }
    if batch.len > 0 {
        evaluate(laws, time_step, batch);
        apply(batch, entries, force, torque, advance, stats);
        batch.len = 0;
    }
}

/// The pair law on every lane of the batch: `pair_interaction` with its branches as
/// selects. Each expression is written in the same order as in the scalar law.
fn evaluate(laws: &PairLaws, dt: f64, b: &mut Batch) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { evaluate_avx2(laws, dt, b) };
            redo_marked_lanes(laws, dt, b);
            return;
        }
    }
    evaluate_lanes(laws, dt, b);
    redo_marked_lanes(laws, dt, b);
}

/// [`evaluate_lanes`] compiled for AVX2 (four lanes per instruction). Only the width of the
/// registers changes: no fused multiply-add is enabled, so the bits are those of the
/// portable build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn evaluate_avx2(laws: &PairLaws, dt: f64, b: &mut Batch) {
    evaluate_lanes(laws, dt, b);
}

#[inline(always)]
fn evaluate_lanes(laws: &PairLaws, dt: f64, b: &mut Batch) {
    let law = &laws.contact;
    let hertz = law.law == crate::config::NormalLaw::Hertz;
    let clamp = law.clamp_normal;
    let wet = laws.bridge.is_some();
    let (strength, rupture) = laws
        .bridge
        .map_or((0.0, 0.0), |b| (b.strength, b.rupture_distance));
    let (kn, kt, gn, gt, mu) = (
        law.normal_stiffness,
        law.tangential_stiffness,
        law.normal_damping,
        law.tangential_damping,
        law.friction,
    );
    // `min` tells the compiler the lanes are in bounds, so the loop has no checks.
    let n = b.len.min(BATCH);
    for k in 0..n {
        let (sx, sy) = (b.sx[k], b.sy[k]);
        let distance = (sx * sx + sy * sy).sqrt();
        let contact_distance = 0.5 * (b.diameter_i[k] + b.diameter_j[k]);
        let overlap = contact_distance - distance;
        let (nx, ny) = (sx / distance, sy / distance);
        let gap = -overlap;
        let bridged = wet && (gap < 0.0 || (b.bridge[k] != 0.0 && gap <= rupture));
        let attraction = if bridged { strength } else { 0.0 };

        // Contact branch (`!(δ ≤ 0)`), evaluated for every lane and selected below.
        let relative_overlap = overlap / contact_distance;
        let factor = if hertz { relative_overlap.sqrt() } else { 1.0 };
        let (tx, ty) = (-ny, nx);
        let (vx, vy) = (b.vx[k], b.vy[k]);
        let normal_velocity = vx * nx + vy * ny;
        let tangential_velocity = (vx * tx + vy * ty)
            - 0.5 * (b.diameter_i[k] * b.spin_i[k] + b.diameter_j[k] * b.spin_j[k]);
        let meff = b.effective_mass[k];
        let normal_raw = factor * (kn * overlap - gn * meff * normal_velocity);
        let normal = if clamp {
            normal_raw.max(0.0)
        } else {
            normal_raw
        };
        // The common case: a contact that slipped for the whole step and did not slide.
        // A contact's first step (slip only since the touch) and a sliding contact each
        // need a division; those lanes are marked and redone by the scalar law below.
        let shear_before = b.shear[k];
        let shear = shear_before + tangential_velocity * dt;
        let dashpot = gt * meff * tangential_velocity;
        let trial = factor * (-kt * shear - dashpot);
        let limit = mu * normal.abs();
        let sliding = trial.abs() > limit;
        let fresh = shear_before == 0.0 && overlap < normal_velocity.abs() * dt;
        let tangential = trial;
        let shear_after = shear;

        #[allow(clippy::neg_cmp_op_on_partial_ord)] // as the scalar law: NaN is "touching"
        let touching = !(overlap <= 0.0);
        let along_normal = if touching {
            normal - attraction
        } else {
            -attraction
        };
        let along_tangent = if touching { tangential } else { 0.0 };
        b.fx[k] = if touching {
            nx * along_normal + tx * along_tangent
        } else {
            nx * along_normal
        };
        b.fy[k] = if touching {
            ny * along_normal + ty * along_tangent
        } else {
            ny * along_normal
        };
        b.torque_i[k] = if touching {
            -0.5 * b.diameter_i[k] * tangential
        } else {
            0.0
        };
        b.torque_j[k] = if touching {
            -0.5 * b.diameter_j[k] * tangential
        } else {
            0.0
        };
        b.shear_after[k] = if touching { shear_after } else { 0.0 };
        b.bridge_after[k] = if bridged { 1.0 } else { 0.0 };
        b.overlap[k] = overlap;
        b.relative_overlap[k] = relative_overlap;
        b.in_contact[k] = if touching { 1.0 } else { 0.0 };
        b.exact[k] = if touching && (sliding || fresh) {
            1.0
        } else {
            0.0
        };
    }
}

/// The lanes [`evaluate_lanes`] marked, evaluated by the scalar law itself.
fn redo_marked_lanes(laws: &PairLaws, dt: f64, b: &mut Batch) {
    let n = b.len.min(BATCH);
    for k in 0..n {
        if b.exact[k] == 0.0 {
            continue;
        }
        let pair = PairKinematics {
            separation: Vec2::new(b.sx[k], b.sy[k]),
            relative_velocity: Vec2::new(b.vx[k], b.vy[k]),
            spin_i: b.spin_i[k],
            spin_j: b.spin_j[k],
            diameter_i: b.diameter_i[k],
            diameter_j: b.diameter_j[k],
            effective_mass: b.effective_mass[k],
        };
        let history = PairHistory {
            shear_displacement: b.shear[k],
            bridge: b.bridge[k] != 0.0,
        };
        let out = pair_interaction(laws, &pair, history, dt);
        b.fx[k] = out.force_on_i.x;
        b.fy[k] = out.force_on_i.y;
        b.torque_i[k] = out.torque_i;
        b.torque_j[k] = out.torque_j;
        b.shear_after[k] = out.history.shear_displacement;
        b.bridge_after[k] = if out.history.bridge { 1.0 } else { 0.0 };
    }
}

/// Forces, torques, counters and histories of the batch, in key order.
fn apply(
    b: &Batch,
    entries: &mut [PairEntry],
    force: &mut [Vec2],
    torque: &mut [f64],
    advance: bool,
    stats: &mut ForceStats,
) {
    let n_disks = force.len();
    let torque = &mut torque[..n_disks];
    for k in 0..b.len.min(BATCH) {
        let entry = &mut entries[b.entry[k] as usize];
        let (i, j) = (entry.lo as usize, entry.hi as usize);
        assert!(
            i < n_disks && j < n_disks,
            "pair ({i}, {j}) of {n_disks} disks"
        );
        force[i].x += b.fx[k];
        force[i].y += b.fy[k];
        force[j].x -= b.fx[k];
        force[j].y -= b.fy[k];
        torque[i] += b.torque_i[k];
        torque[j] += b.torque_j[k];
        if b.in_contact[k] != 0.0 {
            stats.contacts += 1;
            stats.max_pair_overlap = stats.max_pair_overlap.max(b.relative_overlap[k]);
        }
        let bridge = b.bridge_after[k] != 0.0;
        stats.bridges += usize::from(bridge);
        if advance {
            entry.history = PairHistory {
                shear_displacement: b.shear_after[k],
                bridge,
            };
        }
    }
}

/// The law of the batch kernel for a single pair, for tests: one lane of the batch.
/// Returns `(force_on_i, torque_i, torque_j, history, overlap, in_contact)`.
pub fn evaluate_one(
    laws: &PairLaws,
    pair: &crate::contact::PairKinematics,
    history: PairHistory,
    time_step: f64,
) -> (crate::Vec2, f64, f64, PairHistory, f64, bool) {
    let mut b = Batch {
        len: 1,
        ..Batch::default()
    };
    b.sx[0] = pair.separation.x;
    b.sy[0] = pair.separation.y;
    b.vx[0] = pair.relative_velocity.x;
    b.vy[0] = pair.relative_velocity.y;
    b.spin_i[0] = pair.spin_i;
    b.spin_j[0] = pair.spin_j;
    b.diameter_i[0] = pair.diameter_i;
    b.diameter_j[0] = pair.diameter_j;
    b.effective_mass[0] = pair.effective_mass;
    b.shear[0] = history.shear_displacement;
    b.bridge[0] = if history.bridge { 1.0 } else { 0.0 };
    evaluate(laws, time_step, &mut b);
    (
        crate::Vec2::new(b.fx[0], b.fy[0]),
        b.torque_i[0],
        b.torque_j[0],
        PairHistory {
            shear_displacement: b.shear_after[0],
            bridge: b.bridge_after[0] != 0.0,
        },
        b.overlap[0],
        b.in_contact[0] != 0.0,
    )
}
