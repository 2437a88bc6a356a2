//! `vtb plot`: one peak column against one parameter, from a table.

use super::{EXIT_OK, load};
use crate::report::StudyFolder;
use crate::report::{charts::peak_chart, parquet, render::write_chart};
use crate::study::Bound;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub(super) fn plot_command(
    table_path: &Path,
    x: &str,
    y: &str,
    by: &[String],
    out: Option<PathBuf>,
    bounds: Option<PathBuf>,
) -> Result<ExitCode> {
    let table = parquet::read_parquet(table_path)?;
    let dir = table_path.parent().unwrap_or(Path::new("."));
    let folder = StudyFolder::new(dir);
    let study_bounds: Vec<Bound> = match bounds {
        Some(p) => load(&p, true)?.bounds().to_vec(),
        // A table outside a run's folder is drawn without bounds; one whose manifest
        // cannot be read (an older vtb's) says so.
        None if !folder.manifest().exists() => vec![],
        None => match folder.read_manifest().and_then(|m| Ok(m.bounds()?)) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("warning: {e:#}: the chart is drawn without bounds (give them with --bounds STUDY.toml)");
                vec![]
            }
        },
    };
    let by: Vec<&str> = by.iter().map(String::as_str).collect();
    let chart =
        peak_chart(&table, x, y, &by, &study_bounds).map_err(|e| anyhow::anyhow!("{}: {e}", table_path.display()))?;
    let base = out.unwrap_or_else(|| folder.plots_dir().join(format!("{y}_vs_{x}")));
    if let Some(parent) = base.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).with_context(|| format!("cannot create {}", parent.display()))?;
    }
    let [png, svg] = write_chart(&base, &chart)?;
    eprintln!("{} lines -> {} and {}", chart.series.len(), png.display(), svg.display());
    Ok(ExitCode::from(EXIT_OK))
}
