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
            eprintln!(
                "note: SLURM_ARRAY_TASK_ID = {i} and SLURM_ARRAY_TASK_COUNT = {n} are set, so this run is shard \
                 {}/{} of the study, not the whole study (give --shard 0/1 to run it all); merge the shards' \
                 folders with `vtb merge DIR... --out DIR`",
                shard.0, shard.1
            );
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

pub(super) fn run_study(path: &Path, args: RunArgs) -> Result<ExitCode> {
    let n_threads = thread_count(args.threads)?;
    let study = load(path)?;
    let shard = shard_of(args.shard)?;
    let cases = match shard {
        Some((i, n)) => study.shard(i, n),
        None => study.cases.clone(),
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
    let out = args.out.unwrap_or_else(|| default_out(&study.name, shard));
    create_out_dir(&out)?;
    let _lock = lock_folder(&out)?;
    // The folder never shows an older run's table as if it were this run's, nor the
    // temporary files of a run killed while writing.
    for name in OUTPUT_FILES {
        discard(&out.join(name)).with_context(|| format!("cannot replace {}", out.join(name).display()))?;
    }

    // Cases an interrupted run of the same models already finished.
    let (done, todo): (Vec<runner::CaseOutcome>, Vec<crate::study::StudyCase>) = if args.resume {
        let (records, torn) = journal::read_records(&out, Some(&out.join(OUTCOMES_FILE)))
            .with_context(|| format!("cannot read {}", journal::progress_dir(&out).display()))?;
        let (mut done, mut todo) = (vec![], vec![]);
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
            if torn > 0 {
                format!(" ({torn} record(s) cut short by an interruption or failing their checksum ignored)")
            } else {
                String::new()
            }
        );
        (done, todo)
    } else {
        (vec![], cases.clone())
    };

    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // A second signal ends the process at once; the first asks for a clean stop.
        signal_hook::flag::register_conditional_shutdown(signal, EXIT_INTERRUPTED as i32, Arc::clone(&stop))
            .context("cannot install the signal handler")?;
        signal_hook::flag::register(signal, Arc::clone(&stop)).context("cannot install the signal handler")?;
    }
    let journal = journal::Journal::create(&out)
        .with_context(|| format!("cannot record progress in {}", journal::progress_dir(&out).display()))?;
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
        if out != default_out(&study.name, shard) {
            resume.push_str(&format!(" --out {}", out.display()));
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
    {
        // Every outcome exactly as computed: the part a merge reads, and what `--resume`
        // on a finished run reuses.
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
        shard,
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

/// The output folder when `--out` is not given: `results/<study>/`, and for a shard
/// `results/<study>/shard-I-of-N/`.
fn default_out(study_name: &str, shard: Option<(usize, usize)>) -> PathBuf {
    let base = PathBuf::from("results").join(study_name);
    match shard {
        Some((i, n)) => base.join(format!("shard-{i}-of-{n}")),
        None => base,
    }
}
