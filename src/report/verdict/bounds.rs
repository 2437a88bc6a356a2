//! Bounds on peak columns, checked on a table (a fresh run or a Parquet file read back).
//!
//! A bound passes only on a value that is there and inside it. In a row whose case ran
//! (`status = ok`), a bounded column that is null, NaN or absent is a violation: a check
//! that cannot be made has not been passed. A table without rows fails every bound.
//! Failed rows are not checked here: they fail the run on their own (exit 1).

use crate::report::table::{ColumnData, Interner, PeakTable, Text};
use crate::study::Bound;

/// How one case is outside one bound.
#[derive(Debug, Clone, PartialEq)]
pub enum Breach {
    /// The value is above the bound's `max`.
    Above { value: f64, limit: f64 },
    /// The value is below the bound's `min`.
    Below { value: f64, limit: f64 },
    /// There is no value to check, and why (one text for every case that lacks it alike).
    Missing { why: Text },
    /// The value moves by more than the bound's `max_change` when the case is solved
    /// finer (`run.verify`): `change` is `(finer - case) / |case|`.
    Unconverged { change: f64, limit: f64 },
}

/// One case (or the whole table) outside one bound. It names its case by row, and its
/// texts are shared with the bound's other violations: a study whose every case breaks
/// its bounds holds 88 bytes a violation, not a name and the texts each time
/// (`docs/benchmarks.md`, "Memory whatever the study"). [`CaseLabels`] gives the name.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// The case's row; `None` for a table without rows.
    pub row: Option<usize>,
    /// The row is one of the statistics table (a bound on a statistic), not of the peaks.
    pub of_statistics: bool,
    /// Index of the bound in the study's list.
    pub bound: usize,
    pub column: Text,
    pub breach: Breach,
    pub clause: Option<Text>,
}

/// The labels of the rows that violations name: the `case` columns of the peak table
/// and of the statistics table (names made when read, for a study's own table).
#[derive(Debug, Clone, Default)]
pub struct CaseLabels {
    peaks: Option<ColumnData>,
    statistics: Option<ColumnData>,
}

impl CaseLabels {
    pub fn of(peaks: &PeakTable, statistics: Option<&PeakTable>) -> Self {
        Self { peaks: peaks.column("case").cloned(), statistics: statistics.and_then(|t| t.column("case").cloned()) }
    }

    /// The label of the case (or the statistics row) `v` is about; `None` for a table
    /// without rows.
    pub fn case(&self, v: &Violation) -> Option<String> {
        let row = v.row?;
        let column = if v.of_statistics { &self.statistics } else { &self.peaks };
        Some(column.as_ref().and_then(|c| c.label(row)).unwrap_or_else(|| row.to_string()))
    }
}

impl Violation {
    /// The offending value, if there is one.
    pub fn value(&self) -> Option<f64> {
        match self.breach {
            Breach::Above { value, .. } | Breach::Below { value, .. } => Some(value),
            Breach::Missing { .. } | Breach::Unconverged { .. } => None,
        }
    }

    /// What stands in place of a value the violation has not: why it is missing, or how
    /// far it moves in the finer solution.
    pub fn instead_of_value(&self) -> Option<String> {
        match &self.breach {
            Breach::Missing { why } => Some(format!("{} cannot be checked: {why}", self.column)),
            Breach::Unconverged { change, limit } => Some(format!(
                "{} changes by {} when solved finer (run.verify), more than max_change = {}",
                self.column,
                percent(*change),
                percent(*limit).trim_start_matches('+')
            )),
            _ => None,
        }
    }

    /// How far outside the bound the value is (infinite for a missing value).
    pub fn excess(&self) -> f64 {
        match self.breach {
            Breach::Above { value, limit } => value - limit,
            Breach::Below { value, limit } => limit - value,
            Breach::Missing { .. } => f64::INFINITY,
            Breach::Unconverged { change, limit } => change.abs() - limit,
        }
    }
}

/// A relative change in per cent with its sign: `+31.3 %`, `-87.6 %`, `+inf %` (from 0).
pub fn percent(change: f64) -> String {
    if change.is_infinite() {
        return format!("{}inf % (from zero)", if change > 0.0 { "+" } else { "-" });
    }
    format!("{:+.1} %", 100.0 * change)
}

impl std::fmt::Display for Violation {
    /// What is wrong, without the case (its label is [`CaseLabels::case`]).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.breach {
            Breach::Above { value, limit } => write!(f, "{} = {value} > max = {limit}", self.column)?,
            Breach::Below { value, limit } => write!(f, "{} = {value} < min = {limit}", self.column)?,
            Breach::Missing { .. } | Breach::Unconverged { .. } => {
                write!(f, "{}", self.instead_of_value().unwrap_or_default())?
            }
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
                row: None,
                of_statistics: true,
                bound: k,
                column: format!("{}_{stat}", b.column).into(),
                breach: Breach::Missing {
                    why:
                        "the table has no random-track samples (no `sample` column), so there is no statistic to check"
                            .into(),
                },
                clause: b.clause.as_deref().map(Text::from),
            });
            continue;
        };
        let derived = Bound { column: format!("{}_{stat}", b.column), statistic: None, ..b.clone() };
        out.extend(check_bounds(stats, std::slice::from_ref(&derived)).into_iter().map(|v| Violation {
            bound: k,
            of_statistics: true,
            ..v
        }));
    }
    out
}

/// Every violation, case by case in table order, bounds in file order. Bounds on a
/// statistic are not checked here (see [`check_statistic_bounds`]).
pub fn check_bounds(table: &PeakTable, bounds: &[Bound]) -> Vec<Violation> {
    let mut out = vec![];
    // Each bound's column and clause once, shared by its violations.
    let texts: Vec<(Text, Option<Text>)> =
        bounds.iter().map(|b| (Text::from(b.column.as_str()), b.clause.as_deref().map(Text::from))).collect();
    if table.n_rows() == 0 {
        for (k, _) in bounds.iter().enumerate().filter(|(_, b)| b.statistic.is_none()) {
            out.push(Violation {
                row: None,
                of_statistics: false,
                bound: k,
                column: texts[k].0.clone(),
                breach: Breach::Missing { why: "the table has no rows".into() },
                clause: texts[k].1.clone(),
            });
        }
        return out;
    }
    let mut whys = Interner::default();
    for row in 0..table.n_rows() {
        if !table.ran(row) {
            continue;
        }
        for (k, b) in bounds.iter().enumerate().filter(|(_, b)| b.statistic.is_none()) {
            let value = match table.column(&b.column) {
                None => Err(format!("the table has no column `{}`", b.column)),
                Some(crate::report::table::ColumnData::Number(v)) => match v.get(row) {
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
                    row: Some(row),
                    of_statistics: false,
                    bound: k,
                    column: texts[k].0.clone(),
                    breach,
                    clause: texts[k].1.clone(),
                })
            };
            if let Some(limit) = b.max_change {
                match change_of(table, &b.column, row) {
                    Err(why) => push(Breach::Missing { why: whys.text(&why) }),
                    Ok(Some(change)) if change.abs() > limit => push(Breach::Unconverged { change, limit }),
                    Ok(_) => {}
                }
            }
            match value {
                Err(_) if b.min.is_none() && b.max.is_none() => {}
                Err(why) => push(Breach::Missing { why: whys.text(&why) }),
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

/// The change of `column` in row `row` between the case's solution and its finer one:
/// `None` where the case was not verified (not in the sample, or the column empty);
/// an error if the table has no change column (its cases were solved once).
fn change_of(table: &PeakTable, column: &str, row: usize) -> Result<Option<f64>, String> {
    let name = format!("{column}_change");
    match table.numbers(&name) {
        None => Err(format!(
            "the table has no column `{name}`: its cases were solved once, so max_change cannot be checked (run.verify)"
        )),
        Some(changes) => Ok(changes.get(row).filter(|c| !c.is_nan())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::table::Numbers;
    use crate::response::schema::Status;

    /// A table of `n` cases, each with `bridge_disp_mm` = its row number, the last one
    /// empty.
    fn table(n: usize) -> PeakTable {
        let names: Vec<Option<Text>> = (0..n).map(|r| Some(Text::from(format!("case {r}")))).collect();
        let disp: Numbers = (0..n).map(|r| (r + 1 < n).then_some(r as f64)).collect();
        PeakTable {
            columns: vec![
                ("case".into(), ColumnData::Text(names)),
                ("bridge_disp_mm".into(), ColumnData::Number(disp)),
                ("status".into(), ColumnData::Text(vec![Some(Status::Ok.as_str().into()); n])),
            ],
        }
    }

    #[test]
    fn max_change_fails_the_verified_rows_that_move_too_much_and_needs_a_change_column() {
        let mut t = table(4);
        // Rows 0..3: moves 1 %, 10 %, from zero to something, not verified.
        let changes: Numbers = [Some(0.01), Some(-0.10), Some(f64::INFINITY), None].into_iter().collect();
        let bound = Bound {
            column: "bridge_disp_mm".into(),
            max: None,
            min: None,
            statistic: None,
            max_change: Some(0.05),
            clause: None,
        };
        let none = check_bounds(&t, std::slice::from_ref(&bound));
        assert_eq!(none.len(), 4, "no change column: every row that ran cannot be checked");
        assert!(none.iter().all(|v| matches!(v.breach, Breach::Missing { .. })));
        t.columns.push(("bridge_disp_mm_change".into(), ColumnData::Number(changes)));
        let v = check_bounds(&t, &[bound]);
        let rows: Vec<Option<usize>> = v.iter().map(|v| v.row).collect();
        assert_eq!(rows, [Some(1), Some(2)]);
        assert_eq!(v[0].breach, Breach::Unconverged { change: -0.10, limit: 0.05 });
        assert!(v[0].to_string().contains("changes by -10.0 %"), "{}", v[0]);
        assert!(v[1].to_string().contains("inf % (from zero)"), "{}", v[1]);
    }

    #[test]
    fn violations_name_their_rows_and_share_their_bounds_texts() {
        let t = table(5);
        let bound = Bound {
            column: "bridge_disp_mm".into(),
            max: Some(-1.0),
            min: None,
            statistic: None,
            max_change: None,
            clause: Some("made up".into()),
        };
        let v = check_bounds(&t, &[bound.clone(), bound]);
        // Every row breaks both bounds: four values above, one missing.
        assert_eq!(v.len(), 10);
        let labels = CaseLabels::of(&t, None);
        for (k, v) in v.iter().enumerate() {
            let row = k / 2;
            assert_eq!((v.row, v.of_statistics), (Some(row), false));
            assert_eq!(labels.case(v), Some(format!("case {row}")));
            assert_eq!(v.value(), (row < 4).then_some(row as f64));
        }
        // A bound's violations share its texts (rows 0, 1: the first bound's, then the second's).
        let shared = |get: &dyn Fn(&Violation) -> Text| {
            v.iter().skip(2).all(|w| std::sync::Arc::ptr_eq(&get(w), &get(&v[w.bound])))
        };
        assert!(shared(&|v| v.column.clone()));
        assert!(shared(&|v| v.clause.clone().unwrap()));
        let why = |v: &Violation| match &v.breach {
            Breach::Missing { why } => Some(why.clone()),
            _ => None,
        };
        let (a, b) = (why(&v[8]).unwrap(), why(&v[9]).unwrap());
        assert!(std::sync::Arc::ptr_eq(&a, &b), "one text for one reason");
        assert!(a.contains("empty"), "{a}");
        // A violation is its row and shared texts, whatever the names' length.
        assert_eq!(std::mem::size_of::<Violation>(), 88);
    }
}
