//! Text on a chart: the bundled font's metrics (as plotters lays text out), the box a
//! text takes, cutting and wrapping to a width, the glyphs the font lacks; and the record
//! of where each text went, which the visual tests measure.

use super::*;

/// A box on the canvas in pixels: `x0..x1` by `y0..y1` (top-left inclusive, bottom-right
/// exclusive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    pub fn new(x0: i32, y0: i32, w: i32, h: i32) -> Self {
        Self { x0, y0, x1: x0 + w, y1: y0 + h }
    }

    pub fn intersects(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    pub fn inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.y0 >= o.y0 && self.x1 <= o.x1 && self.y1 <= o.y1
    }
}

/// What a drawn piece of text is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextKind {
    Title,
    Subtitle,
    Legend,
    PeakLabel,
}

/// Where a chart's texts were put: what the visual tests measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    pub canvas: Rect,
    /// The plotting area (inside the axes).
    pub plot: Rect,
    /// Every text that was placed, with the box it takes.
    pub texts: Vec<(TextKind, String, Rect)>,
}

pub(super) const TITLE_PX: u32 = 22;
pub(super) const SUBTITLE_PX: u32 = 14;
pub(super) const LEGEND_PX: u32 = 14;
pub(super) const PEAK_PX: u32 = 13;
/// Space around the canvas's edge that nothing is drawn into (px).
pub(super) const EDGE_PX: i32 = 8;

pub(super) fn font_ref() -> Option<ab_glyph::FontRef<'static>> {
    ab_glyph::FontRef::try_from_slice(FONT).ok()
}

/// `text` with each character the bundled font has no glyph for (an emoji, say) shown as
/// `?`, so that no label draws as empty boxes.
pub fn drawable(text: &str) -> String {
    use ab_glyph::Font;
    let Some(font) = font_ref() else { return text.to_string() };
    text.chars().map(|c| if c.is_whitespace() || font.glyph_id(c).0 != 0 { c } else { '?' }).collect()
}

/// Width and height (px) of `text` at `size` px with the bundled font, as plotters lays
/// it out (advances and kerning), the height one line.
pub fn text_size_px(text: &str, size: u32) -> (i32, i32) {
    use ab_glyph::{Font, ScaleFont};
    let Some(font) = font_ref() else { return ((text.chars().count() as u32 * size / 2) as i32, size as i32) };
    let scaled = font.as_scaled(size as f32);
    let (mut width, mut prev) = (0f32, None);
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            width += scaled.kern(p, id);
        }
        width += scaled.h_advance(id);
        prev = Some(id);
    }
    (width.ceil() as i32, size as i32)
}

/// The box a text drawn at `(x, y)` takes: plotters puts the baseline half a size below
/// `y`, ascenders reach about a quarter size above it, descenders a quarter below the
/// baseline.
pub(super) fn text_box(x: i32, y: i32, text: &str, size: u32) -> Rect {
    let (w, _) = text_size_px(text, size);
    let s = size as i32;
    Rect { x0: x, y0: y - s / 3, x1: x + w, y1: y + s * 4 / 5 }
}

/// `text` cut to at most `max_px` wide, with `…` where it was cut.
pub(super) fn fit_text(text: &str, size: u32, max_px: i32) -> String {
    if text_size_px(text, size).0 <= max_px {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    let (mut lo, mut hi) = (0, chars.len());
    while lo < hi {
        let mid = (lo + hi).div_ceil(2);
        let candidate: String = chars[..mid].iter().collect::<String>() + "…";
        if text_size_px(&candidate, size).0 <= max_px { lo = mid } else { hi = mid - 1 }
    }
    chars[..lo].iter().collect::<String>().trim_end().to_string() + "…"
}

/// `text` broken into lines of at most `max_px`, at spaces (at most `max_lines`, the last
/// cut with `…`).
pub(super) fn wrap_text(text: &str, size: u32, max_px: i32, max_lines: usize) -> Vec<String> {
    let mut lines: Vec<String> = vec![];
    let mut line = String::new();
    for word in text.split(' ') {
        let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if text_size_px(&candidate, size).0 <= max_px || line.is_empty() {
            line = candidate;
        } else {
            lines.push(std::mem::take(&mut line));
            line = word.to_string();
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    if lines.len() > max_lines {
        let rest = lines[max_lines - 1..].join(" ");
        lines.truncate(max_lines - 1);
        lines.push(rest);
    }
    lines.into_iter().map(|l| fit_text(&l, size, max_px)).collect()
}
