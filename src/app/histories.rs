//! `vtb simulate` (time histories and their charts) and `vtb plot` (peak vs parameter).

use super::*;

pub(super) fn simulate_cases(path: &Path, which: &[String], out: Option<PathBuf>) -> Result<ExitCode> {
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
    create_out_dir(&out)?;
    // File stems of the chosen cases, each once: a generated name `dip/0` and a name
    // `dip_0` would otherwise write one file.
    let mut stems: Vec<String> = vec![];
    for c in &chosen {
        let plain = c.name.replace(['/', '\\'], "_");
        let stem = if stems.contains(&plain) { format!("{plain}_case{}", c.index) } else { plain };
        stems.push(stem);
    }
    let mut results = vec![];
    for (c, stem) in chosen.iter().zip(&stems) {
        let r = match crate::simulate(&c.case, &crate::SimulationOptions { record_histories: true }) {
            Ok(r) => r,
            // A case that fails to solve is a failed case (1), not bad input.
            Err(crate::CaseError::Solve(e)) => {
                eprintln!("failed: case {}: {e}", c.name);
                return Ok(ExitCode::from(EXIT_FAILED));
            }
            Err(e) => return Err(anyhow::anyhow!("case {}: {e}", c.name)),
        };
        let h = r.histories.as_ref().context("histories were asked for")?;
        let base = out.join(stem);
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
    let stem = if chosen.len() == 1 { format!("{}_", stems[0]) } else { String::new() };
    for (signal, chart) in history_charts(&cases) {
        let [png, svg] = crate::output::plot::write_chart(&out.join(format!("{stem}{signal}")), &chart)?;
        eprintln!("chart {} and {}", png.display(), svg.display());
    }
    Ok(ExitCode::from(EXIT_OK))
}

pub(super) fn plot(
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
