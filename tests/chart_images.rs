//! Charts measured, not looked at: each kind vtb draws is rendered, and the image and the
//! layout are checked: every text inside the canvas, no two texts overlapping, peak labels
//! inside the plotting area, nothing drawn into the canvas's edge, the legend's ink inside
//! its entries; and the picture against a reference PNG in `tests/charts/`.
//!
//! TEST GOAL: the layout of titles, subtitles, legends and peak labels holds for crowded
//! charts (four histories with near-equal peaks, ten lines with a long bound clause, a
//! shaded band, a label the font has no glyph for).
//! Reference: the PNGs in `tests/charts/`, made by this test. After a change that is meant
//! to change the pictures, look at them and re-bless with
//! `VTB_BLESS_CHARTS=1 cargo test --release --test chart_images`.

use std::path::PathBuf;
use vtb::report::chart::render::{self, Chart, Level, PeakMark, Placed, Rect, Series, TextKind};

/// A decaying oscillation with a spike: like a contact force over a dip.
fn history(peak_at: f64, amplitude: f64, base: f64) -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..3000).map(|i| i as f64 * 1e-3).collect();
    let y = t
        .iter()
        .map(|&s| {
            let d = s - peak_at;
            base + if d >= 0.0 { amplitude * (-8.0 * d).exp() * (90.0 * d).cos() } else { 0.0 }
        })
        .collect();
    (t, y)
}

/// Four overlaid histories whose peaks sit at the same time and nearly the same value.
fn crowded_history() -> Chart {
    let series = [("type1-smooth", 0.0), ("type2-dip", 48.0), ("type3-void", 3.0), ("type4-dip-and-void", 51.0)]
        .iter()
        .map(|(label, a)| {
            let (x, y) = history(1.265, *a, 134.5);
            Series { label: label.to_string(), x, y, peak_within: None }
        })
        .collect();
    Chart {
        title: "Contact force, front wheel of the front bogie".into(),
        subtitle: "27.78 m/s (100 km/h); rail observed at x = 60 m; bridge at x = 60 m".into(),
        x_label: "time [s]".into(),
        y_label: "contact force [kN]".into(),
        series,
        peak: PeakMark::MaxAndMin,
        y_unit: "kN".into(),
        x_unit: "s".into(),
        ..Default::default()
    }
}

/// Ten lines against speed with a bound whose clause is longer than the canvas.
fn many_lines_long_bound() -> Chart {
    let series = (0..10)
        .map(|k| {
            let x: Vec<f64> = (20..=100).step_by(4).map(f64::from).collect();
            let y = x.iter().map(|v| (0.3 + 0.1 * k as f64) * (1.0 + (v / 15.0).sin()) + 0.02 * v).collect();
            Series {
                label: format!("dip_and_void, void_length_m={:.1}", 0.2 * (k + 1) as f64),
                x,
                y,
                peak_within: None,
            }
        })
        .collect();
    Chart {
        title: "Deck acceleration, EN 1990 A2 band against train speed".into(),
        subtitle: "dip_depth_mm = 1; one line per irregularity, void_length_m".into(),
        x_label: "Train speed (m/s)".into(),
        y_label: "Deck acceleration, EN 1990 A2 band (m/s²)".into(),
        series,
        levels: vec![Level {
            label: "max (EN 1990 A2, A2.4.4.2.1: deck acceleration up to max(30 Hz, 1.5 n0, n3), ballasted track; \
                    the limit of a ballasted deck, with the ballast's stability as the criterion behind it)"
                .into(),
            y: 3.5,
        }],
        markers: true,
        ..Default::default()
    }
}

/// A mean and a p95 line with the band between them shaded, and a label with an emoji.
fn band_and_glyphs() -> Chart {
    let x: Vec<f64> = vec![20.0, 30.0, 40.0, 50.0, 60.0];
    let line = |label: &str, f: f64| Series {
        label: label.into(),
        x: x.clone(),
        y: x.iter().map(|v| f * (1.0 + v / 40.0)).collect(),
        peak_within: None,
    };
    let mut chart = Chart {
        title: "Car body acceleration against train speed".into(),
        subtitle: "random track, 59 samples per speed".into(),
        x_label: "Train speed (m/s)".into(),
        y_label: "Car body acceleration (m/s²)".into(),
        series: vec![line("german_low, mean", 0.2), line("german_low, p95", 0.3), line("case 🚄 one", 0.1)],
        markers: true,
        ..Default::default()
    };
    vtb::report::chart::shade_mean_to_p95(&mut chart);
    chart
}

fn charts() -> Vec<(&'static str, Chart)> {
    vec![
        ("crowded_history", crowded_history()),
        ("many_lines_long_bound", many_lines_long_bound()),
        ("band_and_glyphs", band_and_glyphs()),
    ]
}

/// The layout's promises.
fn check_layout(name: &str, p: &Placed) {
    for (kind, text, r) in &p.texts {
        assert!(r.inside(&p.canvas), "{name}: {kind:?} `{text}` {r:?} leaves the canvas");
        if *kind == TextKind::PeakLabel {
            assert!(r.inside(&p.plot), "{name}: peak label `{text}` {r:?} outside the plot {:?}", p.plot);
        }
    }
    for (i, (ka, ta, a)) in p.texts.iter().enumerate() {
        for (kb, tb, b) in &p.texts[i + 1..] {
            assert!(!a.intersects(b), "{name}: {ka:?} `{ta}` {a:?} overlaps {kb:?} `{tb}` {b:?}");
        }
    }
}

/// Whether a pixel is ink (not the white background, nor the light grid).
fn ink(px: &image::Rgb<u8>) -> bool {
    px.0.iter().any(|&c| c < 200)
}

/// What the picture shows: a blank edge, and the legend's ink inside its entries.
fn check_image(name: &str, png: &[u8], p: &Placed) {
    let img = image::load_from_memory(png).unwrap().to_rgb8();
    let (w, h) = img.dimensions();
    assert_eq!((w, h), (render::WIDTH_PX, render::HEIGHT_PX));
    // Nothing is cut by the image's edge: a 3 px frame is blank.
    for y in 0..h {
        for x in 0..w {
            if x < 3 || y < 3 || x >= w - 3 || y >= h - 3 {
                assert!(!ink(img.get_pixel(x, y)), "{name}: ink at the edge ({x}, {y})");
            }
        }
    }
    // Below the plot is the legend: every dark pixel there belongs to an entry (its line
    // sample left of its text, on the same row).
    let legend: Vec<&Rect> = p.texts.iter().filter(|(k, _, _)| *k == TextKind::Legend).map(|(_, _, r)| r).collect();
    let top = legend.iter().map(|r| r.y0).min().unwrap_or(h as i32);
    let mut ink_in_legend = 0;
    for y in top.max(0) as u32..h {
        for x in 0..w {
            if !ink(img.get_pixel(x, y)) {
                continue;
            }
            ink_in_legend += 1;
            let (xi, yi) = (x as i32, y as i32);
            let owned = legend.iter().any(|r| xi >= r.x0 - 40 && xi < r.x1 + 1 && yi >= r.y0 - 1 && yi < r.y1 + 1);
            assert!(owned, "{name}: ink at ({x}, {y}) in the legend band belongs to no entry");
        }
    }
    assert!(ink_in_legend > 100, "{name}: the legend is drawn");
    // Each text has ink inside its box: it is drawn where the layout says.
    for (kind, text, r) in &p.texts {
        let dark = (r.y0.max(0)..r.y1.min(h as i32))
            .flat_map(|y| (r.x0.max(0)..r.x1.min(w as i32)).map(move |x| (x, y)))
            .filter(|&(x, y)| ink(img.get_pixel(x as u32, y as u32)))
            .count();
        assert!(dark > 10, "{name}: {kind:?} `{text}` has no ink in {r:?}");
    }
}

fn reference(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/charts").join(format!("{name}.png"))
}

/// The share of pixels that differ between two PNGs of one size.
fn differing_share(a: &[u8], b: &[u8]) -> f64 {
    let (a, b) = (image::load_from_memory(a).unwrap().to_rgb8(), image::load_from_memory(b).unwrap().to_rgb8());
    assert_eq!(a.dimensions(), b.dimensions());
    let differ = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    differ as f64 / (a.width() * a.height()) as f64
}

#[test]
fn every_chart_kind_keeps_its_texts_apart_and_on_the_canvas() {
    let bless = std::env::var_os("VTB_BLESS_CHARTS").is_some();
    for (name, chart) in charts() {
        let (png, placed) = render::png_placed(&chart).unwrap();
        check_layout(name, &placed);
        check_image(name, &png, &placed);
        let path = reference(name);
        if bless {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &png).unwrap();
            continue;
        }
        let want =
            std::fs::read(&path).unwrap_or_else(|_| panic!("{}: no reference; bless it (module doc)", path.display()));
        let share = differing_share(&png, &want);
        assert!(share <= 0.002, "{name}: {:.2} % of the pixels differ from {}", 100.0 * share, path.display());
    }
}

#[test]
fn peak_labels_of_equal_peaks_do_not_overprint() {
    let (_, placed) = render::png_placed(&crowded_history()).unwrap();
    let labels: Vec<&(TextKind, String, Rect)> =
        placed.texts.iter().filter(|(k, _, _)| *k == TextKind::PeakLabel).collect();
    // Two marks (max and min) per series.
    assert_eq!(labels.len(), 8);
    assert!(labels.iter().any(|(_, t, _)| t.starts_with("185.") && t.ends_with(" kN at 1.265 s")), "{labels:?}");
}

#[test]
fn a_bound_keeps_its_value_when_its_clause_is_cut() {
    let (_, placed) = render::png_placed(&many_lines_long_bound()).unwrap();
    let level = placed.texts.iter().find(|(_, t, _)| t.starts_with("max = ")).expect("the bound's entry");
    assert!(level.1.starts_with("max = 3.500 (EN 1990 A2"), "{}", level.1);
    assert!(level.1.ends_with('…'), "the clause is cut, visibly: {}", level.1);
    // The ten lines and the bound all have entries.
    assert_eq!(placed.texts.iter().filter(|(k, _, _)| *k == TextKind::Legend).count(), 11);
}

#[test]
fn a_glyph_the_font_lacks_is_shown_as_a_question_mark() {
    assert_eq!(render::drawable("case 🚄 one"), "case ? one");
    assert_eq!(
        render::drawable("Deck acceleration (m/s²), φ'dyn, ΔQ/Q₀ …"),
        "Deck acceleration (m/s²), φ'dyn, ΔQ/Q₀ …"
    );
    let (_, placed) = render::png_placed(&band_and_glyphs()).unwrap();
    assert!(placed.texts.iter().any(|(_, t, _)| t == "case ? one"));
}
