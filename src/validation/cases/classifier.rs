//! Case 13: the q6 classification rule, chosen by a criterion stated in advance on reference
//! packings the engine did not make, and never on the paper's numbers.

use super::super::packings::{
    crystallite, hard_disk_fluid, jammed_packing, noisy_lattice, Lattice, PeriodicPacking,
};
use super::super::CaseReport;
use crate::analysis::order::{classify, DiskOrder, OrderAnalysis, OrderClass};
use crate::config::{Config, Order, Scheme};
use crate::protocol::init::random_positions;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;

/// What a reference is for in the criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Criterion 1: at most 5 % ordered.
    Amorphous,
    /// Criterion 2 (noise 0.02σ): at least 95 % in its own class.
    Lattice(OrderClass),
    /// Criterion 3, first key: the crystallite's hexagonal fraction.
    Crystallite,
    /// Criterion 3, second key (noise 0.04σ): the own-class fraction.
    NoisyLattice(OrderClass),
    /// In the table only.
    Information,
}

/// One reference packing: its disks' q6 and neighbour counts, pooled over its samples.
#[derive(Debug, Clone)]
pub struct Reference {
    pub name: String,
    pub role: Role,
    pub disks: Vec<DiskOrder>,
}

impl Reference {
    /// `(f_hex, f_sq)` under `rule`.
    pub fn rates(&self, rule: &Order) -> (f64, f64) {
        let n = self.disks.len().max(1) as f64;
        let (mut hex, mut sq) = (0usize, 0usize);
        for d in &self.disks {
            match classify(d.bonds(), rule) {
                OrderClass::Hexagonal => hex += 1,
                OrderClass::Square => sq += 1,
                OrderClass::Disordered => {}
            }
        }
        (hex as f64 / n, sq as f64 / n)
    }

    fn own_class(&self, rule: &Order, class: OrderClass) -> f64 {
        let (hex, sq) = self.rates(rule);
        if class == OrderClass::Hexagonal {
            hex
        } else {
            sq
        }
    }
}

/// Every candidate rule: cutoff 1.2 and N_b ≥ 3 fixed, windows ±0.01 … ±0.07, a hexagonal
/// disk with at least 3 … 6 neighbours, a square one with at least 3 or exactly 4.
pub fn candidates() -> Vec<Order> {
    let mut rules = Vec::new();
    for square_exactly_four in [false, true] {
        for hexagonal_min_neighbors in 3..=6 {
            for w in 1..=7 {
                rules.push(Order {
                    window: w as f64 / 100.0,
                    hexagonal_min_neighbors,
                    square_exactly_four,
                    ..legacy(0.07)
                });
            }
        }
    }
    rules
}

/// The rule of the earlier reports: `N_b ≥ 3` for both classes, window `±w`.
pub fn legacy(window: f64) -> Order {
    Order {
        cutoff: 1.2,
        hexagonal_q6: 0.7408,
        square_q6: 0.5863,
        window,
        min_neighbors: 3,
        hexagonal_min_neighbors: 3,
        square_exactly_four: false,
        scheme: Scheme::Windows,
    }
}

/// The rule in words, for tables: `±0.04, hex N_b ≥ 6, sq N_b = 4`.
pub fn describe(rule: &Order) -> String {
    format!(
        "±{:.2}, hex N_b ≥ {}, sq N_b {}",
        rule.window,
        rule.hexagonal_min_neighbors.max(rule.min_neighbors),
        if rule.square_exactly_four {
            "= 4".to_string()
        } else {
            format!("≥ {}", rule.min_neighbors)
        }
    )
}

/// Per-disk q6 and neighbour counts (classes are recomputed per rule).
fn analyse_periodic(packings: &[PeriodicPacking], analysis: &mut OrderAnalysis) -> Vec<DiskOrder> {
    let rule = legacy(0.07);
    packings
        .iter()
        .flat_map(|p| p.orders(&rule, analysis))
        .collect()
}

/// The reference packings of the case file, from fixed seeds.
pub struct ReferenceSet {
    pub references: Vec<Reference>,
    /// The fluid samples at φ = 0.4165 and the bidisperse jammed packings, for the checks of
    /// the references themselves.
    pub fluid: Vec<PeriodicPacking>,
    pub jammed: Vec<PeriodicPacking>,
}

pub fn reference_set() -> ReferenceSet {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut analysis = OrderAnalysis::default();
    let rule = legacy(0.07);
    let mut references = Vec::new();
    let mut add = |name: String, role: Role, disks: Vec<DiskOrder>| {
        references.push(Reference { name, role, disks });
    };

    let mut gas = Vec::new();
    for seed in 1..=8 {
        let config = Config {
            seed,
            ..Config::default()
        };
        let positions = random_positions(&config).expect("the paper's N = 250 places");
        gas.extend(analysis.analyze(&positions, &rule));
    }
    add(
        "random gas, N = 250 (f_f 0.4165)".into(),
        Role::Amorphous,
        gas,
    );
    let fluid = hard_disk_fluid(20, 0.4165, 300, 40, 25, &mut rng);
    add(
        "hard-disk fluid, φ = 0.4165".into(),
        Role::Amorphous,
        analyse_periodic(&fluid, &mut analysis),
    );
    let jammed: Vec<PeriodicPacking> = (0..16)
        .map(|_| jammed_packing(400, 0.86, true, &mut rng))
        .collect();
    add(
        "jammed bidisperse 1 : 1.4".into(),
        Role::Amorphous,
        analyse_periodic(&jammed, &mut analysis),
    );
    for (lattice, class) in [
        (Lattice::Hexagonal, OrderClass::Hexagonal),
        (Lattice::Square, OrderClass::Square),
    ] {
        for noise in [0.0, 0.02, 0.04, 0.06, 0.08] {
            let samples: Vec<PeriodicPacking> = (0..4)
                .map(|_| noisy_lattice(lattice, 20, noise, &mut rng))
                .collect();
            let role = if noise == 0.02 {
                Role::Lattice(class)
            } else if noise == 0.04 {
                Role::NoisyLattice(class)
            } else {
                Role::Information
            };
            add(
                format!("{} lattice, s = {noise:.2}σ", class.name()),
                role,
                analyse_periodic(&samples, &mut analysis),
            );
        }
    }
    add(
        "hexagonal crystallite, 271 disks".into(),
        Role::Crystallite,
        analysis.analyze(&crystallite(9, 0.0, &mut rng), &rule),
    );
    let dense = hard_disk_fluid(20, 0.65, 600, 2, 200, &mut rng);
    add(
        "hard-disk fluid, φ = 0.65".into(),
        Role::Information,
        analyse_periodic(&dense, &mut analysis),
    );
    let mono: Vec<PeriodicPacking> = (0..2)
        .map(|_| jammed_packing(400, 0.86, false, &mut rng))
        .collect();
    add(
        "jammed monodisperse".into(),
        Role::Information,
        analyse_periodic(&mono, &mut analysis),
    );
    ReferenceSet {
        references,
        fluid,
        jammed,
    }
}

/// Whether `rule` meets criteria 1 and 2.
pub fn admissible(references: &[Reference], rule: &Order) -> bool {
    references.iter().all(|r| match r.role {
        Role::Amorphous => {
            let (hex, sq) = r.rates(rule);
            hex + sq <= 0.05
        }
        Role::Lattice(class) => r.own_class(rule, class) >= 0.95,
        _ => true,
    })
}

/// Criterion 3's keys of a rule: crystallite hexagonal fraction, the worse lattice at
/// s = 0.04σ, minus the window (narrower wins), then the hexagonal neighbour count (stricter
/// wins) and the square one.
fn ranking(references: &[Reference], rule: &Order) -> (f64, f64, f64, usize, bool) {
    let crystal = references
        .iter()
        .filter(|r| r.role == Role::Crystallite)
        .map(|r| r.rates(rule).0)
        .fold(f64::INFINITY, f64::min);
    let noisy = references
        .iter()
        .filter_map(|r| match r.role {
            Role::NoisyLattice(class) => Some(r.own_class(rule, class)),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    (
        crystal,
        noisy,
        -rule.window,
        rule.hexagonal_min_neighbors,
        rule.square_exactly_four,
    )
}

/// The rule the criterion picks, if any candidate is admissible.
pub fn pick(references: &[Reference], rules: &[Order]) -> Option<Order> {
    rules
        .iter()
        .filter(|r| admissible(references, r))
        .max_by(|a, b| {
            let (x, y) = (ranking(references, a), ranking(references, b));
            x.0.total_cmp(&y.0)
                .then(x.1.total_cmp(&y.1))
                .then(x.2.total_cmp(&y.2))
                .then(x.3.cmp(&y.3))
                .then(x.4.cmp(&y.4))
        })
        .cloned()
}

/// The table of every reference under the given rules, `f_hex / f_sq`, in Markdown.
pub fn table(references: &[Reference], rules: &[Order], marks: &[(&Order, &str)]) -> String {
    let mut md = String::from("| rule | ");
    for r in references {
        let _ = write!(md, "{} | ", r.name);
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(references.len()));
    md.push('\n');
    for rule in rules {
        let mark: String = marks
            .iter()
            .filter(|(r, _)| *r == rule)
            .map(|(_, m)| format!(" **{m}**"))
            .collect();
        let admissible = if admissible(references, rule) {
            " ✓"
        } else {
            ""
        };
        let _ = write!(md, "| {}{admissible}{mark} | ", describe(rule));
        for r in references {
            let (hex, sq) = r.rates(rule);
            let _ = write!(md, "{hex:.3} / {sq:.3} | ");
        }
        md.push('\n');
    }
    md
}

/// Henderson's contact value of the hard-disk pair distribution at area fraction `phi`.
pub fn henderson_contact_value(phi: f64) -> f64 {
    (1.0 - 7.0 * phi / 16.0) / (1.0 - phi).powi(2)
}

/// g(r) of hard disks (σ = 1) in bins of width `dr` from 1, extrapolated linearly to r = 1
/// by a least-squares line through the bin centres; the packings share one density.
pub fn contact_value(packings: &[PeriodicPacking], bins: usize, dr: f64) -> f64 {
    let mut counts = vec![0usize; bins];
    let mut disks = 0usize;
    let mut density = 0.0;
    for p in packings {
        let n = p.positions.len();
        disks += n;
        density = n as f64 / (p.size.x * p.size.y);
        for i in 0..n {
            for j in i + 1..n {
                let d = p.separation(p.positions[i], p.positions[j]);
                let bin = ((d.norm() - 1.0) / dr).floor();
                if bin >= 0.0 && (bin as usize) < bins {
                    counts[bin as usize] += 1;
                }
            }
        }
    }
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for (k, &count) in counts.iter().enumerate() {
        let (r0, r1) = (1.0 + k as f64 * dr, 1.0 + (k + 1) as f64 * dr);
        let shell = std::f64::consts::PI * (r1 * r1 - r0 * r0);
        // Each pair counted once: 2 count / (N ρ shell).
        xs.push(0.5 * (r0 + r1));
        ys.push(2.0 * count as f64 / (disks as f64 * density * shell));
    }
    super::super::fit::line(&xs, &ys).map_or(f64::NAN, |f| f.intercept + f.slope)
}

/// Overlapping neighbours of every disk of a packing.
pub fn overlap_counts(packing: &PeriodicPacking) -> Vec<usize> {
    let n = packing.positions.len();
    let mut overlaps = vec![0usize; n];
    for i in 0..n {
        for j in i + 1..n {
            let d = 0.5 * (packing.diameters[i] + packing.diameters[j]);
            let r = packing.separation(packing.positions[i], packing.positions[j]);
            if r.norm() < d {
                overlaps[i] += 1;
                overlaps[j] += 1;
            }
        }
    }
    overlaps
}

pub fn run(report: &mut CaseReport) {
    let set = reference_set();
    let refs = &set.references;

    // The references themselves.
    let phi = 0.4165;
    report.check(
        format!("hard-disk fluid φ = {phi}: contact value g(σ+), Henderson"),
        henderson_contact_value(phi),
        contact_value(&set.fluid, 4, 0.025),
        "contact_value",
    );
    // Rattlers (fewer than 3 overlaps) carry no load; the rest must be isostatic or more.
    let (fewest, rattlers) = set
        .jammed
        .iter()
        .map(|p| {
            let held: Vec<usize> = overlap_counts(p).into_iter().filter(|&z| z >= 3).collect();
            let mean = held.iter().sum::<usize>() as f64 / held.len().max(1) as f64;
            (mean, p.positions.len() - held.len())
        })
        .fold((f64::INFINITY, 0), |(m, r), (mean, rat)| {
            (m.min(mean), r + rat)
        });
    report.check(
        format!(
            "jammed packings: smallest mean overlaps per non-rattler of {} ({rattlers} rattlers in all) ≥ 4",
            set.jammed.len()
        ),
        4.0,
        fewest,
        "jammed_contacts",
    );

    // The criterion.
    let rules = candidates();
    let picked = pick(refs, &rules);
    let default = Order::default();
    report.check_true(
        format!(
            "the criterion picks the default rule ({}); it picks {}",
            describe(&default),
            picked.as_ref().map_or("none".to_string(), describe)
        ),
        picked.as_ref() == Some(&default),
    );
    for r in refs {
        let (hex, sq) = r.rates(&default);
        match r.role {
            Role::Amorphous => report.check(
                format!("{}: ordered fraction f_hex + f_sq, default rule", r.name),
                0.0,
                hex + sq,
                "amorphous_ordered",
            ),
            Role::Lattice(class) => report.check(
                format!("{}: fraction in its own class, default rule", r.name),
                1.0,
                r.own_class(&default, class),
                "lattice_recognised",
            ),
            _ => {}
        }
    }
    let admissible_count = rules.iter().filter(|r| admissible(refs, r)).count();
    report.notes.push(format!(
        "**Every candidate rule on every reference** (f_hex / f_sq; ✓ marks the {admissible_count} \
         rules that meet criteria 1 and 2; the rule the criterion picks and the earlier \
         reports' ±0.03 and ±0.07 rules are marked):\n\n{}",
        table(
            refs,
            &rules,
            &[
                (&default, "default (picked)"),
                (&legacy(0.03), "earlier ±0.03"),
                (&legacy(0.07), "earlier ±0.07"),
            ]
        )
    ));
}
