//! The peaks of a study as a table: one row per case, the parameter columns first, then
//! the peak columns of DESIGN.md section 3, then status, message and peak times.
//!
//! Kept as plain columns here; [`parquet`] alone turns it into files. Beside it: the
//! rows filled a case at a time as a run's cases end ([`rows`]) with what they keep out of
//! memory ([`spill`]), the statistics table over random-track samples ([`stats`]), the
//! columns' units and words ([`column_meta`]), numbers as people read them ([`number`]).

pub mod column_meta;
pub mod number;
#[cfg(feature = "tables")]
pub mod parquet;
pub mod rows;
pub mod spill;
pub mod stats;

use crate::response::schema::{Column, Fixed, Status};
use crate::study::{AxisValue, CaseGrid, CaseNames, CaseValues, Param, Study, StudyCase};
use std::borrow::Cow;

#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    Index(Vec<u64>),
    Number(Numbers),
    Text(Vec<Option<Text>>),
    /// The `case` column of a study's own table: each name made when it is read, so that
    /// a table holds no names ([`ColumnData::slice`] and the files give them as text).
    Names(CaseNames),
    /// A parameter column of a study's own table: each case's value made when it is
    /// read, as words or as numbers ([`ColumnData::materialized`]).
    Values {
        values: CaseValues,
        words: bool,
    },
}

/// A cell of words. Shared, not copied: a column holds few distinct texts (a status, an
/// irregularity kind, a warning), and the case names are the study's own, so that at the
/// 100,000-case limit a text column costs 16 bytes a row, not a string each.
pub type Text = std::sync::Arc<str>;

/// The same text for the same words: each distinct text of a column once.
#[derive(Debug, Default)]
pub struct Interner(std::collections::HashSet<Text>);

impl Interner {
    pub fn text(&mut self, words: &str) -> Text {
        if let Some(t) = self.0.get(words) {
            return t.clone();
        }
        let t: Text = words.into();
        self.0.insert(t.clone());
        t
    }
}

/// A column of numbers, each cell a number or empty, in 8 bytes a cell (an
/// `Option<f64>` takes 16): an empty cell is one NaN bit pattern that arithmetic never
/// makes, so every number, a NaN read from a file included, is kept as it is. At the
/// 100,000-case limit this halves the table's 40-odd numeric columns, 35 MB.
#[derive(Debug, Clone, Default)]
pub struct Numbers(Vec<f64>);

/// The bits of an empty cell: a signalling NaN with a payload of 1, which no operation
/// on numbers returns (they give quiet NaNs).
const EMPTY_BITS: u64 = 0x7ff4_0000_0000_0001;

impl Numbers {
    /// `n` empty cells.
    pub fn empty(n: usize) -> Self {
        Self(vec![f64::from_bits(EMPTY_BITS); n])
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Cell `r`: `None` if it is empty or past the end.
    pub fn get(&self, r: usize) -> Option<f64> {
        self.0.get(r).copied().filter(|v| v.to_bits() != EMPTY_BITS)
    }

    /// Sets cell `r`.
    pub fn set(&mut self, r: usize, value: Option<f64>) {
        self.0[r] = cell(value);
    }

    /// The cells in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Option<f64>> + Clone + '_ {
        (0..self.0.len()).map(|r| self.get(r))
    }

    /// Cells `rows`.
    pub fn slice(&self, rows: std::ops::Range<usize>) -> impl ExactSizeIterator<Item = Option<f64>> + '_ {
        rows.map(|r| self.get(r))
    }
}

fn cell(value: Option<f64>) -> f64 {
    value.unwrap_or(f64::from_bits(EMPTY_BITS))
}

impl FromIterator<Option<f64>> for Numbers {
    fn from_iter<I: IntoIterator<Item = Option<f64>>>(cells: I) -> Self {
        Self(cells.into_iter().map(cell).collect())
    }
}

impl PartialEq for Numbers {
    /// Cell by cell, as `Option<f64>` compares (a NaN equals nothing).
    fn eq(&self, other: &Self) -> bool {
        self.iter().eq(other.iter())
    }
}

/// A column of no cells, for a missing one.
pub static NO_NUMBERS: Numbers = Numbers(Vec::new());

impl ColumnData {
    pub fn len(&self) -> usize {
        match self {
            ColumnData::Index(v) => v.len(),
            ColumnData::Number(v) => v.len(),
            ColumnData::Text(v) => v.len(),
            ColumnData::Names(v) => v.len(),
            ColumnData::Values { values, .. } => values.len(),
        }
    }

    /// Whether the cells are words (text, names, a parameter of words).
    pub fn is_words(&self) -> bool {
        matches!(self, ColumnData::Text(_) | ColumnData::Names(_) | ColumnData::Values { words: true, .. })
    }

    /// The column with every cell made: names and parameter values as the text or
    /// numbers the files hold, the other columns as they are.
    pub fn materialized(&self) -> Cow<'_, ColumnData> {
        match self {
            ColumnData::Names(_) | ColumnData::Values { .. } => Cow::Owned(self.slice(0..self.len())),
            _ => Cow::Borrowed(self),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell `r` as words, for a label: a text as it is, a name made, a number printed;
    /// `None` past the end (an empty text is empty words).
    pub fn label(&self, r: usize) -> Option<String> {
        (r < self.len()).then(|| match self {
            ColumnData::Index(v) => v[r].to_string(),
            ColumnData::Number(v) => v.get(r).map_or(String::new(), |x| x.to_string()),
            ColumnData::Text(v) => v[r].as_deref().unwrap_or_default().to_string(),
            ColumnData::Names(v) => v.get(r).unwrap_or_default(),
            ColumnData::Values { values, words: true } => values.get(r).map_or(String::new(), |v| v.to_string()),
            ColumnData::Values { values, words: false } => match values.get(r) {
                Some(AxisValue::Number(x)) => x.to_string(),
                _ => String::new(),
            },
        })
    }

    /// Cells `rows`, as a column of their own (names made into text).
    pub fn slice(&self, rows: std::ops::Range<usize>) -> Self {
        match self {
            ColumnData::Index(v) => ColumnData::Index(v[rows].to_vec()),
            ColumnData::Number(v) => ColumnData::Number(v.slice(rows).collect()),
            ColumnData::Text(v) => ColumnData::Text(v[rows].to_vec()),
            ColumnData::Names(v) => ColumnData::Text(rows.map(|r| v.get(r).map(Text::from)).collect()),
            ColumnData::Values { values, words: true } => {
                let mut interned = Interner::default();
                ColumnData::Text(rows.map(|r| values.get(r).map(|v| interned.text(&v.to_string()))).collect())
            }
            ColumnData::Values { values, words: false } => ColumnData::Number(
                rows.map(|r| match values.get(r) {
                    Some(AxisValue::Number(x)) => Some(x),
                    _ => None,
                })
                .collect(),
            ),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct PeakTable {
    pub columns: Vec<(String, ColumnData)>,
}

impl PeakTable {
    pub fn n_rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    /// Rows `rows`, as a table of their own.
    pub fn slice(&self, rows: std::ops::Range<usize>) -> Self {
        Self { columns: self.columns.iter().map(|(name, data)| (name.clone(), data.slice(rows.clone()))).collect() }
    }

    /// The column of that name (a parameter's, or one read back from a file).
    pub fn column(&self, name: &str) -> Option<&ColumnData> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// The column `column`, if the table has it.
    pub fn get(&self, column: &Column) -> Option<&ColumnData> {
        self.column(&column.name())
    }

    /// The numbers of column `column`, if the table has it and it holds numbers.
    pub fn numbers_of(&self, column: &Column) -> Option<&Numbers> {
        self.numbers(&column.name())
    }

    fn fixed_texts(&self, fixed: Fixed) -> Option<&[Option<Text>]> {
        self.texts(fixed.name())
    }

    /// Whether the table has a `status` column.
    pub fn has_status(&self) -> bool {
        self.fixed_texts(Fixed::Status).is_some()
    }

    /// Row `r`'s status; `None` without a status column, past the end, or for a cell
    /// that is no status.
    pub fn status(&self, r: usize) -> Option<Status> {
        Status::parse(self.fixed_texts(Fixed::Status)?.get(r)?.as_deref()?)
    }

    /// Whether row `r` holds peaks to check: its status is ok, or the table has no status
    /// column (a table of peaks alone).
    pub fn ran(&self, r: usize) -> bool {
        !self.has_status() || self.status(r) == Some(Status::Ok)
    }

    /// Row `r`'s message, if the table has messages and the cell is not empty.
    pub fn message(&self, r: usize) -> Option<&str> {
        self.fixed_texts(Fixed::Message)?.get(r)?.as_deref()
    }

    pub fn numbers(&self, name: &str) -> Option<&Numbers> {
        match self.column(name)? {
            ColumnData::Number(v) => Some(v),
            _ => None,
        }
    }

    pub fn texts(&self, name: &str) -> Option<&[Option<Text>]> {
        match self.column(name)? {
            ColumnData::Text(v) => Some(v),
            _ => None,
        }
    }

    /// The `case` label of row `r` (its number when the table has no `case` column).
    pub fn case_label(&self, r: usize) -> String {
        self.case_text(r).to_string()
    }

    /// The `case` label of row `r`: a text column's own cell, shared; a study's own
    /// table makes the name when asked.
    pub fn case_text(&self, r: usize) -> Text {
        match self.get(&Column::Fixed(Fixed::Case)) {
            Some(ColumnData::Text(v)) => v.get(r).cloned().flatten().unwrap_or_else(|| "".into()),
            Some(c) => c.label(r).unwrap_or_default().into(),
            None => r.to_string().into(),
        }
    }

    /// The `case` label of each row (for a few rows: [`PeakTable::case_label`] labels one).
    pub fn case_labels(&self) -> Vec<String> {
        (0..self.n_rows()).map(|r| self.case_label(r)).collect()
    }

    /// The rows for which `keep(row)` holds, as a table of their own.
    pub fn rows_where(&self, keep: impl Fn(usize) -> bool) -> Self {
        self.part(|_| true, keep)
    }

    /// The columns `names` (those of them the table has, in its order) of the rows for
    /// which `keep(row)` holds: a chart's few columns, not a copy of the whole table.
    pub fn columns_of_rows_where(&self, names: &[&str], keep: impl Fn(usize) -> bool) -> Self {
        self.part(|name| names.contains(&name), keep)
    }

    fn part(&self, column: impl Fn(&str) -> bool, keep: impl Fn(usize) -> bool) -> Self {
        let rows: Vec<usize> = (0..self.n_rows()).filter(|&r| keep(r)).collect();
        let columns = self
            .columns
            .iter()
            .filter(|(name, _)| column(name))
            .map(|(name, data)| {
                let picked = match data {
                    ColumnData::Index(v) => ColumnData::Index(rows.iter().map(|&r| v[r]).collect()),
                    ColumnData::Number(v) => ColumnData::Number(rows.iter().map(|&r| v.get(r)).collect()),
                    ColumnData::Text(v) => ColumnData::Text(rows.iter().map(|&r| v[r].clone()).collect()),
                    ColumnData::Names(v) => ColumnData::Names(v.pick(rows.iter().copied())),
                    ColumnData::Values { values, words } => {
                        ColumnData::Values { values: values.pick(rows.iter().copied()), words: *words }
                    }
                };
                (name.clone(), picked)
            })
            .collect();
        Self { columns }
    }

    /// Rows whose status is not ok (none without a status column).
    pub fn failed_rows(&self) -> Vec<usize> {
        if !self.has_status() {
            return vec![];
        }
        (0..self.n_rows()).filter(|&r| self.status(r) != Some(Status::Ok)).collect()
    }
}

/// One column per study parameter: words as text, numbers as numbers, empty where a case
/// does not set it; each value made from the case's grid point (`grid`, the points of
/// `cases`) when it is read.
pub(super) fn parameter_columns(study: &Study, cases: &[StudyCase], grid: &CaseGrid) -> Vec<(String, ColumnData)> {
    study
        .columns
        .iter()
        .enumerate()
        .map(|(k, name)| {
            // Words for a named parameter of words, or a model path given words.
            let words =
                Param::parse(name).is_text() || cases.iter().any(|c| matches!(c.value(k), Some(AxisValue::Text(_))));
            (name.clone(), ColumnData::Values { values: CaseValues::of(grid, k), words })
        })
        .collect()
}

/// The bridge's n0 and n3 (`bridge_n0_hz`, `bridge_n3_hz`) in each row when they differ
/// between the cases (a span parameter on an axis); otherwise the manifest holds them.
pub(super) fn frequency_columns(cases: &[StudyCase]) -> Vec<(String, ColumnData)> {
    let f: Vec<_> = cases.iter().map(|c| c.facts.bridge_frequencies).collect();
    if f.windows(2).all(|w| same_frequencies(w[0], w[1])) {
        return vec![];
    }
    vec![
        (Fixed::BridgeN0.name().into(), ColumnData::Number(f.iter().map(|f| f.map(|f| f.n0_hz)).collect())),
        (Fixed::BridgeN3.name().into(), ColumnData::Number(f.iter().map(|f| f.map(|f| f.n3_hz)).collect())),
    ]
}

/// The bridge frequencies all `cases` share, if they share them.
pub fn shared_bridge_frequencies(cases: &[StudyCase]) -> Option<crate::solve::deck_band::BridgeFrequencies> {
    let f: Vec<_> = cases.iter().map(|c| c.facts.bridge_frequencies).collect();
    if f.windows(2).all(|w| same_frequencies(w[0], w[1])) { f.first().copied().flatten() } else { None }
}

/// The modes of the EN band with their damping ratios ([`crate::solve::deck_band::damping_in_band`])
/// when all `cases` share the beam and its damping.
pub fn shared_modes_in_band(cases: &[StudyCase]) -> Option<Vec<(f64, f64)>> {
    let f: Vec<_> = cases.iter().map(|c| c.facts.bridge_frequencies).collect();
    if !f.windows(2).all(|w| w[0] == w[1]) {
        return None;
    }
    crate::solve::deck_band::damping_in_band(cases.first()?.model().ok()?.case())
}

fn same_frequencies(
    a: Option<crate::solve::deck_band::BridgeFrequencies>,
    b: Option<crate::solve::deck_band::BridgeFrequencies>,
) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a.same_frequencies(&b),
        (a, b) => a.is_none() && b.is_none(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_every_value_and_tell_empty_cells_apart() {
        let cells = [Some(1.5), None, Some(f64::NAN), Some(-0.0), Some(f64::INFINITY), None];
        let numbers: Numbers = cells.iter().copied().collect();
        assert_eq!(numbers.len(), cells.len());
        for (r, want) in cells.iter().enumerate() {
            let got = numbers.get(r);
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "cell {r}");
        }
        assert_eq!(numbers.get(cells.len()), None, "past the end");
        // Arithmetic never makes the empty cell's bits.
        let (zero, inf) = (std::hint::black_box(0.0f64), std::hint::black_box(f64::INFINITY));
        let made = [f64::NAN, zero / zero, inf - inf, (zero - 1.0).sqrt(), f64::NAN * inf, zero * inf];
        assert!(made.iter().all(|v| v.to_bits() != EMPTY_BITS));
        assert_eq!(std::mem::size_of_val(&numbers.0[0]), 8);
    }
}
