//! A run's time series: one panel, each series a line against t/P.

use super::*;

/// One panel of a run's time series: each series (label, points (t/P, value)) as a line,
/// on a shared linear axis from 0.
pub fn timeseries_svg(
    series: &[(&str, Vec<(f64, f64)>)],
    y_label: &str,
    title: &str,
    subtitle: &str,
    window: Option<(f64, f64)>,
) -> String {
    let (xs, ys) = timeseries_scales(series);
    let mut out = String::new();
    let (plot_w, plot_h) = frame(
        &mut out,
        HEIGHT,
        title,
        subtitle,
        Some(&xs),
        &ys,
        "t/P",
        y_label,
    );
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

/// The axes of a time-series panel: x over the samples, y from 0 to 8 % above the largest
/// value.
fn timeseries_scales(series: &[(&str, Vec<(f64, f64)>)]) -> (Scale, Scale) {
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
    (xs, ys)
}

/// [`timeseries_svg`] as a PNG: the same scales, ticks, lines and shaded window.
pub fn timeseries_png(
    series: &[(&str, Vec<(f64, f64)>)],
    y_label: &str,
    title: &str,
    subtitle: &str,
    window: Option<(f64, f64)>,
) -> Result<Vec<u8>, String> {
    let (xs, ys) = timeseries_scales(series);
    let lines: Vec<ChartSeries> = series
        .iter()
        .enumerate()
        .map(|(k, (label, points))| ChartSeries {
            label: label.to_string(),
            colour: chart::rgb(svg::colour(k)),
            points: points.clone(),
            errors: None,
            line: true,
            marker: Marker::None,
        })
        .collect();
    let picture = ChartPicture {
        title,
        subtitle,
        x: chart_axis("t/P", &xs),
        y: chart_axis(y_label, &ys),
        series: &lines,
        window,
        note: "",
    };
    chart_png(&picture)
}
