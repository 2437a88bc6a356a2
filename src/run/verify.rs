//! The second, finer solution of the verified cases of a batch (`run.verify`,
//! [`crate::model::verify::Verify`]): each case of the sample solved again with its step
//! and/or elements scaled down, together as a batch of their own, and the finer peaks
//! kept with the case's ([`crate::response::Verification`]).
//!
//! A verified case is `ok` only when both solutions are: a case whose finer solution
//! fails (diverges, or is refused as a model) cannot show that its peaks are converged,
//! so it fails, with the finer solution's reason.

use crate::model::Case;
use crate::model::verify::Verify;
use crate::response::{CasePeaks, Verification};
use crate::solve::{SimulationOptions, ValidCase, simulate_batch};
use crate::study::StudyCase;

/// The finer model of `case`, if the study verifies it: its run refined by its
/// `run.verify`, checked again.
fn finer_model(case: &StudyCase, valid: &ValidCase) -> Option<(Verify, Result<ValidCase, String>)> {
    let verify = valid.case().run.verify?;
    if !verify.selects(case.index) {
        return None;
    }
    let finer = Case { run: valid.case().run.refined_by(&verify), ..valid.case().clone() };
    let model = ValidCase::new(finer).map_err(|e| {
        format!(
            "run.verify: the finer model (time step x {}, elements x {}) is refused: {e}",
            verify.time_step_factor(),
            verify.element_length_factor()
        )
    });
    Some((verify, model))
}

/// `results` (the peaks of `group`, whose checked models are `valid`) with each verified
/// case's finer solution attached; a verified case whose finer solution fails fails.
pub fn verified(
    group: &[&StudyCase],
    valid: &[&ValidCase],
    mut results: Vec<Result<CasePeaks, String>>,
) -> Vec<Result<CasePeaks, String>> {
    // The cases to verify: those that are sound and in the sample.
    let mut to_solve: Vec<(usize, Verify, ValidCase)> = vec![];
    for (i, (case, model)) in group.iter().zip(valid).enumerate() {
        if results[i].is_err() {
            continue;
        }
        match finer_model(case, model) {
            None => {}
            Some((verify, Ok(finer))) => to_solve.push((i, verify, finer)),
            Some((_, Err(why))) => results[i] = Err(why),
        }
    }
    if to_solve.is_empty() {
        return results;
    }
    let models: Vec<&ValidCase> = to_solve.iter().map(|(_, _, m)| m).collect();
    let finer = simulate_batch(&models, &SimulationOptions::default());
    for ((i, verify, model), outcome) in to_solve.iter().zip(finer) {
        let result = &mut results[*i];
        match outcome {
            Ok(out) => {
                if let Ok(peaks) = result {
                    peaks.verification =
                        Some(Verification::of(&out.peaks, verify.time_step_factor(), verify.element_length_factor()));
                }
            }
            Err(e) => {
                *result = Err(format!(
                    "run.verify: the finer solution (time step x {}, elements x {}, dt = {:.6} s) failed, so the \
                     case's peaks cannot be shown to be converged: {e}",
                    verify.time_step_factor(),
                    verify.element_length_factor(),
                    model.run_time_step_s()
                ))
            }
        }
    }
    results
}
