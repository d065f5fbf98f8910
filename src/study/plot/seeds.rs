//! The seed scatter of each state point: every seed, the mean and the seed-to-seed spread.

use super::*;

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

/// One quantity of the seed scatter: its statistics per state point, its colour, and how far
/// its marks sit from the centre of each state point's slot.
struct Scattered {
    quantity: &'static str,
    stats: Vec<SeedStats>,
    colour: &'static str,
    shift: f64,
}

/// The seed scatter of f_hex (left in each slot) and f_sq (right), the names of the state
/// points, and the scales of the figure: one slot per state point, fractions from 0 to 1.
fn seed_scatter(rows: &[ResultRow]) -> ([Scattered; 2], Vec<String>, Scale, Scale) {
    let scattered = |quantity, colour, shift| Scattered {
        quantity,
        stats: seed_stats(rows, quantity),
        colour,
        shift,
    };
    let both = [
        scattered("f_hex", svg::PALETTE[2], -0.12),
        scattered("f_sq", svg::PALETTE[1], 0.12),
    ];
    let names: Vec<&str> = both[0].stats.iter().map(|s| s.point.as_str()).collect();
    let labels = distinguishing_labels(&names);
    let xs = Scale {
        lo: -0.5,
        hi: labels.len().max(1) as f64 - 0.5,
    };
    (both, labels, xs, Scale { lo: 0.0, hi: 1.0 })
}

/// Each seed as a dot, the mean with ± one seed-to-seed sd, per state point.
pub fn seeds_svg(rows: &[ResultRow], title: &str) -> String {
    let (both, labels, xs, ys) = seed_scatter(rows);
    let mut out = String::new();
    let (plot_w, plot_h) = frame(
        &mut out,
        HEIGHT,
        title,
        &fidelity_line(rows),
        None,
        &ys,
        "state point",
        "fraction",
    );
    let px = |v: f64| LEFT + xs.fraction(v) * plot_w;
    let py = |v: f64| TOP + (1.0 - ys.fraction(v)) * plot_h;
    for (k, scattered) in both.iter().enumerate() {
        let Scattered {
            quantity,
            stats,
            colour,
            shift,
        } = scattered;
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
    for (i, label) in labels.iter().enumerate() {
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

/// [`seeds_svg`] as a PNG: each seed a ring, the mean a disk with ± one seed sd, per state
/// point, on the same axes.
pub fn seeds_png(rows: &[ResultRow], title: &str) -> Result<Vec<u8>, String> {
    let (both, labels, xs, ys) = seed_scatter(rows);
    // The seeds sit 8 pixels left of their mean, as in the SVG (a plot 530 pixels wide).
    let beside = 8.0 / 530.0 * (xs.hi - xs.lo);
    let mut series = Vec::new();
    for Scattered {
        quantity,
        stats,
        colour,
        shift,
    } in &both
    {
        let colour = chart::rgb(colour);
        series.push(ChartSeries {
            label: quantity.to_string(),
            colour,
            points: stats
                .iter()
                .enumerate()
                .map(|(i, s)| (i as f64 + shift, s.mean))
                .collect(),
            errors: Some(stats.iter().map(|s| s.sd).collect()),
            line: false,
            marker: Marker::Filled,
        });
        series.push(ChartSeries {
            label: format!("{quantity}, each seed"),
            colour,
            points: stats
                .iter()
                .enumerate()
                .flat_map(|(i, s)| {
                    rows.iter()
                        .filter(move |r| state_point(r) == s.point)
                        .map(move |r| (i as f64 + shift - beside, r.get(quantity).unwrap_or(0.0)))
                })
                .collect(),
            errors: None,
            line: false,
            marker: Marker::Open,
        });
    }
    // The state points are named under their slots, as in the SVG.
    let mut x = chart_axis("state point", &xs);
    x.ticks = labels
        .into_iter()
        .enumerate()
        .map(|(i, label)| (i as f64, label))
        .collect();
    let picture = ChartPicture {
        title,
        subtitle: &fidelity_line(rows),
        x,
        y: chart_axis("fraction", &ys),
        series: &series,
        window: None,
        note: "bars: ±1 sd over seeds",
    };
    chart_png(&picture)
}
