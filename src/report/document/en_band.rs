//! The governing case of each bound on `bridge_acc_en_ms2` under the other definition of
//! the EN band (modal <-> low-pass): where the two differ by more than
//! [`DEFINITIONS_DIFFER`], the verdict rests on how the band is defined, and the summary
//! says so.

use crate::model::observation::EnBand;
use crate::report::table::PeakTable;
use crate::study::{Bound, StudyCase};
use std::fmt::Write;

/// The relative difference between the two definitions above which the summary warns.
pub const DEFINITIONS_DIFFER: f64 = 0.10;

/// The column whose band is defined two ways.
const EN_COLUMN: &str = "bridge_acc_en_ms2";

/// A case's `bridge_acc_en_ms2` under the other definition of the band, solved again
/// (`None` if it cannot be): given by the caller, which owns the solver.
pub type OtherBand<'a> = &'a (dyn Fn(&StudyCase) -> Option<f64> + Sync);

/// The paragraph for `summary.md`: for each bound on the EN-band acceleration, its
/// governing case (the largest value under a `max`, the smallest under a `min`) under
/// both definitions. Empty without such bounds.
pub fn en_band_definitions(table: &PeakTable, bounds: &[Bound], cases: &[StudyCase], other: OtherBand) -> String {
    let Some(values) = table.numbers(EN_COLUMN) else { return String::new() };
    let mut s = String::new();
    for (k, b) in bounds.iter().enumerate() {
        if b.column != EN_COLUMN || b.statistic.is_some() || (b.max.is_none() && b.min.is_none()) {
            continue;
        }
        let ran = (0..table.n_rows().min(cases.len())).filter(|&r| table.ran(r));
        let governing = ran
            .filter_map(|r| Some((r, values.get(r)?)))
            .max_by(|a, c| if b.max.is_some() { a.1.total_cmp(&c.1) } else { c.1.total_cmp(&a.1) });
        let Some((row, value)) = governing else { continue };
        let case = &cases[row];
        let Some(alternative) = other(case) else { continue };
        let (this, that) = match case.facts.en_band {
            EnBand::Modal => ("of the bridge's modes (`modal`)", "low-passed (`lowpass`)"),
            EnBand::Lowpass => ("low-passed (`lowpass`)", "of the bridge's modes (`modal`)"),
        };
        let difference = (alternative - value) / value.abs();
        let digits = |v: f64| crate::report::table::number::significant(v, 4);
        if s.is_empty() {
            let _ = writeln!(s, "\n### The EN band, defined both ways\n");
        }
        let passes = |v: f64| b.min.is_none_or(|lo| v >= lo) && b.max.is_none_or(|hi| v <= hi);
        let opposite = if passes(value) != passes(alternative) {
            format!(
                ", and the bound {} under the other definition",
                if passes(alternative) { "holds" } else { "fails" }
            )
        } else {
            String::new()
        };
        let verdict = if difference.abs() > DEFINITIONS_DIFFER {
            format!(
                "**the two definitions differ by {:.0} %, more than {:.0} %{opposite}: the verdict rests on how the \
                 band is defined** (README, \"`bridge_acc_en_ms2`\"; `observation.en_band`)",
                100.0 * difference.abs(),
                100.0 * DEFINITIONS_DIFFER
            )
        } else {
            format!("the two agree within {:.0} %", 100.0 * DEFINITIONS_DIFFER)
        };
        let _ = writeln!(
            s,
            "- Bound {} governed by case {}: {} m/s² {this}, {} m/s² {that} ({:+.1} %): {verdict}.",
            k + 1,
            table.case_label(row),
            digits(value),
            digits(alternative),
            100.0 * difference
        );
    }
    s
}
