//! `vtb simulate`: the time histories of chosen cases, as tables and charts.

use super::{EXIT_FAILED, EXIT_OK, create_out_dir, load};
use crate::report::StudyFolder;
use crate::report::chart::{CaseHistory, history_charts, history_columns};
use crate::report::{chart::render::write_chart, table::parquet};
use crate::solve::{CaseError, SimulationOptions, simulate_valid};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub(super) fn simulate_command(path: &Path, which: &[String], out: Option<PathBuf>) -> Result<ExitCode> {
    let study = load(path, false)?;
    let mut chosen = vec![];
    for w in which {
        let Some(c) = study.cases.iter().find(|c| c.name() == **w || c.index.to_string() == *w) else {
            let every: Vec<String> = study.cases.iter().map(|c| c.name()).collect();
            let names: Vec<&str> = every.iter().take(10).map(String::as_str).collect();
            let hint = crate::study::source::did_you_mean(w, every.iter().map(String::as_str));
            bail!("{}: no case `{w}`{hint} (cases are named like: {})", path.display(), names.join(", "));
        };
        chosen.push(c);
    }
    let out = out.unwrap_or_else(|| StudyFolder::default_for(&study.name, None).histories_dir());
    create_out_dir(&out)?;
    // File stems of the chosen cases, each once: a generated name `dip speed_ms=20` and a
    // name `dip_speed_ms=20` would otherwise write one file.
    let mut stems: Vec<String> = vec![];
    for c in &chosen {
        let plain = c.name().replace(['/', '\\', ' '], "_");
        let stem = if stems.contains(&plain) { format!("{plain}_case{}", c.index) } else { plain };
        stems.push(stem);
    }
    let mut results = vec![];
    for (c, stem) in chosen.iter().zip(&stems) {
        let model = c.model().map_err(anyhow::Error::msg)?;
        let r = match simulate_valid(&model, &SimulationOptions { record_histories: true, ..Default::default() }) {
            Ok(r) => r,
            // A case that fails to solve is a failed case (1), not bad input.
            Err(CaseError::Solve(e)) => {
                eprintln!("failed: case {}: {e}", c.name());
                return Ok(ExitCode::from(EXIT_FAILED));
            }
            Err(e) => return Err(anyhow::anyhow!("case {}: {e}", c.name())),
        };
        let h = r.histories.as_ref().context("histories were asked for")?;
        let base = out.join(stem);
        parquet::write_histories(&base, &history_columns(h))?;
        eprintln!("case {}: {} steps -> {}.parquet, .csv", c.name(), r.n_steps, base.display());
        results.push((c.name(), r));
    }
    let cases: Vec<CaseHistory> = results
        .iter()
        .filter_map(|(name, r)| {
            Some(CaseHistory { label: name.to_string(), histories: r.histories.as_ref()?, peaks: &r.peaks })
        })
        .collect();
    let stem = if chosen.len() == 1 { format!("{}_", stems[0]) } else { String::new() };
    let subtitle = crate::report::chart::history_subtitle(&chosen, &study.columns);
    for (signal, chart) in history_charts(&cases, &subtitle) {
        let [png, svg] = write_chart(&out.join(format!("{stem}{signal}")), &chart)?;
        eprintln!("chart {} and {}", png.display(), svg.display());
    }
    Ok(ExitCode::from(EXIT_OK))
}
