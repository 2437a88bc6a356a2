//! The peak table filled a case at a time as a run's cases end ([`TableRows`]), from
//! each case's row of numbers: `vtb run` holds no outcome, each outcome
//! (about 2.5 KB with its [`CasePeaks`]) dropped once its row is filled and its record is
//! in the journal (`docs/benchmarks.md`, "Memory at the case limit"). `vtb merge` and
//! `--resume` fill it the same way, reading one record at a time.
//!
//! Of each row only what the report reads stays in memory: the peaks, the peak window,
//! the status, and the message of a failed row. The rest of the numbers (the
//! peak times, the extra bridge points, each vehicle of a train) and the messages are
//! spilled ([`super::spill`]) and read back a few thousand rows at a time when the table's files
//! are written ([`FilledTable::rows`]), so that what a run holds per case does not grow
//! with the table's width (`docs/benchmarks.md`, "The table spilled").

use super::number::round_time_s;
use super::spill::{RowAt, RowSpill};
use super::{ColumnData, Interner, Numbers, PeakTable, Text};
use crate::response::schema::{
    CaseValue, Column, Fixed, N_CASE_FIXED, PEAK_COLUMNS, POINT_SIGNALS, Status, VEHICLE_SIGNALS, case_fixed_columns,
};
use crate::response::verification::{has_change, relative_change};
use crate::response::{CaseOutcome, CasePeaks};
use crate::study::{Study, StudyCase};
use std::collections::{HashMap, HashSet};

/// Numbers per extra bridge point, one per [`POINT_SIGNALS`].
const PER_POINT: usize = POINT_SIGNALS.len();
/// Numbers per vehicle, one per [`VEHICLE_SIGNALS`].
const PER_VEHICLE: usize = VEHICLE_SIGNALS.len();

/// One number of a row ([`RowNumbers`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cell {
    /// The value of peak column `k` ([`PEAK_COLUMNS`]).
    Peak(usize),
    /// The time (s) of peak column `k`'s value.
    PeakTime(usize),
    /// Fixed column `j` of those each case's peaks fill ([`case_fixed_columns`]).
    Fixed(usize),
    /// Signal `j` of [`POINT_SIGNALS`] of extra bridge point `k` (from 1).
    Point(usize, usize),
    /// Signal `j` of [`VEHICLE_SIGNALS`] of vehicle `k`.
    Vehicle(usize, usize),
    /// The relative change of peak column `k` in the case's finer solution
    /// (`run.verify`): infinite from a zero to something, so kept when infinite.
    Change(usize),
}

/// A case's numbers for the peak table (`NaN` where a cell is empty).
#[derive(Debug, Clone, PartialEq)]
struct RowNumbers {
    /// Each peak column's value, then each one's time (s, rounded to the case's time
    /// step), the fixed columns the case fills ([`N_CASE_FIXED`]), [`PER_POINT`] numbers
    /// per extra bridge point, [`PER_VEHICLE`] per vehicle, and for a verified case each
    /// peak column's change in the finer solution.
    numbers: Box<[f64]>,
    /// Bridge points observed (the first is the main one).
    n_points: usize,
    /// Vehicles of the train.
    n_vehicles: usize,
}

/// Where the extra bridge points' numbers start.
const POINTS_AT: usize = 2 * PEAK_COLUMNS.len() + N_CASE_FIXED;

impl RowNumbers {
    /// The numbers of a case's peaks, with its time step `dt` (s) to round the times to.
    fn of(p: &CasePeaks, dt: f64) -> Self {
        let time = |t: f64| if t.is_finite() { round_time_s(t, dt) } else { f64::NAN };
        let or_nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
        let mut numbers = Vec::with_capacity(
            POINTS_AT + p.bridge_disp.len().saturating_sub(1) * PER_POINT + p.front_wheels.len() * PER_VEHICLE,
        );
        numbers.extend(PEAK_COLUMNS.iter().map(|c| (c.value)(p)));
        numbers.extend(PEAK_COLUMNS.iter().map(|c| time((c.time)(p))));
        numbers.extend(case_fixed_columns().map(|(_, value)| match value {
            CaseValue::Time(t) => time(t(p)),
        }));
        for k in 1..p.bridge_disp.len() {
            numbers.extend(POINT_SIGNALS.iter().map(|s| or_nan((s.value)(p, k))));
        }
        for k in 0..p.front_wheels.len() {
            numbers.extend(VEHICLE_SIGNALS.iter().map(|s| or_nan((s.value)(p, k))));
        }
        if let Some(v) = &p.verification {
            numbers.extend(
                PEAK_COLUMNS.iter().enumerate().map(|(k, c)| relative_change((c.value)(p), v.refined_value(k))),
            );
        }
        Self { numbers: numbers.into_boxed_slice(), n_points: p.bridge_disp.len(), n_vehicles: p.front_wheels.len() }
    }

    /// Where the changes in the finer solution start: after the vehicles' numbers, present
    /// only in a verified case's row (so a study solved once spills no more than before).
    fn changes_at(&self) -> usize {
        POINTS_AT + self.n_points.saturating_sub(1) * PER_POINT + self.n_vehicles * PER_VEHICLE
    }

    /// No numbers: the row of a case that failed.
    fn none() -> Self {
        Self { numbers: Box::default(), n_points: 0, n_vehicles: 0 }
    }

    /// The number `cell`, if it is finite (a change also if it is infinite).
    fn get(&self, cell: Cell) -> Option<f64> {
        let at = match cell {
            Cell::Change(k) => {
                return self.numbers.get(self.changes_at() + k).copied().filter(|v| !v.is_nan());
            }
            Cell::Peak(k) => k,
            Cell::PeakTime(k) => PEAK_COLUMNS.len() + k,
            Cell::Fixed(j) => 2 * PEAK_COLUMNS.len() + j,
            Cell::Point(k, j) => {
                if !(1..self.n_points).contains(&k) {
                    return None;
                }
                POINTS_AT + (k - 1) * PER_POINT + j
            }
            Cell::Vehicle(k, j) => {
                if k >= self.n_vehicles {
                    return None;
                }
                POINTS_AT + self.n_points.saturating_sub(1) * PER_POINT + k * PER_VEHICLE + j
            }
        };
        self.numbers.get(at).copied().filter(|v| v.is_finite())
    }
}

/// What a row keeps out of memory: its numbers and its message (both read back for the
/// files; the report reads the messages of failed rows only, which stay in memory too).
#[derive(Debug, Clone, PartialEq)]
struct SpilledRow {
    numbers: RowNumbers,
    message: Box<str>,
}

impl SpilledRow {
    /// As bytes: four counts (u32, little-endian: numbers, bridge points, vehicles, the
    /// message's bytes), each number's bits, the message's UTF-8.
    fn encode(numbers: &RowNumbers, message: &str, out: &mut Vec<u8>) {
        out.clear();
        for n in [numbers.numbers.len(), numbers.n_points, numbers.n_vehicles, message.len()] {
            out.extend_from_slice(&(n as u32).to_le_bytes());
        }
        for v in &numbers.numbers {
            out.extend_from_slice(&v.to_bits().to_le_bytes());
        }
        out.extend_from_slice(message.as_bytes());
    }

    /// The row [`SpilledRow::encode`] wrote, bit for bit; `None` if `bytes` are not such a row.
    fn decode(bytes: &[u8]) -> Option<Self> {
        let count = |k: usize| -> Option<usize> {
            Some(u32::from_le_bytes(bytes.get(4 * k..4 * k + 4)?.try_into().ok()?) as usize)
        };
        let (len, n_points, n_vehicles, text_len) = (count(0)?, count(1)?, count(2)?, count(3)?);
        let body = bytes.get(16..)?;
        if body.len() != 8 * len + text_len {
            return None;
        }
        let (numbers, text) = body.split_at(8 * len);
        let numbers = numbers
            .chunks_exact(8)
            .map(|b| f64::from_bits(u64::from_le_bytes(b.try_into().unwrap_or([0; 8]))))
            .collect();
        let message = std::str::from_utf8(text).ok()?.into();
        Some(Self { numbers: RowNumbers { numbers, n_points, n_vehicles }, message })
    }
}

/// One case's row of the peak table: what [`TableRows::add`] keeps of an outcome.
#[derive(Debug, Clone, PartialEq)]
struct CaseRow {
    /// `Ok`: the contact-loss note, if a wheel lost contact; `Err`: why the case failed.
    outcome: Result<Option<Box<str>>, Box<str>>,
    numbers: RowNumbers,
    /// A wheel lost contact under a law that does not let go: the model's rigid contact
    /// no longer holds.
    contact_lost: bool,
    /// Wall time of the simulation (s).
    solve_s: f64,
}

impl CaseRow {
    /// The row of `case`'s `outcome`.
    fn of(case: &StudyCase, outcome: &CaseOutcome) -> Self {
        let (outcome_words, numbers, contact_lost) = match &outcome.result {
            Ok(p) => (
                Ok(p.contact_loss_note().map(String::into_boxed_str)),
                RowNumbers::of(p, case.facts.time_step_s),
                p.contact_loss_s > 0.0 && !p.contact_lets_go,
            ),
            Err(e) => (Err(e.clone().into_boxed_str()), RowNumbers::none(), false),
        };
        Self { outcome: outcome_words, numbers, contact_lost, solve_s: outcome.solve_s }
    }
}

/// A study's peak table filled a case at a time, as cases end, in any order: a run holds
/// the columns the report reads and spills the rest ([`TableRows::finish`] makes the
/// table).
#[derive(Debug)]
pub struct TableRows {
    /// Each row's case index, for finding a case's row.
    rows: RowIndex,
    /// A warning every case of the study has is the study's: given once, in the summary
    /// (computed over the whole study, so that a shard's rows are the study's rows).
    study_wide: HashSet<String>,
    /// Each peak column's values, then those of the fixed columns the cases fill.
    peaks: Vec<Numbers>,
    /// Every row's numbers, where they were spilled (`None` for a case not, or not yet, run).
    spill: RowSpill,
    spilled: Vec<Option<RowAt>>,
    /// Some case of the study is solved twice (`run.verify`): the table has a change
    /// column per peak column, held (bounds read them).
    verifies: bool,
    /// The most extra bridge points any case has: a table has as many sets of columns.
    extra_points: usize,
    /// The most vehicles any case has.
    vehicles: usize,
    /// `None` for a case not (yet) run.
    status: Vec<Option<Text>>,
    /// The message of each failed row (the others' are spilled).
    message: Vec<Option<Text>>,
    /// The status and message texts, each once: most rows share theirs.
    texts: Interner,
    /// Rows in which rigid contact did not hold.
    contact_lost: Vec<bool>,
    /// Each row's simulation time (s), summed in row order when the table is finished:
    /// the same sum whatever order the cases ended or a merge read them in, and a case
    /// filled twice counted once.
    solve_s: Vec<f64>,
    /// A row's bytes as it is spilled.
    scratch: Vec<u8>,
}

/// Finds the row of a case index: by bisection when the cases are in index order (a
/// study's, a shard's: 8 bytes a case), else through a map.
#[derive(Debug)]
enum RowIndex {
    Sorted(Vec<usize>),
    Map(HashMap<usize, usize>),
}

impl RowIndex {
    fn of(cases: &[StudyCase]) -> Self {
        if cases.windows(2).all(|w| w[0].index < w[1].index) {
            RowIndex::Sorted(cases.iter().map(|c| c.index).collect())
        } else {
            RowIndex::Map(cases.iter().enumerate().map(|(r, c)| (c.index, r)).collect())
        }
    }

    fn row(&self, index: usize) -> Option<usize> {
        match self {
            RowIndex::Sorted(indices) => indices.binary_search(&index).ok(),
            RowIndex::Map(rows) => rows.get(&index).copied(),
        }
    }
}

/// Where a column of the whole table comes from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// Column `k` of the report's table.
    Report(usize),
    /// Each spilled row.
    Spilled(Spilled),
}

/// A column read from the spilled rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Spilled {
    Number(Cell),
    /// The row's message ("not run" for a row never filled).
    Message,
}

/// The message of a case that never ran.
const NOT_RUN: &str = "not run";

/// A finished [`TableRows`]: the report's table in memory, and every column of the
/// table to write a few thousand rows at a time ([`FilledTable::rows`]).
#[derive(Debug)]
pub struct FilledTable {
    /// The columns the report reads: every column of the table but the peak times, the
    /// extra bridge points and the vehicles of a train (a study's bounds are on peak
    /// columns; `vtb check` reads the files); its `message` column has the failed rows'
    /// messages only.
    pub table: PeakTable,
    /// Every column of the table, in the files' order, and where it comes from.
    columns: Vec<(String, Source)>,
    spill: RowSpill,
    spilled: Vec<Option<RowAt>>,
    /// Indices of the cases in which a wheel lost contact under a law that does not let
    /// go (the model's rigid contact no longer holds), in the cases' order.
    pub contact_lost: Vec<usize>,
    /// Sum of the cases' simulation times (s).
    pub solver_time_s: f64,
}

impl TableRows {
    /// An empty table of `cases` (of `study`), its spilled numbers kept in a buffer.
    pub fn new(study: &Study, cases: &[StudyCase]) -> Self {
        Self::with_spill(study, cases, RowSpill::in_memory())
    }

    /// An empty table of `cases` (of `study`), its spilled numbers kept in a file in
    /// `dir` that has no name (the output folder: a file system with room for the table).
    pub fn spilled_into(study: &Study, cases: &[StudyCase], dir: &std::path::Path) -> std::io::Result<Self> {
        Ok(Self::with_spill(study, cases, RowSpill::in_folder(dir)?))
    }

    fn with_spill(study: &Study, cases: &[StudyCase], spill: RowSpill) -> Self {
        let n = cases.len();
        let verifies = study.cases.iter().any(|c| c.facts.verify.is_some());
        let changes = if verifies { PEAK_COLUMNS.len() } else { 0 };
        Self {
            rows: RowIndex::of(cases),
            study_wide: crate::study::shared_warnings(&study.cases),
            peaks: vec![Numbers::empty(n); PEAK_COLUMNS.len() + N_CASE_FIXED + changes],
            verifies,
            spill,
            spilled: vec![None; n],
            extra_points: 0,
            vehicles: 0,
            status: vec![None; n],
            message: vec![None; n],
            texts: Interner::default(),
            contact_lost: vec![false; n],
            solve_s: vec![0.0; n],
            scratch: vec![],
        }
    }

    /// The rows of `cases` (of `study`) filled with `outcomes`, each matched to its case
    /// by index (an outcome whose case is not among them is left out).
    pub fn filled_with(study: &Study, cases: &[StudyCase], outcomes: &[CaseOutcome]) -> Self {
        let by_index: HashMap<usize, &StudyCase> = cases.iter().map(|c| (c.index, c)).collect();
        let mut rows = Self::new(study, cases);
        for o in outcomes {
            if let Some(c) = by_index.get(&o.index) {
                rows.add(c, o);
            }
        }
        rows
    }

    /// Fills the row of `case` from its `outcome` (a later outcome of one case replaces
    /// an earlier one); a case not of this table is ignored.
    pub fn add(&mut self, case: &StudyCase, outcome: &CaseOutcome) {
        let Some(r) = self.rows.row(case.index) else { return };
        let row = CaseRow::of(case, outcome);
        let p = PEAK_COLUMNS.len();
        for (k, column) in self.peaks.iter_mut().enumerate() {
            let cell = match k {
                k if k < p => Cell::Peak(k),
                k if k < p + N_CASE_FIXED => Cell::Fixed(k - p),
                k => Cell::Change(k - p - N_CASE_FIXED),
            };
            column.set(r, row.numbers.get(cell));
        }
        self.extra_points = self.extra_points.max(row.numbers.n_points.saturating_sub(1));
        self.vehicles = self.vehicles.max(row.numbers.n_vehicles);
        let (status, message) = match &row.outcome {
            Ok(note) => {
                let mut texts: Vec<String> = note.as_deref().map(str::to_string).into_iter().collect();
                texts
                    .extend(case.facts.warnings.iter().map(|w| w.to_string()).filter(|w| !self.study_wide.contains(w)));
                (Status::Ok, texts.join("; "))
            }
            Err(error) => (Status::Failed, error.to_string()),
        };
        SpilledRow::encode(&row.numbers, &message, &mut self.scratch);
        self.spilled[r] = Some(self.spill.push(&self.scratch));
        self.status[r] = Some(self.texts.text(status.as_str()));
        // Only a failed row's message is read by the report (at the case limit the others,
        // a contact-loss note and the case's warnings each, are tens of MB).
        self.message[r] = (status == Status::Failed).then(|| self.texts.text(&message));
        self.contact_lost[r] = row.contact_lost;
        self.solve_s[r] = row.solve_s;
    }

    /// The table of `cases` (of `study`, those [`TableRows::new`] was given), with the
    /// rows filled so far: `case_index`, `case`, the parameter columns, the peak columns
    /// (then one set per extra bridge point and per vehicle of a train), `status`,
    /// `message`, the peak times. A case never filled is a failed row, "not run".
    pub fn finish(self, study: &Study, cases: &[StudyCase]) -> FilledTable {
        /// Where a column of the table is while it is made.
        enum Made {
            Held(ColumnData),
            Spilled(Spilled),
        }
        use Made::Held;
        // The cases' grid points, from which the case and parameter columns are made.
        let grid = crate::study::CaseGrid::of(cases);
        let mut columns: Vec<(String, Made)> = vec![
            (Fixed::CaseIndex.name().into(), Held(ColumnData::Index(cases.iter().map(|c| c.index as u64).collect()))),
            (Fixed::Case.name().into(), Held(ColumnData::Names(crate::study::CaseNames::of(&grid)))),
        ];
        let held = |(name, data): (String, ColumnData)| (name, Held(data));
        columns.extend(super::parameter_columns(study, cases, &grid).into_iter().map(held));
        columns.extend(super::frequency_columns(cases).into_iter().map(held));
        let mut peaks = self.peaks.into_iter();
        for col in PEAK_COLUMNS {
            columns.push((col.name.into(), Held(ColumnData::Number(peaks.next().unwrap_or_default()))));
        }
        let signals = signal_columns(self.extra_points, self.vehicles);
        columns.extend(signals.into_iter().map(|(name, cell)| (name, Made::Spilled(Spilled::Number(cell)))));
        let mut texts = self.texts;
        let mut not_run = |v: Option<Text>, text: &str| Some(v.unwrap_or_else(|| texts.text(text)));
        let (status, failed): (Vec<_>, Vec<_>) = self
            .status
            .into_iter()
            .zip(self.message)
            .map(|(s, m)| match s {
                Some(s) => (Some(s), m),
                None => (not_run(None, Status::Failed.as_str()), not_run(None, NOT_RUN)),
            })
            .unzip();
        columns.push((Fixed::Status.name().into(), Held(ColumnData::Text(status))));
        // The report's table keeps the failed rows' messages; the files have every one.
        let mut report_messages = Some(ColumnData::Text(failed));
        columns.push((Fixed::Message.name().into(), Made::Spilled(Spilled::Message)));
        // Times to the resolution of each case's time step, without float noise.
        for (k, col) in PEAK_COLUMNS.iter().enumerate() {
            columns
                .push((Column::PeakTime(col).name().into_owned(), Made::Spilled(Spilled::Number(Cell::PeakTime(k)))));
        }
        for (fixed, _) in case_fixed_columns() {
            columns.push((fixed.name.into(), Held(ColumnData::Number(peaks.next().unwrap_or_default()))));
        }
        if self.verifies {
            for col in PEAK_COLUMNS {
                let change = peaks.next().unwrap_or_default();
                if has_change(col.name) {
                    columns.push((Column::Change(col).name().into_owned(), Held(ColumnData::Number(change))));
                }
            }
        }
        let mut report = vec![];
        let columns = columns
            .into_iter()
            .map(|(name, column)| match column {
                Held(data) => {
                    report.push((name.clone(), data));
                    (name, Source::Report(report.len() - 1))
                }
                Made::Spilled(Spilled::Message) => {
                    report.push((name.clone(), report_messages.take().unwrap_or(ColumnData::Text(vec![]))));
                    (name, Source::Spilled(Spilled::Message))
                }
                Made::Spilled(spilled) => (name, Source::Spilled(spilled)),
            })
            .collect();
        let contact_lost =
            cases.iter().zip(&self.contact_lost).filter(|(_, lost)| **lost).map(|(c, _)| c.index).collect();
        FilledTable {
            table: PeakTable { columns: report },
            columns,
            spill: self.spill,
            spilled: self.spilled,
            contact_lost,
            solver_time_s: self.solve_s.iter().fold(0.0, |sum, t| sum + t),
        }
    }
}

/// The columns of each extra bridge point's signals (`extra_points` of them), then of each
/// vehicle's of a train of more than one (`vehicles`), with their cells.
fn signal_columns(extra_points: usize, vehicles: usize) -> Vec<(String, Cell)> {
    let mut columns = vec![];
    for point in 1..=extra_points {
        for (j, signal) in POINT_SIGNALS.iter().enumerate() {
            columns.push((Column::Point { point, signal }.name().into_owned(), Cell::Point(point, j)));
        }
    }
    if vehicles > 1 {
        for vehicle in 0..vehicles {
            for (j, signal) in VEHICLE_SIGNALS.iter().enumerate() {
                columns.push((Column::Vehicle { vehicle, signal }.name().into_owned(), Cell::Vehicle(vehicle, j)));
            }
        }
    }
    columns
}

/// The columns `wanted` of the spilled `rows` (empty cells, and "not run", for a row
/// never filled).
fn read_spilled(
    spill: &RowSpill,
    spilled: &[Option<RowAt>],
    rows: std::ops::Range<usize>,
    wanted: &[Spilled],
) -> std::io::Result<Vec<ColumnData>> {
    let n = rows.len();
    let mut texts = Interner::default();
    let mut columns: Vec<ColumnData> = wanted
        .iter()
        .map(|w| match w {
            Spilled::Number(_) => ColumnData::Number(Numbers::empty(n)),
            Spilled::Message => ColumnData::Text(vec![Some(texts.text(NOT_RUN)); n]),
        })
        .collect();
    let mut bytes = vec![];
    for (i, r) in rows.enumerate() {
        let Some(at) = spilled[r] else { continue };
        spill.read(at, &mut bytes)?;
        let row = SpilledRow::decode(&bytes).ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::InvalidData, format!("row {r} of the spilled table is damaged"))
        })?;
        for (column, w) in columns.iter_mut().zip(wanted) {
            match (column, w) {
                (ColumnData::Number(v), Spilled::Number(cell)) => v.set(i, row.numbers.get(*cell)),
                (ColumnData::Text(v), Spilled::Message) => v[i] = Some(texts.text(&row.message)),
                _ => {}
            }
        }
    }
    Ok(columns)
}

impl PeakTable {
    /// The table of `cases` (of `study`) with their `outcomes`, matched by case index:
    /// `case_index`, `case`, the parameter columns, the peak columns (then one set per
    /// extra bridge point and per vehicle of a train), `status`, `message`, the peak times
    /// ([`TableRows`], which a run fills as its cases end).
    pub fn from_outcomes(study: &Study, cases: &[StudyCase], outcomes: &[CaseOutcome]) -> Self {
        let filled = TableRows::filled_with(study, cases, outcomes).finish(study, cases);
        // The spill of a table filled this way is a buffer, which neither fails to take a
        // row nor to give it back.
        filled.whole().expect("a table spilled to memory reads back")
    }
}

impl FilledTable {
    pub fn n_rows(&self) -> usize {
        self.spilled.len()
    }

    /// Every column of the table, for `rows` only.
    pub fn rows(&self, rows: std::ops::Range<usize>) -> std::io::Result<PeakTable> {
        let wanted: Vec<Spilled> = self
            .columns
            .iter()
            .filter_map(|(_, s)| match s {
                Source::Spilled(w) => Some(*w),
                Source::Report(_) => None,
            })
            .collect();
        let mut read = read_spilled(&self.spill, &self.spilled, rows.clone(), &wanted)?.into_iter();
        let columns = self
            .columns
            .iter()
            .map(|(name, source)| {
                let data = match source {
                    Source::Report(k) => self.table.columns[*k].1.slice(rows.clone()),
                    Source::Spilled(_) => read.next().unwrap_or(ColumnData::Text(vec![])),
                };
                (name.clone(), data)
            })
            .collect();
        Ok(PeakTable { columns })
    }

    /// Every column of the table, every row.
    pub fn whole(&self) -> std::io::Result<PeakTable> {
        self.rows(0..self.n_rows())
    }
}
