//! The commands, wired from the library parts. Prints; the library never does.
//!
//! `run` runs a study (with its journal and resume), `merge` checks and joins shard
//! parts, `slurm` writes and submits the job array, `histories` draws time histories
//! and peak charts; what they share (exit codes, loading a study, writing a finished
//! table) is here.

mod histories;
mod merge;
mod run;
mod slurm;

use crate::cli::Command;
use crate::output::{
    atomic::{discard, write_text},
    bounds, parquet, summary,
    table::PeakTable,
};
use crate::study::{Study, StudyError, fingerprint, journal, runner};
use anyhow::{Context, Result, bail};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Exit codes of DESIGN.md section 4.
pub const EXIT_OK: u8 = 0;

pub const EXIT_FAILED: u8 = 1;

pub const EXIT_USAGE: u8 = 2;

pub const EXIT_BOUND: u8 = 3;

/// An error that is the user's input, not a failure of a run.
#[derive(Debug, thiserror::Error)]
#[error(transparent)]
pub struct UsageError(#[from] pub StudyError);

pub fn run(command: Command) -> Result<ExitCode> {
    match command {
        Command::Run { study, out, threads, shard, dry_run, quiet, resume } => {
            run::run_study(&study, run::RunArgs { out, threads, shard, dry_run, quiet, resume })
        }
        Command::Simulate { study, cases, out } => histories::simulate_cases(&study, &cases, out),
        Command::Plot { table, x, y, by, out, bounds } => histories::plot(&table, &x, &y, &by, out, bounds),
        Command::Check { table, bounds } => check(&table, &bounds),
        Command::Merge { dirs, out } => merge::merge(&dirs, &out),
        Command::Slurm { study, out, resources, submit, dry_run } => {
            slurm::slurm_command(&study, out, resources, submit, dry_run)
        }
    }
}

fn load(path: &Path) -> Result<Study> {
    let study = Study::load(path).map_err(UsageError)?;
    // Each kind of warning once, with the first case it concerns and how many it does.
    let mut kinds: Vec<(&'static str, String, usize)> = vec![];
    for c in &study.cases {
        for w in &c.warnings {
            match kinds.iter_mut().find(|(k, _, _)| *k == w.kind()) {
                Some((_, _, n)) => *n += 1,
                None => kinds.push((w.kind(), format!("{w} (case {}", c.name), 1)),
            }
        }
    }
    for (_, text, n) in kinds {
        let others = if n > 1 { format!(" and {} more)", n - 1) } else { ")".into() };
        eprintln!("warning: {text}{others}");
    }
    Ok(study)
}

/// Exit code of a run stopped by SIGINT or SIGTERM (128 + SIGINT, the shell's convention).
pub const EXIT_INTERRUPTED: u8 = 130;

/// Files a finished run writes into its output folder.
const OUTPUT_FILES: [&str; 4] = ["peaks.parquet", "peaks.csv", "summary.md", "manifest.json"];

/// The file of a shard's outcomes, one JSON record per case, that `vtb merge` reads.
pub const OUTCOMES_FILE: &str = "outcomes.jsonl";

/// Facts about how a table was made, for its manifest and summary.
struct RunFacts {
    study_file: String,
    started_unix_s: u64,
    wall_s: f64,
    threads: usize,
    /// More manifest entries.
    extra: serde_json::Value,
    /// Draw the peak charts (not for a shard: its table is a part).
    charts: bool,
    /// Which shard of the study this table is, if it is one.
    shard: Option<(usize, usize)>,
}

/// Writes peaks.parquet, peaks.csv, summary.md and manifest.json (each whole or not at
/// all) for `cases` of `study` and their `outcomes`, and says which cases failed and
/// which bounds were exceeded; returns the exit code of that.
fn write_results(
    out: &Path,
    study: &Study,
    cases: &[crate::study::StudyCase],
    outcomes: &[runner::CaseOutcome],
    run: &RunFacts,
) -> Result<ExitCode> {
    let table = PeakTable::from_outcomes(study, cases, outcomes);
    let violations = bounds::check_bounds(&table, study.bounds());
    let models: Vec<crate::model::Case> = cases.iter().map(|c| c.case.clone()).collect();
    let peak_window = summary::peak_window_words(&models);
    let initial_state = summary::initial_state_words(&models);
    let lost: Vec<&str> = cases
        .iter()
        .filter(|c| {
            outcomes.iter().any(|o| o.index == c.index && o.result.as_ref().is_ok_and(|p| p.contact_loss_s > 0.0))
        })
        .map(|c| c.name.as_str())
        .collect();
    if !lost.is_empty() {
        let shown: Vec<&str> = lost.iter().take(10).copied().collect();
        eprintln!(
            "warning: a wheel lost contact (contact force below zero) in {} case(s): {}{}; rigid contact does not \
             hold past that instant, so their later peaks are outside the model's validity (column contact_loss_s; \
             bound it with max = 0 to fail such cases)",
            lost.len(),
            shown.join(", "),
            if lost.len() > shown.len() { format!(" and {} more", lost.len() - shown.len()) } else { String::new() }
        );
    }
    parquet::write_tables(out, &table)?;
    let head = summary::SummaryHeader {
        name: &study.name,
        description: study.file.description.as_deref(),
        wall_s: run.wall_s,
        threads: run.threads,
        peak_window: &peak_window,
        initial_state: &initial_state,
        shard: run.shard,
    };
    let mut summary_text = summary::summary_markdown(&head, &table, study.bounds(), &violations);
    if run.charts {
        let charts = crate::output::charts::study_charts(&table, &study.columns, study.bounds());
        if !charts.is_empty() {
            let dir = out.join("plots");
            std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
            summary_text.push_str("\n## Charts\n\nPeaks against each swept parameter (PNG beside each SVG):\n\n");
            for (stem, chart) in &charts {
                crate::output::plot::write_chart(&dir.join(stem), chart)?;
                summary_text.push_str(&format!("![{}](plots/{stem}.svg)\n", chart.title));
            }
        }
    }
    write_text(&out.join("summary.md"), &summary_text)?;
    let failed = table.failed_rows();
    let mut manifest = serde_json::json!({
        "study_file": run.study_file,
        "study": study.text,
        "study_fingerprint": fingerprint::study_fingerprint(study),
        "vtb_version": env!("CARGO_PKG_VERSION"),
        "started_unix_s": run.started_unix_s,
        "threads": run.threads,
        "study_cases": study.cases.len(),
        "cases": cases.len(),
        "failed": failed.len(),
        "bound_violations": violations.len(),
        "wall_time_s": run.wall_s,
        "solver_time_s": outcomes.iter().map(|o| o.solve_s).sum::<f64>(),
        "initial_state": "each case's run.initial_state (static_equilibrium unless set)",
        "peak_window": peak_window,
        "contact_loss_cases": lost.len(),
    });
    if let (Some(m), Some(extra)) = (manifest.as_object_mut(), run.extra.as_object()) {
        m.extend(extra.clone());
    }
    write_text(&out.join("manifest.json"), &serde_json::to_string_pretty(&manifest)?)?;
    eprintln!("{} rows, {} failed, {} bound violations", table.n_rows(), failed.len(), violations.len());
    exit_for(&table, &failed, &violations)
}

/// Creates the output folder `dir` (and its parents) if missing; a file in its place is
/// refused with a message that says so.
fn create_out_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!("--out {}: a file is there, not a folder; give a folder (it is created if missing)", dir.display());
    }
    std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("cannot create the folder {}: {e}", dir.display()))
}

/// Holds an exclusive lock on `dir` (flock on the folder itself, released when the
/// process ends however it ends), so two runs never write into one output folder.
fn lock_folder(dir: &Path) -> Result<std::fs::File> {
    let handle = std::fs::File::open(dir).with_context(|| format!("cannot open {}", dir.display()))?;
    match handle.try_lock() {
        Ok(()) => Ok(handle),
        Err(std::fs::TryLockError::WouldBlock) => Err(UsageError(StudyError::Problems {
            path: dir.to_path_buf(),
            problems: vec![crate::study::Problem {
                at: None,
                key: None,
                message: "another vtb run is writing into this folder: wait for it to end, or give another --out"
                    .into(),
            }],
        })
        .into()),
        Err(std::fs::TryLockError::Error(e)) => {
            eprintln!("warning: cannot lock {} ({e}); make sure no other run writes there", dir.display());
            Ok(handle)
        }
    }
}

fn exit_for(table: &PeakTable, failed: &[usize], violations: &[bounds::Violation]) -> Result<ExitCode> {
    let labels = table.case_labels();
    let msgs = table.texts("message").unwrap_or(&[]);
    for &i in failed {
        eprintln!("failed: case {}: {}", labels[i], msgs.get(i).cloned().flatten().unwrap_or_default());
    }
    for v in violations {
        eprintln!("bound exceeded: {v}");
    }
    Ok(ExitCode::from(if !failed.is_empty() {
        EXIT_FAILED
    } else if !violations.is_empty() {
        EXIT_BOUND
    } else {
        EXIT_OK
    }))
}

fn check(table_path: &Path, study_path: &Path) -> Result<ExitCode> {
    let study = load(study_path)?;
    let table = parquet::read_parquet(table_path)?;
    let violations = bounds::check_bounds(&table, study.bounds());
    let failed = table.failed_rows();
    eprintln!(
        "{}: {} rows, {} failed, {} bounds, {} violations",
        table_path.display(),
        table.n_rows(),
        failed.len(),
        study.bounds().len(),
        violations.len()
    );
    exit_for(&table, &failed, &violations)
}
