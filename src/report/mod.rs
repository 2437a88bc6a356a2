//! What a study produces, as files, in an output folder whose layout [`StudyFolder`]
//! owns. One folder per job:
//!
//! - [`table`]: the peak table filled as cases end, its statistics over random-track
//!   samples, its files (Parquet and CSV, through polars in `table::parquet` alone);
//! - [`verdict`]: the bounds checked on a table, the warnings, the verdict and its three
//!   renderings (console, `--json`, `--junit`);
//! - [`document`]: `summary.md` with its EN 1991-2 chapter, and `manifest.json`;
//! - `chart`: what is charted, and the drawing (through plotters in `chart::render`
//!   alone).
//!
//! Beside them: the folder's layout, files written whole or not at all, the paths the
//! user names outside the folder (`target`), the record of a case, and the writing of a
//! finished table with all of the above.

pub mod atomic;
#[cfg(feature = "plots")]
pub mod chart;
pub mod document;
pub mod folder;
pub mod plain;
pub mod record;
pub mod table;
pub mod target;
pub mod verdict;
#[cfg(feature = "tables")]
pub mod write;

pub use document::manifest::{self, Manifest};
pub use folder::StudyFolder;
pub use record::CaseRecord;
