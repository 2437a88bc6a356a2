//! `vtb run`: a study (or a shard of it) with its journal, resume and clean stop.

use super::*;

pub(super) struct RunArgs {
    pub(super) out: Option<PathBuf>,
    pub(super) threads: usize,
    pub(super) shard: Option<(usize, usize)>,
    pub(super) dry_run: bool,
    pub(super) quiet: bool,
    pub(super) resume: bool,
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

pub(super) fn run_study(path: &Path, args: RunArgs) -> Result<ExitCode> {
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

/// `out` as the user must give it again, or `None` when it is the default folder.
fn args_out_given(out: &Path, name: &str, shard: Option<(usize, usize)>) -> Option<String> {
    let mut default = PathBuf::from("results").join(name);
    if let Some((i, n)) = shard {
        default = default.join(format!("shard-{i}-of-{n}"));
    }
    (out != default).then(|| out.display().to_string())
}
