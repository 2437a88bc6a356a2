//! Random vertical track irregularity: the standard spectra and seeded samples of them.
//!
//! A sample is a sum of harmonics with random phases over the wavelength band
//! `[λ_min, λ_max]`, in spatial frequency `f = 1/λ` (cycles/m):
//! ```text
//! r(x) = Σ_k A_k cos(2π f_k x + φ_k),     A_k = √(2 S_f(f_k) Δf),     Δf = (f_max - f_min) / N
//! f_k = f_min + (k + u_k) Δf,  u_k, φ_k/2π uniform in [0, 1)        k = 0 .. N-1
//! ```
//! `S_f` is the one-sided PSD per cycles/m, so the variance of every sample is
//! `Σ A_k²/2 = Σ S_f(f_k) Δf ≈ ∫ S_f df` over the band. The frequencies are jittered
//! inside their bins (`u_k`), so a sample does not repeat every `1/Δf` and two samples
//! decorrelate over lengths `L >> 1/Δf`.
//!
//! The random numbers are ChaCha8's keystream keyed by the seed, stream = the sample
//! number: sample k is the same on any machine, in any order, and never depends on the
//! samples before it (a counter-based generator: D. J. Bernstein, "ChaCha, a variant of
//! Salsa20", 2008).
//!
//! # Spectra (vertical profile), all converted to m² per (rad/m) of Ω = 2π f
//! - FRA classes 1-6 (US Federal Railroad Administration, as given by A. Hamid and T.-L.
//!   Yang, "Analytical description of track-geometry variations", Transp. Res. Rec. 838
//!   (1981), and used by TTB-2D and STEM): `S(Ω) = k A_v Ω_c² / (Ω² (Ω² + Ω_c²))`,
//!   k = 0.25, Ω_c = 0.8245 rad/m, A_v = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339
//!   cm²·rad/m for classes 1-6; S in cm²/(rad/m), so both A_v and S carry 1e-4 to SI.
//!   Checked against `DanielCanteroNTNU/TTB-2D A04_Options.m` (the same A_v and Ω_c).
//! - German low and high disturbance (the spectra of the German high-speed lines, as
//!   used by W. Zhai, *Vehicle-Track Coupled Dynamics* (2020), chapter 3):
//!   `S(Ω) = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))`, Ω_c = 0.8246, Ω_r = 0.0206 rad/m,
//!   A_v = 4.032e-7 (low) and 1.080e-6 (high) m²·rad/m. Ω_r, the small one, sits with the
//!   first factor: at long wavelengths the spectrum levels off instead of growing as 1/Ω².
//!   The form, Ω_c, Ω_r and the low-disturbance A_v checked against TTB-2D
//!   (`A04_Options.m`, which cites Guo, Xia, De Roeck and Liu, Comput. Struct. 112-113
//!   (2012) 205-216); the high-disturbance A_v against public Python and MATLAB codes
//!   that give 10.80e-7 beside 4.032e-7 in the same form (their authors do not cite a
//!   source; one of them names the two "high" and "low" disturbance as here).
//! - Chinese high-speed ballastless track, TB/T 3352-2014, vertical profile:
//!   `S(f) = A / f^n` mm²/(1/m) piecewise, breaks at f = 0.005, 0.0187, 0.0474, 0.1533,
//!   0.5 1/m, (A, n) = (1.0544e-5, 3.3891), (3.5588e-3, 1.9271), (1.9784e-2, 1.3643),
//!   (3.9488e-4, 3.4516). Converted by `S(Ω) = S(f) 1e-6 / 2π`. Every coefficient, the
//!   unit and which (A, n) belongs to which interval agree with two public codes (a
//!   MATLAB `PowerSpectrum_ChineseHighSpeed` and a Python port of it); the standard's own
//!   table was not at hand. The segments meet at the breaks within the coefficients'
//!   rounding (unit test below), which supports the pairing.
//! - A table of (Ω in rad/m, S in m²/(rad/m)) points, interpolated log-log, zero outside.

use crate::model::error::{ModelError, ParamPath, require_positive};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A random profile of a case: which spectrum, which band, which sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomIrregularity {
    pub spectrum: Spectrum,
    /// `[λ_min, λ_max]` (m), 0 < λ_min < λ_max; default [`Spectrum::default_band_m`].
    #[serde(default)]
    pub wavelength_m: Option<[f64; 2]>,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub sample: u64,
    /// Length of the raised-cosine ramp from a level track to the full profile (m), > 0,
    /// starting at the train's front wheel at `t = 0`; behind it the track is level, so
    /// the train starts from the static equilibrium on a smooth track.
    #[serde(default = "default_ramp")]
    pub ramp_m: f64,
}

impl RandomIrregularity {
    /// The wavelength band used (m).
    pub fn band_m(&self) -> [f64; 2] {
        self.wavelength_m.unwrap_or_else(|| self.spectrum.default_band_m())
    }
}

fn default_ramp() -> f64 {
    DEFAULT_RAMP_M
}

/// The default ramp (m).
pub const DEFAULT_RAMP_M: f64 = 10.0;

/// Harmonics of a sample.
pub const HARMONICS: usize = 1000;

/// A vertical-profile PSD.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Spectrum {
    Named(NamedSpectrum),
    Table {
        /// `[[Ω rad/m, S m²/(rad/m)], ...]`, Ω increasing, S > 0.
        table: Vec<[f64; 2]>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NamedSpectrum {
    #[serde(rename = "fra_class_1", alias = "fra_class1")]
    FraClass1,
    #[serde(rename = "fra_class_2", alias = "fra_class2")]
    FraClass2,
    #[serde(rename = "fra_class_3", alias = "fra_class3")]
    FraClass3,
    #[serde(rename = "fra_class_4", alias = "fra_class4")]
    FraClass4,
    #[serde(rename = "fra_class_5", alias = "fra_class5")]
    FraClass5,
    #[serde(rename = "fra_class_6", alias = "fra_class6")]
    FraClass6,
    GermanLow,
    GermanHigh,
    ChinaBallastless,
}

/// FRA A_v of classes 1-6 (cm²·rad/m).
const FRA_AV_CM2: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
/// TB/T 3352-2014 vertical profile: breaks (1/m) and (A, n) of each segment.
const CHINA_BREAKS: [f64; 5] = [0.005, 0.0187, 0.0474, 0.1533, 0.5];
const CHINA_SEGMENTS: [(f64, f64); 4] =
    [(1.0544e-5, 3.3891), (3.5588e-3, 1.9271), (1.9784e-2, 1.3643), (3.9488e-4, 3.4516)];

impl Spectrum {
    /// The band a sample covers unless the study says otherwise (m): 1 to 120 m for the
    /// FRA and German spectra and a table (the wavelengths that move a rail vehicle and a
    /// bridge; TTB-2D takes 1.524-304.8 m for FRA), 2 to 200 m for TB/T 3352, the range the
    /// standard defines (0.005-0.5 1/m).
    pub fn default_band_m(&self) -> [f64; 2] {
        match self {
            Spectrum::Named(NamedSpectrum::ChinaBallastless) => [2.0, 200.0],
            _ => [1.0, 120.0],
        }
    }

    /// One-sided PSD at Ω (rad/m), in m² per (rad/m).
    pub fn psd_per_rad(&self, omega: f64) -> f64 {
        match self {
            Spectrum::Named(n) => n.psd_per_rad(omega),
            Spectrum::Table { table } => table_psd(table, omega),
        }
    }

    /// One-sided PSD at f (1/m), in m² per (1/m): `S_f = 2π S_Ω(2π f)`.
    pub fn psd_per_cycle(&self, f: f64) -> f64 {
        2.0 * PI * self.psd_per_rad(2.0 * PI * f)
    }
}

impl NamedSpectrum {
    pub fn psd_per_rad(self, omega: f64) -> f64 {
        let o2 = omega * omega;
        match self {
            NamedSpectrum::GermanLow | NamedSpectrum::GermanHigh => {
                let av = if self == NamedSpectrum::GermanLow { 4.032e-7 } else { 1.080e-6 };
                let (oc, or) = (0.8246f64, 0.0206f64);
                av * oc * oc / ((o2 + or * or) * (o2 + oc * oc))
            }
            NamedSpectrum::ChinaBallastless => {
                let f = omega / (2.0 * PI);
                if !(CHINA_BREAKS[0]..=CHINA_BREAKS[4]).contains(&f) {
                    return 0.0;
                }
                let seg = CHINA_BREAKS[1..].iter().position(|&b| f <= b).unwrap_or(3);
                let (a, n) = CHINA_SEGMENTS[seg];
                a / f.powf(n) * 1e-6 / (2.0 * PI)
            }
            fra => {
                let class = fra as usize; // FraClass1 = 0 .. FraClass6 = 5
                let (k, oc) = (0.25, 0.8245f64);
                let av_m2 = FRA_AV_CM2[class] * 1e-4;
                k * av_m2 * oc * oc / (o2 * (o2 + oc * oc))
            }
        }
    }
}

/// Log-log interpolation in a table of (Ω, S); zero outside it.
fn table_psd(table: &[[f64; 2]], omega: f64) -> f64 {
    let i = table.partition_point(|p| p[0] <= omega);
    if i == 0 || i == table.len() {
        return if table.last().is_some_and(|p| p[0] == omega) { table[table.len() - 1][1] } else { 0.0 };
    }
    let ([x0, y0], [x1, y1]) = (table[i - 1], table[i]);
    let t = (omega.ln() - x0.ln()) / (x1.ln() - x0.ln());
    (y0.ln() + t * (y1.ln() - y0.ln())).exp()
}

/// One sample: its harmonics.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomProfile {
    /// Circular wavenumbers Ω_k = 2π f_k (rad/m), amplitudes (m), phases (rad).
    pub wavenumbers: Vec<f64>,
    pub amplitudes_m: Vec<f64>,
    pub phases: Vec<f64>,
}

impl RandomProfile {
    /// The sample of `r` (module docs).
    pub fn new(r: &RandomIrregularity) -> Self {
        use chacha20::ChaCha8Rng;
        use rand_core::{Rng, SeedableRng};
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&r.seed.to_le_bytes());
        let mut rng = ChaCha8Rng::from_seed(key);
        rng.set_stream(r.sample);
        let mut uniform = || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let band = r.band_m();
        let (f_min, f_max) = (1.0 / band[1], 1.0 / band[0]);
        let df = (f_max - f_min) / HARMONICS as f64;
        let (mut wavenumbers, mut amplitudes_m, mut phases) = (vec![], vec![], vec![]);
        for k in 0..HARMONICS {
            let f = f_min + (k as f64 + uniform()) * df;
            let phase = 2.0 * PI * uniform();
            wavenumbers.push(2.0 * PI * f);
            amplitudes_m.push((2.0 * r.spectrum.psd_per_cycle(f) * df).sqrt());
            phases.push(phase);
        }
        Self { wavenumbers, amplitudes_m, phases }
    }

    /// Values and slopes at `x0 + i dx`, `i = 0 .. n`, by rotating each harmonic's phasor
    /// from point to point (re-anchored every 256 points against drift).
    pub fn sample_grid(&self, x0: f64, dx: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let (mut value, mut slope) = (vec![0.0; n], vec![0.0; n]);
        for ((&om, &a), &phi) in self.wavenumbers.iter().zip(&self.amplitudes_m).zip(&self.phases) {
            let (step_s, step_c) = (om * dx).sin_cos();
            let (mut s, mut c) = (0.0, 0.0);
            for i in 0..n {
                if i % 256 == 0 {
                    (s, c) = (om * (x0 + i as f64 * dx) + phi).sin_cos();
                }
                value[i] += a * c;
                slope[i] -= a * om * s;
                (s, c) = (s * step_c + c * step_s, c * step_c - s * step_s);
            }
        }
        (value, slope)
    }

    /// The variance of the sample, `Σ A_k² / 2` (m²).
    pub fn variance_m2(&self) -> f64 {
        self.amplitudes_m.iter().map(|a| 0.5 * a * a).sum()
    }
}

impl RandomIrregularity {
    pub(crate) fn validate(&self, at: &ParamPath) -> Result<(), ModelError> {
        let band = at.key("wavelength_m");
        let [short, long] = self.band_m();
        require_positive(band.index(0), short)?;
        if !(long.is_finite() && long > short) {
            return Err(ModelError::invalid(
                band.index(1),
                long,
                format!("finite and longer than the shortest wavelength {short} m"),
            ));
        }
        require_positive(at.key("ramp_m"), self.ramp_m)?;
        if let Spectrum::Table { table } = &self.spectrum {
            let t = at.key("spectrum").key("table");
            if table.len() < 2 {
                return Err(ModelError::inconsistent(t, "needs at least two (wavenumber, psd) points"));
            }
            for (k, p) in table.iter().enumerate() {
                require_positive(t.index(k).index(0), p[0])?;
                require_positive(t.index(k).index(1), p[1])?;
                if k > 0 && p[0] <= table[k - 1][0] {
                    return Err(ModelError::invalid(
                        t.index(k).index(0),
                        p[0],
                        format!("greater than the previous wavenumber {}", table[k - 1][0]),
                    ));
                }
            }
            // The PSD is zero outside the table: a table outside the band is a flat track.
            let (first, last) = (table[0][0], table[table.len() - 1][0]);
            let (lo, hi) = (2.0 * std::f64::consts::PI / long, 2.0 * std::f64::consts::PI / short);
            if last <= lo || first >= hi {
                return Err(ModelError::inconsistent(
                    t,
                    format!(
                        "covers wavenumbers {first}-{last} rad/m, outside the band of the profile, {lo:.4}-{hi:.4} \
                         rad/m (wavelengths {short}-{long} m): the PSD is zero outside its table, so the profile \
                         would be flat; give the table in rad/m over the band, or set wavelength_m"
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(spectrum: NamedSpectrum, seed: u64, sample: u64) -> RandomIrregularity {
        RandomIrregularity {
            spectrum: Spectrum::Named(spectrum),
            wavelength_m: None,
            seed,
            sample,
            ramp_m: DEFAULT_RAMP_M,
        }
    }

    /// The unit slip peers made: FRA class 6 over 1-120 m by hand from the formula,
    /// `σ² = k A_v [(1/Ω₁ - 1/Ω₂) - (atan(Ω₂/Ω_c) - atan(Ω₁/Ω_c)) / Ω_c]` (partial
    /// fractions of S), Ω₁ = 2π/120, Ω₂ = 2π: k A_v = 0.25 x 3.39e-6 m²·rad/m, bracket
    /// 18.940 - 1.3769/0.8245 = 17.27 m/rad, so σ² = 1.464e-5 m² and σ = 3.83 mm:
    /// millimetres, not metres or microns. A sample's variance Σ A²/2 agrees within 1 %.
    #[test]
    fn fra_classes_are_named_as_the_readme_names_them() {
        for (class, k) in [NamedSpectrum::FraClass1, NamedSpectrum::FraClass6].into_iter().zip([1, 6]) {
            let readme: NamedSpectrum = serde_json::from_str(&format!("\"fra_class_{k}\"")).unwrap();
            let older: NamedSpectrum = serde_json::from_str(&format!("\"fra_class{k}\"")).unwrap();
            assert_eq!((readme, older), (class, class));
        }
    }

    #[test]
    fn fra_class_6_is_millimetres() {
        let (o1, o2, oc) = (2.0 * PI / 120.0, 2.0 * PI, 0.8245f64);
        let bracket = (1.0 / o1 - 1.0 / o2) - ((o2 / oc).atan() - (o1 / oc).atan()) / oc;
        let sigma_hand = (0.25 * 0.0339e-4 * bracket).sqrt();
        assert!((sigma_hand - 3.83e-3).abs() < 0.01e-3, "{sigma_hand}");
        let p = RandomProfile::new(&sample(NamedSpectrum::FraClass6, 1, 0));
        let sigma = p.variance_m2().sqrt();
        assert!((sigma / sigma_hand - 1.0).abs() < 0.01, "{sigma} vs {sigma_hand}");
        // S itself in SI: at Ω = Ω_c, k A_v / (2 Ω_c²) = 0.25 x 3.39e-6 / (2 x 0.6798).
        let s = NamedSpectrum::FraClass6.psd_per_rad(oc);
        assert!((s - 0.25 * 0.0339e-4 / (2.0 * oc * oc)).abs() < 1e-18, "{s}");
    }

    /// German spectra: Ω_r is the low corner. At Ω = Ω_r the first factor doubles its
    /// Ω_r² (S = A_v Ω_c² / (2 Ω_r² (Ω_r² + Ω_c²))); far below Ω_r S levels off at
    /// A_v / Ω_r²; the swapped form would give a value 1600 times smaller there.
    #[test]
    fn german_corners_are_where_they_belong() {
        let (oc, or) = (0.8246f64, 0.0206f64);
        let s = NamedSpectrum::GermanLow.psd_per_rad(or);
        assert!((s / (4.032e-7 * oc * oc / (2.0 * or * or * (or * or + oc * oc))) - 1.0).abs() < 1e-12);
        let flat = NamedSpectrum::GermanLow.psd_per_rad(1e-5);
        assert!((flat / (4.032e-7 / (or * or)) - 1.0).abs() < 1e-3, "{flat}");
        assert!(
            NamedSpectrum::GermanHigh.psd_per_rad(0.5) / NamedSpectrum::GermanLow.psd_per_rad(0.5)
                - 1.080e-6 / 4.032e-7
                < 1e-12
        );
    }

    /// TB/T 3352: continuous at its breaks within 3 % (the coefficients' rounding), in SI.
    #[test]
    fn china_spectrum_segments_meet() {
        for &b in &CHINA_BREAKS[1..4] {
            let china = Spectrum::Named(NamedSpectrum::ChinaBallastless);
            let (below, above) = (china.psd_per_cycle(b * (1.0 - 1e-9)), china.psd_per_cycle(b * (1.0 + 1e-9)));
            assert!((below / above - 1.0).abs() < 0.03, "break {b}: {below} vs {above}");
        }
        // S(f = 0.1) = 1.9784e-2 / 0.1^1.3643 mm²/(1/m) = 0.4578 mm²/(1/m) = 4.578e-7 m²/(1/m).
        let s = Spectrum::Named(NamedSpectrum::ChinaBallastless).psd_per_cycle(0.1);
        assert!((s - 1.9784e-2 / 0.1f64.powf(1.3643) * 1e-6).abs() < 1e-15, "{s}");
    }

    /// The same (seed, sample) gives bit-identical harmonics; another sample or seed does
    /// not; sample 5 does not depend on samples 0-4 having been drawn.
    #[test]
    fn samples_are_keyed_not_sequential() {
        let a = RandomProfile::new(&sample(NamedSpectrum::GermanLow, 7, 5));
        let b = RandomProfile::new(&sample(NamedSpectrum::GermanLow, 7, 5));
        assert_eq!(a, b);
        assert_ne!(a.phases, RandomProfile::new(&sample(NamedSpectrum::GermanLow, 7, 4)).phases);
        assert_ne!(a.phases, RandomProfile::new(&sample(NamedSpectrum::GermanLow, 8, 5)).phases);
        // A profile value by the grid equals the direct sum.
        let (v, s) = a.sample_grid(3.0, 0.05, 600);
        let direct = |x: f64| {
            a.wavenumbers
                .iter()
                .zip(&a.amplitudes_m)
                .zip(&a.phases)
                .map(|((o, am), p)| am * (o * x + p).cos())
                .sum::<f64>()
        };
        let slope = |x: f64| {
            a.wavenumbers
                .iter()
                .zip(&a.amplitudes_m)
                .zip(&a.phases)
                .map(|((o, am), p)| -am * o * (o * x + p).sin())
                .sum::<f64>()
        };
        for i in [0, 255, 256, 599] {
            let x = 3.0 + i as f64 * 0.05;
            assert!((v[i] - direct(x)).abs() < 1e-12 && (s[i] - slope(x)).abs() < 1e-11, "{i}");
        }
    }
}
