//! Classification sensitivity: the same runs read under other readings, q6 windows,
//! neighbour cutoffs and neighbour conditions, from their order records (or from their kept
//! frames, one record per cutoff), and each classifier scored against the numbers the paper
//! reports (docs/MODEL.md, "What the paper reports").

use crate::analysis::record::OrderRecord;
use crate::analysis::statistics::{mean, sample_sd};
use crate::config::{Order, Scheme};
use crate::study::plot::state_point;
use crate::study::ResultRow;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The settings the paper leaves open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Classifier {
    pub cutoff: f64,
    pub window: f64,
    pub min_neighbors: usize,
    pub hexagonal_min_neighbors: usize,
    pub square_exactly_four: bool,
    pub scheme: Scheme,
}

impl Classifier {
    pub fn from_order(order: &Order) -> Classifier {
        Classifier {
            cutoff: order.cutoff,
            window: order.window,
            min_neighbors: order.min_neighbors,
            hexagonal_min_neighbors: order.hexagonal_min_neighbors,
            square_exactly_four: order.square_exactly_four,
            scheme: order.scheme,
        }
    }

    /// The named reading this classifier is, if it is one (`analysis::order::READINGS`).
    pub fn reading(&self) -> Option<&'static str> {
        crate::analysis::order::READINGS.into_iter().find(|name| {
            crate::analysis::order::reading(name)
                .is_ok_and(|rule| self.same(&Classifier::from_order(&rule)))
        })
    }

    /// The rule in words for a table row: the reading's name first where it is one.
    pub fn label(&self) -> String {
        let rule = format!("{}, {}", self.width(), self.neighbours());
        match self.reading() {
            Some(name) => format!("{name} ({rule})"),
            None => rule,
        }
    }

    /// The window in words: `±0.03`, or `–` for the nearest reading (which has none).
    pub fn width(&self) -> String {
        if self.scheme == Scheme::Nearest {
            "–".to_string()
        } else {
            format!("±{}", self.window)
        }
    }

    /// The same checks as the configuration's `[order]` section.
    pub fn check(&self) -> Result<(), String> {
        if !(self.cutoff.is_finite() && self.cutoff > 0.0) {
            return Err(format!("cutoff {}: must be a positive number", self.cutoff));
        }
        if !(self.window.is_finite() && self.window > 0.0 && self.window <= 1.0) {
            return Err(format!("window {}: must lie in (0, 1]", self.window));
        }
        Ok(())
    }

    /// The scheme (unless windows) and the neighbour conditions in words: `N_b ≥ 3`, with
    /// `hex ≥ 6` and `sq = 4` where set.
    pub fn neighbours(&self) -> String {
        let mut text = match self.scheme {
            Scheme::Windows => String::new(),
            other => format!("{}, ", other.name()),
        };
        let _ = write!(text, "N_b ≥ {}", self.min_neighbors);
        if self.hexagonal_min_neighbors > self.min_neighbors {
            let _ = write!(text, ", hex ≥ {}", self.hexagonal_min_neighbors);
        }
        if self.square_exactly_four {
            text.push_str(", sq = 4");
        }
        text
    }

    fn rule(&self, base: &Order) -> Order {
        Order {
            cutoff: self.cutoff,
            window: self.window,
            min_neighbors: self.min_neighbors,
            hexagonal_min_neighbors: self.hexagonal_min_neighbors,
            square_exactly_four: self.square_exactly_four,
            scheme: self.scheme,
            ..base.clone()
        }
    }

    fn same(&self, other: &Classifier) -> bool {
        (self.cutoff - other.cutoff).abs() < 1e-12
            && (self.window - other.window).abs() < 1e-12
            && self.min_neighbors == other.min_neighbors
            && self.hexagonal_min_neighbors == other.hexagonal_min_neighbors
            && self.square_exactly_four == other.square_exactly_four
            && self.scheme == other.scheme
    }
}

/// One state point's mean fractions over its frames, for every classifier.
#[derive(Debug, Clone)]
pub struct PointFractions {
    pub sweep: String,
    pub row: ResultRow,
    pub frames: usize,
    /// Per classifier, in the order given.
    pub f_hex: Vec<f64>,
    pub f_sq: Vec<f64>,
    /// Standard errors of the per-cycle means, as the run's own error bar; `None` with fewer
    /// than two cycles, and for the time-averaged reading (one value per run).
    pub f_hex_se: Vec<Option<f64>>,
    pub f_sq_se: Vec<Option<f64>>,
    /// The largest change of a fraction that the record's q6 cells can cause under any of
    /// the classifiers (zero for rules whose boundaries are cell edges).
    pub largest_error: f64,
}

impl PointFractions {
    /// Read the run's order records (one per cutoff the classifiers use) with every
    /// classifier. A classifier whose cutoff no record has is an error.
    pub fn measure(
        sweep: &str,
        row: ResultRow,
        records: &[OrderRecord],
        base: &Order,
        classifiers: &[Classifier],
    ) -> Result<PointFractions, String> {
        let mut point = PointFractions {
            sweep: sweep.to_owned(),
            frames: records.first().map_or(0, OrderRecord::samples),
            f_hex: Vec::with_capacity(classifiers.len()),
            f_sq: Vec::with_capacity(classifiers.len()),
            f_hex_se: Vec::with_capacity(classifiers.len()),
            f_sq_se: Vec::with_capacity(classifiers.len()),
            largest_error: 0.0,
            row,
        };
        for c in classifiers {
            let rule = c.rule(base);
            let record = records
                .iter()
                .find(|r| r.refuses(&rule).is_none())
                .ok_or_else(|| {
                    records
                        .first()
                        .and_then(|r| r.refuses(&rule))
                        .unwrap_or_else(|| format!("{}: no order record", point.row.point))
                })?;
            let (hex, sq) = record.fractions(&rule);
            point.largest_error = point.largest_error.max(record.largest_error(&rule));
            point.f_hex.push(hex.mean);
            point.f_sq.push(sq.mean);
            point.f_hex_se.push(hex.standard_error);
            point.f_sq_se.push(sq.standard_error);
        }
        Ok(point)
    }
}

/// A number the paper reports, and how to read it from our points.
pub struct Target {
    pub name: &'static str,
    pub paper: f64,
    /// Our value for classifier `k`, where the points allow it.
    pub measure: fn(&[PointFractions], usize) -> Option<f64>,
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// Seed means per state point (A, P) among the points that pass `keep`.
fn state_means(
    points: &[PointFractions],
    k: usize,
    keep: &dyn Fn(&ResultRow) -> bool,
) -> Vec<((f64, f64), f64)> {
    let mut cells: BTreeMap<(i64, i64), (f64, f64, f64, usize)> = BTreeMap::new();
    for p in points.iter().filter(|p| keep(&p.row)) {
        let key = (
            (p.row.amplitude * 1e6).round() as i64,
            (p.row.period * 1e6).round() as i64,
        );
        let e = cells
            .entry(key)
            .or_insert((p.row.amplitude, p.row.period, 0.0, 0));
        e.2 += p.f_hex[k];
        e.3 += 1;
    }
    cells
        .values()
        .map(|&(a, pp, sum, n)| ((a, pp), sum / n as f64))
        .collect()
}

fn dry_standard(r: &ResultRow) -> bool {
    !r.wet && r.disks == 250 && close(r.gamma_b, 0.1)
}

fn max_of(v: &[((f64, f64), f64)]) -> Option<((f64, f64), f64)> {
    v.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The paper's reported numbers (docs/MODEL.md, "What the paper reports").
pub fn paper_targets() -> Vec<Target> {
    vec![
        Target {
            name: "dry, A = 6, γ_b = 0.1: largest f_hex over P (paper ≈ 0.3, at P = 80)",
            paper: 0.3,
            measure: |pts, k| {
                max_of(&state_means(pts, k, &|r| {
                    dry_standard(r) && close(r.amplitude, 6.0)
                }))
                .map(|m| m.1)
            },
        },
        Target {
            name: "dry, A = 6, γ_b = 0.01 and 0.05: mean f_hex over P (paper ≈ 0.3)",
            paper: 0.3,
            measure: |pts, k| {
                let v = state_means(pts, k, &|r| {
                    !r.wet
                        && r.disks == 250
                        && close(r.amplitude, 6.0)
                        && (close(r.gamma_b, 0.01) || close(r.gamma_b, 0.05))
                });
                (!v.is_empty()).then(|| v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64)
            },
        },
        Target {
            name: "dry (P, A) diagram, γ_b = 0.1: largest f_hex (paper ≈ 0.6)",
            paper: 0.6,
            measure: |pts, k| max_of(&state_means(pts, k, &dry_standard)).map(|m| m.1),
        },
        Target {
            name: "wet: largest f_hex (paper: reaches 1)",
            paper: 1.0,
            measure: |pts, k| {
                max_of(&state_means(pts, k, &|r| r.wet && r.disks == 250)).map(|m| m.1)
            },
        },
        Target {
            name: "wet f_hex at the wet state point nearest the dry maximum, within ΔA ≤ 1.5 \
                   and ΔP ≤ 25 (paper ≈ 0.5–0.6)",
            paper: 0.55,
            measure: |pts, k| {
                let ((a, p), _) = max_of(&state_means(pts, k, &dry_standard))?;
                state_means(pts, k, &|r| {
                    r.wet && r.disks == 250 && close(r.gamma_b, 0.1)
                })
                .into_iter()
                .filter(|((wa, wp), _)| (wa - a).abs() <= 1.5 && (wp - p).abs() <= 25.0)
                .min_by(|x, y| {
                    let d = |((wa, wp), _): &((f64, f64), f64)| {
                        ((wa - a) / 1.5).powi(2) + ((wp - p) / 25.0).powi(2)
                    };
                    d(x).total_cmp(&d(y))
                })
                .map(|m| m.1)
            },
        },
    ]
}

/// The RMS deviation from the paper's numbers that the points allow, and each value.
pub fn deviation(points: &[PointFractions], k: usize) -> (Option<f64>, Vec<Option<f64>>) {
    let values: Vec<Option<f64>> = paper_targets()
        .iter()
        .map(|t| (t.measure)(points, k))
        .collect();
    let devs: Vec<f64> = paper_targets()
        .iter()
        .zip(&values)
        .filter_map(|(t, v)| v.map(|v| (v - t.paper).powi(2)))
        .collect();
    let rms = (!devs.is_empty()).then(|| (devs.iter().sum::<f64>() / devs.len() as f64).sqrt());
    (rms, values)
}

/// The Markdown report (score table, best classifier, per-point fractions of three
/// representative points) and the CSV of every point and classifier.
pub fn score(
    points: &[PointFractions],
    classifiers: &[Classifier],
    default: &Classifier,
) -> (String, String) {
    let targets = paper_targets();
    let mut md = String::from("# Classification sensitivity\n\n");
    let sweeps: Vec<String> = {
        let mut s: Vec<String> = points.iter().map(|p| p.sweep.clone()).collect();
        s.dedup();
        s
    };
    let frames: usize = points.iter().map(|p| p.frames).sum();
    let _ = writeln!(
        md,
        "{} state points ({} frames) from {}; every classifier sees the same frames. \
         Generated by `swirl sensitivity`.\n",
        points.len(),
        frames,
        sweeps.join(", ")
    );
    let bound = points.iter().map(|p| p.largest_error).fold(0.0, f64::max);
    if bound > 0.0 {
        let _ = writeln!(
            md,
            "Some classifier's window edges fall inside the order records' q6 cells: its \
             fractions may be off by up to {bound:.2e} (the share of disk-samples in the cut \
             cells); windows that are multiples of 5e-5 are read exactly.\n"
        );
    }
    md.push_str("The paper's numbers a classifier is scored on (RMS of the differences):\n\n");
    for (i, t) in targets.iter().enumerate() {
        let _ = writeln!(md, "- T{}: {}", i + 1, t.name);
    }
    md.push('\n');
    let mut ranked: Vec<(usize, Option<f64>, Vec<Option<f64>>)> = (0..classifiers.len())
        .map(|k| {
            let (rms, values) = deviation(points, k);
            (k, rms, values)
        })
        .collect();
    ranked.sort_by(|a, b| {
        a.1.unwrap_or(f64::INFINITY)
            .total_cmp(&b.1.unwrap_or(f64::INFINITY))
    });
    let fmt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    if ranked.first().is_none_or(|r| r.1.is_none()) {
        md.push_str(
            "**No paper number can be read from these points** (they need the dry A = 6 curves, \
             the dry diagram or wet points at N = 250).\n\n",
        );
    } else if let Some((best, rms, _)) = ranked.first() {
        let c = classifiers[*best];
        let default_rms = classifiers
            .iter()
            .position(|c| c.same(default))
            .and_then(|k| deviation(points, k).0);
        let _ = writeln!(
            md,
            "**Closest to the paper:** cutoff r_q = {}, window {}, {} (RMS {}). \
             **Default** (frozen by validation case 13 on reference packings, not by this \
             score): cutoff {}, window {}, {} (RMS {}).\n",
            c.cutoff,
            c.width(),
            c.neighbours(),
            fmt(*rms),
            default.cutoff,
            default.width(),
            default.neighbours(),
            fmt(default_rms)
        );
    }
    md.push_str("| r_q | window | neighbours |");
    for i in 0..targets.len() {
        let _ = write!(md, " T{} |", i + 1);
    }
    md.push_str(" RMS |\n|---|---|---|");
    md.push_str(&"---|".repeat(targets.len() + 1));
    md.push('\n');
    md.push_str("| paper | | |");
    for t in &targets {
        let _ = write!(md, " {} |", t.paper);
    }
    md.push_str(" 0 |\n");
    for (k, rms, values) in &ranked {
        let c = classifiers[*k];
        let mark = if c.same(default) { " (default)" } else { "" };
        let _ = write!(
            md,
            "| {}{mark} | {} | {} |",
            c.cutoff,
            c.width(),
            c.neighbours()
        );
        for v in values {
            let _ = write!(md, " {} |", fmt(*v));
        }
        let _ = writeln!(md, " {} |", fmt(*rms));
    }

    // Three representative points: the dry and the wet point richest in hexagonal order
    // (with the default), and the dry point richest in square order.
    let k0 = classifiers.iter().position(|c| c.same(default));
    if let Some(k0) = k0 {
        let pick = |wet: bool, hex: bool| {
            points.iter().filter(|p| p.row.wet == wet).max_by(|a, b| {
                let (x, y) = if hex {
                    (a.f_hex[k0], b.f_hex[k0])
                } else {
                    (a.f_sq[k0], b.f_sq[k0])
                };
                x.total_cmp(&y)
            })
        };
        let reps: Vec<&PointFractions> = [pick(false, true), pick(false, false), pick(true, true)]
            .into_iter()
            .flatten()
            .collect();
        md.push_str("\n## f_hex / f_sq of three state points under every classifier\n\n");
        md.push_str("| r_q | window | neighbours |");
        for p in &reps {
            let _ = write!(
                md,
                " {} {} |",
                if p.row.wet { "wet" } else { "dry" },
                p.row.point
            );
        }
        md.push_str("\n|---|---|---|");
        md.push_str(&"---|".repeat(reps.len()));
        md.push('\n');
        for (k, c) in classifiers.iter().enumerate() {
            let mark = if c.same(default) { " (default)" } else { "" };
            let _ = write!(
                md,
                "| {}{mark} | {} | {} |",
                c.cutoff,
                c.width(),
                c.neighbours()
            );
            for p in &reps {
                let _ = write!(md, " {:.3} / {:.3} |", p.f_hex[k], p.f_sq[k]);
            }
            md.push('\n');
        }
    }

    let mut csv = String::from(
        "sweep,point,P,A,gamma_b,N,wet,seed,frames,cutoff,window,min_neighbors,\
         hexagonal_min_neighbors,square_exactly_four,scheme,f_hex,f_hex_se,f_sq,f_sq_se\n",
    );
    for p in points {
        for (k, c) in classifiers.iter().enumerate() {
            let r = &p.row;
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                p.sweep,
                r.point,
                r.period,
                r.amplitude,
                r.gamma_b,
                r.disks,
                r.wet,
                r.seed,
                p.frames,
                c.cutoff,
                c.window,
                c.min_neighbors,
                c.hexagonal_min_neighbors,
                c.square_exactly_four,
                c.scheme.name(),
                p.f_hex[k],
                optional(p.f_hex_se[k]),
                p.f_sq[k],
                optional(p.f_sq_se[k])
            );
        }
    }
    (md, csv)
}

fn optional(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// The points pooled over seeds, under every classifier: mean, sample standard deviation
/// of the seeds, and the mean of the runs' block errors beside it. Markdown and CSV.
pub fn states(points: &[PointFractions], classifiers: &[Classifier]) -> (String, String) {
    let mut groups: BTreeMap<(String, String), Vec<&PointFractions>> = BTreeMap::new();
    for p in points {
        groups
            .entry((p.sweep.clone(), state_point(&p.row)))
            .or_default()
            .push(p);
    }
    let mut md = String::from(
        "## State points, seeds pooled\n\nMean ± the seeds' sample standard deviation, with \
         the mean block error of one run (standard error of its per-cycle means) in brackets.\n\n\
         | sweep | state | seeds | rule | f_hex | f_sq |\n|---|---|---|---|---|---|\n",
    );
    let mut csv = String::from(
        "sweep,state,seeds,cutoff,window,min_neighbors,hexagonal_min_neighbors,\
         square_exactly_four,scheme,f_hex,f_hex_seed_sd,f_hex_block_se,f_sq,f_sq_seed_sd,\
         f_sq_block_se\n",
    );
    let fmt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    for ((sweep, state), runs) in &groups {
        for (k, c) in classifiers.iter().enumerate() {
            let pool = |f: fn(&PointFractions, usize) -> f64| -> Vec<f64> {
                runs.iter().map(|p| f(p, k)).collect()
            };
            let hex = pool(|p, k| p.f_hex[k]);
            let sq = pool(|p, k| p.f_sq[k]);
            let block = |f: fn(&PointFractions, usize) -> Option<f64>| -> Option<f64> {
                let v: Option<Vec<f64>> = runs.iter().map(|p| f(p, k)).collect();
                v.filter(|v| !v.is_empty()).map(|v| mean(&v))
            };
            let hex_block = block(|p, k| p.f_hex_se[k]);
            let sq_block = block(|p, k| p.f_sq_se[k]);
            let _ = writeln!(
                md,
                "| {sweep} | {state} | {} | {} | {:.3} ± {} ({}) | {:.3} ± {} ({}) |",
                runs.len(),
                c.label(),
                mean(&hex),
                fmt(sample_sd(&hex)),
                fmt(hex_block),
                mean(&sq),
                fmt(sample_sd(&sq)),
                fmt(sq_block),
            );
            let _ = writeln!(
                csv,
                "{sweep},{state},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                runs.len(),
                c.cutoff,
                c.window,
                c.min_neighbors,
                c.hexagonal_min_neighbors,
                c.square_exactly_four,
                c.scheme.name(),
                mean(&hex),
                optional(sample_sd(&hex)),
                optional(hex_block),
                mean(&sq),
                optional(sample_sd(&sq)),
                optional(sq_block),
            );
        }
    }
    (md, csv)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec2;

    /// A perfect triangular patch: the interior disks are hexagonal under every cutoff that
    /// takes the first shell only, and a wider window never classifies fewer.
    #[test]
    fn wider_windows_never_classify_fewer_disks_as_hexagonal() {
        let mut positions = Vec::new();
        for i in -6i32..=6 {
            for j in -6i32..=6 {
                let x = i as f64 + 0.5 * j as f64;
                let y = j as f64 * 3f64.sqrt() / 2.0;
                // A small deterministic distortion.
                let d = 0.02 * ((i * 7 + j * 13) % 5) as f64 / 5.0;
                positions.push(Vec2::new(x + d, y - d));
            }
        }
        let row = crate::study::parse_results(
            &format!(
                "{}\n0,p,80,6,0.1,250,0.4,false,1,quick,10,5,0,,0,,1,0,x\n",
                crate::study::RESULTS_HEADER
            ),
            "t",
        )
        .unwrap()
        .remove(0);
        let classifiers: Vec<Classifier> = [0.01, 0.03, 0.05, 0.1]
            .iter()
            .map(|&w| Classifier {
                cutoff: 1.2,
                window: w,
                min_neighbors: 3,
                hexagonal_min_neighbors: 3,
                square_exactly_four: false,
                scheme: Scheme::Windows,
            })
            .collect();
        let record = OrderRecord::from_frames(&[(0, positions)], 1.2, 1).unwrap();
        let p =
            PointFractions::measure("t", row, &[record], &Order::default(), &classifiers).unwrap();
        for w in p.f_hex.windows(2) {
            assert!(w[1] >= w[0], "{:?}", p.f_hex);
        }
        // 11 × 11 interior disks have six neighbours each.
        assert!(p.f_hex[3] >= 121.0 / 169.0, "{:?}", p.f_hex);
    }
}
