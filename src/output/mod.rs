//! What a case and a study produce: peaks, histories, tables, summaries, bounds.
//! Physics never depends on this module; polars lives in `parquet` alone.

pub mod atomic;
pub mod bounds;
#[cfg(feature = "plots")]
pub mod charts;
pub mod columns;
pub mod json_float;
#[cfg(feature = "tables")]
pub mod parquet;
pub mod peaks;
#[cfg(feature = "plots")]
pub mod plot;
pub mod summary;
pub mod table;

pub use peaks::{CasePeaks, ContactLoss, Extremes, Histories, PeakLayout, PeakRecorder};
