//! Plots for the validation report, SVG and PNG from one [`Figure`]: references as lines,
//! engine measurements as markers, linear or logarithmic axes, a legend.

use super::Figure;
use crate::io::chart::{self, chart_png, ChartAxis, ChartPicture, ChartSeries, Marker};
use crate::io::svg::{self, escape};
use std::fmt::Write;

const WIDTH: f64 = 760.0;
const HEIGHT: f64 = 480.0;
const LEFT: f64 = 90.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;

struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Axis {
    fn new(values: impl Iterator<Item = f64>, log: bool) -> Axis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
            let v = if log { v.log10() } else { v };
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        if hi - lo < 1e-12 * lo.abs().max(1e-300) {
            let pad = if log { 0.5 } else { 0.05 * lo.abs().max(1e-9) };
            (lo, hi) = (lo - pad, hi + pad);
        }
        let pad = 0.05 * (hi - lo);
        if log {
            Axis {
                lo: (lo - pad).floor().min(lo - pad),
                hi: (hi + pad).ceil().max(hi + pad),
                log,
            }
        } else {
            Axis {
                lo: lo - pad,
                hi: hi + pad,
                log,
            }
        }
    }

    fn fraction(&self, v: f64) -> f64 {
        let v = if self.log { v.log10() } else { v };
        (v - self.lo) / (self.hi - self.lo)
    }

    /// Tick positions (in data units) and labels.
    fn ticks(&self) -> Vec<(f64, String)> {
        if self.log {
            let (a, b) = (self.lo.ceil() as i32, self.hi.floor() as i32);
            let step = ((b - a) / 8).max(1);
            (a..=b)
                .step_by(step as usize)
                .map(|k| (10f64.powi(k), format!("1e{k}")))
                .collect()
        } else {
            let span = self.hi - self.lo;
            let raw = span / 6.0;
            let step = svg::nice_step(raw, &[1.0, 2.0, 5.0, 10.0]);
            let mut t = (self.lo / step).ceil() * step;
            let mut out = Vec::new();
            while t <= self.hi + 1e-9 * step {
                // A tick at zero reached from below reads 0, not -0.
                let t0 = if t.abs() < 1e-9 * step { 0.0 } else { t };
                let label = if step >= 1.0 && t0.abs() < 1e6 {
                    format!("{t0:.0}")
                } else if (1e-9..1e4).contains(&step) && t0.abs() < 1e4 {
                    let digits = (-step.log10().floor()).max(0.0) as usize;
                    format!("{t0:.digits$}")
                } else {
                    format!("{t0:.2e}")
                };
                out.push((t0, label));
                t += step;
            }
            out
        }
    }
}

/// The figure's two axes, over every point of every series.
fn axes(figure: &Figure) -> (Axis, Axis) {
    let xs = figure
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = figure
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1));
    (Axis::new(xs, figure.log_x), Axis::new(ys, figure.log_y))
}

/// The figure as a PNG: the same axes, ticks, lines, markers and legend as [`svg`].
pub fn png(figure: &Figure) -> Result<Vec<u8>, String> {
    let (x_axis, y_axis) = axes(figure);
    // A value a logarithmic axis cannot show maps to NaN and is left out, as in the SVG.
    let on = |axis: &Axis, v: f64| {
        if axis.log && v <= 0.0 {
            f64::NAN
        } else {
            axis.fraction(v)
        }
    };
    let series: Vec<ChartSeries> = figure
        .series
        .iter()
        .enumerate()
        .map(|(k, s)| ChartSeries {
            label: s.label.clone(),
            colour: chart::rgb(svg::colour(k)),
            points: s.points.clone(),
            errors: None,
            line: s.line,
            marker: if s.line { Marker::None } else { Marker::Open },
        })
        .collect();
    let picture = ChartPicture {
        title: &figure.title,
        subtitle: "",
        x: ChartAxis {
            label: &figure.x_label,
            fraction: Box::new(|v| on(&x_axis, v)),
            ticks: x_axis.ticks(),
        },
        y: ChartAxis {
            label: &figure.y_label,
            fraction: Box::new(|v| on(&y_axis, v)),
            ticks: y_axis.ticks(),
        },
        series: &series,
        window: None,
        note: "",
    };
    chart_png(&picture)
}

/// The figure as an SVG document.
pub fn svg(figure: &Figure) -> String {
    let (x_axis, y_axis) = axes(figure);
    let plot_w = WIDTH - LEFT - RIGHT;
    let plot_h = HEIGHT - TOP - BOTTOM;
    let px = |x: f64| LEFT + x_axis.fraction(x) * plot_w;
    let py = |y: f64| TOP + (1.0 - y_axis.fraction(y)) * plot_h;
    let mut out = String::new();
    svg::open(&mut out, WIDTH, HEIGHT, 12);
    let _ = writeln!(
        out,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
        WIDTH / 2.0,
        escape(&figure.title)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{LEFT}" y="{TOP}" width="{plot_w}" height="{plot_h}" fill="none" stroke="#333"/>"##
    );
    for (t, label) in x_axis.ticks() {
        let x = px(t);
        let _ = writeln!(
            out,
            r##"<line x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            TOP + plot_h,
            TOP + plot_h + 16.0,
            escape(&label)
        );
    }
    for (t, label) in y_axis.ticks() {
        let y = py(t);
        let _ = writeln!(
            out,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            LEFT + plot_w,
            LEFT - 6.0,
            y + 4.0,
            escape(&label)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        LEFT + plot_w / 2.0,
        HEIGHT - 18.0,
        escape(&figure.x_label)
    );
    let _ = writeln!(
        out,
        r#"<text x="18" y="{:.1}" text-anchor="middle" transform="rotate(-90 18 {:.1})">{}</text>"#,
        TOP + plot_h / 2.0,
        TOP + plot_h / 2.0,
        escape(&figure.y_label)
    );
    let visible = |p: &(f64, f64)| {
        p.0.is_finite()
            && p.1.is_finite()
            && (!figure.log_x || p.0 > 0.0)
            && (!figure.log_y || p.1 > 0.0)
    };
    for (k, series) in figure.series.iter().enumerate() {
        let colour = svg::colour(k);
        if series.line {
            let points: Vec<String> = series
                .points
                .iter()
                .filter(|p| visible(p))
                .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
                .collect();
            let _ = writeln!(
                out,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
                points.join(" ")
            );
        } else {
            for &(x, y) in series.points.iter().filter(|p| visible(p)) {
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
                    px(x),
                    py(y)
                );
            }
        }
    }
    let legend_w = 26.0
        + 6.5
            * figure
                .series
                .iter()
                .map(|s| s.label.chars().count())
                .max()
                .unwrap_or(0) as f64;
    let _ = writeln!(
        out,
        r##"<rect x="{:.1}" y="{:.1}" width="{legend_w:.1}" height="{:.1}" fill="white" fill-opacity="0.85" stroke="#bbb"/>"##,
        LEFT + 4.0,
        TOP + 4.0,
        16.0 * figure.series.len() as f64 + 4.0
    );
    for (k, series) in figure.series.iter().enumerate() {
        let colour = svg::colour(k);
        let ly = TOP + 14.0 + 16.0 * k as f64;
        let lx = LEFT + 10.0;
        if series.line {
            let _ = writeln!(
                out,
                r#"<line x1="{lx}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="1.5"/>"#,
                lx + 20.0
            );
        } else {
            let _ = writeln!(
                out,
                r#"<circle cx="{:.1}" cy="{ly:.1}" r="3.5" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
                lx + 10.0
            );
        }
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" fill="#222">{}</text>"##,
            lx + 26.0,
            ly + 4.0,
            escape(&series.label)
        );
    }
    svg::close(&mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tick_at_zero_reached_from_below_reads_zero() {
        // Padding puts the axis start just below 0, so the first tick is ceil(-small) = -0.
        let axis = Axis::new([0.0, 20.0].into_iter(), false);
        assert!(axis.lo < 0.0);
        let ticks = axis.ticks();
        assert_eq!(ticks[0].1, "0");
        assert!(ticks[0].0.is_sign_positive());
    }
}
