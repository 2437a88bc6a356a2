//! The model as data: vehicle, track, bridge layout, irregularities, run settings.
//! Everything here is plain and serializable, and each part checks its own values
//! ([`Case::validate_parts`]); what needs physics to check (the train's fit, the mesh,
//! the time step) is `solve::checks`. An error names its parameter by a typed
//! [`ParamPath`].

pub mod case;
pub mod error;
pub mod hslm;
pub mod irregularity;
pub mod layout;
pub mod observation;
pub mod preset;
pub mod random_track;
pub mod ranges;
pub mod section;
pub mod settings;
pub mod track;
pub mod train;
pub mod unused;
pub mod vehicle;
pub mod verify;

pub use case::Case;
pub use error::{ModelError, ParamPath};
