//! The peak table filled a case at a time as a run's cases end ([`TableRows`]), from
//! each case's row of numbers ([`CaseRow`]): `vtb run` holds the table once and no
//! outcome, each outcome (about 2.5 KB with its [`CasePeaks`]) dropped once its row is
//! filled and its record is in the journal (`docs/benchmarks.md`, "Memory at the case
//! limit"). `vtb merge` and `--resume` fill it the same way, reading one record at a time.

use super::number::round_time_s;
use super::table::{
    ColumnData, Interner, Numbers, PeakTable, STATUS_FAILED, STATUS_OK, Text, WINDOW_END, WINDOW_START,
};
use crate::response::columns::PEAK_COLUMNS;
use crate::response::{CaseOutcome, CasePeaks, Extremes};
use crate::study::{Study, StudyCase};
use std::collections::{HashMap, HashSet};

/// Numbers per extra bridge point: displacement (mm), acceleration and EN-band
/// acceleration (m/s²).
const PER_POINT: usize = 3;
/// Numbers per vehicle: car body displacement (mm) and acceleration (m/s²), largest and
/// smallest contact force over its wheels (kN).
const PER_VEHICLE: usize = 4;

/// One case's row of the peak table, as numbers (`NaN` where a cell is empty): what
/// [`TableRows::add`] copies into the table's columns.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRow {
    /// The case's position in the study's expansion order.
    pub index: usize,
    /// `Ok`: the contact-loss note, if a wheel lost contact; `Err`: why the case failed.
    outcome: Result<Option<Box<str>>, Box<str>>,
    /// For a case that ran: each peak column's value, then each one's time (s, rounded
    /// to the case's time step), the peak window's start and end (s), [`PER_POINT`]
    /// numbers per extra bridge point, [`PER_VEHICLE`] per vehicle.
    numbers: Box<[f64]>,
    /// Bridge points observed (the first is the main one).
    n_points: usize,
    /// Vehicles of the train.
    n_vehicles: usize,
    /// A wheel lost contact under a law that does not let go: the model's rigid contact
    /// no longer holds.
    pub contact_lost: bool,
    /// Wall time of the simulation (s).
    pub solve_s: f64,
}

impl CaseRow {
    /// The row of `case`'s `outcome`.
    pub fn of(case: &StudyCase, outcome: &CaseOutcome) -> Self {
        let dt = case.facts.time_step_s;
        let (outcome_words, numbers, n_points, n_vehicles, contact_lost) = match &outcome.result {
            Ok(p) => (
                Ok(p.contact_loss_note().map(String::into_boxed_str)),
                numbers_of(p, dt),
                p.bridge_disp.len(),
                p.front_wheels.len(),
                p.contact_loss_s > 0.0 && !p.contact_lets_go,
            ),
            Err(e) => (Err(e.clone().into_boxed_str()), Box::default(), 0, 0, false),
        };
        Self {
            index: outcome.index,
            outcome: outcome_words,
            numbers,
            n_points,
            n_vehicles,
            contact_lost,
            solve_s: outcome.solve_s,
        }
    }

    /// Whether the case ran.
    pub fn ran(&self) -> bool {
        self.outcome.is_ok()
    }

    /// The contact-loss note of a case that ran.
    pub fn contact_loss_note(&self) -> Option<&str> {
        self.outcome.as_ref().ok().and_then(|n| n.as_deref())
    }

    /// Why the case failed.
    pub fn error(&self) -> Option<&str> {
        self.outcome.as_ref().err().map(|e| &**e)
    }

    /// Bridge points observed (0 for a failed case).
    pub fn n_points(&self) -> usize {
        self.n_points
    }

    /// Vehicles of the train (0 for a failed case).
    pub fn n_vehicles(&self) -> usize {
        self.n_vehicles
    }

    /// The value of peak column `k` ([`PEAK_COLUMNS`]).
    pub fn peak(&self, k: usize) -> Option<f64> {
        self.cell(k)
    }

    /// The time (s) of peak column `k`'s value.
    pub fn peak_time_s(&self, k: usize) -> Option<f64> {
        self.cell(PEAK_COLUMNS.len() + k)
    }

    /// The peak window's start and end (s).
    pub fn window_s(&self) -> (Option<f64>, Option<f64>) {
        let at = 2 * PEAK_COLUMNS.len();
        (self.cell(at), self.cell(at + 1))
    }

    /// Number `j` (displacement, acceleration, EN-band acceleration) of extra bridge
    /// point `k` (from 1).
    pub fn point(&self, k: usize, j: usize) -> Option<f64> {
        (1..self.n_points).contains(&k).then(|| self.cell(points_at() + (k - 1) * PER_POINT + j)).flatten()
    }

    /// Number `j` (car body displacement, acceleration, largest and smallest contact
    /// force) of vehicle `k`.
    pub fn vehicle(&self, k: usize, j: usize) -> Option<f64> {
        (k < self.n_vehicles).then(|| self.cell(self.vehicles_at() + k * PER_VEHICLE + j)).flatten()
    }

    fn vehicles_at(&self) -> usize {
        points_at() + self.n_points.saturating_sub(1) * PER_POINT
    }

    /// A finite number, or an empty cell.
    fn cell(&self, at: usize) -> Option<f64> {
        self.numbers.get(at).copied().filter(|v| v.is_finite())
    }
}

/// Where the extra bridge points' numbers start.
fn points_at() -> usize {
    2 * PEAK_COLUMNS.len() + 2
}

/// The numbers of a row ([`CaseRow::numbers`]) from a case's peaks, with its time step
/// `dt` (s) to round the times to.
fn numbers_of(p: &CasePeaks, dt: f64) -> Box<[f64]> {
    let time = |t: f64| if t.is_finite() { round_time_s(t, dt) } else { f64::NAN };
    let or_nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let mut numbers = Vec::with_capacity(
        points_at() + p.bridge_disp.len().saturating_sub(1) * PER_POINT + p.front_wheels.len() * PER_VEHICLE,
    );
    numbers.extend(PEAK_COLUMNS.iter().map(|c| (c.value)(p)));
    numbers.extend(PEAK_COLUMNS.iter().map(|c| time((c.time)(p))));
    numbers.extend([time(p.window_start_s), time(p.window_end_s)]);
    for k in 1..p.bridge_disp.len() {
        numbers.extend([
            or_nan(p.bridge_disp.get(k).map(|e| e.max * 1e3)),
            or_nan(p.bridge_acc.get(k).map(|e| e.abs_max().0)),
            or_nan(p.bridge_acc_en.get(k).map(|e| e.abs_max().0)),
        ]);
    }
    for k in 0..p.front_wheels.len() {
        let wheels = || -> Option<&[Extremes]> {
            let (a, b) = (*p.front_wheels.get(k)?, *p.rear_wheels.get(k)?);
            p.contact.get(a..=b)
        };
        numbers.extend([
            or_nan(p.car_body_disp.get(k).map(|e| e.max * 1e3)),
            or_nan(p.car_body_acc.get(k).map(|e| e.abs_max().0)),
            or_nan(wheels().map(|w| w.iter().map(|e| e.max).fold(f64::NEG_INFINITY, f64::max) / 1e3)),
            or_nan(wheels().map(|w| w.iter().map(|e| e.min).fold(f64::INFINITY, f64::min) / 1e3)),
        ]);
    }
    numbers.into_boxed_slice()
}

/// A study's peak table filled a case at a time, as cases end, in any order: a run holds
/// the table's own columns and no outcome ([`TableRows::finish`] makes the table).
#[derive(Debug)]
pub struct TableRows {
    /// Each row's case index, for finding a case's row.
    rows: RowIndex,
    /// A warning every case of the study has is the study's: given once, in the summary
    /// (computed over the whole study, so that a shard's rows are the study's rows).
    study_wide: HashSet<String>,
    /// Each peak column's values, then their times, then the window's start and end.
    peaks: Vec<Numbers>,
    /// The [`PER_POINT`] columns of each extra bridge point, as many as the most any case has.
    points: Vec<[Numbers; PER_POINT]>,
    /// The [`PER_VEHICLE`] columns of each vehicle, as many as the most any case has.
    vehicles: Vec<[Numbers; PER_VEHICLE]>,
    /// `None` for a case not (yet) run.
    status: Vec<Option<Text>>,
    message: Vec<Option<Text>>,
    /// The status and message texts, each once: most rows share theirs.
    texts: Interner,
    /// Rows in which rigid contact did not hold.
    contact_lost: Vec<bool>,
    /// Each row's simulation time (s), summed in row order when the table is finished:
    /// the same sum whatever order the cases ended or a merge read them in, and a case
    /// filled twice counted once.
    solve_s: Vec<f64>,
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

/// A finished [`TableRows`].
#[derive(Debug)]
pub struct FilledTable {
    pub table: PeakTable,
    /// Indices of the cases in which a wheel lost contact under a law that does not let
    /// go (the model's rigid contact no longer holds), in the cases' order.
    pub contact_lost: Vec<usize>,
    /// Sum of the cases' simulation times (s).
    pub solver_time_s: f64,
}

impl TableRows {
    /// An empty table of `cases` (of `study`).
    pub fn new(study: &Study, cases: &[StudyCase]) -> Self {
        let n = cases.len();
        Self {
            rows: RowIndex::of(cases),
            study_wide: super::warnings::shared_warnings(&study.cases),
            peaks: vec![Numbers::empty(n); points_at()],
            points: vec![],
            vehicles: vec![],
            status: vec![None; n],
            message: vec![None; n],
            texts: Interner::default(),
            contact_lost: vec![false; n],
            solve_s: vec![0.0; n],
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
        let n = self.status.len();
        for (k, column) in self.peaks.iter_mut().enumerate() {
            column.set(r, row.cell(k));
        }
        while self.points.len() + 1 < row.n_points {
            self.points.push(std::array::from_fn(|_| Numbers::empty(n)));
        }
        for (k, columns) in self.points.iter_mut().enumerate() {
            for (j, column) in columns.iter_mut().enumerate() {
                column.set(r, row.point(k + 1, j));
            }
        }
        while self.vehicles.len() < row.n_vehicles {
            self.vehicles.push(std::array::from_fn(|_| Numbers::empty(n)));
        }
        for (k, columns) in self.vehicles.iter_mut().enumerate() {
            for (j, column) in columns.iter_mut().enumerate() {
                column.set(r, row.vehicle(k, j));
            }
        }
        let (status, message) = match (row.ran(), row.error()) {
            (true, _) => {
                let mut texts: Vec<String> = row.contact_loss_note().map(str::to_string).into_iter().collect();
                texts
                    .extend(case.facts.warnings.iter().map(|w| w.to_string()).filter(|w| !self.study_wide.contains(w)));
                (STATUS_OK, texts.join("; "))
            }
            (false, error) => (STATUS_FAILED, error.unwrap_or_default().to_string()),
        };
        self.status[r] = Some(self.texts.text(status));
        self.message[r] = Some(self.texts.text(&message));
        self.contact_lost[r] = row.contact_lost;
        self.solve_s[r] = row.solve_s;
    }

    /// The table of `cases` (of `study`, those [`TableRows::new`] was given), with the
    /// rows filled so far: `case_index`, `case`, the parameter columns, the peak columns
    /// (then one set per extra bridge point and per vehicle of a train), `status`,
    /// `message`, the peak times. A case never filled is a failed row, "not run".
    pub fn finish(self, study: &Study, cases: &[StudyCase]) -> FilledTable {
        let mut columns = vec![
            ("case_index".to_string(), ColumnData::Index(cases.iter().map(|c| c.index as u64).collect())),
            ("case".to_string(), ColumnData::Text(cases.iter().map(|c| Some(c.name.clone())).collect())),
        ];
        columns.extend(super::table::parameter_columns(study, cases));
        columns.extend(super::table::frequency_columns(cases));
        let mut peaks = self.peaks.into_iter();
        for col in PEAK_COLUMNS {
            columns.push((col.name.to_string(), ColumnData::Number(peaks.next().unwrap_or_default())));
        }
        for (k, [disp, acc, acc_en]) in self.points.into_iter().enumerate() {
            let k = k + 1;
            columns.push((format!("bridge_p{k}_disp_mm"), ColumnData::Number(disp)));
            columns.push((format!("bridge_p{k}_acc_ms2"), ColumnData::Number(acc)));
            columns.push((format!("bridge_p{k}_acc_en_ms2"), ColumnData::Number(acc_en)));
        }
        // Per vehicle of a train of more than one.
        if self.vehicles.len() > 1 {
            for (k, [disp, acc, max, min]) in self.vehicles.into_iter().enumerate() {
                columns.push((format!("vehicle{k}_car_body_disp_mm"), ColumnData::Number(disp)));
                columns.push((format!("vehicle{k}_car_body_acc_ms2"), ColumnData::Number(acc)));
                columns.push((format!("vehicle{k}_contact_max_kn"), ColumnData::Number(max)));
                columns.push((format!("vehicle{k}_contact_min_kn"), ColumnData::Number(min)));
            }
        }
        let mut texts = self.texts;
        let mut not_run = |v: Option<Text>, text: &str| Some(v.unwrap_or_else(|| texts.text(text)));
        let status = self.status.into_iter().map(|s| not_run(s, STATUS_FAILED)).collect();
        let message = self.message.into_iter().map(|m| not_run(m, "not run")).collect();
        columns.push(("status".into(), ColumnData::Text(status)));
        columns.push(("message".into(), ColumnData::Text(message)));
        // Times to the resolution of each case's time step, without float noise.
        for col in PEAK_COLUMNS {
            columns.push((format!("{}_t_s", col.name), ColumnData::Number(peaks.next().unwrap_or_default())));
        }
        columns.push((WINDOW_START.into(), ColumnData::Number(peaks.next().unwrap_or_default())));
        columns.push((WINDOW_END.into(), ColumnData::Number(peaks.next().unwrap_or_default())));
        let contact_lost =
            cases.iter().zip(&self.contact_lost).filter(|(_, lost)| **lost).map(|(c, _)| c.index).collect();
        FilledTable {
            table: PeakTable { columns },
            contact_lost,
            solver_time_s: self.solve_s.iter().fold(0.0, |sum, t| sum + t),
        }
    }
}
