//! The figures of a sweep, drawn from its results: curves with error bars, (P, A) diagrams
//! as coloured points like the paper's, seed scatter, and snapshot panels. Every figure
//! names the fidelity and protocol it was made with.

use crate::analysis::statistics;
use crate::io::svg::{self, escape};
use crate::study::{PlotKind, PlotSpec, ResultRow};
use std::collections::BTreeMap;
use std::fmt::Write as _;

const WIDTH: f64 = 760.0;
const HEIGHT: f64 = 500.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 150.0;
const TOP: f64 = 62.0;
const BOTTOM: f64 = 56.0;

/// A figure file: its name and its contents.
pub struct FigureFile {
    pub name: String,
    pub contents: Vec<u8>,
}

/// The label of a plot key.
pub fn key_label(key: &str) -> &str {
    match crate::config::symbol(key) {
        Some(s) => s.label,
        None => match key {
            "filling_fraction" => "f_f",
            other => other,
        },
    }
}

/// "quick fidelity: 10 cycles, mean over the last 5; seeds 1, 2" from the rows.
pub fn fidelity_line(rows: &[ResultRow]) -> String {
    let mut fidelities: Vec<&str> = rows.iter().map(|r| r.fidelity.as_str()).collect();
    fidelities.dedup();
    let mut protocols: Vec<(u64, u64)> =
        rows.iter().map(|r| (r.cycles, r.averaged_cycles)).collect();
    protocols.sort_unstable();
    protocols.dedup();
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let protocol: Vec<String> = protocols
        .iter()
        .map(|(c, a)| format!("{c} cycles, mean over the last {a}"))
        .collect();
    let seeds: Vec<String> = seeds.iter().map(u64::to_string).collect();
    format!(
        "{} fidelity: {}; dt = t_c/50; seed{} {}",
        fidelities.join("/"),
        protocol.join(" or "),
        if seeds.len() > 1 { "s" } else { "" },
        seeds.join(", ")
    )
}

struct Scale {
    lo: f64,
    hi: f64,
}

impl Scale {
    fn of(values: impl Iterator<Item = f64>) -> Scale {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        if hi - lo < 1e-9 {
            (lo, hi) = (lo - 0.5, hi + 0.5);
        }
        let pad = 0.06 * (hi - lo);
        Scale {
            lo: lo - pad,
            hi: hi + pad,
        }
    }
    fn fraction(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }
    fn ticks(&self) -> Vec<f64> {
        let raw = (self.hi - self.lo) / 6.0;
        let step = svg::nice_step(raw, &[1.0, 2.0, 2.5, 5.0, 10.0]);
        let mut t = (self.lo / step).ceil() * step;
        let mut out = Vec::new();
        while t <= self.hi + 1e-9 * step {
            out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
            t += step;
        }
        out
    }
}

fn tick_label(t: f64) -> String {
    let s = format!("{t:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_owned()
}

/// The frame of a plot: title, subtitle, axes with ticks and labels. Returns the plot
/// area's width and height.
fn frame(
    out: &mut String,
    title: &str,
    subtitle: &str,
    x: Option<&Scale>,
    y: &Scale,
    xl: &str,
    yl: &str,
) -> (f64, f64) {
    let plot_w = WIDTH - LEFT - RIGHT;
    let plot_h = HEIGHT - TOP - BOTTOM;
    svg::open(out, WIDTH, HEIGHT, 12);
    let _ = writeln!(
        out,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
        WIDTH / 2.0,
        escape(title)
    );
    let _ = writeln!(
        out,
        r##"<text x="{}" y="42" text-anchor="middle" font-size="11" fill="#555">{}</text>"##,
        WIDTH / 2.0,
        escape(subtitle)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{LEFT}" y="{TOP}" width="{plot_w}" height="{plot_h}" fill="none" stroke="#333"/>"##
    );
    for t in x.map(Scale::ticks).unwrap_or_default() {
        let x = x.expect("ticks imply a scale");
        let px = LEFT + x.fraction(t) * plot_w;
        let _ = writeln!(
            out,
            r##"<line x1="{px:.1}" y1="{TOP}" x2="{px:.1}" y2="{:.1}" stroke="#e4e4e4"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            TOP + plot_h,
            TOP + plot_h + 16.0,
            tick_label(t)
        );
    }
    for t in y.ticks() {
        let py = TOP + (1.0 - y.fraction(t)) * plot_h;
        let _ = writeln!(
            out,
            r##"<line x1="{LEFT}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            LEFT + plot_w,
            LEFT - 6.0,
            py + 4.0,
            tick_label(t)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        LEFT + plot_w / 2.0,
        HEIGHT - 16.0,
        escape(xl)
    );
    let _ = writeln!(
        out,
        r#"<text x="20" y="{:.1}" text-anchor="middle" transform="rotate(-90 20 {:.1})">{}</text>"#,
        TOP + plot_h / 2.0,
        TOP + plot_h / 2.0,
        escape(yl)
    );
    (plot_w, plot_h)
}

/// One curve point: the mean, and its error bar (half-width).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    pub x: f64,
    pub y: f64,
    pub error: Option<f64>,
}

/// Mean of the rows of one (series, x) cell, with its error bar: with several seeds the
/// standard error of the seed mean, `sd/sqrt(n)`; with one, the run's block standard error.
pub fn cell(rows: &[&ResultRow], quantity: &str) -> (f64, Option<f64>) {
    let values: Vec<f64> = rows.iter().filter_map(|r| r.get(quantity)).collect();
    let mean = statistics::mean(&values);
    let error = statistics::standard_error(&values)
        .or_else(|| rows.first().and_then(|r| r.standard_error(quantity)));
    (mean, error)
}

/// Lines of `quantity` against `x`, one per value of `series`, with error bars.
pub fn curves_svg(
    rows: &[ResultRow],
    x: &str,
    series: &str,
    quantity: &str,
    title: &str,
) -> String {
    let mut groups: BTreeMap<i64, (f64, BTreeMap<i64, Vec<&ResultRow>>)> = BTreeMap::new();
    for r in rows {
        let (Some(s), Some(xv)) = (r.get(series), r.get(x)) else {
            continue;
        };
        let key = (s * 1e6).round() as i64;
        groups
            .entry(key)
            .or_insert_with(|| (s, BTreeMap::new()))
            .1
            .entry((xv * 1e6).round() as i64)
            .or_default()
            .push(r);
    }
    let curves: Vec<(f64, Vec<CurvePoint>)> = groups
        .values()
        .map(|(s, cells)| {
            let points = cells
                .values()
                .map(|cell_rows| {
                    let (y, error) = cell(cell_rows, quantity);
                    CurvePoint {
                        x: cell_rows[0].get(x).unwrap_or(f64::NAN),
                        y,
                        error,
                    }
                })
                .collect();
            (*s, points)
        })
        .collect();
    let xs = Scale::of(curves.iter().flat_map(|c| c.1.iter().map(|p| p.x)));
    let top = curves
        .iter()
        .flat_map(|c| c.1.iter().map(|p| p.y + p.error.unwrap_or(0.0)))
        .fold(0.0f64, f64::max);
    let ys = Scale {
        lo: 0.0,
        hi: (top * 1.1).clamp(0.1, 1.05),
    };
    let mut out = String::new();
    let (plot_w, plot_h) = frame(
        &mut out,
        title,
        &fidelity_line(rows),
        Some(&xs),
        &ys,
        key_label(x),
        key_label(quantity),
    );
    let px = |v: f64| LEFT + xs.fraction(v) * plot_w;
    let py = |v: f64| TOP + (1.0 - ys.fraction(v)) * plot_h;
    for (k, (s, points)) in curves.iter().enumerate() {
        let colour = svg::colour(k);
        let line: Vec<String> = points
            .iter()
            .map(|p| format!("{:.1},{:.1}", px(p.x), py(p.y)))
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
            line.join(" ")
        );
        for p in points {
            if let Some(e) = p.error {
                let _ = writeln!(
                    out,
                    r#"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="{colour}"/><line x1="{3:.1}" y1="{1:.1}" x2="{4:.1}" y2="{1:.1}" stroke="{colour}"/><line x1="{3:.1}" y1="{2:.1}" x2="{4:.1}" y2="{2:.1}" stroke="{colour}"/>"#,
                    px(p.x),
                    py(p.y - e),
                    py(p.y + e),
                    px(p.x) - 3.0,
                    px(p.x) + 3.0
                );
            }
            let _ = writeln!(
                out,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{colour}"/>"#,
                px(p.x),
                py(p.y)
            );
        }
        let label = format!("{} = {}", escape(key_label(series)), tick_label(*s));
        line_legend(&mut out, k, colour, &label);
    }
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" font-size="10" fill="#555">error bars: 1 s.e.</text>"##,
        WIDTH - RIGHT + 12.0,
        TOP + 18.0 * curves.len() as f64 + 24.0
    );
    svg::close(&mut out);
    out
}

/// A colour for a fraction in [0, 1]: light yellow (0) through green and blue to dark
/// purple (1), close to viridis read backwards.
pub fn colour_of(v: f64) -> String {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [253.0, 231.0, 37.0]),
        (0.25, [94.0, 201.0, 98.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [59.0, 82.0, 139.0]),
        (1.0, [68.0, 1.0, 84.0]),
    ];
    let v = if v.is_finite() {
        v.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let k = STOPS.iter().rposition(|s| s.0 <= v).unwrap_or(0).min(3);
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let t = (v - a.0) / (b.0 - a.0);
    let c: Vec<u8> = (0..3)
        .map(|i| (a.1[i] + t * (b.1[i] - a.1[i])).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The (x, y) plane with one coloured disk per state point (seed means), its value
/// written inside, and a colour bar from 0 to 1.
/// With `contour`, a dashed line where the ordered fraction `f_hex + f_sq` (seed means)
/// crosses that value ([`contour_segments`]).
pub fn diagram_svg(
    rows: &[ResultRow],
    x: &str,
    y: &str,
    quantity: &str,
    title: &str,
    contour: Option<f64>,
    refined: Option<&Refined>,
) -> String {
    let mut cells: BTreeMap<(i64, i64), Vec<&ResultRow>> = BTreeMap::new();
    for r in rows {
        if let (Some(xv), Some(yv)) = (r.get(x), r.get(y)) {
            cells
                .entry(((xv * 1e6).round() as i64, (yv * 1e6).round() as i64))
                .or_default()
                .push(r);
        }
    }
    let xs = Scale::of(rows.iter().filter_map(|r| r.get(x)));
    let ys = Scale::of(rows.iter().filter_map(|r| r.get(y)));
    let mut out = String::new();
    let (plot_w, plot_h) = frame(
        &mut out,
        title,
        &fidelity_line(rows),
        Some(&xs),
        &ys,
        key_label(x),
        key_label(y),
    );
    let distinct = |f: &dyn Fn(&(i64, i64)) -> i64| {
        let mut v: Vec<i64> = cells.keys().map(f).collect();
        v.sort_unstable();
        v.dedup();
        v.len().max(1) as f64
    };
    let nx = distinct(&|k| k.0);
    let ny = distinct(&|k| k.1);
    let radius = (0.42 * (plot_w / nx).min(plot_h / ny)).clamp(4.0, 22.0);
    for cell_rows in cells.values() {
        let (v, _) = cell(cell_rows, quantity);
        let cx = LEFT + xs.fraction(cell_rows[0].get(x).unwrap_or(0.0)) * plot_w;
        let cy = TOP + (1.0 - ys.fraction(cell_rows[0].get(y).unwrap_or(0.0))) * plot_h;
        let text_colour = if v > 0.45 { "white" } else { "black" };
        let _ = writeln!(
            out,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{radius:.1}" fill="{}" stroke="#444" stroke-width="0.6"/>"##,
            colour_of(v)
        );
        if radius >= 11.0 {
            let _ = writeln!(
                out,
                r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="{:.0}" fill="{text_colour}">{}</text>"#,
                cy + 3.5,
                (radius * 0.55).min(11.0),
                format!("{v:.2}").trim_start_matches('0')
            );
        }
    }
    if let Some(level) = contour {
        let to_px = |(px, py): (f64, f64)| {
            (
                LEFT + xs.fraction(px) * plot_w,
                TOP + (1.0 - ys.fraction(py)) * plot_h,
            )
        };
        // A refined map draws the dashed line on its coarse grid only (marching squares needs
        // whole squares) and marks each refined crossing with its error.
        let coarse: Vec<ResultRow> = match refined {
            Some(r) => rows
                .iter()
                .filter(|row| r.on_coarse_grid(row))
                .cloned()
                .collect(),
            None => rows.to_vec(),
        };
        for (a, b) in contour_segments(&coarse, x, y, level) {
            let ((x0, y0), (x1, y1)) = (to_px(a), to_px(b));
            let _ = writeln!(
                out,
                r##"<line x1="{x0:.1}" y1="{y0:.1}" x2="{x1:.1}" y2="{y1:.1}" stroke="#c00" stroke-width="2" stroke-dasharray="6 4"/>"##
            );
        }
        let legend = match refined {
            Some(r) => {
                for m in r.marks(x, y) {
                    let (cx, cy) = to_px((m.x, m.y));
                    if let Some(e) = m.error {
                        let (a, b) = if m.along_x {
                            (to_px((m.x - e, m.y)), to_px((m.x + e, m.y)))
                        } else {
                            (to_px((m.x, m.y - e)), to_px((m.x, m.y + e)))
                        };
                        let _ = writeln!(
                            out,
                            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#c00" stroke-width="2"/>"##,
                            a.0, a.1, b.0, b.1
                        );
                    }
                    let _ = writeln!(
                        out,
                        r##"<rect x="{:.1}" y="{:.1}" width="6" height="6" fill="#c00"/>"##,
                        cx - 3.0,
                        cy - 3.0
                    );
                }
                format!(
                    "dashed: {} = {level} on the coarse grid; red squares: where the refined \
                     lines cross it, bars ± one standard error from the seeds",
                    r.quantity_label()
                )
            }
            None => format!("dashed: f_hex + f_sq = {level}"),
        };
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" fill="#c00">{}</text>"##,
            LEFT,
            TOP + plot_h + 48.0,
            escape(&legend)
        );
    }
    // Colour bar.
    let bx = WIDTH - RIGHT + 30.0;
    let steps = 50;
    for i in 0..steps {
        let v0 = i as f64 / steps as f64;
        let h = plot_h / steps as f64;
        let _ = writeln!(
            out,
            r#"<rect x="{bx:.1}" y="{:.2}" width="18" height="{:.2}" fill="{}"/>"#,
            TOP + plot_h - (i + 1) as f64 * h,
            h + 0.3,
            colour_of(v0 + 0.5 / steps as f64)
        );
    }
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}">{}</text>"#,
            bx + 24.0,
            TOP + plot_h * (1.0 - t) + 4.0,
            tick_label(t)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        bx + 9.0,
        TOP - 8.0,
        escape(key_label(quantity))
    );
    svg::close(&mut out);
    out
}

/// The segments of the line where the ordered fraction `f_hex + f_sq` (seed means) equals
/// `level`, by marching squares on the grid of distinct x and y values with linear
/// interpolation along the cell edges; squares with a missing corner are skipped, and a
/// saddle is resolved by the mean of its four corners. In data coordinates.
pub fn contour_segments(
    rows: &[ResultRow],
    x: &str,
    y: &str,
    level: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let key = |v: f64| (v * 1e6).round() as i64;
    let mut cells: BTreeMap<(i64, i64), Vec<&ResultRow>> = BTreeMap::new();
    for r in rows {
        if let (Some(xv), Some(yv)) = (r.get(x), r.get(y)) {
            cells.entry((key(xv), key(yv))).or_default().push(r);
        }
    }
    let distinct = |f: &dyn Fn(&ResultRow) -> Option<f64>| {
        let mut v: Vec<f64> = rows.iter().filter_map(f).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| key(*a) == key(*b));
        v
    };
    let xv = distinct(&|r| r.get(x));
    let yv = distinct(&|r| r.get(y));
    let value = |i: usize, j: usize| {
        cells
            .get(&(key(xv[i]), key(yv[j])))
            .map(|c| cell(c, "f_ordered").0)
    };
    let mut segments = Vec::new();
    for i in 0..xv.len().saturating_sub(1) {
        for j in 0..yv.len().saturating_sub(1) {
            // Corners counter-clockwise from the lower left.
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let Some(z) = corners
                .iter()
                .map(|&(a, b)| value(a, b))
                .collect::<Option<Vec<f64>>>()
            else {
                continue;
            };
            let at = |k: usize| (xv[corners[k].0], yv[corners[k].1]);
            // Where each edge k (corner k to k+1) crosses the level, if it does.
            let crossing = |k: usize| {
                let (a, b) = (k, (k + 1) % 4);
                let above = |v: f64| v >= level;
                if above(z[a]) == above(z[b]) {
                    return None;
                }
                let t = (level - z[a]) / (z[b] - z[a]);
                let (pa, pb) = (at(a), at(b));
                Some((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)))
            };
            let points: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| crossing(k).map(|p| (k, p))).collect();
            match points.len() {
                2 => segments.push((points[0].1, points[1].1)),
                4 => {
                    // Saddle: the centre's side decides which edges pair up.
                    let centre_above = z.iter().sum::<f64>() / 4.0 >= level;
                    let corner0_above = z[0] >= level;
                    if centre_above == corner0_above {
                        segments.push((points[0].1, points[1].1));
                        segments.push((points[2].1, points[3].1));
                    } else {
                        segments.push((points[0].1, points[3].1));
                        segments.push((points[1].1, points[2].1));
                    }
                }
                _ => {}
            }
        }
    }
    segments
}

/// Point names without the `key=value` parts they all share, so that side by side they show
/// what differs (`A=9.5_P=55_wet=true`, `A=9.5_P=95_wet=true` → `P=55`, `P=95`); a name
/// left empty keeps its full form, and one name is kept whole.
pub fn distinguishing_labels(names: &[&str]) -> Vec<String> {
    // Split at the `_` before each `key=`: keys may hold `_` (`gamma_b`), values do not.
    let parts = |name: &str| -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let mut prefix = String::new();
        for piece in name.split('_') {
            if piece.contains('=') {
                out.push(format!("{prefix}{piece}"));
                prefix.clear();
            } else {
                prefix.push_str(piece);
                prefix.push('_');
            }
        }
        if !prefix.is_empty() {
            out.push(prefix.trim_end_matches('_').to_owned());
        }
        out
    };
    // A string value is written `key=-value-` in point names; show it as `key=value`.
    let clean = |part: &str| -> String {
        match part.split_once('=') {
            Some((k, v)) if v.len() > 2 && v.starts_with('-') && v.ends_with('-') => {
                format!("{k}={}", &v[1..v.len() - 1])
            }
            _ => part.to_owned(),
        }
    };
    let split: Vec<Vec<String>> = names.iter().map(|n| parts(n)).collect();
    if names.len() < 2 {
        return names.iter().map(|n| n.to_string()).collect();
    }
    let shared = |p: &String| split.iter().all(|s| s.contains(p));
    split
        .iter()
        .zip(names)
        .map(|(s, name)| {
            let own: Vec<String> = s.iter().filter(|p| !shared(p)).map(|p| clean(p)).collect();
            if own.is_empty() {
                name.to_string()
            } else {
                own.join(" ")
            }
        })
        .collect()
}

/// A point's name without its seed: the rows of one state point.
pub fn state_point(row: &ResultRow) -> String {
    match row.point.rfind("_seed=") {
        Some(i) => row.point[..i].to_owned(),
        None if row.point.starts_with("seed=") => "default".to_owned(),
        None => row.point.clone(),
    }
}

/// Seed statistics of one state point.
#[derive(Debug, Clone, PartialEq)]
pub struct SeedStats {
    pub point: String,
    pub seeds: usize,
    pub mean: f64,
    /// Seed-to-seed standard deviation (n − 1).
    pub sd: f64,
    pub min: f64,
    pub max: f64,
    /// Mean over seeds of each run's own block standard error.
    pub block_se: f64,
}

pub fn seed_stats(rows: &[ResultRow], quantity: &str) -> Vec<SeedStats> {
    let mut groups: Vec<(String, Vec<&ResultRow>)> = Vec::new();
    for r in rows {
        let p = state_point(r);
        match groups.iter_mut().find(|g| g.0 == p) {
            Some(g) => g.1.push(r),
            None => groups.push((p, vec![r])),
        }
    }
    groups
        .into_iter()
        .map(|(point, rs)| {
            let v: Vec<f64> = rs.iter().filter_map(|r| r.get(quantity)).collect();
            let mean = statistics::mean(&v);
            let sd = statistics::sample_sd(&v).unwrap_or(0.0);
            let ses: Vec<f64> = rs
                .iter()
                .filter_map(|r| r.standard_error(quantity))
                .collect();
            SeedStats {
                point,
                seeds: v.len(),
                mean,
                sd,
                min: v.iter().copied().fold(f64::INFINITY, f64::min),
                max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                block_se: ses.iter().sum::<f64>() / (ses.len().max(1) as f64),
            }
        })
        .collect()
}

/// Markdown table of the seed statistics of f_hex and f_sq.
pub fn seed_table(rows: &[ResultRow]) -> String {
    let mut t = String::from(
        "| state point | quantity | seeds | mean | seed-to-seed sd | min | max | mean block s.e. |\n|---|---|---|---|---|---|---|---|\n",
    );
    for q in ["f_hex", "f_sq"] {
        for s in seed_stats(rows, q) {
            let _ = writeln!(
                t,
                "| {} | {q} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
                s.point, s.seeds, s.mean, s.sd, s.min, s.max, s.block_se
            );
        }
    }
    t
}

/// Each seed as a dot, the mean with ± one seed-to-seed sd, per state point.
pub fn seeds_svg(rows: &[ResultRow], title: &str) -> String {
    let hex = seed_stats(rows, "f_hex");
    let sq = seed_stats(rows, "f_sq");
    let n = hex.len().max(1) as f64;
    let xs = Scale {
        lo: -0.5,
        hi: n - 0.5,
    };
    let ys = Scale { lo: 0.0, hi: 1.0 };
    let mut out = String::new();
    let (plot_w, plot_h) = frame(
        &mut out,
        title,
        &fidelity_line(rows),
        None,
        &ys,
        "state point",
        "fraction",
    );
    let px = |v: f64| LEFT + xs.fraction(v) * plot_w;
    let py = |v: f64| TOP + (1.0 - ys.fraction(v)) * plot_h;
    for (k, (quantity, stats, colour)) in [
        ("f_hex", &hex, svg::PALETTE[2]),
        ("f_sq", &sq, svg::PALETTE[1]),
    ]
    .iter()
    .enumerate()
    {
        let shift = if k == 0 { -0.12 } else { 0.12 };
        for (i, s) in stats.iter().enumerate() {
            let x = px(i as f64 + shift);
            for r in rows.iter().filter(|r| state_point(r) == s.point) {
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="none" stroke="{colour}"/>"#,
                    x - 8.0,
                    py(r.get(quantity).unwrap_or(0.0))
                );
            }
            let _ = writeln!(
                out,
                r#"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="{colour}" stroke-width="1.5"/><circle cx="{x:.1}" cy="{:.1}" r="4" fill="{colour}"/>"#,
                py(s.mean - s.sd),
                py(s.mean + s.sd),
                py(s.mean)
            );
        }
        let ly = TOP + 12.0 + 18.0 * k as f64;
        let lx = WIDTH - RIGHT + 12.0;
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{ly:.1}" r="4" fill="{colour}"/><text x="{:.1}" y="{:.1}">{quantity}</text>"#,
            lx + 8.0,
            lx + 20.0,
            ly + 4.0
        );
    }
    let names: Vec<&str> = hex.iter().map(|s| s.point.as_str()).collect();
    for (i, label) in distinguishing_labels(&names).iter().enumerate() {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="10">{}</text>"#,
            px(i as f64),
            TOP + plot_h + 17.0,
            escape(label)
        );
    }
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" font-size="10" fill="#555">bars: ±1 sd over seeds</text>"##,
        WIDTH - RIGHT + 12.0,
        TOP + 60.0
    );
    svg::close(&mut out);
    out
}

/// Base64 (RFC 4648, with padding), for pictures embedded in an SVG.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// One tile of a snapshot panel: its PNG and its caption.
pub type Tile = (Vec<u8>, String);

/// A snapshot panel: one row per point, one column per cycle; `tile(row, column)` gives a
/// tile's PNG, or `None` where the run did not reach that cycle.
pub fn snapshot_panel_svg(
    title: &str,
    subtitle: &str,
    row_labels: &[String],
    cycles: &[u64],
    tile: &dyn Fn(usize, usize) -> Option<Tile>,
) -> String {
    let size = 230.0;
    let gap = 10.0;
    let left = 150.0;
    let top = 78.0;
    let w = left + cycles.len() as f64 * (size + gap) + gap;
    let h = top + row_labels.len() as f64 * (size + 36.0) + 10.0;
    let mut out = String::new();
    svg::open(&mut out, w, h, 13);
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        w / 2.0,
        escape(title)
    );
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="42" text-anchor="middle" font-size="11" fill="#555">{}</text>"##,
        w / 2.0,
        escape(subtitle)
    );
    for (c, cycle) in cycles.iter().enumerate() {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">t/P = {cycle}</text>"#,
            left + c as f64 * (size + gap) + size / 2.0,
            top - 10.0
        );
    }
    for (r, label) in row_labels.iter().enumerate() {
        let y = top + r as f64 * (size + 36.0);
        let _ = writeln!(
            out,
            r#"<text x="10" y="{:.1}">{}</text>"#,
            y + size / 2.0,
            escape(label)
        );
        for c in 0..cycles.len() {
            let x = left + c as f64 * (size + gap);
            match tile(r, c) {
                Some((png, caption)) => {
                    let _ = writeln!(
                        out,
                        r#"<image x="{x:.1}" y="{y:.1}" width="{size}" height="{size}" href="data:image/png;base64,{}"/>"#,
                        base64(&png)
                    );
                    let _ = writeln!(
                        out,
                        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11">{}</text>"#,
                        x + size / 2.0,
                        y + size + 16.0,
                        escape(&caption)
                    );
                }
                None => {
                    let _ = writeln!(
                        out,
                        r##"<rect x="{x:.1}" y="{y:.1}" width="{size}" height="{size}" fill="#f4f4f4" stroke="#ccc"/><text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#777" font-size="11">not reached at this fidelity</text>"##,
                        x + size / 2.0,
                        y + size / 2.0
                    );
                }
            }
        }
    }
    let _ = writeln!(
        out,
        r##"<text x="10" y="{:.1}" font-size="11" fill="#555">green: hexagonal, red: square, black: disordered (q6 classification)</text>"##,
        h - 4.0
    );
    svg::close(&mut out);
    out
}

/// What a diagram of a refined sweep (`swirl sweep --refine`) draws beside its points: the
/// coarse grid's contour and the refined crossings.
pub struct Refined {
    pub spec: crate::study::refine::RefineSpec,
    pub lattice: crate::study::refine::Lattice,
    pub crossings: Vec<crate::study::refine::Crossing>,
}

/// A refined crossing in the plane of a diagram.
pub struct Mark {
    pub x: f64,
    pub y: f64,
    /// The crossing lies on a line along x (else along y); its error runs that way.
    pub along_x: bool,
    pub error: Option<f64>,
}

impl Refined {
    /// The refinement of a sweep's results.
    pub fn of(
        spec: &crate::study::refine::RefineSpec,
        lattice: &crate::study::refine::Lattice,
        rows: &[ResultRow],
    ) -> Refined {
        use crate::study::refine::{crossings, Sample};
        let samples: Vec<Sample> = rows
            .iter()
            .filter_map(|r| {
                let coords = lattice
                    .keys
                    .iter()
                    .map(|k| r.get(k))
                    .collect::<Option<Vec<f64>>>()?;
                Some(Sample {
                    coords,
                    seed: r.seed,
                    value: spec.value_of(r.f_hex, r.f_sq),
                })
            })
            .collect();
        Refined {
            crossings: crossings(spec, lattice, &samples),
            spec: spec.clone(),
            lattice: lattice.clone(),
        }
    }

    fn on_coarse_grid(&self, row: &ResultRow) -> bool {
        self.lattice
            .keys
            .iter()
            .zip(&self.lattice.coarse)
            .all(|(k, values)| row.get(k).is_some_and(|v| values.contains(&v)))
    }

    fn quantity_label(&self) -> &str {
        match self.spec.quantity.as_str() {
            "f_ordered" => "f_hex + f_sq",
            q => q,
        }
    }

    /// The crossings on the lines of the (x, y) plane, in its coordinates.
    pub fn marks(&self, x: &str, y: &str) -> Vec<Mark> {
        let axis_of = |key: &str| {
            let path = crate::config::symbol(key).map_or(key, |s| s.key);
            self.lattice
                .keys
                .iter()
                .position(|k| crate::config::symbol(k).map_or(k.as_str(), |s| s.key) == path)
        };
        let (Some(ix), Some(iy)) = (axis_of(x), axis_of(y)) else {
            return Vec::new();
        };
        self.crossings
            .iter()
            .filter(|c| c.axis == ix || c.axis == iy)
            .map(|c| {
                let mut at = c.lower.coords.clone();
                at[c.axis] = c.position;
                Mark {
                    x: at[ix],
                    y: at[iy],
                    along_x: c.axis == ix,
                    error: c.error,
                }
            })
            .collect()
    }
}

/// The figures of a curves, diagram or seeds sweep (snapshots need the point folders; the
/// CLI draws them).
pub fn figures(
    spec: &PlotSpec,
    rows: &[ResultRow],
    title: &str,
) -> Result<Vec<FigureFile>, String> {
    figures_refined(spec, rows, title, None)
}

/// [`figures`], with a refined sweep's crossings on its diagrams.
pub fn figures_refined(
    spec: &PlotSpec,
    rows: &[ResultRow],
    title: &str,
    refined: Option<&Refined>,
) -> Result<Vec<FigureFile>, String> {
    let need = |what: &Option<String>, name: &str| {
        what.clone()
            .ok_or_else(|| format!("[plot] of kind {:?} needs `{name}`", spec.kind))
    };
    let mut files = Vec::new();
    match spec.kind {
        PlotKind::Curves => {
            let x = need(&spec.x, "x")?;
            let series = need(&spec.series, "series")?;
            for q in &spec.quantities {
                files.push(FigureFile {
                    name: format!("{q}.svg"),
                    contents: curves_svg(rows, &x, &series, q, title).into_bytes(),
                });
            }
        }
        PlotKind::Diagram => {
            let x = need(&spec.x, "x")?;
            let y = need(&spec.y, "y")?;
            for q in &spec.quantities {
                files.push(FigureFile {
                    name: format!("{q}.svg"),
                    contents: diagram_svg(
                        rows,
                        &x,
                        &y,
                        q,
                        &format!("{title}: {q}"),
                        spec.ordered_contour,
                        refined,
                    )
                    .into_bytes(),
                });
            }
        }
        PlotKind::Seeds => {
            files.push(FigureFile {
                name: "seeds.svg".into(),
                contents: seeds_svg(rows, title).into_bytes(),
            });
            files.push(FigureFile {
                name: "seeds.md".into(),
                contents: seed_table(rows).into_bytes(),
            });
        }
        PlotKind::Snapshots => {}
    }
    Ok(files)
}

/// The legend entry `k` of a line figure: a short line in `colour`, then `label` (already
/// escaped), in the right margin.
fn line_legend(out: &mut String, k: usize, colour: &str, label: &str) {
    let ly = TOP + 12.0 + 18.0 * k as f64;
    let lx = WIDTH - RIGHT + 12.0;
    let _ = writeln!(
        out,
        r#"<line x1="{lx}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{label}</text>"#,
        lx + 20.0,
        lx + 26.0,
        ly + 4.0,
    );
}

/// One panel of a run's time series: each series (label, points (t/P, value)) as a line,
/// on a shared linear axis from 0.
pub fn timeseries_svg(
    series: &[(&str, Vec<(f64, f64)>)],
    y_label: &str,
    title: &str,
    subtitle: &str,
    window: Option<(f64, f64)>,
) -> String {
    let points = || series.iter().flat_map(|(_, p)| p.iter());
    let xs = Scale::of(points().map(|p| p.0));
    let top = points()
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let ys = Scale {
        lo: 0.0,
        hi: if top > 0.0 { top * 1.08 } else { 1.0 },
    };
    let mut out = String::new();
    let (plot_w, plot_h) = frame(&mut out, title, subtitle, Some(&xs), &ys, "t/P", y_label);
    let px = |v: f64| LEFT + xs.fraction(v) * plot_w;
    let py = |v: f64| TOP + (1.0 - ys.fraction(v)) * plot_h;
    if let Some((a, b)) = window {
        let (x0, x1) = (px(a.max(xs.lo)), px(b.min(xs.hi)));
        if x1 > x0 {
            let _ = writeln!(
                out,
                r##"<rect x="{x0:.1}" y="{TOP:.1}" width="{:.1}" height="{plot_h:.1}" fill="#999" fill-opacity="0.15"/>"##,
                x1 - x0
            );
        }
    }
    for (k, (label, pts)) in series.iter().enumerate() {
        let colour = svg::colour(k);
        let line: Vec<String> = pts
            .iter()
            .map(|(x, y)| format!("{:.1},{:.1}", px(*x), py(*y)))
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.2"/>"#,
            line.join(" ")
        );
        line_legend(&mut out, k, colour, &escape(label));
    }
    svg::close(&mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected);
        }
    }

    #[test]
    fn side_by_side_labels_drop_what_every_point_shares() {
        let names = [
            "A=9.5_P=55_capillary.friction_load=-total-_gamma_b=0.1_wet=true",
            "A=9.5_P=55_contact.hertz_scale=-effective-radius-_gamma_b=0.1_wet=true",
        ];
        assert_eq!(
            distinguishing_labels(&names),
            [
                "capillary.friction_load=total",
                "contact.hertz_scale=effective-radius"
            ]
        );
        assert_eq!(
            distinguishing_labels(&["A=6_P=80_gamma_b=0.1", "A=7_P=120_gamma_b=0.1"]),
            ["A=6 P=80", "A=7 P=120"]
        );
        assert_eq!(distinguishing_labels(&["P=80"]), ["P=80"]);
    }

    #[test]
    fn the_ordered_contour_of_a_linear_field_is_the_straight_line_where_it_crosses() {
        // f_hex + f_sq = (P + A)/8 on a 3 × 3 grid: every segment of the level line lies on
        // P + A = 8 × level (linear interpolation is exact for a linear field).
        let row = |p: f64, a: f64| ResultRow {
            index: 0,
            point: format!("P={p}_A={a}"),
            period: p,
            amplitude: a,
            gamma_b: 0.1,
            disks: 250,
            filling_fraction: 0.4165,
            wet: false,
            seed: 1,
            fidelity: "quick".into(),
            cycles: 10,
            averaged_cycles: 5,
            f_hex: (p + a) / 16.0,
            f_hex_se: None,
            f_sq: (p + a) / 16.0,
            f_sq_se: None,
            steps: 1,
            wall_seconds: 0.0,
            checksum: String::new(),
        };
        let mut rows = Vec::new();
        for p in [0.0, 1.0, 2.0] {
            for a in [0.0, 1.0, 2.0] {
                rows.push(row(p, a));
            }
        }
        for level in [0.1, 0.3, 0.45] {
            let segments = contour_segments(&rows, "P", "A", level);
            assert!(!segments.is_empty(), "level {level}");
            for (s, e) in &segments {
                for (p, a) in [s, e] {
                    assert!(((p + a) / 8.0 - level).abs() < 1e-12, "{p}, {a} at {level}");
                }
            }
        }
        // Outside the field's range: no line.
        assert!(contour_segments(&rows, "P", "A", 0.9).is_empty());
        // A missing corner removes its squares only.
        let partial: Vec<ResultRow> = rows
            .into_iter()
            .filter(|r| !(r.period == 2.0 && r.amplitude == 2.0))
            .collect();
        assert_eq!(contour_segments(&partial, "P", "A", 0.1).len(), 1);
    }

    #[test]
    fn a_cell_with_several_seeds_has_the_standard_error_of_their_mean() {
        let row = |seed: u64, f_hex: f64| ResultRow {
            index: 0,
            point: format!("P=80_seed={seed}"),
            period: 80.0,
            amplitude: 6.0,
            gamma_b: 0.1,
            disks: 250,
            filling_fraction: 0.4165,
            wet: false,
            seed,
            fidelity: "quick".into(),
            cycles: 10,
            averaged_cycles: 5,
            f_hex,
            f_hex_se: Some(0.5),
            f_sq: 0.0,
            f_sq_se: None,
            steps: 1,
            wall_seconds: 0.0,
            checksum: String::new(),
        };
        let rows = [row(1, 0.2), row(2, 0.4), row(3, 0.6)];
        let refs: Vec<&ResultRow> = rows.iter().collect();
        let (mean, err) = cell(&refs, "f_hex");
        assert!((mean - 0.4).abs() < 1e-12);
        // sd = 0.2 over three seeds: s.e. = 0.2 / sqrt(3).
        assert!((err.unwrap() - 0.2 / 3f64.sqrt()).abs() < 1e-12);
        // One seed: the run's own block error.
        assert_eq!(cell(&refs[..1], "f_hex").1, Some(0.5));
        let stats = seed_stats(&rows, "f_hex");
        assert_eq!(stats.len(), 1);
        assert_eq!(stats[0].point, "P=80");
        assert!((stats[0].sd - 0.2).abs() < 1e-12);
    }

    #[test]
    fn colours_run_from_yellow_at_zero_to_purple_at_one() {
        assert_eq!(colour_of(0.0), "#fde725");
        assert_eq!(colour_of(1.0), "#440154");
        assert_eq!(colour_of(f64::NAN), "#fde725");
    }
}
