//! `run.verify`: a discretisation error estimate. Each verified case is solved a second
//! time with its time step and/or its element length scaled down by a factor, and every
//! peak's relative change between the two solutions is a column of its own
//! (`<peak>_change`, see [`crate::response::schema::Column::Change`]).
//!
//! This is the step-halving check of any convergence study (Richardson's idea without
//! the extrapolation): for a method of order p, the change from `h` to `h/2` is about
//! `(1 - 2^-p)` of the error at `h`, so a change of a few per cent says the base solution
//! is within about that of the converged one, and a large change says it is not.

use super::error::{ModelError, ParamPath};
use serde::{Deserialize, Serialize};

/// `run.verify = { time_step = 0.5, element_length = 0.5, fraction = 0.2, seed = 1 }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Verify {
    /// Factor on the time step of the second solution, in (0, 1): 0.5 halves it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_step: Option<f64>,
    /// Factor on the largest element length of the second solution, in (0, 1). The time
    /// step is kept as it was (scaled only by `time_step`), also where
    /// `run.max_advance_per_step` sets it from the element length.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub element_length: Option<f64>,
    /// Share of the cases verified, in (0, 1]: a seeded sample of the cases, each one in
    /// or out by its case index alone (so a shard or a resumed run picks the same ones).
    /// Default 1: every case.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fraction: Option<f64>,
    /// Seed of the sample (`fraction` < 1).
    #[serde(default)]
    pub seed: u64,
}

impl Verify {
    /// The time step factor (1 when only the mesh is refined).
    pub fn time_step_factor(&self) -> f64 {
        self.time_step.unwrap_or(1.0)
    }

    /// The element length factor (1 when only the step is refined).
    pub fn element_length_factor(&self) -> f64 {
        self.element_length.unwrap_or(1.0)
    }

    /// Whether the case of index `case_index` is one of the verified sample: every case
    /// for `fraction = 1`, else those whose seeded hash of the index falls below it.
    pub fn selects(&self, case_index: usize) -> bool {
        let fraction = self.fraction.unwrap_or(1.0);
        if fraction >= 1.0 {
            return true;
        }
        // SplitMix64 of the seed and the index: uniform in [0, 1) to 2^-53.
        let mut z = self.seed ^ (case_index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64) / ((1u64 << 53) as f64) < fraction
    }

    pub(crate) fn validate(&self) -> Result<(), ModelError> {
        let factor = |key: &str, f: Option<f64>| -> Result<(), ModelError> {
            match f {
                Some(f) if !(f.is_finite() && f > 0.0 && f < 1.0) => Err(ModelError::invalid(
                    ParamPath::parse(&format!("run.verify.{key}")),
                    f,
                    "in (0, 1): the factor by which the second solution refines the first (0.5 halves it)",
                )),
                _ => Ok(()),
            }
        };
        factor("time_step", self.time_step)?;
        factor("element_length", self.element_length)?;
        if self.time_step.is_none() && self.element_length.is_none() {
            return Err(ModelError::inconsistent(
                ParamPath::parse("run.verify"),
                "says neither `time_step` nor `element_length`: give the factor of the second solution, e.g. \
                 `run.verify = { time_step = 0.5 }`",
            ));
        }
        if let Some(f) = self.fraction
            && !(f.is_finite() && f > 0.0 && f <= 1.0)
        {
            return Err(ModelError::invalid(
                ParamPath::parse("run.verify.fraction"),
                f,
                "in (0, 1]: the share of the cases verified",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn verify(time_step: Option<f64>, element_length: Option<f64>) -> Verify {
        Verify { time_step, element_length, fraction: None, seed: 0 }
    }

    #[test]
    fn a_fraction_picks_about_that_share_of_the_cases_by_index_and_seed() {
        let sample = |fraction, seed| {
            let v = Verify { fraction: Some(fraction), seed, ..verify(Some(0.5), None) };
            (0..10_000).filter(|&i| v.selects(i)).count()
        };
        // Binomial(10000, 0.2): standard deviation 40, so 200 is five of them.
        assert!((sample(0.2, 0) as i64 - 2000).abs() < 200);
        assert!((sample(0.05, 7) as i64 - 500).abs() < 110);
        assert_eq!(sample(1.0, 3), 10_000);
        let v = |seed| Verify { fraction: Some(0.5), seed, ..verify(Some(0.5), None) };
        assert!((0..64).any(|i| v(1).selects(i) != v(2).selects(i)), "the seed changes the sample");
    }

    #[test]
    fn factors_outside_zero_to_one_and_an_empty_verify_are_refused() {
        for bad in [verify(Some(1.0), None), verify(Some(0.0), None), verify(None, Some(2.0)), verify(None, None)] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
        assert!(Verify { fraction: Some(0.0), ..verify(Some(0.5), None) }.validate().is_err());
        assert!(verify(Some(0.5), Some(0.5)).validate().is_ok());
    }
}
