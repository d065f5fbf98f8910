//! Snapshot panels: one row per point, one column per cycle, the pictures embedded.

use super::*;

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
