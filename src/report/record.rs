//! The record of one finished case, as a line of JSON: what the journal appends while a
//! study runs (`progress/part-*.jsonl`) and what a finished run leaves beside its table
//! (`outcomes.jsonl`), for `--resume` and `vtb merge`.

use crate::response::{CaseOutcome, CasePeaks};
use crate::study::StudyCase;
use crate::study::fingerprint::{case_fingerprint, fnv1a};
use serde::{Deserialize, Serialize};

/// One finished case as recorded.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseRecord {
    pub case_index: usize,
    pub case: String,
    /// [`case_fingerprint`] of the case's model: a record is reused only for the same model.
    pub fingerprint: String,
    pub solve_s: f64,
    pub peaks: Option<CasePeaks>,
    pub error: Option<String>,
    /// FNV-1a of the record's JSON without this field: a record edited by hand (or
    /// damaged in a way that still parses) fails it and its case is computed again.
    #[serde(default)]
    pub checksum: Option<String>,
}

impl CaseRecord {
    /// The record of `case`'s `outcome`.
    pub fn of(case: &StudyCase, outcome: &CaseOutcome) -> Self {
        let (peaks, error) = match &outcome.result {
            Ok(p) => (Some(p.clone()), None),
            Err(e) => (None, Some(e.clone())),
        };
        let mut record = Self {
            case_index: case.index,
            case: case.name(),
            fingerprint: case_fingerprint(case),
            solve_s: outcome.solve_s,
            peaks,
            error,
            checksum: None,
        };
        record.checksum = Some(record.content_checksum());
        record
    }

    /// FNV-1a of the record's JSON with no checksum in it.
    fn content_checksum(&self) -> String {
        let bare = Self { checksum: None, ..self.clone() };
        let bytes = serde_json::to_vec(&bare).unwrap_or_default();
        format!("{:016x}", fnv1a(&bytes))
    }

    /// Whether the record carries the checksum of its content.
    pub fn verified(&self) -> bool {
        self.checksum.as_deref() == Some(self.content_checksum().as_str())
    }

    /// The outcome this record stands for.
    pub fn outcome(&self, index: usize) -> CaseOutcome {
        let result = match (&self.peaks, &self.error) {
            (Some(p), _) => Ok(p.clone()),
            (None, Some(e)) => Err(e.clone()),
            (None, None) => Err("recorded without peaks or error".into()),
        };
        CaseOutcome { index, result, solve_s: self.solve_s }
    }
}
