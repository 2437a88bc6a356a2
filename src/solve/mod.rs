//! From a case to its peaks: the physics checks, assembly and factorization, the static
//! start, the time loop of the coupled system and its integrators.

pub mod checks;
pub mod contact;
pub mod contact_step;
pub mod coupled_step;
pub mod deck_band;
pub mod dense_lu;
pub mod error;
pub mod integrator;
pub mod newmark;
pub mod simulation;
pub mod step_layout;
pub mod track_profile;
pub mod wheel;

pub use checks::{ValidCase, Warning, check};
pub use error::{CaseError, SolveError};
pub use simulation::{
    BatchKey, DIVERGENCE_RATIO, ENERGY_CHECK_EVERY_STEPS, ENERGY_WARNING_RATIO, PreparedCase, SimulationOptions,
    SimulationOutput, StaticState, simulate, simulate_batch, simulate_valid,
};
