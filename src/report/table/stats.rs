//! Monte Carlo statistics over the random-track samples: `stats.parquet` and `stats.csv`,
//! one row per combination of the study's other parameters, and for every peak column
//! its `mean`, `std` (sample, n - 1), `min`, `max`, `p50`, `p95` (linear interpolation
//! between order statistics, Hyndman & Fan type 7, as numpy and R default) and
//! `p95_upper95`: a one-sided 95 % upper confidence bound of the 95th percentile from the
//! order statistics, the smallest `x_(r)` with `P(Binomial(n, 0.95) < r) >= 0.95`
//! (S. S. Wilks, "Determination of sample sizes for setting tolerance limits", Ann. Math.
//! Statist. 12 (1941) 91-96): with 59 samples the sample maximum, empty below 59.

use super::{ColumnData, PeakTable};
use crate::response::schema::{Column, Fixed, PEAK_COLUMNS, STATISTICS, Statistic, Status};
use crate::response::statistics::Sample;

/// The column of the sample number.
pub const SAMPLE: &str = "sample";

/// `stats.parquet`, `stats.csv`.
pub const STATS_STEM: &str = "stats";

/// The statistics table laid out for the charts: every row twice, once with each peak
/// column holding its `mean` and once its `p95`, told apart by a parameter column
/// `statistic`; and the parameters to chart against (the study's, without `sample`, with
/// `statistic`). Charted like a study's own table, each group then draws a mean line and
/// a p95 line.
pub fn chart_table(stats: &PeakTable, parameters: &[String]) -> (PeakTable, Vec<String>) {
    let shown = [Statistic::named("mean"), Statistic::named("p95")];
    let n = stats.n_rows();
    let mut columns: Vec<(String, ColumnData)> = vec![];
    let twice = |data: &ColumnData| match data {
        ColumnData::Number(v) => ColumnData::Number(v.iter().chain(v.iter()).collect()),
        ColumnData::Text(v) => ColumnData::Text(v.iter().chain(v).cloned().collect()),
        ColumnData::Index(v) => ColumnData::Index(v.iter().chain(v).copied().collect()),
        ColumnData::Names(v) => ColumnData::Names(v.pick((0..v.len()).chain(0..v.len()))),
        ColumnData::Values { values, words } => {
            ColumnData::Values { values: values.pick((0..values.len()).chain(0..values.len())), words: *words }
        }
    };
    let mut params: Vec<String> = parameters.iter().filter(|p| *p != SAMPLE).cloned().collect();
    for p in params.iter().chain([Fixed::Case.name().to_string()].iter()) {
        if let Some(c) = stats.column(p) {
            columns.push((p.clone(), twice(c)));
        }
    }
    columns.push((
        "statistic".into(),
        ColumnData::Text(shown.iter().flat_map(|s| std::iter::repeat_n(Some(s.name.into()), n)).collect()),
    ));
    for col in PEAK_COLUMNS {
        let parts: Vec<&super::Numbers> = shown
            .iter()
            .filter_map(|&statistic| stats.numbers_of(&Column::Statistic { peak: col, statistic }))
            .collect();
        if parts.len() == shown.len() {
            columns.push((col.name.to_string(), ColumnData::Number(parts.iter().flat_map(|p| p.iter()).collect())));
        }
    }
    params.push("statistic".into());
    (PeakTable { columns }, params)
}

/// The statistics table of `table` (a study with a `sample` parameter), grouped by
/// every other parameter column (`parameters`, in the study's order); `None` without a
/// `sample` column.
pub fn statistics_table(table: &PeakTable, parameters: &[String]) -> Option<PeakTable> {
    table.column(SAMPLE).filter(|c| matches!(c, ColumnData::Number(_) | ColumnData::Values { words: false, .. }))?;
    let others: Vec<&String> = parameters.iter().filter(|p| *p != SAMPLE).collect();
    let key = |r: usize| -> Vec<String> {
        others.iter().map(|p| table.column(p).and_then(|c| c.label(r)).unwrap_or_default()).collect()
    };
    let mut groups: Vec<(Vec<String>, Vec<usize>)> = vec![];
    // Each group found through a map, not a scan: a study has up to 100,000 rows.
    let mut group_of: std::collections::HashMap<Vec<String>, usize> = Default::default();
    for r in 0..table.n_rows() {
        if table.status(r) != Some(Status::Ok) {
            continue;
        }
        let k = key(r);
        match group_of.get(&k) {
            Some(&g) => groups[g].1.push(r),
            None => {
                group_of.insert(k.clone(), groups.len());
                groups.push((k, vec![r]));
            }
        }
    }
    // Each row named by its parameters, `name=value, ...`, for bounds and messages.
    let labels = groups
        .iter()
        .map(|(k, _)| Some(others.iter().zip(k).map(|(p, v)| format!("{p}={v}")).collect::<Vec<_>>().join(", ").into()))
        .collect();
    let mut columns: Vec<(String, ColumnData)> = vec![(Fixed::Case.name().into(), ColumnData::Text(labels))];
    for p in &others {
        let data = match table.column(p).map(ColumnData::materialized).as_deref() {
            Some(ColumnData::Number(v)) => ColumnData::Number(groups.iter().map(|(_, rows)| v.get(rows[0])).collect()),
            Some(ColumnData::Text(v)) => ColumnData::Text(groups.iter().map(|(_, rows)| v[rows[0]].clone()).collect()),
            _ => continue,
        };
        columns.push((p.to_string(), data));
    }
    columns.push((
        Fixed::SampleCount.name().into(),
        ColumnData::Index(groups.iter().map(|(_, rows)| rows.len() as u64).collect()),
    ));
    for col in PEAK_COLUMNS {
        let Some(values) = table.numbers(col.name) else { continue };
        let samples: Vec<Option<Sample>> = groups
            .iter()
            .map(|(_, rows)| Sample::of(&rows.iter().map(|&r| values.get(r).unwrap_or(f64::NAN)).collect::<Vec<_>>()))
            .collect();
        for statistic in STATISTICS {
            let data = samples.iter().map(|s| s.as_ref().and_then(statistic.value)).collect();
            columns.push((Column::Statistic { peak: col, statistic }.name().into_owned(), ColumnData::Number(data)));
        }
    }
    Some(PeakTable { columns })
}
