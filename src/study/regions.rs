//! The claims about the regions of a (P, A) map: where the disordered and the hexagonal
//! regions lie, where square order rises, how the wet region is shifted against the dry one,
//! and how high the wet maximum is. These are the rules of `validation/paper/criteria.md`
//! ("The two (P, A) maps at paper fidelity") as pure functions of a map's places, and a table
//! of them under every classifier of a sensitivity run.
//!
//! A *place* is a (P, A) of a map with the seed means of its runs. Driving is the wall's
//! speed v = 2πA/P; the places sorted by v (equal v by P, then A) fall in thirds by position,
//! the place at position i of n in third ⌊3i/n⌋.

use crate::analysis::statistics::{mean, sample_sd};
use crate::study::maxima::number;
use crate::study::refine::{crossings, sites, Lattice, Progress, RefineSpec, Sample};
use crate::study::sensitivity::{Classifier, PointFractions};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// One run of a map: where it is and its two fractions under one classifier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Run {
    pub period: f64,
    pub amplitude: f64,
    pub seed: u64,
    pub f_hex: f64,
    pub f_sq: f64,
}

/// The runs at one (P, A): their seed means.
#[derive(Debug, Clone, PartialEq)]
pub struct Place {
    pub period: f64,
    pub amplitude: f64,
    pub seeds: usize,
    pub f_hex: f64,
    /// sd/√n of f_hex over the seeds; `None` with one seed.
    pub f_hex_error: Option<f64>,
    pub f_sq: f64,
    /// The seed mean of f_hex + f_sq.
    pub ordered: f64,
}

impl Place {
    /// The wall's speed 2πA/P (σ/t_0).
    pub fn driving(&self) -> f64 {
        std::f64::consts::TAU * self.amplitude / self.period
    }

    /// Ordered (at or above `level`) and more hexagonal than square.
    pub fn is_hexagonal(&self, level: f64) -> bool {
        self.ordered >= level && self.f_hex > self.f_sq
    }

    /// Ordered and more square than hexagonal.
    pub fn is_square(&self, level: f64) -> bool {
        self.ordered >= level && self.f_sq > self.f_hex
    }
}

/// The runs grouped by (P, A), in ascending P, then A; sums in seed order.
pub fn places(runs: &[Run]) -> Vec<Place> {
    let key = |v: f64| (v * 1e9).round() as i64;
    let mut by_place: BTreeMap<(i64, i64), Vec<&Run>> = BTreeMap::new();
    for r in runs {
        by_place
            .entry((key(r.period), key(r.amplitude)))
            .or_default()
            .push(r);
    }
    by_place
        .into_values()
        .map(|mut runs| {
            runs.sort_by_key(|r| r.seed);
            let hex: Vec<f64> = runs.iter().map(|r| r.f_hex).collect();
            let sq: Vec<f64> = runs.iter().map(|r| r.f_sq).collect();
            let ordered: Vec<f64> = runs.iter().map(|r| r.f_hex + r.f_sq).collect();
            Place {
                period: runs[0].period,
                amplitude: runs[0].amplitude,
                seeds: runs.len(),
                f_hex: mean(&hex),
                f_hex_error: sample_sd(&hex).map(|sd| sd / (hex.len() as f64).sqrt()),
                f_sq: mean(&sq),
                ordered: mean(&ordered),
            }
        })
        .collect()
}

/// A claim's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Reproduced,
    Partly,
    NotReproduced,
    Undecided,
}

impl Verdict {
    pub fn words(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly",
            Verdict::NotReproduced => "not reproduced",
            Verdict::Undecided => "undecided",
        }
    }

    /// Two conditions: reproduced when both hold, not reproduced when neither, partly
    /// otherwise.
    pub fn of_two(a: bool, b: bool) -> Verdict {
        match (a, b) {
            (true, true) => Verdict::Reproduced,
            (false, false) => Verdict::NotReproduced,
            _ => Verdict::Partly,
        }
    }
}

/// Claims 5 and 6: the places `chosen` picks are disordered (ordered fraction below
/// `level`): reproduced when every one is, not reproduced when none is, partly otherwise;
/// undecided when the map has no such place. Also the count of disordered places and of
/// all chosen.
pub fn disordered(
    places: &[Place],
    level: f64,
    chosen: impl Fn(&Place) -> bool,
) -> (Verdict, usize, usize) {
    let picked: Vec<&Place> = places.iter().filter(|p| chosen(p)).collect();
    let below = picked.iter().filter(|p| p.ordered < level).count();
    let verdict = if picked.is_empty() {
        Verdict::Undecided
    } else if below == picked.len() {
        Verdict::Reproduced
    } else if below == 0 {
        Verdict::NotReproduced
    } else {
        Verdict::Partly
    };
    (verdict, below, picked.len())
}

/// The places in thirds of driving: low, middle, high.
pub fn thirds(places: &[Place]) -> [Vec<&Place>; 3] {
    let mut sorted: Vec<&Place> = places.iter().collect();
    sorted.sort_by(|a, b| {
        a.driving()
            .total_cmp(&b.driving())
            .then(a.period.total_cmp(&b.period))
            .then(a.amplitude.total_cmp(&b.amplitude))
    });
    let n = sorted.len();
    let mut out: [Vec<&Place>; 3] = Default::default();
    for (i, p) in sorted.into_iter().enumerate() {
        out[3 * i / n].push(p);
    }
    out
}

/// The mean over a third's places of their means of a fraction (NaN for an empty third).
fn third_mean(third: &[&Place], fraction: impl Fn(&Place) -> f64) -> f64 {
    let v: Vec<f64> = third.iter().map(|p| fraction(p)).collect();
    if v.is_empty() {
        f64::NAN
    } else {
        mean(&v)
    }
}

/// Whether a mean m (with its seed error, where it has one) is at the level [lo, hi):
/// [m − 2s, m + 2s] meets the interval.
pub fn at_level(m: f64, error: Option<f64>, (lo, hi): (f64, f64)) -> bool {
    let s = error.unwrap_or(0.0);
    m + 2.0 * s >= lo && m - 2.0 * s < hi
}

/// The place with the largest mean f_hex (the first of equal ones).
pub fn most_hexagonal(places: &[Place]) -> Option<&Place> {
    places
        .iter()
        .fold(None, |best: Option<&Place>, p| match best {
            Some(b) if b.f_hex >= p.f_hex => Some(b),
            _ => Some(p),
        })
}

/// The paper's "about 0.6", read as [0.45, 0.65) (criteria: levels stated to one decimal).
pub const LEVEL_0_6: (f64, f64) = (0.45, 0.65);

/// Claim 7: hexagonal order at intermediate driving, its maximum about 0.6.
#[derive(Debug, Clone, PartialEq)]
pub struct HexagonalRegion {
    /// Hexagonal places in the low, middle and high third.
    pub counts: [usize; 3],
    /// The place with the largest mean f_hex.
    pub largest: Option<Place>,
    pub placement: bool,
    pub height: bool,
    pub verdict: Verdict,
}

pub fn hexagonal_region(places: &[Place], level: f64) -> HexagonalRegion {
    let t = thirds(places);
    let counts = [0, 1, 2].map(|k| t[k].iter().filter(|p| p.is_hexagonal(level)).count());
    let placement =
        counts.iter().sum::<usize>() > 0 && counts[1] > counts[0] && counts[1] > counts[2];
    let largest = most_hexagonal(places).cloned();
    let height = largest
        .as_ref()
        .is_some_and(|p| at_level(p.f_hex, p.f_hex_error, LEVEL_0_6));
    HexagonalRegion {
        counts,
        largest,
        placement,
        height,
        verdict: Verdict::of_two(placement, height),
    }
}

/// Claim 8: more driving, fewer hexagonal disks and more square ones.
#[derive(Debug, Clone, PartialEq)]
pub struct SquareRise {
    /// The thirds' means of f_hex and of f_sq (low, middle, high).
    pub f_hex: [f64; 3],
    pub f_sq: [f64; 3],
    /// Square places in the high third.
    pub square_high: usize,
    pub fewer_hexagonal: bool,
    pub more_square: bool,
    pub verdict: Verdict,
}

pub fn square_rise(places: &[Place], level: f64) -> SquareRise {
    let t = thirds(places);
    let f_hex = [0, 1, 2].map(|k| third_mean(&t[k], |p| p.f_hex));
    let f_sq = [0, 1, 2].map(|k| third_mean(&t[k], |p| p.f_sq));
    let square_high = t[2].iter().filter(|p| p.is_square(level)).count();
    let fewer_hexagonal = f_hex[2] < f_hex[1];
    let more_square = f_sq[2] > f_sq[1] && square_high > 0;
    SquareRise {
        f_hex,
        f_sq,
        square_high,
        fewer_hexagonal,
        more_square,
        verdict: Verdict::of_two(fewer_hexagonal, more_square),
    }
}

/// The mean (P, A) of the places at or above `level`; `None` when there is none.
pub fn centroid(places: &[&Place], level: f64) -> Option<(f64, f64)> {
    let region: Vec<&&Place> = places.iter().filter(|p| p.ordered >= level).collect();
    if region.is_empty() {
        return None;
    }
    let p: Vec<f64> = region.iter().map(|p| p.period).collect();
    let a: Vec<f64> = region.iter().map(|p| p.amplitude).collect();
    Some((mean(&p), mean(&a)))
}

/// Claim 14: the wet region's centroid against the dry one's. Reproduced at smaller P and
/// larger A, not reproduced at larger P and smaller A, partly otherwise; undecided when
/// either is missing.
pub fn shift(dry: Option<(f64, f64)>, wet: Option<(f64, f64)>) -> Verdict {
    match (dry, wet) {
        (Some((pd, ad)), Some((pw, aw))) => {
            if pw < pd && aw > ad {
                Verdict::Reproduced
            } else if pw > pd && aw < ad {
                Verdict::NotReproduced
            } else {
                Verdict::Partly
            }
        }
        _ => Verdict::Undecided,
    }
}

/// The wet maximum: the largest place mean of f_hex at the level 1.0 ([0.95, 1]):
/// reproduced; below 0.85: not reproduced; partly in between.
pub fn wet_maximum(places: &[Place]) -> (Option<&Place>, Verdict) {
    let top = most_hexagonal(places);
    let verdict = match top {
        None => Verdict::Undecided,
        Some(p) if p.f_hex >= 0.95 => Verdict::Reproduced,
        Some(p) if p.f_hex < 0.85 => Verdict::NotReproduced,
        Some(_) => Verdict::Partly,
    };
    (top, verdict)
}

/// One end of a stretch of a row above the level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// The row's first or last place is above the level: the stretch runs to the grid's end.
    Edge(f64),
    /// A crossing at its interpolated position, with its error where both neighbours have
    /// two seeds.
    Crossing { at: f64, error: Option<f64> },
}

impl End {
    fn text(self) -> String {
        match self {
            End::Edge(p) => format!("{} (edge)", number(p)),
            End::Crossing { at, error: Some(e) } => with_error(at, e),
            End::Crossing { at, error: None } => format!("{at:.0}"),
        }
    }
}

/// `at ± e` with the error to one significant figure and the position to the same decimal
/// place (none for an error of 1 or more, at most two): 135.50 ± 0.13 reads "135.5 ± 0.1",
/// 135.50 ± 1.07 reads "136 ± 1", so that an error of 0.005 or more never prints as zero.
fn with_error(at: f64, e: f64) -> String {
    let decimals = if e > 0.0 && e < 1.0 {
        ((-e.log10()).ceil() as usize).min(2)
    } else {
        0
    };
    format!("{at:.decimals$} ± {e:.decimals$}")
}

/// The stretches along P of one coarse row (one A) where the place means are at or above
/// the level.
#[derive(Debug, Clone, PartialEq)]
pub struct Extent {
    pub amplitude: f64,
    pub stretches: Vec<(End, End)>,
}

/// Every coarse row's extent, in ascending A, from the runs' values of the refined quantity
/// (`samples`, coordinates in the lattice's key order). A lattice without the axes `A` and
/// `P` has no rows.
pub fn extents(spec: &RefineSpec, lattice: &Lattice, samples: &[Sample]) -> Vec<Extent> {
    let (Some(ia), Some(ip)) = (lattice.axis("A"), lattice.axis("P")) else {
        return Vec::new();
    };
    let level = spec.level;
    let all_sites = sites(samples);
    let all_crossings = crossings(spec, lattice, samples);
    lattice.coarse[ia]
        .iter()
        .map(|&a| {
            let mut row: Vec<_> = all_sites
                .iter()
                .filter(|s| s.coords[ia] == a)
                .filter(|s| {
                    // On the line: every axis but P at a coarse value.
                    (0..s.coords.len()).all(|k| k == ip || lattice.coarse[k].contains(&s.coords[k]))
                })
                .collect();
            row.sort_by(|x, y| x.coords[ip].total_cmp(&y.coords[ip]));
            let mut stretches = Vec::new();
            let mut open: Option<End> = None;
            if let Some(first) = row.first() {
                if first.mean >= level {
                    open = Some(End::Edge(first.coords[ip]));
                }
            }
            for pair in row.windows(2) {
                let (x, y) = (pair[0], pair[1]);
                if (x.mean >= level) == (y.mean >= level) {
                    continue;
                }
                let c = all_crossings
                    .iter()
                    .find(|c| {
                        c.axis == ip && c.lower.coords == x.coords && c.upper.coords == y.coords
                    })
                    .expect("crossings() reports every straddling pair of a line");
                let end = End::Crossing {
                    at: c.position,
                    error: c.error,
                };
                match open.take() {
                    Some(start) => stretches.push((start, end)),
                    None => open = Some(end),
                }
            }
            if let (Some(start), Some(last)) = (open, row.last()) {
                stretches.push((start, End::Edge(last.coords[ip])));
            }
            Extent {
                amplitude: a,
                stretches,
            }
        })
        .collect()
}

/// One map of a sensitivity run: its refinement (from its sweep file) and its points.
pub struct Map<'a> {
    pub name: String,
    pub wet: bool,
    pub spec: RefineSpec,
    pub lattice: Lattice,
    /// How far its refinement has come: a map is judged once it has converged.
    pub progress: Progress,
    pub points: Vec<&'a PointFractions>,
}

impl Map<'_> {
    fn kind(&self) -> &'static str {
        if self.wet {
            "wet"
        } else {
            "dry"
        }
    }

    /// `None` once the refinement has converged; otherwise why the map is not yet judged.
    fn pending(&self) -> Option<String> {
        self.progress.unfinished().map(|why| {
            format!(
                "the {} map ({}) is unfinished: {why}",
                self.kind(),
                self.name
            )
        })
    }

    /// The runs under classifier `k`.
    fn runs(&self, k: usize) -> Vec<Run> {
        self.points
            .iter()
            .map(|p| Run {
                period: p.row.period,
                amplitude: p.row.amplitude,
                seed: p.row.seed,
                f_hex: p.f_hex[k],
                f_sq: p.f_sq[k],
            })
            .collect()
    }

    fn on_coarse_grid(&self, place: &Place) -> bool {
        let value = |key: &str| match crate::config::symbol(key).map_or(key, |s| s.key) {
            "drive.amplitude" => Some(place.amplitude),
            "drive.period" => Some(place.period),
            _ => None,
        };
        self.lattice
            .keys
            .iter()
            .zip(&self.lattice.coarse)
            .all(|(k, values)| value(k).is_some_and(|v| values.contains(&v)))
    }

    /// The refined quantity's samples under classifier `k`, in the lattice's coordinates.
    fn samples(&self, k: usize) -> Vec<Sample> {
        self.points
            .iter()
            .filter_map(|p| {
                let coords = self
                    .lattice
                    .keys
                    .iter()
                    .map(|key| p.row.get(key))
                    .collect::<Option<Vec<f64>>>()?;
                Some(Sample {
                    coords,
                    seed: p.row.seed,
                    value: self.spec.value_of(p.f_hex[k], p.f_sq[k]),
                })
            })
            .collect()
    }
}

/// A Markdown grid of a map's places: a row per A (the largest first), a column per P, each
/// cell `f_hex / f_sq` (the seed means) with the seed count in brackets where there are
/// several, in bold where the ordered fraction is at or above `level`, empty where the map
/// has no place.
pub fn place_grid(places: &[Place], level: f64) -> String {
    let key = |v: f64| (v * 1e9).round() as i64;
    let mut periods: Vec<f64> = places.iter().map(|p| p.period).collect();
    periods.sort_by(f64::total_cmp);
    periods.dedup_by_key(|v| key(*v));
    let mut amplitudes: Vec<f64> = places.iter().map(|p| p.amplitude).collect();
    amplitudes.sort_by(|a, b| b.total_cmp(a));
    amplitudes.dedup_by_key(|v| key(*v));
    let by_place: BTreeMap<(i64, i64), &Place> = places
        .iter()
        .map(|p| ((key(p.amplitude), key(p.period)), p))
        .collect();
    let mut md = format!(
        "| A \\ P | {} |\n|---|{}\n",
        periods
            .iter()
            .map(|p| number(*p))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(periods.len())
    );
    for a in &amplitudes {
        let cells: Vec<String> = periods
            .iter()
            .map(|p| match by_place.get(&(key(*a), key(*p))) {
                None => String::new(),
                Some(place) => {
                    let mut cell = format!("{:.2} / {:.2}", place.f_hex, place.f_sq);
                    if place.ordered >= level {
                        cell = format!("**{cell}**");
                    }
                    if place.seeds > 1 {
                        let _ = write!(cell, " ({})", place.seeds);
                    }
                    cell
                }
            })
            .collect();
        let _ = writeln!(md, "| {} | {} |", number(*a), cells.join(" | "));
    }
    md
}

/// A Markdown section: under every classifier, the verdicts on the maps' regions (claims 5,
/// 6, 7, 8 on the dry map, 14 on both, the wet maximum on the wet one) with the numbers they
/// rest on, and each map's extents along its coarse rows.
pub fn regions_table(maps: &[Map], classifiers: &[Classifier]) -> Result<String, String> {
    let dry = maps.iter().find(|m| !m.wet);
    let wet = maps.iter().find(|m| m.wet);
    if maps.iter().filter(|m| !m.wet).count() > 1 || maps.iter().filter(|m| m.wet).count() > 1 {
        return Err("--regions reads at most one dry map and one wet map".into());
    }
    let mut md = String::from(
        "## The regions of the maps\n\n\
         The rules of validation/paper/criteria.md (\"The two (P, A) maps at paper fidelity\"). \
         A place is a (P, A) with the mean over its seeds; the thirds cut the places sorted by \
         the wall's speed 2πA/P into low, middle and high driving.\n\n\
         A map is judged once its refinement has converged.\n\n",
    );
    for why in maps.iter().filter_map(Map::pending) {
        let _ = writeln!(
            md,
            "**Pending**: {why}. Its verdicts and extents wait until its refinement has \
             converged; its places so far are below.\n"
        );
    }
    md.push_str(
        "| rule | 5: A ≤ 3, P ≥ 100 disordered | 6: A ≤ 3, P ≤ 40 disordered | 7: hexagonal places (low/middle/high); largest f_hex | 8: f_hex, f_sq of the middle → high third; square places high | 14: centroids dry → wet (P, A) | wet maximum f_hex |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let pending = |m: Option<&Map>| m.is_some_and(|m| m.pending().is_some());
    for (k, c) in classifiers.iter().enumerate() {
        let mut cells: Vec<String> = Vec::new();
        let dry_places = dry.map(|m| places(&m.runs(k)));
        match (&dry_places, dry) {
            _ if pending(dry) => cells.extend(std::iter::repeat_n("pending".to_owned(), 4)),
            (Some(pl), Some(m)) => {
                let level = m.spec.level;
                for chosen in [
                    (|p: &Place| p.amplitude <= 3.0 && p.period >= 100.0) as fn(&Place) -> bool,
                    |p: &Place| p.amplitude <= 3.0 && p.period <= 40.0,
                ] {
                    let (v, below, of) = disordered(pl, level, chosen);
                    cells.push(format!("{}: {below} of {of}", v.words()));
                }
                let h = hexagonal_region(pl, level);
                let top = h.largest.as_ref().map_or("–".to_owned(), |p| {
                    format!(
                        "{:.3}{} at P = {}, A = {}",
                        p.f_hex,
                        p.f_hex_error
                            .map_or(String::new(), |e| format!(" ± {e:.3}")),
                        number(p.period),
                        number(p.amplitude)
                    )
                });
                cells.push(format!(
                    "{}: {}/{}/{}; {top}",
                    h.verdict.words(),
                    h.counts[0],
                    h.counts[1],
                    h.counts[2]
                ));
                let s = square_rise(pl, level);
                cells.push(format!(
                    "{}: {:.3} → {:.3}, {:.3} → {:.3}; {}",
                    s.verdict.words(),
                    s.f_hex[1],
                    s.f_hex[2],
                    s.f_sq[1],
                    s.f_sq[2],
                    s.square_high
                ));
            }
            _ => cells.extend(std::iter::repeat_n("no dry map".to_owned(), 4)),
        }
        let centroid_of = |m: Option<&Map>| {
            m.and_then(|m| {
                let pl = places(&m.runs(k));
                let coarse: Vec<&Place> = pl.iter().filter(|p| m.on_coarse_grid(p)).collect();
                centroid(&coarse, m.spec.level)
            })
        };
        let (cd, cw) = (centroid_of(dry), centroid_of(wet));
        let show = |c: Option<(f64, f64)>| {
            c.map_or("none".to_owned(), |(p, a)| format!("({p:.0}, {a:.1})"))
        };
        cells.push(if pending(dry) || pending(wet) {
            "pending".to_owned()
        } else {
            format!("{}: {} → {}", shift(cd, cw).words(), show(cd), show(cw))
        });
        match wet {
            _ if pending(wet) => cells.push("pending".to_owned()),
            Some(m) => {
                let pl = places(&m.runs(k));
                let (top, v) = wet_maximum(&pl);
                cells.push(top.map_or("undecided: no place".to_owned(), |p| {
                    format!(
                        "{}: {:.3} at P = {}, A = {}",
                        v.words(),
                        p.f_hex,
                        number(p.period),
                        number(p.amplitude)
                    )
                }));
            }
            None => cells.push("no wet map".to_owned()),
        }
        let _ = writeln!(md, "| {} | {} |", c.label(), cells.join(" | "));
    }
    for m in maps {
        if let Some(why) = m.pending() {
            let _ = write!(
                md,
                "\n### Extents of the {} map ({}): the P where the ordered fraction is at or above {}\n\n\
                 Pending: {why}.\n",
                m.kind(),
                m.name,
                m.spec.level
            );
            continue;
        }
        let _ = write!(
            md,
            "\n### Extents of the {} map ({}): the P where the ordered fraction is at or above {}\n\n\
             | rule | {} |\n|---|{}\n",
            m.kind(),
            m.name,
            m.spec.level,
            m.lattice
                .coarse
                .get(m.lattice.axis("A").unwrap_or(usize::MAX))
                .map_or(String::new(), |a| a
                    .iter()
                    .map(|a| format!("A = {}", number(*a)))
                    .collect::<Vec<_>>()
                    .join(" | ")),
            "---|".repeat(
                m.lattice.axis("A").map_or(0, |i| m.lattice.coarse[i].len())
            )
        );
        for (k, c) in classifiers.iter().enumerate() {
            let rows: Vec<String> = extents(&m.spec, &m.lattice, &m.samples(k))
                .iter()
                .map(|e| {
                    if e.stretches.is_empty() {
                        "–".to_owned()
                    } else {
                        e.stretches
                            .iter()
                            .map(|(a, b)| format!("{} – {}", a.text(), b.text()))
                            .collect::<Vec<_>>()
                            .join("; ")
                    }
                })
                .collect();
            let _ = writeln!(md, "| {} | {} |", c.label(), rows.join(" | "));
        }
    }
    for m in maps {
        for (k, c) in classifiers.iter().enumerate() {
            let _ = write!(
                md,
                "\n### The places of the {} map ({}){} under {}\n\n\
                 f_hex / f_sq, the mean over the place's seeds (their count in brackets where \
                 there are several); bold where the ordered fraction is at or above {}; empty \
                 where the map has no place.\n\n{}",
                m.kind(),
                m.name,
                if m.pending().is_some() { " so far" } else { "" },
                c.label(),
                m.spec.level,
                place_grid(&places(&m.runs(k)), m.spec.level)
            );
        }
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(period: f64, amplitude: f64, seed: u64, f_hex: f64, f_sq: f64) -> Run {
        Run {
            period,
            amplitude,
            seed,
            f_hex,
            f_sq,
        }
    }

    fn place(period: f64, amplitude: f64, f_hex: f64, f_sq: f64) -> Place {
        places(&[run(period, amplitude, 1, f_hex, f_sq)]).remove(0)
    }

    #[test]
    fn a_place_is_the_mean_of_its_seeds_with_their_error() {
        let p = places(&[
            run(80.0, 6.0, 2, 0.30, 0.05),
            run(80.0, 6.0, 1, 0.20, 0.05),
            run(80.0, 6.0, 3, 0.40, 0.05),
            run(90.0, 6.0, 1, 0.5, 0.0),
        ]);
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].seeds, 3);
        assert!((p[0].f_hex - 0.3).abs() < 1e-12);
        assert!((p[0].ordered - 0.35).abs() < 1e-12);
        // sd of (0.2, 0.3, 0.4) is 0.1; over √3.
        assert!((p[0].f_hex_error.unwrap() - 0.1 / 3f64.sqrt()).abs() < 1e-12);
        assert_eq!(p[1].f_hex_error, None);
    }

    #[test]
    fn thirds_cut_the_places_sorted_by_the_wall_speed() {
        // Seven places: v = 2πA/P rises with A at one P; ⌊3i/7⌋ gives 3, 2, 2.
        let pl: Vec<Place> = (1..=7).map(|a| place(100.0, a as f64, 0.0, 0.0)).collect();
        let t = thirds(&pl);
        let amplitudes = |k: usize| t[k].iter().map(|p| p.amplitude).collect::<Vec<_>>();
        assert_eq!(amplitudes(0), [1.0, 2.0, 3.0]);
        assert_eq!(amplitudes(1), [4.0, 5.0]);
        assert_eq!(amplitudes(2), [6.0, 7.0]);
        // 56 places split 19, 19, 18, as the criteria say.
        let pl: Vec<Place> = (1..=56).map(|a| place(100.0, a as f64, 0.0, 0.0)).collect();
        assert_eq!(thirds(&pl).map(|t| t.len()), [19, 19, 18]);
    }

    #[test]
    fn disordered_regions_need_every_chosen_place_below_the_level() {
        let pl = [
            place(120.0, 1.0, 0.05, 0.05),
            place(140.0, 3.0, 0.20, 0.10),
            place(140.0, 7.0, 0.60, 0.0),
        ];
        let chosen = |p: &Place| p.amplitude <= 3.0 && p.period >= 100.0;
        // (140, 3) has ordered fraction 0.30 ≥ 0.25: one of two below.
        assert_eq!(disordered(&pl, 0.25, chosen), (Verdict::Partly, 1, 2));
        assert_eq!(disordered(&pl, 0.35, chosen), (Verdict::Reproduced, 2, 2));
        assert_eq!(
            disordered(&pl, 0.05, chosen),
            (Verdict::NotReproduced, 0, 2)
        );
        let none = |p: &Place| p.amplitude > 100.0;
        assert_eq!(disordered(&pl, 0.25, none), (Verdict::Undecided, 0, 0));
    }

    #[test]
    fn hexagonal_order_at_intermediate_driving_and_its_height() {
        // Nine places at P = 100, A = 1..9: the thirds are A 1–3, 4–6, 7–9. Hexagonal places
        // at A = 4, 5 (middle) and 8 (high); A = 9 is square.
        let mut pl: Vec<Place> = (1..=9)
            .map(|a| place(100.0, a as f64, 0.05, 0.05))
            .collect();
        pl[3] = place(100.0, 4.0, 0.5, 0.05);
        pl[4] = place(100.0, 5.0, 0.62, 0.02);
        pl[7] = place(100.0, 8.0, 0.3, 0.1);
        pl[8] = place(100.0, 9.0, 0.1, 0.4);
        let h = hexagonal_region(&pl, 0.25);
        assert_eq!(h.counts, [0, 2, 1]);
        assert!(h.placement);
        assert_eq!(h.largest.as_ref().unwrap().amplitude, 5.0);
        assert!(h.height, "0.62 lies in [0.45, 0.65)");
        assert_eq!(h.verdict, Verdict::Reproduced);
        // The maximum 0.70 without a seed error is above the level: partly.
        pl[4] = place(100.0, 5.0, 0.70, 0.02);
        let h = hexagonal_region(&pl, 0.25);
        assert!(!h.height);
        assert_eq!(h.verdict, Verdict::Partly);
        // With seeds, its error can bring it to the level: 0.70 − 2 × 0.03 < 0.65.
        assert!(at_level(0.70, Some(0.03), LEVEL_0_6));
        assert!(!at_level(0.70, Some(0.02), LEVEL_0_6));
    }

    #[test]
    fn square_order_rises_with_driving_when_the_high_third_has_a_square_place() {
        let mut pl: Vec<Place> = (1..=9)
            .map(|a| place(100.0, a as f64, 0.05, 0.05))
            .collect();
        pl[4] = place(100.0, 5.0, 0.5, 0.05);
        let s = square_rise(&pl, 0.25);
        assert!(
            s.fewer_hexagonal,
            "high {} < middle {}",
            s.f_hex[2], s.f_hex[1]
        );
        assert!(!s.more_square);
        assert_eq!(s.verdict, Verdict::Partly);
        pl[8] = place(100.0, 9.0, 0.1, 0.4);
        let s = square_rise(&pl, 0.25);
        assert_eq!(s.square_high, 1);
        assert!(s.more_square);
        assert_eq!(s.verdict, Verdict::Reproduced);
    }

    #[test]
    fn the_shift_compares_the_centroids_of_the_ordered_regions() {
        let dry = [place(120.0, 7.0, 0.5, 0.0), place(100.0, 5.0, 0.4, 0.0)];
        let wet = [place(60.0, 9.0, 0.7, 0.0), place(40.0, 11.0, 0.8, 0.0)];
        let cd = centroid(&dry.iter().collect::<Vec<_>>(), 0.25);
        let cw = centroid(&wet.iter().collect::<Vec<_>>(), 0.6);
        assert_eq!(cd, Some((110.0, 6.0)));
        assert_eq!(cw, Some((50.0, 10.0)));
        assert_eq!(shift(cd, cw), Verdict::Reproduced);
        assert_eq!(shift(cw, cd), Verdict::NotReproduced);
        assert_eq!(shift(cd, Some((50.0, 5.0))), Verdict::Partly);
        assert_eq!(shift(cd, None), Verdict::Undecided);
        // A region below its level is empty.
        assert_eq!(centroid(&wet.iter().collect::<Vec<_>>(), 0.9), None);
    }

    #[test]
    fn the_wet_maximum_is_judged_at_the_level_one() {
        let at = |v: f64| wet_maximum(&[place(55.0, 9.5, v, 0.0), place(95.0, 9.5, 0.1, 0.0)]).1;
        assert_eq!(at(0.97), Verdict::Reproduced);
        assert_eq!(at(0.90), Verdict::Partly);
        assert_eq!(at(0.76), Verdict::NotReproduced);
        assert_eq!(wet_maximum(&[]).1, Verdict::Undecided);
    }

    #[test]
    fn the_place_grid_has_a_row_per_amplitude_and_a_column_per_period() {
        let pl = places(&[
            run(80.0, 5.0, 1, 0.30, 0.02),
            run(80.0, 5.0, 2, 0.20, 0.02),
            run(100.0, 5.0, 1, 0.05, 0.05),
            run(100.0, 7.0, 1, 0.10, 0.20),
        ]);
        let grid = place_grid(&pl, 0.25);
        let lines: Vec<&str> = grid.lines().collect();
        assert_eq!(lines[0], "| A \\ P | 80 | 100 |");
        assert_eq!(lines[1], "|---|---|---|");
        // A = 7 first, with no place at P = 80; its (0.10 + 0.20) is ordered.
        assert_eq!(lines[2], "| 7 |  | **0.10 / 0.20** |");
        // A = 5, P = 80: the mean of two seeds, 0.25 + 0.02 at or above the level.
        assert_eq!(lines[3], "| 5 | **0.25 / 0.02** (2) | 0.05 / 0.05 |");
        assert_eq!(lines.len(), 4);
    }

    #[test]
    fn a_crossing_prints_its_error_to_one_significant_figure() {
        assert_eq!(with_error(135.50, 0.13), "135.5 ± 0.1");
        assert_eq!(with_error(135.50, 1.07), "136 ± 1");
        assert_eq!(with_error(93.4, 0.042), "93.40 ± 0.04");
        assert_eq!(with_error(93.4, 0.004), "93.40 ± 0.00");
        assert_eq!(with_error(93.4, 0.0), "93 ± 0");
    }

    #[test]
    fn an_extent_runs_between_a_rows_crossings_or_to_its_edge() {
        let spec = RefineSpec {
            quantity: "f_ordered".into(),
            level: 0.25,
            resolution: [("A".to_owned(), 1.0), ("P".to_owned(), 10.0)].into(),
            error: [("A".to_owned(), 0.5), ("P".to_owned(), 5.0)].into(),
            max_seeds: 3,
        };
        let lattice = Lattice {
            keys: vec!["A".into(), "P".into()],
            coarse: vec![vec![1.0, 7.0], vec![20.0, 60.0, 100.0, 140.0]],
        };
        let sample = |a: f64, p: f64, value: f64| Sample {
            coords: vec![a, p],
            seed: 1,
            value,
        };
        let samples = [
            // A = 1: never ordered.
            sample(1.0, 20.0, 0.1),
            sample(1.0, 60.0, 0.1),
            sample(1.0, 100.0, 0.1),
            sample(1.0, 140.0, 0.1),
            // A = 7: ordered from between 20 and 60 (refined: 40 is 0.35) to the edge.
            sample(7.0, 20.0, 0.15),
            sample(7.0, 40.0, 0.35),
            sample(7.0, 60.0, 0.5),
            sample(7.0, 100.0, 0.4),
            sample(7.0, 140.0, 0.3),
            // Off the rows (a refined A at a coarse P): not on any row along P.
            sample(4.0, 60.0, 0.9),
        ];
        let e = extents(&spec, &lattice, &samples);
        assert_eq!(e.len(), 2);
        assert!(e[0].stretches.is_empty());
        // 0.15 at 20 to 0.35 at 40: 0.25 is crossed halfway, at P = 30.
        match e[1].stretches[..] {
            [(End::Crossing { at, error: None }, End::Edge(last))] => {
                assert!((at - 30.0).abs() < 1e-9);
                assert_eq!(last, 140.0);
            }
            ref other => panic!("unexpected stretches {other:?}"),
        }
    }
}
