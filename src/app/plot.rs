//! `vtb plot`: one peak column against one parameter, from a table.

use super::{EXIT_OK, load};
use crate::report::StudyFolder;
use crate::report::chart::{peak_chart, render::write_chart};
use crate::report::table::parquet;
use crate::study::Bound;
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What `vtb plot` is asked to draw.
pub(super) struct PlotArgs {
    pub(super) x: String,
    pub(super) y: String,
    pub(super) by: Vec<String>,
    pub(super) out: Option<PathBuf>,
    pub(super) bounds: Option<PathBuf>,
    pub(super) force: bool,
}

/// The parameter columns of a peaks table: between `case` and the first peak column,
/// without the bridge frequencies.
fn parameter_columns(table: &crate::report::table::PeakTable) -> Vec<String> {
    use crate::response::schema::{Column, Fixed};
    let mut out = vec![];
    let case = Fixed::Case.name();
    for (name, _) in table.columns.iter().skip_while(|(n, _)| n != case).skip(1) {
        match Column::parse(name) {
            Column::Peak(_) => break,
            Column::Param(name) => out.push(name),
            _ => {}
        }
    }
    out
}

pub(super) fn plot_command(table_path: &Path, args: PlotArgs) -> Result<ExitCode> {
    let PlotArgs { x, y, by, out, bounds, force } = args;
    let (x, y) = (x.as_str(), y.as_str());
    if by.iter().any(|b| b == x) {
        bail!("--by {x} is the --x column: each point would be a line of its own; group by another parameter");
    }
    let table = parquet::read_parquet(table_path)?;
    // Without --by, one line per combination of the other parameters that vary.
    let varying: Vec<String> = parameter_columns(&table)
        .into_iter()
        .filter(|p| p != x)
        .filter(|p| {
            let texts = |c: &crate::report::table::ColumnData| -> Vec<String> {
                match c {
                    crate::report::table::ColumnData::Text(v) => v.iter().map(|s| format!("{s:?}")).collect(),
                    crate::report::table::ColumnData::Number(v) => v.iter().map(|s| format!("{s:?}")).collect(),
                    crate::report::table::ColumnData::Index(v) => v.iter().map(|s| s.to_string()).collect(),
                    crate::report::table::ColumnData::Names(v) => v.iter().collect(),
                    crate::report::table::ColumnData::Values { values, .. } => {
                        values.iter().map(|v| format!("{v:?}")).collect()
                    }
                }
            };
            let mut values = table.column(p).map(texts).unwrap_or_default();
            values.sort();
            values.dedup();
            values.len() > 1
        })
        .collect();
    let by: Vec<String> = if by.is_empty() { varying.clone() } else { by };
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
    if chart.series.len() > crate::report::chart::MAX_LINES {
        eprintln!(
            "warning: {} lines (one per combination of {}): choose fewer with --by, or draw a part of the table",
            chart.series.len(),
            by.join(", ")
        );
    }
    // Beside the run's own charts, never over them (unless --force).
    let mut stem = if by.is_empty() { format!("{y}_vs_{x}") } else { format!("{y}_vs_{x}_by_{}", by.join("_")) };
    if stem.len() > 120 {
        // A file name stays short however many parameters group the lines.
        stem = format!("{y}_vs_{x}_by_{}_parameters", by.len());
    }
    let named = out.is_some();
    let base = out.unwrap_or_else(|| folder.plots_dir().join("custom").join(stem));
    let targets = [crate::report::atomic::with_suffix(&base, "png"), crate::report::atomic::with_suffix(&base, "svg")];
    if !force && let Some(t) = targets.iter().find(|t| t.exists()) {
        bail!("{} exists: give --force to replace it, or --out for another name", t.display());
    }
    if named {
        // A path the user names: in a folder that exists (vtb makes none for --out), never
        // the table drawn, never a FIFO or a device.
        for t in &targets {
            crate::report::target::Target::check_file(t, "--out", &[(table_path.to_path_buf(), "the table drawn")])
                .map_err(anyhow::Error::msg)?;
        }
    } else if let Some(parent) = base.parent().filter(|p| !p.as_os_str().is_empty()) {
        // The run's own folder for custom charts, inside its output folder.
        std::fs::create_dir_all(parent).with_context(|| format!("cannot create {}", parent.display()))?;
    }
    let [png, svg] = write_chart(&base, &chart)?;
    eprintln!("{} lines -> {} and {}", chart.series.len(), png.display(), svg.display());
    Ok(ExitCode::from(EXIT_OK))
}
