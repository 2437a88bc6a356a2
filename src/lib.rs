//! # vtb: vehicle-track-bridge coupled dynamics
//!
//! A 2D finite-element model of a railway vehicle running over a track on embankments
//! and bridge spans, after the paper "A versatile method for analyzing the influence of
//! track irregularity on vehicle-track-bridge coupled system".
//!
//! ```text
//! M q̈ + C q̇ + K q = Σ_wheels N(x_j(t))ᵀ P_j          track and bridge (banded)
//! M_v ü + C_v u̇ + K_v u = Σ_wheels T_jᵀ (k w_j + c ẇ_j) vehicle bodies
//! w_j = N(x_j) q + r(x_j)                              wheels stay on the rail
//! ```
//! solved by Newmark's method, one Sherman-Morrison-Woodbury step per time step around
//! the constant factor of the track-bridge matrix.
//!
//! Module map:
//! - [`model`]: the case as data (vehicle, track, layout, irregularities, run), validated.
//! - [`vehicle`]: rigid bodies, suspensions and wheels built from the vehicle data.
//! - [`fe`]: shape functions, element matrices, mesh, DOF map, assembly.
//! - [`linalg`]: skyline matrices and their `L D Lᵀ`.
//! - [`solve`]: Newmark, the coupled step, the time loop.
//! - [`output`]: peaks, histories, tables, summaries, bounds.
//! - [`signal`]: zero-phase band-limiting of histories (the EN deck-acceleration band).
//! - [`study`]: study files, grid expansion, the parallel runner.
//! - `cli`, `app`: the command line.

#[cfg(feature = "tables")]
pub mod app;
pub mod cli;
pub mod error;
pub mod fe;
pub mod linalg;
pub mod model;
pub mod output;
pub mod signal;
pub mod slurm;
pub mod solve;
pub mod study;
pub mod vehicle;

pub use error::{CaseError, ModelError, SolveError};
pub use model::Case;
pub use solve::{CaseResult, SimulationOptions, simulate};

/// The README's Rust example runs as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
