//! Bounds on peak columns, checked on a table (a fresh run or a Parquet file read back).
//!
//! A bound passes only on a value that is there and inside it. In a row whose case ran
//! (`status = ok`), a bounded column that is null, NaN or absent is a violation: a check
//! that cannot be made has not been passed. A table without rows fails every bound.
//! Failed rows are not checked here: they fail the run on their own (exit 1).

use super::table::{PeakTable, STATUS_OK};
use crate::study::Bound;

/// How one case is outside one bound.
#[derive(Debug, Clone, PartialEq)]
pub enum Breach {
    /// The value is above the bound's `max`.
    Above { value: f64, limit: f64 },
    /// The value is below the bound's `min`.
    Below { value: f64, limit: f64 },
    /// There is no value to check, and why.
    Missing { why: String },
}

/// One case (or the whole table) outside one bound.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// The case's label; `None` for a table without rows.
    pub case: Option<String>,
    /// Index of the bound in the study's list.
    pub bound: usize,
    pub column: String,
    pub breach: Breach,
    pub clause: Option<String>,
}

impl Violation {
    /// The offending value, if there is one.
    pub fn value(&self) -> Option<f64> {
        match self.breach {
            Breach::Above { value, .. } | Breach::Below { value, .. } => Some(value),
            Breach::Missing { .. } => None,
        }
    }

    /// How far outside the bound the value is (infinite for a missing value).
    pub fn excess(&self) -> f64 {
        match self.breach {
            Breach::Above { value, limit } => value - limit,
            Breach::Below { value, limit } => limit - value,
            Breach::Missing { .. } => f64::INFINITY,
        }
    }
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(case) = &self.case {
            write!(f, "case {case}: ")?;
        }
        match &self.breach {
            Breach::Above { value, limit } => write!(f, "{} = {value} > max = {limit}", self.column)?,
            Breach::Below { value, limit } => write!(f, "{} = {value} < min = {limit}", self.column)?,
            Breach::Missing { why } => write!(f, "{} cannot be checked: {why}", self.column)?,
        }
        if let Some(c) = &self.clause {
            write!(f, " ({c})")?;
        }
        Ok(())
    }
}

/// Every violation of the bounds on a statistic, on the statistics table `stats` (rows
/// named by their parameters), bounds in file order. Without statistics (a table without
/// a `sample` column) such a bound cannot be checked, and fails.
pub fn check_statistic_bounds(stats: Option<&PeakTable>, bounds: &[Bound]) -> Vec<Violation> {
    let mut out = vec![];
    for (k, b) in bounds.iter().enumerate() {
        let Some(stat) = &b.statistic else { continue };
        let Some(stats) = stats else {
            out.push(Violation {
                case: None,
                bound: k,
                column: format!("{}_{stat}", b.column),
                breach: Breach::Missing {
                    why:
                        "the table has no random-track samples (no `sample` column), so there is no statistic to check"
                            .into(),
                },
                clause: b.clause.clone(),
            });
            continue;
        };
        let derived = Bound { column: format!("{}_{stat}", b.column), statistic: None, ..b.clone() };
        out.extend(
            check_bounds(stats, std::slice::from_ref(&derived)).into_iter().map(|v| Violation { bound: k, ..v }),
        );
    }
    out
}

/// Every violation, case by case in table order, bounds in file order. Bounds on a
/// statistic are not checked here (see [`check_statistic_bounds`]).
pub fn check_bounds(table: &PeakTable, bounds: &[Bound]) -> Vec<Violation> {
    let status = table.texts("status");
    let mut out = vec![];
    if table.n_rows() == 0 {
        for (k, b) in bounds.iter().enumerate().filter(|(_, b)| b.statistic.is_none()) {
            out.push(Violation {
                case: None,
                bound: k,
                column: b.column.clone(),
                breach: Breach::Missing { why: "the table has no rows".into() },
                clause: b.clause.clone(),
            });
        }
        return out;
    }
    for row in 0..table.n_rows() {
        let ran = status.is_none_or(|s| s[row].as_deref() == Some(STATUS_OK));
        if !ran {
            continue;
        }
        for (k, b) in bounds.iter().enumerate().filter(|(_, b)| b.statistic.is_none()) {
            let value = match table.column(&b.column) {
                None => Err(format!("the table has no column `{}`", b.column)),
                Some(super::table::ColumnData::Number(v)) => match v.get(row) {
                    None => Err("the value is empty (null) in a case that ran; a response this case does not \
                                 have (a bridge column without spans, a car body of moving forces) cannot pass \
                                 a bound"
                        .to_string()),
                    Some(x) if !x.is_finite() => {
                        Err(format!("the value is {x}, not a finite number, in a case that ran"))
                    }
                    Some(x) => Ok(x),
                },
                Some(_) => Err(format!("`{}` is not a numeric column", b.column)),
            };
            let mut push = |breach| {
                out.push(Violation {
                    case: Some(table.case_label(row)),
                    bound: k,
                    column: b.column.clone(),
                    breach,
                    clause: b.clause.clone(),
                })
            };
            match value {
                Err(why) => push(Breach::Missing { why }),
                Ok(v) => {
                    if let Some(hi) = b.max
                        && v > hi
                    {
                        push(Breach::Above { value: v, limit: hi });
                    }
                    if let Some(lo) = b.min
                        && v < lo
                    {
                        push(Breach::Below { value: v, limit: lo });
                    }
                }
            }
        }
    }
    out
}
