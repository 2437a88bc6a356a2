//! The documents of a run beside its table: `summary.md` (the peaks in words, the
//! bounds, the failed cases, the paper's Table 1 where it applies, the EN 1991-2 chapter
//! of an HSLM study) and `manifest.json` (how the table was made).

pub mod en1991;
pub mod manifest;
pub mod summary;
