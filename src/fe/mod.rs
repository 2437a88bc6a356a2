//! Finite elements of the track and bridge: shape functions, element matrices, the
//! mesh, the DOF map and assembly.

pub mod assembly;
pub mod beam_element;
pub mod beam_modes;
pub mod dof_map;
pub mod hermite;
pub mod mesh;
pub mod rayleigh;
pub mod winkler;

pub use assembly::TrackBridge;
pub use dof_map::{DofMap, Layer};
pub use mesh::Mesh;
