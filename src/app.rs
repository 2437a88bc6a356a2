//! The commands, wired from the library parts. Prints; the library never does.

use crate::cli::Command;
use crate::output::{atomic::write_text, bounds, parquet, summary, table::PeakTable};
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
            run_study(&study, RunArgs { out, threads, shard, dry_run, quiet, resume })
        }
        Command::Simulate { study, cases, out } => simulate_cases(&study, &cases, out),
        Command::Plot { table, x, y, by, out, bounds } => plot(&table, &x, &y, &by, out, bounds),
        Command::Check { table, bounds } => check(&table, &bounds),
        Command::Merge { dirs, out } => merge(&dirs, &out),
        Command::Slurm { study, out, resources, submit, dry_run } => {
            let study_file = study;
            let study = load(&study_file)?;
            let out = out.unwrap_or_else(|| PathBuf::from("results").join(&study.name));
            let job = crate::slurm::ArrayJob {
                name: study.name.clone(),
                vtb: std::env::current_exe().context("cannot find the vtb binary's own path")?,
                study: std::fs::canonicalize(&study_file)
                    .with_context(|| format!("cannot resolve {}", study_file.display()))?,
                out: std::path::absolute(&out).with_context(|| format!("cannot resolve {}", out.display()))?,
                cases: study.cases.len(),
                resources,
            };
            slurm_command(&job, submit, dry_run)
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

pub struct RunArgs {
    pub out: Option<PathBuf>,
    pub threads: usize,
    pub shard: Option<(usize, usize)>,
    pub dry_run: bool,
    pub quiet: bool,
    pub resume: bool,
}

/// The shard from `--shard`, else from a Slurm job array's environment.
fn shard_of(given: Option<(usize, usize)>) -> Result<Option<(usize, usize)>> {
    if given.is_some() {
        return Ok(given);
    }
    let var = |name: &str| std::env::var(name).ok().filter(|v| !v.is_empty());
    match (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
        (Some(i), Some(n)) => {
            let shard = crate::cli::parse_shard(&format!("{i}/{n}"))
                .map_err(|e| anyhow::anyhow!("SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT = {i}/{n}: {e}"))?;
            Ok(Some(shard))
        }
        _ => Ok(None),
    }
}

fn run_study(path: &Path, args: RunArgs) -> Result<ExitCode> {
    let study = load(path)?;
    let shard = shard_of(args.shard)?;
    let cases = match shard {
        Some((i, n)) => study.shard(i, n),
        None => study.cases.clone(),
    };
    if args.dry_run {
        println!(
            "{}: {} cases{}",
            study.name,
            cases.len(),
            shard.map_or(String::new(), |(i, n)| format!(" (shard {i}/{n})"))
        );
        for c in &cases {
            let set: Vec<String> = study
                .columns
                .iter()
                .zip(&c.values)
                .filter_map(|(n, v)| v.as_ref().map(|v| format!("{n} = {v}")))
                .collect();
            println!("{:>6}  {}  {}", c.index, c.name, set.join(", "));
        }
        return Ok(ExitCode::from(EXIT_OK));
    }
    let out = args.out.unwrap_or_else(|| {
        let base = PathBuf::from("results").join(&study.name);
        match shard {
            Some((i, n)) => base.join(format!("shard-{i}-of-{n}")),
            None => base,
        }
    });
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let _lock = lock_folder(&out)?;
    // The folder never shows an older run's table as if it were this run's, nor the
    // temporary files of a run killed while writing.
    if let Ok(entries) = std::fs::read_dir(&out) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.')
                && name.ends_with(".tmp")
                && OUTPUT_FILES.iter().any(|f| name.starts_with(&format!(".{f}.")))
            {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    for name in OUTPUT_FILES {
        match std::fs::remove_file(out.join(name)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(e).with_context(|| format!("cannot replace {}", out.join(name).display()));
            }
            _ => {}
        }
    }

    // Cases an interrupted run of the same models already finished.
    let mut done: Vec<runner::CaseOutcome> = vec![];
    let mut todo: Vec<crate::study::StudyCase> = cases.clone();
    if args.resume {
        let (records, torn) = journal::read_records(&out)
            .with_context(|| format!("cannot read {}", journal::progress_dir(&out).display()))?;
        todo.clear();
        for c in &cases {
            match records.get(&fingerprint::case_fingerprint(c)) {
                Some(r) => done.push(r.outcome(c.index)),
                None => todo.push(c.clone()),
            }
        }
        eprintln!(
            "resuming {}: {} of {} cases already done, {} to run{}",
            out.display(),
            done.len(),
            cases.len(),
            todo.len(),
            if torn > 0 { format!(" ({torn} record(s) cut short by the interruption ignored)") } else { String::new() }
        );
    }

    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // A second signal ends the process at once; the first asks for a clean stop.
        signal_hook::flag::register_conditional_shutdown(signal, EXIT_INTERRUPTED as i32, Arc::clone(&stop))
            .context("cannot install the signal handler")?;
        signal_hook::flag::register(signal, Arc::clone(&stop)).context("cannot install the signal handler")?;
    }
    let journal = journal::Journal::create(&out)
        .with_context(|| format!("cannot record progress in {}", journal::progress_dir(&out).display()))?;
    let n_threads =
        if args.threads == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { args.threads };
    let progress = !args.quiet && std::io::stderr().is_terminal();
    let started = std::time::SystemTime::now();
    let t0 = std::time::Instant::now();
    let options = runner::RunOptions { threads: n_threads, progress, journal: Some(&journal), stop: Some(&stop) };
    let report = runner::run_cases(&todo, options)?;
    let wall_s = t0.elapsed().as_secs_f64();
    if let Some(e) = &report.journal_error {
        eprintln!("warning: {e}: an interruption now would lose finished cases");
    }
    if report.stopped {
        let finished = done.len() + report.outcomes.len();
        let mut resume = format!("vtb run {} --resume", path.display());
        if let Some(o) = args_out_given(&out, &study.name, shard) {
            resume.push_str(&format!(" --out {o}"));
        }
        if let Some((i, n)) = shard {
            resume.push_str(&format!(" --shard {i}/{n}"));
        }
        eprintln!(
            "interrupted: {finished} of {} cases finished and are kept in {}; no table was written. `{resume}` runs \
             the other {}.",
            cases.len(),
            journal::progress_dir(&out).display(),
            cases.len() - finished
        );
        return Ok(ExitCode::from(EXIT_INTERRUPTED));
    }
    let n_resumed = done.len();
    let mut outcomes = done;
    outcomes.extend(report.outcomes);
    outcomes.sort_by_key(|o| o.index);
    if shard.is_some() {
        // The part a merge reads: every outcome exactly as computed.
        let lines: Vec<String> = cases
            .iter()
            .zip(&outcomes)
            .map(|(c, o)| serde_json::to_string(&journal::Record::of(c, o)))
            .collect::<Result<_, _>>()?;
        write_text(&out.join(OUTCOMES_FILE), &(lines.join("\n") + "\n"))?;
    }
    let run = RunFacts {
        study_file: path.display().to_string(),
        started_unix_s: started.duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()),
        wall_s,
        threads: n_threads,
        charts: shard.is_none(),
        extra: serde_json::json!({
            "shard": shard.map(|(i, n)| format!("{i}/{n}")),
            "case_indices": cases.iter().map(|c| c.index).collect::<Vec<_>>(),
            "resumed_cases": n_resumed,
        }),
    };
    let code = write_results(&out, &study, &cases, &outcomes, &run)?;
    journal::clear(&out).with_context(|| format!("cannot remove {}", journal::progress_dir(&out).display()))?;
    eprintln!(
        "{}: {} cases in {wall_s:.2} s ({:.1} cases/s) -> {}",
        study.name,
        cases.len(),
        todo.len() as f64 / wall_s.max(1e-9),
        out.display()
    );
    Ok(code)
}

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
    let violations = bounds::check_bounds(&table, study.bounds())?;
    parquet::write_tables(out, &table)?;
    let head = summary::SummaryHeader {
        name: &study.name,
        description: study.file.description.as_deref(),
        wall_s: run.wall_s,
        threads: run.threads,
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
    });
    if let (Some(m), Some(extra)) = (manifest.as_object_mut(), run.extra.as_object()) {
        m.extend(extra.clone());
    }
    write_text(&out.join("manifest.json"), &serde_json::to_string_pretty(&manifest)?)?;
    eprintln!("{} rows, {} failed, {} bound violations", table.n_rows(), failed.len(), violations.len());
    exit_for(&table, &failed, &violations)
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

/// `out` as the user must give it again, or `None` when it is the default folder.
fn args_out_given(out: &Path, name: &str, shard: Option<(usize, usize)>) -> Option<String> {
    let mut default = PathBuf::from("results").join(name);
    if let Some((i, n)) = shard {
        default = default.join(format!("shard-{i}-of-{n}"));
    }
    (out != default).then(|| out.display().to_string())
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
    let violations = bounds::check_bounds(&table, study.bounds())?;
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

fn simulate_cases(path: &Path, which: &[String], out: Option<PathBuf>) -> Result<ExitCode> {
    use crate::output::charts::{CaseHistory, history_charts, history_columns};
    let study = load(path)?;
    let mut chosen = vec![];
    for w in which {
        let Some(c) = study.cases.iter().find(|c| &c.name == w || c.index.to_string() == *w) else {
            let names: Vec<&str> = study.cases.iter().take(10).map(|c| c.name.as_str()).collect();
            let hint = crate::study::source::did_you_mean(w, study.cases.iter().map(|c| c.name.as_str()));
            bail!("{}: no case `{w}`{hint} (cases are named like: {})", path.display(), names.join(", "));
        };
        chosen.push(c);
    }
    let out = out.unwrap_or_else(|| PathBuf::from("results").join(&study.name).join("histories"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut results = vec![];
    for c in &chosen {
        let r = crate::simulate(&c.case, &crate::SimulationOptions { record_histories: true })
            .with_context(|| format!("case {}", c.name))?;
        let h = r.histories.as_ref().context("histories were asked for")?;
        let base = out.join(c.name.replace(['/', '\\'], "_"));
        parquet::write_histories(&base, &history_columns(h))?;
        eprintln!("case {}: {} steps -> {}.parquet, .csv", c.name, r.n_steps, base.display());
        results.push((c.name.clone(), r));
    }
    let cases: Vec<CaseHistory> = results
        .iter()
        .filter_map(|(name, r)| {
            Some(CaseHistory { label: name.clone(), histories: r.histories.as_ref()?, peaks: &r.peaks })
        })
        .collect();
    let stem = if chosen.len() == 1 { chosen[0].name.replace(['/', '\\'], "_") + "_" } else { String::new() };
    for (signal, chart) in history_charts(&cases) {
        let [png, svg] = crate::output::plot::write_chart(&out.join(format!("{stem}{signal}")), &chart)?;
        eprintln!("chart {} and {}", png.display(), svg.display());
    }
    Ok(ExitCode::from(EXIT_OK))
}

fn plot(
    table_path: &Path,
    x: &str,
    y: &str,
    by: &[String],
    out: Option<PathBuf>,
    bounds: Option<PathBuf>,
) -> Result<ExitCode> {
    let table = parquet::read_parquet(table_path)?;
    let dir = table_path.parent().unwrap_or(Path::new("."));
    let study_bounds: Vec<crate::study::Bound> = match bounds {
        Some(p) => load(&p)?.bounds().to_vec(),
        None => std::fs::read_to_string(dir.join("manifest.json"))
            .ok()
            .and_then(|m| serde_json::from_str::<serde_json::Value>(&m).ok())
            .and_then(|m| toml::from_str::<crate::study::StudyFile>(m["study"].as_str()?).ok())
            .map(|f| f.bounds)
            .unwrap_or_default(),
    };
    let by: Vec<&str> = by.iter().map(String::as_str).collect();
    let chart = crate::output::charts::peak_chart(&table, x, y, &by, &study_bounds)
        .map_err(|e| anyhow::anyhow!("{}: {e}", table_path.display()))?;
    let base = out.unwrap_or_else(|| dir.join("plots").join(format!("{y}_vs_{x}")));
    if let Some(parent) = base.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).with_context(|| format!("cannot create {}", parent.display()))?;
    }
    let [png, svg] = crate::output::plot::write_chart(&base, &chart)?;
    eprintln!("{} lines -> {} and {}", chart.series.len(), png.display(), svg.display());
    Ok(ExitCode::from(EXIT_OK))
}

/// One shard's folder as `vtb merge` reads it.
struct Part {
    dir: PathBuf,
    manifest: serde_json::Value,
    records: Vec<journal::Record>,
}

fn read_part(dir: &Path) -> Result<Part> {
    if !dir.is_dir() {
        bail!("{}: no such folder (did that shard run?)", dir.display());
    }
    let manifest_path = dir.join("manifest.json");
    let outcomes_path = dir.join(OUTCOMES_FILE);
    if !manifest_path.exists() || !outcomes_path.exists() {
        let progress = journal::progress_dir(dir);
        let hint = if progress.exists() {
            "it was interrupted: run that shard again with --resume"
        } else {
            "it is not the output folder of a finished `vtb run --shard I/N`"
        };
        bail!("{}: no {OUTCOMES_FILE} and manifest.json: {hint}", dir.display());
    }
    let manifest: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&manifest_path)?)
        .with_context(|| format!("{} is not a vtb manifest", manifest_path.display()))?;
    let text = std::fs::read_to_string(&outcomes_path)?;
    let records = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            serde_json::from_str(l).with_context(|| format!("{}:{}: not a case record", outcomes_path.display(), i + 1))
        })
        .collect::<Result<Vec<journal::Record>>>()?;
    Ok(Part { dir: dir.to_path_buf(), manifest, records })
}

/// Names of the cases at `indices`, at most 20 of them.
fn name_cases(study: &Study, indices: &[usize]) -> String {
    let mut names: Vec<String> =
        indices.iter().take(20).map(|&i| study.cases.get(i).map_or(i.to_string(), |c| c.name.clone())).collect();
    if indices.len() > 20 {
        names.push(format!("and {} more", indices.len() - 20));
    }
    names.join(", ")
}

fn merge(dirs: &[PathBuf], out: &Path) -> Result<ExitCode> {
    // A part that is missing or unfinished is named, and its cases are found missing below.
    let mut parts = vec![];
    let mut unusable = vec![];
    for d in dirs {
        match read_part(d) {
            Ok(p) => parts.push(p),
            Err(e) => unusable.push(format!("{e:#}")),
        }
    }
    if parts.is_empty() {
        bail!("no part to merge:\n  {}", unusable.join("\n  "));
    }
    let text_of = |p: &Part, key: &str| p.manifest[key].as_str().unwrap_or("").to_string();
    let first = &parts[0];
    let fingerprint = text_of(first, "study_fingerprint");
    for p in &parts[1..] {
        if text_of(p, "study_fingerprint") != fingerprint {
            bail!(
                "{} (study {}, fingerprint {}) and {} (study {}, fingerprint {}) are not shards of one study",
                first.dir.display(),
                text_of(first, "study_file"),
                fingerprint,
                p.dir.display(),
                text_of(p, "study_file"),
                text_of(p, "study_fingerprint")
            );
        }
    }
    let study_file = text_of(first, "study_file");
    let study = Study::from_text(Path::new(&study_file), &text_of(first, "study")).map_err(UsageError)?;
    if fingerprint::study_fingerprint(&study) != fingerprint {
        bail!(
            "this vtb ({}) expands {study_file} into other cases than the vtb {} that ran the shards: merge with \
             that version",
            env!("CARGO_PKG_VERSION"),
            text_of(first, "vtb_version")
        );
    }

    // Every case exactly once.
    let mut found: Vec<Vec<(usize, &journal::Record)>> = vec![vec![]; study.cases.len()];
    for (k, p) in parts.iter().enumerate() {
        for r in &p.records {
            let Some(slot) = found.get_mut(r.case_index) else {
                bail!(
                    "{}: case index {} is beyond the study's {} cases",
                    p.dir.display(),
                    r.case_index,
                    study.cases.len()
                );
            };
            slot.push((k, r));
        }
    }
    let missing: Vec<usize> = (0..found.len()).filter(|&i| found[i].is_empty()).collect();
    let doubled: Vec<usize> = (0..found.len()).filter(|&i| found[i].len() > 1).collect();
    if !missing.is_empty() || !doubled.is_empty() {
        let mut why = unusable.clone();
        if !missing.is_empty() {
            why.push(format!("{} cases are in no part: {}", missing.len(), name_cases(&study, &missing)));
        }
        for &i in doubled.iter().take(20) {
            let where_: Vec<String> = found[i].iter().map(|(k, _)| parts[*k].dir.display().to_string()).collect();
            why.push(format!("case {} is in {}", study.cases[i].name, where_.join(" and ")));
        }
        eprintln!("error: cannot merge {} parts of {study_file}:\n  {}", parts.len(), why.join("\n  "));
        return Ok(ExitCode::from(EXIT_FAILED));
    }
    let outcomes: Vec<runner::CaseOutcome> = study
        .cases
        .iter()
        .zip(&found)
        .map(|(c, f)| {
            let r = f[0].1;
            if r.fingerprint != fingerprint::case_fingerprint(c) {
                bail!("{}: the record of case {} is of another model", parts[f[0].0].dir.display(), c.name);
            }
            Ok(r.outcome(c.index))
        })
        .collect::<Result<_>>()?;

    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let _lock = lock_folder(out)?;
    let number = |p: &Part, key: &str| p.manifest[key].as_f64().unwrap_or(0.0);
    let run = RunFacts {
        study_file: study_file.clone(),
        started_unix_s: parts.iter().map(|p| number(p, "started_unix_s") as u64).min().unwrap_or(0),
        wall_s: parts.iter().map(|p| number(p, "wall_time_s")).sum(),
        threads: parts.iter().map(|p| number(p, "threads") as usize).sum(),
        charts: true,
        extra: serde_json::json!({
            "merged_from": parts.iter().map(|p| serde_json::json!({
                "dir": p.dir.display().to_string(),
                "shard": p.manifest["shard"],
                "cases": p.records.len(),
            })).collect::<Vec<_>>(),
        }),
    };
    for u in &unusable {
        eprintln!("note: {u} (all its cases are in the other parts)");
    }
    eprintln!("merging {} parts, {} cases of {study_file} -> {}", parts.len(), study.cases.len(), out.display());
    write_results(out, &study, &study.cases, &outcomes, &run)
}

fn slurm_command(job: &crate::slurm::ArrayJob, submit: bool, dry_run: bool) -> Result<ExitCode> {
    use crate::slurm::parse_job_id;
    let warnings = job.check().map_err(|e| {
        UsageError(StudyError::Problems {
            path: job.study.clone(),
            problems: vec![crate::study::Problem { at: None, key: None, message: e }],
        })
    })?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    let (array, merge) = (job.array_script(), job.merge_script());
    let (array_path, merge_path) = (job.slurm_dir().join("array.sbatch"), job.slurm_dir().join("merge.sbatch"));
    let submit_lines = format!(
        "A=$(sbatch --parsable {})
sbatch --parsable --dependency=afterany:${{A%%;*}} {}",
        crate::slurm::shell_quote(&array_path.display().to_string()),
        crate::slurm::shell_quote(&merge_path.display().to_string())
    );
    if dry_run {
        println!(
            "# {}
{array}
# {}
{merge}
# submit with:
{submit_lines}",
            array_path.display(),
            merge_path.display()
        );
        return Ok(ExitCode::from(EXIT_OK));
    }
    // Slurm does not create the folders of --output: make them before anything is submitted.
    std::fs::create_dir_all(job.log_dir()).with_context(|| format!("cannot create {}", job.log_dir().display()))?;
    write_text(&array_path, &array)?;
    write_text(&merge_path, &merge)?;
    if !submit {
        eprintln!("wrote {} and {}; submit with:", array_path.display(), merge_path.display());
        println!("{submit_lines}");
        return Ok(ExitCode::from(EXIT_OK));
    }
    let sbatch = |args: &[&str]| -> Result<String> {
        let o = std::process::Command::new("sbatch").args(args).output().map_err(|e| {
            anyhow::anyhow!("cannot run sbatch ({e}): is this a Slurm login node with SLURM_CONF set? (--dry-run prints the scripts)")
        })?;
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        if !o.status.success() {
            bail!("sbatch {} failed: {}{}", args.join(" "), String::from_utf8_lossy(&o.stderr).trim(), stdout.trim());
        }
        parse_job_id(&stdout).with_context(|| format!("sbatch printed no job id: {stdout:?}"))
    };
    let array_id = sbatch(&["--parsable", &array_path.display().to_string()])?;
    let dependency = format!("--dependency=afterany:{array_id}");
    let merge_id = match sbatch(&["--parsable", &dependency, &merge_path.display().to_string()]) {
        Ok(id) => id,
        Err(e) => {
            eprintln!(
                "the merge job was not submitted; the array job {array_id} runs. Submit the merge later with:
                         sbatch {dependency} {}",
                merge_path.display()
            );
            return Err(e);
        }
    };
    println!("submitted: array {array_id} merge {merge_id}");
    eprintln!(
        "array job {array_id}: {} shards of {}; merge job {merge_id} runs after it ends (afterany) and writes {}. \
         Watch with `squeue -j {array_id},{merge_id}`; logs in {}.",
        job.resources.shards,
        job.name,
        job.out.display(),
        job.log_dir().display()
    );
    Ok(ExitCode::from(EXIT_OK))
}
