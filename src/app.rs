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
        Command::Simulate { study, case, out } => simulate_case(&study, &case, out),
        Command::Check { table, bounds } => check(&table, &bounds),
        Command::Merge { dirs, out } => merge(&dirs, &out),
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
    // The folder never shows an older run's table as if it were this run's.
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

    let table = PeakTable::from_outcomes(&study, &cases, &outcomes);
    let violations = bounds::check_bounds(&table, study.bounds())?;
    parquet::write_tables(&out, &table)?;
    let head = summary::SummaryHeader {
        name: &study.name,
        description: study.file.description.as_deref(),
        wall_s,
        threads: n_threads,
    };
    write_text(&out.join("summary.md"), &summary::summary_markdown(&head, &table, study.bounds(), &violations))?;
    let failed = table.failed_rows();
    let manifest = serde_json::json!({
        "study_file": path.display().to_string(),
        "study": study.text,
        "study_fingerprint": fingerprint::study_fingerprint(&study),
        "vtb_version": env!("CARGO_PKG_VERSION"),
        "started_unix_s": started.duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()),
        "threads": n_threads,
        "shard": shard.map(|(i, n)| format!("{i}/{n}")),
        "study_cases": study.cases.len(),
        "cases": cases.len(),
        "case_indices": cases.iter().map(|c| c.index).collect::<Vec<_>>(),
        "resumed_cases": n_resumed,
        "failed": failed.len(),
        "bound_violations": violations.len(),
        "wall_time_s": wall_s,
        "solver_time_s": outcomes.iter().map(|o| o.solve_s).sum::<f64>(),
        "initial_state": "each case's run.initial_state (static_equilibrium unless set)",
    });
    write_text(&out.join("manifest.json"), &serde_json::to_string_pretty(&manifest)?)?;
    journal::clear(&out).with_context(|| format!("cannot remove {}", journal::progress_dir(&out).display()))?;

    eprintln!(
        "{}: {} cases in {wall_s:.2} s ({:.1} cases/s), {} failed, {} bound violations -> {}",
        study.name,
        cases.len(),
        todo.len() as f64 / wall_s.max(1e-9),
        failed.len(),
        violations.len(),
        out.display()
    );
    exit_for(&table, &failed, &violations)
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

fn simulate_case(path: &Path, which: &str, out: Option<PathBuf>) -> Result<ExitCode> {
    let study = load(path)?;
    let Some(c) = study.cases.iter().find(|c| c.name == which || c.index.to_string() == which) else {
        let names: Vec<&str> = study.cases.iter().take(10).map(|c| c.name.as_str()).collect();
        bail!("{}: no case `{which}` (cases are named like: {})", path.display(), names.join(", "));
    };
    let r = crate::simulate(&c.case, &crate::SimulationOptions { record_histories: true })?;
    let h = r.histories.as_ref().context("histories were asked for")?;
    let out = out.unwrap_or_else(|| PathBuf::from("results").join(&study.name).join("histories"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut cols: Vec<(String, &[f64])> = vec![
        ("time_s".into(), &h.time_s),
        ("front_wheel_m".into(), &h.front_wheel_m),
        ("rail_disp_m".into(), &h.rail_disp_m),
        ("rail_acc_ms2".into(), &h.rail_acc_ms2),
    ];
    for (k, (d, a)) in h.car_body_disp_m.iter().zip(&h.car_body_acc_ms2).enumerate() {
        cols.push((format!("car_body{k}_disp_m"), d));
        cols.push((format!("car_body{k}_acc_ms2"), a));
    }
    for (k, (d, a)) in h.bridge_disp_m.iter().zip(&h.bridge_acc_ms2).enumerate() {
        cols.push((format!("bridge_p{k}_disp_m"), d));
        cols.push((format!("bridge_p{k}_acc_ms2"), a));
    }
    for (j, v) in h.contact_n.iter().enumerate() {
        cols.push((format!("contact_wheel{j}_n"), v));
    }
    for (j, v) in h.wheel_load_n.iter().enumerate() {
        cols.push((format!("wheel_load_wheel{j}_n"), v));
    }
    let file = out.join(format!("{}.csv", c.name.replace('/', "_")));
    parquet::write_histories_csv(&file, &cols)?;
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    eprintln!("case {}: {} steps -> {}", c.name, r.n_steps, file.display());
    Ok(ExitCode::from(EXIT_OK))
}

fn merge(dirs: &[PathBuf], out: &Path) -> Result<ExitCode> {
    let mut merged: Option<PeakTable> = None;
    for d in dirs {
        let t = parquet::read_parquet(&d.join("peaks.parquet"))?;
        match merged.as_mut() {
            None => merged = Some(t),
            Some(m) => {
                let names: Vec<&String> = m.columns.iter().map(|(n, _)| n).collect();
                let theirs: Vec<&String> = t.columns.iter().map(|(n, _)| n).collect();
                if names != theirs {
                    bail!("{} has other columns than {}: not shards of one study", d.display(), dirs[0].display());
                }
                for ((_, a), (_, b)) in m.columns.iter_mut().zip(t.columns) {
                    use crate::output::table::ColumnData::*;
                    match (a, b) {
                        (Index(a), Index(b)) => a.extend(b),
                        (Number(a), Number(b)) => a.extend(b),
                        (Text(a), Text(b)) => a.extend(b),
                        _ => bail!("{}: a column changed type between shards", d.display()),
                    }
                }
            }
        }
    }
    let mut table = merged.context("nothing to merge")?;
    // Shards interleave case indices: put rows back in case order.
    if let Some(crate::output::table::ColumnData::Index(idx)) = table.column("case_index") {
        let mut order: Vec<usize> = (0..idx.len()).collect();
        order.sort_by_key(|&i| idx[i]);
        for (_, c) in table.columns.iter_mut() {
            use crate::output::table::ColumnData::*;
            *c = match c {
                Index(v) => Index(order.iter().map(|&i| v[i]).collect()),
                Number(v) => Number(order.iter().map(|&i| v[i]).collect()),
                Text(v) => Text(order.iter().map(|&i| v[i].clone()).collect()),
            };
        }
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    parquet::write_tables(out, &table)?;
    eprintln!("merged {} tables, {} rows -> {}", dirs.len(), table.n_rows(), out.display());
    Ok(ExitCode::from(EXIT_OK))
}
