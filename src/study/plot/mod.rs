//! The figures of a sweep, drawn from its results: curves with error bars, (P, A) diagrams
//! as coloured points like the paper's, seed scatter, and snapshot panels. Every figure
//! names the fidelity and protocol it was made with. The frame, scales and dispatch are here;
//! each kind of figure has its file.

use crate::analysis::statistics;
use crate::io::chart::{self, chart_png, ChartAxis, ChartPicture, ChartSeries, Marker};
use crate::io::svg::{self, escape};
use crate::study::{PlotKind, PlotSpec, ResultRow};
use std::collections::BTreeMap;
use std::fmt::Write as _;

mod curves;
mod diagram;
mod seeds;
mod snapshots;
mod timeseries;

pub use curves::*;
pub use diagram::*;
pub use seeds::*;
pub use snapshots::*;
pub use timeseries::*;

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

/// A scale as the PNG twin of a figure draws it: the same mapping, and the ticks with the
/// labels the SVG gives them.
fn chart_axis<'a>(label: &'a str, scale: &'a Scale) -> ChartAxis<'a> {
    ChartAxis {
        label,
        fraction: Box::new(move |v| scale.fraction(v)),
        ticks: scale
            .ticks()
            .into_iter()
            .map(|t| (t, tick_label(t)))
            .collect(),
    }
}

fn tick_label(t: f64) -> String {
    let s = format!("{t:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_owned()
}

/// The frame of a plot: title, subtitle, axes with ticks and labels, in a document `height`
/// pixels tall (`HEIGHT`, or more where a caption goes under the plot). Returns the plot
/// area's width and height.
#[allow(clippy::too_many_arguments)]
fn frame(
    out: &mut String,
    height: f64,
    title: &str,
    subtitle: &str,
    x: Option<&Scale>,
    y: &Scale,
    xl: &str,
    yl: &str,
) -> (f64, f64) {
    let plot_w = WIDTH - LEFT - RIGHT;
    let plot_h = HEIGHT - TOP - BOTTOM;
    svg::open(out, WIDTH, height, 12);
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

/// Mean of the rows of one (series, x) cell, with its error bar: with several seeds the
/// standard error of the seed mean, `sd/sqrt(n)`; with one, the run's block standard error.
pub fn cell(rows: &[&ResultRow], quantity: &str) -> (f64, Option<f64>) {
    let values: Vec<f64> = rows.iter().filter_map(|r| r.get(quantity)).collect();
    let mean = statistics::mean(&values);
    let error = statistics::standard_error(&values)
        .or_else(|| rows.first().and_then(|r| r.standard_error(quantity)));
    (mean, error)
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

/// The figures of a curves, diagram or seeds sweep (snapshots need the point folders; the
/// CLI draws them).
pub fn figures(
    spec: &PlotSpec,
    rows: &[ResultRow],
    title: &str,
) -> Result<Vec<FigureFile>, String> {
    figures_refined(spec, rows, title, "", None)
}

/// [`figures`], with the paper's words on the figure under each diagram (`paper`, the sweep
/// file's own quotation; empty for none) and a refined sweep's crossings on its diagrams.
pub fn figures_refined(
    spec: &PlotSpec,
    rows: &[ResultRow],
    title: &str,
    paper: &str,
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
                files.push(FigureFile {
                    name: format!("{q}.png"),
                    contents: curves_png(rows, &x, &series, q, title)?,
                });
            }
        }
        PlotKind::Diagram => {
            let x = need(&spec.x, "x")?;
            let y = need(&spec.y, "y")?;
            for q in &spec.quantities {
                let diagram = Diagram {
                    rows,
                    x: &x,
                    y: &y,
                    quantity: q,
                    title: format!("{title}: {q}"),
                    contour: spec.ordered_contour,
                    paper,
                    refined,
                };
                files.push(FigureFile {
                    name: format!("{q}.svg"),
                    contents: diagram_svg(&diagram).into_bytes(),
                });
                files.push(FigureFile {
                    name: format!("{q}.png"),
                    contents: diagram_png(&diagram)?,
                });
            }
        }
        PlotKind::Seeds => {
            files.push(FigureFile {
                name: "seeds.svg".into(),
                contents: seeds_svg(rows, title).into_bytes(),
            });
            files.push(FigureFile {
                name: "seeds.png".into(),
                contents: seeds_png(rows, title)?,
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

    /// A quick dry run at (P, A) with f_hex = f_sq = (P + A)/16.
    fn field_row(p: f64, a: f64) -> ResultRow {
        ResultRow {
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
        }
    }

    #[test]
    fn the_ordered_contour_of_a_linear_field_is_the_straight_line_where_it_crosses() {
        // f_hex + f_sq = (P + A)/8 on a 3 × 3 grid: every segment of the level line lies on
        // P + A = 8 × level (linear interpolation is exact for a linear field).
        let row = field_row;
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
        // Outside the field's range: no line, and the legend says why instead of naming a
        // dashed line that is not drawn. The field's largest value is (2 + 2)/8 = 0.5.
        assert!(contour_segments(&rows, "P", "A", 0.9).is_empty());
        let legend = |level: f64| {
            let d = Diagram {
                rows: &rows,
                x: "P",
                y: "A",
                quantity: "f_hex",
                title: "linear field".into(),
                contour: Some(level),
                paper: "",
                refined: None,
            };
            diagram_svg(&d)
        };
        let above = legend(0.9);
        assert!(
            above.contains("no place reaches f_hex + f_sq = 0.9 (the largest is 0.50): no line"),
            "{above}"
        );
        assert!(!above.contains("dashed:"));
        assert!(legend(0.0)
            .contains("every place is at or above f_hex + f_sq = 0 (the smallest is 0.00)"));
        assert!(legend(0.3).contains("dashed: f_hex + f_sq = 0.3"));
        // The diagram as SVG and as PNG from the same cells: each point's disk in the PNG has
        // the colour its value has in the SVG.
        let spec = PlotSpec {
            kind: PlotKind::Diagram,
            x: Some("P".into()),
            y: Some("A".into()),
            series: None,
            quantities: vec!["f_hex".into()],
            cycles: Vec::new(),
            ordered_contour: Some(0.25),
        };
        let files = figures(&spec, &rows, "linear field").unwrap();
        let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["f_hex.svg", "f_hex.png"]);
        let png = tiny_skia::Pixmap::decode_png(&files[1].contents).unwrap();
        assert_eq!((png.width(), png.height()), (760, 500));
        let svg = String::from_utf8(files[0].contents.clone()).unwrap();
        let (xs, ys) = (
            Scale::of([0.0, 2.0].into_iter()),
            Scale::of([0.0, 2.0].into_iter()),
        );
        let (plot_w, plot_h) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        for r in &rows {
            let colour = colour_of(r.f_hex);
            assert!(
                svg.contains(&format!("fill=\"{colour}\"")),
                "{colour} in the SVG"
            );
            // A few pixels off the centre, clear of the value written there.
            let cx = (LEFT + xs.fraction(r.period) * plot_w) as u32 + 8;
            let cy = (TOP + (1.0 - ys.fraction(r.amplitude)) * plot_h) as u32 + 8;
            let px = png.pixel(cx, cy).unwrap();
            let hex = format!("#{:02x}{:02x}{:02x}", px.red(), px.green(), px.blue());
            assert_eq!(hex, colour, "point P = {}, A = {}", r.period, r.amplitude);
        }
        // A missing corner removes its squares only.
        let partial: Vec<ResultRow> = rows
            .into_iter()
            .filter(|r| !(r.period == 2.0 && r.amplitude == 2.0))
            .collect();
        assert_eq!(contour_segments(&partial, "P", "A", 0.1).len(), 1);
        // With the paper's words: the same plane, the words under it in both figures, and
        // each figure taller by its lines.
        let paper = "At large P and small A most particles are disordered (fraction of square \
                     and hexagonal order below 0.25); a second disordered region lies at small \
                     amplitudes and small periods.";
        let files = figures_refined(&spec, &partial, "linear field", paper, None).unwrap();
        let svg = String::from_utf8(files[0].contents.clone()).unwrap();
        let lines = crate::io::picture::wrap_words(
            &format!("The paper, in brief: {paper}"),
            diagram::CAPTION_COLUMNS,
        );
        assert_eq!(lines.len(), 2);
        for line in &lines {
            assert!(svg.contains(&escape(line)), "{line} in the SVG");
        }
        let height = HEIGHT + 12.0 + diagram::CAPTION_LINE * 2.0;
        assert!(
            svg.contains(&format!("height=\"{height}\"")),
            "height {height}"
        );
        let png = tiny_skia::Pixmap::decode_png(&files[1].contents).unwrap();
        let png_lines = crate::io::picture::wrap_words(
            &format!("The paper, in brief: {paper}"),
            crate::io::picture::CAPTION_COLUMNS,
        );
        assert_eq!(png.height(), 500 + 8 + 12 * png_lines.len() as u32);
        // Some ink under the plane, where the plain figure ends.
        let inked = (0..png.width()).any(|x| png.pixel(x, 506).is_some_and(|p| p.red() < 128));
        assert!(inked, "caption drawn in the PNG");
    }

    #[test]
    fn a_refined_maps_first_points_are_drawn_on_the_plane_of_its_whole_coarse_grid() {
        use crate::study::refine::{progress, Lattice, RefineSpec, Sample};
        let (spec, lattice) = (
            RefineSpec {
                quantity: "f_ordered".into(),
                level: 0.25,
                resolution: [("A".to_owned(), 1.0), ("P".to_owned(), 1.0)].into(),
                error: [("A".to_owned(), 0.5), ("P".to_owned(), 0.5)].into(),
                max_seeds: 3,
            },
            Lattice {
                keys: vec!["A".into(), "P".into()],
                coarse: vec![vec![0.0, 2.0, 4.0], vec![0.0, 2.0, 4.0]],
            },
        );
        // Two finished points of the nine, both at A = 0.
        let rows = [field_row(0.0, 0.0), field_row(2.0, 0.0)];
        let coarse: Vec<(Vec<f64>, u64)> = [0.0, 2.0, 4.0]
            .into_iter()
            .flat_map(|a| [0.0, 2.0, 4.0].map(|p| (vec![a, p], 1)))
            .collect();
        let samples: Vec<Sample> = rows
            .iter()
            .filter_map(|r| Sample::of_row(&spec, &lattice, r))
            .collect();
        assert_eq!(samples.len(), 2);
        let refined = Refined {
            unfinished: progress(&spec, &lattice, &[1], coarse, &samples).unfinished(),
            spec,
            lattice,
            crossings: Vec::new(),
        };
        let d = Diagram {
            rows: &rows,
            x: "P",
            y: "A",
            quantity: "f_hex",
            title: "partial map".into(),
            contour: Some(0.25),
            paper: "",
            refined: Some(&refined),
        };
        let (cells, xs, ys, radius) = d.layout();
        assert_eq!(cells.len(), 2);
        // The figure says that the map is unfinished, and how far it has come.
        let said = "Unfinished map: its refinement's round 0 (the coarse grid) has 2 of its 9 \
                    runs; the line and the crossings drawn are those of the finished runs.";
        assert_eq!(d.caption(), said);
        let svg = diagram_svg(&d);
        for line in crate::io::picture::wrap_words(said, diagram::CAPTION_COLUMNS) {
            assert!(svg.contains(&escape(&line)), "{line} in the SVG");
        }
        let finished = Refined {
            spec: refined.spec.clone(),
            lattice: refined.lattice.clone(),
            crossings: Vec::new(),
            unfinished: None,
        };
        let converged = Diagram {
            refined: Some(&finished),
            title: d.title.clone(),
            ..d
        };
        assert_eq!(converged.caption(), "");
        // Both scales span the coarse grid 0 … 4, not the points' 0 … 2 and 0 … 0.
        let grid = Scale::of([0.0, 4.0].into_iter());
        for s in [&xs, &ys] {
            assert_eq!((s.lo, s.hi), (grid.lo, grid.hi));
        }
        // The disks are sized for three values an axis, as the finished map's will be.
        let (plot_w, plot_h) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        assert_eq!(
            radius,
            (0.42 * (plot_w / 3.0).min(plot_h / 3.0)).clamp(4.0, 22.0)
        );
        // Without the refinement, the plane is the points' own.
        let plain = Diagram { refined: None, ..d };
        let (_, xs, ys, _) = plain.layout();
        assert_eq!(xs.hi, Scale::of([0.0, 2.0].into_iter()).hi);
        assert_eq!(ys.hi, Scale::of([0.0, 0.0].into_iter()).hi);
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
