//! The pair-force pass: every candidate pair's contact and bridge forces, fast.
//!
//! The law is [`ContactModel::evaluate`] on the geometry of [`pair_geometry`], the same
//! functions the scalar pair law (`contact/pair.rs`) and the wall call. This module only
//! arranges many pairs for them, in three stages:
//!
//! 1. **Gather**: one tight loop over the Verlet list keeps the pairs within interaction
//!    range, gathering their separation, velocities and history into a batch of
//!    [`BATCH`] lanes (one array per quantity);
//! 2. **Evaluate**: a loop over the lanes calls the branch-free `evaluate` on each, which
//!    the compiler vectorises (built for AVX2 when the CPU has it; IEEE `+ − × ÷ sqrt` give
//!    the same bits in a vector lane as in a scalar register, and Rust never fuses a
//!    multiply-add). The lanes it marks (a contact's first step, a sliding contact) are
//!    redone with `evaluate_exact`;
//! 3. **Apply**: the forces, torques, step statistics and new histories go back in key
//!    order.
//!
//! The result is the scalar law bit for bit (proptests in `tests/acceptance/pair_pass.rs`), and the
//! order of the force sums is the one of the scalar loop.

use crate::engine::contact::{
    pair_geometry, ContactMemory, ContactModel, ContactOutcome, PairHistory, PairKinematics,
};
use crate::engine::history::PairEntry;
use crate::engine::state::Disks;
use crate::engine::stats::StepStats;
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
    /// 1.0 when the pair touched at the previous step.
    contact_before: [f64; BATCH],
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
    sliding: [f64; BATCH],
    /// 1.0 for a lane `evaluate_exact` must redo.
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
            contact_before: z,
            fx: z,
            fy: z,
            torque_i: z,
            torque_j: z,
            shear_after: z,
            bridge_after: z,
            overlap: z,
            relative_overlap: z,
            in_contact: z,
            sliding: z,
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
        model: &ContactModel,
        entries: &mut [PairEntry],
        disks: &mut Disks,
        time_step: f64,
        advance: bool,
        stats: &mut StepStats,
    ) {
        pair_pass(
            model,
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
    model: &ContactModel,
    entries: &mut [PairEntry],
    constants: &PairConstants,
    disks: &mut Disks,
    time_step: f64,
    advance: bool,
    batch: &mut Batch,
    stats: &mut StepStats,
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
            // Out of reach: a contact or bridge it had is broken.
            let before = entry.history;
            stats.contacts_broken += usize::from(before.contact);
            stats.bridges_ruptured += usize::from(before.bridge);
            if advance && !before.is_empty() {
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
        batch.contact_before[n] = if entry.history.contact { 1.0 } else { 0.0 };
        batch.len = n + 1;
        if batch.len == BATCH {
            evaluate(model, time_step, batch);
            tally(batch, stats);
            apply(batch, entries, force, torque, advance);
            batch.len = 0;
        }
    }
    if batch.len > 0 {
        evaluate(model, time_step, batch);
        tally(batch, stats);
        apply(batch, entries, force, torque, advance);
        batch.len = 0;
    }
}

/// The contact model on every lane of the batch, then the marked lanes exactly.
fn evaluate(model: &ContactModel, dt: f64, b: &mut Batch) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { evaluate_avx2(model, dt, b) };
            redo_marked_lanes(model, dt, b);
            return;
        }
    }
    evaluate_lanes(model, dt, b);
    redo_marked_lanes(model, dt, b);
}

/// [`evaluate_lanes`] compiled for AVX2 (four lanes per instruction). Only the width of the
/// registers changes: no fused multiply-add is enabled, so the bits are those of the
/// portable build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn evaluate_avx2(model: &ContactModel, dt: f64, b: &mut Batch) {
    evaluate_lanes(model, dt, b);
}

/// The lane's pair geometry, from the gathered inputs.
#[inline(always)]
fn lane_geometry(b: &Batch, k: usize) -> crate::engine::contact::ContactGeometry {
    pair_geometry(
        b.sx[k],
        b.sy[k],
        b.vx[k],
        b.vy[k],
        b.spin_i[k],
        b.spin_j[k],
        b.diameter_i[k],
        b.diameter_j[k],
        b.effective_mass[k],
    )
}

#[inline(always)]
fn lane_memory(b: &Batch, k: usize) -> ContactMemory {
    ContactMemory {
        shear_displacement: b.shear[k],
        bridge: b.bridge[k] != 0.0,
    }
}

#[inline(always)]
fn store(b: &mut Batch, k: usize, overlap: f64, out: &ContactOutcome) {
    let flag = |x: bool| if x { 1.0 } else { 0.0 };
    b.fx[k] = out.force_x;
    b.fy[k] = out.force_y;
    b.torque_i[k] = out.torque_i;
    b.torque_j[k] = out.torque_j;
    b.shear_after[k] = out.shear_displacement;
    b.bridge_after[k] = flag(out.bridge);
    b.overlap[k] = overlap;
    b.relative_overlap[k] = out.relative_overlap;
    b.in_contact[k] = flag(out.touching);
    b.sliding[k] = flag(out.sliding);
    b.exact[k] = flag(out.needs_exact);
}

#[inline(always)]
fn evaluate_lanes(model: &ContactModel, dt: f64, b: &mut Batch) {
    // `min` tells the compiler the lanes are in bounds, so the loop has no checks.
    let n = b.len.min(BATCH);
    for k in 0..n {
        let g = lane_geometry(b, k);
        let out = model.evaluate(&g, lane_memory(b, k), dt);
        store(b, k, g.overlap, &out);
    }
}

/// The lanes [`evaluate_lanes`] marked, evaluated by the exact law.
fn redo_marked_lanes(model: &ContactModel, dt: f64, b: &mut Batch) {
    let n = b.len.min(BATCH);
    for k in 0..n {
        if b.exact[k] == 0.0 {
            continue;
        }
        let g = lane_geometry(b, k);
        let out = model.evaluate_exact(&g, lane_memory(b, k), dt);
        store(b, k, g.overlap, &out);
    }
}

/// The step statistics of the batch: contacts, sliding, bridges and the events against
/// the histories before the step, summed over the lanes without branches (compiled for AVX2
/// when the CPU has it).
fn tally(b: &Batch, stats: &mut StepStats) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { tally_avx2(b, stats) };
            return;
        }
    }
    tally_lanes(b, stats);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn tally_avx2(b: &Batch, stats: &mut StepStats) {
    tally_lanes(b, stats);
}

#[inline(always)]
fn tally_lanes(b: &Batch, stats: &mut StepStats) {
    let n = b.len.min(BATCH);
    let on = |x: f64| usize::from(x != 0.0);
    let (mut contacts, mut sliding, mut made, mut broken) = (0, 0, 0, 0);
    let (mut bridges, mut formed, mut ruptured) = (0, 0, 0);
    for k in 0..n {
        let (c, c0) = (on(b.in_contact[k]), on(b.contact_before[k]));
        let (g, g0) = (on(b.bridge_after[k]), on(b.bridge[k]));
        contacts += c;
        sliding += on(b.sliding[k]);
        made += c & (1 - c0);
        broken += (1 - c) & c0;
        bridges += g;
        formed += g & (1 - g0);
        ruptured += (1 - g) & g0;
    }
    // Only contacts enter the largest overlap (−∞ leaves the running maximum, which starts
    // at 0 and so is never NaN, unchanged).
    let mut max_overlap = stats.max_pair_overlap;
    for k in 0..n {
        let overlap = if b.in_contact[k] != 0.0 {
            b.relative_overlap[k]
        } else {
            f64::NEG_INFINITY
        };
        max_overlap = max_overlap.max(overlap);
    }
    stats.contacts += contacts;
    stats.sliding += sliding;
    stats.contacts_made += made;
    stats.contacts_broken += broken;
    stats.bridges += bridges;
    stats.bridges_formed += formed;
    stats.bridges_ruptured += ruptured;
    stats.max_pair_overlap = max_overlap;
}

/// Forces, torques and histories of the batch, in key order.
fn apply(
    b: &Batch,
    entries: &mut [PairEntry],
    force: &mut [Vec2],
    torque: &mut [f64],
    advance: bool,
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
        if advance {
            entry.history = PairHistory {
                shear_displacement: b.shear_after[k],
                bridge: b.bridge_after[k] != 0.0,
                contact: b.in_contact[k] != 0.0,
            };
        }
    }
}

/// The batch kernel on a single pair, for tests: one lane of the batch, evaluated and
/// redone as the pass does. Returns `(force_on_i, torque_i, torque_j, history, overlap,
/// in_contact)`.
pub fn evaluate_one(
    model: &ContactModel,
    pair: &PairKinematics,
    history: PairHistory,
    time_step: f64,
) -> (Vec2, f64, f64, PairHistory, f64, bool) {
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
    evaluate(model, time_step, &mut b);
    let in_contact = b.in_contact[0] != 0.0;
    (
        Vec2::new(b.fx[0], b.fy[0]),
        b.torque_i[0],
        b.torque_j[0],
        PairHistory {
            shear_displacement: b.shear_after[0],
            bridge: b.bridge_after[0] != 0.0,
            contact: in_contact,
        },
        b.overlap[0],
        in_contact,
    )
}
