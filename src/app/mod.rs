//! The commands, wired from the library parts. Prints; the library never does.
//!
//! One file per command: `run` (a study, with its journal and resume), `merge` (shard
//! folders checked and joined), `check` (bounds on a table), `simulate` (time histories
//! and their charts), `plot` (a peak against a parameter), `slurm` (the job array). What
//! they share (exit codes, loading a study, reporting a finished table) is here.

mod check;
mod merge;
mod plot;
mod profile;
mod run;
mod simulate;
mod slurm;

use crate::cli::Command;
use crate::cli::VerdictArgs;
use crate::report::StudyFolder;
use crate::report::table::rows::TableRows;
use crate::report::target::{Protected, Target};
use crate::report::verdict::warnings::{WarningNote, case_warnings};
use crate::report::verdict::{Verdict, VerdictInputs};
use crate::report::write::{self, TableFacts};
use crate::study::shared_warnings;
use crate::study::{Problem, Study, StudyCase, StudyError};
use anyhow::{Context, Result, bail};
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

pub use crate::report::verdict::{EXIT_BOUND, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, EXIT_USAGE};

/// An error that is the user's input, not a failure of a run.
#[derive(Debug, thiserror::Error)]
#[error(transparent)]
pub struct UsageError(#[from] pub StudyError);

/// Runs one command; `Ok` carries the exit code of a command that ran (0, 1, 3, 130),
/// `Err` is a usage error or an I/O problem (exit 2).
pub fn execute(command: Command) -> Result<ExitCode> {
    match command {
        Command::Run { study, out, threads, shard, dry_run, verdict, resume } => {
            run::run_command(&study, run::RunArgs { out, threads, shard, dry_run, verdict, resume })
        }
        Command::Simulate { study, cases, out } => simulate::simulate_command(&study, &cases, out),
        Command::Plot { table, x, y, by, out, bounds, force } => {
            plot::plot_command(&table, plot::PlotArgs { x, y, by, out, bounds, force })
        }
        Command::Profile { study, case, out } => profile::profile_command(&study, &case, &out),
        Command::Check { table, bounds, verdict } => check::check_command(&table, &bounds, &verdict),
        Command::Merge { dirs, out, verdict } => merge::merge_command(&dirs, &out, &verdict),
        Command::Slurm { study, out, resources, submit, dry_run } => {
            slurm::slurm_command(&study, out, resources, submit, dry_run)
        }
    }
}

/// Loads a study file and prints each kind of warning about its cases once (unless
/// `quiet`).
fn load(path: &Path, quiet: bool) -> Result<Study> {
    let study = Study::load(path).map_err(UsageError)?;
    if !quiet {
        for note in study_warnings(&study) {
            eprintln!("warning: {}", note.line());
        }
    }
    Ok(study)
}

/// `bridge_acc_en_ms2` of `case` under the other definition of the EN band (modal <->
/// low-pass), solved again once, for the summary's comparison on a bound's governing case
/// (`report::document::en_band`); `None` if it cannot be solved.
fn en_band_the_other_way(case: &StudyCase) -> Option<f64> {
    use crate::model::observation::EnBand;
    let mut model = case.model().ok()?.case().clone();
    model.observation.en_band = match model.observation.en_band {
        EnBand::Modal => EnBand::Lowpass,
        EnBand::Lowpass => EnBand::Modal,
    };
    model.run.verify = None;
    let valid = crate::solve::ValidCase::new(model).ok()?;
    let out = crate::solve::simulate_valid(&valid, &crate::solve::SimulationOptions::default()).ok()?;
    Some(out.peaks.bridge_acc_en_ms2()).filter(|a| a.is_finite())
}

/// Each kind of warning of the study's cases, once.
fn study_warnings(study: &Study) -> Vec<WarningNote> {
    case_warnings(&study.cases, &shared_warnings(&study.cases))
}

/// Writes the finished table of `cases` into `folder`; its verdict (the bounds, the failed
/// cases, the warnings), for [`report_verdict`] once the caller is done. `extra_warnings`
/// are the run's own (a journal that could not be written).
fn write_results(
    folder: &StudyFolder,
    study: &Study,
    cases: &[StudyCase],
    rows: TableRows,
    facts: &TableFacts,
    args: &VerdictArgs,
    extra_warnings: Vec<WarningNote>,
) -> Result<Verdict> {
    let mut written = write::write_results(folder, study, cases, rows, facts, Some(&en_band_the_other_way))?;
    let mut warnings = written.warnings.clone();
    warnings.extend(extra_warnings);
    if !args.quiet {
        // The cases' own warnings were printed when the study was read; those of the run
        // (contact loss, energy balance, verdicts that flip, the journal) are new here.
        let printed: std::collections::HashSet<&str> =
            cases.iter().flat_map(|c| c.facts.warnings.iter().map(|w| w.kind())).collect();
        for w in warnings.iter().filter(|w| !printed.contains(w.kind.as_str())) {
            eprintln!("warning: {}", w.line());
        }
    }
    let mut verdict = Verdict::new(VerdictInputs {
        study: &study.name,
        table: &written.table,
        stats: written.stats.as_ref(),
        bounds: study.bounds(),
        violations: std::mem::take(&mut written.violations),
        warnings: &warnings,
        deny_warnings: args.deny_warnings,
    });
    let path = |p: std::path::PathBuf| p.display().to_string();
    let mut outputs = vec![
        ("folder", path(folder.root().to_path_buf())),
        ("peaks_parquet", path(folder.peaks_parquet())),
        ("peaks_csv", path(folder.peaks_csv())),
        ("summary", path(folder.summary())),
        ("manifest", path(folder.manifest())),
    ];
    if written.stats.is_some() {
        outputs.push(("stats_parquet", path(folder.root().join("stats.parquet"))));
    }
    if facts.charts && folder.plots_dir().is_dir() {
        outputs.push(("plots", path(folder.plots_dir())));
    }
    verdict.outputs.extend(outputs.into_iter().map(|(k, v)| (k.to_string(), v)));
    Ok(verdict)
}

/// Prints the verdict (each bound's line and the verdict line on stderr; with `--json`
/// the document on stdout), writes the `--junit` report; the exit code.
fn report_verdict(mut verdict: Verdict, args: &VerdictArgs, junit: Option<&Target>, time_s: f64) -> Result<ExitCode> {
    let verdict = &mut verdict;
    if let Some(target) = junit {
        // Written as it is made: with a failure per case it is hundreds of MB.
        target
            .write(|w| Ok(verdict.write_junit(time_s, w)?))
            .with_context(|| format!("cannot write the JUnit report {}", target.path().display()))?;
        verdict.outputs.insert("junit".into(), target.path().display().to_string());
    }
    const SHOWN_FAILED: usize = 20;
    for f in verdict.failed_cases.iter().take(if args.quiet { 1 } else { SHOWN_FAILED }) {
        eprintln!("failed: case {}: {}", f.case, f.message);
    }
    let hidden = verdict.failed_cases.len().saturating_sub(if args.quiet { 1 } else { SHOWN_FAILED });
    if hidden > 0 {
        eprintln!("failed: {hidden} more case(s) (summary.md lists them all)");
    }
    if !args.quiet {
        for b in &verdict.bounds {
            eprintln!("{}", b.line());
        }
    }
    eprintln!("{}", verdict.verdict_line());
    if args.json {
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        verdict
            .write_json(&mut out)
            .and_then(|()| writeln!(out))
            .and_then(|()| out.flush())
            .context("cannot write the JSON document to stdout")?;
    }
    Ok(ExitCode::from(verdict.exit_code))
}

/// The `--junit` target of a command, checked before anything runs or is made: never one
/// of `protected`, the files the command reads or writes itself.
fn junit_target(args: &VerdictArgs, protected: &[Protected]) -> Result<Option<Target>> {
    let Some(path) = &args.junit else { return Ok(None) };
    Target::check(path, "--junit", protected).map(Some).map_err(|m| anyhow::anyhow!(m))
}

/// The files of output folder `folder` that a run or a merge writes: what no path named
/// outside it may be.
fn folder_files(folder: &StudyFolder) -> Vec<Protected<'static>> {
    let mut files: Vec<Protected> = crate::report::folder::FINISHED_FILES
        .iter()
        .map(|f| (folder.root().join(f), "a file of the output folder"))
        .collect();
    files.push((folder.outcomes(), "a file of the output folder"));
    for ext in ["parquet", "csv"] {
        let stats = folder.root().join(format!("{}.{ext}", crate::report::table::stats::STATS_STEM));
        files.push((stats, "a file of the output folder"));
    }
    files
}

/// One JSON document on stdout: a stdout that cannot take it (a full device) is an
/// error, not a panic.
fn print_json(document: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{document}").and_then(|()| out.flush()).context("cannot write the JSON document to stdout")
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
/// process ends however it ends), so two runs never write into one output folder; the
/// warning when the filesystem cannot lock.
fn lock_folder(dir: &Path) -> Result<(std::fs::File, Option<WarningNote>)> {
    let handle = std::fs::File::open(dir).with_context(|| format!("cannot open {}", dir.display()))?;
    match handle.try_lock() {
        Ok(()) => Ok((handle, None)),
        Err(std::fs::TryLockError::WouldBlock) => Err(UsageError(StudyError::Problems {
            path: dir.to_path_buf(),
            problems: vec![Problem {
                at: None,
                key: None,
                message: "another vtb run is writing into this folder: wait for it to end, or give another --out"
                    .into(),
            }],
        })
        .into()),
        // A filesystem without locks: the run goes on, and the verdict carries the warning.
        Err(std::fs::TryLockError::Error(e)) => Ok((
            handle,
            Some(WarningNote {
                kind: "lock".into(),
                text: format!("cannot lock {} ({e}); make sure no other run writes there", dir.display()),
                cases: 0,
                first_case: String::new(),
                every_case: false,
            }),
        )),
    }
}
