//! Curves: a quantity against x, one line per value of a series, with error bars.

use super::*;

/// One curve point: the mean, and its error bar (half-width).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    pub x: f64,
    pub y: f64,
    pub error: Option<f64>,
}

/// The curves of a figure: for each value of `series` (in ascending order) its points of
/// `quantity` against `x`, each a cell's mean with its error bar; and the figure's scales.
fn curve_lines(
    rows: &[ResultRow],
    x: &str,
    series: &str,
    quantity: &str,
) -> (Vec<(f64, Vec<CurvePoint>)>, Scale, Scale) {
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
    (curves, xs, ys)
}

/// Lines of `quantity` against `x`, one per value of `series`, with error bars.
pub fn curves_svg(
    rows: &[ResultRow],
    x: &str,
    series: &str,
    quantity: &str,
    title: &str,
) -> String {
    let (curves, xs, ys) = curve_lines(rows, x, series, quantity);
    let mut out = String::new();
    let (plot_w, plot_h) = frame(
        &mut out,
        HEIGHT,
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

/// [`curves_svg`] as a PNG: the same curves, error bars, scales and legend.
pub fn curves_png(
    rows: &[ResultRow],
    x: &str,
    series: &str,
    quantity: &str,
    title: &str,
) -> Result<Vec<u8>, String> {
    let (curves, xs, ys) = curve_lines(rows, x, series, quantity);
    let lines: Vec<ChartSeries> = curves
        .iter()
        .enumerate()
        .map(|(k, (s, points))| ChartSeries {
            label: format!("{} = {}", key_label(series), tick_label(*s)),
            colour: chart::rgb(svg::colour(k)),
            points: points.iter().map(|p| (p.x, p.y)).collect(),
            errors: points
                .iter()
                .any(|p| p.error.is_some())
                .then(|| points.iter().map(|p| p.error.unwrap_or(0.0)).collect()),
            line: true,
            marker: Marker::Filled,
        })
        .collect();
    let picture = ChartPicture {
        title,
        subtitle: &fidelity_line(rows),
        x: chart_axis(key_label(x), &xs),
        y: chart_axis(key_label(quantity), &ys),
        series: &lines,
        window: None,
        note: "error bars: 1 s.e.",
    };
    chart_png(&picture)
}
