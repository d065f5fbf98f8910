//! The pair-force pass: every candidate pair's contact and bridge forces, fast.
//!
//! The law is [`ContactModel::evaluate`] on the geometry of [`pair_geometry`], the same
//! functions the scalar pair law (`contact/pair.rs`) and the wall call. This module only
//! arranges many pairs for them, in two sweeps:
//!
//! 1. **Reach**: one tight loop over the Verlet list, four pairs at a time with AVX2,
//!    computes each pair's separation and compacts the pairs within interaction range into
//!    the lane list (index, disks, separation) without a branch per pair (a group with none
//!    within reach writes nothing; a pair out of reach that had a contact or a bridge loses
//!    it here);
//! 2. **Law**: the pairs of the lane list, four at a time: their velocities, spins, sizes
//!    and histories are gathered into the lanes of one AVX2 register each
//!    ([`crate::engine::lanes::avx2::F64x4`]), the law runs on the four lanes at once
//!    (sliding contacts and first steps included, selected lane by lane), the
//!    step statistics are counted from the lane masks, and the forces, torques and new
//!    histories go back pair by pair in key order while the values are still in registers.
//!    Without AVX2 the same sweep runs one pair at a time on `f64`.
//!
//! IEEE `+ − × ÷ sqrt` give the same bits in a vector lane as in a scalar register and Rust
//! never fuses a multiply-add, so the result is the scalar law bit for bit (proptests in
//! `tests/acceptance/pair_pass.rs`), and the force sums are added in the order of the scalar
//! loop: pairs in key order, each pair's force to i, then to j.

use crate::engine::contact::{
    pair_geometry, pair_sizes, sized_pair_geometry, ContactMemory, ContactModel, PairHistory,
    PairKinematics, PairSizes,
};
use crate::engine::history::PairEntry;
use crate::engine::lanes::Real;
use crate::engine::state::Disks;
use crate::engine::stats::StepStats;
use crate::Vec2;

/// Lanes of one group of the law sweep (one AVX2 register of `f64`).
pub const LANES: usize = 4;

/// Constants of each candidate pair, computed once per neighbour rebuild (the same
/// expressions the scalar loop evaluates every step).
#[derive(Debug, Clone, Default)]
pub struct PairConstants {
    /// `((σ_i + σ_j)/2 + reach)²`: beyond it the pair cannot interact.
    pub limit_sq: Vec<f64>,
    /// `m_i m_j / (m_i + m_j)`
    pub effective_mass: Vec<f64>,
    /// Every disk of one diameter and one mass: the pair sizes and the effective mass,
    /// the same numbers for every lane, which the law sweep then does not gather.
    pub uniform: Option<(PairSizes, f64)>,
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
        let alike = |v: &[f64]| v.iter().all(|x| x.to_bits() == v[0].to_bits());
        self.uniform =
            (!disks.is_empty() && alike(&disks.diameter) && alike(&disks.mass)).then(|| {
                let (sigma, m) = (disks.diameter[0], disks.mass[0]);
                (pair_sizes(sigma, sigma), m * m / (m + m))
            });
    }

    pub fn len(&self) -> usize {
        self.limit_sq.len()
    }

    pub fn is_empty(&self) -> bool {
        self.limit_sq.is_empty()
    }
}

/// The pairs within reach this step: index into the entries, the two disks (checked
/// against the number of disks when written) and the separation `r_i − r_j`, padded to
/// whole groups of [`LANES`].
#[derive(Debug, Clone, Default)]
struct LaneList {
    len: usize,
    entry: Vec<u32>,
    i: Vec<u32>,
    j: Vec<u32>,
    sx: Vec<f64>,
    sy: Vec<f64>,
}

impl LaneList {
    /// Room for `candidates` lanes and the padding of the last group.
    fn reserve(&mut self, candidates: usize) {
        let room = candidates + LANES;
        if self.entry.len() < room {
            self.entry.resize(room, 0);
            self.i.resize(room, 0);
            self.j.resize(room, 0);
            self.sx.resize(room, 0.0);
            self.sy.resize(room, 0.0);
        }
    }
}

/// The constants and the lane list of the pass; no allocation once sized.
#[derive(Debug, Clone, Default)]
pub struct PairPass {
    pub constants: PairConstants,
    lanes: LaneList,
    mix: LaneCounts,
}

/// What the last pass's lanes held (for `swirl bench`; no force reads it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LaneCounts {
    /// Candidate pairs within interaction range: the lanes of the law sweep.
    pub within_reach: usize,
    /// Lanes whose pair a bridge joins although the disks do not touch.
    pub bridged_apart: usize,
}

/// The disk arrays the pass reads and writes, cut to one length so that one check per
/// index covers them all.
struct DiskArrays<'a> {
    velocity: &'a [Vec2],
    spin: &'a [f64],
    diameter: &'a [f64],
    force: &'a mut [Vec2],
    torque: &'a mut [f64],
}

impl PairPass {
    /// What the last pass's lanes held.
    pub fn lane_counts(&self) -> LaneCounts {
        self.mix
    }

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
        assert_eq!(
            self.constants.len(),
            entries.len(),
            "pair constants of another candidate list"
        );
        let n = disks.len();
        select_within_reach(
            entries,
            &self.constants.limit_sq,
            &disks.position[..n],
            advance,
            &mut self.lanes,
            stats,
        );
        let mut arrays = DiskArrays {
            velocity: &disks.velocity[..n],
            spin: &disks.spin[..n],
            diameter: &disks.diameter[..n],
            force: &mut disks.force[..n],
            torque: &mut disks.torque[..n],
        };
        let bridged_apart = law_sweep(
            model,
            time_step,
            &self.lanes,
            entries,
            &self.constants,
            &mut arrays,
            advance,
            stats,
        );
        self.mix = LaneCounts {
            within_reach: self.lanes.len,
            bridged_apart,
        };
    }
}

/// Sweep 1: the lane list of the pairs within reach, in key order. Out of reach, a contact
/// or bridge the pair had is broken (and with `advance` its history cleared). Four pairs at
/// a time where the CPU has AVX2, the last few (and all without AVX2) one at a time; the
/// test is the same in both, `!(r² > limit²)`, so that a NaN distance is not skipped.
fn select_within_reach(
    entries: &mut [PairEntry],
    limit_sq: &[f64],
    position: &[Vec2],
    advance: bool,
    lanes: &mut LaneList,
    stats: &mut StepStats,
) {
    lanes.reserve(entries.len());
    let mut reach = Reach {
        n: 0,
        lanes,
        position,
        limit_sq: &limit_sq[..entries.len()],
        advance,
    };
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            done = unsafe { reach.groups_avx2(entries, stats) };
        }
    }
    for (k, entry) in entries.iter_mut().enumerate().skip(done) {
        reach.one(k, entry, stats);
    }
    // Pad the last group with copies of its first lane (evaluated, never applied).
    let (n, lanes) = (reach.n, reach.lanes);
    let padded = n.div_ceil(LANES) * LANES;
    let first = n - n % LANES;
    for slot in n..padded {
        lanes.entry[slot] = lanes.entry[first];
        lanes.i[slot] = lanes.i[first];
        lanes.j[slot] = lanes.j[first];
        lanes.sx[slot] = lanes.sx[first];
        lanes.sy[slot] = lanes.sy[first];
    }
    lanes.len = n;
}

/// The state of the reach sweep: the lane list so far (`n` lanes) and what the test reads.
struct Reach<'a> {
    n: usize,
    lanes: &'a mut LaneList,
    position: &'a [Vec2],
    limit_sq: &'a [f64],
    advance: bool,
}

impl Reach<'_> {
    /// A pair out of reach: a contact or bridge it had is broken.
    #[inline(always)]
    fn out_of_reach(&self, entry: &mut PairEntry, stats: &mut StepStats) {
        if !entry.history.is_empty() {
            let before = entry.history;
            stats.contacts_broken += usize::from(before.contact);
            stats.bridges_ruptured += usize::from(before.bridge);
            if self.advance {
                entry.history = PairHistory::default();
            }
        }
    }

    /// The test on entry `k`, and its lane if within reach.
    #[inline(always)]
    fn one(&mut self, k: usize, entry: &mut PairEntry, stats: &mut StepStats) {
        let n_disks = self.position.len();
        let (i, j) = (entry.lo as usize, entry.hi as usize);
        assert!(
            i < n_disks && j < n_disks,
            "pair ({i}, {j}) of {n_disks} disks"
        );
        let sx = self.position[i].x - self.position[j].x;
        let sy = self.position[i].y - self.position[j].y;
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must count as within
        let within = !(sx * sx + sy * sy > self.limit_sq[k]);
        if within {
            let (lanes, n) = (&mut *self.lanes, self.n);
            lanes.entry[n] = k as u32;
            lanes.i[n] = entry.lo;
            lanes.j[n] = entry.hi;
            lanes.sx[n] = sx;
            lanes.sy[n] = sy;
            self.n += 1;
        } else {
            self.out_of_reach(entry, stats);
        }
    }

    /// The test on whole groups of four entries; returns how many entries it covered. The
    /// lanes within reach are compacted to the front of each group and written as whole
    /// vectors at the end of the list (the list has room for a group beyond its candidates).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn groups_avx2(&mut self, entries: &mut [PairEntry], stats: &mut StepStats) -> usize {
        use crate::engine::lanes::avx2::F64x4;
        let n_disks = self.position.len();
        let groups = entries.len() / LANES;
        let room = entries.len() + LANES;
        let position = self.position;
        for group in 0..groups {
            let start = group * LANES;
            let e: &mut [PairEntry; LANES] =
                (&mut entries[start..start + LANES]).try_into().unwrap();
            let lo: [u32; LANES] = each_lane(|l| e[l].lo);
            let hi: [u32; LANES] = each_lane(|l| e[l].hi);
            for l in 0..LANES {
                let (i, j) = (lo[l] as usize, hi[l] as usize);
                assert!(
                    i < n_disks && j < n_disks,
                    "pair ({i}, {j}) of {n_disks} disks"
                );
            }
            let (sx, sy) = F64x4::pair_differences(
                each_lane(|l| pair_of(&position[lo[l] as usize])),
                each_lane(|l| pair_of(&position[hi[l] as usize])),
            );
            let limit = F64x4::load(self.limit_sq[start..start + LANES].try_into().unwrap());
            let within = (!(sx * sx + sy * sy).gt(limit)).bits();
            // Most groups of a dilute system have no pair within reach: nothing to write.
            if within != 0 {
                let n = self.n;
                assert!(n + LANES <= room && room <= self.lanes.entry.len());
                let keep = |v: F64x4| v.compress(within).to_array();
                let slot = n..n + LANES;
                self.lanes.sx[slot.clone()].copy_from_slice(&keep(sx));
                self.lanes.sy[slot.clone()].copy_from_slice(&keep(sy));
                let index = each_lane(|l| (start + l) as u32);
                self.lanes.entry[slot.clone()].copy_from_slice(&F64x4::compress_u32(index, within));
                self.lanes.i[slot.clone()].copy_from_slice(&F64x4::compress_u32(lo, within));
                self.lanes.j[slot].copy_from_slice(&F64x4::compress_u32(hi, within));
            }
            self.n += ones(within);
            if within != (1 << LANES) - 1 {
                for (l, entry) in e.iter_mut().enumerate() {
                    if within >> l & 1 == 0 {
                        self.out_of_reach(entry, stats);
                    }
                }
            }
        }
        groups * LANES
    }
}

/// Sweep 2: the law on every lane, four at a time with AVX2, then forces, torques, statistics
/// and histories in key order.
#[allow(clippy::too_many_arguments)]
fn law_sweep(
    model: &ContactModel,
    dt: f64,
    lanes: &LaneList,
    entries: &mut [PairEntry],
    constants: &PairConstants,
    disks: &mut DiskArrays,
    advance: bool,
    stats: &mut StepStats,
) -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe {
                law_sweep_avx2(model, dt, lanes, entries, constants, disks, advance, stats)
            };
        }
    }
    law_sweep_scalar(
        model,
        dt,
        lanes,
        entries,
        &constants.effective_mass,
        disks,
        advance,
        stats,
    )
}

/// One pair's results, as they go back to the disks and the history.
#[derive(Debug, Clone, Copy)]
struct LaneResult {
    force_x: f64,
    force_y: f64,
    torque_i: f64,
    torque_j: f64,
    history: PairHistory,
}

/// Forces and torques of one pair to its disks (i first, then j, as the scalar loop) and,
/// with `advance`, its new history.
#[inline(always)]
fn apply(entry: &mut PairEntry, r: &LaneResult, disks: &mut DiskArrays, advance: bool) {
    let (i, j) = (entry.lo as usize, entry.hi as usize);
    disks.force[i].x += r.force_x;
    disks.force[i].y += r.force_y;
    disks.force[j].x -= r.force_x;
    disks.force[j].y -= r.force_y;
    disks.torque[i] += r.torque_i;
    disks.torque[j] += r.torque_j;
    if advance {
        entry.history = r.history;
    }
}

/// `[f(0), f(1), f(2), f(3)]`, written out so that nothing is left to a loop or a call.
#[inline(always)]
fn each_lane<T>(f: impl Fn(usize) -> T) -> [T; LANES] {
    [f(0), f(1), f(2), f(3)]
}

/// A vector's two components as one array.
#[inline(always)]
fn pair_of(v: &Vec2) -> &[f64; 2] {
    // `Vec2` stores its components as one `[[f64; 2]; 1]` array.
    &v.data.0[0]
}

/// Lane flags as bits, lane 0 in bit 0.
#[inline(always)]
fn lane_bits(flags: [bool; LANES]) -> u32 {
    (0..LANES).fold(0, |bits, l| bits | u32::from(flags[l]) << l)
}

/// Set bits of a group's four flag bits (a table: `count_ones` needs POPCNT, which the
/// portable build does not assume).
#[inline(always)]
fn ones(bits: u32) -> usize {
    const ONES: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];
    ONES[(bits & 0xf) as usize] as usize
}

/// The step statistics of the law sweep, counted in registers and added to the step's
/// statistics at the end.
#[derive(Debug, Clone, Copy, Default)]
struct Counts {
    contacts: usize,
    sliding: usize,
    made: usize,
    broken: usize,
    bridges: usize,
    formed: usize,
    ruptured: usize,
    /// Bridged pairs that do not touch (not a step statistic: for `swirl bench`).
    bridged_apart: usize,
}

impl Counts {
    /// One pair's or group's flags (one bit per lane, lane 0 in bit 0, only the `valid`
    /// lanes counted): contacts, sliding and bridges after the step, and the events against
    /// the flags before it.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        valid: u32,
        touching: u32,
        touching_before: u32,
        sliding: u32,
        bridge: u32,
        bridge_before: u32,
    ) {
        let (c, c0) = (touching & valid, touching_before & valid);
        let (g, g0) = (bridge & valid, bridge_before & valid);
        self.contacts += ones(c);
        self.sliding += ones(sliding & valid);
        self.made += ones(c & !c0);
        self.broken += ones(!c & c0);
        self.bridges += ones(g);
        self.formed += ones(g & !g0);
        self.ruptured += ones(!g & g0);
        self.bridged_apart += ones(g & !c);
    }

    fn add_to(&self, stats: &mut StepStats) {
        stats.contacts += self.contacts;
        stats.sliding += self.sliding;
        stats.contacts_made += self.made;
        stats.contacts_broken += self.broken;
        stats.bridges += self.bridges;
        stats.bridges_formed += self.formed;
        stats.bridges_ruptured += self.ruptured;
    }
}

/// [`law_sweep`] one pair at a time on `f64`: the same law, the same order.
#[allow(clippy::too_many_arguments)]
fn law_sweep_scalar(
    model: &ContactModel,
    dt: f64,
    lanes: &LaneList,
    entries: &mut [PairEntry],
    effective_mass: &[f64],
    disks: &mut DiskArrays,
    advance: bool,
    stats: &mut StepStats,
) -> usize {
    let mut counts = Counts::default();
    for lane in 0..lanes.len {
        let k = lanes.entry[lane] as usize;
        let entry = &mut entries[k];
        let (i, j) = (entry.lo as usize, entry.hi as usize);
        let before = entry.history;
        let g = pair_geometry(
            lanes.sx[lane],
            lanes.sy[lane],
            disks.velocity[i].x - disks.velocity[j].x,
            disks.velocity[i].y - disks.velocity[j].y,
            disks.spin[i],
            disks.spin[j],
            disks.diameter[i],
            disks.diameter[j],
            effective_mass[k],
        );
        let out = model.evaluate(&g, before.memory(), dt);
        let bit = |x: bool| u32::from(x);
        counts.add(
            1,
            bit(out.touching),
            bit(before.contact),
            bit(out.sliding),
            bit(out.bridge),
            bit(before.bridge),
        );
        if out.touching {
            stats.max_pair_overlap = stats.max_pair_overlap.max(out.relative_overlap);
        }
        let result = LaneResult {
            force_x: out.force_x,
            force_y: out.force_y,
            torque_i: out.torque_i,
            torque_j: out.torque_j,
            history: PairHistory {
                shear_displacement: out.shear_displacement,
                bridge: out.bridge,
                contact: out.touching,
            },
        };
        apply(entry, &result, disks, advance);
    }
    counts.add_to(stats);
    counts.bridged_apart
}

/// [`law_sweep`] on four lanes at a time.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn law_sweep_avx2(
    model: &ContactModel,
    dt: f64,
    lanes: &LaneList,
    entries: &mut [PairEntry],
    constants: &PairConstants,
    disks: &mut DiskArrays,
    advance: bool,
    stats: &mut StepStats,
) -> usize {
    match constants.uniform {
        Some(sizes) => law_groups::<true>(
            model, dt, lanes, entries, constants, sizes, disks, advance, stats,
        ),
        None => law_groups::<false>(
            model,
            dt,
            lanes,
            entries,
            constants,
            (pair_sizes(1.0, 1.0), 1.0),
            disks,
            advance,
            stats,
        ),
    }
}

/// The groups of [`law_sweep_avx2`]; with `UNIFORM` every lane's sizes and effective mass
/// are `uniform` (`PairConstants::uniform`) instead of gathered.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn law_groups<const UNIFORM: bool>(
    model: &ContactModel,
    dt: f64,
    lanes: &LaneList,
    entries: &mut [PairEntry],
    constants: &PairConstants,
    uniform: (PairSizes, f64),
    disks: &mut DiskArrays,
    advance: bool,
    stats: &mut StepStats,
) -> usize {
    use crate::engine::lanes::avx2::{F64x4, Mask4};

    let n_disks = disks.force.len();
    let (velocity, spin, diameter) = (
        &disks.velocity[..n_disks],
        &disks.spin[..n_disks],
        &disks.diameter[..n_disks],
    );
    let (force, torque) = (&mut disks.force[..n_disks], &mut disks.torque[..n_disks]);
    let n_entries = entries.len();
    let effective_mass = &constants.effective_mass[..n_entries];
    let padded = lanes.len.div_ceil(LANES) * LANES;
    assert!(padded <= lanes.entry.len() && padded <= lanes.sx.len());
    let (lane_entry, lane_i, lane_j) = (
        &lanes.entry[..padded],
        &lanes.i[..padded],
        &lanes.j[..padded],
    );
    let (lane_sx, lane_sy) = (&lanes.sx[..padded], &lanes.sy[..padded]);
    let (sizes, mass) = uniform;
    let splat = |x: f64| F64x4::splat(x);
    let uniform_sizes = PairSizes {
        diameter_i: splat(sizes.diameter_i),
        diameter_j: splat(sizes.diameter_j),
        contact_distance: splat(sizes.contact_distance),
        effective_radius: splat(sizes.effective_radius),
        arm_i: splat(sizes.arm_i),
        arm_j: splat(sizes.arm_j),
    };
    let uniform_mass = splat(mass);
    // Only contacts enter the largest overlap: other lanes offer −∞, and a NaN lane keeps
    // the running maximum, as `f64::max` does (it starts at 0 and so is never NaN).
    let mut max_overlap = splat(stats.max_pair_overlap);
    let mut counts = Counts::default();
    for start in (0..padded).step_by(LANES) {
        let valid = if lanes.len - start >= LANES {
            (1 << LANES) - 1
        } else {
            (1u32 << (lanes.len - start)) - 1
        };
        let at = |a: &[u32], l: usize| a[start + l] as usize;
        let k: [usize; LANES] = each_lane(|l| at(lane_entry, l));
        let i: [usize; LANES] = each_lane(|l| at(lane_i, l));
        let j: [usize; LANES] = each_lane(|l| at(lane_j, l));
        // SAFETY (the unchecked reads and writes below): every lane's entry index is below
        // `n_entries` (the reach sweep wrote indices of `entries`, which has not changed
        // length), and its disks `i`, `j` are below `n_disks` (the reach sweep asserted
        // that for every entry before writing them).
        let before: [PairHistory; LANES] = each_lane(|l| entries.get_unchecked(k[l]).history);
        let (vx, vy) = F64x4::pair_differences(
            each_lane(|l| pair_of(velocity.get_unchecked(i[l]))),
            each_lane(|l| pair_of(velocity.get_unchecked(j[l]))),
        );
        let spin_i = F64x4::from_array(each_lane(|l| *spin.get_unchecked(i[l])));
        let spin_j = F64x4::from_array(each_lane(|l| *spin.get_unchecked(j[l])));
        let (sizes, mass) = if UNIFORM {
            (uniform_sizes, uniform_mass)
        } else {
            (
                pair_sizes(
                    F64x4::from_array(each_lane(|l| *diameter.get_unchecked(i[l]))),
                    F64x4::from_array(each_lane(|l| *diameter.get_unchecked(j[l]))),
                ),
                F64x4::from_array(each_lane(|l| *effective_mass.get_unchecked(k[l]))),
            )
        };
        let bridge_before = lane_bits(each_lane(|l| before[l].bridge));
        let touching_before = lane_bits(each_lane(|l| before[l].contact));
        let g = sized_pair_geometry(
            F64x4::load(lane_sx[start..start + LANES].try_into().unwrap()),
            F64x4::load(lane_sy[start..start + LANES].try_into().unwrap()),
            vx,
            vy,
            spin_i,
            spin_j,
            &sizes,
            mass,
        );
        let memory = ContactMemory {
            shear_displacement: F64x4::from_array(each_lane(|l| before[l].shear_displacement)),
            bridge: Mask4::from_bits(bridge_before),
        };
        let out = model.evaluate(&g, memory, dt);

        let (touching, bridge) = (out.touching.bits(), out.bridge.bits());
        counts.add(
            valid,
            touching,
            touching_before,
            out.sliding.bits(),
            bridge,
            bridge_before,
        );
        let counted = Mask4::from_bits(touching & valid);
        max_overlap = F64x4::select(counted, out.relative_overlap, splat(f64::NEG_INFINITY))
            .max_ignoring_nan(max_overlap);

        // Pair by pair in key order: the force to i, then to j, then the torques.
        let pairs = F64x4::to_pairs(out.force_x, out.force_y);
        let (ti, tj) = (out.torque_i.to_array(), out.torque_j.to_array());
        let shear = out.shear_displacement.to_array();
        for l in 0..LANES {
            if valid >> l & 1 == 0 {
                break;
            }
            let f = Vec2::new(pairs[l][0], pairs[l][1]);
            *force.get_unchecked_mut(i[l]) += f;
            *force.get_unchecked_mut(j[l]) -= f;
            *torque.get_unchecked_mut(i[l]) += ti[l];
            *torque.get_unchecked_mut(j[l]) += tj[l];
            if advance {
                entries.get_unchecked_mut(k[l]).history = PairHistory {
                    shear_displacement: shear[l],
                    bridge: bridge >> l & 1 == 1,
                    contact: touching >> l & 1 == 1,
                };
            }
        }
    }
    counts.add_to(stats);
    stats.max_pair_overlap = max_overlap
        .to_array()
        .into_iter()
        .fold(stats.max_pair_overlap, f64::max);
    counts.bridged_apart
}

/// The pass on a single pair, for tests: one lane of a group, as the pass evaluates it.
/// Returns `(force_on_i, torque_i, torque_j, history, overlap, in_contact)`.
pub fn evaluate_one(
    model: &ContactModel,
    pair: &PairKinematics,
    history: PairHistory,
    time_step: f64,
) -> (Vec2, f64, f64, PairHistory, f64, bool) {
    // Two disks placed so that their separation and relative velocity are the pair's
    // (`x − 0 = x`), with forces and torques starting at −0, the identity of IEEE addition,
    // so that the sums are the lane's values, signed zeros included.
    let mut disks = Disks::at_rest(vec![pair.separation, Vec2::zeros()], 1.0, 1.0);
    disks.velocity[0] = pair.relative_velocity;
    disks.spin = vec![pair.spin_i, pair.spin_j];
    disks.diameter = vec![pair.diameter_i, pair.diameter_j];
    disks.force = vec![Vec2::new(-0.0, -0.0); 2];
    disks.torque = vec![-0.0; 2];
    let mut entries = [PairEntry {
        lo: 0,
        hi: 1,
        history,
    }];
    let mut pass = PairPass {
        constants: PairConstants {
            // Always within reach: the lane is evaluated whatever the distance.
            limit_sq: vec![f64::INFINITY],
            effective_mass: vec![pair.effective_mass],
            uniform: None,
        },
        ..PairPass::default()
    };
    let mut stats = StepStats::default();
    pass.run(model, &mut entries, &mut disks, time_step, true, &mut stats);
    let overlap = pair_geometry(
        pair.separation.x,
        pair.separation.y,
        0.0,
        0.0,
        0.0,
        0.0,
        pair.diameter_i,
        pair.diameter_j,
        pair.effective_mass,
    )
    .overlap;
    let after = entries[0].history;
    (
        disks.force[0],
        disks.torque[0],
        disks.torque[1],
        after,
        overlap,
        after.contact,
    )
}
