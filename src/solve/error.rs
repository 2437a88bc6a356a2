//! Errors of a simulation: a model that cannot be simulated, or a solve that failed.

use crate::model::error::ModelError;

/// The simulation of a valid model failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error("the track-bridge system matrix is singular or indefinite ({0})")]
    SingularSystem(#[from] crate::linalg::NotPositiveDefinite),
    #[error(
        "the vehicle-track coupling system is singular at t = {time_s} s (step {step}): pivot {pivot} of the \
         {size}-unknown system in the wheels' contact forces and the vehicle's DOFs is {value}{}",
        wheel.map_or(String::new(), |w| format!(" (the contact force of wheel {w})"))
    )]
    SingularCoupling {
        time_s: f64,
        /// Time step (0 = the static start).
        step: usize,
        /// The unknown whose pivot vanished, and its value.
        pivot: usize,
        value: f64,
        size: usize,
        /// The wheel whose contact force that unknown is (`None` for a vehicle DOF).
        wheel: Option<usize>,
    },
    #[error("the vehicle is not held in place: its stiffness matrix is singular (a body without a spring?)")]
    UnrestrainedVehicle,
    #[error(
        "the wheel-rail contact forces did not converge at t = {time_s} s (step {step}): wheel {wheel} kept a \
         residual of {residual_n:.3e} N after {iterations} Newton iterations; try a smaller run.time_step_s"
    )]
    ContactNotConverged { time_s: f64, step: usize, wheel: usize, residual_n: f64, iterations: usize },
    #[error(
        "the wheels' equations are singular at t = {time_s} s (step {step}, unknown {pivot}): a wheel under a \
         contact law needs a mass or a suspension"
    )]
    SingularWheels { time_s: f64, step: usize, pivot: usize },
    #[error("the response became non-finite at t = {time_s} s")]
    NonFinite { time_s: f64 },
    #[error(
        "the solution diverged at t = {time_s:.4} s (front wheel at {front_wheel_m:.2} m): {} of the energy that \
         passed through the system was made up by the solution, not put in by gravity, the moving contact and the \
         irregularities (column energy_balance_error; integrator {integrator}, dt = {time_step_s} s); {}",
        if energy_ratio.is_finite() { format!("{:.0} %", 100.0 * energy_ratio) } else { "an unbounded amount".to_string() },
        advice_for(integrator)
    )]
    Diverged {
        time_s: f64,
        front_wheel_m: f64,
        /// The share of the energy passing through the system that the solution made up
        /// (the column `energy_balance_error`).
        energy_ratio: f64,
        integrator: &'static str,
        time_step_s: f64,
    },
}

/// What to change after a divergence under `integrator`.
fn advice_for(integrator: &str) -> &'static str {
    match integrator {
        "average_acceleration" | "newmark" => {
            "average acceleration adds no numerical damping, and the moving wheel-rail contact can make it \
             unstable (docs/stability.md): use run.integrator = { scheme = \"generalized_alpha\" } or \
             \"damped_newmark\""
        }
        "wilson_theta" => "halve run.time_step_s (or set run.max_advance_per_step = 0.25)",
        _ => {
            "the wheel advanced too far per step for the moving contact (docs/stability.md): set \
             run.max_advance_per_step = 0.25 or halve run.time_step_s, or use scheme = \"wilson_theta\""
        }
    }
}

/// Either failure, for callers that build and run in one go.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Solve(#[from] SolveError),
}
