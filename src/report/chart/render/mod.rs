//! Line charts as PNG and SVG through plotters: time histories with their peak marked,
//! and peak-versus-parameter curves with bounds as horizontal lines.
//!
//! Every chart is [`WIDTH_PX`] x [`HEIGHT_PX`]; text is drawn with the bundled DejaVu
//! Sans, so a PNG looks the same on every machine. A series longer than
//! [`MAX_POINTS`] is decimated for drawing by keeping each bucket's smallest and largest
//! value ([`decimate`]), so no peak is lost. Files are written whole or not at all.

use crate::report::atomic::{with_suffix, write_atomically};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

mod legend;
mod text;

use legend::{LEGEND_ROW_PX, LEGEND_SAMPLE_PX, LEVEL_COLOUR, legend_entries, legend_layout, legend_rows_of};
use text::{EDGE_PX, LEGEND_PX, PEAK_PX, SUBTITLE_PX, TITLE_PX, fit_text, text_box, wrap_text};
pub use text::{Placed, Rect, TextKind, drawable, text_size_px};

pub const WIDTH_PX: u32 = 1000;
pub const HEIGHT_PX: u32 = 600;
/// Points per series drawn at most; beyond, [`decimate`] thins the series.
pub const MAX_POINTS: usize = 4000;

/// One line of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// The x range in which the marked peak is sought (a case's peak window), all of it
    /// when `None`.
    pub peak_within: Option<(f64, f64)>,
}

/// Which extreme of each series to mark with a dot and its value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PeakMark {
    #[default]
    None,
    /// The largest value (a downward displacement, the largest contact force).
    Max,
    /// The largest absolute value (an acceleration).
    AbsMax,
    /// Both the largest and the smallest value (a contact force).
    MaxAndMin,
}

/// A horizontal line, e.g. a bound.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub label: String,
    pub y: f64,
}

/// A shaded band between two series of a chart (by index), in the colour of the first:
/// the spread between the mean and the 95th percentile of random samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Band {
    pub lower: usize,
    pub upper: usize,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    pub title: String,
    /// A line (or two) of context under the title: the case, its speed, where it is
    /// observed; the other parameters' values.
    pub subtitle: String,
    /// Axis descriptions, with units.
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub levels: Vec<Level>,
    pub peak: PeakMark,
    /// Units written after a marked peak's value and time (e.g. "kN", "s").
    pub y_unit: String,
    pub x_unit: String,
    /// Draw a marker at every point (for sparse peak tables).
    pub markers: bool,
    /// Shaded between two of the series, under the lines.
    pub bands: Vec<Band>,
}

/// Colour-blind-safe line colours (Okabe & Ito, 2008), then greys.
const COLOURS: [RGBColor; 10] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
    RGBColor(110, 110, 110),
    RGBColor(170, 170, 170),
];

fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

static FONT: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bundled font always parses; a failure would only leave text undrawn.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Thins `(x, y)` to at most about `max_points` points: the samples are cut into
/// `max_points / 2` buckets and each keeps its smallest and its largest `y` (in their
/// order), plus the first and the last sample. Every local extreme that is a bucket's
/// extreme survives, in particular the global maximum and minimum.
pub fn decimate(x: &[f64], y: &[f64], max_points: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n <= max_points.max(4) {
        return (x[..n].to_vec(), y[..n].to_vec());
    }
    let buckets = (max_points / 2).max(2);
    let mut keep: Vec<usize> = Vec::with_capacity(2 * buckets + 2);
    keep.push(0);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).max(b * n / buckets + 1));
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        keep.extend(if imin <= imax { [imin, imax] } else { [imax, imin] });
    }
    keep.push(n - 1);
    keep.dedup();
    (keep.iter().map(|&i| x[i]).collect(), keep.iter().map(|&i| y[i]).collect())
}

/// A round range around `[lo, hi]`, never empty.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if !span.is_finite() {
        return (lo, hi);
    }
    if span <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if hi == 0.0 { 1.0 } else { 0.1 * hi.abs() };
        return (lo - d, hi + d);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn short(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) { format!("{v:.3}") } else { format!("{v:.3e}") }
}

/// Draws `chart`: title and subtitle, the plot (bounds as dashed levels, each series with
/// its peaks marked and labelled where the label collides with nothing), the legend in
/// rows under the plot; returns where each text went.
///
/// Long on purpose: one drawing in order, each step placed against what the steps
/// before it placed (the plot area, then the peak labels that must miss the curves and
/// each other, then the legend under the plot); cut apart, plotters' chart context and
/// the placed boxes would pass through every piece.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<Placed, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let canvas = Rect::new(0, 0, WIDTH_PX as i32, HEIGHT_PX as i32);
    let mut texts: Vec<(TextKind, String, Rect)> = vec![];
    let finite = |s: &Series| -> Vec<(f64, f64)> {
        s.x.iter().zip(&s.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(&x, &y)| (x, y)).collect()
    };
    let points: Vec<Vec<(f64, f64)>> = chart.series.iter().map(finite).collect();
    let all = points.iter().flatten();
    let (x_lo, x_hi) = all.clone().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (mut y_lo, mut y_hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    for l in &chart.levels {
        y_lo = y_lo.min(l.y);
        y_hi = y_hi.max(l.y);
    }
    let (x_range, mut y_range) = (padded(x_lo, x_hi), padded(y_lo, y_hi));
    let head_room = 0.12 * (y_range.1 - y_range.0);
    if chart.peak != PeakMark::None && (y_range.1 + head_room).is_finite() {
        // Head room for the peak labels above the highest line.
        y_range.1 += head_room;
    }

    // Title and subtitle, centred.
    let width = WIDTH_PX as i32 - 2 * EDGE_PX;
    let mut top = EDGE_PX + 4;
    let title = fit_text(&drawable(&chart.title), TITLE_PX, width);
    let tw = text_size_px(&title, TITLE_PX).0;
    let title_at = ((WIDTH_PX as i32 - tw) / 2, top);
    root.draw(&Text::new(title.clone(), title_at, ("sans-serif", TITLE_PX).into_font()))?;
    texts.push((TextKind::Title, title.clone(), text_box(title_at.0, title_at.1, &title, TITLE_PX)));
    top += TITLE_PX as i32 + 6;
    if !chart.subtitle.is_empty() {
        for line in wrap_text(&drawable(&chart.subtitle), SUBTITLE_PX, width, 2) {
            let lw = text_size_px(&line, SUBTITLE_PX).0;
            let at = ((WIDTH_PX as i32 - lw) / 2, top);
            root.draw(&Text::new(
                line.clone(),
                at,
                ("sans-serif", SUBTITLE_PX).into_font().color(&RGBColor(80, 80, 80)),
            ))?;
            texts.push((TextKind::Subtitle, line.clone(), text_box(at.0, at.1, &line, SUBTITLE_PX)));
            top += SUBTITLE_PX as i32 + 5;
        }
    }

    // The legend under the plot, as many rows as it needs.
    let entries = legend_entries(chart);
    let legend_h = if entries.is_empty() { 0 } else { legend_rows_of(&entries) * LEGEND_ROW_PX + 6 };
    let legend_top = HEIGHT_PX as i32 - EDGE_PX - legend_h + 4;
    let plot_area = root.clone().shrink((0, top), (WIDTH_PX, (legend_top - 4 - top).max(100) as u32));
    let mut ctx = ChartBuilder::on(&plot_area)
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(84)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    ctx.configure_mesh()
        .x_desc(drawable(&chart.x_label))
        .y_desc(drawable(&chart.y_label))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let (px, py) = ctx.plotting_area().get_pixel_range();
    let plot = Rect { x0: px.start, y0: py.start, x1: px.end, y1: py.end };
    let level_style = ShapeStyle::from(&LEVEL_COLOUR).stroke_width(2);
    for level in &chart.levels {
        ctx.draw_series(DashedLineSeries::new([(x_range.0, level.y), (x_range.1, level.y)], 10, 6, level_style))?;
    }
    for band in &chart.bands {
        let (Some(lower), Some(upper)) = (points.get(band.lower), points.get(band.upper)) else { continue };
        let outline: Vec<(f64, f64)> = upper.iter().chain(lower.iter().rev()).copied().collect();
        ctx.draw_series([Polygon::new(outline, colour(band.lower).mix(0.18).filled())])?;
    }
    // The first series is drawn last, on top: it is usually the reference (smooth track).
    let mut marks: Vec<(usize, (f64, f64))> = vec![];
    for (i, pts) in points.iter().enumerate().rev() {
        let c = colour(i);
        let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
        let (dx, dy) = decimate(&xs, &ys, MAX_POINTS);
        ctx.draw_series(LineSeries::new(dx.iter().copied().zip(dy.iter().copied()), c.stroke_width(2)))?;
        if chart.markers {
            ctx.draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        }
        for p in peak_marks(chart, i, pts) {
            ctx.draw_series([Circle::new(p, 5, c.filled())])?;
            marks.push((i, p));
        }
    }
    // Peak labels: each beside its dot, inside the plotting area, clear of the other
    // labels and dots; the first free place of a ring of candidates around the dot.
    let dots: Vec<Rect> = marks
        .iter()
        .map(|(_, p)| {
            let (x, y) = ctx.backend_coord(p);
            Rect { x0: x - 6, y0: y - 6, x1: x + 7, y1: y + 7 }
        })
        .collect();
    marks.sort_by_key(|(i, _)| *i);
    let mut taken: Vec<Rect> = vec![];
    for (i, p) in &marks {
        let text = format!("{} {} at {} {}", short(p.1), chart.y_unit, short(p.0), chart.x_unit);
        let (w, h) = text_size_px(&text, PEAK_PX);
        let (x, y) = ctx.backend_coord(p);
        let inside = Rect { x0: plot.x0 + 2, y0: plot.y0 + 2, x1: plot.x1 - 2, y1: plot.y1 - 2 };
        let mut best: Option<(Rect, (i32, i32))> = None;
        'search: for ring in 0..14 {
            let dy = ring * (h + 3);
            for (ox, oy) in [(10, -h - 4 - dy), (10, 6 + dy), (-w - 10, -h - 4 - dy), (-w - 10, 6 + dy)] {
                let at = (x + ox, y + oy + h / 3);
                let r = text_box(at.0, at.1, &text, PEAK_PX);
                let free = r.inside(&inside) && !taken.iter().chain(&dots).any(|t| t.intersects(&r));
                if free {
                    best = Some((r, at));
                    break 'search;
                }
            }
        }
        // Nowhere free (a crowded chart): the nearest place inside the plot.
        let (r, at) = best.unwrap_or_else(|| {
            let ax = (x + 10).min(inside.x1 - w).max(inside.x0);
            let ay = (y - h).min(inside.y1 - h).max(inside.y0 + h / 3);
            (text_box(ax, ay, &text, PEAK_PX), (ax, ay))
        });
        root.draw(&Text::new(text.clone(), at, ("sans-serif", PEAK_PX).into_font().color(&colour(*i))))?;
        taken.push(r);
        texts.push((TextKind::PeakLabel, text, r));
    }
    // The legend.
    let font = ("sans-serif", LEGEND_PX).into_font();
    for (e, (x, y)) in entries.iter().zip(legend_layout(&entries, legend_top)) {
        let mid = y + LEGEND_PX as i32 / 3;
        if e.dashed {
            root.draw(&PathElement::new([(x, mid), (x + 11, mid)], level_style))?;
            root.draw(&PathElement::new([(x + 17, mid), (x + LEGEND_SAMPLE_PX, mid)], level_style))?;
        } else {
            root.draw(&PathElement::new([(x, mid), (x + LEGEND_SAMPLE_PX, mid)], e.colour.stroke_width(3)))?;
        }
        let tx = x + LEGEND_SAMPLE_PX + 8;
        root.draw(&Text::new(e.text.clone(), (tx, y), font.clone()))?;
        texts.push((TextKind::Legend, e.text.clone(), text_box(tx, y, &e.text, LEGEND_PX)));
    }
    root.present()?;
    Ok(Placed { canvas, plot, texts })
}

/// The points of series `i` to mark as its peaks (inside its peak window, if it has one).
fn peak_marks(chart: &Chart, i: usize, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut marks: Vec<(f64, f64)> = vec![];
    let window = chart.series[i].peak_within.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let by = |better: fn(f64, f64) -> bool| {
        pts.iter()
            .copied()
            .filter(|p| p.0 >= window.0 && p.0 <= window.1)
            .reduce(|a, b| if better(b.1, a.1) { b } else { a })
    };
    match chart.peak {
        PeakMark::None => {}
        PeakMark::Max => marks.extend(by(|b, a| b > a)),
        PeakMark::AbsMax => marks.extend(by(|b, a| b.abs() > a.abs())),
        PeakMark::MaxAndMin => {
            marks.extend(by(|b, a| b > a));
            marks.extend(by(|b, a| b < a));
        }
    }
    marks
}

/// The chart as SVG text.
pub fn svg(chart: &Chart) -> anyhow::Result<String> {
    register_font();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
        draw(&root, chart).map_err(|e| anyhow::anyhow!("cannot draw `{}`: {e}", chart.title))?;
    }
    Ok(text)
}

/// The chart as PNG bytes.
pub fn png(chart: &Chart) -> anyhow::Result<Vec<u8>> {
    Ok(png_placed(chart)?.0)
}

/// The chart as PNG bytes, with where its texts were put.
pub fn png_placed(chart: &Chart) -> anyhow::Result<(Vec<u8>, Placed)> {
    use image::ImageEncoder;
    register_font();
    let mut rgb = vec![0u8; (WIDTH_PX * HEIGHT_PX * 3) as usize];
    let placed = {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
        draw(&root, chart).map_err(|e| anyhow::anyhow!("cannot draw `{}`: {e}", chart.title))?
    };
    let mut bytes = vec![];
    // Charts are flat colour: adaptive filters make them small. The best compression
    // would save another tenth of the size (42.8 against 47.5 KB a chart) for about
    // 50 ms of deflate a chart, seconds for a study of a few hundred charts.
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Default, FilterType::Adaptive)
        .write_image(&rgb, WIDTH_PX, HEIGHT_PX, image::ColorType::Rgb8)
        .map_err(|e| anyhow::anyhow!("cannot encode `{}` as PNG: {e}", chart.title))?;
    Ok((bytes, placed))
}

/// Writes `<base>.png` and `<base>.svg`; returns their paths.
pub fn write_chart(base: &Path, chart: &Chart) -> anyhow::Result<[PathBuf; 2]> {
    let (png_path, svg_path) = (with_suffix(base, "png"), with_suffix(base, "svg"));
    let (png_bytes, svg_text) = (png(chart)?, svg(chart)?);
    write_atomically(&png_path, |w| Ok(w.write_all(&png_bytes)?))?;
    write_atomically(&svg_path, |w| Ok(w.write_all(svg_text.as_bytes())?))?;
    Ok([png_path, svg_path])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_extremes() {
        let n = 200_001;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-5).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (40.0 * t).sin()).collect();
        y[123_457] = 7.5; // a one-sample spike
        y[3] = -2.0;
        let (dx, dy) = decimate(&x, &y, 1000);
        assert!(dy.len() <= 1002, "{}", dy.len());
        assert_eq!(dy.iter().copied().fold(f64::NEG_INFINITY, f64::max), 7.5);
        assert_eq!(dy.iter().copied().fold(f64::INFINITY, f64::min), -2.0);
        assert!(dx.windows(2).all(|w| w[0] < w[1]), "time order kept");
        assert_eq!((dx[0], *dx.last().unwrap()), (x[0], x[n - 1]));
    }

    #[test]
    fn short_series_are_left_alone() {
        let (x, y) = decimate(&[0.0, 1.0, 2.0], &[3.0, 4.0, 5.0], 1000);
        assert_eq!((x, y), (vec![0.0, 1.0, 2.0], vec![3.0, 4.0, 5.0]));
    }
}
