//! Time histories and charts: the histories `vtb simulate` writes hold the same extremes
//! as the peaks table of the same case; every chart is a real PNG and SVG of the stated
//! size that changes with the data; a long history is thinned for drawing without losing
//! its peak; `vtb run` charts its swept axes and links them from summary.md.
//!
//! TEST GOAL: real processes and files, read back with polars and the `image` decoder.
//! Reference: the peaks table of `vtb run` (itself verified in the analytical tests).

mod common;

use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Output;
use vtb::report::chart::render::{self, Chart, HEIGHT_PX, PeakMark, Series, WIDTH_PX};

const REST: &str = r#"
[[axis]]
name = "irregularity"
values = ["smooth", "dip"]
[[axis]]
name = "speed_ms"
values = [20, 25, 30]
[[bound]]
column = "bridge_acc_ms2"
max = 3.5
clause = "EN 1990 A2"
"#;

fn study_text() -> String {
    common::small_study("plots", REST)
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("plots", name)
}

/// `vtb <args>`, which must pass or fail on its bounds alone.
fn vtb(args: &[&str]) -> Output {
    let o = common::bin::vtb(args);
    assert!(matches!(o.status.code(), Some(0 | 3)), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    o
}

fn frame(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap()).finish().unwrap()
}

fn column(df: &DataFrame, name: &str) -> Vec<f64> {
    df.column(name).unwrap().f64().unwrap().iter().map(|v| v.unwrap_or(f64::NAN)).collect()
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn abs_max(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

/// Width and height of an SVG's root element.
fn svg_size(text: &str) -> (u32, u32) {
    let root = &text[text.find("<svg").expect("an <svg> root")..];
    let attr = |name: &str| -> u32 {
        let at = root.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        root[at..root[at..].find('"').unwrap() + at].parse().unwrap()
    };
    assert!(text.trim_end().ends_with("</svg>"), "a complete SVG");
    (attr("width"), attr("height"))
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png).expect("a PNG that decodes");
    (img.width(), img.height())
}

#[test]
fn histories_hold_the_peaks_of_the_table_and_every_chart_is_drawn() {
    let dir = scratch("histories");
    let study = dir.join("plots.toml");
    std::fs::write(&study, study_text()).unwrap();
    let run = dir.join("run");
    vtb(&["run", study.to_str().unwrap(), "--out", run.to_str().unwrap()]);
    let table = frame(&run.join("peaks.parquet"));
    let hist = dir.join("hist");
    // Cases 1 (smooth, 25 m/s) and 4 (dip, 25 m/s), overlaid.
    vtb(&["simulate", study.to_str().unwrap(), "--case", "1", "--case", "4", "--out", hist.to_str().unwrap()]);

    // Case names hold spaces (`smooth speed_ms=25`); their files have `_` in their place.
    let labels: Vec<String> = table.column("case").unwrap().str().unwrap().iter().map(|v| v.unwrap().into()).collect();
    let names: Vec<String> = labels.iter().map(|l| l.replace(' ', "_")).collect();
    for row in [1usize, 4] {
        let name = &names[row];
        let h = frame(&hist.join(format!("{name}.parquet")));
        let csv = std::fs::read_to_string(hist.join(format!("{name}.csv"))).unwrap();
        assert_eq!(csv.lines().count(), h.height() + 1, "CSV and Parquet hold the same rows");
        let peak = |c: &str| column(&table, c)[row];
        let close = |what: &str, history: f64, table: f64| {
            assert!((history - table).abs() <= 1e-12 * table.abs().max(1e-12), "{what}: {history} vs {table}");
        };
        close("rail disp", max(&column(&h, "rail_disp_m")) * 1e3, peak("rail_disp_mm"));
        close("rail acc", abs_max(&column(&h, "rail_acc_ms2")), peak("rail_acc_ms2"));
        close("bridge disp", max(&column(&h, "bridge_p0_disp_m")) * 1e3, peak("bridge_disp_mm"));
        close("bridge acc", abs_max(&column(&h, "bridge_p0_acc_ms2")), peak("bridge_acc_ms2"));
        close("car body disp", max(&column(&h, "car_body0_disp_m")) * 1e3, peak("car_body_disp_mm"));
        close("car body acc", abs_max(&column(&h, "car_body0_acc_ms2")), peak("car_body_acc_ms2"));
        close("front contact max", max(&column(&h, "contact_wheel0_n")) / 1e3, peak("contact_front_max_kn"));
        close("front contact min", min(&column(&h, "contact_wheel0_n")) / 1e3, peak("contact_front_min_kn"));
        close("rear contact max", max(&column(&h, "contact_wheel3_n")) / 1e3, peak("contact_rear_max_kn"));
        close("rear contact min", min(&column(&h, "contact_wheel3_n")) / 1e3, peak("contact_rear_min_kn"));
        let t = column(&h, "time_s");
        assert!(t.windows(2).all(|w| w[1] > w[0]) && column(&h, "front_wheel_m").windows(2).all(|w| w[1] > w[0]));
    }

    // The paper's Figs. 5-12: eight signals, PNG and SVG, 1000 x 600.
    for signal in [
        "car_body_disp",
        "car_body_acc",
        "rail_disp",
        "rail_acc",
        "bridge_disp",
        "bridge_acc",
        "contact_front",
        "contact_rear",
    ] {
        let png = std::fs::read(hist.join(format!("{signal}.png"))).unwrap();
        assert_eq!(png_size(&png), (WIDTH_PX, HEIGHT_PX), "{signal}.png");
        let svg = std::fs::read_to_string(hist.join(format!("{signal}.svg"))).unwrap();
        assert_eq!(svg_size(&svg), (WIDTH_PX, HEIGHT_PX), "{signal}.svg");
        let texts: Vec<&str> = svg.lines().map(str::trim).collect();
        let legend = |row: usize| texts.iter().any(|t| *t == labels[row]);
        assert!(svg.contains("time [s]") && legend(1) && legend(4), "axis label and legend");
    }
    let contact = std::fs::read_to_string(hist.join("contact_front.svg")).unwrap();
    let front_max = column(&table, "contact_front_max_kn")[4];
    assert!(contact.contains(&format!("{front_max:.3} kN")), "the dip case's peak is marked: {front_max:.3}");

    // Other data, other chart: the smooth case alone draws a different contact chart.
    let alone = dir.join("alone");
    vtb(&["simulate", study.to_str().unwrap(), "--case", "1", "--out", alone.to_str().unwrap()]);
    assert_ne!(
        std::fs::read(alone.join(format!("{}_contact_front.png", names[1]))).unwrap(),
        std::fs::read(hist.join("contact_front.png")).unwrap()
    );
}

#[test]
fn run_charts_its_swept_axis_and_plot_draws_bounds() {
    let dir = scratch("run");
    let study = dir.join("plots.toml");
    std::fs::write(&study, study_text()).unwrap();
    let out = dir.join("out");
    vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("## Charts"), "{summary}");
    let linked: Vec<&str> = summary
        .lines()
        .filter_map(|l| l.strip_prefix("!["))
        .filter_map(|l| l.split("](").nth(1)?.strip_suffix(')'))
        .collect();
    assert!(linked.contains(&"plots/bridge_acc_ms2_vs_speed_ms.svg"), "{linked:?}");
    for rel in &linked {
        let svg = std::fs::read_to_string(out.join(rel)).unwrap();
        assert_eq!(svg_size(&svg), (WIDTH_PX, HEIGHT_PX), "{rel}");
        assert!(out.join(rel).with_extension("png").exists(), "{rel} has its PNG");
    }
    let bridge = std::fs::read_to_string(out.join("plots/bridge_acc_ms2_vs_speed_ms.svg")).unwrap();
    let texts: Vec<&str> = bridge.lines().map(str::trim).collect();
    assert!(texts.contains(&"smooth") && texts.contains(&"dip"), "one line per group");
    assert!(bridge.contains("max = 3.500 (EN 1990 A2)"), "the bound is drawn, its value first");
    assert!(bridge.contains("Bridge deck acceleration against train speed"), "a title in words");
    assert!(
        bridge.contains("Train speed (m/s)") && bridge.contains("Bridge deck acceleration (m/s²)"),
        "axes with units"
    );

    // vtb plot: the same chart from the table, bounds from the manifest.
    let base = dir.join("resonance");
    let o = vtb(&[
        "plot",
        out.join("peaks.parquet").to_str().unwrap(),
        "--x",
        "speed_ms",
        "--y",
        "bridge_acc_ms2",
        "--by",
        "irregularity",
        "--out",
        base.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("2 lines"));
    assert_eq!(std::fs::read_to_string(base.with_extension("svg")).unwrap(), bridge);
    assert_eq!(png_size(&std::fs::read(base.with_extension("png")).unwrap()), (WIDTH_PX, HEIGHT_PX));

    // Without --by: grouped by the other parameters that vary (here irregularity), written
    // beside the run's charts, not over them; a second time only with --force.
    let table = out.join("peaks.parquet");
    let plot = |extra: &[&str]| {
        let mut args = vec!["plot", table.to_str().unwrap(), "--x", "speed_ms", "--y", "bridge_acc_ms2"];
        args.extend_from_slice(extra);
        common::bin::command().args(&args).output().unwrap()
    };
    let o = plot(&[]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("2 lines"), "{}", String::from_utf8_lossy(&o.stderr));
    let custom = out.join("plots/custom/bridge_acc_ms2_vs_speed_ms_by_irregularity.svg");
    assert_eq!(std::fs::read_to_string(&custom).unwrap(), bridge, "the run's chart, drawn again");
    let again = plot(&[]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("exists: give --force"));
    assert_eq!(plot(&["--force"]).status.code(), Some(0));
    // --by the --x column would make every point a line: refused.
    let same = plot(&["--by", "speed_ms"]);
    assert_eq!(same.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&same.stderr).contains("is the --x column"));
}

#[test]
fn a_long_history_is_thinned_for_drawing_and_keeps_its_peak() {
    // 400,001 samples (a fine time step) with a one-sample spike.
    let n = 400_001;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-5).collect();
    let mut y: Vec<f64> = x.iter().map(|t| (25.0 * t).sin()).collect();
    y[271_828] = 9.25;
    let chart = Chart {
        title: "long".into(),
        x_label: "time [s]".into(),
        y_label: "y".into(),
        series: vec![Series { label: "fine".into(), x: x.clone(), y: y.clone(), peak_within: None }],
        levels: vec![],
        peak: PeakMark::Max,
        y_unit: "mm".into(),
        x_unit: "s".into(),
        markers: false,
        ..Default::default()
    };
    let svg = render::svg(&chart).unwrap();
    assert!(svg.contains("9.250 mm at 2.718 s"), "the spike is marked");
    // The data line is the polyline with the most points (the others are axes and ticks).
    let line_points = |p: &str| -> Vec<f64> {
        p.split("points=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .map(|r| r.split_whitespace().map(|xy| xy.split(',').nth(1).unwrap().parse().unwrap()).collect())
            .unwrap_or_default()
    };
    let ys = svg.split("<polyline").skip(1).map(line_points).max_by_key(|v| v.len()).unwrap();
    assert!(ys.len() <= render::MAX_POINTS + 2, "{} points drawn", ys.len());
    // The spike reaches the top of the plotted data: its pixel row is the smallest y.
    let top = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let (dx, dy) = render::decimate(&x, &y, render::MAX_POINTS);
    assert_eq!(max(&dy), 9.25);
    assert_eq!(dx.len(), ys.len());
    assert_eq!(ys.iter().position(|&v| v == top), dy.iter().position(|&v| v == 9.25));
    // Other data, other picture.
    let mut other = chart.clone();
    other.series[0].y[271_828] = 8.0;
    assert_ne!(render::png(&other).unwrap(), render::png(&chart).unwrap());
}

#[test]
fn many_combinations_are_split_into_charts_per_value() {
    // 3 speeds x 2 dip depths x 6 dip lengths: 12 lines would repeat colours, so one
    // chart per depth (6 lines each); the constant `irregularity` is in no legend.
    let dir = scratch("facets");
    let study = dir.join("facets.toml");
    let rest = r#"
[[axis]]
name = "irregularity"
values = ["dip"]
[[axis]]
name = "dip_depth_mm"
values = [0.5, 1]
[[axis]]
name = "dip_length_m"
values = [0.5, 1, 1.5, 2, 2.5, 3]
[[axis]]
name = "speed_ms"
values = [20, 25, 30]
"#;
    std::fs::write(&study, common::small_study("facets", rest)).unwrap();
    let out = dir.join("out");
    vtb(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    for depth in ["0.5", "1"] {
        let rel = format!("plots/bridge_acc_ms2_vs_speed_ms_dip_depth_mm_{depth}.svg");
        assert!(summary.contains(&rel), "{rel} linked");
        let svg = std::fs::read_to_string(out.join(&rel)).unwrap();
        assert!(svg.contains(&format!("dip_depth_mm = {depth}")), "the subtitle names the part");
        assert!(svg.contains("dip_length_m=2.5") && !svg.contains("irregularity"), "legend of {rel}");
        assert!(common::with_suffix_exists(&out.join(&rel)), "{rel} has its PNG");
    }
}

#[test]
fn a_band_is_shaded_between_its_two_series() {
    // The mean and p95 of random samples: the band's outline runs along the upper series
    // and back along the lower one, filled translucent.
    let line = |label: &str, y: [f64; 3]| Series {
        label: label.into(),
        x: vec![20.0, 30.0, 40.0],
        y: y.to_vec(),
        peak_within: None,
    };
    let mut chart = Chart {
        title: "bands".into(),
        x_label: "speed [m/s]".into(),
        y_label: "acceleration [m/s²]".into(),
        series: vec![line("mean", [1.0, 2.0, 1.5]), line("p95", [1.5, 3.0, 2.0])],
        levels: vec![],
        peak: PeakMark::None,
        y_unit: String::new(),
        x_unit: String::new(),
        markers: true,
        ..Default::default()
    };
    let without = render::svg(&chart).unwrap();
    vtb::report::chart::shade_mean_to_p95(&mut chart);
    assert_eq!(chart.bands.len(), 1);
    let with = render::svg(&chart).unwrap();
    assert!(!without.contains("<polygon") && with.contains("<polygon"), "one filled outline more");
    let polygon = with.split("<polygon").nth(1).unwrap();
    assert_eq!(polygon.split("points=\"").nth(1).unwrap().split('"').next().unwrap().split_whitespace().count(), 6);
    assert!(polygon.contains("opacity"), "translucent: the lines stay visible");
}
