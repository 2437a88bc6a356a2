//! The peaks of a study as a table: one row per case, the parameter columns first, then
//! the peak columns of DESIGN.md section 3, then status, message and peak times.
//!
//! Kept as plain columns here; [`super::parquet`] alone turns it into files.

use super::rows::CaseRow;
use crate::response::CaseOutcome;
use crate::response::columns::PEAK_COLUMNS;
use crate::study::{AxisValue, Param, Study, StudyCase};
use std::collections::HashMap;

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
    /// extra bridge point and per vehicle of a train), `status`, `message`, the peak times.
    pub fn from_outcomes(study: &Study, cases: &[StudyCase], outcomes: &[CaseOutcome]) -> Self {
        Self::from_rows(study, cases, &super::rows::rows_of(cases, outcomes))
    }

    /// As [`PeakTable::from_outcomes`], from the cases' [`CaseRow`]s.
    pub fn from_rows(study: &Study, cases: &[StudyCase], rows: &[CaseRow]) -> Self {
        let mut columns = vec![
            ("case_index".to_string(), ColumnData::Index(cases.iter().map(|c| c.index as u64).collect())),
            ("case".to_string(), ColumnData::Text(cases.iter().map(|c| Some(c.name.clone())).collect())),
        ];
        columns.extend(parameter_columns(study, cases));
        columns.extend(frequency_columns(cases));
        // Each case's row, found through a map: a scan per case is quadratic at the
        // 100,000-case limit.
        let by_index: HashMap<usize, &CaseRow> = rows.iter().map(|r| (r.index, r)).collect();
        let row_of = |c: &StudyCase| by_index.get(&c.index).copied();
        let ran: Vec<Option<&CaseRow>> = cases.iter().map(|c| row_of(c).filter(|r| r.ran())).collect();
        let number = |f: &dyn Fn(&CaseRow) -> Option<f64>| -> ColumnData {
            ColumnData::Number(ran.iter().map(|r| r.and_then(f)).collect())
        };
        for (k, col) in PEAK_COLUMNS.iter().enumerate() {
            columns.push((col.name.to_string(), number(&|r| r.peak(k))));
        }
        columns.extend(point_columns(&ran, &number));
        columns.extend(vehicle_columns(&ran, &number));
        // A warning every case of the study has is the study's: given once, in the summary
        // (computed over the whole study, so that a shard's rows are the study's rows).
        let study_wide = super::warnings::shared_warnings(&study.cases);
        let (status, message): (Vec<_>, Vec<_>) = cases
            .iter()
            .map(|c| match row_of(c) {
                Some(r) if r.ran() => {
                    let mut texts: Vec<String> = r.contact_loss_note().map(str::to_string).into_iter().collect();
                    texts.extend(c.facts.warnings.iter().map(|w| w.to_string()).filter(|w| !study_wide.contains(w)));
                    (Some(STATUS_OK.to_string()), Some(texts.join("; ")))
                }
                Some(r) => (Some(STATUS_FAILED.to_string()), r.error().map(str::to_string)),
                None => (Some(STATUS_FAILED.to_string()), Some("not run".to_string())),
            })
            .unzip();
        columns.push(("status".into(), ColumnData::Text(status)));
        columns.push(("message".into(), ColumnData::Text(message)));
        // Times to the resolution of each case's time step, without float noise.
        for (k, col) in PEAK_COLUMNS.iter().enumerate() {
            columns.push((format!("{}_t_s", col.name), number(&|r| r.peak_time_s(k))));
        }
        columns.push((WINDOW_START.into(), number(&|r| r.window_s().0)));
        columns.push((WINDOW_END.into(), number(&|r| r.window_s().1)));
        Self { columns }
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
fn parameter_columns(study: &Study, cases: &[StudyCase]) -> Vec<(String, ColumnData)> {
    study
        .columns
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let values = cases.iter().map(|c| c.values[k].clone());
            // Words for a named parameter of words, or a model path given words.
            let words = cases.iter().any(|c| matches!(c.values[k], Some(AxisValue::Text(_))));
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
fn frequency_columns(cases: &[StudyCase]) -> Vec<(String, ColumnData)> {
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

/// A column of the values `f` reads from each row of a case that ran.
type NumberColumn<'a> = dyn Fn(&dyn Fn(&CaseRow) -> Option<f64>) -> ColumnData + 'a;

/// Displacement, acceleration and EN-band acceleration of each extra bridge point.
fn point_columns(rows: &[Option<&CaseRow>], number: &NumberColumn) -> Vec<(String, ColumnData)> {
    let n_points = rows.iter().flatten().map(|r| r.n_points()).max().unwrap_or(0);
    let mut columns = vec![];
    for k in 1..n_points {
        columns.push((format!("bridge_p{k}_disp_mm"), number(&|r| r.point(k, 0))));
        columns.push((format!("bridge_p{k}_acc_ms2"), number(&|r| r.point(k, 1))));
        columns.push((format!("bridge_p{k}_acc_en_ms2"), number(&|r| r.point(k, 2))));
    }
    columns
}

/// Per vehicle of a train (of more than one): its car body and the extremes over its
/// wheels.
fn vehicle_columns(rows: &[Option<&CaseRow>], number: &NumberColumn) -> Vec<(String, ColumnData)> {
    let n_vehicles = rows.iter().flatten().map(|r| r.n_vehicles()).max().unwrap_or(0);
    let mut columns = vec![];
    if n_vehicles <= 1 {
        return columns;
    }
    for k in 0..n_vehicles {
        columns.push((format!("vehicle{k}_car_body_disp_mm"), number(&|r| r.vehicle(k, 0))));
        columns.push((format!("vehicle{k}_car_body_acc_ms2"), number(&|r| r.vehicle(k, 1))));
        columns.push((format!("vehicle{k}_contact_max_kn"), number(&|r| r.vehicle(k, 2))));
        columns.push((format!("vehicle{k}_contact_min_kn"), number(&|r| r.vehicle(k, 3))));
    }
    columns
}
