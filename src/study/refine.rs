//! Adaptive refinement of a contour: the points a sweep adds, round by round, where two
//! neighbouring points straddle a level of a quantity (the paper's region boundaries: the
//! ordered fraction 0.25 dry, 0.6 wet).
//!
//! The grid is the sweep file's coarse values (`coarse` of each `[[vary]]` axis). A *line*
//! runs along one axis with every other axis at one of its coarse values; the points on a
//! line are the coarse ones and those refinement added on it. Each round looks at every line:
//!
//! 1. two neighbours on it whose seed means lie on either side of the level (one `>=`, one
//!    `<`) and are further apart than the axis's `resolution` get the point halfway between
//!    them, with the sweep's seeds (bisection);
//! 2. a pair closer than that is a *bracket*: the crossing lies between its ends, at the
//!    linear interpolation of the two means, with an error from their seed scatter (standard
//!    errors of the means, carried through the interpolation). Until that error is known
//!    (two seeds at both ends) and within the axis's `error`, each end with fewer than
//!    `max_seeds` seeds gets its next seed.
//!
//! A round adds nothing once every bracket is resolved (or its ends have `max_seeds`
//! seeds): the refinement has converged. The plan of each round is a pure function of the
//! finished results (values and seeds at their coordinates, not the order they finished
//! in), so shards, restarts and several processes on one folder plan the same points.

use crate::study::{Plan, Point};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The quantities a contour can follow.
pub const QUANTITIES: [&str; 3] = ["f_ordered", "f_hex", "f_sq"];

/// A sweep file's `[refine]` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefineSpec {
    /// `f_ordered` (f_hex + f_sq, the paper's dashed lines), `f_hex` or `f_sq`.
    pub quantity: String,
    /// The contour: where the quantity crosses this value.
    pub level: f64,
    /// Per axis: bisect until neighbours across the contour are at most this far apart.
    pub resolution: BTreeMap<String, f64>,
    /// Per axis: add seeds at a bracket's ends until the crossing's standard error is at
    /// most this.
    pub error: BTreeMap<String, f64>,
    /// The most seeds a point next to the contour gets.
    #[serde(default = "RefineSpec::default_max_seeds")]
    pub max_seeds: usize,
}

impl RefineSpec {
    fn default_max_seeds() -> usize {
        3
    }

    /// Check the section against the sweep's axes (their keys as written).
    pub fn check(&self, axes: &[&str], origin: &str) -> Result<(), String> {
        if !QUANTITIES.contains(&self.quantity.as_str()) {
            return Err(format!(
                "{origin}: [refine] quantity = \"{}\": not a quantity a contour can follow; \
                 expected one of {}",
                self.quantity,
                QUANTITIES.join(", ")
            ));
        }
        // Every quantity is a fraction of the disks: a level at 0 or 1 or outside has no
        // two sides to straddle.
        if !(self.level > 0.0 && self.level < 1.0) {
            return Err(format!(
                "{origin}: [refine] level = {}: {} lies in [0, 1], so a contour needs a level \
                 strictly between 0 and 1",
                self.level, self.quantity
            ));
        }
        if axes.is_empty() {
            return Err(format!(
                "{origin}: [refine] needs at least one [[vary]] axis to refine along"
            ));
        }
        for (name, table) in [("resolution", &self.resolution), ("error", &self.error)] {
            for key in axes {
                match table.get(*key) {
                    Some(v) if v.is_finite() && *v > 0.0 => {}
                    Some(v) => {
                        return Err(format!(
                            "{origin}: [refine] {name}.{key} = {v}: must be a positive number"
                        ))
                    }
                    None => {
                        return Err(format!(
                            "{origin}: [refine] {name} gives no value for the axis `{key}`; \
                             give one for every [[vary]] axis ({})",
                            axes.join(", ")
                        ))
                    }
                }
            }
            if let Some(extra) = table.keys().find(|k| !axes.contains(&k.as_str())) {
                return Err(format!(
                    "{origin}: [refine] {name}.{extra}: `{extra}` is not a [[vary]] axis of \
                     this sweep ({})",
                    axes.join(", ")
                ));
            }
        }
        if self.max_seeds < 2 {
            return Err(format!(
                "{origin}: [refine] max_seeds = {}: at least 2, since a crossing's error comes \
                 from the seed scatter",
                self.max_seeds
            ));
        }
        Ok(())
    }

    /// The refined quantity of one run.
    pub fn value_of(&self, f_hex: f64, f_sq: f64) -> f64 {
        match self.quantity.as_str() {
            "f_hex" => f_hex,
            "f_sq" => f_sq,
            _ => f_hex + f_sq,
        }
    }
}

/// The coarse grid the lines run through: the axes' keys and their coarse values.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    pub keys: Vec<String>,
    pub coarse: Vec<Vec<f64>>,
}

impl Lattice {
    /// The position of an axis among the keys, by symbol or dotted key (`A` finds
    /// `drive.amplitude`).
    pub fn axis(&self, name: &str) -> Option<usize> {
        let path = crate::config::symbol(name).map_or(name, |s| s.key);
        self.keys
            .iter()
            .position(|k| crate::config::symbol(k).map_or(k.as_str(), |s| s.key) == path)
    }
}

/// One finished run: where it is, its seed, the refined quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub coords: Vec<f64>,
    pub seed: u64,
    pub value: f64,
}

impl Sample {
    /// A row of a results table as the refinement reads it: its place in `lattice`'s
    /// coordinates, its seed, and `spec`'s quantity from the row's own f_hex and f_sq (the
    /// results as the sweep ran them); `None` when the row lacks one of the lattice's keys.
    pub fn of_row(
        spec: &RefineSpec,
        lattice: &Lattice,
        row: &crate::study::ResultRow,
    ) -> Option<Sample> {
        let coords = lattice
            .keys
            .iter()
            .map(|key| row.get(key))
            .collect::<Option<Vec<f64>>>()?;
        Some(Sample {
            coords,
            seed: row.seed,
            value: spec.value_of(row.f_hex, row.f_sq),
        })
    }
}

/// A point to add in the next round, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Addition {
    pub coords: Vec<f64>,
    pub seed: u64,
    pub why: String,
}

/// The runs at one place: their seeds and the seed mean and its standard error.
#[derive(Debug, Clone, PartialEq)]
pub struct Site {
    pub coords: Vec<f64>,
    pub seeds: Vec<u64>,
    pub mean: f64,
    /// Sample standard deviation over √n; `None` with one seed.
    pub standard_error: Option<f64>,
}

/// Where a line crosses the level, between two neighbouring sites.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// The axis the line runs along.
    pub axis: usize,
    /// The lower and upper neighbour on the line.
    pub lower: Site,
    pub upper: Site,
    /// The crossing by linear interpolation of the two means.
    pub position: f64,
    /// Its standard error from the seed scatter (`None` until both ends have two seeds).
    pub error: Option<f64>,
}

impl Crossing {
    /// The distance between its ends along its axis.
    pub fn width(&self) -> f64 {
        self.upper.coords[self.axis] - self.lower.coords[self.axis]
    }

    /// The ends whose mean lies within two of its standard errors of `level`: there the seed
    /// scatter allows the end to lie on the other side, so the line may cross in the next
    /// step along it, which the linearised error of `position` does not show. A diagnostic
    /// for the reader; the plan does not use it.
    pub fn ends_near(&self, level: f64) -> Vec<&Site> {
        [&self.lower, &self.upper]
            .into_iter()
            .filter(|s| {
                s.standard_error
                    .is_some_and(|se| (s.mean - level).abs() <= 2.0 * se)
            })
            .collect()
    }
}

/// A number as a point's name and `--set` write it (shortest exact form).
pub fn number_text(v: f64) -> String {
    format!("{v}")
}

/// The runs grouped by place, in the order of their coordinates.
pub fn sites(samples: &[Sample]) -> Vec<Site> {
    let mut by_place: BTreeMap<Vec<OrderedF64>, Vec<&Sample>> = BTreeMap::new();
    for s in samples {
        by_place
            .entry(s.coords.iter().map(|&c| OrderedF64(c)).collect())
            .or_default()
            .push(s);
    }
    by_place
        .into_values()
        .map(|mut runs| {
            // Sums in seed order: the same runs give the same bits whatever order they came in.
            runs.sort_by_key(|s| s.seed);
            runs.dedup_by_key(|s| s.seed);
            let n = runs.len() as f64;
            let mean = runs.iter().map(|s| s.value).sum::<f64>() / n;
            let standard_error = (runs.len() >= 2).then(|| {
                let var = runs.iter().map(|s| (s.value - mean).powi(2)).sum::<f64>() / (n - 1.0);
                (var / n).sqrt()
            });
            Site {
                coords: runs[0].coords.clone(),
                seeds: runs.iter().map(|s| s.seed).collect(),
                mean,
                standard_error,
            }
        })
        .collect()
}

/// A total order on the (finite) coordinates, for grouping.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrderedF64(f64);
impl Eq for OrderedF64 {}
impl PartialOrd for OrderedF64 {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OrderedF64 {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Every crossing of the level on every line of the lattice, line by line (axes in order,
/// then the other axes' coarse values in order), lower end first along each line.
pub fn crossings(spec: &RefineSpec, lattice: &Lattice, samples: &[Sample]) -> Vec<Crossing> {
    let sites = sites(samples);
    let level = spec.level;
    let mut out = Vec::new();
    for axis in 0..lattice.keys.len() {
        // The sites on a line: every other coordinate one of its axis's coarse values.
        let mut lines: BTreeMap<Vec<OrderedF64>, Vec<&Site>> = BTreeMap::new();
        for site in &sites {
            let on_coarse = site
                .coords
                .iter()
                .enumerate()
                .all(|(k, c)| k == axis || lattice.coarse[k].contains(c));
            if on_coarse {
                let fixed = site
                    .coords
                    .iter()
                    .enumerate()
                    .map(|(k, &c)| OrderedF64(if k == axis { 0.0 } else { c }))
                    .collect();
                lines.entry(fixed).or_default().push(site);
            }
        }
        for line in lines.values_mut() {
            line.sort_by(|a, b| a.coords[axis].total_cmp(&b.coords[axis]));
            for pair in line.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                if (a.mean >= level) == (b.mean >= level) {
                    continue;
                }
                let (qa, qb) = (a.mean, b.mean);
                let h = b.coords[axis] - a.coords[axis];
                let position = a.coords[axis] + (level - qa) / (qb - qa) * h;
                // x* = x_a + h (L − q_a)/(q_b − q_a): ∂x*/∂q_a = h (L − q_b)/(q_b − q_a)²,
                // ∂x*/∂q_b = −h (L − q_a)/(q_b − q_a)².
                let error = match (a.standard_error, b.standard_error) {
                    (Some(sa), Some(sb)) => Some(
                        h * ((level - qb).powi(2) * sa * sa + (level - qa).powi(2) * sb * sb)
                            .sqrt()
                            / (qb - qa).powi(2),
                    ),
                    _ => None,
                };
                out.push(Crossing {
                    axis,
                    lower: a.clone(),
                    upper: b.clone(),
                    position,
                    error,
                });
            }
        }
    }
    out
}

/// Where a line is: `A = 6` for a line along P (the other axes' values).
fn line_label(lattice: &Lattice, axis: usize, coords: &[f64]) -> String {
    let parts: Vec<String> = (0..coords.len())
        .filter(|&k| k != axis)
        .map(|k| format!("{} = {}", lattice.keys[k], number_text(coords[k])))
        .collect();
    if parts.is_empty() {
        String::new()
    } else {
        format!("{}: ", parts.join(", "))
    }
}

/// The points of the next round (see the module doc); empty once the refinement has
/// converged. `seeds` are the sweep's own, the seeds of every new place.
pub fn next_round(
    spec: &RefineSpec,
    lattice: &Lattice,
    seeds: &[u64],
    samples: &[Sample],
) -> Vec<Addition> {
    let key = |k: usize| lattice.keys[k].as_str();
    let q = spec.quantity.as_str();
    let mut additions: Vec<Addition> = Vec::new();
    let mut add = |coords: Vec<f64>, seed: u64, why: String| match additions
        .iter_mut()
        .find(|a| a.coords == coords && a.seed == seed)
    {
        Some(a) => {
            let _ = write!(a.why, "; {why}");
        }
        None => additions.push(Addition { coords, seed, why }),
    };
    for c in crossings(spec, lattice, samples) {
        let axis = c.axis;
        let (lo, hi) = (c.lower.coords[axis], c.upper.coords[axis]);
        let line = line_label(lattice, axis, &c.lower.coords);
        let straddle = format!(
            "{line}{q} = {:.3} at {} = {} and {:.3} at {} = {} straddle {}",
            c.lower.mean,
            key(axis),
            number_text(lo),
            c.upper.mean,
            key(axis),
            number_text(hi),
            spec.level
        );
        let resolution = spec.resolution[key(axis)];
        if c.width() > resolution * (1.0 + 1e-9) {
            let mut coords = c.lower.coords.clone();
            coords[axis] = 0.5 * (lo + hi);
            for &seed in seeds {
                add(
                    coords.clone(),
                    seed,
                    format!(
                        "{straddle}, {} apart (resolution {}): bisect",
                        number_text(hi - lo),
                        number_text(resolution)
                    ),
                );
            }
            continue;
        }
        let target = spec.error[key(axis)];
        let why = match c.error {
            None => format!(
                "{straddle}; the crossing at {} = {:.2} has no error yet ({} and {} seeds)",
                key(axis),
                c.position,
                c.lower.seeds.len(),
                c.upper.seeds.len()
            ),
            Some(e) if e > target => format!(
                "{straddle}; the crossing at {} = {:.2} ± {:.2} is not within ± {}",
                key(axis),
                c.position,
                e,
                number_text(target)
            ),
            Some(_) => continue,
        };
        for end in [&c.lower, &c.upper] {
            if end.seeds.len() < spec.max_seeds {
                let next = (1..)
                    .find(|s| !end.seeds.contains(s))
                    .expect("some seed is free");
                add(end.coords.clone(), next, format!("{why}: add seed {next}"));
            }
        }
    }
    additions
}

/// The crossings as a table (`refinement-contour.csv`): the line, the bracket, the
/// position and its error, and whether it is resolved to the stated resolution and error.
pub fn contour_csv(spec: &RefineSpec, lattice: &Lattice, crossings: &[Crossing]) -> String {
    let mut out = String::from("along,");
    for k in &lattice.keys {
        let _ = write!(out, "{k},");
    }
    out.push_str(
        "lower,upper,lower_mean,upper_mean,lower_seeds,upper_seeds,position,error,resolved\n",
    );
    for c in crossings {
        let key = &lattice.keys[c.axis];
        let _ = write!(out, "{key},");
        for (k, v) in c.lower.coords.iter().enumerate() {
            if k == c.axis {
                out.push(',');
            } else {
                let _ = write!(out, "{},", number_text(*v));
            }
        }
        let resolved = c.width() <= spec.resolution[key] * (1.0 + 1e-9)
            && c.error.is_some_and(|e| e <= spec.error[key]);
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{}",
            number_text(c.lower.coords[c.axis]),
            number_text(c.upper.coords[c.axis]),
            c.lower.mean,
            c.upper.mean,
            c.lower.seeds.len(),
            c.upper.seeds.len(),
            c.position,
            c.error.map_or(String::new(), |e| e.to_string()),
            resolved
        );
    }
    out
}

/// Where a point of a refined plan lies (its values on the lattice's axes) and its seed,
/// read from its own settings; `None` if it lacks one.
pub fn place_of(point: &Point, lattice: &Lattice) -> Option<(Vec<f64>, u64)> {
    let value = |key: &str| {
        point.own_sets().iter().find_map(|s| {
            let (k, v) = s.split_once('=')?;
            (k.trim() == key).then(|| v.trim().parse::<f64>().ok())?
        })
    };
    let coords = lattice
        .keys
        .iter()
        .map(|k| value(k))
        .collect::<Option<Vec<f64>>>()?;
    let seed = value("seed")?;
    Some((coords, seed as u64))
}

/// Append `additions` to `plan` as new points (indices after its last), each with the
/// plan's common settings, then its values on the axes in their order, then its seed. A value
/// some point already has is written as that point writes it, so a new seed at a coarse
/// point is named like its first.
pub fn extend_plan(plan: &mut Plan, lattice: &Lattice, additions: &[Addition]) {
    let common: Vec<String> = plan
        .points
        .first()
        .map_or_else(Vec::new, |p| p.common_sets().to_vec());
    let mut written: BTreeMap<(usize, u64), String> = BTreeMap::new();
    for p in &plan.points {
        for s in p.own_sets() {
            if let Some((k, v)) = s.split_once('=') {
                if let (Some(axis), Ok(x)) = (
                    lattice.keys.iter().position(|key| key == k.trim()),
                    v.trim().parse::<f64>(),
                ) {
                    written
                        .entry((axis, x.to_bits()))
                        .or_insert_with(|| v.trim().to_owned());
                }
            }
        }
    }
    for a in additions {
        let mut own: Vec<String> = a
            .coords
            .iter()
            .enumerate()
            .map(|(axis, &x)| {
                let text = written
                    .get(&(axis, x.to_bits()))
                    .cloned()
                    .unwrap_or_else(|| number_text(x));
                format!("{}={text}", lattice.keys[axis])
            })
            .collect();
        own.push(format!("seed={}", a.seed));
        let index = plan.points.len();
        plan.points.push(Point::new(index, &common, own));
    }
}

/// The places of a full grid at the refinement's resolution over the coarse grid's span
/// (each axis from its smallest to its largest coarse value in steps of its resolution):
/// what a grid as fine as the refinement would cost, place for place.
pub fn full_grid_places(spec: &RefineSpec, lattice: &Lattice) -> Vec<Vec<f64>> {
    let mut places: Vec<Vec<f64>> = vec![Vec::new()];
    for (axis, values) in lattice.coarse.iter().enumerate() {
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let step = spec.resolution[&lattice.keys[axis]];
        let n = ((hi - lo) / step * (1.0 + 1e-9)).floor() as usize;
        let mut axis_values: Vec<f64> = (0..=n).map(|i| lo + i as f64 * step).collect();
        if axis_values.last().is_some_and(|&v| hi - v > 1e-9 * step) {
            axis_values.push(hi);
        }
        places = places
            .into_iter()
            .flat_map(|p| {
                axis_values.iter().map(move |&v| {
                    let mut q = p.clone();
                    q.push(v);
                    q
                })
            })
            .collect();
    }
    places
}

/// How far a refinement has come, replayed from its finished runs alone: the rounds the
/// sweep plans from them (the coarse grid, then `next_round` of the runs planned so far while
/// each round is complete), and how much of the last planned round has finished.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Progress {
    /// Rounds planned so far; 1 is the coarse grid alone.
    pub rounds: usize,
    /// Runs of the last planned round, and how many of them have finished.
    pub round_runs: usize,
    pub round_finished: usize,
    /// Whether the last planned round has finished and plans nothing more.
    pub converged: bool,
}

impl Progress {
    /// `None` once converged; otherwise what is still running, e.g. "its refinement's round
    /// 0 (the coarse grid) has 5 of its 49 runs".
    pub fn unfinished(&self) -> Option<String> {
        (!self.converged).then(|| {
            let round = self.rounds - 1;
            format!(
                "its refinement's round {round}{} has {} of its {} runs",
                if round == 0 { " (the coarse grid)" } else { "" },
                self.round_finished,
                self.round_runs
            )
        })
    }
}

/// The progress of a refinement whose coarse round is the runs `coarse` (place and seed, as
/// the sweep file's coarse plan has them), with the sweep's `seeds` for every new place, and
/// whose finished runs are `samples`: the rounds `swirl sweep --refine` plans, whatever order
/// the runs come in. Runs that no round plans are left out.
pub fn progress(
    spec: &RefineSpec,
    lattice: &Lattice,
    seeds: &[u64],
    coarse: Vec<(Vec<f64>, u64)>,
    samples: &[Sample],
) -> Progress {
    let mut planned = coarse;
    let finished = |(coords, seed): &(Vec<f64>, u64)| {
        samples
            .iter()
            .find(|s| s.seed == *seed && s.coords == *coords)
    };
    let mut start = 0;
    let mut rounds = 1;
    loop {
        let round = &planned[start..];
        let done = round.iter().filter(|r| finished(r).is_some()).count();
        if done < round.len() {
            return Progress {
                rounds,
                round_runs: round.len(),
                round_finished: done,
                converged: false,
            };
        }
        let known: Vec<Sample> = planned.iter().filter_map(finished).cloned().collect();
        let additions = next_round(spec, lattice, seeds, &known);
        if additions.is_empty() {
            return Progress {
                rounds,
                round_runs: round.len(),
                round_finished: done,
                converged: true,
            };
        }
        start = planned.len();
        planned.extend(additions.into_iter().map(|a| (a.coords, a.seed)));
        rounds += 1;
    }
}

/// The rounds of a refinement as planned so far: where each begins in the plan, and why
/// each point was added.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rounds {
    /// The index of each round's first point (round 0, the coarse grid, begins at 0).
    pub starts: Vec<usize>,
    /// Per point of the plan, why it is there.
    pub why: Vec<String>,
}

impl Rounds {
    /// The round the point at `index` belongs to, and its position in that round.
    pub fn round_of(&self, index: usize) -> (usize, usize) {
        let r = self.starts.iter().rposition(|&s| s <= index).unwrap_or(0);
        (r, index - self.starts[r])
    }

    /// Whether every point of the last planned round (of a plan of `points` points) has
    /// finished: `finished[i]` is the result of the plan's point `i`, where there is one.
    pub fn last_round_finished<T>(&self, finished: &[Option<T>], points: usize) -> bool {
        let start = self.starts.last().copied().unwrap_or(0);
        (start..points).all(|i| finished.get(i).is_some_and(Option::is_some))
    }
}

/// What the refinement's report says beyond its rounds.
pub struct Standing<'a> {
    /// Whether the last round planned nothing (converged), or which round is running.
    pub converged: bool,
    /// Whether every point of the last planned round has finished (the next round is then
    /// planned when the command runs again).
    pub round_finished: bool,
    pub crossings: &'a [Crossing],
    /// Places and runs of the plan, and of the full grid of the same resolution with the
    /// sweep's seeds.
    pub places: usize,
    pub runs: usize,
    pub full_places: usize,
    pub full_runs: usize,
    /// Core-hours by the cost model: the plan, and the full grid.
    pub plan_core_hours: f64,
    pub full_core_hours: f64,
    /// Core-hours the finished runs took, by their own wall time.
    pub measured_core_hours: f64,
}

/// `refinement.md`: the refinement's settings, every round with why each point was added,
/// the crossings found, and the cost against the full grid.
pub fn refinement_md(
    title: &str,
    spec: &RefineSpec,
    lattice: &Lattice,
    plan: &Plan,
    rounds: &Rounds,
    standing: &Standing,
) -> String {
    let mut out = format!("# Refinement: {title}\n\n");
    let per_axis = |table: &BTreeMap<String, f64>| {
        lattice
            .keys
            .iter()
            .map(|k| format!("{k} {}", number_text(table[k])))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        out,
        "Where {} crosses {}. Bisect neighbours that straddle it until they are at most this \
         far apart: {}. Then add seeds at the two ends (at most {} each) until the crossing's \
         standard error from the seed scatter is at most: {}. Coarse grid: {}.\n",
        spec.quantity,
        spec.level,
        per_axis(&spec.resolution),
        spec.max_seeds,
        per_axis(&spec.error),
        lattice
            .keys
            .iter()
            .zip(&lattice.coarse)
            .map(|(k, v)| format!(
                "{k} = {}",
                v.iter()
                    .map(|x| number_text(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
            .collect::<Vec<_>>()
            .join("; ")
    );
    let _ = writeln!(
        out,
        "{}\n",
        if standing.converged {
            format!(
                "Converged after {}: the last planned nothing.",
                count_of_rounds(rounds.starts.len())
            )
        } else if standing.round_finished {
            format!(
                "Round {} is finished; the next round is planned from its results when the same \
                 command runs again.",
                rounds.starts.len() - 1
            )
        } else {
            format!(
                "Round {} is planned and not yet finished; later rounds follow from its results.",
                rounds.starts.len() - 1
            )
        }
    );
    let _ = writeln!(
        out,
        "Cost: {} places, {} runs (about {:.2} core-hours by the cost model; the finished runs \
         took {:.2} core-hours), against {} places, {} runs (about {:.2} core-hours) for the \
         full grid of the same resolution with the sweep's seeds.\n",
        standing.places,
        standing.runs,
        standing.plan_core_hours,
        standing.measured_core_hours,
        standing.full_places,
        standing.full_runs,
        standing.full_core_hours
    );
    out.push_str("## Crossings\n\n");
    if standing.crossings.is_empty() {
        out.push_str("No two neighbours straddle the level.\n\n");
    } else {
        out.push_str("| line | between | crossing | seeds | resolved |\n|---|---|---|---|---|\n");
        for c in standing.crossings {
            let key = &lattice.keys[c.axis];
            let resolved = c.width() <= spec.resolution[key] * (1.0 + 1e-9)
                && c.error.is_some_and(|e| e <= spec.error[key]);
            let _ = writeln!(
                out,
                "| {}along {key} | {key} = {} ({:.3}) and {} ({:.3}) | {key} = {:.2}{} | {} and {} | {} |",
                line_label(lattice, c.axis, &c.lower.coords),
                number_text(c.lower.coords[c.axis]),
                c.lower.mean,
                number_text(c.upper.coords[c.axis]),
                c.upper.mean,
                c.position,
                c.error.map_or(String::new(), |e| format!(" ± {e:.2}")),
                c.lower.seeds.len(),
                c.upper.seeds.len(),
                if resolved { "yes" } else { "no" }
            );
        }
        out.push('\n');
        let near: Vec<String> = standing
            .crossings
            .iter()
            .flat_map(|c| {
                c.ends_near(spec.level).into_iter().map(|s| {
                    let key = &lattice.keys[c.axis];
                    format!(
                        "{}{key} = {}: {:.3} ± {:.3}",
                        line_label(lattice, c.axis, &s.coords),
                        number_text(s.coords[c.axis]),
                        s.mean,
                        s.standard_error.unwrap_or(0.0)
                    )
                })
            })
            .collect();
        if !near.is_empty() {
            let _ = writeln!(
                out,
                "Ends within two standard errors of {}, where the seeds allow the line to cross \
                 in the next step instead (the crossing's linearised error does not show this; \
                 the plan does not use it): {}.\n",
                spec.level,
                near.join("; ")
            );
        }
    }
    for (r, &start) in rounds.starts.iter().enumerate() {
        let end = rounds
            .starts
            .get(r + 1)
            .copied()
            .unwrap_or(plan.points.len());
        let n = end - start;
        let _ = writeln!(
            out,
            "## Round {r}: {n} point{}\n",
            if n == 1 { "" } else { "s" }
        );
        if r == 0 {
            out.push_str("The coarse grid.\n\n");
            continue;
        }
        out.push_str("| point | why |\n|---|---|\n");
        for i in start..end {
            let _ = writeln!(out, "| {} | {} |", plan.points[i].name, rounds.why[i]);
        }
        out.push('\n');
    }
    out
}

/// "1 round", "3 rounds".
pub fn count_of_rounds(n: usize) -> String {
    format!("{n} round{}", if n == 1 { "" } else { "s" })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(level: f64) -> RefineSpec {
        RefineSpec {
            quantity: "f_ordered".into(),
            level,
            resolution: [("A".to_string(), 1.0), ("P".to_string(), 10.0)].into(),
            error: [("A".to_string(), 0.5), ("P".to_string(), 5.0)].into(),
            max_seeds: 3,
        }
    }

    /// A refinement's progress is the replay of its rounds: nothing run, part of the coarse
    /// grid, the coarse grid complete (the next round planned, none of it run), and the
    /// whole refinement run to its end on a field with a known crossing, in either order of
    /// the runs and with a run no round plans.
    #[test]
    fn progress_replays_the_rounds_from_the_finished_runs() {
        let lattice = Lattice {
            keys: vec!["A".into(), "P".into()],
            coarse: vec![vec![1.0, 3.0], vec![10.0, 30.0, 50.0]],
        };
        // Ordered below A = 2 at every P: each line along A crosses 0.25 between A = 1 and 3.
        let value = |c: &[f64], seed: u64| if c[0] < 2.0 { 0.5 } else { 0.0 } + 0.01 * seed as f64;
        let seeds = [1];
        let coarse: Vec<(Vec<f64>, u64)> = [1.0, 3.0]
            .iter()
            .flat_map(|&a| [10.0, 30.0, 50.0].map(|p| (vec![a, p], 1)))
            .collect();
        let run = |(coords, seed): &(Vec<f64>, u64)| Sample {
            value: value(coords, *seed),
            coords: coords.clone(),
            seed: *seed,
        };
        let of =
            |samples: &[Sample]| progress(&spec(0.25), &lattice, &seeds, coarse.clone(), samples);
        let none = of(&[]);
        assert_eq!(
            (none.rounds, none.round_runs, none.round_finished),
            (1, 6, 0)
        );
        assert!(!none.converged);
        let part: Vec<Sample> = coarse[..4].iter().map(run).collect();
        assert_eq!(of(&part).round_finished, 4);
        assert_eq!(
            of(&part).unfinished().as_deref(),
            Some("its refinement's round 0 (the coarse grid) has 4 of its 6 runs")
        );
        // The whole coarse grid: round 1 is planned from it and none of it has run.
        let mut samples: Vec<Sample> = coarse.iter().map(run).collect();
        let round1 = next_round(&spec(0.25), &lattice, &seeds, &samples);
        assert!(!round1.is_empty());
        let p = of(&samples);
        assert_eq!(
            (p.rounds, p.round_runs, p.round_finished),
            (2, round1.len(), 0)
        );
        // Run every round to the end, as the sweep does.
        let mut rounds = 1;
        loop {
            let additions = next_round(&spec(0.25), &lattice, &seeds, &samples);
            if additions.is_empty() {
                break;
            }
            rounds += 1;
            samples.extend(additions.iter().map(|a| run(&(a.coords.clone(), a.seed))));
        }
        // A run no round plans (another seed at a coarse place) changes nothing.
        samples.push(run(&(vec![3.0, 50.0], 9)));
        let end = of(&samples);
        assert!(end.converged && end.unfinished().is_none(), "{end:?}");
        assert_eq!(end.rounds, rounds);
        samples.reverse();
        assert_eq!(of(&samples), end);
    }

    /// One line along P, from 0 to 10, and a run on it.
    fn one_line() -> Lattice {
        Lattice {
            keys: vec!["P".into()],
            coarse: vec![vec![0.0, 10.0]],
        }
    }

    fn on_line(p: f64, seed: u64, value: f64) -> Sample {
        Sample {
            coords: vec![p],
            seed,
            value,
        }
    }

    #[test]
    fn interpolated_crossing_and_its_error() {
        // One line along P: 0.1 at P = 0 and 0.5 at P = 10 cross 0.25 at P = 3.75.
        let (lattice, run) = (one_line(), on_line);
        let samples = vec![
            run(0.0, 1, 0.08),
            run(0.0, 2, 0.12),
            run(10.0, 1, 0.5),
            run(10.0, 2, 0.5),
        ];
        let c = &crossings(&spec(0.25), &lattice, &samples)[0];
        assert!((c.position - 3.75).abs() < 1e-12);
        // se_a = 0.02/√2·√2/… : the two seeds 0.08, 0.12 have sd 0.0283, se 0.02; se_b = 0;
        // σ = h |L − q_b| se_a / (q_b − q_a)² = 10 · 0.25 · 0.02 / 0.16.
        let expected = 10.0 * 0.25 * 0.02 / 0.16;
        assert!((c.error.unwrap() - expected).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn an_end_within_two_standard_errors_of_the_level_is_named() {
        let (lattice, run) = (one_line(), on_line);
        // P = 10 reads 0.232 and 0.270: mean 0.251, se 0.019, within 2 se of the level;
        // P = 0 (0.08, 0.12: mean 0.10, se 0.02) is 7.5 se away.
        let samples = vec![
            run(0.0, 1, 0.08),
            run(0.0, 2, 0.12),
            run(10.0, 1, 0.232),
            run(10.0, 2, 0.27),
        ];
        let c = &crossings(&spec(0.25), &lattice, &samples)[0];
        let near = c.ends_near(0.25);
        assert_eq!(near.len(), 1);
        assert_eq!(near[0].coords, [10.0]);
        // A one-seed end has no error and is never named.
        let samples = vec![run(0.0, 1, 0.1), run(10.0, 1, 0.2501)];
        let c = &crossings(&spec(0.25), &lattice, &samples)[0];
        assert!(c.ends_near(0.25).is_empty());
    }

    #[test]
    fn refuses_what_it_cannot_refine() {
        let axes = ["A", "P"];
        let bad_quantity = RefineSpec {
            quantity: "f_tri".into(),
            ..spec(0.25)
        };
        assert!(bad_quantity
            .check(&axes, "s.toml")
            .unwrap_err()
            .contains("f_tri"));
        for level in [0.0, 1.0, 1.5, -0.2, f64::NAN] {
            let err = spec(level).check(&axes, "s.toml").unwrap_err();
            assert!(err.contains("level"), "{err}");
        }
        let err = spec(0.25).check(&["A", "P", "N"], "s.toml").unwrap_err();
        assert!(err.contains("`N`"), "{err}");
        let err = spec(0.25).check(&["A"], "s.toml").unwrap_err();
        assert!(err.contains("P"), "{err}");
        let one_seed = RefineSpec {
            max_seeds: 1,
            ..spec(0.25)
        };
        assert!(one_seed.check(&axes, "s.toml").is_err());
        assert!(spec(0.25).check(&axes, "s.toml").is_ok());
    }
}
