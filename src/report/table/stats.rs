//! Monte Carlo statistics over the random-track samples: `stats.parquet` and `stats.csv`,
//! one row per combination of the study's other parameters, and for every peak column
//! its `mean`, `std` (sample, n - 1), `min`, `max`, `p50`, `p95` (linear interpolation
//! between order statistics, Hyndman & Fan type 7, as numpy and R default) and
//! `p95_upper95`: a one-sided 95 % upper confidence bound of the 95th percentile from the
//! order statistics, the smallest `x_(r)` with `P(Binomial(n, 0.95) < r) >= 0.95`
//! (S. S. Wilks, "Determination of sample sizes for setting tolerance limits", Ann. Math.
//! Statist. 12 (1941) 91-96): with 59 samples the sample maximum, empty below 59.

use super::{ColumnData, PeakTable};
use crate::response::schema::{Column, Fixed, PEAK_COLUMNS, Statistic, Status};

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
    const SHOWN: [Statistic; 2] = [Statistic::Mean, Statistic::P95];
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
        ColumnData::Text(SHOWN.iter().flat_map(|&s| std::iter::repeat_n(Some(s.name().into()), n)).collect()),
    ));
    for col in PEAK_COLUMNS {
        let parts: Vec<&super::Numbers> = SHOWN
            .iter()
            .filter_map(|&statistic| stats.numbers_of(&Column::Statistic { peak: col, statistic }))
            .collect();
        if parts.len() == SHOWN.len() {
            columns.push((col.name.to_string(), ColumnData::Number(parts.iter().flat_map(|p| p.iter()).collect())));
        }
    }
    params.push("statistic".into());
    (PeakTable { columns }, params)
}

/// The statistics of one column over the rows of a group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Statistics {
    pub n: usize,
    pub mean: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
    pub p50: f64,
    pub p95: f64,
    /// `None` when `n` is too small for the bound (n < 59).
    pub p95_upper95: Option<f64>,
}

impl Statistics {
    /// Of the finite values of `x`; `None` if there are none.
    pub fn of(x: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let std = if n > 1 { (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt() } else { 0.0 };
        Some(Self {
            n,
            mean,
            std,
            min: v[0],
            max: v[n - 1],
            p50: quantile(&v, 0.5),
            p95: quantile(&v, 0.95),
            p95_upper95: upper_bound_rank(n, 0.95, 0.95).map(|r| v[r - 1]),
        })
    }

    pub fn get(&self, statistic: Statistic) -> Option<f64> {
        match statistic {
            Statistic::Mean => Some(self.mean),
            Statistic::Std => Some(self.std),
            Statistic::Min => Some(self.min),
            Statistic::Max => Some(self.max),
            Statistic::P50 => Some(self.p50),
            Statistic::P95 => Some(self.p95),
            Statistic::P95Upper95 => self.p95_upper95,
        }
    }
}

/// Type-7 quantile of sorted `v`: `v[h]` interpolated at `h = (n - 1) p`.
fn quantile(v: &[f64], p: f64) -> f64 {
    let h = (v.len() - 1) as f64 * p;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    if lo + 1 < v.len() { v[lo] + frac * (v[lo + 1] - v[lo]) } else { v[lo] }
}

/// The smallest rank r (1-based) with `P(Binomial(n, p) <= r - 1) >= confidence`: the
/// order statistic `x_(r)` bounds the p-quantile from above with that confidence.
pub fn upper_bound_rank(n: usize, p: f64, confidence: f64) -> Option<usize> {
    let mut cdf = 0.0;
    let mut pmf = (1.0 - p).powi(n as i32); // P(B = 0)
    for r in 1..=n {
        cdf += pmf; // P(B <= r - 1)
        if cdf >= confidence - 1e-12 {
            return Some(r);
        }
        let i = (r - 1) as f64;
        pmf *= (n as f64 - i) / (i + 1.0) * p / (1.0 - p);
    }
    None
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
        let stats: Vec<Option<Statistics>> = groups
            .iter()
            .map(|(_, rows)| {
                Statistics::of(&rows.iter().map(|&r| values.get(r).unwrap_or(f64::NAN)).collect::<Vec<_>>())
            })
            .collect();
        for statistic in Statistic::ALL {
            let data = stats.iter().map(|st| st.and_then(|st| st.get(statistic))).collect();
            columns.push((Column::Statistic { peak: col, statistic }.name().into_owned(), ColumnData::Number(data)));
        }
    }
    Some(PeakTable { columns })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: 1..=5 has mean 3, sample std √2.5 = 1.5811, p50 3, p95 at h = 3.8:
    /// 4 + 0.8 x 1 = 4.8; five samples are too few for the 95/95 bound.
    #[test]
    fn statistics_by_hand() {
        let s = Statistics::of(&[3.0, 1.0, 5.0, f64::NAN, 2.0, 4.0]).unwrap();
        assert_eq!((s.n, s.mean, s.min, s.max, s.p50), (5, 3.0, 1.0, 5.0, 3.0));
        assert!((s.std - 2.5f64.sqrt()).abs() < 1e-15 && (s.p95 - 4.8).abs() < 1e-12);
        assert_eq!(s.p95_upper95, None);
    }

    /// Wilks: with 59 samples the maximum bounds the 95th percentile at 95 % (1 -
    /// 0.95^59 = 0.9515 >= 0.95, while 58 give 0.9489); with 93 the second largest
    /// (P(B <= 91) = 1 - 0.95^93 - 93 x 0.05 x 0.95^92 = 0.9520).
    #[test]
    fn wilks_ranks() {
        assert_eq!(upper_bound_rank(58, 0.95, 0.95), None);
        assert_eq!(upper_bound_rank(59, 0.95, 0.95), Some(59));
        assert_eq!(upper_bound_rank(93, 0.95, 0.95), Some(92));
        assert_eq!(upper_bound_rank(92, 0.95, 0.95), Some(92));
        let x: Vec<f64> = (1..=59).map(f64::from).collect();
        assert_eq!(Statistics::of(&x).unwrap().p95_upper95, Some(59.0));
    }
}
