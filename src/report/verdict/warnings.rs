//! The warnings of a study's cases, each kind given once: on the console, in
//! `summary.md`, in `--json` and `--junit`. A warning that every case of the study has,
//! word for word, is the study's (the time step of a study with one step, say) and is not
//! copied into every row's `message`; one that only some cases have, or that differs
//! from case to case, is case-specific and stays in those rows.

use crate::solve::ENERGY_WARNING_RATIO;
use crate::study::StudyCase;
use std::collections::HashSet;

/// One kind of warning over the cases of a study (as `--json` gives it, too).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WarningNote {
    /// A stable name of the kind (e.g. `coarse_for_frequency`).
    pub kind: String,
    /// The warning of the first case that has it.
    pub text: String,
    /// How many cases have it.
    pub cases: usize,
    /// The name of the first case that has it.
    pub first_case: String,
    /// Every case of the study has it, in the same words.
    pub every_case: bool,
}

impl WarningNote {
    /// A warning about the run itself (its journal, its folder), not about cases.
    pub fn of_run(kind: &str, text: String) -> Self {
        Self { kind: kind.into(), text, cases: 0, first_case: String::new(), every_case: false }
    }

    /// One line for the console: the text, where it applies.
    pub fn line(&self) -> String {
        if self.cases == 0 {
            self.text.clone()
        } else if self.every_case {
            format!("{} (every case)", self.text)
        } else if self.cases > 1 {
            format!("{} (case {} and {} more)", self.text, self.first_case, self.cases - 1)
        } else {
            format!("{} (case {})", self.text, self.first_case)
        }
    }
}

/// Each kind of warning of `cases`, in the order first met; `study_wide` are the texts
/// every case of the study has ([`crate::study::shared_warnings`] of the study's cases).
pub fn case_warnings(cases: &[StudyCase], study_wide: &HashSet<String>) -> Vec<WarningNote> {
    let shared = study_wide;
    let mut notes: Vec<WarningNote> = vec![];
    for c in cases {
        for w in &c.facts.warnings {
            match notes.iter_mut().find(|n| n.kind == w.kind()) {
                Some(n) => n.cases += 1,
                None => {
                    let text = w.to_string();
                    notes.push(WarningNote {
                        kind: w.kind().to_string(),
                        every_case: shared.contains(&text),
                        text,
                        cases: 1,
                        first_case: c.name(),
                    })
                }
            }
        }
    }
    notes
}

/// The warning for the `cases` in which a wheel went into tension under rigid contact,
/// the first of them by name; `None` when there are none. Each such row's `message` says
/// when and where.
pub fn contact_loss_warning(cases: usize, first_case: Option<String>) -> Option<WarningNote> {
    Some(WarningNote {
        kind: "contact_loss".into(),
        text: "a wheel lost contact (contact force below zero): rigid contact does not hold past that instant, so \
               the case's later peaks are outside the model's validity (column contact_loss_s; bound it with max = 0 \
               to fail such cases)"
            .into(),
        cases,
        first_case: first_case?,
        every_case: false,
    })
}

/// The warning for the sound rows whose energy balance is off by more than
/// [`ENERGY_WARNING_RATIO`] (column `energy_balance_error`): their step is too coarse for
/// the balance to close. `None` when there are none.
pub fn energy_balance_warning(table: &crate::report::table::PeakTable) -> Option<WarningNote> {
    let errors = table.numbers("energy_balance_error")?;
    if !table.has_status() {
        return None;
    }
    let ok = |r| table.status(r) == Some(crate::response::schema::Status::Ok);
    let mut off = (0..table.n_rows()).filter(|&r| ok(r) && errors.get(r).is_some_and(|e| e > ENERGY_WARNING_RATIO));
    let first = off.next()?;
    let worst = (0..table.n_rows()).filter_map(|r| errors.get(r)).fold(0.0, f64::max);
    Some(WarningNote {
        kind: "energy_balance".into(),
        text: format!(
            "the energy balance does not close to {:.0} % (column energy_balance_error, worst {worst:.3}): the \
             solution made up that share of the energy the system held, so its step is too coarse for the \
             peaks (rail accelerations first); halve run.time_step_s and compare, or bound energy_balance_error \
             (docs/stability.md)",
            100.0 * ENERGY_WARNING_RATIO
        ),
        cases: 1 + off.count(),
        first_case: table.case_label(first),
        every_case: false,
    })
}

/// The bound checks whose verdict differs between a verified case's solution and its
/// finer one (`run.verify`), as (row, bound index, value, finer value), in row order.
/// The finer value is the table's value and change taken back
/// ([`crate::response::verification::refined_of`]); from a zero it is the nearest value
/// on the change's side, so that `contact_loss_s <= 0` flips when only the finer solution
/// loses contact.
pub fn verdict_flips(
    table: &crate::report::table::PeakTable,
    bounds: &[crate::study::Bound],
) -> Vec<(usize, usize, f64, f64)> {
    let mut flips = vec![];
    let checked: Vec<(usize, &crate::study::Bound, _, _)> = bounds
        .iter()
        .enumerate()
        .filter(|(_, b)| b.statistic.is_none() && (b.min.is_some() || b.max.is_some()))
        .filter_map(|(k, b)| Some((k, b, table.numbers(&b.column)?, table.numbers(&format!("{}_change", b.column))?)))
        .collect();
    if checked.is_empty() {
        return flips;
    }
    let passes = |b: &crate::study::Bound, v: f64| b.min.is_none_or(|lo| v >= lo) && b.max.is_none_or(|hi| v <= hi);
    for row in (0..table.n_rows()).filter(|&r| table.ran(r)) {
        for (k, b, values, changes) in &checked {
            let (Some(value), Some(change)) = (values.get(row), changes.get(row)) else { continue };
            if !value.is_finite() || change.is_nan() {
                continue;
            }
            let finer = match crate::response::verification::refined_of(value, change) {
                f if f.is_finite() => f,
                _ => f64::MIN_POSITIVE.copysign(change),
            };
            if passes(b, value) != passes(b, finer) {
                flips.push((row, *k, value, finer));
            }
        }
    }
    flips
}

/// The warning for the verified cases in which some bound's verdict differs between the
/// case's solution and its finer one ([`verdict_flips`]); `None` when there are none.
pub fn verdict_flip_warning(
    table: &crate::report::table::PeakTable,
    bounds: &[crate::study::Bound],
) -> Option<WarningNote> {
    let flips = verdict_flips(table, bounds);
    let &(row, k, value, finer) = flips.first()?;
    let mut rows: Vec<usize> = flips.iter().map(|f| f.0).collect();
    rows.dedup();
    let digits = |v: f64| crate::report::table::number::significant(v, 4);
    Some(WarningNote {
        kind: "verdict_flip".into(),
        text: format!(
            "a bound's verdict differs between the case's solution and its finer one (run.verify), e.g. {} = {} \
             against {} finer (bound {}): the verdict rests on the discretisation; refine run.time_step_s (or \
             run.element_length_m) until both solutions agree, or bound the change with max_change",
            bounds[k].column,
            digits(value),
            digits(finer),
            k + 1
        ),
        cases: rows.len(),
        first_case: table.case_label(row),
        every_case: false,
    })
}
