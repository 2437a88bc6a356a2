//! A finished table written into its output folder: `peaks.parquet`, `peaks.csv`,
//! `summary.md` with its charts, `manifest.json`, each whole or not at all.

use crate::report::atomic::write_text;
use crate::report::document::manifest::{Manifest, MergedPart};
use crate::report::folder::StudyFolder;
use crate::report::table::PeakTable;
use crate::report::table::rows::{FilledTable, TableRows};
use crate::report::verdict::bounds::{Violation, check_bounds};
use crate::report::verdict::warnings::{WarningNote, case_warnings, contact_loss_warning};
use crate::report::{document::summary, table::parquet};
use crate::study::shared_warnings;
use crate::study::{Study, StudyCase, fingerprint::study_fingerprint};
use anyhow::Result;

/// How a table was made, beyond its cases: for its manifest and summary.
#[derive(Debug, Clone, Default)]
pub struct TableFacts {
    pub study_file: String,
    pub started_unix_s: u64,
    pub wall_s: f64,
    pub threads: usize,
    /// Draw the peak charts (not for a shard: its table is a part).
    pub charts: bool,
    /// Which shard of the study this table is, if it is one.
    pub shard: Option<(usize, usize)>,
    /// Cases of a resumed run taken from an earlier one's records (a run, not a merge).
    pub resumed_cases: Option<usize>,
    /// The shard folders of a merged table.
    pub merged_from: Option<Vec<MergedPart>>,
}

impl TableFacts {
    /// The facts of a `vtb run` of `study_file` (a shard's charts are the merge's to draw).
    pub fn of_run(
        study_file: &std::path::Path,
        started: std::time::SystemTime,
        wall_s: f64,
        threads: usize,
        shard: Option<(usize, usize)>,
        resumed_cases: usize,
    ) -> Self {
        Self {
            study_file: study_file.display().to_string(),
            started_unix_s: started.duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()),
            wall_s,
            threads,
            charts: shard.is_none(),
            shard,
            resumed_cases: Some(resumed_cases),
            merged_from: None,
        }
    }
}

/// What was written, for the caller to report.
#[derive(Debug)]
pub struct Written {
    /// The columns the report reads ([`crate::report::table::rows::FilledTable::table`]); the files
    /// have every column.
    pub table: PeakTable,
    /// The statistics over the random-track samples, for a sampled study.
    pub stats: Option<PeakTable>,
    pub violations: Vec<Violation>,
    /// Rows of cases that failed.
    pub failed: Vec<usize>,
    /// How many cases a wheel lost contact in.
    pub contact_loss_cases: usize,
    /// Each kind of warning once (the cases' own, then contact loss), as the summary gives them.
    pub warnings: Vec<WarningNote>,
}

/// Writes the table of `cases` (of `study`), filled with their outcomes in `rows`, into
/// `folder`: the peak table, the summary (and its charts), the manifest.
pub fn write_results(
    folder: &StudyFolder,
    study: &Study,
    cases: &[StudyCase],
    rows: TableRows,
    facts: &TableFacts,
    other_band: Option<crate::report::document::en_band::OtherBand>,
) -> Result<Written> {
    let filled = rows.finish(study, cases);
    // Every column, from the spill a chunk of rows at a time: the report reads fewer.
    let meta = crate::report::table::parquet::TableMetadata::of(study);
    let chunk = |r| filled.rows(r).map_err(|e| anyhow::anyhow!("cannot read the table's spilled rows: {e}"));
    parquet::write_tables_in_chunks(folder.root(), "peaks", filled.n_rows(), &chunk, &meta)?;
    let FilledTable { table, contact_lost, solver_time_s, .. } = filled;
    let stats = crate::report::table::stats::statistics_table(&table, &study.columns);
    let mut violations = check_bounds(&table, study.bounds());
    violations.extend(crate::report::verdict::bounds::check_statistic_bounds(stats.as_ref(), study.bounds()));
    let peak_window = summary::peak_window_words(cases);
    let initial_state = summary::initial_state_words(cases);
    let en_band = summary::en_band_words(cases);
    let (contact_loss_cases, first_lost) = rigid_contact_losses(cases, contact_lost);
    let mut warnings = case_warnings(cases, &shared_warnings(&study.cases));
    warnings.extend(contact_loss_warning(contact_loss_cases, first_lost));
    warnings.extend(crate::report::verdict::warnings::energy_balance_warning(&table));
    warnings.extend(crate::report::verdict::warnings::verdict_flip_warning(&table, study.bounds()));
    let head = summary::SummaryHeader {
        name: &study.name,
        description: study.file.description.as_deref(),
        wall_s: facts.wall_s,
        threads: facts.threads,
        peak_window: &peak_window,
        initial_state: &initial_state,
        en_band: &en_band,
        shard: facts.shard,
    };
    let labels = crate::report::verdict::bounds::CaseLabels::of(&table, stats.as_ref());
    let mut summary_text = summary::summary_markdown(&head, &table, study.bounds(), &violations, &labels);
    if let Some(other) = other_band {
        summary_text.push_str(&crate::report::document::en_band::en_band_definitions(
            &table,
            study.bounds(),
            cases,
            other,
        ));
    }
    let paper_rows: Vec<(usize, [f64; 7])> =
        cases.iter().enumerate().filter_map(|(row, c)| c.facts.paper_table1().map(|v| (row, v))).collect();
    summary_text.push_str(&summary::paper_section(&table, &paper_rows));
    if let Some(credentials) = crate::report::document::credentials::credentials_section(&table, study.bounds(), cases)
    {
        summary_text.push_str(&credentials);
    }
    summary_text.push_str(&summary::warnings_section(&warnings));
    if let Some(en) = crate::report::document::en1991::en1991_section(study, cases, &table) {
        summary_text.push_str(&en);
    }
    write_statistics(folder, stats.as_ref(), &meta)?;
    if let Some(stats) = &stats {
        summary_text.push_str(&summary::statistics_section(stats, &study.columns));
    }
    if facts.charts {
        summary_text.push_str(&write_charts(folder, study, &table, facts.threads)?);
    }
    write_text(&folder.summary(), &summary_text)?;
    let failed = table.failed_rows();
    let counts = Counts { bound_violations: violations.len(), contact_loss_cases, failed: failed.len(), solver_time_s };
    let manifest = manifest_of(study, cases, facts, counts, peak_window);
    write_text(&folder.manifest(), &manifest.to_json())?;
    Ok(Written { table, stats, violations, failed, contact_loss_cases, warnings })
}

/// What a finished table counts, for its manifest.
#[derive(Debug, Clone, Copy)]
struct Counts {
    bound_violations: usize,
    contact_loss_cases: usize,
    failed: usize,
    /// Sum of the cases' simulation times (s).
    solver_time_s: f64,
}

/// The manifest of the table of `cases` (of `study`).
fn manifest_of(
    study: &Study,
    cases: &[StudyCase],
    facts: &TableFacts,
    counts: Counts,
    peak_window: String,
) -> Manifest {
    let frequencies = crate::report::table::shared_bridge_frequencies(cases);
    Manifest {
        bound_violations: counts.bound_violations,
        bridge_n0_hz: frequencies.map(|f| f.n0_hz),
        bridge_n3_hz: frequencies.map(|f| f.n3_hz),
        bridge_modes_in_band: crate::report::table::shared_modes_in_band(cases)
            .map(|m| m.into_iter().map(|(f, z)| [f, z]).collect()),
        case_indices: facts.merged_from.is_none().then(|| cases.iter().map(|c| c.index).collect()),
        cases: cases.len(),
        contact_loss_cases: counts.contact_loss_cases,
        failed: counts.failed,
        initial_state: "each case's run.initial_state (static_equilibrium unless set)".into(),
        merged_from: facts.merged_from.clone(),
        peak_window,
        resumed_cases: facts.resumed_cases,
        shard: facts.shard.map(|(i, n)| format!("{i}/{n}")),
        solver_time_s: counts.solver_time_s,
        started_unix_s: facts.started_unix_s,
        study: study.text.clone(),
        study_cases: study.cases.len(),
        study_file: facts.study_file.clone(),
        study_fingerprint: study_fingerprint(study),
        threads: facts.threads,
        vtb_version: env!("CARGO_PKG_VERSION").into(),
        wall_time_s: facts.wall_s,
    }
}

/// The cases in which a wheel went into tension under rigid contact (`contact_lost`, case
/// indices), counted, and the first of them named: at a case limit where every case loses
/// contact, the names would be tens of MB. Tension under rigid contact leaves the model;
/// a wheel off the rail under a law that lets go is within it.
fn rigid_contact_losses(cases: &[StudyCase], contact_lost: Vec<usize>) -> (usize, Option<String>) {
    let lost: std::collections::HashSet<usize> = contact_lost.into_iter().collect();
    let mut lost_cases = cases.iter().filter(|c| lost.contains(&c.index));
    let first_lost = lost_cases.next().map(|c| c.name());
    (usize::from(first_lost.is_some()) + lost_cases.count(), first_lost)
}

/// `stats.parquet` and `stats.csv` of a study with random-track samples; a folder reused
/// by a study without samples keeps no statistics of an earlier one.
fn write_statistics(
    folder: &StudyFolder,
    stats: Option<&PeakTable>,
    meta: &crate::report::table::parquet::TableMetadata,
) -> Result<()> {
    use crate::report::table::stats::STATS_STEM;
    if let Some(stats) = stats {
        return parquet::write_named_tables(folder.root(), STATS_STEM, stats, meta);
    }
    for ext in ["parquet", "csv"] {
        let stale = folder.root().join(format!("{STATS_STEM}.{ext}"));
        if stale.exists() {
            anyhow::Context::with_context(std::fs::remove_file(&stale), || {
                format!("cannot remove {}", stale.display())
            })?;
        }
    }
    Ok(())
}

/// Draws the charts against the swept parameters into `plots/`; the summary's section
/// that links them.
#[cfg(feature = "plots")]
fn write_charts(folder: &StudyFolder, study: &Study, table: &PeakTable, threads: usize) -> Result<String> {
    use anyhow::Context;
    // A study of random-track samples charts the mean and the p95 over the samples, the
    // band between them shaded, not one line per sample.
    let sampled = crate::report::table::stats::statistics_table(table, &study.columns)
        .map(|stats| crate::report::table::stats::chart_table(&stats, &study.columns));
    let drawn = match &sampled {
        Some((t, params)) => {
            let mut drawn = crate::report::chart::study_charts(t, params, study.bounds());
            drawn.charts.iter_mut().for_each(|(_, c)| crate::report::chart::shade_mean_to_p95(c));
            drawn
        }
        None => crate::report::chart::study_charts(table, &study.columns, study.bounds()),
    };
    let mut text = String::new();
    if !drawn.charts.is_empty() {
        let dir = folder.plots_dir();
        std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        text.push_str("\n## Charts\n\nPeaks against each swept parameter (PNG beside each SVG):\n\n");
        // Each chart is drawn and encoded on its own (a few hundred charts take seconds
        // on one core), on as many threads as the run had, but never more than this
        // machine's cores (a merge's count is the sum over its shards' machines).
        use rayon::prelude::*;
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.clamp(1, cores)).build()?;
        pool.install(|| {
            drawn.charts.par_iter().try_for_each(|(stem, chart)| {
                crate::report::chart::render::write_chart(&dir.join(stem), chart).map(|_| ())
            })
        })?;
        for (stem, chart) in &drawn.charts {
            text.push_str(&format!("![{}](plots/{stem}.svg)\n", chart.title));
        }
    }
    if !drawn.skipped.is_empty() {
        text.push_str("\n### Charts not drawn\n\n");
        for s in &drawn.skipped {
            text.push_str(&format!("- {s}\n"));
        }
    }
    Ok(text)
}

/// Without the plots feature there are no charts to link.
#[cfg(not(feature = "plots"))]
fn write_charts(_: &StudyFolder, _: &Study, _: &PeakTable, _: usize) -> Result<String> {
    Ok(String::new())
}
