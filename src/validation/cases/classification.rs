//! Case 17: the default reading of the classification, chosen among the named readings and
//! their family on reference packings by the criterion of docs/MODEL.md ("The readings of the
//! classification, and how the default is chosen among them"), with its stability under
//! resampling of the references.

use super::super::packings::{
    crystallite, hard_disk_fluid, jammed_packing, jittered, noisy_lattice, polycrystal, Lattice,
    PeriodicPacking,
};
use super::super::CaseReport;
use crate::analysis::order::{classify, reading, OrderAnalysis, OrderClass, READINGS};
use crate::analysis::record::OrderRecord;
use crate::analysis::statistics::{mean, sample_sd};
use crate::config::{Config, Order, Scheme};
use crate::protocol::init::random_positions;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;

/// What a reference is for in the criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Criterion 1: at most 5 % ordered (plus two standard errors).
    Amorphous,
    /// Criterion 2: at least 95 % in this class (minus two standard errors).
    Crystalline(OrderClass),
    /// Criterion 3's first key.
    Crystallite,
    /// Criterion 3's second key: the lattices at 0.04σ.
    NoisyLattice(OrderClass),
    /// In the tables only.
    Information,
}

/// One unit of a reference: samples of the same disks, and which disks count.
pub struct Unit {
    pub record: OrderRecord,
    pub counted: Vec<bool>,
}

pub struct Reference {
    pub name: String,
    pub role: Role,
    pub units: Vec<Unit>,
}

/// `(f_hex, f_sq)` of one unit under `rule`, over its counted disks and all its samples (or,
/// time-averaged, over its counted disks' averages).
pub fn unit_rates(unit: &Unit, rule: &Order) -> (f64, f64) {
    let r = &unit.record;
    let (mut hex, mut sq, mut n) = (0usize, 0usize, 0usize);
    let mut count = |class| {
        n += 1;
        match class {
            OrderClass::Hexagonal => hex += 1,
            OrderClass::Square => sq += 1,
            OrderClass::Disordered => {}
        }
    };
    if rule.scheme == Scheme::TimeAveraged {
        for (i, class) in r.time_averaged_classes(rule).into_iter().enumerate() {
            if unit.counted[i] {
                count(class);
            }
        }
    } else {
        for k in 0..r.samples() {
            for i in (0..r.disks).filter(|&i| unit.counted[i]) {
                count(classify(r.disk(k, i), rule));
            }
        }
    }
    let n = n.max(1) as f64;
    (hex as f64 / n, sq as f64 / n)
}

/// Per unit, the quantity the criterion judges: the ordered fraction of an amorphous
/// reference, the own-class fraction of a crystalline one, f_hex of the crystallite.
fn judged(role: Role, rates: (f64, f64)) -> f64 {
    match role {
        Role::Amorphous => rates.0 + rates.1,
        Role::Crystalline(OrderClass::Hexagonal)
        | Role::NoisyLattice(OrderClass::Hexagonal)
        | Role::Crystallite => rates.0,
        Role::Crystalline(_) | Role::NoisyLattice(_) => rates.1,
        Role::Information => rates.0 + rates.1,
    }
}

/// Mean over the units and the standard error of that mean (0 for one unit).
fn mean_and_error(values: &[f64]) -> (f64, f64) {
    let se = sample_sd(values).map_or(0.0, |sd| sd / (values.len() as f64).sqrt());
    (mean(values), se)
}

/// The judged quantity of every reference's every unit under every rule: `[rule][ref][unit]`.
pub struct Table {
    pub rules: Vec<Order>,
    pub values: Vec<Vec<Vec<f64>>>,
    pub rates: Vec<Vec<(f64, f64)>>,
}

impl Table {
    pub fn new(references: &[Reference], rules: Vec<Order>) -> Table {
        let mut values = Vec::with_capacity(rules.len());
        let mut rates = Vec::with_capacity(rules.len());
        for rule in &rules {
            let mut per_ref = Vec::with_capacity(references.len());
            let mut mean_rates = Vec::with_capacity(references.len());
            for r in references {
                let unit_rates: Vec<(f64, f64)> =
                    r.units.iter().map(|u| unit_rates(u, rule)).collect();
                per_ref.push(unit_rates.iter().map(|&x| judged(r.role, x)).collect());
                let hex: Vec<f64> = unit_rates.iter().map(|x| x.0).collect();
                let sq: Vec<f64> = unit_rates.iter().map(|x| x.1).collect();
                mean_rates.push((mean(&hex), mean(&sq)));
            }
            values.push(per_ref);
            rates.push(mean_rates);
        }
        Table {
            rules,
            values,
            rates,
        }
    }
}

/// How far rule `k` is from meeting criteria 1 and 2: the largest excess over the bounds (an
/// ordered fraction + 2 s.e. above 5 %, an own class − 2 s.e. below 95 %) and where it is;
/// zero or less when it meets both.
pub fn shortfall(references: &[Reference], table: &Table, k: usize) -> (f64, String) {
    let mut worst = (f64::NEG_INFINITY, String::new());
    for (j, r) in references.iter().enumerate() {
        let (m, se) = mean_and_error(&table.values[k][j]);
        let excess = match r.role {
            Role::Amorphous => m + 2.0 * se - 0.05,
            Role::Crystalline(_) => 0.95 - (m - 2.0 * se),
            _ => continue,
        };
        if excess > worst.0 {
            worst = (excess, r.name.clone());
        }
    }
    worst
}

/// A criterion of this family: the margin in standard errors, the references it leaves out
/// of criteria 1 and 2, and the candidates it chooses among.
pub struct Criterion {
    pub margin: f64,
    pub left_out: Vec<usize>,
    pub candidates: Vec<usize>,
}

impl Criterion {
    /// Case 17's: two standard errors, every reference, every candidate.
    pub fn stated(table: &Table) -> Criterion {
        Criterion {
            margin: 2.0,
            left_out: Vec::new(),
            candidates: (0..table.rules.len()).collect(),
        }
    }

    /// Case 13's criterion on these references: no margin, without the dense fluid and the
    /// polycrystal, among the windows rules (its 56 candidates).
    pub fn case_13(references: &[Reference], table: &Table) -> Criterion {
        Criterion {
            margin: 0.0,
            left_out: references
                .iter()
                .enumerate()
                .filter(|(_, r)| r.name.contains("0.65") || r.name.contains("polycrystal"))
                .map(|(j, _)| j)
                .collect(),
            candidates: (0..table.rules.len())
                .filter(|&k| table.rules[k].scheme == Scheme::Windows)
                .collect(),
        }
    }
}

/// Whether rule `k` meets criteria 1 and 2 of `criterion`, on the units chosen by `units`
/// (all units, or a bootstrap resample: `[ref] -> unit indices`).
fn admissible_by(
    criterion: &Criterion,
    references: &[Reference],
    table: &Table,
    k: usize,
    units: &[Vec<usize>],
) -> bool {
    references.iter().enumerate().all(|(j, r)| {
        if criterion.left_out.contains(&j) {
            return true;
        }
        let v: Vec<f64> = units[j].iter().map(|&u| table.values[k][j][u]).collect();
        let (m, se) = mean_and_error(&v);
        match r.role {
            Role::Amorphous => m + criterion.margin * se <= 0.05,
            Role::Crystalline(_) => m - criterion.margin * se >= 0.95,
            _ => true,
        }
    })
}

/// Whether rule `k` meets case 17's criteria 1 and 2 on `units`.
fn admissible(references: &[Reference], table: &Table, k: usize, units: &[Vec<usize>]) -> bool {
    admissible_by(&Criterion::stated(table), references, table, k, units)
}

fn key_mean(
    references: &[Reference],
    table: &Table,
    k: usize,
    units: &[Vec<usize>],
    role: fn(Role) -> bool,
) -> f64 {
    references
        .iter()
        .enumerate()
        .filter(|(_, r)| role(r.role))
        .map(|(j, _)| {
            let v: Vec<f64> = units[j].iter().map(|&u| table.values[k][j][u]).collect();
            mean(&v)
        })
        .fold(f64::INFINITY, f64::min)
}

fn scheme_rank(s: Scheme) -> usize {
    Scheme::ALL.iter().position(|&x| x == s).expect("a scheme")
}

/// The width criterion 3 compares: the window, or 0.077 for the nearest scheme.
fn width(rule: &Order) -> f64 {
    if rule.scheme == Scheme::Nearest {
        0.077
    } else {
        rule.window
    }
}

/// The index of the rule `criterion` picks on `units`, if any is admissible.
fn pick_on(
    criterion: &Criterion,
    references: &[Reference],
    table: &Table,
    units: &[Vec<usize>],
) -> Option<usize> {
    criterion
        .candidates
        .iter()
        .copied()
        .filter(|&k| admissible_by(criterion, references, table, k, units))
        .max_by(|&a, &b| {
            let key = |k: usize| {
                let rule = &table.rules[k];
                (
                    key_mean(references, table, k, units, |r| r == Role::Crystallite),
                    key_mean(references, table, k, units, |r| {
                        matches!(r, Role::NoisyLattice(_))
                    }),
                    -width(rule),
                    rule.hexagonal_min_neighbors,
                    rule.square_exactly_four,
                    std::cmp::Reverse(scheme_rank(rule.scheme)),
                )
            };
            let (x, y) = (key(a), key(b));
            x.0.total_cmp(&y.0)
                .then(x.1.total_cmp(&y.1))
                .then(x.2.total_cmp(&y.2))
                .then(x.3.cmp(&y.3))
                .then(x.4.cmp(&y.4))
                .then(x.5.cmp(&y.5))
        })
}

fn all_units(references: &[Reference]) -> Vec<Vec<usize>> {
    references
        .iter()
        .map(|r| (0..r.units.len()).collect())
        .collect()
}

/// The rule the criterion picks.
pub fn pick(criterion: &Criterion, references: &[Reference], table: &Table) -> Option<Order> {
    pick_on(criterion, references, table, &all_units(references)).map(|k| table.rules[k].clone())
}

/// How often the criterion picks each rule over `resamples` bootstrap resamples of every
/// reference's units: `(rule, times)`, most often first.
pub fn stability(
    criterion: &Criterion,
    references: &[Reference],
    table: &Table,
    resamples: usize,
) -> Vec<(Option<Order>, usize)> {
    let mut rng = ChaCha8Rng::seed_from_u64(1717);
    let mut counts: Vec<(Option<usize>, usize)> = Vec::new();
    for _ in 0..resamples {
        let units: Vec<Vec<usize>> = references
            .iter()
            .map(|r| {
                let n = r.units.len();
                (0..n).map(|_| rng.gen_range(0..n)).collect()
            })
            .collect();
        let picked = pick_on(criterion, references, table, &units);
        match counts.iter_mut().find(|c| c.0 == picked) {
            Some(c) => c.1 += 1,
            None => counts.push((picked, 1)),
        }
    }
    counts.sort_by_key(|c| std::cmp::Reverse(c.1));
    counts
        .into_iter()
        .map(|(k, n)| (k.map(|k| table.rules[k].clone()), n))
        .collect()
}

/// Every candidate of the criterion: windows, two-stage and time-averaged with windows
/// ±0.01 … ±0.07, and nearest, each with the eight neighbour conditions; cutoff 1.2, N_b ≥ 3.
pub fn candidates() -> Vec<Order> {
    let mut rules = Vec::new();
    for scheme in Scheme::ALL {
        for square_exactly_four in [false, true] {
            for hexagonal_min_neighbors in 3..=6 {
                let widths: Vec<f64> = if scheme == Scheme::Nearest {
                    vec![0.03]
                } else {
                    (1..=7).map(|w| w as f64 / 100.0).collect()
                };
                for window in widths {
                    rules.push(Order {
                        window,
                        hexagonal_min_neighbors,
                        square_exactly_four,
                        scheme,
                        ..reading("q6-value").expect("a reading")
                    });
                }
            }
        }
    }
    rules
}

/// A rule in words, for tables: `two-stage ±0.03, hex N_b ≥ 6, sq N_b = 4`.
pub fn describe(rule: &Order) -> String {
    let width = match rule.scheme {
        Scheme::Nearest => String::new(),
        _ => format!(" ±{:.2}", rule.window),
    };
    format!(
        "{}{width}, hex N_b ≥ {}, sq N_b {}",
        rule.scheme.name(),
        rule.hexagonal_min_neighbors.max(rule.min_neighbors),
        if rule.square_exactly_four {
            "= 4".to_string()
        } else {
            format!("≥ {}", rule.min_neighbors)
        }
    )
}

fn periodic_unit(
    samples: &[PeriodicPacking],
    counted: Option<Vec<bool>>,
    analysis: &mut OrderAnalysis,
) -> Unit {
    let rule = reading("q6-value").expect("a reading");
    let mut record = OrderRecord::new(rule.cutoff, samples.len());
    for (k, p) in samples.iter().enumerate() {
        record
            .push(k as u64, &p.orders(&rule, analysis))
            .expect("the same disks in every sample");
    }
    let n = record.disks;
    Unit {
        record,
        counted: counted.unwrap_or_else(|| vec![true; n]),
    }
}

/// The references of the criterion, from fixed seeds.
pub fn references() -> Vec<Reference> {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut analysis = OrderAnalysis::default();
    let rule = reading("q6-value").expect("a reading");
    let mut refs = Vec::new();
    let gas = (1..=8)
        .map(|seed| {
            let config = Config {
                seed,
                ..Config::default()
            };
            let positions = random_positions(&config).expect("the paper's N = 250 places");
            let mut record = OrderRecord::new(rule.cutoff, 1);
            record
                .push(0, &analysis.analyze(&positions, &rule))
                .expect("one sample");
            Unit {
                counted: vec![true; record.disks],
                record,
            }
        })
        .collect();
    refs.push(Reference {
        name: "random gas, N = 250".into(),
        role: Role::Amorphous,
        units: gas,
    });
    for (phi, burn_in, spacing) in [(0.4165, 300, 25), (0.65, 600, 100)] {
        let units = (0..4)
            .map(|_| {
                let chain = hard_disk_fluid(20, phi, burn_in, 10, spacing, &mut rng);
                periodic_unit(&chain, None, &mut analysis)
            })
            .collect();
        refs.push(Reference {
            name: format!("hard-disk fluid, φ = {phi}"),
            role: Role::Amorphous,
            units,
        });
    }
    let jammed = (0..16)
        .map(|_| {
            let p = jammed_packing(400, 0.86, true, &mut rng);
            periodic_unit(&[p], None, &mut analysis)
        })
        .collect();
    refs.push(Reference {
        name: "jammed bidisperse 1 : 1.4".into(),
        role: Role::Amorphous,
        units: jammed,
    });
    for (lattice, class) in [
        (Lattice::Hexagonal, OrderClass::Hexagonal),
        (Lattice::Square, OrderClass::Square),
    ] {
        for noise in [0.02, 0.04, 0.06] {
            let units = (0..4)
                .map(|_| {
                    let draws: Vec<PeriodicPacking> = (0..4)
                        .map(|_| noisy_lattice(lattice, 20, noise, &mut rng))
                        .collect();
                    periodic_unit(&draws, None, &mut analysis)
                })
                .collect();
            let role = if noise == 0.02 {
                Role::Crystalline(class)
            } else if noise == 0.04 {
                Role::NoisyLattice(class)
            } else {
                Role::Information
            };
            refs.push(Reference {
                name: format!("{} lattice, s = {noise:.2}σ", class.name()),
                role,
                units,
            });
        }
    }
    let mut interior_units = Vec::new();
    let mut boundary_units = Vec::new();
    for _ in 0..4 {
        let (sites, grain) = polycrystal(30.0, 6, &mut rng);
        let draws: Vec<PeriodicPacking> =
            (0..4).map(|_| jittered(&sites, 0.02, &mut rng)).collect();
        let interior: Vec<bool> = (0..sites.positions.len())
            .map(|i| {
                (0..sites.positions.len()).all(|j| {
                    grain[j] == grain[i]
                        || sites
                            .separation(sites.positions[i], sites.positions[j])
                            .norm()
                            > 2.0
                })
            })
            .collect();
        let boundary: Vec<bool> = interior.iter().map(|x| !x).collect();
        interior_units.push(periodic_unit(&draws, Some(interior), &mut analysis));
        boundary_units.push(periodic_unit(&draws, Some(boundary), &mut analysis));
    }
    refs.push(Reference {
        name: "polycrystal interior, s = 0.02σ".into(),
        role: Role::Crystalline(OrderClass::Hexagonal),
        units: interior_units,
    });
    refs.push(Reference {
        name: "polycrystal grain boundaries".into(),
        role: Role::Information,
        units: boundary_units,
    });
    let mut record = OrderRecord::new(rule.cutoff, 1);
    record
        .push(0, &analysis.analyze(&crystallite(9, 0.0, &mut rng), &rule))
        .expect("one sample");
    refs.push(Reference {
        name: "hexagonal crystallite, 271 disks".into(),
        role: Role::Crystallite,
        units: vec![Unit {
            counted: vec![true; record.disks],
            record,
        }],
    });
    refs
}

/// The table of every reference under the given rules: `f_hex / f_sq` (means over the units),
/// with the criterion's margin in brackets where it applies.
pub fn table(references: &[Reference], table: &Table, rows: &[(usize, String)]) -> String {
    let mut md = String::from("| rule | ");
    for r in references {
        let _ = write!(md, "{} | ", r.name);
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(references.len()));
    md.push('\n');
    let units = all_units(references);
    for (k, label) in rows {
        let mark = if admissible(references, table, *k, &units) {
            " ✓"
        } else {
            ""
        };
        let _ = write!(md, "| {label}{mark} | ");
        for (j, r) in references.iter().enumerate() {
            let (hex, sq) = table.rates[*k][j];
            let (m, se) = mean_and_error(&table.values[*k][j]);
            match r.role {
                Role::Amorphous => {
                    let _ = write!(md, "{hex:.3} / {sq:.3} ({:.3}) | ", m + 2.0 * se);
                }
                Role::Crystalline(_) => {
                    let _ = write!(md, "{hex:.3} / {sq:.3} ({:.3}) | ", m - 2.0 * se);
                }
                _ => {
                    let _ = write!(md, "{hex:.3} / {sq:.3} | ");
                }
            }
        }
        md.push('\n');
    }
    md
}

pub fn run(report: &mut CaseReport) {
    let refs = references();
    let rules = candidates();
    let table_all = Table::new(&refs, rules);
    let stated = Criterion::stated(&table_all);
    let picked = pick(&stated, &refs, &table_all);
    let default = Order::default();
    // The default follows the criterion: the rule it picks, or, where it admits none, the
    // default it did not replace (case 13's pick, which case 13 checks).
    report.check_true(
        format!(
            "the default ({}) is the criterion's pick, or the criterion picks none; it picks {}",
            describe(&default),
            picked.as_ref().map_or("none".to_string(), describe)
        ),
        picked.as_ref().is_none_or(|p| *p == default),
    );
    let mut closest: Vec<(f64, String, usize)> = (0..table_all.rules.len())
        .map(|k| {
            let (excess, at) = shortfall(&refs, &table_all, k);
            (excess, at, k)
        })
        .collect();
    closest.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut lines = String::new();
    for (excess, at, k) in closest.iter().take(6) {
        let _ = writeln!(
            lines,
            "- {}: {} by {:.3} ({at})",
            describe(&table_all.rules[*k]),
            if *excess > 0.0 {
                "misses"
            } else {
                "meets, margin"
            },
            excess.abs()
        );
    }
    for name in READINGS {
        let rule = reading(name).expect("a reading");
        if let Some(k) = table_all.rules.iter().position(|r| *r == rule) {
            let (excess, at) = shortfall(&refs, &table_all, k);
            let _ = writeln!(
                lines,
                "- the {name} reading: {} by {:.3} ({at})",
                if excess > 0.0 {
                    "misses"
                } else {
                    "meets, margin"
                },
                excess.abs()
            );
        }
    }
    report.notes.push(format!(
        "**Closest to the criterion** (the largest excess over criteria 1 and 2 and the reference \
         where it is; the six closest candidates, then the named readings):\n\n{lines}"
    ));
    let resamples = 200;
    let stable = stability(&stated, &refs, &table_all, resamples);
    let same = stable
        .iter()
        .find(|(r, _)| *r == picked)
        .map_or(0, |(_, n)| *n);
    let others: Vec<String> = stable
        .iter()
        .filter(|(r, _)| *r != picked)
        .take(4)
        .map(|(r, n)| format!("{} ({n})", r.as_ref().map_or("none".to_string(), describe)))
        .collect();
    let what = picked
        .as_ref()
        .map_or("admit no rule either".to_string(), |p| {
            format!("pick {}", describe(p))
        });
    report.notes.push(format!(
        "**Stability**: of {resamples} bootstrap resamples of the references' units, {same} \
         {what}; the others pick {}.",
        if others.is_empty() {
            "nothing else".to_string()
        } else {
            others.join(", ")
        }
    ));
    // Case 13's criterion (no margin, without the two references added here, among its 56
    // windows rules) under the same resampling: how often it picks its own rule.
    let old = Criterion::case_13(&refs, &table_all);
    let old_pick = pick(&old, &refs, &table_all);
    let old_stable = stability(&old, &refs, &table_all, resamples);
    let summary: Vec<String> = old_stable
        .iter()
        .map(|(r, n)| format!("{} ({n})", r.as_ref().map_or("none".to_string(), describe)))
        .collect();
    report.notes.push(format!(
        "**Case 13's criterion on these references** (no margin, without the dense fluid and \
         the polycrystal, among its 56 windows rules) picks {}; over the same {resamples} \
         resamples it picks {}.",
        old_pick.as_ref().map_or("none".to_string(), describe),
        summary.join(", ")
    ));
    let mut rows: Vec<(usize, String)> = Vec::new();
    for name in READINGS {
        let rule = reading(name).expect("a reading");
        if let Some(k) = table_all.rules.iter().position(|r| *r == rule) {
            rows.push((k, format!("**{name}**")));
        }
    }
    if let Some(p) = &picked {
        if let Some(k) = table_all.rules.iter().position(|r| r == p) {
            rows.push((k, format!("{} **(picked)**", describe(p))));
        }
    }
    if let Some((_, _, k)) = closest.first() {
        rows.push((*k, format!("{} (closest)", describe(&table_all.rules[*k]))));
    }
    let admissible_count = (0..table_all.rules.len())
        .filter(|&k| admissible(&refs, &table_all, k, &all_units(&refs)))
        .count();
    report.notes.push(format!(
        "**The named readings and the pick on every reference** (f_hex / f_sq, means over the \
         units; in brackets the criterion's bound: ordered fraction + 2 s.e. on an amorphous \
         reference, own class − 2 s.e. on a crystalline one; ✓ meets criteria 1 and 2; \
         {admissible_count} of {} candidates do):\n\n{}",
        table_all.rules.len(),
        table(&refs, &table_all, &rows)
    ));
}
