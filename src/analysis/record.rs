//! Order records: the per-disk bond order of every sample of a run's averaging window, from
//! which any reading of the classification (`config::Scheme`, its windows and neighbour
//! conditions) gives the run's `f_hex` and `f_sq` without the trajectory. The neighbour
//! cutoff is fixed per record.
//!
//! A record holds, at every sample and for every disk, the q6 as the index of its cell of
//! width [`Q6_QUANTUM`], the neighbour count and the symmetry flag `|ψ_6| ≥ |ψ_4|`; and for
//! every disk, the exact sum of its q6 over the samples at each neighbour count (for the
//! time-averaged reading). A rule reads a cell by its midpoint, so a rule whose q6 boundaries
//! are cell edges (every centre and window a multiple of the quantum, as all the named
//! readings are) classifies every disk-sample as the exact q6 would, unless that q6 lay within
//! [`EDGE_TOLERANCE`] of the very edge a boundary of the rule lies on. The record counts the
//! disk-samples at each edge (`edges`: q6 = 0 of a disk without neighbours and 1 of a chain
//! are exact, and no boundary of the family lies there), and
//! [`OrderRecord::largest_error`] adds those at a rule's boundaries to the share of the cells
//! that a boundary between edges cuts: the most the quantisation can change, zero for the
//! named readings.

use crate::analysis::order::{classify, Bonds, DiskOrder, OrderAnalysis, OrderClass};
use crate::config::{Order, Scheme};
use crate::protocol::run::Estimate;
use crate::Vec2;

/// Width of a q6 cell: 5·10⁻⁵, so that the reference values (0.7408, 0.5863), the windows in
/// steps of 0.005, and the nearest reading's cell edges (half-way values, 0.50905, 0.66355,
/// 0.8704) are all cell edges.
pub const Q6_QUANTUM: f64 = 5e-5;

/// A q6 this close to a cell edge (in q6) may fall on either side of a boundary placed there,
/// depending on the rounding of the comparison; such disk-samples are counted.
pub const EDGE_TOLERANCE: f64 = 1e-12;

/// Neighbour counts above this share the last bin of the per-disk sums.
pub const LAST_BIN: usize = 15;

/// One disk's sums over the samples of the window, per neighbour count `0..=LAST_BIN`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiskSums {
    pub samples: [u32; LAST_BIN + 1],
    pub q6: [f64; LAST_BIN + 1],
}

impl Default for DiskSums {
    fn default() -> Self {
        DiskSums {
            samples: [0; LAST_BIN + 1],
            q6: [0.0; LAST_BIN + 1],
        }
    }
}

/// One disk's q6 and neighbour count averaged over the samples of a window at which it had
/// at least a rule's `min_neighbors` neighbours (`None` when it never had).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeAverage {
    /// The samples averaged over.
    pub counted: u32,
    pub q6: Option<f64>,
    pub neighbors: Option<f64>,
}

/// The time average of a disk's sums under `rule`'s neighbour condition.
fn time_average(d: &DiskSums, rule: &Order) -> TimeAverage {
    let from = rule.min_neighbors.min(LAST_BIN);
    let counted: u32 = d.samples[from..].iter().sum();
    let bonds: u64 = (from..=LAST_BIN)
        .map(|nb| nb as u64 * d.samples[nb] as u64)
        .sum();
    let mean = |total: f64| (counted > 0).then(|| total / counted as f64);
    TimeAverage {
        counted,
        q6: mean(d.q6[from..].iter().sum::<f64>()),
        neighbors: mean(bonds as f64),
    }
}

/// One disk over a window under one rule (`OrderRecord::persistence`).
#[derive(Debug, Clone, PartialEq)]
pub struct DiskPersistence {
    /// The share of the window's samples at which the rule classes the disk hexagonal.
    pub hexagonal: f64,
    /// The share at which it classes it square.
    pub square: f64,
    pub average: TimeAverage,
    /// Its class under the time-averaged reading of the rule.
    pub time_averaged: OrderClass,
}

/// The per-disk bond order of every sample of an averaging window.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderRecord {
    /// The neighbour cutoff the q6 were computed with.
    pub cutoff: f64,
    pub disks: usize,
    pub samples_per_cycle: usize,
    /// The step of every sample.
    pub steps: Vec<u64>,
    /// Per sample, per disk: the q6 cell `floor(q6 / Q6_QUANTUM)`.
    pub cells: Vec<u16>,
    /// Per sample, per disk: the neighbour count (below 128) with the symmetry flag in bit 7.
    pub bonds: Vec<u8>,
    pub sums: Vec<DiskSums>,
    /// `(edge, disk-samples)`: how many q6 lay within `EDGE_TOLERANCE` of the cell edge
    /// `edge · Q6_QUANTUM`, in edge order.
    pub edges: Vec<(u32, u64)>,
}

const SYMMETRY_BIT: u8 = 0x80;

impl OrderRecord {
    /// The record of `frames` (the positions at every sample of the window, as kept in
    /// `frames.txt`) with neighbour cutoff `cutoff`.
    pub fn from_frames(
        frames: &[(u64, Vec<Vec2>)],
        cutoff: f64,
        samples_per_cycle: usize,
    ) -> Result<OrderRecord, String> {
        let rule = Order {
            cutoff,
            ..Order::default()
        };
        let mut analysis = OrderAnalysis::default();
        let mut record = OrderRecord::new(cutoff, samples_per_cycle);
        for (step, positions) in frames {
            record.push(*step, &analysis.analyze(positions, &rule))?;
        }
        Ok(record)
    }

    /// An empty record, to [`push`](Self::push) samples into.
    pub fn new(cutoff: f64, samples_per_cycle: usize) -> OrderRecord {
        OrderRecord {
            cutoff,
            disks: 0,
            samples_per_cycle,
            steps: Vec::new(),
            cells: Vec::new(),
            bonds: Vec::new(),
            sums: Vec::new(),
            edges: Vec::new(),
        }
    }

    /// Add the sample at `step`: the bond order of every disk (computed with the record's
    /// cutoff), the same disks at every sample.
    pub fn push(&mut self, step: u64, orders: &[DiskOrder]) -> Result<(), String> {
        if self.steps.is_empty() {
            self.disks = orders.len();
            self.sums = vec![DiskSums::default(); orders.len()];
        } else if orders.len() != self.disks {
            return Err(format!(
                "the sample of step {step} has {} disks, the first {}",
                orders.len(),
                self.disks
            ));
        }
        self.steps.push(step);
        for (i, o) in orders.iter().enumerate() {
            if o.neighbors >= SYMMETRY_BIT as usize {
                return Err(format!(
                    "disk {i} has {} neighbours at step {step}: a record holds fewer than {}",
                    o.neighbors, SYMMETRY_BIT
                ));
            }
            let scaled = o.q6 / Q6_QUANTUM;
            if (scaled - scaled.round()).abs() * Q6_QUANTUM < EDGE_TOLERANCE {
                let edge = scaled.round() as u32;
                match self.edges.binary_search_by_key(&edge, |e| e.0) {
                    Ok(k) => self.edges[k].1 += 1,
                    Err(k) => self.edges.insert(k, (edge, 1)),
                }
            }
            self.cells.push(scaled.floor() as u16);
            self.bonds.push(
                o.neighbors as u8
                    | if o.hexagonal_symmetry {
                        SYMMETRY_BIT
                    } else {
                        0
                    },
            );
            let bin = o.neighbors.min(LAST_BIN);
            self.sums[i].samples[bin] += 1;
            self.sums[i].q6[bin] += o.q6;
        }
        Ok(())
    }

    pub fn samples(&self) -> usize {
        self.steps.len()
    }

    /// Disk `i` at sample `k`, its q6 read as its cell's midpoint.
    pub fn disk(&self, k: usize, i: usize) -> Bonds {
        let at = k * self.disks + i;
        let b = self.bonds[at];
        Bonds {
            q6: (self.cells[at] as f64 + 0.5) * Q6_QUANTUM,
            neighbors: (b & !SYMMETRY_BIT) as usize,
            hexagonal_symmetry: b & SYMMETRY_BIT != 0,
        }
    }

    /// Why `rule` cannot be read from this record, if it cannot.
    pub fn refuses(&self, rule: &Order) -> Option<String> {
        if (rule.cutoff - self.cutoff).abs() > 1e-12 {
            return Some(format!(
                "the record's q6 were computed with cutoff {} σ, the rule asks for {} σ \
                 (a new cutoff needs the frames or a new run)",
                self.cutoff, rule.cutoff
            ));
        }
        if rule.scheme == Scheme::TimeAveraged
            && (rule.min_neighbors > LAST_BIN || rule.hexagonal_min_neighbors > LAST_BIN)
        {
            return Some(format!(
                "the record keeps neighbour counts up to {LAST_BIN} for the time-averaged reading"
            ));
        }
        None
    }

    /// The largest change of `f_hex` (and of `f_sq`) that reading q6 by its cell can cause
    /// under `rule`: the share of disk-samples in a cell that a boundary of the rule cuts,
    /// plus those within `EDGE_TOLERANCE` of an edge a boundary lies on. Zero for a rule whose
    /// boundaries are cell edges no q6 lay on. The time-averaged reading uses exact sums: its
    /// error is zero.
    pub fn largest_error(&self, rule: &Order) -> f64 {
        let total = (self.cells.len()).max(1) as f64;
        if rule.scheme == Scheme::TimeAveraged {
            return 0.0;
        }
        let (mut cut, mut at_edges) = (Vec::new(), 0u64);
        for b in crate::analysis::order::q6_boundaries(rule) {
            let scaled = b / Q6_QUANTUM;
            if (scaled - scaled.round()).abs() < 1e-6 {
                let edge = scaled.round() as u32;
                at_edges += self
                    .edges
                    .iter()
                    .filter(|e| e.0 == edge)
                    .map(|e| e.1)
                    .sum::<u64>();
            } else if (0.0..=u16::MAX as f64).contains(&scaled) {
                cut.push(scaled.floor() as u16);
            }
        }
        let cut_samples = self.cells.iter().filter(|c| cut.contains(c)).count() as u64;
        (cut_samples + at_edges) as f64 / total
    }

    /// `f_hex` and `f_sq` of the window under `rule`, as the run's summary gives them: the
    /// mean of the per-cycle means, with their standard error. The time-averaged reading
    /// gives one value for the whole window (no block error).
    pub fn fractions(&self, rule: &Order) -> (Estimate, Estimate) {
        if rule.scheme == Scheme::TimeAveraged {
            let (hex, sq) = self.time_averaged(rule);
            let one = |v: f64| Estimate {
                mean: v,
                standard_error: None,
                blocks: 1,
            };
            return (one(hex), one(sq));
        }
        let per_cycle = self.samples_per_cycle.max(1);
        let blocks = self.samples().div_ceil(per_cycle);
        let (mut hex, mut sq) = (vec![0.0; blocks], vec![0.0; blocks]);
        for (k, (h, s)) in self.sample_fractions(rule).into_iter().enumerate() {
            hex[k / per_cycle] += h / per_cycle as f64;
            sq[k / per_cycle] += s / per_cycle as f64;
        }
        (Estimate::from_blocks(&hex), Estimate::from_blocks(&sq))
    }

    /// Per-sample `(f_hex, f_sq)` under `rule` (an instantaneous reading).
    pub fn sample_fractions(&self, rule: &Order) -> Vec<(f64, f64)> {
        let n = self.disks.max(1) as f64;
        (0..self.samples())
            .map(|k| {
                let (mut h, mut s) = (0usize, 0usize);
                for i in 0..self.disks {
                    match classify(self.disk(k, i), rule) {
                        OrderClass::Hexagonal => h += 1,
                        OrderClass::Square => s += 1,
                        OrderClass::Disordered => {}
                    }
                }
                (h as f64 / n, s as f64 / n)
            })
            .collect()
    }

    /// Each disk's class under the time-averaged reading of `rule` (see `Scheme`).
    pub fn time_averaged_classes(&self, rule: &Order) -> Vec<OrderClass> {
        self.sums
            .iter()
            .map(|d| self.time_averaged_class(time_average(d, rule), rule))
            .collect()
    }

    /// The class the time-averaged reading of `rule` gives a disk of this time average: its
    /// mean q6 and rounded mean neighbour count through `rule`'s windows, disordered when the
    /// disk had enough neighbours at less than half the window's samples.
    fn time_averaged_class(&self, average: TimeAverage, rule: &Order) -> OrderClass {
        let (Some(q6), Some(neighbors)) = (average.q6, average.neighbors) else {
            return OrderClass::Disordered;
        };
        if (2 * average.counted as usize) < self.samples() {
            return OrderClass::Disordered;
        }
        let windows = Order {
            scheme: Scheme::Windows,
            ..rule.clone()
        };
        classify(
            Bonds {
                q6,
                neighbors: neighbors.round() as usize,
                hexagonal_symmetry: true,
            },
            &windows,
        )
    }

    /// Every disk over the window under `rule`: the share of the samples at which the rule
    /// classes it hexagonal and square, its time average and the class the time-averaged
    /// reading gives it. A crystal that stays put has disks hexagonal at nearly every
    /// sample; order that moves from disk to disk has many disks hexagonal at some samples
    /// and few at most of them, which the time-averaged reading then reads as disordered.
    pub fn persistence(&self, rule: &Order) -> Vec<DiskPersistence> {
        let m = self.samples().max(1) as f64;
        (0..self.disks)
            .map(|i| {
                let (mut hex, mut sq) = (0usize, 0usize);
                for k in 0..self.samples() {
                    match classify(self.disk(k, i), rule) {
                        OrderClass::Hexagonal => hex += 1,
                        OrderClass::Square => sq += 1,
                        OrderClass::Disordered => {}
                    }
                }
                let average = time_average(&self.sums[i], rule);
                DiskPersistence {
                    hexagonal: hex as f64 / m,
                    square: sq as f64 / m,
                    time_averaged: self.time_averaged_class(average, rule),
                    average,
                }
            })
            .collect()
    }

    fn time_averaged(&self, rule: &Order) -> (f64, f64) {
        let classes = self.time_averaged_classes(rule);
        let n = self.disks.max(1) as f64;
        let count = |c| classes.iter().filter(|&&x| x == c).count() as f64 / n;
        (count(OrderClass::Hexagonal), count(OrderClass::Square))
    }
}

/// `f_hex` and `f_sq` of `frames` under `rule` computed from the positions, the way a record
/// would give them: the reference a record's reading is checked against.
pub fn fractions_of_frames(
    frames: &[(u64, Vec<Vec2>)],
    rule: &Order,
    samples_per_cycle: usize,
) -> Result<(Estimate, Estimate), String> {
    if rule.scheme == Scheme::TimeAveraged {
        let record = OrderRecord::from_frames(frames, rule.cutoff, samples_per_cycle)?;
        return Ok(record.fractions(rule));
    }
    let mut analysis = OrderAnalysis::default();
    let per_cycle = samples_per_cycle.max(1);
    let blocks = frames.len().div_ceil(per_cycle);
    let (mut hex, mut sq) = (vec![0.0; blocks], vec![0.0; blocks]);
    for (k, (_, positions)) in frames.iter().enumerate() {
        let orders = analysis.analyze(positions, rule);
        let n = orders.len().max(1) as f64;
        let count = |c| orders.iter().filter(|o| o.class == c).count() as f64 / n;
        hex[k / per_cycle] += count(OrderClass::Hexagonal) / per_cycle as f64;
        sq[k / per_cycle] += count(OrderClass::Square) / per_cycle as f64;
    }
    Ok((Estimate::from_blocks(&hex), Estimate::from_blocks(&sq)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::order::{reading, READINGS};
    use crate::io::order_record::{decode, encode};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Frames of a hexagonal patch, a square patch and a gas, each disk moved by noise that
    /// grows over the frames, so that every class and every boundary region is visited.
    fn frames() -> Vec<(u64, Vec<Vec2>)> {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut base = Vec::new();
        for i in 0..12 {
            for j in 0..12 {
                base.push(Vec2::new(
                    i as f64 + 0.5 * j as f64,
                    j as f64 * 0.75f64.sqrt(),
                ));
                base.push(Vec2::new(30.0 + i as f64, j as f64));
                base.push(Vec2::new(
                    60.0 + rng.gen_range(0.0..20.0),
                    rng.gen_range(0.0..20.0),
                ));
            }
        }
        (0..24)
            .map(|k| {
                let noise = 0.01 * k as f64;
                let positions = base
                    .iter()
                    .map(|p| {
                        *p + Vec2::new(rng.gen_range(-noise..=noise), rng.gen_range(-noise..=noise))
                    })
                    .collect();
                (100 * (k + 1) as u64, positions)
            })
            .collect()
    }

    /// Every named reading and a few of the family's windows read from the stored record
    /// give the fractions of the positions bit for bit: their boundaries are cell edges.
    #[test]
    fn a_record_reclassifies_bit_for_bit_like_the_frames_it_came_from() {
        let frames = frames();
        let record = OrderRecord::from_frames(&frames, 1.2, 4).unwrap();
        let stored = decode(&encode(&record)).unwrap();
        assert_eq!(stored, record);
        let mut rules: Vec<Order> = READINGS.iter().map(|r| reading(r).unwrap()).collect();
        for w in [0.005, 0.02, 0.045, 0.07] {
            for scheme in Scheme::ALL {
                rules.push(Order {
                    window: w,
                    scheme,
                    ..reading("coordination").unwrap()
                });
            }
        }
        let mut hexagonal_seen = false;
        for rule in &rules {
            assert_eq!(stored.largest_error(rule), 0.0, "{rule:?}");
            let (hex, sq) = stored.fractions(rule);
            let (fh, fs) = fractions_of_frames(&frames, rule, 4).unwrap();
            assert_eq!(hex, fh, "{rule:?}");
            assert_eq!(sq, fs, "{rule:?}");
            hexagonal_seen |= hex.mean > 0.1 && sq.mean > 0.1;
        }
        assert!(hexagonal_seen, "the frames exercise both ordered classes");
    }

    /// A window that is not a multiple of the cell width has a bound, and the bound holds.
    #[test]
    fn a_rule_between_cell_edges_gets_a_bound_that_holds() {
        let frames = frames();
        let record = OrderRecord::from_frames(&frames, 1.2, 4).unwrap();
        let rule = Order {
            window: 0.03001,
            ..reading("q6-value").unwrap()
        };
        let bound = record.largest_error(&rule);
        assert!(bound > 0.0);
        let (hex, _) = record.fractions(&rule);
        let (exact, _) = fractions_of_frames(&frames, &rule, 4).unwrap();
        assert!((hex.mean - exact.mean).abs() <= bound, "{bound}");
    }

    #[test]
    fn another_cutoff_is_refused_with_the_records_own() {
        let record = OrderRecord::from_frames(&frames()[..2], 1.2, 1).unwrap();
        let rule = Order {
            cutoff: 1.3,
            ..Order::default()
        };
        let why = record.refuses(&rule).unwrap();
        assert!(why.contains("1.2") && why.contains("1.3"), "{why}");
    }

    /// Three disks over four samples under the default reading: one hexagonal throughout,
    /// one hexagonal at every second sample and fluid between, one square throughout. The
    /// shares are what the samples say, their mean is the record's instantaneous f_hex, and
    /// the disk that is hexagonal half the time averages to a q6 between the classes' windows,
    /// so the time-averaged reading reads it as disordered.
    #[test]
    fn persistence_tells_a_crystal_that_stays_from_order_that_comes_and_goes() {
        let disk = |q6: f64, neighbors: usize| DiskOrder {
            q6,
            neighbors,
            hexagonal_symmetry: neighbors != 4,
            class: OrderClass::Disordered,
        };
        let mut record = OrderRecord::new(1.2, 2);
        for k in 0..4u64 {
            let coming = if k % 2 == 0 {
                disk(0.74, 6)
            } else {
                disk(0.30, 6)
            };
            record
                .push(100 * k, &[disk(0.74, 6), coming, disk(0.5863, 4)])
                .unwrap();
        }
        let rule = Order::default();
        let p = record.persistence(&rule);
        let shares: Vec<(f64, f64)> = p.iter().map(|d| (d.hexagonal, d.square)).collect();
        assert_eq!(shares, [(1.0, 0.0), (0.5, 0.0), (0.0, 1.0)]);
        assert_eq!(p[1].average.counted, 4);
        assert!((p[1].average.q6.unwrap() - 0.52).abs() < 1e-12);
        assert_eq!(p[1].average.neighbors, Some(6.0));
        let classes: Vec<OrderClass> = p.iter().map(|d| d.time_averaged).collect();
        assert_eq!(
            classes,
            [
                OrderClass::Hexagonal,
                OrderClass::Disordered,
                OrderClass::Square
            ]
        );
        assert_eq!(classes, record.time_averaged_classes(&rule));
        let (hex, sq) = record.fractions(&rule);
        assert!((hex.mean - 1.5 / 3.0).abs() < 1e-12 && (sq.mean - 1.0 / 3.0).abs() < 1e-12);
    }
}
