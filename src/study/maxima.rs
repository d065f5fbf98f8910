//! Where a curve has its maximum, and how the maximum moves from one curve to the next: the
//! rules of `validation/paper/criteria.md` ("The maximum of a curve, and how it moves") as
//! pure functions, and a table of them under every classifier of a sensitivity run.
//!
//! A curve is a quantity's seed mean m(x) with its error s(x) (the seeds' standard deviation
//! over √n; a single seed's own block error). Its **maximum set** T holds every x whose mean
//! lies within `2 sqrt(s*² + s(x)²)` of the largest, m(x*). From one curve to the next the
//! maximum **moves to smaller x** when every x of the second T is smaller than every x of
//! the first, **to larger x** when every one is larger, and is **not resolved** otherwise;
//! when both sets are the one smallest x of their grids the step is **at the grid's edge**.
//! The second curve's largest mean is **higher** when it exceeds the first's by more than
//! `2 sqrt(s₁² + s₂²)`, **lower** when it falls short by more, **not resolved** otherwise.

use crate::analysis::statistics::{mean, sample_sd};
use crate::study::sensitivity::{Classifier, PointFractions};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// One point of a curve: x, the mean and its error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    pub x: f64,
    pub mean: f64,
    pub error: f64,
}

/// The point with the largest mean (the first of equal ones); `None` for an empty curve.
pub fn largest(curve: &[Level]) -> Option<Level> {
    curve
        .iter()
        .copied()
        .fold(None, |best: Option<Level>, l| match best {
            Some(b) if b.mean >= l.mean => Some(b),
            _ => Some(l),
        })
}

/// The maximum set T: every x whose mean lies within `2 sqrt(s*² + s²)` of the largest, in
/// ascending x.
pub fn maximum_set(curve: &[Level]) -> Vec<f64> {
    let Some(top) = largest(curve) else {
        return Vec::new();
    };
    let mut set: Vec<f64> = curve
        .iter()
        .filter(|l| top.mean - l.mean <= 2.0 * top.error.hypot(l.error))
        .map(|l| l.x)
        .collect();
    set.sort_by(f64::total_cmp);
    set
}

/// How the maximum moves from one curve to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Move {
    Smaller,
    Larger,
    NotResolved,
    /// Both maxima are the one smallest x of their grids.
    AtEdge,
}

impl Move {
    pub fn words(self) -> &'static str {
        match self {
            Move::Smaller => "smaller",
            Move::Larger => "larger",
            Move::NotResolved => "not resolved",
            Move::AtEdge => "at the grid's edge",
        }
    }
}

/// The move from curve `first` to curve `second` (each a maximum set and its grid's
/// smallest x).
pub fn movement(first: (&[f64], f64), second: (&[f64], f64)) -> Move {
    let (a, a_min) = first;
    let (b, b_min) = second;
    if a.is_empty() || b.is_empty() {
        return Move::NotResolved;
    }
    if a == [a_min] && b == [b_min] {
        return Move::AtEdge;
    }
    if b.iter().all(|y| a.iter().all(|x| y < x)) {
        Move::Smaller
    } else if b.iter().all(|y| a.iter().all(|x| y > x)) {
        Move::Larger
    } else {
        Move::NotResolved
    }
}

/// How the second curve's largest mean compares with the first's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Height {
    Higher,
    Lower,
    NotResolved,
}

/// The second largest mean against the first: the verdict, the difference and the
/// threshold `2 sqrt(s₁² + s₂²)`.
pub fn height(first: Level, second: Level) -> (Height, f64, f64) {
    let difference = second.mean - first.mean;
    let threshold = 2.0 * first.error.hypot(second.error);
    let verdict = if difference > threshold {
        Height::Higher
    } else if -difference > threshold {
        Height::Lower
    } else {
        Height::NotResolved
    };
    (verdict, difference, threshold)
}

/// The curves of `quantity` (`f_hex` or `f_sq`) against `x`, one per value of `series`, under
/// classifier `k`: seeds pooled per (series, x), in ascending order of both.
pub fn curves(
    points: &[PointFractions],
    k: usize,
    x: &str,
    series: &str,
    quantity: &str,
) -> Result<Vec<(f64, Vec<Level>)>, String> {
    let key = |v: f64| (v * 1e9).round() as i64;
    // The runs of one x, keyed by x; the curves of one series value, keyed by that value.
    type Runs<'a> = BTreeMap<i64, (f64, Vec<&'a PointFractions>)>;
    let mut cells: BTreeMap<i64, (f64, Runs)> = BTreeMap::new();
    for p in points {
        let value = |name: &str| {
            p.row
                .get(name)
                .ok_or_else(|| format!("{}: no `{name}` in its results", p.row.point))
        };
        let (s, xv) = (value(series)?, value(x)?);
        cells
            .entry(key(s))
            .or_insert_with(|| (s, BTreeMap::new()))
            .1
            .entry(key(xv))
            .or_insert_with(|| (xv, Vec::new()))
            .1
            .push(p);
    }
    let pick = |p: &PointFractions| -> (f64, Option<f64>) {
        if quantity == "f_sq" {
            (p.f_sq[k], p.f_sq_se[k])
        } else {
            (p.f_hex[k], p.f_hex_se[k])
        }
    };
    Ok(cells
        .into_values()
        .map(|(s, by_x)| {
            let curve = by_x
                .into_values()
                .map(|(xv, runs)| {
                    let values: Vec<f64> = runs.iter().map(|p| pick(p).0).collect();
                    let error = match sample_sd(&values) {
                        Some(sd) => sd / (values.len() as f64).sqrt(),
                        None => pick(runs[0]).1.unwrap_or(0.0),
                    };
                    Level {
                        x: xv,
                        mean: mean(&values),
                        error,
                    }
                })
                .collect();
            (s, curve)
        })
        .collect())
}

/// A number as a table writes it: four decimals at most, trailing zeros dropped.
pub(crate) fn number(v: f64) -> String {
    let s = format!("{v:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// A Markdown section: for every classifier, each curve's maximum set and largest mean, and
/// each step from one series value to the next (the move and the heights).
pub fn maxima_table(
    points: &[PointFractions],
    classifiers: &[Classifier],
    x: &str,
    series: &str,
    quantity: &str,
) -> Result<String, String> {
    let mut md = format!(
        "## The maximum of {quantity} against {x}, one curve per {series}\n\n\
         Each curve's maximum set T holds the {x} whose seed mean lies within \
         `2 sqrt(s*² + s²)` of the largest (s: the seeds' sd / √n); a step moves the maximum \
         to smaller (larger) {x} when every {x} of the next T is smaller (larger) than every \
         one of this T. Heights: the next largest mean minus this one, against \
         `2 sqrt(s₁² + s₂²)` in brackets.\n\n\
         | rule | {series}: T; largest (± s) | steps: move; height |\n|---|---|---|\n"
    );
    for (k, c) in classifiers.iter().enumerate() {
        let curves = curves(points, k, x, series, quantity)?;
        let summary: Vec<(f64, Vec<f64>, f64, Level)> = curves
            .iter()
            .filter_map(|(s, curve)| {
                let top = largest(curve)?;
                let grid_min = curve.iter().map(|l| l.x).fold(f64::INFINITY, f64::min);
                Some((*s, maximum_set(curve), grid_min, top))
            })
            .collect();
        let sets: Vec<String> = summary
            .iter()
            .map(|(s, set, _, top)| {
                let set: Vec<String> = set.iter().map(|v| number(*v)).collect();
                format!(
                    "{}: {{{}}}; {:.3} ± {:.3}",
                    number(*s),
                    set.join(", "),
                    top.mean,
                    top.error
                )
            })
            .collect();
        let steps: Vec<String> = summary
            .windows(2)
            .map(|pair| {
                let (a, b) = (&pair[0], &pair[1]);
                let step = movement((&a.1, a.2), (&b.1, b.2));
                let (h, difference, threshold) = height(a.3, b.3);
                let h = match h {
                    Height::Higher => "higher",
                    Height::Lower => "lower",
                    Height::NotResolved => "not resolved",
                };
                format!(
                    "{} → {}: {}; {h} ({difference:+.3} against {threshold:.3})",
                    number(a.0),
                    number(b.0),
                    step.words()
                )
            })
            .collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            c.label(),
            sets.join("<br>"),
            steps.join("<br>")
        );
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(points: &[(f64, f64, f64)]) -> Vec<Level> {
        points
            .iter()
            .map(|&(x, mean, error)| Level { x, mean, error })
            .collect()
    }

    #[test]
    fn the_maximum_set_holds_every_x_within_two_combined_errors_of_the_largest() {
        // 0.40 ± 0.01 is the largest; 0.38 ± 0.005 lies 0.02 below, within
        // 2·sqrt(0.01² + 0.005²) = 0.0224; 0.35 lies 0.05 below, outside.
        let c = curve(&[
            (80.0, 0.35, 0.01),
            (110.0, 0.40, 0.01),
            (140.0, 0.38, 0.005),
        ]);
        assert_eq!(maximum_set(&c), [110.0, 140.0]);
        assert_eq!(largest(&c).unwrap().x, 110.0);
        assert!(maximum_set(&[]).is_empty());
    }

    #[test]
    fn a_move_needs_every_x_of_one_set_beyond_every_x_of_the_other() {
        let grid_min = 20.0;
        assert_eq!(
            movement((&[110.0], grid_min), (&[50.0], grid_min)),
            Move::Smaller
        );
        assert_eq!(
            movement((&[80.0], grid_min), (&[110.0, 140.0], grid_min)),
            Move::Larger
        );
        // Overlapping sets: not resolved.
        assert_eq!(
            movement((&[110.0], grid_min), (&[110.0, 140.0], grid_min)),
            Move::NotResolved
        );
        // Both at their grids' smallest x: the edge, not a move.
        assert_eq!(movement((&[20.0], 20.0), (&[15.0], 15.0)), Move::AtEdge);
        // One of them at the edge with a spread set is judged as a move.
        assert_eq!(
            movement((&[50.0, 80.0], 20.0), (&[20.0], 20.0)),
            Move::Smaller
        );
    }

    #[test]
    fn a_height_counts_only_beyond_two_combined_errors() {
        let a = Level {
            x: 0.0,
            mean: 0.379,
            error: 0.0127,
        };
        let b = Level {
            x: 0.0,
            mean: 0.446,
            error: 0.0098,
        };
        let (h, d, t) = height(a, b);
        assert_eq!(h, Height::Higher);
        assert!((d - 0.067).abs() < 1e-12);
        assert!((t - 2.0 * (0.0127f64.powi(2) + 0.0098f64.powi(2)).sqrt()).abs() < 1e-12);
        assert_eq!(height(b, a).0, Height::Lower);
        let c = Level { mean: 0.39, ..a };
        assert_eq!(height(a, c).0, Height::NotResolved);
    }
}
