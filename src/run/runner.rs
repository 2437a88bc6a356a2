//! Runs the cases of a study on a rayon pool, in batches of cases that share their steps
//! ([`crate::solve::simulate_batch`]), one single-threaded simulation per batch.
//!
//! A case that fails, even by panicking, becomes a failed outcome and the others go on
//! (a batch that panics is run again case by case, so that only the culprit fails).
//! Each finished case is appended to the run's [`Journal`] as its batch ends; when the
//! stop flag is raised (Ctrl-C, SIGTERM), no new batch starts and the running ones
//! finish. A batch gives each case the outcome it has alone, bit for bit, so batching
//! changes no table, resume or shard.

use super::journal::Journal;
use crate::response::{CaseOutcome, CasePeaks};
use crate::solve::{SimulationOptions, ValidCase, simulate_batch};
use crate::study::StudyCase;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::HashMap;
use std::panic::AssertUnwindSafe;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Cases in one batch, at most: the sweep carries one column per case besides the
/// wheels' (`docs/benchmarks.md`, "Batches of cases").
pub const MAX_BATCH: usize = crate::linalg::MAX_COLUMNS;

/// How to run a study.
#[derive(Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Worker threads; 0 = all cores.
    pub threads: usize,
    /// Draw a progress bar (only ever on a terminal).
    pub progress: bool,
    /// Where finished cases are recorded as they end.
    pub journal: Option<&'a Journal>,
    /// Raised to stop: no case starts after it is set.
    pub stop: Option<&'a AtomicBool>,
    /// Cases per batch, at most; 0 = up to [`MAX_BATCH`], fewer when the study is short
    /// for the workers; 1 = every case alone.
    pub max_batch: usize,
}

/// The outcomes of a run, in the cases' order whatever the thread count.
#[derive(Debug)]
pub struct RunReport {
    /// One per case that ran; fewer than the cases when the run was stopped.
    pub outcomes: Vec<CaseOutcome>,
    pub stopped: bool,
    /// The first failure to record a case in the journal, if any (the run went on).
    pub journal_error: Option<String>,
}

/// Runs `cases` with the solver, in batches of cases that share their steps.
pub fn run_cases(cases: &[StudyCase], options: RunOptions) -> Result<RunReport, rayon::ThreadPoolBuildError> {
    collected(cases.len(), |finished| run_cases_into(cases, options, finished))
}

/// As [`run_cases`], handing each case's outcome to `finished` (with the case's position
/// in `cases`) as its batch ends, in no set order, instead of holding them all: a study's
/// outcomes need not outlive their rows ([`crate::report::table::rows`]).
pub fn run_cases_into(
    cases: &[StudyCase],
    options: RunOptions,
    finished: impl Fn(usize, CaseOutcome) + Sync,
) -> Result<RunEnd, rayon::ThreadPoolBuildError> {
    let max = match options.max_batch {
        0 => default_batch(cases.len(), options.threads),
        n => n,
    };
    let batches = plan_batches(cases, max);
    let solve = |group: &[&StudyCase]| -> Vec<Result<CasePeaks, String>> {
        // Each model built again as its batch starts: the study keeps none (`study::case`).
        let models: Vec<Result<ValidCase, String>> = group.iter().map(|c| c.model()).collect();
        let run = |valid: &[&ValidCase]| -> Vec<Result<CasePeaks, String>> {
            simulate_batch(valid, &SimulationOptions::default())
                .into_iter()
                .map(|r| r.map(|o| o.peaks).map_err(|e| e.to_string()))
                .collect()
        };
        match models.iter().map(Result::as_ref).collect::<Result<Vec<&ValidCase>, _>>() {
            Ok(valid) => super::verify::verified(group, &valid, run(&valid)),
            // A model that no longer builds fails its case alone.
            Err(_) => group
                .iter()
                .zip(&models)
                .map(|(case, m)| {
                    let v = m.as_ref().map_err(Clone::clone)?;
                    super::verify::verified(&[case], &[v], run(&[v])).remove(0)
                })
                .collect(),
        }
    };
    run_batches_into(cases, &batches, options, solve, finished)
}

/// The default largest batch: [`MAX_BATCH`], but small enough that every worker gets at
/// least four batches, so that a short study still runs on every core and the last batch
/// is a short tail.
pub fn default_batch(n_cases: usize, threads: usize) -> usize {
    let workers = match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    };
    MAX_BATCH.min(n_cases.div_ceil(4 * workers)).max(1)
}

/// Runs `cases` one by one with `solve`, catching its panics as failed outcomes.
pub fn run_cases_with(
    cases: &[StudyCase],
    options: RunOptions,
    solve: impl Fn(&StudyCase) -> Result<CasePeaks, String> + Sync,
) -> Result<RunReport, rayon::ThreadPoolBuildError> {
    let alone: Vec<Vec<usize>> = (0..cases.len()).map(|i| vec![i]).collect();
    run_batches_with(cases, &alone, options, |group| group.iter().map(|c| solve(c)).collect())
}

/// Groups `cases` (positions in the slice) into batches of at most `max` cases with one
/// [`BatchKey`]; a case without a key is a batch of its own. A group larger than `max`
/// is split into batches of near-equal size, so that no batch is much longer than
/// another. Batches are in the order of their first case.
pub fn plan_batches(cases: &[StudyCase], max: usize) -> Vec<Vec<usize>> {
    let max = max.max(1);
    let mut groups: Vec<Vec<usize>> = vec![];
    // Keyed by a hash of the key (a key is the case's whole model as JSON: 10,000 of them
    // would hold tens of MB). A collision cannot mix cases: `simulate_batch` compares the
    // keys themselves and runs cases that differ one by one.
    let mut by_key: HashMap<u64, usize> = HashMap::new();
    for (i, c) in cases.iter().enumerate() {
        match (max > 1).then_some(c.batch_key).flatten() {
            Some(key) => match by_key.get(&key) {
                Some(&g) => groups[g].push(i),
                None => {
                    by_key.insert(key, groups.len());
                    groups.push(vec![i]);
                }
            },
            None => groups.push(vec![i]),
        }
    }
    let mut batches = vec![];
    for g in groups {
        let parts = g.len().div_ceil(max);
        let (size, extra) = (g.len() / parts, g.len() % parts);
        let mut rest = &g[..];
        for p in 0..parts {
            let (head, tail) = rest.split_at(size + usize::from(p < extra));
            batches.push(head.to_vec());
            rest = tail;
        }
    }
    batches
}

/// Runs the `batches` (positions in `cases`) with `solve`, which returns one result per
/// case of its batch; catches its panics.
pub fn run_batches_with(
    cases: &[StudyCase],
    batches: &[Vec<usize>],
    options: RunOptions,
    solve: impl Fn(&[&StudyCase]) -> Vec<Result<CasePeaks, String>> + Sync,
) -> Result<RunReport, rayon::ThreadPoolBuildError> {
    collected(cases.len(), |finished| run_batches_into(cases, batches, options, solve, finished))
}

/// How a run whose outcomes were handed out as they came ended.
#[derive(Debug)]
pub struct RunEnd {
    /// Cases that ran (succeeded or failed); fewer than the cases when it was stopped.
    pub finished: usize,
    pub stopped: bool,
    /// The first failure to record a case in the journal, if any (the run went on).
    pub journal_error: Option<String>,
}

/// The [`RunReport`] of a run of `n_cases` that hands its outcomes to the function it is
/// given: the outcomes collected, in the cases' order.
fn collected(
    n_cases: usize,
    run: impl FnOnce(&(dyn Fn(usize, CaseOutcome) + Sync)) -> Result<RunEnd, rayon::ThreadPoolBuildError>,
) -> Result<RunReport, rayon::ThreadPoolBuildError> {
    let ran = Mutex::new(Vec::with_capacity(n_cases));
    let end = run(&|i, o| ran.lock().unwrap_or_else(|p| p.into_inner()).push((i, o)))?;
    let mut ran: Vec<(usize, CaseOutcome)> = ran.into_inner().unwrap_or_else(|p| p.into_inner());
    ran.sort_by_key(|(i, _)| *i);
    Ok(RunReport {
        stopped: end.stopped,
        outcomes: ran.into_iter().map(|(_, o)| o).collect(),
        journal_error: end.journal_error,
    })
}

/// As [`run_batches_with`], handing each outcome to `finished` as its batch ends
/// ([`run_cases_into`]).
pub fn run_batches_into(
    cases: &[StudyCase],
    batches: &[Vec<usize>],
    options: RunOptions,
    solve: impl Fn(&[&StudyCase]) -> Vec<Result<CasePeaks, String>> + Sync,
    finished: impl Fn(usize, CaseOutcome) + Sync,
) -> Result<RunEnd, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(options.threads).build()?;
    let bar = if options.progress {
        let bar = ProgressBar::new(cases.len() as u64);
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} cases  {per_sec}  ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let journal_error = Mutex::new(None);
    let stopped = || options.stop.is_some_and(|s| s.load(Ordering::SeqCst));
    let guarded = |group: &[&StudyCase]| -> Vec<Result<CasePeaks, String>> {
        let run = |g: &[&StudyCase]| std::panic::catch_unwind(AssertUnwindSafe(|| solve(g)));
        match run(group) {
            Ok(results) if results.len() == group.len() => results,
            Ok(_) => vec![Err("internal error: a batch gave the wrong number of results".into()); group.len()],
            Err(payload) if group.len() == 1 => {
                vec![Err(format!("internal error, the case panicked: {}", panic_text(&payload)))]
            }
            // Again one by one: only the case that panics fails.
            Err(_) => group
                .iter()
                .flat_map(|c| {
                    run(std::slice::from_ref(c)).unwrap_or_else(|payload| {
                        vec![Err(format!("internal error, the case panicked: {}", panic_text(&payload)))]
                    })
                })
                .collect(),
        }
    };
    let n_finished = AtomicUsize::new(0);
    pool.install(|| {
        batches.par_iter().for_each(|batch| {
            if stopped() {
                return;
            }
            let group: Vec<&StudyCase> = batch.iter().map(|&i| &cases[i]).collect();
            let t0 = std::time::Instant::now();
            let results = guarded(&group);
            let solve_s = t0.elapsed().as_secs_f64() / group.len() as f64;
            let mut handed = 0;
            for (&i, result) in batch.iter().zip(results) {
                handed += 1;
                let outcome = CaseOutcome { index: cases[i].index, result, solve_s };
                if let Some(j) = options.journal
                    && let Err(e) = j.record(&cases[i], &outcome)
                {
                    let mut first = journal_error.lock().unwrap_or_else(|p| p.into_inner());
                    first.get_or_insert_with(|| {
                        format!("cannot record case {} in {}: {e}", cases[i].name(), j.path().display())
                    });
                }
                finished(i, outcome);
            }
            n_finished.fetch_add(handed, Ordering::SeqCst);
            bar.inc(handed as u64);
        })
    });
    bar.finish_and_clear();
    if let Some(j) = options.journal
        && let Err(e) = j.sync()
    {
        journal_error.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert_with(|| e.to_string());
    }
    let n_finished = n_finished.into_inner();
    Ok(RunEnd {
        finished: n_finished,
        stopped: n_finished < cases.len(),
        journal_error: journal_error.into_inner().unwrap_or_else(|p| p.into_inner()),
    })
}

fn panic_text(payload: &Box<dyn std::any::Any + Send>) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}
