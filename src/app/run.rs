//! `vtb run`: a study (or a shard of it) with its journal, resume and clean stop.

use super::{EXIT_INTERRUPTED, EXIT_OK, create_out_dir, load, lock_folder, write_results};
use crate::report::table::rows::TableRows;
use crate::report::verdict::warnings::WarningNote;
use crate::report::write::TableFacts;
use crate::report::{StudyFolder, atomic::discard, atomic::write_atomically, folder::FINISHED_FILES};
use crate::run::{journal, runner};
use crate::study::{Study, StudyCase};
use anyhow::{Context, Result, bail};
use std::borrow::Cow;
use std::io::IsTerminal;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

pub(super) struct RunArgs {
    pub(super) out: Option<PathBuf>,
    pub(super) threads: usize,
    pub(super) shard: Option<(usize, usize)>,
    pub(super) dry_run: bool,
    pub(super) verdict: crate::cli::VerdictArgs,
    pub(super) resume: bool,
}

/// The shard from `--shard`, else from a Slurm job array's environment.
fn shard_of(given: Option<(usize, usize)>, quiet: bool) -> Result<Option<(usize, usize)>> {
    if given.is_some() {
        return Ok(given);
    }
    let var = |name: &str| std::env::var(name).ok().filter(|v| !v.is_empty());
    match (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
        (Some(i), Some(n)) => {
            let shard = crate::cli::parse_shard(&format!("{i}/{n}"))
                .map_err(|e| anyhow::anyhow!("SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT = {i}/{n}: {e}"))?;
            if !quiet {
                eprintln!(
                    "note: SLURM_ARRAY_TASK_ID = {i} and SLURM_ARRAY_TASK_COUNT = {n} are set, so this run is shard \
                     {}/{} of the study, not the whole study (give --shard 0/1 to run it all); merge the shards' \
                     folders with `vtb merge DIR... --out DIR`",
                    shard.0, shard.1
                );
            }
            Ok(Some(shard))
        }
        _ => Ok(None),
    }
}

/// Most worker threads per core `--threads` accepts: the cases are compute-bound, so
/// more threads than cores only cost memory and switching.
pub const MAX_THREADS_PER_CORE: usize = 4;

/// The worker count for `--threads` (0 = all cores), refused beyond
/// [`MAX_THREADS_PER_CORE`] per core.
fn thread_count(requested: usize) -> Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let most = MAX_THREADS_PER_CORE * cores;
    match requested {
        0 => Ok(cores),
        n if n > most => bail!(
            "--threads {n}: at most {most} threads on {cores} cores ({MAX_THREADS_PER_CORE} per core); each case \
             runs on one thread, so more threads than cores gain nothing (0 = all cores)"
        ),
        n => Ok(n),
    }
}

pub(super) fn run_command(path: &Path, args: RunArgs) -> Result<ExitCode> {
    let n_threads = thread_count(args.threads)?;
    let study = load(path, args.verdict.quiet)?;
    let shard = shard_of(args.shard, args.verdict.quiet)?;
    let cases = cases_of(path, &study, shard)?;
    if args.dry_run {
        return dry_run(&study, &cases, shard, &args.verdict);
    }
    let default_folder = StudyFolder::default_for(&study.name, shard);
    let folder = args.out.map_or_else(|| default_folder.clone(), StudyFolder::new);
    let mut protected = super::folder_files(&folder);
    protected.push((path.to_path_buf(), "the study file"));
    let junit = super::junit_target(&args.verdict, &protected)?;
    let (_lock, lock_warning) = open_folder(&folder)?;
    let stop = stop_on_signals()?;
    let journal = journal::Journal::create(&folder)
        .with_context(|| format!("cannot record progress in {}", folder.progress_dir().display()))?;
    // The table, filled as cases end: each outcome itself is dropped once its record is in
    // the journal (at the case limit the outcomes would hold hundreds of MB).
    let mut rows = TableRows::spilled_into(&study, &cases, folder.root())
        .with_context(|| format!("cannot keep the table's rows in {}", folder.root().display()))?;
    let (resumed_cases, todo, resume_error): (usize, Cow<[StudyCase]>, _) = if args.resume {
        let (done, todo, error) = resumed(&folder, &cases, &journal, &mut rows, args.verdict.quiet)?;
        (done, Cow::Owned(todo), error)
    } else {
        (0, Cow::Borrowed(&cases[..]), None)
    };
    let rows = Mutex::new(rows);

    let progress = !args.verdict.quiet && std::io::stderr().is_terminal();
    let started = std::time::SystemTime::now();
    let t0 = std::time::Instant::now();
    let options = runner::RunOptions {
        threads: n_threads,
        progress,
        journal: Some(&journal),
        stop: Some(&stop),
        max_batch: max_batch_from_env()?,
    };
    let report = runner::run_cases_into(&todo, options, |i, outcome| {
        rows.lock().unwrap_or_else(|p| p.into_inner()).add(&todo[i], &outcome);
    })?;
    let wall_s = t0.elapsed().as_secs_f64();
    if report.stopped {
        let given_out = (folder != default_folder).then_some(&folder);
        let finished = resumed_cases + report.finished;
        let message = print_interrupted(path, given_out, shard, finished, cases.len(), &folder);
        if args.verdict.json {
            super::print_json(&crate::report::verdict::interrupted_json(&message, EXIT_INTERRUPTED))?;
        }
        return Ok(ExitCode::from(EXIT_INTERRUPTED));
    }
    let facts = TableFacts::of_run(path, started, wall_s, n_threads, shard, resumed_cases);
    let rows = rows.into_inner().unwrap_or_else(|p| p.into_inner());
    let unrecorded = write_outcomes(&folder, &journal, &cases)?;
    let journal_warning = resume_error.or(report.journal_error).map(|e| journal_warning(&e, unrecorded));
    if !args.verdict.quiet {
        eprintln!(
            "{}: {} cases in {wall_s:.2} s ({:.1} cases/s) -> {}",
            study.name,
            cases.len(),
            todo.len() as f64 / wall_s.max(1e-9),
            folder.root().display()
        );
    }
    let mut verdict = write_results(
        &folder,
        &study,
        &cases,
        rows,
        &facts,
        &args.verdict,
        journal_warning.into_iter().chain(lock_warning).collect(),
    )?;
    if let Some(note) = clear_journal(&folder, args.verdict.quiet) {
        verdict.add_warning(&note);
    }
    super::report_verdict(verdict, &args.verdict, junit.as_ref(), wall_s)
}

/// `--dry-run`: the cases listed, nothing run (and so no verdict to give).
fn dry_run(
    study: &Study,
    cases: &[StudyCase],
    shard: Option<(usize, usize)>,
    verdict: &crate::cli::VerdictArgs,
) -> Result<ExitCode> {
    if verdict.json || verdict.junit.is_some() {
        bail!("--dry-run runs nothing, so there is no verdict for --json or --junit: leave them out");
    }
    print_dry_run(study, cases, shard);
    Ok(ExitCode::from(EXIT_OK))
}

/// The progress records removed once the table is written: they have served. One that
/// cannot be removed is a warning (a later `--resume` would reuse its cases), not a
/// failed run.
fn clear_journal(folder: &StudyFolder, quiet: bool) -> Option<WarningNote> {
    let e = journal::clear(folder).err()?;
    let note = WarningNote::of_run("journal", format!("cannot remove {}: {e}", folder.progress_dir().display()));
    if !quiet {
        eprintln!("warning: {}", note.line());
    }
    Some(note)
}

/// The cases this run runs: the study's own, borrowed (a copy would hold every case twice
/// at the 100,000-case limit), or a shard's; a shard without cases is refused.
fn cases_of<'a>(path: &Path, study: &'a Study, shard: Option<(usize, usize)>) -> Result<Cow<'a, [StudyCase]>> {
    let cases: Cow<[StudyCase]> = match shard {
        Some((i, n)) => Cow::Owned(crate::run::shard::shard_cases(study, i, n)),
        None => Cow::Borrowed(&study.cases),
    };
    if let Some((i, n)) = shard
        && cases.is_empty()
    {
        bail!(
            "shard {i}/{n} of {}: the study has {} cases, so this shard has none; use at most {} shards",
            path.display(),
            study.cases.len(),
            study.cases.len()
        );
    }
    Ok(cases)
}

/// The output folder made and locked for this run, with the lock's warning if any. The
/// folder never shows an older run's table as if it were this run's, nor the temporary
/// files of a run killed while writing: those are removed first.
fn open_folder(folder: &StudyFolder) -> Result<(std::fs::File, Option<WarningNote>)> {
    create_out_dir(folder.root())?;
    if !crate::report::target::writable(folder.root()) {
        bail!("--out {}: the folder does not take new files, so no case is run", folder.root().display());
    }
    let locked = lock_folder(folder.root())?;
    for name in FINISHED_FILES {
        let file = folder.root().join(name);
        discard(&file).with_context(|| format!("cannot replace {}", file.display()))?;
    }
    Ok(locked)
}

/// Writes `outcomes.jsonl`: every outcome exactly as computed, in the cases' order, the
/// part a merge reads and what `--resume` on a finished run reuses. Copied from the
/// journal, which holds each case's record as it was written when the case ended.
/// Returns how many finished cases had no record.
fn write_outcomes(folder: &StudyFolder, journal: &journal::Journal, cases: &[StudyCase]) -> Result<usize> {
    let mut unrecorded = 0;
    write_atomically(&folder.outcomes(), |w| {
        unrecorded = journal.copy_records(cases.iter().map(|c| c.index), w)?;
        if cases.is_empty() {
            w.write_all(b"\n")?;
        }
        Ok(())
    })?;
    Ok(unrecorded)
}

/// The warning of a journal that failed (`error`), with the `unrecorded` cases it lost.
fn journal_warning(error: &impl std::fmt::Display, unrecorded: usize) -> WarningNote {
    let e = error;
    WarningNote::of_run(
        "journal",
        match unrecorded {
            0 => format!("{e}: an interruption now would lose finished cases"),
            n => format!(
                "{e}: {n} finished case(s) have no record, so outcomes.jsonl lacks them: `--resume` would run them \
                 again, and `vtb merge` refuses this folder as a part"
            ),
        },
    )
}

/// What a stopped run kept, and the command that goes on with it (printed, and returned).
fn print_interrupted(
    path: &Path,
    given_out: Option<&StudyFolder>,
    shard: Option<(usize, usize)>,
    finished: usize,
    n_cases: usize,
    folder: &StudyFolder,
) -> String {
    let mut resume = format!("vtb run {} --resume", path.display());
    if let Some(out) = given_out {
        resume.push_str(&format!(" --out {}", out.root().display()));
    }
    if let Some((i, n)) = shard {
        resume.push_str(&format!(" --shard {i}/{n}"));
    }
    let message = format!(
        "interrupted: {finished} of {n_cases} cases finished and are kept in {}; no table was written. `{resume}` runs \
         the other {}.",
        folder.progress_dir().display(),
        n_cases - finished
    );
    eprintln!("{message}");
    message
}

/// `--dry-run`: the cases and what each sets, one line each.
fn print_dry_run(study: &Study, cases: &[StudyCase], shard: Option<(usize, usize)>) {
    println!(
        "{}: {} cases{}",
        study.name,
        cases.len(),
        shard.map_or(String::new(), |(i, n)| format!(" (shard {i}/{n})"))
    );
    for c in cases {
        let set: Vec<String> = study
            .columns
            .iter()
            .zip(c.values())
            .filter_map(|(n, v)| v.as_ref().map(|v| format!("{n} = {v}")))
            .collect();
        println!("{:>6}  {}  {}", c.index, c.name(), set.join(", "));
    }
}

/// Fills `rows` with the cases an interrupted (or finished) run of the same models already
/// did, each recorded again in this run's `journal` (so that it holds every case of the
/// table); how many they are, the cases left to run, and the first failure to record
/// one (the run goes on: the journal holds such a line in memory for `outcomes.jsonl`).
/// When this run reused every record the folder had, and each is in its own part file
/// now, the older part files are removed: resuming again reads one copy of each record,
/// and the folder does not grow.
fn resumed(
    folder: &StudyFolder,
    cases: &[StudyCase],
    journal: &journal::Journal,
    rows: &mut TableRows,
    quiet: bool,
) -> Result<(usize, Vec<StudyCase>, Option<String>)> {
    let mut records = journal::index_records(folder, true)
        .with_context(|| format!("cannot read {}", folder.progress_dir().display()))?;
    let torn = records.unusable;
    let (mut done, mut todo, mut first_error) = (0, vec![], None);
    let mut reused: std::collections::HashSet<String> = Default::default();
    for c in cases {
        let fingerprint = crate::study::fingerprint::case_fingerprint(c);
        match records.read(&fingerprint) {
            Some(r) => {
                reused.insert(fingerprint);
                let outcome = r.outcome(c.index);
                if let Err(e) = journal.record(c, &outcome) {
                    first_error.get_or_insert_with(|| {
                        format!("cannot record case {} in {}: {e}", c.name(), journal.path().display())
                    });
                }
                rows.add(c, &outcome);
                done += 1;
            }
            None => todo.push(c.clone()),
        }
    }
    // Only when this run reused every record there is: the others (a case another shard or
    // an edited study had) stay for a later run that needs them.
    let every_record_reused = reused.len() == records.len();
    drop(records);
    if every_record_reused && first_error.is_none() && journal.sync().is_ok() {
        // Best effort: a part file left behind only costs a second copy.
        let _ = journal::remove_other_parts(folder, journal.path());
    }
    if quiet {
        return Ok((done, todo, first_error));
    }
    eprintln!(
        "resuming {}: {} of {} cases already done, {} to run{}",
        folder.root().display(),
        done,
        cases.len(),
        todo.len(),
        if torn > 0 {
            format!(" ({torn} record(s) cut short by an interruption or failing their checksum ignored)")
        } else {
            String::new()
        }
    );
    Ok((done, todo, first_error))
}

/// A flag raised by the first SIGINT or SIGTERM (a clean stop: running cases finish);
/// a second one ends the process at once.
fn stop_on_signals() -> Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(signal, EXIT_INTERRUPTED as i32, Arc::clone(&stop))
            .context("cannot install the signal handler")?;
        signal_hook::flag::register(signal, Arc::clone(&stop)).context("cannot install the signal handler")?;
    }
    Ok(stop)
}

/// `VTB_MAX_BATCH`: cases per batch at most (1 = every case alone, the unbatched path
/// the benchmarks compare against); unset or empty: the default.
fn max_batch_from_env() -> Result<usize> {
    match std::env::var("VTB_MAX_BATCH") {
        Ok(v) if !v.trim().is_empty() => match v.trim().parse::<usize>() {
            Ok(n) if (1..=runner::MAX_BATCH).contains(&n) => Ok(n),
            _ => bail!("VTB_MAX_BATCH = {v:?}: give a whole number from 1 to {}", runner::MAX_BATCH),
        },
        _ => Ok(0),
    }
}
