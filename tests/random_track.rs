//! Random track profiles from the standard spectra (`irregularities.random`).

use rustfft::{FftPlanner, num_complex::Complex};
use std::f64::consts::PI;
use vtb::model::preset::{IrregularityKind, paper_case};
use vtb::model::random_track::{NamedSpectrum, RandomIrregularity, RandomProfile, Spectrum};
use vtb::{SimulationOptions, simulate};

const ALL: [NamedSpectrum; 9] = [
    NamedSpectrum::FraClass1,
    NamedSpectrum::FraClass2,
    NamedSpectrum::FraClass3,
    NamedSpectrum::FraClass4,
    NamedSpectrum::FraClass5,
    NamedSpectrum::FraClass6,
    NamedSpectrum::GermanLow,
    NamedSpectrum::GermanHigh,
    NamedSpectrum::ChinaBallastless,
];

fn random(spectrum: NamedSpectrum, sample: u64) -> RandomIrregularity {
    RandomIrregularity { spectrum: Spectrum::Named(spectrum), wavelength_m: None, seed: 11, sample, ramp_m: 10.0 }
}

/// ∫ S_f df over [a, b] (1/m), by the midpoint rule on 20,000 log-spaced intervals.
fn integral(spectrum: &Spectrum, a: f64, b: f64) -> f64 {
    let n = 20_000;
    let r = (b / a).ln() / n as f64;
    (0..n)
        .map(|i| {
            let (f0, f1) = (a * (r * i as f64).exp(), a * (r * (i + 1) as f64).exp());
            spectrum.psd_per_cycle(0.5 * (f0 + f1)) * (f1 - f0)
        })
        .sum()
}

/// Welch's one-sided PSD (m² per 1/m) of `x` sampled at `dx`: Hann segments of `seg`
/// points, half overlapping; `(frequency step, PSD per bin)`.
fn welch(x: &[f64], dx: f64, seg: usize, acc: &mut [f64], count: &mut usize) {
    let window: Vec<f64> = (0..seg).map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / seg as f64).cos())).collect();
    let u: f64 = window.iter().map(|w| w * w).sum::<f64>();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(seg);
    let mut start = 0;
    while start + seg <= x.len() {
        let mut buf: Vec<Complex<f64>> = (0..seg).map(|i| Complex::new(x[start + i] * window[i], 0.0)).collect();
        fft.process(&mut buf);
        for (k, a) in acc.iter_mut().enumerate() {
            let scale = if k == 0 { 1.0 } else { 2.0 };
            *a += scale * buf[k].norm_sqr() * dx / u;
        }
        *count += 1;
        start += seg / 2;
    }
}

/// TEST GOAL: the PSD round trip. For every built-in spectrum, Welch's PSD of 2 samples
/// of 16,384 m each (dx = 0.125 m, 4,096 m Hann segments, 14 segments: at least 20 bins
/// x 14 segments in the lowest octave, a statistical scatter of a few percent) puts the
/// power of every octave of the spectrum's default band (1-120 m; 2-200 m for TB/T 3352)
/// within ±10 % of ∫S over that octave; the profile's variance is ∫S over the band
/// within 3 %.
#[test]
fn every_spectrum_survives_the_psd_round_trip() {
    let (dx, len, seg) = (0.125, 131_072, 32_768);
    let df = 1.0 / (seg as f64 * dx);
    for spectrum in ALL {
        let mut acc = vec![0.0; seg / 2];
        let (mut count, mut mean_square) = (0, 0.0);
        for sample in 0..2 {
            let (x, _) = RandomProfile::new(&random(spectrum, sample)).sample_grid(0.0, dx, len);
            mean_square += x.iter().map(|v| v * v).sum::<f64>() / len as f64 / 2.0;
            welch(&x, dx, seg, &mut acc, &mut count);
        }
        let s = Spectrum::Named(spectrum);
        let [short, long] = s.default_band_m();
        let (f_min, f_max) = (1.0 / long, 1.0 / short);
        let variance = integral(&s, f_min, f_max);
        let rel = (mean_square / variance - 1.0).abs();
        assert!(rel < 0.03, "{spectrum:?}: variance {mean_square:.4e} vs ∫S {variance:.4e} ({:.1} %)", 100.0 * rel);
        let mut lo = f_min;
        while lo < f_max * 0.999 {
            let hi = (2.0 * lo).min(f_max);
            let estimate: f64 = (0..seg / 2)
                .filter(|&k| (k as f64 * df) >= lo && (k as f64 * df) < hi)
                .map(|k| acc[k] / count as f64 * df)
                .sum();
            let target = integral(&s, lo, hi);
            let rel = estimate / target - 1.0;
            assert!(
                rel.abs() < 0.10,
                "{spectrum:?}, octave {lo:.4}-{hi:.4} 1/m: {estimate:.4e} vs {target:.4e} ({:+.1} %)",
                100.0 * rel
            );
            lo = hi;
        }
    }
}

/// TEST GOAL: two samples of the same spectrum are uncorrelated: over 20 km the
/// correlation coefficient of their profiles is within ±0.1 (over 1 km the statistical
/// spread alone is about 0.15).
#[test]
fn different_samples_are_uncorrelated() {
    let (dx, len) = (0.25, 80_000);
    for pair in [(0, 1), (2, 3), (10, 40)] {
        let (a, _) = RandomProfile::new(&random(NamedSpectrum::GermanLow, pair.0)).sample_grid(0.0, dx, len);
        let (b, _) = RandomProfile::new(&random(NamedSpectrum::GermanLow, pair.1)).sample_grid(0.0, dx, len);
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let (ma, mb) = (mean(&a), mean(&b));
        let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - ma) * (y - mb)).sum();
        let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
        let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
        let rho = cov / (va * vb).sqrt();
        assert!(rho.abs() < 0.1, "samples {pair:?}: correlation {rho:.3} over 20 km");
    }
}

/// TEST GOAL: a case on random track runs, is the same run after run and whatever the
/// speed puts under the wheels the same profile (common random numbers along a speed
/// axis), and German high disturbance shakes the car body more than a smooth track.
#[test]
fn a_case_on_random_track() {
    let mut case = paper_case(IrregularityKind::SMOOTH);
    case.run.time_step_s = 0.001;
    let smooth = simulate(&case, &SimulationOptions::default()).unwrap().peaks;
    case.irregularities.random = Some(random(NamedSpectrum::GermanHigh, 3));
    let a = simulate(&case, &SimulationOptions::default()).unwrap().peaks;
    let b = simulate(&case, &SimulationOptions::default()).unwrap().peaks;
    assert_eq!(format!("{a:?}"), format!("{b:?}"), "the same run twice");
    assert!(
        a.car_body_acc_ms2() > 2.0 * smooth.car_body_acc_ms2(),
        "{} vs {}",
        a.car_body_acc_ms2(),
        smooth.car_body_acc_ms2()
    );
    let at = |v: f64| {
        let mut c = case.clone();
        c.run.speed_m_per_s = v;
        let start = c.front_wheel_travel_m(20.0).0;
        vtb::solve::track_profile::TrackProfile::new(
            &c.irregularities,
            c.layout.track_length_m(),
            start,
            c.run.element_length_m,
        )
        .random_at(70.0)
    };
    assert_eq!(at(20.0), at(80.0));
}
