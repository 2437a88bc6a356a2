//! Errors of the library: a bad model or run parameter, and a failed solve.

/// A model or run parameter that cannot be simulated. Each variant names the parameter,
/// its value and what is allowed, so a study with a thousand cases still says which
/// number to fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("{name} = {} is not allowed: must be {allowed}", readable(*value))]
    InvalidParameter { name: String, value: f64, allowed: String },
    #[error("{what}: {detail}")]
    Inconsistent { what: String, detail: String },
}

impl ModelError {
    /// The parameters the error is about, the most direct first: the one named, or for
    /// a train that does not fit on its track every parameter the fit depends on.
    pub fn parameters(&self) -> Vec<&str> {
        use crate::model::case::{TRAIN_FIT, TRAIN_FIT_PARAMETERS};
        match self {
            Self::InvalidParameter { name, .. } => vec![name],
            Self::Inconsistent { what, .. } if what == TRAIN_FIT => TRAIN_FIT_PARAMETERS.to_vec(),
            Self::Inconsistent { what, .. } => vec![what],
        }
    }

    pub(crate) fn invalid(name: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Self::InvalidParameter { name: name.into(), value, allowed: allowed.into() }
    }
}

/// The simulation of a valid model failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error("the track-bridge system matrix is singular or indefinite ({0})")]
    SingularSystem(#[from] crate::linalg::NotPositiveDefinite),
    #[error("the vehicle-track coupling system is singular at t = {time_s} s")]
    SingularCoupling { time_s: f64 },
    #[error("the vehicle is not held in place: its stiffness matrix is singular (a body without a spring?)")]
    UnrestrainedVehicle,
    #[error("the response became non-finite at t = {time_s} s")]
    NonFinite { time_s: f64 },
}

/// Either failure, for callers that build and run in one go.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// A number for a message: as written for ordinary magnitudes, in exponent form when very
/// large or small (`1e308`, `5e-324`, not three hundred digits).
pub fn readable(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// Checks `value > 0` (and finite).
pub(crate) fn require_positive(name: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(ModelError::invalid(name, value, "> 0 and finite")) }
}

/// Checks `value >= 0` (and finite).
pub(crate) fn require_non_negative(name: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value >= 0.0 { Ok(()) } else { Err(ModelError::invalid(name, value, ">= 0 and finite")) }
}
