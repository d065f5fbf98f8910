//! Line and marker charts as PNG: the picture twin of the SVG line figures (a sweep's curves
//! and seed scatter, a run's time series, the validation figures). A figure's module works
//! out its axes once (their mapping to the plot and their ticks) and its series, and draws
//! both files from that description, so the PNG shows the same points, bars and ticks as
//! the SVG. Text is the 8×8 bitmap font of [`crate::io::picture`].

use crate::io::picture::{draw_text, fill_circle, spelled};
use tiny_skia::{Color, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// How a series marks its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    None,
    /// A ring (the validation figures' engine measurements, the seed scatter's seeds).
    Open,
    /// A filled disk (a curve's means).
    Filled,
}

/// One series of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartSeries {
    pub label: String,
    pub colour: (u8, u8, u8),
    /// Points in data units.
    pub points: Vec<(f64, f64)>,
    /// The half-width of each point's vertical error bar, when the series has bars.
    pub errors: Option<Vec<f64>>,
    pub line: bool,
    pub marker: Marker,
}

/// One axis: its label, where a data value falls on it (0 at the start, 1 at the end; not
/// finite for a value the axis cannot show, such as zero on a logarithmic axis), and its
/// ticks with their labels.
pub struct ChartAxis<'a> {
    pub label: &'a str,
    pub fraction: Box<dyn Fn(f64) -> f64 + 'a>,
    pub ticks: Vec<(f64, String)>,
}

/// A chart: a title, a subtitle, two axes, the series, an optional shaded range of x (a
/// run's averaging window) and a note under the legend (what the error bars are).
pub struct ChartPicture<'a> {
    pub title: &'a str,
    pub subtitle: &'a str,
    pub x: ChartAxis<'a>,
    pub y: ChartAxis<'a>,
    pub series: &'a [ChartSeries],
    pub window: Option<(f64, f64)>,
    pub note: &'a str,
}

/// The PNG bytes of a chart: a 610-pixel-wide plot area plus a legend column wide enough
/// for the longest label, 500 pixels high.
pub fn chart_png(c: &ChartPicture) -> Result<Vec<u8>, String> {
    let longest = c
        .series
        .iter()
        .map(|s| spelled(&s.label).chars().count())
        .chain([spelled(c.note).chars().count()])
        .max()
        .unwrap_or(0);
    let right = (40.0 + 8.0 * longest as f32).clamp(150.0, 640.0);
    let (left, top, bottom) = (80.0f32, 62.0f32, 56.0f32);
    let (pw, ph) = (530.0f32, 500.0 - top - bottom);
    let (w, h) = ((left + pw + right) as u32, 500u32);
    let mut pixmap = Pixmap::new(w, h).ok_or("cannot allocate the chart")?;
    pixmap.fill(Color::WHITE);
    let px = |x: f64| left + (c.x.fraction)(x) as f32 * pw;
    let py = |y: f64| top + (1.0 - (c.y.fraction)(y) as f32) * ph;
    let shown = |&(x, y): &(f64, f64)| {
        let (fx, fy) = ((c.x.fraction)(x), (c.y.fraction)(y));
        fx.is_finite() && fy.is_finite() && (-0.01..=1.01).contains(&fx)
    };
    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    let stroke = |width: f32| Stroke {
        width,
        ..Stroke::default()
    };
    let segment = |pixmap: &mut Pixmap, paint: &Paint, width: f32, a: (f32, f32), b: (f32, f32)| {
        let mut pb = PathBuilder::new();
        pb.move_to(a.0, a.1);
        pb.line_to(b.0, b.1);
        if let Some(path) = pb.finish() {
            pixmap.stroke_path(&path, paint, &stroke(width), Transform::identity(), None);
        }
    };
    if let Some((a, b)) = c.window {
        let (x0, x1) = (px(a).clamp(left, left + pw), px(b).clamp(left, left + pw));
        if let Some(rect) = Rect::from_ltrb(x0, top, x1, top + ph) {
            paint.set_color_rgba8(153, 153, 153, 40);
            pixmap.fill_rect(rect, &paint, Transform::identity(), None);
        }
    }
    // Grid lines at the ticks, their labels, and the frame.
    paint.set_color_rgba8(228, 228, 228, 255);
    for (t, _) in &c.x.ticks {
        segment(&mut pixmap, &paint, 1.0, (px(*t), top), (px(*t), top + ph));
    }
    for (t, _) in &c.y.ticks {
        segment(
            &mut pixmap,
            &paint,
            1.0,
            (left, py(*t)),
            (left + pw, py(*t)),
        );
    }
    // Labels too wide for the space between their ticks (a seed scatter's state points)
    // alternate between two rows.
    let width = |label: &str| 8.0 * spelled(label).chars().count() as f32;
    let crowded = c.x.ticks.windows(2).any(|pair| {
        let gap = (px(pair[1].0) - px(pair[0].0)).abs();
        (width(&pair[0].1) + width(&pair[1].1)) / 2.0 + 8.0 > gap
    });
    for (k, (t, label)) in c.x.ticks.iter().enumerate() {
        let row = if crowded && k % 2 == 1 { 12.0 } else { 0.0 };
        let x = px(*t) - width(label) / 2.0;
        draw_text(&mut pixmap, x, top + ph + 6.0 + row, label, 1, (60, 60, 60));
    }
    for (t, label) in &c.y.ticks {
        let x = left - 6.0 - 8.0 * label.chars().count() as f32;
        draw_text(&mut pixmap, x, py(*t) - 4.0, label, 1, (60, 60, 60));
    }
    paint.set_color_rgba8(51, 51, 51, 255);
    if let Some(rect) = Rect::from_xywh(left, top, pw, ph) {
        let path = PathBuilder::from_rect(rect);
        pixmap.stroke_path(&path, &paint, &stroke(1.0), Transform::identity(), None);
    }
    // The series: lines, error bars, markers.
    for s in c.series {
        paint.set_color_rgba8(s.colour.0, s.colour.1, s.colour.2, 255);
        if s.line {
            let mut pb = PathBuilder::new();
            for (i, p) in s.points.iter().filter(|p| shown(p)).enumerate() {
                if i == 0 {
                    pb.move_to(px(p.0), py(p.1));
                } else {
                    pb.line_to(px(p.0), py(p.1));
                }
            }
            if let Some(path) = pb.finish() {
                pixmap.stroke_path(&path, &paint, &stroke(1.5), Transform::identity(), None);
            }
        }
        for (i, p) in s.points.iter().enumerate().filter(|(_, p)| shown(p)) {
            let (x, y) = (px(p.0), py(p.1));
            if let Some(e) = s.errors.as_ref().and_then(|e| e.get(i)).copied() {
                let (lo, hi) = (py(p.1 - e), py(p.1 + e));
                if lo.is_finite() && hi.is_finite() {
                    segment(&mut pixmap, &paint, 1.0, (x, lo), (x, hi));
                    segment(&mut pixmap, &paint, 1.0, (x - 3.0, lo), (x + 3.0, lo));
                    segment(&mut pixmap, &paint, 1.0, (x - 3.0, hi), (x + 3.0, hi));
                }
            }
            match s.marker {
                Marker::None => {}
                Marker::Filled => fill_circle(&mut pixmap, &paint, x, y, 3.5),
                Marker::Open => {
                    if let Some(path) = PathBuilder::from_circle(x, y, 3.5) {
                        pixmap.stroke_path(
                            &path,
                            &paint,
                            &stroke(1.5),
                            Transform::identity(),
                            None,
                        );
                    }
                }
            }
        }
    }
    // The legend, in the right margin.
    let lx = left + pw + 12.0;
    for (k, s) in c.series.iter().enumerate() {
        let ly = top + 8.0 + 18.0 * k as f32;
        paint.set_color_rgba8(s.colour.0, s.colour.1, s.colour.2, 255);
        if s.line || s.marker == Marker::None {
            segment(
                &mut pixmap,
                &paint,
                2.0,
                (lx, ly + 4.0),
                (lx + 18.0, ly + 4.0),
            );
        }
        match s.marker {
            Marker::None => {}
            Marker::Filled => fill_circle(&mut pixmap, &paint, lx + 9.0, ly + 4.0, 3.5),
            Marker::Open => {
                if let Some(path) = PathBuilder::from_circle(lx + 9.0, ly + 4.0, 3.5) {
                    pixmap.stroke_path(&path, &paint, &stroke(1.5), Transform::identity(), None);
                }
            }
        }
        draw_text(&mut pixmap, lx + 26.0, ly, &s.label, 1, (0, 0, 0));
    }
    let note_y = top + 8.0 + 18.0 * c.series.len() as f32 + 8.0;
    draw_text(&mut pixmap, lx, note_y, c.note, 1, (85, 85, 85));
    draw_text(&mut pixmap, 8.0, 6.0, c.title, 1, (0, 0, 0));
    draw_text(&mut pixmap, 8.0, 20.0, c.subtitle, 1, (85, 85, 85));
    let xl = left + pw / 2.0 - 4.0 * c.x.label.chars().count() as f32;
    draw_text(&mut pixmap, xl, h as f32 - 22.0, c.x.label, 1, (0, 0, 0));
    draw_text(&mut pixmap, 8.0, 40.0, c.y.label, 1, (0, 0, 0));
    pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode PNG: {e}"))
}

/// An RGB triple from a `#rrggbb` colour of the SVG palette.
pub fn rgb(hex: &str) -> (u8, u8, u8) {
    let hex = hex.trim_start_matches('#');
    let byte = |i: usize| u8::from_str_radix(hex.get(i..i + 2).unwrap_or("00"), 16).unwrap_or(0);
    (byte(0), byte(2), byte(4))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(png: &[u8]) -> Pixmap {
        Pixmap::decode_png(png).expect("a PNG")
    }

    #[test]
    fn points_land_where_the_axes_put_them_and_hidden_ones_are_skipped() {
        let linear = |v: f64| v / 10.0;
        let log = |v: f64| if v > 0.0 { v.log10() / 2.0 } else { f64::NAN };
        let series = [ChartSeries {
            label: "engine".into(),
            colour: (200, 0, 0),
            // The second point is at y = 0 on a log axis: not drawn, and no panic.
            points: vec![(5.0, 10.0), (8.0, 0.0)],
            errors: None,
            line: false,
            marker: Marker::Filled,
        }];
        let c = ChartPicture {
            title: "t",
            subtitle: "s",
            x: ChartAxis {
                label: "x",
                fraction: Box::new(linear),
                ticks: vec![(0.0, "0".into()), (10.0, "10".into())],
            },
            y: ChartAxis {
                label: "y",
                fraction: Box::new(log),
                ticks: vec![(1.0, "1e0".into()), (100.0, "1e2".into())],
            },
            series: &series,
            window: None,
            note: "",
        };
        let p = decode(&chart_png(&c).unwrap());
        // x = 5 is half of 530 px after the 80 px margin; y = 10 is half of the 382 px plot.
        let (x, y) = (80 + 265, 62 + 191);
        let at = p.pixel(x, y).unwrap();
        assert_eq!((at.red(), at.green(), at.blue()), (200, 0, 0));
        // Where the hidden point would be (x = 8, y at the bottom edge) nothing red is drawn.
        let hidden = p.pixel(80 + 424, 62 + 380).unwrap();
        assert_ne!((hidden.red(), hidden.green()), (200, 0));
    }

    #[test]
    fn the_palette_colour_is_read_from_its_hex_form() {
        assert_eq!(rgb("#1f77b4"), (0x1f, 0x77, 0xb4));
        assert_eq!(rgb("bad"), (0xba, 0, 0));
    }
}
