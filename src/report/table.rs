//! The peaks of a study as a table: one row per case, the parameter columns first, then
//! the peak columns of DESIGN.md section 3, then status, message and peak times.
//!
//! Kept as plain columns here; [`super::parquet`] alone turns it into files.

use crate::response::CaseOutcome;
use crate::study::{AxisValue, Param, Study, StudyCase};

#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    Index(Vec<u64>),
    Number(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

impl ColumnData {
    pub fn len(&self) -> usize {
        match self {
            ColumnData::Index(v) => v.len(),
            ColumnData::Number(v) => v.len(),
            ColumnData::Text(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct PeakTable {
    pub columns: Vec<(String, ColumnData)>,
}

/// Columns of the table holding each case's peak window (s).
pub const WINDOW_START: &str = "peak_window_start_s";
pub const WINDOW_END: &str = "peak_window_end_s";

/// Status of a case that ran.
pub const STATUS_OK: &str = "ok";
/// Status of a case that failed; its peaks are empty and its message says why.
pub const STATUS_FAILED: &str = "failed";

impl PeakTable {
    /// The table of `cases` (of `study`) with their `outcomes`, matched by case index:
    /// `case_index`, `case`, the parameter columns, the peak columns (then one set per
    /// extra bridge point and per vehicle of a train), `status`, `message`, the peak times
    /// ([`super::rows::TableRows`], which a run fills as its cases end).
    pub fn from_outcomes(study: &Study, cases: &[StudyCase], outcomes: &[CaseOutcome]) -> Self {
        super::rows::filled(study, cases, outcomes).table
    }

    pub fn n_rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    pub fn column(&self, name: &str) -> Option<&ColumnData> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    pub fn numbers(&self, name: &str) -> Option<&[Option<f64>]> {
        match self.column(name)? {
            ColumnData::Number(v) => Some(v),
            _ => None,
        }
    }

    pub fn texts(&self, name: &str) -> Option<&[Option<String>]> {
        match self.column(name)? {
            ColumnData::Text(v) => Some(v),
            _ => None,
        }
    }

    /// The `case` label of each row.
    pub fn case_labels(&self) -> Vec<String> {
        self.texts("case").map_or_else(
            || (0..self.n_rows()).map(|i| i.to_string()).collect(),
            |v| v.iter().map(|s| s.clone().unwrap_or_default()).collect(),
        )
    }

    /// The rows for which `keep(row)` holds, as a table of their own.
    pub fn rows_where(&self, keep: impl Fn(usize) -> bool) -> Self {
        let rows: Vec<usize> = (0..self.n_rows()).filter(|&r| keep(r)).collect();
        let columns = self
            .columns
            .iter()
            .map(|(name, data)| {
                let picked = match data {
                    ColumnData::Index(v) => ColumnData::Index(rows.iter().map(|&r| v[r]).collect()),
                    ColumnData::Number(v) => ColumnData::Number(rows.iter().map(|&r| v[r]).collect()),
                    ColumnData::Text(v) => ColumnData::Text(rows.iter().map(|&r| v[r].clone()).collect()),
                };
                (name.clone(), picked)
            })
            .collect();
        Self { columns }
    }

    /// Rows whose status is not ok.
    pub fn failed_rows(&self) -> Vec<usize> {
        self.texts("status")
            .map(|v| (0..v.len()).filter(|&i| v[i].as_deref() != Some(STATUS_OK)).collect())
            .unwrap_or_default()
    }
}

/// One column per study parameter: words as text, numbers as numbers, empty where a case
/// does not set it.
pub(super) fn parameter_columns(study: &Study, cases: &[StudyCase]) -> Vec<(String, ColumnData)> {
    study
        .columns
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let values = cases.iter().map(|c| c.value(k));
            // Words for a named parameter of words, or a model path given words.
            let words = cases.iter().any(|c| matches!(c.value(k), Some(AxisValue::Text(_))));
            let data = if Param::parse(name).is_text() || words {
                ColumnData::Text(values.map(|v| v.map(|v| v.to_string())).collect())
            } else {
                ColumnData::Number(
                    values
                        .map(|v| match v {
                            Some(AxisValue::Number(x)) => Some(x),
                            _ => None,
                        })
                        .collect(),
                )
            };
            (name.clone(), data)
        })
        .collect()
}

/// The bridge's n0 and n3 (`bridge_n0_hz`, `bridge_n3_hz`) in each row when they differ
/// between the cases (a span parameter on an axis); otherwise the manifest holds them.
pub(super) fn frequency_columns(cases: &[StudyCase]) -> Vec<(String, ColumnData)> {
    let f: Vec<_> = cases.iter().map(|c| c.facts.bridge_frequencies).collect();
    if f.windows(2).all(|w| w[0] == w[1]) {
        return vec![];
    }
    vec![
        (BRIDGE_N0.to_string(), ColumnData::Number(f.iter().map(|f| f.map(|f| f.n0_hz)).collect())),
        (BRIDGE_N3.to_string(), ColumnData::Number(f.iter().map(|f| f.map(|f| f.n3_hz)).collect())),
    ]
}

/// Columns of the bridge's first and third bending frequencies (Hz).
pub const BRIDGE_N0: &str = "bridge_n0_hz";
pub const BRIDGE_N3: &str = "bridge_n3_hz";

/// The bridge frequencies all `cases` share, if they share them.
pub fn shared_bridge_frequencies(cases: &[StudyCase]) -> Option<crate::solve::deck_band::BridgeFrequencies> {
    let f: Vec<_> = cases.iter().map(|c| c.facts.bridge_frequencies).collect();
    if f.windows(2).all(|w| w[0] == w[1]) { f.first().copied().flatten() } else { None }
}
