//! What the peak table keeps of each finished case: its row's numbers, not its
//! [`CasePeaks`].
//!
//! A run turns each outcome into a [`CaseRow`] as its case ends and drops the outcome
//! (its record is in the journal). A row is about 0.4 KB against 2.5 KB for the outcome:
//! at the 100,000-case limit that is 40 MB instead of 250 MB held to the end of the run
//! (`docs/benchmarks.md`, "Memory at the case limit").

use super::number::round_time_s;
use crate::response::columns::PEAK_COLUMNS;
use crate::response::{CaseOutcome, CasePeaks, Extremes};
use crate::study::StudyCase;

/// Numbers per extra bridge point: displacement (mm), acceleration and EN-band
/// acceleration (m/s²).
const PER_POINT: usize = 3;
/// Numbers per vehicle: car body displacement (mm) and acceleration (m/s²), largest and
/// smallest contact force over its wheels (kN).
const PER_VEHICLE: usize = 4;

/// One case's row of the peak table, as numbers; `NaN` where a cell is empty.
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

/// The rows of `outcomes`, each with its case (matched by index) from `cases`; an outcome
/// whose case is not among them is left out.
pub fn rows_of(cases: &[StudyCase], outcomes: &[CaseOutcome]) -> Vec<CaseRow> {
    let by_index: std::collections::HashMap<usize, &StudyCase> = cases.iter().map(|c| (c.index, c)).collect();
    outcomes.iter().filter_map(|o| by_index.get(&o.index).map(|c| CaseRow::of(c, o))).collect()
}
