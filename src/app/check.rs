//! `vtb check`: a study's bounds on a table that exists.

use super::{load, report_verdict, study_warnings};
use crate::cli::VerdictArgs;
use crate::report::verdict::{Verdict, VerdictInputs};
use crate::report::{table::parquet::read_parquet, verdict::bounds::check_bounds};
use anyhow::Result;
use std::path::Path;
use std::process::ExitCode;

pub(super) fn check_command(table_path: &Path, study_path: &Path, args: &VerdictArgs) -> Result<ExitCode> {
    let study = load(study_path, true)?;
    let protected = [(study_path.to_path_buf(), "the study file"), (table_path.to_path_buf(), "the table checked")];
    let junit = super::junit_target(args, &protected)?;
    let table = read_parquet(table_path)?;
    let mut violations = check_bounds(&table, study.bounds());
    let stats = crate::report::table::stats::statistics_table(&table, &study.columns);
    violations.extend(crate::report::verdict::bounds::check_statistic_bounds(stats.as_ref(), study.bounds()));
    if !args.quiet {
        eprintln!(
            "{}: {} rows, {} failed, {} bounds, {} violations",
            table_path.display(),
            table.n_rows(),
            table.failed_rows().len(),
            study.bounds().len(),
            violations.len()
        );
    }
    // The study's warnings are the table's only when the table is that study's (its
    // Parquet metadata says so); a study given for its bounds alone warns of nothing here.
    let meta = crate::report::table::parquet::read_parquet_metadata(table_path)?;
    let fingerprint = meta.iter().find(|(k, _)| k == crate::report::table::parquet::META_FINGERPRINT).map(|(_, v)| v);
    let same_study = fingerprint.is_some_and(|f| *f == crate::study::fingerprint::study_fingerprint(&study));
    let mut warnings = if same_study { study_warnings(&study) } else { vec![] };
    // Tension under rigid contact, as the rows say it (a run warns of it the same way).
    let lost: Vec<usize> = (0..table.n_rows())
        .filter(|&r| {
            table.status(r) == Some(crate::response::schema::Status::Ok)
                && table.message(r).is_some_and(|m| m.contains(crate::response::RIGID_CONTACT_LOSS))
        })
        .collect();
    let first_lost = lost.first().map(|&r| table.case_label(r));
    warnings.extend(crate::report::verdict::warnings::contact_loss_warning(lost.len(), first_lost));
    warnings.extend(crate::report::verdict::warnings::energy_balance_warning(&table));
    warnings.extend(crate::report::verdict::warnings::verdict_flip_warning(&table, study.bounds()));
    if !args.quiet {
        for w in &warnings {
            eprintln!("warning: {}", w.line());
        }
    }
    let mut verdict = Verdict::new(VerdictInputs {
        study: &study.name,
        table: &table,
        stats: stats.as_ref(),
        bounds: study.bounds(),
        violations,
        warnings: &warnings,
        deny_warnings: args.deny_warnings,
    });
    verdict.outputs.insert("table".into(), table_path.display().to_string());
    report_verdict(verdict, args, junit.as_ref(), 0.0)
}
