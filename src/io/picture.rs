//! PNG pictures of a frame in the paper's colours: hexagonal green, square red, disordered
//! black, the container's outline drawn, capillary bridges as blue lines between the centres
//! they join. A picture can carry a caption (state point, t/P, fractions) above and a legend
//! below, drawn with an 8×8 bitmap font so that no font files are needed.

use crate::analysis::order::{DiskOrder, OrderClass};
use crate::engine::state::World;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// What a picture says about itself: caption lines above the container, and whether the
/// legend of the classes (and of the bridges, when there are any) goes below it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Caption {
    pub lines: Vec<String>,
    pub legend: bool,
}

impl Caption {
    /// No caption and no legend: the bare frame (for panels whose figure labels them).
    pub fn none() -> Caption {
        Caption::default()
    }
}

const HEXAGONAL: (u8, u8, u8) = (0, 160, 60);
const SQUARE: (u8, u8, u8) = (210, 30, 30);
const DISORDERED: (u8, u8, u8) = (20, 20, 20);
const BRIDGE: (u8, u8, u8) = (40, 110, 230);

fn class_colour(class: OrderClass) -> (u8, u8, u8) {
    match class {
        OrderClass::Hexagonal => HEXAGONAL,
        OrderClass::Square => SQUARE,
        OrderClass::Disordered => DISORDERED,
    }
}

/// Render the frame as PNG bytes, `size` pixels square, the container centred in the space
/// the caption and legend leave.
pub fn render_png(
    world: &World,
    orders: &[DiskOrder],
    size: u32,
    caption: &Caption,
) -> Result<Vec<u8>, String> {
    let mut pixmap = Pixmap::new(size, size).ok_or("cannot allocate the picture")?;
    pixmap.fill(Color::WHITE);
    // Text at 8 pixels per glyph, scaled with the picture (2× at the default 800 pixels).
    let text_scale = (size / 400).max(1);
    let line_height = (10 * text_scale) as f32;
    // A caption line wider than the picture wraps at its commas (or spaces), so that the end
    // of a long state point (its seed) is never cut off.
    let columns = (size.saturating_sub(12) / (8 * text_scale)).max(1) as usize;
    let lines: Vec<String> = caption
        .lines
        .iter()
        .flat_map(|line| wrap(&spelled(line), columns))
        .collect();
    let top = lines.len() as f32 * line_height + if lines.is_empty() { 0.0 } else { 4.0 };
    let bottom = if caption.legend {
        line_height + 6.0
    } else {
        0.0
    };
    let area = size as f32 - top - bottom;
    let (cx, cy) = (size as f32 / 2.0, top + area / 2.0);
    let radius = world.container.radius;
    let centre = world.container.centre(world.time());
    let scale = (area / 2.0 * 0.96) / radius as f32;
    let to_pixel = |x: f64, y: f64| -> (f32, f32) {
        (
            cx + (x - centre.x) as f32 * scale,
            cy - (y - centre.y) as f32 * scale,
        )
    };

    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    let d = &world.disks;
    for (i, order) in orders.iter().enumerate().take(d.len()) {
        let (r, g, b) = class_colour(order.class);
        paint.set_color_rgba8(r, g, b, 255);
        let (px, py) = to_pixel(d.position[i].x, d.position[i].y);
        let disk_radius = 0.5 * d.diameter[i] as f32 * scale * 0.95;
        fill_circle(&mut pixmap, &paint, px, py, disk_radius);
    }
    let line_width = (size as f32 / 400.0).max(1.0);
    let mut bridges = 0;
    paint.set_color_rgba8(BRIDGE.0, BRIDGE.1, BRIDGE.2, 255);
    let bridge_stroke = Stroke {
        width: 1.5 * line_width,
        ..Stroke::default()
    };
    for e in world.pairs.active().filter(|e| e.history.bridge) {
        let (a, b) = (e.lo as usize, e.hi as usize);
        if a >= d.len() || b >= d.len() {
            continue;
        }
        let (ax, ay) = to_pixel(d.position[a].x, d.position[a].y);
        let (bx, by) = to_pixel(d.position[b].x, d.position[b].y);
        let mut pb = PathBuilder::new();
        pb.move_to(ax, ay);
        pb.line_to(bx, by);
        if let Some(path) = pb.finish() {
            pixmap.stroke_path(&path, &paint, &bridge_stroke, Transform::identity(), None);
            bridges += 1;
        }
    }
    paint.set_color_rgba8(90, 90, 90, 255);
    let stroke = Stroke {
        width: line_width,
        ..Stroke::default()
    };
    if let Some(path) = PathBuilder::from_circle(cx, cy, radius as f32 * scale) {
        pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
    }

    for (k, line) in lines.iter().enumerate() {
        let y = 2.0 + k as f32 * line_height;
        draw_text(&mut pixmap, 6.0, y, line, text_scale, (0, 0, 0));
    }
    if caption.legend {
        let y = size as f32 - line_height - 2.0;
        let glyph = 8.0 * text_scale as f32;
        let mut x = 6.0;
        let mut entries = vec![
            ("hexagonal", HEXAGONAL),
            ("square", SQUARE),
            ("disordered", DISORDERED),
        ];
        if bridges > 0 {
            entries.push(("bridge", BRIDGE));
        }
        for (label, (r, g, b)) in entries {
            paint.set_color_rgba8(r, g, b, 255);
            if label == "bridge" {
                if let Some(rect) =
                    Rect::from_xywh(x, y + glyph / 2.0 - line_width, glyph, 2.0 * line_width)
                {
                    pixmap.fill_rect(rect, &paint, Transform::identity(), None);
                }
            } else {
                let r = glyph / 2.0;
                fill_circle(&mut pixmap, &paint, x + r, y + r, r);
            }
            x += glyph * 1.5;
            x = draw_text(&mut pixmap, x, y, label, text_scale, (0, 0, 0)) + glyph * 1.5;
        }
    }
    pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode PNG: {e}"))
}

/// A point of a plane: x, y, its colour, and its value.
pub type PlanePoint = (f64, f64, (u8, u8, u8), f64);
/// A segment between two points of a plane.
pub type Segment = ((f64, f64), (f64, f64));
/// A mark at a point, with an optional error bar.
pub type PlaneMark = ((f64, f64), Option<Segment>);

/// A plane of coloured disks in data coordinates (a (P, A) diagram), as `plane_png` draws
/// it: the same points, colours, dashed line and marks as the figure's SVG.
pub struct PlanePicture<'a> {
    pub title: &'a str,
    pub subtitle: &'a str,
    /// The line under the plane (what the dashed line and the marks are).
    pub note: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_ticks: &'a [f64],
    pub y_ticks: &'a [f64],
    /// Each point: x, y, its colour, and its value written inside when the disk is large.
    pub points: &'a [PlanePoint],
    /// The disks' radius in pixels.
    pub radius: f64,
    pub dashed: &'a [Segment],
    /// Red squares, each with an optional error bar from one end to the other.
    pub marks: &'a [PlaneMark],
    /// The colour bar from 0 to 1 and its label.
    pub colour: &'a dyn Fn(f64) -> (u8, u8, u8),
    pub colour_label: &'a str,
    /// Text under the figure, wrapped to its width (the picture grows to hold it); empty for
    /// none.
    pub caption: &'a str,
}

/// Characters per line of a PNG caption: the bitmap font's 8 pixels across 760, less margins.
pub(crate) const CAPTION_COLUMNS: usize = 92;

/// The PNG of a [`PlanePicture`], 760 × 500 like the SVG, and taller by its caption.
pub fn plane_png(p: &PlanePicture) -> Result<Vec<u8>, String> {
    let caption = wrap_words(&spelled(p.caption), CAPTION_COLUMNS);
    let (w, h) = (760u32, 500u32);
    let below = if caption.is_empty() {
        0
    } else {
        8 + 12 * caption.len() as u32
    };
    let mut pixmap = Pixmap::new(w, h + below).ok_or("cannot allocate the picture")?;
    pixmap.fill(Color::WHITE);
    let (left, right, top, bottom) = (80.0f32, 150.0f32, 62.0f32, 56.0f32);
    let (pw, ph) = (w as f32 - left - right, h as f32 - top - bottom);
    let px = |x: f64| left + ((x - p.x_range.0) / (p.x_range.1 - p.x_range.0)) as f32 * pw;
    let py = |y: f64| top + (1.0 - ((y - p.y_range.0) / (p.y_range.1 - p.y_range.0)) as f32) * ph;
    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    let thin = Stroke {
        width: 1.0,
        ..Stroke::default()
    };
    let line =
        |pixmap: &mut Pixmap, paint: &Paint, stroke: &Stroke, a: (f32, f32), b: (f32, f32)| {
            let mut pb = PathBuilder::new();
            pb.move_to(a.0, a.1);
            pb.line_to(b.0, b.1);
            if let Some(path) = pb.finish() {
                pixmap.stroke_path(&path, paint, stroke, Transform::identity(), None);
            }
        };
    paint.set_color_rgba8(200, 200, 200, 255);
    for &t in p.x_ticks {
        line(&mut pixmap, &paint, &thin, (px(t), top), (px(t), top + ph));
    }
    for &t in p.y_ticks {
        line(
            &mut pixmap,
            &paint,
            &thin,
            (left, py(t)),
            (left + pw, py(t)),
        );
    }
    let tick = |t: f64| {
        format!("{t:.4}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_owned()
    };
    for &t in p.x_ticks {
        let l = tick(t);
        draw_text(
            &mut pixmap,
            px(t) - 4.0 * l.len() as f32,
            top + ph + 6.0,
            &l,
            1,
            (60, 60, 60),
        );
    }
    for &t in p.y_ticks {
        let l = tick(t);
        draw_text(
            &mut pixmap,
            left - 6.0 - 8.0 * l.len() as f32,
            py(t) - 4.0,
            &l,
            1,
            (60, 60, 60),
        );
    }
    let radius = p.radius as f32;
    for &(x, y, (r, g, b), v) in p.points {
        paint.set_color_rgba8(r, g, b, 255);
        fill_circle(&mut pixmap, &paint, px(x), py(y), radius);
        paint.set_color_rgba8(68, 68, 68, 255);
        if let Some(path) = PathBuilder::from_circle(px(x), py(y), radius) {
            pixmap.stroke_path(&path, &paint, &thin, Transform::identity(), None);
        }
        if radius >= 11.0 {
            let text = format!("{v:.2}");
            let text = text.trim_start_matches('0');
            let ink = if v > 0.45 { (255, 255, 255) } else { (0, 0, 0) };
            draw_text(
                &mut pixmap,
                px(x) - 4.0 * text.len() as f32,
                py(y) - 4.0,
                text,
                1,
                ink,
            );
        }
    }
    paint.set_color_rgba8(204, 0, 0, 255);
    let dashed = Stroke {
        width: 2.0,
        dash: tiny_skia::StrokeDash::new(vec![6.0, 4.0], 0.0),
        ..Stroke::default()
    };
    for &(a, b) in p.dashed {
        line(
            &mut pixmap,
            &paint,
            &dashed,
            (px(a.0), py(a.1)),
            (px(b.0), py(b.1)),
        );
    }
    let bar = Stroke {
        width: 2.0,
        ..Stroke::default()
    };
    for &((x, y), error) in p.marks {
        if let Some((a, b)) = error {
            line(
                &mut pixmap,
                &paint,
                &bar,
                (px(a.0), py(a.1)),
                (px(b.0), py(b.1)),
            );
        }
        if let Some(rect) = Rect::from_xywh(px(x) - 3.0, py(y) - 3.0, 6.0, 6.0) {
            pixmap.fill_rect(rect, &paint, Transform::identity(), None);
        }
    }
    // The colour bar.
    let bx = w as f32 - right + 30.0;
    let steps = 50;
    for i in 0..steps {
        let (r, g, b) = (p.colour)((i as f64 + 0.5) / steps as f64);
        paint.set_color_rgba8(r, g, b, 255);
        let hh = ph / steps as f32;
        if let Some(rect) = Rect::from_xywh(bx, top + ph - (i + 1) as f32 * hh, 18.0, hh + 0.3) {
            pixmap.fill_rect(rect, &paint, Transform::identity(), None);
        }
    }
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let l = tick(t);
        draw_text(
            &mut pixmap,
            bx + 24.0,
            top + ph * (1.0 - t as f32) - 4.0,
            &l,
            1,
            (0, 0, 0),
        );
    }
    draw_text(
        &mut pixmap,
        bx - 8.0,
        top - 16.0,
        p.colour_label,
        1,
        (0, 0, 0),
    );
    draw_text(&mut pixmap, 8.0, 6.0, p.title, 1, (0, 0, 0));
    draw_text(&mut pixmap, 8.0, 20.0, p.subtitle, 1, (85, 85, 85));
    draw_text(
        &mut pixmap,
        left + pw / 2.0 - 4.0 * p.x_label.len() as f32,
        h as f32 - 38.0,
        p.x_label,
        1,
        (0, 0, 0),
    );
    draw_text(&mut pixmap, 8.0, 40.0, p.y_label, 1, (0, 0, 0));
    draw_text(&mut pixmap, left, h as f32 - 16.0, p.note, 1, (204, 0, 0));
    for (i, line) in caption.iter().enumerate() {
        let y = h as f32 + 4.0 + 12.0 * i as f32;
        draw_text(&mut pixmap, 8.0, y, line, 1, (51, 51, 51));
    }
    pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode PNG: {e}"))
}

pub(crate) fn fill_circle(pixmap: &mut Pixmap, paint: &Paint, x: f32, y: f32, radius: f32) {
    if let Some(path) = PathBuilder::from_circle(x, y, radius) {
        pixmap.fill_path(&path, paint, FillRule::Winding, Transform::identity(), None);
    }
}

/// The 8×8 glyph of a character (ASCII and the Greek letters); `?` for anything else.
fn glyph(c: char) -> [u8; 8] {
    let code = c as u32;
    if code < 128 {
        font8x8::legacy::BASIC_LEGACY[code as usize]
    } else if (0x390..0x390 + font8x8::legacy::GREEK_LEGACY.len() as u32).contains(&code) {
        font8x8::legacy::GREEK_LEGACY[(code - 0x390) as usize]
    } else {
        font8x8::legacy::BASIC_LEGACY[b'?' as usize]
    }
}

/// Draw `text` with its top-left corner at (x, y), each font pixel `scale` pixels square;
/// returns the x just after the text.
pub(crate) fn draw_text(
    pixmap: &mut Pixmap,
    x: f32,
    y: f32,
    text: &str,
    scale: u32,
    rgb: (u8, u8, u8),
) -> f32 {
    let mut paint = Paint::default();
    paint.set_color_rgba8(rgb.0, rgb.1, rgb.2, 255);
    let s = scale as f32;
    let mut left = x;
    for c in spelled(text).chars() {
        // Bit k of row r is the pixel in column k (the least significant bit is leftmost).
        for (row, bits) in glyph(c).iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    if let Some(rect) =
                        Rect::from_xywh(left + col as f32 * s, y + row as f32 * s, s, s)
                    {
                        pixmap.fill_rect(rect, &paint, Transform::identity(), None);
                    }
                }
            }
        }
        left += 8.0 * s;
    }
    left
}

/// The text as the bitmap font draws it: its γ reads like a v, so it is spelled, and the
/// signs it lacks are written in ASCII.
pub(crate) fn spelled(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            'γ' => out.push_str("gamma"),
            '±' => out.push_str("+/-"),
            '−' | '–' | '—' => out.push('-'),
            '≤' => out.push_str("<="),
            '≥' => out.push_str(">="),
            '∝' => out.push('~'),
            '√' => out.push_str("sqrt"),
            '²' => out.push_str("^2"),
            '·' => out.push('.'),
            '×' => out.push('x'),
            '§' => out.push('S'),
            'í' => out.push('i'),
            'é' => out.push('e'),
            '“' | '”' => out.push('"'),
            '‘' | '’' => out.push('\''),
            '…' => out.push_str("..."),
            other => out.push(other),
        }
    }
    out
}

/// `line` broken into lines of at most `columns` characters, after a comma where it can be
/// and after a space otherwise; a word longer than a line is left whole.
fn wrap(line: &str, columns: usize) -> Vec<String> {
    // As many lines as the width needs, cut near equal lengths (at the first ", " past the
    // even share), so that no short tail such as "seed 1" is left alone on a line.
    let total = line.trim_end().chars().count();
    let lines = total.div_ceil(columns.max(1)).max(1);
    let target = total.div_ceil(lines);
    let mut out = Vec::new();
    let mut rest = line.trim_end();
    while rest.chars().count() > columns {
        let head: String = rest.chars().take(columns + 1).collect();
        let commas: Vec<usize> = head.match_indices(", ").map(|(i, _)| i + 1).collect();
        let cut = commas
            .iter()
            .copied()
            .find(|&i| head[..i].chars().count() >= target)
            .or_else(|| commas.last().copied())
            .or_else(|| head.rfind(' '))
            .filter(|&i| i > 0);
        let Some(cut) = cut else { break };
        out.push(rest[..cut].trim_end().to_string());
        rest = rest[cut..].trim_start();
    }
    out.push(rest.to_string());
    out
}

/// Prose broken into lines of at most `columns` characters at spaces (a word longer than a
/// line is left whole); no lines for empty text.
pub(crate) fn wrap_words(text: &str, columns: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let need = line.chars().count() + usize::from(!line.is_empty()) + word.chars().count();
        if !line.is_empty() && need > columns {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_come_from_the_font_and_unknown_characters_read_as_a_question_mark() {
        assert_eq!(glyph('A'), [0x0C, 0x1E, 0x33, 0x33, 0x3F, 0x33, 0x33, 0x00]);
        assert_eq!(glyph(' '), [0; 8]);
        assert_ne!(glyph('γ'), glyph('?'));
        assert_eq!(glyph('€'), glyph('?'));
    }

    #[test]
    fn signs_the_font_lacks_are_spelled_in_ascii() {
        assert_eq!(
            spelled("Ramírez: e ∝ v², −0.1 ± 0.2, γ_b ≤ 0.1"),
            "Ramirez: e ~ v^2, -0.1 +/- 0.2, gamma_b <= 0.1"
        );
    }

    #[test]
    fn a_long_caption_wraps_after_a_comma_into_even_lines_and_keeps_every_character() {
        let label = "wet, N = 250, A = 7, P = 120, gamma_b = 0.1, seed 3";
        let lines = wrap(label, 49);
        // Two lines, cut at the first comma past half the length: no "seed 3" alone.
        assert_eq!(
            lines,
            ["wet, N = 250, A = 7, P = 120,", "gamma_b = 0.1, seed 3"]
        );
        assert!(lines.iter().all(|l| l.chars().count() <= 49));
        assert_eq!(
            wrap("t/P = 100   f_hex = 0.016", 49),
            ["t/P = 100   f_hex = 0.016"]
        );
        // No comma within the line: a space; no space either: the word whole.
        assert_eq!(wrap("aaa bbb ccc", 8), ["aaa bbb", "ccc"]);
        assert_eq!(wrap("abcdefghij", 4), ["abcdefghij"]);
    }

    #[test]
    fn prose_wraps_at_spaces_within_its_width_and_keeps_every_word_in_order() {
        let text = "At large P and small A most particles are disordered; a second disordered \
                    region lies at small amplitudes and small periods.";
        for columns in [12, 25, 40, 92] {
            let lines = wrap_words(text, columns);
            assert!(
                lines.iter().all(|l| l.chars().count() <= columns),
                "{lines:?}"
            );
            assert_eq!(
                lines.join(" "),
                text.split_whitespace().collect::<Vec<_>>().join(" ")
            );
            // Greedy: the next line's first word would not have fitted on the line before.
            for pair in lines.windows(2) {
                let next = pair[1].split(' ').next().unwrap();
                assert!(pair[0].chars().count() + 1 + next.chars().count() > columns);
            }
        }
        assert!(wrap_words("  ", 10).is_empty());
        assert_eq!(wrap_words("abcdefghij kl", 4), ["abcdefghij", "kl"]);
    }

    #[test]
    fn text_is_drawn_in_its_colour_and_advances_by_eight_pixels_a_character() {
        let mut p = Pixmap::new(40, 10).unwrap();
        p.fill(Color::WHITE);
        let end = draw_text(&mut p, 0.0, 0.0, "AB", 1, (255, 0, 0));
        assert_eq!(end, 16.0);
        // 'A' row 0 is 0x0C: columns 2 and 3 are set, column 0 is not.
        let px = |x: u32, y: u32| p.pixel(x, y).unwrap();
        assert_eq!((px(2, 0).red(), px(2, 0).green()), (255, 0));
        assert_eq!(px(0, 0).green(), 255);
    }
}
