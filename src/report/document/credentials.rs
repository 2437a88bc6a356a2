//! The "Numerical credentials" section of `summary.md`: how far each peak moved when the
//! cases were solved again finer (`run.verify`), the verdicts that differ between the two
//! solutions, and the energy balance of every case.

use crate::report::table::PeakTable;
use crate::report::verdict::bounds::percent;
use crate::response::schema::{Column, PEAK_COLUMNS};
use crate::response::verification::has_change;
use crate::study::{Bound, StudyCase};
use std::fmt::Write;

/// A change above this is counted in the section's table (5 %).
pub const NOTABLE_CHANGE: f64 = 0.05;

/// Verdict changes listed, at most.
const FLIPS_SHOWN: usize = 20;

/// The section, for a table of `cases` some of which were verified; `None` when none
/// were (a study without `run.verify`).
pub fn credentials_section(table: &PeakTable, bounds: &[Bound], cases: &[StudyCase]) -> Option<String> {
    let verify = cases.iter().find_map(|c| c.facts.verify)?;
    let changes: Vec<(&'static crate::response::schema::PeakColumn, &crate::report::table::Numbers)> = PEAK_COLUMNS
        .iter()
        .filter(|c| has_change(c.name))
        .filter_map(|c| Some((c, table.numbers_of(&Column::Change(c))?)))
        .collect();
    let verified: Vec<usize> =
        (0..table.n_rows()).filter(|&r| table.ran(r) && changes.iter().any(|(_, v)| v.get(r).is_some())).collect();
    let mut s = "\n## Numerical credentials\n\n".to_string();
    let mut refined = vec![];
    if let Some(f) = verify.time_step {
        refined.push(format!("the time step x {f}"));
    }
    if let Some(f) = verify.element_length {
        refined.push(format!("the element length x {f}"));
    }
    let sample = match verify.fraction {
        Some(f) if f < 1.0 => format!(" (a sample of {} % of the cases, seed {})", 100.0 * f, verify.seed),
        _ => String::new(),
    };
    let _ = writeln!(
        s,
        "{} of {} cases{sample} were solved a second time with {} (`run.verify`). Each peak's relative change \
         between the two solutions, (finer - case) / |case|, is the column `<peak>_change`. For a method of order \
         p, halving the step changes a peak by about (1 - 2^-p) of its error, so a change of a few per cent says \
         the case's peak is within about that of the converged value; a change of tens of per cent says it is \
         not converged. A change near a zero peak (the unloading ratio of a smooth track) is large by \
         construction.\n",
        verified.len(),
        table.n_rows(),
        refined.join(" and ")
    );
    let _ = writeln!(s, "| response | largest change | case | cases above {:.0} % |", 100.0 * NOTABLE_CHANGE);
    let _ = writeln!(s, "|---|---|---|---|");
    for (col, values) in &changes {
        let worst =
            verified.iter().filter_map(|&r| Some((r, values.get(r)?))).max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        let Some((row, change)) = worst else { continue };
        let above = verified.iter().filter(|&&r| values.get(r).is_some_and(|c| c.abs() > NOTABLE_CHANGE)).count();
        let _ = writeln!(s, "| {} | {} | {} | {above} |", col.label, percent(change), table.case_label(row));
    }
    let flips = crate::report::verdict::warnings::verdict_flips(table, bounds);
    if flips.is_empty() {
        if bounds.iter().any(|b| b.statistic.is_none() && (b.min.is_some() || b.max.is_some())) {
            let _ = writeln!(s, "\nEvery bound's verdict is the same for both solutions of each verified case.");
        }
    } else {
        let _ = writeln!(
            s,
            "\n**{} bound checks have a different verdict in the finer solution**: the verdict rests on the \
             discretisation there. Refine the case until both agree.\n\n| case | bound | value | finer value |\n\
             |---|---|---|---|",
            flips.len()
        );
        let digits = |v: f64| crate::report::table::number::significant(v, 4);
        for &(row, k, value, finer) in flips.iter().take(FLIPS_SHOWN) {
            let b = &bounds[k];
            let range = match (b.min, b.max) {
                (Some(lo), Some(hi)) => format!("{lo} <= {} <= {hi}", b.column),
                (Some(lo), None) => format!("{} >= {lo}", b.column),
                (_, hi) => format!("{} <= {}", b.column, hi.unwrap_or(f64::INFINITY)),
            };
            let _ = writeln!(s, "| {} | {range} | {} | {} |", table.case_label(row), digits(value), digits(finer));
        }
        if flips.len() > FLIPS_SHOWN {
            let _ = writeln!(s, "\nand {} more (columns `<peak>_change` of peaks.parquet).", flips.len() - FLIPS_SHOWN);
        }
    }
    Some(s)
}
