//! Peak columns against a swept parameter: one chart per column and parameter, one line
//! per combination of the other parameters, faceted and split when the lines are too many
//! ([`study_charts`]), and the mean-to-p95 band of random-sample statistics.

use super::render::{Band, Chart, Level, PeakMark, Series};
use crate::report::table::column_meta::{axis_title, lowercase_first, without_unit};
use crate::report::table::{ColumnData, PeakTable};
use crate::response::columns::PEAK_COLUMNS;
use crate::study::Bound;
use std::collections::{HashMap, HashSet};
use std::rc::Rc;

fn numbers(table: &PeakTable, column: &str) -> Result<Vec<Option<f64>>, String> {
    let Some(data) = table.column(column) else {
        return Err(format!(
            "no column `{column}`; the table has: {}",
            table.columns.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
        ));
    };
    let words = || format!("column `{column}` holds words, not numbers");
    if data.is_words() {
        return Err(words());
    }
    // Parameter values made into the numbers the files hold.
    match &*data.materialized() {
        ColumnData::Number(v) => Ok(v.iter().collect()),
        ColumnData::Index(v) => Ok(v.iter().map(|&i| Some(i as f64)).collect()),
        _ => Err(words()),
    }
}

/// A row's value of a grouping column, as words. Rows of one value share one text: a
/// study's rows are up to 100,000, its distinct values few.
type Label = Rc<str>;

fn labels(table: &PeakTable, column: &str) -> Result<Vec<Label>, String> {
    let cells = table.column(column).map(ColumnData::materialized);
    let texts: Box<dyn Iterator<Item = String>> = match cells.as_deref() {
        // Made above: a column of names or parameter values is text or numbers here.
        Some(ColumnData::Names(_) | ColumnData::Values { .. }) => Box::new(std::iter::empty()),
        Some(ColumnData::Text(v)) => Box::new(v.iter().map(|s| s.as_deref().unwrap_or("-").to_string())),
        Some(ColumnData::Number(v)) => Box::new(v.iter().map(|x| x.map_or("-".into(), |x| format!("{x}")))),
        Some(ColumnData::Index(v)) => Box::new(v.iter().map(|x| x.to_string())),
        None => return Err(format!("no column `{column}` to group by")),
    };
    let mut shared: HashSet<Label> = HashSet::new();
    Ok(texts
        .map(|t| match shared.get(t.as_str()) {
            Some(l) => Rc::clone(l),
            None => {
                let l: Label = t.into();
                shared.insert(Rc::clone(&l));
                l
            }
        })
        .collect())
}

/// A grouping column's distinct values in order of appearance, and each row's as an
/// index into them: 4 bytes a row, where a label each was 16 (at the case limit the
/// grouping of one chart's parameters held 8 MB).
struct Grouping {
    values: Vec<Label>,
    of_row: Vec<u32>,
}

fn grouping(table: &PeakTable, column: &str) -> Result<Grouping, String> {
    let labels = labels(table, column)?;
    let mut index: HashMap<&Label, u32> = HashMap::new();
    let mut values = vec![];
    let of_row = labels
        .iter()
        .map(|l| {
            *index.entry(l).or_insert_with(|| {
                values.push(Rc::clone(l));
                (values.len() - 1) as u32
            })
        })
        .collect();
    Ok(Grouping { values, of_row })
}

/// A group's words in a legend or a subtitle: words alone, numbers as `name=value`
/// (as case names are made), joined by commas.
fn group_words(parts: &[(&str, &str, bool)]) -> String {
    parts
        .iter()
        .map(|(name, value, words)| if *words { value.to_string() } else { format!("{name}={value}") })
        .collect::<Vec<_>>()
        .join(", ")
}

/// `y` against `x` over the rows of `table`, one line per distinct value of the `by`
/// columns (rows of failed cases left out), bounds on `y` as horizontal lines.
pub fn peak_chart(table: &PeakTable, x: &str, y: &str, by: &[&str], bounds: &[Bound]) -> Result<Chart, String> {
    let (xs, ys) = (numbers(table, x)?, numbers(table, y)?);
    let groups: Vec<Vec<Label>> = by.iter().map(|b| labels(table, b)).collect::<Result<_, _>>()?;
    let words: Vec<bool> = by.iter().map(|b| table.column(b).is_some_and(ColumnData::is_words)).collect();
    let mut series: Vec<Series> = vec![];
    for row in 0..table.n_rows() {
        let (Some(xv), Some(yv)) = (xs[row], ys[row]) else { continue };
        let label = if by.is_empty() {
            without_unit(&axis_title(y)).to_string()
        } else {
            let parts: Vec<(&str, &str, bool)> =
                by.iter().zip(&groups).zip(&words).map(|((b, g), w)| (*b, &*g[row], *w)).collect();
            group_words(&parts)
        };
        match series.iter_mut().find(|s| s.label == label) {
            Some(s) => {
                s.x.push(xv);
                s.y.push(yv);
            }
            None => series.push(Series { label, x: vec![xv], y: vec![yv], peak_within: None }),
        }
    }
    for s in &mut series {
        let mut order: Vec<usize> = (0..s.x.len()).collect();
        order.sort_by(|&a, &b| s.x[a].total_cmp(&s.x[b]));
        (s.x, s.y) = (order.iter().map(|&i| s.x[i]).collect(), order.iter().map(|&i| s.y[i]).collect());
    }
    let levels = bounds
        .iter()
        .filter(|b| b.column == y && b.statistic.is_none())
        .flat_map(|b| {
            let name = b.clause.as_deref().map_or(String::new(), |c| format!(" ({c})"));
            b.max
                .map(|v| Level { label: format!("max{name}"), y: v })
                .into_iter()
                .chain(b.min.map(|v| Level { label: format!("min{name}"), y: v }))
        })
        .collect();
    let (x_title, y_title) = (axis_title(x), axis_title(y));
    let subtitle = if by.is_empty() { String::new() } else { format!("one line per {}", by.join(", ")) };
    Ok(Chart {
        title: format!("{} against {}", without_unit(&y_title), lowercase_first(without_unit(&x_title))),
        subtitle,
        x_label: x_title,
        y_label: y_title,
        series,
        levels,
        peak: PeakMark::None,
        y_unit: String::new(),
        x_unit: String::new(),
        markers: true,
        bands: vec![],
    })
}

/// The parameter that tells a statistics table's mean rows from its p95 rows.
const STATISTIC: &str = "statistic";

/// Most lines on one chart of `vtb run`: one per colour of the palette.
pub const MAX_LINES: usize = 10;

/// Most charts of one peak column against one parameter; beyond, that chart is skipped
/// (and the summary says so): `vtb plot --by` draws any choice.
pub const MAX_PARTS: usize = 24;

/// The charts of a study and the ones it could not draw, with why.
#[derive(Debug, Default)]
pub struct StudyCharts {
    pub charts: Vec<(String, Chart)>,
    /// One sentence per parameter that got no chart, or fewer than all.
    pub skipped: Vec<String>,
}

/// The charts `vtb run` draws: for each numeric parameter column with at least three
/// values, each charted peak column (`PeakColumn::charted`) and each bounded column
/// against it, one line per combination of the other (non-constant) parameter columns.
/// With more than [`MAX_LINES`] combinations the chart is faceted by the parameter with
/// the fewest values (one chart per value, `..._<parameter>_<value>`), and the lines of a
/// facet that still has too many are split into parts of at most [`MAX_LINES`]
/// (`..._part<k>`); more than [`MAX_PARTS`] charts per column is skipped, with a note.
pub fn study_charts(table: &PeakTable, parameters: &[String], bounds: &[Bound]) -> StudyCharts {
    let ys = charted_columns(table, bounds);
    let mut out = StudyCharts::default();
    for x in parameters {
        if !sweeps(table, x, &mut out.skipped) {
            continue;
        }
        let layout = Layout::of(table, x, parameters);
        let parts = layout.parts(table.n_rows());
        if parts.len() > MAX_PARTS {
            let all_rows: Vec<usize> = (0..table.n_rows()).collect();
            let all_cols: Vec<&(&str, Grouping)> = layout.others.iter().collect();
            out.skipped.push(format!(
                "no charts against `{x}`: its {} combinations of {} would take {} charts per column (at most \
                 {MAX_PARTS}); draw a choice with `vtb plot peaks.parquet --x {x} --y COLUMN --by PARAMETER`",
                Layout::groups_of(&all_rows, &all_cols).len(),
                layout.others.iter().map(|(n, _)| format!("`{n}`")).collect::<Vec<_>>().join(" x "),
                parts.len()
            ));
            continue;
        }
        let by: Vec<&str> = layout.line_cols().iter().map(|(n, _)| *n).collect();
        let facet_name = layout.facet.map(|k| layout.others[k].0);
        for y in &ys {
            for part in &parts {
                if let Some(chart) = sweep_chart(table, (x, y), &by, bounds, facet_name, part, &out.charts) {
                    out.charts.push(chart);
                }
            }
        }
    }
    out
}

/// The columns charted against each parameter: the charted peak columns and every bounded
/// one, without those no case gives a value (a car body of moving forces, a rail without
/// a track: nothing to draw).
fn charted_columns<'a>(table: &PeakTable, bounds: &'a [Bound]) -> Vec<&'a str> {
    let mut ys: Vec<&str> = PEAK_COLUMNS.iter().filter(|c| c.charted).map(|c| c.name).collect();
    for b in bounds.iter().filter(|b| b.statistic.is_none()) {
        if !ys.contains(&b.column.as_str()) {
            ys.push(&b.column);
        }
    }
    ys.retain(|y| table.numbers(y).is_some_and(|v| v.iter().any(|x| x.is_some())));
    ys
}

/// Whether parameter `x` is charted against: numbers, three values or more. Two values
/// make no curve; they are told apart as lines of the other charts (said in `skipped`).
fn sweeps(table: &PeakTable, x: &str, skipped: &mut Vec<String>) -> bool {
    let Ok(xs) = numbers(table, x) else { return false };
    let mut values: Vec<f64> = xs.iter().flatten().copied().collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    if values.len() == 2 {
        skipped.push(format!(
            "no charts against `{x}`: it has two values, drawn as two lines in the charts against the other \
             parameters (a chart against a parameter needs three or more)"
        ));
    }
    values.len() >= 3
}

/// One chart's rows: the facet value they share (if the charts are faceted), which part
/// of the facet's lines they are and of how many, and the rows (ascending).
type ChartPart<'a> = (Option<&'a Label>, usize, usize, Vec<usize>);

/// How the charts against one parameter lay out the other parameters that vary: one of
/// them may facet the charts, the rest are the lines.
struct Layout<'a> {
    /// The other parameters that vary, with their values per row.
    others: Vec<(&'a str, Grouping)>,
    /// The one of `others` that facets the charts, if any.
    facet: Option<usize>,
}

impl<'a> Layout<'a> {
    /// Facet by the parameter with the fewest values when one chart would hold too many
    /// lines and another parameter is left to draw the lines; never by the statistic of
    /// random samples, whose mean and p95 lines belong together.
    fn of(table: &PeakTable, x: &str, parameters: &'a [String]) -> Self {
        let mut others: Vec<(&str, Grouping)> = vec![];
        for p in parameters.iter().filter(|p| *p != x) {
            if let Ok(g) = grouping(table, p)
                && g.values.len() > 1
            {
                others.push((p.as_str(), g));
            }
        }
        let all_rows: Vec<usize> = (0..table.n_rows()).collect();
        let all_cols: Vec<&(&str, Grouping)> = others.iter().collect();
        let facet = (Self::groups_of(&all_rows, &all_cols).len() > MAX_LINES && others.len() >= 2)
            .then(|| (0..others.len()).filter(|&k| others[k].0 != STATISTIC).min_by_key(|&k| others[k].1.values.len()))
            .flatten();
        Self { others, facet }
    }

    /// The parameters that draw the lines: the others but the facet.
    fn line_cols(&self) -> Vec<&(&'a str, Grouping)> {
        self.others.iter().enumerate().filter(|(j, _)| Some(*j) != self.facet).map(|(_, o)| o).collect()
    }

    /// Row `r`'s values of `cols`, as indices.
    fn key(r: usize, cols: &[&(&str, Grouping)]) -> Vec<u32> {
        cols.iter().map(|(_, g)| g.of_row[r]).collect()
    }

    /// The distinct keys of `rows`, in order of first appearance.
    fn groups_of(rows: &[usize], cols: &[&(&str, Grouping)]) -> Vec<Vec<u32>> {
        let mut seen: HashSet<Vec<u32>> = HashSet::new();
        rows.iter().map(|&r| Self::key(r, cols)).filter(|k| seen.insert(k.clone())).collect()
    }

    /// Each facet's lines in parts of at most [`MAX_LINES`], near-equal. A mean line and
    /// its p95 line stay in one part: the lines are ordered so that they are neighbours,
    /// and the parts hold an even number of lines.
    fn parts(&self, n_rows: usize) -> Vec<ChartPart<'_>> {
        let all_rows: Vec<usize> = (0..n_rows).collect();
        let facets: Vec<(Option<&Label>, Vec<usize>)> = match self.facet {
            None => vec![(None, all_rows.clone())],
            Some(k) => (0..self.others[k].1.values.len())
                .map(|v| {
                    let rows = all_rows.iter().copied().filter(|&r| self.others[k].1.of_row[r] as usize == v).collect();
                    (Some(&self.others[k].1.values[v]), rows)
                })
                .collect(),
        };
        let line_cols = self.line_cols();
        let statistic_at = line_cols.iter().position(|(n, _)| *n == STATISTIC);
        let mut parts = vec![];
        for (v, rows) in &facets {
            let mut lines = Self::groups_of(rows, &line_cols);
            if let Some(k) = statistic_at {
                // By the values' words, as the legend reads them.
                lines.sort_by_key(|l| {
                    let mut rest: Vec<Label> =
                        l.iter().zip(&line_cols).map(|(&v, (_, g))| Rc::clone(&g.values[v as usize])).collect();
                    let stat = rest.remove(k);
                    (rest, stat)
                });
            }
            let n_parts = lines.len().div_ceil(MAX_LINES).max(1);
            let mut per = lines.len().div_ceil(n_parts).max(1);
            if statistic_at.is_some() && per % 2 == 1 && per < lines.len() {
                per += 1;
            }
            // Each row to the part of its line: line k is in part k / per.
            let line_of: HashMap<&Vec<u32>, usize> = lines.iter().enumerate().map(|(k, l)| (l, k)).collect();
            let mut mine: Vec<Vec<usize>> = vec![vec![]; lines.len().div_ceil(per)];
            for &r in rows {
                if let Some(&k) = line_of.get(&Self::key(r, &line_cols)) {
                    mine[k / per].push(r);
                }
            }
            for (p, rows) in mine.into_iter().enumerate() {
                parts.push((*v, p, n_parts, rows));
            }
        }
        parts
    }
}

/// The chart of column `y` against `x` of one part's rows, named by its stem (`y_vs_x`,
/// then the facet and the part); `None` if there is nothing to draw. `taken` are the
/// charts named so far: facet values that differ only in replaced characters (`a-b`,
/// `a_b`) would write one file, so the later one gets a number.
fn sweep_chart(
    table: &PeakTable,
    (x, y): (&str, &str),
    by: &[&str],
    bounds: &[Bound],
    facet_name: Option<&str>,
    (v, p, n_parts, rows): &ChartPart,
    taken: &[(String, Chart)],
) -> Option<(String, Chart)> {
    // The columns the chart reads, of its rows (ascending).
    let read: Vec<&str> = [x, y].into_iter().chain(by.iter().copied()).collect();
    let part = table.columns_of_rows_where(&read, |r| rows.binary_search(&r).is_ok());
    let mut chart = peak_chart(&part, x, y, by, bounds).ok()?;
    let mut stem = format!("{y}_vs_{x}");
    let mut context = vec![];
    if let (Some(f), Some(v)) = (facet_name, v) {
        let tag: String = v.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' { c } else { '_' }).collect();
        stem.push_str(&format!("_{f}_{tag}"));
        context.push(format!("{f} = {v}"));
    }
    if *n_parts > 1 {
        stem.push_str(&format!("_part{}", p + 1));
        context.push(format!("lines part {} of {n_parts}", p + 1));
    }
    if !context.is_empty() {
        chart.subtitle = format!("{}; {}", context.join("; "), chart.subtitle);
    }
    let is_taken = |st: &str| taken.iter().any(|(t, _)| t == st);
    if is_taken(&stem) {
        let base = stem.clone();
        stem = (2..).map(|k| format!("{base}_{k}")).find(|st| !is_taken(st)).unwrap_or(base);
    }
    Some((stem, chart))
}

/// Shades the band from each group's mean line to its p95 line on a chart of random-sample
/// statistics ([`super::stats::chart_table`]: the series of one group differ only in
/// `statistic = mean` / `statistic = p95`).
pub fn shade_mean_to_p95(chart: &mut Chart) {
    for (i, s) in chart.series.iter().enumerate() {
        let parts: Vec<&str> = s.label.split(", ").collect();
        if !parts.contains(&"mean") {
            continue;
        }
        let twin: Vec<&str> = parts.iter().map(|p| if *p == "mean" { "p95" } else { p }).collect();
        let twin = twin.join(", ");
        if let Some(j) = chart.series.iter().position(|t| t.label == twin) {
            chart.bands.push(Band { lower: i, upper: j });
        }
    }
}

#[cfg(test)]
mod band_tests {
    use super::*;

    #[test]
    fn each_mean_line_is_shaded_up_to_its_own_p95_line() {
        let series =
            |label: &str| Series { label: label.into(), x: vec![1.0, 2.0], y: vec![1.0, 2.0], peak_within: None };
        let mut chart = Chart {
            title: String::new(),
            subtitle: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec![
                series("german_low, mean"),
                series("german_high, mean"),
                series("german_low, p95"),
                series("german_high, p95"),
            ],
            levels: vec![],
            peak: PeakMark::None,
            y_unit: String::new(),
            x_unit: String::new(),
            markers: true,
            bands: vec![],
        };
        shade_mean_to_p95(&mut chart);
        assert_eq!(chart.bands, [Band { lower: 0, upper: 2 }, Band { lower: 1, upper: 3 }]);
    }
}

#[cfg(test)]
mod facet_tests {
    use super::*;

    /// A table of the grid `axes` (name, number of values), the peak `bridge_acc_ms2` set.
    fn grid(axes: &[(&str, usize)]) -> (PeakTable, Vec<String>) {
        let n: usize = axes.iter().map(|(_, k)| k).product();
        let mut columns = vec![];
        let mut stride = n;
        for (name, k) in axes {
            stride /= k;
            let values = (0..n).map(|r| Some(((r / stride) % k) as f64 + 1.0)).collect();
            columns.push((name.to_string(), ColumnData::Number(values)));
        }
        columns.push(("bridge_acc_ms2".into(), ColumnData::Number((0..n).map(|r| Some(r as f64)).collect())));
        (PeakTable { columns }, axes.iter().map(|(a, _)| a.to_string()).collect())
    }

    fn stems(charts: &StudyCharts, x: &str) -> Vec<String> {
        let prefix = format!("bridge_acc_ms2_vs_{x}");
        charts.charts.iter().map(|(s, _)| s.clone()).filter(|s| s.starts_with(&prefix)).collect()
    }

    #[test]
    fn every_axis_is_charted_faceted_and_split_as_needed() {
        // 3 x 3 x 12: against `s` 9 lines fit one chart; against `a`, 36 lines are faceted
        // by `b` (3 values) and each facet's 12 lines split in two parts of 6.
        let (table, params) = grid(&[("a", 3), ("b", 3), ("s", 12)]);
        let charts = study_charts(&table, &params, &[]);
        assert_eq!(stems(&charts, "s"), ["bridge_acc_ms2_vs_s"]);
        let against_a = stems(&charts, "a");
        assert_eq!(against_a.len(), 6, "{against_a:?}");
        assert!(against_a.contains(&"bridge_acc_ms2_vs_a_b_2_part2".to_string()), "{against_a:?}");
        for (stem, chart) in charts.charts.iter().filter(|(s, _)| s.contains("_vs_a")) {
            assert_eq!(chart.series.len(), 6, "{stem}");
            assert!(chart.subtitle.starts_with("b = "), "{stem}: {}", chart.subtitle);
        }
        assert!(charts.skipped.is_empty(), "{:?}", charts.skipped);
        // An axis of two values is drawn as lines, and the summary says so.
        let (two_table, two_params) = grid(&[("a", 2), ("s", 5)]);
        let two = study_charts(&two_table, &two_params, &[]);
        assert_eq!(stems(&two, "s"), ["bridge_acc_ms2_vs_s"]);
        assert!(
            two.skipped.iter().any(|s| s.starts_with("no charts against `a`: it has two values")),
            "{:?}",
            two.skipped
        );
        // Every row is in exactly one part of the charts against `a`.
        let points: usize = charts
            .charts
            .iter()
            .filter(|(s, _)| s.contains("_vs_a"))
            .flat_map(|(_, c)| &c.series)
            .map(|s| s.x.len())
            .sum();
        assert_eq!(points, table.n_rows());
    }

    #[test]
    fn an_axis_that_would_need_too_many_charts_is_skipped_with_a_reason() {
        // Against `x`: 3 x 10 x 10 = 300 lines, faceted by `a` into 100-line facets of 10
        // parts each: 30 charts, more than MAX_PARTS.
        let (table, params) = grid(&[("a", 3), ("b", 10), ("c", 10), ("x", 3)]);
        let charts = study_charts(&table, &params, &[]);
        assert!(stems(&charts, "x").is_empty());
        let why = charts.skipped.iter().find(|s| s.contains("`x`")).expect("the skip is said");
        assert!(why.contains("300 combinations") && why.contains("vtb plot"), "{why}");
    }

    #[test]
    fn a_mean_line_and_its_p95_line_stay_on_one_chart() {
        // spectrum (2) x statistic (2) x other (6), against x: 24 lines, faceted by
        // spectrum (never by statistic), each facet's 12 lines in two parts of 6 that hold
        // whole mean/p95 pairs, so that every mean line gets its band.
        let (mut table, mut params) = grid(&[("spectrum", 2), ("statistic", 2), ("other", 6), ("x", 3)]);
        let stat: Vec<Option<crate::report::table::Text>> = match table.column("statistic") {
            Some(ColumnData::Number(v)) => {
                v.iter().map(|s| Some(if s == Some(1.0) { "mean" } else { "p95" }.into())).collect()
            }
            _ => unreachable!(),
        };
        table.columns[1].1 = ColumnData::Text(stat);
        params.retain(|p| !p.is_empty());
        let mut charts = study_charts(&table, &params, &[]);
        let against_x: Vec<&mut (String, Chart)> =
            charts.charts.iter_mut().filter(|(s, _)| s.starts_with("bridge_acc_ms2_vs_x")).collect();
        assert_eq!(against_x.len(), 4);
        for (stem, chart) in against_x {
            assert!(stem.contains("_spectrum_"), "{stem}");
            shade_mean_to_p95(chart);
            assert_eq!(chart.series.len(), 6, "{stem}");
            assert_eq!(chart.bands.len(), 3, "{stem}: every mean line has its p95 twin");
        }
    }
}
