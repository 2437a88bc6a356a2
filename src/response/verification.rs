//! What the second, finer solution of a verified case gave (`run.verify`,
//! [`crate::model::verify::Verify`]), and each peak's relative change between the two.

use super::CasePeaks;
use super::columns::PEAK_COLUMNS;
use serde::{Deserialize, Serialize};

/// The finer solution of a verified case: its factors and its value of each peak column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verification {
    /// The finer solution's time step over the case's.
    #[serde(with = "super::json_float")]
    pub time_step_factor: f64,
    /// The finer solution's element length over the case's.
    #[serde(with = "super::json_float")]
    pub element_length_factor: f64,
    /// Each peak column's value in the finer solution, in [`PEAK_COLUMNS`]' order (NaN
    /// where it has none).
    #[serde(with = "super::json_float::list")]
    pub refined: Vec<f64>,
}

impl Verification {
    /// The verification of a case by its finer solution's peaks.
    pub fn of(refined: &CasePeaks, time_step_factor: f64, element_length_factor: f64) -> Self {
        Self {
            time_step_factor,
            element_length_factor,
            refined: PEAK_COLUMNS.iter().map(|c| (c.value)(refined)).collect(),
        }
    }

    /// The finer solution's value of peak column `k` ([`PEAK_COLUMNS`]); NaN where it has
    /// none.
    pub fn refined_value(&self, k: usize) -> f64 {
        self.refined.get(k).copied().unwrap_or(f64::NAN)
    }
}

/// Whether peak column `name` gets a `<name>_change` column: every peak but the energy
/// balance error, which is a credential of its own and no peak of the response.
pub fn has_change(name: &str) -> bool {
    name != "energy_balance_error"
}

/// The relative change of a peak from the case's solution `base` to the finer one
/// `refined`: `(refined - base) / |base|`. Signed, so that the finer value is
/// `base + change |base|` ([`refined_of`]) and a bound's verdict on it can be told from
/// the table. Zero for two zeros; infinite (with the sign of `refined`) from a zero to
/// something; NaN where either has no value.
pub fn relative_change(base: f64, refined: f64) -> f64 {
    if !(base.is_finite() && refined.is_finite()) {
        return f64::NAN;
    }
    if base == 0.0 {
        return if refined == 0.0 { 0.0 } else { f64::INFINITY.copysign(refined) };
    }
    (refined - base) / base.abs()
}

/// The finer solution's value from the case's `base` value and the `change`
/// ([`relative_change`]); NaN where it cannot be told (an infinite change from zero).
pub fn refined_of(base: f64, change: f64) -> f64 {
    if base == 0.0 && change == 0.0 {
        return 0.0;
    }
    let r = base + change * base.abs();
    if r.is_finite() { r } else { f64::NAN }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_change_is_relative_to_the_case_and_gives_the_finer_value_back() {
        // The case: -9.7 kN at 1 ms, -18.2 kN at 0.5 ms: 88 % more tension.
        let c = relative_change(-9.7, -18.2);
        assert!((c - (-8.5 / 9.7)).abs() < 1e-15);
        for (b, r) in [(-9.7, -18.2), (3.5, 3.6), (1.0, -1.0), (-24.5, -25.0), (0.0, 0.0)] {
            assert!((refined_of(b, relative_change(b, r)) - r).abs() < 1e-12, "{b} {r}");
        }
        assert_eq!(relative_change(0.0, 0.002), f64::INFINITY);
        assert!(refined_of(0.0, f64::INFINITY).is_nan());
        assert!(relative_change(f64::NAN, 1.0).is_nan());
    }

    #[test]
    fn a_verification_round_trips_through_json_with_its_empty_values() {
        let v = Verification { time_step_factor: 0.5, element_length_factor: 1.0, refined: vec![1.5, f64::NAN, 0.1] };
        let back: Verification = serde_json::from_str(&serde_json::to_string(&v).unwrap()).unwrap();
        assert_eq!(back.refined[0], 1.5);
        assert!(back.refined[1].is_nan());
        assert_eq!(back.refined[2].to_bits(), 0.1f64.to_bits());
    }
}
