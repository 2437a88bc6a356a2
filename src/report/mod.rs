//! What a study produces, as files: the peak table (Parquet and CSV), the bounds' verdict,
//! `summary.md`, charts, the manifest and the record of every case, in an output folder
//! whose layout [`StudyFolder`] owns. Polars lives in `parquet` alone, plotters in
//! `render` alone.

pub mod atomic;
pub mod bounds;
#[cfg(feature = "plots")]
pub mod charts;
pub mod column_meta;
pub mod en1991;
pub mod folder;
pub mod manifest;
pub mod number;
#[cfg(feature = "tables")]
pub mod parquet;
pub mod record;
#[cfg(feature = "plots")]
pub mod render;
pub mod rows;
pub mod spill;
pub mod stats;
pub mod summary;
pub mod table;
pub mod verdict;
pub mod warnings;
#[cfg(feature = "tables")]
pub mod write;

pub use folder::StudyFolder;
pub use manifest::Manifest;
pub use record::CaseRecord;
