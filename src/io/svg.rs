//! SVG documents: the one writer under every figure of the project (the validation report's
//! plots, the study figures, the snapshot panels). Each figure kind lays itself out with
//! these pieces: the document and its white background, text escaping, the palette, and the
//! "nice" tick step.

use std::fmt::Write;

/// The colours of series, in order (the matplotlib "tab10" start).
pub const PALETTE: [&str; 7] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b",
];

/// The colour of series `k`, cycling through `PALETTE`.
pub fn colour(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// Text made safe for SVG.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Start a document of `width` × `height` with a white background.
pub fn open(out: &mut String, width: f64, height: f64, font_size: u32) {
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="{font_size}">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
}

/// End the document.
pub fn close(out: &mut String) {
    out.push_str("</svg>\n");
}

/// The smallest of `multipliers × 10^k` (the multipliers ascending, from 1 to 10) that is at
/// least `raw`: a tick step people read easily.
pub fn nice_step(raw: f64, multipliers: &[f64]) -> f64 {
    let mag = 10f64.powf(raw.log10().floor());
    multipliers
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_round_and_large_enough() {
        assert_eq!(nice_step(0.3, &[1.0, 2.0, 5.0, 10.0]), 0.5);
        assert_eq!(nice_step(0.22, &[1.0, 2.0, 2.5, 5.0, 10.0]), 0.25);
        assert_eq!(nice_step(7.0, &[1.0, 2.0, 5.0, 10.0]), 10.0);
        assert_eq!(escape("a<b & c>"), "a&lt;b &amp; c&gt;");
        assert_eq!(colour(8), PALETTE[1]);
    }
}
