//! `vtb profile`: the vertical profile a case runs on, and its random part's spectrum.

use super::{EXIT_OK, load};
use crate::model::random_track::RandomProfile;
use crate::report::atomic::with_suffix;
use crate::report::chart::render::{Chart, PeakMark, Series, write_chart};
use crate::report::table::parquet;
use crate::report::target::Target;
use crate::solve::track_profile::TrackProfile;
use anyhow::{Result, bail};
use std::path::Path;
use std::process::ExitCode;

/// Length of the stretch of the same sample its PSD is estimated from (m), and the Welch
/// segment (m): long enough for 30 segments at the longest default wavelength (120 m).
const ESTIMATE_LENGTH_M: f64 = 16_384.0;
const SEGMENT_M: f64 = 1024.0;

pub(super) fn profile_command(path: &Path, which: &str, out: &Path) -> Result<ExitCode> {
    let study = load(path, false)?;
    let Some(c) = study.cases.iter().find(|c| c.name() == which || c.index.to_string() == which) else {
        let names: Vec<String> = study.cases.iter().map(|c| c.name()).collect();
        let hint = crate::study::source::did_you_mean(which, names.iter().map(String::as_str));
        bail!("{}: no case `{which}`{hint}", path.display());
    };
    let model = c.model().map_err(anyhow::Error::msg)?;
    let case = model.case();
    let wheelbase_m = crate::multibody::RigidVehicle::from_case(case).wheelbase_m();
    let (start, _) = case.front_wheel_travel_m(wheelbase_m);
    let h = case.run.element_length_m;
    let length = case.layout.track_length_m();
    let profile = TrackProfile::new(&case.irregularities, length, start, h);
    let dx = h / 4.0;
    let n = (length / dx).floor() as usize + 1;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
    let r: Vec<f64> = x.iter().map(|&x| profile.at(x).value).collect();
    let base = out.with_extension("");
    let psd_base = base.with_file_name(format!("{}_psd", file_stem(&base)));
    // Every file checked before any is written: in a folder that exists (vtb makes none
    // for --out), never the study file, never a FIFO or a device.
    let mut files = vec![with_suffix(&base, "csv"), with_suffix(&base, "parquet")];
    if case.irregularities.random.is_some() {
        files.extend([with_suffix(&psd_base, "png"), with_suffix(&psd_base, "svg")]);
    }
    for f in &files {
        Target::check_file(f, "--out", &[(path.to_path_buf(), "the study file")]).map_err(anyhow::Error::msg)?;
    }
    parquet::write_histories(&base, &[("x_m".into(), &x), ("irregularity_m".into(), &r)])?;
    eprintln!("case {}: {n} points, dx = {dx} m -> {}.csv, .parquet", c.name(), base.display());
    if let Some(random) = &case.irregularities.random {
        let chart = psd_chart(random, &c.name());
        let [png, svg] = write_chart(&psd_base, &chart)?;
        eprintln!("chart {} and {}", png.display(), svg.display());
    }
    Ok(ExitCode::from(EXIT_OK))
}

fn file_stem(p: &Path) -> String {
    p.file_name().map_or("profile".into(), |s| s.to_string_lossy().into_owned())
}

/// The target PSD and the Welch estimate of the same sample over a long stretch, on
/// log-log axes (log10 of f and of S).
fn psd_chart(r: &crate::model::random_track::RandomIrregularity, case: &str) -> Chart {
    let [short, long] = r.band_m();
    let dx = short / 8.0;
    let n = (ESTIMATE_LENGTH_M / dx) as usize;
    let (values, _) = RandomProfile::new(r).sample_grid(0.0, dx, n);
    let (df, psd) = crate::signal::welch_psd(&values, dx, (SEGMENT_M / dx) as usize);
    let (f_min, f_max) = (1.0 / long, 1.0 / short);
    let (mut xe, mut ye) = (vec![], vec![]);
    for (k, &p) in psd.iter().enumerate() {
        let f = k as f64 * df;
        if f >= f_min && f <= f_max && p > 0.0 {
            xe.push(f.log10());
            ye.push(p.log10());
        }
    }
    let xt: Vec<f64> = (0..=200).map(|i| f_min * (f_max / f_min).powf(i as f64 / 200.0)).collect();
    let yt: Vec<f64> = xt.iter().map(|&f| r.spectrum.psd_per_cycle(f).max(1e-300).log10()).collect();
    Chart {
        subtitle: String::new(),
        title: format!("Random profile of case {case}: PSD, sample {} (seed {})", r.sample, r.seed),
        x_label: "log10 of the spatial frequency (1/m)".into(),
        y_label: "log10 of the one-sided PSD (m² per 1/m)".into(),
        series: vec![
            Series {
                label: "target spectrum".into(),
                x: xt.iter().map(|f| f.log10()).collect(),
                y: yt,
                peak_within: None,
            },
            Series {
                label: format!("Welch estimate, {ESTIMATE_LENGTH_M} m of this sample"),
                x: xe,
                y: ye,
                peak_within: None,
            },
        ],
        levels: vec![],
        peak: PeakMark::None,
        y_unit: String::new(),
        x_unit: String::new(),
        markers: false,
        bands: vec![],
    }
}
