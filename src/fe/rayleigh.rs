//! Rayleigh damping `C = α M + β K` from one damping ratio on two modes.
//!
//! ```text
//! ζ_n = α / (2 ω_n) + β ω_n / 2,  ζ_1 = ζ_2 = ζ  =>  α = 2ζ ω₁ω₂/(ω₁+ω₂),  β = 2ζ/(ω₁+ω₂)
//! ```
//! For a simply supported Euler-Bernoulli span `ω_n = (nπ/L)² √(EI/m)`. A bridge beam is
//! matched at its first mode and at the EN 1990 A2 cut-off ([`RayleighDamping::beam`]).
//!
//! # References
//! A. K. Chopra, *Dynamics of Structures*, 4th ed. (2012), section 11.4.1.

use crate::model::section::BeamSection;
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayleighDamping {
    /// α (1/s)
    pub mass_coefficient_per_s: f64,
    /// β (s)
    pub stiffness_coefficient_s: f64,
    /// The two circular frequencies matched (rad/s).
    pub matched_rad_per_s: (f64, f64),
}

impl RayleighDamping {
    /// Equal ratio `zeta` at circular frequencies `w1`, `w2` (rad/s).
    pub fn from_two_modes(zeta: f64, w1: f64, w2: f64) -> Self {
        Self {
            mass_coefficient_per_s: 2.0 * zeta * w1 * w2 / (w1 + w2),
            stiffness_coefficient_s: 2.0 * zeta / (w1 + w2),
            matched_rad_per_s: (w1, w2),
        }
    }

    /// On the first two bending modes of a simply supported span.
    pub fn simply_supported(zeta: f64, length_m: f64, section: &BeamSection) -> Self {
        let w = |n: f64| {
            (n * PI / length_m).powi(2) * (section.flexural_rigidity_nm2() / section.mass_per_length_kg_per_m).sqrt()
        };
        Self::from_two_modes(zeta, w(1.0), w(2.0))
    }

    /// The damping of a bridge beam (one span, or several continuous over their interior
    /// supports) with ratio `zeta`: matched at the first bending mode `n0` and at the EN
    /// 1990 A2 cut-off `max(30 Hz, 1.5 n0, n3)` ([`super::beam_modes::en_cut_off_hz`]), so
    /// that every mode the deck-acceleration check counts has at most `zeta` (a Rayleigh
    /// curve lies below its value between the two matched frequencies): on the safe side
    /// for the acceleration, and exact on the modes that govern it, the first and, on a
    /// simply supported span, the third (`n3 = 9 n0` is the cut-off from n0 = 3.33 Hz up).
    /// Fitting modes 1 and 2 instead gave mode 3 of a simply supported span
    /// `ζ₃ = ζ (4 + 81)/(9 · 5) = 1.89 ζ` and lowered its EN-band acceleration (issue 33).
    pub fn beam(zeta: f64, spans: &[crate::model::layout::Span]) -> Self {
        let f = super::beam_modes::beam_frequencies_hz(spans);
        let cut_off = super::beam_modes::en_cut_off_hz(&f);
        Self::from_two_modes(zeta, 2.0 * PI * f[0], 2.0 * PI * cut_off)
    }

    /// Damping ratio this gives at circular frequency `w` (rad/s).
    pub fn ratio_at(&self, w: f64) -> f64 {
        self.mass_coefficient_per_s / (2.0 * w) + self.stiffness_coefficient_s * w / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::preset;

    /// The bridge beam's fit: the paper span (n0 = 4.639 Hz, n3 = 41.75 Hz = the cut-off)
    /// gets exactly ζ on modes 1 and 3 and less on mode 2, `ζ (ω₁ω₃ + ω₂²)/(ω₂(ω₁ + ω₃))
    /// = ζ (9 + 16)/(4 · 10) = 0.625 ζ` (hand value); a stiff 10 m span whose n3 lies
    /// far above 30 Hz the same; a long span (n3 < 30 Hz) is matched at 30 Hz.
    #[test]
    fn a_bridge_beam_is_matched_at_n0_and_the_en_cut_off() {
        let s = preset::paper_span();
        let r = RayleighDamping::beam(0.02, &[s]);
        let w1 = 2.0 * PI * 4.639_f64;
        assert!((r.matched_rad_per_s.0 / w1 - 1.0).abs() < 1e-3);
        assert!((r.matched_rad_per_s.1 / r.matched_rad_per_s.0 - 9.0).abs() < 1e-12);
        let w = r.matched_rad_per_s.0;
        assert!((r.ratio_at(w) - 0.02).abs() < 1e-14);
        assert!((r.ratio_at(9.0 * w) - 0.02).abs() < 1e-14);
        assert!((r.ratio_at(4.0 * w) - 0.625 * 0.02).abs() < 1e-14);
        let mut long = s;
        long.length_m = 60.0;
        let r = RayleighDamping::beam(0.01, &[long]);
        assert!((r.matched_rad_per_s.1 / (2.0 * PI) - 30.0).abs() < 1e-9, "{:?}", r.matched_rad_per_s);
        assert!(r.ratio_at(r.matched_rad_per_s.0 * 3.0) < 0.01);
    }

    #[test]
    fn matches_the_ratio_on_both_modes() {
        let s = preset::paper_span();
        let r = RayleighDamping::simply_supported(0.02, s.length_m, &s.section);
        let (w1, w2) = r.matched_rad_per_s;
        // Paper span: f1 = (π/30)² √(2.943e10·2.88/1.2e4) / 2π = 4.639 Hz (hand value).
        assert!((w1 / (2.0 * PI) - 4.639).abs() < 1e-3);
        assert!((w2 / w1 - 4.0).abs() < 1e-12);
        assert!((r.ratio_at(w1) - 0.02).abs() < 1e-14);
        assert!((r.ratio_at(w2) - 0.02).abs() < 1e-14);
        assert!(r.ratio_at(2.0 * w1) < 0.02);
    }
}
