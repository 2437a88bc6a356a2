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
//! Module map, lowest first; each folder imports only folders above it in this list, and
//! inside a folder no two files import each other around a circle (`tests/layering.rs`
//! holds the code to both):
//! - [`linalg`]: skyline matrices and their `L D Lᵀ`. [`signal`]: zero-phase band-limiting
//!   of histories.
//! - [`model`]: the case as plain data (vehicle, train, track, layout, irregularities,
//!   observation, run settings), each part checking its own values; typed parameter paths.
//! - [`response`]: what a case produces: peaks taken as the run goes, histories, a case's
//!   outcome, and the column schema every table is made of.
//! - [`multibody`]: rigid bodies, suspensions and wheels built from the vehicle data.
//!   [`fe`]: shape functions, element matrices, mesh, DOF map, assembly, beam modes.
//! - [`solve`]: the physics checks, the integrators, the coupled step, the time loop.
//! - [`study`]: the study-file compiler: a file to its design and its checked cases, each
//!   problem located.
//! - [`report`]: the output folder: the table, the verdict, the documents, the charts.
//! - [`run`]: the parallel runner, its journal and resume, shards, Slurm job arrays.
//! - [`cli`]: the command line's arguments.
//! - `app`: one function per command, exit codes.

#[cfg(all(feature = "tables", feature = "plots"))]
pub mod app;
pub mod cli;
pub mod fe;
pub mod linalg;
pub mod model;
pub mod multibody;
pub mod report;
pub mod response;
pub mod run;
pub mod signal;
pub mod solve;
pub mod study;

pub use model::{Case, ModelError};
pub use solve::{CaseError, SimulationOptions, SimulationOutput, SolveError, simulate};

/// The README's Rust example runs as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
