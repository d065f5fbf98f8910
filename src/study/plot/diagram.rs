//! (P, A) diagrams: one coloured disk per state point, the paper's dashed contour, and a
//! refined sweep's crossings.

use super::*;
use crate::io::picture::wrap_words;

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

/// One diagram: what both its SVG and its PNG are drawn from.
pub struct Diagram<'a> {
    pub rows: &'a [ResultRow],
    pub x: &'a str,
    pub y: &'a str,
    pub quantity: &'a str,
    pub title: String,
    /// Where the ordered fraction `f_hex + f_sq` gets a dashed line.
    pub contour: Option<f64>,
    /// What the paper says of its diagram (the sweep file's `paper`), written under the plane
    /// so that the figure shows the regions it is read against; empty for none.
    pub paper: &'a str,
    /// A refinement's crossings, marked with their errors.
    pub refined: Option<&'a Refined>,
}

impl Diagram<'_> {
    /// The state points' cells (seeds pooled), the plane's two scales and the disks' radius
    /// (the plane is `WIDTH - LEFT - RIGHT` × `HEIGHT - TOP - BOTTOM` pixels in both figures).
    /// A refined map's plane spans its whole coarse grid, so that a map whose first points
    /// are in is drawn on the plane of the finished one.
    pub(super) fn layout(&self) -> (Cells<'_>, Scale, Scale, f64) {
        let cells = diagram_cells(self.rows, self.x, self.y);
        let grid = |axis: &str| -> &[f64] {
            self.refined
                .and_then(|r| r.lattice.axis(axis).map(|i| r.lattice.coarse[i].as_slice()))
                .unwrap_or(&[])
        };
        let (gx, gy) = (grid(self.x), grid(self.y));
        let scale = |axis: &str, g: &[f64]| {
            Scale::of(
                self.rows
                    .iter()
                    .filter_map(|r| r.get(axis))
                    .chain(g.iter().copied()),
            )
        };
        let (xs, ys) = (scale(self.x, gx), scale(self.y, gy));
        let (plot_w, plot_h) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        let radius = disk_radius(&cells, gx.len(), gy.len(), plot_w, plot_h);
        (cells, xs, ys, radius)
    }

    /// The caption under the plane: whether a refined map is unfinished, then the paper's
    /// words; empty for neither.
    pub(super) fn caption(&self) -> String {
        let mut parts = Vec::new();
        if let Some(unfinished) = self.refined.and_then(|r| r.unfinished.as_deref()) {
            parts.push(format!(
                "Unfinished map: {unfinished}; the line and the crossings drawn are those of the \
                 finished runs."
            ));
        }
        if !self.paper.trim().is_empty() {
            parts.push(format!("The paper, in brief: {}", self.paper.trim()));
        }
        parts.join(" ")
    }
}

/// Characters per line of the SVG caption (11-pixel sans-serif across the 760-pixel figure).
pub(super) const CAPTION_COLUMNS: usize = 112;
/// Height of one caption line in the SVG, pixels.
pub(super) const CAPTION_LINE: f64 = 14.0;

/// The state points of a diagram by their (x, y) cell.
type Cells<'a> = BTreeMap<(i64, i64), Vec<&'a ResultRow>>;

/// The (x, y) plane with one coloured disk per state point (seed means), its value
/// written inside, and a colour bar from 0 to 1.
/// With `contour`, a dashed line where the ordered fraction `f_hex + f_sq` (seed means)
/// crosses that value ([`contour_segments`]).
pub fn diagram_svg(d: &Diagram) -> String {
    let &Diagram { rows, x, y, .. } = d;
    let (cells, xs, ys, radius) = d.layout();
    let caption = wrap_words(&d.caption(), CAPTION_COLUMNS);
    let caption_height = if caption.is_empty() {
        0.0
    } else {
        12.0 + CAPTION_LINE * caption.len() as f64
    };
    let mut out = String::new();
    let (plot_w, plot_h) = frame(
        &mut out,
        HEIGHT + caption_height,
        &d.title,
        &fidelity_line(rows),
        Some(&xs),
        &ys,
        key_label(x),
        key_label(y),
    );
    for cell_rows in cells.values() {
        let (v, _) = cell(cell_rows, d.quantity);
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
    if let Some(level) = d.contour {
        let to_px = |(px, py): (f64, f64)| {
            (
                LEFT + xs.fraction(px) * plot_w,
                TOP + (1.0 - ys.fraction(py)) * plot_h,
            )
        };
        // A refined map draws the dashed line on its coarse grid only (marching squares needs
        // whole squares) and marks each refined crossing with its error.
        let coarse = coarse_rows(rows, d.refined);
        for (a, b) in contour_segments(&coarse, x, y, level) {
            let ((x0, y0), (x1, y1)) = (to_px(a), to_px(b));
            let _ = writeln!(
                out,
                r##"<line x1="{x0:.1}" y1="{y0:.1}" x2="{x1:.1}" y2="{y1:.1}" stroke="#c00" stroke-width="2" stroke-dasharray="6 4"/>"##
            );
        }
        let legend = match d.refined {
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
        let legend = no_line(rows, x, y, level).unwrap_or(legend);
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
        escape(key_label(d.quantity))
    );
    for (i, line) in caption.iter().enumerate() {
        let _ = writeln!(
            out,
            r##"<text x="20" y="{:.1}" font-size="11" fill="#333">{}</text>"##,
            HEIGHT + 8.0 + CAPTION_LINE * (i + 1) as f64,
            escape(line)
        );
    }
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
    let cells = diagram_cells(rows, x, y);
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

/// What a diagram of a refined sweep (`swirl sweep --refine`) draws beside its points: the
/// coarse grid's contour and the refined crossings.
pub struct Refined {
    pub spec: crate::study::refine::RefineSpec,
    pub lattice: crate::study::refine::Lattice,
    pub crossings: Vec<crate::study::refine::Crossing>,
    /// What is still to run while the refinement has not converged
    /// ([`crate::study::refine::Progress::unfinished`]), said on the figure; `None` once it
    /// has.
    pub unfinished: Option<String>,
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
    /// The refinement of a sweep's results, and how far it has come (`progress`).
    pub fn of(
        spec: &crate::study::refine::RefineSpec,
        lattice: &crate::study::refine::Lattice,
        rows: &[ResultRow],
        progress: &crate::study::refine::Progress,
    ) -> Refined {
        use crate::study::refine::{crossings, Sample};
        let samples: Vec<Sample> = rows
            .iter()
            .filter_map(|r| Sample::of_row(spec, lattice, r))
            .collect();
        Refined {
            crossings: crossings(spec, lattice, &samples),
            spec: spec.clone(),
            lattice: lattice.clone(),
            unfinished: progress.unfinished(),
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
        let (Some(ix), Some(iy)) = (self.lattice.axis(x), self.lattice.axis(y)) else {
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

/// The PNG of [`diagram_svg`]'s figure: the same cells, colours, dashed line and refined
/// crossings, drawn by `io::picture::plane_png` (760 × 500, the bitmap font).
pub fn diagram_png(d: &Diagram) -> Result<Vec<u8>, String> {
    let &Diagram { rows, x, y, .. } = d;
    let (cells, xs, ys, radius) = d.layout();
    let rgb = |v: f64| chart::rgb(&colour_of(v));
    let points: Vec<crate::io::picture::PlanePoint> = cells
        .values()
        .map(|c| {
            let (v, _) = cell(c, d.quantity);
            (
                c[0].get(x).unwrap_or(0.0),
                c[0].get(y).unwrap_or(0.0),
                rgb(v),
                v,
            )
        })
        .collect();
    let (mut dashed, mut marks, mut note) = (Vec::new(), Vec::new(), String::new());
    if let Some(level) = d.contour {
        let coarse = coarse_rows(rows, d.refined);
        dashed = contour_segments(&coarse, x, y, level);
        note = format!("dashed: f_hex + f_sq = {level}");
        if let Some(r) = d.refined {
            for m in r.marks(x, y) {
                let bar = m.error.map(|e| {
                    if m.along_x {
                        ((m.x - e, m.y), (m.x + e, m.y))
                    } else {
                        ((m.x, m.y - e), (m.x, m.y + e))
                    }
                });
                marks.push(((m.x, m.y), bar));
            }
            note = format!(
                "dashed: {} = {level}, coarse grid; squares: refined crossings +- 1 s.e.",
                r.quantity_label()
            );
        }
        if let Some(why) = no_line(rows, x, y, level) {
            note = why;
        }
    }
    crate::io::picture::plane_png(&crate::io::picture::PlanePicture {
        title: &d.title,
        subtitle: &fidelity_line(rows),
        note: &note,
        x_label: key_label(x),
        y_label: key_label(y),
        x_range: (xs.lo, xs.hi),
        y_range: (ys.lo, ys.hi),
        x_ticks: &xs.ticks(),
        y_ticks: &ys.ticks(),
        points: &points,
        radius,
        dashed: &dashed,
        marks: &marks,
        colour: &rgb,
        colour_label: key_label(d.quantity),
        caption: &d.caption(),
    })
}

/// The diagram's cells: the rows at each (x, y), keyed by the coordinates to 1e-6 (a cell's
/// value is its seed mean, [`cell`]).
fn diagram_cells<'a>(rows: &'a [ResultRow], x: &str, y: &str) -> Cells<'a> {
    let key = |v: f64| (v * 1e6).round() as i64;
    let mut cells: Cells = BTreeMap::new();
    for r in rows {
        if let (Some(xv), Some(yv)) = (r.get(x), r.get(y)) {
            cells.entry((key(xv), key(yv))).or_default().push(r);
        }
    }
    cells
}

/// The radius of the cells' disks in a plane of `plot_w` × `plot_h` pixels: 0.42 of the
/// spacing of the distinct x and y values (at least `grid_x` and `grid_y` of them, a refined
/// map's coarse grid), between 4 and 22 pixels.
fn disk_radius(cells: &Cells, grid_x: usize, grid_y: usize, plot_w: f64, plot_h: f64) -> f64 {
    let distinct = |f: &dyn Fn(&(i64, i64)) -> i64, grid: usize| {
        let mut v: Vec<i64> = cells.keys().map(f).collect();
        v.sort_unstable();
        v.dedup();
        v.len().max(grid).max(1) as f64
    };
    (0.42 * (plot_w / distinct(&|k| k.0, grid_x)).min(plot_h / distinct(&|k| k.1, grid_y)))
        .clamp(4.0, 22.0)
}

/// Why a diagram has no dashed line at `level`, when every place lies on one side of it:
/// "no place reaches f_hex + f_sq = 0.6 (the largest is 0.50)", or that every place is at or
/// above it. `None` when the places straddle the level.
fn no_line(rows: &[ResultRow], x: &str, y: &str, level: f64) -> Option<String> {
    let values: Vec<f64> = diagram_cells(rows, x, y)
        .values()
        .map(|c| cell(c, "f_ordered").0)
        .collect();
    let largest = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let smallest = values.iter().copied().fold(f64::INFINITY, f64::min);
    if values.is_empty() {
        None
    } else if largest < level {
        Some(format!(
            "no place reaches f_hex + f_sq = {level} (the largest is {largest:.2}): no line"
        ))
    } else if smallest >= level {
        Some(format!(
            "every place is at or above f_hex + f_sq = {level} (the smallest is {smallest:.2}): no line"
        ))
    } else {
        None
    }
}

/// The rows the dashed line is drawn through: a refined map's coarse grid (marching squares
/// needs whole squares), every row otherwise.
fn coarse_rows(rows: &[ResultRow], refined: Option<&Refined>) -> Vec<ResultRow> {
    match refined {
        Some(r) => rows
            .iter()
            .filter(|row| r.on_coarse_grid(row))
            .cloned()
            .collect(),
        None => rows.to_vec(),
    }
}
