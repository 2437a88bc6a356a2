//! The documents of a run beside its table: `summary.md` (the peaks in words, the
//! bounds, the failed cases, the paper's Table 1 where it applies, the EN 1991-2 chapter
//! of an HSLM study, the numerical credentials of a verified one) and `manifest.json` (how the table was made).

pub mod credentials;
pub mod en1991;
pub mod en_band;
pub mod manifest;
pub mod summary;
