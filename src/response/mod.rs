//! What one case produces, as data: the extremes of its signals taken as the run goes
//! ([`PeakRecorder`]), optional histories, the table of peak columns that reads them, and
//! the outcome of a case in a study. No I/O, no physics: the solver writes into it, the
//! report reads from it.

pub mod columns;
pub mod histories;
pub mod json_float;
pub mod outcome;
pub mod peaks;
pub mod recorder;
pub mod schema;
pub mod statistics;
pub mod verification;

pub use histories::Histories;
pub use outcome::CaseOutcome;
pub use peaks::{CasePeaks, ContactLoss, Extremes, RIGID_CONTACT_LOSS};
pub use recorder::{PeakRecorder, RecorderPlan};
pub use verification::Verification;
